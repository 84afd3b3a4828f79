//! The offline table on disk: `graspforce build` writes it, `solve --table` reads it.
//!
//! Layout, little-endian: the magic bytes `GRSPFTAB`, the format version (`u32`), the
//! payload length (`u64`), the CRC-32 of the payload (`u32`), then the payload, the table's
//! arrays encoded by postcard. Loading checks each of these in turn, and then every index
//! the online methods follow, so that a table that loads can be solved with without a
//! panic. Allocations are bounded by the file's size: the file is read whole (and refused
//! past the memory budget), and decoding never reserves more than the data it has read.
//!
//! Version 2 adds the contact models (each contact's model, torsional friction and own
//! cone sides, the grasp's cone approximation), each generator's torsion, and a torsion
//! row in every force map. Version 1 files (point contacts only) still load.
//!
//! The build time is written as 0 (files written before held it), so that building the
//! same grasp with the same options gives the same bytes.

use crate::error::{Error, Result};
use crate::grasp::{ConeApproximation, Contact, ContactModel};
use crate::linalg::{Mat6, Vec6};
use crate::polytope::Basis;
use crate::table::{ForceMap, ForceTable, Seed};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::io::Read;
use std::path::Path;

mod decode;
#[cfg(test)]
mod tests;
mod verify;

/// The first eight bytes of a table file.
pub const MAGIC: [u8; 8] = *b"GRSPFTAB";
/// The format version this library writes (it also reads version 1).
pub const VERSION: u32 = 2;
const HEADER: usize = 8 + 4 + 8 + 4;

/// The payload: the table's own types, borrowed when saving and owned when loading.
#[derive(Serialize, Deserialize)]
struct TableData<'a> {
    friction_sides: u32,
    cone_approximation: ConeApproximation,
    contacts: Cow<'a, [Contact]>,
    wrench: Cow<'a, [Vec6]>,
    local: Cow<'a, [[f64; 3]]>,
    object: Cow<'a, [[f64; 3]]>,
    torsion: Cow<'a, [f64]>,
    whitening: Mat6,
    internal: Cow<'a, [Vec6]>,
    vertices: Cow<'a, [Vec6]>,
    incidence: (Cow<'a, [u32]>, Cow<'a, [u32]>),
    adjacency: (Cow<'a, [u32]>, Cow<'a, [u32]>),
    facet_bases: Cow<'a, [[u32; 2]]>,
    unmatched: (u64, u64),
    bases: Cow<'a, [Basis]>,
    force_maps: Cow<'a, [ForceMap]>,
    seeds: Cow<'a, [Seed]>,
    offline_ns: u64,
}

/// A version 1 contact: a point contact with friction.
#[derive(Deserialize)]
struct ContactV1 {
    position: [f64; 3],
    normal: [f64; 3],
    tangent: [f64; 3],
    bitangent: [f64; 3],
    friction: f64,
    max_force: f64,
}

/// The version 1 payload: point contacts, no torsion, force maps of three rows.
#[derive(Deserialize)]
struct TableDataV1 {
    friction_sides: u32,
    contacts: Vec<ContactV1>,
    wrench: Vec<Vec6>,
    local: Vec<[f64; 3]>,
    object: Vec<[f64; 3]>,
    whitening: Mat6,
    internal: Vec<Vec6>,
    vertices: Vec<Vec6>,
    incidence: (Vec<u32>, Vec<u32>),
    adjacency: (Vec<u32>, Vec<u32>),
    facet_bases: Vec<[u32; 2]>,
    unmatched: (u64, u64),
    bases: Vec<Basis>,
    force_maps: Vec<[[f64; 6]; 3]>,
    seeds: Vec<Seed>,
    offline_ns: u64,
}

impl TableDataV1 {
    /// The same table in today's payload: every contact a point contact, every torsion 0.
    fn upgrade(self) -> TableData<'static> {
        let contacts: Vec<Contact> = self
            .contacts
            .into_iter()
            .map(|c| Contact {
                position: c.position,
                normal: c.normal,
                tangent: c.tangent,
                bitangent: c.bitangent,
                friction: c.friction,
                max_force: c.max_force,
                model: ContactModel::Point,
                torsional_friction: 0.0,
                friction_sides: None,
            })
            .collect();
        let k = self.wrench.len();
        TableData {
            friction_sides: self.friction_sides,
            cone_approximation: ConeApproximation::Inscribed,
            contacts: Cow::Owned(contacts),
            wrench: Cow::Owned(self.wrench),
            local: Cow::Owned(self.local),
            object: Cow::Owned(self.object),
            torsion: Cow::Owned(vec![0.0; k]),
            whitening: self.whitening,
            internal: Cow::Owned(self.internal),
            vertices: Cow::Owned(self.vertices),
            incidence: (self.incidence.0.into(), self.incidence.1.into()),
            adjacency: (self.adjacency.0.into(), self.adjacency.1.into()),
            facet_bases: Cow::Owned(self.facet_bases),
            unmatched: self.unmatched,
            bases: Cow::Owned(self.bases),
            force_maps: Cow::Owned(
                self.force_maps
                    .into_iter()
                    .map(|d| [d[0], d[1], d[2], [0.0; 6]])
                    .collect(),
            ),
            seeds: Cow::Owned(self.seeds),
            offline_ns: self.offline_ns,
        }
    }
}

impl ForceTable {
    /// The table as the bytes of a table file: the same grasp built with the same options
    /// gives the same bytes (the build time is not stored).
    pub fn to_bytes(&self) -> Vec<u8> {
        let p = self.polytope();
        let w = self.wrenches();
        let data = TableData {
            friction_sides: self.grasp().friction_sides as u32,
            cone_approximation: self.grasp().cone_approximation,
            contacts: Cow::Borrowed(&self.grasp().contacts),
            wrench: Cow::Borrowed(&w.wrench),
            local: Cow::Borrowed(&w.local),
            object: Cow::Borrowed(&w.object),
            torsion: Cow::Borrowed(&w.torsion),
            whitening: p.whitening,
            internal: Cow::Borrowed(&p.internal),
            vertices: Cow::Borrowed(&p.vertices),
            incidence: (p.incidence.offsets().into(), p.incidence.items().into()),
            adjacency: (p.adjacency.offsets().into(), p.adjacency.items().into()),
            facet_bases: Cow::Borrowed(&p.facet_bases),
            unmatched: (p.unmatched_faces as u64, p.unmatched_ridges as u64),
            bases: Cow::Borrowed(&p.bases),
            force_maps: Cow::Borrowed(self.all_force_maps()),
            seeds: Cow::Borrowed(self.seeds()),
            // The build time is not stored, so that the same grasp and options give the
            // same bytes (files of earlier versions hold theirs; it is shown, never used).
            offline_ns: 0,
        };
        encode(&data)
    }

    /// Writes a table file atomically: the bytes go to a temporary file in the same
    /// directory, which is flushed to disk and then renamed over `path`. A reader sees the
    /// old file or the new one, never half of one, and a failed write (a full disk, an
    /// interrupted program) leaves the old file in place.
    pub fn save(&self, path: &Path) -> Result<()> {
        write_atomically(path, &self.to_bytes()).map_err(|source| Error::Io {
            path: path.to_owned(),
            action: "cannot write the table file",
            source,
        })
    }

    /// Reads a table file, refusing one larger than `max_bytes`. A regular file larger than
    /// the budget is refused from its size without reading it, and one within it is read
    /// whole. Of a device or a pipe the 24-byte header is read first, and then at most the
    /// size it declares and one byte more: one that is no table file is refused after its
    /// header, and one whose header declares more than the budget before its data is read.
    pub fn load(path: &Path, max_bytes: usize) -> Result<ForceTable> {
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
            return ForceTable::from_bytes(&bytes, &origin);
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
                return Err(bad(
                    &origin,
                    format!(
                        "is padded: its header promises {declared} bytes of table data after \
                         the {HEADER}-byte header, but more follow; the file is damaged or \
                         not a table file, so rebuild it from its grasp"
                    ),
                ));
            }
        }
        ForceTable::from_bytes(&bytes, &origin)
    }

    /// Decodes the bytes of a table file; `origin` names them in messages.
    pub fn from_bytes(bytes: &[u8], origin: &str) -> Result<ForceTable> {
        if bytes.len() < HEADER
            && !bytes.is_empty()
            && MAGIC.starts_with(&bytes[..bytes.len().min(8)])
        {
            return Err(bad(
                origin,
                format!(
                    "is truncated: {} bytes, shorter than the {HEADER}-byte header of a table \
                     file; rebuild it from its grasp",
                    bytes.len()
                ),
            ));
        }
        if bytes.len() < HEADER || bytes[..8] != MAGIC {
            return Err(bad(
                origin,
                "is not a graspforce table file (it does not start with GRSPFTAB); a table file \
                 is written from a grasp by the offline phase"
                    .to_owned(),
            ));
        }
        // Every other problem is a table file that must be rebuilt.
        let fail = |problem: String| bad(origin, format!("{problem}; rebuild it from its grasp"));
        let word = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
        let version = word(8);
        if version != VERSION && version != 1 {
            return Err(fail(format!(
                "is a table file of format version {version}; this graspforce reads versions \
                 1 to {VERSION}"
            )));
        }
        let declared = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        let payload = &bytes[HEADER..];
        if declared != payload.len() as u64 {
            let what = if declared > payload.len() as u64 {
                "is truncated"
            } else {
                "is padded"
            };
            return Err(fail(format!(
                "{what}: its header promises {declared} bytes of table data after the \
                 {HEADER}-byte header, but {} follow (the file is {} bytes)",
                payload.len(),
                bytes.len()
            )));
        }
        if crc32fast::hash(payload) != word(20) {
            return Err(fail(
                "is corrupted: its checksum does not match its contents".to_owned(),
            ));
        }
        let data: TableData<'_> = if version == 1 {
            decode::v1(payload).map_err(|e| fail(e.describe(version)))?
        } else {
            decode::v2(payload).map_err(|e| fail(e.describe(version)))?
        };
        verify::assemble(data).map_err(|p| fail(format!("has inconsistent table data: {p}")))
    }
}

/// A table file of `data`: the header (magic, version, length, checksum), then the payload.
fn encode(data: &TableData<'_>) -> Vec<u8> {
    let payload = postcard::to_allocvec(data).expect("plain data always encodes");
    let mut out = Vec::with_capacity(HEADER + payload.len());
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    out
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

fn bad(origin: &str, problem: String) -> Error {
    Error::TableFile {
        origin: origin.to_owned(),
        problem,
    }
}
