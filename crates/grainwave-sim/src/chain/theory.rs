//! The closed forms that apply to a chain, evaluated beside the measurement
//! (`summary.json` → `theory.*`; formulas in `docs/theory.md` and physics.md §2–§6).
use grainwave_dem::chain::{ChainLayout, ChainSpec, Excitation, force_for_overlap, tangent_stiffness};
use grainwave_dem::contact::{PairCoeff, PairLaw};
use grainwave_theory::{self as th, nesterenko::Constants};
use serde::Serialize;

/// Theory values; each is present only where it applies.
#[derive(Debug, Clone, Default, Serialize, PartialEq)]
pub struct TheorySummary {
    /// binary contact time of the first collision at the excitation speed [s]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_time_s: Option<f64>,
    /// largest overlap of that collision [m]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_overlap_m: Option<f64>,
    /// largest force of that collision [N]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_force_n: Option<f64>,
    /// Nesterenko (long-wave) speed from the measured peak velocity [m/s]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nesterenko_speed_from_velocity_m_per_s: Option<f64>,
    /// Nesterenko (long-wave) speed from the measured peak force [m/s]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nesterenko_speed_from_force_m_per_s: Option<f64>,
    /// exact-discrete-chain speed from the measured peak velocity [m/s]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub discrete_speed_from_velocity_m_per_s: Option<f64>,
    /// exact-discrete-chain speed from the measured peak force [m/s]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub discrete_speed_from_force_m_per_s: Option<f64>,
    /// long-wave sound speed c₀ = ℓ√(k/m) of a touching linear or a precompressed chain [m/s]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sound_speed_m_per_s: Option<f64>,
    /// Nesterenko's precompressed speed from the measured force ratio F_m/F₀ [m/s]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub precompressed_speed_m_per_s: Option<f64>,
    /// gap model (d + 2R)/(t_c/2 + d/v₀) [m/s]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gap_model_speed_m_per_s: Option<f64>,
    /// Rankine–Hugoniot shock speed for the piston [m/s]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shock_speed_m_per_s: Option<f64>,
    /// static force F₀ of a compressed chain [N]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub static_force_n: Option<f64>,
    /// static overlap δ₀ [m]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub static_overlap_m: Option<f64>,
    /// measured F_m/F₀
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_ratio: Option<f64>,
    /// linearised contact stiffness at δ₀ [N/m]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linear_stiffness_n_per_m: Option<f64>,
    /// cut-off frequency of the linear lattice √(k/m)/π [Hz]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cutoff_frequency_hz: Option<f64>,
}

/// Identical beads: (radius, mass, kind, coefficient k).
#[derive(Debug, Clone, Copy)]
pub struct Uniform {
    /// bead radius [m]
    pub radius: f64,
    /// bead mass [kg]
    pub mass: f64,
    /// law (`None`: a line contact without its law)
    pub law: Option<PairLaw>,
    /// the pair's coefficients
    pub coeff: PairCoeff,
    /// pair coefficient
    pub k: f64,
}

/// The beads' common properties, if every bead after the striker is the same.
pub fn uniform(spec: &ChainSpec, layout: &ChainLayout) -> Option<Uniform> {
    let n = spec.count();
    let (r, m, s) = (spec.radii[1], layout.masses[1], spec.bead_species[1]);
    let same = (1..n).all(|i| {
        (spec.radii[i] - r).abs() <= 1e-12 * r
            && (layout.masses[i] - m).abs() <= 1e-12 * m
            && spec.bead_species[i] == s
    });
    let c = layout.pair_coeff.get(1).or(layout.pair_coeff.first())?;
    same.then_some(Uniform {
        radius: r,
        mass: m,
        law: c.law(),
        coeff: *c,
        k: c.k,
    })
}

fn uniform_gap(spec: &ChainSpec) -> Option<f64> {
    let g = *spec.gaps.first()?;
    spec.gaps
        .iter()
        .all(|x| (x - g).abs() <= 1e-15_f64.max(1e-9 * g.abs()))
        .then_some(g)
}

/// Static force and overlap when every contact carries the same static force.
fn static_state(layout: &ChainLayout) -> Option<(f64, f64)> {
    let f0 = *layout.static_force.get(1)?;
    let d0 = layout.static_overlap[1];
    (f0 > 0.0
        && layout
            .static_force
            .iter()
            .skip(1)
            .all(|f| (f - f0).abs() <= 1e-9 * f0))
    .then_some((f0, d0))
}

fn first_collision(spec: &ChainSpec, layout: &ChainLayout) -> Option<th::collision::Collision> {
    let Excitation::Striker {
        velocity_m_per_s: v, ..
    } = spec.excitation
    else {
        return None;
    };
    if layout.static_overlap[0] > 0.0 {
        return None;
    }
    let c = layout.pair_coeff[0];
    let m_eff = layout.masses[0] * layout.masses[1] / (layout.masses[0] + layout.masses[1]);
    // the law's own closed form (the line law: its energy integral)
    c.collision(m_eff, v)
}

/// Theory for this chain, given the measured peak velocity and peak force.
pub fn report(
    spec: &ChainSpec,
    layout: &ChainLayout,
    peak_velocity: Option<f64>,
    peak_force: Option<f64>,
) -> TheorySummary {
    let mut t = TheorySummary::default();
    if let Some(c) = first_collision(spec, layout) {
        t.contact_time_s = Some(c.contact_time_s);
        t.max_overlap_m = Some(c.max_overlap_m);
        t.max_force_n = Some(c.max_force_n);
    }
    let Some(u) = uniform(spec, layout) else { return t };
    let gap = uniform_gap(spec);
    let stat = static_state(layout);
    let diameter = 2.0 * u.radius;
    if let Some((f0, d0)) = stat {
        let c = layout.pair_coeff[1];
        let k = tangent_stiffness(&c, d0);
        let spacing = diameter - d0;
        t.static_force_n = Some(f0);
        t.static_overlap_m = Some(d0);
        t.linear_stiffness_n_per_m = Some(k);
        t.sound_speed_m_per_s = th::chain::sound_speed(spacing, k, u.mass).ok();
        t.cutoff_frequency_hz = th::chain::cutoff_frequency(k, u.mass).ok();
        if let (Some(fm), Some(c0), Some(PairLaw::Hertz)) = (peak_force, t.sound_speed_m_per_s, u.law) {
            let fr = fm / f0;
            t.force_ratio = Some(fr);
            if matches!(spec.excitation, Excitation::Striker { .. }) {
                t.precompressed_speed_m_per_s = th::nesterenko::precompressed_speed(c0, fr).ok();
            }
        }
    } else if gap == Some(0.0) {
        match u.law {
            Some(PairLaw::Hertz) => {
                let spacing = diameter;
                if let Some(vm) = peak_velocity.filter(|v| *v > 0.0) {
                    t.nesterenko_speed_from_velocity_m_per_s =
                        th::nesterenko::speed_from_velocity(Constants::Continuum, spacing, u.k, u.mass, vm)
                            .ok();
                    t.discrete_speed_from_velocity_m_per_s =
                        th::nesterenko::speed_from_velocity(Constants::Discrete, spacing, u.k, u.mass, vm)
                            .ok();
                }
                if let Some(fm) = peak_force.filter(|f| *f > 0.0) {
                    t.nesterenko_speed_from_force_m_per_s =
                        th::nesterenko::speed_from_force(Constants::Continuum, spacing, u.k, u.mass, fm).ok();
                    t.discrete_speed_from_force_m_per_s =
                        th::nesterenko::speed_from_force(Constants::Discrete, spacing, u.k, u.mass, fm).ok();
                }
            }
            Some(PairLaw::Linear) => {
                t.sound_speed_m_per_s = th::chain::sound_speed(diameter, u.k, u.mass).ok();
                t.cutoff_frequency_hz = th::chain::cutoff_frequency(u.k, u.mass).ok();
            }
            // the power law: Nesterenko's long-wave speed for its exponent (no discrete constants)
            Some(PairLaw::Power(_)) => {
                let c = u.coeff;
                t.nesterenko_speed_from_velocity_m_per_s = peak_velocity
                    .filter(|v| *v > 0.0)
                    .and_then(|vm| c.solitary_speed_from_velocity(diameter, u.mass, vm));
                t.nesterenko_speed_from_force_m_per_s = peak_force
                    .filter(|f| *f > 0.0)
                    .and_then(|fm| c.solitary_speed_from_force(diameter, u.mass, fm));
            }
            // zero stiffness at δ = 0: no linear sound speed, no solitary-wave closed form
            Some(PairLaw::Line(_)) | None => {}
        }
    }
    if let (Some(d), Excitation::Striker { velocity_m_per_s, .. }) = (gap, spec.excitation)
        && d > 0.0
        && let Some(tc) = t.contact_time_s
    {
        t.gap_model_speed_m_per_s = th::gap::gap_model_speed(d, u.radius, tc, velocity_m_per_s)
            .ok()
            .and_then(|g| g.speed());
    }
    if let Excitation::Piston { velocity_m_per_s: up } = spec.excitation
        && gap.is_none_or(|g| g <= 0.0)
    {
        let (f0, d0) = stat.unwrap_or((0.0, 0.0));
        let c = layout.pair_coeff[1];
        t.shock_speed_m_per_s = match u.law {
            Some(PairLaw::Hertz) if f0 == 0.0 => th::shock::sonic_vacuum_speed(diameter, u.k, u.mass, up)
                .ok()
                .map(|v| th::shock::Shock {
                    speed_m_per_s: v,
                    overlap_behind_m: f64::NAN,
                    force_behind_n: f64::NAN,
                }),
            Some(PairLaw::Hertz) => th::shock::hertz_shock(up, u.k, f0, diameter, u.mass).ok(),
            _ => th::shock::rankine_hugoniot(up, d0.max(0.0), diameter - d0.max(0.0), u.mass, |d| {
                force_for_overlap(&c, d)
            })
            .ok(),
        }
        .map(|s| s.speed_m_per_s);
    }
    t
}

/// A speed estimate before the run, to size the automatic duration [m/s]: the slowest
/// applicable theory (so the run is long enough).
pub fn estimate_speed(spec: &ChainSpec, layout: &ChainLayout) -> Option<f64> {
    let v0 = spec.excitation.speed();
    // peak bead velocity of an equal-mass striker on a touching chain (physics.md §3)
    let m_ratio = (layout.masses[0] / layout.masses[1]).min(1.0);
    let t = report(spec, layout, Some(0.6816 * v0 * m_ratio), None);
    let candidates = [
        t.discrete_speed_from_velocity_m_per_s,
        t.sound_speed_m_per_s,
        t.gap_model_speed_m_per_s,
        t.shock_speed_m_per_s,
    ];
    let best = candidates.iter().flatten().copied().fold(f64::INFINITY, f64::min);
    if best.is_finite() {
        return Some(best);
    }
    // no closed form: the front cannot be slower than one bead per (contact time + gap / v0)
    let tc = t
        .contact_time_s
        .or_else(|| super::timescales(spec, layout).collision_s)?;
    let r = spec.radii[1];
    let d = spec.gaps.iter().copied().fold(0.0, f64::max).max(0.0);
    Some((2.0 * r + d) / (2.0 * tc + d / v0.max(1e-300)))
}
