//! What the general path of [`super::FrfEngine`] adds to a sweep: a load case's right-hand
//! side with its frequency law, a road's moved ground ends (§8.1), and a force output's
//! connector terms.
//!
//! Neighbours: part of `analysis::frf`; uses `model`.

use nalgebra::{Complex, DVector};

use crate::model::{
    body_end, ground_sign, Attachment, Connector, LoadCase, LoadPoint, Model, Network, Probe,
    ProbeTarget, RateSchedule,
};

/// One load case's right-hand side: a generalised force vector of unit amplitude at
/// `reference_hz`, scaled at f by (f / reference_hz)^exponent (an engine's out-of-balance
/// force grows as f², exponent 2).
#[derive(Clone, Debug, PartialEq)]
pub struct LoadShape {
    /// Generalised force of a unit force (or moment) at the reference frequency.
    pub vector: DVector<f64>,
    /// Frequency at which the amplitude is one, Hz (ignored when `exponent` is 0).
    pub reference_hz: f64,
    /// Power of frequency the amplitude follows.
    pub exponent: f64,
    /// The ground ends a road load case moves (empty for a force or a moment): each adds
    /// k*_j(ω)·g_j·e^(−iωτ_j)·b_j to the right-hand side, see [`GroundTerms`].
    pub ground: Vec<GroundMotion>,
}

impl LoadShape {
    /// A load whose amplitude does not change with frequency (the thesis's P3).
    pub fn constant(vector: DVector<f64>) -> Self {
        LoadShape {
            vector,
            reference_hz: 1.0,
            exponent: 0.0,
            ground: Vec::new(),
        }
    }

    /// A load case's shape: its unit-amplitude vector and its frequency law.
    pub fn of(model: &Model, network: &Network, case: &LoadCase) -> Self {
        LoadShape {
            vector: model.load_case_vector(network, case),
            reference_hz: case.reference_hz,
            exponent: case.exponent,
            ground: match &case.point {
                LoadPoint::Road(road) => road
                    .inputs
                    .iter()
                    .filter_map(|g| {
                        Some(GroundMotion {
                            connector: g.connector,
                            sign: ground_sign(network, g.connector)?,
                            delay_s: g.delay_s,
                        })
                    })
                    .collect(),
                _ => Vec::new(),
            },
        }
    }

    /// Amplitude at `f_hz` relative to the one at the reference frequency.
    pub fn amplitude(&self, f_hz: f64) -> f64 {
        if self.exponent == 0.0 {
            1.0
        } else {
            (f_hz / self.reference_hz).powf(self.exponent)
        }
    }
}

/// One connector's part of a force output.
#[derive(Clone, Debug)]
pub(super) struct ForceTerm {
    pub(super) incidence: Vec<f64>,
    pub(super) connector: Connector,
    pub(super) rate: RateSchedule,
}

/// One tyre the road moves: connector `connector`, ground end on side `sign` (see
/// [`crate::model::ground_sign`]), `delay_s` after the first tyre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundMotion {
    /// Index into the network's connectors.
    pub connector: usize,
    /// +1 when the ground is the connector's `to` end, −1 when it is its `from` end.
    pub sign: f64,
    /// τ, s: the input is e^(−iωτ) per unit road displacement.
    pub delay_s: f64,
}

/// A moved ground end's push on the DOFs: the force k*_j(ω)·g_j·e^(−iωτ)·b_j.
#[derive(Clone, Debug)]
struct Push {
    /// g_j · b_j.
    vector: Vec<f64>,
    connector: Connector,
    rate: RateSchedule,
    delay_s: f64,
}

impl Push {
    /// k*_j(ω) · e^(−iωτ_j) at `f_hz`: the connector's force per unit of its deflection times
    /// the road input at its ground end.
    fn stiffness_input(&self, f_hz: f64) -> Complex<f64> {
        let w = 2.0 * std::f64::consts::PI * f_hz;
        self.connector.complex_stiffness(&self.rate, f_hz)
            * Complex::from_polar(1.0, -w * self.delay_s)
    }
}

/// What an output reads of the moving ground beyond rᵀx.
#[derive(Clone, Copy, Debug)]
enum Offset {
    /// A relative motion to ground: `factor` (∓1) · (iω)^order · e^(−iωτ).
    Motion {
        factor: f64,
        order: u8,
        delay_s: f64,
    },
    /// A force output over a moved connector: −g_j · k*_j · e^(−iωτ_j) (its deflection is
    /// bᵀx − g·u, not bᵀx).
    Force { push: usize, sign: f64 },
}

/// The road's part of one load case under one damping case: the right-hand side the moved
/// ground ends add, and what each output reads of the ground's own motion (the dynamic tyre
/// deflection is the axle's motion relative to the moving road, not to fixed ground). Empty
/// for a force or moment load case.
#[derive(Clone, Debug, Default)]
pub struct GroundTerms {
    pushes: Vec<Push>,
    /// Per probe, its offsets.
    offsets: Vec<Vec<Offset>>,
}

impl GroundTerms {
    /// The terms of `shape` under damping `rates`, for outputs `probes`.
    pub fn new(
        model: &Model,
        network: &Network,
        rates: &[RateSchedule],
        shape: &LoadShape,
        probes: &[Probe],
    ) -> Self {
        if shape.ground.is_empty() {
            return GroundTerms::default();
        }
        let pushes: Vec<Push> = shape
            .ground
            .iter()
            .map(|g| Push {
                vector: model.incidence[g.connector]
                    .iter()
                    .map(|b| g.sign * b)
                    .collect(),
                connector: network.connectors[g.connector].clone(),
                rate: rates[g.connector],
                delay_s: g.delay_s,
            })
            .collect();
        let motion_at = |at: Attachment| {
            shape
                .ground
                .iter()
                .find(|g| body_end(network, g.connector) == Some(at))
        };
        let offsets = probes
            .iter()
            .map(|p| match p.target {
                ProbeTarget::Force(set) => set
                    .indices()
                    .filter_map(|j| {
                        let k = shape.ground.iter().position(|g| g.connector == j)?;
                        Some(Offset::Force {
                            push: k,
                            sign: shape.ground[k].sign,
                        })
                    })
                    .collect(),
                ProbeTarget::Relative(a, b) => {
                    let order = p.quantity.order();
                    let (factor, other) = match (a, b) {
                        (_, Attachment::Ground) => (-1.0, a),
                        (Attachment::Ground, _) => (1.0, b),
                        _ => return Vec::new(),
                    };
                    motion_at(other)
                        .map(|g| Offset::Motion {
                            factor,
                            order,
                            delay_s: g.delay_s,
                        })
                        .into_iter()
                        .collect()
                }
                _ => Vec::new(),
            })
            .collect();
        GroundTerms { pushes, offsets }
    }

    /// True for a load case that moves no ground end.
    pub fn is_empty(&self) -> bool {
        self.pushes.is_empty()
    }

    /// Add the moved ground ends' forces at `f_hz` to a right-hand side: `add(i, value)`.
    pub fn add_rhs(&self, f_hz: f64, mut add: impl FnMut(usize, Complex<f64>)) {
        for p in &self.pushes {
            let s = p.stiffness_input(f_hz);
            for (i, &v) in p.vector.iter().enumerate() {
                if v != 0.0 {
                    add(i, s * v);
                }
            }
        }
    }

    /// What output `probe` reads of the moving ground at `f_hz`, to add to rᵀx.
    pub fn offset(&self, probe: usize, f_hz: f64) -> Complex<f64> {
        let Some(terms) = self.offsets.get(probe) else {
            return Complex::new(0.0, 0.0);
        };
        let w = 2.0 * std::f64::consts::PI * f_hz;
        terms
            .iter()
            .map(|t| match *t {
                Offset::Motion {
                    factor,
                    order,
                    delay_s,
                } => {
                    Complex::new(0.0, w).powu(u32::from(order))
                        * Complex::from_polar(factor, -w * delay_s)
                }
                Offset::Force { push, sign } => -self.pushes[push].stiffness_input(f_hz) * sign,
            })
            .sum()
    }
}
