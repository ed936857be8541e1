//! Force inversion on rendered disks with seeded noise. (There is no real photoelastic image
//! with known loads in this repository; see docs/photoelastic.md.)
use grainwave_photoelastic::image::{Image, PixelGrid};
use grainwave_photoelastic::inverse::{Balance, InversionSetup, invert};
use grainwave_photoelastic::render::{RenderOptions, render_disk};
use grainwave_photoelastic::{FringeValue, LoadedDisk, Optics, RimContact};
use std::f64::consts::PI;

const R: f64 = 5e-3;
const L: f64 = 4e-3;
const F_SIGMA: f64 = 180.0;

fn optics() -> Optics {
    Optics::dark_field(FringeValue::new(F_SIGMA, 532e-9).unwrap())
}

fn grid() -> PixelGrid {
    PixelGrid::square(0.0, 0.0, 2.1 * R, 105).unwrap()
}

fn noisy(disk: &LoadedDisk, noise: f64, seed: u64) -> Image {
    let mut img = render_disk(disk, &optics(), &grid(), &RenderOptions::default()).unwrap();
    img.add_gaussian_noise(noise, seed).unwrap();
    img
}

/// Three contacts in balance with tangential components (β₃ closes the force balance).
fn three_contacts() -> LoadedDisk {
    let c1 = RimContact::from_components(0.4, 1.9, 0.25).unwrap();
    let c2 = RimContact::from_components(2.5, 1.4, -0.1).unwrap();
    let ft3 = -(c1.tangential_n + c2.tangential_n);
    let f12 = [c1.force()[0] + c2.force()[0], c1.force()[1] + c2.force()[1]];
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
            hi = m
        } else {
            lo = m
        }
    }
    let b3 = 0.5 * (lo + hi);
    let (s, c) = b3.sin_cos();
    let c3 = RimContact::from_components(b3, f12[0] * c + f12[1] * s, ft3).unwrap();
    let d = LoadedDisk::new(R, L, vec![c1, c2, c3]).unwrap();
    assert!(d.imbalance().relative(R) < 1e-12);
    d
}

#[test]
fn diametric_force_is_recovered_from_a_noisy_image() {
    // centre fringe order 2.6
    let p = 2.6 * PI * 2.0 * R * F_SIGMA / 8.0;
    let disk = LoadedDisk::diametric(R, L, p).unwrap();
    for (seed, balance) in [
        (1, Balance::Exact),
        (2, Balance::Penalty { weight: 1.0 }),
        (3, Balance::Free),
    ] {
        let img = noisy(&disk, 0.05, seed);
        let setup = InversionSetup {
            balance,
            ..InversionSetup::new([0.0, 0.0], R, L, vec![0.5 * PI, 1.5 * PI])
        };
        let inv = invert(&img, &grid(), &optics(), &setup).unwrap();
        assert!(inv.converged, "{balance:?}: {}", inv.termination);
        for c in &inv.contacts {
            let err = (c.magnitude_n - p).abs() / p;
            assert!(
                err < 0.03,
                "{balance:?}: |F| = {} vs {p} ({err:.4})",
                c.magnitude_n
            );
            assert!(c.alpha_rad.abs() < 0.03, "{balance:?}: α = {}", c.alpha_rad);
            // the 1σ uncertainty is honest: the error is within 5σ, and σ is small
            assert!(
                (c.magnitude_n - p).abs() < 5.0 * c.sigma_magnitude_n + 1e-3 * p,
                "{c:?}"
            );
            assert!(c.sigma_magnitude_n < 0.02 * p);
        }
        // the residual is the noise
        assert!(
            (inv.rms_residual - 0.05).abs() < 0.005,
            "rms {}",
            inv.rms_residual
        );
        assert!(inv.well_determined);
    }
}

#[test]
fn three_inclined_contacts_are_recovered_with_exact_and_penalty_balance() {
    let disk = three_contacts();
    let img = noisy(&disk, 0.05, 7);
    let angles: Vec<f64> = disk.contacts.iter().map(|c| c.angle_rad).collect();
    let scale = disk.contacts.iter().map(|c| c.magnitude()).fold(0.0, f64::max);
    for balance in [Balance::Exact, Balance::Penalty { weight: 1.0 }] {
        let setup = InversionSetup {
            balance,
            ..InversionSetup::new([0.0, 0.0], R, L, angles.clone())
        };
        let inv = invert(&img, &grid(), &optics(), &setup).unwrap();
        assert!(inv.converged, "{}", inv.termination);
        for (e, t) in inv.contacts.iter().zip(&disk.contacts) {
            assert!(
                (e.magnitude_n - t.magnitude()).abs() < 0.03 * t.magnitude(),
                "{balance:?}: |F| {} vs {}",
                e.magnitude_n,
                t.magnitude()
            );
            assert!(
                (e.tangential_n - t.tangential_n).abs() < 0.03 * scale,
                "{balance:?}: F_t {} vs {}",
                e.tangential_n,
                t.tangential_n
            );
            assert!((e.alpha_rad - t.alpha()).abs() < 2f64.to_radians(), "{balance:?}");
        }
        assert!(inv.imbalance.relative(R) < if balance == Balance::Exact { 1e-9 } else { 0.02 });
        if balance == Balance::Exact {
            assert_eq!(inv.parameters, 3);
        }
    }
}

#[test]
fn an_initial_guess_and_supersampled_model_work() {
    let p = 1.3;
    let disk = LoadedDisk::diametric(R, L, p).unwrap();
    let mut img = render_disk(&disk, &optics(), &grid(), &RenderOptions { supersample: 3 }).unwrap();
    img.add_gaussian_noise(0.02, 11).unwrap();
    let setup = InversionSetup {
        supersample: 3,
        initial: Some(vec![
            RimContact::normal(0.5 * PI, 1.2).unwrap(),
            RimContact::normal(1.5 * PI, 1.2).unwrap(),
        ]),
        ..InversionSetup::new([0.0, 0.0], R, L, vec![0.5 * PI, 1.5 * PI])
    };
    let inv = invert(&img, &grid(), &optics(), &setup).unwrap();
    assert_eq!(inv.starts, 1);
    assert!(
        (inv.contacts[0].magnitude_n - p).abs() < 0.01 * p,
        "{:?}",
        inv.contacts[0]
    );
}

#[test]
fn nearly_opposite_contacts_give_no_nan() {
    // PeGS computes α = acos(sin(Δβ/2)), NaN when rounding pushes the argument past 1. Here
    // balance is a linear null space and angles come from atan2: no acos/asin anywhere.
    let p = 1.0;
    let b2 = 0.5 * PI + PI * (1.0 + 1e-16);
    let disk = LoadedDisk::new(
        R,
        L,
        vec![
            RimContact::normal(0.5 * PI, p).unwrap(),
            RimContact::normal(b2, p).unwrap(),
        ],
    )
    .unwrap();
    let img = noisy(&disk, 0.0, 0);
    let inv = invert(
        &img,
        &grid(),
        &optics(),
        &InversionSetup::new([0.0, 0.0], R, L, vec![0.5 * PI, b2]),
    )
    .unwrap();
    for c in &inv.contacts {
        assert!(c.magnitude_n.is_finite() && c.alpha_rad.is_finite());
        assert!((c.magnitude_n - p).abs() < 1e-4 * p);
    }
}

#[test]
fn bad_setups_give_clear_errors() {
    let disk = LoadedDisk::diametric(R, L, 1.0).unwrap();
    let img = noisy(&disk, 0.0, 0);
    let g = grid();
    let run = |s: InversionSetup| invert(&img, &g, &optics(), &s).unwrap_err().to_string();
    let base = InversionSetup::new([0.0, 0.0], R, L, vec![0.5 * PI, 1.5 * PI]);
    assert!(
        run(InversionSetup {
            contact_angles_rad: vec![],
            ..base.clone()
        })
        .contains("contacts")
    );
    let e = run(InversionSetup {
        contact_angles_rad: vec![0.3],
        ..base.clone()
    });
    assert!(e.contains("cannot be in balance"), "{e}");
    let e = run(InversionSetup {
        centre_m: [1.0, 1.0],
        ..base.clone()
    });
    assert!(e.contains("empty image") && e.contains("pixels inside"), "{e}");
    let e = run(InversionSetup {
        radius_m: -1.0,
        ..base.clone()
    });
    assert!(e.contains("radius"), "{e}");
    let e = run(InversionSetup {
        mask_fraction: 0.0,
        ..base.clone()
    });
    assert!(e.contains("mask fraction"), "{e}");
    let small = Image::filled(3, 3, 1, 0.0);
    let e = invert(&small, &g, &optics(), &base).unwrap_err().to_string();
    assert!(e.contains("does not match the pixel grid"), "{e}");
    let rgb = Image::filled(g.width, g.height, 3, 0.0);
    let e = invert(&rgb, &g, &optics(), &base).unwrap_err().to_string();
    assert!(e.contains("3 channels"), "{e}");
    let mut nan = img.clone();
    nan.data[52 * 105 + 52] = f64::NAN;
    let e = invert(&nan, &g, &optics(), &base).unwrap_err().to_string();
    assert!(e.contains("non-finite"), "{e}");
}

#[test]
fn plane_polariscope_and_rgb_images_are_inverted_too() {
    use grainwave_photoelastic::{Light, Polariscope};
    let p = 1.7;
    let disk = LoadedDisk::diametric(R, L, p).unwrap();
    let setups = [
        (
            Polariscope::CrossedPlane { polariser_rad: 0.3 },
            Light::monochromatic(532e-9).unwrap(),
        ),
        (Polariscope::DarkCircular, Light::white_rgb()),
    ];
    for (k, (polariscope, light)) in setups.into_iter().enumerate() {
        let o = Optics {
            polariscope,
            light,
            ..optics()
        };
        let mut img = render_disk(&disk, &o, &grid(), &RenderOptions::default()).unwrap();
        img.add_gaussian_noise(0.05, 20 + k as u64).unwrap();
        let setup = InversionSetup::new([0.0, 0.0], R, L, vec![0.5 * PI, 1.5 * PI]);
        let inv = invert(&img, &grid(), &o, &setup).unwrap();
        assert_eq!(inv.rows, inv.pixels * o.channels());
        for c in &inv.contacts {
            assert!(
                (c.magnitude_n - p).abs() < 0.03 * p,
                "{polariscope:?}: {}",
                c.magnitude_n
            );
        }
    }
}
