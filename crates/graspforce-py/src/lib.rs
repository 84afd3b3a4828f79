//! The Python module `graspforce.graspforce`, re-exported by the package `graspforce`:
//! grasps in, numpy arrays out.
//!
//! - `batch`: `evaluate` and `evaluate_arrays`, many grasps' quality at once on a pool of
//!   threads (the library's `batch`);
//! - `grasp`: `Contact` and `Grasp` (contacts, contact models, grasp files), `Grasp.build`;
//! - `table`: `Table`, the offline product (its figures, `info()`, files, pickling);
//! - `solver`: `Solver`, the exact warm-started walk (`solve`, `solve_batch`);
//! - `solution`: `Solution`, one instant's answer with its certificate;
//! - `info`: the `graspforce info --json` object of a table;
//! - `outputs`: what `solve_batch` computes and where it writes it (`outputs=`, `out=`);
//! - `arrays`: numbers and arrays from Python in any layout, checked, with messages that
//!   say where;
//! - `error`: the exceptions (`GraspError` and its subclasses, `GraspTypeError`,
//!   `InternalError`), the library's messages phrased as the command line does, and the
//!   guard that turns a panic into an `InternalError`.
//!
//! The library's `Solver` borrows its table, so the Python `Solver` holds the table in an
//! `Arc` and keeps only the warm start (a basis index) between calls; each call makes a
//! short-lived library solver from it.

mod arrays;
mod batch;
mod error;
mod grasp;
mod info;
mod outputs;
mod pickle;
mod solution;
mod solver;
mod table;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

pub use error::GraspError;
use error::{
    BudgetError, ContactError, DegenerateGraspError, InternalError, NotForceClosureError,
    TableFileError, WrenchError,
};

/// The paper's teapot trajectory (Section V): the times `t` (1000 instants, 5 ms apart,
/// shape `(1000,)`) and the external wrench `W_ext` at each, shape `(1000, 6)`, columns
/// `fx, fy, fz, tx, ty, tz`.
#[pyfunction]
fn teapot_trajectory(py: Python<'_>) -> (Bound<'_, PyArray1<f64>>, Bound<'_, PyArray2<f64>>) {
    let samples = graspforce::trajectory::teapot();
    let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
    let w: Vec<f64> = samples.iter().flat_map(|s| s.w_ext).collect();
    (
        PyArray1::from_vec(py, t),
        arrays::matrix(py, w, samples.len(), 6),
    )
}

/// For tests only: panics inside the guard every entry point runs in (with the interpreter
/// released and, with `in_pool`, on a thread of the pool `evaluate` uses), to show that a
/// panic arrives as `InternalError`, never as `pyo3_runtime.PanicException`.
#[pyfunction]
#[pyo3(signature = (in_pool = false))]
fn _panic_for_test(py: Python<'_>, in_pool: bool) -> PyResult<()> {
    error::guard(|| {
        py.detach(|| -> PyResult<()> {
            if in_pool {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(2)
                    .build()
                    .map_err(|e| e.to_string());
                if let Ok(pool) = pool {
                    pool.install(|| panic!("a panic on a pool thread, for the tests"));
                }
            }
            panic!("a panic, for the tests")
        })
    })
}

/// Optimal contact forces for multifingered grasps, at control rate.
#[pymodule]
#[pyo3(name = "graspforce")]
fn graspforce_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    let py = m.py();
    m.add("GraspError", py.get_type::<GraspError>())?;
    m.add("ContactError", py.get_type::<ContactError>())?;
    m.add(
        "NotForceClosureError",
        py.get_type::<NotForceClosureError>(),
    )?;
    m.add(
        "DegenerateGraspError",
        py.get_type::<DegenerateGraspError>(),
    )?;
    m.add("BudgetError", py.get_type::<BudgetError>())?;
    m.add("TableFileError", py.get_type::<TableFileError>())?;
    m.add("WrenchError", py.get_type::<WrenchError>())?;
    m.add("GraspTypeError", error::grasp_type_error_type(py)?)?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    error::add_defaults(py)?;
    m.add_class::<grasp::Contact>()?;
    m.add_class::<grasp::Grasp>()?;
    m.add_class::<table::Table>()?;
    m.add_class::<solver::Solver>()?;
    m.add_class::<solution::Solution>()?;
    m.add_function(wrap_pyfunction!(teapot_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(batch::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(batch::evaluate_arrays, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    Ok(())
}
