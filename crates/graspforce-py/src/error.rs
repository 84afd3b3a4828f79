//! `GraspError`, and the library's errors in the words of the `graspforce` command (its
//! `phrase` and `refused`), with Python's names for the options they mention.

use graspforce::{Error, Grasp};
use pyo3::PyErr;
use pyo3::exceptions::PyValueError;

pyo3::create_exception!(
    graspforce,
    GraspError,
    PyValueError,
    "Bad input to graspforce: an invalid contact or grasp (with the contact and the field), a \
     grasp that is not force-closure (with a wrench it cannot resist), an array of the wrong \
     shape or dtype, a non-finite wrench (with its row), an unreadable or damaged file. The \
     message is the one the `graspforce` command prints. A subclass of ValueError."
);

/// A `GraspError` with this message.
pub fn grasp_error(message: impl Into<String>) -> PyErr {
    GraspError::new_err(message.into())
}

/// A library error as a `GraspError`.
pub fn library(e: &Error) -> PyErr {
    grasp_error(phrase(e))
}

/// A library error about one input (`w_ext`, `W_ext[17]`, a file) as a `GraspError`.
pub fn about(input: &str, e: &Error) -> PyErr {
    grasp_error(format!("{input}: {}", phrase(e)))
}

/// A library error as the command line words it, naming the Python argument or method
/// that changes it where the command names a flag or a command.
pub fn phrase(e: &Error) -> String {
    match e {
        Error::OverBudget { .. }
        | Error::BudgetReached { .. }
        | Error::PilotOverBudget { .. }
        | Error::OutOfMemory { .. }
        | Error::TableTooLarge { .. }
        | Error::InputTooLarge {
            what: "table file", ..
        } => format!("{e} (the max_memory argument, in bytes)"),
        Error::TableFile { .. } => {
            format!("{e}; `Grasp.load(path).build().save(table_path)` writes one")
        }
        _ => e.to_string(),
    }
}

/// A failed build of `grasp` (from the file `origin`, if it was loaded): the message the
/// command prints, with the file first, and for a grasp that is not force-closure the
/// contacts that are frictionless.
pub fn refused(origin: Option<&str>, grasp: &Grasp, e: &Error) -> PyErr {
    grasp_error(refusal(origin, grasp, e))
}

/// The text of [`refused`]: also the `error` of a grasp's row in a batch evaluation.
pub fn refusal(origin: Option<&str>, grasp: &Grasp, e: &Error) -> String {
    let hint = match (e, grasp.frictionless_hint()) {
        (Error::NotForceClosure { .. }, Some(h)) => format!("; {h}"),
        _ => String::new(),
    };
    match origin {
        Some(path) => format!("{path}: {}{hint}", phrase(e)),
        None => format!("{}{hint}", phrase(e)),
    }
}
