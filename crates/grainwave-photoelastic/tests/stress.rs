//! Disk stresses against closed forms and conservation laws.
use grainwave_photoelastic::brazil::{howell, procopio};
use grainwave_photoelastic::{LoadedDisk, RimContact, Stress2};
use std::f64::consts::PI;

const P: f64 = 10.0; // N
const R: f64 = 1e-3; // m
const L: f64 = 1e-3; // m (thesis Fig. B.2: R = L = 1 mm, 10 N)

#[test]
fn centre_stress_matches_the_closed_form() {
    let d = 2.0 * R;
    let unit = P / (PI * d * L);
    for s in [procopio(P, R, L, 0.0, 0.0), howell(P, R, L, 0.0, 0.0)] {
        assert!((s.xx - 2.0 * unit).abs() < 1e-12 * unit, "σ_xx = {}", s.xx);
        assert!((s.yy + 6.0 * unit).abs() < 1e-12 * unit, "σ_yy = {}", s.yy);
        let (s1, s2) = s.principal();
        assert!((s1 - s2 - 8.0 * unit).abs() < 1e-12 * unit);
    }
}

/// The Procopio and Howell forms agree to 1e-10 relative (to the tensor norm) on a polar grid
/// covering the inside of the disk, except within 1e-3 R of the load points. On the rim
/// itself the exact stress vanishes identically (both forms give rounding noise there,
/// checked separately).
#[test]
fn the_two_closed_forms_agree_to_1e_10() {
    let centre = procopio(P, R, L, 0.0, 0.0).norm();
    let mut worst: f64 = 0.0;
    let mut n = 0;
    for ir in 0..60 {
        let rho = R * ir as f64 / 60.0;
        for it in 0..180 {
            let t = 2.0 * PI * it as f64 / 180.0 + 0.001;
            let (x, y) = (rho * t.cos(), rho * t.sin());
            if x.hypot(R - y) < 1e-3 * R || x.hypot(R + y) < 1e-3 * R {
                continue;
            }
            let a = procopio(P, R, L, x, y);
            let b = howell(P, R, L, x, y);
            // relative to the local stress; on the rim the stress itself vanishes, so the
            // floor is 1e-6 of the centre stress
            let rel = (a - b).norm() / a.norm().max(b.norm()).max(1e-6 * centre);
            worst = worst.max(rel);
            n += 1;
        }
    }
    assert!(n > 10_000);
    assert!(worst < 1e-10, "worst relative difference {worst:e}");
    // on the rim (away from A and B) both forms give zero stress
    for it in 0..360 {
        let t = 2.0 * PI * it as f64 / 360.0 + 0.003;
        let (x, y) = (R * t.cos(), R * t.sin());
        if x.hypot(R - y) < 1e-2 * R || x.hypot(R + y) < 1e-2 * R {
            continue;
        }
        assert!(procopio(P, R, L, x, y).norm() < 1e-12 * centre);
        assert!(howell(P, R, L, x, y).norm() < 1e-12 * centre);
    }
}

#[test]
fn diametric_field_has_the_mirror_symmetries() {
    for (x, y) in [(0.3e-3, 0.2e-3), (-0.7e-3, 0.5e-3), (0.1e-3, -0.9e-3)] {
        let s = procopio(P, R, L, x, y);
        for (sx, sy) in [(-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
            let m = procopio(P, R, L, sx * x, sy * y);
            assert!((m.xx - s.xx).abs() < 1e-9 * s.norm());
            assert!((m.yy - s.yy).abs() < 1e-9 * s.norm());
            assert!((m.xy - sx * sy * s.xy).abs() < 1e-9 * s.norm());
        }
    }
    // σ_xy vanishes on both axes
    assert!(procopio(P, R, L, 0.0, 0.4e-3).xy.abs() < 1e-6);
    assert!(procopio(P, R, L, 0.4e-3, 0.0).xy.abs() < 1e-6);
}

/// Three contacts in balance, all with tangential parts: contacts 1 and 2 chosen freely,
/// F_t3 closes the torque and β₃ (bisection) the force balance.
fn closed_disk() -> LoadedDisk {
    let c1 = RimContact::from_components(0.3, 4.0, 0.8).unwrap();
    let c2 = RimContact::from_components(2.4, 3.0, -0.5).unwrap();
    let ft3 = -(c1.tangential_n + c2.tangential_n);
    let f12 = [c1.force()[0] + c2.force()[0], c1.force()[1] + c2.force()[1]];
    // residual(β): component of (f12 + F3(β)) along t̂(β) with F_n3 = f12·n̂
    let resid = |b: f64| {
        let (s, c) = b.sin_cos();
        let fn3 = f12[0] * c + f12[1] * s;
        let f3 = RimContact::from_components(b, fn3.max(0.0), ft3).unwrap().force();
        (f12[0] + f3[0]) * (-s) + (f12[1] + f3[1]) * c
    };
    let (mut lo, mut hi) = (3.5f64, 5.5f64);
    assert!(resid(lo) * resid(hi) < 0.0);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if resid(lo) * resid(m) <= 0.0 {
            hi = m;
        } else {
            lo = m;
        }
    }
    let b3 = 0.5 * (lo + hi);
    let (s, c) = b3.sin_cos();
    let c3 = RimContact::from_components(b3, f12[0] * c + f12[1] * s, ft3).unwrap();
    LoadedDisk::new(R, L, vec![c1, c2, c3]).unwrap()
}

#[test]
fn balanced_multi_contact_rim_is_traction_free() {
    let d = closed_disk();
    assert!(d.imbalance().relative(R) < 1e-12, "{:?}", d.imbalance());
    assert!(d.contacts[2].alpha().abs() > 0.01);
    let scale = d.imbalance().total_n / (PI * R * L);
    let mut worst: f64 = 0.0;
    for k in 0..720 {
        let phi = 2.0 * PI * k as f64 / 720.0;
        if d.contacts.iter().any(|c| {
            let dphi = (phi - c.angle_rad).rem_euclid(2.0 * PI);
            dphi.min(2.0 * PI - dphi) < 0.05
        }) {
            continue;
        }
        let n = [phi.cos(), phi.sin()];
        let t = d.stress_at(R * n[0], R * n[1]).traction(n);
        worst = worst.max(t[0].hypot(t[1]) / scale);
    }
    assert!(worst < 1e-9, "rim traction {worst:e} of the stress scale");
    // without the uniform term the rim carries the pressure Σ F_n/(2πRL)
    let phi = 1.2f64;
    let n = [phi.cos(), phi.sin()];
    let bare = d.stress_at(R * n[0], R * n[1]) - Stress2::isotropic(d.uniform_term());
    let t = bare.traction(n);
    assert!((t[0] * n[0] + t[1] * n[1] + d.uniform_term()).abs() < 1e-9 * scale);
    assert!(d.uniform_term() > 0.1 * scale);
}

/// Composite Gauss–Legendre (5 points) on [a, b] with `n` panels.
fn integrate(f: impl Fn(f64) -> [f64; 2], a: f64, b: f64, n: usize) -> [f64; 2] {
    let xg = [
        0.0,
        0.538_469_310_105_683,
        -0.538_469_310_105_683,
        0.906_179_845_938_664,
        -0.906_179_845_938_664,
    ];
    let wg = [
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
        0.236_926_885_056_189,
    ];
    let h = (b - a) / n as f64;
    let mut s = [0.0, 0.0];
    for k in 0..n {
        let m = a + (k as f64 + 0.5) * h;
        for (x, w) in xg.iter().zip(&wg) {
            let v = f(m + 0.5 * h * x);
            s[0] += 0.5 * h * w * v[0];
            s[1] += 0.5 * h * w * v[1];
        }
    }
    s
}

/// The traction on any chord integrates to the forces applied on one side of it
/// (L·∫σ·m ds = Σ_{contacts on the side m points to} F_k).
#[test]
fn traction_across_a_chord_balances_the_applied_forces() {
    // diametric: ∫σ_yy(x, 0) dx · L = −P on the horizontal diameter
    let d = LoadedDisk::diametric(R, L, P).unwrap();
    let t = integrate(|x| d.stress_at(x, 0.0).traction([0.0, 1.0]), -R, R, 400);
    assert!((t[1] * L + P).abs() < 1e-9 * P, "{}", t[1] * L);
    assert!(t[0].abs() * L < 1e-9 * P);

    let d = closed_disk();
    for (p0, th) in [
        ([0.0, 0.0], 0.2f64),
        ([0.2e-3, -0.1e-3], 1.3),
        ([-0.3e-3, 0.3e-3], 2.2),
    ] {
        let m = [th.cos(), th.sin()]; // chord normal
        let u = [-m[1], m[0]]; // chord direction
        // chord through p0: p0 + s·u, |p0 + s u| = R
        let pu = p0[0] * u[0] + p0[1] * u[1];
        let pp = p0[0] * p0[0] + p0[1] * p0[1];
        let disc = (pu * pu - pp + R * R).sqrt();
        let (s0, s1) = (-pu - disc, -pu + disc);
        let t = integrate(
            |s| d.stress_at(p0[0] + s * u[0], p0[1] + s * u[1]).traction(m),
            s0,
            s1,
            2000,
        );
        let mut f = [0.0, 0.0];
        for c in &d.contacts {
            let q = c.point(R);
            if (q[0] - p0[0]) * m[0] + (q[1] - p0[1]) * m[1] > 0.0 {
                f[0] += c.force()[0];
                f[1] += c.force()[1];
            }
        }
        let scale = d.imbalance().total_n;
        assert!(
            (t[0] * L - f[0]).abs() < 1e-6 * scale,
            "chord {th}: {} vs {}",
            t[0] * L,
            f[0]
        );
        assert!(
            (t[1] * L - f[1]).abs() < 1e-6 * scale,
            "chord {th}: {} vs {}",
            t[1] * L,
            f[1]
        );
    }
}

/// Rotating every contact by γ rotates the field: σ₁ − σ₂ at the rotated point is unchanged.
#[test]
fn rotating_the_contacts_rotates_the_field() {
    let d = closed_disk();
    let g = 0.77;
    let rot = LoadedDisk::new(
        R,
        L,
        d.contacts
            .iter()
            .map(|c| RimContact::from_components(c.angle_rad + g, c.normal_n, c.tangential_n).unwrap())
            .collect(),
    )
    .unwrap();
    for (x, y) in [(0.1e-3, 0.2e-3), (-0.5e-3, 0.1e-3), (0.0, -0.8e-3)] {
        let (xr, yr) = (x * g.cos() - y * g.sin(), x * g.sin() + y * g.cos());
        let a = d.stress_at(x, y);
        let b = rot.stress_at(xr, yr);
        assert!((a.difference() - b.difference()).abs() < 1e-9 * a.norm());
        assert!(((a.xx + a.yy) - (b.xx + b.yy)).abs() < 1e-9 * a.norm());
        let dth = (b.principal_angle() - a.principal_angle() - g).rem_euclid(PI);
        assert!(dth.min(PI - dth) < 1e-9);
    }
}

/// The PeGS bug (fixed in its PR #4): adding the uniform term to σ_r before rotating changes
/// σ₁ − σ₂ for inclined forces. Ours adds it isotropically, so σ₁ − σ₂ equals that of the bare
/// Flamant sum.
#[test]
fn uniform_term_does_not_change_the_principal_difference() {
    let d = closed_disk();
    let prep = d.prepared();
    for (x, y) in [(0.1e-3, 0.2e-3), (-0.5e-3, 0.1e-3), (0.3e-3, -0.6e-3)] {
        let s = d.stress_at(x, y);
        let (a, b) = prep.deviator(x, y);
        assert!((s.difference() - a.hypot(b)).abs() < 1e-10 * s.norm());
        let bare = s - Stress2::isotropic(d.uniform_term());
        assert!((bare.difference() - s.difference()).abs() < 1e-10 * s.norm());
    }
}
