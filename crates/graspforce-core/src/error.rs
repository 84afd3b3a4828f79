//! The core's error type: what can go wrong validating a grasp, reading a table's bytes,
//! and solving an instant. Every message says what is wrong, where, and what would be
//! valid; the std crate's `Error` converts from it with the same messages.

use alloc::string::String;

/// Everything that can go wrong in the core.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// One contact of a grasp has an invalid field.
    #[error("{origin}: contact {contact}: `{field}` {problem}")]
    Contact {
        /// The file name, or `<input>`.
        origin: String,
        /// 1-based contact number, in file order.
        contact: usize,
        /// The field name as written in the file.
        field: &'static str,
        /// What is wrong and what would be valid.
        problem: String,
    },

    /// A grasp-level field is invalid.
    #[error("{origin}: `{field}` {problem}")]
    Field {
        /// The file name, or `<input>`.
        origin: String,
        /// The field name as written in the file.
        field: &'static str,
        /// What is wrong and what would be valid.
        problem: String,
    },

    /// A table file is not one, is of another version, or is damaged: rebuild it.
    #[error("{origin}: the table file {problem}")]
    TableFile {
        /// The file name.
        origin: String,
        /// What is wrong.
        problem: String,
    },

    /// A method name that is not known.
    #[error("unknown method `{0}`: choose one of walk, paper, all-vertices, simplex")]
    UnknownMethod(String),

    /// A wrench given to a solver has a NaN or infinite component.
    #[error("the external wrench {0:?} has a non-finite component")]
    NonFiniteWrench([f64; 6]),

    /// A baseline solver failed on a wrench (for example the LP solver reported an error).
    #[error("{method}: {message}")]
    Solver {
        /// The method's name.
        method: &'static str,
        /// What it reported.
        message: String,
    },

    /// A numerical inconsistency that could not be resolved (a force map's normal
    /// equations not positive definite).
    #[error("offline phase: {0}")]
    Numerical(String),

    /// An online method's answer for one (finite) external wrench is not finite in `f64`:
    /// the wrench is too large for the grasp's force bounds (sigma or a force overflows).
    /// Nothing else is wrong; the next instant can be solved, and the solver's warm start is
    /// kept.
    #[error(
        "{method}: the external wrench {w_ext:?} is too large: sigma or a contact force is \
         not finite in f64"
    )]
    ResultNotFinite {
        /// The method's name.
        method: &'static str,
        /// The external wrench of the instant.
        w_ext: [f64; 6],
    },

    /// A method's answer failed its own check (equilibrium, friction cones or optimality,
    /// to working precision), so it is not reported as optimal.
    #[error("{method}: the answer for the external wrench {w_ext:?} failed its check: {problem}")]
    Inaccurate {
        /// The method's name.
        method: &'static str,
        /// The external wrench of the instant.
        w_ext: [f64; 6],
        /// Which check failed, and by how much.
        problem: String,
    },

    /// An allocation failed: `bytes` were refused (`budget` is the memory budget of the
    /// build that asked, 0 when the core does not know it).
    #[error("could not allocate {bytes} bytes")]
    OutOfMemory {
        /// The bytes of the allocation that failed.
        bytes: usize,
        /// The memory budget, in bytes (0 when unknown).
        budget: usize,
    },
}

/// Shorthand for results of the core.
pub type Result<T, E = Error> = core::result::Result<T, E>;
