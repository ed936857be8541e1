//! In-memory force network of one output frame. SI units throughout.

/// Particle shape as written by the engine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// a sphere (thickness 0 in the file); rendered as the disk of its equatorial section
    Sphere,
    /// a cylinder with its axis along z (seen end-on: a disk of its length)
    Cylinder,
    /// a disk with its axis along z
    Disk,
}

impl Shape {
    /// The name used in the files.
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Sphere => "sphere",
            Shape::Cylinder => "cylinder",
            Shape::Disk => "disk",
        }
    }

    /// Parses a file name (`sphere`, `cylinder`, `disk`; case-insensitive).
    pub fn parse(s: &str) -> Option<Shape> {
        match s.trim().to_ascii_lowercase().as_str() {
            "sphere" => Some(Shape::Sphere),
            "cylinder" => Some(Shape::Cylinder),
            "disk" => Some(Shape::Disk),
            _ => None,
        }
    }
}

/// One particle of a frame.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Particle {
    /// the engine's particle id (stable across frames)
    pub id: i64,
    /// centre [m]
    pub position_m: [f64; 3],
    /// radius [m]
    pub radius_m: f64,
    /// thickness along z [m] (0 for spheres)
    pub thickness_m: f64,
    /// shape
    pub shape: Shape,
}

impl Particle {
    /// The optical thickness used for rendering [m]: the particle's thickness for disks and
    /// cylinders, the diameter 2R for spheres (the chord through the centre). The fringe order
    /// of a disk model does not depend on this choice (N ∝ F/f_σ, the thickness cancels), only
    /// the stress values in Pa do.
    pub fn optical_thickness_m(&self) -> f64 {
        match self.shape {
            Shape::Sphere => 2.0 * self.radius_m,
            Shape::Cylinder | Shape::Disk => self.thickness_m,
        }
    }
}

/// The other side of a contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Partner {
    /// particle row index (0-based) in the same frame
    Particle(usize),
    /// wall number w (written as j = −1 − w)
    Wall(usize),
}

impl Partner {
    /// From the file's `j` column: j ≥ 0 a particle row, j = −1 − w a wall.
    pub fn from_j(j: i64) -> Partner {
        if j >= 0 {
            Partner::Particle(j as usize)
        } else {
            Partner::Wall((-1 - j) as usize)
        }
    }

    /// The file's `j` value.
    pub fn to_j(self) -> i64 {
        match self {
            Partner::Particle(j) => j as i64,
            Partner::Wall(w) => -1 - w as i64,
        }
    }
}

/// One contact of a frame: particle `i` with particle or wall `j`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Contact {
    /// particle row index (0-based)
    pub i: usize,
    /// the other particle, or a wall
    pub j: Partner,
    /// contact point [m]
    pub point_m: [f64; 3],
    /// unit normal from i to j
    pub normal: [f64; 3],
    /// normal force magnitude ≥ 0 [N]; the normal force on i is −fn·n
    pub fn_n: f64,
    /// tangential force on i [N] (on j it is the opposite)
    pub ft_n: [f64; 3],
    /// branch vector from i's centre to j's centre [m]
    pub branch_m: [f64; 3],
    /// radius of i [m]
    pub ri_m: f64,
    /// radius of j [m] (0 for walls)
    pub rj_m: f64,
    /// thickness of i [m]
    pub li_m: f64,
    /// thickness of j [m]
    pub lj_m: f64,
}

impl Contact {
    /// Total force on particle i, F_i = −fn·n + f_t [N].
    pub fn force_on_i(&self) -> [f64; 3] {
        [
            -self.fn_n * self.normal[0] + self.ft_n[0],
            -self.fn_n * self.normal[1] + self.ft_n[1],
            -self.fn_n * self.normal[2] + self.ft_n[2],
        ]
    }
}

/// One output frame of the force network.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Frame {
    /// frame index (the NNNNN of the file names)
    pub index: u64,
    /// simulation time [s]
    pub time_s: f64,
    /// the particles, in file row order (contacts refer to these rows)
    pub particles: Vec<Particle>,
    /// the contacts
    pub contacts: Vec<Contact>,
}
