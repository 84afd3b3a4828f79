//! The exact reference (Clarabel: circular cones, normal rays, elliptic limit surfaces)
//! against the linearized problem. The walk on a table of inscribed generators is an upper
//! bound on sigma_exact and the walk on a table of circumscribed ones a lower bound; for
//! point grasps an LP (microlp) with circumscribed pyramids computed here is a lower bound
//! too. The gap between the bounds falls as the cones get more sides, a soft contact whose
//! torsional friction goes to 0 becomes a point contact, and the exact forces satisfy their
//! exact sets and the equilibrium by this file's own arithmetic.

mod common;

use common::*;
use graspforce::exact::LinearizedSolver;
use graspforce::prelude::*;
use graspforce::{ConeApproximation, ContactModel};
use graspforce::{
    ContactSpec, ExactSolution, ExactSolver, ForceTable, Grasp, GraspSpec, Solution, Walk,
    trajectory,
};
use nalgebra::Vector3;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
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
    let mut solver = Walk::new(&table);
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
/// `f_n >= 0` and the contact's exact set to 1e-8 of the answer's force scale (the largest
/// force bound times the largest of 1, sigma and the wrench's size in the oracle's scale,
/// since the solver's tolerances are relative to the wrench) — `|(f_o, f_t)| <= mu f_n` for a point contact, no tangential force for a
/// frictionless one, `|(f_o, f_t, tau mu / mu_tau)| <= mu f_n` for a soft one (the limit
/// surface `(f_o² + f_t²)/mu² + (tau/mu_tau)² <= f_n²` times `mu`), `|tau| <= mu_tau f_n`
/// and no tangential force for a soft one without friction, no torsion but for soft
/// contacts —, the object-frame force equal to `f_n n + f_o o + f_t t` (the frame rebuilt
/// here), `Σ [f, r × f + tau n] = −w_ext` to 1e-8 relative (in the oracle's scale), and
/// sigma equal to `Σ f_n / f^U`.
fn check_exact(name: &str, spec: &GraspSpec, w_ext: &W6, sol: &ExactSolution) {
    assert_eq!(sol.forces.len(), spec.contacts.len());
    assert_eq!(sol.status, "Solved");
    let s = oracle_scale(spec);
    let size = (0..6)
        .map(|r| (w_ext[r] * s[r]).powi(2))
        .sum::<f64>()
        .sqrt();
    let big_force = spec
        .contacts
        .iter()
        .map(|c| c.max_force)
        .fold(0.0, f64::max);
    let tol = 1e-8 * big_force * size.max(sol.sigma).max(1.0);
    let mut total = *w_ext;
    let mut sigma = 0.0;
    for (i, (f, c)) in sol.forces.iter().zip(&spec.contacts).enumerate() {
        let [f_n, f_o, f_t] = f.local;
        let tau = f.torsion;
        assert!(f_n >= -tol, "{name}: contact {i} pulls, f_n = {f_n}");
        let tangential = f_o.hypot(f_t);
        let mu = c.friction;
        let mu_tau = c.torsional_friction.unwrap_or(0.0);
        let (over, what) = match c.model {
            ContactModel::Soft if mu_tau > 0.0 && mu > 0.0 => (
                (tangential.powi(2) + (tau * mu / mu_tau).powi(2)).sqrt() - mu * f_n,
                "limit surface",
            ),
            ContactModel::Soft if mu_tau > 0.0 => {
                ((tau.abs() - mu_tau * f_n).max(tangential), "torsion bound")
            }
            _ => {
                assert_eq!(tau, 0.0, "{name}: contact {i} ({:?}) twists", c.model);
                (tangential - mu * f_n, "cone")
            }
        };
        assert!(
            over <= tol,
            "{name}: contact {i} ({:?}) outside its {what} by {over:e} (w_ext {w_ext:?}, \
             force {f:?})",
            c.model
        );
        let (normal, o, t) = independent_frame(c);
        let fo = Vector3::from(f.object);
        let want = normal * f_n + o * f_o + t * f_t;
        assert!(
            (fo - want).norm() <= 1e-9 * (1.0 + want.norm()),
            "{name}: contact {i}: object-frame force {fo:?} is not the local one {want:?}"
        );
        let moment = Vector3::from(c.position).cross(&fo) + normal * tau;
        for (x, y) in total
            .iter_mut()
            .zip([fo.x, fo.y, fo.z, moment.x, moment.y, moment.z])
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
    check_bracket(
        name,
        spec,
        &grasp,
        wrenches,
        &upper,
        &lower,
        "circumscribed LP",
    )
}

/// The bracket `lower <= sigma_exact <= upper` on every wrench, each within `BRACKET` of
/// sigma_exact, every exact answer checked; the relative gaps `(upper/exact - 1,
/// 1 - lower/exact)` per wrench. `lower_name` names the lower bound in messages.
fn check_bracket(
    name: &str,
    spec: &GraspSpec,
    grasp: &Grasp,
    wrenches: &[W6],
    upper: &[f64],
    lower: &[f64],
    lower_name: &str,
) -> Vec<(f64, f64)> {
    let exact = exact_solutions(grasp, wrenches);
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
            "{name}: the {lower_name}'s {} above sigma_exact {e} (w_ext {w:?})",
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

/// sigma of the walk on the table of `grasp` (whatever its cone approximation), checked
/// against the LP on the same generators that answers for tables too large to build
/// (`LinearizedSolver`, an interior-point method: to 1e-8 relative).
fn walk_sigmas(grasp: &Grasp, wrenches: &[W6]) -> Vec<f64> {
    let walk = inscribed_sigmas(grasp, wrenches);
    let mut lp = LinearizedSolver::new(grasp).unwrap();
    for (w, s) in wrenches.iter().zip(&walk) {
        let l = lp.solve(w).unwrap().sigma;
        assert!(
            rel(l, *s) <= 1e-8,
            "the linearized LP's {l} is not the walk's {s} (w_ext {w:?})"
        );
    }
    walk
}

/// The bracket with both tables on every wrench: the walk on the circumscribed table <=
/// sigma_exact <= the walk on the inscribed table, each within `BRACKET` of sigma_exact,
/// and every exact answer checked. Returns the relative gaps `(inscribed/exact - 1,
/// 1 - circumscribed/exact)` per wrench.
fn bracket_tables(name: &str, grasp: &Grasp, wrenches: &[W6]) -> Vec<(f64, f64)> {
    let spec = grasp.to_spec();
    let upper = walk_sigmas(
        &grasp.with_approximation(ConeApproximation::Inscribed),
        wrenches,
    );
    let lower = walk_sigmas(
        &grasp.with_approximation(ConeApproximation::Circumscribed),
        wrenches,
    );
    check_bracket(
        name,
        &spec,
        grasp,
        wrenches,
        &upper,
        &lower,
        "circumscribed walk",
    )
}

fn load(name: &str) -> Grasp {
    Grasp::load(&example(name)).unwrap()
}

/// The wrenches the tests put on a grasp: every 10th teapot instant and 30 random ones.
fn test_wrenches(grasp: &Grasp, seed: u64) -> Vec<W6> {
    let spec = grasp.to_spec();
    let f = spec.contacts.iter().map(|c| c.max_force).sum::<f64>();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut ws = teapot_every_10th();
    ws.extend(random_wrenches(&mut rng, 30, f, grasp_length(&spec)));
    ws
}

#[test]
fn soft_examples_are_bracketed_by_both_tables() {
    for (name, file) in [
        ("soft pinch", "pinch_soft.toml"),
        ("grasp (a), soft", "teapot_a_soft.toml"),
    ] {
        let grasp = load(file);
        assert!(grasp.model_counts()[ContactModel::Soft as usize] == grasp.len());
        let gaps = bracket_tables(name, &grasp, &test_wrenches(&grasp, 7));
        // The linearization costs something on most instants (the bounds are not the
        // exact value by accident), on both sides.
        let n = gaps.len();
        let costly = gaps.iter().filter(|g| g.0 > 1e-6 && g.1 > 1e-6).count();
        assert!(costly > n / 2, "{name}: only {costly} of {n} have a gap");
    }
}

#[test]
fn point_examples_are_bracketed_by_both_tables() {
    for (name, grasp) in [("grasp (a)", paper_a()), ("grasp (b)", paper_b())] {
        bracket_tables(name, &grasp, &test_wrenches(&grasp, 8));
    }
}

/// The generators of one contact from the documented formulas (inscribed), computed here:
/// `f^U n` for a frictionless contact; the cone edges of eq. 5 for a point contact (and a
/// soft one without torsional friction); for a soft one, the poles (pure torsion
/// `±mu_tau f^U`) and, at the latitudes `φ = l π / (2 (L + 1))`, `|l| <= L = max(1, n/4)`,
/// `f^U (n + mu cos φ (cos θ o + sin θ t))` with torsion `f^U mu_tau sin φ` at the azimuths
/// `θ = 2 π j / n` (only the poles without friction). As wrenches `[f, r × f + tau n]`.
fn independent_generators(spec: &GraspSpec) -> Vec<W6> {
    let mut out = Vec::new();
    for c in &spec.contacts {
        let (normal, o, t) = independent_frame(c);
        let r = Vector3::from(c.position);
        let n = c.friction_sides.unwrap_or(spec.friction_sides);
        let mu_tau = c.torsional_friction.unwrap_or(0.0);
        let mut push = |f: Vector3<f64>, tau: f64| {
            let m = r.cross(&f) + normal * tau;
            out.push([f.x, f.y, f.z, m.x, m.y, m.z]);
        };
        let ring = |phi: f64, j: usize| {
            let theta = 2.0 * PI * j as f64 / n as f64;
            (normal + (o * theta.cos() + t * theta.sin()) * (c.friction * phi.cos())) * c.max_force
        };
        match c.model {
            ContactModel::Frictionless => push(normal * c.max_force, 0.0),
            ContactModel::Soft if mu_tau > 0.0 => {
                push(normal * c.max_force, mu_tau * c.max_force);
                push(normal * c.max_force, -mu_tau * c.max_force);
                if c.friction > 0.0 {
                    let levels = (n / 4).max(1) as i64;
                    for l in -levels..=levels {
                        let phi = l as f64 * PI / (2.0 * (levels + 1) as f64);
                        for j in 1..=n {
                            push(ring(phi, j), c.max_force * mu_tau * phi.sin());
                        }
                    }
                }
            }
            _ => {
                for j in 1..=n {
                    push(ring(0.0, j), 0.0);
                }
            }
        }
    }
    out
}

/// A force-closure grasp (by LPs on [`independent_generators`]) of 2 to 5 contacts of
/// every model on a sphere-like object of random scale: point contacts, soft ones (some
/// without torsional friction, some without friction) and frictionless ones, each with
/// its own cone sides now and then; the first contact frictionless when `support`.
fn random_mixed_grasp(rng: &mut StdRng, support: bool) -> GraspSpec {
    loop {
        let scale = 10f64.powf(rng.random_range(-1.0..1.0));
        let m = rng.random_range(2..=5) + usize::from(support);
        let contacts = (0..m)
            .map(|i| {
                let d = Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                )
                .normalize();
                let tilt = Vector3::new(
                    rng.random_range(-0.3..0.3),
                    rng.random_range(-0.3..0.3),
                    rng.random_range(-0.3..0.3),
                );
                let mut c = ContactSpec {
                    position: (d * scale * rng.random_range(0.5..1.5)).into(),
                    normal: (-d + tilt).normalize().into(),
                    friction: rng.random_range(0.2..1.0),
                    max_force: rng.random_range(1.0..20.0),
                    ..Default::default()
                };
                let draw = if support && i == 0 {
                    9
                } else {
                    rng.random_range(0..9)
                };
                if draw < 6 && rng.random_bool(0.3) {
                    c.friction_sides = Some(rng.random_range(3..=6));
                }
                match draw {
                    0..=2 => {}
                    3..=5 => {
                        c.model = ContactModel::Soft;
                        c.torsional_friction = Some(scale * rng.random_range(0.05..0.5));
                    }
                    6 => {
                        c.model = ContactModel::Soft;
                        c.torsional_friction = Some(0.0);
                    }
                    7 | 8 => {
                        c.model = ContactModel::Soft;
                        c.friction = 0.0;
                        c.torsional_friction = Some(scale * rng.random_range(0.05..0.5));
                    }
                    _ => {
                        c.model = ContactModel::Frictionless;
                        c.friction = 0.0;
                    }
                }
                c
            })
            .collect();
        let spec = GraspSpec {
            friction_sides: rng.random_range(3..=6),
            contacts,
            ..Default::default()
        };
        if lp_force_closure(&spec, &independent_generators(&spec)) == Some(true) {
            return spec;
        }
    }
}

#[test]
fn random_mixed_grasps_are_bracketed_by_both_tables() {
    let mut rng = StdRng::seed_from_u64(1313);
    let mut models = [0usize; 3];
    let (mut untwisting, mut sliding) = (0, 0);
    let (mut solved, mut costly) = (0, 0);
    for i in 0..30 {
        let spec = random_mixed_grasp(&mut rng, i % 3 == 0);
        for c in &spec.contacts {
            if c.model == ContactModel::Soft {
                untwisting += usize::from(c.torsional_friction == Some(0.0));
                sliding += usize::from(c.friction == 0.0);
            }
        }
        let name = format!("mixed grasp {i}");
        let grasp = Grasp::from_spec(&spec, &name).unwrap();
        // The library's generators are the ones computed here.
        assert_eq!(
            grasp.wrench_count(),
            independent_generators(&spec).len(),
            "{name}"
        );
        for (n, k) in models.iter_mut().zip(grasp.model_counts()) {
            *n += k;
        }
        let f = spec.contacts.iter().map(|c| c.max_force).sum::<f64>();
        let ws = random_wrenches(&mut rng, 15, f, grasp_length(&spec));
        let gaps = bracket_tables(&name, &grasp, &ws);
        solved += gaps.len();
        costly += gaps.iter().filter(|g| g.0 > 1e-6 && g.1 > 1e-6).count();
    }
    // The bounds are apart on most wrenches: the bracket is not met by accident.
    assert!(
        costly > solved / 2,
        "only {costly} of {solved} wrenches have a gap"
    );
    println!(
        "models drawn: {models:?}, soft without torsion {untwisting}, without friction \
         {sliding}; {costly} of {solved} wrenches with a gap"
    );
    assert!(
        models.iter().all(|&n| n >= 10) && untwisting >= 5 && sliding >= 5,
        "models drawn: {models:?}, soft without torsion {untwisting}, without friction {sliding}"
    );
}

/// `grasp` with every soft contact's torsional friction set to `mu_tau`.
fn with_torsional_friction(grasp: &Grasp, mu_tau: f64) -> Grasp {
    let mut spec = grasp.to_spec();
    for c in &mut spec.contacts {
        c.torsional_friction = Some(mu_tau);
    }
    Grasp::from_spec(&spec, "torsion").unwrap()
}

/// `grasp` with every contact a point contact (same positions, normals, friction, bounds).
fn as_point_contacts(grasp: &Grasp) -> Grasp {
    let mut spec = grasp.to_spec();
    for c in &mut spec.contacts {
        c.model = ContactModel::Point;
        c.torsional_friction = None;
    }
    Grasp::from_spec(&spec, "point").unwrap()
}

/// The largest relative distance of the exact sigmas of `soft`, its torsional friction set
/// to each of `levels` in turn, from those of the same grasp with point contacts, per level.
fn distance_to_point(soft: &Grasp, levels: &[f64], ws: &[W6]) -> Vec<f64> {
    let point: Vec<f64> = exact_solutions(&as_point_contacts(soft), ws)
        .iter()
        .map(|s| s.sigma)
        .collect();
    levels
        .iter()
        .map(|&mu_tau| {
            let g = with_torsional_friction(soft, mu_tau);
            let spec = g.to_spec();
            let sols = exact_solutions(&g, ws);
            let mut worst = 0.0f64;
            for ((w, s), p) in ws.iter().zip(&sols).zip(&point) {
                check_exact("torsion", &spec, w, s);
                // Torsion can only help.
                assert!(
                    s.sigma <= p + BRACKET * p,
                    "mu_tau = {mu_tau}: {} above the point contacts' {p}",
                    s.sigma
                );
                worst = worst.max(rel(s.sigma, *p));
            }
            worst
        })
        .collect()
}

#[test]
fn soft_contacts_without_torsional_friction_are_point_contacts() {
    let levels = [1e-3, 1e-6, 0.0];
    // Grasp (a) with soft fingertips (torsional friction 0.6 mm at lengths of 20 to 64 mm).
    let soft = load("teapot_a_soft.toml");
    let ws = teapot_every_10th();
    let d = distance_to_point(&soft, &levels, &ws);
    println!("grasp (a): largest |sigma(mu_tau)/sigma_point - 1| at {levels:?}: {d:?}");
    // The distance falls with mu_tau, about in proportion, down to the solver's accuracy,
    // and is that accuracy at 0.
    assert!(d[0] > 1e-6, "{d:?}: torsion of 1e-3 mm changes nothing?");
    assert!(d[1] < d[0] * 1e-2, "{d:?}");
    assert!(d[2] < 1e-8, "{d:?}");
    // Grasp (b) with soft fingertips of the same torsional friction, built here.
    let mut spec = paper_b().to_spec();
    for c in &mut spec.contacts {
        c.model = ContactModel::Soft;
        c.torsional_friction = Some(0.6);
    }
    let soft_b = Grasp::from_spec(&spec, "grasp (b), soft").unwrap();
    let d = distance_to_point(&soft_b, &levels, &ws);
    println!("grasp (b): largest |sigma(mu_tau)/sigma_point - 1| at {levels:?}: {d:?}");
    assert!(d[0] > 1e-6, "{d:?}");
    assert!(d[1] < d[0] * 1e-2, "{d:?}");
    assert!(d[2] < 1e-8, "{d:?}");
}

#[test]
fn a_soft_pinch_twisted_about_its_axis_costs_more_as_torsion_vanishes() {
    // Point contacts cannot resist a twist about the line through both fingertips (the
    // exact program is infeasible); soft ones can, at a cost that grows as mu_tau falls.
    let pinch = load("pinch_soft.toml");
    let twist = [0.0, 0.0, -1.0, 30.0, 0.0, 0.0];
    let e = ExactSolver::new(&as_point_contacts(&pinch))
        .unwrap()
        .solve(&twist)
        .unwrap_err();
    assert!(e.to_string().contains("not force-closure"), "{e}");
    let mut last = 0.0;
    for mu_tau in [2.0, 0.2, 0.02] {
        let g = with_torsional_friction(&pinch, mu_tau);
        let s = ExactSolver::new(&g).unwrap().solve(&twist).unwrap();
        check_exact("twisted pinch", &g.to_spec(), &twist, &s);
        assert!(
            s.sigma > last,
            "mu_tau = {mu_tau}: {} after {last}",
            s.sigma
        );
        last = s.sigma;
    }
}

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[test]
fn the_gap_falls_with_more_sides_on_the_soft_pinch_and_grasp_a() {
    for (name, grasp) in [
        ("soft pinch", load("pinch_soft.toml")),
        ("grasp (a)", paper_a()),
    ] {
        let ws = teapot_every_10th();
        println!("{name}: median and max of inscribed/exact - 1 and 1 - circumscribed/exact");
        let mut rows = Vec::new();
        for n in [4usize, 8, 16] {
            let gaps = bracket_tables(&format!("{name}, n = {n}"), &grasp.with_sides(n), &ws);
            let insc: Vec<f64> = gaps.iter().map(|g| g.0).collect();
            let circ: Vec<f64> = gaps.iter().map(|g| g.1).collect();
            let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let row = [median(&insc), max(&insc), median(&circ), max(&circ)];
            println!(
                "{n:>3} {:>11.3e} {:>11.3e} {:>11.3e} {:>11.3e}",
                row[0], row[1], row[2], row[3]
            );
            rows.push((n, row));
        }
        for pair in rows.windows(2) {
            let ((a, ra), (b, rb)) = (pair[0], pair[1]);
            for q in 0..4 {
                assert!(
                    rb[q] < ra[q],
                    "{name}: gap statistic {q} does not fall from n = {a} to n = {b}: \
                     {ra:?} then {rb:?}"
                );
            }
        }
    }
}
