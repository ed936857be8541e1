//! `grainwave bench packing` end to end: a tiny generated packing (fast), the shared benchmark
//! state against LAMMPS's kinetic energy with bounds on the work per step (a regression guard
//! that is not a timing test), and bad input.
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

fn json(o: &Output) -> Value {
    assert!(o.status.success(), "{}", text(o));
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}: {}", text(o)))
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` missing or not a number in {v}"))
}

/// A compressed fcc packing of `cells`³ cells of 3 mm glass spheres in the benchmark's format:
/// every nearest-neighbour pair overlaps (12 contacts each), velocities of a few cm/s.
fn tiny_packing(dir: &Path, cells: usize) -> PathBuf {
    let d = 3e-3;
    let a = 2f64.sqrt() * d * (1.0 - 2e-4);
    let l = cells as f64 * a;
    let mut s = 99u64;
    let mut rnd = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let mut out = format!("# box {l:.17e} periodic, rho 2500\nx,y,z,r,vx,vy,vz\n");
    for i in 0..cells {
        for j in 0..cells {
            for k in 0..cells {
                for off in [[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]] {
                    let x = [i as f64 + off[0], j as f64 + off[1], k as f64 + off[2]]
                        .map(|c| (c * a + 1e-5 * d * rnd()).rem_euclid(l));
                    let r = 0.5 * d * (1.0 + 1e-5 * rnd());
                    let v = [0.05 * rnd(), 0.05 * rnd(), 0.05 * rnd()];
                    out += &format!(
                        "{:.17e},{:.17e},{:.17e},{r:.17e},{:.17e},{:.17e},{:.17e}\n",
                        x[0], x[1], x[2], v[0], v[1], v[2]
                    );
                }
            }
        }
    }
    let p = dir.join("tiny.csv");
    std::fs::write(&p, out).unwrap();
    p
}

#[test]
fn tiny_packing_reports_throughput_and_conserves_energy() {
    let dir = tempfile::tempdir().unwrap();
    let f = tiny_packing(dir.path(), 4);
    let f = f.to_str().unwrap();
    let n = 4 * 4 * 4 * 4;
    let one = json(&run(&["bench", "packing", f, "--steps", "200", "--json"]));
    assert_eq!(num(&one, "particles") as usize, n);
    assert_eq!(num(&one, "threads") as usize, 1);
    assert_eq!(num(&one, "steps") as usize, 200);
    // fcc: 12 partners each, every pair evaluated once per step (half list)
    assert_eq!(num(&one, "pair_evaluations_per_step") as usize, 6 * n);
    assert_eq!(num(&one, "contacts") as usize, 6 * n);
    assert_eq!(num(&one, "neighbor_rebuilds"), 0.0);
    assert!(num(&one, "particle_steps_per_second") > 0.0);
    let (ke0, ke) = (
        num(&one, "kinetic_energy_initial_j"),
        num(&one, "kinetic_energy_j"),
    );
    assert!(ke0 > 0.0 && ke > 0.0 && ke.is_finite());
    assert!(
        num(&one, "relative_energy_error") < 1e-6,
        "energy error {}",
        one["relative_energy_error"]
    );
    assert!((num(&one, "density_kg_m3") - 2500.0).abs() < 1e-12);
    assert_eq!(one["periodic"], Value::Bool(true));

    // two threads: the same physics
    let two = json(&run(&[
        "bench",
        "packing",
        f,
        "--steps",
        "200",
        "--threads",
        "2",
        "--json",
    ]));
    assert_eq!(num(&two, "threads") as usize, 2);
    let ke2 = num(&two, "kinetic_energy_j");
    assert!((ke2 - ke).abs() <= 1e-12 * ke, "{ke2} vs {ke}");

    // a small skin makes the lists rebuild; energy still conserved
    let fast = json(&run(&[
        "bench", "packing", f, "--steps", "400", "--skin", "2e-8", "--json",
    ]));
    assert!(num(&fast, "neighbor_rebuilds") >= 1.0, "{fast}");
    assert!(num(&fast, "relative_energy_error") < 1e-6);

    // the human-readable report
    let o = run(&["bench", "packing", f, "--steps", "20"]);
    assert!(o.status.success(), "{}", text(&o));
    let t = text(&o);
    for want in [
        "particle-steps/s",
        "neighbour rebuilds",
        "kinetic energy",
        "relative energy error",
    ] {
        assert!(t.contains(want), "`{want}` missing from:\n{t}");
    }
}

#[test]
fn bad_input_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nope.csv");
    let o = run(&["bench", "packing", missing.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(text(&o).contains("nope.csv"), "{}", text(&o));

    let bad = dir.path().join("bad.csv");
    std::fs::write(
        &bad,
        "# box 0.01 periodic\nx,y,z,r,vx,vy,vz\n0.001,0.001,0.001,0.001,0,0,0\n0.005,0.005,oops,0.001,0,0,0\n",
    )
    .unwrap();
    let o = run(&["bench", "packing", bad.to_str().unwrap()]);
    assert!(!o.status.success());
    let t = text(&o);
    assert!(t.contains("bad.csv") && t.contains("line 4"), "{t}");

    let f = tiny_packing(dir.path(), 3);
    let f = f.to_str().unwrap();
    for (flag, v) in [
        ("--threads", "0"),
        ("--steps", "0"),
        ("--dt", "-1"),
        ("--skin", "nan"),
    ] {
        let o = run(&["bench", "packing", f, &format!("{flag}={v}")]);
        assert!(!o.status.success(), "{flag} {v} accepted");
        assert!(text(&o).contains(flag), "{flag}: {}", text(&o));
    }
}

/// The shared benchmark state (108,000 spheres): after 500 steps the translational kinetic
/// energy is LAMMPS's 0.0052855345 J to its printed digits, and the work per step stays what
/// the packing implies (12 contacts per sphere, one evaluation per pair, no rebuild).
#[test]
fn shared_packing_matches_lammps() {
    let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/bench/packing/packing.csv");
    if !f.exists() {
        eprintln!("skipped: {} not found", f.display());
        return;
    }
    for threads in ["1", "2"] {
        let v = json(&run(&[
            "bench",
            "packing",
            f.to_str().unwrap(),
            "--steps",
            "500",
            "--threads",
            threads,
            "--json",
        ]));
        let n = num(&v, "particles") as usize;
        assert_eq!(n, 108_000);
        let ke = num(&v, "kinetic_energy_j");
        assert_eq!(format!("{ke:.7e}"), "5.2855345e-3", "kinetic energy {ke:e} J");
        assert_eq!(
            format!("{:.7e}", num(&v, "kinetic_energy_initial_j")),
            "5.7034045e-4"
        );
        // the regression guard: pair evaluations and rebuilds
        let pairs = num(&v, "pair_evaluations_per_step") as usize;
        assert!(
            (6 * n..=6 * n + n / 100).contains(&pairs),
            "{pairs} pair evaluations per step for {n} spheres (12 contacts each: {})",
            6 * n
        );
        assert!(num(&v, "contacts") as usize >= 6 * n - n / 100);
        assert_eq!(
            num(&v, "neighbor_rebuilds"),
            0.0,
            "the grains move far less than half the skin"
        );
        assert!(num(&v, "relative_energy_error") < 1e-6);
        // every step but the last joins its second Verlet half with the next first half
        assert_eq!(num(&v, "joined_steps"), 499.0, "{threads} threads");
        // memory: the release build peaks at about 350 bytes per particle (the target:
        // 400); VmHWM also counts this test build's larger binary, so the guard leaves room
        // for that and catches a real regression (an extra array per pair or particle); the
        // engine's own arrays (268 bytes per particle: no stiffness per pair, it comes from
        // the radii) are counted exactly
        if let Some(b) = v["peak_rss_bytes_per_particle"].as_f64() {
            assert!(b <= 420.0, "{threads} threads: peak RSS {b} bytes per particle");
        }
        let engine = num(&v, "engine_bytes") / n as f64;
        assert!(
            engine <= 300.0,
            "{threads} threads: the engine holds {engine} bytes per particle"
        );
    }
}
