//! The `f64` functions that `core` lacks (`sqrt`, `sin`, `cos`, `atan2`, `ln`, ...), from
//! libm, as methods with the standard library's names, so that the formulas read as they
//! would with `std`. With the `std` feature, the standard library's own `f64` methods are
//! linked and take precedence (inherent methods come before a trait's), so the std crate
//! computes exactly as before; without it, libm's `sqrt` is correctly rounded as the
//! system's is, and the others may differ from the system's in the last bit.

/// The standard library's `f64` methods that `core` does not have.
pub trait Real: Sized {
    /// The square root.
    fn sqrt(self) -> f64;
    /// The sine (radians).
    fn sin(self) -> f64;
    /// The cosine (radians).
    fn cos(self) -> f64;
    /// `(sin, cos)`.
    fn sin_cos(self) -> (f64, f64);
    /// The four-quadrant arctangent of `self / x`.
    fn atan2(self, x: f64) -> f64;
    /// `sqrt(self² + y²)` without undue overflow.
    fn hypot(self, y: f64) -> f64;
    /// The nearest integer, halves away from zero.
    fn round(self) -> f64;
    /// The largest integer not above.
    fn floor(self) -> f64;
    /// `self^y`.
    fn powf(self, y: f64) -> f64;
    /// `self^n` by repeated squaring, as the standard library computes it.
    fn powi(self, n: i32) -> f64;
    /// The natural logarithm.
    fn ln(self) -> f64;
    /// `e^self`.
    fn exp(self) -> f64;
    /// The base-2 logarithm.
    fn log2(self) -> f64;
}

impl Real for f64 {
    #[inline]
    fn sqrt(self) -> f64 {
        libm::sqrt(self)
    }
    #[inline]
    fn sin(self) -> f64 {
        libm::sin(self)
    }
    #[inline]
    fn cos(self) -> f64 {
        libm::cos(self)
    }
    #[inline]
    fn sin_cos(self) -> (f64, f64) {
        libm::sincos(self)
    }
    #[inline]
    fn atan2(self, x: f64) -> f64 {
        libm::atan2(self, x)
    }
    #[inline]
    fn hypot(self, y: f64) -> f64 {
        libm::hypot(self, y)
    }
    #[inline]
    fn round(self) -> f64 {
        libm::round(self)
    }
    #[inline]
    fn floor(self) -> f64 {
        libm::floor(self)
    }
    #[inline]
    fn powf(self, y: f64) -> f64 {
        libm::pow(self, y)
    }
    #[inline]
    fn powi(self, n: i32) -> f64 {
        // compiler-rt's `__powidf2`, which `f64::powi` calls: the same products in the
        // same order.
        let mut a = self;
        let mut b = n;
        let mut r = 1.0;
        loop {
            if b & 1 != 0 {
                r *= a;
            }
            b /= 2;
            if b == 0 {
                break;
            }
            a *= a;
        }
        if n < 0 { 1.0 / r } else { r }
    }
    #[inline]
    fn ln(self) -> f64 {
        libm::log(self)
    }
    #[inline]
    fn exp(self) -> f64 {
        libm::exp(self)
    }
    #[inline]
    fn log2(self) -> f64 {
        libm::log2(self)
    }
}
