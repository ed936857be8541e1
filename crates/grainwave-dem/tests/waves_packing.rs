//! Waves and measures in packings: the slab method in a hexagonal crystal, sensor sampling,
//! and the virial stress of the force network.
use grainwave_dem::contact::{LinearStiffness, NormalModel};
use grainwave_dem::measure::slabs::{SlabQuantity, SlabSpec, Slabs, analyse};
use grainwave_dem::measure::{Sensor, SensorKind, contacts, virial_stress};
use grainwave_dem::{Material, Shape, SimBox, Species, SystemBuilder};

fn soft() -> Material {
    Material {
        young_modulus_pa: 1.4e6,
        poisson_ratio: 0.4,
        density_kg_m3: 800.0,
    }
}

const R: f64 = 3e-3;
const K: f64 = 2000.0;
const D0: f64 = 2e-6;
const THICK: f64 = 3e-3;

/// A periodic hexagonal crystal of disks (linear contacts, static overlap D0), rows along x.
fn hex_crystal(nx: usize, ny: usize, velocity: impl Fn(f64) -> f64) -> (SystemBuilder<2>, f64, f64) {
    let l = 2.0 * R - D0;
    let (lx, ly) = (nx as f64 * l, ny as f64 * l * 3f64.sqrt() / 2.0);
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(Species {
        name: "d".into(),
        shape: Shape::Cylinder { length_m: THICK },
        material: soft(),
    });
    for j in 0..ny {
        for i in 0..nx {
            let x = (i as f64 + 0.5 * (j % 2) as f64) * l;
            let y = j as f64 * l * 3f64.sqrt() / 2.0;
            b.add_particle([x, y], [velocity(x), 0.0], R, s, None);
        }
    }
    b.simbox(SimBox::new([0.0; 2], [lx, ly], [true; 2]).unwrap())
        .contact(NormalModel::Linear(LinearStiffness::Pair(K)), 1.0)
        .record_contacts(true)
        .dt(2e-6);
    (b, l, lx)
}

#[test]
fn slab_method_measures_the_hexagonal_longitudinal_speed() {
    // a smooth velocity pulse (Gaussian over 6 lattice spacings) splits into two pulses
    // travelling at ±c_L; slabs to the right of it see the one going +x
    let (x0, w) = (0.02, 6.0 * (2.0 * R));
    let (b, l, _lx) = hex_crystal(240, 4, |x| 1e-4 * (-(x - x0).powi(2) / (2.0 * w * w)).exp());
    let mut sys = b.build().unwrap();
    let m = sys.particles.mass[0];
    let (cl, _) = grainwave_theory::lattice::hexagonal_speeds(l, K, m).unwrap();
    let spec = SlabSpec {
        origin: [x0, 0.0],
        direction: [1.0, 0.0],
        first_m: 0.03,
        width_m: 2.0 * l,
        count: 60,
        quantity: SlabQuantity::Speed,
        rate_hz: 2e5,
        cross_section_m2: 0.0,
    };
    let mut slabs = Slabs::new(spec, &sys).unwrap();
    while sys.time < (0.03 + 125.0 * l) / cl {
        sys.step().unwrap();
        slabs.observe(&sys, None);
    }
    let a = analyse(&slabs, 1e-6, 0.05);
    // fit beyond five pulse widths, where the pulse going −x no longer overlaps
    let (d, t): (Vec<f64>, Vec<f64>) = a
        .distance_m
        .iter()
        .zip(&a.peak_s)
        .filter(|(d, _)| **d > 5.0 * w)
        .filter_map(|(d, t)| t.map(|t| (*d, t)))
        .unzip();
    assert!(d.len() >= 20, "peaks found in {} slabs", d.len());
    let fit = grainwave_dem::measure::fit::line(&t, &d).unwrap();
    println!(
        "slab speed {:.4} m/s vs c_L {cl:.4} m/s ({} slabs)",
        fit.slope,
        d.len()
    );
    assert!((fit.slope / cl - 1.0).abs() < 0.01, "{} vs {cl}", fit.slope);
}

#[test]
fn an_accelerometer_record_is_the_sampled_acceleration_history() {
    let (b, _, _) = hex_crystal(40, 4, |x| if x < 0.02 { 1e-3 } else { 0.0 });
    let mut sys = b.build().unwrap();
    let target = 25u64;
    let rate = 1.0 / (7.3 * sys.dt);
    let mut sensor = Sensor::new(
        "A",
        SensorKind::Particle {
            id: target,
            axis: [1.0, 0.0],
        },
        rate,
        &sys,
    )
    .unwrap();
    let mut history = vec![(sys.time, sys.particles.force[0][25] / sys.particles.mass[25])];
    sensor.observe(&sys, None);
    for _ in 0..3000 {
        sys.step().unwrap();
        sensor.observe(&sys, None);
        history.push((sys.time, sys.particles.force[0][25] / sys.particles.mass[25]));
    }
    assert!(sensor.values.len() > 300);
    let amax = history.iter().map(|h| h.1.abs()).fold(0.0, f64::max);
    assert!(amax > 0.0);
    for (t, v) in sensor.time_s.iter().zip(&sensor.values) {
        let k = history.partition_point(|h| h.0 <= *t).clamp(1, history.len() - 1);
        let (t0, a0) = history[k - 1];
        let (t1, a1) = history[k];
        let want = a0 + (a1 - a0) * (t - t0) / (t1 - t0);
        assert!((v - want).abs() <= 1e-12 * amax, "t = {t}: {v} vs {want}");
    }
    // samples are evenly spaced at the sensor's rate
    let dts: Vec<f64> = sensor.time_s.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(dts.iter().all(|d| (d * rate - 1.0).abs() < 1e-9));
}

#[test]
fn virial_stress_of_a_compressed_hexagonal_crystal_is_the_closed_form() {
    let (b, l, _) = hex_crystal(20, 6, |_| 0.0);
    let sys = b.build().unwrap();
    let cs = contacts(&sys);
    assert_eq!(cs.len(), 3 * 120, "every disk has six contacts, counted once");
    let (lx, ly) = (sys.simbox.hi[0], sys.simbox.hi[1]);
    let s = virial_stress(&cs, lx * ly * THICK);
    // σ_xx = σ_yy = √3 f0/(ℓ t) with f0 = kδ0 (compressive positive), σ_xy = 0
    let want = 3f64.sqrt() * K * D0 / (l * THICK);
    println!(
        "σ = {:.6e} {:.6e} {:.3e}, closed form {want:.6e}",
        s[0][0], s[1][1], s[0][1]
    );
    assert!((s[0][0] / want - 1.0).abs() < 1e-9 && (s[1][1] / want - 1.0).abs() < 1e-9);
    assert!(s[0][1].abs() < 1e-9 * want);
}
