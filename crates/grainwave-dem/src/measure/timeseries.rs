//! In-memory time series of every particle and of the wall forces.
use super::interp::PeakTracker;
use crate::System;

/// Positions, velocities and forces of every particle, sampled every `interval` steps.
/// Frame `k`, particle id `i`, component `c` is at `[(k·n + i)·D + c]`.
#[derive(Debug, Clone)]
pub struct TimeSeries<const D: usize> {
    /// sampling interval [steps]
    pub interval: u64,
    /// sample times [s]
    pub time_s: Vec<f64>,
    /// positions [m]
    pub pos: Vec<f64>,
    /// velocities [m/s]
    pub vel: Vec<f64>,
    /// contact forces [N]
    pub force: Vec<f64>,
    /// number of particles
    pub n: usize,
}

impl<const D: usize> TimeSeries<D> {
    /// Starts recording (frame 0 is the initial state).
    pub fn new(sys: &System<D>, interval: u64) -> Self {
        let mut ts = TimeSeries {
            interval: interval.max(1),
            time_s: Vec::new(),
            pos: Vec::new(),
            vel: Vec::new(),
            force: Vec::new(),
            n: sys.particles.len(),
        };
        ts.sample(sys);
        ts
    }

    /// Number of frames.
    pub fn frames(&self) -> usize {
        self.time_s.len()
    }

    /// Samples when the step count is a multiple of the interval.
    pub fn observe(&mut self, sys: &System<D>) {
        if sys.step_count.is_multiple_of(self.interval) {
            self.sample(sys);
        }
    }

    fn sample(&mut self, sys: &System<D>) {
        let p = &sys.particles;
        let base = self.pos.len();
        let len = self.n * D;
        self.pos.resize(base + len, 0.0);
        self.vel.resize(base + len, 0.0);
        self.force.resize(base + len, 0.0);
        for i in 0..p.len() {
            let id = p.id[i] as usize;
            for c in 0..D {
                let k = base + id * D + c;
                self.pos[k] = p.pos[c][i];
                self.vel[k] = p.vel[c][i];
                self.force[k] = p.force[c][i];
            }
        }
        self.time_s.push(sys.time);
    }

    /// Component `c` of the velocity of particle `id` over time.
    pub fn velocity_of(&self, id: usize, c: usize) -> Vec<f64> {
        (0..self.frames())
            .map(|k| self.vel[(k * self.n + id) * D + c])
            .collect()
    }
}

/// The normal force on every wall at every sampled step, and its largest value over every
/// step (refined within the step, [`PeakTracker`]).
#[derive(Debug, Clone, Default)]
pub struct WallSeries {
    /// sampling interval [steps]
    pub interval: u64,
    /// sample times [s]
    pub time_s: Vec<f64>,
    /// per wall: normal force (positive when pushed outward) [N]
    pub normal_force_n: Vec<Vec<f64>>,
    /// per wall: position along its normal, (A − A₀)·n [m]
    pub displacement_m: Vec<Vec<f64>>,
    /// per wall: the normal force's peak over every step observed
    pub peaks: Vec<PeakTracker>,
}

impl WallSeries {
    /// Starts recording.
    pub fn new<const D: usize>(sys: &System<D>, interval: u64) -> Self {
        let mut s = WallSeries {
            interval: interval.max(1),
            normal_force_n: vec![Vec::new(); sys.walls.len()],
            displacement_m: vec![Vec::new(); sys.walls.len()],
            peaks: vec![PeakTracker::default(); sys.walls.len()],
            ..Default::default()
        };
        s.track(sys);
        s.sample(sys);
        s
    }

    /// The largest normal force on wall `w` over every step observed (at least 0) [N].
    pub fn max_normal_force(&self, w: usize) -> f64 {
        self.peaks.get(w).map_or(0.0, |p| p.max_or(0.0))
    }

    /// Reads the last step (every step: the peaks); samples when the step count is a
    /// multiple of the interval.
    pub fn observe<const D: usize>(&mut self, sys: &System<D>) {
        self.track(sys);
        if sys.step_count.is_multiple_of(self.interval) {
            self.sample(sys);
        }
    }

    fn track<const D: usize>(&mut self, sys: &System<D>) {
        for (p, wall) in self.peaks.iter_mut().zip(&sys.walls) {
            p.observe(sys.time, wall.normal_force());
        }
    }

    fn sample<const D: usize>(&mut self, sys: &System<D>) {
        self.time_s.push(sys.time);
        for (w, wall) in sys.walls.iter().enumerate() {
            self.normal_force_n[w].push(wall.normal_force());
            self.displacement_m[w].push(crate::vector::dot(&wall.displacement(), &wall.normal));
        }
    }
}
