//! Robust mount layouts over rate scatter (issue 13 item 5): the layout problem as an
//! [`UncertainProblem`] whose parameters θ_j are factors (nominal 1) on all three principal
//! rates of named mounts, applied after the design sets them — rubber as made scatters about
//! its designed rate — and its worst case or mean + k·σ through [`Robust`], the shared
//! multi-start and the layout's solver.
//!
//! The u-gradients at a scenario are the layout's own at the scattered rates (its rate
//! sensitivities read each mount's actual rate, so a factor on top is differentiated
//! correctly).
//!
//! Neighbours: [`super::powertrain`] (the problem and its starts), [`super::robust`] (the
//! formulations and the Monte Carlo check), [`super::multistart`].

use super::multistart::{multistart, StartKind};
use super::powertrain::{starts, LayoutDesign, LayoutProblem};
use super::robust::{
    monte_carlo, Formulation, MonteCarlo, Robust, RobustDesign, UncertainParameter,
    UncertainProblem, MONTE_CARLO_SAMPLES,
};
use super::smooth::{Linearisation, SmoothProblem};
use super::solver::Solver;
use super::OptimiseError;

/// The layout with scattered mount rates.
pub struct UncertainLayout<'a> {
    /// The nominal problem.
    pub problem: &'a LayoutProblem,
    /// Per parameter θ_j, the mounts whose three rates it multiplies.
    pub mounts: Vec<Vec<usize>>,
}

impl UncertainProblem for UncertainLayout<'_> {
    type Design = LayoutDesign;

    fn dimension(&self) -> usize {
        self.problem.dimension()
    }

    fn evaluate(&self, u: &[f64], theta: &[f64]) -> Result<LayoutDesign, OptimiseError> {
        let mut s = self.problem.system_at(u);
        for (mounts, &t) in self.mounts.iter().zip(theta) {
            for &m in mounts {
                s.mounts[m].rates.iter_mut().for_each(|k| *k *= t);
            }
        }
        self.problem.evaluate_system(s, u)
    }

    fn objective(&self, d: &LayoutDesign) -> f64 {
        self.problem.objective(d)
    }

    fn constraints(&self, d: &LayoutDesign) -> Vec<f64> {
        self.problem.constraints(d)
    }

    fn linearise(&self, d: &LayoutDesign) -> Result<Linearisation, OptimiseError> {
        self.problem.linearise(d)
    }
}

/// The robust optimum and how it and the nominal optimum fare under the scatter.
#[derive(Clone, Debug)]
pub struct RobustLayoutOutcome {
    /// The robust optimum (its scenarios and robust values).
    pub best: RobustDesign<LayoutDesign>,
    /// The robust formulation's values at the nominal optimum, for comparison.
    pub at_nominal: RobustDesign<LayoutDesign>,
    /// Starts in the best basin, of all starts.
    pub in_best_basin: (usize, usize),
    /// Why the best start stopped.
    pub termination: String,
    /// Monte Carlo check of the robust optimum and of the nominal one (fresh samples).
    pub checks: (MonteCarlo, MonteCarlo),
    /// The box's probability (worst case) or the stated reliability (mean + k·σ).
    pub stated_reliability: f64,
}

/// Optimise `problem` robustly over `parameters` (θ_j on the rates of `mounts[j]`) from
/// `count` starts, and check the result and the nominal optimum `nominal_u` by Monte Carlo
/// with `check_seed`.
#[allow(clippy::too_many_arguments)]
pub fn optimise_robust_layout<S>(
    problem: &LayoutProblem,
    mounts: Vec<Vec<usize>>,
    parameters: Vec<UncertainParameter>,
    formulation: Formulation,
    count: usize,
    solver: &S,
    nominal_u: &[f64],
    check_seed: u64,
) -> Result<RobustLayoutOutcome, OptimiseError>
where
    S: for<'r, 'a> Solver<Robust<'r, UncertainLayout<'a>>> + Sync,
{
    let uncertain = UncertainLayout { problem, mounts };
    let robust = Robust::new(&uncertain, parameters.clone(), formulation)?;
    let points = starts(problem, count.max(1))
        .into_iter()
        .enumerate()
        .map(|(k, u)| {
            let kind = if k == 0 {
                StartKind::AsBuilt
            } else {
                StartKind::SpaceFilling(k - 1)
            };
            (kind, u)
        })
        .collect();
    let ms = multistart(&robust, solver, points)?;
    let best = ms.best_outcome.best.clone();
    let at_nominal = robust.evaluate_unit(nominal_u)?;
    let checks = (
        monte_carlo(
            &uncertain,
            &best.u,
            &parameters,
            MONTE_CARLO_SAMPLES,
            check_seed,
        )?,
        monte_carlo(
            &uncertain,
            nominal_u,
            &parameters,
            MONTE_CARLO_SAMPLES,
            check_seed,
        )?,
    );
    Ok(RobustLayoutOutcome {
        in_best_basin: (ms.in_best_basin, ms.runs.len()),
        termination: ms.best_outcome.termination.to_string(),
        stated_reliability: robust.stated_reliability(),
        best,
        at_nominal,
        checks,
    })
}
