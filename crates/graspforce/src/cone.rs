//! The linearized friction cone of one contact (paper eq. 2, 5 and 6).

use crate::linalg::{cross3, dot3, norm3};
use std::f64::consts::TAU;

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
pub fn violation(friction: f64, sides: usize, f: &[f64; 3]) -> f64 {
    if friction == 0.0 {
        let tangential = (f[1] * f[1] + f[2] * f[2]).sqrt();
        return if f[0] >= 0.0 { tangential } else { norm3(f) };
    }
    let mut worst = 0.0f64;
    for j in 1..=sides {
        let a = edge(friction, 1.0, j, sides);
        let b = edge(friction, 1.0, j % sides + 1, sides);
        let mut normal = cross3(&a, &b);
        if normal[0] < 0.0 {
            normal = [-normal[0], -normal[1], -normal[2]];
        }
        let dist = -dot3(&normal, f) / norm3(&normal);
        worst = worst.max(dist);
    }
    worst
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
