//! `grainwave bench`: throughput benchmarks.
use grainwave_sim::bench;

/// Arguments of `grainwave bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub which: Which,
}

/// The benchmarks.
#[derive(clap::Subcommand, Debug)]
pub enum Which {
    /// The thesis's Hertz chain struck at 1 m/s, with arrivals, contact events and energy
    /// measured every step (default: 100 beads, dt = 1e-6 s, 60,000 steps).
    Chain {
        /// number of beads
        #[arg(long, default_value_t = 100, value_parser = crate::cmd::flags::count2)]
        beads: usize,
        /// number of steps
        #[arg(long, default_value_t = 60_000, value_parser = crate::cmd::flags::count_u64)]
        steps: u64,
        /// time step [s]
        #[arg(long, default_value_t = 1e-6, value_parser = crate::cmd::flags::positive)]
        dt: f64,
        /// repetitions (the best is reported)
        #[arg(long, default_value_t = 3, value_parser = crate::cmd::flags::count)]
        repeat: usize,
        /// print JSON
        #[arg(long)]
        json: bool,
    },
    /// A dense packing of Hertz spheres read from a state file (`x,y,z,r,vx,vy,vz` with a
    /// `# box L periodic, rho R` comment line), with the material, box and step of the
    /// LAMMPS deck `../shared/bench/packing/in.packing` by default: frictionless and elastic
    /// unless --friction, --restitution, --tangential-damping or --rolling say otherwise.
    Packing(PackingArgs),
}

/// Arguments of `grainwave bench packing`.
#[derive(clap::Args, Debug)]
pub struct PackingArgs {
    /// the state file, e.g. ../shared/bench/packing/packing.csv
    pub file: std::path::PathBuf,
    /// number of steps
    #[arg(long, default_value_t = 500, value_parser = crate::cmd::flags::count_u64)]
    pub steps: u64,
    /// worker threads (1 = serial)
    #[arg(long, default_value_t = 1, value_parser = crate::cmd::flags::count)]
    pub threads: usize,
    /// repetitions (the file is reloaded each time; the fastest is reported)
    #[arg(long, default_value_t = 1, value_parser = crate::cmd::flags::count)]
    pub repeat: usize,
    /// Young's modulus E [Pa]
    #[arg(long, default_value_t = 63e9, value_parser = crate::cmd::flags::positive)]
    pub young_modulus: f64,
    /// Poisson ratio ν
    #[arg(long, default_value_t = 0.23, value_parser = crate::cmd::flags::poisson_ratio)]
    pub poisson_ratio: f64,
    /// density ρ [kg/m³] (default: the file's `rho`, else 2500)
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub density: Option<f64>,
    /// side of the cube [m] (default: the file's `box`)
    #[arg(long = "box", value_parser = crate::cmd::flags::positive)]
    pub box_m: Option<f64>,
    /// time step [s]
    #[arg(long, default_value_t = 1e-8, value_parser = crate::cmd::flags::positive)]
    pub dt: f64,
    /// Verlet skin [m]
    #[arg(long, default_value_t = 3e-4, value_parser = crate::cmd::flags::positive)]
    pub skin: f64,
    /// Coulomb friction coefficient μ of the Mindlin tangential law (0: frictionless)
    #[arg(long, default_value_t = 0.0, value_parser = crate::cmd::flags::non_negative)]
    pub friction: f64,
    /// normal coefficient of restitution e, 0 < e ≤ 1 (1: elastic)
    #[arg(long, default_value_t = 1.0, value_parser = crate::cmd::flags::fraction)]
    pub restitution: f64,
    /// tangential dashpot as a fraction of the normal one (needs --friction)
    #[arg(long, default_value_t = 0.0, value_parser = crate::cmd::flags::non_negative)]
    pub tangential_damping: f64,
    /// rolling resistance μ_r (needs --friction)
    #[arg(long, default_value_t = 0.0, value_parser = crate::cmd::flags::non_negative)]
    pub rolling: f64,
    /// lever arm of the rotational relative velocity: contact_point (R − δ/2, the torque's
    /// arm) or radius (R, as LAMMPS's pair granular, to match its decks)
    #[arg(long, default_value = "contact_point", value_parser = velocity_arm)]
    pub velocity_arm: grainwave_dem::contact::tangential::VelocityArm,
    /// how --restitution becomes the dashpot coefficient: calibrated (the rebound has
    /// restitution e) or lammps_tsuji (LAMMPS's damping tsuji α(e), to match its decks)
    #[arg(long, default_value = "calibrated", value_parser = damping_rule)]
    pub damping_rule: grainwave_dem::contact::damping::DampingRule,
    /// evaluate the frictional contacts pair by pair instead of on vector lanes (the same
    /// numbers to the bit; for comparing the two loops)
    #[arg(long)]
    pub pair_by_pair: bool,
    /// print JSON
    #[arg(long)]
    pub json: bool,
}

/// Whether `command` runs decomposed over MPI ranks when started by `mpirun` (in a build
/// with the `mpi` feature): `bench packing`.
pub fn on_ranks(args: &Args) -> bool {
    matches!(args.which, Which::Packing(_))
}

/// Runs the command.
pub fn run(args: Args) -> miette::Result<()> {
    match args.which {
        Which::Packing(a) => packing(a),
        Which::Chain {
            beads,
            steps,
            dt,
            repeat,
            json,
        } => {
            if beads < 2 {
                miette::bail!("--beads must be at least 2");
            }
            let mut results = Vec::new();
            for measure in [true, false] {
                let best = (0..repeat.max(1))
                    .map(|_| bench::chain(beads, steps, dt, measure))
                    .collect::<Result<Vec<_>, _>>()?
                    .into_iter()
                    .max_by(|a, b| {
                        a.particle_steps_per_second
                            .total_cmp(&b.particle_steps_per_second)
                    })
                    .expect("at least one repetition");
                results.push(best);
            }
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&results).expect("serialisable")
                );
            } else {
                println!(
                    "grainwave bench chain: {beads} Hertz beads, {steps} steps of {dt:e} s (best of {repeat})"
                );
                for r in &results {
                    println!(
                        "  {:<22} {:>8.4} s  {:>7.1} M particle-steps/s  drift {:.1e}{}",
                        if r.measured {
                            "with wave measures"
                        } else {
                            "engine only"
                        },
                        r.wall_seconds,
                        r.particle_steps_per_second / 1e6,
                        r.energy_drift,
                        r.speed_m_per_s
                            .map(|v| format!("  V = {v:.4} m/s"))
                            .unwrap_or_default()
                    );
                }
            }
            Ok(())
        }
    }
}

fn packing(a: PackingArgs) -> miette::Result<()> {
    if a.threads == 0 {
        miette::bail!("--threads must be at least 1");
    }
    if a.steps == 0 {
        miette::bail!("--steps must be at least 1");
    }
    for (name, v) in [
        ("--dt", a.dt),
        ("--skin", a.skin),
        ("--young-modulus", a.young_modulus),
    ] {
        if !(v.is_finite() && v > 0.0) {
            miette::bail!("{name} = {v}; it must be a finite number > 0");
        }
    }
    let opt = bench::PackingOptions {
        young_modulus_pa: a.young_modulus,
        poisson_ratio: a.poisson_ratio,
        density_kg_m3: a.density,
        box_m: a.box_m,
        timestep_s: a.dt,
        skin_m: a.skin,
        steps: a.steps,
        friction: a.friction,
        restitution: a.restitution,
        tangential_damping_ratio: a.tangential_damping,
        rolling_friction: a.rolling,
        velocity_arm: a.velocity_arm,
        damping_rule: a.damping_rule,
        pair_by_pair: a.pair_by_pair,
    };
    opt.validate().map_err(|m| miette::miette!("{m}"))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads)
        .build()
        .map_err(|e| miette::miette!("cannot start {} threads: {e}", a.threads))?;
    if super::ranks::launched_ranks(|v| std::env::var(v).ok()).is_some() {
        // MPI is called from this (the main) thread: the threads of each rank are rayon's
        // global pool
        drop(pool);
        rayon::ThreadPoolBuilder::new()
            .num_threads(a.threads)
            .build_global()
            .map_err(|e| miette::miette!("cannot start {} threads: {e}", a.threads))?;
        return packing_on_ranks(&a, &opt);
    }
    let mut best: Option<bench::PackingBench> = None;
    for _ in 0..a.repeat.max(1) {
        let r = pool.install(|| bench::packing(&a.file, &opt))?;
        if best
            .as_ref()
            .is_none_or(|b| r.particle_steps_per_second > b.particle_steps_per_second)
        {
            best = Some(r);
        }
    }
    let r = best.expect("at least one repetition");
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r).expect("serialisable"));
        return Ok(());
    }
    println!(
        "grainwave bench packing: {} ({} spheres, {} pairs, {} in contact), {} steps of {:e} s, {} thread{}{}",
        r.file,
        r.particles,
        r.pairs,
        r.contacts,
        r.steps,
        r.timestep_s,
        r.threads,
        if r.threads == 1 { "" } else { "s" },
        if a.repeat > 1 {
            format!(" (best of {})", a.repeat)
        } else {
            String::new()
        }
    );
    if opt.is_frictional_or_damped() {
        println!(
            "  contact               Hertz, Mindlin μ = {}, restitution {} ({}), tangential damping {}, rolling {}, velocity arm {}",
            r.friction,
            r.restitution,
            r.damping_rule,
            r.tangential_damping_ratio,
            r.rolling_friction,
            r.velocity_arm
        );
    } else {
        println!("  contact               Hertz, frictionless, elastic");
    }
    println!(
        "  particle-steps/s      {:.4e}  ({:.3} s for the steps; load {:.2} s, build {:.2} s)",
        r.particle_steps_per_second, r.wall_seconds, r.load_seconds, r.build_seconds
    );
    if let (Some(c), Some(pc)) = (r.cpu_seconds, r.particle_steps_per_cpu_second_per_thread) {
        println!("  CPU time              {c:.3} s  ({pc:.4e} particle-steps per CPU-second per thread)");
    }
    println!("  neighbour rebuilds    {}", r.neighbor_rebuilds);
    if opt.friction != 0.0 {
        println!(
            "  frictional loop       {} ({} contacts on lanes)",
            if a.pair_by_pair {
                "pair by pair"
            } else {
                "vector lanes"
            },
            r.frictional_lane_contacts
        );
    }
    println!(
        "  kinetic energy        {:.8e} J translational (initial {:.8e} J), {:.8e} J rotational",
        r.kinetic_energy_j, r.kinetic_energy_initial_j, r.rotational_energy_j
    );
    if r.dissipated_energy_j != 0.0 {
        println!("  dissipated            {:.8e} J", r.dissipated_energy_j);
    }
    println!("  relative energy error {:.3e}", r.relative_energy_error);
    match (r.peak_rss_bytes, r.peak_rss_bytes_per_particle) {
        (Some(b), Some(pp)) => println!(
            "  peak RSS              {:.1} MiB ({pp:.0} bytes/particle; engine {:.0} bytes/particle)",
            b as f64 / 1048576.0,
            r.engine_bytes as f64 / r.particles as f64
        ),
        _ => println!(
            "  engine memory         {:.0} bytes/particle",
            r.engine_bytes as f64 / r.particles as f64
        ),
    }
    Ok(())
}

fn damping_rule(s: &str) -> Result<grainwave_dem::contact::damping::DampingRule, String> {
    grainwave_dem::contact::damping::DampingRule::parse(s).map_err(|e| e.to_string())
}

fn velocity_arm(s: &str) -> Result<grainwave_dem::contact::tangential::VelocityArm, String> {
    grainwave_dem::contact::tangential::VelocityArm::parse(s).map_err(|e| e.to_string())
}

/// `bench packing` under `mpirun`: the packing decomposed over the ranks, reported by rank 0.
#[cfg(feature = "mpi")]
fn packing_on_ranks(a: &PackingArgs, opt: &bench::PackingOptions) -> miette::Result<()> {
    use grainwave_dem::domain::Comm;
    let comm = grainwave_mpi::MpiComm::init().ok_or_else(|| miette::miette!("MPI was initialised twice"))?;
    let r = match grainwave_sim::bench_ranks::packing_ranks(&a.file, opt, &comm) {
        Ok(r) => r,
        Err(e) => {
            // every rank fails together (bad input reads the same everywhere; a failing step
            // stops every rank at that step): each prints its message, then all exit
            // one write, so that the ranks' lines do not interleave
            let line = format!("error (rank {}): {}\n", comm.rank(), miette::Report::new(e));
            let _ = std::io::Write::write_all(&mut std::io::stderr(), line.as_bytes());
            comm.sum(&mut [0.0]);
            std::process::exit(1);
        }
    };
    let Some(r) = r else { return Ok(()) };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r).expect("serialisable"));
        return Ok(());
    }
    println!(
        "grainwave bench packing: {} ({} spheres), {} steps of {:e} s, {} MPI ranks × {} thread{}",
        r.file,
        r.particles,
        r.steps,
        r.timestep_s,
        r.ranks,
        r.threads_per_rank,
        if r.threads_per_rank == 1 { "" } else { "s" }
    );
    println!(
        "  particle-steps/s      {:.4e}  ({:.3} s for the steps; load {:.2} s, share-out {:.2} s)",
        r.particle_steps_per_second, r.wall_seconds, r.load_seconds, r.build_seconds
    );
    println!(
        "  slabs along axis {}    particles per rank {:?}, ghosts {:?}, waited {:?} s",
        r.slab_axis,
        r.rank_particles,
        r.rank_ghosts,
        r.rank_waited_s
            .iter()
            .map(|w| (w * 1000.0).round() / 1000.0)
            .collect::<Vec<_>>()
    );
    println!(
        "  share-outs            {} ({} particles changed rank)",
        r.share_outs, r.migrated
    );
    println!(
        "  kinetic energy        {:.8e} J translational, {:.8e} J rotational",
        r.kinetic_energy_j, r.rotational_energy_j
    );
    println!(
        "  elastic energy        {:.8e} J; dissipated {:.8e} J; energy error {:.3e}",
        r.elastic_energy_j, r.dissipated_energy_j, r.relative_energy_error
    );
    Ok(())
}

#[cfg(not(feature = "mpi"))]
fn packing_on_ranks(_: &PackingArgs, _: &bench::PackingOptions) -> miette::Result<()> {
    // refused before (cmd::ranks::refuse_several_ranks)
    super::ranks::refuse_several_ranks()
}
