//! The study file as written, for the flexible-body and 'shake' parts (thesis §5.2, §8.1,
//! A.2.6, A.4): beam and modal body tables, and the summary sections that compare the
//! thesis's Tables 5.1 and 5.2 and its absorber arithmetic. Meaning is checked in
//! `validate_shake`.
//!
//! Neighbours: uses nothing else in the crate; used by `study::schema`.

use serde::Deserialize;
use toml::Spanned;

/// One bending mode of a `kind = "modal"` body.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModeSpec {
    pub frequency_hz: Spanned<f64>,
    /// m_eff at `at_x`: scales the shape so φ(at_x) = 1/√m_eff.
    pub effective_mass: Option<Spanned<f64>>,
    pub at_x: Option<Spanned<f64>>,
    pub shape: Spanned<ShapeSpec>,
    /// Which free-free bending mode (`shape = "free_free"`), 1-based.
    pub order: Option<Spanned<i64>>,
    /// Length of the uniform free-free beam (`shape = "free_free"`), centred on the c.g.
    pub length: Option<Spanned<f64>>,
}

/// A mode shape: a named analytic shape or `[[x, φ], …]`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub enum ShapeSpec {
    Named(String),
    Table(Vec<(f64, f64)>),
}

/// `[[frequency_shift]]`: A.2.6's effective foundation mass from a frequency shift.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrequencyShiftSpec {
    pub name: Spanned<String>,
    /// The mass on its springs (m1).
    pub mass: Spanned<f64>,
    /// Its frequency on a rigid foundation (11.7 Hz).
    pub rigid_hz: Spanned<f64>,
    /// The frequency measured on the non-rigid foundation (15 Hz).
    pub measured_hz: Spanned<f64>,
    #[serde(default)]
    pub source: String,
}

/// `[[absorber]]`: Den Hartog's optimum tuning and damping (A.4(1), A.4(5)).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AbsorberSpec {
    pub name: Spanned<String>,
    /// The absorber mass (m1).
    pub absorber_mass: Spanned<f64>,
    /// The main mass (m7).
    pub main_mass: Spanned<f64>,
    /// The main mass's natural frequency (the 'shake' frequency w7).
    pub main_hz: Spanned<f64>,
    #[serde(default)]
    pub source: String,
}

/// `[[dynamic_stiffness_fit]]`: the dynamic-to-static ratio on some connectors that puts
/// the mode dominated by `dof` at `target_hz`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StiffnessFitSpec {
    pub name: Spanned<String>,
    pub connectors: Spanned<Vec<Spanned<String>>>,
    pub dof: Spanned<String>,
    pub target_hz: Spanned<f64>,
    #[serde(default)]
    pub source: String,
}

/// `[[mode_table]]`: one row of a Table 5.1-style comparison of natural frequencies.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModeRowSpec {
    pub mode: String,
    /// The DOFs whose summed kinetic-energy share claims a mode for this row.
    pub dofs: Spanned<Vec<Spanned<String>>>,
    #[serde(default)]
    pub experimental: String,
    #[serde(default)]
    pub decoupled: String,
    #[serde(default)]
    pub coupled: String,
    #[serde(default)]
    pub damped_coupled: String,
}

/// `[mobility_reduction]`: a Table 5.2-style % decrease of an output's peaks between cases.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MobilityReductionSpec {
    pub output: Spanned<String>,
    pub from_case: Spanned<String>,
    pub to_case: Spanned<String>,
    pub rows: Vec<ReductionRowSpec>,
}

/// One row of `[mobility_reduction]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReductionRowSpec {
    pub mode: Spanned<String>,
    /// A fixed band [lo, hi] Hz …
    pub band_hz: Option<Spanned<super::band::BandHz>>,
    /// … or the band ±`relative_band` around the undamped mode with the largest share of
    /// this DOF.
    pub dof: Option<Spanned<String>>,
    pub relative_band: Option<Spanned<f64>>,
    #[serde(default)]
    pub theoretical: String,
    #[serde(default)]
    pub experimental: String,
}
