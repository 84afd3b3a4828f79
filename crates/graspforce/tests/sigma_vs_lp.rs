//! Every online method against an LP solver: sigma equal to the optimum of the dual LP
//! (eq. 14, solved by microlp) to 1e-9 relative, and forces that reproduce the wrench,
//! `Σ_i G_i f_i = −w_ext`, to 1e-9 relative.

mod common;

use common::*;
use graspforce::prelude::*;
use graspforce::{ForceTable, Grasp, GraspSpec, MethodKind, Solution, trajectory};
use rand::SeedableRng;
use rand::rngs::StdRng;

/// Checks every method on every wrench; returns the number of checks.
fn check(name: &str, spec: &GraspSpec, wrenches: &[W6]) -> usize {
    let grasp = Grasp::from_spec(spec, name).unwrap();
    let table = ForceTable::build(&grasp).unwrap();
    let prim = independent_wrenches(spec);
    let scale = oracle_scale(spec);
    let want: Vec<f64> = wrenches
        .iter()
        .map(|w| lp_sigma(spec, &prim, &w.map(|x| -x)))
        .collect();
    let mut checks = 0;
    for kind in MethodKind::ALL {
        let mut solver = kind.solver(&table);
        let mut sol = Solution::new(&table);
        for (w_ext, &sigma) in wrenches.iter().zip(&want) {
            solver.solve(w_ext, &mut sol).unwrap();
            assert!(
                rel(sol.sigma, sigma) <= 1e-9,
                "{name}, {kind}: sigma {} but the LP says {sigma} (w_ext {w_ext:?})",
                sol.sigma
            );
            let res = residual(spec, &sol, w_ext, &scale);
            assert!(res <= 1e-9, "{name}, {kind}: equilibrium residual {res:e}");
            checks += 1;
        }
    }
    checks
}

fn teapot() -> Vec<W6> {
    trajectory::teapot().iter().map(|s| s.w_ext).collect()
}

#[test]
fn teapot_trajectory_on_grasp_a() {
    assert_eq!(check("grasp (a)", &paper_a().to_spec(), &teapot()), 4000);
}

#[test]
fn teapot_trajectory_on_grasp_b() {
    assert_eq!(check("grasp (b)", &paper_b().to_spec(), &teapot()), 4000);
}

#[test]
fn random_wrenches_on_random_grasps() {
    let mut rng = StdRng::seed_from_u64(7);
    let mut checks = 0;
    for (i, spec) in random_grasps(20, 99).iter().enumerate() {
        let f = spec.contacts.iter().map(|c| c.max_force).sum::<f64>();
        let ws = random_wrenches(&mut rng, 40, f, grasp_length(spec));
        checks += check(&format!("random grasp {i}"), spec, &ws);
    }
    assert_eq!(checks, 20 * 40 * 4);
}

#[test]
fn random_wrenches_on_symmetric_grasps() {
    let mut rng = StdRng::seed_from_u64(8);
    for (name, spec) in symmetric_grasps() {
        let ws = random_wrenches(&mut rng, 60, 10.0, grasp_length(&spec));
        check(name, &spec, &ws);
    }
}

#[test]
fn paper_grasps_at_other_cone_sizes() {
    let traj: Vec<W6> = teapot().into_iter().step_by(10).collect();
    for sides in [4, 6, 16] {
        check(
            &format!("grasp (a), {sides} sides"),
            &paper_a().with_sides(sides).to_spec(),
            &traj,
        );
        check(
            &format!("grasp (b), {sides} sides"),
            &paper_b().with_sides(sides).to_spec(),
            &traj,
        );
    }
}
