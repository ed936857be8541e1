//! The one table of arrival pickers: name (the `[picker] kind` of tof.toml, `--picker`,
//! Python's `kind`), one-line description and constructor from the settings. The config
//! parser, the CLI's `--picker` values and help, error messages listing valid names and
//! Python's `grainwave.signal.PICKERS` all read [`PICKERS`].
use super::{Picker, PickerKind, PickerSpec, aic, fraction, peak, sta_lta, xcorr};
use crate::error::{Result, SignalError};

/// One registered picker.
#[derive(Clone, Copy)]
pub struct PickerEntry {
    /// the kind
    pub kind: PickerKind,
    /// registry name (`fraction`, `peak`, ...)
    pub name: &'static str,
    /// one line for help texts
    pub description: &'static str,
    /// builds the picker from its settings for sample interval `dt_s` [s]
    pub build: fn(&PickerSpec, f64) -> Result<Box<dyn Picker>>,
}

/// Every picker, in the order documented (docs/tof.md).
pub const PICKERS: [PickerEntry; 6] = [
    PickerEntry {
        kind: PickerKind::Peak,
        name: "peak",
        description: "peak of the first pulse, parabolic sub-sample",
        build: |_, _| Ok(Box::new(peak::PeakPicker)),
    },
    PickerEntry {
        kind: PickerKind::Fraction,
        name: "fraction",
        description: "first crossing of fraction·peak on the rising edge of the first pulse",
        build: |spec, _| {
            Ok(Box::new(fraction::FractionPicker {
                fraction: spec.fraction,
            }))
        },
    },
    PickerEntry {
        kind: PickerKind::StaLta,
        name: "sta_lta",
        description: "ObsPy's classic STA/LTA with trigger_onset",
        build: build_sta_lta,
    },
    PickerEntry {
        kind: PickerKind::RecursiveStaLta,
        name: "recursive_sta_lta",
        description: "ObsPy's recursive STA/LTA with trigger_onset",
        build: build_sta_lta,
    },
    PickerEntry {
        kind: PickerKind::Aic,
        name: "aic",
        description: "Akaike information criterion (Maeda) minimum before the first peak",
        build: |_, _| Ok(Box::new(aic::AicPicker)),
    },
    PickerEntry {
        kind: PickerKind::Xcorr,
        name: "xcorr",
        description: "cross-correlation of the two channels, parabolic sub-sample lag",
        build: |spec, dt_s| {
            Ok(Box::new(xcorr::XcorrPicker {
                fraction: spec.fraction,
                max_lag: samples(spec.xcorr_max_lag_s, dt_s, "xcorr_max_lag_s", 0)?,
                window: samples(spec.xcorr_window_s, dt_s, "xcorr_window_s", 0)?,
                min_correlation: spec.xcorr_min_correlation,
            }))
        },
    },
];

/// The entry of `kind`.
pub fn entry(kind: PickerKind) -> &'static PickerEntry {
    // every kind has exactly one entry (tested below)
    PICKERS.iter().find(|e| e.kind == kind).unwrap_or(&PICKERS[1])
}

/// The kind registered as `name`.
pub fn by_name(name: &str) -> Option<PickerKind> {
    PICKERS.iter().find(|e| e.name == name).map(|e| e.kind)
}

/// The registered names, in order.
pub fn picker_names() -> Vec<&'static str> {
    PICKERS.iter().map(|e| e.name).collect()
}

/// The names as prose for help texts: `a, b or c`.
pub fn names_text() -> String {
    crate::registry::one_of(&picker_names())
}

/// Seconds to samples at `dt` (at least `min`), naming the `[picker]` key otherwise.
fn samples(seconds: f64, dt: f64, key: &str, min: usize) -> Result<usize> {
    let n = (seconds / dt).round();
    if !(n.is_finite() && n >= min as f64) {
        return Err(SignalError::invalid(
            format!("`picker.{key}` = {seconds} s is {n} samples at dt = {dt} s; at least {min} needed"),
            Some("lengthen the window"),
        ));
    }
    Ok(n as usize)
}

/// Classic or recursive STA/LTA (by `spec.kind`): windows in samples, STA shorter than LTA.
fn build_sta_lta(spec: &PickerSpec, dt_s: f64) -> Result<Box<dyn Picker>> {
    let nsta = samples(spec.sta_s, dt_s, "sta_s", 1)?;
    let nlta = samples(spec.lta_s, dt_s, "lta_s", 2)?;
    if nsta >= nlta {
        return Err(SignalError::invalid(
            format!("`picker.sta_s` ({nsta} samples) must be shorter than `picker.lta_s` ({nlta} samples)"),
            None,
        ));
    }
    Ok(Box::new(sta_lta::StaLtaPicker {
        recursive: spec.kind == PickerKind::RecursiveStaLta,
        nsta,
        nlta,
        threshold_on: spec.threshold_on,
        threshold_off: spec.threshold_off,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_has_one_entry_and_serde_uses_the_registry_name() {
        for e in &PICKERS {
            assert_eq!(
                PICKERS.iter().filter(|o| o.kind == e.kind).count(),
                1,
                "{}",
                e.name
            );
            assert_eq!(entry(e.kind).name, e.name);
            assert_eq!(by_name(e.name), Some(e.kind));
            // the tof.toml spelling (serde) is the registry name
            assert_eq!(serde_json::to_value(e.kind).unwrap(), e.name);
            let back: PickerKind = serde_json::from_value(serde_json::json!(e.name)).unwrap();
            assert_eq!(back, e.kind);
        }
        assert_eq!(
            names_text(),
            "peak, fraction, sta_lta, recursive_sta_lta, aic or xcorr"
        );
    }

    #[test]
    fn every_built_picker_reports_its_registry_name() {
        let mut cfg = crate::config::PickerConfig::default();
        for e in &PICKERS {
            cfg.kind = e.kind;
            let p = (e.build)(&cfg.spec(), 1e-6).unwrap();
            assert_eq!(p.name(), e.name);
            assert_eq!(super::super::build(&cfg.spec(), 1e-6).unwrap().name(), e.name);
        }
    }
}
