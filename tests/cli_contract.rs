//! The command line's output contract (DESIGN.md, issue 12 classes 7 and 8): exit codes, a
//! closed stdout, nothing written on bad input, and the default output folder.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};

use common::{assert_refused, optimise, replaced_once, scratch_dir};

fn quarter_car() -> String {
    std::fs::read_to_string("studies/quarter_car_a3.toml").unwrap()
}

#[test]
fn a_closed_stdout_ends_the_printing_not_the_run() {
    // `optimise modes … | head` closes the pipe before the table is printed; the read end is
    // closed here before the binary even starts, so every write to stdout fails with EPIPE.
    let dir = scratch_dir("contract_pipe");
    let mut child = Command::new(env!("CARGO_BIN_EXE_optimise"))
        .args(["modes", "studies/quarter_car_a3.toml", "--out"])
        .arg(&dir)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(dir.join("modes.csv").exists());
}

#[test]
fn a_frequency_too_high_to_plot_is_bad_input_located() {
    let dir = scratch_dir("contract_stop_hz");
    let study = dir.join("study.toml");
    let text = replaced_once(
        &quarter_car(),
        "values_hz = [0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 40]",
        "start_hz = 1\nstop_hz = 1e300\npoints = 10",
    );
    std::fs::write(&study, text).unwrap();
    let out = dir.join("out");
    let args = [
        "frf",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    assert_refused(
        "stop_hz = 1e300",
        &args,
        &out,
        &["out of range", "frequency.stop_hz", "100000 Hz", "1e300"],
    );
    let args = [
        "frf",
        "studies/quarter_car_a3.toml",
        "--grid",
        "1:2:1000000000",
    ];
    let run = optimise(&args);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(
        run.stderr.contains("at most 100000 points"),
        "{}",
        run.stderr
    );
}

#[test]
fn an_over_long_output_name_is_refused_before_any_file_is_written() {
    let dir = scratch_dir("contract_long_name");
    let study = dir.join("study.toml");
    let long = "a".repeat(250);
    let text = quarter_car().replace("body_acceleration", &long);
    std::fs::write(&study, text).unwrap();
    let out = dir.join("out");
    let args = [
        "frf",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    assert_refused(
        "250-character output name",
        &args,
        &out,
        &["outputs", "1 to 64 characters"],
    );
}

#[test]
fn an_out_folder_that_cannot_be_made_is_bad_input() {
    let dir = scratch_dir("contract_out_file");
    let file = dir.join("a_file");
    std::fs::write(&file, "").unwrap();
    let run = optimise(&[
        "modes",
        "studies/quarter_car_a3.toml",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("--out"), "{}", run.stderr);
}

#[test]
fn unreadable_inputs_are_bad_input() {
    let dir = scratch_dir("contract_unreadable");
    let folder = dir.join("folder.csv");
    std::fs::create_dir_all(&folder).unwrap();
    let out = dir.join("out");
    let (f, o) = (folder.to_str().unwrap(), out.to_str().unwrap());
    for args in [
        vec!["modes", f, "--out", o],
        vec!["comfort", f, "--column", "a", "--units", "m/s2", "--out", o],
        vec!["linearise", f, "--out", o],
        vec!["identify", f, "--force", "f", "--response", "a", "--out", o],
    ] {
        assert_refused(args[0], &args, &out, &["folder.csv"]);
    }
}

#[test]
fn without_out_a_run_writes_to_untracked_results_never_reports() {
    let dir = scratch_dir("contract_default_out");
    std::fs::copy("studies/quarter_car_a3.toml", dir.join("corner.toml")).unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_optimise"))
        .args(["modes", "corner.toml"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(0));
    assert!(dir.join("results/corner/modes.csv").exists());
    assert!(!dir.join("reports").exists());
    let ignore = std::fs::read_to_string(".gitignore").unwrap();
    assert!(ignore.lines().any(|l| l.trim() == "results/"), "{ignore}");
}

#[test]
fn regenerate_gives_every_command_its_own_out() {
    let script = std::fs::read_to_string(Path::new("reports/regenerate.sh")).unwrap();
    let runs: Vec<&str> = script
        .lines()
        .map(str::trim)
        .filter(|l| l.contains("run ") && !l.starts_with("run()") && !l.starts_with('#'))
        .collect();
    assert!(runs.len() >= 5, "{runs:?}");
    for line in runs {
        assert!(
            line.contains("--out \"reports/") || line.contains("--out reports/"),
            "{line}"
        );
    }
}
