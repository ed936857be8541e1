//! Throughput benchmarks (`grainwave bench`): the reference chain with every wave measure on.
use grainwave_dem::chain::{ChainSpec, EndWall, Excitation};
use grainwave_dem::contact::NormalModel;
use grainwave_dem::measure::{Arrivals, ContactEvents, EnergyMonitor};
use grainwave_dem::{Integrator, Material, Shape, Species};
use serde::Serialize;

/// Result of a chain benchmark.
#[derive(Debug, Clone, Serialize)]
pub struct ChainBench {
    /// beads
    pub beads: usize,
    /// steps
    pub steps: u64,
    /// time step [s]
    pub timestep_s: f64,
    /// whether arrivals, contact events and energy were measured every step
    pub measured: bool,
    /// wall time of the stepping loop [s]
    pub wall_seconds: f64,
    /// beads × steps / wall seconds
    pub particle_steps_per_second: f64,
    /// neighbour-list builds
    pub neighbor_builds: u64,
    /// relative energy error at the end
    pub energy_drift: f64,
    /// measured wave speed over the middle of the chain [m/s] (a physics check)
    pub speed_m_per_s: Option<f64>,
}

/// The thesis's chain (physics.md §3) with `beads` beads, struck at 1 m/s.
pub fn reference_chain(beads: usize) -> ChainSpec {
    let mat = Material {
        young_modulus_pa: 1.4e6,
        poisson_ratio: 0.4,
        density_kg_m3: 800.0,
    };
    ChainSpec {
        species: vec![Species {
            name: "bead".into(),
            shape: Shape::Sphere,
            material: mat,
        }],
        bead_species: vec![0; beads],
        radii: vec![3e-3; beads],
        masses: vec![None; beads],
        gaps: vec![0.0; beads.saturating_sub(1)],
        precompression_n: 0.0,
        left_wall: EndWall::None,
        right_wall: EndWall::None,
        wall_material: None,
        model: NormalModel::Hertz,
        restitution: 1.0,
        excitation: Excitation::Striker {
            velocity_m_per_s: 1.0,
            mass_kg: None,
        },
    }
}

/// Runs `steps` steps of `dt` on the reference chain, with or without the wave measures.
pub fn chain(beads: usize, steps: u64, dt: f64, measure: bool) -> Result<ChainBench, crate::RunError> {
    let spec = reference_chain(beads);
    let (mut b, layout) = spec.build(dt, Integrator::VelocityVerlet)?;
    b.record_contacts(measure);
    let mut sys = b.build()?;
    let mut arrivals = Arrivals::new(&sys, [1.0], 0.01);
    let mut events = ContactEvents::new(&sys);
    let mut energy = EnergyMonitor::new(&sys);
    let start = std::time::Instant::now();
    if measure {
        for _ in 0..steps {
            sys.step()?;
            arrivals.observe(&sys);
            events.observe(&sys);
            energy.observe(&sys);
        }
    } else {
        for _ in 0..steps {
            sys.step()?;
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let (a, e) = (beads / 5, beads * 4 / 5);
    let speed = if measure && e > a + 2 {
        let t: Option<Vec<f64>> = (a..e).map(|i| arrivals.peak_s[i]).collect();
        t.and_then(|t| grainwave_dem::measure::fit::line(&t, &layout.x0[a..e]))
            .map(|f| f.slope)
    } else {
        None
    };
    Ok(ChainBench {
        beads,
        steps,
        timestep_s: dt,
        measured: measure,
        wall_seconds: wall,
        particle_steps_per_second: beads as f64 * steps as f64 / wall,
        neighbor_builds: sys.neighbors().builds,
        energy_drift: if measure {
            energy.max_relative_drift(&sys)
        } else {
            sys.energy_error() / sys.ledger().initial_j
        },
        speed_m_per_s: speed,
    })
}

/// Settings of the packing benchmark: the material, box and step of the LAMMPS deck
/// `../shared/bench/packing/in.packing` by default.
#[derive(Debug, Clone, Serialize)]
pub struct PackingOptions {
    /// Young's modulus E [Pa]
    pub young_modulus_pa: f64,
    /// Poisson ratio ν
    pub poisson_ratio: f64,
    /// density ρ [kg/m³]; `None`: the file's `rho`, else 2500
    pub density_kg_m3: Option<f64>,
    /// cube side [m]; `None`: the file's `box`
    pub box_m: Option<f64>,
    /// time step [s]
    pub timestep_s: f64,
    /// Verlet skin [m]
    pub skin_m: f64,
    /// steps to run
    pub steps: u64,
    /// Coulomb friction coefficient μ of the Mindlin tangential law (0: frictionless, no
    /// tangential forces, the dense Hertz kernel)
    pub friction: f64,
    /// normal coefficient of restitution e (1: elastic), calibrated as `contact.restitution`
    pub restitution: f64,
    /// tangential dashpot as a fraction of the normal dashpot coefficient (LAMMPS's
    /// `x_gamma_t` of `tangential mindlin`)
    pub tangential_damping_ratio: f64,
    /// rolling resistance μ_r (`contact.rolling`; grainwave's regularised constant torque
    /// with ω₀ = 1 rad/s, not LAMMPS's `rolling sds`)
    pub rolling_friction: f64,
    /// lever arm of the rotational relative velocity (`contact_point`, grainwave's default,
    /// or `radius`, LAMMPS's `pair granular`)
    pub velocity_arm: grainwave_dem::contact::tangential::VelocityArm,
    /// how the restitution becomes the dashpot coefficient (`calibrated`, grainwave's, or
    /// `lammps_tsuji`, LAMMPS's `damping tsuji` α(e))
    pub damping_rule: grainwave_dem::contact::damping::DampingRule,
    /// evaluate the frictional contacts pair by pair instead of on vector lanes (the same
    /// numbers; for comparing the two loops)
    pub pair_by_pair: bool,
}

impl PackingOptions {
    /// Whether the contact has friction, damping or rolling resistance (anything but the
    /// frictionless elastic deck).
    pub fn is_frictional_or_damped(&self) -> bool {
        self.friction != 0.0
            || self.restitution != 1.0
            || self.tangential_damping_ratio != 0.0
            || self.rolling_friction != 0.0
    }

    /// Checks the contact settings; the error names the option and what is valid.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(format!(
                "--friction = {}; it must be a finite number ≥ 0",
                self.friction
            ));
        }
        if !(self.restitution > 0.0 && self.restitution <= 1.0) {
            return Err(format!(
                "--restitution = {}; it must lie in (0, 1]",
                self.restitution
            ));
        }
        if !(self.tangential_damping_ratio.is_finite() && self.tangential_damping_ratio >= 0.0) {
            return Err(format!(
                "--tangential-damping = {}; it must be a finite number ≥ 0",
                self.tangential_damping_ratio
            ));
        }
        if !(self.rolling_friction.is_finite() && self.rolling_friction >= 0.0) {
            return Err(format!(
                "--rolling = {}; it must be a finite number ≥ 0",
                self.rolling_friction
            ));
        }
        if self.damping_rule != Default::default() && self.restitution == 1.0 {
            return Err(format!(
                "--damping-rule {} sets the dashpot of a damped contact: give --restitution < 1 too",
                self.damping_rule.name()
            ));
        }
        if self.friction == 0.0 && self.pair_by_pair {
            return Err(
                "--pair-by-pair chooses the loop of frictional contacts: give --friction > 0 too".into(),
            );
        }
        if self.friction == 0.0 && (self.tangential_damping_ratio != 0.0 || self.rolling_friction != 0.0) {
            return Err(
                "--tangential-damping and --rolling act through the tangential law: give --friction > 0 too"
                    .into(),
            );
        }
        Ok(())
    }
}

impl Default for PackingOptions {
    fn default() -> Self {
        PackingOptions {
            young_modulus_pa: 63e9,
            poisson_ratio: 0.23,
            density_kg_m3: None,
            box_m: None,
            timestep_s: 1e-8,
            skin_m: 3e-4,
            steps: 500,
            friction: 0.0,
            restitution: 1.0,
            tangential_damping_ratio: 0.0,
            rolling_friction: 0.0,
            velocity_arm: Default::default(),
            damping_rule: Default::default(),
            pair_by_pair: false,
        }
    }
}

/// Result of a packing benchmark.
#[derive(Debug, Clone, Serialize)]
pub struct PackingBench {
    /// the state file
    pub file: String,
    /// spheres
    pub particles: usize,
    /// pairs in the neighbour list after the build
    pub pairs: usize,
    /// pairs in contact after the build
    pub contacts: usize,
    /// steps run
    pub steps: u64,
    /// rayon threads
    pub threads: usize,
    /// time step [s]
    pub timestep_s: f64,
    /// cube side used [m]
    pub box_m: f64,
    /// whether the box is periodic
    pub periodic: bool,
    /// density used [kg/m³]
    pub density_kg_m3: f64,
    /// friction coefficient μ (0: frictionless)
    pub friction: f64,
    /// normal coefficient of restitution
    pub restitution: f64,
    /// tangential dashpot / normal dashpot
    pub tangential_damping_ratio: f64,
    /// rolling resistance μ_r
    pub rolling_friction: f64,
    /// lever arm of the rotational relative velocity (`contact_point` or `radius`)
    pub velocity_arm: String,
    /// how the restitution became the dashpot coefficient (`calibrated` or `lammps_tsuji`)
    pub damping_rule: String,
    /// reading the file [s]
    pub load_seconds: f64,
    /// building the system (ordering, neighbour list, first forces) [s]
    pub build_seconds: f64,
    /// wall time of the stepping loop [s]
    pub wall_seconds: f64,
    /// particles × steps / wall seconds
    pub particle_steps_per_second: f64,
    /// CPU time of all threads during the steps [s], if known
    pub cpu_seconds: Option<f64>,
    /// particles × steps / (CPU seconds / threads): the throughput had every thread had a
    /// core to itself (on a loaded machine, an upper bound of what the wall time would show)
    pub particle_steps_per_cpu_second_per_thread: Option<f64>,
    /// neighbour-list builds during the steps (the initial build not counted)
    pub neighbor_rebuilds: u64,
    /// pair evaluations per step (every pair of the half list is evaluated once)
    pub pair_evaluations_per_step: usize,
    /// steps that ended with the next step's first Verlet half in the same pass
    /// ([`grainwave_dem::System::advance`]; steps − 1 on the dense kernel without walls)
    pub joined_steps: u64,
    /// chunks of the pair kernel (one on one thread)
    pub kernel_chunks: usize,
    /// pairs whose partners lie in different chunks (the partner's ghost takes the force)
    pub cross_chunk_pairs: usize,
    /// ghost records of the chunks (distinct partners in later chunks)
    pub ghosts: usize,
    /// touching frictional contacts evaluated on vector lanes during the steps (0 pair by
    /// pair, or without friction)
    pub frictional_lane_contacts: u64,
    /// translational kinetic energy Σ ½ m v² before the first step [J]
    pub kinetic_energy_initial_j: f64,
    /// translational kinetic energy Σ ½ m v² after the last step [J] (LAMMPS's `ke`)
    pub kinetic_energy_j: f64,
    /// rotational kinetic energy Σ ½ I ω² after the last step [J] (LAMMPS's `compute
    /// erotate/sphere`; 0 without friction)
    pub rotational_energy_j: f64,
    /// elastic energy after the last step (normal and tangential springs) [J]
    pub elastic_energy_j: f64,
    /// energy dissipated by the dashpots and by sliding during the steps [J]
    pub dissipated_energy_j: f64,
    /// |E − E₀ + D| / |E₀| after the last step (E = kinetic (translational and rotational)
    /// + elastic, D the dissipated energy)
    pub relative_energy_error: f64,
    /// bytes the engine holds (particles, neighbour lists, kernel buffers)
    pub engine_bytes: usize,
    /// peak resident memory of the process [bytes] (Linux: VmHWM), if known
    pub peak_rss_bytes: Option<u64>,
    /// peak resident memory per particle [bytes]
    pub peak_rss_bytes_per_particle: Option<f64>,
}

/// CPU time used so far by all threads of the process [s] (Linux: the sum of
/// `/proc/self/task/*/schedstat`), if known. On a shared machine the wall time includes
/// waiting for a core; this does not.
pub fn process_cpu_seconds() -> Option<f64> {
    let mut ns: u64 = 0;
    for e in std::fs::read_dir("/proc/self/task").ok()? {
        let p = e.ok()?.path().join("schedstat");
        let s = std::fs::read_to_string(p).ok()?;
        ns += s.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(ns as f64 * 1e-9)
}

/// The process's peak resident memory (`VmHWM` of `/proc/self/status`) [bytes].
pub fn peak_rss_bytes() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// What [`packing_builder`] read besides the system.
pub(crate) struct PackingMeta {
    pub file: String,
    pub load_seconds: f64,
    pub periodic: bool,
    pub box_m: f64,
    pub density_kg_m3: f64,
}

/// The benchmark's system, not yet built, from the packing `path` and `opt`.
pub(crate) fn packing_builder(
    path: &std::path::Path,
    opt: &PackingOptions,
) -> Result<(grainwave_dem::SystemBuilder<3>, PackingMeta), crate::RunError> {
    use grainwave_dem::contact::tangential::{Rolling, TangentialModel};
    use grainwave_dem::{SimBox, SystemBuilder};
    opt.validate()
        .map_err(|m| grainwave_dem::DemError::invalid("bench packing", m))?;
    let t0 = std::time::Instant::now();
    let state = grainwave_io::benchfile::read(path)?;
    let load_seconds = t0.elapsed().as_secs_f64();
    let l = opt.box_m.unwrap_or(state.box_m);
    let rho = opt.density_kg_m3.or(state.density_kg_m3).unwrap_or(2500.0);
    let mut b = SystemBuilder::<3>::new();
    let s = b.add_species(Species {
        name: "glass".into(),
        shape: Shape::Sphere,
        material: Material {
            young_modulus_pa: opt.young_modulus_pa,
            poisson_ratio: opt.poisson_ratio,
            density_kg_m3: rho,
        },
    });
    for i in 0..state.len() {
        b.add_particle(
            [state.pos[0][i], state.pos[1][i], state.pos[2][i]],
            [state.vel[0][i], state.vel[1][i], state.vel[2][i]],
            state.radius[i],
            s,
            None,
        );
    }
    let periodic = state.periodic;
    let file = path.display().to_string();
    drop(state);
    b.simbox(SimBox::new([0.0; 3], [l; 3], [periodic; 3])?)
        .dt(opt.timestep_s)
        .skin(opt.skin_m)
        .contact(NormalModel::Hertz, opt.restitution)
        .integrator(Integrator::VelocityVerlet)
        .velocity_arm(opt.velocity_arm)
        .damping_rule(opt.damping_rule);
    if opt.friction > 0.0 {
        b.tangential(
            TangentialModel::Mindlin {
                friction: opt.friction,
                damping_ratio: opt.tangential_damping_ratio,
            },
            (opt.rolling_friction > 0.0).then_some(Rolling {
                coefficient: opt.rolling_friction,
                omega0: 1.0,
            }),
        );
    }
    Ok((
        b,
        PackingMeta {
            file,
            load_seconds,
            periodic,
            box_m: l,
            density_kg_m3: rho,
        },
    ))
}

/// Loads the packing `path`, runs `opt.steps` Hertz steps (frictionless and elastic by
/// default; Mindlin friction, restitution damping and rolling resistance as `opt` says) on
/// the current rayon pool and reports the throughput and the physics (kinetic energies,
/// energy balance).
pub fn packing(path: &std::path::Path, opt: &PackingOptions) -> Result<PackingBench, crate::RunError> {
    let (b, meta) = packing_builder(path, opt)?;
    let PackingMeta {
        file,
        load_seconds,
        periodic,
        box_m: l,
        density_kg_m3: rho,
    } = meta;
    let t1 = std::time::Instant::now();
    let mut sys = b.build()?;
    sys.set_frictional_lanes(!opt.pair_by_pair);
    let build_seconds = t1.elapsed().as_secs_f64();
    let n = sys.particles.len();
    let pairs = sys.neighbors().pairs.len();
    let contacts = sys.contact_count();
    let builds0 = sys.neighbors().builds;
    let lanes0 = sys.frictional_lane_contacts();
    let ke0 = sys.particles.kinetic_energy();
    let cpu0 = process_cpu_seconds();
    let start = std::time::Instant::now();
    // only the end state is looked at (as LAMMPS's `thermo` at the last step)
    sys.advance(opt.steps)?;
    let wall = start.elapsed().as_secs_f64();
    let cpu = cpu0.zip(process_cpu_seconds()).map(|(a, b)| b - a);
    let threads = rayon::current_num_threads();
    let peak = peak_rss_bytes();
    Ok(PackingBench {
        file,
        particles: n,
        pairs,
        contacts,
        steps: opt.steps,
        threads,
        timestep_s: opt.timestep_s,
        box_m: l,
        periodic,
        density_kg_m3: rho,
        friction: opt.friction,
        restitution: opt.restitution,
        tangential_damping_ratio: opt.tangential_damping_ratio,
        rolling_friction: opt.rolling_friction,
        velocity_arm: opt.velocity_arm.name().to_string(),
        damping_rule: opt.damping_rule.name().to_string(),
        load_seconds,
        build_seconds,
        wall_seconds: wall,
        particle_steps_per_second: n as f64 * opt.steps as f64 / wall,
        cpu_seconds: cpu,
        particle_steps_per_cpu_second_per_thread: cpu
            .filter(|c| *c > 0.0)
            .map(|c| n as f64 * opt.steps as f64 / (c / threads as f64)),
        neighbor_rebuilds: sys.neighbors().builds - builds0,
        pair_evaluations_per_step: sys.neighbors().pairs.len(),
        joined_steps: sys.neighbors().dense().joined_passes(),
        kernel_chunks: sys.neighbors().dense().chunk_count(),
        cross_chunk_pairs: sys.neighbors().dense().remote_pairs(),
        ghosts: sys.neighbors().dense().ghosts(),
        frictional_lane_contacts: sys.frictional_lane_contacts() - lanes0,
        kinetic_energy_initial_j: ke0,
        kinetic_energy_j: sys.particles.kinetic_energy(),
        rotational_energy_j: sys.particles.rotational_energy(),
        elastic_energy_j: sys.elastic_energy(),
        dissipated_energy_j: sys.ledger().dissipated_j,
        relative_energy_error: sys.energy_error() / sys.ledger().initial_j.abs(),
        engine_bytes: sys.memory_bytes(),
        peak_rss_bytes: peak,
        peak_rss_bytes_per_particle: peak.map(|p| p as f64 / n as f64),
    })
}
