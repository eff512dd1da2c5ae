//! The pitch-plane FRF problem as an [`UncertainProblem`]: at a parameter sample θ the
//! baseline network's spring rates and the design case's rates are multiplied by their
//! factors ([`ParameterTarget::Stiffness`], [`ParameterTarget::Damping`]) and a scattered
//! design variable's bounds are multiplied by its factor ([`ParameterTarget::Variable`]):
//! the same unit-cube point u then maps onto θ_j·x_j, and the [`Evaluator`] of that perturbed
//! design space gives values and u-gradients directly (no chain rule through θ). A batch of
//! samples ([`UncertainProblem::evaluate_batch`], the Monte Carlo check's) perturbs one copy
//! of the baseline in place, sample after sample, instead of cloning it per sample.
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

/// A copy of the baseline network, cases and problem that the factors of one sample after
/// another are applied to in place.
pub type Perturbed = (Network, Vec<DampingCase>, Problem);

impl UncertainFrf<'_> {
    /// The baseline network, cases and problem with the factors `theta` applied.
    pub fn perturbed(&self, theta: &[f64]) -> Result<Perturbed, OptimiseError> {
        let base = self.space.baseline;
        let mut p = (
            base.network.clone(),
            base.cases.to_vec(),
            self.space.problem.clone(),
        );
        self.apply(&mut p, theta)?;
        Ok(p)
    }

    /// Apply the factors `theta` to `p`, a copy of the baseline perturbed by any earlier
    /// sample: every quantity a factor touches is first reset to its nominal value and then
    /// multiplied, the same arithmetic as on a fresh copy.
    pub fn apply(&self, p: &mut Perturbed, theta: &[f64]) -> Result<(), OptimiseError> {
        if let Some(f) = theta.iter().find(|f| !(f.is_finite() && **f > 0.0)) {
            return Err(OptimiseError::Solver(format!(
                "a parameter sample drew the factor {f}: a scattered quantity must stay positive"
            )));
        }
        let base = self.space.baseline;
        let (network, cases, problem) = p;
        let design_case = problem.objective.case;
        for target in &self.targets {
            match target {
                ParameterTarget::Stiffness(cs) => {
                    for &c in cs {
                        network.connectors[c].stiffness = base.network.connectors[c].stiffness;
                    }
                }
                ParameterTarget::Damping(cs) => {
                    for &c in cs {
                        cases[design_case].rates[c] = base.cases[design_case].rates[c];
                    }
                }
                ParameterTarget::Variable(j) => {
                    let nominal = &self.space.problem.variables[*j];
                    let v = &mut problem.variables[*j];
                    v.lower = nominal.lower;
                    v.upper = nominal.upper;
                }
            }
        }
        for (target, &f) in self.targets.iter().zip(theta) {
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
        Ok(())
    }

    /// Run `job` on the evaluator of the design space perturbed by `theta`.
    pub fn with_evaluator<R>(
        &self,
        theta: &[f64],
        job: impl FnOnce(&Evaluator) -> Result<R, OptimiseError>,
    ) -> Result<R, OptimiseError> {
        let p = self.perturbed(theta)?;
        self.on(&p, job)
    }

    /// Run `job` on the evaluator of the perturbed copy `p`.
    fn on<R>(
        &self,
        (network, cases, problem): &Perturbed,
        job: impl FnOnce(&Evaluator) -> Result<R, OptimiseError>,
    ) -> Result<R, OptimiseError> {
        let baseline = Baseline {
            network,
            cases,
            ..self.space.baseline
        };
        job(&Evaluator::new(DesignSpace::new(baseline, problem)))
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

    fn evaluate_batch(
        &self,
        u: &[f64],
        thetas: &[Vec<f64>],
    ) -> Result<Vec<FrfScenario>, OptimiseError> {
        let Some(first) = thetas.first() else {
            return Ok(Vec::new());
        };
        let mut p = self.perturbed(first)?;
        thetas
            .iter()
            .enumerate()
            .map(|(i, theta)| {
                if i > 0 {
                    self.apply(&mut p, theta)?;
                }
                let evaluation = self.on(&p, |ev| ev.evaluate_unit(u))?;
                Ok(FrfScenario {
                    theta: theta.clone(),
                    evaluation,
                })
            })
            .collect()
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
