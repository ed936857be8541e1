//! Units written in file headers (`(ms)`, `(mV)`, `[m/s²]`, `Pressure (kPa)`), normalised to
//! SI with a scale factor.

/// What a unit measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// time, normalised to s
    Time,
    /// frequency (a spectrum export, not a time record)
    Frequency,
    /// voltage, normalised to V
    Voltage,
    /// acceleration, normalised to m/s^2
    Acceleration,
    /// anything else, kept as written (factor 1)
    Other,
}

/// A unit after normalisation: multiply values by `factor` to get them in `unit`.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    /// canonical unit (`s`, `V`, `m/s^2`, or the text as written)
    pub unit: String,
    /// factor from the written unit to `unit`
    pub factor: f64,
    /// the quantity
    pub quantity: Quantity,
}

/// Strips `()`, `[]`, spaces and a BOM around a unit.
pub fn strip(text: &str) -> &str {
    text.trim()
        .trim_start_matches('\u{feff}')
        .trim_start_matches(['(', '['])
        .trim_end_matches([')', ']'])
        .trim()
}

/// The unit in parentheses or brackets at the end of a column name, e.g. `Druck 1 (kPa)`.
pub fn from_name(name: &str) -> Option<&str> {
    let t = name.trim();
    let (open, close) = if t.ends_with(')') {
        ('(', ')')
    } else if t.ends_with(']') {
        ('[', ']')
    } else {
        return None;
    };
    let i = t.rfind(open)?;
    let u = t[i + 1..t.len() - close.len_utf8()].trim();
    (!u.is_empty()).then_some(u)
}

/// Normalises a written unit. Accepts µ as U+00B5 or U+03BC or `u`.
pub fn normalize(text: &str) -> Unit {
    let raw = strip(text);
    let u = raw.replace(['\u{3bc}', '\u{b5}'], "u");
    let (unit, factor, quantity) = match u.as_str() {
        "s" | "sec" => ("s", 1.0, Quantity::Time),
        "ms" => ("s", 1e-3, Quantity::Time),
        "us" => ("s", 1e-6, Quantity::Time),
        "ns" => ("s", 1e-9, Quantity::Time),
        "ps" => ("s", 1e-12, Quantity::Time),
        "Hz" | "kHz" | "MHz" | "GHz" => ("Hz", 1.0, Quantity::Frequency),
        "V" => ("V", 1.0, Quantity::Voltage),
        "mV" => ("V", 1e-3, Quantity::Voltage),
        "uV" => ("V", 1e-6, Quantity::Voltage),
        "kV" => ("V", 1e3, Quantity::Voltage),
        "m/s^2" | "m/s²" | "m/s2" | "m s^-2" | "m*s^-2" => ("m/s^2", 1.0, Quantity::Acceleration),
        "g" | "g0" => ("m/s^2", 9.80665, Quantity::Acceleration),
        _ => {
            return Unit {
                unit: raw.to_string(),
                factor: 1.0,
                quantity: Quantity::Other,
            };
        }
    };
    Unit {
        unit: unit.to_string(),
        factor,
        quantity,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units() {
        assert_eq!(normalize("(ms)").factor, 1e-3);
        assert_eq!(normalize("(µs)").factor, 1e-6);
        assert_eq!(normalize("(\u{3bc}s)").factor, 1e-6);
        assert_eq!(normalize("(us)").quantity, Quantity::Time);
        assert_eq!(normalize("(mV)").unit, "V");
        assert_eq!(normalize("[m/s²]").unit, "m/s^2");
        assert_eq!(normalize("(kHz)").quantity, Quantity::Frequency);
        assert_eq!(normalize("(kPa)").unit, "kPa");
        assert_eq!(from_name("Druck 1 (kPa)"), Some("kPa"));
        assert_eq!(from_name("Channel A"), None);
    }
}
