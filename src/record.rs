//! Data files: CSV records of transients (time, force, responses), force histories, damper
//! curves and road profiles. A header row names the columns; every value must be a finite
//! number. Errors name the file, the row (the file's line number, header = 1) and column
//! (1-based) and the column's name — bad data is normal input (exit 2).
//!
//! Layer: the ground (the one CSV reader; nothing from the crate below it). `study`
//! reads the files a study names with it, `commands` the records, damper curves and
//! comfort inputs a user names on the command line.

use std::path::{Path, PathBuf};

/// Most data rows a file may hold: a ten-minute ride at 1 kHz is 600 000; ten million is
/// hours of it and about 80 MB per column in memory.
pub const MAX_ROWS: usize = 10_000_000;

/// Largest magnitude a sample may have. No physical record comes near it; past it the squares
/// and fourth powers of r.m.s. and VDV, and products in the models, overflow to infinity.
pub const MAX_MAGNITUDE: f64 = 1.0e30;

/// Why a data file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file could not be read.
    #[error("{path}: cannot read the data file: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A named column is not in the header.
    #[error("{path}:{row}: no column `{column}`; the columns are {available}")]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// Line number of the header.
        row: usize,
        /// The column asked for.
        column: String,
        /// The header's names.
        available: String,
    },
    /// A cell, a row or the sampling is wrong.
    #[error("{path}:{row}:{column}: column `{name}`: {message}")]
    Bad {
        /// The file.
        path: PathBuf,
        /// Line number (header = 1).
        row: usize,
        /// 1-based column.
        column: usize,
        /// Column name.
        name: String,
        /// What was expected and what was found.
        message: String,
    },
    /// The file has the wrong shape (no rows, a row of the wrong length).
    #[error("{path}:{row}: {message}")]
    Shape {
        /// The file.
        path: PathBuf,
        /// Line number.
        row: usize,
        /// What is wrong.
        message: String,
    },
}

/// Named columns read from a CSV file.
#[derive(Clone, Debug, PartialEq)]
pub struct Columns {
    /// The file.
    pub path: PathBuf,
    /// Names asked for, in order.
    pub names: Vec<String>,
    /// 1-based position of each in the file.
    pub positions: Vec<usize>,
    /// Values, one vector per name.
    pub values: Vec<Vec<f64>>,
    /// Line number of each row (for messages about a sample).
    pub lines: Vec<usize>,
    /// Line number of the header row (for messages about a column's name).
    pub header_line: usize,
}

/// Read the named columns of `path` (other columns are ignored); at least `min_rows` data
/// rows. Every cell of a named column must be a finite number; lines starting with `#` are
/// comments. Line numbers in messages are the file's own.
pub fn read_columns(path: &Path, names: &[&str], min_rows: usize) -> Result<Columns, RecordError> {
    let bytes = std::fs::read(path).map_err(|source| RecordError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = valid.iter().filter(|&&b| b == b'\n').count() + 1;
        let column = valid.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        RecordError::Shape {
            path: path.to_path_buf(),
            row: line,
            message: format!(
                "column {column}: expected UTF-8 text, found the byte 0x{:02x}",
                e.as_bytes()[valid.len()]
            ),
        }
    })?;
    parse_columns(path, &text, names, min_rows)
}

/// The text without its comment lines, and the file line of each kept line. Comments are
/// dropped here rather than by the csv reader, whose line numbers would not count them.
fn without_comments(text: &str) -> (String, Vec<usize>) {
    let mut kept = String::with_capacity(text.len());
    let mut original = Vec::new();
    for (i, l) in text.lines().enumerate() {
        if !l.trim_start().starts_with('#') {
            kept.push_str(l);
            kept.push('\n');
            original.push(i + 1);
        }
    }
    (kept, original)
}

/// [`read_columns`] on text already read; `path` names the file in messages.
pub fn parse_columns(
    path: &Path,
    text: &str,
    names: &[&str],
    min_rows: usize,
) -> Result<Columns, RecordError> {
    // A byte-order mark (spreadsheets write one) is not part of the first line's text.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim().is_empty() {
        return Err(RecordError::Shape {
            path: path.to_path_buf(),
            row: 1,
            message: format!(
                "the file is empty: expected a header row naming the columns ({})",
                names.join(", ")
            ),
        });
    }
    let (kept, original) = without_comments(text);
    // Counted once: evaluated per row (an eager `unwrap_or`) it made reading quadratic in rows.
    let last_line = text.lines().count();
    let file_line = |pos: Option<&csv::Position>| {
        let csv_line = pos.map_or(1, |p| p.line()).max(1);
        original
            .get((csv_line - 1) as usize)
            .copied()
            .unwrap_or(last_line)
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(kept.as_bytes());
    let shape = |row: usize, message: String| RecordError::Shape {
        path: path.to_path_buf(),
        row,
        message,
    };
    let header_record = reader.headers().map_err(|e| {
        shape(
            file_line(None),
            format!("cannot read the header row: {}", csv_cause(&e)),
        )
    })?;
    let header_row = file_line(header_record.position());
    let header: Vec<String> = header_record.iter().map(str::to_string).collect();
    let positions = column_positions(path, &header, header_row, names)?;
    let mut values = vec![Vec::new(); names.len()];
    let mut lines = Vec::new();
    for rec in reader.records() {
        let rec = rec.map_err(|e| {
            shape(
                file_line(e.position()),
                format!(
                    "not a CSV row of {} fields: {}",
                    header.len(),
                    csv_cause(&e)
                ),
            )
        })?;
        let row = file_line(rec.position());
        for (k, &p) in positions.iter().enumerate() {
            values[k].push(cell_value(path, &rec, row, p, names[k])?);
        }
        if lines.len() == MAX_ROWS {
            return Err(shape(
                row,
                format!("expected at most {MAX_ROWS} data rows (the documented limit), found more"),
            ));
        }
        lines.push(row);
    }
    if lines.len() < min_rows {
        return Err(shape(
            lines.last().copied().unwrap_or(header_row),
            format!(
                "expected at least {min_rows} data rows, found {}",
                lines.len()
            ),
        ));
    }
    Ok(Columns {
        path: path.to_path_buf(),
        names: names.iter().map(|s| s.to_string()).collect(),
        positions: positions.iter().map(|p| p + 1).collect(),
        values,
        lines,
        header_line: header_row,
    })
}

/// The number in field `p` of record `rec` (file row `row`, column `name`): finite and no
/// larger than [`MAX_MAGNITUDE`].
fn cell_value(
    path: &Path,
    rec: &csv::StringRecord,
    row: usize,
    p: usize,
    name: &str,
) -> Result<f64, RecordError> {
    let bad = |message: String| RecordError::Bad {
        path: path.to_path_buf(),
        row,
        column: p + 1,
        name: name.to_string(),
        message,
    };
    let cell = rec.get(p).unwrap_or("");
    let v: f64 = cell
        .parse()
        .map_err(|_| bad(format!("expected a number, found `{cell}`")))?;
    if !v.is_finite() {
        return Err(bad(format!("expected a finite number, found `{cell}`")));
    }
    if v.abs() > MAX_MAGNITUDE {
        return Err(bad(format!(
            "out of range: expected a magnitude up to {MAX_MAGNITUDE:e}, found `{cell}`"
        )));
    }
    Ok(v)
}

/// What the csv reader found wrong, without its own record and line numbers: those count the
/// text after comment lines are dropped, so they would contradict the file line given.
fn csv_cause(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("found {len} fields, expected {expected_len} as in the header"),
        csv::ErrorKind::Utf8 { err, .. } => format!("invalid UTF-8 in field {}", err.field() + 1),
        csv::ErrorKind::Io(err) => err.to_string(),
        _ => "the row cannot be read as CSV".to_string(),
    }
}

/// 0-based position of each of `names` in `header`.
fn column_positions(
    path: &Path,
    header: &[String],
    header_row: usize,
    names: &[&str],
) -> Result<Vec<usize>, RecordError> {
    names
        .iter()
        .map(|name| {
            header
                .iter()
                .position(|h| h == name)
                .ok_or_else(|| RecordError::MissingColumn {
                    path: path.to_path_buf(),
                    row: header_row,
                    column: name.to_string(),
                    available: header
                        .iter()
                        .map(|h| format!("`{h}`"))
                        .collect::<Vec<_>>()
                        .join(", "),
                })
        })
        .collect()
}

/// Relative spread of sampling intervals accepted as even (loggers print rounded times).
pub const EVEN_SAMPLING: f64 = 0.01;

impl Columns {
    fn bad(&self, col: usize, sample: usize, message: String) -> RecordError {
        RecordError::Bad {
            path: self.path.clone(),
            row: self.lines[sample],
            column: self.positions[col],
            name: self.names[col].clone(),
            message,
        }
    }

    /// Check column `col` ascends strictly (an abscissa: time, velocity, distance).
    pub fn ascending(&self, col: usize) -> Result<(), RecordError> {
        let v = &self.values[col];
        for i in 1..v.len() {
            if v[i] <= v[i - 1] {
                return Err(self.bad(
                    col,
                    i,
                    format!(
                        "must increase from row to row: {} follows {}",
                        v[i],
                        v[i - 1]
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Check column `col` ascends in even steps and return the step (the methods that
    /// transform samples — FFT, the DAMP17 staircase sum — assume one δt).
    pub fn even_step(&self, col: usize) -> Result<f64, RecordError> {
        self.ascending(col)?;
        let v = &self.values[col];
        let dt = (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64;
        for i in 1..v.len() {
            let step = v[i] - v[i - 1];
            if (step - dt).abs() > EVEN_SAMPLING * dt {
                return Err(self.bad(
                    col,
                    i,
                    format!(
                        "uneven sampling: a step of {step} where the record's mean step is {dt} (more than {}% apart); resample the record to a constant interval",
                        EVEN_SAMPLING * 100.0
                    ),
                ));
            }
        }
        Ok(dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_line_and_column_of_a_bad_cell() {
        let p = Path::new("d.csv");
        let e = parse_columns(p, "a,b\n1,2\n3,x\n", &["a", "b"], 0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "d.csv:3:2: column `b`: expected a number, found `x`"
        );
        let e = parse_columns(p, "a,b\n1,NaN\n", &["a", "b"], 0).unwrap_err();
        assert!(e.to_string().starts_with("d.csv:2:2: column `b`"), "{e}");
        let e = parse_columns(p, "# c\na,c\n1,2\n", &["a", "b"], 0).unwrap_err();
        assert!(e.to_string().starts_with("d.csv:2: no column `b`"), "{e}");
    }

    #[test]
    fn out_of_range_samples_empty_files_and_byte_order_marks() {
        let p = Path::new("d.csv");
        let e = parse_columns(p, "a\n1\n-1e200\n", &["a"], 0).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("d.csv:3:1: column `a`: out of range"),
            "{e}"
        );
        let e = parse_columns(p, "", &["a"], 0).unwrap_err();
        assert!(
            e.to_string().starts_with("d.csv:1: the file is empty"),
            "{e}"
        );
        let e = parse_columns(p, "\n  \n", &["a"], 0).unwrap_err();
        assert!(e.to_string().contains("empty"), "{e}");
        let c = parse_columns(p, "\u{feff}# note\na\n1\n", &["a"], 1).unwrap();
        assert_eq!((c.values[0].clone(), c.lines.clone()), (vec![1.0], vec![3]));
    }

    #[test]
    fn invalid_utf8_names_its_line_and_column() {
        let dir = std::env::temp_dir().join(format!("shake_record_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("bad.csv");
        std::fs::write(&p, b"a,b\n1,2\n3,\xff\n").unwrap();
        let e = read_columns(&p, &["a"], 0).unwrap_err().to_string();
        let _ = std::fs::remove_dir_all(&dir);
        assert!(
            e.ends_with(":3: column 3: expected UTF-8 text, found the byte 0xff"),
            "{e}"
        );
    }

    #[test]
    fn skips_comments_and_reports_file_lines() {
        let c = parse_columns(
            Path::new("d.csv"),
            "# note\na,b\n1,2\n# more\n3,4\n",
            &["b"],
            2,
        )
        .unwrap();
        assert_eq!(c.values, vec![vec![2.0, 4.0]]);
        assert_eq!(c.lines, vec![3, 5]);
        assert_eq!(c.positions, vec![2]);
    }
}
