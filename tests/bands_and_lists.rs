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
        "comfort = { output = \"body_z\", band_hz = [0.5, 20] }",
        "comfort = { output = \"body_z\", band_hz = [0.5, 20, 30] }",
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
