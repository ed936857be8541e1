//! The general power law F = kδⁿ: closed forms against the Hertz, linear and Nesterenko
//! modules (n = 3/2, n = 1) and against direct integration (damping).
use grainwave_theory::{hertz, linear, nesterenko, power_law as pl, restitution};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn collision_time_reduces_to_hertz_and_linear() {
    let (k, m, v) = (3.7e6, 2.1e-3, 0.37);
    let h = hertz::collision(k, m, v).unwrap();
    let p = pl::collision(k, 1.5, m, v).unwrap();
    assert!(rel(p.contact_time_s, h.contact_time_s) < 1e-13, "{p:?} {h:?}");
    assert!(rel(p.max_overlap_m, h.max_overlap_m) < 1e-13);
    assert!(rel(p.max_force_n, h.max_force_n) < 1e-13);
    // the brief's check: 2.9432 δ_max/v at n = 3/2
    assert!((p.contact_time_s * v / p.max_overlap_m - 2.9432).abs() < 1e-4);
    let l = linear::collision(k, m, v).unwrap();
    let p1 = pl::collision(k, 1.0, m, v).unwrap();
    assert!(rel(p1.contact_time_s, l.contact_time_s) < 1e-13, "{p1:?} {l:?}");
    assert!(rel(p1.contact_time_s, std::f64::consts::PI * (m / k).sqrt()) < 1e-13);
    assert!(rel(p1.max_overlap_m, l.max_overlap_m) < 1e-13);
}

#[test]
fn time_integral_matches_quadrature_for_a_cone() {
    // ∫₀¹ dx/√(1 − x³) by the substitution x = 1 − s², midpoint rule
    let n_q = 200_000;
    let mut s_sum = 0.0;
    for i in 0..n_q {
        let s = (i as f64 + 0.5) / n_q as f64;
        let x: f64 = 1.0 - s * s;
        s_sum += 2.0 * s / (1.0 - x.powi(3)).sqrt() / n_q as f64;
    }
    assert!(rel(pl::time_integral(2.0).unwrap(), s_sum) < 1e-8, "{s_sum}");
}

#[test]
fn damping_reduces_to_linear_and_tsuji() {
    for e in [0.3, 0.5, 0.8, 0.95, 1.0] {
        let c = restitution::linear_clamped_damping_ratio(e).unwrap();
        let a = restitution::hertz_clamped_alpha(e).unwrap();
        assert!(
            (pl::clamped_alpha(1.0, e).unwrap() - c).abs() <= 1e-15 * c.max(1e-300),
            "{e}"
        );
        assert!(
            (pl::clamped_alpha(1.5, e).unwrap() - a).abs() <= 1e-14 * a.max(1e-300),
            "{e}"
        );
    }
}

#[test]
fn damping_gives_the_restitution_by_direct_integration() {
    for n in [1.0, 1.5, 2.0, 3.0] {
        for e in [0.5, 0.8] {
            let a = pl::clamped_alpha(n, e).unwrap();
            let got = pl::restitution_of(n, a).unwrap();
            assert!((got - e).abs() < 2e-5, "n = {n}, e = {e}: {got}");
        }
    }
    assert!((pl::restitution_of(2.0, 0.0).unwrap() - 1.0).abs() < 1e-7);
}

#[test]
fn nesterenko_constants_at_three_halves() {
    let cv = pl::velocity_constant(1.5).unwrap();
    let cf = pl::force_constant(1.5).unwrap();
    assert!((cv - nesterenko::Constants::Continuum.velocity()).abs() < 1e-14);
    assert!((cf - nesterenko::Constants::Continuum.force()).abs() < 1e-14);
    assert!((cv - 0.914610).abs() < 1e-6 && (cf - 0.894427).abs() < 1e-6);
    let (a, k, m, vm, fm) = (6e-3, 2.4e4, 9e-5, 0.68, 0.17);
    let c = nesterenko::Constants::Continuum;
    let want_v = nesterenko::speed_from_velocity(c, a, k, m, vm).unwrap();
    let want_f = nesterenko::speed_from_force(c, a, k, m, fm).unwrap();
    assert!(rel(pl::speed_from_velocity(1.5, a, k, m, vm).unwrap(), want_v) < 1e-13);
    assert!(rel(pl::speed_from_force(1.5, a, k, m, fm).unwrap(), want_f) < 1e-13);
    // the same wave: v_m = Vξ_m and F_m = A(aξ_m)ⁿ give one speed for every n
    for n in [1.2, 2.0, 3.0] {
        let v = pl::speed_from_velocity(n, a, k, m, vm).unwrap();
        let xi = vm / v;
        let f = k * (a * xi).powf(n);
        assert!(
            rel(pl::speed_from_force(n, a, k, m, f).unwrap(), v) < 1e-12,
            "{n}"
        );
    }
    // n = 1: the linear chain's long-wave sound speed a√(k/m)
    assert!(
        rel(
            pl::speed_from_velocity(1.0, a, k, m, vm).unwrap(),
            a * (k / m).sqrt()
        ) < 1e-14
    );
}

#[test]
fn exponent_range_is_refused_outside() {
    assert!(pl::exponent(0.9).is_err() && pl::exponent(f64::NAN).is_err() && pl::exponent(4.1).is_err());
    assert!(pl::collision(1.0, 0.5, 1.0, 1.0).is_err());
}
