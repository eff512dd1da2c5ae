//! `optimise frf`: transfer mobility of every output for every case → frf.csv, peaks.csv and
//! one SVG per output with the cases overlaid (figs 3.5–3.10).
//!
//! Neighbours: uses `analysis::frf`, `analysis::peaks`, `commands::compare`, `model`, `report`,
//! `report::svg`, `report::table`, `study`; used by `commands::mounts`.

use nalgebra::Complex;

use crate::analysis::frf::FrfEngine;
use crate::analysis::peaks::{refined_peaks, Peak};
// `mounts` still imports it from here; the function lives in `model`.
use crate::model::response_unit;
use crate::report::svg::{render_line_plot, LinePlot, Marker, Series};
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;
use crate::study::{FrequencyGrid, Study};

use super::JobError;

/// One case's sweep and peaks.
pub struct CaseResponse {
    /// Case name.
    pub case: String,
    /// `response[point][output]`, per unit force.
    pub response: Vec<Vec<Complex<f64>>>,
    /// Refined peaks per output.
    pub peaks: Vec<Vec<Peak>>,
}

/// Sweep every case over `frequencies` and refine the peaks of every output inside them.
pub fn responses(study: &Study, frequencies: &[f64]) -> Result<Vec<CaseResponse>, JobError> {
    let model = study.model();
    let load = model.unit_load_vector(&study.network, study.load.at);
    let (lo, hi) = (frequencies[0], frequencies[frequencies.len() - 1]);
    study
        .cases
        .iter()
        .map(|case| {
            let engine = FrfEngine::new(&model, &study.network, case, &load, &study.outputs);
            let response = engine.sweep(frequencies)?;
            let peaks = if hi > lo {
                (0..study.outputs.len())
                    .map(|o| refined_peaks(&engine, o, lo, hi))
                    .collect::<Result<Vec<_>, _>>()?
            } else {
                vec![Vec::new(); study.outputs.len()]
            };
            Ok(CaseResponse {
                case: case.name.clone(),
                response,
                peaks,
            })
        })
        .collect()
}

/// The requested frequencies merged with 200 log-spaced points per decade over their span.
fn plotting_grid(frequencies: &[f64]) -> Vec<f64> {
    let lo = frequencies
        .iter()
        .copied()
        .find(|&f| f > 0.0)
        .unwrap_or(1.0);
    let hi = frequencies[frequencies.len() - 1];
    let mut f: Vec<f64> = frequencies.to_vec();
    if hi > lo {
        let n = ((hi / lo).log10() * 200.0).ceil() as usize + 1;
        f.extend((0..n).map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64)));
    }
    f.sort_by(f64::total_cmp);
    f.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
    f
}

/// frf.csv, peaks.csv and the console's table of refined peaks.
fn tables(
    study: &Study,
    frequencies: &[f64],
    results: &[CaseResponse],
    units: &[String],
) -> (Table, Table, Table) {
    let columns = [
        "case",
        "output",
        "frequency_hz",
        "magnitude",
        "phase_deg",
        "unit",
        "note",
    ];
    // peaks.csv is frf.csv's columns and a note.
    let mut table = Table::new(&columns[..6]);
    let mut peaks = Table::new(&columns);
    let mut console = Table::new(&["case", "output", "peak Hz", "|H|", "unit", "note"]);
    for r in results {
        for (o, probe) in study.outputs.iter().enumerate() {
            for (i, &f) in frequencies.iter().enumerate() {
                let h = r.response[i][o];
                table.push(vec![
                    r.case.clone(),
                    probe.name.clone(),
                    num(f),
                    num(h.norm()),
                    num(h.arg().to_degrees()),
                    units[o].clone(),
                ]);
            }
            for p in &r.peaks[o] {
                let note = if p.at_rate_switch {
                    "edge of a damping-rate switch"
                } else {
                    ""
                };
                peaks.push(vec![
                    r.case.clone(),
                    probe.name.clone(),
                    num(p.frequency_hz),
                    num(p.magnitude),
                    num(p.phase_deg),
                    units[o].clone(),
                    note.into(),
                ]);
                console.push(vec![
                    r.case.clone(),
                    probe.name.clone(),
                    sig(p.frequency_hz, 4),
                    sig(p.magnitude, 4),
                    units[o].clone(),
                    note.into(),
                ]);
            }
        }
    }
    (table, peaks, console)
}

/// Output `o`'s plot: every case's curve through `plot_f` (`plot_r[case][point][output]`),
/// each case's largest refined peak marked.
fn output_plot(
    study: &Study,
    o: usize,
    unit: &str,
    results: &[CaseResponse],
    plot_f: &[f64],
    plot_r: &[Vec<Vec<Complex<f64>>>],
) -> Result<String, JobError> {
    let probe = &study.outputs[o];
    let series: Vec<Series> = results
        .iter()
        .zip(plot_r)
        .map(|(r, resp)| Series {
            label: r.case.clone(),
            points: plot_f
                .iter()
                .zip(resp)
                .map(|(&f, h)| (f, h[o].norm()))
                .collect(),
        })
        .collect();
    // Mark each case's largest refined peak: more would crowd the plot.
    let markers: Vec<Marker> = results
        .iter()
        .filter_map(|r| {
            r.peaks[o]
                .iter()
                .max_by(|a, b| a.magnitude.total_cmp(&b.magnitude))
                .map(|p| Marker {
                    x: p.frequency_hz,
                    y: p.magnitude,
                    label: format!("{} {} Hz", r.case, sig(p.frequency_hz, 3)),
                })
        })
        .collect();
    let title = format!(
        "{}: {} transfer {}",
        study.name,
        probe.name,
        probe.quantity.name()
    );
    let y_label = format!("|{}| per unit force, {unit}", probe.name);
    Ok(render_line_plot(&LinePlot::frequency_response(
        &title, &y_label, &series, &markers,
    ))?)
}

/// Run the job on `grid` (the study's when `None`).
pub fn frf(study: &Study, grid: Option<&FrequencyGrid>) -> Result<Artifacts, JobError> {
    let frequencies = grid.unwrap_or(&study.grid).frequencies();
    let results = responses(study, &frequencies)?;
    let units: Vec<String> = study
        .outputs
        .iter()
        .map(|p| response_unit(study.units, p))
        .collect();
    let (table, peaks, console) = tables(study, &frequencies, &results, &units);
    let mut out = Artifacts::default();
    out.file("frf.csv", table.to_csv());
    out.file("peaks.csv", peaks.to_csv());
    // Plots are drawn through the grid's points and a dense log grid between them, so curves
    // between coarse samples (the thesis grid has 1 Hz steps over 5–30 Hz) show their peaks.
    let plot_f = plotting_grid(&frequencies);
    let plot_r: Vec<Vec<Vec<Complex<f64>>>> = {
        let model = study.model();
        let load = model.unit_load_vector(&study.network, study.load.at);
        study
            .cases
            .iter()
            .map(|case| {
                FrfEngine::new(&model, &study.network, case, &load, &study.outputs).sweep(&plot_f)
            })
            .collect::<Result<_, _>>()?
    };
    for (o, probe) in study.outputs.iter().enumerate() {
        let svg = output_plot(study, o, &units[o], &results, &plot_f, &plot_r)?;
        out.file(format!("frf_{}.svg", probe.name), svg);
    }
    super::compare::add_overlays(study, &plot_f, &mut out)?;
    out.console = format!(
        "{}: transfer mobilities at {} frequencies, {} cases; refined peaks:\n{}",
        study.name,
        frequencies.len(),
        results.len(),
        console.to_text()
    );
    Ok(out)
}
