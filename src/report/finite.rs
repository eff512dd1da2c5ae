//! The guard that no written file carries a non-finite number (issue 12 class 5), aimed at
//! numbers, not words (issue 20 item 4): a study named "Infinity Q50 corner" or a seed source
//! "H-inf" is the user's text and is written as given.
//!
//! Two checks. Where the crate formats a number (`table::num` and the formatters built on
//! it) an infinite value is written behind [`NON_FINITE_MARK`], so a table cell or a
//! figure that overflowed is found whatever text surrounds it. Numbers formatted another way
//! (`format!` in a label) are caught by the words Rust prints for them (`inf`, `NaN`), looked
//! for only outside the text the study gave (`Artifacts::user_text`).
//!
//! Neighbours: uses nothing else in the crate; used by `report`, `report::table`.

/// Put before the text of every infinite number the crate's formatters write: a Unicode
/// noncharacter (U+FDD0), which the standard reserves for a program's internal use, so no
/// text a user types or a file holds is mistaken for it. It never reaches a file: a file
/// holding it is refused, and the console strips it ([`strip_marks`]).
pub const NON_FINITE_MARK: char = '\u{FDD0}';

/// How Rust (and C, Python) print non-finite numbers; as a whole word in a written file each
/// is a number that overflowed or a 0/0 (`-inf%`, `NaN`).
const NON_FINITE_WORDS: [&str; 4] = ["inf", "NaN", "infinity", "Infinity"];

/// Characters the writers escape or split on (XML, markdown tables, lines): a user text is
/// recognised in a file by its runs free of them.
const ESCAPED: [char; 7] = ['&', '<', '>', '"', '|', '\n', '\r'];

/// `text` without [`NON_FINITE_MARK`]: what the console prints.
pub fn strip_marks(text: &str) -> String {
    text.replace(NON_FINITE_MARK, "")
}

fn non_finite_word(line: &str) -> Option<&str> {
    line.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .find(|w| NON_FINITE_WORDS.contains(w))
}

/// The first non-finite number in a text artifact: (1-based line, the word).
pub fn first_non_finite(contents: &[u8]) -> Option<(usize, String)> {
    first_outside(&String::from_utf8_lossy(contents), &[])
}

/// The runs of the user's texts that hold a non-finite word ("Infinity Q50 corner", "H-inf"):
/// where such a word stands in a file it is the user's, not a number.
fn user_runs(user_text: &[String]) -> Vec<String> {
    let mut runs: Vec<String> = user_text
        .iter()
        .flat_map(|t| t.split(ESCAPED))
        .map(str::trim)
        .filter(|r| non_finite_word(r).is_some())
        .map(str::to_string)
        .collect();
    // Longest first, so a run inside a longer one never splits it.
    runs.sort_by(|a, b| b.len().cmp(&a.len()).then_with(|| a.cmp(b)));
    runs.dedup();
    runs
}

/// The first non-finite number in `text` once the user's `runs` are blanked out: a marked
/// one anywhere, or a non-finite word outside the runs.
fn first_outside(text: &str, runs: &[String]) -> Option<(usize, String)> {
    for (i, line) in text.lines().enumerate() {
        if let Some(at) = line.find(NON_FINITE_MARK) {
            let after = &line[at + NON_FINITE_MARK.len_utf8()..];
            let word = after.split(|c: char| !c.is_alphanumeric()).next();
            return Some((i + 1, word.unwrap_or_default().to_string()));
        }
        // Most lines hold no such word: the user's runs are blanked only where one stands.
        if non_finite_word(line).is_none() {
            continue;
        }
        let mut rest = line.to_string();
        for r in runs {
            if rest.contains(r.as_str()) {
                rest = rest.replace(r.as_str(), " ");
            }
        }
        if let Some(w) = non_finite_word(&rest) {
            return Some((i + 1, w.to_string()));
        }
    }
    None
}

/// The first non-finite number in `contents`, the study's `user_text` not counted.
pub(super) fn first_non_finite_beside(
    contents: &[u8],
    user_text: &[String],
) -> Option<(usize, String)> {
    first_outside(&String::from_utf8_lossy(contents), &user_runs(user_text))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn user_words_pass_and_numbers_beside_them_do_not() {
        let user = vec!["Infinity Q50 corner".to_string(), "H-inf".to_string()];
        let ok = "# Infinity Q50 corner\n| source | H-inf |\n<text>Infinity Q50 corner</text>\n";
        assert_eq!(first_non_finite_beside(ok.as_bytes(), &user), None);
        // Without the study's texts the same words read as numbers (the old guard).
        assert_eq!(first_non_finite(ok.as_bytes()).map(|x| x.0), Some(1));
        // A number beside the user's text is still found, formatted by the crate or not.
        let bad = format!("| H-inf | {NON_FINITE_MARK}inf |\n");
        assert_eq!(
            first_non_finite_beside(bad.as_bytes(), &user),
            Some((1, "inf".to_string()))
        );
        let raw = "Infinity Q50 corner: -inf%\n";
        assert_eq!(
            first_non_finite_beside(raw.as_bytes(), &user),
            Some((1, "inf".to_string()))
        );
        // The mark is found even inside what looks like the user's text.
        let inside = format!("Infinity Q50 corner {NON_FINITE_MARK}NaN\n");
        assert!(first_non_finite_beside(inside.as_bytes(), &user).is_some());
    }
}
