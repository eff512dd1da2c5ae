//! The thesis's hand estimates, computed exactly: single-DOF decoupled frequencies
//! (eqs 3.3(2)–(7)) and damping factors (eqs 3.4(3)–(7)), and two-DOF bounce/pitch
//! frequencies with their centres of oscillation (A.2.3, A.2.4, where the thesis reads
//! Mather's charts instead of solving).
//!
//! Neighbours: uses `linalg`, `model`; used by `commands::mounts`, `commands::summary`,
//! `optimise::design`, `optimise::evaluate`, `study::error`, `study::optimisation`.

use std::f64::consts::PI;

use nalgebra::DMatrix;

use crate::model::{Attachment, DampingCase, Network};

/// A decoupled single-DOF estimate (eqs 3.3(2)–(7), 3.4(3)–(7)): the named bodies' total mass
/// bouncing on the named connectors, everything else held fixed.
#[derive(Clone, Debug, PartialEq)]
pub struct DecoupledEstimate {
    /// Name (`front_axle_hop` …).
    pub name: String,
    /// Bodies whose masses are summed.
    pub bodies: Vec<usize>,
    /// Connectors whose rates are summed.
    pub connectors: Vec<usize>,
    /// A connector whose critical viscous rate to report (A.3: V3 crit), the others' rates kept.
    pub critical_for: Option<usize>,
    /// Where the thesis gives it.
    pub source: String,
}

/// A two-DOF bounce/pitch estimate (A.2.3, A.2.4): one rigid body (with extra masses lumped
/// into its bounce mass) on the named connectors, their other ends held fixed.
#[derive(Clone, Debug, PartialEq)]
pub struct BouncePitchEstimate {
    /// Name (`engine_on_mounts` …).
    pub name: String,
    /// The rigid body whose stations and pitch inertia are used.
    pub body: usize,
    /// Bodies whose masses are added to the bounce mass (no pitch inertia: the thesis's
    /// "one lumped body" of A.2.4 gives none).
    pub add_masses: Vec<usize>,
    /// Connectors with one end on `body`.
    pub connectors: Vec<usize>,
    /// Where the thesis gives it.
    pub source: String,
}

/// A decoupled single-DOF estimate.
#[derive(Clone, Debug, PartialEq)]
pub struct DecoupledResult {
    /// Estimate name.
    pub name: String,
    /// w = (1/2π) √(Σk / Σm), Hz (eq. 3.3(1)).
    pub frequency_hz: f64,
    /// η = w (Σv) / 2(Σk), with w in rad/s and the connectors' table rates (eq. 3.4(3)–(7)).
    pub damping_factor: f64,
    /// The same with each rate taken at the estimate's own frequency (differs where a rate
    /// switches below a frequency, §3.8.2).
    pub damping_factor_at_own_frequency: f64,
    /// The rate of the `critical_for` connector that makes η = 1 with the others' rates kept
    /// (A.3: V3 crit.w = 19.2, V3 crit.b = 23 lbf·s/in).
    pub critical_rate: Option<f64>,
    /// Σm.
    pub mass: f64,
    /// Σk.
    pub stiffness: f64,
    /// Σv (table rates).
    pub damping_rate: f64,
}

/// Evaluate a decoupled estimate with the rates of `case`.
pub fn decoupled(
    network: &Network,
    case: &DampingCase,
    est: &DecoupledEstimate,
) -> DecoupledResult {
    let mass: f64 = est.bodies.iter().map(|&b| network.bodies[b].mass()).sum();
    let stiffness: f64 = est
        .connectors
        .iter()
        .map(|&c| network.connectors[c].stiffness)
        .sum();
    let omega = (stiffness / mass).sqrt();
    let frequency_hz = omega / (2.0 * PI);
    let damping_rate: f64 = est.connectors.iter().map(|&c| case.rates[c].rate).sum();
    let rate_here: f64 = est
        .connectors
        .iter()
        .map(|&c| case.rates[c].at(frequency_hz))
        .sum();
    let critical_rate = est
        .critical_for
        .map(|j| 2.0 * stiffness / omega - (damping_rate - case.rates[j].rate));
    DecoupledResult {
        name: est.name.clone(),
        frequency_hz,
        damping_factor: omega * damping_rate / (2.0 * stiffness),
        damping_factor_at_own_frequency: omega * rate_here / (2.0 * stiffness),
        critical_rate,
        mass,
        stiffness,
        damping_rate,
    }
}

/// One mode of a two-DOF bounce/pitch system.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BouncePitchMode {
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Station of the node (the centre of oscillation, where z + xθ = 0), positive forward
    /// of the c.g.; infinite for pure bounce.
    pub centre_of_oscillation: f64,
}

/// The two modes of a bounce/pitch estimate, ascending in frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct BouncePitchResult {
    /// Estimate name.
    pub name: String,
    /// Bounce mass used (body plus added masses).
    pub mass: f64,
    /// Pitch inertia used (the body's).
    pub inertia: f64,
    /// Mather's p = Σk, q = Σk·x, r = Σk·x² (A.2.3), in the study's units.
    pub p: f64,
    /// q = Σ k x.
    pub q: f64,
    /// r = Σ k x².
    pub r: f64,
    /// Lower and higher mode.
    pub modes: [BouncePitchMode; 2],
}

/// Solve a bounce/pitch estimate exactly.
pub fn bounce_pitch(network: &Network, est: &BouncePitchEstimate) -> BouncePitchResult {
    let body = &network.bodies[est.body];
    let inertia = match body.kind {
        crate::model::BodyKind::Rigid { inertia, .. } => inertia,
        crate::model::BodyKind::Point { .. } => 0.0,
        crate::model::BodyKind::Flexible(ref f) => f.rigid_properties().2,
    };
    let mass = body.mass()
        + est
            .add_masses
            .iter()
            .map(|&b| network.bodies[b].mass())
            .sum::<f64>();
    let (mut p, mut q, mut r) = (0.0, 0.0, 0.0);
    for &c in &est.connectors {
        let conn = &network.connectors[c];
        let x = [conn.a, conn.b]
            .into_iter()
            .find_map(|a| match a {
                Attachment::Body { body: b, x } if b == est.body => Some(x),
                _ => None,
            })
            .unwrap_or(0.0);
        p += conn.stiffness;
        q += conn.stiffness * x;
        r += conn.stiffness * x * x;
    }
    let k = DMatrix::from_row_slice(2, 2, &[p, q, q, r]);
    let m = DMatrix::from_row_slice(2, 2, &[mass, 0.0, 0.0, inertia]);
    let modes = match crate::linalg::generalised_symmetric_eigen(&k, &m) {
        Some(e) => {
            let mode = |i: usize| {
                let (z, th) = (e.vectors[(0, i)], e.vectors[(1, i)]);
                BouncePitchMode {
                    frequency_hz: e.values[i].max(0.0).sqrt() / (2.0 * PI),
                    centre_of_oscillation: if th == 0.0 { f64::INFINITY } else { -z / th },
                }
            };
            [mode(0), mode(1)]
        }
        None => {
            [BouncePitchMode {
                frequency_hz: f64::NAN,
                centre_of_oscillation: f64::NAN,
            }; 2]
        }
    };
    BouncePitchResult {
        name: est.name.clone(),
        mass,
        inertia,
        p,
        q,
        r,
        modes,
    }
}
