//! The contact models as the tests see them, computed here from the grasp file's fields
//! with nalgebra and this file's own arithmetic, never from the library's generators:
//! each contact's linearized generators and their primitive wrenches, the exact cones and
//! limit surfaces the forces must satisfy, and random grasps that mix the models.
//!
//! The generators follow the design's description: a point contact (paper eq. 5) has the
//! `n` edges `f^U [1, mu cos θ_j, mu sin θ_j]`, `θ_j = 2 pi j / n`; a frictionless one the
//! single force `f^U n`; a soft one, with `L = max(1, n / 4)`, the two pure torsions
//! `± mu_tau f^U` about `n` (the poles) and, at each latitude `φ_l = l pi / (2 (L + 1))`,
//! `l = -L..=L`, the ring `f^U [1, mu cos φ_l cos θ_j, mu cos φ_l sin θ_j]` with torsion
//! `f^U mu_tau sin φ_l`: every one on the limit surface
//! `(f_o^2 + f_t^2)/mu^2 + (tau/mu_tau)^2 = f_n^2`. A soft contact without torsional
//! friction is a point contact; one without friction keeps only the poles. Circumscribed
//! generators scale the tangential and torsional parts by the reciprocal of the distance
//! from the centre to the nearest face of the unit generators' hull, found here by a
//! search over all planes through three generators.

use super::{W6, independent_frame, lp_closure_cost};
use graspforce::{ContactSpec, GraspSpec, Solution};
use nalgebra::Vector3;
use rand::Rng;
use rand::rngs::StdRng;
use serde::de::DeserializeOwned;
use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::Mutex;

/// One generator of one contact: the local force `[f_n, f_o, f_t]`, the torsion about the
/// normal, and the primitive wrench `[R s; r × (R s) + tau n]`.
#[derive(Debug, Clone, Copy)]
pub struct ModelGenerator {
    /// The contact (0-based).
    pub contact: usize,
    pub local: [f64; 3],
    pub torsion: f64,
    pub wrench: W6,
}

/// A contact model, as the grasp file names it. (The library's own enum is not exported
/// from the crate, though grasp specifications hold it: it is set here through its name,
/// as a grasp file sets it, and read through [`Model::name`].)
///
/// [`Model::name`]: graspforce::Contact
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    Point,
    Frictionless,
    Soft,
}

impl Model {
    pub const ALL: [Model; 3] = [Model::Point, Model::Frictionless, Model::Soft];

    pub fn name(self) -> &'static str {
        match self {
            Model::Point => "point",
            Model::Frictionless => "frictionless",
            Model::Soft => "soft",
        }
    }

    /// The model of a contact of a grasp file.
    pub fn of(c: &ContactSpec) -> Model {
        let name = c.model.name();
        Model::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .unwrap_or_else(|| panic!("unknown contact model {name}"))
    }

    /// Sets the model of a contact of a grasp file.
    pub fn set(self, c: &mut ContactSpec) {
        c.model = by_name(self.name());
    }
}

/// A value of one of the library's enums of grasp files from its name in a file.
pub fn by_name<T: DeserializeOwned>(name: &str) -> T {
    serde_json::from_value(serde_json::Value::String(name.to_owned()))
        .unwrap_or_else(|e| panic!("`{name}`: {e}"))
}

/// Whether a grasp's generators circumscribe its cones.
pub fn is_circumscribed(spec: &GraspSpec) -> bool {
    spec.cone_approximation.name() == "circumscribed"
}

/// The cone sides of contact `i`: its own, or the grasp's.
pub fn sides(spec: &GraspSpec, i: usize) -> usize {
    spec.contacts[i]
        .friction_sides
        .unwrap_or(spec.friction_sides)
}

/// The torsional friction of a contact (0 unless it is soft).
pub fn mu_tau(c: &ContactSpec) -> f64 {
    match Model::of(c) {
        Model::Soft => c.torsional_friction.unwrap_or(0.0),
        _ => 0.0,
    }
}

/// What a contact's generators amount to: the point cone, the normal ray, the soft
/// contact's rings and poles, or the poles alone.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Cone,
    Ray,
    Rings,
    Poles,
}

pub fn shape(c: &ContactSpec) -> Shape {
    match Model::of(c) {
        Model::Frictionless => Shape::Ray,
        Model::Point => Shape::Cone,
        Model::Soft if mu_tau(c) == 0.0 => Shape::Cone,
        Model::Soft if c.friction == 0.0 => Shape::Poles,
        Model::Soft => Shape::Rings,
    }
}

/// `L = max(1, n / 4)`, the torsion levels on each side of a soft contact's equator.
pub fn levels(n: usize) -> usize {
    (n / 4).max(1)
}

/// How many generators contact `i` has.
pub fn generator_count(spec: &GraspSpec, i: usize) -> usize {
    let n = sides(spec, i);
    match shape(&spec.contacts[i]) {
        Shape::Cone => n,
        Shape::Ray => 1,
        Shape::Poles => 2,
        Shape::Rings => (2 * levels(n) + 1) * n + 2,
    }
}

/// `K`, the sum of the contacts' generator counts.
pub fn wrench_count(spec: &GraspSpec) -> usize {
    (0..spec.contacts.len())
        .map(|i| generator_count(spec, i))
        .sum()
}

/// The latitudes of a soft contact's generators from pole to pole: `-pi/2`, the rings
/// `l pi / (2 (L + 1))` for `l = -L..=L`, `pi/2`.
fn latitudes(n: usize) -> Vec<f64> {
    let l = levels(n) as i64;
    (-(l + 1)..=(l + 1))
        .map(|i| i as f64 * FRAC_PI_2 / (l + 1) as f64)
        .collect()
}

/// The unit generators of a soft contact in the coordinates `(f_o/mu, f_t/mu, tau/mu_tau)`
/// per unit normal force: points of the unit sphere, poles included.
fn unit_soft_points(n: usize) -> Vec<Vector3<f64>> {
    let mut out = Vec::new();
    let lat = latitudes(n);
    for (a, &phi) in lat.iter().enumerate() {
        if a == 0 || a + 1 == lat.len() {
            out.push(Vector3::new(0.0, 0.0, phi.signum()));
            continue;
        }
        for j in 1..=n {
            let theta = 2.0 * PI * j as f64 / n as f64;
            out.push(Vector3::new(
                phi.cos() * theta.cos(),
                phi.cos() * theta.sin(),
                phi.sin(),
            ));
        }
    }
    out
}

/// The distance from the origin to the nearest face of conv(`points`) (the origin
/// inside), by trying every plane through three points: a plane with every point on one
/// side of it carries a face.
pub fn inradius(points: &[Vector3<f64>]) -> f64 {
    let mut nearest = f64::INFINITY;
    let k = points.len();
    for a in 0..k {
        for b in a + 1..k {
            for c in b + 1..k {
                let (p, q, r) = (points[a], points[b], points[c]);
                let normal = (q - p).cross(&(r - p));
                let len = normal.norm();
                if len < 1e-9 {
                    continue;
                }
                let mut normal = normal / len;
                let mut d = normal.dot(&p);
                if d < 0.0 {
                    normal = -normal;
                    d = -d;
                }
                if d < nearest && points.iter().all(|x| normal.dot(x) <= d + 1e-12) {
                    nearest = d;
                }
            }
        }
    }
    nearest
}

/// The circumscribed factor of a soft contact with rings of `n` azimuths (cached: it
/// depends on `n` alone).
fn soft_factor(n: usize) -> f64 {
    static CACHE: Mutex<Option<HashMap<usize, f64>>> = Mutex::new(None);
    if let Some(&k) = CACHE.lock().unwrap().get_or_insert_default().get(&n) {
        return k;
    }
    let k = 1.0 / inradius(&unit_soft_points(n));
    CACHE.lock().unwrap().get_or_insert_default().insert(n, k);
    k
}

/// The factor on contact `i`'s friction and torsional friction that its generators use:
/// 1 when inscribed; when circumscribed, `1 / cos(pi / n)` for a point cone (the inradius
/// of the regular `n`-gon of its edges), the soft factor of [`inradius`] for rings, and 1
/// for the poles (they span the exact segment) and the ray.
pub fn scale(spec: &GraspSpec, i: usize) -> f64 {
    if !is_circumscribed(spec) {
        return 1.0;
    }
    let n = sides(spec, i);
    match shape(&spec.contacts[i]) {
        Shape::Cone => 1.0 / (PI / n as f64).cos(),
        Shape::Rings => soft_factor(n),
        Shape::Ray | Shape::Poles => 1.0,
    }
}

/// Every generator of the grasp, contact by contact in file order, each contact's in the
/// order the design gives (the cone edges `j = 1..=n`; a soft contact's from its negative
/// pole to its positive one, ring by ring).
pub fn model_generators(spec: &GraspSpec) -> Vec<ModelGenerator> {
    let mut out = Vec::new();
    for (i, c) in spec.contacts.iter().enumerate() {
        let (normal, o, t) = independent_frame(c);
        let r = Vector3::from(c.position);
        let f = c.max_force;
        let k = scale(spec, i);
        let (mu, mt) = (c.friction * k, mu_tau(c) * k);
        let n = sides(spec, i);
        let mut emit = |local: [f64; 3], torsion: f64| {
            let force = normal * local[0] + o * local[1] + t * local[2];
            let moment = r.cross(&force) + normal * torsion;
            out.push(ModelGenerator {
                contact: i,
                local,
                torsion,
                wrench: [force.x, force.y, force.z, moment.x, moment.y, moment.z],
            });
        };
        let ring = |emit: &mut dyn FnMut([f64; 3], f64), phi: f64| {
            for j in 1..=n {
                let theta = 2.0 * PI * j as f64 / n as f64;
                emit(
                    [
                        f,
                        f * mu * phi.cos() * theta.cos(),
                        f * mu * phi.cos() * theta.sin(),
                    ],
                    f * mt * phi.sin(),
                );
            }
        };
        match shape(c) {
            Shape::Ray => emit([f, 0.0, 0.0], 0.0),
            Shape::Cone => ring(&mut emit, 0.0),
            Shape::Poles => {
                emit([f, 0.0, 0.0], -f * mt);
                emit([f, 0.0, 0.0], f * mt);
            }
            Shape::Rings => {
                let lat = latitudes(n);
                for (a, &phi) in lat.iter().enumerate() {
                    if a == 0 || a + 1 == lat.len() {
                        emit([f, 0.0, 0.0], f * mt * phi.signum());
                    } else {
                        ring(&mut emit, phi);
                    }
                }
            }
        }
    }
    out
}

/// The primitive wrenches of [`model_generators`].
pub fn model_wrenches(spec: &GraspSpec) -> Vec<W6> {
    model_generators(spec).iter().map(|g| g.wrench).collect()
}

/// How far the forces of an answer lie outside what each contact may transmit, each
/// relative to that contact's `f_i^U` (the largest over the contacts, 0 when inside).
#[derive(Debug, Clone, Copy, Default)]
pub struct ForceChecks {
    /// Soft contacts: outside the exact limit surface (with the circumscribed factor on
    /// `mu` and `mu_tau` for a circumscribed grasp), measured along `f_n`.
    pub limit_surface: f64,
    /// Point contacts: outside the exact circular cone `|(f_o, f_t)| <= mu f_n` (the
    /// circumscribed one, `mu / cos(pi/n)`, for a circumscribed grasp).
    pub circular_cone: f64,
    /// Point contacts: outside the linearized pyramid of its generators.
    pub pyramid: f64,
    /// Frictionless contacts: the tangential part, and a negative normal part.
    pub off_normal: f64,
    /// Point and frictionless contacts: the size of the torsion, which they cannot carry.
    pub torsion: f64,
    /// The object-frame force against `f_n n + f_o o + t f_t` with the frame built here.
    pub frame: f64,
}

impl ForceChecks {
    pub fn worst(&mut self, other: &ForceChecks) {
        self.limit_surface = self.limit_surface.max(other.limit_surface);
        self.circular_cone = self.circular_cone.max(other.circular_cone);
        self.pyramid = self.pyramid.max(other.pyramid);
        self.off_normal = self.off_normal.max(other.off_normal);
        self.torsion = self.torsion.max(other.torsion);
        self.frame = self.frame.max(other.frame);
    }

    /// The largest of them.
    pub fn max(&self) -> f64 {
        [
            self.limit_surface,
            self.circular_cone,
            self.pyramid,
            self.off_normal,
            self.torsion,
            self.frame,
        ]
        .into_iter()
        .fold(0.0, f64::max)
    }
}

/// The checks of [`ForceChecks`] on every contact force of `sol`.
pub fn force_checks(spec: &GraspSpec, sol: &Solution) -> ForceChecks {
    let mut out = ForceChecks::default();
    for (i, (f, c)) in sol.forces.iter().zip(&spec.contacts).enumerate() {
        let [f_n, f_o, f_t] = f.local;
        let tau = f.torsion;
        let fu = c.max_force;
        let k = scale(spec, i);
        let (mu, mt) = (c.friction * k, mu_tau(c) * k);
        let (normal, o, t) = independent_frame(c);
        let want = normal * f_n + o * f_o + t * f_t;
        let size = Vector3::from(f.local).norm().max(fu);
        out.frame = out
            .frame
            .max((Vector3::from(f.object) - want).norm() / size);
        let pull = (-f_n / fu).max(0.0);
        let tangential = f_o.hypot(f_t);
        match shape(c) {
            Shape::Ray => {
                out.off_normal = out.off_normal.max(pull).max(tangential / fu);
                out.torsion = out.torsion.max(tau.abs() / fu);
            }
            Shape::Cone => {
                out.circular_cone = out
                    .circular_cone
                    .max(pull)
                    .max((tangential - mu * f_n) / fu);
                let n = sides(spec, i);
                for j in 0..n {
                    let mid = 2.0 * PI * (j as f64 + 0.5) / n as f64;
                    let over = f_o * mid.cos() + f_t * mid.sin() - mu * f_n * (PI / n as f64).cos();
                    out.pyramid = out.pyramid.max(pull).max(over / fu);
                }
                out.torsion = out.torsion.max(tau.abs() / fu);
            }
            Shape::Poles => {
                // The segment |tau| <= mu_tau f_n on the normal.
                let over = (tau.abs() / mt - f_n) / fu;
                out.limit_surface = out.limit_surface.max(pull).max(over).max(tangential / fu);
            }
            Shape::Rings => {
                let r = ((f_o / mu).powi(2) + (f_t / mu).powi(2) + (tau / mt).powi(2)).sqrt();
                out.limit_surface = out.limit_surface.max(pull).max((r - f_n) / fu);
            }
        }
    }
    out
}

/// `Σ_i [F_i; r_i × F_i + tau_i n_i]`, the wrench the forces of `sol` apply, computed here
/// from the object-frame forces, the torsions and the grasp file's positions and normals.
pub fn applied_wrench(spec: &GraspSpec, sol: &Solution) -> W6 {
    let mut total = [0.0; 6];
    for (f, c) in sol.forces.iter().zip(&spec.contacts) {
        let force = Vector3::from(f.object);
        let normal = Vector3::from(c.normal).normalize();
        let moment = Vector3::from(c.position).cross(&force) + normal * f.torsion;
        for (t, x) in total
            .iter_mut()
            .zip([force.x, force.y, force.z, moment.x, moment.y, moment.z])
        {
            *t += x;
        }
    }
    total
}

/// The equilibrium `Σ_i [F_i; r_i × F_i + tau_i n_i] + w_ext = 0` relative to `|w_ext|`,
/// both measured with the scale `s`, and relative to `|w_ext| + Σ_i |w_i|` (the backward
/// error, which rounding bounds however large the internal forces).
pub fn model_residuals(spec: &GraspSpec, sol: &Solution, w_ext: &W6, s: &W6) -> (f64, f64) {
    let norm = |w: &W6| (0..6).map(|i| (w[i] * s[i]).powi(2)).sum::<f64>().sqrt();
    let total = applied_wrench(spec, sol);
    let res: W6 = std::array::from_fn(|i| total[i] + w_ext[i]);
    let mut size = norm(w_ext);
    for (f, c) in sol.forces.iter().zip(&spec.contacts) {
        let one = GraspSpec {
            contacts: vec![c.clone()],
            ..spec.clone()
        };
        let single = Solution {
            forces: vec![*f],
            ..sol.clone()
        };
        size += norm(&applied_wrench(&one, &single));
    }
    let r = norm(&res);
    (r / norm(w_ext).max(1e-300), r / size.max(1e-300))
}

/// What [`random_mixed_grasp`] draws.
#[derive(Debug, Clone, Copy)]
pub struct MixedOptions {
    /// Contacts, inclusive.
    pub contacts: (usize, usize),
    /// Cone sides, inclusive.
    pub sides: (usize, usize),
    /// The most primitive wrenches `K` (drawn again above it).
    pub max_wrenches: usize,
    /// The chance that a grasp is circumscribed.
    pub circumscribed: f64,
}

/// A random grasp mixing the three models (not necessarily force-closure): `m` contacts on
/// a sphere-like object of a random size `R` between 1e-2 and 1e2, inward normals tilted by
/// up to ~30 degrees; about 45 % point contacts, 35 % soft and 20 % frictionless; friction
/// 0.2..1; soft contacts with torsional friction `R` times 1e-3..1e-1 (a fingertip patch
/// of a fraction of the object's size), a few of them without friction or without
/// torsional friction; a contact's own cone sides three times in ten, its own tangent one
/// time in five.
pub fn random_mixed_grasp(rng: &mut StdRng, o: &MixedOptions) -> GraspSpec {
    loop {
        let m = rng.random_range(o.contacts.0..=o.contacts.1);
        let size = 10f64.powf(rng.random_range(-2.0..2.0));
        let contacts = (0..m)
            .map(|_| {
                let d = super::random_unit(rng);
                let radius = size * rng.random_range(0.5..1.5);
                let normal = (-d + super::random_unit(rng) * 0.5).normalize();
                let draw = rng.random_range(0.0..1.0);
                let model = if draw < 0.45 {
                    Model::Point
                } else if draw < 0.8 {
                    Model::Soft
                } else {
                    Model::Frictionless
                };
                let mut friction = rng.random_range(0.2..1.0);
                let mut torsional_friction = None;
                match model {
                    Model::Frictionless => friction = 0.0,
                    Model::Soft => {
                        let odd = rng.random_range(0.0..1.0);
                        let mt = size * 10f64.powf(rng.random_range(-3.0..-1.0));
                        torsional_friction = Some(if odd < 0.04 { 0.0 } else { mt });
                        if (0.04..0.08).contains(&odd) {
                            friction = 0.0;
                        }
                    }
                    Model::Point => {}
                }
                let friction_sides = (model != Model::Frictionless && rng.random_bool(0.3))
                    .then(|| rng.random_range(o.sides.0..=o.sides.1));
                let tangent = rng.random_bool(0.2).then(|| super::random_unit(rng).into());
                let mut c = ContactSpec {
                    position: (d * radius).into(),
                    normal: normal.into(),
                    friction,
                    max_force: rng.random_range(1.0..20.0),
                    tangent,
                    torsional_friction,
                    friction_sides,
                    ..Default::default()
                };
                model.set(&mut c);
                c
            })
            .collect();
        let spec = GraspSpec {
            friction_sides: rng.random_range(o.sides.0..=o.sides.1),
            cone_approximation: by_name(if rng.random_bool(o.circumscribed) {
                "circumscribed"
            } else {
                "inscribed"
            }),
            contacts,
        };
        let k = wrench_count(&spec);
        if (7..=o.max_wrenches).contains(&k) {
            return spec;
        }
    }
}

/// Force closure of a grasp by the LPs of [`lp_closure_cost`] on the generators of
/// [`model_wrenches`]: `Some(true)` with a margin (cost below 1e6), `Some(false)` when some
/// direction cannot be produced at all, `None` in between or when the LP solver could not
/// decide.
pub fn model_force_closure(spec: &GraspSpec) -> Option<bool> {
    match lp_closure_cost(spec, &model_wrenches(spec))? {
        c if c < 1e6 => Some(true),
        c if c.is_infinite() => Some(false),
        _ => None,
    }
}

/// Whether the hand wrench `target` is a nonnegative combination of `wrenches` (the cone of
/// the primitive wrenches, eq. 6–9), by microlp in the oracle's scaled units: `Some(true)`
/// when it is, with multipliers summing to less than 1e6 for the unit target (the bound
/// [`model_force_closure`] uses), `Some(false)` when the LP is infeasible, and `None` when
/// the LP solver fails otherwise or needs larger multipliers: a target within round-off of
/// the cone's boundary, which the LP can call producible with multipliers near 1e17.
pub fn lp_produces(spec: &GraspSpec, wrenches: &[W6], target: &W6) -> Option<bool> {
    use microlp::{ComparisonOp, OptimizationDirection, Problem};
    let s = super::oracle_scale(spec);
    let size = (0..6)
        .map(|r| (target[r] * s[r]).powi(2))
        .sum::<f64>()
        .sqrt();
    let mut lp = Problem::new(OptimizationDirection::Minimize);
    let lam: Vec<_> = wrenches
        .iter()
        .map(|_| lp.add_var(1.0, (0.0, f64::INFINITY)))
        .collect();
    for r in 0..6 {
        lp.add_constraint(
            lam.iter().zip(wrenches).map(|(&v, wk)| (v, wk[r] * s[r])),
            ComparisonOp::Eq,
            target[r] * s[r] / size,
        );
    }
    match lp.solve_with(super::lp_options()) {
        Ok(outcome) => match outcome.into_solution() {
            Ok(solution) if solution.objective() < 1e6 => Some(true),
            _ => None,
        },
        Err(microlp::Error::Infeasible) => Some(false),
        Err(_) => None,
    }
}

/// The grasp file of `spec` with every contact given the model `model` (and the fields that
/// model has: friction 0 for a frictionless contact, `torsional_friction` for a soft one,
/// no own cone sides for a frictionless one).
pub fn with_model(spec: &GraspSpec, model: Model, torsional_friction: f64) -> GraspSpec {
    let mut out = spec.clone();
    for c in &mut out.contacts {
        model.set(c);
        c.torsional_friction = (model == Model::Soft).then_some(torsional_friction);
        if model == Model::Frictionless {
            c.friction = 0.0;
            c.friction_sides = None;
        }
    }
    out
}
