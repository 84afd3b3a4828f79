//! Pickling support shared by the classes: `__reduce__` returns `(cls._from_state, (state,))`.

use pyo3::prelude::*;
use pyo3::types::PyTuple;
use pyo3::{IntoPyObjectExt, PyTypeInfo};

/// The `__reduce__` tuple of a `T` whose state is `state`: `T._from_state` rebuilds it.
pub fn reduce<'py, T: PyTypeInfo>(
    py: Python<'py>,
    state: impl IntoPyObject<'py>,
) -> PyResult<Bound<'py, PyTuple>> {
    let restore = py.get_type::<T>().getattr("_from_state")?;
    let args = PyTuple::new(py, [state.into_bound_py_any(py)?])?;
    PyTuple::new(py, [restore, args.into_any()])
}
