//! Gift wrapping in the dual: every vertex of `W_c^*`, its incidence set, its
//! neighbours across ridges, and its simplicial bases.
//!
//! This replaces the 6-subset search of Section IV-A (Propositions 2 and 3) by pivoting.
//! From a vertex `u` with incident wrenches `W_{l,1}`, each ridge of its facet is the face
//! of a basis `B` opposite one member `b_j`; moving from `u` along the edge
//! `d = −M_B^{-T} e_j`, which keeps the other five constraints tight, the first wrench to
//! become tight (the ratio test) is the sixth wrench of the neighbouring vertex
//! (Proposition 3). Vertices are identified by their incidence sets, which are computed
//! geometrically from the slacks `1 − w_k·u` with a tolerance, never by the basis that
//! reached them. Inverses follow the pivots in product form (see [`Factored::pivot_into`]).

use super::NO_NEIGHBOUR;
use super::basis::{Cell, Factored, Wear, basis_of_cell};
use super::scan::{Columns, key_is_exact, set_key};
use super::start::{Start, first_vertex};
use super::triangulate::{BOUNDARY, FacetTriangulation};
use super::whiten::whitening;
use super::{BuildError, Limits, Polytope, Progress, Tolerances};
use crate::alloc::{try_collect, try_filled, try_grow, try_grow_map};
use crate::csr::Csr;
use crate::linalg::{Mat6, Vec6, invert6, mat_t_vec6, mat_vec6, norm6};
use rustc_hash::FxHashMap;
use std::collections::hash_map::Entry;

/// The incidence tolerance relative to `|w_k||u|` (where it exceeds the absolute one):
/// about 1e3 times the rounding of the inner product `w_k·u` in the slack `1 − w_k·u`.
const RELATIVE: f64 = 1e-13;

/// Builds the polar polytope of `wrenches` (user units), reporting progress about every
/// thousand vertices; `weight[k] > 0` rescales wrench `k` for the whitening and its rank
/// test only.
///
/// The whitening `Φ` and the rank test are computed on the wrenches `weight[k] w_k`
/// (the contact's `1 / f_i^U`): positive scaling of the wrenches changes neither the rank
/// nor the cone they span, so neither force closure (the origin inside conv{w_k}) nor the
/// choice of `Φ` depends on force bounds of very different sizes. `careful` adds checks
/// of the triangulation's invariants, for near-degenerate grasps.
pub(crate) fn build_with_progress(
    wrenches: &[Vec6],
    weight: &[f64],
    tol: &Tolerances,
    limits: &Limits,
    careful: bool,
    progress: &mut dyn FnMut(Progress),
) -> Result<Polytope, BuildError> {
    let mode = Mode {
        careful,
        lean: false,
    };
    hull(
        wrenches,
        weight,
        tol,
        limits,
        mode,
        progress,
        |wrap, phi, internal| wrap.finish(phi, internal),
    )
}

/// The vertices of the polar polytope of `wrenches` alone, in the user's units and in the
/// order [`build_with_progress`] finds them: the same pivoting, without the bases' links, the adjacency
/// or the bases in the online walk's layout.
pub(crate) fn vertices(
    wrenches: &[Vec6],
    weight: &[f64],
    tol: &Tolerances,
    limits: &Limits,
) -> Result<Vec<Vec6>, BuildError> {
    let mode = Mode {
        careful: false,
        lean: true,
    };
    hull(
        wrenches,
        weight,
        tol,
        limits,
        mode,
        &mut |_| {},
        |wrap, phi, _| {
            let n = wrap.vertices.len();
            try_collect(n, wrap.vertices.iter().map(|u| mat_t_vec6(&phi, u)))
                .map_err(BuildError::OutOfMemory)
        },
    )
}

/// What a wrap records beyond the vertices.
#[derive(Debug, Clone, Copy)]
struct Mode {
    /// Check the triangulation's invariants (near-degenerate grasps).
    careful: bool,
    /// Vertices and incidence sets only: no links between bases, no edges.
    lean: bool,
}

/// Whitens `wrenches`, finds a first vertex and wraps the polytope; `finish` makes the
/// result from the finished wrap, the whitening `Φ` and the whitened wrenches.
fn hull<T>(
    wrenches: &[Vec6],
    weight: &[f64],
    tol: &Tolerances,
    limits: &Limits,
    mode: Mode,
    progress: &mut dyn FnMut(Progress),
    finish: impl FnOnce(Wrap<'_>, Mat6, Vec<Vec6>) -> Result<T, BuildError>,
) -> Result<T, BuildError> {
    let scaled: Vec<Vec6> = wrenches
        .iter()
        .zip(weight.iter().chain(std::iter::repeat(&1.0)))
        .map(|(w, &s)| w.map(|x| x * s))
        .collect();
    if wrenches.len() < 7 {
        return Err(BuildError::RankDeficient {
            direction: rank_deficient_direction(&scaled),
        });
    }
    let phi = whitening(&scaled).map_err(|direction| BuildError::RankDeficient { direction })?;
    let phi_inv = invert6(&phi, 1e-14)
        .ok_or_else(|| BuildError::Numerical("the whitening transform is singular".into()))?;
    let internal: Vec<Vec6> = wrenches.iter().map(|w| mat_vec6(&phi, w)).collect();
    // An internal direction d as the external wrench to resist, in user units and of
    // unit length: −Φ^{-1} d.
    let external = |d: &Vec6| {
        let ext = mat_vec6(&phi_inv, d).map(|x| -x);
        let n = norm6(&ext);
        ext.map(|x| x / n)
    };
    let unbounded = |d: Vec6| {
        // Internal dual direction d: g = Φᵀ d in user units; the unresisted external
        // wrench is −Φ^{-1} d (then g·w_ext = −|d|² < 0 while every producible w has
        // g·w <= 0).
        let g = mat_t_vec6(&phi, &d);
        let gn = norm6(&g);
        BuildError::Unbounded {
            direction: g.map(|x| x / gn),
            unresisted: external(&d),
        }
    };
    // Internal direction u of a facet too near the origin: the hand wrench Φ^{-1} u is the
    // hardest to make, and the external wrench to resist is its opposite.
    let fix = |e: BuildError| match e {
        BuildError::NearBoundary {
            margin,
            unresisted,
            incident,
        } => BuildError::NearBoundary {
            margin,
            unresisted: external(&unresisted),
            incident,
        },
        other => other,
    };
    let first = match first_vertex(&internal, tol.ray) {
        Start::Vertex(b) => {
            let mut m = b;
            m.sort_unstable();
            m
        }
        Start::Recession(d) => return Err(unbounded(d)),
    };
    let mut wrap = Wrap::new(&internal, *tol, *limits, mode)?;
    let entry = Factored::direct(first, &internal, tol.pivot)
        .ok_or_else(|| BuildError::Numerical("the first vertex is singular".into()))?;
    wrap.first_facet(entry).map_err(fix)?;
    wrap.run(progress).map_err(|e| match e {
        Failure::Recession(d) => unbounded(d),
        Failure::Build(b) => fix(b),
    })?;
    let copy = internal.clone();
    finish(wrap, phi, copy)
}

/// For fewer than seven wrenches the origin cannot be interior; report a direction
/// orthogonal to as many as possible (any unit vector if none is found quickly).
fn rank_deficient_direction(wrenches: &[Vec6]) -> Vec6 {
    match whitening(wrenches) {
        Err(d) => d,
        Ok(_) => [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    }
}

enum Failure {
    Recession(Vec6),
    Build(BuildError),
}

impl From<BuildError> for Failure {
    fn from(b: BuildError) -> Self {
        Failure::Build(b)
    }
}

struct Wrap<'a> {
    w: &'a [Vec6],
    columns: Columns,
    norms: Vec<f64>,
    /// `1 / |w_k|`, or 0 for the wrenches of the facet being processed.
    weight: Vec<f64>,
    tol: Tolerances,
    limits: Limits,
    vertices: Vec<Vec6>,
    incidence: Csr,

    facet_map: FxHashMap<u128, u32>,
    /// The vertices whose incidence sets' fingerprints (sets of more than ten wrenches)
    /// equal that of an earlier vertex in `facet_map`: told apart by their sets.
    collisions: FxHashMap<u128, Vec<u32>>,
    ridge_map: FxHashMap<u128, u32>,
    face_map: FxHashMap<u128, (u32, u8)>,
    /// The basis that reached each degenerate vertex not yet split.
    entry_bases: FxHashMap<u32, Factored>,
    /// The bases found so far, with the inverses in whitened coordinates.
    cells: Vec<Cell>,
    /// `(first, count)` of each vertex's bases, which are contiguous in `cells`: a
    /// simplicial vertex's one basis is stored when the vertex is found, a degenerate
    /// vertex's when it is split.
    facet_bases: Vec<[u32; 2]>,
    edges: Vec<(u32, u32)>,
    stamp: Vec<u32>,
    slack: Vec<f64>,
    rate: Vec<f64>,
    /// K ones: the slacks `1 − w_k·u` are `tight(ones, w·u, 1)`.
    ones: Vec<f64>,
    /// `|u|` of the vertex being processed.
    reach: f64,
    /// Check the triangulation's invariants.
    careful: bool,
    /// Skip what only the online methods read (see [`Mode::lean`]).
    lean: bool,
    /// The last tight scan left out a wrench within [`NEAR`](super::scan::NEAR) tolerances of tight.
    ambiguous: bool,
    scratch: Vec<u32>,
    /// The basis a ratio test pivots to.
    next: Factored,
    triangulation: FacetTriangulation,
    inconsistent: usize,
}

impl<'a> Wrap<'a> {
    fn new(w: &'a [Vec6], tol: Tolerances, limits: Limits, mode: Mode) -> Result<Self, BuildError> {
        // Capacity for a typical polytope (fewer than K² vertices) so that the arrays rarely
        // grow; reserving touches no memory, but counts against an address-space limit,
        // so it is asked for without aborting.
        let guess = (w.len() * w.len()).clamp(64, limits.max_vertices.max(64));
        let mut wrap = Wrap {
            w,
            columns: Columns::new(w),
            norms: w.iter().map(norm6).collect(),
            weight: w
                .iter()
                .map(|wk| 1.0 / norm6(wk).max(f64::MIN_POSITIVE))
                .collect(),
            tol,
            limits,
            vertices: Vec::new(),
            incidence: Csr::with_capacity(0, 0),
            facet_map: FxHashMap::default(),
            collisions: FxHashMap::default(),
            ridge_map: FxHashMap::default(),
            face_map: FxHashMap::default(),
            entry_bases: FxHashMap::default(),
            cells: Vec::new(),
            facet_bases: Vec::new(),
            edges: Vec::new(),
            stamp: vec![0; w.len()],
            slack: vec![0.0; w.len()],
            rate: vec![0.0; w.len()],
            ones: vec![1.0; w.len()],
            reach: 0.0,
            careful: mode.careful,
            lean: mode.lean,
            ambiguous: false,
            scratch: Vec::new(),
            next: Factored {
                members: [0; 6],
                inverse: [[0.0; 6]; 6],
                wear: Wear::FRESH,
            },
            triangulation: FacetTriangulation::default(),
            inconsistent: 0,
        };
        wrap.reserve(guess).map_err(BuildError::OutOfMemory)?;
        Ok(wrap)
    }

    /// Capacity for `vertices` vertices (a lean wrap links no faces and records no edges),
    /// or the bytes the system refused.
    fn reserve(&mut self, vertices: usize) -> Result<(), usize> {
        let lean = self.lean;
        try_grow(&mut self.vertices, vertices)?;
        self.incidence.try_reserve(vertices, 7 * vertices)?;
        try_grow_map(&mut self.facet_map, vertices)?;
        try_grow_map(&mut self.ridge_map, vertices / 2)?;
        try_grow_map(&mut self.face_map, if lean { 0 } else { vertices / 2 })?;
        try_grow(&mut self.cells, 2 * vertices)?;
        try_grow(&mut self.facet_bases, vertices)?;
        try_grow(&mut self.edges, if lean { 0 } else { 4 * vertices })
    }

    /// The first vertex: its incidence set from its own slacks.
    fn first_facet(&mut self, entry: Factored) -> Result<u32, BuildError> {
        let u = entry.vertex();
        self.columns.dots(&u, &mut self.slack);
        for s in self.slack.iter_mut() {
            *s = 1.0 - *s;
        }
        self.rate.fill(0.0);
        let (_, worst) = self.tight_after(0.0, 0, norm6(&u));
        if worst < 0.0 {
            return Err(BuildError::Numerical(
                "the first vertex is infeasible".into(),
            ));
        }
        self.next = entry;
        self.facet_found(u, false)
    }

    /// The vertex `u` whose incidence set is in `self.scratch`: found, or added with the
    /// basis that reached it (`self.next`).
    /// `fresh` when the set is known not to be found yet.
    fn facet_found(&mut self, u: Vec6, fresh: bool) -> Result<u32, BuildError> {
        let key = facet_key(&self.scratch);
        if !fresh && let Some(id) = self.known(key) {
            return Ok(id);
        }
        if self.vertices.len() >= self.limits.max_vertices {
            return Err(BuildError::TooManyVertices(self.limits.max_vertices));
        }
        let reach = norm6(&u);
        if reach * self.tol.margin > 1.0 {
            // The facet w·u = 1 lies 1/|u| from the origin.
            return Err(BuildError::NearBoundary {
                margin: 1.0 / reach,
                unresisted: u.map(|x| x / reach),
                incident: self.scratch.clone(),
            });
        }
        // Room for the vertex and its first basis, asked for without aborting.
        try_grow(&mut self.vertices, 1)
            .and_then(|()| self.incidence.try_reserve(1, self.scratch.len()))
            .and_then(|()| try_grow_map(&mut self.facet_map, 1))
            .and_then(|()| try_grow_map(&mut self.entry_bases, 1))
            .and_then(|()| try_grow(&mut self.facet_bases, 1))
            .and_then(|()| try_grow(&mut self.cells, 1))
            .map_err(BuildError::OutOfMemory)?;
        let id = self.vertices.len() as u32;
        self.vertices.push(u);
        self.incidence.push_row(&self.scratch);
        match self.facet_map.entry(key) {
            Entry::Vacant(slot) => {
                slot.insert(id);
            }
            Entry::Occupied(_) => self.collisions.entry(key).or_default().push(id),
        }
        if self.scratch.len() == 6 {
            if self.next.members[..] != self.scratch[..] {
                return Err(BuildError::Numerical(format!(
                    "the basis {:?} that reached a vertex is not its incidence set {:?}",
                    self.next.members, self.scratch
                )));
            }
            self.facet_bases.push([self.cells.len() as u32, 1]);
            let next = self.next;
            self.push_basis(&next, [NO_NEIGHBOUR; 6], id as usize);
        } else {
            self.facet_bases.push([0, 0]);
            self.entry_bases.insert(id, self.next);
        }
        Ok(id)
    }

    /// The vertex whose incidence set is in `self.scratch` (of key `key`), if found.
    fn known(&self, key: u128) -> Option<u32> {
        self.find(key, &self.scratch)
    }

    /// The vertex whose incidence set is `set` (ascending, of key `key`), if found. A
    /// fingerprint that matches another set is resolved by comparing the sets.
    fn find(&self, key: u128, set: &[u32]) -> Option<u32> {
        let &id = self.facet_map.get(&key)?;
        if key_is_exact(set) || self.incidence.row(id as usize) == set {
            return Some(id);
        }
        self.collisions
            .get(&key)?
            .iter()
            .copied()
            .find(|&other| self.incidence.row(other as usize) == set)
    }

    fn run(&mut self, progress: &mut dyn FnMut(Progress)) -> Result<(), Failure> {
        let mut f = 0usize;
        let mut points = Vec::new();
        let mut ridges: Vec<(u128, u32, u8)> = Vec::new();
        while f < self.vertices.len() {
            if f.is_multiple_of(1024) {
                progress(Progress {
                    processed: f,
                    found: self.vertices.len(),
                });
            }
            points.clear();
            points.extend_from_slice(self.incidence.row(f));
            for &k in &points {
                self.stamp[k as usize] = f as u32 + 1;
                self.weight[k as usize] = 0.0;
            }
            let u = self.vertices[f];
            self.reach = norm6(&u);
            self.columns.dots(&u, &mut self.slack);
            for s in self.slack.iter_mut() {
                *s = 1.0 - *s;
            }
            if points.len() == 6 {
                // A simplicial vertex: its basis is stored, and each face is a ridge.
                let base = self.facet_bases[f][0];
                for slot in 0..6u8 {
                    // A face linked already was wrapped from the other side, which linked
                    // it directly and left the ridge out of the ridge map.
                    if self.cells[base as usize].neighbour[slot as usize] != NO_NEIGHBOUR {
                        continue;
                    }
                    let face = face_of(&self.cells[base as usize].basis.members, slot as usize);
                    let key = set_key(&face);
                    // A ridge the other side has wrapped without a direct link.
                    if self.ridge_map.remove(&key).is_some() {
                        continue;
                    }
                    let (g, entering) = self.across(f, base, slot as usize)?;
                    let direct = self.link_direct(base, slot, g, entering);
                    if !direct && !self.lean {
                        self.match_face(base, slot)?;
                    }
                    self.wrapped(f, key, g, direct)?;
                }
            } else {
                let base = self.cells.len() as u32;
                let mut tri = std::mem::take(&mut self.triangulation);
                let entry = self.entry_bases.remove(&(f as u32));
                tri.split(
                    &points,
                    entry.as_ref(),
                    self.w,
                    &self.norms,
                    self.tol.zero,
                    self.tol.pivot,
                    self.careful,
                )
                .map_err(BuildError::Numerical)?;
                try_grow(&mut self.cells, tri.bases.len()).map_err(BuildError::OutOfMemory)?;
                for lb in &tri.bases {
                    let nb = lb.neighbour.map(|n| {
                        if n == BOUNDARY {
                            NO_NEIGHBOUR
                        } else {
                            base + n
                        }
                    });
                    self.push_basis(&lb.basis, nb, f);
                }
                self.facet_bases[f] = [base, tri.bases.len() as u32];
                ridges.clear();
                ridges.extend(
                    tri.boundary
                        .iter()
                        .map(|bf| (bf.ridge, base + bf.basis, bf.slot)),
                );
                self.triangulation = tri;
                ridges.sort_unstable_by_key(|r| r.0);
                let mut i = 0;
                while i < ridges.len() {
                    let key = ridges[i].0;
                    let end = i + ridges[i..].iter().take_while(|r| r.0 == key).count();
                    let mut pair_through_map = true;
                    if self.ridge_map.remove(&key).is_none() {
                        let (_, basis, slot) = ridges[i];
                        let (g, entering) = self.across(f, basis, slot as usize)?;
                        let direct = end - i == 1 && self.link_direct(basis, slot, g, entering);
                        pair_through_map = !direct;
                        self.wrapped(f, key, g, direct)?;
                    }
                    if pair_through_map && !self.lean {
                        for &(_, basis, slot) in &ridges[i..end] {
                            self.match_face(basis, slot)?;
                        }
                    }
                    i = end;
                }
            }
            for &k in &points {
                self.weight[k as usize] = 1.0 / self.norms[k as usize].max(f64::MIN_POSITIVE);
            }
            f += 1;
        }
        progress(Progress {
            processed: f,
            found: f,
        });
        Ok(())
    }

    /// Records the edge found by wrapping ridge `key` of vertex `f` to vertex `g`. Unless
    /// the ridge's faces were linked `direct`ly (`g` is simplicial and sees it linked), the
    /// ridge goes to the ridge map, where `g` finds it wrapped.
    fn wrapped(&mut self, f: usize, key: u128, g: u32, direct: bool) -> Result<(), BuildError> {
        if (g as usize) <= f {
            self.inconsistent += 1;
        }
        if !self.lean {
            try_grow(&mut self.edges, 1).map_err(BuildError::OutOfMemory)?;
            self.edges.push((f as u32, g));
        }
        if !direct {
            try_grow_map(&mut self.ridge_map, 1).map_err(BuildError::OutOfMemory)?;
            self.ridge_map.insert(key, g);
        }
        Ok(())
    }

    /// Links face `slot` of `basis` to the basis across it on vertex `g`, reached by
    /// pivoting in `entering`, when `g` is simplicial (its one basis is stored); false
    /// otherwise (the face then goes through the face map, where `g`'s split finds it).
    fn link_direct(&mut self, basis: u32, slot: u8, g: u32, entering: u32) -> bool {
        let [first, count] = self.facet_bases[g as usize];
        if count != 1 || self.incidence.row(g as usize).len() != 6 {
            return false;
        }
        let Some(other_slot) = self.cells[first as usize]
            .basis
            .members
            .iter()
            .position(|&m| m == entering)
        else {
            return false;
        };
        if self.cells[basis as usize].neighbour[slot as usize] != NO_NEIGHBOUR
            || self.cells[first as usize].neighbour[other_slot] != NO_NEIGHBOUR
        {
            // Linked already: the facets on either side disagree about this face (a
            // numerically degenerate grasp). It goes to the face map and, unmatched
            // there, is counted in `unmatched_faces`.
            return false;
        }
        self.cells[basis as usize].neighbour[slot as usize] = first;
        self.cells[first as usize].neighbour[other_slot] = basis;
        true
    }

    fn push_basis(&mut self, b: &Factored, neighbour: [u32; 6], facet: usize) {
        self.cells.push(Cell {
            basis: *b,
            neighbour,
            facet: facet as u32,
        });
    }

    /// Pairs a boundary face of one facet's triangulation with the same face seen from the
    /// neighbouring facet.
    fn match_face(&mut self, basis: u32, slot: u8) -> Result<(), BuildError> {
        let key = set_key(&face_of(
            &self.cells[basis as usize].basis.members,
            slot as usize,
        ));
        match self.face_map.remove(&key) {
            Some((other, other_slot)) => {
                self.cells[basis as usize].neighbour[slot as usize] = other;
                self.cells[other as usize].neighbour[other_slot as usize] = basis;
            }
            None => {
                try_grow_map(&mut self.face_map, 1).map_err(BuildError::OutOfMemory)?;
                self.face_map.insert(key, (basis, slot));
            }
        }
        Ok(())
    }

    /// The ratio test along the edge that leaves `members[slot]` of `basis` (on facet `f`,
    /// whose slacks are in `self.slack`): the neighbouring facet across that ridge, and
    /// the wrench that entered.
    fn across(&mut self, f: usize, basis: u32, slot: usize) -> Result<(u32, u32), Failure> {
        let row = self.cells[basis as usize].basis.inverse[slot];
        let rn = norm6(&row);
        // Along d = −row, w_k·d = −row·w_k: wrench k blocks when that rate is positive.
        let stamp = f as u32 + 1;
        let (t, first) = self.columns.ratio_test(
            &row,
            &self.slack,
            &self.weight,
            self.tol.ray * rn,
            &mut self.rate,
        );
        if t == f64::INFINITY {
            return Err(Failure::Recession(row.map(|x| -x / rn)));
        }
        // Most edges lead to a simplicial vertex found already: the basis with `first`
        // pivoted in is then that vertex's incidence set, and its point is the vertex.
        let pivoted = replaced(
            &self.cells[basis as usize].basis.members,
            slot,
            first as u32,
        );
        if let Some(g) = self.find(facet_key(&pivoted), &pivoted) {
            return Ok((g, first as u32));
        }
        // The neighbour's incidence set, and the wrench that enters its first basis: the
        // newly tight one with the largest rate (the best-conditioned pivot).
        // |u − t row| <= |u| + t |row|, a bound on the reach of the point reached.
        let (k, worst) = self.tight_after(t, stamp, self.reach + t * rn);
        if worst < 0.0 {
            return Err(BuildError::Numerical(
                "a vertex violates a constraint by more than a thousand tolerances".into(),
            )
            .into());
        }
        let Some(k) = k else {
            return Err(
                BuildError::Numerical("a ratio test found no entering wrench".into()).into(),
            );
        };
        // The pivoted set was looked up above; another set may be a vertex found already.
        let fresh = |scratch: &[u32]| scratch == pivoted;
        if !fresh(&self.scratch)
            && let Some(g) = self.known(facet_key(&self.scratch))
        {
            return Ok((g, k as u32));
        }
        let b = &self.cells[basis as usize].basis;
        let alpha = mat_vec6(&b.inverse, &self.w[k]);
        let ok = b.pivot_into(
            slot,
            k as u32,
            &alpha,
            self.w,
            self.tol.pivot,
            &mut self.next,
        );
        if !ok {
            return Err(BuildError::Numerical(format!(
                "the basis reached by pivoting in {k} is singular"
            ))
            .into());
        }
        // The slack update s_k − t r_k carries the rounding of a whole step, which
        // near-coincident wrenches (narrow cones) and ill-conditioned bases (grasps near
        // the edge of force closure) bring up to the tolerance. When a wrench left out
        // came within NEAR tolerances of it, or a member of the basis was left out
        // (members are tight at their basis's vertex by construction), the incidence set
        // is taken from the vertex's own slacks instead.
        let mut u = self.next.vertex();
        if self.ambiguous || !self.holds_members() {
            self.incidence_at(&u);
            if !self.holds_members() {
                // The updated inverse has drifted: recompute it, and the slacks.
                self.next = Factored::direct(self.next.members, self.w, self.tol.pivot)
                    .ok_or_else(|| {
                        BuildError::Numerical(format!(
                            "the basis reached by pivoting in {k} is singular"
                        ))
                    })?;
                u = self.next.vertex();
                self.incidence_at(&u);
            }
        }
        let fresh = fresh(&self.scratch);
        Ok((self.facet_found(u, fresh)?, k as u32))
    }

    /// Whether `self.scratch` holds every member of `self.next`.
    fn holds_members(&self) -> bool {
        self.next
            .members
            .iter()
            .all(|m| self.scratch.binary_search(m).is_ok())
    }

    /// The wrenches incident to the point `u` into `self.scratch` (`self.rate` is the
    /// scratch space for the products `w_k·u`).
    fn incidence_at(&mut self, u: &Vec6) {
        self.columns.dots(u, &mut self.rate);
        self.scratch.clear();
        let ones = &self.ones[..];
        let rel = RELATIVE * norm6(u);
        self.columns.tight(
            ones,
            &self.rate,
            1.0,
            self.tol.incidence,
            &self.norms,
            rel,
            &mut self.scratch,
        );
    }

    /// After a step `t` (slacks `s_k − t r_k`): the incident wrenches into `self.scratch`,
    /// the newly tight wrench with the largest rate, and the most negative slack.
    /// `reach` is `|u|` at the point reached, for the tolerances relative to `|w_k||u|`.
    fn tight_after(&mut self, t: f64, stamp: u32, reach: f64) -> (Option<usize>, f64) {
        self.scratch.clear();
        let (worst, near) = self.columns.tight(
            &self.slack,
            &self.rate,
            t,
            self.tol.incidence,
            &self.norms,
            RELATIVE * reach,
            &mut self.scratch,
        );
        let entering = self
            .scratch
            .iter()
            .map(|&k| k as usize)
            .filter(|&k| self.stamp[k] != stamp)
            .max_by(|&a, &b| self.rate[a].total_cmp(&self.rate[b]));
        self.ambiguous = near <= 0.0;
        (entering, worst)
    }

    fn finish(mut self, phi: Mat6, internal: Vec<Vec6>) -> Result<Polytope, BuildError> {
        let l = self.vertices.len();
        // A ridge wrapped back to its own facet (a numerically degenerate grasp) is no
        // edge of the polytope: it is counted with the ridges left unmatched.
        let before = self.edges.len();
        self.edges.retain(|&(a, b)| a != b);
        self.inconsistent += before - self.edges.len();
        if self.inconsistent > 0 {
            // And an edge found from both sides (ridges whose incidence sets disagreed)
            // once; a consistent build wraps each ridge once.
            for e in &mut self.edges {
                *e = (e.0.min(e.1), e.0.max(e.1));
            }
            self.edges.sort_unstable();
            self.edges.dedup();
        }
        let oom = BuildError::OutOfMemory;
        let mut degree = try_filled(l + 1, 0u32).map_err(oom)?;
        for &(a, b) in &self.edges {
            degree[a as usize + 1] += 1;
            degree[b as usize + 1] += 1;
        }
        for i in 0..l {
            degree[i + 1] += degree[i];
        }
        let mut fill = try_collect(l + 1, degree.iter().copied()).map_err(oom)?;
        let mut items = try_filled(degree[l] as usize, 0u32).map_err(oom)?;
        for &(a, b) in &self.edges {
            items[fill[a as usize] as usize] = b;
            fill[a as usize] += 1;
            items[fill[b as usize] as usize] = a;
            fill[b as usize] += 1;
        }
        for i in 0..l {
            items[degree[i] as usize..degree[i + 1] as usize].sort_unstable();
        }
        let adjacency = Csr::from_parts(degree, items).expect("offsets built from degrees");
        // The working form is freed as the table's takes its place.
        self.edges = Vec::new();
        let unmatched_faces = self.face_map.len();
        let unmatched_ridges = self.ridge_map.len() + self.inconsistent;
        self.facet_map = FxHashMap::default();
        self.collisions = FxHashMap::default();
        self.ridge_map = FxHashMap::default();
        self.face_map = FxHashMap::default();
        self.entry_bases = FxHashMap::default();
        let vertices = try_collect(l, self.vertices.iter().map(|u| mat_t_vec6(&phi, u)));
        let vertices = vertices.map_err(oom)?;
        self.vertices = Vec::new();
        let cells = std::mem::take(&mut self.cells);
        let bases = try_collect(cells.len(), cells.iter().map(|c| basis_of_cell(c, &phi)));
        let bases = bases.map_err(oom)?;
        drop(cells);
        Ok(Polytope {
            whitening: phi,
            internal,
            vertices,
            incidence: self.incidence,
            adjacency,
            bases,
            facet_bases: self.facet_bases,
            unmatched_faces,
            unmatched_ridges,
        })
    }
}

/// The key of an incidence set in the facet map: [`set_key`], except that tests can make
/// every fingerprint collide ([`COLLIDE`]), to exercise the comparison of the sets.
fn facet_key(items: &[u32]) -> u128 {
    #[cfg(test)]
    if !key_is_exact(items) && COLLIDE.with(std::cell::Cell::get) {
        return 1 << 127;
    }
    set_key(items)
}

#[cfg(test)]
thread_local! {
    /// Every incidence-set fingerprint the same, on this thread.
    pub(super) static COLLIDE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// `members` (ascending) with `members[slot]` replaced by `k`, ascending: the other
/// members keep their order, so `k` moves to its place.
fn replaced(members: &[u32; 6], slot: usize, k: u32) -> [u32; 6] {
    let mut out = *members;
    let mut at = slot;
    while at > 0 && out[at - 1] > k {
        out[at] = out[at - 1];
        at -= 1;
    }
    while at < 5 && out[at + 1] < k {
        out[at] = out[at + 1];
        at += 1;
    }
    out[at] = k;
    out
}

/// The five members of a basis other than `members[slot]`, ascending.
fn face_of(members: &[u32; 6], slot: usize) -> [u32; 5] {
    let mut key = [0u32; 5];
    let mut n = 0;
    for (i, &m) in members.iter().enumerate() {
        if i != slot {
            key[n] = m;
            n += 1;
        }
    }
    key
}

#[cfg(test)]
mod tests {
    use super::COLLIDE;
    use crate::prelude::*;
    use crate::{ForceTable, Grasp};

    #[test]
    fn a_replaced_member_moves_to_its_place() {
        let m = [2, 5, 7, 9, 11, 20];
        for slot in 0..6 {
            for k in [0, 3, 6, 8, 10, 15, 30] {
                let mut want = m;
                want[slot] = k;
                want.sort_unstable();
                assert_eq!(super::replaced(&m, slot, k), want, "slot {slot}, k {k}");
            }
        }
    }

    /// With every fingerprint of a long incidence set made the same, the sets themselves
    /// tell the vertices apart, and the table is the one built with real fingerprints.
    #[test]
    fn colliding_fingerprints_are_told_apart_by_their_sets() {
        let text = include_str!("../../../../examples/teapot_a.toml");
        let grasp = Grasp::from_toml_str(text, "teapot_a")
            .unwrap()
            .with_sides(16);
        let plain = ForceTable::build(&grasp).unwrap();
        COLLIDE.with(|c| c.set(true));
        let collided = ForceTable::build(&grasp);
        let facets = crate::Facets::build(&grasp);
        COLLIDE.with(|c| c.set(false));
        let (collided, facets) = (collided.unwrap(), facets.unwrap());
        let p = plain.polytope();
        let long = (0..p.len()).filter(|&l| p.incident(l).len() > 10).count();
        assert!(long >= 2, "{long} incidence sets of more than ten wrenches");
        let q = collided.polytope();
        assert_eq!(p.vertices(), q.vertices());
        assert_eq!(p.len(), q.len());
        for l in 0..p.len() {
            assert_eq!(p.incident(l), q.incident(l));
            assert_eq!(p.neighbours(l), q.neighbours(l));
        }
        assert_eq!(p.bases().len(), q.bases().len());
        assert_eq!(q.unmatched_faces() + q.unmatched_ridges(), 0);
        assert_eq!(facets.vertices(), p.vertices());
    }
}
