//! The payload decoded one part after another, so that a payload that does not decode is
//! told by the part where it stops and the byte there, in words (postcard encodes a struct
//! as its fields one after another, with nothing between them).

use super::{TableData, TableDataV1};
use alloc::borrow::Cow;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use serde::de::DeserializeOwned;

/// Where and why a payload does not decode.
#[derive(Debug)]
pub(super) struct DecodeError {
    /// The part of the table, in words.
    part: &'static str,
    /// The offset in the payload where the part starts.
    at: usize,
    /// The payload's length.
    len: usize,
    /// Why, or `None` for bytes left after the last part.
    kind: Option<postcard::Error>,
}

impl DecodeError {
    /// The problem, for a table file of format `version`.
    pub(super) fn describe(&self, version: u32) -> String {
        let (at, len) = (self.at, self.len);
        let what = match &self.kind {
            None => format!(
                "has {} bytes of table data after its last part, which ends at byte {at}",
                len - at
            ),
            Some(postcard::Error::DeserializeUnexpectedEnd) => format!(
                "has table data that ends in the middle of {} (which start at byte {at} of \
                 its {len} bytes of table data)",
                self.part
            ),
            Some(_) => format!(
                "has table data that cannot be read as {} (which start at byte {at} of its \
                 {len} bytes of table data)",
                self.part
            ),
        };
        format!(
            "{what}: the file is damaged, or was written by a graspforce whose version \
             {version} table format differs from this one's"
        )
    }
}

/// Compressed rows as the payload holds them: offsets, then items.
type Rows = (Cow<'static, [u32]>, Cow<'static, [u32]>);

/// A cursor over a payload.
struct Parts<'a> {
    all: &'a [u8],
    rest: &'a [u8],
}

impl<'a> Parts<'a> {
    fn new(payload: &'a [u8]) -> Self {
        Parts {
            all: payload,
            rest: payload,
        }
    }

    fn at(&self) -> usize {
        self.all.len() - self.rest.len()
    }

    fn take<T: DeserializeOwned>(&mut self, part: &'static str) -> Result<T, DecodeError> {
        match postcard::take_from_bytes::<T>(self.rest) {
            Ok((value, rest)) => {
                self.rest = rest;
                Ok(value)
            }
            Err(e) => Err(DecodeError {
                part,
                at: self.at(),
                len: self.all.len(),
                kind: Some(e),
            }),
        }
    }

    fn list<T: DeserializeOwned + Clone>(
        &mut self,
        part: &'static str,
    ) -> Result<Cow<'static, [T]>, DecodeError> {
        self.take::<Vec<T>>(part).map(Cow::Owned)
    }

    fn rows(&mut self, part: &'static str) -> Result<Rows, DecodeError> {
        let (offsets, items) = self.take::<(Vec<u32>, Vec<u32>)>(part)?;
        Ok((offsets.into(), items.into()))
    }

    fn end(self) -> Result<(), DecodeError> {
        match self.rest.is_empty() {
            true => Ok(()),
            false => Err(DecodeError {
                part: "",
                at: self.at(),
                len: self.all.len(),
                kind: None,
            }),
        }
    }
}

const WRENCHES: &str = "the primitive wrenches";

/// A version 2 payload.
pub(super) fn v2(payload: &[u8]) -> Result<TableData<'static>, DecodeError> {
    let mut p = Parts::new(payload);
    let data = TableData {
        friction_sides: p.take("the cone sides")?,
        cone_approximation: p.take("the cone approximation")?,
        contacts: p.list("the contacts")?,
        wrench: p.list(WRENCHES)?,
        local: p.list(WRENCHES)?,
        object: p.list(WRENCHES)?,
        torsion: p.list(WRENCHES)?,
        whitening: p.take("the whitening")?,
        internal: p.list("the whitened wrenches")?,
        vertices: p.list("the vertices")?,
        incidence: p.rows("the incidence sets")?,
        adjacency: p.rows("the adjacency lists")?,
        facet_bases: p.list("the ranges of bases of the vertices")?,
        unmatched: p.take("the counts of unmatched faces and ridges")?,
        bases: p.list("the bases")?,
        force_maps: p.list("the force maps")?,
        seeds: p.list("the seeds")?,
        offline_ns: p.take("the build time")?,
    };
    p.end()?;
    Ok(data)
}

/// A version 1 payload, in today's form.
pub(super) fn v1(payload: &[u8]) -> Result<TableData<'static>, DecodeError> {
    let mut p = Parts::new(payload);
    let data = TableDataV1 {
        friction_sides: p.take("the cone sides")?,
        contacts: p.take("the contacts")?,
        wrench: p.take(WRENCHES)?,
        local: p.take(WRENCHES)?,
        object: p.take(WRENCHES)?,
        whitening: p.take("the whitening")?,
        internal: p.take("the whitened wrenches")?,
        vertices: p.take("the vertices")?,
        incidence: p.take("the incidence sets")?,
        adjacency: p.take("the adjacency lists")?,
        facet_bases: p.take("the ranges of bases of the vertices")?,
        unmatched: p.take("the counts of unmatched faces and ridges")?,
        bases: p.take("the bases")?,
        force_maps: p.take("the force maps")?,
        seeds: p.take("the seeds")?,
        offline_ns: p.take("the build time")?,
    };
    p.end()?;
    Ok(data.upgrade())
}
