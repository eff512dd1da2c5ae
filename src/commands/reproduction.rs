//! The reproduction table: each seed (a thesis figure) beside the computed quantity it names,
//! after the study's derived quantities are added to the known ones.
//!
//! Neighbours: uses `report::table`, `study`; used by `commands::linearise`, `commands::mounts`,
//! `commands::summary`.

use std::collections::BTreeMap;
use std::path::Path;

use crate::report::table::{num, sig, Table};
use crate::study::{Seed, Study, StudyError};

use super::JobError;

/// Add the study's derived quantities to `values` (in file order, so later ones may use
/// earlier ones). With `strict`, an operand that names nothing computed is bad input;
/// otherwise such a quantity is left to the command that computes its operands.
pub fn add_derived(
    study: &Study,
    values: &mut BTreeMap<String, f64>,
    strict: bool,
) -> Result<(), JobError> {
    for d in &study.derived {
        if !strict && d.evaluate(values).is_err() {
            continue;
        }
        let v = d.evaluate(values).map_err(|missing| StudyError::Invalid {
            path: study.path.clone(),
            line: d.location.0,
            column: d.location.1,
            key: format!("derived.{}.of", d.name),
            message: format!("unknown quantity `{missing}`; known: {}", known(values)),
        })?;
        values.insert(d.name.clone(), v);
    }
    Ok(())
}

fn known(values: &BTreeMap<String, f64>) -> String {
    values
        .keys()
        .map(|k| format!("`{k}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A seed beside the quantity it names: one row of reproduction.csv.
#[derive(Clone, Debug, PartialEq)]
pub struct ReproductionRow {
    /// The quantity's name.
    pub quantity: String,
    /// The printed (thesis) value.
    pub seed: f64,
    /// This tool's value.
    pub computed: f64,
    /// (computed − seed) / seed.
    pub relative_difference: f64,
    /// Why the two differ, where they do.
    pub note: String,
    /// Where the thesis prints it.
    pub source: String,
}

/// The seeds whose quantity is in `values`; `strict` makes an unknown quantity an error (a
/// command that computes everything the study can name), otherwise such seeds are left to
/// the command that computes them.
pub fn rows(
    study: &Study,
    values: &BTreeMap<String, f64>,
    strict: bool,
) -> Result<Vec<ReproductionRow>, JobError> {
    seed_rows(&study.path, &study.seeds, values, strict, "study")
}

/// The name spaces of the quantities only `mounts` computes (written in
/// `commands::mounts::quantities`): a seed `summary` cannot evaluate is left to `mounts` only
/// when it is in one of them or names a derived quantity.
const MOUNTS_PREFIXES: [&str; 6] = [
    "optimum.",
    "as_built.",
    "pareto.",
    "den_hartog.",
    "grid_comfort.",
    "grid_safety.",
];

/// A seed that neither this command (`values`) nor `mounts` can compute is an error: a typo in
/// a quantity name must not vanish from `summary`'s table while `mounts` rejects it.
pub fn check_seeds_left_to_mounts(
    study: &Study,
    values: &BTreeMap<String, f64>,
) -> Result<(), JobError> {
    for s in &study.seeds {
        let q = s.quantity.as_str();
        let later = MOUNTS_PREFIXES.iter().any(|p| q.starts_with(p))
            || study.derived.iter().any(|d| d.name == q);
        if !values.contains_key(q) && !later {
            return Err(StudyError::Invalid {
                path: study.path.clone(),
                line: s.location.0,
                column: s.location.1,
                key: "seeds.quantity".into(),
                message: format!(
                    "unknown quantity `{q}`; expected one `summary` computes ({}), a derived \
                     quantity, or one of `mounts` (starting {})",
                    known(values),
                    MOUNTS_PREFIXES
                        .iter()
                        .map(|p| format!("`{p}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            }
            .into());
        }
    }
    Ok(())
}

/// [`rows`] for the seeds of any file (`what` names it in messages: study, plan).
pub fn seed_rows(
    path: &Path,
    seeds: &[Seed],
    values: &BTreeMap<String, f64>,
    strict: bool,
    what: &str,
) -> Result<Vec<ReproductionRow>, JobError> {
    let mut rows = Vec::new();
    for s in seeds {
        let Some(&computed) = values.get(&s.quantity) else {
            if strict {
                return Err(StudyError::Invalid {
                    path: path.to_path_buf(),
                    line: s.location.0,
                    column: s.location.1,
                    key: "seeds.quantity".into(),
                    message: format!(
                        "unknown quantity `{}`; this {what} computes {}",
                        s.quantity,
                        known(values)
                    ),
                }
                .into());
            }
            continue;
        };
        rows.push(ReproductionRow {
            quantity: s.quantity.clone(),
            seed: s.value,
            computed,
            relative_difference: (computed - s.value) / s.value,
            note: s.note.clone(),
            source: s.source.clone(),
        });
    }
    Ok(rows)
}

/// reproduction.csv's columns (DESIGN.md's output contract; `source` follows).
const COLUMNS: [&str; 6] = [
    "quantity",
    "seed",
    "computed",
    "relative_difference",
    "note",
    "source",
];

/// reproduction.csv.
pub fn csv_table(rows: &[ReproductionRow]) -> Table {
    let mut csv = Table::new(&COLUMNS);
    for r in rows {
        csv.push(vec![
            r.quantity.clone(),
            num(r.seed),
            num(r.computed),
            num(r.relative_difference),
            r.note.clone(),
            r.source.clone(),
        ]);
    }
    csv
}

/// The percentage difference as the reports print it.
fn percent(r: &ReproductionRow) -> String {
    format!("{:+.1}%", r.relative_difference * 100.0)
}

/// The report's table.
pub fn markdown_table(rows: &[ReproductionRow]) -> Table {
    let mut md = Table::new(&[
        "quantity",
        "thesis",
        "computed",
        "difference",
        "source",
        "note",
    ]);
    for r in rows {
        md.push(vec![
            format!("`{}`", r.quantity),
            num(r.seed),
            sig(r.computed, 4),
            percent(r),
            r.source.clone(),
            r.note.clone(),
        ]);
    }
    md
}

/// The console's table.
pub fn console_table(rows: &[ReproductionRow]) -> Table {
    let mut t = Table::new(&["quantity", "thesis", "computed", "difference"]);
    for r in rows {
        t.push(vec![
            r.quantity.clone(),
            num(r.seed),
            sig(r.computed, 4),
            percent(r),
        ]);
    }
    t
}
