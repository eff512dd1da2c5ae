//! Messages that point at the cause (issue 12 class 10): a huge mass named as the cause of a
//! "free" DOF, a data file's error located in the study too, a missing key at its table's
//! line, a key with no value, one line number per CSV message. Each is exit 2 with nothing
//! written.

mod common;

use std::path::Path;

use common::{assert_refused, line_of, replaced_once, scratch_dir};

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn refused(what: &str, dir: &Path, study: &str, fragments: &[&str]) {
    let out = dir.join("out");
    assert_refused(
        what,
        &["modes", study, "--out", out.to_str().unwrap()],
        &out,
        fragments,
    );
}

#[test]
fn a_huge_mass_on_a_spring_is_named_as_the_cause_not_a_free_dof() {
    // Within the magnitude range (1e15), 1e12 lbf·s²/in on the engine mounts puts the engine's
    // bounce at 9e-6 Hz: the eigen-solve sees a 0 Hz mode, which used to read "DOF engine_z is
    // free" though two springs hold it.
    let dir = scratch_dir("msg_huge_mass");
    let base = std::fs::read_to_string("studies/hillman_minx_1968.toml").unwrap();
    let text = replaced_once(
        &base,
        "mass = 1.01              # m1",
        "mass = 1e12              # m1",
    );
    let study = write(&dir, "s.toml", &text);
    let line = line_of(&text, "mass = 1e12");
    refused(
        "huge mass",
        &dir,
        &study,
        &[
            &format!("s.toml:{line}:"),
            "`bodies.engine.mass`",
            "held by springs",
            "engine_z",
        ],
    );
}

#[test]
fn a_dof_no_spring_holds_is_named_with_its_body_and_line() {
    // A rigid body on one spring at its c.g.: nothing holds its pitch.
    let dir = scratch_dir("msg_free_dof");
    let base = std::fs::read_to_string("studies/quarter_car_a3.toml").unwrap();
    let extra = "[[bodies]]\nname = \"loose\"\nkind = \"rigid\"\nmass = 0.1\ninertia = 1\n\n\
                 [[connectors]]\nname = \"loose_spring\"\nfrom = \"loose\"\nto = \"ground\"\n\
                 stiffness = 100\n\n";
    let at = base.find("[[connectors]]").unwrap();
    let text = format!("{}{}{}", &base[..at], extra, &base[at..]);
    let study = write(&dir, "s.toml", &text);
    let line = line_of(&text, "name = \"loose\"");
    let o = common::optimise(&["check", &study]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr.contains(&format!("s.toml:{line}:")),
        "{}",
        o.stderr
    );
    assert!(o.stderr.contains("`bodies.loose`"), "{}", o.stderr);
    assert!(
        o.stderr
            .contains("DOF `loose_pitch` of body `loose` is free"),
        "{}",
        o.stderr
    );
}

#[test]
fn a_bad_data_file_is_located_in_the_study_and_in_the_file() {
    let dir = scratch_dir("msg_data_file");
    std::fs::create_dir_all(dir.join("data")).unwrap();
    let study_text = std::fs::read_to_string("studies/quarter_car_road.toml").unwrap();
    let study = write(&dir, "s.toml", &study_text);
    let csv = "velocity,bump,rebound\n0,0,0\n# a comment line\n10,35,x\n";
    write(&dir.join("data"), "front_damper.csv", csv);
    let line = line_of(&study_text, "damping_curve = ");
    let out = dir.join("out");
    assert_refused(
        "bad damper curve",
        &["simulate", &study, "--out", out.to_str().unwrap()],
        &out,
        &[
            &format!("s.toml:{line}:"),
            "`simulation.connectors.suspension.damping_curve`",
            "front_damper.csv:4:3",
            "found `x`",
        ],
    );
}

#[test]
fn a_csv_row_of_the_wrong_length_gives_one_line_number() {
    // The csv reader's own text counted lines without the comment lines ("line: 3") beside
    // the file line 4 the message gave.
    let dir = scratch_dir("msg_csv_line");
    std::fs::create_dir_all(dir.join("data")).unwrap();
    let study_text = std::fs::read_to_string("studies/quarter_car_road.toml").unwrap();
    let study = write(&dir, "s.toml", &study_text);
    let csv = "velocity,bump,rebound\n# comment\n0,0,0\n10,35\n";
    write(&dir.join("data"), "front_damper.csv", csv);
    let out = dir.join("out");
    let o = common::optimise(&["simulate", &study, "--out", out.to_str().unwrap()]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("front_damper.csv:4:"), "{}", o.stderr);
    assert!(
        o.stderr.contains("found 2 fields, expected 3"),
        "{}",
        o.stderr
    );
    assert!(
        !o.stderr.contains("line: "),
        "a second line number: {}",
        o.stderr
    );
    assert!(!out.exists());
}

#[test]
fn a_missing_key_is_reported_at_its_tables_line() {
    let dir = scratch_dir("msg_missing_key");
    let base = std::fs::read_to_string("studies/quarter_car_a3.toml").unwrap();
    let text = replaced_once(&base, "kind = \"point\"\nmass = 0.133 ", "mass = 0.133 ");
    let study = write(&dir, "s.toml", &text);
    let o = common::optimise(&["check", &study]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("missing field `kind`"), "{}", o.stderr);
    assert!(
        !o.stderr.contains("s.toml:1:1:"),
        "reported at 1:1: {}",
        o.stderr
    );
    let table = text[..text.find("mass = 0.133").unwrap()]
        .rfind("[[bodies]]")
        .unwrap();
    let line = text[..table].matches('\n').count() + 1;
    assert!(
        o.stderr.contains(&format!("s.toml:{line}:")),
        "expected line {line}: {}",
        o.stderr
    );
}

#[test]
fn a_missing_section_is_named_as_a_section() {
    let dir = scratch_dir("msg_missing_section");
    let base = std::fs::read_to_string("studies/quarter_car_a3.toml").unwrap();
    let (a, b) = (
        base.find("[excitation]").unwrap(),
        base.find("[[outputs]]").unwrap(),
    );
    let text = format!("{}{}", &base[..a], &base[b..]);
    let study = write(&dir, "s.toml", &text);
    let o = common::optimise(&["check", &study]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr.contains("no `[excitation]` section"),
        "{}",
        o.stderr
    );
}

#[test]
fn a_key_with_no_value_at_the_end_of_the_file_is_explained() {
    let dir = scratch_dir("msg_no_value");
    let base = std::fs::read_to_string("studies/quarter_car_a3.toml").unwrap();
    let text = format!("{base}\n[[outputs]]\nname = ");
    let study = write(&dir, "s.toml", &text);
    let o = common::optimise(&["check", &study]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    let line = text.lines().count();
    let msg = o.stderr.trim();
    assert!(msg.contains(&format!("s.toml:{line}:")), "{msg}");
    assert!(
        msg.contains("`name`") && msg.contains("expected a value"),
        "{msg}"
    );
}
