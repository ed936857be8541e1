//! Compression to a target pressure or packing fraction by energy minimisation with affine
//! rescaling of the cell (quasi-static, as in O'Hern, Silbert, Liu & Nagel, PRE 68, 011306,
//! 2003), or by damped servo walls.
//!
//! **Affine + FIRE** ([`compress`]): the compressed axes (all of them, or one for uniaxial
//! compression) must be periodic or bounded by walls on both sides. Each stage rescales
//! positions, box and walls about the cell's lower corner, then minimises with FIRE and
//! measures φ and the pressure (tr σ/D isotropic, σ_aa uniaxial along a).
//! - Target φ: stages of at most `max_step` relative change of φ up to the target.
//! - Target p: above jamming p^{1/β} is linear in φ (β = 1 for linear contacts, 3/2 for
//!   Hertz), so the next φ comes from the line through the two jammed stages nearest the
//!   target; before two jammed stages exist, steps of `max_step` (halved guesses after the
//!   first jammed one); every guess stays strictly inside the bracket of stages below and
//!   above the target (bisection otherwise). Done when |p − p*| ≤ tolerance·p* after a
//!   converged minimisation. Low targets (p/E* ~ 1e-6) converge the same way: the
//!   interpolation variable p^{1/β} is linear down to the jamming point.
//!
//! **Servo walls** ([`compress_walls`]): the named walls become servo walls
//! ([`crate::walls::servo`]) holding their target forces, with Cundall damping α on the
//! particles, integrated in time until every wall force is within the tolerance and the
//! kinetic energy has decayed; the walls stay where they stopped.
use super::cell::Cell;
use super::contacts::contacts;
use super::fire::{FireOptions, FireReport, minimize};
use super::stats::stress;
use crate::contact::{NormalLaw, PairLaw};
use crate::{DemError, Servo, System, WallMotion};

/// What to compress to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CompressTarget {
    /// pressure p (isotropic) or σ_aa (uniaxial) [Pa]
    Pressure(f64),
    /// packing fraction (area fraction in 2-D)
    PackingFraction(f64),
}

/// Which axes are rescaled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Deformation {
    /// every axis by the same factor
    Isotropic,
    /// one axis
    Uniaxial(usize),
}

/// Affine compression settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompressOptions {
    /// target
    pub target: CompressTarget,
    /// deformation
    pub deformation: Deformation,
    /// relative pressure tolerance
    pub pressure_tolerance: f64,
    /// largest relative change of φ in one stage
    pub max_step: f64,
    /// give up after this many stages
    pub max_stages: usize,
    /// the minimiser
    pub fire: FireOptions,
}

impl CompressOptions {
    /// Defaults for a target: 1 % pressure tolerance, steps of ≤ 2 % in φ, 200 stages.
    pub fn new(target: CompressTarget) -> Self {
        CompressOptions {
            target,
            deformation: Deformation::Isotropic,
            pressure_tolerance: 0.01,
            max_step: 0.02,
            max_stages: 200,
            fire: FireOptions::default(),
        }
    }
}

/// One stage of a compression.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Stage {
    /// packing fraction after the minimisation
    pub packing_fraction: f64,
    /// pressure (or σ_aa) after the minimisation [Pa]
    pub pressure_pa: f64,
    /// the minimisation
    pub fire: FireReport,
}

/// What a compression did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CompressReport {
    /// every stage
    pub stages: Vec<Stage>,
    /// final packing fraction
    pub packing_fraction: f64,
    /// final pressure (or σ_aa) [Pa]
    pub pressure_pa: f64,
    /// FIRE steps over all stages
    pub fire_steps: u64,
}

/// The exponent β of F ∝ δ^β that dominates the contacts (1 linear or line, 3/2 Hertz, n
/// for the power law).
pub fn force_exponent<const D: usize>(sys: &System<D>) -> f64 {
    let laws = sys.laws();
    match laws.uniform_law() {
        Some(l) => l.exponent().unwrap_or(1.0),
        None => {
            // the logarithmic line law is linear up to its logarithm
            let kinds = &sys.neighbors().pairs.kind;
            let lin = (0..kinds.len())
                .filter(|&q| laws.law_in(kinds, q, None) != Some(PairLaw::Hertz))
                .count();
            if 2 * lin > kinds.len() { 1.0 } else { 1.5 }
        }
    }
}

/// The axes a deformation rescales; an error names an axis that cannot be compressed.
pub fn compressed_axes<const D: usize>(sys: &System<D>, d: Deformation) -> Result<Vec<usize>, DemError> {
    let cell = Cell::of(sys);
    let axes: Vec<usize> = match d {
        Deformation::Isotropic => (0..D).collect(),
        Deformation::Uniaxial(a) if a < D => vec![a],
        Deformation::Uniaxial(a) => {
            return Err(DemError::invalid(
                "axis",
                format!("axis {a} does not exist in {D}-D (0 = x, 1 = y, 2 = z)"),
            ));
        }
    };
    for &c in &axes {
        if !cell.is_closed(c) {
            return Err(DemError::invalid(
                "axis",
                format!(
                    "axis {} is open (neither periodic nor bounded by walls on both sides): affine compression \
                     needs a periodic [box] or walls there; compress uniaxially along a closed axis, or use \
                     method = \"walls\"",
                    ["x", "y", "z"][c]
                ),
            ));
        }
    }
    Ok(axes)
}

/// φ and the target pressure measure (tr σ/D, or σ_aa) [Pa].
pub fn measure<const D: usize>(sys: &System<D>, d: Deformation) -> (f64, f64) {
    let cell = Cell::of(sys);
    let s = stress(&contacts(sys), &cell);
    let p = match d {
        Deformation::Isotropic => (0..D).map(|c| s[c][c]).sum::<f64>() / D as f64,
        Deformation::Uniaxial(a) => s[a][a],
    };
    let covered: f64 = sys
        .particles
        .radius
        .iter()
        .map(|&r| super::mixture::covered::<D>(r))
        .sum();
    (covered / cell.measure(), p)
}

/// Rescales the compressed axes so that φ becomes `phi_new`.
pub fn rescale_to<const D: usize>(
    sys: &mut System<D>,
    axes: &[usize],
    phi_now: f64,
    phi_new: f64,
) -> Result<(), DemError> {
    let cell = Cell::of(sys);
    let s = (phi_now / phi_new).powf(1.0 / axes.len() as f64);
    let mut origin = [0.0; D];
    let mut scale = [1.0; D];
    for c in 0..D {
        origin[c] = if sys.simbox.periodic[c] {
            sys.simbox.lo[c]
        } else {
            cell.lo[c]
        };
        if !origin[c].is_finite() {
            origin[c] = 0.0;
        }
    }
    for &c in axes {
        scale[c] = s;
    }
    sys.deform_affine(origin, scale)
}

/// Typical contact force at pressure p [N]: p·d̄² (3-D) or p·d̄·t (2-D).
pub fn force_at_pressure<const D: usize>(sys: &System<D>, p: f64) -> f64 {
    let n = sys.particles.len().max(1) as f64;
    let d = 2.0 * sys.particles.radius.iter().sum::<f64>() / n;
    match D {
        2 => p * d * Cell::of(sys).thickness_m,
        _ => p * d.powi(D as i32 - 1),
    }
}

fn validate<const D: usize>(o: &CompressOptions) -> Result<(), DemError> {
    match o.target {
        CompressTarget::Pressure(p) if !(p.is_finite() && p > 0.0) => {
            return Err(DemError::invalid("pressure", format!("{p} Pa; it must be > 0")));
        }
        CompressTarget::PackingFraction(f) if !(f.is_finite() && f > 0.0 && f < 1.0) => {
            return Err(DemError::invalid(
                "packing_fraction",
                format!("{f}; it must lie in (0, 1)"),
            ));
        }
        _ => {}
    }
    if !(o.pressure_tolerance.is_finite() && o.pressure_tolerance > 0.0 && o.pressure_tolerance < 1.0) {
        return Err(DemError::invalid(
            "pressure_tolerance",
            format!("{}; it must lie in (0, 1)", o.pressure_tolerance),
        ));
    }
    if !(o.max_step.is_finite() && o.max_step > 0.0 && o.max_step <= 0.2) {
        return Err(DemError::invalid(
            "max_step",
            format!("{}; it must lie in (0, 0.2]", o.max_step),
        ));
    }
    if o.max_stages == 0 {
        return Err(DemError::invalid("max_stages", "must be ≥ 1"));
    }
    o.fire.validate()
}

/// Compresses (or decompresses) `sys` affinely with FIRE minimisation to the target.
pub fn compress<const D: usize>(
    sys: &mut System<D>,
    o: &CompressOptions,
) -> Result<CompressReport, DemError> {
    validate::<D>(o)?;
    let axes = compressed_axes(sys, o.deformation)?;
    let mut fire = o.fire;
    let e_star = sys
        .species
        .first()
        .map(|s| s.material.effective_modulus(&s.material))
        .unwrap_or(1.0);
    let floor_p = match o.target {
        CompressTarget::Pressure(p) => 1e-3 * p,
        CompressTarget::PackingFraction(_) => 1e-10 * e_star,
    };
    fire.force_floor_n = fire.force_floor_n.max(force_at_pressure(sys, floor_p));
    let mut stages = Vec::new();
    let mut total = 0u64;
    let mut run_stage =
        |sys: &mut System<D>, stages: &mut Vec<Stage>| -> Result<(f64, f64, bool), DemError> {
            let r = minimize(sys, &fire)?;
            total += r.steps;
            let (phi, p) = measure(sys, o.deformation);
            stages.push(Stage {
                packing_fraction: phi,
                pressure_pa: p,
                fire: r,
            });
            Ok((phi, p, r.converged))
        };
    match o.target {
        CompressTarget::PackingFraction(target) => {
            let (mut phi, _) = measure(sys, o.deformation);
            loop {
                if stages.len() >= o.max_stages {
                    return Err(DemError::invalid(
                        "max_stages",
                        format!(
                            "{} stages did not reach φ = {target}; raise max_stages or max_step",
                            o.max_stages
                        ),
                    ));
                }
                let next = if target > phi {
                    target.min(phi * (1.0 + o.max_step))
                } else {
                    target.max(phi * (1.0 - o.max_step))
                };
                rescale_to(sys, &axes, phi, next)?;
                let (ph, _, _) = run_stage(sys, &mut stages)?;
                phi = ph;
                if (phi / target - 1.0).abs() < 1e-9 {
                    break;
                }
            }
        }
        CompressTarget::Pressure(target) => {
            let beta = force_exponent(sys);
            let g = |p: f64| p.max(0.0).powf(1.0 / beta);
            let gt = g(target);
            let tol = o.pressure_tolerance;
            let mut below: Option<(f64, f64)> = None; // densest stage with p < target
            let mut above: Option<(f64, f64)> = None; // loosest stage with p > target
            let mut jammed: Vec<(f64, f64)> = Vec::new();
            let (mut phi, mut p, mut conv) = run_stage(sys, &mut stages)?;
            loop {
                if (p - target).abs() <= tol * target && conv {
                    break;
                }
                if stages.len() >= o.max_stages {
                    return Err(DemError::invalid(
                        "max_stages",
                        format!(
                            "{} stages did not bring the pressure within {:.1} % of {target:.4e} Pa (last: φ = {phi:.5}, \
                             p = {p:.4e} Pa); raise max_stages, loosen pressure_tolerance, or check that the packing \
                             can jam (enough particles for the box)",
                            o.max_stages,
                            100.0 * tol
                        ),
                    ));
                }
                if p < target {
                    if below.is_none_or(|b| phi > b.0) {
                        below = Some((phi, p));
                    }
                } else if above.is_none_or(|a| phi < a.0) {
                    above = Some((phi, p));
                }
                if p > 1e-3 * target {
                    jammed.push((phi, p));
                }
                if let (Some(b), Some(a)) = (below, above)
                    && a.0 - b.0 < 1e-12 * a.0
                {
                    // the packing rearranged across the bracket: start a new one from here
                    below = None;
                    above = None;
                    jammed.clear();
                    jammed.push((phi, p));
                }
                let mut next = if jammed.len() >= 2 {
                    // the two jammed stages nearest the target, linear in p^(1/β)
                    let mut js = jammed.clone();
                    js.sort_by(|x, y| (g(x.1) - gt).abs().total_cmp(&(g(y.1) - gt).abs()));
                    let (a, b) = (js[0], js[1]);
                    let slope = (g(b.1) - g(a.1)) / (b.0 - a.0);
                    if slope.is_finite() && slope > 0.0 {
                        a.0 + (gt - g(a.1)) / slope
                    } else {
                        f64::NAN
                    }
                } else if let (1, Some(b)) = (jammed.len(), below.filter(|b| b.1 <= 1e-3 * target)) {
                    // one jammed stage and an unjammed one below: the slope is underestimated,
                    // so go half way
                    let a = jammed[0];
                    let slope = g(a.1) / (a.0 - b.0);
                    a.0 + 0.5 * (gt - g(a.1)) / slope
                } else if p < target {
                    phi * (1.0 + o.max_step)
                } else {
                    phi * (1.0 - o.max_step)
                };
                if !next.is_finite() {
                    next = if p < target {
                        phi * (1.0 + o.max_step)
                    } else {
                        phi * (1.0 - o.max_step)
                    };
                }
                next = next.clamp(phi * (1.0 - o.max_step), phi * (1.0 + o.max_step));
                match (below, above) {
                    (Some(b), Some(a)) if !(next > b.0 && next < a.0) => next = 0.5 * (a.0 + b.0),
                    (Some(b), None) if next <= b.0 => next = b.0 * (1.0 + 0.5 * o.max_step),
                    (None, Some(a)) if next >= a.0 => next = a.0 * (1.0 - 0.5 * o.max_step),
                    _ => {}
                }
                rescale_to(sys, &axes, phi, next)?;
                (phi, p, conv) = run_stage(sys, &mut stages)?;
            }
        }
    }
    let (phi, p) = measure(sys, o.deformation);
    Ok(CompressReport {
        stages,
        packing_fraction: phi,
        pressure_pa: p,
        fire_steps: total,
    })
}

/// Servo-wall compression settings.
#[derive(Debug, Clone, PartialEq)]
pub struct WallCompressOptions {
    /// the walls that move (indices into `sys.walls`)
    pub walls: Vec<usize>,
    /// target normal force of each [N]
    pub target_force_n: Vec<f64>,
    /// Cundall damping α on the particles during the compression
    pub damping: f64,
    /// servo: fraction of the force error closed per step
    pub alpha: f64,
    /// servo: largest wall speed [m/s]
    pub max_speed_m_per_s: f64,
    /// relative force tolerance
    pub tolerance: f64,
    /// the kinetic energy must also fall below this fraction of the elastic energy
    pub kinetic_tolerance: f64,
    /// give up after this simulated time [s]
    pub max_time_s: f64,
}

/// What a servo-wall compression did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WallCompressReport {
    /// time steps
    pub steps: u64,
    /// simulated time [s]
    pub time_s: f64,
    /// final normal force per moving wall [N]
    pub forces_n: Vec<f64>,
    /// final packing fraction
    pub packing_fraction: f64,
}

/// Drives the walls as servos to their target forces (see the module documentation).
pub fn compress_walls<const D: usize>(
    sys: &mut System<D>,
    o: &WallCompressOptions,
) -> Result<WallCompressReport, DemError> {
    if o.walls.is_empty() || o.walls.len() != o.target_force_n.len() {
        return Err(DemError::invalid(
            "walls",
            "name at least one wall, with one target each",
        ));
    }
    for (&w, &f) in o.walls.iter().zip(&o.target_force_n) {
        if w >= sys.walls.len() {
            return Err(DemError::invalid("walls", format!("wall {w} does not exist")));
        }
        if !(f.is_finite() && f > 0.0) {
            return Err(DemError::invalid(
                "pressure",
                format!("wall `{}`: target force {f} N; it must be > 0", sys.walls[w].name),
            ));
        }
    }
    for (k, v, ok) in [
        ("damping", o.damping, (0.0..1.0).contains(&o.damping)),
        ("tolerance", o.tolerance, o.tolerance > 0.0 && o.tolerance < 1.0),
        (
            "wall_speed",
            o.max_speed_m_per_s,
            o.max_speed_m_per_s > 0.0 && o.max_speed_m_per_s.is_finite(),
        ),
        (
            "max_time",
            o.max_time_s,
            o.max_time_s > 0.0 && o.max_time_s.is_finite(),
        ),
        ("servo_alpha", o.alpha, o.alpha > 0.0 && o.alpha <= 1.0),
    ] {
        if !ok {
            return Err(DemError::invalid(k, format!("{v} is out of range")));
        }
    }
    let saved_damping = sys.numerical_damping;
    let saved: Vec<WallMotion<D>> = o.walls.iter().map(|&w| sys.walls[w].motion.clone()).collect();
    for (&w, &f) in o.walls.iter().zip(&o.target_force_n) {
        sys.walls[w].motion = WallMotion::Servo(Servo {
            target_force_n: f,
            gain: None,
            alpha: o.alpha,
            max_speed_m_per_s: o.max_speed_m_per_s,
        });
    }
    sys.numerical_damping = o.damping;
    let t0 = sys.time;
    let mut steps = 0u64;
    let check = 50u64;
    let mut good = 0u32;
    let result = loop {
        if let Err(e) = sys.step() {
            break Err(e);
        }
        steps += 1;
        if !steps.is_multiple_of(check) {
            continue;
        }
        let forces_ok = o
            .walls
            .iter()
            .zip(&o.target_force_n)
            .all(|(&w, &f)| (sys.walls[w].normal_force() - f).abs() <= o.tolerance * f);
        let calm = sys.kinetic_energy() <= o.kinetic_tolerance * sys.elastic_energy().max(f64::MIN_POSITIVE);
        good = if forces_ok && calm { good + 1 } else { 0 };
        if good >= 3 {
            break Ok(());
        }
        if sys.time - t0 > o.max_time_s {
            let detail: Vec<String> = o
                .walls
                .iter()
                .zip(&o.target_force_n)
                .map(|(&w, &f)| {
                    format!(
                        "`{}` {:.4e} N of {f:.4e} N",
                        sys.walls[w].name,
                        sys.walls[w].normal_force()
                    )
                })
                .collect();
            break Err(DemError::invalid(
                "max_time",
                format!(
                    "the walls did not settle at their targets within {:.4e} s ({}; kinetic/elastic energy {:.2e}): \
                     raise max_time or wall_speed, or add damping",
                    o.max_time_s,
                    detail.join(", "),
                    sys.kinetic_energy() / sys.elastic_energy().max(f64::MIN_POSITIVE)
                ),
            ));
        }
    };
    for (&w, m) in o.walls.iter().zip(saved) {
        sys.walls[w].motion = m;
        sys.walls[w].speed_n = 0.0;
        sys.walls[w].velocity = [0.0; D];
    }
    sys.numerical_damping = saved_damping;
    result?;
    let forces_n = o.walls.iter().map(|&w| sys.walls[w].normal_force()).collect();
    let (phi, _) = measure(sys, Deformation::Isotropic);
    Ok(WallCompressReport {
        steps,
        time_s: sys.time - t0,
        forces_n,
        packing_fraction: phi,
    })
}
