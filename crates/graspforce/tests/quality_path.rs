//! The quality-only offline path ([`Facets`]) on 800 random grasps (3–10 contacts, 3–16
//! cone sides; four in five of point contacts, one in five mixing the contact models),
//! against the full build and against tools that share nothing with the library:
//!
//! - the full build ([`ForceTable::build`]): the same outcome (both built, or both refused
//!   with the same kind of error), the same vertices in the same order to 1e-12 relative,
//!   the same [`Quality`] (epsilon to 1e-12 relative), and sigma of [`Facets::sigma`]
//!   equal to the table's walk ([`Walk`]) to 1e-9;
//! - force closure by LPs (microlp, `common::lp_closure_cost` on the generators computed in
//!   `common::models`): a grasp they find force-closure is built or refused as degenerate,
//!   one they find not force-closure is refused, and the unresisted wrench of a refusal is
//!   one the generators cannot balance (an LP finds no balancing forces, or only at a cost
//!   above a million times that of the unit wrench);
//! - each vertex `u_l` a facet of conv{w_k}, checked here: every `w_k·u_l <= 1`, the
//!   wrenches with `w_k·u_l = 1` span R⁶ and determine `u_l`, and no two vertices have the
//!   same ones;
//! - sigma equal to the optimum of the dual LP (eq. 14, microlp) to 1e-9 relative, for
//!   random wrenches and for epsilon times the hardest external wrench, where it must be 1:
//!   the boundary of the hull lies epsilon away along that wrench, in the scaled norm
//!   `sqrt(|f|² + |τ / ρ|²)` in which the hardest wrench has unit length;
//! - on the grasps with at most 24 primitive wrenches, the facets of the 6-subset search
//!   (`common::subset_hull`, the paper's Proposition 2): the same incidence sets, and
//!   epsilon the distance to the nearest of them to 1e-9 relative;
//! - with the `qhull-compare` feature, on 800 more, qhull's facets merged by incidence set
//!   (the same sets, so no facet is missing), qhull's least facet distance (epsilon to
//!   1e-9 relative) and its verdict on force closure.
//!
//! `K`, the number of primitive wrenches, is at most 64, and at most 128 for one grasp in
//! 25, so that the comparison runs in seconds in release.

mod common;

use common::models::{MixedOptions, Model, model_wrenches, random_mixed_grasp};
use common::subset_hull::{facet_point, subset_hull};
use common::{W6, grasp_length, lp_closure_cost, lp_options, lp_sigma, oracle_scale};
use common::{random_candidate, random_wrenches, rel};
use graspforce::prelude::*;
use graspforce::{Error, Facets, ForceTable, Grasp, GraspSpec, Quality, Solution};
use graspforce::{Vec6, Walk};
use microlp::{ComparisonOp, OptimizationDirection, Problem};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::collections::{BTreeSet, HashSet};

/// Grasps per shard; the shards run in parallel.
const PER_SHARD: usize = 400;

/// The seeds of the two shards (800 grasps).
const SHARDS: [u64; 2] = [15_001, 15_002];

/// The subset search's limit on `K` here (C(24, 6) = 134,596 subsets).
const SUBSET_K: usize = 24;

/// A unit vector, uniformly distributed (by rejection).
/// The `i`-th grasp of a shard: `K <= 64`, or `K <= 128` one time in 25; point contacts
/// four times in five, the models mixed otherwise.
fn draw(rng: &mut StdRng, i: usize) -> GraspSpec {
    let max_k = if i % 25 == 24 { 128 } else { 64 };
    if i % 5 == 2 {
        return random_mixed_grasp(
            rng,
            &MixedOptions {
                contacts: (3, 10),
                sides: (3, 16),
                max_wrenches: max_k,
                circumscribed: 0.2,
            },
        );
    }
    let m = rng.random_range(3..=10);
    let sides = rng.random_range(3..=(max_k / m).min(16));
    random_candidate(rng, m, sides)
}

/// The LPs' verdict on force closure: `Some(true)` with a margin (closure cost below 1e6),
/// `Some(false)` when some direction cannot be produced at all, `None` in between or when
/// the LP solver could not decide.
fn lp_verdict(spec: &GraspSpec, prim: &[W6]) -> Option<bool> {
    match lp_closure_cost(spec, prim)? {
        c if c < 1e6 => Some(true),
        c if c.is_infinite() => Some(false),
        _ => None,
    }
}

/// The least `Σ λ_k` with `Σ λ_k w_k = target`, `λ >= 0`, the target of unit length in
/// the oracle's scaled units, by microlp (sigma of eq. 3 for the hand wrench `target`):
/// infinite when the LP is infeasible, `None` when the LP solver fails otherwise.
fn balance_cost(spec: &GraspSpec, prim: &[W6], target: &W6) -> Option<f64> {
    let s = oracle_scale(spec);
    let size = norm(&scale_wrench(target, &s));
    let mut lp = Problem::new(OptimizationDirection::Minimize);
    let lam: Vec<_> = (prim.iter())
        .map(|_| lp.add_var(1.0, (0.0, f64::INFINITY)))
        .collect();
    for r in 0..6 {
        lp.add_constraint(
            lam.iter().zip(prim).map(|(&v, wk)| (v, wk[r] * s[r])),
            ComparisonOp::Eq,
            target[r] * s[r] / size,
        );
    }
    match lp.solve_with(lp_options()) {
        Ok(outcome) => Some(outcome.into_solution().ok()?.objective()),
        Err(microlp::Error::Infeasible) => Some(f64::INFINITY),
        Err(_) => None,
    }
}

/// `ρ`, the farthest contact's distance from the object origin (1 if all sit there),
/// computed here.
fn rho(spec: &GraspSpec) -> f64 {
    let r = grasp_length(spec);
    if r > 0.0 { r } else { 1.0 }
}

/// The length of `w` in the scaled norm `sqrt(|f|² + |τ / ρ|²)`.
fn scaled_norm(w: &W6, rho: f64) -> f64 {
    (0..6)
        .map(|i| if i < 3 { w[i] } else { w[i] / rho })
        .map(|x| x * x)
        .sum::<f64>()
        .sqrt()
}

/// `1 /` the distance of the facet `w·u = 1` from the origin in the scaled norm:
/// `|(u_f, ρ u_τ)|`.
fn reach(u: &Vec6, rho: f64) -> f64 {
    scaled_norm(
        &[
            u[0],
            u[1],
            u[2],
            u[3] * rho * rho,
            u[4] * rho * rho,
            u[5] * rho * rho,
        ],
        rho,
    )
}

fn norm(w: &W6) -> f64 {
    w.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn dot(a: &W6, b: &W6) -> f64 {
    (0..6).map(|i| a[i] * b[i]).sum()
}

/// A wrench in the oracle's scaled coordinates `w' = S w`, and a polar vertex in the dual
/// ones `u' = S^{-1} u` (so that `w'·u' = w·u`).
fn scale_wrench(w: &W6, s: &W6) -> W6 {
    std::array::from_fn(|i| w[i] * s[i])
}

fn scale_vertex(u: &Vec6, s: &W6) -> W6 {
    std::array::from_fn(|i| u[i] / s[i])
}

/// How far a vertex may lie outside `w_k·u <= 1`, and a wrench off its facet yet counted on
/// it: `|1 − w'_k·u'| <= INCIDENT (1 + |w'_k| |u'|)` in the oracle's scaled coordinates.
const INCIDENT: f64 = 1e-9;

/// Checks that each vertex is a facet of conv{w_k} (module docs) and returns the facets'
/// incidence sets, in the order of the vertices.
fn facet_sets(name: &str, prim: &[W6], vertices: &[Vec6], s: &W6) -> Vec<Vec<u32>> {
    let w: Vec<W6> = prim.iter().map(|wk| scale_wrench(wk, s)).collect();
    let mut sets = Vec::with_capacity(vertices.len());
    for (l, u) in vertices.iter().enumerate() {
        let u = scale_vertex(u, s);
        let un = norm(&u);
        let mut set = Vec::new();
        for (k, wk) in w.iter().enumerate() {
            let slack = 1.0 - dot(wk, &u);
            let tol = INCIDENT * (1.0 + norm(wk) * un);
            assert!(
                slack >= -tol,
                "{name}: vertex {l} violates w_{k}·u <= 1 by {:e}",
                -slack
            );
            if slack <= tol {
                set.push(k as u32);
            }
        }
        // The incident wrenches span R⁶, and u is the one solution of their equations.
        let rows: Vec<W6> = set.iter().map(|&k| w[k as usize]).collect();
        let x = facet_point(&rows).unwrap_or_else(|| {
            panic!(
                "{name}: vertex {l}: its {} incident wrenches do not span R⁶",
                set.len()
            )
        });
        let off = norm(&std::array::from_fn(|i| x[i] - u[i]));
        assert!(
            off <= 1e-9 * un,
            "{name}: vertex {l} is {:e} (relative) from the point its facet's wrenches fix",
            off / un
        );
        sets.push(set);
    }
    let distinct: BTreeSet<&Vec<u32>> = sets.iter().collect();
    assert_eq!(
        distinct.len(),
        sets.len(),
        "{name}: two vertices have the same incident wrenches"
    );
    sets
}

/// epsilon from the facets the 6-subset search finds: the least distance from the origin
/// to a facet hyperplane, in the scaled norm (moments divided by `ρ`).
fn subset_epsilon(sets: &BTreeSet<Vec<u32>>, prim: &[W6], rho: f64) -> f64 {
    let scaled: Vec<W6> = (prim.iter())
        .map(|w| [w[0], w[1], w[2], w[3] / rho, w[4] / rho, w[5] / rho])
        .collect();
    sets.iter()
        .map(|set| {
            let rows: Vec<W6> = set.iter().map(|&k| scaled[k as usize]).collect();
            1.0 / norm(&facet_point(&rows).expect("a facet of the subset search spans R⁶"))
        })
        .fold(f64::INFINITY, f64::min)
}

/// What a shard saw.
#[derive(Debug, Default)]
struct Tally {
    drawn: usize,
    /// Built by both paths.
    built: usize,
    /// Refused by both as not force-closure.
    not_closure: usize,
    /// Of those, the LPs' verdict too (the others were undecided by them).
    not_closure_by_lp: usize,
    /// Refused by both as degenerate.
    refused: usize,
    /// The LPs undecided.
    undecided: usize,
    /// Built grasps with contacts of more than one model.
    mixed_built: usize,
    /// Built grasps compared with the subset search.
    subset: usize,
    /// The most vertices, and the largest `K`, of a built grasp.
    most_vertices: usize,
    largest_k: usize,
    /// Sigmas compared with the walk and the LP.
    sigmas: usize,
    /// The worst relative differences: vertices from the full build's, epsilon from the
    /// full build's, sigma from the walk's and from the LP's, the LP's sigma along the
    /// hardest wrench from 1, epsilon from the subset search's.
    vertex: f64,
    epsilon: f64,
    walk: f64,
    lp: f64,
    hardest: f64,
    subset_epsilon: f64,
}

/// The same kind of error.
fn same_kind(a: &Error, b: &Error) -> bool {
    std::mem::discriminant(a) == std::mem::discriminant(b)
}

/// One grasp, checked as the module docs say.
fn check(name: &str, spec: &GraspSpec, rng: &mut StdRng, t: &mut Tally) {
    let grasp = Grasp::from_spec(spec, name).unwrap_or_else(|e| panic!("{name}: {e}"));
    let prim = model_wrenches(spec);
    let verdict = lp_verdict(spec, &prim);
    if verdict.is_none() {
        t.undecided += 1;
    }
    let (facets, table) = match (Facets::build(&grasp), ForceTable::build(&grasp)) {
        (Ok(f), Ok(table)) => (f, table),
        (Err(a), Err(b)) => {
            assert!(
                same_kind(&a, &b),
                "{name}: the quality path refuses with `{a}`, the full build with `{b}`"
            );
            match a {
                Error::NotForceClosure { unresisted, .. } => {
                    assert_ne!(
                        verdict,
                        Some(true),
                        "{name}: force-closure by the LPs, but refused: {a}\n{spec:?}"
                    );
                    t.not_closure += 1;
                    t.not_closure_by_lp += usize::from(verdict == Some(false));
                    if let Some(w) = unresisted {
                        let cost = balance_cost(spec, &prim, &w.map(|x| -x));
                        assert!(
                            cost.is_none_or(|c| c >= 1e6),
                            "{name}: the unresisted external wrench {w:?} is balanced at a \
                             cost of {cost:?}\n{spec:?}"
                        );
                    }
                }
                Error::Degenerate { .. } => t.refused += 1,
                e => panic!("{name}: refused with {e}\n{spec:?}"),
            }
            return;
        }
        (Ok(_), Err(b)) => panic!("{name}: the quality path builds, the full build says {b}"),
        (Err(a), Ok(_)) => panic!("{name}: the full build builds, the quality path says {a}"),
    };
    assert_ne!(
        verdict,
        Some(false),
        "{name}: not force-closure by the LPs, but built\n{spec:?}"
    );
    t.built += 1;
    t.largest_k = t.largest_k.max(prim.len());
    let models: HashSet<Model> = spec.contacts.iter().map(Model::of).collect();
    t.mixed_built += usize::from(models.len() > 1);
    let s = oracle_scale(spec);

    // The full build's vertices, in its order.
    let (ours, full) = (facets.vertices(), table.vertices());
    assert_eq!(
        ours.len(),
        full.len(),
        "{name}: {} vertices, the full build {}",
        ours.len(),
        full.len()
    );
    assert_eq!(facets.len(), ours.len());
    assert!(!facets.is_empty());
    t.most_vertices = t.most_vertices.max(ours.len());
    for (l, (a, b)) in ours.iter().zip(full).enumerate() {
        let (a, b) = (scale_vertex(a, &s), scale_vertex(b, &s));
        let d = norm(&std::array::from_fn(|i| a[i] - b[i])) / norm(&b);
        assert!(
            d <= 1e-12,
            "{name}: vertex {l} is {d:e} (relative) from the full build's"
        );
        t.vertex = t.vertex.max(d);
    }

    // The full build's quality.
    let (q, qt) = (facets.quality(), Quality::of(&table));
    let rho = rho(spec);
    assert_eq!(q.torque_scale, qt.torque_scale, "{name}");
    assert!(
        rel(q.torque_scale, rho) <= 1e-15,
        "{name}: rho {}",
        q.torque_scale
    );
    let e = rel(q.epsilon, qt.epsilon);
    assert!(
        e <= 1e-12,
        "{name}: epsilon {} but the full build's {} (relative {e:e})",
        q.epsilon,
        qt.epsilon
    );
    t.epsilon = t.epsilon.max(e);
    let h = q.hardest_external_wrench;
    if q.nearest_vertex == qt.nearest_vertex {
        let qh = qt.hardest_external_wrench;
        let d = scaled_norm(&std::array::from_fn(|i| h[i] - qh[i]), rho);
        assert!(d <= 1e-12, "{name}: the hardest wrench differs by {d:e}");
    } else {
        // A tie: two facets at the same distance.
        let (a, b) = (
            reach(&ours[q.nearest_vertex as usize], rho),
            reach(&ours[qt.nearest_vertex as usize], rho),
        );
        assert!(
            rel(a, b) <= 1e-12,
            "{name}: nearest vertex {} but the full build's {}",
            q.nearest_vertex,
            qt.nearest_vertex
        );
    }
    let len = scaled_norm(&h, rho);
    assert!(
        (len - 1.0).abs() <= 1e-12,
        "{name}: the hardest wrench has scaled length {len}"
    );

    // Each vertex a facet.
    let sets = facet_sets(name, &prim, ours, &s);

    // sigma against the walk and the LP, for random wrenches.
    let mut walk = Walk::new(&table);
    let mut sol = Solution::new(&table);
    let force = spec.contacts.iter().map(|c| c.max_force).sum::<f64>();
    for w_ext in random_wrenches(rng, 4, force, grasp_length(spec)) {
        let sigma = facets
            .sigma(&w_ext)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        walk.solve(&w_ext, &mut sol)
            .unwrap_or_else(|e| panic!("{name}: walk: {e}"));
        let e = rel(sigma, sol.sigma);
        assert!(
            e <= 1e-9,
            "{name}: sigma {sigma} but the walk's {} (w_ext {w_ext:?})",
            sol.sigma
        );
        t.walk = t.walk.max(e);
        let want = lp_sigma(spec, &prim, &w_ext.map(|x| -x));
        let e = rel(sigma, want);
        assert!(
            e <= 1e-9,
            "{name}: sigma {sigma} but the LP's {want} (w_ext {w_ext:?})\n{spec:?}"
        );
        t.lp = t.lp.max(e);
        t.sigmas += 1;
    }

    // epsilon along the hardest wrench: the boundary is epsilon away.
    let at = h.map(|x| -x * q.epsilon);
    let sigma = lp_sigma(spec, &prim, &at);
    let e = (sigma - 1.0).abs();
    assert!(
        e <= 1e-9,
        "{name}: the LP's sigma for epsilon times the hardest wrench is {sigma}, not 1"
    );
    t.hardest = t.hardest.max(e);

    // The subset search's facets and epsilon.
    if prim.len() <= SUBSET_K {
        let hull = subset_hull(&prim);
        let ours: BTreeSet<Vec<u32>> = sets.into_iter().collect();
        assert_eq!(
            ours.len(),
            hull.facets.len(),
            "{name}: {} facets, the subset search {}",
            ours.len(),
            hull.facets.len()
        );
        assert!(
            ours == hull.facets,
            "{name}: incidence sets differ from the subset search's"
        );
        let want = subset_epsilon(&hull.facets, &prim, rho);
        let e = rel(q.epsilon, want);
        assert!(
            e <= 1e-9,
            "{name}: epsilon {} but the subset search's nearest facet is {want} away",
            q.epsilon
        );
        t.subset_epsilon = t.subset_epsilon.max(e);
        t.subset += 1;
    }
}

/// Draws and checks one shard's grasps.
fn shard(seed: u64) -> Tally {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut t = Tally::default();
    for i in 0..PER_SHARD {
        let spec = draw(&mut rng, i);
        t.drawn += 1;
        check(
            &format!("grasp {i} of seed {seed}"),
            &spec,
            &mut rng,
            &mut t,
        );
    }
    eprintln!(
        "seed {seed}: {} grasps: {} built ({} mixing models, {} against the subset search; \
         up to {} vertices, K up to {}), {} not force-closure ({} by the LPs), {} refused as \
         degenerate, {} undecided by the LPs",
        t.drawn,
        t.built,
        t.mixed_built,
        t.subset,
        t.most_vertices,
        t.largest_k,
        t.not_closure,
        t.not_closure_by_lp,
        t.refused,
        t.undecided
    );
    eprintln!(
        "seed {seed}: worst relative differences: vertices {:e}, epsilon {:e} (full build), \
         sigma {:e} (walk), {:e} (LP, {} wrenches), hardest wrench's LP sigma from 1 {:e}, \
         epsilon {:e} (subset search)",
        t.vertex, t.epsilon, t.walk, t.lp, t.sigmas, t.hardest, t.subset_epsilon
    );
    assert_eq!(
        t.built + t.not_closure + t.refused,
        t.drawn,
        "seed {seed}: {t:?}"
    );
    t
}

/// The checks on each shard; together at least 500 of the 800 grasps are built and
/// checked, some of each kind.
fn run_shard(seed: u64) {
    let t = shard(seed);
    assert!(t.built >= 250, "seed {seed}: only {} built", t.built);
    assert!(t.not_closure_by_lp >= 5, "seed {seed}: {t:?}");
    assert!(t.mixed_built >= 10, "seed {seed}: {t:?}");
    assert!(t.subset >= 30, "seed {seed}: {t:?}");
    assert!(t.refused * 20 <= t.drawn, "seed {seed}: {t:?}");
}

#[test]
fn random_grasps_agree_with_the_full_build_and_the_oracles_shard_1() {
    run_shard(SHARDS[0]);
}

#[test]
fn random_grasps_agree_with_the_full_build_and_the_oracles_shard_2() {
    run_shard(SHARDS[1]);
}

/// The least distance from the origin to a facet of qhull's hull of the wrenches in the
/// scaled norm (moments divided by `ρ`), negative when the origin is outside; `None` when
/// qhull cannot build the hull (wrenches that do not span R⁶).
#[cfg(feature = "qhull-compare")]
fn qhull_epsilon(prim: &[W6], rho: f64) -> Option<f64> {
    let pts: Vec<Vec<f64>> = (prim.iter())
        .map(|w| vec![w[0], w[1], w[2], w[3] / rho, w[4] / rho, w[5] / rho])
        .collect();
    let qh = qhull::Qh::builder()
        .compute(true)
        .build_from_iter(pts)
        .ok()?;
    // Unit normals pointing out: each facet is n·x + offset = 0, the hull on the side
    // where n·x + offset <= 0, so the origin is -offset inside it.
    Some(
        qh.facets()
            .map(|f| -f.offset())
            .fold(f64::INFINITY, f64::min),
    )
}

/// One shard of grasps against qhull: each built grasp's facets (the incidence sets of its
/// vertices) are qhull's facets merged by incidence set, epsilon is qhull's least facet
/// distance, and qhull puts the origin strictly inside; a grasp refused as not
/// force-closure that the LPs find not force-closure has the origin outside or on qhull's
/// hull, or wrenches qhull cannot build a hull of.
#[cfg(feature = "qhull-compare")]
fn qhull_shard(seed: u64) {
    let mut rng = StdRng::seed_from_u64(seed);
    let (mut built, mut open, mut refused, mut worst) = (0, 0, 0, 0.0f64);
    // Not force-closure by the LPs too: qhull's hull without the origin inside, or none.
    let (mut outside, mut flat) = (0, 0);
    for i in 0..PER_SHARD {
        let spec = draw(&mut rng, i);
        let name = format!("grasp {i} of seed {seed}");
        let grasp = Grasp::from_spec(&spec, &name).unwrap();
        let prim = model_wrenches(&spec);
        let rho = rho(&spec);
        match Facets::build(&grasp) {
            Ok(facets) => {
                built += 1;
                let s = oracle_scale(&spec);
                let ours: BTreeSet<Vec<u32>> = facet_sets(&name, &prim, facets.vertices(), &s)
                    .into_iter()
                    .collect();
                let q = common::qhull_hull(&spec, &prim);
                assert_eq!(
                    ours.len(),
                    q.facets.len(),
                    "{name}: {} facets, qhull {}",
                    ours.len(),
                    q.facets.len()
                );
                let extra = ours.difference(&q.facets).count();
                let missing = q.facets.difference(&ours).count();
                assert!(
                    extra == 0 && missing == 0,
                    "{name}: {extra} of our facets are not qhull's, {missing} of qhull's not ours"
                );
                let epsilon = facets.quality().epsilon;
                let want = qhull_epsilon(&prim, rho).expect("qhull builds the hull");
                let e = rel(epsilon, want);
                assert!(
                    e <= 1e-9,
                    "{name}: epsilon {epsilon} but qhull's nearest facet is {want} away"
                );
                worst = worst.max(e);
            }
            Err(Error::NotForceClosure { .. }) => {
                open += 1;
                if lp_verdict(&spec, &prim) == Some(false) {
                    let size = prim.iter().map(|w| scaled_norm(w, rho)).fold(0.0, f64::max);
                    match qhull_epsilon(&prim, rho) {
                        Some(e) => {
                            assert!(
                                e <= 1e-9 * size,
                                "{name}: not force-closure, but qhull's hull has the origin \
                                 {e} inside"
                            );
                            outside += 1;
                        }
                        None => flat += 1,
                    }
                }
            }
            Err(Error::Degenerate { .. }) => refused += 1,
            Err(e) => panic!("{name}: {e}"),
        }
    }
    eprintln!(
        "seed {seed}: {PER_SHARD} grasps: {built} built and equal to qhull's hull (epsilon to \
         {worst:e} relative), {open} not force-closure ({outside} of them by the LPs with the \
         origin outside qhull's hull, {flat} with wrenches qhull finds flat), {refused} refused \
         as degenerate"
    );
    assert!(built >= 250, "seed {seed}: only {built} built");
    assert!(outside >= 20, "seed {seed}: only {outside} checked outside");
}

#[cfg(feature = "qhull-compare")]
#[test]
fn random_grasps_have_qhulls_facets_shard_1() {
    qhull_shard(15_011);
}

#[cfg(feature = "qhull-compare")]
#[test]
fn random_grasps_have_qhulls_facets_shard_2() {
    qhull_shard(15_012);
}
