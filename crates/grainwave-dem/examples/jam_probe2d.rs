use grainwave_dem::prepare::*;
use grainwave_dem::*;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(400);
    let p_over_e: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1e-4);
    let tol: f64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(1e-4);
    let ps4 = Material {
        young_modulus_pa: 4e6,
        poisson_ratio: 0.5,
        density_kg_m3: 1000.0,
    };
    let r = 3e-3;
    let phi0 = 0.5;
    let cyl = Shape::Cylinder { length_m: 3e-3 };
    let mean_area = 0.5 * std::f64::consts::PI * (r * r + 1.96 * r * r);
    let l = (n as f64 * mean_area / phi0).sqrt();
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
        periodic: [true; 2],
        gap_m: 0.0,
        max_attempts: 10000,
    };
    let mut rng = random::seeded(1);
    let placed = mixture::insert(&spec, &[], &mut rng).unwrap();
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(Species {
        name: "d".into(),
        shape: cyl,
        material: ps4,
    });
    for q in &placed {
        b.add_particle(q.pos, [0.0; 2], q.radius, s, None);
    }
    b.simbox(SimBox::new([0.0; 2], [l; 2], [true; 2]).unwrap())
        .dt(1e-7);
    let mut sys = b.build().unwrap();
    let e_star = ps4.effective_modulus(&ps4);
    let t = std::time::Instant::now();
    let mut o = CompressOptions::new(CompressTarget::Pressure(p_over_e * e_star));
    o.fire.force_tolerance = tol;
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
