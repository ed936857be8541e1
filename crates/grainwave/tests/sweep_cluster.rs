//! `grainwave sweep --slurm`, `--variant`, `sweep status` and `sweep collect` without a
//! cluster: the folder a job array fills, run by hand, equals a local sweep; bad input.
//! (scripts/slurm-test.sh runs the same against a real one-node Slurm.)
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_grainwave"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn chain() -> String {
    root()
        .join("examples/thesis/hertz_chain.toml")
        .display()
        .to_string()
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("grainwave runs")
}

/// stdout and stderr, with miette's line wrapping undone (words joined by single spaces).
fn text(o: &Output) -> String {
    let all = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    all.replace('│', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", text(&o));
    text(&o)
}

fn refused(args: &[&str]) -> String {
    let o = run(args);
    assert!(!o.status.success(), "{args:?} was accepted: {}", text(&o));
    text(&o)
}

fn states(dir: &Path) -> Vec<String> {
    let o = run(&["sweep", "status", dir.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    v.as_array()
        .unwrap()
        .iter()
        .map(|s| s["state"].as_str().unwrap().to_string())
        .collect()
}

/// A copy of the 2-D drop example in `dir`, for sweeps that name its state file.
fn disks(dir: &Path) -> String {
    for f in ["drop_on_disks.toml", "disk_column.csv"] {
        std::fs::copy(root().join("examples/packings").join(f), dir.join(f)).unwrap();
    }
    dir.join("drop_on_disks.toml").display().to_string()
}

#[test]
fn a_slurm_sweep_run_by_hand_collects_to_the_local_sweep() {
    let d = tempfile::tempdir().unwrap();
    let (local, cl) = (d.path().join("local"), d.path().join("cl"));
    let set = "striker.velocity=0.05,0.5,2";
    ok(&[
        "sweep",
        &chain(),
        "--set",
        set,
        "--out",
        local.to_str().unwrap(),
        "-q",
    ]);
    let out = ok(&[
        "sweep",
        &chain(),
        "--set",
        set,
        "--slurm",
        "--out",
        cl.to_str().unwrap(),
        "--partition",
        "short",
        "--time",
        "00:30:00",
        "--cpus-per-task",
        "2",
        "--max-parallel",
        "2",
    ]);
    assert!(out.contains("3 variants") && out.contains("sbatch"), "{out}");
    let script = std::fs::read_to_string(cl.join("sweep.sbatch")).unwrap();
    for line in [
        "#SBATCH --array=0-2%2",
        "#SBATCH --cpus-per-task=2",
        "#SBATCH --time=00:30:00",
        "#SBATCH --partition=short",
        "sweep --variant \"$SLURM_ARRAY_TASK_ID\"",
    ] {
        assert!(script.contains(line), "{line} not in\n{script}");
    }
    assert_eq!(states(&cl), ["pending"; 3]);
    let t = refused(&["sweep", "collect", cl.to_str().unwrap()]);
    assert!(t.contains("no variant has finished"), "{t}");
    assert!(!cl.join("sweep.csv").exists());
    let t = refused(&[
        "sweep",
        "--variant",
        "0",
        cl.to_str().unwrap(),
        "--set",
        "chain.count=50",
    ]);
    assert!(t.contains("do not apply"), "{t}");
    // each variant reproduces on its own: one by hand, then the rest as a local runner
    ok(&["sweep", "--variant", "1", cl.to_str().unwrap(), "-q"]);
    assert_eq!(states(&cl), ["pending", "done", "pending"]);
    let before = std::fs::metadata(cl.join("runs/0001/summary.json"))
        .unwrap()
        .modified()
        .unwrap();
    let out = ok(&["sweep", "--variant", "all", cl.to_str().unwrap()]);
    assert!(
        out.contains("done already"),
        "a finished variant ran again: {out}"
    );
    let after = std::fs::metadata(cl.join("runs/0001/summary.json"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(before, after);
    ok(&["sweep", "collect", cl.to_str().unwrap(), "-q"]);
    let (a, b) = (
        std::fs::read_to_string(local.join("sweep.csv")).unwrap(),
        std::fs::read_to_string(cl.join("sweep.csv")).unwrap(),
    );
    assert_eq!(a, b, "collected sweep.csv differs from the local sweep's");
    for f in ["sweep_speed.png", "sweep_arrivals.svg", "summary.json"] {
        assert!(cl.join(f).is_file(), "collect wrote no {f}");
    }
    // the fit is the local sweep's
    let fit = |p: &Path| {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(p.join("summary.json")).unwrap()).unwrap();
        v["power_laws"].clone()
    };
    assert_eq!(fit(&local), fit(&cl));
}

#[test]
fn a_failed_variant_is_a_row_and_reruns_alone_once_fixed() {
    let d = tempfile::tempdir().unwrap();
    let scen = disks(d.path());
    let cl = d.path().join("cl");
    let set = "particles.file=disk_column.csv,later.csv";
    let out = ok(&[
        "sweep",
        &scen,
        "--set",
        set,
        "--slurm",
        "--out",
        cl.to_str().unwrap(),
    ]);
    assert!(out.contains("variant 1") && out.contains("will fail"), "{out}");
    let out = refused(&["sweep", "--variant", "all", cl.to_str().unwrap()]);
    assert!(out.contains("later.csv"), "{out}");
    assert_eq!(states(&cl), ["done", "failed"]);
    let status = ok(&["sweep", "status", cl.to_str().unwrap()]);
    assert!(
        status.contains("later.csv") && status.contains("1 done, 1 failed"),
        "{status}"
    );
    ok(&["sweep", "collect", cl.to_str().unwrap(), "-q"]);
    let csv = std::fs::read_to_string(cl.join("sweep.csv")).unwrap();
    let row = csv.lines().nth(2).unwrap();
    assert!(
        row.starts_with("1,later.csv,failed,") && row.contains("cannot read"),
        "{row}"
    );
    // the state file is made: the failed variant runs, the finished one is left alone
    let before = std::fs::metadata(cl.join("runs/0000/summary.json"))
        .unwrap()
        .modified()
        .unwrap();
    std::fs::copy(d.path().join("disk_column.csv"), d.path().join("later.csv")).unwrap();
    ok(&["sweep", "--variant", "all", cl.to_str().unwrap(), "-q"]);
    assert_eq!(states(&cl), ["done", "done"]);
    let after = std::fs::metadata(cl.join("runs/0000/summary.json"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(before, after);
    assert!(!cl.join("runs/0001/failure.txt").exists());
    // a state file gone after the sweep was written: the variant fails with its error, the
    // folder is not broken
    let again = d.path().join("again");
    ok(&[
        "sweep",
        &scen,
        "--set",
        set,
        "--slurm",
        "--out",
        again.to_str().unwrap(),
    ]);
    std::fs::remove_file(d.path().join("later.csv")).unwrap();
    let out = refused(&["sweep", "--variant", "1", again.to_str().unwrap()]);
    assert!(out.contains("FAILED") && out.contains("later.csv"), "{out}");
    assert_eq!(states(&again)[1], "failed");
}

#[test]
fn sigterm_leaves_no_summary_and_the_rerun_resumes_from_the_checkpoint() {
    let d = tempfile::tempdir().unwrap();
    let scen = disks(d.path());
    let cl = d.path().join("cl");
    ok(&[
        "sweep",
        &scen,
        "--set",
        "simulation.duration=10,0.01",
        "--slurm",
        "--checkpoint-every",
        "0.1s",
        "--out",
        cl.to_str().unwrap(),
    ]);
    let mut child = bin()
        .args([
            "sweep",
            "--variant",
            "0",
            cl.to_str().unwrap(),
            "--threads",
            "1",
            "-q",
        ])
        .spawn()
        .unwrap();
    let cp = cl.join("checkpoints/0000.npz");
    let t0 = std::time::Instant::now();
    while !cp.exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert!(cp.exists(), "no checkpoint after 60 s");
    // as Slurm at the time limit
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert!(
        !cl.join("runs/0000/summary.json").exists(),
        "a killed variant left its summary"
    );
    let left: Vec<String> = std::fs::read_dir(cl.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    assert!(left.is_empty(), "the killed variant left {left:?}");
    assert!(cp.exists(), "the checkpoint did not survive");
    let tmp: Vec<String> = std::fs::read_dir(cl.join("checkpoints"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(tmp.is_empty(), "temporary files left: {tmp:?}");
    assert_eq!(states(&cl)[0], "interrupted");
    ok(&["sweep", "--variant", "0", cl.to_str().unwrap(), "-q"]);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cl.join("runs/0000/summary.json")).unwrap()).unwrap();
    assert!(
        s["restart"]["resumed_at_step"].as_u64().unwrap() > 0,
        "{}",
        s["restart"]
    );
    assert_eq!(s["steps"], s["restart"]["checkpoint"]["at_step"]);
    assert!(cl.join("runs/0000/checkpoint.npz").is_file() && !cp.exists());
}

#[test]
fn bad_input_is_refused_with_what_would_be_valid() {
    let d = tempfile::tempdir().unwrap();
    let cl = d.path().join("cl");
    let c = cl.to_str().unwrap();
    let set = "striker.velocity=0.1,1";
    // --submit without sbatch on the PATH: the sweep is written, and the message says where to submit it
    let o = bin()
        .args(["sweep", &chain(), "--set", set, "--slurm", "--out", c, "--submit"])
        .env("PATH", "/nonexistent")
        .output()
        .unwrap();
    let t = text(&o);
    assert!(
        !o.status.success() && t.contains("sbatch is not on the PATH") && t.contains("sweep.sbatch"),
        "{t}"
    );
    assert!(cl.join("manifest.json").is_file() && cl.join("sweep.sbatch").is_file());
    // the same sweep again keeps the folder; another sweep into it is refused
    let t = ok(&["sweep", &chain(), "--set", set, "--slurm", "--out", c]);
    assert!(t.contains("same sweep"), "{t}");
    let t = refused(&[
        "sweep",
        &chain(),
        "--set",
        "striker.velocity=0.1,2",
        "--slurm",
        "--out",
        c,
    ]);
    assert!(
        t.contains("different sweep") && t.contains("striker.velocity=0.1,1"),
        "{t}"
    );
    let t = refused(&[
        "sweep",
        &chain(),
        "--set",
        set,
        "--set",
        "chain.count=120",
        "--slurm",
        "--out",
        c,
    ]);
    assert!(t.contains("different sweep"), "{t}");
    // a manifest edited by hand into inconsistency
    let m = cl.join("manifest.json");
    let good = std::fs::read_to_string(&m).unwrap();
    std::fs::write(
        &m,
        good.replacen("\"striker.velocity=1\"", "\"striker.velocity=3\"", 1),
    )
    .unwrap();
    for args in [
        vec!["sweep", "status", c],
        vec!["sweep", "--variant", "1", c],
        vec!["sweep", "collect", c],
    ] {
        let t = refused(&args);
        assert!(
            t.contains("edited by hand") && t.contains("manifest.json"),
            "{args:?}: {t}"
        );
    }
    let mut v: serde_json::Value = serde_json::from_str(&good).unwrap();
    v["variants"][1]["resolved"] = serde_json::Value::String(
        v["variants"][1]["resolved"]
            .as_str()
            .unwrap()
            .replace("velocity = 1.0", "velocity = 3.0"),
    );
    std::fs::write(&m, serde_json::to_string(&v).unwrap()).unwrap();
    let t = refused(&["sweep", "--variant", "1", c]);
    assert!(t.contains("resolved scenario does not match"), "{t}");
    std::fs::write(&m, "{ not json").unwrap();
    let t = refused(&["sweep", "status", c]);
    assert!(t.contains("not a sweep manifest") && t.contains("line 1"), "{t}");
    std::fs::write(&m, &good).unwrap();
    let t = refused(&["sweep", "--variant", "7", c]);
    assert!(t.contains("0 to 1"), "{t}");
}

#[test]
fn bad_flags_and_foreign_folders_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let c = d.path().join("cl").display().to_string();
    let c = c.as_str();
    let set = "striker.velocity=0.1,1";
    ok(&["sweep", &chain(), "--set", set, "--slurm", "--out", c]);
    let t = refused(&["sweep", "--variant", "x", c]);
    assert!(t.contains("--variant 3"), "{t}");
    let t = refused(&["sweep", &chain(), "--set", set, "--partition", "short"]);
    assert!(t.contains("--slurm"), "{t}");
    let other = d.path().join("o").display().to_string();
    let t = refused(&[
        "sweep",
        &chain(),
        "--set",
        set,
        "--slurm",
        "--out",
        &other,
        "--time",
        "2h",
    ]);
    assert!(t.contains("HH:MM:SS"), "{t}");
    let t = refused(&[
        "sweep",
        &chain(),
        "--set",
        set,
        "--slurm",
        "--out",
        &other,
        "--checkpoint-every",
        "100",
    ]);
    assert!(t.contains("2-D/3-D"), "{t}");
    let extra = d.path().join("site.sbatch");
    std::fs::write(&extra, "#SBATCH --account=granular\nmodule load gcc\n").unwrap();
    let t = refused(&[
        "sweep",
        &chain(),
        "--set",
        set,
        "--slurm",
        "--out",
        &other,
        "--sbatch-extra",
        extra.to_str().unwrap(),
    ]);
    assert!(t.contains("line 2") && t.contains("module load gcc"), "{t}");
    std::fs::write(&extra, "#SBATCH --account=granular\n").unwrap();
    ok(&[
        "sweep",
        &chain(),
        "--set",
        set,
        "--slurm",
        "--out",
        &other,
        "--sbatch-extra",
        extra.to_str().unwrap(),
    ]);
    let script = std::fs::read_to_string(d.path().join("o/sweep.sbatch")).unwrap();
    assert!(script.contains("#SBATCH --account=granular\n"), "{script}");
    // a folder that is not a sweep's
    let notes = d.path().join("notes");
    std::fs::create_dir(&notes).unwrap();
    std::fs::write(notes.join("a.txt"), "mine").unwrap();
    let t = refused(&[
        "sweep",
        &chain(),
        "--set",
        set,
        "--slurm",
        "--out",
        notes.to_str().unwrap(),
        "--overwrite",
    ]);
    assert!(t.contains("not a sweep folder"), "{t}");
    assert!(notes.join("a.txt").exists());
    let t = refused(&["sweep", "status", notes.to_str().unwrap()]);
    assert!(t.contains("cannot read the manifest"), "{t}");
}
