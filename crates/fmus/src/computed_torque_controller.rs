//! ComputedTorqueController: the adapter between the FMI layer and
//! [`afsmc_model::control::ComputedTorque`], model-based torque control
//! (inverse dynamics on a nominal model, its tuning rule: the law's module
//! docs). Sampled-data, as the other controllers ([`Sampled`]). The nominal
//! parameters are the plant's names with `_hat`, starting at the plant's
//! defaults.

use super::common::{self, NominalGeometry, ReferenceTrajectory};
use super::sampled::{Sampled, SampledLaw};
use crate::Vec3Values;
use afsmc_fmi2::declare::{var, Int, Real, Real3};
use afsmc_fmi2::units::*;
use afsmc_fmi2::{ModelError, ModelInfo, Table, Values};
use afsmc_model::control::{
    ComputedTorque, ComputedTorqueInputs, ComputedTorqueOutputs, ComputedTorqueParams,
};
use afsmc_model::physics::{default_q0, Elbow};

afsmc_fmi2::variables! {
    fn variables() {
        let d = ComputedTorqueParams::default();
        let (links, motors, friction) = (&d.model.links, &d.model.motors, &d.model.friction);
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
    JOINT_ERROR: Real3 = var("e", "Joint error q_d - q at t, joint").unit(&RAD).output();
    PROPORTIONAL: Real3 = var("Kp", "Proportional gain of the error dynamics (acceleration per rad), joint")
        .unit(&PER_SECOND2).min(0.0).parameter(d.kp);
    DERIVATIVE: Real3 = var("Kd", "Derivative gain of the error dynamics, joint")
        .unit(&PER_SECOND).min(0.0).parameter(d.kd);
    INTEGRAL: Real3 = var("Ki", "Integral gain of the error dynamics, joint")
        .unit(&PER_SECOND3).min(0.0).parameter(d.ki);
    TORQUE_LIMIT: Real3 = var("tau_max", "Command limit, joint")
        .unit(&NEWTON_METRE).above(0.0).parameter(d.tau_max);
    GEOMETRY: NominalGeometry = common::nominal_geometry();
    MASS: Real3 = var("m_hat", "Nominal mass of link").unit(&KG).above(0.0).parameter(links.m);
    MASS_CENTRE: Real3 = var("lc_hat", "Nominal centre of mass distance from joint along the link, link")
        .unit(&METRE).min(0.0).parameter(links.lc);
    INERTIA_XX: Real3 = var("Ixx_hat", "Nominal principal inertia about x of DH frame at the centre of mass, link")
        .unit(&KG_M2).min(0.0).parameter(links.ixx);
    INERTIA_YY: Real3 = var("Iyy_hat", "Nominal principal inertia about y of DH frame at the centre of mass, link")
        .unit(&KG_M2).min(0.0).parameter(links.iyy);
    INERTIA_ZZ: Real3 = var("Izz_hat", "Nominal principal inertia about z of DH frame at the centre of mass, link")
        .unit(&KG_M2).min(0.0).parameter(links.izz);
    ROTOR_INERTIA: Real3 = var("Jm_hat", "Nominal rotor inertia (motor side; the joint sees Jm_hat / r_hat^2), motor")
        .unit(&KG_M2).min(0.0).parameter(motors.jm);
    ROTOR_DAMPING: Real3 = var("Bm_hat", "Nominal rotor viscous damping (motor side; the joint sees Bm_hat / r_hat^2), motor")
        .unit(&NM_S_PER_RAD).min(0.0).parameter(motors.bm);
    GEAR: Real3 = var("r_hat", "Nominal gear ratio qd / thetad_m (dimensionless, at most 1), joint")
        .above(0.0).max(1.0).parameter(motors.gear);
    VISCOUS_FRICTION: Real3 = var("Fv_hat", "Nominal viscous friction coefficient (joint side), joint")
        .unit(&NM_S_PER_RAD).min(0.0).parameter(friction.fv);
    COULOMB_FRICTION: Real3 = var("Fc_hat", "Nominal Coulomb friction level (joint side), joint")
        .unit(&NEWTON_METRE).min(0.0).parameter(friction.fc);
    COULOMB_SCALE: Real = var("v_eps_hat", "Velocity scale of the nominal Coulomb term Fc_hat tanh(qd / v_eps_hat)")
        .unit(&RAD_PER_SECOND).above(0.0).parameter(friction.v_eps);
    GRAVITY: Real = var("g_hat", "Nominal gravity along -z0").unit(&METRE_PER_SECOND2).min(0.0).parameter(d.model.g);
    TRAJECTORY: ReferenceTrajectory = common::reference_trajectory();
    ELBOW: Int = var("elbow", "Inverse-kinematics branch of q_d: 1 = elbow up, 2 = elbow down")
        .min(1.0).max(2.0).parameter(d.elbow.code());
    ANTI_WINDUP: Int = common::anti_windup(d.anti_windup);
    REFERENCE: Int = common::reference_selection();
}

/// The ComputedTorqueController FMU.
pub type ComputedTorqueController = Sampled<ComputedTorque>;

fn params_from(v: &Values) -> Result<ComputedTorqueParams, ModelError> {
    // The nominal arm's parameters the law does not use (R, L, Kb, Km,
    // u_max) stay at the plant's defaults.
    let mut model = ComputedTorqueParams::default().model;
    let g = common::geometry_from(v, GEOMETRY);
    let l = &mut model.links;
    (l.d1, l.a2, l.a3) = (g.d1, g.a2, g.a3);
    l.m = v.vec3(MASS);
    l.lc = v.vec3(MASS_CENTRE);
    l.ixx = v.vec3(INERTIA_XX);
    l.iyy = v.vec3(INERTIA_YY);
    l.izz = v.vec3(INERTIA_ZZ);
    model.motors.jm = v.vec3(ROTOR_INERTIA);
    model.motors.bm = v.vec3(ROTOR_DAMPING);
    model.motors.gear = v.vec3(GEAR);
    model.friction.fv = v.vec3(VISCOUS_FRICTION);
    model.friction.fc = v.vec3(COULOMB_FRICTION);
    model.friction.v_eps = v[COULOMB_SCALE];
    model.g = v[GRAVITY];
    Ok(ComputedTorqueParams {
        kp: v.vec3(PROPORTIONAL),
        kd: v.vec3(DERIVATIVE),
        ki: v.vec3(INTEGRAL),
        tau_max: v.vec3(TORQUE_LIMIT),
        model,
        elbow: Elbow::from_code(v[ELBOW]).ok_or_else(|| ModelError::on("elbow", "unknown code"))?,
        anti_windup: v[ANTI_WINDUP] != 0,
        reference: common::reference_from(v, TRAJECTORY, REFERENCE)?,
    })
}

impl SampledLaw for ComputedTorque {
    fn info() -> ModelInfo {
        common::model_info(
            "ComputedTorqueController",
            "Model-based computed-torque controller: inverse dynamics of a nominal model of the \
             arm, its motors and friction, with joint PID feedback of q and qd; torque output",
            "Sampled-data controller: doStep(t, h) computes tau for [t, t + h] from the inputs held \
             at t, then advances the integral of the joint error over h (frozen while tau saturates \
             when anti_windup = 1). tau = (D + Jm/r^2)(qdd_d + Kd edot + Kp e + Ki int(e)) + C qd + G \
             + (Bm/r^2) qd + Fv qd + Fc tanh(qd / v_eps) on the nominal (_hat) parameters. Default \
             gains: the error dynamics' three poles at -40 rad/s (docs/control.md).",
        )
    }

    fn table() -> Table {
        variables()
    }

    fn params(v: &Values) -> Result<ComputedTorqueParams, ModelError> {
        params_from(v)
    }

    #[inline]
    fn inputs(v: &Values) -> ComputedTorqueInputs {
        ComputedTorqueInputs {
            q: v.vec3(JOINT_POSITION),
            qd: v.vec3(JOINT_VELOCITY),
            xd_in: v.vec3(REFERENCE_POSITION),
            xd_dot_in: v.vec3(REFERENCE_VELOCITY),
            xd_ddot_in: v.vec3(REFERENCE_ACCELERATION),
        }
    }

    #[inline]
    fn publish(v: &mut Values, o: &ComputedTorqueOutputs) {
        v.set_vec3(TORQUE, &o.tau);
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
        let t = ComputedTorqueController::table();
        assert!(t.lint().is_empty(), "{:#?}", t.lint());
        assert_eq!(
            params_from(&t.start_values()).unwrap(),
            ComputedTorqueParams::default()
        );
    }

    #[test]
    fn a_nominal_parameter_reaches_the_law_and_is_refused_by_name() {
        let mut v = ComputedTorqueController::table().start_values();
        v[MASS.element(2)] = 2.5;
        v[COULOMB_SCALE] = 0.02;
        let p = params_from(&v).unwrap();
        assert_eq!((p.model.links.m[2], p.model.friction.v_eps), (2.5, 0.02));
        v[GEAR.element(1)] = 0.0;
        let e = ComputedTorqueController::start(&mut v, 0.0).err().unwrap();
        assert!(e.to_string().contains("r_hat[2]"), "{e}");
    }

    #[test]
    fn steps_match_the_law_directly_and_state_round_trips() {
        let mut v = ComputedTorqueController::table().start_values();
        let mut fmu = ComputedTorqueController::start(&mut v, 0.0).unwrap();
        let mut direct = ComputedTorque::new(ComputedTorqueParams::default()).unwrap();
        let inputs = <ComputedTorque as SampledLaw>::inputs(&v);
        for k in 0..10 {
            let t = k as f64 * 1e-3;
            fmu.do_step(&mut v, t, 1e-3).unwrap();
            assert_eq!(v.vec3(TORQUE), direct.step(t, 1e-3, &inputs).unwrap().tau);
        }
        let mut s = vec![0.0; ComputedTorqueController::STATE_LEN];
        fmu.save(&mut s);
        let mut other = ComputedTorqueController::start(
            &mut ComputedTorqueController::table().start_values(),
            0.0,
        )
        .unwrap();
        other.load(&s).unwrap();
        assert_eq!(other.ctrl, fmu.ctrl);
    }
}
