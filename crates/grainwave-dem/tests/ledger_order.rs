//! The energy ledger is booked to the integrator's order: with friction and dashpots its
//! error falls as Δt² (velocity Verlet), not as Δt.
use grainwave_dem::contact::NormalModel;
use grainwave_dem::contact::tangential::TangentialModel;
use grainwave_dem::measure::EnergyMonitor;
use grainwave_dem::{Material, Shape, Species, SystemBuilder, Wall, WallMotion};

/// 27 soft spheres (t_c ≈ 0.9 ms at 0.1 m/s) thrown into a box under gravity with friction, Mindlin damping and
/// Tsuji dashpots; returns the largest ledger error relative to the energy scale, and the
/// energy dissipated relative to the initial energy, after `duration` s at step `dt`.
fn ledger_error(dt: f64, duration: f64, friction: Option<f64>, restitution: f64) -> (f64, f64) {
    let r = 2e-3;
    let mut b = SystemBuilder::<3>::new();
    let s = b.add_species(Species {
        name: "s".into(),
        shape: Shape::Sphere,
        material: Material {
            young_modulus_pa: 1.4e6,
            poisson_ratio: 0.4,
            density_kg_m3: 800.0,
        },
    });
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
                    [0.05 * jitter / 1e-4, 0.02 * (h as f64 - 1.0), -0.1],
                    r,
                    s,
                    None,
                );
                k += 1;
            }
        }
    }
    let walls = [
        ("floor", [0.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        ("x0", [0.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        ("x1", [0.021, 0.0, 0.0], [1.0, 0.0, 0.0]),
        ("y0", [0.0, 0.0, 0.0], [0.0, -1.0, 0.0]),
        ("y1", [0.0, 0.021, 0.0], [0.0, 1.0, 0.0]),
    ];
    for (n, p, nrm) in walls {
        b.add_wall(Wall::new(n, p, nrm, WallMotion::Fixed, None).unwrap());
    }
    b.gravity([0.0, 0.0, -9.81])
        .contact(NormalModel::Hertz, restitution)
        .dt(dt)
        .tangential(
            match friction {
                Some(friction) => TangentialModel::Mindlin {
                    friction,
                    damping_ratio: 0.5,
                },
                None => TangentialModel::None,
            },
            None,
        );
    let mut sys = b.build().unwrap();
    let mut mon = EnergyMonitor::new(&sys);
    let steps = (duration / dt).round() as u64;
    for _ in 0..steps {
        sys.step().unwrap();
        mon.observe(&sys);
    }
    (
        mon.max_relative_drift(&sys),
        sys.ledger().dissipated_j / sys.ledger().initial_j,
    )
}

#[test]
fn friction_and_dashpot_work_is_booked_to_second_order() {
    for (mu, e) in [(Some(0.4), 0.6), (Some(0.4), 1.0), (Some(0.0), 0.6), (None, 0.6)] {
        let errs: Vec<(f64, f64)> = [1e-5, 5e-6, 2.5e-6]
            .iter()
            .map(|&dt| ledger_error(dt, 0.03, mu, e))
            .collect();
        println!("mu {mu:?} e {e}: (error, dissipated/E0) at dt, dt/2, dt/4: {errs:?}");
        // a tenth of the initial energy or more is dissipated: the booking matters
        assert!(errs.iter().all(|x| x.1 > 0.1), "{errs:?}");
        // closed to the documented 3e-3 already at t_c/90 ...
        assert!(
            errs[0].0 < 3e-3,
            "mu {mu:?} e {e}: ledger error {:.3e}",
            errs[0].0
        );
        // ... and falling as Δt² (a first-order booking halves it per halving)
        for k in 0..2 {
            let ratio = errs[k].0 / errs[k + 1].0;
            assert!(
                ratio > 3.3,
                "mu {mu:?} e {e}: the error fell by {ratio:.2} when Δt halved: {errs:?}"
            );
        }
    }
}
