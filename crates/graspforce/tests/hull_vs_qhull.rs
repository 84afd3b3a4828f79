//! The offline polytope against qhull: the same vertices (facets of conv{w_k}, each as its
//! set of incident wrenches) and the same adjacency, on the paper's grasps, on random
//! force-closure grasps and on symmetric ones. Built with the `qhull-compare` feature
//! (qhull's bindings need libclang); `hull_vs_oracle.rs` makes the same comparisons in the
//! default build against an enumeration of 6-subsets.
#![cfg(feature = "qhull-compare")]

mod common;

use common::*;
use graspforce::prelude::*;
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
    let facets: BTreeSet<Vec<u32>> = (0..p.len()).map(|l| p.incident(l).to_vec()).collect();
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
        for &g in p.neighbours(l) {
            let (a, b) = (p.incident(l).to_vec(), p.incident(g as usize).to_vec());
            adjacency.insert(if a < b { (a, b) } else { (b, a) });
        }
    }
    assert_eq!(
        adjacency, q.adjacency,
        "{name}: adjacency differs from qhull's"
    );
    p.validate(&ours.wrench)
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(p.unmatched_faces(), 0, "{name}");
    assert_eq!(p.unmatched_ridges(), 0, "{name}");
    let degenerate = (0..p.len()).filter(|&l| p.incident(l).len() > 6).count();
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

/// Three contacts at the edge of force closure (LP closure cost about 1.4e4; a case
/// property testing found): bases there are ill-conditioned, and inverses updated in
/// product form drifted far enough to lose incident wrenches. The hull must still be
/// qhull's, with every face matched.
#[test]
fn a_grasp_at_the_edge_of_force_closure_matches_qhull() {
    let contact = |position, normal, friction| bounded_contact(position, normal, friction, 0.5);
    let spec = GraspSpec {
        friction_sides: 8,
        contacts: vec![
            contact(
                [
                    0.012723666153508657,
                    0.009043618724360967,
                    0.0011627428255323949,
                ],
                [
                    -0.5824737055393846,
                    -0.766014330755985,
                    -0.07428026187546051,
                ],
                0.3119382376778524,
            ),
            contact(
                [
                    -0.012723666153508657,
                    -0.009043618724360967,
                    -0.0011627428255323949,
                ],
                [0.5824737055393846, 0.766014330755985, 0.07428026187546051],
                0.3119382376778524,
            ),
            contact(
                [0.0, 0.0, 0.008734693977898202],
                [-0.21708944388350318, 0.0, -1.0],
                0.6723122029730281,
            ),
        ],
        ..Default::default()
    };
    let cost = lp_closure_cost(&spec, &independent_wrenches(&spec)).unwrap();
    assert!(cost > 1e3 && cost.is_finite(), "closure cost {cost}");
    compare("edge of force closure", &spec);
}

/// The Ferrari–Canny epsilon by qhull: the least distance from the origin to a facet of
/// the hull of the wrenches with moments divided by the farthest contact's distance,
/// both computed here.
fn qhull_epsilon(spec: &GraspSpec) -> f64 {
    let rho = spec
        .contacts
        .iter()
        .map(|c| c.position.iter().map(|x| x * x).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let pts: Vec<Vec<f64>> = independent_wrenches(spec)
        .iter()
        .map(|w| vec![w[0], w[1], w[2], w[3] / rho, w[4] / rho, w[5] / rho])
        .collect();
    let qh = qhull::Qh::builder()
        .compute(true)
        .build_from_iter(pts)
        .expect("qhull computes the hull");
    // Unit normals, the origin inside: each facet is n·x + offset = 0 with offset < 0.
    qh.facets()
        .map(|f| -f.offset())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn epsilon_equals_the_least_facet_distance_from_qhull() {
    let mut specs = vec![
        ("grasp (a)".to_owned(), paper_a().to_spec()),
        ("grasp (b)".to_owned(), paper_b().to_spec()),
    ];
    specs.extend(
        random_grasps(6, 77)
            .into_iter()
            .enumerate()
            .map(|(i, s)| (format!("random {i}"), s)),
    );
    for (name, spec) in specs {
        let table = ForceTable::build(&Grasp::from_spec(&spec, &name).unwrap()).unwrap();
        let q = graspforce::Quality::of(&table);
        let want = qhull_epsilon(&spec);
        assert!(
            (q.epsilon - want).abs() <= 1e-9 * want,
            "{name}: epsilon {} but qhull's nearest facet is at {want}",
            q.epsilon
        );
        // The hardest wrench to resist needs sigma = 1/epsilon per unit of it.
        let mut solver = graspforce::Walk::new(&table);
        let mut sol = graspforce::Solution::new(&table);
        solver.solve(&q.hardest_external_wrench, &mut sol).unwrap();
        assert!(
            (sol.sigma * q.epsilon - 1.0).abs() < 1e-9,
            "{name}: sigma {}",
            sol.sigma
        );
    }
}
