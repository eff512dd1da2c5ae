//! Undamped rigid-body modes and their kinetic-energy distribution.
//!
//! KED: the share of mode φ's kinetic energy in DOF i is e_i = φ_i (M φ)_i / φᵀ M φ. The
//! shares sum to exactly 1; with products of inertia the rotational block of M has
//! off-diagonal terms and a share can be slightly negative (energy exchanged between two
//! rotations), which is why the sum, not the absolute values, is normalised. In another frame
//! with axes E (columns), q = G q′ with G = diag(E, E) and M′ = Gᵀ M G.

use nalgebra::{DMatrix, DVector, Matrix3};

use crate::linalg::generalised_symmetric_eigen;
use crate::model::spatial::{Direction, SpatialModel};

/// An undamped mode of a spatial system.
#[derive(Clone, Debug)]
pub struct PowertrainMode {
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Eigenvalue ω², (rad/s)².
    pub eigenvalue: f64,
    /// Mass-normalised shape (φᵀ M φ = 1), global axes at each c.g.
    pub shape: DVector<f64>,
    /// KED of body 0's six DOFs at the c.g., global axes (x, y, z, roll, pitch, yaw).
    pub ked: [f64; 6],
    /// Direction with the largest share.
    pub dominant: Direction,
}

/// The direction with the largest share.
pub fn dominant(ked: &[f64; 6]) -> Direction {
    let mut best = 0;
    for i in 1..6 {
        if ked[i] > ked[best] {
            best = i;
        }
    }
    Direction::ALL[best]
}

/// Signed energy shares of `shape` under `mass` (summing to 1).
fn shares(mass: &DMatrix<f64>, shape: &DVector<f64>) -> DVector<f64> {
    let m_phi = mass * shape;
    let total = shape.dot(&m_phi);
    shape.component_mul(&m_phi) / total
}

fn first_six(v: &DVector<f64>) -> [f64; 6] {
    [v[0], v[1], v[2], v[3], v[4], v[5]]
}

/// Undamped modes, ascending; `None` when M is not positive definite.
pub fn powertrain_modes(model: &SpatialModel) -> Option<Vec<PowertrainMode>> {
    let eig = generalised_symmetric_eigen(&model.stiffness, &model.mass)?;
    Some(
        (0..eig.values.len())
            .map(|k| {
                let shape: DVector<f64> = eig.vectors.column(k).into_owned();
                let ked = first_six(&shares(&model.mass, &shape));
                PowertrainMode {
                    frequency_hz: eig.values[k].max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
                    eigenvalue: eig.values[k],
                    dominant: dominant(&ked),
                    ked,
                    shape,
                }
            })
            .collect(),
    )
}

/// KED of body 0's DOFs in the frame whose axes are the columns of `frame` (orthonormal):
/// translations along and rotations about those axes.
pub fn ked_in_frame(model: &SpatialModel, mode: &PowertrainMode, frame: &Matrix3<f64>) -> [f64; 6] {
    let n = model.mass.nrows();
    let mut g = DMatrix::identity(n, n);
    let e = DMatrix::from_column_slice(3, 3, frame.as_slice());
    g.view_mut((0, 0), (3, 3)).copy_from(&e);
    g.view_mut((3, 3), (3, 3)).copy_from(&e);
    let shape = g.transpose() * &mode.shape;
    let mass = g.transpose() * &model.mass * &g;
    first_six(&shares(&mass, &shape))
}
