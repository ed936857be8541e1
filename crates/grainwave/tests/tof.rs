//! `grainwave tof` end to end: synthetic records with a known speed–amplitude law, bad
//! files in a batch, bad configuration, every N-th, the real PicoScope exports, and the
//! live `--watch` mode (bounded by --max-records / --timeout).
//!
//! The full-pipeline test on sensor records written by a DEM chain or packing run is still
//! to come (it needs the DEM's virtual sensors); `pipeline_recovers_the_speed_law` does the
//! same on synthetic records with Hertz-like pulses.
use grainwave_signal::record::SensorRecord;
use grainwave_signal::synth::{TwoPulse, two_pulse};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_grainwave"))
}

fn run(args: &[&str], cwd: &Path) -> Output {
    bin().args(args).current_dir(cwd).output().expect("run grainwave")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

const C0: f64 = 150.0;
const A_STAR: f64 = 30.0;
const D: f64 = 0.04;

/// A record whose delay follows v = c0 (1 + a/a*)^(1/6) for amplitude `a` [m/s²]
/// (sensitivities 0.01 V/(m/s²) on both sensors).
fn record(i: usize, a: f64) -> SensorRecord {
    let v = C0 * (1.0 + a / A_STAR).powf(1.0 / 6.0);
    let mut r = two_pulse(&TwoPulse {
        n: 8000,
        n_pretrigger: 2000,
        dt_s: 0.992e-6,
        delay_s: D / v,
        amplitude_a: a * 0.01,
        amplitude_b: a * 0.01,
        noise: 0.001 * a * 0.01,
        seed: i as u64,
        ..TwoPulse::default()
    })
    .unwrap();
    r.sensor_positions_m = vec![[0.0, 0.0, 0.01], [0.0, 0.0, 0.01 + D]];
    r.start_unix_s = Some(1_772_359_200.0 + i as f64);
    r
}

fn write_records(dir: &Path, n: usize) -> Vec<PathBuf> {
    std::fs::create_dir_all(dir).unwrap();
    (0..n)
        .map(|i| {
            let a = (0.5f64.ln() + (500.0f64.ln() - 0.5f64.ln()) * (i as f64 + 0.5) / n as f64).exp();
            let p = dir.join(format!("wave_{:03}.npz", i + 1));
            record(i, a).write_npz(&p, false).unwrap();
            p
        })
        .collect()
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

fn fit<'a>(s: &'a serde_json::Value, model: &str) -> &'a serde_json::Value {
    s["fits"]["fits"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["model"] == model)
        .unwrap_or_else(|| panic!("no {model} fit in {}", s["fits"]))
}

fn param(f: &serde_json::Value, name: &str) -> f64 {
    f["params"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == name)
        .unwrap()["value"]
        .as_f64()
        .unwrap()
}

#[test]
fn pipeline_recovers_the_speed_law() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data");
    write_records(&data, 40);
    std::fs::write(
        data.join("tof.toml"),
        "[sensors]\nsensitivity_v_per_m_s2 = [0.01]\n[filter]\ncutoff_hz = 40000.0\n[fit]\nlinear_max_amplitude = 2.0\npower_law_min_amplitude = 200.0\n",
    )
    .unwrap();
    let o = run(&["tof", "data", "--out", "out", "-q"], tmp.path());
    assert!(o.status.success(), "{}", text(&o));
    let out = tmp.path().join("out");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "file,record_start,arrival_a_s,arrival_b_s,tof_s,distance_m,speed_m_per_s,peak_a,peak_b,amplitude_m_per_s2,picker,phase,pressure,flags,record_start_simulated_s,snr_a,snr_b"
    );
    assert_eq!(lines.count(), 40);
    assert!(!csv.to_lowercase().contains("nan"));
    assert!(
        csv.contains("2026-03-01T10:00:00.000000Z"),
        "record_start from the file"
    );
    assert!(csv.contains(",0.04,"), "distance from sensor_positions_m");
    let s = summary(&out);
    assert_eq!(s["counts"]["analysed"], 40);
    assert_eq!(s["counts"]["skipped"], 0);
    assert!(s["provenance"]["version"].is_string());
    assert_eq!(s["config"]["picker"]["kind"], "fraction");
    assert_eq!(s["amplitude_unit"], "m/s^2");
    let c = fit(&s, "crossover");
    let (c0, a_star) = (param(c, "c0"), param(c, "a_star"));
    assert!((c0 - C0).abs() / C0 < 0.01, "c0 {c0}");
    assert!((a_star - A_STAR).abs() / A_STAR < 0.05, "a* {a_star}");
    let lin = fit(&s, "constant");
    assert!((param(lin, "c") - C0).abs() / C0 < 0.02);
    let pl = fit(&s, "power_law");
    let b = &pl["params"][1];
    assert!(b["std_error"].as_f64().unwrap() > 0.0 && b["ci"].is_array());
    assert!(pl["residuals"].as_array().unwrap().len() == pl["n_points"].as_u64().unwrap() as usize);
    for f in ["traces", "speed_vs_amplitude", "speed_histograms"] {
        for ext in ["png", "svg"] {
            assert!(out.join(format!("{f}.{ext}")).exists(), "{f}.{ext}");
        }
    }
    // an existing folder is not replaced without --overwrite
    let o = run(&["tof", "data", "--out", "out", "-q"], tmp.path());
    assert!(!o.status.success());
    assert!(text(&o).contains("--overwrite"), "{}", text(&o));
}

#[test]
fn bad_files_are_skipped_with_file_and_line_and_the_batch_carries_on() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data");
    write_records(&data, 3);
    let bad = [
        ("empty.csv", ""),
        (
            "truncated.csv",
            "Time,Channel A,Channel B\n(ms),(V),(V)\n\n0,1,2\n0.001,1,2\n0.002,1",
        ),
        (
            "wrong_columns.csv",
            "Time,Channel A,Channel B\n(ms),(V),(V)\n\n0,1,2,3\n",
        ),
        (
            "non_numeric.csv",
            "Time,Channel A,Channel B\n(ms),(V),(V)\n\n0,1,2\n0.001,1,x\n",
        ),
        ("broken.npz", "PK\u{3}\u{4}not really"),
    ];
    for (n, t) in bad {
        std::fs::write(data.join(n), t).unwrap();
    }
    let o = run(&["tof", "data", "--out", "out", "--no-plots"], tmp.path());
    assert!(o.status.success(), "{}", text(&o));
    let t = text(&o);
    assert!(
        t.contains("analysed 3 record(s)") && t.contains("5 skipped"),
        "{t}"
    );
    assert!(t.contains("truncated.csv") && t.contains("line 6"), "{t}");
    assert!(t.contains("wrong_columns.csv") && t.contains("line 4"), "{t}");
    assert!(t.contains("non_numeric.csv") && t.contains("line 5"), "{t}");
    assert!(t.contains("empty.csv") && t.contains("empty"), "{t}");
    let skipped = std::fs::read_to_string(tmp.path().join("out/skipped.csv")).unwrap();
    assert_eq!(skipped.lines().count(), 6, "{skipped}");
    let s = summary(&tmp.path().join("out"));
    assert_eq!(s["counts"]["skipped"], 5);
    assert_eq!(s["skipped"].as_array().unwrap().len(), 5);
    // nothing readable: an error and a failure.txt
    let only_bad = tmp.path().join("only_bad");
    std::fs::create_dir_all(&only_bad).unwrap();
    std::fs::write(only_bad.join("empty.csv"), "").unwrap();
    let o = run(&["tof", "only_bad", "--out", "out2"], tmp.path());
    assert!(!o.status.success());
    assert!(tmp.path().join("out2/failure.txt").exists());
}

#[test]
fn bad_configuration_names_file_line_and_key() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data");
    write_records(&data, 1);
    std::fs::write(
        tmp.path().join("lab.toml"),
        "[sensors]\ndistance_m = 0.05\nsensitivity_v_per_m_s2 = [0.0]\n",
    )
    .unwrap();
    let o = run(&["tof", "data", "--config", "lab.toml", "--out", "o"], tmp.path());
    assert!(!o.status.success());
    let t = text(&o);
    assert!(
        t.contains("lab.toml") && t.contains("line 3") && t.contains("sensitivity_v_per_m_s2"),
        "{t}"
    );
    std::fs::write(tmp.path().join("typo.toml"), "[picker]\nfractoin = 0.2\n").unwrap();
    let t = text(&run(
        &["tof", "data", "--config", "typo.toml", "--out", "o"],
        tmp.path(),
    ));
    assert!(t.contains("typo.toml") && t.contains("fractoin"), "{t}");
    let t = text(&run(
        &["tof", "data", "--picker", "magic", "--out", "o"],
        tmp.path(),
    ));
    assert!(t.contains("magic") && t.contains("sta_lta"), "{t}");
    let t = text(&run(
        &["tof", "data", "--fraction", "1.5", "--out", "o"],
        tmp.path(),
    ));
    assert!(t.contains("--fraction") && t.contains("0 < x < 1"), "{t}");
    assert!(!tmp.path().join("o").exists());
}

/// Flag errors name the flag as typed, with no internal code or `command line: KEY:` in
/// front; the same channel twice is said to be the same channel (not "distance unknown").
#[test]
fn flag_errors_name_the_flag_and_nothing_internal() {
    let tmp = tempfile::tempdir().unwrap();
    write_records(&tmp.path().join("data"), 1);
    std::fs::create_dir_all(tmp.path().join("empty")).unwrap();
    let cases: [(&[&str], &[&str]); 4] = [
        (
            &["tof", "data", "--channels", "A,A"],
            &["--channels", "same channel twice"],
        ),
        (
            &["tof", "data", "--channels", "near,near"],
            &["--channels", "same channel twice"],
        ),
        (&["tof", "empty"], &["no record files found in `empty`"]),
        (
            &["tof", "data", "--filter", "notch"],
            &["--filter", "unknown filter `notch`"],
        ),
    ];
    for (args, want) in cases {
        let o = run(&[args, &["--out", "o"]].concat(), tmp.path());
        let t = text(&o);
        assert!(!o.status.success(), "{args:?}: {t}");
        for w in want {
            assert!(t.contains(w), "{args:?}: no `{w}` in {t}");
        }
        for internal in [
            "grainwave::signal",
            "command line",
            "RECORD",
            "distance is unknown",
        ] {
            assert!(!t.contains(internal), "{args:?}: `{internal}` in {t}");
        }
    }
    assert!(!tmp.path().join("o").exists());
}

#[test]
fn every_nth_pickers_and_globs() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data");
    write_records(&data, 6);
    for picker in ["peak", "sta_lta", "recursive_sta_lta", "aic", "xcorr"] {
        let out = format!("o_{picker}");
        let o = run(
            &[
                "tof",
                "data/wave_*.npz",
                "--every",
                "2",
                "--picker",
                picker,
                "--out",
                &out,
                "--no-plots",
                "-q",
            ],
            tmp.path(),
        );
        assert!(o.status.success(), "{picker}: {}", text(&o));
        let csv = std::fs::read_to_string(tmp.path().join(&out).join("results.csv")).unwrap();
        let rows: Vec<&str> = csv.lines().skip(1).collect();
        assert_eq!(rows.len(), 3, "{picker}");
        assert!(rows[0].contains("wave_001") && rows[1].contains("wave_003"));
        assert!(rows.iter().all(|r| r.contains(&format!(",{picker},"))), "{csv}");
    }
}

#[test]
fn real_picoscope_exports_run_through() {
    let shared =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/picoscope/PicoScopeData.txt");
    if !shared.exists() {
        eprintln!("skipped: {} not present", shared.display());
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    // 50 samples at 2.6 ms: no 1 MHz record, so no filter; the result may carry flags
    let o = run(
        &[
            "tof",
            shared.to_str().unwrap(),
            "--distance-m",
            "0.1",
            "--filter",
            "none",
            "--out",
            "o",
            "--no-plots",
            "-q",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", text(&o));
    let csv = std::fs::read_to_string(tmp.path().join("o/results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 2, "{csv}");
    assert!(!csv.to_lowercase().contains("nan"));
}

#[test]
fn watch_processes_new_files_once_and_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let live = tmp.path().join("live");
    let src = tmp.path().join("src");
    let files = write_records(&src, 6);
    std::fs::create_dir_all(&live).unwrap();
    std::fs::write(
        live.join("tof.toml"),
        "[sensors]\nsensitivity_v_per_m_s2 = [0.01]\n[filter]\ncutoff_hz = 40000.0\n",
    )
    .unwrap();
    // one file present before the start, one written in two halves while watching
    std::fs::copy(&files[0], live.join("wave_001.npz")).unwrap();
    let child = bin()
        .args([
            "tof",
            "--watch",
            "live",
            "--max-records",
            "3",
            "--timeout",
            "60",
            "--settle-ms",
            "300",
            "--refresh-s",
            "0",
        ])
        .current_dir(tmp.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(500));
    let bytes = std::fs::read(&files[1]).unwrap();
    std::fs::write(live.join("wave_002.npz"), &bytes[..bytes.len() / 3]).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(100));
    std::fs::write(live.join("wave_002.npz"), &bytes).unwrap();
    // written under a temporary name and renamed, as acquisition programs should
    std::fs::copy(&files[2], live.join(".partial_003")).unwrap();
    std::fs::rename(live.join(".partial_003"), live.join("wave_003.npz")).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let out = live.join("tof-live");
    let read_rows = || -> Vec<String> {
        std::fs::read_to_string(out.join("results.csv"))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().to_string())
            .collect()
    };
    let rows = read_rows();
    assert_eq!(rows.len(), 3, "{rows:?}\n{}", text(&o));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert!(
        !csv.contains("no_arrival"),
        "the half-written file was read too early: {csv}"
    );
    assert!(out.join("speed_vs_amplitude.png").exists() && out.join("summary.json").exists());
    let unit_of = || -> String {
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        s["amplitude_unit"].as_str().unwrap().to_string()
    };
    assert_eq!(unit_of(), "m/s^2");
    // restart: the old files are not processed again, new ones are appended
    std::fs::copy(&files[3], live.join("wave_004.npz")).unwrap();
    std::fs::write(live.join("wave_005.npz"), b"").unwrap(); // empty: waits, then times out unread
    let o = run(
        &[
            "tof",
            "--watch",
            "live",
            "--max-records",
            "5",
            "--timeout",
            "3",
            "--settle-ms",
            "200",
            "--no-plots",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", text(&o));
    let rows = read_rows();
    assert_eq!(rows.len(), 4, "{rows:?}");
    // the restart kept the unit of the amplitudes (results.csv has none)
    assert_eq!(unit_of(), "m/s^2");
    let mut uniq = rows.clone();
    uniq.sort();
    uniq.dedup();
    assert_eq!(uniq.len(), rows.len(), "duplicates: {rows:?}");
    // a bad file is recorded once as skipped
    std::fs::write(live.join("wave_006.csv"), "Time,A,B\n(ms),(V),(V)\n\n0,1,x\n").unwrap();
    let o = run(
        &[
            "tof",
            "--watch",
            "live",
            "--timeout",
            "2.5",
            "--settle-ms",
            "100",
            "--no-plots",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", text(&o));
    let skipped = std::fs::read_to_string(out.join("skipped.csv")).unwrap();
    assert_eq!(
        skipped.lines().filter(|l| l.contains("wave_006.csv")).count(),
        1,
        "{skipped}"
    );
    assert_eq!(read_rows().len(), 4);
}
