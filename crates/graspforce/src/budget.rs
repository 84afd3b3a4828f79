//! How large an offline table will be, before it is built.
//!
//! The number of vertices `L` of the polar polytope grows about as `n^2.4` with the cone
//! sides `n` for a fixed set of contacts (measured on the paper's grasps and on ten-contact
//! grasps from 4 to 64 sides), so about as `K^2.4` with the number of primitive wrenches
//! `K` (which contact models make a sum of per-contact counts). A pilot build of the same
//! contacts with few sides, which
//! takes milliseconds, therefore predicts `L` to within a factor of about two, and the
//! memory per vertex is known from the table's layout. A build whose estimate exceeds the
//! memory budget is refused before it starts; a build that outgrows the budget anyway stops
//! at a hard vertex limit derived from it, so memory is never exhausted.

pub use crate::error::human_bytes;
use crate::error::{Error, Result};
use crate::grasp::Grasp;
use crate::polytope::{self, Limits, Tolerances};

/// The most primitive wrenches `K` the offline phase takes (ten contacts with 64
/// sides are 640).
pub const MAX_WRENCHES: usize = 4096;

/// Cone sides of the pilot build.
pub const PILOT_SIDES: usize = 6;
/// Exponent of `L ∝ n^GROWTH`.
pub const GROWTH: f64 = 2.4;
/// Bases per vertex, a generous average: 1.14 to 1.37 measured on the paper's grasps and
/// ten contacts with 32 to 100 sides (simplicial vertices have one; a vertex whose facet
/// holds a whole cone's `n`-gon has about `n − 2`).
const BASES_PER_VERTEX: f64 = 1.4;

/// A predicted table size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SizeEstimate {
    /// Predicted number of vertices.
    pub vertices: usize,
    /// Predicted peak memory of the build, in bytes.
    pub bytes: usize,
    /// Vertices of the pilot build, and its cone sides (0 when no pilot was needed, or
    /// when the pilot did not build: then there is no estimate, and only the vertex limit
    /// of the build guards it).
    pub pilot: (usize, usize),
}

/// Peak bytes of a build per vertex, for `m` contacts: the larger of the finished table
/// and the moment the offline phase turns its working form into it.
///
/// The table holds per vertex `u_l` and its blocked copy (2 × 48), the force maps
/// `D_{i,l}` with their torsion row (`4 × 6` doubles, 192 per contact), incidence and adjacency rows (about 32
/// each), the vertex's basis range (8), and about 1.4 bases of 384. When
/// the polytope is assembled, the working bases (352 each, with their links) and the hash
/// maps of facets, ridges and faces (about 270 per vertex with the vertices and
/// incidence) are still alive beside the new bases. Measured peaks (`/usr/bin/time -v`)
/// of builds from 88,000 to 507,000 vertices are 0.94 to 1.01 times this estimate.
pub fn bytes_per_vertex(contacts: usize) -> usize {
    let table = 2.0 * 48.0 + 192.0 * contacts as f64 + 2.0 * 32.0 + 8.0 + BASES_PER_VERTEX * 384.0;
    let assembly = 270.0 + BASES_PER_VERTEX * (352.0 + 384.0);
    table.max(assembly).ceil() as usize
}

/// The vertices a build may reach within `max_bytes`.
pub fn vertex_budget(contacts: usize, max_bytes: usize) -> usize {
    max_bytes / bytes_per_vertex(contacts)
}

/// The size of a build of `grasp`, from a pilot build with [`PILOT_SIDES`] sides (when the
/// grasp has more) counted by `pilot`: `Ok(vertices)`, or `Err(limit)` when the pilot
/// stopped at a vertex limit (the estimate is then from that limit, a lower bound), or
/// `Err(0)` when the pilot did not build at all (no estimate).
pub fn estimate(
    grasp: &Grasp,
    pilot: impl FnOnce(&Grasp) -> std::result::Result<usize, usize>,
) -> SizeEstimate {
    let m = grasp.len();
    let k = grasp.wrench_count();
    let pilot_grasp = grasp.with_sides(PILOT_SIDES);
    let k0 = pilot_grasp.wrench_count();
    if k <= k0 {
        // No pilot: a crude bound from the data, K² vertices.
        let vertices = k * k;
        return SizeEstimate {
            vertices,
            bytes: vertices.saturating_mul(bytes_per_vertex(m)),
            pilot: (0, 0),
        };
    }
    let l0 = match pilot(&pilot_grasp) {
        Ok(l0) => l0,
        Err(0) => {
            return SizeEstimate {
                vertices: 0,
                bytes: 0,
                pilot: (0, 0),
            };
        }
        Err(limit) => limit,
    };
    let vertices = (l0 as f64 * (k as f64 / k0 as f64).powf(GROWTH)) as usize;
    SizeEstimate {
        vertices,
        bytes: vertices.saturating_mul(bytes_per_vertex(m)),
        pilot: (l0, PILOT_SIDES),
    }
}

/// The most cone sides (the same at every contact) whose estimated build of `grasp` fits
/// in `max_bytes`, from a pilot.
pub fn sides_within(estimate: &SizeEstimate, grasp: &Grasp, max_bytes: usize) -> Option<usize> {
    let (l0, n0) = estimate.pilot;
    if l0 == 0 {
        return None;
    }
    let budget = vertex_budget(grasp.len(), max_bytes) as f64;
    let k0 = grasp.with_sides(n0).wrench_count() as f64;
    let k = k0 * (budget / l0 as f64).powf(1.0 / GROWTH);
    (3..=MAX_WRENCHES)
        .take_while(|&n| grasp.with_sides(n).wrench_count() as f64 <= k)
        .last()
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
    if limits.max_vertices == 0 {
        // Not one vertex fits: nothing to estimate.
        return Err(Error::PilotOverBudget {
            pilot_vertices: 0,
            pilot_sides: PILOT_SIDES,
            budget: max_bytes,
            contacts: grasp.len(),
        });
    }
    let wrenches = grasp.wrench_count();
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
    let mut stopped = false;
    let e = estimate(grasp, |pilot| {
        let w = pilot.primitive_wrenches();
        let weight = crate::build::whitening_weights(pilot, &w);
        match polytope::build(&w.wrench, &weight, tolerances, &limits) {
            Ok(p) => Ok(p.len()),
            Err(polytope::BuildError::TooManyVertices(limit)) => {
                stopped = true;
                Err(limit)
            }
            Err(_) => Err(0),
        }
    });
    if stopped {
        return Err(Error::PilotOverBudget {
            pilot_vertices: e.pilot.0,
            pilot_sides: e.pilot.1,
            budget: max_bytes,
            contacts: grasp.len(),
        });
    }
    if e.pilot.0 == 0 || e.bytes <= max_bytes {
        return Ok(limits);
    }
    Err(Error::OverBudget {
        vertices: e.vertices,
        bytes: e.bytes,
        pilot_vertices: e.pilot.0,
        pilot_sides: e.pilot.1,
        budget: max_bytes,
        max_sides: sides_within(&e, grasp, max_bytes).filter(|&n| n < grasp.friction_sides),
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
            Ok(1000)
        });
        assert_eq!(e.pilot, (1000, PILOT_SIDES));
        assert_eq!(e.vertices, (1000.0 * 8f64.powf(GROWTH)) as usize);
        let n = sides_within(&e, &g, e.bytes).unwrap();
        assert!((47..=48).contains(&n), "{n}");
        assert_eq!(human_bytes(3 << 29), "1.5 GiB");
        // A pilot that did not build gives no estimate (not a made-up count).
        let none = estimate(&g, |_| Err(0));
        assert_eq!((none.vertices, none.pilot), (0, (0, 0)));
        // One that stopped at a vertex limit is reported with that limit.
        let stopped = estimate(&g, |_| Err(5000));
        assert_eq!(stopped.pilot, (5000, PILOT_SIDES));
    }

    #[test]
    fn the_bound_per_vertex_follows_the_table_layout() {
        // Measured peaks of 1262 and 1216 bytes per vertex (four contacts, 64 and 100
        // sides) and 2134 (ten contacts, 32 sides, with the process's own few MB) before
        // the force maps gained their torsion row (48 bytes per contact more).
        assert!((1262 + 4 * 48..1400 + 4 * 48).contains(&bytes_per_vertex(4)));
        assert!((2050 + 480..2300 + 480).contains(&bytes_per_vertex(10)));
    }
}
