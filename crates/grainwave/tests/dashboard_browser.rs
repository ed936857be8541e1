//! The live pages in a real browser: Debian's `chromium`, headless (`--no-sandbox` for
//! root), no display server. The tof page is opened on a watched folder before most records
//! land and must show, once the watch ends, every row, the fitted exponent of summary.json
//! and the picked arrival of the last record (results.csv); the run page must show the
//! finished run. Screenshots are kept in `target/tmp/dashboard/` (with
//! `GRAINWAVE_UPDATE_SCREENSHOTS=1` they are also copied to `docs/img/`).
//!
//! Without chromium the tests say so and pass, unless `GRAINWAVE_REQUIRE_BROWSER=1` (as
//! `.ci/run` sets after installing it), where they fail.
mod dashboard;
use dashboard::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("GRAINWAVE_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        for dir in std::env::split_paths(&path) {
            if dir.join(name).is_file() {
                return Some(dir.join(name));
            }
        }
    }
    None
}

fn browser_or_skip() -> Option<PathBuf> {
    match chromium() {
        Some(c) => Some(c),
        None if std::env::var("GRAINWAVE_REQUIRE_BROWSER").as_deref() == Ok("1") => {
            panic!("chromium not found on PATH (GRAINWAVE_REQUIRE_BROWSER=1): apt-get install -y chromium")
        }
        None => {
            eprintln!(
                "warning: chromium not found; the browser tests did not run (apt-get install -y chromium)"
            );
            None
        }
    }
}

/// Starts headless chromium on `url` with `mode` (`--dump-dom` or `--screenshot=PATH`).
fn browser(chrome: &Path, url: &str, mode: &str, profile: &Path) -> std::process::Child {
    Command::new(chrome)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-dev-shm-usage",
            "--no-first-run",
            "--hide-scrollbars",
            "--window-size=1400,2000",
            // virtual time stands still while the event stream is open: the page's timers
            // run once it has closed the stream (`end`, or `?snapshot=1`)
            "--virtual-time-budget=10000",
            &format!("--user-data-dir={}", profile.display()),
            // the page's console on stderr: an uncaught error fails the test
            "--enable-logging=stderr",
            "--v=0",
            mode,
            url,
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start chromium")
}

fn finish(c: std::process::Child, limit: Duration) -> String {
    finish_all(c, limit).0
}

/// Waits for chromium: (stdout, stderr, status); fails on an error in the page's console.
fn finish_all(mut c: std::process::Child, limit: Duration) -> (String, String, std::process::ExitStatus) {
    let t0 = Instant::now();
    // drained while it runs (a full pipe would stall it)
    let mut so = c.stdout.take().unwrap();
    let mut se = c.stderr.take().unwrap();
    use std::io::Read;
    let out = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = so.read_to_string(&mut s);
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = se.read_to_string(&mut s);
        s
    });
    let status = loop {
        if let Some(st) = c.try_wait().unwrap() {
            break st;
        }
        if t0.elapsed() > limit {
            let _ = c.kill();
            panic!("chromium still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let (out, err) = (out.join().unwrap(), err.join().unwrap());
    let console: Vec<&str> = err.lines().filter(|l| l.contains("CONSOLE")).collect();
    assert!(
        !console
            .iter()
            .any(|l| l.contains("Uncaught") || l.contains("Error")),
        "the page's console:\n{}",
        console.join("\n")
    );
    (out, err, status)
}

/// A screenshot of `url` into `shot`; chromium is started again (up to three times) when
/// it exits without writing the file.
fn screenshot(chrome: &Path, url: &str, shot: &Path, profile: &Path) {
    let _ = std::fs::remove_file(shot);
    let mut last = String::new();
    for attempt in 0..3 {
        let c = browser(
            chrome,
            url,
            &format!("--screenshot={}", shot.display()),
            &profile.join(attempt.to_string()),
        );
        let (_, err, status) = finish_all(c, Duration::from_secs(120));
        if shot.exists() {
            return;
        }
        last = format!(
            "{status}: {}",
            err.lines().rev().take(15).collect::<Vec<_>>().join("\n")
        );
        eprintln!("chromium wrote no screenshot (attempt {attempt}): {last}");
    }
    panic!("no screenshot {} after three tries: {last}", shot.display());
}

/// The text of the first element with `attr` in `dom` (`id="n-records"` → its text).
fn text_after(dom: &str, attr: &str) -> String {
    let i = dom.find(attr).unwrap_or_else(|| panic!("no {attr} in the page"));
    let rest = &dom[i..];
    let j = rest.find('>').unwrap() + 1;
    rest[j..rest[j..].find('<').map(|k| j + k).unwrap()].to_string()
}

fn attr(dom: &str, anchor: &str, name: &str) -> String {
    let i = dom
        .find(anchor)
        .unwrap_or_else(|| panic!("no {anchor} in the page"));
    let tag = &dom[i..i + dom[i..].find('>').unwrap()];
    let k = tag
        .find(&format!("{name}=\""))
        .unwrap_or_else(|| panic!("no {name} in {tag}"))
        + name.len()
        + 2;
    tag[k..k + tag[k..].find('"').unwrap()].to_string()
}

fn shots() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("dashboard");
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn keep(shot: &Path, name: &str) {
    assert!(
        std::fs::metadata(shot).map(|m| m.len() > 20_000).unwrap_or(false),
        "no screenshot {}",
        shot.display()
    );
    if std::env::var("GRAINWAVE_UPDATE_SCREENSHOTS").as_deref() == Ok("1") {
        let docs = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../docs/img")
            .join(name);
        std::fs::copy(shot, docs).unwrap();
    }
}

#[test]
fn tof_page_in_chromium_shows_the_records_the_fit_and_the_last_arrival() {
    let Some(chrome) = browser_or_skip() else { return };
    let tmp = tempfile::tempdir().unwrap();
    let live = tmp.path().join("live");
    let n = 40;
    let files = write_records(&tmp.path().join("src"), n);
    write_config(&live);
    for (k, f) in files.iter().enumerate().take(5) {
        std::fs::copy(f, live.join(format!("wave_{:03}.npz", k + 1))).unwrap();
    }
    let max = n.to_string();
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
            &max,
            "--timeout",
            "300",
            "-q",
        ],
        tmp.path(),
    );
    let url = format!("http://{}/", w.addr);
    // the page is open while the other records land
    let page = browser(&chrome, &url, "--dump-dom", &tmp.path().join("profile1"));
    std::thread::sleep(Duration::from_millis(1500));
    for (k, f) in files.iter().enumerate().skip(5) {
        let name = format!("wave_{:03}.npz", k + 1);
        std::fs::copy(f, live.join(format!(".{name}.part"))).unwrap();
        std::fs::rename(live.join(format!(".{name}.part")), live.join(&name)).unwrap();
        std::thread::sleep(Duration::from_millis(60));
    }
    assert!(
        w.wait(Duration::from_secs(120)).success(),
        "{}",
        w.stderr.lock().unwrap()
    );
    let dom = finish(page, Duration::from_secs(120));
    let out = live.join("tof-live");
    let rows = results_csv(&out.join("results.csv"));
    assert_eq!(rows.len(), n);
    assert!(rows.iter().any(|r| r["phase"] == "1.8g"), "phases attached");
    assert_eq!(text_after(&dom, "id=\"n-records\""), format!("({n})"));
    assert_eq!(dom.matches("<tr data-index=").count(), n, "table rows");
    assert!(
        dom.contains("data-key=\"analysed\"><b>analysed: </b>40"),
        "watcher state"
    );
    // the free exponent shown is summary.json's, to the 4 digits shown
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let b = summary["fits"]["fits"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["model"] == "power_law")
        .expect("a free power-law fit")["params"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "b")
        .unwrap()["value"]
        .as_f64()
        .unwrap();
    let i = dom.find("data-model=\"power_law\"").expect("the power-law row");
    let shown: f64 = text_after(&dom[i..], "class=\"exponent\"").parse().unwrap();
    assert!((shown - b).abs() <= 5e-4 * b.abs(), "shown {shown}, summary {b}");
    // the last record's picked arrivals, as results.csv has them
    let last = rows.last().unwrap();
    let a: f64 = attr(&dom, "id=\"wave-arrivals\"", "data-arrival-a")
        .parse()
        .unwrap();
    let bb: f64 = attr(&dom, "id=\"wave-arrivals\"", "data-arrival-b")
        .parse()
        .unwrap();
    assert_eq!(a, last["arrival_a_s"].parse::<f64>().unwrap());
    assert_eq!(bb, last["arrival_b_s"].parse::<f64>().unwrap());
    assert!(text_after(&dom, "id=\"wave-file\"").contains(&last["file"]));
    // a restarted watch republishes the folder: a still page of it for the docs
    let w2 = Served::start(
        &[
            "tof",
            "--watch",
            "live",
            "--serve",
            "127.0.0.1:0",
            "--timeout",
            "120",
            "-q",
        ],
        tmp.path(),
    );
    let shot = shots().join("tof.png");
    screenshot(
        &chrome,
        &format!("http://{}/?snapshot=1", w2.addr),
        &shot,
        &tmp.path().join("profile2"),
    );
    keep(&shot, "dashboard_tof.png");
}

#[test]
fn run_page_in_chromium_shows_the_finished_run() {
    let Some(chrome) = browser_or_skip() else { return };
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
    let t0 = Instant::now();
    while history(w.addr)["latest"]["done"].is_null() {
        assert!(t0.elapsed() < Duration::from_secs(120), "the run did not finish");
        std::thread::sleep(Duration::from_millis(100));
    }
    let url = format!("http://{}/?snapshot=1", w.addr);
    let dom = finish(
        browser(&chrome, &url, "--dump-dom", &tmp.path().join("p1")),
        Duration::from_secs(120),
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("mg/summary.json")).unwrap()).unwrap();
    assert_eq!(attr(&dom, "id=\"done\"", "data-ok"), "1");
    assert_eq!(attr(&dom, "id=\"progress\"", "data-fraction"), "1");
    let v = summary["wave"]["speed_m_per_s"].as_f64().unwrap();
    assert!(
        dom.contains(&format!("front {v:.5} m/s")),
        "the summary's front speed on the page"
    );
    assert!(dom.contains("href=\"/download/summary.json\""));
    // the sensors' plots were drawn (one uPlot canvas each, with the energy, drift, walls, front)
    assert!(dom.matches("class=\"uplot").count() >= 7, "plots");
    let shot = shots().join("run.png");
    screenshot(&chrome, &url, &shot, &tmp.path().join("p2"));
    keep(&shot, "dashboard_run.png");
}
