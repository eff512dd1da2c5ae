//! Natural frequencies and mode shapes.
//!
//! Undamped: K φ = ω² M φ (Cholesky of M, symmetric eigen-solve). Damped, per case: the
//! quadratic eigenproblem λ² M + λ C + (K + iH) = 0 in first-order (state-space) form; each
//! root gives a natural frequency |λ|/2π, a damped frequency Im λ/2π and a damping ratio
//! −Re λ/|λ|. Damped roots are matched to undamped modes by the mass-weighted modal assurance
//! criterion, so every case reports one damped mode per undamped one. Where a case's rates
//! switch with frequency (§3.8.2), each mode is solved with the rates in force at its own
//! undamped frequency.

use nalgebra::{Complex, DMatrix};

use crate::linalg::{generalised_symmetric_eigen, kinetic_energy_shares, solve_complex_in_place};
use crate::model::{DampingCase, Model};

type C64 = Complex<f64>;

/// An undamped mode.
#[derive(Clone, Debug)]
pub struct UndampedMode {
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Mass-normalised shape.
    pub shape: Vec<f64>,
    /// Kinetic-energy share of each DOF.
    pub energy_shares: Vec<f64>,
    /// Index of the DOF with the largest share.
    pub dominant_dof: usize,
    /// Index of the body whose DOFs together carry the largest share (a body's bounce and
    /// pitch can each be smaller than another body's bounce while together they dominate).
    pub dominant_body: usize,
}

/// A damped mode of one case, matched to an undamped mode.
#[derive(Clone, Debug)]
pub struct DampedMode {
    /// Index of the undamped mode it belongs to.
    pub undamped: usize,
    /// Undamped natural frequency of the complex root, |λ|/2π, Hz.
    pub natural_hz: f64,
    /// Damped frequency Im λ / 2π, Hz (0 for an overdamped pair).
    pub damped_hz: f64,
    /// Damping ratio ζ = −Re λ / |λ| (≥ 1 for an overdamped pair).
    pub damping_ratio: f64,
    /// DOF with the largest kinetic-energy share in the complex shape.
    pub dominant_dof: usize,
    /// Body with the largest summed share.
    pub dominant_body: usize,
    /// Modal assurance criterion against the undamped shape (1 = same shape).
    pub mac: f64,
}

/// Body whose DOFs' shares sum highest.
fn dominant_body(model: &Model, shares: &[f64]) -> usize {
    let bodies = model.dofs.iter().map(|d| d.body).max().map_or(0, |b| b + 1);
    let mut per_body = vec![0.0; bodies];
    for (d, s) in model.dofs.iter().zip(shares) {
        per_body[d.body] += s;
    }
    argmax(&per_body)
}

fn argmax(v: &[f64]) -> usize {
    v.iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| i)
        .unwrap_or(0)
}

/// Undamped modes, ascending. `None` if M is not positive definite.
///
/// One mass on a spring to ground, k/m = (2π)²: one mode at 1 Hz.
///
/// ```
/// use shake::analysis::modes::undamped_modes;
/// use shake::model::{Attachment, Body, BodyKind, Connector, Model, Network, RateSchedule};
///
/// let network = Network {
///     bodies: vec![Body { name: "mass".into(), kind: BodyKind::Point { mass: 2.0 } }],
///     connectors: vec![Connector {
///         name: "spring".into(),
///         a: Attachment::Body { body: 0, x: 0.0 },
///         b: Attachment::Ground,
///         stiffness: 2.0 * (2.0 * std::f64::consts::PI).powi(2),
///         damping: RateSchedule::constant(0.0),
///         loss_factor: 0.0,
///     }],
/// };
/// let modes = undamped_modes(&Model::assemble(&network)).expect("M is positive definite");
/// assert_eq!(modes.len(), 1);
/// assert!((modes[0].frequency_hz - 1.0).abs() < 1e-12);
/// ```
pub fn undamped_modes(model: &Model) -> Option<Vec<UndampedMode>> {
    let eig = generalised_symmetric_eigen(&model.stiffness, &model.mass)?;
    Some(
        (0..eig.values.len())
            .map(|k| {
                let shape: Vec<f64> = eig.vectors.column(k).iter().copied().collect();
                let c: Vec<C64> = shape.iter().map(|&v| C64::new(v, 0.0)).collect();
                let energy_shares = kinetic_energy_shares(&model.mass, &c);
                UndampedMode {
                    frequency_hz: eig.values[k].max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
                    dominant_dof: argmax(&energy_shares),
                    dominant_body: dominant_body(model, &energy_shares),
                    shape,
                    energy_shares,
                }
            })
            .collect(),
    )
}

/// One root of the quadratic eigenproblem with its displacement shape.
struct Root {
    lambda: C64,
    shape: Vec<C64>,
}

/// Roots λ of det(λ² M + λ C + K + iH) = 0 and their shapes.
fn quadratic_roots(model: &Model, c: &DMatrix<f64>) -> Option<Vec<Root>> {
    let n = model.size();
    let m_inv = model.mass.clone().try_inverse()?;
    let kc = model.stiffness.map(|v| C64::new(v, 0.0)) + model.hysteretic.map(|v| C64::new(0.0, v));
    let mk = m_inv.map(|v| C64::new(v, 0.0)) * kc;
    let mc = (&m_inv * c).map(|v| C64::new(v, 0.0));
    let mut a = DMatrix::<C64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = C64::new(1.0, 0.0);
        for j in 0..n {
            a[(n + i, j)] = -mk[(i, j)];
            a[(n + i, n + j)] = -mc[(i, j)];
        }
    }
    let lambdas = a.clone().schur().eigenvalues()?;
    let scale = lambdas.iter().map(|l| l.norm()).fold(1.0, f64::max);
    Some(
        lambdas
            .iter()
            .map(|&lambda| Root {
                lambda,
                shape: inverse_iteration(&a, lambda, scale, n),
            })
            .collect(),
    )
}

/// Eigenvector of `a` for eigenvalue `lambda` by two steps of inverse iteration; returns the
/// displacement half of the state vector.
fn inverse_iteration(a: &DMatrix<C64>, lambda: C64, scale: f64, n: usize) -> Vec<C64> {
    let m = a.nrows();
    // Shift slightly off the root so the system is solvable but nearly singular.
    let shift = lambda + C64::new(scale * 1e-10, scale * 1e-10);
    let mut v: Vec<C64> = (0..m)
        .map(|i| C64::new(1.0 + 0.1 * i as f64, 0.3))
        .collect();
    for _ in 0..3 {
        let mut buf: Vec<C64> = (0..m * m)
            .map(|k| {
                let (i, j) = (k / m, k % m);
                a[(i, j)] - if i == j { shift } else { C64::new(0.0, 0.0) }
            })
            .collect();
        if !solve_complex_in_place(m, &mut buf, &mut v) {
            break;
        }
        let norm = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if norm > 0.0 && norm.is_finite() {
            for z in &mut v {
                *z /= norm;
            }
        }
    }
    v.truncate(n);
    v
}

/// Mass-weighted MAC between a real shape and a complex one.
fn mac(mass: &DMatrix<f64>, phi: &[f64], psi: &[C64]) -> f64 {
    let n = phi.len();
    let mut cross = C64::new(0.0, 0.0);
    let mut pp = 0.0;
    let mut qq = C64::new(0.0, 0.0);
    for i in 0..n {
        for j in 0..n {
            let m = mass[(i, j)];
            cross += psi[j] * (phi[i] * m);
            pp += phi[i] * m * phi[j];
            qq += psi[i].conj() * psi[j] * m;
        }
    }
    if pp <= 0.0 || qq.re <= 0.0 {
        return 0.0;
    }
    cross.norm_sqr() / (pp * qq.re)
}

/// Damped modes of `case`, one per undamped mode, in the order of `undamped`. A damper on
/// end bushes (a Maxwell element) enters as rigid-ended: its bushes' internal state is not
/// in the 2n state-space form (`modes` says so in its console note).
pub fn damped_modes(
    model: &Model,
    case: &DampingCase,
    undamped: &[UndampedMode],
) -> Option<Vec<DampedMode>> {
    let damping = model.case_damping(case);
    // One root set per rate regime actually needed.
    let mut solved: Vec<(usize, Vec<Root>)> = Vec::new();
    let mut taken: Vec<Vec<bool>> = Vec::new();
    let mut out = Vec::with_capacity(undamped.len());
    for (j, mode) in undamped.iter().enumerate() {
        let rigid_ended = damping.rigid_ended_at(model, mode.frequency_hz);
        let c = &rigid_ended;
        // Regimes are numbered by how many switching frequencies lie at or below the mode.
        let key = damping
            .switching_frequencies()
            .iter()
            .take_while(|&&e| e <= mode.frequency_hz)
            .count();
        let regime = match solved.iter().position(|(k, _)| *k == key) {
            Some(r) => r,
            None => {
                let roots = quadratic_roots(model, c)?;
                taken.push(vec![false; roots.len()]);
                solved.push((key, roots));
                solved.len() - 1
            }
        };
        let roots = &solved[regime].1;
        let used = &mut taken[regime];
        // Upper half-plane roots are the oscillating ones; real roots come in overdamped pairs.
        let tol = 1e-9 * roots.iter().map(|r| r.lambda.norm()).fold(1.0, f64::max);
        let mut best: Option<(usize, f64)> = None;
        for (r, root) in roots.iter().enumerate() {
            if used[r] || root.lambda.im < -tol {
                continue;
            }
            let q = mac(&model.mass, &mode.shape, &root.shape);
            if best.is_none_or(|(_, b)| q > b) {
                best = Some((r, q));
            }
        }
        let (r, q) = best?;
        used[r] = true;
        let lambda = roots[r].lambda;
        let shape = &roots[r].shape;
        let (natural, damped, zeta) = if lambda.im.abs() <= tol {
            // Overdamped: pair with the real root of the same shape.
            let partner = roots
                .iter()
                .enumerate()
                .filter(|(s, root)| !used[*s] && root.lambda.im.abs() <= tol)
                .max_by(|a, b| {
                    mac(&model.mass, &mode.shape, &a.1.shape).total_cmp(&mac(
                        &model.mass,
                        &mode.shape,
                        &b.1.shape,
                    ))
                })
                .map(|(s, root)| (s, root.lambda.re));
            match partner {
                Some((s, other)) => {
                    used[s] = true;
                    let wn = (lambda.re * other).abs().sqrt();
                    (wn, 0.0, -(lambda.re + other) / (2.0 * wn))
                }
                None => (lambda.re.abs(), 0.0, 1.0),
            }
        } else {
            (lambda.norm(), lambda.im, -lambda.re / lambda.norm())
        };
        let shares = kinetic_energy_shares(&model.mass, shape);
        out.push(DampedMode {
            undamped: j,
            natural_hz: natural / (2.0 * std::f64::consts::PI),
            damped_hz: damped / (2.0 * std::f64::consts::PI),
            damping_ratio: zeta,
            dominant_dof: argmax(&shares),
            dominant_body: dominant_body(model, &shares),
            mac: q,
        });
    }
    Some(out)
}
