//! NumPy `.npz` archives: a zip file of `.npy` members, as written by `np.savez`
//! (stored) and `np.savez_compressed` (deflate).
//!
//! ```no_run
//! use grainwave_io::npz::{self, NpzWriter};
//! # fn main() -> Result<(), grainwave_io::IoError> {
//! let mut w = NpzWriter::new("run.npz".as_ref())?;          // or NpzWriter::compressed
//! w.add_f64("t_s", &[3], &[0.0, 1e-6, 2e-6])?;
//! w.add_strings("channel_names", &["A", "B"])?;
//! w.add_scalar_f64("dt_s", 1e-6)?;
//! w.finish()?;                                              // appears atomically
//! let arrays = npz::read("run.npz".as_ref())?;             // name -> NpyArray
//! let t = arrays["t_s"].as_f64().unwrap();
//! # Ok(()) }
//! ```
use crate::IoError;
use crate::npy::{self, Element, NpyArray};
use std::collections::BTreeMap;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// Reads every array of an `.npz` file. Keys are the member names without `.npy`.
pub fn read(path: &Path) -> Result<BTreeMap<String, NpyArray>, IoError> {
    let bytes = std::fs::read(path).map_err(|e| IoError::read(path, e))?;
    read_bytes(&bytes).map_err(|m| IoError::format(path, m))
}

/// Parses the bytes of an `.npz` file. The error names the member when one is bad.
pub fn read_bytes(bytes: &[u8]) -> Result<BTreeMap<String, NpyArray>, String> {
    let mut out = BTreeMap::new();
    let mut scratch = Vec::new();
    visit_members(bytes, &mut scratch, |key, member| {
        let arr = npy::parse(member).map_err(|m| format!("member `{key}`: {m}"))?;
        out.insert(key.to_string(), arr);
        Ok(())
    })?;
    Ok(out)
}

/// Hands each member of the `.npz` archive in `bytes` to `f` as its name (without `.npy`)
/// and its `.npy` bytes, without decoding: a stored member (`np.savez`) is the slice of
/// `bytes` it occupies, its CRC-32 checked; a compressed one (`np.savez_compressed`) is
/// inflated into `scratch`, which the caller may reuse across archives. Readers of many
/// files ([`crate::npy::parse_view`]) decode the elements straight into their own buffers.
pub fn visit_members(
    bytes: &[u8],
    scratch: &mut Vec<u8>,
    mut f: impl FnMut(&str, &[u8]) -> Result<(), String>,
) -> Result<(), String> {
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes))
        .map_err(|e| format!("not a valid .npz (zip) archive: {e}"))?;
    for i in 0..zip.len() {
        let mut m = zip
            .by_index(i)
            .map_err(|e| format!("cannot open member {i} of the .npz archive: {e}"))?;
        if m.is_dir() {
            continue;
        }
        let name = m
            .name()
            .map_err(|e| format!("bad member name in the .npz archive: {e}"))?
            .to_string();
        let key = name.strip_suffix(".npy").unwrap_or(&name).to_string();
        let stored = (m.compression() == zip::CompressionMethod::Stored && !m.encrypted())
            .then(|| m.data_start())
            .flatten()
            .and_then(|start| {
                let (a, n) = (
                    usize::try_from(start).ok()?,
                    usize::try_from(m.compressed_size()).ok()?,
                );
                bytes.get(a..a.checked_add(n)?)
            });
        match stored {
            Some(member) => {
                if crc32fast::hash(member) != m.crc32() {
                    return Err(format!("member `{name}` is damaged (CRC-32 mismatch)"));
                }
                f(&key, member)?;
            }
            None => {
                scratch.clear();
                scratch.reserve(m.size() as usize);
                m.read_to_end(scratch)
                    .map_err(|e| format!("cannot read member `{name}`: {e}"))?;
                f(&key, scratch)?;
            }
        }
    }
    Ok(())
}

/// Writes an `.npz` archive member by member into a temporary file beside the target; the
/// archive appears at the target path only on [`NpzWriter::finish`]. Dropping the writer
/// without finishing leaves no file behind.
pub struct NpzWriter {
    path: PathBuf,
    zip: Option<zip::ZipWriter<tempfile::NamedTempFile>>,
    method: zip::CompressionMethod,
    names: Vec<String>,
}

impl std::fmt::Debug for NpzWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NpzWriter")
            .field("path", &self.path)
            .field("names", &self.names)
            .finish()
    }
}

impl NpzWriter {
    /// An uncompressed archive (like `np.savez`): fastest to read and write.
    pub fn new(path: &Path) -> Result<Self, IoError> {
        Self::with_method(path, zip::CompressionMethod::Stored)
    }

    /// A deflate-compressed archive (like `np.savez_compressed`).
    pub fn compressed(path: &Path) -> Result<Self, IoError> {
        Self::with_method(path, zip::CompressionMethod::Deflated)
    }

    fn with_method(path: &Path, method: zip::CompressionMethod) -> Result<Self, IoError> {
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let tmp = tempfile::Builder::new()
            .permissions(crate::atomic::ordinary_permissions())
            .prefix(".grainwave-")
            .suffix(".tmp")
            .tempfile_in(dir)
            .map_err(|e| IoError::write(path, e))?;
        // removed by the Ctrl-C handler if the command is interrupted before `finish`
        crate::cleanup::register(tmp.path());
        Ok(NpzWriter {
            path: path.to_path_buf(),
            zip: Some(zip::ZipWriter::new(tmp)),
            method,
            names: Vec::new(),
        })
    }

    fn member(&mut self, name: &str, bytes: &[u8]) -> Result<(), IoError> {
        if name.is_empty() || name.contains('/') {
            return Err(IoError::format(
                &self.path,
                format!("array name `{name}` is not valid (non-empty, no `/`)"),
            ));
        }
        if self.names.iter().any(|n| n == name) {
            return Err(IoError::format(
                &self.path,
                format!("array `{name}` was added twice"),
            ));
        }
        let path = self.path.clone();
        let zip = self
            .zip
            .as_mut()
            .ok_or_else(|| IoError::format(&path, "the archive is already finished"))?;
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(self.method)
            .large_file(bytes.len() as u64 >= 0xFFFF_FFFF);
        let io = |e: zip::result::ZipError| IoError::write(&path, std::io::Error::other(e));
        zip.start_file(format!("{name}.npy"), opts).map_err(io)?;
        zip.write_all(bytes).map_err(|e| IoError::write(&path, e))?;
        self.names.push(name.to_string());
        Ok(())
    }

    /// Adds any array.
    pub fn add_array(&mut self, name: &str, array: &NpyArray) -> Result<(), IoError> {
        let bytes = npy::to_bytes(array).map_err(|m| IoError::format(&self.path, m))?;
        self.member(name, &bytes)
    }

    /// Adds an array of `shape` (C order) of any [`Element`] type.
    pub fn add<T: Element>(&mut self, name: &str, shape: &[usize], data: &[T]) -> Result<(), IoError> {
        let bytes = npy::slice_to_bytes(shape, data)
            .map_err(|m| IoError::format(&self.path, format!("array `{name}`: {m}")))?;
        self.member(name, &bytes)
    }

    /// Adds a float64 array of `shape` (C order).
    pub fn add_f64(&mut self, name: &str, shape: &[usize], data: &[f64]) -> Result<(), IoError> {
        self.add(name, shape, data)
    }

    /// Adds a 0-d float64 array.
    pub fn add_scalar_f64(&mut self, name: &str, value: f64) -> Result<(), IoError> {
        self.add(name, &[], &[value])
    }

    /// Adds a 0-d int64 array.
    pub fn add_scalar_i64(&mut self, name: &str, value: i64) -> Result<(), IoError> {
        self.add(name, &[], &[value])
    }

    /// Adds a 1-d unicode string array (`<U`).
    pub fn add_strings(&mut self, name: &str, values: &[impl AsRef<str>]) -> Result<(), IoError> {
        self.add_array(name, &NpyArray::strings(values))
    }

    /// Names added so far, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Completes the archive and moves it into place; returns its path.
    pub fn finish(mut self) -> Result<PathBuf, IoError> {
        let path = self.path.clone();
        let zip = self
            .zip
            .take()
            .ok_or_else(|| IoError::format(&path, "the archive is already finished"))?;
        let tmp = zip
            .finish()
            .map_err(|e| IoError::write(&path, std::io::Error::other(e)))?;
        tmp.as_file().sync_all().map_err(|e| IoError::write(&path, e))?;
        let tmp_path = tmp.path().to_path_buf();
        let placed = tmp.persist(&path).map_err(|e| IoError::write(&path, e.error));
        crate::cleanup::unregister(&tmp_path);
        placed?;
        Ok(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn archives_get_the_permissions_of_an_ordinary_file() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.npz");
        let mut w = NpzWriter::new(&p).unwrap();
        w.add("x", &[2], &[1.0f64, 2.0]).unwrap();
        w.finish().unwrap();
        let plain = dir.path().join("plain.txt");
        std::fs::File::create(&plain).unwrap();
        let mode = |f: &Path| std::fs::metadata(f).unwrap().permissions().mode() & 0o777;
        // as File::create under the same umask (0644 as a rule), not a temporary's 0600
        assert_eq!(mode(&p), mode(&plain));
    }

    #[test]
    fn stored_members_are_slices_checked_by_crc_and_compressed_ones_inflate_alike() {
        let dir = tempfile::tempdir().unwrap();
        let x: Vec<f64> = (0..500).map(|i| (i as f64 * 0.1).cos()).collect();
        let mut members = Vec::new();
        for compressed in [false, true] {
            let p = dir.path().join(format!("m{compressed}.npz"));
            let mut w = if compressed {
                NpzWriter::compressed(&p).unwrap()
            } else {
                NpzWriter::new(&p).unwrap()
            };
            w.add_f64("t_s", &[500], &x).unwrap();
            w.finish().unwrap();
            let bytes = std::fs::read(&p).unwrap();
            let mut got = Vec::new();
            visit_members(&bytes, &mut Vec::new(), |k, m| {
                got.push((k.to_string(), m.to_vec()));
                Ok(())
            })
            .unwrap();
            members.push(got);
            if !compressed {
                // one payload byte changed: the stored member no longer matches its CRC-32
                let mut bad = bytes.clone();
                let at = bytes.windows(8).position(|w| w == x[250].to_le_bytes()).unwrap();
                bad[at] ^= 1;
                let e = visit_members(&bad, &mut Vec::new(), |_, _| Ok(())).unwrap_err();
                assert!(e.contains("t_s.npy") && e.contains("CRC-32"), "{e}");
            }
        }
        assert_eq!(members[0], members[1]);
        assert_eq!(members[0][0].0, "t_s");
        assert_eq!(npy::parse(&members[0][0].1).unwrap().into_f64().unwrap(), x);
    }

    #[test]
    fn roundtrip_stored_and_compressed() {
        let dir = tempfile::tempdir().unwrap();
        for compressed in [false, true] {
            let p = dir.path().join(format!("a{compressed}.npz"));
            let mut w = if compressed {
                NpzWriter::compressed(&p).unwrap()
            } else {
                NpzWriter::new(&p).unwrap()
            };
            let x: Vec<f64> = (0..1000).map(|i| (i as f64).sin()).collect();
            w.add_f64("x", &[10, 100], &x).unwrap();
            w.add("n", &[2], &[1i16, -2]).unwrap();
            w.add_strings("names", &["a", "bc"]).unwrap();
            w.add_scalar_f64("dt_s", 1e-6).unwrap();
            assert!(w.add_f64("x", &[1], &[0.0]).is_err());
            assert!(!p.exists());
            w.finish().unwrap();
            let m = read(&p).unwrap();
            assert_eq!(m["x"].shape, vec![10, 100]);
            assert_eq!(m["x"].as_f64().unwrap(), &x[..]);
            assert_eq!(m["n"].to_f64().unwrap(), vec![1.0, -2.0]);
            assert_eq!(m["names"].as_strings().unwrap(), &["a", "bc"]);
            assert_eq!(m["dt_s"].scalar(), Some(1e-6));
        }
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 2, "no temporaries left");
    }

    #[test]
    fn dropped_writer_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.npz");
        {
            let mut w = NpzWriter::new(&p).unwrap();
            w.add_f64("x", &[1], &[1.0]).unwrap();
        }
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn bad_archive_is_reported() {
        let e = read_bytes(b"PK\x03\x04 garbage").unwrap_err();
        assert!(e.contains("zip"), "{e}");
    }
}
