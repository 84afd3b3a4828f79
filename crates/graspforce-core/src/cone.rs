//! The linearized friction cone of one contact (paper eq. 2, 5 and 6).

use crate::linalg::norm3;
#[cfg_attr(feature = "std", allow(unused_imports))] // std's own `f64` methods, when linked
use crate::math::Real;
use core::f64::consts::{PI, TAU};

/// Side edge `s_ij = f_i^U [1, mu_i cos(2 pi j / n), mu_i sin(2 pi j / n)]ᵀ` (paper eq. 5),
/// in the contact's local frame `(n, o, t)`, for `j = 1..=n`.
pub fn edge(friction: f64, max_force: f64, j: usize, sides: usize) -> [f64; 3] {
    let angle = TAU * j as f64 / sides as f64;
    [
        max_force,
        max_force * friction * angle.cos(),
        max_force * friction * angle.sin(),
    ]
}

/// How far a local force `f = [f_n, f_o, f_t]` lies outside the `sides`-sided pyramid
/// spanned by the edges of eq. 5, in the force's own units (0 when inside).
///
/// The pyramid is the intersection of the half-spaces bounded by the planes through
/// consecutive edges `s_j, s_{j+1}`; the violation is the largest distance outside one of
/// them. A frictionless contact (`mu = 0`) has the ray along the normal as its cone, and
/// the violation is the distance to that ray.
///
/// The plane through `s_j` and `s_{j+1}` faces the tangential direction at the angle
/// `phi_j = 2 pi (j + 1/2) / n` between theirs, at the distance `mu cos(pi / n)` (the
/// apothem of the cross-section at `f_n = 1`): its outward unit normal is
/// `[-mu cos(pi/n), cos phi_j, sin phi_j] / sqrt(1 + mu² cos²(pi/n))`. Of the `n`
/// distances, which differ only in `cos(psi - phi_j)` (`psi` the angle of the tangential
/// force), the largest is that of the plane facing the force, so one plane is measured,
/// not `n` (the cost per call does not grow with `sides`).
pub fn violation(friction: f64, sides: usize, f: &[f64; 3]) -> f64 {
    if friction == 0.0 {
        let tangential = (f[1] * f[1] + f[2] * f[2]).sqrt();
        return if f[0] >= 0.0 { tangential } else { norm3(f) };
    }
    let half = PI / sides as f64;
    let apothem = friction * half.cos();
    let psi = f[2].atan2(f[1]);
    let phi = half + ((psi - half) / (2.0 * half)).round() * (2.0 * half);
    let (sin, cos) = phi.sin_cos();
    let dist = (cos * f[1] + sin * f[2] - apothem * f[0]) / (1.0 + apothem * apothem).sqrt();
    // 0 inside, and for a NaN component, as the largest of the distances gave before.
    dist.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_lie_on_the_cone_and_inside_the_pyramid() {
        for sides in [3, 4, 10, 32] {
            for j in 1..=sides {
                let s = edge(0.3, 7.0, j, sides);
                assert!((s[1].hypot(s[2]) - 0.3 * 7.0).abs() < 1e-12);
                assert!(violation(0.3, sides, &s) < 1e-12);
            }
        }
    }

    /// The largest distance outside the `sides` planes through consecutive edges, plane by
    /// plane (the definition).
    fn violation_plane_by_plane(friction: f64, sides: usize, f: &[f64; 3]) -> f64 {
        use crate::linalg::{cross3, dot3};
        let mut worst = 0.0f64;
        for j in 1..=sides {
            let a = edge(friction, 1.0, j, sides);
            let b = edge(friction, 1.0, j % sides + 1, sides);
            let mut normal = cross3(&a, &b);
            if normal[0] < 0.0 {
                normal = [-normal[0], -normal[1], -normal[2]];
            }
            worst = worst.max(-dot3(&normal, f) / norm3(&normal));
        }
        worst
    }

    #[test]
    fn the_plane_facing_the_force_is_the_farthest() {
        // xorshift64*: reproducible without a generator crate.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        };
        for sides in [3, 4, 5, 6, 8, 10, 16, 32, 101] {
            for _ in 0..2000 {
                let mu = 0.01 + 2.0 * uniform();
                let scale = 10f64.powf(8.0 * uniform() - 4.0);
                let f = [
                    scale * (2.0 * uniform() - 0.5),
                    scale * (2.0 * uniform() - 1.0),
                    scale * (2.0 * uniform() - 1.0),
                ];
                let (got, want) = (
                    violation(mu, sides, &f),
                    violation_plane_by_plane(mu, sides, &f),
                );
                assert!(
                    (got - want).abs() <= 1e-12 * scale,
                    "{sides} sides, mu {mu}, {f:?}: {got} vs {want}"
                );
            }
            // On the edges and along the planes' normals, exactly as far as the definition.
            for j in 1..=sides {
                let s = edge(0.7, 3.0, j, sides);
                assert!(violation(0.7, sides, &s) < 1e-12);
                let out = [s[0], 1.5 * s[1], 1.5 * s[2]];
                let want = violation_plane_by_plane(0.7, sides, &out);
                assert!((violation(0.7, sides, &out) - want).abs() < 1e-12, "{want}");
            }
        }
        assert_eq!(violation(0.5, 4, &[f64::NAN, 1.0, 0.0]), 0.0);
    }

    #[test]
    fn force_outside_the_pyramid_has_its_distance() {
        // A purely tangential force of 1 N is outside every cone with friction.
        let v = violation(0.5, 4, &[0.0, 1.0, 0.0]);
        assert!(v > 0.1, "{v}");
        // A force along the normal is inside.
        assert_eq!(violation(0.5, 4, &[2.0, 0.0, 0.0]), 0.0);
        // Frictionless: distance to the normal ray.
        assert_eq!(violation(0.0, 4, &[1.0, 0.0, 0.5]), 0.5);
    }
}
