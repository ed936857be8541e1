//! Virtual sensors, sampled at their own rates (linear interpolation between steps):
//!
//! - accelerometer: the acceleration (F/m + g) of one particle, or the mass-weighted mean
//!   over the particles within a radius of a point (a sensor several grains wide), along
//!   an axis [m/s²]. A sensor body with its own mass and size is a particle of a species
//!   with that density and radius: point the accelerometer at it.
//! - wall force: the particles' push on a wall along its outward normal [N].
//! - stress: the virial stress along an axis (or the pressure) in a box-shaped region [Pa].
use super::network::{self, Contact};
use crate::System;

/// What a sensor measures.
#[derive(Debug, Clone, PartialEq)]
pub enum SensorKind<const D: usize> {
    /// acceleration of the particle with id `id` along `axis`
    Particle {
        /// the particle's id (`Particles::tag`: a state file's `id` column, else the input
        /// index), not its slot or row
        id: u64,
        /// unit axis
        axis: [f64; D],
    },
    /// mass-weighted mean acceleration of the particles within `radius` of `center`
    Region {
        /// centre [m]
        center: [f64; D],
        /// radius [m]
        radius: f64,
        /// unit axis
        axis: [f64; D],
    },
    /// normal push on wall `wall`
    WallForce {
        /// wall index
        wall: usize,
    },
    /// virial stress in the box [lo, hi] along `axis` (σ_aa), or the pressure when `None`
    Stress {
        /// lower corner [m]
        lo: [f64; D],
        /// upper corner [m]
        hi: [f64; D],
        /// unit axis, or the pressure
        axis: Option<[f64; D]>,
        /// out-of-plane thickness for 2-D volumes [m]
        thickness: f64,
    },
}

impl<const D: usize> SensorKind<D> {
    /// The unit of its channel.
    pub fn unit(&self) -> &'static str {
        match self {
            SensorKind::Particle { .. } | SensorKind::Region { .. } => "m/s^2",
            SensorKind::WallForce { .. } => "N",
            SensorKind::Stress { .. } => "Pa",
        }
    }

    /// True when it needs the contact forces recorded.
    pub fn needs_contacts(&self) -> bool {
        matches!(self, SensorKind::Stress { .. })
    }
}

/// A sensor and its samples.
#[derive(Debug, Clone)]
pub struct Sensor<const D: usize> {
    /// channel name
    pub name: String,
    /// what it measures
    pub kind: SensorKind<D>,
    /// sampling rate [Hz]
    pub rate_hz: f64,
    /// sample times [s]
    pub time_s: Vec<f64>,
    /// samples, in [`SensorKind::unit`]
    pub values: Vec<f64>,
    /// where it sits [m] (the particle's initial position, the region's centre, the wall point)
    pub position: [f64; 3],
    members: Vec<usize>,
    prev: Option<(f64, f64)>,
}

impl<const D: usize> Sensor<D> {
    /// A sensor on `sys`; region members are chosen now, from the initial positions.
    pub fn new(
        name: impl Into<String>,
        kind: SensorKind<D>,
        rate_hz: f64,
        sys: &System<D>,
    ) -> Result<Self, crate::DemError> {
        let name = name.into();
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(crate::DemError::invalid(
                format!("sensors.{name}.rate"),
                format!("{rate_hz} Hz; it must be > 0"),
            ));
        }
        let p = &sys.particles;
        let lift = |v: [f64; D]| -> [f64; 3] { std::array::from_fn(|c| if c < D { v[c] } else { 0.0 }) };
        let (members, position) = match &kind {
            SensorKind::Particle { id, .. } => {
                let slot = p.slot_of_tag(*id).ok_or_else(|| {
                    let lo = p.tag.iter().copied().min().unwrap_or(0);
                    let hi = p.tag.iter().copied().max().unwrap_or(0);
                    let range = if hi - lo + 1 == p.len() as u64 {
                        format!("the ids are {lo} to {hi}")
                    } else {
                        format!("the ids lie between {lo} and {hi}, not every number is one")
                    };
                    crate::DemError::invalid(
                        format!("sensors.{name}.particle"),
                        format!(
                            "no particle has id {id}; {range} ({} particles; a state file's `id` column gives them)",
                            p.len()
                        ),
                    )
                })?;
                (vec![slot], lift(p.position(slot)))
            }
            SensorKind::Region { center, radius, .. } => {
                let m: Vec<usize> = (0..p.len())
                    .filter(|&i| {
                        (0..D).map(|c| (p.pos[c][i] - center[c]).powi(2)).sum::<f64>() <= radius * radius
                    })
                    .collect();
                if m.is_empty() {
                    return Err(crate::DemError::invalid(
                        format!("sensors.{name}.radius"),
                        format!("no particle lies within {radius} m of {center:?}"),
                    ));
                }
                (m, lift(*center))
            }
            SensorKind::WallForce { wall } => {
                let w = sys.walls.get(*wall).ok_or_else(|| {
                    crate::DemError::invalid(format!("sensors.{name}.wall"), format!("no wall {wall}"))
                })?;
                (Vec::new(), lift(w.point))
            }
            SensorKind::Stress { lo, hi, .. } => {
                (Vec::new(), lift(std::array::from_fn(|c| 0.5 * (lo[c] + hi[c]))))
            }
        };
        Ok(Sensor {
            name,
            kind,
            rate_hz,
            time_s: Vec::new(),
            values: Vec::new(),
            position,
            members,
            prev: None,
        })
    }

    /// The sensor's value now.
    pub fn value(&self, sys: &System<D>, contacts: Option<&[Contact]>) -> f64 {
        let p = &sys.particles;
        let g = sys.gravity.at(sys.time);
        let accel = |i: usize, axis: &[f64; D]| -> f64 {
            (0..D)
                .map(|c| {
                    (p.force[c][i] * p.inv_mass[i] + if p.inv_mass[i] > 0.0 { g[c] } else { 0.0 }) * axis[c]
                })
                .sum()
        };
        match &self.kind {
            SensorKind::Particle { axis, .. } => accel(self.members[0], axis),
            SensorKind::Region { axis, .. } => {
                let (mut s, mut m) = (0.0, 0.0);
                for &i in &self.members {
                    s += p.mass[i] * accel(i, axis);
                    m += p.mass[i];
                }
                s / m
            }
            SensorKind::WallForce { wall } => sys.walls[*wall].normal_force(),
            SensorKind::Stress {
                lo,
                hi,
                axis,
                thickness,
            } => {
                let Some(cs) = contacts else { return f64::NAN };
                let inside: Vec<Contact> = cs
                    .iter()
                    .filter(|c| (0..D).all(|k| c.point[k] >= lo[k] && c.point[k] <= hi[k]))
                    .copied()
                    .collect();
                let mut vol: f64 = (0..D).map(|k| hi[k] - lo[k]).product();
                if D == 2 {
                    vol *= thickness;
                }
                let s = network::virial_stress(&inside, vol);
                match axis {
                    None => network::pressure(&s, D),
                    Some(a) => (0..D)
                        .map(|i| (0..D).map(|j| a[i] * s[i][j] * a[j]).sum::<f64>())
                        .sum(),
                }
            }
        }
    }

    /// Reads the last step: adds the samples whose times it passed.
    pub fn observe(&mut self, sys: &System<D>, contacts: Option<&[Contact]>) {
        let t = sys.time;
        let v = self.value(sys, contacts);
        let dt_s = 1.0 / self.rate_hz;
        match self.prev {
            None => {
                self.time_s.push(t);
                self.values.push(v);
            }
            Some((t0, v0)) => {
                let start = self.time_s[0];
                loop {
                    let k = self.time_s.len() as f64;
                    let ts = start + k * dt_s;
                    if ts > t + 1e-12 * dt_s {
                        break;
                    }
                    let f = if t > t0 {
                        ((ts - t0) / (t - t0)).clamp(0.0, 1.0)
                    } else {
                        1.0
                    };
                    self.time_s.push(ts);
                    self.values.push(v0 + f * (v - v0));
                }
            }
        }
        self.prev = Some((t, v));
    }
}
