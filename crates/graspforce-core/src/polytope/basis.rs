//! [`Basis`], a simplicial basis as the online walk reads it and the table file stores it.
//!
//! A basis `B` is six incident wrenches of one facet of conv{w_k} with a nonsingular
//! matrix `M_B = [w_b1 … w_b6]`: a cell of the facet's lexicographic triangulation, and,
//! for the wrench `w`, the coordinates `λ = M_B^{-1} w` of eq. 10 for a simplicial facet.

use crate::linalg::{Mat6, Vec6};
use serde::{Deserialize, Serialize};

/// Marks a basis face whose neighbour could not be matched (never expected; counted in
/// [`super::Polytope::unmatched_faces`]).
pub const NO_NEIGHBOUR: u32 = u32::MAX;

/// A simplicial basis as the online walk reads it and the table file stores it: the
/// columns of `M_B^{-1}` in the user's units (so that `λ = M_B^{-1} w = Σ_c w_c
/// columns[c]` is six vector updates) and where each dual simplex step leads. 384 bytes,
/// aligned to cache lines.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[repr(C, align(64))]
pub struct Basis {
    /// `M_B^{-1}` by columns, in the user's units.
    pub columns: Mat6,
    /// For each slot `j`, the basis across the face opposite `members[j]`: where the
    /// dual simplex step that drops `members[j]` lands (its ratio test was done
    /// offline), or [`NO_NEIGHBOUR`].
    pub neighbour: [u32; 6],
    /// The wrenches of the basis, ascending.
    pub members: [u32; 6],
    /// The vertex of the polar polytope (facet of conv{w_k}) the basis belongs to.
    pub facet: u32,
    /// The contact (0-based) of each member, nondecreasing: the walk's force pass reads it
    /// beside the members. The polytope knows wrenches, not contacts, so the table fills
    /// it when it is assembled; table files do not store it.
    #[serde(skip)]
    pub contacts: [u32; 6],
}

impl Basis {
    /// `λ = M_B^{-1} w`.
    #[inline(always)]
    pub fn coordinates(&self, w: &Vec6) -> Vec6 {
        let mut l = [0.0; 6];
        for (col, &wc) in self.columns.iter().zip(w) {
            for (li, &x) in l.iter_mut().zip(col) {
                *li += wc * x;
            }
        }
        l
    }

    /// Row `r` of `M_B^{-1}`: the coefficient of `members[r]` per unit of each wrench
    /// coordinate.
    pub fn inverse_row(&self, r: usize) -> Vec6 {
        self.columns.map(|col| col[r])
    }
}
