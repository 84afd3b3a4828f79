//! The quality-only offline path: the facets of the wrench hull `W_c = conv{w_k}` (the
//! vertices `u_l` of the polar polytope, eq. 12) and nothing else.
//!
//! Force closure, the Ferrari–Canny epsilon ([`Quality`]), the hardest external wrench
//! and the least sigma for a given load (eq. 17, `p(w) = max_l w·u_l`) need only the
//! vertices. [`Facets::build`] runs the same screen, whitening and gift wrapping as
//! [`ForceTable::build`](crate::BuildTable::build), with the same tolerances, so it finds
//! the same vertices in the same order and refuses the same grasps; it skips what only the
//! online methods read: basis links, adjacency, force maps (eq. 11) and seeds.

use crate::build::BuildOptions;
use crate::error::Result;
use crate::grasp::Grasp;
use crate::linalg::{Vec6, dot6};
use crate::methods::MethodKind;
use crate::quality::Quality;
use crate::scale::{Finite, hand_wrench, too_large, unit_scaled};
use std::time::Duration;

/// The facets of a grasp's wrench hull, as the vertices `u_l` of its polar polytope.
#[derive(Debug, Clone, PartialEq)]
pub struct Facets {
    pub(crate) vertices: Vec<Vec6>,
    pub(crate) torque_scale: f64,
    pub(crate) offline: Duration,
}

impl Facets {
    /// The facets of `grasp`'s wrench hull, with default options.
    ///
    /// # Errors
    /// As [`ForceTable::build`](crate::BuildTable::build): [`Error::NotForceClosure`](crate::Error::NotForceClosure) when
    /// the origin is not strictly inside the hull, [`Error::Degenerate`](crate::Error::Degenerate) for what double
    /// precision cannot tell apart, and the memory budget's errors.
    pub fn build(grasp: &Grasp) -> Result<Facets> {
        Facets::build_with(grasp, &BuildOptions::default())
    }

    /// [`Facets::build`] with the offline phase's `options`.
    pub fn build_with(grasp: &Grasp, options: &BuildOptions) -> Result<Facets> {
        let (vertices, offline) = crate::build::facet_vertices(grasp, options)?;
        Ok(Facets {
            vertices,
            torque_scale: grasp.torque_scale(),
            offline,
        })
    }

    /// The vertices `u_l` in the user's units (`p(w) = max_l w·u_l`, eq. 17), in the order
    /// [`ForceTable::vertices`](crate::ForceTable::vertices) has them.
    pub fn vertices(&self) -> &[Vec6] {
        &self.vertices
    }

    /// The number of vertices `L` (facets of the wrench hull).
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// True when there are none (never for a successful build).
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// Time taken by the build.
    pub fn offline_time(&self) -> Duration {
        self.offline
    }

    /// The grasp's Ferrari–Canny quality.
    pub fn quality(&self) -> Quality {
        Quality::of_vertices(&self.vertices, self.torque_scale)
    }

    /// The least sigma (eq. 3) that balances `w_ext`: `p(−w_ext) = max_l −w_ext·u_l`
    /// (eq. 17).
    ///
    /// # Errors
    /// [`CoreError::NonFiniteWrench`](crate::CoreError::NonFiniteWrench) for a component that is not finite,
    /// [`CoreError::ResultNotFinite`](crate::CoreError::ResultNotFinite) when sigma exceeds `f64`.
    pub fn sigma(&self, w_ext: &Vec6) -> Result<f64> {
        let w = hand_wrench(w_ext)?;
        let p = |w: &Vec6| {
            self.vertices
                .iter()
                .map(|u| dot6(u, w))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let sigma = p(&w);
        if sigma.is_finite() {
            return Ok(sigma);
        }
        // The LP is homogeneous in w: solve at unit scale, scale back.
        let method = MethodKind::AllVertices;
        let (unit, factor) = unit_scaled(&w).ok_or_else(|| too_large(&w, method))?;
        let sigma = p(&unit) * factor;
        let mut finite = Finite::new();
        finite.add(sigma);
        finite.or_too_large(&w, method)?;
        Ok(sigma)
    }
}
