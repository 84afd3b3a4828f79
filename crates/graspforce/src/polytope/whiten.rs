//! A linear change of wrench coordinates that makes the point set isotropic.
//!
//! Mixed units (N and N·mm) make wrench space badly scaled. For any invertible `Φ`,
//! `W λ = w` holds exactly when `Φ W λ = Φ w`, so the optimal `λ` of the LP, and the facet
//! structure of conv{w_k}, do not change under `w ↦ Φ w`; the polar polytope maps by
//! `u ↦ Φ^{-T} u`. We choose `Φ = Λ^{-1/2} Vᵀ` from the eigen-decomposition
//! `(1/K) Σ w_k w_kᵀ = V Λ Vᵀ`, so that the transformed wrenches have unit covariance.

use crate::linalg::{Mat6, Vec6};
use nalgebra::{Matrix6, SymmetricEigen};

/// Eigenvalue ratio below which the wrenches are taken not to span R⁶.
const RANK_TOL: f64 = 1e-20;

/// The whitening transform, or a unit direction `g` with `g·w_k ≈ 0` for every `k` when
/// the wrenches do not span wrench space.
pub(super) fn whitening(w: &[Vec6]) -> Result<Mat6, Vec6> {
    let mut c = Matrix6::<f64>::zeros();
    for wk in w {
        for i in 0..6 {
            for j in 0..6 {
                c[(i, j)] += wk[i] * wk[j];
            }
        }
    }
    c /= w.len().max(1) as f64;
    let eig = SymmetricEigen::new(c);
    let max = eig.eigenvalues.max();
    let (imin, min) = eig.eigenvalues.argmin();
    let full_rank = max > 0.0 && min > RANK_TOL * max;
    if !full_rank {
        let v = eig.eigenvectors.column(imin);
        return Err([v[0], v[1], v[2], v[3], v[4], v[5]]);
    }
    let mut phi = [[0.0; 6]; 6];
    for (r, row) in phi.iter_mut().enumerate() {
        let s = 1.0 / eig.eigenvalues[r].sqrt();
        for (col, x) in row.iter_mut().enumerate() {
            *x = s * eig.eigenvectors[(col, r)];
        }
    }
    Ok(phi)
}
