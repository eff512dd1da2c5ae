//! Every solver says truthfully why it stopped: the SLP and Nelder–Mead converge on the
//! A.3 quarter car, reach their iteration limits when given one iteration, the particle
//! swarm (which has no convergence test) reports its iteration limit, and the grid converges
//! by evaluating every combination.

use shake::optimise::derivative_free::{NelderMead, ParticleSwarm};
use shake::optimise::sqp::Slp;
use shake::optimise::sweep::Grid;
use shake::optimise::{Criterion, Evaluator, NoProgress, Solver, Termination};
use shake::study::Study;

fn study(name: &str) -> Study {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies")
        .join(name);
    Study::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn solve(s: &Study, solver: &dyn for<'a> Solver<Evaluator<'a>>) -> Termination {
    let ev = Evaluator::new(s.design_space().expect("an optimisation"));
    let start = ev.evaluate(&ev.space.start()).unwrap();
    solver
        .minimise(&ev, &start, &mut NoProgress)
        .unwrap()
        .termination
}

#[test]
fn slp_converges_and_reports_its_criterion() {
    let s = study("quarter_car_a3.toml");
    let t = solve(
        &s,
        &Slp {
            tolerance: 1e-4,
            max_iterations: 100,
        },
    );
    assert!(t.converged(), "{t}");
}

#[test]
fn slp_with_one_iteration_reaches_its_limit() {
    let s = study("hillman_minx_1968.toml");
    let t = solve(
        &s,
        &Slp {
            tolerance: 1e-4,
            max_iterations: 1,
        },
    );
    assert_eq!(t, Termination::IterationLimit);
}

#[test]
fn nelder_mead_converges_on_its_simplex_spread() {
    let s = study("quarter_car_a3.toml");
    let t = solve(
        &s,
        &NelderMead {
            tolerance: 1e-4,
            max_iterations: 100,
        },
    );
    assert_eq!(
        t,
        Termination::Converged {
            criterion: Criterion::SimplexSpread
        }
    );
}

#[test]
fn nelder_mead_with_one_iteration_reaches_its_limit() {
    let s = study("hillman_minx_1968.toml");
    // One SLP-sized iteration is ten Nelder–Mead steps: not enough for four variables.
    let t = solve(
        &s,
        &NelderMead {
            tolerance: 1e-4,
            max_iterations: 1,
        },
    );
    assert_eq!(t, Termination::IterationLimit);
}

#[test]
fn particle_swarm_reports_its_iteration_limit() {
    let s = study("quarter_car_a3.toml");
    let t = solve(
        &s,
        &ParticleSwarm {
            seed: 1968,
            max_iterations: 5,
        },
    );
    assert_eq!(t, Termination::IterationLimit);
}

#[test]
fn grid_converges_by_evaluating_every_combination() {
    let s = study("quarter_car_a3.toml");
    assert_eq!(
        solve(&s, &Grid),
        Termination::Converged {
            criterion: Criterion::Exhaustive
        }
    );
}
