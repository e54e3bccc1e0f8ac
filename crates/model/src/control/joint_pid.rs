//! The industrial default a user compares against: a decentralised
//! joint-space PID per motor with voltage output, on the same reference as
//! the other controllers:
//! ```text
//! q_d = IK(X_d),  qd_d = J^-1 Xd_dot        (J at q_d, nominal geometry)
//! e = q_d - q,  edot = qd_d - qd
//! u = sat(Kp e + Ki int(e) + Kd edot, u_max)
//! ```
//! It measures q and qd. While the command saturates and `anti_windup` is
//! on, the integral of e is frozen (conditional integration, as the other
//! controllers' integrators).
//!
//! Tuning rule ([`JointPidParams::tuned`]): each joint seen from its motor,
//! with the current loop's electrical lag (L/R = 1.5 ms) neglected, is
//! `J_i qdd = k_i u - b_i qd + (load)`, with the voltage-to-torque gain
//! `k_i = Km / (r R)`, the back-EMF damping `b_i = Km Kb / (r^2 R)` and the
//! inertia `J_i = D_ii(q0) + Jm / r^2` (the arm's at the default initial
//! position plus the rotor's, reflected). The PID places the three
//! closed-loop poles of that model at `-omega`:
//! `J s^3 + (b + k Kd) s^2 + k Kp s + k Ki = J (s + omega)^3`, so
//! `Kp = 3 J omega^2 / k`, `Ki = J omega^3 / k`, `Kd = (3 J omega - b) / k`;
//! where the motor's own damping b is above `3 J omega` (joint 3 of the
//! default arm below 42 rad/s), `Kd = 0` and that joint is better damped
//! than the rule asks. The default is `omega` = [`DEFAULT_BANDWIDTH`] =
//! 40 rad/s: Kp = (1294, 1390, 267) V/rad, Ki = (17259, 18536, 3562)
//! V/(rad s), Kd = (25.4, 27.8, 0) V s/rad.

use super::joint_space::{joint_reference, wrap_first, JointReference};
use super::trajectory::{RefSample, ReferenceKind, ReferenceParams};
use super::{check_finite, check_step, check_time, ControlError};
use crate::physics::params::{each, non_negative, positive};
use crate::physics::{default_q0, ArmParams, Elbow, Geometry, ParamError};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The closed-loop bandwidth of the default tuning, rad/s: a factor of about
/// three below the arm's lightly damped electromechanical mode near
/// 130 rad/s (docs/control.md), far below the electrical pole near
/// 680 rad/s.
pub const DEFAULT_BANDWIDTH: f64 = 40.0;

/// Parameters of the joint PID. Field docs give the FMI names; index i is
/// the joint.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointPidParams {
    /// `Kp[i]`, V/rad.
    pub kp: Vector3<f64>,
    /// `Ki[i]`, V/(rad s).
    pub ki: Vector3<f64>,
    /// `Kd[i]`, V s/rad.
    pub kd: Vector3<f64>,
    /// `u_max`, V: command limit.
    pub u_max: f64,
    /// `d1_hat`, `a2_hat`, `a3_hat`: nominal geometry for IK and J.
    pub geometry: Geometry,
    /// `elbow`: IK branch, matching the plant's initial configuration.
    pub elbow: Elbow,
    /// `anti_windup`: freeze the integral while the command saturates.
    pub anti_windup: bool,
    /// `reference` and the trajectories' parameters.
    pub reference: ReferenceParams,
}

impl JointPidParams {
    /// The tuning rule of the module docs on `arm` with closed-loop
    /// bandwidth `omega` (rad/s).
    pub fn tuned(arm: &ArmParams, omega: f64) -> Self {
        let inertia = arm
            .links
            .rigid_body_terms(&default_q0(), &Vector3::zeros(), arm.g)
            .mass;
        let m = &arm.motors;
        let per_joint = |f: &dyn Fn(f64, f64, f64) -> f64| {
            Vector3::from_fn(|i, _| {
                let gain = m.km[i] / (m.gear[i] * m.resistance[i]);
                let damping = m.km[i] * m.kb[i] / (m.gear[i] * m.gear[i] * m.resistance[i]);
                let j = inertia[(i, i)] + m.jm[i] / (m.gear[i] * m.gear[i]);
                f(gain, damping, j)
            })
        };
        JointPidParams {
            kp: per_joint(&|k, _, j| 3.0 * j * omega * omega / k),
            ki: per_joint(&|k, _, j| j * (omega * omega * omega) / k),
            kd: per_joint(&|k, b, j| ((3.0 * j * omega - b) / k).max(0.0)),
            u_max: arm.u_max,
            geometry: arm.geometry(),
            elbow: Elbow::Up,
            anti_windup: true,
            reference: ReferenceParams::default(),
        }
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        each("Kp", &self.kp, non_negative)?;
        each("Ki", &self.ki, non_negative)?;
        each("Kd", &self.kd, non_negative)?;
        positive("u_max", self.u_max)?;
        positive("d1_hat", self.geometry.d1)?;
        positive("a2_hat", self.geometry.a2)?;
        positive("a3_hat", self.geometry.a3)?;
        self.reference.validate()
    }
}

impl Default for JointPidParams {
    fn default() -> Self {
        JointPidParams::tuned(&ArmParams::paper_default(), DEFAULT_BANDWIDTH)
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointPidInputs {
    /// `q[i]`, rad.
    pub q: Vector3<f64>,
    /// `qd[i]`, rad/s.
    pub qd: Vector3<f64>,
    /// `Xd_in[i]`, `Xd_dot_in[i]` (external reference).
    pub xd_in: Vector3<f64>,
    pub xd_dot_in: Vector3<f64>,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointPidOutputs {
    /// `u[i]`, V: clamped motor voltages.
    pub u: Vector3<f64>,
    /// `Xd[i]`, m: reference position at t.
    pub xd: Vector3<f64>,
    /// `q_d[i]`, rad: desired joint positions.
    pub q_d: Vector3<f64>,
    /// `e[i]`, rad: joint errors q_d - q.
    pub e: Vector3<f64>,
    pub saturated: bool,
}

/// The integral of the joint error, rad s: the controller's whole state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointPid {
    params: JointPidParams,
    integral: Vector3<f64>,
}

impl JointPid {
    pub fn new(params: JointPidParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(JointPid {
            params,
            integral: Vector3::zeros(),
        })
    }

    pub fn params(&self) -> &JointPidParams {
        &self.params
    }

    pub fn integral(&self) -> Vector3<f64> {
        self.integral
    }

    pub fn set_integral(&mut self, integral: Vector3<f64>) {
        self.integral = integral;
    }

    /// The command for [t, t + h] without advancing the state.
    pub fn output(&self, t: f64, inputs: &JointPidInputs) -> Result<JointPidOutputs, ControlError> {
        check_time(t)?;
        self.evaluate(t, inputs)
    }

    /// The command for [t, t + h], then the integral advanced over h.
    pub fn step(
        &mut self,
        t: f64,
        h: f64,
        inputs: &JointPidInputs,
    ) -> Result<JointPidOutputs, ControlError> {
        check_step(t, h)?;
        let out = self.evaluate(t, inputs)?;
        if !(out.saturated && self.params.anti_windup) {
            self.integral += out.e * h;
        }
        Ok(out)
    }

    fn evaluate(&self, t: f64, inputs: &JointPidInputs) -> Result<JointPidOutputs, ControlError> {
        check_finite("q", &inputs.q)?;
        check_finite("qd", &inputs.qd)?;
        let p = &self.params;
        if p.reference.kind == ReferenceKind::External {
            check_finite("Xd_in", &inputs.xd_in)?;
            check_finite("Xd_dot_in", &inputs.xd_dot_in)?;
        }
        let external = RefSample {
            x: inputs.xd_in,
            v: inputs.xd_dot_in,
            a: Vector3::zeros(),
        };
        let r = p.reference.sample(t, &external);
        let JointReference { q_d, qd_d, .. } = joint_reference(&p.geometry, p.elbow, &r)?;
        let mut e = q_d - inputs.q;
        wrap_first(&mut e);
        let edot = qd_d - inputs.qd;
        let raw =
            p.kp.component_mul(&e) + p.ki.component_mul(&self.integral) + p.kd.component_mul(&edot);
        if !raw.iter().all(|x| x.is_finite()) {
            return Err(ControlError::NonFiniteCommand);
        }
        let saturated = raw.iter().any(|x| x.abs() > p.u_max);
        Ok(JointPidOutputs {
            u: raw.map(|x| x.clamp(-p.u_max, p.u_max)),
            xd: r.x,
            q_d,
            e,
            saturated,
        })
    }
}

impl super::Law for JointPid {
    type Params = JointPidParams;
    type Inputs = JointPidInputs;
    type Outputs = JointPidOutputs;
    const STATE_LEN: usize = 3;

    #[inline]
    fn new(params: JointPidParams) -> Result<Self, ParamError> {
        JointPid::new(params)
    }

    #[inline]
    fn output(&self, t: f64, inputs: &JointPidInputs) -> Result<JointPidOutputs, ControlError> {
        JointPid::output(self, t, inputs)
    }

    #[inline]
    fn step(
        &mut self,
        t: f64,
        h: f64,
        inputs: &JointPidInputs,
    ) -> Result<JointPidOutputs, ControlError> {
        JointPid::step(self, t, h, inputs)
    }

    fn save(&self, out: &mut [f64]) {
        out.copy_from_slice(self.integral().as_slice());
    }

    fn load(&mut self, s: &[f64]) {
        self.set_integral(Vector3::from_column_slice(s));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn on_reference() -> (JointPid, JointPidInputs) {
        let p = JointPidParams::default();
        let r = p.reference.path.sample(0.0);
        let q = p.geometry.inverse(&r.x, Elbow::Up).unwrap();
        let qd = p.geometry.solve_jacobian(&q, &r.v).unwrap();
        let inputs = JointPidInputs {
            q,
            qd,
            ..Default::default()
        };
        (JointPid::new(p).unwrap(), inputs)
    }

    #[test]
    fn the_tuning_rule_places_the_poles() {
        let arm = ArmParams::paper_default();
        let p = JointPidParams::tuned(&arm, 20.0);
        let m = &arm.motors;
        let inertia = arm
            .links
            .rigid_body_terms(&default_q0(), &Vector3::zeros(), arm.g)
            .mass;
        for i in 0..3 {
            let k = m.km[i] / (m.gear[i] * m.resistance[i]);
            let b = m.km[i] * m.kb[i] / (m.gear[i] * m.gear[i] * m.resistance[i]);
            let j = inertia[(i, i)] + m.jm[i] / (m.gear[i] * m.gear[i]);
            // J s^3 + (b + k Kd) s^2 + k Kp s + k Ki = J (s + 20)^3, but
            // for a damping b above 3 J omega (joint 3), which Kd >= 0
            // cannot lower. (The default's 40 rad/s: the doc comment's
            // figures, `the_default_gains_are_the_documented_ones`.)
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
            assert!(close(b + k * p.kd[i], (3.0 * j * 20.0).max(b)), "joint {i}");
            assert!(close(k * p.kp[i], 3.0 * j * 400.0), "joint {i}");
            assert!(close(k * p.ki[i], j * 8000.0), "joint {i}");
        }
        assert!(p.validate().is_ok());
    }

    #[test]
    fn the_default_gains_are_the_documented_ones() {
        let p = JointPidParams::default();
        let round = |v: Vector3<f64>, k: f64| v.map(|x| (x * k).round() / k);
        assert_eq!(round(p.kp, 1.0), Vector3::new(1294.0, 1390.0, 267.0));
        assert_eq!(round(p.ki, 1.0), Vector3::new(17259.0, 18536.0, 3562.0));
        assert_eq!(round(p.kd, 10.0), Vector3::new(25.4, 27.8, 0.0));
    }

    #[test]
    fn on_the_reference_the_command_is_zero_and_errors_push_back() {
        let (c, mut inputs) = on_reference();
        let u = c.output(0.0, &inputs).unwrap().u;
        assert!(u.norm() < 1e-9, "{u}");
        inputs.q[1] += 0.01;
        let out = c.output(0.0, &inputs).unwrap();
        assert!(out.u[1] < 0.0 && !out.saturated, "{:?}", out);
    }

    #[test]
    fn the_integral_freezes_while_saturated() {
        let (mut c, mut inputs) = on_reference();
        inputs.q[1] -= 0.5;
        let out = c.step(0.0, 1e-3, &inputs).unwrap();
        assert!(out.saturated && out.u[1] == c.params().u_max, "{out:?}");
        assert_eq!(c.integral(), Vector3::zeros());
        let mut p = *c.params();
        p.anti_windup = false;
        let mut free = JointPid::new(p).unwrap();
        free.step(0.0, 1e-3, &inputs).unwrap();
        assert!(free.integral()[1] > 0.0);
    }

    #[test]
    fn errors_are_reported() {
        let (mut c, mut inputs) = on_reference();
        inputs.qd[0] = f64::NAN;
        assert!(matches!(
            c.step(0.0, 1e-3, &inputs),
            Err(ControlError::NonFiniteInput { name: "qd", .. })
        ));
        let mut p = JointPidParams::default();
        p.kp[1] = -1.0;
        assert_eq!(JointPid::new(p).unwrap_err().name.to_string(), "Kp[2]");
    }
}
