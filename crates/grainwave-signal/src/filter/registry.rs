//! The one table of filter kinds: name (the `[filter] kind` of tof.toml and `--filter`) and
//! one-line description. The config parser, the CLI's `--filter` values and help and error
//! messages listing valid names read [`FILTERS`].
use super::FilterKind;

/// One registered filter kind.
#[derive(Debug, Clone, Copy)]
pub struct FilterEntry {
    /// the kind
    pub kind: FilterKind,
    /// registry name (`lowpass`, ...)
    pub name: &'static str,
    /// one line for help texts
    pub description: &'static str,
}

/// Every filter kind, in the order documented (docs/tof.md).
pub const FILTERS: [FilterEntry; 4] = [
    FilterEntry {
        kind: FilterKind::None,
        name: "none",
        description: "no filtering",
    },
    FilterEntry {
        kind: FilterKind::Lowpass,
        name: "lowpass",
        description: "Butterworth low-pass at cutoff_hz",
    },
    FilterEntry {
        kind: FilterKind::Highpass,
        name: "highpass",
        description: "Butterworth high-pass at cutoff_hz (removes offsets and drift)",
    },
    FilterEntry {
        kind: FilterKind::Bandpass,
        name: "bandpass",
        description: "Butterworth band-pass between band_hz[0] and band_hz[1]",
    },
];

/// The kind registered as `name`.
pub fn by_name(name: &str) -> Option<FilterKind> {
    FILTERS.iter().find(|e| e.name == name).map(|e| e.kind)
}

/// The registered names, in order.
pub fn filter_names() -> Vec<&'static str> {
    FILTERS.iter().map(|e| e.name).collect()
}

/// The names as prose for help texts: `a, b or c`.
pub fn names_text() -> String {
    crate::registry::one_of(&filter_names())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_has_one_entry_and_serde_uses_the_registry_name() {
        for e in &FILTERS {
            assert_eq!(
                FILTERS.iter().filter(|o| o.kind == e.kind).count(),
                1,
                "{}",
                e.name
            );
            assert_eq!(by_name(e.name), Some(e.kind));
            assert_eq!(serde_json::to_value(e.kind).unwrap(), e.name);
            let back: FilterKind = serde_json::from_value(serde_json::json!(e.name)).unwrap();
            assert_eq!(back, e.kind);
        }
        assert_eq!(names_text(), "none, lowpass, highpass or bandpass");
    }
}
