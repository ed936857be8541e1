//! Buffers that reading many records reuses, per thread: the file's bytes and the records'
//! sample vectors. Analysing a folder of records reads and drops one record per file; with
//! fresh buffers each time, the allocator hands large blocks back to the system and takes
//! them again (an `madvise` and page faults per file, most of the time of a fast analysis).
//! [`recycle`] gives a record's vectors back once its analysis is done, and [`vec`] hands them
//! out again (same values as fresh ones: cleared, only the capacity is kept).
use crate::record::SensorRecord;
use std::cell::RefCell;
use std::io::Read;
use std::path::Path;

/// Vectors kept per thread (a record has its time axis and a few channels).
const KEEP: usize = 16;

/// A file larger than this is not kept in the per-thread byte buffer after reading [bytes].
const KEEP_BYTES: usize = 256 << 20;

thread_local! {
    static BYTES: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
    static VECS: RefCell<Vec<Vec<f64>>> = const { RefCell::new(Vec::new()) };
    static SCRATCH: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` with this thread's scratch byte buffer (an NPZ member inflated from a compressed
/// archive).
pub fn with_scratch<T>(f: impl FnOnce(&mut Vec<u8>) -> T) -> T {
    let mut buf = SCRATCH.with(|b| std::mem::take(&mut *b.borrow_mut()));
    let out = f(&mut buf);
    if buf.capacity() <= KEEP_BYTES {
        SCRATCH.with(|b| *b.borrow_mut() = buf);
    }
    out
}

/// Runs `f` on the bytes of `path`, read into this thread's buffer.
pub fn with_file<T>(path: &Path, f: impl FnOnce(&[u8]) -> T) -> std::io::Result<T> {
    let mut buf = BYTES.with(|b| std::mem::take(&mut *b.borrow_mut()));
    buf.clear();
    let read = std::fs::File::open(path).and_then(|mut file| file.read_to_end(&mut buf));
    let out = read.map(|_| f(&buf));
    if buf.capacity() <= KEEP_BYTES {
        BYTES.with(|b| *b.borrow_mut() = buf);
    }
    out
}

/// An empty vector with room for `n` samples, from this thread's pool when it has one.
pub fn vec(n: usize) -> Vec<f64> {
    let mut v = VECS.with(|p| p.borrow_mut().pop()).unwrap_or_default();
    v.clear();
    v.reserve(n);
    v
}

/// Gives the sample vectors of a record that is no longer needed to this thread's pool.
pub fn recycle(rec: SensorRecord) {
    VECS.with(|p| {
        let mut p = p.borrow_mut();
        for v in std::iter::once(rec.t_s).chain(rec.channels) {
            if p.len() < KEEP && v.capacity() > 0 {
                p.push(v);
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recycled_vectors_come_back_empty() {
        let rec =
            SensorRecord::new(1e-6, 0, vec!["a".into()], vec!["V".into()], vec![vec![1.0; 1000]]).unwrap();
        recycle(rec);
        let v = vec(10);
        assert!(v.is_empty());
        assert!(v.capacity() >= 1000, "the recycled capacity is reused");
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("x.bin");
        std::fs::write(&f, b"abc").unwrap();
        assert_eq!(with_file(&f, |b| b.to_vec()).unwrap(), b"abc");
        std::fs::write(&f, b"z").unwrap();
        assert_eq!(with_file(&f, |b| b.to_vec()).unwrap(), b"z", "no stale bytes");
        assert!(with_file(&dir.path().join("missing"), |_| ()).is_err());
    }

    #[test]
    fn the_block_scans_find_the_first_bad_sample() {
        use crate::record::first_non_finite;
        let mut v = vec![1.0; 1000];
        assert_eq!(first_non_finite(&v), None);
        v[700] = f64::INFINITY;
        v[900] = f64::NAN;
        assert_eq!(first_non_finite(&v), Some(700));
        assert_eq!(first_non_finite(&v[701..]), Some(199));
        let mut rec =
            SensorRecord::new(1e-6, 0, vec!["a".into()], vec!["V".into()], vec![vec![0.0; 600]]).unwrap();
        assert!(rec.check_time_axis().is_ok());
        rec.t_s[513] += 0.5e-6;
        let e = rec.check_time_axis().unwrap_err();
        assert!(e.contains("sample 513"), "{e}");
        let x = [1.0, -5.0, 2.0, 3.0, -4.5, -7.0];
        assert_eq!(crate::record::max_abs(&x), 7.0, "the remainder counts");
        assert_eq!(crate::record::max_abs(&x[..5]), 5.0);
        assert_eq!(crate::record::max_abs(&[]), 0.0);
        rec.channels[0][300] = f64::NAN;
        assert!(rec.validate().unwrap_err().contains("sample 300"));
    }
}
