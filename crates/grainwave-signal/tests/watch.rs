//! The watch loop: every N-th counted across restarts, complete files only, the ledger.
use grainwave_signal::config::TofConfig;
use grainwave_signal::synth::{TwoPulse, two_pulse};
use grainwave_signal::watch::{WatchOptions, run};
use std::time::Duration;

fn opts(dir: &std::path::Path, every: usize, timeout_s: f64) -> WatchOptions {
    WatchOptions {
        dir: dir.to_path_buf(),
        out: dir.join("out"),
        every,
        settle: Duration::from_millis(100),
        poll: Duration::from_millis(50),
        retries: 2,
        max_records: None,
        timeout: Some(Duration::from_secs_f64(timeout_s)),
    }
}

#[test]
fn every_nth_across_restarts_and_no_duplicates() {
    let tmp = tempfile::tempdir().unwrap();
    let mut cfg = TofConfig::default();
    cfg.sensors.distance_m = Some(0.05);
    let write = |i: usize| {
        let r = two_pulse(&TwoPulse {
            n: 4000,
            n_pretrigger: 1000,
            seed: i as u64,
            ..TwoPulse::default()
        })
        .unwrap();
        r.write_npz(&tmp.path().join(format!("w_{i:02}.npz")), false)
            .unwrap();
    };
    for i in 1..=5 {
        write(i);
    }
    let mut passes = 0;
    let s = run(&opts(tmp.path(), 2, 1.0), &cfg, None, &|| false, &mut |_, _| {
        passes += 1;
        Ok(())
    })
    .unwrap();
    assert!(passes >= 1);
    // files 1, 3, 5 analysed; 2, 4 passed over
    let names: Vec<String> = s
        .results
        .iter()
        .map(|r| r.file.rsplit('/').next().unwrap().to_string())
        .collect();
    assert_eq!(names, vec!["w_01.npz", "w_03.npz", "w_05.npz"]);
    assert_eq!(s.every_this_run, 2);
    // restart with two more: counting continues (6 is the 6th file: passed over; 7 analysed)
    write(6);
    write(7);
    let s = run(&opts(tmp.path(), 2, 1.0), &cfg, None, &|| false, &mut |_, _| {
        Ok(())
    })
    .unwrap();
    assert_eq!(s.analysed_this_run, 1);
    assert_eq!(s.results.len(), 4);
    assert!(s.results.last().unwrap().file.ends_with("w_07.npz"));
    let ledger = std::fs::read_to_string(tmp.path().join("out/ledger.csv")).unwrap();
    assert_eq!(ledger.lines().count(), 8, "{ledger}");
    assert_eq!(ledger.matches(",every_n").count(), 3);
    // a third run sees nothing new
    let s = run(&opts(tmp.path(), 2, 0.5), &cfg, None, &|| false, &mut |_, _| {
        Ok(())
    })
    .unwrap();
    assert_eq!(s.analysed_this_run + s.every_this_run + s.failed_this_run, 0);
}

#[test]
fn missing_folder_is_an_error() {
    let tmp = tempfile::tempdir().unwrap();
    let e = run(
        &opts(&tmp.path().join("nope"), 1, 0.1),
        &TofConfig::default(),
        None,
        &|| false,
        &mut |_, _| Ok(()),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("nope") && e.contains("not a folder"), "{e}");
}
