//! `grainwave run` and `grainwave sweep` end to end: outputs, the summary contract, bad input.
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_grainwave"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn example(name: &str) -> PathBuf {
    root().join("examples/thesis").join(name)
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

/// Checks `v` against the subset of JSON Schema used by docs/summary.schema.json.
fn check(schema: &Value, v: &Value, path: &str, errors: &mut Vec<String>) {
    if let Some(t) = schema.get("type") {
        let types: Vec<&str> = match t {
            Value::String(s) => vec![s.as_str()],
            Value::Array(a) => a.iter().filter_map(|x| x.as_str()).collect(),
            _ => vec![],
        };
        let ok = types.iter().any(|t| match *t {
            "object" => v.is_object(),
            "array" => v.is_array(),
            "string" => v.is_string(),
            "number" => v.is_number(),
            "integer" => v.is_u64() || v.is_i64(),
            "boolean" => v.is_boolean(),
            "null" => v.is_null(),
            _ => false,
        });
        if !ok {
            errors.push(format!("{path}: {v} is not {types:?}"));
        }
    }
    if let Some(c) = schema.get("const")
        && c != v
    {
        errors.push(format!("{path}: {v} != {c}"));
    }
    if let Some(e) = schema.get("enum").and_then(|e| e.as_array())
        && !e.contains(v)
    {
        errors.push(format!("{path}: {v} is not one of {e:?}"));
    }
    if let (Some(req), Some(obj)) = (schema.get("required").and_then(|r| r.as_array()), v.as_object()) {
        for k in req {
            if !obj.contains_key(k.as_str().unwrap()) {
                errors.push(format!("{path}: missing required key {k}"));
            }
        }
    }
    if let (Some(props), Some(obj)) = (
        schema.get("properties").and_then(|p| p.as_object()),
        v.as_object(),
    ) {
        for (k, s) in props {
            if let Some(x) = obj.get(k) {
                check(s, x, &format!("{path}.{k}"), errors);
            }
        }
    }
}

#[test]
fn run_writes_a_complete_folder_that_matches_the_schema() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("hertz");
    let o = run(&[
        "run",
        example("hertz_chain.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "output.frames=300",
        "--check-timestep",
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    for f in [
        "summary.json",
        "scenario.resolved.toml",
        "arrivals.csv",
        "contacts.csv",
        "timeseries.npz",
        "timeseries.csv",
        "vtk/frame.pvd",
        "vtk/frame_000000.vtp",
        "velocity_profiles.png",
        "velocity_profiles.svg",
        "arrivals.png",
        "spacetime.svg",
        "dispersion.png",
        "energy.png",
    ] {
        assert!(out.join(f).exists(), "missing {f}");
    }
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let schema: Value =
        serde_json::from_str(&std::fs::read_to_string(root().join("docs/summary.schema.json")).unwrap())
            .unwrap();
    let mut errors = Vec::new();
    check(&schema, &summary, "$", &mut errors);
    assert!(errors.is_empty(), "{errors:#?}");
    let v = summary["wave"]["speed_m_per_s"].as_f64().unwrap();
    assert!((v / 14.914 - 1.0).abs() < 2e-3, "reference chain speed {v}");
    assert!(summary["timestep_check"]["relative_change"].as_f64().unwrap() < 1e-3);
    // arrivals.csv has one row per bead
    let arrivals = std::fs::read_to_string(out.join("arrivals.csv")).unwrap();
    assert_eq!(arrivals.lines().count(), 101);

    // the resolved scenario reproduces the run exactly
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
    assert_eq!(summary["wave"]["speed_m_per_s"], s2["wave"]["speed_m_per_s"]);
    assert_eq!(summary["steps"], s2["steps"]);

    // an existing folder is replaced only with --overwrite
    let o = run(&[
        "run",
        example("hertz_chain.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(!o.status.success());
    assert!(text(&o).contains("--overwrite"), "{}", text(&o));
}

#[test]
fn bad_input_is_a_clear_error_naming_the_key() {
    let tmp = tempfile::tempdir().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--set", "chain.radius=-3e-3"], "chain.radius"),
        (&["--set", "material.poisson_ratio=0.6"], "poisson_ratio"),
        (&["--set", "contact.model=hook"], "\"linear\""),
        (&["--set", "measure.window=[90,120]"], "measure.window"),
        (&["--set", "simulation.timestep=nan"], "simulation.timestep"),
        (&["--set", "chain.radiuss=1"], "radiuss"),
        (&["--set", "simulation.timestep=1e-3"], "fifth of the shortest"),
    ];
    for (extra, needle) in cases {
        let mut args = vec!["run", "/dev/null", "--out"];
        let out = tmp.path().join("x");
        let out_s = out.to_str().unwrap().to_string();
        let ex = example("hertz_chain.toml");
        args[1] = ex.to_str().unwrap();
        args.push(&out_s);
        args.extend_from_slice(extra);
        let o = run(&args);
        assert!(!o.status.success(), "{extra:?} should fail");
        assert!(text(&o).contains(needle), "{extra:?}: {}", text(&o));
        assert!(!out.exists(), "no folder for invalid input");
    }
    let o = run(&["run", "/no/such/file.toml"]);
    assert!(!o.status.success() && text(&o).contains("/no/such/file.toml"));
}

#[test]
fn an_unstable_run_writes_failure_txt_and_no_summary() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("unstable");
    let o = run(&[
        "run",
        example("hertz_chain.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "simulation.timestep=4e-4",
        "--set",
        "striker.velocity=10",
        "--force",
        "-q",
    ]);
    assert!(!o.status.success(), "{}", text(&o));
    // the striker moves 4 mm, 1.3 radii, in the first step: stopped there (it would pass
    // through its neighbour unseen)
    assert!(text(&o).contains("particle 0 moved"), "{}", text(&o));
    assert!(!out.join("summary.json").exists());
    let f = std::fs::read_to_string(out.join("failure.txt")).unwrap();
    assert!(
        f.contains("step 1") && f.contains("smaller simulation.timestep"),
        "{f}"
    );
}

#[test]
fn sweep_runs_a_grid_and_keeps_failed_variants_as_rows() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sweep");
    let o = run(&[
        "sweep",
        example("hertz_chain.toml").to_str().unwrap(),
        "--set",
        "striker.velocity=0.1,1,-1",
        "--set",
        "chain.count=60",
        "--set",
        "measure.window=[20,50]",
        "--set",
        "simulation.duration=auto",
        "--set",
        "output.plots=false",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 4, "{csv}");
    assert!(
        rows[0].starts_with("index,striker.velocity,status,error"),
        "{}",
        rows[0]
    );
    assert!(
        rows[3].contains("failed") && rows[3].contains("striker.velocity"),
        "{}",
        rows[3]
    );
    assert!(out.join("sweep_speed.png").exists() && out.join("runs/0000/summary.json").exists());
    let s: Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let b = s["power_laws"][0]["exponent"].as_f64().unwrap();
    assert!((b - 0.2).abs() < 0.01, "exponent {b}");
}

/// The cylinders of the thesis chain with the logarithmic line law: the summary names the
/// law, the first contact lasts as long as the law's energy integral says (not the
/// linearised π√(m*/k)), and the gap-model theory uses that contact time.
#[test]
fn the_logarithmic_line_law_runs_with_its_own_theory() {
    let tmp = tempfile::tempdir().unwrap();
    let mut tc = Vec::new();
    for (name, scenario) in [("log", "log_line_chain.toml"), ("lin", "linear_chain.toml")] {
        let out = tmp.path().join(name);
        let o = run(&[
            "run",
            example(scenario).to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--set",
            "output.plots=false",
            "-q",
        ]);
        assert!(o.status.success(), "{}", text(&o));
        let s: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        let first = s["contacts"]["first_duration_s"].as_f64().unwrap();
        let theory = s["theory"]["contact_time_s"].as_f64().unwrap();
        assert!(
            (first / theory - 1.0).abs() < 1e-3,
            "{name}: t_c {first} vs {theory}"
        );
        assert_eq!(s["wave"]["theory"], "gap_model_speed", "{name}");
        let rel = s["wave"]["relative_difference"].as_f64().unwrap();
        assert!(rel.abs() < 1e-3, "{name}: front vs gap model {rel}");
        tc.push((s["contact_model"].as_str().unwrap().to_string(), first));
    }
    assert_eq!(tc[0].0, "hertz-cylinder-log");
    assert_eq!(tc[1].0, "linear");
    // softer at 1 m/s: physics.md's cylinders, 5.04e-4 s against 4.13e-4 s
    assert!(tc[0].1 > 1.15 * tc[1].1, "{tc:?}");
    // elastic only: a restitution below 1 is refused, naming the key and the file
    let o = run(&[
        "run",
        example("log_line_chain.toml").to_str().unwrap(),
        "--out",
        tmp.path().join("bad").to_str().unwrap(),
        "--set",
        "contact.restitution=0.8",
    ]);
    let t = text(&o)
        .replace('│', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(!o.status.success());
    assert!(
        t.contains("contact.restitution") && t.contains("elastic only"),
        "{t}"
    );
    assert!(!tmp.path().join("bad").exists());
}

#[test]
fn the_power_law_runs_a_chain_with_its_own_theory_and_checks_its_keys() {
    let tmp = tempfile::tempdir().unwrap();
    // n = 2 (cone): Nesterenko's long-wave speed, which the discrete chain undershoots by
    // C_v/C_v(long-wave) = 0.855255/0.873580 = 0.979 (theory.md, the power law)
    let out = tmp.path().join("cone");
    let o = run(&[
        "run",
        example("cone_chain.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "output.plots=false",
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let s: Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["contact_model"], "power-law");
    assert_eq!(s["wave"]["theory"], "nesterenko_speed_from_velocity");
    let rel = s["wave"]["relative_difference"].as_f64().unwrap();
    assert!(
        (rel - (0.855255 / 0.873580 - 1.0)).abs() < 2e-3,
        "cone chain vs long wave: {rel}"
    );
    // the binary collision time of F = kδ² (theory) against the summary's first contact
    // that is not a chain pulse: the theory value is positive and finite
    assert!(s["theory"]["contact_time_s"].as_f64().unwrap() > 0.0);

    // n = 3/2 with Hertz's k = (4/3)E*√R* gives the Hertz chain's numbers to round-off
    let (e, nu, r) = (1.4e6_f64, 0.4_f64, 3e-3_f64);
    let k_hertz = 4.0 / 3.0 * (e / (2.0 * (1.0 - nu * nu))) * (r / 2.0).sqrt();
    let mut speeds = Vec::new();
    for (name, extra) in [
        ("hertz", vec![]),
        (
            "n15",
            vec![
                "contact.model=\"power-law\"".to_string(),
                "contact.exponent=1.5".to_string(),
                format!("contact.stiffness={k_hertz:e}"),
            ],
        ),
    ] {
        let out = tmp.path().join(name);
        let mut args = vec![
            "run".to_string(),
            example("hertz_chain.toml").to_str().unwrap().to_string(),
            "--out".into(),
            out.to_str().unwrap().into(),
            "-q".into(),
            "--set".into(),
            "output.plots=false".into(),
        ];
        for x in extra {
            args.push("--set".into());
            args.push(x);
        }
        let o = bin().args(&args).output().unwrap();
        assert!(o.status.success(), "{name}: {}", text(&o));
        let s: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        speeds.push(s["wave"]["speed_m_per_s"].as_f64().unwrap());
    }
    assert!((speeds[1] / speeds[0] - 1.0).abs() < 1e-9, "{speeds:?}");

    // bad keys name the key and what would be valid
    let cases: &[(&[&str], &str)] = &[
        (&["contact.exponent=2.0"], "contact.exponent"),
        (
            &["contact.model=\"power-law\"", "contact.stiffness=1e6"],
            "contact.exponent",
        ),
        (
            &["contact.model=\"power-law\"", "contact.exponent=2.0"],
            "contact.stiffness",
        ),
        (
            &[
                "contact.model=\"power-law\"",
                "contact.exponent=5.0",
                "contact.stiffness=1e6",
            ],
            "exponent",
        ),
        (
            &[
                "contact.model=\"power-law\"",
                "contact.exponent=2.0",
                "contact.stiffness=-1",
            ],
            "stiffness",
        ),
    ];
    for (sets, needle) in cases {
        let out = tmp.path().join("bad");
        let mut args = vec![
            "run".to_string(),
            example("hertz_chain.toml").to_str().unwrap().to_string(),
            "--out".into(),
            out.to_str().unwrap().into(),
        ];
        for x in sets.iter() {
            args.push("--set".into());
            args.push(x.to_string());
        }
        let o = bin().args(&args).output().unwrap();
        assert!(!o.status.success(), "{sets:?} should fail");
        assert!(text(&o).contains(needle), "{sets:?}: {}", text(&o));
        assert!(!out.exists(), "no folder for invalid input");
    }
}
