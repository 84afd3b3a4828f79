//! Numbers and arrays from Python, checked, and numpy arrays back.
//!
//! Anything `numpy.asarray` turns into real numbers (float64 or another float or integer
//! dtype, a list, a tuple) is taken, in any layout numpy has: C- or F-ordered, strided,
//! aligned or not (as `numpy.frombuffer(buf, offset=1)` gives, and as a chunk arrives in a
//! Dask worker), another byte order. An aligned C-contiguous float64 array of the right
//! shape is read in place (the fast path of `Solver.solve`); any other is copied first. A
//! masked array (`numpy.ma`) is taken when nothing in it is masked. A refusal names the
//! argument, the shape or dtype it has, and the one it needs: a wrong shape is a
//! `GraspError`, a wrong type (a dtype that is not real numbers, a `str`) a
//! `GraspTypeError`.

use crate::error::{grasp_error, integer_refused, type_error};
use numpy::ndarray::{Array2, Array3};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayDyn, PyArrayMethods, PyReadonlyArray2,
    PyReadonlyArrayDyn, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyList, PyTuple};

/// `obj` as `N` numbers: `name` is the argument in messages, `what` the numbers' meaning
/// (`[x, y, z]`).
pub fn fixed<const N: usize>(obj: &Bound<'_, PyAny>, name: &str, what: &str) -> PyResult<[f64; N]> {
    // Only a plain ndarray is read in place: a subclass (a masked array) goes through
    // `real_array`, which looks at what it hides.
    if let Ok(a) = obj.cast_exact::<PyArray1<f64>>() {
        // A contiguous, aligned 1-D array is in order whichever way round numpy calls it
        // (`as_slice` refuses any other).
        if let Ok(r) = a.try_readonly()
            && let Ok(s) = r.as_slice()
            && let Ok(v) = <[f64; N]>::try_from(s)
        {
            return Ok(v);
        }
    } else if (obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>())
        && let Ok(v) = obj.extract::<[f64; N]>()
    {
        return Ok(v);
    }
    let a = real_array(obj, name)?;
    let shape = a.shape().to_vec();
    if shape != [N] {
        return Err(grasp_error(format!(
            "{name} must have shape ({N},), {N} numbers {what}; got shape {}",
            shape_text(&shape)
        )));
    }
    let r = a.readonly();
    let s = slice_of(&r, name)?;
    <[f64; N]>::try_from(s).map_err(|_| grasp_error(format!("{name}: expected {N} numbers")))
}

/// The numbers of an array [`real_array`] made (C-contiguous and aligned), or a
/// `GraspError` if, against numpy's word, it is not.
pub fn slice_of<'a>(r: &'a PyReadonlyArrayDyn<'_, f64>, name: &str) -> PyResult<&'a [f64]> {
    r.as_slice()
        .map_err(|e| grasp_error(format!("{name}: {e}")))
}

/// Rows of six numbers: an aligned C-contiguous float64 array read in place, or a copy.
pub enum Rows<'py> {
    /// The caller's array, borrowed (read-only) for as long as this lives.
    Borrowed(PyReadonlyArray2<'py, f64>),
    /// A converted copy.
    Owned(PyReadonlyArrayDyn<'py, f64>),
}

impl Rows<'_> {
    /// The numbers, row after row (six a row).
    pub fn flat(&self, name: &str) -> PyResult<&[f64]> {
        let s = match self {
            Rows::Borrowed(r) => r.as_slice(),
            Rows::Owned(r) => r.as_slice(),
        };
        s.map_err(|e| grasp_error(format!("{name}: {e}")))
    }
}

/// `obj` as rows of six numbers, shape `(N, 6)` (`N` may be 0).
pub fn rows6<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Rows<'py>> {
    if let Ok(a) = obj.cast_exact::<PyArray2<f64>>()
        && a.shape()[1] == 6
        && a.is_c_contiguous()
        && let Ok(r) = a.try_readonly()
        && r.as_slice().is_ok()
    {
        return Ok(Rows::Borrowed(r));
    }
    let a = real_array(obj, name)?;
    let shape = a.shape().to_vec();
    if shape.len() != 2 || shape[1] != 6 {
        let hint = if shape == [6] {
            "; for one instant use Solver.solve, or give W_ext[None, :]"
        } else {
            ""
        };
        return Err(grasp_error(format!(
            "{name} must have shape (N, 6), one external wrench [fx, fy, fz, tx, ty, tz] a \
             row; got shape {}{hint}",
            shape_text(&shape)
        )));
    }
    Ok(Rows::Owned(a.readonly()))
}

/// `obj` as a C-contiguous, aligned float64 array (a copy unless it is one already), if its
/// numbers are real (a float or integer dtype) and none is masked (`numpy.asarray` would
/// read a masked entry's hidden value).
pub fn real_array<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let np = obj.py().import("numpy")?;
    if obj.is_instance_of::<numpy::PyUntypedArray>()
        && !obj.is_exact_instance_of::<numpy::PyUntypedArray>()
    {
        let ma = np.getattr("ma")?;
        if ma.call_method1("is_masked", (obj,))?.is_truthy()? {
            let masked: usize = ma.call_method1("count_masked", (obj,))?.extract()?;
            let size: usize = obj.getattr("size")?.extract()?;
            return Err(grasp_error(format!(
                "{name} is a masked array with masked entries ({masked} of {size}); give every \
                 number (fill them, as numpy.ma.filled(a, value) does, or leave out what they \
                 belong to)"
            )));
        }
    }
    let a = np.call_method1("asarray", (obj,)).map_err(|e| {
        let message = format!("{name} is not an array of numbers: {e}");
        if e.is_instance_of::<PyTypeError>(obj.py()) {
            type_error(message)
        } else {
            grasp_error(message)
        }
    })?;
    let dtype = a.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        let shown = if obj.is_instance_of::<numpy::PyUntypedArray>() {
            String::new()
        } else {
            format!(" ({})", short_repr(obj))
        };
        return Err(type_error(format!(
            "{name} has dtype {}{shown}; give real numbers (float64, or another float or \
             integer dtype)",
            dtype.str()?
        )));
    }
    // C order and float64 (at least one dimension, as numpy.ascontiguousarray makes it),
    // then aligned: numpy.ascontiguousarray keeps an unaligned C-contiguous array as it is.
    let a = np
        .call_method1("ascontiguousarray", (a, "float64"))?
        .cast_into::<PyArrayDyn<f64>>()?;
    if a.is_aligned() {
        return Ok(a);
    }
    Ok(a.call_method1("copy", ("C",))?
        .cast_into::<PyArrayDyn<f64>>()?)
}

/// A memory budget in bytes from Python (`max_memory`): None for the default, else an
/// integer from 0 to the largest `usize`.
pub fn bytes_arg(obj: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Option<usize>> {
    let Some(obj) = obj.filter(|b| !b.is_none()) else {
        return Ok(None);
    };
    match obj.extract::<usize>() {
        Ok(bytes) if !is_bool(obj) => Ok(Some(bytes)),
        _ => Err(integer_refused(
            obj,
            format!(
                "`{name}` is {}; give a memory budget in bytes, an integer from 0 to {}, or \
                 None for the default (4 GiB)",
                short_repr(obj),
                usize::MAX
            ),
        )),
    }
}

/// The offline phase's options from `max_memory` (see [`bytes_arg`]): the memory budget of
/// each build.
pub fn build_options(max_memory: Option<&Bound<'_, PyAny>>) -> PyResult<graspforce::BuildOptions> {
    let mut options = graspforce::BuildOptions::default();
    if let Some(bytes) = bytes_arg(max_memory, "max_memory")? {
        options.max_bytes = bytes;
    }
    Ok(options)
}

/// Whether `obj` is a bool, Python's or numpy's: both convert to numbers, but `True` is
/// not a friction coefficient, a count or a budget.
pub fn is_bool(obj: &Bound<'_, PyAny>) -> bool {
    obj.is_instance_of::<PyBool>()
        || obj
            .get_type()
            .name()
            .is_ok_and(|n| n == "bool" || n == "bool_")
}

/// A shape as Python writes it: `(5,)`, `(3, 4)`, `()`.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let s: Vec<String> = shape.iter().map(|n| n.to_string()).collect();
            format!("({})", s.join(", "))
        }
    }
}

/// `repr(obj)`, cut to 60 characters.
pub fn short_repr(obj: &Bound<'_, PyAny>) -> String {
    let r = obj
        .repr()
        .map(|s| s.to_string())
        .unwrap_or_else(|_| "?".to_owned());
    if r.chars().count() > 60 {
        let cut: String = r.chars().take(57).collect();
        format!("{cut}...")
    } else {
        r
    }
}

/// A `(rows, cols)` float64 array that takes over `data` (row-major) without copying.
pub fn matrix(
    py: Python<'_>,
    data: Vec<f64>,
    rows: usize,
    cols: usize,
) -> Bound<'_, PyArray2<f64>> {
    Array2::from_shape_vec((rows, cols), data)
        .expect("rows * cols numbers")
        .into_pyarray(py)
}

/// A `(a, b, c)` float64 array that takes over `data` (row-major) without copying.
pub fn cube(
    py: Python<'_>,
    data: Vec<f64>,
    shape: (usize, usize, usize),
) -> Bound<'_, PyArray3<f64>> {
    Array3::from_shape_vec(shape, data)
        .expect("a * b * c numbers")
        .into_pyarray(py)
}
