//! One-dimensional chains: beads on the x axis, optionally between walls, optionally
//! precompressed by a static force, excited by a striker (bead 0's velocity) or a piston
//! (the left wall driven into the chain).
use crate::contact::{ContactLaws, NormalModel, PairCoeff};
use crate::{DemError, Integrator, Material, Species, System, SystemBuilder, Wall, WallMotion};

/// Whether a chain end has a wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndWall {
    /// no wall
    None,
    /// a fixed wall
    Fixed,
}

/// How the chain is set in motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Excitation {
    /// bead 0 starts at `velocity_m_per_s` towards the chain; `mass_kg` overrides its mass
    Striker {
        /// initial speed [m/s]
        velocity_m_per_s: f64,
        /// mass of bead 0 [kg]; `None` keeps the bead's own
        mass_kg: Option<f64>,
    },
    /// the left wall moves into the chain at `velocity_m_per_s` from t = 0
    Piston {
        /// piston speed [m/s]
        velocity_m_per_s: f64,
    },
}

impl Excitation {
    /// The excitation speed [m/s].
    pub fn speed(&self) -> f64 {
        match *self {
            Excitation::Striker { velocity_m_per_s, .. } | Excitation::Piston { velocity_m_per_s } => {
                velocity_m_per_s
            }
        }
    }
}

/// A chain, bead by bead.
#[derive(Debug, Clone)]
pub struct ChainSpec {
    /// species table
    pub species: Vec<Species>,
    /// species of each bead
    pub bead_species: Vec<u16>,
    /// radius of each bead [m]
    pub radii: Vec<f64>,
    /// mass override of each bead [kg]
    pub masses: Vec<Option<f64>>,
    /// surface-to-surface gap of each neighbour pair [m] (negative = overlap); `count − 1`
    pub gaps: Vec<f64>,
    /// static force pressing the chain together [N] (0 = none)
    pub precompression_n: f64,
    /// left end
    pub left_wall: EndWall,
    /// right end
    pub right_wall: EndWall,
    /// wall material (`None` = rigid)
    pub wall_material: Option<Material>,
    /// normal model
    pub model: NormalModel,
    /// restitution
    pub restitution: f64,
    /// excitation
    pub excitation: Excitation,
}

/// What [`ChainSpec::build`] placed, for the measures and the theory.
#[derive(Debug, Clone)]
pub struct ChainLayout {
    /// initial bead centres [m]
    pub x0: Vec<f64>,
    /// static overlap of each pair [m] (negative: gap)
    pub static_overlap: Vec<f64>,
    /// static force of each pair [N]
    pub static_force: Vec<f64>,
    /// coefficients of each neighbour pair
    pub pair_coeff: Vec<PairCoeff>,
    /// bead masses [kg]
    pub masses: Vec<f64>,
    /// index of the left wall in the system, if any
    pub left_wall: Option<usize>,
    /// index of the right wall in the system, if any
    pub right_wall: Option<usize>,
}

impl ChainSpec {
    /// Number of beads.
    pub fn count(&self) -> usize {
        self.radii.len()
    }

    /// Checks the spec; errors name scenario keys.
    pub fn validate(&self) -> Result<(), DemError> {
        let n = self.count();
        if n < 2 {
            return Err(DemError::invalid(
                "chain.count",
                format!("{n}; a chain needs at least 2 beads"),
            ));
        }
        if self.bead_species.len() != n || self.masses.len() != n {
            return Err(DemError::invalid(
                "chain",
                "per-bead lists must have one entry per bead",
            ));
        }
        if self.gaps.len() != n - 1 {
            return Err(DemError::invalid(
                "chain.gap",
                format!(
                    "{} values; a list of gaps needs one value per neighbour pair ({})",
                    self.gaps.len(),
                    n - 1
                ),
            ));
        }
        for (i, r) in self.radii.iter().enumerate() {
            if !(r.is_finite() && *r > 0.0) {
                return Err(DemError::invalid(
                    "chain.radius",
                    format!("bead {i}: {r} m; radii must be > 0"),
                ));
            }
        }
        for (i, m) in self.masses.iter().enumerate() {
            if let Some(m) = m
                && !(m.is_finite() && *m > 0.0)
            {
                return Err(DemError::invalid(
                    "chain.mass",
                    format!("bead {i}: {m} kg; masses must be > 0"),
                ));
            }
        }
        for (i, g) in self.gaps.iter().enumerate() {
            if !g.is_finite() {
                return Err(DemError::invalid(
                    "chain.gap",
                    format!("pair {i}: {g}; gaps must be finite"),
                ));
            }
            let rmin = self.radii[i].min(self.radii[i + 1]);
            let limit = crate::system::MAX_INITIAL_OVERLAP;
            if -g > limit * rmin {
                return Err(DemError::invalid(
                    "chain.gap",
                    format!(
                        "beads {i} and {}: an initial overlap of {:.4e} m is {:.3} of the smaller radius {rmin:.4e} m; \
                         overlaps up to {limit} of a radius are accepted (give a smaller overlap, or a precompression force)",
                        i + 1,
                        -g,
                        -g / rmin
                    ),
                ));
            }
        }
        let f0 = self.precompression_n;
        if !(f0.is_finite() && f0 >= 0.0) {
            return Err(DemError::invalid(
                "chain.precompression",
                format!("{f0} N; it must be ≥ 0"),
            ));
        }
        if f0 > 0.0 && self.gaps.iter().any(|g| *g != 0.0) {
            return Err(DemError::invalid(
                "chain.precompression",
                "setting both a gap and a precompression is ambiguous: give a precompression (static force) with \
                 gap = 0, or a negative gap (initial overlap) without precompression",
            ));
        }
        if f0 > 0.0
            && (self.left_wall == EndWall::None && !matches!(self.excitation, Excitation::Piston { .. })
                || self.right_wall == EndWall::None)
        {
            return Err(DemError::invalid(
                "chain.left_wall",
                "a precompressed chain needs walls at both ends to hold it (left_wall/right_wall = \"fixed\" or \"auto\")",
            ));
        }
        let v = self.excitation.speed();
        if !v.is_finite() {
            return Err(DemError::invalid(
                "striker.velocity",
                format!("{v} m/s; it must be finite"),
            ));
        }
        if let Excitation::Striker { mass_kg: Some(m), .. } = self.excitation
            && !(m.is_finite() && m > 0.0)
        {
            return Err(DemError::invalid(
                "striker.mass",
                format!("{m} kg; it must be > 0 or \"bead\""),
            ));
        }
        Ok(())
    }

    /// The longest automatic step at which the excitation (striker or piston) moves at most
    /// [`crate::system::AUTO_STEP_TRAVEL`] of the smallest radius per step [s] (infinite
    /// at rest): a fast striker shrinks the step instead of passing through the chain.
    pub fn travel_step_s(&self) -> f64 {
        let r_min = self.radii.iter().copied().fold(f64::INFINITY, f64::min);
        crate::system::travel_step_s(r_min, self.excitation.speed())
    }

    /// True when the chain starts compressed (precompression or any overlap).
    pub fn is_compressed(&self) -> bool {
        self.precompression_n > 0.0 || self.gaps.iter().any(|g| *g < 0.0)
    }

    /// Places beads and walls and returns the builder and the layout.
    pub fn build(
        &self,
        dt: f64,
        integrator: Integrator,
    ) -> Result<(SystemBuilder<1>, ChainLayout), DemError> {
        self.validate()?;
        let n = self.count();
        let mut b = SystemBuilder::<1>::new();
        for s in &self.species {
            b.add_species(s.clone());
        }
        let masses: Vec<f64> = (0..n)
            .map(|i| {
                let striker = match (i, self.excitation) {
                    (0, Excitation::Striker { mass_kg: Some(m), .. }) => Some(m),
                    _ => None,
                };
                striker.or(self.masses[i]).unwrap_or_else(|| {
                    let s = &self.species[self.bead_species[i] as usize];
                    s.material.density_kg_m3 * s.shape.volume(self.radii[i])
                })
            })
            .collect();
        let has_left =
            self.left_wall == EndWall::Fixed || matches!(self.excitation, Excitation::Piston { .. });
        let has_right = self.right_wall == EndWall::Fixed;
        let walls_mat = vec![self.wall_material; 2];
        let laws = ContactLaws::new(self.model, self.restitution, &self.species, &walls_mat)?;
        let pair_coeff: Vec<PairCoeff> = (0..n - 1)
            .map(|i| {
                laws.pair(
                    self.bead_species[i],
                    self.radii[i],
                    masses[i],
                    self.bead_species[i + 1],
                    self.radii[i + 1],
                    masses[i + 1],
                )
            })
            .collect();
        // static overlaps: from the precompression force, or from the gaps
        let (static_overlap, static_force): (Vec<f64>, Vec<f64>) = if self.precompression_n > 0.0 {
            pair_coeff
                .iter()
                .map(|c| (overlap_for_force(c, self.precompression_n), self.precompression_n))
                .unzip()
        } else {
            pair_coeff
                .iter()
                .zip(&self.gaps)
                .map(|(c, g)| (-g, force_for_overlap(c, -g)))
                .unzip()
        };
        let mut x0 = Vec::with_capacity(n);
        let mut x = 0.0;
        for i in 0..n {
            if i > 0 {
                x += self.radii[i - 1] + self.radii[i] - static_overlap[i - 1];
            }
            x0.push(x);
        }
        let left_force = static_force.first().copied().unwrap_or(0.0).max(0.0);
        let right_force = static_force.last().copied().unwrap_or(0.0).max(0.0);
        let mut left_wall = None;
        let mut right_wall = None;
        let mut wall_index = 0;
        if has_left {
            let c = laws.wall(0, self.bead_species[0], self.radii[0], masses[0]);
            // compressed: the static overlap of the end force; open: the chain's end gap
            let ov = overlap_for_force(&c, left_force) - self.gaps.first().copied().unwrap_or(0.0).max(0.0);
            let motion = match self.excitation {
                Excitation::Piston { velocity_m_per_s } => WallMotion::Velocity {
                    velocity: [velocity_m_per_s],
                },
                _ => WallMotion::Fixed,
            };
            let w = Wall::new(
                "left",
                [x0[0] - self.radii[0] + ov],
                [-1.0],
                motion,
                self.wall_material,
            )?;
            b.add_wall(w);
            left_wall = Some(wall_index);
            wall_index += 1;
        }
        if has_right {
            let c = laws.wall(
                wall_index,
                self.bead_species[n - 1],
                self.radii[n - 1],
                masses[n - 1],
            );
            let ov = overlap_for_force(&c, right_force) - self.gaps.last().copied().unwrap_or(0.0).max(0.0);
            let w = Wall::new(
                "right",
                [x0[n - 1] + self.radii[n - 1] - ov],
                [1.0],
                WallMotion::Fixed,
                self.wall_material,
            )?;
            b.add_wall(w);
            right_wall = Some(wall_index);
        }
        for i in 0..n {
            let v = match (i, self.excitation) {
                (0, Excitation::Striker { velocity_m_per_s, .. }) => velocity_m_per_s,
                _ => 0.0,
            };
            b.add_particle([x0[i]], [v], self.radii[i], self.bead_species[i], Some(masses[i]));
        }
        let r_min = self.radii.iter().copied().fold(f64::INFINITY, f64::min);
        b.dt(dt)
            .integrator(integrator)
            .contact(self.model, self.restitution)
            .skin(0.5 * r_min)
            .record_contacts(true);
        Ok((
            b,
            ChainLayout {
                x0,
                static_overlap,
                static_force,
                pair_coeff,
                masses,
                left_wall,
                right_wall,
            },
        ))
    }

    /// Builds the system directly.
    pub fn system(&self, dt: f64, integrator: Integrator) -> Result<(System<1>, ChainLayout), DemError> {
        let (b, layout) = self.build(dt, integrator)?;
        Ok((b.build()?, layout))
    }
}

/// Overlap at which a contact carries force `f` [N] (elastic part; the law's
/// [`crate::contact::NormalLaw::overlap_at_force`]).
pub fn overlap_for_force(c: &PairCoeff, f: f64) -> f64 {
    if f <= 0.0 {
        return 0.0;
    }
    c.overlap_at_force(f)
}

/// Elastic force at overlap `delta` [m] (0 for a gap).
pub fn force_for_overlap(c: &PairCoeff, delta: f64) -> f64 {
    if delta <= 0.0 {
        return 0.0;
    }
    c.force(delta)
}

/// Linearised stiffness dF/dδ at overlap `delta` [N/m].
pub fn tangent_stiffness(c: &PairCoeff, delta: f64) -> f64 {
    c.tangent_stiffness(delta)
}
