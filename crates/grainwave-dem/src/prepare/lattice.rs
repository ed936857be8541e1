//! Crystal lattices: chain, square, hexagonal (triangular), simple cubic and face-centred
//! cubic, with an optional seeded jitter.
//!
//! Every lattice is given by its nearest-neighbour distance `a` (centre to centre; `2R` for
//! touching spheres) and a number of repeats per axis:
//!
//! | lattice | D | sites | period (what tiles a periodic box) |
//! |---|---|---|---|
//! | chain | any | `n₀` along x | `n₀a` along x |
//! | square | 2 | `n₀ × n₁` | `(n₀a, n₁a)` |
//! | hexagonal | 2 | `n₀` per row, `n₁` rows (odd rows shifted by a/2) | `(n₀a, n₁√3a/2)`; periodic in y needs even `n₁` |
//! | simple cubic | 3 | `n₀n₁n₂` | `(n₀a, n₁a, n₂a)` |
//! | fcc | 3 | `4n₀n₁n₂` (cubic cells of side √2·a) | `(n₀, n₁, n₂)·√2a` |
//!
//! Jitter: each coordinate moves by a uniform random amount in [−j, j] (drawn in site order
//! from the preparation's generator).
use super::random::{PrepRng, uniform};
use crate::DemError;

/// The lattice kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LatticeKind {
    /// a straight line of sites along x
    Chain,
    /// square lattice (2-D), 4 neighbours
    Square,
    /// hexagonal (triangular) lattice (2-D), 6 neighbours
    Hexagonal,
    /// simple cubic (3-D), 6 neighbours
    SimpleCubic,
    /// face-centred cubic (3-D), 12 neighbours
    Fcc,
}

impl LatticeKind {
    /// The scenario name.
    pub fn name(&self) -> &'static str {
        match self {
            LatticeKind::Chain => "chain",
            LatticeKind::Square => "square",
            LatticeKind::Hexagonal => "hexagonal",
            LatticeKind::SimpleCubic => "simple-cubic",
            LatticeKind::Fcc => "fcc",
        }
    }

    /// Nearest neighbours of a site in the infinite lattice.
    pub fn coordination(&self) -> usize {
        match self {
            LatticeKind::Chain => 2,
            LatticeKind::Square => 4,
            LatticeKind::Hexagonal | LatticeKind::SimpleCubic => 6,
            LatticeKind::Fcc => 12,
        }
    }

    /// True when the lattice exists in dimension `d`.
    pub fn fits_dimension(&self, d: usize) -> bool {
        match self {
            LatticeKind::Chain => true,
            LatticeKind::Square | LatticeKind::Hexagonal => d == 2,
            LatticeKind::SimpleCubic | LatticeKind::Fcc => d == 3,
        }
    }

    /// Edge lengths of the repeat cell per axis, in units of the spacing a (up to 3 axes).
    fn cell(&self) -> [f64; 3] {
        let s3 = 3f64.sqrt();
        match self {
            LatticeKind::Chain | LatticeKind::Square | LatticeKind::SimpleCubic => [1.0; 3],
            LatticeKind::Hexagonal => [1.0, 0.5 * s3, 1.0],
            LatticeKind::Fcc => [2f64.sqrt(); 3],
        }
    }
}

/// A lattice to generate.
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeSpec<const D: usize> {
    /// kind
    pub kind: LatticeKind,
    /// nearest-neighbour distance a, centre to centre [m]
    pub spacing_m: f64,
    /// repeats per axis (chain: `[n, 1, 1]`; hexagonal: sites per row, rows; fcc: cubic cells)
    pub counts: [usize; D],
    /// position of the first site [m]
    pub origin: [f64; D],
    /// uniform random displacement of each coordinate in ±jitter [m]
    pub jitter_m: f64,
}

impl<const D: usize> LatticeSpec<D> {
    /// Checks the parameters; errors name `kind`, `spacing`, `count` or `jitter`.
    pub fn validate(&self) -> Result<(), DemError> {
        if !self.kind.fits_dimension(D) {
            return Err(DemError::invalid(
                "lattice",
                format!(
                    "a {} lattice does not exist in {D}-D: use {}",
                    self.kind.name(),
                    match D {
                        2 => "chain, square or hexagonal",
                        3 => "chain, simple-cubic or fcc",
                        _ => "chain",
                    }
                ),
            ));
        }
        if !(self.spacing_m.is_finite() && self.spacing_m > 0.0) {
            return Err(DemError::invalid(
                "spacing",
                format!("{} m; the lattice spacing must be > 0", self.spacing_m),
            ));
        }
        if self.counts.contains(&0) {
            return Err(DemError::invalid(
                "count",
                format!("{:?}: every axis needs at least one repeat", self.counts),
            ));
        }
        if self.kind == LatticeKind::Chain && self.counts[1..].iter().any(|&n| n != 1) {
            return Err(DemError::invalid(
                "count",
                format!("{:?}: a chain has one site per axis except x", self.counts),
            ));
        }
        let n: f64 = self.counts.iter().map(|&n| n as f64).product();
        if n * if self.kind == LatticeKind::Fcc { 4.0 } else { 1.0 } > 5e7 {
            return Err(DemError::invalid(
                "count",
                format!("{:?} gives more than 50 million sites", self.counts),
            ));
        }
        if self.origin.iter().any(|x| !x.is_finite()) {
            return Err(DemError::invalid("origin", "must be finite"));
        }
        if !(self.jitter_m.is_finite() && self.jitter_m >= 0.0) {
            return Err(DemError::invalid(
                "jitter",
                format!("{} m; it must be ≥ 0", self.jitter_m),
            ));
        }
        Ok(())
    }

    /// Number of sites.
    pub fn len(&self) -> usize {
        let n: usize = self.counts.iter().product();
        if self.kind == LatticeKind::Fcc { 4 * n } else { n }
    }

    /// True when the lattice has no sites.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The extent that tiles space periodically [m] (see the module table).
    pub fn period(&self) -> [f64; D] {
        let cell = self.kind.cell();
        std::array::from_fn(|c| self.counts[c] as f64 * cell[c] * self.spacing_m)
    }

    /// The largest counts whose sites, as spheres of radius `r`, fit in `extent` [m] (walls
    /// on every side) or, on periodic axes, tile it.
    pub fn counts_to_fill(
        kind: LatticeKind,
        spacing_m: f64,
        r: f64,
        extent: [f64; D],
        periodic: [bool; D],
    ) -> [usize; D] {
        let cell = kind.cell();
        std::array::from_fn(|c| {
            if kind == LatticeKind::Chain && c > 0 {
                return 1;
            }
            let step = cell[c] * spacing_m;
            let n = if periodic[c] {
                (extent[c] / step + 1e-9).floor()
            } else {
                // sites from r to extent − r; fcc and hexagonal rows carry a half-cell offset
                let offset = match kind {
                    LatticeKind::Fcc => 0.5 * step,
                    LatticeKind::Hexagonal if c == 0 => 0.5 * spacing_m,
                    _ => 0.0,
                };
                ((extent[c] - 2.0 * r - offset) / step + 1e-9).floor() + 1.0
            };
            let mut n = n.max(0.0) as usize;
            if kind == LatticeKind::Hexagonal && c == 1 && periodic[c] {
                n -= n % 2;
            }
            n
        })
    }
}

/// The sites of `spec`, in order (x fastest), jittered with `rng`.
pub fn sites<const D: usize>(spec: &LatticeSpec<D>, rng: &mut PrepRng) -> Result<Vec<[f64; D]>, DemError> {
    spec.validate()?;
    let a = spec.spacing_m;
    let cell = spec.kind.cell();
    let basis: Vec<[f64; 3]> = match spec.kind {
        LatticeKind::Fcc => vec![[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]],
        _ => vec![[0.0; 3]],
    };
    let mut out = Vec::with_capacity(spec.len());
    let total: usize = spec.counts.iter().product();
    for flat in 0..total {
        let mut idx = [0usize; D];
        let mut rest = flat;
        for c in 0..D {
            idx[c] = rest % spec.counts[c];
            rest /= spec.counts[c];
        }
        for b in &basis {
            let mut x = [0.0; D];
            for c in 0..D {
                x[c] = spec.origin[c] + (idx[c] as f64 + b[c]) * cell[c] * a;
            }
            if spec.kind == LatticeKind::Hexagonal && idx[1] % 2 == 1 {
                x[0] += 0.5 * a;
            }
            out.push(x);
        }
    }
    if spec.jitter_m > 0.0 {
        let j = spec.jitter_m;
        for x in &mut out {
            for v in x.iter_mut() {
                *v += uniform(rng, -j, j);
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prepare::random::seeded;

    fn nearest<const D: usize>(pts: &[[f64; D]], period: Option<[f64; D]>) -> (f64, usize) {
        // smallest distance and the number of neighbours at it for site 0 (minimum image)
        let mut d: Vec<f64> = pts[1..]
            .iter()
            .map(|p| {
                (0..D)
                    .map(|c| {
                        let mut x = p[c] - pts[0][c];
                        if let Some(l) = period {
                            x -= l[c] * (x / l[c]).round();
                        }
                        x * x
                    })
                    .sum::<f64>()
                    .sqrt()
            })
            .collect();
        d.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let n = d.iter().filter(|x| (**x - d[0]).abs() < 1e-9 * d[0]).count();
        (d[0], n)
    }

    #[test]
    fn lattices_have_their_spacing_and_coordination() {
        let mut rng = seeded(1);
        for (kind, counts) in [(LatticeKind::Square, [4, 4]), (LatticeKind::Hexagonal, [4, 4])] {
            let s = LatticeSpec::<2> {
                kind,
                spacing_m: 2e-3,
                counts,
                origin: [0.0; 2],
                jitter_m: 0.0,
            };
            let p = sites(&s, &mut rng).unwrap();
            assert_eq!(p.len(), 16);
            let (d, n) = nearest(&p, Some(s.period()));
            assert!((d - 2e-3).abs() < 1e-12, "{kind:?} {d}");
            assert_eq!(n, kind.coordination(), "{kind:?}");
        }
        for (kind, counts, len) in [
            (LatticeKind::SimpleCubic, [3, 3, 3], 27),
            (LatticeKind::Fcc, [3, 3, 3], 108),
        ] {
            let s = LatticeSpec::<3> {
                kind,
                spacing_m: 1e-3,
                counts,
                origin: [0.0; 3],
                jitter_m: 0.0,
            };
            let p = sites(&s, &mut rng).unwrap();
            assert_eq!(p.len(), len);
            let (d, n) = nearest(&p, Some(s.period()));
            assert!((d - 1e-3).abs() < 1e-12, "{kind:?} {d}");
            assert_eq!(n, kind.coordination(), "{kind:?}");
        }
        let chain = LatticeSpec::<3> {
            kind: LatticeKind::Chain,
            spacing_m: 1e-3,
            counts: [5, 1, 1],
            origin: [0.0; 3],
            jitter_m: 0.0,
        };
        assert_eq!(sites(&chain, &mut rng).unwrap()[4], [4e-3, 0.0, 0.0]);
    }

    #[test]
    fn jitter_is_seeded_and_bounded() {
        let s = LatticeSpec::<2> {
            kind: LatticeKind::Square,
            spacing_m: 1.0,
            counts: [10, 10],
            origin: [0.0; 2],
            jitter_m: 0.01,
        };
        let a = sites(&s, &mut seeded(5)).unwrap();
        let b = sites(&s, &mut seeded(5)).unwrap();
        let c = sites(&s, &mut seeded(6)).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert!(a.iter().all(|p| {
            let i = p[0].round();
            let j = p[1].round();
            (p[0] - i).abs() <= 0.01 && (p[1] - j).abs() <= 0.01
        }));
    }

    #[test]
    fn bad_specs_name_their_key() {
        let mut s = LatticeSpec::<2> {
            kind: LatticeKind::Fcc,
            spacing_m: 1.0,
            counts: [2, 2],
            origin: [0.0; 2],
            jitter_m: 0.0,
        };
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("lattice") && e.contains("square"), "{e}");
        s.kind = LatticeKind::Square;
        s.spacing_m = 0.0;
        assert!(s.validate().unwrap_err().to_string().contains("spacing"));
        s.spacing_m = 1.0;
        s.counts = [0, 2];
        assert!(s.validate().unwrap_err().to_string().contains("count"));
    }

    #[test]
    fn fill_counts_fit_the_box() {
        // touching spheres of radius 1 in a 10-wide walled box: centres 1, 3, 5, 7, 9
        let n = LatticeSpec::<2>::counts_to_fill(LatticeKind::Square, 2.0, 1.0, [10.0, 10.0], [false; 2]);
        assert_eq!(n, [5, 5]);
        let n = LatticeSpec::<2>::counts_to_fill(LatticeKind::Hexagonal, 2.0, 1.0, [10.0, 10.0], [true; 2]);
        assert_eq!(n[0], 5);
        assert_eq!(n[1] % 2, 0);
    }
}
