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
        "Time step, or \"auto\": the smaller of the binary contact time at the excitation speed and the period 2π/ω of the stiffest static contact, divided by `timestep_divisor`. A step above a fifth of the contact time is refused unless `--force`."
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
        "\"hertz\": spheres F = (4/3)E*√R*δ^{3/2}, cylinders the linearised line contact k = πE*L/4; \"linear\": F = kδ."
    ),
    k!(
        "contact.stiffness",
        "N/m",
        "\"material\"",
        "Linear law: \"material\" (cylinders: k = πE*L/4) or a pair stiffness between two identical beads (each bead is then a spring of 2k; a bead on a rigid wall has 2k). Spheres with the linear law need a number."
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
        "Write ParaView frames (`frames.pvd` + `vtk/frame_NNNNN.vtp`)."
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
    k!("walls.point", "m", "required", "A point on the plane."),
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
        "Extra constant force on a free wall (weights on a top plate)."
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
        "A CSV state file (header row: x, y, z, r, vx, vy, vz, species, fixed; # comments), relative to the scenario."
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
        "Accelerometer: the particle's id (0-based, in file or list order)."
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
];

/// `docs/scenario.md`, generated from [`KEYS`].
pub fn markdown() -> String {
    let mut out = String::from(
        "# Scenario keys\n\n<!-- generated from crates/grainwave-io/src/scenario/keys.rs; a test keeps it current: \
         regenerate with `GRAINWAVE_UPDATE_DOCS=1 cargo test -p grainwave-io scenario_doc` -->\n\n\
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
