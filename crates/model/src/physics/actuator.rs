//! Friction (paper eq. 37), the built-in disturbance profiles and the
//! drives between a torque command and the motors (actuation 3 and 4).

use super::lanes::{exp_lane, tanh_lanes};
use super::params::{self, FrictionModel, FrictionParams, MotorParams, ParamError};
use super::trig::sin_cos;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The drive between a joint torque command and a motor's terminals
/// (docs/control.md, "The baseline on the voltage-driven motors"), per motor: its nominal armature resistance
/// and inductance and, for the current-controlled drive of actuation 3, the
/// current loop's bandwidth.
///
/// Actuation 3 sets the current reference `I_ref = r tau / Km` and closes
/// a PI loop `u = Kp (I_ref - I) + xi + (Kb / r) qd`, `xi' = Ki (I_ref - I)`
/// plus back-calculation anti-windup (back-EMF feed-forward from the
/// measured speed, with the motor's own Kb), tuned by pole-zero
/// cancellation: `Kp = w_c L_drive`, `Ki = w_c R_drive`, `w_c = 2 pi
/// bandwidth`. On the nominal motor and unsaturated this gives `I / I_ref =
/// w_c / (s + w_c)`. Actuation 4 applies the nominal inverse model
/// `u = R_drive I_ref + (Kb / r) qd` open loop.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DriveParams {
    /// Current-loop bandwidth `w_c / 2 pi`, Hz (actuation 3).
    pub bandwidth: Vector3<f64>,
    /// The drive's nominal armature resistance, ohm.
    pub resistance: Vector3<f64>,
    /// The drive's nominal armature inductance, H (actuation 3).
    pub inductance: Vector3<f64>,
}

impl DriveParams {
    /// The default drive of `motors`: tuned on their own R and L, 1 kHz
    /// current loops (a servo amplifier's loop is a few kHz at most; 1 kHz
    /// is ten times the electrical corner R/L = 108 Hz of the default
    /// motor, so the loop is what sets the current's response).
    pub fn nominal(motors: &MotorParams) -> Self {
        DriveParams {
            bandwidth: Vector3::repeat(1000.0),
            resistance: motors.resistance,
            inductance: motors.inductance,
        }
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        params::each("drive_bandwidth", &self.bandwidth, params::positive)?;
        params::each("drive_R", &self.resistance, params::positive)?;
        params::each("drive_L", &self.inductance, params::positive)
    }

    /// The PI gains `(Kp, Ki)` of the current loop, V/A and V/(A s).
    pub fn pi_gains(&self) -> (Vector3<f64>, Vector3<f64>) {
        let wc = self.bandwidth * (2.0 * core::f64::consts::PI);
        (
            wc.component_mul(&self.inductance),
            wc.component_mul(&self.resistance),
        )
    }
}

/// sin(2 pi / 3) = sqrt(3/4), correctly rounded (checked by a test).
const SIN_120: f64 = 0.866_025_403_784_438_6;

impl FrictionParams {
    /// Joint-side friction torque `Fv qd + Fc sgn~(qd)`, with the sign
    /// function regularised by the chosen model over the scale `v_eps`.
    pub fn torque(&self, qd: &Vector3<f64>) -> Vector3<f64> {
        let x = [qd[0] / self.v_eps, qd[1] / self.v_eps, qd[2] / self.v_eps];
        // The three joints' tanh side by side (physics::lanes): no libm
        // call, two lanes per instruction; the same bits as tanh_via_exp.
        let sgn = match self.model {
            FrictionModel::Tanh => tanh_lanes(x),
            FrictionModel::Saturated => x.map(|v| v.clamp(-1.0, 1.0)),
        };
        Vector3::from_fn(|i, _| self.fv[i] * qd[i] + self.fc[i] * sgn[i])
    }

    /// The friction torque and its slope `dF/dqd` per joint, from one
    /// evaluation of the regularised sign (the linearly implicit
    /// integrator's Jacobian; the slope at rest, `Fv + Fc / v_eps`, is the
    /// plant's stiffest term).
    pub fn torque_and_slope(&self, qd: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let mut torque = Vector3::zeros();
        let mut slope = Vector3::zeros();
        for i in 0..3 {
            let x = qd[i] / self.v_eps;
            let (sgn, dsgn) = match self.model {
                FrictionModel::Tanh => {
                    let t = tanh_via_exp(x);
                    (t, 1.0 - t * t)
                }
                FrictionModel::Saturated if x.abs() < 1.0 => (x, 1.0),
                FrictionModel::Saturated => (x.clamp(-1.0, 1.0), 0.0),
            };
            torque[i] = self.fv[i] * qd[i] + self.fc[i] * sgn;
            slope[i] = self.fv[i] + self.fc[i] * dsgn / self.v_eps;
        }
        (torque, slope)
    }
}

/// `tanh(x)` through one `exp`: `sgn(x) (1 - e) / (1 + e)` with `e =
/// exp(-2 |x|)`. libm's tanh goes through `expm1` to stay accurate
/// relative to tiny `x`; here the result is only ever scaled by a force or
/// gain and added to terms of that order, so an absolute error of a few
/// 1e-16 (unit test) is what matters, and this costs about a third of the
/// instructions (docs/performance.md). NaN stays NaN.
///
/// Beyond |x| = 19 the exp is skipped: there `e < 2^-54`, so `1 - e` and
/// `1 + e` both round to 1 and the formula gives exactly +-1 anyway (a fast
/// joint's friction costs no exp).
#[inline]
pub fn tanh_via_exp(x: f64) -> f64 {
    const SATURATED: f64 = 19.0;
    if x.abs() > SATURATED {
        return 1.0f64.copysign(x);
    }
    let e = exp_lane(-2.0 * x.abs());
    ((1.0 - e) / (1.0 + e)).copysign(x)
}

/// Built-in external disturbance profiles, each with unit peak; the plant
/// scales them by `dist_fraction` times the actuator limit (u_max in voltage
/// mode, tau_max in torque mode). The paper's Figure 4 did not survive, so
/// both are reconstructions (docs/control.md, "The experiment").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DisturbanceProfile {
    /// No built-in disturbance.
    None,
    /// The default: raised-cosine pulses, 1 s wide, on one joint at a time;
    /// joint i peaks at t = 3 + (i - 1) + 4 k s with sign (-1)^k, so each
    /// joint sees a pulse of each sign every 8 s and two joints are never
    /// hit at once. C1-smooth.
    SmoothPulses,
    /// The harder one: a 0.5 Hz sinusoid on every joint, phases 120 degrees
    /// apart, active all the time.
    Sinusoid,
}

impl DisturbanceProfile {
    /// FMI Integer code (`dist_profile` parameter).
    pub fn code(self) -> i32 {
        match self {
            DisturbanceProfile::None => 0,
            DisturbanceProfile::SmoothPulses => 1,
            DisturbanceProfile::Sinusoid => 2,
        }
    }

    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            0 => Some(DisturbanceProfile::None),
            1 => Some(DisturbanceProfile::SmoothPulses),
            2 => Some(DisturbanceProfile::Sinusoid),
            _ => None,
        }
    }

    /// The unit-peak profile at time t, per joint.
    pub fn shape(self, t: f64) -> Vector3<f64> {
        use core::f64::consts::PI;
        match self {
            DisturbanceProfile::None => Vector3::zeros(),
            DisturbanceProfile::SmoothPulses => {
                // From t = 2.5 s the time falls into 1 s slots n = 4 k + i:
                // slot i of cycle k holds joint i's pulse (sign (-1)^k),
                // slot 3 none. One slot lookup instead of a test per joint
                // (the profile is evaluated at every RHS).
                let mut shape = Vector3::zeros();
                if t >= 2.5 {
                    let u = t - 2.5;
                    // Truncation is floor here (u >= 0).
                    let n = u as u64;
                    let joint = (n % 4) as usize;
                    if joint < 3 {
                        let tau = (u - n as f64) - 0.5;
                        let sign = if (n / 4) % 2 == 0 { 1.0 } else { -1.0 };
                        shape[joint] = sign * 0.5 * (1.0 + sin_cos(2.0 * PI * tau).1);
                    }
                }
                shape
            }
            DisturbanceProfile::Sinusoid => {
                // sin(pi t + 2 pi i / 3) from one sin_cos of pi t by the
                // addition theorem (the profile is evaluated at every RHS).
                let (s, c) = sin_cos(PI * t);
                let (s120, c120) = (SIN_120, -0.5);
                Vector3::new(s, s * c120 + c * s120, s * c120 - c * s120)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_120_is_the_rounded_root() {
        assert_eq!(SIN_120, 0.75f64.sqrt());
    }

    #[test]
    fn pulses_peak_once_per_joint_and_alternate() {
        let p = DisturbanceProfile::SmoothPulses;
        assert_eq!(p.shape(0.0), Vector3::zeros());
        assert!((p.shape(3.0)[0] - 1.0).abs() < 1e-15);
        assert!((p.shape(4.0)[1] - 1.0).abs() < 1e-15);
        assert!((p.shape(7.0)[0] + 1.0).abs() < 1e-15);
        // One joint at a time.
        for k in 0..2000 {
            let s = p.shape(k as f64 * 0.01);
            assert!(s.iter().filter(|v| v.abs() > 0.0).count() <= 1);
            assert!(s.amax() <= 1.0);
        }
        assert!(p.shape(3.5).amax() < 1e-15);
    }

    /// The slot lookup against the profile's definition per joint: pulse
    /// i peaks at 3 + i + 4 k s with sign (-1)^k and is 1 s wide.
    #[test]
    fn pulses_follow_their_definition_per_joint() {
        let p = DisturbanceProfile::SmoothPulses;
        for step in 0..400_000 {
            let t = step as f64 * 5e-5 + 1e-9;
            let s = p.shape(t);
            for i in 0..3 {
                let first = 3.0 + i as f64;
                let k = ((t - first) / 4.0).round();
                let tau = t - (first + 4.0 * k);
                let expected = if t < first - 0.5 || tau.abs() >= 0.5 {
                    0.0
                } else {
                    (-1f64).powi(k as i32) * 0.5 * (1.0 + (2.0 * core::f64::consts::PI * tau).cos())
                };
                assert!(
                    (s[i] - expected).abs() < 1e-12,
                    "t {t} joint {i}: {} vs {expected}",
                    s[i]
                );
            }
        }
    }

    /// The friction's three-lane tanh gives the bits of the scalar one.
    #[test]
    fn tanh_lanes_equal_tanh_via_exp() {
        let mut x = 0.77f64;
        for k in 0..100_000i32 {
            x = (x * 991.0 + 0.377).fract();
            let v = [
                (x - 0.5) * 50.0,
                (0.5 - x) * 3.0,
                (x - 0.25) * 10f64.powi(k % 6 - 4),
            ];
            let lanes = tanh_lanes(v);
            for i in 0..3 {
                assert_eq!(lanes[i].to_bits(), tanh_via_exp(v[i]).to_bits(), "{}", v[i]);
            }
        }
    }

    #[test]
    fn tanh_via_exp_is_within_a_few_ulp_of_one_of_tanh() {
        let mut worst: f64 = 0.0;
        let mut x = 0.1234f64;
        for k in 0..200_000i32 {
            x = (x * 991.0 + 0.377).fract();
            // Tiny to saturated arguments, both signs.
            let arg = (x - 0.5) * 10f64.powi(k % 12 - 8);
            worst = worst.max((tanh_via_exp(arg) - arg.tanh()).abs());
        }
        assert!(worst <= 4.5e-16, "worst absolute difference {worst:e}");
        assert_eq!(tanh_via_exp(0.0), 0.0);
        assert_eq!(tanh_via_exp(1e300), 1.0);
        assert_eq!(tanh_via_exp(-1e300), -1.0);
        assert!(tanh_via_exp(f64::NAN).is_nan());
    }

    /// The profiles by the shared sin_cos equal their defining formulas.
    #[test]
    fn profiles_equal_their_formulas() {
        use core::f64::consts::PI;
        for k in 0..20_000 {
            let t = k as f64 * 7.3e-4;
            let sine = DisturbanceProfile::Sinusoid.shape(t);
            for i in 0..3 {
                // The formula's own argument (up to ~50 here) carries a
                // rounding of half an ulp, ~3.6e-15: that sets the bound.
                let want = (PI * t + 2.0 * PI * i as f64 / 3.0).sin();
                assert!((sine[i] - want).abs() <= 8e-15, "t {t}, joint {i}");
            }
            let pulses = DisturbanceProfile::SmoothPulses.shape(t);
            for i in 0..3 {
                let first = 3.0 + i as f64;
                let n = ((t - first) / 4.0).round();
                let tau = t - (first + 4.0 * n);
                let want = if t < first - 0.5 || tau.abs() >= 0.5 {
                    0.0
                } else {
                    (-1.0f64).powi(n as i32) * 0.5 * (1.0 + (2.0 * PI * tau).cos())
                };
                assert!((pulses[i] - want).abs() <= 1e-15, "t {t}, joint {i}");
            }
        }
    }

    /// The saturated shortcut changes no bit: beyond |x| = 19 the formula
    /// itself gives exactly +-1.
    #[test]
    fn tanh_shortcut_equals_the_formula() {
        let formula = |x: f64| {
            let e = (-2.0 * x.abs()).exp();
            ((1.0 - e) / (1.0 + e)).copysign(x)
        };
        let mut x = 18.0f64;
        while x < 60.0 {
            for v in [x, -x] {
                assert_eq!(tanh_via_exp(v).to_bits(), formula(v).to_bits(), "{v}");
            }
            x += 1e-3;
        }
        assert_eq!(formula(19.0f64.next_up()), 1.0);
    }

    #[test]
    fn friction_models_agree_far_from_rest() {
        let mut f = FrictionParams {
            fv: Vector3::new(2.0, 4.0, 4.0),
            fc: Vector3::new(8.0, 16.0, 8.0),
            model: FrictionModel::Tanh,
            v_eps: 1e-3,
        };
        let qd = Vector3::new(0.5, -0.5, 1.0);
        let a = f.torque(&qd);
        f.model = FrictionModel::Saturated;
        let b = f.torque(&qd);
        assert!((a - b).amax() < 1e-12);
        assert!((b - Vector3::new(9.0, -18.0, 12.0)).amax() < 1e-12);
    }
}
