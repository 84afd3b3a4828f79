//! Validation of a polar polytope against its primitive wrenches: every index the online
//! methods follow, and the numbers they rely on.
//!
//! The online answers are exact because of three facts, each checked here: a basis's
//! stored inverse inverts the matrix of its members (so `λ = M_B^{-1} w` solves
//! `W λ = w`, eq. 7), its vertex `u_l = M_B^{-T} 1` is the stored one, and every vertex is
//! feasible for the dual (`w_k·u_l <= 1` for every `k`, eq. 12), with its incident
//! wrenches tight. With them, a walk that stops at `λ >= 0` has sigma `Σ λ = w·u_l`, the
//! optimum by weak duality (see [`crate::Certificate`]). The table file loader runs these
//! checks on every table it reads, and the tests on the tables they build.

use super::Polytope;
use super::basis::NO_NEIGHBOUR;
use super::scan::Columns;
use crate::linalg::{Vec6, dot6, mat_vec6};
use alloc::format;
use alloc::string::String;
use alloc::vec;
use core::fmt;

/// Slack or identity error allowed in a check, relative to the size of the terms that
/// produce it (the build itself keeps these near 1e-12).
const RELATIVE: f64 = 1e-7;
/// Absolute slack a vertex may exceed its constraints by (the build refuses a vertex past
/// 1e-6 in whitened units).
const ABSOLUTE: f64 = 1e-6;

/// What is wrong with a polytope.
#[derive(Debug, Clone, PartialEq)]
pub struct Inconsistency(pub String);

impl fmt::Display for Inconsistency {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl core::error::Error for Inconsistency {}

fn fail<T>(message: String) -> Result<T, Inconsistency> {
    Err(Inconsistency(message))
}

impl Polytope {
    /// Checks the polytope against its primitive wrenches `w_k` (user units): the sizes and
    /// order of every array, every index in range, each basis's members incident to its
    /// facet, each stored inverse against its members, each vertex against its bases, and
    /// each vertex feasible with its incident wrenches tight (`O(L K)` inner products).
    pub fn validate(&self, wrenches: &[Vec6]) -> Result<(), Inconsistency> {
        self.check_structure(wrenches.len())?;
        self.check_whitening(wrenches)?;
        self.check_bases(wrenches)?;
        self.check_vertices(wrenches)
    }

    fn check_structure(&self, k: usize) -> Result<(), Inconsistency> {
        let l = self.vertices.len();
        if l == 0 {
            return fail("the polytope has no vertices".into());
        }
        if self.internal.len() != k {
            return fail(format!(
                "{} whitened wrenches for {k} primitive wrenches",
                self.internal.len()
            ));
        }
        if self.incidence.rows() != l || self.adjacency.rows() != l || self.facet_bases.len() != l {
            return fail(format!("{l} vertices but other row counts"));
        }
        for v in 0..l {
            let inc = self.incidence.row(v);
            if inc.len() < 6 || !ascending(inc) || inc.last().is_some_and(|&x| x as usize >= k) {
                return fail(format!(
                    "vertex {v}: its incident wrenches are not six or more ascending indices below {k}"
                ));
            }
            let adj = self.adjacency.row(v);
            if !ascending(adj) || adj.iter().any(|&g| g as usize >= l || g as usize == v) {
                return fail(format!("vertex {v}: a neighbour that does not exist"));
            }
        }
        let nb = self.bases.len();
        let mut total = 0usize;
        for (v, &[first, count]) in self.facet_bases.iter().enumerate() {
            let end = (first as usize).checked_add(count as usize);
            if count == 0 || end.is_none_or(|e| e > nb) {
                return fail(format!("vertex {v}: its bases lie outside the basis array"));
            }
            total += count as usize;
        }
        if total != nb {
            return fail(format!("the vertices list {total} bases of {nb}"));
        }
        for v in 0..l {
            if self.bases_of(v).any(|b| self.bases[b].facet as usize != v) {
                return fail(format!(
                    "vertex {v}: one of its bases belongs to another vertex"
                ));
            }
        }
        for (i, b) in self.bases.iter().enumerate() {
            let facet = b.facet as usize;
            if facet >= l {
                return fail(format!("basis {i}: its facet does not exist"));
            }
            let inc = self.incidence.row(facet);
            if !ascending(&b.members) || b.members.iter().any(|m| inc.binary_search(m).is_err()) {
                return fail(format!(
                    "basis {i}: its members are not ascending wrenches incident to vertex {facet}"
                ));
            }
            if b.neighbour
                .iter()
                .any(|&x| x != NO_NEIGHBOUR && x as usize >= nb)
            {
                return fail(format!("basis {i}: a neighbour that does not exist"));
            }
        }
        Ok(())
    }

    fn check_whitening(&self, wrenches: &[Vec6]) -> Result<(), Inconsistency> {
        for (k, (w, wi)) in wrenches.iter().zip(&self.internal).enumerate() {
            let phi_w = mat_vec6(&self.whitening, w);
            for r in 0..6 {
                let size: f64 = (0..6).map(|c| (self.whitening[r][c] * w[c]).abs()).sum();
                if !within(phi_w[r] - wi[r], RELATIVE * size.max(f64::MIN_POSITIVE)) {
                    return fail(format!(
                        "wrench {k}: its whitened copy is not the whitening of it"
                    ));
                }
            }
        }
        Ok(())
    }

    fn check_bases(&self, wrenches: &[Vec6]) -> Result<(), Inconsistency> {
        for (i, b) in self.bases.iter().enumerate() {
            // M_B^{-1} M_B = I, entry by entry, relative to the size of each product's terms.
            let mut u = [0.0; 6];
            for r in 0..6 {
                let row = b.inverse_row(r);
                for (c, &m) in b.members.iter().enumerate() {
                    let w = &wrenches[m as usize];
                    let want = if r == c { 1.0 } else { 0.0 };
                    let error = dot6(&row, w) - want;
                    // The allowance is at least RELATIVE: form the terms' size only past it.
                    if !within(error, RELATIVE)
                        && !within(error, RELATIVE * abs_terms(&row, w).max(1.0))
                    {
                        return fail(format!(
                            "basis {i}: its stored inverse does not invert its members' matrix"
                        ));
                    }
                }
                for (ui, x) in u.iter_mut().zip(row) {
                    *ui += x;
                }
            }
            // u_B = M_B^{-T} 1 is the facet's vertex.
            let v = &self.vertices[b.facet as usize];
            for m in &b.members {
                let w = &wrenches[*m as usize];
                let error = dot6(&u, w) - dot6(v, w);
                if !within(error, RELATIVE) && !within(error, RELATIVE * abs_terms(v, w).max(1.0)) {
                    return fail(format!(
                        "basis {i}: its vertex M_B^-T 1 is not vertex {}",
                        b.facet
                    ));
                }
            }
        }
        Ok(())
    }

    /// The largest violation `w_k·u_l − 1` of a constraint of eq. 12 at a vertex, over
    /// every vertex and wrench, relative to `max(1, 1e-3 Σ_i |w_ki u_li|)` (the rounding
    /// of the inner product, with room). By weak duality a walk that stops at `λ >= 0`
    /// has sigma within this (relative) of the optimum, so it bounds the error of every
    /// online answer (see [`crate::Certificate`]).
    pub fn worst_violation(&self, wrenches: &[Vec6]) -> f64 {
        let columns = Columns::new(wrenches);
        let mut dots = vec![0.0; wrenches.len()];
        let mut worst = 0.0f64;
        for u in &self.vertices {
            columns.dots(u, &mut dots);
            for (w, &d) in wrenches.iter().zip(&dots) {
                // A satisfied constraint (d <= 1) adds nothing to a maximum that starts at 0.
                if d > 1.0 || d.is_nan() {
                    let v = (d - 1.0) / (1e-3 * abs_terms(u, w)).max(1.0);
                    worst = if v > worst || v.is_nan() { v } else { worst };
                }
            }
        }
        worst
    }

    /// The last of [`Polytope::validate`]'s checks alone: each vertex finite and feasible,
    /// with its incident wrenches tight.
    pub fn check_vertices(&self, wrenches: &[Vec6]) -> Result<(), Inconsistency> {
        let columns = Columns::new(wrenches);
        let mut dots = vec![0.0; wrenches.len()];
        for (v, u) in self.vertices.iter().enumerate() {
            if !u.iter().all(|x| x.is_finite()) {
                return fail(format!("vertex {v} is not finite"));
            }
            columns.dots(u, &mut dots);
            let inc = self.incidence.row(v);
            let mut next = 0;
            for (k, (w, &d)) in wrenches.iter().zip(&dots).enumerate() {
                let slack = 1.0 - d;
                let incident = inc.get(next) == Some(&(k as u32));
                if incident {
                    next += 1;
                }
                // Within the absolute allowance, the relative one need not be formed.
                let clear = if incident {
                    slack.abs() <= ABSOLUTE
                } else {
                    slack >= -ABSOLUTE
                };
                if clear {
                    continue;
                }
                let tol = ABSOLUTE + RELATIVE * abs_terms(u, w);
                let ok = if incident {
                    slack.abs() <= tol
                } else {
                    slack >= -tol
                };
                if !ok {
                    return fail(format!(
                        "vertex {v}: wrench {k} has slack {slack:e} ({})",
                        if incident {
                            "listed as incident, so it must be tight"
                        } else {
                            "a vertex must satisfy every constraint w_k·u <= 1"
                        }
                    ));
                }
            }
        }
        Ok(())
    }
}

/// `Σ_i |u_i w_i|`, the size of the terms of `u·w`.
fn abs_terms(u: &Vec6, w: &Vec6) -> f64 {
    u.iter().zip(w).map(|(a, x)| (a * x).abs()).sum()
}

/// `|error| <= tol`, false for NaN.
fn within(error: f64, tol: f64) -> bool {
    error.abs() <= tol
}

fn ascending(xs: &[u32]) -> bool {
    xs.windows(2).all(|w| w[0] < w[1])
}
