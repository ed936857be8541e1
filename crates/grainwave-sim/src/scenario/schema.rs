//! The scenario vocabulary: one struct per TOML section. Every field documents its unit
//! and default; `docs/scenario.md` is generated from [`super::keys::KEYS`] and a test keeps
//! the two in step with these structs.
use super::schema_packing::*;
use super::values::{AutoOr, OneOrMany, named_choice};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A whole scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// `[simulation]`: integration settings
    #[serde(default)]
    pub simulation: Simulation,
    /// `[material]`: the material when there is only one
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<MaterialSpec>,
    /// `[materials.NAME]`: named materials
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub materials: BTreeMap<String, MaterialSpec>,
    /// `[chain]`: a 1-D chain of beads
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chain: Option<ChainSection>,
    /// `[contact]`: contact law
    #[serde(default)]
    pub contact: ContactSection,
    /// `[striker]`: bead 0 struck (alternative to `[piston]`)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub striker: Option<StrikerSection>,
    /// `[piston]`: left wall driven into the chain (alternative to `[striker]`)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub piston: Option<PistonSection>,
    /// `[measure]`: wave measurement
    #[serde(default)]
    pub measure: MeasureSection,
    /// `[output]`: what is written
    #[serde(default)]
    pub output: OutputSection,
    /// `[[species]]`: kinds of particles (2-D/3-D)
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub species: Vec<SpeciesSection>,
    /// `[box]`: bounds and periodic axes (2-D/3-D)
    #[serde(rename = "box", default, skip_serializing_if = "Option::is_none")]
    pub simbox: Option<BoxSection>,
    /// `[[walls]]`: plane walls (2-D/3-D)
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub walls: Vec<WallSection>,
    /// `[gravity]`
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<GravitySection>,
    /// `[particles]`: a state file or explicit particles (2-D/3-D)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub particles: Option<ParticlesSection>,
    /// `[prepare]`: generated particles and a preparation protocol (2-D/3-D)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prepare: Option<super::schema_prepare::PrepareSection>,
    /// `[[sensors]]`: virtual sensors (2-D/3-D)
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sensors: Vec<super::schema_waves::SensorSection>,
    /// `[record]`: acquisition of the sensor records
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub record: Option<super::schema_waves::RecordSection>,
    /// `[front]`: wave fronts by slabs (2-D/3-D)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub front: Option<super::schema_waves::FrontSection>,
}

named_choice!(
    /// `simulation.integrator`
    IntegratorName { VelocityVerlet => "velocity-verlet", Euler => "euler" }
);

/// `[simulation]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// spatial dimension: 1 (chains), 2 (disks and spheres in a plane) or 3
    #[serde(default = "one")]
    pub dimension: u8,
    /// integrator
    #[serde(default = "default_integrator")]
    pub integrator: IntegratorName,
    /// time step [s], or "auto"
    #[serde(default)]
    pub timestep: AutoOr<f64>,
    /// the automatic step is the shorter time scale divided by this
    #[serde(default = "fifty")]
    pub timestep_divisor: f64,
    /// simulated time [s]; "auto" = until the wave has crossed the chain and a margin
    #[serde(default)]
    pub duration: AutoOr<f64>,
    /// seed of every random choice
    #[serde(default)]
    pub seed: u64,
    /// Cundall's local damping α in [0, 1): preparation runs only (it absorbs waves)
    #[serde(default)]
    pub numerical_damping: f64,
}

impl Default for Simulation {
    fn default() -> Self {
        Simulation {
            dimension: 1,
            integrator: IntegratorName::VelocityVerlet,
            timestep: AutoOr::Auto,
            timestep_divisor: 50.0,
            duration: AutoOr::Auto,
            seed: 0,
            numerical_damping: 0.0,
        }
    }
}

/// A material: `[material]` or `[materials.NAME]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Young's modulus E [Pa]
    pub young_modulus: f64,
    /// Poisson ratio ν, in (−1, 0.5]
    pub poisson_ratio: f64,
    /// density ρ [kg/m³]
    pub density: f64,
}

named_choice!(
    /// `chain.shape`
    ShapeName { Sphere => "sphere", Cylinder => "cylinder" }
);

named_choice!(
    /// `chain.left_wall`, `chain.right_wall`
    WallChoice { Auto => "auto", None => "none", Fixed => "fixed" }
);

named_choice!(
    /// `chain.gap.distribution`
    Distribution { Uniform => "uniform", Normal => "normal" }
);

/// `chain.gap`: one value, one per pair, or a random spread.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum GapSpec {
    /// the same gap for every pair [m]
    One(f64),
    /// one gap per neighbour pair [m]
    Many(Vec<f64>),
    /// random gaps
    Random(RandomGap),
}

impl<'de> Deserialize<'de> for GapSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        match toml::Value::deserialize(d)? {
            toml::Value::Float(v) => Ok(GapSpec::One(v)),
            toml::Value::Integer(v) => Ok(GapSpec::One(v as f64)),
            toml::Value::Array(a) => a
                .into_iter()
                .enumerate()
                .map(|(i, v)| match v {
                    toml::Value::Float(x) => Ok(x),
                    toml::Value::Integer(x) => Ok(x as f64),
                    other => Err(D::Error::custom(format!(
                        "gap list entry {i}: expected a number in m, found {other}"
                    ))),
                })
                .collect::<Result<Vec<f64>, _>>()
                .map(GapSpec::Many),
            t @ toml::Value::Table(_) => RandomGap::deserialize(t)
                .map(GapSpec::Random)
                .map_err(D::Error::custom),
            other => Err(D::Error::custom(format!(
                "expected a gap in m, a list with one gap per pair, or {{ mean, spread, distribution, seed }}; found {other}"
            ))),
        }
    }
}

impl Default for GapSpec {
    fn default() -> Self {
        GapSpec::One(0.0)
    }
}

/// A random gap per pair: `{ mean = 1e-4, spread = 2e-5, distribution = "uniform", seed = 1 }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomGap {
    /// mean gap [m]
    pub mean: f64,
    /// half-width (uniform) or standard deviation (normal) [m]
    pub spread: f64,
    /// "uniform" or "normal"
    #[serde(default = "default_distribution")]
    pub distribution: Distribution,
    /// seed (default: simulation.seed)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

/// `chain.dimer`: every odd bead (1, 3, 5, …) differs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DimerSpec {
    /// radius of the odd beads [m]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// material name of the odd beads
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// mass of the odd beads [kg]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
}

/// `[chain]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainSection {
    /// number of beads
    pub count: usize,
    /// "sphere" or "cylinder" (a disk of length `length` in line contact)
    #[serde(default = "default_shape")]
    pub shape: ShapeName,
    /// bead radius [m], or a list with one radius per bead
    pub radius: OneOrMany<f64>,
    /// cylinder length [m] (cylinders only)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<f64>,
    /// surface-to-surface gap d [m] (negative = initial overlap): a number, a list per pair,
    /// or `{ mean, spread, distribution, seed }`
    #[serde(default)]
    pub gap: GapSpec,
    /// static force F₀ pressing the chain together [N]
    #[serde(default)]
    pub precompression: f64,
    /// "auto" (fixed when the chain starts compressed, else none), "none" or "fixed"
    #[serde(default = "default_wall")]
    pub left_wall: WallChoice,
    /// like `left_wall`
    #[serde(default = "default_wall")]
    pub right_wall: WallChoice,
    /// material name(s) from `[materials.NAME]`: one, or a list per bead (default: `[material]`)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<OneOrMany<String>>,
    /// wall material name (default: rigid walls)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_material: Option<String>,
    /// mass per bead [kg] overriding shape and density: one value or a list per bead
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<OneOrMany<f64>>,
    /// tapered chain: radius of bead i is radius·taper^i
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub taper: Option<f64>,
    /// dimer chain: the odd beads' radius, material or mass
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dimer: Option<DimerSpec>,
}

/// `contact.model`: the name of a law in grainwave-dem's registry
/// ([`grainwave_dem::contact::registry::LAWS`]), so that a new law needs no change here.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelName(&'static str);

impl ModelName {
    /// The Hertz law, the default.
    pub const HERTZ: ModelName = ModelName("hertz");

    /// The law called `name`, if the registry has it.
    pub fn from_name(name: &str) -> Option<ModelName> {
        grainwave_dem::contact::registry::by_name(name).map(|e| ModelName(e.name))
    }

    /// The scenario name.
    pub fn name(&self) -> &'static str {
        self.0
    }

    /// The law's registry entry.
    pub fn entry(&self) -> &'static grainwave_dem::contact::registry::Entry {
        grainwave_dem::contact::registry::by_name(self.0).expect("a ModelName is a registered law")
    }
}

impl Serialize for ModelName {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.0)
    }
}

impl<'de> Deserialize<'de> for ModelName {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        ModelName::from_name(&s).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "unknown value \"{s}\"; valid: {}",
                grainwave_dem::contact::registry::names()
                    .iter()
                    .map(|n| format!("\"{n}\""))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })
    }
}

/// `contact.stiffness`: "material" or a pair stiffness [N/m].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum StiffnessSpec {
    /// from the material (cylinders: k = πE*L/4)
    #[default]
    Material,
    /// pair stiffness [N/m]
    Value(f64),
}

impl Serialize for StiffnessSpec {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            StiffnessSpec::Material => s.serialize_str("material"),
            StiffnessSpec::Value(v) => s.serialize_f64(*v),
        }
    }
}

impl<'de> Deserialize<'de> for StiffnessSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match toml::Value::deserialize(d)? {
            toml::Value::String(s) if s == "material" => Ok(StiffnessSpec::Material),
            toml::Value::Float(v) => Ok(StiffnessSpec::Value(v)),
            toml::Value::Integer(v) => Ok(StiffnessSpec::Value(v as f64)),
            other => Err(serde::de::Error::custom(format!(
                "expected \"material\" or a pair stiffness in N/m, found {other}"
            ))),
        }
    }
}

/// `[contact]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSection {
    /// "hertz", "hertz-cylinder-log", "linear" or "power-law"
    #[serde(default = "default_model")]
    pub model: ModelName,
    /// linear law: "material" (cylinders) or a pair stiffness [N/m]; power law: k [N/mⁿ]
    #[serde(default)]
    pub stiffness: StiffnessSpec,
    /// power law: the exponent n of F = kδⁿ (1 ≤ n ≤ 4)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exponent: Option<f64>,
    /// restitution coefficient e in (0, 1]; 1 = elastic
    #[serde(default = "one_f")]
    pub restitution: f64,
    /// tangential law: "none" or "mindlin" (2-D/3-D)
    #[serde(default = "no_tangential")]
    pub tangential: TangentialName,
    /// Coulomb friction coefficient μ ≥ 0
    #[serde(default)]
    pub friction: f64,
    /// tangential dashpot as a fraction of the normal one
    #[serde(default)]
    pub tangential_damping: f64,
    /// rolling resistance coefficient μ_r ≥ 0 (0 = none)
    #[serde(default)]
    pub rolling: f64,
    /// regularisation speed of the rolling torque [rad/s]
    #[serde(default = "one_f")]
    pub rolling_omega0: f64,
    /// lever arm of the rotational relative velocity: "contact_point" (R − δ/2) or "radius"
    /// (R, as LAMMPS's pair granular)
    #[serde(default)]
    pub velocity_arm: grainwave_dem::contact::tangential::VelocityArm,
    /// how the restitution becomes the dashpot coefficient: "calibrated" (the rebound has e)
    /// or "lammps_tsuji" (LAMMPS's `damping tsuji` α(e), and its sliding rule)
    #[serde(default)]
    pub damping_rule: grainwave_dem::contact::damping::DampingRule,
}

fn no_tangential() -> TangentialName {
    TangentialName::None
}

impl Default for ContactSection {
    fn default() -> Self {
        ContactSection {
            model: ModelName::HERTZ,
            stiffness: StiffnessSpec::Material,
            exponent: None,
            restitution: 1.0,
            tangential: TangentialName::None,
            friction: 0.0,
            tangential_damping: 0.0,
            rolling: 0.0,
            rolling_omega0: 1.0,
            velocity_arm: Default::default(),
            damping_rule: Default::default(),
        }
    }
}

/// `striker.mass`: "bead" or a mass [kg].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum StrikerMass {
    /// bead 0 keeps its own mass
    #[default]
    Bead,
    /// bead 0 gets this mass [kg]
    Value(f64),
}

impl Serialize for StrikerMass {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            StrikerMass::Bead => s.serialize_str("bead"),
            StrikerMass::Value(v) => s.serialize_f64(*v),
        }
    }
}

impl<'de> Deserialize<'de> for StrikerMass {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match toml::Value::deserialize(d)? {
            toml::Value::String(s) if s == "bead" => Ok(StrikerMass::Bead),
            toml::Value::Float(v) => Ok(StrikerMass::Value(v)),
            toml::Value::Integer(v) => Ok(StrikerMass::Value(v as f64)),
            other => Err(serde::de::Error::custom(format!(
                "expected \"bead\" or a mass in kg, found {other}"
            ))),
        }
    }
}

/// `[striker]`
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrikerSection {
    /// initial speed of bead 0 towards the chain [m/s]
    pub velocity: f64,
    /// "bead" or the striker's mass [kg]
    #[serde(default)]
    pub mass: StrikerMass,
}

/// `[piston]`
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PistonSection {
    /// piston speed into the chain [m/s]
    pub velocity: f64,
}

/// `[measure]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasureSection {
    /// [first, end): 0-based bead indices, end exclusive; "auto" = from 20 beads after the
    /// impact to 10 before the far end (shorter chains: the middle half)
    #[serde(default)]
    pub window: AutoOr<[usize; 2]>,
    /// arrival = first time |v| exceeds this fraction of the excitation speed
    #[serde(default = "default_threshold")]
    pub arrival_threshold: f64,
    /// monotone fronts (shocks): speed from the crossings of this fraction of the excitation speed
    #[serde(default = "half")]
    pub front_level: f64,
}

impl Default for MeasureSection {
    fn default() -> Self {
        MeasureSection {
            window: AutoOr::Auto,
            arrival_threshold: 0.01,
            front_level: 0.5,
        }
    }
}

/// `[output]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// sampling interval of the time series [s]; "auto" = about `frames` samples over the run
    #[serde(default)]
    pub interval: AutoOr<f64>,
    /// number of time-series samples when `interval` is "auto"
    #[serde(default = "default_frames")]
    pub frames: usize,
    /// write ParaView frames (`.pvd` + `.vtp`)
    #[serde(default = "yes")]
    pub vtk: bool,
    /// most ParaView frames written (evenly spaced over the samples)
    #[serde(default = "default_vtk_frames")]
    pub vtk_frames: usize,
    /// write the time series as CSV too: "auto" = when particles × samples ≤ 200,000
    #[serde(default)]
    pub csv: AutoOr<bool>,
    /// write plots (PNG and SVG)
    #[serde(default = "yes")]
    pub plots: bool,
    /// bead indices whose velocity profiles are plotted; "auto" = five across the window
    #[serde(default)]
    pub profiles: AutoOr<Vec<usize>>,
    /// write the force network (2-D/3-D) at `vtk_frames` frames: CSV per frame and VTK lines
    #[serde(default)]
    pub network: bool,
}

impl Default for OutputSection {
    fn default() -> Self {
        OutputSection {
            interval: AutoOr::Auto,
            frames: default_frames(),
            vtk: true,
            vtk_frames: default_vtk_frames(),
            csv: AutoOr::Auto,
            plots: true,
            profiles: AutoOr::Auto,
            network: false,
        }
    }
}

fn one() -> u8 {
    1
}
fn one_f() -> f64 {
    1.0
}
fn fifty() -> f64 {
    50.0
}
fn half() -> f64 {
    0.5
}
fn yes() -> bool {
    true
}
fn default_integrator() -> IntegratorName {
    IntegratorName::VelocityVerlet
}
fn default_shape() -> ShapeName {
    ShapeName::Sphere
}
fn default_wall() -> WallChoice {
    WallChoice::Auto
}
fn default_distribution() -> Distribution {
    Distribution::Uniform
}
fn default_model() -> ModelName {
    ModelName::HERTZ
}
fn default_threshold() -> f64 {
    0.01
}
fn default_frames() -> usize {
    2000
}
fn default_vtk_frames() -> usize {
    200
}
