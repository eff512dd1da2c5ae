//! `optimise comfort RECORD.csv --column NAME`: ISO 2631-1 measures of one acceleration
//! column of a record sampled at a fixed step → comfort.csv (`name,value,unit`).
//!
//! Neighbours: uses `analysis::comfort`, `record`, `report`, `report::table`, `units`.

use std::path::Path;

use crate::analysis::comfort::{time_history_metrics, TimeHistoryMetrics, Weighting};
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;
use crate::units::UnitSystem;

use super::JobError;
use crate::record::{read_columns, RecordError};

/// Options as typed.
#[derive(Clone, Debug)]
pub struct ComfortOptions {
    /// The acceleration column.
    pub column: String,
    /// The time column [default `time`].
    pub time_column: Option<String>,
    /// The frequency weighting.
    pub weighting: Weighting,
    /// Units of the acceleration: only labels the results.
    pub units: UnitSystem,
}

/// Relative spread of the time step tolerated as "fixed" (logged clocks print rounded times).
const STEP_TOLERANCE: f64 = 1e-3;

/// The fixed time step of a record's time column `t` (file lines `lines`), or the row that
/// breaks it.
fn fixed_step(path: &Path, time: &str, t: &[f64], lines: &[usize]) -> Result<f64, RecordError> {
    let at = |row: usize, message: String| RecordError::Shape {
        path: path.to_path_buf(),
        row,
        message,
    };
    if t.len() < 2 {
        return Err(at(
            lines.first().copied().unwrap_or(1),
            format!("{} sample(s); a record needs at least 2", t.len()),
        ));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if dt.is_nan() || dt <= 0.0 {
        return Err(at(lines[1], format!("column `{time}`: time must increase")));
    }
    for i in 1..t.len() {
        if ((t[i] - t[i - 1]) - dt).abs() > STEP_TOLERANCE * dt {
            return Err(at(
                lines[i],
                format!(
                    "column `{time}`: step {} differs from the record's mean step {dt}; the record must be sampled at a fixed step",
                    t[i] - t[i - 1]
                ),
            ));
        }
    }
    Ok(dt)
}

/// Run the job.
pub fn comfort(record: &Path, options: &ComfortOptions) -> Result<Artifacts, JobError> {
    let (weighting, units) = (options.weighting, options.units);
    let time = options.time_column.as_deref().unwrap_or("time");
    let cols = read_columns(record, &[time, options.column.as_str()], 0)?;
    let a = &cols.values[1];
    let dt = fixed_step(record, time, &cols.values[0], &cols.lines)?;
    let at = |row: usize, message: String| RecordError::Shape {
        path: record.to_path_buf(),
        row,
        message,
    };
    let m = time_history_metrics(a, dt, weighting).map_err(|e| at(cols.lines[0], e.to_string()))?;
    let w = weighting.name();
    let rows = measures(&m, dt, w, units);
    let mut csv = Table::new(&["name", "value", "unit", "note"]);
    let mut text = Table::new(&["measure", "value", "unit"]);
    for (name, value, unit, note) in rows {
        csv.push(vec![name.into(), num(value), unit.clone(), note]);
        text.push(vec![name.into(), sig(value, 4), unit]);
    }
    let mut out = Artifacts::default();
    out.file("comfort.csv", csv.to_csv());
    out.console = format!(
        "{} `{}`, weighting {w}\n{}",
        record.display(),
        options.column,
        text.to_text()
    );
    Ok(out)
}

/// Each measure as (name, value, unit, note), for weighting `w`.
fn measures(
    m: &TimeHistoryMetrics,
    dt: f64,
    w: &str,
    units: UnitSystem,
) -> Vec<(&'static str, f64, String, String)> {
    let acc = format!("{}/s²", units.length());
    let vdv_unit = format!("{}/s^1.75", units.length());
    vec![
        ("duration", m.duration, "s".into(), "N·Δt".into()),
        ("sample_rate", 1.0 / dt, "Hz".into(), String::new()),
        (
            "unweighted_rms",
            m.unweighted_rms,
            acc.clone(),
            String::new(),
        ),
        (
            "weighted_rms",
            m.weighted_rms,
            acc.clone(),
            format!("a_w, {w}, ISO 2631-1 eq. 1"),
        ),
        (
            "weighted_peak",
            m.weighted_peak,
            acc.clone(),
            format!("max |a_w(t)|, {w}"),
        ),
        (
            "crest_factor",
            m.crest_factor,
            "1".into(),
            "peak / a_w; the basic method holds up to 9".into(),
        ),
        (
            "mtvv",
            m.mtvv,
            acc,
            "maximum 1 s running r.m.s., ISO 2631-1 eq. 2".into(),
        ),
        (
            "mtvv_ratio",
            m.mtvv_ratio(),
            "1".into(),
            "MTVV / a_w; above 1.5 use the additional methods".into(),
        ),
        (
            "vdv",
            m.vdv,
            vdv_unit,
            "(∫a_w⁴dt)^¼, ISO 2631-1 eq. 3".into(),
        ),
        (
            "vdv_ratio",
            m.vdv_ratio(),
            "1".into(),
            "VDV / (a_w T^¼); above 1.75 use the additional methods".into(),
        ),
    ]
}
