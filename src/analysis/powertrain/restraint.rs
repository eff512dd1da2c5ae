//! Is every rigid-body motion restrained? If not, which one is free — named as a motion an
//! engineer recognises (a rotation about an axis through a point, or a translation).

use nalgebra::{SymmetricEigen, Vector3};

use crate::model::spatial::{Direction, SpatialModel, SpatialSystem};

/// Relative size below which a stiffness eigenvalue counts as zero.
const FREE_TOLERANCE: f64 = 1e-9;

/// A rigid-body motion of body 0 that the mounts do not resist.
#[derive(Clone, Debug, PartialEq)]
pub enum Unrestrained {
    /// Rotation about an axis through `point`, nearest the global `direction`.
    Rotation {
        /// roll, pitch or yaw: the global axis nearest the free axis.
        direction: Direction,
        /// Unit vector of the free axis.
        axis: Vector3<f64>,
        /// A point on it.
        point: Vector3<f64>,
    },
    /// Translation nearest the global `direction`.
    Translation {
        /// x, y or z.
        direction: Direction,
        /// Unit vector of the free translation.
        along: Vector3<f64>,
    },
}

/// Rounding noise shown as 0 rather than −0.000.
fn tidy(v: &Vector3<f64>) -> Vector3<f64> {
    v.map(|c| if c.abs() < 5e-5 { 0.0 } else { c })
}

impl std::fmt::Display for Unrestrained {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Unrestrained::Rotation {
                direction,
                axis,
                point,
            } => {
                let (axis, point) = (tidy(axis), tidy(point));
                write!(
                f,
                "{} (rotation about the axis ({:.3}, {:.3}, {:.3}) through ({:.4}, {:.4}, {:.4}))",
                direction.name(),
                axis.x,
                axis.y,
                axis.z,
                point.x,
                point.y,
                point.z
            )
            }
            Unrestrained::Translation { direction, along } => {
                let along = tidy(along);
                write!(
                    f,
                    "{} (translation along ({:.3}, {:.3}, {:.3}))",
                    direction.name(),
                    along.x,
                    along.y,
                    along.z
                )
            }
        }
    }
}

fn nearest(v: &Vector3<f64>, offset: usize) -> Direction {
    let i = v.iamax();
    Direction::ALL[offset + i]
}

/// The first free motion of a one-body system, or `Ok` when K is positive definite. The
/// length scale that makes rotations and translations comparable is the largest distance
/// of a mount from the c.g. (1 when there is none).
pub fn check_restrained(system: &SpatialSystem, model: &SpatialModel) -> Result<(), Unrestrained> {
    let eig = SymmetricEigen::new(model.stiffness.clone());
    let cg = system.bodies[0].centre_of_gravity;
    let length = system
        .mounts
        .iter()
        .map(|m| (m.position - cg).norm())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let length = if length > 0.0 && length.is_finite() {
        length
    } else {
        1.0
    };
    // Stiffness of each eigenvector measured as a force or moment per unit motion at the
    // length scale, so translations and rotations compare.
    let scaled: Vec<f64> = (0..eig.eigenvalues.len())
        .map(|k| {
            let v = eig.eigenvectors.column(k);
            let u = Vector3::new(v[0], v[1], v[2]);
            let t = Vector3::new(v[3], v[4], v[5]);
            let motion = (u.norm_squared() + (t * length).norm_squared()).max(f64::MIN_POSITIVE);
            eig.eigenvalues[k] / motion
        })
        .collect();
    let largest = scaled.iter().cloned().fold(0.0, f64::max);
    let Some(k) = (0..scaled.len()).find(|&k| scaled[k] <= FREE_TOLERANCE * largest) else {
        return Ok(());
    };
    let v = eig.eigenvectors.column(k);
    let u = Vector3::new(v[0], v[1], v[2]);
    let theta = Vector3::new(v[3], v[4], v[5]);
    if theta.norm() * length > 1e-6 * u.norm() {
        let axis = theta.normalize();
        // The c.g. moves by u = θ × (cg − p); the axis passes through p = cg + (θ × u)/|θ|².
        let point = cg + theta.cross(&u) / theta.norm_squared();
        Err(Unrestrained::Rotation {
            direction: nearest(&axis, 3),
            axis,
            point,
        })
    } else {
        let along = u.normalize();
        Err(Unrestrained::Translation {
            direction: nearest(&along, 0),
            along,
        })
    }
}
