//! TorqueAfsmcController: the adapter between the FMI layer and
//! [`afsmc_model::control::TorqueAfsmc`], the torque-based joint-space baseline
//! (a reconstruction of Ho, Wong & Rad 2007; see its module docs).
//!
//! The sampled-data adapter is [`Sampled`] (`sampled.rs`), as for
//! AfsmcController: outputs after doStep(t, h) are the command for
//! [t, t + h] from the inputs at t; no direct feed-through under
//! `<Outputs>`; InitialUnknowns depend on the inputs and parameters. This
//! file says what is the baseline's own: its variable table and how its
//! parameters, inputs, outputs and state map onto the law. Input start
//! values: the plant's default initial configuration at rest.

use super::common::{self, NominalGeometry, ReferenceTrajectory};
use super::sampled::{Sampled, SampledLaw};
use crate::Vec3Values;
use afsmc_fmi2::declare::{var, Int, Real, Real3};
use afsmc_fmi2::units::*;
#[cfg(test)]
use afsmc_fmi2::FmuModel;
use afsmc_fmi2::{ModelError, ModelInfo, Table, Values};
use afsmc_model::control::{TorqueAfsmc, TorqueAfsmcInputs, TorqueAfsmcOutputs, TorqueAfsmcParams};
use afsmc_model::physics::{default_q0, Elbow};

afsmc_fmi2::variables! {
    fn variables() {
        let d = TorqueAfsmcParams::default();
    }
    JOINT_POSITION: Real3 = var("q", "Measured joint position, joint").unit(&RAD).input(default_q0());
    JOINT_VELOCITY: Real3 = var("qd", "Measured joint velocity, joint").unit(&RAD_PER_SECOND).input([0.0; 3]);
    REFERENCE_POSITION: Real3 = common::reference_position_input();
    REFERENCE_VELOCITY: Real3 = common::reference_velocity_input();
    REFERENCE_ACCELERATION: Real3 = common::reference_acceleration_input();
    TORQUE: Real3 = var("tau", "Joint torque command for [t, t + h], clamped to tau_max, joint")
        .unit(&NEWTON_METRE).nominal(10.0).output();
    REFERENCE_OUT: Real3 = common::reference_output();
    DESIRED_JOINTS: Real3 = var("q_d", "Desired joint position IK(Xd) at t, joint").unit(&RAD).output();
    SLIDING: Real3 = var("s", "Sliding variable edot + 2 Lambda e + Lambda^2 integral(e), joint")
        .unit(&RAD_PER_SECOND).output();
    BANDWIDTH: Real3 = var("Lambda", "Bandwidth of the sliding surface, joint")
        .unit(&PER_SECOND).min(0.0).parameter(d.lambda);
    FEEDBACK_GAIN: Real3 = var("K_D", "Sliding-variable feedback gain, joint")
        .unit(&NM_S_PER_RAD).min(0.0).parameter(d.k_d);
    SWITCHING_GAIN: Real3 = var("W", "Robust switching gain, joint")
        .unit(&NEWTON_METRE).min(0.0).parameter(d.w);
    BOUNDARY_LAYER: Real3 = var("Phi", "Boundary-layer width of sat(s / Phi), joint")
        .unit(&RAD_PER_SECOND).above(0.0).parameter(d.phi);
    ADAPTATION_RATE: Real3 = var("gamma_theta", "Fuzzy adaptation rate: theta' = -gamma_theta s xi, joint")
        .unit(&NM_PER_RAD).min(0.0).parameter(d.gamma_theta);
    TORQUE_LIMIT: Real3 = var("tau_max", "Command limit, joint")
        .unit(&NEWTON_METRE).above(0.0).parameter(d.tau_max);
    GEOMETRY: NominalGeometry = common::nominal_geometry();
    THETA_MAX: Real = var("theta_max", "Bound of every fuzzy consequent")
        .unit(&NEWTON_METRE).min(0.0).parameter(d.theta_max);
    SPAN_ERROR: Real = var("fuzzy_span_e", "Outermost centre of the fuzzy sets on e")
        .unit(&RAD).above(0.0).parameter(d.fuzzy_span_e);
    SPAN_ERROR_RATE: Real = var("fuzzy_span_edot", "Outermost centre of the fuzzy sets on edot")
        .unit(&RAD_PER_SECOND).above(0.0).parameter(d.fuzzy_span_edot);
    LEAKAGE: Real = var("sigma", "Sigma-modification leakage rate of the fuzzy consequents (0 = none)")
        .unit(&PER_SECOND).min(0.0).parameter(d.sigma);
    TRAJECTORY: ReferenceTrajectory = common::reference_trajectory();
    ELBOW: Int = var("elbow",
        "Inverse-kinematics branch of q_d: 1 = elbow up (matches the plant's default), 2 = elbow down")
        .min(1.0).max(2.0).parameter(d.elbow.code());
    ANTI_WINDUP: Int = common::anti_windup(d.anti_windup);
    REFERENCE: Int = common::reference_selection();
}

/// The TorqueAfsmcController FMU.
pub type TorqueAfsmcController = Sampled<TorqueAfsmc>;

fn params_from(v: &Values) -> Result<TorqueAfsmcParams, ModelError> {
    let elbow =
        Elbow::from_code(v[ELBOW]).ok_or_else(|| ModelError::on("elbow", "unknown code"))?;
    let geometry = common::geometry_from(v, GEOMETRY);
    Ok(TorqueAfsmcParams {
        lambda: v.vec3(BANDWIDTH),
        k_d: v.vec3(FEEDBACK_GAIN),
        w: v.vec3(SWITCHING_GAIN),
        phi: v.vec3(BOUNDARY_LAYER),
        gamma_theta: v.vec3(ADAPTATION_RATE),
        tau_max: v.vec3(TORQUE_LIMIT),
        d1_hat: geometry.d1,
        a2_hat: geometry.a2,
        a3_hat: geometry.a3,
        elbow,
        theta_max: v[THETA_MAX],
        sigma: v[LEAKAGE],
        fuzzy_span_e: v[SPAN_ERROR],
        fuzzy_span_edot: v[SPAN_ERROR_RATE],
        anti_windup: v[ANTI_WINDUP] != 0,
        reference: common::reference_from(v, TRAJECTORY, REFERENCE)?,
    })
}

#[inline]
fn inputs_from(v: &Values) -> TorqueAfsmcInputs {
    TorqueAfsmcInputs {
        q: v.vec3(JOINT_POSITION),
        qd: v.vec3(JOINT_VELOCITY),
        xd_in: v.vec3(REFERENCE_POSITION),
        xd_dot_in: v.vec3(REFERENCE_VELOCITY),
        xd_ddot_in: v.vec3(REFERENCE_ACCELERATION),
    }
}

#[inline]
fn write_outputs(v: &mut Values, o: &TorqueAfsmcOutputs) {
    v.set_vec3(TORQUE, &o.tau);
    v.set_vec3(REFERENCE_OUT, &o.xd);
    v.set_vec3(DESIRED_JOINTS, &o.q_d);
    v.set_vec3(SLIDING, &o.s);
}

impl SampledLaw for TorqueAfsmc {
    fn info() -> ModelInfo {
        common::model_info(
            "TorqueAfsmcController",
            "Torque-based joint-space adaptive fuzzy sliding-mode baseline (a reconstruction of \
             Ho, Wong & Rad 2007 from its abstract): torque output, feedback of q and qd",
            "Sampled-data controller: doStep(t, h) computes tau for [t, t + h] from the inputs held \
             at t, then advances the integral of the joint error and the fuzzy consequents over h. \
             The law is a reconstruction: the paper it follows was not available.",
        )
    }

    fn table() -> Table {
        variables()
    }

    fn params(v: &Values) -> Result<TorqueAfsmcParams, ModelError> {
        params_from(v)
    }

    #[inline(always)]
    fn inputs(v: &Values) -> TorqueAfsmcInputs {
        inputs_from(v)
    }

    #[inline(always)]
    fn publish(v: &mut Values, o: &TorqueAfsmcOutputs) {
        write_outputs(v, o);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_legal_and_defaults_round_trip() {
        let t = TorqueAfsmcController::table();
        assert!(t.lint().is_empty(), "{:#?}", t.lint());
        assert_eq!(t.reals.len(), REAL_COUNT);
        assert_eq!(
            params_from(&t.start_values()).unwrap(),
            TorqueAfsmcParams::default()
        );
    }

    #[test]
    fn steps_match_the_controller_directly_and_state_round_trips() {
        let t = TorqueAfsmcController::table();
        let mut v = t.start_values();
        let mut fmu = TorqueAfsmcController::start(&mut v, 0.0).unwrap();
        let mut direct = TorqueAfsmc::new(TorqueAfsmcParams::default()).unwrap();
        let inputs = inputs_from(&v);
        for k in 0..10 {
            let tk = k as f64 * 1e-3;
            fmu.do_step(&mut v, tk, 1e-3).unwrap();
            assert_eq!(v.vec3(TORQUE), direct.step(tk, 1e-3, &inputs).unwrap().tau);
        }
        let mut s = vec![0.0; TorqueAfsmcController::STATE_LEN];
        fmu.save(&mut s);
        let mut other = TorqueAfsmcController::start(&mut t.start_values(), 0.0).unwrap();
        other.load(&s).unwrap();
        assert_eq!(other.ctrl.snapshot(), fmu.ctrl.snapshot());
    }
}
