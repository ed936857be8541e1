//! Particle state files: CSV, NumPy `.npz` and the LAMMPS data format, chosen by extension.
//!
//! - [`csv`]: `x, y, z, r, vx, vy, vz, wx, wy, wz, species, fixed, id, mass` columns with a
//!   `# grainwave state:` comment carrying the box (the layout `[particles] file` reads).
//! - [`npz`]: one array per quantity (`position`, `velocity`, `radius`, …), for NumPy.
//! - [`lammps`]: LAMMPS data files, atom_style sphere, read and write, so a packing moves
//!   between the two codes both ways.
//!
//! [`read`] and [`write`] pick the format from the extension: `.csv`, `.npz`, `.data`
//! (also `.lmp`, `.lammps`). Every reader checks that values are finite and radii positive
//! and names the file, the line (or array) and the column of a bad value.
pub mod csv;
pub mod lammps;
pub mod npz;
pub mod stress_strain;

use crate::IoError;
use std::path::Path;

/// The largest particle id a state file may hold: `i64::MAX` (LAMMPS's `tagint` with
/// `-DLAMMPS_BIGBIG`), the same as the engine's `grainwave_dem::particles::MAX_PARTICLE_ID`
/// (a grainwave-sim test checks that the two agree).
pub const MAX_PARTICLE_ID: u64 = i64::MAX as u64;

/// The box of a state, when the file records it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StateBox {
    /// lower corner [m], one value per axis
    pub lo: Vec<f64>,
    /// upper corner [m]
    pub hi: Vec<f64>,
    /// periodic flags per axis, when known (LAMMPS data files do not record them unless
    /// grainwave wrote them)
    pub periodic: Option<Vec<bool>>,
}

/// The particles of a state file, column by column (missing optional columns are empty).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StateTable {
    /// positions [m], one array per axis present (x, y, z)
    pub pos: Vec<Vec<f64>>,
    /// velocities [m/s], one array per axis present (zero when the file has none)
    pub vel: Vec<Vec<f64>>,
    /// radii [m]
    pub radius: Vec<f64>,
    /// species names, when the file has them
    pub species: Vec<String>,
    /// fixed flags, when the file has a `fixed` column
    pub fixed: Vec<bool>,
    /// angular velocities [rad/s], three arrays (wx, wy, wz) when present
    pub omega: Vec<Vec<f64>>,
    /// numeric type per particle, 1-based (LAMMPS atom types without labels)
    pub types: Vec<u32>,
    /// particle ids, when the file has them: unique, 0..=[`MAX_PARTICLE_ID`] (a LAMMPS
    /// atom-ID minus 1); without them particle i of the file has id i
    pub id: Vec<u64>,
    /// masses [kg], when the file gives them
    pub mass: Vec<f64>,
    /// the ordered species table (type k is `species_names[k − 1]`), when known
    pub species_names: Vec<String>,
    /// the box, when the file records it
    pub simbox: Option<StateBox>,
    /// simulated time of the state [s], when recorded
    pub time_s: Option<f64>,
}

impl StateTable {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.radius.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.radius.is_empty()
    }

    /// Spatial dimension (number of position arrays).
    pub fn dimension(&self) -> usize {
        self.pos.len()
    }

    /// The species index of particle `i` in `names`: by name when the file has names, else
    /// by type number (type k → index k − 1); `None` when the file says nothing.
    pub fn species_index(&self, i: usize, names: &[&str]) -> Result<Option<usize>, String> {
        if let Some(n) = self.species.get(i) {
            return names.iter().position(|s| s == n).map(Some).ok_or_else(|| {
                format!(
                    "particle {i}: no species named \"{n}\"; the species are {}",
                    names
                        .iter()
                        .map(|s| format!("\"{s}\""))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            });
        }
        if let Some(&t) = self.types.get(i) {
            let k = t as usize;
            if k == 0 || k > names.len() {
                return Err(format!(
                    "particle {i}: atom type {t}, but the scenario has {} species (type k is the k-th [[species]])",
                    names.len()
                ));
            }
            return Ok(Some(k - 1));
        }
        Ok(None)
    }

    /// Checks lengths, finiteness and radii; the message names the quantity and particle.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.len();
        let d = self.dimension();
        if !(1..=3).contains(&d) {
            return Err(format!("{d} position components; 1 to 3 are valid"));
        }
        let axes = ["x", "y", "z"];
        let check = |what: &str, v: &[f64]| -> Result<(), String> {
            if v.len() != n {
                return Err(format!("`{what}` has {} values for {n} particles", v.len()));
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(format!(
                    "`{what}` of particle {i} is {}, not a finite number",
                    v[i]
                ));
            }
            Ok(())
        };
        for (a, p) in axes.iter().zip(&self.pos) {
            check(a, p)?;
        }
        if !self.vel.is_empty() {
            if self.vel.len() != d {
                return Err(format!(
                    "{} velocity components for {d} positions",
                    self.vel.len()
                ));
            }
            for (a, v) in axes.iter().zip(&self.vel) {
                check(&format!("v{a}"), v)?;
            }
        }
        check("r", &self.radius)?;
        if let Some(i) = self.radius.iter().position(|&r| r <= 0.0) {
            return Err(format!(
                "particle {i} has radius {} m; radii must be > 0",
                self.radius[i]
            ));
        }
        if !self.omega.is_empty() {
            if self.omega.len() != 3 {
                return Err("angular velocities need three components (wx, wy, wz)".into());
            }
            for (c, w) in ["wx", "wy", "wz"].iter().zip(&self.omega) {
                check(c, w)?;
            }
        }
        if !self.mass.is_empty() {
            check("mass", &self.mass)?;
            if let Some(i) = self.mass.iter().position(|&m| m <= 0.0) {
                return Err(format!(
                    "particle {i} has mass {} kg; masses must be > 0",
                    self.mass[i]
                ));
            }
        }
        for (what, len) in [
            ("species", self.species.len()),
            ("fixed", self.fixed.len()),
            ("type", self.types.len()),
            ("id", self.id.len()),
        ] {
            if len != 0 && len != n {
                return Err(format!("`{what}` has {len} values for {n} particles"));
            }
        }
        if let Some(i) = self.id.iter().position(|&k| k > MAX_PARTICLE_ID) {
            return Err(format!(
                "particle {i} has id {}; ids are whole numbers from 0 to {MAX_PARTICLE_ID}",
                self.id[i]
            ));
        }
        if let Some((a, b)) = first_duplicate(&self.id) {
            return Err(format!(
                "particles {a} and {b} (counting from 0) have the same id {}; ids must be unique",
                self.id[a]
            ));
        }
        if let Some(b) = &self.simbox {
            if b.lo.len() != d || b.hi.len() != d {
                return Err(format!(
                    "the box has {}/{} bounds for {d} axes",
                    b.lo.len(),
                    b.hi.len()
                ));
            }
            if let Some(p) = &b.periodic
                && p.len() != d
            {
                return Err(format!("the box has {} periodic flags for {d} axes", p.len()));
            }
        }
        Ok(())
    }

    /// The species names in type order: `species_names` when given, else the distinct
    /// names in order of first appearance.
    pub fn species_table(&self) -> Vec<String> {
        if !self.species_names.is_empty() {
            return self.species_names.clone();
        }
        let mut out: Vec<String> = Vec::new();
        for s in &self.species {
            if !out.contains(s) {
                out.push(s.clone());
            }
        }
        out
    }
}

/// The first two positions (ascending) holding the same value, if any.
pub(crate) fn first_duplicate(v: &[u64]) -> Option<(usize, usize)> {
    let mut seen = std::collections::HashMap::with_capacity(v.len());
    for (i, &k) in v.iter().enumerate() {
        if let Some(first) = seen.insert(k, i) {
            return Some((first, i));
        }
    }
    None
}

/// A state file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// CSV (`.csv`)
    Csv,
    /// NumPy archive (`.npz`)
    Npz,
    /// LAMMPS data file, atom_style sphere (`.data`, `.lmp`, `.lammps`)
    Lammps,
}

impl Format {
    /// The format of a path, from its extension.
    pub fn of(path: &Path) -> Result<Format, IoError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "csv" => Ok(Format::Csv),
            "npz" => Ok(Format::Npz),
            "data" | "lmp" | "lammps" => Ok(Format::Lammps),
            other => Err(IoError::format(
                path,
                format!(
                    "unknown state file format `.{other}`: use .csv, .npz or .data (LAMMPS, atom_style sphere)"
                ),
            )),
        }
    }

    /// A short name (`csv`, `npz`, `lammps`).
    pub fn name(&self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Npz => "npz",
            Format::Lammps => "lammps",
        }
    }
}

/// Reads a state with `dim` position components, in the format of its extension.
pub fn read(path: &Path, dim: usize) -> Result<StateTable, IoError> {
    match Format::of(path)? {
        Format::Csv => csv::read_csv(path, dim),
        Format::Npz => npz::read_npz(path, dim),
        Format::Lammps => lammps::read_data(path, dim),
    }
}

/// Writes a state atomically, in the format of the extension.
pub fn write(path: &Path, t: &StateTable) -> Result<(), IoError> {
    t.validate().map_err(|m| IoError::format(path, m))?;
    match Format::of(path)? {
        Format::Csv => csv::write_csv(path, t),
        Format::Npz => npz::write_npz(path, t),
        Format::Lammps => lammps::write_data(path, t),
    }
}

/// A number written so that it reads back bit for bit: [`crate::csv::format_f64`], the one
/// CSV number formatter.
pub(crate) fn num(v: f64) -> String {
    crate::csv::format_f64(v)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A small 2-D or 3-D state with every optional column.
    pub fn sample(dim: usize) -> StateTable {
        let n = 5;
        let f = |k: usize, c: usize| {
            1e-3 * (k as f64 + 0.1 * c as f64 + 0.123456789012345)
                * if c.is_multiple_of(2) { 1.0 } else { 1.7 }
        };
        StateTable {
            pos: (0..dim)
                .map(|c| (0..n).map(|k| f(k, c) + 0.01).collect())
                .collect(),
            vel: (0..dim)
                .map(|c| (0..n).map(|k| -f(k, c + 3) * 1e-2).collect())
                .collect(),
            radius: (0..n).map(|k| 1e-3 * (1.0 + 0.01 * k as f64)).collect(),
            species: (0..n)
                .map(|k| if k % 2 == 0 { "small" } else { "large" }.to_string())
                .collect(),
            fixed: (0..n).map(|k| k == 3).collect(),
            omega: (0..3)
                .map(|c| {
                    (0..n)
                        .map(|k| {
                            if dim == 2 && c < 2 {
                                0.0
                            } else {
                                0.5 * k as f64 - c as f64
                            }
                        })
                        .collect()
                })
                .collect(),
            types: Vec::new(),
            id: (0..n as u64).map(|k| 10 + k).collect(),
            mass: (0..n).map(|k| 1e-5 * (1.0 + 0.1 * k as f64)).collect(),
            species_names: vec!["small".into(), "large".into()],
            simbox: Some(StateBox {
                lo: vec![0.0; dim],
                hi: vec![0.02; dim],
                periodic: Some((0..dim).map(|c| c == 0).collect()),
            }),
            time_s: Some(1.25e-3),
        }
    }

    #[test]
    fn formats_by_extension() {
        assert_eq!(Format::of(Path::new("a/s.CSV")).unwrap(), Format::Csv);
        assert_eq!(Format::of(Path::new("s.npz")).unwrap(), Format::Npz);
        assert_eq!(Format::of(Path::new("s.data")).unwrap(), Format::Lammps);
        let e = Format::of(Path::new("s.xyz")).unwrap_err().to_string();
        assert!(e.contains(".xyz") && e.contains(".data"), "{e}");
    }

    #[test]
    fn every_format_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        for dim in [2, 3] {
            let t = sample(dim);
            for ext in ["csv", "npz", "data"] {
                let p = dir.path().join(format!("s{dim}.{ext}"));
                write(&p, &t).unwrap();
                let back = read(&p, dim).unwrap();
                assert_eq!(back.pos, t.pos, "{ext} {dim}-D");
                assert_eq!(back.vel, t.vel, "{ext}");
                assert_eq!(back.radius, t.radius, "{ext}");
                assert_eq!(back.omega, t.omega, "{ext}");
                assert_eq!(back.id, t.id, "{ext}");
                assert_eq!(
                    back.simbox.as_ref().unwrap().lo,
                    t.simbox.as_ref().unwrap().lo,
                    "{ext}"
                );
                assert_eq!(
                    back.simbox.as_ref().unwrap().hi,
                    t.simbox.as_ref().unwrap().hi,
                    "{ext}"
                );
                assert_eq!(back.simbox, t.simbox, "{ext}");
                assert_eq!(back.species, t.species, "{ext}");
                assert_eq!(back.fixed, t.fixed, "{ext}");
                for (a, b) in back.mass.iter().zip(&t.mass) {
                    assert!((a / b - 1.0).abs() < 1e-15, "{ext}: {a} {b}");
                }
                assert_eq!(back.mass.len(), t.mass.len());
                assert_eq!(back.time_s, t.time_s, "{ext}");
            }
        }
    }
}
