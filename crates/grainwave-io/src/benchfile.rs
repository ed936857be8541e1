//! The benchmark packing format: spheres in a cube, one per line.
//!
//! ```text
//! # box 0.127253764769 periodic, rho 2500.0
//! x,y,z,r,vx,vy,vz
//! 0.12725368297,0.127253709797,8.92096371998e-08,0.00150014987109,0.0067,-0.0205,-0.0122
//! ```
//!
//! The first line gives the cube side `box L` [m] (the box is `[0, L]³`), the word
//! `periodic` when every axis wraps, and optionally the density `rho R` [kg/m³]. Then the
//! header, then one sphere per line: centre [m], radius [m], velocity [m/s] (SI). Blank lines
//! and further `#` lines are skipped. The file is read line by line (nothing but the arrays
//! is held in memory); errors name the file, the line and what would be valid.
use crate::IoError;
use std::io::BufRead;
use std::path::Path;

/// The columns, in order.
pub const COLUMNS: [&str; 7] = ["x", "y", "z", "r", "vx", "vy", "vz"];

/// A packing of spheres in a cube, as read (structure of arrays).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BenchPacking {
    /// cube side L [m]; the box is [0, L]³
    pub box_m: f64,
    /// whether the comment line says `periodic` (all three axes)
    pub periodic: bool,
    /// density from the comment line [kg/m³], if given
    pub density_kg_m3: Option<f64>,
    /// centres [m]
    pub pos: [Vec<f64>; 3],
    /// radii [m]
    pub radius: Vec<f64>,
    /// velocities [m/s]
    pub vel: [Vec<f64>; 3],
}

impl BenchPacking {
    /// Number of spheres.
    pub fn len(&self) -> usize {
        self.radius.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.radius.is_empty()
    }
}

/// Reads a packing file.
pub fn read(path: &Path) -> Result<BenchPacking, IoError> {
    let file = std::fs::File::open(path).map_err(|e| IoError::read(path, e))?;
    read_from(std::io::BufReader::new(file), path)
}

/// Reads a packing from `r`; `path` only names it in errors.
pub fn read_from(r: impl BufRead, path: &Path) -> Result<BenchPacking, IoError> {
    let bad = |line: usize, msg: String| IoError::format(path, format!("line {line}: {msg}"));
    let mut out = BenchPacking::default();
    let mut have_box = false;
    let mut have_header = false;
    for (k, line) in r.lines().enumerate() {
        let no = k + 1;
        let line = line.map_err(|e| IoError::read(path, e))?;
        let t = line.trim();
        if t.is_empty() {
            continue;
        }
        if let Some(c) = t.strip_prefix('#') {
            if !have_box && !have_header {
                parse_comment(c, &mut out).map_err(|m| bad(no, m))?;
                have_box = true;
            }
            continue;
        }
        if !have_box {
            return Err(bad(
                no,
                "the file must start with a comment giving the box, e.g. `# box 0.127 periodic, rho 2500`"
                    .into(),
            ));
        }
        if !have_header {
            let cols: Vec<&str> = t.split(',').map(str::trim).collect();
            if cols != COLUMNS {
                return Err(bad(
                    no,
                    format!("the header must be `{}`, found `{t}`", COLUMNS.join(",")),
                ));
            }
            have_header = true;
            continue;
        }
        let mut v = [0.0; 7];
        let mut n = 0;
        for (c, cell) in t.split(',').enumerate() {
            if c >= 7 {
                n = c + 1;
                continue;
            }
            let cell = cell.trim();
            v[c] = cell.parse::<f64>().map_err(|_| {
                bad(
                    no,
                    format!("column {} (`{}`): `{cell}` is not a number", c + 1, COLUMNS[c]),
                )
            })?;
            if !v[c].is_finite() {
                return Err(bad(
                    no,
                    format!("column {} (`{}`): {cell} is not finite", c + 1, COLUMNS[c]),
                ));
            }
            n = c + 1;
        }
        if n != 7 {
            return Err(bad(
                no,
                format!(
                    "expected 7 comma-separated numbers ({}), found {n}",
                    COLUMNS.join(",")
                ),
            ));
        }
        if !(v[3] > 0.0) {
            return Err(bad(no, format!("radius {} m; it must be > 0", v[3])));
        }
        for c in 0..3 {
            if !(0.0..=out.box_m).contains(&v[c]) {
                return Err(bad(
                    no,
                    format!(
                        "{} = {} m lies outside the box [0, {}] m",
                        COLUMNS[c], v[c], out.box_m
                    ),
                ));
            }
            out.pos[c].push(v[c]);
            out.vel[c].push(v[4 + c]);
        }
        out.radius.push(v[3]);
    }
    if !have_box {
        return Err(IoError::format(
            path,
            "empty file: expected `# box L [periodic][, rho R]`, the header `x,y,z,r,vx,vy,vz` and one sphere per line",
        ));
    }
    if out.is_empty() {
        return Err(IoError::format(path, "the file holds no spheres"));
    }
    Ok(out)
}

/// `box L [periodic][, rho R]` (words separated by spaces or commas, in any order).
fn parse_comment(c: &str, out: &mut BenchPacking) -> Result<(), String> {
    let words: Vec<&str> = c
        .split(|ch: char| ch.is_whitespace() || ch == ',')
        .filter(|w| !w.is_empty())
        .collect();
    let number = |k: usize, what: &str| -> Result<f64, String> {
        let w = words
            .get(k + 1)
            .ok_or_else(|| format!("`{what}` must be followed by a number"))?;
        w.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v > 0.0)
            .ok_or_else(|| format!("`{what} {w}`: expected a number > 0"))
    };
    let mut have_box = false;
    let mut k = 0;
    while k < words.len() {
        match words[k] {
            "box" => {
                out.box_m = number(k, "box")?;
                have_box = true;
                k += 2;
            }
            "rho" => {
                out.density_kg_m3 = Some(number(k, "rho")?);
                k += 2;
            }
            "periodic" => {
                out.periodic = true;
                k += 1;
            }
            w => {
                return Err(format!(
                    "unknown word `{w}` in the box comment; expected `# box L [periodic][, rho R]`"
                ));
            }
        }
    }
    if !have_box {
        return Err("the first comment must give the cube side: `# box L [periodic][, rho R]`".into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<BenchPacking, IoError> {
        read_from(std::io::Cursor::new(text), Path::new("p.csv"))
    }

    fn message(e: IoError) -> String {
        e.to_string()
    }

    #[test]
    fn reads_box_density_and_rows() {
        let p = parse(
            "# box 0.1 periodic, rho 2500.0\nx,y,z,r,vx,vy,vz\n0.01,0.02,0.03,0.0015,1,-2,3e-2\n\n0.05,0.05,0.05,0.0015,0,0,0\n",
        )
        .unwrap();
        assert_eq!(p.box_m, 0.1);
        assert!(p.periodic);
        assert_eq!(p.density_kg_m3, Some(2500.0));
        assert_eq!(p.len(), 2);
        assert_eq!(p.pos[2][0], 0.03);
        assert_eq!(p.vel[1][0], -2.0);
        assert_eq!(p.vel[2][0], 0.03);
        assert_eq!(p.radius[1], 0.0015);
        let open = parse("# box 2\nx,y,z,r,vx,vy,vz\n1,1,1,0.5,0,0,0\n").unwrap();
        assert!(!open.periodic);
        assert_eq!(open.density_kg_m3, None);
    }

    #[test]
    fn errors_name_the_file_line_and_what_is_valid() {
        let head = "# box 0.1 periodic, rho 2500\nx,y,z,r,vx,vy,vz\n";
        let m = message(parse(&format!("{head}0.01,0.02,0.03,0.0015,1,-2\n")).unwrap_err());
        assert!(
            m.contains("p.csv") && m.contains("line 3") && m.contains("found 6"),
            "{m}"
        );
        let m = message(parse(&format!("{head}0.01,0.02,abc,0.0015,1,-2,0\n")).unwrap_err());
        assert!(
            m.contains("line 3") && m.contains("`z`") && m.contains("abc"),
            "{m}"
        );
        let m = message(parse(&format!("{head}0.01,0.02,0.03,0.0015,1,-2,0,9\n")).unwrap_err());
        assert!(m.contains("found 8"), "{m}");
        let m = message(parse(&format!("{head}0.01,0.02,0.03,0,1,-2,0\n")).unwrap_err());
        assert!(m.contains("radius"), "{m}");
        let m = message(parse(&format!("{head}0.01,0.2,0.03,0.001,1,-2,0\n")).unwrap_err());
        assert!(m.contains("outside the box"), "{m}");
        let m = message(parse(&format!("{head}0.01,0.02,0.03,0.001,NaN,-2,0\n")).unwrap_err());
        assert!(m.contains("not finite"), "{m}");
        let m = message(parse("x,y,z,r,vx,vy,vz\n1,1,1,1,1,1,1\n").unwrap_err());
        assert!(m.contains("line 1") && m.contains("# box"), "{m}");
        let m = message(parse("# box -1\nx,y,z,r,vx,vy,vz\n").unwrap_err());
        assert!(m.contains("number > 0"), "{m}");
        let m = message(parse("# box 1 cubic\nx,y,z,r,vx,vy,vz\n").unwrap_err());
        assert!(m.contains("unknown word `cubic`"), "{m}");
        let m = message(parse("# box 1\nx,y,r,z,vx,vy,vz\n").unwrap_err());
        assert!(m.contains("line 2") && m.contains("header"), "{m}");
        let m = message(parse("# box 1\nx,y,z,r,vx,vy,vz\n").unwrap_err());
        assert!(m.contains("no spheres"), "{m}");
        let m = message(parse("").unwrap_err());
        assert!(m.contains("empty file"), "{m}");
        let e = read(Path::new("/nonexistent/packing.csv")).unwrap_err();
        assert!(message(e).contains("/nonexistent/packing.csv"));
    }
}
