//! The documented key table: every scenario key with its unit, default and meaning.
//! `docs/scenario.md` is generated from it ([`markdown`]); tests check that it covers every
//! key the schema accepts and that the committed document is current.

/// One documented key.
#[derive(Debug, Clone, Copy)]
pub struct KeyDoc {
    /// dotted path (`NAME` for user-chosen names)
    pub key: &'static str,
    /// unit, or "—"
    pub unit: &'static str,
    /// default, or "required"
    pub default: &'static str,
    /// meaning and accepted values
    pub doc: &'static str,
}

macro_rules! k {
    ($key:literal, $unit:literal, $default:literal, $doc:literal) => {
        KeyDoc {
            key: $key,
            unit: $unit,
            default: $default,
            doc: $doc,
        }
    };
}

/// Every key, grouped by section.
pub const KEYS: &[KeyDoc] = &[
    k!(
        "simulation.dimension",
        "—",
        "1",
        "Spatial dimension. 1 = a chain along x."
    ),
    k!(
        "simulation.integrator",
        "—",
        "\"velocity-verlet\"",
        "\"velocity-verlet\" (thesis eqs. 2.10–2.11) or \"euler\" (forward Euler, thesis eqs. 2.3–2.4)."
    ),
    k!(
        "simulation.timestep",
        "s",
        "\"auto\"",
        "Time step, or \"auto\": the smaller of the binary contact time at the excitation speed and the period 2π/ω of the stiffest static contact, divided by `timestep_divisor`, and at most the time in which the excitation speed covers a hundredth of the smallest radius. A step above a fifth of the contact time is refused unless `--force`; a step in which any particle moves more than a tenth of its radius stops the run."
    ),
    k!(
        "simulation.timestep_divisor",
        "—",
        "50",
        "Divisor of the automatic time step (≥ 5)."
    ),
    k!(
        "simulation.duration",
        "s",
        "\"auto\"",
        "Simulated time, or \"auto\": the time the theoretical wave needs to cross the chain, times 1.3, plus two contact times."
    ),
    k!(
        "simulation.seed",
        "—",
        "0",
        "Seed of every random choice (e.g. random gaps without their own seed)."
    ),
    k!(
        "material.young_modulus",
        "Pa",
        "required",
        "Young's modulus E of the single material (> 0)."
    ),
    k!(
        "material.poisson_ratio",
        "—",
        "required",
        "Poisson ratio ν, in (−1, 0.5]."
    ),
    k!("material.density", "kg/m³", "required", "Density ρ (> 0)."),
    k!(
        "materials.NAME.young_modulus",
        "Pa",
        "required",
        "Young's modulus of material NAME; materials are referenced by name."
    ),
    k!(
        "materials.NAME.poisson_ratio",
        "—",
        "required",
        "Poisson ratio of material NAME."
    ),
    k!(
        "materials.NAME.density",
        "kg/m³",
        "required",
        "Density of material NAME."
    ),
    k!(
        "chain.count",
        "—",
        "required",
        "Number of beads (≥ 2). Bead 0 is struck."
    ),
    k!(
        "chain.shape",
        "—",
        "\"sphere\"",
        "\"sphere\", or \"cylinder\" (a disk of length `length` in line contact with its neighbours)."
    ),
    k!(
        "chain.radius",
        "m",
        "required",
        "Bead radius, or a list with one radius per bead."
    ),
    k!(
        "chain.length",
        "m",
        "none",
        "Cylinder length (thickness); cylinders only."
    ),
    k!(
        "chain.gap",
        "m",
        "0",
        "Surface-to-surface distance d between neighbours (negative = initial overlap): a number, a list with one value per pair, or `{ mean, spread, distribution, seed }`."
    ),
    k!("chain.gap.mean", "m", "required", "Random gaps: mean."),
    k!(
        "chain.gap.spread",
        "m",
        "required",
        "Random gaps: half-width (uniform) or standard deviation (normal)."
    ),
    k!(
        "chain.gap.distribution",
        "—",
        "\"uniform\"",
        "Random gaps: \"uniform\" or \"normal\"."
    ),
    k!("chain.gap.seed", "—", "simulation.seed", "Random gaps: seed."),
    k!(
        "chain.precompression",
        "N",
        "0",
        "Static force F₀ pressing the chain together; walls are placed so that the wall force is F₀. Not together with a negative gap."
    ),
    k!(
        "chain.left_wall",
        "—",
        "\"auto\"",
        "\"auto\" (fixed when the chain starts compressed, else none), \"none\" or \"fixed\". With a [piston] the left wall is the piston."
    ),
    k!(
        "chain.right_wall",
        "—",
        "\"auto\"",
        "Like `left_wall`, at the far end."
    ),
    k!(
        "chain.material",
        "—",
        "[material]",
        "Material name from [materials.NAME], or a list with one name per bead."
    ),
    k!(
        "chain.wall_material",
        "—",
        "rigid",
        "Material name of the walls; by default walls are rigid (E* = E/(1−ν²) of the bead)."
    ),
    k!(
        "chain.mass",
        "kg",
        "from shape and density",
        "Mass per bead, overriding shape and density: one value or a list per bead."
    ),
    k!(
        "chain.taper",
        "—",
        "none",
        "Tapered chain: bead i has radius `radius`·taper^i."
    ),
    k!(
        "chain.dimer.radius",
        "m",
        "none",
        "Dimer chain: radius of the odd beads (1, 3, 5, …)."
    ),
    k!(
        "chain.dimer.material",
        "—",
        "none",
        "Dimer chain: material name of the odd beads."
    ),
    k!(
        "chain.dimer.mass",
        "kg",
        "none",
        "Dimer chain: mass of the odd beads."
    ),
    k!(
        "contact.model",
        "—",
        "\"hertz\"",
        "\"hertz\": spheres F = (4/3)E*√R*δ^{3/2}, cylinders the linearised line contact k = πE*L/4; \"hertz-cylinder-log\": as \"hertz\", but cylinders touch each other and walls with the logarithmic line law δ = (P'/(πE*))[ln(4R₁/b) + ln(4R₂/b) − 1] (physics.md §1; elastic only: `contact.restitution` must be 1; walls are rigid flats, no wall material); \"linear\": F = kδ; \"power-law\": F = kδⁿ for every pair with `contact.stiffness` k and `contact.exponent` n (1 linear, 1.5 Hertz, 2 cone; a bead on a rigid wall has 2ⁿk; theory.md, the power law). The valid names are the engine's law registry (`grainwave_dem::contact::registry::LAWS`). The summary names the model (`contact_model`)."
    ),
    k!(
        "contact.stiffness",
        "N/m",
        "\"material\"",
        "Linear law: \"material\" (cylinders: k = πE*L/4) or a pair stiffness between two identical beads (each bead is then a spring of 2k; a bead on a rigid wall has 2k). Spheres with the linear law need a number. Power law: k in N/mⁿ (required)."
    ),
    k!(
        "contact.exponent",
        "—",
        "none",
        "Power law only: the exponent n of F = kδⁿ, 1 ≤ n ≤ 4 (required with contact.model = \"power-law\", an error with any other law)."
    ),
    k!(
        "contact.restitution",
        "—",
        "1",
        "Restitution coefficient e in (0, 1]. Below 1 a dashpot is added (linear: γδ̇; Hertz: Tsuji α√(m*k)δ^{1/4}δ̇), calibrated so that a binary collision with the force clamped at ≥ 0 gives this e."
    ),
    k!(
        "striker.velocity",
        "m/s",
        "required",
        "Initial speed of bead 0 towards the chain (> 0). Alternative to [piston]."
    ),
    k!(
        "striker.mass",
        "kg",
        "\"bead\"",
        "\"bead\" (bead 0 keeps its mass) or the striker's mass."
    ),
    k!(
        "piston.velocity",
        "m/s",
        "required",
        "The left wall moves into the chain at this speed from t = 0 (> 0). Alternative to [striker]."
    ),
    k!(
        "measure.window",
        "—",
        "\"auto\"",
        "[first, end): 0-based bead indices, end exclusive, over which wave speeds and amplitudes are fitted; \"auto\" = from 20 beads after the impact to 10 before the far end (shorter chains: the middle half, with a warning)."
    ),
    k!(
        "measure.arrival_threshold",
        "—",
        "0.01",
        "Arrival = first time |v| exceeds this fraction of the excitation speed, in (0, 1)."
    ),
    k!(
        "measure.front_level",
        "—",
        "0.5",
        "A front whose velocity only rises (a shock behind a piston) has no peak: its speed is fitted to the crossings of this fraction of the excitation speed, in (0, 1]."
    ),
    k!(
        "output.interval",
        "s",
        "\"auto\"",
        "Sampling interval of the time series (rounded to whole steps); \"auto\" = about `frames` samples."
    ),
    k!(
        "output.frames",
        "—",
        "2000",
        "Number of time-series samples when `interval` is \"auto\" (≥ 2)."
    ),
    k!(
        "output.vtk",
        "—",
        "true",
        "Write ParaView frames (`vtk/frame.pvd` + `vtk/frame_NNNNNN.vtp`, six digits)."
    ),
    k!(
        "output.vtk_frames",
        "—",
        "200",
        "Most ParaView frames written, evenly spaced over the samples."
    ),
    k!(
        "output.csv",
        "—",
        "\"auto\"",
        "Also write the time series as CSV; \"auto\" = when particles × samples ≤ 200,000."
    ),
    k!(
        "output.network",
        "—",
        "false",
        "2-D/3-D: write the contact force network at `vtk_frames` frames (`network/contacts_NNNNN.csv`, the input of `grainwave photoelastic render`, and VTK lines)."
    ),
    k!("output.plots", "—", "true", "Write plots (PNG and SVG)."),
    k!(
        "output.profiles",
        "—",
        "\"auto\"",
        "Bead indices whose velocity profiles are plotted; \"auto\" = five across the window."
    ),
    k!(
        "simulation.numerical_damping",
        "—",
        "0",
        "Cundall's local damping α in [0, 1): each force component loses α|F| against the velocity. For preparation runs only: runs that measure a wave refuse it."
    ),
    k!(
        "contact.tangential",
        "—",
        "\"none\"",
        "\"none\" (frictionless) or \"mindlin\": Mindlin stiffness k_t = 8G*a with the history stored as a force (rotated and rescaled with the contact), Coulomb cap μF_n. 2-D/3-D only."
    ),
    k!(
        "contact.friction",
        "—",
        "0",
        "Coulomb friction coefficient μ ≥ 0 (needs tangential = \"mindlin\")."
    ),
    k!(
        "contact.tangential_damping",
        "—",
        "0",
        "Tangential dashpot as a fraction of the normal dashpot coefficient (≥ 0)."
    ),
    k!(
        "contact.rolling",
        "—",
        "0",
        "Rolling resistance μ_r ≥ 0: a torque μ_r R* F_n opposing the relative rolling (0 = none)."
    ),
    k!(
        "contact.rolling_omega0",
        "rad/s",
        "1",
        "Below this relative angular speed the rolling torque ramps linearly to zero (no chatter at rest)."
    ),
    k!(
        "contact.velocity_arm",
        "—",
        "\"contact_point\"",
        "Lever arm of the rotational part of the relative velocity at a contact: \"contact_point\" (R − δ/2, the torque's arm; the contact force's power is exactly the kinetic energy it changes) or \"radius\" (R, as LAMMPS's pair granular, whose torque uses R − δ/2: use it to match a LAMMPS deck). Acts only with friction."
    ),
    k!(
        "contact.damping_rule",
        "—",
        "\"calibrated\"",
        "How `contact.restitution` e becomes the dashpot coefficient: \"calibrated\" (per law, so that a binary collision with the clamped law rebounds with e exactly) or \"lammps_tsuji\" (LAMMPS's `damping tsuji` prefactor α(e) = 1.2728 − 4.2783e + … + 4.8218e⁶ for every law, and LAMMPS's sliding rule: a sliding spring keeps the tangential dashpot's share; with `limit_damping` in the LAMMPS deck the two codes agree to 1e-9; e = 0.8 then rebounds with 0.858). 2-D and 3-D packings; needs `contact.restitution` < 1."
    ),
    k!(
        "species.name",
        "—",
        "required",
        "[[species]]: name, referenced by particles and state files."
    ),
    k!(
        "species.shape",
        "—",
        "\"sphere\"",
        "\"sphere\", or \"cylinder\"/\"disk\" (axis normal to the plane; 2-D only)."
    ),
    k!(
        "species.material",
        "—",
        "[material]",
        "Material name from [materials.NAME]."
    ),
    k!(
        "species.radius",
        "m",
        "none",
        "Radius of the species' particles that do not give their own."
    ),
    k!("species.length", "m", "none", "Cylinder/disk length (thickness)."),
    k!("box.lo", "m", "origin", "Lower corner of the box."),
    k!(
        "box.size",
        "m",
        "required",
        "Edge lengths (upper corner = lo + size)."
    ),
    k!(
        "box.periodic",
        "—",
        "all false",
        "Periodic flag per axis (minimum image; the box must be at least twice the neighbour cutoff)."
    ),
    k!(
        "box.walls",
        "—",
        "false",
        "Put fixed walls on every non-periodic face of the box."
    ),
    k!("walls.name", "—", "walls.N", "[[walls]]: name used in outputs."),
    k!("walls.point", "m", "required (or face)", "A point on the plane."),
    k!(
        "walls.face",
        "—",
        "none",
        "Instead of point and normal: a face of the box, \"x_lo\", \"x_hi\", \"y_lo\", \"y_hi\", \"z_lo\", \"z_hi\" (outward normal), e.g. of the box a state file records (a compressed cell whose size depends on the pressure). The axis must not be periodic."
    ),
    k!(
        "walls.normal",
        "—",
        "required",
        "Outward normal, pointing away from the particles (thesis Appendix D); normalised."
    ),
    k!(
        "walls.kind",
        "—",
        "\"fixed\"",
        "\"fixed\", \"velocity\", \"profile\" (velocity table), \"sine\" (shaker), \"free\" (a body with mass moving along its normal) or \"servo\" (holds a target force)."
    ),
    k!("walls.material", "—", "rigid", "Wall material name."),
    k!(
        "walls.velocity",
        "m/s",
        "required (velocity)",
        "Constant velocity of a \"velocity\" wall (a piston)."
    ),
    k!(
        "walls.profile",
        "s, m/s",
        "required (profile)",
        "Rows [t, vx, vy(, vz)]: the velocity, linear between rows, constant beyond."
    ),
    k!(
        "walls.amplitude",
        "m",
        "required (sine)",
        "Displacement amplitude A of a shaker: A sin(2πft)."
    ),
    k!("walls.frequency", "Hz", "required (sine)", "Shaker frequency f."),
    k!(
        "walls.direction",
        "—",
        "−normal",
        "Shaker displacement direction."
    ),
    k!(
        "walls.mass",
        "kg",
        "required (free)",
        "Mass of a free wall (top plate, dropped weight)."
    ),
    k!(
        "walls.force",
        "N",
        "0",
        "Extra constant force on a free wall (weights on a top plate; a confining pressure × the face area, pointing in, holds a packing at that pressure); its potential −F·x is in the energy ledger."
    ),
    k!(
        "walls.speed",
        "m/s",
        "0",
        "Initial speed of a free wall along its outward normal (negative: moving in)."
    ),
    k!(
        "walls.drop_height",
        "m",
        "none",
        "A free wall starts moving in at √(2gh), as if dropped from height h (needs gravity)."
    ),
    k!(
        "walls.drop_mass",
        "kg",
        "none",
        "With `drop_height`: a weight of this mass falls from that height onto the free wall (of `mass`) and stays on it; the two start at m_d√(2gh)/(m + m_d) (perfectly plastic impact)."
    ),
    k!(
        "walls.target_force",
        "N",
        "required (servo)",
        "Servo: the normal force to hold."
    ),
    k!(
        "walls.target_pressure",
        "Pa",
        "none",
        "Servo: the pressure to hold (with `area`)."
    ),
    k!(
        "walls.area",
        "m²",
        "none",
        "Servo: wall area for `target_pressure` (2-D: length × particle thickness)."
    ),
    k!(
        "walls.gain",
        "m/(s·N)",
        "\"auto\"",
        "Servo gain: wall speed = gain × (force − target); \"auto\" = alpha/(k_w Δt), k_w the wall's summed contact stiffness."
    ),
    k!(
        "walls.alpha",
        "—",
        "0.002",
        "Servo: fraction of the force error closed per step with the automatic gain."
    ),
    k!("walls.max_speed", "m/s", "0.1", "Servo: largest wall speed."),
    k!(
        "gravity.vector",
        "m/s²",
        "none",
        "Constant gravitational acceleration."
    ),
    k!(
        "gravity.table",
        "s, m/s²",
        "none",
        "Rows [t, gx, gy(, gz)], linear between rows (a parabolic flight: 1 g → 1.8 g → 0 g); its work is booked instead of a potential."
    ),
    k!(
        "particles.file",
        "—",
        "none",
        "A state file, relative to the scenario, by extension: .csv (header row x, y, z, r, vx, vy, vz, species, fixed; # comments), .npz (NumPy arrays position, radius, velocity, species, ...) or .data (LAMMPS data, atom_style sphere; type k = the k-th species unless the file names them). Without a [box], the box the file records (e.g. a compressed cell) is used. Each particle keeps the id the file gives it (the CSV/.npz `id` column, LAMMPS atom-ID − 1; unique, ≥ 0); without ids they are 0, 1, 2, … in file order (docs/formats.md, \"Particle ids\")."
    ),
    k!(
        "particles.list.species",
        "—",
        "the only species",
        "Explicit particle: species name."
    ),
    k!(
        "particles.list.position",
        "m",
        "required",
        "Explicit particle: position."
    ),
    k!(
        "particles.list.velocity",
        "m/s",
        "0",
        "Explicit particle: velocity."
    ),
    k!(
        "particles.list.radius",
        "m",
        "species radius",
        "Explicit particle: radius."
    ),
    k!(
        "particles.list.fixed",
        "—",
        "false",
        "Explicit particle: held fixed."
    ),
    k!(
        "particles.list.mass",
        "kg",
        "density × volume",
        "Explicit particle: its mass, e.g. an accelerometer's body (mass and size of the real sensor, several grains wide) read by a [[sensors]] accelerometer with `particle`."
    ),
    k!(
        "particles.list.id",
        "—",
        "one past the largest id so far",
        "Explicit particle: its id (a whole number ≥ 0, unique among all particles), the number `sensors.particle` and the outputs name it by. Without one, listed particles count on from the state file's largest id (0, 1, 2, … when there is no file)."
    ),
    k!(
        "prepare.seed",
        "—",
        "simulation.seed",
        "Seed of the preparation's random choices (placement, jitter). The same scenario and seed give the same packing at the same thread count."
    ),
    k!(
        "prepare.lattice.kind",
        "—",
        "required",
        "\"chain\" (along x), \"square\", \"hexagonal\" (2-D), \"simple-cubic\", \"fcc\" (3-D)."
    ),
    k!(
        "prepare.lattice.species",
        "—",
        "the only species",
        "Species of the lattice particles."
    ),
    k!(
        "prepare.lattice.radius",
        "m",
        "species radius",
        "Radius of the lattice particles."
    ),
    k!(
        "prepare.lattice.spacing",
        "m",
        "2 × radius",
        "Nearest-neighbour distance, centre to centre (touching by default)."
    ),
    k!(
        "prepare.lattice.counts",
        "—",
        "as many as fit",
        "Repeats per axis (chain: [n, 1(, 1)]; hexagonal: sites per row, rows; fcc: cubic cells of 4 sites). Default: as many as fit in the [box] (walled axes: inside the faces; periodic axes: tiling the period). Sites outside the box are an error."
    ),
    k!(
        "prepare.lattice.origin",
        "m",
        "box lo + radius",
        "Position of the first site (periodic axes: box lo + spacing/2)."
    ),
    k!(
        "prepare.lattice.jitter",
        "m",
        "0",
        "Uniform random displacement of every coordinate within ± jitter."
    ),
    k!(
        "prepare.mixture.basis",
        "—",
        "\"number\"",
        "What the component fractions share: \"number\", \"volume\" (4/3πR³, e.g. 3 mm and 4 mm beads at equal total volume) or \"area\" (covered area πR², e.g. 6 mm disks and 3 mm spheres covering 70/30)."
    ),
    k!(
        "prepare.mixture.count",
        "—",
        "required (or packing_fraction)",
        "Total number of particles."
    ),
    k!(
        "prepare.mixture.packing_fraction",
        "—",
        "required (or count)",
        "Place particles until they cover this fraction of the region (area fraction in 2-D). Random sequential placement jams near 0.55 (2-D) and 0.38 (3-D): compress for denser states."
    ),
    k!(
        "prepare.mixture.lo",
        "m",
        "box lo",
        "Lower corner of the region the particles are placed in."
    ),
    k!("prepare.mixture.hi", "m", "box hi", "Upper corner of the region."),
    k!(
        "prepare.mixture.gap",
        "m",
        "0",
        "Smallest surface gap between placed particles (and to the faces)."
    ),
    k!(
        "prepare.mixture.max_attempts",
        "—",
        "10000",
        "Tries per particle before the placement fails with a message that the distribution does not fit."
    ),
    k!(
        "prepare.mixture.components.species",
        "—",
        "the only species",
        "Species of a component."
    ),
    k!(
        "prepare.mixture.components.radius",
        "m",
        "species radius",
        "One radius for the component."
    ),
    k!(
        "prepare.mixture.components.radius_min",
        "m",
        "none",
        "Uniform radii: smallest (with radius_max)."
    ),
    k!(
        "prepare.mixture.components.radius_max",
        "m",
        "none",
        "Uniform radii: largest."
    ),
    k!(
        "prepare.mixture.components.radius_mean",
        "m",
        "none",
        "Normal radii, truncated to ±3σ: mean (with radius_std)."
    ),
    k!(
        "prepare.mixture.components.radius_std",
        "m",
        "none",
        "Normal radii: standard deviation."
    ),
    k!(
        "prepare.mixture.components.fraction",
        "—",
        "1",
        "Share of the basis (normalised over the components: 1 and 1 = 50/50)."
    ),
    k!(
        "prepare.steps.kind",
        "—",
        "required",
        "One protocol step, run in order: \"deposit\" (gravity, until at rest), \"minimize\" (FIRE), \"compress\" (to a pressure or packing fraction), \"tap\" (vertical kicks), \"cycle\" (load cycles), \"strain_curve\" (measures the uniaxial stress–strain curve and its Rankine–Hugoniot shocks, then restores the packing)."
    ),
    k!(
        "prepare.steps.threshold",
        "—",
        "1e-6",
        "deposit/tap: at rest when KE/N < threshold · m̄·g·d̄."
    ),
    k!(
        "prepare.steps.damping",
        "—",
        "0.1 (walls: 0.2)",
        "deposit/tap/servo walls: Cundall damping α in [0, 1) during the step (not during the run)."
    ),
    k!(
        "prepare.steps.max_time",
        "s",
        "10",
        "deposit/tap/servo walls: give up (with an error) after this simulated time."
    ),
    k!(
        "prepare.steps.pressure",
        "Pa",
        "none",
        "compress: target pressure tr σ/D (σ_aa for a uniaxial deformation; the wall pressure with `walls`). cycle with walls: the loaded pressure."
    ),
    k!(
        "prepare.steps.reduced_pressure",
        "—",
        "none",
        "compress: target pressure as p/E* (E* of the first species), e.g. 1e-6 for a packing just above jamming."
    ),
    k!(
        "prepare.steps.packing_fraction",
        "—",
        "none",
        "compress: target packing fraction (affine only)."
    ),
    k!(
        "prepare.steps.deformation",
        "—",
        "\"isotropic\"",
        "compress/cycle: \"isotropic\" (every periodic or walled axis) or one axis \"x\", \"y\", \"z\" (uniaxial)."
    ),
    k!(
        "prepare.steps.tolerance",
        "—",
        "0.01",
        "compress: relative tolerance on the pressure (and on wall forces)."
    ),
    k!(
        "prepare.steps.force_tolerance",
        "—",
        "1e-4",
        "minimize/compress/cycle: FIRE converges when the largest residual force ≤ force_tolerance × the typical contact force."
    ),
    k!(
        "prepare.steps.max_steps",
        "—",
        "2000000",
        "minimize/compress/cycle: FIRE step limit."
    ),
    k!(
        "prepare.steps.walls",
        "—",
        "none",
        "compress/cycle: names of walls that compress as servos to the pressure (force = pressure × the cell face), instead of an affine rescaling of the box."
    ),
    k!(
        "prepare.steps.taps",
        "—",
        "required (tap)",
        "tap: number of taps; each kicks every free particle against gravity and settles."
    ),
    k!(
        "prepare.steps.speed",
        "m/s",
        "required (tap); walls: 0.05",
        "tap: kick speed. Servo walls: largest wall speed."
    ),
    k!(
        "prepare.steps.cycles",
        "—",
        "required (cycle)",
        "cycle: number of load cycles (the thesis relaxed its packings with about 20)."
    ),
    k!(
        "prepare.steps.strain",
        "—",
        "required (affine cycle)",
        "cycle without walls: volumetric strain ΔV/V of each compression and release, in (0, 0.5)."
    ),
    k!(
        "prepare.steps.low_pressure",
        "Pa",
        "required (wall cycle)",
        "cycle with walls: the unloaded pressure (below `pressure`)."
    ),
    k!(
        "prepare.steps.strains",
        "—",
        "required (strain_curve) or strain_range",
        "strain_curve: increasing compressive strains ε = 1 − L/L⁰ in (0, 0.5) along `deformation` (x, y or z); each is applied affinely from the unstrained packing and minimised with FIRE."
    ),
    k!(
        "prepare.steps.strain_range",
        "—",
        "none",
        "strain_curve: [first, last] strains, spaced logarithmically over `points` (instead of `strains`)."
    ),
    k!(
        "prepare.steps.points",
        "—",
        "12",
        "strain_curve: number of strains in `strain_range`."
    ),
    k!("sensors.name", "—", "required", "Channel name (unique)."),
    k!(
        "sensors.kind",
        "—",
        "required",
        "\"accelerometer\" (acceleration along `axis` [m/s²] of one particle, or mass-weighted over a region), \"wall_force\" (the normal force on a wall [N]) or \"stress\" (the virial stress of a box region [Pa])."
    ),
    k!(
        "sensors.particle",
        "—",
        "none",
        "Accelerometer: the id of the particle (not its row): the id its state file gives it (`id` column; LAMMPS atom-ID − 1) or `particles.list.id`; without ids, 0-based in input order (file rows, then the list, then generated particles)."
    ),
    k!(
        "sensors.position",
        "m",
        "none",
        "Accelerometer: the particle nearest to this point, or with `radius` the centre of a region."
    ),
    k!(
        "sensors.radius",
        "m",
        "none",
        "Accelerometer over the particles within this distance of `position` (mass-weighted mean, as a buried sensor of that size)."
    ),
    k!(
        "sensors.axis",
        "—",
        "x (accelerometer); the pressure (stress)",
        "Measured direction (normalised): the acceleration component, or the normal stress σ_aa."
    ),
    k!("sensors.wall", "—", "none", "Wall force: the wall's name."),
    k!("sensors.lo", "m", "none", "Stress: lower corner of the region."),
    k!("sensors.hi", "m", "none", "Stress: upper corner of the region."),
    k!(
        "sensors.thickness",
        "m",
        "mean particle thickness",
        "Stress in 2-D: out-of-plane thickness of the region's volume."
    ),
    k!(
        "sensors.rate",
        "Hz",
        "`record.rate`",
        "Sampling rate; sensors of one rate share one record file."
    ),
    k!(
        "sensors.sensitivity",
        "V/unit",
        "none",
        "Sensitivity: the record then holds volts (value × sensitivity), as a real sensor's output."
    ),
    k!(
        "record.rate",
        "Hz",
        "1e6",
        "Acquisition rate of the sensor records (as a PicoScope)."
    ),
    k!(
        "record.trigger_channel",
        "—",
        "the first sensor",
        "Channel whose change from its initial value triggers the record."
    ),
    k!(
        "record.trigger_level",
        "sensor unit",
        "\"auto\"",
        "Trigger level in the sensor's physical unit (before `sensitivity`); \"auto\" = 1 % of the channel's largest excursion. A record that never triggers starts at t = 0, with a warning."
    ),
    k!(
        "record.slope",
        "—",
        "\"rising\"",
        "\"rising\", \"falling\" or \"either\"."
    ),
    k!(
        "record.pre_samples",
        "—",
        "5000",
        "Samples kept before the trigger."
    ),
    k!(
        "record.post_samples",
        "—",
        "20000",
        "Samples kept from the trigger on (fewer when the run ends first)."
    ),
    k!(
        "record.csv",
        "—",
        "true",
        "Also write the PicoScope-layout CSV beside the `.npz` record."
    ),
    k!(
        "front.wall",
        "—",
        "none",
        "Source of the front: a wall; slabs start at its initial plane and run against its normal."
    ),
    k!("front.origin", "m", "none", "Or a point of the source plane."),
    k!(
        "front.direction",
        "—",
        "none",
        "Propagation direction (with `origin`)."
    ),
    k!(
        "front.first",
        "m",
        "0",
        "Distance of the first slab from the source."
    ),
    k!("front.width", "m", "two mean diameters", "Slab width."),
    k!("front.slabs", "—", "as many as fit", "Number of slabs."),
    k!(
        "front.quantity",
        "—",
        "\"speed\"",
        "\"speed\" (slab mean of |v|) or \"stress\" (slab virial stress along the direction)."
    ),
    k!(
        "front.rate",
        "Hz",
        "200 per contact time",
        "Sampling rate of the slab signals."
    ),
    k!(
        "front.threshold",
        "—",
        "0.01",
        "Arrival: the signal's change exceeds this fraction of the excitation speed (speed) or of the largest slab change (stress)."
    ),
    k!(
        "front.method",
        "—",
        "\"auto\"",
        "Times the front speed is fitted to: \"peak\" (each slab's first peak), \"arrival\" (threshold crossing) or \"auto\" (peaks when they line up with distance, else arrivals). A fit counts when its slope is positive, known to 20 % and r² > 0.8; otherwise the summary says there is no clear front."
    ),
    k!(
        "front.window",
        "m",
        "all slabs",
        "[near, far): distances of the slabs the front speed is fitted over."
    ),
    k!(
        "front.stress_strain",
        "—",
        "none",
        "The packing's uniaxial stress–strain curve (the stress_strain.csv a strain_curve step of grainwave prepare writes), relative to the scenario, or \"auto\": `<particles.file without extension>/stress_strain.csv`. With a velocity wall as `front.wall`, the summary's wave.theory_speed_m_per_s is the Rankine–Hugoniot shock speed U = √(Δσ/(ρΔε)), Δε = u_p/U, at the piston speed."
    ),
];

/// `docs/scenario.md`, generated from [`KEYS`].
pub fn markdown() -> String {
    let mut out = String::from(
        "# Scenario keys\n\n<!-- generated from crates/grainwave-sim/src/scenario/keys.rs; a test keeps it current: \
         regenerate with `GRAINWAVE_UPDATE_DOCS=1 cargo test -p grainwave-sim scenario_doc` -->\n\n\
         A scenario is a TOML file. Unknown keys are errors. Every key can be overridden from the command line \
         with `--set KEY=VALUE` (VALUE is read as TOML, else as a string; array entries by index, e.g. \
         `walls.0.velocity=0.5`). SI units throughout.\n",
    );
    let mut section = "";
    for k in KEYS {
        let s = k.key.split('.').next().unwrap_or("");
        if s != section {
            section = s;
            out.push_str(&format!(
                "\n## [{s}]\n\n| key | unit | default | meaning |\n|---|---|---|---|\n"
            ));
        }
        out.push_str(&format!(
            "| `{}` | {} | {} | {} |\n",
            k.key,
            k.unit,
            k.default.replace('|', "\\|"),
            k.doc.replace('|', "\\|")
        ));
    }
    out
}
