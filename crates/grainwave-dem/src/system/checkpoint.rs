//! Checkpoints: every quantity that decides the following steps, so that N steps,
//! [`System::checkpoint`], [`System::restore`] and M steps give bit for bit the state of
//! N + M uninterrupted steps (at the same thread count).
//!
//! A checkpoint holds the clock (time, step, dt), the particles in slot order (positions,
//! velocities, forces, angular velocities, torques, radii, masses, species, ids), the
//! neighbour lists' reference positions and wall points with their slot lists (so the
//! restored lists are the same and are rebuilt at the same steps), the tangential spring
//! history of pairs and wall contacts, every wall's motion state (point, velocity, force,
//! speed along the normal of servo and free walls, contact stiffness), the energy ledger,
//! the totals of the last force evaluation and the per-contact record. The laws, species,
//! walls' kinds and the box's periodicity come from the system it is restored onto, which
//! must be built from the same scenario ([`System::restore`] checks what it can).
//!
//! The checkpoint is a table of named one-dimensional arrays ([`CheckpointArray`]); vector
//! quantities have one array per component (`position_x`, `position_y`, ...).
//! `grainwave_sim::checkpoint` writes it as a `.npz` archive.
use super::System;
use crate::DemError;
use crate::forces::frictional::History;
use std::collections::BTreeMap;

/// The format name and version of a checkpoint (the `format` entry).
pub const CHECKPOINT_FORMAT: &str = "grainwave.checkpoint.v1";

/// One named array of a checkpoint.
#[derive(Debug, Clone, PartialEq)]
pub enum CheckpointArray {
    /// float64 values (bit-exact)
    F64(Vec<f64>),
    /// uint64 values
    U64(Vec<u64>),
    /// uint32 values (slots, list indices)
    U32(Vec<u32>),
    /// uint16 values (species indices)
    U16(Vec<u16>),
    /// booleans (flags)
    Bool(Vec<bool>),
    /// strings (names)
    Str(Vec<String>),
}

impl CheckpointArray {
    /// Number of elements.
    pub fn len(&self) -> usize {
        match self {
            CheckpointArray::F64(v) => v.len(),
            CheckpointArray::U64(v) => v.len(),
            CheckpointArray::U32(v) => v.len(),
            CheckpointArray::U16(v) => v.len(),
            CheckpointArray::Bool(v) => v.len(),
            CheckpointArray::Str(v) => v.len(),
        }
    }

    /// True without elements.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The element type, as in messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            CheckpointArray::F64(_) => "float64",
            CheckpointArray::U64(_) => "uint64",
            CheckpointArray::U32(_) => "uint32",
            CheckpointArray::U16(_) => "uint16",
            CheckpointArray::Bool(_) => "bool",
            CheckpointArray::Str(_) => "str",
        }
    }
}

/// The state of a [`System`] that decides its following steps (see the module docs).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Checkpoint {
    /// name → array
    pub arrays: BTreeMap<String, CheckpointArray>,
}

pub(super) fn bad(name: &str, message: impl Into<String>) -> DemError {
    DemError::invalid(format!("checkpoint array `{name}`"), message)
}

pub(super) fn mismatch(what: &str, message: impl Into<String>) -> DemError {
    DemError::invalid(
        format!("checkpoint ({what})"),
        format!(
            "{}; a checkpoint continues only the scenario that wrote it",
            message.into()
        ),
    )
}

pub(super) const AXES: [&str; 3] = ["x", "y", "z"];

impl Checkpoint {
    pub(super) fn get(&self, name: &str) -> Result<&CheckpointArray, DemError> {
        self.arrays
            .get(name)
            .ok_or_else(|| bad(name, "missing (the file is not a complete grainwave checkpoint)"))
    }

    pub(super) fn has(&self, name: &str) -> bool {
        self.arrays.contains_key(name)
    }

    pub(super) fn f64s(&self, name: &str, len: Option<usize>) -> Result<&[f64], DemError> {
        let v = match self.get(name)? {
            CheckpointArray::F64(v) => v,
            other => return Err(bad(name, format!("is {}, expected float64", other.type_name()))),
        };
        if let Some(n) = len
            && v.len() != n
        {
            return Err(bad(name, format!("has {} values, expected {n}", v.len())));
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(bad(name, format!("value {i} is {} (not finite)", v[i])));
        }
        Ok(v)
    }

    pub(super) fn bounds(&self, name: &str, len: usize) -> Result<Vec<f64>, DemError> {
        match self.get(name)? {
            CheckpointArray::F64(v) if v.len() != len => {
                Err(bad(name, format!("has {} values, expected {len}", v.len())))
            }
            CheckpointArray::F64(v) if v.iter().any(|x| x.is_nan()) => Err(bad(name, "holds a NaN")),
            CheckpointArray::F64(v) => Ok(v.clone()),
            other => Err(bad(name, format!("is {}, expected float64", other.type_name()))),
        }
    }

    pub(super) fn scalar(&self, name: &str) -> Result<f64, DemError> {
        Ok(self.f64s(name, Some(1))?[0])
    }

    pub(super) fn u64s(&self, name: &str, len: Option<usize>) -> Result<&[u64], DemError> {
        match self.get(name)? {
            CheckpointArray::U64(v) if len.is_none_or(|n| n == v.len()) => Ok(v),
            CheckpointArray::U64(v) => Err(bad(name, format!("has {} values, expected {len:?}", v.len()))),
            other => Err(bad(name, format!("is {}, expected uint64", other.type_name()))),
        }
    }

    pub(super) fn u32s(&self, name: &str, len: Option<usize>) -> Result<&[u32], DemError> {
        match self.get(name)? {
            CheckpointArray::U32(v) if len.is_none_or(|n| n == v.len()) => Ok(v),
            CheckpointArray::U32(v) => Err(bad(
                name,
                format!("has {} values, expected {}", v.len(), len.unwrap_or(0)),
            )),
            other => Err(bad(name, format!("is {}, expected uint32", other.type_name()))),
        }
    }

    pub(super) fn flag(&self, name: &str) -> Result<bool, DemError> {
        match self.get(name)? {
            CheckpointArray::Bool(v) if v.len() == 1 => Ok(v[0]),
            other => Err(bad(
                name,
                format!("expected one bool, found {} {}", other.len(), other.type_name()),
            )),
        }
    }

    pub(super) fn strings(&self, name: &str) -> Result<&[String], DemError> {
        match self.get(name)? {
            CheckpointArray::Str(v) => Ok(v),
            other => Err(bad(name, format!("is {}, expected str", other.type_name()))),
        }
    }

    /// The format entry ([`CHECKPOINT_FORMAT`] for this version).
    pub fn format(&self) -> Result<&str, DemError> {
        match self.strings("format")? {
            [f] => Ok(f),
            _ => Err(bad("format", "expected one string")),
        }
    }

    /// The dimension of the system it was taken from.
    pub fn dimension(&self) -> Result<usize, DemError> {
        Ok(self.u64s("dimension", Some(1))?[0] as usize)
    }

    /// Steps taken when it was taken.
    pub fn step_count(&self) -> Result<u64, DemError> {
        Ok(self.u64s("step_count", Some(1))?[0])
    }

    /// Simulated time when it was taken [s].
    pub fn time_s(&self) -> Result<f64, DemError> {
        self.scalar("time_s")
    }

    /// The time step [s].
    pub fn dt_s(&self) -> Result<f64, DemError> {
        self.scalar("dt_s")
    }

    /// Number of particles.
    pub fn particle_count(&self) -> Result<usize, DemError> {
        Ok(self.f64s("radius", None)?.len())
    }

    fn put_f64(&mut self, name: impl Into<String>, v: Vec<f64>) {
        self.arrays.insert(name.into(), CheckpointArray::F64(v));
    }

    fn put_u32(&mut self, name: impl Into<String>, v: Vec<u32>) {
        self.arrays.insert(name.into(), CheckpointArray::U32(v));
    }

    fn put_flag(&mut self, name: &str, v: bool) {
        self.arrays.insert(name.into(), CheckpointArray::Bool(vec![v]));
    }

    fn put_history<const D: usize>(&mut self, prefix: &str, h: &History<D>) {
        for c in 0..D {
            self.put_f64(
                format!("{prefix}_ft_{}", AXES[c]),
                h.ft.iter().map(|f| f[c]).collect(),
            );
        }
        self.put_f64(format!("{prefix}_a"), h.a.clone());
        for c in 0..D {
            self.put_f64(
                format!("{prefix}_g_{}", AXES[c]),
                h.g.iter().map(|f| f[c]).collect(),
            );
        }
    }

    pub(super) fn history<const D: usize>(&self, prefix: &str, len: usize) -> Result<History<D>, DemError> {
        let a = self.f64s(&format!("{prefix}_a"), Some(len))?.to_vec();
        let mut ft = vec![[0.0; D]; len];
        for c in 0..D {
            let v = self.f64s(&format!("{prefix}_ft_{}", AXES[c]), Some(len))?;
            for (f, x) in ft.iter_mut().zip(v) {
                f[c] = *x;
            }
        }
        // the non-conservative force of the last step (zero in checkpoints written before
        // it was kept: their first step books its work to first order)
        let mut g = vec![[0.0; D]; len];
        for c in 0..D {
            let name = format!("{prefix}_g_{}", AXES[c]);
            if self.has(&name) {
                for (f, x) in g.iter_mut().zip(self.f64s(&name, Some(len))?) {
                    f[c] = *x;
                }
            }
        }
        Ok(History { ft, a, g })
    }

    fn put_tangential(&mut self, prefix: &str, v: &[[f64; 3]]) {
        for k in 0..3 {
            self.put_f64(format!("{prefix}_{}", AXES[k]), v.iter().map(|t| t[k]).collect());
        }
    }

    pub(super) fn tangential(&self, prefix: &str) -> Result<Vec<[f64; 3]>, DemError> {
        let x = self.f64s(&format!("{prefix}_x"), None)?;
        let mut out = vec![[0.0; 3]; x.len()];
        for k in 0..3 {
            let v = self.f64s(&format!("{prefix}_{}", AXES[k]), Some(x.len()))?;
            for (t, y) in out.iter_mut().zip(v) {
                t[k] = *y;
            }
        }
        Ok(out)
    }
}

impl<const D: usize> System<D> {
    /// Everything that decides the following steps (see [`Checkpoint`]).
    pub fn checkpoint(&self) -> Checkpoint {
        let mut cp = Checkpoint::default();
        let s = |v: &str| CheckpointArray::Str(vec![v.to_string()]);
        cp.arrays.insert("format".into(), s(CHECKPOINT_FORMAT));
        cp.arrays
            .insert("dimension".into(), CheckpointArray::U64(vec![D as u64]));
        cp.arrays
            .insert("step_count".into(), CheckpointArray::U64(vec![self.step_count]));
        cp.arrays.insert(
            "neighbor_builds".into(),
            CheckpointArray::U64(vec![self.neighbors.builds]),
        );
        cp.put_f64("time_s", vec![self.time]);
        cp.put_f64("dt_s", vec![self.dt]);
        cp.put_f64("skin_m", vec![self.neighbors.skin]);
        cp.put_f64("numerical_damping", vec![self.numerical_damping]);
        cp.put_f64("box_lo", self.simbox.lo.to_vec());
        cp.put_f64("box_hi", self.simbox.hi.to_vec());
        cp.arrays.insert(
            "box_periodic".into(),
            CheckpointArray::Bool(self.simbox.periodic.to_vec()),
        );
        cp.put_f64(
            "ledger_j",
            vec![
                self.ledger.initial_j,
                self.ledger.work_in_j,
                self.ledger.dissipated_j,
            ],
        );
        let t = &self.totals;
        cp.put_f64(
            "force_totals",
            vec![
                t.elastic_energy_j,
                t.damping_power_w,
                t.wall_power_w,
                t.max_overlap_m,
            ],
        );
        cp.put_f64("kinetic_j", vec![self.kinetic_j]);
        cp.put_f64("displacement_bounds_m", vec![self.disp_bound, self.wall_bound]);
        // particles, in slot order
        let p = &self.particles;
        for c in 0..D {
            let a = AXES[c];
            cp.put_f64(format!("position_{a}"), p.pos[c].clone());
            cp.put_f64(format!("velocity_{a}"), p.vel[c].clone());
            cp.put_f64(format!("force_{a}"), p.force[c].clone());
            cp.put_f64(
                format!("reference_position_{a}"),
                self.neighbors.reference_positions()[c].clone(),
            );
        }
        cp.put_f64("radius", p.radius.clone());
        cp.put_f64("mass", p.mass.clone());
        cp.put_f64("inv_mass", p.inv_mass.clone());
        cp.arrays
            .insert("species".into(), CheckpointArray::U16(p.species.clone()));
        cp.put_u32("id", p.id.clone());
        cp.arrays
            .insert("particle_id".into(), CheckpointArray::U64(p.tag.clone()));
        cp.put_flag("rotation", p.rot.is_some());
        if let Some(r) = &p.rot {
            for k in 0..3 {
                cp.put_f64(format!("angular_velocity_{}", AXES[k]), r.omega[k].clone());
                cp.put_f64(format!("torque_{}", AXES[k]), r.torque[k].clone());
            }
            cp.put_f64("inertia", r.inertia.clone());
            cp.put_f64("inv_inertia", r.inv_inertia.clone());
        }
        // walls
        let w = &self.walls;
        cp.arrays.insert(
            "wall_names".into(),
            CheckpointArray::Str(w.iter().map(|w| w.name.clone()).collect()),
        );
        for c in 0..D {
            let a = AXES[c];
            cp.put_f64(format!("wall_point_{a}"), w.iter().map(|w| w.point[c]).collect());
            cp.put_f64(
                format!("wall_point0_{a}"),
                w.iter().map(|w| w.point0[c]).collect(),
            );
            cp.put_f64(
                format!("wall_velocity_{a}"),
                w.iter().map(|w| w.velocity[c]).collect(),
            );
            cp.put_f64(format!("wall_force_{a}"), w.iter().map(|w| w.force[c]).collect());
            cp.put_f64(
                format!("wall_reference_{a}"),
                self.neighbors.reference_walls().iter().map(|r| r[c]).collect(),
            );
        }
        cp.put_f64("wall_speed_n", w.iter().map(|w| w.speed_n).collect());
        cp.put_f64("wall_stiffness", w.iter().map(|w| w.stiffness).collect());
        // neighbour lists (checked on restore) and contact state
        cp.put_u32("pair_start", self.neighbors.pairs.start.clone());
        cp.put_u32("pair_j", self.neighbors.pairs.j.clone());
        for (k, l) in self.neighbors.walls.iter().enumerate() {
            cp.put_u32(format!("wall_{k}_list"), l.i.clone());
        }
        cp.put_flag("friction", self.history.is_some());
        if let Some(h) = &self.history {
            cp.put_history("history", h);
            for (k, h) in self.wall_history.iter().enumerate() {
                cp.put_history(&format!("wall_{k}_history"), h);
            }
        }
        // frictionless dashpots: their forces of the last step
        if self.history.is_none() && !self.dashpot.g.is_empty() {
            cp.put_history("dashpot", &self.dashpot);
            for (k, h) in self.wall_dashpot.iter().enumerate() {
                cp.put_history(&format!("wall_{k}_dashpot"), h);
            }
        }
        cp.put_flag("record", self.record.is_some());
        if let Some(r) = &self.record {
            cp.put_f64("record_pair_overlap", r.pair_overlap.clone());
            cp.put_f64("record_pair_force", r.pair_force.clone());
            cp.put_tangential("record_pair_tangential", &r.pair_tangential);
            cp.arrays.insert(
                "record_walls".into(),
                CheckpointArray::U64(vec![
                    r.wall_overlap.len() as u64,
                    r.wall_force.len() as u64,
                    r.wall_tangential.len() as u64,
                ]),
            );
            for (k, v) in r.wall_overlap.iter().enumerate() {
                cp.put_f64(format!("record_wall_{k}_overlap"), v.clone());
            }
            for (k, v) in r.wall_force.iter().enumerate() {
                cp.put_f64(format!("record_wall_{k}_force"), v.clone());
            }
            for (k, v) in r.wall_tangential.iter().enumerate() {
                cp.put_tangential(&format!("record_wall_{k}_tangential"), v);
            }
        }
        cp.put_flag("remapped", self.pair_map.is_some());
        if let Some(m) = &self.pair_map {
            cp.put_u32("pair_remap", m.clone());
        }
        if let Some(maps) = &self.wall_maps {
            for (k, m) in maps.iter().enumerate() {
                cp.put_u32(format!("wall_{k}_remap"), m.clone());
            }
        }
        cp
    }
}
