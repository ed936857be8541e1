//! `tof --watch --serve` and `run --serve` end to end over real sockets: records reach an
//! open event stream within a second with the numbers of `results.csv`; a late client gets
//! the whole history; downloads; traversal refused; the server stops with the work; bad
//! flags refused before anything is written.
mod dashboard;
use dashboard::*;
use std::time::Duration;

fn num(cell: &str) -> Option<f64> {
    (!cell.is_empty()).then(|| cell.parse().unwrap())
}

#[test]
fn tof_watch_serve_pushes_each_record_with_the_numbers_of_results_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let live = tmp.path().join("live");
    let files = write_records(&tmp.path().join("src"), 5);
    write_config(&live);
    std::fs::copy(&files[0], live.join("wave_001.npz")).unwrap();
    let mut w = Served::start(
        &[
            "tof",
            "--watch",
            "live",
            "--serve",
            "127.0.0.1:0",
            "--settle-ms",
            "100",
            "--refresh-s",
            "0",
            "--max-records",
            "5",
            "--timeout",
            "120",
            "-q",
        ],
        tmp.path(),
    );
    let mut ev = Events::open(w.addr);
    ev.until("\"index\":0", Duration::from_secs(20));
    ev.until("event: caught_up", Duration::from_secs(5));
    // a record copied in appears in the stream within a second (settle 0.1 s, polls 0.2 s)
    for (k, f) in files.iter().enumerate().skip(1).take(3) {
        let name = format!("wave_{:03}.npz", k + 1);
        std::fs::copy(f, live.join(format!(".{name}.part"))).unwrap();
        std::fs::rename(live.join(format!(".{name}.part")), live.join(&name)).unwrap();
        let waited = ev.until(&format!("\"index\":{k},"), Duration::from_secs(5));
        assert!(waited < Duration::from_secs(1), "record {k} after {waited:?}");
    }
    // a page opened now gets the whole history, in order
    let mut late = Events::open(w.addr);
    late.until("\"index\":3,", Duration::from_secs(5));
    let idx: Vec<u64> = late
        .events("record")
        .iter()
        .map(|r| r["index"].as_u64().unwrap())
        .collect();
    assert_eq!(idx, vec![0, 1, 2, 3]);
    // downloads are the folder's files; anything else is 404
    let out = live.join("tof-live");
    let (st, body) = get(w.addr, "/download/results.csv");
    assert_eq!(st, 200);
    assert_eq!(body, std::fs::read(out.join("results.csv")).unwrap());
    for p in [
        "/download/tof.toml",
        "/download/..%2Ftof.toml",
        "/download/../../live/tof.toml",
        "/download/ledger.csv",
    ] {
        assert_eq!(get(w.addr, p).0, 404, "{p}");
    }
    // record 2's waveforms on request: the arrivals of results.csv
    let (st, body) = get(w.addr, "/api/record/2");
    assert_eq!(st, 200);
    let wave: serde_json::Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(get(w.addr, "/api/record/99").0, 404);
    // the fifth record ends the watch: the stream is told `end`, the process exits
    std::fs::copy(&files[4], live.join("wave_005.npz")).unwrap();
    ev.until("event: end", Duration::from_secs(20));
    assert!(
        w.wait(Duration::from_secs(20)).success(),
        "{}",
        w.stderr.lock().unwrap()
    );
    // the same numbers as results.csv, bit for bit
    let rows = results_csv(&out.join("results.csv"));
    let recs = ev.events("record");
    assert_eq!(rows.len(), 5);
    assert_eq!(recs.len(), 5);
    for (r, row) in recs.iter().zip(&rows) {
        assert_eq!(r["file"].as_str().unwrap(), row["file"]);
        for (key, col) in [
            ("arrival_a_s", "arrival_a_s"),
            ("arrival_b_s", "arrival_b_s"),
            ("tof_s", "tof_s"),
            ("speed_m_per_s", "speed_m_per_s"),
            ("amplitude", "amplitude_m_per_s2"),
            ("peak_a", "peak_a"),
            ("snr_a", "snr_a"),
            ("snr_b", "snr_b"),
        ] {
            assert_eq!(r[key].as_f64(), num(&row[col]), "{key} of {}", row["file"]);
        }
        assert_eq!(r["phase"].as_str().unwrap_or(""), row["phase"]);
        assert_eq!(
            r["flags"].as_array().unwrap().len(),
            row["flags"].split(';').filter(|s| !s.is_empty()).count()
        );
    }
    assert_eq!(wave["arrivals_s"][0].as_f64(), num(&rows[2]["arrival_a_s"]));
    assert_eq!(wave["arrivals_s"][1].as_f64(), num(&rows[2]["arrival_b_s"]));
    // the fits the page was sent last are summary.json's
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let fits = ev.events("fits").pop().unwrap();
    assert_eq!(fits["n_points"], summary["fits"]["n_points"]);
    for (a, b) in fits["fits"]
        .as_array()
        .unwrap()
        .iter()
        .zip(summary["fits"]["fits"].as_array().unwrap())
    {
        assert_eq!(a["model"], b["model"]);
        assert_eq!(a["params"], b["params"]);
    }
    let state = ev.events("state").pop().unwrap();
    assert_eq!(
        (state["analysed"].as_u64(), state["skipped"].as_u64()),
        (Some(5), Some(0))
    );
}

#[test]
fn run_serve_streams_frames_and_the_summary() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/waves/microgravity_cell.toml"
    );
    let w = Served::start(
        &[
            "run",
            scenario,
            "--out",
            "mg",
            "--serve",
            "127.0.0.1:0",
            "--serve-wait",
            "-q",
        ],
        tmp.path(),
    );
    let mut ev = Events::open(w.addr);
    ev.until("event: done", Duration::from_secs(120));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("mg/summary.json")).unwrap()).unwrap();
    let meta = ev.events("meta").pop().unwrap();
    let steps = meta["steps"].as_u64().unwrap();
    assert_eq!(steps, summary["steps"].as_u64().unwrap());
    assert_eq!(meta["particles"], summary["particles"]);
    assert_eq!(meta["sensors"].as_array().unwrap().len(), 3);
    let frames = ev.events("frame");
    assert!(frames.len() >= 2, "{} frames", frames.len());
    let s: Vec<u64> = frames.iter().map(|f| f["step"].as_u64().unwrap()).collect();
    assert!(s.windows(2).all(|w| w[0] < w[1]), "{s:?}");
    assert_eq!(*s.last().unwrap(), steps);
    let last = frames.last().unwrap();
    // the last frame's energies are those of the final state (energy.csv's last row)
    let energy = std::fs::read_to_string(tmp.path().join("mg/energy.csv")).unwrap();
    let head: Vec<&str> = energy.lines().next().unwrap().split(',').collect();
    let tail: Vec<&str> = energy.lines().last().unwrap().split(',').collect();
    let col = |n: &str| {
        tail[head.iter().position(|h| *h == n).unwrap()]
            .parse::<f64>()
            .unwrap()
    };
    for k in ["kinetic_j", "elastic_j", "dissipated_j"] {
        let v = last["energy"][k].as_f64().unwrap();
        assert!(
            (v - col(k)).abs() <= 1e-12 * v.abs().max(1e-30),
            "{k}: {v} vs {}",
            col(k)
        );
    }
    // every sensor sample recorded ends up on the page (decimated to ≤ 128 a frame)
    let sent: usize = frames
        .iter()
        .map(|f| f["sensors"][0]["t"].as_array().unwrap().len())
        .sum();
    assert!(sent > 100, "{sent} samples");
    let front = ev.events("front").pop().unwrap();
    assert_eq!(
        front["arrivals"].as_array().unwrap().len() as u64,
        summary["wave"]["slabs_arrived"].as_u64().unwrap()
    );
    let done = ev.events("done").pop().unwrap();
    assert_eq!(done["ok"], true);
    assert_eq!(done["front_speed_m_per_s"], summary["wave"]["speed_m_per_s"]);
    // the run folder's files are downloads once it is committed
    let (st, body) = get(w.addr, "/download/summary.json");
    assert_eq!(st, 200);
    assert_eq!(body, std::fs::read(tmp.path().join("mg/summary.json")).unwrap());
    assert_eq!(get(w.addr, "/download/..%2F..%2Fetc%2Fpasswd").0, 404);
    // --serve-wait serves until Ctrl-C, which keeps the finished folder
    let mut w = w;
    let st = std::process::Command::new("kill")
        .args(["-INT", &w.child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    let code = w.wait(Duration::from_secs(20)).code();
    assert_eq!(code, Some(130));
    assert!(tmp.path().join("mg/summary.json").exists());
}

#[test]
fn serve_flags_are_checked_before_anything_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_grainwave");
    let scenario = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/waves/microgravity_cell.toml"
    );
    let o = std::process::Command::new(bin)
        .args(["run", scenario, "--out", "x", "--serve", "0.0.0.0:0"])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && e.contains("--serve-public") && e.contains("loopback"),
        "{e}"
    );
    assert!(!tmp.path().join("x").exists());
    let o = std::process::Command::new(bin)
        .args(["run", scenario, "--out", "x", "--serve", "nonsense"])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("HOST:PORT"), "{e}");
    // a port in use
    let busy = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = busy.local_addr().unwrap().to_string();
    let o = std::process::Command::new(bin)
        .args(["run", scenario, "--out", "x", "--serve", &port])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains(&port), "{e}");
    assert!(!tmp.path().join("x").exists());
    // a batch tof and a chain have no live page
    let o = std::process::Command::new(bin)
        .args(["tof", "nothing", "--serve", "127.0.0.1:0"])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("--watch"), "{e}");
    let chain = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/thesis/hertz_chain.toml"
    );
    let o = std::process::Command::new(bin)
        .args(["run", chain, "--out", "c", "--serve", "127.0.0.1:0"])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("chain"), "{e}");
    assert!(!tmp.path().join("c").exists());
}
