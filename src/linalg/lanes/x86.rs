//! x86-64 implementations of [`super::Lanes`]: four lanes in an AVX2 register, eight in an
//! AVX-512 one. Neighbours: `lanes` (the trait, the one-lane and paired forms, the lockstep
//! solve) above; nothing below.
//!
//! The intrinsics below are sound to call only on a CPU with the named features. Values
//! of these types are only made inside functions compiled with those features and
//! reached after `is_x86_feature_detected!` said yes (`analysis::frf`'s dispatch); the
//! methods are `inline(always)` so they compile into those functions.

use super::Lanes;
use std::arch::x86_64::*;

/// Four lanes in an AVX2 register (FMA3 for the fused operations).
#[derive(Clone, Copy)]
pub(crate) struct Avx2(__m256d);

/// Eight lanes in an AVX-512 register.
#[derive(Clone, Copy)]
pub(crate) struct Avx512(__m512d);

impl Lanes for Avx2 {
    const WIDTH: usize = 4;
    type Mask = __m256d;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        // SAFETY (this and every block below): see the module note.
        Avx2(unsafe { _mm256_set1_pd(x) })
    }
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        let a: [f64; 4] = std::array::from_fn(f);
        Avx2(unsafe { _mm256_loadu_pd(a.as_ptr()) })
    }
    #[inline(always)]
    fn load(xs: &[f64]) -> Self {
        let xs: &[f64; 4] = xs[..4].try_into().expect("4 lanes");
        Avx2(unsafe { _mm256_loadu_pd(xs.as_ptr()) })
    }
    #[inline(always)]
    fn write(self, out: &mut [f64]) {
        let out: &mut [f64; 4] = (&mut out[..4]).try_into().expect("4 lanes");
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Avx2(unsafe { _mm256_add_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Avx2(unsafe { _mm256_sub_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Avx2(unsafe { _mm256_mul_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        Avx2(unsafe { _mm256_div_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        Avx2(unsafe { _mm256_fmadd_pd(self.0, b.0, c.0) })
    }
    #[inline(always)]
    fn neg_mul_add(self, b: Self, c: Self) -> Self {
        Avx2(unsafe { _mm256_fnmadd_pd(self.0, b.0, c.0) })
    }
    #[inline(always)]
    fn gt(self, o: Self) -> __m256d {
        unsafe { _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn eq(self, o: Self) -> __m256d {
        unsafe { _mm256_cmp_pd::<_CMP_EQ_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn and(m: __m256d, n: __m256d) -> __m256d {
        unsafe { _mm256_and_pd(m, n) }
    }
    #[inline(always)]
    fn select(m: __m256d, a: Self, b: Self) -> Self {
        // blendv takes its second operand where the mask is set.
        Avx2(unsafe { _mm256_blendv_pd(b.0, a.0, m) })
    }
    #[inline(always)]
    fn all(m: __m256d) -> bool {
        unsafe { _mm256_movemask_pd(m) == 0b1111 }
    }
    #[inline(always)]
    fn any(m: __m256d) -> bool {
        unsafe { _mm256_movemask_pd(m) != 0 }
    }
}

impl Lanes for Avx512 {
    const WIDTH: usize = 8;
    type Mask = __mmask8;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Avx512(unsafe { _mm512_set1_pd(x) })
    }
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        let a: [f64; 8] = std::array::from_fn(f);
        Avx512(unsafe { _mm512_loadu_pd(a.as_ptr()) })
    }
    #[inline(always)]
    fn load(xs: &[f64]) -> Self {
        let xs: &[f64; 8] = xs[..8].try_into().expect("8 lanes");
        Avx512(unsafe { _mm512_loadu_pd(xs.as_ptr()) })
    }
    #[inline(always)]
    fn write(self, out: &mut [f64]) {
        let out: &mut [f64; 8] = (&mut out[..8]).try_into().expect("8 lanes");
        unsafe { _mm512_storeu_pd(out.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Avx512(unsafe { _mm512_add_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Avx512(unsafe { _mm512_sub_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Avx512(unsafe { _mm512_mul_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        Avx512(unsafe { _mm512_div_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        Avx512(unsafe { _mm512_fmadd_pd(self.0, b.0, c.0) })
    }
    #[inline(always)]
    fn neg_mul_add(self, b: Self, c: Self) -> Self {
        Avx512(unsafe { _mm512_fnmadd_pd(self.0, b.0, c.0) })
    }
    #[inline(always)]
    fn gt(self, o: Self) -> __mmask8 {
        unsafe { _mm512_cmp_pd_mask::<_CMP_GT_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn eq(self, o: Self) -> __mmask8 {
        unsafe { _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn and(m: __mmask8, n: __mmask8) -> __mmask8 {
        m & n
    }
    #[inline(always)]
    fn select(m: __mmask8, a: Self, b: Self) -> Self {
        // mask_blend takes its second operand where the mask is set.
        Avx512(unsafe { _mm512_mask_blend_pd(m, b.0, a.0) })
    }
    #[inline(always)]
    fn all(m: __mmask8) -> bool {
        m == 0xff
    }
    #[inline(always)]
    fn any(m: __mmask8) -> bool {
        m != 0
    }
}
