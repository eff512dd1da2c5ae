//! Issue 20 item 2: no report carries a number, unit or table name the study did not give.
//! An SI powertrain study and an SI absorber study (tests/fixtures/, numbers of their own,
//! no notes or sources) are run; their report.md, report.html, SVG plots and stdout must hold
//! none of the thesis-only strings below — the Hillman pitch-plane paragraph of
//! `optimise powertrain` (A.2.3's 7.685 and 9.042 Hz) and the Den Hartog section's 19 Hz,
//! lbf/in, lbf·s/in and "as built (Table 3.1)" were such text before.

mod common;

use std::path::Path;

use common::{optimise, scratch_dir};

/// Strings only the thesis's own studies may carry (thesis tables, sections, figures, units
/// and the car's name).
const THESIS_ONLY: [&str; 16] = [
    "Table 3.1",
    "Table 3.2",
    "Table 5.1",
    "Table 5.2",
    "A.2.3",
    "A.2.6",
    "A.4",
    "§",
    "7.685",
    "9.042",
    "19 Hz",
    "lbf",
    "Hillman",
    "Minx",
    "thesis",
    "fig. ",
];

/// Every report text `dir` holds (markdown, HTML, SVG) and `stdout`, as (name, text).
fn texts(dir: &Path, stdout: &str) -> Vec<(String, String)> {
    let mut out = vec![("stdout".to_string(), stdout.to_string())];
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ["md", "html", "svg"].contains(&ext) {
            let text = std::fs::read_to_string(&path).unwrap();
            out.push((path.display().to_string(), text));
        }
    }
    out
}

fn assert_no_thesis_text(job: &str, fixture: &str, expect_files: &[&str]) -> Vec<(String, String)> {
    let dir = scratch_dir(&format!("report_text_{job}"));
    let study = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(fixture);
    let run = optimise(&[job, study.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert!(
        run.code == 0 || run.code == 3,
        "{job} {fixture}: exit {} {}",
        run.code,
        run.stderr
    );
    for f in expect_files {
        assert!(dir.join(f).is_file(), "{job} wrote no {f}");
    }
    let texts = texts(&dir, &run.stdout);
    for (name, text) in &texts {
        for s in THESIS_ONLY {
            if let Some(at) = text.find(s) {
                let from = text[..at].char_indices().rev().nth(80).map_or(0, |c| c.0);
                let to = (at + s.len() + 80).min(text.len());
                let to = (to..=text.len())
                    .find(|&i| text.is_char_boundary(i))
                    .unwrap();
                panic!("{name}: `{s}` in …{}…", &text[from..to]);
            }
        }
    }
    texts
}

#[test]
fn an_si_powertrain_report_holds_no_thesis_only_text() {
    let texts = assert_no_thesis_text(
        "powertrain",
        "powertrain_si.toml",
        &["report.md", "report.html"],
    );
    let md = &texts.iter().find(|t| t.0.ends_with("report.md")).unwrap().1;
    // The pitch-plane paragraph is generated from the study: its own mount heights (the front
    // pair 0.1016 m below the c.g.), in its own unit.
    assert!(md.contains("Restricted to z and pitch"), "{md}");
    assert!(
        md.contains("up to 0.1016 m above or below the c.g."),
        "{md}"
    );
}

#[test]
fn an_si_absorber_report_holds_no_thesis_only_text() {
    let texts = assert_no_thesis_text("mounts", "absorber_si.toml", &["report.md", "report.html"]);
    let md = &texts.iter().find(|t| t.0.ends_with("report.md")).unwrap().1;
    assert!(md.contains("Den Hartog's absorber formulas"), "{md}");
    // The main mass's frequency is the study's 21 Hz, units the study's.
    assert!(md.contains("frequency on its spring, 21 Hz"), "{md}");
    assert!(md.contains("engine_mounts stiffness (N/m)"), "{md}");
    assert!(md.contains("engine_mounts damping rate (N·s/m)"), "{md}");
    // The objective here is not normalised by the static deflection, so Den Hartog's
    // fixed-point magnification (a ratio to it) is not printed beside it.
    assert!(!md.contains("√(1 + 2/μ)"), "{md}");
    assert!(
        md.contains("| as built |"),
        "the as-built column is the study's label: {md}"
    );
    assert!(
        md.contains("| objective: peak of front_end_z (m/N) |"),
        "the objective row names its output and the study's unit: {md}"
    );
}
