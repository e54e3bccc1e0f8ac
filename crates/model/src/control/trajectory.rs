//! Workspace references: the reconstructed closed path of docs/control.md
//! ("The experiment"), a quintic point-to-point move, and an external reference
//! taken from inputs. Each yields position, velocity and acceleration.

use crate::physics::trig::sin_cos;
use crate::physics::ParamError;
use core::f64::consts::PI;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// A reference sample: Xd, Xd_dot, Xd_ddot.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RefSample {
    pub x: Vector3<f64>,
    pub v: Vector3<f64>,
    pub a: Vector3<f64>,
}

/// Which reference the controller follows (FMI Integer `reference`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ReferenceKind {
    /// 1: the closed path [`PathParams`].
    Path,
    /// 2: the quintic point-to-point move [`QuinticParams`].
    Quintic,
    /// 3: positions/velocities (/accelerations) from the inputs `Xd_in`,
    /// `Xd_dot_in` (`Xd_ddot_in`).
    External,
}

impl ReferenceKind {
    pub fn code(self) -> i32 {
        match self {
            ReferenceKind::Path => 1,
            ReferenceKind::Quintic => 2,
            ReferenceKind::External => 3,
        }
    }
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            1 => Some(ReferenceKind::Path),
            2 => Some(ReferenceKind::Quintic),
            3 => Some(ReferenceKind::External),
            _ => None,
        }
    }
}

/// `Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt)`, `w = 2 pi / period`.
/// Default: c = (0.5, 0, 0.3) m, A = (0.2, 0.2, 0.1) m, period 10 s (the
/// reconstruction of the paper's Figures 2-3 in docs/control.md, "The experiment").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PathParams {
    /// FMI `path_centre[i]`, m.
    pub centre: Vector3<f64>,
    /// FMI `path_amplitude[i]`, m.
    pub amplitude: Vector3<f64>,
    /// FMI `path_period`, s.
    pub period: f64,
}

impl Default for PathParams {
    fn default() -> Self {
        PathParams {
            centre: Vector3::new(0.5, 0.0, 0.3),
            amplitude: Vector3::new(0.2, 0.2, 0.1),
            period: 10.0,
        }
    }
}

impl PathParams {
    #[inline]
    pub fn sample(&self, t: f64) -> RefSample {
        let w = 2.0 * PI / self.period;
        let (s, c) = sin_cos(w * t);
        // sin/cos of 2wt by the double-angle identities instead of a second
        // sin_cos (absolute difference a few 1e-16: the test
        // `double_angle_matches_a_second_sin_cos`).
        let (s2, c2) = double_angle(s, c);
        let a = &self.amplitude;
        RefSample {
            x: self.centre + Vector3::new(a[0] * c, a[1] * s, a[2] * s2),
            v: Vector3::new(-a[0] * w * s, a[1] * w * c, 2.0 * a[2] * w * c2),
            a: Vector3::new(
                -a[0] * w * w * c,
                -a[1] * w * w * s,
                -4.0 * a[2] * w * w * s2,
            ),
        }
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        crate::physics::params::each("path_centre", &self.centre, finite)?;
        crate::physics::params::each("path_amplitude", &self.amplitude, finite)?;
        positive("path_period", self.period)
    }
}

/// `(sin 2x, cos 2x)` from `(sin x, cos x)`. `(c - s)(c + s)` rather than
/// `1 - 2 s^2`: its absolute error stays at rounding level for every x
/// (both factors are exact or nearly so where they are small).
#[inline]
fn double_angle(s: f64, c: f64) -> (f64, f64) {
    (2.0 * s * c, (c - s) * (c + s))
}

/// A straight move from `start` to `end` with the quintic timing
/// `s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`, `tau = (t - t0) / duration`,
/// clamped to [0, 1] (rest before and after; velocity and acceleration
/// zero at both ends).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct QuinticParams {
    /// FMI `p2p_start[i]`, m.
    pub start: Vector3<f64>,
    /// FMI `p2p_end[i]`, m.
    pub end: Vector3<f64>,
    /// FMI `p2p_t0`, s.
    pub t0: f64,
    /// FMI `p2p_duration`, s.
    pub duration: f64,
}

impl Default for QuinticParams {
    fn default() -> Self {
        // From the path's start point across its circle, in 3 s.
        QuinticParams {
            start: Vector3::new(0.7, 0.0, 0.3),
            end: Vector3::new(0.4, 0.2, 0.4),
            t0: 1.0,
            duration: 3.0,
        }
    }
}

impl QuinticParams {
    pub fn sample(&self, t: f64) -> RefSample {
        let tau = ((t - self.t0) / self.duration).clamp(0.0, 1.0);
        let moving = t > self.t0 && t < self.t0 + self.duration;
        let (t2, t3) = (tau * tau, tau * tau * tau);
        let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
        let (ds, dds) = if moving {
            (
                30.0 * t2 * (1.0 - tau) * (1.0 - tau) / self.duration,
                60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (self.duration * self.duration),
            )
        } else {
            (0.0, 0.0)
        };
        let delta = self.end - self.start;
        RefSample {
            x: self.start + delta * s,
            v: delta * ds,
            a: delta * dds,
        }
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        crate::physics::params::each("p2p_start", &self.start, finite)?;
        crate::physics::params::each("p2p_end", &self.end, finite)?;
        crate::physics::params::finite("p2p_t0", self.t0)?;
        positive("p2p_duration", self.duration)
    }
}

/// The reference selection with the parameters of every kind (so that a
/// master can switch `reference` without re-entering the others).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReferenceParams {
    pub kind: ReferenceKind,
    pub path: PathParams,
    pub quintic: QuinticParams,
}

impl Default for ReferenceParams {
    fn default() -> Self {
        ReferenceParams {
            kind: ReferenceKind::Path,
            path: PathParams::default(),
            quintic: QuinticParams::default(),
        }
    }
}

impl ReferenceParams {
    /// The reference at t; `external` is used when the kind is External.
    #[inline]
    pub fn sample(&self, t: f64, external: &RefSample) -> RefSample {
        match self.kind {
            ReferenceKind::Path => self.path.sample(t),
            ReferenceKind::Quintic => self.quintic.sample(t),
            ReferenceKind::External => *external,
        }
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        self.path.validate()?;
        self.quintic.validate()
    }
}

use crate::physics::params::{finite, positive};

#[cfg(test)]
mod tests {
    use super::*;

    fn check_derivatives(f: impl Fn(f64) -> RefSample, ts: &[f64]) {
        let h = 1e-5;
        for &t in ts {
            let (p, m, c) = (f(t + h), f(t - h), f(t));
            let v = (p.x - m.x) / (2.0 * h);
            let a = (p.v - m.v) / (2.0 * h);
            assert!((v - c.v).amax() < 1e-7, "velocity at {t}");
            assert!((a - c.a).amax() < 1e-6, "acceleration at {t}");
        }
    }

    #[test]
    fn path_derivatives_and_start_point() {
        let p = PathParams::default();
        check_derivatives(|t| p.sample(t), &[0.0, 0.7, 2.5, 6.1, 9.99]);
        assert!((p.sample(0.0).x - Vector3::new(0.7, 0.0, 0.3)).amax() < 1e-15);
        assert!((p.sample(10.0).x - p.sample(0.0).x).amax() < 1e-12);
    }

    #[test]
    fn double_angle_matches_a_second_sin_cos() {
        let mut worst: f64 = 0.0;
        for k in 0..200_000 {
            // Over many periods of the default path and a few far ones.
            let x = k as f64 * 1.234_567e-3 - 20.0 + if k % 7 == 0 { 1e4 } else { 0.0 };
            let (s, c) = x.sin_cos();
            let (s2, c2) = double_angle(s, c);
            let (s2d, c2d) = (2.0 * x).sin_cos();
            worst = worst.max((s2 - s2d).abs()).max((c2 - c2d).abs());
        }
        assert!(worst <= 6e-16, "{worst:e}");
        // And the path itself against the formula with the second sin_cos.
        let p = PathParams::default();
        for k in 0..10_000 {
            let t = k as f64 * 1.37e-3;
            let w = 2.0 * PI / p.period;
            let (s2, c2) = (2.0 * w * t).sin_cos();
            let r = p.sample(t);
            assert!((r.x[2] - (p.centre[2] + p.amplitude[2] * s2)).abs() <= 1e-16);
            assert!((r.v[2] - 2.0 * p.amplitude[2] * w * c2).abs() <= 1e-16);
        }
    }

    #[test]
    fn quintic_derivatives_rest_and_ends() {
        let q = QuinticParams::default();
        check_derivatives(|t| q.sample(t), &[1.3, 2.0, 2.5, 3.9]);
        assert_eq!(q.sample(0.0).x, q.start);
        assert!((q.sample(10.0).x - q.end).amax() < 1e-15);
        assert_eq!(q.sample(0.5).v, Vector3::zeros());
        let mid = q.sample(2.5);
        assert!((mid.x - (q.start + q.end) / 2.0).amax() < 1e-12);
    }

    #[test]
    fn codes_round_trip_and_validation_names() {
        for k in [
            ReferenceKind::Path,
            ReferenceKind::Quintic,
            ReferenceKind::External,
        ] {
            assert_eq!(ReferenceKind::from_code(k.code()), Some(k));
        }
        assert_eq!(ReferenceKind::from_code(0), None);
        let mut r = ReferenceParams::default();
        r.path.period = 0.0;
        assert_eq!(r.validate().unwrap_err().name.to_string(), "path_period");
        let mut r = ReferenceParams::default();
        r.quintic.end[1] = f64::NAN;
        assert_eq!(r.validate().unwrap_err().name.to_string(), "p2p_end[2]");
    }
}
