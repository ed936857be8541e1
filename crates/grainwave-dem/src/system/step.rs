//! The time step.
use super::System;
use crate::integrator::kernels;
use crate::particles::Rotation;
use crate::{DemError, Integrator, forces};

/// What [`System::step_with_walls`] calls on the walls after the force evaluation.
type WallHook<'a, const D: usize> = &'a mut dyn FnMut(&mut [crate::Wall<D>]);

impl<const D: usize> System<D> {
    /// Advances the system by one time step.
    pub fn step(&mut self) -> Result<(), DemError> {
        self.step_then(false, None)
    }

    /// One step, as [`System::step`], with `walls` called on the walls right after the
    /// force evaluation, before anything reads the walls' forces: a decomposed run
    /// ([`crate::domain`]) sums each wall's force and stiffness over its ranks there, so
    /// that free and servo walls move under the push of all particles.
    pub fn step_with_walls(&mut self, walls: WallHook<'_, D>) -> Result<(), DemError> {
        self.step_then(false, Some(walls))
    }

    /// Advances the system by `steps` time steps: the same states as as many calls of
    /// [`System::step`] (bitwise), for callers that look only at the end. Between steps
    /// that the dense kernel computes without walls, rotation, fixed particles, numerical
    /// damping or varying gravity, the second Verlet half of one step and the first half of
    /// the next run as one pass over the particles (the forces go from the kernel's records
    /// straight into both half kicks, and the particles' force arrays are written only by
    /// the last step): about a fifth fewer bytes moved per step.
    ///
    /// # Errors
    /// As [`System::step`], at the first step that fails. After a non-finite kinetic
    /// energy the velocities may be half a step ahead of the positions' step.
    pub fn advance(&mut self, steps: u64) -> Result<(), DemError> {
        for s in 0..steps {
            if let Err(e) = self.step_then(s + 1 < steps, None) {
                self.ahead = None;
                return Err(e);
            }
        }
        Ok(())
    }

    /// One step; with `more`, another step follows with nothing in between, so this one may
    /// end with the next one's first half ([`System::advance`]).
    fn step_then(&mut self, more: bool, reduce_walls: Option<WallHook<'_, D>>) -> Result<(), DemError> {
        let dt = self.dt;
        let h = 0.5 * dt;
        let g0 = self.gravity.at(self.time);
        let before = (
            self.totals.wall_power_w,
            self.totals.damping_power_w,
            self.gravity_power(&g0),
        );
        for w in &mut self.walls {
            w.servo_update(w.stiffness, dt);
        }
        let mut vmax_c = [0.0f64; D];
        let vv = self.integrator == Integrator::VelocityVerlet;
        // the integration loops on the team's threads for large systems (same numbers on any
        // number of threads)
        let team = self.team();
        {
            // the dense kernel's position records written in the same pass, when it is ready
            let fused = if let Some(v) = self.ahead.take() {
                // done by the previous step's last pass
                Some(v)
            } else if vv && self.dense_selected() {
                let build = self.neighbors.builds;
                let ws = &mut self.neighbors.dense;
                forces::dense::kick_drift_pack(&team, &mut self.particles, ws, build, h, dt, g0)
            } else {
                None
            };
            let p = &mut self.particles;
            if let Some(v) = fused {
                vmax_c = v;
            } else if vv {
                vmax_c = kernels::kick_drift_blocks(
                    &team,
                    p.pos.each_mut().map(|s| s.as_mut_slice()),
                    p.vel.each_mut().map(|s| s.as_mut_slice()),
                    p.force.each_ref().map(|s| s.as_slice()),
                    &p.inv_mass,
                    h,
                    dt,
                    g0,
                );
            } else {
                for c in 0..D {
                    vmax_c[c] =
                        kernels::euler(&mut p.pos[c], &mut p.vel[c], &p.force[c], &p.inv_mass, dt, g0[c]);
                }
            }
            if let Some(r) = p.rot.as_mut() {
                let k = if vv { h } else { dt };
                for &c in Rotation::components(D) {
                    for ((w, t), ii) in r.omega[c].iter_mut().zip(&r.torque[c]).zip(&r.inv_inertia) {
                        *w += k * t * ii;
                    }
                }
            }
        }
        for w in &mut self.walls {
            if vv {
                w.free_kick(h, &g0);
                w.free_drift(dt);
            } else {
                w.free_drift(dt);
                w.free_kick(dt, &g0);
            }
        }
        self.hold_fixed();
        // every particle moved at most dt·|v|max this step (|v|max ≤ the norm of the component maxima)
        let vmax = vmax_c.iter().map(|v| v * v).sum::<f64>().sqrt();
        self.disp_bound += dt * vmax;
        if let Err(e) = self.check_travel(vmax) {
            self.ahead = None;
            return Err(e);
        }
        self.time = (self.step_count + 1) as f64 * dt;
        for w in &mut self.walls {
            let p0 = w.point;
            w.advance(self.time, dt);
            let d: f64 = (0..D).map(|c| (w.point[c] - p0[c]).powi(2)).sum::<f64>().sqrt()
                + if w.is_free() { (dt * w.speed_n).abs() } else { 0.0 };
            self.wall_bound += d;
        }
        if let Err(e) = self.rebuild_if_needed() {
            self.neighbors.dense.invalidate_records();
            return Err(e);
        }
        // the dense kernel's forces straight from its records into the second Verlet half,
        // when nothing else adds forces (no walls, no numerical damping)
        let defer = vv && self.walls.is_empty() && self.numerical_damping == 0.0 && self.dense_selected();
        self.neighbors.dense.defer_unpack(defer);
        self.compute_forces();
        if let Some(f) = reduce_walls {
            f(&mut self.walls);
        }
        let g1 = self.gravity.at(self.time);
        let numerical = self.apply_numerical_damping(&g1);
        let mut ke = 0.0;
        // the next step's first half in the same pass: only where that step would run the
        // fused first half with these forces and this gravity, and this one is stable so far
        let ahead = more
            && defer
            && self.particles.rot.is_none()
            && self.fixed.is_empty()
            && !self.gravity.is_varying()
            && self.check_stability().is_ok();
        {
            let hv = if vv { h } else { 0.0 };
            let (p, ws, groups) = (
                &mut self.particles,
                &mut self.neighbors.dense,
                &mut self.ke_groups,
            );
            let fused = if ahead {
                forces::dense::unpack_kick_energy_drift(&team, p, ws, h, dt, g1, groups).map(|(e, v)| {
                    self.ahead = Some(v);
                    e
                })
            } else {
                forces::dense::unpack_kick_energy(&team, p, ws, hv, g1, groups)
            };
            let per_axis = fused.unwrap_or_else(|| {
                kernels::kick_energy_blocks(
                    &team,
                    p.vel.each_mut().map(|s| s.as_mut_slice()),
                    p.force.each_ref().map(|s| s.as_slice()),
                    &p.inv_mass,
                    &p.mass,
                    hv,
                    g1,
                    groups,
                )
            });
            for e in per_axis {
                ke += e;
            }
            if let Some(r) = p.rot.as_mut() {
                for &c in Rotation::components(D) {
                    for (((w, t), ii), inertia) in r.omega[c]
                        .iter_mut()
                        .zip(&r.torque[c])
                        .zip(&r.inv_inertia)
                        .zip(&r.inertia)
                    {
                        *w += hv * t * ii;
                        ke += inertia * *w * *w;
                    }
                }
            }
        }
        if vv {
            for w in &mut self.walls {
                w.free_kick(h, &g1);
            }
        }
        for &i in &self.fixed {
            for c in 0..D {
                ke -= self.particles.mass[i] * self.particles.vel[c][i].powi(2);
            }
        }
        self.hold_fixed();
        self.kinetic_j = 0.5 * ke;
        let after = (
            self.totals.wall_power_w,
            self.totals.damping_power_w + numerical,
            self.gravity_power(&g1),
        );
        if vv {
            self.ledger.work_in_j += h * (before.0 + after.0) + h * (before.2 + after.2);
            self.ledger.dissipated_j += h * (before.1 + after.1);
        } else {
            self.ledger.work_in_j += dt * (before.0 + before.2);
            self.ledger.dissipated_j += dt * before.1;
        }
        // the frictional contacts' dissipation comes integrated over this step
        self.ledger.dissipated_j += self.totals.dissipated_step_j;
        self.step_count += 1;
        self.check_stability()
    }

    /// Power of a time-varying gravity on the particles, Σ m g·v [W] (0 for constant gravity,
    /// whose potential is part of the energy instead).
    fn gravity_power(&self, g: &[f64; D]) -> f64 {
        if !self.gravity.is_varying() {
            return 0.0;
        }
        let p = &self.particles;
        let mut pw = 0.0;
        let owned = self.owned();
        for c in 0..D {
            if g[c] == 0.0 {
                continue;
            }
            for (m, v) in p.mass.iter().zip(&p.vel[c]).take(owned) {
                pw += m * g[c] * v;
            }
        }
        pw
    }

    /// Cundall's local damping: each force component loses α|F| against the velocity
    /// (F including gravity). Returns the power it dissipates [W].
    fn apply_numerical_damping(&mut self, g: &[f64; D]) -> f64 {
        let a = self.numerical_damping;
        if a == 0.0 {
            return 0.0;
        }
        let owned = self.owned();
        let p = &mut self.particles;
        let mut pw = 0.0;
        for c in 0..D {
            for i in 0..p.len() {
                if p.inv_mass[i] == 0.0 {
                    continue;
                }
                let total = p.force[c][i] + p.mass[i] * g[c];
                let v = p.vel[c][i];
                let df = -a * total.abs() * v.signum();
                p.force[c][i] += df;
                if i < owned {
                    pw -= df * v;
                }
            }
        }
        if let Some(r) = p.rot.as_mut() {
            for &c in Rotation::components(D) {
                for i in 0..r.omega[c].len() {
                    let w = r.omega[c][i];
                    let dt_ = -a * r.torque[c][i].abs() * w.signum();
                    r.torque[c][i] += dt_;
                    if i < owned {
                        pw -= dt_ * w;
                    }
                }
            }
        }
        pw
    }
}
