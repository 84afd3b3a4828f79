//! A linear change of wrench coordinates that makes the point set isotropic.
//!
//! Mixed units (N and N·mm) make wrench space badly scaled. For any invertible `Φ`,
//! `W λ = w` holds exactly when `Φ W λ = Φ w`, so the optimal `λ` of the LP, and the facet
//! structure of conv{w_k}, do not change under `w ↦ Φ w`; the polar polytope maps by
//! `u ↦ Φ^{-T} u`. We choose `Φ = Λ^{-1/2} Vᵀ S`, where `S` divides each coordinate by its
//! root mean square and `V Λ Vᵀ` is the eigen-decomposition of the covariance
//! `(1/K) Σ (S w_k)(S w_k)ᵀ`, so that the transformed wrenches have unit covariance.
//! Scaling first keeps the eigenvalues comparable, so that a direction the wrenches do not
//! span shows as an eigenvalue at round-off level rather than below the solver's noise.

use crate::linalg::{Mat6, Vec6};
use nalgebra::{Matrix6, SymmetricEigen};

/// Eigenvalue ratio (after scaling) below which the wrenches are taken not to span R⁶:
/// a singular value below 1e-6 of the largest.
const RANK_TOL: f64 = 1e-12;

/// The whitening transform, or a unit direction `g` (user units) with `g·w_k ≈ 0` for
/// every `k` when the wrenches do not span wrench space.
pub(super) fn whitening(w: &[Vec6]) -> Result<Mat6, Vec6> {
    let n = w.len().max(1) as f64;
    let mut scale = [0.0f64; 6];
    for wk in w {
        for (s, x) in scale.iter_mut().zip(wk) {
            *s += x * x;
        }
    }
    let scale = scale.map(|s| {
        let rms = (s / n).sqrt();
        if rms > 0.0 { 1.0 / rms } else { 1.0 }
    });
    let mut c = Matrix6::<f64>::zeros();
    for wk in w {
        for i in 0..6 {
            for j in 0..6 {
                c[(i, j)] += wk[i] * scale[i] * wk[j] * scale[j];
            }
        }
    }
    c /= n;
    let eig = SymmetricEigen::new(c);
    let max = eig.eigenvalues.max();
    let (imin, min) = eig.eigenvalues.argmin();
    let full_rank = max > 0.0 && min > RANK_TOL * max;
    if !full_rank {
        // g·w = (S g_s)·w where g_s·(S w) ≈ 0.
        let v = eig.eigenvectors.column(imin);
        let g: Vec6 = std::array::from_fn(|i| v[i] * scale[i]);
        let len = g.iter().map(|x| x * x).sum::<f64>().sqrt();
        return Err(g.map(|x| x / len));
    }
    let mut phi = [[0.0; 6]; 6];
    for (r, row) in phi.iter_mut().enumerate() {
        let s = 1.0 / eig.eigenvalues[r].sqrt();
        for (col, x) in row.iter_mut().enumerate() {
            *x = s * eig.eigenvectors[(col, r)] * scale[col];
        }
    }
    Ok(phi)
}
