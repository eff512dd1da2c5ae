//! `optimise identify`: transfer mobility from recorded transients (§3.6, §4.1.2.2) →
//! frf.csv (with coherence), peaks.csv (half-power damping, corrected for an exponential
//! window) and one SVG per response, overlaid on the study's model when one is given
//! (figs 4.29–4.32 against figs 3.5–3.10).

use std::path::PathBuf;

use nalgebra::Complex;

use crate::analysis::frf::FrfEngine;
use crate::analysis::identify::{
    half_power_peaks, identify as estimate, Channels, Estimator, Settings,
};
use crate::record::read_columns;
use crate::report::svg::{render_line_plot, LinePlot, Scale, Series};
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

/// Run the job; `study` adds the model's transfer mobility to the plots.
pub fn identify(opts: &IdentifyOptions, study: Option<&Study>) -> Result<Artifacts, JobError> {
    let s = &opts.settings;
    if s.band.1 <= s.band.0 || s.band.0 < 0.0 || !s.band.1.is_finite() {
        return Err(JobError::Argument(format!(
            "--band: expected 0 ≤ START < STOP, found {}:{}",
            s.band.0, s.band.1
        )));
    }
    if let Some(tau) = s.exponential_tau {
        if !(tau.is_finite() && tau > 0.0) {
            return Err(JobError::Argument(format!(
                "--exp-window: expected a positive time constant in s, found {tau}"
            )));
        }
    }
    let mut columns: Vec<&str> = vec![&opts.time, &opts.force];
    columns.extend(opts.responses.iter().map(|r| r.column.as_str()));
    let mut records = Vec::with_capacity(opts.records.len());
    for path in &opts.records {
        let cols = read_columns(path, &columns, s.mean_samples + 2)?;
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
    // Each response must name a study output when there is a study to compare with.
    let model_outputs: Vec<Option<usize>> = match study {
        Some(st) => opts
            .responses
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
            .collect::<Result<_, _>>()?,
        None => vec![None; opts.responses.len()],
    };
    let cases: Vec<usize> = match (study, &opts.case) {
        (Some(st), Some(name)) => vec![st.case_named(name).map_err(|message| {
            JobError::Study(StudyError::Model {
                path: st.path.clone(),
                message,
            })
        })?],
        (Some(st), None) => (0..st.cases.len()).collect(),
        (None, _) => Vec::new(),
    };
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
    let mut frf = Table::new(&[
        "case",
        "output",
        "frequency_hz",
        "magnitude",
        "phase_deg",
        "coherence",
        "estimator",
    ]);
    let mut peaks = Table::new(&[
        "case",
        "output",
        "frequency_hz",
        "magnitude",
        "damping_ratio",
        "measured_damping_ratio",
    ]);
    let mut console = Table::new(&["output", "peak Hz", "|H|", "damping ratio", "model Hz"]);
    let mut out = Artifacts {
        warnings: est.warnings.clone(),
        ..Artifacts::default()
    };
    for (o, r) in opts.responses.iter().enumerate() {
        let label = r.output.clone().unwrap_or_else(|| r.column.clone());
        for (k, &f) in est.frequencies_hz.iter().enumerate() {
            let h = est.h[o][k];
            frf.push(vec![
                name.clone(),
                label.clone(),
                num(f),
                num(h.norm()),
                num(h.arg().to_degrees()),
                num(est.coherence[o][k]),
                estimator.into(),
            ]);
        }
        let found = half_power_peaks(&est.frequencies_hz, &est.h[o], s.exponential_tau);
        let mut series = vec![Series {
            label: format!("{name} (measured)"),
            points: est
                .frequencies_hz
                .iter()
                .zip(&est.h[o])
                .map(|(&f, h)| (f, h.norm()))
                .collect(),
        }];
        let mut model_peak = String::new();
        if let (Some(st), Some(out_index)) = (study, model_outputs[o]) {
            let m = st.model();
            let load = m.unit_load_vector(&st.network, st.load.at);
            let probe = [st.outputs[out_index].clone()];
            for &c in &cases {
                let engine = FrfEngine::new(&m, &st.network, &st.cases[c], &load, &probe);
                let resp: Vec<Vec<Complex<f64>>> = engine.sweep(&est.frequencies_hz)?;
                let curve: Vec<(f64, f64)> = est
                    .frequencies_hz
                    .iter()
                    .zip(&resp)
                    .map(|(&f, h)| (f, h[0].norm()))
                    .collect();
                if c == cases[0] {
                    if let Some(p) = curve.iter().max_by(|a, b| a.1.total_cmp(&b.1)) {
                        model_peak = sig(p.0, 3);
                    }
                }
                series.push(Series {
                    label: format!("model: {}", st.cases[c].name),
                    points: curve,
                });
            }
        }
        for p in &found {
            peaks.push(vec![
                name.clone(),
                label.clone(),
                num(p.frequency_hz),
                num(p.magnitude),
                num(p.damping_ratio),
                num(p.measured_damping_ratio),
            ]);
        }
        if let Some(p) = found
            .iter()
            .max_by(|a, b| a.magnitude.total_cmp(&b.magnitude))
        {
            console.push(vec![
                label.clone(),
                sig(p.frequency_hz, 4),
                sig(p.magnitude, 4),
                sig(p.damping_ratio, 3),
                model_peak,
            ]);
        }
        let title = match s.exponential_tau {
            Some(tau) => format!("{label}: identified transfer mobility (exponential window τ = {tau} s adds 1/(τω) to each damping ratio)"),
            None => format!("{label}: identified transfer mobility"),
        };
        let svg = render_line_plot(&LinePlot {
            title: &title,
            x_label: "frequency, Hz",
            y_label: &format!("|{label}| per unit force"),
            x_scale: Scale::Log,
            y_scale: Scale::Log,
            series: &series,
            markers: &[],
        })?;
        out.file(format!("identify_{label}.svg"), svg);
    }
    out.file("frf.csv", frf.to_csv());
    out.file("peaks.csv", peaks.to_csv());
    let treated: Vec<String> = records
        .iter()
        .zip(&est.stepped)
        .map(|(r, st)| {
            format!(
                "{} ({})",
                r.name,
                if *st {
                    "step: differenced"
                } else {
                    "transient"
                }
            )
        })
        .collect();
    out.console = format!(
        "identified {} response(s) from {} record(s): {}; {} frequencies in {}–{} Hz\n{}",
        opts.responses.len(),
        records.len(),
        treated.join(", "),
        est.frequencies_hz.len(),
        s.band.0,
        s.band.1,
        console.to_text()
    );
    Ok(out)
}
