//! `optimise simulate`: the time-domain response of the study's model to the input of its
//! `[simulation]` section (§4.1.2.1 drop test, a force history, or a road at speed, §8.1) →
//! simulation.csv and time-history plots like figs 4.22–4.28; a record longer than
//! [`LONG_RUN_SAMPLES`] is drawn as its running r.m.s. and its amplitude spectrum instead.
//!
//! [`run`] applies the command-line overrides and integrates ([`Simulated`], through
//! [`Study::simulate`] and `analysis::transient`); [`render`] writes the CSV and the plots.
//!
//! Neighbours: uses `analysis::road`, `analysis::spectra`, `analysis::transient`, `model`, `model::nonlinear`,
//! `report`, `report::svg`, `report::table`, `study`, `units`.

use crate::analysis::spectra::fft_spectrum;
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
    // The study loaded for every job; what only the integrator cannot do is refused here,
    // each message located when the study was read.
    let refused = &study.unsimulatable;
    let bushed = refused.bushed_case.as_ref().filter(|_| opts.case.is_none());
    if let Some(r) = refused.force_output.as_ref().or(bushed) {
        return Err(JobError::Study(r.error(&study.path)));
    }
    let mut sim = sim.clone();
    if let Some(d) = opts.duration {
        let samples = d * sim.sample_rate_hz;
        if !(d.is_finite() && (2.0..=5e6).contains(&samples)) {
            return Err(bad(
                study,
                format!(
                    "--duration: expected a record length in s of 2 to 5 000 000 samples at {} Hz ({} to {} s), found {d:e}",
                    sim.sample_rate_hz,
                    2.0 / sim.sample_rate_hz,
                    5e6 / sim.sample_rate_hz
                ),
            ));
        }
        sim.duration = d;
    }
    if let Some(name) = &opts.case {
        sim.case = study.case_named(name).map_err(|m| bad(study, m))?;
        let case = &study.cases[sim.case];
        if case.rates.iter().any(|r| r.series_stiffness.is_some()) {
            return Err(bad(
                study,
                format!(
                    "--case: case `{name}` has a damper on end bushes (series_stiffness); \
                     `simulate` does not integrate a Maxwell element, expected a case without one"
                ),
            ));
        }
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
            "drop test: modified step to {} {} at t = {} s, rise {} s",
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

/// A finished time-domain run.
pub struct Simulated {
    /// The `[simulation]` section with the command-line overrides applied.
    pub sim: Simulation,
    /// The record.
    pub record: TransientRecord,
    /// Connectors whose rate switches below a frequency in the run's case (the run uses the
    /// rate above the switch).
    pub switched: Vec<String>,
}

/// Integrate the study's model under its `[simulation]` section and `opts`.
pub fn run(study: &Study, opts: &SimulateOptions) -> Result<Simulated, JobError> {
    let sim = setup(study, opts)?;
    let switched = study.cases[sim.case]
        .rates
        .iter()
        .zip(&study.network.connectors)
        .filter(|(r, _)| r.below.is_some())
        .map(|(_, c)| c.name.clone())
        .collect();
    let record = study.simulate(&sim)?;
    Ok(Simulated {
        sim,
        record,
        switched,
    })
}

/// Run the job.
/// `simulate --load-case NAME`: refused. A `[[load_cases]]` entry (a force law, or a road
/// per unit displacement with its delay as a phase) is a frequency-domain right-hand side;
/// the time-domain road is `[simulation.road]`, which integrates the same two-tyre delay.
pub fn refuse_simulate_load_case(study: &Study, name: &str) -> JobError {
    if let Err(unknown) = study.load_case_named(name) {
        return JobError::Argument(unknown);
    }
    JobError::Argument(format!(
        "--load-case {name}: simulate integrates the study's [simulation] input in time, not a \
         [[load_cases]] entry (those are frequency-domain inputs for frf, mounts and the \
         measures); for the road in time give [simulation.road] with front, rear, wheelbase \
         and speed_mph or speed_kmh"
    ))
}

pub fn simulate(study: &Study, opts: &SimulateOptions) -> Result<Artifacts, JobError> {
    render(study, &run(study, opts)?)
}

/// The files, warnings and console text of a run.
pub fn render(study: &Study, s: &Simulated) -> Result<Artifacts, JobError> {
    let mut out = Artifacts::default();
    if !s.switched.is_empty() {
        out.warnings.push(format!(
            "case `{}`: {} switch rate below a frequency; a time-domain run uses the rate above the switch (model the low-velocity slope with a damping_curve)",
            study.cases[s.sim.case].name,
            s.switched.join(", ")
        ));
    }
    out.file("simulation.csv", table(study, &s.record).to_csv());
    for (name, svg) in plots(study, s)? {
        out.file(name, svg);
    }
    out.console = console(study, s);
    Ok(out)
}

/// One time-history plot per channel: (file name, SVG).
fn plots(study: &Study, s: &Simulated) -> Result<Vec<(String, String)>, JobError> {
    let (sim, record) = (&s.sim, &s.record);
    let force_label = match sim.input {
        TransientInput::Road(_) => "front wheel dynamic contact force",
        _ => "force at the tyre/road interface",
    };
    let title = format!("{}: {}", study.name, describe(study, sim));
    let mut plots = vec![(
        "simulation_force.svg".to_string(),
        format!("{force_label}, {}", study.units.force()),
        &record.force,
    )];
    for (probe, values) in study.outputs.iter().zip(&record.outputs) {
        let unit = quantity_unit(study.units, probe);
        plots.push((
            format!("simulation_{}.svg", probe.name),
            format!("{} {}, {unit}", probe.name, probe.quantity.name()),
            values,
        ));
    }
    let case = &study.cases[sim.case].name;
    let long = record.time.len() > LONG_RUN_SAMPLES;
    let mut files = Vec::with_capacity(plots.len() * 2);
    for (name, y_label, values) in plots {
        if long {
            files.extend(long_run_plots(
                &title,
                case,
                &name,
                &y_label,
                &record.time,
                values,
            )?);
            continue;
        }
        let series = [Series {
            label: case.clone(),
            points: record
                .time
                .iter()
                .copied()
                .zip(values.iter().copied())
                .collect(),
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
        files.push((name, svg));
    }
    Ok(files)
}

/// Records longer than this many samples (6¼ s at the thesis's 320 Hz) are drawn as a
/// running r.m.s. and a spectrum: a time history of a long road run is a solid band.
const LONG_RUN_SAMPLES: usize = 2000;
/// Window of the running r.m.s., s (ISO 2631-1 §6.3.2's integration time τ = 1 s).
const RMS_WINDOW_S: f64 = 1.0;
/// Points drawn of a running r.m.s. or a spectrum, at most.
const MAX_PLOT_POINTS: usize = 2000;

/// A long record's two plots: `name` with the running r.m.s. (and the whole record's r.m.s.)
/// against time, and `name`'s `_spectrum.svg` with the one-sided amplitude spectrum.
fn long_run_plots(
    title: &str,
    case: &str,
    name: &str,
    y_label: &str,
    time: &[f64],
    values: &[f64],
) -> Result<Vec<(String, String)>, JobError> {
    let n = values.len();
    let dt = (time[n - 1] - time[0]) / (n - 1) as f64;
    let window = ((RMS_WINDOW_S / dt).round() as usize).clamp(1, n);
    // Running sums of squares: the r.m.s. of the window ending at each sample in O(1).
    let mut squares = Vec::with_capacity(n + 1);
    squares.push(0.0);
    for v in values {
        squares.push(squares.last().copied().unwrap_or(0.0) + v * v);
    }
    let step = n.div_ceil(MAX_PLOT_POINTS).max(1);
    let running: Vec<(f64, f64)> = (window..=n)
        .step_by(step)
        .map(|end| {
            let ms = (squares[end] - squares[end - window]) / window as f64;
            (time[end - 1], ms.max(0.0).sqrt())
        })
        .collect();
    let whole = (squares[n] / n as f64).sqrt();
    let ends = [time[0], time[n - 1]];
    let series = [
        Series {
            label: format!("{case}: running r.m.s. over {RMS_WINDOW_S} s"),
            points: running,
        },
        Series {
            label: format!("whole record: {}", sig(whole, 4)),
            points: ends.iter().map(|&t| (t, whole)).collect(),
        },
    ];
    let rms_label = format!("r.m.s. of {y_label}");
    let rms = render_line_plot(&LinePlot {
        title,
        x_label: "time, s",
        y_label: &rms_label,
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series: &series,
        markers: &[],
    })?;
    let spectrum = [Series {
        label: case.to_string(),
        points: amplitude_spectrum(values, dt),
    }];
    let amp_label = format!("amplitude of {y_label}");
    let spec = render_line_plot(&LinePlot {
        title,
        x_label: "frequency, Hz",
        y_label: &amp_label,
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series: &spectrum,
        markers: &[],
    })?;
    let stem = name.strip_suffix(".svg").unwrap_or(name);
    Ok(vec![
        (name.to_string(), rms),
        (format!("{stem}_spectrum.svg"), spec),
    ])
}

/// One-sided amplitude spectrum of the mean-removed record (2|X_k|/N, the amplitude of a
/// sine at bin k), bins above 0 Hz; more than [`MAX_PLOT_POINTS`] bins are merged into
/// log-spaced bands, each the r.m.s. of its bins' amplitudes.
fn amplitude_spectrum(values: &[f64], dt: f64) -> Vec<(f64, f64)> {
    let n = values.len();
    let mean = values.iter().sum::<f64>() / n as f64;
    let centred: Vec<f64> = values.iter().map(|v| v - mean).collect();
    let mut planner = rustfft::FftPlanner::new();
    // Scaled by δt: divide by N·δt for the DFT's X_k / N.
    let bins = fft_spectrum(&centred, dt, n, &mut planner);
    let df = 1.0 / (n as f64 * dt);
    let amp: Vec<(f64, f64)> = bins
        .iter()
        .enumerate()
        .skip(1)
        .map(|(k, c)| (k as f64 * df, 2.0 * c.norm() / (n as f64 * dt)))
        .collect();
    if amp.len() <= MAX_PLOT_POINTS {
        return amp;
    }
    let (lo, hi) = (amp[0].0, amp[amp.len() - 1].0);
    let bands = MAX_PLOT_POINTS / 2;
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(bands);
    let mut i = 0;
    for b in 1..=bands {
        let edge = lo * (hi / lo).powf(b as f64 / bands as f64);
        let start = i;
        while i < amp.len() && amp[i].0 <= edge {
            i += 1;
        }
        if i > start {
            let band = &amp[start..i];
            let ms = band.iter().map(|p| p.1 * p.1).sum::<f64>() / band.len() as f64;
            let f = (band[0].0 * band[band.len() - 1].0).sqrt();
            out.push((f, ms.sqrt()));
        }
    }
    out
}

/// The console's summary: each channel's range and how long each tyre left the road.
fn console(study: &Study, s: &Simulated) -> String {
    let (sim, record) = (&s.sim, &s.record);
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
    format!(
        "{}: case `{}`, {}; {} samples at {} Hz (Dormand–Prince 5(4), rtol {:e})\n{}{}",
        study.name,
        study.cases[sim.case].name,
        describe(study, sim),
        record.time.len(),
        sim.sample_rate_hz,
        sim.relative_tolerance,
        console.to_text(),
        airborne
            .iter()
            .map(|a| format!("{a}\n"))
            .collect::<String>()
    )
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
