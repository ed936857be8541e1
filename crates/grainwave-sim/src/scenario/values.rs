//! Value shapes shared by scenario keys: `"auto"`-or-value, one-or-many, named choices.
use serde::de::{self, Deserializer};
use serde::{Deserialize, Serialize, Serializer};

/// Either the string `"auto"` or a value.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum AutoOr<T> {
    /// chosen by grainwave
    #[default]
    Auto,
    /// given by the user
    Value(T),
}

impl<T: Clone> AutoOr<T> {
    /// The value, if given.
    pub fn value(&self) -> Option<T> {
        match self {
            AutoOr::Auto => None,
            AutoOr::Value(v) => Some(v.clone()),
        }
    }

    /// True for `"auto"`.
    pub fn is_auto(&self) -> bool {
        matches!(self, AutoOr::Auto)
    }
}

impl<T: Serialize> Serialize for AutoOr<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            AutoOr::Auto => s.serialize_str("auto"),
            AutoOr::Value(v) => v.serialize(s),
        }
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for AutoOr<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = toml::Value::deserialize(d)?;
        if let toml::Value::String(s) = &v {
            if s == "auto" {
                return Ok(AutoOr::Auto);
            }
            return Err(de::Error::custom(format!(
                "expected \"auto\" or a value, found the string \"{s}\""
            )));
        }
        T::deserialize(v)
            .map(AutoOr::Value)
            .map_err(|e| de::Error::custom(format!("expected \"auto\" or {e}")))
    }
}

/// One value for all, or one per item.
#[derive(Debug, Clone, PartialEq)]
pub enum OneOrMany<T> {
    /// the same for every item
    One(T),
    /// one per item
    Many(Vec<T>),
}

impl<T: Clone> OneOrMany<T> {
    /// The value for item `i` of `n` (a list must have `n` entries: checked by the caller).
    pub fn get(&self, i: usize) -> T {
        match self {
            OneOrMany::One(v) => v.clone(),
            OneOrMany::Many(v) => v[i].clone(),
        }
    }

    /// Length of a list, or `None` for a single value.
    pub fn list_len(&self) -> Option<usize> {
        match self {
            OneOrMany::One(_) => None,
            OneOrMany::Many(v) => Some(v.len()),
        }
    }
}

impl<T: Serialize> Serialize for OneOrMany<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            OneOrMany::One(v) => v.serialize(s),
            OneOrMany::Many(v) => v.serialize(s),
        }
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for OneOrMany<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = toml::Value::deserialize(d)?;
        match v {
            toml::Value::Array(a) => a
                .into_iter()
                .map(T::deserialize)
                .collect::<Result<Vec<T>, _>>()
                .map(OneOrMany::Many)
                .map_err(|e| de::Error::custom(format!("in list: {e}"))),
            other => T::deserialize(other)
                .map(OneOrMany::One)
                .map_err(de::Error::custom),
        }
    }
}

/// Declares a string enum with a fixed list of names; errors list the valid names.
macro_rules! named_choice {
    ($(#[$m:meta])* $name:ident { $($(#[$vm:meta])* $var:ident => $s:literal),+ $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $name { $($(#[$vm])* #[doc = concat!("`\"", $s, "\"`")] $var),+ }
        impl $name {
            /// All accepted names.
            pub const NAMES: &'static [&'static str] = &[$($s),+];
            /// The scenario name.
            pub fn name(&self) -> &'static str { match self { $($name::$var => $s),+ } }
        }
        impl serde::Serialize for $name {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> { s.serialize_str(self.name()) }
        }
        impl<'de> serde::Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let s = String::deserialize(d)?;
                match s.as_str() {
                    $($s => Ok($name::$var),)+
                    other => Err(serde::de::Error::custom(format!(
                        "unknown value \"{}\"; valid: {}", other,
                        Self::NAMES.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(", ")))),
                }
            }
        }
    };
}
pub(crate) use named_choice;
