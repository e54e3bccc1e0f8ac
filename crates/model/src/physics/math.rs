//! The elementary functions of the plant's and the controllers' step paths,
//! computed in Rust (the `libm` crate, a port of musl's C library) instead
//! of the platform's C maths library. Rust's `f64::sin`, `atan2`, `exp`,
//! `powf`, `hypot` and `tanh` call the C library of the target: glibc on
//! Linux, mingw's on Windows, whose x87 `sin`, `cos` and `atan2` gave a
//! different closed loop (2.8e-12 V in u over 10 s) and even depend on the
//! host's x87 precision setting. The same Rust code compiles to the same
//! IEEE operations on every target (rustc does not fuse multiply-adds), so
//! linux64, win64 and aarch64-linux give the same bits
//! (tests/cross_platform.rs, docs/fmi.md section "Platforms").
//!
//! The test `fmu_libraries_import_no_c_maths` fails if an FMU library links
//! one of the C functions again. [`sqrt`] is `f64::sqrt` with std (one
//! correctly rounded instruction on every host) and libm's correctly
//! rounded software square root without it (core has no `f64::sqrt`): the
//! same bits either way.

/// The square root, correctly rounded.
#[inline]
pub fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "std")]
    return x.sqrt();
    #[cfg(not(feature = "std"))]
    return libm::sqrt(x);
}

/// sin x.
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// cos x.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// (sin x, cos x) with one argument reduction.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// The angle of (x, y), `y.atan2(x)`'s argument order.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// sqrt(x^2 + y^2) without overflow or underflow.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// e^x.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// tanh x.
#[inline]
pub fn tanh(x: f64) -> f64 {
    libm::tanh(x)
}

/// x^y.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// `x.rem_euclid(y)` (std's formula) on libm's `fmod`: f64 `%` calls the
/// C library's (msvcrt's on Windows).
#[inline]
pub fn rem_euclid(x: f64, y: f64) -> f64 {
    let r = libm::fmod(x, y);
    if r < 0.0 {
        r + y.abs()
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Within an ulp or two of the platform's functions (a wrong wrapper,
    /// e.g. swapped atan2 arguments, fails).
    #[test]
    fn agree_with_the_platform_to_rounding() {
        let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1e-300);
        let mut x = 0.37f64;
        for n in 0..20_000 {
            x = (x * 997.0 + 0.123).fract();
            let v = (x - 0.5) * [2.0, 20.0, 700.0][n % 3];
            let w = (0.5 - x) * 3.0 + 0.1;
            assert!(
                close(sin(v), v.sin()) || (sin(v) - v.sin()).abs() < 1e-16,
                "sin {v}"
            );
            assert!(
                close(cos(v), v.cos()) || (cos(v) - v.cos()).abs() < 1e-16,
                "cos {v}"
            );
            assert_eq!(sin_cos(v), (sin(v), cos(v)));
            assert!(close(atan2(v, w), v.atan2(w)), "atan2 {v} {w}");
            assert!(close(hypot(v, w), v.hypot(w)), "hypot {v} {w}");
            assert!(close(exp(v), v.exp()), "exp {v}");
            assert!(close(tanh(v / 100.0), (v / 100.0).tanh()), "tanh {v}");
            assert!(
                close(powf(w.abs(), v / 100.0), w.abs().powf(v / 100.0)),
                "pow {w} {v}"
            );
        }
    }
}
