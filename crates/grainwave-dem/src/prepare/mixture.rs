//! Random mixtures: polydisperse or multi-component particles placed without overlap by
//! random sequential insertion (RSA).
//!
//! Components share the packing by **number**, **volume** (the particles' own volume:
//! 4/3πR³ for spheres, πR²L for cylinders) or **covered area** (πR², the area a particle
//! covers in the plane): component k receives the fraction f_k of the chosen measure. The
//! total is a particle count or a packing fraction (area fraction ΣπR²/A in 2-D, volume
//! fraction Σ4/3πR³/V in 3-D). Particles are drawn greedily: the next particle belongs to
//! the component furthest below its share, so the shares are met to within one particle.
//!
//! Placement: largest first, each at uniformly random positions in the region (centres at
//! least R + gap/2 from non-periodic faces; periodic axes wrap) until one does not overlap
//! any particle already there (surfaces at least `gap` apart). A cell grid makes each try
//! O(1). RSA jams near φ ≈ 0.547 (monodisperse disks) and 0.38 (spheres), so denser targets
//! are refused with that advice: insert loose, then compress.
pub use super::radius::RadiusDist;
use super::random::{PrepRng, uniform};
use crate::{DemError, Shape};

/// What the component fractions share.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RatioBasis {
    /// particle numbers
    Number,
    /// particle volumes
    Volume,
    /// covered areas πR²
    Area,
}

impl RatioBasis {
    /// The measure of one particle of shape `s`, radius `r`.
    pub fn measure(&self, s: &Shape, r: f64) -> f64 {
        match self {
            RatioBasis::Number => 1.0,
            RatioBasis::Volume => s.volume(r),
            RatioBasis::Area => std::f64::consts::PI * r * r,
        }
    }

    /// The scenario name.
    pub fn name(&self) -> &'static str {
        match self {
            RatioBasis::Number => "number",
            RatioBasis::Volume => "volume",
            RatioBasis::Area => "area",
        }
    }
}

/// How many particles in total.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Amount {
    /// this many particles
    Count(usize),
    /// until the particles fill this fraction of the region (area in 2-D, volume in 3-D)
    PackingFraction(f64),
}

/// One component of a mixture.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// species index
    pub species: u16,
    /// shape of the species (for its volume)
    pub shape: Shape,
    /// radius distribution
    pub radius: RadiusDist,
    /// share of the chosen measure (normalised over the components)
    pub fraction: f64,
}

/// A mixture to place in the region `lo..hi`.
#[derive(Debug, Clone, PartialEq)]
pub struct MixtureSpec<const D: usize> {
    /// components
    pub components: Vec<Component>,
    /// what the fractions share
    pub basis: RatioBasis,
    /// total amount
    pub amount: Amount,
    /// region lower corner [m]
    pub lo: [f64; D],
    /// region upper corner [m]
    pub hi: [f64; D],
    /// periodic axes (positions wrap, no faces)
    pub periodic: [bool; D],
    /// smallest surface gap between particles [m]
    pub gap_m: f64,
    /// tries per particle before giving up
    pub max_attempts: usize,
}

/// A placed particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placed<const D: usize> {
    /// centre [m]
    pub pos: [f64; D],
    /// radius [m]
    pub radius: f64,
    /// species index
    pub species: u16,
}

/// Covered measure of a particle for the packing fraction: πR² in 2-D, 4/3πR³ in 3-D.
pub fn covered<const D: usize>(r: f64) -> f64 {
    match D {
        1 => 2.0 * r,
        2 => std::f64::consts::PI * r * r,
        _ => 4.0 / 3.0 * std::f64::consts::PI * r * r * r,
    }
}

/// The densest fraction random sequential insertion reaches reliably (monodisperse RSA
/// jams at 0.547 in 2-D and 0.384 in 3-D; polydispersity helps a little).
pub fn rsa_limit(d: usize) -> f64 {
    match d {
        1 => 0.7,
        2 => 0.52,
        _ => 0.36,
    }
}

impl<const D: usize> MixtureSpec<D> {
    /// Checks the parameters; errors name `components`, `count`, `packing_fraction`, `gap`
    /// or `region`.
    pub fn validate(&self) -> Result<(), DemError> {
        if self.components.is_empty() {
            return Err(DemError::invalid(
                "components",
                "a mixture needs at least one component",
            ));
        }
        for (k, c) in self.components.iter().enumerate() {
            c.radius
                .validate()
                .map_err(|e| DemError::invalid(format!("components.{k}.radius"), e.to_string()))?;
            if !(c.fraction.is_finite() && c.fraction > 0.0) {
                return Err(DemError::invalid(
                    format!("components.{k}.fraction"),
                    format!("{}; every fraction must be > 0 (they are normalised)", c.fraction),
                ));
            }
        }
        for c in 0..D {
            if !(self.lo[c].is_finite() && self.hi[c].is_finite() && self.hi[c] > self.lo[c]) {
                return Err(DemError::invalid(
                    "region",
                    format!(
                        "axis {c}: {}..{} m; the region needs finite bounds with hi > lo (give a [box] size)",
                        self.lo[c], self.hi[c]
                    ),
                ));
            }
        }
        if !(self.gap_m.is_finite() && self.gap_m >= 0.0) {
            return Err(DemError::invalid(
                "gap",
                format!("{} m; it must be ≥ 0", self.gap_m),
            ));
        }
        match self.amount {
            Amount::Count(0) => return Err(DemError::invalid("count", "0 particles; give at least one")),
            Amount::Count(n) if n > 50_000_000 => {
                return Err(DemError::invalid(
                    "count",
                    format!("{n} particles: more than 50 million"),
                ));
            }
            Amount::PackingFraction(f) if !(f.is_finite() && f > 0.0 && f < 1.0) => {
                return Err(DemError::invalid(
                    "packing_fraction",
                    format!("{f}; it must lie in (0, 1)"),
                ));
            }
            _ => {}
        }
        if self.max_attempts == 0 {
            return Err(DemError::invalid("max_attempts", "must be ≥ 1"));
        }
        Ok(())
    }

    /// Region volume (area in 2-D) [m^D].
    pub fn region_measure(&self) -> f64 {
        (0..D).map(|c| self.hi[c] - self.lo[c]).product()
    }

    /// Draws the particles' radii and species (largest first), without positions.
    pub fn draw_sizes(&self, rng: &mut PrepRng) -> Result<Vec<(f64, u16)>, DemError> {
        self.validate()?;
        let total_f: f64 = self.components.iter().map(|c| c.fraction).sum();
        let share: Vec<f64> = self.components.iter().map(|c| c.fraction / total_f).collect();
        let mut got = vec![0.0f64; self.components.len()];
        let mut out: Vec<(f64, u16)> = Vec::new();
        let region = self.region_measure();
        let mut covered_sum = 0.0;
        loop {
            if let Amount::Count(n) = self.amount
                && out.len() >= n
            {
                break;
            }
            // the component furthest below its share (lowest index on ties)
            let k = (0..share.len())
                .min_by(|&a, &b| {
                    (got[a] / share[a])
                        .total_cmp(&(got[b] / share[b]))
                        .then(a.cmp(&b))
                })
                .unwrap_or(0);
            let c = &self.components[k];
            let r = c.radius.draw(rng);
            if let Amount::PackingFraction(f) = self.amount {
                if (covered_sum + covered::<D>(r)) / region > f {
                    break;
                }
                if out.len() >= 50_000_000 {
                    return Err(DemError::invalid(
                        "packing_fraction",
                        "more than 50 million particles: enlarge the particles or shrink the region",
                    ));
                }
            }
            covered_sum += covered::<D>(r);
            got[k] += self.basis.measure(&c.shape, r);
            out.push((r, c.species));
        }
        if out.is_empty() {
            return Err(DemError::invalid(
                "packing_fraction",
                "not even one particle fits that packing fraction of the region",
            ));
        }
        out.sort_by(|a, b| b.0.total_cmp(&a.0));
        Ok(out)
    }
}

/// A uniform cell grid for overlap checks during insertion.
struct Grid<const D: usize> {
    lo: [f64; D],
    h: [f64; D],
    n: [usize; D],
    periodic: [bool; D],
    len: [f64; D],
    cells: Vec<Vec<u32>>,
}

impl<const D: usize> Grid<D> {
    fn new(lo: [f64; D], hi: [f64; D], periodic: [bool; D], reach: f64) -> Self {
        let len: [f64; D] = std::array::from_fn(|c| hi[c] - lo[c]);
        // at most ~4 million cells
        let mut h = reach.max(1e-300);
        let count = |h: f64| -> f64 { (0..D).map(|c| (len[c] / h).floor().max(1.0)).product() };
        while count(h) > 4e6 {
            h *= 1.5;
        }
        let n: [usize; D] = std::array::from_fn(|c| ((len[c] / h).floor() as usize).max(1));
        let hc: [f64; D] = std::array::from_fn(|c| len[c] / n[c] as f64);
        Grid {
            lo,
            h: hc,
            n,
            periodic,
            len,
            cells: vec![Vec::new(); n.iter().product()],
        }
    }

    fn coord(&self, x: &[f64; D]) -> [usize; D] {
        std::array::from_fn(|c| {
            let k = ((x[c] - self.lo[c]) / self.h[c]).floor();
            k.clamp(0.0, (self.n[c] - 1) as f64) as usize
        })
    }

    fn flat(&self, k: &[usize; D]) -> usize {
        let mut f = 0;
        for c in (0..D).rev() {
            f = f * self.n[c] + k[c];
        }
        f
    }

    fn insert(&mut self, x: &[f64; D], i: u32) {
        let f = self.flat(&self.coord(x));
        self.cells[f].push(i);
    }

    /// Calls `f(j)` for every particle in the 3^D block around `x` (each cell once).
    fn near(&self, x: &[f64; D], mut f: impl FnMut(u32) -> bool) -> bool {
        let k = self.coord(x);
        let span: [usize; D] = std::array::from_fn(|c| 3.min(self.n[c]));
        let total: usize = span.iter().product();
        for m in 0..total {
            let mut rest = m;
            let mut cell = [0usize; D];
            let mut skip = false;
            for c in 0..D {
                let o = (rest % span[c]) as isize - if span[c] == 3 { 1 } else { 0 };
                rest /= span[c];
                let mut q = k[c] as isize + o;
                if span[c] < 3 {
                    q = o; // every cell of a short axis
                } else if q < 0 || q >= self.n[c] as isize {
                    if self.periodic[c] {
                        q = q.rem_euclid(self.n[c] as isize);
                    } else {
                        skip = true;
                        break;
                    }
                }
                cell[c] = q as usize;
            }
            if skip {
                continue;
            }
            for &j in &self.cells[self.flat(&cell)] {
                if !f(j) {
                    return false;
                }
            }
        }
        true
    }
}

/// Places the mixture in its region, avoiding the `existing` particles (centre, radius).
pub fn insert<const D: usize>(
    spec: &MixtureSpec<D>,
    existing: &[([f64; D], f64)],
    rng: &mut PrepRng,
) -> Result<Vec<Placed<D>>, DemError> {
    let sizes = spec.draw_sizes(rng)?;
    let region = spec.region_measure();
    let need: f64 = sizes.iter().map(|s| covered::<D>(s.0)).sum();
    let gap = spec.gap_m;
    let r_max = sizes
        .iter()
        .map(|s| s.0)
        .chain(existing.iter().map(|e| e.1))
        .fold(0.0, f64::max);
    for (c, &p) in spec.periodic.iter().enumerate() {
        let l = spec.hi[c] - spec.lo[c];
        let r = sizes[0].0;
        if !p && l < 2.0 * r + gap {
            return Err(DemError::invalid(
                "region",
                format!(
                    "axis {c} is {l:.4e} m wide: a particle of radius {r:.4e} m does not fit between its faces"
                ),
            ));
        }
    }
    let phi = need / region;
    if phi > rsa_limit(D) {
        return Err(DemError::invalid(
            match spec.amount {
                Amount::Count(_) => "count",
                Amount::PackingFraction(_) => "packing_fraction",
            },
            format!(
                "{} particles fill {:.1} % of the region ({:.4e} m{}); random insertion jams near {:.0} % \
                 in {D}-D: insert at a lower fraction (a larger region or fewer particles) and add a compress step",
                sizes.len(),
                100.0 * phi,
                region,
                if D == 2 { "²" } else { "³" },
                100.0 * rsa_limit(D)
            ),
        ));
    }
    let mut grid = Grid::new(spec.lo, spec.hi, spec.periodic, 2.0 * r_max + gap);
    let mut all: Vec<([f64; D], f64)> = existing.to_vec();
    for (i, e) in existing.iter().enumerate() {
        grid.insert(&e.0, i as u32);
    }
    let len = grid.len;
    let mut out = Vec::with_capacity(sizes.len());
    let mut placed_measure = 0.0;
    for (k, &(r, species)) in sizes.iter().enumerate() {
        let mut ok = None;
        for _ in 0..spec.max_attempts {
            let x: [f64; D] = std::array::from_fn(|c| {
                if spec.periodic[c] {
                    uniform(rng, spec.lo[c], spec.hi[c])
                } else {
                    uniform(rng, spec.lo[c] + r + 0.5 * gap, spec.hi[c] - r - 0.5 * gap)
                }
            });
            let free = grid.near(&x, |j| {
                let (y, rj) = all[j as usize];
                let mut d2 = 0.0;
                for c in 0..D {
                    let mut d = x[c] - y[c];
                    if spec.periodic[c] {
                        d -= len[c] * (d / len[c]).round();
                    }
                    d2 += d * d;
                }
                let reach = r + rj + gap;
                d2 >= reach * reach
            });
            if free {
                ok = Some(x);
                break;
            }
        }
        let Some(x) = ok else {
            return Err(DemError::invalid(
                match spec.amount {
                    Amount::Count(_) => "count",
                    Amount::PackingFraction(_) => "packing_fraction",
                },
                format!(
                    "particle {} of {} (radius {r:.4e} m) found no free place in {} tries, with {:.1} % of the region \
                     filled: the target is too dense for random insertion; insert fewer or smaller particles (or in \
                     a larger region) and compress afterwards",
                    k + 1,
                    sizes.len(),
                    spec.max_attempts,
                    100.0 * placed_measure / region
                ),
            ));
        };
        grid.insert(&x, all.len() as u32);
        all.push((x, r));
        placed_measure += covered::<D>(r);
        out.push(Placed {
            pos: x,
            radius: r,
            species,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prepare::random::seeded;

    fn spec2(components: Vec<Component>, basis: RatioBasis, amount: Amount) -> MixtureSpec<2> {
        MixtureSpec {
            components,
            basis,
            amount,
            lo: [0.0; 2],
            hi: [0.1, 0.1],
            periodic: [false; 2],
            gap_m: 0.0,
            max_attempts: 5000,
        }
    }

    fn comp(species: u16, r: f64, f: f64, shape: Shape) -> Component {
        Component {
            species,
            shape,
            radius: RadiusDist::Fixed(r),
            fraction: f,
        }
    }

    #[test]
    fn equal_volume_bidisperse_spheres() {
        // 3 mm and 4 mm beads at equal total volume (thesis §2.3)
        let s = MixtureSpec::<3> {
            components: vec![
                comp(0, 1.5e-3, 1.0, Shape::Sphere),
                comp(1, 2.0e-3, 1.0, Shape::Sphere),
            ],
            basis: RatioBasis::Volume,
            amount: Amount::Count(500),
            lo: [0.0; 3],
            hi: [0.04; 3],
            periodic: [false; 3],
            gap_m: 0.0,
            max_attempts: 5000,
        };
        let p = insert(&s, &[], &mut seeded(1)).unwrap();
        assert_eq!(p.len(), 500);
        let v = |sp: u16| -> f64 {
            p.iter()
                .filter(|q| q.species == sp)
                .map(|q| Shape::Sphere.volume(q.radius))
                .sum()
        };
        let (a, b) = (v(0), v(1));
        assert!((a / b - 1.0).abs() < 0.03, "volume ratio {}", a / b);
        // no overlaps, inside the box
        for i in 0..p.len() {
            for c in 0..3 {
                assert!(p[i].pos[c] >= p[i].radius && p[i].pos[c] <= 0.04 - p[i].radius);
            }
            for j in 0..i {
                let d: f64 = (0..3)
                    .map(|c| (p[i].pos[c] - p[j].pos[c]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!(d >= p[i].radius + p[j].radius);
            }
        }
    }

    #[test]
    fn area_ratios_and_fraction_targets() {
        // 6 mm disks and 3 mm spheres covering 70/30 of the area (thesis §2.2)
        for (fa, fb) in [(0.5, 0.5), (0.7, 0.3), (0.9, 0.1)] {
            let s = spec2(
                vec![
                    comp(0, 3e-3, fa, Shape::Cylinder { length_m: 3e-3 }),
                    comp(1, 1.5e-3, fb, Shape::Sphere),
                ],
                RatioBasis::Area,
                Amount::PackingFraction(0.4),
            );
            let p = insert(&s, &[], &mut seeded(2)).unwrap();
            let area = |sp: u16| -> f64 {
                p.iter()
                    .filter(|q| q.species == sp)
                    .map(|q| std::f64::consts::PI * q.radius * q.radius)
                    .sum()
            };
            let total = area(0) + area(1);
            assert!((area(0) / total - fa).abs() < 0.02, "{fa}: {}", area(0) / total);
            assert!((total / 0.01 - 0.4).abs() < 0.01, "{}", total / 0.01);
        }
    }

    #[test]
    fn polydisperse_and_periodic_and_reproducible() {
        let mut s = spec2(
            vec![Component {
                species: 0,
                shape: Shape::Sphere,
                radius: RadiusDist::Normal {
                    mean: 2e-3,
                    std: 2e-4,
                },
                fraction: 1.0,
            }],
            RatioBasis::Number,
            Amount::Count(300),
        );
        s.periodic = [true, true];
        let a = insert(&s, &[], &mut seeded(9)).unwrap();
        let b = insert(&s, &[], &mut seeded(9)).unwrap();
        assert_eq!(a, b);
        let rs: Vec<f64> = a.iter().map(|p| p.radius).collect();
        assert!(rs.iter().all(|r| (1.4e-3..=2.6e-3).contains(r)));
        for i in 0..a.len() {
            for j in 0..i {
                let d: f64 = (0..2)
                    .map(|c| {
                        let x = a[i].pos[c] - a[j].pos[c];
                        (x - 0.1 * (x / 0.1).round()).powi(2)
                    })
                    .sum::<f64>()
                    .sqrt();
                assert!(d >= a[i].radius + a[j].radius, "periodic overlap {i} {j}");
            }
        }
    }

    #[test]
    fn too_dense_targets_are_refused_with_advice() {
        let s = spec2(
            vec![comp(0, 2e-3, 1.0, Shape::Sphere)],
            RatioBasis::Number,
            Amount::PackingFraction(0.8),
        );
        let e = insert(&s, &[], &mut seeded(1)).unwrap_err().to_string();
        assert!(e.contains("packing_fraction") && e.contains("compress"), "{e}");
        let s = spec2(
            vec![comp(0, 0.06, 1.0, Shape::Sphere)],
            RatioBasis::Number,
            Amount::Count(1),
        );
        let e = insert(&s, &[], &mut seeded(1)).unwrap_err().to_string();
        assert!(e.contains("does not fit"), "{e}");
        let s = spec2(
            vec![comp(0, 1e-3, 0.0, Shape::Sphere)],
            RatioBasis::Number,
            Amount::Count(3),
        );
        assert!(
            insert(&s, &[], &mut seeded(1))
                .unwrap_err()
                .to_string()
                .contains("fraction")
        );
    }
}
