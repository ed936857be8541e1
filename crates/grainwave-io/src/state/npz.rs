//! Particle states as NumPy `.npz` archives (`np.load("state.npz")`), one array per
//! quantity:
//!
//! | array | shape | dtype | meaning |
//! |---|---|---|---|
//! | `position` | (N, D) | float64 | centres [m] |
//! | `velocity` | (N, D) | float64 | velocities [m/s] |
//! | `radius` | (N,) | float64 | radii [m] |
//! | `angular_velocity` | (N, 3) | float64 | ω [rad/s] (optional) |
//! | `species` | (N,) | int64 | index into `species_names` (optional) |
//! | `species_names` | (S,) | str | the species table (optional) |
//! | `fixed` | (N,) | bool | held fixed (optional) |
//! | `id` | (N,) | int64 | particle ids (optional; unique, ≥ 0; without it particle i has id i) |
//! | `mass` | (N,) | float64 | masses [kg] (optional) |
//! | `box_lo`, `box_hi` | (D,) | float64 | box corners [m] (optional) |
//! | `periodic` | (D,) | bool | periodic axes (optional) |
//! | `time_s` | () | float64 | time of the state [s] (optional) |
//! | `dimension` | () | int64 | D |
//!
//! Only `position` and `radius` are required when reading; numeric arrays of any dtype are
//! accepted. Errors name the array and the particle.
use super::{MAX_PARTICLE_ID, StateBox, StateTable};
use crate::IoError;
use crate::npy::{NpyArray, NpyData};
use crate::npz::NpzWriter;
use std::collections::BTreeMap;
use std::path::Path;

/// Writes a state as `.npz` (atomically).
pub fn write_npz(path: &Path, t: &StateTable) -> Result<(), IoError> {
    let n = t.len();
    let d = t.dimension();
    let rows = |a: &[Vec<f64>]| -> Vec<f64> {
        let mut v = Vec::with_capacity(n * a.len());
        for i in 0..n {
            for col in a {
                v.push(col[i]);
            }
        }
        v
    };
    let mut w = NpzWriter::new(path)?;
    w.add_f64("position", &[n, d], &rows(&t.pos))?;
    let vel = if t.vel.is_empty() {
        vec![vec![0.0; n]; d]
    } else {
        t.vel.clone()
    };
    w.add_f64("velocity", &[n, d], &rows(&vel))?;
    w.add_f64("radius", &[n], &t.radius)?;
    if !t.omega.is_empty() {
        w.add_f64("angular_velocity", &[n, 3], &rows(&t.omega))?;
    }
    let names = t.species_table();
    if !t.species.is_empty() {
        let idx: Vec<i64> = t
            .species
            .iter()
            .map(|s| names.iter().position(|x| x == s).unwrap_or(0) as i64)
            .collect();
        w.add("species", &[n], &idx)?;
    } else if !t.types.is_empty() {
        let idx: Vec<i64> = t.types.iter().map(|&k| k as i64 - 1).collect();
        w.add("species", &[n], &idx)?;
    }
    if !names.is_empty() {
        w.add_strings("species_names", &names)?;
    }
    if !t.fixed.is_empty() {
        w.add("fixed", &[n], &t.fixed)?;
    }
    if !t.id.is_empty() {
        let ids: Vec<i64> = t.id.iter().map(|&k| k as i64).collect();
        w.add("id", &[n], &ids)?;
    }
    if !t.mass.is_empty() {
        w.add_f64("mass", &[n], &t.mass)?;
    }
    if let Some(b) = &t.simbox {
        w.add_f64("box_lo", &[d], &b.lo)?;
        w.add_f64("box_hi", &[d], &b.hi)?;
        if let Some(p) = &b.periodic {
            w.add("periodic", &[d], p)?;
        }
    }
    if let Some(ts) = t.time_s {
        w.add_scalar_f64("time_s", ts)?;
    }
    w.add_scalar_i64("dimension", d as i64)?;
    w.finish()?;
    Ok(())
}

/// Reads a `.npz` state with `dim` position components.
pub fn read_npz(path: &Path, dim: usize) -> Result<StateTable, IoError> {
    let arrays = crate::npz::read(path)?;
    from_arrays(&arrays, dim).map_err(|m| IoError::format(path, m))
}

/// An array's shape and its values as f64.
type Shaped = (Vec<usize>, Vec<f64>);

fn numbers(arrays: &BTreeMap<String, NpyArray>, name: &str) -> Result<Option<Shaped>, String> {
    let Some(a) = arrays.get(name) else {
        return Ok(None);
    };
    let v = a
        .to_f64()
        .ok_or_else(|| format!("array `{name}` holds {}, not numbers", a.data.dtype_name()))?;
    Ok(Some((a.shape.clone(), v)))
}

/// The `id` array as ids: integers (any integer dtype, or floats with whole values below
/// 2^53), each in 0..=[`MAX_PARTICLE_ID`], unique; the error names the particle.
fn ids(a: &NpyArray, n: usize) -> Result<Vec<u64>, String> {
    let bad = |i: usize, v: String| {
        format!("`id` of particle {i} is {v}; ids are whole numbers from 0 to {MAX_PARTICLE_ID}")
    };
    let signed = |v: &mut dyn Iterator<Item = i64>| -> Result<Vec<u64>, String> {
        v.enumerate()
            .map(|(i, k)| u64::try_from(k).map_err(|_| bad(i, k.to_string())))
            .collect()
    };
    let out: Vec<u64> = match &a.data {
        NpyData::I64(v) => signed(&mut v.iter().copied())?,
        NpyData::I32(v) => signed(&mut v.iter().map(|&k| k as i64))?,
        NpyData::I16(v) => signed(&mut v.iter().map(|&k| k as i64))?,
        NpyData::I8(v) => signed(&mut v.iter().map(|&k| k as i64))?,
        NpyData::U64(v) => v.clone(),
        NpyData::U32(v) => v.iter().map(|&k| k as u64).collect(),
        NpyData::U16(v) => v.iter().map(|&k| k as u64).collect(),
        NpyData::U8(v) => v.iter().map(|&k| k as u64).collect(),
        NpyData::F64(_) | NpyData::F32(_) => {
            let v = a.to_f64().unwrap_or_default();
            v.iter()
                .enumerate()
                .map(|(i, &x)| {
                    if x >= 0.0 && x.fract() == 0.0 && x < 9_007_199_254_740_992.0 {
                        Ok(x as u64)
                    } else {
                        Err(bad(i, x.to_string()))
                    }
                })
                .collect::<Result<_, _>>()?
        }
        other => return Err(format!("array `id` holds {}, not integers", other.dtype_name())),
    };
    if out.len() != n {
        return Err(format!("`id` has {} values for {n} particles", out.len()));
    }
    if let Some(i) = out.iter().position(|&k| k > MAX_PARTICLE_ID) {
        return Err(bad(i, out[i].to_string()));
    }
    if let Some((i, j)) = super::first_duplicate(&out) {
        return Err(format!(
            "`id`: particles {i} and {j} (counting from 0) both have id {}; ids must be unique",
            out[i]
        ));
    }
    Ok(out)
}

/// Builds the table from the arrays of an archive.
pub fn from_arrays(arrays: &BTreeMap<String, NpyArray>, dim: usize) -> Result<StateTable, String> {
    let found = || arrays.keys().cloned().collect::<Vec<_>>().join(", ");
    let (shape, pos) =
        numbers(arrays, "position")?.ok_or_else(|| format!("no `position` array (found: {})", found()))?;
    let (n, d) = match shape.as_slice() {
        [n, d] => (*n, *d),
        [n] if dim == 1 => (*n, 1),
        s => return Err(format!("`position` has shape {s:?}; expected (N, {dim})")),
    };
    if d != dim {
        return Err(format!("`position` has {d} columns, but the scenario is {dim}-D"));
    }
    let (rshape, radius) =
        numbers(arrays, "radius")?.ok_or_else(|| format!("no `radius` array (found: {})", found()))?;
    if rshape.iter().product::<usize>() != n {
        return Err(format!("`radius` has {} values for {n} particles", radius.len()));
    }
    let cols = |name: &str, v: &[f64], k: usize| -> Result<Vec<Vec<f64>>, String> {
        if v.len() != n * k {
            return Err(format!("`{name}` has {} values; expected {n} × {k}", v.len()));
        }
        if let Some(q) = v.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "`{name}` of particle {} (column {}) is {}, not a finite number",
                q / k,
                q % k,
                v[q]
            ));
        }
        Ok((0..k).map(|c| (0..n).map(|i| v[i * k + c]).collect()).collect())
    };
    let mut t = StateTable {
        pos: cols("position", &pos, d)?,
        radius: cols("radius", &radius, 1)?.remove(0),
        ..Default::default()
    };
    if let Some(i) = t.radius.iter().position(|&r| r <= 0.0) {
        return Err(format!(
            "`radius` of particle {i} is {} m; radii must be > 0",
            t.radius[i]
        ));
    }
    t.vel = match numbers(arrays, "velocity")? {
        Some((_, v)) => cols("velocity", &v, d)?,
        None => vec![vec![0.0; n]; d],
    };
    if let Some((_, v)) = numbers(arrays, "angular_velocity")? {
        t.omega = cols("angular_velocity", &v, 3)?;
    }
    if let Some(a) = arrays.get("species_names") {
        t.species_names = a
            .as_strings()
            .ok_or_else(|| "`species_names` must hold strings".to_string())?
            .to_vec();
    }
    if let Some((_, v)) = numbers(arrays, "species")? {
        let idx = cols("species", &v, 1)?.remove(0);
        for (i, &k) in idx.iter().enumerate() {
            if k < 0.0 || k.fract() != 0.0 {
                return Err(format!("`species` of particle {i} is {k}; expected an index ≥ 0"));
            }
            if t.species_names.is_empty() {
                t.types.push(k as u32 + 1);
            } else {
                let name = t.species_names.get(k as usize).ok_or_else(|| {
                    format!(
                        "`species` of particle {i} is {k}, but `species_names` has {} entries",
                        t.species_names.len()
                    )
                })?;
                t.species.push(name.clone());
            }
        }
    }
    if let Some(a) = arrays.get("fixed") {
        t.fixed = match &a.data {
            NpyData::Bool(v) => v.clone(),
            _ => a
                .to_f64()
                .ok_or_else(|| "`fixed` must be boolean or numeric".to_string())?
                .iter()
                .map(|&x| x != 0.0)
                .collect(),
        };
    }
    if let Some(a) = arrays.get("id") {
        t.id = ids(a, n)?;
    }
    if let Some((_, v)) = numbers(arrays, "mass")? {
        t.mass = cols("mass", &v, 1)?.remove(0);
    }
    if let (Some((_, lo)), Some((_, hi))) = (numbers(arrays, "box_lo")?, numbers(arrays, "box_hi")?) {
        let periodic = arrays.get("periodic").map(|a| match &a.data {
            NpyData::Bool(v) => v.clone(),
            _ => a.to_f64().unwrap_or_default().iter().map(|&x| x != 0.0).collect(),
        });
        t.simbox = Some(StateBox { lo, hi, periodic });
    }
    t.time_s = numbers(arrays, "time_s")?.and_then(|(_, v)| v.first().copied());
    t.validate()?;
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_arrays_and_nan_are_named() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("bad.npz");
        let mut w = NpzWriter::new(&p).unwrap();
        w.add_f64("position", &[2, 2], &[0.0, 0.0, 1.0, f64::NAN])
            .unwrap();
        w.finish().unwrap();
        let e = read_npz(&p, 2).unwrap_err().to_string();
        assert!(e.contains("bad.npz") && e.contains("no `radius`"), "{e}");
        let mut w = NpzWriter::new(&p).unwrap();
        w.add_f64("position", &[2, 2], &[0.0, 0.0, 1.0, f64::NAN])
            .unwrap();
        w.add_f64("radius", &[2], &[1.0, 1.0]).unwrap();
        w.finish().unwrap();
        let e = read_npz(&p, 2).unwrap_err().to_string();
        assert!(e.contains("particle 1") && e.contains("NaN"), "{e}");
        let e = read_npz(&p, 3).unwrap_err().to_string();
        assert!(e.contains("3-D"), "{e}");
    }
}
