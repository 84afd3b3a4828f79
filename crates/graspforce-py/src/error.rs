//! The exceptions of the package, and the library's errors in the words of the `graspforce`
//! command (its `phrase` and `refused`), with Python's names for the options they mention.
//!
//! Bad input is a `GraspError` (a `ValueError`), or one of its subclasses with attributes
//! to read the contact, the field or the wrench from; an argument of the wrong type (a
//! dtype, a `str` for an array) is a `GraspTypeError`, both a `GraspError` and a
//! `TypeError`; a file that cannot be read or written is the `OSError` the system gave
//! (`FileNotFoundError` for a missing one). A panic, a bug, is an `InternalError` (a
//! `RuntimeError`), never a `pyo3_runtime.PanicException`: see [`guard`].
//!
//! Contacts are counted from 1, in every message and in every `contact` attribute, as in
//! grasp files and on the command line; rows of arrays (`W_ext[17]`, grasp 3 of a batch) are
//! numpy indices, from 0.

use graspforce::{CoreError, Error, Grasp, Remedy};
use numpy::PyArray1;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};
use pyo3::{PyErr, PyTypeInfo};
use std::panic::{AssertUnwindSafe, catch_unwind};

pyo3::create_exception!(
    graspforce,
    GraspError,
    PyValueError,
    "Bad input to graspforce: an invalid contact or grasp, a grasp that is not force-closure, \
     an array of the wrong shape, a non-finite wrench, a damaged table file. The message is \
     the one the `graspforce` command prints. A subclass of ValueError; the subclasses below \
     say which, and every instance has the attributes `contact` (the contact, counted from \
     1 as in grasp files, or None) and `field` (the field's name as a grasp file writes it, \
     or None)."
);

pyo3::create_exception!(
    graspforce,
    ContactError,
    GraspError,
    "A contact has an invalid field: `contact` is the contact (from 1; None for a single \
     Contact(...)), `field` the field (\"normal\", \"friction\", ...)."
);

pyo3::create_exception!(
    graspforce,
    NotForceClosureError,
    GraspError,
    "The grasp is not force-closure: some external wrench cannot be balanced. \
     `unresisted_wrench` is one such wrench [fx, fy, fz, tx, ty, tz] (a numpy (6,) array of \
     unit length), or None when none was found."
);

pyo3::create_exception!(
    graspforce,
    DegenerateGraspError,
    GraspError,
    "The grasp is too degenerate to build in double precision (cones too thin, contacts too \
     close): `contacts` lists the contacts involved (from 1), `contact` is the first of them."
);

pyo3::create_exception!(
    graspforce,
    BudgetError,
    GraspError,
    "The table would not fit in the memory budget (`max_memory`), or the grasp has more \
     primitive wrenches than the offline phase takes; nothing was built or read. `budget` is \
     the budget in bytes, or None."
);

pyo3::create_exception!(
    graspforce,
    TableFileError,
    GraspError,
    "A table file (or the bytes of one) is not one, is of another version, or is damaged."
);

pyo3::create_exception!(
    graspforce,
    WrenchError,
    GraspError,
    "An external wrench has a non-finite component, or is too large for the grasp's force \
     bounds (sigma or a force overflows). `wrench` is the wrench (a numpy (6,) array), `row` \
     its row in W_ext (from 0), or None for a single wrench."
);

pyo3::create_exception!(
    graspforce,
    InternalError,
    PyRuntimeError,
    "A bug in graspforce: the library stopped on an internal check (a Rust panic). The message \
     says where; please report it with the input that caused it. A RuntimeError, never a bad \
     input."
);

/// `GraspTypeError(GraspError, TypeError)`, made once: two bases, which `create_exception!`
/// does not make.
static GRASP_TYPE_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// The type `GraspTypeError`.
pub fn grasp_type_error_type(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    GRASP_TYPE_ERROR
        .get_or_try_init(py, || {
            let bases = PyTuple::new(
                py,
                [
                    GraspError::type_object(py).into_any(),
                    PyTypeError::type_object(py).into_any(),
                ],
            )?;
            let dict = PyDict::new(py);
            dict.set_item("__module__", "graspforce")?;
            dict.set_item(
                "__doc__",
                "An argument of the wrong type: a dtype that is not real numbers, a str or \
                 another object where an array or a number goes, a bool where a number goes, \
                 an object that is not a graspforce.Contact or Grasp in their lists. Both a \
                 GraspError (so `except gf.GraspError` catches it, as before) and a TypeError.",
            )?;
            let ty = PyType::type_object(py).call1(("GraspTypeError", bases, dict))?;
            Ok(ty.cast_into::<PyType>()?.unbind())
        })
        .map(|t| t.bind(py))
}

/// Class-level defaults of the attributes, so that every `GraspError` has them.
pub fn add_defaults(py: Python<'_>) -> PyResult<()> {
    let base = GraspError::type_object(py);
    base.setattr("contact", py.None())?;
    base.setattr("field", py.None())?;
    NotForceClosureError::type_object(py).setattr("unresisted_wrench", py.None())?;
    DegenerateGraspError::type_object(py).setattr("contacts", PyTuple::empty(py))?;
    BudgetError::type_object(py).setattr("budget", py.None())?;
    let wrench = WrenchError::type_object(py);
    wrench.setattr("wrench", py.None())?;
    wrench.setattr("row", py.None())?;
    Ok(())
}

/// A `GraspError` with this message.
pub fn grasp_error(message: impl Into<String>) -> PyErr {
    GraspError::new_err(message.into())
}

/// A `GraspTypeError` (a `GraspError` and a `TypeError`) with this message.
pub fn type_error(message: impl Into<String>) -> PyErr {
    let message = message.into();
    Python::attach(|py| match grasp_type_error_type(py) {
        Ok(ty) => PyErr::from_type(ty.clone(), message),
        Err(e) => e,
    })
}

/// A `GraspError` about one field of the grasp (not of a contact), or of an argument.
pub fn field_error(message: impl Into<String>, field: &str) -> PyErr {
    with(
        GraspError::new_err(message.into()),
        &[("field", Value::Text(field))],
    )
}

/// A `ContactError` about one field of a contact (`contact` from 1, or None for a single
/// `Contact(...)`).
pub fn contact_error(message: impl Into<String>, contact: Option<usize>, field: &str) -> PyErr {
    let e = ContactError::new_err(message.into());
    with(
        e,
        &[
            ("contact", Value::Count(contact)),
            ("field", Value::Text(field)),
        ],
    )
}

/// `e` with its `contact` (from 1, or None) and `field` set.
pub fn on_field(e: PyErr, contact: Option<usize>, field: &str) -> PyErr {
    with(
        e,
        &[
            ("contact", Value::Count(contact)),
            ("field", Value::Text(field)),
        ],
    )
}

/// The refusal of an integer argument: a `GraspError` when `obj` is an integer (out of
/// range), a `GraspTypeError` when it is not one (a float, a str, a bool), as
/// `operator.index` decides.
pub fn integer_refused(obj: &Bound<'_, PyAny>, message: String) -> PyErr {
    let integer = !crate::arrays::is_bool(obj) && obj.call_method0("__index__").is_ok();
    if integer {
        grasp_error(message)
    } else {
        type_error(message)
    }
}

/// A value of an exception's attribute.
enum Value<'a> {
    Count(Option<usize>),
    Text(&'a str),
    Wrench(Option<[f64; 6]>),
    Counts(&'a [usize]),
}

/// `e` with these attributes set on its value.
fn with(e: PyErr, attributes: &[(&str, Value<'_>)]) -> PyErr {
    Python::attach(|py| {
        let value = e.value(py);
        for (name, v) in attributes {
            let set = match v {
                Value::Count(n) => value.setattr(*name, *n),
                Value::Text(t) => value.setattr(*name, *t),
                Value::Wrench(Some(w)) => value.setattr(*name, PyArray1::from_slice(py, w)),
                Value::Wrench(None) => value.setattr(*name, py.None()),
                Value::Counts(c) => {
                    PyTuple::new(py, c.iter()).and_then(|t| value.setattr(*name, t))
                }
            };
            if let Err(failed) = set {
                return failed;
            }
        }
        e
    })
}

/// A library error as the exception of its kind (see the module's notes), with `message`.
fn raise(e: &Error, message: String, row: Option<usize>) -> PyErr {
    match e {
        Error::Io {
            path,
            action,
            source,
        } => match errno_of(source) {
            // OSError(errno, strerror, filename) is the subclass of errno (FileNotFoundError,
            // PermissionError, IsADirectoryError, ...), written as Python writes those of
            // open(): "[Errno 2] cannot read the grasp file: No such file or directory:
            // 'g.toml'".
            Some((errno, reason)) => PyOSError::new_err((
                errno,
                format!("{action}: {reason}"),
                path.display().to_string(),
            )),
            None => PyOSError::new_err(message),
        },
        Error::Core(CoreError::Contact { contact, field, .. }) => {
            contact_error(message, Some(*contact), field)
        }
        Error::Core(CoreError::Field { field, .. }) => field_error(message, field),
        Error::NotForceClosure { unresisted, .. } => with(
            NotForceClosureError::new_err(message),
            &[("unresisted_wrench", Value::Wrench(*unresisted))],
        ),
        Error::Degenerate { contacts, .. } => with(
            DegenerateGraspError::new_err(message),
            &[
                ("contacts", Value::Counts(contacts)),
                ("contact", Value::Count(contacts.first().copied())),
            ],
        ),
        Error::OverBudget { budget, .. }
        | Error::BudgetReached { budget, .. }
        | Error::PilotOverBudget { budget, .. }
        | Error::OutOfMemory { budget, .. }
        | Error::TableTooLarge { budget, .. } => with(
            BudgetError::new_err(message),
            &[("budget", Value::Count(Some(*budget)))],
        ),
        Error::TooManyWrenches { .. } => with(
            BudgetError::new_err(message),
            &[("field", Value::Text("friction_sides"))],
        ),
        Error::InputTooLarge {
            what: "table file", ..
        } => BudgetError::new_err(message),
        Error::Core(CoreError::TableFile { .. }) => TableFileError::new_err(message),
        Error::Core(
            CoreError::NonFiniteWrench(w)
            | CoreError::ResultNotFinite { w_ext: w, .. }
            | CoreError::Inaccurate { w_ext: w, .. },
        ) => with(
            WrenchError::new_err(message),
            &[
                ("wrench", Value::Wrench(Some(*w))),
                ("row", Value::Count(row)),
            ],
        ),
        _ => grasp_error(message),
    }
}

/// The system's error number of `e` and its reason in words (without " (os error 2)"):
/// its own, that of the error it wraps (a temporary file's error names the temporary), or
/// the POSIX number of its kind.
fn errno_of(e: &std::io::Error) -> Option<(i32, String)> {
    use std::io::ErrorKind;
    let inner = (e.get_ref())
        .and_then(|inner| inner.source())
        .and_then(|s| s.downcast_ref::<std::io::Error>());
    for candidate in [Some(e), inner].into_iter().flatten() {
        if let Some(errno) = candidate.raw_os_error() {
            let text = candidate.to_string();
            let reason = text
                .strip_suffix(&format!(" (os error {errno})"))
                .unwrap_or(&text);
            return Some((errno, reason.to_owned()));
        }
    }
    // ENOENT, EACCES, EEXIST, ENOTDIR, EISDIR: the same numbers on Linux and macOS.
    let errno = match e.kind() {
        ErrorKind::NotFound => 2,
        ErrorKind::PermissionDenied => 13,
        ErrorKind::AlreadyExists => 17,
        ErrorKind::NotADirectory => 20,
        ErrorKind::IsADirectory => 21,
        _ => return None,
    };
    Some((errno, std::io::Error::from(e.kind()).to_string()))
}

/// A library error as the exception of its kind.
pub fn library(e: &Error) -> PyErr {
    raise(e, phrase(e), None)
}

/// A library error about one input (`w_ext`, a file) as the exception of its kind, the
/// input named first.
pub fn about(input: &str, e: &Error) -> PyErr {
    raise(e, format!("{input}: {}", phrase(e)), None)
}

/// A library error about row `row` (from 0) of the array `name` (`W_ext[17]: ...`).
pub fn about_row(name: &str, row: usize, e: &Error) -> PyErr {
    raise(e, format!("{name}[{row}]: {}", phrase(e)), Some(row))
}

/// A library error as the command line words it, naming the Python argument or method
/// that makes its [`remedy`](graspforce::Error::remedy) where the command names a flag or a
/// command.
pub fn phrase(e: &Error) -> String {
    match e.remedy() {
        Some(Remedy::RaiseMemoryBudget | Remedy::LowerMemoryBudget) => {
            format!("{e} (the max_memory argument, in bytes)")
        }
        Some(Remedy::RebuildTable) => {
            format!("{e}; `Grasp.load(path).build().save(table_path)` writes one")
        }
        _ => e.to_string(),
    }
}

/// A failed build of `grasp` (from the file `origin`, if it was loaded): the message the
/// command prints, with the file first, and for a grasp that is not force-closure the
/// contacts that are frictionless.
pub fn refused(origin: Option<&str>, grasp: &Grasp, e: &Error) -> PyErr {
    raise(e, refusal(origin, grasp, e), None)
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

/// Runs `f`, an entry point's body, and turns a panic in it (a bug: the library stopped on
/// an internal check, or an index out of range) into an `InternalError` with the panic's
/// message. Without it PyO3 raises `pyo3_runtime.PanicException`, a `BaseException` that
/// `except Exception` misses (a Dask worker then never reports back). A panic on a pool
/// thread or with the interpreter released comes back here too (rayon and
/// `Python::detach` pass it on).
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(result) => result,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "no message".to_owned());
            Err(InternalError::new_err(format!(
                "internal error in graspforce (a bug, not bad input; please report it with the \
                 input that caused it): {what}"
            )))
        }
    }
}
