//! `manifest.json` of a cluster sweep: the scenario text, the fixed and swept keys, and each
//! variant with its resolved scenario (every default filled in), so that a variant reproduces
//! on its own (`grainwave sweep --variant K DIR`, on any machine, with or without Slurm).
//!
//! [`Manifest::read`] checks a manifest before anything uses it: a hand edit that makes the
//! variants disagree with the axes, or a resolved scenario with its sets, is refused with the
//! variant and the key named.
use super::super::{Axis, grid};
use crate::RunError;
use crate::scenario;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The manifest's file name inside a sweep folder.
pub const MANIFEST_FILE: &str = "manifest.json";
/// The `format` field of a manifest.
pub const FORMAT: &str = "grainwave-sweep-manifest";
/// The manifest version this build reads and writes.
pub const VERSION: u32 = 1;

/// The scenario a sweep varies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Source {
    /// the scenario's path (absolute, so that relative files in it resolve from any folder)
    pub path: String,
    /// the scenario file's text when the sweep was written
    pub text: String,
}

/// One swept key and its values (TOML value texts), as `--set KEY=V1,V2,...`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisRecord {
    /// dotted key
    pub key: String,
    /// values as TOML text
    pub values: Vec<String>,
}

/// How `sweep collect` draws the speed plot (the flags of `grainwave sweep`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PlotRecord {
    /// "log" or "linear"
    pub scale: String,
    /// a numeric summary key for the x axis
    pub against: Option<String>,
    /// power-law exponents drawn as reference lines
    pub reference_slopes: Vec<f64>,
    /// fit only over x ≥ this
    pub fit_min: Option<f64>,
}

/// One variant of the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variant {
    /// position in the grid (0-based; the Slurm array task id)
    pub index: usize,
    /// `KEY=VALUE` of each swept key
    pub sets: Vec<String>,
    /// the scenario with the fixed and swept sets applied and every default filled in
    /// (`Scenario::to_toml`); `None` when the sets do not make a valid scenario
    pub resolved: Option<String>,
    /// why the sets do not make a valid scenario (the variant fails with it)
    pub error: Option<String>,
}

/// A sweep written for a cluster.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// always [`FORMAT`]
    pub format: String,
    /// [`VERSION`]
    pub version: u32,
    /// the grainwave that wrote it
    pub grainwave_version: String,
    /// the scenario
    pub scenario: Source,
    /// `KEY=VALUE` overrides applied to every variant (single-valued `--set`)
    pub fixed: Vec<String>,
    /// the swept keys, first varying slowest
    pub axes: Vec<AxisRecord>,
    /// run even if a time step exceeds a fifth of the contact time (`--force`)
    pub force: bool,
    /// 2-D/3-D variants write a checkpoint this often (`--checkpoint-every`: steps or `2ms`)
    pub checkpoint_every: Option<String>,
    /// how `sweep collect` draws the speed plot
    pub plot: PlotRecord,
    /// every variant, in grid order
    pub variants: Vec<Variant>,
}

fn bad(path: &Path, message: String, help: &str) -> RunError {
    RunError::Sweep {
        path: path.to_path_buf(),
        message,
        help: help.to_string(),
    }
}

const REWRITE: &str = "a manifest is written by `grainwave sweep SCENARIO --set ... --slurm --out DIR`; write it again there (or into a new folder) instead of editing it";

impl Manifest {
    /// Resolves every variant of `axes` (with `fixed` applied first) of the scenario `text`
    /// read from `path`. A variant whose sets are invalid is kept, with its error.
    pub fn create(
        path: &str,
        text: &str,
        fixed: &[String],
        axes: &[Axis],
        force: bool,
        checkpoint_every: Option<String>,
        plot: PlotRecord,
    ) -> Manifest {
        let variants = grid(axes)
            .into_iter()
            .enumerate()
            .map(|(index, sets)| {
                let (resolved, error) = match resolve(path, text, fixed, &sets) {
                    Ok(r) => (Some(r), None),
                    Err(e) => (None, Some(e.to_string())),
                };
                Variant {
                    index,
                    sets,
                    resolved,
                    error,
                }
            })
            .collect();
        Manifest {
            format: FORMAT.to_string(),
            version: VERSION,
            grainwave_version: env!("CARGO_PKG_VERSION").to_string(),
            scenario: Source {
                path: path.to_string(),
                text: text.to_string(),
            },
            fixed: fixed.to_vec(),
            axes: axes
                .iter()
                .map(|a| AxisRecord {
                    key: a.key.clone(),
                    values: a.values.clone(),
                })
                .collect(),
            force,
            checkpoint_every,
            plot,
            variants,
        }
    }

    /// The swept axes.
    pub fn axes(&self) -> Vec<Axis> {
        self.axes
            .iter()
            .map(|a| Axis {
                key: a.key.clone(),
                values: a.values.clone(),
            })
            .collect()
    }

    /// Every set of variant `v`: the fixed ones, then its swept ones.
    pub fn all_sets(&self, v: &Variant) -> Vec<String> {
        self.fixed.iter().chain(v.sets.iter()).cloned().collect()
    }

    /// Loads variant `v` from the manifest's scenario text and checks that it resolves to
    /// the scenario the manifest recorded for it.
    pub fn load_variant(&self, file: &Path, v: &Variant) -> Result<scenario::Loaded, RunError> {
        let loaded = scenario::load_str(&self.scenario.path, &self.scenario.text, &self.all_sets(v))?;
        self.check_resolved(file, v, &loaded)?;
        Ok(loaded)
    }

    /// Checks that `loaded` (variant `v` loaded now) is the scenario the manifest recorded
    /// for it; a difference means the manifest was edited.
    pub fn check_resolved(
        &self,
        file: &Path,
        v: &Variant,
        loaded: &scenario::Loaded,
    ) -> Result<(), RunError> {
        if v.resolved.as_deref() != Some(loaded.scenario.to_toml().as_str()) {
            return Err(bad(
                file,
                format!(
                    "variant {}'s resolved scenario does not match its sets {:?} (edited by hand?)",
                    v.index, v.sets
                ),
                REWRITE,
            ));
        }
        Ok(())
    }

    /// Why `other` (a sweep about to be written into the folder holding `self`) is a
    /// different sweep, if it is: another scenario or scenario text, other fixed or swept
    /// keys or values, or `--force`.
    pub fn differs_from(&self, other: &Manifest) -> Option<String> {
        if self.scenario.path != other.scenario.path {
            return Some(format!(
                "it holds a sweep of {}, not of {}",
                self.scenario.path, other.scenario.path
            ));
        }
        if self.scenario.text != other.scenario.text {
            return Some(format!(
                "{} has changed since this sweep was written",
                self.scenario.path
            ));
        }
        if self.fixed != other.fixed {
            return Some(format!(
                "its fixed sets are {:?}, not {:?}",
                self.fixed, other.fixed
            ));
        }
        if self.axes != other.axes {
            let show = |m: &Manifest| {
                m.axes
                    .iter()
                    .map(|a| format!("{}={}", a.key, a.values.join(",")))
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            return Some(format!("it sweeps {}, not {}", show(self), show(other)));
        }
        if self.force != other.force {
            return Some(format!("it was written with force = {}", self.force));
        }
        None
    }

    /// Reads and checks `DIR/manifest.json`.
    pub fn read(dir: &Path) -> Result<Manifest, RunError> {
        let file = dir.join(MANIFEST_FILE);
        let text = std::fs::read_to_string(&file).map_err(|e| {
            bad(
                &file,
                format!("cannot read the manifest: {e}"),
                "give the folder a `grainwave sweep ... --slurm --out DIR` wrote",
            )
        })?;
        let m: Manifest = serde_json::from_str(&text).map_err(|e| {
            bad(
                &file,
                format!(
                    "not a sweep manifest: {e} (line {}, column {})",
                    e.line(),
                    e.column()
                ),
                REWRITE,
            )
        })?;
        m.check(&file)?;
        Ok(m)
    }

    /// The structural checks of [`Manifest::read`].
    fn check(&self, file: &Path) -> Result<(), RunError> {
        if self.format != FORMAT || self.version != VERSION {
            return Err(bad(
                file,
                format!(
                    "format `{}` version {} (this grainwave reads `{FORMAT}` version {VERSION})",
                    self.format, self.version
                ),
                REWRITE,
            ));
        }
        if self.axes.is_empty() || self.axes.iter().any(|a| a.values.len() < 2) {
            return Err(bad(
                file,
                "`axes` must hold at least one key with two or more values".into(),
                REWRITE,
            ));
        }
        let expected = grid(&self.axes());
        if expected.len() != self.variants.len() {
            return Err(bad(
                file,
                format!(
                    "{} variants listed, but the axes make {} (edited by hand?)",
                    self.variants.len(),
                    expected.len()
                ),
                REWRITE,
            ));
        }
        for (i, (v, sets)) in self.variants.iter().zip(&expected).enumerate() {
            if v.index != i {
                return Err(bad(
                    file,
                    format!(
                        "variant at position {i} has index {} (indices run 0, 1, 2, ...)",
                        v.index
                    ),
                    REWRITE,
                ));
            }
            if &v.sets != sets {
                return Err(bad(
                    file,
                    format!(
                        "variant {i} has sets {:?} but the axes give {:?} (edited by hand?)",
                        v.sets, sets
                    ),
                    REWRITE,
                ));
            }
            if v.resolved.is_none() == v.error.is_none() {
                return Err(bad(
                    file,
                    format!("variant {i} must have exactly one of `resolved` and `error`"),
                    REWRITE,
                ));
            }
        }
        Ok(())
    }

    /// Writes `DIR/manifest.json` atomically.
    pub fn write(&self, dir: &Path) -> Result<PathBuf, RunError> {
        let file = dir.join(MANIFEST_FILE);
        grainwave_io::json::write_pretty(&file, self)?;
        Ok(file)
    }
}

/// The resolved scenario of one variant, or why its sets are invalid.
fn resolve(path: &str, text: &str, fixed: &[String], sets: &[String]) -> Result<String, RunError> {
    let all: Vec<String> = fixed.iter().chain(sets.iter()).cloned().collect();
    Ok(scenario::load_str(path, text, &all)?.scenario.to_toml())
}
