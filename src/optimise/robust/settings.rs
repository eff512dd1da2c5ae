//! The settings of a robust design as validated types (no TOML, no model): the uncertain
//! parameters with their scatter, the formulation, and — for the pitch-plane problem — what
//! each parameter scatters. The study layer builds a [`RobustSettings`] from `[robust]` and
//! hangs it on the [`crate::optimise::Problem`]; [`super::Robust`] and [`super::frf`] use it.
//!
//! Neighbours: Φ and Φ⁻¹ from [`super::normal`]; nothing else (the problem types refer to
//! this file, so it must not refer back).

use super::normal::{normal_cdf, normal_quantile};

/// How a parameter scatters about its nominal value, in the parameter's own units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scatter {
    /// Uniform on nominal ± half_width.
    Uniform {
        /// Half the range.
        half_width: f64,
    },
    /// Normal with standard deviation σ about the nominal.
    Normal {
        /// σ.
        sigma: f64,
    },
}

/// One uncertain parameter θ_j.
#[derive(Clone, Debug, PartialEq)]
pub struct UncertainParameter {
    /// Name (rows of the report).
    pub name: String,
    /// Nominal value θ̄_j.
    pub nominal: f64,
    /// Its scatter.
    pub scatter: Scatter,
}

impl UncertainParameter {
    /// The worst-case box: the range of a uniform parameter, mean ± `k`·σ of a normal one.
    pub fn bounds(&self, k: f64) -> (f64, f64) {
        let h = match self.scatter {
            Scatter::Uniform { half_width } => half_width,
            Scatter::Normal { sigma } => k * sigma,
        };
        (self.nominal - h, self.nominal + h)
    }

    /// The value at cumulative probability `q` ∈ (0, 1) (the inverse distribution).
    pub fn quantile(&self, q: f64) -> f64 {
        match self.scatter {
            Scatter::Uniform { half_width } => self.nominal + (2.0 * q - 1.0) * half_width,
            Scatter::Normal { sigma } => self.nominal + sigma * normal_quantile(q),
        }
    }

    /// Probability that a draw falls inside [`Self::bounds`]`(k)`.
    pub fn box_probability(&self, k: f64) -> f64 {
        match self.scatter {
            Scatter::Uniform { .. } => 1.0,
            Scatter::Normal { .. } => normal_cdf(k) - normal_cdf(-k),
        }
    }
}

/// The robust formulation and its settings.
#[derive(Clone, Debug, PartialEq)]
pub enum Formulation {
    /// Worst case over the scatter box (normal parameters over mean ± k·σ).
    WorstCase {
        /// Half-width of a normal parameter's box in σ.
        k: f64,
    },
    /// Objective mean + k·σ, constraints mean + z_R·σ ≤ 0, over fixed samples.
    MeanPlusKSigma {
        /// k of the objective.
        k: f64,
        /// Reliability R of each constraint (z_R = Φ⁻¹(R)).
        reliability: f64,
        /// Number of samples N (2 … [`MAX_SAMPLES`]).
        samples: usize,
        /// Seed of the samples' Latin hypercube.
        seed: u64,
    },
}

/// What a parameter of the pitch-plane problem scatters: a factor θ (nominal 1) on a model
/// quantity as the design sets it.
#[derive(Clone, Debug, PartialEq)]
pub enum ParameterTarget {
    /// The spring rate k of each of these connectors (rubber stiffness), × θ after the design
    /// is applied (it commutes with a `stiffness_scale` variable on them).
    Stiffness(Vec<usize>),
    /// The viscous rate schedule of each of these connectors in the design case (both
    /// branches of a switched rate), × θ. Only on connectors no design variable damps.
    Damping(Vec<usize>),
    /// A design variable's physical value x_j (the as-made value of a designed quantity
    /// scatters about the designed one), × θ — index into the problem's variables.
    Variable(usize),
}

/// An uncertain parameter of the pitch-plane problem.
#[derive(Clone, Debug, PartialEq)]
pub struct RobustParameter {
    /// The parameter: nominal 1, scatter as a fraction of the designed value.
    pub parameter: UncertainParameter,
    /// What it multiplies.
    pub target: ParameterTarget,
}

/// A problem's `[robust]` section as validated types.
#[derive(Clone, Debug, PartialEq)]
pub struct RobustSettings {
    /// The formulation.
    pub formulation: Formulation,
    /// The parameters, in the order of θ.
    pub parameters: Vec<RobustParameter>,
    /// Seed of the Monte Carlo check (fresh: not the formulation's samples).
    pub check_seed: u64,
}

impl RobustSettings {
    /// The uncertain parameters alone.
    pub fn uncertain(&self) -> Vec<UncertainParameter> {
        self.parameters
            .iter()
            .map(|p| p.parameter.clone())
            .collect()
    }
}
