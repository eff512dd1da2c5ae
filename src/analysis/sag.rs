//! Static deflection of a network at rest under gravity: K x = w, with w each body's weight
//! m·g at its c.g. (down), and each connector's deflection bᵀx and spring force k·bᵀx. The
//! pitch-plane model's mounts carry the engine's weight statically determinately (two mounts,
//! bounce and pitch), so a mount's sag is its share of the weight over its static rate:
//! halve the rate and the sag doubles. What this cannot say — the wind-up under drive torque
//! (torque roll) — needs the spatial powertrain model (`analysis::powertrain::statics`).
//!
//! Neighbours: `model::assembly` (K and the incidence vectors b); used by `commands::mounts`.

use nalgebra::DVector;

use crate::model::{Model, Network};
use crate::units::UnitSystem;

/// One connector at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConnectorSag {
    /// Deflection bᵀx, study length units: (motion of end a) − (motion of end b); negative
    /// when end a (the engine, for a mount written from it) sits lower than end b.
    pub deflection: f64,
    /// Spring force k·bᵀx, study force units (the spring part only: dampers carry no static
    /// load).
    pub force: f64,
}

/// Generalised weight vector: −m·g on every body's bounce DOF (weights act at the c.g.).
pub fn weight_vector(model: &Model, network: &Network, units: UnitSystem) -> DVector<f64> {
    let g = units.standard_gravity();
    let mut w = DVector::zeros(model.size());
    for (i, body) in network.bodies.iter().enumerate() {
        w[model.first_dof_of(i)] = -body.mass() * g;
    }
    w
}

/// Each connector's static deflection and spring force under the bodies' weights, in
/// connector order; `None` when K is singular (a body free to drift: no static solution).
pub fn static_sag(network: &Network, units: UnitSystem) -> Option<Vec<ConnectorSag>> {
    let model = Model::assemble(network);
    let w = weight_vector(&model, network, units);
    let x = model.stiffness.clone().lu().solve(&w)?;
    if !x.iter().all(|v| v.is_finite()) {
        return None;
    }
    Some(
        network
            .connectors
            .iter()
            .zip(&model.incidence)
            .map(|(c, b)| {
                let deflection = b.dot(&x);
                ConnectorSag {
                    deflection,
                    force: c.stiffness * deflection,
                }
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::network::{Attachment, Body, BodyKind, Connector, RateSchedule};

    fn one_mass(mass: f64, k: f64) -> Network {
        Network {
            bodies: vec![Body {
                name: "engine".into(),
                kind: BodyKind::Point { mass },
            }],
            connectors: vec![Connector {
                name: "mount".into(),
                a: Attachment::Body { body: 0, x: 0.0 },
                b: Attachment::Ground,
                stiffness: k,
                damping: RateSchedule::constant(0.0),
                loss_factor: 0.0,
            }],
        }
    }

    #[test]
    fn one_mass_on_one_spring_sags_m_g_over_k() {
        let (m, k) = (1.01, 2720.0);
        let g = UnitSystem::Imperial.standard_gravity();
        let s = static_sag(&one_mass(m, k), UnitSystem::Imperial).expect("a static solution");
        assert!((s[0].deflection + m * g / k).abs() < 1e-12 * m * g / k);
        assert!((s[0].force + m * g).abs() < 1e-9 * m * g);
        let soft = static_sag(&one_mass(m, k / 2.0), UnitSystem::Imperial).unwrap();
        assert!((soft[0].deflection / s[0].deflection - 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_free_body_has_no_static_solution() {
        let mut n = one_mass(1.0, 100.0);
        n.connectors.clear();
        assert_eq!(static_sag(&n, UnitSystem::Imperial), None);
    }
}
