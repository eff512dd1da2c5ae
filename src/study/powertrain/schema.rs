//! A powertrain study file as written: `[study]`, `[powertrain]`, `[[mounts]]`, `[drive]`,
//! `[excitation]`, `[[points]]`, `[placement]` and `[[bands]]` (serde, unknown keys refused,
//! spans kept for located errors). Nothing here checks meaning; `validate` does.

use serde::Deserialize;
use toml::Spanned;

use super::super::schema::StudySection;
use crate::model::spatial::Direction;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowertrainFile {
    pub study: StudySection,
    pub powertrain: Spanned<PowertrainSpec>,
    #[serde(default)]
    pub mounts: Vec<Spanned<MountSpec>>,
    pub drive: Option<DriveSpec>,
    pub excitation: Option<ExcitationSpec>,
    #[serde(default)]
    pub points: Vec<PointSpec>,
    pub placement: Option<PlacementSpec>,
    #[serde(default)]
    pub bands: Vec<BandSpec>,
    pub layout: Option<Spanned<LayoutSpec>>,
    pub robust: Option<Spanned<super::robust::PowertrainRobustSpec>>,
}

/// A direction name as written.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum DirectionSpec {
    X,
    Y,
    Z,
    Roll,
    Pitch,
    Yaw,
}

impl DirectionSpec {
    /// The model's direction.
    pub fn direction(self) -> Direction {
        match self {
            DirectionSpec::X => Direction::X,
            DirectionSpec::Y => Direction::Y,
            DirectionSpec::Z => Direction::Z,
            DirectionSpec::Roll => Direction::Roll,
            DirectionSpec::Pitch => Direction::Pitch,
            DirectionSpec::Yaw => Direction::Yaw,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaSpec {
    pub xx: Spanned<f64>,
    pub yy: Spanned<f64>,
    pub zz: Spanned<f64>,
    #[serde(default)]
    pub xy: f64,
    #[serde(default)]
    pub xz: f64,
    #[serde(default)]
    pub yz: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowertrainSpec {
    pub name: Spanned<String>,
    pub mass: Spanned<f64>,
    pub centre_of_gravity: Spanned<Vec<f64>>,
    pub inertia: Spanned<InertiaSpec>,
    pub crankshaft_axis: Spanned<Vec<f64>>,
    pub idle_rpm: Spanned<f64>,
    /// Firing impulses per crank revolution (cylinders / 2 for a four-stroke).
    pub firing_order: Spanned<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MountSpec {
    pub name: Spanned<String>,
    pub position: Spanned<Vec<f64>>,
    /// k_u, k_v, k_w along the principal axes.
    pub rates: Spanned<Vec<f64>>,
    pub damping: Option<Spanned<Vec<f64>>>,
    /// One value for all three directions, or three.
    pub loss_factor: Option<Spanned<Vec<f64>>>,
    /// [roll, pitch, yaw] of the principal axes, degrees (R = R_z R_y R_x).
    pub euler_deg: Option<Spanned<Vec<f64>>>,
    /// The principal axes u, v, w as three global direction vectors.
    pub axes: Option<Spanned<Vec<Vec<f64>>>>,
    pub to: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSpec {
    /// Maximum engine torque, force × length.
    pub engine_torque: Spanned<f64>,
    pub first_gear: Spanned<f64>,
    pub final_drive: Spanned<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RpmSpec {
    pub from: Spanned<f64>,
    pub to: Spanned<f64>,
    pub points: Spanned<i64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FiringSpec {
    /// Amplitude of the firing-order torque about the crankshaft, force × length.
    pub amplitude: Spanned<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SecondarySpec {
    /// Reciprocating mass per cylinder.
    pub reciprocating_mass: Spanned<f64>,
    pub crank_radius: Spanned<f64>,
    pub rod_length: Spanned<f64>,
    pub cylinders: Spanned<i64>,
    pub direction: Spanned<DirectionSpec>,
    pub point: Spanned<Vec<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExcitationSpec {
    pub rpm: Spanned<RpmSpec>,
    pub firing: Option<FiringSpec>,
    pub secondary: Option<SecondarySpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    pub name: Spanned<String>,
    pub position: Spanned<Vec<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlacementSpec {
    /// Engles' factor on the idle firing frequency (0.7, §1.1).
    pub idle_factor: Option<Spanned<f64>>,
    /// Pickford's factor (0.4, §1.1).
    pub pickford_factor: Option<Spanned<f64>>,
    pub wheel_hop_hz: Option<Spanned<f64>>,
    #[serde(default)]
    pub wheel_hop_source: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BandSpec {
    /// The direction that dominates the mode the band is for.
    pub mode: Spanned<DirectionSpec>,
    pub band_hz: Spanned<Vec<f64>>,
    /// Least KED share in `mode`'s direction, 0–1.
    pub min_ked: Option<Spanned<f64>>,
}

/// Principal axis of a mount.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum AxisSpec {
    U,
    V,
    W,
}

/// Global coordinate.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum CoordinateSpec {
    X,
    Y,
    Z,
}

/// Frame the layout's KED is read in.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum FrameSpec {
    Tra,
    Cg,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutVariableSpec {
    pub name: Spanned<String>,
    pub mounts: Spanned<Vec<Spanned<String>>>,
    pub rate: Option<Spanned<AxisSpec>>,
    pub position: Option<Spanned<CoordinateSpec>>,
    #[serde(default)]
    pub mirrored: Vec<Spanned<String>>,
    pub bounds: Spanned<Vec<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutSpec {
    /// Directions whose modes' KED the optimiser raises (the least of them).
    pub maximise_ked: Spanned<Vec<DirectionSpec>>,
    pub frame: FrameSpec,
    pub starts: Spanned<i64>,
    /// Largest static sag under the weight.
    pub max_sag: Option<Spanned<f64>>,
    /// Keep every mode below idle_factor × idle (Engles).
    #[serde(default)]
    pub idle_rule: bool,
    /// Neighbouring modes at least this far apart, Hz.
    pub min_mode_separation_hz: Option<Spanned<f64>>,
    /// Neighbouring modes at least this ratio apart (> 1).
    pub min_mode_ratio: Option<Spanned<f64>>,
    /// Every mode at least this far from `[placement] wheel_hop_hz`, Hz.
    pub wheel_hop_clearance_hz: Option<Spanned<f64>>,
    /// Largest static force at any mount (weight; weight and drive torque).
    pub max_mount_load: Option<Spanned<f64>>,
    /// Largest static deflection of any mount (weight; weight and drive torque).
    pub max_mount_deflection: Option<Spanned<f64>>,
    /// Peak force transmitted through mounts over an rpm range.
    pub transmitted_force: Option<Spanned<TransmittedForceSpec>>,
    pub variables: Vec<LayoutVariableSpec>,
}

/// An excitation of `[excitation]` by its key.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ExcitationName {
    Firing,
    Secondary,
}

/// `[layout.transmitted_force]`: peak |F| through mounts over an rpm range ≤ a limit.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransmittedForceSpec {
    /// Largest peak force, the study's force unit.
    pub limit: Option<Spanned<f64>>,
    /// Largest peak as a multiple of the as-built layout's peak.
    pub relative_to_as_built: Option<Spanned<f64>>,
    /// The mounts it applies to (default every mount).
    pub mounts: Option<Spanned<Vec<Spanned<String>>>>,
    /// The excitations whose responses count (default every one of `[excitation]`).
    pub excitations: Option<Spanned<Vec<Spanned<ExcitationName>>>>,
    /// [from, to] rev/min (default the `[excitation]` range).
    pub rpm: Option<Spanned<Vec<f64>>>,
}
