//! The SIMD lockstep sweeps of [`FrfEngine`]: up to 6 DOFs, one frequency per SIMD lane
//! (AVX-512 16 points at a time as two interleaved 8-lane groups, AVX2 8), each lane doing
//! exactly the one-point path's operations, so every point's numbers are bit for bit those
//! of [`FrfEngine::outputs_into`]. Only for engines whose `lockstep` flag is set (one load of
//! constant amplitude, no road input, series damper or force output); the rest go point by
//! point.
//!
//! Neighbours: part of `analysis::frf`; uses `linalg::lanes`.

use std::mem::MaybeUninit;

use nalgebra::Complex;

use super::{dynamic_stiffness, omega, project, FrfEngine, SingularAt};
use crate::linalg::lanes::{solve_lockstep, Cx, Lanes, MAX_WIDTH};
#[cfg(target_arch = "x86_64")]
use crate::linalg::lanes::{Avx2, Avx512, Pair};

/// A row-major n×n slice (at least n² long) as n rows of n.
#[inline(always)]
fn rows<const N: usize>(m: &[f64]) -> &[[f64; N]; N] {
    let (rows, _) = m[..N * N].as_chunks::<N>();
    rows.try_into().expect("n×n matrix")
}

/// Largest model the SIMD sweeps solve in lockstep (unrolled per size; each size up to
/// here is a compiled copy, and the copies dominate the crate's build time). Larger models
/// go point by point.
pub(super) const LOCKSTEP_MAX_DOF: usize = 6;

/// Dispatch on the model size for the sizes solved unrolled, `None` above
/// [`LOCKSTEP_MAX_DOF`].
macro_rules! sized {
    ($n:expr, $N:ident => $e:expr) => {
        match $n {
            1 => { const $N: usize = 1; Some($e) }
            2 => { const $N: usize = 2; Some($e) }
            3 => { const $N: usize = 3; Some($e) }
            4 => { const $N: usize = 4; Some($e) }
            5 => { const $N: usize = 5; Some($e) }
            6 => { const $N: usize = 6; Some($e) }
            _ => None,
        }
    };
}

impl FrfEngine {
    /// One chunk of [`FrfEngine::sweep_into`] at the widest lanes the CPU has.
    pub(super) fn sweep_chunk(
        &self,
        fs: &[f64],
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        #[cfg(target_arch = "x86_64")]
        if self.lockstep && self.n <= LOCKSTEP_MAX_DOF {
            use std::arch::is_x86_feature_detected as has;
            if has!("avx512f") && has!("fma") {
                // SAFETY: the CPU has AVX-512F and FMA.
                return unsafe { self.sweep_chunk_avx512(fs, out) };
            }
            if has!("avx2") && has!("fma") {
                // SAFETY: the CPU has AVX2 and FMA.
                return unsafe { self.sweep_chunk_avx2(fs, out) };
            }
        }
        self.sweep_points(fs, out)
    }

    /// Z and the load for the `L::WIDTH` points `fs`, one per lane, solved in lockstep;
    /// ω per lane and the displacements, or `None` at a zero pivot in any lane.
    #[inline(always)]
    pub(super) fn solve_lanes<L: Lanes, const N: usize>(
        &self,
        fs: &[f64],
    ) -> Option<(L, [Cx<L>; N])> {
        let k = rows::<N>(&self.stiffness);
        let m = rows::<N>(&self.mass);
        let h = rows::<N>(&self.hysteretic);
        let w = L::from_fn(|l| omega(fs[l]));
        let w2 = w.mul(w);
        let mut bands = [0usize; MAX_WIDTH];
        for (b, &f) in bands.iter_mut().zip(&fs[..L::WIDTH]) {
            *b = self.band(f);
        }
        // Usually every lane is in the same damping band: broadcast rather than gather.
        let same_band = bands[..L::WIDTH].iter().all(|&b| b == bands[0]);
        let c0 = rows::<N>(&self.damping_rows[bands[0]]);
        // Every element is written below, so no zero fill first (a 9 KB memset per group of
        // 16 at six DOFs). Loops, not `array::from_fn`: a closure is compiled without the
        // caller's SIMD features and its intrinsics would not inline.
        let mut a = [[const { MaybeUninit::<Cx<L>>::uninit() }; N]; N];
        let mut x = [const { MaybeUninit::<Cx<L>>::uninit() }; N];
        for i in 0..N {
            for j in 0..N {
                let cij = if same_band {
                    L::splat(c0[i][j])
                } else {
                    L::from_fn(|l| self.damping_rows[bands[l]][i * N + j])
                };
                a[i][j].write(dynamic_stiffness(w, w2, k[i][j], m[i][j], cij, h[i][j]));
            }
            x[i].write(Cx {
                re: L::splat(self.load[i]),
                im: L::splat(0.0),
            });
        }
        // SAFETY: every element of `a` and `x` was written above, and an array of
        // `MaybeUninit<T>` has the layout of the array of `T`.
        let (a, x) = unsafe {
            (
                &mut *(&raw mut a).cast::<[[Cx<L>; N]; N]>(),
                &mut *(&raw mut x).cast::<[Cx<L>; N]>(),
            )
        };
        solve_lockstep(a, x).then_some((w, *x))
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,fma")]
    pub(crate) fn sweep_chunk_avx512(
        &self,
        fs: &[f64],
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        self.sweep_sized::<Pair<Avx512>>(fs, out)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub(crate) fn sweep_chunk_avx2(
        &self,
        fs: &[f64],
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        self.sweep_sized::<Pair<Avx2>>(fs, out)
    }

    #[inline(always)]
    fn sweep_sized<L: Lanes>(
        &self,
        fs: &[f64],
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        sized!(self.n, N => self.sweep_lanes::<L, N>(fs, out))
            .unwrap_or_else(|| self.sweep_points(fs, out))
    }

    /// Groups of `L::WIDTH` points in lockstep; a short last group is padded with copies of
    /// its last point. A group with a zero pivot in some lane goes point by point, which
    /// reports the first singular point in order.
    #[inline(always)]
    fn sweep_lanes<L: Lanes, const N: usize>(
        &self,
        fs: &[f64],
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        let no = self.probes.len();
        let width = L::WIDTH;
        let mut spare = vec![Complex::new(0.0, 0.0); width * no];
        for start in (0..fs.len()).step_by(width) {
            let take = (fs.len() - start).min(width);
            let mut group = [0.0; MAX_WIDTH];
            for (l, f) in group[..width].iter_mut().enumerate() {
                *f = fs[start + l.min(take - 1)];
            }
            let dest = &mut out[start * no..(start + take) * no];
            let solved = if take == width {
                self.outputs_lanes::<L, N>(&group[..width], dest)
            } else {
                let ok = self.outputs_lanes::<L, N>(&group[..width], &mut spare);
                dest.copy_from_slice(&spare[..take * no]);
                ok
            };
            if !solved {
                self.sweep_points(&fs[start..start + take], dest)?;
            }
        }
        Ok(())
    }

    /// Every output at the `L::WIDTH` points `fs` into `out` (point-major); false when any
    /// lane meets a zero pivot.
    #[inline(always)]
    fn outputs_lanes<L: Lanes, const N: usize>(
        &self,
        fs: &[f64],
        out: &mut [Complex<f64>],
    ) -> bool {
        let Some((w, x)) = self.solve_lanes::<L, N>(fs) else {
            return false;
        };
        let no = self.probes.len();
        let (mut re, mut im) = ([0.0; MAX_WIDTH], [0.0; MAX_WIDTH]);
        for (o, (c, order)) in self.probes.iter().enumerate() {
            let y = project(c, *order, w, |i| x[i]);
            y.re.write(&mut re);
            y.im.write(&mut im);
            for l in 0..L::WIDTH {
                out[l * no + o] = Complex::new(re[l], im[l]);
            }
        }
        true
    }
}
