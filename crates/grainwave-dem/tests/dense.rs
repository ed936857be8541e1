//! The dense pair kernel (frictionless, undamped, unrecorded 2-D/3-D packings) against the
//! generic pair loop, which the same systems take when contacts are recorded: same physics to
//! round-off, on one and two threads, across neighbour-list rebuilds; and the Hilbert order.
use grainwave_dem::contact::{LinearStiffness, NormalModel};
use grainwave_dem::walls::{Wall, WallMotion};
use grainwave_dem::{Material, Shape, SimBox, Species, System, SystemBuilder};

const D_M: f64 = 3e-3;

fn glass() -> Species {
    Species {
        name: "glass".into(),
        shape: Shape::Sphere,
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

/// A jittered, compressed fcc packing of `cells`³ cells (4 spheres each) in a periodic cube,
/// every nearest-neighbour pair overlapping, velocities up to `v` m/s per component.
fn fcc(cells: usize, v: f64, skin: f64, record: bool) -> System<3> {
    fcc_builder(cells, v, skin, record).build().unwrap()
}

fn fcc_builder(cells: usize, v: f64, skin: f64, record: bool) -> SystemBuilder<3> {
    fcc_spread(cells, v, skin, record, 1e-5)
}

/// [`fcc_builder`] with radii spread by `spread` (relative; 0: all equal).
fn fcc_spread(cells: usize, v: f64, skin: f64, record: bool, spread: f64) -> SystemBuilder<3> {
    let a = 2f64.sqrt() * D_M * (1.0 - 2e-4);
    let l = cells as f64 * a;
    let mut b = SystemBuilder::<3>::new();
    let s = b.add_species(glass());
    let mut rnd = Lcg(7);
    for i in 0..cells {
        for j in 0..cells {
            for k in 0..cells {
                for off in [[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]] {
                    let x = [i as f64 + off[0], j as f64 + off[1], k as f64 + off[2]]
                        .map(|c| (c * a + 1e-5 * D_M * rnd.next()).rem_euclid(l));
                    let u = [v * rnd.next(), v * rnd.next(), v * rnd.next()];
                    b.add_particle(x, u, 0.5 * D_M * (1.0 + spread * rnd.next()), s, None);
                }
            }
        }
    }
    b.simbox(SimBox::new([0.0; 3], [l; 3], [true; 3]).unwrap())
        .contact(NormalModel::Hertz, 1.0)
        .skin(skin)
        .dt(1e-8)
        .record_contacts(record);
    b
}

/// A compressed triangular lattice of `rows` × `cols` disks (sphere inertia) in a periodic
/// rectangle, linear springs (the other law of the dense kernel).
fn hex2d(rows: usize, cols: usize, v: f64, skin: f64, record: bool) -> System<2> {
    let a = D_M * (1.0 - 2e-4);
    let h = a * 3f64.sqrt() / 2.0;
    let (lx, ly) = (cols as f64 * a, rows as f64 * h);
    let mut b = SystemBuilder::<2>::new();
    let s = b.add_species(glass());
    let mut rnd = Lcg(11);
    for r in 0..rows {
        for c in 0..cols {
            let x = (c as f64 + 0.5 * (r % 2) as f64) * a;
            let y = r as f64 * h;
            let u = [v * rnd.next(), v * rnd.next()];
            b.add_particle([x, y], u, 0.5 * D_M * (1.0 + 1e-5 * rnd.next()), s, None);
        }
    }
    b.simbox(SimBox::new([0.0; 2], [lx, ly], [true; 2]).unwrap())
        .contact(NormalModel::Linear(LinearStiffness::Pair(1e6)), 1.0)
        .skin(skin)
        .dt(1e-8)
        .record_contacts(record);
    b.build().unwrap()
}

/// Positions and velocities in the input order (slots may differ between systems).
fn state<const D: usize>(s: &System<D>) -> Vec<([f64; D], [f64; D])> {
    let p = &s.particles;
    s.slots_by_id()
        .into_iter()
        .map(|k| (p.position(k), std::array::from_fn(|c| p.vel[c][k])))
        .collect()
}

fn run<const D: usize>(s: &mut System<D>, steps: usize) {
    for _ in 0..steps {
        s.step().unwrap();
    }
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// Largest difference of velocities relative to the largest speed, and of positions [m].
fn diff<const D: usize>(a: &[([f64; D], [f64; D])], b: &[([f64; D], [f64; D])]) -> (f64, f64) {
    let vmax = a
        .iter()
        .flat_map(|s| s.1.iter().map(|v| v.abs()))
        .fold(0.0, f64::max);
    let (mut dv, mut dx) = (0.0f64, 0.0f64);
    for (s, t) in a.iter().zip(b) {
        for c in 0..D {
            dx = dx.max((s.0[c] - t.0[c]).abs());
            dv = dv.max((s.1[c] - t.1[c]).abs());
        }
    }
    (dv / vmax, dx)
}

#[test]
fn dense_kernel_matches_the_generic_loop_in_3d() {
    // 11³·4 = 5324 spheres: stored along the Hilbert curve, two chunks on two threads; a small
    // skin and fast grains so that the lists are rebuilt several times
    let (cells, v, skin, steps) = (11, 2.0, 2e-6, 300);
    let mut generic = fcc(cells, v, skin, true);
    let mut dense = fcc(cells, v, skin, false);
    let n = dense.particles.len();
    assert_eq!(dense.neighbors().pairs.len(), 6 * n, "fcc: 12 partners each");
    assert_eq!(dense.contact_count(), 6 * n);
    let e0 = dense.total_energy();
    pool(1).install(|| {
        run(&mut generic, steps);
        run(&mut dense, steps);
    });
    let builds = dense.neighbors().builds;
    assert!(builds >= 3, "the run should rebuild the lists: {builds} builds");
    assert_eq!(builds, generic.neighbors().builds);
    let (g, d) = (state(&generic), state(&dense));
    let (dv, dx) = diff::<3>(&g, &d);
    // bitwise with the AVX2 kernel; the AVX-512 one takes √δ from a refined estimate (2 ulp),
    // and δ = rₛ − r amplifies one ulp of a position about 10⁴ times
    assert!(
        dv < 1e-9 && dx < 1e-15,
        "one thread: dense vs generic velocities {dv:e} (relative), positions {dx:e} m"
    );
    let err = (dense.total_energy() - e0).abs() / e0;
    assert!(err < 1e-5, "energy error {err:e}");
    assert!((dense.kinetic_energy() - generic.kinetic_energy()).abs() <= 1e-9 * e0);

    // the same run on two threads: the chunks' remote forces are summed in another order
    let mut two = fcc(cells, v, skin, false);
    pool(2).install(|| run(&mut two, steps));
    let (dv, dx) = diff::<3>(&d, &state(&two));
    assert!(
        dv < 1e-9 && dx < 1e-15,
        "two threads vs one: velocities {dv:e} (relative), positions {dx:e} m"
    );
}

#[test]
fn dense_kernel_matches_the_generic_loop_in_2d() {
    let (v, skin, steps) = (2.0, 2e-6, 300);
    let mut generic = hex2d(40, 40, v, skin, true);
    let mut dense = hex2d(40, 40, v, skin, false);
    let n = dense.particles.len();
    assert_eq!(
        dense.neighbors().pairs.len(),
        3 * n,
        "triangular lattice: 6 partners each"
    );
    let e0 = dense.total_energy();
    pool(1).install(|| {
        run(&mut generic, steps);
        run(&mut dense, steps);
    });
    assert!(dense.neighbors().builds >= 3);
    let (dv, dx) = diff::<2>(&state(&generic), &state(&dense));
    assert!(dv < 1e-9 && dx < 1e-15, "velocities {dv:e}, positions {dx:e} m");
    let err = (dense.total_energy() - e0).abs() / e0;
    assert!(err < 1e-5, "energy error {err:e}");
}

#[test]
fn large_packings_are_stored_along_a_hilbert_curve() {
    let s = fcc(11, 0.0, 3e-4, false);
    let n = s.particles.len();
    assert!(n >= grainwave_dem::system::SPATIAL_ORDER_MIN_PARTICLES);
    let slots = s.slots_by_id();
    let mut seen = vec![false; n];
    for &k in &slots {
        assert!(k < n && !seen[k], "slots_by_id is a permutation");
        seen[k] = true;
    }
    assert!(
        slots.iter().enumerate().any(|(i, &k)| i != k),
        "the order was applied"
    );
    // consecutive slots are neighbours in space: mean step about one spacing (the input
    // order jumps a whole row every few particles)
    let p = &s.particles;
    let l = s.simbox.periodic_lengths();
    let mean: f64 = (1..n)
        .map(|k| {
            (0..3)
                .map(|c| {
                    let d = p.pos[c][k] - p.pos[c][k - 1];
                    let d = d - l[c] * (d / l[c]).round();
                    d * d
                })
                .sum::<f64>()
                .sqrt()
        })
        .sum::<f64>()
        / (n - 1) as f64;
    assert!(
        mean < 1.5 * D_M,
        "mean distance between consecutive slots {mean:e} m"
    );
    // small systems keep the input order
    let small = fcc(4, 0.0, 3e-4, false);
    assert!(small.slots_by_id().iter().enumerate().all(|(i, &k)| i == k));
}

#[test]
fn fused_verlet_halves_give_the_numbers_of_the_separate_passes() {
    // without walls the step takes the positions into the kernel's records in the first
    // Verlet half and the forces from them in the second; a wall that never touches turns
    // that off without changing the physics
    let (cells, v, skin, steps) = (11, 0.05, 2e-8, 40);
    for threads in [1, 2] {
        let mut fused = fcc(cells, v, skin, false);
        let mut b = fcc_builder(cells, v, skin, false);
        b.add_wall(Wall::new("far", [0.0, 0.0, -1.0], [0.0, 0.0, -1.0], WallMotion::Fixed, None).unwrap());
        let mut separate = b.build().unwrap();
        assert!(
            fused.particles.len() >= 4096,
            "large enough for a team of {threads}"
        );
        let (ke_f, ke_s) = pool(threads).install(|| {
            let mut ke = (Vec::new(), Vec::new());
            for _ in 0..steps {
                fused.step().unwrap();
                separate.step().unwrap();
                ke.0.push(fused.kinetic_energy().to_bits());
                ke.1.push(separate.kinetic_energy().to_bits());
            }
            ke
        });
        assert!(fused.neighbors().builds > 1, "the run crosses a rebuild");
        assert_eq!(ke_f, ke_s, "{threads} threads: kinetic energy step by step");
        assert_eq!(state(&fused), state(&separate), "{threads} threads");
        assert_eq!(
            fused.particles.force, separate.particles.force,
            "{threads} threads"
        );
    }
}

#[test]
fn advance_gives_the_numbers_of_single_steps() {
    // `advance` runs the second half of each step and the first half of the next as one
    // pass; the states, forces and energies must be those of single steps, bitwise, across
    // neighbour rebuilds, on one and two threads, in 3-D and 2-D
    let (cells, v, skin) = (11, 0.05, 2e-8);
    let pieces = [1u64, 2, 7, 30];
    let steps: u64 = pieces.iter().sum();
    for threads in [1, 2] {
        let mut single = fcc(cells, v, skin, false);
        let mut joined = fcc(cells, v, skin, false);
        pool(threads).install(|| {
            for &k in &pieces {
                for _ in 0..k {
                    single.step().unwrap();
                }
                joined.advance(k).unwrap();
                let (a, b) = (single.kinetic_energy(), joined.kinetic_energy());
                assert_eq!(a.to_bits(), b.to_bits(), "{threads} threads: KE after {k}");
                assert_eq!(single.energy_error().to_bits(), joined.energy_error().to_bits());
                assert_eq!(state(&single), state(&joined), "{threads} threads");
                assert_eq!(
                    single.particles.force, joined.particles.force,
                    "{threads} threads"
                );
            }
        });
        assert!(joined.neighbors().builds > 1, "the run crosses a rebuild");
        assert_eq!(joined.step_count, steps);
        let joins = steps - pieces.len() as u64;
        assert_eq!(
            joined.neighbors().dense().joined_passes(),
            joins,
            "every join fused"
        );
        assert_eq!(single.neighbors().dense().joined_passes(), 0);
    }
    let mut single = hex2d(80, 80, 0.05, 2e-8, false);
    let mut joined = hex2d(80, 80, 0.05, 2e-8, false);
    for _ in 0..25 {
        single.step().unwrap();
    }
    joined.advance(25).unwrap();
    assert_eq!(state(&single), state(&joined));
    assert_eq!(single.particles.force, joined.particles.force);
    assert_eq!(
        single.kinetic_energy().to_bits(),
        joined.kinetic_energy().to_bits()
    );
    assert_eq!(joined.neighbors().dense().joined_passes(), 24);
}

#[test]
fn a_shared_stiffness_is_stored_once() {
    // equal spheres of one material: one stiffness for every pair, not stored per pair; the
    // dense kernels (broadcast) and the generic loop (per-pair accessor) agree as with a
    // stored list; unequal radii store one per pair
    let (cells, v, skin, steps) = (9, 2.0, 2e-6, 200);
    let mut generic = fcc_spread(cells, v, skin, true, 0.0).build().unwrap();
    let mut dense = fcc_spread(cells, v, skin, false, 0.0).build().unwrap();
    let poly = fcc_spread(cells, v, skin, false, 1e-5).build().unwrap();
    // a second material on every other sphere of a short row: no shared E*, one stiffness
    // per pair
    let mixed = {
        let mut b = SystemBuilder::<3>::new();
        let mut steel = glass();
        steel.name = "steel".into();
        steel.material.young_modulus_pa = 200e9;
        let s = [b.add_species(glass()), b.add_species(steel)];
        // a tetrahedron (every pair touching: not a chain) of edge 0.999 D
        let a = 0.999 * D_M / 8f64.sqrt();
        let corners = [
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ];
        for (i, c) in corners.iter().enumerate() {
            b.add_particle(c.map(|x| x * a), [0.0; 3], 0.5 * D_M, s[i % 2], None);
        }
        b.contact(NormalModel::Hertz, 1.0).dt(1e-8);
        b.build().unwrap()
    };
    let (one, many, each) = (
        &dense.neighbors().pairs,
        &poly.neighbors().pairs,
        &mixed.neighbors().pairs,
    );
    assert!(one.uniform_stiffness().is_some() && one.stiffnesses().is_empty());
    assert!(
        many.uniform_stiffness().is_none() && many.hertz_scale().is_some() && many.stiffnesses().is_empty()
    );
    assert!(
        each.uniform_stiffness().is_none()
            && each.hertz_scale().is_none()
            && each.stiffnesses().len() == each.len()
    );
    assert_eq!(one.len(), many.len());
    assert_eq!(each.len(), 6);
    assert!(!mixed.neighbors().is_chain());
    // from the radii: the law's number, bitwise
    let p = &poly.particles;
    for i in 0..p.len() {
        for q in many.start[i] as usize..many.start[i + 1] as usize {
            let j = many.j[q] as usize;
            let law = poly.laws().pair(
                p.species[i],
                p.radius[i],
                p.mass[i],
                p.species[j],
                p.radius[j],
                p.mass[j],
            );
            assert_eq!(
                many.stiffness(q, i, j, &p.radius).to_bits(),
                law.k.to_bits(),
                "pair {q}"
            );
        }
    }
    let k = one.uniform_stiffness().unwrap();
    let want = (4.0 / 3.0)
        * {
            // Hertz: (4/3) E* √R*, E* = E / (2(1 − ν²)), R* = R/2
            let m = glass().material;
            m.young_modulus_pa / (2.0 * (1.0 - m.poisson_ratio.powi(2)))
        }
        * (0.25 * D_M).sqrt();
    assert!((k - want).abs() <= 1e-12 * want, "k = {k:e}, Hertz {want:e}");
    let e0 = dense.total_energy();
    pool(1).install(|| {
        run(&mut generic, steps);
        run(&mut dense, steps);
    });
    assert!(dense.neighbors().builds >= 2);
    assert!(
        dense.neighbors().pairs.uniform_stiffness().is_some(),
        "still shared after rebuilds"
    );
    let (dv, dx) = diff::<3>(&state(&generic), &state(&dense));
    assert!(dv < 1e-9 && dx < 1e-15, "dense vs generic: {dv:e}, {dx:e} m");
    let err = (dense.total_energy() - e0).abs() / e0;
    assert!(err < 1e-5, "energy error {err:e}");
}

#[test]
fn ghosts_carry_the_forces_between_chunks() {
    // 15³·4 = 13500 spheres: six chunks on two threads. A pair whose partner lies in a later
    // chunk takes the partner's ghost (its position copied, the forces on it summed and
    // added to it after the kernel). Stale ghost positions or lost ghost forces would show
    // against the generic loop on one thread, and in the total force (Newton's third law).
    let (cells, v, skin, steps) = (15, 2.0, 1e-6, 120);
    let mut generic = fcc(cells, v, skin, true);
    pool(1).install(|| run(&mut generic, steps));
    let mut dense = fcc(cells, v, skin, false);
    let n = dense.particles.len();
    let p0: [f64; 3] = std::array::from_fn(|c| {
        (0..n)
            .map(|i| dense.particles.mass[i] * dense.particles.vel[c][i])
            .sum()
    });
    pool(2).install(|| {
        // single steps (separate halves), then joined ones, across rebuilds
        run(&mut dense, steps / 2);
        dense.advance((steps - steps / 2) as u64).unwrap();
    });
    let ws = dense.neighbors().dense();
    assert_eq!(ws.chunk_count(), 6);
    let (far, ghosts) = (ws.remote_pairs(), ws.ghosts());
    assert!(
        far > n / 10 && ghosts > 0 && ghosts < far,
        "{far} cross-chunk pairs, {ghosts} ghosts"
    );
    assert!(dense.neighbors().builds >= 3, "the run should rebuild the lists");
    assert_eq!(dense.neighbors().builds, generic.neighbors().builds);
    let (dv, dx) = diff::<3>(&state(&generic), &state(&dense));
    assert!(
        dv < 1e-9 && dx < 1e-15,
        "two threads (six chunks) vs the generic loop: velocities {dv:e} (relative), positions {dx:e} m"
    );
    let f = &dense.particles.force;
    for c in 0..3 {
        let sum: f64 = f[c].iter().sum();
        let scale: f64 = f[c].iter().map(|x| x.abs()).sum();
        assert!(
            sum.abs() <= 1e-12 * scale,
            "Σ F_{c} = {sum:e} N of Σ|F| {scale:e} N"
        );
        let p: f64 = (0..n)
            .map(|i| dense.particles.mass[i] * dense.particles.vel[c][i])
            .sum();
        let pscale: f64 = (0..n)
            .map(|i| dense.particles.mass[i] * dense.particles.vel[c][i].abs())
            .sum();
        assert!(
            (p - p0[c]).abs() <= 1e-12 * pscale,
            "momentum {c}: {p:e} from {:e}",
            p0[c]
        );
    }
}

/// Spheres and disks in one layer (Hertz: sphere pairs F = kδ^{3/2}, disk pairs the linear
/// line law): no single law, so the generic loop runs even without recording, and its
/// forces must start from zero every step, as in the recorded run.
#[test]
fn mixed_laws_take_the_generic_loop_with_or_without_recording() {
    let build = |record: bool| {
        let (rows, cols) = (12, 12);
        let a = D_M * (1.0 - 2e-4);
        let h = a * 3f64.sqrt() / 2.0;
        let mut b = SystemBuilder::<2>::new();
        let sphere = b.add_species(glass());
        let disk = b.add_species(Species {
            name: "disk".into(),
            shape: Shape::Cylinder { length_m: D_M },
            ..glass()
        });
        let mut rnd = Lcg(5);
        for r in 0..rows {
            for c in 0..cols {
                let x = (c as f64 + 0.5 * (r % 2) as f64) * a;
                let s = if (r + c) % 2 == 0 { sphere } else { disk };
                b.add_particle(
                    [x, r as f64 * h],
                    [0.5 * rnd.next(), 0.5 * rnd.next()],
                    0.5 * D_M,
                    s,
                    None,
                );
            }
        }
        b.simbox(SimBox::new([0.0; 2], [cols as f64 * a, rows as f64 * h], [true; 2]).unwrap())
            .contact(NormalModel::Hertz, 1.0)
            .dt(1e-8)
            .record_contacts(record);
        b.build().unwrap()
    };
    let (mut recorded, mut plain) = (build(true), build(false));
    assert!(!plain.laws().is_uniform());
    let e0 = plain.total_energy();
    run(&mut recorded, 2000);
    run(&mut plain, 2000);
    let (dv, dx) = diff::<2>(&state(&recorded), &state(&plain));
    assert!(dv < 1e-12 && dx < 1e-18, "velocities {dv:e}, positions {dx:e} m");
    let err = (plain.total_energy() - e0).abs() / e0;
    assert!(err < 3e-5, "energy error {err:e}");
}
