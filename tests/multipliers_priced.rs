//! Issue 19 item 3: every active limit priced, and the price right. For every active
//! constraint of every shipped `mounts` study with constraints (the Hillman Minx six-DOF
//! study's Table 3.1 car and the shake study), the multiplier optimum.csv prints is within
//! 5 % of the difference quotient −Δf*/Δlimit of the optimum re-solved with the limit moved
//! by ±0.2 % (SLP warm-started from the optimum); for every variable on a bound, the bound
//! multiplier (in objective units per the variable's own unit) likewise against the bound
//! moved. An active constraint is never printed "slack".

mod common;

use std::collections::BTreeMap;

use common::{optimise, scratch_dir};
use shake::optimise::problem::{ConstraintKind, Problem};
use shake::optimise::sqp::Slp;
use shake::optimise::{DesignSpace, Evaluator, NoProgress, Solver};

/// Relative step of the moved limit.
const STEP: f64 = 2e-3;

/// optimum.csv as name → (value, at_bound, multiplier).
fn optimum_csv(path: &std::path::Path) -> BTreeMap<String, (f64, String, Option<f64>)> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let value = f.get(1)?.parse().ok()?;
            Some((
                f[0].to_string(),
                (
                    value,
                    f.get(3).copied().unwrap_or("").to_string(),
                    f.get(4).and_then(|m| m.parse().ok()),
                ),
            ))
        })
        .collect()
}

/// The objective re-solved on `problem` from `x` (SLP, the study's tolerance).
fn resolved(space: &DesignSpace, problem: &Problem, x: &[f64]) -> f64 {
    let ev = Evaluator::new(DesignSpace::new(space.baseline, problem));
    let slp = Slp {
        tolerance: problem.method.tolerance,
        max_iterations: problem.method.max_iterations,
    };
    let start = ev.evaluate(x).unwrap();
    let out = slp.minimise(&ev, &start, &mut NoProgress).unwrap();
    assert!(out.best.feasible(), "re-solve infeasible");
    out.best.objective.value
}

fn check(study_file: &str) {
    let dir = scratch_dir(&format!("multipliers_{study_file}"));
    let run = optimise(&[
        "mounts",
        &format!("studies/{study_file}"),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let csv = optimum_csv(&dir.join("optimum.csv"));
    let s = common::study(study_file);
    let space = s.design_space().unwrap();
    let problem = space.problem;
    let x: Vec<f64> = problem.variables.iter().map(|v| csv[&v.name].0).collect();
    let mut checked = 0;
    for (i, c) in problem.constraints.iter().enumerate() {
        let ConstraintKind::Response { limit, .. } = c.kind else {
            continue;
        };
        let margin = csv[&format!("{}.margin", c.name)].0;
        if margin / limit > 1e-5 {
            continue;
        }
        let printed = csv[&c.name]
            .2
            .expect("an active constraint has a multiplier");
        let moved = |factor: f64| {
            let mut p = problem.clone();
            if let ConstraintKind::Response { limit, .. } = &mut p.constraints[i].kind {
                *limit *= factor;
            }
            resolved(&space, &p, &x)
        };
        let quotient = (moved(1.0 - STEP) - moved(1.0 + STEP)) / (2.0 * STEP * limit);
        assert!(
            (printed - quotient).abs() <= 0.05 * quotient.abs(),
            "{study_file} {}: multiplier {printed}, difference quotient {quotient}",
            c.name
        );
        checked += 1;
    }
    for (j, v) in problem.variables.iter().enumerate() {
        let (_, bound, printed) = &csv[&v.name];
        if bound.is_empty() || v.lower == 0.0 && bound == "lower" {
            // A bound at 0 cannot move outward (a negative rate is not a design).
            continue;
        }
        let printed = printed.expect("a variable on a bound has a multiplier");
        let at = if bound == "upper" { v.upper } else { v.lower };
        let moved = |factor: f64| {
            let mut p = problem.clone();
            let var = &mut p.variables[j];
            if bound == "upper" {
                var.upper *= factor;
            } else {
                var.lower *= factor;
            }
            let mut x = x.clone();
            x[j] = x[j].clamp(p.variables[j].lower, p.variables[j].upper);
            resolved(&space, &p, &x)
        };
        // Outward: up for an upper bound, down for a lower one.
        let out = if bound == "upper" { 1.0 } else { -1.0 };
        let quotient = (moved(1.0 - out * STEP) - moved(1.0 + out * STEP)) / (2.0 * STEP * at);
        assert!(
            (printed - quotient).abs() <= 0.05 * quotient.abs(),
            "{study_file} {} ({bound} bound): multiplier {printed}, difference quotient {quotient}",
            v.name
        );
        checked += 1;
    }
    assert!(checked > 0, "{study_file}: nothing active to check");
    assert!(
        // The nominal optimum's table: the lines before its KKT residual.
        !run.stdout
            .lines()
            .take_while(|l| !l.starts_with("KKT residual"))
            .any(|l| l.contains("0 (slack)")
                && problem.constraints.iter().any(|c| {
                    l.starts_with(&format!("{} ", c.name))
                        && csv[&format!("{}.margin", c.name)].0.abs() <= 1e-9
                })),
        "an active constraint printed slack:\n{}",
        run.stdout
    );
}

#[test]
fn every_active_limit_of_the_shake_study_is_priced_by_its_re_solves() {
    check("hillman_minx_1968_shake.toml");
}

#[test]
fn every_active_limit_of_the_table_3_1_study_is_priced_by_its_re_solves() {
    check("hillman_minx_1968.toml");
}
