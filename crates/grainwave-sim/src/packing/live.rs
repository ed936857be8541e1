//! The live page of a 2-D/3-D run (`grainwave run --serve`): a [`LiveWaves`] observer that
//! feeds the run's sensors and slabs (it wraps the run's [`WaveObserver`]) and, at a steady
//! rate, hands a frame of the energy terms, wall forces, new sensor samples and the slab
//! profile to a [`LiveSink`]; and the front's arrivals so far.
//!
//! Frames come at most every 0.1 s of wall time and about 3,000 times per run at most
//! (their spacing grows with the expected run time), so a page opened late is sent a
//! bounded history. What the page plots is sampled at the frames; the summary's extrema
//! are over every step, as always. Event names and fields: `docs/dashboard.md`.
use super::waves::WaveObserver;
use super::{Observer, Plan};
use crate::RunError;
use grainwave_dem::System;
use grainwave_dem::measure::fit;
use serde_json::{Value, json};
use std::time::Instant;

/// Where live events go (the CLI hands them to the dashboard's hub).
pub trait LiveSink {
    /// An event every page receives in full, in order (frames).
    fn append(&mut self, kind: &str, data: Value);
    /// An event that replaces the previous one of its kind (meta, front).
    fn set(&mut self, kind: &str, data: Value);
}

/// The most frames a run sends.
const MAX_FRAMES: f64 = 3000.0;
/// The shortest wall time between frames [s].
const MIN_PERIOD_S: f64 = 0.1;
/// Sensor samples per frame at most: min–max pairs of this many buckets. (Slab profiles:
/// 16 a frame for the first 200 frames, then 2.)
const SENSOR_BUCKETS: usize = 64;

/// The run's waves with a live page beside them (with no sink, only the waves).
pub struct LiveWaves<'a, 's, const D: usize> {
    waves: &'a mut WaveObserver<D>,
    sink: Option<&'s mut dyn LiveSink>,
    loaded: &'a crate::scenario::Loaded,
    steps: u64,
    start_step: Option<u64>,
    excitation_speed_m_per_s: f64,
    started: Instant,
    last: Option<Instant>,
    sensor_sent: Vec<usize>,
    slab_sent: usize,
    /// the scale of the relative energy error: max(|E(0)|, |W_in|, kinetic) seen at frames
    scale_j: f64,
    frames: usize,
}

impl<'a, 's, const D: usize> LiveWaves<'a, 's, D> {
    /// Wraps `waves` of `plan`'s run; sends `meta` for the system `sys` about to run.
    pub fn new(
        plan: &'a Plan<D>,
        sys: &System<D>,
        waves: &'a mut WaveObserver<D>,
        mut sink: Option<&'s mut dyn LiveSink>,
    ) -> Self {
        let loaded = &plan.loaded;
        let slabs = waves.slabs.as_ref().map(|s| {
            let (q, unit) = match s.spec.quantity {
                grainwave_dem::measure::slabs::SlabQuantity::Speed => ("speed", "m/s"),
                grainwave_dem::measure::slabs::SlabQuantity::Stress => ("stress", "Pa"),
            };
            json!({ "distances_m": s.distances(), "quantity": q, "unit": unit })
        });
        let meta = json!({
            "scenario": loaded.name,
            "description": plan.source,
            "dimension": D,
            "particles": sys.particles.len(),
            "steps": plan.steps,
            "start_step": sys.step_count,
            "dt_s": plan.dt_s,
            "duration_s": plan.duration_s,
            "threads": rayon::current_num_threads(),
            "walls": sys.walls.iter().map(|w| w.name.clone()).collect::<Vec<_>>(),
            "sensors": waves.sensors.iter().map(|(s, _)| json!({ "name": s.name, "unit": s.kind.unit() })).collect::<Vec<_>>(),
            "slabs": slabs,
        });
        if let Some(k) = sink.as_mut() {
            k.set("meta", meta);
        }
        let n_sensors = waves.sensors.len();
        LiveWaves {
            waves,
            sink,
            loaded,
            steps: plan.steps,
            start_step: None,
            excitation_speed_m_per_s: plan.excitation_speed_m_per_s,
            started: Instant::now(),
            last: None,
            sensor_sent: vec![0; n_sensors],
            slab_sent: 0,
            scale_j: sys.ledger().initial_j.abs(),
            frames: 0,
        }
    }

    /// The number of frames sent.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Whether a frame is due at this step: at least [`MIN_PERIOD_S`] after the last, and
    /// spaced so that the whole run sends about [`MAX_FRAMES`].
    fn due(&self, sys: &System<D>) -> bool {
        let Some(last) = self.last else { return true };
        let since = last.elapsed().as_secs_f64();
        if since < MIN_PERIOD_S {
            return false;
        }
        let start = self.start_step.unwrap_or(0);
        let done = sys.step_count.saturating_sub(start).max(1) as f64;
        let expected_s = self.started.elapsed().as_secs_f64() * (self.steps - start) as f64 / done;
        since >= expected_s / MAX_FRAMES
    }

    fn frame(&mut self, sys: &System<D>) {
        let Some(sink) = self.sink.as_deref_mut() else {
            return;
        };
        let start = *self.start_step.get_or_insert(sys.step_count);
        let elapsed = self.started.elapsed().as_secs_f64();
        let done = sys.step_count.saturating_sub(start);
        let eta = (done > 0).then(|| elapsed * (self.steps - sys.step_count) as f64 / done as f64);
        let l = sys.ledger();
        let kinetic = sys.kinetic_energy();
        self.scale_j = self.scale_j.max(l.work_in_j.abs()).max(kinetic);
        let error = sys.energy_error();
        let sensors: Vec<Value> = self
            .waves
            .sensors
            .iter()
            .zip(self.sensor_sent.iter_mut())
            .map(|((s, _), sent)| {
                let (t, v) = (&s.time_s[*sent..], &s.values[*sent..]);
                let keep = grainwave_signal::live::decimate(v, SENSOR_BUCKETS);
                *sent = s.values.len();
                json!({ "t": keep.iter().map(|&i| t[i]).collect::<Vec<_>>(), "v": keep.iter().map(|&i| v[i]).collect::<Vec<_>>() })
            })
            .collect();
        // the slab profiles recorded since the last frame, evenly thinned to a few rows
        let per_frame = if self.frames < 200 { 16 } else { 2 };
        let slab_rows: Vec<Value> = match self.waves.slabs.as_ref() {
            Some(s) => {
                let (from, to) = (self.slab_sent, s.time_s.len());
                self.slab_sent = to;
                let n = to.saturating_sub(from);
                let take = n.min(per_frame);
                (0..take)
                    .map(|j| from + (j + 1) * n / take - 1)
                    .map(|i| json!([s.time_s[i], s.signals.iter().map(|x| x[i]).collect::<Vec<_>>()]))
                    .collect()
            }
            None => Vec::new(),
        };
        sink.append(
            "frame",
            json!({
                "step": sys.step_count,
                "time_s": sys.time,
                "elapsed_s": elapsed,
                "eta_s": eta,
                "energy": {
                    "kinetic_j": kinetic,
                    "rotational_j": sys.particles.rotational_energy(),
                    "elastic_j": sys.elastic_energy(),
                    "gravity_j": sys.gravity_energy(),
                    "wall_j": sys.wall_energy(),
                    "total_j": sys.total_energy(),
                    "work_in_j": l.work_in_j,
                    "dissipated_j": l.dissipated_j,
                    "error_j": error,
                    "relative_error": if self.scale_j > 0.0 { error / self.scale_j } else { 0.0 },
                },
                "walls": sys.walls.iter().map(|w| w.normal_force()).collect::<Vec<_>>(),
                "sensors": sensors,
                "slab_rows": slab_rows,
            }),
        );
        if let Some(s) = self.waves.slabs.as_ref() {
            let (a, _) = super::front::arrivals(self.loaded, s, self.excitation_speed_m_per_s);
            let pts: Vec<(f64, f64)> = a
                .distance_m
                .iter()
                .zip(&a.arrival_s)
                .filter_map(|(d, t)| t.map(|t| (*d, t)))
                .collect();
            let (t, d): (Vec<f64>, Vec<f64>) = pts.iter().map(|(d, t)| (*t, *d)).unzip();
            let line = (pts.len() >= 3).then(|| fit::line(&t, &d)).flatten();
            sink.set(
                "front",
                json!({
                    "arrivals": pts.iter().map(|(d, t)| [*d, *t]).collect::<Vec<_>>(),
                    "speed_m_per_s": line.as_ref().map(|f| f.slope).filter(|v| v.is_finite()),
                    "fit": line.as_ref().map(|f| [f.slope, f.intercept]),
                }),
            );
        }
        self.last = Some(Instant::now());
        self.frames += 1;
    }
}

/// The `done` event of a run that ended with `result` (its summary and, when written, its
/// committed folder; or the error), and the folder's files to offer as downloads
/// (name, path).
pub fn done_event(
    result: Result<(&super::summary::PackingSummary, Option<&std::path::Path>), String>,
) -> (Value, Vec<(String, std::path::PathBuf)>) {
    let (s, path) = match result {
        Ok(r) => r,
        Err(e) => return (json!({ "ok": false, "error": e }), Vec::new()),
    };
    let mut files = Vec::new();
    if let Some(rd) = path.and_then(|p| std::fs::read_dir(p).ok()) {
        for e in rd.flatten() {
            let name = e.file_name().to_string_lossy().to_string();
            if e.file_type().is_ok_and(|t| t.is_file()) && !name.starts_with('.') {
                files.push((name, e.path()));
            }
        }
    }
    files.sort();
    let front = s.wave.as_ref().and_then(|w| w.speed_m_per_s);
    let done = json!({
        "ok": true,
        "text": format!(
            "{} steps in {:.3} s; energy drift {:.2e}{}{}",
            s.steps,
            s.wall_seconds,
            s.energy.max_relative_drift,
            front.map(|v| format!("; front {v:.5} m/s")).unwrap_or_default(),
            path.map(|p| format!("; output {}", p.display())).unwrap_or_default()
        ),
        "front_speed_m_per_s": front,
        "max_relative_drift": s.energy.max_relative_drift,
        "out": path.map(|p| p.display().to_string()),
        "downloads": files.iter().map(|f| f.0.clone()).collect::<Vec<_>>(),
    });
    (done, files)
}

impl<const D: usize> Observer<D> for LiveWaves<'_, '_, D> {
    fn observe(&mut self, sys: &System<D>) -> Result<(), RunError> {
        self.waves.observe(sys)?;
        // the clock is read every 64 steps at most
        if self.sink.is_some() && (sys.step_count.is_multiple_of(64) || self.last.is_none()) && self.due(sys)
        {
            self.frame(sys);
        }
        Ok(())
    }

    fn finish(&mut self, sys: &System<D>) -> Result<(), RunError> {
        self.waves.finish(sys)?;
        self.frame(sys);
        Ok(())
    }
}
