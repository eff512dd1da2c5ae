//! Is the model restrained? A DOF that no spring holds (a body joined to the rest only by
//! dampers, or not at all) makes K singular: no static deflection, no FRF at 0 Hz, a rigid-body
//! mode at 0 Hz. Say which DOF is free instead of returning infinities.
//!
//! Neighbours: uses `linalg`, `model::assembly`.

use nalgebra::Complex;

use super::assembly::Model;
use crate::linalg::{generalised_symmetric_eigen, kinetic_energy_shares};

/// The model has a zero-frequency (unrestrained) mode.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("the model is singular: DOF `{dof}` is free (no spring restrains it; {share:.0}% of the zero-frequency mode's kinetic energy)")]
pub struct SingularModel {
    /// The DOF with the largest kinetic-energy share in the zero-frequency mode.
    pub dof: String,
    /// That share, per cent.
    pub share: f64,
}

/// Relative size of an eigenvalue of M⁻¹K, against the largest, taken as zero.
const ZERO_EIGENVALUE: f64 = 1e-10;

/// Check K φ = ω² M φ has no zero root; name the freest DOF if it has.
pub fn check_restrained(model: &Model) -> Result<(), SingularModel> {
    let eig = generalised_symmetric_eigen(&model.stiffness, &model.mass).ok_or_else(|| {
        SingularModel {
            dof: model
                .dofs
                .first()
                .map(|d| d.name.clone())
                .unwrap_or_default(),
            share: 100.0,
        }
    })?;
    let n = eig.values.len();
    if n == 0 {
        return Ok(());
    }
    let largest = eig.values[n - 1].abs().max(f64::MIN_POSITIVE);
    if eig.values[0] > ZERO_EIGENVALUE * largest {
        return Ok(());
    }
    let phi: Vec<Complex<f64>> = eig
        .vectors
        .column(0)
        .iter()
        .map(|&v| Complex::new(v, 0.0))
        .collect();
    let shares = kinetic_energy_shares(&model.mass, &phi);
    let (i, share) = shares
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, s)| (i, *s))
        .unwrap_or((0, 1.0));
    Err(SingularModel {
        dof: model.dofs[i].name.clone(),
        share: share * 100.0,
    })
}
