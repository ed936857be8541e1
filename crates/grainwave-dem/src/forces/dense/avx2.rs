//! The four-lane kernel (AVX2): see [`super`].
use super::{Ctx, Rec4, SimdLaw};
use crate::neighbor::StiffnessSource;
use std::arch::x86_64::*;
use wide::f64x4;

#[inline(always)]
fn to_wide(v: __m256d) -> f64x4 {
    // SAFETY: both are 32 bytes of four f64 lanes
    unsafe { std::mem::transmute::<__m256d, f64x4>(v) }
}

#[inline(always)]
fn from_wide(v: f64x4) -> __m256d {
    // SAFETY: both are 32 bytes of four f64 lanes
    unsafe { std::mem::transmute::<f64x4, __m256d>(v) }
}

#[inline(always)]
unsafe fn ld(r: &Rec4) -> __m256d {
    unsafe { _mm256_load_pd(r.0.as_ptr()) }
}

/// Minimum image, `d − L·round(d/L)` (ties to even), as [`crate::simbox::min_image`].
#[inline]
#[target_feature(enable = "avx2")]
fn min_image(d: __m256d, l: __m256d, il: __m256d) -> __m256d {
    let k = _mm256_round_pd::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(_mm256_mul_pd(d, il));
    _mm256_sub_pd(d, _mm256_mul_pd(l, k))
}

/// One block of up to four pairs `q..q + m` of particle `i` (`m` ≥ 1); lanes past `m` use
/// `i` itself (a zero force, not added anywhere). `FULL`: the list holds four entries from
/// `q` on (the per-pair stiffness loads all four). Partners at `end` or beyond are replaced
/// by their ghosts, the next ones of `far` from `*at` on.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn block<L: SimdLaw, const WRAP: bool, const FULL: bool>(
    ctx: &Ctx<'_>,
    i: usize,
    q: usize,
    m: usize,
    pi: [__m256d; 4],
    acc: &mut Acc,
    end: usize,
    force: *mut Rec4,
    far: &[u32],
    at: &mut usize,
) {
    unsafe {
        let pos = ctx.pos;
        let js = &ctx.list.j;
        let lane = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
        let valid = _mm256_cmp_pd::<_CMP_LT_OQ>(lane, _mm256_set1_pd(m as f64));
        let mut idx: [usize; 4] = std::array::from_fn(|t| if t < m { js[q + t] as usize } else { i });
        for j in idx.iter_mut().take(m) {
            if *j >= end {
                *j = far[*at] as usize;
                *at += 1;
            }
        }
        let p0 = ld(&pos[idx[0]]);
        let p1 = ld(&pos[idx[1]]);
        let p2 = ld(&pos[idx[2]]);
        let p3 = ld(&pos[idx[3]]);
        let t0 = _mm256_unpacklo_pd(p0, p1); // x0 x1 z0 z1
        let t1 = _mm256_unpackhi_pd(p0, p1); // y0 y1 r0 r1
        let t2 = _mm256_unpacklo_pd(p2, p3);
        let t3 = _mm256_unpackhi_pd(p2, p3);
        let xj = _mm256_permute2f128_pd::<0x20>(t0, t2);
        let zj = _mm256_permute2f128_pd::<0x31>(t0, t2);
        let yj = _mm256_permute2f128_pd::<0x20>(t1, t3);
        let rj = _mm256_permute2f128_pd::<0x31>(t1, t3);
        let mut dx = _mm256_sub_pd(pi[0], xj);
        let mut dy = _mm256_sub_pd(pi[1], yj);
        let mut dz = _mm256_sub_pd(pi[2], zj);
        if WRAP {
            let lv = [0, 1, 2].map(|c| _mm256_set1_pd(ctx.l[c]));
            let ilv = [0, 1, 2].map(|c| _mm256_set1_pd(ctx.il[c]));
            dx = min_image(dx, lv[0], ilv[0]);
            dy = min_image(dy, lv[1], ilv[1]);
            dz = min_image(dz, lv[2], ilv[2]);
        }
        let r2 = _mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
            _mm256_mul_pd(dz, dz),
        );
        let rs = _mm256_add_pd(pi[3], rj);
        let rs2 = _mm256_mul_pd(rs, rs);
        let k = match ctx.list.stiffness_source() {
            StiffnessSource::Shared(k) if FULL => _mm256_set1_pd(k),
            StiffnessSource::Shared(k) => _mm256_and_pd(_mm256_set1_pd(k), valid),
            // C√R*, R* = rᵢrⱼ/rₛ: the operations of the law, so the same bits
            StiffnessSource::FromRadii(c) => _mm256_mul_pd(
                _mm256_set1_pd(c),
                _mm256_sqrt_pd(_mm256_div_pd(_mm256_mul_pd(pi[3], rj), rs)),
            ),
            StiffnessSource::PerPair(ks) if FULL => _mm256_loadu_pd(ks.as_ptr().add(q)),
            StiffnessSource::PerPair(ks) => {
                _mm256_maskload_pd(ks.as_ptr().add(q), _mm256_castpd_si256(valid))
            }
        };
        let touch = _mm256_and_pd(valid, _mm256_cmp_pd::<_CMP_LT_OQ>(r2, rs2));
        // lanes without contact: r = rs, δ = 0, zero force
        let r = _mm256_sqrt_pd(_mm256_blendv_pd(rs2, r2, touch));
        let delta = _mm256_and_pd(_mm256_sub_pd(rs, r), touch);
        let inv_r = _mm256_div_pd(_mm256_set1_pd(1.0), r);
        let (f, u) = L::elastic4(to_wide(k), to_wide(delta));
        let (f, u) = (from_wide(f), from_wide(u));
        acc.energy = _mm256_add_pd(acc.energy, u);
        acc.max_ov = _mm256_max_pd(acc.max_ov, delta);
        let s = _mm256_mul_pd(f, inv_r);
        let fx = _mm256_mul_pd(s, dx);
        let fy = _mm256_mul_pd(s, dy);
        let fz = _mm256_mul_pd(s, dz);
        let zero = _mm256_setzero_pd();
        let u0 = _mm256_unpacklo_pd(fx, fy); // fx0 fy0 fx2 fy2
        let u1 = _mm256_unpackhi_pd(fx, fy); // fx1 fy1 fx3 fy3
        let u2 = _mm256_unpacklo_pd(fz, zero); // fz0 0 fz2 0
        let u3 = _mm256_unpackhi_pd(fz, zero);
        let per = [
            _mm256_permute2f128_pd::<0x20>(u0, u2),
            _mm256_permute2f128_pd::<0x20>(u1, u3),
            _mm256_permute2f128_pd::<0x31>(u0, u2),
            _mm256_permute2f128_pd::<0x31>(u1, u3),
        ];
        // the pair order of the generic loop: the sum on i, lane by lane
        acc.fi = _mm256_add_pd(acc.fi, per[0]);
        acc.fi = _mm256_add_pd(acc.fi, per[1]);
        acc.fi = _mm256_add_pd(acc.fi, per[2]);
        acc.fi = _mm256_add_pd(acc.fi, per[3]);
        for t in 0..m {
            let dst = force.add(idx[t]) as *mut f64;
            _mm256_store_pd(dst, _mm256_sub_pd(_mm256_load_pd(dst), per[t]));
        }
    }
}

/// Running sums of one chunk.
pub(super) struct Acc {
    fi: __m256d,
    energy: __m256d,
    max_ov: __m256d,
}

/// The pairs of slots `a..b`, their forces into the records from `force` on: the slots'
/// and, for partners beyond `b`, the ghosts `far` (in pair order). `wrap[i]`: particle `i`
/// has a pair across a periodic boundary (the others skip the minimum image).
#[inline(always)]
pub(super) unsafe fn chunk_body<L: SimdLaw>(
    ctx: &Ctx<'_>,
    a: usize,
    b: usize,
    force: *mut Rec4,
    far: &[u32],
) -> (f64, f64) {
    unsafe {
        let (pos, start) = (ctx.pos, &ctx.list.start);
        let len = match ctx.list.stiffness_source() {
            StiffnessSource::PerPair(ks) => ctx.list.j.len().min(ks.len()),
            _ => ctx.list.j.len(),
        };
        let n = ctx.slots;
        assert!(b < start.len() && b <= n && pos.len() >= n && ctx.wrap.len() >= b && ctx.checked);
        debug_assert!(far.iter().all(|&g| (g as usize) < pos.len() && g as usize >= n));
        assert!(start[b] as usize <= len);
        let mut acc = Acc {
            fi: _mm256_setzero_pd(),
            energy: _mm256_setzero_pd(),
            max_ov: _mm256_setzero_pd(),
        };
        let end = b;
        let mut at = 0;
        for i in a..b {
            let (q0, q1) = (start[i] as usize, start[i + 1] as usize);
            if q0 == q1 {
                continue;
            }
            let p = &pos[i].0;
            let pi = [0, 1, 2, 3].map(|c| _mm256_set1_pd(p[c]));
            let wrap = ctx.wrap[i];
            acc.fi = _mm256_setzero_pd();
            let mut q = q0;
            while q < q1 {
                let m = (q1 - q).min(4);
                let (acc, at) = (&mut acc, &mut at);
                match (wrap, q + 4 <= len) {
                    (false, true) => block::<L, false, true>(ctx, i, q, m, pi, acc, end, force, far, at),
                    (true, true) => block::<L, true, true>(ctx, i, q, m, pi, acc, end, force, far, at),
                    (false, false) => block::<L, false, false>(ctx, i, q, m, pi, acc, end, force, far, at),
                    (true, false) => block::<L, true, false>(ctx, i, q, m, pi, acc, end, force, far, at),
                }
                q += 4;
            }
            let dst = force.add(i) as *mut f64;
            _mm256_store_pd(dst, _mm256_add_pd(_mm256_load_pd(dst), acc.fi));
        }
        assert_eq!(at, far.len(), "the plan's ghosts differ from the pairs");
        let e = to_wide(acc.energy).to_array();
        let m = to_wide(acc.max_ov).to_array();
        (
            (e[0] + e[1]) + (e[2] + e[3]),
            m.iter().copied().fold(0.0, f64::max),
        )
    }
}

/// [`chunk_body`] for AVX2.
#[target_feature(enable = "avx2")]
pub(super) unsafe fn chunk<L: SimdLaw>(
    ctx: &Ctx<'_>,
    a: usize,
    b: usize,
    force: *mut Rec4,
    far: &[u32],
) -> (f64, f64) {
    unsafe { chunk_body::<L>(ctx, a, b, force, far) }
}
