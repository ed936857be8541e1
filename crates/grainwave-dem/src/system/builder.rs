//! Assembling and checking a [`System`].
use super::{EnergyLedger, System};
use crate::contact::damping::DampingRule;
use crate::contact::tangential::{Rolling, TangentialModel, VelocityArm};
use crate::contact::{ContactLaws, NormalModel};
use crate::forces::frictional::History;
use crate::forces::{ContactRecord, ForceTotals};
use crate::neighbor::NeighborList;
use crate::particles::MAX_PARTICLE_ID;
use crate::{DemError, Gravity, Integrator, Material, Particles, SimBox, Species, Wall};

/// Builds a [`System`].
#[derive(Debug, Clone)]
pub struct SystemBuilder<const D: usize> {
    particles: Particles<D>,
    species: Vec<Species>,
    walls: Vec<Wall<D>>,
    simbox: SimBox<D>,
    gravity: Gravity<D>,
    dt: f64,
    integrator: Integrator,
    model: NormalModel,
    restitution: f64,
    tangential: TangentialModel,
    rolling: Option<Rolling>,
    velocity_arm: VelocityArm,
    damping_rule: DampingRule,
    numerical_damping: f64,
    skin: Option<f64>,
    record_contacts: bool,
    /// the id the next added particle gets: one past the largest so far
    next_tag: u64,
    /// the slot of the last particle added, while it keeps the id it was given
    last_auto: Option<usize>,
    /// the last this many particles are ghosts of another rank (`crate::domain`)
    ghosts: usize,
}

impl<const D: usize> Default for SystemBuilder<D> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const D: usize> SystemBuilder<D> {
    /// An empty builder: Hertz, elastic, frictionless, velocity Verlet, open box, no gravity.
    pub fn new() -> Self {
        SystemBuilder {
            particles: Particles::new(),
            species: Vec::new(),
            walls: Vec::new(),
            simbox: SimBox::open(),
            gravity: Gravity::default(),
            dt: 0.0,
            integrator: Integrator::VelocityVerlet,
            model: NormalModel::Hertz,
            restitution: 1.0,
            tangential: TangentialModel::None,
            rolling: None,
            velocity_arm: VelocityArm::ContactPoint,
            damping_rule: DampingRule::Calibrated,
            numerical_damping: 0.0,
            skin: None,
            record_contacts: false,
            next_tag: 0,
            last_auto: None,
            ghosts: 0,
        }
    }

    /// Marks the last `n` particles added as ghosts: copies of particles that another rank
    /// of a decomposed run owns ([`crate::domain`]). Ghosts pair only with the particles
    /// before them, touch no wall, keep the input order (no Hilbert sort) and count half of
    /// each contact's energy; the caller overwrites their state from their owners after
    /// every step.
    pub fn ghosts(&mut self, n: usize) -> &mut Self {
        self.ghosts = n;
        self
    }

    /// Takes the particles out, leaving a builder of everything else (species, laws, walls,
    /// box, clock): the blueprint of a decomposed run's local systems ([`crate::domain`]).
    pub fn take_particles(&mut self) -> Particles<D> {
        self.next_tag = 0;
        self.last_auto = None;
        std::mem::take(&mut self.particles)
    }

    /// The Verlet skin [m], if set (else 0.2 · the smallest radius at the build).
    pub fn skin_m(&self) -> Option<f64> {
        self.skin
    }

    /// The walls.
    pub fn walls(&self) -> &[Wall<D>] {
        &self.walls
    }

    /// The gravity.
    pub fn gravity_ref(&self) -> &Gravity<D> {
        &self.gravity
    }

    /// The time step [s] (0 until set).
    pub fn dt_s(&self) -> f64 {
        self.dt
    }

    /// Adds a species and returns its index.
    pub fn add_species(&mut self, s: Species) -> u16 {
        self.species.push(s);
        (self.species.len() - 1) as u16
    }

    /// Adds a particle of species `s`; `mass` overrides the mass from shape and density.
    /// Its id is one past the largest id so far (0, 1, 2, … when no id is set).
    pub fn add_particle(
        &mut self,
        pos: [f64; D],
        vel: [f64; D],
        radius: f64,
        s: u16,
        mass: Option<f64>,
    ) -> usize {
        let m = mass.unwrap_or_else(|| {
            let sp = &self.species[s as usize];
            sp.material.density_kg_m3 * sp.shape.volume(radius)
        });
        let k = self.particles.push(pos, vel, radius, m, s);
        self.particles.set_tag(k, self.next_tag);
        self.next_tag = self.next_tag.saturating_add(1);
        self.last_auto = Some(k);
        k
    }

    /// Gives particle `i` the id `tag` (e.g. a state file's `id` column); later particles
    /// without one count on from the largest id. Ids must be unique and at most
    /// [`MAX_PARTICLE_ID`]: [`SystemBuilder::build`] checks.
    pub fn set_particle_id(&mut self, i: usize, tag: u64) -> &mut Self {
        if self.last_auto.take() == Some(i) {
            // the id just given to it is free again
            self.next_tag -= 1;
        }
        self.particles.set_tag(i, tag);
        self.next_tag = self.next_tag.max(tag.saturating_add(1));
        self
    }

    /// Holds particle `i` fixed (it feels no force and does not move).
    pub fn fix_particle(&mut self, i: usize) -> &mut Self {
        self.particles.inv_mass[i] = 0.0;
        self
    }

    /// Adds a wall.
    pub fn add_wall(&mut self, w: Wall<D>) -> &mut Self {
        self.walls.push(w);
        self
    }

    /// Sets the box.
    pub fn simbox(&mut self, b: SimBox<D>) -> &mut Self {
        self.simbox = b;
        self
    }

    /// Sets a constant gravity [m/s²].
    pub fn gravity(&mut self, g: [f64; D]) -> &mut Self {
        self.gravity = Gravity::Constant(g);
        self
    }

    /// Sets gravity, constant or a table in time.
    pub fn gravity_profile(&mut self, g: Gravity<D>) -> &mut Self {
        self.gravity = g;
        self
    }

    /// Sets the time step [s].
    pub fn dt(&mut self, dt: f64) -> &mut Self {
        self.dt = dt;
        self
    }

    /// Sets the integrator.
    pub fn integrator(&mut self, i: Integrator) -> &mut Self {
        self.integrator = i;
        self
    }

    /// Sets the normal model and restitution.
    pub fn contact(&mut self, model: NormalModel, restitution: f64) -> &mut Self {
        self.model = model;
        self.restitution = restitution;
        self
    }

    /// Sets the tangential law and rolling resistance (both need rotation, switched on).
    pub fn tangential(&mut self, t: TangentialModel, rolling: Option<Rolling>) -> &mut Self {
        self.tangential = t;
        self.rolling = rolling;
        self
    }

    /// Sets the lever arm of the rotational part of the contact's relative velocity
    /// (default [`VelocityArm::ContactPoint`]; [`VelocityArm::Radius`] matches LAMMPS).
    pub fn velocity_arm(&mut self, arm: VelocityArm) -> &mut Self {
        self.velocity_arm = arm;
        self
    }

    /// Sets how the restitution becomes the dashpot coefficient (default
    /// [`DampingRule::Calibrated`]; [`DampingRule::LammpsTsuji`] matches LAMMPS's `damping tsuji`).
    pub fn damping_rule(&mut self, rule: DampingRule) -> &mut Self {
        self.damping_rule = rule;
        self
    }

    /// Cundall's local non-viscous damping α (preparation runs only: it absorbs waves).
    pub fn numerical_damping(&mut self, alpha: f64) -> &mut Self {
        self.numerical_damping = alpha;
        self
    }

    /// Sets the Verlet skin [m] (default: 0.2 × the smallest radius).
    pub fn skin(&mut self, skin: f64) -> &mut Self {
        self.skin = Some(skin);
        self
    }

    /// Records every contact's overlap and force each step (for contact events).
    pub fn record_contacts(&mut self, on: bool) -> &mut Self {
        self.record_contacts = on;
        self
    }

    /// The particles added so far.
    pub fn particles(&self) -> &Particles<D> {
        &self.particles
    }

    /// The particles added so far, mutable (to set velocities or rotation before the build).
    pub fn particles_mut(&mut self) -> &mut Particles<D> {
        self.last_auto = None;
        &mut self.particles
    }

    /// The species table.
    pub fn species(&self) -> &[Species] {
        &self.species
    }

    /// The walls added so far, mutable (to carry a prepared system's walls over).
    pub fn walls_mut(&mut self) -> &mut Vec<Wall<D>> {
        &mut self.walls
    }

    /// The box.
    pub fn simbox_ref(&self) -> &SimBox<D> {
        &self.simbox
    }

    fn check_particles(&self) -> Result<(), DemError> {
        let p = &self.particles;
        if p.is_empty() {
            return Err(DemError::invalid("particles", "the system has no particles"));
        }
        if let Some((tag, a, b)) = p.duplicate_tag() {
            return Err(DemError::invalid(
                "particle ids",
                format!(
                    "id {tag} is given to two particles (input positions {a} and {b}, counting from 0): ids must be unique"
                ),
            ));
        }
        if let Some(i) = p.tag.iter().position(|&t| t > MAX_PARTICLE_ID) {
            return Err(DemError::invalid(
                "particle ids",
                format!(
                    "id {} is too large: ids are whole numbers from 0 to {MAX_PARTICLE_ID}",
                    p.tag[i]
                ),
            ));
        }
        for i in 0..p.len() {
            let r = p.radius[i];
            if !(r.is_finite() && r > 0.0) {
                return Err(DemError::invalid(
                    format!("particle {} radius", p.tag[i]),
                    format!("{r} m; it must be > 0"),
                ));
            }
            if !(p.mass[i] > 0.0 && p.mass[i].is_finite()) {
                return Err(DemError::invalid(
                    format!("particle {} mass", p.tag[i]),
                    format!("{} kg; it must be > 0", p.mass[i]),
                ));
            }
            let x = p.position(i);
            if x.iter().chain(p.velocity(i).iter()).any(|v| !v.is_finite()) {
                return Err(DemError::invalid(
                    format!("particle {}", p.tag[i]),
                    "position and velocity must be finite",
                ));
            }
            if !self.simbox.contains(&x) {
                return Err(DemError::invalid(
                    format!("particle {}", p.tag[i]),
                    format!(
                        "position {x:?} m lies outside the box {:?}..{:?}",
                        self.simbox.lo, self.simbox.hi
                    ),
                ));
            }
            for w in &self.walls {
                if w.distance(&x) <= 0.0 {
                    return Err(DemError::invalid(
                        format!("particle {}", p.tag[i]),
                        format!("its centre {x:?} m lies outside wall `{}`", w.name),
                    ));
                }
            }
            if p.species[i] as usize >= self.species.len() {
                return Err(DemError::invalid(
                    format!("particle {}", p.tag[i]),
                    "unknown species index",
                ));
            }
        }
        Ok(())
    }

    fn check_walls(&self) -> Result<(), DemError> {
        // two walls facing each other with no room between them enclose nothing
        for (a, wa) in self.walls.iter().enumerate() {
            for wb in &self.walls[a + 1..] {
                let dot: f64 = (0..D).map(|c| wa.normal[c] * wb.normal[c]).sum();
                if dot < -1.0 + 1e-12 {
                    // parallel, facing: the gap is the distance of wb's point inside wa
                    let gap = wa.distance(&wb.point);
                    if gap <= 0.0 {
                        return Err(DemError::invalid(
                            format!("{}.point", wb.name),
                            format!(
                                "walls `{}` and `{}` face each other but overlap (the gap between them is {gap:.3e} m); \
                                 move their points apart",
                                wa.name, wb.name
                            ),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// Checks everything, builds the neighbour lists and evaluates the initial forces.
    pub fn build(self) -> Result<System<D>, DemError> {
        self.check_particles()?;
        self.check_walls()?;
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(DemError::invalid(
                "simulation.timestep",
                format!("{} s; it must be > 0", self.dt),
            ));
        }
        self.gravity.validate()?;
        let nd = self.numerical_damping;
        if !(nd.is_finite() && (0.0..1.0).contains(&nd)) {
            return Err(DemError::invalid(
                "simulation.numerical_damping",
                format!("{nd}; it must lie in [0, 1)"),
            ));
        }
        if D == 1 && (self.tangential.is_active() || self.rolling.is_some()) {
            return Err(DemError::invalid(
                "contact.tangential",
                "a 1-D chain has no tangential direction: use dimension 2 or 3 for friction and rolling",
            ));
        }
        let wall_materials: Vec<Option<Material>> = self.walls.iter().map(|w| w.material).collect();
        let laws = ContactLaws::new(self.model, self.restitution, &self.species, &wall_materials)?
            .with_tangential(self.tangential, self.rolling)?
            .with_velocity_arm(self.velocity_arm)
            .with_damping_rule(self.damping_rule)?;
        let mut particles = self.particles;
        let skin = self.skin.unwrap_or(0.2 * particles.min_radius());
        if !(skin.is_finite() && skin > 0.0) {
            return Err(DemError::invalid(
                "neighbor.skin",
                format!("{skin} m; it must be > 0"),
            ));
        }
        if laws.needs_rotation() && particles.rot.is_none() {
            let factors: Vec<f64> = particles
                .species
                .iter()
                .map(|&s| self.species[s as usize].shape.inertia_factor())
                .collect();
            particles.enable_rotation(|i| factors[i]);
        }
        let fixed = (0..particles.len())
            .filter(|&i| particles.inv_mass[i] == 0.0)
            .collect();
        let r_min = particles.min_radius();
        let nwalls = self.walls.len();
        if self.ghosts > particles.len() {
            return Err(DemError::invalid(
                "ghosts",
                format!("{} ghosts among {} particles", self.ghosts, particles.len()),
            ));
        }
        let mut neighbors = NeighborList::new(skin);
        if self.ghosts > 0 {
            neighbors.owned = Some(particles.len() - self.ghosts);
        }
        let mut sys = System {
            particles,
            species: self.species,
            walls: self.walls,
            simbox: self.simbox,
            gravity: self.gravity,
            dt: self.dt,
            integrator: self.integrator,
            time: 0.0,
            step_count: 0,
            numerical_damping: nd,
            history: laws.tangential().is_active().then(History::default),
            friction_ws: Default::default(),
            frictional_lanes: true,
            wall_history: if laws.tangential().is_active() {
                vec![History::default(); nwalls]
            } else {
                Vec::new()
            },
            dashpot: History::default(),
            wall_dashpot: Vec::new(),
            laws,
            neighbors,
            record: self.record_contacts.then(ContactRecord::default),
            totals: ForceTotals::default(),
            kinetic_j: 0.0,
            ledger: EnergyLedger::default(),
            fixed,
            pair_map: None,
            wall_maps: None,
            disp_bound: 0.0,
            wall_bound: 0.0,
            r_min,
            team: Default::default(),
            ke_groups: Vec::new(),
            ahead: None,
            setup_forces: false,
        };
        sys.rebuild()?;
        sys.pair_map = None;
        sys.wall_maps = None;
        sys.compute_setup_forces();
        if let Some((i, w)) = sys.totals.escaped {
            return Err(DemError::invalid(
                format!("particle {}", sys.particles.tag[i]),
                format!("lies outside wall `{}`", sys.walls[w].name),
            ));
        }
        sys.kinetic_j = sys.particles.kinetic_energy() + sys.particles.rotational_energy();
        sys.ledger.initial_j = sys.total_energy();
        Ok(sys)
    }
}
