//! Shared helpers for the reproduction tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use shake::study::Study;

/// A shipped study, loaded.
pub fn study(name: &str) -> Study {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies")
        .join(name);
    Study::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Half a unit in the last printed place of a thesis figure ("7.75" → 0.005, "9" → 0.5):
/// the tolerance that says "the exact value rounds to what the thesis prints".
pub fn printed_tolerance(printed: &str) -> f64 {
    let decimals = printed.split('.').nth(1).map(|d| d.len()).unwrap_or(0);
    0.5 * 10f64.powi(-(decimals as i32))
}

/// Assert that `computed` rounds to the thesis's `printed` value.
pub fn assert_rounds_to(what: &str, printed: &str, computed: f64) {
    let seed: f64 = printed.parse().unwrap();
    let tol = printed_tolerance(printed);
    assert!(
        (computed - seed).abs() <= tol + 1e-12,
        "{what}: thesis prints {printed}, computed {computed} (tolerance ±{tol})"
    );
}

/// Assert that the thesis's printed value does NOT follow from its inputs (so the test records
/// a slip rather than silently passing), and that the computed value equals an independent
/// exact evaluation.
pub fn assert_thesis_slip(what: &str, printed: &str, computed: f64, exact: f64, rel_tol: f64) {
    let seed: f64 = printed.parse().unwrap();
    let tol = printed_tolerance(printed);
    assert!(
        (computed - seed).abs() > tol,
        "{what}: expected the thesis's {printed} not to follow from its inputs, but computed {computed} rounds to it"
    );
    assert!(
        ((computed - exact) / exact).abs() <= rel_tol,
        "{what}: computed {computed}, independent exact value {exact}"
    );
}

/// A fresh empty folder under the target directory.
pub fn scratch_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// What one run of the `optimise` binary did.
pub struct Cli {
    /// Exit code (-1 when killed by a signal).
    pub code: i32,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
}

/// Run the `optimise` binary from the crate root (so `studies/…` paths resolve).
pub fn optimise(args: &[&str]) -> Cli {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_optimise"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    Cli {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
    }
}

/// Run `optimise` on bad input and assert the contract: exit 2, every fragment in the message,
/// no panic, nothing written to `out`.
pub fn assert_refused(what: &str, args: &[&str], out: &Path, fragments: &[&str]) {
    let run = optimise(args);
    assert_eq!(run.code, 2, "{what}: {}", run.stderr);
    for f in fragments {
        assert!(
            run.stderr.contains(f),
            "{what}: expected `{f}` in {}",
            run.stderr
        );
    }
    assert!(!run.stderr.contains("panicked"), "{what}: {}", run.stderr);
    assert!(!out.exists(), "{what}: output written despite bad input");
}

/// The first line of a text file (a CSV header).
pub fn header(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines().next().unwrap_or_default().to_string()
}

/// `base` with `from` replaced by `to`; `from` must occur exactly once, so an edit of a shipped
/// study cannot silently miss or hit twice.
pub fn replaced_once(base: &str, from: &str, to: &str) -> String {
    assert_eq!(base.matches(from).count(), 1, "`{from}` must occur once");
    base.replace(from, to)
}

/// 1-based line of the first occurrence of `needle` in `text`.
pub fn line_of(text: &str, needle: &str) -> usize {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` not in text"));
    text[..at].matches('\n').count() + 1
}
