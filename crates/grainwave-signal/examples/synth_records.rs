//! Writes a synthetic parabolic-flight data set for trying `grainwave tof`, `segment` and
//! `pressure` (used by `examples/tof/`):
//!
//! ```sh
//! cargo run -p grainwave-signal --example synth_records --release -- examples/tof/data 200
//! ```
//!
//! - `records/wave_00001.npz` … : two-sensor records (25,000 samples, 5,000 before the trigger, at
//!   1.008 µs) with Hertz-like pulses whose delay follows the crossover model
//!   v = c₀(1 + a/a*)^{1/6} with c₀ = 120 m/s, a* = 40 m/s², sensors 5 cm apart,
//!   sensitivities 10.2 and 101 mV/(m/s²), amplitudes 1–400 m/s², noise, a 10 V rail (the far sensor clips above about 130 m/s²);
//! - `csv/wave_00001.csv`, `csv/wave_00002.csv`: the first two also in PicoScope CSV layout;
//! - `pressure.csv`: a PicoLog-style 10 Hz log over the same time with a gravity channel
//!   (1 g, 1.8 g, 0 g, 1.8 g, 1 g) and three pressure sensors that follow it;
//! - `stream.npz`: 0.2 s of continuous recording with 6 pulses, for `grainwave segment`;
//! - `records/tof.toml`: the settings of this "experiment" (found beside the records).
use grainwave_signal::record::SensorRecord;
use grainwave_signal::synth::{Noise, TwoPulse, two_pulse};
use std::path::PathBuf;

const C0: f64 = 120.0;
const A_STAR: f64 = 40.0;
const DISTANCE_M: f64 = 0.05;
const SENS: [f64; 2] = [0.0102, 0.101];
const T0: f64 = 1_772_359_200.0; // 2026-03-01T10:00:00Z

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let dir = PathBuf::from(args.next().unwrap_or_else(|| "synthetic-data".into()));
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(200);
    let rec_dir = dir.join("records");
    let csv_dir = dir.join("csv");
    std::fs::create_dir_all(&rec_dir)?;
    std::fs::create_dir_all(&csv_dir)?;
    let mut rng = Noise::new(2026);
    let period = 0.3; // s between records
    for i in 0..n {
        let a_m = (400.0f64.ln() * rng.uniform()).exp();
        let v = C0 * (1.0 + a_m / A_STAR).powf(1.0 / 6.0);
        // near sensor 1.3× the geometric mean, far sensor 1/1.3×
        let (pa, pb) = (1.3 * a_m, a_m / 1.3);
        // the half-height of the filtered pulse sits a little lower than the raw peak;
        // amplitudes are what the analysis reports, so the model holds for them
        let mut r = two_pulse(&TwoPulse {
            dt_s: 1.008e-6,
            delay_s: DISTANCE_M / v,
            amplitude_a: pa * SENS[0],
            amplitude_b: pb * SENS[1],
            noise: 0.004,
            clip: 10.0,
            seed: 100 + i as u64,
            ..TwoPulse::default()
        })?;
        r.start_unix_s = Some(T0 + i as f64 * period);
        r.sensor_positions_m = vec![[0.0, 0.0, 0.02], [0.0, 0.0, 0.02 + DISTANCE_M]];
        r.write_npz(&rec_dir.join(format!("wave_{:05}.npz", i + 1)), false)?;
        if i < 2 {
            r.write_csv(&csv_dir.join(format!("wave_{:05}.csv", i + 1)))?;
        }
    }
    // PicoLog-style pressure log at 10 Hz
    let t_end = n as f64 * period + 5.0;
    let mut text = String::from("Time (s),Gravity (g),p1 (V),p2 (V),p3 (V)\n");
    let profile = |t: f64| -> f64 {
        let f = t / t_end;
        let seg = [(0.15, 1.0), (0.35, 1.8), (0.65, 0.0), (0.85, 1.8), (1.01, 1.0)];
        let mut prev = (0.0, 1.0);
        for (end, g) in seg {
            if f < end {
                let ramp = ((f - prev.0) * t_end / 2.0).min(1.0);
                return prev.1 + (g - prev.1) * ramp;
            }
            prev = (end, g);
        }
        1.0
    };
    let steps = ((t_end + 5.0) / 0.1).round() as usize;
    for k in 0..=steps {
        let t = k as f64 * 0.1 - 5.0;
        let g = profile(t.max(0.0));
        let noise = 0.02 * rng.normal();
        let p = [0.2 + 0.3 * g, 0.15 + 0.2 * g, 0.1 + 0.1 * g].map(|x| x + 0.005 * rng.normal());
        text.push_str(&format!(
            "{:.1},{:.4},{:.4},{:.4},{:.4}\n",
            k as f64 * 0.1,
            g + noise,
            p[0],
            p[1],
            p[2]
        ));
    }
    std::fs::write(dir.join("pressure.csv"), text)?;
    // continuous stream for `grainwave segment`: 200,000 samples at 1 µs, 6 pulses
    let n_s = 200_000;
    let mut a = vec![0.0; n_s];
    let mut b = vec![0.0; n_s];
    for (j, &p0) in [20_000usize, 52_000, 80_000, 81_000, 120_000, 170_000]
        .iter()
        .enumerate()
    {
        for i in 0..120 {
            let s = grainwave_signal::synth::pulse_shape(i as f64 / 100.0) * (0.5 + 0.1 * j as f64);
            a[p0 + i] += s;
            b[p0 + 300 + i] += 0.4 * s;
        }
    }
    for x in a.iter_mut().chain(b.iter_mut()) {
        *x += 0.003 * rng.normal();
    }
    let mut s = SensorRecord::new(
        1e-6,
        0,
        vec!["Channel A".into(), "Channel B".into()],
        vec!["V".into(), "V".into()],
        vec![a, b],
    )?;
    s.start_unix_s = Some(T0);
    s.write_npz(&dir.join("stream.npz"), false)?;
    std::fs::write(
        rec_dir.join("tof.toml"),
        format!(
            r#"# Settings of the synthetic parabolic-flight data set (docs/tof.md lists every key).
[sensors]
channels = ["A", "B"]                       # near sensor first
distance_m = {DISTANCE_M}
sensitivity_v_per_m_s2 = [{}, {}]           # V per m/s², one per sensor

[filter]
kind = "lowpass"
order = 4
cutoff_hz = 50000.0

[picker]
kind = "fraction"
fraction = 0.5                              # half height on the rising edge

[fit]
linear_max_amplitude = 8.0                  # constant-speed fit below 8 m/s²
power_law_min_amplitude = 60.0              # power laws above 60 m/s²
bins = 8

[pressure]
log = "../pressure.csv"
start_time = "2026-03-01T09:59:55Z"          # the log starts 5 s before the first record
gravity_channel = "Gravity"
channels = ["p1", "p2", "p3"]
gain = [250.0]                              # kPa per V
unit = "kPa"
"#,
            SENS[0], SENS[1]
        ),
    )?;
    println!(
        "wrote {n} records, pressure.csv, stream.npz and tof.toml to {}",
        dir.display()
    );
    Ok(())
}
