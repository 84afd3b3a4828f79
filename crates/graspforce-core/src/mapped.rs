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
    let mut finite = Finite::new();
    finite.add(sigma);
    for ((f, d), c) in out
        .forces
        .iter_mut()
        .zip(t.force_maps(l))
        .zip(&t.grasp().contacts)
    {
        let local = [dot6(&d[0], w), dot6(&d[1], w), dot6(&d[2], w)];
        *f = ContactForce {
            local,
            object: c.to_object(&local),
            torsion: dot6(&d[3], w),
        };
        for x in f.numbers() {
            finite.add(*x);
        }
    }
    out.sigma = sigma;
    out.vertex = l as u32;
    out.basis = None;
    out.steps = steps;
    out.status = Status::ForceMap;
    finite.or_too_large(w, method)
}
