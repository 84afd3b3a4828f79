//! A certificate of optimality: LP duality for eq. 14, checkable from the grasp alone.
//!
//! `λ` is feasible for the force LP (minimize `Σ λ_k` subject to `W λ = w`, `λ >= 0`,
//! eq. 7–8) and `u` is feasible for its dual (maximize `w·u` subject to `w_kᵀ u <= 1`,
//! eq. 14). Weak duality gives `w·u <= Σ λ_k` for any such pair, so when the two values
//! agree both are optimal. A caller who distrusts the solver recomputes the three
//! residuals below from the primitive wrenches.

use crate::linalg::{Vec6, dot6, mat_vec6, norm6};
use crate::scale::{exponent, largest, pow2};
use crate::solution::Solution;
use crate::table::ForceTable;

/// The evidence that an answer is optimal, with its residuals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Certificate {
    /// The wrenches that carry force (indices into [`crate::PrimitiveWrenches`], whose
    /// `contact` names each one's contact).
    pub support: [u32; 6],
    /// Their coefficients `λ_k`.
    pub lambda: [f64; 6],
    /// The dual point `u`, the solution vertex of the polar polytope, in the user's units.
    pub dual: Vec6,
    /// `|Σ λ_k w_k − w| / |w|` (measured in the table's whitened wrench coordinates, where
    /// forces and moments are comparable).
    pub primal_residual: f64,
    /// `max_k (w_k·u − 1)` over every primitive wrench, or 0 if none exceeds 1.
    pub dual_residual: f64,
    /// `|Σ λ_k − w·u| / Σ λ_k`.
    pub duality_gap: f64,
    /// The smallest `λ_k` (nonnegative up to round-off).
    pub min_lambda: f64,
}

impl Certificate {
    /// The certificate of a solution for the external wrench `w_ext`, or `None` when the
    /// solution carries no basis (methods other than the walk).
    pub fn of(table: &ForceTable, w_ext: &Vec6, sol: &Solution) -> Option<Certificate> {
        sol.basis?;
        let w = w_ext.map(|x| -x);
        let p = table.polytope();
        let u = table.vertices()[sol.vertex as usize];
        // Measured on `w` and `λ` scaled by a power of two (exactly) to a largest component
        // of `w` near 1: relative, and free of overflow in the squares at any finite scale.
        let big = largest(&w);
        let c = match big > 0.0 && big.is_finite() {
            true => pow2(-exponent(big, -1022)),
            false => 1.0,
        };
        let unit = w.map(|x| x * c);
        let mut r = unit.map(|x| -x);
        for (&k, &l) in sol.support.iter().zip(&sol.lambda) {
            let wk = &table.wrenches().wrench[k as usize];
            for (ri, x) in r.iter_mut().zip(wk) {
                *ri += l * c * x;
            }
        }
        let scale = norm6(&mat_vec6(p.whitening(), &unit)).max(f64::MIN_POSITIVE);
        let primal_residual = norm6(&mat_vec6(p.whitening(), &r)) / scale;
        let dual_residual = table
            .wrenches()
            .wrench
            .iter()
            .map(|wk| dot6(wk, &u) - 1.0)
            .fold(0.0, f64::max);
        let sigma: f64 = sol.lambda.iter().sum();
        let duality_gap = (sigma - dot6(&w, &u)).abs() / sigma.abs().max(f64::MIN_POSITIVE);
        Some(Certificate {
            support: sol.support,
            lambda: sol.lambda,
            dual: u,
            primal_residual,
            dual_residual,
            duality_gap,
            min_lambda: sol.lambda.iter().copied().fold(f64::INFINITY, f64::min),
        })
    }

    /// True when every residual is within `tol` (relative to sigma for `λ`).
    pub fn holds(&self, tol: f64) -> bool {
        let sigma: f64 = self.lambda.iter().sum();
        self.primal_residual <= tol
            && self.dual_residual <= tol
            && self.duality_gap <= tol
            && self.min_lambda >= -tol * sigma.abs().max(f64::MIN_POSITIVE)
    }
}
