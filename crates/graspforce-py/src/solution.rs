//! `Solution`: one instant's answer (sigma, the solution vertex, each contact's force in
//! the object frame and in its own, the soft contacts' torsions) and its LP duality
//! certificate. Arrays are made when asked for, so that `Solver.solve` stays fast.

use crate::arrays;
use crate::error::{grasp_error, guard};
use graspforce::{Certificate, ContactForce, ForceTable, Status, Vec6};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple, PyType};
use std::sync::{Arc, OnceLock};

/// The evidence that an answer is optimal, with each support member's contact and its
/// place among that contact's generators (both from 1, as `solve --certificate` writes
/// them).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Evidence {
    certificate: Certificate,
    contact: [u32; 6],
    edge: [u32; 6],
}

impl Evidence {
    fn of(table: &ForceTable, w_ext: &Vec6, sol: &graspforce::Solution) -> Option<Evidence> {
        let certificate = Certificate::of(table, w_ext, sol)?;
        let wrenches = table.wrenches();
        let mut contact = [0; 6];
        let mut edge = [0; 6];
        for (j, &k) in certificate.support.iter().enumerate() {
            let i = wrenches.contact[k as usize] as usize;
            contact[j] = i as u32 + 1;
            edge[j] = (k as usize - wrenches.of_contact(i).start + 1) as u32;
        }
        Some(Evidence {
            certificate,
            contact,
            edge,
        })
    }
}

/// The answer for one instant, from Solver.solve: sigma, the solution vertex, the contact
/// forces (in the object frame and in each contact's (n, o, t) frame), the soft contacts'
/// torsions, and the certificate of optimality.
#[pyclass(module = "graspforce", frozen)]
pub struct Solution {
    sol: graspforce::Solution,
    w_ext: Vec6,
    /// The table, for the certificate; None for an unpickled solution, which carries it.
    table: Option<Arc<ForceTable>>,
    evidence: OnceLock<Option<Evidence>>,
}

impl Solution {
    pub fn new(sol: graspforce::Solution, w_ext: Vec6, table: Arc<ForceTable>) -> Solution {
        Solution {
            sol,
            w_ext,
            table: Some(table),
            evidence: OnceLock::new(),
        }
    }

    fn evidence(&self) -> Option<&Evidence> {
        self.evidence
            .get_or_init(|| {
                let t = self.table.as_ref()?;
                Evidence::of(t, &self.w_ext, &self.sol)
            })
            .as_ref()
    }

    fn part(&self, pick: impl Fn(&ContactForce) -> [f64; 3]) -> Vec<f64> {
        self.sol.forces.iter().flat_map(pick).collect()
    }
}

fn status_name(s: Status) -> &'static str {
    match s {
        Status::Optimal => "optimal",
        Status::Fallback => "fallback",
        Status::ForceMap => "force-map",
        Status::LinearProgram => "linear-program",
    }
}

fn status_named(name: &str) -> PyResult<Status> {
    [
        Status::Optimal,
        Status::Fallback,
        Status::ForceMap,
        Status::LinearProgram,
    ]
    .into_iter()
    .find(|&s| status_name(s) == name)
    .ok_or_else(|| grasp_error(format!("pickled Solution: unknown status {name:?}")))
}

#[pymethods]
impl Solution {
    /// sigma = sum_i f_in / f_i^U (eq. 3), the least for this wrench: above 1, some contact
    /// would need more than its max_force.
    #[getter]
    fn sigma(&self) -> f64 {
        self.sol.sigma
    }

    /// The solution vertex l (0-based) of the polar polytope.
    #[getter]
    fn vertex(&self) -> u32 {
        self.sol.vertex
    }

    /// The simplicial basis that carries the forces (0-based), or None.
    #[getter]
    fn basis(&self) -> Option<u32> {
        self.sol.basis
    }

    /// Walk steps taken for this instant.
    #[getter]
    fn steps(&self) -> u32 {
        self.sol.steps
    }

    /// "optimal" (the walk ended at a basis with nonnegative coordinates) or "fallback"
    /// (the walk's exact fallback answered: optimal as well).
    #[getter]
    fn status(&self) -> &'static str {
        status_name(self.sol.status)
    }

    /// The external wrench solved, shape (6,).
    #[getter]
    fn w_ext<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.w_ext)
    }

    /// The contact forces in the object frame, shape (m, 3): row i is [fx, fy, fz] of
    /// contact i.
    #[getter]
    fn forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let m = self.sol.forces.len();
        arrays::matrix(py, self.part(|f| f.object), m, 3).into_any()
    }

    /// The contact forces in each contact's frame, shape (m, 3): row i is [f_n, f_o, f_t]
    /// (eq. 1) along n_i, o_i, t_i (Grasp.frames).
    #[getter]
    fn local_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let m = self.sol.forces.len();
        arrays::matrix(py, self.part(|f| f.local), m, 3).into_any()
    }

    /// Each contact's torsion about its normal, shape (m,): nonzero only for soft contacts.
    #[getter]
    fn torsion<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.sol.forces.iter().map(|f| f.torsion).collect())
    }

    /// The LP duality certificate (eq. 14), as `graspforce solve --certificate` writes it:
    /// sigma, vertex, basis, steps, support (each basis member's `wrench` (0-based index
    /// into Grasp.primitive_wrenches()), `contact` and `edge` (from 1) and `lambda`), dual
    /// (the vertex u), primal_residual |sum lambda_k w_k - w| / |w|, dual_residual
    /// max_k (w_k . u - 1), duality_gap |sum lambda - w . u| / sum lambda, over_bound
    /// (sigma > 1). None when the answer has no basis.
    #[getter]
    fn certificate<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        guard(|| {
            let Some(e) = self.evidence() else {
                return Ok(None);
            };
            let c = &e.certificate;
            let support = PyList::empty(py);
            for j in 0..6 {
                let s = PyDict::new(py);
                s.set_item("wrench", c.support[j])?;
                s.set_item("contact", e.contact[j])?;
                s.set_item("edge", e.edge[j])?;
                s.set_item("lambda", c.lambda[j])?;
                support.append(s)?;
            }
            let d = PyDict::new(py);
            d.set_item("sigma", self.sol.sigma)?;
            d.set_item("vertex", self.sol.vertex)?;
            d.set_item("basis", self.sol.basis)?;
            d.set_item("steps", self.sol.steps)?;
            d.set_item("support", support)?;
            d.set_item("dual", c.dual.to_vec())?;
            d.set_item("primal_residual", c.primal_residual)?;
            d.set_item("dual_residual", c.dual_residual)?;
            d.set_item("duality_gap", c.duality_gap)?;
            d.set_item("over_bound", self.sol.sigma > 1.0)?;
            Ok(Some(d))
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "<graspforce.Solution: sigma {}, vertex {}, {} contacts>",
            self.sol.sigma,
            self.sol.vertex,
            self.sol.forces.len()
        )
    }

    /// Pickling: every number of the answer and of its certificate (the table stays
    /// behind).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let s = slf.get();
        let sol = &s.sol;
        let forces: Vec<([f64; 3], [f64; 3], f64)> = (sol.forces.iter())
            .map(|f| (f.local, f.object, f.torsion))
            .collect();
        let evidence = s.evidence().map(|e| {
            let c = &e.certificate;
            (
                (c.support, c.lambda, c.dual),
                (
                    c.primal_residual,
                    c.dual_residual,
                    c.duality_gap,
                    c.min_lambda,
                ),
                (e.contact, e.edge),
            )
        });
        let state = (
            (s.w_ext, sol.sigma, sol.vertex, sol.basis, sol.steps),
            (status_name(sol.status), sol.support, sol.lambda),
            forces,
            evidence,
        );
        crate::pickle::reduce::<Solution>(py, state)
    }

    /// Rebuilds a pickled solution.
    #[classmethod]
    #[allow(clippy::type_complexity)]
    fn _from_state(
        _cls: &Bound<'_, PyType>,
        state: (
            (Vec6, f64, u32, Option<u32>, u32),
            (String, [u32; 6], Vec6),
            Vec<([f64; 3], [f64; 3], f64)>,
            Option<(
                ([u32; 6], Vec6, Vec6),
                (f64, f64, f64, f64),
                ([u32; 6], [u32; 6]),
            )>,
        ),
    ) -> PyResult<Solution> {
        guard(|| {
            let ((w_ext, sigma, vertex, basis, steps), (status, support, lambda), forces, evidence) =
                state;
            let sol = graspforce::Solution {
                sigma,
                vertex,
                basis,
                support,
                lambda,
                steps,
                status: status_named(&status)?,
                forces: (forces.into_iter())
                    .map(|(local, object, torsion)| ContactForce {
                        local,
                        object,
                        torsion,
                    })
                    .collect(),
            };
            let evidence = evidence.map(
                |(
                    (support, lambda, dual),
                    (primal, dual_residual, gap, min_lambda),
                    (contact, edge),
                )| {
                    Evidence {
                        certificate: Certificate {
                            support,
                            lambda,
                            dual,
                            primal_residual: primal,
                            dual_residual,
                            duality_gap: gap,
                            min_lambda,
                        },
                        contact,
                        edge,
                    }
                },
            );
            Ok(Solution {
                sol,
                w_ext,
                table: None,
                evidence: OnceLock::from(evidence),
            })
        })
    }
}
