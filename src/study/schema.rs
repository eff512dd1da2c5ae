//! The study file as written: serde types that mirror the TOML, with spans kept on every
//! value that validation may need to point at. Nothing here checks meaning; `validate` does.
//!
//! Neighbours: uses `study::optimisation`, `study::schema_shake`, `study::simulation`, `units`;
//! used by `study::validate`, `study::validate_bodies`, `study::validate_network`,
//! `study::validate_shake`, `study::validator`.

use std::collections::BTreeMap;
use std::fmt;

use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer};
use toml::Spanned;

pub use super::schema_shake::{
    AbsorberSpec, FrequencyShiftSpec, MobilityReductionSpec, ModeRowSpec, ModeSpec, ShapeSpec,
    StiffnessFitSpec,
};
use crate::units::UnitSystem;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    pub study: StudySection,
    #[serde(default)]
    pub bodies: Vec<BodySpec>,
    #[serde(default)]
    pub connectors: Vec<ConnectorSpec>,
    #[serde(default)]
    pub cases: Vec<CaseSpec>,
    pub excitation: ExcitationSpec,
    /// Further excitations beside `[excitation]` (engine orders, moments …).
    #[serde(default)]
    pub load_cases: Vec<LoadCaseSpec>,
    #[serde(default)]
    pub outputs: Vec<OutputSpec>,
    pub frequency: Option<FrequencySpec>,
    pub summary: Option<SummarySpec>,
    #[serde(default)]
    pub decoupled: Vec<DecoupledSpec>,
    #[serde(default)]
    pub bounce_pitch: Vec<BouncePitchSpec>,
    #[serde(default)]
    pub seeds: Vec<SeedSpec>,
    #[serde(default)]
    pub variables: Vec<super::optimisation::VariableSpec>,
    pub objective: Option<super::optimisation::ObjectiveSpec>,
    #[serde(default)]
    pub constraints: Vec<super::optimisation::ConstraintSpec>,
    pub method: Option<super::optimisation::MethodSpec>,
    pub carpet: Option<super::optimisation::CarpetSpec>,
    pub pareto: Option<super::optimisation::ParetoSpec>,
    #[serde(default)]
    pub derived: Vec<super::optimisation::DerivedSpec>,
    pub den_hartog: Option<super::optimisation::DenHartogSpec>,
    #[serde(default)]
    pub frequency_shift: Vec<FrequencyShiftSpec>,
    #[serde(default)]
    pub absorber: Vec<AbsorberSpec>,
    #[serde(default)]
    pub dynamic_stiffness_fit: Vec<StiffnessFitSpec>,
    #[serde(default)]
    pub mode_table: Vec<ModeRowSpec>,
    pub mobility_reduction: Option<MobilityReductionSpec>,
    /// Time-domain runs (`optimise simulate`).
    pub simulation: Option<super::simulation::SimulationSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySection {
    pub name: String,
    pub units: UnitSystem,
    #[serde(default)]
    pub description: String,
    /// Remarks on the source (where the thesis slips …), printed in reports.
    #[serde(default)]
    pub notes: Vec<String>,
    /// A rigid-body study of the same car, compared against in summary and frf.
    pub rigid_counterpart: Option<Spanned<String>>,
    /// The marker of the as-built design in plots (`"as built (thesis)"` for the thesis car).
    pub as_built_label: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum BodyKindSpec {
    Rigid,
    Point,
    Beam,
    Modal,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    pub name: Spanned<String>,
    pub kind: BodyKindSpec,
    pub mass: Option<Spanned<f64>>,
    /// A weight in the study's force unit, turned into mass with standard gravity.
    pub weight: Option<Spanned<f64>>,
    pub inertia: Option<Spanned<f64>>,
    /// Bending modes of a `kind = "modal"` body.
    #[serde(default)]
    pub modes: Vec<ModeSpec>,
    /// Node stations of a `kind = "beam"` body, ascending.
    pub stations: Option<Spanned<Vec<f64>>>,
    /// μ of a beam: one value, one per element, or one per station.
    pub mass_per_length: Option<Spanned<Parallel>>,
    /// EI of a beam: one value, one per element, or one per station.
    pub bending_stiffness: Option<Spanned<Parallel>>,
    /// Concentrated masses at a beam's nodes (§8.1).
    pub node_masses: Option<Spanned<Vec<f64>>>,
    /// Concentrated rotary inertias at a beam's nodes (§8.1).
    pub node_inertias: Option<Spanned<Vec<f64>>>,
    /// `"consistent"` (default) or `"lumped"`.
    pub mass_matrix: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConnectorSpec {
    pub name: Spanned<String>,
    pub from: Spanned<String>,
    pub from_x: Option<Spanned<f64>>,
    pub to: Spanned<String>,
    pub to_x: Option<Spanned<f64>>,
    pub stiffness: Option<Spanned<Parallel>>,
    /// Alternative to `stiffness`: the frequency of the `from` body alone on this connector.
    pub natural_frequency_hz: Option<Spanned<f64>>,
    pub damping: Option<Spanned<RateSpec>>,
    pub loss_factor: Option<Spanned<f64>>,
    /// Dynamic-to-static stiffness ratio of a rubber element: k_dyn = ratio · k.
    pub dynamic_to_static: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    pub name: Spanned<String>,
    #[serde(default)]
    pub description: String,
    #[serde(default)]
    pub damping: BTreeMap<String, Spanned<RateSpec>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExcitationSpec {
    pub force: Spanned<f64>,
    pub body: Spanned<String>,
    pub x: Option<Spanned<f64>>,
}

/// One `[[load_cases]]` entry: a force (or pitch moment) `force · (f / reference_hz)^exponent`,
/// or with `kind = "road"` the tyres' ground ends moved by one road profile (§8.1).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadCaseSpec {
    pub name: Spanned<String>,
    #[serde(default)]
    pub description: String,
    /// `"force"` (default) or `"road"`.
    pub kind: Option<Spanned<String>>,
    pub body: Option<Spanned<String>>,
    pub x: Option<Spanned<f64>>,
    /// `"z"` (default, a force) or `"pitch"` (a moment).
    pub dof: Option<Spanned<String>>,
    pub force: Option<Spanned<f64>>,
    /// Road: the grounded connectors (tyres) the profile moves, first-met first (the key of
    /// the road-ride measure's `road = { tyres = [...] }` too).
    pub tyres: Option<Spanned<Vec<Spanned<String>>>>,
    /// Road: forward speed, mile/h or km/h (one of the two).
    pub speed_mph: Option<Spanned<f64>>,
    pub speed_kmh: Option<Spanned<f64>>,
    /// Road: distance from the first tyre to the last, the study's length unit.
    pub wheelbase: Option<Spanned<f64>>,
    pub reference_hz: Option<Spanned<f64>>,
    pub exponent: Option<Spanned<f64>>,
    /// Engine order (2 for a four-cylinder's secondary force) with `rpm`.
    pub order: Option<Spanned<f64>>,
    /// Idle and maximum engine speed, rev/min.
    pub rpm: Option<Spanned<Vec<f64>>>,
}

#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum QuantitySpec {
    Displacement,
    Velocity,
    Acceleration,
    Force,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    pub name: Spanned<String>,
    /// The body a motion output looks at (not for `quantity = "force"`).
    pub body: Option<Spanned<String>>,
    /// The connectors whose forces a `quantity = "force"` output sums.
    pub connectors: Option<Spanned<Vec<Spanned<String>>>>,
    pub dof: Option<Spanned<String>>,
    pub x: Option<Spanned<f64>>,
    pub relative_to: Option<Spanned<String>>,
    pub relative_x: Option<Spanned<f64>>,
    pub quantity: Option<QuantitySpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrequencySpec {
    /// `"thesis"` for the A.1.3 grid.
    pub grid: Option<Spanned<String>>,
    pub start_hz: Option<Spanned<f64>>,
    pub stop_hz: Option<Spanned<f64>>,
    pub points: Option<Spanned<i64>>,
    pub spacing: Option<Spanned<String>>,
    pub values_hz: Option<Spanned<Vec<f64>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SummarySpec {
    pub damping_case: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DecoupledSpec {
    pub name: Spanned<String>,
    pub bodies: Spanned<Vec<Spanned<String>>>,
    pub connectors: Spanned<Vec<Spanned<String>>>,
    pub critical_for: Option<Spanned<String>>,
    #[serde(default)]
    pub source: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BouncePitchSpec {
    pub name: Spanned<String>,
    pub body: Spanned<String>,
    #[serde(default)]
    pub add_masses: Vec<Spanned<String>>,
    pub connectors: Spanned<Vec<Spanned<String>>>,
    #[serde(default)]
    pub source: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeedSpec {
    pub quantity: Spanned<String>,
    pub value: Spanned<f64>,
    pub source: String,
    #[serde(default)]
    pub note: String,
}

/// A rate written as one number or as the parts of elements in parallel (`[2720, 534]` for
/// k1 + k2), so a study can carry the thesis's figures unsummed.
#[derive(Debug, Clone, PartialEq)]
pub struct Parallel {
    pub parts: Vec<f64>,
}

impl Parallel {
    pub fn total(&self) -> f64 {
        self.parts.iter().sum()
    }
}

struct ParallelVisitor;

impl<'de> Visitor<'de> for ParallelVisitor {
    type Value = Parallel;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a number or an array of numbers (elements in parallel)")
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Parallel, E> {
        Ok(Parallel {
            parts: vec![v as f64],
        })
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Parallel, E> {
        Ok(Parallel {
            parts: vec![v as f64],
        })
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Parallel, E> {
        Ok(Parallel { parts: vec![v] })
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Parallel, A::Error> {
        let mut parts = Vec::new();
        while let Some(v) = seq.next_element::<f64>()? {
            parts.push(v);
        }
        if parts.is_empty() {
            return Err(de::Error::invalid_length(0, &self));
        }
        Ok(Parallel { parts })
    }
}

impl<'de> Deserialize<'de> for Parallel {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(ParallelVisitor)
    }
}

/// A viscous rate: a number, parts in parallel, or a rate that switches below a frequency
/// (`{ rate = 19.64, below_hz = 3, rate_below = 15 }`, §3.8.2).
#[derive(Debug, Clone, PartialEq)]
pub struct RateSpec {
    pub rate: Parallel,
    pub below_hz: Option<f64>,
    pub rate_below: Option<f64>,
    /// k_b of the rubber end bushes the damper acts through (a Maxwell element, A.5).
    pub series_stiffness: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RateTable {
    rate: Parallel,
    below_hz: Option<f64>,
    rate_below: Option<f64>,
    series_stiffness: Option<f64>,
}

struct RateVisitor;

impl<'de> Visitor<'de> for RateVisitor {
    type Value = RateSpec;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(
            "a damping rate: a number, an array of numbers in parallel, \
             or a table { rate, below_hz, rate_below, series_stiffness }",
        )
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<RateSpec, E> {
        Ok(RateSpec::plain(ParallelVisitor.visit_i64(v)?))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<RateSpec, E> {
        Ok(RateSpec::plain(ParallelVisitor.visit_u64(v)?))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<RateSpec, E> {
        Ok(RateSpec::plain(ParallelVisitor.visit_f64(v)?))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<RateSpec, A::Error> {
        Ok(RateSpec::plain(ParallelVisitor.visit_seq(seq)?))
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<RateSpec, A::Error> {
        let s = RateTable::deserialize(de::value::MapAccessDeserializer::new(map))?;
        Ok(RateSpec {
            rate: s.rate,
            below_hz: s.below_hz,
            rate_below: s.rate_below,
            series_stiffness: s.series_stiffness,
        })
    }
}

impl RateSpec {
    fn plain(rate: Parallel) -> Self {
        RateSpec {
            rate,
            below_hz: None,
            rate_below: None,
            series_stiffness: None,
        }
    }
}

impl<'de> Deserialize<'de> for RateSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(RateVisitor)
    }
}
