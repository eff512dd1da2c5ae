//! `optimise powertrain`: the shipped study's files and their headers, statics in equilibrium,
//! the forced response's quasi-static limit, and bad input refused (exit 2, located, nothing
//! written).

mod common;

use std::path::Path;

use common::{assert_refused, header, line_of, optimise, replaced_once, scratch_dir};
use nalgebra::Vector3;
use shake::analysis::powertrain::excitation::magnitude;
use shake::analysis::powertrain::{response_sweep, static_loads, Excitation};
use shake::study::powertrain::PowertrainStudy;

const STUDY: &str = include_str!("../studies/hillman_minx_1968_powertrain.toml");

fn shipped() -> PowertrainStudy {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/hillman_minx_1968_powertrain.toml");
    PowertrainStudy::load(&p).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_shipped_study_writes_its_files_with_the_contract_headers() {
    let dir = scratch_dir("powertrain_cli_files");
    let out = dir.join("out");
    let run = optimise(&[
        "powertrain",
        "studies/hillman_minx_1968_powertrain.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(
        header(&out.join("ked.csv")),
        "mode,frequency_hz,x,y,z,roll,pitch,yaw,dominant"
    );
    assert_eq!(
        header(&out.join("ked_tra.csv")),
        "mode,frequency_hz,x,y,z,roll,pitch,yaw,dominant"
    );
    assert!(header(&out.join("tra.csv")).starts_with("axis,point_x,point_y,point_z,direction_x"));
    for f in [
        "report.md",
        "ked.svg",
        "views.svg",
        "placement.svg",
        "statics.csv",
        "placement.csv",
        "response.csv",
        "response_firing_torque.svg",
    ] {
        let text = std::fs::read_to_string(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(
            !text.contains("NaN") && !text.contains("inf,") && !text.contains(",inf"),
            "{f}"
        );
    }
    assert!(header(&out.join("optimum.csv")).starts_with("name,value,unit"));
    let ked = std::fs::read_to_string(out.join("ked.csv")).unwrap();
    for row in ked.lines().skip(1) {
        let sum: f64 = row
            .split(',')
            .skip(2)
            .take(6)
            .map(|c| c.parse::<f64>().unwrap())
            .sum();
        assert!((sum - 100.0).abs() < 1e-9, "{row}");
    }
}

#[test]
fn mount_forces_balance_the_weight_and_the_drive_torque() {
    let s = shipped();
    let model = s.system.assemble();
    let cg = s.system.bodies[0].centre_of_gravity;
    let w = s.system.bodies[0].mass * s.units.standard_gravity();
    let torque = s.crankshaft_axis * s.drive.as_ref().unwrap().reaction();
    let case = static_loads(
        &s.system,
        &model,
        "both",
        Vector3::new(0.0, 0.0, -w),
        torque,
    )
    .unwrap();
    let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
    for (m, l) in s.system.mounts.iter().zip(&case.mounts) {
        force += l.force_global;
        moment += (m.position - cg).cross(&l.force_global);
    }
    assert!(
        (force - Vector3::new(0.0, 0.0, w)).norm() < 1e-9 * w,
        "{force}"
    );
    assert!((moment + torque).norm() < 1e-9 * torque.norm(), "{moment}");
}

#[test]
fn at_a_crawl_the_mounts_pass_on_the_firing_torque_quasi_statically() {
    let s = shipped();
    let model = s.system.assemble();
    let cg = s.system.bodies[0].centre_of_gravity;
    let e = Excitation::Torque {
        name: "t".into(),
        order: 2.0,
        axis: s.crankshaft_axis,
        amplitude: 1000.0,
    };
    let r = response_sweep(&s.system, &model, &e, &[1e-3], &[]).unwrap();
    let mut moment = Vector3::zeros();
    let mut force = Vector3::zeros();
    for (m, f) in s.system.mounts.iter().zip(&r.points[0].mount_forces) {
        let f = Vector3::new(f[0].re, f[1].re, f[2].re);
        force += f;
        moment += (m.position - cg).cross(&f);
    }
    assert!(force.norm() < 1e-6, "{force}");
    assert!(
        (moment - s.crankshaft_axis * 1000.0).norm() < 1e-6 * 1000.0,
        "{moment}"
    );
    assert!(magnitude(&r.points[0].mount_forces[0]) > 0.0);
}

fn refused(name: &str, text: &str, needle: &str, fragments: &[&str]) {
    let dir = scratch_dir(&format!("powertrain_bad_{name}"));
    let file = dir.join("bad.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let line = format!("bad.toml:{}:", line_of(text, needle));
    let mut all = vec![line.as_str()];
    all.extend_from_slice(fragments);
    assert_refused(
        name,
        &[
            "powertrain",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &out,
        &all,
    );
}

#[test]
fn an_inertia_that_is_not_positive_definite_is_refused() {
    let t = replaced_once(STUDY, "zz = 130, xz = 6 }", "zz = 130, xz = 80 }");
    refused(
        "inertia",
        &t,
        "inertia = {",
        &["powertrain.inertia", "not positive definite"],
    );
}

#[test]
fn coincident_mounts_that_leave_roll_free_are_refused_and_the_direction_named() {
    let t = replaced_once(
        STUDY,
        "position = [4.17, 9, -4]",
        "position = [4.17, 0, -4]",
    );
    let t = replaced_once(&t, "position = [4.17, -9, -4]", "position = [4.17, 0, -4]");
    // Two points hold a line: the unit can turn about the line through them, nearly x.
    refused(
        "coincident",
        &t,
        "[[mounts]]\nname = \"rear\"",
        &[
            "unrestrained: roll",
            "`front_left` and `front_right` are at the same position",
        ],
    );
}

#[test]
fn axes_that_are_not_a_rotation_are_refused() {
    let skewed = replaced_once(
        STUDY,
        "euler_deg = [-45, 0, 0]",
        "axes = [[1, 0, 0], [0, 1, 0], [0, 0.5, 1]]",
    );
    refused(
        "skewed",
        &skewed,
        "axes = [[1, 0, 0], [0, 1, 0], [0, 0.5",
        &["mounts[1].axes", "not a rotation"],
    );
    let mirrored = replaced_once(
        STUDY,
        "euler_deg = [-45, 0, 0]",
        "axes = [[1, 0, 0], [0, 1, 0], [0, 0, -1]]",
    );
    refused(
        "mirrored",
        &mirrored,
        "axes = [[1, 0, 0], [0, 1, 0], [0, 0, -1",
        &["reflection"],
    );
}

#[test]
fn an_unknown_direction_name_is_refused() {
    let t = replaced_once(STUDY, "direction = \"z\"", "direction = \"up\"");
    refused("direction", &t, "secondary = {", &["up", "roll"]);
    let t = replaced_once(STUDY, "mode = \"pitch\"", "mode = \"heave\"");
    refused("band", &t, "mode = \"heave\"", &["heave"]);
}

#[test]
fn an_rpm_range_with_a_zero_is_refused() {
    let t = replaced_once(STUDY, "from = 600", "from = 0");
    refused("rpm", &t, "rpm = {", &["excitation.rpm.from", "0 rev/min"]);
}

#[test]
fn a_layout_variable_naming_an_unknown_mount_is_refused() {
    let t = replaced_once(
        STUDY,
        "mounts = [\"rear\"]\nrate = \"w\"",
        "mounts = [\"tail\"]\nrate = \"w\"",
    );
    refused(
        "layout",
        &t,
        "mounts = [\"tail\"]",
        &["layout.variables[2].mounts", "unknown mount `tail`"],
    );
}
