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
use crate::linalg::{Mat6, Vec6, dot6};
use crate::polytope::{Basis, NO_NEIGHBOUR, Polytope};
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
    check_contacts(&d.contacts)?;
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
    check_numbers(&polytope, &wrenches.wrench)?;
    check_triangulation(&polytope, &wrenches.wrench)?;
    check_seeds(&polytope, &d.seeds)?;
    let maps = check_force_maps(m, &wrenches, &polytope, &d.force_maps)?;
    Ok(ForceTable::assemble(
        grasp,
        wrenches,
        polytope,
        maps,
        d.seeds.into_owned(),
        Duration::from_nanos(d.offline_ns),
    ))
}

// Why a table that loads cannot mislead. The loader takes nothing on trust but two
// numbers it shows and never uses (see the last item):
//
// - the contacts are the ones a grasp file would give (unit normals, orthonormal frames,
//   finite primitive wrenches: [`check_contacts`]), and the primitive wrenches are
//   recomputed from them (eq. 9), the stored copies only compared;
// - every index is in range and every basis inverts its members' matrix, lists incident
//   wrenches, and has the stored vertex as `M_B^{-T} 1`; each vertex satisfies every
//   constraint `w_k·u <= 1` with its incident ones tight ([`Polytope::validate`], then
//   [`check_numbers`] to within [`EXACT`], where a built table sits near 1e-15);
// - the bases of each facet cover it ([`check_triangulation`]): every face of a basis is
//   shared with exactly one other basis of its facet, lying on the other side, or lies in
//   a ridge, in a facet the adjacency lists; and every listed neighbour shares such a
//   ridge. So the facets listed are closed under crossing ridges, hence all of them; the
//   adjacency is the polytope's; and each facet's bases cover it, so some basis of the
//   optimal vertex has `λ >= 0` for any wrench (the walk's exact fallback finds it);
// - the force maps `D_{i,l}` are recomputed from their definition (eq. 11) and compared
//   ([`check_force_maps`]); the recomputed ones are used;
// - a seed's vertex is its basis's vertex ([`check_seeds`]); where a basis's links lead
//   is checked to share the face (a wrong link could only slow the walk: it ends only at
//   `λ >= 0`, which certifies optimality whatever the path, and its step bound ends in
//   the exact fallback);
// - the counts of unmatched faces and ridges are shown by `info` and used by no method;
//   the offline time likewise.
//
// With these, the walk's sigma and forces are an optimal primal–dual pair of eq. 14, the
// paper's walk ends only at the optimal vertex (a linear function's local maximum on a
// polytope's graph is the global one), and eq. 17 scans every vertex.

/// Relative error allowed at load in a basis's inverse, its vertex, and each vertex's
/// slacks (relative to the terms of each product). A built table sits near 1e-15; a table
/// that passes gives sigma to about this relative accuracy.
const EXACT: f64 = 1e-9;

/// The contacts must be what validating their own numbers as a grasp file gives: unit
/// normals and tangents, `t = n × o`, primitive wrenches finite.
fn check_contacts(contacts: &[Contact]) -> std::result::Result<(), String> {
    for (i, c) in contacts.iter().enumerate() {
        let spec = crate::grasp::ContactSpec {
            position: c.position,
            normal: c.normal,
            friction: c.friction,
            max_force: c.max_force,
            tangent: Some(c.tangent),
        };
        let again = crate::grasp::validate_contact(&spec, i + 1, "the table")
            .map_err(|e| format!("contact {}: {e}", i + 1))?;
        let close =
            |a: &[f64; 3], b: &[f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-14);
        if !(close(&again.normal, &c.normal)
            && close(&again.tangent, &c.tangent)
            && close(&again.bitangent, &c.bitangent))
        {
            return Err(format!(
                "contact {}: its frame is not an orthonormal frame of unit normal, tangent and \
                 n × o",
                i + 1
            ));
        }
    }
    Ok(())
}

/// The largest errors of the numbers the online methods use, each relative to the terms
/// that produce it: `M_B^{-1} M_B = I`, `u_B = M_B^{-T} 1` against the stored vertex on
/// the members, and the slacks `1 − w_k·u_l` (negative for none, zero for the incident).
fn check_numbers(p: &Polytope, w: &[Vec6]) -> std::result::Result<(), String> {
    // The whitening enters the answers only as the norm of the certificate's residual;
    // any invertible one gives a norm.
    if crate::linalg::invert6(&p.whitening, 1e-12).is_none() {
        return Err("a whitening that is singular".to_owned());
    }
    let mut worst = (0.0f64, String::new());
    let mut note = |e: f64, what: &dyn Fn() -> String| {
        if e.is_nan() || e > worst.0 {
            worst = (if e.is_nan() { f64::INFINITY } else { e }, what());
        }
    };
    for (i, b) in p.bases.iter().enumerate() {
        let v = &p.vertices[b.facet as usize];
        let mut u = [0.0; 6];
        let mut u_size = [0.0; 6];
        for r in 0..6 {
            let row = b.inverse_row(r);
            for (c, &m) in b.members.iter().enumerate() {
                let wm = &w[m as usize];
                let size: f64 = row.iter().zip(wm).map(|(a, x)| (a * x).abs()).sum();
                let want = if r == c { 1.0 } else { 0.0 };
                note((dot6(&row, wm) - want).abs() / size.max(1.0), &|| {
                    format!("basis {i}: its stored inverse")
                });
            }
            for ((ui, us), x) in u.iter_mut().zip(&mut u_size).zip(row) {
                *ui += x;
                *us += x.abs();
            }
        }
        for &m in &b.members {
            let wm = &w[m as usize];
            let size: f64 = (0..6).map(|c| (u_size[c] * wm[c]).abs()).sum();
            note((dot6(&u, wm) - dot6(v, wm)).abs() / size.max(1.0), &|| {
                format!("basis {i}: its vertex M_B^-T 1 against vertex {}", b.facet)
            });
        }
    }
    for (l, u) in p.vertices.iter().enumerate() {
        let inc = p.incidence.row(l);
        let mut next = 0;
        for (k, wk) in w.iter().enumerate() {
            let size: f64 = u.iter().zip(wk).map(|(a, x)| (a * x).abs()).sum();
            let slack = 1.0 - dot6(u, wk);
            let incident = inc.get(next) == Some(&(k as u32));
            next += incident as usize;
            let e = if incident { slack.abs() } else { -slack };
            note(e / size.max(1.0), &|| {
                format!("vertex {l}: the slack of wrench {k} (1 - w_k·u = {slack:e})")
            });
        }
    }
    if worst.0 > EXACT {
        return Err(format!(
            "{} is off by {:e} (relative), more than {EXACT:e}",
            worst.1, worst.0
        ));
    }
    Ok(())
}

/// The bases of each facet cover it, the adjacency is the ridge relation of the facets,
/// and every basis link leads to a basis with the face it crosses (see the comment above
/// [`EXACT`]).
fn check_triangulation(p: &Polytope, w: &[Vec6]) -> std::result::Result<(), String> {
    let face_of = |b: &Basis, slot: usize| {
        let mut face = [0u32; 5];
        for (f, j) in face.iter_mut().zip((0..6).filter(|&j| j != slot)) {
            *f = b.members[j];
        }
        face
    };
    for (i, b) in p.bases.iter().enumerate() {
        for slot in 0..6 {
            let next = b.neighbour[slot];
            if next == NO_NEIGHBOUR {
                continue;
            }
            let other = &p.bases[next as usize].members;
            if next as usize == i || face_of(b, slot).iter().any(|x| !other.contains(x)) {
                return Err(format!(
                    "basis {i}: its step across the face opposite slot {slot} leads to basis \
                     {next}, which does not have that face"
                ));
            }
        }
    }
    // Faces of one facet's bases: (the five members but one, basis, slot), reused.
    let mut faces: Vec<([u32; 5], u32, u8)> = Vec::new();
    let mut hit = vec![false; p.adjacency.items().len()];
    for l in 0..p.len() {
        let neighbours = p.adjacency.row(l);
        let first = p.adjacency.offsets()[l] as usize;
        faces.clear();
        for i in p.bases_of(l) {
            for slot in 0..6 {
                faces.push((face_of(&p.bases[i], slot), i as u32, slot as u8));
            }
        }
        faces.sort_unstable();
        let mut at = 0;
        while at < faces.len() {
            let (face, b1, s1) = faces[at];
            let mut end = at + 1;
            while end < faces.len() && faces[end].0 == face {
                end += 1;
            }
            match end - at {
                1 => {
                    // A boundary face: in a ridge, shared with a listed neighbour. The
                    // basis across (checked above to have the face) names it; otherwise
                    // every neighbour is tried.
                    let link = p.bases[b1 as usize].neighbour[s1 as usize];
                    let hinted = (link != NO_NEIGHBOUR)
                        .then(|| p.bases[link as usize].facet)
                        .and_then(|g| neighbours.binary_search(&g).ok());
                    let across = hinted.or_else(|| {
                        neighbours.iter().position(|&g| {
                            let inc = p.incidence.row(g as usize);
                            face.iter().all(|x| inc.binary_search(x).is_ok())
                        })
                    });
                    match across {
                        Some(j) => hit[first + j] = true,
                        None => {
                            return Err(format!(
                                "vertex {l}: a face of its basis {b1} is neither shared with \
                                 another of its bases nor in a ridge with a neighbour, so its \
                                 bases may not cover its facet"
                            ));
                        }
                    }
                }
                2 => {
                    // An inner face: the two bases lie on opposite sides of it.
                    let (_, b2, s2) = faces[at + 1];
                    let (x, y) = (&p.bases[b1 as usize], &p.bases[b2 as usize]);
                    let alpha = x.coordinates(&w[y.members[s2 as usize] as usize]);
                    if alpha[s1 as usize].is_nan() || alpha[s1 as usize] >= 0.0 {
                        return Err(format!(
                            "vertex {l}: its bases {b1} and {b2} overlap (they lie on the same \
                             side of a shared face)"
                        ));
                    }
                }
                n => {
                    return Err(format!(
                        "vertex {l}: {n} of its bases share one face, so they overlap"
                    ));
                }
            }
            at = end;
        }
    }
    if let Some(j) = hit.iter().position(|&h| !h) {
        let l = p.adjacency.offsets().partition_point(|&o| o as usize <= j) - 1;
        return Err(format!(
            "vertex {l}: its neighbour {} shares no ridge with it",
            p.adjacency.items()[j]
        ));
    }
    Ok(())
}

/// A seed's vertex is the vertex of its basis.
fn check_seeds(p: &Polytope, seeds: &[Seed]) -> std::result::Result<(), String> {
    for (i, s) in seeds.iter().enumerate() {
        let facet = p.bases[s.basis as usize].facet as usize;
        if s.vertex != p.vertices[facet] {
            return Err(format!(
                "seed {i}: its vertex is not vertex {facet}, of its basis {}",
                s.basis
            ));
        }
    }
    Ok(())
}

/// The force maps recomputed from their definition (eq. 11) and compared with the stored
/// ones (each map's rows to 1e-9 of their size); the recomputed maps are returned.
fn check_force_maps(
    m: usize,
    pw: &crate::grasp::PrimitiveWrenches,
    p: &Polytope,
    stored: &[ForceMap],
) -> std::result::Result<Vec<ForceMap>, String> {
    let maps = crate::force_map::force_maps(m, pw, p).map_err(|e| e.to_string())?;
    for (i, (a, b)) in maps.iter().zip(stored).enumerate() {
        for (ra, rb) in a.iter().zip(b) {
            let size = ra.iter().fold(0.0f64, |s, x| s.max(x.abs()));
            if !ra
                .iter()
                .zip(rb)
                .all(|(x, y)| (x - y).abs() <= 1e-9 * size.max(f64::MIN_POSITIVE))
            {
                return Err(format!(
                    "the force map of contact {} at vertex {} is not D_(i,l) of eq. 11",
                    i % m + 1,
                    i / m
                ));
            }
        }
    }
    Ok(maps)
}

#[cfg(test)]
mod tests {
    //! Forged tables: decoded, one number changed, encoded again with a matching checksum.
    //! Each must be refused with a message, or answer as the unforged table does: sigma
    //! equal to an LP solver's optimum (microlp on the dual, eq. 14) to 1e-9 relative, the
    //! forces balancing the wrench and inside their cones to 1e-9.

    use super::*;
    use crate::methods::MethodKind;
    use crate::solution::Solution;
    use microlp::{ComparisonOp, OptimizationDirection, Problem, SolveOptions};

    fn grasp(name: &str) -> Grasp {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples")
            .join(name);
        Grasp::load(&path).unwrap()
    }

    /// `max w·u` subject to `w_k·u <= 1` by microlp, with each coordinate scaled by the
    /// largest magnitude of the wrenches in it (`w·u` does not change).
    fn lp_sigma(wrenches: &[Vec6], w: &Vec6) -> f64 {
        let s: Vec6 =
            std::array::from_fn(|i| 1.0 / wrenches.iter().map(|x| x[i].abs()).fold(0.0, f64::max));
        let mut lp = Problem::new(OptimizationDirection::Maximize);
        let u: Vec<_> = (0..6)
            .map(|i| lp.add_var(w[i] * s[i], (f64::NEG_INFINITY, f64::INFINITY)))
            .collect();
        for wk in wrenches {
            lp.add_constraint((0..6).map(|i| (u[i], wk[i] * s[i])), ComparisonOp::Le, 1.0);
        }
        let mut o = SolveOptions::default();
        o.tolerances.feasibility = 1e-10;
        lp.solve_with(o)
            .unwrap()
            .into_solution()
            .unwrap()
            .objective()
    }

    fn encode(d: &TableData<'_>) -> Vec<u8> {
        let payload = postcard::to_allocvec(d).unwrap();
        let mut out = MAGIC.to_vec();
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
        out.extend_from_slice(&payload);
        out
    }

    /// The external wrenches the answers are checked on, with the LP's sigma for each:
    /// some of the teapot trajectory, and for every facet of conv{w_k} the wrench at the
    /// centre of its incident wrenches, whose optimal vertex is that facet's (so that a
    /// forged number of any vertex is used by some instant).
    struct Oracle {
        wrenches: Vec<(Vec6, f64)>,
        /// How many of them (from the start) the simplex method is run on.
        for_simplex: usize,
        grasp: Grasp,
    }

    impl Oracle {
        fn new(grasp: &Grasp, table: &ForceTable) -> Oracle {
            let primitive = grasp.primitive_wrenches().wrench;
            let mut w_ext: Vec<Vec6> = crate::trajectory::teapot()
                .iter()
                .step_by(97)
                .map(|s| s.w_ext)
                .collect();
            let for_simplex = w_ext.len();
            for l in 0..table.vertices().len() {
                let inc = table.incident(l);
                let mut c = [0.0; 6];
                for &k in inc {
                    for (ci, x) in c.iter_mut().zip(&primitive[k as usize]) {
                        *ci -= x / inc.len() as f64;
                    }
                }
                w_ext.push(c);
            }
            let wrenches = w_ext
                .into_iter()
                .map(|w| (w, lp_sigma(&primitive, &w.map(|x| -x))))
                .collect();
            Oracle {
                wrenches,
                for_simplex,
                grasp: grasp.clone(),
            }
        }

        /// Every method on every wrench: sigma against the LP, equilibrium and cones
        /// recomputed here from the contacts.
        fn answers_exactly(&self, t: &ForceTable, what: &str) {
            assert_eq!(t.grasp().len(), self.grasp.len(), "{what}");
            for kind in MethodKind::ALL {
                let mut solver = kind.solver(t);
                let mut sol = Solution::new(t);
                let count = if kind == MethodKind::Simplex {
                    self.for_simplex
                } else {
                    self.wrenches.len()
                };
                for (w_ext, sigma) in &self.wrenches[..count] {
                    solver.solve(w_ext, &mut sol).unwrap();
                    let rel = (sol.sigma - sigma).abs() / sigma.abs();
                    assert!(
                        rel <= 1e-9,
                        "{what}, {kind}: sigma {} vs the LP's {sigma}",
                        sol.sigma
                    );
                    let mut total = *w_ext;
                    let mut size = w_ext.iter().map(|x| x.abs()).sum::<f64>();
                    for (f, c) in sol.forces.iter().zip(&self.grasp.contacts) {
                        let wi = c.wrench_of(&f.object);
                        for (a, b) in total.iter_mut().zip(wi) {
                            *a += b;
                            size += b.abs();
                        }
                        let local = [
                            dot3(&f.object, &c.normal),
                            dot3(&f.object, &c.tangent),
                            dot3(&f.object, &c.bitangent),
                        ];
                        for (a, b) in local.iter().zip(&f.local) {
                            assert!((a - b).abs() <= 1e-9 * c.max_force, "{what}, {kind}");
                        }
                    }
                    // Forces then moments, each against its own size.
                    let off = total.iter().map(|x| x.abs()).sum::<f64>() / size;
                    assert!(
                        off <= 1e-9,
                        "{what}, {kind}: {off:e} of the wrench unbalanced"
                    );
                    if kind != MethodKind::Paper && kind != MethodKind::AllVertices {
                        let (v, i) = sol.cone_violation(t);
                        assert!(
                            v <= 1e-9,
                            "{what}, {kind}: contact {i} outside its cone by {v:e}"
                        );
                    }
                }
            }
        }
    }

    use crate::linalg::dot3;

    fn nudge(x: &mut f64, rel: f64) {
        *x = if *x == 0.0 { rel } else { *x * (1.0 + rel) };
    }

    type Forge = fn(&mut TableData<'_>, usize, f64);

    /// Each family of fields, forged at position `at` (taken modulo its length) by `rel`
    /// (a relative change for numbers; for indices, a change of one).
    fn forgeries() -> Vec<(&'static str, Forge)> {
        fn pick<T>(v: &[T], at: usize) -> usize {
            at % v.len()
        }
        fn step(x: &mut u32, rel: f64) {
            *x = if rel > 0.5e-6 {
                x.wrapping_add(1)
            } else {
                x.wrapping_sub(1)
            };
        }
        vec![
            ("friction_sides", |d, _, rel| {
                step(&mut d.friction_sides, rel)
            }),
            ("contact position", |d, at, rel| {
                let c = d.contacts.to_mut();
                let i = pick(c, at);
                nudge(&mut c[i].position[at % 3], rel)
            }),
            ("contact normal", |d, at, rel| {
                let c = d.contacts.to_mut();
                let i = pick(c, at);
                nudge(&mut c[i].normal[at % 3], rel)
            }),
            ("contact tangent", |d, at, rel| {
                let c = d.contacts.to_mut();
                let i = pick(c, at);
                nudge(&mut c[i].tangent[at % 3], rel)
            }),
            ("contact bitangent", |d, at, rel| {
                let c = d.contacts.to_mut();
                let i = pick(c, at);
                nudge(&mut c[i].bitangent[at % 3], rel)
            }),
            ("contact friction", |d, at, rel| {
                let c = d.contacts.to_mut();
                let i = pick(c, at);
                nudge(&mut c[i].friction, rel)
            }),
            ("contact max_force", |d, at, rel| {
                let c = d.contacts.to_mut();
                let i = pick(c, at);
                nudge(&mut c[i].max_force, rel)
            }),
            ("primitive wrench", |d, at, rel| {
                let w = d.wrench.to_mut();
                let i = pick(w, at);
                nudge(&mut w[i][at % 6], rel)
            }),
            ("local edge", |d, at, rel| {
                let w = d.local.to_mut();
                let i = pick(w, at);
                nudge(&mut w[i][at % 3], rel)
            }),
            ("object edge", |d, at, rel| {
                let w = d.object.to_mut();
                let i = pick(w, at);
                nudge(&mut w[i][at % 3], rel)
            }),
            ("whitening", |d, at, rel| {
                nudge(&mut d.whitening[at % 6][at / 6 % 6], rel)
            }),
            ("whitened wrench", |d, at, rel| {
                let w = d.internal.to_mut();
                let i = pick(w, at);
                nudge(&mut w[i][at % 6], rel)
            }),
            ("vertex coordinate", |d, at, rel| {
                let v = d.vertices.to_mut();
                let i = pick(v, at);
                nudge(&mut v[i][at % 6], rel)
            }),
            ("incidence", |d, at, rel| {
                let v = d.incidence.1.to_mut();
                let i = pick(v, at);
                step(&mut v[i], rel)
            }),
            ("incidence offsets", |d, at, rel| {
                let v = d.incidence.0.to_mut();
                let i = pick(v, at);
                step(&mut v[i], rel)
            }),
            ("adjacency", |d, at, rel| {
                let v = d.adjacency.1.to_mut();
                let i = pick(v, at);
                step(&mut v[i], rel)
            }),
            ("adjacency dropped", |d, at, _| {
                // One neighbour fewer for one vertex, the rows after it moved up.
                let (offsets, items) = (d.adjacency.0.to_mut(), d.adjacency.1.to_mut());
                let i = pick(items, at);
                items.remove(i);
                for o in offsets.iter_mut().filter(|o| **o as usize > i) {
                    *o -= 1;
                }
            }),
            ("facet bases", |d, at, rel| {
                let v = d.facet_bases.to_mut();
                let i = pick(v, at);
                step(&mut v[i][at % 2], rel)
            }),
            ("unmatched", |d, _, rel| {
                if rel > 0.5e-6 {
                    d.unmatched.0 += 1
                } else {
                    d.unmatched.1 += 1
                }
            }),
            ("basis inverse", |d, at, rel| {
                let b = d.bases.to_mut();
                let i = pick(b, at);
                nudge(&mut b[i].columns[at % 6][at / 6 % 6], rel)
            }),
            ("basis neighbour", |d, at, rel| {
                let b = d.bases.to_mut();
                let i = pick(b, at);
                step(&mut b[i].neighbour[at % 6], rel)
            }),
            ("basis member", |d, at, rel| {
                let b = d.bases.to_mut();
                let i = pick(b, at);
                step(&mut b[i].members[at % 6], rel)
            }),
            ("basis facet", |d, at, rel| {
                let b = d.bases.to_mut();
                let i = pick(b, at);
                step(&mut b[i].facet, rel)
            }),
            ("basis dropped", |d, at, _| {
                // A facet with several bases loses its last one; indices past it move down.
                let fb = d.facet_bases.to_mut();
                let Some(l) = (0..fb.len())
                    .map(|j| (j + at) % fb.len())
                    .find(|&j| fb[j][1] > 1)
                else {
                    return;
                };
                let gone = fb[l][0] + fb[l][1] - 1;
                fb[l][1] -= 1;
                for f in fb.iter_mut().filter(|f| f[0] > gone) {
                    f[0] -= 1;
                }
                let bases = d.bases.to_mut();
                bases.remove(gone as usize);
                for b in bases.iter_mut() {
                    for x in b.neighbour.iter_mut() {
                        if *x == gone {
                            *x = NO_NEIGHBOUR;
                        } else if *x != NO_NEIGHBOUR && *x > gone {
                            *x -= 1;
                        }
                    }
                }
                let dropped_links = bases
                    .iter()
                    .flat_map(|b| b.neighbour)
                    .filter(|&x| x == NO_NEIGHBOUR)
                    .count();
                d.unmatched.0 = dropped_links as u64;
                for s in d.seeds.to_mut().iter_mut() {
                    if s.basis >= gone && s.basis > 0 {
                        s.basis -= 1;
                    }
                }
            }),
            ("force map", |d, at, rel| {
                let f = d.force_maps.to_mut();
                let i = pick(f, at);
                nudge(&mut f[i][at % 3][at / 3 % 6], rel)
            }),
            ("seed vertex", |d, at, rel| {
                let s = d.seeds.to_mut();
                let i = pick(s, at);
                nudge(&mut s[i].vertex[at % 6], rel)
            }),
            ("seed basis", |d, at, rel| {
                let s = d.seeds.to_mut();
                let i = pick(s, at);
                step(&mut s[i].basis, rel)
            }),
            ("offline time", |d, _, _| {
                d.offline_ns = d.offline_ns.wrapping_mul(3)
            }),
        ]
    }

    /// A table assembled without the loader's checks, as a defeated build could leave it.
    fn unchecked(d: TableData<'_>) -> ForceTable {
        let grasp = Grasp {
            contacts: d.contacts.into_owned(),
            friction_sides: d.friction_sides as usize,
        };
        let wrenches = grasp.primitive_wrenches();
        let polytope = Polytope {
            whitening: d.whitening,
            internal: d.internal.into_owned(),
            vertices: d.vertices.into_owned(),
            incidence: Csr::from_parts(d.incidence.0.into_owned(), d.incidence.1.into_owned())
                .unwrap(),
            adjacency: Csr::from_parts(d.adjacency.0.into_owned(), d.adjacency.1.into_owned())
                .unwrap(),
            bases: d.bases.into_owned(),
            facet_bases: d.facet_bases.into_owned(),
            unmatched_faces: 0,
            unmatched_ridges: 0,
        };
        ForceTable::assemble(
            grasp,
            wrenches,
            polytope,
            d.force_maps.into_owned(),
            d.seeds.into_owned(),
            Duration::ZERO,
        )
    }

    #[test]
    fn the_walk_refuses_an_answer_from_a_facet_its_bases_do_not_cover() {
        let grasp = grasp("teapot_a.toml");
        let built = ForceTable::build(&grasp).unwrap();
        let good = built.to_bytes();
        let oracle = Oracle::new(&grasp, &built);
        let drop_basis = forgeries()
            .into_iter()
            .find(|(name, _)| *name == "basis dropped")
            .unwrap()
            .1;
        let primitive = grasp.primitive_wrenches().wrench;
        let (mut refused, mut exact) = (0, 0);
        for at in [0, 100, 500] {
            let mut d: TableData<'_> = postcard::from_bytes(&good[HEADER..]).unwrap();
            // The basis the forgery drops, and a wrench at the centre of its members: inside
            // its simplex, which no other basis covers.
            let fb = &d.facet_bases;
            let l = (0..fb.len())
                .map(|j| (j + at) % fb.len())
                .find(|&j| fb[j][1] > 1)
                .unwrap();
            let gone = (fb[l][0] + fb[l][1] - 1) as usize;
            let mut centre = [0.0; 6];
            for &k in &d.bases[gone].members {
                for (c, x) in centre.iter_mut().zip(&primitive[k as usize]) {
                    *c -= x / 6.0;
                }
            }
            let mut wrenches = oracle.wrenches.clone();
            wrenches.push((centre, lp_sigma(&primitive, &centre.map(|x| -x))));
            drop_basis(&mut d, at, 0.0);
            // The loader refuses it.
            assert!(ForceTable::from_bytes(&encode(&d), "x").is_err());
            let t = unchecked(d);
            let mut solver = crate::Solver::new(&t);
            let mut sol = Solution::new(&t);
            for (w_ext, sigma) in &wrenches {
                // Every instant by the exact fallback, as after an unmatched face.
                solver.set_max_steps(0);
                solver.reset_warm_start();
                match solver.solve(w_ext, &mut sol) {
                    Ok(()) => {
                        // An answer of the walk is optimal with a certificate that holds.
                        let (v, _) = sol.cone_violation(&t);
                        let rel = (sol.sigma - sigma).abs() / sigma.abs();
                        let certified =
                            crate::Certificate::of(&t, w_ext, &sol).is_some_and(|c| c.holds(1e-9));
                        assert!(
                            rel <= 1e-9 && v <= 1e-9 && certified,
                            "a wrong answer: sigma off by {rel:e}, cones by {v:e}, \
                             certificate {certified}"
                        );
                        exact += 1;
                    }
                    Err(crate::Error::Inaccurate { method: "walk", .. }) => refused += 1,
                    Err(e) => panic!("{e}"),
                }
            }
        }
        assert!(refused > 0 && exact > 0, "{refused} refused, {exact} exact");
    }

    #[test]
    fn every_forged_field_is_refused_or_changes_no_answer() {
        forge_and_check(
            "teapot_a.toml",
            &[0, 7, 400, 1001, 12345],
            &[1e-2, 1e-6, 1e-10, 1e-14],
        );
    }

    #[test]
    fn every_forged_field_of_grasp_b_is_refused_or_changes_no_answer() {
        forge_and_check("teapot_b.toml", &[3, 999], &[1e-3, 1e-9]);
    }

    fn forge_and_check(name: &str, positions: &[usize], changes: &[f64]) {
        let grasp = grasp(name);
        let built = ForceTable::build(&grasp).unwrap();
        let good = built.to_bytes();
        let oracle = Oracle::new(&grasp, &built);
        oracle.answers_exactly(&ForceTable::from_bytes(&good, "t").unwrap(), "unforged");
        let (mut refused, mut loaded) = (0, 0);
        for (family, forge) in forgeries() {
            for &at in positions {
                for &rel in changes {
                    let mut d: TableData<'_> = postcard::from_bytes(&good[HEADER..]).unwrap();
                    forge(&mut d, at, rel);
                    let what = format!("{name}: {family} forged at {at} by {rel:e}");
                    match ForceTable::from_bytes(&encode(&d), "forged.gft") {
                        Err(e) => {
                            let e = e.to_string();
                            assert!(e.starts_with("forged.gft: the table file "), "{what}: {e}");
                            refused += 1;
                        }
                        Ok(t) => {
                            oracle.answers_exactly(&t, &what);
                            loaded += 1;
                        }
                    }
                }
            }
        }
        assert!(
            refused > 0 && loaded > 0,
            "{refused} refused, {loaded} loaded"
        );
    }
}
