//! A piston-driven front in a jammed packing against the Rankine–Hugoniot shock of the
//! packing's own measured stress–strain curve, through the CLI: `grainwave prepare` with a
//! `strain_curve` step writes `stress_strain.csv` beside the state, `grainwave run` with
//! walls on the recorded box's faces and `[front] stress_strain = "auto"` puts the theory
//! beside the measured speed; bad curves and faces fail with the key and the file.
use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

fn grainwave(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainwave"))
        .args(args)
        .output()
        .expect("grainwave runs")
}

fn text(o: &Output) -> String {
    let s = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    // miette wraps long messages: compare words
    s.replace('│', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

fn json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

const PREPARE: &str = r#"
[simulation]
dimension = 2
seed = 1

[materials.glass]
young_modulus = 63e9
poisson_ratio = 0.23
density = 2500.0

[[species]]
name = "bead"
shape = "sphere"
material = "glass"
radius = 1.25e-3

[box]
size = [0.09, 0.024]
periodic = [false, true]
walls = true

[prepare.mixture]
packing_fraction = 0.5
[[prepare.mixture.components]]
radius_min = 1.0e-3
radius_max = 2.0e-3

[[prepare.steps]]
kind = "compress"
reduced_pressure = 1e-4

[[prepare.steps]]
kind = "strain_curve"
deformation = "x"
strains = [1e-6, 1e-5, 1e-4, 1e-3, 3e-3, 1e-2]
"#;

fn run_scenario(velocity: f64, curve: &str) -> String {
    format!(
        r#"
[simulation]
dimension = 2
duration = 1.4e-4

[materials.glass]
young_modulus = 63e9
poisson_ratio = 0.23
density = 2500.0

[[species]]
name = "bead"
shape = "sphere"
material = "glass"
radius = 1.25e-3

[particles]
file = "jammed.npz"

[[walls]]
name = "piston"
face = "x_lo"
kind = "velocity"
velocity = [{velocity}, 0.0]

[[walls]]
name = "back"
face = "x_hi"

[contact]
model = "hertz"
restitution = 0.5

[front]
wall = "piston"
quantity = "speed"
method = "arrival"
threshold = 0.5
window = [0.01, 0.07]
stress_strain = "{curve}"

[output]
vtk = false
"#
    )
}

#[test]
fn piston_front_matches_rankine_hugoniot_of_the_measured_curve() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("prep.toml"), PREPARE).unwrap();
    let state = d.join("jammed.npz");
    let o = grainwave(&[
        "prepare",
        d.join("prep.toml").to_str().unwrap(),
        "--out",
        state.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let prep = json(&d.join("jammed/summary.json"));
    assert_eq!(prep["stress_strain"][0], "stress_strain.csv");
    let curve = std::fs::read_to_string(d.join("jammed/stress_strain.csv")).unwrap();
    assert!(curve.starts_with("# grainwave stress-strain curve: axis=x density_kg_m3="));
    assert_eq!(curve.lines().count(), 2 + 7, "{curve}");
    // the state is left as compressed: the step after the curve reports the same pressure
    let steps = prep["steps"].as_array().unwrap();
    let p0 = steps[0]["pressure_pa"].as_f64().unwrap();
    assert!((steps[1]["pressure_pa"].as_f64().unwrap() / p0 - 1.0).abs() < 1e-12);
    // the piston wall sits on the recorded box's face: before it moves, the packing is in
    // equilibrium, and slow pistons (linear regime) and fast ones (stiffening) both agree
    // with the Rankine–Hugoniot speed to a few per cent
    let mut speeds = Vec::new();
    for (k, up) in [0.05, 5.0].iter().enumerate() {
        let sc = d.join(format!("run{k}.toml"));
        std::fs::write(&sc, run_scenario(*up, "auto")).unwrap();
        let out = d.join(format!("out{k}"));
        let o = grainwave(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
        assert!(o.status.success(), "{}", text(&o));
        let w = &json(&out.join("summary.json"))["wave"];
        assert_eq!(w["theory"], "rankine_hugoniot", "{w}");
        assert!((w["piston_speed_m_per_s"].as_f64().unwrap() / up - 1.0).abs() < 1e-12);
        let (v, th) = (
            w["speed_m_per_s"].as_f64().unwrap(),
            w["theory_speed_m_per_s"].as_f64().unwrap(),
        );
        let rel = w["relative_difference"].as_f64().unwrap();
        assert!((v / th - 1.0 - rel).abs() < 1e-12);
        assert!(
            rel.abs() < 0.08,
            "u_p = {up}: measured {v} m/s, Rankine–Hugoniot {th} m/s"
        );
        speeds.push((v, th));
    }
    // the faster shock is faster, in the simulation and in the theory
    assert!(
        speeds[1].0 > speeds[0].0 && speeds[1].1 > speeds[0].1,
        "{speeds:?}"
    );

    // a piston beyond the measured strains: the theory says why it has no speed
    let sc = d.join("fast.toml");
    std::fs::write(
        &sc,
        run_scenario(200.0, "auto").replace("duration = 1.4e-4", "duration = 2e-5"),
    )
    .unwrap();
    let out = d.join("fast");
    let o = grainwave(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let w = &json(&out.join("summary.json"))["wave"];
    assert!(w["theory_speed_m_per_s"].is_null());
    assert!(
        w["theory_note"]
            .as_str()
            .unwrap()
            .contains("extend the stress–strain curve"),
        "{w}"
    );

    // bad input: a missing curve, a broken curve, a face on a periodic axis, a bad face name
    let bad = |name: &str, body: String, want: &[&str]| {
        let sc = d.join(format!("{name}.toml"));
        std::fs::write(&sc, body).unwrap();
        let out = d.join(format!("{name}-out"));
        let o = grainwave(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
        assert!(!o.status.success());
        let t = text(&o);
        for w in want {
            assert!(t.contains(w), "{name}: missing `{w}` in: {t}");
        }
        assert!(!out.exists(), "{name}: no output folder for a refused scenario");
    };
    bad(
        "missing",
        run_scenario(1.0, "nowhere.csv"),
        &["front.stress_strain", "nowhere.csv"],
    );
    std::fs::write(
        d.join("broken.csv"),
        curve
            .replacen("0.0,", "nan,", 1)
            .replace("# grainwave", "#grainwave"),
    )
    .unwrap();
    bad(
        "broken",
        run_scenario(1.0, "broken.csv"),
        &["front.stress_strain", "broken.csv", "line 1"],
    );
    let mut rows: Vec<String> = curve.lines().map(String::from).collect();
    let mut cells: Vec<String> = rows[4].split(',').map(String::from).collect();
    cells[1] = "NaN".into();
    rows[4] = cells.join(",");
    std::fs::write(d.join("nan.csv"), rows.join("\n")).unwrap();
    bad(
        "nan",
        run_scenario(1.0, "nan.csv"),
        &["nan.csv", "line 5", "stress_pa"],
    );
    bad(
        "periodic",
        run_scenario(1.0, "auto").replace("face = \"x_hi\"", "face = \"y_hi\""),
        &["walls.1.face", "periodic"],
    );
    bad(
        "face",
        run_scenario(1.0, "auto").replace("face = \"x_hi\"", "face = \"top\""),
        &["walls.1.face", "x_lo, x_hi, y_lo, y_hi"],
    );
    bad(
        "notpiston",
        run_scenario(1.0, "auto").replace("wall = \"piston\"", "wall = \"back\""),
        &["front.stress_strain", "not a velocity wall"],
    );
}
