//! The `.npy` header: the magic, version, header length and the Python dict literal
//! `{'descr': …, 'fortran_order': …, 'shape': (…), }` padded to a 64-byte boundary.

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Kind {
    F,
    I,
    U,
    B,
    Ustr,
    Sbytes,
}

#[derive(Debug)]
pub(super) struct Dtype {
    pub(super) kind: Kind,
    pub(super) size: usize,
    pub(super) big: bool,
}

#[derive(Debug)]
pub(super) struct Header {
    pub(super) descr: String,
    pub(super) dtype: Dtype,
    pub(super) fortran_order: bool,
    pub(super) shape: Vec<usize>,
}

/// Magic, version, header length and padded header dict for `descr` and `shape`.
pub(super) fn header_bytes(descr: &str, shape: &[usize]) -> Vec<u8> {
    let shape_txt = match shape.len() {
        0 => "()".to_string(),
        1 => format!("({},)", shape[0]),
        _ => format!(
            "({})",
            shape.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")
        ),
    };
    let dict = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape_txt}, }}");
    // version 1.0 when the header fits a u16 length, else 2.0
    let (major, prefix) = if dict.len() + 1 + 10 <= 65535 {
        (1u8, 10usize)
    } else {
        (2u8, 12usize)
    };
    let total = (prefix + dict.len() + 1).div_ceil(64) * 64;
    let hlen = total - prefix;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"\x93NUMPY");
    out.push(major);
    out.push(0);
    if major == 1 {
        out.extend_from_slice(&(hlen as u16).to_le_bytes());
    } else {
        out.extend_from_slice(&(hlen as u32).to_le_bytes());
    }
    out.extend_from_slice(dict.as_bytes());
    out.resize(total - 1, b' ');
    out.push(b'\n');
    out
}

fn parse_dtype(descr: &str) -> Result<Dtype, String> {
    let bad = || {
        format!(
            "unsupported dtype `{descr}` (valid: f8 f4 i8 i4 i2 i1 u8 u4 u2 u1 b1 U<n> S<n>, either byte order)"
        )
    };
    let mut chars = descr.chars();
    let first = chars.next().ok_or_else(bad)?;
    let (big, rest) = match first {
        '<' | '|' | '=' => (false, &descr[1..]),
        '>' => (true, &descr[1..]),
        _ => (false, descr),
    };
    let mut rc = rest.chars();
    let k = rc.next().ok_or_else(bad)?;
    let num: usize = rc.as_str().parse().map_err(|_| bad())?;
    let (kind, size) = match (k, num) {
        ('f', 4 | 8) => (Kind::F, num),
        ('i', 1 | 2 | 4 | 8) => (Kind::I, num),
        ('u', 1 | 2 | 4 | 8) => (Kind::U, num),
        ('b', 1) => (Kind::B, 1),
        ('U', n) => (Kind::Ustr, 4 * n),
        ('S', n) => (Kind::Sbytes, n),
        _ => return Err(bad()),
    };
    Ok(Dtype { kind, size, big })
}

/// Parses NumPy's header dict literal: string, bool and int-tuple values only.
pub(super) fn parse_header(text: &str) -> Result<Header, String> {
    let t = text.trim();
    let inner = t
        .strip_prefix('{')
        .and_then(|s| s.strip_suffix('}'))
        .ok_or_else(|| format!("the .npy header is not a dict: `{t}`"))?;
    let mut descr = None;
    let mut fortran = None;
    let mut shape = None;
    let mut rest = inner.trim();
    while !rest.is_empty() {
        let (key, after) = quoted(rest).ok_or_else(|| format!("bad .npy header `{t}`"))?;
        let after = after
            .trim_start()
            .strip_prefix(':')
            .ok_or_else(|| format!("bad .npy header `{t}`"))?
            .trim_start();
        let after = match key.as_str() {
            "descr" => {
                if after.starts_with('[') {
                    return Err("structured (record) dtypes are not supported in .npy files".into());
                }
                let (v, a) = quoted(after).ok_or_else(|| format!("bad `descr` in `{t}`"))?;
                descr = Some(v);
                a
            }
            "fortran_order" => {
                if let Some(a) = after.strip_prefix("True") {
                    fortran = Some(true);
                    a
                } else if let Some(a) = after.strip_prefix("False") {
                    fortran = Some(false);
                    a
                } else {
                    return Err(format!("bad `fortran_order` in `{t}`"));
                }
            }
            "shape" => {
                let a = after
                    .strip_prefix('(')
                    .ok_or_else(|| format!("bad `shape` in `{t}`"))?;
                let close = a.find(')').ok_or_else(|| format!("bad `shape` in `{t}`"))?;
                let dims = a[..close]
                    .split(',')
                    .map(str::trim)
                    .filter(|s| !s.is_empty())
                    .map(|s| {
                        s.trim_end_matches('L')
                            .parse::<usize>()
                            .map_err(|_| format!("bad dimension `{s}` in `shape`"))
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                shape = Some(dims);
                &a[close + 1..]
            }
            other => return Err(format!("unknown key `{other}` in the .npy header")),
        };
        rest = after.trim_start();
        rest = rest.strip_prefix(',').unwrap_or(rest).trim_start();
    }
    let descr = descr.ok_or("the .npy header has no `descr`")?;
    Ok(Header {
        dtype: parse_dtype(&descr)?,
        descr,
        fortran_order: fortran.ok_or("the .npy header has no `fortran_order`")?,
        shape: shape.ok_or("the .npy header has no `shape`")?,
    })
}

/// A single- or double-quoted string at the start of `s`, and what follows it.
fn quoted(s: &str) -> Option<(String, &str)> {
    let q = s.chars().next()?;
    if q != '\'' && q != '"' {
        return None;
    }
    let body = &s[1..];
    let end = body.find(q)?;
    Some((body[..end].to_string(), &body[end + 1..]))
}
