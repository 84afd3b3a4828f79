//! `ForceTable`: the product of the offline phase (Section IV-C, steps 1–3), everything
//! the online methods read. The pipeline that makes it is the std crate's
//! `ForceTable::build`; its bytes are [`crate::table_file`]'s.

use crate::grasp::{Grasp, PrimitiveWrenches};
use crate::linalg::Vec6;
use crate::polytope::{Basis, Polytope};
use crate::vertex_blocks::VertexBlocks;
use alloc::vec::Vec;
use core::time::Duration;
use serde::{Deserialize, Serialize};

/// `D_{i,l} ∈ R^{3×6}` (Section III-B, eq. 11) and a fourth row for the torsion:
/// row-major, mapping `w` to the local force `[f_n, f_o, f_t]` of one contact and its
/// torsion `tau_n` about the normal (a zero row unless the contact is soft).
pub type ForceMap = [[f64; 6]; 4];

/// A generator `s_ij` (eq. 5) as the online methods use it: what its primitive wrench
/// `w_k = G_i s_ij` (eq. 9) contributes to its contact's force per unit `λ_k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Generator {
    /// `s_ij` in the local frame `(n, o, t)`, then in the object frame `(x, y, z)`.
    pub force: [f64; 6],
    /// The torsion about the contact's normal (0 unless the contact is soft).
    pub torsion: f64,
    /// The contact (0-based).
    pub contact: u32,
}

/// The former name of [`Generator`].
#[deprecated(
    since = "0.2.0",
    note = "renamed `Generator`: one word for a generator and its force"
)]
pub type Edge = Generator;

/// A starting point for the first instant: a vertex and a basis on it that is optimal for
/// one of a fixed set of directions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Seed {
    /// The seed's vertex `u_l` (user units).
    pub vertex: Vec6,
    /// A basis of that vertex.
    pub basis: u32,
}

/// The offline product for one grasp.
#[derive(Debug, Clone)]
pub struct ForceTable {
    grasp: Grasp,
    wrenches: PrimitiveWrenches,
    generators: Vec<Generator>,
    polytope: Polytope,
    blocks: VertexBlocks,
    force_maps: Vec<ForceMap>,
    seeds: Vec<Seed>,
    offline: Duration,
    /// The largest `Σ_j |λ_j|` whose forces are surely finite, for the walk's overflow
    /// test: `f64::MAX / (8 max |s_jc|)`, with room for the six additions.
    lambda_limit: f64,
    /// The largest `Σ_c |w_c|` for which the walk's answer is surely finite at every
    /// basis (see [`ForceTable::walk_wrench_limit`]).
    walk_wrench_limit: f64,
    /// The largest `Σ_c |w_c|` for which eq. 17's products and the force maps' forces
    /// are surely finite (see [`ForceTable::map_wrench_limit`]).
    map_wrench_limit: f64,
    /// Whether a generator has a torsion (a soft contact): otherwise every force map's
    /// torsion row is zero.
    has_torsion: bool,
}

impl ForceTable {
    /// A table from its parts; generators, vertex blocks and basis members' contacts derived.
    ///
    /// The parts are taken as they are: this is the offline build's constructor (the std
    /// crate's `ForceTable::build`, which checks what it made) and the loader's (after
    /// its checks). A table from anywhere else goes through
    /// [`ForceTable::from_bytes`], which verifies every index and number.
    pub fn assemble(
        grasp: Grasp,
        wrenches: PrimitiveWrenches,
        mut polytope: Polytope,
        force_maps: Vec<ForceMap>,
        seeds: Vec<Seed>,
        offline: Duration,
    ) -> ForceTable {
        let generators: Vec<Generator> = (0..wrenches.len())
            .map(|k| {
                let (l, o) = (wrenches.local[k], wrenches.object[k]);
                Generator {
                    force: [l[0], l[1], l[2], o[0], o[1], o[2]],
                    torsion: wrenches.torsion[k],
                    contact: wrenches.contact[k],
                }
            })
            .collect();
        polytope.assign_contacts(&wrenches.contact);
        let largest = generators
            .iter()
            .flat_map(|e| e.force.iter().chain(core::iter::once(&e.torsion)))
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let lambda_limit = f64::MAX / (8.0 * largest.max(1.0));
        ForceTable {
            walk_wrench_limit: walk_wrench_limit(&polytope.bases, lambda_limit),
            map_wrench_limit: map_wrench_limit(&grasp, &polytope.vertices, &force_maps),
            has_torsion: wrenches.torsion.iter().any(|&x| x != 0.0),
            lambda_limit,
            grasp,
            wrenches,
            generators,
            blocks: VertexBlocks::new(&polytope.vertices),
            polytope,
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

    /// The generators' force contributions, indexed like the primitive wrenches.
    #[inline]
    pub fn generators(&self) -> &[Generator] {
        &self.generators
    }

    /// The former name of [`ForceTable::generators`].
    #[deprecated(since = "0.2.0", note = "renamed `generators`")]
    pub fn edges(&self) -> &[Generator] {
        &self.generators
    }

    /// The polar polytope.
    pub fn polytope(&self) -> &Polytope {
        &self.polytope
    }

    /// Number of contacts `m`.
    #[inline]
    pub fn contacts(&self) -> usize {
        self.grasp.contacts().len()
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
    pub fn bases(&self) -> &[Basis] {
        &self.polytope.bases
    }

    /// The indices of vertex `l`'s bases.
    pub fn bases_of(&self, l: usize) -> core::ops::Range<usize> {
        self.polytope.bases_of(l)
    }

    /// The force maps `D_{1,l} … D_{m,l}` of vertex `l` (eq. 11).
    #[inline]
    pub fn force_maps(&self, l: usize) -> &[ForceMap] {
        let m = self.contacts();
        &self.force_maps[l * m..(l + 1) * m]
    }

    /// Sets the seeds of a cold start; any whose basis the table does not have is dropped.
    pub fn set_seeds(&mut self, mut seeds: Vec<Seed>) {
        let bases = self.bases().len();
        seeds.retain(|s| (s.basis as usize) < bases);
        self.seeds = seeds;
    }

    /// Sets the wall-clock time of the offline phase, as the build measured it.
    pub fn set_offline_time(&mut self, offline: Duration) {
        self.offline = offline;
    }

    /// Every force map, vertex by vertex.
    pub fn all_force_maps(&self) -> &[ForceMap] {
        &self.force_maps
    }

    /// Starting points for a cold start.
    #[inline]
    pub fn seeds(&self) -> &[Seed] {
        &self.seeds
    }

    /// The largest `Σ_j |λ_j|` of basis coordinates whose forces `Σ_j λ_j s_j` (local and
    /// object frame, torsion) are surely finite.
    #[inline]
    pub fn lambda_limit(&self) -> f64 {
        self.lambda_limit
    }

    /// The largest `Σ_c |w_c|` of a wrench for which the walk needs no overflow test: at
    /// every basis `Σ_j |λ_j| <= 6 max|M_B^{-1}| Σ_c |w_c|` stays within half of
    /// [`ForceTable::lambda_limit`], so `λ`, sigma and every force are finite. Zero when a
    /// basis has an entry that is not finite (then every wrench takes the tested path).
    #[inline]
    pub fn walk_wrench_limit(&self) -> f64 {
        self.walk_wrench_limit
    }

    /// The largest `Σ_c |w_c|` of a wrench for which every `w·u_l` (eq. 17), every force
    /// map's `D_{i,l} w` (eq. 11) and its object-frame form are surely finite, so the
    /// methods that read vertices and force maps need no overflow test: each is at most
    /// `3 max|D, u| max|n, o, t| Σ_c |w_c|`, within `3/16` of `f64::MAX`. Zero when an entry
    /// is not finite.
    #[inline]
    pub fn map_wrench_limit(&self) -> f64 {
        self.map_wrench_limit
    }

    /// Whether a generator has a torsion about its contact's normal (a soft contact);
    /// otherwise every force map's torsion row is zero.
    #[inline]
    pub(crate) fn has_torsion(&self) -> bool {
        self.has_torsion
    }

    /// Wall-clock time of the offline phase.
    pub fn offline_time(&self) -> Duration {
        self.offline
    }

    /// Memory the table holds, in bytes.
    pub fn heap_bytes(&self) -> usize {
        use core::mem::size_of;
        let p = &self.polytope;
        let csr = |c: &crate::csr::Csr| 4 * (c.offsets().len() + c.items().len());
        size_of::<ForceTable>()
            + p.bases.capacity() * size_of::<Basis>()
            + self.force_maps.capacity() * size_of::<ForceMap>()
            + self.generators.capacity() * size_of::<Generator>()
            + self.seeds.capacity() * size_of::<Seed>()
            + self.blocks.heap_bytes()
            + (p.vertices.capacity() + p.internal.capacity()) * size_of::<Vec6>()
            + csr(&p.incidence)
            + csr(&p.adjacency)
            + p.facet_bases.capacity() * 8
            + self.wrenches.len() * (48 + 4 + 24 + 24 + 8)
            + self.wrenches.first.capacity() * 4
    }

    /// `p(w) = max_l w·u_l` (eq. 17) and the vertex that attains it.
    #[inline]
    pub fn best_vertex(&self, w: &Vec6) -> (u32, f64) {
        self.blocks.best(w)
    }

    /// An optimal basis for `w` without walking: the optimal vertex by eq. 17, then its
    /// basis whose smallest coordinate `λ` is largest (nonnegative, since the bases cover
    /// the facet).
    pub fn optimal_basis(&self, w: &Vec6) -> u32 {
        let (l, _) = self.best_vertex(w);
        let mut best = (0, f64::NEG_INFINITY);
        for b in self.bases_of(l as usize) {
            let min = self.bases()[b]
                .coordinates(w)
                .into_iter()
                .fold(f64::INFINITY, f64::min);
            if min > best.1 {
                best = (b as u32, min);
            }
        }
        best.0
    }
}

/// [`ForceTable::walk_wrench_limit`] of `bases`: `lambda_limit / (12 max |M_B^{-1}|)`
/// (a factor 2 to spare for rounding) and at most `f64::MAX` (so that an infinite wrench
/// is never within it), or 0 when an entry is not finite.
fn walk_wrench_limit(bases: &[Basis], lambda_limit: f64) -> f64 {
    let largest = bases
        .iter()
        .fold(Magnitude::default(), |m, b| m.of(b.columns.as_flattened()));
    match largest.finite() {
        Some(largest) => (lambda_limit / (12.0 * largest.max(f64::MIN_POSITIVE))).min(f64::MAX),
        None => 0.0,
    }
}

/// The largest `|x|` of the numbers seen, or not finite when one of them is not: the bit
/// patterns of non-negative `f64`s order as the numbers do, with infinity and then NaN
/// above every finite one, so an integer maximum does both in one pass (and vectorizes).
#[derive(Clone, Copy, Default)]
struct Magnitude(u64);

impl Magnitude {
    #[inline]
    fn of(self, numbers: &[f64]) -> Magnitude {
        Magnitude(largest_bits(numbers, self.0))
    }

    /// The largest magnitude, or `None` when a number was not finite.
    fn finite(self) -> Option<f64> {
        let x = f64::from_bits(self.0);
        x.is_finite().then_some(x)
    }
}

crate::linalg::wide! {
    /// The largest of `start` and the bit patterns of `|x|` for the numbers `x`.
    largest_bits / largest_bits_avx2 => largest_bits_portable(numbers: &[f64], start: u64) -> u64
}

/// With the sign bit cleared the patterns are non-negative as `i64`s, so a signed maximum
/// orders them too: a reduction the compiler vectorizes (AVX2 has a signed 64-bit compare,
/// no unsigned one).
#[inline(always)]
fn largest_bits_portable(numbers: &[f64], start: u64) -> u64 {
    let largest = numbers
        .iter()
        .map(|x| (x.to_bits() & !(1 << 63)) as i64)
        .fold(start as i64, i64::max);
    largest as u64
}

/// [`ForceTable::map_wrench_limit`]: `f64::MAX / (16 max|D, u| max(1, max|n, o, t|))`, at
/// most `f64::MAX`, or 0 when an entry is not finite.
fn map_wrench_limit(grasp: &Grasp, vertices: &[Vec6], force_maps: &[ForceMap]) -> f64 {
    let entries = Magnitude::default()
        .of(vertices.as_flattened())
        .of(force_maps.as_flattened().as_flattened());
    let frames = grasp.contacts().iter().fold(Magnitude::default(), |m, c| {
        m.of(&c.normal()).of(&c.tangent()).of(&c.bitangent())
    });
    match (entries.finite(), frames.finite()) {
        (Some(a), Some(f)) => {
            (f64::MAX / (16.0 * a.max(f64::MIN_POSITIVE) * f.max(1.0))).min(f64::MAX)
        }
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::Magnitude;

    /// The largest magnitude of numbers of either sign (over the vectorized body and its
    /// remainder), and `None` when one of them is infinite or NaN, wherever it sits.
    #[test]
    fn magnitude_is_the_largest_absolute_value_or_not_finite() {
        let mut x: [f64; 11] = core::array::from_fn(|i| (i as f64 - 5.0) * 0.75);
        x[3] = -1e300;
        assert_eq!(Magnitude::default().of(&x).finite(), Some(1e300));
        assert_eq!(Magnitude::default().of(&x[4..]).finite(), Some(3.75));
        assert_eq!(Magnitude::default().of(&[]).finite(), Some(0.0));
        for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN, -f64::NAN] {
            for at in [0, 6, 10] {
                let mut y = x;
                y[at] = bad;
                assert_eq!(Magnitude::default().of(&y).finite(), None, "{bad} at {at}");
                let split = Magnitude::default().of(&y[..5]).of(&y[5..]);
                assert_eq!(split.finite(), None, "{bad} at {at}, in two parts");
            }
        }
    }
}
