//! The batch entry point (`graspforce::batch`): one answer per grasp in input order, each
//! equal to the single-grasp answer, force closure as the LP oracle decides it, epsilon as
//! the facets of the 6-subset search put it, sigma as the dual LP gives it; grasps that are
//! not force-closure are answers and other failures are per-grasp errors.

mod common;

use common::subset_hull::{facet_point, subset_hull};
use common::{
    W6, independent_wrenches, lp_force_closure, lp_sigma, random_grasp, random_wrenches, rel,
};
use graspforce::batch::{evaluate, evaluate_with};
use graspforce::prelude::*;
use graspforce::{BuildOptions, ContactSpec, Error, ForceTable, Grasp, GraspSpec, Quality};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// `m` contacts that all push from below (normals along +z): the hand cannot pull the
/// object down, so no grasp of this kind is force-closure.
fn from_below(rng: &mut StdRng, m: usize, sides: usize) -> GraspSpec {
    let contacts = (0..m)
        .map(|_| ContactSpec {
            position: [
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                -1.0,
            ],
            normal: [0.0, 0.0, 1.0],
            friction: rng.random_range(0.2..1.0),
            max_force: 10.0,
            tangent: None,
            ..Default::default()
        })
        .collect();
    GraspSpec {
        friction_sides: sides,
        contacts,
        ..Default::default()
    }
}

/// A mixed batch: force-closure grasps of 3-6 contacts and 3-10 sides, every fifth replaced
/// by one that is not force-closure (two contacts, or all pushing from below).
fn mixed_batch(count: usize, seed: u64) -> Vec<GraspSpec> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..count)
        .map(|i| {
            let m = rng.random_range(3..=6);
            let sides = rng.random_range(3..=10);
            match i % 10 {
                4 => random_grasp_unchecked(&mut rng, 2, sides),
                9 => from_below(&mut rng, m, sides),
                _ => random_grasp(&mut rng, m, sides),
            }
        })
        .collect()
}

/// Two contacts: a random force-closure grasp's first two, never force-closure with point
/// contacts (no torsion about the line through them).
fn random_grasp_unchecked(rng: &mut StdRng, m: usize, sides: usize) -> GraspSpec {
    let mut spec = random_grasp(rng, 3, sides);
    spec.contacts.truncate(m);
    spec
}

fn grasps(specs: &[GraspSpec]) -> Vec<Grasp> {
    specs
        .iter()
        .enumerate()
        .map(|(i, s)| Grasp::from_spec(s, &format!("grasp {i}")).unwrap())
        .collect()
}

#[test]
fn each_answer_is_the_single_grasp_answer_and_the_oracles() {
    let specs = mixed_batch(120, 15);
    let grasps = grasps(&specs);
    let mut rng = StdRng::seed_from_u64(1515);
    let w_ext: W6 = random_wrenches(&mut rng, 1, 5.0, 1.0)[0];
    let bare = evaluate(&grasps, None);
    let loaded = evaluate(&grasps, Some(&w_ext));
    assert_eq!(bare.len(), grasps.len());
    assert_eq!(loaded.len(), grasps.len());
    let (mut closed, mut open) = (0, 0);
    for (i, ((spec, grasp), (a, b))) in specs
        .iter()
        .zip(&grasps)
        .zip(bare.iter().zip(&loaded))
        .enumerate()
    {
        let a = a.as_ref().unwrap_or_else(|e| panic!("grasp {i}: {e}"));
        let b = b.as_ref().unwrap_or_else(|e| panic!("grasp {i}: {e}"));
        let prim = independent_wrenches(spec);
        // Two point contacts never resist a torsion about the line through them, and the
        // LP on their rank-5 wrenches may not decide.
        let lp = match spec.contacts.len() {
            2 => false,
            _ => {
                lp_force_closure(spec, &prim).unwrap_or_else(|| panic!("grasp {i}: the LP decides"))
            }
        };
        assert_eq!(
            a.force_closure, lp,
            "grasp {i}: force closure against the LP"
        );
        assert_eq!(b.force_closure, lp, "grasp {i}");
        match ForceTable::build(grasp) {
            Ok(table) => {
                closed += 1;
                let q = Quality::of(&table);
                assert_eq!(
                    a.quality,
                    Some(q),
                    "grasp {i}: quality in the batch and alone"
                );
                assert_eq!(b.quality, Some(q), "grasp {i}");
                assert_eq!(a.epsilon(), q.epsilon);
                assert_eq!(a.vertices, Some(table.vertices().len()), "grasp {i}");
                assert_eq!(b.vertices, a.vertices, "grasp {i}");
                assert_eq!(a.sigma, None, "grasp {i}: no wrench, no sigma");
                let sigma = b.sigma.expect("a wrench gives sigma");
                let want = lp_sigma(spec, &prim, &w_ext.map(|x| -x));
                assert!(
                    rel(sigma, want) <= 1e-9,
                    "grasp {i}: sigma {sigma} but the LP says {want}"
                );
                assert!(a.unresisted.is_none());
            }
            Err(Error::NotForceClosure { unresisted, .. }) => {
                open += 1;
                assert_eq!(a.quality, None, "grasp {i}");
                assert_eq!(a.epsilon(), 0.0, "grasp {i}");
                assert_eq!(
                    (a.vertices, a.sigma, b.sigma),
                    (None, None, None),
                    "grasp {i}"
                );
                assert_eq!(a.unresisted, unresisted, "grasp {i}");
            }
            Err(e) => panic!("grasp {i}: {e}"),
        }
    }
    assert!(closed >= 90 && open >= 20, "{closed} closed, {open} open");
}

/// epsilon computed here from the facets the 6-subset search finds: the least distance
/// from the origin to a facet hyperplane `{w~ : w~·u = 1}` of the wrenches in the scaled
/// norm `w~ = (f, τ / ρ)`, `ρ` the farthest contact.
fn oracle_epsilon(spec: &GraspSpec) -> f64 {
    let rho = spec
        .contacts
        .iter()
        .map(|c| c.position.iter().map(|x| x * x).sum::<f64>().sqrt())
        .fold(0.0f64, f64::max);
    let scaled: Vec<W6> = independent_wrenches(spec)
        .iter()
        .map(|w| [w[0], w[1], w[2], w[3] / rho, w[4] / rho, w[5] / rho])
        .collect();
    let hull = subset_hull(&scaled);
    hull.facets
        .iter()
        .map(|set| {
            let rows: Vec<W6> = set.iter().map(|&k| scaled[k as usize]).collect();
            let u = facet_point(&rows).expect("a facet of the subset search spans R⁶");
            1.0 / u.iter().map(|x| x * x).sum::<f64>().sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn epsilon_is_the_distance_to_the_nearest_facet_of_the_subset_search() {
    let mut rng = StdRng::seed_from_u64(1516);
    let specs: Vec<GraspSpec> = (0..40)
        .map(|_| {
            let (m, sides) = [(3, 3), (3, 4), (4, 3), (4, 4), (3, 5)][rng.random_range(0..5)];
            random_grasp(&mut rng, m, sides)
        })
        .collect();
    let answers = evaluate(&grasps(&specs), None);
    for (i, (spec, a)) in specs.iter().zip(&answers).enumerate() {
        let a = a.as_ref().unwrap();
        let want = oracle_epsilon(spec);
        assert!(
            rel(a.epsilon(), want) <= 1e-9,
            "grasp {i}: epsilon {} but the facets say {want}",
            a.epsilon()
        );
    }
}

#[test]
fn failures_are_per_grasp_errors_and_the_rest_go_on() {
    let mut rng = StdRng::seed_from_u64(1517);
    let good = random_grasp(&mut rng, 4, 6);
    let mut thin = good.clone();
    // Cone edges within round-off of each other: refused as degenerate.
    thin.contacts[2].friction = 1e-13;
    let specs = vec![good.clone(), thin, good.clone()];
    let answers = evaluate(&grasps(&specs), None);
    assert!(answers[0].is_ok() && answers[2].is_ok());
    assert_eq!(answers[0].as_ref().unwrap(), answers[2].as_ref().unwrap());
    match &answers[1] {
        Err(e @ Error::Degenerate { contacts, .. }) => {
            assert_eq!(contacts, &vec![3], "{e}");
            assert!(e.to_string().contains("friction"), "{e}");
        }
        other => panic!("the thin cone: {other:?}"),
    }
    // A memory budget too small for any table: every build refused, each with its message,
    // for a budget that holds no vertex at all (a vertex of the quality-only path takes
    // 740 bytes) and for one that holds a few.
    for (max_bytes, words) in [(700, "holds no vertex"), (20_000, "memory budget")] {
        let options = BuildOptions {
            max_bytes,
            ..Default::default()
        };
        let answers = evaluate_with(&grasps(&[good.clone(), good.clone()]), None, &options);
        for a in &answers {
            let e = a.as_ref().unwrap_err();
            assert!(
                matches!(
                    e,
                    Error::OverBudget { .. }
                        | Error::BudgetReached { .. }
                        | Error::PilotOverBudget { .. }
                ),
                "{e}"
            );
            assert!(e.to_string().contains(words), "{e}");
        }
    }
}

#[test]
fn a_pool_of_one_thread_gives_the_same_answers_in_the_same_order() {
    let specs = mixed_batch(30, 1518);
    let grasps = grasps(&specs);
    let w_ext = [0.0, 0.0, -1.0, 0.01, 0.0, 0.0];
    let all = evaluate(&grasps, Some(&w_ext));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let one = pool.install(|| evaluate(&grasps, Some(&w_ext)));
    let key = |r: &graspforce::Result<graspforce::Evaluation>| match r {
        Ok(e) => format!("{e:?}"),
        Err(e) => e.to_string(),
    };
    let all: Vec<String> = all.iter().map(key).collect();
    let one: Vec<String> = one.iter().map(key).collect();
    assert_eq!(all, one);
    assert!(evaluate(&[], None).is_empty());
}
