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

    /// Particles per leaf of [`kick_drift_blocks`] and [`kick_energy_blocks`].
    pub const BLOCK: usize = 16384;

    /// Splits every slice of `s` at `mid`.
    fn split_mut<'a, const D: usize>(
        s: [&'a mut [f64]; D],
        mid: usize,
    ) -> ([&'a mut [f64]; D], [&'a mut [f64]; D]) {
        let mut lo: [Option<&'a mut [f64]>; D] = std::array::from_fn(|_| None);
        let mut hi: [Option<&'a mut [f64]>; D] = std::array::from_fn(|_| None);
        for (c, s) in s.into_iter().enumerate() {
            let (a, b) = s.split_at_mut(mid);
            lo[c] = Some(a);
            hi[c] = Some(b);
        }
        (lo.map(|s| s.expect("split")), hi.map(|s| s.expect("split")))
    }

    /// [`kick_drift`] on every component, over halves of the arrays down to [`BLOCK`]
    /// particles, the halves on two rayon tasks when `parallel` (one parallel region for all
    /// components). The same numbers as [`kick_drift`] per component (every element is updated
    /// alone; the maxima do not depend on the order). Returns max |v| per component.
    #[allow(clippy::too_many_arguments)]
    pub fn kick_drift_blocks<const D: usize>(
        x: [&mut [f64]; D],
        v: [&mut [f64]; D],
        f: [&[f64]; D],
        inv_m: &[f64],
        h: f64,
        dt: f64,
        g: [f64; D],
        parallel: bool,
    ) -> [f64; D] {
        let n = (0..D).fold(inv_m.len(), |n, c| {
            n.min(x[c].len()).min(v[c].len()).min(f[c].len())
        });
        if n <= BLOCK {
            let mut out = [0.0; D];
            for (c, (x, v)) in x.into_iter().zip(v).enumerate() {
                out[c] = kick_drift(&mut x[..n], &mut v[..n], &f[c][..n], &inv_m[..n], h, dt, g[c]);
            }
            return out;
        }
        let mid = n.div_ceil(2 * BLOCK) * BLOCK;
        let (x0, x1) = split_mut(x.map(|s| &mut s[..n]), mid);
        let (v0, v1) = split_mut(v.map(|s| &mut s[..n]), mid);
        let f0 = f.map(|s| &s[..mid]);
        let f1 = f.map(|s| &s[mid..n]);
        let (m0, m1) = inv_m[..n].split_at(mid);
        let (a, b) = if parallel {
            rayon::join(
                || kick_drift_blocks(x0, v0, f0, m0, h, dt, g, true),
                || kick_drift_blocks(x1, v1, f1, m1, h, dt, g, true),
            )
        } else {
            (
                kick_drift_blocks(x0, v0, f0, m0, h, dt, g, false),
                kick_drift_blocks(x1, v1, f1, m1, h, dt, g, false),
            )
        };
        std::array::from_fn(|c| a[c].max(b[c]))
    }

    /// [`kick_energy`] on every component, over halves of the arrays down to [`BLOCK`]
    /// particles, the halves on two rayon tasks when `parallel`; per component the halves'
    /// sums are added in a fixed tree that depends only on the number of particles, so the
    /// result is the same on any number of threads. Returns Σ m v² per component.
    pub fn kick_energy_blocks<const D: usize>(
        v: [&mut [f64]; D],
        f: [&[f64]; D],
        inv_m: &[f64],
        m: &[f64],
        h: f64,
        g: [f64; D],
        parallel: bool,
    ) -> [f64; D] {
        let n = (0..D).fold(inv_m.len().min(m.len()), |n, c| n.min(v[c].len()).min(f[c].len()));
        if n <= BLOCK {
            let mut out = [0.0; D];
            for (c, v) in v.into_iter().enumerate() {
                out[c] = kick_energy(&mut v[..n], &f[c][..n], &inv_m[..n], &m[..n], h, g[c]);
            }
            return out;
        }
        let mid = n.div_ceil(2 * BLOCK) * BLOCK;
        let (v0, v1) = split_mut(v.map(|s| &mut s[..n]), mid);
        let f0 = f.map(|s| &s[..mid]);
        let f1 = f.map(|s| &s[mid..n]);
        let (i0, i1) = inv_m[..n].split_at(mid);
        let (m0, m1) = m[..n].split_at(mid);
        let (a, b) = if parallel {
            rayon::join(
                || kick_energy_blocks(v0, f0, i0, m0, h, g, true),
                || kick_energy_blocks(v1, f1, i1, m1, h, g, true),
            )
        } else {
            (
                kick_energy_blocks(v0, f0, i0, m0, h, g, false),
                kick_energy_blocks(v1, f1, i1, m1, h, g, false),
            )
        };
        std::array::from_fn(|c| a[c] + b[c])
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
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        // kick-drift: the same numbers as the plain loop, serial or parallel
        let (mut x0, mut v0) = (x.clone(), v.clone());
        let vmax0 = kick_drift(&mut x0, &mut v0, &f, &inv_m, 0.5e-3, 1e-3, -9.81);
        for parallel in [false, true] {
            let (mut x1, mut v1) = (x.clone(), v.clone());
            let [vmax1] = pool.install(|| {
                kick_drift_blocks(
                    [&mut x1],
                    [&mut v1],
                    [&f],
                    &inv_m,
                    0.5e-3,
                    1e-3,
                    [-9.81],
                    parallel,
                )
            });
            assert_eq!((vmax1, &x1, &v1), (vmax0, &x0, &v0));
        }
        // kick-energy: serial and parallel agree bitwise, and with the plain loop to round-off
        let mut va = v.clone();
        let [ea] = kick_energy_blocks([&mut va], [&f], &inv_m, &m, 0.5e-3, [1.0], false);
        let mut vb = v.clone();
        let [eb] = pool.install(|| kick_energy_blocks([&mut vb], [&f], &inv_m, &m, 0.5e-3, [1.0], true));
        assert_eq!((ea.to_bits(), &va), (eb.to_bits(), &vb));
        let mut vc = v.clone();
        let ec = kick_energy(&mut vc, &f, &inv_m, &m, 0.5e-3, 1.0);
        assert_eq!(vc, va);
        assert!((ec - ea).abs() <= 1e-12 * ec, "{ec} vs {ea}");
    }
}
