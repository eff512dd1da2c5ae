//! The general point solve of [`FrfEngine`] (several loads, dampers on end bushes, road
//! inputs, force outputs: `general`) in SIMD lockstep, one frequency per lane, and the
//! one-output-per-lane evaluation the peak refinement runs its golden-section searches on,
//! side by side.
//!
//! Z is assembled and eliminated in lanes with exactly the scalar path's operations — its
//! assembly's plain IEEE products and sums (it is not fused, unlike the lockstep sweeps'),
//! the elimination of `linalg::solve_many_in_place` column by column — and the parts that
//! are scalar functions of one frequency (a damper's k*, a load's amplitude and a road's
//! terms, each output's projection) are computed per lane by the scalar path's own
//! functions. So every value is bit for bit the one [`FrfEngine::outputs_general_of`] or
//! [`FrfEngine::output`] gives, whatever the grouping, width or thread count (tested here
//! and by `tests/adaptive_scan.rs`, whose scans and refinements run through this file).
//!
//! Neighbours: part of `analysis::frf`; uses `linalg::lanes`; used by `analysis::peaks`
//! through [`FrfEngine::outputs_at`] and by `sweep_outputs_into`.

use std::cell::RefCell;
use std::mem::MaybeUninit;

use nalgebra::Complex;

use super::{omega, project, FrfEngine, SingularAt, MAX_LOADS};
use crate::linalg::lanes::{solve_lockstep_many, Cx, Lanes, MAX_WIDTH};
#[cfg(target_arch = "x86_64")]
use crate::linalg::lanes::{Avx2, Avx512, Pair};

/// Largest model the general lockstep path solves (each size is a compiled copy).
const GENERAL_MAX_DOF: usize = 8;

/// Dispatch on the model size, `None` above [`GENERAL_MAX_DOF`].
macro_rules! sized8 {
    ($n:expr, $N:ident => $e:expr) => {
        match $n {
            1 => { const $N: usize = 1; Some($e) }
            2 => { const $N: usize = 2; Some($e) }
            3 => { const $N: usize = 3; Some($e) }
            4 => { const $N: usize = 4; Some($e) }
            5 => { const $N: usize = 5; Some($e) }
            6 => { const $N: usize = 6; Some($e) }
            7 => { const $N: usize = 7; Some($e) }
            8 => { const $N: usize = 8; Some($e) }
            _ => None,
        }
    };
}

/// The displacements of a lane group: `x[(column · n + i) · MAX_WIDTH + lane]` (grown to
/// the largest group solved, reused across groups).
#[derive(Default)]
struct LaneDisplacements {
    x: Vec<Complex<f64>>,
}

impl LaneDisplacements {
    fn new() -> LaneDisplacements {
        LaneDisplacements { x: Vec::new() }
    }

    #[inline(always)]
    fn at(&self, n: usize, column: usize, i: usize, lane: usize) -> Complex<f64> {
        self.x[(column * n + i) * MAX_WIDTH + lane]
    }
}

/// Buffers of [`FrfEngine::outputs_at`] on the general path.
#[derive(Default)]
struct AtScratch {
    /// The pairs' positions, by load.
    order: Vec<usize>,
    /// The pairs in that order.
    sorted: Vec<(f64, usize)>,
    /// Their values in that order.
    values: Vec<Complex<f64>>,
    xs: LaneDisplacements,
}

/// The distinct loads of some outputs, in first-seen order (a stack array: the refinement
/// asks for them once per round).
struct Loads {
    ids: [usize; MAX_LOADS],
    count: usize,
}

impl Loads {
    /// The loads of `indices` (outputs of `probes` outputs per load), or `None` when there
    /// are more than [`MAX_LOADS`].
    fn of(indices: impl Iterator<Item = usize>, probes: usize) -> Option<Loads> {
        let mut loads = Loads {
            ids: [0; MAX_LOADS],
            count: 0,
        };
        for index in indices {
            let l = index / probes;
            if !loads.ids().contains(&l) {
                if loads.count == MAX_LOADS {
                    return None;
                }
                loads.ids[loads.count] = l;
                loads.count += 1;
            }
        }
        Some(loads)
    }

    fn ids(&self) -> &[usize] {
        &self.ids[..self.count]
    }

    /// The column of load `l` (0 when absent, which the callers never ask).
    fn column(&self, l: usize) -> usize {
        self.ids().iter().position(|&m| m == l).unwrap_or(0)
    }
}

impl FrfEngine {
    /// Output `points[p].1` at `points[p].0` Hz into `out[p]`, for every p: bit for bit
    /// [`FrfEngine::output`] at each pair, the pairs solved side by side in SIMD lanes where
    /// the CPU has them (each lane its own frequency and output). On a singular point the
    /// error names one singular frequency among the pairs.
    ///
    /// # Panics
    /// When `out` is shorter than `points` or an output index is out of range.
    pub fn outputs_at(
        &self,
        points: &[(f64, usize)],
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        assert!(out.len() >= points.len(), "outputs_at: output length");
        assert!(
            points.iter().all(|&(_, i)| i < self.output_count()),
            "outputs_at: index"
        );
        // The refinement calls this once per round of its searches: the buffers are the
        // thread's, reused (a fresh set only were this thread already inside).
        thread_local! {
            static SCRATCH: RefCell<AtScratch> = RefCell::new(AtScratch::default());
        }
        SCRATCH.with(|cell| match cell.try_borrow_mut() {
            Ok(mut scratch) => self.outputs_at_with(points, out, &mut scratch),
            Err(_) => self.outputs_at_with(points, out, &mut AtScratch::default()),
        })
    }

    /// [`Self::outputs_at`] with the given buffers. The SIMD copies are functions of their
    /// own (a closure around them would be compiled without their features).
    fn outputs_at_with(
        &self,
        points: &[(f64, usize)],
        out: &mut [Complex<f64>],
        scratch: &mut AtScratch,
    ) -> Result<(), SingularAt> {
        #[cfg(target_arch = "x86_64")]
        if points.len() > 1 && self.lanes_fit() {
            use std::arch::is_x86_feature_detected as has;
            if has!("avx512f") && has!("fma") {
                // SAFETY: the CPU has AVX-512F and FMA.
                return unsafe {
                    if points.len() > 8 {
                        self.outputs_at_avx512_16(points, out, scratch)
                    } else {
                        self.outputs_at_avx512_8(points, out, scratch)
                    }
                };
            }
            if has!("avx2") && has!("fma") {
                // SAFETY: the CPU has AVX2 and FMA.
                return unsafe { self.outputs_at_avx2_with(points, out, scratch) };
            }
        }
        let _ = scratch;
        self.outputs_at_points(points, out)
    }

    /// [`Self::outputs_at`] one pair at a time.
    fn outputs_at_points(
        &self,
        points: &[(f64, usize)],
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        let mut ws = self.workspace();
        for (o, &(f, index)) in out.iter_mut().zip(points) {
            *o = self.output(f, index, &mut ws)?;
        }
        Ok(())
    }

    /// True when this engine's size has a lockstep copy on its path.
    fn lanes_fit(&self) -> bool {
        if self.lockstep {
            self.n <= super::lockstep::LOCKSTEP_MAX_DOF
        } else {
            self.n <= GENERAL_MAX_DOF
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,fma")]
    fn outputs_at_avx512_16(
        &self,
        points: &[(f64, usize)],
        out: &mut [Complex<f64>],
        scratch: &mut AtScratch,
    ) -> Result<(), SingularAt> {
        self.outputs_at_sized::<Pair<Avx512>>(points, out, scratch)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,fma")]
    fn outputs_at_avx512_8(
        &self,
        points: &[(f64, usize)],
        out: &mut [Complex<f64>],
        scratch: &mut AtScratch,
    ) -> Result<(), SingularAt> {
        self.outputs_at_sized::<Avx512>(points, out, scratch)
    }

    /// Eight pairs at a time in two interleaved AVX2 groups, with buffers of its own (for the
    /// test that runs every width this CPU has).
    #[cfg(all(test, target_arch = "x86_64"))]
    #[target_feature(enable = "avx2,fma")]
    pub(crate) fn outputs_at_avx2(
        &self,
        points: &[(f64, usize)],
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        self.outputs_at_sized::<Pair<Avx2>>(points, out, &mut AtScratch::default())
    }

    /// Eight pairs at a time in two interleaved AVX2 groups.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn outputs_at_avx2_with(
        &self,
        points: &[(f64, usize)],
        out: &mut [Complex<f64>],
        scratch: &mut AtScratch,
    ) -> Result<(), SingularAt> {
        self.outputs_at_sized::<Pair<Avx2>>(points, out, scratch)
    }

    #[inline(always)]
    fn outputs_at_sized<L: Lanes>(
        &self,
        points: &[(f64, usize)],
        out: &mut [Complex<f64>],
        scratch: &mut AtScratch,
    ) -> Result<(), SingularAt> {
        let solved = if self.lockstep {
            match self.n {
                1 => Some(self.outputs_at_lockstep::<L, 1>(points, out)),
                2 => Some(self.outputs_at_lockstep::<L, 2>(points, out)),
                3 => Some(self.outputs_at_lockstep::<L, 3>(points, out)),
                4 => Some(self.outputs_at_lockstep::<L, 4>(points, out)),
                5 => Some(self.outputs_at_lockstep::<L, 5>(points, out)),
                6 => Some(self.outputs_at_lockstep::<L, 6>(points, out)),
                _ => None,
            }
        } else {
            sized8!(self.n, N => self.outputs_at_general::<L, N>(points, out, scratch))
        };
        solved.unwrap_or_else(|| self.outputs_at_points(points, out))
    }

    /// [`Self::outputs_at`] on a lockstep engine, `L::WIDTH` pairs at a time: the lockstep
    /// sweeps' solve, each lane projected onto its own output by the one-point projection.
    #[inline(always)]
    fn outputs_at_lockstep<L: Lanes, const N: usize>(
        &self,
        points: &[(f64, usize)],
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        let width = L::WIDTH;
        for (group, out) in points.chunks(width).zip(out.chunks_mut(width)) {
            let mut fs = [0.0; MAX_WIDTH];
            for (l, f) in fs[..width].iter_mut().enumerate() {
                *f = group[l.min(group.len() - 1)].0;
            }
            let Some((_, x)) = self.solve_lanes::<L, N>(&fs[..width]) else {
                self.outputs_at_points(group, out)?;
                continue;
            };
            let (mut re, mut im) = ([[0.0; MAX_WIDTH]; N], [[0.0; MAX_WIDTH]; N]);
            for i in 0..N {
                x[i].re.write(&mut re[i]);
                x[i].im.write(&mut im[i]);
            }
            for (l, (o, &(f, index))) in out.iter_mut().zip(group).enumerate() {
                let (c, order) = &self.probes[index];
                let xi = |i: usize| Cx {
                    re: re[i][l],
                    im: im[i][l],
                };
                *o = project::<f64>(c, *order, omega(f), xi).into();
            }
        }
        Ok(())
    }

    /// [`Self::outputs_at`] on a general engine, `L::WIDTH` pairs at a time: every load the
    /// group's outputs read solved in lanes, each lane projected onto its own output.
    #[inline(always)]
    fn outputs_at_general<L: Lanes, const N: usize>(
        &self,
        points: &[(f64, usize)],
        out: &mut [Complex<f64>],
        scratch: &mut AtScratch,
    ) -> Result<(), SingularAt> {
        let width = L::WIDTH;
        let np = self.probes.len();
        // Grouped by load (stably), so a group mostly solves one right-hand side; the values
        // go back in the callers' order.
        let AtScratch {
            order,
            sorted,
            values,
            xs,
        } = scratch;
        order.clear();
        order.extend(0..points.len());
        order.sort_by_key(|&p| points[p].1 / np);
        sorted.clear();
        sorted.extend(order.iter().map(|&p| points[p]));
        values.clear();
        values.resize(sorted.len(), Complex::new(0.0, 0.0));
        for (group, out) in sorted.chunks(width).zip(values.chunks_mut(width)) {
            let mut fs = [0.0; MAX_WIDTH];
            let mut reads = [0usize; MAX_WIDTH];
            for l in 0..width {
                let (f, index) = group[l.min(group.len() - 1)];
                fs[l] = f;
                reads[l] = index / np;
            }
            let loads = Loads::of(group.iter().map(|p| p.1), np);
            let solved = match loads {
                Some(loads)
                    if self.solve_general_lanes::<L, N>(
                        &fs[..width],
                        loads.ids(),
                        Some(&reads[..width]),
                        xs,
                    ) =>
                {
                    for (l, (o, &(f, index))) in out.iter_mut().zip(group).enumerate() {
                        let (load, probe) = (index / np, index % np);
                        let column = loads.column(load);
                        *o = self
                            .project_general(load, probe, f, omega(f), |i| xs.at(N, column, i, l));
                    }
                    true
                }
                _ => false,
            };
            if !solved {
                self.outputs_at_points(group, out)?;
            }
        }
        for (&p, &v) in order.iter().zip(values.iter()) {
            out[p] = v;
        }
        Ok(())
    }

    /// One chunk of [`Self::sweep_outputs_into`] on the general path: the outputs
    /// `indices` at every point of `fs` into `out` (point-major), `L::WIDTH` points at a
    /// time in SIMD lanes where the CPU has them; `None` where this size or CPU has no
    /// lockstep copy (the caller goes point by point).
    pub(super) fn general_sweep_chunk(
        &self,
        fs: &[f64],
        indices: &[usize],
        out: &mut [Complex<f64>],
    ) -> Option<Result<(), SingularAt>> {
        #[cfg(target_arch = "x86_64")]
        if self.n <= GENERAL_MAX_DOF {
            use std::arch::is_x86_feature_detected as has;
            if has!("avx512f") && has!("fma") {
                // SAFETY: the CPU has AVX-512F and FMA.
                return unsafe { self.general_sweep_avx512(fs, indices, out) };
            }
            if has!("avx2") && has!("fma") {
                // SAFETY: the CPU has AVX2 and FMA.
                return unsafe { self.general_sweep_avx2(fs, indices, out) };
            }
        }
        let _ = (fs, indices, out);
        None
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,fma")]
    pub(crate) fn general_sweep_avx512(
        &self,
        fs: &[f64],
        indices: &[usize],
        out: &mut [Complex<f64>],
    ) -> Option<Result<(), SingularAt>> {
        self.general_sweep_sized::<Pair<Avx512>>(fs, indices, out)
    }

    /// [`Self::general_sweep_chunk`] in two interleaved AVX2 groups, eight points at a time
    /// (public to the crate for the test that runs every width this CPU has).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub(crate) fn general_sweep_avx2(
        &self,
        fs: &[f64],
        indices: &[usize],
        out: &mut [Complex<f64>],
    ) -> Option<Result<(), SingularAt>> {
        self.general_sweep_sized::<Pair<Avx2>>(fs, indices, out)
    }

    /// The general sweep at lanes `L`: `None` on a lockstep engine (whose one-point path is
    /// the fused one, `lockstep`), above [`GENERAL_MAX_DOF`] or [`MAX_LOADS`].
    #[inline(always)]
    fn general_sweep_sized<L: Lanes>(
        &self,
        fs: &[f64],
        indices: &[usize],
        out: &mut [Complex<f64>],
    ) -> Option<Result<(), SingularAt>> {
        if self.lockstep {
            return None;
        }
        let loads = Loads::of(indices.iter().copied(), self.probes.len())?;
        sized8!(self.n, N => self.general_sweep_lanes::<L, N>(fs, indices, &loads, out))
    }

    /// Groups of `L::WIDTH` points in lockstep; a short last group padded with copies of its
    /// last point; a group with a zero pivot in some lane goes point by point, which reports
    /// the first singular point in order.
    #[inline(always)]
    fn general_sweep_lanes<L: Lanes, const N: usize>(
        &self,
        fs: &[f64],
        indices: &[usize],
        loads: &Loads,
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        let (width, m, np) = (L::WIDTH, indices.len(), self.probes.len());
        let mut xs = LaneDisplacements::new();
        for (group, out) in fs.chunks(width).zip(out.chunks_mut(width * m)) {
            let mut lanes = [0.0; MAX_WIDTH];
            for (l, f) in lanes[..width].iter_mut().enumerate() {
                *f = group[l.min(group.len() - 1)];
            }
            if !self.solve_general_lanes::<L, N>(&lanes[..width], loads.ids(), None, &mut xs) {
                let mut ws = self.workspace();
                for (&f, o) in group.iter().zip(out.chunks_exact_mut(m)) {
                    self.outputs_general_of(f, indices, &mut ws, o)?;
                }
                continue;
            }
            for (l, (&f, o)) in group.iter().zip(out.chunks_exact_mut(m)).enumerate() {
                for (v, &index) in o.iter_mut().zip(indices) {
                    let (load, probe) = (index / np, index % np);
                    let column = loads.column(load);
                    *v = self.project_general(load, probe, f, omega(f), |i| xs.at(N, column, i, l));
                }
            }
        }
        Ok(())
    }

    /// Z with the series dampers and the right-hand sides of `loads` at the `L::WIDTH`
    /// points `fs` (one per lane), solved in lockstep into `xs`; false at a zero pivot in
    /// any lane. The operations per lane are those of `assemble_general`, `load_rhs` and
    /// `linalg::solve_many_in_place`. With `reads` (the one load each lane reads), a lane's
    /// other columns get a zero right-hand side instead of their own (a road's costs sines
    /// and cosines): the factorisation is shared and each column is eliminated on its own,
    /// so the column a lane reads has the same bits either way.
    // i, j index Z and the row-major K, M, C, H and b bᵀ alike.
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn solve_general_lanes<L: Lanes, const N: usize>(
        &self,
        fs: &[f64],
        loads: &[usize],
        reads: Option<&[usize]>,
        xs: &mut LaneDisplacements,
    ) -> bool {
        let width = L::WIDTH;
        let w = L::from_fn(|l| omega(fs[l]));
        let w2 = w.mul(w);
        let mut bands = [0usize; MAX_WIDTH];
        for (b, &f) in bands.iter_mut().zip(&fs[..width]) {
            *b = self.band(f);
        }
        let same_band = bands[..width].iter().all(|&b| b == bands[0]);
        let c0 = &self.damping_rows[bands[0]];
        let mut a = [[const { MaybeUninit::<Cx<L>>::uninit() }; N]; N];
        for i in 0..N {
            for j in 0..N {
                let k = i * N + j;
                let c = if same_band {
                    L::splat(c0[k])
                } else {
                    L::from_fn(|l| self.damping_rows[bands[l]][k])
                };
                // (K − (ω·ω)·M) + i(ω·C + H), each operation rounded, as `assemble_general`.
                a[i][j].write(Cx {
                    re: L::splat(self.stiffness[k]).sub(w2.mul(L::splat(self.mass[k]))),
                    im: w.mul(c).add(L::splat(self.hysteretic[k])),
                });
            }
        }
        // SAFETY: every element was written above; `[MaybeUninit<T>; N]` has the layout of
        // `[T; N]`.
        let a = unsafe { &mut *(&raw mut a).cast::<[[Cx<L>; N]; N]>() };
        for (outer, rate) in &self.series {
            let mut ks = [Complex::new(0.0, 0.0); MAX_WIDTH];
            for (k, &f) in ks.iter_mut().zip(&fs[..width]) {
                *k = rate.complex_stiffness(f);
            }
            let ks = Cx {
                re: L::from_fn(|l| ks[l].re),
                im: L::from_fn(|l| ks[l].im),
            };
            for i in 0..N {
                for j in 0..N {
                    // a += k* · b as `Complex * f64` then `+=`: two products, two sums.
                    let b = L::splat(outer[i * N + j]);
                    a[i][j] = Cx {
                        re: a[i][j].re.add(ks.re.mul(b)),
                        im: a[i][j].im.add(ks.im.mul(b)),
                    };
                }
            }
        }
        let mut columns = [[const { MaybeUninit::<Cx<L>>::uninit() }; N]; MAX_LOADS];
        for (column, &load) in columns.iter_mut().zip(loads) {
            let mut rhs = [[Complex::new(0.0, 0.0); N]; MAX_WIDTH];
            for (l, (r, &f)) in rhs.iter_mut().zip(&fs[..width]).enumerate() {
                if reads.is_some_and(|reads| reads[l] != load) {
                    continue;
                }
                self.load_rhs(load, f, |i, v, add| {
                    if add {
                        r[i] += v;
                    } else {
                        r[i] = v;
                    }
                });
            }
            for (i, e) in column.iter_mut().enumerate() {
                e.write(Cx {
                    re: L::from_fn(|l| rhs[l][i].re),
                    im: L::from_fn(|l| rhs[l][i].im),
                });
            }
        }
        // SAFETY: the first `loads.len()` columns were written in full above.
        let columns = unsafe {
            std::slice::from_raw_parts_mut(columns.as_mut_ptr().cast::<[Cx<L>; N]>(), loads.len())
        };
        if !solve_lockstep_many(a, columns) {
            return false;
        }
        let need = loads.len() * N * MAX_WIDTH;
        if xs.x.len() < need {
            xs.x.resize(need, Complex::new(0.0, 0.0));
        }
        let (mut re, mut im) = ([0.0; MAX_WIDTH], [0.0; MAX_WIDTH]);
        for (c, column) in columns.iter().enumerate() {
            for (i, x) in column.iter().enumerate() {
                x.re.write(&mut re);
                x.im.write(&mut im);
                let at = (c * N + i) * MAX_WIDTH;
                for l in 0..width {
                    xs.x[at + l] = Complex::new(re[l], im[l]);
                }
            }
        }
        true
    }
}
