//! `optimise comfort RECORD.csv --column NAME [--units UNIT]`: ISO 2631-1 measures of one
//! acceleration column of a record sampled at a fixed step → comfort.csv
//! (`name,value,unit,note`), in m/s² (the standard's unit) and, for a record in another unit,
//! in that unit as well, with the comfort reactions of Annex C beside a_w.
//!
//! The record's unit must be stated — by `--units` or in the column's name (the rule of
//! [`AccelerationUnit::from_column_name`]) — or the command refuses: a unit guessed wrong
//! misstates a_w by the factor between them (in/s² read as m/s² is 39× too high).
//!
//! Neighbours: uses `analysis::comfort`, `record`, `report`, `report::table`.

use std::path::Path;

use crate::analysis::comfort::{
    comfort_reaction_text, time_history_metrics, AccelerationUnit, TimeHistoryMetrics, Weighting,
};
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;

use super::JobError;
use crate::record::{read_columns, Columns, RecordError};

/// Options as typed.
#[derive(Clone, Debug)]
pub struct ComfortOptions {
    /// The acceleration column.
    pub column: String,
    /// The time column [default `time`].
    pub time_column: Option<String>,
    /// The frequency weighting.
    pub weighting: Weighting,
    /// The acceleration's unit as `--units` states it (`None`: the column's name must).
    pub units: Option<AccelerationUnit>,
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

/// The record's unit and where it was stated, from `--units` and the column's name; they must
/// agree when both state one, and one must.
fn record_unit(
    cols: &Columns,
    stated: Option<AccelerationUnit>,
) -> Result<(AccelerationUnit, &'static str), RecordError> {
    let name = &cols.names[1];
    let bad = |message: String| RecordError::Bad {
        path: cols.path.clone(),
        row: cols.header_line,
        column: cols.positions[1],
        name: name.clone(),
        message,
    };
    match (stated, AccelerationUnit::from_column_name(name)) {
        (Some(u), None) => Ok((u, "--units")),
        (None, Some(h)) => Ok((h, "the column's name")),
        (Some(u), Some(h)) if u == h => Ok((u, "--units and the column's name")),
        (Some(u), Some(h)) => Err(bad(format!(
            "the column's name states {h} but --units says {u}; drop one or make them agree"
        ))),
        (None, None) => Err(bad(format!(
            "the acceleration's unit is not stated: expected --units with one of {} \
             (ISO 2631-1 works in m/s²), or a column name ending in a unit \
             (`{name}_m_s2`, `{name} [in/s²]`, `{name} (g)`)",
            AccelerationUnit::SPELLINGS
        ))),
    }
}

/// Run the job.
pub fn comfort(record: &Path, options: &ComfortOptions) -> Result<Artifacts, JobError> {
    let weighting = options.weighting;
    let time = options.time_column.as_deref().unwrap_or("time");
    let cols = read_columns(record, &[time, options.column.as_str()], 0)?;
    let (unit, stated_by) = record_unit(&cols, options.units)?;
    let factor = unit.to_metres_per_second_squared();
    let a: Vec<f64> = cols.values[1].iter().map(|x| x * factor).collect();
    let dt = fixed_step(record, time, &cols.values[0], &cols.lines)?;
    let at = |row: usize, message: String| RecordError::Shape {
        path: record.to_path_buf(),
        row,
        message,
    };
    let m =
        time_history_metrics(&a, dt, weighting).map_err(|e| at(cols.lines[0], e.to_string()))?;
    let w = weighting.name();
    let reaction = comfort_reaction_text(m.weighted_rms);
    let mut csv = Table::new(&["name", "value", "unit", "note"]);
    let mut text = Table::new(&["measure", "value", "unit"]);
    for (name, value, unit, note) in measures(&m, dt, w, unit, stated_by, &reaction) {
        csv.push(vec![
            name.clone(),
            value.map_or_else(String::new, num),
            unit.clone(),
            note,
        ]);
        text.push(vec![
            name,
            value.map_or_else(|| "undefined".into(), |v| sig(v, 4)),
            unit,
        ]);
    }
    let mut out = Artifacts::default();
    out.file("comfort.csv", csv.to_csv());
    out.console = format!(
        "{} `{}` in {unit} (stated by {stated_by}), weighting {w}\n{}\
         comfort reaction (ISO 2631-1 Annex C) at a_w = {} m/s²: {reaction}\n",
        record.display(),
        options.column,
        text.to_text(),
        sig(m.weighted_rms, 4),
    );
    Ok(out)
}

/// One row of comfort.csv: name, value (`None`: undefined, with why in the note), unit, note.
type Row = (String, Option<f64>, String, String);

/// Each measure for weighting `w`, in m/s² and, for a record in another unit, in that unit.
fn measures(
    m: &TimeHistoryMetrics,
    dt: f64,
    w: &str,
    unit: AccelerationUnit,
    stated_by: &str,
    reaction: &str,
) -> Vec<Row> {
    let si = AccelerationUnit::MetrePerSecondSquared;
    let undefined = "undefined: a_w is 0 (a record without weighted motion)";
    let ratio_note = |v: Option<f64>, text: &str| match v {
        Some(_) => text.to_string(),
        None => undefined.to_string(),
    };
    let mut rows: Vec<Row> = vec![
        (
            "duration".into(),
            Some(m.duration),
            "s".into(),
            "N·Δt".into(),
        ),
        (
            "sample_rate".into(),
            Some(1.0 / dt),
            "Hz".into(),
            String::new(),
        ),
        (
            "record_unit".into(),
            Some(unit.to_metres_per_second_squared()),
            format!("m/s² per {unit}"),
            format!("the record is in {unit}, stated by {stated_by}"),
        ),
    ];
    let accelerations = [
        ("unweighted_rms", m.unweighted_rms, String::new()),
        (
            "weighted_rms",
            m.weighted_rms,
            format!("a_w, {w} (its band-limiting 0.4–100 Hz filters included), ISO 2631-1 eq. 1"),
        ),
        (
            "weighted_peak",
            m.weighted_peak,
            format!("max |a_w(t)|, {w}"),
        ),
        (
            "mtvv",
            m.mtvv,
            "maximum 1 s running r.m.s., ISO 2631-1 eq. 2".into(),
        ),
    ];
    for (name, v, note) in &accelerations {
        rows.push((name.to_string(), Some(*v), si.label().into(), note.clone()));
        if *name == "weighted_rms" {
            rows.push((
                "comfort_reaction".into(),
                Some(*v),
                si.label().into(),
                format!(
                    "ISO 2631-1 Annex C (informative; bands overlap, all that apply): {reaction}"
                ),
            ));
        }
    }
    rows.push((
        "vdv".into(),
        Some(m.vdv),
        si.vdv_label(),
        "(∫a_w⁴dt)^¼, ISO 2631-1 eq. 3".into(),
    ));
    rows.push((
        "crest_factor".into(),
        Some(m.crest_factor),
        "1".into(),
        "peak / a_w; the basic method holds up to 9".into(),
    ));
    rows.push((
        "mtvv_ratio".into(),
        m.mtvv_ratio(),
        "1".into(),
        ratio_note(
            m.mtvv_ratio(),
            "MTVV / a_w; above 1.5 use the additional methods",
        ),
    ));
    rows.push((
        "vdv_ratio".into(),
        m.vdv_ratio(),
        "1".into(),
        ratio_note(
            m.vdv_ratio(),
            "VDV / (a_w T^¼); above 1.75 use the additional methods",
        ),
    ));
    if unit != si {
        rows.extend(in_record_unit(&accelerations, m.vdv, unit));
    }
    rows
}

/// The acceleration measures and VDV (given in m/s²) again in the record's own unit.
fn in_record_unit(
    accelerations: &[(&str, f64, String)],
    vdv: f64,
    unit: AccelerationUnit,
) -> Vec<Row> {
    let back = 1.0 / unit.to_metres_per_second_squared();
    let mut rows: Vec<Row> = accelerations
        .iter()
        .map(|(name, v, _)| {
            (
                format!("{name}_record_unit"),
                Some(v * back),
                unit.label().into(),
                format!("{name} in the record's unit"),
            )
        })
        .collect();
    rows.push((
        "vdv_record_unit".into(),
        Some(vdv * back),
        unit.vdv_label(),
        "vdv in the record's unit".into(),
    ));
    rows
}
