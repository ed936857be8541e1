//! Restoring a [`Checkpoint`] onto a system built from the same scenario (see
//! [`super::checkpoint`]).
use super::System;
use super::checkpoint::{AXES, CHECKPOINT_FORMAT, Checkpoint, CheckpointArray, bad, mismatch};
use crate::DemError;
use crate::forces::ContactRecord;

impl<const D: usize> System<D> {
    /// Continues from `cp` on this system, which must be built from the same scenario (same
    /// particle count, walls, laws, time step, box periodicity): afterwards the system steps
    /// exactly as the one `cp` was taken from. Errors name the checkpoint array or the
    /// quantity that does not match; on error the system may be partly overwritten.
    pub fn restore(&mut self, cp: &Checkpoint) -> Result<(), DemError> {
        self.check_compatible(cp)?;
        let pos = self.restore_particles(cp)?;
        self.restore_box(cp)?;
        self.restore_neighbour_lists(cp)?;
        self.particles.pos = pos;
        self.restore_walls(cp)?;
        self.restore_contact_state(cp)?;
        self.restore_records(cp)?;
        self.restore_remaps(cp)?;
        self.restore_totals(cp)
    }

    /// Checks that `cp` can be restored onto this system: its format, dimension, particle
    /// count, time step, Verlet skin, walls, friction, contact records and rotation.
    fn check_compatible(&self, cp: &Checkpoint) -> Result<(), DemError> {
        let format = cp.format()?;
        if format != CHECKPOINT_FORMAT {
            return Err(bad(
                "format",
                format!("is \"{format}\"; this grainwave reads \"{CHECKPOINT_FORMAT}\""),
            ));
        }
        let d = cp.dimension()?;
        if d != D {
            return Err(mismatch(
                "dimension",
                format!("the checkpoint is {d}-D, the scenario {D}-D"),
            ));
        }
        let n = self.particles.len();
        let n_cp = cp.particle_count()?;
        if n_cp != n {
            return Err(mismatch(
                "particles",
                format!("the checkpoint holds {n_cp} particles, the scenario builds {n}"),
            ));
        }
        let dt = cp.dt_s()?;
        if dt.to_bits() != self.dt.to_bits() {
            return Err(mismatch(
                "simulation.timestep",
                format!(
                    "the checkpoint's time step is {dt:e} s, the scenario's {:e} s",
                    self.dt
                ),
            ));
        }
        let skin = cp.scalar("skin_m")?;
        if skin.to_bits() != self.neighbors.skin.to_bits() {
            return Err(mismatch(
                "neighbor.skin",
                format!(
                    "the checkpoint's Verlet skin is {skin:e} m, the scenario's {:e} m",
                    self.neighbors.skin
                ),
            ));
        }
        let names = cp.strings("wall_names")?;
        let mine: Vec<&str> = self.walls.iter().map(|w| w.name.as_str()).collect();
        if names.len() != mine.len() || names.iter().zip(&mine).any(|(a, b)| a != b) {
            return Err(mismatch(
                "walls",
                format!("the checkpoint has walls {names:?}, the scenario {mine:?}"),
            ));
        }
        let friction = cp.flag("friction")?;
        if friction != self.history.is_some() {
            return Err(mismatch(
                "contact.tangential",
                format!(
                    "the checkpoint was taken {} friction, the scenario runs {} it",
                    if friction { "with" } else { "without" },
                    if self.history.is_some() { "with" } else { "without" }
                ),
            ));
        }
        let record = cp.flag("record")?;
        if record != self.record.is_some() {
            return Err(mismatch(
                "contact records",
                format!(
                    "the checkpointed run {} per-contact records, this one {} (they select the force kernel): keep the same [[sensors]], [front] and output.network",
                    if record { "kept" } else { "did not keep" },
                    if self.record.is_some() { "does" } else { "does not" }
                ),
            ));
        }
        let rotation = cp.flag("rotation")?;
        if rotation != self.particles.rot.is_some() {
            return Err(mismatch(
                "rotation",
                "the checkpoint and the scenario differ in whether particles rotate",
            ));
        }
        Ok(())
    }

    /// Restores the particles: species, radii, velocities, forces, masses, ids and the
    /// rotation state, with the positions at the last neighbour build; returns the current
    /// positions (set after the neighbour lists are rebuilt). Also the fixed particles and
    /// the smallest radius.
    fn restore_particles(&mut self, cp: &Checkpoint) -> Result<[Vec<f64>; D], DemError> {
        let n = self.particles.len();
        // particles: everything but the positions first
        let species = match cp.get("species")? {
            CheckpointArray::U16(v) if v.len() == n => v.clone(),
            other => {
                return Err(bad(
                    "species",
                    format!("expected {n} uint16, found {} {}", other.len(), other.type_name()),
                ));
            }
        };
        if let Some(i) = species.iter().position(|&s| s as usize >= self.species.len()) {
            return Err(mismatch(
                "species",
                format!(
                    "particle slot {i} has species {}, the scenario defines {}",
                    species[i],
                    self.species.len()
                ),
            ));
        }
        let radius = cp.f64s("radius", Some(n))?.to_vec();
        if let Some(i) = radius.iter().position(|&r| r <= 0.0) {
            return Err(bad("radius", format!("value {i} is {} (must be > 0)", radius[i])));
        }
        let mut pos: [Vec<f64>; D] = std::array::from_fn(|_| Vec::new());
        let mut ref_pos: [Vec<f64>; D] = std::array::from_fn(|_| Vec::new());
        {
            let p = &mut self.particles;
            for c in 0..D {
                let a = AXES[c];
                pos[c] = cp.f64s(&format!("position_{a}"), Some(n))?.to_vec();
                ref_pos[c] = cp.f64s(&format!("reference_position_{a}"), Some(n))?.to_vec();
                p.vel[c] = cp.f64s(&format!("velocity_{a}"), Some(n))?.to_vec();
                p.force[c] = cp.f64s(&format!("force_{a}"), Some(n))?.to_vec();
            }
            p.mass = cp.f64s("mass", Some(n))?.to_vec();
            p.inv_mass = cp.f64s("inv_mass", Some(n))?.to_vec();
            p.radius = radius;
            p.species = species;
            let input = cp.u32s("id", Some(n))?.to_vec();
            let mut seen = vec![false; n];
            for &k in &input {
                let k = k as usize;
                if k >= n || std::mem::replace(&mut seen[k], true) {
                    return Err(bad("id", format!("is not a permutation of 0..{n}")));
                }
            }
            // the ids: the checkpoint's own (checkpoints of older versions have none: the
            // scenario's, by input index)
            p.tag = match cp.arrays.get("particle_id") {
                Some(CheckpointArray::U64(v)) if v.len() == n => v.clone(),
                Some(other) => {
                    return Err(bad(
                        "particle_id",
                        format!("expected {n} uint64, found {} {}", other.len(), other.type_name()),
                    ));
                }
                None => {
                    let by_input: Vec<u64> = p.slots_in_input_order().iter().map(|&s| p.tag[s]).collect();
                    input.iter().map(|&k| by_input[k as usize]).collect()
                }
            };
            p.id = input;
            if let Some((tag, _, _)) = p.duplicate_tag() {
                return Err(bad("particle_id", format!("gives id {tag} to two particles")));
            }
            if let Some(r) = p.rot.as_mut() {
                for k in 0..3 {
                    let w = cp.f64s(&format!("angular_velocity_{}", AXES[k]), None)?;
                    let t = cp.f64s(&format!("torque_{}", AXES[k]), None)?;
                    if w.len() != r.omega[k].len() || t.len() != r.torque[k].len() {
                        return Err(bad(
                            &format!("angular_velocity_{}", AXES[k]),
                            format!("has {} values, expected {}", w.len(), r.omega[k].len()),
                        ));
                    }
                    r.omega[k] = w.to_vec();
                    r.torque[k] = t.to_vec();
                }
                r.inertia = cp.f64s("inertia", Some(n))?.to_vec();
                r.inv_inertia = cp.f64s("inv_inertia", Some(n))?.to_vec();
            }
            p.pos = ref_pos.clone();
        }
        self.fixed = (0..n).filter(|&i| self.particles.inv_mass[i] == 0.0).collect();
        self.r_min = self.particles.min_radius();
        Ok(pos)
    }

    /// Restores the box bounds, after checking its periodic axes.
    fn restore_box(&mut self, cp: &Checkpoint) -> Result<(), DemError> {
        let periodic = match cp.get("box_periodic")? {
            CheckpointArray::Bool(v) if v.len() == D => v.clone(),
            other => {
                return Err(bad(
                    "box_periodic",
                    format!("expected {D} bool, found {} {}", other.len(), other.type_name()),
                ));
            }
        };
        if periodic != self.simbox.periodic {
            return Err(mismatch(
                "box.periodic",
                format!(
                    "the checkpoint's periodic axes are {periodic:?}, the scenario's {:?}",
                    self.simbox.periodic
                ),
            ));
        }
        // open axes are unbounded (±∞)
        let lo = cp.bounds("box_lo", D)?;
        let hi = cp.bounds("box_hi", D)?;
        self.simbox.lo.copy_from_slice(&lo);
        self.simbox.hi.copy_from_slice(&hi);
        Ok(())
    }

    /// Rebuilds the neighbour lists from the particles and walls at their reference
    /// positions and checks them against the stored ones; restores the build count.
    fn restore_neighbour_lists(&mut self, cp: &Checkpoint) -> Result<(), DemError> {
        let n = self.particles.len();
        let nw = self.walls.len();
        // walls at their reference points, to rebuild the lists of the last build
        let mut wall_ref = vec![[0.0; D]; nw];
        for c in 0..D {
            let r = cp.f64s(&format!("wall_reference_{}", AXES[c]), Some(nw))?;
            for (w, x) in wall_ref.iter_mut().zip(r) {
                w[c] = *x;
            }
        }
        for (w, r) in self.walls.iter_mut().zip(&wall_ref) {
            w.point = *r;
        }
        self.neighbors
            .build(&self.particles, &self.walls, &self.simbox, &self.laws)?;
        let start = cp.u32s("pair_start", Some(n + 1))?;
        let j = cp.u32s("pair_j", None)?;
        if start != self.neighbors.pairs.start.as_slice() || j != self.neighbors.pairs.j.as_slice() {
            return Err(mismatch(
                "neighbour list",
                "the pair list rebuilt from the checkpoint's reference positions differs from the stored one (another grainwave version or scenario?)",
            ));
        }
        for (k, l) in self.neighbors.walls.iter().enumerate() {
            let name = format!("wall_{k}_list");
            if cp.u32s(&name, None)? != l.i.as_slice() {
                return Err(mismatch(
                    "neighbour list",
                    format!(
                        "the candidate list of wall `{}` differs from the stored one",
                        self.walls[k].name
                    ),
                ));
            }
        }
        let builds = cp.u64s("neighbor_builds", Some(1))?[0];
        self.neighbors.builds = builds;
        // the frictional loop's maps are keyed on the build count, which now restarts from
        // the checkpoint's: make them anew
        self.friction_ws = Default::default();
        Ok(())
    }

    /// Restores the wall motion state: points, reference points, velocities, forces, speeds
    /// and stiffnesses.
    fn restore_walls(&mut self, cp: &Checkpoint) -> Result<(), DemError> {
        let nw = self.walls.len();
        // wall motion state
        for c in 0..D {
            let a = AXES[c];
            let point = cp.f64s(&format!("wall_point_{a}"), Some(nw))?;
            let point0 = cp.f64s(&format!("wall_point0_{a}"), Some(nw))?;
            let vel = cp.f64s(&format!("wall_velocity_{a}"), Some(nw))?;
            let force = cp.f64s(&format!("wall_force_{a}"), Some(nw))?;
            for (k, w) in self.walls.iter_mut().enumerate() {
                w.point[c] = point[k];
                w.point0[c] = point0[k];
                w.velocity[c] = vel[k];
                w.force[c] = force[k];
            }
        }
        let speed = cp.f64s("wall_speed_n", Some(nw))?;
        let stiffness = cp.f64s("wall_stiffness", Some(nw))?;
        for (k, w) in self.walls.iter_mut().enumerate() {
            w.speed_n = speed[k];
            w.stiffness = stiffness[k];
        }
        Ok(())
    }

    /// Restores the contact state: the tangential histories (with friction) and the dashpot
    /// state of the pair and wall contacts.
    fn restore_contact_state(&mut self, cp: &Checkpoint) -> Result<(), DemError> {
        let nw = self.walls.len();
        // contact state
        if self.history.is_some() {
            self.history = Some(cp.history("history", self.neighbors.pairs.len())?);
            for k in 0..nw {
                self.wall_history[k] =
                    cp.history(&format!("wall_{k}_history"), self.neighbors.walls[k].i.len())?;
            }
        }
        if self.history.is_none() && cp.has("dashpot_a") {
            self.dashpot = cp.history("dashpot", self.neighbors.pairs.len())?;
            self.wall_dashpot = (0..nw)
                .map(|k| cp.history(&format!("wall_{k}_dashpot"), self.neighbors.walls[k].i.len()))
                .collect::<Result<_, _>>()?;
        } else {
            self.dashpot = Default::default();
            self.wall_dashpot = Vec::new();
        }
        Ok(())
    }

    /// Restores the per-contact records, when this system keeps them.
    fn restore_records(&mut self, cp: &Checkpoint) -> Result<(), DemError> {
        let nw = self.walls.len();
        if self.record.is_some() {
            let counts = cp.u64s("record_walls", Some(3))?;
            if counts.iter().any(|&c| c as usize > nw) {
                return Err(bad(
                    "record_walls",
                    format!("{counts:?}: more walls than the {nw} walls"),
                ));
            }
            let np = self.neighbors.pairs.len();
            let mut r = ContactRecord {
                pair_overlap: cp.f64s("record_pair_overlap", Some(np))?.to_vec(),
                pair_force: cp.f64s("record_pair_force", Some(np))?.to_vec(),
                pair_tangential: cp.tangential("record_pair_tangential")?,
                ..Default::default()
            };
            for k in 0..counts[0] as usize {
                r.wall_overlap
                    .push(cp.f64s(&format!("record_wall_{k}_overlap"), None)?.to_vec());
            }
            for k in 0..counts[1] as usize {
                r.wall_force
                    .push(cp.f64s(&format!("record_wall_{k}_force"), None)?.to_vec());
            }
            for k in 0..counts[2] as usize {
                r.wall_tangential
                    .push(cp.tangential(&format!("record_wall_{k}_tangential"))?);
            }
            self.record = Some(r);
        }
        Ok(())
    }

    /// Restores the contact index remaps of the pair and wall lists, if any.
    fn restore_remaps(&mut self, cp: &Checkpoint) -> Result<(), DemError> {
        let nw = self.walls.len();
        if cp.flag("remapped")? {
            self.pair_map = Some(cp.u32s("pair_remap", None)?.to_vec());
            let mut maps = Vec::with_capacity(nw);
            for k in 0..nw {
                let name = format!("wall_{k}_remap");
                if cp.has(&name) {
                    maps.push(cp.u32s(&name, None)?.to_vec());
                }
            }
            self.wall_maps = Some(maps);
        } else {
            self.pair_map = None;
            self.wall_maps = None;
        }
        Ok(())
    }

    /// Restores the force totals, kinetic energy, energy ledger, displacement bounds,
    /// numerical damping and the clock.
    fn restore_totals(&mut self, cp: &Checkpoint) -> Result<(), DemError> {
        // totals, energies, clock
        let t = cp.f64s("force_totals", Some(4))?;
        self.totals.elastic_energy_j = t[0];
        self.totals.damping_power_w = t[1];
        self.totals.wall_power_w = t[2];
        self.totals.max_overlap_m = t[3];
        self.totals.escaped = None;
        self.kinetic_j = cp.scalar("kinetic_j")?;
        let l = cp.f64s("ledger_j", Some(3))?;
        self.ledger.initial_j = l[0];
        self.ledger.work_in_j = l[1];
        self.ledger.dissipated_j = l[2];
        let b = cp.f64s("displacement_bounds_m", Some(2))?;
        self.disp_bound = b[0];
        self.wall_bound = b[1];
        self.numerical_damping = cp.scalar("numerical_damping")?;
        self.time = cp.time_s()?;
        self.step_count = cp.step_count()?;
        Ok(())
    }
}
