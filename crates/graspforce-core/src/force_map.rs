//! The force maps `D_{i,l}` of every vertex (Section III-B, eq. 11; Section IV-C, step 3):
//! `f_i = D_{i,l} w` splits a wrench `w` among the contacts at vertex `l`, as the paper's
//! method and the all-vertices method use them. A fourth row gives a soft contact's
//! torsion about its normal the same way.

use crate::error::{Error, Result};
use crate::grasp::{Grasp, PrimitiveWrenches, whitening_weights};
use crate::linalg::Vec6;
use crate::polytope::Polytope;
use crate::table::ForceMap;
use alloc::format;
use alloc::vec::Vec;
use nalgebra::{Matrix6, Vector6};

/// `D_{i,l} = S_i C_{i,l}` with `C_l = I_{l,1} W_{l,1}^+` for every vertex `l` and contact
/// `i` of `grasp`, vertex-major (`m` maps per vertex).
///
/// `W_{l,1}` has full row rank, so a pseudo-inverse gives a `λ` with `W_{l,1} λ = w`, and
/// any such `λ` gives the same sigma `Σ λ_k = w·u_l` (every incident wrench has
/// `w_k·u_l = 1`). The pseudo-inverse is formed in the frame the hull was built in, where
/// every wrench is comparable: whitened by `Φ` and scaled by the whitening weight `a_k`
/// of its contact (`f_ref / f_i^U`, so that force bounds of very different sizes do not
/// make the normal equations ill-conditioned). With `v_k = a_k Φ w_k` and
/// `G = Σ v_k v_kᵀ`, the least-norm split of the scaled wrenches is
/// `λ_k = a_k v_kᵀ G^{-1} Φ w`: one Cholesky solve per degenerate vertex, refined once
/// against its residual, so that `Σ_k λ_k w_k = w` holds to round-off. When every
/// contact has the same force bound (`a_k = 1`) this is the paper's least-norm `λ`
/// (eq. 10). At a simplicial vertex `W^+` is its one basis's inverse.
pub fn force_maps(grasp: &Grasp, pw: &PrimitiveWrenches, p: &Polytope) -> Result<Vec<ForceMap>> {
    let m = grasp.len();
    let weight = whitening_weights(grasp, pw);
    // The budget of the build fills in `budget` (see `build::table`).
    let mut out = crate::fallible::try_filled(p.len() * m, [[0.0; 6]; 4])
        .map_err(|bytes| Error::OutOfMemory { bytes, budget: 0 })?;
    let phi = Matrix6::from_fn(|r, c| p.whitening()[r][c]);
    for l in 0..p.len() {
        let inc = p.incident(l);
        let maps = &mut out[l * m..(l + 1) * m];
        let mut add = |k: usize, row: &Vec6| {
            let map = &mut maps[pw.contact[k] as usize];
            let s = &pw.local[k];
            for (mr, &sr) in map.iter_mut().zip([s[0], s[1], s[2], pw.torsion[k]].iter()) {
                for (x, &y) in mr.iter_mut().zip(row) {
                    *x += sr * y;
                }
            }
        };
        if inc.len() == 6 {
            let b = &p.bases()[p.bases_of(l).start];
            for (r, &k) in b.members.iter().enumerate() {
                add(k as usize, &b.inverse_row(r));
            }
            continue;
        }
        let scaled = |k: u32| Vector6::from(p.internal[k as usize]) * weight[k as usize];
        let gram: Matrix6<f64> = inc.iter().map(|&k| scaled(k) * scaled(k).transpose()).sum();
        let chol = gram.cholesky().ok_or_else(|| {
            Error::Numerical(format!("vertex {l}: W W^T is not positive definite"))
        })?;
        let mut y = chol.solve(&phi);
        let residual = phi - gram * y;
        y += chol.solve(&residual);
        for &k in inc {
            let row = scaled(k).transpose() * y * weight[k as usize];
            add(k as usize, &core::array::from_fn(|c| row[c]));
        }
    }
    Ok(out)
}
