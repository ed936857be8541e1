//! Conversions between Python objects, JSON/TOML values and NumPy arrays.
use crate::errors;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// A JSON value as Python objects (objects → dict, arrays → list, null → None).
pub fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value as J;
    Ok(match v {
        J::Null => py.None().into_bound(py),
        J::Bool(b) => b.into_bound_py_any(py)?,
        J::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_bound_py_any(py)?
            } else if let Some(u) = n.as_u64() {
                u.into_bound_py_any(py)?
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py)?
            }
        }
        J::String(s) => s.into_bound_py_any(py)?,
        J::Array(a) => {
            let items = a
                .iter()
                .map(|x| json_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        J::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// Any serialisable value (a summary, a fit) as Python objects.
pub fn to_py<'py, T: serde::Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    let j = serde_json::to_value(v).map_err(|e| errors::value(format!("cannot convert: {e}")))?;
    json_to_py(py, &j)
}

/// A TOML value as Python objects.
pub fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    use toml::Value as T;
    Ok(match v {
        T::String(s) => s.into_bound_py_any(py)?,
        T::Integer(i) => i.into_bound_py_any(py)?,
        T::Float(f) => f.into_bound_py_any(py)?,
        T::Boolean(b) => b.into_bound_py_any(py)?,
        T::Datetime(d) => d.to_string().into_bound_py_any(py)?,
        T::Array(a) => {
            let items = a
                .iter()
                .map(|x| toml_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        T::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, toml_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A Python value as TOML: bool, int, float (and NumPy scalars), str (and paths), lists,
/// tuples and NumPy arrays, dicts. `key` names the value in errors. Dotted dict keys
/// (`{"striker.velocity": 0.1}`) become nested tables.
pub fn py_to_toml(
    obj: &Bound<'_, PyAny>,
    key: &str,
    err: &dyn Fn(&str, String) -> PyErr,
) -> PyResult<toml::Value> {
    use toml::Value as T;
    if obj.is_none() {
        return Err(err(
            key,
            "None has no TOML form: leave the key out to get its default".into(),
        ));
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(T::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        return obj
            .extract::<i64>()
            .map(T::Integer)
            .map_err(|_| err(key, "the integer does not fit in 64 bits".into()));
    }
    if obj.is_instance_of::<PyFloat>() {
        let f: f64 = obj.extract()?;
        return finite(f, key, err);
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(T::String(obj.extract()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return Ok(T::Table(dict_to_table(d, key, err)?));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, item) in obj.try_iter()?.enumerate() {
            out.push(py_to_toml(&item?, &format!("{key}.{i}"), err)?);
        }
        return Ok(T::Array(out));
    }
    let py = obj.py();
    // os.PathLike
    if obj.hasattr("__fspath__")? {
        let s: String = py.import("os")?.call_method1("fspath", (obj,))?.extract()?;
        return Ok(T::String(s));
    }
    // NumPy arrays and scalars: through .tolist() / .item()
    if obj.hasattr("tolist")? && obj.hasattr("dtype")? {
        let plain = obj.call_method0("tolist")?;
        if plain.is_instance_of::<PyList>()
            || plain.is_instance_of::<PyFloat>()
            || plain.is_instance_of::<PyInt>()
            || plain.is_instance_of::<PyBool>()
            || plain.is_instance_of::<PyString>()
        {
            return py_to_toml(&plain, key, err);
        }
    }
    if obj.hasattr("__index__")? {
        let i: i64 = obj.call_method0("__index__")?.extract()?;
        return Ok(T::Integer(i));
    }
    if obj.hasattr("__float__")? {
        let f: f64 = obj.call_method0("__float__")?.extract()?;
        return finite(f, key, err);
    }
    let tname = obj.get_type().name()?.to_string();
    Err(err(
        key,
        format!("a {tname} has no TOML form: use a number, string, bool, list or dict"),
    ))
}

fn finite(f: f64, key: &str, err: &dyn Fn(&str, String) -> PyErr) -> PyResult<toml::Value> {
    if !f.is_finite() {
        return Err(err(key, format!("{f} is not a finite number")));
    }
    Ok(toml::Value::Float(f))
}

/// A dict as a TOML table; dotted keys become nested tables.
pub fn dict_to_table(
    d: &Bound<'_, PyDict>,
    prefix: &str,
    err: &dyn Fn(&str, String) -> PyErr,
) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let Ok(k) = k.extract::<String>() else {
            return Err(err(prefix, format!("the key {} is not a string", k.repr()?)));
        };
        let full = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        let value = py_to_toml(&v, &full, err)?;
        let segs: Vec<&str> = k.split('.').collect();
        insert_path(&mut t, &segs, value, &full, err)?;
    }
    Ok(t)
}

fn insert_path(
    t: &mut toml::Table,
    segs: &[&str],
    value: toml::Value,
    full: &str,
    err: &dyn Fn(&str, String) -> PyErr,
) -> PyResult<()> {
    if segs.iter().any(|s| s.is_empty()) {
        return Err(err(full, "empty part in a dotted key".into()));
    }
    if segs.len() == 1 {
        match (t.get_mut(segs[0]), value) {
            (Some(toml::Value::Table(old)), toml::Value::Table(new)) => {
                for (k, v) in new {
                    old.insert(k, v);
                }
            }
            (_, v) => {
                t.insert(segs[0].to_string(), v);
            }
        }
        return Ok(());
    }
    let child = t
        .entry(segs[0].to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    match child {
        toml::Value::Table(c) => insert_path(c, &segs[1..], value, full, err),
        _ => Err(err(full, format!("`{}` is both a value and a table", segs[0]))),
    }
}

/// A 1-D float64 array.
pub fn arr1<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    v.into_pyarray(py)
}

/// A 1-D array of optional values, `None` as NaN.
pub fn arr1_opt<'py>(py: Python<'py>, v: &[Option<f64>]) -> Bound<'py, PyArray1<f64>> {
    v.iter()
        .map(|x| x.unwrap_or(f64::NAN))
        .collect::<Vec<_>>()
        .into_pyarray(py)
}

/// A 2-D array from row-major data.
pub fn arr2<'py, T: numpy::Element>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    v: Vec<T>,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    let a = Array2::from_shape_vec((rows, cols), v)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("array shape: {e}")))?;
    Ok(a.into_pyarray(py))
}

/// Checks that every sample is finite; names the argument and the first bad index.
pub fn check_finite(x: &[f64], name: &str) -> PyResult<()> {
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(errors::value(format!(
            "`{name}`[{i}] is {}: the samples must be finite numbers",
            x[i]
        )));
    }
    Ok(())
}

/// A contiguous copy-free view when possible.
pub fn slice_of<'a>(a: &'a numpy::ndarray::ArrayView1<'a, f64>) -> std::borrow::Cow<'a, [f64]> {
    match a.as_slice() {
        Some(s) => std::borrow::Cow::Borrowed(s),
        None => std::borrow::Cow::Owned(a.to_vec()),
    }
}
