//! The online methods (Section IV-B and Table I), one per file behind one trait: each maps
//! the external wrench at one instant to optimal contact forces, reading only a
//! [`ForceTable`].
//!
//! - [`walk`]: the exact, warm-started walk over simplicial bases (the default);
//! - [`paper_walk`]: Section IV-B with eq. 11, as published;
//! - [`all_vertices`]: `max_l w·u_l` over every vertex (eq. 17) and eq. 11;
//! - [`simplex`]: a linear program per instant (eq. 14 by the simplex method, the
//!   paper's method 1).

pub mod all_vertices;
pub mod paper_walk;
pub mod simplex;
pub mod walk;

pub use all_vertices::AllVertices;
pub use paper_walk::PaperWalk;
pub use simplex::Simplex;
pub use walk::Solver;

use crate::error::{Error, Result};
use crate::linalg::{Vec6, dot6};
use crate::solution::{ContactForce, Solution, Status};
use crate::table::ForceTable;
use std::fmt;
use std::str::FromStr;

/// An online method: maps the external wrench at one instant to optimal contact forces.
pub trait Method {
    /// The method's name, as [`MethodKind::name`] writes it.
    fn name(&self) -> &'static str;
    /// Solves for the external wrench `w_ext` (the hand produces `w = −w_ext`, eq. 4).
    ///
    /// Every method refuses a non-finite `w_ext` ([`Error::NonFiniteWrench`]) and an answer
    /// that is not finite in `f64` ([`Error::ResultNotFinite`]: the wrench is too large);
    /// after an error `out` holds no answer to use, and the next instant can be solved.
    fn solve(&mut self, w_ext: &Vec6, out: &mut Solution) -> Result<()>;
    /// Forgets what the previous instants taught (the warm start).
    fn reset(&mut self);
}

/// The online methods, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MethodKind {
    /// The exact walk over simplicial bases (the default).
    Walk,
    /// Section IV-B and eq. 11 as published.
    Paper,
    /// `max_l w·u_l` over every vertex (eq. 17) and eq. 11.
    AllVertices,
    /// A linear program per instant.
    Simplex,
}

impl MethodKind {
    /// Every method, in the order of Table I plus the exact walk.
    pub const ALL: [MethodKind; 4] = [
        MethodKind::Simplex,
        MethodKind::AllVertices,
        MethodKind::Paper,
        MethodKind::Walk,
    ];

    /// The method's name: `walk`, `paper`, `all-vertices`, `simplex`.
    pub fn name(self) -> &'static str {
        match self {
            MethodKind::Walk => "walk",
            MethodKind::Paper => "paper",
            MethodKind::AllVertices => "all-vertices",
            MethodKind::Simplex => "simplex",
        }
    }

    /// A solver of this kind over `table`.
    pub fn solver<'t>(self, table: &'t ForceTable) -> Box<dyn Method + 't> {
        match self {
            MethodKind::Walk => Box::new(Solver::new(table)),
            MethodKind::Paper => Box::new(PaperWalk::new(table)),
            MethodKind::AllVertices => Box::new(AllVertices::new(table)),
            MethodKind::Simplex => Box::new(Simplex::new(table)),
        }
    }
}

impl fmt::Display for MethodKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for MethodKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        MethodKind::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| Error::UnknownMethod(s.to_owned()))
    }
}

/// `w = −w_ext` (eq. 4), or an error if a component is not finite.
#[inline]
pub(crate) fn hand_wrench(w_ext: &Vec6) -> Result<Vec6> {
    if w_ext.iter().all(|x| x.is_finite()) {
        Ok(w_ext.map(|x| -x))
    } else {
        Err(Error::NonFiniteWrench(*w_ext))
    }
}

/// Forces by the precomputed maps of vertex `l`: `f_i = D_{i,l} w` (eq. 11); an error
/// when sigma or a force is not finite (the wrench is too large for `f64`).
#[inline]
fn write_mapped(
    t: &ForceTable,
    l: usize,
    w: &Vec6,
    sigma: f64,
    steps: u32,
    out: &mut Solution,
    method: MethodKind,
) -> Result<()> {
    // Zero when every number written is finite, NaN otherwise.
    let mut total = sigma * 0.0;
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
        total += f.numbers().map(|x| x * 0.0).sum::<f64>();
    }
    out.sigma = sigma;
    out.vertex = l as u32;
    out.basis = None;
    out.steps = steps;
    out.status = Status::ForceMap;
    finite_answer(total, w, method)
}

/// `w` scaled by a power of two (exactly, unless subnormal) to a largest component in
/// `[1, 2)`, and the factor `2^e` that scales it back (`e` in `-1074..=1023`, so the
/// factor is representable); `None` for a zero wrench.
pub(crate) fn unit_scaled(w: &Vec6) -> Option<(Vec6, f64)> {
    let max = w.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if !(max > 0.0 && max.is_finite()) {
        return None;
    }
    let e = (max.log2().floor() as i32).clamp(-1074, 1023);
    // Two steps, so that neither factor overflows or underflows on its own.
    let (a, b) = (e / 2, e - e / 2);
    let unit = w.map(|x| x * 2f64.powi(-a) * 2f64.powi(-b));
    Some((unit, 2f64.powi(a) * 2f64.powi(b)))
}

/// Solves with `solve_hand` (a method's answer for a hand wrench, an error if it is not
/// finite); if the answer overflowed, solves again for `w` scaled to unit size and scales
/// the answer back (the LP is homogeneous in `w`, so the vertex and forces are the same),
/// an error only if the answer itself is not finite in `f64`.
#[inline]
pub(crate) fn solve_scaled(
    w: &Vec6,
    out: &mut Solution,
    method: MethodKind,
    mut solve_hand: impl FnMut(&Vec6, &mut Solution) -> Result<()>,
) -> Result<()> {
    if solve_hand(w, out).is_ok() {
        return Ok(());
    }
    rescaled(w, out, method, solve_hand)
}

#[cold]
fn rescaled(
    w: &Vec6,
    out: &mut Solution,
    method: MethodKind,
    mut solve_hand: impl FnMut(&Vec6, &mut Solution) -> Result<()>,
) -> Result<()> {
    let too_large = || Error::ResultNotFinite {
        method: method.name(),
        w_ext: w.map(|x| -x),
    };
    let (unit, factor) = unit_scaled(w).ok_or_else(too_large)?;
    solve_hand(&unit, out).map_err(|_| too_large())?;
    out.sigma *= factor;
    let mut total = out.sigma * 0.0;
    for f in out.forces.iter_mut() {
        for x in f.numbers_mut() {
            *x *= factor;
            total += *x * 0.0;
        }
    }
    finite_answer(total, w, method)
}

/// `Ok` when `total`, the sum of `x * 0.0` over every number `x` of an answer, is finite:
/// it is zero when every number is finite and NaN otherwise (unlike a plain sum, it cannot
/// overflow); otherwise [`Error::ResultNotFinite`] for the hand
/// wrench `w`.
#[inline]
pub(crate) fn finite_answer(total: f64, w: &Vec6, method: MethodKind) -> Result<()> {
    if total.is_finite() {
        Ok(())
    } else {
        Err(Error::ResultNotFinite {
            method: method.name(),
            w_ext: w.map(|x| -x),
        })
    }
}
