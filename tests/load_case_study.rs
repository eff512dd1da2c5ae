//! `[[load_cases]]`, force outputs and dampers on end bushes as a study writes them (issue
//! 10): the frf job's columns and values, and every bad input the issue lists (exit 2, file,
//! line:column, key, what was expected, nothing written).

mod common;

use std::path::Path;
use std::process::Command;

use common::line_of;
use shake::study::Study;

/// The engine/transmission m1 (Table 3.1) on its front mount k1 with the hydraulic damper
/// v_h1 = 40 acting through 65° Shore end rubbers, k_b = 1380 lbf/in (A.5); under the
/// tyre-style unit force and a second-order force growing as f² (1 lbf at 50 Hz).
const STUDY: &str = r#"
[study]
name = "Engine on a mount and a bushed damper"
units = "imperial"

[[bodies]]
name = "engine"
kind = "point"
mass = 1.01                 # m1, Table 3.1

[[connectors]]
name = "mount"
from = "engine"
to = "ground"
stiffness = 2720            # k1, Table 3.1
damping = { rate = 40, series_stiffness = 1380 }   # v_h1, Table 3.1; k_b 65° Shore, A.5

[[connectors]]
name = "damper"             # a second, plain damper beside it
from = "engine"
to = "ground"
stiffness = 1
damping = 4.8               # v_i1, Table 3.1

[excitation]
force = 1
body = "engine"

[[load_cases]]
name = "secondary"
body = "engine"
force = 1
reference_hz = 50
exponent = 2
order = 2
rpm = [600, 5000]

[[outputs]]
name = "engine_z"
body = "engine"
quantity = "displacement"

[[outputs]]
name = "into_ground"
quantity = "force"
connectors = ["mount", "damper"]

[frequency]
values_hz = [5, 20, 50]
"#;

fn run(
    name: &str,
    text: &str,
    extra: &[&str],
) -> (Option<i32>, String, std::path::PathBuf, std::path::PathBuf) {
    let dir = common::scratch_dir(&format!("load_case_{name}"));
    let study = dir.join(format!("{name}.toml"));
    std::fs::write(&study, text).unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_optimise"))
        .arg("frf")
        .arg(&study)
        .arg("--out")
        .arg(&out)
        .args(extra)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        study,
        out,
    )
}

#[test]
fn frf_writes_every_load_case_with_an_appended_column() {
    let (code, stderr, _, out) = run("good", STUDY, &[]);
    assert_eq!(code, Some(0), "{stderr}");
    let csv = std::fs::read_to_string(out.join("frf.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("case,output,frequency_hz,magnitude,phase_deg,unit,load_case"),
        "{header}"
    );
    assert_eq!(csv.lines().count(), 1 + 2 * 2 * 3, "{csv}");
    // The force into the ground at 50 Hz under the second-order load (amplitude 1 there) is
    // |k/(k − m1ω²)|, k = k1 + 1 + iωv_i1 + k* with k* the Maxwell element's.
    let w = 2.0 * std::f64::consts::PI * 50.0;
    let iw = nalgebra::Complex::new(0.0, w);
    let kstar = iw * 40.0 * 1380.0 / (iw * 40.0 + 1380.0);
    let k = nalgebra::Complex::new(2721.0, 0.0) + iw * 4.8 + kstar;
    let expect = (k / (k - 1.01 * w * w)).norm();
    let row = csv
        .lines()
        .find(|l| l.contains("into_ground,50,") && l.ends_with(",secondary"))
        .expect("a secondary row at 50 Hz");
    let magnitude: f64 = row.split(',').nth(3).unwrap().parse().unwrap();
    assert!(
        (magnitude - expect).abs() < 1e-9 * expect,
        "{magnitude} vs {expect}"
    );
    let unit = row.split(',').nth(5).unwrap();
    assert_eq!(unit, "lbf/lbf");
    let (code, stderr, _, out) = run("one", STUDY, &["--load-case", "secondary"]);
    assert_eq!(code, Some(0), "{stderr}");
    let csv = std::fs::read_to_string(out.join("frf.csv")).unwrap();
    assert!(csv.lines().skip(1).all(|l| l.ends_with(",secondary")));
}

#[test]
fn the_order_band_is_order_times_speed() {
    let s = Study::from_str(Path::new("inline.toml"), STUDY).expect("valid");
    assert_eq!(s.load_cases.len(), 2);
    assert_eq!(s.load_cases[1].band_hz, Some((20.0, 2.0 * 5000.0 / 60.0)));
}

fn assert_bad(name: &str, text: &str, marker: &str, fragments: &[&str]) {
    let (code, stderr, study, out) = run(name, text, &[]);
    assert_eq!(code, Some(2), "{stderr}");
    let path = study.display().to_string();
    let line = line_of(text, marker);
    assert!(
        stderr.contains(&format!("{path}:{line}:")),
        "expected line {line} in {stderr}"
    );
    for f in fragments {
        assert!(stderr.contains(f), "expected `{f}` in {stderr}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.exists(), "output written despite bad input");
}

fn edited(from: &str, to: &str) -> String {
    common::replaced_once(STUDY, from, to)
}

#[test]
fn a_series_stiffness_must_be_positive() {
    let text = edited("series_stiffness = 1380", "series_stiffness = 0");
    assert_bad(
        "kb_zero",
        &text,
        "damping = { rate = 40",
        &["series_stiffness", "positive", "found 0"],
    );
    let text = edited("series_stiffness = 1380", "series_stiffness = -5");
    assert_bad(
        "kb_negative",
        &text,
        "damping = { rate = 40",
        &["series_stiffness", "found -5"],
    );
}

#[test]
fn a_force_output_on_an_unknown_connector_lists_the_connectors() {
    let text = edited(
        r#"connectors = ["mount", "damper"]"#,
        r#"connectors = ["mount", "dampr"]"#,
    );
    assert_bad(
        "unknown_connector",
        &text,
        r#""dampr""#,
        &["into_ground.connectors", "dampr", "mount", "damper"],
    );
}

#[test]
fn an_exponent_needs_its_reference_frequency() {
    let text = edited("reference_hz = 50\n", "");
    assert_bad(
        "no_reference",
        &text,
        "exponent = 2",
        &["secondary.reference_hz", "exponent"],
    );
}

#[test]
fn an_order_needs_its_speeds_and_the_names_are_unique() {
    let text = edited("rpm = [600, 5000]\n", "");
    assert_bad("no_rpm", &text, "order = 2", &["secondary.rpm"]);
    let text = edited("rpm = [600, 5000]", "rpm = [5000, 600]");
    assert_bad(
        "rpm_order",
        &text,
        "rpm = [5000",
        &["secondary.rpm", "ascending"],
    );
    let text = edited(r#"name = "secondary""#, r#"name = "excitation""#);
    assert_bad(
        "duplicate",
        &text,
        r#"name = "excitation""#,
        &["duplicate load case"],
    );
}

#[test]
fn an_unknown_load_case_on_the_command_line_lists_the_choices() {
    let (code, stderr, _, out) = run("cli", STUDY, &["--load-case", "road"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("road") && stderr.contains("excitation") && stderr.contains("secondary"),
        "{stderr}"
    );
    assert!(!out.exists());
}
