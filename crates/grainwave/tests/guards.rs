//! Runs against closed forms and their guards: the wall force peak over every step (a Hertz
//! impact), the energy columns, initial overlaps named before the run (packings and chains),
//! and steps that would let a particle pass through its neighbours.
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainwave"))
        .args(args)
        .output()
        .expect("grainwave runs")
}

/// Everything printed, with miette's line wrapping and frame undone (one space between words).
fn text(o: &Output) -> String {
    let t = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    t.replace('│', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(p)
}

const R: f64 = 5e-3;

/// A steel ball of radius 5 mm above a rigid floor, moving down at `v` m/s (and `particles`
/// lines more, if any).
fn ball_on_floor(dir: &Path, v: f64, duration: f64, extra: &str) -> PathBuf {
    let f = dir.join("ball.toml");
    std::fs::write(
        &f,
        format!(
            r#"
[simulation]
dimension = 3
duration = {duration:e}

[materials.steel]
young_modulus = 2e11
poisson_ratio = 0.3
density = 7800.0

[[species]]
name = "ball"
material = "steel"
radius = {R:e}

[box]
size = [0.02, 0.02, 0.2]

[[walls]]
name = "floor"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, -1.0]

[contact]
model = "hertz"
restitution = 1.0

[[particles.list]]
position = [0.01, 0.01, 0.00501]
velocity = [0.0, 0.0, {v:e}]
{extra}
[output]
frames = 4
vtk = false
plots = false
"#,
            v = -v
        ),
    )
    .unwrap();
    f
}

/// Issue 18, item 3: the wall force maximum of a long run with four output frames is the
/// Hertz peak, F_max = (4/3)E*√R δ_max^{3/2}, δ_max = (15 m v²/(16 E*√R))^{2/5},
/// E* = E/(1 − ν²) on a rigid flat (physics.md §2), not the largest of the frames.
#[test]
fn a_ball_on_a_wall_reports_the_hertz_peak_force_in_a_long_run() {
    let tmp = tempfile::tempdir().unwrap();
    let v = 1.0;
    let f = ball_on_floor(tmp.path(), v, 0.05, "");
    let out = tmp.path().join("out");
    let o = run(&["run", f.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let s = summary(&out);
    let m = 7800.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let e_star = 2e11 / (1.0 - 0.3f64.powi(2));
    let delta = (15.0 * m * v * v / (16.0 * e_star * R.sqrt())).powf(0.4);
    let f_max = 4.0 / 3.0 * e_star * R.sqrt() * delta.powf(1.5);
    assert!((f_max - 564.1).abs() < 0.1, "closed form {f_max}");
    let floor = &s["walls"][0];
    let got = floor["max_normal_force_n"].as_f64().unwrap();
    println!("max_normal_force_n {got} N, Hertz {f_max} N");
    assert!(
        (got / f_max - 1.0).abs() < 1e-3,
        "max_normal_force_n {got} N, the Hertz peak {f_max} N"
    );
    // the largest overlap over the run is the Hertz δ_max (the end has none)
    let peak = s["peak_overlap_ratio"].as_f64().unwrap() * R;
    assert!(
        (peak / delta - 1.0).abs() < 1e-3,
        "peak overlap {peak} m, Hertz {delta} m"
    );
    assert_eq!(
        s["max_overlap_ratio"].as_f64().unwrap(),
        0.0,
        "no contact at the end"
    );
}

/// Issue 18, item 8: energy.csv has every term of its total.
#[test]
fn energy_csv_shows_the_gravity_and_free_wall_terms_of_its_total() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("drop");
    let o = run(&[
        "run",
        repo("examples/packings/drop_on_disks.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "output.vtk=false",
        "--set",
        "output.plots=false",
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let csv = std::fs::read_to_string(out.join("energy.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "time_s",
            "kinetic_j",
            "elastic_j",
            "gravity_j",
            "wall_j",
            "total_j",
            "work_in_j",
            "dissipated_j",
            "rotational_j"
        ]
    );
    let mut rows = 0;
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        let sum = v[1] + v[2] + v[3] + v[4];
        assert!(
            (sum - v[5]).abs() <= 1e-12 * v[5].abs().max(1e-12),
            "kinetic + elastic + gravity + wall = {sum} J, total {} J",
            v[5]
        );
        // the free plate's terms are not zero: they were the hidden part of the total
        assert!(v[4] != 0.0 && v[3] != 0.0, "{l}");
        rows += 1;
    }
    assert!(rows > 10);
}

fn two_spheres(dir: &Path, second: [f64; 3]) -> PathBuf {
    ball_on_floor(
        dir,
        0.0,
        1e-4,
        &format!("\n[[particles.list]]\nposition = {second:?}\n"),
    )
}

/// Issue 18, messages: two particles at one place, or a 5 mm overlap, are named before the
/// run starts (not "went unstable at step 1").
#[test]
fn an_initial_overlap_is_named_with_its_pair_before_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    for (second, ratio) in [([0.01, 0.01, 0.00501], "2.000"), ([0.01, 0.01, 0.01001], "1.000")] {
        let f = two_spheres(tmp.path(), second);
        let out = tmp.path().join("out");
        let o = run(&["run", f.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
        let t = text(&o);
        assert!(!o.status.success(), "{t}");
        assert!(t.contains("particle 0 and particle 1 overlap by"), "{t}");
        assert!(t.contains(&format!("{ratio} of the smaller radius")), "{t}");
        assert!(!t.contains("unstable"), "{t}");
        assert!(!out.exists(), "nothing is written before the run");
    }
    // a chain's overlapping beads (R = 3 mm, 2 mm overlap)
    let o = run(&[
        "run",
        repo("examples/thesis/hertz_chain.toml").to_str().unwrap(),
        "--set",
        "chain.gap=-2e-3",
        "-q",
        "--out",
        tmp.path().join("chain").to_str().unwrap(),
    ]);
    let t = text(&o);
    assert!(!o.status.success(), "{t}");
    assert!(
        t.contains("beads 0 and 1: an initial overlap of 2.0000e-3 m is 0.667 of the smaller radius"),
        "{t}"
    );
    // a ball pushed 3 mm into the floor names the wall
    let f = ball_on_floor(tmp.path(), 0.0, 1e-4, "");
    let body = std::fs::read_to_string(&f).unwrap().replace("0.00501]", "0.002]");
    std::fs::write(&f, body).unwrap();
    let o = run(&[
        "run",
        f.to_str().unwrap(),
        "-q",
        "--out",
        tmp.path().join("w").to_str().unwrap(),
    ]);
    assert!(
        text(&o).contains("particle 0 and wall `floor` overlap by 3.0000e-3 m"),
        "{}",
        text(&o)
    );
}

/// The threshold leaves real jammed packings alone: the prepared packings of
/// examples/prepare (jammed disks, a hexagonal and an fcc crystal under pressure) and the
/// shared benchmark packing (108,000 glass spheres) run.
#[test]
fn jammed_packings_pass_the_initial_overlap_check() {
    let tmp = tempfile::tempdir().unwrap();
    let shared = repo("../shared/bench/packing/packing.csv");
    let mut scenarios: Vec<PathBuf> = ["jammed_disks", "hexagonal", "fcc"]
        .iter()
        .map(|n| repo(&format!("examples/prepare/{n}.toml")))
        .collect();
    if shared.exists() {
        let f = tmp.path().join("shared.toml");
        std::fs::write(
            &f,
            format!(
                "[simulation]\ndimension = 3\n\n[material]\nyoung_modulus = 63e9\npoisson_ratio = 0.23\n\
                 density = 2500.0\n\n[[species]]\nname = \"s\"\n\n[particles]\nfile = \"{}\"\n",
                shared.display()
            ),
        )
        .unwrap();
        scenarios.push(f);
    } else {
        eprintln!("skipped the shared packing: {} not found", shared.display());
    }
    for (k, f) in scenarios.iter().enumerate() {
        let out = tmp.path().join(format!("out{k}"));
        let o = run(&[
            "run",
            f.to_str().unwrap(),
            "--set",
            "simulation.duration=1e-7",
            "--set",
            "output.vtk=false",
            "--set",
            "output.plots=false",
            "--out",
            out.to_str().unwrap(),
            "-q",
        ]);
        assert!(o.status.success(), "{}: {}", f.display(), text(&o));
        let ratio = summary(&out)["max_overlap_ratio"].as_f64().unwrap();
        println!("{}: largest overlap / smallest radius {ratio:.3e}", f.display());
        assert!(ratio > 0.0 && ratio < 0.05, "{ratio}");
    }
}

/// Issue 18, item 6: a step that moves a particle more than a tenth of its radius stops the
/// run; the automatic step keeps a fast body to a hundredth of a radius per step.
#[test]
fn a_particle_may_not_pass_through_its_neighbours_in_one_step() {
    let tmp = tempfile::tempdir().unwrap();
    // a given step far too long for the speed
    let f = ball_on_floor(tmp.path(), 1e4, 1e-6, "");
    let body = std::fs::read_to_string(&f)
        .unwrap()
        .replace("dimension = 3", "dimension = 3\ntimestep = 1e-7");
    std::fs::write(&f, body).unwrap();
    let o = run(&[
        "run",
        f.to_str().unwrap(),
        "-q",
        "--force",
        "--out",
        tmp.path().join("a").to_str().unwrap(),
    ]);
    let t = text(&o);
    assert!(!o.status.success(), "{t}");
    assert!(t.contains("particle 0 moved 1.000e-3 m in step 1"), "{t}");
    assert!(t.contains("0.200 of its radius"), "{t}");
    // the automatic step shrinks instead, to 0.01 R / v (at 1 km/s below t_c/50 = 1.3e-7 s;
    // the Hertz overlap is still below the radius)
    let f = ball_on_floor(tmp.path(), 1e3, 2e-5, "");
    let out = tmp.path().join("b");
    let o = run(&["run", f.to_str().unwrap(), "-q", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let s = summary(&out);
    let dt = s["timestep_s"].as_f64().unwrap();
    assert!((dt / (0.01 * R / 1e3) - 1.0).abs() < 1e-12, "step {dt} s");
    assert!(
        s["walls"][0]["max_normal_force_n"].as_f64().unwrap() > 0.0,
        "it bounced"
    );
    // a chain struck at 1e10 m/s (bead 0 moved 1,650 m in one step and the run said "ok")
    let chain = repo("examples/thesis/hertz_chain.toml");
    let o = run(&[
        "run",
        chain.to_str().unwrap(),
        "--set",
        "striker.velocity=1e10",
        "--set",
        "simulation.timestep=1e-6",
        "--force",
        "-q",
        "--out",
        tmp.path().join("c").to_str().unwrap(),
    ]);
    let t = text(&o);
    assert!(!o.status.success(), "{t}");
    assert!(t.contains("particle 0 moved") && t.contains("in step 1"), "{t}");
    // with the automatic step it is refused before the run (the step it would need)
    let o = run(&[
        "run",
        chain.to_str().unwrap(),
        "--set",
        "striker.velocity=1e10",
        "-q",
        "--out",
        tmp.path().join("d").to_str().unwrap(),
    ]);
    assert!(!o.status.success(), "{}", text(&o));
    let t = text(&o);
    assert!(
        t.contains("2.000e13 steps") && t.contains("lower striker.velocity"),
        "{t}"
    );
    assert!(!t.contains("enlarge the step"), "{t}");
}
