//! A uniform cell grid for neighbour search (cell edge ≥ the largest cutoff), built by a
//! counting sort. Periodic axes wrap; the grid of open axes spans the particles' bounding box.
use crate::{Particles, SimBox};

#[derive(Debug, Clone, Default)]
pub(super) struct CellGrid<const D: usize> {
    lo: Vec<f64>,
    inv_size: Vec<f64>,
    dims: Vec<usize>,
    periodic: Vec<bool>,
    cell_start: Vec<u32>,
    cell_items: Vec<u32>,
    cell_of: Vec<u32>,
}

impl<const D: usize> CellGrid<D> {
    pub(super) fn bin(&mut self, p: &Particles<D>, bx: &SimBox<D>, cutoff: f64) {
        let n = p.len();
        self.lo.clear();
        self.inv_size.clear();
        self.dims.clear();
        self.periodic.clear();
        let mut lens = [0.0; D];
        for c in 0..D {
            let (lo, hi) = if bx.periodic[c] {
                (bx.lo[c], bx.hi[c])
            } else {
                let lo = p.pos[c].iter().copied().fold(f64::INFINITY, f64::min);
                let hi = p.pos[c].iter().copied().fold(f64::NEG_INFINITY, f64::max);
                if lo.is_finite() { (lo, hi) } else { (0.0, 0.0) }
            };
            self.lo.push(lo);
            lens[c] = (hi - lo).max(0.0);
            self.periodic.push(bx.periodic[c]);
        }
        // Cell edge at least the cutoff; grow it if the grid would have far more cells than
        // particles (a sparse open system), so memory stays O(n).
        let mut size = cutoff.max(f64::MIN_POSITIVE);
        loop {
            let total: f64 = lens.iter().map(|l| (l / size).floor().max(1.0)).product();
            if total <= (4 * n + 64) as f64 {
                break;
            }
            size *= 1.5;
        }
        for (c, len) in lens.iter().enumerate() {
            let m = ((len / size).floor() as usize).max(1);
            self.dims.push(m);
            // periodic axes: cells tile the box exactly; open axes: cover [lo, lo + m·size]
            let edge = if bx.periodic[c] {
                len / m as f64
            } else {
                size.max(len / m as f64)
            };
            self.inv_size.push(1.0 / edge);
        }
        let ncell: usize = self.dims.iter().product();
        self.cell_of.clear();
        self.cell_of.reserve(n);
        let mut counts = vec![0u32; ncell + 1];
        for i in 0..n {
            let mut idx = 0usize;
            for c in 0..D {
                let x = if bx.periodic[c] {
                    bx.wrap(c, p.pos[c][i])
                } else {
                    p.pos[c][i]
                };
                let k =
                    (((x - self.lo[c]) * self.inv_size[c]).floor().max(0.0) as usize).min(self.dims[c] - 1);
                idx = idx * self.dims[c] + k;
            }
            self.cell_of.push(idx as u32);
            counts[idx + 1] += 1;
        }
        for k in 0..ncell {
            counts[k + 1] += counts[k];
        }
        self.cell_start = counts.clone();
        self.cell_items.clear();
        self.cell_items.resize(n, 0);
        let mut fill = counts;
        for i in 0..n {
            let cidx = self.cell_of[i] as usize;
            self.cell_items[fill[cidx] as usize] = i as u32;
            fill[cidx] += 1;
        }
    }

    /// Bytes held (capacities).
    pub(super) fn bytes(&self) -> usize {
        (self.cell_start.capacity() + self.cell_items.capacity() + self.cell_of.capacity()) * 4
            + (self.lo.capacity() + self.inv_size.capacity() + self.dims.capacity()) * 8
            + self.periodic.capacity()
    }

    /// Calls `f(j)` for every particle in the cells around position `x` (each cell once).
    pub(super) fn for_each_near(&self, x: &[f64; D], mut f: impl FnMut(u32)) {
        let mut base = [0isize; D];
        for c in 0..D {
            let xc = x[c];
            let k = ((xc - self.lo[c]) * self.inv_size[c]).floor();
            let k = if self.periodic[c] {
                (k as isize).rem_euclid(self.dims[c] as isize)
            } else {
                (k.max(0.0) as isize).min(self.dims[c] as isize - 1)
            };
            base[c] = k;
        }
        let mut seen = [usize::MAX; 27];
        let mut nseen = 0;
        let combos = 3usize.pow(D as u32);
        'stencil: for s in 0..combos {
            let mut rem = s;
            let mut idx = 0usize;
            for c in 0..D {
                let off = (rem % 3) as isize - 1;
                rem /= 3;
                let mut k = base[c] + off;
                let m = self.dims[c] as isize;
                if self.periodic[c] {
                    k = k.rem_euclid(m);
                } else if k < 0 || k >= m {
                    continue 'stencil;
                }
                idx = idx * self.dims[c] + k as usize;
            }
            if seen[..nseen].contains(&idx) {
                continue;
            }
            seen[nseen] = idx;
            nseen += 1;
            let (a, b) = (self.cell_start[idx] as usize, self.cell_start[idx + 1] as usize);
            for &j in &self.cell_items[a..b] {
                f(j);
            }
        }
    }
}
