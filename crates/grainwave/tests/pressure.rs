//! `grainwave pressure`: PicoLog logs, calibration, flight phases from gravity or a table,
//! the plot, and attaching pressure and phase to `grainwave tof` results.
use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainwave"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// 10 Hz log from 2026-03-01T10:00:00Z: 20 s 1 g, 20 s 1.8 g, 22 s 0 g, 20 s 1.8 g, 20 s 1 g;
/// p1 = 0.2 + 0.3 g [V].
fn log(dir: &Path) {
    let mut s = String::from("Date/Time,Gravity (g),p1 (V),p2 (V)\n");
    let segs = [(20.0, 1.0), (20.0, 1.8), (22.0, 0.0), (20.0, 1.8), (20.0, 1.0)];
    let mut t = 0.0;
    for (dur, g) in segs {
        let steps = (dur * 10.0) as usize;
        for _ in 0..steps {
            let iso = grainwave_signal::time::format_iso(1_772_359_200.0 + t);
            s.push_str(&format!("{iso},{g},{},{}\n", 0.2 + 0.3 * g, 0.1 + 0.1 * g));
            t += 0.1;
        }
    }
    std::fs::write(dir.join("log.csv"), s).unwrap();
}

#[test]
fn phases_calibration_plot_and_attach() {
    let tmp = tempfile::tempdir().unwrap();
    log(tmp.path());
    // results of two records: at 10 s (1 g) and at 50 s (0 g)
    let results = "file,record_start,arrival_a_s,arrival_b_s,tof_s,distance_m,speed_m_per_s,peak_a,peak_b,amplitude_m_per_s2,picker,phase,pressure,flags\n\
        a.npz,2026-03-01T10:00:10.000000Z,0,1e-4,1e-4,0.05,500,1,1,1,fraction,,,\n\
        b.npz,2026-03-01T10:00:50.000000Z,0,1e-4,1e-4,0.05,500,1,1,1,fraction,,,\n";
    std::fs::write(tmp.path().join("results.csv"), results).unwrap();
    let o = run(
        &[
            "pressure",
            "log.csv",
            "--gravity",
            "Gravity",
            "--gain",
            "250",
            "--offset",
            "0.2",
            "--unit",
            "kPa",
            "--results",
            "results.csv",
            "--out",
            "p",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", text(&o));
    let p = tmp.path().join("p");
    let phases = std::fs::read_to_string(p.join("phases.csv")).unwrap();
    let labels: Vec<&str> = phases
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap())
        .filter(|l| *l != "transition")
        .collect();
    assert_eq!(labels, vec!["1g", "1.8g", "0g", "1.8g", "1g"], "{phases}");
    let zero = phases.lines().find(|l| l.contains(",0g,")).unwrap();
    let cells: Vec<&str> = zero.split(',').collect();
    let dur: f64 = cells[2].parse().unwrap();
    assert!((21.0..=22.5).contains(&dur), "{zero}");
    assert_eq!(cells[4], "1", "parabola number");
    // mean p1 in 0 g: 250·(0.2 − 0.2) = 0 kPa; p2: 250·(0.1 − 0.2) = −25 kPa
    assert!(cells[5].parse::<f64>().unwrap().abs() < 1e-9, "{zero}");
    let attached = std::fs::read_to_string(p.join("results_with_pressure.csv")).unwrap();
    let rows: Vec<&str> = attached.lines().skip(1).collect();
    assert!(
        rows[0].contains(",1g,75,") || rows[0].contains(",1g,75.0"),
        "{attached}"
    );
    assert!(rows[1].contains(",0g,0,"), "{attached}");
    for f in ["pressure.png", "pressure.svg", "pressure.csv", "summary.json"] {
        assert!(p.join(f).exists(), "{f}");
    }
    // the same from tof directly: --pressure with a config naming the calibration
    std::fs::write(tmp.path().join("tof.toml"), "[pressure]\ngravity_channel = \"Gravity\"\ngain = [250.0]\noffset = [0.2]\nunit = \"kPa\"\nchannels = [\"p1\"]\n").unwrap();
    let o = run(
        &["pressure", "log.csv", "--config", "tof.toml", "--out", "p2"],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", text(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("p2/summary.json")).unwrap()).unwrap();
    assert_eq!(s["channels"].as_array().unwrap().len(), 1);
    assert_eq!(s["phase_source"], "gravity");
}

#[test]
fn phase_table_and_relative_times() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(
        tmp.path().join("rel.csv"),
        "Time (s);Druck (kPa)\n0;1,5\n0,1;1,6\n0,2;1,7\n",
    )
    .unwrap();
    std::fs::write(
        tmp.path().join("phases.csv"),
        "start,end,phase\n2026-03-01T10:00:00Z,2026-03-01T10:00:00.15Z,launch\n",
    )
    .unwrap();
    let o = run(
        &[
            "pressure",
            "rel.csv",
            "--start-time",
            "2026-03-01T10:00:00Z",
            "--phases",
            "phases.csv",
            "--out",
            "p",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", text(&o));
    let csv = std::fs::read_to_string(tmp.path().join("p/pressure.csv")).unwrap();
    assert!(
        csv.contains("2026-03-01T10:00:00.100000Z,0.1,1.6,launch"),
        "{csv}"
    );
    assert!(csv.contains("2026-03-01T10:00:00.200000Z,0.2,1.7,\n"), "{csv}");
}

#[test]
fn bad_logs_and_calibrations() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("bad.csv"), "Time (s),p (V)\n0,1\n0.1,oops\n").unwrap();
    let t = text(&run(
        &["pressure", "bad.csv", "--start-time", "0", "--out", "x"],
        tmp.path(),
    ));
    assert!(
        t.contains("bad.csv") && t.contains("line 3") && t.contains("oops"),
        "{t}"
    );
    std::fs::write(tmp.path().join("ok.csv"), "Time (s),p (V)\n0,1\n0.1,2\n").unwrap();
    let t = text(&run(
        &[
            "pressure",
            "ok.csv",
            "--start-time",
            "0",
            "--gain",
            "0",
            "--out",
            "x",
        ],
        tmp.path(),
    ));
    // the flag as typed, not the configuration key it sets
    assert!(t.contains("--gain") && t.contains("not zero"), "{t}");
    let t = text(&run(
        &[
            "pressure",
            "ok.csv",
            "--start-time",
            "0",
            "--gravity",
            "g",
            "--out",
            "x",
        ],
        tmp.path(),
    ));
    assert!(t.contains("no gravity column `g`"), "{t}");
    assert!(!tmp.path().join("x").exists() || tmp.path().join("x/failure.txt").exists());
}
