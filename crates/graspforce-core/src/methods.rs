//! The online methods (Section IV-B and Table I), one per file behind one trait: each maps
//! the external wrench at one instant to optimal contact forces, reading only a
//! [`ForceTable`](crate::ForceTable).
//!
//! - [`walk`]: the exact, warm-started walk over simplicial bases (the default);
//! - [`paper_walk`]: Section IV-B with eq. 11, as published;
//! - [`all_vertices`]: `max_l w·u_l` over every vertex (eq. 17) and eq. 11;
//! - the std crate's `simplex`: a linear program per instant (eq. 14 by the simplex
//!   method, the paper's method 1).
//!
//! The methods' files use nothing of this module but the trait and [`MethodKind`]; what
//! they share is in [`crate::scale`] (overflow scaling) and [`crate::solution`].

pub mod all_vertices;
pub mod paper_walk;
pub mod walk;

pub use all_vertices::AllVertices;
pub use paper_walk::PaperWalk;
#[allow(deprecated)]
pub use walk::Solver;
pub use walk::Walk;

use crate::error::Result;
use crate::linalg::Vec6;
use crate::solution::Solution;

pub use crate::kind::MethodKind;

/// An online method: maps the external wrench at one instant to optimal contact forces.
pub trait Method {
    /// The method's name, as [`MethodKind::name`] writes it.
    fn name(&self) -> &'static str;
    /// Solves for the external wrench `w_ext` (the hand produces `w = −w_ext`, eq. 4).
    ///
    /// Every method refuses a non-finite `w_ext`
    /// ([`Error::NonFiniteWrench`](crate::Error::NonFiniteWrench)) and an answer that is not
    /// finite in `f64` ([`Error::ResultNotFinite`](crate::Error::ResultNotFinite): the
    /// wrench is too large); after an error `out` holds no answer to use, and the next
    /// instant can be solved.
    fn solve(&mut self, w_ext: &Vec6, out: &mut Solution) -> Result<()>;
    /// Forgets what the previous instants taught (the warm start).
    fn reset(&mut self);
}
