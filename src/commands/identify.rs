//! `optimise identify`: transfer mobility from recorded transients (§3.6, §4.1.2.2) →
//! frf.csv (with coherence), peaks.csv (every interior peak: half-power damping where it is
//! defined, else a single-mode fit or "undefined" with the reason; corrected for an exponential
//! window) and one SVG per response, overlaid on the study's model when one is given
//! (figs 4.29–4.32 against figs 3.5–3.10).
//!
//! [`run`] reads the records, estimates H and sweeps the model ([`Identified`]); [`render`]
//! writes the tables and plots. Below: `analysis::identify` (the estimators), `record` (the
//! CSV reader).
//!
//! Neighbours: uses `analysis::frf`, `analysis::identify`, `record`, `report`, `report::svg`,
//! `report::table`, `study`.

use std::path::PathBuf;

use nalgebra::Complex;

use crate::analysis::frf::FrfEngine;
use crate::analysis::identify::{
    identified_peaks, identify as estimate, low_force_warning, shallow_maxima, Channels,
    DampingMethod, Estimate, Estimator, IdentifiedPeak, Settings,
};
use crate::record::read_columns;
use crate::report::svg::{render_line_plot, LinePlot, Series};
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;
use crate::study::{Study, StudyError};

use super::JobError;

/// One response channel and the study output it is compared with.
#[derive(Clone, Debug, PartialEq)]
pub struct ResponseColumn {
    /// Column name in the records.
    pub column: String,
    /// Study output name (defaults to the column name).
    pub output: Option<String>,
}

/// What to identify from which files.
#[derive(Clone, Debug, PartialEq)]
pub struct IdentifyOptions {
    /// Record files (CSV); several are averaged (H1/H2).
    pub records: Vec<PathBuf>,
    /// Time column.
    pub time: String,
    /// Force column.
    pub force: String,
    /// Response columns.
    pub responses: Vec<ResponseColumn>,
    /// Estimation settings.
    pub settings: Settings,
    /// Name of the averaged estimate (the `case` column); a single record's stem by default.
    pub name: Option<String>,
    /// Only this case of the study in the overlay.
    pub case: Option<String>,
}

/// A model's |H| over the identified frequencies under one case: (case name, points).
pub type ModelCurve = (String, Vec<(f64, f64)>);

/// One response channel's result.
pub struct IdentifiedResponse {
    /// The output's name (the study output, or the column).
    pub label: String,
    /// Every peak of the measured |H|, each with its damping where defined.
    pub peaks: Vec<IdentifiedPeak>,
    /// Interior maxima less than 3 dB above their surroundings (ripple), not counted as peaks.
    pub shallow_maxima: usize,
    /// The model's |H| over the same frequencies, per case: (case name, points).
    pub model: Vec<ModelCurve>,
    /// Unit of |H|: the study output's response per unit force when the column is a study
    /// output (the records are then in the study's units), else the records' own units.
    pub unit: String,
}

/// Everything `identify` found.
pub struct Identified {
    /// The `case` column: the estimate's name.
    pub name: String,
    /// `ratio` (one record), `h1` or `h2`.
    pub estimator: &'static str,
    /// Record names, in order.
    pub records: Vec<String>,
    /// The estimate.
    pub estimate: Estimate,
    /// Per response column.
    pub responses: Vec<IdentifiedResponse>,
}

/// Settings a user can get wrong that clap cannot check.
fn check_settings(s: &Settings) -> Result<(), JobError> {
    if s.band.1 <= s.band.0 || s.band.0 < 0.0 || !s.band.1.is_finite() {
        return Err(JobError::Argument(format!(
            "--band: expected 0 ≤ START < STOP, found {}:{}",
            s.band.0, s.band.1
        )));
    }
    let fraction = s.min_force_fraction;
    if !(fraction.is_finite() && (0.0..1.0).contains(&fraction)) {
        return Err(JobError::Argument(format!(
            "--min-force-fraction: expected a fraction of the force spectrum's peak, 0 ≤ value < 1 (0 keeps every bin), found {fraction}"
        )));
    }
    if let Some(tau) = s.exponential_tau {
        if !(tau.is_finite() && tau > 0.0) {
            return Err(JobError::Argument(format!(
                "--exp-window: expected a positive time constant in s, found {tau}"
            )));
        }
    }
    Ok(())
}

/// An exponential window shorter than a sample step zeroes every sample after the first and
/// its damping correction 1/(τω) runs to infinity: τ must span at least one step of each record.
fn check_window(s: &Settings, records: &[Channels]) -> Result<(), JobError> {
    let (Some(tau), Some(r)) = (
        s.exponential_tau,
        records.iter().max_by(|a, b| a.dt.total_cmp(&b.dt)),
    ) else {
        return Ok(());
    };
    if tau < r.dt {
        return Err(JobError::Argument(format!(
            "--exp-window: expected a time constant of at least one sample step ({} s in `{}`), found {tau:e} s",
            r.dt, r.name
        )));
    }
    Ok(())
}

/// The records' time, force and response columns, each checked for even sampling.
fn read_records(opts: &IdentifyOptions) -> Result<Vec<Channels>, JobError> {
    let mut columns: Vec<&str> = vec![&opts.time, &opts.force];
    columns.extend(opts.responses.iter().map(|r| r.column.as_str()));
    let mut records = Vec::with_capacity(opts.records.len());
    for path in &opts.records {
        let cols = read_columns(path, &columns, opts.settings.mean_samples + 2)?;
        let dt = cols.even_step(0)?;
        records.push(Channels {
            name: path
                .file_stem()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "record".into()),
            dt,
            force: cols.values[1].clone(),
            responses: cols.values[2..].to_vec(),
        });
    }
    Ok(records)
}

/// The study output each response is compared with (each must name one when there is a
/// study to compare with).
fn model_outputs(
    opts: &IdentifyOptions,
    study: Option<&Study>,
) -> Result<Vec<Option<usize>>, JobError> {
    let Some(st) = study else {
        return Ok(vec![None; opts.responses.len()]);
    };
    opts.responses
        .iter()
        .map(|r| {
            let name = r.output.as_deref().unwrap_or(&r.column);
            st.outputs.iter().position(|o| o.name == name).map(Some).ok_or_else(|| {
                let names: Vec<String> = st.outputs.iter().map(|o| format!("`{}`", o.name)).collect();
                JobError::Argument(format!(
                    "--response {}: `{name}` is not an output of {}; the outputs are {} (write COLUMN=OUTPUT to pair them)",
                    r.column,
                    st.path.display(),
                    names.join(", ")
                ))
            })
        })
        .collect()
}

/// The study cases drawn: `--case`, or all of them.
fn model_cases(opts: &IdentifyOptions, study: Option<&Study>) -> Result<Vec<usize>, JobError> {
    Ok(match (study, &opts.case) {
        (Some(st), Some(name)) => vec![st.case_named(name).map_err(|message| {
            JobError::Study(StudyError::Model {
                path: st.path.clone(),
                message,
            })
        })?],
        (Some(st), None) => (0..st.cases.len()).collect(),
        (None, _) => Vec::new(),
    })
}

/// |H| of study output `output` under each of `cases` at `frequencies`.
fn model_curves(
    st: &Study,
    output: usize,
    cases: &[usize],
    frequencies: &[f64],
) -> Result<Vec<ModelCurve>, JobError> {
    let m = st.model();
    let load = m.unit_load_vector(&st.network, st.load.at);
    let probe = [st.outputs[output].clone()];
    let mut curves = Vec::with_capacity(cases.len());
    for &c in cases {
        let engine = FrfEngine::new(&m, &st.network, &st.cases[c], &load, &probe);
        let resp: Vec<Vec<Complex<f64>>> = engine.sweep(frequencies)?;
        let curve: Vec<(f64, f64)> = frequencies
            .iter()
            .zip(&resp)
            .map(|(&f, h)| (f, h[0].norm()))
            .collect();
        curves.push((st.cases[c].name.clone(), curve));
    }
    Ok(curves)
}

/// Identify the transfer mobilities; `study` adds the model's to compare with.
pub fn run(opts: &IdentifyOptions, study: Option<&Study>) -> Result<Identified, JobError> {
    let s = &opts.settings;
    check_settings(s)?;
    let records = read_records(opts)?;
    check_window(s, &records)?;
    let outputs = model_outputs(opts, study)?;
    let cases = model_cases(opts, study)?;
    let est = estimate(&records, s).map_err(|e| JobError::Argument(e.to_string()))?;
    let name = opts.name.clone().unwrap_or_else(|| {
        if records.len() == 1 {
            records[0].name.clone()
        } else {
            "average".into()
        }
    });
    let estimator = match (records.len(), s.estimator) {
        (1, _) => "ratio",
        (_, Estimator::H1) => "h1",
        (_, Estimator::H2) => "h2",
    };
    let kept: Vec<usize> = (0..est.frequencies_hz.len())
        .filter(|&k| !est.low_force[k])
        .collect();
    let kept_f: Vec<f64> = kept.iter().map(|&k| est.frequencies_hz[k]).collect();
    let mut responses = Vec::with_capacity(opts.responses.len());
    for (o, r) in opts.responses.iter().enumerate() {
        let kept_h: Vec<Complex<f64>> = kept.iter().map(|&k| est.h[o][k]).collect();
        let model = match (study, outputs[o]) {
            (Some(st), Some(i)) => model_curves(st, i, &cases, &est.frequencies_hz)?,
            _ => Vec::new(),
        };
        let unit = match (study, outputs[o]) {
            (Some(st), Some(i)) => crate::model::response_unit(st.units, &st.outputs[i]),
            _ => format!("{} units per {} unit", r.column, opts.force),
        };
        responses.push(IdentifiedResponse {
            unit,
            label: r.output.clone().unwrap_or_else(|| r.column.clone()),
            peaks: identified_peaks(&kept_f, &kept_h, s.exponential_tau),
            shallow_maxima: shallow_maxima(&kept_h),
            model,
        });
    }
    Ok(Identified {
        name,
        estimator,
        records: records.into_iter().map(|r| r.name).collect(),
        estimate: est,
        responses,
    })
}

/// Run the job; `study` adds the model's transfer mobility to the plots.
pub fn identify(opts: &IdentifyOptions, study: Option<&Study>) -> Result<Artifacts, JobError> {
    render(&run(opts, study)?, &opts.settings)
}

/// frf.csv: every response at every frequency, with coherence (empty where undefined: one
/// record) and the `low_force` flag.
fn frf_table(id: &Identified) -> Table {
    let est = &id.estimate;
    let mut frf = Table::new(&[
        "case",
        "output",
        "frequency_hz",
        "magnitude",
        "phase_deg",
        "coherence",
        "estimator",
        "low_force",
    ]);
    for (o, r) in id.responses.iter().enumerate() {
        for (k, &f) in est.frequencies_hz.iter().enumerate() {
            let h = est.h[o][k];
            frf.push(vec![
                id.name.clone(),
                r.label.clone(),
                num(f),
                num(h.norm()),
                num(h.arg().to_degrees()),
                est.coherence
                    .as_ref()
                    .map_or_else(String::new, |g| num(g[o][k])),
                id.estimator.into(),
                est.low_force[k].to_string(),
            ]);
        }
    }
    frf
}

/// A damping ratio as the tables print it: empty when undefined.
fn ratio(x: Option<f64>) -> String {
    x.map_or_else(String::new, num)
}

/// peaks.csv (every interior peak; added columns `damping_method, natural_frequency_hz,
/// note`) and the console's table of each response's largest peak — a response without an
/// interior peak in the band says so, none is left out — with the notes of the peaks whose
/// damping is not half power.
fn peak_tables(id: &Identified) -> (Table, Table, Vec<String>) {
    let mut peaks = Table::new(&[
        "case",
        "output",
        "frequency_hz",
        "magnitude",
        "damping_ratio",
        "measured_damping_ratio",
        "damping_method",
        "natural_frequency_hz",
        "note",
    ]);
    let mut console = Table::new(&["output", "peak Hz", "|H|", "damping ratio", "model Hz"]);
    let mut notes = Vec::new();
    for r in &id.responses {
        for p in &r.peaks {
            peaks.push(vec![
                id.name.clone(),
                r.label.clone(),
                num(p.frequency_hz),
                num(p.magnitude),
                ratio(p.damping_ratio),
                ratio(p.measured_damping_ratio),
                p.method.name().into(),
                ratio(p.natural_frequency_hz),
                p.note.clone(),
            ]);
        }
        let model_peak = r
            .model
            .first()
            .and_then(|(_, curve)| curve.iter().max_by(|a, b| a.1.total_cmp(&b.1)))
            .map(|p| sig(p.0, 3))
            .unwrap_or_default();
        if r.shallow_maxima > 0 {
            notes.push(format!(
                "{}: {} local maxima less than 3 dB above their surroundings (ripple) are not counted as peaks",
                r.label, r.shallow_maxima
            ));
        }
        let Some(p) = r
            .peaks
            .iter()
            .max_by(|a, b| a.magnitude.total_cmp(&b.magnitude))
        else {
            console.push(vec![
                r.label.clone(),
                "no peak in the band".into(),
                String::new(),
                String::new(),
                model_peak,
            ]);
            continue;
        };
        let damping = match (p.method, p.damping_ratio) {
            (DampingMethod::HalfPower, Some(z)) => sig(z, 3),
            (DampingMethod::SingleModeFit, Some(z)) => format!("{} (single-mode fit)", sig(z, 3)),
            _ => "undefined".into(),
        };
        if p.method != DampingMethod::HalfPower {
            notes.push(format!(
                "{} peak at {} Hz: {}",
                r.label,
                sig(p.frequency_hz, 4),
                p.note
            ));
        }
        console.push(vec![
            r.label.clone(),
            sig(p.frequency_hz, 4),
            sig(p.magnitude, 4),
            damping,
            model_peak,
        ]);
    }
    (peaks, console, notes)
}

/// One response's plot: measured |H| and the model's per case.
fn response_plot(id: &Identified, o: usize, tau: Option<f64>) -> Result<String, JobError> {
    let r = &id.responses[o];
    let est = &id.estimate;
    let mut series = vec![Series {
        label: format!("{} (measured)", id.name),
        points: est
            .frequencies_hz
            .iter()
            .zip(&est.h[o])
            .zip(&est.low_force)
            .filter(|(_, &low)| !low)
            .map(|((&f, h), _)| (f, h.norm()))
            .collect(),
    }];
    for (case, curve) in &r.model {
        series.push(Series {
            label: format!("model: {case}"),
            points: curve.clone(),
        });
    }
    let label = &r.label;
    let mut title = match tau {
        Some(tau) => format!("{label}: identified transfer mobility (exponential window τ = {tau} s adds 1/(τω) to each damping ratio)"),
        None => format!("{label}: identified transfer mobility"),
    };
    let dropped = est.low_force.iter().filter(|&&l| l).count();
    if dropped > 0 {
        title.push_str(&format!(" ({dropped} low-force frequencies not drawn)"));
    }
    Ok(render_line_plot(&LinePlot::frequency_response(
        &title,
        &format!("|{label}|, {}", r.unit),
        &series,
        &[],
    ))?)
}

/// The files and console text of an identification run with settings `s`.
pub fn render(id: &Identified, s: &Settings) -> Result<Artifacts, JobError> {
    let est = &id.estimate;
    let mut out = Artifacts {
        warnings: est.warnings.clone(),
        ..Artifacts::default()
    };
    for (o, r) in id.responses.iter().enumerate() {
        out.file(
            format!("identify_{}.svg", r.label),
            response_plot(id, o, s.exponential_tau)?,
        );
    }
    let (peaks, console, notes) = peak_tables(id);
    out.file("frf.csv", frf_table(id).to_csv());
    out.file("peaks.csv", peaks.to_csv());
    let treated: Vec<String> = id
        .records
        .iter()
        .zip(&est.stepped)
        .map(|(r, st)| {
            format!(
                "{r} ({})",
                if *st {
                    "step: differenced"
                } else {
                    "transient"
                }
            )
        })
        .collect();
    out.console = format!(
        "identified {} response(s) from {} record(s): {}; {} frequencies in {}–{} Hz{}\n{}",
        id.responses.len(),
        id.records.len(),
        treated.join(", "),
        est.frequencies_hz.len(),
        s.band.0,
        s.band.1,
        if est.coherence.is_none() {
            "; coherence undefined (one record)"
        } else {
            ""
        },
        console.to_text()
    );
    for n in notes {
        out.console.push_str(&format!("note: {n}\n"));
    }
    if let Some(w) = low_force_warning(&est.frequencies_hz, &est.low_force, s.min_force_fraction) {
        out.console.push_str(&format!("note: {w}\n"));
    }
    Ok(out)
}
