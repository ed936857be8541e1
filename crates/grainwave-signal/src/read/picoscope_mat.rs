//! PicoScope MATLAB exports: MAT-file **version 4** (PicoScope 6 User's Guide §6.1.1.1.2).
//!
//! Each variable is a 20-byte header of five i32 — `type` (MOPT: M = 0 little-endian,
//! 1 big-endian; P = 0 double, 1 single, 2 int32, 3 int16, 4 uint16, 5 uint8; T = 0 numeric),
//! `mrows`, `ncols`, `imagf`, `namlen` (with the NUL) — then the name, then the data in
//! column-major order (the real part only is used). PicoScope writes one column vector per
//! channel (`A`, `B`, `C`, `D`) and either `Tstart`, `Tinterval`, `Length` [s] or a time
//! vector `T`. Channels are named `Channel A`, ...; the file has no units, so they take the
//! configured default unit (V unless set). Infinite samples are over-range, as in CSV.
use crate::error::{Result, SignalError};
use crate::record::SensorRecord;
use std::collections::BTreeMap;
use std::path::Path;

/// A numeric MAT v4 variable: rows, columns and the real values (column-major).
#[derive(Debug, Clone, PartialEq)]
pub struct MatVar {
    /// rows
    pub rows: usize,
    /// columns
    pub cols: usize,
    /// real part, column-major
    pub data: Vec<f64>,
}

/// Parses every numeric variable of a MAT v4 file (text and sparse variables are skipped).
pub fn parse_v4(path: &Path, b: &[u8]) -> Result<BTreeMap<String, MatVar>> {
    let err = |m: String| {
        SignalError::file_help(
            path,
            None,
            m,
            "PicoScope .mat exports are MATLAB version 4 files; re-export, or use CSV",
        )
    };
    if b.is_empty() {
        return Err(err("the file is empty".into()));
    }
    if b.len() >= 116 && b.starts_with(b"MATLAB") {
        return Err(err(
            "this is a MAT-file version 5 or later; only version 4 (PicoScope's format) is read".into(),
        ));
    }
    let mut out = BTreeMap::new();
    let mut pos = 0usize;
    while pos < b.len() {
        if b.len() - pos < 20 {
            return Err(err(format!(
                "truncated variable header at byte {pos} ({} bytes left, 20 needed)",
                b.len() - pos
            )));
        }
        let h = &b[pos..pos + 20];
        let le = |i: usize| i32::from_le_bytes([h[i], h[i + 1], h[i + 2], h[i + 3]]);
        let be = |i: usize| i32::from_be_bytes([h[i], h[i + 1], h[i + 2], h[i + 3]]);
        let plausible = |t: i32| (0..=4052).contains(&t) && (t / 100) % 10 == 0 && (t / 10) % 10 <= 5;
        let (get, mopt): (&dyn Fn(usize) -> i32, i32) = if plausible(le(0)) && le(0) / 1000 == 0 {
            (&le, le(0))
        } else if plausible(be(0)) && be(0) / 1000 == 1 {
            (&be, be(0))
        } else {
            return Err(err(format!(
                "byte {pos}: `{}` is not a MAT v4 variable type",
                le(0)
            )));
        };
        let (rows, cols, imagf, namlen) = (get(4), get(8), get(12), get(16));
        if rows < 0 || cols < 0 || !(0..=1).contains(&imagf) || !(1..=4096).contains(&namlen) {
            return Err(err(format!("byte {pos}: corrupt variable header")));
        }
        let (rows, cols, namlen) = (rows as usize, cols as usize, namlen as usize);
        let p = (mopt / 10) % 10;
        let kind = mopt % 10;
        let size = match p {
            0 => 8,
            1 | 2 => 4,
            3 | 4 => 2,
            _ => 1,
        };
        pos += 20;
        if b.len() - pos < namlen {
            return Err(err("truncated variable name".into()));
        }
        let name_bytes = &b[pos..pos + namlen];
        let name: String = name_bytes
            .iter()
            .take_while(|&&c| c != 0)
            .map(|&c| c as char)
            .collect();
        pos += namlen;
        let count = rows
            .checked_mul(cols)
            .and_then(|n| n.checked_mul(size))
            .ok_or_else(|| err(format!("variable `{name}` is too large")))?;
        let total = count * (1 + imagf as usize);
        if b.len() - pos < total {
            return Err(err(format!(
                "variable `{name}` is truncated: {total} data bytes needed, {} left",
                b.len() - pos
            )));
        }
        let d = &b[pos..pos + count];
        pos += total;
        if kind != 0 {
            continue; // text or sparse: not needed
        }
        let big = mopt / 1000 == 1;
        let data: Vec<f64> = match p {
            0 => d
                .chunks_exact(8)
                .map(|c| {
                    let a: [u8; 8] = c.try_into().unwrap_or([0; 8]);
                    if big {
                        f64::from_be_bytes(a)
                    } else {
                        f64::from_le_bytes(a)
                    }
                })
                .collect(),
            1 => d
                .chunks_exact(4)
                .map(|c| {
                    let a: [u8; 4] = c.try_into().unwrap_or([0; 4]);
                    (if big {
                        f32::from_be_bytes(a)
                    } else {
                        f32::from_le_bytes(a)
                    }) as f64
                })
                .collect(),
            2 => d
                .chunks_exact(4)
                .map(|c| {
                    let a: [u8; 4] = c.try_into().unwrap_or([0; 4]);
                    (if big {
                        i32::from_be_bytes(a)
                    } else {
                        i32::from_le_bytes(a)
                    }) as f64
                })
                .collect(),
            3 => d
                .chunks_exact(2)
                .map(|c| {
                    let a = [c[0], c[1]];
                    (if big {
                        i16::from_be_bytes(a)
                    } else {
                        i16::from_le_bytes(a)
                    }) as f64
                })
                .collect(),
            4 => d
                .chunks_exact(2)
                .map(|c| {
                    let a = [c[0], c[1]];
                    (if big {
                        u16::from_be_bytes(a)
                    } else {
                        u16::from_le_bytes(a)
                    }) as f64
                })
                .collect(),
            _ => d.iter().map(|&c| c as f64).collect(),
        };
        out.insert(name, MatVar { rows, cols, data });
    }
    Ok(out)
}

/// Reads a PicoScope `.mat` export.
pub fn read(path: &Path, bytes: &[u8], default_unit: &str) -> Result<SensorRecord> {
    let vars = parse_v4(path, bytes)?;
    let flat: BTreeMap<String, Vec<f64>> = vars.into_iter().map(|(k, v)| (k, v.data)).collect();
    from_picoscope_vars(path, &flat, default_unit)
}

/// Builds a record from PicoScope-style variables: channels `A`..`H`, and `Tstart`,
/// `Tinterval` (and optionally `Length`) or a time vector `T`, in seconds. Also used for
/// NPZ files written with the same names.
pub fn from_picoscope_vars(
    path: &Path,
    vars: &BTreeMap<String, Vec<f64>>,
    default_unit: &str,
) -> Result<SensorRecord> {
    let err = |m: String| {
        SignalError::file_help(
            path,
            None,
            m,
            "expected channel variables A, B, ... and Tstart + Tinterval (+ Length) or T, in seconds",
        )
    };
    let letters: Vec<&String> = vars
        .keys()
        .filter(|k| k.len() == 1 && k.chars().all(|c| c.is_ascii_uppercase()) && k.as_str() != "T")
        .collect();
    if letters.is_empty() {
        return Err(err(format!(
            "no channel variables (found: {})",
            vars.keys().cloned().collect::<Vec<_>>().join(", ")
        )));
    }
    let n = vars[letters[0]].len();
    let scalar = |k: &str| vars.get(k).and_then(|v| (v.len() == 1).then(|| v[0]));
    let (t0, dt) = if let (Some(t0), Some(dt)) = (scalar("Tstart"), scalar("Tinterval")) {
        if let Some(len) = scalar("Length")
            && len.round() as usize != n
        {
            return Err(err(format!(
                "Length = {len} but channel {} has {n} samples",
                letters[0]
            )));
        }
        (t0, dt)
    } else if let Some(t) = vars.get("T") {
        if t.len() != n || n < 2 {
            return Err(err(format!("T has {} values, the channels {n}", t.len())));
        }
        (t[0], (t[n - 1] - t[0]) / (n - 1) as f64)
    } else {
        return Err(err("no time base (Tstart and Tinterval, or T)".into()));
    };
    if !(dt.is_finite() && dt > 0.0 && t0.is_finite()) {
        return Err(err(format!("sample interval Tinterval = {dt} s is not positive")));
    }
    let mut channels = Vec::new();
    let mut names = Vec::new();
    let mut over = Vec::new();
    for l in &letters {
        let mut v = vars[*l].clone();
        if v.len() != n {
            return Err(err(format!(
                "channel {l} has {} samples, channel {} {n}",
                v.len(),
                letters[0]
            )));
        }
        if v.iter().any(|x| x.is_nan()) {
            return Err(err(format!("channel {l} contains NaN samples")));
        }
        let rail = v
            .iter()
            .filter(|x| x.is_finite())
            .fold(0.0f64, |a, x| a.max(x.abs()));
        let mut count = 0;
        for x in v.iter_mut().filter(|x| x.is_infinite()) {
            *x = rail.copysign(*x);
            count += 1;
        }
        over.push(count);
        channels.push(v);
        names.push(format!("Channel {l}"));
    }
    let unit = super::units::normalize(default_unit);
    if unit.factor != 1.0 {
        for c in channels.iter_mut() {
            for x in c.iter_mut() {
                *x *= unit.factor;
            }
        }
    }
    let k = channels.len();
    let n_pre = ((-t0 / dt).round().max(0.0) as usize).min(n);
    let rec = SensorRecord {
        t_s: (0..n).map(|i| t0 + i as f64 * dt).collect(),
        channels,
        channel_names: names,
        units: vec![unit.unit; k],
        dt_s: dt,
        n_pretrigger: n_pre,
        sensor_positions_m: vec![],
        start_unix_s: None,
        start_simulated_s: None,
        over_range: over,
    };
    rec.validate().map_err(err)?;
    Ok(rec)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(out: &mut Vec<u8>, big: bool, p: i32, name: &str, vals: &[f64]) {
        let ty = if big { 1000 } else { 0 } + p * 10;
        let put = |o: &mut Vec<u8>, v: i32| {
            o.extend_from_slice(&if big { v.to_be_bytes() } else { v.to_le_bytes() })
        };
        put(out, ty);
        put(out, vals.len() as i32);
        put(out, 1);
        put(out, 0);
        put(out, name.len() as i32 + 1);
        out.extend_from_slice(name.as_bytes());
        out.push(0);
        for &v in vals {
            match p {
                0 => out.extend_from_slice(&if big { v.to_be_bytes() } else { v.to_le_bytes() }),
                _ => out.extend_from_slice(&if big {
                    (v as f32).to_be_bytes()
                } else {
                    (v as f32).to_le_bytes()
                }),
            }
        }
    }

    #[test]
    fn both_byte_orders_and_single_precision() {
        for big in [false, true] {
            let mut b = Vec::new();
            var(&mut b, big, 1, "A", &[0.0, 0.5, f64::INFINITY, 0.25]);
            var(&mut b, big, 0, "Tstart", &[-2e-6]);
            var(&mut b, big, 0, "Tinterval", &[1e-6]);
            var(&mut b, big, 0, "Length", &[4.0]);
            let r = read(Path::new("x.mat"), &b, "V").unwrap();
            assert_eq!(r.channels[0], vec![0.0, 0.5, 0.5, 0.25]);
            assert_eq!(r.over_range, vec![1]);
            assert_eq!(r.n_pretrigger, 2);
            assert_eq!(r.channel_names, vec!["Channel A"]);
            let e = read(Path::new("x.mat"), &b[..b.len() - 3], "V")
                .unwrap_err()
                .to_string();
            assert!(e.contains("x.mat") && e.contains("truncated"), "{e}");
        }
    }

    #[test]
    fn missing_time_base_is_reported() {
        let mut b = Vec::new();
        var(&mut b, false, 0, "A", &[1.0, 2.0]);
        let e = read(Path::new("y.mat"), &b, "V").unwrap_err().to_string();
        assert!(e.contains("time base"), "{e}");
        assert!(read(Path::new("y.mat"), b"", "V").is_err());
    }
}
