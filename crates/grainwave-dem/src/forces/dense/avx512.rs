//! The eight-lane kernel (AVX-512F/VL, selected at run time): see [`super`].
//!
//! Unlike the four-lane kernel, it does not take the pairs particle by particle: it runs
//! over the chunk's half list in flat blocks of eight consecutive pairs (which may belong to
//! several particles `i`), gathers both records of each pair, subtracts each pair's force
//! from `j` in pair order and sums it on `i` in a register until the pairs move on to the
//! next particle. Every block has the same shape (all eight lanes used; the minimum image
//! applied to every lane of a run of 16 pairs in which some particle has a pair across a
//! periodic boundary, and to none elsewhere, where it is exactly `d` itself), the
//! data-dependent branches being "same `i` as the previous pair" and "a partner beyond the
//! chunk" (whose lanes then take their ghosts' records, the next ones of the plan's list, in
//! one expanding load); only the chunk's last block has masked lanes (they use slot `a` for
//! both partners and carry a zero force). Two blocks' forces are computed before their
//! partners are updated. The per-pair `i` comes from [`super::DenseWorkspace`].
use super::{Ctx, Rec4, SimdLaw};
use crate::neighbor::StiffnessSource;
use std::arch::x86_64::*;

#[inline(always)]
unsafe fn ld(r: *const Rec4) -> __m256d {
    unsafe { _mm256_load_pd(r as *const f64) }
}

/// Minimum image, `d − L·round(d/L)` (ties to even), as [`crate::simbox::min_image`].
#[inline(always)]
unsafe fn min_image(d: __m512d, l: __m512d, il: __m512d) -> __m512d {
    unsafe {
        let k =
            _mm512_roundscale_pd::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(_mm512_mul_pd(d, il));
        _mm512_sub_pd(d, _mm512_mul_pd(l, k))
    }
}

/// x, y, z, r of the eight records `idx` (in lane order).
#[inline(always)]
unsafe fn gather(pos: *const Rec4, idx: &[u32; 8]) -> [__m512d; 4] {
    unsafe {
        let rec = |t: usize| ld(pos.add(idx[t] as usize));
        // [P0|P2] [P1|P3] [P4|P6] [P5|P7] → x, y, z, r
        let z02 = _mm512_insertf64x4::<1>(_mm512_castpd256_pd512(rec(0)), rec(2));
        let z13 = _mm512_insertf64x4::<1>(_mm512_castpd256_pd512(rec(1)), rec(3));
        let z46 = _mm512_insertf64x4::<1>(_mm512_castpd256_pd512(rec(4)), rec(6));
        let z57 = _mm512_insertf64x4::<1>(_mm512_castpd256_pd512(rec(5)), rec(7));
        let a0 = _mm512_unpacklo_pd(z02, z13); // (x0 x1)(z0 z1)(x2 x3)(z2 z3)
        let b0 = _mm512_unpackhi_pd(z02, z13); // (y0 y1)(r0 r1)(y2 y3)(r2 r3)
        let a1 = _mm512_unpacklo_pd(z46, z57);
        let b1 = _mm512_unpackhi_pd(z46, z57);
        [
            _mm512_shuffle_f64x2::<0x88>(a0, a1),
            _mm512_shuffle_f64x2::<0x88>(b0, b1),
            _mm512_shuffle_f64x2::<0xdd>(a0, a1),
            _mm512_shuffle_f64x2::<0xdd>(b0, b1),
        ]
    }
}

/// Running sums and loop constants of one chunk.
struct Acc {
    /// the particle whose pairs are being summed (pairs come in ascending `i`) and its sum
    /// so far, added to its record when the next particle's pairs begin
    cur: usize,
    fi: __m256d,
    energy: __m512d,
    max_ov: __m512d,
    l: [__m512d; 3],
    il: [__m512d; 3],
    /// the chunk's ghosts of its pairs with partners beyond it, in pair order, and how many
    /// of them the blocks so far took
    far: *const u32,
    far_len: usize,
    far_at: usize,
    /// the chunk's end: partners at or beyond it are replaced by their ghosts
    end: usize,
}

/// A block's pair forces as records `[Fx, Fy, Fz, 0]`, with the records of each lane's
/// partners (`j` or its ghost, and `i`).
struct Block {
    per: [__m256d; 8],
    jdx: [u32; 8],
    idx: [u32; 8],
}

/// The forces of the block of pairs `q..q + 8` (lanes outside `valid` masked: slot `a`,
/// zero force); the block's energy and overlaps go into `acc`.
#[inline(always)]
unsafe fn forces<L: SimdLaw, const WRAP: bool>(
    ctx: &Ctx<'_>,
    q: usize,
    valid: __mmask8,
    acc: &mut Acc,
    a: usize,
) -> Block {
    unsafe {
        let pos = ctx.pos.as_ptr();
        let fill = _mm256_set1_epi32(a as i32);
        let jv = _mm256_mask_loadu_epi32(fill, valid, ctx.list.j.as_ptr().add(q) as *const i32);
        // partners beyond the chunk: their ghosts, the next ones of the plan's list
        let far = _mm256_mask_cmpge_epu32_mask(valid, jv, _mm256_set1_epi32(acc.end as i32));
        let jv = if far != 0 {
            let k = far.count_ones() as usize;
            assert!(
                acc.far_at + k <= acc.far_len,
                "the plan's ghosts differ from the pairs"
            );
            let g = _mm256_mask_expandloadu_epi32(jv, far, acc.far.add(acc.far_at) as *const i32);
            acc.far_at += k;
            g
        } else {
            jv
        };
        let iv = _mm256_mask_loadu_epi32(fill, valid, ctx.pair_i.as_ptr().add(q) as *const i32);
        let mut jdx = [0u32; 8];
        let mut idx = [0u32; 8];
        _mm256_storeu_si256(jdx.as_mut_ptr() as *mut __m256i, jv);
        _mm256_storeu_si256(idx.as_mut_ptr() as *mut __m256i, iv);
        // the indices read back from memory one by one (load ports), not extracted from the
        // vectors (shuffle port, which the transposes need)
        std::hint::black_box((&mut jdx, &mut idx));
        let [xj, yj, zj, rj] = gather(pos, &jdx);
        let [xi, yi, zi, ri] = gather(pos, &idx);
        let (mut dx, mut dy, mut dz) = (
            _mm512_sub_pd(xi, xj),
            _mm512_sub_pd(yi, yj),
            _mm512_sub_pd(zi, zj),
        );
        if WRAP {
            dx = min_image(dx, acc.l[0], acc.il[0]);
            dy = min_image(dy, acc.l[1], acc.il[1]);
            dz = min_image(dz, acc.l[2], acc.il[2]);
        }
        let r2 = _mm512_add_pd(
            _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
            _mm512_mul_pd(dz, dz),
        );
        let rs = _mm512_add_pd(ri, rj);
        let rs2 = _mm512_mul_pd(rs, rs);
        let touch = _mm512_mask_cmp_pd_mask::<_CMP_LT_OQ>(valid, r2, rs2);
        // lanes without contact: r² = rs², δ = 0, zero force
        let r2 = _mm512_mask_blend_pd(touch, rs2, r2);
        // 1/r and r = r²/r from the refined estimate (no divider), δ ≥ 0 on contact lanes
        let inv_r = super::super::simd::rsqrt8(r2);
        let r = _mm512_mul_pd(r2, inv_r);
        let delta = _mm512_max_pd(_mm512_maskz_sub_pd(touch, rs, r), _mm512_setzero_pd());
        // the stiffness shared, stored per pair, or C√R* from the radii (refined estimates:
        // within a few ulp of the law's)
        let (f, u) = match ctx.list.stiffness_source() {
            StiffnessSource::Shared(k) => L::elastic8_fast(_mm512_set1_pd(k), delta),
            StiffnessSource::FromRadii(c) => {
                L::elastic8_radii(_mm512_set1_pd(c), _mm512_mul_pd(ri, rj), rs, delta)
            }
            StiffnessSource::PerPair(ks) => {
                L::elastic8_fast(_mm512_maskz_loadu_pd(valid, ks.as_ptr().add(q)), delta)
            }
        };
        acc.energy = _mm512_add_pd(acc.energy, u);
        acc.max_ov = _mm512_max_pd(acc.max_ov, delta);
        let s = _mm512_mul_pd(f, inv_r);
        let fx = _mm512_mul_pd(s, dx);
        let fy = _mm512_mul_pd(s, dy);
        let fz = _mm512_mul_pd(s, dz);
        // back to records [Fx, Fy, Fz, 0], two per register: (0, 2) (4, 6) (1, 3) (5, 7)
        let zero = _mm512_setzero_pd();
        let xy_e = _mm512_unpacklo_pd(fx, fy); // (fx0 fy0)(fx2 fy2)(fx4 fy4)(fx6 fy6)
        let xy_o = _mm512_unpackhi_pd(fx, fy);
        let z_e = _mm512_unpacklo_pd(fz, zero); // (fz0 0)(fz2 0)(fz4 0)(fz6 0)
        let z_o = _mm512_unpackhi_pd(fz, zero);
        let lo = _mm512_set_epi64(11, 10, 3, 2, 9, 8, 1, 0);
        let hi = _mm512_set_epi64(15, 14, 7, 6, 13, 12, 5, 4);
        let r02 = _mm512_permutex2var_pd(xy_e, lo, z_e);
        let r46 = _mm512_permutex2var_pd(xy_e, hi, z_e);
        let r13 = _mm512_permutex2var_pd(xy_o, lo, z_o);
        let r57 = _mm512_permutex2var_pd(xy_o, hi, z_o);
        let per = [
            _mm512_castpd512_pd256(r02),
            _mm512_castpd512_pd256(r13),
            _mm512_extractf64x4_pd::<1>(r02),
            _mm512_extractf64x4_pd::<1>(r13),
            _mm512_castpd512_pd256(r46),
            _mm512_castpd512_pd256(r57),
            _mm512_extractf64x4_pd::<1>(r46),
            _mm512_extractf64x4_pd::<1>(r57),
        ];
        Block { per, jdx, idx }
    }
}

/// Adds the block's forces to its partners in pair order: `i` (always in the chunk) in
/// [`Acc`], `j` (or its ghost) in its record. `f0` points at record 0.
#[inline(always)]
unsafe fn scatter(blk: &Block, acc: &mut Acc, f0: *mut Rec4) {
    unsafe {
        let Block { per, jdx, idx } = blk;
        for t in 0..8 {
            sum_i(acc, idx[t] as usize, per[t], f0);
            let dj = f0.add(jdx[t] as usize);
            _mm256_store_pd(dj as *mut f64, _mm256_sub_pd(ld(dj), per[t]));
        }
    }
}

/// Adds a pair's force `f` to particle `i`: in a register while the pairs stay with the
/// same particle (no chain of loads and stores through its record), into the record of the
/// previous particle when they move on. `f0` points at record 0.
#[inline(always)]
unsafe fn sum_i(acc: &mut Acc, i: usize, f: __m256d, f0: *mut Rec4) {
    unsafe {
        if i == acc.cur {
            acc.fi = _mm256_add_pd(acc.fi, f);
        } else {
            flush_i(acc, f0);
            acc.cur = i;
            acc.fi = f;
        }
    }
}

/// Adds the running sum of [`Acc::cur`] to its record.
#[inline(always)]
unsafe fn flush_i(acc: &Acc, f0: *mut Rec4) {
    unsafe {
        let d = f0.wrapping_add(acc.cur);
        _mm256_store_pd(d as *mut f64, _mm256_add_pd(ld(d), acc.fi));
    }
}

/// The pairs of slots `a..b`, their forces into the records from `force` on: the slots'
/// and, for partners beyond `b`, the ghosts `far` (in pair order).
#[target_feature(enable = "avx2,avx512f,avx512vl")]
pub(super) unsafe fn chunk<L: SimdLaw>(
    ctx: &Ctx<'_>,
    a: usize,
    b: usize,
    force: *mut Rec4,
    far: &[u32],
) -> (f64, f64) {
    unsafe {
        let start = &ctx.list.start;
        let len = ctx.list.j.len().min(ctx.pair_i.len());
        let len = match ctx.list.stiffness_source() {
            StiffnessSource::PerPair(ks) => len.min(ks.len()),
            _ => len,
        };
        // ranges: the plan checked every j < n, i(q) of the pairs of slots a..b in a..b, and
        // made the ghosts of `far` records after the slots'
        let n = ctx.slots;
        assert!(b < start.len() && b <= n && ctx.pos.len() >= n && ctx.checked);
        debug_assert!(
            far.iter()
                .all(|&g| (g as usize) < ctx.pos.len() && g as usize >= n)
        );
        let (q0, q1) = (start[a] as usize, start[b] as usize);
        assert!(q0 <= q1 && q1 <= len);
        let mut acc = Acc {
            cur: a,
            fi: _mm256_setzero_pd(),
            energy: _mm512_setzero_pd(),
            max_ov: _mm512_setzero_pd(),
            l: [0, 1, 2].map(|c| _mm512_set1_pd(ctx.l[c])),
            il: [0, 1, 2].map(|c| _mm512_set1_pd(ctx.il[c])),
            far: far.as_ptr(),
            far_len: far.len(),
            far_at: 0,
            end: b,
        };
        let mut q = q0;
        // two blocks' forces before their updates: two independent chains of arithmetic in
        // flight, and a mispredicted "same i" branch of the updates does not discard them
        let (pair_i, wb) = (ctx.pair_i, ctx.wrap_before);
        assert!(wb.len() == n + 1);
        while q + 16 <= q1 {
            // the minimum image only where a particle of the 16 pairs has a pair across a
            // periodic boundary (elsewhere it is d itself, exactly)
            let (lo, hi) = (pair_i[q] as usize, pair_i[q + 15] as usize);
            let (x, y) = if wb[hi + 1] != wb[lo] {
                (
                    forces::<L, true>(ctx, q, 0xff, &mut acc, a),
                    forces::<L, true>(ctx, q + 8, 0xff, &mut acc, a),
                )
            } else {
                (
                    forces::<L, false>(ctx, q, 0xff, &mut acc, a),
                    forces::<L, false>(ctx, q + 8, 0xff, &mut acc, a),
                )
            };
            scatter(&x, &mut acc, force);
            scatter(&y, &mut acc, force);
            q += 16;
        }
        while q < q1 {
            let valid = if q + 8 <= q1 {
                0xff
            } else {
                ((1u32 << (q1 - q)) - 1) as __mmask8
            };
            let x = forces::<L, true>(ctx, q, valid, &mut acc, a);
            scatter(&x, &mut acc, force);
            q += 8;
        }
        flush_i(&acc, force);
        assert_eq!(acc.far_at, far.len(), "the plan's ghosts differ from the pairs");
        let mut e = [0.0; 8];
        let mut m = [0.0; 8];
        _mm512_storeu_pd(e.as_mut_ptr(), acc.energy);
        _mm512_storeu_pd(m.as_mut_ptr(), acc.max_ov);
        (
            ((e[0] + e[1]) + (e[2] + e[3])) + ((e[4] + e[5]) + (e[6] + e[7])),
            m.iter().copied().fold(0.0, f64::max),
        )
    }
}
