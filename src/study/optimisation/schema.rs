//! The optimisation sections as written: serde structs with the file's spans, read by
//! `super::validate` (and `super::measure`, `super::derived`) into the problem types of
//! [`crate::optimise::problem`]. Nothing here is checked beyond its TOML type.

use serde::Deserialize;
use toml::Spanned;

use crate::optimise::problem::{Algorithm, MeasureKind};

/// An operand of a derived quantity: another quantity's name or a number.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Operand {
    /// A computed quantity, by name.
    Name(String),
    /// A literal number.
    Number(f64),
}

/// `target` of a `[[variables]]` entry: what the variable drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum TargetSpec {
    StiffnessScale,
    Damping,
    AddedDamping,
    DampingFactor,
    Path,
    SeriesStiffness,
}

/// `scale` of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum ScaleSpec {
    Linear,
    Log,
}

/// `kind` of a `[[constraints]]` entry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum ConstraintKindSpec {
    EngineTravel,
    ConnectorDeflection,
    TyreLoad,
    Output,
    DampingFactor,
    Isolation,
}

/// `measure` of the objective or a Pareto axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum MeasureKindSpec {
    Peak,
    Rms,
    WeightedRms,
}

impl From<MeasureKindSpec> for MeasureKind {
    fn from(m: MeasureKindSpec) -> Self {
        match m {
            MeasureKindSpec::Peak => MeasureKind::Peak,
            MeasureKindSpec::Rms => MeasureKind::Rms,
            MeasureKindSpec::WeightedRms => MeasureKind::WeightedRms,
        }
    }
}

/// `algorithm` and `cross_checks` of `[method]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum AlgorithmSpec {
    Sqp,
    NelderMead,
    ParticleSwarm,
    Grid,
}

impl From<AlgorithmSpec> for Algorithm {
    fn from(a: AlgorithmSpec) -> Self {
        match a {
            AlgorithmSpec::Sqp => Algorithm::Sqp,
            AlgorithmSpec::NelderMead => Algorithm::NelderMead,
            AlgorithmSpec::ParticleSwarm => Algorithm::ParticleSwarm,
            AlgorithmSpec::Grid => Algorithm::Grid,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct VariableSpec {
    pub(crate) name: Spanned<String>,
    pub(crate) target: Spanned<TargetSpec>,
    #[serde(default)]
    pub(crate) connectors: Vec<Spanned<String>>,
    pub(crate) estimate: Option<Spanned<String>>,
    pub(crate) path: Option<Spanned<String>>,
    pub(crate) lower: Spanned<f64>,
    pub(crate) upper: Spanned<f64>,
    pub(crate) start: Option<Spanned<f64>>,
    pub(crate) scale: Option<Spanned<ScaleSpec>>,
    pub(crate) values: Option<Spanned<Vec<f64>>>,
    pub(crate) as_built: Option<Spanned<f64>>,
    #[serde(default)]
    pub(crate) unit: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MeasureSpec {
    pub(crate) output: Option<Spanned<String>>,
    pub(crate) measure: Option<Spanned<MeasureKindSpec>>,
    pub(crate) band_hz: Option<Spanned<crate::study::band::BandHz>>,
    #[serde(default)]
    pub(crate) normalise: Option<Spanned<String>>,
    /// For `measure = "weighted_rms"`: ISO 2631-1 weighting, `wk` (default) or `wd`.
    pub(crate) weighting: Option<Spanned<String>>,
    /// For `measure = "weighted_rms"`: the ISO 8608 road the car drives over.
    pub(crate) road: Option<RoadSpec>,
    /// Only in `[objective]`: the design case.
    pub(crate) case: Option<Spanned<String>>,
    /// The load case the response is to (default `excitation`, the `[excitation]`).
    pub(crate) load_case: Option<Spanned<String>>,
    /// Only on a `[pareto]` measure: its name on the front's axis and in pareto.csv.
    pub(crate) name: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RoadSpec {
    pub(crate) class: Spanned<String>,
    pub(crate) speed_kmh: Option<Spanned<f64>>,
    pub(crate) speed_mph: Option<Spanned<f64>>,
    pub(crate) tyres: Spanned<Vec<Spanned<String>>>,
    pub(crate) wheelbase: Option<Spanned<f64>>,
}

/// `[objective]`: a measure plus the design case.
pub(crate) type ObjectiveSpec = MeasureSpec;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ConstraintSpec {
    pub(crate) name: Spanned<String>,
    pub(crate) kind: Spanned<ConstraintKindSpec>,
    #[serde(default)]
    pub(crate) connectors: Vec<Spanned<String>>,
    pub(crate) output: Option<Spanned<String>>,
    pub(crate) estimate: Option<Spanned<String>>,
    pub(crate) band_hz: Option<Spanned<crate::study::band::BandHz>>,
    pub(crate) limit: Option<Spanned<f64>>,
    /// The limit as a ratio of the as-built design's value (1.0: no worse than as built).
    pub(crate) limit_relative_to_as_built: Option<Spanned<f64>>,
    /// The limit as a margin in dB (20 log10) on the as-built design's value.
    pub(crate) limit_relative_to_as_built_db: Option<Spanned<f64>>,
    /// For response constraints: `peak` (default) or `rms` over the band.
    pub(crate) measure: Option<Spanned<MeasureKindSpec>>,
    pub(crate) min: Option<Spanned<f64>>,
    pub(crate) max: Option<Spanned<f64>>,
    pub(crate) idle_hz: Option<Spanned<f64>>,
    pub(crate) ratio: Option<Spanned<f64>>,
    /// For response constraints: the load case (default `excitation`).
    pub(crate) load_case: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MethodSpec {
    pub(crate) algorithm: Option<Spanned<AlgorithmSpec>>,
    pub(crate) tolerance: Option<Spanned<f64>>,
    pub(crate) max_iterations: Option<Spanned<i64>>,
    pub(crate) seed: Option<Spanned<i64>>,
    pub(crate) starts: Option<Spanned<i64>>,
    pub(crate) max_starts: Option<Spanned<i64>>,
    #[serde(default)]
    pub(crate) cross_checks: Vec<Spanned<AlgorithmSpec>>,
}

/// One `[[carpet]]`: a measure over two variables, the others held at the optimum or
/// re-optimised.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CarpetSpec {
    pub(crate) x: Spanned<String>,
    pub(crate) y: Spanned<String>,
    pub(crate) resolution: Option<Spanned<i64>>,
    /// The measure drawn (default: the objective).
    pub(crate) of: Option<MeasureSpec>,
    /// `"slice"` (default: the other variables held at the optimum) or `"reoptimise"`.
    pub(crate) mode: Option<Spanned<String>>,
}

/// `[pareto]`: the exact front of two named measures.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ParetoSpec {
    pub(crate) first: Spanned<MeasureSpec>,
    pub(crate) second: Spanned<MeasureSpec>,
    pub(crate) points: Option<Spanned<i64>>,
}

/// The optimisation part of the raw study file.
#[derive(Debug, Default)]
pub(crate) struct RawOptimisation<'a> {
    pub(crate) variables: &'a [VariableSpec],
    pub(crate) objective: Option<&'a ObjectiveSpec>,
    pub(crate) constraints: &'a [ConstraintSpec],
    pub(crate) method: Option<&'a MethodSpec>,
    pub(crate) carpets: &'a [CarpetSpec],
    pub(crate) pareto: Option<&'a ParetoSpec>,
    pub(crate) robust: Option<&'a super::robust::RobustSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DerivedSpec {
    pub(crate) name: Spanned<String>,
    pub(crate) op: Spanned<String>,
    pub(crate) of: Spanned<Vec<Operand>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DenHartogSpec {
    pub(crate) main: Spanned<String>,
    pub(crate) absorber: Spanned<String>,
    pub(crate) main_spring: Spanned<String>,
    pub(crate) absorber_spring: Spanned<String>,
}
