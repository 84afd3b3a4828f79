//! `Solver`: the exact warm-started walk over simplicial bases (the library's
//! `graspforce::Walk`), one instant or a batch.
//!
//! The library's solver borrows its table; this one holds the table in an `Arc` and keeps
//! only the warm start (the last solution basis) between calls, behind a mutex, and makes a
//! library solver from it for each call. A batch runs with Python's interpreter released,
//! so batches on solvers of one table run in parallel threads.

use crate::arrays::{fixed, rows6, short_repr};
use crate::error::{self, grasp_error, guard, type_error};
use crate::outputs::{self, Columns, NAMES};
use crate::solution::Solution;
use crate::table::Table;
use graspforce::{ForceTable, Vec6};
use numpy::PyReadwriteArrayDyn;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple, PyType};
use std::mem::MaybeUninit;
use std::sync::{Arc, Mutex, MutexGuard, TryLockError};

/// The exact online phase of one grasp: from the previous answer, step to a better basis
/// until none is better (each step one table look-up), then read off the forces. Every
/// answer is optimal for the linearized problem, with a certificate.
///
/// The warm start (the last solution basis) is kept between calls, also across
/// solve_batch. One solver may be shared by threads (its calls take turns); for parallel
/// batches give each thread its own: table.solver().
#[pyclass(module = "graspforce", frozen)]
pub struct Solver {
    table: Arc<ForceTable>,
    warm: Mutex<Option<u32>>,
}

impl Solver {
    pub fn new(table: Arc<ForceTable>) -> Solver {
        Solver {
            table,
            warm: Mutex::new(None),
        }
    }

    /// The warm start, whoever held it before (it is a basis index: never left half-written).
    fn lock(&self) -> MutexGuard<'_, Option<u32>> {
        self.warm.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// `solve_batch`'s body (see its documentation).
    #[allow(non_snake_case)]
    fn batch<'py>(
        &self,
        py: Python<'py>,
        W_ext: &Bound<'py, PyAny>,
        outputs: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let rows = rows6(W_ext, "W_ext")?;
        let flat = rows.flat("W_ext")?;
        let table = &*self.table;
        let (n, m) = (flat.len() / 6, table.contacts());
        let out = match out.filter(|o| !o.is_none()) {
            None => None,
            Some(o) => Some(o.cast::<PyDict>().map_err(|_| {
                type_error(format!(
                    "`out` is {}; give a dict of arrays, such as {{\"sigma\": \
                     numpy.empty(N)}}",
                    short_repr(o)
                ))
            })?),
        };
        let named = outputs::chosen(outputs, out)?;
        // The caller's arrays, borrowed for writing while the rows are solved.
        let mut given = [false; 5];
        let mut given_f64: [Option<PyReadwriteArrayDyn<'py, f64>>; 5] = Default::default();
        let mut given_vertex: Option<PyReadwriteArrayDyn<'py, i64>> = None;
        if let Some(d) = out {
            for (k, &name) in NAMES.iter().enumerate() {
                let Some(a) = d.get_item(name)? else {
                    continue;
                };
                given[k] = true;
                let shape = outputs::shape_of(k, n, m);
                if k == 1 {
                    given_vertex = Some(outputs::caller_array(&a, name, "int64", &shape)?);
                } else {
                    given_f64[k] = Some(outputs::caller_array(&a, name, "float64", &shape)?);
                }
            }
        }
        // New arrays for the others, reserved before any row is solved.
        let bytes = outputs::fresh_bytes(&named, &given, n, m);
        let mut lengths = [0; 5];
        for (k, len) in lengths.iter_mut().enumerate() {
            *len = outputs::length(k, n, m).unwrap_or(usize::MAX);
        }
        let mut fresh_f64: [Vec<f64>; 5] = Default::default();
        let mut fresh_vertex: Vec<i64> = Vec::new();
        for k in (0..5).filter(|&k| named[k] && !given[k]) {
            if k == 1 {
                fresh_vertex = outputs::fresh(lengths[k], bytes, n)?;
            } else {
                fresh_f64[k] = outputs::fresh(lengths[k], bytes, n)?;
            }
        }
        let mut columns: Vec<Option<&mut [MaybeUninit<f64>]>> = Vec::with_capacity(5);
        for (k, (g, f)) in given_f64.iter_mut().zip(fresh_f64.iter_mut()).enumerate() {
            columns.push(match g {
                Some(a) => {
                    Some(outputs::slots(a.as_slice_mut().map_err(|e| {
                        grasp_error(format!("out['{}']: {e}", NAMES[k]))
                    })?))
                }
                None if named[k] && k != 1 => Some(&mut f.spare_capacity_mut()[..lengths[k]]),
                None => None,
            });
        }
        let vertex = match given_vertex.as_mut() {
            Some(a) => Some(outputs::slots(
                a.as_slice_mut()
                    .map_err(|e| grasp_error(format!("out['vertex']: {e}")))?,
            )),
            None if named[1] => Some(&mut fresh_vertex.spare_capacity_mut()[..lengths[1]]),
            None => None,
        };
        let cols = Columns {
            sigma: columns[0].take(),
            vertex,
            forces: columns[2].take(),
            local: columns[3].take(),
            torsion: columns[4].take(),
        };
        py.detach(|| outputs::solve_rows(table, &mut self.lock(), flat, cols))
            .map_err(|(row, e)| error::about_row("W_ext", row, &e))?;
        // SAFETY: every row was solved (an error returned above), and for each `solve_rows`
        // wrote its entries of every fresh column: `lengths[k]` numbers, within the
        // capacity reserved for them.
        unsafe {
            for k in (0..5).filter(|&k| named[k] && !given[k]) {
                if k == 1 {
                    fresh_vertex.set_len(lengths[k]);
                } else {
                    fresh_f64[k].set_len(lengths[k]);
                }
            }
        }
        drop((given_f64, given_vertex));
        let d = PyDict::new(py);
        for (k, &name) in NAMES.iter().enumerate().filter(|&(k, _)| named[k]) {
            if given[k] {
                let caller = out.and_then(|o| o.get_item(name).ok().flatten());
                d.set_item(name, caller)?;
            } else if k == 1 {
                let v = std::mem::take(&mut fresh_vertex);
                d.set_item(name, outputs::into_array(py, v, k, n, m)?)?;
            } else {
                let v = std::mem::take(&mut fresh_f64[k]);
                d.set_item(name, outputs::into_array(py, v, k, n, m)?)?;
            }
        }
        Ok(d)
    }

    /// One instant from the warm start `warm`, which moves to the answer's basis.
    fn solve_one(
        table: &ForceTable,
        warm: &mut Option<u32>,
        w_ext: &Vec6,
    ) -> graspforce::Result<graspforce::Solution> {
        let mut solver = graspforce::Walk::new(table);
        solver.set_warm_start(*warm);
        let mut out = graspforce::Solution::new(table);
        let result = solver
            .solve(w_ext, &mut out)
            .map_err(graspforce::Error::from);
        *warm = solver.warm_start();
        result.and_then(|()| crate::outputs::checked(table, w_ext, &out))?;
        Ok(out)
    }
}

#[pymethods]
impl Solver {
    /// Solves one instant: the least sigma = sum f_in / f_i^U (eq. 3) of contact forces that
    /// balance the external wrench w_ext = [fx, fy, fz, tx, ty, tz] (the hand produces
    /// w = -w_ext, eq. 4), each force inside its linearized cone. Returns a Solution.
    ///
    /// w_ext: 6 real numbers, a sequence or a numpy array in any layout (an aligned float64
    /// array is read fastest). A non-finite component raises WrenchError (a GraspError),
    /// and the warm start stays as it was.
    fn solve(&self, py: Python<'_>, w_ext: &Bound<'_, PyAny>) -> PyResult<Solution> {
        guard(|| {
            let w = fixed::<6>(w_ext, "w_ext", "[fx, fy, fz, tx, ty, tz]")?;
            let table = &*self.table;
            let solved = match self.warm.try_lock() {
                Ok(mut warm) => Solver::solve_one(table, &mut warm, &w),
                Err(TryLockError::Poisoned(p)) => Solver::solve_one(table, &mut p.into_inner(), &w),
                // Another thread's batch holds the warm start: wait without holding Python up.
                Err(TryLockError::WouldBlock) => {
                    py.detach(|| Solver::solve_one(table, &mut self.lock(), &w))
                }
            };
            match solved {
                Ok(sol) => Ok(Solution::new(sol, w, self.table.clone())),
                Err(e) => Err(error::about("w_ext", &e)),
            }
        })
    }

    /// Solves the instants of W_ext, shape (N, 6), in order, each from the one before (the
    /// warm start is carried through and kept). Other Python threads run meanwhile.
    ///
    /// W_ext: real numbers in any layout (C- or F-ordered, strided, unaligned: copied when
    ///     it is not an aligned C-contiguous float64 array).
    /// outputs: the outputs to compute, names among "sigma", "vertex", "forces",
    ///     "local_forces" and "torsion" (a str for one); None for all five, or, with `out`,
    ///     those `out` gives arrays for.
    /// out: a dict of arrays to write the outputs into, in place, instead of new ones:
    ///     out["sigma"] float64 (N,), out["vertex"] int64 (N,), out["forces"] and
    ///     out["local_forces"] float64 (N, m, 3), out["torsion"] float64 (N, m); each
    ///     C-contiguous, aligned and writeable (numpy.empty makes them), none sharing memory
    ///     with W_ext or another. Reused from call to call, a batch then allocates nothing.
    ///
    /// Returns a dict of the outputs, in that order: sigma (N,), vertex (N,) (int64), forces
    /// (N, m, 3) (object frame), local_forces (N, m, 3) (in each contact's (n, o, t) frame)
    /// and torsion (N, m) (a soft contact's torsion about its normal; 0 for the others);
    /// those in `out` are the caller's arrays. A non-finite row raises WrenchError (a
    /// GraspError) naming the row (`.row`, from 0; arrays of `out` then hold the rows
    /// before it); new answers too large for the free memory raise MemoryError before any
    /// row is solved.
    #[allow(non_snake_case)]
    #[pyo3(signature = (W_ext, *, outputs = None, out = None))]
    fn solve_batch<'py>(
        &self,
        py: Python<'py>,
        W_ext: &Bound<'py, PyAny>,
        outputs: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| self.batch(py, W_ext, outputs, out))
    }

    /// For benchmarks only: the library's walk over the rows of W_ext from the warm start
    /// (which it moves, as solve_batch does), nothing written; returns (seconds, sum of
    /// sigma), timed in Rust around the loop alone.
    #[allow(non_snake_case)]
    fn _time_walk(&self, py: Python<'_>, W_ext: &Bound<'_, PyAny>) -> PyResult<(f64, f64)> {
        guard(|| {
            let rows = rows6(W_ext, "W_ext")?;
            let flat = rows.flat("W_ext")?;
            let table = &*self.table;
            py.detach(|| outputs::walk_only(table, &mut self.lock(), flat))
                .map_err(|(row, e)| error::about_row("W_ext", row, &e))
        })
    }

    /// The basis the next instant starts from, or None (a cold start, from the table's
    /// seeds).
    #[getter]
    fn warm_start(&self) -> Option<u32> {
        *self.lock()
    }

    /// Forgets the warm start: the next instant is a cold start.
    fn reset(&self) {
        *self.lock() = None;
    }

    /// The table this solver walks.
    #[getter]
    fn table(&self) -> Table {
        Table::new(self.table.clone())
    }

    fn __repr__(&self) -> String {
        let warm = match *self.lock() {
            Some(b) => format!("basis {b}"),
            None => "none (a cold start next)".to_owned(),
        };
        format!(
            "<graspforce.Solver: {} vertices, warm start {warm}>",
            self.table.polytope().len()
        )
    }

    /// Pickling: the table and the warm start.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let s = slf.get();
        let restore = py.get_type::<Solver>().getattr("_from_state")?;
        let args = (Table::new(s.table.clone()), *s.lock()).into_pyobject(py)?;
        PyTuple::new(py, [restore, args.into_any()])
    }

    /// Rebuilds a pickled solver.
    #[classmethod]
    fn _from_state(
        _cls: &Bound<'_, PyType>,
        table: PyRef<'_, Table>,
        warm_start: Option<u32>,
    ) -> PyResult<Solver> {
        guard(|| {
            let t = table.table.clone();
            if warm_start.is_some_and(|b| b as usize >= t.bases().len()) {
                return Err(grasp_error(
                    "pickled Solver: its warm start is not a basis of its table",
                ));
            }
            Ok(Solver {
                table: t,
                warm: Mutex::new(warm_start),
            })
        })
    }
}
