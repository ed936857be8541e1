//! Time integrators.
use serde::{Deserialize, Serialize};

/// How positions and velocities are advanced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Integrator {
    /// Velocity Verlet (thesis eqs. 2.10–2.11): second order, symplectic.
    VelocityVerlet,
    /// Forward Euler (thesis eqs. 2.3–2.4): r ← r + Δt v, v ← v + Δt F/m, both from the old
    /// state. First order; kept for comparison with the thesis.
    Euler,
}

impl Integrator {
    /// The scenario name (`velocity-verlet`, `euler`).
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::VelocityVerlet => "velocity-verlet",
            Integrator::Euler => "euler",
        }
    }
}

/// The loops of the integrators over one component, on plain slices, four lanes at a time
/// (`wide::f64x4`); the remainder is scalar. Reductions keep four partial results, summed in
/// a fixed order, so results do not depend on anything but the data.
pub mod kernels {
    use crate::team::{Disjoint, Team};
    use wide::f64x4;

    #[inline(always)]
    fn ld(s: &[f64], i: usize) -> f64x4 {
        let a: [f64; 4] = s[i..i + 4].try_into().expect("four lanes");
        f64x4::from(a)
    }

    #[inline(always)]
    fn st(s: &mut [f64], i: usize, v: f64x4) {
        s[i..i + 4].copy_from_slice(&v.to_array());
    }

    /// Velocity Verlet's first half: v += h(f/m + g), x += dt·v. Returns max |v|.
    pub fn kick_drift(
        x: &mut [f64],
        v: &mut [f64],
        f: &[f64],
        inv_m: &[f64],
        h: f64,
        dt: f64,
        g: f64,
    ) -> f64 {
        let n = x.len().min(v.len()).min(f.len()).min(inv_m.len());
        let (hv, dtv, gv) = (f64x4::splat(h), f64x4::splat(dt), f64x4::splat(g));
        let mut vmax4 = f64x4::ZERO;
        let n4 = n / 4 * 4;
        for i in (0..n4).step_by(4) {
            let vi = ld(v, i) + hv * (ld(f, i) * ld(inv_m, i) + gv);
            st(v, i, vi);
            st(x, i, ld(x, i) + dtv * vi);
            vmax4 = vmax4.max(vi.abs());
        }
        let mut vmax = vmax4.to_array().into_iter().fold(0.0, f64::max);
        for i in n4..n {
            v[i] += h * (f[i] * inv_m[i] + g);
            x[i] += dt * v[i];
            vmax = vmax.max(v[i].abs());
        }
        vmax
    }

    /// Particles per block of [`kick_drift_blocks`] and [`kick_energy_blocks`] (at least; at
    /// most [`MAX_BLOCKS`] blocks; blocks are multiples of [`GROUP`]).
    pub const BLOCK: usize = 8192;
    /// Most blocks of one loop (their results sit on the stack).
    pub const MAX_BLOCKS: usize = 256;

    /// Block size and count for `n` particles: a multiple of [`GROUP`], depending only on `n`.
    pub fn blocking(n: usize) -> (usize, usize) {
        let size = BLOCK.max(n.div_ceil(MAX_BLOCKS)).next_multiple_of(GROUP);
        (size, n.div_ceil(size))
    }

    /// [`kick_drift`] on every component, in blocks of particles on the team's threads. The
    /// same numbers as [`kick_drift`] per component on any team (every element is updated
    /// alone; maxima do not depend on the order). Returns max |v| per component.
    #[allow(clippy::too_many_arguments)]
    pub fn kick_drift_blocks<const D: usize>(
        team: &Team,
        x: [&mut [f64]; D],
        v: [&mut [f64]; D],
        f: [&[f64]; D],
        inv_m: &[f64],
        h: f64,
        dt: f64,
        g: [f64; D],
    ) -> [f64; D] {
        let n = (0..D).fold(inv_m.len(), |n, c| {
            n.min(x[c].len()).min(v[c].len()).min(f[c].len())
        });
        let (size, blocks) = blocking(n);
        if blocks <= 1 {
            // one block: no per-block results to keep
            let mut out = [0.0; D];
            for (c, (x, v)) in x.into_iter().zip(v).enumerate() {
                out[c] = kick_drift(&mut x[..n], &mut v[..n], &f[c][..n], &inv_m[..n], h, dt, g[c]);
            }
            return out;
        }
        let xs = x.map(Disjoint::new);
        let vs = v.map(Disjoint::new);
        let mut out = [[0.0; D]; MAX_BLOCKS];
        let o = Disjoint::new(&mut out);
        team.for_each(blocks, |k| {
            let (a, b) = (k * size, ((k + 1) * size).min(n));
            // SAFETY: block k touches only elements a..b of each array and its own result
            let r = unsafe { &mut o.range(k, k + 1)[0] };
            for c in 0..D {
                let (x, v) = unsafe { (xs[c].range(a, b), vs[c].range(a, b)) };
                r[c] = kick_drift(x, v, &f[c][a..b], &inv_m[a..b], h, dt, g[c]);
            }
        });
        std::array::from_fn(|c| out[..blocks].iter().fold(0.0, |m: f64, r| m.max(r[c])))
    }

    /// Particles per partial sum of [`kick_energy_blocks`] (a divisor of [`BLOCK`]).
    pub const GROUP: usize = 256;

    /// [`kick_energy`] on every component, in blocks of particles on the team's threads. The
    /// energy is summed per [`GROUP`] of particles into `groups` (resized to the number of
    /// groups), then over the groups in order: the same number on any team, and from any
    /// other loop that fills the same groups.
    /// Returns Σ m v² per component.
    #[allow(clippy::too_many_arguments)]
    pub fn kick_energy_blocks<const D: usize>(
        team: &Team,
        v: [&mut [f64]; D],
        f: [&[f64]; D],
        inv_m: &[f64],
        m: &[f64],
        h: f64,
        g: [f64; D],
        groups: &mut Vec<[f64; D]>,
    ) -> [f64; D] {
        let n = (0..D).fold(inv_m.len().min(m.len()), |n, c| n.min(v[c].len()).min(f[c].len()));
        let (size, blocks) = blocking(n);
        groups.resize(n.div_ceil(GROUP), [0.0; D]);
        if blocks <= 1 {
            let v = v.map(|s| &mut s[..n]);
            kick_energy_groups(v, f.map(|s| &s[..n]), &inv_m[..n], &m[..n], h, g, groups);
            return sum_groups(groups);
        }
        let vs = v.map(Disjoint::new);
        let gs = Disjoint::new(groups);
        team.for_each(blocks, |k| {
            let (a, b) = (k * size, ((k + 1) * size).min(n));
            // SAFETY: block k touches only elements a..b of each velocity and its own groups
            // (blocks are multiples of GROUP)
            let v: [&mut [f64]; D] = std::array::from_fn(|c| unsafe { vs[c].range(a, b) });
            let out = unsafe { gs.range(a / GROUP, b.div_ceil(GROUP)) };
            kick_energy_groups(v, f.map(|s| &s[a..b]), &inv_m[a..b], &m[a..b], h, g, out);
        });
        sum_groups(groups)
    }

    /// [`kick_energy`] per [`GROUP`] of the slices (which start at a group boundary), each
    /// group's Σ m v² per component into `out`.
    pub fn kick_energy_groups<const D: usize>(
        v: [&mut [f64]; D],
        f: [&[f64]; D],
        inv_m: &[f64],
        m: &[f64],
        h: f64,
        g: [f64; D],
        out: &mut [[f64; D]],
    ) {
        for (c, v) in v.into_iter().enumerate() {
            let n = v.len();
            for (k, vg) in v.chunks_mut(GROUP).enumerate() {
                let (a, b) = (k * GROUP, ((k + 1) * GROUP).min(n));
                out[k][c] = kick_energy(vg, &f[c][a..b], &inv_m[a..b], &m[a..b], h, g[c]);
            }
        }
    }

    /// Σ of the groups' sums in order, per component.
    pub fn sum_groups<const D: usize>(groups: &[[f64; D]]) -> [f64; D] {
        std::array::from_fn(|c| groups.iter().fold(0.0, |e, r| e + r[c]))
    }

    /// Forward Euler: x += dt·v, then v += dt(f/m + g). Returns max |v| before the kick.
    pub fn euler(x: &mut [f64], v: &mut [f64], f: &[f64], inv_m: &[f64], dt: f64, g: f64) -> f64 {
        let n = x.len().min(v.len()).min(f.len()).min(inv_m.len());
        let mut vmax: f64 = 0.0;
        for i in 0..n {
            x[i] += dt * v[i];
            vmax = vmax.max(v[i].abs());
            v[i] += dt * (f[i] * inv_m[i] + g);
        }
        vmax
    }

    /// Velocity Verlet's second half, v += h(f/m + g) (h = 0: no kick), returning Σ m v².
    pub fn kick_energy(v: &mut [f64], f: &[f64], inv_m: &[f64], m: &[f64], h: f64, g: f64) -> f64 {
        let n = v.len().min(f.len()).min(inv_m.len()).min(m.len());
        let (hv, gv) = (f64x4::splat(h), f64x4::splat(g));
        let mut e4 = f64x4::ZERO;
        let n4 = n / 4 * 4;
        for i in (0..n4).step_by(4) {
            let vi = ld(v, i) + hv * (ld(f, i) * ld(inv_m, i) + gv);
            st(v, i, vi);
            e4 += ld(m, i) * vi * vi;
        }
        let mut e = e4.reduce_add();
        for i in n4..n {
            v[i] += h * (f[i] * inv_m[i] + g);
            e += m[i] * v[i] * v[i];
        }
        e
    }
}

#[cfg(test)]
mod tests {
    use super::kernels::*;
    use crate::team::Team;

    fn arrays(n: usize) -> [Vec<f64>; 5] {
        let s = |k: usize| {
            (0..n)
                .map(|i| ((i * 7919 + k * 104729) % 1000) as f64 * 1e-3 - 0.4)
                .collect()
        };
        let m: Vec<f64> = (0..n).map(|i| 1.0 + (i % 13) as f64 * 0.1).collect();
        let inv_m = m.iter().map(|m| 1.0 / m).collect();
        [s(0), s(1), s(2), m, inv_m]
    }

    #[test]
    fn blocked_integration_is_the_same_on_any_number_of_threads() {
        let n = 3 * BLOCK + 5;
        let [x, v, f, m, inv_m] = arrays(n);
        // kick-drift: the same numbers as the plain loop on any team
        let (mut x0, mut v0) = (x.clone(), v.clone());
        let vmax0 = kick_drift(&mut x0, &mut v0, &f, &inv_m, 0.5e-3, 1e-3, -9.81);
        let mut energies = Vec::new();
        for threads in [1, 2, 3] {
            let team = Team::new(threads);
            let (mut x1, mut v1) = (x.clone(), v.clone());
            let [vmax1] = kick_drift_blocks(&team, [&mut x1], [&mut v1], [&f], &inv_m, 0.5e-3, 1e-3, [-9.81]);
            assert_eq!((vmax1, &x1, &v1), (vmax0, &x0, &v0), "{threads} threads");
            // kick-energy: bitwise the same on any team, and the plain loop's to round-off
            let mut vb = v.clone();
            let mut groups = Vec::new();
            let [eb] = kick_energy_blocks(&team, [&mut vb], [&f], &inv_m, &m, 0.5e-3, [1.0], &mut groups);
            assert_eq!(groups.len(), n.div_ceil(GROUP));
            energies.push((eb.to_bits(), vb));
        }
        assert!(energies.windows(2).all(|w| w[0] == w[1]));
        let mut vc = v.clone();
        let ec = kick_energy(&mut vc, &f, &inv_m, &m, 0.5e-3, 1.0);
        let (eb, vb) = &energies[0];
        assert_eq!(&vc, vb);
        let eb = f64::from_bits(*eb);
        assert!((ec - eb).abs() <= 1e-12 * ec, "{ec} vs {eb}");
    }

    #[test]
    fn blocks_depend_only_on_the_number_of_particles() {
        for n in [0, 1, 5, BLOCK, BLOCK + 1, 100 * BLOCK, 10_000_000] {
            let (size, count) = blocking(n);
            assert!(size % GROUP == 0 && size >= BLOCK && count <= MAX_BLOCKS);
            assert!(count * size >= n && (count == 0 || (count - 1) * size < n), "{n}");
        }
    }
}
