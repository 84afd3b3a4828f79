//! The loader's checks of a decoded table: its contacts and primitive wrenches, its
//! whitening, its bases and vertices to within [`EXACT`], the cover of each facet by its
//! bases and the adjacency, its seeds, and its force maps.

use super::{TableData, contacts};
use crate::csr::Csr;
use crate::grasp::Grasp;
use crate::linalg::{Vec6, dot6};
use crate::polytope::{Basis, NO_NEIGHBOUR, Polytope};
use crate::table::{ForceMap, ForceTable, Seed};
use alloc::borrow::ToOwned;
use alloc::format;
use alloc::string::String;
use alloc::string::ToString;
use alloc::vec;
use alloc::vec::Vec;
use core::time::Duration;

fn finite<'a>(mut xs: impl Iterator<Item = &'a f64>) -> bool {
    xs.all(|x| x.is_finite())
}

/// Checks every invariant the online methods rely on, then builds the table: the contacts
/// are valid and their primitive wrenches are the stored ones, the polytope passes
/// [`Polytope::validate`] against them, and every other index and number is in range.
pub(super) fn assemble(d: TableData<'_>) -> core::result::Result<ForceTable, String> {
    let n = d.friction_sides as usize;
    let m = d.contacts.len();
    if n < 3 || m == 0 {
        return Err(format!("{m} contacts with {n} cone sides"));
    }
    let grasp = Grasp::from_checked(contacts::checked(&d.contacts)?, n, d.cone_approximation);
    if grasp.wrench_count() > crate::grasp::MAX_WRENCHES {
        return Err("too many primitive wrenches".to_owned());
    }
    let wrenches = grasp.primitive_wrenches();
    let same = |a: &[f64], b: &[f64]| {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-12 * (1.0 + y.abs()))
    };
    if !(same(d.wrench.as_flattened(), wrenches.wrench.as_flattened())
        && same(d.local.as_flattened(), wrenches.local.as_flattened())
        && same(d.object.as_flattened(), wrenches.object.as_flattened())
        && same(&d.torsion, &wrenches.torsion))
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
    let maps = check_force_maps(&grasp, &wrenches, &polytope, &d.force_maps)?;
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
//   finite primitive wrenches: `contacts::checked`), and the primitive wrenches are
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

/// The largest errors of the numbers the online methods use, each relative to the terms
/// that produce it: `M_B^{-1} M_B = I`, `u_B = M_B^{-T} 1` against the stored vertex on
/// the members, and the slacks `1 − w_k·u_l` (negative for none, zero for the incident).
fn check_numbers(p: &Polytope, w: &[Vec6]) -> core::result::Result<(), String> {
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
fn check_triangulation(p: &Polytope, w: &[Vec6]) -> core::result::Result<(), String> {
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
fn check_seeds(p: &Polytope, seeds: &[Seed]) -> core::result::Result<(), String> {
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
    grasp: &crate::grasp::Grasp,
    pw: &crate::grasp::PrimitiveWrenches,
    p: &Polytope,
    stored: &[ForceMap],
) -> core::result::Result<Vec<ForceMap>, String> {
    let m = grasp.len();
    let maps = crate::force_map::force_maps(grasp, pw, p).map_err(|e| e.to_string())?;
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
