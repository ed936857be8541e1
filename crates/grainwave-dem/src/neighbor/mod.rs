//! Neighbour search: a half pair list (each pair once, `j > i`) in compressed-row form,
//! built from a cell grid with a Verlet skin and rebuilt only when some particle has moved
//! more than half the skin (or a wall more than the rest of it). Contacts therefore form and
//! break freely; nothing is fixed at the start.

mod cells;
pub mod order;

use crate::contact::line_log::LogLineContact;
use crate::contact::{ContactLaws, PairCoeff};
use crate::{DemError, Particles, SimBox, Wall};

/// The half pair list with each pair's coefficients.
#[derive(Debug, Clone, Default)]
pub struct PairList {
    /// `start[i]..start[i+1]` indexes the pairs of particle `i` (length n + 1)
    pub start: Vec<u32>,
    /// the partner `j > i` of each pair, ascending within a particle's segment
    pub j: Vec<u32>,
    /// stiffness coefficient per pair (empty when they share one or follow from the radii)
    k: Vec<f64>,
    /// the stiffness coefficient of the first pair; `uniform`: every pair has it (the same
    /// bits), and no per-pair stiffness is stored (2-D/3-D lists; 1-D lists always store it)
    k_first: f64,
    uniform: bool,
    /// C = (4/3)E* [Pa] when every pair's stiffness is C√R* from the radii (Hertz spheres of
    /// one effective modulus, [`crate::contact::ContactLaws::hertz_sphere_modulus`]): not
    /// stored per pair either
    k_hertz: Option<f64>,
    /// damping coefficient per pair (empty when the laws are undamped)
    pub damp: Vec<f64>,
    /// sum of radii per pair [m], stored only for 1-D lists and chains, whose kernels read
    /// it per pair (empty otherwise: use [`PairList::radius_sum`])
    pub rsum: Vec<f64>,
    /// the contact module's law tag per pair (read by `contact::mixed`; empty when all pairs
    /// share one law)
    pub kind: Vec<u8>,
    /// tangential stiffness coefficient per pair (empty without friction)
    pub kt: Vec<f64>,
    /// each pair's logarithmic line law (line-law pairs; `None`
    /// for the others; empty when no pair uses it)
    pub line: Vec<Option<LogLineContact>>,
    stored: Stored,
    /// slots at and past this one are ghosts, copies of particles another rank owns
    /// (`crate::domain`); the list has no pair of two ghosts, and a pair with a ghost counts
    /// half its energy (its owner's rank evaluates it too). The particle count without ghosts.
    first_ghost: usize,
}

/// Where a pair list's stiffness coefficients come from ([`PairList::stiffness_source`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StiffnessSource<'a> {
    /// every pair has this one
    Shared(f64),
    /// C√R* from the radii, C = (4/3)E* [Pa]
    FromRadii(f64),
    /// one per pair
    PerPair(&'a [f64]),
}

/// Which per-pair coefficients the laws need (the others are not stored, to save memory).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stored {
    /// damping coefficients
    pub damp: bool,
    /// law kinds
    pub kind: bool,
    /// tangential stiffness
    pub kt: bool,
    /// sums of radii
    pub rsum: bool,
    /// logarithmic line laws
    pub line: bool,
}

impl Stored {
    /// What `laws` need.
    pub fn for_laws(laws: &ContactLaws) -> Self {
        Stored {
            damp: laws.is_damped(),
            kind: !laws.is_uniform(),
            kt: laws.tangential().is_active(),
            rsum: false,
            line: laws.has_line_log(),
        }
    }
}

impl PairList {
    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.j.len()
    }

    /// True when the list has no pairs.
    pub fn is_empty(&self) -> bool {
        self.j.is_empty()
    }

    fn clear(&mut self, n: usize, stored: Stored) {
        self.start.clear();
        self.start.reserve(n + 1);
        self.j.clear();
        self.k.clear();
        self.k_first = 0.0;
        self.uniform = false;
        self.k_hertz = None;
        self.damp.clear();
        self.rsum.clear();
        self.kind.clear();
        self.kt.clear();
        self.line.clear();
        self.stored = stored;
        self.first_ghost = n;
    }

    /// The first ghost slot (the particle count when there are none; see `crate::domain`).
    pub fn first_ghost(&self) -> usize {
        self.first_ghost
    }

    /// The share of pair (i, j) in this rank's energy sums: 1, or ½ for a pair with a ghost
    /// (`j` past [`PairList::first_ghost`]: the ghost's own rank evaluates it as well).
    #[inline(always)]
    pub fn share(&self, j: usize) -> f64 {
        if j >= self.first_ghost { 0.5 } else { 1.0 }
    }

    fn push(&mut self, j: u32, rsum: f64, c: PairCoeff) {
        self.j.push(j);
        if self.stored.rsum {
            self.rsum.push(rsum);
        }
        self.push_stiffness(c.k);
        if self.stored.damp {
            self.damp.push(c.damp);
        }
        if self.stored.kind {
            self.kind.push(c.kind as u8);
        }
        if self.stored.kt {
            self.kt.push(c.kt);
        }
        if self.stored.line {
            self.line.push(c.line);
        }
    }

    /// Pairs of this build take their stiffness from the radii, C√R* with C = `c` =
    /// (4/3)E* [Pa] (2-D/3-D lists only).
    fn stiffness_from_radii(&mut self, c: Option<f64>) {
        if !self.stored.rsum {
            self.k_hertz = c;
        }
    }

    /// Stores the stiffness of the pair just pushed: nothing while all pairs share one, or
    /// when they follow from the radii.
    fn push_stiffness(&mut self, k: f64) {
        if self.j.len() == 1 {
            self.k_first = k;
            self.uniform = true;
        } else if self.uniform && k.to_bits() != self.k_first.to_bits() {
            self.uniform = false;
            if self.k_hertz.is_none() && !self.stored.rsum {
                // the first pair with another stiffness: store them all from now on
                self.k.reserve(self.j.capacity());
                self.k.resize(self.j.len() - 1, self.k_first);
            }
        }
        if self.stored.rsum || (!self.uniform && self.k_hertz.is_none()) {
            self.k.push(k);
        }
    }

    /// Stores the stiffness per pair (for kernels that read it per pair).
    fn store_each_stiffness(&mut self, radius: &[f64]) {
        if self.k.len() == self.j.len() {
            return;
        }
        let n = self.start.len().saturating_sub(1);
        let mut k = Vec::with_capacity(self.j.len());
        for i in 0..n {
            for q in self.start[i] as usize..self.start[i + 1] as usize {
                k.push(self.stiffness(q, i, self.j[q] as usize, radius));
            }
        }
        self.k = k;
        self.uniform = false;
        self.k_hertz = None;
    }

    /// The stiffness coefficient of pair `q` between `i` and `j` (`radius`: the particles'
    /// radii [m]), as [`crate::contact::PairCoeff::k`]: stored, shared, or C√R* with
    /// R* = rᵢrⱼ/(rᵢ + rⱼ), the same number the contact law gives.
    #[inline(always)]
    pub fn stiffness(&self, q: usize, i: usize, j: usize, radius: &[f64]) -> f64 {
        if self.uniform {
            self.k_first
        } else if let Some(c) = self.k_hertz {
            let (ri, rj) = (radius[i], radius[j]);
            c * (ri * rj / (ri + rj)).sqrt()
        } else {
            self.k[q]
        }
    }

    /// The stiffness coefficient shared by every pair, when they share one (then
    /// [`PairList::stiffnesses`] is empty).
    pub fn uniform_stiffness(&self) -> Option<f64> {
        self.uniform.then_some(self.k_first)
    }

    /// C = (4/3)E* [Pa] when every pair's stiffness is C√R* from the radii and they do not
    /// share one (then [`PairList::stiffnesses`] is empty).
    pub fn hertz_scale(&self) -> Option<f64> {
        if self.uniform { None } else { self.k_hertz }
    }

    /// Where the kernels take each pair's stiffness from.
    pub fn stiffness_source(&self) -> StiffnessSource<'_> {
        match (self.uniform_stiffness(), self.hertz_scale()) {
            (Some(k), _) => StiffnessSource::Shared(k),
            (None, Some(c)) => StiffnessSource::FromRadii(c),
            (None, None) => StiffnessSource::PerPair(&self.k),
        }
    }

    /// The stiffness coefficient per pair; empty when they share one
    /// ([`PairList::uniform_stiffness`]) or follow from the radii ([`PairList::hertz_scale`]).
    pub fn stiffnesses(&self) -> &[f64] {
        &self.k
    }

    /// The sum of radii of pair `q`, between `i` and `j` (`radius`: the particles' radii):
    /// the stored value where the list keeps one, else `radius[i] + radius[j]`, the same
    /// number.
    #[inline(always)]
    pub fn radius_sum(&self, q: usize, i: usize, j: usize, radius: &[f64]) -> f64 {
        if self.rsum.len() == self.j.len() {
            self.rsum[q]
        } else {
            radius[i] + radius[j]
        }
    }

    /// For each pair of `self`, the index of the same pair in `old` (or `u32::MAX` if new).
    /// Both lists must index the same particle slots.
    pub fn map_from(&self, old: &PairList) -> Vec<u32> {
        let mut map = vec![u32::MAX; self.len()];
        let n = self
            .start
            .len()
            .saturating_sub(1)
            .min(old.start.len().saturating_sub(1));
        for i in 0..n {
            let (a0, a1) = (self.start[i] as usize, self.start[i + 1] as usize);
            let (mut b, b1) = (old.start[i] as usize, old.start[i + 1] as usize);
            for (p, m) in map.iter_mut().enumerate().take(a1).skip(a0) {
                let j = self.j[p];
                while b < b1 && old.j[b] < j {
                    b += 1;
                }
                if b < b1 && old.j[b] == j {
                    *m = b as u32;
                }
            }
        }
        map
    }
}

/// Candidate particles of one wall with their coefficients.
#[derive(Debug, Clone, Default)]
pub struct WallList {
    /// particle slots near the wall
    pub i: Vec<u32>,
    /// stiffness coefficient per candidate
    pub k: Vec<f64>,
    /// damping coefficient per candidate
    pub damp: Vec<f64>,
    /// law kind per candidate
    pub kind: Vec<u8>,
    /// tangential stiffness coefficient per candidate
    pub kt: Vec<f64>,
    /// each candidate's logarithmic line law (`None` for other laws; empty when no contact
    /// uses it)
    pub line: Vec<Option<LogLineContact>>,
}

/// The neighbour lists and the state that decides when to rebuild them.
#[derive(Debug, Clone)]
pub struct NeighborList<const D: usize> {
    /// the half pair list
    pub pairs: PairList,
    /// one candidate list per wall
    pub walls: Vec<WallList>,
    /// Verlet skin [m]
    pub skin: f64,
    /// number of builds so far
    pub builds: u64,
    ref_pos: [Vec<f64>; D],
    ref_wall: Vec<[f64; D]>,
    grid: cells::CellGrid<D>,
    chain: bool,
    /// scratch per pair for the chain kernel (F/r)
    pub(crate) scratch: Vec<f64>,
    /// buffers and chunking of the dense pair kernel
    pub(crate) dense: crate::forces::dense::DenseWorkspace,
    /// particles past this count are ghosts (`crate::domain`): no pairs among them, no wall
    /// candidates; `None`: none are
    pub(crate) owned: Option<usize>,
}

impl<const D: usize> NeighborList<D> {
    /// The dense kernel's buffers and chunking (its counters and sizes).
    pub fn dense(&self) -> &crate::forces::dense::DenseWorkspace {
        &self.dense
    }

    /// Particle positions at the last build [m] (what the skin check measures from).
    pub(crate) fn reference_positions(&self) -> &[Vec<f64>; D] {
        &self.ref_pos
    }

    /// Wall points at the last build [m].
    pub(crate) fn reference_walls(&self) -> &[[f64; D]] {
        &self.ref_wall
    }

    /// An empty list with the given skin [m].
    pub fn new(skin: f64) -> Self {
        NeighborList {
            pairs: PairList::default(),
            walls: Vec::new(),
            skin,
            builds: 0,
            ref_pos: std::array::from_fn(|_| Vec::new()),
            ref_wall: Vec::new(),
            grid: cells::CellGrid::default(),
            chain: false,
            scratch: Vec::new(),
            dense: Default::default(),
            owned: None,
        }
    }

    /// Largest displacement of a particle and of a wall since the last build [m]
    /// (infinite when the particle or wall count changed).
    pub fn displacements(&self, p: &Particles<D>, walls: &[Wall<D>], bx: &SimBox<D>) -> (f64, f64) {
        if self.ref_pos[0].len() != p.len() || self.ref_wall.len() != walls.len() {
            return (f64::INFINITY, f64::INFINITY);
        }
        let (l, il) = (bx.periodic_lengths(), bx.inverse_periodic_lengths());
        let mut max2: f64 = 0.0;
        for i in 0..p.len() {
            let mut d2 = 0.0;
            for c in 0..D {
                let d = crate::simbox::min_image(p.pos[c][i] - self.ref_pos[c][i], l[c], il[c]);
                d2 += d * d;
            }
            max2 = max2.max(d2);
        }
        let max_w = walls
            .iter()
            .zip(&self.ref_wall)
            .map(|(w, r)| (0..D).map(|c| (w.point[c] - r[c]).powi(2)).sum::<f64>().sqrt())
            .fold(0.0, f64::max);
        (max2.sqrt(), max_w)
    }

    /// True when some particle moved more than half the skin since the last build, or a
    /// particle and a wall together closed more than the skin.
    pub fn needs_rebuild(&self, p: &Particles<D>, walls: &[Wall<D>], bx: &SimBox<D>) -> bool {
        let (max_p, max_w) = self.displacements(p, walls, bx);
        Self::exceeds(self.skin, max_p, max_w)
    }

    /// The rebuild criterion for bounds on the particle and wall displacements [m].
    #[inline]
    pub fn exceeds(skin: f64, max_p: f64, max_w: f64) -> bool {
        2.0 * max_p > skin || max_p + max_w > skin
    }

    /// True when the pairs are exactly (i, i + 1) for every i in an open box: a chain, which
    /// [`crate::forces::chain_forces`] evaluates without indirection.
    pub fn is_chain(&self) -> bool {
        self.chain
    }

    /// Bytes held by the lists, the cell grid and the kernels' buffers (capacities).
    pub fn bytes(&self) -> usize {
        let pl = &self.pairs;
        let pairs = pl.start.capacity() * 4
            + pl.j.capacity() * 4
            + (pl.k.capacity() + pl.damp.capacity() + pl.rsum.capacity() + pl.kt.capacity()) * 8
            + pl.kind.capacity();
        let walls: usize = self
            .walls
            .iter()
            .map(|w| {
                w.i.capacity() * 4
                    + (w.k.capacity() + w.damp.capacity() + w.kt.capacity()) * 8
                    + w.kind.capacity()
            })
            .sum();
        let refs: usize = self.ref_pos.iter().map(|v| v.capacity() * 8).sum();
        pairs + walls + refs + self.grid.bytes() + self.scratch.capacity() * 8 + self.dense.bytes()
    }

    /// Rebuilds both lists.
    pub fn build(
        &mut self,
        p: &Particles<D>,
        walls: &[Wall<D>],
        bx: &SimBox<D>,
        laws: &ContactLaws,
    ) -> Result<(), DemError> {
        let n = p.len();
        let r_max = p.max_radius();
        let cutoff = 2.0 * r_max + self.skin;
        for c in 0..D {
            if bx.periodic[c] && bx.hi[c] - bx.lo[c] < 2.0 * cutoff {
                return Err(DemError::invalid(
                    "box.size",
                    format!(
                        "periodic axis {c} is {:.4e} m long; it must be at least twice the neighbour cutoff \
                         (2·largest radius + skin = {cutoff:.4e} m)",
                        bx.hi[c] - bx.lo[c]
                    ),
                ));
            }
        }
        let pairs = &mut self.pairs;
        // sums of radii per pair only in 1-D (the chain kernels read them; 2-D/3-D kernels
        // take them from the radii, which saves 8 bytes per pair)
        pairs.clear(
            n,
            Stored {
                rsum: D == 1,
                ..Stored::for_laws(laws)
            },
        );
        pairs.stiffness_from_radii(
            laws.hertz_sphere_modulus()
                .map(|e| crate::contact::hertz::stiffness(e, 1.0)),
        );
        // In 1-D, beads sorted along the line can only ever touch their neighbours (bead i
        // touching i + 2 would need bead i + 1 squeezed through): the list is the chain itself.
        let sorted_line = D == 1 && !bx.periodic[0] && p.pos[0].windows(2).all(|w| w[0] <= w[1]);
        if sorted_line {
            for i in 0..n {
                pairs.start.push(pairs.j.len() as u32);
                if i + 1 < n {
                    let (ri, rj) = (p.radius[i], p.radius[i + 1]);
                    let coeff = laws.pair(p.species[i], ri, p.mass[i], p.species[i + 1], rj, p.mass[i + 1]);
                    pairs.push((i + 1) as u32, ri + rj, coeff);
                }
            }
            pairs.start.push(pairs.j.len() as u32);
            return self.finish_build(p, walls, bx, laws);
        }
        self.grid.bin(p, bx, cutoff);
        let (l, il) = (bx.periodic_lengths(), bx.inverse_periodic_lengths());
        let mut scratch: Vec<u32> = Vec::with_capacity(64);
        // ghosts (the last slots) pair only with owned particles, which come first
        let owned = self.owned.unwrap_or(n).min(n);
        pairs.first_ghost = owned;
        for i in 0..n {
            pairs.start.push(pairs.j.len() as u32);
            if i >= owned {
                continue;
            }
            let xi = p.position(i);
            let ri = p.radius[i];
            scratch.clear();
            self.grid.for_each_near(&xi, |j| {
                if j as usize > i {
                    scratch.push(j);
                }
            });
            scratch.sort_unstable();
            for &j in &scratch {
                let j = j as usize;
                let rj = p.radius[j];
                let reach = ri + rj + self.skin;
                let mut r2 = 0.0;
                for c in 0..D {
                    let d = crate::simbox::min_image(xi[c] - p.pos[c][j], l[c], il[c]);
                    r2 += d * d;
                }
                if r2 < reach * reach {
                    let coeff = laws.pair(p.species[i], ri, p.mass[i], p.species[j], rj, p.mass[j]);
                    pairs.push(j as u32, ri + rj, coeff);
                }
            }
        }
        pairs.start.push(pairs.j.len() as u32);
        self.finish_build(p, walls, bx, laws)
    }

    /// Wall lists, reference positions and the chain flag, after the pair list is built.
    fn finish_build(
        &mut self,
        p: &Particles<D>,
        walls: &[Wall<D>],
        bx: &SimBox<D>,
        laws: &ContactLaws,
    ) -> Result<(), DemError> {
        let n = p.len();

        self.walls.resize_with(walls.len(), WallList::default);
        for (w, (wall, list)) in walls.iter().zip(self.walls.iter_mut()).enumerate() {
            list.i.clear();
            list.k.clear();
            list.damp.clear();
            list.kind.clear();
            list.kt.clear();
            list.line.clear();
            let line = laws.has_line_log();
            // ghosts touch walls on their owner's rank
            for i in 0..self.owned.unwrap_or(n).min(n) {
                let d = wall.distance(&p.position(i));
                if d < p.radius[i] + self.skin {
                    let c = laws.wall(w, p.species[i], p.radius[i], p.mass[i]);
                    list.i.push(i as u32);
                    list.k.push(c.k);
                    list.damp.push(c.damp);
                    list.kind.push(c.kind as u8);
                    list.kt.push(c.kt);
                    if line {
                        list.line.push(c.line);
                    }
                }
            }
        }

        for c in 0..D {
            self.ref_pos[c].clear();
            self.ref_pos[c].extend_from_slice(&p.pos[c]);
        }
        self.ref_wall = walls.iter().map(|w| w.point).collect();
        self.builds += 1;
        let pl = &self.pairs;
        self.chain = n >= 2
            && bx.periodic.iter().all(|p| !p)
            && pl.len() == n - 1
            && (0..n - 1).all(|i| pl.start[i] as usize == i && pl.j[i] as usize == i + 1);
        if self.chain {
            // the chain kernels read the stiffness per pair
            self.pairs.store_each_stiffness(&p.radius);
        }
        if self.chain && self.pairs.rsum.len() != self.pairs.len() {
            // a 2-D/3-D chain: its kernel reads the sums of radii per pair
            let pl = &mut self.pairs;
            pl.rsum.clear();
            pl.rsum.extend((0..n - 1).map(|i| p.radius[i] + p.radius[i + 1]));
        } else if !self.chain && D > 1 {
            self.pairs.rsum.shrink_to_fit();
        }
        let pl = &self.pairs;
        // the chain kernel's scratch, one value per pair (nothing for other lists)
        self.scratch.clear();
        if self.chain {
            self.scratch.resize(pl.len(), 0.0);
        } else {
            self.scratch.shrink_to_fit();
        }
        Ok(())
    }
}
