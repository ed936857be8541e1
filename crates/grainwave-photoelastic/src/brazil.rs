//! The diametrically loaded disk ("Brazilian test"): two independent closed forms of the same
//! plane-stress solution (thesis Appendix B; `../shared/docs/physics.md` §7).
//!
//! Geometry (thesis Fig. B.1): disk of radius R and thickness L centred at the origin, y up;
//! a compressive load P [N] is applied at A = (0, R) pointing down and at B = (0, −R) pointing
//! up. Tension positive. Both forms are singular at A and B; away from them they agree to
//! rounding (tests: 1e-10 relative).

use crate::stress::Stress2;

/// Hertz's solution in the form of Procopio, Zavaliangos & Cunningham (2003), thesis eq. (B.1):
///
/// σ_xx = −(2P/(πL))·(x²(R−y)/r₁⁴ + x²(R+y)/r₂⁴ − 1/(2R)),
/// σ_yy = −(2P/(πL))·((R−y)³/r₁⁴ + (R+y)³/r₂⁴ − 1/(2R)),
/// σ_xy = (2P/(πL))·(x(R−y)²/r₁⁴ − x(R+y)²/r₂⁴),
///
/// with r₁² = (R−y)² + x², r₂² = (R+y)² + x². `load_n` = P [N], `radius_m` = R, `thickness_m` = L,
/// (`x_m`, `y_m`) relative to the centre. Returns stresses in Pa.
pub fn procopio(load_n: f64, radius_m: f64, thickness_m: f64, x_m: f64, y_m: f64) -> Stress2 {
    let (p, r, l, x, y) = (load_n, radius_m, thickness_m, x_m, y_m);
    let k = 2.0 * p / (std::f64::consts::PI * l);
    let (a, b) = (r - y, r + y);
    let r1sq = a * a + x * x;
    let r2sq = b * b + x * x;
    let (r1q, r2q) = (r1sq * r1sq, r2sq * r2sq);
    let inv2r = 1.0 / (2.0 * r);
    Stress2::new(
        -k * (x * x * a / r1q + x * x * b / r2q - inv2r),
        -k * (a * a * a / r1q + b * b * b / r2q - inv2r),
        k * (x * a * a / r1q - x * b * b / r2q),
    )
}

/// The Howell / Landau–Lifshitz polar form, thesis eqs. (B.2)–(B.5): two Flamant point-load
/// fields in polar coordinates centred on A and B plus a uniform isotropic tension:
///
/// σ_{r_a r_a} = −(2P/(πL))·cos φ_a / r_a,  σ_{r_b r_b} = −(2P/(πL))·cos φ_b / r_b,
/// σ_ik = P/(πRL)·δ_ik,
///
/// where φ_a, φ_b are the angles of the rays AP, BP from the load line (the diameter AB), each
/// radial stress is rotated to (x, y) with the ray's unit vector e (σ = σ_rr·e eᵀ). With y up
/// the ray from A is e_a = (sin φ_a, −cos φ_a) and from B e_b = (sin φ_b, cos φ_b); the
/// off-diagonal term of σ_a is therefore −s_a c_a σ_{r_a r_a} (thesis eq. B.5 prints it with
/// the opposite sign, which is the y-down convention). Arguments as in [`procopio`].
pub fn howell(load_n: f64, radius_m: f64, thickness_m: f64, x_m: f64, y_m: f64) -> Stress2 {
    let (p, r, l, x, y) = (load_n, radius_m, thickness_m, x_m, y_m);
    let pi = std::f64::consts::PI;
    // ray from A = (0, R): polar angle measured from the downward load line
    let ra = x.hypot(r - y);
    let phia = x.atan2(r - y);
    let (sa, ca) = phia.sin_cos();
    let sig_a = -2.0 * p / (pi * l) * ca / ra;
    // ray from B = (0, −R): polar angle measured from the upward load line
    let rb = x.hypot(r + y);
    let phib = x.atan2(r + y);
    let (sb, cb) = phib.sin_cos();
    let sig_b = -2.0 * p / (pi * l) * cb / rb;
    let uniform = p / (pi * r * l);
    let a = Stress2::new(sa * sa * sig_a, ca * ca * sig_a, -sa * ca * sig_a);
    let b = Stress2::new(sb * sb * sig_b, cb * cb * sig_b, sb * cb * sig_b);
    a + b + Stress2::isotropic(uniform)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn centre_values() {
        let (p, r, l) = (10.0, 1e-3, 1e-3);
        let d = 2.0 * r;
        for s in [procopio(p, r, l, 0.0, 0.0), howell(p, r, l, 0.0, 0.0)] {
            let scale = p / (PI * d * l);
            assert!((s.xx / scale - 2.0).abs() < 1e-12, "{s:?}");
            assert!((s.yy / scale + 6.0).abs() < 1e-12, "{s:?}");
            assert!(s.xy.abs() < 1e-9 * scale);
            assert!((s.difference() / scale - 8.0).abs() < 1e-12);
        }
    }
}
