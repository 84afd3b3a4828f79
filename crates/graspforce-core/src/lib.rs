//! # graspforce-core: the online phase of graspforce, without the standard library
//!
//! What a controller links: the validated grasp and its primitive wrenches (paper
//! Section II, eq. 1–9), the [`ForceTable`] the offline phase makes (Section IV-C), its
//! bytes ([`table_file`]: decoded and verified before use), and the online methods that
//! answer an instant from it ([`Solver`], the exact walk; [`PaperWalk`], Section IV-B as
//! published; [`AllVertices`], eq. 17), with the [`Solution`], its [`Certificate`] of
//! optimality (LP duality for eq. 14) and [`check_forces`]. `#![no_std]` with `alloc`: it
//! builds for targets without an operating system (`thumbv7em-none-eabihf`).
//!
//! The offline build, grasp files, budgets, quality, batches and the LP baselines are the
//! std crate `graspforce`, which re-exports everything here at the same paths.
//!
//! ```
//! use graspforce_core::{ForceTable, Method, Solution, Solver};
//!
//! fn control_loop(table_bytes: &[u8], wrenches: &[[f64; 6]]) -> graspforce_core::Result<f64> {
//!     let table = ForceTable::from_bytes(table_bytes, "the table")?;
//!     let mut solver = Solver::new(&table);
//!     let mut answer = Solution::new(&table);
//!     let mut sigma = 0.0;
//!     for w_ext in wrenches {
//!         solver.solve(w_ext, &mut answer)?;
//!         sigma = answer.sigma;
//!     }
//!     Ok(sigma)
//! }
//! # let _ = control_loop;
//! ```
//!
//! ## Layout
//!
//! One way through, each module using only those before it (the chain that the std
//! crate's `tests/layering.rs` lists and checks): [`math`] (libm's `f64` functions) →
//! [`linalg`] (6-vectors, 6×6 matrices) → [`text`] (numbers and contact lists in
//! messages) → [`error`] → [`fallible`] (allocations that may fail) → [`cone`] → [`csr`] →
//! [`grasp`] (contacts, contact models, tangent frames, primitive wrenches) → [`polytope`]
//! (the polar polytope's data and checks) → [`vertex_blocks`] (eq. 17's scan) → [`table`]
//! → [`force_map`] (eq. 11) → [`table_file`] (bytes, decoding, verification) →
//! [`solution`] → [`kind`] (the methods' names) → [`scale`] (overflow scaling for every
//! method) → [`mapped`] (forces by eq. 11) → [`methods`] → [`certificate`] →
//! [`force_check`].
//!
//! ## Features and targets
//!
//! With the `std` feature (the std crate turns it on) the offline scans detect AVX2 at
//! run time; the results are the same bit for bit. Without it the crate needs only
//! `alloc`, and its dependencies (serde, postcard, crc32fast, thiserror, nalgebra, libm)
//! are used without their default features, so it builds for a microcontroller:
//! `cargo build -p graspforce-core --target thumbv7em-none-eabihf`.

#![no_std]
#![deny(missing_docs)]

extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

pub mod certificate;
pub mod cone;
pub mod csr;
pub mod error;
pub mod fallible;
pub mod force_check;
pub mod force_map;
pub mod grasp;
pub mod kind;
pub mod linalg;
pub mod mapped;
pub mod math;
pub mod methods;
pub mod polytope;
pub mod scale;
pub mod solution;
pub mod table;
pub mod table_file;
pub mod text;
pub mod vertex_blocks;

pub use certificate::Certificate;
pub use error::{Error, GraspChange, Remedy, Result};
pub use force_check::{CONE_TOLERANCE, EQUILIBRIUM_TOLERANCE, ForceFault, RowCheck, check_forces};
pub use grasp::model;
pub use grasp::{
    ConeApproximation, Contact, ContactModel, ContactSpec, Grasp, GraspSpec, LARGEST_WRENCH,
    MAX_WRENCHES, PrimitiveWrenches, SMALLEST_SCALE, default_tangent,
};
pub use kind::UnknownMethod;
pub use linalg::{Mat6, Vec6};
pub use methods::{AllVertices, Method, MethodKind, PaperWalk, Solver};
pub use solution::{ContactForce, Solution, Status};
#[allow(deprecated)]
pub use table::Edge;
pub use table::{ForceMap, ForceTable, Generator, Seed};
