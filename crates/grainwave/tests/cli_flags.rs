//! Negative numbers for numeric flags, across subcommands: a value out of range is refused
//! with a message naming the flag and the valid range (never clap's advice to write
//! `-- -1`), and a negative value where one is valid is accepted. The unit test in
//! `main.rs` checks every numeric flag of every subcommand the same way, without running.
use std::process::{Command, Output};

fn run(args: &[&str], cwd: &std::path::Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainwave"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("run grainwave")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// [`text`] on one line: miette wraps long lines and frames them with `│`.
fn flat(o: &Output) -> String {
    text(o)
        .replace('│', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn negative_values_are_refused_with_the_flag_and_its_range() {
    let tmp = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str, &str); 9] = [
        (
            &["video", "front", "m.cine", "--pixel-scale", "-1"],
            "--pixel-scale",
            "a finite number > 0",
        ),
        (
            &["video", "diff", "m.cine", "--every", "-2"],
            "--every",
            "an integer ≥ 1",
        ),
        (
            &["tof", "data", "--cutoff-hz", "-5"],
            "--cutoff-hz",
            "a finite number > 0",
        ),
        (
            &["tof", "data", "--sensitivity", "-1,0.01"],
            "--sensitivity",
            "a finite number > 0",
        ),
        (
            &["tof", "data", "--order", "-4"],
            "--order",
            "an order from 1 to 24",
        ),
        (
            &[
                "segment",
                "s.csv",
                "--trigger",
                "A",
                "--level",
                "0",
                "--pre",
                "-3",
            ],
            "--pre",
            "an integer ≥ 0",
        ),
        (
            &["bench", "packing", "p.csv", "--threads", "-2"],
            "--threads",
            "an integer ≥ 1",
        ),
        (
            &[
                "photoelastic",
                "disk",
                "--force",
                "1",
                "--radius",
                "-0.01",
                "--thickness",
                "0.003",
                "--fringe-value",
                "1e4",
                "--out",
                "d",
            ],
            "--radius",
            "a finite number > 0",
        ),
        (
            &["sweep", "s.toml", "--set", "a=1", "--threads", "-1"],
            "--threads",
            "an integer ≥ 1",
        ),
    ];
    for (args, flag, range) in cases {
        let o = run(args, tmp.path());
        let t = text(&o);
        assert!(!o.status.success(), "{args:?}: {t}");
        assert!(t.contains(flag) && t.contains(range), "{args:?}: {t}");
        assert!(!t.contains("-- -"), "{args:?}: clap's advice in {t}");
    }
}

#[test]
fn negative_values_are_accepted_where_valid() {
    let tmp = tempfile::tempdir().unwrap();
    // a trigger frame before the first frame, and a negative segment level
    let o = run(
        &[
            "video",
            "synth",
            "m.cine",
            "--width",
            "8",
            "--height",
            "16",
            "--frames",
            "12",
            "--trigger",
            "-5",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", text(&o));
    let o = run(&["video", "info", "m.cine", "--json"], tmp.path());
    // frame 0 of the file is 5 frames after the trigger
    assert!(
        o.status.success() && text(&o).contains("\"first_image_no\": 5"),
        "{}",
        text(&o)
    );
    let t = text(&run(
        &["segment", "missing.csv", "--trigger", "A", "--level", "-0.5"],
        tmp.path(),
    ));
    assert!(t.contains("missing.csv") && !t.contains("--level"), "{t}");
}

/// Under `mpirun -np 2` each rank would run the whole scenario into the same folder: refused
/// before anything is written; one rank runs as usual.
#[test]
fn several_mpi_ranks_are_refused_before_anything_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/thesis/hertz_chain.toml"
    );
    for var in ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE"] {
        let o = Command::new(env!("CARGO_BIN_EXE_grainwave"))
            .args(["run", scenario, "--out", "r", "-q"])
            .env(var, "2")
            .current_dir(tmp.path())
            .output()
            .unwrap();
        let t = flat(&o);
        assert!(!o.status.success(), "{t}");
        assert!(
            t.contains("2 MPI ranks") && t.contains(var) && t.contains("--threads"),
            "{t}"
        );
        assert!(!tmp.path().join("r").exists());
    }
    // the default build has no MPI: `bench packing` under mpirun says how to get it
    let o = Command::new(env!("CARGO_BIN_EXE_grainwave"))
        .args(["bench", "packing", "no-such.csv"])
        .env("OMPI_COMM_WORLD_SIZE", "2")
        .current_dir(tmp.path())
        .output()
        .unwrap();
    let t = flat(&o);
    assert!(!o.status.success(), "{t}");
    assert!(t.contains("has no MPI") && t.contains("--features mpi"), "{t}");
    let o = Command::new(env!("CARGO_BIN_EXE_grainwave"))
        .args(["run", scenario, "--out", "r", "-q"])
        .env("OMPI_COMM_WORLD_SIZE", "1")
        .current_dir(tmp.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert!(tmp.path().join("r/summary.json").exists());
}
