//! The offline table as bytes: `graspforce build` writes them, `solve --table` reads them
//! (the files themselves are the std crate's `table_file`).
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
use crate::table::ForceTable;
use alloc::borrow::Cow;
use alloc::borrow::ToOwned;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

mod contacts;
mod decode;
mod verify;
mod wire;

/// The first eight bytes of a table file.
pub const MAGIC: [u8; 8] = *b"GRSPFTAB";
/// The format version this library writes (it also reads version 1).
pub const VERSION: u32 = 2;
/// The bytes of the header: the magic, the version, the payload length and its CRC-32.
pub const HEADER: usize = 8 + 4 + 8 + 4;

use wire::{TableData, TableDataV1, WireContact};

/// What the tests of the loader forge: the payload, its encoding, and a table assembled
/// without the loader's checks. Not for use: no stability is promised.
#[cfg(feature = "forge")]
#[doc(hidden)]
pub mod forge {
    pub use super::encode;
    pub use super::wire::{TableData, WireContact};
}

impl ForceTable {
    /// The table as the bytes of a table file: the same grasp built with the same options
    /// gives the same bytes (the build time is not stored).
    pub fn to_bytes(&self) -> Vec<u8> {
        let p = self.polytope();
        let w = self.wrenches();
        let data = TableData {
            friction_sides: self.grasp().friction_sides() as u32,
            cone_approximation: self.grasp().cone_approximation(),
            contacts: Cow::Owned(self.grasp().contacts().iter().map(Into::into).collect()),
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
pub fn encode(data: &TableData<'_>) -> Vec<u8> {
    let payload = postcard::to_allocvec(data).expect("plain data always encodes");
    let mut out = Vec::with_capacity(HEADER + payload.len());
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    out
}

/// The error for a table file `origin` that is not one, or is damaged: `problem` says how.
pub fn bad(origin: &str, problem: String) -> Error {
    Error::TableFile {
        origin: origin.to_owned(),
        problem,
    }
}
