//! `ForceTable`: the product of the offline phase (Section IV-C, steps 1–3), everything
//! the online methods read.

use crate::error::{Error, Result};
use crate::grasp::{Grasp, PrimitiveWrenches};
use crate::linalg::Vec6;
use crate::polytope::{self, Basis, BuildError, Limits, Polytope, Progress, Tolerances};
use crate::size;
use crate::vertex_blocks::VertexBlocks;
use std::time::{Duration, Instant};

/// `D_{i,l} ∈ R^{3×6}` (Section III-B, eq. 11): row-major, mapping `w` to the local force
/// `[f_n, f_o, f_t]` of one contact.
pub type ForceMap = [[f64; 6]; 3];

/// What a primitive wrench contributes to its contact's force per unit `λ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// `s_ij` in the local frame `(n, o, t)`, then in the object frame `(x, y, z)`.
    pub force: [f64; 6],
    /// The contact (0-based).
    pub contact: u32,
}

/// One simplicial basis as the online walk reads it: the columns of `M_B^{-1}` (so that
/// `λ = M_B^{-1} w = Σ_c w_c columns[c]` is six vector updates) and where each dual
/// simplex step leads. 384 bytes, aligned to cache lines.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub struct WalkBasis {
    /// `M_B^{-1}` by columns, in the user's units.
    pub columns: [[f64; 6]; 6],
    /// The basis across the face opposite `members[j]` ([`crate::polytope::Basis`]).
    pub neighbour: [u32; 6],
    /// The wrenches of the basis, ascending.
    pub members: [u32; 6],
    /// The contact (0-based) of each member, nondecreasing.
    pub contacts: [u32; 6],
    /// The vertex of the polar polytope the basis belongs to.
    pub facet: u32,
}

impl WalkBasis {
    fn from_basis(b: &Basis, contact_of: &[u32]) -> WalkBasis {
        let mut columns = [[0.0; 6]; 6];
        for (r, row) in b.inverse.iter().enumerate() {
            for (c, &x) in row.iter().enumerate() {
                columns[c][r] = x;
            }
        }
        WalkBasis {
            columns,
            neighbour: b.neighbour,
            members: b.members,
            contacts: b.members.map(|k| contact_of[k as usize]),
            facet: b.facet,
        }
    }

    /// `λ = M_B^{-1} w`.
    #[inline(always)]
    pub fn coordinates(&self, w: &Vec6) -> Vec6 {
        let mut l = [0.0; 6];
        for (col, &wc) in self.columns.iter().zip(w) {
            for (li, &x) in l.iter_mut().zip(col) {
                *li += wc * x;
            }
        }
        l
    }
}

/// Options of the offline phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BuildOptions {
    /// Numerical tolerances.
    pub tolerances: Tolerances,
    /// Size limits.
    pub limits: Limits,
    /// Memory budget of a build, in bytes (default 4 GiB): a build estimated to need more
    /// is refused before it starts, and one that grows past it stops.
    pub max_bytes: usize,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions {
            tolerances: Tolerances::default(),
            limits: Limits::default(),
            max_bytes: 4 << 30,
        }
    }
}

/// A starting point for the first instant: a vertex and a basis on it that is optimal for
/// one of a fixed set of directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seed {
    /// The seed's vertex `u_l` (user units).
    pub vertex: Vec6,
    /// A basis of that vertex.
    pub basis: u32,
}

/// The offline product for one grasp.
#[derive(Debug, Clone)]
pub struct ForceTable {
    pub(crate) grasp: Grasp,
    pub(crate) wrenches: PrimitiveWrenches,
    edges: Vec<Edge>,
    pub(crate) polytope: Polytope,
    pub(crate) bases: Vec<WalkBasis>,
    blocks: VertexBlocks,
    pub(crate) force_maps: Vec<ForceMap>,
    pub(crate) seeds: Vec<Seed>,
    pub(crate) offline: Duration,
}

impl ForceTable {
    /// Runs the offline phase with default options.
    pub fn build(grasp: &Grasp) -> Result<ForceTable> {
        ForceTable::build_with(grasp, &BuildOptions::default())
    }

    /// Runs the offline phase: primitive wrenches (eq. 9), the polar polytope with its
    /// vertices, incidence sets and adjacency, the force maps `D_{i,l}`, and the bases.
    pub fn build_with(grasp: &Grasp, options: &BuildOptions) -> Result<ForceTable> {
        ForceTable::build_with_progress(grasp, options, &mut |_| {})
    }

    /// [`ForceTable::build_with`], reporting progress of the polytope search.
    pub fn build_with_progress(
        grasp: &Grasp,
        options: &BuildOptions,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<ForceTable> {
        let start = Instant::now();
        let limits = Limits {
            max_vertices: options
                .limits
                .max_vertices
                .min(size::vertex_budget(grasp.len(), options.max_bytes)),
        };
        check_size(grasp, options, &limits)?;
        let wrenches = grasp.primitive_wrenches();
        let mut polytope =
            polytope::build_with_progress(&wrenches.wrench, &options.tolerances, &limits, progress)
                .map_err(|e| build_error(e, grasp, options))?;
        let force_maps = force_maps(grasp, &wrenches, &polytope)?;
        let bases = std::mem::take(&mut polytope.bases)
            .iter()
            .map(|b| WalkBasis::from_basis(b, &wrenches.contact))
            .collect();
        let mut table = ForceTable::assemble(
            grasp.clone(),
            wrenches,
            polytope,
            bases,
            force_maps,
            Vec::new(),
            Duration::ZERO,
        );
        table.seeds = crate::online::seeds(&table);
        table.offline = start.elapsed();
        Ok(table)
    }

    /// A table from its stored parts; the edges and the blocked vertices are derived.
    pub(crate) fn assemble(
        grasp: Grasp,
        wrenches: PrimitiveWrenches,
        polytope: Polytope,
        bases: Vec<WalkBasis>,
        force_maps: Vec<ForceMap>,
        seeds: Vec<Seed>,
        offline: Duration,
    ) -> ForceTable {
        let edges = (0..wrenches.len())
            .map(|k| {
                let (l, o) = (wrenches.local[k], wrenches.object[k]);
                Edge {
                    force: [l[0], l[1], l[2], o[0], o[1], o[2]],
                    contact: wrenches.contact[k],
                }
            })
            .collect();
        ForceTable {
            grasp,
            wrenches,
            edges,
            blocks: VertexBlocks::new(&polytope.vertices),
            polytope,
            bases,
            force_maps,
            seeds,
            offline,
        }
    }

    /// The grasp.
    pub fn grasp(&self) -> &Grasp {
        &self.grasp
    }

    /// The primitive wrenches.
    pub fn wrenches(&self) -> &PrimitiveWrenches {
        &self.wrenches
    }

    /// Per-wrench force contributions, indexed like the wrenches.
    #[inline]
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// The polar polytope. Its bases have moved into [`ForceTable::bases`], in the
    /// walk's layout.
    pub fn polytope(&self) -> &Polytope {
        &self.polytope
    }

    /// Number of contacts `m`.
    #[inline]
    pub fn contacts(&self) -> usize {
        self.grasp.contacts.len()
    }

    /// Vertices `u_l` of the polar polytope, contiguous (eq. 17 scans them).
    #[inline]
    pub fn vertices(&self) -> &[Vec6] {
        &self.polytope.vertices
    }

    /// `U_l`.
    #[inline]
    pub fn neighbours(&self, l: usize) -> &[u32] {
        self.polytope.adjacency.row(l)
    }

    /// `W_{l,1}`.
    pub fn incident(&self, l: usize) -> &[u32] {
        self.polytope.incidence.row(l)
    }

    /// The simplicial bases, in the walk's layout.
    #[inline]
    pub fn bases(&self) -> &[WalkBasis] {
        &self.bases
    }

    /// The indices of vertex `l`'s bases.
    pub fn bases_of(&self, l: usize) -> std::ops::Range<usize> {
        self.polytope.bases_of(l)
    }

    /// The force maps `D_{1,l} … D_{m,l}` of vertex `l` (eq. 11).
    #[inline]
    pub fn force_maps(&self, l: usize) -> &[ForceMap] {
        let m = self.contacts();
        &self.force_maps[l * m..(l + 1) * m]
    }

    /// Starting points for a cold start.
    #[inline]
    pub fn seeds(&self) -> &[Seed] {
        &self.seeds
    }

    /// Wall-clock time of the offline phase.
    pub fn offline_time(&self) -> Duration {
        self.offline
    }

    /// Memory the table holds, in bytes.
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        let p = &self.polytope;
        let csr = |c: &crate::csr::Csr| 4 * (c.offsets().len() + c.items().len());
        size_of::<ForceTable>()
            + self.bases.capacity() * size_of::<WalkBasis>()
            + self.force_maps.capacity() * size_of::<ForceMap>()
            + self.edges.capacity() * size_of::<Edge>()
            + self.seeds.capacity() * size_of::<Seed>()
            + self.blocks.heap_bytes()
            + (p.vertices.capacity() + p.internal.capacity()) * size_of::<Vec6>()
            + csr(&p.incidence)
            + csr(&p.adjacency)
            + p.facet_bases.capacity() * 8
            + self.wrenches.len() * (48 + 4 + 24 + 24)
    }

    /// `p(w) = max_l w·u_l` (eq. 17) and the vertex that attains it.
    #[inline]
    pub fn best_vertex(&self, w: &Vec6) -> (u32, f64) {
        self.blocks.best(w)
    }
}

/// Refuses a build whose estimated size exceeds the budget, before it starts. Small
/// grasps skip the estimate (the vertex limit still guards them).
fn check_size(grasp: &Grasp, options: &BuildOptions, limits: &Limits) -> Result<()> {
    let wrenches = grasp.len().saturating_mul(grasp.friction_sides);
    if wrenches > size::MAX_WRENCHES {
        return Err(Error::TooLarge(format!(
            "{} contacts with {}-sided cones make {wrenches} primitive wrenches, more than the \
             {} the offline phase takes; nothing was built. Use fewer friction cone sides \
             (`friction_sides`) or fewer contacts",
            grasp.len(),
            grasp.friction_sides,
            size::MAX_WRENCHES
        )));
    }
    let k = wrenches as f64;
    let plausible = k.powf(2.5) / 4.0 * size::bytes_per_vertex(grasp.len()) as f64;
    if plausible <= options.max_bytes as f64 / 8.0 {
        return Ok(());
    }
    let estimate = size::estimate(grasp, |pilot| {
        let w = pilot.primitive_wrenches();
        polytope::build(&w.wrench, &options.tolerances, limits)
            .ok()
            .map(|p| p.len())
    });
    if estimate.pilot.0 == 0 || estimate.bytes <= options.max_bytes {
        return Ok(());
    }
    Err(Error::TooLarge(too_large(grasp, options, &estimate)))
}

fn too_large(grasp: &Grasp, options: &BuildOptions, e: &size::SizeEstimate) -> String {
    let advice = match size::sides_within(e, grasp.len(), options.max_bytes) {
        Some(n) if n < grasp.friction_sides => {
            format!("use at most {n} friction cone sides (`friction_sides`), fewer contacts")
        }
        _ => "use fewer contacts".to_owned(),
    };
    format!(
        "the offline table would have about {} vertices and need about {} (estimated from a \
         pilot build with {}-sided cones, which has {} vertices), more than the memory \
         budget of {}; nothing was built. To fit, {advice}, or raise the budget \
         (--max-memory)",
        e.vertices,
        size::human_bytes(e.bytes),
        e.pilot.1,
        e.pilot.0,
        size::human_bytes(options.max_bytes)
    )
}

fn build_error(e: BuildError, grasp: &Grasp, options: &BuildOptions) -> Error {
    match e {
        BuildError::RankDeficient { direction } => Error::NotForceClosure {
            reason: "the primitive wrenches do not span the six dimensions of wrench space"
                .to_owned(),
            unresisted: Some(direction),
        },
        BuildError::Unbounded { unresisted, .. } => Error::NotForceClosure {
            reason: "the origin is not strictly inside the convex hull of the primitive \
                     wrenches, so the linear program (eq. 14) is unbounded"
                .to_owned(),
            unresisted: Some(unresisted),
        },
        BuildError::NearBoundary { margin, unresisted } => Error::NotForceClosure {
            reason: format!(
                "the origin lies within {margin:.1e} of the boundary of the convex hull of the \
                 primitive wrenches (in whitened units), too close to balance wrenches reliably"
            ),
            unresisted: Some(unresisted),
        },
        BuildError::TooManyVertices(n) => Error::TooLarge(format!(
            "the build stopped at {n} vertices, the most that fit in the memory budget of {} \
             for {} contacts; use fewer friction cone sides or fewer contacts, or raise the \
             budget (--max-memory)",
            size::human_bytes(options.max_bytes),
            grasp.len()
        )),
        BuildError::Numerical(m) => Error::Numerical(m),
    }
}

/// The lower triangular `L` with `L Lᵀ = g` for a symmetric positive definite `g`.
fn cholesky6(g: &[[f64; 6]; 6]) -> Option<[[f64; 6]; 6]> {
    let mut l = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..=i {
            let s: f64 = g[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                let positive = s > 1e-14 * g[i][i].abs();
                if !positive {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    Some(l)
}

/// `x` with `L Lᵀ x = b`.
fn cholesky_solve6(l: &[[f64; 6]; 6], b: &Vec6) -> Vec6 {
    let mut y = [0.0; 6];
    for i in 0..6 {
        y[i] = (b[i] - (0..i).map(|k| l[i][k] * y[k]).sum::<f64>()) / l[i][i];
    }
    let mut x = [0.0; 6];
    for i in (0..6).rev() {
        x[i] = (y[i] - (i + 1..6).map(|k| l[k][i] * x[k]).sum::<f64>()) / l[i][i];
    }
    x
}

/// `D_{i,l} = S_i C_{i,l}` with `C_l = I_{l,1} W_{l,1}^+` (Section IV-C, step 3).
///
/// `W_{l,1}` has full row rank, so `W_{l,1}^+ w` is the least-norm `λ` with
/// `W_{l,1} λ = w`; that set does not change under the whitening `Φ`, so we form the
/// pseudo-inverse in whitened coordinates, `W^+ = W'ᵀ (W' W'ᵀ)^{-1} Φ`, where it is well
/// conditioned: row `k` is `w'_kᵀ P` with `P = (W' W'ᵀ)^{-1} Φ`, formed once per vertex.
fn force_maps(grasp: &Grasp, pw: &PrimitiveWrenches, p: &Polytope) -> Result<Vec<ForceMap>> {
    let m = grasp.contacts.len();
    let mut out = vec![[[0.0; 6]; 3]; p.len() * m];
    for l in 0..p.len() {
        let inc = p.incidence.row(l);
        let maps = &mut out[l * m..(l + 1) * m];
        let mut add = |k: usize, row: &Vec6| {
            let map = &mut maps[pw.contact[k] as usize];
            for (mr, &sr) in map.iter_mut().zip(&pw.local[k]) {
                for (x, &y) in mr.iter_mut().zip(row) {
                    *x += sr * y;
                }
            }
        };
        if inc.len() == 6 {
            // A simplicial facet: W^+ is the inverse of its one basis (user units).
            let b = &p.bases[p.bases_of(l).start];
            for (&k, row) in b.members.iter().zip(&b.inverse) {
                add(k as usize, row);
            }
            continue;
        }
        let mut gram = [[0.0; 6]; 6];
        for &k in inc {
            let w = &p.internal[k as usize];
            for (r, row) in gram.iter_mut().enumerate() {
                for (c, g) in row.iter_mut().enumerate() {
                    *g += w[r] * w[c];
                }
            }
        }
        let chol = cholesky6(&gram).ok_or_else(|| {
            Error::Numerical(format!("vertex {l}: W W^T is not positive definite"))
        })?;
        // P = (W'W'ᵀ)^{-1} Φ, column by column.
        let mut pinv = [[0.0; 6]; 6];
        for c in 0..6 {
            let x = cholesky_solve6(&chol, &p.whitening.map(|row| row[c]));
            for (row, xr) in pinv.iter_mut().zip(x) {
                row[c] = xr;
            }
        }
        for &k in inc {
            let k = k as usize;
            // Row k of W^+: w'_kᵀ P.
            let mut row = [0.0; 6];
            for (&wr, prow) in p.internal[k].iter().zip(&pinv) {
                for (x, &y) in row.iter_mut().zip(prow) {
                    *x += wr * y;
                }
            }
            add(k, &row);
        }
    }
    Ok(out)
}
