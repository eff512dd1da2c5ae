//! `optimise simulate`: the time-domain response of the study's model to the input of its
//! `[simulation]` section (§4.1.2.1 drop test, a force history, or a road at speed, §8.1) →
//! simulation.csv and time-history plots like figs 4.22–4.28.

use crate::analysis::transient::{road_fade_in, TransientRecord};
use crate::model::nonlinear::{RoadSurface, Simulation, TransientInput};
use crate::model::Probe;
use crate::report::svg::{render_line_plot, LinePlot, Scale, Series};
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;
use crate::study::{Study, StudyError};
use crate::units::UnitSystem;

use super::JobError;

/// Command-line overrides of the study's `[simulation]` section.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SimulateOptions {
    /// Record length, s.
    pub duration: Option<f64>,
    /// Damping case by name.
    pub case: Option<String>,
    /// Seed of an ISO 8608 road.
    pub seed: Option<u64>,
}

fn bad(study: &Study, message: String) -> JobError {
    JobError::Study(StudyError::Model {
        path: study.path.clone(),
        message,
    })
}

fn setup(study: &Study, opts: &SimulateOptions) -> Result<Simulation, JobError> {
    let Some(sim) = &study.simulation else {
        return Err(bad(
            study,
            "the study has no [simulation] section: add one with an input ([simulation.drop], [simulation.force_history] or [simulation.road]; see the README)".into(),
        ));
    };
    let mut sim = sim.clone();
    if let Some(d) = opts.duration {
        if !(d.is_finite() && d > 0.0 && d * sim.sample_rate_hz <= 5e6) {
            return Err(bad(
                study,
                format!("--duration: expected a positive record length in s (at most 5 000 000 samples), found {d}"),
            ));
        }
        sim.duration = d;
    }
    if let Some(name) = &opts.case {
        sim.case = study.case_named(name).map_err(|m| bad(study, m))?;
    }
    if let Some(seed) = opts.seed {
        match &mut sim.input {
            TransientInput::Road(r) => match &mut r.surface {
                RoadSurface::Iso8608 { seed: s, .. } => *s = seed,
                RoadSurface::Profile(_) => {
                    return Err(bad(
                        study,
                        "--seed: the road is a profile file, not an ISO 8608 class".into(),
                    ))
                }
            },
            _ => {
                return Err(bad(
                    study,
                    "--seed applies to an ISO 8608 road input only".into(),
                ))
            }
        }
    }
    Ok(sim)
}

fn describe(study: &Study, sim: &Simulation) -> String {
    let u = study.units;
    match &sim.input {
        TransientInput::Drop(s) => format!(
            "drop test (§4.1.2.1): modified step to {} {} at t = {} s, rise {} s",
            s.level,
            u.force(),
            s.start,
            s.rise_time
        ),
        TransientInput::Force(h) => format!("force history of {} points", h.x.len()),
        TransientInput::Road(r) => {
            let surface = match &r.surface {
                RoadSurface::Iso8608 { class, seed } => format!(
                    "ISO 8608 class {} road (seed {seed})",
                    crate::analysis::road::CLASSES[*class]
                ),
                RoadSurface::Profile(p) => format!("road profile of {} points", p.x.len()),
            };
            format!(
                "{surface} at {} {}/s, faded in over {} s",
                sig(r.speed, 4),
                u.length(),
                road_fade_in(sim.duration)
            )
        }
    }
}

/// Run the job.
pub fn simulate(study: &Study, opts: &SimulateOptions) -> Result<Artifacts, JobError> {
    let sim = setup(study, opts)?;
    let switched: Vec<&str> = study.cases[sim.case]
        .rates
        .iter()
        .zip(&study.network.connectors)
        .filter(|(r, _)| r.below.is_some())
        .map(|(_, c)| c.name.as_str())
        .collect();
    let record = study.simulate(&sim)?;
    let mut out = Artifacts::default();
    if !switched.is_empty() {
        out.warnings.push(format!(
            "case `{}`: {} switch rate below a frequency; a time-domain run uses the rate above the switch (model the low-velocity slope with a damping_curve)",
            study.cases[sim.case].name,
            switched.join(", ")
        ));
    }
    out.file("simulation.csv", table(study, &record).to_csv());
    let force_label = match sim.input {
        TransientInput::Road(_) => "front wheel dynamic contact force",
        _ => "force at the tyre/road interface",
    };
    let title = format!("{}: {}", study.name, describe(study, &sim));
    let mut plots = vec![(
        "simulation_force.svg".to_string(),
        format!("{force_label}, {}", study.units.force()),
        record.force.clone(),
    )];
    for (probe, values) in study.outputs.iter().zip(&record.outputs) {
        let unit = quantity_unit(study.units, probe);
        plots.push((
            format!("simulation_{}.svg", probe.name),
            format!("{} {}, {unit}", probe.name, probe.quantity.name()),
            values.clone(),
        ));
    }
    for (name, y_label, values) in plots {
        let series = [Series {
            label: study.cases[sim.case].name.clone(),
            points: record.time.iter().copied().zip(values).collect(),
        }];
        let svg = render_line_plot(&LinePlot {
            title: &title,
            x_label: "time, s",
            y_label: &y_label,
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            series: &series,
            markers: &[],
        })?;
        out.file(name, svg);
    }
    let mut console = Table::new(&["channel", "min", "max", "unit"]);
    let mut add = |name: &str, v: &[f64], unit: String| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        console.push(vec![name.to_string(), sig(lo, 4), sig(hi, 4), unit]);
    };
    add("force", &record.force, study.units.force().to_string());
    for (probe, v) in study.outputs.iter().zip(&record.outputs) {
        add(&probe.name, v, quantity_unit(study.units, probe));
    }
    let mut airborne = Vec::new();
    for (name, contact) in &record.contact {
        add(
            &format!("{name}_contact"),
            contact,
            study.units.force().to_string(),
        );
        let off = contact.iter().filter(|c| **c <= 0.0).count();
        if off > 0 {
            airborne.push(format!(
                "{name} left the road for {:.3} s",
                off as f64 / sim.sample_rate_hz
            ));
        }
    }
    out.console = format!(
        "{}: case `{}`, {}; {} samples at {} Hz (Dormand–Prince 5(4), rtol {:e})\n{}{}",
        study.name,
        study.cases[sim.case].name,
        describe(study, &sim),
        record.time.len(),
        sim.sample_rate_hz,
        sim.relative_tolerance,
        console.to_text(),
        airborne
            .iter()
            .map(|a| format!("{a}\n"))
            .collect::<String>()
    );
    Ok(out)
}

fn table(study: &Study, record: &TransientRecord) -> Table {
    let mut header = vec!["time".to_string(), "force".to_string()];
    header.extend(study.outputs.iter().map(|p| p.name.clone()));
    header.extend(record.contact.iter().map(|(n, _)| format!("{n}_contact")));
    let refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut t = Table::new(&refs);
    for (i, &time) in record.time.iter().enumerate() {
        let mut row = vec![num(time), num(record.force[i])];
        row.extend(record.outputs.iter().map(|o| num(o[i])));
        row.extend(record.contact.iter().map(|(_, c)| num(c[i])));
        t.push(row);
    }
    t
}

/// Unit of an output's own quantity (not per force): in, in/s, in/s², rad ….
pub fn quantity_unit(units: UnitSystem, probe: &Probe) -> String {
    let base = if probe.is_rotation() {
        "rad"
    } else {
        units.length()
    };
    match probe.quantity.order() {
        0 => base.to_string(),
        1 => format!("{base}/s"),
        _ => format!("{base}/s²"),
    }
}
