//! [`Factored`], the offline phase's working form of a simplicial basis (members and an
//! inverse kept up to date by pivoting), and its stored form, the core's [`Basis`], the
//! product the online walk and the table file read.
//!
//! A basis `B` is six incident wrenches of one facet of conv{w_k} with a nonsingular
//! matrix `M_B = [w_b1 … w_b6]`: a cell of the facet's lexicographic triangulation, and,
//! for the wrench `w`, the coordinates `λ = M_B^{-1} w` of eq. 10 for a simplicial facet.

use crate::linalg::{Mat6, Vec6, from_columns, invert6, pivot_inverse};
use graspforce_core::polytope::Basis;

/// Product-form updates of an inverse before it is recomputed from its matrix.
const MAX_AGE: u8 = 8;

/// The error growth ([`Wear::growth`]) past which an inverse is recomputed from its matrix
/// instead of updated: below it, every inverse (and so every vertex, slack and the online
/// `λ = M_B^{-1} w`) is within a decimal digit of a fresh one. Allowing more lets
/// rounding on ill-conditioned bases (grasps near the edge of force closure) reach the
/// incidence tolerance, and the polytope lose its consistency.
const MAX_GROWTH: f32 = 10.0;

/// How far an inverse has drifted from its matrix through product-form updates.
#[derive(Clone, Copy)]
pub(super) struct Wear {
    /// Pivots since the inverse was last computed from the matrix.
    pub age: u8,
    /// A bound on how much those pivots amplified rounding errors: the product of
    /// `max_i |α_i| / |α_slot|` over them (1 for a fresh inverse).
    pub growth: f32,
}

impl Wear {
    pub(super) const FRESH: Wear = Wear {
        age: 0,
        growth: 1.0,
    };
}

/// A basis with its inverse `M_B^{-1}` (row `j` gives the `j`-th coordinate).
#[derive(Clone, Copy)]
pub(super) struct Factored {
    /// Wrench indices, ascending.
    pub members: [u32; 6],
    /// `M_B^{-1}` in internal coordinates.
    pub inverse: Mat6,
    /// The updates behind `inverse`.
    pub wear: Wear,
}

impl Factored {
    /// The basis's inverse computed directly.
    pub(super) fn direct(members: [u32; 6], w: &[Vec6], pivot_tol: f64) -> Option<Factored> {
        let cols = members.map(|k| w[k as usize]);
        Some(Factored {
            members,
            inverse: invert6(&from_columns(&cols), pivot_tol)?,
            wear: Wear::FRESH,
        })
    }

    /// Writes into `out` the basis with `members[slot]` replaced by `k`, whose
    /// coordinates are `alpha`: a product-form update, or a fresh inverse when the update
    /// has aged or its error growth would pass [`MAX_GROWTH`]. False when the new basis is
    /// singular.
    pub(super) fn pivot_into(
        &self,
        slot: usize,
        k: u32,
        alpha: &Vec6,
        w: &[Vec6],
        pivot_tol: f64,
        out: &mut Factored,
    ) -> bool {
        out.members = self.members;
        out.members[slot] = k;
        let largest = alpha.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let growth = self.wear.growth * (largest / alpha[slot].abs()) as f32;
        if self.wear.age < MAX_AGE && growth <= MAX_GROWTH {
            out.inverse = pivot_inverse(&self.inverse, alpha, slot);
            out.wear = Wear {
                age: self.wear.age + 1,
                growth,
            };
        } else {
            let cols = out.members.map(|m| w[m as usize]);
            match invert6(&from_columns(&cols), pivot_tol) {
                Some(inv) => out.inverse = inv,
                None => return false,
            }
            out.wear = Wear::FRESH;
        }
        out.sort(slot);
        true
    }

    /// Restores ascending order after `members[slot]` changed, moving its row of the
    /// inverse with it (the other members are still in order).
    fn sort(&mut self, slot: usize) {
        let k = self.members[slot];
        let mut to = slot;
        while to > 0 && self.members[to - 1] > k {
            to -= 1;
        }
        while to < 5 && self.members[to + 1] < k {
            to += 1;
        }
        if to < slot {
            self.members[to..=slot].rotate_right(1);
            self.inverse[to..=slot].rotate_right(1);
        } else if to > slot {
            self.members[slot..=to].rotate_left(1);
            self.inverse[slot..=to].rotate_left(1);
        }
    }

    /// The vertex `u = M_B^{-T} 1`: the sum of the rows of `M_B^{-1}`.
    pub(super) fn vertex(&self) -> Vec6 {
        let mut u = [0.0; 6];
        for row in &self.inverse {
            for (ui, x) in u.iter_mut().zip(row) {
                *ui += x;
            }
        }
        u
    }
}

/// A factored basis placed in the offline phase's triangulation: its links across each
/// face (local to one facet while the facet is split, global once stored) and its facet.
#[derive(Clone, Copy)]
pub(super) struct Cell {
    pub basis: Factored,
    /// For each slot `j`, the cell across the face opposite `members[j]`, or a marker
    /// for none yet ([`super::triangulate::BOUNDARY`] locally, [`NO_NEIGHBOUR`] globally).
    pub neighbour: [u32; 6],
    /// The facet (vertex of the polar polytope) the cell belongs to.
    pub facet: u32,
}

/// The stored form of `cell`, whose inverse is in whitened coordinates `Φ w`: the
/// inverse in user units is `M_B^{-1} Φ`, stored by columns.
pub(super) fn basis_of_cell(cell: &Cell, phi: &Mat6) -> Basis {
    let inverse = crate::linalg::mat_mul6(&cell.basis.inverse, phi);
    let mut columns = [[0.0; 6]; 6];
    for (r, row) in inverse.iter().enumerate() {
        for (c, &x) in row.iter().enumerate() {
            columns[c][r] = x;
        }
    }
    Basis {
        columns,
        neighbour: cell.neighbour,
        members: cell.basis.members,
        facet: cell.facet,
        contacts: [0; 6],
    }
}
