//! `grainwave prepare`: a jammed packing at its target pressure written in every format and
//! read back equal, reproducibility, a run that starts from a prepared state or prepares
//! itself, and bad input (a mixture that does not fit, a box that cannot be compressed, a
//! state file with a NaN or a missing column, an unknown format).
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn grainwave(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainwave"))
        .args(args)
        .output()
        .expect("grainwave runs")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/prepare")
        .join(name)
        .to_str()
        .unwrap()
        .to_string()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn jammed_disks_at_target_pressure_in_every_format() {
    let tmp = tempfile::tempdir().unwrap();
    let (csv, npz, data): (PathBuf, PathBuf, PathBuf) = (
        tmp.path().join("j.csv"),
        tmp.path().join("j.npz"),
        tmp.path().join("j.data"),
    );
    let small = [
        "--set",
        "prepare.mixture.count=160",
        "--set",
        "box.size=[0.125, 0.125]",
    ];
    let jam = example("jammed_disks.toml");
    let mut args = vec!["prepare", jam.as_str()];
    args.extend(["--out", s(&csv), "--out", s(&npz), "--out", s(&data), "-q"]);
    args.extend(small);
    let o = grainwave(&args);
    assert!(o.status.success(), "{}", text(&o));
    let report = tmp.path().join("j");
    let sm = summary(&report);
    let st = &sm["stats"];
    let p = st["pressure_over_e_star"].as_f64().unwrap();
    assert!((p / 1e-4 - 1.0).abs() < 0.02, "p/E* = {p}");
    assert!(
        st["residual_ratio"].as_f64().unwrap() < 1e-2,
        "{}",
        st["residual_ratio"]
    );
    let z = st["coordination_no_rattlers"].as_f64().unwrap();
    assert!(z > 3.9 && z < 4.5, "Z without rattlers {z}");
    let phi = st["packing_fraction"].as_f64().unwrap();
    assert!(phi > 0.82 && phi < 0.87, "φ {phi}");
    assert_eq!(st["particles"], 160);
    assert_eq!(sm["steps"][0]["kind"], "compress");
    assert!(sm["provenance"].is_object());
    for f in [
        "force_distribution.png",
        "force_distribution.svg",
        "packing.png",
        "scenario.resolved.toml",
    ] {
        assert!(report.join(f).exists(), "missing {f}");
    }
    // the three formats hold the same state
    let a = grainwave_io::state::read(&csv, 2).unwrap();
    let b = grainwave_io::state::read(&npz, 2).unwrap();
    let c = grainwave_io::state::read(&data, 2).unwrap();
    assert_eq!(a.pos, b.pos);
    assert_eq!(a.pos, c.pos);
    assert_eq!(a.radius, c.radius);
    assert_eq!(a.species, c.species);
    assert_eq!(a.simbox, b.simbox);
    assert_eq!(a.simbox.as_ref().unwrap().hi, c.simbox.as_ref().unwrap().hi);
    // same seed, same packing; existing outputs need --overwrite
    let again = tmp.path().join("again.csv");
    let mut args2 = vec!["prepare", jam.as_str(), "--out", s(&again), "-q", "--no-plots"];
    args2.extend(small);
    let o = grainwave(&args2);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(std::fs::read(&csv).unwrap(), std::fs::read(&again).unwrap());
    let o = grainwave(&args2);
    assert!(
        !o.status.success() && text(&o).contains("--overwrite"),
        "{}",
        text(&o)
    );
    // a run starts from the prepared state (its box comes from the file)
    let run_toml = tmp.path().join("run.toml");
    std::fs::write(
        &run_toml,
        format!(
            "[simulation]\ndimension = 2\nduration = 1e-4\n\n[materials.ps4]\nyoung_modulus = 4e6\npoisson_ratio = 0.45\ndensity = 1050.0\n\n\
             [[species]]\nname = \"small\"\nshape = \"disk\"\nmaterial = \"ps4\"\nlength = 3e-3\n\n\
             [[species]]\nname = \"large\"\nshape = \"disk\"\nmaterial = \"ps4\"\nlength = 3e-3\n\n\
             [particles]\nfile = \"{}\"\n",
            npz.file_name().unwrap().to_str().unwrap()
        ),
    )
    .unwrap();
    let o = grainwave(&["run", s(&run_toml), "--out", s(&tmp.path().join("run")), "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let rs = summary(&tmp.path().join("run"));
    assert_eq!(rs["particles"], 160, "{rs}");
}

#[test]
fn lattices_and_a_run_that_prepares_itself() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("fcc.data");
    let o = grainwave(&[
        "prepare",
        &example("fcc.toml"),
        "--out",
        s(&out),
        "-q",
        "--set",
        "box.size=[0.0128, 0.0128, 0.0128]",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let st = &summary(&tmp.path().join("fcc"))["stats"];
    assert_eq!(st["particles"], 32, "{st}");
    let text_data = std::fs::read_to_string(&out).unwrap();
    assert!(text_data.contains("32 atoms") && text_data.contains("Atoms # sphere"));
    let hex = tmp.path().join("hex.csv");
    let o = grainwave(&["prepare", &example("hexagonal.toml"), "--out", s(&hex), "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let st = &summary(&tmp.path().join("hex"))["stats"];
    assert_eq!(st["particles"], 240);
    // a perfect crystal: every disk has 6 contacts
    assert!((st["coordination"].as_f64().unwrap() - 6.0).abs() < 1e-9, "{st}");
    assert!((st["pressure_pa"].as_f64().unwrap() / 1000.0 - 1.0).abs() < 0.02);
    // the same [prepare] inside a run scenario: prepared before the wave
    let run_toml = tmp.path().join("hexrun.toml");
    let mut t = std::fs::read_to_string(example("hexagonal.toml")).unwrap();
    t = t.replace("dimension = 2", "dimension = 2\nduration = 1e-4");
    std::fs::write(&run_toml, t).unwrap();
    let o = grainwave(&["run", s(&run_toml), "--out", s(&tmp.path().join("hexrun")), "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(summary(&tmp.path().join("hexrun"))["particles"], 240);
}

#[test]
fn a_deposited_column_comes_to_rest() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("col.npz");
    let o = grainwave(&[
        "prepare",
        &example("column.toml"),
        "--out",
        s(&out),
        "-q",
        "--no-plots",
        "--set",
        "prepare.mixture.count=40",
        "--set",
        "box.size=[0.05, 0.1]",
        "--set",
        "walls.2.point=[0.05, 0.0]",
        "--set",
        "prepare.steps.1.taps=1",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let sm = summary(&tmp.path().join("col"));
    assert_eq!(sm["steps"][0]["kind"], "deposit");
    assert!(sm["steps"][0]["report"]["kinetic_ratio"].as_f64().unwrap() < 1e-6);
    assert_eq!(sm["steps"][1]["report"].as_array().unwrap().len(), 1);
    assert!(sm["stats"]["wall_contacts"].as_u64().unwrap() > 0);
    // open at the top: φ of the column itself, a dense 2-D bidisperse packing
    let phi = sm["stats"]["packing_fraction"].as_f64().unwrap();
    assert!(phi > 0.6 && phi < 0.9, "φ {phi}");
}

#[test]
fn bad_input_names_the_key_file_or_line() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("x.csv");
    let fails = |args: &[&str], want: &[&str]| {
        let mut args = args.to_vec();
        args.push("--overwrite");
        let o = grainwave(&args);
        let t = text(&o);
        assert!(!o.status.success(), "{args:?} succeeded: {t}");
        for w in want {
            assert!(t.contains(w), "{args:?}: `{w}` not in {t}");
        }
    };
    let jam = example("jammed_disks.toml");
    // a distribution that does not fit the box
    fails(
        &[
            "prepare",
            &jam,
            "--out",
            s(&out),
            "--set",
            "prepare.mixture.count=5000",
        ],
        &["prepare.mixture"],
    );
    // an unknown format
    fails(
        &["prepare", &jam, "--out", s(&tmp.path().join("x.xyz"))],
        &[".xyz", ".npz"],
    );
    // an open axis cannot be compressed affinely
    fails(
        &[
            "prepare",
            &jam,
            "--out",
            s(&out),
            "--set",
            "box.periodic=[true, false]",
        ],
        &["prepare.steps.0", "open"],
    );
    // the column without gravity cannot deposit
    let col = example("column.toml");
    fails(
        &[
            "prepare",
            &col,
            "--out",
            s(&out),
            "--set",
            "gravity.vector=[0.0, 0.0]",
            "--set",
            "prepare.mixture.count=20",
        ],
        &["prepare.steps.0", "gravity"],
    );
    // state files with a NaN or a missing column, named with their line
    let scen = tmp.path().join("from_file.toml");
    std::fs::write(
        &scen,
        "[simulation]\ndimension = 2\nduration = 1e-4\n\n[material]\nyoung_modulus = 4e6\npoisson_ratio = 0.45\ndensity = 1050.0\n\n\
         [[species]]\nname = \"d\"\nradius = 3e-3\n\n[box]\nsize = [0.1, 0.1]\n\n[particles]\nfile = \"s.csv\"\n",
    )
    .unwrap();
    std::fs::write(
        tmp.path().join("s.csv"),
        "x,y,r\n0.05,0.05,0.003\n0.02,nan,0.003\n",
    )
    .unwrap();
    fails(
        &["prepare", s(&scen), "--out", s(&out)],
        &["s.csv", "line 3", "`y`"],
    );
    std::fs::write(tmp.path().join("s.csv"), "x,r\n0.05,0.003\n").unwrap();
    fails(
        &["prepare", s(&scen), "--out", s(&out)],
        &["s.csv", "no `y` column"],
    );
    let data = tmp.path().join("s.data");
    std::fs::write(&data, "t\n\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n-1 1 zlo zhi\n\nAtoms # sphere\n\n1 1 0.006 1000 0.5 inf 0\n").unwrap();
    let t = std::fs::read_to_string(&scen).unwrap().replace("s.csv", "s.data");
    std::fs::write(&scen, t).unwrap();
    fails(&["prepare", s(&scen), "--out", s(&out)], &["s.data", "line 11"]);
    // chains are not prepared here
    let chain = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/thesis");
    if let Some(first) = std::fs::read_dir(&chain).ok().and_then(|mut d| {
        d.find(|e| {
            e.as_ref()
                .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "toml"))
        })
    }) {
        let p = first.unwrap().path();
        fails(&["prepare", s(&p), "--out", s(&out)], &["simulation.dimension"]);
    }
}

/// Small polydisperse layers rearrange during compression (a stage's pressure can drop
/// below the one before): every seed must still reach the target, at low and high pressure.
#[test]
fn small_polydisperse_layers_jam_for_every_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let toml = tmp.path().join("layer.toml");
    std::fs::write(
        &toml,
        "[simulation]\ndimension = 2\nseed = 1\n\n\
         [materials.glass]\nyoung_modulus = 63e9\npoisson_ratio = 0.23\ndensity = 2500.0\n\n\
         [[species]]\nname = \"bead\"\nshape = \"sphere\"\nmaterial = \"glass\"\nradius = 1.25e-3\n\n\
         [box]\nsize = [0.09, 0.024]\nperiodic = [false, true]\nwalls = true\n\n\
         [prepare.mixture]\npacking_fraction = 0.5\n[[prepare.mixture.components]]\nradius_min = 1.0e-3\nradius_max = 2.0e-3\n\n\
         [[prepare.steps]]\nkind = \"compress\"\nreduced_pressure = 1e-4\n",
    )
    .unwrap();
    let mut packings = std::collections::BTreeSet::new();
    for target in ["1e-4", "1e-6"] {
        for seed in 1..=8 {
            let out = tmp.path().join(format!("s{seed}_{target}.csv"));
            let seed_key = format!("simulation.seed={seed}");
            let p_key = format!("prepare.steps.0.reduced_pressure={target}");
            let o = grainwave(&[
                "prepare",
                s(&toml),
                "--out",
                s(&out),
                "-q",
                "--no-plots",
                "--set",
                &seed_key,
                "--set",
                &p_key,
            ]);
            assert!(o.status.success(), "seed {seed}, p/E* = {target}: {}", text(&o));
            let sm = summary(&tmp.path().join(format!("s{seed}_{target}")));
            let p = sm["stats"]["pressure_over_e_star"].as_f64().unwrap();
            let want: f64 = target.parse().unwrap();
            assert!(
                (p / want - 1.0).abs() <= 0.0101,
                "seed {seed}: p/E* = {p}, target {want}"
            );
            packings.insert(format!(
                "{:.12}",
                sm["stats"]["packing_fraction"].as_f64().unwrap()
            ));
        }
    }
    // the seed reaches the placement: sixteen different packings
    assert_eq!(packings.len(), 16);
}
