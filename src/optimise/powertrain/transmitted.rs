//! The peak force transmitted through mounts over an rpm range as a layout constraint (issue 13
//! item 5): for each excitation (firing-order torque, secondary force) and each named mount, the
//! largest |F_m| over the range, every local maximum of the rpm grid refined by golden section.
//!
//! At speed Ω the excitation acts at ω = order · Ω and the system solves
//! Z q = f with Z = K + iH − ω²M + iωC; mount m transmits F_m = z_m T_m q,
//! z_m = k_m + i h_m + iω c_m (its complex stiffness in global axes, h_m = R diag(η k) Rᵀ). The
//! viscous rates c stay as the study writes them when a rate variable moves; the loss-factor
//! part follows the rate (η is a property of the rubber).
//!
//! Gradients at a peak are taken at its fixed rpm: at an interior maximum d|F|/drpm = 0, so
//! the peak's total derivative is its partial one (the envelope theorem); at a range end the
//! rpm is fixed anyway. With the mount derivatives of [`super::sensitivity`] (∂k_m, ∂T_m):
//! ∂z_m = ∂k_m (1 + iη_a) for a rate along axis a, ∂Z = Σ ∂Tᵀ z T + Tᵀ z ∂T + Tᵀ ∂z T,
//! dq = −Z⁻¹ ∂Z q (the LU of Z at hand), dF_m = ∂z_m T q + z_m ∂T q + z_m T dq and
//! d|F| = Re(F^H dF)/|F|. `tests/powertrain_transmitted.rs` checks them against central
//! differences and the peak against the closed form of a body bouncing on four mounts.
//!
//! Neighbours: the problem and design of [`super::powertrain`], the mount derivatives of
//! [`super::sensitivity`], the excitations of `analysis::powertrain`.

use nalgebra::{Complex, DMatrix, DVector, Matrix3};

use super::sensitivity::MountDerivative;
use super::Knob;
use super::LayoutProblem;
use crate::analysis::powertrain::Excitation;
use crate::model::spatial::{SpatialModel, SpatialSystem};

type C64 = Complex<f64>;

/// Relative rpm width golden section refines a peak to: the peak value is then exact to
/// rounding (|F| is flat to second order there).
const RPM_TOLERANCE: f64 = 1e-10;

/// The transmitted-force constraint: peak |F_m| ≤ `limit` for every excitation, mount and rpm.
#[derive(Clone, Debug, PartialEq)]
pub struct TransmittedForceLimit {
    /// Mount indices (every mount when the study names none).
    pub mounts: Vec<usize>,
    /// The excitations whose responses count, each on its own (they are separate load cases).
    pub excitations: Vec<Excitation>,
    /// Engine speeds of the scan, rev/min, ascending (the range's ends included).
    pub rpm: Vec<f64>,
    /// Largest force magnitude allowed, the study's force unit.
    pub limit: f64,
}

/// One peak of |F_m| over the rpm range.
#[derive(Clone, Debug, PartialEq)]
pub struct ForcePeak {
    /// Index into the limit's excitations.
    pub excitation: usize,
    /// Mount index.
    pub mount: usize,
    /// Engine speed of the peak, rev/min.
    pub rpm: f64,
    /// |F_m| there, the study's force unit.
    pub force: f64,
}

fn complex3(m: &Matrix3<f64>) -> DMatrix<C64> {
    DMatrix::from_fn(3, 3, |r, c| C64::new(m[(r, c)], 0.0))
}

fn complex(m: &DMatrix<f64>) -> DMatrix<C64> {
    m.map(|v| C64::new(v, 0.0))
}

/// The forced response at one speed: ω, the LU of Z(ω) and q.
struct Solved {
    omega: f64,
    lu: nalgebra::LU<C64, nalgebra::Dyn, nalgebra::Dyn>,
    q: DVector<C64>,
}

/// What a scan needs of the system, assembled once.
struct Dynamics<'a> {
    system: &'a SpatialSystem,
    k: DMatrix<C64>,
    m: DMatrix<f64>,
    c: DMatrix<f64>,
    maps: Vec<DMatrix<C64>>,
}

impl<'a> Dynamics<'a> {
    fn new(system: &'a SpatialSystem, model: &SpatialModel) -> Dynamics<'a> {
        let i = C64::new(0.0, 1.0);
        Dynamics {
            system,
            k: complex(&model.stiffness) + complex(&model.hysteretic) * i,
            m: model.mass.clone(),
            c: model.damping.clone(),
            maps: system
                .mounts
                .iter()
                .map(|mt| complex(&system.mount_deflection_map(mt)))
                .collect(),
        }
    }

    /// z_m(ω) = k_m + i h_m + iω c_m, global axes.
    fn mount_impedance(&self, mount: usize, omega: f64) -> DMatrix<C64> {
        let mt = &self.system.mounts[mount];
        complex3(&mt.stiffness())
            + complex3(&mt.hysteretic()) * C64::new(0.0, 1.0)
            + complex3(&mt.damping_matrix()) * C64::new(0.0, omega)
    }

    fn solve(&self, excitation: &Excitation, rpm: f64) -> Option<Solved> {
        let crank = rpm / 60.0 * 2.0 * std::f64::consts::PI;
        let omega = excitation.order() * crank;
        let n = self.k.nrows();
        let z = DMatrix::from_fn(n, n, |r, c| {
            self.k[(r, c)] + C64::new(-omega * omega * self.m[(r, c)], omega * self.c[(r, c)])
        });
        let f = excitation
            .load(self.system, crank)
            .map(|v| C64::new(v, 0.0));
        let lu = z.lu();
        let q = lu.solve(&f)?;
        Some(Solved { omega, lu, q })
    }

    fn force(&self, s: &Solved, mount: usize) -> DVector<C64> {
        self.mount_impedance(mount, s.omega) * (&self.maps[mount] * &s.q)
    }

    fn magnitude(&self, excitation: &Excitation, mount: usize, rpm: f64) -> Option<f64> {
        let s = self.solve(excitation, rpm)?;
        Some(self.force(&s, mount).norm())
    }

    /// Golden section for the maximum of |F_m| in [a, b].
    fn refine(&self, e: &Excitation, mount: usize, mut a: f64, mut b: f64) -> Option<(f64, f64)> {
        let inv_phi = (5f64.sqrt() - 1.0) / 2.0;
        let mut c = b - inv_phi * (b - a);
        let mut d = a + inv_phi * (b - a);
        let mut fc = self.magnitude(e, mount, c)?;
        let mut fd = self.magnitude(e, mount, d)?;
        while b - a > RPM_TOLERANCE * (a + b) * 0.5 {
            if fc >= fd {
                (b, d, fd) = (d, c, fc);
                c = b - inv_phi * (b - a);
                fc = self.magnitude(e, mount, c)?;
            } else {
                (a, c, fc) = (c, d, fd);
                d = a + inv_phi * (b - a);
                fd = self.magnitude(e, mount, d)?;
            }
        }
        let x = 0.5 * (a + b);
        Some((x, self.magnitude(e, mount, x)?))
    }
}

impl TransmittedForceLimit {
    /// Every local maximum of |F_m| over the scan (interior ones refined, a range end where it
    /// is the larger), per excitation and mount; `None` when Z is singular at some speed.
    pub fn peaks(&self, system: &SpatialSystem, model: &SpatialModel) -> Option<Vec<ForcePeak>> {
        let dy = Dynamics::new(system, model);
        let mut out = Vec::new();
        for (e, ex) in self.excitations.iter().enumerate() {
            let scans = self
                .rpm
                .iter()
                .map(|&n| {
                    let s = dy.solve(ex, n)?;
                    Some(
                        self.mounts
                            .iter()
                            .map(|&m| dy.force(&s, m).norm())
                            .collect(),
                    )
                })
                .collect::<Option<Vec<Vec<f64>>>>()?;
            for (col, &m) in self.mounts.iter().enumerate() {
                let v: Vec<f64> = scans.iter().map(|r| r[col]).collect();
                let last = v.len() - 1;
                for i in 0..=last {
                    let left = i == 0 || v[i] > v[i - 1];
                    let right = i == last || v[i] >= v[i + 1];
                    if !(left && right) {
                        continue;
                    }
                    let mut peak = (self.rpm[i], v[i]);
                    if i != 0 && i != last {
                        let refined = dy.refine(ex, m, self.rpm[i - 1], self.rpm[i + 1])?;
                        // Two maxima in one bracket: keep the grid sample's, never a lower one.
                        if refined.1 > peak.1 {
                            peak = refined;
                        }
                    }
                    out.push(ForcePeak {
                        excitation: e,
                        mount: m,
                        rpm: peak.0,
                        force: peak.1,
                    });
                }
            }
        }
        Some(out)
    }

    /// d|F_m|/du_j at each peak's rpm, for every variable j; `None` when Z is singular there.
    pub(crate) fn gradients(
        &self,
        problem: &LayoutProblem,
        system: &SpatialSystem,
        derivatives: &[Vec<MountDerivative>],
        peaks: &[ForcePeak],
    ) -> Option<Vec<Vec<f64>>> {
        let model = system.assemble();
        let dy = Dynamics::new(system, &model);
        peaks
            .iter()
            .map(|p| {
                let s = dy.solve(&self.excitations[p.excitation], p.rpm)?;
                let t = &dy.maps[p.mount];
                let z = dy.mount_impedance(p.mount, s.omega);
                let f = &z * (t * &s.q);
                let norm = f.norm();
                derivatives
                    .iter()
                    .zip(&problem.variables)
                    .map(|(list, var)| {
                        let (dz_all, dforce_direct) =
                            self.direct_terms(&dy, &s, list, var.knob, p.mount);
                        let dq = s.lu.solve(&(-(dz_all * &s.q)))?;
                        let df = dforce_direct + &z * (t * dq);
                        let dot: C64 = f.iter().zip(df.iter()).map(|(a, b)| a.conj() * b).sum();
                        Some(if norm > 0.0 { dot.re / norm } else { 0.0 })
                    })
                    .collect()
            })
            .collect()
    }

    /// ∂Z of one variable and the part of dF_m not through dq: ∂z_m T q + z_m ∂T q.
    fn direct_terms(
        &self,
        dy: &Dynamics,
        s: &Solved,
        list: &[MountDerivative],
        knob: Knob,
        mount: usize,
    ) -> (DMatrix<C64>, DVector<C64>) {
        let n = dy.system.size();
        let mut dz_all = DMatrix::zeros(n, n);
        let mut direct = DVector::zeros(3);
        for (m, dk, dt) in list {
            let mt = &dy.system.mounts[*m];
            let eta = match knob {
                Knob::Rate(a) => mt.loss_factor[a],
                Knob::Position(_) => 0.0,
            };
            let dzm = complex3(dk) * C64::new(1.0, eta);
            let z = dy.mount_impedance(*m, s.omega);
            let t = &dy.maps[*m];
            let dt = complex(dt);
            dz_all += dt.transpose() * &z * t + t.transpose() * &z * &dt + t.transpose() * &dzm * t;
            if *m == mount {
                direct += &dzm * (t * &s.q) + &z * (&dt * &s.q);
            }
        }
        (dz_all, direct)
    }
}
