//! The offline phase (paper Section IV-A; Section IV-C steps 1–3): the polar polytope
//! `W_c^* = {u : w_k·u <= 1}` (eq. 12) of a set of primitive wrenches.
//!
//! Its vertices `u_l` are the facets of `W_c = conv{w_k}`; two vertices are adjacent when
//! their facets share a ridge (the shared wrenches span a 5-dimensional space). We find
//! them by pivoting: from a vertex, the ratio test along each edge of `W_c^*` gives the
//! neighbour across that ridge — gift wrapping in the dual, with the ridges of degenerate
//! facets read off their lexicographic triangulation (module `triangulate`). The same
//! triangulation provides the simplicial *bases* that the exact online walk uses.
//!
//! This module holds the polytope's data and its checks; the search that finds it is the
//! std crate's `polytope`. It knows wrenches, not contacts.

mod basis;
mod check;
pub mod scan;

use crate::csr::Csr;
use crate::linalg::{Mat6, Vec6};
use alloc::vec::Vec;

pub use basis::{Basis, NO_NEIGHBOUR};
pub use check::Inconsistency;

/// The polar polytope with everything the online methods need.
///
/// Its fields are the raw parts the offline build fills in; nothing checks them until
/// [`Polytope::validate`] (which the table loader runs on every table it reads).
#[derive(Debug, Clone)]
pub struct Polytope {
    /// `Φ`: internal coordinates are `Φ w`.
    pub whitening: Mat6,
    /// The wrenches in internal coordinates.
    pub internal: Vec<Vec6>,
    /// The vertices `u_l` in the user's units, so that `p(w) = max_l w·u_l` (eq. 17).
    pub vertices: Vec<Vec6>,
    /// `W_{l,1}`: the wrenches incident to each vertex, ascending.
    pub incidence: Csr,
    /// `U_l`: the vertices adjacent to each vertex, ascending.
    pub adjacency: Csr,
    /// The simplicial bases, grouped by facet, in the online walk's layout.
    pub bases: Vec<Basis>,
    /// `(first, count)` of each vertex's bases, which are contiguous in `bases`.
    pub facet_bases: Vec<[u32; 2]>,
    /// Basis faces left without a neighbour (0 unless the tolerances were defeated).
    pub unmatched_faces: usize,
    /// Ridges seen from only one side (0 unless the tolerances were defeated).
    pub unmatched_ridges: usize,
}

impl Polytope {
    /// Number of vertices `L`.
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// True when there are no vertices (never for a successful build).
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// `Φ`, the whitening of wrench space the offline phase works in: internal
    /// coordinates are `Φ w`, where the primitive wrenches have unit covariance.
    pub fn whitening(&self) -> &Mat6 {
        &self.whitening
    }

    /// The vertices `u_l`, in the user's units (`p(w) = max_l w·u_l`, eq. 17).
    pub fn vertices(&self) -> &[Vec6] {
        &self.vertices
    }

    /// `W_{l,1}`: the wrenches incident to vertex `l` (tight at `u_l`), ascending.
    pub fn incident(&self, l: usize) -> &[u32] {
        self.incidence.row(l)
    }

    /// `U_l`: the vertices adjacent to vertex `l` (their facets share a ridge), ascending.
    pub fn neighbours(&self, l: usize) -> &[u32] {
        self.adjacency.row(l)
    }

    /// The simplicial bases, grouped by facet.
    pub fn bases(&self) -> &[Basis] {
        &self.bases
    }

    /// The indices of vertex `l`'s bases.
    pub fn bases_of(&self, l: usize) -> core::ops::Range<usize> {
        let [first, count] = self.facet_bases[l];
        first as usize..(first + count) as usize
    }

    /// Records the contact of each basis member, from the contact of each wrench.
    pub fn assign_contacts(&mut self, contact_of: &[u32]) {
        for b in &mut self.bases {
            b.contacts = b.members.map(|k| contact_of[k as usize]);
        }
    }

    /// Basis faces left without a neighbour: 0 unless the tolerances were defeated (the
    /// walk then answers through its exact fallback).
    pub fn unmatched_faces(&self) -> usize {
        self.unmatched_faces
    }

    /// Ridges seen from only one side: 0 unless the tolerances were defeated.
    pub fn unmatched_ridges(&self) -> usize {
        self.unmatched_ridges
    }
}
