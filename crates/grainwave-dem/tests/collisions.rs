//! Binary collisions against the closed forms of physics.md §2 and the restitution
//! calibration of §1.
mod common;
use common::*;
use grainwave_dem::chain::{ChainSpec, EndWall, Excitation};
use grainwave_dem::contact::{LinearStiffness, NormalModel};
use grainwave_dem::measure::ContactEvent;
use grainwave_dem::{Integrator, Shape, Species};
use grainwave_theory as th;

fn pair(model: NormalModel, shape: Shape, v0: f64, e: f64) -> ChainSpec {
    let mut s = sphere_chain(2, v0, 1e-4);
    s.species = vec![Species {
        name: "bead".into(),
        shape,
        material: thesis_material(),
    }];
    s.model = model;
    s.restitution = e;
    s
}

fn first_event(spec: &ChainSpec, dt: f64, duration: f64) -> (ContactEvent, Run) {
    let run = run_chain(spec, dt, duration, Integrator::VelocityVerlet);
    let ev = *run.events.events.first().expect("a collision happened");
    assert!(ev.release_s.is_some(), "the beads separated");
    (ev, run)
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn hertz_collision_matches_closed_form_at_auto_step() {
    for v0 in [0.01, 0.1, 1.0, 5.0] {
        let spec = pair(NormalModel::Hertz, Shape::Sphere, v0, 1.0);
        let (b, layout) = spec.build(1e-9, Integrator::VelocityVerlet).unwrap();
        let m = layout.masses[0];
        let c = th::hertz::collision(layout.pair_coeff[0].k, m / 2.0, v0).unwrap();
        drop(b);
        let dt = c.contact_time_s / 50.0;
        let (ev, run) = first_event(&spec, dt, 1e-4 / v0 + 1.5 * c.contact_time_s);
        let dur = ev.duration_s().unwrap();
        assert!(
            rel(dur, c.contact_time_s) < 2e-3,
            "v0 {v0}: t_c {dur} vs {}",
            c.contact_time_s
        );
        assert!(
            rel(ev.max_overlap_m, c.max_overlap_m) < 2e-3,
            "v0 {v0}: δ {} vs {}",
            ev.max_overlap_m,
            c.max_overlap_m
        );
        assert!(
            rel(ev.max_force_n, c.max_force_n) < 2e-3,
            "v0 {v0}: F {} vs {}",
            ev.max_force_n,
            c.max_force_n
        );
        // elastic: the beads exchange velocities
        let v = run.sys.particles.vel[0].clone();
        assert!(v[0].abs() < 1e-3 * v0 && rel(v[1], v0) < 1e-4, "v0 {v0}: {v:?}");
    }
}

#[test]
fn linear_collision_matches_closed_form() {
    let model = NormalModel::Linear(LinearStiffness::Material);
    let spec = pair(model, Shape::Cylinder { length_m: 3e-3 }, 1.0, 1.0);
    let (_, layout) = spec.build(1e-9, Integrator::VelocityVerlet).unwrap();
    let k = layout.pair_coeff[0].k;
    assert!(rel(k, 1963.495) < 1e-5, "thesis k = πE*L/4 = 1963.5 N/m, got {k}");
    let c = th::linear::collision(k, layout.masses[0] / 2.0, 1.0).unwrap();
    let (ev, _) = first_event(&spec, c.contact_time_s / 50.0, 1e-4 + 1.5 * c.contact_time_s);
    assert!(rel(ev.duration_s().unwrap(), c.contact_time_s) < 2e-3);
    assert!(rel(ev.max_overlap_m, c.max_overlap_m) < 2e-3);
    assert!(rel(ev.max_force_n, c.max_force_n) < 2e-3);
    // physics.md §6: the thesis's cylinders have t_c = 4.13e-4 s with the cylinder mass
    assert!(
        (c.contact_time_s - 4.13e-4).abs() < 0.01e-4,
        "{}",
        c.contact_time_s
    );
}

#[test]
fn restitution_is_the_requested_one_for_both_laws_and_speeds() {
    for (model, shape) in [
        (NormalModel::Hertz, Shape::Sphere),
        (NormalModel::Linear(LinearStiffness::Pair(2000.0)), Shape::Sphere),
    ] {
        for e in [0.3, 0.5, 0.9] {
            for v0 in [0.05, 1.0] {
                let spec = pair(model, shape, v0, e);
                let dt = hertz_tc(3e-3, 9.05e-5, &thesis_material(), v0).min(2e-4) / 400.0;
                let run = run_chain(&spec, dt, 1e-4 / v0 + 3e-3, Integrator::VelocityVerlet);
                let v = &run.sys.particles.vel[0];
                let e_meas = (v[1] - v[0]) / v0;
                assert!(
                    (e_meas - e).abs() < 1e-3,
                    "{model:?} e {e} v0 {v0}: measured {e_meas}"
                );
                let drift = run.energy.max_relative_drift(&run.sys);
                assert!(drift < 1e-3, "energy ledger with damping: drift {drift}");
            }
        }
    }
}

#[test]
fn striker_against_a_wall_uses_the_wall_modulus() {
    let mut spec = pair(NormalModel::Hertz, Shape::Sphere, 0.5, 1.0);
    spec.radii = vec![3e-3, 3e-3];
    spec.right_wall = EndWall::Fixed;
    spec.gaps = vec![2e-2];
    spec.excitation = Excitation::Striker {
        velocity_m_per_s: 0.5,
        mass_kg: None,
    };
    // bead 0 hands its velocity to bead 1, which crosses the end gap and hits the wall
    let mat = thesis_material();
    let (_, layout) = spec.build(1e-9, Integrator::VelocityVerlet).unwrap();
    let m = layout.masses[1];
    let k_wall =
        th::hertz::stiffness(mat.young_modulus_pa / (1.0 - mat.poisson_ratio.powi(2)), 3e-3).unwrap();
    let c = th::hertz::collision(k_wall, m, 0.5).unwrap();
    let run = run_chain(
        &spec,
        c.contact_time_s / 100.0,
        0.04 / 0.5 + 0.01,
        Integrator::VelocityVerlet,
    );
    let ev = run
        .events
        .events
        .iter()
        .find(|e| matches!(e.b, grainwave_dem::measure::Body::Wall(_)))
        .expect("bead 1 hit the wall");
    assert!(
        rel(ev.duration_s().unwrap(), c.contact_time_s) < 2e-3,
        "{:?} vs {}",
        ev,
        c.contact_time_s
    );
    assert!(rel(ev.max_force_n, c.max_force_n) < 2e-3);
}
