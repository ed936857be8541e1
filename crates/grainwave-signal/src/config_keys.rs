//! Lists every dotted key a serde-deserialisable configuration accepts, by driving its
//! `Deserialize` implementation with a recording deserializer: each struct reports its
//! field names (`deserialize_struct`), and each field's value is recorded as a key unless it
//! is itself a struct. The documentation test compares this list with `docs/tof.md`.
use serde::de::{self, DeserializeSeed, Deserializer, IntoDeserializer, MapAccess, SeqAccess, Visitor};
use std::cell::RefCell;

type E = de::value::Error;

/// All dotted keys of `T`, sorted.
pub fn keys<'de, T: serde::Deserialize<'de>>() -> Vec<String> {
    let out = RefCell::new(Vec::new());
    let _ = T::deserialize(Recorder {
        key: String::new(),
        out: &out,
    });
    let mut v = out.into_inner();
    v.sort();
    v.dedup();
    v
}

struct Recorder<'a> {
    key: String,
    out: &'a RefCell<Vec<String>>,
}

impl Recorder<'_> {
    fn record(&self) {
        if !self.key.is_empty() {
            self.out.borrow_mut().push(self.key.clone());
        }
    }
}

macro_rules! leaf {
    ($($name:ident => $visit:ident($($val:expr)?)),* $(,)?) => {
        $(fn $name<V: Visitor<'de>>(self, v: V) -> Result<V::Value, E> {
            self.record();
            v.$visit($($val)?)
        })*
    };
}

impl<'de> Deserializer<'de> for Recorder<'_> {
    type Error = E;

    leaf! {
        deserialize_any => visit_f64(1.0),
        deserialize_bool => visit_bool(false),
        deserialize_i8 => visit_i64(1),
        deserialize_i16 => visit_i64(1),
        deserialize_i32 => visit_i64(1),
        deserialize_i64 => visit_i64(1),
        deserialize_u8 => visit_u64(1),
        deserialize_u16 => visit_u64(1),
        deserialize_u32 => visit_u64(1),
        deserialize_u64 => visit_u64(1),
        deserialize_f32 => visit_f64(1.0),
        deserialize_f64 => visit_f64(1.0),
        deserialize_char => visit_char('a'),
        deserialize_str => visit_str("a"),
        deserialize_string => visit_str("a"),
        deserialize_bytes => visit_bytes(b"a"),
        deserialize_byte_buf => visit_bytes(b"a"),
        deserialize_unit => visit_unit(),
        deserialize_identifier => visit_str("a"),
        deserialize_ignored_any => visit_unit(),
    }

    fn deserialize_option<V: Visitor<'de>>(self, v: V) -> Result<V::Value, E> {
        v.visit_some(self)
    }

    fn deserialize_unit_struct<V: Visitor<'de>>(self, _: &'static str, v: V) -> Result<V::Value, E> {
        self.record();
        v.visit_unit()
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(self, _: &'static str, v: V) -> Result<V::Value, E> {
        v.visit_newtype_struct(self)
    }

    fn deserialize_seq<V: Visitor<'de>>(self, v: V) -> Result<V::Value, E> {
        self.record();
        v.visit_seq(Elements { left: 0 })
    }

    fn deserialize_tuple<V: Visitor<'de>>(self, len: usize, v: V) -> Result<V::Value, E> {
        self.record();
        v.visit_seq(Elements { left: len })
    }

    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        len: usize,
        v: V,
    ) -> Result<V::Value, E> {
        self.record();
        v.visit_seq(Elements { left: len })
    }

    fn deserialize_map<V: Visitor<'de>>(self, v: V) -> Result<V::Value, E> {
        self.record();
        v.visit_map(Fields {
            fields: &[],
            i: 0,
            prefix: String::new(),
            out: self.out,
        })
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, E> {
        let prefix = if self.key.is_empty() {
            String::new()
        } else {
            format!("{}.", self.key)
        };
        v.visit_map(Fields {
            fields,
            i: 0,
            prefix,
            out: self.out,
        })
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _: &'static str,
        variants: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, E> {
        self.record();
        let first = variants.first().copied().unwrap_or("a");
        v.visit_enum(first.into_deserializer())
    }
}

/// A sequence of `left` placeholder elements (for fixed-size arrays).
struct Elements {
    left: usize,
}

impl<'de> SeqAccess<'de> for Elements {
    type Error = E;
    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<Option<T::Value>, E> {
        if self.left == 0 {
            return Ok(None);
        }
        self.left -= 1;
        let sink = RefCell::new(Vec::new());
        seed.deserialize(Recorder {
            key: String::new(),
            out: &sink,
        })
        .map(Some)
    }
}

struct Fields<'a> {
    fields: &'static [&'static str],
    i: usize,
    prefix: String,
    out: &'a RefCell<Vec<String>>,
}

impl<'de> MapAccess<'de> for Fields<'_> {
    type Error = E;
    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, E> {
        match self.fields.get(self.i) {
            Some(f) => seed.deserialize((*f).into_deserializer()).map(Some),
            None => Ok(None),
        }
    }
    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, E> {
        let f = self.fields[self.i];
        self.i += 1;
        seed.deserialize(Recorder {
            key: format!("{}{f}", self.prefix),
            out: self.out,
        })
    }
}

/// 1-based line of byte `offset` in `text`.
pub fn line_of_offset(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// 1-based line where dotted `key` (e.g. `sensors.distance_m`) is set in `text`.
pub fn line_of_key(text: &str, key: &str) -> Option<usize> {
    let (section, leaf) = match key.rsplit_once('.') {
        Some((s, l)) => (s, l),
        None => ("", key),
    };
    let mut current = String::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.starts_with('[') && t.ends_with(']') {
            current = t.trim_matches(['[', ']']).trim().to_string();
            continue;
        }
        if current == section
            && let Some(rest) = t.strip_prefix(leaf)
            && rest.trim_start().starts_with('=')
        {
            return Some(i + 1);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    #[derive(serde::Deserialize)]
    #[allow(dead_code)]
    #[serde(deny_unknown_fields)]
    struct Inner {
        a_m: f64,
        b: Option<[f64; 2]>,
        c: Vec<String>,
    }
    #[derive(serde::Deserialize)]
    #[allow(dead_code)]
    struct Outer {
        inner: Inner,
        n: usize,
    }

    #[test]
    fn nested_keys() {
        assert_eq!(
            super::keys::<Outer>(),
            vec!["inner.a_m", "inner.b", "inner.c", "n"]
        );
    }
}
