//! A linear program per instant (eq. 14 by the simplex method, the paper's method 1): the
//! baseline the table-based methods are measured against.

use super::{Method, MethodKind};
use crate::linalg::{Vec6, dot6, from_columns, invert6, mat_vec6};
use crate::table::ForceTable;
use graspforce_core::error::{Error, Result};
use graspforce_core::scale::{Finite, hand_wrench};
use graspforce_core::solution::{ContactForce, Solution, Status};
use microlp::{ComparisonOp, OptimizationDirection, Problem, SolveOptions};

/// A linear program per instant, solved from scratch by the simplex method (microlp):
/// minimize `Σ λ_k` subject to `Σ λ_k w_k = w`, `λ >= 0` (eq. 7–8), then polished.
///
/// Each equality row is divided by its largest coefficient, and the wrench by its largest
/// component (the LP is homogeneous: `λ(c w) = c λ(w)`), so that any finite wrench is
/// well scaled; for microlp, entries below 1e-13 of a row's largest (round-off of zeros
/// such as `sin(pi)`) are set to zero. microlp holds each constraint only to its
/// feasibility tolerance and reports no basis, so its answer is the start of a polish
/// (`polish`): the basis it points at is refactored in full precision from the exact
/// coefficients, and primal simplex steps (Bland's rule) continue from there until the
/// basis is primal and dual feasible to working precision. An answer that still fails
/// the check is an error ([`Error::Inaccurate`]), never a row reported as optimal.
#[derive(Debug, Clone)]
pub struct Simplex<'t> {
    table: &'t ForceTable,
    /// The rows given to microlp (scaled, round-off zeros dropped).
    rows: [Vec<f64>; 6],
    /// The scaled wrenches with every digit, for the polish: `columns[k][r]`.
    columns: Vec<Vec6>,
    row_scale: Vec6,
}

impl<'t> Simplex<'t> {
    /// The method over `table`.
    pub fn new(table: &'t ForceTable) -> Self {
        let w = &table.wrenches().wrench;
        let mut row_scale = [1.0; 6];
        for (r, s) in row_scale.iter_mut().enumerate() {
            let max = w.iter().map(|wk| wk[r].abs()).fold(0.0, f64::max);
            *s = if max > 0.0 { 1.0 / max } else { 1.0 };
        }
        let columns: Vec<Vec6> = w
            .iter()
            .map(|wk| std::array::from_fn(|r| wk[r] * row_scale[r]))
            .collect();
        let rows = std::array::from_fn(|r| {
            columns
                .iter()
                .map(|a| if a[r].abs() < 1e-13 { 0.0 } else { a[r] })
                .collect()
        });
        Simplex {
            table,
            rows,
            columns,
            row_scale,
        }
    }

    /// The optimal `λ` for the hand wrench `w`, one entry per primitive wrench.
    pub fn coefficients(&self, w: &Vec6) -> Result<Vec<f64>> {
        let fail = |message: String| Error::Solver {
            method: "simplex",
            message,
        };
        let scaled: Vec6 = std::array::from_fn(|r| w[r] * self.row_scale[r]);
        let size = scaled.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let k = self.table.wrenches().len();
        if size == 0.0 {
            return Ok(vec![0.0; k]);
        }
        if !size.is_finite() {
            return Err(Error::ResultNotFinite {
                method: "simplex",
                w_ext: w.map(|x| -x),
            });
        }
        let rhs = scaled.map(|x| x / size);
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
            .map_err(|e| fail(e.to_string()))?
            .into_solution()
            .map_err(|e| fail(format!("{:?}", e.termination_reason())))?;
        let start: Vec<f64> = vars.iter().map(|&v| solution.var_value(v)).collect();
        let polished =
            polish(&self.columns, &rhs, &start).map_err(|problem| Error::Inaccurate {
                method: "simplex",
                w_ext: w.map(|x| -x),
                problem,
            })?;
        Ok(polished.into_iter().map(|x| x * size).collect())
    }
}

/// `λ_B` counts as negative below `−PRIMAL · Σ|λ_B|`.
const PRIMAL: f64 = 1e-12;
/// A reduced cost `1 − a_k·u` counts as negative below `−DUAL · max(1, Σ_i |a_ki u_i|)`.
const DUAL: f64 = 1e-11;
/// The equilibrium `A_B λ_B = b` must hold to `RESIDUAL · (|b| + Σ|a_k| |λ_k|)`.
const RESIDUAL: f64 = 1e-12;

/// An exact optimal basic solution near microlp's `λ`: the basis is its support (largest
/// coefficients first), completed to six independent columns; then, with the basis
/// refactored from the exact coefficients at every step, primal simplex steps by Bland's
/// rule (which cannot cycle) until the basis is optimal: `λ_B = A_B^{-1} b >= 0` (primal
/// feasible) and `a_k·u <= 1` for every `k`, where `u = A_B^{-T} 1` (dual feasible, eq.
/// 12), so that `Σ λ = b·u` is the optimum by weak duality. `Err` says which check failed.
fn polish(a: &[Vec6], b: &Vec6, start: &[f64]) -> std::result::Result<Vec<f64>, String> {
    let k = a.len();
    let mut order: Vec<usize> = (0..k).collect();
    // The support first (largest λ first), then the others by index.
    order.sort_by(|&x, &y| {
        let (lx, ly) = (start[x].max(0.0), start[y].max(0.0));
        ly.total_cmp(&lx).then(x.cmp(&y))
    });
    let mut basis = independent_columns(a, &order).ok_or("the wrenches do not span R^6")?;
    let mut lambda = [0.0; 6];
    let mut u = [0.0; 6];
    for _ in 0..(50 + 4 * k) {
        let cols = basis.map(|j| a[j]);
        let inv = invert6(&from_columns(&cols), 1e-14).ok_or("a singular basis")?;
        lambda = mat_vec6(&inv, b);
        // One step of iterative refinement: λ += A_B^{-1} (b − A_B λ).
        let mut r = *b;
        for (col, &l) in cols.iter().zip(&lambda) {
            for (ri, x) in r.iter_mut().zip(col) {
                *ri -= l * x;
            }
        }
        for (l, c) in lambda.iter_mut().zip(mat_vec6(&inv, &r)) {
            *l += c;
        }
        u = [0.0; 6];
        for row in &inv {
            for (ui, x) in u.iter_mut().zip(row) {
                *ui += x;
            }
        }
        // Entering: the lowest index with a negative reduced cost (Bland).
        let entering = (0..k).find(|&j| {
            !basis.contains(&j) && {
                let size: f64 = a[j].iter().zip(&u).map(|(x, y)| (x * y).abs()).sum();
                1.0 - dot6(&a[j], &u) < -DUAL * size.max(1.0)
            }
        });
        let Some(e) = entering else {
            break;
        };
        let d = mat_vec6(&inv, &a[e]);
        // Leaving: the ratio test, ties to the lowest wrench index (Bland); coordinates
        // that are negative by round-off count as zero.
        let mut leave: Option<(usize, f64)> = None;
        let dmax = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..6 {
            if d[i] > 1e-12 * dmax {
                let ratio = lambda[i].max(0.0) / d[i];
                let better = match leave {
                    None => true,
                    Some((l, r)) => ratio < r || (ratio == r && basis[i] < basis[l]),
                };
                if better {
                    leave = Some((i, ratio));
                }
            }
        }
        let Some((i, _)) = leave else {
            return Err("the linear program is unbounded along a wrench".to_owned());
        };
        basis[i] = e;
    }
    // The checks of an optimal basic solution, on the final basis.
    let abs_sum: f64 = lambda.iter().map(|x| x.abs()).sum();
    let min = lambda.iter().copied().fold(f64::INFINITY, f64::min);
    if min.is_nan() || min < -PRIMAL * abs_sum {
        return Err(format!(
            "a force coefficient is {min:e} (of {abs_sum:e} in all): not in its friction cone"
        ));
    }
    let mut r = b.map(|x| -x);
    let mut size = b.iter().map(|x| x * x).sum::<f64>().sqrt();
    for (&j, &l) in basis.iter().zip(&lambda) {
        for (ri, x) in r.iter_mut().zip(&a[j]) {
            *ri += l * x;
        }
        size += l.abs() * a[j].iter().map(|x| x * x).sum::<f64>().sqrt();
    }
    let residual = r.iter().map(|x| x * x).sum::<f64>().sqrt();
    if residual.is_nan() || residual > RESIDUAL * size {
        return Err(format!(
            "the forces leave {:e} of the wrench unbalanced (relative)",
            residual / size.max(f64::MIN_POSITIVE)
        ));
    }
    let worst = a
        .iter()
        .map(|aj| {
            let size: f64 = aj.iter().zip(&u).map(|(x, y)| (x * y).abs()).sum();
            (dot6(aj, &u) - 1.0) / size.max(1.0)
        })
        .fold(f64::NEG_INFINITY, f64::max);
    if worst.is_nan() || worst > DUAL {
        return Err(format!(
            "no optimal basis was found (a reduced cost is {:e}): sigma may not be the least",
            -worst
        ));
    }
    let mut out = vec![0.0; k];
    for (&j, &l) in basis.iter().zip(&lambda) {
        out[j] = l;
    }
    Ok(out)
}

/// Six linearly independent columns, taken greedily in `order` (a column is kept when its
/// part orthogonal to those kept is more than 1e-9 of its length).
fn independent_columns(a: &[Vec6], order: &[usize]) -> Option<[usize; 6]> {
    let mut chosen = [0usize; 6];
    let mut q: Vec<Vec6> = Vec::with_capacity(6);
    for &j in order {
        let len = a[j].iter().map(|x| x * x).sum::<f64>().sqrt();
        if len == 0.0 {
            continue;
        }
        let mut v = a[j].map(|x| x / len);
        // Twice, for orthogonality to working precision.
        for _ in 0..2 {
            for qi in &q {
                let c = dot6(qi, &v);
                for (x, y) in v.iter_mut().zip(qi) {
                    *x -= c * y;
                }
            }
        }
        let rest = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if rest > 1e-9 {
            chosen[q.len()] = j;
            q.push(v.map(|x| x / rest));
            if q.len() == 6 {
                return Some(chosen);
            }
        }
    }
    None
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
        for (&l, e) in lambda.iter().zip(t.generators()) {
            out.forces[e.contact as usize].add_scaled(l, e);
            sigma += l;
        }
        out.sigma = sigma;
        // The LP does not name a vertex; locate one that attains p(w) (eq. 17).
        out.vertex = t.best_vertex(&w).0;
        out.basis = None;
        out.steps = 0;
        out.status = Status::LinearProgram;
        let mut finite = Finite::new();
        finite.add(sigma);
        for x in out.forces.iter().flat_map(|f| f.numbers()) {
            finite.add(*x);
        }
        finite.or_too_large(&w, MethodKind::Simplex)
    }

    fn reset(&mut self) {}
}
