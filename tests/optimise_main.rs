//! The main job on the six-DOF car: minimax of the 10–20 Hz body mobility with engine-travel
//! limits; analytic sensitivities against finite differences; identical results on 1 and N
//! threads; bad optimisation input and unreachable goals.

mod common;

use std::process::Command;

use common::study;
use shake::optimise::design::DesignSpace;
use shake::optimise::evaluate::Evaluator;
use shake::optimise::sensitivity::magnitude_gradient;
use shake::optimise::{run, NoProgress};
use shake::study::optimisation::Algorithm;

#[test]
fn engine_travel_is_active_and_solvers_agree() {
    let s = study("hillman_minx_1968.toml");
    let problem = s.optimisation.as_ref().unwrap();
    let ev = Evaluator::new(DesignSpace::new(s.baseline(), problem));
    let as_built = ev.evaluate(&ev.space.as_built()).unwrap();
    // The as-built design (Table 3.1, η1 = .43) reproduces the `full` case's body peak.
    assert!((ev.space.as_built()[3] - 0.4149).abs() < 1e-3);
    let sqp = run(&ev, Algorithm::Sqp, &mut NoProgress).unwrap();
    let nm = run(&ev, Algorithm::NelderMead, &mut NoProgress).unwrap();
    assert!(sqp.converged() && sqp.best.feasible());
    assert!(sqp.best.objective.value < 0.6 * as_built.objective.value);
    assert!(
        (nm.best.objective.value - sqp.best.objective.value).abs()
            <= 1e-3 * sqp.best.objective.value
    );
    let travel: Vec<f64> = sqp.best.constraints[..2]
        .iter()
        .map(|c| c.normalised)
        .collect();
    assert!(
        travel.iter().any(|g| g.abs() < 1e-4),
        "no active engine-travel limit: {travel:?}"
    );
}

#[test]
fn adjoint_sensitivities_match_finite_differences() {
    let s = study("hillman_minx_1968.toml");
    let problem = s.optimisation.as_ref().unwrap();
    let ev = Evaluator::new(DesignSpace::new(s.baseline(), problem));
    let x = vec![1.3, 25.0, 6.0, 0.35];
    let u = ev.space.to_unit(&x);
    for probe in 0..3 {
        for f in [2.0, 11.0, 14.5] {
            let (m, g) = magnitude_gradient(&ev, &x, probe, f).unwrap();
            for j in 0..x.len() {
                let h = 1e-5;
                let mut up = u.clone();
                let mut um = u.clone();
                up[j] += h;
                um[j] -= h;
                let mp = magnitude_gradient(&ev, &ev.space.to_physical(&up), probe, f)
                    .unwrap()
                    .0;
                let mm = magnitude_gradient(&ev, &ev.space.to_physical(&um), probe, f)
                    .unwrap()
                    .0;
                let fd = (mp - mm) / (2.0 * h);
                assert!(
                    (g[j] - fd).abs() <= 1e-5 * m.max(fd.abs()) + 1e-12,
                    "probe {probe} f {f} var {j}: adjoint {} vs FD {fd}",
                    g[j]
                );
            }
        }
    }
}

fn mounts(args: &[&str], threads: &str) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_optimise"))
        .arg("mounts")
        .args(args)
        .env("RAYON_NUM_THREADS", threads)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn one_and_two_threads_write_identical_files() {
    let a = common::scratch_dir("threads_1");
    let b = common::scratch_dir("threads_2");
    assert_eq!(
        mounts(
            &[
                "studies/shake_absorber_a4.toml",
                "--out",
                a.to_str().unwrap()
            ],
            "1"
        )
        .0,
        Some(0)
    );
    assert_eq!(
        mounts(
            &[
                "studies/shake_absorber_a4.toml",
                "--out",
                b.to_str().unwrap()
            ],
            "2"
        )
        .0,
        Some(0)
    );
    for f in ["optimum.csv", "carpet.csv", "reproduction.csv"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs"
        );
    }
}

const SHIPPED: &str = include_str!("../studies/shake_absorber_a4.toml");

fn run_edited(name: &str, from: &str, to: &str) -> (Option<i32>, String, std::path::PathBuf) {
    assert_eq!(SHIPPED.matches(from).count(), 1, "`{from}`");
    let dir = common::scratch_dir(name);
    let path = dir.join("study.toml");
    std::fs::write(&path, SHIPPED.replace(from, to)).unwrap();
    let out = dir.join("out");
    let (code, err) = mounts(
        &[path.to_str().unwrap(), "--out", out.to_str().unwrap()],
        "2",
    );
    (code, err, out)
}

#[test]
fn bad_optimisation_input_is_exit_2_and_writes_nothing() {
    for (name, from, to, expect) in [
        (
            "inverted_bounds",
            "lower = 2\nupper = 300",
            "lower = 300\nupper = 2",
            "inverted bounds",
        ),
        (
            "unknown_target",
            "target = \"damping\"\nconnectors = [\"engine_mounts\"]",
            "target = \"stiffnes\"\nconnectors = [\"engine_mounts\"]",
            // serde lists the choices itself: the key, the value and every target.
            "`target`: unknown variant `stiffnes`, expected one of `stiffness_scale`, `damping`, `added_damping`, `damping_factor`, `path`",
        ),
        (
            "unknown_path",
            "path = \"connectors.engine_mounts.stiffness\"",
            "path = \"connectors.engine_mount.stiffness\"",
            "unknown connector `engine_mount`",
        ),
        (
            "unknown_output",
            "output = \"front_end_z\"\nband_hz = [1, 40]",
            "output = \"body_z\"\nband_hz = [1, 40]",
            "unknown output `body_z`",
        ),
        (
            "inverted_band",
            "band_hz = [1, 40]",
            "band_hz = [40, 1]",
            "inverted band",
        ),
        (
            "unknown_carpet_var",
            "y = \"mount_damping\"",
            "y = \"damping\"",
            "unknown variable `damping`",
        ),
        (
            "unknown_algorithm",
            "algorithm = \"sqp\"",
            "algorithm = \"newton\"",
            "`algorithm`: unknown variant `newton`, expected one of `sqp`, `nelder-mead`, `particle-swarm`, `grid`",
        ),
    ] {
        let (code, err, out) = run_edited(name, from, to);
        assert_eq!(code, Some(2), "{name}: {err}");
        assert!(
            err.contains(expect) && err.contains("study.toml:"),
            "{name}: {err}"
        );
        assert!(!out.exists(), "{name}: output written");
    }
}

#[test]
fn a_constraint_on_an_unknown_output_is_exit_2() {
    let text = SHIPPED.replace(
        "[method]",
        "[[constraints]]\nname = \"travel\"\nkind = \"output\"\noutput = \"gearbox_z\"\nband_hz = [1, 40]\nlimit = 1\n\n[method]",
    );
    let dir = common::scratch_dir("unknown_constraint_output");
    let path = dir.join("study.toml");
    std::fs::write(&path, text).unwrap();
    let (code, err) = mounts(
        &[
            path.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
        ],
        "2",
    );
    assert_eq!(code, Some(2));
    assert!(err.contains("unknown output `gearbox_z`"), "{err}");
}

#[test]
fn no_feasible_design_is_exit_3_with_the_report_marked() {
    let text = SHIPPED.replace(
        "[method]",
        "[[constraints]]\nname = \"travel\"\nkind = \"engine_travel\"\nconnectors = [\"engine_mounts\"]\nband_hz = [1, 40]\nlimit = 1e-6\n\n[method]",
    );
    let dir = common::scratch_dir("infeasible");
    let path = dir.join("study.toml");
    std::fs::write(&path, text).unwrap();
    let out = dir.join("out");
    let (code, err) = mounts(
        &[path.to_str().unwrap(), "--out", out.to_str().unwrap()],
        "2",
    );
    assert_eq!(code, Some(3), "{err}");
    // Issue 19 item 4: the smallest set that cannot be met (here the travel limit alone),
    // with its best value, never "the optimum".
    assert!(
        err.contains("no feasible design: the limit travel cannot be met by any design searched"),
        "{err}"
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("Goal not reached") && report.contains("travel at best "),
        "{report}"
    );
    let optimum = std::fs::read_to_string(out.join("optimum.csv")).unwrap();
    assert!(optimum.contains("feasible,0,"));
}

#[test]
fn an_unconverged_solver_is_exit_3_with_the_best_point_written() {
    let (code, err, out) = run_edited(
        "unconverged",
        "algorithm = \"sqp\"",
        "algorithm = \"sqp\"\nmax_iterations = 1",
    );
    assert_eq!(code, Some(3), "{err}");
    assert!(err.contains("did not converge"), "{err}");
    assert!(std::fs::read_to_string(out.join("optimum.csv"))
        .unwrap()
        .contains("converged,0,"));
}
