//! What a study measures and where it pushes: outputs as linear combinations of the DOFs,
//! the excitation as a force at an attachment point.
//!
//! Neighbours: uses `model::assembly`, `model::network`, `units`.

use nalgebra::DVector;

use super::assembly::Model;
use super::network::{Attachment, Network};
use crate::units::UnitSystem;

/// Unit of `probe`'s response per unit force in `units` (the label of an FRF axis or column).
pub fn response_unit(units: UnitSystem, probe: &Probe) -> String {
    if probe.is_rotation() {
        units.rotational_response_per_force(probe.quantity.order())
    } else {
        units.translational_response_per_force(probe.quantity.order())
    }
}

/// The response derivative an output reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// x (receptance per unit force).
    Displacement,
    /// ẋ (mobility per unit force).
    Velocity,
    /// ẍ (accelerance: the thesis's 'transfer mobility', §3.7.7).
    Acceleration,
}

impl Quantity {
    /// Number of time derivatives: the response is (iω)^order · x.
    pub fn order(self) -> u8 {
        match self {
            Quantity::Displacement => 0,
            Quantity::Velocity => 1,
            Quantity::Acceleration => 2,
        }
    }

    /// Lower-case name as written in a study.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Displacement => "displacement",
            Quantity::Velocity => "velocity",
            Quantity::Acceleration => "acceleration",
        }
    }
}

/// Where an output looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProbeTarget {
    /// Vertical motion of a point.
    Point(Attachment),
    /// Pitch rotation of a rigid or flexible body (by body index; see
    /// [`Model::pitch_vector`]).
    Pitch(usize),
    /// Vertical motion of the first point relative to the second (a mount's deflection).
    Relative(Attachment, Attachment),
}

/// One named output.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// Output name (`body_z`, `engine_pitch` …).
    pub name: String,
    /// What it measures.
    pub target: ProbeTarget,
    /// Which derivative.
    pub quantity: Quantity,
}

impl Probe {
    /// True when the output is a rotation (its unit is rad, not length).
    pub fn is_rotation(&self) -> bool {
        matches!(self.target, ProbeTarget::Pitch(_))
    }
}

/// A harmonic force of amplitude `amplitude` acting upwards at `at` (P3 at the front
/// tyre/road interface in the thesis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Load {
    /// Force amplitude (P3 = 1000 lbf in Table 3.1).
    pub amplitude: f64,
    /// Point of application.
    pub at: Attachment,
}

impl Model {
    /// Row vector c with output = cᵀ x (before time derivatives).
    pub fn probe_vector(&self, network: &Network, target: ProbeTarget) -> DVector<f64> {
        match target {
            ProbeTarget::Point(at) => self.point_vector(network, at),
            ProbeTarget::Pitch(body) => self.pitch_vector(network, body),
            ProbeTarget::Relative(a, b) => {
                self.point_vector(network, a) - self.point_vector(network, b)
            }
        }
    }

    /// Generalised force vector of a unit force at `at` (the virtual-work dual of
    /// [`Model::point_vector`]: a force at station x on a rigid body also pitches it).
    pub fn unit_load_vector(&self, network: &Network, at: Attachment) -> DVector<f64> {
        self.point_vector(network, at)
    }
}
