//! Shared helpers for the engine's integration tests.
#![allow(dead_code)]
use grainwave_dem::chain::{ChainLayout, ChainSpec, EndWall, Excitation};
use grainwave_dem::contact::NormalModel;
use grainwave_dem::measure::{Arrivals, ContactEvents, EnergyMonitor};
use grainwave_dem::{Integrator, Material, Shape, Species, System};

pub fn thesis_material() -> Material {
    Material {
        young_modulus_pa: 1.4e6,
        poisson_ratio: 0.4,
        density_kg_m3: 800.0,
    }
}

pub fn sphere_chain(n: usize, v0: f64, gap: f64) -> ChainSpec {
    ChainSpec {
        species: vec![Species {
            name: "bead".into(),
            shape: Shape::Sphere,
            material: thesis_material(),
        }],
        bead_species: vec![0; n],
        radii: vec![3e-3; n],
        masses: vec![None; n],
        gaps: vec![gap; n - 1],
        precompression_n: 0.0,
        left_wall: EndWall::None,
        right_wall: EndWall::None,
        wall_material: None,
        model: NormalModel::Hertz,
        restitution: 1.0,
        excitation: Excitation::Striker {
            velocity_m_per_s: v0,
            mass_kg: None,
        },
    }
}

/// Hertz binary contact time for identical beads of the thesis material at speed v.
pub fn hertz_tc(r: f64, m: f64, mat: &Material, v: f64) -> f64 {
    let e_star = mat.young_modulus_pa / (2.0 * (1.0 - mat.poisson_ratio.powi(2)));
    let r_star = r / 2.0;
    let m_star = m / 2.0;
    2.8682656686 * (m_star * m_star / (r_star * e_star * e_star * v)).powf(0.2)
}

pub struct Run {
    pub sys: System<1>,
    pub layout: ChainLayout,
    pub arrivals: Arrivals<1>,
    pub events: ContactEvents,
    pub energy: EnergyMonitor,
}

pub fn run_chain(spec: &ChainSpec, dt: f64, duration: f64, integrator: Integrator) -> Run {
    let (mut sys, layout) = spec.system(dt, integrator).expect("valid chain");
    let thr = 0.01 * spec.excitation.speed().abs();
    let mut arrivals = Arrivals::new(&sys, [1.0], thr);
    let mut events = ContactEvents::new(&sys);
    let mut energy = EnergyMonitor::new(&sys);
    let steps = (duration / dt).round() as u64;
    for _ in 0..steps {
        sys.step().expect("stable");
        arrivals.observe(&sys);
        events.observe(&sys);
        energy.observe(&sys);
    }
    arrivals.finish(&sys);
    Run {
        sys,
        layout,
        arrivals,
        events,
        energy,
    }
}

/// Speed from peak times over beads [a, b): V = 1 / slope of t(x).
pub fn peak_speed(run: &Run, a: usize, b: usize) -> f64 {
    let x: Vec<f64> = (a..b).map(|i| run.layout.x0[i]).collect();
    let t: Vec<f64> = (a..b).map(|i| run.arrivals.peak_s[i].unwrap()).collect();
    1.0 / grainwave_dem::measure::fit::line(&x, &t).unwrap().slope
}
