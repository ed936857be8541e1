//! A numeric `.npy` read in place: the header parsed, the elements decoded on demand from the
//! file's bytes into buffers the caller owns, with no intermediate array (readers of many
//! files reuse their buffers; [`super::parse`] allocates one array per file).
use super::header::{Header, Kind};

/// A parsed `.npy` whose elements stay in the file's bytes ([`parse_view`]).
#[derive(Debug)]
pub struct NpyView<'a> {
    header: Header,
    payload: &'a [u8],
}

/// Parses the header of a `.npy` file and checks that its elements are all there; the error
/// says what is wrong (the same messages as [`super::parse`]).
pub fn parse_view(bytes: &[u8]) -> Result<NpyView<'_>, String> {
    let (header, payload) = super::split(bytes)?;
    Ok(NpyView { header, payload })
}

impl NpyView<'_> {
    /// The shape (C order: the last index varies fastest in [`NpyView::lane_into`]'s sense).
    pub fn shape(&self) -> &[usize] {
        &self.header.shape
    }

    /// True for numbers (floats, integers, booleans), false for strings.
    pub fn is_numeric(&self) -> bool {
        matches!(self.header.dtype.kind, Kind::F | Kind::I | Kind::U | Kind::B)
    }

    /// Appends one lane of a 2-D numeric array to `out`, each element converted to f64 and
    /// multiplied by `scale`: row `index` (all columns) for `axis` 0, column `index` (all
    /// rows) for `axis` 1, whatever the file's memory order. `None` for other ranks, strings,
    /// or an index outside the array.
    pub fn lane_into(&self, axis: usize, index: usize, scale: f64, out: &mut Vec<f64>) -> Option<()> {
        let [rows, cols] = self.header.shape[..] else {
            return None;
        };
        if !self.is_numeric() || axis > 1 || index >= [rows, cols][axis] {
            return None;
        }
        // flat position of (r, c) = r·sr + c·sc in the file's order
        let (sr, sc) = if self.header.fortran_order {
            (1, rows)
        } else {
            (cols, 1)
        };
        let (first, stride, count) = if axis == 0 {
            (index * sr, sc, cols)
        } else {
            (index * sc, sr, rows)
        };
        self.decode_into(first, stride, count, scale, out)
    }

    /// Appends the elements of a 1-D numeric array to `out`, each converted to f64 and
    /// multiplied by `scale`. `None` for other ranks or strings.
    pub fn values_into(&self, scale: f64, out: &mut Vec<f64>) -> Option<()> {
        let [n] = self.header.shape[..] else {
            return None;
        };
        if !self.is_numeric() {
            return None;
        }
        self.decode_into(0, 1, n, scale, out)
    }

    /// Appends `count` elements, every `stride`-th from flat position `first`, as f64 × `scale`.
    fn decode_into(
        &self,
        first: usize,
        stride: usize,
        count: usize,
        scale: f64,
        out: &mut Vec<f64>,
    ) -> Option<()> {
        let dt = &self.header.dtype;
        let p = self.payload;
        out.reserve(count);
        macro_rules! lane {
            ($t:ty) => {{
                const S: usize = std::mem::size_of::<$t>();
                // the lane's elements: every `stride`-th element from `first` (contiguous rows
                // walk the bytes in order, which vectorises)
                let big = dt.big;
                let conv = |c: &[u8]| {
                    let b: [u8; S] = c.try_into().expect("S bytes");
                    (if big {
                        <$t>::from_be_bytes(b)
                    } else {
                        <$t>::from_le_bytes(b)
                    }) as f64
                        * scale
                };
                let from = &p[first * S..];
                if stride == 1 {
                    out.extend(from[..count * S].chunks_exact(S).map(conv))
                } else {
                    out.extend((0..count).map(|k| conv(&from[k * stride * S..k * stride * S + S])))
                }
            }};
        }
        match (dt.kind, dt.size) {
            (Kind::F, 8) => lane!(f64),
            (Kind::F, 4) => lane!(f32),
            (Kind::I, 8) => lane!(i64),
            (Kind::I, 4) => lane!(i32),
            (Kind::I, 2) => lane!(i16),
            (Kind::I, 1) => lane!(i8),
            (Kind::U, 8) => lane!(u64),
            (Kind::U, 4) => lane!(u32),
            (Kind::U, 2) => lane!(u16),
            (Kind::U, 1) => lane!(u8),
            (Kind::B, _) => out.extend(
                p[first..]
                    .iter()
                    .step_by(stride)
                    .take(count)
                    .map(|&b| f64::from(b != 0) * scale),
            ),
            _ => return None,
        }
        Some(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every lane of C- and Fortran-ordered arrays of several dtypes equals the lane of the
    /// array [`super::super::parse`] decodes.
    #[test]
    fn lanes_equal_the_decoded_array() {
        let (rows, cols) = (3, 5);
        let values: Vec<f64> = (0..rows * cols).map(|k| k as f64 * 1.5 - 4.0).collect();
        let ints: Vec<i32> = (0..rows * cols).map(|k| k as i32 - 7).collect();
        let files = [
            super::super::slice_to_bytes(&[rows, cols], &values).unwrap(),
            super::super::slice_to_bytes(&[rows, cols], &ints).unwrap(),
        ];
        for bytes in &files {
            let full = super::super::parse(bytes).unwrap();
            let flat = full.to_f64().unwrap();
            let v = parse_view(bytes).unwrap();
            assert_eq!(v.shape(), &[rows, cols]);
            for r in 0..rows {
                let mut out = vec![];
                v.lane_into(0, r, 2.0, &mut out).unwrap();
                let want: Vec<f64> = (0..cols).map(|c| 2.0 * flat[r * cols + c]).collect();
                assert_eq!(out, want, "row {r}");
            }
            for c in 0..cols {
                let mut out = vec![9.0];
                v.lane_into(1, c, 1.0, &mut out).unwrap();
                let want: Vec<f64> = std::iter::once(9.0)
                    .chain((0..rows).map(|r| flat[r * cols + c]))
                    .collect();
                assert_eq!(out, want, "column {c} (appended)");
            }
            assert!(v.lane_into(0, rows, 1.0, &mut vec![]).is_none());
            assert!(v.lane_into(2, 0, 1.0, &mut vec![]).is_none());
        }
        // a Fortran-ordered file: the same lanes from the other memory order
        let text = b"{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }";
        let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
        let pad = 64 - (10 + text.len() + 1) % 64;
        let hlen = (text.len() + pad + 1) as u16;
        bytes.extend_from_slice(&hlen.to_le_bytes());
        bytes.extend_from_slice(text);
        bytes.extend(std::iter::repeat_n(b' ', pad));
        bytes.push(b'\n');
        // column-major memory of [[1, 2, 3], [4, 5, 6]]
        for x in [1.0f64, 4.0, 2.0, 5.0, 3.0, 6.0] {
            bytes.extend_from_slice(&x.to_le_bytes());
        }
        let v = parse_view(&bytes).unwrap();
        let mut row = vec![];
        v.lane_into(0, 1, 1.0, &mut row).unwrap();
        assert_eq!(row, [4.0, 5.0, 6.0]);
        let mut col = vec![];
        v.lane_into(1, 2, 1.0, &mut col).unwrap();
        assert_eq!(col, [3.0, 6.0]);
        assert_eq!(
            super::super::parse(&bytes).unwrap().to_f64().unwrap(),
            [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
        );
        // truncated data is refused with the same message as parse
        let cut = &bytes[..bytes.len() - 8];
        assert!(parse_view(cut).unwrap_err().contains("truncated"));
    }

    #[test]
    fn values_of_a_1d_array_equal_the_decoded_array() {
        let v: Vec<f64> = (0..7).map(|k| k as f64 * 0.25 - 1.0).collect();
        let bytes = super::super::slice_to_bytes(&[7], &v).unwrap();
        let mut out = vec![9.0];
        parse_view(&bytes).unwrap().values_into(2.0, &mut out).unwrap();
        assert_eq!(out[0], 9.0);
        assert_eq!(&out[1..], &v.iter().map(|x| x * 2.0).collect::<Vec<_>>()[..]);
        let two = super::super::slice_to_bytes(&[1, 7], &v).unwrap();
        assert!(parse_view(&two).unwrap().values_into(1.0, &mut out).is_none());
    }
}
