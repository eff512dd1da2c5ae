//! Sweeps over the design space, in parallel with rayon (each point independent, results in
//! input order, so any thread count gives the same numbers): the thesis's grid search over
//! listed values, carpets over two variables, and the comfort/safety Pareto front.
//!
//! Neighbours: designs from [`super::design`], values from [`super::evaluate`]; the grid is
//! one of the [`Solver`]s.

use rayon::prelude::*;

use super::evaluate::{Evaluation, Evaluator};
use super::problem::Pareto;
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

/// A carpet: the objective and constraints over variables `x` × `y`, the others held at `at`.
pub fn carpet(
    ev: &Evaluator,
    at: &[f64],
    x: usize,
    y: usize,
    resolution: usize,
) -> Result<Vec<Evaluation>, OptimiseError> {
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
    evaluate_all(ev, &designs)
}

/// One design on the comfort/safety plane.
#[derive(Clone, Debug, PartialEq)]
pub struct TradeOff {
    /// Physical variable values.
    pub x: Vec<f64>,
    /// Comfort measure (lower is better).
    pub comfort: f64,
    /// Safety measure (lower is better).
    pub safety: f64,
    /// Whether the design meets the constraints.
    pub feasible: bool,
}

/// Sample the design space (`points` per variable, fewer in higher dimensions to stay near
/// 4000 designs) and keep the non-dominated feasible designs, sorted by comfort.
pub fn pareto_front(
    ev: &Evaluator,
    pareto: &Pareto,
    extra: &[Vec<f64>],
) -> Result<(Vec<TradeOff>, Vec<TradeOff>), OptimiseError> {
    let n = ev.space.dimension();
    let per = ((4000f64).powf(1.0 / n as f64).floor() as usize).clamp(2, pareto.points);
    let steps = unit_steps(per);
    let mut designs: Vec<Vec<f64>> = combinations(&vec![steps; n])
        .iter()
        .map(|u| ev.space.to_physical(u))
        .collect();
    designs.extend(extra.iter().cloned());
    let all: Vec<TradeOff> = designs
        .par_iter()
        .map(|x| {
            // One assembly and one set of scans for the constraints and both measures.
            let measures = [pareto.comfort.clone(), pareto.safety.clone()];
            let (e, m) = ev.evaluate_with(x, &measures)?;
            Ok(TradeOff {
                x: x.clone(),
                comfort: m[0].value,
                safety: m[1].value,
                feasible: e.feasible(),
            })
        })
        .collect::<Result<_, crate::analysis::frf::SingularAt>>()?;
    let mut front: Vec<TradeOff> = all
        .iter()
        .filter(|a| a.feasible)
        .filter(|a| {
            !all.iter().any(|b| {
                b.feasible
                    && b.comfort <= a.comfort
                    && b.safety <= a.safety
                    && (b.comfort < a.comfort || b.safety < a.safety)
            })
        })
        .cloned()
        .collect();
    front.sort_by(|a, b| a.comfort.total_cmp(&b.comfort));
    front.dedup_by(|a, b| a.comfort == b.comfort && a.safety == b.safety);
    Ok((front, all))
}

/// The knee of a front: the point farthest from the straight line joining its two extremes,
/// each objective scaled to [0, 1] over the front.
pub fn knee(front: &[TradeOff]) -> Option<&TradeOff> {
    let (first, last) = (front.first()?, front.last()?);
    let (c0, c1) = (first.comfort, last.comfort);
    let (s0, s1) = (last.safety, first.safety);
    let span_c = (c1 - c0).max(f64::MIN_POSITIVE);
    let span_s = (s1 - s0).max(f64::MIN_POSITIVE);
    // In scaled coordinates the extremes are (0, 1) and (1, 0): distance ∝ 1 − c − s.
    front.iter().max_by(|a, b| {
        let da = 1.0 - (a.comfort - c0) / span_c - (a.safety - s0) / span_s;
        let db = 1.0 - (b.comfort - c0) / span_c - (b.safety - s0) / span_s;
        da.total_cmp(&db)
    })
}
