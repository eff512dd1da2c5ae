//! Bad input a fuzzer found (issue 20, items 8 to 13), one test per class: each is refused
//! with exit 2, the study's file and line:column, the key, and nothing written — never an
//! "internal error", an unlocated message, or a `check` that passes what a job refuses.

mod common;

use std::path::{Path, PathBuf};

use common::{assert_refused, line_of, optimise, replaced_once, scratch_dir};

/// A scratch folder holding `studies/data` (the data files studies name) and the six-DOF
/// study (the shake study's rigid counterpart).
fn folder(name: &str) -> PathBuf {
    let dir = scratch_dir(name);
    std::fs::create_dir_all(dir.join("data")).unwrap();
    for e in std::fs::read_dir("studies/data").unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), dir.join("data").join(e.file_name())).unwrap();
    }
    std::fs::copy(
        "studies/hillman_minx_1968.toml",
        dir.join("hillman_minx_1968.toml"),
    )
    .unwrap();
    dir
}

fn shipped(name: &str) -> String {
    std::fs::read_to_string(Path::new("studies").join(name)).unwrap()
}

/// `job` on `text` (written as `s.toml`, or `file`) is refused at `needle`'s line with `key`.
fn refused_at(dir: &Path, job: &str, text: &str, needle: &str, key: &str) {
    let study = dir.join("s.toml");
    std::fs::write(&study, text).unwrap();
    let line = line_of(text, needle);
    let out = dir.join("out");
    let study = study.to_str().unwrap();
    let args: Vec<&str> = if job == "check" {
        vec!["check", study]
    } else {
        vec![job, study, "--out", out.to_str().unwrap()]
    };
    assert_refused(
        &format!("{job} with `{needle}`"),
        &args,
        &out,
        &[&format!("s.toml:{line}:"), &format!("`{key}`")],
    );
}

#[test]
fn bad_input_that_overflowed_to_an_internal_error_is_refused_at_its_key() {
    // Item 8: each of these ran to "internal error … non-finite" (exit 1).
    let dir = folder("fuzz_non_finite");
    // A.4(3)'s |z7/z7,static| on an acceleration: the static acceleration is 0.
    let a4 = shipped("shake_absorber_a4.toml");
    let text = replaced_once(
        &a4,
        "name = \"front_end_z\"     # z7\nbody = \"front_end\"\nquantity = \"displacement\"",
        "name = \"front_end_z\"     # z7\nbody = \"front_end\"\nquantity = \"acceleration\"",
    );
    refused_at(
        &dir,
        "mounts",
        &text,
        "normalise = \"static\"",
        "objective.normalise",
    );

    let six = shipped("hillman_minx_1968.toml");
    // A damping-factor constraint (eq. 3.4(7)'s η5) is normalised by its min: -0.0.
    let text = replaced_once(
        &six,
        "[method]\nalgorithm",
        "[[constraints]]\nname = \"float_damping\"\nkind = \"damping_factor\"\n\
         estimate = \"body_engine_bounce\"\nmin = -0.0\n\n[method]\nalgorithm",
    );
    refused_at(
        &dir,
        "mounts",
        &text,
        "min = -0.0",
        "constraints.float_damping.min",
    );
    // Table 3.3's printed .35 as 0: the relative difference divides by it.
    let text = replaced_once(&six, "value = 0.35\n", "value = 0\n");
    refused_at(&dir, "summary", &text, "value = 0\n", "seeds[13].value");
    // A relative limit of 1e-300 of the as-built travel, under [robust].
    let text = replaced_once(
        &six,
        "limit = 0.03 ",
        "limit_relative_to_as_built = 1e-300 ",
    );
    refused_at(
        &dir,
        "mounts",
        &text,
        "limit_relative_to_as_built = 1e-300",
        "constraints.engine_travel.limit_relative_to_as_built",
    );
    // A product of 100 000 operands.
    let operands = vec!["2"; 100_000].join(", ");
    let text = format!(
        "{six}\n[[derived]]\nname = \"big\"\nop = \"product\"\nof = [{operands}]\n\n\
         [[seeds]]\nquantity = \"big\"\nvalue = 1\nsource = \"none\"\n"
    );
    refused_at(&dir, "summary", &text, "of = [2, 2", "derived.big.of");
}

#[test]
fn a_plans_velocity_limit_of_1e_300_is_refused_at_its_key() {
    // Item 8: A.2.1's plan with K = 1e-300 in/s divided (A_E + A_C)/K² to infinity.
    let dir = folder("fuzz_plan_velocity");
    let plan = shipped("damper_linearisation_a2_1.toml");
    let text = replaced_once(
        &plan,
        "method = \"thesis-area\"\nvelocity_limit = 34\nper_axle = 2\nangle_deg = 12",
        "method = \"thesis-area\"\nvelocity_limit = 1e-300\nper_axle = 2\nangle_deg = 12",
    );
    let study = dir.join("s.toml");
    std::fs::write(&study, &text).unwrap();
    let out = dir.join("out");
    let line = line_of(&text, "velocity_limit = 1e-300");
    assert_refused(
        "velocity_limit = 1e-300",
        &[
            "linearise",
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &out,
        &[
            &format!("s.toml:{line}:"),
            "`dampers[2].velocity_limit`",
            "out of range",
        ],
    );
}

#[test]
fn check_refuses_what_a_job_would_refuse() {
    // Item 10: `check` passed both; `frf` then refused the first with an unlocated
    // "drawing `<memory>`: y axis range … too wide" and spent 15 s and 1.6 GB on the second.
    let dir = folder("fuzz_check_like_jobs");
    let shake = shipped("hillman_minx_1968_shake.toml");
    let text = replaced_once(&shake, "exponent = 2  ", "exponent = 500");
    for job in ["check", "frf"] {
        refused_at(
            &dir,
            job,
            &text,
            "exponent = 500",
            "load_cases.engine_secondary.exponent",
        );
    }
    let six = shipped("hillman_minx_1968.toml");
    let text = replaced_once(
        &six,
        "grid = \"thesis\"  ",
        "start_hz = 1e-300\nstop_hz = 30\npoints = 50\nspacing = \"log\"\n#",
    );
    for job in ["check", "frf"] {
        refused_at(&dir, job, &text, "start_hz = 1e-300", "frequency.start_hz");
    }
    // A misspelt seed quantity: `summary` refused it, `check` passed it.
    let a3 = shipped("quarter_car_a3.toml");
    let text = replaced_once(
        &a3,
        "quantity = \"wheel_hop.frequency_hz\"",
        "quantity = \"wheel_hopp.frequency_hz\"",
    );
    for job in ["check", "summary"] {
        refused_at(&dir, job, &text, "wheel_hopp", "seeds.quantity");
    }
    // Found by fuzz/run.sh: the same on a study with no optimisation (A.5's damper on its
    // end rubbers), where summary reads every seed strictly.
    let a5 = shipped("damper_a5.toml");
    let text = replaced_once(
        &a5,
        "quantity = \"on_65_shore.frequency_hz\"",
        "quantity = \"on_65_shore.finfuency_hz\"",
    );
    for job in ["check", "summary"] {
        refused_at(&dir, job, &text, "finfuency", "seeds.quantity");
    }
}

#[test]
fn the_name_rule_takes_plain_names_and_refuses_the_fuzzers_finds() {
    use shake::study::names::check_name;
    for ok in ["engine_mount_front", "v3", "A-4", &"a".repeat(64)] {
        assert!(check_name(ok).is_ok(), "{ok}");
    }
    let long = "a".repeat(65);
    for bad in [
        "",
        &long,
        "a\0b",
        "a\nb",
        "a/b",
        "a.b",
        "mount\u{1F697}",
        "mount ",
        "1st",
        "_x",
        "a,b",
    ] {
        assert!(check_name(bad).is_err(), "{bad:?}");
    }
}

#[test]
fn one_name_rule_holds_wherever_a_user_names_something() {
    // Item 11: empty, 65 characters, NUL, newline, "/", emoji and a trailing space were
    // accepted in these sections.
    let dir = folder("fuzz_names");
    let long = format!("\"{}\"", "a".repeat(65));
    let bad = [
        "\"\"",
        long.as_str(),
        "\"a\\u0000b\"",
        "\"a\\nb\"",
        "\"a/b\"",
        "\"mount\u{1F697}\"",
        "\"mount \"",
    ];
    let six = shipped("hillman_minx_1968.toml");
    let power = shipped("hillman_minx_1968_powertrain.toml");
    let sites: [(&str, &str, &str, &str); 7] = [
        (
            &six,
            "name = \"hydraulic_rear\"",
            "name = ",
            "variables[2].name",
        ),
        (
            &six,
            "name = \"engine_isolation\"",
            "name = ",
            "constraints[1].name",
        ),
        (
            &six,
            "name = \"rear_damper_rate\"",
            "name = ",
            "robust.parameters[3].name",
        ),
        (
            &six,
            "first = { name = \"comfort\"",
            "first = { name = ",
            "pareto.first.name",
        ),
        (
            &power,
            "name = \"rear_height\"",
            "name = ",
            "layout.variables[6].name",
        ),
        (
            &power,
            "name = \"gear_lever_knob\"",
            "name = ",
            "points[0].name",
        ),
        (&power, "name = \"engine\"", "name = ", "powertrain.name"),
    ];
    for (base, site, prefix, key) in sites {
        for name in bad {
            let edited = format!("{prefix}{name}");
            let text = replaced_once(base, site, &edited);
            refused_at(&dir, "check", &text, &edited, key);
        }
    }
}

#[test]
fn magnitudes_and_physics_are_checked_at_their_key() {
    // Item 12: each was accepted by `check`.
    let dir = folder("fuzz_magnitudes");
    let six = shipped("hillman_minx_1968.toml");
    let cases: [(&str, &str, &str); 6] = [
        (
            "damping = { rate = [15.9, 3.74], below_hz = 3, rate_below = 15 }",
            "damping = { rate = [15.9, 3.74], below_hz = 1e-300, rate_below = 15 }",
            "connectors.front_suspension.damping.below_hz",
        ),
        (
            "limit = 0.03 ",
            "limit = 1e-300 ",
            "constraints.engine_travel.limit",
        ),
        (
            "idle_hz = 20 ",
            "idle_hz = 1e-300 ",
            "constraints.engine_isolation.idle_hz",
        ),
        (
            "ratio = 0.7\n",
            "ratio = 1e300\n",
            "constraints.engine_isolation.ratio",
        ),
        (
            "algorithm = \"sqp\"\ncross_checks = [\"nelder-mead\"]",
            "algorithm = \"sqp\"\ntolerance = 1e-300\ncross_checks = [\"nelder-mead\"]",
            "method.tolerance",
        ),
        (
            "[[variables]]\nname = \"suspension_damping_factor\"",
            "[[variables]]\nname = \"front_again\"\ntarget = \"added_damping\" \n\
             connectors = [\"engine_mount_front\"]\nlower = 1\nupper = 2\n\n\
             [[variables]]\nname = \"suspension_damping_factor\"",
            "variables[3].target",
        ),
    ];
    for (from, to, key) in cases {
        let text = replaced_once(&six, from, to);
        // The first line `to` adds (the second variable's is its `target`, marked by a space).
        let needle = to
            .lines()
            .find(|l| !from.contains(*l) && !l.starts_with("name"))
            .unwrap_or(to);
        refused_at(&dir, "check", &text, needle, key);
    }

    let shake = shipped("hillman_minx_1968_shake.toml");
    let cases: [(&str, &str, &str); 3] = [
        (
            "rpm = [600, 5000]",
            "rpm = [600, 1e300]",
            "load_cases.engine_secondary.rpm",
        ),
        (
            "force = 124 ",
            "force = 1e-300 ",
            "load_cases.engine_secondary.force",
        ),
        // An order-10 000 band: 100 to 833 kHz.
        (
            "order = 2\n",
            "order = 10000\n",
            "load_cases.engine_secondary.order",
        ),
    ];
    for (from, to, key) in cases {
        let text = replaced_once(&shake, from, to);
        refused_at(&dir, "check", &text, to.trim(), key);
    }

    let power = shipped("hillman_minx_1968_powertrain.toml");
    let cases: [(&str, &str, &str); 5] = [
        ("max_sag = 0.25", "max_sag = 1e-300", "layout.max_sag"),
        (
            "bounds = [500, 5000]",
            "bounds = [1e-300, 5000]",
            "layout.variables[0].bounds",
        ),
        (
            "band_hz = [6, 11]",
            "band_hz = [6, 100001]",
            "bands[0].band_hz",
        ),
        (
            "crank_radius = 1.625, rod_length = 5.7",
            "crank_radius = 6, rod_length = 5.7",
            "excitation.secondary.crank_radius",
        ),
        // An inertia of 1e-9 beside the 1.01 lbf·s²/in mass: its DOFs a million times faster.
        (
            "inertia = { xx = 25, yy = 140, zz = 130, xz = 6 }",
            "inertia = { xx = 1e-9, yy = 1e-9, zz = 1e-9 }",
            "powertrain.inertia",
        ),
    ];
    for (from, to, key) in cases {
        let text = replaced_once(&power, from, to);
        refused_at(&dir, "check", &text, to, key);
    }

    // §8.1's rigid beam on tyres 98.45 in apart, with a wheelbase of 145.7 in (3.7 m).
    let beam = std::fs::read_to_string("tests/load_cases_road.rs").unwrap();
    let start = beam
        .find("[study]\nname = \"Rigid beam on two tyres")
        .unwrap();
    let end = start + beam[start..].find("\"#;").unwrap();
    let text = replaced_once(&beam[start..end], "wheelbase = 98.45", "wheelbase = 145.7");
    refused_at(
        &dir,
        "check",
        &text,
        "wheelbase = 145.7",
        "load_cases.road.wheelbase",
    );

    // --grid starts in the magnitude range too.
    let out = dir.join("out");
    assert_refused(
        "--grid 1e-300:30:50:log",
        &[
            "frf",
            "studies/quarter_car_a3.toml",
            "--grid",
            "1e-300:30:50:log",
            "--out",
            out.to_str().unwrap(),
        ],
        &out,
        &["--grid", "out of range"],
    );
}

#[test]
fn messages_name_the_key_and_its_line() {
    // Item 13: these were located at 1:1, not at all, or not as the study's key.
    let dir = folder("fuzz_messages");
    let six = shipped("hillman_minx_1968.toml");
    let text = replaced_once(
        &six,
        "first = { name = \"comfort\", output = \"body_z\", band_hz = [0.5, 20] }",
        "first = { name = \"comfort\", band_hz = [0.5, 20] }",
    );
    refused_at(&dir, "check", &text, "first = { name", "pareto.first");
    let text = replaced_once(
        &six,
        "y = \"hydraulic_front\"\n",
        "y = \"hydraulic_front\"\nof = { band_hz = [1, 2] }\n",
    );
    refused_at(&dir, "check", &text, "of = { band_hz", "carpet[0].of");
    let text = replaced_once(&six, "grid = \"thesis\"  ", "start_hz = 1\nstop_hz = 30\n#");
    refused_at(&dir, "check", &text, "start_hz = 1\n", "frequency");
    // A Table 5.2 row with neither band_hz nor dof.
    let shake = shipped("hillman_minx_1968_shake.toml");
    let text = replaced_once(
        &shake,
        "mode = \"Fundamental body mode (1.4/1.5 Hz)\"\nband_hz = [1.0, 2.0]\n",
        "mode = \"Fundamental body mode (1.4/1.5 Hz)\"\n",
    );
    refused_at(
        &dir,
        "check",
        &text,
        "mode = \"Fundamental body mode",
        "mobility_reduction.rows[0]",
    );

    // A datetime where a name goes: serde's "map"/"borrowed string" wording, with the key.
    let text = replaced_once(&six, "name = \"hydraulic_rear\"", "name = 1979-05-27");
    let study = dir.join("s.toml");
    std::fs::write(&study, &text).unwrap();
    let run = optimise(&["check", study.to_str().unwrap()]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("`name`"), "{}", run.stderr);
    assert!(!run.stderr.contains("map,"), "{}", run.stderr);

    // Invalid UTF-8, at its line:column.
    let mut bytes = six.clone().into_bytes();
    let at = six.find("hydraulic_rear").unwrap() + 4;
    bytes[at] = 0xff;
    std::fs::write(&study, &bytes).unwrap();
    let line = line_of(&six, "hydraulic_rear");
    let run = optimise(&["check", study.to_str().unwrap()]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(
        run.stderr.contains(&format!("s.toml:{line}:13:")),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("UTF-8"), "{}", run.stderr);

    // A plan's bad data file, at the plan's line and key as well as the file's own.
    let plan = shipped("damper_linearisation_a2_1.toml");
    std::fs::write(dir.join("data/bad.csv"), "velocity,extension_force\n1,2\n").unwrap();
    let text = replaced_once(
        &plan,
        "curve = \"data/front_damper_fig_4_13.csv\"",
        "curve = \"data/bad.csv\"",
    );
    std::fs::write(&study, &text).unwrap();
    let out = dir.join("out");
    let line = line_of(&text, "curve = \"data/bad.csv\"");
    assert_refused(
        "plan's bad curve",
        &[
            "linearise",
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &out,
        &[&format!("s.toml:{line}:"), "`dampers[2].curve`", "bad.csv"],
    );

    // `--grid -1:…` is a grid to refuse, not an unknown argument.
    assert_refused(
        "--grid -1:30:10",
        &[
            "frf",
            "studies/quarter_car_a3.toml",
            "--grid",
            "-1:30:10",
            "--out",
            out.to_str().unwrap(),
        ],
        &out,
        &["--grid", "start must be ≥ 0 Hz"],
    );

    // A study file has a size limit, checked while reading: /dev/zero is not read to 2 GB.
    if Path::new("/dev/zero").exists() {
        let t = std::time::Instant::now();
        let run = optimise(&["check", "/dev/zero"]);
        assert_eq!(run.code, 2, "{}", run.stderr);
        assert!(run.stderr.contains("/dev/zero"), "{}", run.stderr);
        assert!(run.stderr.contains("4 MiB"), "{}", run.stderr);
        assert!(t.elapsed().as_secs_f64() < 10.0, "{:?}", t.elapsed());
    }
}

#[test]
fn an_out_of_reach_stiffness_fit_is_the_inputs_fault_at_its_key() {
    // Item 9: §5.2's fit of the mounts' dynamic-to-static ratio to a 1000 Hz engine mode
    // (no ratio in 0.25–8 reaches it) ended `summary` with exit 3 and nothing written.
    let dir = folder("fuzz_stiffness_fit");
    let shake = shipped("hillman_minx_1968_shake.toml");
    let text = replaced_once(&shake, "target_hz = 15\n", "target_hz = 1000\n");
    for job in ["check", "summary"] {
        refused_at(
            &dir,
            job,
            &text,
            "target_hz = 1000",
            "dynamic_stiffness_fit.mounts_for_15hz.target_hz",
        );
    }
}
