//! Many grasps at once: force closure, the Ferrari–Canny epsilon, the vertex count and,
//! for a given external wrench, the least sigma (eq. 3), for each grasp of a slice, on
//! every core.
//!
//! A grasp planner scores thousands of candidates before it commits to one. Each grasp is
//! independent of the others, so [`evaluate`] runs the offline phase of each on rayon's
//! pool (every core, or the pool the caller installs) and returns the answers in input
//! order. A grasp that is not force-closure is an answer, not an error: its
//! [`Evaluation::force_closure`] is false. Anything else that stops a grasp (a
//! degenerate contact the offline phase refuses, the memory budget) is that grasp's
//! error, and the others go on.

use crate::build::BuildOptions;
use crate::error::{Error, Result};
use crate::facets::Facets;
use crate::grasp::Grasp;
use crate::linalg::Vec6;
use crate::quality::Quality;
use rayon::prelude::*;

/// What one grasp of a batch is worth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// The origin is strictly inside the hull of the primitive wrenches (Section III-B):
    /// every external wrench can be balanced.
    pub force_closure: bool,
    /// The Ferrari–Canny quality ([`Quality`]), when force-closure.
    pub quality: Option<Quality>,
    /// Vertices of the polar polytope (eq. 12), facets of the wrench hull, when
    /// force-closure.
    pub vertices: Option<usize>,
    /// The least sigma (eq. 3) that balances the external wrench given, when one was
    /// given and the grasp is force-closure.
    pub sigma: Option<f64>,
    /// When not force-closure: an external wrench `[fx, fy, fz, tx, ty, tz]` (unit
    /// length) no admissible contact forces balance, when one was found.
    pub unresisted: Option<Vec6>,
}

impl Evaluation {
    /// The external wrench a grasp is weakest against: for a force-closure grasp the
    /// hardest to resist ([`Quality::hardest_external_wrench`], unit in epsilon's norm),
    /// otherwise one it cannot resist at all ([`Evaluation::unresisted`], unit length),
    /// when one was found.
    pub fn weakest_wrench(&self) -> Option<Vec6> {
        match self.quality {
            Some(q) => Some(q.hardest_external_wrench),
            None => self.unresisted,
        }
    }

    /// The Ferrari–Canny epsilon: the radius of the largest ball about the origin inside
    /// the wrench hull, so 0 for a grasp that is not force-closure.
    pub fn epsilon(&self) -> f64 {
        self.quality.map_or(0.0, |q| q.epsilon)
    }

    /// Evaluates one grasp with the offline phase's `options`; `wrench` is an external
    /// wrench `[fx, fy, fz, tx, ty, tz]` whose least sigma is wanted.
    ///
    /// # Errors
    /// Every error of [`Facets::build_with`] but [`Error::NotForceClosure`] (which
    /// gives `force_closure == false`), and those of [`Facets::sigma`] for `wrench`.
    pub fn of(grasp: &Grasp, wrench: Option<&Vec6>, options: &BuildOptions) -> Result<Evaluation> {
        let facets = match Facets::build_with(grasp, options) {
            Ok(facets) => facets,
            Err(Error::NotForceClosure { unresisted, .. }) => {
                return Ok(Evaluation {
                    force_closure: false,
                    quality: None,
                    vertices: None,
                    sigma: None,
                    unresisted,
                });
            }
            Err(e) => return Err(e),
        };
        Ok(Evaluation {
            force_closure: true,
            quality: Some(facets.quality()),
            vertices: Some(facets.len()),
            sigma: wrench.map(|w| facets.sigma(w)).transpose()?,
            unresisted: None,
        })
    }
}

/// Evaluates every grasp with the default options, on rayon's pool: one answer per grasp,
/// in input order. The default memory budget of each build is shared among the pool's
/// threads ([`crate::budget::default_max_bytes`]). See [`evaluate_with`].
pub fn evaluate(grasps: &[Grasp], wrench: Option<&Vec6>) -> Vec<Result<Evaluation>> {
    let options = BuildOptions {
        max_bytes: crate::budget::default_max_bytes(rayon::current_num_threads()),
        ..BuildOptions::default()
    };
    evaluate_with(grasps, wrench, &options)
}

/// Evaluates every grasp ([`Evaluation::of`]) on rayon's pool: on every core, or on the
/// pool of the caller's `ThreadPool::install`. The answers are in input order; a failed
/// grasp is its own error and does not stop the others. The memory budget of `options`
/// holds for each build, and as many run at once as the pool has threads.
pub fn evaluate_with(
    grasps: &[Grasp],
    wrench: Option<&Vec6>,
    options: &BuildOptions,
) -> Vec<Result<Evaluation>> {
    grasps
        .par_iter()
        .map(|g| Evaluation::of(g, wrench, options))
        .collect()
}
