//! `optimise simulate` and `optimise identify` end to end: the contracted files on success,
//! and bad data files refused with exit 2, the file, row and column named, nothing written.

mod common;

use std::path::Path;

use common::{assert_refused, header, optimise};

#[test]
fn drop_test_simulated_then_identified_against_the_model() {
    let dir = common::scratch_dir("cli_drop");
    let out = dir.to_str().unwrap();
    let run = optimise(&["simulate", "studies/hillman_minx_1968.toml", "--out", out]);
    assert_eq!(run.code, 0, "{}{}", run.stdout, run.stderr);
    // suspension_only switches its suspension rates at 3 Hz: the run says which rate it used.
    assert!(
        run.stderr.contains("rate above the switch"),
        "{}",
        run.stderr
    );
    let csv = dir.join("simulation.csv");
    assert!(header(&csv).starts_with(
        "time,force,engine_z,body_z,front_axle_z,rear_axle_z,engine_pitch,body_pitch"
    ));
    assert_eq!(
        std::fs::read_to_string(&csv).unwrap().lines().count(),
        1 + 1601
    );
    for f in ["simulation_force.svg", "simulation_body_z.svg"] {
        assert!(std::fs::read_to_string(dir.join(f))
            .unwrap()
            .starts_with("<svg"));
    }
    let id = dir.join("id");
    let run = optimise(&[
        "identify",
        csv.to_str().unwrap(),
        "--force",
        "force",
        "--response",
        "body_z",
        "--response",
        "front_axle_z",
        "--study",
        "studies/hillman_minx_1968.toml",
        "--out",
        id.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}{}", run.stdout, run.stderr);
    assert!(run.stdout.contains("step: differenced"), "{}", run.stdout);
    assert!(header(&id.join("frf.csv"))
        .starts_with("case,output,frequency_hz,magnitude,phase_deg,coherence"));
    assert!(header(&id.join("peaks.csv"))
        .starts_with("case,output,frequency_hz,magnitude,damping_ratio"));
    let svg = std::fs::read_to_string(id.join("identify_body_z.svg")).unwrap();
    assert!(svg.contains("model: full") && svg.contains("measured"));
}

/// Issue 12, class 4: the drop test's 0.05 s rise puts a zero of the force spectrum at 30 Hz,
/// the default band's end, where Y/F gave |H| = 1.2e7 and an 11-decade plot, silently; and one
/// record's coherence was written as 1.
#[test]
fn identify_flags_the_force_zero_of_the_drop_test_and_leaves_coherence_undefined() {
    let dir = common::scratch_dir("cli_drop_low_force");
    let run = optimise(&[
        "simulate",
        "studies/hillman_minx_1968.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let csv = dir.join("simulation.csv");
    let id = dir.join("id");
    let run = optimise(&[
        "identify",
        csv.to_str().unwrap(),
        "--force",
        "force",
        "--response",
        "body_z",
        "--out",
        id.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    for text in [&run.stderr, &run.stdout] {
        assert!(
            text.contains("below 1e-3 of its peak") && text.contains("30.000 Hz"),
            "{text}"
        );
    }
    assert!(run.stdout.contains("coherence undefined (one record)"));
    let mut r = csv::Reader::from_path(id.join("frf.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (f, m, g, low) = (
        col("frequency_hz"),
        col("magnitude"),
        col("coherence"),
        col("low_force"),
    );
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    let flagged: Vec<f64> = rows
        .iter()
        .filter(|x| &x[low] == "true")
        .map(|x| x[f].parse().unwrap())
        .collect();
    assert!(
        !flagged.is_empty() && flagged.iter().all(|&x| x > 29.0),
        "{flagged:?}"
    );
    assert!(
        rows.iter().all(|x| x[g].is_empty()),
        "one record: no coherence"
    );
    // What is kept is the measured mobility, of the model's order (≈ 0.6 at the body peak).
    let kept_max = rows
        .iter()
        .filter(|x| &x[low] == "false")
        .map(|x| x[m].parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert!(kept_max < 1.0, "{kept_max}");
    let peaks = std::fs::read_to_string(id.join("peaks.csv")).unwrap();
    assert!(
        !peaks
            .lines()
            .skip(1)
            .any(|l| l.contains(",29.") || l.contains(",30,")),
        "{peaks}"
    );
    let svg = std::fs::read_to_string(id.join("identify_body_z.svg")).unwrap();
    assert!(svg.contains("low-force frequencies not drawn"));
    // --min-force-fraction is checked like every option.
    let bad = dir.join("bad");
    let args = [
        "identify",
        csv.to_str().unwrap(),
        "--force",
        "force",
        "--response",
        "body_z",
        "--min-force-fraction",
        "2",
        "--out",
        bad.to_str().unwrap(),
    ];
    assert_refused(
        "fraction",
        &args,
        &bad,
        &["--min-force-fraction", "found 2"],
    );
}

#[test]
fn road_study_runs() {
    let dir = common::scratch_dir("cli_road");
    let run = optimise(&[
        "simulate",
        "studies/quarter_car_road.toml",
        "--out",
        dir.to_str().unwrap(),
        "--duration",
        "3",
        "--seed",
        "4",
    ]);
    assert_eq!(run.code, 0, "{}{}", run.stdout, run.stderr);
    assert!(
        run.stdout.contains("class C road (seed 4)"),
        "{}",
        run.stdout
    );
    assert!(header(&dir.join("simulation.csv")).starts_with(
        "time,force,body_acceleration,wheel_displacement,suspension_travel,tyre_contact"
    ));
}

/// Write `text` as a record, run identify on it and expect exit 2 with `expected` in stderr.
fn refused(name: &str, text: &str, extra: &[&str], expected: &[&str]) {
    let dir = common::scratch_dir(&format!("cli_bad_{name}"));
    let rec = dir.join(format!("{name}.csv"));
    std::fs::write(&rec, text).unwrap();
    let out = dir.join("out");
    let mut args = vec![
        "identify",
        rec.to_str().unwrap(),
        "--force",
        "force",
        "--response",
        "accel",
        "--mean-samples",
        "2",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    assert_refused(name, &args, &out, expected);
}

fn record(rows: &[(&str, &str, &str)]) -> String {
    let mut s = String::from("time,force,accel\n");
    for (t, f, a) in rows {
        s.push_str(&format!("{t},{f},{a}\n"));
    }
    s
}

const GOOD: [(&str, &str, &str); 6] = [
    ("0", "0", "0"),
    ("0.01", "0", "0"),
    ("0.02", "5", "1"),
    ("0.03", "10", "-1"),
    ("0.04", "10", "0.5"),
    ("0.05", "10", "0"),
];

#[test]
fn bad_records_name_file_row_and_column() {
    let mut rows = GOOD.to_vec();
    rows[3].0 = "0.015";
    refused(
        "backwards",
        &record(&rows),
        &[],
        &["backwards.csv:5:1", "`time`", "must increase"],
    );
    let mut rows = GOOD.to_vec();
    rows[2].1 = "NaN";
    refused(
        "nan",
        &record(&rows),
        &[],
        &["nan.csv:4:2", "`force`", "finite"],
    );
    let mut rows = GOOD.to_vec();
    rows[4].2 = "4.2x";
    refused(
        "text",
        &record(&rows),
        &[],
        &["text.csv:6:3", "`accel`", "expected a number, found `4.2x`"],
    );
    let mut rows = GOOD.to_vec();
    rows[4].0 = "0.045";
    refused(
        "uneven",
        &record(&rows),
        &[],
        &["uneven.csv:6:1", "uneven sampling"],
    );
    refused(
        "missing",
        &record(&GOOD),
        &["--response", "body_z"],
        &[
            "missing.csv:1",
            "no column `body_z`",
            "`time`, `force`, `accel`",
        ],
    );
    refused(
        "short",
        "time,force,accel\n0,1,2\n",
        &[],
        &["short.csv", "at least 4 data rows"],
    );
    refused(
        "ragged",
        "time,force,accel\n0,1,2\n0.01,1\n",
        &[],
        &["ragged.csv:3", "CSV row"],
    );
}

#[test]
fn bad_simulation_sections_are_refused() {
    let src = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/quarter_car_a3.toml"),
    )
    .unwrap();
    let dir = common::scratch_dir("cli_bad_sim");
    std::fs::write(
        dir.join("curve.csv"),
        "velocity,bump,rebound\n0,0,0\n10,5,NaN\n",
    )
    .unwrap();
    let cases: [(&str, &str, &[&str]); 6] = [
        ("none", "", &["no [simulation] section"]),
        (
            "two_inputs",
            "[simulation]\n[simulation.drop]\nlevel = 1\nstart = 0\nrise_time = 0.1\n[simulation.road]\nfront = \"tyre\"\nspeed_mph = 10\niso8608_class = \"C\"\n",
            &["`simulation`", "exactly one input"],
        ),
        (
            "lift_off_spring",
            "[simulation]\n[simulation.drop]\nlevel = 1\nstart = 0\nrise_time = 0.1\n[[simulation.connectors]]\nname = \"suspension\"\nlift_off = true\n",
            &["simulation.connectors.suspension.lift_off", "no end on `ground`"],
        ),
        (
            "bad_class",
            "[simulation]\n[simulation.road]\nfront = \"tyre\"\nspeed_mph = 10\niso8608_class = \"J\"\n",
            &["simulation.road.iso8608_class", "A to H"],
        ),
        (
            "bad_curve",
            "[simulation]\n[simulation.drop]\nlevel = 1\nstart = 0\nrise_time = 0.1\n[[simulation.connectors]]\nname = \"suspension\"\ndamping_curve = \"curve.csv\"\n",
            &["curve.csv:3:3", "`rebound`", "finite"],
        ),
        (
            "unknown_key",
            "[simulation]\nduraton = 3\n[simulation.drop]\nlevel = 1\nstart = 0\nrise_time = 0.1\n",
            &["unknown field `duraton`"],
        ),
    ];
    for (name, extra, expected) in cases {
        let study = dir.join(format!("{name}.toml"));
        std::fs::write(&study, format!("{src}\n{extra}")).unwrap();
        let out = dir.join(format!("out_{name}"));
        let args = [
            "simulate",
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        assert_refused(name, &args, &out, expected);
    }
}
