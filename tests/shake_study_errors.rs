//! Bad input in the flexible-body and 'shake' keys: each mistake is reported with the file,
//! line:column and key, as for every other study key.

mod common;

use std::path::Path;

use common::{line_of, replaced_once};

use shake::study::Study;

const SHAKE: &str = include_str!("../studies/hillman_minx_1968_shake.toml");
const SIX_DOF: &str = include_str!("../studies/hillman_minx_1968.toml");

/// Load `text` as if it sat in studies/ (so the rigid counterpart resolves) and return the
/// error message.
fn error_of(text: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bad.toml");
    match Study::from_str(&path, text) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

fn assert_located(text: &str, needle: &str, fragments: &[&str]) {
    let msg = error_of(text);
    let line = line_of(text, needle);
    assert!(
        msg.contains(&format!("bad.toml:{line}:")),
        "expected line {line} in: {msg}"
    );
    for f in fragments {
        assert!(msg.contains(f), "`{f}` not in: {msg}");
    }
}

#[test]
fn modal_keys() {
    let t = replaced_once(
        SHAKE,
        "at_x = 52.15             # ...",
        "at_x = 120.0             # ...",
    );
    assert_located(
        &t,
        "at_x = 120",
        &["bodies.body.modes[0].at_x", "zero or undefined"],
    );
    let t = replaced_once(SHAKE, "shape = \"free_free\"", "shape = \"clamped\"");
    assert_located(
        &t,
        "shape = \"clamped\"",
        &["modes[0].shape", "unknown shape `clamped`"],
    );
    let t = replaced_once(SHAKE, "length = 157.5           # ...", "#");
    assert_located(
        &t,
        "shape = \"free_free\"",
        &["modes[0].length", "needs the beam `length`"],
    );
    let t = replaced_once(
        SHAKE,
        "effective_mass = 1.575   # m7",
        "effective_mass = -1.575   # m7",
    );
    assert_located(
        &t,
        "effective_mass = -1.575",
        &["effective_mass", "positive"],
    );
    let t = replaced_once(
        SHAKE,
        "frequency_hz = 19        #",
        "frequency_hz = 0        #",
    );
    assert_located(&t, "frequency_hz = 0 ", &["modes[0].frequency_hz"]);
    let t = replaced_once(SHAKE, "at_x = 52.15             # ...", "#");
    assert_located(&t, "effective_mass = 1.575", &["at_x", "needs the station"]);
}

#[test]
fn beam_keys() {
    let body = "[[bodies]]\nname = \"body\"            # trimmed body shell, m2 and j2\nkind = \"rigid\"\nmass = 3.22              # m2, Table 3.1\ninertia = 6660           # j2, Table 3.1\n";
    let beam = |extra: &str| {
        replaced_once(
            SIX_DOF,
            body,
            &format!("[[bodies]]\nname = \"body\"\nkind = \"beam\"\n{extra}\n"),
        )
    };
    let t = beam("stations = [-80, 0, -10, 80]\nmass_per_length = 0.02\nbending_stiffness = 1e9");
    assert_located(
        &t,
        "stations = [-80",
        &["bodies.body.stations", "strictly ascending"],
    );
    let t = beam("stations = [-80, 0, 80]\nmass_per_length = [0.02, 0.02, 0.02, 0.02]\nbending_stiffness = 1e9");
    assert_located(
        &t,
        "mass_per_length = [",
        &[
            "mass_per_length",
            "expected 1 value (uniform), 2 (one per element) or 3 (one per station), found 4",
        ],
    );
    let t = beam("stations = [-80, 0, 80]\nmass_per_length = 0.02\nbending_stiffness = -1e9");
    assert_located(
        &t,
        "bending_stiffness = -1e9",
        &["bending_stiffness", "positive"],
    );
    let t = beam("stations = [-80, 0, 80]\nmass_per_length = 0.02\nbending_stiffness = 1e9\nmass_matrix = \"diagonal\"");
    assert_located(
        &t,
        "mass_matrix =",
        &["mass_matrix", "\"consistent\" or \"lumped\""],
    );
    let t = beam(
        "stations = [-80, 0, 80]\nmass_per_length = 0.02\nbending_stiffness = 1e9\nmass = 3.22",
    );
    assert_located(
        &t,
        "mass = 3.22\n",
        &["bodies.body.mass", "follow from mass_per_length"],
    );
    // A suspension station off the beam.
    let t = beam("stations = [-40, 0, 80]\nmass_per_length = 0.02\nbending_stiffness = 1e9");
    assert_located(
        &t,
        "from_x = -46.3",
        &["rear_suspension.from_x", "off the flexible body"],
    );
    // Beam keys on a rigid body.
    let t = replaced_once(
        SIX_DOF,
        "inertia = 6660           # j2, Table 3.1",
        "inertia = 6660\nstations = [0, 1]",
    );
    assert_located(
        &t,
        "stations = [0, 1]",
        &["bodies.body.stations", "only a kind = \"beam\""],
    );
}

#[test]
fn connector_and_section_keys() {
    let t = replaced_once(
        SIX_DOF,
        "stiffness = 2720               # k1, Table 3.1",
        "stiffness = 2720\ndynamic_to_static = 0",
    );
    assert_located(
        &t,
        "dynamic_to_static = 0",
        &["engine_mount_front.dynamic_to_static", "positive"],
    );
    let t = replaced_once(SHAKE, "measured_hz = 15  ", "measured_hz = 10  ");
    assert_located(
        &t,
        "measured_hz = 10",
        &["frequency_shift.front_structure.measured_hz", "rigid_hz"],
    );
    let t = replaced_once(
        SHAKE,
        "dofs = [\"body_bend_1\"]",
        "dofs = [\"body_bend_2\"]",
    );
    assert_located(
        &t,
        "dofs = [\"body_bend_2\"]",
        &["mode_table[0].dofs", "unknown DOF `body_bend_2`"],
    );
    let t = replaced_once(SHAKE, "to_case = \"full\"", "to_case = \"hydraulic\"");
    assert_located(
        &t,
        "to_case = \"hydraulic\"",
        &["mobility_reduction.to_case", "unknown case"],
    );
    let t = replaced_once(
        SHAKE,
        "dof = \"body_bend_1\"",
        "dof = \"body_bend_1\"\nband_hz = [18, 20]",
    );
    assert!(error_of(&t).contains("exactly one"), "{}", error_of(&t));
    let t = replaced_once(
        SHAKE,
        "rigid_counterpart = \"hillman_minx_1968.toml\"",
        "rigid_counterpart = \"no_such.toml\"",
    );
    assert_located(
        &t,
        "rigid_counterpart = \"no_such",
        &["study.rigid_counterpart", "does not load"],
    );
    let t = replaced_once(
        SHAKE,
        "dof = \"engine_z\"\ntarget_hz = 15",
        "dof = \"engine_q\"\ntarget_hz = 15",
    );
    assert_located(
        &t,
        "dof = \"engine_q\"",
        &["dynamic_stiffness_fit.mounts_for_15hz.dof", "unknown DOF"],
    );
}
