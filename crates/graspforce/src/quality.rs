//! Grasp quality: the Ferrari–Canny measure of the wrench hull.
//!
//! The primitive wrenches span `W_c = conv{w_k}`, the wrenches the hand produces with
//! `sigma = 1` (Section III-B). Its epsilon is the distance from the origin to its nearest
//! facet: the hand can then balance every external wrench of norm up to `epsilon` with
//! `sigma <= 1`, and no more in the direction of that facet. The vertex `u_l` of the polar
//! polytope is the facet `{w : u_l·w = 1}`, at distance `1 / |u_l|`, so
//! `epsilon = 1 / max_l |u_l|`. Forces and moments have different units; the norm here is
//! `|(f, τ)| = sqrt(|f|² + |τ / ρ|²)` with `ρ` the largest distance of a contact from the
//! object origin, stated with the result.

use crate::linalg::Vec6;
use crate::table::ForceTable;

/// The grasp's quality.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quality {
    /// The Ferrari–Canny epsilon in the scaled norm (force units).
    pub epsilon: f64,
    /// `ρ`, the length that divides moments in the norm (the grasp's length unit).
    pub torque_scale: f64,
    /// The external wrench hardest to resist, of unit scaled norm: `[fx, fy, fz, tx, ty, tz]`
    /// in the user's units.
    pub hardest_external_wrench: Vec6,
    /// The vertex whose facet is nearest the origin.
    pub nearest_vertex: u32,
}

impl Quality {
    /// The quality of a table's grasp.
    pub fn of(table: &ForceTable) -> Quality {
        Quality::of_vertices(table.vertices(), table.grasp().torque_scale())
    }

    /// The quality of the hull whose facets are the polar vertices `u_l` (user units),
    /// moments divided by `rho` in the norm.
    pub(crate) fn of_vertices(vertices: &[Vec6], rho: f64) -> Quality {
        // In scaled coordinates w~ = (f, τ/ρ), u·w = (u_f, ρ u_τ)·w~.
        let scaled = |u: &Vec6| -> Vec6 { [u[0], u[1], u[2], rho * u[3], rho * u[4], rho * u[5]] };
        let mut best = (0u32, 0.0f64, [0.0; 6]);
        for (l, u) in vertices.iter().enumerate() {
            let s = scaled(u);
            let n = s.iter().map(|x| x * x).sum::<f64>().sqrt();
            if n > best.1 {
                best = (l as u32, n, s);
            }
        }
        let (l, reach, s) = best;
        // The hand wrench along the facet's normal, w~ = s / |s|, is the hardest to make;
        // the external wrench to resist is its opposite, back in user units.
        let d = s.map(|x| -x / reach);
        Quality {
            epsilon: 1.0 / reach,
            torque_scale: rho,
            hardest_external_wrench: [d[0], d[1], d[2], rho * d[3], rho * d[4], rho * d[5]],
            nearest_vertex: l,
        }
    }
}
