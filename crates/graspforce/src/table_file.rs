//! The offline table on disk: `graspforce build` writes it, `solve --table` reads it. The
//! bytes, their decoding and their verification are the core's
//! [`graspforce_core::table_file`] (re-exported here); this module reads and writes
//! files ([`TableFileIo`]).

pub use graspforce_core::table_file::*;

use crate::error::{Error, Result};
use crate::table::ForceTable;
use std::io::Read;
use std::path::Path;

#[cfg(test)]
mod tests;

/// Table files by path: saved atomically, loaded within a memory budget. A trait because
/// [`ForceTable`] lives in the core, which reads no files; it is in [`crate::prelude`].
pub trait TableFileIo: Sized {
    /// Writes a table file atomically: the bytes go to a temporary file in the same
    /// directory, which is flushed to disk and then renamed over `path`. A reader sees the
    /// old file or the new one, never half of one, and a failed write (a full disk, an
    /// interrupted program) leaves the old file in place.
    fn save(&self, path: &Path) -> Result<()>;

    /// Reads a table file, refusing one larger than `max_bytes`. A regular file larger than
    /// the budget is refused from its size without reading it, and one within it is read
    /// whole. Of a device or a pipe the 24-byte header is read first, and then at most the
    /// size it declares and one byte more: one that is no table file is refused after its
    /// header, and one whose header declares more than the budget before its data is read.
    fn load(path: &Path, max_bytes: usize) -> Result<Self>;
}

impl TableFileIo for ForceTable {
    fn save(&self, path: &Path) -> Result<()> {
        write_atomically(path, &self.to_bytes()).map_err(|source| Error::Io {
            path: path.to_owned(),
            action: "cannot write the table file",
            source,
        })
    }

    fn load(path: &Path, max_bytes: usize) -> Result<ForceTable> {
        let origin = path.display().to_string();
        let io = |source| Error::Io {
            path: path.to_owned(),
            action: "cannot read the table file",
            source,
        };
        let meta = std::fs::metadata(path).map_err(io)?;
        if meta.len() > max_bytes as u64 {
            return Err(Error::TableTooLarge {
                origin,
                bytes: meta.len(),
                budget: max_bytes,
            });
        }
        let mut file = std::fs::File::open(path).map_err(io)?;
        let mut bytes = Vec::with_capacity(meta.len() as usize + 1);
        if meta.is_file() {
            // At most the budget (checked above): read whole, so that a wrong length in the
            // header is told against the real size.
            (&mut file)
                .take(max_bytes as u64 + 1)
                .read_to_end(&mut bytes)
                .map_err(io)?;
            return Ok(ForceTable::from_bytes(&bytes, &origin)?);
        }
        (&mut file)
            .take(HEADER as u64)
            .read_to_end(&mut bytes)
            .map_err(io)?;
        if bytes.len() == HEADER && bytes[..8] == MAGIC {
            let declared = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
            let total = declared.saturating_add(HEADER as u64);
            if total > max_bytes as u64 {
                return Err(Error::TableTooLarge {
                    origin,
                    bytes: total,
                    budget: max_bytes,
                });
            }
            // One byte past what is declared tells a padded stream.
            file.take(declared.saturating_add(1))
                .read_to_end(&mut bytes)
                .map_err(io)?;
            if bytes.len() as u64 > total {
                return Err(Error::from(bad(
                    &origin,
                    format!(
                        "is padded: its header promises {declared} bytes of table data after \
                         the {HEADER}-byte header, but more follow; the file is damaged or \
                         not a table file, so rebuild it from its grasp"
                    ),
                )));
            }
        }
        Ok(ForceTable::from_bytes(&bytes, &origin)?)
    }
}

/// Writes `bytes` to a temporary file beside `path`, syncs it, and renames it over `path`
/// (the temporary file is removed if anything fails). The new file gets the permissions
/// of the one it replaces, or the usual ones for a new file.
fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".graspforce-").suffix(".tmp");
    let permissions = std::fs::metadata(path).ok().map(|m| m.permissions());
    #[cfg(unix)]
    let permissions = permissions.or_else(|| {
        use std::os::unix::fs::PermissionsExt;
        // Masked by the umask, as any new file.
        Some(std::fs::Permissions::from_mode(0o666))
    });
    if let Some(p) = permissions {
        builder.permissions(p);
    }
    let mut file = builder.tempfile_in(dir)?;
    file.write_all(bytes)?;
    file.as_file().sync_all()?;
    file.persist(path).map_err(|e| e.error)?;
    Ok(())
}
