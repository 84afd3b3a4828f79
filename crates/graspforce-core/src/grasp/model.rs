//! Contact models and the generators that linearize them: the point contact with friction
//! (paper eq. 2 and 5), the frictionless contact, and the soft contact (the paper's
//! conclusion: a point contact that also resists torsion about its normal).
//!
//! Every generator `g = (s, tau)` of a contact is a local force `s = [f_n, f_o, f_t]` with
//! `f_n = f^U` (so one unit of its coefficient `λ` is one unit of sigma, eq. 3) and a
//! torsion `tau` about the normal; its primitive wrench is `[R s; r × (R s) + tau n]`
//! (eq. 9 with the torsion added), `R = [n o t]`.

#[cfg_attr(feature = "std", allow(unused_imports))] // std's own `f64` methods, when linked
use crate::math::Real;
use alloc::vec::Vec;
use core::f64::consts::{FRAC_PI_2, PI, TAU};
use serde::{Deserialize, Serialize};

/// What a contact can transmit.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactModel {
    /// A point contact with Coulomb friction: `|(f_o, f_t)| <= mu f_n` (eq. 2), linearized by
    /// the `n` edges of eq. 5.
    #[default]
    Point,
    /// A push along the normal only: one generator, `f^U n`.
    Frictionless,
    /// A soft finger: friction and a torsion `tau_n` about the normal under the elliptic
    /// limit surface `(f_o^2 + f_t^2)/mu^2 + (tau_n/mu_tau)^2 <= f_n^2` (Howe and
    /// Cutkosky), linearized by generators on that surface (see [`soft_generators`]).
    Soft,
}

impl ContactModel {
    /// The name a grasp file uses.
    pub fn name(self) -> &'static str {
        match self {
            ContactModel::Point => "point",
            ContactModel::Frictionless => "frictionless",
            ContactModel::Soft => "soft",
        }
    }

    /// Every model, in the order `info` lists them.
    pub const ALL: [ContactModel; 3] = [
        ContactModel::Point,
        ContactModel::Frictionless,
        ContactModel::Soft,
    ];
}

/// How the generators sit against the exact cone or limit surface.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ConeApproximation {
    /// Generators on the exact cone (eq. 5): the linearized set lies inside it, so every
    /// answer is feasible for the exact model and sigma is an upper bound on the exact one.
    #[default]
    Inscribed,
    /// Generators scaled out until the linearized set contains the exact cone (its faces
    /// touch it): sigma is a lower bound on the exact one, and forces can leave the exact
    /// cone by the scaling.
    Circumscribed,
}

impl ConeApproximation {
    /// The name a grasp file uses.
    pub fn name(self) -> &'static str {
        match self {
            ConeApproximation::Inscribed => "inscribed",
            ConeApproximation::Circumscribed => "circumscribed",
        }
    }
}

/// The torsion levels of a soft contact with `n` azimuths on each side of the equator:
/// `L = max(1, n / 4)`, at latitudes `φ_l = l π / (2 (L + 1))`, `l = 1..=L`.
pub fn torsion_levels(sides: usize) -> usize {
    (sides / 4).max(1)
}

/// The latitudes `φ` of a soft contact's generator rings, from the negative pole to the
/// positive one: `-π/2, φ_{-L}, …, 0, …, φ_L, π/2`.
fn latitudes(sides: usize) -> impl Iterator<Item = f64> {
    let l = torsion_levels(sides) as i64;
    let step = FRAC_PI_2 / (l + 1) as f64;
    (-(l + 1)..=(l + 1)).map(move |i| i as f64 * step)
}

/// How many generators a contact has: `n` for a point contact (eq. 5), 1 for a frictionless
/// one, `(2L + 1) n + 2` for a soft one with friction (`L` = [`torsion_levels`]) and 2 for a
/// soft one without (pure torsion).
pub fn generator_count(model: ContactModel, friction: f64, torsion: f64, sides: usize) -> usize {
    match model {
        ContactModel::Point => sides,
        ContactModel::Frictionless => 1,
        ContactModel::Soft if torsion == 0.0 => sides,
        ContactModel::Soft if friction == 0.0 => 2,
        // Saturating: a count past usize is refused as too many wrenches, never wrapped.
        ContactModel::Soft => (2 * torsion_levels(sides))
            .saturating_add(1)
            .saturating_mul(sides)
            .saturating_add(2),
    }
}

/// The radial factor that makes the generators circumscribe rather than inscribe: the
/// reciprocal of the distance from the origin to the nearest face of the hull of the unit
/// generators. A point cone's `n` edges are a regular polygon with inradius `cos(π/n)`; a
/// soft contact's rings are, in the normalized coordinates `(f_o/mu, f_t/mu, tau/mu_tau)`,
/// the points `(cos φ cos θ, cos φ sin θ, sin φ)`, whose hull's faces are the trapezoids
/// between consecutive rings (and triangles at the poles): in the half-plane of the
/// azimuth halfway between two generators, the polygon with vertices
/// `(cos φ cos(π/n), sin φ)`, whose nearest edge sets the inradius.
pub fn circumscribed_factor(model: ContactModel, friction: f64, torsion: f64, sides: usize) -> f64 {
    let c = (PI / sides as f64).cos();
    match model {
        ContactModel::Frictionless => 1.0,
        ContactModel::Point => 1.0 / c,
        ContactModel::Soft if torsion == 0.0 => 1.0 / c,
        // Pure torsion: the two poles span the exact segment.
        ContactModel::Soft if friction == 0.0 => 1.0,
        ContactModel::Soft => {
            let points: Vec<[f64; 2]> = latitudes(sides).map(|p| [c * p.cos(), p.sin()]).collect();
            let inradius = points
                .windows(2)
                .map(|e| {
                    let (a, b) = (e[0], e[1]);
                    let cross = (a[0] * b[1] - a[1] * b[0]).abs();
                    cross / (b[0] - a[0]).hypot(b[1] - a[1])
                })
                .fold(f64::INFINITY, f64::min);
            1.0 / inradius
        }
    }
}

/// One generator `s_ij` in its contact's frame: the local force `[f_n, f_o, f_t]` and the torsion about the normal.
pub type LocalGenerator = ([f64; 3], f64);

/// Calls `emit` with every generator of one contact, in a fixed order: for a point contact
/// the edges of eq. 5 (`j = 1..=n`); for a frictionless one `[f^U, 0, 0]`; for a soft one
/// (see [`soft_generators`]). `scale` multiplies the tangential and torsional parts (1 for
/// inscribed, [`circumscribed_factor`] for circumscribed).
pub fn generators(
    model: ContactModel,
    friction: f64,
    torsion: f64,
    max_force: f64,
    sides: usize,
    scale: f64,
    emit: &mut dyn FnMut(LocalGenerator),
) {
    let mu = friction * scale;
    match model {
        ContactModel::Frictionless => emit(([max_force, 0.0, 0.0], 0.0)),
        ContactModel::Point => point_edges(mu, max_force, sides, emit),
        ContactModel::Soft if torsion == 0.0 => point_edges(mu, max_force, sides, emit),
        ContactModel::Soft => soft_generators(mu, torsion * scale, max_force, sides, emit),
    }
}

fn point_edges(mu: f64, max_force: f64, sides: usize, emit: &mut dyn FnMut(LocalGenerator)) {
    for j in 1..=sides {
        emit((crate::cone::edge(mu, max_force, j, sides), 0.0));
    }
}

/// The generators of a soft contact, all on its limit surface at `f_n = f^U`: the two
/// pure torsions `tau = ±mu_tau f^U` (the poles), and, at each latitude
/// `φ = ±l π/(2(L+1))`, `l = 0..=L`, the `n` azimuths `θ_j = 2πj/n` of eq. 5:
/// `f^U [1, mu cos φ cos θ_j, mu cos φ sin θ_j]`, `tau = f^U mu_tau sin φ`. Combined
/// tangential and torsional loads are thus met by a ring at their own level, not only by a
/// chord between the equator and a pole. Without friction only the poles remain.
pub fn soft_generators(
    mu: f64,
    mu_tau: f64,
    max_force: f64,
    sides: usize,
    emit: &mut dyn FnMut(LocalGenerator),
) {
    let f = max_force;
    if mu == 0.0 {
        emit(([f, 0.0, 0.0], -f * mu_tau));
        emit(([f, 0.0, 0.0], f * mu_tau));
        return;
    }
    for phi in latitudes(sides) {
        if phi.abs() >= FRAC_PI_2 * (1.0 - 1e-12) {
            emit(([f, 0.0, 0.0], f * mu_tau * phi.signum()));
            continue;
        }
        let (s, c) = phi.sin_cos();
        for j in 1..=sides {
            let theta = TAU * j as f64 / sides as f64;
            emit((
                [f, f * mu * c * theta.cos(), f * mu * c * theta.sin()],
                f * mu_tau * s,
            ));
        }
    }
}

/// How far a soft contact's local force and torsion lie outside its exact limit surface,
/// in force units (0 inside): `(|(f_o, f_t, tau mu/mu_tau)| − mu f_n)⁺ / sqrt(1 + mu^2)`,
/// the cone-distance form of `(f_o^2 + f_t^2)/mu^2 + (tau/mu_tau)^2 <= f_n^2`; a negative
/// `f_n` counts in full.
pub fn limit_surface_violation(mu: f64, mu_tau: f64, f: &[f64; 3], tau: f64) -> f64 {
    if mu_tau == 0.0 {
        // The point contact's cone, and any torsion in full.
        let t = (f[1] * f[1] + f[2] * f[2]).sqrt();
        let v = ((t - mu * f[0]) / (1.0 + mu * mu).sqrt()).max(0.0);
        return v.max((-f[0]).max(0.0)).max(tau.abs());
    }
    if mu == 0.0 {
        let t = (f[1] * f[1] + f[2] * f[2]).sqrt();
        let v = ((tau.abs() - mu_tau * f[0]) / (1.0 + mu_tau * mu_tau).sqrt()).max(0.0);
        return v.max((-f[0]).max(0.0)).max(t);
    }
    let k = mu / mu_tau;
    let r = (f[1] * f[1] + f[2] * f[2] + (tau * k) * (tau * k)).sqrt();
    let v = ((r - mu * f[0]) / (1.0 + mu * mu).sqrt()).max(0.0);
    v.max((-f[0]).max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::dot3;
    use alloc::vec::Vec;

    /// A generator in the coordinates `(f_o/mu, f_t/mu, tau/mu_tau)` per unit `f_n`.
    fn normalized(g: &LocalGenerator, mu: f64, mu_tau: f64, f: f64) -> [f64; 3] {
        let (s, tau) = g;
        [s[1] / (mu * f), s[2] / (mu * f), tau / (mu_tau * f)]
    }

    fn all(model: ContactModel, mu: f64, mu_tau: f64, n: usize, scale: f64) -> Vec<LocalGenerator> {
        let mut out = Vec::new();
        generators(model, mu, mu_tau, 2.0, n, scale, &mut |g| out.push(g));
        out
    }

    #[test]
    fn counts_match_the_generators() {
        for n in [3, 4, 6, 8, 12, 16, 32] {
            for (model, mu, mt) in [
                (ContactModel::Point, 0.5, 0.0),
                (ContactModel::Frictionless, 0.0, 0.0),
                (ContactModel::Soft, 0.5, 0.01),
                (ContactModel::Soft, 0.0, 0.01),
                (ContactModel::Soft, 0.5, 0.0),
            ] {
                assert_eq!(
                    all(model, mu, mt, n, 1.0).len(),
                    generator_count(model, mu, mt, n)
                );
            }
        }
    }

    #[test]
    fn soft_generators_lie_on_the_limit_surface() {
        for n in [3, 4, 8, 16] {
            for g in all(ContactModel::Soft, 0.4, 0.02, n, 1.0) {
                assert_eq!(g.0[0], 2.0);
                let u = normalized(&g, 0.4, 0.02, 2.0);
                let r = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
                assert!((r - 1.0).abs() < 1e-12, "{g:?}");
                assert!(limit_surface_violation(0.4, 0.02, &g.0, g.1) < 1e-12);
            }
        }
    }

    #[test]
    fn circumscribed_hull_contains_the_unit_sphere() {
        // Sample directions; each must be within the hull of the scaled generators, checked
        // by the face planes of the structure the factor assumes, which must all lie at
        // distance >= 1 from the origin (and one exactly at 1).
        for n in [3, 4, 6, 8, 12, 16, 32] {
            let k = circumscribed_factor(ContactModel::Soft, 0.5, 0.01, n);
            assert!(k > 1.0);
            let pts: Vec<[f64; 3]> = all(ContactModel::Soft, 0.5, 0.01, n, k)
                .iter()
                .map(|g| normalized(g, 0.5, 0.01, 2.0))
                .collect();
            // Brute force over triples: a plane through three generators with every
            // generator on one side is a face; its distance must be >= 1 - 1e-12.
            let mut nearest = f64::INFINITY;
            for a in 0..pts.len() {
                for b in a + 1..pts.len() {
                    for c in b + 1..pts.len() {
                        let (p, q, r) = (pts[a], pts[b], pts[c]);
                        let u = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
                        let v = [r[0] - p[0], r[1] - p[1], r[2] - p[2]];
                        let mut nrm = crate::linalg::cross3(&u, &v);
                        let len = crate::linalg::norm3(&nrm);
                        if len < 1e-9 {
                            continue;
                        }
                        nrm = nrm.map(|x| x / len);
                        let mut d = dot3(&nrm, &p);
                        if d < 0.0 {
                            nrm = nrm.map(|x| -x);
                            d = -d;
                        }
                        if pts.iter().all(|x| dot3(&nrm, x) <= d + 1e-9) {
                            nearest = nearest.min(d);
                        }
                    }
                }
            }
            assert!(
                (nearest - 1.0).abs() < 1e-9,
                "n = {n}: nearest face {nearest}"
            );
            if n > 8 {
                break; // the cubic search is slow beyond this
            }
        }
        let c = circumscribed_factor(ContactModel::Point, 0.5, 0.0, 4);
        assert!((c - 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn violation_measures_distance_outside() {
        assert_eq!(
            limit_surface_violation(0.5, 0.01, &[1.0, 0.3, 0.0], 0.005),
            0.0
        );
        assert!(limit_surface_violation(0.5, 0.01, &[1.0, 0.0, 0.0], 0.02) > 0.1);
        assert!(limit_surface_violation(0.5, 0.01, &[-1.0, 0.0, 0.0], 0.0) >= 1.0);
    }
}
