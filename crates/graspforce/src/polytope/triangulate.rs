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

use crate::linalg::{Mat6, Vec6, dot6, from_columns, invert6, norm6};
use rustc_hash::FxHashMap;

/// Marks a face of a basis that lies on the facet's boundary (a ridge of conv{w_k}).
pub(super) const BOUNDARY: u32 = u32::MAX;

/// One simplex of a facet's triangulation.
pub(super) struct LocalBasis {
    /// Wrench indices, ascending.
    pub members: [u32; 6],
    /// `M_B^{-1}` in internal coordinates: row `j` gives the `j`-th coordinate.
    pub inverse: Mat6,
    /// For each slot `j`, the local basis across the face opposite `members[j]`, or
    /// [`BOUNDARY`].
    pub neighbour: [u32; 6],
}

/// A face of the triangulation on the facet's boundary.
pub(super) struct BoundaryFace {
    /// Local basis index.
    pub basis: u32,
    /// Slot of the member not on the face.
    pub slot: u8,
    /// All incident wrenches of the facet on the same ridge, ascending.
    pub ridge: Vec<u32>,
}

/// The split of one facet.
pub(super) struct FacetTriangulation {
    pub bases: Vec<LocalBasis>,
    pub boundary: Vec<BoundaryFace>,
}

/// Splits the facet whose incident wrenches (ascending indices) are `points`.
///
/// `zero_tol` decides when a coordinate `α` is zero; `pivot_tol` when a basis matrix is
/// singular.
pub(super) fn triangulate(
    points: &[u32],
    w: &[Vec6],
    zero_tol: f64,
    pivot_tol: f64,
) -> Result<FacetTriangulation, String> {
    let start = greedy_basis(points, w, zero_tol)
        .ok_or_else(|| format!("facet {points:?} does not span wrench space"))?;
    if points.len() == 6 {
        return simplex(start, w, pivot_tol);
    }
    let mut bases: Vec<LocalBasis> = Vec::new();
    let mut index: FxHashMap<[u32; 6], u32> = FxHashMap::default();
    let mut boundary = Vec::new();
    let mut others: Vec<(u32, Vec6)> = Vec::with_capacity(points.len());
    index.insert(start, 0);
    bases.push(LocalBasis {
        members: start,
        inverse: [[0.0; 6]; 6],
        neighbour: [BOUNDARY; 6],
    });
    let mut next = 0;
    while next < bases.len() {
        let members = bases[next].members;
        let inverse = basis_inverse(&members, w, pivot_tol)
            .ok_or_else(|| format!("basis {members:?} became singular"))?;
        others.clear();
        for &k in points {
            if !members.contains(&k) {
                let a = crate::linalg::mat_vec6(&inverse, &w[k as usize]);
                others.push((k, a));
            }
        }
        debug_assert!(
            lex_feasible(&members, &others, zero_tol),
            "basis {members:?} is not lexicographically feasible"
        );
        let mut neighbour = [BOUNDARY; 6];
        for (slot, nb) in neighbour.iter_mut().enumerate() {
            let mut entering: Option<(u32, &Vec6)> = None;
            for (k, a) in &others {
                if a[slot] < -zero_tol {
                    entering = match entering {
                        Some((l, b)) if !lex_less(*k, a, l, b, &members, slot, zero_tol) => {
                            Some((l, b))
                        }
                        _ => Some((*k, a)),
                    };
                }
            }
            match entering {
                None => {
                    let mut ridge: Vec<u32> = members
                        .iter()
                        .enumerate()
                        .filter(|&(i, _)| i != slot)
                        .map(|(_, &m)| m)
                        .chain(
                            others
                                .iter()
                                .filter(|(_, a)| a[slot].abs() <= zero_tol)
                                .map(|(k, _)| *k),
                        )
                        .collect();
                    ridge.sort_unstable();
                    boundary.push(BoundaryFace {
                        basis: next as u32,
                        slot: slot as u8,
                        ridge,
                    });
                }
                Some((k, _)) => {
                    let mut m = members;
                    m[slot] = k;
                    m.sort_unstable();
                    let id = *index.entry(m).or_insert_with(|| {
                        bases.push(LocalBasis {
                            members: m,
                            inverse: [[0.0; 6]; 6],
                            neighbour: [BOUNDARY; 6],
                        });
                        (bases.len() - 1) as u32
                    });
                    *nb = id;
                }
            }
        }
        bases[next].inverse = inverse;
        bases[next].neighbour = neighbour;
        next += 1;
    }
    Ok(FacetTriangulation { bases, boundary })
}

/// A simplicial facet: one basis, six boundary faces.
fn simplex(members: [u32; 6], w: &[Vec6], pivot_tol: f64) -> Result<FacetTriangulation, String> {
    let inverse = basis_inverse(&members, w, pivot_tol)
        .ok_or_else(|| format!("simplicial facet {members:?} is singular"))?;
    let boundary = (0..6)
        .map(|slot| BoundaryFace {
            basis: 0,
            slot: slot as u8,
            ridge: members
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != slot)
                .map(|(_, &m)| m)
                .collect(),
        })
        .collect();
    Ok(FacetTriangulation {
        bases: vec![LocalBasis {
            members,
            inverse,
            neighbour: [BOUNDARY; 6],
        }],
        boundary,
    })
}

/// `M_B^{-1}` for the wrenches `members`, as columns.
pub(super) fn basis_inverse(members: &[u32; 6], w: &[Vec6], pivot_tol: f64) -> Option<Mat6> {
    let cols = members.map(|k| w[k as usize]);
    invert6(&from_columns(&cols), pivot_tol)
}

/// The first six independent wrenches in decreasing index (`tol`: the relative length of
/// the part outside the span of those before that counts as independent): the simplex that the placing
/// triangulation (decreasing index) starts from, which it never removes.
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
fn lex_feasible(members: &[u32; 6], others: &[(u32, Vec6)], zero_tol: f64) -> bool {
    others.iter().all(|(k, a)| {
        let first = members
            .iter()
            .zip(a)
            .filter(|&(_, x)| x.abs() > zero_tol)
            .map(|(&m, &x)| (m, x))
            .min_by_key(|&(m, _)| m);
        match first {
            Some((m, x)) if m < *k => x < 0.0,
            _ => true,
        }
    })
}
