//! The offline pipeline (Section IV-C, steps 1–3): grasp → memory budget → primitive
//! wrenches (eq. 9) → polar polytope with its vertices, adjacency and bases (eq. 12) →
//! force maps `D_{i,l}` (eq. 11) → seeds for cold starts → [`ForceTable`].

use crate::budget;
use crate::error::{Error, Result};
use crate::force_map::force_maps;
use crate::grasp::{Grasp, whitening_weights};
use crate::linalg::{invert6, mat_vec6};
use crate::polytope::{self, BuildError, Limits, Progress, Tolerances};
use crate::table::{ForceTable, Seed};
use std::time::{Duration, Instant};

mod screen;

/// The largest violation of a constraint of eq. 12 at a vertex of a delicate grasp's table
/// (relative, see `Polytope::worst_violation`): the 1e-9 to which the online answers keep
/// sigma. Soft contacts' torsion rings, a lift of about 1e-3 of the moments out of the
/// cone's subspace, leave vertices feasible to 1e-10 .. 2e-10.
const STRICT: f64 = 1e-9;

/// Options of the offline phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BuildOptions {
    /// Numerical tolerances.
    pub tolerances: Tolerances,
    /// Size limits.
    pub limits: Limits,
    /// Memory budget of a build, in bytes: a build estimated to need more is refused
    /// before it starts, and one that grows past it stops. The default is
    /// [`budget::default_max_bytes`] for one build at a time: 4 GiB, or less under an
    /// address-space limit (`ulimit -v`).
    pub max_bytes: usize,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions {
            tolerances: Tolerances::default(),
            limits: Limits::default(),
            max_bytes: budget::default_max_bytes(1),
        }
    }
}

/// The offline phase that makes a [`ForceTable`] (Section IV-C, steps 1–3). A trait
/// because the table lives in the core, which has no offline phase; it is in
/// [`crate::prelude`], so `ForceTable::build(&grasp)` reads as before.
pub trait BuildTable: Sized {
    /// Runs the offline phase with default options.
    fn build(grasp: &Grasp) -> Result<Self> {
        Self::build_with(grasp, &BuildOptions::default())
    }

    /// Runs the offline phase: primitive wrenches (eq. 9), the polar polytope with its
    /// vertices, incidence sets and adjacency, the force maps `D_{i,l}`, and the bases.
    fn build_with(grasp: &Grasp, options: &BuildOptions) -> Result<Self> {
        Self::build_with_progress(grasp, options, &mut |_| {})
    }

    /// [`BuildTable::build_with`], reporting progress of the polytope search.
    fn build_with_progress(
        grasp: &Grasp,
        options: &BuildOptions,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Self>;
}

impl BuildTable for ForceTable {
    fn build_with_progress(
        grasp: &Grasp,
        options: &BuildOptions,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<ForceTable> {
        let start = Instant::now();
        let hull = Hull::prepare(grasp, options, false)?;
        table(hull, options, progress, start)
    }
}

/// The table of a prepared hull; `start` is when the build began.
fn table(
    hull: Hull<'_>,
    options: &BuildOptions,
    progress: &mut dyn FnMut(Progress),
    start: Instant,
) -> Result<ForceTable> {
    let grasp = hull.grasp;
    let mut polytope = polytope::build_with_progress(
        &hull.screened.wrenches,
        &hull.weight,
        &options.tolerances,
        &hull.limits,
        hull.screened.delicate,
        progress,
    )
    .map_err(|e| hull.error(e, options))?;
    let Hull {
        wrenches, screened, ..
    } = hull;
    if !screened.snapped.is_empty() {
        // The hull is that of the snapped wrenches; the whitened copies (for the force
        // maps of eq. 11 and the checks) are of the primitive wrenches themselves.
        let phi = *polytope.whitening();
        polytope.internal = wrenches.wrench.iter().map(|w| mat_vec6(&phi, w)).collect();
    }
    let refuse = || screen::diagnose(grasp, &screened.features);
    // A delicate grasp's table is checked before it is returned: consistent, and every
    // vertex feasible to 1e-9, so that sigma is within 1e-9 of the optimum (eq. 14).
    if screened.delicate {
        let worst = polytope.worst_violation(&screened.wrenches);
        if polytope.validate(&wrenches.wrench).is_err() || worst.is_nan() || worst > STRICT {
            return Err(refuse());
        }
    }
    let maps = force_maps(grasp, &wrenches, &polytope).map_err(|e| match e {
        graspforce_core::Error::Numerical(_) => refuse(),
        graspforce_core::Error::OutOfMemory { bytes, .. } => Error::OutOfMemory {
            bytes,
            budget: options.max_bytes,
        },
        e => Error::from(e),
    })?;
    let mut table = ForceTable::assemble(
        grasp.clone(),
        wrenches,
        polytope,
        maps,
        Vec::new(),
        Duration::ZERO,
    );
    let seeds = seeds(&table);
    table.set_seeds(seeds);
    table.set_offline_time(start.elapsed());
    Ok(table)
}

/// What the offline phase knows before the hull: the grasp's limits, its primitive
/// wrenches (eq. 9), the screen's verdict and the whitening weights.
struct Hull<'g> {
    grasp: &'g Grasp,
    limits: Limits,
    wrenches: crate::grasp::PrimitiveWrenches,
    screened: screen::Screen,
    weight: Vec<f64>,
}

impl<'g> Hull<'g> {
    /// The hull of a table's build, or of the vertices alone (`lean`, the quality-only
    /// path: budgeted by what it builds, a whole table for a delicate grasp).
    fn prepare(grasp: &'g Grasp, options: &BuildOptions, lean: bool) -> Result<Hull<'g>> {
        budget::check_wrenches(grasp)?;
        let wrenches = grasp.primitive_wrenches();
        let screened = screen::screen(grasp, &wrenches)?;
        let product = match lean && !screened.delicate {
            true => budget::Product::Vertices,
            false => budget::Product::Table,
        };
        let limits = budget::limits(
            product,
            grasp,
            &options.tolerances,
            &options.limits,
            options.max_bytes,
        )?;
        let weight = whitening_weights(grasp, &wrenches);
        Ok(Hull {
            grasp,
            limits,
            wrenches,
            screened,
            weight,
        })
    }

    /// The library error for a failed hull.
    fn error(&self, e: BuildError, options: &BuildOptions) -> Error {
        let refuse = || screen::diagnose(self.grasp, &self.screened.features);
        match e {
            BuildError::Numerical(_) => refuse(),
            BuildError::RankDeficient { .. } | BuildError::Unbounded { .. }
                if !self.screened.snapped.is_empty() =>
            {
                // Not force-closure once the wrenches within round-off of each other (or
                // of a cone's axis) coincide: within round-off of the boundary.
                refuse()
            }
            e => build_error(e, self.grasp, &self.wrenches, options),
        }
    }
}

/// The quality-only path (`Facets::build_with`): the vertices alone, by the same
/// pivoting, and the time it took. A delicate grasp (one the screen flags as near a
/// degeneracy) is built whole instead, so that its vertices pass the same validation as a
/// table's.
pub(crate) fn facet_vertices(
    grasp: &Grasp,
    options: &BuildOptions,
) -> Result<(Vec<crate::linalg::Vec6>, Duration)> {
    let start = Instant::now();
    let hull = Hull::prepare(grasp, options, true)?;
    let vertices = if hull.screened.delicate {
        table(hull, options, &mut |_| {}, start)?
            .vertices()
            .to_vec()
    } else {
        polytope::vertices(
            &hull.screened.wrenches,
            &hull.weight,
            &options.tolerances,
            &hull.limits,
        )
        .map_err(|e| hull.error(e, options))?
    };
    Ok((vertices, start.elapsed()))
}

/// Seeds for a cold start: for each of the 72 directions `±e_i` and `±e_i ± e_j` of
/// whitened wrench space (the 12 `±e_i` for tables of fewer than 2000 bases, where walks
/// are short anyway), an optimal basis ([`ForceTable::optimal_basis`]).
fn seeds(t: &ForceTable) -> Vec<Seed> {
    let Some(phi_inv) = invert6(t.polytope().whitening(), 1e-14) else {
        return Vec::new();
    };
    let pairs = t.bases().len() >= 2000;
    let mut seeds: Vec<Seed> = Vec::new();
    for i in 0..6 {
        for j in i..if pairs { 6 } else { i + 1 } {
            let signs: &[(f64, f64)] = if i == j {
                &[(1.0, 0.0), (-1.0, 0.0)]
            } else {
                &[(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
            };
            for &(si, sj) in signs {
                let mut d = [0.0; 6];
                d[i] += si;
                d[j] += sj;
                let b = t.optimal_basis(&mat_vec6(&phi_inv, &d));
                if !seeds.iter().any(|s| s.basis == b) {
                    let facet = t.bases()[b as usize].facet as usize;
                    seeds.push(Seed {
                        vertex: t.vertices()[facet],
                        basis: b,
                    });
                }
            }
        }
    }
    seeds
}

/// The library error for a failed polytope build.
fn build_error(
    e: BuildError,
    grasp: &Grasp,
    pw: &crate::grasp::PrimitiveWrenches,
    options: &BuildOptions,
) -> Error {
    match e {
        BuildError::RankDeficient { direction } => Error::NotForceClosure {
            reason: "the primitive wrenches do not span the six dimensions of wrench space"
                .to_owned(),
            unresisted: Some(direction),
        },
        BuildError::Unbounded { unresisted, .. } => Error::NotForceClosure {
            reason: "the origin is not strictly inside the convex hull of the primitive \
                     wrenches, so the linear program (eq. 14) is unbounded"
                .to_owned(),
            unresisted: Some(unresisted),
        },
        BuildError::NearBoundary {
            margin,
            unresisted,
            incident,
        } => {
            let mut contacts: Vec<usize> = incident
                .iter()
                .map(|&k| pw.contact[k as usize] as usize + 1)
                .collect();
            contacts.sort_unstable();
            contacts.dedup();
            let names: Vec<String> = contacts.iter().map(|c| c.to_string()).collect();
            Error::NotForceClosure {
                reason: format!(
                    "the origin lies within {margin:.1e} of the boundary of the convex hull of \
                     the primitive wrenches (in whitened units), at a facet of the wrenches of \
                     contacts {}: within round-off of losing force closure, too close to \
                     balance wrenches reliably; raise their friction or move them",
                    names.join(", ")
                ),
                unresisted: Some(unresisted),
            }
        }
        BuildError::TooManyVertices(n) => Error::BudgetReached {
            vertices: n,
            budget: options.max_bytes,
            contacts: grasp.len(),
        },
        BuildError::OutOfMemory(bytes) => Error::OutOfMemory {
            bytes,
            budget: options.max_bytes,
        },
        BuildError::Numerical(m) => Error::Core(graspforce_core::Error::Numerical(m)),
    }
}
