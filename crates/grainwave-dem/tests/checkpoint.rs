//! Checkpoint/restart: N steps, checkpoint, restore onto a freshly built system, M steps
//! equals N + M uninterrupted steps bit for bit (positions, velocities, angular velocities,
//! forces, torques, tangential history, wall states, clock, ledger), at 1 and 2 threads, in
//! 2-D and 3-D.
use grainwave_dem::contact::NormalModel;
use grainwave_dem::contact::tangential::TangentialModel;
use grainwave_dem::{
    Checkpoint, CheckpointArray, Material, Servo, Shape, SimBox, Species, System, SystemBuilder, Wall,
    WallMotion,
};
use rand::{RngExt, SeedableRng};

fn soft() -> Material {
    Material {
        young_modulus_pa: 1.4e6,
        poisson_ratio: 0.4,
        density_kg_m3: 800.0,
    }
}

/// Polydisperse disks in a periodic-x box between a floor and a servo lid, with gravity,
/// Mindlin friction and dashpots, shaken by random initial velocities.
fn frictional_servo_box() -> SystemBuilder<2> {
    let r = 2e-3;
    let (nx, ny) = (12, 8);
    let width = nx as f64 * 1.95 * r;
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(Species {
        name: "d".into(),
        shape: Shape::Cylinder { length_m: 3e-3 },
        material: soft(),
    });
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
    for j in 0..ny {
        for i in 0..nx {
            let x = (i as f64 + 0.5 + 0.1 * (j % 2) as f64) * 1.95 * r;
            let y = r * 1.1 + j as f64 * 1.95 * r;
            let v = [rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3)];
            b.add_particle([x, y], v, r * rng.random_range(0.9..1.0), s, None);
        }
    }
    b.add_wall(Wall::new("floor", [0.0, 0.0], [0.0, -1.0], WallMotion::Fixed, None).unwrap());
    let servo = Servo {
        target_force_n: 2.0,
        gain: None,
        alpha: 0.02,
        max_speed_m_per_s: 0.5,
    };
    let top = ny as f64 * 1.95 * r + 0.2 * r;
    b.add_wall(Wall::new("lid", [0.0, top], [0.0, 1.0], WallMotion::Servo(servo), None).unwrap());
    b.simbox(SimBox {
        lo: [0.0, f64::NEG_INFINITY],
        hi: [width, f64::INFINITY],
        periodic: [true, false],
    });
    b.gravity([0.0, -9.81])
        .contact(NormalModel::Hertz, 0.5)
        .tangential(
            TangentialModel::Mindlin {
                friction: 0.5,
                damping_ratio: 0.3,
            },
            None,
        )
        .dt(5e-7);
    b
}

/// Enough frictionless disks for the spatial (Hilbert) order and the parallel dense kernel,
/// compressed by a velocity piston in a periodic-x box.
fn dense_piston_box() -> SystemBuilder<2> {
    let r = 1e-3;
    let (nx, ny) = (80, 60);
    let width = nx as f64 * 2.2 * r;
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(Species {
        name: "d".into(),
        shape: Shape::Cylinder { length_m: 2e-3 },
        material: soft(),
    });
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(11);
    for j in 0..ny {
        for i in 0..nx {
            let x = (i as f64 + 0.5) * 2.2 * r + rng.random_range(-0.05..0.05) * r;
            let y = r * 1.2 + j as f64 * 2.2 * r;
            let v = [rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5)];
            b.add_particle([x, y], v, r * rng.random_range(0.9..1.0), s, None);
        }
    }
    b.add_wall(Wall::new("floor", [0.0, 0.0], [0.0, -1.0], WallMotion::Fixed, None).unwrap());
    let top = r * 1.2 + ny as f64 * 2.2 * r;
    b.add_wall(
        Wall::new(
            "piston",
            [0.0, top],
            [0.0, 1.0],
            WallMotion::Velocity {
                velocity: [0.0, -0.5],
            },
            None,
        )
        .unwrap(),
    );
    b.simbox(SimBox {
        lo: [0.0, f64::NEG_INFINITY],
        hi: [width, f64::INFINITY],
        periodic: [true, false],
    });
    b.contact(NormalModel::Hertz, 1.0).dt(5e-7);
    b
}

fn steps(sys: &mut System<2>, n: u64) {
    for _ in 0..n {
        sys.step().unwrap();
    }
}

/// Every array equal bit for bit (so −0.0 ≠ 0.0 and a NaN would show).
fn assert_bitwise(a: &Checkpoint, b: &Checkpoint) {
    let names_a: Vec<_> = a.arrays.keys().collect();
    let names_b: Vec<_> = b.arrays.keys().collect();
    assert_eq!(names_a, names_b);
    for (name, x) in &a.arrays {
        let y = &b.arrays[name];
        match (x, y) {
            (CheckpointArray::F64(x), CheckpointArray::F64(y)) => {
                assert_eq!(x.len(), y.len(), "{name}");
                if let Some(i) = (0..x.len()).find(|&i| x[i].to_bits() != y[i].to_bits()) {
                    panic!("`{name}` differs at {i}: {:e} vs {:e}", x[i], y[i]);
                }
            }
            _ => assert_eq!(x, y, "{name}"),
        }
    }
}

fn f64s<'a>(cp: &'a Checkpoint, name: &str) -> &'a [f64] {
    match &cp.arrays[name] {
        CheckpointArray::F64(v) => v,
        _ => panic!("{name}"),
    }
}

fn u64_of(cp: &Checkpoint, name: &str) -> u64 {
    match &cp.arrays[name] {
        CheckpointArray::U64(v) => v[0],
        _ => panic!("{name}"),
    }
}

/// N + M straight vs N, checkpoint, restore on a new system, M; returns both final checkpoints
/// and the one at N.
fn split_run(make: fn() -> SystemBuilder<2>, n: u64, m: u64, threads: usize) -> [Checkpoint; 3] {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut straight = make().build().unwrap();
        steps(&mut straight, n + m);
        let mut first = make().build().unwrap();
        steps(&mut first, n);
        let mid = first.checkpoint();
        drop(first);
        let mut resumed = make().build().unwrap();
        resumed.restore(&mid).unwrap();
        assert_eq!(resumed.step_count, n);
        steps(&mut resumed, m);
        [straight.checkpoint(), resumed.checkpoint(), mid]
    })
}

#[test]
fn frictional_servo_packing_resumes_bit_for_bit_at_1_and_2_threads() {
    for threads in [1, 2] {
        let [straight, resumed, mid] = split_run(frictional_servo_box, 5000, 5000, threads);
        assert_bitwise(&straight, &resumed);
        // the test means something: the lists were rebuilt after the checkpoint, springs are
        // loaded, the servo lid moves and energy was dissipated
        assert!(u64_of(&straight, "neighbor_builds") > u64_of(&mid, "neighbor_builds") + 2);
        let (fx, fy) = (f64s(&mid, "history_ft_x"), f64s(&mid, "history_ft_y"));
        let loaded = fx
            .iter()
            .zip(fy)
            .filter(|(x, y)| **x != 0.0 || **y != 0.0)
            .count();
        assert!(loaded > 20, "{loaded} loaded tangential springs");
        assert!(f64s(&mid, "wall_speed_n")[1] != 0.0);
        assert!(f64s(&straight, "ledger_j")[2] > 0.0);
        assert!(f64s(&straight, "wall_point_y")[1] != f64s(&mid, "wall_point_y")[1]);
        println!(
            "{threads} thread(s): {} pairs, {} builds",
            f64s(&straight, "history_a").len(),
            u64_of(&straight, "neighbor_builds")
        );
    }
}

#[test]
fn a_restart_without_the_history_differs() {
    // the same restart with the tangential springs zeroed does not reproduce the run: the
    // comparison above can fail
    let mut straight = frictional_servo_box().build().unwrap();
    steps(&mut straight, 2000);
    let mut cp = straight.checkpoint();
    for name in ["history_ft_x", "history_ft_y"] {
        if let Some(CheckpointArray::F64(v)) = cp.arrays.get_mut(name) {
            v.iter_mut().for_each(|x| *x = 0.0);
        }
    }
    let mut resumed = frictional_servo_box().build().unwrap();
    resumed.restore(&cp).unwrap();
    steps(&mut straight, 500);
    steps(&mut resumed, 500);
    assert_ne!(straight.particles.pos[0], resumed.particles.pos[0]);
}

#[test]
fn spatially_ordered_dense_piston_run_resumes_bit_for_bit() {
    for threads in [1, 2] {
        let [straight, resumed, mid] = split_run(dense_piston_box, 300, 300, threads);
        assert_bitwise(&straight, &resumed);
        // slots are not the input order (Hilbert order of ≥ 4096 particles)
        let id = match &mid.arrays["id"] {
            CheckpointArray::U32(v) => v.clone(),
            _ => unreachable!(),
        };
        assert!(id.iter().enumerate().any(|(k, &i)| k as u32 != i));
        assert!(u64_of(&straight, "neighbor_builds") > u64_of(&mid, "neighbor_builds"));
    }
}

#[test]
fn bad_checkpoints_are_refused_with_the_reason() {
    let mut sys = frictional_servo_box().build().unwrap();
    steps(&mut sys, 10);
    let good = sys.checkpoint();
    let err = |cp: &Checkpoint, make: fn() -> SystemBuilder<2>| {
        make().build().unwrap().restore(cp).unwrap_err().to_string()
    };
    let mut cp = good.clone();
    cp.arrays.insert(
        "format".into(),
        CheckpointArray::Str(vec!["grainwave.checkpoint.v9".into()]),
    );
    let e = err(&cp, frictional_servo_box);
    assert!(
        e.contains("format") && e.contains("v9") && e.contains("v1"),
        "{e}"
    );
    let mut cp = good.clone();
    cp.arrays.remove("history_a");
    let e = err(&cp, frictional_servo_box);
    assert!(e.contains("history_a") && e.contains("missing"), "{e}");
    let mut cp = good.clone();
    cp.arrays
        .insert("velocity_x".into(), CheckpointArray::F64(vec![f64::NAN; 96]));
    let e = err(&cp, frictional_servo_box);
    assert!(e.contains("velocity_x") && e.contains("not finite"), "{e}");
    // another scenario: other particles, another time step, no friction
    let e = err(&good, dense_piston_box);
    assert!(e.contains("particles") && e.contains("96"), "{e}");
    let e = err(&good, || {
        let mut b = frictional_servo_box();
        b.dt(1e-7);
        b
    });
    assert!(e.contains("simulation.timestep"), "{e}");
    let e = err(&good, || {
        let mut b = frictional_servo_box();
        b.tangential(TangentialModel::None, None);
        b
    });
    assert!(e.contains("friction"), "{e}");
}

/// Frictional spheres in a closed box (fixed walls on every face) under gravity, shaken.
fn frictional_spheres() -> SystemBuilder<3> {
    let r = 2e-3;
    let n = 4;
    let mut b = SystemBuilder::<3>::new();
    let s = b.add_species(Species {
        name: "s".into(),
        shape: Shape::Sphere,
        material: soft(),
    });
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(5);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let x = [i, j, k].map(|q| r * 1.1 + q as f64 * 1.97 * r);
                let v = [0; 3].map(|_| rng.random_range(-0.3..0.3));
                b.add_particle(x, v, r * rng.random_range(0.9..1.0), s, None);
            }
        }
    }
    let side = 2.0 * r * 0.05 + n as f64 * 1.97 * r;
    for c in 0..3 {
        let lo = [0.0; 3];
        let mut hi = [0.0; 3];
        hi[c] = side;
        let mut nlo = [0.0; 3];
        nlo[c] = -1.0;
        let mut nhi = [0.0; 3];
        nhi[c] = 1.0;
        b.add_wall(Wall::new(format!("lo{c}"), lo, nlo, WallMotion::Fixed, None).unwrap());
        b.add_wall(Wall::new(format!("hi{c}"), hi, nhi, WallMotion::Fixed, None).unwrap());
    }
    b.gravity([0.0, 0.0, -9.81])
        .contact(NormalModel::Hertz, 0.6)
        .tangential(
            TangentialModel::Mindlin {
                friction: 0.4,
                damping_ratio: 0.2,
            },
            None,
        )
        .dt(5e-7);
    b
}

#[test]
fn frictional_spheres_in_3d_resume_bit_for_bit() {
    let (n, m) = (3000, 3000);
    let mut straight = frictional_spheres().build().unwrap();
    steps3(&mut straight, n + m);
    let mut first = frictional_spheres().build().unwrap();
    steps3(&mut first, n);
    let mid = first.checkpoint();
    let mut resumed = frictional_spheres().build().unwrap();
    resumed.restore(&mid).unwrap();
    steps3(&mut resumed, m);
    assert_bitwise(&straight.checkpoint(), &resumed.checkpoint());
    let loaded = f64s(&mid, "history_a").iter().filter(|a| **a != 0.0).count();
    assert!(loaded > 20, "{loaded} loaded springs");
    assert!(f64s(&mid, "angular_velocity_x").iter().any(|w| *w != 0.0));
}

fn steps3(sys: &mut System<3>, n: u64) {
    for _ in 0..n {
        sys.step().unwrap();
    }
}
