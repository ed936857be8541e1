//! Plane walls: a point `A`, an outward unit normal `n` and a motion.
//!
//! A particle centre `P` is inside when `(A − P)·n > 0` (thesis Appendix D, eq. D.3); its
//! distance to the wall is `d = (A − P)·n` and its overlap `δ = R − d`. The wall pushes the
//! particle along `−n`. A particle whose centre crosses the plane has escaped: the run stops.

mod motion;
pub mod servo;

pub use motion::WallMotion;
pub use servo::Servo;

use crate::{DemError, Material, vector};

/// A plane wall.
#[derive(Debug, Clone)]
pub struct Wall<const D: usize> {
    /// name used in outputs (`left`, `right`, `walls.0`, ...)
    pub name: String,
    /// current point on the plane [m]
    pub point: [f64; D],
    /// outward unit normal
    pub normal: [f64; D],
    /// how the wall moves
    pub motion: WallMotion<D>,
    /// wall material; `None` = rigid (infinite modulus)
    pub material: Option<Material>,
    /// current velocity [m/s]
    pub velocity: [f64; D],
    /// force exerted by the particles on the wall in the last evaluation [N]
    pub force: [f64; D],
    /// initial point [m]
    pub point0: [f64; D],
    /// speed along the outward normal of a free or servo wall [m/s]
    pub speed_n: f64,
    /// summed tangent stiffness dF/dδ of the wall's contacts in the last evaluation [N/m]
    pub stiffness: f64,
}

impl<const D: usize> Wall<D> {
    /// A wall through `point` with outward `normal` (normalised here; an error names the
    /// wall when the normal has zero length).
    pub fn new(
        name: impl Into<String>,
        point: [f64; D],
        normal: [f64; D],
        motion: WallMotion<D>,
        material: Option<Material>,
    ) -> Result<Self, DemError> {
        let name = name.into();
        let n = vector::normalized(&normal).ok_or_else(|| {
            DemError::invalid(
                format!("{name}.normal"),
                "the normal must be a finite vector of non-zero length",
            )
        })?;
        if point.iter().any(|x| !x.is_finite()) {
            return Err(DemError::invalid(
                format!("{name}.point"),
                "the point must be finite",
            ));
        }
        if let Some(m) = &material {
            m.validate(&format!("{name}.material"))?;
        }
        motion.validate(&name)?;
        let speed_n = match &motion {
            WallMotion::Free {
                initial_speed_m_per_s,
                ..
            } => *initial_speed_m_per_s,
            _ => 0.0,
        };
        let velocity = match &motion {
            WallMotion::Free { .. } => vector::scale(&n, speed_n),
            m => m.velocity_at(0.0),
        };
        Ok(Wall {
            name,
            point,
            normal: n,
            motion,
            material,
            velocity,
            force: [0.0; D],
            point0: point,
            speed_n,
            stiffness: 0.0,
        })
    }

    /// Signed distance from the plane to `p`, positive inside [m].
    #[inline(always)]
    pub fn distance(&self, p: &[f64; D]) -> f64 {
        let mut d = 0.0;
        for c in 0..D {
            d += (self.point[c] - p[c]) * self.normal[c];
        }
        d
    }

    /// Normal force on the wall, positive when particles push it outward [N].
    pub fn normal_force(&self) -> f64 {
        vector::dot(&self.force, &self.normal)
    }

    /// Displacement of the wall since the start [m].
    pub fn displacement(&self) -> [f64; D] {
        vector::sub(&self.point, &self.point0)
    }

    /// True when the wall moves at all.
    pub fn is_moving(&self) -> bool {
        !matches!(self.motion, WallMotion::Fixed)
    }

    /// True when the wall's motion is prescribed in time or by a controller (it does work on
    /// the particles, booked as work in).
    pub fn is_driven(&self) -> bool {
        self.motion.is_prescribed()
    }

    /// True for a free body (its kinetic and potential energy belong to the system).
    pub fn is_free(&self) -> bool {
        matches!(self.motion, WallMotion::Free { .. })
    }

    /// Advances a prescribed motion to time `t` after a step of `dt`.
    pub fn advance(&mut self, t: f64, dt: f64) {
        match &self.motion {
            WallMotion::Fixed | WallMotion::Free { .. } => {}
            WallMotion::Sine { .. } => {
                let d = self.motion.sine_displacement(t).unwrap_or([0.0; D]);
                self.point = std::array::from_fn(|c| self.point0[c] + d[c]);
                self.velocity = self.motion.velocity_at(t);
            }
            WallMotion::Servo(_) => {
                for c in 0..D {
                    self.point[c] += dt * self.speed_n * self.normal[c];
                }
                self.velocity = vector::scale(&self.normal, self.speed_n);
            }
            m => {
                // Midpoint velocity over the step integrates piecewise-smooth profiles to O(dt²).
                let v_mid = m.velocity_at(t - 0.5 * dt);
                for c in 0..D {
                    self.point[c] += dt * v_mid[c];
                }
                self.velocity = m.velocity_at(t);
            }
        }
    }

    /// A free wall's acceleration along its outward normal under the particles' push, its
    /// extra force and gravity `g` [m/s²].
    pub fn free_acceleration(&self, g: &[f64; D]) -> f64 {
        match &self.motion {
            WallMotion::Free {
                mass_kg,
                external_force_n,
                ..
            } => {
                let f = self.normal_force() + vector::dot(external_force_n, &self.normal);
                f / mass_kg + vector::dot(g, &self.normal)
            }
            _ => 0.0,
        }
    }

    /// Velocity Verlet half-kick of a free wall.
    pub fn free_kick(&mut self, h: f64, g: &[f64; D]) {
        if self.is_free() {
            self.speed_n += h * self.free_acceleration(g);
            self.velocity = vector::scale(&self.normal, self.speed_n);
        }
    }

    /// Drift of a free wall.
    pub fn free_drift(&mut self, dt: f64) {
        if self.is_free() {
            for c in 0..D {
                self.point[c] += dt * self.speed_n * self.normal[c];
            }
        }
    }

    /// Sets a servo wall's speed from the current push, the contacts' stiffness and the step.
    pub fn servo_update(&mut self, k_w: f64, dt: f64) {
        if let WallMotion::Servo(s) = &self.motion {
            self.speed_n = s.speed(self.normal_force(), k_w, dt);
        }
    }

    /// Kinetic and potential energy of a free wall [J] (0 for other walls): gravity's and
    /// that of its constant extra force, −F·x.
    pub fn body_energy(&self, g: &[f64; D]) -> f64 {
        match &self.motion {
            WallMotion::Free {
                mass_kg,
                external_force_n,
                ..
            } => {
                0.5 * mass_kg * self.speed_n * self.speed_n
                    - mass_kg * vector::dot(g, &self.point)
                    - vector::dot(external_force_n, &self.point)
            }
            _ => 0.0,
        }
    }
}
