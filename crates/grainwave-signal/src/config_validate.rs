//! The range and consistency checks of `tof.toml` ([`TofConfig::validate`]): every key's
//! valid range, named with the file, line and key; the flags of `grainwave tof` are checked
//! by the same function after they are applied.
use crate::config::{TofConfig, line_of_key};
use crate::error::{Result, SignalError};
use crate::filter::FilterKind;
use std::path::Path;

/// The error of a key out of range, named with the file, its line and the key.
fn reject(path: &Path, text: &str, key: &str, msg: String, help: &str) -> Result<()> {
    Err(SignalError::config(
        path,
        line_of_key(text, key),
        key,
        msg,
        Some(help.to_string()),
    ))
}

impl TofConfig {
    /// Range and consistency checks. `text` (the file, or empty for flags) gives line numbers.
    pub fn validate(&self, path: &Path, text: &str) -> Result<()> {
        self.validate_sensors(path, text)?;
        self.validate_filter(path, text)?;
        self.validate_picker(path, text)?;
        self.validate_fit(path, text)?;
        self.validate_select(path, text)?;
        self.pressure.validate(path, text)
    }

    /// The checks of `[sensors]`.
    fn validate_sensors(&self, path: &Path, text: &str) -> Result<()> {
        let bad = |key: &str, msg: String, help: &str| reject(path, text, key, msg, help);
        let s = &self.sensors;
        if !(s.channels.is_empty() || s.channels.len() == 2) {
            return bad(
                "sensors.channels",
                format!("{} channels given", s.channels.len()),
                "name exactly two channels, near sensor first, e.g. [\"A\", \"B\"]",
            );
        }
        if s.channels.len() == 2 && s.channels[0].trim().eq_ignore_ascii_case(s.channels[1].trim()) {
            return bad(
                "sensors.channels",
                format!(
                    "the same channel twice (`{}`, `{}`): the time of flight needs two sensors",
                    s.channels[0], s.channels[1]
                ),
                "name the near sensor's channel, then the far one's, e.g. [\"A\", \"B\"]",
            );
        }
        if let Some(d) = s.distance_m
            && !(d.is_finite() && d > 0.0)
        {
            return bad(
                "sensors.distance_m",
                format!("{d} m is not a positive distance"),
                "the sensor separation in metres, e.g. 0.05",
            );
        }
        if s.sensitivity_v_per_m_s2.len() > 2 {
            return bad(
                "sensors.sensitivity_v_per_m_s2",
                "more than two values".into(),
                "one value for both sensors or one per sensor [V/(m/s²)]",
            );
        }
        if let Some(v) = s
            .sensitivity_v_per_m_s2
            .iter()
            .find(|v| !(v.is_finite() && **v > 0.0))
        {
            return bad(
                "sensors.sensitivity_v_per_m_s2",
                format!("sensitivity {v} V/(m/s²) is not positive"),
                "a sensitivity must be a positive number of volts per m/s², e.g. 0.0102 for 10.2 mV/(m/s²)",
            );
        }
        if super::read::units::normalize(&s.default_unit).unit.is_empty() {
            return bad(
                "sensors.default_unit",
                "empty unit".into(),
                "e.g. \"V\" or \"mV\"",
            );
        }
        Ok(())
    }

    /// The checks of `[filter]`.
    fn validate_filter(&self, path: &Path, text: &str) -> Result<()> {
        let bad = |key: &str, msg: String, help: &str| reject(path, text, key, msg, help);
        let f = &self.filter;
        if f.kind != FilterKind::None {
            if !(1..=24).contains(&f.order) {
                return bad(
                    "filter.order",
                    format!("order {} is not valid", f.order),
                    "an order between 1 and 24 (4 is typical)",
                );
            }
            match f.kind {
                FilterKind::Lowpass | FilterKind::Highpass
                    if !(f.cutoff_hz.is_finite() && f.cutoff_hz > 0.0) =>
                {
                    return bad(
                        "filter.cutoff_hz",
                        format!("{} Hz is not a positive frequency", f.cutoff_hz),
                        "e.g. 50000",
                    );
                }
                FilterKind::Bandpass
                    if !(f.band_hz[0] > 0.0 && f.band_hz[1] > f.band_hz[0] && f.band_hz[1].is_finite()) =>
                {
                    return bad(
                        "filter.band_hz",
                        format!("{:?} Hz is not a band", f.band_hz),
                        "[low, high] with 0 < low < high, e.g. [1000, 50000]",
                    );
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// The checks of `[picker]`.
    fn validate_picker(&self, path: &Path, text: &str) -> Result<()> {
        let bad = |key: &str, msg: String, help: &str| reject(path, text, key, msg, help);
        let p = &self.picker;
        if !(p.fraction > 0.0 && p.fraction < 1.0) {
            return bad(
                "picker.fraction",
                format!("{} is not between 0 and 1", p.fraction),
                "e.g. 0.5 (half height) or 0.2",
            );
        }
        if !(p.first_pulse_fraction > 0.0 && p.first_pulse_fraction <= 1.0) {
            return bad(
                "picker.first_pulse_fraction",
                format!("{} is not in (0, 1]", p.first_pulse_fraction),
                "e.g. 0.5",
            );
        }
        if !(p.min_snr.is_finite() && p.min_snr >= 0.0) {
            return bad(
                "picker.min_snr",
                format!("{} is not a non-negative number", p.min_snr),
                "e.g. 5",
            );
        }
        for (key, w) in [
            ("picker.noise_window_s", p.noise_window_s),
            ("picker.search_window_s", p.search_window_s),
        ] {
            if let Some([a, b]) = w
                && !(a.is_finite() && b.is_finite() && b > a)
            {
                return bad(
                    key,
                    format!("[{a}, {b}] is not an interval"),
                    "[from, to] in seconds relative to the trigger, from < to",
                );
            }
        }
        if !(p.sta_s > 0.0 && p.lta_s > p.sta_s) {
            return bad(
                "picker.lta_s",
                format!("STA {} s and LTA {} s: need 0 < sta_s < lta_s", p.sta_s, p.lta_s),
                "e.g. sta_s = 20e-6, lta_s = 500e-6",
            );
        }
        if !(p.threshold_on > 0.0 && p.threshold_off > 0.0) {
            return bad(
                "picker.threshold_on",
                "thresholds must be positive".into(),
                "e.g. threshold_on = 4, threshold_off = 1.5",
            );
        }
        if !(p.xcorr_max_lag_s >= 0.0 && p.xcorr_window_s >= 0.0) {
            return bad(
                "picker.xcorr_max_lag_s",
                "negative lag or window".into(),
                "0 (automatic) or a positive time in seconds",
            );
        }
        if p.saturation_samples < 2 {
            return bad(
                "picker.saturation_samples",
                format!("{} is too few to tell clipping from a peak", p.saturation_samples),
                "at least 2 (3 is typical)",
            );
        }
        Ok(())
    }

    /// The checks of `[fit]`.
    fn validate_fit(&self, path: &Path, text: &str) -> Result<()> {
        let bad = |key: &str, msg: String, help: &str| reject(path, text, key, msg, help);
        let ft = &self.fit;
        if !(ft.confidence > 0.0 && ft.confidence < 1.0) {
            return bad(
                "fit.confidence",
                format!("{} is not between 0 and 1", ft.confidence),
                "e.g. 0.95",
            );
        }
        if ft.bins == 0 {
            return bad("fit.bins", "0 bins".into(), "at least 1 (10 is typical)");
        }
        if ft
            .bin_edges
            .windows(2)
            .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
            || ft.bin_edges.len() == 1
        {
            return bad(
                "fit.bin_edges",
                "edges must increase and be at least two".into(),
                "e.g. [10, 20, 50, 100]",
            );
        }
        if !(ft.fixed_exponent.is_finite() && ft.fixed_exponent > 0.0) {
            return bad(
                "fit.fixed_exponent",
                format!("{} is not a positive exponent", ft.fixed_exponent),
                "1/6 ≈ 0.1667 for Hertzian contacts",
            );
        }
        for (key, v) in [
            ("fit.linear_max_amplitude", ft.linear_max_amplitude),
            ("fit.power_law_min_amplitude", ft.power_law_min_amplitude),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                return bad(
                    key,
                    format!("{v} is not a positive amplitude"),
                    "an amplitude in m/s² (or the channel unit)",
                );
            }
        }
        Ok(())
    }

    /// The checks of `[select]`.
    fn validate_select(&self, path: &Path, text: &str) -> Result<()> {
        let bad = |key: &str, msg: String, help: &str| reject(path, text, key, msg, help);
        if self.select.every == 0 {
            return bad(
                "select.every",
                "0".into(),
                "1 analyses every record, N every N-th",
            );
        }
        for r in &self.select.time_ranges {
            let a = r[0].unix_s().map_err(|m| {
                SignalError::config(
                    path,
                    line_of_key(text, "select.time_ranges"),
                    "select.time_ranges",
                    m,
                    None,
                )
            })?;
            let b = r[1].unix_s().map_err(|m| {
                SignalError::config(
                    path,
                    line_of_key(text, "select.time_ranges"),
                    "select.time_ranges",
                    m,
                    None,
                )
            })?;
            if b <= a {
                return bad(
                    "select.time_ranges",
                    "a range ends before it starts".into(),
                    "[from, to] with from < to",
                );
            }
        }
        Ok(())
    }
}
