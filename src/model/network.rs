//! The lumped network: bodies joined by connectors, as a study describes it.
//!
//! Conventions (fig. 3.1): z is vertical displacement, positive up; x is the station along the
//! car from a body's centre of gravity, positive forward; pitch θ is positive when the front
//! rises, so a point at station x on a rigid body moves z + x·θ (eq. 3.1.1(1): z1 + aθ5 at the
//! front engine mount, z1 − bθ5 at the rear one).
//!
//! Neighbours: uses `model::flexible`; used by `model::assembly`, `model::probe`.

use nalgebra::Complex;

use super::flexible::{Beam, ModalBody};

/// What kind of inertia a body carries.
#[derive(Clone, Debug, PartialEq)]
pub enum BodyKind {
    /// A rigid pitch-plane body: bounce z and pitch θ about its c.g. (m1/j1, m2/j2).
    Rigid {
        /// Mass (m1, m2 in the thesis).
        mass: f64,
        /// Pitch inertia about the c.g. (j1, j2).
        inertia: f64,
    },
    /// A point mass moving in z only (the axles m3, m4).
    Point {
        /// Mass.
        mass: f64,
    },
    /// A body that bends along x (the 'shake' mode, §8.1): a beam of finite elements or
    /// rigid bounce/pitch plus bending modes.
    Flexible(FlexibleBody),
}

/// The two interchangeable forms of a flexible body.
#[derive(Clone, Debug, PartialEq)]
pub enum FlexibleBody {
    /// Free-free Euler–Bernoulli beam elements (DOFs `<body>_node<i>_z`, `<body>_node<i>_rot`).
    Beam(Beam),
    /// Rigid bounce/pitch plus bending modes (DOFs `<body>_z`, `<body>_pitch`,
    /// `<body>_bend_<k>`).
    Modal(ModalBody),
}

impl FlexibleBody {
    /// True when station x lies on the body (within the beam, or every mode shape).
    pub fn contains(&self, x: f64) -> bool {
        match self {
            FlexibleBody::Beam(b) => b.contains(x),
            FlexibleBody::Modal(m) => m.contains(x),
        }
    }

    /// Total mass, c.g. station and pitch inertia about the c.g.
    pub fn rigid_properties(&self) -> (f64, f64, f64) {
        match self {
            FlexibleBody::Beam(b) => b.rigid_properties(),
            FlexibleBody::Modal(m) => (m.mass, m.centre, m.inertia),
        }
    }
}

/// One body of the network.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Name used by connectors, outputs and the DOF names (`<name>_z`, `<name>_pitch`).
    pub name: String,
    /// Inertia properties.
    pub kind: BodyKind,
}

impl Body {
    /// Translational mass.
    pub fn mass(&self) -> f64 {
        match self.kind {
            BodyKind::Rigid { mass, .. } | BodyKind::Point { mass } => mass,
            BodyKind::Flexible(ref f) => f.rigid_properties().0,
        }
    }

    /// Number of degrees of freedom the body contributes.
    pub fn dof_count(&self) -> usize {
        match self.kind {
            BodyKind::Rigid { .. } => 2,
            BodyKind::Point { .. } => 1,
            BodyKind::Flexible(FlexibleBody::Beam(ref b)) => b.dof_count(),
            BodyKind::Flexible(FlexibleBody::Modal(ref m)) => m.dof_count(),
        }
    }
}

/// Where a connector end is fixed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Attachment {
    /// The road / rig: does not move.
    Ground,
    /// A point at station `x` on body number `body`.
    Body {
        /// Index into [`Network::bodies`].
        body: usize,
        /// Station from the body's c.g., positive forward (always 0 on a point mass).
        x: f64,
    },
}

/// A viscous rate that may switch below a frequency (§3.8.2: the suspension rates become
/// v3 = 15, v4 = 5 lbf·s/in below 3 Hz, where the hydraulic dampers' piston velocity falls
/// under 10 in/s and their characteristic changes slope).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateSchedule {
    /// The rate from `below.frequency_hz` upwards (or at all frequencies).
    pub rate: f64,
    /// The rate below a switching frequency, if any.
    pub below: Option<LowFrequencyRate>,
    /// k_b: the stiffness of the rubber end bushes the damper acts through, if any. The
    /// damper and its bushes in series are a Maxwell element (A.5): k* = iωc·k_b/(k_b + iωc),
    /// which tends to iωc well below the corner frequency k_b/(2πc) and to k_b above it.
    pub series_stiffness: Option<f64>,
}

/// The low-frequency branch of a [`RateSchedule`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LowFrequencyRate {
    /// Switching frequency, Hz: `rate` applies for f < frequency_hz.
    pub frequency_hz: f64,
    /// Viscous rate below the switching frequency.
    pub rate: f64,
}

impl RateSchedule {
    /// A rate that does not change with frequency.
    pub fn constant(rate: f64) -> Self {
        RateSchedule {
            rate,
            below: None,
            series_stiffness: None,
        }
    }

    /// The viscous rate at frequency `f_hz`.
    pub fn at(&self, f_hz: f64) -> f64 {
        match self.below {
            Some(low) if f_hz < low.frequency_hz => low.rate,
            _ => self.rate,
        }
    }

    /// The damper's complex stiffness at `f_hz`: iωc for a plain damper, the Maxwell
    /// element's iωc·k_b/(k_b + iωc) for one on end bushes (A.5).
    pub fn complex_stiffness(&self, f_hz: f64) -> Complex<f64> {
        let w = 2.0 * std::f64::consts::PI * f_hz;
        let damper = Complex::new(0.0, w * self.at(f_hz));
        match self.series_stiffness {
            Some(kb) if damper.im != 0.0 => damper * kb / (damper + kb),
            _ => damper,
        }
    }
}

/// A spring, a viscous damper and an optional hysteretic loss in parallel between two
/// attachment points (k_n, v_n in the thesis).
#[derive(Clone, Debug, PartialEq)]
pub struct Connector {
    /// Name used by damping cases and summaries (`engine_mount_front` for k1/v1 …).
    pub name: String,
    /// First end.
    pub a: Attachment,
    /// Second end; the connector's deflection is (motion of `a`) − (motion of `b`).
    pub b: Attachment,
    /// Spring rate k the dynamics see: the static rate times the connector's
    /// dynamic-to-static ratio where the study gives one (rubber stiffens under vibration).
    pub stiffness: f64,
    /// Viscous rate v, as the network's own (case-independent) value.
    pub damping: RateSchedule,
    /// Hysteretic loss factor δ: adds i·δ·k to the dynamic stiffness.
    pub loss_factor: f64,
}

impl Connector {
    /// The complex stiffness the connector presents at `f_hz` with damping `rate`:
    /// k(1 + iδ) plus the damper's [`RateSchedule::complex_stiffness`]. The force it carries
    /// is this times its deflection (A.5: spring, viscous, hysteretic and series parts).
    pub fn complex_stiffness(&self, rate: &RateSchedule, f_hz: f64) -> Complex<f64> {
        Complex::new(self.stiffness, self.stiffness * self.loss_factor)
            + rate.complex_stiffness(f_hz)
    }
}

/// Bodies and the connectors between them.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Network {
    /// All bodies, in DOF order.
    pub bodies: Vec<Body>,
    /// All connectors.
    pub connectors: Vec<Connector>,
}

impl Network {
    /// Index of the body with this name.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Index of the connector with this name.
    pub fn connector_index(&self, name: &str) -> Option<usize> {
        self.connectors.iter().position(|c| c.name == name)
    }
}

/// A named set of viscous rates replacing the network's own on some connectors
/// (the thesis's three conditions of damping, §3.8.2 (i)–(iii)).
#[derive(Clone, Debug, PartialEq)]
pub struct DampingCase {
    /// Case name (`inherent`, `full`, `suspension_only` …).
    pub name: String,
    /// One line saying what the case is.
    pub description: String,
    /// The rate of every connector in this case, by connector index.
    pub rates: Vec<RateSchedule>,
}

impl DampingCase {
    /// The case that keeps every connector's own rate.
    pub fn from_network(name: &str, network: &Network) -> Self {
        DampingCase {
            name: name.to_string(),
            description: "the network's own damping rates".to_string(),
            rates: network.connectors.iter().map(|c| c.damping).collect(),
        }
    }
}
