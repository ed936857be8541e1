//! A plane stress tensor and its principal values.
//!
//! Sign convention: tension positive, compression negative (so the centre of a diametrically
//! loaded disk has σ_yy < 0). Units: Pa.

/// A 2-D (plane) stress tensor [Pa]: σ_xx, σ_yy and the shear σ_xy.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Stress2 {
    /// σ_xx [Pa]
    pub xx: f64,
    /// σ_yy [Pa]
    pub yy: f64,
    /// σ_xy [Pa]
    pub xy: f64,
}

impl Stress2 {
    /// A tensor from its components [Pa].
    pub const fn new(xx: f64, yy: f64, xy: f64) -> Self {
        Stress2 { xx, yy, xy }
    }

    /// An isotropic tensor s·I [Pa].
    pub const fn isotropic(s: f64) -> Self {
        Stress2 {
            xx: s,
            yy: s,
            xy: 0.0,
        }
    }

    /// The principal stresses (σ₁, σ₂) with σ₁ ≥ σ₂ [Pa]:
    /// σ₁,₂ = (σ_xx + σ_yy)/2 ± √(((σ_xx − σ_yy)/2)² + σ_xy²).
    pub fn principal(&self) -> (f64, f64) {
        let m = 0.5 * (self.xx + self.yy);
        let r = self.radius();
        (m + r, m - r)
    }

    /// Mohr-circle radius (maximum in-plane shear) √(((σ_xx − σ_yy)/2)² + σ_xy²) [Pa].
    pub fn radius(&self) -> f64 {
        (0.5 * (self.xx - self.yy)).hypot(self.xy)
    }

    /// The principal stress difference σ₁ − σ₂ = √((σ_xx − σ_yy)² + 4σ_xy²) ≥ 0 [Pa]:
    /// what the polariscope sees.
    pub fn difference(&self) -> f64 {
        (self.xx - self.yy).hypot(2.0 * self.xy)
    }

    /// Angle θ_p of the σ₁ direction from the x axis [rad], θ_p = ½·atan2(2σ_xy, σ_xx − σ_yy),
    /// in (−π/2, π/2]. Undefined (returned as 0) where σ₁ = σ₂.
    pub fn principal_angle(&self) -> f64 {
        0.5 * (2.0 * self.xy).atan2(self.xx - self.yy)
    }

    /// The traction vector t = σ·n on a surface with unit normal `n` [Pa].
    pub fn traction(&self, n: [f64; 2]) -> [f64; 2] {
        [self.xx * n[0] + self.xy * n[1], self.xy * n[0] + self.yy * n[1]]
    }

    /// Frobenius norm √(σ_xx² + σ_yy² + 2σ_xy²) [Pa], a scale for relative comparisons.
    pub fn norm(&self) -> f64 {
        (self.xx * self.xx + self.yy * self.yy + 2.0 * self.xy * self.xy).sqrt()
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.xx.is_finite() && self.yy.is_finite() && self.xy.is_finite()
    }
}

impl std::ops::Add for Stress2 {
    type Output = Stress2;
    fn add(self, o: Stress2) -> Stress2 {
        Stress2::new(self.xx + o.xx, self.yy + o.yy, self.xy + o.xy)
    }
}

impl std::ops::AddAssign for Stress2 {
    fn add_assign(&mut self, o: Stress2) {
        self.xx += o.xx;
        self.yy += o.yy;
        self.xy += o.xy;
    }
}

impl std::ops::Sub for Stress2 {
    type Output = Stress2;
    fn sub(self, o: Stress2) -> Stress2 {
        Stress2::new(self.xx - o.xx, self.yy - o.yy, self.xy - o.xy)
    }
}

impl std::ops::Mul<f64> for Stress2 {
    type Output = Stress2;
    fn mul(self, k: f64) -> Stress2 {
        Stress2::new(self.xx * k, self.yy * k, self.xy * k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn principal_values_of_a_rotated_uniaxial_stress() {
        // σ = s·(u uᵀ) with u at 30°: σ₁ = s, σ₂ = 0, θ_p = 30°.
        let (s, t) = (5.0e6, 30f64.to_radians());
        let st = Stress2::new(s * t.cos().powi(2), s * t.sin().powi(2), s * t.sin() * t.cos());
        let (s1, s2) = st.principal();
        assert!((s1 - s).abs() < 1e-6 && s2.abs() < 1e-6);
        assert!((st.difference() - s).abs() < 1e-6);
        assert!((st.principal_angle() - t).abs() < 1e-12);
        // invariants: trace and determinant
        assert!((s1 + s2 - (st.xx + st.yy)).abs() < 1e-6);
    }

    #[test]
    fn traction_of_isotropic_stress_is_normal() {
        let t = Stress2::isotropic(-2.0).traction([0.6, 0.8]);
        assert!((t[0] + 1.2).abs() < 1e-15 && (t[1] + 1.6).abs() < 1e-15);
    }
}
