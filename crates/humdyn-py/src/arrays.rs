//! The numpy side of the boundary: array arguments checked before use
//! (float64 dtype, shape, finite values; a `ValueError` naming the
//! argument, what was expected and what was found), the arrays returned
//! (owned copies), and the conversion of engine errors and closed choices
//! to `ValueError`.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A closed choice (a sex, a formulation ...) by its name; a ValueError
/// naming the argument and the choices otherwise.
pub(crate) fn choice<T: std::str::FromStr<Err = humdyn::UnknownChoice>>(argument: &str, name: &str) -> PyResult<T> {
    name.parse().map_err(|e| PyValueError::new_err(format!("{argument}: {e}")))
}

/// An engine error as a Python exception: its message and each of its
/// causes', `outer: cause: cause`.
pub(crate) fn value_error(e: impl std::error::Error) -> PyErr {
    let mut message = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        message.push_str(&format!(": {c}"));
        cause = c.source();
    }
    PyValueError::new_err(message)
}

/// `x` as a vector of `n` finite float64 values, `n` being the model's
/// size `what` (nq or nv).
pub(crate) fn vector(name: &str, x: &Bound<'_, PyAny>, (n, what): (usize, &str)) -> PyResult<Vec<f64>> {
    // the common case first: a float64 vector of the right length
    if let Ok(a) = x.extract::<PyReadonlyArray1<'_, f64>>()
        && a.len() == n
    {
        let v = match a.as_slice() {
            Ok(s) => s.to_vec(),
            Err(_) => a.as_array().to_vec(),
        };
        finite(name, &v)?;
        return Ok(v);
    }
    let array = float_array(name, x)?;
    let shape = array.shape().to_vec();
    if shape != [n] {
        return Err(PyValueError::new_err(format!(
            "{name}: expected shape ({n},) ({what} = {n}), got {}",
            shape_text(&shape)
        )));
    }
    let a: PyReadonlyArray1<'_, f64> = array.as_any().extract()?;
    let v = a.as_array().to_vec();
    finite(name, &v)?;
    Ok(v)
}

/// `x` as `T` rows of `n` float64 values (`n` the model's size `what`, `T`
/// given by `rows` or any): its row count and the array, borrowed
/// read-only (see [`rows_of`]).
pub(crate) fn matrix<'py>(
    name: &str,
    x: &Bound<'py, PyAny>,
    (n, what): (usize, &str),
    rows: Option<usize>,
) -> PyResult<(usize, PyReadonlyArray2<'py, f64>)> {
    let array = float_array(name, x)?;
    let shape = array.shape().to_vec();
    let ok = shape.len() == 2 && shape[1] == n && rows.is_none_or(|t| shape[0] == t);
    if !ok {
        let t = rows.map_or("T".to_string(), |t| t.to_string());
        return Err(PyValueError::new_err(format!(
            "{name}: expected shape ({t}, {n}) ({what} = {n}), got {}",
            shape_text(&shape)
        )));
    }
    Ok((shape[0], array.as_any().extract()?))
}

/// The values of a T × n array, row-major: borrowed when it is
/// C-contiguous, else copied into `keep`; all finite.
pub(crate) fn rows_of<'a>(name: &str, a: &'a PyReadonlyArray2<'_, f64>, keep: &'a mut Vec<f64>) -> PyResult<&'a [f64]> {
    let values = match a.as_slice() {
        Ok(s) => s,
        Err(_) => {
            *keep = a.as_array().iter().copied().collect();
            keep.as_slice()
        }
    };
    finite(name, values)?;
    Ok(values)
}

/// The float64 numpy array `x` is (or that a list or tuple of numbers
/// converts to); other arrays' dtypes are refused rather than cast.
pub(crate) fn float_array<'py>(name: &str, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, numpy::PyUntypedArray>> {
    let py = x.py();
    let numpy = py.import("numpy")?;
    let is_array = x.is_instance(&numpy.getattr("ndarray")?)?;
    let array = if is_array {
        x.clone()
    } else if x.is_instance_of::<pyo3::types::PyList>() || x.is_instance_of::<pyo3::types::PyTuple>() {
        numpy.call_method1("asarray", (x, "float64")).map_err(|_| {
            PyValueError::new_err(format!("{name}: expected numbers (a float64 array), got a sequence that is not"))
        })?
    } else {
        let kind = x.get_type().name().map(|n| n.to_string()).unwrap_or_default();
        return Err(PyValueError::new_err(format!("{name}: expected a float64 numpy array, got {kind}")));
    };
    let dtype = array.getattr("dtype")?.str()?.to_string();
    if dtype != "float64" {
        return Err(PyValueError::new_err(format!(
            "{name}: expected dtype float64, got {dtype} (convert with numpy.asarray(x, dtype=float))"
        )));
    }
    Ok(array.cast_into::<numpy::PyUntypedArray>()?)
}

pub(crate) fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        s => format!("({})", s.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

pub(crate) fn finite(name: &str, x: &[f64]) -> PyResult<()> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(k) => Err(PyValueError::new_err(format!("{name}: entry {k} is {}, expected a finite number", x[k]))),
        None => Ok(()),
    }
}

pub(crate) fn vector_out<'py>(py: Python<'py>, x: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, x)
}

fn matrix_out<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    row_major: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat = PyArray1::from_vec(py, row_major);
    flat.reshape([rows, cols])
}

/// An nalgebra matrix (any size and storage) as a 2-D numpy array
/// (row-major copy).
pub(crate) fn dmatrix_out<'py, R, C, St>(
    py: Python<'py>,
    m: &nalgebra::Matrix<f64, R, C, St>,
) -> PyResult<Bound<'py, PyArray2<f64>>>
where
    R: nalgebra::Dim,
    C: nalgebra::Dim,
    St: nalgebra::RawStorage<f64, R, C>,
{
    let (r, c) = m.shape();
    let mut v = Vec::with_capacity(r * c);
    for i in 0..r {
        for j in 0..c {
            v.push(m[(i, j)]);
        }
    }
    matrix_out(py, r, c, v)
}

/// A run's samples as `(columns, samples)`.
pub(crate) fn recording_out<'py>(
    py: Python<'py>,
    r: &humdyn::sim::Recording,
) -> PyResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
    let values: Vec<f64> = r.rows().flat_map(|row| row.iter().copied()).collect();
    Ok((r.columns().to_vec(), matrix_out(py, r.len(), r.columns().len(), values)?))
}

/// A table's labels and rows as `(columns, samples)`.
pub(crate) fn table_out<'py>(py: Python<'py>, t: &humdyn::Table) -> PyResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
    let values: Vec<f64> = t.rows.iter().flat_map(|r| r.iter().copied()).collect();
    Ok((t.labels.clone(), matrix_out(py, t.rows.len(), t.labels.len(), values)?))
}

/// Converted states: `(q, v, a, tau)`, `None` where not given.
pub(crate) type Converted<'py> = (
    Bound<'py, PyArray1<f64>>,
    Option<Bound<'py, PyArray1<f64>>>,
    Option<Bound<'py, PyArray1<f64>>>,
    Option<Bound<'py, PyArray1<f64>>>,
);
