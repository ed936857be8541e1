//! Particle state files in CSV: a header row naming the columns (`x, y, z, r, vx, vy, vz`,
//! optionally `wx, wy, wz`, `species`, `fixed`, `id`, `mass`; `radius` is accepted for `r`),
//! `#` comment lines anywhere, one particle per row. Errors name the file and line. The
//! `id` column holds unique whole numbers 0..=[`MAX_PARTICLE_ID`]; without it, particles are
//! numbered in row order.
//!
//! grainwave writes a first comment line that records the box and time:
//!
//! ```text
//! # grainwave state: dimension=2 box_lo=0,0 box_hi=0.1,0.15 periodic=1,0 time_s=0
//! x,y,r,vx,vy,wx,wy,wz,species,fixed,id,mass
//! ```
//!
//! Numbers are written in their shortest round-trip form, so a state reads back bit for bit.
use super::{MAX_PARTICLE_ID, StateBox, StateTable, num};
use crate::{IoError, atomic};
use std::collections::HashMap;
use std::io::Write;
use std::path::Path;

/// Reads a CSV state with `dim` position components (x; x, y; or x, y, z).
pub fn read_csv(path: &Path, dim: usize) -> Result<StateTable, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::read(path, e))?;
    parse_csv(&text, dim).map_err(|m| IoError::format(path, m))
}

fn parse_header_comment(line: &str, t: &mut StateTable) -> Result<(), String> {
    let Some(rest) = line
        .trim()
        .trim_start_matches('#')
        .trim()
        .strip_prefix("grainwave state:")
    else {
        return Ok(());
    };
    let mut b = StateBox::default();
    let nums = |v: &str, key: &str| -> Result<Vec<f64>, String> {
        v.split(',')
            .map(|x| {
                x.trim().parse::<f64>().map_err(|_| {
                    format!("the `# grainwave state:` line: `{key}={v}` is not a list of numbers")
                })
            })
            .collect()
    };
    for kv in rest.split_whitespace() {
        let Some((k, v)) = kv.split_once('=') else {
            continue;
        };
        match k {
            "box_lo" => b.lo = nums(v, k)?,
            "box_hi" => b.hi = nums(v, k)?,
            "periodic" => b.periodic = Some(v.split(',').map(|x| x.trim() == "1").collect()),
            "time_s" => t.time_s = nums(v, k)?.first().copied(),
            "species" => t.species_names = v.split(',').map(|s| s.to_string()).collect(),
            _ => {}
        }
    }
    if !b.lo.is_empty() || !b.hi.is_empty() {
        t.simbox = Some(b);
    }
    Ok(())
}

/// Where each quantity is in a row: the header's column indices.
struct Columns {
    /// the header's column names, trimmed and lower-case
    names: Vec<String>,
    /// x, y, z up to the dimension
    pos: Vec<usize>,
    /// the radius (`r` or `radius`)
    r: usize,
    /// vx, vy, vz up to the dimension, when present
    vel: Vec<Option<usize>>,
    /// wx, wy, wz, when present
    w: Vec<Option<usize>>,
    /// the optional `species` column
    species: Option<usize>,
    /// the optional `fixed` column
    fixed: Option<usize>,
    /// the optional `id` column
    id: Option<usize>,
    /// the optional `mass` column
    mass: Option<usize>,
    /// positions and velocities beyond the dimension (they must be zero)
    extra: Vec<usize>,
}

impl Columns {
    /// Finds the columns in the header row `header` (0-based line `hline`) for `dim` axes.
    fn find(header: &str, hline: usize, dim: usize) -> Result<Columns, String> {
        let axes = ["x", "y", "z"];
        let cols: Vec<String> = header.split(',').map(|c| c.trim().to_lowercase()).collect();
        let find = |name: &str| cols.iter().position(|c| c == name);
        let need = |name: &str| {
            find(name).ok_or_else(|| {
                format!(
                    "line {}: the header has no `{name}` column (found: {})",
                    hline + 1,
                    cols.join(", ")
                )
            })
        };
        let pos: Vec<usize> = axes[..dim].iter().map(|a| need(a)).collect::<Result<_, _>>()?;
        let r = find("r").or_else(|| find("radius")).ok_or_else(|| {
            format!(
                "line {}: the header has no `r` (radius) column (found: {})",
                hline + 1,
                cols.join(", ")
            )
        })?;
        let vel: Vec<Option<usize>> = ["vx", "vy", "vz"][..dim].iter().map(|a| find(a)).collect();
        let w: Vec<Option<usize>> = ["wx", "wy", "wz"].iter().map(|a| find(a)).collect();
        let (species, fixed, id, mass) = (find("species"), find("fixed"), find("id"), find("mass"));
        // columns beyond the dimension must be zero (a 3-D file read as 2-D would lose data)
        let extra: Vec<usize> = axes[dim..]
            .iter()
            .chain(["vx", "vy", "vz"][dim..].iter())
            .filter_map(|a| find(a))
            .collect();
        Ok(Columns {
            names: cols,
            pos,
            r,
            vel,
            w,
            species,
            fixed,
            id,
            mass,
            extra,
        })
    }

    /// Appends the particle of `line` (0-based line `ln`) to `t`; `id_line` maps the ids
    /// seen so far to their line numbers.
    fn push_row(
        &self,
        t: &mut StateTable,
        ln: usize,
        line: &str,
        id_line: &mut HashMap<u64, usize>,
    ) -> Result<(), String> {
        let (cols, dim) = (&self.names, t.pos.len());
        let cells: Vec<&str> = line.split(',').map(|c| c.trim()).collect();
        if cells.len() != cols.len() {
            return Err(format!(
                "line {}: {} values, but the header has {} columns",
                ln + 1,
                cells.len(),
                cols.len()
            ));
        }
        let num = |i: usize| -> Result<f64, String> {
            let v: f64 = cells[i].parse().map_err(|_| {
                format!(
                    "line {}, column `{}`: `{}` is not a number",
                    ln + 1,
                    cols[i],
                    cells[i]
                )
            })?;
            if !v.is_finite() {
                return Err(format!(
                    "line {}, column `{}`: {v} is not finite",
                    ln + 1,
                    cols[i]
                ));
            }
            Ok(v)
        };
        for (c, &i) in self.pos.iter().enumerate() {
            t.pos[c].push(num(i)?);
        }
        for &i in &self.extra {
            if num(i)? != 0.0 {
                return Err(format!(
                    "line {}: column `{}` is not zero, but the scenario is {dim}-D",
                    ln + 1,
                    cols[i]
                ));
            }
        }
        for (c, i) in self.vel.iter().enumerate() {
            t.vel[c].push(match i {
                Some(i) => num(*i)?,
                None => 0.0,
            });
        }
        if !t.omega.is_empty() {
            for (c, i) in self.w.iter().enumerate() {
                t.omega[c].push(match i {
                    Some(i) => num(*i)?,
                    None => 0.0,
                });
            }
        }
        let r = num(self.r)?;
        if r <= 0.0 {
            return Err(format!("line {}: radius {r} m; it must be > 0", ln + 1));
        }
        t.radius.push(r);
        if let Some(i) = self.species {
            t.species.push(cells[i].to_string());
        }
        if let Some(i) = self.fixed {
            t.fixed
                .push(matches!(cells[i].to_lowercase().as_str(), "1" | "true" | "yes"));
        }
        if let Some(i) = self.id {
            let id = cells[i]
                .parse::<u64>()
                .ok()
                .filter(|&v| v <= MAX_PARTICLE_ID)
                .ok_or_else(|| {
                    format!(
                        "line {}, column `id`: `{}` is not a particle id (a whole number from 0 to {MAX_PARTICLE_ID})",
                        ln + 1,
                        cells[i]
                    )
                })?;
            if let Some(first) = id_line.insert(id, ln + 1) {
                return Err(format!(
                    "line {}, column `id`: id {id} is already the id of line {first}; ids must be unique",
                    ln + 1
                ));
            }
            t.id.push(id);
        }
        if let Some(i) = self.mass {
            let m = num(i)?;
            if m <= 0.0 {
                return Err(format!("line {}: mass {m} kg; it must be > 0", ln + 1));
            }
            t.mass.push(m);
        }
        Ok(())
    }
}

/// Parses CSV text (see [`read_csv`]); the error names the line.
pub fn parse_csv(text: &str, dim: usize) -> Result<StateTable, String> {
    let mut t = StateTable::default();
    for l in text
        .lines()
        .take_while(|l| l.trim().is_empty() || l.trim_start().starts_with('#'))
    {
        parse_header_comment(l, &mut t)?;
    }
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((hline, header)) = lines.next() else {
        return Err("the file is empty: expected a header row such as x,y,z,r,vx,vy,vz".into());
    };
    let cols = Columns::find(header, hline, dim)?;
    t.pos = vec![Vec::new(); dim];
    t.vel = vec![Vec::new(); dim];
    t.omega = vec![Vec::new(); if cols.w.iter().any(|w| w.is_some()) { 3 } else { 0 }];
    let mut id_line: HashMap<u64, usize> = HashMap::new();
    for (ln, line) in lines {
        cols.push_row(&mut t, ln, line, &mut id_line)?;
    }
    if t.is_empty() {
        return Err("the file has a header but no particles".into());
    }
    if let Some(b) = &t.simbox
        && (b.lo.len() != dim || b.hi.len() != dim)
    {
        return Err(format!(
            "the `# grainwave state:` line gives a {}-D box, but the scenario is {dim}-D",
            b.lo.len()
        ));
    }
    Ok(t)
}

/// Writes a state as CSV (atomically), with the `# grainwave state:` line.
pub fn write_csv(path: &Path, t: &StateTable) -> Result<(), IoError> {
    let d = t.dimension();
    let axes = ["x", "y", "z"];
    let join = |v: &[f64]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(",");
    let mut meta = format!("# grainwave state: dimension={d}");
    if let Some(b) = &t.simbox {
        meta.push_str(&format!(" box_lo={} box_hi={}", join(&b.lo), join(&b.hi)));
        if let Some(p) = &b.periodic {
            let f: Vec<&str> = p.iter().map(|&x| if x { "1" } else { "0" }).collect();
            meta.push_str(&format!(" periodic={}", f.join(",")));
        }
    }
    if let Some(ts) = t.time_s {
        meta.push_str(&format!(" time_s={}", num(ts)));
    }
    let names = t.species_table();
    if !names.is_empty() && names.iter().all(|n| !n.contains([',', ' '])) {
        meta.push_str(&format!(" species={}", names.join(",")));
    }
    let mut header: Vec<String> = axes[..d].iter().map(|a| a.to_string()).collect();
    header.push("r".into());
    header.extend(axes[..d].iter().map(|a| format!("v{a}")));
    if !t.omega.is_empty() {
        header.extend(["wx", "wy", "wz"].iter().map(|s| s.to_string()));
    }
    for (name, present) in [
        ("species", !t.species.is_empty()),
        ("fixed", !t.fixed.is_empty()),
        ("id", !t.id.is_empty()),
        ("mass", !t.mass.is_empty()),
    ] {
        if present {
            header.push(name.into());
        }
    }
    if let Some(s) = t.species.iter().find(|s| s.contains(',')) {
        return Err(IoError::format(
            path,
            format!("species name `{s}` contains a comma"),
        ));
    }
    atomic::write_with(path, |w| {
        writeln!(w, "{meta}")?;
        writeln!(w, "{}", header.join(","))?;
        for i in 0..t.len() {
            let mut cells: Vec<String> = (0..d).map(|c| num(t.pos[c][i])).collect();
            cells.push(num(t.radius[i]));
            cells.extend((0..d).map(|c| num(t.vel.get(c).map(|v| v[i]).unwrap_or(0.0))));
            if !t.omega.is_empty() {
                cells.extend((0..3).map(|c| num(t.omega[c][i])));
            }
            if !t.species.is_empty() {
                cells.push(t.species[i].clone());
            }
            if !t.fixed.is_empty() {
                cells.push(if t.fixed[i] { "1".into() } else { "0".into() });
            }
            if !t.id.is_empty() {
                cells.push(t.id[i].to_string());
            }
            if !t.mass.is_empty() {
                cells.push(num(t.mass[i]));
            }
            writeln!(w, "{}", cells.join(","))?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_columns_and_names_bad_lines() {
        let t = parse_csv(
            "# box 1\nx,y,r,vx,vy,species\n0.1,0.2,0.01,1,0,a\n0.3,0.4,0.02,0,0,b\n",
            2,
        )
        .unwrap();
        assert_eq!(t.len(), 2);
        assert_eq!(t.pos[1], vec![0.2, 0.4]);
        assert_eq!(t.species, vec!["a", "b"]);
        let e = parse_csv("x,y,r\n0.1,0.2,abc\n", 2).unwrap_err();
        assert!(e.contains("line 2") && e.contains("`r`"), "{e}");
        let e = parse_csv("x,r\n0.1,0.2\n", 2).unwrap_err();
        assert!(e.contains("no `y` column"), "{e}");
        let e = parse_csv("x,y,z,r\n0,0,1,1\n", 2).unwrap_err();
        assert!(e.contains("not zero"), "{e}");
        let e = parse_csv("x,y,r\n0,0,NaN\n", 2).unwrap_err();
        assert!(e.contains("not finite") || e.contains("not a number"), "{e}");
        assert!(parse_csv("", 2).unwrap_err().contains("empty"));
        let e = parse_csv("# grainwave state: box_lo=0,0,0 box_hi=1,1,1\nx,y,r\n0,0,1\n", 2).unwrap_err();
        assert!(e.contains("3-D box"), "{e}");
    }

    #[test]
    fn reads_the_benchmark_packing_header() {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/bench/packing/packing.csv");
        let Ok(text) = std::fs::read_to_string(&p) else {
            return;
        };
        let head: String = text.lines().take(50).map(|l| format!("{l}\n")).collect();
        let t = parse_csv(&head, 3).unwrap();
        assert_eq!(t.len(), 48);
        assert_eq!(t.radius[0], 0.00150014987109);
    }
}
