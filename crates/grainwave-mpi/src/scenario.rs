//! The reference check of a decomposed run: a frictional box of spheres with walls and a
//! piston (Hertz–Mindlin, μ = 0.5, restitution 0.9, gravity), run on one process as an
//! undivided [`System`] and on several ranks, and the comparison of the two end states.
use grainwave_dem::contact::tangential::TangentialModel;
use grainwave_dem::domain::RankState;
use grainwave_dem::{
    ContactHandover, DemError, Material, NormalModel, Shape, SimBox, Species, System, SystemBuilder, Wall,
    WallMotion,
};
use rand::{RngExt, SeedableRng};
use std::fmt::Write as _;

/// Sphere radius [m] (±3 %).
pub const RADIUS_M: f64 = 1e-3;
/// Lattice spacing of the initial packing [m].
pub const SPACING_M: f64 = 2.06e-3;
/// Time step [s] (a fiftieth of the Hertz contact time at 1 m/s).
pub const TIMESTEP_S: f64 = 1e-6;
/// Speed of the piston (the top wall, moving down) [m/s].
pub const PISTON_SPEED_M_PER_S: f64 = 0.5;

/// The top wall of [`frictional_box`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Piston {
    /// moving down at [`PISTON_SPEED_M_PER_S`]
    Driven,
    /// a free plate of 5 g, thrown down at [`PISTON_SPEED_M_PER_S`] and pushed by 0.5 N
    /// (its motion depends on the push of particles on every rank)
    Free,
}

/// `nx × ny × nz` spheres (jittered simple cubic, random velocities of about 0.5 m/s,
/// seeded) in a box of six walls whose top is a piston moving down, with gravity along −z.
pub fn frictional_box(nx: usize, ny: usize, nz: usize, seed: u64) -> Result<SystemBuilder<3>, DemError> {
    frictional_box_with(nx, ny, nz, seed, Piston::Driven)
}

/// [`frictional_box`] with the given top wall.
pub fn frictional_box_with(
    nx: usize,
    ny: usize,
    nz: usize,
    seed: u64,
    piston: Piston,
) -> Result<SystemBuilder<3>, DemError> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let mut b = SystemBuilder::<3>::new();
    let s = b.add_species(Species {
        name: "bead".into(),
        shape: Shape::Sphere,
        material: Material {
            young_modulus_pa: 5e7,
            poisson_ratio: 0.3,
            density_kg_m3: 1000.0,
        },
    });
    let h = SPACING_M;
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let jitter = |r: &mut rand_pcg::Pcg64| (r.random::<f64>() - 0.5) * 0.02 * h;
                let x = [
                    (i as f64 + 0.5) * h + jitter(&mut rng),
                    (j as f64 + 0.5) * h + jitter(&mut rng),
                    (k as f64 + 0.5) * h + jitter(&mut rng),
                ];
                let v = std::array::from_fn(|_| (rng.random::<f64>() - 0.5) * 1.0);
                let r = RADIUS_M * (1.0 + (rng.random::<f64>() - 0.5) * 0.06);
                b.add_particle(x, v, r, s, None);
            }
        }
    }
    let l = [nx as f64 * h, ny as f64 * h, nz as f64 * h];
    let wall = |name: &str, p: [f64; 3], n: [f64; 3], m: WallMotion<3>| Wall::new(name, p, n, m, None);
    b.add_wall(wall("x_lo", [0.0; 3], [-1.0, 0.0, 0.0], WallMotion::Fixed)?);
    b.add_wall(wall(
        "x_hi",
        [l[0], 0.0, 0.0],
        [1.0, 0.0, 0.0],
        WallMotion::Fixed,
    )?);
    b.add_wall(wall("y_lo", [0.0; 3], [0.0, -1.0, 0.0], WallMotion::Fixed)?);
    b.add_wall(wall(
        "y_hi",
        [0.0, l[1], 0.0],
        [0.0, 1.0, 0.0],
        WallMotion::Fixed,
    )?);
    b.add_wall(wall("floor", [0.0; 3], [0.0, 0.0, -1.0], WallMotion::Fixed)?);
    let motion = match piston {
        Piston::Driven => WallMotion::Velocity {
            velocity: [0.0, 0.0, -PISTON_SPEED_M_PER_S],
        },
        Piston::Free => WallMotion::Free {
            mass_kg: 5e-3,
            external_force_n: [0.0, 0.0, -0.5],
            initial_speed_m_per_s: -PISTON_SPEED_M_PER_S,
        },
    };
    b.add_wall(wall("piston", [0.0, 0.0, l[2]], [0.0, 0.0, 1.0], motion)?);
    b.simbox(SimBox::new(
        [-h; 3],
        std::array::from_fn(|c| l[c] + h),
        [false; 3],
    )?)
    .dt(TIMESTEP_S)
    .gravity([0.0, 0.0, -9.81])
    .contact(NormalModel::Hertz, 0.9)
    .tangential(
        TangentialModel::Mindlin {
            friction: 0.5,
            damping_ratio: 0.0,
        },
        None,
    );
    Ok(b)
}

/// The end state of a run, as the check compares it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EndState {
    /// every particle, sorted by id
    pub particles: Vec<RankState<3>>,
    /// every contact's tangential state, sorted
    pub contacts: ContactHandover<3>,
    /// total energy, initial energy, work in, dissipated [J]
    pub energy: [f64; 4],
    /// each wall's force from the particles [N]
    pub wall_forces: Vec<[f64; 3]>,
    /// each wall's point [m]
    pub wall_points: Vec<[f64; 3]>,
}

impl EndState {
    /// The end state of an undivided system.
    pub fn of_system(sys: &System<3>) -> Self {
        let p = &sys.particles;
        let mut particles: Vec<RankState<3>> = (0..p.len())
            .map(|i| RankState {
                tag: p.tag[i],
                pos: p.position(i),
                vel: p.velocity(i),
                omega: p
                    .rot
                    .as_ref()
                    .map(|r| std::array::from_fn(|c| r.omega[c][i]))
                    .unwrap_or([0.0; 3]),
            })
            .collect();
        particles.sort_by_key(|s| s.tag);
        let mut contacts = sys.contact_handover();
        contacts.pairs.sort_by_key(|x| (x.0, x.1));
        contacts.walls.sort_by_key(|x| (x.0, x.1));
        let l = sys.ledger();
        EndState {
            particles,
            contacts,
            energy: [sys.total_energy(), l.initial_j, l.work_in_j, l.dissipated_j],
            wall_forces: sys.walls.iter().map(|w| w.force).collect(),
            wall_points: sys.walls.iter().map(|w| w.point).collect(),
        }
    }

    /// Text, one record per line, floats in Rust's shortest round-trip form.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let e = &self.energy;
        let _ = writeln!(s, "energy {} {} {} {}", e[0], e[1], e[2], e[3]);
        for f in &self.wall_forces {
            let _ = writeln!(s, "wall {} {} {}", f[0], f[1], f[2]);
        }
        for p in &self.wall_points {
            let _ = writeln!(s, "point {} {} {}", p[0], p[1], p[2]);
        }
        for p in &self.particles {
            let _ = write!(s, "p {}", p.tag);
            for x in p.pos.iter().chain(&p.vel).chain(&p.omega) {
                let _ = write!(s, " {x}");
            }
            s.push('\n');
        }
        for (tag, (a, b, c)) in self
            .contacts
            .pairs
            .iter()
            .map(|(a, b, c)| ("c", (*a, *b, c)))
            .chain(
                self.contacts
                    .walls
                    .iter()
                    .map(|(w, t, c)| ("w", (*w as u64, *t, c))),
            )
        {
            let _ = write!(s, "{tag} {a} {b}");
            for x in c.ft.iter().chain(std::iter::once(&c.a)).chain(&c.g) {
                let _ = write!(s, " {x}");
            }
            s.push('\n');
        }
        s
    }

    /// Reads [`EndState::to_text`]; the error names the line.
    pub fn from_text(text: &str) -> Result<Self, String> {
        let mut st = EndState::default();
        for (n, line) in text.lines().enumerate() {
            let bad = |m: &str| format!("line {}: {m}: `{line}`", n + 1);
            let mut w = line.split_whitespace();
            let kind = w.next().ok_or_else(|| bad("empty"))?;
            let rest: Vec<&str> = w.collect();
            let f = |k: usize| -> Result<f64, String> {
                rest.get(k)
                    .ok_or_else(|| bad("too few fields"))?
                    .parse::<f64>()
                    .map_err(|_| bad("not a number"))
            };
            let u = |k: usize| -> Result<u64, String> {
                rest.get(k)
                    .ok_or_else(|| bad("too few fields"))?
                    .parse::<u64>()
                    .map_err(|_| bad("not an id"))
            };
            match kind {
                "energy" => st.energy = [f(0)?, f(1)?, f(2)?, f(3)?],
                "wall" => st.wall_forces.push([f(0)?, f(1)?, f(2)?]),
                "point" => st.wall_points.push([f(0)?, f(1)?, f(2)?]),
                "p" => st.particles.push(RankState {
                    tag: u(0)?,
                    pos: [f(1)?, f(2)?, f(3)?],
                    vel: [f(4)?, f(5)?, f(6)?],
                    omega: [f(7)?, f(8)?, f(9)?],
                }),
                "c" | "w" => {
                    let c = grainwave_dem::ContactState {
                        ft: [f(2)?, f(3)?, f(4)?],
                        a: f(5)?,
                        g: [f(6)?, f(7)?, f(8)?],
                    };
                    if kind == "c" {
                        st.contacts.pairs.push((u(0)?, u(1)?, c));
                    } else {
                        st.contacts.walls.push((u(0)? as u32, u(1)?, c));
                    }
                }
                _ => return Err(bad("unknown record")),
            }
        }
        Ok(st)
    }
}

/// How far two end states are apart.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Difference {
    /// largest position difference [m]
    pub position_m: f64,
    /// largest velocity difference [m/s]
    pub velocity_m_per_s: f64,
    /// largest angular velocity difference [rad/s]
    pub omega_rad_per_s: f64,
    /// largest difference of a contact's elastic tangential force, over the largest such force
    pub tangential_relative: f64,
    /// contacts in one state and not the other
    pub contacts_unmatched: usize,
    /// particles in one state and not the other
    pub particles_unmatched: usize,
    /// contacts compared
    pub contacts: usize,
}

/// Compares two end states particle by particle (by id) and contact by contact (by ids).
pub fn compare(a: &EndState, b: &EndState) -> Difference {
    let mut d = Difference::default();
    let bp: std::collections::HashMap<u64, &RankState<3>> = b.particles.iter().map(|s| (s.tag, s)).collect();
    for s in &a.particles {
        let Some(t) = bp.get(&s.tag) else {
            d.particles_unmatched += 1;
            continue;
        };
        for c in 0..3 {
            d.position_m = d.position_m.max((s.pos[c] - t.pos[c]).abs());
            d.velocity_m_per_s = d.velocity_m_per_s.max((s.vel[c] - t.vel[c]).abs());
            d.omega_rad_per_s = d.omega_rad_per_s.max((s.omega[c] - t.omega[c]).abs());
        }
    }
    d.particles_unmatched += b
        .particles
        .len()
        .saturating_sub(a.particles.len() - d.particles_unmatched);
    let bc: std::collections::HashMap<(u64, u64), &grainwave_dem::ContactState<3>> =
        b.contacts.pairs.iter().map(|(x, y, c)| ((*x, *y), c)).collect();
    let scale = a
        .contacts
        .pairs
        .iter()
        .flat_map(|(_, _, c)| c.ft)
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let mut matched = 0;
    for (x, y, c) in &a.contacts.pairs {
        match bc.get(&(*x, *y)) {
            Some(o) => {
                matched += 1;
                for k in 0..3 {
                    let e = (c.ft[k] - o.ft[k]).abs() / scale.max(f64::MIN_POSITIVE);
                    d.tangential_relative = d.tangential_relative.max(e);
                }
            }
            None => d.contacts_unmatched += 1,
        }
    }
    d.contacts = matched;
    d.contacts_unmatched += b.contacts.pairs.len() - matched;
    d
}
