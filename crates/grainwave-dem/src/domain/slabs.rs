//! Cutting the box into slabs along one axis, one per rank, and who needs which particle.

/// The slabs of a decomposed run: rank r owns the particles whose coordinate along `axis`
/// lies in `bounds[r]..bounds[r + 1]` (the first and last slab reach past the box's ends
/// on an open axis).
#[derive(Debug, Clone, PartialEq)]
pub struct Slabs {
    /// the axis cut (0 = x)
    pub axis: usize,
    /// size + 1 boundaries, ascending [m]
    pub bounds: Vec<f64>,
    /// the box's extent along the axis [m]
    pub lo: f64,
    /// upper end of the box along the axis [m]
    pub hi: f64,
    /// whether the axis is periodic
    pub periodic: bool,
    /// the halo: particles this close to a slab are ghosts there [m]
    pub halo: f64,
}

/// Histogram bins per slab for the quantile cut.
const BINS_PER_SLAB: usize = 256;

impl Slabs {
    /// Slabs of `ranks` equal widths over `lo..hi`.
    ///
    /// # Errors
    /// When a slab would be thinner than the halo: the message names the number of ranks the
    /// axis allows and the smallest slab.
    pub fn equal(
        axis: usize,
        lo: f64,
        hi: f64,
        periodic: bool,
        halo: f64,
        ranks: usize,
    ) -> Result<Self, String> {
        let len = hi - lo;
        let most = (len / halo).floor().max(1.0) as usize;
        if !(len.is_finite() && len > 0.0) {
            return Err(format!(
                "the box is not finite along axis {axis} ({lo}..{hi} m): give the box a size, or walls and a `box` section, to split it over ranks"
            ));
        }
        if ranks > most {
            return Err(format!(
                "{ranks} ranks cannot split the box: along its longest axis ({axis}, {len:.4e} m) each rank's slab must be at least \
                 the halo 2·largest radius + skin = {halo:.4e} m thick, which allows at most {most} rank(s); run with fewer ranks"
            ));
        }
        let bounds = (0..=ranks).map(|r| lo + len * r as f64 / ranks as f64).collect();
        Ok(Slabs {
            axis,
            bounds,
            lo,
            hi,
            periodic,
            halo,
        })
    }

    /// Moves the boundaries to the quantiles of the coordinates whose histogram over
    /// `lo..hi` is `counts` (summed over the ranks), so that each slab holds about as many
    /// particles; a boundary never comes closer than a halo to its neighbours (then the
    /// equal slabs stay).
    pub fn balance(&mut self, counts: &[f64]) {
        let ranks = self.bounds.len() - 1;
        let total: f64 = counts.iter().sum();
        if ranks < 2 || total == 0.0 {
            return;
        }
        let width = (self.hi - self.lo) / counts.len() as f64;
        let mut bounds = vec![self.lo; ranks + 1];
        bounds[ranks] = self.hi;
        let mut acc = 0.0;
        let mut r = 1;
        for (b, &c) in counts.iter().enumerate() {
            while r < ranks && acc + c >= total * r as f64 / ranks as f64 {
                let need = total * r as f64 / ranks as f64 - acc;
                let frac = if c > 0.0 { (need / c).clamp(0.0, 1.0) } else { 0.0 };
                bounds[r] = self.lo + width * (b as f64 + frac);
                r += 1;
            }
            acc += c;
        }
        if bounds.windows(2).all(|w| w[1] - w[0] >= self.halo) {
            self.bounds = bounds;
        }
    }

    /// The histogram bins used by [`Slabs::balance`].
    pub fn bins(&self) -> usize {
        BINS_PER_SLAB * (self.bounds.len() - 1)
    }

    /// The bin of coordinate `x` (wrapped into the box on a periodic axis).
    pub fn bin(&self, x: f64) -> usize {
        let n = self.bins();
        let t = (self.wrap(x) - self.lo) / (self.hi - self.lo) * n as f64;
        (t.max(0.0) as usize).min(n - 1)
    }

    /// `x` wrapped into `lo..hi` on a periodic axis, else `x`.
    pub fn wrap(&self, x: f64) -> f64 {
        if !self.periodic {
            return x;
        }
        let l = self.hi - self.lo;
        let y = x - l * ((x - self.lo) / l).floor();
        if y >= self.hi { y - l } else { y }
    }

    /// The rank that owns a particle at coordinate `x`.
    pub fn owner(&self, x: f64) -> usize {
        let x = self.wrap(x);
        let ranks = self.bounds.len() - 1;
        // the first boundary above x, less one
        let k = self.bounds[1..ranks].partition_point(|&b| b <= x);
        k.min(ranks - 1)
    }

    /// Calls `f(rank, shift)` for each slab (other than `own`'s own, unshifted) whose halo
    /// holds a particle at `x`, with the shift along the axis to add to its coordinate there
    /// (a box length across a periodic end, else 0).
    pub fn ghost_targets(&self, own: usize, x: f64, mut f: impl FnMut(usize, f64)) {
        let l = self.hi - self.lo;
        let shifts: &[f64] = if self.periodic { &[0.0, 1.0, -1.0] } else { &[0.0] };
        let ranks = self.bounds.len() - 1;
        for r in 0..ranks {
            let (a, b) = (self.bounds[r] - self.halo, self.bounds[r + 1] + self.halo);
            // the outer slabs of an open axis reach past the ends
            let a = if r == 0 && !self.periodic {
                f64::NEG_INFINITY
            } else {
                a
            };
            let b = if r + 1 == ranks && !self.periodic {
                f64::INFINITY
            } else {
                b
            };
            for &s in shifts {
                if r == own && s == 0.0 {
                    continue;
                }
                let y = x + s * l;
                if a <= y && y < b {
                    f(r, s * l);
                }
            }
        }
    }

    /// The extent along the axis of rank `r`'s local box: its slab, the halo and a skin of
    /// room to move [m].
    pub fn local_extent(&self, r: usize, skin: f64) -> (f64, f64) {
        let e = self.halo + skin;
        let ranks = self.bounds.len() - 1;
        let a = if r == 0 && !self.periodic {
            self.lo.min(self.bounds[0]) - e
        } else {
            self.bounds[r] - e
        };
        let b = if r + 1 == ranks && !self.periodic {
            self.hi.max(self.bounds[ranks]) + e
        } else {
            self.bounds[r + 1] + e
        };
        (a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn owners_and_ghosts_of_periodic_slabs() {
        let s = Slabs::equal(0, 0.0, 1.0, true, 0.1, 4).unwrap();
        assert_eq!(s.owner(0.0), 0);
        assert_eq!(s.owner(0.26), 1);
        assert_eq!(s.owner(0.99), 3);
        assert_eq!(s.owner(1.01), 0);
        assert_eq!(s.owner(-0.01), 3);
        let mut t = Vec::new();
        s.ghost_targets(0, 0.05, |r, sh| t.push((r, sh)));
        // near x = 0: slab 3's halo across the periodic end, shifted by +1
        assert_eq!(t, vec![(3, 1.0)]);
        t.clear();
        s.ghost_targets(1, 0.3, |r, sh| t.push((r, sh)));
        assert_eq!(t, vec![(0, 0.0)]);
        t.clear();
        s.ghost_targets(1, 0.375, |r, sh| t.push((r, sh)));
        assert!(t.is_empty());
    }

    #[test]
    fn too_many_ranks_are_refused_with_the_most_the_box_allows() {
        let e = Slabs::equal(2, 0.0, 1.0, false, 0.3, 4).unwrap_err();
        assert!(e.contains("at most 3 rank"), "{e}");
        assert!(e.contains("3.0000e-1"), "{e}");
    }

    #[test]
    fn balance_puts_equal_counts_in_each_slab() {
        let mut s = Slabs::equal(0, 0.0, 1.0, false, 0.01, 2).unwrap();
        // all particles in the lower half, uniformly
        let n = s.bins();
        let counts: Vec<f64> = (0..n).map(|b| if b < n / 2 { 1.0 } else { 0.0 }).collect();
        s.balance(&counts);
        assert!((s.bounds[1] - 0.25).abs() < 1e-12, "{:?}", s.bounds);
        // a cut closer than a halo keeps the old bounds
        let mut t = Slabs::equal(0, 0.0, 1.0, false, 0.4, 2).unwrap();
        t.balance(&counts);
        assert_eq!(t.bounds, vec![0.0, 0.5, 1.0]);
    }
}
