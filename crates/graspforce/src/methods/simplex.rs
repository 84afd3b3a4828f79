//! A linear program per instant (eq. 14 by the simplex method, the paper's method 1): the
//! baseline the table-based methods are measured against.

use super::{Method, MethodKind, hand_wrench};
use crate::error::{Error, Result};
use crate::linalg::Vec6;
use crate::solution::{ContactForce, Solution, Status};
use crate::table::ForceTable;
use microlp::{ComparisonOp, OptimizationDirection, Problem, SolveOptions};
use nalgebra::{DMatrix, DVector};

/// A linear program per instant, solved from scratch by the simplex method (microlp):
/// minimize `Σ λ_k` subject to `Σ λ_k w_k = w`, `λ >= 0` (eq. 7–8). Each equality row is
/// divided by its largest coefficient, and entries below 1e-13 of it (round-off of zeros
/// such as `sin(pi)`) are set to zero, so that the coefficients are well scaled.
#[derive(Debug, Clone)]
pub struct Simplex<'t> {
    table: &'t ForceTable,
    rows: [Vec<f64>; 6],
    row_scale: Vec6,
}

impl<'t> Simplex<'t> {
    /// The method over `table`.
    pub fn new(table: &'t ForceTable) -> Self {
        let w = &table.wrenches().wrench;
        let mut row_scale = [1.0; 6];
        let rows = std::array::from_fn(|r| {
            let max = w.iter().map(|wk| wk[r].abs()).fold(0.0, f64::max);
            row_scale[r] = if max > 0.0 { 1.0 / max } else { 1.0 };
            w.iter()
                .map(|wk| {
                    let a = wk[r] * row_scale[r];
                    if a.abs() < 1e-13 { 0.0 } else { a }
                })
                .collect()
        });
        Simplex {
            table,
            rows,
            row_scale,
        }
    }

    /// The optimal `λ` for the hand wrench `w`, one entry per primitive wrench.
    pub fn coefficients(&self, w: &Vec6) -> Result<Vec<f64>> {
        let rhs: Vec6 = std::array::from_fn(|r| w[r] * self.row_scale[r]);
        let k = self.table.wrenches().len();
        let mut lp = Problem::new(OptimizationDirection::Minimize);
        let vars: Vec<_> = (0..k)
            .map(|_| lp.add_var(1.0, (0.0, f64::INFINITY)))
            .collect();
        for (row, &b) in self.rows.iter().zip(&rhs) {
            let terms = vars.iter().zip(row).filter(|(_, a)| **a != 0.0);
            lp.add_constraint(terms.map(|(&v, &a)| (v, a)), ComparisonOp::Eq, b);
        }
        let mut options = SolveOptions::default();
        options.tolerances.feasibility = 1e-10;
        let solution = lp
            .solve_with(options)
            .map_err(|e| Error::Solver {
                method: "simplex",
                message: e.to_string(),
            })?
            .into_solution()
            .map_err(|e| Error::Solver {
                method: "simplex",
                message: format!("{:?}", e.termination_reason()),
            })?;
        let mut lambda: Vec<f64> = vars.iter().map(|&v| solution.var_value(v)).collect();
        polish(&self.rows, &rhs, &mut lambda);
        Ok(lambda)
    }
}

/// The simplex method's last step: recompute the basic solution from its basis in full
/// precision (microlp holds each constraint only to its feasibility tolerance). The basis
/// is the support of `λ`; the result is kept only if it stays nonnegative.
fn polish(rows: &[Vec<f64>; 6], rhs: &Vec6, lambda: &mut [f64]) {
    let scale: f64 = lambda.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let support: Vec<usize> = (0..lambda.len())
        .filter(|&k| lambda[k] > 1e-9 * scale)
        .collect();
    if support.is_empty() || support.len() > 6 {
        return;
    }
    let a = DMatrix::from_fn(6, support.len(), |r, c| rows[r][support[c]]);
    let b = DVector::from_column_slice(rhs);
    let Ok(x) = a.svd(true, true).solve(&b, 1e-14) else {
        return;
    };
    if x.iter().all(|&v| v >= 0.0) {
        for x in lambda.iter_mut() {
            *x = 0.0;
        }
        for (&k, &v) in support.iter().zip(x.iter()) {
            lambda[k] = v;
        }
    }
}

impl Method for Simplex<'_> {
    fn name(&self) -> &'static str {
        MethodKind::Simplex.name()
    }

    fn solve(&mut self, w_ext: &Vec6, out: &mut Solution) -> Result<()> {
        let w = hand_wrench(w_ext)?;
        let lambda = self.coefficients(&w)?;
        let t = self.table;
        out.forces.fill(ContactForce::default());
        let mut sigma = 0.0;
        for (&l, e) in lambda.iter().zip(t.edges()) {
            out.forces[e.contact as usize].add_scaled(l, &e.force);
            sigma += l;
        }
        out.sigma = sigma;
        // The LP does not name a vertex; locate one that attains p(w) (eq. 17).
        out.vertex = t.best_vertex(&w).0;
        out.basis = None;
        out.steps = 0;
        out.status = Status::LinearProgram;
        Ok(())
    }

    fn reset(&mut self) {}
}
