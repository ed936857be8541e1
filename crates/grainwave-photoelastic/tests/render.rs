//! Rendered images against the stress-optic law computed by hand.
use grainwave_photoelastic::brazil::procopio;
use grainwave_photoelastic::image::PixelGrid;
use grainwave_photoelastic::render::{PlacedDisk, RenderOptions, render, render_disk};
use grainwave_photoelastic::{FringeValue, Light, LoadedDisk, Optics, Polariscope};
use std::f64::consts::PI;

const R: f64 = 5e-3;
const L: f64 = 3e-3;
const F_SIGMA: f64 = 200.0; // N/m per fringe
const LAMBDA: f64 = 550e-9;

fn optics() -> Optics {
    Optics::dark_field(FringeValue::new(F_SIGMA, LAMBDA).unwrap())
}

/// An odd grid so that a pixel centre sits exactly on the disk centre.
fn grid(pixels: usize) -> PixelGrid {
    PixelGrid::square(0.0, 0.0, 2.2 * R, pixels).unwrap()
}

/// Force giving fringe order `n` at the centre: N = 8P/(πD f_σ).
fn force_for_order(n: f64) -> f64 {
    n * PI * 2.0 * R * F_SIGMA / 8.0
}

#[test]
fn centre_fringe_order_matches_the_stress_optic_law() {
    let n_c = 3.4;
    let p = force_for_order(n_c);
    let disk = LoadedDisk::diametric(R, L, p).unwrap();
    // hand: (σ₁ − σ₂)·L/f_σ at the centre, with σ₁ − σ₂ = 8P/(πDL)
    let hand = 8.0 * p / (PI * 2.0 * R * L) * L / F_SIGMA;
    assert!((hand - n_c).abs() < 1e-12);
    let from_stress = procopio(p, R, L, 0.0, 0.0).difference() * L / F_SIGMA;
    assert!((from_stress - n_c).abs() < 1e-12);

    let g = grid(401);
    let img = render_disk(&disk, &optics(), &g, &RenderOptions::default()).unwrap();
    let centre = img.get(200, 200, 0);
    assert!((centre - (PI * n_c).sin().powi(2)).abs() < 1e-12, "{centre}");
    // along the horizontal radius the order rises monotonically from 0 at the rim to N_c:
    // count the dark fringes (intensity minima) crossed on the way, inside the disk
    let rim_px = (R / g.pixel_m) as usize; // 182
    let row: Vec<f64> = (200..200 + rim_px - 2).map(|c| img.get(c, 200, 0)).collect();
    let minima = (1..row.len() - 1)
        .filter(|&k| row[k] < row[k - 1] && row[k] <= row[k + 1] && row[k] < 0.05)
        .count();
    assert_eq!(minima, 3, "dark fringes between centre and rim");
}

#[test]
fn intensity_at_a_point_equals_i0_sin2_half_alpha() {
    let p = force_for_order(2.3);
    let disk = LoadedDisk::diametric(R, L, p).unwrap();
    let mut o = optics();
    o.i0 = 0.8;
    let g = grid(201);
    let img = render_disk(&disk, &o, &g, &RenderOptions::default()).unwrap();
    for (c, r) in [(130usize, 77usize), (100, 40), (60, 120), (150, 150)] {
        let (x, y) = g.centre(c as f64, r as f64);
        assert!(x.hypot(y) < R);
        // by hand: stress → σ₁ − σ₂ → retardation R_t = C L Δσ → α = 2π R_t/λ → I₀ sin²(α/2)
        let ds = procopio(p, R, L, x, y).difference();
        let c_opt = LAMBDA / F_SIGMA;
        let alpha = 2.0 * PI * c_opt * L * ds / LAMBDA;
        let hand = 0.8 * (alpha / 2.0).sin().powi(2);
        assert!((img.get(c, r, 0) - hand).abs() < 1e-10, "pixel ({c},{r})");
    }
    // outside the disk the dark field is dark
    assert_eq!(img.get(0, 0, 0), 0.0);
}

#[test]
fn bright_field_and_plane_polariscope() {
    let p = force_for_order(1.7);
    let disk = LoadedDisk::diametric(R, L, p).unwrap();
    let g = grid(101);
    let dark = render_disk(&disk, &optics(), &g, &RenderOptions::default()).unwrap();
    let mut o = optics();
    o.polariscope = Polariscope::BrightCircular;
    let bright = render_disk(&disk, &o, &g, &RenderOptions::default()).unwrap();
    for (a, b) in dark.data.iter().zip(&bright.data) {
        assert!((a + b - 1.0).abs() < 1e-12);
    }
    // crossed plane polariscope with the polariser along x: the principal directions are x
    // and y on both axes of symmetry, so both diameters are dark (isoclinics)
    o.polariscope = Polariscope::CrossedPlane { polariser_rad: 0.0 };
    let plane = render_disk(&disk, &o, &g, &RenderOptions::default()).unwrap();
    for k in 10..91 {
        assert!(plane.get(50, k, 0) < 1e-12 && plane.get(k, 50, 0) < 1e-12);
    }
    // and off the axes it is sin²(2θ) times the dark field
    let (x, y) = g.centre(70.0, 30.0);
    let s = disk.stress_at(x, y);
    let th = s.principal_angle();
    assert!((plane.get(70, 30, 0) - (2.0 * th).sin().powi(2) * dark.get(70, 30, 0)).abs() < 1e-12);
}

#[test]
fn multi_wavelength_gray_is_the_mean_of_monochromatic_images() {
    let p = force_for_order(2.0);
    let disk = LoadedDisk::diametric(R, L, p).unwrap();
    let g = grid(61);
    let mut o = optics();
    o.light = Light::gray(&[(500e-9, 1.0), (600e-9, 3.0)]).unwrap();
    let mixed = render_disk(&disk, &o, &g, &RenderOptions::default()).unwrap();
    let mono = |lam: f64| {
        let mut m = optics();
        m.light = Light::monochromatic(lam).unwrap();
        render_disk(&disk, &m, &g, &RenderOptions::default()).unwrap()
    };
    let (a, b) = (mono(500e-9), mono(600e-9));
    for k in 0..mixed.data.len() {
        assert!((mixed.data[k] - 0.25 * a.data[k] - 0.75 * b.data[k]).abs() < 1e-12);
    }
    // f_σ scales with λ: at 600 nm the centre order is 2·550/600
    let n600 = 2.0 * 550.0 / 600.0;
    assert!((b.get(30, 30, 0) - (PI * n600).sin().powi(2)).abs() < 1e-12);
    // RGB: three channels
    o.light = Light::white_rgb();
    let rgb = render_disk(&disk, &o, &g, &RenderOptions::default()).unwrap();
    assert_eq!(rgb.channels, 3);
    assert!(rgb.get(30, 30, 0) != rgb.get(30, 30, 2));
}

#[test]
fn supersampling_averages_sub_pixels_and_smooths_the_edge() {
    let disk = LoadedDisk::diametric(R, L, force_for_order(0.5)).unwrap();
    let g = grid(21);
    let ss = render_disk(&disk, &optics(), &g, &RenderOptions { supersample: 4 }).unwrap();
    // a pixel's value is the mean over its 4×4 sub-grid (those outside the disk are dark)
    let (c, r) = (15usize, 4usize);
    let mut acc = 0.0;
    for sj in 0..4 {
        for si in 0..4 {
            let (x, y) = g.centre(
                c as f64 - 0.5 + (si as f64 + 0.5) / 4.0,
                r as f64 - 0.5 + (sj as f64 + 0.5) / 4.0,
            );
            if x * x + y * y < R * R {
                let ds = disk.stress_at(x, y).difference();
                acc += (PI * ds * L / F_SIGMA).sin().powi(2);
            }
        }
    }
    assert!((ss.get(c, r, 0) - acc / 16.0).abs() < 1e-12);
    assert!(render_disk(&disk, &optics(), &g, &RenderOptions { supersample: 0 }).is_err());
}

#[test]
fn overlapping_disks_split_along_the_radical_line_and_unloaded_disks_are_dark() {
    let loaded = LoadedDisk::diametric(R, L, force_for_order(1.2)).unwrap();
    let unloaded = LoadedDisk::new(R, L, vec![]).unwrap();
    let g = PixelGrid::new(-2.0 * R, 1.2 * R, R / 20.0, 80, 48).unwrap();
    let img = render(
        &[
            PlacedDisk {
                centre_m: [-0.9 * R, 0.0],
                disk: loaded.clone(),
            },
            PlacedDisk {
                centre_m: [0.9 * R, 0.0],
                disk: unloaded,
            },
        ],
        &optics(),
        &g,
        &RenderOptions::default(),
    )
    .unwrap();
    // right of x = 0 (the radical line of equal disks) is the unloaded disk: dark
    for r in 0..48 {
        for c in 0..80 {
            let (x, _) = g.centre(c as f64, r as f64);
            if x > 0.0 {
                assert_eq!(img.get(c, r, 0), 0.0);
            }
        }
    }
    // left of it, the loaded disk as if alone
    let (x, y) = g.centre(10.0, 20.0);
    let ds = loaded.stress_at(x + 0.9 * R, y).difference();
    assert!((img.get(10, 20, 0) - (PI * ds * L / F_SIGMA).sin().powi(2)).abs() < 1e-12);
}
