//! The validated 'shake' summary sections of a study (A.2.6, A.4, Tables 5.1 and 5.2): what
//! `optimise summary` computes and compares beyond the six-DOF estimates.
//!
//! Neighbours: uses `analysis::shake`; used by `study::validate_shake`.

/// A.2.6: the effective mass m7 of a foundation that shifts a mass's frequency from
/// `rigid_hz` (rigid foundation) to `measured_hz`, by Den Hartog's factor √((m1 + m7)/m7).
#[derive(Clone, Debug, PartialEq)]
pub struct FrequencyShift {
    /// Name (quantities `<name>.effective_mass`, `<name>.effective_weight`).
    pub name: String,
    /// m1.
    pub mass: f64,
    /// Frequency on a rigid foundation, Hz.
    pub rigid_hz: f64,
    /// Frequency measured, Hz.
    pub measured_hz: f64,
    /// Where the thesis gives it.
    pub source: String,
}

/// A.4: Den Hartog's absorber m1 on a main mass m7 of natural frequency w7.
#[derive(Clone, Debug, PartialEq)]
pub struct Absorber {
    /// Name (quantities `<name>.optimum_hz`, `.mass_ratio`, `.frequency_ratio`,
    /// `.optimum_damping`).
    pub name: String,
    /// m1.
    pub absorber_mass: f64,
    /// m7.
    pub main_mass: f64,
    /// w7, Hz.
    pub main_hz: f64,
    /// Where the thesis gives it.
    pub source: String,
}

/// Solve for the dynamic-to-static ratio on `connectors` that puts the undamped mode with
/// the largest kinetic-energy share of `dof` at `target_hz`.
#[derive(Clone, Debug, PartialEq)]
pub struct StiffnessFit {
    /// Name (quantity `<name>.dynamic_to_static`).
    pub name: String,
    /// Connector names (looked up by name, so the fit also runs on the rigid counterpart).
    pub connectors: Vec<String>,
    /// DOF name.
    pub dof: String,
    /// Target frequency, Hz.
    pub target_hz: f64,
    /// Where the target comes from.
    pub source: String,
}

/// One row of a Table 5.1-style comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeRow {
    /// Row label.
    pub mode: String,
    /// DOF names whose summed energy share claims a mode.
    pub dofs: Vec<String>,
    /// The thesis's columns, as printed.
    pub experimental: String,
    /// Undamped decoupled model.
    pub decoupled: String,
    /// Undamped coupled model.
    pub coupled: String,
    /// Damped coupled model.
    pub damped_coupled: String,
}

/// One row of a Table 5.2-style comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct ReductionRow {
    /// Row label.
    pub mode: String,
    /// Band.
    pub band: crate::analysis::shake::ReductionBand,
    /// The thesis's theoretical column.
    pub theoretical: String,
    /// The thesis's experimental column.
    pub experimental: String,
}

/// Table 5.2-style: % decrease of `output`'s peak from `from_case` to `to_case`.
#[derive(Clone, Debug, PartialEq)]
pub struct MobilityReduction {
    /// Output name.
    pub output: String,
    /// Case name of the lightly damped condition (engine η = .05).
    pub from_case: String,
    /// Case name of the damped condition (η = .43).
    pub to_case: String,
    /// Rows.
    pub rows: Vec<ReductionRow>,
}

/// The shake sections of a study.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ShakeSections {
    /// `[[frequency_shift]]`.
    pub frequency_shifts: Vec<FrequencyShift>,
    /// `[[absorber]]`.
    pub absorbers: Vec<Absorber>,
    /// `[[dynamic_stiffness_fit]]`.
    pub stiffness_fits: Vec<StiffnessFit>,
    /// `[[mode_table]]`.
    pub mode_table: Vec<ModeRow>,
    /// `[mobility_reduction]`.
    pub mobility_reduction: Option<MobilityReduction>,
}
