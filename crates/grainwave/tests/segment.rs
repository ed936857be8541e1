//! `grainwave segment`: cutting a continuous recording into triggered records exactly as
//! the oscilloscope did, and analysing the result with `grainwave tof`.
use grainwave_signal::record::SensorRecord;
use grainwave_signal::synth::pulse_shape;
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

/// 100,000 samples at 1 µs; pulses on A starting at `starts`, on B 250 samples later.
fn stream(dir: &Path, starts: &[usize]) {
    let n = 100_000;
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    for &s in starts {
        for i in 0..100 {
            a[s + i] += pulse_shape(i as f64 / 100.0);
            b[s + 250 + i] += 0.5 * pulse_shape(i as f64 / 100.0);
        }
    }
    let mut r = SensorRecord::new(
        1e-6,
        0,
        vec!["Channel A".into(), "Channel B".into()],
        vec!["V".into(), "V".into()],
        vec![a, b],
    )
    .unwrap();
    r.start_unix_s = Some(1_772_359_200.0);
    r.sensor_positions_m = vec![[0.0; 3], [0.0, 0.0, 0.05]];
    r.write_npz(&dir.join("stream.npz"), false).unwrap();
}

#[test]
fn triggers_pre_post_and_holdoff_like_the_scope() {
    let tmp = tempfile::tempdir().unwrap();
    // 500: no room for 1000 pre-trigger samples; 40,000 and 40,900 within one record;
    // 99,000: no room after it
    stream(tmp.path(), &[500, 10_000, 40_000, 40_900, 60_000, 99_000]);
    let o = run(
        &[
            "segment",
            "stream.npz",
            "--trigger",
            "A",
            "--level",
            "0.1",
            "--pre",
            "1000",
            "--post",
            "2000",
            "--out",
            "seg",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", text(&o));
    let seg = tmp.path().join("seg");
    let list = std::fs::read_to_string(seg.join("segments.csv")).unwrap();
    let triggers: Vec<usize> = list
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect();
    // first sample at or above 0.1 of sin(πu)^1.5 after each start
    let first = (0..100).find(|&i| pulse_shape(i as f64 / 100.0) >= 0.1).unwrap();
    assert_eq!(
        triggers,
        vec![10_000 + first, 40_000 + first, 60_000 + first],
        "{list}"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(seg.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["too_early"], 1);
    assert_eq!(s["too_late"], 1);
    assert!(s["provenance"].is_object());
    let rec = grainwave_signal::read::read_record(&seg.join("records/stream_00002.npz"), &Default::default())
        .unwrap();
    assert_eq!(rec.len(), 3000);
    assert_eq!(rec.n_pretrigger, 1000);
    assert!((rec.channels[0][1000] - pulse_shape(first as f64 / 100.0)).abs() < 1e-12);
    assert!((rec.start_unix_s.unwrap() - (1_772_359_200.0 + (40_000 + first) as f64 * 1e-6)).abs() < 1e-6);
    // a long hold-off swallows the trigger at 60,000 (re-armed only after 40,0xx + 2000 + 25,000)
    let o = run(
        &[
            "segment",
            "stream.npz",
            "--trigger",
            "Channel A",
            "--level",
            "0.1",
            "--pre",
            "1000",
            "--post",
            "2000",
            "--holdoff",
            "25000",
            "--out",
            "seg2",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", text(&o));
    let n = std::fs::read_to_string(tmp.path().join("seg2/segments.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!(n, 2);
    // falling slope triggers on the pulses' trailing edges
    let o = run(
        &[
            "segment",
            "stream.npz",
            "--trigger",
            "A",
            "--level",
            "0.1",
            "--slope",
            "falling",
            "--pre",
            "1000",
            "--post",
            "2000",
            "--out",
            "seg3",
            "--format",
            "csv",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", text(&o));
    assert!(tmp.path().join("seg3/records/stream_00001.csv").exists());
    // the records analyse: TOF 250 µs, distance 5 cm
    let o = run(
        &["tof", "seg/records", "--out", "t", "--no-plots", "-q"],
        tmp.path(),
    );
    assert!(!text(&o).contains("skipped"), "{}", text(&o));
    assert!(o.status.success(), "{}", text(&o));
    let csv = std::fs::read_to_string(tmp.path().join("t/results.csv")).unwrap();
    for row in csv.lines().skip(1) {
        let tof: f64 = row.split(',').nth(4).unwrap().parse().unwrap();
        assert!((tof - 250e-6).abs() < 1e-6, "{row}");
    }
}

#[test]
fn bad_arguments_are_clear() {
    let tmp = tempfile::tempdir().unwrap();
    stream(tmp.path(), &[10_000]);
    let t = text(&run(
        &[
            "segment",
            "stream.npz",
            "--trigger",
            "Z",
            "--level",
            "0.1",
            "--out",
            "s",
        ],
        tmp.path(),
    ));
    assert!(t.contains("no channel `Z`") && t.contains("Channel A"), "{t}");
    let t = text(&run(
        &[
            "segment",
            "stream.npz",
            "--trigger",
            "A",
            "--level",
            "0.1",
            "--slope",
            "up",
            "--out",
            "s",
        ],
        tmp.path(),
    ));
    assert!(t.contains("--slope"), "{t}");
    let t = text(&run(
        &["segment", "missing.npz", "--trigger", "A", "--level", "0.1"],
        tmp.path(),
    ));
    assert!(t.contains("missing.npz"), "{t}");
    assert!(!tmp.path().join("s").exists());
}
