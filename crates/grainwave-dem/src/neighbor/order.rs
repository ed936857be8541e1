//! Space-filling-curve order: particles stored along a Hilbert curve are near each other in
//! memory when they are near in space, so the pair loop finds its partners in cache.
use crate::{Particles, SimBox};

/// Bits per axis of the quantised coordinates (2^16 cells per axis: far finer than any
/// particle spacing the engine can hold in memory).
const BITS: u32 = 16;

/// The Hilbert index of a point with `D` integer coordinates of `bits` bits each
/// (J. Skilling, "Programming the Hilbert curve", AIP Conf. Proc. 707, 381 (2004)):
/// consecutive indices are cells that share a face.
pub fn hilbert_index<const D: usize>(mut x: [u32; D], bits: u32) -> u64 {
    if D == 0 || bits == 0 {
        return 0;
    }
    let m = 1u32 << (bits - 1);
    // inverse undo
    let mut q = m;
    while q > 1 {
        let p = q - 1;
        for i in 0..D {
            if x[i] & q != 0 {
                x[0] ^= p;
            } else {
                let t = (x[0] ^ x[i]) & p;
                x[0] ^= t;
                x[i] ^= t;
            }
        }
        q >>= 1;
    }
    // Gray encode
    for i in 1..D {
        x[i] ^= x[i - 1];
    }
    let mut t = 0;
    let mut q = m;
    while q > 1 {
        if x[D - 1] & q != 0 {
            t ^= q - 1;
        }
        q >>= 1;
    }
    for xi in x.iter_mut() {
        *xi ^= t;
    }
    // interleave the transposed bits, most significant first
    let mut h = 0u64;
    for b in (0..bits).rev() {
        for xi in &x {
            h = (h << 1) | ((xi >> b) & 1) as u64;
        }
    }
    h
}

/// The permutation that sorts the particles along a Hilbert curve through the box (periodic
/// axes) or the particles' bounding box (open axes): `perm[k]` is the slot that goes to `k`.
/// Ties keep their current order, so the result depends only on the positions.
pub fn hilbert_order<const D: usize>(p: &Particles<D>, bx: &SimBox<D>) -> Vec<u32> {
    let n = p.len();
    let mut lo = [0.0; D];
    let mut scale = [0.0; D];
    let cells = (1u64 << BITS) as f64;
    for c in 0..D {
        let (a, b) = if bx.periodic[c] {
            (bx.lo[c], bx.hi[c])
        } else {
            let a = p.pos[c].iter().copied().fold(f64::INFINITY, f64::min);
            let b = p.pos[c].iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (a, b)
        };
        lo[c] = a;
        scale[c] = if b > a { cells / (b - a) } else { 0.0 };
    }
    let max = (1u32 << BITS) - 1;
    let mut keyed: Vec<(u64, u32)> = (0..n)
        .map(|i| {
            let q: [u32; D] = std::array::from_fn(|c| {
                let x = if bx.periodic[c] {
                    bx.wrap(c, p.pos[c][i])
                } else {
                    p.pos[c][i]
                };
                let v = ((x - lo[c]) * scale[c]).floor();
                if v.is_finite() {
                    (v.max(0.0) as u32).min(max)
                } else {
                    0
                }
            });
            (hilbert_index(q, BITS), i as u32)
        })
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_adjacent<const D: usize>(bits: u32) {
        let side = 1u32 << bits;
        let total = (side as usize).pow(D as u32);
        let mut at: Vec<Option<[u32; D]>> = vec![None; total];
        let mut idx = [0u32; D];
        for _ in 0..total {
            let h = hilbert_index(idx, bits) as usize;
            assert!(at[h].is_none(), "index {h} taken twice");
            at[h] = Some(idx);
            // next grid point
            for c in 0..D {
                idx[c] += 1;
                if idx[c] < side {
                    break;
                }
                idx[c] = 0;
            }
        }
        for w in at.windows(2) {
            let (a, b) = (w[0].unwrap(), w[1].unwrap());
            let steps: u32 = (0..D).map(|c| a[c].abs_diff(b[c])).sum();
            assert_eq!(steps, 1, "{a:?} → {b:?} is not a unit step");
        }
    }

    #[test]
    fn hilbert_curve_visits_every_cell_once_in_unit_steps() {
        check_adjacent::<2>(4);
        check_adjacent::<3>(3);
    }

    #[test]
    fn order_is_a_permutation_that_keeps_neighbours_close() {
        let mut p = Particles::<3>::new();
        // a 16³ lattice stored in a scrambled order
        let mut slots: Vec<[f64; 3]> = Vec::new();
        for i in 0..16 {
            for j in 0..16 {
                for k in 0..16 {
                    slots.push([i as f64, j as f64, k as f64]);
                }
            }
        }
        let n = slots.len();
        for s in 0..n {
            let x = slots[(s * 2654435761) % n];
            p.push(x, [0.0; 3], 0.5, 1.0, 0);
        }
        let bx = SimBox::new([-0.5; 3], [15.5; 3], [true; 3]).unwrap();
        let perm = hilbert_order(&p, &bx);
        let mut seen = vec![false; n];
        for &k in &perm {
            assert!(!seen[k as usize]);
            seen[k as usize] = true;
        }
        // consecutive slots along the curve are lattice neighbours
        let mut far = 0;
        for w in perm.windows(2) {
            let (a, b) = (p.position(w[0] as usize), p.position(w[1] as usize));
            let d: f64 = (0..3).map(|c| (a[c] - b[c]).abs()).sum();
            if d > 1.0 + 1e-12 {
                far += 1;
            }
        }
        assert_eq!(far, 0, "{far} jumps along the curve");
    }
}
