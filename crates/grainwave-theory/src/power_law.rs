//! The power-law contact F = kδⁿ, U = kδ^{n+1}/(n+1), n ≥ 1 (n = 1 linear, n = 3/2 Hertz,
//! n = 2 a cone): binary collisions, damping calibration and solitary waves in an
//! uncompressed chain, for any exponent. Pure functions; `n = 1` and `n = 3/2` reproduce
//! [`crate::linear`], [`crate::hertz`], [`crate::restitution`] and [`crate::nesterenko`].
//!
//! **Collision (energy integral).** Approach speed v, reduced mass m*: ½m*v² = kδ_max^{n+1}/(n+1)
//! gives δ_max = ((n+1)m*v²/(2k))^{1/(n+1)}; with x = δ/δ_max, δ̇ = v√(1 − x^{n+1}), so
//! t_c = 2(δ_max/v)∫₀¹dx/√(1 − x^{n+1}) = 2(δ_max/v)·√π·Γ(1 + 1/(n+1))/Γ(1/2 + 1/(n+1))
//! (the Beta integral with p = n+1). n = 1: π√(m*/k); n = 3/2: 2.9432·δ_max/v.
//!
//! **Damping.** Dashpot γδ^{(n−1)/2}δ̇, γ = α√(m*k). Dimensional argument: with the length
//! scale δ_max ∝ (m*v²/k)^{1/(n+1)} and the time scale δ_max/v, the equation
//! m*δ̈ = −kδⁿ − α√(m*k)δ^{(n−1)/2}δ̇ becomes x'' = −x^n − α'x^{(n−1)/2}x' where every power of
//! v cancels (both terms scale as m*v²/δ_max), so e depends on α and n only. Better, as for
//! Hertz–Tsuji ([`crate::restitution`]), the law maps *exactly* onto the linear dashpot: with
//! u = δ^{(n+1)/2} and dτ = δ^{(n−1)/2}dt, du/dτ = ((n+1)/2)δ̇ and
//! d²u/dτ² = −((n+1)k/(2m*))u − α√(k/m*)du/dτ, a linear oscillator of damping ratio
//! ζ = α/√(2(n+1)); the total force δ^{(n−1)/2}(kδ^{(n+1)/2} + α√(m*k)δ̇) is zero exactly when the
//! oscillator's is, so the clamped (never attractive) release happens at the same instant and
//! e is the linear clamped e of c = 2ζ: α(n, e) = √((n+1)/2)·c(e) with c from
//! [`crate::restitution::linear_clamped_damping_ratio`] (n = 1: α = c; n = 3/2: (√5/2)c).
//! [`restitution_of`] integrates the power-law ODE itself and confirms it.
//!
//! **Solitary waves (Nesterenko 2001, ch. 1, long-wave theory for F = Aδⁿ).** Beads of mass m at
//! spacing a, strain ξ = −u_x, c² = Aa^{n+1}/m. Nesterenko's long-wave equation is
//! u_tt = c²[ξⁿ + (na²/(6(n+1)))ξ^{(n−1)/2}(ξ^{(n+1)/2})_xx]_x (for n = 3/2 the familiar a²/10 and
//! ξ^{1/4}(ξ^{5/4})''). A travelling wave ξ(x − Vt) integrates once to
//! V²ξ = c²[ξⁿ + γξ^{(n−1)/2}z''], z = ξ^{(n+1)/2}; dividing by ξ^{(n−1)/2},
//! V²z^{(3−n)/(n+1)} = c²(z + γz''); multiplying by z' and integrating,
//! V²((n+1)/4)z^{4/(n+1)} = c²(z² + γz'²)/2, and at the peak (z' = 0)
//! **V² = (2/(n+1))c²ξ_m^{n−1}**. The bead velocity is v = Vξ, so v_m = Vξ_m, and F_m = A(aξ_m)ⁿ:
//!
//! - V = C_v·a(A/m)^{1/(n+1)}v_m^{(n−1)/(n+1)}, C_v = (2/(n+1))^{1/(n+1)} (n = 3/2: 0.914610);
//! - V = C_F·aA^{1/(2n)}m^{−1/2}F_m^{(n−1)/(2n)}, C_F = (2/(n+1))^{1/2} (n = 3/2: 0.894427).
//!
//! n = 1 gives V = a√(A/m), the long-wave sound speed of the linear chain. The exact discrete
//! chain differs by a universal factor that depends on n (for n = 3/2 about 0.8 %; see
//! grainwave-dem's tests for n = 2).

use crate::collision::Collision;
use crate::error::{Result, invalid, positive, restitution};
use statrs::function::gamma::gamma;

/// Checks 1 ≤ n ≤ 4 (the range the engine accepts: n = 1 linear up to strongly stiffening
/// contacts; beyond 4 the binary collision is so abrupt that a fixed step resolves it poorly).
pub fn exponent(n: f64) -> Result<f64> {
    if n.is_finite() && (1.0..=4.0).contains(&n) {
        Ok(n)
    } else {
        Err(invalid("exponent", n, "in [1, 4]"))
    }
}

/// ∫₀¹dx/√(1 − x^{n+1}) = √π·Γ(1 + 1/(n+1))/Γ(1/2 + 1/(n+1)) (n = 1: π/2).
pub fn time_integral(n: f64) -> Result<f64> {
    exponent(n)?;
    let p = 1.0 / (n + 1.0);
    Ok(std::f64::consts::PI.sqrt() * gamma(1.0 + p) / gamma(0.5 + p))
}

/// Elastic force kδⁿ [N] and energy kδ^{n+1}/(n+1) [J]; 0 for δ ≤ 0. Hot path: no checks.
#[inline]
pub fn force_energy(k: f64, n: f64, delta: f64) -> (f64, f64) {
    if delta > 0.0 {
        let f = k * delta.powf(n);
        (f, f * delta / (n + 1.0))
    } else {
        (0.0, 0.0)
    }
}

/// Tangent stiffness dF/dδ = nkδ^{n−1} [N/m]; 0 for δ ≤ 0.
#[inline]
pub fn tangent_stiffness(k: f64, n: f64, delta: f64) -> f64 {
    if delta > 0.0 {
        n * k * delta.powf(n - 1.0)
    } else {
        0.0
    }
}

/// Overlap (F/k)^{1/n} [m] carrying a static force F ≥ 0.
pub fn overlap_at_force(k: f64, n: f64, force_n: f64) -> Result<f64> {
    positive("k", k)?;
    exponent(n)?;
    crate::error::non_negative("force", force_n)?;
    Ok((force_n / k).powf(1.0 / n))
}

/// Largest overlap δ_max = ((n+1)m*v²/(2k))^{1/(n+1)} [m] of an elastic collision.
pub fn max_overlap(k: f64, n: f64, m_star: f64, v: f64) -> Result<f64> {
    positive("k", k)?;
    exponent(n)?;
    positive("m_star", m_star)?;
    positive("v", v)?;
    Ok(((n + 1.0) * m_star * v * v / (2.0 * k)).powf(1.0 / (n + 1.0)))
}

/// Elastic binary collision at approach speed `v` [m/s], reduced mass `m_star` [kg],
/// stiffness `k` [N/mⁿ]: t_c = 2(δ_max/v)·√π·Γ(1+1/(n+1))/Γ(1/2+1/(n+1)), F_max = kδ_max^n.
pub fn collision(k: f64, n: f64, m_star: f64, v: f64) -> Result<Collision> {
    let d = max_overlap(k, n, m_star, v)?;
    Ok(Collision {
        contact_time_s: 2.0 * time_integral(n)? * d / v,
        max_overlap_m: d,
        max_force_n: k * d.powf(n),
    })
}

/// α of the clamped dashpot α√(m*k)δ^{(n−1)/2}δ̇ giving restitution `e`:
/// α = √((n+1)/2)·c(e) (exact, module doc); 0 for e = 1.
pub fn clamped_alpha(n: f64, e: f64) -> Result<f64> {
    exponent(n)?;
    restitution("e", e)?;
    Ok(((n + 1.0) / 2.0).sqrt() * crate::restitution::linear_clamped_damping_ratio(e)?)
}

/// Restitution of the clamped damped law with coefficient `alpha`, by direct integration of
/// the dimensionless ODE x'' = −max(0, xⁿ + αx^{(n−1)/2}x') from x = 0, x' = 1 (k = m* = v = 1)
/// with classical RK4 at 2·10⁵ steps per unit time until the total force returns to 0 (release,
/// located by linear interpolation of the force); e = −x' at release. Accurate to ~1e-7
/// (the δ^{(n−1)/2} factor is not smooth at δ = 0); a check of [`clamped_alpha`], not a
/// hot path.
pub fn restitution_of(n: f64, alpha: f64) -> Result<f64> {
    exponent(n)?;
    if !(alpha.is_finite() && alpha >= 0.0) {
        return Err(invalid("alpha", alpha, "finite and ≥ 0"));
    }
    let total = |x: f64, v: f64| {
        let x = x.max(0.0);
        x.powf(n) + alpha * x.powf(0.5 * (n - 1.0)) * v
    };
    let acc = |x: f64, v: f64| -total(x, v).max(0.0);
    let h = 5e-6;
    let (mut x, mut v) = (0.0f64, 1.0f64);
    let mut f_prev = total(x, v);
    for step in 0..100_000_000u64 {
        let (k1x, k1v) = (v, acc(x, v));
        let (k2x, k2v) = (v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
        let (k3x, k3v) = (v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
        let (k4x, k4v) = (v + h * k3v, acc(x + h * k3x, v + h * k3v));
        let (xn, vn) = (
            x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
            v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
        );
        let f = total(xn, vn);
        if step > 0 && (f <= 0.0 || xn <= 0.0) {
            // release inside this step: interpolate the velocity where the force crosses 0
            let s = if f < f_prev { f_prev / (f_prev - f) } else { 1.0 };
            return Ok(-(v + s.clamp(0.0, 1.0) * (vn - v)));
        }
        (x, v, f_prev) = (xn, vn, f);
    }
    Err(crate::error::TheoryError::NoConvergence {
        what: "power-law collision",
        message: format!("no release within 500 time units (n = {n}, alpha = {alpha})"),
    })
}

/// C_v = (2/(n+1))^{1/(n+1)} of V = C_v·a(A/m)^{1/(n+1)}v_m^{(n−1)/(n+1)} (module doc;
/// n = 3/2: 0.914610).
pub fn velocity_constant(n: f64) -> Result<f64> {
    exponent(n)?;
    Ok((2.0 / (n + 1.0)).powf(1.0 / (n + 1.0)))
}

/// C_F = (2/(n+1))^{1/2} of V = C_F·aA^{1/(2n)}m^{−1/2}F_m^{(n−1)/(2n)} (n = 3/2: 0.894427).
pub fn force_constant(n: f64) -> Result<f64> {
    exponent(n)?;
    Ok((2.0 / (n + 1.0)).sqrt())
}

/// Long-wave solitary-wave speed [m/s] from the peak bead velocity `v_m` [m/s] in an
/// uncompressed chain of spacing `spacing` [m], force constant `a_force_const` [N/mⁿ] and
/// bead mass `mass` [kg].
pub fn speed_from_velocity(n: f64, spacing: f64, a_force_const: f64, mass: f64, v_m: f64) -> Result<f64> {
    positive("spacing", spacing)?;
    positive("a_force_const", a_force_const)?;
    positive("mass", mass)?;
    positive("v_m", v_m)?;
    let p = 1.0 / (n + 1.0);
    Ok(velocity_constant(n)? * spacing * (a_force_const / mass).powf(p) * v_m.powf((n - 1.0) * p))
}

/// Long-wave solitary-wave speed [m/s] from the peak contact force `f_m` [N].
pub fn speed_from_force(n: f64, spacing: f64, a_force_const: f64, mass: f64, f_m: f64) -> Result<f64> {
    positive("spacing", spacing)?;
    positive("a_force_const", a_force_const)?;
    positive("mass", mass)?;
    positive("f_m", f_m)?;
    Ok(
        force_constant(n)? * spacing * a_force_const.powf(0.5 / n) * f_m.powf((n - 1.0) / (2.0 * n))
            / mass.sqrt(),
    )
}
