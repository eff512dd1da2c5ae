//! `optimise comfort` end to end: ISO 2631-1 measures of a record column, and bad records or
//! options → exit 2, file and line named, nothing written.

mod common;

use common::{assert_refused, optimise};

fn record(step_at: Option<usize>) -> String {
    let mut s = String::from("time,seat_z\n");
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
            vec!["comfort", r, "--column", "floor_x", "--out", o],
            "no column `floor_x`",
        ),
        (
            vec![
                "comfort",
                r,
                "--column",
                "seat_z",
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
