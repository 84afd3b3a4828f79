//! A write that failed, in the user's words: the path they gave (never the temporary's)
//! and what would help.

use crate::failure::Failure;
use std::io;
use std::path::Path;

/// An error of the tempfile crate without the temporary's name, which means nothing to
/// the user.
pub fn plain(e: io::Error) -> io::Error {
    if e.get_ref().is_some() {
        io::Error::from(e.kind())
    } else {
        e
    }
}

pub fn cannot_write(path: &Path, what: &str, e: io::Error) -> Failure {
    let hint = match e.kind() {
        io::ErrorKind::StorageFull => "; free some space or write elsewhere",
        io::ErrorKind::PermissionDenied => "; choose a file and folder you may write",
        io::ErrorKind::FileTooLarge => "; it is over the file size limit (ulimit -f)",
        _ => "",
    };
    Failure::Bad(format!(
        "{}: cannot write {what}: {e}{hint}",
        path.display()
    ))
}

pub fn stdout_failure(e: io::Error, what: &str) -> Failure {
    if e.kind() == io::ErrorKind::BrokenPipe {
        Failure::ReaderGone
    } else {
        let hint = match e.kind() {
            io::ErrorKind::StorageFull => "; free some space or write elsewhere",
            io::ErrorKind::FileTooLarge => "; it is over the file size limit (ulimit -f)",
            _ => "",
        };
        Failure::Bad(format!("cannot write {what} to standard output: {e}{hint}"))
    }
}
