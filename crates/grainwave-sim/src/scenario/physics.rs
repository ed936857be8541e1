//! The physics part of a scenario, as `key = value` lines: what a checkpoint must agree
//! with to be continued (`grainwave run --resume`).
//!
//! Everything of the resolved scenario counts except what only observes or reports the run:
//! `[output]`, `[measure]`, `[[sensors]]`, `[record]`, `[front]`, and `simulation.duration`
//! (a resumed run may run longer than the one that wrote the checkpoint).
use super::Scenario;

/// Top-level sections that observe the run without changing it.
pub const OBSERVING_SECTIONS: [&str; 5] = ["output", "measure", "sensors", "record", "front"];

/// The physics keys of `s`, sorted, one `key = value` per line (arrays of tables indexed:
/// `walls.0.kind = "fixed"`).
pub fn physics_keys(s: &Scenario) -> Vec<String> {
    let mut out = Vec::new();
    let Ok(toml::Value::Table(mut t)) = toml::Value::try_from(s) else {
        return vec![format!("unserialisable = \"{}\"", s.to_toml().replace('"', "'"))];
    };
    for k in OBSERVING_SECTIONS {
        t.remove(k);
    }
    if let Some(toml::Value::Table(sim)) = t.get_mut("simulation") {
        sim.remove("duration");
    }
    flatten("", &toml::Value::Table(t), &mut out);
    out.sort();
    out
}

fn flatten(prefix: &str, v: &toml::Value, out: &mut Vec<String>) {
    let key = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        toml::Value::Table(t) => {
            for (k, v) in t {
                flatten(&key(k), v, out);
            }
        }
        toml::Value::Array(a) if a.iter().any(|x| x.is_table()) => {
            for (i, v) in a.iter().enumerate() {
                flatten(&key(&i.to_string()), v, out);
            }
        }
        other => out.push(format!("{prefix} = {other}")),
    }
}

/// The first difference between the physics of a checkpoint (`stored`) and of the scenario
/// (`current`): `"walls.1.target_pressure: 1000.0 in the checkpoint, 2000.0 now"`.
pub fn first_difference(stored: &[String], current: &[String]) -> Option<String> {
    let split = |l: &String| -> (String, String) {
        match l.split_once(" = ") {
            Some((k, v)) => (k.to_string(), v.to_string()),
            None => (l.clone(), String::new()),
        }
    };
    let a: std::collections::BTreeMap<String, String> = stored.iter().map(split).collect();
    let b: std::collections::BTreeMap<String, String> = current.iter().map(split).collect();
    let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter().find_map(|k| match (a.get(k), b.get(k)) {
        (Some(x), Some(y)) if x == y => None,
        (Some(x), Some(y)) => Some(format!("{k}: {x} in the checkpoint, {y} now")),
        (Some(x), None) => Some(format!("{k}: {x} in the checkpoint, absent now")),
        (None, Some(y)) => Some(format!("{k}: absent in the checkpoint, {y} now")),
        (None, None) => None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duration_and_outputs_do_not_count_physics_does() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/prepare/hexagonal.toml");
        let load = |sets: &[&str]| {
            let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
            physics_keys(&super::super::load(&path, &sets).unwrap().scenario)
        };
        let a = load(&["simulation.duration=1e-3"]);
        assert!(
            a.iter().any(|l| l.starts_with("prepare.steps.0.kind = ")),
            "{a:?}"
        );
        let b = load(&["simulation.duration=2e-3", "output.frames=50"]);
        assert_eq!(first_difference(&a, &b), None);
        let c = load(&["materials.ps4.young_modulus=5e6"]);
        let d = first_difference(&a, &c).unwrap();
        assert!(
            d.starts_with("materials.ps4.young_modulus:") && d.contains("4000000"),
            "{d}"
        );
    }
}
