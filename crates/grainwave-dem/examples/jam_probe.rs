use grainwave_dem::contact::tangential::TangentialModel;
use grainwave_dem::prepare::*;
use grainwave_dem::*;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(256);
    let p_over_e: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1e-4);
    let mu: f64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(0.0);
    let glass = Material {
        young_modulus_pa: 63e9,
        poisson_ratio: 0.23,
        density_kg_m3: 2500.0,
    };
    let r = 1.5e-3;
    let phi0 = 0.3;
    let l = (n as f64 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r / phi0).cbrt();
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
        max_attempts: 10000,
    };
    let mut rng = random::seeded(1);
    let placed = mixture::insert(&spec, &[], &mut rng).unwrap();
    let mut b = SystemBuilder::<3>::new();
    let s = b.add_species(Species {
        name: "g".into(),
        shape: Shape::Sphere,
        material: glass,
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
    let mut sys = b.build().unwrap();
    let e_star = glass.effective_modulus(&glass);
    let t = std::time::Instant::now();
    let mut o = CompressOptions::new(CompressTarget::Pressure(p_over_e * e_star));
    o.fire.force_tolerance = 1e-4;
    let rep = compress::compress(&mut sys, &o).unwrap();
    let el = t.elapsed().as_secs_f64();
    for (k, st) in rep.stages.iter().enumerate() {
        println!(
            "{k:3} phi {:.5} p/E* {:.3e} steps {} conv {} res {:.2e}",
            st.packing_fraction,
            st.pressure_pa / e_star,
            st.fire.steps,
            st.fire.converged,
            st.fire.max_residual_n / st.fire.force_scale_n
        );
    }
    let st = stats::stats(&sys);
    println!(
        "N {n} time {el:.2}s fire steps {} phi {:.4} p/E* {:.4e} Z {:.3} Znr {:.3} rattlers {} resid {:.2e}",
        rep.fire_steps,
        st.packing_fraction,
        st.pressure_over_e_star,
        st.coordination,
        st.coordination_no_rattlers,
        st.rattlers,
        st.residual_ratio
    );
}
