//! The carpets of `optimise mounts` (`[[carpet]]`): a measure (the objective unless `of` names
//! another) and every constraint over two variables, the others held at the reported optimum
//! (a slice) or re-optimised at every cell (`mode = "reoptimise"`), in parallel (results in
//! grid order, so any thread count gives the same numbers); carpets over the same two
//! variables in the same mode share their designs.
//!
//! Neighbours: `optimise::sweep::carpet` evaluates a slice, `optimise::reoptimised_carpet`
//! solves the cells; called by [`super::run`]; drawn by [`super::views`] with
//! `report::carpet`.

use rayon::prelude::*;

use crate::optimise::evaluate::{Evaluation, Evaluator, MeasureValue};
use crate::optimise::problem::{Carpet, CarpetMode, Measure};
use crate::optimise::reoptimised_carpet::reoptimised_carpet;
use crate::optimise::sqp::Slp;
use crate::optimise::{sweep, OptimiseError, Termination};

use super::super::JobError;

/// How one re-optimised cell's SLP ended.
#[derive(Clone, Debug, PartialEq)]
pub struct CellSolve {
    /// Why it stopped.
    pub termination: Termination,
    /// SLP iterations.
    pub iterations: usize,
    /// Designs evaluated for the cell.
    pub evaluations: usize,
}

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
    /// Each cell's SLP, row-major, where the cells were re-optimised (empty for a slice).
    pub solves: Vec<CellSolve>,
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
                (d.x, d.y, d.resolution, d.mode) == (c.x, c.y, c.resolution, c.mode)
            })
            .collect();
        let mut shows: Vec<Measure> = Vec::new();
        for m in group.iter().filter_map(|&j| specs[j].shows.as_ref()) {
            if !shows.contains(m) {
                shows.push(m.clone());
            }
        }
        let (values, solves) = match c.mode {
            CarpetMode::Slice => (
                sweep::carpet(ev, &best.x, (c.x, c.y), c.resolution, &shows)?,
                Vec::new(),
            ),
            CarpetMode::Reoptimise => reoptimised(ev, c, best, &shows)?,
        };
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
            let mut run = carpet_run(ev, &specs[j], evaluations, shown, best, as_built);
            run.solves = solves.clone();
            runs[j] = Some(run);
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
        solves: Vec::new(),
    }
}

/// A design and the `shows` measures at it.
type Measured = (Evaluation, Vec<MeasureValue>);

/// Trust-radius tolerance of a re-optimised cell's SLP (unit-cube units), when the study's
/// is finer: a carpet is read to a contour band, not to the optimum's digits.
pub const CELL_TOLERANCE: f64 = 1e-3;

/// Most SLP iterations of a re-optimised cell, when the study allows more: a cell starts at
/// its neighbour's optimum, a step of 1/(resolution − 1) away.
pub const CELL_MAX_ITERATIONS: usize = 12;

/// Carpet `c`'s cells re-optimised around `best` by the main job's SLP (its tolerance no
/// finer than [`CELL_TOLERANCE`], at most [`CELL_MAX_ITERATIONS`] iterations), each cell's
/// design then measured with `shows`.
fn reoptimised(
    ev: &Evaluator,
    c: &Carpet,
    best: &Evaluation,
    shows: &[Measure],
) -> Result<(Vec<Measured>, Vec<CellSolve>), JobError> {
    let method = &ev.space.problem.method;
    let slp = Slp {
        tolerance: method.tolerance.max(CELL_TOLERANCE),
        max_iterations: method.max_iterations.min(CELL_MAX_ITERATIONS),
    };
    let cells = reoptimised_carpet(ev, best, (c.x, c.y), c.resolution, slp)?;
    let solves = cells
        .iter()
        .map(|cell| CellSolve {
            termination: cell.termination.clone(),
            iterations: cell.iterations,
            evaluations: cell.evaluations,
        })
        .collect();
    let values = if shows.is_empty() {
        cells
            .into_iter()
            .map(|cell| (cell.design, Vec::new()))
            .collect()
    } else {
        cells
            .par_iter()
            .map(|cell| {
                ev.evaluate_with(&cell.design.x, shows)
                    .map_err(OptimiseError::from)
            })
            .collect::<Result<_, _>>()?
    };
    Ok((values, solves))
}
