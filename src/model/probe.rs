//! What a study measures and where it pushes: outputs as linear combinations of the DOFs,
//! the excitation as a force at an attachment point.
//!
//! Neighbours: uses `model::assembly`, `model::network`, `units`.

use nalgebra::{Complex, DVector};

use super::assembly::Model;
use super::network::{Attachment, Network, RateSchedule};
use crate::units::UnitSystem;

/// Unit of `probe`'s response per unit force in `units` (the label of an FRF axis or column).
pub fn response_unit(units: UnitSystem, probe: &Probe) -> String {
    if probe.quantity == Quantity::Force {
        let f = units.force();
        return format!("{f}/{f}");
    }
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
    /// The force a set of connectors carries ([`ProbeTarget::Force`]): transmissibility of
    /// force, per unit excitation.
    Force,
}

impl Quantity {
    /// Number of time derivatives: the response is (iω)^order · x.
    pub fn order(self) -> u8 {
        match self {
            Quantity::Displacement | Quantity::Force => 0,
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
            Quantity::Force => "force",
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
    /// The complex sum of the forces the connectors in the set carry, each its complex
    /// stiffness times its deflection (spring, viscous, hysteretic and series parts): the
    /// force the engine mounts and dampers feed into the body, or a tyre's dynamic load.
    Force(ConnectorSet),
}

/// A set of connectors by index (at most [`ConnectorSet::CAPACITY`]), kept as bits so a
/// [`ProbeTarget`] stays `Copy`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ConnectorSet(u64);

impl ConnectorSet {
    /// Largest connector index + 1 a set can hold.
    pub const CAPACITY: usize = 64;

    /// The set of these connector indices; `None` if one is at or above the capacity.
    pub fn of(indices: &[usize]) -> Option<Self> {
        indices.iter().try_fold(ConnectorSet(0), |s, &i| {
            (i < Self::CAPACITY).then_some(ConnectorSet(s.0 | (1 << i)))
        })
    }

    /// The connector indices, ascending.
    pub fn indices(self) -> impl Iterator<Item = usize> {
        (0..Self::CAPACITY).filter(move |&i| self.0 & (1 << i) != 0)
    }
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

/// Where a load case pushes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LoadPoint {
    /// A vertical force at an attachment point.
    Force(Attachment),
    /// A pitch moment (positive nose up) on body number `.0`.
    Moment(usize),
}

/// A named harmonic excitation: amplitude `force · (f / reference_hz)^exponent` at `point`
/// (an engine's secondary out-of-balance force grows as f², exponent 2), and where an engine
/// order is given, the band of frequencies it sweeps between two speeds.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadCase {
    /// Name measures refer to (`load_case = "…"`); `excitation` for the study's default.
    pub name: String,
    /// One line saying what it is.
    pub description: String,
    /// Where it pushes.
    pub point: LoadPoint,
    /// Amplitude at `reference_hz` (force, or moment for [`LoadPoint::Moment`]).
    pub force: f64,
    /// Frequency at which the amplitude is `force`, Hz (1 when `exponent` is 0).
    pub reference_hz: f64,
    /// Power of frequency the amplitude follows.
    pub exponent: f64,
    /// The band an engine order sweeps from idle to maximum speed, Hz: order · rpm / 60.
    pub band_hz: Option<(f64, f64)>,
}

impl LoadCase {
    /// The study's `[excitation]` as the default load case.
    pub fn from_excitation(load: &Load) -> Self {
        LoadCase {
            name: "excitation".to_string(),
            description: "[excitation]".to_string(),
            point: LoadPoint::Force(load.at),
            force: load.amplitude,
            reference_hz: 1.0,
            exponent: 0.0,
            band_hz: None,
        }
    }
}

impl Model {
    /// Generalised force vector of a unit amplitude of load case `case`.
    pub fn load_case_vector(&self, network: &Network, case: &LoadCase) -> DVector<f64> {
        match case.point {
            LoadPoint::Force(at) => self.unit_load_vector(network, at),
            LoadPoint::Moment(body) => self.unit_moment_vector(network, body),
        }
    }

    /// Row vector c with output = cᵀ x (before time derivatives). For a force output this is
    /// the summed deflection of its connectors, Σ b_j: the force itself weights each b_j by
    /// its complex stiffness, which depends on frequency — see [`Model::response_row`].
    pub fn probe_vector(&self, network: &Network, target: ProbeTarget) -> DVector<f64> {
        match target {
            ProbeTarget::Force(set) => set.indices().fold(DVector::zeros(self.size()), |acc, j| {
                acc + &self.incidence[j]
            }),
            ProbeTarget::Point(at) => self.point_vector(network, at),
            ProbeTarget::Pitch(body) => self.pitch_vector(network, body),
            ProbeTarget::Relative(a, b) => {
                self.point_vector(network, a) - self.point_vector(network, b)
            }
        }
    }

    /// The complex row r with output = rᵀ x at `f_hz` under damping `rates`: (iω)^order · c
    /// for a motion, Σ_j k*_j(ω) b_j over the connectors of a force output.
    pub fn response_row(
        &self,
        network: &Network,
        rates: &[RateSchedule],
        probe: &Probe,
        f_hz: f64,
    ) -> DVector<Complex<f64>> {
        if let ProbeTarget::Force(set) = probe.target {
            return set.indices().fold(DVector::zeros(self.size()), |acc, j| {
                let k = network.connectors[j].complex_stiffness(&rates[j], f_hz);
                acc + self.incidence[j].map(|b| k * b)
            });
        }
        let w = 2.0 * std::f64::consts::PI * f_hz;
        let s = Complex::new(0.0, w).powu(u32::from(probe.quantity.order()));
        self.probe_vector(network, probe.target).map(|c| s * c)
    }

    /// Generalised force vector of a unit moment (pitch, positive nose up) on body `body`:
    /// the virtual-work dual of [`Model::pitch_vector`].
    pub fn unit_moment_vector(&self, network: &Network, body: usize) -> DVector<f64> {
        self.pitch_vector(network, body)
    }

    /// Generalised force vector of a unit force at `at` (the virtual-work dual of
    /// [`Model::point_vector`]: a force at station x on a rigid body also pitches it).
    pub fn unit_load_vector(&self, network: &Network, at: Attachment) -> DVector<f64> {
        self.point_vector(network, at)
    }
}
