//! The robust optimum from many starts. A worst-case design costs its 2ⁿ corners plus the
//! inner search (≈ 3 n more evaluations per function), so the global part runs on the
//! corners alone ([`Robust::corners_only`]): a multi-start SLP from every start (the
//! screening), then the SLP on the full formulation — corners plus inner search — from each
//! distinct end point of the screening (the polish), the best of which is the robust optimum.
//! The screening's values are lower bounds of the full worst case (the inner search only
//! adds scenarios), equal to it where the functions are monotone in θ; only the polish's
//! designs, all evaluated on the full formulation, compete for the optimum. This is the
//! scenario-relaxation idea of semi-infinite programming (Blankenship & Falk 1976: solve on
//! a finite scenario set, then add the inner maximiser's points), done once. A mean + k·σ
//! formulation has no inner search: one multi-start, no polish.
//!
//! Everything runs from fixed starts into fixed slots: the same answer on any thread count.
//!
//! Neighbours: [`super::Robust`], [`crate::optimise::multistart`], [`crate::optimise::sqp`].

use crate::optimise::multistart::{multistart, MultiStart, StartKind, BASIN_TOLERANCE};
use crate::optimise::solver::{Outcome, Solver};
use crate::optimise::OptimiseError;

use super::{Robust, RobustDesign, UncertainProblem};

/// A robust optimisation's screening and polish.
#[derive(Clone, Debug)]
pub struct RobustSearch<D> {
    /// The multi-start from every start: on the corners alone for a worst case, on the
    /// formulation itself for mean + k·σ.
    pub screening: MultiStart<RobustDesign<D>>,
    /// The full worst case from the screening's distinct end points (`None` for mean + k·σ).
    pub polish: Option<MultiStart<RobustDesign<D>>>,
}

impl<D> RobustSearch<D> {
    /// The run whose best is the robust optimum.
    pub fn final_runs(&self) -> &MultiStart<RobustDesign<D>> {
        self.polish.as_ref().unwrap_or(&self.screening)
    }

    /// The robust optimum's solver outcome.
    pub fn best_outcome(&self) -> &Outcome<RobustDesign<D>> {
        &self.final_runs().best_outcome
    }

    /// The robust optimum.
    pub fn best(&self) -> &RobustDesign<D> {
        &self.best_outcome().best
    }

    /// Robust designs evaluated, screening and polish together.
    pub fn evaluations(&self) -> usize {
        self.screening.evaluations() + self.polish.as_ref().map_or(0, |p| p.evaluations())
    }
}

/// The screening's end points that differ from every earlier one by more than
/// [`BASIN_TOLERANCE`] in some unit-cube coordinate, with the kind of their start, in the
/// screening's order.
pub fn distinct_end_points<D>(
    screening: &MultiStart<RobustDesign<D>>,
) -> Vec<(StartKind, Vec<f64>)> {
    let mut out: Vec<(StartKind, Vec<f64>)> = Vec::new();
    for run in &screening.runs {
        let Ok(o) = &run.outcome else { continue };
        let u = &o.best.u;
        let seen = out.iter().any(|(_, v)| {
            v.iter()
                .zip(u)
                .all(|(a, b)| (a - b).abs() <= BASIN_TOLERANCE)
        });
        if !seen {
            out.push((run.kind.clone(), u.clone()));
        }
    }
    out
}

/// The robust optimum of `robust` by `solver` from `starts` (unit cube): see the module's doc.
pub fn robust_optimum<'p, P, S>(
    robust: &Robust<'p, P>,
    solver: &S,
    starts: Vec<(StartKind, Vec<f64>)>,
) -> Result<RobustSearch<P::Design>, OptimiseError>
where
    P: UncertainProblem,
    S: Solver<Robust<'p, P>> + Sync,
{
    if !robust.has_inner_search() {
        return Ok(RobustSearch {
            screening: multistart(robust, solver, starts)?,
            polish: None,
        });
    }
    let corners = robust.corners_only();
    let screening = multistart(&corners, solver, starts)?;
    let polish = multistart(robust, solver, distinct_end_points(&screening))?;
    Ok(RobustSearch {
        screening,
        polish: Some(polish),
    })
}
