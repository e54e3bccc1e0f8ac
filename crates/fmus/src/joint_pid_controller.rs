//! JointPidController: the adapter between the FMI layer and
//! [`afsmc_model::control::JointPid`], a decentralised joint-space PID per
//! motor with voltage output (its tuning rule: the law's module docs).
//! Sampled-data, as the other controllers ([`Sampled`]).

use super::common::{self, NominalGeometry, ReferenceTrajectory};
use super::sampled::{Sampled, SampledLaw};
use crate::Vec3Values;
use afsmc_fmi2::declare::{var, Int, Real, Real3};
use afsmc_fmi2::units::*;
use afsmc_fmi2::{ModelError, ModelInfo, Table, Values};
use afsmc_model::control::{JointPid, JointPidInputs, JointPidOutputs, JointPidParams};
use afsmc_model::physics::{default_q0, Elbow};

afsmc_fmi2::variables! {
    fn variables() {
        let d = JointPidParams::default();
    }
    JOINT_POSITION: Real3 = var("q", "Measured joint position, joint").unit(&RAD).input(default_q0());
    JOINT_VELOCITY: Real3 = var("qd", "Measured joint velocity, joint").unit(&RAD_PER_SECOND).input([0.0; 3]);
    REFERENCE_POSITION: Real3 = common::reference_position_input();
    REFERENCE_VELOCITY: Real3 = common::reference_velocity_input();
    VOLTAGE: Real3 = var("u", "Motor voltage command for [t, t + h], clamped to u_max, motor")
        .unit(&VOLT).nominal(10.0).output();
    REFERENCE_OUT: Real3 = common::reference_output();
    DESIRED_JOINTS: Real3 = var("q_d", "Desired joint position IK(Xd) at t, joint").unit(&RAD).output();
    JOINT_ERROR: Real3 = var("e", "Joint error q_d - q at t, joint").unit(&RAD).output();
    PROPORTIONAL: Real3 = var("Kp", "Proportional gain, joint").unit(&V_PER_RAD).min(0.0).parameter(d.kp);
    INTEGRAL: Real3 = var("Ki", "Integral gain, joint").unit(&V_PER_RAD_S).min(0.0).parameter(d.ki);
    DERIVATIVE: Real3 = var("Kd", "Derivative gain, joint").unit(&V_S_PER_RAD).min(0.0).parameter(d.kd);
    VOLTAGE_LIMIT: Real = var("u_max", "Command limit").unit(&VOLT).above(0.0).parameter(d.u_max);
    GEOMETRY: NominalGeometry = common::nominal_geometry();
    TRAJECTORY: ReferenceTrajectory = common::reference_trajectory();
    ELBOW: Int = var("elbow", "Inverse-kinematics branch of q_d: 1 = elbow up, 2 = elbow down")
        .min(1.0).max(2.0).parameter(d.elbow.code());
    ANTI_WINDUP: Int = common::anti_windup(d.anti_windup);
    REFERENCE: Int = common::reference_selection();
}

/// The JointPidController FMU.
pub type JointPidController = Sampled<JointPid>;

fn params_from(v: &Values) -> Result<JointPidParams, ModelError> {
    Ok(JointPidParams {
        kp: v.vec3(PROPORTIONAL),
        ki: v.vec3(INTEGRAL),
        kd: v.vec3(DERIVATIVE),
        u_max: v[VOLTAGE_LIMIT],
        geometry: common::geometry_from(v, GEOMETRY),
        elbow: Elbow::from_code(v[ELBOW]).ok_or_else(|| ModelError::on("elbow", "unknown code"))?,
        anti_windup: v[ANTI_WINDUP] != 0,
        reference: common::reference_from(v, TRAJECTORY, REFERENCE)?,
    })
}

impl SampledLaw for JointPid {
    fn info() -> ModelInfo {
        common::model_info(
            "JointPidController",
            "Decentralised joint-space PID per motor with voltage output: feedback of q and qd, \
             the reference's inverse kinematics as set point",
            "Sampled-data controller: doStep(t, h) computes u for [t, t + h] from the inputs held \
             at t, then advances the integral of the joint error over h (frozen while u saturates \
             when anti_windup = 1). Default gains: pole placement at 40 rad/s on each joint's \
             motor model (docs/control.md).",
        )
    }

    fn table() -> Table {
        variables()
    }

    fn params(v: &Values) -> Result<JointPidParams, ModelError> {
        params_from(v)
    }

    #[inline]
    fn inputs(v: &Values) -> JointPidInputs {
        JointPidInputs {
            q: v.vec3(JOINT_POSITION),
            qd: v.vec3(JOINT_VELOCITY),
            xd_in: v.vec3(REFERENCE_POSITION),
            xd_dot_in: v.vec3(REFERENCE_VELOCITY),
        }
    }

    #[inline]
    fn publish(v: &mut Values, o: &JointPidOutputs) {
        v.set_vec3(VOLTAGE, &o.u);
        v.set_vec3(REFERENCE_OUT, &o.xd);
        v.set_vec3(DESIRED_JOINTS, &o.q_d);
        v.set_vec3(JOINT_ERROR, &o.e);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use afsmc_fmi2::FmuModel;

    #[test]
    fn table_is_legal_and_defaults_round_trip() {
        let t = JointPidController::table();
        assert!(t.lint().is_empty(), "{:#?}", t.lint());
        assert_eq!(
            params_from(&t.start_values()).unwrap(),
            JointPidParams::default()
        );
    }

    #[test]
    fn steps_match_the_law_directly_and_state_round_trips() {
        let mut v = JointPidController::table().start_values();
        let mut fmu = JointPidController::start(&mut v, 0.0).unwrap();
        let mut direct = JointPid::new(JointPidParams::default()).unwrap();
        let inputs = <JointPid as SampledLaw>::inputs(&v);
        for k in 0..10 {
            let t = k as f64 * 1e-3;
            fmu.do_step(&mut v, t, 1e-3).unwrap();
            assert_eq!(v.vec3(VOLTAGE), direct.step(t, 1e-3, &inputs).unwrap().u);
        }
        let mut s = vec![0.0; JointPidController::STATE_LEN];
        fmu.save(&mut s);
        let mut other =
            JointPidController::start(&mut JointPidController::table().start_values(), 0.0)
                .unwrap();
        other.load(&s).unwrap();
        assert_eq!(other.ctrl, fmu.ctrl);
    }
}
