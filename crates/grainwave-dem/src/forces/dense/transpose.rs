//! Between the particles' component arrays and the kernel's 32-byte records, four particles
//! per AVX2 transpose (a 4 × 4 block of doubles), the remainder one by one. Copies only: the
//! numbers are moved, never computed.
use super::Rec4;

/// Records `[x, y, z, r]` of `out` from the components `x` (`D` of them; z = 0 in 2-D) and
/// the radii `r`.
pub(super) fn to_records<const D: usize>(x: [&[f64]; D], r: &[f64], out: &mut [Rec4]) {
    let n = out.len();
    assert!(x.iter().all(|s| s.len() >= n) && r.len() >= n);
    let mut o = 0;
    #[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
    // SAFETY: AVX2 enabled at compile time; every access below is at an index < n (checked)
    unsafe {
        use std::arch::x86_64::*;
        let zero = _mm256_setzero_pd();
        while o + 4 <= n {
            let c0 = _mm256_loadu_pd(x[0].as_ptr().add(o));
            let c1 = if D > 1 {
                _mm256_loadu_pd(x[1].as_ptr().add(o))
            } else {
                zero
            };
            let c2 = if D > 2 {
                _mm256_loadu_pd(x[2].as_ptr().add(o))
            } else {
                zero
            };
            let c3 = _mm256_loadu_pd(r.as_ptr().add(o));
            let rows = transpose(c0, c1, c2, c3);
            let dst = out.as_mut_ptr().add(o) as *mut f64;
            for (k, row) in rows.into_iter().enumerate() {
                _mm256_store_pd(dst.add(4 * k), row);
            }
            o += 4;
        }
    }
    for k in o..n {
        let mut q = [0.0; 4];
        for c in 0..D {
            q[c] = x[c][k];
        }
        q[3] = r[k];
        out[k].0 = q;
    }
}

/// The first `D` entries of the records `rec` into the components `out`; the records are
/// zeroed.
pub(super) fn from_records<const D: usize>(rec: &mut [Rec4], out: [&mut [f64]; D]) {
    let n = rec.len();
    assert!(out.iter().all(|s| s.len() >= n));
    let mut o = 0;
    #[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
    // SAFETY: AVX2 enabled at compile time; every access below is at an index < n (checked);
    // the records are 32-byte aligned
    unsafe {
        use std::arch::x86_64::*;
        let zero = _mm256_setzero_pd();
        while o + 4 <= n {
            let src = rec.as_mut_ptr().add(o) as *mut f64;
            let r = [0, 1, 2, 3].map(|k| _mm256_load_pd(src.add(4 * k)));
            let cols = transpose(r[0], r[1], r[2], r[3]);
            for c in 0..D {
                _mm256_storeu_pd(out[c].as_mut_ptr().add(o), cols[c]);
            }
            for k in 0..4 {
                _mm256_store_pd(src.add(4 * k), zero);
            }
            o += 4;
        }
    }
    for k in o..n {
        for c in 0..D {
            out[c][k] = rec[k].0[c];
        }
        rec[k] = Rec4::default();
    }
}

/// The transpose of the 4 × 4 block whose rows are `a`, `b`, `c`, `d`.
#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
#[inline(always)]
unsafe fn transpose(
    a: std::arch::x86_64::__m256d,
    b: std::arch::x86_64::__m256d,
    c: std::arch::x86_64::__m256d,
    d: std::arch::x86_64::__m256d,
) -> [std::arch::x86_64::__m256d; 4] {
    use std::arch::x86_64::*;
    // SAFETY: register shuffles only (AVX2 enabled at compile time)
    unsafe {
        let t0 = _mm256_unpacklo_pd(a, b); // a0 b0 a2 b2
        let t1 = _mm256_unpackhi_pd(a, b); // a1 b1 a3 b3
        let t2 = _mm256_unpacklo_pd(c, d); // c0 d0 c2 d2
        let t3 = _mm256_unpackhi_pd(c, d); // c1 d1 c3 d3
        [
            _mm256_permute2f128_pd::<0x20>(t0, t2),
            _mm256_permute2f128_pd::<0x20>(t1, t3),
            _mm256_permute2f128_pd::<0x31>(t0, t2),
            _mm256_permute2f128_pd::<0x31>(t1, t3),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check<const D: usize>(n: usize) {
        let x: [Vec<f64>; D] = std::array::from_fn(|c| (0..n).map(|i| (i * 10 + c) as f64 + 0.5).collect());
        let r: Vec<f64> = (0..n).map(|i| -(i as f64) - 0.25).collect();
        let mut rec = vec![Rec4([9.0; 4]); n];
        to_records(x.each_ref().map(|v| v.as_slice()), &r, &mut rec);
        for i in 0..n {
            let mut want = [0.0; 4];
            for c in 0..D {
                want[c] = x[c][i];
            }
            want[3] = r[i];
            assert_eq!(rec[i].0, want, "record {i} of {n}");
        }
        let mut out: [Vec<f64>; D] = std::array::from_fn(|_| vec![7.0; n]);
        from_records(&mut rec, out.each_mut().map(|v| v.as_mut_slice()));
        assert_eq!(out, x);
        assert!(rec.iter().all(|q| q.0 == [0.0; 4]));
    }

    #[test]
    fn records_and_arrays_round_trip_in_2d_and_3d() {
        for n in [0, 1, 3, 4, 5, 8, 13] {
            check::<2>(n);
            check::<3>(n);
        }
    }
}
