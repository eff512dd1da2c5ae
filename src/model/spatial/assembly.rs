//! Assembly of a spatial system into M, K, C, H (six DOFs per body, in body order), and the
//! kinematics of a point on a body.

use nalgebra::{DMatrix, Matrix3, Matrix3x6, Vector3};

use super::body::{Direction, Inertia, RigidBody};
use super::mount::{Mount, MountEnd, Orientation};

/// Rigid bodies on mounts.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialSystem {
    /// Bodies; body `b` owns DOFs 6b..6b+6.
    pub bodies: Vec<RigidBody>,
    /// Mounts.
    pub mounts: Vec<Mount>,
}

/// Assembled matrices of a spatial system.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialModel {
    /// Mass matrix: per body diag(m, m, m) and the inertia tensor.
    pub mass: DMatrix<f64>,
    /// Stiffness Σ Tᵀ (R diag(k) Rᵀ) T over the mounts.
    pub stiffness: DMatrix<f64>,
    /// Viscous damping, assembled the same way.
    pub damping: DMatrix<f64>,
    /// Hysteretic (loss-factor) stiffness, assembled the same way.
    pub hysteretic: DMatrix<f64>,
}

/// Skew matrix [r]× with [r]× a = r × a.
fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

/// The 3×6 map from a body's DOFs (u, θ at its c.g.) to the displacement of the point at
/// `offset` from the c.g.: u + θ × r = [I, −[r]×] q.
pub fn point_map(offset: &Vector3<f64>) -> Matrix3x6<f64> {
    let mut t = Matrix3x6::zeros();
    t.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&Matrix3::identity());
    t.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(offset)));
    t
}

impl SpatialSystem {
    /// Number of DOFs, 6 per body.
    pub fn size(&self) -> usize {
        6 * self.bodies.len()
    }

    /// The 3 × n map from all DOFs to the displacement of the point `p` (global) on body `b`.
    pub fn point_on(&self, b: usize, p: &Vector3<f64>) -> DMatrix<f64> {
        let mut t = DMatrix::zeros(3, self.size());
        let local = point_map(&(p - self.bodies[b].centre_of_gravity));
        t.view_mut((0, 6 * b), (3, 6)).copy_from(&local);
        t
    }

    /// The 3 × n map from all DOFs to a mount's deflection (body end minus other end).
    pub fn mount_deflection_map(&self, mount: &Mount) -> DMatrix<f64> {
        let mut t = self.point_on(mount.body, &mount.position);
        if let MountEnd::Body(other) = mount.to {
            t -= self.point_on(other, &mount.position);
        }
        t
    }

    /// M, K, C, H.
    pub fn assemble(&self) -> SpatialModel {
        let n = self.size();
        let mut mass = DMatrix::zeros(n, n);
        for (b, body) in self.bodies.iter().enumerate() {
            for i in 0..3 {
                mass[(6 * b + i, 6 * b + i)] = body.mass;
            }
            let t = body.inertia.tensor();
            mass.view_mut((6 * b + 3, 6 * b + 3), (3, 3)).copy_from(&t);
        }
        let mut stiffness = DMatrix::zeros(n, n);
        let mut damping = DMatrix::zeros(n, n);
        let mut hysteretic = DMatrix::zeros(n, n);
        for mount in &self.mounts {
            let t = self.mount_deflection_map(mount);
            let tt = t.transpose();
            let into = |k: Matrix3<f64>| {
                let k = DMatrix::from_column_slice(3, 3, k.as_slice());
                &tt * k * &t
            };
            stiffness += into(mount.stiffness());
            damping += into(mount.damping_matrix());
            hysteretic += into(mount.hysteretic());
        }
        SpatialModel {
            mass,
            stiffness,
            damping,
            hysteretic,
        }
    }

    /// The same system turned rigidly by the rotation `r` about the global origin: c.g.s and
    /// mount positions move, inertia tensors become R I Rᵀ, mount axes R·axes.
    pub fn rotated(&self, r: &Matrix3<f64>) -> SpatialSystem {
        let bodies = self
            .bodies
            .iter()
            .map(|b| RigidBody {
                name: b.name.clone(),
                mass: b.mass,
                inertia: Inertia::from_tensor(&(r * b.inertia.tensor() * r.transpose())),
                centre_of_gravity: r * b.centre_of_gravity,
            })
            .collect();
        let mounts = self
            .mounts
            .iter()
            .map(|m| Mount {
                position: r * m.position,
                orientation: Orientation(r * m.orientation.0),
                ..m.clone()
            })
            .collect();
        SpatialSystem { bodies, mounts }
    }
}

impl SpatialModel {
    /// M and K restricted to the listed directions of body 0 (the other DOFs held fixed):
    /// `[Z, Pitch]` is the pitch plane.
    pub fn restricted(&self, directions: &[Direction]) -> (DMatrix<f64>, DMatrix<f64>) {
        let idx: Vec<usize> = directions.iter().map(|d| d.index()).collect();
        let pick =
            |a: &DMatrix<f64>| DMatrix::from_fn(idx.len(), idx.len(), |i, j| a[(idx[i], idx[j])]);
        (pick(&self.mass), pick(&self.stiffness))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sign convention of the products: a point mass m at (a, b, c) from the c.g. has
    /// kinetic energy ½ ωᵀ I ω with I = m(|r|² 1 − r rᵀ); its off-diagonal entries are
    /// −m a b, −m a c, −m b c, which `Inertia::tensor` gives from positive products m a b ….
    #[test]
    fn products_of_inertia_are_positive_integrals_entered_negatively() {
        let (m, r) = (2.0, Vector3::new(3.0, 4.0, -5.0));
        let exact = (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * m;
        let i = Inertia {
            xx: m * (r.y * r.y + r.z * r.z),
            yy: m * (r.x * r.x + r.z * r.z),
            zz: m * (r.x * r.x + r.y * r.y),
            xy: m * r.x * r.y,
            xz: m * r.x * r.z,
            yz: m * r.y * r.z,
        };
        assert_eq!(i.tensor(), exact);
        assert_eq!(Inertia::from_tensor(&exact), i);
    }

    #[test]
    fn a_point_moves_with_the_rotation() {
        let t = point_map(&Vector3::new(1.0, 0.0, 0.0));
        // A pitch θ_y (about +y) moves a point ahead of the c.g. down: u_z = −x θ_y.
        let q = nalgebra::Vector6::new(0.0, 0.0, 0.0, 0.0, 0.1, 0.0);
        assert_eq!(t * q, Vector3::new(0.0, 0.0, -0.1));
    }
}
