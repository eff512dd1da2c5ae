//! Tables and the markdown report of a powertrain run.

use nalgebra::Vector3;

use crate::analysis::powertrain::excitation::magnitude;
use crate::model::spatial::Direction;
use crate::report::markdown::Markdown;
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;
use crate::study::powertrain::PowertrainStudy;

use super::run::PowertrainRun;

/// The contract header of ked.csv (DESIGN.md), percent of each mode's kinetic energy.
const KED_HEADER: [&str; 9] = [
    "mode",
    "frequency_hz",
    "x",
    "y",
    "z",
    "roll",
    "pitch",
    "yaw",
    "dominant",
];

fn ked_table(run: &PowertrainRun, tra_frame: bool) -> Table {
    let mut t = Table::new(&KED_HEADER);
    for (k, m) in run.modes.iter().enumerate() {
        let ked = if tra_frame { run.ked_tra[k] } else { m.ked };
        let dominant = crate::analysis::powertrain::modes::dominant(&ked);
        let mut row = vec![(k + 1).to_string(), num(m.frequency_hz)];
        row.extend(ked.iter().map(|s| num(100.0 * s)));
        row.push(dominant.name().to_string());
        t.push(row);
    }
    t
}

fn v3(v: &Vector3<f64>) -> [String; 3] {
    [num(v.x), num(v.y), num(v.z)]
}

fn tra_table(study: &PowertrainStudy, run: &PowertrainRun) -> Table {
    let mut t = Table::new(&[
        "axis",
        "point_x",
        "point_y",
        "point_z",
        "direction_x",
        "direction_y",
        "direction_z",
        "angle_to_tra_deg",
        "distance_to_tra",
        "rotational_stiffness",
        "screw_pitch",
        "length_unit",
        "rotational_stiffness_unit",
    ]);
    let u = study.units;
    let units = [
        u.length().to_string(),
        format!("{}·{}/rad", u.force(), u.length()),
    ];
    let tra = &run.tra;
    let row = |name: &str, p: &Vector3<f64>, d: &Vector3<f64>, extra: [String; 4]| {
        let mut r = vec![name.to_string()];
        r.extend(v3(p));
        r.extend(v3(d));
        r.extend(extra);
        r.extend(units.clone());
        r
    };
    use crate::analysis::powertrain::axes::{angle_between_deg, line_distance};
    let cg = study.system.bodies[0].centre_of_gravity;
    let crank_angle = num(tra.angle_to_crankshaft_deg);
    t.push(row(
        "torque_roll_axis",
        &tra.point,
        &tra.direction,
        ["0".into(), "0".into(), String::new(), String::new()],
    ));
    t.push(row(
        "crankshaft",
        &cg,
        &study.crankshaft_axis,
        [crank_angle, "0".into(), String::new(), String::new()],
    ));
    for (k, a) in run.elastic.axes.iter().enumerate() {
        t.push(row(
            &format!("elastic_axis_{}", k + 1),
            &a.point,
            &a.direction,
            [
                num(angle_between_deg(&a.direction, &tra.direction)),
                num(line_distance(
                    &a.point,
                    &a.direction,
                    &tra.point,
                    &tra.direction,
                )),
                num(a.rotational_stiffness),
                num(a.screw_pitch),
            ],
        ));
    }
    let c = &run.elastic.centre;
    t.push(row(
        "elastic_centre",
        c,
        &Vector3::zeros(),
        [
            String::new(),
            num((c - tra.point).cross(&tra.direction).norm()),
            String::new(),
            String::new(),
        ],
    ));
    t
}

fn statics_table(study: &PowertrainStudy, run: &PowertrainRun) -> Table {
    let mut t = Table::new(&[
        "case",
        "mount",
        "deflection_u",
        "deflection_v",
        "deflection_w",
        "force_x",
        "force_y",
        "force_z",
        "force_u",
        "force_v",
        "force_w",
        "length_unit",
        "force_unit",
    ]);
    for case in &run.statics {
        for (m, load) in study.system.mounts.iter().zip(&case.mounts) {
            let mut r = vec![case.name.clone(), m.name.clone()];
            r.extend(v3(&load.deflection_local));
            r.extend(v3(&load.force_global));
            r.extend(v3(&load.force_local));
            r.push(study.units.length().into());
            r.push(study.units.force().into());
            t.push(r);
        }
    }
    t
}

fn placement_table(run: &PowertrainRun) -> Table {
    let mut t = Table::new(&[
        "mode",
        "frequency_hz",
        "dominant",
        "band_low_hz",
        "band_high_hz",
        "in_band",
        "ked_dominant",
        "min_ked",
        "below_idle_rule",
        "below_pickford",
        "wheel_hop_separation_hz",
    ]);
    let flag = |b: bool| if b { "1" } else { "0" }.to_string();
    for p in &run.placement {
        let (lo, hi, k) = match &p.band {
            Some(b) => (
                num(b.low_hz),
                num(b.high_hz),
                b.min_ked.map(num).unwrap_or_default(),
            ),
            None => Default::default(),
        };
        t.push(vec![
            p.mode.to_string(),
            num(p.frequency_hz),
            p.dominant.name().into(),
            lo,
            hi,
            flag(p.in_band()),
            num(p.ked_dominant),
            k,
            flag(p.below_idle_rule),
            flag(p.below_pickford),
            p.wheel_hop_separation_hz.map(num).unwrap_or_default(),
        ]);
    }
    t
}

fn response_table(study: &PowertrainStudy, run: &PowertrainRun) -> Table {
    let mut t = Table::new(&[
        "excitation",
        "rpm",
        "frequency_hz",
        "location",
        "quantity",
        "x",
        "y",
        "z",
        "magnitude",
        "unit",
    ]);
    let u = study.units;
    let accel = format!("{}/s²", u.length());
    for r in &run.responses {
        for p in &r.points {
            let omega2 = (2.0 * std::f64::consts::PI * p.frequency_hz).powi(2);
            let mut push = |loc: &str, q: &str, v: [nalgebra::Complex<f64>; 3], unit: &str| {
                t.push(vec![
                    r.excitation.clone(),
                    num(p.rpm),
                    num(p.frequency_hz),
                    loc.into(),
                    q.into(),
                    num(v[0].norm()),
                    num(v[1].norm()),
                    num(v[2].norm()),
                    num(magnitude(&v)),
                    unit.into(),
                ]);
            };
            for (m, f) in study.system.mounts.iter().zip(&p.mount_forces) {
                push(&m.name, "transmitted_force", *f, u.force());
            }
            for ((name, _), d) in study.points.iter().zip(&p.point_motion) {
                push(name, "displacement", *d, u.length());
                push(name, "acceleration", d.map(|z| z * omega2), &accel);
            }
        }
    }
    t
}

/// Every CSV and report.md.
pub(super) fn tables(study: &PowertrainStudy, run: &PowertrainRun, out: &mut Artifacts) {
    let ked = ked_table(run, false);
    let ked_tra = ked_table(run, true);
    let tra = tra_table(study, run);
    let statics = statics_table(study, run);
    let placement = placement_table(run);
    out.file("ked.csv", ked.to_csv());
    out.file("ked_tra.csv", ked_tra.to_csv());
    out.file("tra.csv", tra.to_csv());
    out.file("statics.csv", statics.to_csv());
    out.file("placement.csv", placement.to_csv());
    if !run.responses.is_empty() {
        out.file("response.csv", response_table(study, run).to_csv());
    }
    out.file(
        "report.md",
        report(study, run, &ked, &ked_tra, &placement).into_bytes(),
    );
}

fn percent_table(t: &Table) -> Table {
    let mut p = t.clone();
    for r in &mut p.rows {
        for c in r.iter_mut().take(8).skip(1) {
            if let Ok(v) = c.parse::<f64>() {
                // Shares below 10⁻⁹ % are rounding in the eigen-solve; shown as 0 (the CSV keeps them).
                *c = if v.abs() < 1e-9 {
                    "0".into()
                } else {
                    sig(v, 4)
                };
            }
        }
    }
    p
}

fn report(
    study: &PowertrainStudy,
    run: &PowertrainRun,
    ked: &Table,
    ked_tra: &Table,
    placement: &Table,
) -> String {
    let u = study.units;
    let mut md = Markdown::new(&study.name);
    md.para(&study.description);
    for n in &study.notes {
        md.para(&format!("*Note.* {n}"));
    }
    md.heading("Modes and kinetic-energy distribution (c.g. frame, %)");
    md.para("Axes x forward, y left, z up at the c.g.; each row sums to 100 %. With products of inertia a share can be slightly negative (energy exchanged between rotations).");
    md.table(&percent_table(ked));
    md.image("KED heat map", "ked.svg");
    md.heading("KED in the torque-roll-axis frame (%)");
    md.para("x and roll are along and about the TRA, z the vertical-most normal to it, y completes the frame.");
    md.table(&percent_table(ked_tra));
    md.heading("Torque-roll axis and elastic axes");
    let tra = &run.tra;
    let (k, angle, distance) = run.tra_to_elastic;
    md.para(&format!(
        "TRA ∝ I⁻¹·t through the c.g.: direction ({:.4}, {:.4}, {:.4}), {:.2}° from the crankshaft. Elastic centre ({}, {}, {}) {}, residual {:.3} (0 when an exact elastic centre exists). The elastic axis nearest the TRA is axis {}: {:.2}° from it, the lines {} {} apart.",
        tra.direction.x, tra.direction.y, tra.direction.z, tra.angle_to_crankshaft_deg,
        sig(run.elastic.centre.x, 4), sig(run.elastic.centre.y, 4), sig(run.elastic.centre.z, 4), u.length(),
        run.elastic.centre_residual, k + 1, angle, sig(distance, 4), u.length()
    ));
    md.image("TRA, elastic axes and mounts in three views", "views.svg");
    md.heading("Frequency placement");
    md.para(&format!(
        "Idle firing frequency {} Hz ({} rev/min × {} / 60): Engles' rule asks every mode below {} × idle = {} Hz, Pickford's below {} × idle = {} Hz.{}",
        sig(study.idle_firing_hz(), 4), study.idle_rpm, study.firing_order, study.placement.idle_factor,
        sig(study.placement.idle_factor * study.idle_firing_hz(), 4), study.placement.pickford_factor,
        sig(study.placement.pickford_factor * study.idle_firing_hz(), 4),
        study.placement.wheel_hop.as_ref().map(|(f, s)| format!(" Wheel hop at {f} Hz ({s}).")).unwrap_or_default()
    ));
    md.table(placement);
    md.image("Frequency placement", "placement.svg");
    md.heading("The pitch plane");
    md.para(&pitch_plane_text(study, run));
    statics_section(study, run, &mut md);
    responses_section(study, run, &mut md);
    match (&study.layout, &run.layout) {
        (Some(l), Some(o)) => {
            super::layout::section(study, &l.problem, o, &mut md);
            if let (Some(r), Some(ro)) = (&study.robust, &run.robust) {
                super::robust::section(study, &l.problem, r, ro, &mut md);
            }
            if let Some((before, after)) = run.layout_axis_angles {
                md.para(&format!("The elastic axis nearest the TRA: {before:.2}° from it as built, {after:.2}° at the optimum."));
            }
        }
        _ => {
            md.heading("Layout optimisation");
            md.para("None: the study has no [layout] section.");
        }
    }
    md.finish()
}

/// The z–pitch restriction's frequencies and, from the study's own mount heights, why a
/// pitch-plane model of the same vertical rates would differ (issue 20 item 2: no other
/// study's figures here; a study that compares with one says so in its `notes`).
fn pitch_plane_text(study: &PowertrainStudy, run: &PowertrainRun) -> String {
    let freqs = (run.pitch_plane_hz.iter().map(|f| sig(*f, 5)))
        .collect::<Vec<_>>()
        .join(" and ");
    let system = &study.system;
    let lever = system
        .mounts
        .iter()
        .filter_map(|m| {
            let body = system.bodies.get(m.body)?;
            Some((m.position.z - body.centre_of_gravity.z).abs())
        })
        .fold(0.0_f64, f64::max);
    let mut text =
        format!("Restricted to z and pitch (the other DOFs held), this layout gives {freqs} Hz.");
    if lever > 0.0 {
        text.push_str(&format!(
            " Its mounts sit up to {} {} above or below the c.g.: their fore-aft rates k_x act \
             there at a lever h and add k_x·h² to the pitch stiffness (and couple fore-aft motion \
             into pitch), which a pitch-plane model of the same vertical rates and stations has no \
             place for.",
            sig(lever, 4),
            study.units.length()
        ));
    } else {
        text.push_str(
            " Its mounts sit at c.g. height: no fore-aft rate acts on pitch through a lever.",
        );
    }
    text
}

fn statics_section(study: &PowertrainStudy, run: &PowertrainRun, md: &mut Markdown) {
    let u = study.units;
    md.heading("Static deflection and mount loads");
    md.para(&format!("Forces of the mounts on the unit ({}); deflections in each mount's axes u, v, w ({}). Statics.csv holds every component.", u.force(), u.length()));
    let mut t = Table::new(&[
        "case",
        "c.g. translation",
        "rotation (mrad)",
        "largest mount force",
    ]);
    for c in &run.statics {
        let worst = c
            .mounts
            .iter()
            .zip(&study.system.mounts)
            .map(|(l, m)| (l.force_global.norm(), &m.name))
            .max_by(|a, b| a.0.total_cmp(&b.0));
        t.push(vec![
            c.name.clone(),
            format!(
                "({}, {}, {}) {}",
                sig(c.translation.x, 3),
                sig(c.translation.y, 3),
                sig(c.translation.z, 3),
                u.length()
            ),
            format!(
                "({}, {}, {})",
                sig(1e3 * c.rotation.x, 3),
                sig(1e3 * c.rotation.y, 3),
                sig(1e3 * c.rotation.z, 3)
            ),
            worst
                .map(|(f, n)| format!("{} {} at {n}", sig(f, 4), u.force()))
                .unwrap_or_default(),
        ]);
    }
    md.table(&t);
    if let Some(d) = &study.drive {
        md.para(&format!(
            "Drive torque: {} × {} × {} = {} {}·{} about the crankshaft.",
            d.engine_torque,
            d.first_gear,
            d.final_drive,
            sig(d.reaction(), 5),
            u.force(),
            u.length()
        ));
    }
}

fn responses_section(study: &PowertrainStudy, run: &PowertrainRun, md: &mut Markdown) {
    if run.responses.is_empty() {
        return;
    }
    md.heading("Forced response over rpm");
    let mut t = Table::new(&["excitation", "mount", "peak transmitted force", "at rpm"]);
    for r in &run.responses {
        for (i, m) in study.system.mounts.iter().enumerate() {
            let best = r
                .points
                .iter()
                .map(|p| (magnitude(&p.mount_forces[i]), p.rpm))
                .max_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((f, rpm)) = best {
                t.push(vec![
                    r.excitation.clone(),
                    m.name.clone(),
                    format!("{} {}", sig(f, 4), study.units.force()),
                    sig(rpm, 4),
                ]);
            }
        }
        md.image(
            &format!("{} transmitted force", r.excitation),
            &format!("response_{}.svg", r.excitation),
        );
    }
    md.para("Peaks are the largest grid value over the rpm range (a speed sweep, not a refined resonance).");
    md.table(&t);
}

/// The console summary: modes and dominant directions.
pub(super) fn console(study: &PowertrainStudy, run: &PowertrainRun) -> String {
    let mut t = Table::new(&["mode", "Hz", "dominant", "KED %"]);
    for (k, m) in run.modes.iter().enumerate() {
        t.push(vec![
            (k + 1).to_string(),
            sig(m.frequency_hz, 4),
            m.dominant.name().into(),
            sig(100.0 * m.ked[m.dominant.index()], 3),
        ]);
    }
    let _ = Direction::ALL;
    format!(
        "{}\n{}TRA {:.2}° from the crankshaft; nearest elastic axis {:.2}° from the TRA\n",
        study.name,
        t.to_text(),
        run.tra.angle_to_crankshaft_deg,
        run.tra_to_elastic.1
    )
}
