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
//!
//! The budget holds for each build on its own, so that a grasp gets the same answer
//! whatever else runs beside it. Its default ([`default_max_bytes`]) is 4 GiB, or less
//! when the address-space limit (`RLIMIT_AS`, `ulimit -v`) would not hold that much for
//! each build running at once.

pub use crate::error::human_bytes;
use crate::error::{Error, Result};
use crate::grasp::Grasp;
use crate::polytope::{self, Limits, Tolerances};

/// The most primitive wrenches `K` the offline phase takes (ten contacts with 64
/// sides are 640): the core's, which validating a grasp checks against.
pub use crate::grasp::MAX_WRENCHES;

/// The default memory budget of a build when the address space is not limited: 4 GiB.
pub const DEFAULT_MAX_BYTES: usize = 4 << 30;

/// Address space a worker thread takes beyond what its build allocates: its stack
/// (2 MiB) and the allocator's arena that glibc reserves for it (64 MiB), with room.
const PER_JOB_RESERVE: usize = 72 << 20;

/// The default memory budget of each of `jobs` builds that run at once:
/// [`DEFAULT_MAX_BYTES`], or less when the address-space limit (`RLIMIT_AS`, as `ulimit
/// -v` sets it) would not hold that much: half of the address space the process may still
/// map, less what each worker thread reserves, shared among the jobs. The other half is
/// room that growing arrays and hash maps reserve before they fill it, which counts
/// against the limit (the budget counts the memory they use).
pub fn default_max_bytes(jobs: usize) -> usize {
    match address_space_left() {
        None => DEFAULT_MAX_BYTES,
        Some(left) => {
            let jobs = jobs.max(1);
            let share = left.saturating_sub(jobs.saturating_mul(PER_JOB_RESERVE)) / 2 / jobs;
            share.clamp(1 << 20, DEFAULT_MAX_BYTES)
        }
    }
}

/// The address space this process may still map: its `RLIMIT_AS` less what it maps now,
/// or `None` when the limit is infinite (or unknown).
pub fn address_space_left() -> Option<usize> {
    #[cfg(unix)]
    {
        let mut r = libc::rlimit {
            rlim_cur: 0,
            rlim_max: 0,
        };
        // SAFETY: getrlimit writes the limit into the struct it is given, which lives
        // until the call returns.
        let ok = unsafe { libc::getrlimit(libc::RLIMIT_AS, &mut r) } == 0;
        if !ok || r.rlim_cur == libc::RLIM_INFINITY {
            return None;
        }
        let limit = usize::try_from(r.rlim_cur).unwrap_or(usize::MAX);
        Some(limit.saturating_sub(mapped_bytes().unwrap_or(0)))
    }
    #[cfg(not(unix))]
    {
        None
    }
}

/// The address space this process maps now (Linux: the first field of
/// `/proc/self/statm`, in pages).
#[cfg(unix)]
fn mapped_bytes() -> Option<usize> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: usize = statm.split_whitespace().next()?.parse().ok()?;
    // SAFETY: sysconf reads a constant of the system.
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    Some(pages.saturating_mul(usize::try_from(page).ok().filter(|&p| p > 0)?))
}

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

/// Peak bytes per vertex of the quality-only path ([`crate::Facets`]), whatever the number
/// of contacts: the vertex in whitened and in user units (2 × 48), its incidence row
/// (about 36), its entry in the facet map (about 50 at the map's load) and its range of
/// bases (8), the ridges waiting in the ridge map (about 60), and about 1.4 working
/// bases with their links (352 each). Measured peaks (`/usr/bin/time -v`, less the
/// program's own 8 MB) of simplicial grasps of 100 and 200 contacts (112,706 and 385,794
/// vertices, one basis each) are 556 and 573 bytes a vertex, 0.94 of this count with one
/// basis. See [`Product::Vertices`].
fn vertices_bytes_per_vertex() -> usize {
    (2.0 * 48.0 + 36.0 + 50.0 + 8.0 + 60.0 + BASES_PER_VERTEX * 352.0).ceil() as usize
}

/// What a build makes, which sets its memory per vertex.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Product {
    /// A whole table ([`ForceTable::build`](crate::BuildTable::build)):
    /// [`bytes_per_vertex`] of its contacts.
    Table,
    /// The vertices alone, for quality ([`Facets::build`](crate::Facets::build)): no force
    /// maps, adjacency or bases in the walk's layout, so the same bytes per vertex for any
    /// number of contacts.
    Vertices,
}

impl Product {
    /// Peak bytes of the build per vertex, for `contacts` contacts.
    pub fn bytes_per_vertex(self, contacts: usize) -> usize {
        match self {
            Product::Table => bytes_per_vertex(contacts),
            Product::Vertices => vertices_bytes_per_vertex(),
        }
    }
}

/// The vertices a table build may reach within `max_bytes`.
pub fn vertex_budget(contacts: usize, max_bytes: usize) -> usize {
    max_bytes / bytes_per_vertex(contacts)
}

/// The size of a table build of `grasp`, from a pilot build with [`PILOT_SIDES`] sides
/// (when the grasp has more) counted by `pilot`: `Ok(vertices)`, or `Err(limit)` when the
/// pilot stopped at a vertex limit (the estimate is then from that limit, a lower bound),
/// or `Err(0)` when the pilot did not build at all (no estimate).
pub fn estimate(
    grasp: &Grasp,
    pilot: impl FnOnce(&Grasp) -> std::result::Result<usize, usize>,
) -> SizeEstimate {
    estimate_for(Product::Table, grasp, pilot)
}

/// [`estimate`] for a build of `product`.
pub fn estimate_for(
    product: Product,
    grasp: &Grasp,
    pilot: impl FnOnce(&Grasp) -> std::result::Result<usize, usize>,
) -> SizeEstimate {
    let per_vertex = product.bytes_per_vertex(grasp.len());
    let k = grasp.wrench_count();
    let pilot_grasp = grasp.with_sides(PILOT_SIDES);
    let k0 = pilot_grasp.wrench_count();
    if k <= k0 {
        // No pilot: a crude bound from the data, K² vertices.
        let vertices = k * k;
        return SizeEstimate {
            vertices,
            bytes: vertices.saturating_mul(per_vertex),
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
        bytes: vertices.saturating_mul(per_vertex),
        pilot: (l0, PILOT_SIDES),
    }
}

/// The most cone sides (the same at every contact) whose estimated table build of `grasp`
/// fits in `max_bytes`, from a pilot.
pub fn sides_within(estimate: &SizeEstimate, grasp: &Grasp, max_bytes: usize) -> Option<usize> {
    sides_within_for(Product::Table, estimate, grasp, max_bytes)
}

/// [`sides_within`] for a build of `product`.
pub fn sides_within_for(
    product: Product,
    estimate: &SizeEstimate,
    grasp: &Grasp,
    max_bytes: usize,
) -> Option<usize> {
    let (l0, n0) = estimate.pilot;
    if l0 == 0 {
        return None;
    }
    let budget = (max_bytes / product.bytes_per_vertex(grasp.len())) as f64;
    let k0 = grasp.with_sides(n0).wrench_count() as f64;
    let k = k0 * (budget / l0 as f64).powf(1.0 / GROWTH);
    (3..=MAX_WRENCHES)
        .take_while(|&n| grasp.with_sides(n).wrench_count() as f64 <= k)
        .last()
}

/// Refuses a grasp with more primitive wrenches than the offline phase takes, from its
/// count alone (before they are made).
pub(crate) fn check_wrenches(grasp: &Grasp) -> Result<()> {
    let wrenches = grasp.wrench_count();
    if wrenches > MAX_WRENCHES {
        return Err(Error::TooManyWrenches {
            contacts: grasp.len(),
            friction_sides: grasp.friction_sides(),
            wrenches,
            max: MAX_WRENCHES,
            max_sides: (3..=MAX_WRENCHES)
                .take_while(|&n| grasp.with_sides(n).wrench_count() <= MAX_WRENCHES)
                .last(),
        });
    }
    Ok(())
}

/// The vertex limit of a build of `product` for `grasp` within `max_bytes`, after refusing
/// one whose estimated size exceeds the budget before it starts. Small grasps skip the
/// estimate (the vertex limit still guards them).
pub(crate) fn limits(
    product: Product,
    grasp: &Grasp,
    tolerances: &Tolerances,
    limits: &Limits,
    max_bytes: usize,
) -> Result<Limits> {
    let per_vertex = product.bytes_per_vertex(grasp.len());
    let limits = Limits {
        max_vertices: limits.max_vertices.min(max_bytes / per_vertex),
    };
    if limits.max_vertices == 0 {
        // Not one vertex fits: nothing to estimate.
        return Err(Error::PilotOverBudget {
            pilot_vertices: 0,
            pilot_sides: PILOT_SIDES,
            budget: max_bytes,
            contacts: grasp.len(),
            vertex_bytes: per_vertex,
        });
    }
    check_wrenches(grasp)?;
    let k = grasp.wrench_count() as f64;
    let plausible = k.powf(2.5) / 4.0 * per_vertex as f64;
    if plausible <= max_bytes as f64 / 8.0 {
        return Ok(limits);
    }
    let mut stopped = false;
    let e = estimate_for(product, grasp, |pilot| {
        let w = pilot.primitive_wrenches();
        let weight = crate::grasp::whitening_weights(pilot, &w);
        // The vertices alone: the pilot counts them, and they are the same as a table's.
        match polytope::vertices(&w.wrench, &weight, tolerances, &limits) {
            Ok(v) => Ok(v.len()),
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
            vertex_bytes: per_vertex,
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
        max_sides: sides_within_for(product, &e, grasp, max_bytes)
            .filter(|&n| n < grasp.friction_sides()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prelude::*;

    #[test]
    fn extrapolation_follows_the_growth_law_and_inverts() {
        let g = Grasp::from_toml_str(
            "friction_sides = 48\n[[contacts]]\nposition = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nfriction = 0.5\nmax_force = 1.0\n",
            "t",
        )
        .unwrap();
        let e = estimate(&g, |p| {
            assert_eq!(p.friction_sides(), PILOT_SIDES);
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
        // Measured peaks of the quality-only path: 556 and 573 bytes a vertex (100 and 200
        // contacts, one basis a vertex), whatever the contacts.
        let lean = Product::Vertices.bytes_per_vertex(200);
        assert_eq!(lean, Product::Vertices.bytes_per_vertex(4));
        assert!((573..800).contains(&lean), "{lean}");
        assert!(Product::Table.bytes_per_vertex(200) > 30 * lean);
    }

    /// A grasp of `m` point contacts around a circle, with `n`-sided cones.
    fn ring(m: usize, n: usize) -> Grasp {
        let mut text = format!("friction_sides = {n}\n");
        for i in 0..m {
            let a = i as f64 * std::f64::consts::TAU / m as f64;
            let (s, c) = a.sin_cos();
            text += &format!(
                "[[contacts]]\nposition = [{c}, {s}, 0.0]\nnormal = [{}, {}, 0.0]\n\
                 friction = 0.5\nmax_force = 1.0\n",
                -c, -s
            );
        }
        Grasp::from_toml_str(&text, "t").unwrap()
    }

    #[test]
    fn too_many_wrenches_names_the_most_cone_sides_that_fit() {
        use crate::Remedy;
        // 100 point contacts with n sides make 100 n primitive wrenches: 40 sides make
        // 4000, 41 make 4100, past the 4096 the offline phase takes.
        assert_eq!(MAX_WRENCHES, 4096);
        let e = check_wrenches(&ring(100, 48)).unwrap_err();
        assert_eq!(e.remedy(), Some(Remedy::FewerConeSides { most: Some(40) }));
        assert!(check_wrenches(&ring(100, 40)).is_ok());
        assert!(check_wrenches(&ring(100, 41)).is_err());
        // 1366 contacts with 3 sides make 4098: no number of sides fits.
        let e = check_wrenches(&ring(1366, 8)).unwrap_err();
        assert_eq!(e.remedy(), Some(Remedy::FewerConeSides { most: None }));
        assert!(check_wrenches(&ring(1365, 3)).is_ok());
    }
}
