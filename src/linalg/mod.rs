//! Small dense kernels the analyses share: the generalised symmetric eigenproblem and a
//! complex LU that works in caller-owned buffers (one allocation per sweep, not per point).
//!
//! Layer: the ground; it imports nothing from the crate. `model` and
//! `analysis` call it.

use nalgebra::{Complex, DMatrix, DVector, SymmetricEigen};

pub(crate) mod lanes;

pub use lanes::LockstepKernel6;

#[cfg(test)]
use lanes::solve_lockstep;
use lanes::Cx;

/// Eigenpairs of K φ = λ M φ, λ ascending, φ normalised to φᵀ M φ = 1.
#[derive(Clone, Debug)]
pub struct GeneralisedEigen {
    /// Eigenvalues λ = ω², ascending.
    pub values: DVector<f64>,
    /// Mass-normalised eigenvectors, one per column, in the order of `values`.
    pub vectors: DMatrix<f64>,
}

/// Solve K φ = λ M φ for symmetric K and symmetric positive definite M
/// (Cholesky M = L Lᵀ, then the symmetric eigenproblem of L⁻¹ K L⁻ᵀ).
/// Returns `None` when M is not positive definite.
pub fn generalised_symmetric_eigen(
    stiffness: &DMatrix<f64>,
    mass: &DMatrix<f64>,
) -> Option<GeneralisedEigen> {
    let chol = mass.clone().cholesky()?;
    let l = chol.l();
    let l_inv = l.clone().try_inverse()?;
    let a = &l_inv * stiffness * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let n = order.len();
    let lt_inv = l_inv.transpose();
    let mut values = DVector::zeros(n);
    let mut vectors = DMatrix::zeros(n, n);
    for (k, &i) in order.iter().enumerate() {
        values[k] = eig.eigenvalues[i];
        let phi = &lt_inv * eig.eigenvectors.column(i);
        vectors.set_column(k, &phi);
    }
    Some(GeneralisedEigen { values, vectors })
}

/// Share of kinetic energy each DOF carries in mode shape `phi` (real or complex magnitude):
/// e_i = |φ_i (M φ)_i| / Σ_j |φ_j (M φ)_j|.
pub fn kinetic_energy_shares(mass: &DMatrix<f64>, phi: &[Complex<f64>]) -> Vec<f64> {
    let n = phi.len();
    let mut shares = vec![0.0; n];
    for i in 0..n {
        let mut m_phi = Complex::new(0.0, 0.0);
        for j in 0..n {
            m_phi += phi[j] * mass[(i, j)];
        }
        shares[i] = (phi[i].conj() * m_phi).re.abs();
    }
    let total: f64 = shares.iter().sum();
    if total > 0.0 {
        for s in &mut shares {
            *s /= total;
        }
    }
    shares
}

/// Solve the dense complex system A x = b in place by Gaussian elimination with partial
/// pivoting. `a` is row-major n×n and is overwritten; `b` is overwritten with x.
/// Returns false when a pivot is exactly zero (singular A).
///
/// Written out rather than taken from nalgebra's LU because for the 2–40 DOF systems here
/// the generic decomposition's allocation and permutation bookkeeping cost more than the
/// arithmetic; this loop allocates nothing and eliminates the right-hand side alongside.
///
/// It performs the operations of `lanes::solve_lockstep` (the SIMD kernel the frequency
/// sweeps use) in the same order, fused multiply-adds included — in hardware where the CPU
/// has FMA, else through libm, with the same bits.
pub fn solve_complex_in_place(n: usize, a: &mut [Complex<f64>], b: &mut [Complex<f64>]) -> bool {
    debug_assert_eq!(a.len(), n * n);
    debug_assert_eq!(b.len(), n);
    lanes::with_fma(|| solve_in_place(n, a, b))
}

/// [`lanes::solve_lockstep`]'s operations, one lane, for any n, over row-major slices
/// (inlined into callers compiled with or without FMA).
#[inline(always)]
pub(crate) fn solve_in_place(n: usize, a: &mut [Complex<f64>], b: &mut [Complex<f64>]) -> bool {
    // One right-hand side is the many-column elimination with one column: the same
    // operations in the same order (the constant 1 folds the column loops away).
    solve_many(n, a, b, 1)
}

/// [`solve_complex_in_place`] for `nrhs` right-hand sides at once: `b` is row-major n×nrhs
/// (column r is right-hand side r) and is overwritten with the solutions. One factorisation
/// serves every column (several load cases at one frequency); each column sees the
/// operations [`solve_complex_in_place`] performs on a single one, in the same order.
pub fn solve_many_in_place(
    n: usize,
    a: &mut [Complex<f64>],
    b: &mut [Complex<f64>],
    nrhs: usize,
) -> bool {
    debug_assert_eq!(a.len(), n * n);
    debug_assert_eq!(b.len(), n * nrhs);
    lanes::with_fma(|| solve_many(n, a, b, nrhs))
}

#[inline(always)]
fn solve_many(n: usize, a: &mut [Complex<f64>], b: &mut [Complex<f64>], m: usize) -> bool {
    let at = |a: &[Complex<f64>], i: usize, j: usize| -> Cx<f64> { a[i * n + j].into() };
    for k in 0..n {
        let mut p = k;
        let mut best = at(a, k, k).norm_sqr();
        for r in k + 1..n {
            let v = at(a, r, k).norm_sqr();
            if v > best {
                best = v;
                p = r;
            }
        }
        if best == 0.0 {
            return false;
        }
        if p != k {
            for c in 0..n {
                a.swap(k * n + c, p * n + c);
            }
            for c in 0..m {
                b.swap(k * m + c, p * m + c);
            }
        }
        let pivot_inv = at(a, k, k).inv();
        a[k * n + k] = pivot_inv.into();
        let (upper, lower) = a.split_at_mut((k + 1) * n);
        let pivot_row = &upper[k * n..(k + 1) * n];
        for r in 0..n - k - 1 {
            let row = &mut lower[r * n..(r + 1) * n];
            let f = Cx::from(row[k]).mul(pivot_inv);
            if f.is_zero() {
                continue;
            }
            for c in k + 1..n {
                row[c] = Cx::from(row[c]).sub_mul(f, pivot_row[c].into()).into();
            }
            for c in 0..m {
                let bk: Cx<f64> = b[k * m + c].into();
                let i = (k + 1 + r) * m + c;
                b[i] = Cx::from(b[i]).sub_mul(f, bk).into();
            }
        }
    }
    for k in (0..n).rev() {
        for c in 0..m {
            let mut s: Cx<f64> = b[k * m + c].into();
            for j in k + 1..n {
                s = s.sub_mul(at(a, k, j), b[j * m + c].into());
            }
            b[k * m + c] = s.mul(at(a, k, k)).into();
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn many_right_hand_sides_match_one_at_a_time() {
        let n = 4;
        let a: Vec<_> = (0..n * n)
            .map(|k| {
                Complex::new(
                    ((k * 7) % 5) as f64 + if k % 5 == 0 { 6.0 } else { 0.0 },
                    1.0,
                )
            })
            .collect();
        let b: Vec<_> = (0..n * 2).map(|k| Complex::new(k as f64, -1.0)).collect();
        let (mut a2, mut b2) = (a.clone(), b.clone());
        assert!(solve_many_in_place(n, &mut a2, &mut b2, 2));
        for c in 0..2 {
            let mut a1 = a.clone();
            let mut b1: Vec<_> = (0..n).map(|i| b[i * 2 + c]).collect();
            assert!(solve_complex_in_place(n, &mut a1, &mut b1));
            for i in 0..n {
                assert_eq!(b1[i], b2[i * 2 + c]);
            }
        }
    }

    #[test]
    fn complex_solve_matches_nalgebra() {
        let n = 5;
        let mut a = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let x = ((i * 7 + j * 3) % 11) as f64 - 5.0;
                let y = ((i * 5 + j * 2) % 7) as f64 - 3.0;
                a.push(Complex::new(x + if i == j { 9.0 } else { 0.0 }, y));
            }
        }
        let b: Vec<_> = (0..n).map(|i| Complex::new(i as f64, 1.0)).collect();
        let am = DMatrix::from_row_slice(n, n, &a);
        let bm = DVector::from_column_slice(&b);
        let expect = am.lu().solve(&bm).unwrap();
        let (mut a2, mut b2) = (a.clone(), b.clone());
        assert!(solve_complex_in_place(n, &mut a2, &mut b2));
        for i in 0..n {
            assert!((b2[i] - expect[i]).norm() < 1e-12);
        }
    }

    /// The slice solve does exactly what one lane of the unrolled lockstep kernel does.
    #[test]
    fn slice_solve_matches_the_lockstep_kernel_bit_for_bit() {
        fn lockstep<const N: usize>(a: &[Complex<f64>], b: &mut [Complex<f64>]) -> bool {
            let mut am: [[Cx<f64>; N]; N] =
                std::array::from_fn(|i| std::array::from_fn(|j| a[i * N + j].into()));
            let mut bm: [Cx<f64>; N] = std::array::from_fn(|i| b[i].into());
            let ok = solve_lockstep(&mut am, &mut bm);
            for (bi, x) in b.iter_mut().zip(bm) {
                *bi = x.into();
            }
            ok
        }
        for n in 1..=8 {
            for seed in 0..20u64 {
                let mut s = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ n as u64;
                let mut next = || {
                    s ^= s << 13;
                    s ^= s >> 7;
                    s ^= s << 17;
                    // Some exact zeros, to exercise the skipped rows.
                    if s.is_multiple_of(5) {
                        0.0
                    } else {
                        (s % 2001) as f64 / 100.0 - 10.0
                    }
                };
                let a: Vec<_> = (0..n * n).map(|_| Complex::new(next(), next())).collect();
                let b: Vec<_> = (0..n).map(|_| Complex::new(next(), next())).collect();
                let (mut a1, mut b1) = (a.clone(), b.clone());
                let mut b2 = b.clone();
                let ok1 = solve_complex_in_place(n, &mut a1, &mut b1);
                let ok2 = match n {
                    1 => lockstep::<1>(&a, &mut b2),
                    2 => lockstep::<2>(&a, &mut b2),
                    3 => lockstep::<3>(&a, &mut b2),
                    4 => lockstep::<4>(&a, &mut b2),
                    5 => lockstep::<5>(&a, &mut b2),
                    6 => lockstep::<6>(&a, &mut b2),
                    7 => lockstep::<7>(&a, &mut b2),
                    _ => lockstep::<8>(&a, &mut b2),
                };
                assert_eq!(ok1, ok2);
                if ok1 {
                    for (x, y) in b1.iter().zip(&b2) {
                        assert_eq!(x.re.to_bits(), y.re.to_bits());
                        assert_eq!(x.im.to_bits(), y.im.to_bits());
                    }
                }
            }
        }
    }

    #[test]
    fn singular_is_reported() {
        let mut a = vec![Complex::new(0.0, 0.0); 4];
        let mut b = vec![Complex::new(1.0, 0.0); 2];
        assert!(!solve_complex_in_place(2, &mut a, &mut b));
    }

    #[test]
    fn generalised_eigen_of_diagonal() {
        let k = DMatrix::from_diagonal(&DVector::from_vec(vec![8.0, 2.0]));
        let m = DMatrix::from_diagonal(&DVector::from_vec(vec![2.0, 2.0]));
        let e = generalised_symmetric_eigen(&k, &m).unwrap();
        assert!((e.values[0] - 1.0).abs() < 1e-12 && (e.values[1] - 4.0).abs() < 1e-12);
        let phi = e.vectors.column(0);
        assert!(((phi.transpose() * &m * phi)[(0, 0)] - 1.0).abs() < 1e-12);
    }
}
