//! Derivative-free cross-checks with argmin: Nelder–Mead and particle swarm on the
//! exact-penalty merit over the unit cube (points outside are projected onto it). They see
//! only values, so they check that the SLP's gradients have not led it to a poorer point.
//!
//! Termination is argmin's own: Nelder–Mead converges when its simplex's merit spread falls
//! below the tolerance (`TerminationReason::SolverConverged`), else it reaches its iteration
//! limit; argmin's particle swarm has no convergence test and always runs its iterations.
//!
//! Neighbours: the merit of [`super::sqp`], values from any [`SmoothProblem`], the
//! [`Solver`] interface of [`super::solver`].

use std::sync::atomic::{AtomicUsize, Ordering};

use argmin::core::{
    ArgminError, CostFunction, Error as ArgminAnyError, Executor, State, TerminationReason,
};
use argmin::solver::neldermead::NelderMead as ArgminNelderMead;
use argmin::solver::particleswarm::ParticleSwarm as ArgminParticleSwarm;
use rand_xoshiro::rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

use super::smooth::SmoothProblem;
use super::solver::{Criterion, Outcome, Progress, Solver, Termination};
use super::sqp::merit;
use super::OptimiseError;

/// The merit of a design no solver should prefer: a singular design, or one whose merit is
/// not a number (argmin's comparisons need an order).
const WORST: f64 = f64::MAX / 4.0;

struct Merit<'a, P> {
    problem: &'a P,
    f0: f64,
    count: &'a AtomicUsize,
}

impl<P: SmoothProblem> CostFunction for Merit<'_, P> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Self::Param) -> Result<f64, ArgminAnyError> {
        self.count.fetch_add(1, Ordering::Relaxed);
        let u: Vec<f64> = u.iter().map(|v| v.clamp(0.0, 1.0)).collect();
        match self.problem.evaluate_unit(&u) {
            Ok(e) => {
                let m = merit(self.problem, &e, self.f0);
                Ok(if m.is_nan() { WORST } else { m })
            }
            // A singular design is as bad as it gets, not a reason to stop the search.
            Err(_) => Ok(WORST),
        }
    }
}

/// argmin's error as a user can read it: its own "potential bug" wording is for argmin's
/// developers, not for ours.
fn solver_error(solver: &str, e: ArgminAnyError) -> OptimiseError {
    let why = match e.downcast_ref::<ArgminError>() {
        Some(ArgminError::PotentialBug { .. }) | Some(ArgminError::ImpossibleError { .. }) => {
            "the search reached an inconsistent state".to_string()
        }
        Some(ArgminError::InvalidParameter { text })
        | Some(ArgminError::ConditionViolated { text }) => text.clone(),
        _ => e.to_string(),
    };
    OptimiseError::Solver(format!("{solver}: {why}"))
}

/// Termination from argmin's reason; `converged` is the criterion its `SolverConverged` means.
fn termination(reason: Option<&TerminationReason>, converged: Criterion) -> Termination {
    match reason {
        Some(TerminationReason::SolverConverged) => Termination::Converged {
            criterion: converged,
        },
        Some(TerminationReason::MaxItersReached) => Termination::IterationLimit,
        // No target cost, time limit or interrupt handler is set: any other reason means the
        // run stopped short of both its test and its limit.
        Some(other) => Termination::Stalled {
            reason: format!("argmin: {}", other.text()),
        },
        None => Termination::Stalled {
            reason: "argmin: no termination reason".into(),
        },
    }
}

fn finish<P: SmoothProblem>(
    problem: &P,
    u: &[f64],
    iterations: usize,
    count: &AtomicUsize,
    termination: Termination,
) -> Result<Outcome<P::Design>, OptimiseError> {
    let u: Vec<f64> = u.iter().map(|v| v.clamp(0.0, 1.0)).collect();
    let best = problem.evaluate_unit(&u)?;
    Ok(Outcome {
        history: vec![(
            iterations,
            problem.objective(&best),
            problem.violation(&best),
            f64::NAN,
        )],
        best,
        iterations,
        evaluations: count.load(Ordering::Relaxed) + 1,
        termination,
    })
}

/// The objective scale of the merit: |f| at the start.
fn scale<P: SmoothProblem>(problem: &P, start: &P::Design) -> f64 {
    problem.objective(start).abs().max(f64::MIN_POSITIVE)
}

/// argmin's Nelder–Mead, initial simplex of edge 0.2 in the unit cube.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NelderMead {
    /// Convergence tolerance; the simplex's merit standard deviation must fall below
    /// 10⁻² × this.
    pub tolerance: f64,
    /// Iteration limit, in the SLP's units: Nelder–Mead gets ten times as many.
    pub max_iterations: usize,
}

impl<P: SmoothProblem> Solver<P> for NelderMead {
    fn name(&self) -> &'static str {
        "nelder-mead"
    }

    fn minimise(
        &self,
        problem: &P,
        start: &P::Design,
        _: &mut dyn Progress,
    ) -> Result<Outcome<P::Design>, OptimiseError> {
        let u0 = problem.position(start);
        let f0 = scale(problem, start);
        let count = AtomicUsize::new(0);
        let mut simplex = vec![u0.clone()];
        for j in 0..u0.len() {
            let mut v = u0.clone();
            v[j] = if v[j] + 0.2 <= 1.0 {
                v[j] + 0.2
            } else {
                v[j] - 0.2
            };
            simplex.push(v);
        }
        let solver = ArgminNelderMead::new(simplex)
            .with_sd_tolerance(self.tolerance * 1e-2)
            .map_err(|e| solver_error(Solver::<P>::name(self), e))?;
        let merit = Merit {
            problem,
            f0,
            count: &count,
        };
        let res = Executor::new(merit, solver)
            .configure(|s| s.max_iters(self.max_iterations as u64 * 10))
            .run()
            .map_err(|e| solver_error(Solver::<P>::name(self), e))?;
        let state = res.state();
        let best = state.get_best_param().cloned().unwrap_or(u0);
        let iterations = state.get_iter() as usize;
        let termination = termination(state.get_termination_reason(), Criterion::SimplexSpread);
        finish(problem, &best, iterations, &count, termination)
    }
}

/// argmin's particle swarm over the unit cube, seeded for repeatable results.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleSwarm {
    /// Seed of the swarm's random numbers.
    pub seed: u64,
    /// Iterations (the swarm always runs them all).
    pub max_iterations: usize,
}

impl<P: SmoothProblem> Solver<P> for ParticleSwarm {
    fn name(&self) -> &'static str {
        "particle-swarm"
    }

    fn minimise(
        &self,
        problem: &P,
        start: &P::Design,
        _: &mut dyn Progress,
    ) -> Result<Outcome<P::Design>, OptimiseError> {
        let n = problem.dimension();
        let f0 = scale(problem, start);
        let count = AtomicUsize::new(0);
        let particles = (10 * n).clamp(12, 40);
        let solver: ArgminParticleSwarm<Vec<f64>, f64, _> =
            ArgminParticleSwarm::new((vec![0.0; n], vec![1.0; n]), particles)
                .with_rng_generator(Xoshiro256PlusPlus::seed_from_u64(self.seed));
        let merit = Merit {
            problem,
            f0,
            count: &count,
        };
        let res = Executor::new(merit, solver)
            .configure(|s| s.max_iters(self.max_iterations as u64))
            .run()
            .map_err(|e| solver_error(Solver::<P>::name(self), e))?;
        let state = res.state();
        let best = state
            .get_best_param()
            .map(|p| p.position.clone())
            .unwrap_or_else(|| problem.position(start));
        let iterations = state.get_iter() as usize;
        // argmin's swarm has no convergence test of its own; it says why it stopped.
        let termination = termination(state.get_termination_reason(), Criterion::SimplexSpread);
        finish(problem, &best, iterations, &count, termination)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn argmin_reasons_map_to_the_truth() {
        assert_eq!(
            termination(
                Some(&TerminationReason::SolverConverged),
                Criterion::SimplexSpread
            ),
            Termination::Converged {
                criterion: Criterion::SimplexSpread
            }
        );
        assert_eq!(
            termination(
                Some(&TerminationReason::MaxItersReached),
                Criterion::SimplexSpread
            ),
            Termination::IterationLimit
        );
        assert!(matches!(
            termination(None, Criterion::SimplexSpread),
            Termination::Stalled { .. }
        ));
    }

    #[test]
    fn argmin_potential_bug_text_never_reaches_the_user() {
        let e: ArgminAnyError = ArgminError::PotentialBug {
            text: "`NelderMead`: Reached unreachable point.".into(),
        }
        .into();
        let m = solver_error("nelder-mead", e).to_string();
        assert!(!m.contains("bug") && !m.contains("unreachable"), "{m}");
        assert!(m.contains("nelder-mead"), "{m}");
    }
}
