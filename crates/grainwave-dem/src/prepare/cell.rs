//! The cell of a packing: the region its volume, packing fraction and stress refer to.
//!
//! Per axis and side: a periodic axis spans the box; otherwise the innermost axis-aligned
//! wall on that side bounds it; without one, the particles' extent (min x − R, max x + R)
//! does (a free surface). In 2-D the cell also has a thickness t, the largest cylinder
//! length or sphere diameter, so stresses come out in Pa like in 3-D (σ₃ = σ₂/t).
use crate::{Shape, System};

/// What bounds one side of the cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    /// a periodic boundary
    Periodic,
    /// wall number `w`
    Wall(usize),
    /// the particles' extent (no wall)
    Particles,
}

/// The cell: bounds per axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell<const D: usize> {
    /// lower bound per axis [m]
    pub lo: [f64; D],
    /// upper bound per axis [m]
    pub hi: [f64; D],
    /// what sets `lo` and `hi` per axis
    pub bounds: [[Bound; 2]; D],
    /// layer thickness in 2-D [m] (1 in 3-D, where it is not used)
    pub thickness_m: f64,
}

impl<const D: usize> Cell<D> {
    /// The cell of a system now.
    pub fn of(sys: &System<D>) -> Self {
        let p = &sys.particles;
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        let mut bounds = [[Bound::Particles; 2]; D];
        for c in 0..D {
            if sys.simbox.periodic[c] {
                lo[c] = sys.simbox.lo[c];
                hi[c] = sys.simbox.hi[c];
                bounds[c] = [Bound::Periodic; 2];
                continue;
            }
            let mut wl: Option<(usize, f64)> = None;
            let mut wh: Option<(usize, f64)> = None;
            for (w, wall) in sys.walls.iter().enumerate() {
                let n = wall.normal[c];
                if n.abs() < 1.0 - 1e-9 {
                    continue;
                }
                let x = wall.point[c];
                if n < 0.0 && wl.is_none_or(|(_, y)| x > y) {
                    wl = Some((w, x));
                }
                if n > 0.0 && wh.is_none_or(|(_, y)| x < y) {
                    wh = Some((w, x));
                }
            }
            let (mut pl, mut ph) = (f64::INFINITY, f64::NEG_INFINITY);
            for i in 0..p.len() {
                pl = pl.min(p.pos[c][i] - p.radius[i]);
                ph = ph.max(p.pos[c][i] + p.radius[i]);
            }
            match wl {
                Some((w, x)) => {
                    lo[c] = x;
                    bounds[c][0] = Bound::Wall(w);
                }
                None => lo[c] = pl,
            }
            match wh {
                Some((w, x)) => {
                    hi[c] = x;
                    bounds[c][1] = Bound::Wall(w);
                }
                None => hi[c] = ph,
            }
        }
        let mut t: f64 = 0.0;
        for i in 0..p.len() {
            t = t.max(match sys.species[p.species[i] as usize].shape {
                Shape::Cylinder { length_m } => length_m,
                Shape::Sphere => 2.0 * p.radius[i],
            });
        }
        Cell {
            lo,
            hi,
            bounds,
            thickness_m: if D == 2 && t > 0.0 { t } else { 1.0 },
        }
    }

    /// Edge lengths [m].
    pub fn lengths(&self) -> [f64; D] {
        std::array::from_fn(|c| (self.hi[c] - self.lo[c]).max(0.0))
    }

    /// Area (2-D) or volume (3-D) [m^D].
    pub fn measure(&self) -> f64 {
        self.lengths().iter().product()
    }

    /// Volume in m³ (2-D: area × thickness).
    pub fn volume_m3(&self) -> f64 {
        if D == 2 {
            self.measure() * self.thickness_m
        } else {
            self.measure()
        }
    }

    /// True when axis `c` is periodic or has walls on both sides (it can be compressed).
    pub fn is_closed(&self, c: usize) -> bool {
        self.bounds[c]
            .iter()
            .all(|b| matches!(b, Bound::Periodic | Bound::Wall(_)))
    }

    /// The area of the cell face normal to axis `c` [m²] (2-D: edge length × thickness).
    pub fn face_area_m2(&self, c: usize) -> f64 {
        let l = self.lengths();
        let a: f64 = (0..D).filter(|&k| k != c).map(|k| l[k]).product();
        if D == 2 { a * self.thickness_m } else { a }
    }
}
