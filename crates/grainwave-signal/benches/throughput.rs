//! Throughput benchmark (not a test): records per second end to end, per input format and
//! per picker. Run with
//!
//! ```sh
//! cargo bench -p grainwave-signal --bench throughput            # 400 records
//! GRAINWAVE_BENCH_RECORDS=2000 cargo bench -p grainwave-signal --bench throughput
//! ```
//!
//! Records: two channels × 25,000 samples (5,000 pre-trigger) at 1 µs, synthetic Hertz-like
//! pulses with noise, written to a temporary folder as uncompressed NPZ sensor records,
//! as NPY (3 × 25,000 time+channels) and as PicoScope-layout CSV. End to end = read the
//! file + baseline + order-4 zero-phase Butterworth low-pass on both channels + first
//! pulses + picks + TOF/speed/amplitude. Each measurement is the best of 3 runs (by wall
//! time). Stage and picker costs are CPU time per record (one thread), which a busy shared
//! machine disturbs less than wall time; end-to-end rates are given both ways.
use grainwave_signal::batch;
use grainwave_signal::config::TofConfig;
use grainwave_signal::pick::PickerKind;
use grainwave_signal::synth::{TwoPulse, two_pulse};
use grainwave_signal::tof;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// CPU time of this process, all threads including finished ones [s] (Linux
/// /proc/self/stat utime + stime, in clock ticks of 10 ms).
fn cpu_s() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    // fields after the command name in parentheses; utime and stime are fields 14 and 15
    let rest = s.rsplit_once(')').map(|(_, r)| r).unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(f64::NAN);
    (tick(11) + tick(12)) / 100.0
}

/// Best wall time of `runs` runs, and the CPU time of that run.
fn best_of2<F: FnMut()>(runs: usize, mut f: F) -> (f64, f64) {
    (0..runs)
        .map(|_| {
            let c = cpu_s();
            let t = Instant::now();
            f();
            (t.elapsed().as_secs_f64(), cpu_s() - c)
        })
        .fold(
            (f64::INFINITY, f64::INFINITY),
            |a, b| if b.0 < a.0 { b } else { a },
        )
}

fn best_of<F: FnMut()>(runs: usize, f: F) -> f64 {
    best_of2(runs, f).1
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
}

/// (records per wall-clock second, records per CPU second).
fn end_to_end(files: &[PathBuf], cfg: &TofConfig, threads: usize) -> (f64, f64) {
    let p = pool(threads);
    let (wall, cpu) = best_of2(3, || {
        let b = p.install(|| batch::analyze_files(files, cfg, &|| {}));
        assert!(b.skipped.is_empty(), "{:?}", b.skipped.first());
        assert_eq!(b.results.len(), files.len());
    });
    (files.len() as f64 / wall, files.len() as f64 / cpu)
}

fn main() {
    let n: usize = std::env::var("GRAINWAVE_BENCH_RECORDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(400);
    let n_csv = (n / 8).max(10);
    let dir = tempfile::tempdir().expect("temp dir");
    let mut npz = Vec::new();
    let mut npy = Vec::new();
    let mut csv = Vec::new();
    let mut recs = Vec::new();
    for i in 0..n {
        let r = two_pulse(&TwoPulse {
            seed: i as u64,
            delay_s: 200e-6 + 1e-7 * i as f64,
            ..TwoPulse::default()
        })
        .expect("record");
        let p = dir.path().join(format!("wave_{i:05}.npz"));
        r.write_npz(&p, false).expect("write npz");
        npz.push(p);
        let q = dir.path().join(format!("wave_{i:05}.npy"));
        let mut flat = r.t_s.clone();
        for c in &r.channels {
            flat.extend_from_slice(c);
        }
        grainwave_io::npy::write_f64(&q, &[3, r.len()], &flat).expect("write npy");
        npy.push(q);
        if i < n_csv {
            let c = dir.path().join(format!("wave_{i:05}.csv"));
            r.write_csv(&c).expect("write csv");
            csv.push(c);
        }
        if i < 100 {
            recs.push(r);
        }
    }
    let mut cfg = TofConfig::default();
    cfg.sensors.distance_m = Some(0.05);
    cfg.sensors.sensitivity_v_per_m_s2 = vec![0.01, 0.1];
    let cores = std::thread::available_parallelism().map(|c| c.get()).unwrap_or(1);
    println!(
        "grainwave-signal throughput: {n} records of 2 x 25000 samples, order-4 zero-phase low-pass, fraction picker ({cores} CPUs)"
    );
    for (name, files) in [("npz", &npz), ("npy", &npy), ("csv", &csv)] {
        for threads in [1, 2] {
            let (wall, cpu) = end_to_end(files, &cfg, threads);
            println!(
                "  end to end {name:>3}, {threads} thread(s): {wall:8.0} records/s wall, {cpu:8.0} records per CPU-second ({} files)",
                files.len()
            );
        }
    }
    // stages, one thread, in memory
    const REPEAT: usize = 10;
    let reads = |files: &[PathBuf]| {
        let opts = grainwave_signal::read::ReadOptions::default();
        let rep = if files.len() < 100 { 2 } else { REPEAT };
        best_of(3, || {
            for _ in 0..rep {
                for f in files {
                    std::hint::black_box(grainwave_signal::read::read_record(f, &opts).expect("read"));
                }
            }
        }) / (rep * files.len()) as f64
    };
    println!(
        "  read only (CPU time per record): npz {:.3} ms, npy {:.3} ms, csv {:.3} ms",
        1e3 * reads(&npz[..100.min(n)]),
        1e3 * reads(&npy[..100.min(n)]),
        1e3 * reads(&csv)
    );
    let path = Path::new("bench");
    let mut none = cfg.clone();
    none.filter.kind = grainwave_signal::filter::FilterKind::None;
    let per_record = |c: &TofConfig| {
        best_of(3, || {
            for _ in 0..REPEAT {
                for r in &recs {
                    std::hint::black_box(tof::analyze_result(r, c, path).expect("analyze"));
                }
            }
        }) / (REPEAT * recs.len()) as f64
    };
    let t_nofilter = per_record(&none);
    let t_filter = per_record(&cfg);
    println!(
        "  analysis in memory, fraction picker: {:.3} ms with filter, {:.3} ms without (filter {:.3} ms for 2 channels)",
        1e3 * t_filter,
        1e3 * t_nofilter,
        1e3 * (t_filter - t_nofilter)
    );
    for kind in PickerKind::ALL {
        let mut c = cfg.clone();
        c.picker.kind = kind;
        let t = per_record(&c);
        println!(
            "  picker {:>17}: {:.3} ms per record in memory (incl. filter), {:.3} ms over the fraction picker",
            kind.name(),
            1e3 * t,
            1e3 * (t - t_filter)
        );
    }
}
