//! The online methods (Section IV-B and Table I), one per file behind one trait: each maps
//! the external wrench at one instant to optimal contact forces, reading only a
//! [`ForceTable`].
//!
//! - [`walk`]: the exact, warm-started walk over simplicial bases (the default);
//! - [`paper_walk`]: Section IV-B with eq. 11, as published;
//! - [`all_vertices`]: `max_l w·u_l` over every vertex (eq. 17) and eq. 11;
//! - `simplex`: a linear program per instant (eq. 14 by the simplex method, the paper's
//!   method 1; the `simplex` feature).
//!
//! The first three are the core's ([`graspforce_core::methods`], re-exported here).

pub use graspforce_core::methods::*;

#[cfg(feature = "simplex")]
pub mod simplex;
#[cfg(feature = "simplex")]
pub use simplex::Simplex;

use crate::table::ForceTable;

/// A solver of each [`MethodKind`]: a trait because the kinds are the core's, which has
/// no LP solver; it is in [`crate::prelude`].
pub trait MethodSolver {
    /// A solver of this kind over `table`. Without the `simplex` feature,
    /// [`MethodKind::Simplex`] gives a method whose every answer is an
    /// [`CoreError::Solver`](crate::CoreError::Solver) naming the feature.
    fn solver<'t>(self, table: &'t ForceTable) -> Box<dyn Method + 't>;
}

impl MethodSolver for MethodKind {
    fn solver<'t>(self, table: &'t ForceTable) -> Box<dyn Method + 't> {
        match self {
            MethodKind::Walk => Box::new(Walk::new(table)),
            MethodKind::Paper => Box::new(PaperWalk::new(table)),
            MethodKind::AllVertices => Box::new(AllVertices::new(table)),
            #[cfg(feature = "simplex")]
            MethodKind::Simplex => Box::new(Simplex::new(table)),
            #[cfg(not(feature = "simplex"))]
            MethodKind::Simplex => Box::new(Unavailable),
        }
    }
}

/// The simplex method in a build without the `simplex` feature.
#[cfg(not(feature = "simplex"))]
struct Unavailable;

#[cfg(not(feature = "simplex"))]
impl Method for Unavailable {
    fn name(&self) -> &'static str {
        MethodKind::Simplex.name()
    }
    fn solve(&mut self, _: &crate::Vec6, _: &mut crate::Solution) -> graspforce_core::Result<()> {
        Err(graspforce_core::Error::Solver {
            method: MethodKind::Simplex.name(),
            message: "this build of graspforce has no simplex method (the `simplex` feature)"
                .to_owned(),
        })
    }
    fn reset(&mut self) {}
}
