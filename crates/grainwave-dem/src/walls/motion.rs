//! How a wall moves: fixed, prescribed (velocity, velocity table, sinusoidal shaker), free
//! (a body with mass moving along its normal: a top plate, a dropped weight) or servo-driven.
use crate::DemError;

/// How a wall moves.
#[derive(Debug, Clone, PartialEq)]
pub enum WallMotion<const D: usize> {
    /// The wall does not move.
    Fixed,
    /// Constant velocity [m/s] from t = 0 (a piston).
    Velocity {
        /// velocity [m/s]
        velocity: [f64; D],
    },
    /// Velocity from a table, linear between the rows and constant beyond them.
    Profile {
        /// times [s], increasing
        times_s: Vec<f64>,
        /// velocity at each time [m/s]
        velocities: Vec<[f64; D]>,
    },
    /// A shaker: displacement A sin(2πft) along `direction`.
    Sine {
        /// amplitude A [m]
        amplitude_m: f64,
        /// frequency f [Hz]
        frequency_hz: f64,
        /// unit direction of the displacement
        direction: [f64; D],
    },
    /// A body of mass `mass_kg` moving along the wall normal under the particles' push,
    /// gravity and a constant extra force (added weights).
    Free {
        /// mass [kg]
        mass_kg: f64,
        /// constant extra force (e.g. weights on a top plate) [N]
        external_force_n: [f64; D],
        /// initial speed along the outward normal [m/s] (negative: moving in, as a dropped weight)
        initial_speed_m_per_s: f64,
    },
    /// A wall driven along its normal so that the particles' push on it holds a target force
    /// (see [`super::servo`]).
    Servo(super::servo::Servo),
}

impl<const D: usize> WallMotion<D> {
    /// The prescribed velocity at time `t` [m/s] (zero for fixed, free and servo walls, whose
    /// velocity is state).
    pub fn velocity_at(&self, t: f64) -> [f64; D] {
        match self {
            WallMotion::Velocity { velocity } => *velocity,
            WallMotion::Profile { times_s, velocities } => {
                let k = times_s.partition_point(|&x| x <= t);
                if k == 0 {
                    velocities[0]
                } else if k >= times_s.len() {
                    velocities[times_s.len() - 1]
                } else {
                    let (t0, t1) = (times_s[k - 1], times_s[k]);
                    let f = (t - t0) / (t1 - t0);
                    std::array::from_fn(|c| {
                        velocities[k - 1][c] + f * (velocities[k][c] - velocities[k - 1][c])
                    })
                }
            }
            WallMotion::Sine {
                amplitude_m,
                frequency_hz,
                direction,
            } => {
                let w = 2.0 * std::f64::consts::PI * frequency_hz;
                let s = amplitude_m * w * (w * t).cos();
                std::array::from_fn(|c| s * direction[c])
            }
            WallMotion::Fixed | WallMotion::Free { .. } | WallMotion::Servo(_) => [0.0; D],
        }
    }

    /// The displacement of a sinusoidal wall at `t` (exact, not integrated) [m].
    pub fn sine_displacement(&self, t: f64) -> Option<[f64; D]> {
        match self {
            WallMotion::Sine {
                amplitude_m,
                frequency_hz,
                direction,
            } => {
                let s = amplitude_m * (2.0 * std::f64::consts::PI * frequency_hz * t).sin();
                Some(std::array::from_fn(|c| s * direction[c]))
            }
            _ => None,
        }
    }

    /// True for motions prescribed in time (they do work on the particles).
    pub fn is_prescribed(&self) -> bool {
        matches!(
            self,
            WallMotion::Velocity { .. }
                | WallMotion::Profile { .. }
                | WallMotion::Sine { .. }
                | WallMotion::Servo(_)
        )
    }

    /// Checks the parameters; `name` names the wall.
    pub fn validate(&self, name: &str) -> Result<(), DemError> {
        let bad = |key: &str, msg: String| Err(DemError::invalid(format!("{name}.{key}"), msg));
        match self {
            WallMotion::Fixed => Ok(()),
            WallMotion::Velocity { velocity } => {
                if velocity.iter().all(|v| v.is_finite()) {
                    Ok(())
                } else {
                    bad("velocity", "must be finite".into())
                }
            }
            WallMotion::Profile { times_s, velocities } => {
                if times_s.is_empty() || times_s.len() != velocities.len() {
                    return bad(
                        "profile",
                        "needs rows of [time, velocity...], at least one".into(),
                    );
                }
                if times_s.windows(2).any(|w| !(w[1] > w[0])) || times_s.iter().any(|t| !t.is_finite()) {
                    return bad("profile", "times must be finite and strictly increasing".into());
                }
                if velocities.iter().flatten().any(|v| !v.is_finite()) {
                    return bad("profile", "velocities must be finite".into());
                }
                Ok(())
            }
            WallMotion::Sine {
                amplitude_m,
                frequency_hz,
                direction,
            } => {
                if !(amplitude_m.is_finite() && *amplitude_m >= 0.0) {
                    return bad("amplitude", format!("{amplitude_m} m; it must be ≥ 0"));
                }
                if !(frequency_hz.is_finite() && *frequency_hz > 0.0) {
                    return bad("frequency", format!("{frequency_hz} Hz; it must be > 0"));
                }
                let n: f64 = direction.iter().map(|x| x * x).sum::<f64>().sqrt();
                if !((n - 1.0).abs() < 1e-9) {
                    return bad("direction", "must be a unit vector".into());
                }
                Ok(())
            }
            WallMotion::Free {
                mass_kg,
                external_force_n,
                initial_speed_m_per_s,
            } => {
                if !(mass_kg.is_finite() && *mass_kg > 0.0) {
                    return bad(
                        "mass",
                        format!("{mass_kg} kg; a free wall needs a finite mass > 0"),
                    );
                }
                if external_force_n.iter().any(|f| !f.is_finite()) || !initial_speed_m_per_s.is_finite() {
                    return bad(
                        "force",
                        "the extra force and the initial speed must be finite".into(),
                    );
                }
                Ok(())
            }
            WallMotion::Servo(s) => s.validate(name),
        }
    }
}
