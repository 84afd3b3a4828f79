//! How large an offline table will be, before it is built.
//!
//! The number of vertices `L` of the polar polytope grows about as `n^2.4` with the cone
//! sides `n` for a fixed set of contacts (measured on the paper's grasps and on ten-contact
//! grasps from 4 to 64 sides). A pilot build of the same contacts with few sides, which
//! takes milliseconds, therefore predicts `L` to within a factor of about two, and the
//! memory per vertex is known from the table's layout. A build whose estimate exceeds the
//! memory budget is refused before it starts; a build that outgrows the budget anyway stops
//! at a hard vertex limit derived from it, so memory is never exhausted.

pub use crate::error::human_bytes;
use crate::error::{Error, Result};
use crate::grasp::Grasp;
use crate::polytope::{self, Limits, Tolerances};

/// The most primitive wrenches `K = m n` the offline phase takes (ten contacts with 64
/// sides are 640).
pub const MAX_WRENCHES: usize = 4096;

/// Cone sides of the pilot build.
pub const PILOT_SIDES: usize = 6;
/// Exponent of `L ∝ n^GROWTH`.
pub const GROWTH: f64 = 2.4;
/// Bases per vertex, a generous average (simplicial vertices have one; a vertex whose
/// facet holds a whole cone's `n`-gon has about `n − 2`).
const BASES_PER_VERTEX: f64 = 1.8;

/// A predicted table size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SizeEstimate {
    /// Predicted number of vertices.
    pub vertices: usize,
    /// Predicted peak memory of the build, in bytes.
    pub bytes: usize,
    /// Vertices of the pilot build, and its cone sides (0 when no pilot was needed).
    pub pilot: (usize, usize),
}

/// Peak bytes of a build per vertex, for `m` contacts: the vertex and its blocked copy,
/// the force maps `D_{i,l}` (`3 × 6` per contact), incidence and adjacency rows, hash-map
/// entries, and the bases in both their build and walk layouts.
pub fn bytes_per_vertex(contacts: usize) -> usize {
    let vertex = 48 + 48 + 144 * contacts + 2 * (4 * 8) + 3 * 48;
    let bases = (BASES_PER_VERTEX * (344.0 + 384.0 + 1.0)) as usize;
    vertex + bases
}

/// The vertices a build may reach within `max_bytes`.
pub fn vertex_budget(contacts: usize, max_bytes: usize) -> usize {
    max_bytes / bytes_per_vertex(contacts)
}

/// The size of a build of `grasp`, from a pilot build with [`PILOT_SIDES`] sides (when the
/// grasp has more) counted by `pilot`.
pub fn estimate(grasp: &Grasp, pilot: impl FnOnce(&Grasp) -> Option<usize>) -> SizeEstimate {
    let n = grasp.friction_sides;
    let m = grasp.len();
    let k = m * n;
    if n <= PILOT_SIDES {
        // No pilot: a crude bound from the data, K² vertices.
        let vertices = k * k;
        return SizeEstimate {
            vertices,
            bytes: vertices * bytes_per_vertex(m),
            pilot: (0, 0),
        };
    }
    let pilot_grasp = grasp.with_sides(PILOT_SIDES);
    let l0 = pilot(&pilot_grasp).unwrap_or(k * k);
    let vertices = (l0 as f64 * (n as f64 / PILOT_SIDES as f64).powf(GROWTH)) as usize;
    SizeEstimate {
        vertices,
        bytes: vertices * bytes_per_vertex(m),
        pilot: (l0, PILOT_SIDES),
    }
}

/// The most cone sides whose estimated build fits in `max_bytes`, from a pilot.
pub fn sides_within(estimate: &SizeEstimate, contacts: usize, max_bytes: usize) -> Option<usize> {
    let (l0, n0) = estimate.pilot;
    if l0 == 0 {
        return None;
    }
    let budget = vertex_budget(contacts, max_bytes) as f64;
    let n = n0 as f64 * (budget / l0 as f64).powf(1.0 / GROWTH);
    let n = n.floor() as usize;
    (n >= 3).then_some(n)
}

/// The vertex limit of a build of `grasp` within `max_bytes`, after refusing one whose
/// estimated size exceeds the budget before it starts. Small grasps skip the estimate
/// (the vertex limit still guards them).
pub(crate) fn limits(
    grasp: &Grasp,
    tolerances: &Tolerances,
    limits: &Limits,
    max_bytes: usize,
) -> Result<Limits> {
    let limits = Limits {
        max_vertices: limits
            .max_vertices
            .min(vertex_budget(grasp.len(), max_bytes)),
    };
    let wrenches = grasp.len().saturating_mul(grasp.friction_sides);
    if wrenches > MAX_WRENCHES {
        return Err(Error::TooManyWrenches {
            contacts: grasp.len(),
            friction_sides: grasp.friction_sides,
            wrenches,
            max: MAX_WRENCHES,
        });
    }
    let k = wrenches as f64;
    let plausible = k.powf(2.5) / 4.0 * bytes_per_vertex(grasp.len()) as f64;
    if plausible <= max_bytes as f64 / 8.0 {
        return Ok(limits);
    }
    let e = estimate(grasp, |pilot| {
        let w = pilot.primitive_wrenches();
        let weight = crate::build::whitening_weights(pilot, &w);
        polytope::build(&w.wrench, &weight, tolerances, &limits)
            .ok()
            .map(|p| p.len())
    });
    if e.pilot.0 == 0 || e.bytes <= max_bytes {
        return Ok(limits);
    }
    Err(Error::OverBudget {
        vertices: e.vertices,
        bytes: e.bytes,
        pilot_vertices: e.pilot.0,
        pilot_sides: e.pilot.1,
        budget: max_bytes,
        max_sides: sides_within(&e, grasp.len(), max_bytes).filter(|&n| n < grasp.friction_sides),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extrapolation_follows_the_growth_law_and_inverts() {
        let g = Grasp::from_toml_str(
            "friction_sides = 48\n[[contacts]]\nposition = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nfriction = 0.5\nmax_force = 1.0\n",
            "t",
        )
        .unwrap();
        let e = estimate(&g, |p| {
            assert_eq!(p.friction_sides, PILOT_SIDES);
            Some(1000)
        });
        assert_eq!(e.pilot, (1000, PILOT_SIDES));
        assert_eq!(e.vertices, (1000.0 * 8f64.powf(GROWTH)) as usize);
        let n = sides_within(&e, 1, e.bytes).unwrap();
        assert!((47..=48).contains(&n), "{n}");
        assert_eq!(human_bytes(3 << 29), "1.5 GiB");
    }
}
