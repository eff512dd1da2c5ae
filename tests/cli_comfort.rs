//! `optimise comfort` end to end: ISO 2631-1 measures of a record column, and bad records or
//! options → exit 2, file and line named, nothing written.

mod common;

use common::{assert_refused, optimise};

fn record(step_at: Option<usize>) -> String {
    record_named("seat_z", step_at)
}

fn record_named(column: &str, step_at: Option<usize>) -> String {
    let mut s = format!("time,{column}\n");
    for i in 0..2048 {
        let mut t = i as f64 / 128.0;
        if step_at == Some(i) {
            t += 0.003;
        }
        let a = 0.8 * (2.0 * std::f64::consts::PI * 6.3 * t).sin();
        s.push_str(&format!("{t},{a}\n"));
    }
    s
}

#[test]
fn comfort_of_a_record_column() {
    let dir = common::scratch_dir("cli_comfort");
    let rec = dir.join("rec.csv");
    std::fs::write(&rec, record(None)).unwrap();
    let out = dir.join("out");
    let run = optimise(&[
        "comfort",
        rec.to_str().unwrap(),
        "--column",
        "seat_z",
        "--units",
        "m/s2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let mut r = csv::Reader::from_path(out.join("comfort.csv")).unwrap();
    assert_eq!(
        r.headers().unwrap().iter().take(3).collect::<Vec<_>>(),
        ["name", "value", "unit"]
    );
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    let aw: f64 = rows.iter().find(|x| &x[0] == "weighted_rms").unwrap()[1]
        .parse()
        .unwrap();
    // 16 s of a 6.3 Hz sine: a_w ≈ 0.8·W_k(6.3)/√2 = 0.8·1.054/√2, start-up transient aside.
    let expect = 0.8 * 1.054 / 2f64.sqrt();
    assert!(((aw - expect) / expect).abs() < 0.03, "{aw}");
}

#[test]
fn bad_records_and_options_exit_2() {
    let dir = common::scratch_dir("cli_comfort_bad");
    let rec = dir.join("rec.csv");
    std::fs::write(&rec, record(None)).unwrap();
    let uneven = dir.join("uneven.csv");
    std::fs::write(&uneven, record(Some(100))).unwrap();
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let r = rec.to_str().unwrap();
    let cases: [(Vec<&str>, &str); 3] = [
        (
            vec![
                "comfort", r, "--column", "floor_x", "--units", "g", "--out", o,
            ],
            "no column `floor_x`",
        ),
        (
            vec![
                "comfort",
                r,
                "--column",
                "seat_z",
                "--units",
                "g",
                "--weighting",
                "wb",
                "--out",
                o,
            ],
            "--weighting",
        ),
        (
            vec![
                "comfort",
                uneven.to_str().unwrap(),
                "--column",
                "seat_z",
                "--units",
                "g",
                "--out",
                o,
            ],
            "uneven.csv:102",
        ),
    ];
    for (args, expect) in cases {
        assert_refused(&format!("{args:?}"), &args, &out, &[expect]);
    }
}

/// comfort.csv as name → (value, unit, note).
fn rows(out: &std::path::Path) -> Vec<(String, String, String, String)> {
    let mut r = csv::Reader::from_path(out.join("comfort.csv")).unwrap();
    r.records()
        .map(|x| {
            let x = x.unwrap();
            (x[0].into(), x[1].into(), x[2].into(), x[3].into())
        })
        .collect()
}

fn value(rows: &[(String, String, String, String)], name: &str) -> (f64, String) {
    let r = rows.iter().find(|r| r.0 == name).unwrap();
    (r.1.parse().unwrap(), r.2.clone())
}

/// Issue 12, class 1: an in/s² record was reported as 45.6 "m/s²". The unit must be stated;
/// the standard's measures are given in m/s² and in the record's unit, with the Annex C
/// comfort reactions beside a_w.
#[test]
fn the_record_unit_must_be_stated_and_results_are_in_metres_per_second_squared() {
    let dir = common::scratch_dir("cli_comfort_units");
    let plain = dir.join("plain.csv");
    std::fs::write(&plain, record(None)).unwrap();
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let p = plain.to_str().unwrap();
    let args = ["comfort", p, "--column", "seat_z", "--out", o];
    assert_refused(
        "no unit",
        &args,
        &out,
        &[
            "plain.csv:1:2",
            "seat_z",
            "--units",
            "m/s2",
            "in/s2",
            "seat_z_m_s2",
        ],
    );
    // The same record in m/s² and, with its unit in the header, in in/s².
    let run = optimise(&[
        "comfort", p, "--column", "seat_z", "--units", "m/s2", "--out", o,
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let (aw_si, unit) = value(&rows(&out), "weighted_rms");
    assert_eq!(unit, "m/s²");
    for (column, file) in [
        ("seat_z_in_s2", "inch.csv"),
        ("seat_z [in/s²]", "bracket.csv"),
    ] {
        let inch = dir.join(file);
        std::fs::write(&inch, record_named(&format!("\"{column}\""), None)).unwrap();
        let out2 = dir.join(format!("out_{file}"));
        let run = optimise(&[
            "comfort",
            inch.to_str().unwrap(),
            "--column",
            column,
            "--out",
            out2.to_str().unwrap(),
        ]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let r = rows(&out2);
        let (aw, unit) = value(&r, "weighted_rms");
        assert_eq!(unit, "m/s²");
        assert!(
            ((aw - 0.0254 * aw_si) / aw).abs() < 1e-12,
            "{aw} vs {aw_si}"
        );
        let (aw_in, unit_in) = value(&r, "weighted_rms_record_unit");
        assert_eq!(unit_in, "in/s²");
        assert!(((aw_in - aw_si) / aw_si).abs() < 1e-12);
        assert!(
            run.stdout
                .contains("in in/s² (stated by the column's name)"),
            "{}",
            run.stdout
        );
    }
    // A header and --units that disagree.
    let inch = dir.join("inch.csv");
    let args = [
        "comfort",
        inch.to_str().unwrap(),
        "--column",
        "seat_z_in_s2",
        "--units",
        "g",
        "--out",
        o,
    ];
    assert_refused(
        "disagree",
        &args,
        &out.join("x"),
        &["inch.csv:1:2", "in/s²", "--units says g"],
    );
}

#[test]
fn annex_c_reactions_stand_beside_a_w() {
    // a_w ≈ 0.8·1.054/√2 = 0.596 m/s²: "a little uncomfortable" and "fairly uncomfortable";
    // the same record in g is 9.8 times that: "extremely uncomfortable" only.
    let dir = common::scratch_dir("cli_comfort_annex_c");
    let rec = dir.join("rec.csv");
    std::fs::write(&rec, record(None)).unwrap();
    for (unit, expect) in [
        (
            "m/s2",
            "a little uncomfortable (0.315–0.63 m/s²); fairly uncomfortable (0.5–1 m/s²)",
        ),
        ("g", "extremely uncomfortable (> 2 m/s²)"),
    ] {
        let out = dir.join(unit.replace('/', "_"));
        let run = optimise(&[
            "comfort",
            rec.to_str().unwrap(),
            "--column",
            "seat_z",
            "--units",
            unit,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let r = rows(&out);
        let reaction = r.iter().find(|r| r.0 == "comfort_reaction").unwrap();
        assert!(reaction.3.ends_with(expect), "{reaction:?}");
        assert_eq!(
            reaction.1,
            r.iter().find(|r| r.0 == "weighted_rms").unwrap().1
        );
        assert!(run.stdout.contains(expect), "{}", run.stdout);
    }
}
