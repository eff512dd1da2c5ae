//! The carpets of `optimise mounts` (`[[carpet]]`): a measure (the objective unless `of` names
//! another) and every constraint over two variables, the others held at the reported optimum,
//! evaluated in parallel (results in grid order, so any thread count gives the same numbers).
//!
//! Neighbours: `optimise::sweep::carpet` evaluates; called by [`super::run`]; drawn by
//! [`super::plots`] with `report::carpet`.

use crate::optimise::evaluate::Evaluation;
use crate::optimise::evaluate::Evaluator;
use crate::optimise::problem::Carpet;
use crate::optimise::sweep;

use super::super::JobError;

/// One carpet's values.
#[derive(Clone, Debug)]
pub struct CarpetRun {
    /// Which variables, how fine, which measure.
    pub spec: Carpet,
    /// Every design of the carpet, row-major (y outer, x fastest).
    pub evaluations: Vec<Evaluation>,
    /// The value drawn at each design (the objective, or the `of` measure).
    pub shown: Vec<f64>,
    /// The reported optimum's physical values (where the other variables are held).
    pub held_at: Vec<f64>,
    /// The optimum in the carpet's unit coordinates.
    pub optimum_unit: (f64, f64),
    /// The as-built design in the carpet's unit coordinates (clamped onto the carpet).
    pub as_built_unit: (f64, f64),
}

/// Evaluate carpet `c` around `best`.
pub fn carpet(
    ev: &Evaluator,
    c: &Carpet,
    best: &Evaluation,
    as_built: &Evaluation,
) -> Result<CarpetRun, JobError> {
    let shows: Vec<_> = c.shows.iter().cloned().collect();
    let values = sweep::carpet(ev, &best.x, (c.x, c.y), c.resolution, &shows)?;
    let shown = values
        .iter()
        .map(|(e, m)| m.first().map_or(e.objective.value, |v| v.value))
        .collect();
    let ub = ev.space.to_unit(&best.x);
    let ua = ev.space.to_unit(&as_built.x);
    Ok(CarpetRun {
        spec: c.clone(),
        evaluations: values.into_iter().map(|(e, _)| e).collect(),
        shown,
        held_at: best.x.clone(),
        optimum_unit: (ub[c.x], ub[c.y]),
        as_built_unit: (ua[c.x].clamp(0.0, 1.0), ua[c.y].clamp(0.0, 1.0)),
    })
}
