//! Issue 12, class 5: no `inf` or `NaN` is ever written. A handful of extreme inputs —
//! 1e300 masses and rates, `as_built = 1e300`, bounds of 1e300, `speed_kmh = 1e-300`, ±1e200
//! and ±1e29 samples, tiny and huge damper tables — go through every command; each run is
//! refused as bad input (exit 2, located, nothing written) or succeeds (exit 0 or 3), and no
//! file it writes holds a non-finite number.

mod common;

use std::path::Path;

use common::{optimise, replaced_once, scratch_dir};

/// Run `args` and check the contract: exit 0, 2 or 3 (never 1, the writer's internal
/// error, nor a panic), and every written file free of `inf`/`NaN`.
fn check(what: &str, args: &[&str], out: &Path) {
    let run = optimise(args);
    assert!(
        [0, 2, 3].contains(&run.code),
        "{what}: exit {}: {}",
        run.code,
        run.stderr
    );
    assert!(!run.stderr.contains("panicked"), "{what}: {}", run.stderr);
    if run.code == 2 {
        assert!(!out.exists(), "{what}: files written despite exit 2");
        assert!(
            run.stderr.contains(':'),
            "{what}: unlocated: {}",
            run.stderr
        );
        return;
    }
    for entry in std::fs::read_dir(out).unwrap() {
        let path = entry.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(
            shake::report::first_non_finite(&bytes),
            None,
            "{what}: {}",
            path.display()
        );
    }
}

fn study_cases() -> Vec<(&'static str, &'static str, String)> {
    let six = include_str!("../studies/hillman_minx_1968.toml");
    let road = include_str!("../studies/quarter_car_road_comfort.toml");
    vec![
        (
            "mass 1e300",
            "six",
            replaced_once(six, "mass = 1.01 ", "mass = 1e300 "),
        ),
        (
            "rate 1e300",
            "six",
            replaced_once(six, "stiffness = 2720 ", "stiffness = 1e300 "),
        ),
        (
            "as_built 1e300",
            "six",
            replaced_once(six, "as_built = 40 ", "as_built = 1e300 "),
        ),
        (
            "as_built 0",
            "six",
            replaced_once(six, "as_built = 40 ", "as_built = 0 "),
        ),
        (
            "mass 1e15",
            "six",
            replaced_once(six, "mass = 1.01 ", "mass = 1e15 "),
        ),
        (
            "rate 1e-15",
            "six",
            replaced_once(six, "stiffness = 2720 ", "stiffness = 1e-15 "),
        ),
        (
            "upper bound 1e300",
            "six",
            replaced_once(six, "upper = 120", "upper = 1e300"),
        ),
        (
            "speed 1e-300",
            "road",
            replaced_once(road, "speed_kmh = 60", "speed_kmh = 1e-300"),
        ),
        (
            "speed 1e300",
            "road",
            replaced_once(road, "speed_kmh = 60", "speed_kmh = 1e300"),
        ),
    ]
}

#[test]
fn extreme_studies_through_every_study_command() {
    let dir = scratch_dir("no_non_finite_studies");
    for (i, (what, _, text)) in study_cases().into_iter().enumerate() {
        let file = dir.join(format!("s{i}.toml"));
        std::fs::write(&file, text).unwrap();
        let f = file.to_str().unwrap();
        for command in ["modes", "summary", "frf", "mounts"] {
            let out = dir.join(format!("out{i}_{command}"));
            check(
                &format!("{what}, {command}"),
                &[command, f, "--out", out.to_str().unwrap()],
                &out,
            );
        }
    }
}

fn record(value: f64) -> String {
    let mut s = String::from("time,force,a_m_s2\n");
    for i in 0..400 {
        let t = i as f64 / 100.0;
        let pulse = if (50..55).contains(&i) { value } else { 0.0 };
        let a = value * (2.0 * std::f64::consts::PI * 3.0 * t).sin() * (-t).exp();
        s.push_str(&format!("{t},{pulse:e},{a:e}\n"));
    }
    s
}

#[test]
fn extreme_records_through_comfort_identify_and_linearise() {
    let dir = scratch_dir("no_non_finite_records");
    for (i, v) in [1e200, -1e200, 1e29, -1e29, 1e-300, 0.0]
        .into_iter()
        .enumerate()
    {
        let rec = dir.join(format!("r{i}.csv"));
        std::fs::write(&rec, record(v)).unwrap();
        let r = rec.to_str().unwrap();
        let out = dir.join(format!("comfort{i}"));
        let o = out.to_str().unwrap();
        check(
            &format!("comfort {v:e}"),
            &["comfort", r, "--column", "a_m_s2", "--out", o],
            &out,
        );
        let out = dir.join(format!("identify{i}"));
        let o = out.to_str().unwrap();
        check(
            &format!("identify {v:e}"),
            &[
                "identify",
                r,
                "--force",
                "force",
                "--response",
                "a_m_s2",
                "--out",
                o,
            ],
            &out,
        );
    }
    let curves = [
        (
            "huge forces",
            "velocity,extension_force,compression_force\n0,0,0\n1,1e29,1e29\n2,1e29,1e29\n",
        ),
        (
            "tiny velocities",
            "velocity,extension_force,compression_force\n0,0,0\n1e-29,1e29,1e29\n2e-29,1e29,1e29\n",
        ),
        (
            "1e200",
            "velocity,extension_force,compression_force\n0,0,0\n1,1e200,1\n",
        ),
    ];
    for (i, (what, text)) in curves.into_iter().enumerate() {
        let file = dir.join(format!("c{i}.csv"));
        std::fs::write(&file, text).unwrap();
        let out = dir.join(format!("linearise{i}"));
        check(
            &format!("linearise {what}"),
            &[
                "linearise",
                file.to_str().unwrap(),
                "--units",
                "imperial",
                "--out",
                out.to_str().unwrap(),
            ],
            &out,
        );
        let out = dir.join(format!("linearise_rubber{i}"));
        check(
            &format!("linearise {what} with rubber 1e300"),
            &[
                "linearise",
                file.to_str().unwrap(),
                "--units",
                "imperial",
                "--rubber-damping",
                "1e300",
                "--stiffness",
                "1e300",
                "--mass",
                "1e300",
                "--out",
                out.to_str().unwrap(),
            ],
            &out,
        );
    }
}
