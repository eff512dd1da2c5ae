//! `optimise frf`: transfer mobility of every output for every case → frf.csv, peaks.csv and
//! one SVG per output with the cases overlaid (figs 3.5–3.10).
//!
//! Neighbours: uses `analysis::frf`, `analysis::peaks`, `commands::compare`, `model`, `report`,
//! `report::svg`, `report::table`, `study`; used by `commands::mounts`.

use nalgebra::Complex;

use crate::analysis::frf::{FrfEngine, LoadShape};
use crate::analysis::peaks::{refined_peaks, Peak};
// `mounts` still imports it from here; the function lives in `model`.
use crate::model::response_unit;
use crate::model::response_unit_under;
use crate::report::svg::{render_decorated, Decorations, LinePlot, Marker, Series, VerticalLine};
use crate::report::table::{num, sig, CsvRows, Table};
use crate::report::Artifacts;
use crate::study::{FrequencyGrid, Study};

use super::JobError;

/// One case's sweep and peaks under one load case.
pub struct CaseResponse {
    /// Case name.
    pub case: String,
    /// Load case name (`excitation` for the study's `[excitation]`).
    pub load_case: String,
    /// `response[point][output]`, per unit force.
    pub response: Vec<Vec<Complex<f64>>>,
    /// Refined peaks per output.
    pub peaks: Vec<Vec<Peak>>,
}

/// The engine of every case with the load cases `loads` (indices into `study.load_cases`).
fn engines(study: &Study, loads: &[usize]) -> Vec<FrfEngine> {
    let model = study.model();
    let shapes: Vec<LoadShape> = loads
        .iter()
        .map(|&l| LoadShape::of(&model, &study.network, &study.load_cases[l]))
        .collect();
    study
        .cases
        .iter()
        .map(|case| FrfEngine::with_loads(&model, &study.network, case, &shapes, &study.outputs))
        .collect()
}

/// Every case under every load case in `loads`, case-major: one factorisation per case and
/// frequency serves all the load cases.
pub fn responses_for(
    study: &Study,
    frequencies: &[f64],
    loads: &[usize],
) -> Result<Vec<CaseResponse>, JobError> {
    let (lo, hi) = (frequencies[0], frequencies[frequencies.len() - 1]);
    let np = study.outputs.len();
    let mut out = Vec::with_capacity(study.cases.len() * loads.len());
    for (case, engine) in study.cases.iter().zip(engines(study, loads)) {
        let sweep = engine.sweep(frequencies)?;
        for (l, &load) in loads.iter().enumerate() {
            let peaks = if hi > lo {
                (0..np)
                    .map(|o| refined_peaks(&engine, l * np + o, lo, hi))
                    .collect::<Result<Vec<_>, _>>()?
            } else {
                vec![Vec::new(); np]
            };
            out.push(CaseResponse {
                case: case.name.clone(),
                load_case: study.load_cases[load].name.clone(),
                response: sweep
                    .iter()
                    .map(|row| row[l * np..(l + 1) * np].to_vec())
                    .collect(),
                peaks,
            });
        }
    }
    Ok(out)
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

/// Unit of output `o` under the load case of `r`: per unit force, moment or road displacement.
fn unit_of(study: &Study, r: &CaseResponse, o: usize) -> String {
    let case = study.load_cases.iter().find(|c| c.name == r.load_case);
    match case {
        Some(c) => response_unit_under(study.units, &study.outputs[o], c),
        None => response_unit(study.units, &study.outputs[o]),
    }
}

/// frf.csv, peaks.csv and the console's table of refined peaks.
fn tables(study: &Study, frequencies: &[f64], results: &[CaseResponse]) -> (CsvRows, Table, Table) {
    // The contracted columns, then the unit; a study with [[load_cases]] appends the load
    // case's name (appended, so scripts reading the contracted columns by position still work).
    let with_loads = study.load_cases.len() > 1;
    let mut columns = vec![
        "case",
        "output",
        "frequency_hz",
        "magnitude",
        "phase_deg",
        "unit",
    ];
    if with_loads {
        columns.push("load_case");
    }
    let mut table = CsvRows::new(&columns);
    // peaks.csv is frf.csv's columns and a note.
    columns.push("note");
    let mut peaks = Table::new(&columns);
    let mut console_cols = vec!["case", "output", "peak Hz", "|H|", "unit", "note"];
    if with_loads {
        console_cols.insert(1, "load case");
    }
    let mut console = Table::new(&console_cols);
    let tail = |r: &CaseResponse, row: &mut Vec<String>| {
        if with_loads {
            row.push(r.load_case.clone());
        }
    };
    for r in results {
        for (o, probe) in study.outputs.iter().enumerate() {
            let unit = unit_of(study, r, o);
            for (i, &f) in frequencies.iter().enumerate() {
                let h = r.response[i][o];
                let (f, m, p) = (num(f), num(h.norm()), num(h.arg().to_degrees()));
                let row = [&r.case, &probe.name, &f, &m, &p, &unit, &r.load_case];
                table.push(&row[..if with_loads { 7 } else { 6 }]);
            }
            for p in &r.peaks[o] {
                let note = if p.at_rate_switch {
                    "edge of a damping-rate switch"
                } else {
                    ""
                };
                let mut row = vec![
                    r.case.clone(),
                    probe.name.clone(),
                    num(p.frequency_hz),
                    num(p.magnitude),
                    num(p.phase_deg),
                    unit.clone(),
                ];
                tail(r, &mut row);
                row.push(note.into());
                peaks.push(row);
                let mut line = vec![
                    r.case.clone(),
                    probe.name.clone(),
                    sig(p.frequency_hz, 4),
                    sig(p.magnitude, 4),
                    unit.clone(),
                    note.into(),
                ];
                if with_loads {
                    line.insert(1, r.load_case.clone());
                }
                console.push(line);
            }
        }
    }
    (table, peaks, console)
}

/// One case's responses on the plotting grid, `[point][output]`.
type Sweep = Vec<Vec<Complex<f64>>>;

/// Output `o`'s plot: every case's curve through `plot_f` (`plot_r[case][point][output]`),
/// each case's largest refined peak marked, a phase panel under the magnitudes and a dashed
/// line at each frequency where a case's damping rates switch (`switches`).
fn output_plot(
    study: &Study,
    o: usize,
    results: &[CaseResponse],
    (plot_f, plot_r): (&[f64], &[Sweep]),
    switches: &[f64],
) -> Result<String, JobError> {
    let probe = &study.outputs[o];
    let curve =
        |r: &CaseResponse, resp: &[Vec<Complex<f64>>], part: fn(Complex<f64>) -> f64| Series {
            label: label(study, r),
            points: plot_f
                .iter()
                .zip(resp)
                .map(|(&f, h)| (f, part(h[o])))
                .collect(),
        };
    let series: Vec<Series> = results
        .iter()
        .zip(plot_r)
        .map(|(r, resp)| curve(r, resp, |h| h.norm()))
        .collect();
    let phase: Vec<Series> = results
        .iter()
        .zip(plot_r)
        .map(|(r, resp)| {
            let mut s = curve(r, resp, |h| h.arg().to_degrees());
            s.points = broken_at_wraps(&s.points);
            s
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
                    label: format!("{} {} Hz", label(study, r), sig(p.frequency_hz, 3)),
                })
        })
        .collect();
    let lines: Vec<VerticalLine> = switches
        .iter()
        .map(|&f| VerticalLine {
            x: f,
            // Switching frequencies are typed by the user (`below_hz`): shown as given.
            label: format!("damping rates switch, {} Hz", (f * 1e3).round() / 1e3),
        })
        .collect();
    let title = format!(
        "{}: {} transfer {}",
        study.name,
        probe.name,
        probe.quantity.name()
    );
    // Per unit of each load case: a force, a moment or a road displacement.
    let mut units: Vec<String> = results.iter().map(|r| unit_of(study, r, o)).collect();
    units.dedup();
    let y_label = if units.len() == 1 {
        // The unit says per what: (in/s²)/lbf, lbf/lbf, (in/s²)/in for a road.
        format!("|{}|, {}", probe.name, units[0])
    } else {
        // Each unit once, with the load cases it belongs to.
        let mut each: Vec<(String, Vec<String>)> = Vec::new();
        for r in results {
            let unit = unit_of(study, r, o);
            match each.iter_mut().find(|(u, _)| *u == unit) {
                Some((_, names)) if names.contains(&r.load_case) => {}
                Some((_, names)) => names.push(r.load_case.clone()),
                None => each.push((unit, vec![r.load_case.clone()])),
            }
        }
        let parts: Vec<String> = each
            .iter()
            .map(|(u, names)| format!("{u} ({})", names.join(", ")))
            .collect();
        format!("|{}|, {}", probe.name, parts.join("; "))
    };
    let decorations = Decorations {
        phase: Some(&phase),
        lines: &lines,
    };
    Ok(render_decorated(
        &LinePlot::frequency_response(&title, &y_label, &series, &markers),
        &decorations,
    )?)
}

/// Phase points with a NaN between neighbours that jump by more than 180° (a wrap at ±180°),
/// so the drawn curve breaks there instead of crossing the panel.
fn broken_at_wraps(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(points.len() + 8);
    for (i, &p) in points.iter().enumerate() {
        if i > 0 && (p.1 - points[i - 1].1).abs() > 180.0 {
            out.push((p.0, f64::NAN));
        }
        out.push(p);
    }
    out
}

/// Every frequency where some case's damping rates switch (§3.8.2's 3 Hz), once each.
fn switching_frequencies(engines: &[FrfEngine]) -> Vec<f64> {
    let mut f: Vec<f64> = engines
        .iter()
        .flat_map(|e| e.switching_frequencies().iter().copied())
        .collect();
    f.sort_by(f64::total_cmp);
    f.dedup();
    f
}

/// A curve's label: the case, and the load case when the study has several.
fn label(study: &Study, r: &CaseResponse) -> String {
    if study.load_cases.len() > 1 {
        format!("{} / {}", r.case, r.load_case)
    } else {
        r.case.clone()
    }
}

/// Run the job on `grid` (the study's when `None`) for the load case named `load_case`
/// (every load case when `None`); frf.csv holds the grid's frequencies.
pub fn frf(
    study: &Study,
    grid: Option<&FrequencyGrid>,
    load_case: Option<&str>,
) -> Result<Artifacts, JobError> {
    frf_with(study, grid, load_case, false)
}

/// [`frf`], and with `dense` frf.csv holds the curve the plots draw: the grid's frequencies
/// merged with 200 log-spaced points per decade over their span (`optimise frf --dense`).
pub fn frf_with(
    study: &Study,
    grid: Option<&FrequencyGrid>,
    load_case: Option<&str>,
    dense: bool,
) -> Result<Artifacts, JobError> {
    let loads: Vec<usize> = match load_case {
        Some(name) => vec![study.load_case_named(name).map_err(JobError::Argument)?],
        None => (0..study.load_cases.len()).collect(),
    };
    let requested = grid.unwrap_or(&study.grid).frequencies();
    // Plots are drawn through the grid's points and a dense log grid between them, so curves
    // between coarse samples (the thesis grid has 1 Hz steps over 5–30 Hz) show their peaks.
    let plot_f = plotting_grid(&requested);
    let frequencies = if dense { plot_f.clone() } else { requested };
    let results = responses_for(study, &frequencies, &loads)?;
    let (table, peaks, console) = tables(study, &frequencies, &results);
    let mut out = Artifacts::default();
    out.file("frf.csv", table.into_bytes());
    out.file("peaks.csv", peaks.to_csv());
    let np = study.outputs.len();
    let mut plot_r: Vec<Vec<Vec<Complex<f64>>>> = Vec::with_capacity(results.len());
    let plot_engines = engines(study, &loads);
    for engine in &plot_engines {
        let sweep = engine.sweep(&plot_f)?;
        for l in 0..loads.len() {
            plot_r.push(
                sweep
                    .iter()
                    .map(|row| row[l * np..(l + 1) * np].to_vec())
                    .collect(),
            );
        }
    }
    let switches = switching_frequencies(&plot_engines);
    for (o, probe) in study.outputs.iter().enumerate() {
        let svg = output_plot(study, o, &results, (&plot_f, &plot_r), &switches)?;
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
