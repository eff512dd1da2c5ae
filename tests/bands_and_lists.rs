//! Shapes of input that used to pass (issue 12 classes 6 and 9): a band written as anything but
//! two numbers, and the same name listed twice in a list of names. Each is exit 2 with the
//! file, line:column and key, and nothing written.

mod common;

use common::{assert_refused, line_of, replaced_once, scratch_dir};

fn write(dir: &std::path::Path, text: &str) -> String {
    let p = dir.join("s.toml");
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn a_band_of_five_mixed_entries_is_refused_naming_them() {
    // serde's [f64; 2] took the first two entries and dropped "x", true and [1].
    let dir = scratch_dir("bands_mixed");
    let base = std::fs::read_to_string("studies/hillman_minx_1968.toml").unwrap();
    let text = replaced_once(
        &base,
        "band_hz = [10, 20]",
        r#"band_hz = [0.1, 20, "x", true, [1]]"#,
    );
    let study = write(&dir, &text);
    let out = dir.join("out");
    let line = line_of(&text, r#"band_hz = [0.1, 20, "x""#);
    assert_refused(
        "mixed band",
        &["mounts", &study, "--out", out.to_str().unwrap()],
        &out,
        &[
            &format!("s.toml:{line}:"),
            "`band_hz`",
            "expected two numbers [lo, hi] in Hz, found 5 entries",
            "\"x\" (a string)",
        ],
    );
}

#[test]
fn a_band_of_three_numbers_in_an_inline_table_is_refused() {
    let dir = scratch_dir("bands_three");
    let base = std::fs::read_to_string("studies/hillman_minx_1968.toml").unwrap();
    let text = replaced_once(
        &base,
        "first = { name = \"comfort\", output = \"body_z\", band_hz = [0.5, 20] }",
        "first = { name = \"comfort\", output = \"body_z\", band_hz = [0.5, 20, 30] }",
    );
    let study = write(&dir, &text);
    let out = dir.join("out");
    let line = line_of(&text, "band_hz = [0.5, 20, 30]");
    assert_refused(
        "three-number band",
        &["mounts", &study, "--out", out.to_str().unwrap()],
        &out,
        &[&format!("s.toml:{line}:"), "found 3 entries: [0.5, 20, 30]"],
    );
}

#[test]
fn a_hundred_thousand_copies_of_one_cross_check_are_refused_at_the_second() {
    // Each copy used to cost a full Nelder–Mead pass.
    let dir = scratch_dir("lists_cross_checks");
    let base = std::fs::read_to_string("studies/hillman_minx_1968.toml").unwrap();
    let copies = vec!["\"nelder-mead\""; 100_000].join(", ");
    let text = replaced_once(
        &base,
        "cross_checks = [\"nelder-mead\"]",
        &format!("cross_checks = [{copies}]"),
    );
    let study = write(&dir, &text);
    let out = dir.join("out");
    let line = line_of(&text, "cross_checks = [");
    assert_refused(
        "repeated cross-check",
        &["mounts", &study, "--out", out.to_str().unwrap()],
        &out,
        &[
            &format!("s.toml:{line}:"),
            "`method.cross_checks`",
            &format!("duplicate entry 'nelder-mead' (first at line {line})"),
        ],
    );
}

#[test]
fn a_connector_listed_twice_in_a_decoupled_estimate_is_refused() {
    let dir = scratch_dir("lists_connectors");
    let base = std::fs::read_to_string("studies/hillman_minx_1968.toml").unwrap();
    let once = "connectors = [\"engine_mount_front\", \"engine_mount_rear\"]";
    let at = base.find(once).unwrap();
    let text = format!(
        "{}connectors = [\"engine_mount_front\",\n  \"engine_mount_rear\", \"engine_mount_front\"]{}",
        &base[..at],
        &base[at + once.len()..]
    );
    let study = write(&dir, &text);
    let out = dir.join("out");
    let first = line_of(&text, "connectors = [\"engine_mount_front\",\n");
    assert_refused(
        "repeated connector",
        &["modes", &study, "--out", out.to_str().unwrap()],
        &out,
        &[
            &format!("s.toml:{}:", first + 1),
            "decoupled[2].connectors",
            &format!("duplicate entry 'engine_mount_front' (first at line {first})"),
        ],
    );
}

#[test]
fn a_damper_curve_with_micro_velocity_steps_is_refused_at_its_key() {
    // velocities ×1e-12 (steps of 1e-12 in/s): the strut's rate becomes ~1e12 lbf·s/in and
    // `simulate` ran 191 s before giving up with exit 3.
    let dir = scratch_dir("lists_curve_steps");
    std::fs::create_dir_all(dir.join("data")).unwrap();
    let text = std::fs::read_to_string("studies/quarter_car_road.toml").unwrap();
    let study = write(&dir, &text);
    let curve = std::fs::read_to_string("studies/data/front_damper.csv").unwrap();
    let scaled: Vec<String> = curve
        .lines()
        .map(|l| match l.split_once(',') {
            Some((v, rest)) if v.trim().parse::<f64>().is_ok() => {
                format!("{:e},{rest}", v.trim().parse::<f64>().unwrap() * 1e-12)
            }
            _ => l.to_string(),
        })
        .collect();
    std::fs::write(dir.join("data/front_damper.csv"), scaled.join("\n")).unwrap();
    let out = dir.join("out");
    let line = line_of(&text, "damping_curve = ");
    assert_refused(
        "micro-step curve",
        &["simulate", &study, "--out", out.to_str().unwrap()],
        &out,
        &[
            &format!("s.toml:{line}:"),
            "damping_curve`",
            "past the limit of 1e7 per s",
        ],
    );
    // The shipped curve is far inside the limit.
    let shipped = common::optimise(&["check", "studies/quarter_car_road.toml"]);
    assert_eq!(shipped.code, 0, "{}", shipped.stderr);
}
