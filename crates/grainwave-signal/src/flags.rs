//! The quality flags of a record (`results.csv`'s `flags` column).
use serde::Serialize;

/// A quality flag of a record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Flag {
    /// channel A clipped (over-range marks in the file, or a flat top at the extreme value)
    SaturatedA,
    /// channel B clipped
    SaturatedB,
    /// no clear arrival on A (no pulse above the noise, or the picker found none)
    NoArrivalA,
    /// no clear arrival on B
    NoArrivalB,
    /// B arrives before A
    NegativeTof,
    /// B and A arrive at the same time (speed undefined)
    ZeroTof,
}

impl Flag {
    /// Name written in `results.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Flag::SaturatedA => "saturated_a",
            Flag::SaturatedB => "saturated_b",
            Flag::NoArrivalA => "no_arrival_a",
            Flag::NoArrivalB => "no_arrival_b",
            Flag::NegativeTof => "negative_tof",
            Flag::ZeroTof => "zero_tof",
        }
    }

    /// Parses a name written by [`Flag::name`].
    pub fn parse(s: &str) -> Option<Flag> {
        [
            Flag::SaturatedA,
            Flag::SaturatedB,
            Flag::NoArrivalA,
            Flag::NoArrivalB,
            Flag::NegativeTof,
            Flag::ZeroTof,
        ]
        .into_iter()
        .find(|f| f.name() == s)
    }
}
