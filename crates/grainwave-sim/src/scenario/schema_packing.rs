//! The 2-D/3-D vocabulary: `[[species]]`, `[box]`, `[[walls]]`, `[gravity]`, `[particles]`.
use super::values::{AutoOr, named_choice};
use serde::{Deserialize, Serialize};

named_choice!(
    /// `species.shape`
    SpeciesShape { Sphere => "sphere", Cylinder => "cylinder", Disk => "disk" }
);

/// `[[species]]`: a named kind of particle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeciesSection {
    /// name, referenced by particles and state files
    pub name: String,
    /// "sphere", or "cylinder"/"disk" (axis normal to the plane of motion)
    #[serde(default = "sphere")]
    pub shape: SpeciesShape,
    /// material name from `[materials.NAME]` (default: `[material]`)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// radius [m] of particles that do not give their own
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// cylinder / disk length (thickness) [m]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<f64>,
}

fn sphere() -> SpeciesShape {
    SpeciesShape::Sphere
}

/// `[box]`: bounds and periodic axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSection {
    /// lower corner [m] (default: the origin)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lo: Option<Vec<f64>>,
    /// edge lengths [m] (upper corner = lo + size)
    pub size: Vec<f64>,
    /// periodic flag per axis (default: none)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub periodic: Option<Vec<bool>>,
    /// add fixed walls on every non-periodic face of the box
    #[serde(default)]
    pub walls: bool,
}

named_choice!(
    /// `walls.kind`
    WallKind {
        Fixed => "fixed",
        Velocity => "velocity",
        Profile => "profile",
        Sine => "sine",
        Free => "free",
        Servo => "servo",
    }
);

/// `[[walls]]`: a plane wall through `point` with outward `normal`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSection {
    /// name used in outputs (default `walls.N`)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// a point on the plane [m]
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub point: Vec<f64>,
    /// outward unit normal (pointing away from the particles)
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub normal: Vec<f64>,
    /// or: a face of the box ("x_lo", "x_hi", "y_lo", ...), e.g. of a state file's recorded box
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub face: Option<String>,
    /// fixed, velocity, profile, sine, free or servo
    #[serde(default = "fixed")]
    pub kind: WallKind,
    /// wall material name (default: rigid)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// velocity [m/s] (kind = "velocity")
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Vec<f64>>,
    /// rows [t, vx, vy(, vz)] [s, m/s] (kind = "profile")
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<Vec<Vec<f64>>>,
    /// displacement amplitude [m] (kind = "sine")
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    /// frequency [Hz] (kind = "sine")
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
    /// displacement direction (kind = "sine"; default: into the particles, −normal)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<Vec<f64>>,
    /// mass [kg] (kind = "free")
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// extra constant force [N] on a free wall (weights on a top plate)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<Vec<f64>>,
    /// initial speed along the outward normal [m/s] (kind = "free"; negative = moving in)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// kind = "free": starts moving in at √(2gh), as if dropped from this height [m]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drop_height: Option<f64>,
    /// kind = "free": with `drop_height`, a weight of this mass [kg] falls from that height
    /// onto the wall and stays on it (perfectly plastic impact, momentum conserved)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drop_mass: Option<f64>,
    /// servo: target normal force [N]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target_force: Option<f64>,
    /// servo: target pressure [Pa] (with `area`)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target_pressure: Option<f64>,
    /// servo: wall area [m²] for `target_pressure` (2-D: length × particle thickness)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area: Option<f64>,
    /// servo: gain [m/(s·N)] or "auto"
    #[serde(default)]
    pub gain: AutoOr<f64>,
    /// servo: fraction of the force error closed per step with the automatic gain
    #[serde(default = "servo_alpha")]
    pub alpha: f64,
    /// servo: largest speed [m/s]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<f64>,
}

fn fixed() -> WallKind {
    WallKind::Fixed
}

fn servo_alpha() -> f64 {
    0.002
}

/// `[gravity]`: a constant vector or a table in time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GravitySection {
    /// constant acceleration [m/s²]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vector: Option<Vec<f64>>,
    /// rows [t, gx, gy(, gz)] [s, m/s²], linear between rows
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<Vec<Vec<f64>>>,
}

/// One particle of `[[particles.list]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleEntry {
    /// species name (default: the only species)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub species: Option<String>,
    /// position [m]
    pub position: Vec<f64>,
    /// velocity [m/s]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Vec<f64>>,
    /// radius [m] (default: the species radius)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// held fixed
    #[serde(default)]
    pub fixed: bool,
    /// mass [kg] (default: the species' density × volume), e.g. a buried sensor's body
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// the particle's id (default: one past the largest id so far)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<u64>,
}

/// `[particles]`: where the particles come from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ParticlesSection {
    /// a state file (CSV: x, y, z, r, vx, vy, vz, species, id; `.npz`; LAMMPS data), relative
    /// to the scenario; its `id` column gives the particles' ids
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// explicit particles
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub list: Vec<ParticleEntry>,
}

named_choice!(
    /// `contact.tangential`
    TangentialName { None => "none", Mindlin => "mindlin" }
);

/// A list of numbers of the scenario's dimension.
pub fn vector_of<const D: usize>(v: &[f64]) -> Option<[f64; D]> {
    (v.len() == D).then(|| std::array::from_fn(|c| v[c]))
}
