//! Fixed-size 6-vectors and 6×6 matrices: the arithmetic of wrench space.
//!
//! Everything here works on plain arrays so that the online path can use it without
//! allocation; matrices are row-major (`m[row][col]`).
#[cfg_attr(feature = "std", allow(unused_imports))] // std's own `f64` methods, when linked
use crate::math::Real;

/// A wrench, or a point of the polar polytope: `[fx, fy, fz, tx, ty, tz]`.
pub type Vec6 = [f64; 6];
/// A 6×6 matrix, row-major.
pub type Mat6 = [[f64; 6]; 6];

/// Inner product `a·b`.
#[inline(always)]
pub fn dot6(a: &Vec6, b: &Vec6) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5]
}

/// Matrix–vector product `m v`.
#[inline(always)]
pub fn mat_vec6(m: &Mat6, v: &Vec6) -> Vec6 {
    [
        dot6(&m[0], v),
        dot6(&m[1], v),
        dot6(&m[2], v),
        dot6(&m[3], v),
        dot6(&m[4], v),
        dot6(&m[5], v),
    ]
}

/// Transposed product `mᵀ v`.
pub fn mat_t_vec6(m: &Mat6, v: &Vec6) -> Vec6 {
    let mut out = [0.0; 6];
    for (row, &vi) in m.iter().zip(v) {
        for (o, &mij) in out.iter_mut().zip(row) {
            *o += mij * vi;
        }
    }
    out
}

/// Defines `fn $name` that runs `$body` (an `#[inline(always)]` function) compiled for
/// AVX2 when the CPU has it (detected at run time with the `std` feature), and portably
/// otherwise: the one way this crate dispatches to
/// SIMD. No operation is fused, so both give the same result bit for bit; only the
/// offline phase uses these.
macro_rules! wide {
    ($(#[$doc:meta])* $vis:vis $name:ident / $avx2:ident => $body:ident ($($arg:ident: $ty:ty),*) -> $ret:ty) => {
        $(#[$doc])*
        #[inline]
        $vis fn $name($($arg: $ty),*) -> $ret {
            #[cfg(all(feature = "std", target_arch = "x86_64"))]
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU reports AVX2.
                return unsafe { $avx2($($arg),*) };
            }
            $body($($arg),*)
        }

        #[cfg(all(feature = "std", target_arch = "x86_64"))]
        #[target_feature(enable = "avx2")]
        fn $avx2($($arg: $ty),*) -> $ret {
            $body($($arg),*)
        }
    };
}

#[allow(unused_imports)]
pub(crate) use wide;

wide! {
    /// Matrix product `a b`.
    pub mat_mul6 / mat_mul6_avx2 => mat_mul6_portable(a: &Mat6, b: &Mat6) -> Mat6
}

#[inline(always)]
fn mat_mul6_portable(a: &Mat6, b: &Mat6) -> Mat6 {
    let mut out = [[0.0; 6]; 6];
    for (orow, arow) in out.iter_mut().zip(a) {
        for (&aik, brow) in arow.iter().zip(b) {
            for (o, &bkj) in orow.iter_mut().zip(brow) {
                *o += aik * bkj;
            }
        }
    }
    out
}

/// Euclidean norm.
pub fn norm6(a: &Vec6) -> f64 {
    dot6(a, a).sqrt()
}

/// The matrix whose columns are the given vectors.
#[inline]
pub fn from_columns(cols: &[Vec6; 6]) -> Mat6 {
    let mut m = [[0.0; 6]; 6];
    for (j, c) in cols.iter().enumerate() {
        for (i, &x) in c.iter().enumerate() {
            m[i][j] = x;
        }
    }
    m
}

wide! {
    /// Inverse by Gauss–Jordan elimination with partial pivoting.
    ///
    /// Returns `None` when the matrix is singular to working precision: a pivot smaller
    /// than `rel_tol` times the largest entry of its column before elimination. Columns
    /// are the natural scale here (each is a wrench), so the test is scale-aware per
    /// column.
    pub invert6 / invert6_avx2 => invert6_portable(m: &Mat6, rel_tol: f64) -> Option<Mat6>
}

#[inline(always)]
fn invert6_portable(m: &Mat6, rel_tol: f64) -> Option<Mat6> {
    let mut col_scale = [0.0f64; 6];
    for row in m {
        for (s, &x) in col_scale.iter_mut().zip(row) {
            *s = s.max(x.abs());
        }
    }
    // Augmented rows [A | I], eliminated in place.
    let mut a = [[0.0f64; 12]; 6];
    for (i, (ai, mi)) in a.iter_mut().zip(m).enumerate() {
        ai[..6].copy_from_slice(mi);
        ai[6 + i] = 1.0;
    }
    for col in 0..6 {
        let mut piv = col;
        let mut best = a[col][col].abs();
        for (r, row) in a.iter().enumerate().skip(col + 1) {
            if row[col].abs() > best {
                best = row[col].abs();
                piv = r;
            }
        }
        let nonsingular = best > rel_tol * col_scale[col] && best.is_finite();
        if !nonsingular {
            return None;
        }
        a.swap(col, piv);
        let p = 1.0 / a[col][col];
        let mut pivot_row = a[col];
        for x in pivot_row.iter_mut() {
            *x *= p;
        }
        a[col] = pivot_row;
        for (r, row) in a.iter_mut().enumerate() {
            if r != col {
                let f = row[col];
                for (x, &y) in row.iter_mut().zip(&pivot_row) {
                    *x -= f * y;
                }
            }
        }
    }
    let mut inv = [[0.0; 6]; 6];
    for (ir, ar) in inv.iter_mut().zip(&a) {
        ir.copy_from_slice(&ar[6..]);
    }
    Some(inv)
}

wide! {
    /// The inverse after replacing column `slot` of `M` by a vector whose coordinates in the
    /// old basis are `alpha = M^{-1} v` (a simplex pivot, in product form): with
    /// `M' = M + (v − M e_slot) e_slotᵀ`, `M'^{-1} = E^{-1} M^{-1}` where row `slot` of the
    /// result is `row_slot / α_slot` and every other row `i` is `row_i − α_i row'_slot`.
    /// The caller ensures `alpha[slot]` is not small.
    pub pivot_inverse / pivot_inverse_avx2 => pivot_inverse_portable(inv: &Mat6, alpha: &Vec6, slot: usize) -> Mat6
}

#[inline(always)]
fn pivot_inverse_portable(inv: &Mat6, alpha: &Vec6, slot: usize) -> Mat6 {
    let mut out = *inv;
    let p = 1.0 / alpha[slot];
    let pivot_row = inv[slot].map(|x| x * p);
    for (i, row) in out.iter_mut().enumerate() {
        if i == slot {
            *row = pivot_row;
        } else {
            let a = alpha[i];
            for (x, &y) in row.iter_mut().zip(&pivot_row) {
                *x -= a * y;
            }
        }
    }
    out
}

/// Cross product in R³.
#[inline(always)]
pub fn cross3(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Inner product in R³.
#[inline(always)]
pub fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Euclidean norm in R³.
#[inline(always)]
pub fn norm3(a: &[f64; 3]) -> f64 {
    dot3(a, a).sqrt()
}

/// `a` scaled to unit length (the caller guarantees it is not zero).
pub fn normalize3(a: &[f64; 3]) -> [f64; 3] {
    let n = norm3(a);
    [a[0] / n, a[1] / n, a[2] / n]
}

/// `a` divided by its largest component's magnitude, so that the largest is ±1 exactly:
/// the same direction, and squares that neither overflow nor underflow. `None` when `a`
/// is zero or not finite.
pub fn scale_to_unit_max(a: &[f64; 3]) -> Option<[f64; 3]> {
    let m = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m > 0.0 && a.iter().all(|x| x.is_finite()) {
        Some(a.map(|x| x / m))
    } else {
        None
    }
}

/// `a` scaled to unit length without overflow or underflow, for any finite nonzero `a`
/// (including components near `f64::MAX` or subnormal ones): divided first by its largest
/// component's magnitude, then by the norm of the result, which lies in `[1, √3]`.
/// `None` when `a` is zero or not finite.
pub fn normalize3_safe(a: &[f64; 3]) -> Option<[f64; 3]> {
    scale_to_unit_max(a).map(|s| normalize3(&s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_times_matrix_is_identity() {
        let m: Mat6 = [
            [4.0, 1.0, 0.5, 0.0, 0.2, 0.1],
            [1.0, 3.0, 0.0, 0.4, 0.0, 0.3],
            [0.5, 0.0, 5.0, 0.1, 0.7, 0.0],
            [0.0, 0.4, 0.1, 2.0, 0.0, 0.9],
            [0.2, 0.0, 0.7, 0.0, 6.0, 0.2],
            [0.1, 0.3, 0.0, 0.9, 0.2, 1.5],
        ];
        let inv = invert6(&m, 1e-12).unwrap();
        let id = mat_mul6(&m, &inv);
        for (i, row) in id.iter().enumerate() {
            for (j, &x) in row.iter().enumerate() {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((x - want).abs() < 1e-13, "{i},{j}: {x}");
            }
        }
    }

    #[test]
    fn singular_matrix_is_refused() {
        let mut m = [[0.0; 6]; 6];
        for (i, row) in m.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        // Column 5 equals column 0 plus column 1.
        for row in m.iter_mut() {
            row[5] = row[0] + row[1];
        }
        assert!(invert6(&m, 1e-12).is_none());
    }

    #[test]
    fn pivot_update_equals_the_inverse_of_the_new_matrix() {
        let mut m: Mat6 = [[0.0; 6]; 6];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = ((i * 7 + j * 3) % 11) as f64 - 5.0 + if i == j { 9.0 } else { 0.0 };
            }
        }
        let inv = invert6(&m, 1e-12).unwrap();
        let v = [1.0, -2.0, 0.5, 3.0, 0.25, -1.5];
        let alpha = mat_vec6(&inv, &v);
        let slot = 2;
        let mut m2 = m;
        for (row, &x) in m2.iter_mut().zip(&v) {
            row[slot] = x;
        }
        let want = invert6(&m2, 1e-12).unwrap();
        let got = pivot_inverse(&inv, &alpha, slot);
        for (a, b) in got.iter().flatten().zip(want.iter().flatten()) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
    }

    #[test]
    fn safe_normalisation_takes_any_finite_nonzero_vector() {
        for (v, want) in [
            ([0.0, 0.0, 1e308], [0.0, 0.0, 1.0]),
            ([0.0, -f64::MAX, 0.0], [0.0, -1.0, 0.0]),
            ([5e-324, 0.0, 0.0], [1.0, 0.0, 0.0]),
            ([0.0, 0.0, -1e-320], [0.0, 0.0, -1.0]),
        ] {
            assert_eq!(normalize3_safe(&v), Some(want), "{v:?}");
        }
        let big = normalize3_safe(&[1e308, 1e308, 0.0]).unwrap();
        assert!(
            (big[0] - core::f64::consts::FRAC_1_SQRT_2).abs() <= 2e-16,
            "{big:?}"
        );
        let tiny = normalize3_safe(&[3e-310, 4e-310, 0.0]).unwrap();
        assert!(
            (tiny[0] - 0.6).abs() < 1e-12 && (norm3(&tiny) - 1.0).abs() < 1e-15,
            "{tiny:?}"
        );
        assert_eq!(normalize3_safe(&[0.0; 3]), None);
        assert_eq!(normalize3_safe(&[f64::INFINITY, 0.0, 0.0]), None);
        assert_eq!(normalize3_safe(&[f64::NAN, 1.0, 0.0]), None);
    }

    #[test]
    fn cross_product_follows_right_hand_rule() {
        assert_eq!(cross3(&[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]);
        assert_eq!(mat_t_vec6(&[[1.0; 6]; 6], &[1.0; 6]), [6.0; 6]);
    }
}
