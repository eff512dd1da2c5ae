//! Bad input is normal input: every mistake a user can type in a study or on the command line
//! gets exit code 2, a message naming the file, line:column and key, and no output written.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{line_of, replaced_once};

const SHIPPED: &str = include_str!("../studies/hillman_minx_1968.toml");

struct Outcome {
    code: Option<i32>,
    stderr: String,
    out_dir: PathBuf,
    study: PathBuf,
}

/// Write `text` as a study, run `optimise <command>` on it, return what happened.
fn run_text(name: &str, text: &str, command: &str, extra: &[&str]) -> Outcome {
    let dir = common::scratch_dir(&format!("bad_{name}"));
    let study = dir.join(format!("{name}.toml"));
    std::fs::write(&study, text).unwrap();
    let out_dir = dir.join("out");
    let output = Command::new(env!("CARGO_BIN_EXE_optimise"))
        .arg(command)
        .arg(&study)
        .arg("--out")
        .arg(&out_dir)
        .args(extra)
        .output()
        .unwrap();
    Outcome {
        code: output.status.code(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
        out_dir,
        study,
    }
}

/// The shipped study with `from` replaced by `to` (which must occur exactly once).
fn edited(from: &str, to: &str) -> String {
    replaced_once(SHIPPED, from, to)
}

/// Assert a bad-input outcome: exit 2, the file and line named, each fragment present, nothing written.
fn assert_bad(o: &Outcome, line: Option<usize>, fragments: &[&str]) {
    assert_eq!(o.code, Some(2), "stderr: {}", o.stderr);
    let path = o.study.display().to_string();
    assert!(o.stderr.contains(&path), "no file name in: {}", o.stderr);
    if let Some(l) = line {
        assert!(
            o.stderr.contains(&format!("{path}:{l}:")),
            "expected line {l} in: {}",
            o.stderr
        );
    }
    for f in fragments {
        assert!(o.stderr.contains(f), "expected `{f}` in: {}", o.stderr);
    }
    assert!(!o.stderr.contains("panicked"), "{}", o.stderr);
    assert!(!o.out_dir.exists(), "output written despite bad input");
}

fn check(name: &str, from: &str, to: &str, marker: &str, fragments: &[&str]) {
    let text = edited(from, to);
    let o = run_text(name, &text, "frf", &[]);
    assert_bad(&o, Some(line_of(&text, marker)), fragments);
}

#[test]
fn unknown_key_is_named_with_its_line() {
    check(
        "unknown_key",
        "inertia = 140            # j1, Table 3.1",
        "inertia = 140\ncolour = \"red\"",
        "colour",
        &["unknown field `colour`"],
    );
}

#[test]
fn wrong_type() {
    check(
        "wrong_type",
        "mass = 3.22              # m2, Table 3.1",
        "mass = \"heavy\"  # m2",
        "mass = \"heavy\"",
        &["`mass`: invalid type", "expected a number"],
    );
}

#[test]
fn missing_field() {
    let text = edited("to = \"rear_axle\"\n", "\n");
    let o = run_text("missing_field", &text, "modes", &[]);
    assert_bad(&o, None, &["missing field `to`"]);
}

#[test]
fn non_positive_and_non_finite_masses_inertias_stiffnesses() {
    check(
        "neg_mass",
        "mass = 0.347             # m3, Table 3.1",
        "mass = -0.347",
        "mass = -0.347",
        &[
            "bodies.front_axle.mass",
            "positive finite mass in lbf·s²/in",
        ],
    );
    check(
        "nan_mass",
        "mass = 0.347             # m3, Table 3.1",
        "mass = nan",
        "mass = nan",
        &["bodies.front_axle.mass"],
    );
    check(
        "zero_inertia",
        "inertia = 6660           # j2, Table 3.1",
        "inertia = 0",
        "inertia = 0",
        &["bodies.body.inertia", "pitch inertia"],
    );
    check(
        "inf_stiffness",
        "stiffness = 1800               # k5, Table 3.1",
        "stiffness = inf",
        "stiffness = inf",
        &["connectors.front_tyre.stiffness"],
    );
    check(
        "zero_stiffness",
        "stiffness = 534                # k2, Table 3.1",
        "stiffness = 0",
        "stiffness = 0",
        &[
            "connectors.engine_mount_rear.stiffness",
            "positive finite stiffness in lbf/in",
        ],
    );
}

#[test]
fn negative_damping() {
    check(
        "neg_damping",
        "engine_mount_rear = 0.91       # v_i2, Table 3.1",
        "engine_mount_rear = -0.91",
        "engine_mount_rear = -0.91",
        &["cases.inherent.damping.engine_mount_rear", "≥ 0"],
    );
    check(
        "neg_switch",
        "rear_suspension = { rate = [11.32, 1.87], below_hz = 3, rate_below = 5 }    # v4",
        "rear_suspension = { rate = [11.32, 1.87], below_hz = 3, rate_below = -5 }",
        "rate_below = -5",
        &["cases.full.damping.rear_suspension.rate_below"],
    );
}

#[test]
fn inverted_and_empty_bands() {
    let grid = "grid = \"thesis\"                # A.1.3 (DAMP14): 0.25–4 Hz by .25, 5–30 by 1, 40, 60, 80, 100";
    check(
        "inverted",
        grid,
        "start_hz = 20\nstop_hz = 10\npoints = 5",
        "start_hz",
        &["inverted band"],
    );
    check(
        "empty",
        grid,
        "start_hz = 10\nstop_hz = 10\npoints = 5",
        "start_hz",
        &["empty band"],
    );
    check(
        "few_points",
        grid,
        "start_hz = 1\nstop_hz = 10\npoints = 1",
        "points",
        &["at least 2 points"],
    );
    check(
        "descending",
        grid,
        "values_hz = [1, 3, 2]",
        "values_hz",
        &["ascend"],
    );
    // And on the command line.
    let o = run_text("cli_grid", SHIPPED, "frf", &["--grid", "30:1:10"]);
    assert_eq!(o.code, Some(2), "{}", o.stderr);
    assert!(o.stderr.contains("inverted band"), "{}", o.stderr);
    assert!(!o.out_dir.exists());
}

#[test]
fn unknown_names() {
    check(
        "unknown_dof",
        "dof = \"pitch\"\n\n[[outputs]]\nname = \"body_pitch\"",
        "dof = \"roll\"\n\n[[outputs]]\nname = \"body_pitch\"",
        "dof = \"roll\"",
        &["unknown DOF `roll`", "outputs.engine_pitch.dof"],
    );
    check(
        "unknown_output_body",
        "body = \"rear_axle\"\n",
        "body = \"trailer\"\n",
        "body = \"trailer\"",
        &["unknown body `trailer`", "`engine`, `body`"],
    );
    check(
        "unknown_case_connector",
        "engine_mount_front = 4.8       # v_i1, Table 3.1",
        "engine_mount_middle = 4.8",
        "engine_mount_middle",
        &["unknown connector `engine_mount_middle`"],
    );
    check(
        "point_pitch",
        "name = \"engine_pitch\"          # θ5'' / P3, fig. 3.9\nbody = \"engine\"",
        "name = \"engine_pitch\"\nbody = \"rear_axle\"",
        "dof = \"pitch\"",
        &["no pitch"],
    );
    check(
        "summary_case",
        "damping_case = \"full\"",
        "damping_case = \"fully\"",
        "damping_case",
        &["unknown case `fully`"],
    );
}

#[test]
fn singular_model_names_the_free_dof() {
    // Tyres joined axle to axle instead of to the road: nothing holds the car down.
    let text = edited(
        "from = \"front_axle\"\nto = \"ground\"",
        "from = \"front_axle\"\nto = \"rear_axle\"",
    );
    let text = text.replace(
        "from = \"rear_axle\"\nto = \"ground\"",
        "from = \"rear_axle\"\nto = \"front_axle\"",
    );
    let o = run_text("singular", &text, "modes", &[]);
    assert_bad(&o, None, &["singular", "is free"]);
}

#[test]
fn unknown_seed_quantity() {
    let text = edited(
        "quantity = \"mode_6.undamped_hz\"",
        "quantity = \"mode_7.undamped_hz\"",
    );
    // `mounts` computes every quantity the study can name, so it checks every seed.
    let o = run_text("seed", &text, "mounts", &[]);
    assert_bad(
        &o,
        Some(line_of(&text, "mode_7")),
        &["unknown quantity `mode_7.undamped_hz`"],
    );
}

#[test]
fn unreadable_file_and_bad_toml() {
    let o = Command::new(env!("CARGO_BIN_EXE_optimise"))
        .args(["modes", "no/such/study.toml"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no/such/study.toml"));
    let o = run_text("syntax", "[study\nname = 1", "modes", &[]);
    assert_bad(&o, Some(1), &[]);
    assert!(!Path::new(&o.out_dir).exists());
}
