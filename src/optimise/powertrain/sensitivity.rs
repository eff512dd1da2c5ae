//! Analytic derivatives of the layout problem with respect to its unit-cube variables.
//!
//! Each variable u_j moves the rates or positions of its linked mounts; for each such mount m
//! it changes the global stiffness k_m = R diag(k) Rᵀ (a rate: ∂k = a aᵀ · k ln(high/low), a
//! the principal axis, k the mount's rate) or the deflection map T_m = [I, −[r]×] (a position coordinate c:
//! ∂T = [0, −[e_c]×] · sign · (high − low)), and so ∂K = Σ ∂Tᵀ k T + Tᵀ k ∂T + Tᵀ ∂k T.
//!
//! For mass-normalised φ and constant M: dλ_i = φ_iᵀ ∂K φ_i and dφ_i = Σ_{k≠i} φ_k
//! (φ_kᵀ ∂K φ_i)/(λ_i − λ_k) (exact: all six modes are at hand); the KED share ψ_d (M′ψ)_d is
//! differentiated through ψ = Gᵀφ; each static deflection through dq = −K⁻¹ ∂K q.
//!
//! Neighbours: the problem of [`super::powertrain`]; read by its linearisation and by
//! [`super::limits`].

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::{frame_matrix, Knob, LayoutDesign, LayoutProblem};
use crate::model::spatial::{MountEnd, SpatialSystem};

/// One variable's effect on one mount: (mount index, ∂k_m global 3 × 3, ∂T_m 3 × n).
pub(crate) type MountDerivative = (usize, Matrix3<f64>, DMatrix<f64>);

/// Per variable, its effect on each mount it moves.
pub(crate) fn mount_derivatives(
    problem: &LayoutProblem,
    system: &SpatialSystem,
) -> Vec<Vec<MountDerivative>> {
    let n = system.size();
    problem
        .variables
        .iter()
        .map(|v| {
            v.mounts
                .iter()
                .map(|&(m, sign)| {
                    let mount = &system.mounts[m];
                    match v.knob {
                        Knob::Rate(a) => {
                            let axis = mount.orientation.0.column(a).into_owned();
                            // The mount's own rate: the variable's value unless a caller
                            // scaled it (a robust scenario's scatter factor on top).
                            let scale = mount.rates[a] * (v.high / v.low).ln();
                            (m, axis * axis.transpose() * scale, DMatrix::zeros(3, n))
                        }
                        Knob::Position(c) => {
                            let mut e = Vector3::zeros();
                            e[c] = sign * (v.high - v.low);
                            let skew = Matrix3::new(0.0, -e.z, e.y, e.z, 0.0, -e.x, -e.y, e.x, 0.0);
                            let mut dt = DMatrix::zeros(3, n);
                            let b = 6 * mount.body;
                            for r in 0..3 {
                                for s in 0..3 {
                                    dt[(r, b + 3 + s)] = -skew[(r, s)];
                                }
                            }
                            if let MountEnd::Body(o) = mount.to {
                                for r in 0..3 {
                                    for s in 0..3 {
                                        dt[(r, 6 * o + 3 + s)] += skew[(r, s)];
                                    }
                                }
                            }
                            (m, Matrix3::zeros(), dt)
                        }
                    }
                })
                .collect()
        })
        .collect()
}

fn dyn3(k: &Matrix3<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(3, 3, k.as_slice())
}

/// ∂K/∂u_j for every variable, from its mount derivatives.
pub(crate) fn stiffness_derivatives(
    system: &SpatialSystem,
    mounts: &[Vec<MountDerivative>],
) -> Vec<DMatrix<f64>> {
    let n = system.size();
    mounts
        .iter()
        .map(|list| {
            let mut dk = DMatrix::zeros(n, n);
            for (m, dkm, dt) in list {
                let mount = &system.mounts[*m];
                let t = system.mount_deflection_map(mount);
                let k = dyn3(&mount.stiffness());
                dk += dt.transpose() * &k * &t + t.transpose() * &k * dt;
                dk += t.transpose() * dyn3(dkm) * &t;
            }
            dk
        })
        .collect()
}

/// Analytic derivatives of frequencies, KED, sag and static deflections with respect to the
/// unit-cube variables.
pub struct Sensitivities {
    /// df_k/du_j, Hz.
    pub frequency: Vec<Vec<f64>>,
    /// dKED_k,i/du_j, per mode k, direction i, variable j.
    pub ked: Vec<[Vec<f64>; 6]>,
    /// dδ_z/du_j of the static deflection under the weight.
    pub sag: Vec<f64>,
    /// dq_c/du_j of each static load case's deflection, [case][variable].
    pub statics: Vec<Vec<DVector<f64>>>,
    mounts: Vec<Vec<MountDerivative>>,
}

impl Sensitivities {
    /// At design `d` of `problem` (M does not depend on the layout).
    pub fn new(problem: &LayoutProblem, d: &LayoutDesign) -> Sensitivities {
        let mounts = mount_derivatives(problem, &d.system);
        let dks = stiffness_derivatives(&d.system, &mounts);
        let n = dks.len();
        let phi = &d.shapes;
        let lam = &d.eigenvalues;
        let model = d.system.assemble();
        let g = frame_matrix(&problem.frame);
        let mass_f = g.transpose() * &model.mass * &g;
        let mut frequency = vec![vec![0.0; n]; 6];
        let mut ked: Vec<[Vec<f64>; 6]> = (0..6)
            .map(|_| std::array::from_fn(|_| vec![0.0; n]))
            .collect();
        let chol = model.stiffness.clone().cholesky();
        let mut sag = vec![0.0; n];
        let mut statics = vec![Vec::with_capacity(n); d.statics.len()];
        let scale = lam.iter().fold(f64::MIN_POSITIVE, |a, l| a.max(l.abs()));
        let psis: Vec<DVector<f64>> = (0..6).map(|k| g.transpose() * phi.column(k)).collect();
        let m_psis: Vec<DVector<f64>> = psis.iter().map(|p| &mass_f * p).collect();
        for (j, dk) in dks.iter().enumerate() {
            // Modal coordinates of ∂K: P = Φᵀ ∂K Φ.
            let p = phi.transpose() * dk * phi;
            for k in 0..6 {
                frequency[k][j] =
                    p[(k, k)] / (4.0 * std::f64::consts::PI * lam[k].max(f64::MIN_POSITIVE).sqrt());
                let mut dphi = DVector::zeros(6);
                for i in 0..6 {
                    // A repeated eigenvalue has no unique shape derivative; its pair is skipped.
                    if i != k && (lam[k] - lam[i]).abs() > 1e-12 * scale {
                        dphi += phi.column(i) * (p[(i, k)] / (lam[k] - lam[i]));
                    }
                }
                let dpsi = g.transpose() * dphi;
                let m_dpsi = &mass_f * &dpsi;
                for i in 0..6 {
                    ked[k][i][j] = dpsi[i] * m_psis[k][i] + psis[k][i] * m_dpsi[i];
                }
            }
            if let Some(c) = &chol {
                if problem.sag.is_some() {
                    sag[j] = -c.solve(&(dk * &d.deflection))[2];
                }
                for (case, q) in d.statics.iter().enumerate() {
                    statics[case].push(-c.solve(&(dk * q)));
                }
            }
        }
        Sensitivities {
            frequency,
            ked,
            sag,
            statics,
            mounts,
        }
    }

    /// d(T_m q_c)/du_j for every variable j: ∂T q + T dq.
    pub(crate) fn mount_deflection(
        &self,
        case: usize,
        mount: usize,
        t: &DMatrix<f64>,
        q: &DVector<f64>,
    ) -> Vec<Vector3<f64>> {
        (0..self.mounts.len())
            .map(|j| {
                let mut v = t * &self.statics[case][j];
                for (m, _, dt) in &self.mounts[j] {
                    if *m == mount {
                        v += dt * q;
                    }
                }
                Vector3::new(v[0], v[1], v[2])
            })
            .collect()
    }

    /// Per variable, its effect on each mount it moves (∂k_m, ∂T_m).
    pub(crate) fn mount_derivatives(&self) -> &[Vec<MountDerivative>] {
        &self.mounts
    }

    /// ∂k_m/∂u_j (global 3 × 3; zero when u_j does not move mount m's rates).
    pub(crate) fn mount_stiffness(&self, j: usize, mount: usize) -> Matrix3<f64> {
        self.mounts[j]
            .iter()
            .filter(|(m, _, _)| *m == mount)
            .map(|(_, dk, _)| *dk)
            .sum()
    }
}
