//! Four-lane versions of the contact laws for the SIMD kernels.
use crate::contact::{hertz::HertzKernel, linear::LinearKernel};
#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;
use wide::f64x4;

/// A law evaluated on four contacts at once (same formulas as its scalar
/// [`crate::contact::LawKernel`]).
pub trait SimdLaw {
    /// Elastic force and energy for overlaps `delta` ≥ 0 (0 gives 0).
    fn elastic4(k: f64x4, delta: f64x4) -> (f64x4, f64x4);
    /// The damping scale: 1 (linear dashpot) or δ^{1/4} (Tsuji).
    fn damping_scale4(delta: f64x4) -> f64x4;
    /// [`SimdLaw::elastic4`] on eight lanes (the AVX-512 kernel; the same operations).
    ///
    /// # Safety
    /// Only on a CPU with AVX-512F.
    #[cfg(target_arch = "x86_64")]
    unsafe fn elastic8(k: __m512d, delta: __m512d) -> (__m512d, __m512d);
    /// [`SimdLaw::elastic8`] with powers of δ from refined hardware estimates
    /// ([`rsqrt8`], within 2 ulp) instead of IEEE square roots. `delta` ≥ 0.
    ///
    /// # Safety
    /// Only on a CPU with AVX-512F.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn elastic8_fast(k: __m512d, delta: __m512d) -> (__m512d, __m512d) {
        unsafe { Self::elastic8(k, delta) }
    }
    /// [`SimdLaw::elastic8_fast`] with the stiffness C√R* from the radii: `p` = rᵢrⱼ [m²],
    /// `rs` = rᵢ + rⱼ [m], so R* = p/rₛ and √R* = p/√(p·rₛ). `delta` ≥ 0.
    ///
    /// # Safety
    /// Only on a CPU with AVX-512F.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn elastic8_radii(c: __m512d, p: __m512d, rs: __m512d, delta: __m512d) -> (__m512d, __m512d) {
        unsafe {
            let k = _mm512_mul_pd(c, _mm512_mul_pd(p, rsqrt8(_mm512_mul_pd(p, rs))));
            Self::elastic8_fast(k, delta)
        }
    }
}

/// 1/√x on eight lanes: the 14-bit hardware estimate refined by two Newton steps
/// (y ← y + y(½ − ½x·y²)), within 2 ulp of the exact value for normal x > 0.
///
/// # Safety
/// Only on a CPU with AVX-512F.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub unsafe fn rsqrt8(x: __m512d) -> __m512d {
    unsafe {
        let h = _mm512_mul_pd(_mm512_set1_pd(0.5), x);
        let half = _mm512_set1_pd(0.5);
        let mut y = _mm512_rsqrt14_pd(x);
        for _ in 0..2 {
            let e = _mm512_fnmadd_pd(_mm512_mul_pd(h, y), y, half);
            y = _mm512_fmadd_pd(y, e, y);
        }
        y
    }
}

impl SimdLaw for HertzKernel {
    #[inline(always)]
    fn elastic4(k: f64x4, delta: f64x4) -> (f64x4, f64x4) {
        let f = k * delta * delta.sqrt();
        (f, f64x4::splat(0.4) * f * delta)
    }
    #[inline(always)]
    fn damping_scale4(delta: f64x4) -> f64x4 {
        delta.sqrt().sqrt()
    }
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn elastic8(k: __m512d, delta: __m512d) -> (__m512d, __m512d) {
        unsafe {
            let f = _mm512_mul_pd(_mm512_mul_pd(k, delta), _mm512_sqrt_pd(delta));
            (f, _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(0.4), f), delta))
        }
    }
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn elastic8_fast(k: __m512d, delta: __m512d) -> (__m512d, __m512d) {
        unsafe {
            // √δ = δ/√δ; lanes with δ = 0 take the estimate of 1 (finite) times 0
            let zero = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(delta, _mm512_setzero_pd());
            let y = rsqrt8(_mm512_mask_blend_pd(zero, delta, _mm512_set1_pd(1.0)));
            let f = _mm512_mul_pd(_mm512_mul_pd(k, delta), _mm512_mul_pd(delta, y));
            (f, _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(0.4), f), delta))
        }
    }
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn elastic8_radii(c: __m512d, p: __m512d, rs: __m512d, delta: __m512d) -> (__m512d, __m512d) {
        unsafe { Self::radii8(c, p, rs, delta) }
    }
}

impl HertzKernel {
    /// F = C√R*·δ^{3/2} = C·δ·√(R*δ) with √(R*δ) = pδ/√(p·rₛ·δ): one refined estimate for
    /// the stiffness and √δ together (lanes with δ = 0 take the estimate of 1 times 0).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn radii8(c: __m512d, p: __m512d, rs: __m512d, delta: __m512d) -> (__m512d, __m512d) {
        unsafe {
            let zero = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(delta, _mm512_setzero_pd());
            let pd = _mm512_mul_pd(p, delta);
            let x = _mm512_mask_blend_pd(zero, _mm512_mul_pd(pd, rs), _mm512_set1_pd(1.0));
            let root = _mm512_mul_pd(pd, rsqrt8(x));
            let f = _mm512_mul_pd(_mm512_mul_pd(c, delta), root);
            (f, _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(0.4), f), delta))
        }
    }
}

impl SimdLaw for LinearKernel {
    #[inline(always)]
    fn elastic4(k: f64x4, delta: f64x4) -> (f64x4, f64x4) {
        let f = k * delta;
        (f, f64x4::splat(0.5) * f * delta)
    }
    #[inline(always)]
    fn damping_scale4(_delta: f64x4) -> f64x4 {
        f64x4::ONE
    }
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn elastic8(k: __m512d, delta: __m512d) -> (__m512d, __m512d) {
        unsafe {
            let f = _mm512_mul_pd(k, delta);
            (f, _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(0.5), f), delta))
        }
    }
}
