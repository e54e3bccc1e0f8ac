//! The model-based torque controller the paper's claims are measured
//! against ("traditional torque-based methods require precise dynamic
//! modelling"): computed torque, i.e. inverse dynamics on a nominal model
//! of the arm, its motors and its friction, with joint feedback:
//! ```text
//! q_d = IK(X_d),  qd_d = J^-1 Xd_dot,  qdd_d = J^-1 (Xd_ddot - Jdot qd_d)   (J, Jdot at q_d)
//! e = q_d - q,  edot = qd_d - qd
//! a = qdd_d + Kd edot + Kp e + Ki int(e)
//! tau = (D^(q) + Jm^/r^^2) a + C^(q, qd) qd + G^(q) + (Bm^/r^^2) qd + F^(qd)
//! F^(qd) = Fv^ qd + Fc^ tanh(qd / v_eps^)
//! ```
//! The hats are the controller's nominal values: the plant's parameters by
//! default. `Jm^/r^^2` and `Bm^/r^^2` are the rotors' inertia and damping as
//! the joint sees them through the gears, as in the plant's torque modes
//! (docs/physics.md). With the nominal model equal to the plant and an
//! ideal torque drive the joint errors then obey, joint by joint,
//! `e''' + Kd e'' + Kp e' + Ki e = 0` (in the integral of e): the linear
//! error dynamics the gains are designed for (the test
//! `on_the_exact_model_the_error_dynamics_are_the_designed_ones`).
//!
//! The integral term is there for what the nominal model gets wrong (a
//! payload, friction, gravity): without it a model error leaves a
//! steady joint error of `D^-1 (model error) / Kp`; on the exact model it
//! changes nothing, the three poles being placed together. It is frozen
//! while the command saturates when `anti_windup` is on (conditional
//! integration, as the other controllers).
//!
//! Tuning rule ([`ComputedTorqueParams::tuned`]): the three closed-loop
//! poles of each joint at `-omega`, `s^3 + Kd s^2 + Kp s + Ki = (s +
//! omega)^3`: `Kd = 3 omega`, `Kp = 3 omega^2`, `Ki = omega^3`, the same
//! for every joint because the inverse dynamics has decoupled them. The
//! default `omega` = [`DEFAULT_BANDWIDTH`] = 40 rad/s (Kp = 4800 1/s^2,
//! Kd = 120 1/s, Ki = 64000 1/s^3) was chosen by measurement on the PI
//! current-drive loop (docs/control.md, "The computed-torque controller";
//! `cargo run --release --example computed_torque_tuning`): the largest
//! omega measured at which the command's roughness under the robustness
//! runs' measurement noise stays near the floor the friction compensation
//! sets (1.6 N m at 10-30 rad/s, 1.8 at 40, 2.7 at 60); the error keeps
//! falling with omega.
//!
//! It measures q and qd, as the torque baseline.

use super::joint_space::{joint_reference, wrap_first, JointReference};
use super::trajectory::{RefSample, ReferenceKind, ReferenceParams};
use super::{check_finite, check_step, check_time, ControlError};
use crate::physics::params::{each, non_negative, positive};
use crate::physics::{ArmParams, Elbow, Geometry, ParamError};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The closed-loop bandwidth of the default tuning, rad/s (the module
/// docs: chosen by measurement on the current-drive loop).
pub const DEFAULT_BANDWIDTH: f64 = 40.0;

/// Parameters of the computed-torque controller. Field docs give the FMI
/// names; index i is the joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComputedTorqueParams {
    /// `Kp[i]`, 1/s^2.
    pub kp: Vector3<f64>,
    /// `Kd[i]`, 1/s.
    pub kd: Vector3<f64>,
    /// `Ki[i]`, 1/s^3.
    pub ki: Vector3<f64>,
    /// `tau_max[i]`, N m: command limit (default the plant's stall torque
    /// `(Km/r) u_max / R` = 137.9 N m).
    pub tau_max: Vector3<f64>,
    /// The nominal arm, the plant's names with `_hat`: geometry `d1_hat
    /// a2_hat a3_hat` (also the IK's and J's), links `m_hat lc_hat Ixx_hat
    /// Iyy_hat Izz_hat`, motors `Jm_hat Bm_hat r_hat`, friction `Fv_hat
    /// Fc_hat v_eps_hat` (with its regularisation, tanh by default),
    /// `g_hat`. Its R, L, Kb, Km and u_max are not used by the law.
    pub model: ArmParams,
    /// `elbow`: IK branch, matching the plant's initial configuration.
    pub elbow: Elbow,
    /// `anti_windup`: freeze the integral while the command saturates.
    pub anti_windup: bool,
    /// `reference` and the trajectories' parameters.
    pub reference: ReferenceParams,
}

impl ComputedTorqueParams {
    /// The tuning rule of the module docs, closed-loop poles at `-omega`
    /// (rad/s), on the nominal model `model` (its tau_max as the limit).
    pub fn tuned(model: &ArmParams, omega: f64) -> Self {
        ComputedTorqueParams {
            kp: Vector3::repeat(3.0 * omega * omega),
            kd: Vector3::repeat(3.0 * omega),
            ki: Vector3::repeat(omega * omega * omega),
            tau_max: model.tau_max(),
            model: model.clone(),
            elbow: Elbow::Up,
            anti_windup: true,
            reference: ReferenceParams::default(),
        }
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        each("Kp", &self.kp, non_negative)?;
        each("Kd", &self.kd, non_negative)?;
        each("Ki", &self.ki, non_negative)?;
        each("tau_max", &self.tau_max, positive)?;
        // The nominal arm has the plant's rules, under the nominal names.
        self.model.validate().map_err(|e| ParamError {
            name: e.name.nominal(),
            ..e
        })?;
        self.reference.validate()
    }

    /// The nominal geometry `d1_hat a2_hat a3_hat`.
    pub fn geometry(&self) -> Geometry {
        self.model.geometry()
    }
}

impl Default for ComputedTorqueParams {
    fn default() -> Self {
        ComputedTorqueParams::tuned(&ArmParams::paper_default(), DEFAULT_BANDWIDTH)
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ComputedTorqueInputs {
    /// `q[i]`, rad.
    pub q: Vector3<f64>,
    /// `qd[i]`, rad/s.
    pub qd: Vector3<f64>,
    /// `Xd_in[i]`, `Xd_dot_in[i]`, `Xd_ddot_in[i]` (external reference).
    pub xd_in: Vector3<f64>,
    pub xd_dot_in: Vector3<f64>,
    pub xd_ddot_in: Vector3<f64>,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ComputedTorqueOutputs {
    /// `tau[i]`, N m: clamped joint torques.
    pub tau: Vector3<f64>,
    /// `Xd[i]`, m: reference position at t.
    pub xd: Vector3<f64>,
    /// `q_d[i]`, rad: desired joint positions.
    pub q_d: Vector3<f64>,
    /// `e[i]`, rad: joint errors q_d - q.
    pub e: Vector3<f64>,
    pub saturated: bool,
}

/// The controller's whole state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComputedTorqueSnapshot {
    /// Integral of the joint error, rad s.
    pub int_e: Vector3<f64>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ComputedTorque {
    params: ComputedTorqueParams,
    geometry: Geometry,
    /// `Jm^/r^^2` and `Bm^/r^^2`, computed once.
    reflected_inertia: Vector3<f64>,
    reflected_damping: Vector3<f64>,
    state: ComputedTorqueSnapshot,
}

impl ComputedTorque {
    pub fn new(params: ComputedTorqueParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(ComputedTorque {
            geometry: params.geometry(),
            reflected_inertia: params.model.reflected_inertia(),
            reflected_damping: params.model.reflected_damping(),
            state: ComputedTorqueSnapshot {
                int_e: Vector3::zeros(),
            },
            params,
        })
    }

    pub fn params(&self) -> &ComputedTorqueParams {
        &self.params
    }

    pub fn reset(&mut self) {
        self.state.int_e = Vector3::zeros();
    }

    pub fn snapshot(&self) -> ComputedTorqueSnapshot {
        self.state
    }

    pub fn restore(&mut self, s: &ComputedTorqueSnapshot) {
        self.state = *s;
    }

    /// The command for [t, t + h] without advancing the state.
    pub fn output(
        &self,
        t: f64,
        inputs: &ComputedTorqueInputs,
    ) -> Result<ComputedTorqueOutputs, ControlError> {
        check_time(t)?;
        self.evaluate(t, inputs)
    }

    /// The command for [t, t + h], then the integral advanced over h.
    pub fn step(
        &mut self,
        t: f64,
        h: f64,
        inputs: &ComputedTorqueInputs,
    ) -> Result<ComputedTorqueOutputs, ControlError> {
        check_step(t, h)?;
        let out = self.evaluate(t, inputs)?;
        if !(out.saturated && self.params.anti_windup) {
            self.state.int_e += out.e * h;
        }
        Ok(out)
    }

    fn evaluate(
        &self,
        t: f64,
        inputs: &ComputedTorqueInputs,
    ) -> Result<ComputedTorqueOutputs, ControlError> {
        check_finite("q", &inputs.q)?;
        check_finite("qd", &inputs.qd)?;
        let p = &self.params;
        if p.reference.kind == ReferenceKind::External {
            check_finite("Xd_in", &inputs.xd_in)?;
            check_finite("Xd_dot_in", &inputs.xd_dot_in)?;
            check_finite("Xd_ddot_in", &inputs.xd_ddot_in)?;
        }
        let r = p.reference.sample(
            t,
            &RefSample {
                x: inputs.xd_in,
                v: inputs.xd_dot_in,
                a: inputs.xd_ddot_in,
            },
        );
        let g = &self.geometry;
        let JointReference { q_d, qd_d, trig } = joint_reference(g, p.elbow, &r)?;
        let jdot_qd = g.jacobian_dot(&q_d, &qd_d) * qd_d;
        let qdd_d = g
            .solve_jacobian_trig(&trig, &(r.a - jdot_qd))
            .map_err(ControlError::Singular)?;
        let mut e = q_d - inputs.q;
        wrap_first(&mut e);
        let edot = qd_d - inputs.qd;
        let a = qdd_d
            + p.kd.component_mul(&edot)
            + p.kp.component_mul(&e)
            + p.ki.component_mul(&self.state.int_e);
        let m = &p.model;
        // D a + C qd + G from one evaluation of the shared trigonometry
        // (`C qd` as a vector: no matrix product).
        let terms = m.links.equation_terms(&inputs.q, &inputs.qd, m.g);
        let tau_raw = terms.mass * a
            + self.reflected_inertia.component_mul(&a)
            + terms.coriolis_torque
            + terms.gravity
            + self.reflected_damping.component_mul(&inputs.qd)
            + m.friction.torque(&inputs.qd);
        if !tau_raw.iter().all(|x| x.is_finite()) {
            return Err(ControlError::NonFiniteCommand);
        }
        let saturated = (0..3).any(|i| tau_raw[i].abs() > p.tau_max[i]);
        let tau = Vector3::from_fn(|i, _| tau_raw[i].clamp(-p.tau_max[i], p.tau_max[i]));
        Ok(ComputedTorqueOutputs {
            tau,
            xd: r.x,
            q_d,
            e,
            saturated,
        })
    }
}

impl super::Law for ComputedTorque {
    type Params = ComputedTorqueParams;
    type Inputs = ComputedTorqueInputs;
    type Outputs = ComputedTorqueOutputs;
    const STATE_LEN: usize = 3;

    #[inline]
    fn new(params: ComputedTorqueParams) -> Result<Self, ParamError> {
        ComputedTorque::new(params)
    }

    #[inline]
    fn output(
        &self,
        t: f64,
        inputs: &ComputedTorqueInputs,
    ) -> Result<ComputedTorqueOutputs, ControlError> {
        ComputedTorque::output(self, t, inputs)
    }

    #[inline]
    fn step(
        &mut self,
        t: f64,
        h: f64,
        inputs: &ComputedTorqueInputs,
    ) -> Result<ComputedTorqueOutputs, ControlError> {
        ComputedTorque::step(self, t, h, inputs)
    }

    fn save(&self, out: &mut [f64]) {
        out.copy_from_slice(self.snapshot().int_e.as_slice());
    }

    fn load(&mut self, s: &[f64]) {
        self.restore(&ComputedTorqueSnapshot {
            int_e: Vector3::from_column_slice(s),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::{
        Actuation, DisturbanceProfile, JointState, Plant, PlantConfig, PlantInputs,
    };
    use nalgebra::{Matrix3, SVector};

    fn on_reference(t: f64) -> (ComputedTorque, ComputedTorqueInputs) {
        let c = ComputedTorque::new(ComputedTorqueParams::default()).unwrap();
        let r = c.params().reference.path.sample(t);
        let g = c.params().geometry();
        let q = g.inverse(&r.x, Elbow::Up).unwrap();
        let qd = g.solve_jacobian(&q, &r.v).unwrap();
        (
            c,
            ComputedTorqueInputs {
                q,
                qd,
                ..Default::default()
            },
        )
    }

    #[test]
    fn the_default_gains_are_the_documented_ones() {
        let p = ComputedTorqueParams::default();
        assert_eq!(p.kp, Vector3::repeat(4800.0));
        assert_eq!(p.kd, Vector3::repeat(120.0));
        assert_eq!(p.ki, Vector3::repeat(64000.0));
        assert_eq!(p.model, ArmParams::paper_default());
        assert_eq!(p.tau_max, ArmParams::paper_default().tau_max());
    }

    /// The law, off the reference, equals the rigid-body inverse dynamics
    /// of `physics::dynamics` (the matrix form) plus the rotors' reflected
    /// inertia and damping and the friction, assembled here independently,
    /// with qdd_d from the Jacobian's inverse matrix.
    #[test]
    fn the_law_is_inverse_dynamics_plus_rotors_and_friction() {
        let (mut c, mut inp) = on_reference(1.3);
        inp.q += Vector3::new(0.02, -0.03, 0.01);
        inp.qd += Vector3::new(-0.2, 0.1, 0.3);
        c.restore(&ComputedTorqueSnapshot {
            int_e: Vector3::new(1e-3, -2e-3, 5e-4),
        });
        let t = 1.3;
        let out = c.output(t, &inp).unwrap();
        assert!(!out.saturated, "{out:?}");
        let p = c.params();
        let arm = &p.model;
        let g = p.geometry();
        let r = p.reference.path.sample(t);
        let q_d = g.inverse(&r.x, Elbow::Up).unwrap();
        let jinv: Matrix3<f64> = g.jacobian_inverse(&q_d).unwrap();
        let qd_d = jinv * r.v;
        let qdd_d = jinv * (r.a - g.jacobian_dot(&q_d, &qd_d) * qd_d);
        let e = q_d - inp.q;
        let edot = qd_d - inp.qd;
        let a = qdd_d
            + p.kd.component_mul(&edot)
            + p.kp.component_mul(&e)
            + p.ki.component_mul(&c.snapshot().int_e);
        let fric = Vector3::from_fn(|i, _| {
            arm.friction.fv[i] * inp.qd[i]
                + arm.friction.fc[i] * (inp.qd[i] / arm.friction.v_eps).tanh()
        });
        let want = arm.links.inverse_dynamics(&inp.q, &inp.qd, &a, arm.g)
            + arm.reflected_inertia().component_mul(&a)
            + arm.reflected_damping().component_mul(&inp.qd)
            + fric;
        assert!(
            (out.tau - want).amax() <= 1e-9 * want.amax(),
            "{} against {want}",
            out.tau
        );
        assert!((out.e - e).amax() < 1e-12 && (out.q_d - q_d).amax() < 1e-12);
        // On the reference (e = 0, edot = 0, no integral) the command is
        // the feed-forward alone: the inverse dynamics along the path.
        let (c, inp) = on_reference(t);
        let ff = c.output(t, &inp).unwrap().tau;
        let want = arm.links.inverse_dynamics(&inp.q, &inp.qd, &qdd_d, arm.g)
            + arm.reflected_inertia().component_mul(&qdd_d)
            + arm.reflected_damping().component_mul(&inp.qd)
            + arm.friction.torque(&inp.qd);
        assert!(
            (ff - want).amax() <= 1e-9 * want.amax(),
            "{ff} against {want}"
        );
    }

    /// The closed loop on a plant equal to the nominal model, with the
    /// ideal torque drive (actuation 2), no disturbance and a fine control
    /// step h, against the designed linear error dynamics `z''' + Kd z'' +
    /// Kp z' + Ki z = 0` (z = int(e)) from the same initial error,
    /// integrated with RK4: returns the largest gap in e over 1 s and the
    /// error at 1 s.
    fn gap_to_the_designed_dynamics(h: f64) -> (f64, Vector3<f64>) {
        // Poles at -10 rad/s: a slow, visible transient over 1 s.
        let mut p = ComputedTorqueParams::tuned(&ArmParams::paper_default(), 10.0);
        p.tau_max = Vector3::repeat(1e6);
        let mut c = ComputedTorque::new(p.clone()).unwrap();
        let g = p.geometry();
        let r0 = p.reference.path.sample(0.0);
        let q_d0 = g.inverse(&r0.x, Elbow::Up).unwrap();
        let qd_d0 = g.solve_jacobian(&q_d0, &r0.v).unwrap();
        let e0 = Vector3::new(0.02, -0.03, 0.025);
        let edot0 = Vector3::new(-0.1, 0.05, 0.08);
        let config = PlantConfig {
            arm: p.model.clone(),
            actuation: Actuation::Torque,
            disturbance: DisturbanceProfile::None,
            initial: JointState {
                q: q_d0 - e0,
                qd: qd_d0 - edot0,
                i: Vector3::zeros(),
            },
            ..Default::default()
        };
        let mut plant = Plant::new(config).unwrap();
        // The linear model per joint, state (z, e, edot).
        let rhs = |x: &SVector<f64, 9>| {
            SVector::<f64, 9>::from_fn(|k, _| {
                let i = k / 3;
                match k % 3 {
                    0 | 1 => x[k + 1],
                    _ => -p.kd[i] * x[k] - p.kp[i] * x[k - 1] - p.ki[i] * x[k - 2],
                }
            })
        };
        let mut x = SVector::<f64, 9>::from_fn(|k, _| match k % 3 {
            0 => 0.0,
            1 => e0[k / 3],
            _ => edot0[k / 3],
        });
        let mut worst = 0.0f64;
        for k in 0..(1.0 / h).round() as usize {
            let t = k as f64 * h;
            let s = plant.state();
            let inputs = ComputedTorqueInputs {
                q: s.q,
                qd: s.qd,
                ..Default::default()
            };
            let out = c.step(t, h, &inputs).unwrap();
            worst = worst.max((out.e - Vector3::new(x[1], x[4], x[7])).amax());
            let tau = out.tau;
            plant
                .step(
                    &PlantInputs {
                        tau,
                        ..Default::default()
                    },
                    h,
                )
                .unwrap();
            let k1 = rhs(&x);
            let k2 = rhs(&(x + k1 * (h / 2.0)));
            let k3 = rhs(&(x + k2 * (h / 2.0)));
            let k4 = rhs(&(x + k3 * h));
            x += (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (h / 6.0);
        }
        let r = p.reference.path.sample(1.0);
        let e_end = g.inverse(&r.x, Elbow::Up).unwrap() - plant.state().q;
        (worst, e_end)
    }

    /// A sign error in any term (e, edot, the feed-forward, the reflected
    /// rotor) leaves the error away from the linear solution or diverging.
    /// What remains on the exact model is the hold of the command over h,
    /// mostly through the steep Coulomb term (slope Fc / v_eps = 800 N m
    /// s/rad where qd3 crosses zero, twice in the first 0.2 s): measured
    /// 1.6e-4 rad at h = 0.1 ms, 7.9e-5 at 0.05 ms, 1.5e-5 at 0.01 ms, of
    /// first order in h, as a hold is. So the test wants the gap small and
    /// halving with h; a wrong model leaves a gap that does not shrink.
    #[test]
    fn on_the_exact_model_the_error_dynamics_are_the_designed_ones() {
        let (coarse, e_end) = gap_to_the_designed_dynamics(1e-4);
        let (fine, _) = gap_to_the_designed_dynamics(5e-5);
        // The errors start at 3e-2 rad and have decayed by t = 1 s.
        assert!(e_end.amax() < 1e-3, "{e_end}");
        assert!(
            coarse < 2e-4,
            "largest gap to the linear error dynamics {coarse:e} rad"
        );
        assert!(
            (0.4..0.6).contains(&(fine / coarse)),
            "the gap does not shrink like h: {coarse:e} at h = 0.1 ms, {fine:e} at 0.05 ms"
        );
    }

    #[test]
    fn on_the_reference_errors_push_back() {
        let (c, mut inp) = on_reference(0.0);
        let ff = c.output(0.0, &inp).unwrap().tau;
        inp.q[1] += 0.01;
        let out = c.output(0.0, &inp).unwrap();
        // e2 = -0.01 asks for a negative acceleration of joint 2.
        assert!(out.e[1] < 0.0 && out.tau[1] < ff[1], "{out:?} {ff}");
    }

    #[test]
    fn the_integral_freezes_while_saturated_and_snapshots_round_trip() {
        let (mut c, mut inp) = on_reference(0.0);
        inp.q[1] -= 0.5;
        let out = c.step(0.0, 1e-3, &inp).unwrap();
        assert!(
            out.saturated && out.tau[1] == c.params().tau_max[1],
            "{out:?}"
        );
        assert_eq!(c.snapshot().int_e, Vector3::zeros());
        let mut p = c.params().clone();
        p.anti_windup = false;
        let mut free = ComputedTorque::new(p).unwrap();
        free.step(0.0, 1e-3, &inp).unwrap();
        assert!(free.snapshot().int_e[1] > 0.0);

        let (mut c, mut inp) = on_reference(0.0);
        inp.q[2] += 0.01;
        c.step(0.0, 1e-3, &inp).unwrap();
        let snap = c.snapshot();
        let mut a = c.clone();
        let ra: Vec<_> = (1..40)
            .map(|k| a.step(k as f64 * 1e-3, 1e-3, &inp).unwrap())
            .collect();
        c.reset();
        assert_eq!(c.snapshot().int_e, Vector3::zeros());
        c.restore(&snap);
        let rc: Vec<_> = (1..40)
            .map(|k| c.step(k as f64 * 1e-3, 1e-3, &inp).unwrap())
            .collect();
        assert_eq!(ra, rc);
        assert_eq!(a, c);
    }

    #[test]
    fn bad_inputs_and_parameters_are_refused_by_name() {
        let (mut c, mut inp) = on_reference(0.0);
        let before = c.snapshot();
        inp.qd[2] = f64::NAN;
        assert_eq!(
            c.step(0.0, 1e-3, &inp).unwrap_err().to_string(),
            "input qd[3] is not finite"
        );
        assert_eq!(c.snapshot(), before);
        inp.qd[2] = 0.0;
        inp.q[0] = f64::INFINITY;
        assert!(matches!(
            c.output(0.0, &inp),
            Err(ControlError::NonFiniteInput {
                name: "q",
                index: 0
            })
        ));
        assert!(matches!(
            c.step(0.0, 0.0, &inp),
            Err(ControlError::BadTime { .. })
        ));
        let mut p = ComputedTorqueParams::default();
        p.reference.kind = ReferenceKind::External;
        let c = ComputedTorque::new(p).unwrap();
        let (_, mut inp) = on_reference(0.0);
        inp.xd_in = Vector3::new(0.6, 0.0, 0.4);
        inp.xd_ddot_in[1] = f64::NAN;
        assert!(matches!(
            c.output(0.0, &inp),
            Err(ControlError::NonFiniteInput {
                name: "Xd_ddot_in",
                index: 1
            })
        ));
        inp.xd_ddot_in[1] = 0.0;
        inp.xd_in = Vector3::new(3.0, 0.0, 0.5);
        assert!(matches!(
            c.output(0.0, &inp),
            Err(ControlError::Unreachable(_))
        ));

        type Mutation = Box<dyn Fn(&mut ComputedTorqueParams)>;
        let cases: Vec<(&str, Mutation)> = vec![
            ("Kp[2]", Box::new(|p| p.kp[1] = -1.0)),
            ("Kd[1]", Box::new(|p| p.kd[0] = f64::NAN)),
            ("Ki[3]", Box::new(|p| p.ki[2] = f64::INFINITY)),
            ("tau_max[3]", Box::new(|p| p.tau_max[2] = 0.0)),
            ("m_hat[2]", Box::new(|p| p.model.links.m[1] = 0.0)),
            ("a2_hat", Box::new(|p| p.model.links.a2 = -0.5)),
            ("r_hat[1]", Box::new(|p| p.model.motors.gear[0] = 0.0)),
            ("Jm_hat[3]", Box::new(|p| p.model.motors.jm[2] = -1e-5)),
            ("v_eps_hat", Box::new(|p| p.model.friction.v_eps = 0.0)),
            ("g_hat", Box::new(|p| p.model.g = f64::NAN)),
            (
                "Ixx_hat[2], Iyy_hat[2], Izz_hat[2]",
                Box::new(|p| p.model.links.ixx[1] = 1.0),
            ),
            ("path_period", Box::new(|p| p.reference.path.period = 0.0)),
        ];
        for (name, mutate) in cases {
            let mut p = ComputedTorqueParams::default();
            mutate(&mut p);
            let e = ComputedTorque::new(p).unwrap_err();
            assert_eq!(e.name.to_string(), name, "{e}");
        }
    }
}
