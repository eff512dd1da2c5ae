//! Robust design: a problem whose objective and constraints depend on the design u and on
//! uncertain parameters θ with scatter, optimised in one of two formulations that are
//! themselves [`SmoothProblem`]s, so the multi-start SLP runs on them unchanged.
//!
//! - **Worst case** ([`Formulation::WorstCase`]): every function — the objective and each
//!   constraint — takes its own worst value over the scatter box. The box's 2ⁿ corners
//!   (n ≤ [`MAX_WORST_CASE_PARAMETERS`]) are always evaluated; from each function's worst
//!   corner a derivative-free compass search in θ ([`INNER_ROUNDS`] rounds, steps halving
//!   from half the box) looks for a larger value inside the box, and the point it ends on
//!   joins the scenarios. The max over scenarios is not smooth where the worst scenario
//!   changes, so the linearisation is the epigraph form: every scenario's objective points
//!   are objective rows of the SLP's minimax LP (t ≥ h_sk) and every scenario's points of
//!   constraint i are rows of constraint i — one row per corner, not the active corner's
//!   gradient alone, so the LP sees the corner that takes over. A uniform parameter's box is
//!   its range; a normal one's is mean ± k·σ. Within the box the design is feasible with
//!   reliability 1 (as far as the corners and the inner search find the box's maximum); the
//!   probability of the box itself is [`Robust::stated_reliability`].
//! - **Mean + k·σ** ([`Formulation::MeanPlusKSigma`]): N fixed samples of θ (a seeded Latin
//!   hypercube through each parameter's inverse distribution — common random numbers: the
//!   same samples at every design, so the optimiser sees a smooth function of u); objective
//!   mean + k·σ, constraint i at mean + z_R·σ ≤ 0 with z_R = Φ⁻¹(R), the normal
//!   approximation of the chance constraint P(g ≤ 0) ≥ R. Each sample's function is the max
//!   of its points (a minimax objective); its gradient is the active point's, so the sum is
//!   smooth wherever no sample's active point switches (a subgradient where one does).
//!
//! [`search::robust_optimum`] finds the robust optimum: for a worst case a multi-start on
//! the corners alone ([`Robust::corners_only`]) and a polish of its distinct end points on
//! the full formulation; for mean + k·σ one multi-start.
//!
//! [`monte_carlo`] checks a design with fresh plain random samples: each constraint's
//! achieved reliability and the objective's mean, σ and 5/95 % percentiles. Samples are
//! drawn in order from one seeded generator before any evaluation and evaluated with rayon
//! into their own slots: the same numbers on any thread count.
//!
//! Neighbours: any [`UncertainProblem`] (the pitch-plane FRF one is [`frf::UncertainFrf`]);
//! the formulations feed [`super::multistart`] and [`super::sqp`] through [`SmoothProblem`].

pub mod frf;
mod monte_carlo;
pub mod normal;
pub mod search;
pub mod settings;
pub mod wilson;

use std::collections::HashMap;

use rayon::prelude::*;

use super::multistart::latin_hypercube;
use super::smooth::{Linearisation, SmoothProblem};
use super::OptimiseError;
pub use monte_carlo::{monte_carlo, random_samples, MonteCarlo, Spread};
use normal::normal_quantile;
pub use settings::{
    Formulation, ParameterTarget, RobustParameter, RobustSettings, Scatter, UncertainParameter,
};

/// Most parameters of a worst-case formulation (2⁶ = 64 corners per design).
pub const MAX_WORST_CASE_PARAMETERS: usize = 6;

/// Most samples of a mean + k·σ formulation (each is evaluated and linearised per design).
pub const MAX_SAMPLES: usize = 1024;

/// Rounds of the worst case's inner compass search (steps 1/2, 1/4, 1/8 of the box).
pub const INNER_ROUNDS: usize = 3;

/// Samples of the Monte Carlo check of a robust optimum.
pub const MONTE_CARLO_SAMPLES: usize = 10_000;

/// A problem evaluated at a design u (unit cube) and a parameter sample θ, with gradients in
/// u (not in θ): everything a robust formulation needs.
pub trait UncertainProblem: Sync {
    /// Everything known about one (u, θ) evaluation.
    type Design: Clone + Send + Sync + std::fmt::Debug;

    /// Number of design variables.
    fn dimension(&self) -> usize;

    /// The design at unit-cube point `u` with parameters `theta`.
    fn evaluate(&self, u: &[f64], theta: &[f64]) -> Result<Self::Design, OptimiseError>;

    /// The designs at `u` for each of `thetas`, in order: exactly what [`Self::evaluate`]
    /// gives one by one (a problem may share set-up work between the samples of a batch).
    fn evaluate_batch(
        &self,
        u: &[f64],
        thetas: &[Vec<f64>],
    ) -> Result<Vec<Self::Design>, OptimiseError> {
        thetas.iter().map(|t| self.evaluate(u, t)).collect()
    }

    /// Objective value (the max of its points for a minimax objective).
    fn objective(&self, design: &Self::Design) -> f64;

    /// Normalised constraint values (> 0 a violation).
    fn constraints(&self, design: &Self::Design) -> Vec<f64>;

    /// Values and u-gradients, as [`SmoothProblem::linearise`].
    fn linearise(&self, design: &Self::Design) -> Result<Linearisation, OptimiseError>;
}

/// One parameter sample and the design evaluated at it.
#[derive(Clone, Debug)]
pub struct Scenario<D> {
    /// θ.
    pub theta: Vec<f64>,
    /// The design at θ.
    pub design: D,
}

/// A robust function value and what it came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RobustValue {
    /// The worst scenario's value.
    Worst {
        /// The value.
        value: f64,
        /// Index of the scenario attaining it.
        scenario: usize,
    },
    /// mean + c·σ over the samples.
    Moments {
        /// mean + c·σ.
        value: f64,
        /// Sample mean.
        mean: f64,
        /// Sample standard deviation (N − 1).
        sigma: f64,
    },
}

impl RobustValue {
    /// The robust value.
    pub fn value(&self) -> f64 {
        match *self {
            RobustValue::Worst { value, .. } | RobustValue::Moments { value, .. } => value,
        }
    }
}

/// A design of a robust formulation: its unit-cube point, its scenarios and robust values.
#[derive(Clone, Debug)]
pub struct RobustDesign<D> {
    /// Unit-cube point.
    pub u: Vec<f64>,
    /// The corners and inner-search points (worst case) or the samples (mean + k·σ).
    pub scenarios: Vec<Scenario<D>>,
    /// The robust objective.
    pub objective: RobustValue,
    /// Each robust constraint (normalised: > 0 a violation).
    pub constraints: Vec<RobustValue>,
}

/// A robust formulation of an [`UncertainProblem`]: a [`SmoothProblem`] itself.
pub struct Robust<'p, P> {
    /// The problem.
    pub problem: &'p P,
    /// Its uncertain parameters, in the order of θ.
    pub parameters: Vec<UncertainParameter>,
    /// The formulation.
    pub formulation: Formulation,
    /// The fixed scenarios: the box corners or the samples.
    fixed: Vec<Vec<f64>>,
    /// Whether a worst case runs its inner search (off: the corners alone).
    inner_search: bool,
}

/// The 2ⁿ corners of a box, the first coordinate fastest.
pub fn corners(bounds: &[(f64, f64)]) -> Vec<Vec<f64>> {
    (0..1usize << bounds.len())
        .map(|m| {
            bounds
                .iter()
                .enumerate()
                .map(|(j, b)| if m >> j & 1 == 0 { b.0 } else { b.1 })
                .collect()
        })
        .collect()
}

/// `count` samples of `parameters` on a seeded Latin hypercube (stratified in probability).
pub fn latin_samples(parameters: &[UncertainParameter], count: usize, seed: u64) -> Vec<Vec<f64>> {
    latin_hypercube(parameters.len(), count, seed)
        .into_iter()
        .map(|p| {
            parameters
                .iter()
                .zip(p)
                // Keep q inside (0, 1): a stratum's lower edge may be exactly 0.
                .map(|(par, q)| par.quantile(q.clamp(1e-16, 1.0 - 1e-16)))
                .collect()
        })
        .collect()
}

/// Mean and standard deviation (N − 1) of `v`.
pub fn moments(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (mean, 0.0);
    }
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

impl<'p, P: UncertainProblem> Robust<'p, P> {
    /// The formulation of `problem` over `parameters`. `Err` for a worst case over more than
    /// [`MAX_WORST_CASE_PARAMETERS`] or a sampling with fewer than 2 or more than
    /// [`MAX_SAMPLES`] samples (the study layer refuses these first, located).
    pub fn new(
        problem: &'p P,
        parameters: Vec<UncertainParameter>,
        formulation: Formulation,
    ) -> Result<Self, OptimiseError> {
        let fixed = match &formulation {
            Formulation::WorstCase { k } => {
                if parameters.is_empty() || parameters.len() > MAX_WORST_CASE_PARAMETERS {
                    return Err(OptimiseError::Solver(format!(
                        "worst case over {} parameters: 1 to {MAX_WORST_CASE_PARAMETERS} allowed",
                        parameters.len()
                    )));
                }
                let b: Vec<(f64, f64)> = parameters.iter().map(|p| p.bounds(*k)).collect();
                corners(&b)
            }
            Formulation::MeanPlusKSigma { samples, seed, .. } => {
                if !(2..=MAX_SAMPLES).contains(samples) {
                    return Err(OptimiseError::Solver(format!(
                        "{samples} samples: 2 to {MAX_SAMPLES} allowed"
                    )));
                }
                latin_samples(&parameters, *samples, *seed)
            }
        };
        Ok(Robust {
            problem,
            parameters,
            formulation,
            fixed,
            inner_search: true,
        })
    }

    /// The same formulation without the worst case's inner search: the max over the 2ⁿ
    /// corners alone, a lower bound of the full worst case and equal to it wherever every
    /// function is monotone in each θ over the box (for mean + k·σ the same formulation).
    pub fn corners_only(&self) -> Self {
        Robust {
            problem: self.problem,
            parameters: self.parameters.clone(),
            formulation: self.formulation.clone(),
            fixed: self.fixed.clone(),
            inner_search: false,
        }
    }

    /// True when a worst case runs its inner search (see [`Self::corners_only`]).
    pub fn has_inner_search(&self) -> bool {
        self.inner_search && matches!(self.formulation, Formulation::WorstCase { .. })
    }

    /// The fixed scenarios (corners or samples).
    pub fn fixed_scenarios(&self) -> &[Vec<f64>] {
        &self.fixed
    }

    /// The reliability the formulation states for each constraint: R for mean + z_R·σ (the
    /// normal approximation), the probability of the box for the worst case (reliability 1
    /// inside it).
    pub fn stated_reliability(&self) -> f64 {
        match &self.formulation {
            Formulation::WorstCase { k } => self
                .parameters
                .iter()
                .map(|p| p.box_probability(*k))
                .product(),
            Formulation::MeanPlusKSigma { reliability, .. } => *reliability,
        }
    }

    /// The box of the worst case (each parameter's bounds).
    pub fn bounds(&self) -> Vec<(f64, f64)> {
        let k = match &self.formulation {
            Formulation::WorstCase { k } => *k,
            Formulation::MeanPlusKSigma { k, .. } => *k,
        };
        self.parameters.iter().map(|p| p.bounds(k)).collect()
    }

    fn evaluate_all(
        &self,
        u: &[f64],
        thetas: Vec<Vec<f64>>,
    ) -> Result<Vec<Scenario<P::Design>>, OptimiseError> {
        thetas
            .into_par_iter()
            .map(|theta| {
                let design = self.problem.evaluate(u, &theta)?;
                Ok(Scenario { theta, design })
            })
            .collect()
    }

    /// Function φ of a scenario: 0 the objective, i + 1 constraint i.
    fn function(&self, d: &P::Design, phi: usize) -> f64 {
        if phi == 0 {
            self.problem.objective(d)
        } else {
            self.problem.constraints(d)[phi - 1]
        }
    }

    /// The worst case's inner search: from each function's worst scenario a compass search
    /// in θ within the box (each coordinate ± a step, the best neighbour taken, the step
    /// halved each round); the point each search ends on joins `scenarios` when it is not
    /// one already. Trial points are shared between the functions' searches.
    fn inner_search(
        &self,
        u: &[f64],
        scenarios: &mut Vec<Scenario<P::Design>>,
    ) -> Result<(), OptimiseError> {
        let bounds = self.bounds();
        let functions = 1 + self.problem.constraints(&scenarios[0].design).len();
        let key = |t: &[f64]| t.iter().map(|v| v.to_bits()).collect::<Vec<u64>>();
        let mut pool: Vec<Scenario<P::Design>> = scenarios.clone();
        let mut seen: HashMap<Vec<u64>, usize> = pool
            .iter()
            .enumerate()
            .map(|(i, s)| (key(&s.theta), i))
            .collect();
        let fixed = scenarios.len();
        let mut ends = Vec::new();
        for phi in 0..functions {
            let value =
                |pool: &[Scenario<P::Design>], i: usize| self.function(&pool[i].design, phi);
            let mut best = (0..pool.len())
                .max_by(|&a, &b| value(&pool, a).total_cmp(&value(&pool, b)))
                .unwrap_or(0);
            let mut scale = 0.5;
            for _ in 0..INNER_ROUNDS {
                let here = pool[best].theta.clone();
                let mut neighbours = Vec::new();
                for (j, &(lo, hi)) in bounds.iter().enumerate() {
                    for dir in [1.0, -1.0] {
                        let mut t = here.clone();
                        t[j] = (t[j] + dir * scale * (hi - lo)).clamp(lo, hi);
                        if t[j] != here[j] {
                            neighbours.push(t);
                        }
                    }
                }
                let fresh: Vec<Vec<f64>> = neighbours
                    .iter()
                    .filter(|t| !seen.contains_key(&key(t)))
                    .cloned()
                    .collect();
                for s in self.evaluate_all(u, fresh)? {
                    seen.insert(key(&s.theta), pool.len());
                    pool.push(s);
                }
                for t in &neighbours {
                    let i = seen[&key(t)];
                    if value(&pool, i) > value(&pool, best) {
                        best = i;
                    }
                }
                scale *= 0.5;
            }
            if best >= fixed && !ends.contains(&best) {
                ends.push(best);
            }
        }
        ends.sort_unstable();
        scenarios.extend(ends.into_iter().map(|i| pool[i].clone()));
        Ok(())
    }

    fn robust_values(&self, scenarios: &[Scenario<P::Design>]) -> (RobustValue, Vec<RobustValue>) {
        let m = self.problem.constraints(&scenarios[0].design).len();
        let value = |phi: usize| -> RobustValue {
            let v: Vec<f64> = scenarios
                .iter()
                .map(|s| self.function(&s.design, phi))
                .collect();
            match &self.formulation {
                Formulation::WorstCase { .. } => {
                    let (scenario, value) = v
                        .iter()
                        .copied()
                        .enumerate()
                        .max_by(|a, b| a.1.total_cmp(&b.1))
                        .unwrap_or((0, f64::NAN));
                    RobustValue::Worst { value, scenario }
                }
                Formulation::MeanPlusKSigma { k, reliability, .. } => {
                    let c = if phi == 0 {
                        *k
                    } else {
                        normal_quantile(*reliability)
                    };
                    let (mean, sigma) = moments(&v);
                    RobustValue::Moments {
                        value: mean + c * sigma,
                        mean,
                        sigma,
                    }
                }
            }
        };
        (value(0), (1..=m).map(value).collect())
    }
}

/// The largest point of a sample's function and its gradient (zero gradient when the
/// function has no points).
fn active(points: &[(f64, Vec<f64>)], value: f64, n: usize) -> (f64, Vec<f64>) {
    points
        .iter()
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .cloned()
        .unwrap_or((value, vec![0.0; n]))
}

impl<P: UncertainProblem> SmoothProblem for Robust<'_, P> {
    type Design = RobustDesign<P::Design>;

    fn dimension(&self) -> usize {
        self.problem.dimension()
    }

    fn evaluate_unit(&self, u: &[f64]) -> Result<Self::Design, OptimiseError> {
        let u: Vec<f64> = u.iter().map(|v| v.clamp(0.0, 1.0)).collect();
        let mut scenarios = self.evaluate_all(&u, self.fixed.clone())?;
        if self.has_inner_search() {
            self.inner_search(&u, &mut scenarios)?;
        }
        let (objective, constraints) = self.robust_values(&scenarios);
        Ok(RobustDesign {
            u,
            scenarios,
            objective,
            constraints,
        })
    }

    fn position(&self, design: &Self::Design) -> Vec<f64> {
        design.u.clone()
    }

    fn objective(&self, design: &Self::Design) -> f64 {
        design.objective.value()
    }

    fn constraints(&self, design: &Self::Design) -> Vec<f64> {
        design.constraints.iter().map(|c| c.value()).collect()
    }

    fn linearise(&self, d: &Self::Design) -> Result<Linearisation, OptimiseError> {
        let lins: Vec<Linearisation> = d
            .scenarios
            .par_iter()
            .map(|s| self.problem.linearise(&s.design))
            .collect::<Result<_, _>>()?;
        let m = d.constraints.len();
        let n = self.dimension();
        match &self.formulation {
            Formulation::WorstCase { .. } => {
                let mut lin = Linearisation {
                    objective: Vec::new(),
                    constraints: vec![Vec::new(); m],
                };
                for l in lins {
                    lin.objective.extend(l.objective);
                    for (c, points) in lin.constraints.iter_mut().zip(l.constraints) {
                        c.extend(points);
                    }
                }
                Ok(lin)
            }
            Formulation::MeanPlusKSigma { .. } => {
                let moment_row = |rv: &RobustValue, values: Vec<(f64, Vec<f64>)>| {
                    let RobustValue::Moments {
                        value, mean, sigma, ..
                    } = *rv
                    else {
                        return (rv.value(), vec![0.0; n]);
                    };
                    let c = if sigma > 0.0 {
                        (value - mean) / sigma
                    } else {
                        0.0
                    };
                    let count = values.len() as f64;
                    let mut grad = vec![0.0; n];
                    for (v, g) in &values {
                        // d(mean)/du = Σ∇f/N; dσ/du = Σ(f − mean)∇f / ((N − 1)σ).
                        let w = 1.0 / count
                            + if sigma > 0.0 {
                                c * (v - mean) / ((count - 1.0) * sigma)
                            } else {
                                0.0
                            };
                        for (gj, dj) in grad.iter_mut().zip(g) {
                            *gj += w * dj;
                        }
                    }
                    (value, grad)
                };
                let objective_rows: Vec<(f64, Vec<f64>)> = lins
                    .iter()
                    .zip(&d.scenarios)
                    .map(|(l, s)| active(&l.objective, self.problem.objective(&s.design), n))
                    .collect();
                let objective = vec![moment_row(&d.objective, objective_rows)];
                let constraints = (0..m)
                    .map(|i| {
                        let rows: Vec<(f64, Vec<f64>)> = lins
                            .iter()
                            .zip(&d.scenarios)
                            .map(|(l, s)| {
                                active(&l.constraints[i], self.problem.constraints(&s.design)[i], n)
                            })
                            .collect();
                        vec![moment_row(&d.constraints[i], rows)]
                    })
                    .collect();
                Ok(Linearisation {
                    objective,
                    constraints,
                })
            }
        }
    }
}
