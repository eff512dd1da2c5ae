//! Input that used to be accepted with exit 0 (issue 12 class 9) is refused with exit 2, a
//! located message and nothing written — or, for negative numbers, read as the value it is.

mod common;

use common::{assert_refused, optimise, replaced_once, scratch_dir};

fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn a_body_listed_twice_in_a_decoupled_estimate_is_refused() {
    // Counting front_axle twice moved the wheel hop of eq. 3.3(2) from 14.47 to 10.23 Hz.
    let dir = scratch_dir("garbage_decoupled");
    let base = std::fs::read_to_string("studies/hillman_minx_1968.toml").unwrap();
    let text = base.replacen(
        "bodies = [\"front_axle\"]",
        "bodies = [\"front_axle\", \"front_axle\"]",
        1,
    );
    let study = write(&dir, "s.toml", &text);
    let out = dir.join("out");
    let args = ["summary", study.as_str(), "--out", out.to_str().unwrap()];
    let line = common::line_of(&text, "bodies = [\"front_axle\", \"front_axle\"]");
    assert_refused(
        "duplicate body",
        &args,
        &out,
        &[
            &format!("s.toml:{line}:"),
            ".bodies",
            "`front_axle` listed twice",
        ],
    );
}

#[test]
fn summary_refuses_a_seed_no_command_computes() {
    // The quarter car has an optimisation, so `summary` leaves `optimum.*` seeds to `mounts`;
    // a misspelt quantity used to vanish from its table while `mounts` rejected it.
    let dir = scratch_dir("garbage_seed");
    let base = std::fs::read_to_string("studies/quarter_car_a3.toml").unwrap();
    let text = replaced_once(
        &base,
        "quantity = \"wheel_hop.frequency_hz\"",
        "quantity = \"wheel_hopp.frequency_hz\"",
    );
    let study = write(&dir, "s.toml", &text);
    let out = dir.join("out");
    let args = ["summary", study.as_str(), "--out", out.to_str().unwrap()];
    let line = common::line_of(&text, "wheel_hopp");
    assert_refused(
        "unknown seed",
        &args,
        &out,
        &[
            &format!(":{line}:"),
            "seeds.quantity",
            "`wheel_hopp.frequency_hz`",
        ],
    );
}

#[test]
fn a_record_shorter_than_two_samples_is_refused() {
    let dir = scratch_dir("garbage_duration");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let args = [
        "simulate",
        "studies/hillman_minx_1968.toml",
        "--duration",
        "1e-300",
        "--out",
        o,
    ];
    assert_refused(
        "--duration 1e-300",
        &args,
        &out,
        &["--duration", "2 to 5 000 000 samples"],
    );
}

#[test]
fn an_exponential_window_shorter_than_a_sample_step_is_refused() {
    let dir = scratch_dir("garbage_exp_window");
    let mut csv = String::from("time,force,body_z\n");
    for i in 0..64 {
        let t = i as f64 * 0.01;
        let f = if i >= 2 { 1.0 } else { 0.0 };
        csv.push_str(&format!("{t},{f},{}\n", (t * 40.0).sin() * (-t).exp()));
    }
    let rec = write(&dir, "drop.csv", &csv);
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let args = [
        "identify",
        rec.as_str(),
        "--force",
        "force",
        "--response",
        "body_z",
        "--exp-window",
        "1e-300",
        "--out",
        o,
    ];
    assert_refused(
        "--exp-window 1e-300",
        &args,
        &out,
        &["--exp-window", "one sample step", "1e-300"],
    );
}

#[test]
fn a_negative_number_is_a_value_not_a_flag() {
    let dir = scratch_dir("garbage_negative");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let csv = "studies/data/front_damper_fig_4_13.csv";
    let run = optimise(&[
        "linearise",
        csv,
        "--units",
        "imperial",
        "--angle-deg",
        "-12",
        "--out",
        o,
    ]);
    // Read as the number −12 (and checked as one), not as an unknown flag `-1`.
    assert!(
        !run.stderr.contains("unexpected argument"),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("--angle-deg"), "{}", run.stderr);
    assert_eq!(run.code, 2, "{}", run.stderr);
}

#[test]
fn numbers_beyond_the_studys_magnitude_range_are_refused_where_they_are_written() {
    // A 1e300 mass used to give `inf` in modes.csv with exit 0 (or "DOF … is free"), and a
    // 1e-300 km/h road speed an infinite record; both are out of range at their key.
    let dir = scratch_dir("garbage_magnitude");
    let base = std::fs::read_to_string("studies/quarter_car_a3.toml").unwrap();
    let first_mass = base.lines().find(|l| l.starts_with("mass = ")).unwrap();
    let text = replaced_once(&base, first_mass, "mass = 1e300");
    let study = write(&dir, "s.toml", &text);
    let out = dir.join("out");
    let line = common::line_of(&text, "mass = 1e300");
    for cmd in ["modes", "frf"] {
        let args = [cmd, study.as_str(), "--out", out.to_str().unwrap()];
        assert_refused(
            "mass = 1e300",
            &args,
            &out,
            &[
                &format!("s.toml:{line}:"),
                "bodies.sprung.mass",
                "out of range",
                "1e300",
            ],
        );
    }
    let road = std::fs::read_to_string("studies/quarter_car_road.toml").unwrap();
    let speed = road.lines().find(|l| l.starts_with("speed_")).unwrap();
    let key = speed.split_whitespace().next().unwrap().to_string();
    let text = replaced_once(&road, speed, &format!("{key} = 1e-300"));
    let study = write(&dir, "road.toml", &text);
    std::fs::create_dir_all(dir.join("data")).unwrap();
    std::fs::copy(
        "studies/data/front_damper.csv",
        dir.join("data/front_damper.csv"),
    )
    .unwrap();
    let args = ["simulate", study.as_str(), "--out", out.to_str().unwrap()];
    assert_refused(
        "speed 1e-300",
        &args,
        &out,
        &[&format!("simulation.road.{key}"), "out of range"],
    );
}
