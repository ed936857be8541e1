//! Waves in packings, measured as the experiments measure them: virtual sensors written as
//! triggered sensor records (`grainwave_signal::record::SensorRecord`, read natively by
//! `grainwave tof`), fronts by slabs, and the force network per frame.
use super::Observer;
use crate::RunError;
use crate::chain::outputs::num;
use crate::scenario::Loaded;
use crate::scenario::schema_packing::vector_of;
use crate::scenario::schema_waves::*;
use grainwave_dem::measure::slabs::{SlabQuantity, SlabSpec, Slabs};
use grainwave_dem::measure::{Sensor, SensorKind, contacts};
use grainwave_dem::{Shape, System};
use grainwave_io::{IoError, atomic};
use std::io::Write;
use std::path::PathBuf;

pub use super::front::{FrontSummary, front_summary};
pub use super::network::write_network_frame;
pub use super::wave_outputs::{triggered_record, write_outputs};

/// True when the scenario measures a wave (sensors or a front).
pub fn measures_waves(l: &Loaded) -> bool {
    !l.scenario.sensors.is_empty() || l.scenario.front.is_some()
}

/// True when the measures need every contact's force.
pub fn needs_contacts(l: &Loaded) -> bool {
    let s = &l.scenario;
    s.output.network
        || s.sensors.iter().any(|x| x.kind == SensorKindName::Stress)
        || s.front
            .as_ref()
            .is_some_and(|f| f.quantity == FrontQuantity::Stress)
}

fn unit<const D: usize>(l: &Loaded, key: &str, v: &[f64]) -> Result<[f64; D], RunError> {
    let a = vector_of::<D>(v).ok_or_else(|| l.error_at(key, format!("{} values; give {D}", v.len())))?;
    grainwave_dem::vector::normalized(&a)
        .ok_or_else(|| l.error_at(key, "must be a vector of non-zero length").into())
}

fn mean_thickness<const D: usize>(sys: &System<D>) -> f64 {
    let p = &sys.particles;
    let t: f64 = (0..p.len())
        .map(|i| match sys.species[p.species[i] as usize].shape {
            Shape::Cylinder { length_m } => length_m,
            Shape::Sphere => 2.0 * p.radius[i],
        })
        .sum();
    t / p.len().max(1) as f64
}

/// The sensors of a scenario on system `sys`, with their record rate.
pub fn build_sensors<const D: usize>(l: &Loaded, sys: &System<D>) -> Result<Vec<(Sensor<D>, f64)>, RunError> {
    let rate = l.scenario.record.clone().unwrap_or_default().rate;
    let mut out = Vec::new();
    for (k, s) in l.scenario.sensors.iter().enumerate() {
        let key = format!("sensors.{k}");
        if l.scenario.sensors[..k].iter().any(|o| o.name == s.name) {
            return Err(l
                .error_at(
                    &format!("{key}.name"),
                    format!("a second sensor named \"{}\"", s.name),
                )
                .into());
        }
        let axis = |default: Option<[f64; D]>| -> Result<Option<[f64; D]>, RunError> {
            match &s.axis {
                Some(a) => unit::<D>(l, &format!("{key}.axis"), a).map(Some),
                None => Ok(default),
            }
        };
        let kind = match s.kind {
            SensorKindName::Accelerometer => {
                let mut d = [0.0; D];
                d[0] = 1.0;
                let ax = axis(Some(d))?.expect("default axis");
                match (s.particle, &s.position, s.radius) {
                    (Some(id), None, None) => SensorKind::Particle { id, axis: ax },
                    (None, Some(p), Some(r)) => {
                        let center = vector_of::<D>(p).ok_or_else(|| {
                            l.error_at(&format!("{key}.position"), format!("give {D} values"))
                        })?;
                        SensorKind::Region {
                            center,
                            radius: r,
                            axis: ax,
                        }
                    }
                    (None, Some(p), None) => {
                        // the particle nearest to the point
                        let c = vector_of::<D>(p).ok_or_else(|| {
                            l.error_at(&format!("{key}.position"), format!("give {D} values"))
                        })?;
                        let pp = &sys.particles;
                        let i = (0..pp.len())
                            .min_by(|&a, &b| {
                                let da: f64 = (0..D).map(|q| (pp.pos[q][a] - c[q]).powi(2)).sum();
                                let db: f64 = (0..D).map(|q| (pp.pos[q][b] - c[q]).powi(2)).sum();
                                da.total_cmp(&db)
                            })
                            .expect("particles exist");
                        SensorKind::Particle {
                            id: pp.tag[i],
                            axis: ax,
                        }
                    }
                    _ => {
                        return Err(l
                            .error_at(&key, "an accelerometer needs `particle` (an id), or `position` (and optionally `radius`)")
                            .into());
                    }
                }
            }
            SensorKindName::WallForce => {
                let name = s
                    .wall
                    .as_ref()
                    .ok_or_else(|| l.error_at(&format!("{key}.wall"), "a wall_force sensor names a wall"))?;
                let wall = sys.walls.iter().position(|w| &w.name == name).ok_or_else(|| {
                    let known: Vec<&str> = sys.walls.iter().map(|w| w.name.as_str()).collect();
                    l.error_at(
                        &format!("{key}.wall"),
                        format!("no wall named \"{name}\"; walls: {}", known.join(", ")),
                    )
                })?;
                SensorKind::WallForce { wall }
            }
            SensorKindName::Stress => {
                let (lo, hi) = match (&s.lo, &s.hi) {
                    (Some(a), Some(b)) => (
                        vector_of::<D>(a)
                            .ok_or_else(|| l.error_at(&format!("{key}.lo"), format!("give {D} values")))?,
                        vector_of::<D>(b)
                            .ok_or_else(|| l.error_at(&format!("{key}.hi"), format!("give {D} values")))?,
                    ),
                    _ => {
                        return Err(l
                            .error_at(
                                &format!("{key}.lo"),
                                "a stress sensor needs a region: lo and hi [m]",
                            )
                            .into());
                    }
                };
                if (0..D).any(|c| hi[c] <= lo[c]) {
                    return Err(l
                        .error_at(&format!("{key}.hi"), "hi must exceed lo on every axis")
                        .into());
                }
                SensorKind::Stress {
                    lo,
                    hi,
                    axis: axis(None)?,
                    thickness: s.thickness.unwrap_or_else(|| mean_thickness(sys)),
                }
            }
        };
        let r = s.rate.unwrap_or(rate);
        let sensor =
            Sensor::new(s.name.clone(), kind, r, sys).map_err(|e| crate::scenario::dem_error(l, e))?;
        out.push((sensor, r));
    }
    // the trigger channel must exist before hours are spent on the run
    if let Some(name) = l
        .scenario
        .record
        .as_ref()
        .and_then(|r| r.trigger_channel.as_ref())
        && !l.scenario.sensors.iter().any(|s| &s.name == name)
    {
        let known: Vec<&str> = l.scenario.sensors.iter().map(|s| s.name.as_str()).collect();
        return Err(l
            .error_at(
                "record.trigger_channel",
                format!("no sensor \"{name}\"; sensors: {}", known.join(", ")),
            )
            .into());
    }
    Ok(out)
}

/// The slabs of a scenario's `[front]` on `sys`.
pub fn build_front<const D: usize>(
    l: &Loaded,
    sys: &System<D>,
    contact_time_s: Option<f64>,
) -> Result<Option<Slabs<D>>, RunError> {
    let Some(f) = &l.scenario.front else {
        return Ok(None);
    };
    let (origin, direction) = match (&f.wall, &f.origin) {
        (Some(name), None) => {
            let w = sys
                .walls
                .iter()
                .find(|w| &w.name == name)
                .ok_or_else(|| l.error_at("front.wall", format!("no wall named \"{name}\"")))?;
            (w.point, std::array::from_fn(|c| -w.normal[c]))
        }
        (None, Some(o)) => {
            let o =
                vector_of::<D>(o).ok_or_else(|| l.error_at("front.origin", format!("give {D} values")))?;
            let d = f
                .direction
                .as_ref()
                .ok_or_else(|| l.error_at("front.direction", "an origin needs a direction"))?;
            (o, unit::<D>(l, "front.direction", d)?)
        }
        _ => {
            return Err(l
                .error_at(
                    "front.wall",
                    "give the source as `wall` or as `origin` with `direction`",
                )
                .into());
        }
    };
    let p = &sys.particles;
    let mean_d = 2.0 * p.radius.iter().sum::<f64>() / p.len() as f64;
    let width = f.width.unwrap_or(2.0 * mean_d);
    if !(width > 0.0) {
        return Err(l
            .error_at("front.width", format!("{width} m; it must be > 0"))
            .into());
    }
    let far = (0..p.len())
        .map(|i| {
            (0..D)
                .map(|c| (p.pos[c][i] - origin[c]) * direction[c])
                .sum::<f64>()
        })
        .fold(0.0, f64::max);
    let count = f
        .slabs
        .unwrap_or(((far - f.first) / width).floor().max(1.0) as usize);
    let rate = match f.rate {
        Some(r) => r,
        None => {
            200.0
                / contact_time_s.ok_or_else(|| {
                    l.error_at(
                        "front.rate",
                        "no contact time to size the sampling: give a rate in Hz",
                    )
                })?
        }
    };
    let cross = match &l.scenario.simbox {
        Some(b) => {
            let size = vector_of::<D>(&b.size).unwrap_or([0.0; D]);
            // the box's extent across the direction (axis-aligned directions)
            let along = (0..D)
                .map(|c| direction[c].abs())
                .enumerate()
                .fold((0, 0.0), |b, (c, v)| if v > b.1 { (c, v) } else { b })
                .0;
            let mut a: f64 = (0..D).filter(|&c| c != along).map(|c| size[c]).product();
            if D == 2 {
                a *= mean_thickness(sys);
            }
            a
        }
        None => 0.0,
    };
    let spec = SlabSpec {
        origin,
        direction,
        first_m: f.first,
        width_m: width,
        count,
        quantity: match f.quantity {
            FrontQuantity::Speed => SlabQuantity::Speed,
            FrontQuantity::Stress => SlabQuantity::Stress,
        },
        rate_hz: rate,
        cross_section_m2: cross,
    };
    Ok(Some(
        Slabs::new(spec, sys).map_err(|e| crate::scenario::dem_error(l, e))?,
    ))
}

/// Feeds the sensors and slabs and writes the force network every `network_every` steps.
pub struct WaveObserver<const D: usize> {
    /// sensors and their rates
    pub sensors: Vec<(Sensor<D>, f64)>,
    /// the front slabs
    pub slabs: Option<Slabs<D>>,
    network: Option<NetworkFrames>,
    need_contacts: bool,
}

/// Where and how often the force network is written, and the frames written so far.
struct NetworkFrames {
    dir: PathBuf,
    every: u64,
    /// (frame, time [s])
    written: Vec<(usize, f64)>,
}

impl<const D: usize> WaveObserver<D> {
    /// An observer; `network` = (folder, every N steps) writes the force network.
    pub fn new(
        sensors: Vec<(Sensor<D>, f64)>,
        slabs: Option<Slabs<D>>,
        network: Option<(PathBuf, u64)>,
    ) -> Result<Self, RunError> {
        let need_contacts = sensors.iter().any(|(s, _)| s.kind.needs_contacts())
            || slabs
                .as_ref()
                .is_some_and(|s| s.spec.quantity == SlabQuantity::Stress);
        let network = match network {
            Some((dir, every)) => {
                std::fs::create_dir_all(&dir).map_err(|e| IoError::write(&dir, e))?;
                Some(NetworkFrames {
                    dir,
                    every: every.max(1),
                    written: Vec::new(),
                })
            }
            None => None,
        };
        Ok(WaveObserver {
            sensors,
            slabs,
            network,
            need_contacts,
        })
    }
}

impl<const D: usize> Observer<D> for WaveObserver<D> {
    fn observe(&mut self, sys: &System<D>) -> Result<(), RunError> {
        let network_due = self
            .network
            .as_ref()
            .is_some_and(|n| sys.step_count.is_multiple_of(n.every));
        let cs = (self.need_contacts || network_due).then(|| contacts(sys));
        for (s, _) in &mut self.sensors {
            s.observe(sys, cs.as_deref());
        }
        if let Some(sl) = self.slabs.as_mut() {
            sl.observe(sys, cs.as_deref());
        }
        if let Some(n) = self.network.as_mut()
            && sys.step_count.is_multiple_of(n.every)
        {
            let frame = n.written.len();
            write_network_frame(sys, cs.as_deref().unwrap_or(&[]), &n.dir, frame)?;
            n.written.push((frame, sys.time));
        }
        Ok(())
    }

    fn finish(&mut self, _sys: &System<D>) -> Result<(), RunError> {
        if let Some(n) = &self.network {
            atomic::write_with(&n.dir.join("frames.csv"), |w| {
                writeln!(w, "frame,time_s")?;
                for (f, t) in &n.written {
                    writeln!(w, "{f},{}", num(*t))?;
                }
                Ok(())
            })?;
        }
        Ok(())
    }
}
