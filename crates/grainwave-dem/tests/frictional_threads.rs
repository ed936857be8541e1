//! The frictional pair loop on a team of threads: the same numbers to the bit on one, two
//! and three threads (forces, torques, spins, tangential springs, energies), in 3-D and
//! 2-D, with damping and rolling resistance, across neighbour-list rebuilds.
use grainwave_dem::contact::tangential::{Rolling, TangentialModel};
use grainwave_dem::contact::{LinearStiffness, NormalModel};
use grainwave_dem::{Material, Shape, SimBox, Species, System, SystemBuilder};

const D_M: f64 = 3e-3;

fn glass(shape: Shape) -> Species {
    Species {
        name: "glass".into(),
        shape,
        material: Material {
            young_modulus_pa: 63e9,
            poisson_ratio: 0.23,
            density_kg_m3: 2500.0,
        },
    }
}

/// Deterministic numbers in [−½, ½).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    }
}

/// A jittered, compressed fcc packing of 11³ cells (5324 spheres: six chunks of the pair
/// loop) in a periodic cube, Hertz–Mindlin with restitution 0.8, tangential damping and
/// rolling resistance; speeds up to 0.25 m/s and a thin skin, so the lists are rebuilt.
fn fcc() -> SystemBuilder<3> {
    let cells = 11;
    let a = 2f64.sqrt() * D_M * (1.0 - 2e-4);
    let l = cells as f64 * a;
    let mut b = SystemBuilder::<3>::new();
    let s = b.add_species(glass(Shape::Sphere));
    let mut rnd = Lcg(7);
    for i in 0..cells {
        for j in 0..cells {
            for k in 0..cells {
                for off in [[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]] {
                    let x = [i as f64 + off[0], j as f64 + off[1], k as f64 + off[2]]
                        .map(|c| (c * a + 1e-5 * D_M * rnd.next()).rem_euclid(l));
                    let u = [0.5 * rnd.next(), 0.5 * rnd.next(), 0.5 * rnd.next()];
                    b.add_particle(x, u, 0.5 * D_M * (1.0 + 1e-5 * rnd.next()), s, None);
                }
            }
        }
    }
    b.simbox(SimBox::new([0.0; 3], [l; 3], [true; 3]).unwrap())
        .contact(NormalModel::Hertz, 0.8)
        .tangential(
            TangentialModel::Mindlin {
                friction: 0.5,
                damping_ratio: 0.5,
            },
            Some(Rolling {
                coefficient: 0.05,
                omega0: 1.0,
            }),
        )
        .skin(2e-7)
        .dt(1e-8);
    b
}

/// A compressed triangular lattice of 80 × 60 disks in a periodic rectangle, linear springs
/// with friction and restitution 0.7.
fn hex() -> SystemBuilder<2> {
    let (rows, cols) = (60, 80);
    let a = D_M * (1.0 - 2e-4);
    let h = a * 3f64.sqrt() / 2.0;
    let (lx, ly) = (cols as f64 * a, rows as f64 * h);
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(glass(Shape::Cylinder { length_m: D_M }));
    let mut rnd = Lcg(11);
    for r in 0..rows {
        for c in 0..cols {
            let x = (c as f64 + 0.5 * (r % 2) as f64) * a;
            let u = [0.5 * rnd.next(), 0.5 * rnd.next()];
            b.add_particle(
                [x, r as f64 * h],
                u,
                0.5 * D_M * (1.0 + 1e-5 * rnd.next()),
                s,
                None,
            );
        }
    }
    b.simbox(SimBox::new([0.0; 2], [lx, ly], [true; 2]).unwrap())
        .contact(NormalModel::Linear(LinearStiffness::Pair(1e6)), 0.7)
        .tangential(
            TangentialModel::Mindlin {
                friction: 0.3,
                damping_ratio: 0.2,
            },
            None,
        )
        .skin(2e-7)
        .dt(1e-8);
    b
}

/// Every number of the state that the forces reach, as bits.
fn bits<const D: usize>(s: &System<D>) -> Vec<u64> {
    let p = &s.particles;
    let rot = p.rot.as_ref().expect("friction spins the particles");
    let h = s.tangential_history().expect("a tangential history");
    let mut v: Vec<u64> = Vec::new();
    for c in 0..D {
        v.extend(
            p.pos[c]
                .iter()
                .chain(&p.vel[c])
                .chain(&p.force[c])
                .map(|x| x.to_bits()),
        );
    }
    for c in 0..3 {
        v.extend(rot.omega[c].iter().chain(&rot.torque[c]).map(|x| x.to_bits()));
    }
    v.extend(
        h.ft.iter()
            .flatten()
            .chain(&h.a)
            .chain(h.g.iter().flatten())
            .map(|x| x.to_bits()),
    );
    let t = s.totals();
    v.extend(
        [
            t.elastic_energy_j,
            t.damping_power_w,
            s.total_energy(),
            s.kinetic_energy(),
        ]
        .map(f64::to_bits),
    );
    v
}

/// Runs `steps` steps on a pool of `threads`; returns the state's bits, the memory held and
/// the neighbour builds.
fn run<const D: usize>(
    make: fn() -> SystemBuilder<D>,
    threads: usize,
    steps: usize,
) -> (Vec<u64>, usize, System<D>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut s = make().build().unwrap();
        for _ in 0..steps {
            s.step().unwrap();
        }
        (bits(&s), s.memory_bytes(), s)
    })
}

fn same_on_any_team<const D: usize>(make: fn() -> SystemBuilder<D>, steps: usize) {
    let (one, mem1, s) = run(make, 1, steps);
    // the test means something: springs are loaded and slipping, energy was dissipated and
    // the lists were rebuilt during the run
    let h = s.tangential_history().unwrap();
    let loaded = h.ft.iter().filter(|f| f.iter().any(|x| *x != 0.0)).count();
    assert!(loaded > 1000, "{loaded} loaded springs");
    assert!(s.ledger().dissipated_j > 0.0, "{:?}", s.ledger());
    assert!(s.neighbors().builds > 2, "{} builds", s.neighbors().builds);
    for threads in [2, 3] {
        let (many, mem, _) = run(make, threads, steps);
        // the threaded loop ran (its per-pair buffer is held), and only the pairs near a
        // chunk boundary go through it (a work-count guard: 76 B per pair if all did)
        let pairs = h.a.len();
        let per_pair = (mem - mem1) as f64 / pairs as f64;
        println!("{threads} threads: {per_pair:.1} extra bytes per pair ({pairs} pairs)");
        assert!(mem > mem1, "{threads} threads: {mem} vs {mem1} bytes");
        assert!(
            per_pair < 30.0,
            "{threads} threads: {per_pair} extra bytes per pair"
        );
        let first = one.iter().zip(&many).position(|(a, b)| a != b);
        assert_eq!(first, None, "{threads} threads: first differing number");
        assert_eq!(one.len(), many.len());
    }
}

#[test]
fn frictional_spheres_are_bit_identical_on_any_team() {
    same_on_any_team(fcc, 120);
}

#[test]
fn frictional_disks_are_bit_identical_on_any_team() {
    same_on_any_team(hex, 120);
}

/// A threaded frictional run resumed from a checkpoint, into a fresh system and into the one
/// that already ran past it, continues bit for bit.
#[test]
fn threaded_frictional_runs_resume_bit_for_bit() {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    pool.install(|| {
        let mut s = fcc().build().unwrap();
        for _ in 0..40 {
            s.step().unwrap();
        }
        let cp = s.checkpoint();
        for _ in 0..40 {
            s.step().unwrap();
        }
        let straight = bits(&s);
        let mut fresh = fcc().build().unwrap();
        fresh.restore(&cp).unwrap();
        for _ in 0..40 {
            fresh.step().unwrap();
        }
        assert!(bits(&fresh) == straight, "resumed into a fresh system");
        s.restore(&cp).unwrap();
        for _ in 0..40 {
            s.step().unwrap();
        }
        assert!(
            bits(&s) == straight,
            "resumed into the system that ran past the checkpoint"
        );
    });
}
