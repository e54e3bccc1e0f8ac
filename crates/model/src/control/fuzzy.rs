//! Singleton-consequent fuzzy approximator (paper eq. 24).
//!
//! `NI` inputs, `NS` Gaussian sets per input, `NR = NS^NI` rules on the full
//! grid. Product inference and centre-average defuzzification give
//! `f(z) = theta . xi(z)` with the normalised firing strengths
//! `xi_r(z) = prod_k mu_{k, r_k}(z_k) / sum_r prod_k mu_{k, r_k}(z_k)`,
//! `mu(z) = exp(-((z - c) / sigma)^2 / 2)`.
//!
//! Rust's stable const generics cannot compute `NS^NI`, so `NR` is a third
//! parameter that [`FuzzyApproximator::new`] checks. The memberships are
//! evaluated in log space relative to each input's best set, so `xi` stays
//! well defined (never 0/0) for inputs far outside the centres: the nearest
//! set then wins, as the limit of the exact formula does.

use crate::physics::math;
use core::fmt;
use nalgebra::SVector;

/// Centres and widths (standard deviations) of the Gaussian sets, per input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FuzzySets<const NI: usize, const NS: usize> {
    pub centres: [[f64; NS]; NI],
    pub widths: [[f64; NS]; NI],
}

impl FuzzySets<2, 5> {
    /// The 25 normalised rule weights of a two-input, five-set system by
    /// the defining formula (Gaussians evaluated directly, rule `r` pairs
    /// set `r % 5` of input 0 with set `r / 5` of input 1): the reference
    /// the controllers' tests check their fast paths against.
    #[cfg(test)]
    pub(crate) fn direct_weights(&self, z: [f64; 2]) -> [f64; 25] {
        let mu = |k: usize, j: usize| {
            let d = (z[k] - self.centres[k][j]) / self.widths[k][j];
            math::exp(-0.5 * d * d)
        };
        let w: [f64; 25] = core::array::from_fn(|r| mu(0, r % 5) * mu(1, r / 5));
        let total: f64 = w.iter().sum();
        w.map(|x| x / total)
    }
}

impl<const NI: usize, const NS: usize> FuzzySets<NI, NS> {
    /// `NS` sets spread evenly over `[-span_k, span_k]` for each input k,
    /// each as wide (sigma) as the spacing of the centres, so that
    /// neighbouring sets cross at `exp(-1/8)` and the surface is smooth.
    pub fn uniform(span: [f64; NI]) -> Self {
        let mut centres = [[0.0; NS]; NI];
        let mut widths = [[0.0; NS]; NI];
        for k in 0..NI {
            let spacing = if NS > 1 {
                2.0 * span[k] / (NS - 1) as f64
            } else {
                span[k]
            };
            for j in 0..NS {
                centres[k][j] = if NS > 1 {
                    -span[k] + spacing * j as f64
                } else {
                    0.0
                };
                widths[k][j] = spacing;
            }
        }
        FuzzySets { centres, widths }
    }
}

/// A fuzzy system that cannot be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FuzzyError {
    /// `NR` is not `NS^NI`.
    RuleCount { expected: usize, got: usize },
    /// A centre is not finite or a width not finite and positive.
    BadSet {
        input: usize,
        set: usize,
        centre: f64,
        width: f64,
    },
}

impl fmt::Display for FuzzyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FuzzyError::RuleCount { expected, got } => {
                write!(f, "fuzzy system needs {expected} rules, got {got}")
            }
            FuzzyError::BadSet {
                input,
                set,
                centre,
                width,
            } => write!(
                f,
                "fuzzy set {set} of input {input}: centre {centre} must be finite, width {width} finite and > 0"
            ),
        }
    }
}

impl core::error::Error for FuzzyError {}

impl UniformGrid {
    /// `Some` if the centres are evenly spaced (to 1e-14 relative, so the
    /// recurrence computes the given sets, not a rounded neighbour) and all
    /// widths are equal.
    fn detect<const NS: usize>(centres: &[f64; NS], widths: &[f64; NS]) -> Option<Self> {
        if NS < 2 || widths.iter().any(|w| *w != widths[0]) {
            return None;
        }
        let c0 = centres[0];
        let delta = (centres[NS - 1] - c0) / (NS - 1) as f64;
        if !(delta > 0.0 && delta.is_finite()) {
            return None;
        }
        let scale = c0.abs().max(centres[NS - 1].abs()).max(delta);
        if (0..NS).any(|j| (centres[j] - (c0 + j as f64 * delta)).abs() > 1e-14 * scale) {
            return None;
        }
        let iv = 1.0 / (widths[0] * widths[0]);
        let q = math::exp(-iv * delta * delta);
        Some(UniformGrid {
            c0,
            delta,
            inv_delta: 1.0 / delta,
            iv_delta: iv * delta,
            half_iv_delta2: 0.5 * iv * delta * delta,
            q,
            q_normal: q >= f64::MIN_POSITIVE,
        })
    }

    /// Memberships scaled so that the nearest set has 1, as the general
    /// path. A NaN input gives NaN.
    #[inline(always)]
    fn memberships<const NS: usize>(&self, z: f64) -> [f64; NS] {
        if z.is_nan() {
            return [f64::NAN; NS];
        }
        // The nearest centre, counted by comparisons instead of `round()`
        // (a library call on baseline x86-64) and a saturating float to
        // integer cast (~16 instructions). Which neighbour wins a tie does
        // not matter: any b gives the same memberships.
        let x = (z - self.c0) * self.inv_delta;
        let b = (1..NS)
            .map(|j| usize::from(x > j as f64 - 0.5))
            .sum::<usize>();
        let d_b = z - (self.c0 + b as f64 * self.delta);
        let mut mu = [0.0; NS];
        mu[b] = 1.0;
        // The first ratio on each side: `r_up = exp(iv delta d_b - iv
        // delta^2 / 2)`, `r_down = exp(-iv delta d_b - iv delta^2 / 2)`, so
        // `r_up r_down = q` and an interior b needs one exp, not two. There
        // |d_b| <= delta / 2, so `q <= r_up <= 1`, and the division is
        // accurate whenever q is a normal number; at the ends only one side
        // is needed (and d_b may be large, so r_up could overflow).
        let up = b + 1 < NS;
        let down = b > 0;
        let r_up = if up {
            math::exp(self.iv_delta * d_b - self.half_iv_delta2)
        } else {
            0.0
        };
        let r_down = if !down {
            0.0
        } else if up && self.q_normal {
            self.q / r_up
        } else {
            math::exp(-self.iv_delta * d_b - self.half_iv_delta2)
        };
        // Upwards: mu_{j+1} = mu_j r_j, r_{j+1} = r_j q; downwards the
        // mirror image. Constant trip counts, so the loops unroll.
        let (mut m_up, mut ratio_up) = (1.0, r_up);
        let (mut m_down, mut ratio_down) = (1.0, r_down);
        for j in 1..NS {
            if b + j < NS {
                m_up *= ratio_up;
                mu[b + j] = m_up;
                ratio_up *= self.q;
            }
            if j <= b {
                m_down *= ratio_down;
                mu[b - j] = m_down;
                ratio_down *= self.q;
            }
        }
        mu
    }
}

/// The approximator's structure (the sets); the consequents `theta` are
/// kept by the caller because they are adaptive state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FuzzyApproximator<const NI: usize, const NS: usize, const NR: usize> {
    sets: FuzzySets<NI, NS>,
    /// `1 / sigma^2`, precomputed.
    inv_var: [[f64; NS]; NI],
    /// Per input, the range outside which an input is clamped (1e3 widths
    /// beyond the outermost centres): there the nearest set already takes
    /// all the weight, and the clamp keeps `(z - c)^2` from overflowing.
    z_range: [(f64, f64); NI],
    /// Per input, `Some` when the sets are evenly spaced with one width
    /// (what [`FuzzySets::uniform`] builds): the memberships then follow
    /// a recurrence with two `exp` per input instead of `NS`.
    grid: [Option<UniformGrid>; NI],
}

/// Evenly spaced sets of one width: centre j is `c0 + j delta`. Along the
/// grid, the ratio of neighbouring Gaussians is itself geometric:
/// `mu_{j+1} / mu_j = exp(iv delta d_j - iv delta^2 / 2)` with `d_j = z -
/// c_j`, and consecutive ratios differ by the constant factor `q = exp(-iv
/// delta^2)`. So from the nearest set (mu = 1) outwards each membership is
/// one multiplication (docs/performance.md measures the saving).
#[derive(Clone, Copy, Debug, PartialEq)]
struct UniformGrid {
    c0: f64,
    delta: f64,
    inv_delta: f64,
    /// `iv delta`, `iv delta^2 / 2` and `q`, with `iv = 1 / sigma^2`.
    iv_delta: f64,
    half_iv_delta2: f64,
    q: f64,
    /// `q` is a normal number, so `q / r_up` is accurate.
    q_normal: bool,
}

impl<const NI: usize, const NS: usize, const NR: usize> FuzzyApproximator<NI, NS, NR> {
    pub fn new(sets: FuzzySets<NI, NS>) -> Result<Self, FuzzyError> {
        let expected = NS.checked_pow(NI as u32).unwrap_or(usize::MAX);
        if expected != NR {
            return Err(FuzzyError::RuleCount { expected, got: NR });
        }
        let mut inv_var = [[0.0; NS]; NI];
        let mut z_range = [(f64::INFINITY, f64::NEG_INFINITY); NI];
        for (k, (iv, range)) in inv_var.iter_mut().zip(z_range.iter_mut()).enumerate() {
            for (j, ivj) in iv.iter_mut().enumerate() {
                let (c, w) = (sets.centres[k][j], sets.widths[k][j]);
                if !(c.is_finite() && w.is_finite() && w > 0.0) {
                    return Err(FuzzyError::BadSet {
                        input: k,
                        set: j,
                        centre: c,
                        width: w,
                    });
                }
                *ivj = 1.0 / (w * w);
                range.0 = range.0.min(c - 1e3 * w);
                range.1 = range.1.max(c + 1e3 * w);
            }
        }
        let mut grid = [None; NI];
        for (k, g) in grid.iter_mut().enumerate() {
            *g = UniformGrid::detect(&sets.centres[k], &sets.widths[k]);
        }
        Ok(FuzzyApproximator {
            sets,
            inv_var,
            z_range,
            grid,
        })
    }

    pub fn sets(&self) -> &FuzzySets<NI, NS> {
        &self.sets
    }

    /// Input k's sets as `(centres, delta, 1 / sigma^2)` when they are
    /// evenly spaced (`delta` apart) with one width, else `None`.
    pub(crate) fn uniform_grid(&self, k: usize) -> Option<(&[f64; NS], f64, f64)> {
        self.grid[k].map(|g| (&self.sets.centres[k], g.delta, self.inv_var[k][0]))
    }

    /// Membership grades of input `k`, normalised to sum 1 (computed
    /// relative to the largest, which is 1 before the normalisation, so the
    /// sum is >= 1 for finite z). A NaN input gives NaN.
    #[inline(always)]
    fn memberships(&self, k: usize, z: f64) -> [f64; NS] {
        let z = z.clamp(self.z_range[k].0, self.z_range[k].1);
        let mut mu = if let Some(g) = &self.grid[k] {
            g.memberships(z)
        } else {
            let mut log_mu = [0.0; NS];
            let mut best = f64::NEG_INFINITY;
            for (j, l) in log_mu.iter_mut().enumerate() {
                let d = z - self.sets.centres[k][j];
                *l = -0.5 * d * d * self.inv_var[k][j];
                best = best.max(*l);
            }
            log_mu.map(|l| math::exp(l - best))
        };
        let inv = 1.0 / mu.iter().sum::<f64>();
        for m in mu.iter_mut() {
            *m *= inv;
        }
        mu
    }

    /// The basis in factored form: row k holds input k's memberships
    /// normalised to sum 1, and `xi_r = prod_k factors[k][r_k]`. The rule
    /// grid's normaliser factorises, `sum_r prod_k mu_{k, r_k} = prod_k
    /// sum_j mu_{k, j}`, so normalising each input is normalising xi
    /// (NS NI multiplications instead of NR, no sum over the rules).
    /// Controllers keep these `NS NI` numbers instead of the `NR` of xi.
    #[inline(always)]
    pub fn factors(&self, z: &[f64; NI]) -> [[f64; NS]; NI] {
        let mut mu = [[0.0; NS]; NI];
        for (k, m) in mu.iter_mut().enumerate() {
            *m = self.memberships(k, z[k]);
        }
        mu
    }

    /// The basis vector xi(z): normalised firing strengths of the `NR`
    /// rules. Rule r uses set `(r / NS^k) % NS` of input k. Its entries are
    /// in [0, 1] and sum to 1 for finite z.
    pub fn basis(&self, z: &[f64; NI]) -> SVector<f64, NR> {
        SVector::<f64, NR>::from(outer_product::<NI, NS, NR>(&self.factors(z)))
    }

    /// `f(z) = theta . xi(z)`.
    pub fn evaluate(&self, theta: &SVector<f64, NR>, z: &[f64; NI]) -> f64 {
        theta.dot(&self.basis(z))
    }
}

/// The rule grid from the factors: entry `r_0 + NS r_1 + ...` is
/// `prod_k factors[k][r_k]`, built input by input: after input k the first
/// NS^(k+1) entries hold the products of inputs 0..=k. Going down in j,
/// entry `r` (j = 0) is overwritten last, after its products are taken.
#[inline(always)]
pub fn outer_product<const NI: usize, const NS: usize, const NR: usize>(
    factors: &[[f64; NS]; NI],
) -> [f64; NR] {
    let mut w = [0.0; NR];
    if NI == 2 && NR == NS * NS {
        // The controllers' case, with constant trip counts (unrolled and
        // vectorised; the same products as the general loop, bit for bit).
        for (row, m1) in w.chunks_exact_mut(NS).zip(factors[1].iter()) {
            for (x, m0) in row.iter_mut().zip(factors[0].iter()) {
                *x = m0 * m1;
            }
        }
        return w;
    }
    w[0] = 1.0;
    let mut len = 1;
    for mu_k in factors.iter() {
        for j in (0..NS).rev() {
            for r in 0..len {
                w[j * len + r] = w[r] * mu_k[j];
            }
        }
        len *= NS;
    }
    w
}

/// `theta . xi` for a two-input system from the factors, without forming
/// xi: `sum_a f0[a] (sum_b theta[a + NS b] f1[b])`. The inner sums run in
/// NS independent lanes (the loop vectorises; a plain dot product is one
/// chain of dependent additions). A reassociation of the direct sum:
/// `factored_dot_and_update_match_the_direct_formulas`.
#[inline(always)]
pub fn dot_factored<const NS: usize>(theta: &[f64], f: &[[f64; NS]; 2]) -> f64 {
    let mut lanes = [0.0; NS];
    for (row, m1) in theta.chunks_exact(NS).zip(f[1].iter()) {
        for (l, th) in lanes.iter_mut().zip(row.iter()) {
            *l += th * m1;
        }
    }
    lanes.iter().zip(f[0].iter()).map(|(l, m0)| l * m0).sum()
}

/// The adaptation step shared by both controllers, for a two-input
/// system: `theta_r <- clamp(theta_r decay + gain xi_r, -bound, bound)`
/// with `xi_{a + NS b} = f0[a] f1[b]`, computed as `(gain f1[b]) f0[a]`.
/// `bound >= 0`; NaN stays NaN, as with `f64::clamp`.
#[inline(always)]
pub fn update_factored<const NS: usize>(
    theta: &mut [f64],
    f: &[[f64; NS]; 2],
    decay: f64,
    gain: f64,
    bound: f64,
) {
    for (row, m1) in theta.chunks_exact_mut(NS).zip(f[1].iter()) {
        let g = gain * m1;
        for (th, m0) in row.iter_mut().zip(f[0].iter()) {
            let x = *th * decay + g * m0;
            // `clamp` without its assertion (which kept the loop scalar),
            // as two selects in sequence, which are exactly `maxpd(-bound,
            // x)` then `minpd(bound, .)` (NaN stays NaN); the nested
            // `if / else if` form cost twice the instructions.
            let y = if x < -bound { -bound } else { x };
            *th = if y > bound { bound } else { y };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type F2 = FuzzyApproximator<2, 5, 25>;

    #[test]
    fn rule_count_is_checked() {
        let sets = FuzzySets::<2, 5>::uniform([1.0, 1.0]);
        assert!(matches!(
            FuzzyApproximator::<2, 5, 24>::new(sets),
            Err(FuzzyError::RuleCount {
                expected: 25,
                got: 24
            })
        ));
        let mut bad = sets;
        bad.widths[1][3] = 0.0;
        assert!(matches!(
            F2::new(bad),
            Err(FuzzyError::BadSet {
                input: 1,
                set: 3,
                ..
            })
        ));
    }

    #[test]
    fn basis_is_a_partition_of_unity_even_far_outside() {
        let f = F2::new(FuzzySets::uniform([0.01, 0.1])).unwrap();
        for z in [[0.0, 0.0], [0.003, -0.07], [5.0, -1e3], [-1e200, 1e200]] {
            let xi = f.basis(&z);
            assert!((xi.sum() - 1.0).abs() < 1e-12, "{z:?}");
            assert!(xi.iter().all(|v| (0.0..=1.0).contains(v)));
        }
        // Far outside, the corner rule (last set of input 0, first of
        // input 1) takes everything: index 4 + 0 * 5.
        let xi = f.basis(&[5.0, -1e3]);
        assert!((xi[4] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn matches_the_direct_formula() {
        let sets = FuzzySets::<2, 3> {
            centres: [[-1.0, 0.0, 2.0], [0.5, 1.0, 1.5]],
            widths: [[0.7, 1.1, 0.9], [0.2, 0.4, 0.3]],
        };
        let f = FuzzyApproximator::<2, 3, 9>::new(sets).unwrap();
        let z = [0.3, 0.8];
        let mu = |k: usize, j: usize| {
            let d = (z[k] - sets.centres[k][j]) / sets.widths[k][j];
            (-0.5 * d * d).exp()
        };
        let mut w = [0.0; 9];
        for a in 0..3 {
            for b in 0..3 {
                w[a + 3 * b] = mu(0, a) * mu(1, b);
            }
        }
        let total: f64 = w.iter().sum();
        let xi = f.basis(&z);
        for r in 0..9 {
            assert!((xi[r] - w[r] / total).abs() < 1e-14, "rule {r}");
        }
        let theta = SVector::<f64, 9>::from_fn(|r, _| r as f64 - 4.0);
        let direct: f64 = (0..9).map(|r| theta[r] * w[r] / total).sum();
        assert!((f.evaluate(&theta, &z) - direct).abs() < 1e-14);
    }

    #[test]
    fn uniform_sets_take_the_recurrence_and_match_the_direct_formula() {
        let sets = FuzzySets::<2, 5>::uniform([0.01, 0.02]);
        let f = F2::new(sets).unwrap();
        assert!(f.grid.iter().all(|g| g.is_some()));
        // Shifted centres: no longer uniform, the general path.
        let mut skew = sets;
        skew.centres[1][2] += 1e-4;
        assert!(F2::new(skew).unwrap().grid[1].is_none());
        let mu = |z: [f64; 2], k: usize, j: usize| {
            let d = (z[k] - sets.centres[k][j]) / sets.widths[k][j];
            (-0.5 * d * d).exp()
        };
        let mut x = 0.41f64;
        for n in 0..400 {
            x = (x * 997.0 + 0.321).fract();
            let y = (x * 89.0 + 0.7).fract();
            // Inside the grid, at its edges and well outside.
            let scale = [0.005, 0.012, 0.03, 0.1][n % 4];
            let z = [(x - 0.5) * 2.0 * scale, (y - 0.5) * 4.0 * scale];
            let mut w = [0.0; 25];
            for a in 0..5 {
                for b in 0..5 {
                    w[a + 5 * b] = mu(z, 0, a) * mu(z, 1, b);
                }
            }
            let total: f64 = w.iter().sum();
            let xi = f.basis(&z);
            for r in 0..25 {
                let direct = w[r] / total;
                assert!(
                    (xi[r] - direct).abs() <= 1e-13 * direct.max(1e-3),
                    "z {z:?} rule {r}: {} vs {direct}",
                    xi[r]
                );
            }
        }
    }

    #[test]
    fn factored_dot_and_update_match_the_direct_formulas() {
        let f = F2::new(FuzzySets::uniform([0.01, 0.02])).unwrap();
        let mut x = 0.137f64;
        let mut next = || {
            x = (x * 733.0 + 0.519).fract();
            x - 0.5
        };
        for _ in 0..2000 {
            let z = [next() * 0.05, next() * 0.1];
            let theta: [f64; 25] = core::array::from_fn(|_| next() * 20.0);
            let fac = f.factors(&z);
            let xi = f.basis(&z);
            // The basis is the outer product of the factors, bit for bit.
            let outer: [f64; 25] = outer_product(&fac);
            assert_eq!(xi.as_slice(), &outer[..]);
            let direct: f64 = theta.iter().zip(xi.iter()).map(|(t, b)| t * b).sum();
            let scale = theta.iter().fold(0.0f64, |m, t| m.max(t.abs()));
            assert!((dot_factored(&theta, &fac) - direct).abs() <= 1e-14 * scale);
            let (decay, gain, bound) = (1.0 - 1e-4, next() * 30.0, 9.0);
            let mut updated = theta;
            update_factored(&mut updated, &fac, decay, gain, bound);
            for r in 0..25 {
                let want =
                    (theta[r] + (gain * xi[r] - (1.0 - decay) * theta[r])).clamp(-bound, bound);
                assert!((updated[r] - want).abs() <= 1e-14 * scale, "rule {r}");
            }
        }
    }

    #[test]
    fn nan_input_propagates() {
        let f = F2::new(FuzzySets::uniform([1.0, 1.0])).unwrap();
        assert!(f.basis(&[f64::NAN, 0.0]).iter().any(|v| v.is_nan()));
        assert!(f.basis(&[0.0, f64::NAN]).iter().any(|v| v.is_nan()));
    }
}
