//! # graspforce-core: the online phase of graspforce, without the standard library
//!
//! What a controller links: the validated grasp and its primitive wrenches (paper
//! Section II, eq. 1–9), the [`ForceTable`] the offline phase makes (Section IV-C), its
//! bytes ([`table_file`]: decoded and verified before use), and the online methods that
//! answer an instant from it ([`Walk`], the exact walk; [`PaperWalk`], Section IV-B as
//! published; [`AllVertices`], eq. 17), with the [`Solution`], its [`Certificate`] of
//! optimality (LP duality for eq. 14) and [`check_forces`]. `#![no_std]` with `alloc`: it
//! builds for targets without an operating system (`thumbv7em-none-eabihf`).
//!
//! The offline build, grasp files, budgets, quality, batches and the LP baselines are the
//! std crate `graspforce`, which re-exports everything here at the same paths.
//!
//! ```
//! use graspforce_core::{ForceTable, Method, Solution, Walk};
//!
//! fn control_loop(table_bytes: &[u8], wrenches: &[[f64; 6]]) -> graspforce_core::Result<f64> {
//!     let table = ForceTable::from_bytes(table_bytes, "the table")?;
//!     let mut solver = Walk::new(&table);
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
//! ## Names
//!
//! One name for each thing, and the paper's symbol for it:
//!
//! | Name here | The paper | What it is |
//! |---|---|---|
//! | [`Grasp`], [`Contact`] | `m` contacts at `r_i`, normals `n_i` (Section II) | a validated grasp; its fields are read through accessors |
//! | [`GraspSpec`], [`ContactSpec`] | | a grasp as written, before [`Grasp::from_spec`] validates it |
//! | friction, `friction_sides` | `mu_i`, `n` (eq. 5) | the Coulomb coefficient, the sides of each linearized cone |
//! | `max_force` | `f_i^U` (eq. 3) | the normal force that counts as one unit of sigma |
//! | generator, [`Generator`] | `s_ij` (eq. 5) | an edge of a linearized friction cone (with a torsion, for a soft contact), and the force it contributes per unit `λ` |
//! | primitive wrench, [`PrimitiveWrenches`] | `w_k = G_i s_ij` (eq. 9) | the wrench of one generator; `K` of them |
//! | polar polytope, [`polytope::Polytope`] | `P* = {u : w_kᵀ u <= 1}` (eq. 14–16) | the dual LP's feasible set, fixed by the grasp |
//! | vertex | `u_l` (eq. 17) | a vertex of the polar polytope; `p(w) = max_l w·u_l` |
//! | neighbours, incident wrenches | `U_l`, `W_{l,1}` (Section IV-C) | the vertices adjacent to `u_l`, the wrenches tight at it |
//! | basis, [`polytope::Basis`] | | six wrenches tight at a vertex whose matrix is invertible: one simplex basis of eq. 14 |
//! | force map, [`ForceMap`] | `D_{i,l}` (eq. 11) | the matrix from `w` to contact `i`'s force at vertex `u_l` |
//! | [`ForceTable`] | the offline phase's output (Section IV-C) | all of the above for one grasp |
//! | sigma | `σ = Σ λ_k` (eq. 3, 7) | the objective: the forces' size in units of `f_i^U` |
//! | [`Walk`] | the online phase (Section IV-B), walking bases | the default method: exact and warm-started ([`Solver`] is its former name) |
//! | [`PaperWalk`] | Section IV-B as published | the walk over vertices, forces by eq. 11 |
//! | [`AllVertices`] | eq. 17 | the scan of every vertex, forces by eq. 11 |
//! | [`Solution`] | `f_i`, `λ` | one instant's answer |
//! | [`Certificate`] | LP duality of eq. 14 | the evidence of optimality; its `primal_residual` is the residual of `W λ = w` (eq. 8) |
//! | [`Solution::check`], [`RowCheck`] | eq. 4–6 | the forces' check; its `residual` is the equilibrium residual `Σ G_i f_i + w_ext` (eq. 4) |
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
#[allow(deprecated)]
pub use methods::Solver;
pub use methods::{AllVertices, Method, MethodKind, PaperWalk, Walk};
pub use solution::{ContactForce, Solution, Status};
#[allow(deprecated)]
pub use table::Edge;
pub use table::{ForceMap, ForceTable, Generator, Seed};
