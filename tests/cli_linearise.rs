//! `optimise linearise` end to end: a single characteristic with its options, a plan, and
//! every kind of bad data file or option → exit 2, a message naming file, line and column,
//! nothing written.

mod common;

use std::path::Path;

use common::{assert_refused, optimise};

fn value(csv_path: &Path, name: &str) -> f64 {
    let mut r = csv::Reader::from_path(csv_path).unwrap();
    assert_eq!(
        r.headers().unwrap().iter().take(3).collect::<Vec<_>>(),
        ["name", "value", "unit"]
    );
    r.records()
        .map(|r| r.unwrap())
        .find(|r| &r[0] == name)
        .unwrap_or_else(|| panic!("no {name}"))[1]
        .parse()
        .unwrap()
}

#[test]
fn single_characteristic_with_options() {
    let dir = common::scratch_dir("cli_linearise_single");
    let out = dir.to_str().unwrap();
    let run = optimise(&[
        "linearise",
        "studies/data/front_damper_fig_4_13.csv",
        "--units",
        "imperial",
        "--velocity-limit",
        "34",
        "--per-axle",
        "2",
        "--angle-deg",
        "12",
        "--friction",
        "50",
        "--out",
        out,
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stdout.contains("equivalent_rate"), "{}", run.stdout);
    let f = dir.join("linearised.csv");
    // Same figures as the plan's v3 (A.2.1 3.): 14.96 + 3.745 with cos² 12°.
    assert!((value(&f, "equivalent_rate") - 18.7067).abs() < 1e-3);
    let notes = std::fs::read_to_string(&f).unwrap();
    assert!(
        notes.contains("Simpson 1/3 on 0–32, trapezoid on 32–34"),
        "{notes}"
    );

    let run = optimise(&[
        "linearise",
        "studies/data/rear_damper_fig_4_14.csv",
        "--units",
        "imperial",
        "--method",
        "harmonic",
        "--amplitude",
        "30",
        "--out",
        out,
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let c = value(&dir.join("linearised.csv"), "hydraulic_rate");
    assert!(c > 3.0 && c < 10.0, "{c}");
}

#[test]
fn bad_characteristics_are_named_by_file_line_and_column() {
    let dir = common::scratch_dir("cli_linearise_bad");
    let cases: [(&str, &str, &[&str]); 6] = [
        (
            "missing.csv",
            "velocity,extension_force\n0,1\n4,2\n",
            &["missing.csv:1", "compression_force"],
        ),
        (
            "nan.csv",
            "velocity,extension_force,compression_force\n0,1,1\n4,NaN,2\n",
            &["nan.csv:3", "extension_force"],
        ),
        (
            "negative.csv",
            "velocity,extension_force,compression_force\n0,1,1\n4,2,-2\n",
            &["negative.csv:3", "compression_force", "negative"],
        ),
        (
            "order.csv",
            "velocity,extension_force,compression_force\n0,1,1\n4,2,2\n3,3,3\n",
            &["order.csv:4", "velocity", "increase"],
        ),
        (
            "short.csv",
            "velocity,extension_force,compression_force\n0,1,1\n",
            &["short.csv", "at least 2"],
        ),
        (
            "text.csv",
            "velocity,extension_force,compression_force\n0,1,1\nfour,2,2\n",
            &[
                "text.csv:3:1",
                "`velocity`",
                "expected a number, found `four`",
            ],
        ),
    ];
    for (name, text, expect) in cases {
        let file = dir.join(name);
        std::fs::write(&file, text).unwrap();
        let out = dir.join(format!("out_{name}"));
        let args = [
            "linearise",
            file.to_str().unwrap(),
            "--units",
            "imperial",
            "--out",
            out.to_str().unwrap(),
        ];
        assert_refused(name, &args, &out, expect);
    }
}

#[test]
fn bad_options_exit_2_and_write_nothing() {
    let dir = common::scratch_dir("cli_linearise_options");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let front = "studies/data/front_damper_fig_4_13.csv";
    let cases: [(&[&str], &str); 6] = [
        (&["--velocity-limit", "40"], "exceeds"),
        (&["--method", "cubic"], "--method"),
        (&["--rubber-damping", "0.05"], "--stiffness"),
        (&["--angle-deg", "95"], "90"),
        (&["--amplitude", "10"], "--method harmonic"),
        (&["--per-axle", "0"], "--per-axle"),
    ];
    for (extra, expect) in cases {
        let mut args = vec!["linearise", front, "--units", "imperial", "--out", o];
        args.extend_from_slice(extra);
        assert_refused(&format!("{extra:?}"), &args, &out, &[expect]);
    }
    let plan = "studies/damper_linearisation_a2_1.toml";
    let args = ["linearise", plan, "--friction", "3", "--out", o];
    assert_refused(
        "--friction on a plan",
        &args,
        &out,
        &["single characteristic"],
    );
}

/// A one-damper plan; each case below appends one mistake (line 8 on).
const PLAN: &str =
    "[linearisation]\nname = \"x\"\nunits = \"imperial\"\n\n[[dampers]]\nname = \"a\"\nrate = 4\n";

#[test]
fn plan_errors_name_line_column_and_key() {
    let dir = common::scratch_dir("cli_linearise_plan");
    let plan = dir.join("plan.toml");
    let out = dir.join("out");
    let args = [
        "linearise",
        plan.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    std::fs::write(&plan, format!("{PLAN}angle_deg = -3\n")).unwrap();
    assert_refused(
        "negative angle",
        &args,
        &out,
        &["plan.toml:8:13", "dampers[0].angle_deg"],
    );
    std::fs::write(&plan, format!("{PLAN}speed = 3\n")).unwrap();
    assert_refused("unknown key", &args, &out, &["plan.toml:8", "speed"]);
    std::fs::write(
        &plan,
        format!("{PLAN}\n[[seeds]]\nquantity = \"a.nothing\"\nvalue = 1\n"),
    )
    .unwrap();
    assert_refused("unknown seed", &args, &out, &["plan.toml:10", "a.nothing"]);
}
