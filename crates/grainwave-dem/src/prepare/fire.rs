//! FIRE energy minimisation (Bitzek, Koskinen, Gähler, Moseler & Gumbsch, PRL 97, 170201,
//! 2006), run through the engine's own velocity-Verlet step.
//!
//! After each step the velocities are mixed towards the force, v ← (1 − α)v + α|v|F̂ (|v|,
//! |F| the norms over all degrees of freedom; rotations are mixed the same way with torques
//! and angular velocities). While the power P = F·v (+ τ·ω) stays positive for more than
//! `n_min` steps the step grows (×`f_inc`, up to `dt_max`) and α shrinks (×`f_alpha`); when
//! P ≤ 0 the system stops (v = 0), the step shrinks (×`f_dec`, not below 0.02 of the first
//! step, as in FIRE 2.0) and α resets. Parameters:
//! N_min = 5, f_inc = 1.1, f_dec = 0.5, α₀ = 0.1, f_α = 0.99 (the paper's).
//!
//! The time steps come from the closed contacts: with T the shortest static period
//! 2π√(m*/k) ([`System::contact_timescales`]), the step starts at T/50 and grows to at most
//! T/10 (stable for up to ~12 contacts per particle).
//!
//! Converged when the largest residual force |F_i + m_i g| is below `force_tolerance` times
//! the force scale max(⟨f⟩, `force_floor_n`) (⟨f⟩ the mean contact force, re-evaluated
//! every 100 steps). During the minimisation every wall is held still, numerical damping
//! is off, and the clock (`time`, `step_count`) is restored at the end; velocities end at
//! zero. Friction is allowed (the minimisation is then a damped, path-dependent quench).
use super::contacts::contacts;
use super::stats::max_residual_force;
use crate::particles::Rotation;
use crate::{DemError, System, WallMotion};

/// FIRE settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FireOptions {
    /// first step [s] (default T/50)
    pub dt_start_s: Option<f64>,
    /// largest step [s] (default T/10)
    pub dt_max_s: Option<f64>,
    /// steps with P > 0 before the step may grow
    pub n_min: u32,
    /// step growth factor
    pub f_inc: f64,
    /// step shrink factor when P ≤ 0
    pub f_dec: f64,
    /// initial mixing α
    pub alpha_start: f64,
    /// α decay factor
    pub f_alpha: f64,
    /// converged when max |F_i| ≤ tolerance × force scale
    pub force_tolerance: f64,
    /// smallest force scale [N] (for states with vanishing contact forces)
    pub force_floor_n: f64,
    /// give up after this many steps
    pub max_steps: u64,
}

impl Default for FireOptions {
    fn default() -> Self {
        FireOptions {
            dt_start_s: None,
            dt_max_s: None,
            n_min: 5,
            f_inc: 1.1,
            f_dec: 0.5,
            alpha_start: 0.1,
            f_alpha: 0.99,
            force_tolerance: 1e-4,
            force_floor_n: 0.0,
            max_steps: 2_000_000,
        }
    }
}

impl FireOptions {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), DemError> {
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if !pos(self.force_tolerance) {
            return Err(DemError::invalid(
                "force_tolerance",
                format!("{}; it must be > 0 (e.g. 1e-4)", self.force_tolerance),
            ));
        }
        if !(self.force_floor_n.is_finite() && self.force_floor_n >= 0.0) {
            return Err(DemError::invalid("force_floor", "must be ≥ 0"));
        }
        for (k, v) in [("dt_start", self.dt_start_s), ("dt_max", self.dt_max_s)] {
            if let Some(v) = v
                && !pos(v)
            {
                return Err(DemError::invalid(k, format!("{v} s; it must be > 0")));
            }
        }
        if !(self.f_inc > 1.0
            && self.f_dec > 0.0
            && self.f_dec < 1.0
            && self.f_alpha > 0.0
            && self.f_alpha <= 1.0)
            || !(self.alpha_start > 0.0 && self.alpha_start < 1.0)
        {
            return Err(DemError::invalid(
                "fire",
                "need f_inc > 1, 0 < f_dec < 1, 0 < f_alpha ≤ 1, 0 < alpha_start < 1",
            ));
        }
        if self.max_steps == 0 {
            return Err(DemError::invalid("max_steps", "must be ≥ 1"));
        }
        Ok(())
    }
}

/// What a minimisation did.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FireReport {
    /// steps taken
    pub steps: u64,
    /// whether the force criterion was met
    pub converged: bool,
    /// largest residual force at the end [N]
    pub max_residual_n: f64,
    /// the force scale the tolerance multiplied [N]
    pub force_scale_n: f64,
    /// elastic energy at the end [J]
    pub elastic_energy_j: f64,
    /// times the system was stopped (P ≤ 0)
    pub resets: u64,
    /// the step at the end [s]
    pub final_dt_s: f64,
}

fn mean_contact_force<const D: usize>(sys: &System<D>) -> f64 {
    let cs = contacts(sys);
    if cs.is_empty() {
        0.0
    } else {
        cs.iter().map(|c| c.force_magnitude()).sum::<f64>() / cs.len() as f64
    }
}

fn zero_velocities<const D: usize>(sys: &mut System<D>) {
    let p = &mut sys.particles;
    for c in 0..D {
        p.vel[c].iter_mut().for_each(|v| *v = 0.0);
    }
    if let Some(r) = p.rot.as_mut() {
        for w in r.omega.iter_mut() {
            w.iter_mut().for_each(|x| *x = 0.0);
        }
    }
}

/// The FIRE step bounds (start, max) [s] for the current contacts, or `None` without any.
pub fn step_bounds<const D: usize>(sys: &System<D>) -> Option<(f64, f64)> {
    let t = sys.contact_timescales(0.0).static_period_s?;
    Some((t / 50.0, t / 10.0))
}

/// Minimises the energy of `sys` (see the module documentation).
pub fn minimize<const D: usize>(sys: &mut System<D>, o: &FireOptions) -> Result<FireReport, DemError> {
    o.validate()?;
    let saved = (sys.dt, sys.numerical_damping, sys.time, sys.step_count);
    let motions: Vec<_> = sys.walls.iter().map(|w| (w.motion.clone(), w.speed_n)).collect();
    for w in &mut sys.walls {
        w.motion = WallMotion::Fixed;
        w.velocity = [0.0; D];
        w.speed_n = 0.0;
    }
    sys.numerical_damping = 0.0;
    zero_velocities(sys);
    let result = run(sys, o);
    zero_velocities(sys);
    for (w, (m, s)) in sys.walls.iter_mut().zip(motions) {
        w.motion = m;
        w.speed_n = s;
        w.velocity = [0.0; D];
    }
    sys.dt = saved.0;
    sys.numerical_damping = saved.1;
    sys.time = saved.2;
    sys.step_count = saved.3;
    let refreshed = sys.refresh();
    let report = result?;
    refreshed?;
    Ok(FireReport {
        max_residual_n: max_residual_force(sys),
        elastic_energy_j: sys.elastic_energy(),
        ..report
    })
}

fn run<const D: usize>(sys: &mut System<D>, o: &FireOptions) -> Result<FireReport, DemError> {
    sys.refresh()?;
    let (dt0, dt_cap) = match step_bounds(sys) {
        Some(b) => b,
        None => (sys.dt, 5.0 * sys.dt),
    };
    let dt0 = o.dt_start_s.unwrap_or(dt0);
    let dt_max = o.dt_max_s.unwrap_or(dt_cap).max(dt0);
    let mut dt = dt0;
    let mut alpha = o.alpha_start;
    let mut since_reset: u32 = 0;
    let mut resets = 0u64;
    let mut scale = mean_contact_force(sys).max(o.force_floor_n);
    let g = sys.gravity.at(sys.time);
    let mut steps = 0u64;
    let mut converged = false;
    let mut res = max_residual_force(sys);
    while steps < o.max_steps {
        if res <= o.force_tolerance * scale {
            converged = true;
            break;
        }
        sys.dt = dt;
        sys.step()?;
        steps += 1;
        if steps.is_multiple_of(100) {
            scale = mean_contact_force(sys).max(o.force_floor_n);
        }
        // power, norms and the residual in one pass
        let p = &mut sys.particles;
        let (mut pw, mut v2, mut f2, mut res2) = (0.0, 0.0, 0.0, 0.0f64);
        for i in 0..p.len() {
            if p.inv_mass[i] == 0.0 {
                continue;
            }
            let mut fi2 = 0.0;
            for c in 0..D {
                let f = p.force[c][i] + p.mass[i] * g[c];
                let v = p.vel[c][i];
                pw += f * v;
                v2 += v * v;
                fi2 += f * f;
            }
            f2 += fi2;
            res2 = res2.max(fi2);
        }
        res = res2.sqrt();
        let (mut w2, mut t2) = (0.0, 0.0);
        if let Some(r) = p.rot.as_ref() {
            for &c in Rotation::components(D) {
                for i in 0..r.omega[c].len() {
                    if r.inv_inertia[i] == 0.0 {
                        continue;
                    }
                    let (w, t) = (r.omega[c][i], r.torque[c][i]);
                    pw += t * w;
                    w2 += w * w;
                    t2 += t * t;
                }
            }
        }
        if pw > 0.0 {
            // mix v towards F̂|v|
            let kv = if f2 > 0.0 { alpha * (v2 / f2).sqrt() } else { 0.0 };
            for c in 0..D {
                for i in 0..p.len() {
                    if p.inv_mass[i] == 0.0 {
                        continue;
                    }
                    let f = p.force[c][i] + p.mass[i] * g[c];
                    p.vel[c][i] = (1.0 - alpha) * p.vel[c][i] + kv * f;
                }
            }
            if let Some(r) = p.rot.as_mut() {
                let kw = if t2 > 0.0 { alpha * (w2 / t2).sqrt() } else { 0.0 };
                for &c in Rotation::components(D) {
                    for i in 0..r.omega[c].len() {
                        if r.inv_inertia[i] == 0.0 {
                            continue;
                        }
                        r.omega[c][i] = (1.0 - alpha) * r.omega[c][i] + kw * r.torque[c][i];
                    }
                }
            }
            since_reset += 1;
            if since_reset > o.n_min {
                dt = (dt * o.f_inc).min(dt_max);
                alpha *= o.f_alpha;
            }
        } else {
            zero_velocities(sys);
            dt = (dt * o.f_dec).max(0.02 * dt0);
            alpha = o.alpha_start;
            since_reset = 0;
            resets += 1;
        }
    }
    if !converged && res <= o.force_tolerance * scale {
        converged = true;
    }
    Ok(FireReport {
        steps,
        converged,
        max_residual_n: res,
        force_scale_n: scale,
        elastic_energy_j: sys.elastic_energy(),
        resets,
        final_dt_s: dt,
    })
}
