//! Radius distributions of the particles a preparation places [m].
use super::random::{PrepRng, normal, uniform};
use crate::DemError;

/// A radius distribution [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RadiusDist {
    /// one radius
    Fixed(f64),
    /// uniform in [min, max]
    Uniform {
        /// smallest radius [m]
        min: f64,
        /// largest radius [m]
        max: f64,
    },
    /// normal, truncated to mean ± 3σ (and > 0) by redrawing
    Normal {
        /// mean radius [m]
        mean: f64,
        /// standard deviation [m]
        std: f64,
    },
}

impl RadiusDist {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), DemError> {
        let ok = match *self {
            RadiusDist::Fixed(r) => r.is_finite() && r > 0.0,
            RadiusDist::Uniform { min, max } => min.is_finite() && max.is_finite() && min > 0.0 && max >= min,
            RadiusDist::Normal { mean, std } => {
                mean.is_finite() && std.is_finite() && mean > 0.0 && std >= 0.0
            }
        };
        if ok {
            Ok(())
        } else {
            Err(DemError::invalid(
                "radius",
                format!("{self:?}: radii must be > 0 (uniform: 0 < min ≤ max; normal: mean > 0, std ≥ 0)"),
            ))
        }
    }

    /// The largest radius it can give [m].
    pub fn max(&self) -> f64 {
        match *self {
            RadiusDist::Fixed(r) => r,
            RadiusDist::Uniform { max, .. } => max,
            RadiusDist::Normal { mean, std } => mean + 3.0 * std,
        }
    }

    /// The smallest radius it can give [m].
    pub fn min(&self) -> f64 {
        match *self {
            RadiusDist::Fixed(r) => r,
            RadiusDist::Uniform { min, .. } => min,
            RadiusDist::Normal { mean, std } => (mean - 3.0 * std).max(0.0),
        }
    }

    /// A radius drawn from the distribution.
    pub fn draw(&self, rng: &mut PrepRng) -> f64 {
        match *self {
            RadiusDist::Fixed(r) => r,
            RadiusDist::Uniform { min, max } => {
                if max > min {
                    uniform(rng, min, max)
                } else {
                    min
                }
            }
            RadiusDist::Normal { mean, std } => loop {
                let z = normal(rng);
                let r = mean + std * z;
                if z.abs() <= 3.0 && r > 0.0 {
                    break r;
                }
            },
        }
    }
}
