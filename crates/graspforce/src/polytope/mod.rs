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
//! This room knows wrenches, not contacts.

mod scan;
mod start;
mod triangulate;
mod whiten;
mod wrap;

use crate::csr::Csr;
use crate::linalg::{Mat6, Vec6};

pub use wrap::{build, build_with_progress};

/// Marks a basis face whose neighbour could not be matched (never expected; counted in
/// [`Polytope::unmatched_faces`]).
pub const NO_NEIGHBOUR: u32 = u32::MAX;

/// Numerical tolerances of the offline phase, all relative to the whitened wrench space
/// (see [`Polytope::whitening`]), where the wrenches have unit covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// A wrench is incident to a vertex `u` when `|1 − w·u| <=` this.
    pub incidence: f64,
    /// A coordinate `α` of a wrench in a basis counts as zero when `|α| <=` this.
    pub zero: f64,
    /// A basis matrix counts as singular when a pivot falls below this fraction of its
    /// column's size.
    pub pivot: f64,
    /// An edge direction `d` counts as blocked by `w_k` only when `w_k·d >` this times
    /// `|w_k||d|`; otherwise it is a direction of recession.
    pub ray: f64,
    /// The least distance from the origin to a facet of conv{w_k}, in whitened units
    /// (where the wrenches have unit covariance), for the grasp to count as force-closure;
    /// closer, the answers would be dominated by round-off.
    pub margin: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            incidence: 1e-9,
            zero: 1e-9,
            pivot: 1e-12,
            ray: 1e-10,
            margin: 1e-9,
        }
    }
}

/// Limits that keep an offline build within memory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest number of vertices (facets of conv{w_k}) to enumerate.
    pub max_vertices: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_vertices: 4_000_000,
        }
    }
}

/// A simplicial basis: six incident wrenches of one facet with a nonsingular matrix
/// `M_B = [w_b1 … w_b6]`, the cells of the lexicographic triangulation.
#[derive(Debug, Clone, PartialEq)]
pub struct Basis {
    /// Wrench indices, ascending.
    pub members: [u32; 6],
    /// `M_B^{-1}` in the user's wrench units: `λ_B = M_B^{-1} w` (the `W_1^+` of eq. 10 for
    /// a simplicial basis).
    pub inverse: Mat6,
    /// For each slot `j`, the basis across the face opposite `members[j]`: where the
    /// dual simplex step that drops `members[j]` lands. Its ratio test is done offline.
    pub neighbour: [u32; 6],
    /// The facet (vertex of the polar polytope) the basis belongs to.
    pub facet: u32,
}

/// How far a build has come: vertices processed (their ridges wrapped) of those found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Vertices whose neighbours have all been found.
    pub processed: usize,
    /// Vertices found so far.
    pub found: usize,
}

/// Why an offline build failed.
#[derive(Debug, Clone, PartialEq)]
pub enum BuildError {
    /// The wrenches do not span R⁶; `direction` is orthogonal to all of them.
    RankDeficient {
        /// A unit dual direction `g` with `g·w_k ≈ 0` for every `k`.
        direction: Vec6,
    },
    /// The polar polytope is unbounded: the origin is not strictly inside conv{w_k}.
    Unbounded {
        /// A dual direction `g` (user units) with `g·w_k <= 0` for every `k`.
        direction: Vec6,
        /// An external wrench that no nonnegative combination can balance, unit length.
        unresisted: Vec6,
    },
    /// The origin is inside conv{w_k} but closer to its boundary than
    /// [`Tolerances::margin`].
    NearBoundary {
        /// The distance found, in whitened units.
        margin: f64,
        /// The external wrench hardest to resist (unit length, user units).
        unresisted: Vec6,
    },
    /// More vertices than [`Limits::max_vertices`].
    TooManyVertices(usize),
    /// A numerical inconsistency.
    Numerical(String),
}

/// The polar polytope with everything the online methods need.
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
    /// The simplicial bases, grouped by facet.
    pub bases: Vec<Basis>,
    /// `(first, count)` of each vertex's bases, which are contiguous in
    /// [`Polytope::bases`].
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

    /// The indices of vertex `l`'s bases.
    pub fn bases_of(&self, l: usize) -> std::ops::Range<usize> {
        let [first, count] = self.facet_bases[l];
        first as usize..(first + count) as usize
    }
}
