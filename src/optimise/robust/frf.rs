//! The pitch-plane FRF problem as an [`UncertainProblem`]: at a parameter sample θ the
//! baseline network's spring rates and the design case's rates are multiplied by their
//! factors ([`ParameterTarget::Stiffness`], [`ParameterTarget::Damping`]) and a scattered
//! design variable's bounds are multiplied by its factor ([`ParameterTarget::Variable`]):
//! the same unit-cube point u then maps onto θ_j·x_j, and the [`Evaluator`] of that perturbed
//! design space gives values and u-gradients directly (no chain rule through θ).
//!
//! Neighbours: [`super::Robust`] formulates it; [`Evaluator`] and its [`SmoothProblem`]
//! implementation ([`crate::optimise::frf_problem`]) evaluate it.

use crate::model::{DampingCase, Network};
use crate::optimise::design::{Baseline, DesignSpace};
use crate::optimise::evaluate::{Evaluation, Evaluator};
use crate::optimise::problem::Problem;
use crate::optimise::smooth::{Linearisation, SmoothProblem};
use crate::optimise::OptimiseError;

use super::settings::ParameterTarget;
use super::UncertainProblem;

/// One (u, θ) evaluation of the pitch-plane problem.
#[derive(Clone, Debug, PartialEq)]
pub struct FrfScenario {
    /// θ, one factor per parameter.
    pub theta: Vec<f64>,
    /// The design at θ (its `x` is the perturbed physical design).
    pub evaluation: Evaluation,
}

/// The pitch-plane problem of `space` with factors on the model quantities of `targets`.
#[derive(Clone, Debug)]
pub struct UncertainFrf<'a> {
    /// The nominal design space.
    pub space: DesignSpace<'a>,
    /// What each θ_j multiplies.
    pub targets: Vec<ParameterTarget>,
}

impl UncertainFrf<'_> {
    /// The baseline network, cases and problem with the factors `theta` applied.
    pub fn perturbed(
        &self,
        theta: &[f64],
    ) -> Result<(Network, Vec<DampingCase>, Problem), OptimiseError> {
        let base = self.space.baseline;
        let mut network = base.network.clone();
        let mut cases = base.cases.to_vec();
        let mut problem = self.space.problem.clone();
        let design_case = problem.objective.case;
        for (target, &f) in self.targets.iter().zip(theta) {
            if !(f.is_finite() && f > 0.0) {
                return Err(OptimiseError::Solver(format!(
                    "a parameter sample drew the factor {f}: a scattered quantity must stay positive"
                )));
            }
            match target {
                ParameterTarget::Stiffness(cs) => {
                    for &c in cs {
                        network.connectors[c].stiffness *= f;
                    }
                }
                ParameterTarget::Damping(cs) => {
                    for &c in cs {
                        let r = &mut cases[design_case].rates[c];
                        r.rate *= f;
                        if let Some(low) = &mut r.below {
                            low.rate *= f;
                        }
                    }
                }
                ParameterTarget::Variable(j) => {
                    let v = &mut problem.variables[*j];
                    v.lower *= f;
                    v.upper *= f;
                }
            }
        }
        Ok((network, cases, problem))
    }

    /// Run `job` on the evaluator of the design space perturbed by `theta`.
    pub fn with_evaluator<R>(
        &self,
        theta: &[f64],
        job: impl FnOnce(&Evaluator) -> Result<R, OptimiseError>,
    ) -> Result<R, OptimiseError> {
        let (network, cases, problem) = self.perturbed(theta)?;
        let baseline = Baseline {
            network: &network,
            cases: &cases,
            ..self.space.baseline
        };
        let ev = Evaluator::new(DesignSpace::new(baseline, &problem));
        job(&ev)
    }
}

impl UncertainProblem for UncertainFrf<'_> {
    type Design = FrfScenario;

    fn dimension(&self) -> usize {
        self.space.dimension()
    }

    fn evaluate(&self, u: &[f64], theta: &[f64]) -> Result<FrfScenario, OptimiseError> {
        let evaluation = self.with_evaluator(theta, |ev| ev.evaluate_unit(u))?;
        Ok(FrfScenario {
            theta: theta.to_vec(),
            evaluation,
        })
    }

    fn objective(&self, d: &FrfScenario) -> f64 {
        d.evaluation.objective.value
    }

    fn constraints(&self, d: &FrfScenario) -> Vec<f64> {
        d.evaluation
            .constraints
            .iter()
            .map(|c| c.normalised)
            .collect()
    }

    fn linearise(&self, d: &FrfScenario) -> Result<Linearisation, OptimiseError> {
        self.with_evaluator(&d.theta, |ev| ev.linearise(&d.evaluation))
    }
}
