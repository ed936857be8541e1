//! PicoScope 6/7 text exports (`.csv`, `.txt`): a name row, a unit row, usually a blank
//! line, then one row per sample with the time relative to the trigger first.
//!
//! Accepted (header-driven, nothing assumed about the locale):
//! - delimiters comma, semicolon or tab (sniffed from the name row), LF, CRLF, trailing
//!   delimiters; UTF-8 with or without BOM, or Latin-1;
//! - decimal point, or decimal comma when the delimiter is `;` or tab (or in double quotes);
//! - time units s, ms, µs/us, ns; channel units V, mV, µV (scaled to V), m/s², g, or any
//!   other unit kept as written; units from the unit row or from `Name (unit)` headers;
//! - `∞` / `-∞` (and `inf`) for over-range samples: counted per channel in
//!   [`SensorRecord::over_range`] and replaced by the channel's largest finite magnitude.
//!
//! The sample interval is the mean spacing of the time column (which must be uniform to
//! 1 % of a sample); the pre-trigger count is the number of samples before t = 0.
use super::text::{self, Cell};
use super::units::{self, Quantity};
use crate::error::{Result, SignalError};
use crate::record::SensorRecord;
use std::borrow::Cow;
use std::path::Path;

/// Gives a row closure the higher-ranked signature the borrow checker needs.
fn row_fn<F>(f: F) -> F
where
    F: for<'a> FnMut(usize, &'a str, &mut Vec<Cow<'a, str>>) -> Result<()>,
{
    f
}

/// Reads a PicoScope text export. `default_unit` is used for channels without a unit.
pub fn read(path: &Path, bytes: &[u8], default_unit: &str) -> Result<SensorRecord> {
    if let Some(at) = text::binary_byte(bytes) {
        return Err(SignalError::file_help(
            path,
            None,
            format!(
                "this is not a PicoScope text export: the file holds binary data (byte 0x{:02X} at offset {at})",
                bytes[at]
            ),
            "a PicoScope text export (.csv/.txt) is a name row (Time,Channel A,...), a unit row ((ms),(V),...) and one row of numbers per sample; MATLAB exports need the .mat extension",
        ));
    }
    let content = text::decode(bytes);
    parse(path, &content, default_unit)
}

/// The name row and the optional unit row of a PicoScope export.
struct Header<'a> {
    /// line of the name row
    name_line: usize,
    /// the delimiter sniffed from the name row
    delim: char,
    /// decimal comma allowed (the delimiter is not `,`)
    comma_decimal: bool,
    /// column names
    names: Vec<String>,
    /// unit of each column as written (empty when none)
    unit_texts: Vec<String>,
    /// the first data row when there is no unit row
    pending: Option<(usize, &'a str)>,
}

/// Reads the name row and the unit row (optional: units may sit in the names as
/// `Time (ms)`) from `lines`, leaving it at the first data row (or past it, in `pending`).
fn read_header<'a>(path: &Path, lines: &mut impl Iterator<Item = (usize, &'a str)>) -> Result<Header<'a>> {
    // name row: first non-empty line
    let (name_line, names_row) = loop {
        match lines.next() {
            Some((_, l)) if l.trim().is_empty() => continue,
            Some(x) => break x,
            None => {
                return Err(SignalError::file_help(
                    path,
                    None,
                    "the file is empty",
                    "a PicoScope export starts with a name row (Time,Channel A,...) and a unit row ((ms),(mV),...)",
                ));
            }
        }
    };
    let delim = text::sniff_delimiter(names_row);
    let comma_decimal = delim != ',';
    let mut cells = Vec::new();
    text::split(names_row, delim, &mut cells);
    let names: Vec<String> = cells.iter().map(|c| c.trim().to_string()).collect();
    if names.len() < 2 {
        return Err(SignalError::file_help(
            path,
            Some(name_line),
            format!(
                "the name row has {} column(s); a time column and at least one channel are needed",
                names.len()
            ),
            "expected e.g. `Time,Channel A,Channel B`",
        ));
    }
    if text::parse_cell(&names[0], comma_decimal).is_some() {
        return Err(SignalError::file_help(
            path,
            Some(name_line),
            "the first row holds numbers, not column names",
            "a PicoScope export starts with a name row and a unit row; the units tell the time scale",
        ));
    }
    let mut pending: Option<(usize, &str)> = None;
    let mut unit_texts: Vec<String> = names
        .iter()
        .map(|n| units::from_name(n).unwrap_or("").to_string())
        .collect();
    for (ln, l) in lines.by_ref() {
        if l.trim().is_empty() {
            continue;
        }
        text::split(l, delim, &mut cells);
        let looks_numeric = cells
            .first()
            .is_some_and(|c| text::parse_cell(c, comma_decimal).is_some());
        if looks_numeric {
            pending = Some((ln, l));
        } else {
            if cells.len() != names.len() {
                return Err(SignalError::file_help(
                    path,
                    Some(ln),
                    format!(
                        "the unit row has {} cells, the name row {}: not a PicoScope export as written",
                        cells.len(),
                        names.len()
                    ),
                    "a PicoScope export's second row gives one unit per column of the first, e.g. `Time,Channel A` then `(ms),(V)`",
                ));
            }
            for (u, c) in unit_texts.iter_mut().zip(cells.iter()) {
                if !c.is_empty() {
                    *u = c.to_string();
                }
            }
        }
        break;
    }
    Ok(Header {
        name_line,
        delim,
        comma_decimal,
        names,
        unit_texts,
        pending,
    })
}

/// The unit of the time column: an error for a spectrum or a unit that is not a time.
fn time_unit(path: &Path, name_line: usize, unit_text: &str) -> Result<units::Unit> {
    let time_unit = units::normalize(unit_text);
    match time_unit.quantity {
        Quantity::Time => {}
        Quantity::Frequency => {
            return Err(SignalError::file_help(
                path,
                Some(name_line + 1),
                format!("the first column is in `{unit_text}`: this is a spectrum, not a time record"),
                "export the time-domain view from PicoScope",
            ));
        }
        _ => {
            return Err(SignalError::file_help(
                path,
                Some(name_line + 1),
                format!("the first column's unit `{unit_text}` is not a time unit"),
                "the unit row must give the time unit, e.g. (s), (ms), (µs) or (ns)",
            ));
        }
    }
    Ok(time_unit)
}

/// Replaces the over-range samples of each channel by the channel's largest finite
/// magnitude, with the sign of the marker; returns the count per channel.
fn fill_over_range(
    path: &Path,
    names: &[String],
    ch: &mut [Vec<f64>],
    over: &[Vec<(usize, bool)>],
    n: usize,
) -> Result<Vec<usize>> {
    let k = ch.len();
    let err = |line: Option<usize>, m: String| SignalError::file(path, line, m);
    let mut over_count = vec![0; k];
    for j in 0..k {
        if over[j].is_empty() {
            continue;
        }
        let mut finite = vec![true; n];
        for &(i, _) in &over[j] {
            finite[i] = false;
        }
        let rail = (0..n)
            .filter(|&i| finite[i])
            .map(|i| ch[j][i].abs())
            .fold(0.0f64, f64::max);
        if rail == 0.0 {
            return Err(err(
                None,
                format!("channel `{}` is over range in every sample", names[j + 1]),
            ));
        }
        for &(i, pos) in &over[j] {
            ch[j][i] = if pos { rail } else { -rail };
        }
        over_count[j] = over[j].len();
    }
    Ok(over_count)
}

/// Parses the text of a PicoScope export (`path` is used in messages).
pub fn parse(path: &Path, content: &str, default_unit: &str) -> Result<SensorRecord> {
    let mut lines = content.lines().enumerate().map(|(i, l)| (i + 1, l));
    let err = |line: Option<usize>, m: String| SignalError::file(path, line, m);
    let Header {
        name_line,
        delim,
        comma_decimal,
        names,
        unit_texts,
        pending,
    } = read_header(path, &mut lines)?;
    let mut cells = Vec::new();
    let time_unit = time_unit(path, name_line, &unit_texts[0])?;
    let k = names.len() - 1;
    let chan_units: Vec<units::Unit> = unit_texts[1..]
        .iter()
        .map(|u| units::normalize(if u.is_empty() { default_unit } else { u }))
        .collect();
    let mut t = Vec::with_capacity(content.len() / (8 * (k + 1)).max(1));
    let mut ch: Vec<Vec<f64>> = (0..k).map(|_| Vec::with_capacity(t.capacity())).collect();
    let mut over: Vec<Vec<(usize, bool)>> = vec![Vec::new(); k];
    let mut line_of: Vec<u32> = Vec::with_capacity(t.capacity());
    let mut handle = row_fn(|ln: usize, l: &str, cells: &mut Vec<Cow<str>>| -> Result<()> {
        text::split(l, delim, cells);
        if cells.len() != k + 1 {
            return Err(SignalError::file_help(
                path,
                Some(ln),
                format!(
                    "{} cells, the header has {} columns ({})",
                    cells.len(),
                    k + 1,
                    names.join(", ")
                ),
                if delim == ',' && cells.len() > k + 1 {
                    "a decimal comma in a comma-separated file is ambiguous: export with tabs or semicolons"
                } else {
                    "every data row needs one value per header column"
                },
            ));
        }
        line_of.push(ln as u32);
        for (j, c) in cells.iter().enumerate() {
            let v = text::parse_cell(c, comma_decimal).ok_or_else(|| {
                SignalError::file(
                    path,
                    Some(ln),
                    format!("column `{}`: `{c}` is not a number", names[j]),
                )
            })?;
            match (j, v) {
                (0, Cell::Num(x)) => t.push(x * time_unit.factor),
                (0, _) => return Err(err(Some(ln), "the time value is infinite".to_string())),
                (_, Cell::Num(x)) => ch[j - 1].push(x * chan_units[j - 1].factor),
                (_, over_range) => {
                    over[j - 1].push((ch[j - 1].len(), over_range == Cell::PosOver));
                    ch[j - 1].push(0.0);
                }
            }
        }
        Ok(())
    });
    if let Some((ln, l)) = pending {
        handle(ln, l, &mut cells)?;
    }
    let mut last_line = name_line;
    for (ln, l) in lines {
        last_line = ln;
        if l.trim().is_empty() {
            continue;
        }
        handle(ln, l, &mut cells)?;
    }
    let n = t.len();
    if n < 2 {
        return Err(SignalError::file_help(
            path,
            Some(last_line),
            format!("{n} data rows; at least 2 are needed"),
            "the file may be truncated or hold only the header",
        ));
    }
    let over_count = fill_over_range(path, &names, &mut ch, &over, n)?;
    check_time_column(path, &t, &line_of)?;
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    let n_pre = ((-t[0] / dt).round().max(0.0) as usize).min(n);
    let mut rec = SensorRecord {
        t_s: t,
        channels: ch,
        channel_names: names[1..].to_vec(),
        units: chan_units.iter().map(|u| u.unit.clone()).collect(),
        dt_s: dt,
        n_pretrigger: n_pre,
        sensor_positions_m: vec![],
        start_unix_s: None,
        start_simulated_s: None,
        over_range: over_count,
    };
    rec.validate().map_err(|m| err(None, m))?;
    rec.start_unix_s = None;
    Ok(rec)
}

/// Checks that the time column increases uniformly, and names the row that breaks it: a row
/// out of order (the time goes back, or jumps ahead and back), a repeated row, or a gap.
///
/// Rows are compared with their neighbours through the median spacing, so one bad row is
/// blamed where it is, not where the mean spacing of the whole column first drifts by 1 %.
fn check_time_column(path: &Path, t: &[f64], line_of: &[u32]) -> Result<()> {
    let n = t.len();
    let line = |i: usize| line_of[i] as usize;
    let help = "export one capture per file, with the rows in time order and no gaps or repeated rows";
    // 1. the time must increase from row to row
    if let Some(i) = (1..n).find(|&i| t[i] <= t[i - 1]) {
        // blame the row that does not fit its neighbours: i − 1 when it jumped ahead
        let bad = if i >= 2 && t[i] > t[i - 2] { i - 1 } else { i };
        let msg = if t[i] == t[i - 1] {
            format!(
                "the time {:e} s repeats (lines {} and {})",
                t[i],
                line(i - 1),
                line(i)
            )
        } else {
            // where the row belongs among the others (in order when only this row is not)
            let rest: Vec<usize> = (0..n).filter(|&j| j != bad).collect();
            let place = match rest.partition_point(|&j| t[j] < t[bad]) {
                0 => "before the first row".to_string(),
                k if k == rest.len() => format!("after line {}", line(rest[k - 1])),
                k => format!("between lines {} and {}", line(rest[k - 1]), line(rest[k])),
            };
            format!(
                "the rows are out of order: the time {:e} s of line {} is not between its neighbours' (its place is {place})",
                t[bad],
                line(bad)
            )
        };
        return Err(SignalError::file_help(path, Some(line(bad)), msg, help));
    }
    // 2. every spacing near the median spacing (gaps, uneven rows); 5 % tolerates the
    //    rounding that the uniform-axis check below (1 % of a sample per row) allows
    //    between two rows
    let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let mid = d.len() / 2;
    let median = *d.select_nth_unstable_by(mid, f64::total_cmp).1;
    for i in 1..n {
        let step = t[i] - t[i - 1];
        if (step - median).abs() > 0.05 * median + 5e-12 {
            return Err(SignalError::file_help(
                path,
                Some(line(i)),
                format!(
                    "the time column is not uniformly sampled: {step:.6e} s from line {} to line {}, the other rows {median:.6e} s apart",
                    line(i - 1),
                    line(i)
                ),
                help,
            ));
        }
    }
    // 3. no slow drift: every time within 1 % of a sample of the uniform axis
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    for (i, &ti) in t.iter().enumerate() {
        let expect = t[0] + i as f64 * dt;
        if (ti - expect).abs() > 0.01 * dt + 1e-12 {
            return Err(SignalError::file_help(
                path,
                Some(line(i)),
                format!(
                    "the time column is not uniformly sampled: {ti:e} s, {expect:e} s expected for dt = {dt:e} s"
                ),
                help,
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> &'static Path {
        Path::new("x.csv")
    }

    #[test]
    fn english_comma_file() {
        let r = parse(
            p(),
            "Time,Channel A,Channel B\n(ms),(mV),(V)\n\n-0.002,1,0.5\n-0.001,2,0.25\n0,3,0\n0.001,4,-0.25\n",
            "V",
        )
        .unwrap();
        assert_eq!(r.len(), 4);
        assert!((r.dt_s - 1e-6).abs() < 1e-18);
        assert_eq!(r.n_pretrigger, 2);
        assert_eq!(r.units, vec!["V", "V"]);
        assert!((r.channels[0][2] - 3e-3).abs() < 1e-15);
        assert_eq!(r.channels[1][3], -0.25);
    }

    #[test]
    fn german_semicolon_decimal_comma_and_over_range() {
        let s = "Zeit;Kanal A;Kanal B\r\n(µs);(V);(V)\r\n\r\n-1,0;0,5;∞\r\n0,0;1,5;-∞\r\n1,0;-0,5;0,25\r\n";
        let r = parse(p(), s, "V").unwrap();
        assert_eq!(r.channel_names, vec!["Kanal A", "Kanal B"]);
        assert!((r.dt_s - 1e-6).abs() < 1e-18);
        assert_eq!(r.channels[0], vec![0.5, 1.5, -0.5]);
        assert_eq!(r.channels[1], vec![0.25, -0.25, 0.25]);
        assert_eq!(r.over_range, vec![0, 2]);
    }

    #[test]
    fn bad_files_name_file_and_line() {
        let e = parse(p(), "", "V").unwrap_err().to_string();
        assert!(e.contains("x.csv") && e.contains("empty"), "{e}");
        let e = parse(p(), "Time,A\n(ms),(V)\n\n0,1\n0.001,abc\n", "V")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 5") && e.contains("abc"), "{e}");
        let e = parse(p(), "Time,A,B\n(ms),(V),(V)\n\n0,1,2\n0.001,1\n", "V")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 5") && e.contains("2 cells"), "{e}");
        let e = parse(p(), "Time,A\n(ms),(V)\n\n0,1\n", "V")
            .unwrap_err()
            .to_string();
        assert!(e.contains("1 data rows"), "{e}");
        let e = parse(p(), "Frequency,A\n(kHz),(dBV)\n\n0,1\n1,2\n", "V")
            .unwrap_err()
            .to_string();
        assert!(e.contains("spectrum"), "{e}");
        let e = parse(p(), "Time,A\n(ms),(V)\n\n0,1\n0.001,1\n0.005,1\n", "V")
            .unwrap_err()
            .to_string();
        assert!(e.contains("uniform"), "{e}");
    }

    /// A 300-row export in µs (row k, at line k + 4, holds k µs), changed by `f`.
    fn rows(f: impl FnOnce(&mut Vec<String>)) -> String {
        let mut r: Vec<String> = (0..300).map(|k| format!("{k},{}", k % 7)).collect();
        f(&mut r);
        format!("Time,A\n(us),(V)\n\n{}\n", r.join("\n"))
    }

    fn error_of(text: &str) -> String {
        parse(p(), text, "V").unwrap_err().to_string()
    }

    #[test]
    fn a_row_out_of_order_is_blamed_where_it_is() {
        parse(p(), &rows(|_| {}), "V").unwrap();
        // the row of line 201 moved to the end of the file
        let e = error_of(&rows(|r| {
            let x = r.remove(197);
            r.push(x);
        }));
        assert!(
            e.contains("line 303") && e.contains("out of order") && e.contains("between lines 200 and 201"),
            "{e}"
        );
        // lines 201 and 202 swapped
        let e = error_of(&rows(|r| r.swap(197, 198)));
        assert!(e.contains("line 201") && e.contains("out of order"), "{e}");
        // line 201 holds a time from further on, or from earlier
        let e = error_of(&rows(|r| r[197] = "250,0".into()));
        assert!(e.contains("line 201") && e.contains("out of order"), "{e}");
        let e = error_of(&rows(|r| r[197] = "50,0".into()));
        assert!(e.contains("line 201") && e.contains("out of order"), "{e}");
        // a repeated row
        let e = error_of(&rows(|r| r.insert(198, r[197].clone())));
        assert!(e.contains("repeats (lines 201 and 202)"), "{e}");
    }

    #[test]
    fn a_missing_row_is_blamed_where_it_is() {
        let e = error_of(&rows(|r| {
            r.remove(197);
        }));
        assert!(
            e.contains("line 201") && e.contains("from line 200 to line 201") && e.contains("uniformly"),
            "{e}"
        );
    }

    #[test]
    fn binary_data_is_not_a_picoscope_export() {
        // deterministic junk bytes with commas and line ends among them
        let mut x: u32 = 12345;
        let junk: Vec<u8> = (0..4000)
            .map(|i| {
                x = x.wrapping_mul(1_103_515_245).wrapping_add(12345);
                match i % 37 {
                    5 | 17 => b',',
                    30 => b'\n',
                    _ => (x >> 16) as u8,
                }
            })
            .collect();
        let e = read(p(), &junk, "V").unwrap_err().to_string();
        assert!(
            e.contains("not a PicoScope text export") && e.contains("binary"),
            "{e}"
        );
        let e = read(p(), b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR", "V")
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.csv") && e.contains("byte 0x1A at offset 6"), "{e}");
        // text that is not an export either
        let e = error_of("Time,A,B\nsome,words\n");
        assert!(
            e.contains("line 2") && e.contains("not a PicoScope export"),
            "{e}"
        );
    }

    #[test]
    fn units_in_names_without_unit_row() {
        let r = parse(p(), "Time (s),Sensor (m/s^2)\n0,1\n0.5,2\n1,3\n", "V").unwrap();
        assert_eq!(r.units, vec!["m/s^2"]);
        assert_eq!(r.dt_s, 0.5);
    }
}
