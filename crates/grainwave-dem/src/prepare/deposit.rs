//! Deposition under gravity: let the particles fall into their container and settle.
//!
//! The system is integrated in time (its own contact laws and restitution, plus Cundall
//! damping α if asked) until its kinetic energy per particle falls below `threshold` × m̄|g|d̄
//! (the work of lifting a mean particle by its diameter), but not before the free-fall time
//! √(2h/|g|) over the height h of the particle column along g. [`settle`] is the same loop,
//! shared with tapping.
use crate::{DemError, System};

/// Settling settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettleOptions {
    /// settled when KE/N < threshold · m̄|g|d̄
    pub threshold: f64,
    /// Cundall damping α during the settling (0 = the contacts' own dissipation only)
    pub damping: f64,
    /// never stop before this simulated time [s] (default: the free-fall time)
    pub min_time_s: Option<f64>,
    /// give up after this simulated time [s]
    pub max_time_s: f64,
    /// test the criterion every this many steps
    pub check_every: u64,
}

impl Default for SettleOptions {
    fn default() -> Self {
        SettleOptions {
            threshold: 1e-6,
            damping: 0.1,
            min_time_s: None,
            max_time_s: 10.0,
            check_every: 100,
        }
    }
}

/// What a settling did.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SettleReport {
    /// time steps
    pub steps: u64,
    /// simulated time [s]
    pub time_s: f64,
    /// final KE/(N m̄|g|d̄)
    pub kinetic_ratio: f64,
    /// height of the packing along −g (top of the highest particle above the lowest bottom) [m]
    pub height_m: f64,
}

/// |g| and its unit vector (None when g = 0).
pub fn gravity_direction<const D: usize>(sys: &System<D>) -> Option<(f64, [f64; D])> {
    let g = sys.gravity.at(sys.time);
    let m = crate::vector::norm(&g);
    (m > 0.0).then(|| (m, crate::vector::scale(&g, 1.0 / m)))
}

/// Height of the packing along −ĝ [m].
pub fn height<const D: usize>(sys: &System<D>, ghat: &[f64; D]) -> f64 {
    let p = &sys.particles;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..p.len() {
        let h = -(0..D).map(|c| p.pos[c][i] * ghat[c]).sum::<f64>();
        lo = lo.min(h - p.radius[i]);
        hi = hi.max(h + p.radius[i]);
    }
    (hi - lo).max(0.0)
}

fn energy_unit<const D: usize>(sys: &System<D>, g: f64) -> f64 {
    let p = &sys.particles;
    let n = p.len().max(1) as f64;
    let m = p.mass.iter().sum::<f64>() / n;
    let d = 2.0 * p.radius.iter().sum::<f64>() / n;
    n * m * g * d
}

/// Integrates until settled (see the module documentation); the time step is `sys.dt`.
pub fn settle<const D: usize>(sys: &mut System<D>, o: &SettleOptions) -> Result<SettleReport, DemError> {
    let Some((g, ghat)) = gravity_direction(sys) else {
        return Err(DemError::invalid(
            "gravity",
            "settling needs gravity: give [gravity] vector (or the step's gravity)",
        ));
    };
    for (k, v, ok) in [
        (
            "threshold",
            o.threshold,
            o.threshold > 0.0 && o.threshold.is_finite(),
        ),
        ("damping", o.damping, (0.0..1.0).contains(&o.damping)),
        (
            "max_time",
            o.max_time_s,
            o.max_time_s > 0.0 && o.max_time_s.is_finite(),
        ),
    ] {
        if !ok {
            return Err(DemError::invalid(
                k,
                format!("{v} is out of range (threshold > 0, damping in [0, 1), max_time > 0 s)"),
            ));
        }
    }
    let unit = energy_unit(sys, g);
    let min_time = o
        .min_time_s
        .unwrap_or_else(|| (2.0 * height(sys, &ghat) / g).sqrt());
    let saved = sys.numerical_damping;
    sys.numerical_damping = o.damping;
    let t0 = sys.time;
    let every = o.check_every.max(1);
    let mut steps = 0u64;
    let result = loop {
        if let Err(e) = sys.step() {
            break Err(e);
        }
        steps += 1;
        if !steps.is_multiple_of(every) {
            continue;
        }
        let t = sys.time - t0;
        let ratio = sys.kinetic_energy() / unit;
        if t >= min_time && ratio < o.threshold {
            break Ok(ratio);
        }
        if t > o.max_time_s {
            break Err(DemError::invalid(
                "max_time",
                format!(
                    "the packing did not settle within {:.4e} s (kinetic energy {ratio:.2e} × N m̄|g|d̄, threshold {:.1e}): \
                     raise max_time, damping or the threshold",
                    o.max_time_s, o.threshold
                ),
            ));
        }
    };
    sys.numerical_damping = saved;
    let ratio = result?;
    Ok(SettleReport {
        steps,
        time_s: sys.time - t0,
        kinetic_ratio: ratio,
        height_m: height(sys, &ghat),
    })
}

/// Gravity deposition: [`settle`] from the current state.
pub fn deposit<const D: usize>(sys: &mut System<D>, o: &SettleOptions) -> Result<SettleReport, DemError> {
    settle(sys, o)
}
