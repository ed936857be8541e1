//! The measured uniaxial stress–strain curve of a packing (a `strain_curve` preparation step,
//! [`grainwave_dem::prepare::strain_curve`]) as a CSV file that travels with the packing, and
//! its plots.
//!
//! ```text
//! # grainwave stress-strain curve: axis=x density_kg_m3=1234.5 sound_speed_m_per_s=56.7
//! strain,stress_pa,stress_change_pa,pressure_pa,packing_fraction,coordination,rh_piston_speed_m_per_s,rh_shock_speed_m_per_s
//! 0,2.5e3,0,2.5e3,0.84,4.1,0,56.7
//! ...
//! ```
//!
//! `grainwave prepare … --out state.npz` writes it as `state/stress_strain.csv` (the report
//! folder); a run's `[front] stress_strain` reads it for the Rankine–Hugoniot prediction.
use crate::error::IoError;
use crate::plot::{Figure, Marker, PlotError, Saved};
use std::path::Path;

/// Column names, in file order.
pub const COLUMNS: [&str; 8] = [
    "strain",
    "stress_pa",
    "stress_change_pa",
    "pressure_pa",
    "packing_fraction",
    "coordination",
    "rh_piston_speed_m_per_s",
    "rh_shock_speed_m_per_s",
];

/// A stress–strain curve and the density of its reference configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct StressStrain {
    /// strained axis (0 = x)
    pub axis: usize,
    /// mass per cell volume of the unstrained packing [kg/m³]
    pub density_kg_m3: f64,
    /// the sound-speed limit √(M/ρ) [m/s]
    pub sound_speed_m_per_s: f64,
    /// rows of [`COLUMNS`], ε = 0 first
    pub rows: Vec<[f64; 8]>,
}

impl StressStrain {
    /// From a `strain_curve` step's report (its JSON form); `None` if it is not one.
    pub fn from_report(v: &serde_json::Value) -> Option<Self> {
        let num = |v: &serde_json::Value, k: &str| v.get(k).and_then(|x| x.as_f64());
        let rows = v
            .get("points")?
            .as_array()?
            .iter()
            .map(|p| {
                let mut r = [0.0; 8];
                for (c, k) in COLUMNS.iter().enumerate() {
                    r[c] = num(p, k)?;
                }
                Some(r)
            })
            .collect::<Option<Vec<_>>>()?;
        Some(StressStrain {
            axis: v.get("axis")?.as_u64()? as usize,
            density_kg_m3: num(v, "density_kg_m3")?,
            sound_speed_m_per_s: num(v, "sound_speed_m_per_s")?,
            rows,
        })
    }

    /// Strain column.
    pub fn strain(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r[0]).collect()
    }

    /// σ_aa column [Pa].
    pub fn stress_pa(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r[1]).collect()
    }

    /// Writes the CSV atomically.
    pub fn write(&self, path: &Path) -> Result<(), IoError> {
        let mut s = format!(
            "# grainwave stress-strain curve: axis={} density_kg_m3={:?} sound_speed_m_per_s={:?}\n{}\n",
            ["x", "y", "z"].get(self.axis).unwrap_or(&"x"),
            self.density_kg_m3,
            self.sound_speed_m_per_s,
            COLUMNS.join(",")
        );
        for r in &self.rows {
            s.push_str(
                &r.iter()
                    .map(|v| crate::csv::format_f64(*v))
                    .collect::<Vec<_>>()
                    .join(","),
            );
            s.push('\n');
        }
        crate::atomic::write(path, s.as_bytes())
    }

    /// Reads a CSV written by [`StressStrain::write`]; errors name the file, line and what is
    /// wrong.
    pub fn read(path: &Path) -> Result<Self, IoError> {
        use std::io::BufRead;
        let bad = |line: usize, m: String| IoError::format(path, format!("line {line}: {m}"));
        // the metadata comment (the CSV reader skips comments)
        let mut first = String::new();
        std::io::BufReader::new(std::fs::File::open(path).map_err(|e| IoError::read(path, e))?)
            .read_line(&mut first)
            .map_err(|e| IoError::read(path, e))?;
        if first.is_empty() {
            return Err(bad(
                1,
                "empty file; expected a grainwave stress-strain curve".into(),
            ));
        }
        let head = first.trim_end().strip_prefix("# grainwave stress-strain curve:").ok_or_else(|| {
            bad(
                1,
                "expected `# grainwave stress-strain curve: axis=… density_kg_m3=…` (the file a strain_curve step of grainwave prepare writes)".into(),
            )
        })?;
        let (mut axis, mut density, mut c0) = (None, None, None);
        for kv in head.split_whitespace() {
            match kv.split_once('=') {
                Some(("axis", a)) => axis = ["x", "y", "z"].iter().position(|n| *n == a),
                Some(("density_kg_m3", v)) => density = v.parse::<f64>().ok(),
                Some(("sound_speed_m_per_s", v)) => c0 = v.parse::<f64>().ok(),
                _ => {}
            }
        }
        let density = density
            .filter(|d| d.is_finite() && *d > 0.0)
            .ok_or_else(|| bad(1, "density_kg_m3 missing or not a positive number".into()))?;
        // the table itself: the project's CSV reader (errors name the line and the column)
        let table = crate::csv::read(path)?;
        let cols = COLUMNS
            .iter()
            .map(|c| table.column_f64(c))
            .collect::<Result<Vec<_>, _>>()?;
        let mut rows: Vec<[f64; 8]> = Vec::with_capacity(table.len());
        let table_rows = (0..table.len()).map(|k| -> [f64; 8] { std::array::from_fn(|c| cols[c][k]) });
        for (k, r) in table_rows.enumerate() {
            // data rows start on line 3, after the metadata comment and the header
            if let Some(c) = r.iter().position(|x| !x.is_finite()) {
                return Err(bad(
                    k + 3,
                    format!("column {} is {}, not a finite number", COLUMNS[c], r[c]),
                ));
            }
            if let Some(p) = rows.last().map(|p| p[0])
                && r[0] <= p
            {
                return Err(bad(
                    k + 3,
                    format!("strain {} does not exceed the previous {p}", r[0]),
                ));
            }
            rows.push(r);
        }
        if rows.len() < 2 || rows[0][0] != 0.0 {
            return Err(bad(
                3,
                "need the unstrained row (strain 0) and at least one strained row".into(),
            ));
        }
        Ok(StressStrain {
            axis: axis.unwrap_or(0),
            density_kg_m3: density,
            sound_speed_m_per_s: c0.unwrap_or(rows[1][7]),
            rows,
        })
    }

    /// Writes `<stem>.png/.svg`: σ_aa − σ_aa(0) against ε (log–log), and
    /// `<stem>_rankine_hugoniot.png/.svg`: the shock speed against the piston speed it implies.
    pub fn plot(&self, dir: &Path, stem: &str) -> Result<[Saved; 2], PlotError> {
        let pts: Vec<&[f64; 8]> = self.rows.iter().filter(|r| r[0] > 0.0 && r[2] > 0.0).collect();
        let (e, ds): (Vec<f64>, Vec<f64>) = pts.iter().map(|r| (r[0], r[2])).unzip();
        let axis = ["x", "y", "z"].get(self.axis).unwrap_or(&"x");
        let mut fig = Figure::new();
        let ax = fig.axes();
        ax.title(format!(
            "Uniaxial stress–strain curve, σ_{axis}{axis}(0) = {:.4e} Pa",
            self.rows[0][1]
        ))
        .x_label("strain ε")
        .y_label(format!("σ_{axis}{axis} − σ_{axis}{axis}(0) [Pa]"))
        .x_log()
        .y_log();
        ax.scatter(&e, &ds)
            .with_line()
            .marker(Marker::cycle(0))
            .label("FIRE-minimised packing");
        let a = fig.save(dir, stem)?;
        let (u, v): (Vec<f64>, Vec<f64>) = pts.iter().map(|r| (r[6], r[7])).unzip();
        let mut fig = Figure::new();
        let ax = fig.axes();
        ax.title("Rankine–Hugoniot shocks of the measured curve")
            .x_label("piston speed u_p [m/s]")
            .y_label("shock speed U [m/s]")
            .x_log()
            .y_log();
        ax.scatter(&u, &v)
            .with_line()
            .marker(Marker::cycle(0))
            .label("U = √(Δσ/(ρε)), u_p = εU");
        let (lo, hi) = (
            u.iter().copied().fold(f64::INFINITY, f64::min),
            u.iter().copied().fold(0.0, f64::max),
        );
        if lo < hi {
            let c0 = self.sound_speed_m_per_s;
            ax.curve(move |_| c0, lo, hi).label("sound speed √(M/ρ)").dashed();
        }
        let b = fig.save(dir, &format!("{stem}_rankine_hugoniot"))?;
        Ok([a, b])
    }
}
