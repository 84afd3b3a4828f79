//! The check of one answer's forces, as a front end makes it before it reports them:
//! equilibrium `Σ_i G_i f_i + w_ext = 0` (eq. 4, with a soft contact's torsion
//! `tau_i n_i`), and every force inside the set its generators span (its linearized
//! friction cone, eq. 5–6, or a soft contact's limit surface).
//!
//! Both measures are relative to the size of the instant, so that they mean the same in
//! any units and at any wrench scale: wrenches are measured with moments divided by the
//! grasp's length `ρ` ([`Grasp::torque_scale`]), and the residual is relative to the larger
//! of the load `|w_ext|` and the largest contact wrench `|G_i f_i|` (round-off grows with
//! the terms summed); a force's distance outside its cone is relative to the largest of its
//! contact's `f_i^U`, its own size and that of the instant. Every number is first scaled by
//! a power of two (exactly) to a largest magnitude near 1, so that neither the moments nor
//! the squares of the norms overflow or underflow at any finite scale.
//!
//! The check is separate from the methods (`Method::solve` does not run it), so the walk
//! does not slow down; a front end calls it per row.
//!
//! [`Grasp::torque_scale`]: crate::Grasp::torque_scale

use crate::linalg::Vec6;
#[cfg_attr(feature = "std", allow(unused_imports))] // std's own `f64` methods, when linked
use crate::math::Real;
use crate::scale::unit_factors;
use crate::solution::{Solution, Status};
use crate::table::ForceTable;

/// The largest equilibrium residual an answer may have, relative to the larger of the load
/// and the largest contact wrench (the 1e-9 to which the online answers keep sigma).
pub const EQUILIBRIUM_TOLERANCE: f64 = 1e-9;

/// The instant's size below which the equilibrium residual is measured against this size
/// rather than the instant's own: the smallest normal `f64` over the tolerance, so that the
/// few digits of subnormal numbers (a wrench of 5e-324) do not count as a fault.
const SMALLEST_NORMAL_SIZE: f64 = f64::MIN_POSITIVE / EQUILIBRIUM_TOLERANCE;

/// The farthest a force may lie outside its linearized cone, relative to the largest of its
/// contact's `f_i^U`, its own size and the instant's.
pub const CONE_TOLERANCE: f64 = 1e-9;

/// What the check of one answer measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowCheck {
    /// `|Σ_i G_i f_i + w_ext| / max(|w_ext|, max_i |G_i f_i|)`, moments divided by `ρ`.
    pub residual: f64,
    /// The largest distance of a force outside the set its generators span, relative to the
    /// largest of its contact's `f_i^U`, its force's size and the instant's size
    /// `max(|w_ext|, max_i |G_i f_i|)`.
    pub cone_violation: f64,
    /// The contact (0-based) of [`RowCheck::cone_violation`].
    pub worst_contact: usize,
    /// Whether the answer must keep to its cones: false for the forces of the eq. 11 maps
    /// ([`Status::ForceMap`], the `paper` and `all-vertices` methods), whose departures
    /// from the cones at degenerate vertices are the paper's own and are reported, not
    /// refused.
    pub cones_required: bool,
}

/// Why an answer's forces fail their check.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ForceFault {
    /// A number of the answer (sigma, a force or a torsion) is not finite.
    #[error(
        "the answer is not finite (sigma = {sigma:e}); the wrench is too large for double precision"
    )]
    NotFinite {
        /// Sigma of the answer.
        sigma: f64,
    },
    /// The forces do not balance the wrench (eq. 4).
    #[error(
        "the forces do not balance the wrench: equilibrium residual {:.1e} relative to the \
         load (at most {EQUILIBRIUM_TOLERANCE:e} is kept); the table cannot answer this \
         instant in double precision",
        .check.residual
    )]
    Unbalanced {
        /// What was measured.
        check: RowCheck,
    },
    /// A force lies outside its linearized friction cone (or a soft contact's limit
    /// surface) although the method keeps forces inside.
    #[error(
        "the force of contact {} lies outside its linearized friction cone by {:.1e} of the \
         larger of its max_force and the load (at most {CONE_TOLERANCE:e} is kept)",
        .check.worst_contact + 1,
        .check.cone_violation
    )]
    OutsideCone {
        /// What was measured.
        check: RowCheck,
    },
}

impl ForceFault {
    /// What was measured, when the answer was finite.
    pub fn check(&self) -> Option<&RowCheck> {
        match self {
            ForceFault::NotFinite { .. } => None,
            ForceFault::Unbalanced { check } | ForceFault::OutsideCone { check } => Some(check),
        }
    }
}

impl Solution {
    /// This answer's check for the external wrench `w_ext` on `table`'s grasp, as a front
    /// end makes it before it reports the forces: [`check_forces`] (equilibrium, eq. 4, and
    /// the cones, eq. 5–6). Allocates nothing.
    ///
    /// ```
    /// # use graspforce_core::{ForceTable, Method, Solution, Walk};
    /// # fn row(table: &ForceTable, w_ext: &[f64; 6]) -> graspforce_core::Result<()> {
    /// let mut walk = Walk::new(table);
    /// let mut answer = Solution::new(table);
    /// walk.solve(w_ext, &mut answer)?;
    /// match answer.check(table, w_ext) {
    ///     Ok(c) => println!("equilibrium residual {:.1e}", c.residual),
    ///     Err(fault) => println!("not reported: {fault}"),
    /// }
    /// # Ok(())
    /// # }
    /// ```
    #[inline]
    pub fn check(&self, table: &ForceTable, w_ext: &Vec6) -> Result<RowCheck, ForceFault> {
        check_forces(table, w_ext, self)
    }
}

/// A norm without overflow: the numbers are already scaled near 1.
fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Checks the answer `sol` for the external wrench `w_ext` on `table`'s grasp: its
/// equilibrium for every method, and its cones unless the forces come from the eq. 11 maps
/// ([`Status::ForceMap`]). Allocates nothing.
pub fn check_forces(
    table: &ForceTable,
    w_ext: &Vec6,
    sol: &Solution,
) -> Result<RowCheck, ForceFault> {
    let grasp = table.grasp();
    let numbers = || {
        w_ext
            .iter()
            .chain(sol.forces.iter().flat_map(|f| f.numbers()))
    };
    if !sol.sigma.is_finite() || !numbers().all(|x| x.is_finite()) {
        return Err(ForceFault::NotFinite { sigma: sol.sigma });
    }
    let big = numbers().fold(0.0f64, |m, x| m.max(x.abs()));
    let (a, b) = if big > 0.0 {
        unit_factors(big)
    } else {
        (1.0, 1.0)
    };
    let unit = |x: f64| x * a * b;
    let inv_rho = 1.0 / grasp.torque_scale();
    let scaled = |w: Vec6| -> Vec6 {
        [
            w[0],
            w[1],
            w[2],
            w[3] * inv_rho,
            w[4] * inv_rho,
            w[5] * inv_rho,
        ]
    };
    let load = scaled(w_ext.map(unit));
    let mut sum = load;
    let mut size = norm(&load);
    for (f, c) in sol.forces.iter().zip(grasp.contacts()) {
        let wi = scaled(c.wrench_with_torsion(&f.object.map(unit), unit(f.torsion)));
        size = size.max(norm(&wi));
        for (s, x) in sum.iter_mut().zip(wi) {
            *s += x;
        }
    }
    // Below `SMALLEST_NORMAL_SIZE` the numbers are subnormal or near it and keep fewer
    // digits than the tolerance asks: the residual is measured against that size instead
    // (an answer that small is zero to double precision).
    let floor = SMALLEST_NORMAL_SIZE * a * b;
    let residual = match size.max(floor) > 0.0 {
        true => norm(&sum) / size.max(floor),
        false => 0.0,
    };
    let mut cone_violation = 0.0f64;
    let mut worst_contact = 0;
    for (i, (f, c)) in sol.forces.iter().zip(grasp.contacts()).enumerate() {
        let local = f.local.map(unit);
        let reference = unit(c.max_force()).max(norm(&local)).max(size);
        let v = grasp.violation(i, &local, unit(f.torsion)) / reference;
        if v > cone_violation {
            cone_violation = v;
            worst_contact = i;
        }
    }
    let check = RowCheck {
        residual,
        cone_violation,
        worst_contact,
        cones_required: sol.status != Status::ForceMap,
    };
    if residual > EQUILIBRIUM_TOLERANCE || residual.is_nan() {
        Err(ForceFault::Unbalanced { check })
    } else if check.cones_required && (cone_violation > CONE_TOLERANCE || cone_violation.is_nan()) {
        Err(ForceFault::OutsideCone { check })
    } else {
        Ok(check)
    }
}
