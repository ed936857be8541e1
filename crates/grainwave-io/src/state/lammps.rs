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
use super::{MAX_PARTICLE_ID, StateBox, StateTable, num};
use crate::{IoError, atomic};
use std::collections::HashMap;
use std::io::Write;
use std::path::Path;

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

const SECTIONS: [&str; 10] = [
    "Atoms",
    "Velocities",
    "Masses",
    "Atom Type Labels",
    "Pair Coeffs",
    "PairIJ Coeffs",
    "Bonds",
    "Angles",
    "Ellipsoids",
    "Bond Coeffs",
];

fn strip(line: &str) -> (&str, Option<&str>) {
    match line.split_once('#') {
        Some((a, b)) => (a.trim(), Some(b.trim())),
        None => (line.trim(), None),
    }
}

/// Parses the text of a data file (see [`read_data`]); errors name the line.
pub fn parse_data(text: &str, dim: usize) -> Result<StateTable, String> {
    if !(2..=3).contains(&dim) {
        return Err(format!("LAMMPS data files are 2-D or 3-D, not {dim}-D"));
    }
    let lines: Vec<&str> = text.lines().collect();
    let Some(title) = lines.first() else {
        return Err("the file is empty".into());
    };
    let mut t = StateTable::default();
    let mut file_dim = None;
    let mut periodic = None;
    if let Some(rest) = title.split("grainwave state").nth(1) {
        for kv in rest.split_whitespace() {
            match kv.split_once('=') {
                Some(("dimension", v)) => file_dim = v.parse::<usize>().ok(),
                Some(("periodic", v)) => periodic = Some(v.split(',').map(|x| x == "1").collect::<Vec<_>>()),
                Some(("time_s", v)) => t.time_s = v.parse().ok(),
                _ => {}
            }
        }
    }
    if let Some(fd) = file_dim
        && fd != dim
    {
        return Err(format!(
            "line 1: the file is a {fd}-D grainwave state, but the scenario is {dim}-D"
        ));
    }
    let (mut n_atoms, mut n_types) = (None::<usize>, 1usize);
    let mut bounds = [[f64::NAN; 2]; 3];
    let mut names: Vec<String> = Vec::new();
    let mut k = 1;
    let count = |s: &str, ln: usize| -> Result<usize, String> {
        s.parse::<usize>()
            .map_err(|_| format!("line {ln}: `{s}` is not a count"))
    };
    // header
    while k < lines.len() {
        let (body, comment) = strip(lines[k]);
        if SECTIONS.contains(&body) || body.chars().next().is_some_and(|c| c.is_ascii_uppercase()) {
            break;
        }
        let ln = k + 1;
        k += 1;
        if body.is_empty() {
            continue;
        }
        let tok: Vec<&str> = body.split_whitespace().collect();
        match tok.as_slice() {
            [v, "atoms"] => n_atoms = Some(count(v, ln)?),
            [v, "atom", "types"] => {
                n_types = count(v, ln)?;
                if let Some(c) = comment
                    && let Some(list) = c.strip_prefix("grainwave species:")
                {
                    names = list.split_whitespace().map(|s| s.to_string()).collect();
                }
            }
            [a, b, lo, hi] if lo.ends_with("lo") && hi.ends_with("hi") => {
                let axis = match *lo {
                    "xlo" => 0,
                    "ylo" => 1,
                    "zlo" => 2,
                    _ => return Err(format!("line {ln}: unknown bounds `{lo} {hi}`")),
                };
                let p = |s: &str| -> Result<f64, String> {
                    let v: f64 = s
                        .parse()
                        .map_err(|_| format!("line {ln}: `{s}` is not a number"))?;
                    if v.is_finite() {
                        Ok(v)
                    } else {
                        Err(format!("line {ln}: box bound {v} is not finite"))
                    }
                };
                bounds[axis] = [p(a)?, p(b)?];
            }
            [_, _, _, "xy", "xz", "yz"] => {
                return Err(format!(
                    "line {ln}: a triclinic box; grainwave reads orthogonal boxes only"
                ));
            }
            [v, what @ ..] if !what.is_empty() => {
                let c = count(v, ln)?;
                let kw = what.join(" ");
                if c > 0
                    && [
                        "bonds",
                        "angles",
                        "dihedrals",
                        "impropers",
                        "ellipsoids",
                        "lines",
                        "triangles",
                        "bodies",
                    ]
                    .contains(&kw.as_str())
                {
                    return Err(format!(
                        "line {ln}: {c} {kw}: atom_style sphere has none; grainwave reads plain sphere packings"
                    ));
                }
            }
            _ => {
                return Err(format!(
                    "line {ln}: `{body}` is not a header line of a LAMMPS data file"
                ));
            }
        }
    }
    let n = n_atoms.ok_or("the header has no `N atoms` line")?;
    for c in 0..dim {
        if !bounds[c][0].is_finite() {
            return Err(format!(
                "the header has no `{0}lo {0}hi` line",
                ["x", "y", "z"][c]
            ));
        }
    }
    let mut index: HashMap<u64, usize> = HashMap::with_capacity(n);
    t.pos = vec![Vec::with_capacity(n); dim];
    t.vel = vec![vec![0.0; n]; dim];
    t.omega = vec![vec![0.0; n]; 3];
    let mut types = Vec::with_capacity(n);
    let mut have_vel = false;
    // sections
    while k < lines.len() {
        let (body, comment) = strip(lines[k]);
        let ln = k + 1;
        k += 1;
        if body.is_empty() {
            continue;
        }
        let rows = match body {
            "Atoms" => n,
            "Velocities" => n,
            "Masses" | "Atom Type Labels" | "Pair Coeffs" => n_types,
            "PairIJ Coeffs" => n_types * (n_types + 1) / 2,
            other => {
                return Err(format!(
                    "line {ln}: section `{other}` is not read (grainwave reads Atoms, Velocities, Masses, Atom Type Labels, Pair Coeffs)"
                ));
            }
        };
        if body == "Atoms"
            && let Some(style) = comment
            && !style.is_empty()
            && style != "sphere"
        {
            return Err(format!(
                "line {ln}: the Atoms section has style `{style}`; grainwave reads atom_style sphere \
                 (atom-ID type diameter density x y z)"
            ));
        }
        let mut got = 0;
        while got < rows {
            if k >= lines.len() {
                return Err(format!("the {body} section ends after {got} of {rows} lines"));
            }
            let (row, rc) = strip(lines[k]);
            let rl = k + 1;
            k += 1;
            if row.is_empty() {
                continue;
            }
            got += 1;
            let tok: Vec<&str> = row.split_whitespace().collect();
            let f = |q: usize, what: &str| -> Result<f64, String> {
                let v: f64 = tok[q]
                    .parse()
                    .map_err(|_| format!("line {rl}: {what} `{}` is not a number", tok[q]))?;
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(format!("line {rl}: {what} is {v}, not a finite number"))
                }
            };
            let id = |q: usize| -> Result<u64, String> {
                tok[q]
                    .parse::<u64>()
                    .ok()
                    .filter(|&v| (1..=MAX_PARTICLE_ID + 1).contains(&v))
                    .ok_or_else(|| {
                        format!(
                            "line {rl}: atom-ID `{}` is not a whole number from 1 to {}",
                            tok[q],
                            MAX_PARTICLE_ID + 1
                        )
                    })
            };
            match body {
                "Atoms" => {
                    if tok.len() != 7 && tok.len() != 10 {
                        return Err(format!(
                            "line {rl}: {} values; atom_style sphere lines are `atom-ID type diameter density x y z` \
                             (optionally 3 image flags)",
                            tok.len()
                        ));
                    }
                    let a = id(0)?;
                    let ty: u32 = tok[1]
                        .parse()
                        .ok()
                        .filter(|&v| v >= 1 && v as usize <= n_types)
                        .ok_or_else(|| {
                            format!("line {rl}: atom type `{}` is not in 1..={n_types}", tok[1])
                        })?;
                    let diameter = f(2, "diameter")?;
                    if diameter <= 0.0 {
                        return Err(format!(
                            "line {rl}: diameter {diameter}; grainwave needs finite-size spheres (> 0)"
                        ));
                    }
                    let density = f(3, "density")?;
                    if density <= 0.0 {
                        return Err(format!("line {rl}: density {density}; it must be > 0"));
                    }
                    let r = 0.5 * diameter;
                    let i = t.radius.len();
                    if index.insert(a, i).is_some() {
                        return Err(format!("line {rl}: atom-ID {a} appears twice"));
                    }
                    for c in 0..3 {
                        let v = f(4 + c, ["x", "y", "z"][c])?;
                        if c < dim {
                            t.pos[c].push(v);
                        } else if v != 0.0 {
                            return Err(format!(
                                "line {rl}: z = {v}, but the scenario is 2-D (2-D files have z = 0)"
                            ));
                        }
                    }
                    t.radius.push(r);
                    t.mass.push(density * sphere_volume(r));
                    t.id.push(a - 1);
                    t.fixed
                        .push(rc.is_some_and(|c| c.split_whitespace().any(|w| w == "fixed")));
                    types.push(ty);
                }
                "Velocities" => {
                    if tok.len() != 4 && tok.len() != 7 {
                        return Err(format!(
                            "line {rl}: {} values; Velocities lines are `atom-ID vx vy vz` (sphere: also ωx ωy ωz)",
                            tok.len()
                        ));
                    }
                    let a = id(0)?;
                    let &i = index.get(&a).ok_or_else(|| {
                        format!("line {rl}: atom-ID {a} has a velocity but no line in Atoms")
                    })?;
                    for c in 0..3 {
                        let v = f(1 + c, ["vx", "vy", "vz"][c])?;
                        if c < dim {
                            t.vel[c][i] = v;
                        } else if v != 0.0 {
                            return Err(format!("line {rl}: vz = {v}, but the scenario is 2-D"));
                        }
                    }
                    if tok.len() == 7 {
                        for c in 0..3 {
                            t.omega[c][i] = f(4 + c, ["ωx", "ωy", "ωz"][c])?;
                        }
                    }
                    have_vel = true;
                }
                "Atom Type Labels" if tok.len() >= 2 => {
                    let ty: usize = tok[0]
                        .parse()
                        .map_err(|_| format!("line {rl}: `{}` is not a type", tok[0]))?;
                    if names.len() < n_types {
                        names.resize(n_types, String::new());
                    }
                    if (1..=n_types).contains(&ty) {
                        names[ty - 1] = tok[1].to_string();
                    }
                }
                _ => {}
            }
        }
        if body == "Atoms" && t.radius.len() != n {
            return Err(format!(
                "the Atoms section has {} atoms, the header says {n}",
                t.radius.len()
            ));
        }
    }
    if t.radius.len() != n {
        return Err(format!("no Atoms section with the header's {n} atoms"));
    }
    let _ = have_vel;
    if names.len() == n_types && names.iter().all(|s| !s.is_empty()) {
        t.species = types.iter().map(|&k| names[k as usize - 1].clone()).collect();
        t.species_names = names;
    } else {
        t.types = types;
    }
    t.simbox = Some(StateBox {
        lo: (0..dim).map(|c| bounds[c][0]).collect(),
        hi: (0..dim).map(|c| bounds[c][1]).collect(),
        periodic,
    });
    t.validate()?;
    Ok(t)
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
