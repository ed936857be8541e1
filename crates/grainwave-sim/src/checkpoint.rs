//! Checkpoint files: a [`grainwave_dem::Checkpoint`] as an uncompressed `.npz` archive
//! (`np.load("checkpoint.npz")`), every float stored as binary float64, so a restored run
//! continues bit for bit.
//!
//! Besides the engine's arrays (see [`grainwave_dem::system`]'s checkpoint module: `format`
//! = `"grainwave.checkpoint.v1"`, `step_count`, `time_s`, `position_x`, `history_ft_x`, ...)
//! the archive holds:
//!
//! | array | meaning |
//! |---|---|
//! | `scenario_physics` | the physics part of the resolved scenario, one `key = value` per entry ([`crate::scenario::physics`]) |
//! | `scenario_name` | the scenario file it was written for |
//! | `threads` | the rayon thread count of the run (bit-for-bit continuation needs the same) |
//! | `grainwave_version` | the program version that wrote it |
//!
//! The file is written atomically (a temporary file renamed into place), so a run killed
//! while writing leaves the previous checkpoint intact. Reading checks the zip's CRCs (a
//! truncated or corrupted file is an error naming the file), the format version and every
//! array's type.
use grainwave_dem::{CHECKPOINT_FORMAT, Checkpoint, CheckpointArray};
use grainwave_io::IoError;
use grainwave_io::npy::{NpyArray, NpyData};
use grainwave_io::npz::{self, NpzWriter};
use std::path::Path;

/// A checkpoint with what it was written for.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckpointFile {
    /// the engine state
    pub checkpoint: Checkpoint,
    /// `key = value` lines of the physics part of the scenario
    pub physics: Vec<String>,
    /// the scenario file's name
    pub scenario: String,
    /// rayon threads of the run that wrote it
    pub threads: usize,
    /// grainwave version that wrote it
    pub version: String,
}

const META: [&str; 4] = [
    "scenario_physics",
    "scenario_name",
    "threads",
    "grainwave_version",
];

/// Writes `file` to `path` atomically.
pub fn write(path: &Path, file: &CheckpointFile) -> Result<(), IoError> {
    let mut w = NpzWriter::new(path)?;
    for (name, a) in &file.checkpoint.arrays {
        if META.contains(&name.as_str()) {
            return Err(IoError::format(
                path,
                format!("the engine checkpoint uses the reserved name `{name}`"),
            ));
        }
        let n = a.len();
        match a {
            CheckpointArray::F64(v) => w.add(name, &[n], v)?,
            CheckpointArray::U64(v) => w.add(name, &[n], v)?,
            CheckpointArray::U32(v) => w.add(name, &[n], v)?,
            CheckpointArray::U16(v) => w.add(name, &[n], v)?,
            CheckpointArray::Bool(v) => w.add(name, &[n], v)?,
            CheckpointArray::Str(v) => w.add_strings(name, v)?,
        }
    }
    w.add_strings("scenario_physics", &file.physics)?;
    w.add_strings("scenario_name", &[&file.scenario])?;
    w.add("threads", &[1], &[file.threads as u64])?;
    w.add_strings("grainwave_version", &[&file.version])?;
    w.finish()?;
    Ok(())
}

fn strings(
    path: &Path,
    arrays: &std::collections::BTreeMap<String, NpyArray>,
    name: &str,
) -> Result<Vec<String>, IoError> {
    arrays
        .get(name)
        .and_then(|a| a.as_strings())
        .map(|s| s.to_vec())
        .ok_or_else(|| {
            IoError::format(
                path,
                format!("array `{name}` is missing or not strings: not a grainwave checkpoint"),
            )
        })
}

/// Reads a checkpoint file; errors name the file and what is wrong (not an archive,
/// truncated, another format or version, a missing or mistyped array).
pub fn read(path: &Path) -> Result<CheckpointFile, IoError> {
    let bytes = std::fs::read(path).map_err(|e| IoError::read(path, e))?;
    let mut arrays = npz::read_bytes(&bytes).map_err(|m| {
        IoError::format(
            path,
            format!("not a readable checkpoint ({m}); the file may be truncated or corrupted"),
        )
    })?;
    let format = strings(path, &arrays, "format")?;
    match format.as_slice() {
        [f] if f == CHECKPOINT_FORMAT => {}
        [f] => {
            return Err(IoError::format(
                path,
                format!(
                    "checkpoint format \"{f}\"; this grainwave ({}) reads \"{CHECKPOINT_FORMAT}\"",
                    env!("CARGO_PKG_VERSION")
                ),
            ));
        }
        _ => return Err(IoError::format(path, "array `format` must hold one string")),
    }
    let physics = strings(path, &arrays, "scenario_physics")?;
    let scenario = strings(path, &arrays, "scenario_name")?.concat();
    let version = strings(path, &arrays, "grainwave_version")?.concat();
    let threads = match arrays.get("threads").map(|a| &a.data) {
        Some(NpyData::U64(v)) if v.len() == 1 => v[0] as usize,
        _ => return Err(IoError::format(path, "array `threads` must hold one uint64")),
    };
    for m in META {
        arrays.remove(m);
    }
    let mut checkpoint = Checkpoint::default();
    for (name, a) in arrays {
        if a.shape.len() > 1 {
            return Err(IoError::format(
                path,
                format!(
                    "array `{name}` has shape {:?}; checkpoint arrays are one-dimensional",
                    a.shape
                ),
            ));
        }
        let v = match a.data {
            NpyData::F64(v) => CheckpointArray::F64(v),
            NpyData::U64(v) => CheckpointArray::U64(v),
            NpyData::U32(v) => CheckpointArray::U32(v),
            NpyData::U16(v) => CheckpointArray::U16(v),
            NpyData::Bool(v) => CheckpointArray::Bool(v),
            NpyData::Str(v) => CheckpointArray::Str(v),
            other => {
                return Err(IoError::format(
                    path,
                    format!(
                        "array `{name}` is {}; a checkpoint holds float64, uint64/32/16, bool and str arrays",
                        other.dtype_name()
                    ),
                ));
            }
        };
        checkpoint.arrays.insert(name, v);
    }
    Ok(CheckpointFile {
        checkpoint,
        physics,
        scenario,
        threads,
        version,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> CheckpointFile {
        let mut cp = Checkpoint::default();
        cp.arrays.insert(
            "format".into(),
            CheckpointArray::Str(vec![CHECKPOINT_FORMAT.into()]),
        );
        let tricky = vec![
            0.1 + 0.2,
            -0.0,
            1e-310,
            f64::MAX,
            f64::INFINITY,
            std::f64::consts::PI,
        ];
        cp.arrays.insert("x".into(), CheckpointArray::F64(tricky));
        cp.arrays
            .insert("n".into(), CheckpointArray::U64(vec![u64::MAX, 3]));
        cp.arrays.insert("j".into(), CheckpointArray::U32(vec![]));
        cp.arrays.insert("names".into(), CheckpointArray::Str(vec![]));
        cp.arrays.insert("s".into(), CheckpointArray::U16(vec![1, 2]));
        cp.arrays
            .insert("b".into(), CheckpointArray::Bool(vec![true, false]));
        CheckpointFile {
            checkpoint: cp,
            physics: vec!["simulation.seed = 1".into()],
            scenario: "a.toml".into(),
            threads: 2,
            version: "0".into(),
        }
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("checkpoint.npz");
        let f = sample();
        write(&p, &f).unwrap();
        let g = read(&p).unwrap();
        assert_eq!(f.physics, g.physics);
        assert_eq!(f.threads, g.threads);
        for (name, a) in &f.checkpoint.arrays {
            match (a, &g.checkpoint.arrays[name]) {
                (CheckpointArray::F64(x), CheckpointArray::F64(y)) => {
                    assert!(x.iter().zip(y).all(|(a, b)| a.to_bits() == b.to_bits()), "{name}");
                    assert_eq!(x.len(), y.len());
                }
                (x, y) => assert_eq!(x, y, "{name}"),
            }
        }
        assert_eq!(f.checkpoint.arrays.len(), g.checkpoint.arrays.len());
    }

    #[test]
    fn truncated_corrupted_and_foreign_files_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("checkpoint.npz");
        write(&p, &sample()).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        let q = dir.path().join("cut.npz");
        std::fs::write(&q, &bytes[..bytes.len() * 2 / 3]).unwrap();
        let e = read(&q).unwrap_err().to_string();
        assert!(e.contains("cut.npz") && e.contains("truncated"), "{e}");
        // flip a byte inside the data: the member's CRC catches it
        let mut bad = bytes.clone();
        let k = bytes
            .windows(8)
            .position(|w| w == 0.3f64.to_le_bytes() || w == (0.1f64 + 0.2).to_le_bytes())
            .unwrap();
        bad[k] ^= 0x55;
        std::fs::write(&q, &bad).unwrap();
        let e = read(&q).unwrap_err().to_string();
        assert!(e.contains("cut.npz") && e.contains("corrupted"), "{e}");
        // a state file is not a checkpoint
        let mut w = NpzWriter::new(&q).unwrap();
        w.add_f64("position", &[1, 2], &[0.0, 0.0]).unwrap();
        w.finish().unwrap();
        let e = read(&q).unwrap_err().to_string();
        assert!(
            e.contains("`format`") && e.contains("not a grainwave checkpoint"),
            "{e}"
        );
        // another version
        let mut f = sample();
        f.checkpoint.arrays.insert(
            "format".into(),
            CheckpointArray::Str(vec!["grainwave.checkpoint.v2".into()]),
        );
        write(&q, &f).unwrap();
        let e = read(&q).unwrap_err().to_string();
        assert!(e.contains("v2") && e.contains(CHECKPOINT_FORMAT), "{e}");
    }
}
