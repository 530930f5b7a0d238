//! The one place where lob-core does float maths.
//!
//! Every transcendental function used by the crate goes through here, so the `std` and
//! `libm` builds differ in exactly one module. With `std` the platform functions are used;
//! without it, [`libm`](https://docs.rs/libm).

/// π.
pub const PI: f64 = core::f64::consts::PI;
/// 2π.
pub const TAU: f64 = core::f64::consts::TAU;
/// π/2.
pub const FRAC_PI_2: f64 = core::f64::consts::FRAC_PI_2;

macro_rules! float_fn {
    ($(#[$doc:meta])* $name:ident ( $($arg:ident),* ) => $std:ident, $libm:ident) => {
        $(#[$doc])*
        #[inline]
        #[must_use]
        pub fn $name($($arg: f64),*) -> f64 {
            #[cfg(feature = "std")]
            {
                float_fn!(@std $std $($arg),*)
            }
            #[cfg(not(feature = "std"))]
            {
                libm::$libm($($arg),*)
            }
        }
    };
    (@std $std:ident $first:ident $(, $rest:ident)*) => { $first.$std($($rest),*) };
}

float_fn!(/// Sine of `x` (radians).
    sin(x) => sin, sin);
float_fn!(/// Cosine of `x` (radians).
    cos(x) => cos, cos);
float_fn!(/// Tangent of `x` (radians).
    tan(x) => tan, tan);
float_fn!(/// Arc sine, radians.
    asin(x) => asin, asin);
float_fn!(/// Arc cosine, radians.
    acos(x) => acos, acos);
float_fn!(/// Arc tangent, radians.
    atan(x) => atan, atan);
float_fn!(/// Four-quadrant arc tangent of `y / x`, radians in (−π, π].
    atan2(y, x) => atan2, atan2);
float_fn!(/// Square root.
    sqrt(x) => sqrt, sqrt);
float_fn!(/// √(x² + y²) without undue overflow.
    hypot(x, y) => hypot, hypot);
float_fn!(/// Natural logarithm.
    ln(x) => ln, log);
float_fn!(/// eˣ.
    exp(x) => exp, exp);
float_fn!(/// Largest integer ≤ `x`.
    floor(x) => floor, floor);
float_fn!(/// Smallest integer ≥ `x`.
    ceil(x) => ceil, ceil);
float_fn!(/// Nearest integer, ties away from zero.
    round(x) => round, round);
float_fn!(/// `x` raised to the power `y`.
    powf(x, y) => powf, pow);

/// Sine and cosine of `x` together.
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    (sin(x), cos(x))
}

/// Absolute value.
#[inline]
#[must_use]
pub fn abs(x: f64) -> f64 {
    f64::abs(x)
}

/// Euclidean remainder: `x mod m` in `[0, m)` for `m > 0`.
#[inline]
#[must_use]
pub fn rem_euclid(x: f64, m: f64) -> f64 {
    let r = x - m * floor(x / m);
    // Guard the rounding case r == m.
    if r >= m {
        0.0
    } else {
        r
    }
}

/// The error function erf(x) (always from libm: the standard library has none).
#[inline]
#[must_use]
pub fn erf(x: f64) -> f64 {
    libm::erf(x)
}

/// Bit-reproducible functions: always the pure-Rust libm, whatever the build, so that
/// seeded simulations give the same numbers on every platform (x86, ARM, a microcontroller,
/// Python). Use these only where reproducibility matters more than speed.
pub mod portable {
    /// Natural logarithm (libm, bit-reproducible).
    #[inline]
    #[must_use]
    pub fn ln(x: f64) -> f64 {
        libm::log(x)
    }

    /// Sine (libm, bit-reproducible).
    #[inline]
    #[must_use]
    pub fn sin(x: f64) -> f64 {
        libm::sin(x)
    }

    /// Square root (IEEE correctly rounded everywhere; libm for uniformity).
    #[inline]
    #[must_use]
    pub fn sqrt(x: f64) -> f64 {
        libm::sqrt(x)
    }

    /// Cosine (libm, bit-reproducible).
    #[inline]
    #[must_use]
    pub fn cos(x: f64) -> f64 {
        libm::cos(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erf_matches_reference_values() {
        assert!((erf(0.5) - 0.520_499_877_813_046_5).abs() < 1e-14);
        assert!((erf(3.0 / core::f64::consts::SQRT_2) - 0.997_300_203_936_739_8).abs() < 1e-14);
        assert!((erf(-3.0) + 0.999_977_909_503_001_4).abs() < 1e-14);
    }

    #[test]
    fn rem_euclid_is_in_range() {
        assert!((rem_euclid(-0.5, TAU) - (TAU - 0.5)).abs() < 1e-15);
        assert_eq!(rem_euclid(TAU, TAU), 0.0);
    }
}
