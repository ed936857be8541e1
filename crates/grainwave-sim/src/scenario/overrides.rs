//! `--set KEY=VALUE` overrides on the parsed TOML tree.
use super::error::ScenarioError;

/// One `--set KEY=VALUE`.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// the flag's text, for messages
    pub raw: String,
    /// dotted key path (array entries by index: `walls.0.velocity`)
    pub key: String,
    /// the value: parsed as TOML, or a string when it is not TOML
    pub value: toml::Value,
}

impl Override {
    /// Parses `KEY=VALUE`.
    pub fn parse(raw: &str) -> Result<Self, ScenarioError> {
        let Some((key, value)) = raw.split_once('=') else {
            return Err(ScenarioError::in_set(
                raw,
                None,
                "expected KEY=VALUE, e.g. striker.velocity=0.1".into(),
            ));
        };
        let key = key.trim();
        if key.is_empty() || key.split('.').any(|s| s.trim().is_empty()) {
            return Err(ScenarioError::in_set(
                raw,
                None,
                format!("`{key}` is not a dotted key path like chain.gap"),
            ));
        }
        Ok(Override {
            raw: raw.to_string(),
            key: key.to_string(),
            value: parse_value(value.trim()),
        })
    }
}

/// A TOML value from text, or the text as a string when it is not a TOML value.
pub fn parse_value(text: &str) -> toml::Value {
    match format!("v = {text}").parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(text.to_string())),
        Err(_) => toml::Value::String(text.to_string()),
    }
}

/// Sets `o.value` at `o.key` in `root`, creating tables on the way.
pub fn apply(root: &mut toml::Table, o: &Override) -> Result<(), ScenarioError> {
    let segs: Vec<&str> = o.key.split('.').collect();
    let mut tree = toml::Value::Table(std::mem::take(root));
    let result = set_in(&mut tree, &segs, o);
    if let toml::Value::Table(t) = tree {
        *root = t;
    }
    result
}

fn set_in(cur: &mut toml::Value, segs: &[&str], o: &Override) -> Result<(), ScenarioError> {
    let (seg, rest) = (segs[0], &segs[1..]);
    match cur {
        toml::Value::Table(t) => {
            if rest.is_empty() {
                t.insert(seg.to_string(), o.value.clone());
                return Ok(());
            }
            let child = t
                .entry(seg.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            set_in(child, rest, o)
        }
        toml::Value::Array(a) => {
            let Ok(i) = seg.parse::<usize>() else {
                return Err(ScenarioError::in_set(
                    &o.raw,
                    Some(o.key.clone()),
                    format!("`{seg}` must be an index (0..{}) into the list", a.len()),
                ));
            };
            let len = a.len();
            let Some(child) = a.get_mut(i) else {
                return Err(ScenarioError::in_set(
                    &o.raw,
                    Some(o.key.clone()),
                    format!("index {i} is past the end of the list ({len} entries)"),
                ));
            };
            if rest.is_empty() {
                *child = o.value.clone();
                return Ok(());
            }
            set_in(child, rest, o)
        }
        other => Err(ScenarioError::in_set(
            &o.raw,
            Some(o.key.clone()),
            format!("cannot set `{seg}` inside a {} value", other.type_str()),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_parse_as_toml_or_string() {
        assert_eq!(parse_value("0.1"), toml::Value::Float(0.1));
        assert_eq!(parse_value("-1e-4"), toml::Value::Float(-1e-4));
        assert_eq!(parse_value("linear"), toml::Value::String("linear".into()));
        assert_eq!(
            parse_value("[20,80]"),
            toml::Value::Array(vec![20.into(), 80.into()])
        );
    }

    #[test]
    fn sets_nested_and_indexed_keys() {
        let mut t: toml::Table = "[chain]\ncount = 3\n[[walls]]\nv = 1\n".parse().unwrap();
        apply(&mut t, &Override::parse("chain.gap=-1e-4").unwrap()).unwrap();
        apply(&mut t, &Override::parse("walls.0.v=2").unwrap()).unwrap();
        apply(&mut t, &Override::parse("striker.velocity=0.5").unwrap()).unwrap();
        assert_eq!(t["chain"]["gap"].as_float(), Some(-1e-4));
        assert_eq!(t["walls"][0]["v"].as_integer(), Some(2));
        assert_eq!(t["striker"]["velocity"].as_float(), Some(0.5));
        let e = apply(&mut t, &Override::parse("walls.3.v=2").unwrap()).unwrap_err();
        assert!(e.to_string().contains("past the end"), "{e}");
        let e = apply(&mut t, &Override::parse("chain.count.x=2").unwrap()).unwrap_err();
        assert!(e.to_string().contains("integer"), "{e}");
        assert!(Override::parse("novalue").is_err());
    }
}
