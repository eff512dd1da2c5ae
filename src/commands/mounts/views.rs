//! The carpets and the exact front of `optimise mounts` as files: carpet.csv, carpet.svg
//! (carpet_2.svg … for further carpets), pareto.csv, pareto.svg and their report sections.
//! Formatting only: nothing here calls into `optimise`.
//!
//! Neighbours: values from [`super::carpets`] and [`super::front`]; drawn with
//! `report::carpet` and `report::front_plot`.

use crate::model::response_unit_under;
use crate::optimise::problem::{Measure, MeasureKind};
use crate::report::carpet::{render_carpet, CarpetAxis, CarpetLimit, CarpetPlot};
use crate::report::front_plot::{render_front, FrontPlot};
use crate::report::markdown::Markdown;
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;
use crate::study::Study;

use super::super::JobError;
use super::optimality::constraint_unit;
use super::run::{CarpetRun, FrontRun, MountsRun};

/// A measure's unit: per unit of its load case's force at the reference frequency (or of its
/// road displacement).
pub fn measure_unit(study: &Study, m: &Measure) -> String {
    let unit = if m.road.is_some() {
        format!("{}/s², weighted", study.units.length())
    } else if m.normalise_static {
        "1 (× static)".to_string()
    } else {
        response_unit_under(
            study.units,
            &study.outputs[m.output],
            &study.load_cases[m.load_case],
        )
    };
    if m.load_case == 0 {
        unit
    } else {
        format!("{unit} of {}", study.load_cases[m.load_case].name)
    }
}

/// "peak of body_z over 10–20 Hz".
fn measure_text(study: &Study, m: &Measure) -> String {
    let kind = match m.kind {
        MeasureKind::Peak => "peak",
        MeasureKind::Rms => "RMS",
        MeasureKind::WeightedRms => "weighted RMS",
    };
    format!(
        "{kind} of {} over {}–{} Hz",
        study.outputs[m.output].name,
        sig(m.band_hz.0, 4),
        sig(m.band_hz.1, 4)
    )
}

const NO_FEASIBLE: &str = "no feasible design on the front: every ε point violates a constraint";

/// The carpets' and the front's files and report sections.
pub fn carpets_and_front(
    r: &MountsRun,
    out: &mut Artifacts,
    md: &mut Markdown,
) -> Result<(), JobError> {
    if !r.carpets.is_empty() {
        out.file("carpet.csv", carpet_csv(r).to_csv());
        md.heading("Carpets");
    }
    for (k, c) in r.carpets.iter().enumerate() {
        let name = if k == 0 {
            "carpet.svg".to_string()
        } else {
            format!("carpet_{}.svg", k + 1)
        };
        out.file(name.clone(), carpet_svg(r, c)?);
        md.image(&format!("carpet {}", k + 1), &name);
    }
    if let Some(f) = &r.pareto {
        front_files(r, f, out, md)?;
    }
    Ok(())
}

fn carpet_csv(r: &MountsRun) -> Table {
    let mut header: Vec<String> = vec!["x".into(), "y".into(), "objective".into()];
    header.extend(r.problem.constraints.iter().map(|k| k.name.clone()));
    header.extend(["feasible", "carpet", "shown"].map(String::from));
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let mut t = Table::new(&h);
    for (k, c) in r.carpets.iter().enumerate() {
        for (e, v) in c.evaluations.iter().zip(&c.shown) {
            let mut row = vec![
                num(e.x[c.spec.x]),
                num(e.x[c.spec.y]),
                num(e.objective.value),
            ];
            row.extend(e.constraints.iter().map(|k| num(k.value)));
            row.push(if e.feasible() { "1" } else { "0" }.into());
            row.push((k + 1).to_string());
            row.push(num(*v));
            t.push(row);
        }
    }
    t
}

fn carpet_svg(r: &MountsRun, c: &CarpetRun) -> Result<String, JobError> {
    let study = r.study;
    let (sx, sy) = (c.spec.x, c.spec.y);
    let axis = |i: usize| {
        let v = &r.problem.variables[i];
        CarpetAxis {
            label: format!("{} ({})", v.name, v.unit),
            lower: v.lower,
            upper: v.upper,
            log: v.log,
        }
    };
    let (ax, ay) = (axis(sx), axis(sy));
    let measure = c
        .spec
        .shows
        .as_ref()
        .unwrap_or(&r.problem.objective.measure);
    let value_label = format!(
        "{} ({})",
        study.outputs[measure.output].name,
        measure_unit(study, measure)
    );
    let limits: Vec<CarpetLimit> = r
        .problem
        .constraints
        .iter()
        .enumerate()
        .map(|(i, k)| {
            let first = &c.evaluations[0].constraints[i];
            CarpetLimit {
                label: format!(
                    "{} ≤ {} {}",
                    k.name,
                    sig(first.value + first.margin, 3),
                    constraint_unit(study, &k.kind)
                ),
                normalised: c
                    .evaluations
                    .iter()
                    .map(|e| e.constraints[i].normalised)
                    .collect(),
            }
        })
        .collect();
    let held: Vec<String> = r
        .problem
        .variables
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != sx && *i != sy)
        .map(|(i, v)| format!("{} = {} {}", v.name, sig(c.held_at[i], 4), v.unit))
        .collect();
    let caption = if held.is_empty() {
        "no other variables".to_string()
    } else {
        format!("other variables held at the optimum: {}", held.join(", "))
    };
    let title = format!(
        "{}: {} over {} × {}",
        study.name,
        measure_text(study, measure),
        r.problem.variables[sx].name,
        r.problem.variables[sy].name
    );
    let markers = vec![(
        c.as_built_unit.0,
        c.as_built_unit.1,
        study.as_built_label.clone(),
    )];
    Ok(render_carpet(&CarpetPlot {
        title: &title,
        caption: &caption,
        x: &ax,
        y: &ay,
        value_label: &value_label,
        resolution: c.spec.resolution,
        values: &c.shown,
        limits: &limits,
        optimum: c.optimum_unit,
        markers: &markers,
    })?)
}

fn front_files(
    r: &MountsRun,
    f: &FrontRun,
    out: &mut Artifacts,
    md: &mut Markdown,
) -> Result<(), JobError> {
    let study = r.study;
    let (m1, m2) = (&f.spec.first, &f.spec.second);
    let (u1, u2) = (
        measure_unit(study, &m1.measure),
        measure_unit(study, &m2.measure),
    );
    let mut header = vec![format!("{} [{u1}]", m1.name), format!("{} [{u2}]", m2.name)];
    header.extend(
        r.problem
            .variables
            .iter()
            .map(|v| format!("{} [{}]", v.name, v.unit)),
    );
    header.push("knee".into());
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let mut t = Table::new(&h);
    for (i, p) in f.front.iter().enumerate() {
        let mut row = vec![num(p.first), num(p.second)];
        row.extend(p.x.iter().map(|v| num(*v)));
        row.push(if f.knee == Some(i) { "1" } else { "0" }.into());
        t.push(row);
    }
    out.file("pareto.csv", t.to_csv());
    let cloud: Vec<(f64, f64, bool)> = f
        .cloud
        .iter()
        .map(|p| (p.first, p.second, p.feasible))
        .collect();
    let front: Vec<(f64, f64)> = f.front.iter().map(|p| (p.first, p.second)).collect();
    let x_label = format!("{}: {} ({u1})", m1.name, measure_text(study, &m1.measure));
    let y_label = format!("{}: {} ({u2})", m2.name, measure_text(study, &m2.measure));
    let caption = match (&f.hypervolume, f.conflicting) {
        (Some((hv, rf)), true) => format!(
            "{} front points by ε-constraint; hypervolume {} to the reference point ({}, {})",
            f.front.len(),
            sig(*hv, 4),
            sig(rf.0, 4),
            sig(rf.1, 4)
        ),
        _ => format!(
            "{} and {} do not conflict: one design minimises both",
            m1.name, m2.name
        ),
    };
    let title = format!("{}: {} against {}", study.name, m1.name, m2.name);
    let markers = vec![(
        f.as_built.first,
        f.as_built.second,
        study.as_built_label.clone(),
    )];
    out.file(
        "pareto.svg",
        render_front(&FrontPlot {
            title: &title,
            x_label: &x_label,
            y_label: &y_label,
            cloud: &cloud,
            front: &front,
            knee: f.knee,
            optimum: (f.optimum.first, f.optimum.second),
            markers: &markers,
            caption: &caption,
        })?,
    );
    md.heading(&format!("Front: {} against {}", m1.name, m2.name));
    md.para(&front_text(r, f));
    md.image("front", "pareto.svg");
    Ok(())
}

/// The front's line on stdout.
pub fn front_console(f: &FrontRun) -> String {
    let (m1, m2) = (&f.spec.first.name, &f.spec.second.name);
    if f.front.is_empty() {
        return format!("front {m1} vs {m2}: {NO_FEASIBLE}\n");
    }
    match (&f.hypervolume, f.conflicting) {
        (Some((hv, rf)), true) => format!(
            "front {m1} vs {m2}: {} optimal designs, {m1} {}–{}, {m2} {}–{}; hypervolume {} (reference {}, {})\n",
            f.front.len(),
            sig(f.front[0].first, 5),
            sig(f.front[f.front.len() - 1].first, 5),
            sig(f.front[f.front.len() - 1].second, 5),
            sig(f.front[0].second, 5),
            sig(*hv, 5),
            sig(rf.0, 5),
            sig(rf.1, 5)
        ),
        _ => format!(
            "front {m1} vs {m2}: the two measures do not conflict — one design minimises both ({m1} {}, {m2} {}); no front drawn\n",
            sig(f.front[0].first, 5),
            sig(f.front[0].second, 5)
        ),
    }
}

/// The front's paragraph in the report.
pub fn front_text(r: &MountsRun, f: &FrontRun) -> String {
    let (m1, m2) = (&f.spec.first, &f.spec.second);
    let design = |x: &[f64]| {
        r.problem
            .variables
            .iter()
            .zip(x)
            .map(|(v, x)| format!("{} = {}", v.name, sig(*x, 4)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if f.front.is_empty() {
        return format!("{}.", NO_FEASIBLE);
    }
    if !f.conflicting {
        let p = &f.front[0];
        return format!(
            "{} and {} do not conflict: their constrained optima coincide (within {} relative), \
             so there is no front to draw — one design minimises both: {} {}, {} {} at {}.",
            m1.name,
            m2.name,
            super::front::COINCIDE,
            m1.name,
            sig(p.first, 5),
            m2.name,
            sig(p.second, 5),
            design(&p.x)
        );
    }
    let (a, b) = (&f.front[0], &f.front[f.front.len() - 1]);
    let mut s = format!(
        "{} non-dominated designs, each the optimum of the constrained problem with {} ≤ ε \
         (augmented ε-constraint, {} ε values, {} solver evaluations). {} runs from {} (its own \
         optimum) to {} (at the {} optimum), {} from {} to {}.",
        f.front.len(),
        m2.name,
        f.spec.points,
        f.evaluations,
        m1.name,
        sig(a.first, 5),
        sig(b.first, 5),
        m2.name,
        m2.name,
        sig(a.second, 5),
        sig(b.second, 5)
    );
    if let Some((hv, rf)) = &f.hypervolume {
        s.push_str(&format!(
            " Hypervolume {} with the reference point ({} {}, {} {}) = the front's worst values + 10 % of its extent.",
            sig(*hv, 5),
            m1.name,
            sig(rf.0, 5),
            m2.name,
            sig(rf.1, 5)
        ));
    }
    match f.knee.map(|k| &f.front[k]) {
        Some(k) => s.push_str(&format!(
            " Knee (farthest from the line joining the extremes, both measures scaled to the front): {} {}, {} {}, at {}.",
            m1.name,
            sig(k.first, 4),
            m2.name,
            sig(k.second, 4),
            design(&k.x)
        )),
        None => s.push_str(" No knee: the front has fewer than three points or no extent."),
    }
    s
}
