//! LAMMPS data files, atom_style sphere: read and write, so a packing moves between
//! grainwave and LAMMPS both ways (`read_data`/`write_data`, SI units).
//!
//! Layout (as LAMMPS writes it; `#` starts a comment):
//!
//! ```text
//! LAMMPS data file: grainwave state dimension=3 periodic=1,1,1 time_s=0
//!
//! 108000 atoms
//! 2 atom types # grainwave species: small large
//!
//! 0 0.127 xlo xhi
//! 0 0.127 ylo yhi
//! 0 0.127 zlo zhi
//!
//! Atoms # sphere
//!
//! 1 1 0.003 2500 0.0012 0.0021 0.0001
//! ...
//!
//! Velocities
//!
//! 1 0.0067 -0.0205 -0.0122 0 0 0
//! ```
//!
//! - Atoms: `atom-ID type diameter density x y z` (optionally three image flags, ignored).
//!   LAMMPS computes the mass as density × 4/3πR³ (also in 2-D), so grainwave writes
//!   density = m/(4/3πR³) and reads m back the same way. A trailing `# fixed` marks a
//!   particle grainwave holds fixed.
//! - Velocities: `atom-ID vx vy vz ωx ωy ωz`.
//! - Atom ids: LAMMPS atom-ID = grainwave particle id + 1 (LAMMPS ids start at 1, grainwave's
//!   at 0), both ways, so ids 30, 10, 20 read as particles 29, 9, 19 and are written back as
//!   30, 10, 20; an atom-ID given twice is an error naming the line.
//! - Types: type k is the k-th species; grainwave writes the names in a comment on the
//!   `atom types` line and reads them from there or from an `Atom Type Labels` section.
//!   Without names, type k maps to the scenario's k-th `[[species]]`.
//! - Periodic flags are not part of the format (they are the input deck's `boundary`);
//!   grainwave records them on the title line, which LAMMPS ignores.
//! - 2-D: z = 0 for every atom and the z bounds enclose it (±R_max).
//!
//! `Masses` and `Pair Coeffs` sections are skipped; bonds, triclinic boxes and other atom
//! styles are refused with a message naming the line.
use super::{StateTable, num};
use crate::{IoError, atomic};
use std::io::Write;
use std::path::Path;

mod read;
pub use read::parse_data;

fn sphere_volume(r: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * r * r * r
}

/// Writes a state as a LAMMPS data file (atomically). Needs masses.
pub fn write_data(path: &Path, t: &StateTable) -> Result<(), IoError> {
    let n = t.len();
    let d = t.dimension();
    if !(2..=3).contains(&d) {
        return Err(IoError::format(
            path,
            format!("LAMMPS data files are 2-D or 3-D, not {d}-D"),
        ));
    }
    if t.mass.len() != n {
        return Err(IoError::format(
            path,
            "the LAMMPS format needs each particle's mass (for its density column)",
        ));
    }
    let names = t.species_table();
    if let Some(s) = names
        .iter()
        .find(|s| s.chars().any(|c| c.is_whitespace() || c == '#'))
    {
        return Err(IoError::format(
            path,
            format!("species name `{s}` contains a space or `#`: LAMMPS type names cannot"),
        ));
    }
    let types: Vec<usize> = (0..n)
        .map(|i| {
            if let Some(s) = t.species.get(i) {
                names.iter().position(|x| x == s).unwrap_or(0) + 1
            } else {
                t.types.get(i).map(|&k| k as usize).unwrap_or(1)
            }
        })
        .collect();
    let n_types = types.iter().copied().max().unwrap_or(1).max(names.len()).max(1);
    let r_max = t.radius.iter().copied().fold(0.0, f64::max);
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    let periodic = t.simbox.as_ref().and_then(|b| b.periodic.clone());
    for c in 0..d {
        let (mut a, mut b) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..n {
            a = a.min(t.pos[c][i] - t.radius[i]);
            b = b.max(t.pos[c][i] + t.radius[i]);
        }
        let (bl, bh) = t
            .simbox
            .as_ref()
            .map(|s| (s.lo[c], s.hi[c]))
            .unwrap_or((f64::NAN, f64::NAN));
        lo[c] = if bl.is_finite() { bl } else { a };
        hi[c] = if bh.is_finite() { bh } else { b };
    }
    if d == 2 {
        lo[2] = -r_max;
        hi[2] = r_max;
    }
    let is_periodic = |c: usize| {
        periodic
            .as_ref()
            .is_some_and(|p| p.get(c).copied().unwrap_or(false))
    };
    let mut title = format!("LAMMPS data file: grainwave state dimension={d}");
    if let Some(p) = &periodic {
        let f: Vec<&str> = p.iter().map(|&x| if x { "1" } else { "0" }).collect();
        title.push_str(&format!(" periodic={}", f.join(",")));
    }
    if let Some(ts) = t.time_s {
        title.push_str(&format!(" time_s={}", num(ts)));
    }
    title.push_str(" (atom_style sphere, SI units)");
    atomic::write_with(path, |w| {
        writeln!(w, "{title}\n")?;
        writeln!(w, "{n} atoms")?;
        if names.is_empty() {
            writeln!(w, "{n_types} atom types\n")?;
        } else {
            writeln!(
                w,
                "{n_types} atom types # grainwave species: {}\n",
                names.join(" ")
            )?;
        }
        for (c, a) in ["x", "y", "z"].iter().enumerate() {
            writeln!(w, "{} {} {a}lo {a}hi", num(lo[c]), num(hi[c]))?;
        }
        writeln!(w, "\nAtoms # sphere\n")?;
        for (i, ty) in types.iter().enumerate() {
            let id = t.id.get(i).map(|&k| k + 1).unwrap_or(i as u64 + 1);
            let r = t.radius[i];
            let x: Vec<String> = (0..3)
                .map(|c| {
                    if c >= d {
                        return "0".to_string();
                    }
                    let mut v = t.pos[c][i];
                    if is_periodic(c) {
                        let l = hi[c] - lo[c];
                        v -= l * ((v - lo[c]) / l).floor();
                        if v >= hi[c] {
                            v -= l;
                        }
                    }
                    num(v)
                })
                .collect();
            let fixed = if t.fixed.get(i).copied().unwrap_or(false) {
                " # fixed"
            } else {
                ""
            };
            writeln!(
                w,
                "{id} {} {} {} {}{fixed}",
                ty,
                num(2.0 * r),
                num(t.mass[i] / sphere_volume(r)),
                x.join(" ")
            )?;
        }
        writeln!(w, "\nVelocities\n")?;
        for i in 0..n {
            let id = t.id.get(i).map(|&k| k + 1).unwrap_or(i as u64 + 1);
            let v: Vec<String> = (0..3)
                .map(|c| {
                    num(if c < d {
                        t.vel.get(c).map(|v| v[i]).unwrap_or(0.0)
                    } else {
                        0.0
                    })
                })
                .collect();
            let wv: Vec<String> = (0..3)
                .map(|c| num(t.omega.get(c).map(|w| w[i]).unwrap_or(0.0)))
                .collect();
            writeln!(w, "{id} {} {}", v.join(" "), wv.join(" "))?;
        }
        Ok(())
    })
}

/// Reads a LAMMPS data file (atom_style sphere) as a state with `dim` position components.
pub fn read_data(path: &Path, dim: usize) -> Result<StateTable, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::read(path, e))?;
    parse_data(&text, dim).map_err(|m| IoError::format(path, m))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_files_name_their_line() {
        let good = "title\n\n2 atoms\n1 atom types\n\n0 1 xlo xhi\n0 1 ylo yhi\n-1 1 zlo zhi\n\nAtoms # sphere\n\n1 1 0.1 1000 0.5 0.5 0\n2 1 0.1 1000 0.7 0.5 0\n";
        let t = parse_data(good, 2).unwrap();
        assert_eq!(t.len(), 2);
        assert_eq!(t.types, vec![1, 1]);
        assert_eq!(t.radius, vec![0.05, 0.05]);
        let e = parse_data(&good.replace("0.7 0.5 0\n", "0.7 nan 0\n"), 2).unwrap_err();
        assert!(e.contains("line 13") && e.contains("y"), "{e}");
        let e = parse_data(&good.replace("0.7 0.5 0\n", "0.7 0.5\n"), 2).unwrap_err();
        assert!(e.contains("line 13") && e.contains("6 values"), "{e}");
        let e = parse_data(&good.replace("0.7 0.5 0\n", "0.7 0.5 0.1\n"), 2).unwrap_err();
        assert!(e.contains("2-D"), "{e}");
        let e = parse_data(&good.replace("# sphere", "# atomic"), 2).unwrap_err();
        assert!(e.contains("atomic"), "{e}");
        let e = parse_data(&good.replace("2 atoms", "3 atoms"), 2).unwrap_err();
        assert!(e.contains("3"), "{e}");
        let e = parse_data(&good.replace("2 1 0.1", "2 2 0.1"), 2).unwrap_err();
        assert!(e.contains("atom type"), "{e}");
        let e = parse_data(&good.replace("0 1 ylo yhi\n", ""), 2).unwrap_err();
        assert!(e.contains("ylo"), "{e}");
        let e = parse_data(&good.replace("1 atom types\n", "1 atom types\n4 bonds\n"), 2).unwrap_err();
        assert!(e.contains("bonds"), "{e}");
    }

    #[test]
    fn reads_the_benchmark_packing() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/bench/packing");
        let (Ok(data), Ok(csv)) = (
            std::fs::read_to_string(dir.join("packing.data")),
            std::fs::read_to_string(dir.join("packing.csv")),
        ) else {
            return;
        };
        let a = parse_data(&data, 3).unwrap();
        let b = super::super::csv::parse_csv(&csv, 3).unwrap();
        assert_eq!(a.len(), 108_000);
        assert_eq!(b.len(), 108_000);
        let rel = |x: f64, y: f64| (x - y).abs() <= 1e-11 * y.abs().max(1e-3);
        for i in (0..a.len()).step_by(97) {
            for c in 0..3 {
                assert!(rel(a.pos[c][i], b.pos[c][i]), "x {i}");
                assert!(rel(a.vel[c][i], b.vel[c][i]), "v {i}");
            }
            assert!(rel(a.radius[i], b.radius[i]), "r {i}");
            let rho = a.mass[i] / sphere_volume(a.radius[i]);
            assert!((rho / 2500.0 - 1.0).abs() < 1e-12);
        }
        let bx = a.simbox.unwrap();
        assert_eq!(bx.hi, vec![0.127253764769; 3]);
        assert_eq!(a.id[0], 0);
    }
}
