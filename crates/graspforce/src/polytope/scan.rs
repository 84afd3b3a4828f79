//! Scans over every wrench: the wrenches stored coordinate by coordinate, so that `K`
//! inner products are six vector multiply-adds, and fingerprints of index sets.

use crate::linalg::Vec6;

/// The wrenches, coordinate-major.
pub(super) struct Columns {
    c: [Vec<f64>; 6],
}

impl Columns {
    pub(super) fn new(w: &[Vec6]) -> Columns {
        Columns {
            c: std::array::from_fn(|i| w.iter().map(|wk| wk[i]).collect()),
        }
    }

    /// `out[k] = v·w_k`, summed in the same order as [`crate::linalg::dot6`].
    pub(super) fn dots(&self, v: &Vec6, out: &mut [f64]) {
        let n = out.len();
        let [c0, c1, c2, c3, c4, c5] = &self.c;
        let (c0, c1, c2, c3, c4, c5) = (&c0[..n], &c1[..n], &c2[..n], &c3[..n], &c4[..n], &c5[..n]);
        for k in 0..n {
            out[k] = c0[k] * v[0]
                + c1[k] * v[1]
                + c2[k] * v[2]
                + c3[k] * v[3]
                + c4[k] * v[4]
                + c5[k] * v[5];
        }
    }
}

impl Columns {
    /// The ratio test along an edge `d = −row`: stores the rates `r_k = w_k·d` in `rate`
    /// and returns the step `min s_k / r_k` over wrenches that block, those with
    /// `r_k weight_k > threshold` (`weight` is 0 for wrenches already tight), or infinity
    /// when none does.
    pub(super) fn ratio_test(
        &self,
        row: &Vec6,
        slack: &[f64],
        weight: &[f64],
        threshold: f64,
        rate: &mut [f64],
    ) -> f64 {
        self.dots(&row.map(|x| -x), rate);
        let n = rate.len();
        let (slack, weight) = (&slack[..n], &weight[..n]);
        // Four running minima, written as selects so that the loop vectorizes.
        let mut lanes = [f64::INFINITY; 4];
        let chunks = rate
            .chunks_exact(4)
            .zip(slack.chunks_exact(4))
            .zip(weight.chunks_exact(4));
        for ((r4, s4), w4) in chunks {
            for i in 0..4 {
                let s = if s4[i] > 0.0 { s4[i] } else { 0.0 };
                let t = if r4[i] * w4[i] > threshold {
                    s / r4[i]
                } else {
                    f64::INFINITY
                };
                lanes[i] = if t < lanes[i] { t } else { lanes[i] };
            }
        }
        let tail = n - n % 4;
        for k in tail..n {
            if rate[k] * weight[k] > threshold {
                lanes[0] = lanes[0].min(slack[k].max(0.0) / rate[k]);
            }
        }
        lanes.iter().copied().fold(f64::INFINITY, f64::min)
    }
}

/// A 128-bit fingerprint of a sorted set of indices (two independent 64-bit mixes), used
/// as a hash-map key in place of the set itself.
pub(super) fn set_key(items: &[u32]) -> u128 {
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
    fn column_dots_equal_dot6() {
        let w: Vec<Vec6> = (0..9)
            .map(|k| std::array::from_fn(|i| ((k * 5 + i * 3) % 7) as f64 - 2.5))
            .collect();
        let v = [0.3, -1.0, 2.0, 0.5, -0.25, 1.5];
        let mut out = vec![0.0; 9];
        Columns::new(&w).dots(&v, &mut out);
        for (o, wk) in out.iter().zip(&w) {
            assert_eq!(*o, crate::linalg::dot6(&v, wk));
        }
    }
}
