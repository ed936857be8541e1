//! Particle state in structure-of-arrays storage.

/// The largest particle id: ids are stored as int64 in `.npz` files, VTK and NumPy arrays.
pub const MAX_PARTICLE_ID: u64 = i64::MAX as u64;

/// All particles of a system, one array per quantity (structure of arrays).
///
/// Index `i` is the particle's slot (slots may be reordered for memory locality). Two
/// numbers name a particle and move with it through every reorder:
/// - `tag[i]`: its **id**, the number users see (the `id` column of the state file it came
///   from, else assigned in input order; unique, any value in 0..=i64::MAX). Outputs, error
///   messages and `sensors.particle` use it.
/// - `id[i]`: its **input index**, 0..n−1 in the order the particles were added; outputs
///   are written in this order (so a file read and written back keeps its row order).
#[derive(Debug, Clone)]
pub struct Particles<const D: usize> {
    /// position components [m]
    pub pos: [Vec<f64>; D],
    /// velocity components [m/s]
    pub vel: [Vec<f64>; D],
    /// force components [N] (contact forces of the last evaluation; gravity is separate)
    pub force: [Vec<f64>; D],
    /// radius [m]
    pub radius: Vec<f64>,
    /// mass [kg]
    pub mass: Vec<f64>,
    /// 1/mass [1/kg]; 0 for a particle held fixed
    pub inv_mass: Vec<f64>,
    /// species index into the system's species table
    pub species: Vec<u16>,
    /// input index, 0..n−1 in the order the particles were added (dense: outputs use it as
    /// an array index); see `tag` for the id users see
    pub id: Vec<u32>,
    /// the particle's id as users see it (state files, outputs, `sensors.particle`); by
    /// default the input index, else the id its state file gives it (LAMMPS calls this the
    /// atom tag). Unique; [`SystemBuilder::build`](crate::SystemBuilder::build) checks.
    pub tag: Vec<u64>,
    /// rotation state, when the system has tangential forces or rolling resistance
    pub rot: Option<Rotation>,
}

/// Angular velocities and torques: three components in 3-D, only `[2]` (about z, normal to
/// the plane of motion) in 2-D.
#[derive(Debug, Clone, Default)]
pub struct Rotation {
    /// angular velocity [rad/s]
    pub omega: [Vec<f64>; 3],
    /// torque [N·m]
    pub torque: [Vec<f64>; 3],
    /// 1/I [1/(kg·m²)] (I = 2/5 mR² for spheres, 1/2 mR² for cylinders about their axis); 0 fixed
    pub inv_inertia: Vec<f64>,
    /// I [kg·m²]
    pub inertia: Vec<f64>,
}

impl Rotation {
    /// The components in use: `[2]` in 2-D, `[0, 1, 2]` in 3-D.
    pub fn components(d: usize) -> &'static [usize] {
        match d {
            2 => &[2],
            3 => &[0, 1, 2],
            _ => &[],
        }
    }
}

impl<const D: usize> Default for Particles<D> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const D: usize> Particles<D> {
    /// An empty set.
    pub fn new() -> Self {
        Particles {
            pos: std::array::from_fn(|_| Vec::new()),
            vel: std::array::from_fn(|_| Vec::new()),
            force: std::array::from_fn(|_| Vec::new()),
            radius: Vec::new(),
            mass: Vec::new(),
            inv_mass: Vec::new(),
            species: Vec::new(),
            id: Vec::new(),
            tag: Vec::new(),
            rot: None,
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.radius.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.radius.is_empty()
    }

    /// Adds a particle and returns its slot; its input index and its id (`tag`) are the
    /// slot (set another id with [`Particles::set_tag`] or the builder).
    pub fn push(&mut self, pos: [f64; D], vel: [f64; D], radius: f64, mass: f64, species: u16) -> usize {
        let i = self.len();
        for c in 0..D {
            self.pos[c].push(pos[c]);
            self.vel[c].push(vel[c]);
            self.force[c].push(0.0);
        }
        self.radius.push(radius);
        self.mass.push(mass);
        self.inv_mass.push(if mass.is_finite() && mass > 0.0 {
            1.0 / mass
        } else {
            0.0
        });
        self.species.push(species);
        self.id.push(i as u32);
        self.tag.push(i as u64);
        i
    }

    /// Gives slot `i` the id `tag` (uniqueness is checked when the system is built).
    pub fn set_tag(&mut self, i: usize, tag: u64) {
        self.tag[i] = tag;
    }

    /// For each input index (0..n−1, see `id`), the slot that holds that particle now.
    pub fn slots_in_input_order(&self) -> Vec<usize> {
        let mut slots = vec![usize::MAX; self.len()];
        for (slot, &id) in self.id.iter().enumerate() {
            if let Some(s) = slots.get_mut(id as usize) {
                *s = slot;
            }
        }
        slots
    }

    /// The slot of the particle with id `tag`, if any (a linear search: for set-up, not for
    /// loops over particles).
    pub fn slot_of_tag(&self, tag: u64) -> Option<usize> {
        self.tag.iter().position(|&t| t == tag)
    }

    /// The first id given to two particles, with their slots (ascending), if any.
    pub fn duplicate_tag(&self) -> Option<(u64, usize, usize)> {
        let mut order: Vec<usize> = (0..self.tag.len()).collect();
        order.sort_unstable_by_key(|&i| (self.tag[i], i));
        order
            .windows(2)
            .find(|w| self.tag[w[0]] == self.tag[w[1]])
            .map(|w| (self.tag[w[0]], w[0].min(w[1]), w[0].max(w[1])))
    }

    /// Permutes every per-particle array (rotation included): slot `k` takes old slot
    /// `perm[k]`. `perm` must be a permutation of `0..len()`; `id` and `tag` move with the
    /// particles, so `id[k]` stays the input index and `tag[k]` the id of what now lives in
    /// slot `k`.
    ///
    /// # Panics
    /// If `perm` is not a permutation of `0..len()` (a programming error, not user input).
    pub fn reorder(&mut self, perm: &[u32]) {
        let n = self.len();
        assert_eq!(perm.len(), n, "reorder: permutation length");
        let mut seen = vec![false; n];
        for &k in perm {
            let k = k as usize;
            assert!(k < n && !seen[k], "reorder: not a permutation");
            seen[k] = true;
        }
        fn apply<T: Copy>(v: &mut Vec<T>, perm: &[u32]) {
            if v.len() == perm.len() {
                *v = perm.iter().map(|&k| v[k as usize]).collect();
            }
        }
        for c in 0..D {
            apply(&mut self.pos[c], perm);
            apply(&mut self.vel[c], perm);
            apply(&mut self.force[c], perm);
        }
        apply(&mut self.radius, perm);
        apply(&mut self.mass, perm);
        apply(&mut self.inv_mass, perm);
        apply(&mut self.species, perm);
        apply(&mut self.id, perm);
        apply(&mut self.tag, perm);
        if let Some(r) = self.rot.as_mut() {
            for c in 0..3 {
                apply(&mut r.omega[c], perm);
                apply(&mut r.torque[c], perm);
            }
            apply(&mut r.inv_inertia, perm);
            apply(&mut r.inertia, perm);
        }
    }

    /// Bytes held by the arrays (capacities).
    pub fn bytes(&self) -> usize {
        let mut b = (self.radius.capacity() + self.mass.capacity() + self.inv_mass.capacity()) * 8
            + self.species.capacity() * 2
            + self.id.capacity() * 4
            + self.tag.capacity() * 8;
        for c in 0..D {
            b += (self.pos[c].capacity() + self.vel[c].capacity() + self.force[c].capacity()) * 8;
        }
        if let Some(r) = &self.rot {
            for c in 0..3 {
                b += (r.omega[c].capacity() + r.torque[c].capacity()) * 8;
            }
            b += (r.inv_inertia.capacity() + r.inertia.capacity()) * 8;
        }
        b
    }

    /// Position of particle `i`.
    #[inline(always)]
    pub fn position(&self, i: usize) -> [f64; D] {
        std::array::from_fn(|c| self.pos[c][i])
    }

    /// Velocity of particle `i`.
    #[inline(always)]
    pub fn velocity(&self, i: usize) -> [f64; D] {
        std::array::from_fn(|c| self.vel[c][i])
    }

    /// Contact force on particle `i`.
    #[inline(always)]
    pub fn force_on(&self, i: usize) -> [f64; D] {
        std::array::from_fn(|c| self.force[c][i])
    }

    /// Rotational kinetic energy Σ ½ I ω² [J] (0 without rotation).
    pub fn rotational_energy(&self) -> f64 {
        let Some(r) = &self.rot else { return 0.0 };
        let mut e = 0.0;
        for &c in Rotation::components(D) {
            for (w, i) in r.omega[c].iter().zip(&r.inertia) {
                e += 0.5 * i * w * w;
            }
        }
        e
    }

    /// Switches rotation on with the inertia factors (I/(mR²)) of each particle.
    pub fn enable_rotation(&mut self, inertia_factor: impl Fn(usize) -> f64) {
        let n = self.len();
        let mut r = Rotation::default();
        for &c in Rotation::components(D) {
            r.omega[c] = vec![0.0; n];
            r.torque[c] = vec![0.0; n];
        }
        r.inertia = (0..n)
            .map(|i| inertia_factor(i) * self.mass[i] * self.radius[i] * self.radius[i])
            .collect();
        r.inv_inertia = (0..n)
            .map(|i| {
                if self.inv_mass[i] > 0.0 {
                    1.0 / r.inertia[i]
                } else {
                    0.0
                }
            })
            .collect();
        self.rot = Some(r);
    }

    /// Translational kinetic energy Σ ½ m v² [J].
    pub fn kinetic_energy(&self) -> f64 {
        let mut e = 0.0;
        for i in 0..self.len() {
            let mut v2 = 0.0;
            for c in 0..D {
                v2 += self.vel[c][i] * self.vel[c][i];
            }
            e += 0.5 * self.mass[i] * v2;
        }
        e
    }

    /// True when every position and velocity is finite.
    pub fn all_finite(&self) -> bool {
        (0..D).all(|c| {
            self.pos[c]
                .iter()
                .chain(self.vel[c].iter())
                .all(|x| x.is_finite())
        })
    }

    /// Smallest radius [m] (infinity when empty).
    pub fn min_radius(&self) -> f64 {
        self.radius.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// Largest radius [m] (0 when empty).
    pub fn max_radius(&self) -> f64 {
        self.radius.iter().copied().fold(0.0, f64::max)
    }
}
