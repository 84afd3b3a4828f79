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
use crate::grasp::{Contact, Grasp, PrimitiveWrenches};
use crate::linalg::{Mat6, Vec6};
use crate::polytope::{NO_NEIGHBOUR, Polytope};
use crate::table::{ForceMap, ForceTable, Seed, WalkBasis};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Duration;

/// The first eight bytes of a table file.
pub const MAGIC: [u8; 8] = *b"GRSPFTAB";
/// The format version this library writes and reads.
pub const VERSION: u32 = 1;
const HEADER: usize = 8 + 4 + 8 + 4;

#[derive(Serialize, Deserialize)]
struct ContactData {
    position: [f64; 3],
    normal: [f64; 3],
    tangent: [f64; 3],
    bitangent: [f64; 3],
    friction: f64,
    max_force: f64,
}

#[derive(Serialize, Deserialize)]
struct BasisData {
    columns: Mat6,
    neighbour: [u32; 6],
    members: [u32; 6],
    facet: u32,
}

#[derive(Serialize, Deserialize)]
struct TableData {
    friction_sides: u32,
    contacts: Vec<ContactData>,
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
    bases: Vec<BasisData>,
    force_maps: Vec<ForceMap>,
    seeds: Vec<(Vec6, u32)>,
    offline_ns: u64,
}

impl ForceTable {
    /// The table as the bytes of a table file.
    pub fn to_bytes(&self) -> Vec<u8> {
        let p = &self.polytope;
        let data = TableData {
            friction_sides: self.grasp.friction_sides as u32,
            contacts: self
                .grasp
                .contacts
                .iter()
                .map(|c| ContactData {
                    position: c.position,
                    normal: c.normal,
                    tangent: c.tangent,
                    bitangent: c.bitangent,
                    friction: c.friction,
                    max_force: c.max_force,
                })
                .collect(),
            wrench: self.wrenches.wrench.clone(),
            local: self.wrenches.local.clone(),
            object: self.wrenches.object.clone(),
            whitening: p.whitening,
            internal: p.internal.clone(),
            vertices: p.vertices.clone(),
            incidence: (p.incidence.offsets().to_vec(), p.incidence.items().to_vec()),
            adjacency: (p.adjacency.offsets().to_vec(), p.adjacency.items().to_vec()),
            facet_bases: p.facet_bases.clone(),
            unmatched: (p.unmatched_faces as u64, p.unmatched_ridges as u64),
            bases: self
                .bases
                .iter()
                .map(|b| BasisData {
                    columns: b.columns,
                    neighbour: b.neighbour,
                    members: b.members,
                    facet: b.facet,
                })
                .collect(),
            force_maps: self.force_maps.clone(),
            seeds: self.seeds.iter().map(|s| (s.vertex, s.basis)).collect(),
            offline_ns: self.offline.as_nanos() as u64,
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

    /// Writes a table file.
    pub fn save(&self, path: &Path) -> Result<()> {
        std::fs::write(path, self.to_bytes()).map_err(|source| Error::Io {
            path: path.to_owned(),
            action: "cannot write the table file",
            source,
        })
    }

    /// Reads a table file, refusing one larger than `max_bytes`.
    pub fn load(path: &Path, max_bytes: usize) -> Result<ForceTable> {
        let io = |source| Error::Io {
            path: path.to_owned(),
            action: "cannot read the table file",
            source,
        };
        let len = std::fs::metadata(path).map_err(io)?.len();
        let origin = path.display().to_string();
        if len > max_bytes as u64 {
            return Err(bad(
                &origin,
                format!(
                    "is {len} bytes, more than the memory budget of {max_bytes} bytes; \
                     raise the budget (--max-memory)"
                ),
            ));
        }
        let bytes = std::fs::read(path).map_err(io)?;
        ForceTable::from_bytes(&bytes, &origin)
    }

    /// Decodes the bytes of a table file; `origin` names them in messages.
    pub fn from_bytes(bytes: &[u8], origin: &str) -> Result<ForceTable> {
        let fail = |problem: String| bad(origin, problem);
        if bytes.len() < HEADER || bytes[..8] != MAGIC {
            return Err(fail(
                "is not a graspforce table file (it does not start with GRSPFTAB); write one \
                 with `graspforce build GRASP -o TABLE`"
                    .to_owned(),
            ));
        }
        let word = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
        let version = word(8);
        if version != VERSION {
            return Err(fail(format!(
                "is a table file of format version {version}; this graspforce reads version \
                 {VERSION}; rebuild it with `graspforce build`"
            )));
        }
        let declared = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        let payload = &bytes[HEADER..];
        if declared != payload.len() as u64 {
            return Err(fail(format!(
                "is truncated or padded: its header promises {declared} bytes of table data \
                 but {} follow; rebuild it",
                payload.len()
            )));
        }
        if crc32fast::hash(payload) != word(20) {
            return Err(fail(
                "is corrupted: its checksum does not match its contents; rebuild it".to_owned(),
            ));
        }
        let data: TableData = postcard::from_bytes(payload).map_err(|e| {
            fail(format!(
                "has table data that does not decode ({e}); rebuild it"
            ))
        })?;
        assemble(data).map_err(|p| fail(format!("has inconsistent table data: {p}; rebuild it")))
    }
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

/// Checks every invariant the online methods rely on, then builds the table.
fn assemble(d: TableData) -> std::result::Result<ForceTable, String> {
    let n = d.friction_sides as usize;
    let m = d.contacts.len();
    if n < 3 || m == 0 {
        return Err(format!("{m} contacts with {n} cone sides"));
    }
    let k = m.checked_mul(n).ok_or("too many primitive wrenches")?;
    if [
        d.wrench.len(),
        d.local.len(),
        d.object.len(),
        d.internal.len(),
    ] != [k; 4]
    {
        return Err(format!(
            "{m} contacts of {n} sides but not {k} primitive wrenches"
        ));
    }
    let l = d.vertices.len();
    if l == 0 {
        return Err("no vertices".to_owned());
    }
    let floats_ok = finite(d.wrench.iter().flatten())
        && finite(d.local.iter().flatten())
        && finite(d.object.iter().flatten())
        && finite(d.whitening.iter().flatten())
        && finite(d.internal.iter().flatten())
        && finite(d.vertices.iter().flatten())
        && finite(d.bases.iter().flat_map(|b| b.columns.iter().flatten()))
        && finite(d.force_maps.iter().flatten().flatten())
        && finite(d.seeds.iter().flat_map(|s| s.0.iter()))
        && d.contacts.iter().all(|c| {
            finite(
                c.position
                    .iter()
                    .chain(&c.normal)
                    .chain(&c.tangent)
                    .chain(&c.bitangent)
                    .chain([c.friction, c.max_force].iter()),
            ) && c.friction >= 0.0
                && c.max_force > 0.0
        });
    if !floats_ok {
        return Err("a number that is not finite, or an invalid contact".to_owned());
    }
    let incidence =
        Csr::from_parts(d.incidence.0, d.incidence.1).ok_or("malformed incidence rows")?;
    let adjacency =
        Csr::from_parts(d.adjacency.0, d.adjacency.1).ok_or("malformed adjacency rows")?;
    if incidence.rows() != l || adjacency.rows() != l {
        return Err(format!("{l} vertices but other row counts"));
    }
    if incidence.items().iter().any(|&i| i as usize >= k)
        || (0..l).any(|r| !incidence.row(r).windows(2).all(|w| w[0] < w[1]))
    {
        return Err("an incidence set names a wrench that does not exist".to_owned());
    }
    if adjacency.items().iter().any(|&i| i as usize >= l) {
        return Err("a vertex has a neighbour that does not exist".to_owned());
    }
    let nb = d.bases.len();
    if d.facet_bases.len() != l
        || d.facet_bases.iter().any(|&[first, count]| {
            count == 0
                || (first as usize)
                    .checked_add(count as usize)
                    .is_none_or(|e| e > nb)
        })
    {
        return Err("a vertex's bases lie outside the basis array".to_owned());
    }
    let contact_of = |w: usize| (w / n) as u32;
    let mut bases = Vec::with_capacity(nb);
    for (i, b) in d.bases.iter().enumerate() {
        let members_ok = b.members.iter().all(|&w| (w as usize) < k)
            && b.members.windows(2).all(|w| w[0] < w[1]);
        let neighbours_ok = b
            .neighbour
            .iter()
            .all(|&x| x == NO_NEIGHBOUR || (x as usize) < nb);
        if !members_ok || !neighbours_ok || b.facet as usize >= l {
            return Err(format!(
                "basis {i} names a wrench, basis or vertex that does not exist"
            ));
        }
        bases.push(WalkBasis {
            columns: b.columns,
            neighbour: b.neighbour,
            members: b.members,
            contacts: b.members.map(|w| contact_of(w as usize)),
            facet: b.facet,
        });
    }
    if d.force_maps.len() != l * m {
        return Err("the force maps do not match the vertices".to_owned());
    }
    if d.seeds.iter().any(|s| s.1 as usize >= nb) {
        return Err("a seed names a basis that does not exist".to_owned());
    }
    let contacts = d
        .contacts
        .iter()
        .map(|c| Contact {
            position: c.position,
            normal: c.normal,
            tangent: c.tangent,
            bitangent: c.bitangent,
            friction: c.friction,
            max_force: c.max_force,
        })
        .collect();
    let grasp = Grasp {
        contacts,
        friction_sides: n,
    };
    let wrenches = PrimitiveWrenches {
        wrench: d.wrench,
        contact: (0..k).map(contact_of).collect(),
        local: d.local,
        object: d.object,
    };
    let polytope = Polytope {
        whitening: d.whitening,
        internal: d.internal,
        vertices: d.vertices,
        incidence,
        adjacency,
        bases: Vec::new(),
        facet_bases: d.facet_bases,
        unmatched_faces: d.unmatched.0 as usize,
        unmatched_ridges: d.unmatched.1 as usize,
    };
    let seeds = d
        .seeds
        .iter()
        .map(|&(vertex, basis)| Seed { vertex, basis })
        .collect();
    Ok(ForceTable::assemble(
        grasp,
        wrenches,
        polytope,
        bases,
        d.force_maps,
        seeds,
        Duration::from_nanos(d.offline_ns),
    ))
}
