//! A contact force on the rim of a disk, given by its rim angle and its normal and tangential
//! components (equivalently its magnitude and its inclination α to the inward normal).

use crate::error::{PhotoelasticError, Result, finite, non_negative};

/// A point force applied to the rim of a disk.
///
/// - `angle_rad` β: where on the rim, counter-clockwise from +x; the contact point is
///   R·(cos β, sin β) from the centre and the outward normal is n̂ = (cos β, sin β).
/// - `normal_n` F_n ≥ 0: the compressive component, pushing along the inward normal −n̂ [N].
/// - `tangential_n` F_t: the component along the counter-clockwise tangent
///   t̂ = (−sin β, cos β) [N]; positive F_t gives a counter-clockwise torque R·F_t.
///
/// The force on the disk is F = −F_n n̂ + F_t t̂, of magnitude |F| = √(F_n² + F_t²), inclined
/// by α = atan2(F_t, F_n) to the inward normal (|α| ≤ 90°).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RimContact {
    /// rim angle β [rad], counter-clockwise from +x
    pub angle_rad: f64,
    /// normal (compressive) component F_n ≥ 0 [N]
    pub normal_n: f64,
    /// tangential component F_t along the counter-clockwise tangent [N]
    pub tangential_n: f64,
}

impl RimContact {
    /// A purely normal contact force `force_n` ≥ 0 [N] at rim angle `angle_rad`.
    pub fn normal(angle_rad: f64, force_n: f64) -> Result<Self> {
        Self::from_components(angle_rad, force_n, 0.0)
    }

    /// A force of magnitude `magnitude_n` ≥ 0 [N] inclined by `alpha_rad` (|α| ≤ π/2) to the
    /// inward normal, positive towards the counter-clockwise tangent.
    pub fn inclined(angle_rad: f64, magnitude_n: f64, alpha_rad: f64) -> Result<Self> {
        non_negative("force", magnitude_n)?;
        finite("alpha", alpha_rad)?;
        if alpha_rad.abs() > std::f64::consts::FRAC_PI_2 + 1e-12 {
            return Err(PhotoelasticError::arg(
                "alpha",
                format!("{}°", alpha_rad.to_degrees()),
                "a contact force must point into the disk",
                "give the inclination to the inward normal within −90°..90°",
            ));
        }
        let (s, c) = alpha_rad.sin_cos();
        Self::from_components(angle_rad, magnitude_n * c.max(0.0), magnitude_n * s)
    }

    /// A force from its normal (compressive, ≥ 0) and tangential components [N].
    pub fn from_components(angle_rad: f64, normal_n: f64, tangential_n: f64) -> Result<Self> {
        finite("contact angle", angle_rad)?;
        finite("tangential force", tangential_n)?;
        if !(normal_n.is_finite() && normal_n >= 0.0) {
            return Err(PhotoelasticError::arg(
                "force",
                normal_n,
                "the normal contact force must be compressive (≥ 0)",
                "give a non-negative force in N; contacts cannot pull",
            ));
        }
        Ok(RimContact {
            angle_rad,
            normal_n,
            tangential_n,
        })
    }

    /// A contact given by its point (`x_m`, `y_m`) relative to the disk centre, which must lie on
    /// the rim of radius `radius_m` within `tolerance_m`. `index` names it in errors.
    pub fn at_point(
        index: usize,
        x_m: f64,
        y_m: f64,
        radius_m: f64,
        tolerance_m: f64,
        normal_n: f64,
        tangential_n: f64,
    ) -> Result<Self> {
        let distance_m = x_m.hypot(y_m);
        if !distance_m.is_finite() || (distance_m - radius_m).abs() > tolerance_m {
            return Err(PhotoelasticError::OffRim {
                index,
                x_m,
                y_m,
                distance_m,
                radius_m,
                tolerance_m,
            });
        }
        Self::from_components(y_m.atan2(x_m), normal_n, tangential_n)
    }

    /// Magnitude |F| = √(F_n² + F_t²) [N].
    pub fn magnitude(&self) -> f64 {
        self.normal_n.hypot(self.tangential_n)
    }

    /// Inclination α = atan2(F_t, F_n) to the inward normal [rad].
    pub fn alpha(&self) -> f64 {
        self.tangential_n.atan2(self.normal_n)
    }

    /// Outward unit normal n̂ = (cos β, sin β).
    pub fn outward_normal(&self) -> [f64; 2] {
        let (s, c) = self.angle_rad.sin_cos();
        [c, s]
    }

    /// The force vector on the disk, F = −F_n n̂ + F_t t̂ [N].
    pub fn force(&self) -> [f64; 2] {
        let (s, c) = self.angle_rad.sin_cos();
        [
            -self.normal_n * c - self.tangential_n * s,
            -self.normal_n * s + self.tangential_n * c,
        ]
    }

    /// The contact point R·(cos β, sin β) relative to the centre [m].
    pub fn point(&self, radius_m: f64) -> [f64; 2] {
        let (s, c) = self.angle_rad.sin_cos();
        [radius_m * c, radius_m * s]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_magnitude_and_angle() {
        let c = RimContact::inclined(0.3, 2.0, 0.4).unwrap();
        assert!((c.magnitude() - 2.0).abs() < 1e-14);
        assert!((c.alpha() - 0.4).abs() < 1e-14);
        // force points into the disk: F·n̂ < 0
        let (f, n) = (c.force(), c.outward_normal());
        assert!(f[0] * n[0] + f[1] * n[1] < 0.0);
        // torque about the centre is R·F_t
        let p = c.point(1.5);
        let torque = p[0] * f[1] - p[1] * f[0];
        assert!((torque - 1.5 * c.tangential_n).abs() < 1e-14);
    }

    #[test]
    fn bad_input_names_the_argument() {
        let e = RimContact::normal(0.0, -1.0).unwrap_err().to_string();
        assert!(e.contains("force") && e.contains("-1"), "{e}");
        let e = RimContact::inclined(0.0, 1.0, 2.0).unwrap_err().to_string();
        assert!(e.contains("alpha"), "{e}");
        let e = RimContact::at_point(3, 0.5, 0.0, 1.0, 1e-3, 1.0, 0.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("contact 3") && e.contains("not on the rim"), "{e}");
        assert!(RimContact::at_point(0, 0.0, -1.0005, 1.0, 1e-3, 1.0, 0.0).is_ok());
        assert!(RimContact::normal(f64::NAN, 1.0).is_err());
    }
}
