//! Splitting one facet of conv{w_k} into simplicial bases.
//!
//! A facet with more than six incident wrenches (a degenerate vertex of the polar polytope)
//! is split by the *lexicographic rule*: perturb the right-hand sides of eq. 12 to
//! `w_k·u <= 1 + ε^(k+1)`, so that wrench 0 moves most. The perturbed polytope is simple;
//! its vertices are the *bases* — six incident wrenches `B` with a nonsingular matrix
//! `M_B` — that stay feasible for every small `ε`, and they form the regular (placing)
//! triangulation of the facet that inserts wrenches in decreasing index. Because the rule
//! is one global order, two facets split their shared ridge the same way, and the simplex
//! method on the perturbed problem cannot cycle, which is what the online walk relies on.
//!
//! Every predicate is a sign of the coordinates `α = M_B^{-1} w_k` of incident wrenches;
//! the zero tests are the only tolerances.

use super::basis::{Cell, Factored};
use super::scan::set_key;
use crate::linalg::{Vec6, dot6, mat_vec6, norm6};
use rustc_hash::FxHashMap;

/// Marks a face of a basis that lies on the facet's boundary (a ridge of conv{w_k}).
pub(super) const BOUNDARY: u32 = u32::MAX;

/// A face of the triangulation on the facet's boundary.
pub(super) struct BoundaryFace {
    /// Local basis index.
    pub basis: u32,
    /// Slot of the member not on the face.
    pub slot: u8,
    /// Fingerprint of all incident wrenches of the facet on the same ridge.
    pub ridge: u128,
}

/// The split of one facet, with scratch space reused from facet to facet.
#[derive(Default)]
pub(super) struct FacetTriangulation {
    /// The cells of the split, linked by local index (their `facet` is left 0).
    pub bases: Vec<Cell>,
    pub boundary: Vec<BoundaryFace>,
    index: FxHashMap<[u32; 6], u32>,
    /// The incident wrenches outside the current basis: index, coordinates `α` and the
    /// tolerance below which each coordinate counts as zero.
    others: Vec<(u32, Vec6, f64)>,
    ridge: Vec<u32>,
}

impl FacetTriangulation {
    /// Splits the facet whose incident wrenches (ascending indices) are `points`.
    ///
    /// `zero_tol` decides when a coordinate `α` is zero; `pivot_tol` when a basis matrix
    /// is singular.
    ///
    /// `norms` holds `|w_k|`. When `careful`, a basis found not lexicographically
    /// feasible (which near-degenerate grasps can bring about) is an error.
    ///
    /// `entry`, a basis of the facet already factored (the one that reached it), starts
    /// the split when it belongs to the triangulation.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn split(
        &mut self,
        points: &[u32],
        entry: Option<&Factored>,
        w: &[Vec6],
        norms: &[f64],
        zero_tol: f64,
        pivot_tol: f64,
        careful: bool,
    ) -> Result<(), String> {
        self.bases.clear();
        self.boundary.clear();
        self.index.clear();
        let usable = entry.filter(|e| {
            coordinates_of_others(&mut self.others, e, points, w, norms, zero_tol);
            lex_feasible(&e.members, &self.others)
        });
        let start = match usable {
            Some(e) => *e,
            None => greedy_basis(points, w, zero_tol)
                .and_then(|m| Factored::direct(m, w, pivot_tol))
                .ok_or_else(|| format!("facet {points:?} does not span wrench space"))?,
        };
        self.index.insert(start.members, 0);
        self.bases.push(Cell {
            basis: start,
            neighbour: [BOUNDARY; 6],
            facet: 0,
        });
        let mut next = 0;
        while next < self.bases.len() {
            let current = self.bases[next].basis;
            let members = current.members;
            coordinates_of_others(&mut self.others, &current, points, w, norms, zero_tol);
            if careful {
                if !lex_feasible(&members, &self.others) {
                    return Err(format!(
                        "basis {members:?} is not lexicographically feasible"
                    ));
                }
            } else {
                debug_assert!(
                    lex_feasible(&members, &self.others),
                    "basis {members:?} is not lexicographically feasible"
                );
            }
            let mut neighbour = [BOUNDARY; 6];
            for (slot, nb) in neighbour.iter_mut().enumerate() {
                let mut entering: Option<usize> = None;
                for (i, (k, a, tol)) in self.others.iter().enumerate() {
                    if a[slot] < -tol {
                        let better = match entering {
                            None => true,
                            Some(e) => {
                                let (l, b, _) = &self.others[e];
                                lex_less(*k, a, *l, b, &members, slot, zero_tol)
                            }
                        };
                        if better {
                            entering = Some(i);
                        }
                    }
                }
                match entering {
                    None => {
                        // The other incident wrenches on the face, ascending as `points`
                        // are, with the five members on it put in their places.
                        self.ridge.clear();
                        self.ridge.extend(
                            self.others
                                .iter()
                                .filter(|(_, a, tol)| a[slot].abs() <= *tol)
                                .map(|(k, _, _)| *k),
                        );
                        for (i, &m) in members.iter().enumerate() {
                            if i != slot {
                                let at = self.ridge.partition_point(|&x| x < m);
                                self.ridge.insert(at, m);
                            }
                        }
                        debug_assert!(self.ridge.windows(2).all(|p| p[0] < p[1]));
                        self.boundary.push(BoundaryFace {
                            basis: next as u32,
                            slot: slot as u8,
                            ridge: set_key(&self.ridge),
                        });
                    }
                    Some(e) => {
                        let (k, alpha, _) = self.others[e];
                        let mut m = members;
                        m[slot] = k;
                        m.sort_unstable();
                        *nb = match self.index.get(&m) {
                            Some(&id) => id,
                            None => {
                                let id = self.bases.len() as u32;
                                self.bases.push(Cell {
                                    basis: current,
                                    neighbour: [BOUNDARY; 6],
                                    facet: 0,
                                });
                                let out = &mut self.bases[id as usize].basis;
                                if !current.pivot_into(slot, k, &alpha, w, pivot_tol, out) {
                                    return Err(format!("basis {m:?} is singular"));
                                }
                                self.index.insert(m, id);
                                id
                            }
                        };
                    }
                }
            }
            self.bases[next].neighbour = neighbour;
            next += 1;
        }
        Ok(())
    }
}

/// The first six independent wrenches in decreasing index (`tol`: the relative length of
/// the part outside the span of those before that counts as independent): the simplex
/// that the placing triangulation (decreasing index) starts from, which it never removes.
fn greedy_basis(points: &[u32], w: &[Vec6], tol: f64) -> Option<[u32; 6]> {
    let mut q: Vec<Vec6> = Vec::with_capacity(6);
    let mut chosen = Vec::with_capacity(6);
    for &k in points.iter().rev() {
        let v = &w[k as usize];
        let mut r = *v;
        for _ in 0..2 {
            for qi in &q {
                let c = dot6(&r, qi);
                for (ri, x) in r.iter_mut().zip(qi) {
                    *ri -= c * x;
                }
            }
        }
        let n = norm6(&r);
        if n > tol * norm6(v) {
            q.push(r.map(|x| x / n));
            chosen.push(k);
            if chosen.len() == 6 {
                let mut m = [0u32; 6];
                m.copy_from_slice(&chosen);
                m.sort_unstable();
                return Some(m);
            }
        }
    }
    None
}

/// The coordinates `α = M_B^{-1} w` of an incident wrench in a basis (eq. 10 restricted
/// to the facet), and the tolerance under which one counts as zero: `zero_tol` times a
/// bound `max_i |row_i| |w|` on the size of the terms each sums (at least 1), so that the
/// test is relative to the magnitudes involved — a wrench 1e6 times longer than the
/// basis's members, from a contact with a larger force bound, has coordinates and
/// rounding 1e6 times larger. `row` is the largest row norm of `inverse`, `wn` is `|w|`.
#[inline]
fn coordinates(
    inverse: &crate::linalg::Mat6,
    row: f64,
    w: &Vec6,
    wn: f64,
    zero_tol: f64,
) -> (Vec6, f64) {
    (mat_vec6(inverse, w), zero_tol * (row * wn).max(1.0))
}

/// Into `others`, each point of the facet that is not a member of `b` with its
/// [`coordinates`] in `b` and their zero tolerance.
fn coordinates_of_others(
    others: &mut Vec<(u32, Vec6, f64)>,
    b: &Factored,
    points: &[u32],
    w: &[Vec6],
    norms: &[f64],
    zero_tol: f64,
) {
    others.clear();
    let rows = largest_row(&b.inverse);
    for &k in points {
        if !b.members.contains(&k) {
            let (a, tol) = coordinates(
                &b.inverse,
                rows,
                &w[k as usize],
                norms[k as usize],
                zero_tol,
            );
            others.push((k, a, tol));
        }
    }
}

/// The largest norm of a row of `m`.
fn largest_row(m: &crate::linalg::Mat6) -> f64 {
    m.iter().map(|r| dot6(r, r)).fold(0.0, f64::max).sqrt()
}

/// Lexicographic ratio test between two entering candidates `k` and `l` for leaving slot
/// `slot`: is `ρ_k <lex ρ_l`, where `ρ_k = (e_k − Σ_i α_ki e_{b_i}) / (−α_k,slot)` is the
/// perturbation part of the step length, compared in increasing wrench index?
fn lex_less(
    k: u32,
    ak: &Vec6,
    l: u32,
    al: &Vec6,
    members: &[u32; 6],
    slot: usize,
    zero_tol: f64,
) -> bool {
    // Entries: at b_i (i != slot) α_ki/α_k,slot; at k itself 1/(−α_k,slot) > 0; at b_slot
    // both equal 1. Walk the indices in increasing order until the two differ.
    let mut order: [(u32, u8); 7] = [(0, 0); 7];
    let mut len = 0;
    for (i, &m) in members.iter().enumerate() {
        if i != slot {
            order[len] = (m, i as u8);
            len += 1;
        }
    }
    order[len] = (k, 6);
    order[len + 1] = (l, 7);
    let order = &mut order[..len + 2];
    order.sort_unstable_by_key(|&(idx, _)| idx);
    let (kj, lj) = (ak[slot], al[slot]);
    for &(_, tag) in order.iter() {
        match tag {
            6 => return false,
            7 => return true,
            i => {
                let i = i as usize;
                let num = ak[i] * lj - al[i] * kj;
                let scale = (kj * lj).abs() + (ak[i] * lj).abs() + (al[i] * kj).abs();
                if num.abs() > zero_tol * scale {
                    return num < 0.0;
                }
            }
        }
    }
    false
}

/// Lexicographic feasibility of a basis for the incident wrenches outside it: for each,
/// the first nonzero term of its perturbed slack `ε^k − Σ_i α_ki ε^{b_i}` is positive.
fn lex_feasible(members: &[u32; 6], others: &[(u32, Vec6, f64)]) -> bool {
    others.iter().all(|(k, a, tol)| {
        let first = members
            .iter()
            .zip(a)
            .filter(|&(_, x)| x.abs() > *tol)
            .map(|(&m, &x)| (m, x))
            .min_by_key(|&(m, _)| m);
        match first {
            Some((m, x)) if m < *k => x < 0.0,
            _ => true,
        }
    })
}
