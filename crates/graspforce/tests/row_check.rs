//! The check a front end makes of every row ([`check_forces`]), and the answers it checks:
//! the eq. 11 force maps of the `paper` and `all-vertices` methods keep equilibrium on
//! grasps whose force bounds are far apart, the check refuses forces that miss
//! equilibrium or leave their cones, and the certificate's residuals stay right at any
//! finite wrench scale. Equilibrium is computed here from the contact positions and the
//! object-frame forces (`common::backward_residual`), not by the library.

mod common;

use common::*;
use graspforce::prelude::*;
use graspforce::{
    AllVertices, Certificate, ForceFault, ForceTable, Grasp, GraspSpec, Method, PaperWalk,
    Solution, Status, Walk, check_forces,
};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// Random grasps with one contact's force bound `1e6` times another's (and one in
/// between), that build.
fn badly_scaled(count: usize, seed: u64) -> Vec<(GraspSpec, ForceTable)> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut out = Vec::new();
    let mut tries = 0;
    while out.len() < count {
        tries += 1;
        assert!(tries < 50 * count, "too few badly scaled grasps build");
        let m = rng.random_range(4..=6);
        let sides = rng.random_range(4..=8);
        let mut spec = random_grasp(&mut rng, m, sides);
        let up = rng.random_range(0..m);
        let down = (up + 1 + rng.random_range(0..m - 1)) % m;
        spec.contacts[up].max_force *= 1e3;
        spec.contacts[down].max_force *= 1e-3;
        let Ok(grasp) = Grasp::from_spec(&spec, "badly scaled") else {
            continue;
        };
        if let Ok(table) = ForceTable::build(&grasp) {
            out.push((spec, table));
        }
    }
    out
}

/// The eq. 11 force maps balance the wrench to 1e-9 on grasps whose force bounds are 1e6
/// apart, their sigma is the walk's and the sum `Σ f_in / f_i^U` of their forces (eq. 3),
/// and the library's check passes them; the walk's answers too.
#[test]
fn force_maps_keep_equilibrium_when_force_bounds_are_far_apart() {
    let grasps = badly_scaled(12, 2026);
    let mut rng = StdRng::seed_from_u64(7);
    let mut degenerate = 0;
    let mut checked = 0;
    for (gi, (spec, table)) in grasps.iter().enumerate() {
        let scale = oracle_scale(spec);
        let f = spec
            .contacts
            .iter()
            .map(|c| c.max_force)
            .fold(0.0, f64::max);
        let mut walk = Walk::new(table);
        let mut methods: Vec<Box<dyn Method>> = vec![
            Box::new(PaperWalk::new(table)),
            Box::new(AllVertices::new(table)),
        ];
        let mut exact = Solution::new(table);
        let mut sol = Solution::new(table);
        degenerate += (0..table.vertices().len())
            .filter(|&l| table.polytope().incident(l).len() > 6)
            .count();
        for w_ext in random_wrenches(&mut rng, 60, f * 1e-3, grasp_length(spec)) {
            walk.solve(&w_ext, &mut exact).unwrap();
            let r = backward_residual(spec, &exact, &w_ext, &scale);
            assert!(
                r <= 1e-9,
                "grasp {gi}: the walk misses equilibrium by {r:e}"
            );
            check_forces(table, &w_ext, &exact).unwrap();
            for method in methods.iter_mut() {
                method.solve(&w_ext, &mut sol).unwrap();
                let name = method.name();
                let r = residual(spec, &sol, &w_ext, &scale);
                assert!(
                    r <= 1e-9,
                    "grasp {gi}, {name}: equilibrium residual {r:e} of the wrench"
                );
                assert!(
                    rel(sol.sigma, exact.sigma) <= 1e-9,
                    "grasp {gi}, {name}: sigma {} vs the walk's {}",
                    sol.sigma,
                    exact.sigma
                );
                let sum = sigma_of_forces(spec, &sol);
                assert!(
                    rel(sum, sol.sigma) <= 1e-9,
                    "grasp {gi}, {name}: sigma {} but its forces sum to {sum}",
                    sol.sigma
                );
                let check = check_forces(table, &w_ext, &sol)
                    .unwrap_or_else(|e| panic!("grasp {gi}, {name}: {e}"));
                assert!(!check.cones_required);
                checked += 1;
            }
        }
    }
    // The grasps must exercise the degenerate vertices, where eq. 11 is a pseudo-inverse.
    assert!(degenerate > 0, "no degenerate vertex among the grasps");
    assert_eq!(checked, 12 * 60 * 2);
}

/// Forces that miss equilibrium, or leave their cone at a method that keeps them inside,
/// are refused by the check; the same departure from a cone is only reported for the force
/// maps of eq. 11.
#[test]
fn the_check_refuses_unbalanced_forces_and_forces_outside_their_cones() {
    let grasp = paper_a();
    let table = ForceTable::build(&grasp).unwrap();
    let mut solver = Walk::new(&table);
    let mut sol = Solution::new(&table);
    let w_ext = [1.0, -2.0, 0.5, 10.0, -30.0, 5.0];
    solver.solve(&w_ext, &mut sol).unwrap();
    let ok = check_forces(&table, &w_ext, &sol).unwrap();
    assert!(ok.residual <= 1e-12 && ok.cone_violation <= 1e-12, "{ok:?}");
    assert!(ok.cones_required);

    // 1e-6 N more at contact 1, along x: out of balance by about 1e-6 of a load of 2.3 N.
    let mut off = sol.clone();
    off.forces[0].object[0] += 1e-6;
    match check_forces(&table, &w_ext, &off) {
        Err(ForceFault::Unbalanced { check }) => {
            assert!(check.residual > 1e-8 && check.residual < 1e-5, "{check:?}");
        }
        other => panic!("not refused as unbalanced: {other:?}"),
    }

    // Equilibrium kept, cones left: an internal force between two contacts that face
    // each other.
    let pinch = Grasp::load(&example("pinch_soft.toml")).unwrap();
    let table = ForceTable::build(&pinch).unwrap();
    let mut solver = Walk::new(&table);
    let mut sol = Solution::new(&table);
    let w_ext = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0];
    solver.solve(&w_ext, &mut sol).unwrap();
    check_forces(&table, &w_ext, &sol).unwrap();
    // The two fingertips face each other along x: pulling both (−10 N along each normal)
    // is an internal force, in equilibrium, and outside both cones.
    let mut pulled = sol.clone();
    for (f, c) in pulled.forces.iter_mut().zip(pinch.contacts()) {
        f.local[0] -= 10.0;
        for (x, n) in f.object.iter_mut().zip(c.normal()) {
            *x -= 10.0 * n;
        }
    }
    match check_forces(&table, &w_ext, &pulled) {
        Err(ForceFault::OutsideCone { check }) => {
            assert!(check.residual <= 1e-12, "{check:?}");
            assert!(check.cone_violation > 0.1, "{check:?}");
        }
        other => panic!("not refused as outside its cone: {other:?}"),
    }
    pulled.status = Status::ForceMap;
    let reported = check_forces(&table, &w_ext, &pulled).unwrap();
    assert!(reported.cone_violation > 0.1 && !reported.cones_required);

    // Not finite.
    let mut inf = sol.clone();
    inf.forces[0].torsion = f64::INFINITY;
    assert!(matches!(
        check_forces(&table, &w_ext, &inf),
        Err(ForceFault::NotFinite { .. })
    ));
}

/// The check and the certificate are relative: the same answer scaled by any power of ten
/// the methods take (up to 1e300) measures the same, with no overflow and no spurious cone
/// departure of a force tiny beside the load.
#[test]
fn the_check_and_the_certificate_hold_at_any_wrench_scale() {
    let table = ForceTable::build(&paper_a()).unwrap();
    let mut solver = Walk::new(&table);
    let mut sol = Solution::new(&table);
    let unit = [0.3, -1.0, 0.7, 12.0, -20.0, 3.0];
    let mut rows = 0;
    for e in [-300, -200, -155, -30, 0, 30, 155, 200, 250, 300] {
        let k = 10f64.powi(e);
        let w_ext = unit.map(|x| x * k);
        solver.solve(&w_ext, &mut sol).unwrap();
        let check =
            check_forces(&table, &w_ext, &sol).unwrap_or_else(|f| panic!("scale 1e{e}: {f}"));
        assert!(check.residual <= 1e-12, "scale 1e{e}: {check:?}");
        assert!(check.cone_violation <= 1e-12, "scale 1e{e}: {check:?}");
        let c = Certificate::of(&table, &w_ext, &sol).unwrap();
        assert!(
            c.primal_residual.is_finite() && c.primal_residual <= 1e-12,
            "scale 1e{e}: primal residual {}",
            c.primal_residual
        );
        assert!(c.holds(1e-9), "scale 1e{e}: {c:?}");
        rows += 1;
        // The certificate's residual is not 0 by overflow: a λ off by 1e-6 shows.
        let mut off = sol.clone();
        off.lambda[0] *= 1.0 + 1e-6;
        let c = Certificate::of(&table, &w_ext, &off).unwrap();
        assert!(
            c.primal_residual > 1e-9 && c.primal_residual < 1e-4,
            "scale 1e{e}: a wrong λ gives primal residual {}",
            c.primal_residual
        );
    }
    assert_eq!(rows, 10);
}

/// Wrenches down to the smallest subnormal `f64` are answered and pass the check: their
/// forces keep only the few digits subnormal numbers have, which is zero to double
/// precision, not a fault; a force off by a tenth of the load at the smallest normal scale
/// still fails.
#[test]
fn subnormal_wrenches_pass_the_check_and_a_wrong_force_near_them_fails() {
    let table = ForceTable::build(&paper_a()).unwrap();
    let mut solver = Walk::new(&table);
    let mut sol = Solution::new(&table);
    for k in [5e-324, 1e-320, 1e-315, 1e-310] {
        let w_ext = [0.3, -1.0, 0.7, 12.0, -20.0, 3.0].map(|x| x * k);
        solver.solve(&w_ext, &mut sol).unwrap();
        check_forces(&table, &w_ext, &sol).unwrap_or_else(|f| panic!("scale {k:e}: {f}"));
    }
    let w_ext = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0].map(|x| x * 1e-290);
    solver.solve(&w_ext, &mut sol).unwrap();
    check_forces(&table, &w_ext, &sol).unwrap();
    sol.forces[0].object[2] += 0.1e-290;
    assert!(check_forces(&table, &w_ext, &sol).is_err());
}
