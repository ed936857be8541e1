//! Throughput of the dense pair kernel on jittered fcc packings of several sizes
//! (`cargo bench -p grainwave-dem --bench dense`; `-- CELLS STEPS THREADS` for one size).
//! Prints particle-steps per second of whole steps (integration included).
use grainwave_dem::{Material, Shape, SimBox, Species, SystemBuilder};

fn packing(cells: usize) -> grainwave_dem::System<3> {
    let d = 3e-3;
    let a = 2f64.sqrt() * d * (1.0 - 2e-4);
    let l = cells as f64 * a;
    let mut b = SystemBuilder::<3>::new();
    let s = b.add_species(Species {
        name: "glass".into(),
        shape: Shape::Sphere,
        material: Material {
            young_modulus_pa: 63e9,
            poisson_ratio: 0.23,
            density_kg_m3: 2500.0,
        },
    });
    let mut state = 12345u64;
    let mut rnd = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    for i in 0..cells {
        for j in 0..cells {
            for k in 0..cells {
                for off in [[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]] {
                    let x = [
                        (i as f64 + off[0]) * a,
                        (j as f64 + off[1]) * a,
                        (k as f64 + off[2]) * a,
                    ];
                    let x = x.map(|v| (v + 1e-4 * d * rnd()).rem_euclid(l));
                    let v = [0.02 * rnd(), 0.02 * rnd(), 0.02 * rnd()];
                    b.add_particle(x, v, 0.5 * d * (1.0 + 1e-4 * rnd()), s, None);
                }
            }
        }
    }
    b.simbox(SimBox::new([0.0; 3], [l; 3], [true; 3]).unwrap())
        .skin(0.3e-3)
        .dt(1e-8);
    b.build().unwrap()
}

fn run(cells: usize, steps: u64, threads: usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sys = packing(cells);
        let n = sys.particles.len();
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let t = std::time::Instant::now();
            for _ in 0..steps {
                sys.step().unwrap();
            }
            best = best.min(t.elapsed().as_secs_f64());
        }
        println!(
            "{cells:>3} cells  {n:>7} particles  {threads} thread(s)  {:>6.2} M particle-steps/s  ({:.1} ns/pair-step)",
            n as f64 * steps as f64 / best / 1e6,
            best * 1e9 / (steps as f64 * sys.neighbors().pairs.len() as f64)
        );
    });
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    if args.len() >= 3 {
        let p = |k: usize| args[k].parse::<usize>().expect("CELLS STEPS THREADS");
        run(p(0), p(1) as u64, p(2));
        return;
    }
    for (cells, steps) in [(8, 2000), (16, 300), (30, 60)] {
        for threads in [1, 2] {
            run(cells, steps, threads);
        }
    }
}
