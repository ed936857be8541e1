//! Shared helpers for delimited text files: decoding (UTF-8 with or without BOM, else
//! Latin-1), delimiter sniffing, cells with optional double quotes, and numbers with a
//! decimal point or decimal comma.

/// Decodes file bytes: UTF-8 (BOM removed), or Latin-1 when not valid UTF-8 (older
/// Windows exports write `µ` as the single byte 0xB5).
pub fn decode(bytes: &[u8]) -> String {
    let b = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    match std::str::from_utf8(b) {
        Ok(s) => s.to_string(),
        Err(_) => b.iter().map(|&c| c as char).collect(),
    }
}

/// The offset of the first byte that no text export holds (NUL or another control
/// character but tab, LF, CR and form feed) in the first 64 KiB, or `None` for text.
pub fn binary_byte(bytes: &[u8]) -> Option<usize> {
    bytes
        .iter()
        .take(64 * 1024)
        .position(|&b| (b < 0x20 && !matches!(b, b'\t' | b'\n' | b'\r' | 0x0C)) || b == 0x7F)
}

/// The delimiter of a header line: tab, then `;`, then `,`.
pub fn sniff_delimiter(line: &str) -> char {
    if line.contains('\t') {
        '\t'
    } else if line.contains(';') {
        ';'
    } else {
        ','
    }
}

/// Splits a line into cells; double-quoted cells may contain the delimiter.
pub fn split<'a>(line: &'a str, delim: char, out: &mut Vec<std::borrow::Cow<'a, str>>) {
    out.clear();
    if !line.contains('"') {
        out.extend(line.split(delim).map(|c| std::borrow::Cow::Borrowed(c.trim())));
        // a trailing delimiter (PicoScope's tab-delimited export writes one) adds no cell
        if out.len() > 1 && out.last().is_some_and(|c| c.is_empty()) {
            out.pop();
        }
        return;
    }
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(ch) = chars.next() {
        match ch {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            c if c == delim && !quoted => {
                out.push(std::borrow::Cow::Owned(cur.trim().to_string()));
                cur.clear();
            }
            c => cur.push(c),
        }
    }
    out.push(std::borrow::Cow::Owned(cur.trim().to_string()));
    if out.len() > 1 && out.last().is_some_and(|c| c.is_empty()) {
        out.pop();
    }
}

/// A parsed cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell {
    /// a finite number
    Num(f64),
    /// `∞` / `+∞` / `inf`: over range, positive
    PosOver,
    /// `-∞` / `-inf`: over range, negative
    NegOver,
}

/// Parses a number, accepting a decimal comma when `comma_decimal` is true and `∞`
/// markers. `None` when the cell is not a number.
pub fn parse_cell(cell: &str, comma_decimal: bool) -> Option<Cell> {
    let c = cell.trim();
    if let Ok(v) = c.parse::<f64>() {
        if v.is_finite() {
            return Some(Cell::Num(v));
        }
        return match v {
            f64::INFINITY => Some(Cell::PosOver),
            f64::NEG_INFINITY => Some(Cell::NegOver),
            _ => None,
        };
    }
    match c {
        "∞" | "+∞" | "Infinity" | "+Infinity" => return Some(Cell::PosOver),
        "-∞" | "−∞" | "-Infinity" => return Some(Cell::NegOver),
        _ => {}
    }
    if comma_decimal
        && c.contains(',')
        && !c.contains('.')
        && let Ok(v) = c.replace(',', ".").parse::<f64>()
        && v.is_finite()
    {
        return Some(Cell::Num(v));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_and_numbers() {
        let mut v = Vec::new();
        split("a,\"1,5\",c", ',', &mut v);
        assert_eq!(v, vec!["a", "1,5", "c"]);
        split("1\t2\t", '\t', &mut v);
        assert_eq!(v, vec!["1", "2"]);
        assert_eq!(parse_cell("1,5", true), Some(Cell::Num(1.5)));
        assert_eq!(parse_cell("1,5", false), None);
        assert_eq!(parse_cell("-2.5e-3", false), Some(Cell::Num(-2.5e-3)));
        assert_eq!(parse_cell("∞", false), Some(Cell::PosOver));
        assert_eq!(parse_cell("-∞", true), Some(Cell::NegOver));
        assert_eq!(parse_cell("abc", true), None);
        assert_eq!(parse_cell("NaN", true), None);
        assert_eq!(decode(b"\xEF\xBB\xBFTime"), "Time");
        assert_eq!(decode(b"(\xB5s)"), "(µs)");
    }
}
