//! The carpets of `optimise mounts` (`[[carpet]]`): a measure (the objective unless `of` names
//! another) and every constraint over two variables, the others held at the reported optimum,
//! evaluated in parallel (results in grid order, so any thread count gives the same numbers);
//! carpets over the same two variables share their evaluations.
//!
//! Neighbours: `optimise::sweep::carpet` evaluates; called by [`super::run`]; drawn by
//! [`super::plots`] with `report::carpet`.

use crate::optimise::evaluate::Evaluation;
use crate::optimise::evaluate::Evaluator;
use crate::optimise::problem::{Carpet, Measure};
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

/// Evaluate every carpet of `specs` around `best`, in the study's order. Carpets over the
/// same two variables at the same resolution (the same designs, only the measure drawn
/// differs) share one evaluation per design, made with every measure they draw: the values
/// are those each carpet would get alone (a measure's value does not depend on what else
/// the design is evaluated with), at half the cost for two.
pub fn carpets(
    ev: &Evaluator,
    specs: &[Carpet],
    best: &Evaluation,
    as_built: &Evaluation,
) -> Result<Vec<CarpetRun>, JobError> {
    let mut runs: Vec<Option<CarpetRun>> = vec![None; specs.len()];
    for (i, c) in specs.iter().enumerate() {
        if runs[i].is_some() {
            continue;
        }
        let group: Vec<usize> = (i..specs.len())
            .filter(|&j| {
                let d = &specs[j];
                (d.x, d.y, d.resolution) == (c.x, c.y, c.resolution)
            })
            .collect();
        let mut shows: Vec<Measure> = Vec::new();
        for m in group.iter().filter_map(|&j| specs[j].shows.as_ref()) {
            if !shows.contains(m) {
                shows.push(m.clone());
            }
        }
        let values = sweep::carpet(ev, &best.x, (c.x, c.y), c.resolution, &shows)?;
        for &j in &group {
            let at = specs[j]
                .shows
                .as_ref()
                .and_then(|m| shows.iter().position(|s| s == m));
            let shown = values
                .iter()
                .map(|(e, m)| at.map_or(e.objective.value, |k| m[k].value))
                .collect();
            let evaluations = values.iter().map(|(e, _)| e.clone()).collect();
            runs[j] = Some(carpet_run(
                ev,
                &specs[j],
                evaluations,
                shown,
                best,
                as_built,
            ));
        }
    }
    Ok(runs.into_iter().flatten().collect())
}

/// A carpet's run from its evaluated designs and the value drawn at each.
fn carpet_run(
    ev: &Evaluator,
    c: &Carpet,
    evaluations: Vec<Evaluation>,
    shown: Vec<f64>,
    best: &Evaluation,
    as_built: &Evaluation,
) -> CarpetRun {
    let ub = ev.space.to_unit(&best.x);
    let ua = ev.space.to_unit(&as_built.x);
    CarpetRun {
        spec: c.clone(),
        evaluations,
        shown,
        held_at: best.x.clone(),
        optimum_unit: (ub[c.x], ub[c.y]),
        as_built_unit: (ua[c.x].clamp(0.0, 1.0), ua[c.y].clamp(0.0, 1.0)),
    }
}
