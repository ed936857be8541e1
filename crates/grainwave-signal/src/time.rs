//! Absolute times: ISO 8601 / RFC 3339 text ⇄ seconds since 1970-01-01 UTC, without a
//! date library (proleptic Gregorian calendar, no leap seconds); [`TimeSpec`], a point in
//! time as tof.toml gives it.
use serde::{Deserialize, Serialize};

/// Days since 1970-01-01 of a civil date (Howard Hinnant's algorithm).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146097 + doe - 719468
}

fn civil_from_days(z: i64) -> (i64, i64, i64) {
    let z = z + 719468;
    let era = z.div_euclid(146097);
    let doe = z - era * 146097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (if m <= 2 { y + 1 } else { y }, m, d)
}

/// Parses `YYYY-MM-DD[(T| )HH:MM[:SS[.fff]]][Z|±HH:MM]` (UTC when no offset is given),
/// also `DD.MM.YYYY HH:MM:SS` (German locale exports).
pub fn parse_iso(text: &str) -> Result<f64, String> {
    let s = text.trim();
    let bad =
        || format!("`{s}` is not a date-time (expected e.g. 2026-03-01T10:00:00Z or 01.03.2026 10:00:00)");
    let (date, rest) = match s.find(['T', ' ', 't']) {
        Some(i) => (&s[..i], s[i + 1..].trim()),
        None => (s, ""),
    };
    let parts: Vec<&str> = if date.contains('-') {
        date.split('-').collect()
    } else {
        let mut p: Vec<&str> = date.split(['.', '/']).collect();
        p.reverse();
        p
    };
    if parts.len() != 3 {
        return Err(bad());
    }
    let num = |x: &str| x.parse::<i64>().map_err(|_| bad());
    let (y, mo, d) = (num(parts[0])?, num(parts[1])?, num(parts[2])?);
    if !(1..=12).contains(&mo) || !(1..=31).contains(&d) {
        return Err(bad());
    }
    let mut secs = days_from_civil(y, mo, d) as f64 * 86400.0;
    if rest.is_empty() {
        return Ok(secs);
    }
    let (clock, offset) = if let Some(r) = rest.strip_suffix(['Z', 'z']) {
        (r, 0.0)
    } else if let Some(i) = rest.rfind(['+', '-']).filter(|&i| i >= 5) {
        let (c, o) = rest.split_at(i);
        let sign = if o.starts_with('-') { -1.0 } else { 1.0 };
        let o = &o[1..];
        let (oh, om) = match o.split_once(':') {
            Some((h, m)) => (h, m),
            None if o.len() == 4 => o.split_at(2),
            None => (o, "0"),
        };
        (c, sign * (num(oh)? as f64 * 3600.0 + num(om)? as f64 * 60.0))
    } else {
        (rest, 0.0)
    };
    let hms: Vec<&str> = clock.trim().split(':').collect();
    if hms.len() < 2 || hms.len() > 3 {
        return Err(bad());
    }
    let h = num(hms[0])?;
    let mi = num(hms[1])?;
    let sec: f64 = match hms.get(2) {
        Some(x) => x.replace(',', ".").parse().map_err(|_| bad())?,
        None => 0.0,
    };
    if !(0..=24).contains(&h) || !(0..60).contains(&mi) || !(0.0..61.0).contains(&sec) {
        return Err(bad());
    }
    secs += h as f64 * 3600.0 + mi as f64 * 60.0 + sec - offset;
    Ok(secs)
}

/// Formats seconds since 1970 as `YYYY-MM-DDTHH:MM:SS.ffffffZ` (microseconds, UTC).
pub fn format_iso(unix_s: f64) -> String {
    let micros = (unix_s * 1e6).round() as i64;
    let secs = micros.div_euclid(1_000_000);
    let frac = micros.rem_euclid(1_000_000);
    let days = secs.div_euclid(86400);
    let sod = secs.rem_euclid(86400);
    let (y, m, d) = civil_from_days(days);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}.{frac:06}Z",
        sod / 3600,
        (sod / 60) % 60,
        sod % 60
    )
}

/// A point in time in `[select]`: seconds since 1970 (number) or an ISO 8601 date-time
/// (TOML date-time or string, UTC unless an offset is given).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum TimeSpec {
    /// seconds since 1970-01-01 UTC
    Unix(f64),
    /// a TOML date-time
    Toml(toml::value::Datetime),
    /// an ISO 8601 string
    Text(String),
}

impl TimeSpec {
    /// Seconds since 1970 UTC.
    pub fn unix_s(&self) -> std::result::Result<f64, String> {
        match self {
            TimeSpec::Unix(v) => Ok(*v),
            TimeSpec::Toml(d) => parse_iso(&d.to_string()),
            TimeSpec::Text(s) => parse_iso(s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roundtrip_and_offsets() {
        assert_eq!(parse_iso("1970-01-01T00:00:00Z").unwrap(), 0.0);
        assert_eq!(parse_iso("2026-03-01T10:00:00Z").unwrap(), 1772359200.0);
        assert_eq!(parse_iso("2026-03-01 11:00:00+01:00").unwrap(), 1772359200.0);
        assert_eq!(parse_iso("01.03.2026 10:00:00").unwrap(), 1772359200.0);
        assert_eq!(parse_iso("2026-03-01T10:00:00.25").unwrap(), 1772359200.25);
        assert_eq!(format_iso(1772359200.25), "2026-03-01T10:00:00.250000Z");
        assert_eq!(format_iso(-0.5), "1969-12-31T23:59:59.500000Z");
        for t in [0.0, 951782400.0, 4102444800.123456] {
            assert!((parse_iso(&format_iso(t)).unwrap() - t).abs() < 1e-6);
        }
        assert!(parse_iso("yesterday").is_err());
        assert!(parse_iso("2026-13-01").is_err());
    }
}
