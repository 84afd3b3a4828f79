//! The first vertex of the polar polytope (paper Section IV-A, step 1).
//!
//! Instead of searching 6-subsets, we start at the interior point `u = 0` of
//! `W_c^* = {u : w_k·u <= 1}` (eq. 12) and move along a direction orthogonal to the
//! constraints already tight until a new one blocks. Each move keeps the tight constraints
//! tight, and each blocking wrench has a component along the direction, so it is
//! independent of the earlier ones: six moves reach a vertex. A move that nothing blocks
//! is a direction of recession, which proves that the grasp is not force-closure.

use crate::linalg::{Vec6, dot6, norm6};

/// A generic direction (no special relation to the coordinate axes).
const GENERIC: Vec6 = [0.83, -0.35, 0.61, 0.17, -0.52, 0.29];

/// Outcome of the search for a first vertex.
pub(super) enum Start {
    /// Six independent tight constraints.
    Vertex([u32; 6]),
    /// A unit direction `d` with `w_k·d <= ray_tol` for all `k`.
    Recession(Vec6),
}

pub(super) fn first_vertex(w: &[Vec6], ray_tol: f64) -> Start {
    let mut u = [0.0; 6];
    let mut basis: Vec<Vec6> = Vec::with_capacity(6);
    let mut tight = [0u32; 6];
    for slot in tight.iter_mut() {
        let d = direction(&basis);
        let mut best: Option<(usize, f64)> = None;
        for (k, wk) in w.iter().enumerate() {
            let a = dot6(wk, &d);
            if a > ray_tol * norm6(wk) {
                let t = ((1.0 - dot6(wk, &u)) / a).max(0.0);
                if best.is_none_or(|(_, bt)| t < bt) {
                    best = Some((k, t));
                }
            }
        }
        let Some((k, t)) = best else {
            return Start::Recession(d);
        };
        for (ui, di) in u.iter_mut().zip(&d) {
            *ui += t * di;
        }
        *slot = k as u32;
        // |P⊥ w_k| >= w_k·d > 0, so the part is never zero.
        basis.push(orthonormal_part(&w[k], &basis, 0.0));
    }
    Start::Vertex(tight)
}

/// A unit vector orthogonal to the orthonormal `basis`: the projection of a generic
/// vector, or of the coordinate axis that keeps the most of its length.
fn direction(basis: &[Vec6]) -> Vec6 {
    let p = orthonormal_part(&GENERIC, basis, 1e-6);
    if norm6(&p) > 0.0 {
        return p;
    }
    (0..6)
        .map(|i| {
            let mut e = [0.0; 6];
            e[i] = 1.0;
            e
        })
        .map(|e| orthonormal_part(&e, basis, 1e-6))
        .max_by(|a, b| norm6(a).total_cmp(&norm6(b)))
        .unwrap_or(GENERIC)
}

/// The part of `v` orthogonal to the orthonormal `basis`, normalized (zero if what is left
/// is at most `rel_tol` of the length of `v`).
fn orthonormal_part(v: &Vec6, basis: &[Vec6], rel_tol: f64) -> Vec6 {
    let mut r = *v;
    for _ in 0..2 {
        for q in basis {
            let c = dot6(&r, q);
            for (ri, qi) in r.iter_mut().zip(q) {
                *ri -= c * qi;
            }
        }
    }
    let n = norm6(&r);
    if n <= rel_tol * norm6(v) || n == 0.0 {
        return [0.0; 6];
    }
    r.map(|x| x / n)
}
