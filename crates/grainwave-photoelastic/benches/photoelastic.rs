//! Benchmarks (not tests): `cargo bench -p grainwave-photoelastic`.
//!
//! - render a 1,000-disk frame (random contact forces on a 40 × 25 triangular packing) at
//!   512 × 512, on one thread and on all threads;
//! - invert a single diametrically loaded disk (≈ 7,000 fitted pixels, 5 % noise).
//!
//! Set `RAYON_NUM_THREADS` to pin the multi-thread run. Prints min and median of repeats.
use grainwave_photoelastic::image::PixelGrid;
use grainwave_photoelastic::inverse::{InversionSetup, invert};
use grainwave_photoelastic::network::{Contact, Frame, Particle, Partner, Shape};
use grainwave_photoelastic::render::{RenderOptions, render, render_disk};
use grainwave_photoelastic::scene::{bounds, disks_of_frame, fit_grid};
use grainwave_photoelastic::{FringeValue, LoadedDisk, Optics, RimContact};
use rand::{RngExt, SeedableRng};
use std::f64::consts::PI;
use std::time::Instant;

fn time<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, f64) {
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            std::hint::black_box(f());
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(|a, b| a.total_cmp(b));
    (t[0], t[reps / 2])
}

/// 1,000 disks on a triangular lattice (40 × 25) with neighbour contacts of random force.
fn packing() -> Frame {
    let r = 1e-3;
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(42);
    let (nx, ny) = (40usize, 25usize);
    let mut particles = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let x = 2.0 * r * i as f64 + if j % 2 == 1 { r } else { 0.0 };
            let y = 3f64.sqrt() * r * j as f64;
            particles.push(Particle {
                id: (j * nx + i) as i64,
                position_m: [x, y, 0.0],
                radius_m: r,
                thickness_m: 3e-3,
                shape: Shape::Disk,
            });
        }
    }
    let mut contacts = Vec::new();
    for a in 0..particles.len() {
        for b in a + 1..particles.len() {
            let (pa, pb) = (particles[a].position_m, particles[b].position_m);
            let d = [pb[0] - pa[0], pb[1] - pa[1], 0.0];
            let dist = d[0].hypot(d[1]);
            if dist < 2.0 * r * 1.001 {
                let n = [d[0] / dist, d[1] / dist, 0.0];
                let ft = rng.random_range(-0.1..0.1);
                contacts.push(Contact {
                    i: a,
                    j: Partner::Particle(b),
                    point_m: [pa[0] + r * n[0], pa[1] + r * n[1], 0.0],
                    normal: n,
                    fn_n: rng.random_range(0.0..2.0),
                    ft_n: [-n[1] * ft, n[0] * ft, 0.0],
                    branch_m: d,
                    ri_m: r,
                    rj_m: r,
                    li_m: 3e-3,
                    lj_m: 3e-3,
                });
            }
        }
    }
    Frame {
        index: 0,
        time_s: 0.0,
        particles,
        contacts,
    }
}

/// Three balanced contacts with unequal, inclined forces (as in tests/inverse.rs).
fn unequal_three(r: f64, l: f64) -> LoadedDisk {
    let c1 = RimContact::from_components(0.4, 1.9, 0.25).unwrap();
    let c2 = RimContact::from_components(2.5, 1.4, -0.1).unwrap();
    let ft3 = -(c1.tangential_n + c2.tangential_n);
    let f12 = [c1.force()[0] + c2.force()[0], c1.force()[1] + c2.force()[1]];
    let resid = |b: f64| {
        let (s, c) = b.sin_cos();
        let f3 = RimContact::from_components(b, (f12[0] * c + f12[1] * s).max(0.0), ft3)
            .unwrap()
            .force();
        (f12[0] + f3[0]) * (-s) + (f12[1] + f3[1]) * c
    };
    let (mut lo, mut hi) = (3.5f64, 5.5f64);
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
    LoadedDisk::new(r, l, vec![c1, c2, c3]).unwrap()
}

fn main() {
    let optics = Optics::dark_field(FringeValue::new(200.0, 550e-9).unwrap());
    let frame = packing();
    let g = fit_grid(bounds(&frame.particles).unwrap(), 0.01, 512, Some(512)).unwrap();
    let (disks, stats) = disks_of_frame(&frame).unwrap();
    println!(
        "frame: {} disks, {} contact forces, {} × {} px, pixel {:.2e} m ({:.1} px per diameter)",
        stats.particles,
        stats.contact_forces,
        g.width,
        g.height,
        g.pixel_m,
        2e-3 / g.pixel_m
    );
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let (mn, md) = one.install(|| {
        time(20, || {
            render(&disks, &optics, &g, &RenderOptions::default()).unwrap()
        })
    });
    println!(
        "render 1000 disks 512x512, 1 thread:   min {:.2} ms, median {:.2} ms",
        mn * 1e3,
        md * 1e3
    );
    let (mn, md) = one.install(|| {
        time(20, || {
            let (d, _) = disks_of_frame(&frame).unwrap();
            render(&d, &optics, &g, &RenderOptions::default()).unwrap()
        })
    });
    println!(
        "frame → disks → image, 1 thread:      min {:.2} ms, median {:.2} ms",
        mn * 1e3,
        md * 1e3
    );
    let (mn, md) = one.install(|| {
        time(5, || {
            render(&disks, &optics, &g, &RenderOptions { supersample: 3 }).unwrap()
        })
    });
    println!(
        "render, supersample 3, 1 thread:      min {:.2} ms, median {:.2} ms",
        mn * 1e3,
        md * 1e3
    );
    let (mn, md) = time(20, || {
        render(&disks, &optics, &g, &RenderOptions::default()).unwrap()
    });
    println!(
        "render 1000 disks 512x512, {} threads: min {:.2} ms, median {:.2} ms",
        rayon::current_num_threads(),
        mn * 1e3,
        md * 1e3
    );

    // inversion of one disk
    let (r, l, fs) = (5e-3, 4e-3, 180.0);
    let p = 2.6 * PI * 2.0 * r * fs / 8.0;
    let o = Optics::dark_field(FringeValue::new(fs, 532e-9).unwrap());
    let grid = PixelGrid::square(0.0, 0.0, 2.1 * r, 105).unwrap();
    let disk = LoadedDisk::diametric(r, l, p).unwrap();
    let mut img = render_disk(&disk, &o, &grid, &RenderOptions::default()).unwrap();
    img.add_gaussian_noise(0.05, 1).unwrap();
    let setup = InversionSetup::new([0.0, 0.0], r, l, vec![0.5 * PI, 1.5 * PI]);
    let inv = one.install(|| invert(&img, &grid, &o, &setup).unwrap());
    let (mn, md) = one.install(|| time(10, || invert(&img, &grid, &o, &setup).unwrap()));
    println!(
        "invert 1 disk ({} px, 2 contacts, scan + {} LM starts, {} evaluations), 1 thread: min {:.2} ms, median {:.2} ms; |F| = {:.4} N (true {:.4} N)",
        inv.pixels,
        inv.starts,
        inv.evaluations,
        mn * 1e3,
        md * 1e3,
        inv.contacts[0].magnitude_n,
        p
    );

    // three equal normal contacts at 90°, 210°, 330° (balanced), exact balance: 3 free parameters
    let three = LoadedDisk::new(
        r,
        l,
        [90.0f64, 210.0, 330.0]
            .iter()
            .map(|b| RimContact::normal(b.to_radians(), 1.6).unwrap())
            .collect(),
    )
    .unwrap();
    let mut img3 = render_disk(&three, &o, &grid, &RenderOptions::default()).unwrap();
    img3.add_gaussian_noise(0.05, 2).unwrap();
    let setup3 = InversionSetup::new(
        [0.0, 0.0],
        r,
        l,
        three.contacts.iter().map(|c| c.angle_rad).collect(),
    );
    let inv3 = one.install(|| invert(&img3, &grid, &o, &setup3).unwrap());
    let (mn, md) = one.install(|| time(10, || invert(&img3, &grid, &o, &setup3).unwrap()));
    println!(
        "invert 1 disk, 3 contacts ({} starts, {} evaluations), 1 thread: min {:.2} ms, median {:.2} ms; |F| = {:.4}, {:.4}, {:.4} N (true 1.6 N)",
        inv3.starts,
        inv3.evaluations,
        mn * 1e3,
        md * 1e3,
        inv3.contacts[0].magnitude_n,
        inv3.contacts[1].magnitude_n,
        inv3.contacts[2].magnitude_n
    );

    let uneq = unequal_three(r, l);
    let mut img4 = render_disk(&uneq, &o, &grid, &RenderOptions::default()).unwrap();
    img4.add_gaussian_noise(0.05, 3).unwrap();
    let setup4 = InversionSetup::new(
        [0.0, 0.0],
        r,
        l,
        uneq.contacts.iter().map(|c| c.angle_rad).collect(),
    );
    let inv4 = one.install(|| invert(&img4, &grid, &o, &setup4).unwrap());
    let (mn, md) = one.install(|| time(5, || invert(&img4, &grid, &o, &setup4).unwrap()));
    let worst = inv4
        .contacts
        .iter()
        .zip(&uneq.contacts)
        .map(|(e, t)| (e.magnitude_n - t.magnitude()).abs() / t.magnitude())
        .fold(0.0, f64::max);
    println!(
        "invert 1 disk, 3 unequal inclined contacts ({} starts, {} evaluations), 1 thread: min {:.2} ms, median {:.2} ms; worst |F| error {:.2} %",
        inv4.starts,
        inv4.evaluations,
        mn * 1e3,
        md * 1e3,
        worst * 100.0
    );
}
