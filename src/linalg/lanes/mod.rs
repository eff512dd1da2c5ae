//! Several small complex systems solved in lockstep, one per SIMD lane, and the scalar
//! case as one lane of the same code.
//!
//! A frequency sweep solves the same 6×6 pattern thousands of times. One solve alone is
//! latency-bound (each pivot waits on the one before), so the sweep gives each SIMD lane its
//! own frequency point and runs [`solve_lockstep`] on [`Lanes::WIDTH`] points at once: 16
//! with AVX-512 (`Pair<Avx512>`: two registers interleaved), 8 with AVX2. Every lane performs,
//! in the same order, the operations the one-point path (`linalg::solve_in_place`, over
//! slices) performs — IEEE multiply, divide and fused multiply-add, each correctly rounded —
//! so a point's result has the same bits whichever width solved it, and on any machine (the
//! scalar `f64::mul_add` is the same fused operation, in hardware or in libm).
//!
//! Neighbours: uses nothing else in the crate; used by `analysis::frf`.

use std::mem::MaybeUninit;

use nalgebra::Complex;

/// Widest lane count any implementation has.
pub(crate) const MAX_WIDTH: usize = 16;

/// `WIDTH` doubles operated on together. Implementations other than `f64` must only be
/// created inside code compiled for (and dispatched to after detecting) their CPU features.
pub(crate) trait Lanes: Copy {
    /// Number of lanes.
    const WIDTH: usize;
    /// Per-lane truth value.
    type Mask: Copy;
    /// All lanes `x`.
    fn splat(x: f64) -> Self;
    /// Lane `l` is `f(l)`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Lanes from `xs[..WIDTH]`.
    fn load(xs: &[f64]) -> Self;
    /// The lanes into `out[..WIDTH]`.
    fn write(self, out: &mut [f64]);
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn mul(self, o: Self) -> Self;
    fn div(self, o: Self) -> Self;
    /// `self · b + c`, rounded once.
    fn mul_add(self, b: Self, c: Self) -> Self;
    /// `c − self · b`, rounded once.
    fn neg_mul_add(self, b: Self, c: Self) -> Self;
    /// Lane-wise `self > o` (false for NaN).
    fn gt(self, o: Self) -> Self::Mask;
    /// Lane-wise `self == o` (false for NaN; −0 == +0).
    fn eq(self, o: Self) -> Self::Mask;
    fn and(m: Self::Mask, n: Self::Mask) -> Self::Mask;
    /// Lane-wise `m ? a : b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    fn all(m: Self::Mask) -> bool;
    fn any(m: Self::Mask) -> bool;

    /// −self, exactly (a sign flip, as scalar negation, zeros included).
    #[inline(always)]
    fn neg(self) -> Self {
        self.mul(Self::splat(-1.0))
    }
}

impl Lanes for f64 {
    const WIDTH: usize = 1;
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> f64 {
        f(0)
    }
    #[inline(always)]
    fn load(xs: &[f64]) -> f64 {
        xs[0]
    }
    #[inline(always)]
    fn write(self, out: &mut [f64]) {
        out[0] = self;
    }
    #[inline(always)]
    fn add(self, o: f64) -> f64 {
        self + o
    }
    #[inline(always)]
    fn sub(self, o: f64) -> f64 {
        self - o
    }
    #[inline(always)]
    fn mul(self, o: f64) -> f64 {
        self * o
    }
    #[inline(always)]
    fn div(self, o: f64) -> f64 {
        self / o
    }
    #[inline(always)]
    fn mul_add(self, b: f64, c: f64) -> f64 {
        f64::mul_add(self, b, c)
    }
    #[inline(always)]
    fn neg_mul_add(self, b: f64, c: f64) -> f64 {
        // −a·b + c with one rounding: negation is exact.
        f64::mul_add(-self, b, c)
    }
    #[inline(always)]
    fn gt(self, o: f64) -> bool {
        self > o
    }
    #[inline(always)]
    fn eq(self, o: f64) -> bool {
        self == o
    }
    #[inline(always)]
    fn and(m: bool, n: bool) -> bool {
        m && n
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn all(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
}

/// Two lane groups in one instruction stream (`Pair<Avx512>`: sixteen lanes), so one
/// group's division and pivot-search latency overlaps the other's arithmetic.
#[derive(Clone, Copy)]
pub(crate) struct Pair<L>(L, L);

impl<L: Lanes> Lanes for Pair<L> {
    const WIDTH: usize = 2 * L::WIDTH;
    type Mask = (L::Mask, L::Mask);
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Pair(L::splat(x), L::splat(x))
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        let lo = L::from_fn(&mut f);
        Pair(lo, L::from_fn(|l| f(l + L::WIDTH)))
    }
    #[inline(always)]
    fn load(xs: &[f64]) -> Self {
        Pair(L::load(xs), L::load(&xs[L::WIDTH..]))
    }
    #[inline(always)]
    fn write(self, out: &mut [f64]) {
        self.0.write(out);
        self.1.write(&mut out[L::WIDTH..]);
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Pair(self.0.add(o.0), self.1.add(o.1))
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Pair(self.0.sub(o.0), self.1.sub(o.1))
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Pair(self.0.mul(o.0), self.1.mul(o.1))
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        Pair(self.0.div(o.0), self.1.div(o.1))
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        Pair(self.0.mul_add(b.0, c.0), self.1.mul_add(b.1, c.1))
    }
    #[inline(always)]
    fn neg_mul_add(self, b: Self, c: Self) -> Self {
        Pair(self.0.neg_mul_add(b.0, c.0), self.1.neg_mul_add(b.1, c.1))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Self::Mask {
        (self.0.gt(o.0), self.1.gt(o.1))
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Self::Mask {
        (self.0.eq(o.0), self.1.eq(o.1))
    }
    #[inline(always)]
    fn and(m: Self::Mask, n: Self::Mask) -> Self::Mask {
        (L::and(m.0, n.0), L::and(m.1, n.1))
    }
    #[inline(always)]
    fn select(m: Self::Mask, a: Self, b: Self) -> Self {
        Pair(L::select(m.0, a.0, b.0), L::select(m.1, a.1, b.1))
    }
    #[inline(always)]
    fn all(m: Self::Mask) -> bool {
        L::all(m.0) & L::all(m.1)
    }
    #[inline(always)]
    fn any(m: Self::Mask) -> bool {
        L::any(m.0) | L::any(m.1)
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{Avx2, Avx512};

#[cfg(target_arch = "x86_64")]
mod x86;

/// `f()` compiled with hardware FMA where the CPU has it (else `mul_add` goes through
/// libm, with the same bits). `f` is inlined into the FMA-enabled wrapper (a closure called
/// once is), so every `mul_add` in it becomes one instruction.
#[inline(always)]
pub(crate) fn with_fma<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        #[target_feature(enable = "fma")]
        fn fused<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        // SAFETY: the CPU has FMA.
        return unsafe { fused(f) };
    }
    f()
}

/// A complex number per lane.
#[derive(Clone, Copy)]
pub(crate) struct Cx<L> {
    pub re: L,
    pub im: L,
}

impl<L: Lanes> Cx<L> {
    /// |z|² = re·re + im·im.
    #[inline(always)]
    pub fn norm_sqr(self) -> L {
        self.re.mul_add(self.re, self.im.mul(self.im))
    }

    /// z · o.
    #[inline(always)]
    pub fn mul(self, o: Self) -> Self {
        Cx {
            re: self.im.neg_mul_add(o.im, self.re.mul(o.re)),
            im: self.im.mul_add(o.re, self.re.mul(o.im)),
        }
    }

    /// z − f · p: the elimination's update.
    #[inline(always)]
    pub fn sub_mul(self, f: Self, p: Self) -> Self {
        Cx {
            re: f.im.mul_add(p.im, f.re.neg_mul_add(p.re, self.re)),
            im: f.im.neg_mul_add(p.re, f.re.neg_mul_add(p.im, self.im)),
        }
    }

    /// 1/z = (re, −im) / |z|², one division.
    #[inline(always)]
    pub fn inv(self) -> Self {
        let r = L::splat(1.0).div(self.norm_sqr());
        Cx {
            re: self.re.mul(r),
            im: self.im.neg().mul(r),
        }
    }

    /// Lanes where z is exactly zero.
    #[inline(always)]
    pub fn is_zero(self) -> L::Mask {
        let zero = L::splat(0.0);
        L::and(self.re.eq(zero), self.im.eq(zero))
    }

    /// Lane-wise `m ? a : b`.
    #[inline(always)]
    pub fn select(m: L::Mask, a: Self, b: Self) -> Self {
        Cx {
            re: L::select(m, a.re, b.re),
            im: L::select(m, a.im, b.im),
        }
    }
}

impl From<Complex<f64>> for Cx<f64> {
    #[inline(always)]
    fn from(z: Complex<f64>) -> Self {
        Cx { re: z.re, im: z.im }
    }
}

impl From<Cx<f64>> for Complex<f64> {
    #[inline(always)]
    fn from(z: Cx<f64>) -> Self {
        Complex::new(z.re, z.im)
    }
}

/// Solve A x = b in place in every lane by Gaussian elimination with partial pivoting (each
/// lane takes the first row of largest |a_rk|² as its own pivot), `b` overwritten with x.
/// False when a pivot is exactly zero in any lane. N ≤ 8.
///
/// Pivots are inverted once (one division each) and the back substitution multiplies by the
/// stored inverses. Row interchanges are blends under the lanes' pivot masks (a plain swap
/// when every lane agrees), so every index is a compile-time constant and the unrolled steps
/// keep the matrix in registers where they can. A row whose multiplier is exactly zero in
/// every lane is skipped (the models are sparse: the engine does not couple to the axles);
/// where only some lanes are zero, those lanes keep their row unchanged, as the one-lane
/// code does.
#[inline(always)]
pub(crate) fn solve_lockstep<L: Lanes, const N: usize>(
    a: &mut [[Cx<L>; N]; N],
    b: &mut [Cx<L>; N],
) -> bool {
    solve_lockstep_many(a, std::slice::from_mut(b))
}

/// [`solve_lockstep`] with several right-hand sides on one factorisation (several load
/// cases at one frequency per lane): each column of `b` sees, in the same order, the
/// operations a single right-hand side sees — those of `linalg::solve_many_in_place` on
/// that column — so every column's bits are those of a one-column solve.
#[inline(always)]
pub(crate) fn solve_lockstep_many<L: Lanes, const N: usize>(
    a: &mut [[Cx<L>; N]; N],
    b: &mut [[Cx<L>; N]],
) -> bool {
    const { assert!(N <= 8, "solve_lockstep unrolls up to 8 DOFs") };
    macro_rules! forward {
        ($($k:literal)*) => {
            $( if $k < N && !eliminate::<L, N, $k>(a, b) {
                return false;
            } )*
        };
    }
    macro_rules! back {
        ($($k:literal)*) => {
            $( if $k < N {
                for b in b.iter_mut() {
                    substitute::<L, N, $k>(a, b);
                }
            } )*
        };
    }
    forward!(0 1 2 3 4 5 6 7);
    back!(7 6 5 4 3 2 1 0);
    true
}

/// `for $i in $lo..$hi { $body }` written out for each of 0..8 (the bounds are compile-time
/// constants here), so the steps are straight-line code with constant indices: LLVM's own
/// unroller stops short of the 16-lane bodies.
macro_rules! unrolled {
    ($i:ident in $lo:expr, $hi:expr => $body:block) => {
        unrolled!(@ $i, $lo, $hi, $body, 0 1 2 3 4 5 6 7)
    };
    (@ $i:ident, $lo:expr, $hi:expr, $body:block, $($n:literal)*) => {
        $( {
            let $i: usize = $n;
            if $i >= $lo && $i < $hi $body
        } )*
    };
}

/// Elimination step K of [`solve_lockstep`]: pivot, invert, clear column K below row K.
/// The pivot's inverse replaces a_KK (the substitution needs only the inverse).
// `r in K + 1, N` reads as the range it replaces.
#[allow(clippy::int_plus_one)]
#[inline(always)]
fn eliminate<L: Lanes, const N: usize, const K: usize>(
    a: &mut [[Cx<L>; N]; N],
    b: &mut [[Cx<L>; N]],
) -> bool {
    let mut best = a[K][K].norm_sqr();
    let mut p = L::splat(K as f64);
    unrolled!(r in K + 1, N => {
        let v = a[r][K].norm_sqr();
        let take = v.gt(best);
        best = L::select(take, v, best);
        p = L::select(take, L::splat(r as f64), p);
    });
    if L::any(best.eq(L::splat(0.0))) {
        return false;
    }
    if !L::all(p.eq(L::splat(K as f64))) {
        // Each lane interchanges row K with its own pivot row.
        unrolled!(r in K + 1, N => {
            let m = p.eq(L::splat(r as f64));
            if L::any(m) {
                unrolled!(c in K, N => {
                    let (x, y) = (a[K][c], a[r][c]);
                    a[K][c] = Cx::select(m, y, x);
                    a[r][c] = Cx::select(m, x, y);
                });
                for b in b.iter_mut() {
                    let (x, y) = (b[K], b[r]);
                    b[K] = Cx::select(m, y, x);
                    b[r] = Cx::select(m, x, y);
                }
            }
        });
    }
    let pivot_inv = a[K][K].inv();
    a[K][K] = pivot_inv;
    unrolled!(r in K + 1, N => {
        let f = a[r][K].mul(pivot_inv);
        let skip = f.is_zero();
        if !L::any(skip) {
            unrolled!(c in K + 1, N => {
                a[r][c] = a[r][c].sub_mul(f, a[K][c]);
            });
            for b in b.iter_mut() {
                b[r] = b[r].sub_mul(f, b[K]);
            }
        } else if !L::all(skip) {
            unrolled!(c in K + 1, N => {
                a[r][c] = Cx::select(skip, a[r][c], a[r][c].sub_mul(f, a[K][c]));
            });
            for b in b.iter_mut() {
                b[r] = Cx::select(skip, b[r], b[r].sub_mul(f, b[K]));
            }
        }
    });
    true
}

/// Back-substitution step K of [`solve_lockstep`]: x_K = (b_K − Σ_{c>K} a_Kc x_c) / a_KK,
/// with a_KK already holding the pivot's inverse.
#[allow(clippy::int_plus_one)]
#[inline(always)]
fn substitute<L: Lanes, const N: usize, const K: usize>(a: &[[Cx<L>; N]; N], b: &mut [Cx<L>; N]) {
    let mut s = b[K];
    unrolled!(c in K + 1, N => {
        s = s.sub_mul(a[K][c], b[c]);
    });
    b[K] = s.mul(a[K][K]);
}

/// Benchmark support (`benches/frf.rs`, `kernel/lockstep_6x6`): `MAX_WIDTH` 6×6 systems
/// held in lane layout, solved in lockstep at the widest width the CPU has, so the kernel
/// can be timed without the frequency response's assembly and output stages around it.
#[doc(hidden)]
#[derive(Clone)]
pub struct LockstepKernel6 {
    /// `a[i][j]` re and im for every lane, then `b[i]`: `(6·6 + 6) · 2 · MAX_WIDTH` values.
    values: Vec<f64>,
}

const K6: usize = 6;

impl LockstepKernel6 {
    /// `MAX_WIDTH` systems, each a row-major 6×6 matrix and a right-hand side.
    ///
    /// # Panics
    /// When the slices are not `MAX_WIDTH` systems of size 6.
    pub fn new(a: &[Vec<Complex<f64>>], b: &[Vec<Complex<f64>>]) -> Self {
        assert!(a.len() == MAX_WIDTH && b.len() == MAX_WIDTH);
        let mut values = Vec::with_capacity((K6 * K6 + K6) * 2 * MAX_WIDTH);
        for e in 0..K6 * K6 + K6 {
            let at = |l: usize| {
                if e < K6 * K6 {
                    a[l][e]
                } else {
                    b[l][e - K6 * K6]
                }
            };
            values.extend((0..MAX_WIDTH).map(|l| at(l).re));
            values.extend((0..MAX_WIDTH).map(|l| at(l).im));
        }
        LockstepKernel6 { values }
    }

    /// Lanes solved per call.
    pub fn width(&self) -> usize {
        MAX_WIDTH
    }

    /// Load the systems and solve them; the first solution component of every lane summed
    /// (so the work cannot be optimised away), `None` at a zero pivot.
    pub fn solve(&self) -> Option<Complex<f64>> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU has AVX-512F and FMA.
            return unsafe { self.solve_avx512() };
        }
        self.solve_width::<f64>()
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,fma")]
    unsafe fn solve_avx512(&self) -> Option<Complex<f64>> {
        self.solve_width::<Pair<Avx512>>()
    }

    /// Element `e` of lanes `g..g + L::WIDTH`.
    #[inline(always)]
    fn lane<L: Lanes>(&self, g: usize, e: usize) -> Cx<L> {
        let at = |row: usize| &self.values[row * MAX_WIDTH + g..];
        Cx {
            re: L::load(at(2 * e)),
            im: L::load(at(2 * e + 1)),
        }
    }

    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn solve_width<L: Lanes>(&self) -> Option<Complex<f64>> {
        let mut sum = Complex::new(0.0, 0.0);
        for g in (0..MAX_WIDTH).step_by(L::WIDTH) {
            // As `FrfEngine`'s assembly: written in full, so not zero-filled first.
            let mut a = [[const { MaybeUninit::<Cx<L>>::uninit() }; K6]; K6];
            let mut b = [const { MaybeUninit::<Cx<L>>::uninit() }; K6];
            for i in 0..K6 {
                for j in 0..K6 {
                    a[i][j].write(self.lane(g, i * K6 + j));
                }
                b[i].write(self.lane(g, K6 * K6 + i));
            }
            // SAFETY: every element was written above; `[MaybeUninit<T>; N]` has the layout
            // of `[T; N]`.
            let (a, b) = unsafe {
                (
                    &mut *(&raw mut a).cast::<[[Cx<L>; K6]; K6]>(),
                    &mut *(&raw mut b).cast::<[Cx<L>; K6]>(),
                )
            };
            if !solve_lockstep(a, b) {
                return None;
            }
            let (mut re, mut im) = ([0.0; MAX_WIDTH], [0.0; MAX_WIDTH]);
            b[0].re.write(&mut re);
            b[0].im.write(&mut im);
            for l in 0..L::WIDTH {
                sum += Complex::new(re[l], im[l]);
            }
        }
        Some(sum)
    }
}
