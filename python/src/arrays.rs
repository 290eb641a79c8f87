//! numpy arrays in and out: any array-like of real numbers is accepted (float64 arrays without
//! a copy), anything else is a `TypeError` naming the argument, a wrong shape a `ValueError`
//! saying which shape was expected.

use numpy::ndarray::{Array, Dimension};
use numpy::{IntoPyArray, PyArray, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// `obj` as a float64 array: itself when it is one, else `numpy.asarray(obj)` converted from
/// booleans, integers or floats of another width.
pub fn float_array<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return Ok(a.clone());
    }
    let py = obj.py();
    let np = py.import("numpy")?;
    let a = np.call_method1("asarray", (obj,)).map_err(|e| {
        PyTypeError::new_err(format!(
            "{name}: expected an array of real numbers, got {}: {e}",
            type_name(obj)
        ))
    })?;
    let dtype = a.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "b" | "i" | "u" | "f") {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected real numbers (float64), got an array of dtype {}",
            dtype.str()?
        )));
    }
    let f = a.call_method1("astype", (np.getattr("float64")?,))?;
    Ok(f.cast_into::<PyArrayDyn<f64>>()?)
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "an object".into())
}

/// `(a, b)` as Python writes a shape.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        s => format!(
            "({})",
            s.iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The array's values in row-major order, copied.
pub fn values(a: &Bound<'_, PyArrayDyn<f64>>) -> PyResult<Vec<f64>> {
    if a.is_c_contiguous() {
        // SAFETY: the GIL is held and no Python code runs until the copy is made, so
        // nothing can write to the array meanwhile; the slice does not outlive this line.
        // (This skips the cross-extension borrow tracker of `readonly()`, a noticeable part
        // of a single-state call's overhead.)
        if let Ok(s) = unsafe { a.as_slice() } {
            return Ok(s.to_vec());
        }
    }
    let r = a.try_readonly()?;
    Ok(r.as_array().iter().copied().collect())
}

/// The first non-finite value, as an error naming `name` and the index.
pub fn check_finite(name: &str, v: &[f64], row_len: usize, batched: bool) -> PyResult<()> {
    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
        let at = if batched {
            format!("[{}, {}]", k / row_len, k % row_len)
        } else {
            format!("[{k}]")
        };
        return Err(PyValueError::new_err(format!(
            "{name}{at} is not a finite number ({})",
            v[k]
        )));
    }
    Ok(())
}

/// Joint vectors: one of shape `(n,)`, or a batch of shape `(N, n)`.
pub struct Joints {
    /// Row-major values, `rows * n`.
    pub values: Vec<f64>,
    /// Number of states (1 for a single vector).
    pub rows: usize,
    /// True for an `(N, n)` input.
    pub batched: bool,
}

/// Reads `obj` as joint vectors of `n` joints (`(n,)` or `(N, n)`), finite.
pub fn joints(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Joints> {
    let a = float_array(obj, name)?;
    let shape = a.shape().to_vec();
    let (rows, batched) = match shape.as_slice() {
        [k] if *k == n => (1, false),
        [rows, k] if *k == n => (*rows, true),
        _ => {
            return Err(PyValueError::new_err(format!(
                "{name}: expected shape ({n},) or (N, {n}) for a robot with {n} joints, got shape {}",
                shape_text(&shape)
            )));
        }
    };
    let values = values(&a)?;
    check_finite(name, &values, n, batched)?;
    Ok(Joints {
        values,
        rows,
        batched,
    })
}

/// Checks that the joint arrays of one call agree: all single, or batches of one length.
pub fn same_rows(list: &[(&str, &Joints)]) -> PyResult<()> {
    let (first, a) = list[0];
    for (name, b) in &list[1..] {
        if b.batched != a.batched || b.rows != a.rows {
            let describe = |j: &Joints| {
                if j.batched {
                    format!("a batch of {} states", j.rows)
                } else {
                    "a single state".to_string()
                }
            };
            return Err(PyValueError::new_err(format!(
                "{first} is {} but {name} is {}: give both as (n,) or both as (N, n) with the same N",
                describe(a),
                describe(b)
            )));
        }
    }
    Ok(())
}

/// A new numpy array of `shape` holding `values`: a small one copied into a plain numpy
/// array (one allocation), a large one handed over without a copy.
pub fn array<'py, D: Dimension>(
    py: Python<'py>,
    shape: D,
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    if shape.size() != values.len() {
        return Err(PyValueError::new_err(format!(
            "internal shape error: {} values for shape {:?}",
            values.len(),
            shape.slice()
        )));
    }
    if values.len() <= SMALL {
        return copy_array(py, shape, &values);
    }
    let a = Array::from_shape_vec(shape, values)
        .map_err(|e| PyValueError::new_err(format!("internal shape error: {e}")))?;
    Ok(a.into_pyarray(py).into_any())
}

/// A new numpy array of `shape` with a copy of `values` (as many as the shape has).
pub fn copy_array<'py, D: Dimension>(
    py: Python<'py>,
    shape: D,
    values: &[f64],
) -> PyResult<Bound<'py, PyAny>> {
    // SAFETY: a new, uninitialised C-ordered array that nothing else references yet; every
    // element is written before it is returned.
    let a = unsafe { PyArray::<f64, D>::new(py, shape, false) };
    unsafe { a.as_slice_mut() }
        .map_err(|e| PyValueError::new_err(format!("internal layout error: {e}")))?
        .copy_from_slice(values);
    Ok(a.into_any())
}

/// Up to this many values an output is copied into a fresh array (cheaper than handing a
/// buffer over, which needs a Python object to own it).
const SMALL: usize = 1024;

/// Largest output of the single-state fast path (a 16-joint mass matrix).
const FAST_OUT: usize = 256;

/// `obj` as a contiguous float64 vector of `n` finite values, borrowed; `None` when it is
/// anything else (the general path then converts it or says what is wrong).
fn fast_slice<'a>(obj: &'a Bound<'_, PyAny>, n: usize) -> Option<&'a [f64]> {
    let a = obj.cast::<numpy::PyArray1<f64>>().ok()?;
    if !a.is_c_contiguous() {
        return None;
    }
    // SAFETY: the GIL is held and the caller runs no Python code while it uses the slice
    // (the result is computed into a Rust buffer before any Python object is created).
    let s = unsafe { a.as_slice() }.ok()?;
    (s.len() == n && s.iter().all(|x| x.is_finite())).then_some(s)
}

/// The single-state fast path of the dynamics functions: when every input is a contiguous
/// float64 vector of `n` finite values, `f(inputs, out)` runs on borrowed slices into a stack
/// buffer and the result becomes a new array of `shape`, with no other allocation.
/// `Ok(None)` when an input does not qualify (the general path handles it).
pub fn fast<'py, const K: usize>(
    py: Python<'py>,
    inputs: [&Bound<'py, PyAny>; K],
    n: usize,
    shape: &[usize],
    what: &str,
    f: impl Fn([&[f64]; K], &mut [f64]) -> Result<(), String>,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    let len: usize = shape.iter().product();
    if len > FAST_OUT {
        return Ok(None);
    }
    let mut slices: [&[f64]; K] = [&[]; K];
    for (s, obj) in slices.iter_mut().zip(inputs.iter()) {
        match fast_slice(obj, n) {
            Some(v) => *s = v,
            None => return Ok(None),
        }
    }
    let mut buf = [0.0; FAST_OUT];
    let out = &mut buf[..len];
    f(slices, out).map_err(crate::errors::input)?;
    if let Some(i) = out.iter().position(|x| !x.is_finite()) {
        return Err(crate::errors::input(format!(
            "{what} is not a finite number (entry {i}: {}): the inputs are too large for \
             floating point",
            out[i]
        )));
    }
    let a = match shape {
        [a] => copy_array(py, numpy::ndarray::Ix1(*a), out),
        [a, b] => copy_array(py, numpy::ndarray::Ix2(*a, *b), out),
        s => copy_array(py, numpy::ndarray::IxDyn(s), out),
    };
    a.map(Some)
}
