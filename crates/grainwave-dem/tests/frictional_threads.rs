//! The frictional pair loop on a team of threads: the same numbers to the bit on one, two
//! and three threads (forces, torques, spins, tangential springs, energies), in 3-D and
//! 2-D, with damping and rolling resistance, across neighbour-list rebuilds; and the vector
//! lanes of the frictional loop against its pair-by-pair loop, to the bit.
use grainwave_dem::contact::damping::DampingRule;
use grainwave_dem::contact::tangential::{Rolling, TangentialModel, VelocityArm};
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
            s.ledger().dissipated_j,
            s.ledger().work_in_j,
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

/// The fcc packing without rolling resistance (the case the lanes take), with the velocity
/// arm and damping rule given.
fn fcc_sliding(arm: VelocityArm, rule: DampingRule) -> SystemBuilder<3> {
    let mut b = fcc();
    b.tangential(
        TangentialModel::Mindlin {
            friction: 0.5,
            damping_ratio: 0.5,
        },
        None,
    )
    .velocity_arm(arm)
    .damping_rule(rule);
    b
}

fn fcc_contact_point() -> SystemBuilder<3> {
    fcc_sliding(VelocityArm::ContactPoint, DampingRule::default())
}

fn fcc_lammps() -> SystemBuilder<3> {
    fcc_sliding(VelocityArm::Radius, DampingRule::LammpsTsuji)
}

/// Runs `steps` steps on `threads` with the lanes on or off; the state's bits, the lane
/// count and the system.
fn run_lanes<const D: usize>(
    make: fn() -> SystemBuilder<D>,
    threads: usize,
    steps: usize,
    lanes: bool,
) -> (Vec<u64>, u64, System<D>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut s = make().build().unwrap();
        // (the build's force evaluation ran on lanes: counted from here)
        s.set_frictional_lanes(lanes);
        let before = s.frictional_lane_contacts();
        for _ in 0..steps {
            s.step().unwrap();
        }
        (bits(&s), s.frictional_lane_contacts() - before, s)
    })
}

/// Contacts at the Coulomb cap after `steps` steps (the pair-by-pair loop, recording).
fn sliding_contacts<const D: usize>(make: fn() -> SystemBuilder<D>, steps: usize) -> usize {
    let mut b = make();
    b.record_contacts(true);
    let mut s = b.build().unwrap();
    for _ in 0..steps {
        s.step().unwrap();
    }
    let r = s.contact_record().unwrap();
    let mu = s.laws().tangential().friction();
    r.pair_force
        .iter()
        .zip(&r.pair_tangential)
        .filter(|(f, t)| {
            let mag = t.iter().map(|x| x * x).sum::<f64>().sqrt();
            **f > 0.0 && mag >= mu * **f * (1.0 - 1e-12)
        })
        .count()
}

fn lanes_match_pair_by_pair<const D: usize>(make: fn() -> SystemBuilder<D>, steps: usize) {
    // the comparison means something: contacts slide at the cap, springs are loaded, energy
    // is dissipated and the lists are rebuilt
    let sliding = sliding_contacts(make, steps);
    assert!(sliding > 20, "{sliding} sliding contacts");
    let (reference, none, s) = run_lanes(make, 1, steps, false);
    assert_eq!(none, 0, "the pair-by-pair loop ran no lanes");
    let h = s.tangential_history().unwrap();
    let loaded = h.ft.iter().filter(|f| f.iter().any(|x| *x != 0.0)).count();
    assert!(loaded > 1000, "{loaded} loaded springs");
    assert!(s.ledger().dissipated_j > 0.0, "{:?}", s.ledger());
    assert!(s.neighbors().builds > 2, "{} builds", s.neighbors().builds);
    for threads in [1, 2, 3] {
        let (lanes, contacts, _) = run_lanes(make, threads, steps, true);
        // every touching contact of every evaluation went through the lanes
        assert!(
            contacts as usize > loaded * steps / 2,
            "{threads} threads: {contacts} lane contacts for {loaded} springs × {steps} steps"
        );
        let first = reference.iter().zip(&lanes).position(|(a, b)| a != b);
        assert_eq!(first, None, "{threads} threads: first number the lanes change");
        assert_eq!(reference.len(), lanes.len());
    }
}

#[test]
fn lanes_give_the_pair_by_pair_bits_for_hertz_mindlin_spheres() {
    lanes_match_pair_by_pair(fcc_contact_point, 120);
}

#[test]
fn lanes_give_the_pair_by_pair_bits_with_lammps_arm_and_damping() {
    lanes_match_pair_by_pair(fcc_lammps, 120);
}

#[test]
fn lanes_give_the_pair_by_pair_bits_for_linear_disks() {
    lanes_match_pair_by_pair(hex, 120);
}

#[test]
fn rolling_resistance_stays_pair_by_pair() {
    let (_, contacts, _) = run_lanes(fcc, 1, 5, true);
    assert_eq!(contacts, 0, "rolling resistance is not on the lanes");
}
