//! The optimisation problem as validated types: design variables and what they drive, the
//! objective and constraint measures, solver settings, carpet and Pareto requests.
//!
//! Built by the study layer (which reads them from TOML and checks every name
//! and range) and consumed by [`super::design`], [`super::evaluate`] and the solvers. Nothing
//! here knows the file format: indices refer to the [`super::Baseline`]'s network, cases,
//! outputs and decoupled estimates.

use crate::analysis::comfort::weighting::Weighting;
use crate::model::Probe;

/// A model parameter addressed by path (`bodies.engine.mass`, `connectors.front_tyre.stiffness`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParameterPath {
    /// A body's mass.
    BodyMass(usize),
    /// A rigid body's pitch inertia.
    BodyInertia(usize),
    /// A connector's spring rate.
    Stiffness(usize),
    /// A connector's hysteretic loss factor.
    LossFactor(usize),
    /// A connector's `from` station.
    FromStation(usize),
    /// A connector's `to` station.
    ToStation(usize),
}

/// What a design variable drives.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// Multiplies the spring rates of these connectors (k1, k2 together: one scale).
    StiffnessScale(Vec<usize>),
    /// Sets the viscous rate of each of these connectors (above the switching frequency where
    /// there is one); the end bushes and the rate below the switch stay as the case has them.
    Damping(Vec<usize>),
    /// Adds to the design case's rates of these connectors (hydraulic v_h on inherent v_i).
    AddedDamping(Vec<usize>),
    /// Sets the damping factor η of a decoupled estimate (eqs 3.4(1)–(7)) by scaling the
    /// listed connectors' rate schedules, the estimate's other rates kept.
    DampingFactor {
        /// Index into the baseline's decoupled estimates ([`super::Baseline::decoupled`]).
        estimate: usize,
        /// Connectors whose rates are scaled.
        connectors: Vec<usize>,
    },
    /// Any model parameter.
    Path(ParameterPath),
    /// k_b of the end bushes of the dampers on these connectors (A.5), the same on each.
    SeriesStiffness(Vec<usize>),
}

/// One design variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Name (column in optimum.csv, carpet.csv, pareto.csv).
    pub name: String,
    /// What it drives.
    pub target: Target,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Start value (the baseline design unless given).
    pub start: Option<f64>,
    /// Optimise in log scale.
    pub log: bool,
    /// Values for the grid search (the thesis's procedure).
    pub values: Option<Vec<f64>>,
    /// The value of the thesis's as-built design, where the design case alone does not give it.
    pub as_built: Option<f64>,
    /// Unit text for reports.
    pub unit: String,
}

impl Variable {
    /// The unit-cube coordinate of physical value `x` (linear or logarithmic in x).
    pub fn to_unit(&self, x: f64) -> f64 {
        if self.log {
            (x / self.lower).ln() / (self.upper / self.lower).ln()
        } else {
            (x - self.lower) / (self.upper - self.lower)
        }
    }

    /// The physical value at unit-cube coordinate `u` (clamped to [0, 1]).
    pub fn to_physical(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        if self.log {
            self.lower * (self.upper / self.lower).powf(u)
        } else {
            self.lower + u * (self.upper - self.lower)
        }
    }

    /// dx/du at physical value `x`: x·ln(upper/lower) on a log scale, upper − lower on a
    /// linear one.
    pub fn dx_du(&self, x: f64) -> f64 {
        if self.log {
            x * (self.upper / self.lower).ln()
        } else {
            self.upper - self.lower
        }
    }
}

/// Peak or RMS of |H| over a band.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeasureKind {
    /// Refined maximum over the band (band edges included).
    Peak,
    /// The r.m.s. over frequency of |H| across the band, √(∫ |H|² df / (f2 − f1)): the
    /// amplitude of a flat spectrum with the same energy over f1–f2. ∫ by Simpson's rule on
    /// [`super::evaluate::RMS_POINTS`] evenly spaced points, band edges included (not on the
    /// study's frequency grid: the integral must not depend on how the plots are sampled).
    Rms,
    /// ISO 2631-1 frequency-weighted r.m.s. of an acceleration output on an ISO 8608 road:
    /// √∫ |W(f)·H_road(f)|² S_road(f) df over the band.
    WeightedRms,
}

/// An ISO 8608 road input: the same profile under each tyre, delayed by its distance behind
/// the first over the speed; each tyre feeds the road into its axle through (k + iωc).
#[derive(Clone, Debug, PartialEq)]
pub struct RoadInput {
    /// Road class index, 0 = A … 7 = H.
    pub class: usize,
    /// Gd(n0) in study length units³ (16·10⁻⁶ m³ × 4^class).
    pub gd_n0: f64,
    /// n0 = 0.1 cycles/m in cycles per study length unit.
    pub n0: f64,
    /// Speed, study length units per second.
    pub speed: f64,
    /// (tyre connector, delay in s) per tyre.
    pub tyres: Vec<(usize, f64)>,
}

/// A scalar measure of one output's response.
#[derive(Clone, Debug, PartialEq)]
pub struct Measure {
    /// Output index into the baseline's outputs ([`super::Baseline::outputs`]).
    pub output: usize,
    /// Peak or RMS.
    pub kind: MeasureKind,
    /// Band, Hz.
    pub band_hz: (f64, f64),
    /// Divide by the static (0 Hz) response: the dynamic magnification z/z_static of A.4(3).
    pub normalise_static: bool,
    /// ISO 2631-1 weighting of a weighted r.m.s.
    pub weighting: Weighting,
    /// The road of a weighted r.m.s.
    pub road: Option<RoadInput>,
    /// The load case the response is to (index into the baseline's `load_cases`; 0 is the
    /// study's `[excitation]`).
    pub load_case: usize,
}

/// The objective: a measure under one damping case.
#[derive(Clone, Debug, PartialEq)]
pub struct Objective {
    /// What to minimise.
    pub measure: Measure,
    /// The design case (index into [`super::Baseline::cases`]): every response is evaluated in it.
    pub case: usize,
}

/// How a response constraint's limit was written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LimitBasis {
    /// `limit = …`: a number in the quantity's units.
    Absolute,
    /// `limit_relative_to_as_built = ratio` (1.0: no worse than as built) or
    /// `limit_relative_to_as_built_db = dB` (ratio = 10^(dB/20), an amplitude ratio): the
    /// limit is ratio × the constraint's value at the as-built design, evaluated once when
    /// the study is loaded ([`super::evaluate::resolve_relative_limits`]).
    RelativeToAsBuilt {
        /// Limit over the as-built value.
        ratio: f64,
        /// The margin as written in dB, where it was written so.
        db: Option<f64>,
        /// The constraint's value at the as-built design (NaN until resolved).
        as_built_value: f64,
    },
}

/// What a constraint bounds.
#[derive(Clone, Debug, PartialEq)]
pub enum ConstraintKind {
    /// Peak or band r.m.s. amplitude (response per unit force × force amplitude × factor) ≤
    /// limit over a band: engine travel across a mount, wheel displacement, dynamic tyre
    /// load, any output (a force into the body, a body acceleration).
    Response {
        /// The response measured (built from connectors or an output).
        probe: Probe,
        /// Multiplier on the displacement amplitude (k for a spring force, 1 otherwise).
        factor: f64,
        /// Band, Hz.
        band_hz: (f64, f64),
        /// Peak or r.m.s. over the band ([`MeasureKind::WeightedRms`] is refused).
        measure: MeasureKind,
        /// Upper limit, in the quantity's units (resolved from `basis` when relative).
        limit: f64,
        /// How the limit was written.
        basis: LimitBasis,
        /// The load case the response is to (0: `[excitation]`); the value is scaled by
        /// that load case's amplitude.
        load_case: usize,
    },
    /// min ≤ η(estimate) ≤ max.
    DampingFactor {
        /// Index into the baseline's decoupled estimates ([`super::Baseline::decoupled`]).
        estimate: usize,
        /// Lower limit, if any.
        min: Option<f64>,
        /// Upper limit, if any.
        max: Option<f64>,
    },
    /// f(estimate) ≤ ratio × idle frequency (Engles, §1.1: engine bounce < .7 × idle).
    Isolation {
        /// Index into the baseline's decoupled estimates ([`super::Baseline::decoupled`]).
        estimate: usize,
        /// Idle-speed excitation frequency, Hz.
        idle_hz: f64,
        /// Ratio (0.7 after Engles).
        ratio: f64,
    },
}

/// A named constraint.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// Name (columns of carpet.csv, rows of optimum.csv).
    pub name: String,
    /// What it bounds.
    pub kind: ConstraintKind,
}

/// The solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Algorithm {
    /// Sequential linear programming on the epigraph (minimax) form, clarabel subproblems.
    Sqp,
    /// argmin's Nelder–Mead on a penalised objective.
    NelderMead,
    /// argmin's particle swarm on a penalised objective.
    ParticleSwarm,
    /// Every combination of the variables' listed values.
    Grid,
}

impl Algorithm {
    /// Name as written in a study.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Sqp => "sqp",
            Algorithm::NelderMead => "nelder-mead",
            Algorithm::ParticleSwarm => "particle-swarm",
            Algorithm::Grid => "grid",
        }
    }
}

/// Default `starts` of `[method]`.
pub const DEFAULT_STARTS: usize = 16;

/// Most `starts` a study may ask for.
pub const MAX_STARTS: usize = 1024;

/// Default `max_starts` of `[method]`: the adaptive multi-start's budget of starts.
pub const DEFAULT_MAX_STARTS: usize = 256;

/// Solver settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Method {
    /// Main solver.
    pub algorithm: Algorithm,
    /// Convergence tolerance (trust-region radius / simplex spread, normalised variables).
    pub tolerance: f64,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Seed for the particle swarm and the multi-start's Latin hypercube.
    pub seed: u64,
    /// Starts of the multi-start SLP: the study's start, the as-built design and
    /// `starts − 2` Latin-hypercube points (just the study's start when 1).
    pub starts: usize,
    /// The adaptive multi-start's budget: it adds batches of `starts` space-filling starts
    /// until the best basin is reached by enough starts or this many have run (at least
    /// `starts`).
    pub max_starts: usize,
    /// Solvers run as cross-checks beside the main one.
    pub cross_checks: Vec<Algorithm>,
}

/// What a carpet does with the variables other than its two.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CarpetMode {
    /// Holds them at the optimum: a two-variable slice through it (`mode = "slice"`).
    #[default]
    Slice,
    /// Optimises them at every cell, x and y pinned (`mode = "reoptimise"`): the best
    /// objective achievable with each (x, y) and where a feasible design exists
    /// ([`super::reoptimised_carpet`]).
    Reoptimise,
}

impl CarpetMode {
    /// Name as written in a study.
    pub fn name(self) -> &'static str {
        match self {
            CarpetMode::Slice => "slice",
            CarpetMode::Reoptimise => "reoptimise",
        }
    }
}

/// A carpet plot over two variables, the others held at the optimum or re-optimised.
#[derive(Clone, Debug, PartialEq)]
pub struct Carpet {
    /// Variable on x.
    pub x: usize,
    /// Variable on y.
    pub y: usize,
    /// Points per axis.
    pub resolution: usize,
    /// The measure drawn, when not the objective.
    pub shows: Option<Measure>,
    /// Slice or re-optimised cells.
    pub mode: CarpetMode,
}

/// A measure with the name it has on a front's axis and in pareto.csv.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedMeasure {
    /// Name (`shake`, `noise`, `comfort` …).
    pub name: String,
    /// The measure.
    pub measure: Measure,
}

/// A trade-off of two measures: the exact front by an ε-constraint sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Pareto {
    /// The first measure (f1, the front's x axis).
    pub first: NamedMeasure,
    /// The second measure (f2, constrained by ε).
    pub second: NamedMeasure,
    /// Front points (ε values, anchors included).
    pub points: usize,
}

/// A validated optimisation problem: what to vary, what to minimise, what to respect, and how.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Design variables.
    pub variables: Vec<Variable>,
    /// Objective.
    pub objective: Objective,
    /// Constraints.
    pub constraints: Vec<Constraint>,
    /// Solver settings.
    pub method: Method,
    /// Carpets, in the study's order.
    pub carpets: Vec<Carpet>,
    /// Pareto front, if asked for.
    pub pareto: Option<Pareto>,
    /// Robust design (`[robust]`), if asked for.
    pub robust: Option<super::robust::settings::RobustSettings>,
}

impl Problem {
    /// The index of the variable that drives exactly `target`, if one does.
    pub fn variable_driving(&self, target: &Target) -> Option<usize> {
        self.variables.iter().position(|v| &v.target == target)
    }
}
