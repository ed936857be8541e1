//! Particle state files in CSV: a header row naming the columns (`x, y, z, r, vx, vy, vz`,
//! optionally `species`, `fixed`, `wx, wy, wz`), `#` comment lines anywhere, one particle
//! per row. Errors name the file and line.
use crate::IoError;
use std::path::Path;

/// The particles of a state file, column by column (missing optional columns are empty).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StateTable {
    /// positions [m], one array per axis present (x, y, z)
    pub pos: Vec<Vec<f64>>,
    /// velocities [m/s], one array per axis present (zero when the file has none)
    pub vel: Vec<Vec<f64>>,
    /// radii [m]
    pub radius: Vec<f64>,
    /// species names, when the file has a `species` column
    pub species: Vec<String>,
    /// fixed flags, when the file has a `fixed` column
    pub fixed: Vec<bool>,
    /// angular velocities [rad/s], per axis present (wx, wy, wz)
    pub omega: Vec<Vec<f64>>,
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
}

/// Reads a CSV state with `dim` position components (x; x, y; or x, y, z).
pub fn read_csv(path: &Path, dim: usize) -> Result<StateTable, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::read(path, e))?;
    parse_csv(&text, dim).map_err(|m| IoError::format(path, m))
}

/// Parses CSV text (see [`read_csv`]); the error names the line.
pub fn parse_csv(text: &str, dim: usize) -> Result<StateTable, String> {
    let axes = ["x", "y", "z"];
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((hline, header)) = lines.next() else {
        return Err("the file is empty: expected a header row such as x,y,z,r,vx,vy,vz".into());
    };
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
    let pos_idx: Vec<usize> = axes[..dim].iter().map(|a| need(a)).collect::<Result<_, _>>()?;
    let r_idx = find("r").or_else(|| find("radius")).ok_or_else(|| {
        format!(
            "line {}: the header has no `r` (radius) column (found: {})",
            hline + 1,
            cols.join(", ")
        )
    })?;
    let vel_idx: Vec<Option<usize>> = ["vx", "vy", "vz"][..dim].iter().map(|a| find(a)).collect();
    let w_idx: Vec<Option<usize>> = ["wx", "wy", "wz"].iter().map(|a| find(a)).collect();
    let (sp_idx, fx_idx) = (find("species"), find("fixed"));
    // columns beyond the dimension must be zero (a 3-D file read as 2-D would lose data)
    let extra: Vec<usize> = axes[dim..].iter().filter_map(|a| find(a)).collect();
    let mut t = StateTable {
        pos: vec![Vec::new(); dim],
        vel: vec![Vec::new(); dim],
        omega: vec![Vec::new(); if w_idx.iter().any(|w| w.is_some()) { 3 } else { 0 }],
        ..Default::default()
    };
    for (ln, line) in lines {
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
        for (c, &i) in pos_idx.iter().enumerate() {
            t.pos[c].push(num(i)?);
        }
        for &i in &extra {
            if num(i)? != 0.0 {
                return Err(format!(
                    "line {}: column `{}` is not zero, but the scenario is {dim}-D",
                    ln + 1,
                    cols[i]
                ));
            }
        }
        for (c, i) in vel_idx.iter().enumerate() {
            t.vel[c].push(match i {
                Some(i) => num(*i)?,
                None => 0.0,
            });
        }
        if !t.omega.is_empty() {
            for (c, i) in w_idx.iter().enumerate() {
                t.omega[c].push(match i {
                    Some(i) => num(*i)?,
                    None => 0.0,
                });
            }
        }
        let r = num(r_idx)?;
        if r <= 0.0 {
            return Err(format!("line {}: radius {r} m; it must be > 0", ln + 1));
        }
        t.radius.push(r);
        if let Some(i) = sp_idx {
            t.species.push(cells[i].to_string());
        }
        if let Some(i) = fx_idx {
            t.fixed
                .push(matches!(cells[i].to_lowercase().as_str(), "1" | "true" | "yes"));
        }
    }
    if t.is_empty() {
        return Err("the file has a header but no particles".into());
    }
    Ok(t)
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
    }
}
