//! The logarithmic line law between cylinders (`NormalModel::HertzCylinderLog`, physics.md
//! §1) in the engine: a binary collision against the integral of the law's own energy,
//! a disk resting on a rigid floor at the law's static overlap, energy conservation in a
//! compressed 2-D packing, the law chosen per pair in a mixed system, and the refusals.
mod common;
use common::*;
use grainwave_dem::chain::ChainSpec;
use grainwave_dem::contact::line_log::LogLineContact;
use grainwave_dem::contact::{ContactLaws, NormalModel, PairLaw};
use grainwave_dem::measure::EnergyMonitor;
use grainwave_dem::{Integrator, Material, Shape, SimBox, Species, SystemBuilder, Wall, WallMotion};

const R: f64 = 3e-3;
const L: f64 = 3e-3;

fn disk() -> Shape {
    Shape::Cylinder { length_m: L }
}

fn disk_pair(model: NormalModel, v0: f64) -> ChainSpec {
    let mut s = sphere_chain(2, v0, 1e-4);
    s.species = vec![Species {
        name: "disk".into(),
        shape: disk(),
        material: thesis_material(),
    }];
    s.model = model;
    s
}

fn law() -> LogLineContact {
    let m = thesis_material();
    LogLineContact::new(
        R,
        m.young_modulus_pa,
        m.poisson_ratio,
        R,
        m.young_modulus_pa,
        m.poisson_ratio,
        L,
    )
    .unwrap()
}

#[test]
fn disk_collision_is_the_quadrature_of_the_logarithmic_law() {
    let c = law();
    for v0 in [0.01, 0.1, 1.0] {
        let spec = disk_pair(NormalModel::HertzCylinderLog, v0);
        let (_, layout) = spec.build(1e-9, Integrator::VelocityVerlet).unwrap();
        assert!(matches!(layout.pair_coeff[0].law(), Some(PairLaw::Line(_))));
        let m_star = layout.masses[0] / 2.0;
        // the law's energy integral (grainwave-theory; checked there against a direct RK4
        // integration)
        let col = c.collision(m_star, v0).unwrap();
        let (tc, dm) = (col.contact_time_s, col.max_overlap_m);
        let dt = tc / 400.0;
        let run = run_chain(&spec, dt, 1e-4 / v0 + 1.5 * tc, Integrator::VelocityVerlet);
        let ev = *run.events.events.first().expect("a collision");
        let dur = ev.duration_s().expect("released");
        assert!((dur / tc - 1.0).abs() < 2e-3, "v0 {v0}: t_c {dur} vs {tc}");
        assert!(
            (ev.max_overlap_m / dm - 1.0).abs() < 1e-3,
            "v0 {v0}: δ {} vs {dm}",
            ev.max_overlap_m
        );
        assert!((ev.max_force_n / c.force(dm) - 1.0).abs() < 2e-3);
        // elastic: the disks exchange velocities; the ledger closes
        let v = &run.sys.particles.vel[0];
        assert!(v[0].abs() < 1e-3 * v0 && (v[1] / v0 - 1.0).abs() < 1e-4, "{v:?}");
        let drift = run.energy.max_relative_drift(&run.sys);
        assert!(drift < 1e-4, "energy drift {drift}");
        // the automatic step's cheap bound is a lower bound, and not a loose one
        let bound = grainwave_dem::contact::line_log::collision_time_bound(&c, m_star, v0).unwrap();
        assert!(bound < tc && bound > 0.7 * tc, "v0 {v0}: bound {bound} vs {tc}");
        // softer than the linearised law πE*L/4 at these loads: a longer contact
        let lin = grainwave_theory::linear::collision(layout.pair_coeff[0].k, m_star, v0).unwrap();
        assert!(
            tc > 1.05 * lin.contact_time_s,
            "v0 {v0}: {tc} vs linearised {}",
            lin.contact_time_s
        );
    }
}

#[test]
fn a_disk_on_a_rigid_floor_settles_at_the_logarithmic_static_overlap() {
    let m = thesis_material();
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(Species {
        name: "disk".into(),
        shape: disk(),
        material: m,
    });
    b.add_particle([0.0, R], [0.0; 2], R, s, None);
    b.add_wall(Wall::new("floor", [0.0; 2], [0.0, -1.0], WallMotion::Fixed, None).unwrap());
    b.gravity([0.0, -9.81])
        .contact(NormalModel::HertzCylinderLog, 1.0)
        .numerical_damping(0.3)
        .dt(2e-6);
    let mut sys = b.build().unwrap();
    for _ in 0..50_000 {
        sys.step().unwrap();
    }
    let w = LogLineContact::cylinder_wall(R, m.young_modulus_pa, m.poisson_ratio, L).unwrap();
    let load = sys.particles.mass[0] * 9.81;
    let delta = w.overlap(load);
    let measured = R - sys.particles.pos[1][0];
    assert!((measured / delta - 1.0).abs() < 1e-6, "{measured} vs {delta}");
    // not the linearised law's overlap
    let lin = load / (std::f64::consts::PI * m.plane_strain_modulus() * L / 4.0);
    assert!(
        (measured / lin - 1.0).abs() > 0.05,
        "{measured} vs linearised {lin}"
    );
    assert!((sys.walls[0].normal_force() / load - 1.0).abs() < 1e-6);
}

#[test]
fn a_compressed_disk_packing_conserves_energy() {
    // a triangular lattice of disks squeezed by 1 % in a periodic box, with random velocities
    let m = thesis_material();
    let (nx, ny) = (8usize, 8usize);
    let a = 2.0 * R * 0.99;
    let h = a * 3f64.sqrt() / 2.0;
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(Species {
        name: "disk".into(),
        shape: disk(),
        material: m,
    });
    let mut rng = 12345u64;
    let mut rand = || {
        rng = rng
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for j in 0..ny {
        for i in 0..nx {
            let x = (i as f64 + 0.5 * (j % 2) as f64) * a;
            b.add_particle([x, j as f64 * h], [0.05 * rand(), 0.05 * rand()], R, s, None);
        }
    }
    b.simbox(SimBox::new([0.0, -0.5 * h], [nx as f64 * a, (ny as f64 - 0.5) * h], [true; 2]).unwrap())
        .contact(NormalModel::HertzCylinderLog, 1.0)
        .dt(2e-7);
    let mut sys = b.build().unwrap();
    let mut energy = EnergyMonitor::new(&sys);
    for _ in 0..20_000 {
        sys.step().unwrap();
        energy.observe(&sys);
    }
    assert!(sys.elastic_energy() > 0.0);
    let drift = energy.max_relative_drift(&sys);
    assert!(drift < 1e-6, "drift {drift}");
}

#[test]
fn each_pair_gets_its_own_law_and_bad_combinations_are_refused() {
    let m = thesis_material();
    let species = vec![
        Species {
            name: "disk".into(),
            shape: disk(),
            material: m,
        },
        Species {
            name: "bead".into(),
            shape: Shape::Sphere,
            material: m,
        },
    ];
    let laws = ContactLaws::new(NormalModel::HertzCylinderLog, 1.0, &species, &[None]).unwrap();
    let dd = laws.pair(0, R, 1e-4, 0, 2.0 * R, 4e-4);
    assert!(matches!(dd.law(), Some(PairLaw::Line(_))));
    let own = LogLineContact::new(
        R,
        m.young_modulus_pa,
        m.poisson_ratio,
        2.0 * R,
        m.young_modulus_pa,
        m.poisson_ratio,
        L,
    )
    .unwrap();
    assert_eq!(dd.line, Some(own));
    assert_eq!(laws.pair(1, R, 1e-4, 1, R, 1e-4).law(), Some(PairLaw::Hertz));
    assert_eq!(laws.pair(0, R, 1e-4, 1, R, 1e-4).law(), Some(PairLaw::Hertz));
    let w = laws.wall(0, 0, R, 1e-4);
    assert!(matches!(w.law(), Some(PairLaw::Line(_))));
    assert_eq!(
        w.line,
        LogLineContact::cylinder_wall(R, m.young_modulus_pa, m.poisson_ratio, L).ok()
    );
    assert!(!laws.is_uniform());
    // the linearised model keeps the thesis's law
    let lin = ContactLaws::new(NormalModel::Hertz, 1.0, &species, &[None]).unwrap();
    assert_eq!(lin.pair(0, R, 1e-4, 0, R, 1e-4).law(), Some(PairLaw::Linear));
    // elastic only; rigid walls only
    let e = ContactLaws::new(NormalModel::HertzCylinderLog, 0.8, &species, &[None]).unwrap_err();
    assert!(e.to_string().contains("contact.restitution"), "{e}");
    let steel = Material {
        young_modulus_pa: 2e11,
        poisson_ratio: 0.3,
        density_kg_m3: 7800.0,
    };
    let e = ContactLaws::new(NormalModel::HertzCylinderLog, 1.0, &species, &[Some(steel)]).unwrap_err();
    assert!(e.to_string().contains("walls.material"), "{e}");
    // spheres only: the model is plain Hertz (damping allowed)
    assert!(ContactLaws::new(NormalModel::HertzCylinderLog, 0.8, &species[1..], &[None]).is_ok());
}
