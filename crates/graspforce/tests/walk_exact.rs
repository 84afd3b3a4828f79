//! The exact walk: every answer inside every linearized friction cone, in equilibrium, at
//! the LP optimum, with a certificate that holds — on the paper's trajectories, on random
//! grasps with random wrenches and on symmetric grasps, where the published method (eq. 11)
//! leaves the cones. And it never cycles.

mod common;

use common::*;
use graspforce::prelude::*;
use graspforce::{
    Certificate, ForceTable, Grasp, GraspSpec, MethodKind, Solution, Status, Walk, trajectory,
};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// Solves `wrenches` in sequence with the walk and checks every answer against the LP.
fn check_walk(name: &str, spec: &GraspSpec, wrenches: &[W6]) -> usize {
    let table = ForceTable::build(&Grasp::from_spec(spec, name).unwrap()).unwrap();
    let prim = independent_wrenches(spec);
    let scale = oracle_scale(spec);
    let mut solver = Walk::new(&table);
    let mut sol = Solution::new(&table);
    for w_ext in wrenches {
        solver.solve(w_ext, &mut sol).unwrap();
        assert_ne!(
            sol.status,
            Status::Fallback,
            "{name}: the walk needed its fallback"
        );
        let v = cone_violation(spec, &sol);
        assert!(
            v <= 1e-9,
            "{name}: a force leaves its cone by {v:e} of f_max"
        );
        let res = residual(spec, &sol, w_ext, &scale);
        assert!(res <= 1e-9, "{name}: equilibrium residual {res:e}");
        let want = lp_sigma(spec, &prim, &w_ext.map(|x| -x));
        assert!(
            rel(sol.sigma, want) <= 1e-9,
            "{name}: sigma {} vs LP {want}",
            sol.sigma
        );
        let cert = Certificate::of(&table, w_ext, &sol).unwrap();
        assert!(cert.holds(1e-9), "{name}: certificate fails: {cert:?}");
        assert!(
            sol.lambda.iter().all(|&l| l >= -1e-12 * sol.sigma),
            "{name}: {:?}",
            sol.lambda
        );
    }
    wrenches.len()
}

#[test]
fn walk_is_exact_on_the_teapot_trajectories() {
    let traj: Vec<W6> = trajectory::teapot().iter().map(|s| s.w_ext).collect();
    check_walk("grasp (a)", &paper_a().to_spec(), &traj);
    check_walk("grasp (b)", &paper_b().to_spec(), &traj);
}

#[test]
fn walk_is_exact_on_1200_random_grasp_wrench_pairs() {
    let mut rng = StdRng::seed_from_u64(31);
    let mut pairs = 0;
    for (i, spec) in random_grasps(30, 4242).iter().enumerate() {
        let f = spec.contacts.iter().map(|c| c.max_force).sum::<f64>();
        let ws = random_wrenches(&mut rng, 40, f, grasp_length(spec));
        pairs += check_walk(&format!("random grasp {i}"), spec, &ws);
    }
    assert!(pairs >= 1000);
}

#[test]
fn walk_is_exact_on_symmetric_grasps() {
    let mut rng = StdRng::seed_from_u64(32);
    for (name, spec) in symmetric_grasps() {
        let ws = random_wrenches(&mut rng, 300, 10.0, grasp_length(&spec));
        check_walk(name, &spec, &ws);
    }
}

/// Three contacts at the edge of force closure (a case property testing found): a torque
/// of 7.45 needs sigma = 386,595, with basis matrices of condition number about 3e6, and
/// the forces must still balance the wrench to 1e-9 of it.
#[test]
fn walk_is_exact_on_a_grasp_at_the_edge_of_force_closure() {
    let contact = bounded_contact;
    let spec = GraspSpec {
        friction_sides: 5,
        contacts: vec![
            contact(
                [0.9957504362341051, 0.5702362530811315, 0.9620830005935271],
                [-0.6649736249645578, -0.312077227076977, -0.6424901231688201],
                1.263813036414944,
                0.5,
            ),
            contact(
                [-0.8286509329164671, 1.1821301193434135, 0.134042262098718],
                [0.6233699193195598, -0.8153472163541813, -0.0924525849461567],
                1.3050049343137804,
                6.6548783081282545,
            ),
            contact(
                [-0.5614914622868238, 0.7678926730227652, 0.7640106274477212],
                [0.5104046769230335, -0.5951473643281339, -0.6261868822546673],
                1.4118788688716861,
                0.5,
            ),
        ],
        ..Default::default()
    };
    let prim = independent_wrenches(&spec);
    let cost = lp_closure_cost(&spec, &prim).unwrap();
    assert!(cost > 1e5 && cost.is_finite(), "closure cost {cost}");
    let mut rng = StdRng::seed_from_u64(33);
    let mut ws = vec![[0.0, 0.0, 0.0, 0.0, -7.454869575686154, 0.0]];
    ws.extend(random_wrenches(&mut rng, 300, 7.65, grasp_length(&spec)));
    check_walk("edge of force closure", &spec, &ws);
}

/// Five contacts, two of them with nearly frictionless cones (mu = 0.01, twelve sides: a
/// case property testing found). Their twelve wrenches each lie on a circle of relative
/// radius 0.01, and facets through them are coplanar with further wrenches to a few
/// parts in a billion, at the incidence tolerance.
fn narrow_cones() -> GraspSpec {
    let contact = bounded_contact;
    GraspSpec {
        friction_sides: 12,
        contacts: vec![
            contact(
                [1.1633653722619055, 0.17865684241579663, -0.5688388064398403],
                [
                    -1.1062000949809965,
                    0.13553535484101945,
                    0.43513999795020913,
                ],
                1.1929702688456445,
                16.4789270980961,
            ),
            contact(
                [
                    0.6566616106707623,
                    -0.5493315307968861,
                    -0.10859466385825174,
                ],
                [-0.8749204048997234, 0.8735675154431365, 0.12583446678907997],
                0.3441745077221383,
                16.46257449675323,
            ),
            contact(
                [
                    -0.2610215198434482,
                    -0.8898658167526583,
                    -0.17557391087757018,
                ],
                [0.13482243352810908, 0.6681975044613309, 0.18602233874407342],
                0.035522165643720495,
                13.039837281227973,
            ),
            contact([0.0, 0.0, 0.5], [0.0, 0.0, -1.0], 0.01, 0.5),
            contact(
                [
                    0.04388800376259046,
                    0.49730326884897197,
                    -0.027627919173581168,
                ],
                [
                    -0.08777600752518092,
                    -0.9946065376979439,
                    0.055255838347162335,
                ],
                0.01,
                0.5,
            ),
        ],
        ..Default::default()
    }
}

/// On [`narrow_cones`] some faces of the polytope are left unmatched (see the ignored test
/// below); where the walk meets one it takes the exact fallback, so every answer is
/// still the LP's, inside the cones and in equilibrium.
#[test]
fn walk_is_exact_on_nearly_frictionless_contacts() {
    let spec = narrow_cones();
    let table = ForceTable::build(&Grasp::from_spec(&spec, "narrow cones").unwrap()).unwrap();
    let prim = independent_wrenches(&spec);
    let scale = oracle_scale(&spec);
    let mut rng = StdRng::seed_from_u64(34);
    let f = spec.contacts.iter().map(|c| c.max_force).sum::<f64>();
    let mut solver = Walk::new(&table);
    let mut sol = Solution::new(&table);
    for w_ext in random_wrenches(&mut rng, 300, f, grasp_length(&spec)) {
        solver.solve(&w_ext, &mut sol).unwrap();
        let v = cone_violation(&spec, &sol);
        assert!(v <= 1e-9, "a force leaves its cone by {v:e} of f_max");
        let r = residual(&spec, &sol, &w_ext, &scale);
        assert!(r <= 1e-9, "equilibrium residual {r:e}");
        let want = lp_sigma(&spec, &prim, &w_ext.map(|x| -x));
        assert!(
            rel(sol.sigma, want) <= 1e-9,
            "sigma {} vs LP {want}",
            sol.sigma
        );
    }
}

#[test]
#[ignore = "known limitation: the triangulation of degenerate facets through near-coincident \
            wrenches (mu = 0.01) is not consistent across facets; 61 faces stay unmatched"]
fn the_polytope_is_consistent_on_nearly_frictionless_contacts() {
    let table =
        ForceTable::build(&Grasp::from_spec(&narrow_cones(), "narrow cones").unwrap()).unwrap();
    assert_eq!(table.polytope().unmatched_faces(), 0);
    assert_eq!(table.polytope().unmatched_ridges(), 0);
}

#[test]
fn the_published_force_map_leaves_the_cone_on_symmetric_grasps() {
    // Eq. 11 uses the least-norm split over a degenerate facet, which need not be
    // nonnegative: on symmetric grasps the forces leave their linearized cones.
    let mut rng = StdRng::seed_from_u64(33);
    let mut outside_total = 0;
    for (name, spec) in symmetric_grasps() {
        let table = ForceTable::build(&Grasp::from_spec(&spec, name).unwrap()).unwrap();
        let mut paper = MethodKind::Paper.solver(&table);
        let mut sol = Solution::new(&table);
        let ws = random_wrenches(&mut rng, 500, 10.0, grasp_length(&spec));
        let (mut outside, mut worst) = (0, 0.0f64);
        for w in &ws {
            paper.solve(w, &mut sol).unwrap();
            let v = cone_violation(&spec, &sol);
            worst = worst.max(v);
            if v > 1e-6 {
                outside += 1;
            }
        }
        eprintln!(
            "{name}: paper's forces outside a cone for {outside} of 500 wrenches, by up to {:.0}% of f_max",
            100.0 * worst
        );
        outside_total += outside;
        if name == "square grasp" {
            assert!(outside > 50, "{name}: only {outside} of 500");
        }
    }
    assert!(outside_total > 0);
}

/// A long wrench sequence: a smooth random drift with occasional jumps.
fn drifting_wrenches(rng: &mut StdRng, count: usize, force: f64, length: f64) -> Vec<W6> {
    let mut w: W6 = [0.0, 0.0, -force, 0.0, 0.0, 0.0];
    (0..count)
        .map(|i| {
            if i % 500 == 499 {
                w = std::array::from_fn(|a| {
                    rng.random_range(-1.0..1.0) * if a < 3 { force } else { force * length }
                });
            }
            for (a, x) in w.iter_mut().enumerate() {
                let s = if a < 3 { force } else { force * length };
                *x += 0.05 * s * rng.random_range(-1.0..1.0);
            }
            w
        })
        .collect()
}

#[test]
fn the_walk_never_cycles_through_degenerate_facets() {
    let mut rng = StdRng::seed_from_u64(34);
    for (name, spec) in symmetric_grasps().into_iter().take(2) {
        let table = ForceTable::build(&Grasp::from_spec(&spec, name).unwrap()).unwrap();
        let bound = table.bases().len() as u32;
        let mut solver = Walk::new(&table);
        assert!(solver.max_steps() <= bound);
        let mut sol = Solution::new(&table);
        let (mut max_steps, mut degenerate) = (0, 0);
        for w in drifting_wrenches(&mut rng, 20_000, 10.0, grasp_length(&spec)) {
            solver.solve(&w, &mut sol).unwrap();
            assert_ne!(
                sol.status,
                Status::Fallback,
                "{name}: the step bound was hit"
            );
            max_steps = max_steps.max(sol.steps);
            degenerate += usize::from(table.incident(sol.vertex as usize).len() > 6);
        }
        // Cold starts: every instant from the seeds.
        for w in random_wrenches(&mut rng, 5_000, 10.0, grasp_length(&spec)) {
            solver.reset_warm_start();
            solver.solve(&w, &mut sol).unwrap();
            assert_ne!(
                sol.status,
                Status::Fallback,
                "{name}: the step bound was hit from a cold start"
            );
            max_steps = max_steps.max(sol.steps);
        }
        eprintln!(
            "{name}: at most {max_steps} steps (bound {bound}); {degenerate} of 20000 instants at degenerate vertices"
        );
        assert!(
            degenerate > 1000,
            "{name}: the walk should cross degenerate facets"
        );
        assert!(max_steps < bound);
    }
}

#[test]
fn a_non_finite_wrench_is_an_error_and_keeps_the_warm_start() {
    let table = ForceTable::build(&paper_a()).unwrap();
    let mut solver = Walk::new(&table);
    let mut sol = Solution::new(&table);
    solver
        .solve(&trajectory::teapot_wrench(0.0), &mut sol)
        .unwrap();
    let before = solver.warm_start();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let w = [0.0, bad, 0.0, 0.0, 0.0, 0.0];
        let e = solver.solve(&w, &mut sol).unwrap_err();
        assert!(e.to_string().contains("non-finite"), "{e}");
        assert_eq!(solver.warm_start(), before);
    }
}

#[test]
fn on_grasp_a_the_published_split_is_negative_but_its_forces_stay_in_the_cones() {
    // λ = W_1^+ w (eq. 10) at the paper walk's solution vertex, computed here with
    // nalgebra's pseudo-inverse from the vertex's incident wrenches.
    let spec = paper_a().to_spec();
    let prim = independent_wrenches(&spec);
    let table = ForceTable::build(&paper_a()).unwrap();
    let mut paper = MethodKind::Paper.solver(&table);
    let mut sol = Solution::new(&table);
    let (mut degenerate, mut negative, mut worst, mut outside) = (0, 0, 0.0f64, 0);
    for s in trajectory::teapot() {
        paper.solve(&s.w_ext, &mut sol).unwrap();
        let inc = table.incident(sol.vertex as usize);
        degenerate += usize::from(inc.len() > 6);
        let w1 = nalgebra::DMatrix::from_fn(6, inc.len(), |r, c| prim[inc[c] as usize][r]);
        let w = nalgebra::DVector::from_iterator(6, s.w_ext.iter().map(|x| -x));
        let lambda = w1.pseudo_inverse(1e-12).unwrap() * w;
        if lambda.min() < -1e-9 {
            negative += 1;
            worst = worst.min(lambda.min());
        }
        outside += usize::from(cone_violation(&spec, &sol) > 1e-9);
    }
    eprintln!(
        "grasp (a): {degenerate} degenerate solution vertices, λ < -1e-9 at {negative} instants (worst {worst:.3}), {outside} outside a cone"
    );
    assert_eq!(degenerate, 1000);
    assert!(negative > 500 && worst < -0.01);
    assert_eq!(outside, 0);
}
