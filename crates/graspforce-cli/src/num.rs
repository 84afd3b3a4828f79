//! Numbers as the outputs print them: the shortest form that reads back exactly.

use std::fmt::{self, Write as _};

/// An `f64` printed in the shortest form that reads back to the same number: plain
/// (`0.005`, `-20`) between 1e-4 and 1e16, with an exponent (`1.0622117761303837e-33`,
/// `1e308`) outside.
#[derive(Clone, Copy)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if self.0 == 0.0 || !a.is_finite() || (1e-4..1e16).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

impl Num {
    /// Appends the number to `out` exactly as [`Display`](fmt::Display) writes it, several
    /// times faster (a row of `solve` is mostly numbers): the shortest digits come from the
    /// Żmij algorithm (the `zmij` crate), the same digits as the standard library's.
    ///
    /// Żmij lays them out as `{}` and `{:e}` do here, with three exceptions: an integer gets
    /// `.0` (`20.0`), a number from 1e-5 up to 1e-4 is written plain (`0.000099`, where
    /// `{:e}` writes `9.9e-5`), and a positive exponent has its sign (`1e+16`). Żmij writes
    /// the exponent form outside 1e-5 .. 1e16, as `{:e}` does here.
    #[inline]
    pub fn push_to(self, out: &mut String) {
        let x = self.0;
        let a = x.abs();
        if (1e-4..1e16).contains(&a) && !may_tie(x) {
            let mut buffer = zmij::Buffer::new();
            let text = buffer.format_finite(x);
            out.push_str(text.strip_suffix(".0").unwrap_or(text));
            return;
        }
        if x == 0.0 {
            out.push_str(if x.is_sign_negative() { "-0" } else { "0" });
            return;
        }
        if !x.is_finite() || may_tie(x) {
            let _ = write!(out, "{self}");
            return;
        }
        let mut buffer = zmij::Buffer::new();
        let text = buffer.format_finite(x);
        if let Some(digits) = text.trim_start_matches('-').strip_prefix("0.0000") {
            // |x| = 0.0000DIGITS, DIGITS without a leading zero (Żmij's exponent form starts
            // below 1e-5): `D.IGITSe-5`.
            if x < 0.0 {
                out.push('-');
            }
            let (first, rest) = digits.split_at(1);
            out.push_str(first);
            if !rest.is_empty() {
                out.push('.');
                out.push_str(rest);
            }
            out.push_str("e-5");
        } else if let Some((mantissa, exponent)) = text.split_once("e+") {
            out.push_str(mantissa);
            out.push('e');
            out.push_str(exponent);
        } else {
            out.push_str(text);
        }
    }
}

/// True when the shortest digits of `x` may be a tie between two (1 + 2^-17 is
/// 1.00000762939453125, between 1.0000076293945312 and ...313 at the same distance): Żmij
/// (as Ryu) then takes the even one, the standard library the larger, so such a number is
/// left to the standard library.
///
/// A tie needs the exact decimal value of `x` to have one digit more than the shortest
/// form, at most 18, and that digit to be 5. With `x = M 2^-K`, `M` odd, the exact value
/// is `M 5^K 10^-K`: not an integer (`K >= 1`; an integer's candidates are farther apart
/// than its half ulp), with more than `0.69 K` digits, so `K <= 25`. Random low bits give
/// `K` near 52 less the binary exponent: the standard library writes few numbers.
fn may_tie(x: f64) -> bool {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        // Subnormal: K is over 1000.
        return false;
    }
    let significand = (bits & ((1 << 52) - 1)) | (1 << 52);
    // x = significand 2^(biased - 1075).
    let k = 1075 - biased - significand.trailing_zeros() as i32;
    (1..=25).contains(&k)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pushed(x: f64) -> String {
        let mut s = String::new();
        Num(x).push_to(&mut s);
        s
    }

    #[test]
    fn numbers_read_back_exactly_in_short_form() {
        for x in [
            0.0,
            -0.0,
            0.005,
            -20.0,
            1.0622117761303837e-33,
            1e308,
            -1e-300,
            f64::MIN_POSITIVE,
            5e-324,
            123456789.123,
            1e16,
            9.999999999999998e15,
            1e-4,
            9.9e-5,
        ] {
            let s = Num(x).to_string();
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
            assert!(s.len() <= 24, "{s}");
        }
        assert_eq!(
            Num(1.0622117761303837e-33).to_string(),
            "1.0622117761303837e-33"
        );
        assert_eq!(Num(1e308).to_string(), "1e308");
        assert_eq!(Num(0.005).to_string(), "0.005");
        assert_eq!(Num(-20.0).to_string(), "-20");
    }

    /// The fast path against the formatter of the standard library: on the numbers at and
    /// beside every power of ten, on special values, on dyadic numbers near the ties, on
    /// random bit patterns (every exponent) and on random numbers of the size of forces.
    #[test]
    fn pushed_numbers_are_the_displayed_ones() {
        let check = |x: f64| {
            assert_eq!(pushed(x), Num(x).to_string(), "{x:e} ({:#x})", x.to_bits());
        };
        for x in [
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
        ] {
            check(x);
        }
        for x in [
            f64::MIN_POSITIVE,
            5e-324,
            1.5,
            20.0,
            123456789.123,
            0.1,
            0.3,
        ] {
            check(x);
            check(-x);
        }
        for e in -323..=308 {
            let p: f64 = format!("1e{e}").parse().unwrap();
            for x in [
                p,
                f64::from_bits(p.to_bits() + 1),
                f64::from_bits(p.to_bits() - 1),
            ] {
                check(x);
                check(-x);
                check(x * 1.5);
                check(x * 7.25);
            }
        }
        // xorshift64*: reproducible without a generator crate.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            state.wrapping_mul(0x2545_f491_4f6c_dd1d)
        };
        // Dyadic numbers with K fractional bits: those that may be ties (K <= 25) and, from
        // K = 26 on, numbers whose digits come from Żmij although they are short and exact.
        for k in 1..=60 {
            for bits in [1, 2, 8, 20, 30, 40, 53] {
                for _ in 0..200 {
                    let m = (next() >> (64 - bits)) | 1;
                    let x = m as f64 / 2f64.powi(k);
                    check(x);
                    check(-x);
                }
            }
        }
        check(1.0 + 2f64.powi(-17));
        check(1.5e15 + 0.25);
        for _ in 0..300_000 {
            check(f64::from_bits(next()));
            // Numbers of the size of those that may be ties.
            let mantissa = next() >> 12;
            for exponent in [1023 + 40, 1023 + 43, 1023 + 54, 1023 + 56] {
                check(f64::from_bits((exponent << 52) | mantissa));
            }
            let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
            check((u - 0.5) * 40.0);
            check(u * 1e-3);
        }
    }
}
