//! docs/reproduction.md's main-job rows come from runs (issue 19 item 6): each row is rebuilt
//! here from a fresh `optimise mounts` run of its study — the objective as built and at the
//! optimum, the change, where the peak lies, every variable (with the bound it sits on) and
//! every constraint at its limit — and must appear in the doc verbatim. A run that moves any
//! printed figure fails this test with the row to paste.

mod common;

use std::collections::BTreeMap;

use shake::report::table::{plain, sig};

/// One row of optimum.csv: value, unit, at_bound.
struct Row {
    value: f64,
    at_bound: String,
}

fn optimum_csv(dir: &std::path::Path) -> BTreeMap<String, Row> {
    let text = std::fs::read_to_string(dir.join("optimum.csv")).unwrap();
    let mut rows = BTreeMap::new();
    for line in text.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        if let Ok(value) = cells[1].parse::<f64>() {
            let at_bound = cells.get(3).copied().unwrap_or_default().to_string();
            rows.insert(cells[0].to_string(), Row { value, at_bound });
        }
    }
    rows
}

/// The as-built objective from the console's first line, "…: optimum body_z = X (Y as built)".
fn as_built_from_console(stdout: &str) -> f64 {
    let line = stdout.lines().next().unwrap();
    let open = line.rfind('(').unwrap();
    let close = line[open..].find(" as built").unwrap();
    line[open + 1..open + close].parse().unwrap()
}

/// The row docs/reproduction.md must hold for `study_file`, from a fresh run.
fn row_from_run(study_file: &str, label: &str) -> String {
    let s = common::study(study_file);
    let problem = s.optimisation.as_ref().unwrap();
    let dir = common::scratch_dir(&format!("reproduction_doc_{label}"));
    let out = dir.to_str().unwrap();
    let run = common::optimise(&["mounts", &format!("studies/{study_file}"), "--out", out]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let csv = optimum_csv(&dir);
    let (a, b) = (as_built_from_console(&run.stdout), csv["objective"].value);
    let om = &problem.objective.measure;
    let variables: Vec<String> = problem
        .variables
        .iter()
        .map(|v| {
            // A variable on a bound prints the bound: the solver's last 1e-10 is not a figure.
            let r = &csv[&v.name];
            match r.at_bound.as_str() {
                "lower" => format!("{} {} (lower bound)", v.name, plain(v.lower)),
                "upper" => format!("{} {} (upper bound)", v.name, plain(v.upper)),
                _ => format!("{} {}", v.name, sig(r.value, 3)),
            }
        })
        .collect();
    let active: Vec<&str> = problem
        .constraints
        .iter()
        .map(|c| c.name.as_str())
        .filter(|name| {
            let (v, m) = (&csv[*name].value, &csv[&format!("{name}.margin")].value);
            m.abs() <= 1e-6 * v.abs().max(1e-300)
        })
        .collect();
    format!(
        "| main job ({label}): peak {}/P3, {}–{} Hz | — | {} vs {} as built ({:+.0}%), peak at {} Hz | {}; at its limit: {} |",
        s.outputs[om.output].name,
        plain(om.band_hz.0),
        plain(om.band_hz.1),
        sig(b, 4),
        sig(a, 4),
        100.0 * (b / a - 1.0),
        plain(csv["objective_frequency_hz"].value),
        variables.join(", "),
        if active.is_empty() {
            "none".to_string()
        } else {
            active.join(", ")
        }
    )
}

fn assert_in_doc(row: &str) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/reproduction.md");
    let doc = std::fs::read_to_string(path).unwrap();
    assert!(
        doc.lines().any(|l| l == row),
        "docs/reproduction.md does not hold this run's row; paste it in place of the old one:\n{row}"
    );
}

#[test]
fn shake_main_job_row_matches_a_fresh_run() {
    assert_in_doc(&row_from_run("hillman_minx_1968_shake.toml", "shake model"));
}

#[test]
fn six_dof_main_job_row_matches_a_fresh_run() {
    assert_in_doc(&row_from_run("hillman_minx_1968.toml", "six-DOF"));
}
