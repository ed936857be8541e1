//! The preparation vocabulary: `[prepare]` with `[prepare.lattice]` or `[prepare.mixture]`
//! (where the particles come from) and `[[prepare.steps]]` (what is done to them before the
//! state is written or the wave is launched). Converted by [`super::prepare`].
use super::values::named_choice;
use serde::{Deserialize, Serialize};

named_choice!(
    /// `prepare.lattice.kind`
    LatticeName {
        Chain => "chain",
        Square => "square",
        Hexagonal => "hexagonal",
        SimpleCubic => "simple-cubic",
        Fcc => "fcc",
    }
);

named_choice!(
    /// `prepare.mixture.basis`
    BasisName { Number => "number", Volume => "volume", Area => "area" }
);

named_choice!(
    /// `prepare.steps.kind`
    StepKind {
        Deposit => "deposit",
        Minimize => "minimize",
        Compress => "compress",
        Tap => "tap",
        Cycle => "cycle",
        StrainCurve => "strain_curve",
    }
);

named_choice!(
    /// `prepare.steps.deformation`
    DeformationName { Isotropic => "isotropic", X => "x", Y => "y", Z => "z" }
);

/// `[prepare]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct PrepareSection {
    /// seed of the preparation's random choices (default: `simulation.seed`)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// a lattice of one species
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lattice: Option<LatticeSection>,
    /// a random mixture placed without overlap
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mixture: Option<MixtureSection>,
    /// the protocol, in order
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub steps: Vec<StepSection>,
}

/// `[prepare.lattice]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatticeSection {
    /// chain, square, hexagonal, simple-cubic or fcc
    pub kind: LatticeName,
    /// species name (default: the only species)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub species: Option<String>,
    /// particle radius [m] (default: the species radius)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// nearest-neighbour distance [m] (default: one diameter, touching)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
    /// repeats per axis (default: as many as fit in the box)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub counts: Option<Vec<usize>>,
    /// first site [m] (default: box lo + radius on walled axes, box lo + spacing/2 on periodic ones)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<Vec<f64>>,
    /// uniform random displacement of each coordinate within ± jitter [m]
    #[serde(default)]
    pub jitter: f64,
}

/// `[[prepare.mixture.components]]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComponentSection {
    /// species name (default: the only species)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub species: Option<String>,
    /// one radius [m] (default: the species radius)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// uniform radii: smallest [m]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_min: Option<f64>,
    /// uniform radii: largest [m]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_max: Option<f64>,
    /// normal radii: mean [m]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_mean: Option<f64>,
    /// normal radii: standard deviation [m]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_std: Option<f64>,
    /// share of the basis (normalised over the components)
    #[serde(default = "one")]
    pub fraction: f64,
}

fn one() -> f64 {
    1.0
}

/// `[prepare.mixture]`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MixtureSection {
    /// what the fractions share: number, volume or area
    #[serde(default = "number")]
    pub basis: BasisName,
    /// total number of particles
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<usize>,
    /// or: fill this fraction of the region
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub packing_fraction: Option<f64>,
    /// region lower corner [m] (default: the box)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lo: Option<Vec<f64>>,
    /// region upper corner [m] (default: the box)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hi: Option<Vec<f64>>,
    /// smallest surface gap between particles [m]
    #[serde(default)]
    pub gap: f64,
    /// tries per particle before the placement gives up
    #[serde(default = "attempts")]
    pub max_attempts: usize,
    /// the components
    pub components: Vec<ComponentSection>,
}

fn number() -> BasisName {
    BasisName::Number
}

fn attempts() -> usize {
    10_000
}

/// `[[prepare.steps]]`: one protocol step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepSection {
    /// deposit, minimize, compress, tap, cycle or strain_curve
    pub kind: StepKind,
    /// deposit/tap: at rest when KE/N < threshold · m̄|g|d̄
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threshold: Option<f64>,
    /// deposit/tap/servo walls: Cundall damping α in [0, 1)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
    /// deposit/tap/servo walls: give up after this simulated time [s]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_time: Option<f64>,
    /// compress: target pressure [Pa] (σ_aa for a uniaxial deformation); cycle with walls: the loaded pressure
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure: Option<f64>,
    /// compress: target pressure as p/E* (the species' effective modulus)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reduced_pressure: Option<f64>,
    /// compress: target packing fraction
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub packing_fraction: Option<f64>,
    /// compress/cycle: isotropic, or the one axis x, y, z
    #[serde(default = "isotropic")]
    pub deformation: DeformationName,
    /// compress: relative pressure tolerance
    #[serde(default = "percent")]
    pub tolerance: f64,
    /// minimize/compress/cycle: FIRE stops when max |F_i| ≤ force_tolerance × ⟨f⟩
    #[serde(default = "force_tol")]
    pub force_tolerance: f64,
    /// minimize/compress/cycle: FIRE step limit
    #[serde(default = "fire_steps")]
    pub max_steps: u64,
    /// compress/cycle: servo walls (names) that do the compressing instead of an affine rescaling
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub walls: Vec<String>,
    /// tap: number of taps
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub taps: Option<usize>,
    /// tap: kick speed against gravity [m/s]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// cycle: number of load cycles
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cycles: Option<usize>,
    /// cycle (affine): volumetric strain ΔV/V of each cycle
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strain: Option<f64>,
    /// cycle with walls: the unloaded pressure [Pa]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub low_pressure: Option<f64>,
    /// strain_curve: the compressive strains ε = 1 − L/L⁰ to measure σ_aa at
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strains: Option<Vec<f64>>,
    /// strain_curve: or [first, last] strains, spaced logarithmically over `points`
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strain_range: Option<Vec<f64>>,
    /// strain_curve: number of strains in `strain_range`
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<usize>,
}

fn isotropic() -> DeformationName {
    DeformationName::Isotropic
}

fn percent() -> f64 {
    0.01
}

fn force_tol() -> f64 {
    1e-4
}

fn fire_steps() -> u64 {
    2_000_000
}
