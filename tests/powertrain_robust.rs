//! The powertrain layout made robust over mount-rate scatter (issue 13 item 5, `[robust]`):
//! the worst-case optimum meets every constraint at every corner of the ±15 % box (checked by
//! scaling the rates directly, not through the robust code) and its worst-case least KED is
//! no worse than the nominal optimum's; bad input refused, located.

mod common;

use std::path::Path;

use common::{assert_refused, line_of, replaced_once, scratch_dir};
use shake::commands::powertrain::{run, LAYOUT_SLP};
use shake::optimise::SmoothProblem;
use shake::study::powertrain::PowertrainStudy;

const STUDY: &str = include_str!("../studies/hillman_minx_1968_powertrain.toml");

#[test]
fn the_worst_case_layout_meets_every_constraint_at_every_corner_of_the_scatter() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/hillman_minx_1968_powertrain.toml");
    let s = PowertrainStudy::load(&p).unwrap_or_else(|e| panic!("{e}"));
    let r = s.robust.as_ref().expect("[robust]");
    let problem = &s.layout.as_ref().unwrap().problem;
    let out = run(&s).unwrap();
    let robust = out.robust.as_ref().unwrap();
    let _ = LAYOUT_SLP;
    let mut least = f64::INFINITY;
    for corner in 0..4 {
        let theta = [
            0.85 + 0.3 * (corner & 1) as f64,
            0.85 + 0.3 * (corner >> 1) as f64,
        ];
        let mut sys = problem.system_at(&robust.best.u);
        for (mounts, t) in r.mounts.iter().zip(theta) {
            for &m in mounts {
                sys.mounts[m].rates.iter_mut().for_each(|k| *k *= t);
            }
        }
        let d = problem.evaluate_system(sys, &robust.best.u).unwrap();
        assert!(
            problem.feasible(&d),
            "corner {theta:?}: {:?}",
            problem.constraints(&d)
        );
        least = least.min(-problem.objective(&d));
    }
    // The robust value is the worst over corners and inner points: at most the corners' least.
    assert!(-robust.best.objective.value() <= least + 1e-12);
    assert!(
        -robust.best.objective.value() >= -robust.at_nominal.objective.value() - 1e-9,
        "robust {} vs nominal optimum's worst case {}",
        -robust.best.objective.value(),
        -robust.at_nominal.objective.value()
    );
}

fn refused(name: &str, text: &str, needle: &str, fragments: &[&str]) {
    let dir = scratch_dir(&format!("powertrain_robust_bad_{name}"));
    let file = dir.join("bad.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let line = format!("bad.toml:{}:", line_of(text, needle));
    let mut all = vec![line.as_str()];
    all.extend_from_slice(fragments);
    let args = [
        "powertrain",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    assert_refused(name, &args, &out, &all);
}

#[test]
fn an_unknown_mount_in_a_robust_parameter_is_refused_and_the_mounts_listed() {
    let t = replaced_once(
        STUDY,
        "mounts = [\"rear\"]\nscatter",
        "mounts = [\"rear_left\"]\nscatter",
    );
    refused(
        "mount",
        &t,
        "\"rear_left\"",
        &[
            "robust.parameters[1].mounts",
            "unknown mount `rear_left`",
            "`front_left`",
        ],
    );
}

#[test]
fn a_mount_in_two_robust_parameters_is_refused() {
    let t = replaced_once(
        STUDY,
        "mounts = [\"rear\"]\nscatter",
        "mounts = [\"front_left\"]\nscatter",
    );
    refused(
        "twice",
        &t,
        "mounts = [\"front_left\"]\nscatter",
        &["robust.parameters[1].mounts", "already scatters"],
    );
}
