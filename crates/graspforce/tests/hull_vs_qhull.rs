//! The offline polytope against qhull: the same vertices (facets of conv{w_k}, each as its
//! set of incident wrenches) and the same adjacency, on the paper's grasps, on random
//! force-closure grasps and on symmetric ones.

mod common;

use common::*;
use graspforce::{ForceTable, Grasp, GraspSpec};
use std::collections::BTreeSet;

fn compare(name: &str, spec: &GraspSpec) -> usize {
    let grasp = Grasp::from_spec(spec, name).unwrap();
    let table = ForceTable::build(&grasp).unwrap_or_else(|e| panic!("{name}: {e}"));
    let ours = table.wrenches();
    let theirs = independent_wrenches(spec);
    for (a, b) in ours.wrench.iter().zip(&theirs) {
        for i in 0..6 {
            assert!(
                (a[i] - b[i]).abs() <= 1e-12 * (1.0 + b[i].abs()),
                "{name}: primitive wrench {a:?} != {b:?}"
            );
        }
    }
    let q = qhull_hull(spec, &theirs);
    let p = table.polytope();
    let facets: BTreeSet<Vec<u32>> = (0..p.len()).map(|l| p.incidence.row(l).to_vec()).collect();
    assert_eq!(
        facets.len(),
        p.len(),
        "{name}: two vertices share an incidence set"
    );
    assert_eq!(
        facets.len(),
        q.facets.len(),
        "{name}: {} vertices, qhull {}",
        facets.len(),
        q.facets.len()
    );
    assert_eq!(
        facets, q.facets,
        "{name}: incidence sets differ from qhull's"
    );
    let mut adjacency = BTreeSet::new();
    for l in 0..p.len() {
        for &g in p.adjacency.row(l) {
            let (a, b) = (
                p.incidence.row(l).to_vec(),
                p.incidence.row(g as usize).to_vec(),
            );
            adjacency.insert(if a < b { (a, b) } else { (b, a) });
        }
    }
    assert_eq!(
        adjacency, q.adjacency,
        "{name}: adjacency differs from qhull's"
    );
    assert_eq!(p.unmatched_faces, 0, "{name}");
    assert_eq!(p.unmatched_ridges, 0, "{name}");
    let degenerate = (0..p.len())
        .filter(|&l| p.incidence.row(l).len() > 6)
        .count();
    eprintln!(
        "{name}: {} contacts, {} sides, {} vertices ({degenerate} degenerate), {} bases",
        spec.contacts.len(),
        spec.friction_sides,
        p.len(),
        table.bases().len()
    );
    p.len()
}

#[test]
fn paper_grasp_a_has_861_vertices_like_the_paper() {
    let spec = paper_a().to_spec();
    assert_eq!(compare("grasp (a)", &spec), 861);
    let table = ForceTable::build(&paper_a()).unwrap();
    let mut hist = std::collections::BTreeMap::new();
    for l in 0..table.vertices().len() {
        *hist.entry(table.neighbours(l).len()).or_insert(0) += 1;
    }
    assert_eq!(hist, [(6, 751), (13, 110)].into_iter().collect());
}

#[test]
fn paper_grasp_b_matches_qhull() {
    // The paper reports 1618 with frames it does not state; ours give 1626, and qhull agrees.
    assert_eq!(compare("grasp (b)", &paper_b().to_spec()), 1626);
}

#[test]
fn paper_grasps_match_qhull_at_other_cone_sizes() {
    for sides in [4, 6, 16] {
        compare(
            &format!("grasp (a), {sides} sides"),
            &paper_a().with_sides(sides).to_spec(),
        );
        compare(
            &format!("grasp (b), {sides} sides"),
            &paper_b().with_sides(sides).to_spec(),
        );
    }
}

#[test]
fn random_force_closure_grasps_match_qhull() {
    let grasps = random_grasps(24, 20261213);
    for (i, spec) in grasps.iter().enumerate() {
        compare(&format!("random grasp {i}"), spec);
    }
}

#[test]
fn symmetric_grasps_match_qhull() {
    for (name, spec) in symmetric_grasps() {
        compare(name, &spec);
    }
}
