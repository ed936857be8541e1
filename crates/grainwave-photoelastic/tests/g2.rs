//! G² on rendered disks and its calibration against force.
use grainwave_photoelastic::g2::{G2Variant, particle_g2};
use grainwave_photoelastic::g2cal::{G2CalibrationSetup, calibrate, log_forces};
use grainwave_photoelastic::image::PixelGrid;
use grainwave_photoelastic::render::{RenderOptions, render_disk};
use grainwave_photoelastic::{FringeValue, LoadedDisk, Optics};
use std::f64::consts::PI;

const R: f64 = 5e-3;
const L: f64 = 3e-3;
const F_SIGMA: f64 = 200.0;

fn optics() -> Optics {
    Optics::dark_field(FringeValue::new(F_SIGMA, 550e-9).unwrap())
}

fn setup(forces: Vec<f64>, variant: G2Variant) -> G2CalibrationSetup {
    G2CalibrationSetup {
        radius_m: R,
        thickness_m: L,
        pixel_m: R / 40.0,
        forces_n: forces,
        variant,
        mask_fraction: 0.96,
        render: RenderOptions { supersample: 2 },
        tolerance: 0.05,
    }
}

/// F₁: the diametric load that gives one fringe at the centre.
fn f1() -> f64 {
    PI * 2.0 * R * F_SIGMA / 8.0
}

#[test]
fn calibration_curve_rises_has_a_linear_range_and_inverts() {
    let forces = log_forces(0.02 * f1(), 3.0 * f1(), 30).unwrap();
    let cal = calibrate(&setup(forces, G2Variant::Daniels4), &optics()).unwrap();
    // an unloaded disk has G² = 0; the curve rises steeply (towards F⁴; the stress concentrations near the contacts make it
    // somewhat less steep) far below the first fringe
    let g = &cal.g2;
    assert!(g[0] > 0.0 && g[0] < 1e-5, "{}", g[0]);
    let slope_low = (g[3] / g[0]).ln() / (cal.forces_n[3] / cal.forces_n[0]).ln();
    assert!(
        slope_low > 3.0 && slope_low < 4.5,
        "low-force exponent {slope_low}"
    );
    // increasing over the range below a few fringes
    for k in 1..20 {
        assert!(g[k] > g[k - 1], "G² not increasing at {k}");
    }
    let lin = cal.linear.expect("a linear range");
    assert!(lin.points >= 3 && lin.max_relative_deviation <= 0.05);
    assert!(lin.force_max_n > 2.0 * lin.force_min_n);
    assert!(lin.slope_per_n > 0.0);
    // centre fringe order is reported: N = 8F/(πD f_σ)
    assert!((cal.centre_fringe_order[0] - 0.02).abs() < 1e-12);
    // force from G² inverts the curve (interpolation, inside the increasing part)
    let k = 10;
    let back = cal.force_from_g2(g[k]).unwrap();
    assert!((back - cal.forces_n[k]).abs() < 1e-9 * cal.forces_n[k]);
    assert!(cal.force_from_g2(-1.0).is_none());
}

#[test]
fn the_two_variants_differ_by_a_factor_two_on_smooth_images() {
    // below the first fringe the image is smooth on the pixel scale
    let disk = LoadedDisk::diametric(R, L, 0.5 * f1()).unwrap();
    let g = PixelGrid::square(0.0, 0.0, 2.2 * R, 221).unwrap();
    let img = render_disk(&disk, &optics(), &g, &RenderOptions { supersample: 2 }).unwrap();
    let a = particle_g2(&img, &g, [0.0, 0.0], R, 0.9, G2Variant::Daniels4, 1.0).unwrap();
    let b = particle_g2(&img, &g, [0.0, 0.0], R, 0.9, G2Variant::Gradient, 1.0).unwrap();
    let ratio = a.mean / b.mean;
    assert!((ratio - 0.5).abs() < 0.02, "Daniels4 / Gradient = {ratio}");
    // G² is independent of I₀ (intensities are divided by it)
    let mut o = optics();
    o.i0 = 3.0;
    let img3 = render_disk(&disk, &o, &g, &RenderOptions { supersample: 2 }).unwrap();
    let c = particle_g2(&img3, &g, [0.0, 0.0], R, 0.9, G2Variant::Daniels4, 3.0).unwrap();
    assert!((c.mean - a.mean).abs() < 1e-12 * a.mean);
}

#[test]
fn bad_calibration_input_is_refused() {
    let e = log_forces(-1.0, 2.0, 10).unwrap_err().to_string();
    assert!(e.contains("minimum force"), "{e}");
    assert!(log_forces(2.0, 1.0, 10).is_err());
    let e = calibrate(&setup(vec![1.0, 0.5, 2.0], G2Variant::Daniels4), &optics())
        .unwrap_err()
        .to_string();
    assert!(e.contains("increasing"), "{e}");
    let mut s = setup(vec![0.1, 0.2, 0.3], G2Variant::Daniels4);
    s.pixel_m = 0.0;
    assert!(
        calibrate(&s, &optics())
            .unwrap_err()
            .to_string()
            .contains("pixel size")
    );
}
