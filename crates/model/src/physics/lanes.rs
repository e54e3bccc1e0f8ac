//! `exp` and `tanh` element-wise on small fixed arrays, written without
//! branches or library calls so that the compiler evaluates several lanes
//! per instruction (two on baseline x86-64). The plant's friction needs a
//! tanh per joint in every RHS, the controllers 6 `exp` for the fuzzy
//! memberships and 3 for tanh(gamma S) per update; as libm calls that was
//! ~51 instructions each, and each call also keeps the surrounding
//! arithmetic scalar (docs/performance.md, sections 3.2 and 3.4).
//!
//! Accuracy: within 2 ulp of libm's correctly rounded `exp` over the range
//! used (test `exp_lanes_is_within_two_ulp_of_libm`), so results change
//! at rounding level only.

/// `1.5 * 2^52`: adding it rounds a number of magnitude below 2^51 to an
/// integer held in the low mantissa bits.
const SHIFT: f64 = 6_755_399_441_055_744.0;
/// ln 2 split so that `k LN2_HI` is exact for |k| < 2^20 (its 21 low
/// mantissa bits are zero) and `LN2_HI + LN2_LO` is ln 2 to 2^-84.
/// (Bit patterns 0x3fe62e42fee00000 and 0x3dea39ef35793c76, test
/// `reduction_constants`.)
#[allow(clippy::excessive_precision)]
const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
#[allow(clippy::excessive_precision)]
const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
/// Arguments are clamped to this range, where `2^k` is a normal number:
/// below it exp is < 3.3e-308 and treated as that, above it the result
/// would be within a factor 2.2 of overflow. Nothing in the controllers
/// comes near either end (memberships use |x| <= 32, tanh saturates at 19).
const X_MIN: f64 = -708.0;
const X_MAX: f64 = 709.0;

/// exp(x) lane by lane. A NaN lane gives NaN.
#[inline(always)]
pub fn exp_lanes<const N: usize>(x: [f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    for (o, x) in out.iter_mut().zip(x) {
        *o = exp_lane(x);
    }
    out
}

/// `exp(x) = 2^k exp(r)`, `k = round(x / ln 2)`, `|r| <= ln 2 / 2`
/// (Cody-Waite reduction), exp(r) by its Taylor series to r^13 (truncation
/// below 5e-18 relative), 2^k built in the exponent bits. One lane of
/// [`exp_lanes`]; arguments beyond [-708, 709] are clamped to it.
#[inline(always)]
pub fn exp_lane(x: f64) -> f64 {
    // Two selects (maxpd / minpd); a NaN x passes through both.
    let x = if x < X_MIN { X_MIN } else { x };
    let x = if x > X_MAX { X_MAX } else { x };
    let kf = x * core::f64::consts::LOG2_E + SHIFT;
    let k = kf - SHIFT;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    // Horner from the highest power: 1/13!, ..., 1/1!, 1.
    const EXP_TAYLOR: [f64; 14] = [
        1.0 / 6_227_020_800.0,
        1.0 / 479_001_600.0,
        1.0 / 39_916_800.0,
        1.0 / 3_628_800.0,
        1.0 / 362_880.0,
        1.0 / 40_320.0,
        1.0 / 5_040.0,
        1.0 / 720.0,
        1.0 / 120.0,
        1.0 / 24.0,
        1.0 / 6.0,
        0.5,
        1.0,
        1.0,
    ];
    let mut p = EXP_TAYLOR[0];
    for c in &EXP_TAYLOR[1..] {
        p = p * r + c;
    }
    // The low bits of kf hold k (two's complement); k + 1023 in [2, 2046]
    // for the clamped range, shifted into the exponent field.
    let scale = f64::from_bits(kf.to_bits().wrapping_add(1023) << 52);
    p * scale
}

/// tanh(x) lane by lane, as [`super::tanh_via_exp`] computes it (`sgn(x)
/// (1 - e) / (1 + e)`, `e = exp(-2 |x|)`, exactly +-1 beyond |x| = 19),
/// bit for bit. A NaN lane gives NaN.
#[inline(always)]
pub fn tanh_lanes<const N: usize>(x: [f64; N]) -> [f64; N] {
    const SATURATED: f64 = 19.0;
    let mut arg = [0.0; N];
    for (a, v) in arg.iter_mut().zip(x) {
        *a = -2.0 * v.abs();
    }
    let e = exp_lanes(arg);
    let mut out = [0.0; N];
    for ((o, x), e) in out.iter_mut().zip(x).zip(e) {
        let t = if x.abs() > SATURATED {
            1.0
        } else {
            (1.0 - e) / (1.0 + e)
        };
        *o = t.copysign(x);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (b.abs() * f64::EPSILON)
    }

    #[test]
    fn exp_lanes_is_within_two_ulp_of_libm() {
        let mut worst = 0.0f64;
        let mut x = 0.31f64;
        for n in 0..400_000 {
            x = (x * 997.0 + 0.1234).fract();
            // Small arguments, the controllers' range and the whole range.
            let scale = [1e-6, 1.0, 40.0, 700.0][n % 4];
            let v = (2.0 * x - 1.0) * scale;
            let got = exp_lanes([v, -v]);
            worst = worst
                .max(ulps(got[0], v.exp()))
                .max(ulps(got[1], (-v).exp()));
        }
        assert!(worst <= 2.0, "{worst} ulp");
        // Exact points and special values.
        assert_eq!(exp_lanes([0.0]), [1.0]);
        assert!(exp_lanes([f64::NAN])[0].is_nan());
        let far = exp_lanes([-1e300, f64::NEG_INFINITY, 1e300]);
        assert!(far[0] > 0.0 && far[0] < 3.4e-308 && far[1] == far[0]);
        assert!(far[2].is_finite() && far[2] > 8e307);
    }

    #[test]
    fn reduction_constants() {
        assert_eq!(LN2_HI.to_bits(), 0x3fe6_2e42_fee0_0000);
        assert_eq!(LN2_LO.to_bits(), 0x3dea_39ef_3579_3c76);
        assert_eq!(LN2_HI.to_bits() & 0x1f_ffff, 0);
        let ln2 = core::f64::consts::LN_2;
        // LN_2 itself is within half an ulp (5.6e-17) of ln 2.
        assert!(((LN2_HI - ln2) + LN2_LO).abs() < 5.6e-17);
    }

    #[test]
    fn tanh_lanes_is_within_rounding_of_tanh() {
        let mut worst = 0.0f64;
        let mut x = 0.77f64;
        for n in 0..200_000 {
            x = (x * 733.0 + 0.519).fract();
            let scale = [1e-8, 1e-3, 1.0, 30.0][n % 4];
            let v = (2.0 * x - 1.0) * scale;
            let [t] = tanh_lanes([v]);
            worst = worst.max((t - v.tanh()).abs());
        }
        assert!(worst < 6e-16, "{worst}");
        assert_eq!(tanh_lanes([0.0, 20.0, -1e300]), [0.0, 1.0, -1.0]);
        assert!(tanh_lanes([f64::NAN])[0].is_nan());
    }
}
