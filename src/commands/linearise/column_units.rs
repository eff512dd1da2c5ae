//! The unit system of a damper characteristic CSV, which must be stated (issue 20 item 14):
//! by `--units`, or in the column names (`velocity [in/s]`, `extension_force_lbf`,
//! `velocity (m/s)`, `compression_force_N`), as `comfort` asks of a record. Nothing is
//! assumed: a file that states no unit is refused at its header row.
//!
//! Neighbours: uses `record`, `units`; used by `commands::linearise::options`.

use std::path::Path;

use crate::record::RecordError;
use crate::units::UnitSystem;

use super::CURVE_COLUMNS;

/// Each curve column's name as the file spells it, and the unit system the names state.
pub struct CurveHeader {
    /// The header names of velocity, extension force and compression force, in that order.
    pub names: Vec<String>,
    /// The system the names state, if any does.
    pub stated: Option<UnitSystem>,
    /// Line of the header row, for messages.
    pub line: usize,
}

/// The unit a column-name suffix states: velocity in in/s or m/s, force in lbf or N.
fn unit_of(base: &str, suffix: &str) -> Option<UnitSystem> {
    let s = suffix.trim_start_matches([' ', '_']);
    let s = s
        .strip_prefix(['[', '('])
        .and_then(|x| x.strip_suffix([']', ')']))
        .unwrap_or(s)
        .trim();
    match (base == "velocity", s) {
        (true, "in/s" | "in_s") => Some(UnitSystem::Imperial),
        (true, "m/s" | "m_s") => Some(UnitSystem::Si),
        (false, "lbf") => Some(UnitSystem::Imperial),
        (false, "N") => Some(UnitSystem::Si),
        _ => None,
    }
}

/// Read the header row of `path` and find the three curve columns, bare or with a unit.
/// A column the header lacks keeps its bare name, so the reader then says it is missing.
pub fn curve_header(path: &Path) -> Result<CurveHeader, RecordError> {
    let text = std::fs::read_to_string(path).map_err(|source| RecordError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let (line, header) = text
        .lines()
        .enumerate()
        .find(|(_, l)| !l.trim_start().starts_with('#') && !l.trim().is_empty())
        .map(|(i, l)| (i + 1, l))
        .unwrap_or((1, ""));
    let cells: Vec<String> = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .from_reader(header.as_bytes())
        .records()
        .next()
        .and_then(Result::ok)
        .map(|r| r.iter().map(str::to_string).collect())
        .unwrap_or_default();
    let mut names = Vec::new();
    let mut stated: Option<(UnitSystem, String)> = None;
    for base in CURVE_COLUMNS {
        let found = cells.iter().enumerate().find_map(|(i, c)| {
            let rest = c.strip_prefix(base)?;
            if rest.is_empty() {
                return Some((i, c, None));
            }
            unit_of(base, rest).map(|u| (i, c, Some(u)))
        });
        let Some((i, name, unit)) = found else {
            names.push(base.to_string());
            continue;
        };
        if let Some(u) = unit {
            if let Some((first, by)) = &stated {
                if *first != u {
                    return Err(RecordError::Bad {
                        path: path.to_path_buf(),
                        row: line,
                        column: i + 1,
                        name: name.clone(),
                        message: format!(
                            "states {} units but `{by}` states {}; expected one unit system",
                            word(u),
                            word(*first)
                        ),
                    });
                }
            } else {
                stated = Some((u, name.clone()));
            }
        }
        names.push(name.clone());
    }
    Ok(CurveHeader {
        names,
        stated: stated.map(|s| s.0),
        line,
    })
}

fn word(u: UnitSystem) -> &'static str {
    match u {
        UnitSystem::Imperial => "imperial (lbf, in, s)",
        UnitSystem::Si => "SI (N, m, s)",
    }
}

/// The file's unit system from `--units` and the column names: they must agree where both
/// state one, and one must.
pub fn curve_units(
    path: &Path,
    header: &CurveHeader,
    option: Option<UnitSystem>,
) -> Result<UnitSystem, RecordError> {
    let bad = |message: String| RecordError::Bad {
        path: path.to_path_buf(),
        row: header.line,
        column: 1,
        name: header.names[0].clone(),
        message,
    };
    match (option, header.stated) {
        (Some(u), None) | (None, Some(u)) => Ok(u),
        (Some(u), Some(h)) if u == h => Ok(u),
        (Some(u), Some(h)) => Err(bad(format!(
            "the column names state {} but --units says {}; drop one or make them agree",
            word(h),
            word(u)
        ))),
        (None, None) => Err(bad(
            "the unit system is not stated: expected --units imperial (lbf, in/s) or \
             --units si (N, m/s), or column names with their unit (`velocity [in/s]`, \
             `extension_force [lbf]`, `compression_force [lbf]`; `m/s` and `N` for SI)"
                .to_string(),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_name_suffixes_state_the_unit() {
        assert_eq!(unit_of("velocity", " [in/s]"), Some(UnitSystem::Imperial));
        assert_eq!(unit_of("velocity", "_m_s"), Some(UnitSystem::Si));
        assert_eq!(unit_of("extension_force", " (N)"), Some(UnitSystem::Si));
        assert_eq!(
            unit_of("extension_force", "_lbf"),
            Some(UnitSystem::Imperial)
        );
        assert_eq!(unit_of("velocity", "_lbf"), None);
        assert_eq!(unit_of("extension_force", "_total"), None);
    }
}
