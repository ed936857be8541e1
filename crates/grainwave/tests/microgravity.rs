//! The microgravity example (examples/waves/microgravity_cell.toml) is the thesis's cell: its
//! packing sits at the 30 kPa confinement against the walls it runs with, and the mobile wall
//! is held in at that pressure, with the hammer's blow on top.
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const PRESSURE_PA: f64 = 3e4;

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/waves")
        .join(name)
}

/// 30 kPa × the face normal to x, from the prepared state's box [N].
fn confining_force_n() -> f64 {
    let state = std::fs::read_to_string(example("microgravity_packing.csv")).unwrap();
    let header = state.lines().next().unwrap();
    let hi = header
        .split_whitespace()
        .find_map(|w| w.strip_prefix("box_hi="))
        .expect("the state records its box");
    let l: Vec<f64> = hi.split(',').map(|x| x.parse().unwrap()).collect();
    PRESSURE_PA * l[1] * l[2]
}

/// The normal force of each wall (by name) over time [N].
type WallForces = Vec<(String, Vec<f64>)>;

/// Runs the example with `sets` into `out`; returns (times, forces per wall name) and the summary.
fn run(out: &Path, sets: &[&str]) -> (Vec<f64>, WallForces, Value) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_grainwave"));
    cmd.arg("run")
        .arg(example("microgravity_cell.toml"))
        .arg("--out")
        .arg(out)
        .arg("-q");
    for s in sets {
        cmd.arg("--set").arg(s);
    }
    let o = cmd.output().expect("grainwave runs");
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let csv = std::fs::read_to_string(out.join("walls.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let t = rows.iter().map(|r| r[0]).collect();
    let forces = head
        .iter()
        .enumerate()
        .filter_map(|(k, h)| h.strip_suffix("_force_n").map(|n| (n.to_string(), k)))
        .map(|(n, k)| (n, rows.iter().map(|r| r[k]).collect()))
        .collect();
    let summary = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    (t, forces, summary)
}

fn force<'a>(forces: &'a [(String, Vec<f64>)], name: &str) -> &'a [f64] {
    &forces.iter().find(|(n, _)| n == name).unwrap().1
}

#[test]
fn microgravity_cell_is_held_at_its_confinement_before_and_after_the_blow() {
    let tmp = tempfile::tempdir().unwrap();
    let pa = confining_force_n();

    // Without the blow every wall starts at 30 kPa × its face, and the held mobile wall stays.
    let (_, still, _) = run(
        &tmp.path().join("still"),
        &["walls.0.speed=0", "simulation.duration=3e-5"],
    );
    for (name, f) in &still {
        for (when, v) in [("start", f[0]), ("end", *f.last().unwrap())] {
            assert!(
                (v - pa).abs() <= 0.05 * pa,
                "without the blow, wall {name} at the {when}: {v} N, the confinement is {pa} N"
            );
        }
    }

    // With the blow: the back wall holds the confinement until the wave arrives (the cell is
    // 40 mm long, the wave travels at about 600 m/s: 65 µs), and the mobile wall is never let go
    // for two round trips of the wave.
    let (t, blow, summary) = run(&tmp.path().join("blow"), &["simulation.duration=2.5e-4"]);
    let back = force(&blow, "back");
    for (k, &v) in back.iter().enumerate().filter(|(k, _)| t[*k] <= 4e-5) {
        assert!(
            (v - pa).abs() <= 0.05 * pa,
            "back wall at {} s, before the wave: {v} N, the confinement is {pa} N",
            t[k]
        );
    }
    let mobile = force(&blow, "mobile");
    let (k_min, f_min) = mobile
        .iter()
        .enumerate()
        .fold((0, f64::INFINITY), |a, (k, &v)| if v < a.1 { (k, v) } else { a });
    assert!(
        f_min >= 0.5 * pa,
        "the mobile wall lets go of the packing: {f_min} N at {} s (confinement {pa} N)",
        t[k_min]
    );
    // the holding force's work is booked (its potential −F·x belongs to the ledger)
    let drift = summary["energy"]["max_relative_drift"].as_f64().unwrap();
    assert!(drift < 0.05, "energy drift {drift}");
}
