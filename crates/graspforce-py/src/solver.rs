//! `Solver`: the exact warm-started walk over simplicial bases (the library's
//! `graspforce::Solver`), one instant or a batch.
//!
//! The library's solver borrows its table; this one holds the table in an `Arc` and keeps
//! only the warm start (the last solution basis) between calls, behind a mutex, and makes a
//! library solver from it for each call. A batch runs with Python's interpreter released,
//! so batches on solvers of one table run in parallel threads.

use crate::arrays::{self, fixed, rows6};
use crate::error::{self, grasp_error};
use crate::solution::Solution;
use crate::table::Table;
use graspforce::budget::human_bytes;
use graspforce::{ForceTable, Vec6};
use numpy::PyArray1;
use pyo3::exceptions::PyMemoryError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple, PyType};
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

    /// One instant from the warm start `warm`, which moves to the answer's basis.
    fn solve_one(
        table: &ForceTable,
        warm: &mut Option<u32>,
        w_ext: &Vec6,
    ) -> graspforce::Result<graspforce::Solution> {
        let mut solver = graspforce::Solver::new(table);
        solver.set_warm_start(*warm);
        let mut out = graspforce::Solution::new(table);
        let result = solver.solve(w_ext, &mut out);
        *warm = solver.warm_start();
        result.map(|()| out)
    }
}

/// The arrays of a batch, instant after instant (row-major).
struct Batch {
    sigma: Vec<f64>,
    vertex: Vec<i64>,
    forces: Vec<f64>,
    local: Vec<f64>,
    torsion: Vec<f64>,
}

impl Batch {
    /// Empty arrays with room for `n` instants of `m` contacts, or a `MemoryError` that
    /// names `W_ext` and the bytes the answers need (an allocation that fails would
    /// otherwise end the process).
    fn reserve(n: usize, m: usize) -> PyResult<Batch> {
        fn room<T>(len: usize) -> Option<Vec<T>> {
            let mut v = Vec::new();
            v.try_reserve_exact(len).ok()?;
            Some(v)
        }
        let refused = || {
            // sigma, vertex, forces, local_forces and torsion: 7 m + 2 numbers an instant.
            let bytes = (7 * m + 2).saturating_mul(8).saturating_mul(n);
            PyMemoryError::new_err(format!(
                "W_ext: the answers of its {n} instants need {}, more memory than is free; \
                 solve it in slices of fewer rows",
                human_bytes(bytes)
            ))
        };
        let (nm3, nm) = (n.checked_mul(3 * m), n.checked_mul(m));
        let (Some(nm3), Some(nm)) = (nm3, nm) else {
            return Err(refused());
        };
        match (room(n), room(n), room(nm3), room(nm3), room(nm)) {
            (Some(sigma), Some(vertex), Some(forces), Some(local), Some(torsion)) => Ok(Batch {
                sigma,
                vertex,
                forces,
                local,
                torsion,
            }),
            _ => Err(refused()),
        }
    }
}

/// Solves every row of `w_ext` (six numbers a row) in order from the warm start `warm`,
/// which follows the walk, into `b` (empty, with room for every row: [`Batch::reserve`]);
/// an error names the first row that failed (the warm start is where the rows before it
/// left it).
///
/// Each answer is written straight into the arrays' reserved memory, one store a number:
/// pushing onto five vectors instant by instant costs a third as much again as the walk.
fn solve_rows(
    table: &ForceTable,
    warm: &mut Option<u32>,
    w_ext: &[f64],
    mut b: Batch,
) -> Result<Batch, (usize, graspforce::Error)> {
    let (n, m) = (w_ext.len() / 6, table.contacts());
    let mut solver = graspforce::Solver::new(table);
    solver.set_warm_start(*warm);
    let mut out = graspforce::Solution::new(table);
    let columns = (b.sigma.spare_capacity_mut()[..n].iter_mut())
        .zip(&mut b.vertex.spare_capacity_mut()[..n])
        .zip(b.forces.spare_capacity_mut()[..n * m * 3].chunks_exact_mut(m * 3))
        .zip(b.local.spare_capacity_mut()[..n * m * 3].chunks_exact_mut(m * 3))
        .zip(b.torsion.spare_capacity_mut()[..n * m].chunks_exact_mut(m));
    for (row, (w, ((((sigma, vertex), forces), local), torsion))) in
        w_ext.chunks_exact(6).zip(columns).enumerate()
    {
        let w: &Vec6 = w.try_into().expect("six numbers a row");
        if let Err(e) = solver.solve(w, &mut out) {
            *warm = solver.warm_start();
            return Err((row, e));
        }
        sigma.write(out.sigma);
        vertex.write(out.vertex as i64);
        let each = (out.forces.iter())
            .zip(forces.chunks_exact_mut(3))
            .zip(local.chunks_exact_mut(3))
            .zip(torsion);
        for (((f, object), local), torsion) in each {
            for a in 0..3 {
                object[a].write(f.object[a]);
                local[a].write(f.local[a]);
            }
            torsion.write(f.torsion);
        }
    }
    // SAFETY: every row was solved (an error returned above, with the vectors still
    // empty), and for each the loop wrote its entry of every column: `n` numbers of sigma
    // and vertex, `n m 3` of forces and local, `n m` of torsion, all within the capacity
    // `Batch::reserve` made for them (the slices of spare capacity above are that long).
    unsafe {
        b.sigma.set_len(n);
        b.vertex.set_len(n);
        b.forces.set_len(n * m * 3);
        b.local.set_len(n * m * 3);
        b.torsion.set_len(n * m);
    }
    *warm = solver.warm_start();
    Ok(b)
}

#[pymethods]
impl Solver {
    /// Solves one instant: the least sigma = sum f_in / f_i^U (eq. 3) of contact forces that
    /// balance the external wrench w_ext = [fx, fy, fz, tx, ty, tz] (the hand produces
    /// w = -w_ext, eq. 4), each force inside its linearized cone. Returns a Solution.
    ///
    /// w_ext: 6 numbers (a float64 array is read fastest). A non-finite component raises
    /// GraspError, and the warm start stays as it was.
    fn solve(&self, py: Python<'_>, w_ext: &Bound<'_, PyAny>) -> PyResult<Solution> {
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
    }

    /// Solves the instants of W_ext, shape (N, 6), in order, each from the one before (the
    /// warm start is carried through and kept). Other Python threads run meanwhile.
    ///
    /// Returns a dict of numpy arrays: sigma (N,), vertex (N,) (int64), forces (N, m, 3)
    /// (object frame), local_forces (N, m, 3) (in each contact's (n, o, t) frame) and
    /// torsion (N, m) (a soft contact's torsion about its normal; 0 for the others).
    /// A non-finite row raises GraspError naming the row; answers too large for the free
    /// memory raise MemoryError before any row is solved.
    #[allow(non_snake_case)]
    fn solve_batch<'py>(
        &self,
        py: Python<'py>,
        W_ext: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let rows = rows6(W_ext, "W_ext")?;
        let flat = rows.flat();
        let table = &*self.table;
        let room = Batch::reserve(flat.len() / 6, table.contacts())?;
        let batch = py
            .detach(|| solve_rows(table, &mut self.lock(), flat, room))
            .map_err(|(row, e)| error::about(&format!("W_ext[{row}]"), &e))?;
        let (n, m) = (flat.len() / 6, table.contacts());
        let d = PyDict::new(py);
        d.set_item("sigma", PyArray1::from_vec(py, batch.sigma))?;
        d.set_item("vertex", PyArray1::from_vec(py, batch.vertex))?;
        d.set_item("forces", arrays::cube(py, batch.forces, (n, m, 3)))?;
        d.set_item("local_forces", arrays::cube(py, batch.local, (n, m, 3)))?;
        d.set_item("torsion", arrays::matrix(py, batch.torsion, n, m))?;
        Ok(d)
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
    }
}
