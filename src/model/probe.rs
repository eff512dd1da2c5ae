//! What a study measures and where it pushes: outputs as linear combinations of the DOFs,
//! the excitation as a force at an attachment point.
//!
//! Neighbours: uses `model::assembly`, `model::network`, `units`.

use nalgebra::{Complex, DVector};

use super::assembly::Model;
use super::network::{Attachment, Network, RateSchedule};
use crate::units::UnitSystem;

/// Unit of `probe`'s response under load case `case`: per unit force, per unit moment, or per
/// unit road displacement (`(in/s²)/in`, `lbf/in`, `in/in`).
pub fn response_unit_under(units: UnitSystem, probe: &Probe, case: &LoadCase) -> String {
    let per = match case.point {
        LoadPoint::Force(_) => return response_unit(units, probe),
        LoadPoint::Moment(_) => format!("({}·{})", units.force(), units.length()),
        LoadPoint::Road(_) => units.length().to_string(),
    };
    let num = match (probe.quantity, probe.is_rotation()) {
        (Quantity::Force, _) => units.force().to_string(),
        (q, rot) => {
            let what = if rot { "rad" } else { units.length() };
            match q.order() {
                0 => what.to_string(),
                1 => format!("({what}/s)"),
                _ => format!("({what}/s²)"),
            }
        }
    };
    format!("{num}/{per}")
}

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
#[derive(Clone, Debug, PartialEq)]
pub enum LoadPoint {
    /// A vertical force at an attachment point.
    Force(Attachment),
    /// A pitch moment (positive nose up) on body number `.0`.
    Moment(usize),
    /// The road: the ground ends of some connectors (the tyres) moved by one profile of unit
    /// amplitude, each later than the first by its delay (§8.1).
    Road(RoadInput),
}

/// One grounded connector whose ground end the road moves, `delay_s` after the first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundInput {
    /// Index into [`Network::connectors`].
    pub connector: usize,
    /// τ: how long after the first tyre this one meets the same profile, s (wheelbase/speed
    /// for the rear tyre, §8.1). The input is u·e^(−iωτ).
    pub delay_s: f64,
}

/// A road input per unit road displacement (§8.1: "first at the front tyre/road interface,
/// and then at the rear tyre/road interface, with [a] time delay, depending upon the forward
/// speed of the vehicle").
#[derive(Clone, Debug, PartialEq)]
pub struct RoadInput {
    /// The moved ground ends, first tyre first.
    pub inputs: Vec<GroundInput>,
    /// Forward speed in the study's length unit per second (0 for a single wheel).
    pub speed: f64,
    /// Distance between the first and last tyre, the study's length unit (0 for one wheel).
    pub wheelbase: f64,
}

impl RoadInput {
    /// The input of connector `j`, if the road moves its ground end.
    pub fn input_of(&self, j: usize) -> Option<&GroundInput> {
        self.inputs.iter().find(|g| g.connector == j)
    }
}

/// Which end of connector `j` is ground: +1 when it is the `to` end (deflection bᵀx − u), −1
/// when it is the `from` end (bᵀx + u); `None` when neither or both are.
pub fn ground_sign(network: &Network, j: usize) -> Option<f64> {
    let c = network.connectors.get(j)?;
    match (c.a, c.b) {
        (Attachment::Body { .. }, Attachment::Ground) => Some(1.0),
        (Attachment::Ground, Attachment::Body { .. }) => Some(-1.0),
        _ => None,
    }
}

/// The end of connector `j` that is not ground, if exactly one end is.
pub fn body_end(network: &Network, j: usize) -> Option<Attachment> {
    let c = network.connectors.get(j)?;
    match ground_sign(network, j)? {
        s if s > 0.0 => Some(c.a),
        _ => Some(c.b),
    }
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
    /// Amplitude at `reference_hz` (force, or moment for [`LoadPoint::Moment`]; 1 for a
    /// road, whose responses are per unit road displacement).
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
        match &case.point {
            LoadPoint::Force(at) => self.unit_load_vector(network, *at),
            LoadPoint::Moment(body) => self.unit_moment_vector(network, *body),
            // The road pushes through the tyres' complex stiffness, a function of frequency:
            // `analysis::frf::LoadShape` adds it per point.
            LoadPoint::Road(_) => DVector::zeros(self.size()),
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
