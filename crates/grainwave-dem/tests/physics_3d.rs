//! 2-D and 3-D physics against closed forms: energy conservation in a periodic packing, a
//! sphere at rest on a plane, rolling on an incline, servo walls, periodic images, and bad input.
use grainwave_dem::contact::tangential::TangentialModel;
use grainwave_dem::contact::{LinearStiffness, NormalModel};
use grainwave_dem::measure::EnergyMonitor;
use grainwave_dem::{Material, Servo, Shape, SimBox, Species, SystemBuilder, Wall, WallMotion};

fn glass() -> Material {
    Material {
        young_modulus_pa: 63e9,
        poisson_ratio: 0.23,
        density_kg_m3: 2500.0,
    }
}

fn soft() -> Material {
    Material {
        young_modulus_pa: 1.4e6,
        poisson_ratio: 0.4,
        density_kg_m3: 800.0,
    }
}

fn sphere(m: Material) -> Species {
    Species {
        name: "s".into(),
        shape: Shape::Sphere,
        material: m,
    }
}

/// A small jittered fcc block in a periodic cube, slightly compressed, with random velocities.
fn fcc_packing(cells: usize, seed: u64) -> SystemBuilder<3> {
    let d = 3e-3;
    let a = 2f64.sqrt() * d * (1.0 - 2e-4);
    let l = cells as f64 * a;
    let mut b = SystemBuilder::<3>::new();
    let s = b.add_species(sphere(glass()));
    let mut state = seed;
    let mut rnd = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    for i in 0..cells {
        for j in 0..cells {
            for k in 0..cells {
                for off in [[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]] {
                    let x = [
                        (i as f64 + off[0]) * a,
                        (j as f64 + off[1]) * a,
                        (k as f64 + off[2]) * a,
                    ];
                    let x = x.map(|v| (v + 1e-4 * d * rnd()).rem_euclid(l));
                    let v = [0.02 * rnd(), 0.02 * rnd(), 0.02 * rnd()];
                    b.add_particle(x, v, 0.5 * d * (1.0 + 1e-4 * rnd()), s, None);
                }
            }
        }
    }
    b.simbox(SimBox::new([0.0; 3], [l; 3], [true; 3]).unwrap())
        .skin(0.3e-3);
    b
}

#[test]
fn periodic_packing_conserves_energy_without_drift() {
    let mut b = fcc_packing(4, 7);
    b.dt(1e-8);
    let mut sys = b.build().unwrap();
    assert!(
        sys.neighbors().pairs.len() >= 6 * 256,
        "every sphere has its 12 contacts: {}",
        sys.neighbors().pairs.len()
    );
    let mut mon = EnergyMonitor::new(&sys);
    let mut first = 0.0;
    for step in 1..=4000 {
        sys.step().unwrap();
        mon.observe(&sys);
        if step == 1000 {
            first = mon.max_error_j;
        }
    }
    let drift = mon.max_relative_drift(&sys);
    println!(
        "max relative drift {drift:.3e}, first quarter {first:.3e}, whole {:.3e}",
        mon.max_error_j
    );
    assert!(drift < 1e-6, "drift {drift}");
    assert!(
        mon.max_error_j < 3.0 * first.max(1e-30),
        "error grows with time: {first:e} → {:e}",
        mon.max_error_j
    );
}

#[test]
fn pair_across_the_periodic_boundary_feels_the_interior_force() {
    let force_on_first = |x0: f64, x1: f64| {
        let mut b = SystemBuilder::<3>::new();
        let s = b.add_species(sphere(glass()));
        b.add_particle([x0, 0.01, 0.01], [0.0; 3], 1.5e-3, s, None);
        b.add_particle([x1, 0.01, 0.01], [0.0; 3], 1.5e-3, s, None);
        b.simbox(SimBox::new([0.0; 3], [0.02; 3], [true; 3]).unwrap())
            .dt(1e-8);
        let sys = b.build().unwrap();
        sys.particles.force_on(0)
    };
    let inside = force_on_first(0.01, 0.01 + 2.9e-3);
    let across = force_on_first(0.02 - 1.45e-3, 1.45e-3);
    assert!(inside[0] < 0.0, "repulsive: {inside:?}");
    for c in 0..3 {
        assert!(
            (inside[c] - across[c]).abs() <= 1e-12 * inside[0].abs(),
            "{inside:?} vs {across:?}"
        );
    }
}

#[test]
fn a_sphere_resting_on_a_plane_settles_at_the_static_hertz_overlap() {
    let r = 3e-3;
    let mut b = SystemBuilder::<3>::new();
    let s = b.add_species(sphere(soft()));
    b.add_particle([0.0, 0.0, r], [0.0; 3], r, s, None);
    b.add_wall(Wall::new("floor", [0.0; 3], [0.0, 0.0, -1.0], WallMotion::Fixed, None).unwrap());
    b.gravity([0.0, 0.0, -9.81])
        .contact(NormalModel::Hertz, 0.3)
        .dt(2e-6);
    let mut sys = b.build().unwrap();
    for _ in 0..100_000 {
        sys.step().unwrap();
    }
    let m = sys.particles.mass[0];
    let k = 4.0 / 3.0 * soft().plane_strain_modulus() * r.sqrt();
    let delta = (m * 9.81 / k).powf(2.0 / 3.0);
    let measured = r - sys.particles.pos[2][0];
    println!("overlap {measured:e} vs static {delta:e}");
    assert!((measured / delta - 1.0).abs() < 1e-3, "{measured} vs {delta}");
    assert!(sys.particles.vel[2][0].abs() < 1e-6);
}

/// Acceleration down an incline of angle θ: a body resting on a floor, gravity tilted.
fn incline_acceleration<const D: usize>(shape: Shape, theta: f64, mu: f64) -> f64 {
    let r = 3e-3;
    let mut b = SystemBuilder::<D>::new();
    let s = b.add_species(Species {
        name: "b".into(),
        shape,
        material: soft(),
    });
    let g = 9.81;
    let mut pos = [0.0; D];
    let mut normal = [0.0; D];
    let mut grav = [0.0; D];
    let up = D - 1;
    normal[up] = -1.0;
    grav[0] = g * theta.sin();
    grav[up] = -g * theta.cos();
    // start at the static overlap of the normal load
    let mass = soft().density_kg_m3 * shape.volume(r);
    let e = soft().plane_strain_modulus();
    let delta = match shape {
        Shape::Sphere => (mass * g * theta.cos() / (4.0 / 3.0 * e * r.sqrt())).powf(2.0 / 3.0),
        Shape::Cylinder { length_m } => mass * g * theta.cos() / (std::f64::consts::PI * e * length_m / 4.0),
    };
    pos[up] = r - delta;
    b.add_particle(pos, [0.0; D], r, s, None);
    b.add_wall(Wall::new("floor", [0.0; D], normal, WallMotion::Fixed, None).unwrap());
    let model = match shape {
        Shape::Sphere => NormalModel::Hertz,
        Shape::Cylinder { .. } => NormalModel::Linear(LinearStiffness::Material),
    };
    b.gravity(grav).contact(model, 0.2).dt(2e-6);
    b.tangential(
        TangentialModel::Mindlin {
            friction: mu,
            damping_ratio: 1.0,
        },
        None,
    );
    let mut sys = b.build().unwrap();
    let (t0, t1) = (0.02, 0.06);
    let (mut x0, mut v0) = (0.0, 0.0);
    while sys.time < t1 {
        sys.step().unwrap();
        if (sys.time - t0).abs() < 0.5 * sys.dt {
            x0 = sys.particles.pos[0][0];
            v0 = sys.particles.vel[0][0];
        }
    }
    // x(t) = x0 + v0 (t − t0) + a (t − t0)²/2
    let dt = sys.time - t0;
    2.0 * (sys.particles.pos[0][0] - x0 - v0 * dt) / (dt * dt)
}

#[test]
fn a_sphere_rolls_without_slipping_at_five_sevenths() {
    let th = 10f64.to_radians();
    let a = incline_acceleration::<3>(Shape::Sphere, th, 0.5);
    let want = 5.0 / 7.0 * 9.81 * th.sin();
    println!("sphere: a = {a}, 5/7 g sinθ = {want}");
    assert!((a / want - 1.0).abs() < 5e-3, "{a} vs {want}");
}

#[test]
fn a_sphere_slips_beyond_tan_theta_seven_halves_mu() {
    let mu: f64 = 0.05;
    let th = (3.5 * mu).atan() * 1.5;
    let a = incline_acceleration::<3>(Shape::Sphere, th, mu);
    let want = 9.81 * (th.sin() - mu * th.cos());
    println!("slipping sphere: a = {a}, g(sinθ − μcosθ) = {want}");
    assert!((a / want - 1.0).abs() < 5e-3, "{a} vs {want}");
    // just below the threshold it still rolls
    let th = (3.5 * mu).atan() * 0.8;
    let a = incline_acceleration::<3>(Shape::Sphere, th, mu);
    assert!((a / (5.0 / 7.0 * 9.81 * th.sin()) - 1.0).abs() < 5e-3);
}

#[test]
fn a_disk_rolls_at_two_thirds() {
    let th = 10f64.to_radians();
    let a = incline_acceleration::<2>(Shape::Cylinder { length_m: 3e-3 }, th, 0.5);
    let want = 2.0 / 3.0 * 9.81 * th.sin();
    println!("disk: a = {a}, 2/3 g sinθ = {want}");
    assert!((a / want - 1.0).abs() < 5e-3, "{a} vs {want}");
}

#[test]
fn a_servo_wall_holds_its_target_force() {
    // a column of disks between a fixed floor and a servo lid, no gravity
    let r = 3e-3;
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(Species {
        name: "d".into(),
        shape: Shape::Cylinder { length_m: 3e-3 },
        material: soft(),
    });
    for i in 0..5 {
        b.add_particle(
            [0.0, r + 2.0 * r * i as f64 + 1e-4 * i as f64],
            [0.0; 2],
            r,
            s,
            None,
        );
    }
    let target = 0.5;
    b.add_wall(Wall::new("floor", [0.0, 0.0], [0.0, -1.0], WallMotion::Fixed, None).unwrap());
    let servo = Servo {
        target_force_n: target,
        gain: None,
        alpha: 0.002,
        max_speed_m_per_s: 0.05,
    };
    b.add_wall(
        Wall::new(
            "lid",
            [0.0, 10.0 * r + 1e-3],
            [0.0, 1.0],
            WallMotion::Servo(servo),
            None,
        )
        .unwrap(),
    );
    b.contact(NormalModel::Hertz, 0.3).dt(1e-6);
    let mut sys = b.build().unwrap();
    let mut worst: f64 = 0.0;
    for step in 0..200_000 {
        sys.step().unwrap();
        if step > 150_000 {
            worst = worst.max((sys.walls[1].normal_force() / target - 1.0).abs());
        }
    }
    println!("servo: worst relative error in steady state {worst:.2e}");
    assert!(worst < 0.01, "{worst}");
    // the floor carries the same force
    assert!((sys.walls[0].normal_force() / target - 1.0).abs() < 0.01);
}

#[test]
fn bad_input_names_the_problem() {
    let e = Wall::<3>::new("walls.0", [0.0; 3], [0.0; 3], WallMotion::Fixed, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("walls.0.normal"), "{e}");
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(sphere(soft()));
    b.add_particle([0.5, 0.5], [0.0; 2], 1e-3, s, None);
    b.simbox(SimBox::new([0.0; 2], [0.1; 2], [false; 2]).unwrap())
        .dt(1e-6);
    let e = b.clone().build().unwrap_err().to_string();
    assert!(e.contains("outside the box"), "{e}");
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(sphere(soft()));
    b.add_particle([0.05, 0.05], [0.0; 2], 1e-3, s, None).to_string();
    b.dt(1e-6).tangential(
        TangentialModel::Mindlin {
            friction: -0.1,
            damping_ratio: 0.0,
        },
        None,
    );
    let e = b.build().unwrap_err().to_string();
    assert!(e.contains("contact.friction"), "{e}");
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(sphere(soft()));
    b.add_particle([0.05, 0.05], [0.0; 2], 1e-3, s, None);
    b.add_wall(Wall::new("bottom", [0.0, 0.0], [0.0, -1.0], WallMotion::Fixed, None).unwrap());
    b.add_wall(Wall::new("top", [0.0, -0.01], [0.0, 1.0], WallMotion::Fixed, None).unwrap());
    b.dt(1e-6);
    let e = b.build().unwrap_err().to_string();
    assert!(
        e.contains("top") && (e.contains("overlap") || e.contains("outside")),
        "{e}"
    );
}

/// Frequency of a standing wave u = A sin(qx) along `comp` in a compressed hexagonal crystal
/// of disks with linear contacts (stiffness k), from the zero crossings of its mode amplitude.
fn hex_mode_frequency(nx: usize, ny: usize, comp: usize) -> (f64, f64, f64, f64) {
    let r = 3e-3;
    let k = 2000.0;
    // a small static overlap: the pre-stress F₀ = kδ₀ adds a geometric term −F₀/ℓ to the
    // transverse stiffness, which the central-force formulas of physics.md §4 leave out
    // (at δ₀ = 2e-5 m it lowers ω_T by 0.5 %; at 2e-6 m by 0.05 %)
    let d0 = 2e-6;
    let l = 2.0 * r - d0;
    let (lx, ly) = (nx as f64 * l, ny as f64 * l * 3f64.sqrt() / 2.0);
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(Species {
        name: "d".into(),
        shape: Shape::Cylinder { length_m: 3e-3 },
        material: soft(),
    });
    let q = 2.0 * std::f64::consts::PI / lx;
    let amp = 1e-7;
    for j in 0..ny {
        for i in 0..nx {
            let x = (i as f64 + 0.5 * (j % 2) as f64) * l;
            let y = j as f64 * l * 3f64.sqrt() / 2.0;
            let mut p = [x, y];
            p[comp] += amp * (q * x).sin();
            b.add_particle([p[0].rem_euclid(lx), p[1].rem_euclid(ly)], [0.0; 2], r, s, None);
        }
    }
    b.simbox(SimBox::new([0.0; 2], [lx, ly], [true; 2]).unwrap())
        .contact(NormalModel::Linear(LinearStiffness::Pair(k)), 1.0)
        .dt(2e-6);
    let mut sys = b.build().unwrap();
    let m = sys.particles.mass[0];
    let x0: Vec<f64> = (0..sys.particles.len())
        .map(|i| (i % nx) as f64 * l + 0.5 * ((i / nx) % 2) as f64 * l)
        .collect();
    let base: Vec<f64> = (0..sys.particles.len())
        .map(|i| {
            if comp == 0 {
                x0[i]
            } else {
                ((i / nx) as f64) * l * 3f64.sqrt() / 2.0
            }
        })
        .collect();
    let mode = |sys: &grainwave_dem::System<2>| -> f64 {
        (0..sys.particles.len())
            .map(|i| {
                let u = sys.particles.pos[comp][i] - base[i];
                let u = u - if comp == 0 { lx } else { ly } * (u / if comp == 0 { lx } else { ly }).round();
                u * (q * x0[i]).sin()
            })
            .sum()
    };
    let mut crossings = Vec::new();
    let mut prev = mode(&sys);
    while crossings.len() < 7 {
        sys.step().unwrap();
        let now = mode(&sys);
        if prev > 0.0 && now <= 0.0 || prev < 0.0 && now >= 0.0 {
            crossings.push(sys.time - sys.dt * now / (now - prev));
        }
        prev = now;
    }
    let period = 2.0 * (crossings[6] - crossings[0]) / 6.0;
    (2.0 * std::f64::consts::PI / period, q, l, (k / m))
}

#[test]
fn hexagonal_crystal_carries_sound_at_the_lattice_speeds() {
    for (comp, name) in [(0, "longitudinal"), (1, "transverse")] {
        let (w, q, l, k_over_m) = hex_mode_frequency(24, 4, comp);
        let (cl, ct) = grainwave_theory::lattice::hexagonal_speeds(l, k_over_m, 1.0).unwrap();
        let (wl, wt) = grainwave_theory::lattice::hexagonal_dispersion(q, 0.0, l, k_over_m, 1.0).unwrap();
        let (c_long, w_exact) = if comp == 0 { (cl, wl) } else { (ct, wt) };
        println!(
            "{name}: c = {:.5} m/s, long-wave {c_long:.5} m/s; ω = {w:.3} vs lattice {w_exact:.3} rad/s",
            w / q
        );
        // the exact lattice dispersion, and the long-wave speed (qℓ = 0.26 lowers it by ~0.5 %)
        assert!((w / w_exact - 1.0).abs() < 1e-3, "{name}: ω {w} vs {w_exact}");
        assert!(
            (w / q / c_long - 1.0).abs() < 1e-2,
            "{name}: {} vs {c_long}",
            w / q
        );
    }
}

#[test]
fn sphere_cylinder_collision_uses_the_elliptical_hertz_stiffness() {
    let (rs, rc, v0) = (1.5e-3, 3e-3, 0.5);
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(Species {
        name: "sphere".into(),
        shape: Shape::Sphere,
        material: soft(),
    });
    let c = b.add_species(Species {
        name: "disk".into(),
        shape: Shape::Cylinder { length_m: 3e-3 },
        material: soft(),
    });
    b.add_particle([0.0, 0.0], [v0, 0.0], rs, s, None);
    b.add_particle([rs + rc + 1e-5, 0.0], [0.0, 0.0], rc, c, None);
    b.contact(NormalModel::Hertz, 1.0).dt(2e-7).record_contacts(true);
    let mut sys = b.build().unwrap();
    let mut events = grainwave_dem::measure::ContactEvents::new(&sys);
    while sys.time < 5e-3 {
        sys.step().unwrap();
        events.observe(&sys);
    }
    let e_star = soft().effective_modulus(&soft());
    let contact =
        grainwave_theory::sphere_cylinder::EllipticalContact::sphere_cylinder(rs, rc, e_star).unwrap();
    let (ms, mc) = (sys.particles.mass[0], sys.particles.mass[1]);
    let th = grainwave_theory::hertz::collision(contact.stiffness, ms * mc / (ms + mc), v0).unwrap();
    let ev = events.events[0];
    println!(
        "sphere–cylinder: t_c {:e} vs {:e}",
        ev.duration_s().unwrap(),
        th.contact_time_s
    );
    assert!((ev.duration_s().unwrap() / th.contact_time_s - 1.0).abs() < 2e-3);
    assert!((ev.max_force_n / th.max_force_n - 1.0).abs() < 2e-3);
}

#[test]
fn energy_ledger_closes_with_friction_rolling_and_damping() {
    // spheres dropped into a box: gravity, friction, rolling resistance, dashpots
    let r = 2e-3;
    let mut b = SystemBuilder::<3>::new();
    let s = b.add_species(sphere(soft()));
    let mut k = 0;
    for i in 0..3 {
        for j in 0..3 {
            for h in 0..3 {
                let jitter = 1e-4 * ((k * 7919 % 13) as f64 - 6.0);
                b.add_particle(
                    [
                        0.006 + 0.0045 * i as f64 + jitter,
                        0.006 + 0.0045 * j as f64 - jitter,
                        0.004 + 0.005 * h as f64,
                    ],
                    [0.05 * jitter / 1e-4, 0.0, -0.1],
                    r,
                    s,
                    None,
                );
                k += 1;
            }
        }
    }
    let box_walls = [
        ("floor", [0.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        ("x0", [0.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        ("x1", [0.021, 0.0, 0.0], [1.0, 0.0, 0.0]),
        ("y0", [0.0, 0.0, 0.0], [0.0, -1.0, 0.0]),
        ("y1", [0.0, 0.021, 0.0], [0.0, 1.0, 0.0]),
    ];
    for (n, p, nrm) in box_walls {
        b.add_wall(Wall::new(n, p, nrm, WallMotion::Fixed, None).unwrap());
    }
    b.gravity([0.0, 0.0, -9.81])
        .contact(NormalModel::Hertz, 0.6)
        .dt(1e-6)
        .tangential(
            TangentialModel::Mindlin {
                friction: 0.4,
                damping_ratio: 0.5,
            },
            Some(grainwave_dem::contact::tangential::Rolling {
                coefficient: 0.01,
                omega0: 1.0,
            }),
        );
    let mut sys = b.build().unwrap();
    let mut mon = EnergyMonitor::new(&sys);
    for _ in 0..60_000 {
        sys.step().unwrap();
        mon.observe(&sys);
    }
    let drift = mon.max_relative_drift(&sys);
    println!(
        "friction: dissipated {:.3e} J of {:.3e} J, ledger error {drift:.2e}",
        sys.ledger().dissipated_j,
        sys.ledger().initial_j
    );
    assert!(sys.ledger().dissipated_j > 0.1 * (sys.ledger().initial_j - sys.total_energy()).abs());
    assert!(drift < 5e-3, "ledger error {drift}");
}
