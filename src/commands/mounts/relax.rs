//! The binding limits of an optimum relaxed 10 % and re-solved (one SLP run from the optimum
//! each, in parallel), for the verdict ([`super::verdict`]); run in the job's run stage.

use rayon::prelude::*;

use crate::optimise::evaluate::{Evaluation, Evaluator};
use crate::optimise::kkt::Kkt;
use crate::optimise::problem::{ConstraintKind, LimitBasis, Problem};
use crate::optimise::solver::{NoProgress, Solver};
use crate::optimise::sqp::Slp;
use crate::optimise::DesignSpace;

use super::super::JobError;

/// How much a binding limit is relaxed to see what it buys.
pub const RELAXATION: f64 = 0.10;

/// A constraint's limit relaxed by [`RELAXATION`] and the problem re-solved from the optimum.
#[derive(Clone, Debug, PartialEq)]
pub struct Relaxed {
    /// Index of the constraint.
    pub constraint: usize,
    /// The relaxed limit, in the constraint's units.
    pub limit: f64,
    /// The re-solved objective (`None` when no feasible design was found).
    pub objective: Option<f64>,
}

/// True when the study poses its problem against the as-built car.
pub fn wanted(problem: &Problem) -> bool {
    problem.constraints.iter().any(|c| {
        matches!(
            c.kind,
            ConstraintKind::Response {
                basis: LimitBasis::RelativeToAsBuilt { .. },
                ..
            }
        )
    })
}

/// A response constraint binds when it is within 10⁻⁶ of its limit with a positive multiplier.
pub fn binding(best: &Evaluation, kkt: Option<&Kkt>, i: usize) -> bool {
    best.constraints[i].normalised > -1e-6 && kkt.is_some_and(|k| k.constraint_multipliers[i] > 0.0)
}

/// Re-solve with each binding response limit relaxed by 10 %, one at a time, from `best`;
/// the re-solves are independent, so they run in parallel (results in constraint order, the
/// first error in that order reported: the same on any thread count).
pub fn relaxations(
    ev: &Evaluator,
    best: &Evaluation,
    kkt: Option<&Kkt>,
) -> Result<Vec<Relaxed>, JobError> {
    let problem = ev.space.problem;
    let binding: Vec<usize> = (0..problem.constraints.len())
        .filter(|&i| binding(best, kkt, i))
        .collect();
    let solved: Vec<Result<Option<Relaxed>, JobError>> = binding
        .par_iter()
        .map(|&i| relaxation(ev, best, i))
        .collect();
    solved.into_iter().filter_map(Result::transpose).collect()
}

/// Constraint `i`'s limit relaxed by [`RELAXATION`] and the problem re-solved from `best`;
/// `None` when it is not a response constraint.
fn relaxation(ev: &Evaluator, best: &Evaluation, i: usize) -> Result<Option<Relaxed>, JobError> {
    let problem = ev.space.problem;
    let mut relaxed = problem.clone();
    let ConstraintKind::Response { limit, .. } = &mut relaxed.constraints[i].kind else {
        return Ok(None);
    };
    *limit *= 1.0 + RELAXATION;
    let new_limit = *limit;
    let ev2 = Evaluator::new(DesignSpace::new(ev.space.baseline, &relaxed));
    let slp = Slp {
        tolerance: problem.method.tolerance,
        max_iterations: problem.method.max_iterations,
    };
    let start = ev2.evaluate(&best.x)?;
    let outcome = slp.minimise(&ev2, &start, &mut NoProgress)?;
    let found = &outcome.best;
    Ok(Some(Relaxed {
        constraint: i,
        limit: new_limit,
        objective: found
            .feasible()
            .then(|| found.objective.value.min(best.objective.value)),
    }))
}
