//! The facets of conv{w_k} by the paper's own search (Section IV-A, Proposition 2): every
//! 6-subset of the primitive wrenches is tried, with nothing shared with the library's
//! pivoting. Exponential in K (C(K, 6) linear systems), so only for small grasps.
//!
//! Why the enumeration is exact. A vertex `u` of the polar polytope (eq. 12) is the
//! intersection of the hyperplanes `H_k` (eq. 15) tight at it, and these span R⁶, so six
//! linearly independent ones among them exist: some 6-subset of its incident wrenches has
//! a nonsingular `M` and eq. 16 returns exactly `u`. Conversely a solution of eq. 16 that
//! satisfies every `w_k·u <= 1` is a vertex (Proposition 2). Trying every subset therefore
//! finds every vertex, and nothing else; the only approximation is the numerical test for
//! "nonsingular", and every facet found here must have come from a subset at least a
//! thousand times better conditioned than that threshold. Each vertex is also confirmed by
//! an LP (eq. 14) in the direction of its facet's centroid, whose optimum is unique and
//! must be that vertex, and the set of vertices by LPs in random directions, whose optima
//! `p(w)` (eq. 13) must be attained at one of them (eq. 17). Adjacency is checked against
//! the face lattice: every ridge lies on exactly two facets, and every facet has at least
//! six ridges.

use super::{W6, dual_lp};
use nalgebra::{DMatrix, DVector, Matrix6, Vector6};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// Facets of conv{w_k}, each as its sorted set of incident wrenches, and the adjacency
/// between them, as ordered pairs of those sets (the smaller first).
pub struct Hull {
    pub facets: BTreeSet<Vec<u32>>,
    pub adjacency: BTreeSet<(Vec<u32>, Vec<u32>)>,
}

/// A 6-subset counts as nonsingular (Proposition 2, condition 1) when the smallest pivot of
/// its fully pivoted LU is at least this fraction of the largest.
pub const MIN_RCOND: f64 = 1e-9;

/// A wrench lies on the hyperplane `w·u = 1` when its distance from it is at most this
/// fraction of its own norm, in whitened coordinates: `|1 - w·u| <= TOL |w| |u|`.
pub const TOL: f64 = 1e-9;

/// Singular values below this fraction of the largest count as zero in rank tests.
const RANK_TOL: f64 = 1e-9;

/// The facets of conv{w_k} and their adjacency, for `K = wrenches.len()` up to about 40.
///
/// Wrench space is first whitened, `w' = Σ^{-1/2} w` with `Σ = (1/K) Σ_k w_k w_kᵀ`: mixed
/// units (mm and N) make it badly scaled, and under the linear map the polar vertex
/// becomes `u' = Σ^{1/2} u` with `w'·u' = w·u`, so incidences, facets and adjacency are
/// unchanged. Then, for every 6-subset with a well-conditioned `M`, eq. 16 (`Mᵀ u = 1`) is
/// solved and `u` kept when `w_k·u <= 1` for every `k`. Solutions are grouped by their
/// incidence set `{k : w_k·u = 1}` (a non-simplicial facet is produced by many subsets),
/// each `u` recomputed by least squares over its whole incidence set. Two facets are
/// adjacent when the wrenches they share span a ridge, that is have rank 5.
///
/// Panics when the grasp is not force closure (the wrenches must span R⁶ and surround
/// the origin) or when one of the consistency checks fails.
pub fn subset_hull(wrenches: &[W6]) -> Hull {
    assert!(
        (7..=40).contains(&wrenches.len()),
        "{} wrenches: the 6-subset search is meant for 7 to 40",
        wrenches.len()
    );
    let w = whiten(wrenches);
    let facets = enumerate(&w);
    assert!(!facets.is_empty(), "no 6-subset gives a vertex");
    for (set, f) in &facets {
        // Each facet came from a 6-subset far from the singularity threshold, so none is
        // likely to hide behind it.
        assert!(
            f.rcond >= 1e3 * MIN_RCOND,
            "facet {set:?}: its best 6-subset has reciprocal condition {:e}",
            f.rcond
        );
        assert_eq!(
            Svd::of(rows(&w, set)).rank(),
            6,
            "facet {set:?}: its incident wrenches do not span R⁶"
        );
        check_by_lp(&w, set, &f.u);
    }
    check_directions(&w, &facets);
    let adjacency = adjacency(&w, &facets);
    Hull {
        facets: facets.into_keys().collect(),
        adjacency,
    }
}

/// A vertex `u` of the polar polytope (in whitened coordinates) and the reciprocal
/// condition number of the best 6-subset that produced it.
struct Facet {
    u: Vector6<f64>,
    rcond: f64,
}

/// `w' = Σ^{-1/2} w`, with `Σ = (1/K) Σ_k w_k w_kᵀ` the second moment of the wrenches
/// about the origin (a linear map, so the origin, and with it eq. 12, is kept). From the
/// SVD `W = U S Vᵀ` of the K×6 matrix of wrenches, `Σ = V S² Vᵀ / K` and
/// `Σ^{-1/2} = √K V S⁻¹ Vᵀ`.
fn whiten(wrenches: &[W6]) -> Vec<Vector6<f64>> {
    let a = DMatrix::from_fn(wrenches.len(), 6, |r, c| wrenches[r][c]);
    let svd = Svd::of(a);
    let (lo, hi) = (svd.s.min(), svd.s.max());
    assert!(
        lo > 1e-10 * hi,
        "the wrenches do not span R⁶ (singular values from {lo:e} to {hi:e})"
    );
    let inv = Matrix6::from_diagonal(&svd.s.map(|x| 1.0 / x));
    let map = svd.v * inv * svd.v.transpose() * (wrenches.len() as f64).sqrt();
    wrenches.iter().map(|w| map * Vector6::from(*w)).collect()
}

/// The thin SVD `A = U diag(s) Vᵀ` of an n×6 matrix by one-sided Jacobi rotations
/// (Hestenes): columns are rotated in pairs until all are orthogonal, accumulating the
/// rotations in `V`; then `s_i` are the column norms. Simple, and accurate to rounding in
/// every singular value relative to the largest, including repeated ones. (nalgebra's
/// bidiagonal SVD returned a decomposition off by 6e-3 in norm for one 6×6 matrix of the
/// tetrahedral grasp, whose singular values come in equal pairs.)
struct Svd {
    /// The rotated columns `A V = U diag(s)`.
    av: DMatrix<f64>,
    s: Vector6<f64>,
    v: Matrix6<f64>,
}

impl Svd {
    fn of(mut a: DMatrix<f64>) -> Svd {
        assert_eq!(a.ncols(), 6);
        let mut v = Matrix6::identity();
        let negligible = (f64::EPSILON * f64::EPSILON) * a.norm_squared();
        for _sweep in 0..64 {
            let mut rotated = false;
            for i in 0..6 {
                for j in i + 1..6 {
                    let alpha = a.column(i).norm_squared();
                    let beta = a.column(j).norm_squared();
                    let gamma = a.column(i).dot(&a.column(j));
                    // Done when the pair is orthogonal to rounding, or one column is
                    // negligible (a zero singular value, well below RANK_TOL).
                    if gamma.abs() <= 8.0 * f64::EPSILON * alpha.sqrt() * beta.sqrt()
                        || alpha.min(beta) <= negligible
                    {
                        continue;
                    }
                    rotated = true;
                    let zeta = (beta - alpha) / (2.0 * gamma);
                    let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                    let c = 1.0 / (1.0 + t * t).sqrt();
                    let s = c * t;
                    for r in 0..a.nrows() {
                        let (x, y) = (a[(r, i)], a[(r, j)]);
                        a[(r, i)] = c * x - s * y;
                        a[(r, j)] = s * x + c * y;
                    }
                    for r in 0..6 {
                        let (x, y) = (v[(r, i)], v[(r, j)]);
                        v[(r, i)] = c * x - s * y;
                        v[(r, j)] = s * x + c * y;
                    }
                }
            }
            if !rotated {
                let s = Vector6::from_fn(|i, _| a.column(i).norm());
                return Svd { av: a, s, v };
            }
        }
        panic!("Jacobi SVD does not converge")
    }

    /// The number of singular values above `RANK_TOL` times the largest.
    fn rank(&self) -> usize {
        let top = self.s.max();
        self.s.iter().filter(|&&x| x > RANK_TOL * top).count()
    }

    /// The singular values, largest first.
    fn sorted(&self) -> [f64; 6] {
        let mut s: [f64; 6] = self.s.into();
        s.sort_by(|a, b| b.total_cmp(a));
        s
    }

    /// The least-squares solution of `A x = b` of least norm, `x = V diag(s)⁺ Uᵀ b`.
    fn solve(&self, b: &DVector<f64>) -> Vector6<f64> {
        let top = self.s.max();
        let mut x = Vector6::zeros();
        for i in 0..6 {
            if self.s[i] > RANK_TOL * top {
                // U_i = (A V)_i / s_i.
                x += self.v.column(i) * (self.av.column(i).dot(b) / (self.s[i] * self.s[i]));
            }
        }
        x
    }
}

/// The wrenches in `set` as the rows of a matrix.
fn rows(w: &[Vector6<f64>], set: &[u32]) -> DMatrix<f64> {
    DMatrix::from_fn(set.len(), 6, |r, c| w[set[r] as usize][c])
}

/// `{k : |1 - w_k·u| <= TOL |w_k| |u|}`, sorted.
fn incidence(w: &[Vector6<f64>], u: &Vector6<f64>) -> Vec<u32> {
    let un = u.norm();
    (0..w.len())
        .filter(|&k| (1.0 - w[k].dot(u)).abs() <= TOL * w[k].norm() * un)
        .map(|k| k as u32)
        .collect()
}

/// The least-squares solution of `w_k·u = 1` over `k` in `set` (exact when `set` lies on
/// one hyperplane and spans R⁶).
fn least_squares(w: &[Vector6<f64>], set: &[u32]) -> Vector6<f64> {
    Svd::of(rows(w, set)).solve(&DVector::from_element(set.len(), 1.0))
}

/// Proposition 2 over every 6-subset, solutions grouped by incidence set.
fn enumerate(w: &[Vector6<f64>]) -> BTreeMap<Vec<u32>, Facet> {
    let k = w.len();
    let norms: Vec<f64> = w.iter().map(|x| x.norm()).collect();
    let ones = Vector6::from_element(1.0);
    let mut facets: BTreeMap<Vec<u32>, Facet> = BTreeMap::new();
    // The incidence set a subset's own solution gave, mapped to the facet it settled on.
    let mut settled: HashMap<Vec<u32>, Vec<u32>> = HashMap::new();
    // Feasibility is checked in this order; a wrench that cut off a candidate moves to the
    // front, since it is likely to cut off the next one too.
    let mut order: Vec<usize> = (0..k).collect();
    let mut c = [0, 1, 2, 3, 4, 5];
    loop {
        // Rows of Mᵀ are the six wrenches, so Mᵀ u = 1 is eq. 16.
        let mt = Matrix6::from_fn(|r, col| w[c[r]][col]);
        let lu = mt.full_piv_lu();
        let pivots = lu.u().diagonal().map(f64::abs);
        let rcond = pivots.min() / pivots.max();
        if rcond >= MIN_RCOND {
            let u = lu.solve(&ones).expect("nonsingular");
            let un = u.norm();
            // A nearly singular M can pass the pivot test with a huge, inaccurate u; the
            // six equations must hold to the same tolerance as every incidence.
            let solved = c
                .iter()
                .all(|&j| (1.0 - w[j].dot(&u)).abs() <= TOL * norms[j] * un);
            if solved {
                // Proposition 2, condition 2: no wrench beyond the hyperplane w·u = 1.
                let cut = order
                    .iter()
                    .position(|&j| w[j].dot(&u) - 1.0 > TOL * norms[j] * un);
                match cut {
                    Some(p) => order.swap(0, p),
                    None => {
                        let raw = incidence(w, &u);
                        let set = settled
                            .entry(raw.clone())
                            .or_insert_with(|| settle(w, raw))
                            .clone();
                        let f = facets.entry(set).or_insert(Facet {
                            u: Vector6::zeros(),
                            rcond: 0.0,
                        });
                        f.rcond = f.rcond.max(rcond);
                    }
                }
            }
        }
        if !next_subset(&mut c, k) {
            break;
        }
    }
    for (set, f) in facets.iter_mut() {
        f.u = least_squares(w, set);
        let un = f.u.norm();
        for (j, x) in w.iter().enumerate() {
            assert!(
                x.dot(&f.u) - 1.0 <= TOL * norms[j] * un,
                "facet {set:?}: wrench {j} is outside it"
            );
        }
    }
    facets
}

/// The incidence set of a feasible solution, made independent of the subset that produced
/// it: `u` is recomputed by least squares over the incidence set until the set repeats.
fn settle(w: &[Vector6<f64>], mut set: Vec<u32>) -> Vec<u32> {
    for _ in 0..8 {
        assert!(
            set.len() >= 6,
            "a feasible solution with only {} incident wrenches",
            set.len()
        );
        let next = incidence(w, &least_squares(w, &set));
        if next == set {
            return set;
        }
        set = next;
    }
    panic!("incidence set {set:?} does not settle")
}

/// The next 6-subset of `0..k` in lexicographic order; false after the last.
fn next_subset(c: &mut [usize; 6], k: usize) -> bool {
    let mut i = 6;
    while i > 0 {
        i -= 1;
        if c[i] < k - 6 + i {
            c[i] += 1;
            for j in i + 1..6 {
                c[j] = c[j - 1] + 1;
            }
            return true;
        }
    }
    false
}

/// The LP (eq. 14) `max d·u` subject to `w_k·u <= 1`: its optimum and an optimal `u`.
fn lp(w: &[Vector6<f64>], d: &Vector6<f64>) -> (f64, Vector6<f64>) {
    let rows: Vec<W6> = w.iter().map(|wk| (*wk).into()).collect();
    let (value, u) = dual_lp(&rows, &(*d).into());
    (value, Vector6::from(u))
}

/// The centroid `c` of a facet's incident wrenches lies in the facet's relative interior,
/// so the LP in direction `c` has the value 1 and the facet's vertex `u` as its only
/// optimum.
fn check_by_lp(w: &[Vector6<f64>], set: &[u32], u: &Vector6<f64>) {
    let c = set.iter().map(|&k| w[k as usize]).sum::<Vector6<f64>>() / set.len() as f64;
    let (value, u_lp) = lp(w, &c);
    assert!(
        (value - 1.0).abs() <= 1e-8,
        "facet {set:?}: the LP in the direction of its centroid gives {value}, not 1"
    );
    assert!(
        (u_lp - u).norm() <= 1e-6 * u.norm(),
        "facet {set:?}: the LP's optimum {u_lp:?} is not its vertex {u:?}"
    );
}

/// In random directions `d`, `p(d)` by the LP equals `max_l d·u_l` over the vertices
/// found (eq. 17): a missing vertex would show in the directions of its normal cone.
fn check_directions(w: &[Vector6<f64>], facets: &BTreeMap<Vec<u32>, Facet>) {
    let mut rng = StdRng::seed_from_u64(6);
    for _ in 0..64 {
        let d = Vector6::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let (value, _) = lp(w, &d);
        let best = facets
            .values()
            .map(|f| d.dot(&f.u))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            (value - best).abs() <= 1e-8 * value.abs(),
            "in direction {d:?} the LP gives {value}, the vertices found {best}"
        );
    }
}

/// Pairs of facets whose shared wrenches have rank 5 (a ridge). Each ridge must lie on
/// exactly two facets, and every facet, a 5-polytope, must have at least six ridges.
fn adjacency(
    w: &[Vector6<f64>],
    facets: &BTreeMap<Vec<u32>, Facet>,
) -> BTreeSet<(Vec<u32>, Vec<u32>)> {
    let sets: Vec<&Vec<u32>> = facets.keys().collect();
    let mut on: Vec<Vec<usize>> = vec![Vec::new(); w.len()];
    for (i, s) in sets.iter().enumerate() {
        for &k in s.iter() {
            on[k as usize].push(i);
        }
    }
    let mut degree = vec![0usize; sets.len()];
    let mut out = BTreeSet::new();
    for i in 0..sets.len() {
        for j in i + 1..sets.len() {
            let shared = intersect(sets[i], sets[j]);
            if shared.len() < 5 {
                continue;
            }
            let s = Svd::of(rows(w, &shared)).sorted();
            assert!(
                s[5] <= RANK_TOL * s[0],
                "facets {:?} and {:?} share wrenches of rank 6",
                sets[i],
                sets[j]
            );
            if s[4] <= RANK_TOL * s[0] {
                continue;
            }
            let holders = on[shared[0] as usize]
                .iter()
                .filter(|&&h| shared.iter().all(|k| sets[h].binary_search(k).is_ok()))
                .count();
            assert_eq!(holders, 2, "ridge {shared:?} lies on {holders} facets");
            degree[i] += 1;
            degree[j] += 1;
            out.insert((sets[i].clone(), sets[j].clone()));
        }
    }
    for (s, d) in sets.iter().zip(&degree) {
        assert!(
            *d >= 6,
            "facet {s:?} has {d} ridges; a 5-polytope has at least 6"
        );
    }
    out
}

/// The common elements of two sorted sets.
fn intersect(a: &[u32], b: &[u32]) -> Vec<u32> {
    let (mut i, mut j) = (0, 0);
    let mut out = Vec::new();
    while i < a.len() && j < b.len() {
        match a[i].cmp(&b[j]) {
            std::cmp::Ordering::Less => i += 1,
            std::cmp::Ordering::Greater => j += 1,
            std::cmp::Ordering::Equal => {
                out.push(a[i]);
                i += 1;
                j += 1;
            }
        }
    }
    out
}

/// The `u` with `w·u = 1` for every row `w` (least squares, by Householder QR of the rows
/// after a column-pivoted QR found their rank): `None` unless the rows span R⁶, the
/// smallest pivot of the pivoted QR at least 1e-9 of the largest.
pub fn facet_point(rows: &[W6]) -> Option<W6> {
    if rows.len() < 6 {
        return None;
    }
    let a = DMatrix::from_fn(rows.len(), 6, |r, c| rows[r][c]);
    let pivoted = a.clone().col_piv_qr().r();
    let d: Vec<f64> = (0..6).map(|i| pivoted[(i, i)].abs()).collect();
    if d[5] < 1e-9 * d[0] {
        return None;
    }
    let qr = a.qr();
    let rhs = qr.q().transpose() * DVector::from_element(rows.len(), 1.0);
    let x = qr.r().solve_upper_triangular(&rhs)?;
    Some(std::array::from_fn(|i| x[i]))
}
