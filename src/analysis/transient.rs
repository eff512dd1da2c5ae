//! Time-domain response of the network (§8.1): the equations of motion 3.1.1(1)–(6) with the
//! connectors' nonlinear laws, integrated by Dormand–Prince 5(4) ([`super::integrate`]).
//!
//! Static preload: every body's weight m·g (standard gravity in the study's units, 386.09
//! in/s² for lbf·s²/in masses) acts at its c.g.; the linear springs carry it in the static
//! equilibrium K x_s = −g·m. The run starts at rest there, and every output is measured from
//! it (an accelerometer's reading; a displacement about the static ride height). Connector j's
//! total force is f_j = k_j (d_s,j + d_j) + damper_j(ḋ_j) (+ friction), tension positive, and
//! M ẍ = −Σ b_j f_j + weights + P(t)·l, so gravity and the static spring forces cancel at
//! rest. A lift-off connector (a tyre) keeps f_j ≤ 0: it pushes until its static deflection is
//! used up, then leaves the road and carries nothing.
//!
//! Frequency-switched rates (§3.8.2: v3 = 15 below 3 Hz) have no time-domain meaning; the run
//! uses each rate above its switch, and the nonlinear damper curves of `[simulation]` are the
//! way to model the low-velocity slope. Hysteretic loss factors have no causal time-domain
//! form and are refused.
//!
//! Neighbours: uses `analysis::integrate`, `analysis::road`, `model`, `model::nonlinear`, `units`;
//! used by `commands`, `commands::simulate`.

use nalgebra::{DMatrix, DVector};

use super::integrate::{integrate, IntegrationError, Settings};
use super::road::RandomRoad;
use crate::model::nonlinear::{RoadSurface, Simulation, TransientInput};
use crate::model::{Attachment, DampingCase, Load, Model, Network, Probe};
use crate::units::UnitSystem;

/// Why a run could not be made.
#[derive(Debug, thiserror::Error)]
pub enum TransientError {
    /// The integrator gave up.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// A lift-off connector is in tension at rest: it would leave the road before the run.
    #[error("connector `{connector}` has lift_off but carries {force:.4} (tension) at static equilibrium: a tyre must be compressed by the weights")]
    TensionAtRest {
        /// Connector name.
        connector: String,
        /// Its static force.
        force: f64,
    },
    /// The study cannot be integrated as written.
    #[error("{0}")]
    Unsupported(String),
}

/// A simulated record: samples at `time`, the force channel and one channel per output.
#[derive(Clone, Debug, PartialEq)]
pub struct TransientRecord {
    /// Sample times, s.
    pub time: Vec<f64>,
    /// The force at the tyre/road interface: the applied force for force inputs, the front
    /// road wheel's dynamic contact force (compression positive, static load removed) for road
    /// inputs.
    pub force: Vec<f64>,
    /// Per study output, its quantity at each sample, measured from static equilibrium.
    pub outputs: Vec<Vec<f64>>,
    /// Per lift-off connector: (name, total contact force, compression positive).
    pub contact: Vec<(String, Vec<f64>)>,
    /// Static deflection of every connector under the weights, d_s = bᵀ x_s.
    pub static_deflection: Vec<f64>,
}

/// One connector as the right-hand side sees it.
struct Element {
    b: Vec<(usize, f64)>,
    stiffness: f64,
    viscous: f64,
    static_deflection: f64,
    law: Option<usize>,
    /// Road wheel: (lag distance, sign σ with d = bᵀx − σ z_road).
    road: Option<(f64, f64)>,
}

/// The surface as a function of distance along the road in study length units.
enum Surface {
    Random { road: RandomRoad, metres: f64 },
    Profile(crate::model::nonlinear::History),
}

impl Surface {
    fn at(&self, x: f64) -> (f64, f64) {
        match self {
            Surface::Random { road, metres } => {
                let (h, s) = road.at(x * metres);
                (h / metres, s)
            }
            Surface::Profile(p) => p.at(x),
        }
    }
}

/// Time over which a road input fades in from level ground, so the run starts at rest.
pub fn road_fade_in(duration: f64) -> f64 {
    (duration / 4.0).min(1.0)
}

/// The equations of motion of one run in first-order form, y = (x, ẋ):
/// M ẍ = −Σ b_j f_j + weights + P(t)·l.
struct Dynamics<'a> {
    n: usize,
    sim: &'a Simulation,
    elements: Vec<Element>,
    weights: DVector<f64>,
    inv_mass: Vec<f64>,
    /// The unit load vector's non-zero entries.
    load_vector: Vec<(usize, f64)>,
    surface: Option<Surface>,
    /// Time over which the road fades in.
    fade: f64,
}

/// Every connector as the right-hand side sees it, at the static equilibrium `x_static`.
fn elements(
    model: &Model,
    network: &Network,
    case: &DampingCase,
    sim: &Simulation,
    x_static: &DVector<f64>,
) -> Result<Vec<Element>, TransientError> {
    let speed = match &sim.input {
        TransientInput::Road(r) => r.speed,
        _ => 0.0,
    };
    let mut elements = Vec::with_capacity(network.connectors.len());
    for (j, c) in network.connectors.iter().enumerate() {
        if c.loss_factor != 0.0 {
            return Err(TransientError::Unsupported(format!(
                "connector `{}` has loss_factor = {}: hysteretic damping has no time-domain form; give an equivalent viscous rate (c = δ·k/ω at the frequency of interest) instead",
                c.name, c.loss_factor
            )));
        }
        let bj = &model.incidence[j];
        let d_s = bj.dot(x_static);
        let law = sim.laws.iter().position(|l| l.connector == j);
        let mut viscous = case.rates[j].rate;
        if let Some(l) = law.map(|i| &sim.laws[i]) {
            if let Some((table, elements)) = &l.speed_damping {
                viscous = elements * table.at(speed);
            }
            if l.curve.is_some() {
                viscous = 0.0;
            }
            if l.lift_off && c.stiffness * d_s > 0.0 {
                return Err(TransientError::TensionAtRest {
                    connector: c.name.clone(),
                    force: c.stiffness * d_s,
                });
            }
        }
        let road = match &sim.input {
            TransientInput::Road(r) => r.wheels.iter().find(|w| w.0 == j).map(|w| {
                let sigma = if c.b == Attachment::Ground { 1.0 } else { -1.0 };
                (w.1, sigma)
            }),
            _ => None,
        };
        elements.push(Element {
            b: non_zero(bj),
            stiffness: c.stiffness,
            viscous,
            static_deflection: d_s,
            law,
            road,
        });
    }
    Ok(elements)
}

/// The non-zero entries of `v` with their indices.
fn non_zero(v: &DVector<f64>) -> Vec<(usize, f64)> {
    v.iter()
        .enumerate()
        .filter(|(_, v)| **v != 0.0)
        .map(|(i, v)| (i, *v))
        .collect()
}

/// The road surface of a road input, in the study's length units.
fn surface(sim: &Simulation, units: UnitSystem) -> Option<Surface> {
    match &sim.input {
        TransientInput::Road(r) => Some(match &r.surface {
            RoadSurface::Iso8608 { class, seed } => Surface::Random {
                road: RandomRoad::iso8608(*class, *seed),
                metres: units.to_si().length,
            },
            RoadSurface::Profile(p) => Surface::Profile(p.clone()),
        }),
        _ => None,
    }
}

impl<'a> Dynamics<'a> {
    fn new(
        model: &Model,
        network: &Network,
        case: &DampingCase,
        load: &Load,
        sim: &'a Simulation,
        units: UnitSystem,
    ) -> Result<Self, TransientError> {
        let n = model.size();
        let inv_mass: Vec<f64> = (0..n).map(|i| 1.0 / model.mass[(i, i)]).collect();
        let weights = weights(model, network, units);
        let x_static = DMatrix::lu(model.stiffness.clone())
            .solve(&weights)
            .ok_or_else(|| {
                TransientError::Unsupported("the stiffness matrix is singular".into())
            })?;
        Ok(Dynamics {
            n,
            sim,
            elements: elements(model, network, case, sim, &x_static)?,
            weights,
            inv_mass,
            load_vector: non_zero(&model.unit_load_vector(network, load.at)),
            surface: surface(sim, units),
            fade: road_fade_in(sim.duration),
        })
    }

    /// Road height and rate under a wheel `lag` behind the front one at time t, faded in.
    fn road_at(&self, t: f64, lag: f64) -> (f64, f64) {
        let (Some(s), TransientInput::Road(r)) = (&self.surface, &self.sim.input) else {
            return (0.0, 0.0);
        };
        let fade = self.fade;
        let (h, slope) = s.at(r.speed * t - lag);
        let (w, dw) = if t >= fade {
            (1.0, 0.0)
        } else {
            let p = std::f64::consts::PI / fade;
            (0.5 * (1.0 - (p * t).cos()), 0.5 * p * (p * t).sin())
        };
        (w * h, dw * h + w * r.speed * slope)
    }

    /// The applied force P(t).
    fn applied(&self, t: f64) -> f64 {
        match &self.sim.input {
            TransientInput::Drop(s) => s.at(t),
            TransientInput::Force(h) => h.at(t).0,
            TransientInput::Road(_) => 0.0,
        }
    }

    /// Total force of every connector at (t, x, v), tension positive.
    fn forces(&self, t: f64, y: &[f64], out: &mut [f64]) {
        let n = self.n;
        for (e, f) in self.elements.iter().zip(out.iter_mut()) {
            let mut d = 0.0;
            let mut dd = 0.0;
            for &(i, b) in &e.b {
                d += b * y[i];
                dd += b * y[n + i];
            }
            if let Some((lag, sigma)) = e.road {
                let (zr, vr) = self.road_at(t, lag);
                d -= sigma * zr;
                dd -= sigma * vr;
            }
            let mut total = e.stiffness * (e.static_deflection + d) + e.viscous * dd;
            if let Some(l) = e.law.map(|i| &self.sim.laws[i]) {
                if let Some(c) = &l.curve {
                    total += c.force(dd);
                }
                if let Some(fr) = &l.friction {
                    total += fr.force(dd);
                }
                if l.lift_off {
                    total = total.min(0.0);
                }
            }
            *f = total;
        }
    }

    /// dy/dt at (t, y); `f_buf` holds the connector forces on return.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64], f_buf: &mut [f64]) {
        let n = self.n;
        self.forces(t, y, f_buf);
        dy[..n].copy_from_slice(&y[n..]);
        let p = self.applied(t);
        for i in 0..n {
            dy[n + i] = self.weights[i];
        }
        for &(i, l) in &self.load_vector {
            dy[n + i] += p * l;
        }
        for (e, f) in self.elements.iter().zip(f_buf.iter()) {
            for &(i, b) in &e.b {
                dy[n + i] -= b * f;
            }
        }
        for i in 0..n {
            dy[n + i] *= self.inv_mass[i];
        }
    }
}

/// Integrate `sim` for the network under `case`, sampling `outputs`.
pub fn simulate(
    model: &Model,
    network: &Network,
    case: &DampingCase,
    load: &Load,
    outputs: &[Probe],
    sim: &Simulation,
    units: UnitSystem,
) -> Result<TransientRecord, TransientError> {
    let dynamics = Dynamics::new(model, network, case, load, sim, units)?;
    let samples = (sim.duration * sim.sample_rate_hz).round() as usize + 1;
    let time: Vec<f64> = (0..samples)
        .map(|i| i as f64 / sim.sample_rate_hz)
        .collect();
    let settings = Settings {
        relative_tolerance: sim.relative_tolerance,
        ..Settings::default()
    };
    let mut f_buf = vec![0.0; dynamics.elements.len()];
    let mut rhs = |t: f64, y: &[f64], dy: &mut [f64]| dynamics.rhs(t, y, dy, &mut f_buf);
    let states = integrate(&vec![0.0; 2 * dynamics.n], &time, &settings, &mut rhs)?;
    let probes: Vec<(DVector<f64>, u8)> = outputs
        .iter()
        .map(|p| (model.probe_vector(network, p.target), p.quantity.order()))
        .collect();
    Ok(record(&dynamics, network, &probes, time, &states))
}

/// The record of a run: the force channel, each output (`probes`: vector and derivative
/// order) and each lift-off connector's contact force at every sample.
fn record(
    d: &Dynamics,
    network: &Network,
    probes: &[(DVector<f64>, u8)],
    time: Vec<f64>,
    states: &[Vec<f64>],
) -> TransientRecord {
    let (n, sim, elements) = (d.n, d.sim, &d.elements);
    let samples = time.len();
    let mut record = TransientRecord {
        time: time.clone(),
        force: Vec::with_capacity(samples),
        outputs: vec![Vec::with_capacity(samples); probes.len()],
        contact: sim
            .laws
            .iter()
            .filter(|l| l.lift_off)
            .map(|l| (network.connectors[l.connector].name.clone(), Vec::new()))
            .collect(),
        static_deflection: elements.iter().map(|e| e.static_deflection).collect(),
    };
    let front = match &sim.input {
        TransientInput::Road(r) => r.wheels.first().map(|w| w.0),
        _ => None,
    };
    let mut dy = vec![0.0; 2 * n];
    let mut f_buf = vec![0.0; elements.len()];
    let mut f_all = vec![0.0; elements.len()];
    for (&t, y) in time.iter().zip(states) {
        d.rhs(t, y, &mut dy, &mut f_buf);
        d.forces(t, y, &mut f_all);
        let force = match front {
            Some(j) => -(f_all[j] - elements[j].stiffness * elements[j].static_deflection),
            None => d.applied(t),
        };
        record.force.push(force);
        for ((c, order), out) in probes.iter().zip(record.outputs.iter_mut()) {
            let part = match order {
                0 => &y[..n],
                1 => &y[n..],
                _ => &dy[n..],
            };
            out.push(c.iter().zip(part).map(|(a, b)| a * b).sum());
        }
        for (k, l) in sim.laws.iter().filter(|l| l.lift_off).enumerate() {
            record.contact[k].1.push(-f_all[l.connector]);
        }
    }
    record
}

/// The linear damping matrix the run uses for connectors without a law (each schedule's rate
/// above its switch), for comparisons with the frequency-domain model.
pub fn time_domain_case(case: &DampingCase) -> DampingCase {
    let mut out = case.clone();
    for r in &mut out.rates {
        r.below = None;
    }
    out
}

/// Generalised weight vector: −m·g on every body's bounce DOF (weights act at the c.g.).
fn weights(model: &Model, network: &Network, units: UnitSystem) -> DVector<f64> {
    let g = units.standard_gravity();
    let mut w = DVector::zeros(model.size());
    for (i, body) in network.bodies.iter().enumerate() {
        w[model.first_dof_of(i)] = -body.mass() * g;
    }
    w
}
