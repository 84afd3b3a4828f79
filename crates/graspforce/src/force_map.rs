//! The force maps `D_{i,l}` of every vertex (Section III-B, eq. 11; Section IV-C, step 3):
//! `f_i = D_{i,l} w` splits a wrench `w` among the contacts at vertex `l`, as the paper's
//! method and the all-vertices method use them. A fourth row gives a soft contact's
//! torsion about its normal the same way.

use crate::error::{Error, Result};
use crate::grasp::PrimitiveWrenches;
use crate::linalg::Vec6;
use crate::polytope::Polytope;
use crate::table::ForceMap;
use nalgebra::{Matrix6, Vector6};

/// `D_{i,l} = S_i C_{i,l}` with `C_l = I_{l,1} W_{l,1}^+` for every vertex `l` and contact
/// `i`, vertex-major (`m` maps per vertex).
///
/// `W_{l,1}` has full row rank, so `W_{l,1}^+ w` is the least-norm `λ` with
/// `W_{l,1} λ = w`; that set does not change under the whitening `Φ`, so the
/// pseudo-inverse is formed in whitened coordinates, `W^+ = W'ᵀ (W' W'ᵀ)^{-1} Φ`, where it
/// is well conditioned: row `k` is `w'_kᵀ P` with `P = (W' W'ᵀ)^{-1} Φ`, one Cholesky
/// solve per degenerate vertex. At a simplicial vertex `W^+` is its one basis's inverse.
pub(crate) fn force_maps(
    contacts: usize,
    pw: &PrimitiveWrenches,
    p: &Polytope,
) -> Result<Vec<ForceMap>> {
    let m = contacts;
    // The budget of the build fills in `budget` (see `build::table`).
    let mut out = crate::alloc::try_filled(p.len() * m, [[0.0; 6]; 4])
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
        let internal = |k: u32| Vector6::from(p.internal[k as usize]);
        let gram: Matrix6<f64> = inc
            .iter()
            .map(|&k| internal(k) * internal(k).transpose())
            .sum();
        let chol = gram.cholesky().ok_or_else(|| {
            Error::Numerical(format!("vertex {l}: W W^T is not positive definite"))
        })?;
        let pinv = chol.solve(&phi);
        for &k in inc {
            let row = internal(k).transpose() * pinv;
            add(k as usize, &std::array::from_fn(|c| row[c]));
        }
    }
    Ok(out)
}
