//! `grainwave run --checkpoint-every / --resume`: a frictional 2-D packing with a servo lid
//! run straight equals the same run stopped at a checkpoint and resumed (final state file
//! byte for byte, summary numbers exactly), at 1 and at 2 threads; bad checkpoints and
//! mismatched scenarios are refused naming the file and the reason; the summary carries
//! the preparation's report.
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run_threads(threads: usize, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainwave"))
        .args(args)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .expect("grainwave runs")
}

fn run(args: &[&str]) -> Output {
    run_threads(1, args)
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn example() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/prepare/restart.toml")
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_resumed_run_equals_the_straight_run_at_1_and_2_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = example();
    for threads in [1, 2] {
        let straight = tmp.path().join(format!("straight{threads}"));
        let first = tmp.path().join(format!("first{threads}"));
        let resumed = tmp.path().join(format!("resumed{threads}"));
        let o = run_threads(
            threads,
            &[
                "run",
                s(&scenario),
                "--out",
                s(&straight),
                "--set",
                "simulation.duration=0.012",
                "-q",
            ],
        );
        assert!(o.status.success(), "{}", text(&o));
        let o = run_threads(
            threads,
            &[
                "run",
                s(&scenario),
                "--out",
                s(&first),
                "--set",
                "simulation.duration=0.006",
                "--checkpoint-every",
                "400",
                "-q",
            ],
        );
        assert!(o.status.success(), "{}", text(&o));
        let f = summary(&first);
        assert_eq!(f["restart"]["checkpoint"]["written"], 3, "{}", f["restart"]); // 400, 800, end
        let cp = first.join("checkpoint.npz");
        let o = run_threads(
            threads,
            &[
                "run",
                s(&scenario),
                "--out",
                s(&resumed),
                "--set",
                "simulation.duration=0.012",
                "--resume",
                s(&cp),
            ],
        );
        assert!(o.status.success(), "{}", text(&o));
        assert!(text(&o).contains("resumed from"), "{}", text(&o));
        let a = std::fs::read(straight.join("state_final.csv")).unwrap();
        let b = std::fs::read(resumed.join("state_final.csv")).unwrap();
        assert!(a == b, "{threads} threads: the final states differ");
        let (x, y) = (summary(&straight), summary(&resumed));
        for k in [
            "steps",
            "duration_s",
            "neighbor_builds",
            "contacts_closed",
            "max_overlap_ratio",
        ] {
            assert_eq!(x[k], y[k], "{k}");
        }
        for k in ["initial_j", "final_j", "dissipated_j", "work_in_j"] {
            assert_eq!(x["energy"][k], y["energy"][k], "energy.{k}");
        }
        for (wa, wb) in x["walls"]
            .as_array()
            .unwrap()
            .iter()
            .zip(y["walls"].as_array().unwrap())
        {
            for k in ["final_normal_force_n", "displacement_m", "speed_m_per_s"] {
                assert_eq!(wa[k], wb[k], "wall {} {k}", wa["name"]);
            }
        }
        // the run did something after the checkpoint: the lid moved and energy went
        assert_ne!(f["walls"][3]["displacement_m"], y["walls"][3]["displacement_m"]);
        assert_ne!(f["energy"]["dissipated_j"], y["energy"]["dissipated_j"]);
        let r = &y["restart"];
        assert_eq!(r["resumed_at_step"], f["steps"]);
        assert!(r["resumed_from"].as_str().unwrap().ends_with("checkpoint.npz"));
        assert!(y["steps"].as_u64().unwrap() > f["steps"].as_u64().unwrap());
    }
}

#[test]
fn another_thread_count_warns() {
    let tmp = tempfile::tempdir().unwrap();
    let first = tmp.path().join("first");
    let o = run(&[
        "run",
        s(&example()),
        "--out",
        s(&first),
        "--set",
        "simulation.duration=0.001",
        "--checkpoint-every",
        "1ms",
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let o = run_threads(
        2,
        &[
            "run",
            s(&example()),
            "--out",
            s(&tmp.path().join("second")),
            "--set",
            "simulation.duration=0.002",
            "--resume",
            s(&first.join("checkpoint.npz")),
            "-q",
        ],
    );
    assert!(o.status.success(), "{}", text(&o));
    let w = summary(&tmp.path().join("second"))["warnings"].to_string();
    assert!(w.contains("1 threads") && w.contains("not bit for bit"), "{w}");
}

#[test]
fn bad_checkpoints_and_other_scenarios_are_refused_naming_file_and_reason() {
    let tmp = tempfile::tempdir().unwrap();
    let first = tmp.path().join("first");
    let o = run(&[
        "run",
        s(&example()),
        "--out",
        s(&first),
        "--set",
        "simulation.duration=0.002",
        "--checkpoint-every",
        "100",
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let cp = first.join("checkpoint.npz");
    let bytes = std::fs::read(&cp).unwrap();
    let scenario = example();
    let resume = |file: &Path, sets: &[&str]| {
        let out = tmp.path().join("again");
        let mut args = vec![
            "run",
            s(&scenario),
            "--out",
            s(&out),
            "--overwrite",
            "--resume",
            s(file),
        ];
        args.extend(["--set", "simulation.duration=0.004"]);
        for x in sets {
            args.extend(["--set", x]);
        }
        let o = run(&args);
        assert!(!o.status.success());
        assert!(!text(&o).contains("panicked"), "{}", text(&o));
        assert!(!out.exists(), "no run folder for a refused resume");
        // miette wraps long lines behind a `│`: compare words
        let t = text(&o);
        let words: Vec<&str> = t.split_whitespace().filter(|w| *w != "│").collect();
        words.join(" ")
    };
    // truncated
    let cut = tmp.path().join("cut.npz");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let e = resume(&cut, &[]);
    assert!(e.contains("cut.npz") && e.contains("truncated"), "{e}");
    // another format version
    let mut f = grainwave_sim::checkpoint::read(&cp).unwrap();
    f.checkpoint.arrays.insert(
        "format".into(),
        grainwave_dem::CheckpointArray::Str(vec!["grainwave.checkpoint.v7".into()]),
    );
    let v7 = tmp.path().join("v7.npz");
    grainwave_sim::checkpoint::write(&v7, &f).unwrap();
    let e = resume(&v7, &[]);
    assert!(
        e.contains("v7.npz") && e.contains("v7") && e.contains("grainwave.checkpoint.v1"),
        "{e}"
    );
    // a state file is not a checkpoint
    let state = tmp.path().join("state.npz");
    let o = run(&["prepare", s(&example()), "--out", s(&state), "--no-plots", "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let e = resume(&state, &[]);
    assert!(
        e.contains("state.npz") && e.contains("not a grainwave checkpoint"),
        "{e}"
    );
    // another scenario: the key that differs is named
    let e = resume(&cp, &["contact.friction=0.3"]);
    assert!(
        e.contains("checkpoint.npz") && e.contains("contact.friction"),
        "{e}"
    );
    // a duration that ends before the checkpoint
    let e = resume(&cp, &["simulation.duration=0.001"]);
    assert!(e.contains("raise simulation.duration"), "{e}");
    // bad --checkpoint-every
    let o = run(&[
        "run",
        s(&example()),
        "--out",
        s(&tmp.path().join("x")),
        "--checkpoint-every",
        "soon",
    ]);
    assert!(!o.status.success());
    assert!(text(&o).contains("--checkpoint-every soon"), "{}", text(&o));
    // a chain
    let chain = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/thesis/hertz_chain.toml");
    let o = run(&[
        "run",
        s(&chain),
        "--out",
        s(&tmp.path().join("c")),
        "--resume",
        s(&cp),
    ]);
    assert!(!o.status.success());
    assert!(text(&o).contains("2-D/3-D"), "{}", text(&o));
}

#[test]
fn the_summary_carries_the_preparation_report() {
    let tmp = tempfile::tempdir().unwrap();
    // [prepare] in the run scenario
    let out = tmp.path().join("run");
    let o = run(&[
        "run",
        s(&example()),
        "--out",
        s(&out),
        "--set",
        "simulation.duration=1e-4",
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let p = &summary(&out)["prepare"];
    assert_eq!(p["origin"], "[prepare]");
    assert_eq!(p["seed"], 3);
    assert_eq!(p["stats"]["particles"], 72);
    let phi = p["stats"]["packing_fraction"].as_f64().unwrap();
    assert!(phi > 0.5 && phi < 0.92, "{phi}");
    assert!(p["stats"]["coordination_no_rattlers"].as_f64().is_some());
    assert!(p["stats"]["pressure_pa"].as_f64().is_some());
    // a state file written by `grainwave prepare`, with its report folder beside it
    let hex = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/prepare/hexagonal.toml");
    let state = tmp.path().join("hex.csv");
    let o = run(&["prepare", s(&hex), "--out", s(&state), "--no-plots", "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let prepared = summary(&tmp.path().join("hex"));
    let mut scenario = std::fs::read_to_string(&hex).unwrap();
    scenario = scenario[..scenario.find("[prepare.lattice]").unwrap()].to_string();
    scenario = scenario.replace("[simulation]\n", "[simulation]\nduration = 1e-4\n");
    scenario.push_str("[particles]\nfile = \"hex.csv\"\n");
    let sc = tmp.path().join("from_state.toml");
    std::fs::write(&sc, scenario).unwrap();
    let out = tmp.path().join("from_state");
    let o = run(&["run", s(&sc), "--out", s(&out), "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let p = &summary(&out)["prepare"];
    assert_eq!(p["origin"], "report", "{p}");
    for k in [
        "particles",
        "packing_fraction",
        "pressure_pa",
        "coordination_no_rattlers",
    ] {
        let (a, b) = (
            p["stats"][k].as_f64().unwrap(),
            prepared["stats"][k].as_f64().unwrap(),
        );
        assert!((a - b).abs() <= 1e-12 * b.abs(), "{k}: {a} vs {b}");
    }
    // (JSON numbers are re-read: the last digit may differ)
    let (sa, sb) = (
        p["steps"].as_array().unwrap(),
        prepared["steps"].as_array().unwrap(),
    );
    assert_eq!(sa.len(), 1);
    assert_eq!(sa.len(), sb.len());
    assert_eq!(sa[0]["kind"], sb[0]["kind"]);
    assert_eq!(sa[0]["pressure_pa"], sb[0]["pressure_pa"]);
    assert!(p["report"].as_str().unwrap().ends_with("summary.json"));
    // a state file without a report: no prepare object
    std::fs::remove_dir_all(tmp.path().join("hex")).unwrap();
    let out = tmp.path().join("bare");
    let o = run(&["run", s(&sc), "--out", s(&out), "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(summary(&out).get("prepare").is_none());
}
