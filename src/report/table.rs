//! CSV tables (the output contract of DESIGN.md) and aligned text tables for the console.
//!
//! Neighbours: uses nothing else in the crate; used by `commands::comfort`, `commands::frf`,
//! `commands::identify`, `commands::linearise`, `commands::mounts`, `commands::reproduction`,
//! `commands::shake_summary`, `commands::simulate`, `commands::summary`, `commandses`,
//! `report::carpet`, `report::markdown`.

/// A table with a header row, rendered as CSV or as aligned text.
#[derive(Clone, Debug, Default)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows of cells, already formatted.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these columns.
    pub fn new(header: &[&str]) -> Table {
        Table {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Append a row.
    pub fn push(&mut self, row: Vec<String>) {
        debug_assert_eq!(row.len(), self.header.len());
        self.rows.push(row);
    }

    /// CSV bytes (RFC 4180 quoting by the csv crate).
    pub fn to_csv(&self) -> Vec<u8> {
        let mut w = csv::Writer::from_writer(Vec::new());
        // Writing into a Vec cannot fail; the only error csv reports is I/O.
        let _ = w.write_record(&self.header);
        for r in &self.rows {
            let _ = w.write_record(r);
        }
        w.into_inner().unwrap_or_default()
    }

    /// Aligned plain text, for the console.
    pub fn to_text(&self) -> String {
        let widths: Vec<usize> = (0..self.header.len())
            .map(|c| {
                self.rows
                    .iter()
                    .map(|r| r[c].chars().count())
                    .chain(std::iter::once(self.header[c].chars().count()))
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: &[String]| {
            let parts: Vec<String> = cells
                .iter()
                .zip(&widths)
                .map(|(c, w)| format!("{c:<w$}"))
                .collect();
            parts.join("  ").trim_end().to_string()
        };
        let mut out = line(&self.header);
        out.push('\n');
        for r in &self.rows {
            out.push_str(&line(r));
            out.push('\n');
        }
        out
    }

    /// A GitHub-flavoured markdown table.
    pub fn to_markdown(&self) -> String {
        let mut out = format!("| {} |\n", self.header.join(" | "));
        out.push_str(&format!("|{}\n", "---|".repeat(self.header.len())));
        for r in &self.rows {
            out.push_str(&format!("| {} |\n", r.join(" | ")));
        }
        out
    }
}

/// CSV written row by row, the same bytes as [`Table::to_csv`] of the same cells, for
/// tables too long to hold as cells (frf.csv at 100,000 points: two million rows, whose cells
/// as `String`s took several times the file's size).
pub struct CsvRows(csv::Writer<Vec<u8>>);

impl CsvRows {
    /// A CSV with this header row.
    pub fn new(header: &[&str]) -> CsvRows {
        let mut w = csv::Writer::from_writer(Vec::new());
        // Writing into a Vec cannot fail; the only error csv reports is I/O.
        let _ = w.write_record(header);
        CsvRows(w)
    }

    /// Append a row.
    pub fn push<I, T>(&mut self, row: I)
    where
        I: IntoIterator<Item = T>,
        T: AsRef<[u8]>,
    {
        let _ = self.0.write_record(row);
    }

    /// The CSV bytes.
    pub fn into_bytes(self) -> Vec<u8> {
        self.0.into_inner().unwrap_or_default()
    }
}

/// Full-precision number for CSV (shortest text that reads back to the same f64). NaN, the
/// crate's "undefined", is an empty cell; ±∞ prints as `inf` behind
/// `NON_FINITE_MARK` (`report::finite`), which [`crate::report::write_artifacts`] refuses to write (an
/// internal error: no file ever carries an overflowed number), whatever words surround it.
pub fn num(x: f64) -> String {
    let mark = super::finite::NON_FINITE_MARK;
    if x.is_finite() {
        format!("{x}")
    } else if x.is_nan() {
        String::new()
    } else if x > 0.0 {
        format!("{mark}inf")
    } else {
        format!("-{mark}inf")
    }
}

/// A number to `sig` significant figures, for people.
pub fn sig(x: f64, sig: usize) -> String {
    if !x.is_finite() {
        return num(x);
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    let decimals = (sig as i32 - 1 - mag).max(0) as usize;
    if !(-4..6).contains(&mag) {
        format!("{:.*e}", sig.saturating_sub(1), x)
    } else {
        format!("{x:.decimals$}")
    }
}

/// [`sig`] to 4 figures without trailing zeros, for a number written in a label (124, not
/// 124.0; 0.25, not 0.2500).
pub fn plain(x: f64) -> String {
    let s = sig(x, 4);
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// True for a dimensionless unit as a study writes it: "1" (SI's unit one), "" or a dash.
pub fn dimensionless(unit: &str) -> bool {
    matches!(unit.trim(), "" | "1" | "-" | "—")
}

/// A unit for a table's unit cell: "—" for a dimensionless quantity (never a bare "1").
pub fn unit_cell(unit: &str) -> String {
    if dimensionless(unit) {
        "—".into()
    } else {
        unit.strip_prefix("1 ").unwrap_or(unit).to_string()
    }
}

/// A unit to follow a number in a sentence: " lbf/in", or nothing for a dimensionless one
/// ("0.3461", not "0.3461 1").
pub fn unit_after(unit: &str) -> String {
    if dimensionless(unit) {
        String::new()
    } else {
        format!(" {}", unit.strip_prefix("1 ").unwrap_or(unit))
    }
}

/// "name (unit)" for an axis or a table's row label; just the name when dimensionless.
pub fn labelled(name: &str, unit: &str) -> String {
    if dimensionless(unit) {
        name.to_string()
    } else {
        format!("{name} ({})", unit.strip_prefix("1 ").unwrap_or(unit))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dimensionless_unit_is_a_dash_in_tables_and_nothing_in_sentences() {
        assert_eq!(plain(124.0), "124");
        assert_eq!(plain(166.6667), "166.7");
        assert_eq!(unit_cell("1"), "—");
        assert_eq!(unit_cell(""), "—");
        assert_eq!(unit_cell("lbf/in"), "lbf/in");
        assert_eq!(unit_cell("1 (× static)"), "(× static)");
        assert_eq!(format!("0.3461{}", unit_after("1")), "0.3461");
        assert_eq!(format!("887.7{}", unit_after("lbf/in")), "887.7 lbf/in");
        assert_eq!(
            labelled("suspension_damping_factor", "1"),
            "suspension_damping_factor"
        );
        assert_eq!(labelled("noise", "lbf"), "noise (lbf)");
    }

    #[test]
    fn sig_figures() {
        assert_eq!(sig(12.1121, 4), "12.11");
        assert_eq!(sig(0.0123456, 3), "0.0123");
        assert_eq!(sig(1234.6, 3), "1235");
    }

    #[test]
    fn csv_has_header_and_rows() {
        let mut t = Table::new(&["a", "b"]);
        t.push(vec!["1".into(), "x,y".into()]);
        assert_eq!(String::from_utf8(t.to_csv()).unwrap(), "a,b\n1,\"x,y\"\n");
    }

    #[test]
    fn csv_rows_write_the_bytes_of_the_same_table() {
        let cells = [["a", "1.5"], ["with, comma", "say \"x\""], ["", "e\nf"]];
        let mut t = Table::new(&["name", "value"]);
        let mut rows = CsvRows::new(&["name", "value"]);
        for r in cells {
            t.push(r.iter().map(|c| c.to_string()).collect());
            rows.push(r);
        }
        assert_eq!(rows.into_bytes(), t.to_csv());
    }
}
