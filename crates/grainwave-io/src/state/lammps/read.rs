//! Reading LAMMPS data files: the title line, the header, then the sections row by row
//! (see [`super`] for the layout); every error names its line.
use super::sphere_volume;
use crate::state::{MAX_PARTICLE_ID, StateBox, StateTable};
use std::collections::HashMap;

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

/// Parses the text of a data file (see [`read_data`](super::read_data)); errors name the line.
pub fn parse_data(text: &str, dim: usize) -> Result<StateTable, String> {
    if !(2..=3).contains(&dim) {
        return Err(format!("LAMMPS data files are 2-D or 3-D, not {dim}-D"));
    }
    let lines: Vec<&str> = text.lines().collect();
    let Some(title) = lines.first() else {
        return Err("the file is empty".into());
    };
    let mut t = StateTable::default();
    let periodic = parse_title(title, dim, &mut t)?;
    let mut k = 1;
    let h = parse_header(&lines, &mut k)?;
    let n = h.n_atoms.ok_or("the header has no `N atoms` line")?;
    for c in 0..dim {
        if !h.bounds[c][0].is_finite() {
            return Err(format!(
                "the header has no `{0}lo {0}hi` line",
                ["x", "y", "z"][c]
            ));
        }
    }
    t.pos = vec![Vec::with_capacity(n); dim];
    t.vel = vec![vec![0.0; n]; dim];
    t.omega = vec![vec![0.0; n]; 3];
    let mut s = Sections {
        dim,
        n,
        n_types: h.n_types,
        t,
        index: HashMap::with_capacity(n),
        types: Vec::with_capacity(n),
        names: h.names,
    };
    while k < lines.len() {
        s.section(&lines, &mut k)?;
    }
    let Sections {
        mut t, types, names, ..
    } = s;
    if t.radius.len() != n {
        return Err(format!("no Atoms section with the header's {n} atoms"));
    }
    if names.len() == h.n_types && names.iter().all(|s| !s.is_empty()) {
        t.species = types.iter().map(|&k| names[k as usize - 1].clone()).collect();
        t.species_names = names;
    } else {
        t.types = types;
    }
    t.simbox = Some(StateBox {
        lo: (0..dim).map(|c| h.bounds[c][0]).collect(),
        hi: (0..dim).map(|c| h.bounds[c][1]).collect(),
        periodic,
    });
    t.validate()?;
    Ok(t)
}

/// Reads grainwave's `key=value`s from the title line (the time goes into `t`) and
/// returns the periodic flags; a `dimension` other than `dim` is an error.
fn parse_title(title: &str, dim: usize, t: &mut StateTable) -> Result<Option<Vec<bool>>, String> {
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
    Ok(periodic)
}

/// What the header (the lines between the title and the first section) says.
struct Header {
    /// the `N atoms` count, when given
    n_atoms: Option<usize>,
    /// the `N atom types` count (1 when not given)
    n_types: usize,
    /// `lo hi` per axis (NaN when not given)
    bounds: [[f64; 2]; 3],
    /// species names from the `atom types` line's `# grainwave species:` comment
    names: Vec<String>,
}

/// A count at line `ln`.
fn count(s: &str, ln: usize) -> Result<usize, String> {
    s.parse::<usize>()
        .map_err(|_| format!("line {ln}: `{s}` is not a count"))
}

/// A finite box bound at line `ln`.
fn bound(s: &str, ln: usize) -> Result<f64, String> {
    let v: f64 = s
        .parse()
        .map_err(|_| format!("line {ln}: `{s}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("line {ln}: box bound {v} is not finite"))
    }
}

/// Reads the header from line index `*k` up to the first section title, leaving `*k` there.
fn parse_header(lines: &[&str], k: &mut usize) -> Result<Header, String> {
    let mut h = Header {
        n_atoms: None,
        n_types: 1,
        bounds: [[f64::NAN; 2]; 3],
        names: Vec::new(),
    };
    while *k < lines.len() {
        let (body, comment) = strip(lines[*k]);
        if SECTIONS.contains(&body) || body.chars().next().is_some_and(|c| c.is_ascii_uppercase()) {
            break;
        }
        let ln = *k + 1;
        *k += 1;
        if body.is_empty() {
            continue;
        }
        header_line(body, comment, ln, &mut h)?;
    }
    Ok(h)
}

/// Reads one non-empty header line (`body`, its `comment`; line number `ln`) into `h`.
fn header_line(body: &str, comment: Option<&str>, ln: usize, h: &mut Header) -> Result<(), String> {
    let tok: Vec<&str> = body.split_whitespace().collect();
    match tok.as_slice() {
        [v, "atoms"] => h.n_atoms = Some(count(v, ln)?),
        [v, "atom", "types"] => {
            h.n_types = count(v, ln)?;
            if let Some(c) = comment
                && let Some(list) = c.strip_prefix("grainwave species:")
            {
                h.names = list.split_whitespace().map(|s| s.to_string()).collect();
            }
        }
        [a, b, lo, hi] if lo.ends_with("lo") && hi.ends_with("hi") => {
            let axis = match *lo {
                "xlo" => 0,
                "ylo" => 1,
                "zlo" => 2,
                _ => return Err(format!("line {ln}: unknown bounds `{lo} {hi}`")),
            };
            h.bounds[axis] = [bound(a, ln)?, bound(b, ln)?];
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
    Ok(())
}

/// A finite number in column `q` of the row at line `rl` (`what` names it in errors).
fn value(tok: &[&str], q: usize, what: &str, rl: usize) -> Result<f64, String> {
    let v: f64 = tok[q]
        .parse()
        .map_err(|_| format!("line {rl}: {what} `{}` is not a number", tok[q]))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("line {rl}: {what} is {v}, not a finite number"))
    }
}

/// The atom-ID in column `q` of the row at line `rl`: 1 to [`MAX_PARTICLE_ID`] + 1.
fn atom_id(tok: &[&str], q: usize, rl: usize) -> Result<u64, String> {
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
}

/// The sections being read: the table so far and what the rows need from the header.
struct Sections {
    /// the scenario's dimension
    dim: usize,
    /// atoms the header announces
    n: usize,
    /// atom types the header announces
    n_types: usize,
    /// the particles read so far (positions, velocities and ω allocated for `n`)
    t: StateTable,
    /// atom-ID → row in `t`
    index: HashMap<u64, usize>,
    /// atom type per particle read
    types: Vec<u32>,
    /// type names (from the header comment or `Atom Type Labels`)
    names: Vec<String>,
}

impl Sections {
    /// Reads the section (or blank line) at line index `*k` with its rows, advancing `*k`.
    fn section(&mut self, lines: &[&str], k: &mut usize) -> Result<(), String> {
        let (body, comment) = strip(lines[*k]);
        let ln = *k + 1;
        *k += 1;
        if body.is_empty() {
            return Ok(());
        }
        let (n, n_types) = (self.n, self.n_types);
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
            if *k >= lines.len() {
                return Err(format!("the {body} section ends after {got} of {rows} lines"));
            }
            let (row, rc) = strip(lines[*k]);
            let rl = *k + 1;
            *k += 1;
            if row.is_empty() {
                continue;
            }
            got += 1;
            let tok: Vec<&str> = row.split_whitespace().collect();
            match body {
                "Atoms" => self.atom(&tok, rc, rl)?,
                "Velocities" => self.velocity(&tok, rl)?,
                "Atom Type Labels" if tok.len() >= 2 => self.type_label(&tok, rl)?,
                _ => {}
            }
        }
        if body == "Atoms" && self.t.radius.len() != n {
            return Err(format!(
                "the Atoms section has {} atoms, the header says {n}",
                self.t.radius.len()
            ));
        }
        Ok(())
    }

    /// Reads an Atoms row (`tok`, its comment `rc`; line `rl`).
    fn atom(&mut self, tok: &[&str], rc: Option<&str>, rl: usize) -> Result<(), String> {
        let (dim, n_types, t) = (self.dim, self.n_types, &mut self.t);
        if tok.len() != 7 && tok.len() != 10 {
            return Err(format!(
                "line {rl}: {} values; atom_style sphere lines are `atom-ID type diameter density x y z` \
                 (optionally 3 image flags)",
                tok.len()
            ));
        }
        let a = atom_id(tok, 0, rl)?;
        let ty: u32 = tok[1]
            .parse()
            .ok()
            .filter(|&v| v >= 1 && v as usize <= n_types)
            .ok_or_else(|| format!("line {rl}: atom type `{}` is not in 1..={n_types}", tok[1]))?;
        let diameter = value(tok, 2, "diameter", rl)?;
        if diameter <= 0.0 {
            return Err(format!(
                "line {rl}: diameter {diameter}; grainwave needs finite-size spheres (> 0)"
            ));
        }
        let density = value(tok, 3, "density", rl)?;
        if density <= 0.0 {
            return Err(format!("line {rl}: density {density}; it must be > 0"));
        }
        let r = 0.5 * diameter;
        let i = t.radius.len();
        if self.index.insert(a, i).is_some() {
            return Err(format!("line {rl}: atom-ID {a} appears twice"));
        }
        for c in 0..3 {
            let v = value(tok, 4 + c, ["x", "y", "z"][c], rl)?;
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
        self.types.push(ty);
        Ok(())
    }

    /// Reads a Velocities row (`tok`; line `rl`) into the atom that the Atoms section gave.
    fn velocity(&mut self, tok: &[&str], rl: usize) -> Result<(), String> {
        if tok.len() != 4 && tok.len() != 7 {
            return Err(format!(
                "line {rl}: {} values; Velocities lines are `atom-ID vx vy vz` (sphere: also ωx ωy ωz)",
                tok.len()
            ));
        }
        let a = atom_id(tok, 0, rl)?;
        let &i = self
            .index
            .get(&a)
            .ok_or_else(|| format!("line {rl}: atom-ID {a} has a velocity but no line in Atoms"))?;
        for c in 0..3 {
            let v = value(tok, 1 + c, ["vx", "vy", "vz"][c], rl)?;
            if c < self.dim {
                self.t.vel[c][i] = v;
            } else if v != 0.0 {
                return Err(format!("line {rl}: vz = {v}, but the scenario is 2-D"));
            }
        }
        if tok.len() == 7 {
            for c in 0..3 {
                self.t.omega[c][i] = value(tok, 4 + c, ["ωx", "ωy", "ωz"][c], rl)?;
            }
        }
        Ok(())
    }

    /// Reads an `Atom Type Labels` row (`type name`; line `rl`) into the type names.
    fn type_label(&mut self, tok: &[&str], rl: usize) -> Result<(), String> {
        let n_types = self.n_types;
        let ty: usize = tok[0]
            .parse()
            .map_err(|_| format!("line {rl}: `{}` is not a type", tok[0]))?;
        if self.names.len() < n_types {
            self.names.resize(n_types, String::new());
        }
        if (1..=n_types).contains(&ty) {
            self.names[ty - 1] = tok[1].to_string();
        }
        Ok(())
    }
}
