//! Waves in packings, measured as the experiments measure them: virtual sensors written as
//! triggered sensor records (`grainwave_signal::record::SensorRecord`, read natively by
//! `grainwave tof`), fronts by slabs, and the force network per frame.
use super::Observer;
use crate::RunError;
use crate::chain::outputs::num;
use grainwave_dem::measure::slabs::{self, SlabQuantity, SlabSpec, Slabs};
use grainwave_dem::measure::{Contact, Sensor, SensorKind, contacts, fit};
use grainwave_dem::{Shape, System};
use grainwave_io::scenario::Loaded;
use grainwave_io::scenario::schema_packing::vector_of;
use grainwave_io::scenario::schema_waves::*;
use grainwave_io::{IoError, atomic};
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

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
                            id: pp.id[i],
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
            Sensor::new(s.name.clone(), kind, r, sys).map_err(|e| grainwave_io::scenario::dem_error(l, e))?;
        out.push((sensor, r));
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
        Slabs::new(spec, sys).map_err(|e| grainwave_io::scenario::dem_error(l, e))?,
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

/// Writes one force-network frame: `particles_NNNNN.csv` and `contacts_NNNNN.csv` in the
/// layout of `docs/formats.md` ("Force network"), and `vtk/network_NNNNNN.vtp` lines.
pub fn write_network_frame<const D: usize>(
    sys: &System<D>,
    cs: &[Contact],
    dir: &Path,
    frame: usize,
) -> Result<(), RunError> {
    let p = &sys.particles;
    let g = |a: &[Vec<f64>; D], i: usize, c: usize| if c < D { a[c][i] } else { 0.0 };
    atomic::write_with(&dir.join(format!("particles_{frame:05}.csv")), |w| {
        writeln!(w, "id,x,y,z,radius,thickness,shape")?;
        for i in 0..p.len() {
            let (th, shape) = match sys.species[p.species[i] as usize].shape {
                Shape::Cylinder { length_m } => (length_m, if D == 2 { "disk" } else { "cylinder" }),
                Shape::Sphere => (0.0, "sphere"),
            };
            writeln!(
                w,
                "{},{},{},{},{},{},{}",
                p.id[i],
                num(g(&p.pos, i, 0)),
                num(g(&p.pos, i, 1)),
                num(g(&p.pos, i, 2)),
                num(p.radius[i]),
                num(th),
                shape
            )?;
        }
        Ok(())
    })?;
    // the format indexes rows of the particle file, not ids
    let slot_of: std::collections::HashMap<u32, usize> =
        p.id.iter().enumerate().map(|(s, &i)| (i, s)).collect();
    let row = |id: i64| -> i64 { if id >= 0 { slot_of[&(id as u32)] as i64 } else { id } };
    atomic::write_with(&dir.join(format!("contacts_{frame:05}.csv")), |w| {
        writeln!(w, "i,j,px,py,pz,nx,ny,nz,fn,ftx,fty,ftz,bx,by,bz,ri,rj,li,lj")?;
        for c in cs {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                slot_of[&c.i],
                row(c.j as i64),
                num(c.point[0]),
                num(c.point[1]),
                num(c.point[2]),
                num(c.normal[0]),
                num(c.normal[1]),
                num(c.normal[2]),
                num(c.fn_n),
                num(c.ft[0]),
                num(c.ft[1]),
                num(c.ft[2]),
                num(c.branch[0]),
                num(c.branch[1]),
                num(c.branch[2]),
                num(c.ri),
                num(c.rj),
                num(c.li),
                num(c.lj)
            )?;
        }
        Ok(())
    })?;
    // VTK: particle centres as points, particle–particle contacts as lines with their forces
    let pts: Vec<[f64; 3]> = (0..p.len())
        .map(|i| std::array::from_fn(|c| g(&p.pos, i, c)))
        .collect();
    let pairs: Vec<&Contact> = cs.iter().filter(|c| c.j >= 0).collect();
    let lines: Vec<[usize; 2]> = pairs
        .iter()
        .map(|c| [slot_of[&c.i], slot_of[&(c.j as u32)]])
        .collect();
    let fnv: Vec<f64> = pairs.iter().map(|c| c.fn_n).collect();
    let ftv: Vec<f64> = pairs
        .iter()
        .map(|c| c.ft.iter().map(|x| x * x).sum::<f64>().sqrt())
        .collect();
    let vdir = dir.join("vtk");
    std::fs::create_dir_all(&vdir).map_err(|e| IoError::write(&vdir, e))?;
    grainwave_io::vtk::PolyData::new(&pts)
        .point_scalar("radius", &p.radius)
        .lines(&lines)
        .cell_scalar("normal_force", &fnv)
        .cell_scalar("tangential_force", &ftv)
        .without_verts()
        .write(&vdir.join(format!("network_{frame:06}.vtp")))?;
    Ok(())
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

/// The measured front.
#[derive(Debug, Clone, Serialize)]
pub struct FrontSummary {
    /// least-squares slope of distance against first-peak time over the window [m/s]
    pub speed_m_per_s: Option<f64>,
    /// its standard error [m/s]
    pub speed_stderr_m_per_s: Option<f64>,
    /// "peak" or, for a monotone front, "arrival"
    pub speed_method: Option<&'static str>,
    /// the same with threshold arrivals [m/s]
    pub arrival_speed_m_per_s: Option<f64>,
    /// mean over the window of the slabs' first-peak heights (speed [m/s] or stress [Pa])
    pub peak_amplitude: Option<f64>,
    /// "speed" or "stress"
    pub quantity: &'static str,
    /// [near, far) distances fitted [m]
    pub window_m: [f64; 2],
    /// slabs with an arrival / in the window
    pub slabs_arrived: usize,
    /// slabs in the window
    pub slabs_in_window: usize,
    /// e-folding length of the peak amplitude with distance (fit of ln A against d) [m]
    pub decay_length_m: Option<f64>,
    /// exponent b of A ∝ d^b
    pub decay_exponent: Option<f64>,
    /// why a speed is missing
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// Analyses the slabs; `excitation_speed` [m/s] sets the speed threshold.
pub fn front_summary<const D: usize>(
    l: &Loaded,
    slabs: &Slabs<D>,
    excitation_speed: f64,
) -> (FrontSummary, slabs::SlabArrivals) {
    let f = l.scenario.front.clone().expect("a front section");
    let max_change = slabs
        .signals
        .iter()
        .map(|s| {
            let s0 = s.first().copied().unwrap_or(0.0);
            s.iter().map(|x| (x - s0).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    let threshold = match slabs.spec.quantity {
        SlabQuantity::Speed => f.threshold * excitation_speed,
        SlabQuantity::Stress => f.threshold * max_change,
    };
    let a = slabs::analyse(
        slabs,
        threshold.max(f64::MIN_POSITIVE),
        grainwave_dem::measure::arrivals::PEAK_DROP,
    );
    let window = f.window.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]);
    let inw: Vec<usize> = (0..a.distance_m.len())
        .filter(|&k| a.distance_m[k] >= window[0] && a.distance_m[k] < window[1])
        .collect();
    let pts = |times: &Vec<Option<f64>>| -> (Vec<f64>, Vec<f64>) {
        inw.iter()
            .filter_map(|&k| times[k].map(|t| (t, a.distance_m[k])))
            .unzip()
    };
    let (tp, dp) = pts(&a.peak_s);
    let (ta, da) = pts(&a.arrival_s);
    let arrived = inw.iter().filter(|&&k| a.arrival_s[k].is_some()).count();
    let need = (inw.len() / 2).max(3);
    let peak_fit = (tp.len() >= need).then(|| fit::line(&tp, &dp)).flatten();
    let arr_fit = (ta.len() >= need).then(|| fit::line(&ta, &da)).flatten();
    let (peak_fit_used, arr_fit_used) = match f.method {
        FrontMethod::Auto => (peak_fit, arr_fit),
        FrontMethod::Peak => (peak_fit, None),
        FrontMethod::Arrival => (None, arr_fit),
    };
    // a front is a straight line in the (t, d) plane: a positive slope known to 20 %
    let clean = |f: &fit::LineFit| f.slope > 0.0 && f.slope_stderr < 0.2 * f.slope && f.r2 > 0.8;
    let (speed, stderr, method, note) = match (peak_fit_used, arr_fit_used) {
        _ if excitation_speed == 0.0 && slabs.spec.quantity == SlabQuantity::Speed => (
            None,
            None,
            None,
            Some("no excitation speed to set the arrival threshold from".to_string()),
        ),
        (Some(p), _) if clean(&p) => (Some(p.slope), Some(p.slope_stderr), Some("peak"), None),
        (_, Some(q)) if clean(&q) => (
            Some(q.slope),
            Some(q.slope_stderr),
            Some("arrival"),
            (f.method == FrontMethod::Auto).then(|| {
                "the front has no clear peaks (their times do not line up with distance): speed from threshold arrivals".to_string()
            }),
        ),
        _ => (
            None,
            None,
            None,
            Some(format!(
                "no clear front: {arrived} of {} slabs in the window saw the signal exceed the threshold {threshold:.3e}",
                inw.len()
            )),
        ),
    };
    let amps: Vec<(f64, f64)> = inw
        .iter()
        .filter_map(|&k| a.peak_value[k].map(|v| (a.distance_m[k], v)))
        .collect();
    let peak_amplitude =
        (!amps.is_empty()).then(|| amps.iter().map(|x| x.1).sum::<f64>() / amps.len() as f64);
    let (dd, aa): (Vec<f64>, Vec<f64>) = amps.iter().copied().filter(|x| x.0 > 0.0 && x.1 > 0.0).unzip();
    let ln: Vec<f64> = aa.iter().map(|v| v.ln()).collect();
    let decay_length_m = fit::line(&dd, &ln)
        .filter(|f| f.slope < 0.0)
        .map(|f| -1.0 / f.slope);
    let decay_exponent = fit::power_law(&dd, &aa).map(|f| f.slope);
    (
        FrontSummary {
            speed_m_per_s: speed,
            speed_stderr_m_per_s: stderr,
            speed_method: method,
            arrival_speed_m_per_s: arr_fit.filter(|f| f.slope > 0.0).map(|f| f.slope),
            peak_amplitude: if speed.is_some() { peak_amplitude } else { None },
            quantity: match slabs.spec.quantity {
                SlabQuantity::Speed => "speed",
                SlabQuantity::Stress => "stress",
            },
            window_m: [
                inw.first()
                    .map(|&k| a.distance_m[k] - 0.5 * slabs.spec.width_m)
                    .unwrap_or(0.0),
                inw.last()
                    .map(|&k| a.distance_m[k] + 0.5 * slabs.spec.width_m)
                    .unwrap_or(0.0),
            ],
            slabs_arrived: arrived,
            slabs_in_window: inw.len(),
            decay_length_m,
            decay_exponent,
            note,
        },
        a,
    )
}

/// Cuts the sensors with rate `rate` into one triggered record (see `[record]`), or returns
/// `None` when no sensor samples at that rate.
pub fn triggered_record<const D: usize>(
    l: &Loaded,
    sensors: &[(Sensor<D>, f64)],
    rate: f64,
) -> Result<Option<(grainwave_signal::record::SensorRecord, Option<String>)>, RunError> {
    let rs = l.scenario.record.clone().unwrap_or_default();
    let group: Vec<&Sensor<D>> = sensors
        .iter()
        .filter(|(_, r)| *r == rate)
        .map(|(s, _)| s)
        .collect();
    if group.is_empty() {
        return Ok(None);
    }
    let n = group.iter().map(|s| s.values.len()).min().unwrap_or(0);
    let trig_name = rs
        .trigger_channel
        .clone()
        .unwrap_or_else(|| group[0].name.clone());
    let Some(trig) = group.iter().find(|s| s.name == trig_name) else {
        return Err(l
            .error_at(
                "record.trigger_channel",
                format!("no sensor \"{trig_name}\" samples at {rate} Hz"),
            )
            .into());
    };
    let v = &trig.values[..n];
    let v0 = v.first().copied().unwrap_or(0.0);
    let level = match rs.trigger_level.value() {
        Some(x) => x,
        None => 0.01 * v.iter().map(|x| (x - v0).abs()).fold(0.0, f64::max),
    };
    let crossed = |a: f64, b: f64| match rs.slope {
        SlopeName::Rising => a - v0 < level && b - v0 >= level,
        SlopeName::Falling => a - v0 > -level && b - v0 <= -level,
        SlopeName::Either => (a - v0).abs() < level && (b - v0).abs() >= level,
    };
    let k = (1..n).find(|&k| level > 0.0 && crossed(v[k - 1], v[k]));
    let (start, pre, note) = match k {
        Some(k) => {
            let s = k.saturating_sub(rs.pre_samples);
            (s, k - s, None)
        }
        None => (
            0,
            0,
            Some(format!(
                "the record at {rate} Hz never triggered on \"{trig_name}\" (level {level:.3e}): it starts at t = 0"
            )),
        ),
    };
    let end = (start + pre + rs.post_samples).min(n);
    let names: Vec<String> = group.iter().map(|s| s.name.clone()).collect();
    let sensitivity = |name: &str| {
        l.scenario
            .sensors
            .iter()
            .find(|x| x.name == name)
            .and_then(|x| x.sensitivity)
    };
    let units: Vec<String> = group
        .iter()
        .map(|s| {
            if sensitivity(&s.name).is_some() {
                "V".to_string()
            } else {
                s.kind.unit().to_string()
            }
        })
        .collect();
    let channels: Vec<Vec<f64>> = group
        .iter()
        .map(|s| {
            let g = sensitivity(&s.name).unwrap_or(1.0);
            s.values[start..end].iter().map(|v| v * g).collect()
        })
        .collect();
    let mut rec = grainwave_signal::record::SensorRecord::new(1.0 / rate, pre, names, units, channels)
        .map_err(|e| l.error_at("record", e.to_string()))?;
    rec.sensor_positions_m = group.iter().map(|s| s.position).collect();
    // a simulation has no wall clock: the run starts at the epoch, so the record's absolute
    // time is the trigger's simulated time
    rec.start_unix_s = group[0].time_s.get(start + pre).copied();
    Ok(Some((rec, note)))
}

/// Writes the sensor records (`records/record_<rate>Hz.npz` and `.csv`), the front's
/// tables and plots; returns the record files (relative to `dir`) and warnings.
pub fn write_outputs<const D: usize>(
    l: &Loaded,
    obs: &WaveObserver<D>,
    front: Option<&(FrontSummary, slabs::SlabArrivals)>,
    dir: &Path,
) -> Result<(Vec<String>, Vec<String>), RunError> {
    use grainwave_io::plot::{Colormap, Figure};
    let mut records = Vec::new();
    let mut notes = Vec::new();
    let mut rates: Vec<f64> = obs.sensors.iter().map(|(_, r)| *r).collect();
    rates.sort_by(f64::total_cmp);
    rates.dedup();
    if !rates.is_empty() {
        let rdir = dir.join("records");
        std::fs::create_dir_all(&rdir).map_err(|e| IoError::write(&rdir, e))?;
        let csv = l.scenario.record.clone().unwrap_or_default().csv;
        for rate in rates {
            if let Some((rec, note)) = triggered_record(l, &obs.sensors, rate)? {
                let stem = format!("record_{}Hz", num(rate));
                rec.write_npz(&rdir.join(format!("{stem}.npz")), true)
                    .map_err(|e| l.error_at("record", e.to_string()))?;
                records.push(format!("records/{stem}.npz"));
                if csv {
                    rec.write_csv(&rdir.join(format!("{stem}.csv")))
                        .map_err(|e| l.error_at("record", e.to_string()))?;
                    records.push(format!("records/{stem}.csv"));
                }
                notes.extend(note);
                if l.scenario.output.plots {
                    let t: Vec<f64> = rec.t_s.iter().map(|t| t * 1e3).collect();
                    let mut fig = Figure::grid(rec.channels.len(), 1);
                    for (k, ch) in rec.channels.iter().enumerate() {
                        let ax = fig.panel(k, 0);
                        ax.y_label(format!("{} [{}]", rec.channel_names[k], rec.units[k]));
                        if k + 1 == rec.channels.len() {
                            ax.x_label("time from trigger [ms]");
                        }
                        ax.line(&t, ch);
                        ax.vline(0.0).label("trigger");
                    }
                    fig.title(format!("Sensor record at {} Hz", num(rate)));
                    fig.save(&rdir, &stem)?;
                }
            }
        }
    }
    if let (Some((fs, a)), Some(slabs)) = (front, obs.slabs.as_ref()) {
        atomic::write_with(&dir.join("front.csv"), |w| {
            writeln!(
                w,
                "slab,distance_m,arrival_s,peak_s,peak_change,max_change,particles"
            )?;
            for k in 0..a.distance_m.len() {
                let o = |v: Option<f64>| v.map(num).unwrap_or_default();
                writeln!(
                    w,
                    "{k},{},{},{},{},{},{}",
                    num(a.distance_m[k]),
                    o(a.arrival_s[k]),
                    o(a.peak_s[k]),
                    o(a.peak_value[k]),
                    num(a.max_change[k]),
                    slabs.population[k]
                )?;
            }
            Ok(())
        })?;
        let mut npz = grainwave_io::npz::NpzWriter::compressed(&dir.join("front.npz"))?;
        let (ns, nt) = (slabs.signals.len(), slabs.time_s.len());
        npz.add_f64("t_s", &[nt], &slabs.time_s)?;
        npz.add_f64("distance_m", &[ns], &a.distance_m)?;
        let flat: Vec<f64> = slabs.signals.iter().flat_map(|s| s.iter().copied()).collect();
        npz.add_f64("signal", &[ns, nt], &flat)?;
        npz.add_strings("quantity", &[fs.quantity])?;
        npz.finish()?;
        if l.scenario.output.plots && nt > 1 {
            let unit = if fs.quantity == "speed" {
                "mean speed [m/s]"
            } else {
                "σ change [Pa]"
            };
            let mut data = Vec::with_capacity(ns * nt);
            for s in &slabs.signals {
                let s0 = s.first().copied().unwrap_or(0.0);
                data.extend(s.iter().map(|x| x - s0));
            }
            let mut fig = Figure::new();
            let ax = fig.axes();
            ax.title("Front: space–time map")
                .x_label("time [ms]")
                .y_label("distance from the source [m]");
            ax.heatmap(&data, ns, nt)
                .extent(
                    slabs.time_s[0] * 1e3,
                    slabs.time_s[nt - 1] * 1e3,
                    a.distance_m[0],
                    a.distance_m[ns - 1],
                )
                .colormap(Colormap::Viridis)
                .colorbar(unit);
            fig.save(dir, "front_spacetime")?;
            let mut fig = Figure::new();
            let ax = fig.axes();
            ax.title("Front arrival")
                .x_label("distance from the source [m]")
                .y_label("time [ms]");
            let ms = |v: &Vec<Option<f64>>| {
                v.iter()
                    .map(|t| t.map_or(f64::NAN, |t| t * 1e3))
                    .collect::<Vec<f64>>()
            };
            ax.scatter(&a.distance_m, &ms(&a.arrival_s))
                .label("arrival (threshold)");
            ax.scatter(&a.distance_m, &ms(&a.peak_s)).label("first peak");
            if let Some(v) = fs.speed_m_per_s {
                ax.text_axes(
                    0.05,
                    0.9,
                    format!("front speed {v:.4} m/s ({})", fs.speed_method.unwrap_or("")),
                );
            }
            fig.save(dir, "front_arrivals")?;
            let amp: Vec<f64> = a.peak_value.iter().map(|v| v.unwrap_or(f64::NAN)).collect();
            let mut fig = Figure::new();
            let ax = fig.axes();
            ax.title("Front amplitude")
                .x_label("distance from the source [m]")
                .y_label(unit);
            ax.scatter(&a.distance_m, &amp).label("first peak");
            if let Some(lam) = fs.decay_length_m {
                ax.text_axes(0.05, 0.9, format!("e-folding length {lam:.3e} m"));
            }
            fig.save(dir, "front_amplitude")?;
        }
    }
    Ok((records, notes))
}
