//! What the voltage law ([`super::afsmc`]) and the torque baseline
//! ([`super::torque_afsmc`]) share: three two-input fuzzy approximators,
//! one per workspace axis or joint, over one set structure (5 sets per
//! input, 25 rules); their evaluation `fhat_i = theta_i . xi(z_i)`; the
//! adaptation step of the consequents; and the nominal geometry's checks.
//!
//! The six inputs' memberships are computed together, lane by lane
//! ([`crate::physics::lanes`]), anchored at the middle set: for evenly spaced sets
//! of one width, `mu_{m+k} / mu_m = G^k C_k` with `G = exp(iv delta (z -
//! c_m))` and the constants `C_k = exp(-iv delta^2 k^2 / 2)` (`iv = 1 /
//! sigma^2`), so an input needs one exp, one division and a few products,
//! with no data-dependent index (which kept the nearest-set recurrence of
//! [`FuzzyApproximator`] scalar). That holds exactly; in floating point
//! the relative error of `G^k` grows with `|iv delta (z - c_m)| |k|`, so
//! the anchored form is taken while every input has `|iv delta (z - c_m)|
//! <= 16` (16 set spacings, i.e. 8 spans, from the middle for the sets
//! of [`FuzzySets::uniform`], where sigma = delta) and the approximator's
//! own path otherwise (far outside, non-uniform sets, NaN).

use super::fuzzy::{dot_factored, update_factored, FuzzyApproximator, FuzzySets};
use crate::physics::lanes::exp_lanes;
use crate::physics::math;
use crate::physics::params::positive;
use crate::physics::{Geometry, ParamError, Violation};
use nalgebra::{SMatrix, Vector3};

/// Fuzzy sets per input of each axis' (joint's) approximator.
pub const FUZZY_SETS: usize = 5;
/// Rules per axis: `FUZZY_SETS^2` on the grid over the two inputs.
pub const FUZZY_RULES: usize = FUZZY_SETS * FUZZY_SETS;
/// One axis' (joint's) approximator.
pub type AxisFuzzy = FuzzyApproximator<2, FUZZY_SETS, FUZZY_RULES>;
/// The consequents of the three axes (joints), column i for axis i.
pub type Theta = SMatrix<f64, FUZZY_RULES, 3>;
/// Per axis the basis in factored form ([`FuzzyApproximator::factors`]):
/// 10 numbers instead of the 25 of xi.
pub(crate) type Factors = [[[f64; FUZZY_SETS]; 2]; 3];

/// Lane `l = 2 i + k`: axis i, input k.
const LANES: usize = 6;
/// The middle set, where the anchored memberships start.
const MID: usize = FUZZY_SETS / 2;
/// Largest `|iv delta (z - c_m)|` for the anchored form: the powers stay
/// within `e^(+-32)` and their relative error below ~1e-14.
const ARG_MAX: f64 = 16.0;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FuzzyBank {
    fuzzy: AxisFuzzy,
    anchored: Option<Anchored>,
}

/// The anchored form's constants, per lane.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Anchored {
    /// `c_m`, the middle centre of the lane's input.
    centre: [f64; LANES],
    /// `iv delta`.
    slope: [f64; LANES],
    /// `C_{j - m}` by set j.
    weight: [[f64; LANES]; FUZZY_SETS],
}

impl Anchored {
    fn new(fuzzy: &AxisFuzzy) -> Option<Self> {
        let grids = [fuzzy.uniform_grid(0)?, fuzzy.uniform_grid(1)?];
        let mut a = Anchored {
            centre: [0.0; LANES],
            slope: [0.0; LANES],
            weight: [[0.0; LANES]; FUZZY_SETS],
        };
        for l in 0..LANES {
            let (centres, delta, iv) = grids[l % 2];
            a.centre[l] = centres[MID];
            a.slope[l] = iv * delta;
            for (j, w) in a.weight.iter_mut().enumerate() {
                let k = j as f64 - MID as f64;
                w[l] = math::exp(-0.5 * iv * delta * delta * k * k);
            }
        }
        // Sets so narrow that a neighbour's weight is not a normal number
        // would lose accuracy here: the approximator's path handles them.
        let usable = a.slope.iter().all(|s| s.is_finite())
            && a.weight.iter().flatten().all(|w| w.is_normal());
        usable.then_some(a)
    }

    /// Writes the factors of all three axes and returns true, or returns
    /// false (and writes nothing) if an input is outside the anchored
    /// form's range (or NaN).
    #[inline(always)]
    fn factors(&self, z: &[f64; LANES], out: &mut Factors) -> bool {
        // Plain loops over the lanes throughout: `array::from_fn` and
        // `map` were not always inlined here (a call per element).
        let mut arg = [0.0; LANES];
        for l in 0..LANES {
            arg[l] = self.slope[l] * (z[l] - self.centre[l]);
        }
        // A NaN fails the comparison too.
        if !arg.iter().all(|a| a.abs() <= ARG_MAX) {
            return false;
        }
        let g = exp_lanes(arg);
        let mut g_inv = [0.0; LANES];
        for l in 0..LANES {
            g_inv[l] = 1.0 / g[l];
        }
        // Powers of G by set, upwards and downwards from the middle.
        let mut mu = [[1.0; LANES]; FUZZY_SETS];
        for j in MID + 1..FUZZY_SETS {
            for l in 0..LANES {
                mu[j][l] = mu[j - 1][l] * g[l];
            }
        }
        for j in (0..MID).rev() {
            for l in 0..LANES {
                mu[j][l] = mu[j + 1][l] * g_inv[l];
            }
        }
        let mut sum = [0.0; LANES];
        for (m, w) in mu.iter_mut().zip(self.weight.iter()) {
            for l in 0..LANES {
                m[l] *= w[l];
                sum[l] += m[l];
            }
        }
        let mut inv = [0.0; LANES];
        for l in 0..LANES {
            inv[l] = 1.0 / sum[l];
        }
        for (i, axis) in out.iter_mut().enumerate() {
            for (k, f) in axis.iter_mut().enumerate() {
                for (j, x) in f.iter_mut().enumerate() {
                    *x = mu[j][2 * i + k] * inv[2 * i + k];
                }
            }
        }
        true
    }
}

impl FuzzyBank {
    /// The bank over `sets`; an unusable set is reported under the name of
    /// the first span parameter (both FMUs call it `fuzzy_span_e`).
    pub(crate) fn new(sets: FuzzySets<2, FUZZY_SETS>) -> Result<Self, ParamError> {
        let fuzzy = AxisFuzzy::new(sets)
            .map_err(|e| ParamError::new("fuzzy_span_e".into(), Violation::Fuzzy(e)))?;
        Ok(FuzzyBank {
            anchored: Anchored::new(&fuzzy),
            fuzzy,
        })
    }

    /// `fhat_i = theta_i . xi(z0_i, z1_i)` for the three axes; the basis
    /// in factored form goes to `factors` for [`adapt`].
    #[inline(always)]
    pub(crate) fn evaluate(
        &self,
        theta: &Theta,
        z0: &Vector3<f64>,
        z1: &Vector3<f64>,
        factors: &mut Factors,
    ) -> Vector3<f64> {
        let z = [z0[0], z1[0], z0[1], z1[1], z0[2], z1[2]];
        let done = match &self.anchored {
            Some(a) => a.factors(&z, factors),
            None => false,
        };
        if !done {
            for (i, f) in factors.iter_mut().enumerate() {
                *f = self.fuzzy.factors(&[z[2 * i], z[2 * i + 1]]);
            }
        }
        let mut fhat = Vector3::zeros();
        let columns = theta.as_slice().chunks_exact(FUZZY_RULES);
        for (i, (col, f)) in columns.zip(factors.iter()).enumerate() {
            fhat[i] = dot_factored(col, f);
        }
        fhat
    }
}

/// The adaptation step of both laws, for the axes with `active[i]`:
/// `theta_i <- clamp(theta_i decay + gain_i xi_i, -bound, bound)`, with xi
/// from `factors` ([`update_factored`]). The callers regroup their laws
/// `theta + h (g s xi - leak theta)` into `decay = 1 - h leak`, `gain = h g
/// s` (each controller's `adaptation_update_matches_the_law_as_written`).
#[inline(always)]
pub(crate) fn adapt(
    theta: &mut Theta,
    factors: &Factors,
    decay: f64,
    gain: &Vector3<f64>,
    active: [bool; 3],
    bound: f64,
) {
    let columns = theta.as_mut_slice().chunks_exact_mut(FUZZY_RULES);
    for (i, col) in columns.enumerate() {
        if active[i] {
            update_factored(col, &factors[i], decay, gain[i], bound);
        }
    }
}

/// The nominal geometry `d1_hat`, `a2_hat`, `a3_hat` of the Jacobian (and
/// the baseline's inverse kinematics), each checked positive in that order.
pub(crate) fn nominal_geometry(d1: f64, a2: f64, a3: f64) -> Result<Geometry, ParamError> {
    positive("d1_hat", d1)?;
    positive("a2_hat", a2)?;
    positive("a3_hat", a3)?;
    Ok(geometry(d1, a2, a3))
}

/// The nominal geometry, unchecked (the parameters' `geometry()`).
pub(crate) fn geometry(d1: f64, a2: f64, a3: f64) -> Geometry {
    Geometry { d1, a2, a3 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The anchored memberships against the defining formula, inside the
    /// grid, at its edges and out to where the anchored form stops; and
    /// the fallback beyond.
    #[test]
    fn anchored_factors_match_the_direct_formula() {
        let sets = FuzzySets::<2, FUZZY_SETS>::uniform([0.01, 0.02]);
        let bank = FuzzyBank::new(sets).unwrap();
        let anchored = bank.anchored.expect("uniform sets take the anchored form");
        let mut x = 0.271f64;
        let mut next = || {
            x = (x * 911.0 + 0.377).fract();
            x - 0.5
        };
        let mut fast = 0;
        for n in 0..3000 {
            // Beyond ~0.1 the direct formula itself underflows to 0 / 0.
            let scale = [0.004, 0.012, 0.03, 0.1, 0.1][n % 5];
            let z0 = Vector3::from_fn(|_, _| next() * 2.0 * scale);
            let z1 = Vector3::from_fn(|_, _| next() * 4.0 * scale);
            let z = [z0[0], z1[0], z0[1], z1[1], z0[2], z1[2]];
            fast += usize::from(anchored.factors(&z, &mut Factors::default()));
            let theta = Theta::from_fn(|_, _| next() * 20.0);
            let mut factors = Factors::default();
            let fhat = bank.evaluate(&theta, &z0, &z1, &mut factors);
            for i in 0..3 {
                let w = sets.direct_weights([z0[i], z1[i]]);
                for (r, wr) in w.iter().enumerate() {
                    let xi = factors[i][0][r % 5] * factors[i][1][r / 5];
                    assert!(
                        (xi - wr).abs() <= 1e-13 * wr.max(1e-3),
                        "z {z:?} axis {i} rule {r}: {xi} vs {wr}"
                    );
                }
                let direct: f64 = (0..25).map(|r| theta[(r, i)] * w[r]).sum();
                assert!((fhat[i] - direct).abs() <= 1e-13, "fhat {i}");
            }
        }
        // Both paths were exercised.
        assert!((1000..3000).contains(&fast), "{fast}");
    }

    #[test]
    fn bank_is_refused_with_the_span_name_and_geometry_names_its_parameter() {
        let mut sets = FuzzySets::<2, FUZZY_SETS>::uniform([0.01, 0.02]);
        sets.widths[1][2] = f64::NAN;
        assert_eq!(
            FuzzyBank::new(sets).unwrap_err().name.to_string(),
            "fuzzy_span_e"
        );
        // Non-uniform sets still work, through the approximator's path.
        let mut skew = FuzzySets::<2, FUZZY_SETS>::uniform([0.01, 0.02]);
        skew.centres[0][1] += 1e-3;
        assert!(FuzzyBank::new(skew).unwrap().anchored.is_none());
        assert_eq!(
            nominal_geometry(0.5, 0.0, 0.5)
                .unwrap_err()
                .name
                .to_string(),
            "a2_hat"
        );
        assert_eq!(
            nominal_geometry(0.5, 0.5, f64::NAN)
                .unwrap_err()
                .name
                .to_string(),
            "a3_hat"
        );
        let g = nominal_geometry(0.5, 0.4, 0.3).unwrap();
        assert_eq!((g.d1, g.a2, g.a3), (0.5, 0.4, 0.3));
    }

    #[test]
    fn adapt_skips_inactive_axes() {
        let sets = FuzzySets::<2, FUZZY_SETS>::uniform([0.01, 0.02]);
        let bank = FuzzyBank::new(sets).unwrap();
        let mut factors = Factors::default();
        let z0 = Vector3::new(0.001, -0.002, 0.003);
        let z1 = Vector3::new(-0.004, 0.005, 0.0);
        let theta0 = Theta::from_fn(|r, c| (r as f64 - 12.0) * 0.1 + c as f64);
        bank.evaluate(&theta0, &z0, &z1, &mut factors);
        let mut theta = theta0;
        adapt(
            &mut theta,
            &factors,
            0.999,
            &Vector3::new(1.0, 2.0, 3.0),
            [true, false, true],
            2.0,
        );
        assert_eq!(theta.column(1), theta0.column(1));
        for i in [0, 2] {
            assert_ne!(theta.column(i), theta0.column(i));
            assert!(theta.column(i).amax() <= 2.0);
        }
    }
}
