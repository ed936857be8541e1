//! Packing preparation against physics: jammed packings at a target pressure (and down to
//! p/E* = 1e-6) in mechanical equilibrium, random close packing and isostaticity, frictional
//! packings looser, virial stress against wall forces and a lattice's closed form,
//! deposition carrying the weight, tapping, load cycles, reproducibility, bad input.
//!
//! Finite size: the systems are small (256 spheres, 400 disks) to keep the suite fast. For
//! N = 256 frictionless spheres φ_J scatters by about ±0.005 around 0.64 between seeds and
//! the isostatic count is 2D(1 − 1/N'), so the bands below are a few times that scatter.
use grainwave_dem::contact::tangential::TangentialModel;
use grainwave_dem::contact::{LinearStiffness, NormalModel};
use grainwave_dem::prepare::compress::{Deformation, WallCompressOptions, compress_walls};
use grainwave_dem::prepare::*;
use grainwave_dem::{Material, Shape, SimBox, Species, System, SystemBuilder, Wall, WallMotion};

fn glass() -> Material {
    Material {
        young_modulus_pa: 63e9,
        poisson_ratio: 0.23,
        density_kg_m3: 2500.0,
    }
}

fn ps4() -> Material {
    Material {
        young_modulus_pa: 4e6,
        poisson_ratio: 0.5,
        density_kg_m3: 1000.0,
    }
}

/// N monodisperse glass spheres (R = 1.5 mm) at φ = 0.3 in a periodic cube.
fn spheres(n: usize, seed: u64, mu: f64) -> System<3> {
    let r: f64 = 1.5e-3;
    let l = (n as f64 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) / 0.3).cbrt();
    let spec = MixtureSpec::<3> {
        components: vec![Component {
            species: 0,
            shape: Shape::Sphere,
            radius: RadiusDist::Fixed(r),
            fraction: 1.0,
        }],
        basis: RatioBasis::Number,
        amount: Amount::Count(n),
        lo: [0.0; 3],
        hi: [l; 3],
        periodic: [true; 3],
        gap_m: 0.0,
        max_attempts: 10_000,
    };
    let placed = mixture::insert(&spec, &[], &mut random::seeded(seed)).unwrap();
    let mut b = SystemBuilder::<3>::new();
    let s = b.add_species(Species {
        name: "glass".into(),
        shape: Shape::Sphere,
        material: glass(),
    });
    for q in &placed {
        b.add_particle(q.pos, [0.0; 3], q.radius, s, None);
    }
    b.simbox(SimBox::new([0.0; 3], [l; 3], [true; 3]).unwrap())
        .dt(1e-7);
    if mu > 0.0 {
        b.tangential(
            TangentialModel::Mindlin {
                friction: mu,
                damping_ratio: 0.0,
            },
            None,
        );
    }
    b.build().unwrap()
}

/// N bidisperse PS-4 disks (R and 1.4R, 50:50 by number, thickness 3 mm) at φ = 0.5.
fn disks(n: usize, seed: u64, periodic: bool) -> SystemBuilder<2> {
    let r = 3e-3;
    let cyl = Shape::Cylinder { length_m: 3e-3 };
    let l = (n as f64 * 0.5 * std::f64::consts::PI * r * r * (1.0 + 1.96) / 0.5).sqrt();
    let spec = MixtureSpec::<2> {
        components: vec![
            Component {
                species: 0,
                shape: cyl,
                radius: RadiusDist::Fixed(r),
                fraction: 1.0,
            },
            Component {
                species: 0,
                shape: cyl,
                radius: RadiusDist::Fixed(1.4 * r),
                fraction: 1.0,
            },
        ],
        basis: RatioBasis::Number,
        amount: Amount::Count(n),
        lo: [0.0; 2],
        hi: [l; 2],
        periodic: [periodic; 2],
        gap_m: 0.0,
        max_attempts: 10_000,
    };
    let placed = mixture::insert(&spec, &[], &mut random::seeded(seed)).unwrap();
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(Species {
        name: "ps4".into(),
        shape: cyl,
        material: ps4(),
    });
    for q in &placed {
        b.add_particle(q.pos, [0.0; 2], q.radius, s, None);
    }
    b.simbox(SimBox::new([0.0; 2], [l; 2], [periodic; 2]).unwrap())
        .dt(1e-6);
    b
}

fn e_star(m: Material) -> f64 {
    m.effective_modulus(&m)
}

#[test]
fn frictionless_spheres_jam_at_rcp_isostatic_at_low_pressure() {
    let mut sys = spheres(256, 1, 0.0);
    let target = 1e-6 * e_star(glass());
    let rep = compress(&mut sys, &CompressOptions::new(CompressTarget::Pressure(target))).unwrap();
    let st = stats(&sys);
    assert!(
        (st.pressure_pa / target - 1.0).abs() < 0.02,
        "p = {:e}, target {target:e}",
        st.pressure_pa
    );
    assert!(
        st.residual_ratio < 1e-3,
        "residual {:e} of ⟨f⟩",
        st.residual_ratio
    );
    assert!(st.kinetic_energy_j == 0.0);
    assert!(
        (0.63..=0.65).contains(&st.packing_fraction),
        "φ = {} (random close packing 0.64)",
        st.packing_fraction
    );
    assert!(
        (5.85..=6.3).contains(&st.coordination_no_rattlers),
        "Z = {} without {} rattlers (isostatic 6)",
        st.coordination_no_rattlers,
        st.rattlers
    );
    assert!(st.rattlers < 20);
    // the stress is isotropic and the fabric too (within finite-size noise)
    assert!(st.deviatoric_stress_pa < 0.2 * st.pressure_pa, "{st:?}");
    assert!(st.fabric_anisotropy < 0.15, "{}", st.fabric_anisotropy);
    assert_eq!(rep.packing_fraction, st.packing_fraction);
    let tr: f64 = (0..3).map(|c| st.fabric[c][c]).sum();
    assert!((tr - 1.0).abs() < 1e-12);
}

#[test]
fn frictional_spheres_jam_looser() {
    let mut sys = spheres(256, 2, 0.5);
    let target = 1e-5 * e_star(glass());
    compress(&mut sys, &CompressOptions::new(CompressTarget::Pressure(target))).unwrap();
    let st = stats(&sys);
    assert!((st.pressure_pa / target - 1.0).abs() < 0.02);
    assert!(
        (0.53..0.62).contains(&st.packing_fraction),
        "frictional φ = {} (below random close packing)",
        st.packing_fraction
    );
    assert!(
        (4.0..5.6).contains(&st.coordination_no_rattlers),
        "frictional Z = {} (between D + 1 = 4 and 2D = 6)",
        st.coordination_no_rattlers
    );
    assert_eq!(st.rattler_threshold, 2);
}

#[test]
fn bidisperse_disks_jam_isostatic_and_reproducible() {
    let target = 1e-5 * e_star(ps4());
    let run = || {
        let mut sys = disks(400, 3, true).build().unwrap();
        compress(&mut sys, &CompressOptions::new(CompressTarget::Pressure(target))).unwrap();
        sys
    };
    let sys = run();
    let st = stats(&sys);
    assert!(
        (st.pressure_pa / target - 1.0).abs() < 0.02,
        "{:e}",
        st.pressure_pa
    );
    assert!(st.residual_ratio < 1e-3);
    assert!(
        (0.82..0.86).contains(&st.packing_fraction),
        "φ = {}",
        st.packing_fraction
    );
    assert!(
        (3.85..4.3).contains(&st.coordination_no_rattlers),
        "Z = {} (isostatic 4)",
        st.coordination_no_rattlers
    );
    // same seed, same packing, bit for bit
    let again = run();
    assert_eq!(sys.particles.pos, again.particles.pos);
    assert_eq!(sys.simbox, again.simbox);
}

#[test]
fn packing_fraction_target_and_uniaxial_pressure() {
    let mut sys = disks(200, 4, true).build().unwrap();
    let rep = compress(
        &mut sys,
        &CompressOptions::new(CompressTarget::PackingFraction(0.7)),
    )
    .unwrap();
    assert!((rep.packing_fraction - 0.7).abs() < 1e-9);
    assert_eq!(rep.pressure_pa, 0.0, "0.7 is below jamming: no overlaps remain");
    let target = 1e-4 * e_star(ps4());
    let mut o = CompressOptions::new(CompressTarget::Pressure(target));
    o.deformation = Deformation::Uniaxial(1);
    let lx = sys.simbox.hi[0] - sys.simbox.lo[0];
    compress(&mut sys, &o).unwrap();
    let st = stats(&sys);
    assert!(
        (st.stress_pa[1][1] / target - 1.0).abs() < 0.02,
        "σ_yy = {:e}",
        st.stress_pa[1][1]
    );
    assert_eq!(sys.simbox.hi[0] - sys.simbox.lo[0], lx, "x is not deformed");
}

#[test]
fn hexagonal_crystal_stress_matches_closed_form() {
    // touching-minus-δ hexagonal lattice of linear disks: every contact carries f = kδ and
    // p = tr σ / 2 = √3 f / (ℓ t) with ℓ = 2R − δ.
    let (r, delta, k) = (1e-3, 1e-6, 1000.0);
    let ell = 2.0 * r - delta;
    let spec = LatticeSpec::<2> {
        kind: LatticeKind::Hexagonal,
        spacing_m: ell,
        counts: [8, 8],
        origin: [0.5 * ell, 0.5 * ell],
        jitter_m: 0.0,
    };
    let pts = lattice::sites(&spec, &mut random::seeded(0)).unwrap();
    let period = spec.period();
    let t = 2e-3;
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(Species {
        name: "d".into(),
        shape: Shape::Cylinder { length_m: t },
        material: ps4(),
    });
    for x in pts {
        b.add_particle(x, [0.0; 2], r, s, None);
    }
    b.simbox(SimBox::new([0.0; 2], period, [true; 2]).unwrap())
        .contact(NormalModel::Linear(LinearStiffness::Pair(k)), 1.0)
        .dt(1e-7);
    let sys = b.build().unwrap();
    let st = stats(&sys);
    assert_eq!(st.contacts, 3 * 64);
    assert!((st.coordination - 6.0).abs() < 1e-12);
    let f = k * delta;
    let p = 3f64.sqrt() * f / (ell * t);
    assert!(
        (st.pressure_pa / p - 1.0).abs() < 1e-9,
        "{} vs {p}",
        st.pressure_pa
    );
    assert!(st.fabric_anisotropy < 1e-12);
    assert!(st.deviatoric_stress_pa < 1e-9 * p);
    assert!((st.mean_force_n / f - 1.0).abs() < 1e-9);
    assert!(st.max_residual_force_n < 1e-9 * f);
}

/// Disks in a walled box (no top) under gravity.
fn boxed_disks(n: usize) -> System<2> {
    let mut b = disks(n, 5, false);
    let l = b.particles().pos[0].iter().fold(0.0f64, |a, &x| a.max(x)) + 5e-3;
    b.simbox(SimBox::new([0.0; 2], [l, 10.0 * l], [false; 2]).unwrap())
        .gravity([0.0, -9.81])
        .contact(NormalModel::Hertz, 0.5);
    for (name, p, nrm) in [
        ("left", [0.0, 0.0], [-1.0, 0.0]),
        ("right", [l, 0.0], [1.0, 0.0]),
        ("bottom", [0.0, 0.0], [0.0, -1.0]),
    ] {
        b.add_wall(Wall::new(name, p, nrm, WallMotion::Fixed, None).unwrap());
    }
    let mut sys = b.build().unwrap();
    sys.dt = sys.contact_timescales(1.0).shortest().unwrap() / 20.0;
    sys
}

#[test]
fn deposition_carries_the_weight_and_taps_settle() {
    let mut sys = boxed_disks(150);
    let rep = deposit(
        &mut sys,
        &SettleOptions {
            threshold: 1e-7,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(rep.kinetic_ratio < 1e-7);
    let weight: f64 = sys.particles.mass.iter().sum::<f64>() * 9.81;
    let bottom = sys
        .walls
        .iter()
        .find(|w| w.name == "bottom")
        .unwrap()
        .normal_force();
    // the side walls carry a little by friction-free arching only: the bottom sees the weight
    assert!(
        (bottom / weight - 1.0).abs() < 0.01,
        "bottom {bottom} N, weight {weight} N"
    );
    let phi0 = stats(&sys).packing_fraction;
    let taps = relax::tap(&mut sys, 3, 0.05, &SettleOptions::default()).unwrap();
    assert_eq!(taps.len(), 3);
    assert!(taps.iter().all(|t| t.settle.kinetic_ratio < 1e-6));
    assert!(phi0 > 0.7 && taps[2].packing_fraction > 0.7);
    let e = relax::tap(&mut sys, 1, -1.0, &SettleOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("speed"), "{e}");
}

#[test]
fn servo_top_wall_and_virial_stress_agree() {
    let mut sys = boxed_disks(120);
    sys.gravity = grainwave_dem::Gravity::Constant([0.0, 0.0]);
    let l = sys.walls[1].point[0];
    let top_y = sys.particles.pos[1].iter().fold(0.0f64, |a, &y| a.max(y)) + 4.5e-3;
    let top = Wall::new("top", [0.0, top_y], [0.0, 1.0], WallMotion::Fixed, None).unwrap();
    sys.walls.push(top);
    // a fresh system with the top wall in its lists
    let mut b = SystemBuilder::<2>::new();
    b.add_species(sys.species[0].clone());
    *b.particles_mut() = sys.particles.clone();
    for w in &sys.walls {
        b.add_wall(w.clone());
    }
    b.simbox(sys.simbox).contact(NormalModel::Hertz, 0.5).dt(sys.dt);
    let mut sys = b.build().unwrap();
    let p_target = 2e3;
    let area = l * 3e-3;
    let rep = compress_walls(
        &mut sys,
        &WallCompressOptions {
            walls: vec![3],
            target_force_n: vec![p_target * area],
            damping: 0.2,
            alpha: 0.002,
            max_speed_m_per_s: 0.05,
            tolerance: 0.01,
            kinetic_tolerance: 1e-6,
            max_time_s: 5.0,
        },
    )
    .unwrap();
    assert!((rep.forces_n[0] / (p_target * area) - 1.0).abs() <= 0.01);
    let st = stats(&sys);
    // the boundary traction and the virial stress agree
    assert!(
        (st.stress_pa[1][1] / p_target - 1.0).abs() < 0.03,
        "σ_yy = {} Pa, wall {p_target} Pa",
        st.stress_pa[1][1]
    );
    assert!(st.cell_bounds[1][1] == grainwave_dem::prepare::cell::Bound::Wall(3));
    // load cycles with the walls: loaded force above unloaded
    let mut high = WallCompressOptions {
        walls: vec![3],
        target_force_n: vec![2.0 * p_target * area],
        damping: 0.2,
        alpha: 0.002,
        max_speed_m_per_s: 0.05,
        tolerance: 0.02,
        kinetic_tolerance: 1e-5,
        max_time_s: 5.0,
    };
    let cycles = relax::cycle_walls(&mut sys, 2, &high, &[p_target * area]).unwrap();
    assert_eq!(cycles.len(), 2);
    assert!(cycles.iter().all(|c| c.loaded_pressure > c.unloaded_pressure));
    high.target_force_n = vec![-1.0];
    assert!(
        compress_walls(&mut sys, &high)
            .unwrap_err()
            .to_string()
            .contains("pressure")
    );
}

#[test]
fn affine_load_cycles_and_open_axes() {
    let mut sys = disks(200, 6, true).build().unwrap();
    compress(
        &mut sys,
        &CompressOptions::new(CompressTarget::Pressure(1e-4 * e_star(ps4()))),
    )
    .unwrap();
    let cycles =
        relax::cycle_affine(&mut sys, 3, 0.01, Deformation::Isotropic, &FireOptions::default()).unwrap();
    assert_eq!(cycles.len(), 3);
    for c in &cycles {
        assert!(c.loaded_pressure > 2.0 * c.unloaded_pressure, "{c:?}");
        assert!((c.unloaded_packing_fraction / cycles[0].unloaded_packing_fraction - 1.0).abs() < 1e-9);
    }
    // an open axis cannot be compressed affinely
    let mut open = boxed_disks(50);
    let e = compress(&mut open, &CompressOptions::new(CompressTarget::Pressure(10.0)))
        .unwrap_err()
        .to_string();
    assert!(e.contains("axis y is open"), "{e}");
    let e = compress(&mut open, &CompressOptions::new(CompressTarget::Pressure(-1.0)))
        .unwrap_err()
        .to_string();
    assert!(e.contains("pressure"), "{e}");
}
