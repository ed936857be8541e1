//! `tof.toml`: the experiment's analysis settings in one file beside its data. Every key,
//! with unit and default, is listed in `docs/tof.md` (a test checks that list against
//! [`accepted_keys`], so the two cannot drift). Command-line flags override the file.
pub use crate::config_keys::{line_of_key, line_of_offset};
use crate::error::{Result, SignalError};
use crate::filter::{FilterKind, FilterSpec};
use crate::fit::FitKind;
use crate::pick::{PickerKind, PickerSpec};
use crate::pressure::PressureConfig;
pub use crate::time::TimeSpec;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The whole configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct TofConfig {
    /// `[sensors]`
    pub sensors: SensorsConfig,
    /// `[filter]`
    pub filter: FilterConfig,
    /// `[picker]`
    pub picker: PickerConfig,
    /// `[fit]`
    pub fit: FitConfig,
    /// `[select]`
    pub select: SelectConfig,
    /// `[pressure]`
    pub pressure: PressureConfig,
}

/// Which way the first pulse points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Polarity {
    /// pulse is a positive excursion
    Positive,
    /// pulse is a negative excursion (the trace is negated before picking)
    Negative,
    /// either: the magnitude |x| is picked
    Absolute,
}

/// `[sensors]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorsConfig {
    /// names of the near (A) and far (B) sensor channels; empty: the first two channels
    pub channels: Vec<String>,
    /// distance between the sensors [m]; `None`: from the record's `sensor_positions_m`
    pub distance_m: Option<f64>,
    /// sensitivity of each sensor [V/(m/s²)], one value for both or one per channel;
    /// empty: peaks stay in the channel unit
    pub sensitivity_v_per_m_s2: Vec<f64>,
    /// pulse polarity
    pub polarity: Polarity,
    /// unit of channels whose file has none (`.mat`, `.npy`)
    pub default_unit: String,
}

impl Default for SensorsConfig {
    fn default() -> Self {
        SensorsConfig {
            channels: vec![],
            distance_m: None,
            sensitivity_v_per_m_s2: vec![],
            polarity: Polarity::Positive,
            default_unit: "V".into(),
        }
    }
}

/// How the baseline is removed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Baseline {
    /// subtract the mean of the noise window (pre-trigger samples)
    Pretrigger,
    /// leave the trace as recorded
    None,
}

/// `[filter]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FilterConfig {
    /// `none`, `lowpass`, `highpass` or `bandpass` (Butterworth)
    pub kind: FilterKind,
    /// Butterworth order (of each pass)
    pub order: usize,
    /// cutoff of the low- or high-pass [Hz]
    pub cutoff_hz: f64,
    /// band edges of the band-pass [Hz]
    pub band_hz: [f64; 2],
    /// forward–backward (zero phase) or causal
    pub zero_phase: bool,
    /// baseline removal before filtering
    pub baseline: Baseline,
}

impl Default for FilterConfig {
    fn default() -> Self {
        FilterConfig {
            kind: FilterKind::Lowpass,
            order: 4,
            cutoff_hz: 50e3,
            band_hz: [1e3, 50e3],
            zero_phase: true,
            baseline: Baseline::Pretrigger,
        }
    }
}

impl FilterConfig {
    /// The filter to build.
    pub fn spec(&self) -> FilterSpec {
        FilterSpec {
            kind: self.kind,
            order: self.order,
            cutoff_hz: self.cutoff_hz,
            band_hz: self.band_hz,
            zero_phase: self.zero_phase,
        }
    }
}

/// `[picker]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PickerConfig {
    /// `peak`, `fraction`, `sta_lta`, `recursive_sta_lta`, `aic` or `xcorr`
    pub kind: PickerKind,
    /// fraction of the first peak timed on its rising edge (fraction, xcorr)
    pub fraction: f64,
    /// the first pulse is the first run of samples above this fraction of the window maximum
    pub first_pulse_fraction: f64,
    /// an arrival needs a peak of at least this many noise standard deviations
    pub min_snr: f64,
    /// noise window [s, relative to the trigger]; `None`: the first 80 % of the pre-trigger samples
    pub noise_window_s: Option<[f64; 2]>,
    /// search window [s, relative to the trigger]; `None`: from the end of the noise window to the end
    pub search_window_s: Option<[f64; 2]>,
    /// STA window [s]
    pub sta_s: f64,
    /// LTA window [s]
    pub lta_s: f64,
    /// STA/LTA trigger-on threshold
    pub threshold_on: f64,
    /// STA/LTA trigger-off threshold
    pub threshold_off: f64,
    /// largest cross-correlation lag [s]; 0: the search window
    pub xcorr_max_lag_s: f64,
    /// cross-correlation window on A [s]; 0: A's first pulse
    pub xcorr_window_s: f64,
    /// cross-correlation below this normalised value is no arrival
    pub xcorr_min_correlation: f64,
    /// this many consecutive samples at the channel's extreme value mark clipping
    pub saturation_samples: usize,
}

impl Default for PickerConfig {
    fn default() -> Self {
        PickerConfig {
            kind: PickerKind::Fraction,
            fraction: 0.5,
            first_pulse_fraction: 0.5,
            min_snr: 5.0,
            noise_window_s: None,
            search_window_s: None,
            sta_s: 20e-6,
            lta_s: 500e-6,
            threshold_on: 4.0,
            threshold_off: 1.5,
            xcorr_max_lag_s: 0.0,
            xcorr_window_s: 0.0,
            xcorr_min_correlation: 0.3,
            saturation_samples: 3,
        }
    }
}

impl PickerConfig {
    /// The picker to build.
    pub fn spec(&self) -> PickerSpec {
        PickerSpec {
            kind: self.kind,
            fraction: self.fraction,
            sta_s: self.sta_s,
            lta_s: self.lta_s,
            threshold_on: self.threshold_on,
            threshold_off: self.threshold_off,
            xcorr_max_lag_s: self.xcorr_max_lag_s,
            xcorr_window_s: self.xcorr_window_s,
            xcorr_min_correlation: self.xcorr_min_correlation,
        }
    }
}

/// `[fit]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FitConfig {
    /// models to fit: `constant`, `power_law_fixed`, `power_law`, `crossover`
    pub models: Vec<FitKind>,
    /// points with amplitude at most this enter the constant-speed (linear regime) fit;
    /// `None`: all points
    pub linear_max_amplitude: Option<f64>,
    /// points with amplitude at least this enter the power-law fits; `None`: all points
    pub power_law_min_amplitude: Option<f64>,
    /// exponent of the fixed power law
    pub fixed_exponent: f64,
    /// number of logarithmic amplitude bins
    pub bins: usize,
    /// explicit bin edges (amplitude unit); overrides `bins` when not empty
    pub bin_edges: Vec<f64>,
    /// confidence level of the parameter intervals
    pub confidence: f64,
    /// records with any of these flags are left out of fits and bins
    pub exclude_flags: Vec<String>,
}

impl Default for FitConfig {
    fn default() -> Self {
        FitConfig {
            models: FitKind::ALL.to_vec(),
            linear_max_amplitude: None,
            power_law_min_amplitude: None,
            fixed_exponent: 1.0 / 6.0,
            bins: 10,
            bin_edges: vec![],
            confidence: 0.95,
            exclude_flags: vec!["saturated".into(), "no_arrival".into(), "negative_tof".into()],
        }
    }
}

/// `[select]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SelectConfig {
    /// analyse every N-th record (by file name order; 1 = all)
    pub every: usize,
    /// keep records whose start lies in one of these [from, to] ranges; empty: all
    pub time_ranges: Vec<[TimeSpec; 2]>,
    /// keep records in these flight phases (needs a pressure log or phase table); empty: all
    pub phases: Vec<String>,
}

impl Default for SelectConfig {
    fn default() -> Self {
        SelectConfig {
            every: 1,
            time_ranges: vec![],
            phases: vec![],
        }
    }
}

impl TofConfig {
    /// Reads and validates `path`. Paths inside are taken relative to its folder.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| grainwave_io::IoError::read(path, e))?;
        let mut cfg = Self::parse(path, &text)?;
        if let Some(dir) = path.parent() {
            cfg.pressure.resolve_paths(dir);
        }
        Ok(cfg)
    }

    /// Parses and validates TOML `text` (`path` names it in messages).
    pub fn parse(path: &Path, text: &str) -> Result<Self> {
        let de = toml::Deserializer::parse(text).map_err(|e| {
            let line = e.span().map(|s| line_of_offset(text, s.start));
            SignalError::config(path, line, "", e.message().to_string(), None)
        })?;
        let cfg: TofConfig = serde_path_to_error::deserialize(de).map_err(|e| {
            let key = e.path().to_string();
            let inner = e.into_inner();
            let line = inner
                .span()
                .map(|s| line_of_offset(text, s.start))
                .or_else(|| line_of_key(text, &key));
            SignalError::config(
                path,
                line,
                key,
                inner.message().to_string(),
                Some("every key, with unit and default, is listed in docs/tof.md".into()),
            )
        })?;
        cfg.validate(path, text)?;
        let mut cfg = cfg;
        cfg.normalize_times();
        Ok(cfg)
    }

    /// Replaces TOML date-times by their text (so summaries show plain strings).
    pub fn normalize_times(&mut self) {
        let fix = |t: &mut TimeSpec| {
            if let TimeSpec::Toml(d) = t {
                *t = TimeSpec::Text(d.to_string());
            }
        };
        for r in self.select.time_ranges.iter_mut() {
            r.iter_mut().for_each(fix);
        }
        if let Some(t) = self.pressure.start_time.as_mut() {
            fix(t);
        }
    }

    /// Finds `tof.toml` beside the first input (a folder, or a file's folder).
    pub fn discover(first_input: &Path) -> Option<PathBuf> {
        let dir = if first_input.is_dir() {
            first_input.to_path_buf()
        } else {
            first_input.parent()?.to_path_buf()
        };
        let p = dir.join("tof.toml");
        p.is_file().then_some(p)
    }
}

/// Every dotted key the configuration accepts (read from the serde definitions, not a
/// hand-kept list).
pub fn accepted_keys() -> Vec<String> {
    crate::config_keys::keys::<TofConfig>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_unknown_keys_are_rejected() {
        TofConfig::default().validate(Path::new("x"), "").unwrap();
        let e = TofConfig::parse(Path::new("tof.toml"), "[sensors]\ndistanse_m = 0.1\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("tof.toml") && e.contains("distanse_m"), "{e}");
    }

    #[test]
    fn zero_sensitivity_names_file_line_and_key() {
        let text =
            "# experiment\n[sensors]\nchannels = [\"A\", \"B\"]\nsensitivity_v_per_m_s2 = [0.01, 0.0]\n";
        let e = TofConfig::parse(Path::new("lab/tof.toml"), text)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("lab/tof.toml") && e.contains("line 4") && e.contains("sensitivity_v_per_m_s2"),
            "{e}"
        );
    }

    #[test]
    fn the_same_channel_twice_is_refused() {
        let e = TofConfig::parse(
            Path::new("t.toml"),
            "[sensors]\nchannels = [\"near\", \"near\"]\n",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("line 2") && e.contains("same channel twice"), "{e}");
    }

    #[test]
    fn wrong_type_names_the_line() {
        let e = TofConfig::parse(Path::new("t.toml"), "[filter]\norder = \"four\"\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("filter.order"), "{e}");
    }

    #[test]
    fn time_ranges_accept_numbers_and_dates() {
        let c = TofConfig::parse(
            Path::new("t.toml"),
            "[select]\ntime_ranges = [[0, 10], [2026-03-01T10:00:00Z, \"2026-03-01T12:05:00+01:00\"]]\n",
        );
        let c = c.unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c.select.time_ranges.len(), 2);
        assert_eq!(c.select.time_ranges[1][0].unix_s().unwrap(), 1772359200.0);
        assert!(TofConfig::parse(Path::new("t.toml"), "[select]\ntime_ranges = [[10, 0]]\n").is_err());
    }
}
