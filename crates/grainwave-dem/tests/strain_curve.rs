//! The uniaxial stress–strain curve of a packing against a square lattice's closed form
//! (Hertz spheres in a plane: only the bonds along the axis shorten), its Rankine–Hugoniot
//! shocks against the discrete chain shock of grainwave-theory, the state left as it was, and
//! bad input.
use grainwave_dem::prepare::fire::FireOptions;
use grainwave_dem::prepare::strain_curve::{log_strains, strain_curve};
use grainwave_dem::prepare::*;
use grainwave_dem::{Material, Shape, SimBox, Species, System, SystemBuilder};

const R: f64 = 1.5e-3;
const DELTA0: f64 = 2e-6;

fn glass() -> Material {
    Material {
        young_modulus_pa: 63e9,
        poisson_ratio: 0.23,
        density_kg_m3: 2500.0,
    }
}

/// An 8 × 8 periodic square lattice of glass spheres in a plane, each contact at overlap δ₀.
fn square() -> System<2> {
    let ell = 2.0 * R - DELTA0;
    let spec = LatticeSpec::<2> {
        kind: LatticeKind::Square,
        spacing_m: ell,
        counts: [8, 8],
        origin: [0.5 * ell, 0.5 * ell],
        jitter_m: 0.0,
    };
    let pts = lattice::sites(&spec, &mut random::seeded(0)).unwrap();
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(Species {
        name: "glass".into(),
        shape: Shape::Sphere,
        material: glass(),
    });
    for x in pts {
        b.add_particle(x, [0.0; 2], R, s, None);
    }
    b.simbox(SimBox::new([0.0; 2], spec.period(), [true; 2]).unwrap())
        .dt(1e-8);
    b.build().unwrap()
}

fn hertz_force(delta: f64) -> f64 {
    let m = glass();
    let e_star = m.young_modulus_pa / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
    4.0 / 3.0 * e_star * (0.5 * R).sqrt() * delta.powf(1.5)
}

#[test]
fn square_lattice_curve_matches_hertz_and_the_chain_shock() {
    let mut sys = square();
    let before = sys.particles.pos.clone();
    let ell = 2.0 * R - DELTA0;
    let strains = log_strains(1e-5, 1e-3, 5).unwrap();
    let rep = strain_curve(&mut sys, 0, &strains, &FireOptions::default()).unwrap();
    assert_eq!(sys.particles.pos, before, "the step leaves the packing as it was");
    let t = stats(&sys).thickness_m;
    let mass = glass().density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    assert!((rep.density_kg_m3 / (mass / (ell * ell * t)) - 1.0).abs() < 1e-12);
    assert_eq!(rep.points.len(), 6);
    for p in &rep.points {
        // x bonds shortened by εℓ, y bonds untouched
        let sxx = hertz_force(DELTA0 + p.strain * ell) / (ell * t);
        assert!(
            (p.stress_pa / sxx - 1.0).abs() < 1e-6,
            "ε = {}: {} vs {sxx}",
            p.strain,
            p.stress_pa
        );
        assert!((p.coordination - 4.0).abs() < 1e-12);
        if p.strain > 0.0 {
            let chain = grainwave_theory::shock::rankine_hugoniot(
                p.rh_piston_speed_m_per_s,
                DELTA0,
                ell,
                mass,
                hertz_force,
            )
            .unwrap();
            assert!(
                (p.rh_shock_speed_m_per_s / chain.speed_m_per_s - 1.0).abs() < 1e-5,
                "ε = {}: {} vs chain {}",
                p.strain,
                p.rh_shock_speed_m_per_s,
                chain.speed_m_per_s
            );
        }
    }
    // the sound-speed limit: c₀ = ℓ√(F'(δ₀)/m) up to the first chord's curvature
    let c0 = ell * (1.5 * hertz_force(DELTA0) / DELTA0 / mass).sqrt();
    assert!(
        (rep.sound_speed_m_per_s / c0 - 1.0).abs() < 0.01,
        "{} vs {c0}",
        rep.sound_speed_m_per_s
    );
}

#[test]
fn bad_strains_and_open_axes_are_refused() {
    let mut sys = square();
    let fire = FireOptions::default();
    for bad in [vec![], vec![0.0], vec![1e-3, 1e-4], vec![0.6], vec![f64::NAN]] {
        let e = strain_curve(&mut sys, 0, &bad, &fire).unwrap_err().to_string();
        assert!(e.contains("strains"), "{bad:?}: {e}");
    }
    let e = strain_curve(&mut sys, 2, &[1e-3], &fire).unwrap_err().to_string();
    assert!(e.contains("axis"), "{e}");
    assert!(log_strains(1e-3, 1e-4, 3).is_err());
}
