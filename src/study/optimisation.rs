//! The optimisation sections of a study: `[[variables]]`, `[objective]`, `[[constraints]]`,
//! `[method]`, `[carpet]`, `[pareto]` — as written (serde) and validated.

use std::collections::HashSet;
use std::ops::Range;

use serde::Deserialize;
use toml::Spanned;

use super::error::{Locator, StudyError};
use super::grid::check_band;
use crate::analysis::decoupled::DecoupledEstimate;
use crate::model::{Network, Probe};

type Result<T> = std::result::Result<T, StudyError>;

// ---------- as written ----------

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct VariableSpec {
    name: Spanned<String>,
    target: Spanned<String>,
    #[serde(default)]
    connectors: Vec<Spanned<String>>,
    estimate: Option<Spanned<String>>,
    path: Option<Spanned<String>>,
    lower: Spanned<f64>,
    upper: Spanned<f64>,
    start: Option<Spanned<f64>>,
    scale: Option<Spanned<String>>,
    values: Option<Spanned<Vec<f64>>>,
    as_built: Option<Spanned<f64>>,
    #[serde(default)]
    unit: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MeasureSpec {
    output: Option<Spanned<String>>,
    measure: Option<Spanned<String>>,
    band_hz: Option<Spanned<[f64; 2]>>,
    #[serde(default)]
    normalise: Option<Spanned<String>>,
    /// For `measure = "weighted_rms"`: ISO 2631-1 weighting, `wk` (default) or `wd`.
    weighting: Option<Spanned<String>>,
    /// For `measure = "weighted_rms"`: the ISO 8608 road the car drives over.
    road: Option<RoadSpec>,
    /// Only in `[objective]`: the design case.
    case: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RoadSpec {
    class: Spanned<String>,
    speed_kmh: Option<Spanned<f64>>,
    speed_mph: Option<Spanned<f64>>,
    tyres: Spanned<Vec<Spanned<String>>>,
    wheelbase: Option<Spanned<f64>>,
}

/// `[objective]`: a measure plus the design case.
pub(super) type ObjectiveSpec = MeasureSpec;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ConstraintSpec {
    name: Spanned<String>,
    kind: Spanned<String>,
    #[serde(default)]
    connectors: Vec<Spanned<String>>,
    output: Option<Spanned<String>>,
    estimate: Option<Spanned<String>>,
    band_hz: Option<Spanned<[f64; 2]>>,
    limit: Option<Spanned<f64>>,
    min: Option<Spanned<f64>>,
    max: Option<Spanned<f64>>,
    idle_hz: Option<Spanned<f64>>,
    ratio: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MethodSpec {
    algorithm: Option<Spanned<String>>,
    tolerance: Option<Spanned<f64>>,
    max_iterations: Option<Spanned<i64>>,
    seed: Option<Spanned<i64>>,
    #[serde(default)]
    cross_checks: Vec<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CarpetSpec {
    x: Spanned<String>,
    y: Spanned<String>,
    resolution: Option<Spanned<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ParetoSpec {
    comfort: MeasureSpec,
    safety: MeasureSpec,
    points: Option<Spanned<i64>>,
}

/// The optimisation part of the raw study file.
#[derive(Debug, Default)]
pub(super) struct RawOptimisation<'a> {
    pub variables: &'a [VariableSpec],
    pub objective: Option<&'a ObjectiveSpec>,
    pub constraints: &'a [ConstraintSpec],
    pub method: Option<&'a MethodSpec>,
    pub carpet: Option<&'a CarpetSpec>,
    pub pareto: Option<&'a ParetoSpec>,
}

// ---------- validated ----------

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
    /// Sets the viscous rate of each of these connectors (constant with frequency).
    Damping(Vec<usize>),
    /// Adds to the design case's rates of these connectors (hydraulic v_h on inherent v_i).
    AddedDamping(Vec<usize>),
    /// Sets the damping factor η of a decoupled estimate (eqs 3.4(1)–(7)) by scaling the
    /// listed connectors' rate schedules, the estimate's other rates kept.
    DampingFactor {
        /// Index into `Study::decoupled`.
        estimate: usize,
        /// Connectors whose rates are scaled.
        connectors: Vec<usize>,
    },
    /// Any model parameter.
    Path(ParameterPath),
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

/// Peak or RMS of |H| over a band.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeasureKind {
    /// Refined maximum over the band (band edges included).
    Peak,
    /// √(1/(f2 − f1) ∫ |H|² df).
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
    /// Output index into `Study::outputs`.
    pub output: usize,
    /// Peak or RMS.
    pub kind: MeasureKind,
    /// Band, Hz.
    pub band_hz: (f64, f64),
    /// Divide by the static (0 Hz) response: the dynamic magnification z/z_static of A.4(3).
    pub normalise_static: bool,
    /// ISO 2631-1 weighting of a weighted r.m.s.
    pub weighting: crate::analysis::comfort::weighting::Weighting,
    /// The road of a weighted r.m.s.
    pub road: Option<RoadInput>,
}

/// The objective: a measure under one damping case.
#[derive(Clone, Debug, PartialEq)]
pub struct Objective {
    /// What to minimise.
    pub measure: Measure,
    /// The design case (index into `Study::cases`): every response is evaluated in it.
    pub case: usize,
}

/// What a constraint bounds.
#[derive(Clone, Debug, PartialEq)]
pub enum ConstraintKind {
    /// Peak amplitude (response per unit force × force amplitude × factor) ≤ limit over a band:
    /// engine travel across a mount, wheel displacement, dynamic tyre load.
    Response {
        /// The response measured (built from connectors or an output).
        probe: Probe,
        /// Multiplier on the displacement amplitude (k for a spring force, 1 otherwise).
        factor: f64,
        /// Band, Hz.
        band_hz: (f64, f64),
        /// Upper limit.
        limit: f64,
    },
    /// min ≤ η(estimate) ≤ max.
    DampingFactor {
        /// Index into `Study::decoupled`.
        estimate: usize,
        /// Lower limit, if any.
        min: Option<f64>,
        /// Upper limit, if any.
        max: Option<f64>,
    },
    /// f(estimate) ≤ ratio × idle frequency (Engles, §1.1: engine bounce < .7 × idle).
    Isolation {
        /// Index into `Study::decoupled`.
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

    fn parse(s: &str) -> Option<Algorithm> {
        Some(match s {
            "sqp" => Algorithm::Sqp,
            "nelder-mead" => Algorithm::NelderMead,
            "particle-swarm" => Algorithm::ParticleSwarm,
            "grid" => Algorithm::Grid,
            _ => return None,
        })
    }
}

/// Solver settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Method {
    /// Main solver.
    pub algorithm: Algorithm,
    /// Convergence tolerance (trust-region radius / simplex spread, normalised variables).
    pub tolerance: f64,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Seed for the particle swarm.
    pub seed: u64,
    /// Solvers run as cross-checks beside the main one.
    pub cross_checks: Vec<Algorithm>,
}

/// A carpet plot over two variables.
#[derive(Clone, Debug, PartialEq)]
pub struct Carpet {
    /// Variable on x.
    pub x: usize,
    /// Variable on y.
    pub y: usize,
    /// Points per axis.
    pub resolution: usize,
}

/// A comfort/safety trade-off.
#[derive(Clone, Debug, PartialEq)]
pub struct Pareto {
    /// Comfort measure (body acceleration).
    pub comfort: Measure,
    /// Safety measure (wheel displacement / load).
    pub safety: Measure,
    /// Samples per variable.
    pub points: usize,
}

/// The validated optimisation problem of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimisation {
    /// Design variables.
    pub variables: Vec<Variable>,
    /// Objective.
    pub objective: Objective,
    /// Constraints.
    pub constraints: Vec<Constraint>,
    /// Solver settings.
    pub method: Method,
    /// Carpet, if asked for.
    pub carpet: Option<Carpet>,
    /// Pareto front, if asked for.
    pub pareto: Option<Pareto>,
}

pub(super) struct Context<'a> {
    pub loc: &'a Locator<'a>,
    pub units: crate::units::UnitSystem,
    pub network: &'a Network,
    pub outputs: &'a [Probe],
    pub cases: &'a [crate::model::DampingCase],
    pub decoupled: &'a [DecoupledEstimate],
    pub summary_case: usize,
}

fn span<T>(s: &Spanned<T>) -> Range<usize> {
    s.span()
}

impl Context<'_> {
    fn err<T>(&self, at: Range<usize>, key: &str, msg: impl Into<String>) -> Result<T> {
        Err(self.loc.invalid(at, key, msg))
    }

    fn connector(&self, name: &Spanned<String>, key: &str) -> Result<usize> {
        self.loc.connector(self.network, name, key)
    }

    fn connectors(
        &self,
        names: &[Spanned<String>],
        at: Range<usize>,
        key: &str,
    ) -> Result<Vec<usize>> {
        if names.is_empty() {
            return self.err(at, key, "list at least one connector in `connectors`");
        }
        names.iter().map(|n| self.connector(n, key)).collect()
    }

    fn estimate(&self, name: &Spanned<String>, key: &str) -> Result<usize> {
        self.decoupled
            .iter()
            .position(|d| &d.name == name.get_ref())
            .map_or_else(
                || {
                    let known: Vec<String> = self
                        .decoupled
                        .iter()
                        .map(|d| format!("`{}`", d.name))
                        .collect();
                    self.err(
                        span(name),
                        key,
                        format!(
                            "unknown estimate `{}`; the [[decoupled]] estimates are {}",
                            name.get_ref(),
                            if known.is_empty() {
                                "(none)".to_string()
                            } else {
                                known.join(", ")
                            }
                        ),
                    )
                },
                Ok,
            )
    }

    fn output(&self, name: &Spanned<String>, key: &str) -> Result<usize> {
        self.outputs
            .iter()
            .position(|o| &o.name == name.get_ref())
            .map_or_else(
                || {
                    let known: Vec<String> = self
                        .outputs
                        .iter()
                        .map(|o| format!("`{}`", o.name))
                        .collect();
                    self.err(
                        span(name),
                        key,
                        format!(
                            "unknown output `{}`; the outputs are {}",
                            name.get_ref(),
                            known.join(", ")
                        ),
                    )
                },
                Ok,
            )
    }

    fn band(&self, b: &Spanned<[f64; 2]>, key: &str) -> Result<(f64, f64)> {
        let [lo, hi] = *b.get_ref();
        check_band(lo, hi).or_else(|m| self.err(span(b), key, m))?;
        Ok((lo, hi))
    }

    fn measure(&self, m: &MeasureSpec, key: &str) -> Result<Measure> {
        if key != "objective" {
            if let Some(c) = &m.case {
                return self.err(
                    span(c),
                    &format!("{key}.case"),
                    "the case is set once, in [objective]",
                );
            }
        }
        // The objective defaults to the thesis's: peak body_z over 10–20 Hz.
        let objective = key == "objective";
        let output = match &m.output {
            Some(o) => self.output(o, &format!("{key}.output"))?,
            None if objective => match self.outputs.iter().position(|o| o.name == "body_z") {
                Some(i) => i,
                None => {
                    return self.err(
                        0..0,
                        &format!("{key}.output"),
                        "no output given and the study has no `body_z` output to default to",
                    )
                }
            },
            None => return self.err(0..0, key, "missing field `output`"),
        };
        let kind = match m
            .measure
            .as_ref()
            .map(|s| s.get_ref().as_str())
            .unwrap_or("peak")
        {
            "peak" => MeasureKind::Peak,
            "rms" => MeasureKind::Rms,
            "weighted_rms" => MeasureKind::WeightedRms,
            other => {
                return self.err(
                    m.measure.as_ref().map(span).unwrap_or(0..0),
                    &format!("{key}.measure"),
                    format!(
                        "unknown measure `{other}`: expected \"peak\", \"rms\" or \"weighted_rms\""
                    ),
                )
            }
        };
        let weighting = match &m.weighting {
            None => crate::analysis::comfort::weighting::Weighting::Wk,
            Some(w) => crate::analysis::comfort::weighting::Weighting::parse(w.get_ref())
                .map_or_else(
                    || {
                        self.err(
                            span(w),
                            &format!("{key}.weighting"),
                            format!(
                                "unknown weighting `{}`: expected \"wk\" or \"wd\"",
                                w.get_ref()
                            ),
                        )
                    },
                    Ok,
                )?,
        };
        let road = match (&m.road, kind) {
            (Some(r), MeasureKind::WeightedRms) => Some(self.road(r, &format!("{key}.road"))?),
            (None, MeasureKind::WeightedRms) => {
                return self.err(0..0, key, "measure = \"weighted_rms\" needs a `road = { class, speed_kmh, tyres, wheelbase }`")
            }
            (Some(r), _) => return self.err(span(&r.class), &format!("{key}.road"), "a road is only used by measure = \"weighted_rms\""),
            (None, _) => None,
        };
        if kind == MeasureKind::WeightedRms
            && self.outputs[output].quantity != crate::model::Quantity::Acceleration
        {
            return self.err(
                0..0,
                &format!("{key}.output"),
                format!(
                    "`{}` is not an acceleration: ISO 2631-1 weights accelerations",
                    self.outputs[output].name
                ),
            );
        }
        let band_hz = match &m.band_hz {
            Some(b) => self.band(b, &format!("{key}.band_hz"))?,
            None if objective => (10.0, 20.0),
            None => return self.err(0..0, key, "missing field `band_hz`"),
        };
        let normalise_static = match m.normalise.as_ref().map(|s| s.get_ref().as_str()) {
            None | Some("none") => false,
            Some("static") => true,
            Some(other) => {
                return self.err(
                    m.normalise.as_ref().map(span).unwrap_or(0..0),
                    &format!("{key}.normalise"),
                    format!("unknown normalisation `{other}`: expected \"static\" or \"none\""),
                )
            }
        };
        Ok(Measure {
            output,
            kind,
            band_hz,
            normalise_static,
            weighting,
            road,
        })
    }

    fn road(&self, r: &RoadSpec, key: &str) -> Result<RoadInput> {
        let letter = r.class.get_ref().trim().to_ascii_uppercase();
        let Some(class) = crate::analysis::road::CLASSES
            .iter()
            .position(|c| letter == c.to_string())
        else {
            return self.err(
                span(&r.class),
                &format!("{key}.class"),
                format!(
                    "unknown ISO 8608 class `{}`: expected A to H",
                    r.class.get_ref()
                ),
            );
        };
        let metre = 1.0 / self.units.to_si().length;
        let speed = match (&r.speed_kmh, &r.speed_mph) {
            (Some(v), None) if *v.get_ref() > 0.0 && v.get_ref().is_finite() => {
                v.get_ref() / 3.6 * metre
            }
            (None, Some(v)) if *v.get_ref() > 0.0 && v.get_ref().is_finite() => {
                v.get_ref() * 0.44704 * metre
            }
            (Some(v), None) | (None, Some(v)) => {
                return self.err(span(v), key, "expected a positive finite speed")
            }
            _ => {
                return self.err(
                    span(&r.class),
                    key,
                    "give `speed_kmh` or `speed_mph` (one of them)",
                )
            }
        };
        let names = r.tyres.get_ref();
        if names.is_empty() || names.len() > 2 {
            return self.err(
                span(&r.tyres),
                &format!("{key}.tyres"),
                "list the front tyre, and the rear tyre if any",
            );
        }
        let mut tyres = Vec::new();
        for (i, n) in names.iter().enumerate() {
            let c = self.connector(n, &format!("{key}.tyres"))?;
            let conn = &self.network.connectors[c];
            let to_ground = matches!(conn.b, crate::model::Attachment::Ground)
                && !matches!(conn.a, crate::model::Attachment::Ground);
            if !to_ground {
                return self.err(
                    span(n),
                    &format!("{key}.tyres"),
                    format!(
                        "`{}` must run from a body (`from`) to ground (`to`)",
                        conn.name
                    ),
                );
            }
            let delay = if i == 0 {
                0.0
            } else {
                match &r.wheelbase {
                    Some(w) if *w.get_ref() > 0.0 && w.get_ref().is_finite() => w.get_ref() / speed,
                    Some(w) => {
                        return self.err(
                            span(w),
                            &format!("{key}.wheelbase"),
                            "expected a positive finite wheelbase",
                        )
                    }
                    None => {
                        return self.err(
                            span(&r.tyres),
                            key,
                            "a rear tyre needs `wheelbase` (its delay is wheelbase/speed)",
                        )
                    }
                }
            };
            tyres.push((c, delay));
        }
        Ok(RoadInput {
            class,
            gd_n0: crate::analysis::road::class_gd_n0(class) * metre.powi(3),
            n0: crate::analysis::road::N0 / metre,
            speed,
            tyres,
        })
    }

    fn path(&self, p: &Spanned<String>, key: &str) -> Result<ParameterPath> {
        let parts: Vec<&str> = p.get_ref().split('.').collect();
        let bad = |m: String| self.err(span(p), key, m);
        match parts.as_slice() {
            ["bodies", b, field] => {
                let Some(i) = self.network.body_index(b) else {
                    return bad(format!("unknown body `{b}` in path `{}`", p.get_ref()));
                };
                let kind = &self.network.bodies[i].kind;
                if matches!(kind, crate::model::BodyKind::Flexible(_)) {
                    return bad(format!("`{b}` is a flexible body: vary its mass and stiffness tables in the study instead"));
                }
                if *field == "inertia" && !matches!(kind, crate::model::BodyKind::Rigid { .. }) {
                    return bad(format!("`{b}` is a point mass: it has no pitch inertia"));
                }
                match *field {
                    "mass" => Ok(ParameterPath::BodyMass(i)),
                    "inertia" => Ok(ParameterPath::BodyInertia(i)),
                    f => bad(format!("unknown body parameter `{f}`: expected mass or inertia")),
                }
            }
            ["connectors", c, field] => {
                let Some(i) = self.network.connector_index(c) else {
                    return bad(format!("unknown connector `{c}` in path `{}`", p.get_ref()));
                };
                match *field {
                    "stiffness" => Ok(ParameterPath::Stiffness(i)),
                    "loss_factor" => Ok(ParameterPath::LossFactor(i)),
                    "from_x" => Ok(ParameterPath::FromStation(i)),
                    "to_x" => Ok(ParameterPath::ToStation(i)),
                    f => bad(format!(
                        "unknown connector parameter `{f}`: expected stiffness, loss_factor, from_x or to_x"
                    )),
                }
            }
            _ => bad(format!(
                "expected `bodies.<name>.mass|inertia` or `connectors.<name>.stiffness|loss_factor|from_x|to_x`, found `{}`",
                p.get_ref()
            )),
        }
    }

    fn variable(&self, v: &VariableSpec) -> Result<Variable> {
        let key = format!("variables.{}", v.name.get_ref());
        let at = span(&v.target);
        let target = match v.target.get_ref().as_str() {
            "stiffness_scale" => Target::StiffnessScale(self.connectors(&v.connectors, at, &format!("{key}.connectors"))?),
            "damping" => Target::Damping(self.connectors(&v.connectors, at, &format!("{key}.connectors"))?),
            "added_damping" => Target::AddedDamping(self.connectors(&v.connectors, at, &format!("{key}.connectors"))?),
            "damping_factor" => {
                let Some(e) = &v.estimate else {
                    return self.err(at, &key, "target \"damping_factor\" needs `estimate` (a [[decoupled]] name)");
                };
                let estimate = self.estimate(e, &format!("{key}.estimate"))?;
                let connectors = self.connectors(&v.connectors, at, &format!("{key}.connectors"))?;
                for (c, n) in connectors.iter().zip(&v.connectors) {
                    if !self.decoupled[estimate].connectors.contains(c) {
                        return self.err(span(n), &format!("{key}.connectors"), format!("`{}` is not one of estimate `{}`'s connectors", n.get_ref(), self.decoupled[estimate].name));
                    }
                }
                Target::DampingFactor { estimate, connectors }
            }
            "path" => {
                let Some(p) = &v.path else {
                    return self.err(at, &key, "target \"path\" needs `path`");
                };
                Target::Path(self.path(p, &format!("{key}.path"))?)
            }
            other => {
                return self.err(
                    at,
                    &format!("{key}.target"),
                    format!("unknown target `{other}`: expected stiffness_scale, damping, added_damping, damping_factor or path"),
                )
            }
        };
        let lower = *v.lower.get_ref();
        let upper = *v.upper.get_ref();
        if !lower.is_finite() || !upper.is_finite() {
            return self.err(
                span(&v.lower),
                &format!("{key}.lower"),
                "bounds must be finite",
            );
        }
        if lower >= upper {
            return self.err(
                span(&v.lower),
                &format!("{key}.lower"),
                format!("inverted bounds: lower {lower} is not below upper {upper}"),
            );
        }
        let log = match v
            .scale
            .as_ref()
            .map(|s| s.get_ref().as_str())
            .unwrap_or("linear")
        {
            "linear" => false,
            "log" => {
                if lower <= 0.0 {
                    return self.err(
                        span(&v.lower),
                        &format!("{key}.lower"),
                        "a log-scale variable needs lower > 0",
                    );
                }
                true
            }
            other => {
                return self.err(
                    v.scale.as_ref().map(span).unwrap_or(0..0),
                    &format!("{key}.scale"),
                    format!("unknown scale `{other}`: expected \"linear\" or \"log\""),
                )
            }
        };
        let start = match &v.start {
            Some(s) => {
                let x = *s.get_ref();
                if !(lower..=upper).contains(&x) {
                    return self.err(
                        span(s),
                        &format!("{key}.start"),
                        format!("start {x} is outside the bounds [{lower}, {upper}]"),
                    );
                }
                Some(x)
            }
            None => None,
        };
        let values = match &v.values {
            Some(vals) => {
                let list = vals.get_ref();
                if list.is_empty() {
                    return self.err(span(vals), &format!("{key}.values"), "empty list of values");
                }
                if let Some(x) = list.iter().find(|x| !(lower..=upper).contains(*x)) {
                    return self.err(
                        span(vals),
                        &format!("{key}.values"),
                        format!("value {x} is outside the bounds [{lower}, {upper}]"),
                    );
                }
                Some(list.clone())
            }
            None => None,
        };
        let as_built = match &v.as_built {
            Some(a) if a.get_ref().is_finite() => Some(*a.get_ref()),
            Some(a) => {
                return self.err(
                    span(a),
                    &format!("{key}.as_built"),
                    "expected a finite number",
                )
            }
            None => None,
        };
        Ok(Variable {
            name: v.name.get_ref().clone(),
            target,
            lower,
            upper,
            start,
            log,
            values,
            as_built,
            unit: v.unit.clone(),
        })
    }

    fn constraint(&self, c: &ConstraintSpec) -> Result<Vec<Constraint>> {
        let name = c.name.get_ref().clone();
        let key = format!("constraints.{name}");
        let need = |v: &Option<Spanned<f64>>, field: &str| -> Result<f64> {
            match v {
                Some(x) if x.get_ref().is_finite() => Ok(*x.get_ref()),
                Some(x) => self.err(
                    span(x),
                    &format!("{key}.{field}"),
                    "expected a finite number",
                ),
                None => self.err(span(&c.kind), &key, format!("missing field `{field}`")),
            }
        };
        let band = |c: &ConstraintSpec| -> Result<(f64, f64)> {
            match &c.band_hz {
                Some(b) => self.band(b, &format!("{key}.band_hz")),
                None => self.err(span(&c.kind), &key, "missing field `band_hz`"),
            }
        };
        let positive_limit = |c: &ConstraintSpec| -> Result<f64> {
            let l = need(&c.limit, "limit")?;
            if l <= 0.0 {
                return self.err(
                    c.limit.as_ref().map(span).unwrap_or(0..0),
                    &format!("{key}.limit"),
                    "the limit must be > 0",
                );
            }
            Ok(l)
        };
        match c.kind.get_ref().as_str() {
            "engine_travel" | "connector_deflection" | "tyre_load" => {
                let connectors = self.connectors(&c.connectors, span(&c.kind), &format!("{key}.connectors"))?;
                let band_hz = band(c)?;
                let limit = positive_limit(c)?;
                let force = c.kind.get_ref() == "tyre_load";
                Ok(connectors
                    .iter()
                    .map(|&j| {
                        let conn = &self.network.connectors[j];
                        Constraint {
                            name: if connectors.len() == 1 { name.clone() } else { format!("{name}.{}", conn.name) },
                            kind: ConstraintKind::Response {
                                probe: Probe {
                                    name: format!("{}_deflection", conn.name),
                                    target: crate::model::ProbeTarget::Relative(conn.a, conn.b),
                                    quantity: crate::model::Quantity::Displacement,
                                },
                                factor: if force { conn.stiffness } else { 1.0 },
                                band_hz,
                                limit,
                            },
                        }
                    })
                    .collect())
            }
            "output" => {
                let Some(o) = &c.output else {
                    return self.err(span(&c.kind), &key, "missing field `output`");
                };
                let output = self.output(o, &format!("{key}.output"))?;
                Ok(vec![Constraint {
                    name,
                    kind: ConstraintKind::Response {
                        probe: self.outputs[output].clone(),
                        factor: 1.0,
                        band_hz: band(c)?,
                        limit: positive_limit(c)?,
                    },
                }])
            }
            "damping_factor" => {
                let Some(e) = &c.estimate else {
                    return self.err(span(&c.kind), &key, "missing field `estimate`");
                };
                let estimate = self.estimate(e, &format!("{key}.estimate"))?;
                let min = c.min.as_ref().map(|_| need(&c.min, "min")).transpose()?;
                let max = c.max.as_ref().map(|_| need(&c.max, "max")).transpose()?;
                if min.is_none() && max.is_none() {
                    return self.err(span(&c.kind), &key, "give `min`, `max` or both");
                }
                if let (Some(a), Some(b)) = (min, max) {
                    if a >= b {
                        return self.err(c.min.as_ref().map(span).unwrap_or(0..0), &format!("{key}.min"), format!("inverted range: min {a} ≥ max {b}"));
                    }
                }
                Ok(vec![Constraint { name, kind: ConstraintKind::DampingFactor { estimate, min, max } }])
            }
            "isolation" => {
                let Some(e) = &c.estimate else {
                    return self.err(span(&c.kind), &key, "missing field `estimate`");
                };
                let estimate = self.estimate(e, &format!("{key}.estimate"))?;
                let idle_hz = need(&c.idle_hz, "idle_hz")?;
                let ratio = c.ratio.as_ref().map(|_| need(&c.ratio, "ratio")).transpose()?.unwrap_or(0.7);
                if idle_hz <= 0.0 || ratio <= 0.0 {
                    return self.err(span(&c.kind), &key, "idle_hz and ratio must be > 0");
                }
                Ok(vec![Constraint { name, kind: ConstraintKind::Isolation { estimate, idle_hz, ratio } }])
            }
            other => self.err(
                span(&c.kind),
                &format!("{key}.kind"),
                format!("unknown constraint kind `{other}`: expected engine_travel, connector_deflection, tyre_load, output, damping_factor or isolation"),
            ),
        }
    }

    fn algorithm(&self, s: &Spanned<String>, key: &str) -> Result<Algorithm> {
        Algorithm::parse(s.get_ref()).map_or_else(
            || {
                self.err(
                    span(s),
                    key,
                    format!(
                        "unknown algorithm `{}`: expected sqp, nelder-mead, particle-swarm or grid",
                        s.get_ref()
                    ),
                )
            },
            Ok,
        )
    }

    fn variable_ref(&self, vars: &[Variable], s: &Spanned<String>, key: &str) -> Result<usize> {
        vars.iter()
            .position(|v| &v.name == s.get_ref())
            .map_or_else(
                || self.err(span(s), key, format!("unknown variable `{}`", s.get_ref())),
                Ok,
            )
    }

    pub(super) fn validate(&self, raw: &RawOptimisation) -> Result<Option<Optimisation>> {
        if raw.variables.is_empty() {
            if raw.objective.is_some()
                || !raw.constraints.is_empty()
                || raw.carpet.is_some()
                || raw.pareto.is_some()
            {
                return self.err(
                    0..0,
                    "variables",
                    "an optimisation needs at least one [[variables]] entry",
                );
            }
            return Ok(None);
        }
        let mut seen = HashSet::new();
        let mut variables = Vec::new();
        for (i, v) in raw.variables.iter().enumerate() {
            if !seen.insert(v.name.get_ref().clone()) {
                return self.err(
                    span(&v.name),
                    &format!("variables[{i}].name"),
                    format!("`{}` is defined twice", v.name.get_ref()),
                );
            }
            variables.push(self.variable(v)?);
        }
        let Some(obj) = raw.objective else {
            return self.err(
                0..0,
                "objective",
                "missing [objective] section (output, band_hz)",
            );
        };
        let case = match &obj.case {
            Some(c) => self
                .cases
                .iter()
                .position(|k| &k.name == c.get_ref())
                .map_or_else(
                    || {
                        let known: Vec<String> =
                            self.cases.iter().map(|k| format!("`{}`", k.name)).collect();
                        self.err(
                            span(c),
                            "objective.case",
                            format!(
                                "unknown case `{}`; the cases are {}",
                                c.get_ref(),
                                known.join(", ")
                            ),
                        )
                    },
                    Ok,
                )?,
            None => self.summary_case,
        };
        let objective = Objective {
            measure: self.measure(obj, "objective")?,
            case,
        };
        let mut seen = HashSet::new();
        let mut constraints = Vec::new();
        for c in raw.constraints {
            if !seen.insert(c.name.get_ref().clone()) {
                return self.err(
                    span(&c.name),
                    "constraints.name",
                    format!("`{}` is defined twice", c.name.get_ref()),
                );
            }
            constraints.extend(self.constraint(c)?);
        }
        let method = match raw.method {
            Some(m) => {
                let algorithm = match &m.algorithm {
                    Some(a) => self.algorithm(a, "method.algorithm")?,
                    None => Algorithm::Sqp,
                };
                let tolerance = match &m.tolerance {
                    Some(t) if t.get_ref().is_finite() && *t.get_ref() > 0.0 => *t.get_ref(),
                    Some(t) => {
                        return self.err(
                            span(t),
                            "method.tolerance",
                            "expected a positive tolerance",
                        )
                    }
                    None => 1e-4,
                };
                let max_iterations = match &m.max_iterations {
                    Some(n) if *n.get_ref() >= 1 => *n.get_ref() as usize,
                    Some(n) => {
                        return self.err(span(n), "method.max_iterations", "expected at least 1")
                    }
                    None => 100,
                };
                let seed = match &m.seed {
                    Some(s) if *s.get_ref() >= 0 => *s.get_ref() as u64,
                    Some(s) => return self.err(span(s), "method.seed", "expected a seed ≥ 0"),
                    None => 1968,
                };
                let cross_checks = m
                    .cross_checks
                    .iter()
                    .map(|c| self.algorithm(c, "method.cross_checks"))
                    .collect::<Result<Vec<_>>>()?;
                Method {
                    algorithm,
                    tolerance,
                    max_iterations,
                    seed,
                    cross_checks,
                }
            }
            None => Method {
                algorithm: Algorithm::Sqp,
                tolerance: 1e-4,
                max_iterations: 100,
                seed: 1968,
                cross_checks: Vec::new(),
            },
        };
        if method.algorithm == Algorithm::Grid || method.cross_checks.contains(&Algorithm::Grid) {
            if let Some((i, _)) = variables
                .iter()
                .enumerate()
                .find(|(_, v)| v.values.is_none())
            {
                return self.err(
                    span(&raw.variables[i].name),
                    &format!("variables.{}.values", variables[i].name),
                    "the grid method needs `values` on every variable",
                );
            }
        }
        let carpet = match raw.carpet {
            Some(c) => {
                let x = self.variable_ref(&variables, &c.x, "carpet.x")?;
                let y = self.variable_ref(&variables, &c.y, "carpet.y")?;
                if x == y {
                    return self.err(
                        span(&c.y),
                        "carpet.y",
                        "carpet axes must be two different variables",
                    );
                }
                let resolution = match &c.resolution {
                    Some(r) if (2..=400).contains(r.get_ref()) => *r.get_ref() as usize,
                    Some(r) => {
                        return self.err(
                            span(r),
                            "carpet.resolution",
                            "expected 2 to 400 points per axis",
                        )
                    }
                    None => 25,
                };
                Some(Carpet { x, y, resolution })
            }
            None => None,
        };
        let pareto = match raw.pareto {
            Some(p) => {
                let points = match &p.points {
                    Some(n) if (2..=2000).contains(n.get_ref()) => *n.get_ref() as usize,
                    Some(n) => {
                        return self.err(span(n), "pareto.points", "expected 2 to 2000 points")
                    }
                    None => 41,
                };
                Some(Pareto {
                    comfort: self.measure(&p.comfort, "pareto.comfort")?,
                    safety: self.measure(&p.safety, "pareto.safety")?,
                    points,
                })
            }
            None => None,
        };
        Ok(Some(Optimisation {
            variables,
            objective,
            constraints,
            method,
            carpet,
            pareto,
        }))
    }
}

// ---------- derived quantities and Den Hartog's absorber ----------

/// An operand of a derived quantity: another quantity's name or a number.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Operand {
    /// A computed quantity, by name.
    Name(String),
    /// A literal number.
    Number(f64),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DerivedSpec {
    name: Spanned<String>,
    op: Spanned<String>,
    of: Spanned<Vec<Operand>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DenHartogSpec {
    main: Spanned<String>,
    absorber: Spanned<String>,
    main_spring: Spanned<String>,
    absorber_spring: Spanned<String>,
}

/// How a derived quantity combines its operands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DerivedOp {
    /// a / b.
    Ratio,
    /// a · b · …
    Product,
    /// (a + b + …)/n.
    Mean,
    /// (a · b · …)^(1/n).
    GeometricMean,
}

/// A quantity computed from others (A.3: comfort factor = best comfort rate / V3 crit.b).
#[derive(Clone, Debug, PartialEq)]
pub struct Derived {
    /// Its name, usable by seeds and later derived quantities.
    pub name: String,
    /// The operation.
    pub op: DerivedOp,
    /// Operands, resolved when the quantities are known.
    pub operands: Vec<Operand>,
    /// 1-based line and column, for errors.
    pub location: (usize, usize),
}

impl Derived {
    /// Evaluate against known quantities; Err names the missing operand.
    pub fn evaluate(
        &self,
        known: &std::collections::BTreeMap<String, f64>,
    ) -> std::result::Result<f64, String> {
        let vals = self
            .operands
            .iter()
            .map(|o| match o {
                Operand::Number(x) => Ok(*x),
                Operand::Name(n) => known.get(n).copied().ok_or_else(|| n.clone()),
            })
            .collect::<std::result::Result<Vec<f64>, String>>()?;
        let n = vals.len() as f64;
        Ok(match self.op {
            DerivedOp::Ratio => vals[0] / vals[1],
            DerivedOp::Product => vals.iter().product(),
            DerivedOp::Mean => vals.iter().sum::<f64>() / n,
            DerivedOp::GeometricMean => vals.iter().product::<f64>().powf(1.0 / n),
        })
    }
}

/// Den Hartog's damped absorber (A.4): a main mass on its spring with an absorber mass on
/// another spring and damper.
#[derive(Clone, Debug, PartialEq)]
pub struct DenHartog {
    /// Main mass (m7, the body's front end).
    pub main: usize,
    /// Absorber mass (m1, the engine).
    pub absorber: usize,
    /// The main mass's spring to ground.
    pub main_spring: usize,
    /// The absorber's spring and damper (the engine mounts).
    pub absorber_spring: usize,
}

impl Context<'_> {
    pub(super) fn derived(&self, specs: &[DerivedSpec]) -> Result<Vec<Derived>> {
        let mut seen = HashSet::new();
        specs
            .iter()
            .map(|d| {
                let key = format!("derived.{}", d.name.get_ref());
                if !seen.insert(d.name.get_ref().clone()) {
                    return self.err(span(&d.name), &key, "defined twice");
                }
                let op = match d.op.get_ref().as_str() {
                    "ratio" => DerivedOp::Ratio,
                    "product" => DerivedOp::Product,
                    "mean" => DerivedOp::Mean,
                    "geometric_mean" => DerivedOp::GeometricMean,
                    other => {
                        return self.err(
                            span(&d.op),
                            &format!("{key}.op"),
                            format!(
                            "unknown op `{other}`: expected ratio, product, mean or geometric_mean"
                        ),
                        )
                    }
                };
                let n = d.of.get_ref().len();
                if (op == DerivedOp::Ratio && n != 2) || n == 0 {
                    return self.err(
                        span(&d.of),
                        &format!("{key}.of"),
                        "ratio takes exactly two operands; the others at least one",
                    );
                }
                Ok(Derived {
                    name: d.name.get_ref().clone(),
                    op,
                    operands: d.of.get_ref().clone(),
                    location: self.loc.line_column(span(&d.name).start),
                })
            })
            .collect()
    }

    pub(super) fn den_hartog(&self, d: &DenHartogSpec) -> Result<DenHartog> {
        let body = |s: &Spanned<String>, key: &str| self.loc.body(self.network, s, key);
        Ok(DenHartog {
            main: body(&d.main, "den_hartog.main")?,
            absorber: body(&d.absorber, "den_hartog.absorber")?,
            main_spring: self.connector(&d.main_spring, "den_hartog.main_spring")?,
            absorber_spring: self.connector(&d.absorber_spring, "den_hartog.absorber_spring")?,
        })
    }
}
