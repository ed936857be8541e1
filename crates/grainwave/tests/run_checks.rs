//! `grainwave run` and `sweep` on chains: the numbers of contacts present at the start, runs
//! that do not measure the wave, refusals before a run starts (absurd inputs, memory,
//! profiles), `--overwrite` and Ctrl-C.
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_grainwave"))
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/thesis")
        .join(name)
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("grainwave runs")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn chain() -> String {
    example("hertz_chain.toml").to_string_lossy().to_string()
}

/// Issue 18.2: in a precompressed chain struck at 1e-5 m/s, every contact closed at t = 0
/// carries F₀ and the tiny wave adds almost nothing; the parabolic peak refinement used to
/// start from a zero sample and reported 1.125 F₀ for each of them.
#[test]
fn contacts_present_at_the_start_report_their_own_force() {
    let tmp = tempfile::tempdir().unwrap();
    for f0 in ["0.01", "1.0", "5"] {
        let out = tmp.path().join(format!("pre{f0}"));
        let o = run(&[
            "run",
            &chain(),
            "--out",
            out.to_str().unwrap(),
            "--set",
            "chain.count=60",
            "--set",
            "measure.window=[20,50]",
            "--set",
            &format!("chain.precompression={f0}"),
            "--set",
            "striker.velocity=1e-5",
            "--set",
            "output.plots=false",
            "-q",
        ]);
        assert!(o.status.success(), "{}", text(&o));
        let f0: f64 = f0.parse().unwrap();
        let csv = std::fs::read_to_string(out.join("contacts.csv")).unwrap();
        let mut lines = csv.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
        let (fcol, icol, acol, bcol) = (col("max_force_n"), col("initial"), col("body_a"), col("body_b"));
        let mut checked = 0;
        for l in lines {
            let c: Vec<&str> = l.split(',').collect();
            if c[icol] != "true" && c[icol] != "1" {
                continue;
            }
            // pairs between beads only (the walls read F0 already)
            if c[acol].starts_with("wall") || c[bcol].starts_with("wall") {
                continue;
            }
            let f: f64 = c[fcol].parse().unwrap();
            // the wave adds |ΔF| ≪ F₀ at 1e-5 m/s, and never 12.5 %
            assert!(f >= f0 * (1.0 - 1e-9) && f < 1.02 * f0, "{l}: F = {f}, F0 = {f0}");
            checked += 1;
        }
        assert!(checked >= 50, "only {checked} initial bead contacts in\n{csv}");
    }
}

/// Issue 18.9: the README's sweep at 0.01 m/s runs 0.06 s, too short for the wave to cross
/// the window: the run is "incomplete" with the reason, not "ok" with no speed.
#[test]
fn a_wave_that_does_not_cross_the_window_is_incomplete() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("slow");
    let o = run(&[
        "run",
        &chain(),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "striker.velocity=0.01",
        "--set",
        "output.plots=false",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("status: incomplete"), "{}", text(&o));
    let s: Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "incomplete");
    assert!(s["wave"]["speed_m_per_s"].is_null());
    assert!(
        s["wave"]["note"].as_str().unwrap().contains("did not reach bead"),
        "{s}"
    );
    let sw = tmp.path().join("sweep");
    let o = run(&[
        "sweep",
        &chain(),
        "--set",
        "striker.velocity=0.01,1",
        "--set",
        "output.plots=false",
        "--out",
        sw.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let csv = std::fs::read_to_string(sw.join("sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert!(
        rows[1].contains(",incomplete,") && rows[1].contains("did not reach bead"),
        "{csv}"
    );
    assert!(rows[2].contains(",ok,"), "{csv}");
    // with the automatic duration the same variant is measured
    let auto = tmp.path().join("auto");
    let o = run(&[
        "run",
        &chain(),
        "--out",
        auto.to_str().unwrap(),
        "--set",
        "striker.velocity=0.01",
        "--set",
        "simulation.duration=auto",
        "--set",
        "output.plots=false",
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(auto.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "ok", "{s}");
    assert!(s["wave"]["speed_m_per_s"].as_f64().unwrap() > 0.0);
}

/// Issue 18 (messages): inputs outside what f64 can resolve are refused before the run,
/// naming keys, never with "18446744073709551615 steps of 0e0 s".
#[test]
fn absurd_inputs_are_refused_naming_the_keys() {
    let tmp = tempfile::tempdir().unwrap();
    for set in ["striker.velocity=1e-300", "material.young_modulus=1e300"] {
        let out = tmp.path().join("x");
        let o = run(&[
            "run",
            &chain(),
            "--out",
            out.to_str().unwrap(),
            "--set",
            set,
            "-q",
        ]);
        let t = text(&o);
        assert!(!o.status.success(), "{set}: {t}");
        assert!(
            !t.contains("18446744073709551615") && !t.contains("too many"),
            "{set}: {t}"
        );
        assert!(
            t.contains("simulation.timestep") || t.contains("simulation.duration"),
            "{set}: {t}"
        );
        assert!(
            t.contains("striker.velocity") || t.contains("young_modulus"),
            "{set}: {t}"
        );
        assert!(!out.exists(), "{set}: a folder was written");
    }
}

/// Issue 18.7: a run whose time series would not fit in memory is refused before it
/// starts, with the estimate and the keys that reduce it (the limit is set by
/// GRAINWAVE_MEMORY_LIMIT so that the test does not depend on the machine).
#[test]
fn a_run_that_would_not_fit_in_memory_is_refused_before_it_starts() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("big");
    let o = bin()
        .args([
            "run",
            &chain(),
            "--out",
            out.to_str().unwrap(),
            "--set",
            "chain.count=200000",
            "--set",
            "output.frames=2000",
            "-q",
        ])
        .env("GRAINWAVE_MEMORY_LIMIT", "1G")
        .output()
        .unwrap();
    let t = text(&o);
    assert!(!o.status.success(), "{t}");
    assert!(
        t.contains("output.frames") && t.contains("GiB") && t.contains("output.interval"),
        "{t}"
    );
    assert!(!t.contains("memory allocation") && !t.contains("panicked"), "{t}");
    assert!(!out.exists());
    // the same run with few frames fits
    let o = bin()
        .args([
            "run",
            &chain(),
            "--out",
            out.to_str().unwrap(),
            "--set",
            "chain.count=200000",
            "--set",
            "output.frames=20",
            "--set",
            "simulation.duration=1e-4",
            "--set",
            "output.plots=false",
            "-q",
        ])
        .env("GRAINWAVE_MEMORY_LIMIT", "1G")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
}

/// `output.profiles` naming a bead the chain does not have is refused (it drew an empty plot).
#[test]
fn profiles_of_beads_beyond_the_chain_are_refused() {
    let o = run(&[
        "run",
        &chain(),
        "--set",
        "output.profiles=[5,500]",
        "--out",
        "/nonexistent/never",
        "-q",
    ]);
    let t = text(&o);
    assert!(!o.status.success(), "{t}");
    assert!(
        t.contains("output.profiles") && t.contains("bead 500") && t.contains("0 to 99"),
        "{t}"
    );
}

/// `--overwrite` replaces a run folder, never a user's file or folder.
#[test]
fn overwrite_refuses_what_grainwave_did_not_write() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("notes.txt");
    std::fs::write(&file, "keep me").unwrap();
    let common = [
        "--set",
        "chain.count=40",
        "--set",
        "measure.window=[10,30]",
        "--set",
        "simulation.duration=auto",
        "--set",
        "output.plots=false",
        "-q",
    ];
    let o = bin()
        .args(["run", &chain(), "--out", file.to_str().unwrap(), "--overwrite"])
        .args(common)
        .output()
        .unwrap();
    assert!(!o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("will not replace"), "{}", text(&o));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
    let out = tmp.path().join("run");
    for _ in 0..2 {
        let o = bin()
            .args(["run", &chain(), "--out", out.to_str().unwrap(), "--overwrite"])
            .args(common)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", text(&o));
    }
    let names: Vec<String> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    assert!(names.iter().all(|n| !n.contains("partial")), "{names:?}");
}

/// Ctrl-C (a real SIGINT) during `run` and `sweep`: exit 130, "interrupted: nothing
/// written", and no hidden `.NAME.partial-PID` folder or temporary left behind.
#[test]
fn ctrl_c_leaves_nothing_behind() {
    let tmp = tempfile::tempdir().unwrap();
    let long = [
        "--set",
        "chain.count=20000",
        "--set",
        "simulation.duration=auto",
        "--set",
        "measure.window=[20,19990]",
    ];
    let cases: [(&str, Vec<&str>); 2] = [
        ("run", long.to_vec()),
        (
            "sweep",
            [long.to_vec(), vec!["--set", "striker.velocity=0.5,1,2"]].concat(),
        ),
    ];
    for (cmd, sets) in cases {
        let parent = tmp.path().join(cmd);
        std::fs::create_dir(&parent).unwrap();
        let out = parent.join("out");
        let mut child = bin()
            .args([cmd, &chain(), "--out", out.to_str().unwrap()])
            .args(&sets)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // wait until the staging folder exists, then interrupt
        let t0 = std::time::Instant::now();
        loop {
            let staging = std::fs::read_dir(&parent)
                .unwrap()
                .any(|e| e.unwrap().file_name().to_string_lossy().contains("partial"));
            if staging {
                break;
            }
            assert!(t0.elapsed().as_secs() < 60, "{cmd}: no staging folder appeared");
            assert!(
                child.try_wait().unwrap().is_none(),
                "{cmd} ended before it could be interrupted"
            );
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
        let k = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status()
            .unwrap();
        assert!(k.success());
        let o = child.wait_with_output().unwrap();
        let t = text(&o);
        assert_eq!(o.status.code(), Some(130), "{cmd}: {t}");
        assert!(t.contains("interrupted: nothing written"), "{cmd}: {t}");
        let left: Vec<String> = std::fs::read_dir(&parent)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .collect();
        assert!(left.is_empty(), "{cmd} left {left:?}");
    }
}
