//! `sin_cos` for the controllers' updates. Rust's `f64::sin_cos` is two
//! libm calls (glibc's `sincos`, about 115 instructions per argument); a
//! controller update needs four (the reference path and the three joint
//! angles of the Jacobian). [`sin_cos`] here costs about half: one
//! reduction modulo pi/2 shared by both results, then the Taylor kernels on
//! [-pi/4, pi/4] (docs/performance.md, section 3).
//!
//! Accuracy: the reduction uses pi/2 as a 33-bit head (so `k p1` is exact
//! for |k| < 2^20) plus a 53-bit tail, which leaves an error in the reduced
//! argument below 1e-20 for |x| < [`FAST_LIMIT`]; the kernels are summed to
//! the x^17 (sin) and x^18 (cos) terms, whose truncation error is below
//! 1e-19 on [-pi/4, pi/4]. What remains is rounding in Horner's scheme: the
//! test `sin_cos_is_within_rounding_of_libm` finds an absolute difference
//! from libm of at most 2.3e-16 over 10^6 arguments. Absolute, not
//! relative: next to multiples of pi the sine is tiny and its last bits
//! differ, which does not matter where it multiplies a length or an
//! amplitude. Outside the range, and for NaN and infinities, libm.

/// Arguments at most this large (in magnitude) take the fast path:
/// `2^20 pi / 2`, where `k p1` stops being exact.
pub const FAST_LIMIT: f64 = 1_647_099.0;

/// pi/2 to 33 significant bits, and the rest of pi/2 rounded to a double
/// (their sum is pi/2 to 3.5e-27).
const PIO2_HEAD: f64 = 1.570_796_326_734_125_6; // 0x1.921fb544p+0
const PIO2_TAIL: f64 = 6.077_100_506_506_192e-11; // 0x1.0b4611a626331p-34
const TWO_OVER_PI: f64 = core::f64::consts::FRAC_2_PI;
/// `1.5 2^52`: adding and subtracting it rounds to the nearest integer
/// (|t| < 2^51), and the low bits of the sum are that integer mod 4.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

/// `(-1)^n / (2n+1)!` for n = 1..=8 and `(-1)^n / (2n)!` for n = 1..=9.
const SIN_TAYLOR: [f64; 8] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
    1.0 / 355_687_428_096_000.0,
];
const COS_TAYLOR: [f64; 9] = [
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
    -1.0 / 6_402_373_705_728_000.0,
];

/// `(sin x, cos x)`; see the module documentation for its accuracy. Not
/// inlined: inlined four times it made the callers' code larger and the
/// baseline's update slower by more than the call costs (callgrind).
#[inline(never)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // Written so that NaN also takes libm.
    let fast = x.abs() <= FAST_LIMIT;
    if !fast {
        return super::math::sin_cos(x);
    }
    let (sin_r, cos_r, quadrant) = reduced(x);
    match quadrant {
        0 => (sin_r, cos_r),
        1 => (cos_r, -sin_r),
        2 => (-sin_r, -cos_r),
        _ => (-cos_r, sin_r),
    }
}

/// [`sin_cos`] of several angles side by side: the same arithmetic lane by
/// lane (the quadrant applied by selects and sign-bit flips instead of a
/// match), so the compiler computes two lanes per instruction and the
/// results are the scalar function's bits (unit test). The plant's RHS
/// needs q2 and q3, the forward kinematics and the controllers' Jacobian
/// three angles. A lane outside the fast range (or NaN) sends all lanes
/// through the scalar function.
#[inline]
pub fn sin_cos_lanes<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let mut sin = [0.0; N];
    let mut cos = [0.0; N];
    if x.iter().any(|v| v.is_nan() || v.abs() > FAST_LIMIT) {
        for i in 0..N {
            (sin[i], cos[i]) = sin_cos(x[i]);
        }
        return (sin, cos);
    }
    for i in 0..N {
        let (sin_r, cos_r, quadrant) = reduced(x[i]);
        // Quadrants 1 and 3 swap sin and cos; the sine is negated in 2 and
        // 3, the cosine in 1 and 2 (the match of `sin_cos`).
        let odd = quadrant & 1 == 1;
        let (s, c) = if odd { (cos_r, sin_r) } else { (sin_r, cos_r) };
        let sin_flip = (quadrant >> 1) << 63;
        let cos_flip = ((quadrant + 1) >> 1 & 1) << 63;
        sin[i] = f64::from_bits(s.to_bits() ^ sin_flip);
        cos[i] = f64::from_bits(c.to_bits() ^ cos_flip);
    }
    (sin, cos)
}

/// The shared kernel for |x| <= FAST_LIMIT: `x = k pi/2 + r`, |r| <= pi/4,
/// and `(sin r, cos r, k mod 4)`.
#[inline(always)]
fn reduced(x: f64) -> (f64, f64, u64) {
    let shifted = x * TWO_OVER_PI + ROUNDER;
    let quadrant = shifted.to_bits() & 3;
    let k = shifted - ROUNDER;
    let r = (x - k * PIO2_HEAD) - k * PIO2_TAIL;
    let r2 = r * r;
    let mut ps = SIN_TAYLOR[7];
    for c in SIN_TAYLOR[..7].iter().rev() {
        ps = ps * r2 + c;
    }
    // sin r has the sign of r on [-pi/4, pi/4]; copysign keeps sin(-0) = -0.
    let sin_r = (r + r * r2 * ps).copysign(r);
    let mut pc = COS_TAYLOR[8];
    for c in COS_TAYLOR[..8].iter().rev() {
        pc = pc * r2 + c;
    }
    (sin_r, 1.0 + r2 * pc, quadrant)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each lane of `sin_cos_lanes(v)` has the bits of `sin_cos(v[i])`.
    fn assert_lanes_match<const N: usize>(v: [f64; N]) {
        let (s, c) = sin_cos_lanes(v);
        for i in 0..N {
            let (ss, cs) = sin_cos(v[i]);
            let got = (s[i].to_bits(), c[i].to_bits());
            assert_eq!(got, (ss.to_bits(), cs.to_bits()), "{}", v[i]);
        }
    }

    #[test]
    fn sin_cos_lanes_give_the_scalar_bits() {
        let mut x = 0.123f64;
        for n in 0..300_000 {
            x = (x * 997.0 + 0.31).fract();
            let scale = [4.0, 40.0, 1e4, 1e-6][n % 4];
            assert_lanes_match([(x - 0.5) * 2.0 * scale, (0.5 - x) * 7.0, x * 100.0 - 50.0]);
        }
        // Multiples of pi/2 and their neighbours, where the quadrant flips.
        for k in -40i32..40 {
            let x0 = k as f64 * core::f64::consts::FRAC_PI_2;
            assert_lanes_match([x0, x0.next_up(), x0.next_down(), -0.0]);
        }
        // A lane outside the fast range, or NaN, takes the scalar path.
        let (s, c) = sin_cos_lanes([1.0, 1e7, f64::NAN]);
        assert_eq!((s[1], c[1]), 1e7f64.sin_cos());
        assert_eq!((s[0], c[0]), sin_cos(1.0));
        assert!(s[2].is_nan() && c[2].is_nan());
    }

    #[test]
    fn constants_are_pi_over_two() {
        assert_eq!(PIO2_HEAD.to_bits(), 0x3ff921fb54400000);
        assert_eq!(PIO2_TAIL.to_bits(), 0x3dd0b4611a626331);
        // The head has 33 significant bits: k * head is exact for k < 2^20.
        assert_eq!(PIO2_HEAD.to_bits() & ((1 << 21) - 1), 0);
        assert!((PIO2_HEAD + PIO2_TAIL - core::f64::consts::FRAC_PI_2).abs() <= 2.3e-16);
        assert!(FAST_LIMIT < (1u64 << 20) as f64 * core::f64::consts::FRAC_PI_2);
    }

    #[test]
    fn sin_cos_is_within_rounding_of_libm() {
        let mut worst: f64 = 0.0;
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in 0..1_000_000 {
            // Joint angles, the path's phase over long runs, tiny and
            // large arguments, and both signs.
            let scale = [4.0, 40.0, 1e4, 1e-6, FAST_LIMIT][n % 5];
            let x = (next() - 0.5) * 2.0 * scale;
            let (s, c) = sin_cos(x);
            let (sl, cl) = x.sin_cos();
            worst = worst.max((s - sl).abs()).max((c - cl).abs());
            assert!(s * s + c * c - 1.0 < 1e-15);
        }
        assert!(worst <= 2.5e-16, "{worst:e}");
        // Multiples of pi/2 and their neighbours, where the quadrant flips.
        for k in -2000i32..2000 {
            let x0 = k as f64 * core::f64::consts::FRAC_PI_2;
            for x in [x0, x0.next_up(), x0.next_down(), x0 + 1e-9, x0 - 1e-9] {
                let (s, c) = sin_cos(x);
                let (sl, cl) = x.sin_cos();
                assert!(
                    (s - sl).abs() <= 2.5e-16 && (c - cl).abs() <= 2.5e-16,
                    "{x}"
                );
            }
        }
    }

    #[test]
    fn special_values() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let (s, c) = sin_cos(-0.0);
        assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::NAN).1.is_nan());
        assert!(sin_cos(f64::INFINITY).0.is_nan());
        // Beyond the fast range: libm itself.
        assert_eq!(sin_cos(1e7), 1e7f64.sin_cos());
        assert_eq!(sin_cos(-3e300), (-3e300f64).sin_cos());
    }
}
