//! NumPy `.npy` arrays: read and write, no Python needed.
//!
//! Format (NumPy's `format.py`, versions 1.0, 2.0 and 3.0): the magic `\x93NUMPY`, a major and
//! a minor version byte, the header length (u16 little-endian in 1.0, u32 in 2.0/3.0), then a
//! Python dict literal `{'descr': '<f8', 'fortran_order': False, 'shape': (3, 4), }` padded
//! with spaces and a final `\n` so that the data starts on a 64-byte boundary, then the raw
//! elements.
//!
//! Read: f64, f32, i64, i32, i16, i8, u64, u32, u16, u8, bool, unicode strings (`<U`) and
//! byte strings (`|S`), little- or big-endian, C or Fortran order, any shape (0-d included).
//! Arrays are always returned in C (row-major) order. Write: the same numeric types and
//! unicode strings, little-endian, C order, atomically.
//!
//! ```no_run
//! use grainwave_io::npy;
//! # fn main() -> Result<(), grainwave_io::IoError> {
//! npy::write_f64("x.npy".as_ref(), &[2, 3], &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0])?;
//! let a = npy::read("x.npy".as_ref())?;
//! assert_eq!(a.shape, vec![2, 3]);
//! let values: Vec<f64> = a.to_f64().expect("numeric");
//! # Ok(()) }
//! ```
use crate::IoError;
use header::{Dtype, Kind, header_bytes, parse_header};
use std::path::Path;

mod header;
mod view;
pub use view::{NpyView, parse_view};

/// The elements of an array, in C order.
#[derive(Debug, Clone, PartialEq)]
pub enum NpyData {
    /// `f8`
    F64(Vec<f64>),
    /// `f4`
    F32(Vec<f32>),
    /// `i8`
    I64(Vec<i64>),
    /// `i4`
    I32(Vec<i32>),
    /// `i2`
    I16(Vec<i16>),
    /// `i1`
    I8(Vec<i8>),
    /// `u8`
    U64(Vec<u64>),
    /// `u4`
    U32(Vec<u32>),
    /// `u2`
    U16(Vec<u16>),
    /// `u1`
    U8(Vec<u8>),
    /// `b1`
    Bool(Vec<bool>),
    /// `<U` (or `|S`, decoded as UTF-8 / Latin-1) strings, trailing NULs removed
    Str(Vec<String>),
}

impl NpyData {
    /// Number of elements.
    pub fn len(&self) -> usize {
        match self {
            NpyData::F64(v) => v.len(),
            NpyData::F32(v) => v.len(),
            NpyData::I64(v) => v.len(),
            NpyData::I32(v) => v.len(),
            NpyData::I16(v) => v.len(),
            NpyData::I8(v) => v.len(),
            NpyData::U64(v) => v.len(),
            NpyData::U32(v) => v.len(),
            NpyData::U16(v) => v.len(),
            NpyData::U8(v) => v.len(),
            NpyData::Bool(v) => v.len(),
            NpyData::Str(v) => v.len(),
        }
    }

    /// True when there are no elements.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// NumPy's name of the element type (`float64`, `int16`, `str`, ...).
    pub fn dtype_name(&self) -> &'static str {
        match self {
            NpyData::F64(_) => "float64",
            NpyData::F32(_) => "float32",
            NpyData::I64(_) => "int64",
            NpyData::I32(_) => "int32",
            NpyData::I16(_) => "int16",
            NpyData::I8(_) => "int8",
            NpyData::U64(_) => "uint64",
            NpyData::U32(_) => "uint32",
            NpyData::U16(_) => "uint16",
            NpyData::U8(_) => "uint8",
            NpyData::Bool(_) => "bool",
            NpyData::Str(_) => "str",
        }
    }
}

/// An n-dimensional array read from or written to `.npy`.
#[derive(Debug, Clone, PartialEq)]
pub struct NpyArray {
    /// Shape; empty for a 0-d (scalar) array.
    pub shape: Vec<usize>,
    /// Elements in C (row-major) order.
    pub data: NpyData,
}

impl NpyArray {
    /// A float64 array. Fails (returns `None`) when `shape` does not match `data.len()`.
    pub fn from_f64(shape: &[usize], data: Vec<f64>) -> Option<Self> {
        (shape.iter().product::<usize>() == data.len()).then(|| NpyArray {
            shape: shape.to_vec(),
            data: NpyData::F64(data),
        })
    }

    /// A 0-d float64 array (what `np.float64(x)` saves as).
    pub fn scalar_f64(v: f64) -> Self {
        NpyArray {
            shape: vec![],
            data: NpyData::F64(vec![v]),
        }
    }

    /// A 1-d unicode string array.
    pub fn strings(values: &[impl AsRef<str>]) -> Self {
        NpyArray {
            shape: vec![values.len()],
            data: NpyData::Str(values.iter().map(|s| s.as_ref().to_string()).collect()),
        }
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.data.len()
    }

    /// True when there are no elements.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The elements converted to f64 (bool as 0/1); `None` for strings. 64-bit integers
    /// beyond 2^53 lose precision.
    pub fn to_f64(&self) -> Option<Vec<f64>> {
        Some(match &self.data {
            NpyData::F64(v) => v.clone(),
            NpyData::F32(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::I64(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::I32(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::I16(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::I8(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::U64(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::U32(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::U16(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::U8(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::Bool(v) => v.iter().map(|&x| if x { 1.0 } else { 0.0 }).collect(),
            NpyData::Str(_) => return None,
        })
    }

    /// The elements as f64 without copying, when the array is float64.
    pub fn as_f64(&self) -> Option<&[f64]> {
        match &self.data {
            NpyData::F64(v) => Some(v),
            _ => None,
        }
    }

    /// Consumes the array and returns its f64 elements (converting other numeric types).
    pub fn into_f64(self) -> Option<Vec<f64>> {
        match self.data {
            NpyData::F64(v) => Some(v),
            _ => self.to_f64(),
        }
    }

    /// The single element of a 0-d or one-element array, as f64.
    pub fn scalar(&self) -> Option<f64> {
        if self.len() != 1 {
            return None;
        }
        self.to_f64().and_then(|v| v.first().copied())
    }

    /// The string elements, when the array holds strings.
    pub fn as_strings(&self) -> Option<&[String]> {
        match &self.data {
            NpyData::Str(v) => Some(v),
            _ => None,
        }
    }
}

/// Element types that can be written with [`write_slice`] and
/// [`crate::npz::NpzWriter::add`].
pub trait Element: Copy {
    /// NumPy `descr`, little-endian (`<f8`, `|u1`, ...).
    const DESCR: &'static str;
    /// Appends the little-endian bytes of `self`.
    fn put(self, out: &mut Vec<u8>);
}

macro_rules! element {
    ($t:ty, $d:expr) => {
        impl Element for $t {
            const DESCR: &'static str = $d;
            fn put(self, out: &mut Vec<u8>) {
                out.extend_from_slice(&self.to_le_bytes());
            }
        }
    };
}
element!(f64, "<f8");
element!(f32, "<f4");
element!(i64, "<i8");
element!(i32, "<i4");
element!(i16, "<i2");
element!(i8, "|i1");
element!(u64, "<u8");
element!(u32, "<u4");
element!(u16, "<u2");
element!(u8, "|u1");
impl Element for bool {
    const DESCR: &'static str = "|b1";
    fn put(self, out: &mut Vec<u8>) {
        out.push(self as u8);
    }
}

/// Reads a `.npy` file.
pub fn read(path: &Path) -> Result<NpyArray, IoError> {
    let bytes = std::fs::read(path).map_err(|e| IoError::read(path, e))?;
    parse(&bytes).map_err(|m| IoError::format(path, m))
}

/// Writes `array` to `path` atomically.
pub fn write(path: &Path, array: &NpyArray) -> Result<(), IoError> {
    let bytes = to_bytes(array).map_err(|m| IoError::format(path, m))?;
    crate::atomic::write(path, &bytes)
}

/// Writes a float64 array of `shape` (C order) to `path` atomically.
pub fn write_f64(path: &Path, shape: &[usize], data: &[f64]) -> Result<(), IoError> {
    write_slice(path, shape, data)
}

/// Writes an array of any [`Element`] type of `shape` (C order) to `path` atomically.
pub fn write_slice<T: Element>(path: &Path, shape: &[usize], data: &[T]) -> Result<(), IoError> {
    let bytes = slice_to_bytes(shape, data).map_err(|m| IoError::format(path, m))?;
    crate::atomic::write(path, &bytes)
}

/// The `.npy` bytes of `data` with `shape` (C order).
pub fn slice_to_bytes<T: Element>(shape: &[usize], data: &[T]) -> Result<Vec<u8>, String> {
    check_shape(shape, data.len())?;
    let mut out = header_bytes(T::DESCR, shape);
    out.reserve(std::mem::size_of_val(data));
    for &x in data {
        x.put(&mut out);
    }
    Ok(out)
}

/// The `.npy` bytes of `array`.
pub fn to_bytes(array: &NpyArray) -> Result<Vec<u8>, String> {
    let shape = &array.shape;
    match &array.data {
        NpyData::F64(v) => slice_to_bytes(shape, v),
        NpyData::F32(v) => slice_to_bytes(shape, v),
        NpyData::I64(v) => slice_to_bytes(shape, v),
        NpyData::I32(v) => slice_to_bytes(shape, v),
        NpyData::I16(v) => slice_to_bytes(shape, v),
        NpyData::I8(v) => slice_to_bytes(shape, v),
        NpyData::U64(v) => slice_to_bytes(shape, v),
        NpyData::U32(v) => slice_to_bytes(shape, v),
        NpyData::U16(v) => slice_to_bytes(shape, v),
        NpyData::U8(v) => slice_to_bytes(shape, v),
        NpyData::Bool(v) => slice_to_bytes(shape, v),
        NpyData::Str(v) => {
            check_shape(shape, v.len())?;
            let width = v.iter().map(|s| s.chars().count()).max().unwrap_or(0).max(1);
            let mut out = header_bytes(&format!("<U{width}"), shape);
            for s in v {
                let mut n = 0;
                for c in s.chars() {
                    out.extend_from_slice(&(c as u32).to_le_bytes());
                    n += 1;
                }
                out.resize(out.len() + 4 * (width - n), 0);
            }
            Ok(out)
        }
    }
}

fn check_shape(shape: &[usize], len: usize) -> Result<(), String> {
    let n: usize = shape.iter().product();
    if n != len {
        return Err(format!("shape {shape:?} holds {n} elements but {len} were given"));
    }
    Ok(())
}

/// Parses the bytes of a `.npy` file. The error says what is wrong.
pub fn parse(bytes: &[u8]) -> Result<NpyArray, String> {
    let (h, payload) = split(bytes)?;
    // the element count (checked against overflow by `split`; strings may have size 0)
    let n: usize = h.shape.iter().product();
    let data = decode(payload, &h.dtype, n)?;
    let data = if h.fortran_order && h.shape.len() > 1 {
        fortran_to_c(data, &h.shape)
    } else {
        data
    };
    Ok(NpyArray { shape: h.shape, data })
}

/// The header of a `.npy` file and exactly the bytes of its elements (checked to be there).
fn split(bytes: &[u8]) -> Result<(header::Header, &[u8]), String> {
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err("not a NumPy .npy file (the magic `\\x93NUMPY` is missing)".into());
    }
    let major = bytes[6];
    let (hlen, start) = match major {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10usize),
        2 | 3 => {
            if bytes.len() < 12 {
                return Err("truncated .npy header".into());
            }
            (
                u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
                12,
            )
        }
        v => return Err(format!("unsupported .npy version {v} (1, 2 and 3 are valid)")),
    };
    let end = start
        .checked_add(hlen)
        .filter(|&e| e <= bytes.len())
        .ok_or("truncated .npy header")?;
    let header = std::str::from_utf8(&bytes[start..end]).map_err(|_| "the .npy header is not valid text")?;
    let h = parse_header(header)?;
    let n: usize = h
        .shape
        .iter()
        .try_fold(1usize, |a, &d| a.checked_mul(d))
        .ok_or("the .npy shape overflows")?;
    let payload = &bytes[end..];
    let need = n.checked_mul(h.dtype.size).ok_or("the .npy shape overflows")?;
    if payload.len() < need {
        return Err(format!(
            "truncated .npy data: shape {:?} of `{}` needs {need} bytes, the file has {}",
            h.shape,
            h.descr,
            payload.len()
        ));
    }
    Ok((h, &payload[..need]))
}

fn decode(p: &[u8], dt: &Dtype, n: usize) -> Result<NpyData, String> {
    macro_rules! num {
        ($t:ty, $var:ident) => {{
            const S: usize = std::mem::size_of::<$t>();
            let v: Vec<$t> = p
                .chunks_exact(S)
                .map(|c| {
                    let mut b = [0u8; S];
                    b.copy_from_slice(c);
                    if dt.big {
                        <$t>::from_be_bytes(b)
                    } else {
                        <$t>::from_le_bytes(b)
                    }
                })
                .collect();
            NpyData::$var(v)
        }};
    }
    Ok(match (dt.kind, dt.size) {
        (Kind::F, 8) => num!(f64, F64),
        (Kind::F, 4) => num!(f32, F32),
        (Kind::I, 8) => num!(i64, I64),
        (Kind::I, 4) => num!(i32, I32),
        (Kind::I, 2) => num!(i16, I16),
        (Kind::I, 1) => num!(i8, I8),
        (Kind::U, 8) => num!(u64, U64),
        (Kind::U, 4) => num!(u32, U32),
        (Kind::U, 2) => num!(u16, U16),
        (Kind::U, 1) => NpyData::U8(p.to_vec()),
        (Kind::B, _) => NpyData::Bool(p.iter().map(|&b| b != 0).collect()),
        (Kind::Ustr, size) => {
            let mut out = Vec::with_capacity(n);
            if size == 0 {
                out.resize(n, String::new());
            } else {
                for chunk in p.chunks_exact(size) {
                    let mut s = String::new();
                    for c in chunk.chunks_exact(4) {
                        let b = [c[0], c[1], c[2], c[3]];
                        let cp = if dt.big {
                            u32::from_be_bytes(b)
                        } else {
                            u32::from_le_bytes(b)
                        };
                        if cp == 0 {
                            break;
                        }
                        s.push(
                            char::from_u32(cp)
                                .ok_or_else(|| format!("invalid code point {cp:#x} in a string"))?,
                        );
                    }
                    out.push(s);
                }
            }
            NpyData::Str(out)
        }
        (Kind::Sbytes, size) => {
            let mut out = Vec::with_capacity(n);
            if size == 0 {
                out.resize(n, String::new());
            } else {
                for chunk in p.chunks_exact(size) {
                    let end = chunk.iter().position(|&b| b == 0).unwrap_or(chunk.len());
                    let b = &chunk[..end];
                    out.push(match std::str::from_utf8(b) {
                        Ok(s) => s.to_string(),
                        Err(_) => b.iter().map(|&c| c as char).collect(),
                    });
                }
            }
            NpyData::Str(out)
        }
        _ => return Err("unsupported dtype".into()),
    })
}

/// Reorders Fortran-order (column-major) elements into C order.
fn fortran_to_c(data: NpyData, shape: &[usize]) -> NpyData {
    fn perm<T: Clone>(v: Vec<T>, shape: &[usize]) -> Vec<T> {
        let nd = shape.len();
        let n = v.len();
        if n == 0 {
            return v;
        }
        // Fortran strides
        let mut fstride = vec![1usize; nd];
        for k in 1..nd {
            fstride[k] = fstride[k - 1] * shape[k - 1];
        }
        let mut idx = vec![0usize; nd];
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            let off: usize = idx.iter().zip(&fstride).map(|(i, s)| i * s).sum();
            out.push(v[off].clone());
            // increment the C-order multi-index (last axis fastest)
            for k in (0..nd).rev() {
                idx[k] += 1;
                if idx[k] < shape[k] {
                    break;
                }
                idx[k] = 0;
            }
        }
        out
    }
    match data {
        NpyData::F64(v) => NpyData::F64(perm(v, shape)),
        NpyData::F32(v) => NpyData::F32(perm(v, shape)),
        NpyData::I64(v) => NpyData::I64(perm(v, shape)),
        NpyData::I32(v) => NpyData::I32(perm(v, shape)),
        NpyData::I16(v) => NpyData::I16(perm(v, shape)),
        NpyData::I8(v) => NpyData::I8(perm(v, shape)),
        NpyData::U64(v) => NpyData::U64(perm(v, shape)),
        NpyData::U32(v) => NpyData::U32(perm(v, shape)),
        NpyData::U16(v) => NpyData::U16(perm(v, shape)),
        NpyData::U8(v) => NpyData::U8(perm(v, shape)),
        NpyData::Bool(v) => NpyData::Bool(perm(v, shape)),
        NpyData::Str(v) => NpyData::Str(perm(v, shape)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_aligned_and_roundtrips() {
        for shape in [vec![], vec![3], vec![2, 3], vec![1, 2, 3, 4]] {
            let n: usize = shape.iter().product();
            let data: Vec<f64> = (0..n).map(|i| i as f64 * 0.5).collect();
            let b = slice_to_bytes(&shape, &data).unwrap();
            let hl = u16::from_le_bytes([b[8], b[9]]) as usize;
            assert_eq!((10 + hl) % 64, 0);
            assert_eq!(b[10 + hl - 1], b'\n');
            let a = parse(&b).unwrap();
            assert_eq!(a.shape, shape);
            assert_eq!(a.as_f64().unwrap(), &data[..]);
        }
    }

    #[test]
    fn strings_roundtrip() {
        let a = NpyArray::strings(&["Channel A", "µ", ""]);
        let b = to_bytes(&a).unwrap();
        assert!(std::str::from_utf8(&b[10..60]).unwrap().contains("'<U9'"));
        assert_eq!(parse(&b).unwrap(), a);
    }

    #[test]
    fn fortran_order_is_reordered() {
        // a 2x3 array [[0,1,2],[3,4,5]] stored column-major: 0,3,1,4,2,5
        let mut b = header_bytes("<i4", &[2, 3]);
        let pos = b.windows(5).position(|w| w == b"False").unwrap();
        b.splice(pos..pos + 5, b"True ".iter().copied());
        for v in [0i32, 3, 1, 4, 2, 5] {
            b.extend_from_slice(&v.to_le_bytes());
        }
        let a = parse(&b).unwrap();
        assert_eq!(a.data, NpyData::I32(vec![0, 1, 2, 3, 4, 5]));
    }

    #[test]
    fn errors_say_what_is_wrong() {
        assert!(parse(b"hello world").unwrap_err().contains("magic"));
        let b = slice_to_bytes(&[4], &[1.0f64, 2.0, 3.0, 4.0]).unwrap();
        let e = parse(&b[..b.len() - 3]).unwrap_err();
        assert!(e.contains("truncated"), "{e}");
        let mut b = header_bytes("<c16", &[1]);
        b.extend_from_slice(&[0; 16]);
        assert!(parse(&b).unwrap_err().contains("unsupported dtype"));
        assert!(slice_to_bytes(&[3], &[1.0f64]).is_err());
    }
}
