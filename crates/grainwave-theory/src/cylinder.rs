//! Line contact of parallel cylinders (disks of length L), physics.md §1.
//!
//! **Linearised (the thesis's law, its eq. E.2):** δ = 4P/(πE*L), i.e. k = πE*L/4.
//!
//! **Logarithmic law (2-D Hertz; Puttock & Thwaite 1969, CSIRO Natl. Stand. Lab. Tech. Pap. 25; Johnson 1985, ch. 4–5).**
//! Load P over length L (P' = P/L), half-width of the contact strip b = √(4P'R*/(πE*)).
//! The approach of the two cylinder *axes* (the DEM overlap δ = R₁ + R₂ − |r₁ − r₂|) is the
//! sum of each body's compression between its axis and the contact,
//!
//! δ = P'·Σᵢ cᵢ(2 ln(4Rᵢ/b) − 1),  cᵢ = (1 − νᵢ²)/(πEᵢ),
//!
//! which for equal elastic constants (c₁ = c₂ = 1/(2πE*)) is physics.md's
//! δ = (P'/(πE*))[ln(4R₁/b) + ln(4R₂/b) − 1]. A 2-D elastic half-space has no finite
//! displacement (it depends on a reference depth), so the **cylinder–flat** variant is a
//! cylinder on a *rigid* flat (R₂ = ∞, E₂ = ∞: the flat's term vanishes), which is what DEM
//! walls are. This law is softer than the linearised one at low load (its secant stiffness
//! vanishes logarithmically as P → 0).
//!
//! Writing s = b² = βP' with β = 4R*/(πE*) and L₀ = Σcᵢ(2 ln 4Rᵢ − 1)/Σcᵢ, the law is
//! s(L₀ − ln s) = 4R*δ, increasing while ln s < L₀ − 1. It is used up to b_s = 4R_min/e²
//! (≈ 0.54 R_min, far beyond the range of validity b ≪ R, δ ≪ R) and continued beyond with
//! its tangent stiffness there, so P(δ) is defined, continuous, C¹ and increasing for all δ.
//!
//! **Inverse P(δ):** Newton on G(w) = w + ln(L₀ − w) − ln(4R*δ) for w = ln s; G is concave
//! with 2/3 ≤ G' ≤ 1 on the used range, so Newton converges from any start on it (iterates
//! from the right land left of the root, from the left they increase monotonically), steps
//! are clamped to the range, and the result is exact to ~1e-15 relative. Cold starts
//! ([`LogLineContact::force`]) take 2–4 iterations (one `ln` each); the engine's force loop
//! should call [`LogLineContact::force_from`] with the contact's previous force, which
//! takes 1–2 iterations when the overlap changed by less than ~1e-4 relative.

use crate::collision::Collision;
use crate::error::{Result, TheoryError, poisson, positive, positive_or_inf};

/// Linearised line-contact stiffness k = πE*L/4 [N/m] (the thesis's eq. 2.25).
pub fn linearised_stiffness(e_star: f64, length: f64) -> Result<f64> {
    positive("e_star", e_star)?;
    positive("length", length)?;
    Ok(std::f64::consts::PI * e_star * length / 4.0)
}

/// The logarithmic line-contact law of one pair, precomputed once per pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogLineContact {
    length: f64,
    /// Σcᵢ = 1/(πE*)
    c: f64,
    /// 4R*
    four_r: f64,
    /// β = 4R*Σcᵢ
    beta: f64,
    l0: f64,
    /// switch point (ln s, P' , δ) and tangent stiffness per length beyond it
    w_s: f64,
    p_s: f64,
    delta_s: f64,
    k_s: f64,
    energy_s: f64,
}

impl LogLineContact {
    /// Two parallel cylinders of radii `r1`, `r2` [m], moduli `e1`, `e2` [Pa], Poisson
    /// ratios `nu1`, `nu2` and common contact length `length` [m]. A rigid flat is
    /// `r2 = e2 = f64::INFINITY`; an elastic flat (r2 = ∞, finite e2) is refused.
    pub fn new(r1: f64, e1: f64, nu1: f64, r2: f64, e2: f64, nu2: f64, length: f64) -> Result<Self> {
        positive("r1", r1)?;
        positive_or_inf("r2", r2)?;
        positive_or_inf("e1", e1)?;
        positive_or_inf("e2", e2)?;
        poisson("nu1", nu1)?;
        poisson("nu2", nu2)?;
        positive("length", length)?;
        let c1 = if e1.is_infinite() {
            0.0
        } else {
            (1.0 - nu1 * nu1) / (std::f64::consts::PI * e1)
        };
        let c2 = if e2.is_infinite() {
            0.0
        } else {
            (1.0 - nu2 * nu2) / (std::f64::consts::PI * e2)
        };
        if r2.is_infinite() && c2 > 0.0 {
            return Err(TheoryError::OutsideValidity {
                what: "logarithmic line contact",
                message: "an elastic flat (r2 = infinity with finite e2) has no finite 2-D displacement; \
                          use a rigid flat (e2 = infinity) or the linearised law"
                    .into(),
            });
        }
        let c = c1 + c2;
        if c <= 0.0 {
            return Err(TheoryError::OutsideValidity {
                what: "logarithmic line contact",
                message: "both bodies are rigid (e1 = e2 = infinity)".into(),
            });
        }
        let r_star = crate::material::effective_radius(r1, r2)?;
        let term = |ci: f64, r: f64| {
            if ci > 0.0 {
                ci * (2.0 * (4.0 * r).ln() - 1.0)
            } else {
                0.0
            }
        };
        let l0 = (term(c1, r1) + term(c2, r2)) / c;
        let r_min = r1.min(r2);
        let w_s = 2.0 * (4.0 * r_min).ln() - 4.0; // ln b_s², b_s = 4R_min/e²
        let beta = 4.0 * r_star * c;
        let s_s = w_s.exp();
        let p_s = s_s / beta;
        let delta_s = c * p_s * (l0 - w_s);
        let k_s = 1.0 / (c * (l0 - w_s - 1.0));
        let energy_s = 0.5 * p_s * p_s * c * (l0 - w_s - 0.5);
        Ok(Self {
            length,
            c,
            four_r: 4.0 * r_star,
            beta,
            l0,
            w_s,
            p_s,
            delta_s,
            k_s,
            energy_s,
        })
    }

    /// A cylinder of radius `r`, modulus `e`, Poisson ratio `nu` against a rigid flat wall.
    pub fn cylinder_wall(r: f64, e: f64, nu: f64, length: f64) -> Result<Self> {
        Self::new(r, e, nu, f64::INFINITY, f64::INFINITY, 0.0, length)
    }

    /// Overlap δ(P) [m] (axis approach) under total load `force` P [N]; 0 for P ≤ 0.
    pub fn overlap(&self, force: f64) -> f64 {
        if force.is_nan() || force <= 0.0 {
            return 0.0;
        }
        let p = force / self.length;
        if p > self.p_s {
            return self.delta_s + (p - self.p_s) / self.k_s;
        }
        self.c * p * (self.l0 - (self.beta * p).ln())
    }

    /// Total force P(δ) [N] from a cold start; 0 for δ ≤ 0 (or NaN).
    pub fn force(&self, delta: f64) -> f64 {
        if delta.is_nan() || delta <= 0.0 {
            return 0.0;
        }
        if delta >= self.delta_s {
            return self.linear_tail(delta);
        }
        let lnd = (self.four_r * delta).ln();
        // one fixed-point step of s = D/(L₀ − ln s) from s = D
        let w0 = lnd - (self.l0 - lnd).max(1.0).ln();
        self.newton(lnd, w0.min(self.w_s))
    }

    /// Total force P(δ) [N], Newton warm-started from a previous force `guess` [N] (e.g. the
    /// same contact one step earlier); falls back to a cold start when `guess` ≤ 0.
    #[inline]
    pub fn force_from(&self, delta: f64, guess: f64) -> f64 {
        if delta.is_nan() || delta <= 0.0 {
            return 0.0;
        }
        if delta >= self.delta_s {
            return self.linear_tail(delta);
        }
        if guess.is_nan() || guess <= 0.0 {
            return self.force(delta);
        }
        let lnd = (self.four_r * delta).ln();
        let w0 = (self.beta * guess / self.length).ln();
        self.newton(lnd, w0.min(self.w_s))
    }

    fn linear_tail(&self, delta: f64) -> f64 {
        (self.p_s + self.k_s * (delta - self.delta_s)) * self.length
    }

    #[inline]
    fn newton(&self, lnd: f64, mut w: f64) -> f64 {
        // |G''|/(2G') ≤ 1/12 on the used range, so after a step below 1e-7 the error is
        // below 1e-15: stop there
        for _ in 0..30 {
            let u = self.l0 - w;
            let g = w + u.ln() - lnd;
            let step = g / (1.0 - 1.0 / u);
            w = (w - step).min(self.w_s);
            if step.abs() < 1e-7 {
                break;
            }
        }
        w.exp() / self.beta * self.length
    }

    /// Tangent stiffness dP/dδ [N/m] at overlap `delta` (0 for δ ≤ 0: the law starts with
    /// zero stiffness).
    pub fn stiffness(&self, delta: f64) -> f64 {
        if delta.is_nan() || delta <= 0.0 {
            return 0.0;
        }
        if delta >= self.delta_s {
            return self.k_s * self.length;
        }
        let p = self.force(delta) / self.length;
        self.length / (self.c * (self.l0 - (self.beta * p).ln() - 1.0))
    }

    /// Elastic energy ∫₀^δ P dδ [J]: L·(P'²/2)Σcᵢ(2 ln(4Rᵢ/b) − 3/2) on the log branch.
    pub fn elastic_energy(&self, delta: f64) -> f64 {
        if delta.is_nan() || delta <= 0.0 {
            return 0.0;
        }
        if delta >= self.delta_s {
            let x = delta - self.delta_s;
            return (self.energy_s + self.p_s * x + 0.5 * self.k_s * x * x) * self.length;
        }
        let p = self.force(delta) / self.length;
        0.5 * p * p * self.c * (self.l0 - (self.beta * p).ln() - 0.5) * self.length
    }

    /// Force P(δ) [N] and elastic energy U(δ) [J] with one inversion (the force loops' call).
    #[inline]
    pub fn force_energy(&self, delta: f64) -> (f64, f64) {
        if delta.is_nan() || delta <= 0.0 {
            return (0.0, 0.0);
        }
        if delta >= self.delta_s {
            return (self.linear_tail(delta), self.elastic_energy(delta));
        }
        let f = self.force(delta);
        let p = f / self.length;
        (
            f,
            0.5 * p * p * self.c * (self.l0 - (self.beta * p).ln() - 0.5) * self.length,
        )
    }

    /// The contact length L [m].
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Elastic head-on collision at approach speed `v` [m/s] with effective mass `m_star`
    /// [kg]: δ_max from U(δ_max) = ½m*v² ([`LogLineContact::max_overlap`]), F_max = P(δ_max)
    /// and t_c = 2∫₀^δmax dδ/√(v² − 2U(δ)/m*), integrated in s with δ = δ_max(1 − s²), which
    /// removes the turning point's singularity (composite Simpson, 2000 panels; ~1e-9).
    pub fn collision(&self, m_star: f64, v: f64) -> Result<Collision> {
        let dm = self.max_overlap(m_star, v)?;
        let fm = self.force(dm);
        let f = |s: f64| {
            if s == 0.0 {
                // v² − 2U/m* ≈ 2F(δ_max)δ_max s²/m* near the turning point
                2.0 * dm / (2.0 * fm * dm / m_star).sqrt()
            } else {
                let d = dm * (1.0 - s * s);
                2.0 * dm * s
                    / (v * v - 2.0 * self.elastic_energy(d) / m_star)
                        .max(f64::MIN_POSITIVE)
                        .sqrt()
            }
        };
        let n = 4000;
        let h = 1.0 / n as f64;
        let mut sum = f(0.0) + f(1.0);
        for k in 1..n {
            sum += if k % 2 == 1 { 4.0 } else { 2.0 } * f(k as f64 * h);
        }
        Ok(Collision {
            contact_time_s: 2.0 * sum * h / 3.0,
            max_overlap_m: dm,
            max_force_n: fm,
        })
    }

    /// Largest overlap δ_max [m] of an elastic collision at approach speed `v` [m/s] with
    /// effective mass `m_star` [kg]: U(δ_max) = ½m*v² (bisection on the monotone energy).
    pub fn max_overlap(&self, m_star: f64, v: f64) -> Result<f64> {
        positive("m_star", m_star)?;
        positive("v", v)?;
        let e = 0.5 * m_star * v * v;
        let mut hi = self.delta_s;
        while self.elastic_energy(hi) < e {
            hi *= 2.0;
            if !hi.is_finite() {
                return Err(TheoryError::OutsideValidity {
                    what: "logarithmic line contact",
                    message: format!("no overlap stores the kinetic energy {e:e} J"),
                });
            }
        }
        let mut lo = 0.0;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.elastic_energy(mid) < e {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-15 * hi {
                break;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// Overlap [m] above which the law is continued linearly (b = 4R_min/e²).
    pub fn log_branch_limit(&self) -> f64 {
        self.delta_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn thesis() -> LogLineContact {
        LogLineContact::new(3e-3, 1.4e6, 0.4, 3e-3, 1.4e6, 0.4, 3e-3).unwrap()
    }

    #[test]
    fn thesis_linear_stiffness() {
        // physics.md §6: k = πE*L/4 = 1963.5 N/m for E = 1.4 MPa, ν = 0.4, L = 3 mm
        let e_star = crate::material::effective_modulus(1.4e6, 0.4, 1.4e6, 0.4).unwrap();
        assert_relative_eq!(
            linearised_stiffness(e_star, 3e-3).unwrap(),
            1963.5,
            max_relative = 1e-4
        );
    }

    #[test]
    fn matches_physics_md_form_for_equal_materials() {
        let (r1, r2, e, nu, l) = (3e-3, 5e-3, 1.4e6, 0.4, 3e-3);
        let c = LogLineContact::new(r1, e, nu, r2, e, nu, l).unwrap();
        let e_star = crate::material::effective_modulus(e, nu, e, nu).unwrap();
        let r_star = crate::material::effective_radius(r1, r2).unwrap();
        for &p in &[1e-6, 1e-3, 0.1, 1.0] {
            let pp = p / l;
            let b = (4.0 * pp * r_star / (std::f64::consts::PI * e_star)).sqrt();
            let d = pp / (std::f64::consts::PI * e_star) * ((4.0 * r1 / b).ln() + (4.0 * r2 / b).ln() - 1.0);
            assert_relative_eq!(c.overlap(p), d, max_relative = 1e-13);
        }
    }

    #[test]
    fn inverse_round_trips_from_tiny_to_huge() {
        let c = thesis();
        for i in -60..=12 {
            let p = 10f64.powf(i as f64 * 0.25);
            let d = c.overlap(p);
            let back = c.force(d);
            assert_relative_eq!(back, p, max_relative = 1e-12);
            assert_relative_eq!(c.force_from(d, p * 1.3), p, max_relative = 1e-12);
            assert_relative_eq!(c.force_from(d, p * 1e-3), p, max_relative = 1e-12);
        }
        assert_eq!(c.force(0.0), 0.0);
        assert_eq!(c.force(-1e-3), 0.0);
        assert_eq!(c.force(f64::NAN), 0.0);
        assert!(c.force(1e-30) > 0.0);
    }

    #[test]
    fn monotone_continuous_and_energy_consistent() {
        let c = thesis();
        let mut prev = 0.0;
        let lim = c.log_branch_limit();
        for i in 1..=4000 {
            let d = lim * 2.0 * i as f64 / 4000.0;
            let p = c.force(d);
            assert!(p > prev, "not increasing at {d}");
            prev = p;
            // dU/dδ = P and dP/dδ = stiffness (central differences)
            let h = d * 1e-6;
            let du = (c.elastic_energy(d + h) - c.elastic_energy(d - h)) / (2.0 * h);
            assert_relative_eq!(du, p, max_relative = 1e-6);
            let dp = (c.force(d + h) - c.force(d - h)) / (2.0 * h);
            assert_relative_eq!(dp, c.stiffness(d), max_relative = 1e-5);
        }
        // force and energy in one call
        for &d in &[lim * 1e-6, lim * 0.3, lim * 1.5] {
            let (f, u) = c.force_energy(d);
            assert_relative_eq!(f, c.force(d), max_relative = 1e-15);
            assert_relative_eq!(u, c.elastic_energy(d), max_relative = 1e-14);
        }
        assert_eq!(c.force_energy(-1.0), (0.0, 0.0));
        // continuity at the switch
        assert_relative_eq!(
            c.force(lim * (1.0 - 1e-12)),
            c.force(lim * (1.0 + 1e-12)),
            max_relative = 1e-9
        );
    }

    #[test]
    fn collision_quadrature_matches_a_direct_integration() {
        // m*δ'' = −P(δ) from δ = 0, δ' = v, by RK4 with a small step, to the release
        let c = thesis();
        let m = 800.0 * std::f64::consts::PI * 9e-6 * 3e-3 / 2.0;
        for &v in &[0.01, 1.0] {
            let col = c.collision(m, v).unwrap();
            let dt = col.contact_time_s / 200_000.0;
            let acc = |d: f64| -c.force(d) / m;
            let (mut d, mut u, mut t, mut dmax) = (0.0f64, v, 0.0, 0.0f64);
            loop {
                let (k1d, k1u) = (u, acc(d));
                let (k2d, k2u) = (u + 0.5 * dt * k1u, acc(d + 0.5 * dt * k1d));
                let (k3d, k3u) = (u + 0.5 * dt * k2u, acc(d + 0.5 * dt * k2d));
                let (k4d, k4u) = (u + dt * k3u, acc(d + dt * k3d));
                let dn = d + dt / 6.0 * (k1d + 2.0 * k2d + 2.0 * k3d + k4d);
                let un = u + dt / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
                if dn <= 0.0 {
                    // linear interpolation of the crossing
                    t += dt * d / (d - dn);
                    break;
                }
                (d, u, t) = (dn, un, t + dt);
                dmax = dmax.max(d);
            }
            assert_relative_eq!(t, col.contact_time_s, max_relative = 1e-6);
            assert_relative_eq!(dmax, col.max_overlap_m, max_relative = 1e-6);
            assert_relative_eq!(col.max_force_n, c.force(col.max_overlap_m), max_relative = 1e-15);
        }
        assert!(c.collision(0.0, 1.0).is_err());
        assert!(c.collision(1e-4, -1.0).is_err());
    }

    #[test]
    fn softer_than_linearised_at_low_load() {
        let c = thesis();
        let e_star = crate::material::effective_modulus(1.4e6, 0.4, 1.4e6, 0.4).unwrap();
        let k = linearised_stiffness(e_star, 3e-3).unwrap();
        for &d in &[1e-9, 1e-6, 1e-4] {
            assert!(c.force(d) < k * d);
        }
    }

    #[test]
    fn rigid_flat_and_refusals() {
        let w = LogLineContact::cylinder_wall(3e-3, 1.4e6, 0.4, 3e-3).unwrap();
        let e1 = 1.4e6 / (1.0 - 0.16);
        let p = 0.2;
        let pp = p / 3e-3;
        let b = (4.0 * pp * 3e-3 / (std::f64::consts::PI * e1)).sqrt();
        let d = pp / (std::f64::consts::PI * e1) * (2.0 * (4.0 * 3e-3 / b).ln() - 1.0);
        assert_relative_eq!(w.overlap(p), d, max_relative = 1e-13);
        assert!(LogLineContact::new(3e-3, 1e6, 0.4, f64::INFINITY, 1e6, 0.4, 1e-3).is_err());
        assert!(LogLineContact::new(-3e-3, 1e6, 0.4, 1.0, 1e6, 0.4, 1e-3).is_err());
        assert!(LogLineContact::new(3e-3, 1e6, 0.7, 1.0, 1e6, 0.4, 1e-3).is_err());
    }
}
