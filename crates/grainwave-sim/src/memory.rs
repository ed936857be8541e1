//! Memory estimates before a run: a run that would not fit is refused with the estimate and
//! the keys that reduce it, rather than aborting mid-run with an allocation failure.
//!
//! The memory available is the smaller of the kernel's `MemAvailable` (`/proc/meminfo`)
//! and the cgroup v2 limit less its usage (`/sys/fs/cgroup/memory.max`,
//! `memory.current`), or `GRAINWAVE_MEMORY_LIMIT` (bytes, or with a `K`/`M`/`G` suffix)
//! when set. Where none can be read (not Linux), nothing is refused.

/// Bytes a run may allocate, if known.
pub fn available_bytes() -> Option<u64> {
    if let Ok(v) = std::env::var("GRAINWAVE_MEMORY_LIMIT") {
        return parse_bytes(&v);
    }
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok();
    let avail = meminfo.as_deref().and_then(|m| {
        m.lines()
            .find_map(|l| l.strip_prefix("MemAvailable:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
            .map(|kb| kb * 1024)
    });
    let read = |f: &str| {
        std::fs::read_to_string(format!("/sys/fs/cgroup/{f}"))
            .ok()
            .and_then(|s| s.trim().parse::<u64>().ok())
    };
    let cgroup = match (read("memory.max"), read("memory.current")) {
        (Some(max), Some(cur)) => Some(max.saturating_sub(cur)),
        (Some(max), None) => Some(max),
        _ => None,
    };
    match (avail, cgroup) {
        (Some(a), Some(c)) => Some(a.min(c)),
        (a, c) => a.or(c),
    }
}

fn parse_bytes(s: &str) -> Option<u64> {
    let s = s.trim();
    let (num, mul) = match s.chars().last()? {
        'k' | 'K' => (&s[..s.len() - 1], 1u64 << 10),
        'm' | 'M' => (&s[..s.len() - 1], 1 << 20),
        'g' | 'G' => (&s[..s.len() - 1], 1 << 30),
        _ => (s, 1),
    };
    let v: f64 = num.trim().parse().ok()?;
    (v.is_finite() && v >= 0.0).then_some((v * mul as f64) as u64)
}

/// Bytes in human units (`1.50 GiB`).
pub fn human(bytes: f64) -> String {
    const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut v = bytes;
    let mut u = 0;
    while v >= 1024.0 && u + 1 < UNITS.len() {
        v /= 1024.0;
        u += 1;
    }
    format!("{v:.2} {}", UNITS[u])
}

/// A run's estimated peak memory, by part [bytes].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Estimate {
    /// (part, bytes), e.g. ("engine", …), ("time series", …)
    pub parts: Vec<(&'static str, f64)>,
}

impl Estimate {
    /// Adds a part.
    pub fn with(mut self, part: &'static str, bytes: f64) -> Self {
        self.parts.push((part, bytes));
        self
    }

    /// The total [bytes].
    pub fn total(&self) -> f64 {
        self.parts.iter().map(|p| p.1).sum()
    }

    /// `Err(message)` when the total exceeds 90 % of `available`; the message gives the
    /// estimate by part and `reduce`, the keys that make it smaller.
    pub fn check(&self, available: Option<u64>, reduce: &str) -> Result<(), String> {
        let Some(avail) = available else { return Ok(()) };
        let total = self.total();
        if total <= 0.9 * avail as f64 {
            return Ok(());
        }
        let parts: Vec<String> = self
            .parts
            .iter()
            .map(|(p, b)| format!("{p} {}", human(*b)))
            .collect();
        Err(format!(
            "the run needs about {} ({}), more than the {} available: {reduce}",
            human(total),
            parts.join(", "),
            human(avail as f64)
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_estimates_refuse_beyond_the_limit() {
        assert_eq!(parse_bytes("2G"), Some(2 << 30));
        assert_eq!(parse_bytes("512 M"), Some(512 << 20));
        assert_eq!(parse_bytes("1000"), Some(1000));
        assert_eq!(parse_bytes("-1"), None);
        let e = Estimate::default().with("engine", 1e9).with("time series", 3e9);
        assert!(e.check(Some(10 << 30), "x").is_ok());
        let m = e.check(Some(1 << 30), "lower output.frames").unwrap_err();
        assert!(m.contains("3.73 GiB") && m.contains("lower output.frames"), "{m}");
        assert!(e.check(None, "x").is_ok());
    }
}
