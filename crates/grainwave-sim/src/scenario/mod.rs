//! Scenario files: TOML with every key documented, `--set` overrides, and errors that name
//! the file, line and key.
//!
//! [`load`] reads a file, applies overrides, deserialises into [`Scenario`] and validates it
//! as a whole. [`Scenario::to_toml`] writes the resolved scenario (every default filled in).

pub mod built;
pub mod chain;
pub mod contact;
pub mod error;
mod ids;
pub mod keys;
pub mod locate;
pub mod overrides;
pub mod packing;
mod packing_box;
mod packing_particles;
mod packing_species;
mod packing_walls;
pub mod physics;
pub mod prepare;
mod prepare_plan;
pub mod schema;
pub mod schema_packing;
pub mod schema_prepare;
pub mod schema_waves;
pub mod values;

pub use error::ScenarioError;
pub use overrides::Override;
pub use schema::Scenario;

use std::path::Path;

/// A scenario with where it came from, for error messages.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// the scenario after defaults and overrides
    pub scenario: Scenario,
    /// file name used in messages
    pub name: String,
    /// the file text
    pub text: String,
    /// the overrides applied
    pub overrides: Vec<Override>,
    /// notes for the console (e.g. "--set piston.velocity replaced [striker]")
    pub notes: Vec<String>,
    /// the chain spec or packing [`validate`] built, for the run to take ([`built`])
    pub built: built::BuildCache,
}

impl Loaded {
    /// The folder relative file names in the scenario are resolved against.
    pub fn base_dir(&self) -> std::path::PathBuf {
        std::path::Path::new(&self.name)
            .parent()
            .map(|p| p.to_path_buf())
            .unwrap_or_else(|| ".".into())
    }

    /// An error about `key`, located in the file or in the `--set` that set it.
    pub fn error_at(&self, key: &str, message: impl Into<String>) -> ScenarioError {
        let message = message.into();
        if let Some(o) = self.overrides.iter().rev().find(|o| {
            key == o.key || key.starts_with(&format!("{}.", o.key)) || o.key.starts_with(&format!("{key}."))
        }) {
            return ScenarioError::in_set(&o.raw, Some(key.to_string()), message);
        }
        ScenarioError::in_file(
            &self.name,
            &self.text,
            locate::span_of(&self.text, key),
            Some(key.to_string()),
            message,
        )
    }
}

/// Reads and resolves a scenario file with `--set` overrides (`KEY=VALUE` strings).
pub fn load(path: &Path, sets: &[String]) -> Result<Loaded, ScenarioError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| {
        ScenarioError::in_file(&name, "", None, None, format!("cannot read the scenario: {e}"))
            .with_help("check the path; scenarios are TOML files such as examples/thesis/hertz_chain.toml")
    })?;
    load_str(&name, &text, sets)
}

/// Like [`load`], from text.
pub fn load_str(name: &str, text: &str, sets: &[String]) -> Result<Loaded, ScenarioError> {
    let mut table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        ScenarioError::in_file(
            name,
            text,
            e.span(),
            None,
            format!("not valid TOML: {}", e.message()),
        )
    })?;
    // the file alone: errors point into it
    let de = toml::Deserializer::parse(text)
        .map_err(|e| ScenarioError::in_file(name, text, e.span(), None, e.message().to_string()))?;
    let _file_only: Scenario = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let span = inner.span().or_else(|| locate::span_of(text, &path));
        ScenarioError::in_file(name, text, span, Some(path), clean(inner.message()))
    })?;
    let overrides: Vec<Override> = sets
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<_, _>>()?;
    let mut notes = Vec::new();
    for o in &overrides {
        for (mine, other) in [("striker", "piston"), ("piston", "striker")] {
            if o.key.split('.').next() == Some(mine) && table.contains_key(other) {
                table.remove(other);
                notes.push(format!("--set {} replaces [{other}] with [{mine}]", o.raw));
            }
        }
        overrides::apply(&mut table, o)?;
    }
    let scenario: Scenario = serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        let path = e.path().to_string();
        let message = clean(&e.into_inner().to_string());
        match overrides
            .iter()
            .rev()
            .find(|o| path.starts_with(&o.key) || o.key.starts_with(&path))
        {
            Some(o) => ScenarioError::in_set(&o.raw, Some(path), message),
            None => ScenarioError::in_file(name, text, locate::span_of(text, &path), Some(path), message),
        }
    })?;
    let loaded = Loaded {
        scenario,
        name: name.to_string(),
        text: text.to_string(),
        overrides,
        notes,
        built: Default::default(),
    };
    validate(&loaded)?;
    Ok(loaded)
}

fn clean(msg: &str) -> String {
    msg.trim().trim_end_matches('\n').replace('\n', " ")
}

/// Checks the scenario as a whole (ranges and combinations).
pub fn validate(l: &Loaded) -> Result<(), ScenarioError> {
    let s = &l.scenario;
    let sim = &s.simulation;
    if !(1..=3).contains(&sim.dimension) {
        return Err(l.error_at(
            "simulation.dimension",
            format!("{}; it must be 1 (chains), 2 or 3", sim.dimension),
        ));
    }
    if let Some(dt) = sim.timestep.value()
        && !(dt.is_finite() && dt > 0.0)
    {
        return Err(l.error_at(
            "simulation.timestep",
            format!("{dt} s; it must be a finite number > 0, or \"auto\""),
        ));
    }
    if !(sim.timestep_divisor.is_finite() && sim.timestep_divisor >= 5.0) {
        return Err(l.error_at(
            "simulation.timestep_divisor",
            format!(
                "{}; it must be ≥ 5 (50 is the default, 1000 for precise energies)",
                sim.timestep_divisor
            ),
        ));
    }
    if let Some(t) = sim.duration.value()
        && !(t.is_finite() && t > 0.0)
    {
        return Err(l.error_at(
            "simulation.duration",
            format!("{t} s; it must be a finite number > 0, or \"auto\""),
        ));
    }
    let thr = s.measure.arrival_threshold;
    if !(thr.is_finite() && thr > 0.0 && thr < 1.0) {
        return Err(l.error_at(
            "measure.arrival_threshold",
            format!("{thr}; it must lie in (0, 1)"),
        ));
    }
    let fl = s.measure.front_level;
    if !(fl.is_finite() && fl > 0.0 && fl <= 1.0) {
        return Err(l.error_at("measure.front_level", format!("{fl}; it must lie in (0, 1]")));
    }
    if let Some(dt) = s.output.interval.value()
        && !(dt.is_finite() && dt > 0.0)
    {
        return Err(l.error_at("output.interval", format!("{dt} s; it must be > 0, or \"auto\"")));
    }
    if s.output.frames < 2 {
        return Err(l.error_at(
            "output.frames",
            format!("{}; at least 2 samples", s.output.frames),
        ));
    }
    for (name, m) in s
        .material
        .iter()
        .map(|m| ("material".to_string(), m))
        .chain(s.materials.iter().map(|(k, m)| (format!("materials.{k}"), m)))
    {
        chain::material(m).validate(&name).map_err(|e| dem_error(l, e))?;
    }
    if sim.dimension == 1 {
        validate_chain(l)
    } else {
        validate_packing(l)
    }
}

fn validate_chain(l: &Loaded) -> Result<(), ScenarioError> {
    let s = &l.scenario;
    for (present, key) in [
        (!s.species.is_empty(), "species"),
        (s.simbox.is_some(), "box"),
        (!s.walls.is_empty(), "walls"),
        (s.particles.is_some(), "particles"),
        (s.gravity.is_some(), "gravity"),
        (s.prepare.is_some(), "prepare"),
        (!s.sensors.is_empty(), "sensors"),
        (s.front.is_some(), "front"),
        (s.record.is_some(), "record"),
    ] {
        if present {
            return Err(l.error_at(
                key,
                format!(
                    "[{key}] belongs to 2-D/3-D scenarios; a chain (dimension = 1) is described by [chain]"
                ),
            ));
        }
    }
    if s.contact.tangential != schema_packing::TangentialName::None || s.contact.rolling != 0.0 {
        return Err(l.error_at(
            "contact.tangential",
            "a 1-D chain has no tangential direction: friction and rolling need dimension 2 or 3",
        ));
    }
    if s.simulation.numerical_damping != 0.0 {
        return Err(l.error_at(
            "simulation.numerical_damping",
            "numerical (Cundall) damping absorbs waves: a run that measures a wave refuses it (use it in preparation runs)",
        ));
    }
    if s.striker.is_some() && s.piston.is_some() {
        return Err(l.error_at("piston", "[striker] and [piston] are alternatives: keep one"));
    }
    if s.striker.is_none() && s.piston.is_none() {
        return Err(l.error_at(
            "striker",
            "the scenario needs an excitation: a [striker] or a [piston] section",
        ));
    }
    if s.chain.is_none() {
        return Err(l.error_at("chain", "the scenario needs a [chain] section"));
    }
    let spec = chain::to_chain_spec(l)?;
    if let Some([a, b]) = s.measure.window.value() {
        let n = spec.count();
        if a >= b || b > n {
            return Err(l.error_at(
                "measure.window",
                format!("[{a}, {b}) is not a bead range of this chain of {n} beads: need first < end ≤ {n}"),
            ));
        }
    }
    l.built.keep(&l.base_dir(), spec);
    Ok(())
}

fn validate_packing(l: &Loaded) -> Result<(), ScenarioError> {
    let s = &l.scenario;
    for (present, key, what) in [
        (
            s.chain.is_some(),
            "chain",
            "[chain] describes 1-D chains (dimension = 1)",
        ),
        (
            s.striker.is_some(),
            "striker",
            "[striker] strikes bead 0 of a chain; in 2-D/3-D drive a wall ([[walls]] kind = \"velocity\", \"free\" with drop_height, ...)",
        ),
        (
            s.piston.is_some(),
            "piston",
            "[piston] drives a chain; in 2-D/3-D use a [[walls]] entry with kind = \"velocity\"",
        ),
    ] {
        if present {
            return Err(l.error_at(key, what.to_string()));
        }
    }
    let base = l.base_dir();
    match s.simulation.dimension {
        2 => packing::to_packing::<2>(l, &base).map(|p| l.built.keep(&base, p)),
        _ => packing::to_packing::<3>(l, &base).map(|p| l.built.keep(&base, p)),
    }
}

/// Maps an engine error naming a key to a scenario error at that key.
pub fn dem_error(l: &Loaded, e: grainwave_dem::DemError) -> ScenarioError {
    match e {
        grainwave_dem::DemError::Invalid { what, message } => l.error_at(&what, message),
        other => ScenarioError::in_file(&l.name, &l.text, None, None, other.to_string()),
    }
}

impl Scenario {
    /// The scenario as TOML, with every default filled in.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_else(|e| format!("# could not serialise the scenario: {e}\n"))
    }
}
