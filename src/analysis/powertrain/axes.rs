//! The torque-roll axis of the free powertrain and the elastic centre and elastic axes of
//! its mount set.
//!
//! * TRA: a torque t about the crankshaft turns the free body with angular acceleration
//!   I⁻¹ t, so the TRA passes through the c.g. along I⁻¹ t (§1.1: Stepp's decoupling asks the
//!   elastic axes to lie on the principal axes; for torque the axis that matters is the TRA).
//! * Elastic axes: with the compliance C = K⁻¹ about the c.g., a pure moment along an
//!   eigenvector e of the rotational block C_rr turns the body about e; the axis passes through
//!   p = cg + (θ × u)/|θ|² (θ = C_rr e, u = C_tr e the c.g.'s translation), and any translation
//!   left along e is the screw's pitch (u·θ)/|θ|² (zero for a true elastic axis).
//! * Elastic centre: the point where a force causes translation only,
//!   C_rt + C_rr [r]× = 0; in general no point satisfies that exactly, so r is the skew part of
//!   −C_rr⁻¹ C_rt and the symmetric part left over is reported as the residual (0: the elastic
//!   centre exists and the three elastic axes meet there).

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::model::spatial::{SpatialModel, SpatialSystem};

/// The torque-roll axis.
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueRollAxis {
    /// Unit vector along I⁻¹ t (t the crankshaft axis), sense chosen along t.
    pub direction: Vector3<f64>,
    /// The c.g. it passes through.
    pub point: Vector3<f64>,
    /// Angle between the TRA and the crankshaft axis, degrees.
    pub angle_to_crankshaft_deg: f64,
    /// Orthonormal frame: columns along the TRA, lateral, and the vertical-most normal.
    pub frame: Matrix3<f64>,
}

/// Torque-roll axis of body 0 for a torque about `crankshaft` (any length).
pub fn torque_roll_axis(
    system: &SpatialSystem,
    crankshaft: &Vector3<f64>,
) -> Option<TorqueRollAxis> {
    let body = &system.bodies[0];
    let t = crankshaft.try_normalize(0.0)?;
    let d = body.inertia.tensor().try_inverse()? * t;
    let mut direction = d.try_normalize(0.0)?;
    if direction.dot(&t) < 0.0 {
        direction = -direction;
    }
    let angle = direction.dot(&t).clamp(-1.0, 1.0).acos().to_degrees();
    Some(TorqueRollAxis {
        frame: frame_along(&direction),
        direction,
        point: body.centre_of_gravity,
        angle_to_crankshaft_deg: angle,
    })
}

/// Right-handed frame with first axis `d`, third axis the part of global z normal to `d`
/// (global x when `d` is nearly vertical).
pub fn frame_along(d: &Vector3<f64>) -> Matrix3<f64> {
    let up = if d.z.abs() < 0.9 {
        Vector3::z()
    } else {
        Vector3::x()
    };
    let e3 = (up - d * d.dot(&up)).normalize();
    let e2 = e3.cross(d);
    Matrix3::from_columns(&[*d, e2, e3])
}

/// One elastic axis.
#[derive(Clone, Debug, PartialEq)]
pub struct ElasticAxis {
    /// Unit direction.
    pub direction: Vector3<f64>,
    /// A point on the axis (the one nearest the c.g.).
    pub point: Vector3<f64>,
    /// Rotational stiffness about the axis, 1/c (moment per radian).
    pub rotational_stiffness: f64,
    /// Translation along the axis per radian (length/rad): 0 for a pure axis.
    pub screw_pitch: f64,
}

/// The elastic centre and axes of the mounts on body 0.
#[derive(Clone, Debug, PartialEq)]
pub struct ElasticAxes {
    /// Elastic centre (least squares, see the module).
    pub centre: Vector3<f64>,
    /// ‖sym(C_rr⁻¹ C_rt)‖ / ‖C_rr⁻¹ C_rt‖ (0 when an exact elastic centre exists; 1 when the
    /// coupling is all symmetric and no point decouples at all).
    pub centre_residual: f64,
    /// The three elastic axes, stiffest in rotation last.
    pub axes: [ElasticAxis; 3],
}

fn block(c: &nalgebra::DMatrix<f64>, r: usize, s: usize) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| c[(r + i, s + j)])
}

/// Elastic centre and axes; `None` when K is singular (see `check_restrained`).
pub fn elastic_axes(system: &SpatialSystem, model: &SpatialModel) -> Option<ElasticAxes> {
    let cg = system.bodies[0].centre_of_gravity;
    let k6 = model.stiffness.view((0, 0), (6, 6)).into_owned();
    let c = k6.cholesky()?.inverse();
    let (c_tr, c_rt, c_rr) = (block(&c, 0, 3), block(&c, 3, 0), block(&c, 3, 3));
    let s = -(c_rr.try_inverse()? * c_rt);
    let skew = (s - s.transpose()) * 0.5;
    let sym = (s + s.transpose()) * 0.5;
    let r = Vector3::new(skew[(2, 1)], skew[(0, 2)], skew[(1, 0)]);
    let norm = s.norm();
    let centre_residual = if norm > 0.0 { sym.norm() / norm } else { 0.0 };
    let eig = SymmetricEigen::new(c_rr);
    let mut order = [0usize, 1, 2];
    // Most compliant first: the softest rotation (usually roll) leads.
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let axes = order.map(|k| {
        let e: Vector3<f64> = eig.eigenvectors.column(k).into_owned();
        let theta = c_rr * e;
        let u = c_tr * e;
        let t2 = theta.norm_squared();
        ElasticAxis {
            direction: e,
            point: cg + theta.cross(&u) / t2,
            rotational_stiffness: 1.0 / eig.eigenvalues[k],
            screw_pitch: u.dot(&theta) / t2,
        }
    });
    Some(ElasticAxes {
        centre: cg + r,
        centre_residual,
        axes,
    })
}

/// Angle in degrees between two lines' directions (0 to 90, sense ignored).
pub fn angle_between_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    (a.dot(b).abs() / (a.norm() * b.norm()))
        .clamp(0.0, 1.0)
        .acos()
        .to_degrees()
}

/// Shortest distance between the lines (p, d) and (q, e).
pub fn line_distance(
    p: &Vector3<f64>,
    d: &Vector3<f64>,
    q: &Vector3<f64>,
    e: &Vector3<f64>,
) -> f64 {
    let n = d.cross(e);
    let w = q - p;
    if n.norm() < 1e-12 * d.norm() * e.norm() {
        return w.cross(d).norm() / d.norm();
    }
    w.dot(&n).abs() / n.norm()
}
