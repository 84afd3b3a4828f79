//! The library's error type: every message says what is wrong, where, and what would be valid.

use std::path::PathBuf;

/// Everything that can go wrong between a grasp file and a force.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {action}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What was being done ("cannot read", "cannot write").
        action: &'static str,
        /// The operating system's reason.
        source: std::io::Error,
    },

    /// A grasp file is not valid TOML or JSON of the grasp schema (syntax, unknown or missing
    /// keys, wrong types).
    #[error("{origin}: {message}")]
    Parse {
        /// The file name, or `<input>`.
        origin: String,
        /// The parser's message, with line and column where it has them.
        message: String,
    },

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

    /// The origin is not strictly inside the convex hull of the primitive wrenches, so some
    /// external wrench cannot be balanced and the linear program (eq. 14) is unbounded.
    #[error("the grasp is not force-closure: {reason}{}", unresisted_text(.unresisted))]
    NotForceClosure {
        /// Why, in words.
        reason: String,
        /// An external wrench `[fx, fy, fz, tx, ty, tz]` (unit length) that no admissible
        /// contact forces can balance, when one was found.
        unresisted: Option<[f64; 6]>,
    },

    /// The offline phase would be larger than the limits allow; nothing was built.
    #[error("{0}")]
    TooLarge(String),

    /// A wrench stream has a bad line.
    #[error("{origin}: line {line}: {problem}")]
    Wrenches {
        /// The file name.
        origin: String,
        /// 1-based line number in the file (the header is line 1).
        line: usize,
        /// What is wrong and what would be valid.
        problem: String,
    },

    /// A table file is not one, is of another version, or is damaged.
    #[error("{origin}: the table file {problem}")]
    TableFile {
        /// The file name.
        origin: String,
        /// What is wrong and what to do.
        problem: String,
    },

    /// A trajectory name that is not built in.
    #[error("unknown trajectory `{0}`: the built-in trajectory is `teapot`")]
    UnknownTrajectory(String),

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

    /// The offline phase met a numerical inconsistency it could not resolve.
    #[error("offline phase: {0}")]
    Numerical(String),
}

fn unresisted_text(w: &Option<[f64; 6]>) -> String {
    match w {
        Some(w) => format!(
            "; for example it cannot resist the external wrench along [{:.4}, {:.4}, {:.4}, {:.4}, {:.4}, {:.4}]",
            w[0], w[1], w[2], w[3], w[4], w[5]
        ),
        None => String::new(),
    }
}

/// Shorthand for results of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
