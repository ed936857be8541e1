//! Wave measurement in packings: `[[sensors]]`, `[record]` and `[front]`.
use super::values::named_choice;
use serde::{Deserialize, Serialize};

named_choice!(
    /// `sensors.kind`
    SensorKindName { Accelerometer => "accelerometer", WallForce => "wall_force", Stress => "stress" }
);

/// `[[sensors]]`: a virtual sensor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSection {
    /// channel name
    pub name: String,
    /// "accelerometer", "wall_force" or "stress"
    pub kind: SensorKindName,
    /// accelerometer on one particle: its id (a state file's `id` column, else 0-based in
    /// input order)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub particle: Option<u64>,
    /// accelerometer over a region, or the particle nearest to it: the point [m]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<Vec<f64>>,
    /// accelerometer over the particles within this radius of `position` [m] (mass-weighted mean)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// measured component (accelerometer; stress σ_aa), a unit vector; stress default: the pressure
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<Vec<f64>>,
    /// wall force: the wall's name
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall: Option<String>,
    /// stress: lower corner of the region [m]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lo: Option<Vec<f64>>,
    /// stress: upper corner of the region [m]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hi: Option<Vec<f64>>,
    /// stress in 2-D: out-of-plane thickness of the volume [m] (default: the particles' mean thickness)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness: Option<f64>,
    /// sampling rate [Hz] (default: `record.rate`); a sensor with its own rate gets its own record
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
    /// sensitivity [V/(unit)]: the record holds volts (value × sensitivity), as a real sensor's
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensitivity: Option<f64>,
}

named_choice!(
    /// `record.slope`
    SlopeName { Rising => "rising", Falling => "falling", Either => "either" }
);

/// `[record]`: how sensor records are acquired (as the PicoScope of the thesis did).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordSection {
    /// acquisition rate [Hz]
    #[serde(default = "mhz")]
    pub rate: f64,
    /// trigger channel (default: the first sensor)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trigger_channel: Option<String>,
    /// trigger level in the channel's unit; "auto" = 1 % of its largest excursion
    #[serde(default)]
    pub trigger_level: super::values::AutoOr<f64>,
    /// "rising", "falling" or "either"
    #[serde(default = "rising")]
    pub slope: SlopeName,
    /// samples kept before the trigger
    #[serde(default = "pre")]
    pub pre_samples: usize,
    /// samples kept from the trigger on (the record is cut short when the run ends first)
    #[serde(default = "post")]
    pub post_samples: usize,
    /// also write the PicoScope-layout CSV
    #[serde(default = "yes")]
    pub csv: bool,
}

impl Default for RecordSection {
    fn default() -> Self {
        RecordSection {
            rate: mhz(),
            trigger_channel: None,
            trigger_level: super::values::AutoOr::Auto,
            slope: SlopeName::Rising,
            pre_samples: pre(),
            post_samples: post(),
            csv: true,
        }
    }
}

fn mhz() -> f64 {
    1e6
}
fn rising() -> SlopeName {
    SlopeName::Rising
}
fn pre() -> usize {
    5000
}
fn post() -> usize {
    20000
}
fn yes() -> bool {
    true
}

named_choice!(
    /// `front.quantity`
    FrontQuantity { Speed => "speed", Stress => "stress" }
);

named_choice!(
    /// `front.method`
    FrontMethod { Auto => "auto", Peak => "peak", Arrival => "arrival" }
);

/// `[front]`: slabs at increasing distance from a source plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrontSection {
    /// the source: a wall's name (the slabs start at its initial plane and run inward)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall: Option<String>,
    /// or a point of the source plane [m]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<Vec<f64>>,
    /// propagation direction (with `origin`)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<Vec<f64>>,
    /// distance of the first slab from the source [m]
    #[serde(default)]
    pub first: f64,
    /// slab width [m] (default: two mean particle diameters)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
    /// number of slabs (default: as many as fit in the box)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slabs: Option<usize>,
    /// "speed" (mean |v|) or "stress" (σ along the direction)
    #[serde(default = "speed")]
    pub quantity: FrontQuantity,
    /// sampling rate [Hz] (default: 200 samples per contact time)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
    /// arrival: the change exceeds this fraction of the excitation speed (speed) or of the
    /// largest slab change (stress)
    #[serde(default = "thr")]
    pub threshold: f64,
    /// the times the speed is fitted to: "peak" (first peaks), "arrival" (threshold
    /// crossings) or "auto" (peaks when they line up, else arrivals)
    #[serde(default = "auto_method")]
    pub method: FrontMethod,
    /// [near, far) distances [m] of the slabs the speed is fitted over (default: all)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window: Option<[f64; 2]>,
    /// the packing's measured stress–strain curve (CSV of a strain_curve preparation step),
    /// or "auto" (the report folder of `particles.file`): Rankine–Hugoniot theory for a piston
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stress_strain: Option<String>,
}

fn speed() -> FrontQuantity {
    FrontQuantity::Speed
}
fn auto_method() -> FrontMethod {
    FrontMethod::Auto
}
fn thr() -> f64 {
    0.01
}
