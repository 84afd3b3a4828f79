//! Shared helpers for the integration tests: grasps to test on, and oracles that do not use
//! the library's own algorithms (an enumeration of 6-subsets, and qhull with the
//! `qhull-compare` feature, for hulls; microlp on the dual LP for sigma); the contact
//! models' generators and the sets their forces must lie in (`models`); a table's polytope
//! in the subset search's form (`table_hull`).
#![allow(dead_code)]

pub mod models;
pub mod subset_hull;
pub mod table_hull;

use graspforce::prelude::*;
use graspforce::{ContactForce, ContactSpec, Grasp, GraspSpec, Solution};
use microlp::{ComparisonOp, OptimizationDirection, Problem, SolveOptions};
use nalgebra::Vector3;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
#[cfg(feature = "qhull-compare")]
use std::collections::BTreeSet;
use std::path::PathBuf;

pub type W6 = [f64; 6];

pub fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

pub fn paper_a() -> Grasp {
    Grasp::load(&example("teapot_a.toml")).unwrap()
}

pub fn paper_b() -> Grasp {
    Grasp::load(&example("teapot_b.toml")).unwrap()
}

/// A contact's frame `(n, o, t)` by the default convention (or its own tangent),
/// computed here with nalgebra, independently of the library.
pub fn independent_frame(
    c: &graspforce::ContactSpec,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let normal = Vector3::from(c.normal).normalize();
    let o = match c.tangent {
        Some(t) => {
            let t = Vector3::from(t);
            (t - normal * normal.dot(&t)).normalize()
        }
        None => {
            let zn = Vector3::z().cross(&normal);
            if zn.norm() < 1e-9 {
                Vector3::x()
            } else {
                zn.normalize()
            }
        }
    };
    (normal, o, normal.cross(&o))
}

/// Primitive wrenches computed here from the paper's formulas (eq. 5, 9) and the default
/// frame convention, with nalgebra, independently of the library.
pub fn independent_wrenches(spec: &GraspSpec) -> Vec<W6> {
    let n = spec.friction_sides;
    let mut out = Vec::new();
    for c in &spec.contacts {
        let (normal, o, t) = independent_frame(c);
        let r = Vector3::from(c.position);
        for j in 1..=n {
            let theta = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
            let f = (normal + (o * theta.cos() + t * theta.sin()) * c.friction) * c.max_force;
            let tau = r.cross(&f);
            out.push([f.x, f.y, f.z, tau.x, tau.y, tau.z]);
        }
    }
    out
}

/// A scaling of wrench space chosen here (not the library's): forces by the largest force
/// bound, torques by that and the largest contact distance.
pub fn oracle_scale(spec: &GraspSpec) -> W6 {
    let f = spec
        .contacts
        .iter()
        .map(|c| c.max_force)
        .fold(0.0, f64::max);
    let l = spec
        .contacts
        .iter()
        .map(|c| Vector3::from(c.position).norm())
        .fold(0.0, f64::max)
        .max(1e-12);
    [
        1.0 / f,
        1.0 / f,
        1.0 / f,
        1.0 / (f * l),
        1.0 / (f * l),
        1.0 / (f * l),
    ]
}

fn scaled(w: &W6, s: &W6) -> W6 {
    std::array::from_fn(|i| w[i] * s[i])
}

/// microlp's options for every LP of the tests: feasibility to 1e-10.
pub fn lp_options() -> SolveOptions {
    let mut o = SolveOptions::default();
    o.tolerances.feasibility = 1e-10;
    o
}

/// The dual LP (eq. 14), `max d·u` subject to `w_k·u <= 1` with `u` free, by microlp:
/// its optimum and an optimal `u`.
pub fn dual_lp<'a>(wrenches: impl IntoIterator<Item = &'a W6>, d: &W6) -> (f64, W6) {
    let (lp, u) = dual_problem(wrenches, d, false);
    let sol = lp
        .solve_with(lp_options())
        .expect("the dual LP solves")
        .into_solution()
        .expect("the dual LP has a solution");
    (sol.objective(), std::array::from_fn(|i| sol[u[i]]))
}

/// The dual LP of [`dual_lp`] for microlp, each constraint `w_k·u <= 1` divided by `|w_k|`
/// when `unit_rows` (the same LP, its rows of one size).
fn dual_problem<'a>(
    wrenches: impl IntoIterator<Item = &'a W6>,
    d: &W6,
    unit_rows: bool,
) -> (Problem, Vec<microlp::Variable>) {
    let mut lp = Problem::new(OptimizationDirection::Maximize);
    let u: Vec<_> = d
        .iter()
        .map(|&c| lp.add_var(c, (f64::NEG_INFINITY, f64::INFINITY)))
        .collect();
    for wk in wrenches {
        if unit_rows {
            let len = wk.iter().map(|x| x * x).sum::<f64>().sqrt();
            lp.add_constraint(
                u.iter().zip(wk).map(|(&v, &c)| (v, c / len)),
                ComparisonOp::Le,
                1.0 / len,
            );
        } else {
            lp.add_constraint(
                u.iter().zip(wk).map(|(&v, &c)| (v, c)),
                ComparisonOp::Le,
                1.0,
            );
        }
    }
    (lp, u)
}

/// sigma by the dual LP (eq. 14), in the oracle's scaled coordinates `w' = S w` and
/// `u' = S^{-1} u`, where `w·u = w'·u'`.
pub fn lp_sigma(spec: &GraspSpec, wrenches: &[W6], w: &W6) -> f64 {
    let s = oracle_scale(spec);
    let scaled_wrenches: Vec<W6> = wrenches.iter().map(|wk| scaled(wk, &s)).collect();
    dual_lp(&scaled_wrenches, &scaled(w, &s)).0
}

/// sigma as [`lp_sigma`] solves it, with each constraint `w_k·u <= 1` divided by `|w_k|`
/// (in the oracle's scaled units): force bounds 1e9 apart make the rows 1e9 apart in size,
/// beyond what microlp takes. `None` when microlp fails.
pub fn lp_sigma_unit_rows(spec: &GraspSpec, wrenches: &[W6], w: &W6) -> Option<f64> {
    let s = oracle_scale(spec);
    let scaled_wrenches: Vec<W6> = wrenches.iter().map(|wk| scaled(wk, &s)).collect();
    let (lp, _) = dual_problem(&scaled_wrenches, &scaled(w, &s), true);
    let sol = lp.solve_with(lp_options()).ok()?.into_solution().ok()?;
    Some(sol.objective())
}

/// The force-closure margin by LPs: the largest least sigma among the twelve wrenches
/// `±e_i` of the oracle's scaled space (infinite when one cannot be produced at all), or
/// `None` when the LP solver could not decide.
pub fn lp_closure_cost(spec: &GraspSpec, wrenches: &[W6]) -> Option<f64> {
    let s = oracle_scale(spec);
    let mut worst = 0.0f64;
    for d in 0..12 {
        let mut target = [0.0; 6];
        target[d / 2] = if d % 2 == 0 { 1.0 } else { -1.0 };
        let mut lp = Problem::new(OptimizationDirection::Minimize);
        let lam: Vec<_> = wrenches
            .iter()
            .map(|_| lp.add_var(1.0, (0.0, f64::INFINITY)))
            .collect();
        for (r, &rhs) in target.iter().enumerate() {
            lp.add_constraint(
                lam.iter().zip(wrenches).map(|(&v, wk)| (v, wk[r] * s[r])),
                ComparisonOp::Eq,
                rhs,
            );
        }
        match lp.solve_with(lp_options()) {
            Err(microlp::Error::Infeasible) => return Some(f64::INFINITY),
            Err(_) => return None,
            Ok(outcome) => worst = worst.max(outcome.into_solution().ok()?.objective()),
        }
    }
    Some(worst)
}

/// Force closure by LPs: the origin is strictly inside conv{w_k} exactly when the cone of
/// the wrenches is all of R⁶, that is when each of the twelve `±e_i` is a nonnegative
/// combination of them (with a bounded cost, which keeps away from the boundary).
/// `None` when the LP solver could not decide.
pub fn lp_force_closure(spec: &GraspSpec, wrenches: &[W6]) -> Option<bool> {
    lp_closure_cost(spec, wrenches).map(|cost| cost < 1e6)
}

/// Facets of conv{w_k} by qhull, each as its set of incident wrenches (merged by that set),
/// and the adjacency between them from qhull's facet neighbours.
#[cfg(feature = "qhull-compare")]
pub struct QhullHull {
    pub facets: BTreeSet<Vec<u32>>,
    pub adjacency: BTreeSet<(Vec<u32>, Vec<u32>)>,
}

#[cfg(feature = "qhull-compare")]
pub fn qhull_hull(spec: &GraspSpec, wrenches: &[W6]) -> QhullHull {
    let s = oracle_scale(spec);
    let pts: Vec<W6> = wrenches.iter().map(|w| scaled(w, &s)).collect();
    let qh = qhull::Qh::builder()
        .compute(true)
        .build_from_iter(pts.iter().map(|p| p.to_vec()))
        .expect("qhull computes the hull");
    let incidence = |f: &qhull::Facet<'_>| -> Vec<u32> {
        let n = f.normal().expect("facet normal");
        let off = f.offset();
        pts.iter()
            .enumerate()
            .filter(|(_, p)| {
                let d: f64 = p.iter().zip(n).map(|(a, b)| a * b).sum::<f64>() + off;
                d.abs() <= 1e-9 * (1.0 + off.abs())
            })
            .map(|(k, _)| k as u32)
            .collect()
    };
    let mut facets = BTreeSet::new();
    let mut adjacency = BTreeSet::new();
    for f in qh.facets() {
        let a = incidence(&f);
        for g in f.neighbors().expect("neighbours").iter() {
            let b = incidence(&g);
            if a != b {
                let pair = if a < b {
                    (a.clone(), b)
                } else {
                    (b, a.clone())
                };
                adjacency.insert(pair);
            }
        }
        facets.insert(a);
    }
    QhullHull { facets, adjacency }
}

/// A force-closure grasp drawn at random ([`random_candidate`] until an LP finds one
/// force-closure).
pub fn random_grasp(rng: &mut StdRng, m: usize, sides: usize) -> GraspSpec {
    loop {
        let spec = random_candidate(rng, m, sides);
        if lp_force_closure(&spec, &independent_wrenches(&spec)) == Some(true) {
            return spec;
        }
    }
}

/// A grasp drawn at random, force-closure or not: `m` point contacts with `sides`-sided
/// cones on a sphere-like object of a random scale between 1e-2 and 1e2, inward normals
/// tilted by up to ~30 degrees.
pub fn random_candidate(rng: &mut StdRng, m: usize, sides: usize) -> GraspSpec {
    let scale = 10f64.powf(rng.random_range(-2.0..2.0));
    let contacts = (0..m)
        .map(|_| {
            let d = random_unit(rng);
            let radius = scale * rng.random_range(0.5..1.5);
            let tilt = random_unit(rng) * 0.5;
            let normal = (-d + tilt).normalize();
            ContactSpec {
                position: (d * radius).into(),
                normal: normal.into(),
                friction: rng.random_range(0.2..1.0),
                max_force: rng.random_range(1.0..20.0),
                tangent: None,
                ..Default::default()
            }
        })
        .collect();
    GraspSpec {
        friction_sides: sides,
        contacts,
        ..Default::default()
    }
}

fn random_unit(rng: &mut StdRng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

/// `count` random force-closure grasps with 3–6 contacts and 4–12 sides.
pub fn random_grasps(count: usize, seed: u64) -> Vec<GraspSpec> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let m = rng.random_range(3..=6);
            let sides = rng.random_range(4..=12);
            random_grasp(&mut rng, m, sides)
        })
        .collect()
}

/// A contact with the default tangent frame.
pub fn bounded_contact(
    position: [f64; 3],
    normal: [f64; 3],
    friction: f64,
    max_force: f64,
) -> ContactSpec {
    ContactSpec {
        position,
        normal,
        friction,
        max_force,
        tangent: None,
        ..Default::default()
    }
}

fn contact(position: [f64; 3], normal: [f64; 3], friction: f64) -> ContactSpec {
    bounded_contact(position, normal, friction, 10.0)
}

/// Symmetric grasps, where facets carry many more wrenches than six.
pub fn symmetric_grasps() -> Vec<(&'static str, GraspSpec)> {
    let cube = GraspSpec {
        friction_sides: 8,
        contacts: vec![
            contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], 0.5),
            contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.5),
            contact([0.0, 1.0, 0.0], [0.0, -1.0, 0.0], 0.5),
            contact([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], 0.5),
            contact([0.0, 0.0, 1.0], [0.0, 0.0, -1.0], 0.5),
            contact([0.0, 0.0, -1.0], [0.0, 0.0, 1.0], 0.5),
        ],
        ..Default::default()
    };
    let box_pairs = GraspSpec {
        friction_sides: 6,
        contacts: vec![
            contact([2.0, 0.0, 0.5], [-1.0, 0.0, 0.0], 0.5),
            contact([-2.0, 0.0, 0.5], [1.0, 0.0, 0.0], 0.5),
            contact([0.0, 1.0, -0.5], [0.0, -1.0, 0.0], 0.5),
            contact([0.0, -1.0, -0.5], [0.0, 1.0, 0.0], 0.5),
        ],
        ..Default::default()
    };
    let square = GraspSpec {
        friction_sides: 4,
        contacts: vec![
            contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], 0.5),
            contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.5),
            contact([0.0, 1.0, 0.0], [0.0, -1.0, 0.0], 0.5),
            contact([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], 0.5),
        ],
        ..Default::default()
    };
    let s = 1.0 / 3f64.sqrt();
    let tetra = GraspSpec {
        friction_sides: 6,
        contacts: [
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ]
        .iter()
        .map(|p| contact(p.map(|x| x * s), p.map(|x| -x * s), 0.4))
        .collect(),
        ..Default::default()
    };
    vec![
        ("cube at six face centres", cube),
        ("two antipodal pairs on a box", box_pairs),
        ("square grasp", square),
        ("regular tetrahedron", tetra),
    ]
}

/// Random external wrenches with force components of size `force` and torques of size
/// `force * length`.
pub fn random_wrenches(rng: &mut StdRng, count: usize, force: f64, length: f64) -> Vec<W6> {
    (0..count)
        .map(|_| {
            std::array::from_fn(|i| {
                let s = if i < 3 { force } else { force * length };
                s * rng.random_range(-1.0..1.0)
            })
        })
        .collect()
}

/// A length typical of the grasp: its largest contact distance from the origin.
pub fn grasp_length(spec: &GraspSpec) -> f64 {
    spec.contacts
        .iter()
        .map(|c| Vector3::from(c.position).norm())
        .fold(0.0, f64::max)
}

/// The wrench `[f, r × f]` a contact's force applies to the object, with the contact's
/// force checked against its local components.
fn contact_wrench(c: &ContactSpec, f: &ContactForce) -> W6 {
    let fo = Vector3::from(f.object);
    let tau = Vector3::from(c.position).cross(&fo);
    // The normal component is the projection on the normal.
    let n = Vector3::from(c.normal).normalize();
    assert!((fo.dot(&n) - f.local[0]).abs() <= 1e-9 * (1.0 + fo.norm()));
    assert!((Vector3::from(f.local).norm() - fo.norm()).abs() <= 1e-9 * (1.0 + fo.norm()));
    [fo.x, fo.y, fo.z, tau.x, tau.y, tau.z]
}

/// `|S(Σ G_i f_i + w_ext)| / |S w_ext|` in the oracle's scaled units, computed here from
/// the object-frame forces and the contact positions; also checks the local frame.
pub fn residual(spec: &GraspSpec, sol: &Solution, w_ext: &W6, s: &W6) -> f64 {
    let mut total = [0.0; 6];
    for (f, c) in sol.forces.iter().zip(&spec.contacts) {
        for (t, x) in total.iter_mut().zip(contact_wrench(c, f)) {
            *t += x;
        }
    }
    let num: f64 = (0..6).map(|i| ((total[i] + w_ext[i]) * s[i]).powi(2)).sum();
    let den: f64 = (0..6).map(|i| (w_ext[i] * s[i]).powi(2)).sum();
    (num / den.max(1e-300)).sqrt()
}

/// The backward error of the equilibrium: `|Σ_i G_i f_i + w_ext|` relative to
/// `|w_ext| + Σ_i |G_i f_i|` (each wrench measured in the oracle's scale `s`). On a grasp
/// near the edge of force closure, forces far larger than a small `w_ext` balance it, and
/// rounding in their sum is relative to them, not to `w_ext`; this measures that.
pub fn backward_residual(spec: &GraspSpec, sol: &Solution, w_ext: &W6, s: &W6) -> f64 {
    let norm = |w: &W6| (0..6).map(|i| (w[i] * s[i]).powi(2)).sum::<f64>().sqrt();
    let mut total = *w_ext;
    let mut size = norm(w_ext);
    for (f, c) in sol.forces.iter().zip(&spec.contacts) {
        let wi = contact_wrench(c, f);
        for (t, x) in total.iter_mut().zip(wi) {
            *t += x;
        }
        size += norm(&wi);
    }
    norm(&total) / size.max(1e-300)
}

/// Sigma as the answer's forces give it, `Σ f_in / f_i^U` (eq. 3), for a check against the
/// sigma the method reports.
pub fn sigma_of_forces(spec: &GraspSpec, sol: &Solution) -> f64 {
    sol.forces
        .iter()
        .zip(&spec.contacts)
        .map(|(f, c)| f.local[0] / c.max_force)
        .sum()
}

/// `|a - b| / max(|b|, tiny)`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// How far contact forces lie outside their linearized cones, relative to `f_i^U`,
/// computed here: the tangential part must lie in the regular `n`-gon of circumradius
/// `mu f_n` whose corners are the cone edges (eq. 5), that is within `mu f_n cos(pi/n)` of
/// the centre along each side's normal, at angle `2 pi (j + 1/2) / n`.
pub fn cone_violation(spec: &GraspSpec, sol: &Solution) -> f64 {
    let n = spec.friction_sides as f64;
    let mut worst = 0.0f64;
    for (f, c) in sol.forces.iter().zip(&spec.contacts) {
        let [fnorm, fo, ft] = f.local;
        worst = worst.max(-fnorm / c.max_force);
        for j in 0..spec.friction_sides {
            let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / n;
            let over = fo * phi.cos() + ft * phi.sin()
                - c.friction * fnorm * (std::f64::consts::PI / n).cos();
            worst = worst.max(over / c.max_force);
        }
    }
    worst
}
