//! A rigid body with six DOFs: mass, inertia tensor with its products, c.g.; and the names of
//! the six directions.

use nalgebra::{Matrix3, Vector3};

/// One of the six rigid-body directions at a c.g. (translations along and rotations about
/// the global axes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Translation along x (fore–aft).
    X,
    /// Translation along y (lateral).
    Y,
    /// Translation along z (bounce).
    Z,
    /// Rotation about x.
    Roll,
    /// Rotation about y.
    Pitch,
    /// Rotation about z.
    Yaw,
}

impl Direction {
    /// The six, in DOF order.
    pub const ALL: [Direction; 6] = [
        Direction::X,
        Direction::Y,
        Direction::Z,
        Direction::Roll,
        Direction::Pitch,
        Direction::Yaw,
    ];

    /// Index of this direction in a body's six DOFs.
    pub fn index(self) -> usize {
        Direction::ALL.iter().position(|&d| d == self).unwrap_or(0)
    }

    /// The lower-case name used in files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Direction::X => "x",
            Direction::Y => "y",
            Direction::Z => "z",
            Direction::Roll => "roll",
            Direction::Pitch => "pitch",
            Direction::Yaw => "yaw",
        }
    }

    /// True for roll, pitch and yaw.
    pub fn is_rotation(self) -> bool {
        self.index() >= 3
    }
}

/// Moments and products of inertia about the c.g. in global axes, products positive
/// (I_xy = ∫ x y dm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// I_xx (roll).
    pub xx: f64,
    /// I_yy (pitch; j1 in the thesis for the engine).
    pub yy: f64,
    /// I_zz (yaw).
    pub zz: f64,
    /// I_xy = ∫ x y dm.
    pub xy: f64,
    /// I_xz = ∫ x z dm.
    pub xz: f64,
    /// I_yz = ∫ y z dm.
    pub yz: f64,
}

impl Inertia {
    /// The tensor, with the products entered negatively (see the module's conventions).
    ///
    /// ```
    /// use shake::model::spatial::Inertia;
    /// // A point mass of 2 at (3, 4, 0): I_xy = m·x·y = 24, and the tensor holds −24.
    /// let i = Inertia { xx: 32.0, yy: 18.0, zz: 50.0, xy: 24.0, xz: 0.0, yz: 0.0 };
    /// assert_eq!(i.tensor()[(0, 1)], -24.0);
    /// ```
    pub fn tensor(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.xx, -self.xy, -self.xz, //
            -self.xy, self.yy, -self.yz, //
            -self.xz, -self.yz, self.zz,
        )
    }

    /// From a symmetric tensor (the inverse of [`Inertia::tensor`]).
    pub fn from_tensor(t: &Matrix3<f64>) -> Inertia {
        Inertia {
            xx: t[(0, 0)],
            yy: t[(1, 1)],
            zz: t[(2, 2)],
            xy: -t[(0, 1)],
            xz: -t[(0, 2)],
            yz: -t[(1, 2)],
        }
    }

    /// Principal moments, ascending.
    pub fn principal_moments(&self) -> [f64; 3] {
        let e = self.tensor().symmetric_eigenvalues();
        let mut v = [e[0], e[1], e[2]];
        v.sort_by(f64::total_cmp);
        v
    }
}

/// A rigid body with six DOFs at its c.g.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidBody {
    /// Name.
    pub name: String,
    /// Mass (m1 in the thesis for the engine/transmission).
    pub mass: f64,
    /// Inertia about the c.g., global axes.
    pub inertia: Inertia,
    /// Position of the c.g.
    pub centre_of_gravity: Vector3<f64>,
}
