//! Readers on the real PicoScope exports in `../shared/data/picoscope/`, on a MAT v4 file
//! written by SciPy in PicoScope's layout, and on bad input.
use grainwave_signal::read::{Format, ReadOptions, read_record};
use grainwave_signal::record::SensorRecord;
use std::path::{Path, PathBuf};

fn shared(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/picoscope")
        .join(name)
}

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

#[test]
fn english_picoscope_csv_loads_as_is() {
    let p = shared("Wellenform.csv");
    if !p.exists() {
        eprintln!("skipped: {} not present", p.display());
        return;
    }
    let r = read_record(&p, &ReadOptions::default()).unwrap();
    assert_eq!(r.channel_names, vec!["Channel A"]);
    assert_eq!(r.units, vec!["V"]);
    assert_eq!(r.len(), 7817);
    // 1.28 µs from the file, not an assumed 1 µs
    assert!((r.dt_s - 1.28e-6).abs() < 1e-12, "dt {}", r.dt_s);
    // first sample at -0.34927999 ms
    assert!((r.t_s[0] + 0.34927999e-3).abs() < 1e-12);
    assert_eq!(r.n_pretrigger, (0.34927999e-3f64 / 1.28e-6).round() as usize);
    assert!((r.channels[0][0] + 0.00045778).abs() < 1e-12);
    assert!(r.start_unix_s.is_some(), "start from the modification time");
}

#[test]
fn german_tab_crlf_export_loads_as_is() {
    let p = shared("PicoScopeData.txt");
    if !p.exists() {
        eprintln!("skipped: {} not present", p.display());
        return;
    }
    let r = read_record(&p, &ReadOptions::default()).unwrap();
    assert_eq!(r.channel_names, vec!["Kanal A", "Kanal B"]);
    assert_eq!(r.units, vec!["V", "V"]);
    assert_eq!(r.len(), 50);
    // -52.95434967 ms, -50.33290968 ms, ...: dt = 2.62144 ms
    assert!((r.dt_s - 2.62144e-3).abs() < 1e-8, "dt {}", r.dt_s);
    assert!((r.channels[0][0] - 2.98623600).abs() < 1e-12);
    assert!((r.channels[1][0] - 0.49159210).abs() < 1e-12);
    assert_eq!(r.channel_index("A"), Some(0));
    assert_eq!(r.channel_index("B"), Some(1));
}

#[test]
fn picoscope_mat_v4_from_scipy() {
    let r = read_record(&fixture("picoscope_like.mat"), &ReadOptions::default()).unwrap();
    assert_eq!(r.channel_names, vec!["Channel A", "Channel B"]);
    assert_eq!(r.len(), 2500);
    assert_eq!(r.n_pretrigger, 500);
    assert!((r.dt_s - 1.008e-6).abs() < 1e-18);
    assert_eq!(r.over_range, vec![0, 1]);
    assert!(r.channels[1].iter().all(|v| v.is_finite()));
    // mV as the default unit scales to V
    let mv = read_record(
        &fixture("picoscope_like.mat"),
        &ReadOptions {
            default_unit: "mV".into(),
        },
    )
    .unwrap();
    assert!((mv.channels[0][700] - r.channels[0][700] * 1e-3).abs() < 1e-15);
}

#[test]
fn record_csv_variant_roundtrips_through_the_picoscope_reader() {
    let dir = tempfile::tempdir().unwrap();
    let mut r = SensorRecord::new(
        0.992e-6,
        3,
        vec!["sensor 1".into(), "sensor 2".into()],
        vec!["m/s^2".into(), "V".into()],
        vec![
            vec![0.0, 1.5, -2.25, 1e-7, 3.0, 0.1],
            vec![0.5, 0.25, 0.125, 0.0, -1.0, 2.0],
        ],
    )
    .unwrap();
    r.start_unix_s = Some(1_750_000_000.5);
    let p = dir.path().join("rec.csv");
    r.write_csv(&p).unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(
        text.starts_with("Time,sensor 1,sensor 2\n(ms),(m/s^2),(V)\n\n"),
        "{text}"
    );
    let back = read_record(&p, &ReadOptions::default()).unwrap();
    assert_eq!(back.channel_names, r.channel_names);
    assert_eq!(back.units, r.units);
    assert_eq!(back.n_pretrigger, 3);
    assert!((back.dt_s - r.dt_s).abs() < 1e-15);
    for (a, b) in back.channels.iter().flatten().zip(r.channels.iter().flatten()) {
        assert_eq!(a, b);
    }
    let start = back.start_unix_s.unwrap();
    assert!(
        (start - 1_750_000_000.5).abs() < 1e-3,
        "mtime carries the start: {start}"
    );
}

#[test]
fn record_npz_roundtrip_through_the_generic_reader() {
    let dir = tempfile::tempdir().unwrap();
    let mut r = SensorRecord::new(
        1e-7,
        1,
        vec!["a".into(), "b".into()],
        vec!["m/s".into(), "m/s".into()],
        vec![vec![0.0, 1.0, 2.0], vec![0.0, 0.5, 1.0]],
    )
    .unwrap();
    r.sensor_positions_m = vec![[0.0, 0.0, 0.0], [0.0, 0.0, 0.1]];
    r.start_unix_s = Some(12.5);
    for compressed in [false, true] {
        let p = dir.path().join(format!("r{compressed}.npz"));
        r.write_npz(&p, compressed).unwrap();
        assert_eq!(read_record(&p, &ReadOptions::default()).unwrap(), r);
    }
}

#[test]
fn npy_with_time_row() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("x.npy");
    // rows: t, ch1, ch2
    let t = [-2e-6, -1e-6, 0.0, 1e-6];
    let mut d = t.to_vec();
    d.extend([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
    grainwave_io::npy::write_f64(&p, &[3, 4], &d).unwrap();
    let r = read_record(&p, &ReadOptions::default()).unwrap();
    assert_eq!(r.n_channels(), 2);
    assert_eq!(r.n_pretrigger, 2);
    assert_eq!(r.channels[1], vec![5.0, 6.0, 7.0, 8.0]);
    let q = dir.path().join("y.npy");
    grainwave_io::npy::write_f64(&q, &[4], &t).unwrap();
    let e = read_record(&q, &ReadOptions::default()).unwrap_err().to_string();
    assert!(e.contains("y.npy") && e.contains("time axis"), "{e}");
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn bad_files_name_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases = [
        ("empty.csv", "", "empty"),
        ("header_only.csv", "Time,Channel A\n(ms),(V)\n\n", "data rows"),
        (
            "truncated.csv",
            "Time,A,B\n(ms),(V),(V)\n\n0,1,2\n0.001,1,2\n0.002,1",
            "line 6",
        ),
        (
            "wrong_columns.csv",
            "Time,A,B\n(ms),(V),(V)\n\n0,1,2,3\n",
            "line 4",
        ),
        ("non_numeric.csv", "Time,A\n(ms),(V)\n\n0,1\n0.001,x1\n", "line 5"),
        ("no_header.csv", "0,1\n1,2\n", "numbers, not column names"),
        ("bad_unit.csv", "Time,A\n(furlong),(V)\n\n0,1\n1,2\n", "time unit"),
    ];
    for (name, text, want) in cases {
        let p = write(d, name, text);
        let e = read_record(&p, &ReadOptions::default())
            .expect_err(name)
            .to_string();
        assert!(e.contains(name) && e.contains(want), "{name}: {e}");
    }
    let p = write(d, "x.wav", "RIFF");
    assert!(Format::of(&p).is_none());
    assert!(read_record(&p, &ReadOptions::default()).is_err());
    let p = write(d, "trunc.npz", "PK\x03\x04");
    let e = read_record(&p, &ReadOptions::default()).unwrap_err().to_string();
    assert!(e.contains("trunc.npz"), "{e}");
}
