//! Finds where a key path (`chain.radius`, `walls.0.velocity`) sits in a TOML text.
use toml::de::{DeTable, DeValue};

/// Byte range of the value at `path` in `text`, or of the deepest enclosing key found.
pub fn span_of(text: &str, path: &str) -> Option<std::ops::Range<usize>> {
    let doc = DeTable::parse(text).ok()?;
    let mut best: Option<std::ops::Range<usize>> = None;
    let segments: Vec<&str> = path.split('.').filter(|s| !s.is_empty()).collect();
    let mut table = doc.get_ref();
    let mut value: Option<&toml::Spanned<DeValue>> = None;
    for seg in segments {
        let next = match value {
            None => table
                .iter()
                .find(|(k, _)| k.get_ref().as_ref() == seg)
                .map(|(k, v)| (k.span(), v)),
            Some(v) => match v.get_ref() {
                DeValue::Table(t) => t
                    .iter()
                    .find(|(k, _)| k.get_ref().as_ref() == seg)
                    .map(|(k, v)| (k.span(), v)),
                DeValue::Array(_) => seg
                    .parse::<usize>()
                    .ok()
                    .and_then(|i| v.get_ref().get(i))
                    .map(|v| (v.span(), v)),
                _ => None,
            },
        };
        match next {
            Some((kspan, v)) => {
                best = Some(if v.span().is_empty() { kspan } else { v.span() });
                if let DeValue::Table(t) = v.get_ref() {
                    table = t;
                }
                value = Some(v);
            }
            None => break,
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_nested_values_and_array_entries() {
        let text = "[chain]\ncount = 5\nradius = [1.0, 2.0]\n\n[[walls]]\nvelocity = 3\n";
        let s = span_of(text, "chain.count").unwrap();
        assert_eq!(&text[s], "5");
        let s = span_of(text, "chain.radius.1").unwrap();
        assert_eq!(&text[s], "2.0");
        let s = span_of(text, "walls.0.velocity").unwrap();
        assert_eq!(&text[s], "3");
        assert!(span_of(text, "nothing.here").is_none());
    }
}
