//! `Table`: the offline product of a grasp (the polar polytope of eq. 12 with its bases and
//! force maps), its figures, its file, and the solvers that read it.

use crate::arrays;
use crate::error::{self, guard};
use crate::grasp::{self, Grasp};
use crate::info;
use crate::solver::Solver;
use graspforce::prelude::*;
use graspforce::{ForceTable, Quality};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyTuple, PyType};
use std::path::PathBuf;
use std::sync::Arc;

/// The memory budget of `Table.load` when none is given: 4 GiB, as the command's.
const DEFAULT_MAX_MEMORY: usize = 4 << 30;

/// The offline table of a grasp: every vertex of the polar polytope {u : w_k . u <= 1}
/// (eq. 12), its neighbours, the split of each facet into simplicial bases and the force
/// maps D_{i,l} (eq. 11). Made by Grasp.build() or Table.load(path); read by any number of
/// Solver objects, also from several threads at once.
///
/// Its figures: vertices, max_adjacency, bases, epsilon (the Ferrari-Canny quality), and
/// info(), the dict `graspforce info --json` prints. Tables pickle as their file's bytes.
#[pyclass(module = "graspforce", frozen)]
pub struct Table {
    pub(crate) table: Arc<ForceTable>,
}

impl Table {
    pub fn new(table: Arc<ForceTable>) -> Table {
        Table { table }
    }
}

#[pymethods]
impl Table {
    /// The number of vertices L of the polar polytope.
    #[getter]
    fn vertices(&self) -> usize {
        self.table.polytope().len()
    }

    /// The most neighbours any vertex has.
    #[getter]
    fn max_adjacency(&self) -> PyResult<usize> {
        guard(|| {
            Ok(info::adjacency_histogram(&self.table)
                .keys()
                .copied()
                .max()
                .unwrap_or(0))
        })
    }

    /// The number of simplicial bases the facets are split into (the walk's states).
    #[getter]
    fn bases(&self) -> usize {
        self.table.bases().len()
    }

    /// K, the number of primitive wrenches.
    #[getter]
    fn primitive_wrenches(&self) -> usize {
        self.table.wrenches().len()
    }

    /// m, the number of contacts.
    #[getter]
    fn contacts(&self) -> usize {
        self.table.contacts()
    }

    /// The Ferrari-Canny quality: the distance from the origin to the nearest facet of
    /// conv{w_k}, moments divided by the farthest contact's distance (info()'s
    /// epsilon_torque_scale).
    #[getter]
    fn epsilon(&self) -> PyResult<f64> {
        guard(|| Ok(Quality::of(&self.table).epsilon))
    }

    /// The grasp the table was built for.
    #[getter]
    fn grasp(&self) -> Grasp {
        grasp::of_table(&self.table)
    }

    /// The summary of `graspforce info GRASP --json`, as a dict with the same keys and
    /// values: contacts, friction_sides, primitive_wrenches, vertices, max_adjacency,
    /// adjacency_histogram, force_closure, offline_ms, degenerate_vertices, bases,
    /// unmatched_faces, table_bytes, epsilon, epsilon_torque_scale,
    /// hardest_external_wrench, models, generators, cone_approximation.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let text = info::json(&self.table).to_string();
            py.import("json")?.call_method1("loads", (text,))
        })
    }

    /// A solver that walks this table: the exact, warm-started online phase.
    fn solver(&self) -> Solver {
        Solver::new(self.table.clone())
    }

    /// Writes the table file (the format `graspforce build` writes and `solve --table`
    /// reads), atomically: a failure leaves an existing file as it was. A path that cannot
    /// be written (a missing folder, no permission) raises OSError (FileNotFoundError,
    /// PermissionError, ...).
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        guard(|| {
            let table = &self.table;
            py.detach(|| table.save(&path))
                .map_err(|e| error::library(&e))
        })
    }

    /// Reads a table file, refusing one larger than max_memory bytes (an integer >= 0; None
    /// for the default, 4 GiB; BudgetError). Every number is checked against its grasp; the
    /// table answers bit for bit as the one saved. A file that cannot be read raises OSError
    /// (FileNotFoundError for a missing one), one that is not a table file or is damaged
    /// TableFileError (a GraspError).
    #[classmethod]
    #[pyo3(signature = (path, max_memory = None))]
    fn load(
        _cls: &Bound<'_, PyType>,
        py: Python<'_>,
        path: PathBuf,
        max_memory: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Table> {
        guard(|| {
            let budget = arrays::bytes_arg(max_memory, "max_memory")?.unwrap_or(DEFAULT_MAX_MEMORY);
            let table = py
                .detach(|| ForceTable::load(&path, budget))
                .map_err(|e| error::library(&e))?;
            Ok(Table::new(Arc::new(table)))
        })
    }

    /// The bytes of the table's file.
    fn to_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &self.table.to_bytes())
    }

    /// A table from the bytes of a table file (checked as Table.load checks a file).
    #[classmethod]
    fn from_bytes(_cls: &Bound<'_, PyType>, py: Python<'_>, data: &[u8]) -> PyResult<Table> {
        guard(|| {
            let table = py
                .detach(|| ForceTable::from_bytes(data, "<bytes>"))
                .map_err(|e| error::library(&e.into()))?;
            Ok(Table::new(Arc::new(table)))
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "<graspforce.Table: {} contacts, {} primitive wrenches, {} vertices, {} bases>",
            self.table.contacts(),
            self.table.wrenches().len(),
            self.table.polytope().len(),
            self.table.bases().len()
        )
    }

    /// Pickling: the table file's bytes.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let restore = py.get_type::<Table>().getattr("from_bytes")?;
        let bytes = PyBytes::new(py, &slf.get().table.to_bytes());
        PyTuple::new(py, [restore, PyTuple::new(py, [bytes])?.into_any()])
    }
}
