//! Reading a force-network folder (`docs/formats.md`, "Force network").
//!
//! Columns are found by name (any order; extra columns are ignored); blank lines and lines
//! starting with `#` are skipped. Every error names the file, the line and the column.

use super::types::{Contact, Frame, Particle, Partner, Shape};
use crate::error::{PhotoelasticError, Result};
use std::path::{Path, PathBuf};

/// Columns of `particles_NNNNN.csv`.
pub const PARTICLE_COLUMNS: [&str; 7] = ["id", "x", "y", "z", "radius", "thickness", "shape"];
/// Columns of `contacts_NNNNN.csv`.
pub const CONTACT_COLUMNS: [&str; 19] = [
    "i", "j", "px", "py", "pz", "nx", "ny", "nz", "fn", "ftx", "fty", "ftz", "bx", "by", "bz", "ri", "rj",
    "li", "lj",
];
/// Columns of `frames.csv`.
pub const FRAME_COLUMNS: [&str; 2] = ["frame", "time_s"];

/// A frame listed in `frames.csv`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FrameEntry {
    /// frame index
    pub index: u64,
    /// simulation time [s]
    pub time_s: f64,
}

/// An opened `network/` folder: the frame list; frames are loaded on demand.
#[derive(Debug, Clone)]
pub struct Network {
    /// the folder
    pub dir: PathBuf,
    /// the frames, in file order (strictly increasing index and time)
    pub frames: Vec<FrameEntry>,
}

/// Name of a frame's particle file.
pub fn particles_file(index: u64) -> String {
    format!("particles_{index:05}.csv")
}

/// Name of a frame's contact file.
pub fn contacts_file(index: u64) -> String {
    format!("contacts_{index:05}.csv")
}

fn err(
    path: &Path,
    line: Option<u64>,
    message: impl Into<String>,
    help: impl Into<String>,
) -> PhotoelasticError {
    PhotoelasticError::Network {
        path: path.to_path_buf(),
        line,
        message: message.into(),
        help: help.into(),
    }
}

/// A CSV table with named columns.
struct Table {
    path: PathBuf,
    cols: Vec<usize>,
    rows: Vec<(u64, csv::StringRecord)>,
}

impl Table {
    fn read(path: &Path, wanted: &[&str]) -> Result<Table> {
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .flexible(false)
            .from_path(path)
            .map_err(|e| {
                err(
                    path,
                    None,
                    format!("cannot open: {e}"),
                    "the force-network folder needs frames.csv and per frame particles_NNNNN.csv and contacts_NNNNN.csv",
                )
            })?;
        let headers = rdr
            .headers()
            .map_err(|e| {
                err(
                    path,
                    Some(1),
                    format!("cannot read the header: {e}"),
                    "the first line names the columns",
                )
            })?
            .clone();
        let mut cols = Vec::with_capacity(wanted.len());
        for w in wanted {
            match headers.iter().position(|h| h.eq_ignore_ascii_case(w)) {
                Some(c) => cols.push(c),
                None => {
                    return Err(err(
                        path,
                        Some(1),
                        format!(
                            "missing column `{w}` (header: {})",
                            headers.iter().collect::<Vec<_>>().join(",")
                        ),
                        format!("the columns are {}", wanted.join(",")),
                    ));
                }
            }
        }
        let mut rows = Vec::new();
        for rec in rdr.records() {
            let rec = rec.map_err(|e| {
                let line = e.position().map(|p| p.line());
                err(
                    path,
                    line,
                    format!("malformed CSV: {e}"),
                    "every row has as many fields as the header",
                )
            })?;
            let line = rec.position().map(|p| p.line()).unwrap_or(0);
            rows.push((line, rec));
        }
        Ok(Table {
            path: path.to_path_buf(),
            cols,
            rows,
        })
    }

    fn str<'a>(&self, row: &'a csv::StringRecord, k: usize) -> &'a str {
        row.get(self.cols[k]).unwrap_or("")
    }

    fn f64(&self, line: u64, row: &csv::StringRecord, k: usize, name: &str) -> Result<f64> {
        let s = self.str(row, k);
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(err(
                &self.path,
                Some(line),
                format!("column `{name}`: `{s}` is not a finite number"),
                "numbers are decimal SI values, e.g. 1.5e-3",
            )),
        }
    }

    fn i64(&self, line: u64, row: &csv::StringRecord, k: usize, name: &str) -> Result<i64> {
        let s = self.str(row, k);
        s.parse::<i64>().map_err(|_| {
            err(
                &self.path,
                Some(line),
                format!("column `{name}`: `{s}` is not an integer"),
                "indices and ids are integers",
            )
        })
    }
}

impl Network {
    /// Opens a `network/` folder and reads its `frames.csv`.
    pub fn open(dir: &Path) -> Result<Network> {
        if !dir.is_dir() {
            return Err(err(
                dir,
                None,
                "not a folder",
                "give the force-network folder (the one holding frames.csv)",
            ));
        }
        let path = dir.join("frames.csv");
        let t = Table::read(&path, &FRAME_COLUMNS)?;
        let mut frames: Vec<FrameEntry> = Vec::with_capacity(t.rows.len());
        for (line, row) in &t.rows {
            let index = t.i64(*line, row, 0, "frame")?;
            let time_s = t.f64(*line, row, 1, "time_s")?;
            if index < 0 {
                return Err(err(
                    &path,
                    Some(*line),
                    format!("frame index {index} < 0"),
                    "frame indices are ≥ 0",
                ));
            }
            if let Some(prev) = frames.last()
                && (index as u64 <= prev.index || time_s < prev.time_s)
            {
                return Err(err(
                    &path,
                    Some(*line),
                    format!(
                        "frame {index} at t = {time_s} s follows frame {} at t = {} s",
                        prev.index, prev.time_s
                    ),
                    "frames are listed in increasing order of index and time",
                ));
            }
            frames.push(FrameEntry {
                index: index as u64,
                time_s,
            });
        }
        if frames.is_empty() {
            return Err(err(
                &path,
                None,
                "lists no frames",
                "add one row `frame,time_s` per output frame",
            ));
        }
        Ok(Network {
            dir: dir.to_path_buf(),
            frames,
        })
    }

    /// Loads the `k`-th listed frame (0-based position in `frames.csv`).
    pub fn load(&self, k: usize) -> Result<Frame> {
        let e = self.frames.get(k).ok_or_else(|| {
            err(
                &self.dir.join("frames.csv"),
                None,
                format!("no frame at position {k} (the list has {})", self.frames.len()),
                "choose a listed frame",
            )
        })?;
        let particles = read_particles(&self.dir.join(particles_file(e.index)))?;
        let contacts = read_contacts(&self.dir.join(contacts_file(e.index)), &particles)?;
        Ok(Frame {
            index: e.index,
            time_s: e.time_s,
            particles,
            contacts,
        })
    }
}

/// Reads a `particles_NNNNN.csv`.
pub fn read_particles(path: &Path) -> Result<Vec<Particle>> {
    let t = Table::read(path, &PARTICLE_COLUMNS)?;
    let mut out = Vec::with_capacity(t.rows.len());
    for (line, row) in &t.rows {
        let line = *line;
        let id = t.i64(line, row, 0, "id")?;
        let x = t.f64(line, row, 1, "x")?;
        let y = t.f64(line, row, 2, "y")?;
        let z = t.f64(line, row, 3, "z")?;
        let radius_m = t.f64(line, row, 4, "radius")?;
        let thickness_m = t.f64(line, row, 5, "thickness")?;
        let s = t.str(row, 6);
        let shape = Shape::parse(s).ok_or_else(|| {
            err(
                path,
                Some(line),
                format!("column `shape`: unknown shape `{s}`"),
                "shape is sphere, cylinder or disk",
            )
        })?;
        if radius_m <= 0.0 {
            return Err(err(
                path,
                Some(line),
                format!("column `radius`: {radius_m} ≤ 0"),
                "radii are > 0 [m]",
            ));
        }
        match shape {
            Shape::Sphere if thickness_m != 0.0 => {
                return Err(err(
                    path,
                    Some(line),
                    format!("column `thickness`: a sphere has thickness {thickness_m}, expected 0"),
                    "write thickness 0 for spheres",
                ));
            }
            Shape::Cylinder | Shape::Disk if thickness_m <= 0.0 => {
                return Err(err(
                    path,
                    Some(line),
                    format!(
                        "column `thickness`: a {} has thickness {thickness_m} ≤ 0",
                        shape.name()
                    ),
                    "disks and cylinders have a thickness > 0 [m]",
                ));
            }
            _ => {}
        }
        out.push(Particle {
            id,
            position_m: [x, y, z],
            radius_m,
            thickness_m,
            shape,
        });
    }
    Ok(out)
}

/// How far a contact point may lie from a particle's surface, as a fraction of its radius
/// (DEM overlaps put it slightly inside).
pub const RIM_TOLERANCE: f64 = 0.1;

/// Reads a `contacts_NNNNN.csv` of a frame with `particles`. Contact points must lie on the
/// surface of i (and of j, for particle–particle contacts, or of j's periodic image at
/// x_i + b) within [`RIM_TOLERANCE`].
pub fn read_contacts(path: &Path, particles: &[Particle]) -> Result<Vec<Contact>> {
    let n_particles = particles.len();
    let t = Table::read(path, &CONTACT_COLUMNS)?;
    let mut out = Vec::with_capacity(t.rows.len());
    for (line, row) in &t.rows {
        let line = *line;
        let i = t.i64(line, row, 0, "i")?;
        let j = t.i64(line, row, 1, "j")?;
        if i < 0 || i as usize >= n_particles {
            return Err(err(
                path,
                Some(line),
                format!("column `i`: particle {i} does not exist (the frame has {n_particles})"),
                "i is a 0-based row of particles_NNNNN.csv",
            ));
        }
        if j >= 0 && (j as usize >= n_particles || j == i) {
            return Err(err(
                path,
                Some(line),
                format!(
                    "column `j`: particle {j} is not a valid partner of {i} (the frame has {n_particles})"
                ),
                "j is another 0-based particle row, or −1 − w for wall w",
            ));
        }
        let mut v = [0.0; 17];
        for (k, slot) in v.iter_mut().enumerate() {
            *slot = t.f64(line, row, k + 2, CONTACT_COLUMNS[k + 2])?;
        }
        let normal = [v[3], v[4], v[5]];
        let norm = (normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]).sqrt();
        if (norm - 1.0).abs() > 1e-3 {
            return Err(err(
                path,
                Some(line),
                format!("columns `nx,ny,nz`: |n| = {norm}, not a unit vector"),
                "the normal is the unit vector from i to j",
            ));
        }
        let fn_n = v[6];
        if fn_n < 0.0 {
            return Err(err(
                path,
                Some(line),
                format!("column `fn`: normal force {fn_n} N < 0"),
                "fn is the magnitude of the compressive normal force, ≥ 0",
            ));
        }
        let point = [v[0], v[1], v[2]];
        let branch = [v[10], v[11], v[12]];
        let dist = |c: [f64; 3]| {
            ((point[0] - c[0]).powi(2) + (point[1] - c[1]).powi(2) + (point[2] - c[2]).powi(2)).sqrt()
        };
        let mut on_rim = vec![i as usize];
        if j >= 0 {
            on_rim.push(j as usize);
        }
        // soft particles overlap: the point may sit inside the rim by up to the overlap
        let blen_all = (branch[0].powi(2) + branch[1].powi(2) + branch[2].powi(2)).sqrt();
        let r_i = particles[i as usize].radius_m;
        let overlap = if j >= 0 {
            (r_i + particles[j as usize].radius_m - blen_all).max(0.0)
        } else {
            (2.0 * (r_i - blen_all)).max(0.0)
        };
        for k in on_rim {
            let q = &particles[k];
            let off = |d: f64| (d - q.radius_m).abs() > RIM_TOLERANCE * q.radius_m + overlap;
            let d = dist(q.position_m);
            // across a periodic boundary j's centre seen from i is x_i + b (its image), with
            // |b| ≈ R_i + R_j
            let pi = &particles[i as usize];
            let reach = pi.radius_m + q.radius_m;
            let blen = (branch[0].powi(2) + branch[1].powi(2) + branch[2].powi(2)).sqrt();
            let image = (k != i as usize && (blen - reach).abs() <= RIM_TOLERANCE * reach).then(|| {
                let c = pi.position_m;
                dist([c[0] + branch[0], c[1] + branch[1], c[2] + branch[2]])
            });
            if off(d) && image.is_none_or(off) {
                return Err(err(
                    path,
                    Some(line),
                    format!(
                        "columns `px,py,pz`: the contact point is {d:e} m from the centre of particle {k} (radius {:e} m): not on its rim",
                        q.radius_m
                    ),
                    format!(
                        "contact points lie on the particles' surfaces (within {} % of the radius plus the overlap R_i + R_j − |b|; for j also on the rim of its periodic image at x_i + b, |b| ≈ R_i + R_j); i and j are 0-based rows of particles_NNNNN.csv, not particle ids",
                        RIM_TOLERANCE * 100.0
                    ),
                ));
            }
        }
        out.push(Contact {
            i: i as usize,
            j: Partner::from_j(j),
            point_m: [v[0], v[1], v[2]],
            normal: [normal[0] / norm, normal[1] / norm, normal[2] / norm],
            fn_n,
            ft_n: [v[7], v[8], v[9]],
            branch_m: [v[10], v[11], v[12]],
            ri_m: v[13],
            rj_m: v[14],
            li_m: v[15],
            lj_m: v[16],
        });
    }
    Ok(out)
}
