//! Forces by the precomputed maps of one vertex, `f_i = D_{i,l} w` (eq. 11): the answer of
//! the paper's walk and of the all-vertices method.

use crate::error::Result;
use crate::kind::MethodKind;
use crate::linalg::{Vec6, dot6};
use crate::scale::Finite;
use crate::solution::{ContactForce, Solution, Status};
use crate::table::ForceTable;

/// Writes `f_i = D_{i,l} w` for every contact, sigma and the vertex into `out`; an error
/// when sigma or a force is not finite (the wrench is too large for `f64`).
#[inline]
pub fn write_mapped(
    t: &ForceTable,
    l: usize,
    w: &Vec6,
    sigma: f64,
    steps: u32,
    out: &mut Solution,
    method: MethodKind,
) -> Result<()> {
    write_mapped_within(t, l, w, sigma, steps, out);
    let mut finite = Finite::new();
    finite.add(sigma);
    for x in out.forces.iter().flat_map(|f| f.numbers()) {
        finite.add(*x);
    }
    finite.or_too_large(w, method)
}

/// Whether `Σ_c |w_ext_c|` is within [`ForceTable::map_wrench_limit`]: then `w_ext` is
/// finite (the sum is NaN or infinite otherwise) and so is every number of eq. 17 and
/// eq. 11 for it, and [`write_mapped_within`] needs no test. False for NaN.
#[inline(always)]
pub fn within_map_limit(t: &ForceTable, w_ext: &Vec6) -> bool {
    let size = w_ext.iter().fold(0.0, |s, x| s + x.abs());
    size <= t.map_wrench_limit()
}

/// Forces by the maps of vertex `l`, `f_i = D_{i,l} w` (eq. 11), for a wrench within
/// [`ForceTable::map_wrench_limit`], so every number is finite without a test (the
/// tested form is [`write_mapped`]). A table without soft contacts has zero torsion rows,
/// and their products are not formed.
#[inline(always)]
pub fn write_mapped_within(
    t: &ForceTable,
    l: usize,
    w: &Vec6,
    sigma: f64,
    steps: u32,
    out: &mut Solution,
) {
    let torsion = t.has_torsion();
    for ((f, d), c) in out
        .forces
        .iter_mut()
        .zip(t.force_maps(l))
        .zip(t.grasp().contacts())
    {
        let local = [dot6(&d[0], w), dot6(&d[1], w), dot6(&d[2], w)];
        *f = ContactForce {
            local,
            object: c.to_object(&local),
            torsion: if torsion { dot6(&d[3], w) } else { 0.0 },
        };
    }
    out.sigma = sigma;
    out.vertex = l as u32;
    out.basis = None;
    out.steps = steps;
    out.status = Status::ForceMap;
}
