//! Wrenches too large (or too small) for `f64`, handled once for every method: the LP of
//! eq. 14 is homogeneous (`λ(c w) = c λ(w)`), so a wrench is scaled by a power of two
//! (exactly) to a largest component near 1, solved, and the answer scaled back; and an
//! answer is tested for finiteness number by number, without branches.

use crate::error::{Error, Result};
use crate::kind::MethodKind;
use crate::linalg::Vec6;
#[cfg_attr(feature = "std", allow(unused_imports))] // std's own `f64` methods, when linked
use crate::math::Real;
use crate::solution::Solution;

/// `w = −w_ext` (eq. 4), or [`Error::NonFiniteWrench`] if a component is not finite.
#[inline]
pub fn hand_wrench(w_ext: &Vec6) -> Result<Vec6> {
    if w_ext.iter().all(|x| x.is_finite()) {
        Ok(w_ext.map(|x| -x))
    } else {
        Err(Error::NonFiniteWrench(*w_ext))
    }
}

/// The largest magnitude of `xs` (0 for none).
#[inline]
pub fn largest(xs: &[f64]) -> f64 {
    xs.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// `e = ⌊log2 big⌋` clamped to `lo..=1023`, for a finite `big > 0`: `big / 2^e` is in
/// `[1, 2)` unless the clamp bites.
#[inline]
pub fn exponent(big: f64, lo: i32) -> i32 {
    (big.log2().floor() as i32).clamp(lo, 1023)
}

/// `2^n`, exactly, for `n` in `-1022..=1023`.
#[inline]
pub fn pow2(n: i32) -> f64 {
    2f64.powi(n)
}

/// The two powers of two `(2^-a, 2^-b)`, `a + b = e`, whose product brings the largest
/// magnitude `big > 0` into `[1, 2)` (`e` from [`exponent`] down to `-1074`): two factors,
/// so that neither overflows on its own.
#[inline]
pub fn unit_factors(big: f64) -> (f64, f64) {
    let e = exponent(big, -1074);
    let (a, b) = (e / 2, e - e / 2);
    (pow2(-a), pow2(-b))
}

/// `w` scaled by a power of two (exactly, unless subnormal) to a largest component in
/// `[1, 2)`, and the factor `2^e` that scales it back (`e` in `-1074..=1023`, so the
/// factor is representable); `None` for a zero or non-finite wrench.
pub fn unit_scaled(w: &Vec6) -> Option<(Vec6, f64)> {
    let max = largest(w);
    if !(max > 0.0 && max.is_finite()) {
        return None;
    }
    let e = exponent(max, -1074);
    // Two steps, so that neither factor overflows or underflows on its own.
    let (a, b) = (e / 2, e - e / 2);
    let unit = w.map(|x| x * pow2(-a) * pow2(-b));
    Some((unit, pow2(a) * pow2(b)))
}

/// Whether every number added is finite, kept as one `f64` without branches: each number
/// `x` adds `x · 0`, which is 0 for a finite `x` and NaN otherwise (a plain sum could
/// overflow where no number does).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Finite(f64);

impl Finite {
    /// Nothing added yet.
    #[inline]
    pub fn new() -> Finite {
        Finite(0.0)
    }

    /// Adds `x`.
    #[inline(always)]
    pub fn add(&mut self, x: f64) {
        self.0 += x * 0.0;
    }

    /// True when every number added was finite.
    #[inline]
    pub fn holds(self) -> bool {
        self.0.is_finite()
    }

    /// `Ok` when every number added was finite; otherwise [`Error::ResultNotFinite`] for
    /// `method` and the hand wrench `w` (the external wrench is `−w`).
    #[inline]
    pub fn or_too_large(self, w: &Vec6, method: MethodKind) -> Result<()> {
        if self.holds() {
            Ok(())
        } else {
            Err(too_large(w, method))
        }
    }
}

impl Default for Finite {
    fn default() -> Self {
        Finite::new()
    }
}

/// [`Error::ResultNotFinite`] for `method` and the hand wrench `w`.
#[cold]
pub fn too_large(w: &Vec6, method: MethodKind) -> Error {
    Error::ResultNotFinite {
        method: method.name(),
        w_ext: w.map(|x| -x),
    }
}

/// Solves with `solve_hand` (a method's answer for a hand wrench, an error if it is not
/// finite); if the answer overflowed, solves again for `w` scaled to unit size and scales
/// the answer back (the vertex and forces are the same), an error only if the answer
/// itself is not finite in `f64`.
#[inline]
pub fn solve_scaled(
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
    let (unit, factor) = unit_scaled(w).ok_or_else(|| too_large(w, method))?;
    solve_hand(&unit, out).map_err(|_| too_large(w, method))?;
    out.sigma *= factor;
    let mut finite = Finite::new();
    finite.add(out.sigma);
    for f in out.forces.iter_mut() {
        for x in f.numbers_mut() {
            *x *= factor;
            finite.add(*x);
        }
    }
    finite.or_too_large(w, method)
}
