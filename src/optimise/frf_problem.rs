//! The pitch-plane FRF problem as a [`SmoothProblem`]: the [`Evaluator`]'s designs are its
//! [`Evaluation`]s, the objective points are the active band peaks (or the single RMS or
//! road-ride value), the constraint points are each response constraint's active peaks
//! (normalised by its limit), a band r.m.s. constraint's one value or a scalar constraint's;
//! the gradients are [`super::sensitivity::gradients`].
//!
//! Neighbours: values from [`super::evaluate`], gradients from [`super::sensitivity`]; the
//! solvers of [`super::sqp`] and [`super::derivative_free`] see only the trait.

use super::evaluate::{Evaluation, Evaluator};
use super::sensitivity::gradients;
use super::smooth::{Linearisation, SmoothProblem};
use super::OptimiseError;

impl SmoothProblem for Evaluator<'_> {
    type Design = Evaluation;

    fn dimension(&self) -> usize {
        self.space.dimension()
    }

    fn evaluate_unit(&self, u: &[f64]) -> Result<Evaluation, OptimiseError> {
        Ok(self.evaluate(&self.space.to_physical(u))?)
    }

    fn position(&self, design: &Evaluation) -> Vec<f64> {
        self.space.to_unit(&design.x)
    }

    fn objective(&self, design: &Evaluation) -> f64 {
        design.objective.value
    }

    fn constraints(&self, design: &Evaluation) -> Vec<f64> {
        design.constraints.iter().map(|c| c.normalised).collect()
    }

    fn linearise(&self, e: &Evaluation) -> Result<Linearisation, OptimiseError> {
        let g = gradients(self, e)?;
        // A smooth objective (RMS, road ride) has one linearisation for the value, not one
        // per quadrature point.
        let single = g.objective.len() == 1;
        let objective = e
            .objective
            .points
            .iter()
            .zip(g.objective)
            .map(|(p, grad)| (if single { e.objective.value } else { p.1 }, grad))
            .collect();
        let constraints = e
            .constraints
            .iter()
            .zip(g.constraints)
            .map(|(cv, gi)| {
                let values: Vec<f64> = match &cv.response {
                    // A band r.m.s. is one smooth value, linearised once (like the objective's).
                    Some(r) if gi.len() != r.points.len() => vec![cv.normalised],
                    Some(r) => {
                        let limit = cv.value / (cv.normalised + 1.0);
                        r.points.iter().map(|p| p.1 / limit - 1.0).collect()
                    }
                    None => vec![cv.normalised],
                };
                gi.into_iter()
                    .enumerate()
                    .map(|(k, grad)| (values.get(k).copied().unwrap_or(cv.normalised), grad))
                    .collect()
            })
            .collect();
        Ok(Linearisation {
            objective,
            constraints,
        })
    }
}
