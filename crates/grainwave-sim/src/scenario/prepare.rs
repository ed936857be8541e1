//! From `[prepare]` to a prepared packing: [`generate`] places the particles of
//! `[prepare.lattice]` or `[prepare.mixture]` (called by [`super::packing::to_packing`], so
//! every scenario that loads has placed them); [`run_steps`] runs `[[prepare.steps]]` on the
//! built system; [`prepared_packing`] does both and hands back a builder of the prepared
//! state, which is how a `run` scenario prepares before the wave is launched.
//!
//! Every random choice draws from one generator seeded with `prepare.seed` (default
//! `simulation.seed`), in a fixed order: the same scenario and seed give the same packing.
use super::packing::PackingSetup;
pub use super::prepare_plan::check_steps;
use super::prepare_plan::{Plan, plan_step};
use super::schema_prepare::*;
use super::{Loaded, ScenarioError};
use grainwave_dem::prepare::cell::Cell;
use grainwave_dem::prepare::compress::{CompressTarget, compress, compress_walls};
use grainwave_dem::prepare::fire::minimize;
use grainwave_dem::prepare::lattice::{self, LatticeKind, LatticeSpec};
use grainwave_dem::prepare::mixture::{self, Amount, Component, MixtureSpec, RadiusDist, RatioBasis};
use grainwave_dem::prepare::{deposit, random, relax, strain_curve};
use grainwave_dem::{DemError, SimBox, System, SystemBuilder};
use serde::Serialize;

/// What one step did.
#[derive(Debug, Clone, Serialize)]
pub struct StepReport {
    /// `deposit`, `minimize`, `compress`, `tap`, `cycle` or `strain_curve`
    pub kind: String,
    /// the engine's report of the step
    pub report: serde_json::Value,
    /// packing fraction after the step
    pub packing_fraction: f64,
    /// pressure after the step [Pa]
    pub pressure_pa: f64,
    /// time step used by a dynamic step [s] (FIRE picks its own)
    pub timestep_s: f64,
}

/// What the preparation did.
#[derive(Debug, Clone, Serialize)]
pub struct PrepareReport {
    /// the seed of every random choice
    pub seed: u64,
    /// the generated particles (`"400 particles by mixture (...)"`), when any
    pub generated: Option<String>,
    /// every step, in order
    pub steps: Vec<StepReport>,
}

/// The seed of the preparation.
pub fn seed(l: &Loaded) -> u64 {
    l.scenario
        .prepare
        .as_ref()
        .and_then(|p| p.seed)
        .unwrap_or(l.scenario.simulation.seed)
}

pub(super) fn dem(l: &Loaded, key: &str, e: DemError) -> ScenarioError {
    match e {
        DemError::Invalid { what, message } => l.error_at(key, format!("{what}: {message}")),
        other => l.error_at(key, other.to_string()),
    }
}

fn species_of<const D: usize>(
    l: &Loaded,
    b: &SystemBuilder<D>,
    name: Option<&str>,
    key: &str,
) -> Result<u16, ScenarioError> {
    let sp = b.species();
    match name {
        Some(n) => sp
            .iter()
            .position(|s| s.name == n)
            .map(|i| i as u16)
            .ok_or_else(|| {
                let known: Vec<String> = sp.iter().map(|s| format!("\"{}\"", s.name)).collect();
                l.error_at(
                    key,
                    format!("no species named \"{n}\"; the species are {}", known.join(", ")),
                )
            }),
        None if sp.len() == 1 => Ok(0),
        None => Err(l.error_at(key, "several species exist: name one")),
    }
}

pub(super) fn positive(l: &Loaded, key: &str, v: f64, unit: &str) -> Result<f64, ScenarioError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(l.error_at(key, format!("{v} {unit}; it must be > 0")))
    }
}

fn vec_d<const D: usize>(l: &Loaded, key: &str, v: &[f64]) -> Result<[f64; D], ScenarioError> {
    super::schema_packing::vector_of::<D>(v).ok_or_else(|| {
        l.error_at(
            key,
            format!("{} values; this is a {D}-D scenario, so give {D}", v.len()),
        )
    })
}

/// Places the particles of `[prepare.lattice]` / `[prepare.mixture]` into `b` (after the
/// box and any file or listed particles); `radius_of` is each species' default radius.
/// Returns a description, or `None` without either section.
pub fn generate<const D: usize>(
    l: &Loaded,
    b: &mut SystemBuilder<D>,
    radius_of: &[Option<f64>],
) -> Result<Option<String>, ScenarioError> {
    let Some(p) = &l.scenario.prepare else {
        return Ok(None);
    };
    let mut rng = random::seeded(seed(l));
    let bx = *b.simbox_ref();
    let mut out = Vec::new();
    if let Some(lt) = &p.lattice {
        out.push(generate_lattice(l, b, lt, &bx, radius_of, &mut rng)?);
    }
    if let Some(m) = &p.mixture {
        out.push(generate_mixture(l, b, m, &bx, radius_of, &mut rng)?);
    }
    Ok((!out.is_empty()).then(|| out.join(", ")))
}

/// The error of a key a region is needed for, when the box gives none.
fn region_needed(l: &Loaded, key: &str) -> ScenarioError {
    l.error_at(
        key,
        "the particles need a region: give a [box] with a size (or this key)",
    )
}

/// Places the sites of `[prepare.lattice]` (`lt`) in box `bx` into `b`; returns "N particles
/// on a KIND lattice ...".
fn generate_lattice<const D: usize>(
    l: &Loaded,
    b: &mut SystemBuilder<D>,
    lt: &LatticeSection,
    bx: &SimBox<D>,
    radius_of: &[Option<f64>],
    rng: &mut random::PrepRng,
) -> Result<String, ScenarioError> {
    let kind = match lt.kind {
        LatticeName::Chain => LatticeKind::Chain,
        LatticeName::Square => LatticeKind::Square,
        LatticeName::Hexagonal => LatticeKind::Hexagonal,
        LatticeName::SimpleCubic => LatticeKind::SimpleCubic,
        LatticeName::Fcc => LatticeKind::Fcc,
    };
    if !kind.fits_dimension(D) {
        return Err(l.error_at(
            "prepare.lattice.kind",
            format!(
                "a {} lattice does not exist in {D}-D (2-D: chain, square, hexagonal; 3-D: chain, simple-cubic, fcc)",
                kind.name()
            ),
        ));
    }
    let sp = species_of(l, b, lt.species.as_deref(), "prepare.lattice.species")?;
    let r = match lt.radius.or(radius_of[sp as usize]) {
        Some(r) => positive(l, "prepare.lattice.radius", r, "m")?,
        None => {
            return Err(l.error_at(
                "prepare.lattice.radius",
                "give the lattice a radius, or its species a default radius",
            ));
        }
    };
    let spacing = positive(l, "prepare.lattice.spacing", lt.spacing.unwrap_or(2.0 * r), "m")?;
    let finite = (0..D).all(|c| bx.lo[c].is_finite() && bx.hi[c].is_finite());
    let counts: [usize; D] = match &lt.counts {
        Some(v) if v.len() == D => std::array::from_fn(|c| v[c]),
        Some(v) => {
            return Err(l.error_at(
                "prepare.lattice.counts",
                format!(
                    "{} values; give {D} (a chain: [n, 1{}])",
                    v.len(),
                    if D == 3 { ", 1" } else { "" }
                ),
            ));
        }
        None if finite => {
            let extent: [f64; D] = std::array::from_fn(|c| bx.hi[c] - bx.lo[c]);
            LatticeSpec::<D>::counts_to_fill(kind, spacing, r, extent, bx.periodic)
        }
        None => return Err(region_needed(l, "prepare.lattice.counts")),
    };
    let origin: [f64; D] = match &lt.origin {
        Some(v) => vec_d::<D>(l, "prepare.lattice.origin", v)?,
        None if finite => std::array::from_fn(|c| bx.lo[c] + if bx.periodic[c] { 0.5 * spacing } else { r }),
        None => return Err(region_needed(l, "prepare.lattice.origin")),
    };
    let spec = LatticeSpec {
        kind,
        spacing_m: spacing,
        counts,
        origin,
        jitter_m: lt.jitter,
    };
    if spec.is_empty() {
        return Err(l.error_at(
            "prepare.lattice.counts",
            format!(
                "{counts:?}: no site fits; the box is too small for spacing {spacing} m and radius {r} m"
            ),
        ));
    }
    let sites = lattice::sites(&spec, rng).map_err(|e| dem(l, "prepare.lattice", e))?;
    let names = ["x", "y", "z"];
    for s in &sites {
        for c in 0..D {
            let (lo, hi) = if bx.periodic[c] {
                (bx.lo[c], bx.hi[c])
            } else {
                (bx.lo[c] + r, bx.hi[c] - r)
            };
            let tol = lt.jitter.abs() + 1e-12 * spacing;
            if bx.lo[c].is_finite() && (s[c] < lo - tol || s[c] > hi + tol) {
                return Err(l.error_at(
                    "prepare.lattice.counts",
                    format!(
                        "{counts:?} sites of spacing {spacing} m reach {} = {:.6e} m, outside the box {}..{} m: use fewer sites or a larger box",
                        names[c], s[c], bx.lo[c], bx.hi[c]
                    ),
                ));
            }
        }
        b.add_particle(*s, [0.0; D], r, sp, None);
    }
    Ok(format!(
        "{} particles on a {} lattice {counts:?}, spacing {spacing:e} m",
        sites.len(),
        kind.name()
    ))
}

/// Places the particles of `[prepare.mixture]` (`m`) at random in its region (default: box
/// `bx`) around those already in `b`; returns "N particles by random placement ...".
fn generate_mixture<const D: usize>(
    l: &Loaded,
    b: &mut SystemBuilder<D>,
    m: &MixtureSection,
    bx: &SimBox<D>,
    radius_of: &[Option<f64>],
    rng: &mut random::PrepRng,
) -> Result<String, ScenarioError> {
    let lo = match &m.lo {
        Some(v) => vec_d::<D>(l, "prepare.mixture.lo", v)?,
        None => bx.lo,
    };
    let hi = match &m.hi {
        Some(v) => vec_d::<D>(l, "prepare.mixture.hi", v)?,
        None => bx.hi,
    };
    if (0..D).any(|c| !(lo[c].is_finite() && hi[c].is_finite())) {
        return Err(region_needed(l, "prepare.mixture.hi"));
    }
    let mut components = Vec::new();
    if m.components.is_empty() {
        return Err(l.error_at(
            "prepare.mixture.components",
            "a mixture needs at least one [[prepare.mixture.components]]",
        ));
    }
    for (k, c) in m.components.iter().enumerate() {
        let key = format!("prepare.mixture.components.{k}");
        let sp = species_of(l, b, c.species.as_deref(), &format!("{key}.species"))?;
        let radius = match (c.radius, c.radius_min, c.radius_max, c.radius_mean, c.radius_std) {
            (r, None, None, None, None) => match r.or(radius_of[sp as usize]) {
                Some(r) => RadiusDist::Fixed(r),
                None => {
                    return Err(l.error_at(
                        &format!("{key}.radius"),
                        "give a radius (or radius_min/radius_max, or radius_mean/radius_std), or the species a default radius",
                    ));
                }
            },
            (None, Some(min), Some(max), None, None) => RadiusDist::Uniform { min, max },
            (None, None, None, Some(mean), Some(std)) => RadiusDist::Normal { mean, std },
            _ => {
                return Err(l.error_at(
                    &format!("{key}.radius"),
                    "give one of: radius; radius_min and radius_max (uniform); radius_mean and radius_std (normal)",
                ));
            }
        };
        components.push(Component {
            species: sp,
            shape: b.species()[sp as usize].shape,
            radius,
            fraction: c.fraction,
        });
    }
    let amount = match (m.count, m.packing_fraction) {
        (Some(n), None) => Amount::Count(n),
        (None, Some(f)) => Amount::PackingFraction(f),
        _ => {
            return Err(l.error_at(
                "prepare.mixture.count",
                "give count (particles) or packing_fraction (of the region), one of them",
            ));
        }
    };
    let spec = MixtureSpec {
        components,
        basis: match m.basis {
            BasisName::Number => RatioBasis::Number,
            BasisName::Volume => RatioBasis::Volume,
            BasisName::Area => RatioBasis::Area,
        },
        amount,
        lo,
        hi,
        periodic: bx.periodic,
        gap_m: m.gap,
        max_attempts: m.max_attempts,
    };
    spec.validate().map_err(|e| mixture_error(l, e))?;
    let pp = b.particles();
    let existing: Vec<([f64; D], f64)> = (0..pp.len()).map(|i| (pp.position(i), pp.radius[i])).collect();
    let placed = mixture::insert(&spec, &existing, rng).map_err(|e| mixture_error(l, e))?;
    for q in &placed {
        b.add_particle(q.pos, [0.0; D], q.radius, q.species, None);
    }
    Ok(format!(
        "{} particles by random placement ({} fractions by {})",
        placed.len(),
        m.components.len(),
        m.basis.name()
    ))
}

fn mixture_error(l: &Loaded, e: DemError) -> ScenarioError {
    match e {
        DemError::Invalid { what, message } => {
            let key = match what.as_str() {
                "count" | "packing_fraction" | "gap" | "max_attempts" | "components" => {
                    format!("prepare.mixture.{what}")
                }
                "region" => "prepare.mixture".to_string(),
                w if w.starts_with("components.") => {
                    format!("prepare.mixture.{}", w.split(".radius").next().unwrap_or(w))
                }
                _ => "prepare.mixture".to_string(),
            };
            l.error_at(&key, message)
        }
        other => l.error_at("prepare.mixture", other.to_string()),
    }
}

/// Sets `sys.dt` by [`crate::step`]'s rule from the contact time scales at `speed` (or checks
/// `simulation.timestep` against them); `key` names the step whose speed it is.
fn set_timestep<const D: usize>(
    l: &Loaded,
    sys: &mut System<D>,
    speed: f64,
    key: &str,
) -> Result<(), ScenarioError> {
    let sim = &l.scenario.simulation;
    let step = crate::step::choose(&crate::step::StepRequest {
        requested_s: sim.timestep.value(),
        divisor: sim.timestep_divisor,
        timescales: sys.contact_timescales(speed),
        travel_s: grainwave_dem::system::travel_step_s(sys.particles.min_radius(), speed),
        force: false,
    })
    .map_err(|p| match p {
        crate::step::StepProblem::NothingToTime => l.error_at(key, crate::step::NOTHING_TO_TIME),
        crate::step::StepProblem::TooLong {
            dt_s,
            contact_s,
            limit_s,
        } => l.error_at(
            "simulation.timestep",
            format!(
                "{dt_s:e} s is more than a fifth of the contact time {contact_s:e} s of this step ({key}): \
                 use timestep = \"auto\" or a step ≤ {limit_s:e} s"
            ),
        ),
    })?;
    sys.dt = step.dt_s;
    Ok(())
}

/// Normal force of a wall at pressure `p` on the cell face it bounds [N].
fn wall_force<const D: usize>(sys: &System<D>, w: usize, p: f64) -> f64 {
    let n = sys.walls[w].normal;
    let axis = (0..D).fold(0, |a, c| if n[c].abs() > n[a].abs() { c } else { a });
    p * Cell::of(sys).face_area_m2(axis)
}

fn e_star<const D: usize>(sys: &System<D>) -> f64 {
    sys.species
        .first()
        .map(|s| s.material.effective_modulus(&s.material))
        .unwrap_or(1.0)
}

fn json(v: impl Serialize) -> serde_json::Value {
    serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
}

/// Builds the system of `setup` and runs `[[prepare.steps]]` on it; `progress` hears each
/// step's index and kind before it starts.
pub fn run_steps<const D: usize>(
    l: &Loaded,
    setup: &PackingSetup<D>,
    generated: Option<String>,
    progress: &mut dyn FnMut(usize, &str),
) -> Result<(System<D>, PrepareReport), ScenarioError> {
    let mut probe = setup.builder.clone();
    probe.dt(1.0);
    let mut sys = probe.build().map_err(|e| super::dem_error(l, e))?;
    let g = sys.gravity.at(0.0).iter().map(|x| x * x).sum::<f64>().sqrt();
    let height = l
        .scenario
        .simbox
        .as_ref()
        .map(|b| b.size.iter().copied().fold(0.0, f64::max))
        .unwrap_or(0.0);
    let v_base = setup.characteristic_speed_m_per_s.max((2.0 * g * height).sqrt());
    // a usable step for states that never move (FIRE chooses its own)
    if set_timestep(l, &mut sys, v_base.max(0.1), "prepare").is_err() {
        sys.dt = 1.0;
    }
    let wall_names: Vec<String> = sys.walls.iter().map(|w| w.name.clone()).collect();
    let steps = l
        .scenario
        .prepare
        .as_ref()
        .map(|p| p.steps.clone())
        .unwrap_or_default();
    let mut reports = Vec::new();
    for (i, s) in steps.iter().enumerate() {
        let key = format!("prepare.steps.{i}");
        progress(i, s.kind.name());
        let plan = plan_step(l, i, s, &wall_names, D)?;
        let err = |e: DemError| dem(l, &key, e);
        if matches!(s.kind, StepKind::Deposit | StepKind::Tap)
            && grainwave_dem::prepare::deposit::gravity_direction(&sys).is_none()
        {
            return Err(l.error_at(
                &key,
                format!(
                    "a {} step needs gravity: give [gravity] vector (e.g. [0.0, -9.81])",
                    s.kind.name()
                ),
            ));
        }
        let report = match plan {
            Plan::Deposit(o) => {
                set_timestep(l, &mut sys, v_base, &key)?;
                json(deposit(&mut sys, &o).map_err(err)?)
            }
            Plan::Minimize(o) => {
                let r = minimize(&mut sys, &o).map_err(err)?;
                if !r.converged {
                    return Err(l.error_at(
                        &format!("{key}.max_steps"),
                        format!(
                            "FIRE did not converge in {} steps (largest residual force {:.3e} N): raise max_steps or force_tolerance",
                            r.steps, r.max_residual_n
                        ),
                    ));
                }
                json(r)
            }
            Plan::Affine(mut o) => {
                if let CompressTarget::Pressure(p) = o.target
                    && p < 0.0
                {
                    o.target = CompressTarget::Pressure(-p * e_star(&sys));
                }
                json(compress(&mut sys, &o).map_err(err)?)
            }
            Plan::Walls {
                walls,
                pressure,
                mut opts,
            } => {
                let p = if pressure < 0.0 {
                    -pressure * e_star(&sys)
                } else {
                    pressure
                };
                opts.target_force_n = walls.iter().map(|&w| wall_force(&sys, w, p)).collect();
                opts.walls = walls;
                set_timestep(l, &mut sys, v_base.max(opts.max_speed_m_per_s), &key)?;
                json(compress_walls(&mut sys, &opts).map_err(err)?)
            }
            Plan::Tap { taps, speed, settle } => {
                set_timestep(l, &mut sys, v_base.max(speed), &key)?;
                json(relax::tap(&mut sys, taps, speed, &settle).map_err(err)?)
            }
            Plan::CycleAffine {
                cycles,
                strain,
                deformation,
                fire,
            } => json(relax::cycle_affine(&mut sys, cycles, strain, deformation, &fire).map_err(err)?),
            Plan::CycleWalls {
                cycles,
                walls,
                high,
                low,
                mut opts,
            } => {
                opts.target_force_n = walls.iter().map(|&w| wall_force(&sys, w, high)).collect();
                let low_n: Vec<f64> = walls.iter().map(|&w| wall_force(&sys, w, low)).collect();
                opts.walls = walls;
                set_timestep(l, &mut sys, v_base.max(opts.max_speed_m_per_s), &key)?;
                json(relax::cycle_walls(&mut sys, cycles, &opts, &low_n).map_err(err)?)
            }
            Plan::StrainCurve { axis, strains, fire } => {
                json(strain_curve::strain_curve(&mut sys, axis, &strains, &fire).map_err(err)?)
            }
        };
        let st = grainwave_dem::prepare::stats::packing_fraction(&sys);
        reports.push(StepReport {
            kind: s.kind.name().to_string(),
            report,
            packing_fraction: st,
            pressure_pa: grainwave_dem::prepare::stats::pressure(&sys),
            timestep_s: sys.dt,
        });
    }
    Ok((
        sys,
        PrepareReport {
            seed: seed(l),
            generated,
            steps: reports,
        },
    ))
}

/// A builder of `sys`'s state with the settings of `setup` (the run starts at t = 0 with the
/// walls where the preparation left them).
pub fn builder_of<const D: usize>(setup: &PackingSetup<D>, sys: &System<D>) -> SystemBuilder<D> {
    let mut b = setup.builder.clone();
    let mut p = sys.particles.clone();
    for c in 0..D {
        p.force[c].iter_mut().for_each(|f| *f = 0.0);
        p.pos[c].iter_mut().for_each(|x| *x = sys.simbox.wrap(c, *x));
    }
    *b.particles_mut() = p;
    b.simbox(sys.simbox);
    let walls = b.walls_mut();
    walls.clear();
    for w in &sys.walls {
        let mut w = w.clone();
        w.point0 = w.point;
        w.velocity = [0.0; D];
        w.force = [0.0; D];
        w.speed_n = 0.0;
        walls.push(w);
    }
    b
}

/// The packing of a scenario after its `[[prepare.steps]]` (unchanged without any).
pub fn prepared_packing<const D: usize>(
    l: &Loaded,
    base_dir: &std::path::Path,
) -> Result<(PackingSetup<D>, Option<PrepareReport>), ScenarioError> {
    let setup = l.packing::<D>(base_dir)?;
    let has_steps = l.scenario.prepare.as_ref().is_some_and(|p| !p.steps.is_empty());
    if !has_steps {
        return Ok((setup, None));
    }
    let (sys, report) = run_steps(l, &setup, setup.generated.clone(), &mut |_, _| {})?;
    let builder = builder_of(&setup, &sys);
    Ok((PackingSetup { builder, ..setup }, Some(report)))
}
