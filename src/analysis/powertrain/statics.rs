//! Static deflection and mount loads of body 0 under a force and moment at its c.g. (the
//! engine's weight; the drive-torque reaction, torque × first gear × final drive about the
//! crankshaft axis; or both).

use nalgebra::{DVector, Vector3};

use crate::model::spatial::{SpatialModel, SpatialSystem};

/// A static load case and its answer.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticCase {
    /// Name of the load case.
    pub name: String,
    /// Deflection of the c.g. (translation) and rotation (rad), global axes.
    pub translation: Vector3<f64>,
    /// Rotation, rad.
    pub rotation: Vector3<f64>,
    /// Per mount, in mount order.
    pub mounts: Vec<MountLoad>,
}

/// One mount's deflection and the force it puts on the body.
#[derive(Clone, Debug, PartialEq)]
pub struct MountLoad {
    /// Deflection of the mount in its principal axes u, v, w (body end relative to the other).
    pub deflection_local: Vector3<f64>,
    /// Force of the mount on the body, global axes (its z carries the weight: positive up).
    pub force_global: Vector3<f64>,
    /// The same force in the mount's principal axes.
    pub force_local: Vector3<f64>,
}

/// Solve K q = [force; moment] at body 0's c.g.; `None` when K is singular.
pub fn static_loads(
    system: &SpatialSystem,
    model: &SpatialModel,
    name: &str,
    force: Vector3<f64>,
    moment: Vector3<f64>,
) -> Option<StaticCase> {
    let n = system.size();
    let mut load = DVector::zeros(n);
    for i in 0..3 {
        load[i] = force[i];
        load[3 + i] = moment[i];
    }
    let q = model.stiffness.clone().cholesky()?.solve(&load);
    let mounts = system
        .mounts
        .iter()
        .map(|m| {
            let d = system.mount_deflection_map(m) * &q;
            let d = Vector3::new(d[0], d[1], d[2]);
            let r = m.orientation.0;
            let f = -(m.stiffness() * d);
            MountLoad {
                deflection_local: r.transpose() * d,
                force_global: f,
                force_local: r.transpose() * f,
            }
        })
        .collect();
    Some(StaticCase {
        name: name.to_string(),
        translation: Vector3::new(q[0], q[1], q[2]),
        rotation: Vector3::new(q[3], q[4], q[5]),
        mounts,
    })
}
