//! The core's error type: what can go wrong validating a grasp, reading a table's bytes,
//! and solving an instant. Every message says what is wrong, where, and what would be
//! valid; the std crate's `Error` holds it as `Error::Core`, with the same messages.

use alloc::string::String;
use alloc::vec::Vec;

/// What a user can change so that a refused request goes through, in the library's words:
/// each front end phrases it with its own flag or argument names (the command line's
/// `--max-memory`, Python's `max_memory=`), and none rewords an error by its variant.
/// [`Error::remedy`] (and the std crate's `Error::remedy`) gives it.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Remedy {
    /// Raise the memory budget: the table, or the build of one, needs more memory than the
    /// budget allows (the message may name other ways to fit, such as fewer cone sides).
    RaiseMemoryBudget,
    /// Lower the memory budget to what the system gives: an allocation within the budget
    /// was refused by the system (the address-space limit, or the memory left).
    LowerMemoryBudget,
    /// Rebuild the table file from its grasp: the file is not a table, is of another
    /// version, or is damaged.
    RebuildTable,
    /// Change the grasp as listed: together the changes give a grasp that builds (or is
    /// refused only as not force-closure, when a change takes away what held the grasp).
    ChangeGrasp(Vec<GraspChange>),
    /// Use fewer friction cone sides (`friction_sides`): at most `most`, when some number of
    /// sides (from 3) fits.
    FewerConeSides {
        /// The most cone sides that fit, or `None` when even 3 do not (then fewer contacts,
        /// or point contacts for soft ones, are the way).
        most: Option<usize>,
    },
}

/// One change to a grasp that a refused build advises (see [`Remedy::ChangeGrasp`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum GraspChange {
    /// Set a field of a contact to this value.
    Set {
        /// The contact, 1-based.
        contact: usize,
        /// The field: `friction`, `torsional_friction` or `max_force`.
        field: &'static str,
        /// The value that builds; values beyond it (further from the refused one) build too.
        value: f64,
    },
    /// Make a contact an exact copy of another (the same position, normal, frame, friction,
    /// model and force bound): two contacts merged into one place.
    Merge {
        /// The contact to change, 1-based.
        contact: usize,
        /// The contact it becomes a copy of, 1-based.
        of: usize,
    },
}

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

impl Error {
    /// What the user can change so that the request goes through, when the error names
    /// one (a damaged table file: rebuild it; an allocation refused within a known budget:
    /// lower the budget). `None` when the message's own advice is about the input itself.
    pub fn remedy(&self) -> Option<Remedy> {
        match self {
            Error::TableFile { .. } => Some(Remedy::RebuildTable),
            Error::OutOfMemory { budget, .. } if *budget > 0 => Some(Remedy::LowerMemoryBudget),
            _ => None,
        }
    }
}

/// Shorthand for results of the core.
pub type Result<T, E = Error> = core::result::Result<T, E>;
