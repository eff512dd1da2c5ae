//! Sweeps over the design space, in parallel with rayon (each point independent, results in
//! input order, so any thread count gives the same numbers): the thesis's grid search over
//! listed values and carpets over two variables (fronts: [`super::front`]).
//!
//! Neighbours: designs from [`super::design`], values from [`super::evaluate`]; the grid is
//! one of the [`Solver`]s.

use rayon::prelude::*;

use super::evaluate::{Evaluation, Evaluator, MeasureValue};
use super::problem::Measure;
use super::solver::{Criterion, Outcome, Progress, Solver, Termination};
use super::OptimiseError;

/// Every combination of the listed values, in row-major order (last variable fastest).
pub fn combinations(lists: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut out = vec![Vec::new()];
    for list in lists {
        out = out
            .into_iter()
            .flat_map(|prefix| {
                list.iter().map(move |&v| {
                    let mut p = prefix.clone();
                    p.push(v);
                    p
                })
            })
            .collect();
    }
    out
}

/// Evaluate many designs in parallel; a design whose dynamic stiffness is singular is an error.
pub fn evaluate_all(
    ev: &Evaluator,
    designs: &[Vec<f64>],
) -> Result<Vec<Evaluation>, OptimiseError> {
    designs
        .par_iter()
        .map(|x| ev.evaluate(x).map_err(OptimiseError::from))
        .collect()
}

/// The best design of a list: least objective among the feasible, else least violation.
pub fn best_of(evals: &[Evaluation]) -> Option<&Evaluation> {
    let feasible = evals
        .iter()
        .filter(|e| e.feasible())
        .min_by(|a, b| a.objective.value.total_cmp(&b.objective.value));
    feasible.or_else(|| {
        evals
            .iter()
            .min_by(|a, b| a.violation().total_cmp(&b.violation()))
    })
}

/// Grid search over each variable's `values` (the thesis's procedure), its bounds where it
/// lists none; converged once every combination is evaluated.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Grid;

impl<'a> Solver<Evaluator<'a>> for Grid {
    fn name(&self) -> &'static str {
        "grid"
    }

    fn minimise(
        &self,
        ev: &Evaluator<'a>,
        _: &Evaluation,
        _: &mut dyn Progress,
    ) -> Result<Outcome, OptimiseError> {
        grid(ev)
    }
}

/// Grid search over each variable's `values` (the thesis's procedure).
pub fn grid(ev: &Evaluator) -> Result<Outcome, OptimiseError> {
    let lists: Vec<Vec<f64>> = ev
        .space
        .problem
        .variables
        .iter()
        .map(|v| v.values.clone().unwrap_or_else(|| vec![v.lower, v.upper]))
        .collect();
    let designs = combinations(&lists);
    let evals = evaluate_all(ev, &designs)?;
    let best = best_of(&evals)
        .cloned()
        .ok_or(OptimiseError::Solver("empty grid".into()))?;
    Ok(Outcome {
        history: vec![(1, best.objective.value, best.violation(), f64::NAN)],
        best,
        iterations: 1,
        evaluations: evals.len(),
        termination: Termination::Converged {
            criterion: Criterion::Exhaustive,
        },
    })
}

/// `resolution` evenly spaced unit-cube values 0..=1.
pub fn unit_steps(resolution: usize) -> Vec<f64> {
    (0..resolution)
        .map(|i| i as f64 / (resolution - 1) as f64)
        .collect()
}

/// A carpet: the objective, the constraints and the `shows` measures over variables `x` × `y`,
/// the others held at `at`; row-major (y outer, x fastest), each design in parallel.
pub fn carpet(
    ev: &Evaluator,
    at: &[f64],
    (x, y): (usize, usize),
    resolution: usize,
    shows: &[Measure],
) -> Result<Vec<(Evaluation, Vec<MeasureValue>)>, OptimiseError> {
    let base = ev.space.to_unit(at);
    let steps = unit_steps(resolution);
    let designs: Vec<Vec<f64>> = steps
        .iter()
        .flat_map(|&uy| {
            let base = base.clone();
            steps.iter().map(move |&ux| {
                let mut u = base.clone();
                u[x] = ux;
                u[y] = uy;
                u
            })
        })
        .map(|u| ev.space.to_physical(&u))
        .collect();
    designs
        .par_iter()
        .map(|d| ev.evaluate_with(d, shows).map_err(OptimiseError::from))
        .collect()
}
