//! The power-law contact F = kδⁿ (`NormalModel::PowerLaw`, contact/power_law.rs): n = 3/2
//! and n = 1 reproduce the Hertz and linear laws to round-off (chains with a wall, a 3-D
//! packing, damped and elastic); n = 2 has the theory's collision time and restitution, and
//! its solitary waves the speed scaling V ∝ v^{(n−1)/(n+1)} with Nesterenko's general-n
//! prefactor (grainwave_theory::power_law).
mod common;
use common::*;
use grainwave_dem::chain::{ChainSpec, EndWall};
use grainwave_dem::contact::{LinearStiffness, NormalLaw, NormalModel, registry};
use grainwave_dem::{Integrator, SimBox, Species, System, SystemBuilder};
use grainwave_theory::power_law as pl;

fn power(n: f64, k: f64) -> NormalModel {
    NormalModel::PowerLaw {
        exponent: n,
        stiffness_n_per_m_pow: k,
    }
}

/// Largest relative difference of two runs' velocities and pair forces, step by step, and
/// of their largest contact forces.
fn compare_chains(a: &ChainSpec, b: &ChainSpec, dt: f64, steps: usize) -> f64 {
    let (mut sa, _) = a.system(dt, Integrator::VelocityVerlet).unwrap();
    let (mut sb, _) = b.system(dt, Integrator::VelocityVerlet).unwrap();
    let mut worst = 0.0f64;
    let (mut fa_max, mut fb_max) = (0.0f64, 0.0f64);
    let (mut wall_max, mut wall_diff) = (0.0f64, 0.0f64);
    for _ in 0..steps {
        sa.step().unwrap();
        sb.step().unwrap();
        let vmax = sa.particles.vel[0].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (va, vb) in sa.particles.vel[0].iter().zip(&sb.particles.vel[0]) {
            worst = worst.max((va - vb).abs() / vmax);
        }
        let (ra, rb) = (sa.contact_record().unwrap(), sb.contact_record().unwrap());
        let fmax = ra.pair_force.iter().fold(0.0f64, |m, f| m.max(f.abs()));
        for (fa, fb) in ra.pair_force.iter().zip(&rb.pair_force) {
            worst = worst.max((fa - fb).abs() / fmax.max(1e-300));
        }
        for (wa, wb) in ra.wall_force.iter().zip(&rb.wall_force) {
            for (fa, fb) in wa.iter().zip(wb) {
                fa_max = fa_max.max(*fa);
                fb_max = fb_max.max(*fb);
                wall_max = wall_max.max(*fa);
                wall_diff = wall_diff.max((fa - fb).abs());
            }
        }
        fa_max = ra.pair_force.iter().fold(fa_max, |m, f| m.max(*f));
        fb_max = rb.pair_force.iter().fold(fb_max, |m, f| m.max(*f));
    }
    assert!(fa_max > 0.0, "the pulse reached the contacts");
    assert!(wall_max > 0.0, "the pulse reached the wall");
    worst = worst.max(wall_diff / wall_max);
    worst.max((fa_max - fb_max).abs() / fa_max)
}

fn walled_chain(model: NormalModel, e: f64) -> ChainSpec {
    let mut s = sphere_chain(20, 0.5, 0.0);
    s.right_wall = EndWall::Fixed;
    s.model = model;
    s.restitution = e;
    s
}

#[test]
fn three_halves_reproduces_hertz_in_a_chain_with_a_wall() {
    for e in [1.0, 0.8] {
        let hertz = walled_chain(NormalModel::Hertz, e);
        let (_, layout) = hertz.build(1e-7, Integrator::VelocityVerlet).unwrap();
        // the Hertz pair stiffness (4/3)E*√R* of two beads; its wall contact is 2^{3/2} of it
        let k = layout.pair_coeff[1].k;
        let pw = walled_chain(power(1.5, k), e);
        let (_, pl_layout) = pw.build(1e-7, Integrator::VelocityVerlet).unwrap();
        assert_eq!(pl_layout.pair_coeff[1].k, k);
        let m = layout.masses[1];
        let tc = layout.pair_coeff[1]
            .collision(m / 2.0, 0.5)
            .unwrap()
            .contact_time_s;
        // the pulse to the wall (≈ 950 steps) and its reflection; later the beads rattle and
        // the run amplifies round-off exponentially (×10 per ~250 steps: 2e-12 at 2000 steps,
        // 9e-7 at 4000), as any two codes with different rounding do
        let d = compare_chains(&hertz, &pw, tc / 100.0, 1500);
        println!("e = {e}: largest relative difference {d:.2e}");
        assert!(d <= 1e-12, "e = {e}: {d:e}");
    }
}

#[test]
fn hertz_wall_stiffness_is_two_to_the_three_halves_of_the_pair() {
    let spec = walled_chain(NormalModel::Hertz, 1.0);
    let laws = grainwave_dem::contact::ContactLaws::new(spec.model, 1.0, &spec.species, &[None]).unwrap();
    let (r, m) = (spec.radii[0], 1e-4);
    let pair = laws.pair(0, r, m, 0, r, m).k;
    let wall = laws.wall(0, 0, r, m).k;
    assert!((wall / pair - 2f64.powf(1.5)).abs() < 1e-14, "{}", wall / pair);
    let pw = grainwave_dem::contact::PowerLaw::new(1.5).unwrap();
    assert!((pw.wall_stiffness(pair) / wall - 1.0).abs() < 1e-14);
}

#[test]
fn one_reproduces_the_linear_law_in_a_chain_with_a_wall() {
    let k = 2000.0;
    for e in [1.0, 0.8] {
        let lin = walled_chain(NormalModel::Linear(LinearStiffness::Pair(k)), e);
        let pw = walled_chain(power(1.0, k), e);
        let (_, layout) = lin.build(1e-7, Integrator::VelocityVerlet).unwrap();
        let (_, pl_layout) = pw.build(1e-7, Integrator::VelocityVerlet).unwrap();
        assert!((pl_layout.pair_coeff[1].k / layout.pair_coeff[1].k - 1.0).abs() < 1e-15);
        let tc = std::f64::consts::PI * (layout.masses[1] / 2.0 / k).sqrt();
        let d = compare_chains(&lin, &pw, tc / 100.0, 6000);
        println!("e = {e}: largest relative difference {d:.2e}");
        assert!(d <= 1e-12, "e = {e}: {d:e}");
    }
}

/// 27 spheres in a periodic box, slightly compressed, with pseudo-random velocities.
fn packing(model: NormalModel, e: f64) -> System<3> {
    let r = 3e-3;
    let l = 2.0 * r * 0.995;
    let mut b = SystemBuilder::<3>::new();
    let s = b.add_species(Species {
        name: "bead".into(),
        shape: grainwave_dem::Shape::Sphere,
        material: thesis_material(),
    });
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for i in 0..27 {
        let (x, y, z) = ((i % 3) as f64, ((i / 3) % 3) as f64, (i / 9) as f64);
        let p = [
            (x + 0.5) * l + 1e-5 * rnd(),
            (y + 0.5) * l + 1e-5 * rnd(),
            (z + 0.5) * l + 1e-5 * rnd(),
        ];
        b.add_particle(p, [0.05 * rnd(), 0.05 * rnd(), 0.05 * rnd()], r, s, None);
    }
    b.simbox(SimBox::new([0.0; 3], [3.0 * l; 3], [true; 3]).unwrap())
        .contact(model, e)
        .dt(2e-6);
    b.build().unwrap()
}

#[test]
fn three_halves_reproduces_hertz_in_a_3d_packing() {
    let laws = packing(NormalModel::Hertz, 1.0);
    let (r, m) = (laws.particles.radius[0], laws.particles.mass[0]);
    let k = laws.laws().pair(0, r, m, 0, r, m).k;
    for e in [1.0, 0.8] {
        let mut a = packing(NormalModel::Hertz, e);
        let mut b = packing(power(1.5, k), e);
        let mut worst = 0.0f64;
        for _ in 0..400 {
            a.step().unwrap();
            b.step().unwrap();
            for c in 0..3 {
                let vmax = a.particles.vel[c].iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for (va, vb) in a.particles.vel[c].iter().zip(&b.particles.vel[c]) {
                    worst = worst.max((va - vb).abs() / vmax);
                }
            }
        }
        println!("e = {e}: largest relative velocity difference {worst:.2e}");
        assert!(worst <= 1e-12, "e = {e}: {worst:e}");
        assert!(!b.laws().is_damped() || e < 1.0);
    }
}

fn binary(n: f64, k: f64, v0: f64, e: f64) -> ChainSpec {
    let mut s = sphere_chain(2, v0, 1e-5);
    s.model = power(n, k);
    s.restitution = e;
    s
}

#[test]
fn cone_collision_has_the_theory_time_and_restitution() {
    let (k, v0) = (1e8, 0.3);
    let spec = binary(2.0, k, v0, 1.0);
    let (_, layout) = spec.build(1e-9, Integrator::VelocityVerlet).unwrap();
    let m = layout.masses[0];
    let th = pl::collision(k, 2.0, m / 2.0, v0).unwrap();
    let c = layout.pair_coeff[0].collision(m / 2.0, v0).unwrap();
    assert_eq!(c, th, "the law's collision is the theory's");
    let dt = th.contact_time_s / 4000.0;
    let run = run_chain(
        &spec,
        dt,
        1e-5 / v0 + 1.2 * th.contact_time_s,
        Integrator::VelocityVerlet,
    );
    let ev = run.events.events[0];
    let dur = ev.duration_s().unwrap();
    let rel_t = (dur / th.contact_time_s - 1.0).abs();
    let rel_f = (ev.max_force_n / th.max_force_n - 1.0).abs();
    println!(
        "t_c {dur:e} vs {:e} (rel {rel_t:.1e}); F_max rel {rel_f:.1e}",
        th.contact_time_s
    );
    assert!(rel_t < 1e-4, "{rel_t:e}");
    assert!(rel_f < 1e-4, "{rel_f:e}");
    for e in [0.8, 0.5] {
        let spec = binary(2.0, k, v0, e);
        let run = run_chain(
            &spec,
            dt,
            1e-5 / v0 + 1.5 * th.contact_time_s,
            Integrator::VelocityVerlet,
        );
        let v = &run.sys.particles.vel[0];
        let got = (v[1] - v[0]) / v0;
        println!("restitution {e}: {got:.6}");
        assert!((got - e).abs() < 1e-3, "e = {e}: {got}");
    }
}

/// A 60-bead touching chain with the power law, struck at `v0`: (V from the force-peak arrival
/// times at pairs 20 and 45, peak bead velocity, peak force).
fn solitary_wave(n: f64, k: f64, v0: f64) -> (f64, f64, f64, f64, f64) {
    let mut spec = sphere_chain(60, v0, 0.0);
    spec.model = power(n, k);
    let (_, layout) = spec.build(1e-9, Integrator::VelocityVerlet).unwrap();
    let m = layout.masses[1];
    let tc = pl::collision(k, n, m / 2.0, v0).unwrap().contact_time_s;
    let dt = tc / 400.0;
    let (mut sys, layout) = spec.system(dt, Integrator::VelocityVerlet).unwrap();
    let (qa, qb) = (20usize, 45usize);
    // force history of the two pairs (three last samples), velocity peaks of beads 20..46
    let mut hist = [[0.0f64; 3]; 2];
    let mut peak_t = [None::<f64>; 2];
    let mut f_peak = [0.0f64; 2];
    let mut v_peak = 0.0f64;
    while peak_t[1].is_none() {
        sys.step().unwrap();
        let rec = sys.contact_record().unwrap();
        for (s, q) in [qa, qb].into_iter().enumerate() {
            let f = rec.pair_force[q];
            hist[s] = [hist[s][1], hist[s][2], f];
            let [f0, f1, f2] = hist[s];
            if peak_t[s].is_none() && f1 > 0.0 && f1 >= f0 && f1 > f2 {
                // parabola through the three samples: the vertex, one step back
                let den = f0 - 2.0 * f1 + f2;
                let off = if den != 0.0 { 0.5 * (f0 - f2) / den } else { 0.0 };
                peak_t[s] = Some(sys.time - dt + off * dt);
                f_peak[s] = f1 - 0.25 * (f0 - f2) * off;
            }
        }
        for i in qa + 1..=qb {
            v_peak = v_peak.max(sys.particles.vel[0][i]);
        }
        assert!(sys.time < 1.0, "no peak");
    }
    let dx = 0.5 * (layout.x0[qb] + layout.x0[qb + 1]) - 0.5 * (layout.x0[qa] + layout.x0[qa + 1]);
    let v = dx / (peak_t[1].unwrap() - peak_t[0].unwrap());
    let spacing = layout.x0[1] - layout.x0[0];
    (v, v_peak, 0.5 * (f_peak[0] + f_peak[1]), spacing, m)
}

#[test]
fn cone_chain_solitary_speed_scales_as_the_cube_root_with_nesterenko_prefactor() {
    let (n, k) = (2.0, 1e8);
    let speeds: Vec<f64> = (0..7).map(|i| 10f64.powf(-2.0 + i as f64 / 3.0)).collect();
    let (mut lx, mut ly) = (Vec::new(), Vec::new());
    let (mut ratio_v, mut ratio_f) = (Vec::new(), Vec::new());
    for &v0 in &speeds {
        let (v, vm, fm, a, m) = solitary_wave(n, k, v0);
        let law = grainwave_dem::contact::PowerLaw::new(n).unwrap();
        let from_v = law.solitary_speed_from_velocity(k, a, m, vm).unwrap();
        let from_f = law.solitary_speed_from_force(k, a, m, fm).unwrap();
        println!(
            "v0 {v0:.4}: V {v:.5} m/s, v_m/v0 {:.5}, V/V_theory(v_m) {:.5}, V/V_theory(F_m) {:.5}",
            vm / v0,
            v / from_v,
            v / from_f
        );
        lx.push(v0.ln());
        ly.push(v.ln());
        ratio_v.push(v / from_v);
        ratio_f.push(v / from_f);
    }
    let fit = grainwave_dem::measure::fit::line(&lx, &ly).unwrap();
    let want = (n - 1.0) / (n + 1.0);
    println!("fitted exponent {:.6} (theory {want:.6})", fit.slope);
    assert!((fit.slope - want).abs() < 0.005, "{}", fit.slope);
    // the discrete chain's constant: universal (the same at every amplitude) and close to
    // the long-wave one
    let mean_v = ratio_v.iter().sum::<f64>() / ratio_v.len() as f64;
    let mean_f = ratio_f.iter().sum::<f64>() / ratio_f.len() as f64;
    println!(
        "discrete/continuum constant: velocity {mean_v:.5} (C_v = {:.6} → {:.6}), force {mean_f:.5} (C_F = {:.6} → {:.6})",
        pl::velocity_constant(n).unwrap(),
        mean_v * pl::velocity_constant(n).unwrap(),
        pl::force_constant(n).unwrap(),
        mean_f * pl::force_constant(n).unwrap()
    );
    for (rv, rf) in ratio_v.iter().zip(&ratio_f) {
        assert!(
            (rv / mean_v - 1.0).abs() < 2e-3 && (rf / mean_f - 1.0).abs() < 2e-3,
            "{rv} {rf}"
        );
    }
    assert!(
        (mean_v - 1.0).abs() < 0.03 && (mean_f - 1.0).abs() < 0.05,
        "{mean_v} {mean_f}"
    );
}

#[test]
fn registry_maps_names_to_laws_and_refuses_bad_values() {
    assert_eq!(
        registry::names(),
        ["linear", "hertz", "hertz-cylinder-log", "power-law"]
    );
    let p = registry::LawParams {
        stiffness: Some(1e6),
        exponent: Some(2.0),
    };
    let m = registry::build("power-law", &p).unwrap();
    assert_eq!(m, power(2.0, 1e6));
    assert_eq!(m.name(), "power-law");
    assert_eq!(NormalModel::Hertz.name(), "hertz");
    assert_eq!(
        registry::build("linear", &p).unwrap(),
        NormalModel::Linear(LinearStiffness::Pair(1e6))
    );
    let e = registry::build("cone", &p).unwrap_err().to_string();
    assert!(e.contains("contact.model") && e.contains("\"power-law\""), "{e}");
    let e = registry::build(
        "power-law",
        &registry::LawParams {
            exponent: Some(0.5),
            ..p
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("contact.exponent"), "{e}");
    let e = registry::build("power-law", &registry::LawParams { exponent: None, ..p })
        .unwrap_err()
        .to_string();
    assert!(e.contains("contact.exponent"), "{e}");
    let e = registry::build(
        "power-law",
        &registry::LawParams {
            stiffness: Some(-1.0),
            ..p
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("contact.stiffness"), "{e}");
    // the same checks when a model is given directly
    let species = sphere_chain(2, 1.0, 0.0).species;
    let laws = |m| grainwave_dem::contact::ContactLaws::new(m, 1.0, &species, &[]);
    assert!(
        laws(power(4.5, 1.0))
            .unwrap_err()
            .to_string()
            .contains("contact.exponent")
    );
    assert!(
        laws(power(2.0, f64::NAN))
            .unwrap_err()
            .to_string()
            .contains("contact.stiffness")
    );
    assert!(laws(power(2.0, 1.0)).unwrap().is_uniform());
}
