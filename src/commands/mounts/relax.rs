//! The binding limits of an optimum relaxed 10 % and re-solved, for the verdict
//! ([`super::verdict`]); run in the job's run stage. Each re-solve is the study's adaptive
//! multi-start ([`super::search::search`]) started from the optimum and the main multi-start's
//! distinct end points (then space-filling starts while its best basin lacks a quorum): the
//! optimum is feasible for the looser problem and is one of the starts, so a looser limit
//! can never report a worse objective than the tighter one.

use rayon::prelude::*;

use crate::optimise::evaluate::{Evaluation, Evaluator};
use crate::optimise::kkt::Kkt;
use crate::optimise::multistart::StartKind;
use crate::optimise::problem::{ConstraintKind, Problem};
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

/// True when the study has a response limit (relative to the as-built car or absolute):
/// then the verdict is written and its binding limits are relaxed.
pub fn wanted(problem: &Problem) -> bool {
    problem
        .constraints
        .iter()
        .any(|c| matches!(c.kind, ConstraintKind::Response { .. }))
}

/// A constraint is worth relaxing when it is active ([`super::limit_state::state_of`]: at its
/// limit, not beyond it) with a positive multiplier.
pub fn binding(best: &Evaluation, kkt: Option<&Kkt>, i: usize) -> bool {
    let m = kkt.map(|k| k.constraint_multipliers[i]);
    matches!(
        super::limit_state::state_of(&best.constraints[i], m),
        super::limit_state::LimitState::Active(Some(m)) if m > 0.0
    )
}

/// Re-solve with each binding response limit relaxed by 10 %, one at a time, from `warm`
/// (the optimum first, unit cube); the re-solves are independent, so they run in parallel
/// (results in constraint order, the first error in that order reported: the same on any
/// thread count).
pub fn relaxations(
    ev: &Evaluator,
    best: &Evaluation,
    kkt: Option<&Kkt>,
    warm: &[(StartKind, Vec<f64>)],
) -> Result<Vec<Relaxed>, JobError> {
    let problem = ev.space.problem;
    let binding: Vec<usize> = (0..problem.constraints.len())
        .filter(|&i| binding(best, kkt, i))
        .collect();
    let solved: Vec<Result<Option<Relaxed>, JobError>> = binding
        .par_iter()
        .map(|&i| relaxation(ev, warm, i))
        .collect();
    solved.into_iter().filter_map(Result::transpose).collect()
}

/// Constraint `i`'s limit relaxed by [`RELAXATION`] and the problem re-solved from `warm`;
/// `None` when it is not a response constraint.
fn relaxation(
    ev: &Evaluator,
    warm: &[(StartKind, Vec<f64>)],
    i: usize,
) -> Result<Option<Relaxed>, JobError> {
    let problem = ev.space.problem;
    let mut relaxed = problem.clone();
    let ConstraintKind::Response { limit, .. } = &mut relaxed.constraints[i].kind else {
        return Ok(None);
    };
    *limit *= 1.0 + RELAXATION;
    let new_limit = *limit;
    let ev2 = Evaluator::new(DesignSpace::new(ev.space.baseline, &relaxed));
    let found = super::search::search(&ev2, warm.to_vec(), false)?
        .best_outcome
        .best;
    Ok(Some(Relaxed {
        constraint: i,
        limit: new_limit,
        objective: found.feasible().then_some(found.objective.value),
    }))
}
