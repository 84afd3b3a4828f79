//! The offline table on disk: `graspforce build` writes it, `solve --table` reads it.
//!
//! Layout, little-endian: the magic bytes `GRSPFTAB`, the format version (`u32`), the
//! payload length (`u64`), the CRC-32 of the payload (`u32`), then the payload, the table's
//! arrays encoded by postcard. Loading checks each of these in turn, and then every index
//! the online methods follow, so that a table that loads can be solved with without a
//! panic. Allocations are bounded by the file's size: the file is read whole (and refused
//! past the memory budget), and decoding never reserves more than the data it has read.

use crate::csr::Csr;
use crate::error::{Error, Result};
use crate::grasp::{Contact, Grasp};
use crate::linalg::{Mat6, Vec6};
use crate::polytope::{Basis, Polytope};
use crate::table::{ForceMap, ForceTable, Seed};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::path::Path;
use std::time::Duration;

/// The first eight bytes of a table file.
pub const MAGIC: [u8; 8] = *b"GRSPFTAB";
/// The format version this library writes and reads.
pub const VERSION: u32 = 1;
const HEADER: usize = 8 + 4 + 8 + 4;

/// The payload: the table's own types, borrowed when saving and owned when loading.
#[derive(Serialize, Deserialize)]
struct TableData<'a> {
    friction_sides: u32,
    contacts: Cow<'a, [Contact]>,
    wrench: Cow<'a, [Vec6]>,
    local: Cow<'a, [[f64; 3]]>,
    object: Cow<'a, [[f64; 3]]>,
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

impl ForceTable {
    /// The table as the bytes of a table file.
    pub fn to_bytes(&self) -> Vec<u8> {
        let p = self.polytope();
        let w = self.wrenches();
        let data = TableData {
            friction_sides: self.grasp().friction_sides as u32,
            contacts: Cow::Borrowed(&self.grasp().contacts),
            wrench: Cow::Borrowed(&w.wrench),
            local: Cow::Borrowed(&w.local),
            object: Cow::Borrowed(&w.object),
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
            offline_ns: self.offline_time().as_nanos() as u64,
        };
        let payload = postcard::to_allocvec(&data).expect("plain data always encodes");
        let mut out = Vec::with_capacity(HEADER + payload.len());
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
        out.extend_from_slice(&payload);
        out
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

    /// Reads a table file, refusing one larger than `max_bytes`. At most `max_bytes + 1`
    /// bytes are read whatever the path is (a regular file larger than the budget is refused
    /// from its size without reading it; a device or a pipe is read only up to the budget).
    pub fn load(path: &Path, max_bytes: usize) -> Result<ForceTable> {
        let origin = path.display().to_string();
        let len = std::fs::metadata(path)
            .map_err(|source| Error::Io {
                path: path.to_owned(),
                action: "cannot read the table file",
                source,
            })?
            .len();
        if len > max_bytes as u64 {
            return Err(Error::TableTooLarge {
                origin,
                bytes: len,
                budget: max_bytes,
            });
        }
        let bytes = crate::grasp::read_bounded_bytes(path, max_bytes as u64, "table file")?;
        ForceTable::from_bytes(&bytes, &origin)
    }

    /// Decodes the bytes of a table file; `origin` names them in messages.
    pub fn from_bytes(bytes: &[u8], origin: &str) -> Result<ForceTable> {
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
        if version != VERSION {
            return Err(fail(format!(
                "is a table file of format version {version}; this graspforce reads version \
                 {VERSION}"
            )));
        }
        let declared = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        let payload = &bytes[HEADER..];
        if declared != payload.len() as u64 {
            return Err(fail(format!(
                "is truncated or padded: its header promises {declared} bytes of table data \
                 but {} follow",
                payload.len()
            )));
        }
        if crc32fast::hash(payload) != word(20) {
            return Err(fail(
                "is corrupted: its checksum does not match its contents".to_owned(),
            ));
        }
        let data: TableData<'_> = postcard::from_bytes(payload)
            .map_err(|e| fail(format!("has table data that does not decode ({e})")))?;
        assemble(data).map_err(|p| fail(format!("has inconsistent table data: {p}")))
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

fn bad(origin: &str, problem: String) -> Error {
    Error::TableFile {
        origin: origin.to_owned(),
        problem,
    }
}

fn finite<'a>(mut xs: impl Iterator<Item = &'a f64>) -> bool {
    xs.all(|x| x.is_finite())
}

/// Checks every invariant the online methods rely on, then builds the table: the contacts
/// are valid and their primitive wrenches are the stored ones, the polytope passes
/// [`Polytope::validate`] against them, and every other index and number is in range.
fn assemble(d: TableData<'_>) -> std::result::Result<ForceTable, String> {
    let n = d.friction_sides as usize;
    let m = d.contacts.len();
    if n < 3 || m == 0 {
        return Err(format!("{m} contacts with {n} cone sides"));
    }
    let valid_contact = |c: &Contact| {
        finite(
            c.position
                .iter()
                .chain(&c.normal)
                .chain(&c.tangent)
                .chain(&c.bitangent)
                .chain([c.friction, c.max_force].iter()),
        ) && c.friction >= 0.0
            && c.max_force > 0.0
    };
    if !d.contacts.iter().all(valid_contact) {
        return Err("a contact with a number that is not finite or out of range".to_owned());
    }
    m.checked_mul(n)
        .filter(|&k| k <= crate::budget::MAX_WRENCHES)
        .ok_or("too many primitive wrenches")?;
    let grasp = Grasp {
        contacts: d.contacts.into_owned(),
        friction_sides: n,
    };
    let wrenches = grasp.primitive_wrenches();
    let same = |a: &[f64], b: &[f64]| {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-12 * (1.0 + y.abs()))
    };
    if !(same(d.wrench.as_flattened(), wrenches.wrench.as_flattened())
        && same(d.local.as_flattened(), wrenches.local.as_flattened())
        && same(d.object.as_flattened(), wrenches.object.as_flattened()))
    {
        return Err("the primitive wrenches are not those of its contacts".to_owned());
    }
    let incidence = Csr::from_parts(d.incidence.0.into_owned(), d.incidence.1.into_owned())
        .ok_or("malformed incidence rows")?;
    let adjacency = Csr::from_parts(d.adjacency.0.into_owned(), d.adjacency.1.into_owned())
        .ok_or("malformed adjacency rows")?;
    if !finite(d.whitening.iter().flatten()) || !finite(d.internal.iter().flatten()) {
        return Err("a whitening that is not finite".to_owned());
    }
    let polytope = Polytope {
        whitening: d.whitening,
        internal: d.internal.into_owned(),
        vertices: d.vertices.into_owned(),
        incidence,
        adjacency,
        bases: d.bases.into_owned(),
        facet_bases: d.facet_bases.into_owned(),
        unmatched_faces: d.unmatched.0 as usize,
        unmatched_ridges: d.unmatched.1 as usize,
    };
    polytope
        .validate(&wrenches.wrench)
        .map_err(|e| e.to_string())?;
    let l = polytope.len();
    if d.force_maps.len() != l * m || !finite(d.force_maps.iter().flatten().flatten()) {
        return Err("the force maps do not match the vertices".to_owned());
    }
    let nb = polytope.bases.len();
    if d.seeds.iter().any(|s| s.basis as usize >= nb)
        || !finite(d.seeds.iter().flat_map(|s| s.vertex.iter()))
    {
        return Err("a seed names a basis that does not exist".to_owned());
    }
    Ok(ForceTable::assemble(
        grasp,
        wrenches,
        polytope,
        d.force_maps.into_owned(),
        d.seeds.into_owned(),
        Duration::from_nanos(d.offline_ns),
    ))
}
