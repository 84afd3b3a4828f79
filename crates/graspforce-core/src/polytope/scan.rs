//! Scans over every wrench: the wrenches stored coordinate by coordinate, so that `K`
//! inner products are six vector multiply-adds, and fingerprints of index sets.

use crate::linalg::{Vec6, wide};
use alloc::vec::Vec;

/// The wrenches, coordinate-major. The scans run four lanes wide on machines with AVX2
/// (no FMA, so the results equal the portable ones bit for bit).
pub struct Columns {
    c: [Vec<f64>; 6],
    /// The largest `|w_k|`.
    longest: f64,
}

impl Columns {
    /// The wrenches `w`, stored coordinate by coordinate.
    pub fn new(w: &[Vec6]) -> Columns {
        Columns {
            c: core::array::from_fn(|i| w.iter().map(|wk| wk[i]).collect()),
            longest: w.iter().map(crate::linalg::norm6).fold(0.0, f64::max),
        }
    }

    /// `out[k] = v·w_k`, summed in the same order as [`crate::linalg::dot6`].
    #[inline]
    pub fn dots(&self, v: &Vec6, out: &mut [f64]) {
        dots(&self.c, v, out);
    }

    /// The ratio test along an edge `d = −row`: stores the rates `r_k = w_k·d` in `rate`
    /// and returns the step `min s_k / r_k` over wrenches that block, those with
    /// `r_k weight_k > threshold` (`weight` is 0 for wrenches already tight), with a
    /// wrench that attains it; or infinity when none blocks.
    #[inline]
    pub fn ratio_test(
        &self,
        row: &Vec6,
        slack: &[f64],
        weight: &[f64],
        threshold: f64,
        rate: &mut [f64],
    ) -> (f64, usize) {
        self.dots(&row.map(|x| -x), rate);
        min_step(rate, slack, weight, threshold)
    }

    /// After a step `t`, slacks `s_k − t r_k`: pushes the `k` within their tolerance `τ_k`
    /// of zero onto `tight` and returns `min_k (s_k + VIOLATION τ_k)` (negative when a
    /// constraint is violated by more than [`VIOLATION`] tolerances) and, over the wrenches
    /// left out, `min_k (|s_k| − NEAR τ_k)` (at most 0 when the decision came within
    /// [`NEAR`] tolerances). Wrench `k`'s tolerance is `τ_k = max(tol, rel |w_k|)`:
    /// rounding in `1 − w_k·u` is relative to `|w_k||u|`, which is large for a long wrench
    /// (a contact with a far larger force bound than the others) when `u` is nearly
    /// orthogonal to it.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn tight(
        &self,
        slack: &[f64],
        rate: &[f64],
        t: f64,
        tol: f64,
        norms: &[f64],
        rel: f64,
        tight: &mut Vec<u32>,
    ) -> (f64, f64) {
        if rel * self.longest <= tol {
            // Every tolerance is the absolute one.
            return tight_abs(slack, rate, t, tol, tight);
        }
        tight_scan(slack, rate, t, tol, norms, rel, tight)
    }
}

/// Tolerances by which a slack may be negative before a vertex counts as infeasible.
pub const VIOLATION: f64 = 1e3;
/// Tolerances within which a wrench left out makes an incidence set ambiguous.
pub const NEAR: f64 = 100.0;

#[inline(always)]
fn dots_portable(c: &[Vec<f64>; 6], v: &Vec6, out: &mut [f64]) {
    let n = out.len();
    let [c0, c1, c2, c3, c4, c5] = c;
    let (c0, c1, c2, c3, c4, c5) = (&c0[..n], &c1[..n], &c2[..n], &c3[..n], &c4[..n], &c5[..n]);
    for k in 0..n {
        out[k] =
            c0[k] * v[0] + c1[k] * v[1] + c2[k] * v[2] + c3[k] * v[3] + c4[k] * v[4] + c5[k] * v[5];
    }
}

wide! {
    dots / dots_avx2 => dots_portable(c: &[Vec<f64>; 6], v: &Vec6, out: &mut [f64]) -> ()
}

#[inline(always)]
fn min_step_portable(rate: &[f64], slack: &[f64], weight: &[f64], threshold: f64) -> (f64, usize) {
    let n = rate.len();
    let (slack, weight) = (&slack[..n], &weight[..n]);
    // Four running minima and where they were attained, written as selects so that the
    // loop vectorizes.
    let mut lanes = [f64::INFINITY; 4];
    let mut at = [0usize; 4];
    let chunks = rate
        .chunks_exact(4)
        .zip(slack.chunks_exact(4))
        .zip(weight.chunks_exact(4));
    for (j, ((r4, s4), w4)) in chunks.enumerate() {
        for i in 0..4 {
            let s = if s4[i] > 0.0 { s4[i] } else { 0.0 };
            let t = if r4[i] * w4[i] > threshold {
                s / r4[i]
            } else {
                f64::INFINITY
            };
            let less = t < lanes[i];
            lanes[i] = if less { t } else { lanes[i] };
            at[i] = if less { 4 * j + i } else { at[i] };
        }
    }
    for k in n - n % 4..n {
        if rate[k] * weight[k] > threshold {
            let t = slack[k].max(0.0) / rate[k];
            if t < lanes[0] {
                (lanes[0], at[0]) = (t, k);
            }
        }
    }
    let mut best = (lanes[0], at[0]);
    for i in 1..4 {
        if lanes[i] < best.0 {
            best = (lanes[i], at[i]);
        }
    }
    best
}

wide! {
    min_step / min_step_avx2 => min_step_portable(rate: &[f64], slack: &[f64], weight: &[f64], threshold: f64) -> (f64, usize)
}

#[inline(always)]
fn tight_portable(
    slack: &[f64],
    rate: &[f64],
    t: f64,
    tol: f64,
    norms: &[f64],
    rel: f64,
    tight: &mut Vec<u32>,
) -> (f64, f64) {
    let n = slack.len();
    let (rate, norms) = (&rate[..n], &norms[..n]);
    if n < 64 {
        // Few wrenches: one plain pass.
        let (mut worst, mut near) = (f64::INFINITY, f64::INFINITY);
        for k in 0..n {
            let s = slack[k] - t * rate[k];
            let tk = tol.max(rel * norms[k]);
            worst = worst.min(s + VIOLATION * tk);
            if s.abs() <= tk {
                tight.push(k as u32);
            } else {
                near = near.min(s.abs() - NEAR * tk);
            }
        }
        return (worst, near);
    }
    let mut lanes = [f64::INFINITY; 8];
    let mut near8 = [f64::INFINITY; 8];
    let mut k0 = 0;
    for ((s8, r8), n8) in slack
        .chunks_exact(8)
        .zip(rate.chunks_exact(8))
        .zip(norms.chunks_exact(8))
    {
        let mut any = false;
        for i in 0..8 {
            let s = s8[i] - t * r8[i];
            let tk = tol.max(rel * n8[i]);
            let v = s + VIOLATION * tk;
            lanes[i] = if v < lanes[i] { v } else { lanes[i] };
            let inside = s.abs() <= tk;
            let a = if inside {
                f64::INFINITY
            } else {
                s.abs() - NEAR * tk
            };
            near8[i] = if a < near8[i] { a } else { near8[i] };
            any |= inside;
        }
        if any {
            for i in 0..8 {
                if (s8[i] - t * r8[i]).abs() <= tol.max(rel * n8[i]) {
                    tight.push((k0 + i) as u32);
                }
            }
        }
        k0 += 8;
    }
    for k in k0..n {
        let s = slack[k] - t * rate[k];
        let tk = tol.max(rel * norms[k]);
        lanes[0] = lanes[0].min(s + VIOLATION * tk);
        if s.abs() <= tk {
            tight.push(k as u32);
        } else {
            near8[0] = near8[0].min(s.abs() - NEAR * tk);
        }
    }
    (
        lanes.iter().copied().fold(f64::INFINITY, f64::min),
        near8.iter().copied().fold(f64::INFINITY, f64::min),
    )
}

/// [`tight_portable`] when every tolerance is `tol`: the least slack and the least `|s|`
/// left out, as there, from one pass with no per-wrench tolerance.
#[inline(always)]
fn tight_abs_portable(
    slack: &[f64],
    rate: &[f64],
    t: f64,
    tol: f64,
    tight: &mut Vec<u32>,
) -> (f64, f64) {
    let rate = &rate[..slack.len()];
    let (worst, near) = if slack.len() < 64 {
        let (mut worst, mut near) = (f64::INFINITY, f64::INFINITY);
        for (k, (&s, &r)) in slack.iter().zip(rate).enumerate() {
            let s = s - t * r;
            worst = if s < worst { s } else { worst };
            if s.abs() <= tol {
                tight.push(k as u32);
            } else {
                near = near.min(s.abs());
            }
        }
        (worst, near)
    } else {
        let mut lanes = [f64::INFINITY; 8];
        let mut near8 = [f64::INFINITY; 8];
        let mut k0 = 0;
        for (s8, r8) in slack.chunks_exact(8).zip(rate.chunks_exact(8)) {
            let mut any = false;
            for i in 0..8 {
                let s = s8[i] - t * r8[i];
                lanes[i] = if s < lanes[i] { s } else { lanes[i] };
                let inside = s.abs() <= tol;
                let a = if inside { f64::INFINITY } else { s.abs() };
                near8[i] = if a < near8[i] { a } else { near8[i] };
                any |= inside;
            }
            if any {
                for i in 0..8 {
                    if (s8[i] - t * r8[i]).abs() <= tol {
                        tight.push((k0 + i) as u32);
                    }
                }
            }
            k0 += 8;
        }
        for k in k0..slack.len() {
            let s = slack[k] - t * rate[k];
            lanes[0] = lanes[0].min(s);
            if s.abs() <= tol {
                tight.push(k as u32);
            } else {
                near8[0] = near8[0].min(s.abs());
            }
        }
        (
            lanes.iter().copied().fold(f64::INFINITY, f64::min),
            near8.iter().copied().fold(f64::INFINITY, f64::min),
        )
    };
    (worst + VIOLATION * tol, near - NEAR * tol)
}

wide! {
    tight_abs / tight_abs_avx2 => tight_abs_portable(slack: &[f64], rate: &[f64], t: f64, tol: f64, tight: &mut Vec<u32>) -> (f64, f64)
}

wide! {
    tight_scan / tight_avx2 => tight_portable(slack: &[f64], rate: &[f64], t: f64, tol: f64, norms: &[f64], rel: f64, tight: &mut Vec<u32>) -> (f64, f64)
}

/// The hash-map key of a sorted set of indices: exact for up to ten indices below 4096
/// (the indices side by side, with the length), otherwise a 128-bit fingerprint (two
/// independent 64-bit mixes) with the top bit set, so the two kinds never meet.
pub fn set_key(items: &[u32]) -> u128 {
    if items.len() <= 10 && items.iter().all(|&k| k < 4096) {
        let mut key = items.len() as u128;
        for (i, &k) in items.iter().enumerate() {
            key |= u128::from(k) << (4 + 12 * i);
        }
        return key;
    }
    fingerprint(items) | (1 << 127)
}

/// Whether `set_key` of a set of this size is exact.
pub fn key_is_exact(items: &[u32]) -> bool {
    items.len() <= 10 && items.iter().all(|&k| k < 4096)
}

fn fingerprint(items: &[u32]) -> u128 {
    let mut a: u64 = 0x9E37_79B9_7F4A_7C15 ^ items.len() as u64;
    let mut b: u64 = 0xC2B2_AE3D_27D4_EB4F ^ (items.len() as u64).rotate_left(32);
    for &x in items {
        a = (a.rotate_left(5) ^ u64::from(x)).wrapping_mul(0x517C_C1B7_2722_0A95);
        b = splitmix(b ^ u64::from(x));
    }
    (u128::from(splitmix(a)) << 64) | u128::from(b)
}

fn splitmix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::{vec, vec::Vec};

    #[test]
    fn long_sets_get_fingerprints_and_short_ones_exact_keys() {
        let long: Vec<u32> = (0..20).collect();
        assert!(!key_is_exact(&long) && set_key(&long) >> 127 == 1);
        assert!(key_is_exact(&[1, 5, 4095]) && set_key(&[1, 5, 4095]) >> 127 == 0);
        assert!(!key_is_exact(&[4096]));
    }

    #[test]
    fn keys_tell_sets_apart() {
        let sets: Vec<Vec<u32>> = vec![
            vec![0, 1, 2, 3, 4],
            vec![0, 1, 2, 3, 5],
            vec![1, 2, 3, 4, 5],
            vec![0, 1, 2, 3, 4, 5],
            vec![],
        ];
        for (i, a) in sets.iter().enumerate() {
            for b in &sets[i + 1..] {
                assert_ne!(set_key(a), set_key(b));
            }
        }
        assert_eq!(set_key(&[3, 9]), set_key(&[3, 9]));
    }

    #[test]
    fn wide_and_portable_scans_agree_bit_for_bit() {
        let w: Vec<Vec6> = (0..37)
            .map(|k| core::array::from_fn(|i| ((k * 5 + i * 3) % 11) as f64 * 0.37 - 1.5))
            .collect();
        let cols = Columns::new(&w);
        let v = [0.3, -1.0, 2.0, 0.5, -0.25, 1.5];
        let slack: Vec<f64> = (0..37).map(|k| ((k * 7) % 5) as f64 * 0.1).collect();
        let weight = vec![1.0; 37];
        let mut rate = vec![0.0; 37];
        let (t, at) = cols.ratio_test(&v, &slack, &weight, 1e-10, &mut rate);
        assert_eq!(slack[at].max(0.0) / rate[at], t);
        let mut portable_rate = vec![0.0; 37];
        dots_portable(&cols.c, &v.map(|x| -x), &mut portable_rate);
        assert_eq!(rate, portable_rate);
        assert_eq!(min_step_portable(&rate, &slack, &weight, 1e-10), (t, at));
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let norms: Vec<f64> = w.iter().map(crate::linalg::norm6).collect();
        // Relative tolerances below the absolute one: the scan without them agrees.
        let (mut c, mut d) = (Vec::new(), Vec::new());
        let abs = tight_abs_portable(&slack, &rate, t, 1e-9, &mut c);
        assert_eq!(
            tight_portable(&slack, &rate, t, 1e-9, &norms, 1e-12, &mut d),
            abs
        );
        assert_eq!(c, d);
        let wide = cols.tight(&slack, &rate, t, 1e-9, &norms, 1e-6, &mut a);
        assert_eq!(
            tight_portable(&slack, &rate, t, 1e-9, &norms, 1e-6, &mut b),
            wide
        );
        assert_eq!(a, b);
        assert!(!a.is_empty());
    }

    #[test]
    fn column_dots_equal_dot6() {
        let w: Vec<Vec6> = (0..9)
            .map(|k| core::array::from_fn(|i| ((k * 5 + i * 3) % 7) as f64 - 2.5))
            .collect();
        let v = [0.3, -1.0, 2.0, 0.5, -0.25, 1.5];
        let mut out = vec![0.0; 9];
        Columns::new(&w).dots(&v, &mut out);
        for (o, wk) in out.iter().zip(&w) {
            assert_eq!(*o, crate::linalg::dot6(&v, wk));
        }
    }
}
