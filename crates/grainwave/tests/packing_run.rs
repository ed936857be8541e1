//! `grainwave run` on 2-D and 3-D scenarios: outputs, state round trip, bad input.
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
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

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/packings")
        .join(name)
}

#[test]
fn a_2d_drop_writes_its_folder_and_a_state_that_reads_back() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("drop");
    let o = run(&[
        "run",
        example("drop_on_disks.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    for f in [
        "summary.json",
        "scenario.resolved.toml",
        "state_final.csv",
        "walls.csv",
        "energy.csv",
        "energy.png",
        "wall_forces.svg",
        "vtk/frame.pvd",
    ] {
        assert!(out.join(f).exists(), "missing {f}");
    }
    let s: Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["dimension"], 2);
    assert_eq!(s["particles"], 30);
    assert!(
        s["energy"]["max_relative_drift"].as_f64().unwrap() < 1e-3,
        "{}",
        s["energy"]
    );
    let plate = s["walls"]
        .as_array()
        .unwrap()
        .iter()
        .find(|w| w["name"] == "plate")
        .unwrap();
    assert!(
        plate["max_normal_force_n"].as_f64().unwrap() > 0.0,
        "the dropped plate hit the disks"
    );
    // the resolved scenario reproduces the run
    let again = tmp.path().join("again");
    let o = run(&[
        "run",
        out.join("scenario.resolved.toml").to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let s2: Value =
        serde_json::from_str(&std::fs::read_to_string(again.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["energy"]["final_j"], s2["energy"]["final_j"]);
    // the final state is a valid particle file for a new run
    // (without the plate: it is re-created at its initial height, which the bouncing disks
    // have left behind, and the engine rightly refuses particles outside a wall)
    let full = std::fs::read_to_string(example("drop_on_disks.toml")).unwrap();
    let (head, tail) = full.split_once("[[walls]]").unwrap();
    let tail = &tail[tail.find("[gravity]").unwrap()..];
    let scen = format!("{head}{tail}").replace(
        "file = \"disk_column.csv\"",
        &format!("file = \"{}\"", out.join("state_final.csv").display()),
    );
    let p = tmp.path().join("continue.toml");
    std::fs::write(&p, scen).unwrap();
    let o = run(&[
        "run",
        p.to_str().unwrap(),
        "--out",
        tmp.path().join("c").to_str().unwrap(),
        "-q",
        "--set",
        "simulation.duration=1e-3",
    ]);
    assert!(o.status.success(), "{}", text(&o));
}

#[test]
fn packing_input_errors_name_the_key() {
    let tmp = tempfile::tempdir().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--set", "walls.0.normal=[0.0,0.0]"], "walls.0.normal"),
        (&["--set", "walls.0.mass=-1"], "walls.0.mass"),
        (&["--set", "species.0.material=steel"], "steel"),
        (&["--set", "contact.friction=-0.2"], "contact.friction"),
        (&["--set", "contact.velocity_arm=centre"], "contact_point"),
        (&["--set", "contact.damping_rule=lammps"], "lammps_tsuji"),
        (
            &[
                "--set",
                "contact.damping_rule=lammps_tsuji",
                "--set",
                "contact.restitution=1",
            ],
            "contact.damping_rule",
        ),
        (&["--set", "simulation.dimension=3"], "dimension = 2"),
        (&["--set", "box.size=[0.01,0.01]"], "outside the box"),
        (&["--set", "striker.velocity=1"], "[striker]"),
        (&["--set", "particles.file=nothing.csv"], "nothing.csv"),
        (&["--set", "simulation.duration=auto"], "simulation.duration"),
    ];
    for (extra, needle) in cases {
        let out = tmp.path().join("x");
        let ex = example("drop_on_disks.toml");
        let mut args = vec!["run", ex.to_str().unwrap(), "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = run(&args);
        assert!(!o.status.success(), "{extra:?} should fail");
        assert!(text(&o).contains(needle), "{extra:?}: {}", text(&o));
        assert!(!out.exists(), "no folder for invalid input");
    }
}

#[test]
fn a_hilbert_ordered_run_writes_its_final_state_with_the_files_ids_and_rows() {
    // ≥ 4096 particles are stored along a Hilbert curve; state_final.csv must still list
    // them in file order with the file's ids (a permutation far from the row numbers), so
    // that a run started from it names the same particles
    let tmp = tempfile::tempdir().unwrap();
    let (n, cols, r) = (4200usize, 70usize, 1e-3);
    let mut csv = String::from("x,y,r,id\n");
    let mut want = Vec::new();
    for k in 0..n {
        let (x, y) = (3.0 * r * (k % cols) as f64, 3.0 * r * (k / cols) as f64);
        let id = 100 + (k as u64 * 2741 + 17) % n as u64;
        csv.push_str(&format!("{x},{y},{r},{id}\n"));
        want.push((id, x, y));
    }
    std::fs::write(tmp.path().join("grid.csv"), csv).unwrap();
    let sc = tmp.path().join("grid.toml");
    std::fs::write(
        &sc,
        r#"
[simulation]
dimension = 2
duration = 1e-6
timestep = 1e-7

[materials.glass]
young_modulus = 63e9
poisson_ratio = 0.23
density = 2500.0

[[species]]
name = "bead"
shape = "disk"
material = "glass"
radius = 1e-3
length = 2e-3

[contact]
model = "hertz"
tangential = "none"

[particles]
file = "grid.csv"

[output]
vtk = false
plots = false
"#,
    )
    .unwrap();
    let out = tmp.path().join("run");
    let o = run(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let fin = grainwave_io::state::read(&out.join("state_final.csv"), 2).unwrap();
    assert_eq!(fin.len(), n);
    for (k, &(id, x, y)) in want.iter().enumerate() {
        assert_eq!(
            (fin.id[k], fin.pos[0][k], fin.pos[1][k]),
            (id, x, y),
            "row {k} of state_final.csv"
        );
    }
}

/// Runs the 2-D drop example with one contact key set into `dir/<value>`, checks that the
/// resolved scenario keeps the key, and returns the summary.
fn drop_with_contact(dir: &Path, key: &str, value: &str) -> Value {
    let out = dir.join(value);
    let ex = example("drop_on_disks.toml");
    let set = format!("contact.{key}={value}");
    let o = run(&[
        "run",
        ex.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
        "--set",
        &set,
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let resolved = std::fs::read_to_string(out.join("scenario.resolved.toml")).unwrap();
    assert!(resolved.contains(&format!("{key} = \"{value}\"")), "{resolved}");
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// `contact.velocity_arm = "radius"` (LAMMPS's lever arm) changes a frictional run, a little,
/// and is kept in the resolved scenario.
#[test]
fn the_velocity_arm_reaches_the_engine() {
    let tmp = tempfile::tempdir().unwrap();
    let final_j = |arm: &str| {
        let s = drop_with_contact(tmp.path(), "velocity_arm", arm);
        s["energy"]["final_j"].as_f64().unwrap()
    };
    let (a, b) = (final_j("contact_point"), final_j("radius"));
    assert_ne!(a, b, "the lever arm changed nothing");
    assert!(
        (a - b).abs() < 1e-6 * a.abs(),
        "{a} vs {b}: the arms differ by δ/2 only"
    );
}

/// `contact.damping_rule` reaches the engine: LAMMPS's α(e) damps less than the calibrated
/// one (it rebounds faster than e), so the damped drop keeps more energy; the resolved
/// scenario names the rule. A chain refuses it by name.
#[test]
fn the_damping_rule_reaches_the_engine() {
    let tmp = tempfile::tempdir().unwrap();
    let final_j = |rule: &str| {
        let s = drop_with_contact(tmp.path(), "damping_rule", rule);
        (
            s["energy"]["final_j"].as_f64().unwrap(),
            s["energy"]["dissipated_j"].as_f64().unwrap(),
        )
    };
    let ((ea, da), (eb, db)) = (final_j("calibrated"), final_j("lammps_tsuji"));
    assert!(da > 0.0 && db > 0.0, "{da} {db}");
    assert!(db < da, "LAMMPS's α(0.9) dissipates less: {db} vs {da} J");
    assert_ne!(ea, eb);

    let chain = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/thesis/hertz_chain.toml");
    let out = tmp.path().join("chain");
    let o = run(&[
        "run",
        chain.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "contact.restitution=0.9",
        "--set",
        "contact.damping_rule=lammps_tsuji",
    ]);
    assert!(!o.status.success());
    assert!(text(&o).contains("contact.damping_rule"), "{}", text(&o));
    assert!(!out.exists());
}

#[test]
fn threads_flag_sizes_the_run_and_the_summary_says_how_many_ran() {
    let d = tempfile::tempdir().unwrap();
    for n in ["1", "2"] {
        let out = d.path().join(format!("t{n}"));
        let o = run(&[
            "run",
            example("drop_on_disks.toml").to_str().unwrap(),
            "--threads",
            n,
            "--set",
            "output.vtk=false",
            "--set",
            "output.plots=false",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", text(&o));
        assert!(text(&o).contains(&format!("on {n} thread")), "{}", text(&o));
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        assert_eq!(s["threads"].as_u64(), Some(n.parse().unwrap()));
    }
    let o = run(&[
        "run",
        example("drop_on_disks.toml").to_str().unwrap(),
        "--threads",
        "0",
    ]);
    assert!(
        !o.status.success() && text(&o).contains("--threads"),
        "{}",
        text(&o)
    );
}

/// energy.csv's `rotational_j` is ½ Σ I ω² of the state: checked at the end of a frictional 2-D
/// drop against the final state file (ω_z and r of each disk, I = ½ m r² with m = ρ π r² L
/// for the example's disks of length L).
#[test]
fn energy_csv_rotational_column_is_the_states_half_i_omega_squared() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("drop");
    let o = run(&[
        "run",
        example("drop_on_disks.toml").to_str().unwrap(),
        "--set",
        "output.vtk=false",
        "--set",
        "output.plots=false",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let energy = std::fs::read_to_string(out.join("energy.csv")).unwrap();
    let header: Vec<&str> = energy.lines().next().unwrap().split(',').collect();
    let (ik, ir) = (
        header.iter().position(|h| *h == "kinetic_j").unwrap(),
        header.iter().position(|h| *h == "rotational_j").unwrap(),
    );
    let rows: Vec<Vec<f64>> = energy
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap_or(0.0)).collect())
        .collect();
    assert!(rows.iter().all(|r| r[ir] >= 0.0 && r[ir] <= r[ik]));
    assert!(rows.iter().any(|r| r[ir] > 0.0), "friction turns no disk");
    // ½ Σ I ω² from the final state (density 1050 kg/m³, disk length 6 mm in the example)
    let state = std::fs::read_to_string(out.join("state_final.csv")).unwrap();
    let mut lines = state.lines().filter(|l| !l.starts_with('#'));
    let cols: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (c_r, c_wz) = (
        cols.iter().position(|h| *h == "r").unwrap(),
        cols.iter().position(|h| *h == "wz").unwrap(),
    );
    let e_rot: f64 = lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            let (r, w): (f64, f64) = (v[c_r].parse().unwrap(), v[c_wz].parse().unwrap());
            let m = 1050.0 * std::f64::consts::PI * r * r * 6e-3;
            0.5 * (0.5 * m * r * r) * w * w
        })
        .sum();
    let last = rows.last().unwrap()[ir];
    assert!(
        (last - e_rot).abs() <= 1e-9 * e_rot.max(1e-300),
        "energy.csv {last} vs state {e_rot}"
    );
}
