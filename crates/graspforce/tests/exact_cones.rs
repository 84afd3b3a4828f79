//! The exact reference (circular cones, Clarabel) against the linearized problem: the walk
//! with inscribed pyramids is an upper bound on sigma_exact, an LP (microlp) with
//! circumscribed pyramids computed here is a lower bound, the gap between them falls as the
//! cones get more sides, and the exact forces satisfy their cones and the equilibrium by
//! this file's own arithmetic.

mod common;

use common::*;
use graspforce::{
    ExactSolution, ExactSolver, ForceTable, Grasp, GraspSpec, Solution, Solver, trajectory,
};
use nalgebra::Vector3;
use rand::SeedableRng;
use rand::rngs::StdRng;
use std::f64::consts::PI;

/// Slack on the bracket, relative to sigma_exact.
const BRACKET: f64 = 1e-7;

fn teapot_every_10th() -> Vec<W6> {
    trajectory::teapot()
        .iter()
        .step_by(10)
        .map(|s| s.w_ext)
        .collect()
}

/// The same grasp with circumscribed pyramids: edges scaled in the tangent plane by
/// `1 / cos(pi/n)`, so that each face is tangent to the circular cone. That pyramid is the
/// inscribed one of the friction `mu / cos(pi/n)`, so the independent wrenches of that
/// grasp are its primitive wrenches.
fn circumscribed(spec: &GraspSpec) -> GraspSpec {
    let mut out = spec.clone();
    let grow = 1.0 / (PI / spec.friction_sides as f64).cos();
    for c in &mut out.contacts {
        c.friction *= grow;
    }
    out
}

/// sigma of the circumscribed pyramids by microlp, for the external wrench `w_ext`.
fn circumscribed_sigmas(spec: &GraspSpec, wrenches: &[W6]) -> Vec<f64> {
    let circ = circumscribed(spec);
    let prim = independent_wrenches(&circ);
    wrenches
        .iter()
        .map(|w| lp_sigma(&circ, &prim, &w.map(|x| -x)))
        .collect()
}

/// sigma of the walk with the inscribed pyramids of the grasp's own sides.
fn inscribed_sigmas(grasp: &Grasp, wrenches: &[W6]) -> Vec<f64> {
    let table = ForceTable::build(grasp).unwrap();
    let mut solver = Solver::new(&table);
    let mut sol = Solution::new(&table);
    wrenches
        .iter()
        .map(|w| {
            solver.solve(w, &mut sol).unwrap();
            sol.sigma
        })
        .collect()
}

fn exact_solutions(grasp: &Grasp, wrenches: &[W6]) -> Vec<ExactSolution> {
    let mut exact = ExactSolver::new(grasp).unwrap();
    wrenches.iter().map(|w| exact.solve(w).unwrap()).collect()
}

/// Checks an exact answer with this file's own arithmetic, from the grasp file's fields:
/// `f_n >= 0` and `|(f_o, f_t)| <= mu f_n` to 1e-8 of `f_i^U`, the object-frame force equal
/// to `f_n n + f_o o + f_t t` (the frame rebuilt here), `Σ [f, r × f] = −w_ext` to 1e-8
/// relative (in the oracle's scale), and sigma equal to `Σ f_n / f^U`.
fn check_exact(name: &str, spec: &GraspSpec, w_ext: &W6, sol: &ExactSolution) {
    assert_eq!(sol.forces.len(), spec.contacts.len());
    assert_eq!(sol.status, "Solved");
    let s = oracle_scale(spec);
    let mut total = *w_ext;
    let mut sigma = 0.0;
    for (i, (f, c)) in sol.forces.iter().zip(&spec.contacts).enumerate() {
        let [f_n, f_o, f_t] = f.local;
        let tol = 1e-8 * c.max_force;
        assert!(f_n >= -tol, "{name}: contact {i} pulls, f_n = {f_n}");
        let over = f_o.hypot(f_t) - c.friction * f_n;
        assert!(
            over <= tol,
            "{name}: contact {i} outside its cone by {over:e} (w_ext {w_ext:?})"
        );
        let (normal, o, t) = independent_frame(c);
        let fo = Vector3::from(f.object);
        let want = normal * f_n + o * f_o + t * f_t;
        assert!(
            (fo - want).norm() <= 1e-9 * (1.0 + want.norm()),
            "{name}: contact {i}: object-frame force {fo:?} is not the local one {want:?}"
        );
        let tau = Vector3::from(c.position).cross(&fo);
        for (x, y) in total
            .iter_mut()
            .zip([fo.x, fo.y, fo.z, tau.x, tau.y, tau.z])
        {
            *x += y;
        }
        sigma += f_n / c.max_force;
    }
    let num: f64 = (0..6)
        .map(|r| (total[r] * s[r]).powi(2))
        .sum::<f64>()
        .sqrt();
    let den: f64 = (0..6)
        .map(|r| (w_ext[r] * s[r]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(
        num <= 1e-8 * den,
        "{name}: equilibrium residual {:e} relative (w_ext {w_ext:?})",
        num / den
    );
    assert!(
        rel(sol.sigma, sigma) <= 1e-12,
        "{name}: sigma {} but the forces give {sigma}",
        sol.sigma
    );
}

/// The bracket on every wrench: circumscribed <= exact <= inscribed, each within `BRACKET`
/// of sigma_exact; and every exact answer checked. Returns the relative gaps
/// `(inscribed/exact - 1, 1 - circumscribed/exact)` per wrench.
fn bracket(name: &str, spec: &GraspSpec, wrenches: &[W6]) -> Vec<(f64, f64)> {
    let grasp = Grasp::from_spec(spec, name).unwrap();
    let upper = inscribed_sigmas(&grasp, wrenches);
    let lower = circumscribed_sigmas(spec, wrenches);
    let exact = exact_solutions(&grasp, wrenches);
    let mut gaps = Vec::with_capacity(wrenches.len());
    for (k, w) in wrenches.iter().enumerate() {
        check_exact(name, spec, w, &exact[k]);
        let e = exact[k].sigma;
        assert!(
            e > 0.0,
            "{name}: sigma_exact {e} for the nonzero wrench {w:?}"
        );
        assert!(
            e <= upper[k] + BRACKET * e,
            "{name}: sigma_exact {e} above the inscribed walk's {} (w_ext {w:?})",
            upper[k]
        );
        assert!(
            lower[k] <= e + BRACKET * e,
            "{name}: the circumscribed LP's {} above sigma_exact {e} (w_ext {w:?})",
            lower[k]
        );
        gaps.push((upper[k] / e - 1.0, 1.0 - lower[k] / e));
    }
    gaps
}

#[test]
fn teapot_grasps_are_bracketed() {
    let ws = teapot_every_10th();
    assert_eq!(ws.len(), 100);
    for (name, grasp) in [("grasp (a)", paper_a()), ("grasp (b)", paper_b())] {
        let gaps = bracket(name, &grasp.to_spec(), &ws);
        // With 10 sides the linearization costs something on most instants: the bounds
        // are not the exact value by accident.
        let costly = gaps.iter().filter(|g| g.0 > 1e-4).count();
        assert!(
            costly > 50,
            "{name}: only {costly} of 100 instants have a gap"
        );
    }
}

#[test]
fn random_grasps_are_bracketed() {
    let mut rng = StdRng::seed_from_u64(13);
    for (i, spec) in random_grasps(12, 1313).iter().enumerate() {
        let f = spec.contacts.iter().map(|c| c.max_force).sum::<f64>();
        let ws = random_wrenches(&mut rng, 15, f, grasp_length(spec));
        bracket(&format!("random grasp {i}"), spec, &ws);
    }
}

#[test]
fn the_gap_falls_as_the_cones_get_more_sides() {
    let ws = teapot_every_10th();
    let grasp = paper_a();
    let exact = exact_solutions(&grasp, &ws);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let max = |v: &[f64]| v.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    println!("grasp (a), 100 teapot instants: inscribed/exact - 1, 1 - circumscribed/exact");
    println!(
        "{:>3} {:>12} {:>12} {:>12} {:>12}",
        "n", "insc mean", "insc max", "circ mean", "circ max"
    );
    let mut rows = Vec::new();
    for n in [4usize, 6, 8, 12, 16, 32] {
        let g = grasp.with_sides(n);
        let spec = g.to_spec();
        let upper = inscribed_sigmas(&g, &ws);
        let lower = circumscribed_sigmas(&spec, &ws);
        let mut insc = Vec::new();
        let mut circ = Vec::new();
        for k in 0..ws.len() {
            let e = exact[k].sigma;
            assert!(
                e <= upper[k] + BRACKET * e,
                "n = {n}: exact above inscribed"
            );
            assert!(
                lower[k] <= e + BRACKET * e,
                "n = {n}: circumscribed above exact"
            );
            insc.push(upper[k] / e - 1.0);
            circ.push(1.0 - lower[k] / e);
        }
        let row = (n, mean(&insc), max(&insc), mean(&circ), max(&circ));
        println!(
            "{:>3} {:>12.3e} {:>12.3e} {:>12.3e} {:>12.3e}",
            row.0, row.1, row.2, row.3, row.4
        );
        rows.push(row);
    }
    for pair in rows.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        assert!(
            b.1 < a.1 && b.3 < a.3,
            "the mean gap does not fall from n = {} to n = {}: {a:?} then {b:?}",
            a.0,
            b.0
        );
    }
    // At 32 sides both bounds are within a percent; at 4 the inscribed one is not.
    let (first, last) = (rows[0], rows[rows.len() - 1]);
    assert!(last.2 < 1e-2 && last.4 < 1e-2, "{last:?}");
    assert!(first.2 > 1e-2, "{first:?}");
    for (w, sol) in ws.iter().zip(&exact) {
        check_exact("grasp (a)", &grasp.to_spec(), w, sol);
    }
}

#[test]
fn one_solver_answers_like_a_fresh_one() {
    // The structure is set up once; re-solving with another right-hand side gives what a
    // solver set up for that wrench alone gives.
    let grasp = paper_b();
    let ws = teapot_every_10th();
    let mut reused = ExactSolver::new(&grasp).unwrap();
    for w in ws.iter().step_by(7) {
        let a = reused.solve(w).unwrap();
        let b = graspforce::exact::solve(&grasp, w).unwrap();
        assert!(rel(a.sigma, b.sigma) <= 1e-9, "{} vs {}", a.sigma, b.sigma);
    }
}
