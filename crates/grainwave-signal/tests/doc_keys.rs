//! `docs/tof.md` lists every key `tof.toml` accepts (read from the serde definitions by
//! `config::accepted_keys`), with its default, and no key the code does not accept.
use grainwave_signal::config::{TofConfig, accepted_keys};
use std::collections::BTreeSet;
use std::path::PathBuf;

fn doc() -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/tof.md");
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Rows of the key table (the table headed `| key | unit | default | meaning |`):
/// `| `section.key` | unit | default | meaning |`.
fn rows(doc: &str) -> Vec<(String, String, String)> {
    let lines: Vec<&str> = doc.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.replace(' ', "") == "|key|unit|default|meaning|")
        .expect("docs/tof.md has the key table");
    lines[start + 2..]
        .iter()
        .take_while(|l| l.starts_with('|'))
        .filter(|l| l.starts_with("| `"))
        .filter_map(|l| {
            // split on `|` that is not escaped as `\|`
            let protected = l.replace("\\|", "\u{1}");
            let cells: Vec<String> = protected
                .split('|')
                .map(|c| c.trim().replace('\u{1}', "|"))
                .collect();
            let cells: Vec<&str> = cells.iter().map(String::as_str).collect();
            let key = cells.get(1)?.trim_matches('`').to_string();
            key.contains('.').then(|| {
                (
                    key,
                    cells.get(2).unwrap_or(&"").to_string(),
                    cells.get(3).unwrap_or(&"").to_string(),
                )
            })
        })
        .collect()
}

#[test]
fn every_key_is_documented_and_every_documented_key_exists() {
    let keys: BTreeSet<String> = accepted_keys().into_iter().collect();
    assert!(keys.len() > 40, "{keys:?}");
    assert!(keys.contains("sensors.sensitivity_v_per_m_s2") && keys.contains("picker.noise_window_s"));
    let documented: BTreeSet<String> = rows(&doc()).into_iter().map(|r| r.0).collect();
    let missing: Vec<_> = keys.difference(&documented).collect();
    let unknown: Vec<_> = documented.difference(&keys).collect();
    assert!(
        missing.is_empty(),
        "keys accepted by the code but not in docs/tof.md: {missing:?}"
    );
    assert!(
        unknown.is_empty(),
        "keys in docs/tof.md the code does not accept: {unknown:?}"
    );
}

#[test]
fn documented_defaults_match_the_code() {
    let defaults = toml::Value::try_from(TofConfig::default()).unwrap();
    for (key, unit, default) in rows(&doc()) {
        assert!(!unit.is_empty(), "`{key}`: no unit column");
        let mut v = &defaults;
        let mut found = true;
        for part in key.split('.') {
            match v.get(part) {
                Some(x) => v = x,
                None => {
                    found = false;
                    break;
                }
            }
        }
        let d = default.trim_matches('`');
        if !found {
            // optional keys without a default are documented as such
            assert!(
                d.starts_with("none") || d.starts_with("auto"),
                "`{key}`: default `{d}` but the code has none"
            );
            continue;
        }
        let code = match v {
            toml::Value::String(s) => format!("\"{s}\""),
            other => other.to_string(),
        };
        let norm = |s: &str| {
            s.replace(' ', "")
                .replace(".0,", ",")
                .replace(".0]", "]")
                .trim_end_matches(".0")
                .to_string()
        };
        let approx_eq = match (d.parse::<f64>(), code.parse::<f64>()) {
            (Ok(a), Ok(b)) => (a - b).abs() <= 1e-4 * b.abs().max(1e-30),
            _ => false,
        };
        assert!(
            approx_eq || norm(d) == norm(&code),
            "`{key}`: docs say `{d}`, the code's default is `{code}`"
        );
    }
}
