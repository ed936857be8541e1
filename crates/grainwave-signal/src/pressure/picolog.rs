//! PicoLog CSV exports (PicoLog 6 and the PicoLog 1000 software). The exact layout is not
//! verified against a real file (`../shared/reference/analysis-anchors.md` §2.3), so the
//! reader sniffs the header and accepts these variants:
//!
//! - delimiter `,`, `;` or tab; decimal point, or decimal comma with `;`/tab; UTF-8 or
//!   Latin-1; blank lines anywhere;
//! - a header row of column names, optionally followed by a unit row (`(V)`, `(kPa)`);
//!   units may instead sit in the names (`Druck 1 (kPa)`, `Channel 1 Last [V]`);
//! - the first column is time, given as
//!   - seconds (or ms/min/h from its unit) since the start of the log — placed in absolute
//!     time by `pressure.start_time`, else by the file's modification time minus the log's
//!     duration (the file was written when logging stopped);
//!   - or an absolute date-time (`2026-03-01 10:00:00.100`, `2026-03-01T10:00:00Z`,
//!     `01.03.2026 10:00:00`);
//!   - or a clock time `HH:MM:SS(.fff)`, with the date from a second `Date` column or the
//!     file's modification date; a separate `Date` column before a `Time` column is
//!     combined with it;
//! - other columns are numbers; an empty cell is a missing sample (skipped when
//!   interpolating); anything else non-numeric is an error naming the line.
use super::PressureLog;
use crate::error::{Result, SignalError};
use crate::read::text::{self, Cell};
use crate::read::units;
use std::path::Path;

/// Reads a PicoLog CSV. `start_time`: absolute time of t = 0 for relative-time logs.
pub fn read(path: &Path, start_time: Option<f64>) -> Result<PressureLog> {
    let bytes = std::fs::read(path).map_err(|e| grainwave_io::IoError::read(path, e))?;
    let mtime = crate::read::modified_unix_s(path);
    parse(path, &text::decode(&bytes), start_time, mtime)
}

enum TimeKind {
    Relative(f64),
    Absolute,
    Clock,
}

/// The header and data rows of a PicoLog CSV, before the time column is interpreted.
struct Table {
    /// line of the header row
    hl: usize,
    /// decimal comma allowed (the delimiter is not `,`)
    comma: bool,
    /// column names without their units
    names: Vec<String>,
    /// unit of each column (from the names or the unit row; empty when none)
    unit_txt: Vec<String>,
    /// data rows with their line numbers
    rows: Vec<(usize, Vec<String>)>,
}

/// Reads the header row, the optional unit row and the data rows, checking the column
/// counts and that there are at least two data rows.
fn read_table(path: &Path, content: &str) -> Result<Table> {
    let mut lines = content
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty());
    let (hl, header) = lines.next().ok_or_else(|| {
        SignalError::file_help(
            path,
            None,
            "the file is empty",
            "a PicoLog CSV starts with a header row: Time, channel names",
        )
    })?;
    let delim = text::sniff_delimiter(header);
    let comma = delim != ',';
    let mut cells = Vec::new();
    text::split(header, delim, &mut cells);
    let names_raw: Vec<String> = cells.iter().map(|c| c.to_string()).collect();
    if names_raw.len() < 2 {
        return Err(SignalError::file_help(
            path,
            Some(hl),
            "fewer than two columns",
            "expected a time column and at least one channel",
        ));
    }
    if text::parse_cell(&names_raw[0], comma).is_some() {
        return Err(SignalError::file_help(
            path,
            Some(hl),
            "the first row holds numbers, not column names",
            "the export needs its header row",
        ));
    }
    let mut unit_txt: Vec<String> = names_raw
        .iter()
        .map(|n| units::from_name(n).unwrap_or("").to_string())
        .collect();
    let strip_unit = |n: &str| -> String {
        match units::from_name(n) {
            Some(u) => n[..n.len() - u.len() - 2].trim().to_string(),
            None => n.trim().to_string(),
        }
    };
    let names: Vec<String> = names_raw.iter().map(|n| strip_unit(n)).collect();
    let mut rows: Vec<(usize, Vec<String>)> = Vec::new();
    let mut first = true;
    for (ln, l) in lines {
        text::split(l, delim, &mut cells);
        if first {
            first = false;
            let is_unit_row = cells
                .iter()
                .skip(1)
                .all(|c| c.is_empty() || c.starts_with('(') || c.starts_with('['))
                && cells.iter().skip(1).any(|c| !c.is_empty());
            if is_unit_row {
                for (u, c) in unit_txt.iter_mut().zip(cells.iter()) {
                    if !c.is_empty() {
                        *u = units::strip(c).to_string();
                    }
                }
                continue;
            }
        }
        if cells.len() != names.len() {
            return Err(SignalError::file_help(
                path,
                Some(ln),
                format!("{} cells, the header has {} columns", cells.len(), names.len()),
                "every row needs one value per header column",
            ));
        }
        rows.push((ln, cells.iter().map(|c| c.to_string()).collect()));
    }
    if rows.len() < 2 {
        return Err(SignalError::file_help(
            path,
            None,
            format!("{} data rows; at least 2 are needed", rows.len()),
            "the log may be empty or truncated",
        ));
    }
    Ok(Table {
        hl,
        comma,
        names,
        unit_txt,
        rows,
    })
}

/// Finds the time column (a `Date` column followed by a `Time` column are combined) and
/// how its values are written, from the first data row. Returns the date column, the time
/// column and the kind of time.
fn time_kind(path: &Path, tb: &Table) -> Result<(Option<usize>, usize, TimeKind)> {
    let Table {
        hl,
        comma,
        names,
        unit_txt,
        rows,
    } = tb;
    let (hl, comma) = (*hl, *comma);
    // a Date column followed by a Time column: combine
    let mut date_col: Option<usize> = None;
    let mut time_col = 0;
    let lname = |i: usize| names[i].to_lowercase();
    if (lname(0).contains("date") || lname(0).contains("datum"))
        && names.len() > 2
        && (lname(1).contains("time") || lname(1).contains("zeit"))
    {
        date_col = Some(0);
        time_col = 1;
    }
    let sample = &rows[0].1[time_col];
    let kind = if text::parse_cell(sample, comma).is_some() {
        let u = units::normalize(if unit_txt[time_col].is_empty() {
            "s"
        } else {
            &unit_txt[time_col]
        });
        let f = match (u.quantity, units::strip(&unit_txt[time_col])) {
            (units::Quantity::Time, _) => u.factor,
            (_, "min") => 60.0,
            (_, "h") => 3600.0,
            _ => {
                return Err(SignalError::file_help(
                    path,
                    Some(hl),
                    format!(
                        "the time column's unit `{}` is not a time unit",
                        unit_txt[time_col]
                    ),
                    "use s, ms, min or h",
                ));
            }
        };
        TimeKind::Relative(f)
    } else if sample.contains('-')
        || sample.matches('.').count() >= 2
        || sample.contains('/')
        || date_col.is_some()
    {
        TimeKind::Absolute
    } else if sample.contains(':') {
        TimeKind::Clock
    } else {
        return Err(SignalError::file_help(
            path,
            Some(rows[0].0),
            format!("`{sample}` in the time column is neither seconds, a date-time nor a clock time"),
            "e.g. 0.1, 2026-03-01 10:00:00.1 or 10:00:00.1",
        ));
    };
    Ok((date_col, time_col, kind))
}

/// Parses the text of a PicoLog CSV.
pub fn parse(path: &Path, content: &str, start_time: Option<f64>, mtime: Option<f64>) -> Result<PressureLog> {
    let tb = read_table(path, content)?;
    let (date_col, time_col, kind) = time_kind(path, &tb)?;
    let Table {
        comma,
        mut names,
        mut unit_txt,
        rows,
        ..
    } = tb;
    let first_data_col = time_col + 1;
    let mut t = Vec::with_capacity(rows.len());
    let mut values: Vec<Vec<f64>> = vec![Vec::with_capacity(rows.len()); names.len() - first_data_col];
    let mtime_day = mtime.map(|m| (m / 86400.0).floor() * 86400.0);
    for (ln, r) in &rows {
        let cell = &r[time_col];
        let ti = match kind {
            TimeKind::Relative(f) => match text::parse_cell(cell, comma) {
                Some(Cell::Num(v)) => v * f,
                _ => {
                    return Err(SignalError::file(
                        path,
                        Some(*ln),
                        format!("time `{cell}` is not a number"),
                    ));
                }
            },
            TimeKind::Absolute => {
                let txt = match date_col {
                    Some(d) => format!("{} {}", r[d], cell),
                    None => cell.clone(),
                };
                crate::time::parse_iso(&txt).map_err(|m| SignalError::file(path, Some(*ln), m))?
            }
            TimeKind::Clock => {
                let day = mtime_day.ok_or_else(|| {
                    SignalError::file(
                        path,
                        Some(*ln),
                        "clock times need a date (the file's modification time is unavailable)",
                    )
                })?;
                let v = crate::time::parse_iso(&format!("1970-01-01 {cell}"))
                    .map_err(|m| SignalError::file(path, Some(*ln), m))?;
                day + v
            }
        };
        t.push(ti);
        for (j, c) in r.iter().enumerate().skip(first_data_col) {
            let v = if c.is_empty() {
                f64::NAN
            } else {
                match text::parse_cell(c, comma) {
                    Some(Cell::Num(x)) => x,
                    Some(_) => f64::NAN,
                    None => {
                        return Err(SignalError::file(
                            path,
                            Some(*ln),
                            format!("column `{}`: `{c}` is not a number", names[j]),
                        ));
                    }
                }
            };
            values[j - first_data_col].push(v);
        }
    }
    // clock times past midnight
    if matches!(kind, TimeKind::Clock) {
        let mut add = 0.0;
        for i in 1..t.len() {
            if t[i] + add < t[i - 1] - 43200.0 {
                add += 86400.0;
            }
            t[i] += add;
        }
    }
    if let Some(i) = (1..t.len()).find(|&i| t[i] < t[i - 1]) {
        return Err(SignalError::file(
            path,
            Some(rows[i].0),
            "the time goes backwards",
        ));
    }
    let absolute = !matches!(kind, TimeKind::Relative(_));
    if !absolute {
        let origin = match (start_time, mtime) {
            (Some(s), _) => s,
            (None, Some(m)) => m - (t[t.len() - 1] - t[0]),
            (None, None) => {
                return Err(SignalError::file_help(
                    path,
                    None,
                    "relative times and no start time",
                    "set `pressure.start_time`",
                ));
            }
        };
        let t0 = t[0];
        for x in t.iter_mut() {
            *x = origin + (*x - t0);
        }
    }
    names.drain(..first_data_col);
    unit_txt.drain(..first_data_col);
    Ok(PressureLog {
        t_unix_s: t,
        names,
        units: unit_txt,
        values,
        absolute_times: absolute,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_seconds_with_units_in_names() {
        let s = "Time (s),p1 (V),p2 (V),g (g)\n0,0.1,0.2,1.0\n0.1,0.11,,1.0\n0.2,0.12,0.22,0.98\n";
        let l = parse(Path::new("p.csv"), s, Some(1000.0), None).unwrap();
        assert_eq!(l.names, vec!["p1", "p2", "g"]);
        assert_eq!(l.units, vec!["V", "V", "g"]);
        assert_eq!(l.t_unix_s, vec![1000.0, 1000.1, 1000.2]);
        assert!(l.values[1][1].is_nan());
    }

    #[test]
    fn absolute_german_semicolon_and_unit_row() {
        let s = "Datum;Zeit;Druck 1\n;;(kPa)\n01.03.2026;10:00:00,0;1,5\n01.03.2026;10:00:00,1;1,6\n";
        let l = parse(Path::new("p.csv"), s, None, None).unwrap();
        assert_eq!(l.names, vec!["Druck 1"]);
        assert_eq!(l.units, vec!["kPa"]);
        assert_eq!(l.t_unix_s[0], 1772359200.0);
        assert!((l.t_unix_s[1] - 1772359200.1).abs() < 1e-6);
        assert_eq!(l.values[0], vec![1.5, 1.6]);
    }

    #[test]
    fn iso_times_and_errors() {
        let s = "Date/Time,Pressure [kPa]\n2026-03-01T10:00:00Z,1\n2026-03-01T10:00:01Z,2\n";
        let l = parse(Path::new("p.csv"), s, None, None).unwrap();
        assert_eq!(l.t_unix_s[1] - l.t_unix_s[0], 1.0);
        let e = parse(Path::new("p.csv"), "Time,p\n0,1\n1,zz\n", Some(0.0), None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3") && e.contains("zz"), "{e}");
        let e = parse(Path::new("p.csv"), "Time,p\n0,1\n1,2,3\n", Some(0.0), None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3"), "{e}");
        assert!(parse(Path::new("p.csv"), "", None, None).is_err());
    }
}
