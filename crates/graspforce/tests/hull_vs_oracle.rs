//! The offline polytope against the paper's own search over 6-subsets (Section IV-A,
//! Proposition 2; `common::subset_hull`): the same vertices of the polar polytope (facets
//! of conv{w_k}, each as its set of incident wrenches, `W_{l,1}`) and the same adjacency
//! (`U_l`), on the paper's grasps, random force-closure grasps and symmetric ones, all
//! with K <= 36 primitive wrenches so that C(K, 6) stays small. Unlike
//! `hull_vs_qhull.rs`, this needs no feature.

mod common;

use common::subset_hull::{Hull, subset_hull};
use common::table_hull::{assert_same_sets, table_hull};
use common::*;
use graspforce::prelude::*;
use graspforce::{ForceTable, Grasp, GraspSpec};
use rand::SeedableRng;
use rand::rngs::StdRng;

/// The library's polytope for `spec` against the subset search on wrenches computed
/// independently from the spec; returns the number of vertices.
fn compare(name: &str, spec: &GraspSpec) -> usize {
    compare_with(name, spec, |_| {})
}

/// As [`compare`], with `perturb` applied to the oracle's hull first (to show that the
/// comparison can fail).
fn compare_with(name: &str, spec: &GraspSpec, perturb: impl FnOnce(&mut Hull)) -> usize {
    let grasp = Grasp::from_spec(spec, name).unwrap();
    let table = ForceTable::build(&grasp).unwrap_or_else(|e| panic!("{name}: {e}"));
    table
        .polytope()
        .validate(&table.wrenches().wrench)
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let theirs = independent_wrenches(spec);
    let library_wrenches = &table.wrenches().wrench;
    assert_eq!(
        library_wrenches.len(),
        theirs.len(),
        "{name}: number of primitive wrenches"
    );
    for (a, b) in library_wrenches.iter().zip(&theirs) {
        for i in 0..6 {
            assert!(
                (a[i] - b[i]).abs() <= 1e-12 * (1.0 + b[i].abs()),
                "{name}: primitive wrench {a:?} != {b:?}"
            );
        }
    }
    let mut oracle = subset_hull(&theirs);
    perturb(&mut oracle);
    let ours = table_hull(name, &table);
    let n = table.vertices().len();
    assert_eq!(
        n,
        oracle.facets.len(),
        "{name}: {n} vertices, the subset search {}",
        oracle.facets.len()
    );
    assert_same_sets(name, "incidence sets", &ours.facets, &oracle.facets);
    assert_same_sets(name, "adjacent pairs", &ours.adjacency, &oracle.adjacency);
    eprintln!(
        "{name}: {} contacts, {} sides, K = {}, {n} vertices, {} adjacent pairs",
        spec.contacts.len(),
        spec.friction_sides,
        theirs.len(),
        ours.adjacency.len()
    );
    n
}

#[test]
fn paper_grasps_with_small_cones_match_the_subset_search() {
    for sides in [4, 6] {
        compare(
            &format!("grasp (a), {sides} sides"),
            &paper_a().with_sides(sides).to_spec(),
        );
    }
    // Five contacts: K = 30 at six sides.
    for sides in [4, 6] {
        compare(
            &format!("grasp (b), {sides} sides"),
            &paper_b().with_sides(sides).to_spec(),
        );
    }
}

#[test]
fn grasp_a_with_nine_sides_matches_the_subset_search() {
    compare("grasp (a), 9 sides", &paper_a().with_sides(9).to_spec());
}

/// Random force-closure grasps of 3–6 contacts with 3–6 sides and K <= 36: those of the
/// shared generator that are small enough, and some with three-sided cones.
fn small_random_grasps() -> Vec<GraspSpec> {
    let mut specs: Vec<GraspSpec> = random_grasps(72, 20261215)
        .into_iter()
        .filter(|s| s.friction_sides <= 6 && s.contacts.len() * s.friction_sides <= 36)
        .collect();
    let mut rng = StdRng::seed_from_u64(3);
    specs.extend((3..=6).map(|m| random_grasp(&mut rng, m, 3)));
    specs
}

#[test]
fn random_force_closure_grasps_match_the_subset_search() {
    let specs = small_random_grasps();
    assert!(
        specs.len() >= 20,
        "only {} small random grasps",
        specs.len()
    );
    for (i, spec) in specs.iter().enumerate() {
        compare(&format!("random grasp {i}"), spec);
    }
}

#[test]
fn symmetric_grasps_match_the_subset_search() {
    for (name, mut spec) in symmetric_grasps() {
        // The cube's six contacts at eight sides would give K = 48.
        let m = spec.contacts.len();
        spec.friction_sides = spec.friction_sides.min(36 / m);
        compare(name, &spec);
        if spec.friction_sides != 4 {
            spec.friction_sides = 4;
            compare(&format!("{name}, 4 sides"), &spec);
        }
    }
}

/// The message of a panic caught by `catch_unwind`.
fn panic_message(payload: Box<dyn std::any::Any + Send>) -> String {
    match payload.downcast::<String>() {
        Ok(s) => *s,
        Err(p) => p
            .downcast_ref::<&str>()
            .map_or_else(String::new, |s| s.to_string()),
    }
}

/// The comparison is not vacuous: one facet with a wrench fewer, or one adjacent pair
/// fewer, on the oracle's side makes it fail, and for that reason.
#[test]
fn the_comparison_fails_when_the_oracle_is_perturbed() {
    let spec = paper_a().with_sides(4).to_spec();
    let facet = std::panic::catch_unwind(|| {
        compare_with("grasp (a), a facet perturbed", &spec, |h| {
            let mut f = h.facets.pop_first().unwrap();
            f.pop();
            h.facets.insert(f);
        })
    });
    let message = panic_message(facet.expect_err("a perturbed facet went unnoticed"));
    assert!(message.contains("incidence sets differ"), "{message}");
    let pair = std::panic::catch_unwind(|| {
        compare_with("grasp (a), an adjacent pair dropped", &spec, |h| {
            h.adjacency.pop_first();
        })
    });
    let message = panic_message(pair.expect_err("a dropped adjacent pair went unnoticed"));
    assert!(message.contains("adjacent pairs differ"), "{message}");
}
