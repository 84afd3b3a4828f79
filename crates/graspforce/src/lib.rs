//! # graspforce: optimal contact forces for multifingered grasps, at control rate
//!
//! A hand holding an object must, at every control tick, choose contact forces that
//! balance the external wrench, stay inside every friction cone, and are as small as
//! possible: the least `sigma = Σ_i f_in / f_i^U` (paper eq. 3). With each friction cone
//! replaced by an `n`-sided pyramid, this is a linear program whose feasible region, the
//! polar polytope `{u : w_k·u <= 1}` of the primitive wrenches `w_k` (eq. 12), is fixed by
//! the grasp. graspforce follows the two-phase method of *A Fast Procedure for Optimizing
//! Dynamic Force Distribution in Multifingered Grasping*:
//!
//! - **Offline**, once per grasp ([`BuildTable::build`]): every vertex of the polar
//!   polytope, its neighbours, and a split of each facet into simplicial bases;
//! - **Online**, every tick ([`Walk::solve`]): from the previous answer, step to a better
//!   basis until none is better (each step one table look-up), and read off the forces.
//!
//! The online step allocates nothing and answers exactly: every contact force inside its
//! linearized cone, the wrench balanced, sigma equal to the LP optimum, with a
//! [`Certificate`] a caller can check.
//!
//! ## In a control loop
//!
//! ```
//! use graspforce::prelude::*;
//! use graspforce::{ForceTable, Grasp, Solution, Walk};
//!
//! // A square prism held by four fingers; lengths in mm, forces in N.
//! let grasp = Grasp::from_toml_str(
//!     r#"
//!     friction_sides = 8
//!     [[contacts]]
//!     position = [30.0, 0.0, 0.0]
//!     normal = [-1.0, 0.0, 0.0]
//!     friction = 0.5
//!     max_force = 10.0
//!     [[contacts]]
//!     position = [-30.0, 0.0, 0.0]
//!     normal = [1.0, 0.0, 0.0]
//!     friction = 0.5
//!     max_force = 10.0
//!     [[contacts]]
//!     position = [0.0, 30.0, 0.0]
//!     normal = [0.0, -1.0, 0.0]
//!     friction = 0.5
//!     max_force = 10.0
//!     [[contacts]]
//!     position = [0.0, -30.0, 0.0]
//!     normal = [0.0, 1.0, 0.0]
//!     friction = 0.5
//!     max_force = 10.0
//!     "#,
//!     "prism",
//! )?;
//!
//! // Offline, once: the table (milliseconds for grasps like this one).
//! let table = ForceTable::build(&grasp)?;
//!
//! // Before the loop: a solver (it keeps the warm start) and an answer buffer.
//! let mut solver = Walk::new(&table);
//! let mut answer = Solution::new(&table);
//!
//! for tick in 0..1000 {
//!     let t = tick as f64 * 0.001;
//!     // The external wrench on the object at this tick: gravity on 0.3 kg, and a
//!     // slowly turning moment. Order: [fx, fy, fz, tx, ty, tz].
//!     let w_ext = [0.0, 0.0, -2.94, 10.0 * t.sin(), 10.0 * t.cos(), 0.0];
//!     // Online: no allocation, a few tens of nanoseconds when the wrench moves slowly.
//!     solver.solve(&w_ext, &mut answer)?;
//!     for (i, f) in answer.forces.iter().enumerate() {
//!         // Command contact i with f.object ([fx, fy, fz]) or f.local ([f_n, f_o, f_t]).
//!         assert!(f.local[0] >= -1e-9, "contact {i} pushes");
//!     }
//! }
//!
//! // Each answer carries the evidence that it is optimal.
//! let w_ext = [0.0, 0.0, -2.94, 0.0, 0.0, 0.0];
//! solver.solve(&w_ext, &mut answer)?;
//! let certificate = graspforce::Certificate::of(&table, &w_ext, &answer).unwrap();
//! assert!(certificate.holds(1e-9));
//! # Ok::<(), graspforce::Error>(())
//! ```
//!
//! A table can be saved with [`TableFileIo::save`] and loaded with [`TableFileIo::load`],
//! so a controller need not run the offline phase at start-up. A non-finite wrench (a
//! glitched sensor sample) is an error value, and the solver keeps its warm start; so is
//! a wrench whose answer is too large for `f64` ([`CoreError::ResultNotFinite`]).
//!
//! ## Contact models
//!
//! Each contact is a point contact with friction (the paper's model, the default), a
//! frictionless one, or a soft finger that also resists torsion about its normal under an
//! elliptic limit surface ([`ContactModel`]); each has its own cone sides if it likes, and
//! the generators sit on the exact cones or around them ([`ConeApproximation`]). A soft
//! contact's torsion is [`ContactForce::torsion`]. The generators, their counts and the
//! circumscribed scaling are in [`model`].
//!
//! ## Two crates
//!
//! The online phase is the `no_std` crate [`graspforce_core`]: the validated grasp and
//! its primitive wrenches, the [`ForceTable`] and its bytes, the online methods,
//! [`Solution`], [`Certificate`] and [`check_forces`]. This crate re-exports all of it at
//! the same paths and adds what needs an operating system: grasp files ([`GraspFile`]),
//! the offline build ([`BuildTable`]), table files ([`TableFileIo`]), the budget, facets
//! and quality, and behind features (all on by default) the LP baseline (`simplex`,
//! microlp), the exact cones (`exact`, clarabel) and batches (`batch`, rayon). The traits
//! that put the offline phase and the files on the core's types are in [`prelude`].
//!
//! ## Layout
//!
//! One way through, each module using only those before it (the chain that
//! `tests/layering.rs` lists and checks; a submodule may also use its parent's items):
//! `error` ([`Error`], wrapping the core's [`CoreError`]) → `alloc` (allocations that may
//! fail) → `grasp` (the core's [`Grasp`], and its file reader [`GraspFile`]) → [`polytope`]
//! (the offline search by dual pivoting; knows wrenches, not contacts) → [`budget`] (how
//! large a table will be) → `build` ([`BuildTable`]: the screen, then polytope, force maps
//! `D_{i,l}` of eq. 11 and seeds) → `quality` ([`Quality`], the Ferrari–Canny epsilon) →
//! [`methods`] ([`MethodSolver`], and the LP baseline `Simplex`) → `facets` ([`Facets`],
//! the quality-only path) → [`table_file`] ([`TableFileIo`]: saved atomically, loaded
//! within a budget) → [`trajectory`] (the paper's wrench stream, CSV streams) → `exact`
//! (the reference with the exact circular cones, a second-order cone program by Clarabel:
//! the bound the linearization approaches) → `batch` (many grasps at once on every core:
//! force closure, epsilon, vertices, sigma).
//!
//! ## Features
//!
//! `simplex` (`Simplex`, by microlp), `exact` (the `exact` module, by clarabel) and
//! `batch` (the `batch` module, on rayon), all on by default. Without `simplex`,
//! `MethodKind::Simplex.solver()` answers [`CoreError::Solver`] naming the feature.

#![deny(missing_docs)]

// The core's modules, at the paths this crate's modules use.
pub(crate) use graspforce_core::{csr, force_map, linalg, scale, table};

// Each module uses only those before it in the chain that tests/layering.rs lists (the
// Layout section above).
mod alloc;
#[cfg(feature = "batch")]
pub mod batch;
pub mod budget;
mod build;
mod error;
#[cfg(feature = "exact")]
pub mod exact;
mod facets;
mod grasp;
pub mod methods;
pub mod polytope;
mod quality;
pub mod table_file;
pub mod trajectory;

/// The traits that give the core's types their offline phase and their files:
/// `use graspforce::prelude::*;` and `ForceTable::build`, `Grasp::from_toml_str`,
/// `ForceTable::load` and `MethodKind::solver` read as inherent functions.
pub mod prelude {
    pub use crate::build::BuildTable;
    pub use crate::grasp::GraspFile;
    pub use crate::methods::MethodSolver;
    pub use crate::table_file::TableFileIo;
}

#[cfg(feature = "batch")]
pub use batch::Evaluation;
pub use build::{BuildOptions, BuildTable};
pub use error::{Error, GraspChange, Remedy, Result};
#[cfg(feature = "exact")]
pub use exact::{ExactSolution, ExactSolver};
pub use facets::Facets;
pub use grasp::{GraspFile, MAX_GRASP_BYTES};
/// The core's error, which the online methods and the grasp validation return (it
/// converts into [`Error::Core`] with `?`, with the same message).
pub use graspforce_core::Error as CoreError;
pub use graspforce_core::UnknownMethod;
pub use graspforce_core::{
    AllVertices, CONE_TOLERANCE, Certificate, ConeApproximation, Contact, ContactForce,
    ContactModel, ContactSpec, EQUILIBRIUM_TOLERANCE, ForceFault, ForceMap, ForceTable, Generator,
    Grasp, GraspSpec, LARGEST_WRENCH, Mat6, Method, MethodKind, PaperWalk, PrimitiveWrenches,
    RowCheck, SMALLEST_SCALE, Seed, Solution, Status, Vec6, Walk, check_forces, default_tangent,
    model,
};
#[allow(deprecated)]
pub use graspforce_core::{Edge, Solver};
pub use methods::MethodSolver;
#[cfg(feature = "simplex")]
pub use methods::Simplex;
pub use quality::Quality;
pub use table_file::TableFileIo;
pub use trajectory::WrenchSample;
