//! Fronts in packings: the packing cut into slabs at increasing distance from a source
//! plane, a signal per slab (the mean particle speed |v|, or the virial stress along the
//! propagation direction) sampled in time, and per slab the arrival (threshold crossing of
//! the change from the initial value, linearly interpolated) and the first peak (confirmed
//! by a 5 % drop; parabolic refinement).
use super::interp::{crossing_time, parabolic_peak};
use super::network::Contact;
use crate::System;

/// The slab signal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlabQuantity {
    /// mean particle speed |v| [m/s]
    Speed,
    /// virial stress along the direction, σ_dd [Pa]
    Stress,
}

/// Slab geometry and signal.
#[derive(Debug, Clone, PartialEq)]
pub struct SlabSpec<const D: usize> {
    /// a point of the source plane [m]
    pub origin: [f64; D],
    /// unit propagation direction (normal of the slabs)
    pub direction: [f64; D],
    /// distance of the first slab's near face from the source [m]
    pub first_m: f64,
    /// slab width [m]
    pub width_m: f64,
    /// number of slabs
    pub count: usize,
    /// signal
    pub quantity: SlabQuantity,
    /// sampling rate [Hz]
    pub rate_hz: f64,
    /// cross-section of a slab (area in 3-D, length × thickness in 2-D) [m²], for stresses
    pub cross_section_m2: f64,
}

/// Slab signals over time.
#[derive(Debug, Clone)]
pub struct Slabs<const D: usize> {
    /// the geometry
    pub spec: SlabSpec<D>,
    /// sample times [s]
    pub time_s: Vec<f64>,
    /// per slab, the signal at each sample time
    pub signals: Vec<Vec<f64>>,
    /// per slab, the number of particles it held at the start
    pub population: Vec<usize>,
    next_t: f64,
}

impl<const D: usize> Slabs<D> {
    /// Starts recording (the first sample is the state now).
    pub fn new(spec: SlabSpec<D>, sys: &System<D>) -> Result<Self, crate::DemError> {
        if spec.count == 0 || !(spec.width_m > 0.0) || !(spec.rate_hz > 0.0) {
            return Err(crate::DemError::invalid(
                "front",
                "needs slabs ≥ 1, a width > 0 and a rate > 0",
            ));
        }
        if spec.quantity == SlabQuantity::Stress && !(spec.cross_section_m2 > 0.0) {
            return Err(crate::DemError::invalid(
                "front.quantity",
                "a stress front needs a [box] (its cross-section sets the slab volume)",
            ));
        }
        let mut population = vec![0; spec.count];
        for i in 0..sys.particles.len() {
            if let Some(k) = Self::slab_of(&spec, &sys.particles.position(i)) {
                population[k] += 1;
            }
        }
        let mut s = Slabs {
            spec,
            time_s: Vec::new(),
            signals: vec![Vec::new(); population.len()],
            population,
            next_t: sys.time,
        };
        s.next_t = sys.time;
        Ok(s)
    }

    fn slab_of(spec: &SlabSpec<D>, x: &[f64; D]) -> Option<usize> {
        let d: f64 = (0..D).map(|c| (x[c] - spec.origin[c]) * spec.direction[c]).sum();
        let k = ((d - spec.first_m) / spec.width_m).floor();
        (k >= 0.0 && (k as usize) < spec.count).then_some(k as usize)
    }

    /// Distance of each slab's centre from the source [m].
    pub fn distances(&self) -> Vec<f64> {
        (0..self.spec.count)
            .map(|k| self.spec.first_m + (k as f64 + 0.5) * self.spec.width_m)
            .collect()
    }

    /// Reads the last step (samples when a sample time has passed).
    pub fn observe(&mut self, sys: &System<D>, contacts: Option<&[Contact]>) {
        if sys.time + 1e-12 / self.spec.rate_hz < self.next_t {
            return;
        }
        self.next_t += 1.0 / self.spec.rate_hz;
        while self.next_t <= sys.time {
            self.next_t += 1.0 / self.spec.rate_hz;
        }
        let n = self.spec.count;
        let mut sum = vec![0.0; n];
        let mut cnt = vec![0usize; n];
        match self.spec.quantity {
            SlabQuantity::Speed => {
                let p = &sys.particles;
                for i in 0..p.len() {
                    if let Some(k) = Self::slab_of(&self.spec, &p.position(i)) {
                        sum[k] += (0..D).map(|c| p.vel[c][i] * p.vel[c][i]).sum::<f64>().sqrt();
                        cnt[k] += 1;
                    }
                }
                for k in 0..n {
                    if cnt[k] > 0 {
                        sum[k] /= cnt[k] as f64;
                    }
                }
            }
            SlabQuantity::Stress => {
                let dir = self.spec.direction;
                let vol = self.spec.cross_section_m2 * self.spec.width_m;
                for c in contacts.unwrap_or(&[]) {
                    let pt: [f64; D] = std::array::from_fn(|k| c.point[k]);
                    if let Some(k) = Self::slab_of(&self.spec, &pt) {
                        let f = c.force_on_j();
                        let l: [f64; 3] = if c.j < 0 {
                            std::array::from_fn(|q| 0.5 * c.branch[q])
                        } else {
                            c.branch
                        };
                        let fd: f64 = (0..D).map(|q| f[q] * dir[q]).sum();
                        let ld: f64 = (0..D).map(|q| l[q] * dir[q]).sum();
                        sum[k] += fd * ld / vol;
                    }
                }
            }
        }
        self.time_s.push(sys.time);
        for k in 0..n {
            self.signals[k].push(sum[k]);
        }
    }
}

/// Arrival and first peak per slab.
#[derive(Debug, Clone, PartialEq)]
pub struct SlabArrivals {
    /// slab centres [m]
    pub distance_m: Vec<f64>,
    /// threshold crossing of the change from the initial value [s]
    pub arrival_s: Vec<Option<f64>>,
    /// first peak after the arrival [s]
    pub peak_s: Vec<Option<f64>>,
    /// height of that peak (change from the initial value)
    pub peak_value: Vec<Option<f64>>,
    /// largest change over the run
    pub max_change: Vec<f64>,
}

/// Finds arrivals (|s − s₀| > `threshold`) and first peaks (confirmed by a drop of `drop`
/// of the running maximum) of every slab.
pub fn analyse<const D: usize>(slabs: &Slabs<D>, threshold: f64, drop: f64) -> SlabArrivals {
    let t = &slabs.time_s;
    let mut out = SlabArrivals {
        distance_m: slabs.distances(),
        arrival_s: Vec::new(),
        peak_s: Vec::new(),
        peak_value: Vec::new(),
        max_change: Vec::new(),
    };
    for sig in &slabs.signals {
        let s0 = sig.first().copied().unwrap_or(0.0);
        let ch: Vec<f64> = sig.iter().map(|x| (x - s0).abs()).collect();
        out.max_change.push(ch.iter().copied().fold(0.0, f64::max));
        let Some(a) = (1..ch.len()).find(|&k| ch[k] > threshold) else {
            out.arrival_s.push(None);
            out.peak_s.push(None);
            out.peak_value.push(None);
            continue;
        };
        out.arrival_s.push(Some(crossing_time(
            t[a - 1],
            t[a] - t[a - 1],
            ch[a - 1],
            ch[a],
            threshold,
        )));
        let (mut best, mut best_k) = (ch[a], a);
        let mut peak = None;
        for k in a + 1..ch.len() {
            if ch[k] > best {
                best = ch[k];
                best_k = k;
            } else if ch[k] < best * (1.0 - drop) {
                peak = Some(best_k);
                break;
            }
        }
        match peak {
            Some(k) if k > 0 && k + 1 < ch.len() => {
                let dt = 0.5 * (t[k + 1] - t[k - 1]);
                let (tp, vp) = parabolic_peak(t[k], dt, ch[k - 1], ch[k], ch[k + 1]);
                out.peak_s.push(Some(tp));
                out.peak_value.push(Some(vp));
            }
            Some(k) => {
                out.peak_s.push(Some(t[k]));
                out.peak_value.push(Some(ch[k]));
            }
            None => {
                out.peak_s.push(None);
                out.peak_value.push(None);
            }
        }
    }
    out
}
