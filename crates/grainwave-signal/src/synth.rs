//! Synthetic two-sensor records with a known delay, for tests, benchmarks and examples:
//! a Hertz-like pulse (`sin(πu)^{3/2}` for 0 < u < 1, u = (t − t₀)/duration — the shape of
//! the contact force of a Hertzian collision to within a few per cent) on each channel, B
//! later by `delay_s` and scaled by `amplitude_b`, plus Gaussian noise, an optional later
//! second pulse, and optional clipping at a rail. Deterministic for a given seed.
use crate::error::Result;
use crate::record::SensorRecord;

/// Parameters of a synthetic record.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoPulse {
    /// samples
    pub n: usize,
    /// samples before the trigger
    pub n_pretrigger: usize,
    /// sample interval [s]
    pub dt_s: f64,
    /// arrival (pulse start) at A, relative to the trigger [s]
    pub start_a_s: f64,
    /// delay of B after A [s]
    pub delay_s: f64,
    /// pulse duration [s]
    pub duration_s: f64,
    /// peak of A [V]
    pub amplitude_a: f64,
    /// peak of B [V]
    pub amplitude_b: f64,
    /// noise standard deviation [V]
    pub noise: f64,
    /// a second pulse on each channel this long after the first (0: none) [s]
    pub second_after_s: f64,
    /// height of the second pulse relative to the first
    pub second_ratio: f64,
    /// clip both channels at ± this value [V] (0: no clipping)
    pub clip: f64,
    /// random seed
    pub seed: u64,
}

impl Default for TwoPulse {
    fn default() -> Self {
        TwoPulse {
            n: 25_000,
            n_pretrigger: 5_000,
            dt_s: 1e-6,
            start_a_s: -10e-6,
            delay_s: 250e-6,
            duration_s: 100e-6,
            amplitude_a: 1.0,
            amplitude_b: 0.4,
            noise: 0.005,
            second_after_s: 0.0,
            second_ratio: 1.5,
            clip: 0.0,
            seed: 1,
        }
    }
}

/// SplitMix64 then Box–Muller: standard normal deviates.
pub struct Noise {
    state: u64,
    spare: Option<f64>,
}

impl Noise {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Noise {
            state: seed ^ 0x9E37_79B9_7F4A_7C15,
            spare: None,
        }
    }

    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let (u, v) = (self.uniform(), self.uniform());
        let r = (-2.0 * u.ln()).sqrt();
        let th = 2.0 * std::f64::consts::PI * v;
        self.spare = Some(r * th.sin());
        r * th.cos()
    }
}

/// The Hertz-like pulse shape, peak 1 at u = 1/2.
pub fn pulse_shape(u: f64) -> f64 {
    if u > 0.0 && u < 1.0 {
        (std::f64::consts::PI * u).sin().powf(1.5)
    } else {
        0.0
    }
}

/// Builds the record (channels `Channel A`, `Channel B` in V).
pub fn two_pulse(p: &TwoPulse) -> Result<SensorRecord> {
    let mut rng = Noise::new(p.seed);
    let mut chans = vec![vec![0.0; p.n]; 2];
    for (k, c) in chans.iter_mut().enumerate() {
        let (t0, amp) = if k == 0 {
            (p.start_a_s, p.amplitude_a)
        } else {
            (p.start_a_s + p.delay_s, p.amplitude_b)
        };
        for (i, v) in c.iter_mut().enumerate() {
            let t = (i as f64 - p.n_pretrigger as f64) * p.dt_s;
            let mut x = amp * pulse_shape((t - t0) / p.duration_s);
            if p.second_after_s > 0.0 {
                x += amp * p.second_ratio * pulse_shape((t - t0 - p.second_after_s) / p.duration_s);
            }
            x += p.noise * rng.normal();
            if p.clip > 0.0 {
                x = x.clamp(-p.clip, p.clip);
            }
            *v = x;
        }
    }
    let mut r = SensorRecord::new(
        p.dt_s,
        p.n_pretrigger,
        vec!["Channel A".into(), "Channel B".into()],
        vec!["V".into(), "V".into()],
        chans,
    )?;
    r.start_unix_s = Some(1.7e9);
    Ok(r)
}
