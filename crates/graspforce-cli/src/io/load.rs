//! Reading the grasp and table files a command names, in the command line's words: `-` is
//! refused (they are read from files), a table given for a grasp is named as one, and a
//! FIFO or a device is read without waiting for ever ([`crate::io::patient`]).

use crate::failure::Failure;
use crate::io::paths::is_dash;
use crate::io::patient::{self, Patient, read_at_most};
use graspforce::prelude::*;
use graspforce::{Error, ForceTable, Grasp};
use std::path::Path;

/// Reads the grasp file `path`, in the command line's words: `-` is refused (a grasp is
/// read from a file), and a table file written by `graspforce build` is named as one.
///
/// A FIFO or a device is read without waiting for ever ([`crate::io::patient`]): a FIFO that
/// nothing writes to is an error after [`crate::io::patient::PATIENCE`].
pub fn load_grasp(path: &Path) -> Result<Grasp, Failure> {
    not_stdin("GRASP", path, "a grasp")?;
    let loaded = match patient::patient(path) {
        Ok(None) => Grasp::load(path),
        Ok(Some(reader)) => grasp_from(path, reader),
        Err(source) => Err(cannot_read_grasp(path, source)),
    };
    loaded.map_err(|e| match e {
        Error::Parse { .. } if is_table_file(path) => Failure::Bad(format!(
            "{}: this is a table file written by `graspforce build`, not a grasp file; \
             `graspforce solve --table {}` reads it, every other command reads the grasp \
             file it was built from",
            path.display(),
            path.display()
        )),
        e => Failure::from(e),
    })
}

/// The grasp in the FIFO or device `path`, read from `reader` as [`Grasp::load`] reads a
/// file: at most [`MAX_GRASP_BYTES`](graspforce::MAX_GRASP_BYTES), UTF-8, JSON when
/// the name ends in `.json`, TOML otherwise.
fn grasp_from(path: &Path, reader: Patient) -> graspforce::Result<Grasp> {
    let limit = graspforce::MAX_GRASP_BYTES;
    let origin = path.display().to_string();
    let bytes = read_at_most(reader, limit).map_err(|e| cannot_read_grasp(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(Error::InputTooLarge {
            origin,
            what: "grasp file",
            limit,
        });
    }
    let text = String::from_utf8(bytes).map_err(|e| Error::Parse {
        origin: origin.clone(),
        message: format!(
            "not a text file: invalid UTF-8 at byte {}; a grasp file is TOML or JSON text",
            e.utf8_error().valid_up_to()
        ),
    })?;
    let is_json = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    match is_json {
        true => Grasp::from_json_str(&text, &origin),
        false => Grasp::from_toml_str(&text, &origin),
    }
}

fn cannot_read_grasp(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.to_owned(),
        action: "cannot read the grasp file",
        source,
    }
}

/// Reads the table file `path` (`solve --table`) within the memory budget `max_bytes`; a
/// FIFO or a device as [`load_grasp`] reads one, without waiting for ever, and no further
/// than its header declares.
pub fn load_table(path: &Path, max_bytes: usize) -> Result<ForceTable, Failure> {
    not_stdin("--table", path, "a table")?;
    let io = |source| Error::Io {
        path: path.to_owned(),
        action: "cannot read the table file",
        source,
    };
    let mut reader = match patient::patient(path) {
        Ok(None) => return Ok(ForceTable::load(path, max_bytes)?),
        Ok(Some(reader)) => reader,
        Err(e) => return Err(io(e).into()),
    };
    let origin = path.display().to_string();
    // The header: the magic, the format version, the payload's length and its CRC.
    const HEADER: u64 = 8 + 4 + 8 + 4;
    let mut bytes = read_at_most(&mut reader, HEADER - 1).map_err(io)?;
    if bytes.len() as u64 == HEADER && bytes[..8] == graspforce::table_file::MAGIC {
        let declared = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        let total = declared.saturating_add(HEADER);
        if total > max_bytes as u64 {
            return Err(Error::TableTooLarge {
                origin,
                bytes: total,
                budget: max_bytes,
            }
            .into());
        }
        // One byte past what is declared tells a padded file.
        let rest = read_at_most(reader, declared).map_err(io)?;
        bytes.extend_from_slice(&rest);
    }
    Ok(ForceTable::from_bytes(&bytes, &origin).map_err(graspforce::Error::from)?)
}

/// Refuses `-` for an input that is read from a file (only `--wrenches` reads standard
/// input): it would otherwise be a file named `-` that does not exist.
pub fn not_stdin(name: &str, path: &Path, what: &str) -> Result<(), Failure> {
    match is_dash(path) {
        false => Ok(()),
        true => Err(Failure::Usage(format!(
            "{name} is `-`, but {what} is read from a file, not from standard input; give its \
             path (`./-` for a file named `-`, /dev/stdin to read standard input)"
        ))),
    }
}

/// True when `path` is a regular file that starts as a table file does.
fn is_table_file(path: &Path) -> bool {
    use std::io::Read;
    let mut magic = [0u8; 8];
    std::fs::metadata(path).is_ok_and(|m| m.is_file())
        && std::fs::File::open(path).is_ok_and(|mut f| {
            f.read_exact(&mut magic).is_ok() && magic == graspforce::table_file::MAGIC
        })
}
