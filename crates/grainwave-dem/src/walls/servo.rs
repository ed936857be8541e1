//! Servo walls: a wall driven along its normal so that the particles' push on it holds a
//! target force (or a pressure times an area).
//!
//! Controller: the wall's speed along its outward normal is
//! s' = clamp(g·(F − F_target), −v_max, v_max), F the particles' normal push on the wall.
//! A speed proportional to the error is integral control of the position, so the steady
//! state has no offset. The gain g [m/(s·N)] is given, or "auto":
//! g = α/(k_w Δt) with k_w the summed tangent stiffness of the wall's contacts, so each step
//! closes the fraction α of the error of a quasi-static packing (α = 0.02). Without contacts
//! the wall advances at v_max.
use crate::DemError;

/// A servo controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servo {
    /// target normal force [N] (pressure × area)
    pub target_force_n: f64,
    /// gain [m/(s·N)]; `None` = automatic (α/(k_w Δt))
    pub gain: Option<f64>,
    /// fraction of the error closed per step with the automatic gain
    pub alpha: f64,
    /// largest speed [m/s]
    pub max_speed_m_per_s: f64,
}

impl Servo {
    /// Checks the parameters.
    pub fn validate(&self, name: &str) -> Result<(), DemError> {
        if !(self.target_force_n.is_finite() && self.target_force_n >= 0.0) {
            return Err(DemError::invalid(
                format!("{name}.target_force"),
                format!("{} N; it must be ≥ 0", self.target_force_n),
            ));
        }
        if let Some(g) = self.gain
            && !(g.is_finite() && g > 0.0)
        {
            return Err(DemError::invalid(
                format!("{name}.gain"),
                format!("{g}; it must be > 0 or \"auto\""),
            ));
        }
        if !(self.alpha > 0.0 && self.alpha <= 1.0) {
            return Err(DemError::invalid(
                format!("{name}.alpha"),
                format!("{}; it must lie in (0, 1]", self.alpha),
            ));
        }
        if !(self.max_speed_m_per_s.is_finite() && self.max_speed_m_per_s > 0.0) {
            return Err(DemError::invalid(
                format!("{name}.max_speed"),
                format!("{} m/s; it must be > 0", self.max_speed_m_per_s),
            ));
        }
        Ok(())
    }

    /// The speed along the outward normal for the measured push `force_n` [N], the contacts'
    /// summed stiffness `k_w` [N/m] and the step `dt` [s].
    pub fn speed(&self, force_n: f64, k_w: f64, dt: f64) -> f64 {
        let err = force_n - self.target_force_n;
        let gain = match self.gain {
            Some(g) => g,
            None if k_w > 0.0 => self.alpha / (k_w * dt),
            None => return -self.max_speed_m_per_s,
        };
        (gain * err).clamp(-self.max_speed_m_per_s, self.max_speed_m_per_s)
    }
}
