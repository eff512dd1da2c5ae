//! A mount: position, orientation of its principal axes, three principal rates with viscous
//! damping and loss factors, from a body to ground or to another body.

use nalgebra::{Matrix3, Vector3};

/// Tolerance on orthonormality of a given set of axes (a rotation read from a file).
const ROTATION_TOLERANCE: f64 = 1e-6;

/// Why a set of axes is not a rotation.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OrientationError {
    /// An axis is not of unit length.
    #[error("axis {axis} has length {length}, not 1")]
    NotUnit {
        /// 0, 1, 2 for u, v, w.
        axis: usize,
        /// Its length.
        length: f64,
    },
    /// Two axes are not perpendicular.
    #[error("axes {a} and {b} are not perpendicular (dot product {dot})")]
    NotOrthogonal {
        /// First axis.
        a: usize,
        /// Second axis.
        b: usize,
        /// Their dot product.
        dot: f64,
    },
    /// The axes are orthonormal but left-handed: a reflection, not a rotation.
    #[error("the axes are left-handed (determinant {det}): a reflection, not a rotation")]
    Reflection {
        /// Determinant of the axes.
        det: f64,
    },
}

/// The rotation from a mount's principal axes (u, v, w) to global axes: its columns are
/// u, v, w in global coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orientation(pub Matrix3<f64>);

impl Orientation {
    /// Principal axes along the global axes.
    pub fn identity() -> Orientation {
        Orientation(Matrix3::identity())
    }

    /// R = R_z(yaw) R_y(pitch) R_x(roll), angles in radians (intrinsic z–y′–x″).
    pub fn from_euler(roll: f64, pitch: f64, yaw: f64) -> Orientation {
        let (sr, cr) = roll.sin_cos();
        let (sp, cp) = pitch.sin_cos();
        let (sy, cy) = yaw.sin_cos();
        let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cr, -sr, 0.0, sr, cr);
        let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
        let rz = Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
        Orientation(rz * ry * rx)
    }

    /// From the three principal axes u, v, w in global coordinates; they must be
    /// orthonormal and right-handed (within 1e-6).
    pub fn from_axes(axes: [Vector3<f64>; 3]) -> Result<Orientation, OrientationError> {
        for (axis, a) in axes.iter().enumerate() {
            let length = a.norm();
            if !length.is_finite() || (length - 1.0).abs() > ROTATION_TOLERANCE {
                return Err(OrientationError::NotUnit { axis, length });
            }
        }
        for (a, b) in [(0, 1), (0, 2), (1, 2)] {
            let dot = axes[a].dot(&axes[b]);
            if dot.abs() > ROTATION_TOLERANCE {
                return Err(OrientationError::NotOrthogonal { a, b, dot });
            }
        }
        let r = Matrix3::from_columns(&axes);
        let det = r.determinant();
        if det < 0.0 {
            return Err(OrientationError::Reflection { det });
        }
        Ok(Orientation(r))
    }
}

/// What a mount's second end is fixed to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MountEnd {
    /// The rigid foundation (the body shell treated as fixed).
    Ground,
    /// Another body of the system, by index.
    Body(usize),
}

/// A mount with three principal rates.
#[derive(Clone, Debug, PartialEq)]
pub struct Mount {
    /// Name.
    pub name: String,
    /// The body it carries, by index.
    pub body: usize,
    /// What its other end is fixed to.
    pub to: MountEnd,
    /// Elastic centre of the mount, global coordinates (both ends coincide at rest).
    pub position: Vector3<f64>,
    /// Principal axes.
    pub orientation: Orientation,
    /// Principal rates k_u, k_v, k_w.
    pub rates: [f64; 3],
    /// Viscous damping rates along u, v, w.
    pub damping: [f64; 3],
    /// Loss factors along u, v, w (hysteretic stiffness i·η·k).
    pub loss_factor: [f64; 3],
}

impl Mount {
    /// R diag(d) Rᵀ: a principal-axis diagonal in global axes.
    fn global(&self, d: [f64; 3]) -> Matrix3<f64> {
        let r = self.orientation.0;
        r * Matrix3::from_diagonal(&Vector3::from(d)) * r.transpose()
    }

    /// Stiffness in global axes, R diag(k) Rᵀ.
    pub fn stiffness(&self) -> Matrix3<f64> {
        self.global(self.rates)
    }

    /// Viscous damping in global axes.
    pub fn damping_matrix(&self) -> Matrix3<f64> {
        self.global(self.damping)
    }

    /// Hysteretic part in global axes, R diag(η k) Rᵀ.
    pub fn hysteretic(&self) -> Matrix3<f64> {
        let d = [0, 1, 2].map(|i| self.loss_factor[i] * self.rates[i]);
        self.global(d)
    }
}
