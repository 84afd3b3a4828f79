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
//! The polytope's data, its checks and the scans over every wrench are the core's
//! [`graspforce_core::polytope`] (re-exported here); this module holds the search.
//!
//! This module knows wrenches, not contacts.

mod basis;
#[cfg(test)]
mod check_tests;
mod start;
mod triangulate;
mod whiten;
mod wrap;

use crate::linalg::Vec6;
use graspforce_core::polytope::scan;

pub use graspforce_core::polytope::{Basis, Inconsistency, NO_NEIGHBOUR, Polytope};
pub(crate) use wrap::{build_with_progress, vertices};

/// Numerical tolerances of the offline phase, in the whitened wrench space (see
/// [`Polytope::whitening`]), where the wrenches scaled to unit force bounds have unit
/// covariance, and relative to the magnitudes involved where those are large.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// A wrench is incident to a vertex `u` when `|1 − w·u| <=` this, or `1e-13 |w||u|`
    /// where that is larger (the rounding of `w·u` for a long wrench, such as one of a
    /// contact whose force bound is far above the others').
    pub incidence: f64,
    /// A coordinate `α` of a wrench in a basis counts as zero when `|α| <=` this times
    /// `max(1, |row| |w|)`, a bound on the terms it sums (`row` the basis inverse's
    /// largest row).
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
pub(crate) enum BuildError {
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
        /// The wrenches of the facet that close to the origin.
        incident: Vec<u32>,
    },
    /// More vertices than [`Limits::max_vertices`].
    TooManyVertices(usize),
    /// An allocation of this many bytes failed.
    OutOfMemory(usize),
    /// A numerical inconsistency.
    Numerical(String),
}
