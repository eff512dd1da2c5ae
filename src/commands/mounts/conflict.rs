//! Honest infeasibility: when no design meets every limit, the smallest set of limits that
//! cannot be met together, and each one's best value when the others of the set are held.
//! Run in the job's run stage, only for a run whose best design is infeasible.
//!
//! The set: subsets of the constraints by increasing size (up to [`MAX_CONFLICT`]), each
//! containing a limit the best design violates, each posed alone (the objective kept) and
//! searched with the study's adaptive multi-start ([`super::search::search`]) from the run's
//! warm starts; the first subset with no feasible design is the conflict. Every smaller
//! subset was met, so each member can be met once the others are let go.
//!
//! A member's best value with the others held: the least limit factor t ≥ 1 on that member
//! (a response limit) for which the set becomes feasible, found by bisection between 1 and
//! the member's value at the feasible optimum of the set without it, [`BISECTIONS`] halvings
//! — the value is an upper bound on the best, within (t_hi − 1)/2⁸ of the limit above it.

use crate::optimise::evaluate::Evaluator;
use crate::optimise::multistart::StartKind;
use crate::optimise::problem::{ConstraintKind, Problem};
use crate::optimise::DesignSpace;

use super::super::JobError;

/// Largest conflict set searched for.
pub const MAX_CONFLICT: usize = 3;

/// Halvings of the bisection for a member's best value.
pub const BISECTIONS: usize = 8;

/// The smallest set of limits that cannot be met together.
#[derive(Clone, Debug, PartialEq)]
pub struct Conflict {
    /// Constraint indices of the set, increasing.
    pub members: Vec<usize>,
    /// Each member's best value when the others of the set are held, in the constraint's
    /// units (`None` for a limit that is not a response's).
    pub best_values: Vec<Option<f64>>,
}

/// The conflict of `ev`'s problem, whose best design violates `violated`; `None` when no
/// subset of up to [`MAX_CONFLICT`] limits is infeasible (the search then says only which
/// limits the best design breaks).
pub fn conflict(
    ev: &Evaluator,
    violated: &[usize],
    warm: &[(StartKind, Vec<f64>)],
) -> Result<Option<Conflict>, JobError> {
    let n = ev.space.problem.constraints.len();
    for size in 1..=MAX_CONFLICT.min(n) {
        for set in subsets(n, size) {
            if !set.iter().any(|i| violated.contains(i)) {
                continue;
            }
            let posed = with_limits(ev.space.problem, &set, None);
            if feasible(ev, &posed, warm)?.is_none() {
                let best_values = set
                    .iter()
                    .map(|&m| best_value(ev, &set, m, warm))
                    .collect::<Result<_, _>>()?;
                return Ok(Some(Conflict {
                    members: set,
                    best_values,
                }));
            }
        }
    }
    Ok(None)
}

/// Every increasing `size`-subset of 0..n, in lexicographic order.
fn subsets(n: usize, size: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut set: Vec<usize> = (0..size).collect();
    loop {
        out.push(set.clone());
        let Some(k) = (0..size).rev().find(|&k| set[k] < n - size + k) else {
            return out;
        };
        set[k] += 1;
        for j in k + 1..size {
            set[j] = set[j - 1] + 1;
        }
    }
}

/// `problem` with only the constraints in `set`, member `scaled.0`'s limit times
/// `scaled.1` when given.
fn with_limits(problem: &Problem, set: &[usize], scaled: Option<(usize, f64)>) -> Problem {
    let mut posed = problem.clone();
    posed.constraints = set
        .iter()
        .map(|&i| {
            let mut c = problem.constraints[i].clone();
            if let (Some((m, t)), ConstraintKind::Response { limit, .. }) = (scaled, &mut c.kind) {
                if m == i {
                    *limit *= t;
                }
            }
            c
        })
        .collect();
    posed
}

/// The values of `posed`'s constraints at its feasible optimum, `None` when the search finds
/// no feasible design.
fn feasible(
    ev: &Evaluator,
    posed: &Problem,
    warm: &[(StartKind, Vec<f64>)],
) -> Result<Option<Vec<f64>>, JobError> {
    let ev2 = Evaluator::new(DesignSpace::new(ev.space.baseline, posed));
    let best = super::search::search(&ev2, warm.to_vec(), false)?
        .best_outcome
        .best;
    Ok(best
        .feasible()
        .then(|| best.constraints.iter().map(|c| c.value).collect()))
}

/// Member `m`'s best value with the others of `set` held (see the module's doc).
fn best_value(
    ev: &Evaluator,
    set: &[usize],
    m: usize,
    warm: &[(StartKind, Vec<f64>)],
) -> Result<Option<f64>, JobError> {
    let problem = ev.space.problem;
    let ConstraintKind::Response { limit, .. } = problem.constraints[m].kind else {
        return Ok(None);
    };
    let with_m = set.to_vec();
    let at = with_m.iter().position(|&i| i == m).unwrap_or(0);
    // The set without m is met (the conflict is the smallest): m's value there bounds its best.
    let Some(values) = feasible(
        ev,
        &with_limits(problem, &with_m, Some((m, f64::MAX))),
        warm,
    )?
    else {
        return Ok(None);
    };
    let (mut lo, mut hi) = (1.0, (values[at] / limit).max(1.0));
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        match feasible(ev, &with_limits(problem, &with_m, Some((m, mid))), warm)? {
            Some(v) => hi = (v[at] / limit).clamp(lo, mid),
            None => lo = mid,
        }
    }
    Ok(Some(hi * limit))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subsets_are_every_combination_in_order() {
        assert_eq!(subsets(3, 2), vec![vec![0, 1], vec![0, 2], vec![1, 2]]);
        assert_eq!(subsets(2, 1), vec![vec![0], vec![1]]);
        assert_eq!(subsets(2, 2), vec![vec![0, 1]]);
    }
}
