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

/// Mindlin friction, restitution damping and rolling resistance on the tiny packing: the
/// grains spin up (rotational energy appears only with friction), the dashpots dissipate,
/// and kinetic (translational and rotational) + elastic energy + the dissipated energy stays
/// the initial energy; two threads give the same numbers.
#[test]
fn frictional_and_damped_packings_balance_energy() {
    let dir = tempfile::tempdir().unwrap();
    let f = tiny_packing(dir.path(), 3);
    let f = f.to_str().unwrap();
    let bench = |extra: &[&str]| {
        let mut args = vec!["bench", "packing", f, "--steps", "300", "--json"];
        args.extend_from_slice(extra);
        json(&run(&args))
    };
    let plain = bench(&[]);
    assert_eq!(num(&plain, "rotational_energy_j"), 0.0);
    assert_eq!(num(&plain, "dissipated_energy_j"), 0.0);
    assert_eq!(num(&plain, "friction"), 0.0);

    let fr = bench(&["--friction", "0.5"]);
    assert_eq!(num(&fr, "friction"), 0.5);
    let rot = num(&fr, "rotational_energy_j");
    assert!(
        rot > 1e-6 * num(&fr, "kinetic_energy_j"),
        "no spin with friction: {fr}"
    );
    assert!(num(&fr, "relative_energy_error") < 1e-6, "{fr}");
    // the tangential forces change the translational motion
    assert_ne!(num(&fr, "kinetic_energy_j"), num(&plain, "kinetic_energy_j"));

    let damped = bench(&[
        "--friction",
        "0.5",
        "--restitution",
        "0.8",
        "--tangential-damping",
        "1",
    ]);
    let d = num(&damped, "dissipated_energy_j");
    assert!(d > 0.0, "{damped}");
    assert!(num(&damped, "relative_energy_error") < 1e-6, "{damped}");
    let e =
        |v: &Value| num(v, "kinetic_energy_j") + num(v, "rotational_energy_j") + num(v, "elastic_energy_j");
    assert!(
        e(&damped) < e(&fr),
        "damping removes energy: {} vs {}",
        e(&damped),
        e(&fr)
    );

    let rolling = bench(&["--friction", "0.5", "--rolling", "0.1"]);
    assert_eq!(num(&rolling, "rolling_friction"), 0.1);
    assert!(num(&rolling, "relative_energy_error") < 1e-6, "{rolling}");

    let two = bench(&["--friction", "0.5", "--restitution", "0.8", "--threads", "2"]);
    let one = bench(&["--friction", "0.5", "--restitution", "0.8"]);
    for key in ["kinetic_energy_j", "rotational_energy_j", "dissipated_energy_j"] {
        let (a, b) = (num(&one, key), num(&two, key));
        assert!(
            (a - b).abs() <= 1e-12 * a.abs(),
            "{key}: {a} vs {b} on two threads"
        );
    }

    // the vector lanes and the pair-by-pair loop: the same numbers to the last bit, and the
    // work count says which ran
    let lanes = bench(&[
        "--friction",
        "0.5",
        "--restitution",
        "0.8",
        "--tangential-damping",
        "0.5",
    ]);
    let pairs = bench(&[
        "--friction",
        "0.5",
        "--restitution",
        "0.8",
        "--tangential-damping",
        "0.5",
        "--pair-by-pair",
    ]);
    assert!(num(&lanes, "frictional_lane_contacts") > 0.0, "{lanes}");
    assert_eq!(num(&pairs, "frictional_lane_contacts"), 0.0, "{pairs}");
    for key in [
        "kinetic_energy_j",
        "rotational_energy_j",
        "elastic_energy_j",
        "dissipated_energy_j",
    ] {
        let (a, b) = (num(&lanes, key), num(&pairs, key));
        assert_eq!(a.to_bits(), b.to_bits(), "{key}: {a} on lanes, {b} pair by pair");
    }

    // the human-readable report names the contact and the loop
    let o = run(&["bench", "packing", f, "--steps", "10", "--friction", "0.3"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("Mindlin μ = 0.3"), "{}", text(&o));
    assert!(text(&o).contains("rotational"), "{}", text(&o));
    assert!(text(&o).contains("vector lanes"), "{}", text(&o));

    for (args, want) in [
        (&["--tangential-damping", "0.5"][..], "--friction"),
        (&["--rolling", "0.1"][..], "--friction"),
        (&["--restitution", "0"][..], "--restitution"),
        (&["--restitution", "1.5"][..], "--restitution"),
        (&["--friction", "-1"][..], "--friction"),
        (&["--velocity-arm", "centre"][..], "contact_point"),
        (&["--damping-rule", "lammps"][..], "lammps_tsuji"),
        (&["--damping-rule", "lammps_tsuji"][..], "--restitution"),
        (&["--pair-by-pair"][..], "--friction"),
    ] {
        let mut a = vec!["bench", "packing", f, "--steps", "10"];
        a.extend_from_slice(args);
        let o = run(&a);
        assert!(!o.status.success(), "{args:?} accepted");
        assert!(text(&o).contains(want), "{args:?}: {}", text(&o));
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

/// The shared state with Mindlin friction (μ = 0.5, elastic) against LAMMPS 29 Sep 2021 Update 2
/// (Debian's `lammps` 20220106), `bench/in.friction` (`pair granular hertz/material 63e9 0.0 0.23
/// tangential mindlin_rescale/force NULL 0.0 0.5`), run from `../shared/bench/packing` as
/// `OMP_NUM_THREADS=1 lmp -in bench/in.friction -var nsteps 200 -log none`: after 200 steps
/// `ke` = 0.00340717778155033 J and `c_erot` (compute erotate/sphere) = 4.17729897799172e-05
/// J. With LAMMPS's lever arm (`--velocity-arm radius`) both agree to 1e-6 relative (the
/// issue's bar; measured: 1.3e-10 and 2.7e-12); with grainwave's default arm (R − δ/2, the
/// torque's) the rotational energy differs by about 1e-4, which shows the option is what
/// makes the decks the same.
#[test]
fn shared_frictional_packing_matches_lammps() {
    let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/bench/packing/packing.csv");
    if !f.exists() {
        eprintln!("skipped: {} not found", f.display());
        return;
    }
    const LAMMPS_KE_J: f64 = 0.00340717778155033;
    const LAMMPS_EROT_J: f64 = 4.17729897799172e-05;
    let bench = |arm: &str| {
        json(&run(&[
            "bench",
            "packing",
            f.to_str().unwrap(),
            "--steps",
            "200",
            "--friction",
            "0.5",
            "--velocity-arm",
            arm,
            "--json",
        ]))
    };
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    let v = bench("radius");
    assert_eq!(v["velocity_arm"], "radius");
    let (ke, rot) = (num(&v, "kinetic_energy_j"), num(&v, "rotational_energy_j"));
    assert!(
        rel(ke, LAMMPS_KE_J) < 1e-6,
        "translational {ke:e} J vs LAMMPS {LAMMPS_KE_J:e} J"
    );
    assert!(
        rel(rot, LAMMPS_EROT_J) < 1e-6,
        "rotational {rot:e} J vs LAMMPS {LAMMPS_EROT_J:e} J"
    );
    assert!(num(&v, "relative_energy_error") < 1e-6, "{v}");

    let d = bench("contact_point");
    let (ke, rot) = (num(&d, "kinetic_energy_j"), num(&d, "rotational_energy_j"));
    assert!(
        rel(ke, LAMMPS_KE_J) < 2e-6,
        "translational {ke:e} J vs LAMMPS {LAMMPS_KE_J:e} J"
    );
    let r = rel(rot, LAMMPS_EROT_J);
    assert!(
        (1e-5..1e-3).contains(&r),
        "rotational {rot:e} J, {r:e} from LAMMPS's"
    );
    assert!(num(&d, "relative_energy_error") < 1e-6, "{d}");
}

/// The damped frictional deck (μ = 0.5, e = 0.8, tangential dashpot 0.5 of the normal one)
/// against LAMMPS 2021 `bench/in.friction -var dmodel tsuji -var ecoef 0.8 -var xgt 0.5`
/// (`damping tsuji limit_damping`), 200 steps: with `--damping-rule lammps_tsuji
/// --velocity-arm radius` both energies agree to 1e-6 (measured 1.6e-9 and 4e-9); the
/// calibrated rule (grainwave's default) damps more, by several per cent.
#[test]
fn shared_damped_frictional_packing_matches_lammps() {
    let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/bench/packing/packing.csv");
    assert!(f.exists(), "{} not found", f.display());
    const LAMMPS_KE_J: f64 = 0.00272973074994157;
    const LAMMPS_EROT_J: f64 = 4.296925871273e-05;
    let bench = |rule: &str| {
        json(&run(&[
            "bench",
            "packing",
            f.to_str().unwrap(),
            "--steps",
            "200",
            "--friction",
            "0.5",
            "--restitution",
            "0.8",
            "--tangential-damping",
            "0.5",
            "--velocity-arm",
            "radius",
            "--damping-rule",
            rule,
            "--json",
        ]))
    };
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    let v = bench("lammps_tsuji");
    assert_eq!(v["damping_rule"], "lammps_tsuji");
    let (ke, rot) = (num(&v, "kinetic_energy_j"), num(&v, "rotational_energy_j"));
    assert!(
        rel(ke, LAMMPS_KE_J) < 1e-6,
        "translational {ke:e} J vs LAMMPS {LAMMPS_KE_J:e} J"
    );
    assert!(
        rel(rot, LAMMPS_EROT_J) < 1e-6,
        "rotational {rot:e} J vs LAMMPS {LAMMPS_EROT_J:e} J"
    );
    assert!(num(&v, "relative_energy_error") < 1e-6, "{v}");
    assert!(num(&v, "dissipated_energy_j") > 0.0, "{v}");

    let c = bench("calibrated");
    let ke_c = num(&c, "kinetic_energy_j");
    assert!(
        ke_c < LAMMPS_KE_J * 0.95,
        "calibrated {ke_c:e} J vs LAMMPS {LAMMPS_KE_J:e} J"
    );
    assert!(num(&c, "relative_energy_error") < 1e-6, "{c}");
}
