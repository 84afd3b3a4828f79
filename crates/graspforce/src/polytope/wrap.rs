//! Gift wrapping in the dual: every vertex of `W_c^*`, its incidence set, its
//! neighbours across ridges, and its simplicial bases.
//!
//! This replaces the 6-subset search of Section IV-A (Propositions 2 and 3) by pivoting.
//! From a vertex `u` with incident wrenches `W_{l,1}`, each ridge of its facet is the face
//! of a basis `B` opposite one member `b_j`; moving from `u` along the edge
//! `d = −M_B^{-T} e_j`, which keeps the other five constraints tight, the first wrench to
//! become tight (the ratio test) is the sixth wrench of the neighbouring vertex
//! (Proposition 3). Vertices are identified by their incidence sets, which are computed
//! geometrically from the vertex with a tolerance, never by the basis that reached them.

use super::start::{Start, first_vertex};
use super::triangulate::{BOUNDARY, basis_inverse, triangulate};
use super::whiten::whitening;
use super::{Basis, BuildError, Limits, NO_NEIGHBOUR, Polytope, Tolerances};
use crate::csr::Csr;
use crate::linalg::{Mat6, Vec6, dot6, invert6, mat_mul6, mat_t_vec6, mat_vec6, norm6};
use rustc_hash::FxHashMap;

/// Builds the polar polytope of `wrenches` (user units).
pub fn build(wrenches: &[Vec6], tol: &Tolerances, limits: &Limits) -> Result<Polytope, BuildError> {
    if wrenches.len() < 7 {
        return Err(BuildError::RankDeficient {
            direction: rank_deficient_direction(wrenches),
        });
    }
    let phi = whitening(wrenches).map_err(|direction| BuildError::RankDeficient { direction })?;
    let phi_inv = invert6(&phi, 1e-14)
        .ok_or_else(|| BuildError::Numerical("the whitening transform is singular".into()))?;
    let internal: Vec<Vec6> = wrenches.iter().map(|w| mat_vec6(&phi, w)).collect();
    let unbounded = |d: Vec6| {
        // Internal dual direction d: g = Φᵀ d in user units; the unresisted external
        // wrench is −Φ^{-1} d (then g·w_ext = −|d|² < 0 while every producible w has
        // g·w <= 0).
        let g = mat_t_vec6(&phi, &d);
        let mut ext = mat_vec6(&phi_inv, &d).map(|x| -x);
        let n = norm6(&ext);
        ext = ext.map(|x| x / n);
        let gn = norm6(&g);
        BuildError::Unbounded {
            direction: g.map(|x| x / gn),
            unresisted: ext,
        }
    };
    let first = match first_vertex(&internal, tol.ray) {
        Start::Vertex(b) => b,
        Start::Recession(d) => return Err(unbounded(d)),
    };
    let mut wrap = Wrap::new(&internal, *tol, *limits);
    let inv = basis_inverse(&first, &internal, tol.pivot)
        .ok_or_else(|| BuildError::Numerical("the first vertex is singular".into()))?;
    wrap.facet_at(vertex_of(&inv))?;
    wrap.run().map_err(|e| match e {
        Failure::Recession(d) => unbounded(d),
        Failure::Build(b) => b,
    })?;
    Ok(wrap.finish(phi, internal.clone()))
}

/// For fewer than seven wrenches the origin cannot be interior; report a direction
/// orthogonal to as many as possible (any unit vector if none is found quickly).
fn rank_deficient_direction(wrenches: &[Vec6]) -> Vec6 {
    match whitening(wrenches) {
        Err(d) => d,
        Ok(_) => [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    }
}

/// The vertex `u = M_B^{-T} 1` of a basis: the sum of the rows of `M_B^{-1}`.
fn vertex_of(inv: &Mat6) -> Vec6 {
    let mut u = [0.0; 6];
    for row in inv {
        for (ui, x) in u.iter_mut().zip(row) {
            *ui += x;
        }
    }
    u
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
    norms: Vec<f64>,
    tol: Tolerances,
    limits: Limits,
    vertices: Vec<Vec6>,
    incidence: Csr,
    facet_map: FxHashMap<Box<[u32]>, u32>,
    ridge_map: FxHashMap<Box<[u32]>, u32>,
    face_map: FxHashMap<[u32; 5], (u32, u8)>,
    bases: Vec<Basis>,
    facet_bases: Csr,
    edges: Vec<(u32, u32)>,
    stamp: Vec<u32>,
    inconsistent: usize,
    scratch: Vec<u32>,
}

impl<'a> Wrap<'a> {
    fn new(w: &'a [Vec6], tol: Tolerances, limits: Limits) -> Self {
        Wrap {
            w,
            norms: w.iter().map(norm6).collect(),
            tol,
            limits,
            vertices: Vec::new(),
            incidence: Csr::new(),
            facet_map: FxHashMap::default(),
            ridge_map: FxHashMap::default(),
            face_map: FxHashMap::default(),
            bases: Vec::new(),
            facet_bases: Csr::new(),
            edges: Vec::new(),
            stamp: vec![0; w.len()],
            inconsistent: 0,
            scratch: Vec::new(),
        }
    }

    /// The facet whose vertex is `u`: its incidence set, found or added.
    fn facet_at(&mut self, u: Vec6) -> Result<u32, BuildError> {
        self.scratch.clear();
        let mut worst = f64::NEG_INFINITY;
        for (k, wk) in self.w.iter().enumerate() {
            let excess = dot6(wk, &u) - 1.0;
            worst = worst.max(excess);
            if excess.abs() <= self.tol.incidence {
                self.scratch.push(k as u32);
            }
        }
        if worst > 1e3 * self.tol.incidence {
            return Err(BuildError::Numerical(format!(
                "a vertex violates a constraint by {worst:e}"
            )));
        }
        if let Some(&id) = self.facet_map.get(self.scratch.as_slice()) {
            return Ok(id);
        }
        if self.vertices.len() >= self.limits.max_vertices {
            return Err(BuildError::TooManyVertices(self.limits.max_vertices));
        }
        let id = self.vertices.len() as u32;
        self.vertices.push(u);
        self.incidence.push_row(&self.scratch);
        self.facet_map
            .insert(self.scratch.clone().into_boxed_slice(), id);
        Ok(id)
    }

    fn run(&mut self) -> Result<(), Failure> {
        let mut f = 0usize;
        let mut points = Vec::new();
        while f < self.vertices.len() {
            points.clear();
            points.extend_from_slice(self.incidence.row(f));
            for &k in &points {
                self.stamp[k as usize] = f as u32 + 1;
            }
            let tri = triangulate(&points, self.w, self.tol.zero, self.tol.pivot)
                .map_err(BuildError::Numerical)?;
            let base = self.bases.len() as u32;
            for lb in &tri.bases {
                self.bases.push(Basis {
                    members: lb.members,
                    inverse: lb.inverse,
                    neighbour: lb.neighbour.map(|n| {
                        if n == BOUNDARY {
                            NO_NEIGHBOUR
                        } else {
                            base + n
                        }
                    }),
                    facet: f as u32,
                });
            }
            let ids: Vec<u32> = (base..self.bases.len() as u32).collect();
            self.facet_bases.push_row(&ids);
            for bf in &tri.boundary {
                self.match_face(base + bf.basis, bf.slot);
            }
            let mut order: Vec<usize> = (0..tri.boundary.len()).collect();
            order.sort_by(|&a, &b| tri.boundary[a].ridge.cmp(&tri.boundary[b].ridge));
            order.dedup_by(|a, b| tri.boundary[*a].ridge == tri.boundary[*b].ridge);
            for i in order {
                let bf = &tri.boundary[i];
                if self.ridge_map.remove(bf.ridge.as_slice()).is_some() {
                    continue;
                }
                let g = self.across(f, base + bf.basis, bf.slot as usize)?;
                if (g as usize) <= f {
                    self.inconsistent += 1;
                }
                self.edges.push((f as u32, g));
                self.ridge_map
                    .insert(bf.ridge.clone().into_boxed_slice(), g);
            }
            f += 1;
        }
        Ok(())
    }

    /// Pairs a boundary face of one facet's triangulation with the same face seen from the
    /// neighbouring facet.
    fn match_face(&mut self, basis: u32, slot: u8) {
        let members = self.bases[basis as usize].members;
        let mut key = [0u32; 5];
        let mut n = 0;
        for (i, &m) in members.iter().enumerate() {
            if i != slot as usize {
                key[n] = m;
                n += 1;
            }
        }
        match self.face_map.remove(&key) {
            Some((other, other_slot)) => {
                self.bases[basis as usize].neighbour[slot as usize] = other;
                self.bases[other as usize].neighbour[other_slot as usize] = basis;
            }
            None => {
                self.face_map.insert(key, (basis, slot));
            }
        }
    }

    /// The ratio test along the edge that leaves `members[slot]` of `basis` (on facet `f`):
    /// the neighbouring facet across that ridge.
    fn across(&mut self, f: usize, basis: u32, slot: usize) -> Result<u32, Failure> {
        let b = &self.bases[basis as usize];
        let row = b.inverse[slot];
        let rn = norm6(&row);
        let u = self.vertices[f];
        let stamp = f as u32 + 1;
        // Along d = −row, w_k·d = −row·w_k: wrench k blocks when row·w_k < 0.
        let mut best: Option<(usize, f64, f64)> = None;
        for (k, wk) in self.w.iter().enumerate() {
            if self.stamp[k] == stamp {
                continue;
            }
            let a = -dot6(&row, wk);
            if a > self.tol.ray * rn * self.norms[k] {
                let t = ((1.0 - dot6(wk, &u)) / a).max(0.0);
                let better = match best {
                    None => true,
                    Some((_, bt, ba)) => {
                        let eps = 1e-12 * (1.0 + bt);
                        t < bt - eps || (t <= bt + eps && a > ba)
                    }
                };
                if better {
                    best = Some((k, t, a));
                }
            }
        }
        let Some((k, _, _)) = best else {
            return Err(Failure::Recession(row.map(|x| -x / rn)));
        };
        let mut members = b.members;
        members[slot] = k as u32;
        members.sort_unstable();
        let inv = basis_inverse(&members, self.w, self.tol.pivot).ok_or_else(|| {
            BuildError::Numerical(format!(
                "the basis {members:?} reached by a pivot is singular"
            ))
        })?;
        Ok(self.facet_at(vertex_of(&inv))?)
    }

    fn finish(self, phi: Mat6, internal: Vec<Vec6>) -> Polytope {
        let l = self.vertices.len();
        let mut rows: Vec<Vec<u32>> = vec![Vec::new(); l];
        for &(a, b) in &self.edges {
            rows[a as usize].push(b);
            rows[b as usize].push(a);
        }
        let mut adjacency = Csr::new();
        for mut r in rows {
            r.sort_unstable();
            r.dedup();
            adjacency.push_row(&r);
        }
        let vertices = self.vertices.iter().map(|u| mat_t_vec6(&phi, u)).collect();
        let bases = self
            .bases
            .into_iter()
            .map(|b| Basis {
                inverse: mat_mul6(&b.inverse, &phi),
                ..b
            })
            .collect();
        Polytope {
            whitening: phi,
            internal,
            vertices,
            incidence: self.incidence,
            adjacency,
            bases,
            facet_bases: self.facet_bases,
            unmatched_faces: self.face_map.len(),
            unmatched_ridges: self.ridge_map.len() + self.inconsistent,
        }
    }
}
