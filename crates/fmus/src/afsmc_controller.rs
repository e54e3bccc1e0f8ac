//! AfsmcController: the adapter between the FMI layer and
//! [`afsmc_model::control::Afsmc`] (the paper's voltage AFSMC).
//!
//! The sampled-data adapter is [`Sampled`] (`sampled.rs`, docs/fmi.md,
//! "Co-simulation semantics per FMU"); this file says what is the voltage AFSMC's own: its variable table,
//! how its parameters, inputs, outputs and state map onto
//! [`afsmc_model::control::Afsmc`]. Its position inputs start at the plant's
//! default initial configuration (q0, X(q0), I = 0), so that the command in
//! Initialization Mode is finite rather than singular at q = 0.

use super::common::{self, NominalGeometry, ReferenceTrajectory};
use super::sampled::{Sampled, SampledLaw};
use crate::Vec3Values;
use afsmc_fmi2::declare::{var, Int, Real, Real3};
use afsmc_fmi2::units::*;
#[cfg(test)]
use afsmc_fmi2::FmuModel;
use afsmc_fmi2::{ModelError, ModelInfo, Table, Values};
use afsmc_model::control::{
    AdaptationBounding, Afsmc, AfsmcInputs, AfsmcOutputs, AfsmcParams, BoundLaw, FuzzyInputs,
    Variant,
};
use afsmc_model::physics::{default_q0, default_x0};

afsmc_fmi2::variables! {
    fn variables() {
        let d = AfsmcParams::default();
    }
    POSITION: Real3 = var("X", "Measured end-effector position, axis").unit(&METRE).input(default_x0());
    JOINT_POSITION: Real3 = var("q", "Measured joint position (for the Jacobian), joint")
        .unit(&RAD).input(default_q0());
    CURRENT: Real3 = var("I", "Measured motor current, motor").unit(&AMPERE).input([0.0; 3]);
    REFERENCE_POSITION: Real3 = common::reference_position_input();
    REFERENCE_VELOCITY: Real3 = common::reference_velocity_input();
    VOLTAGE: Real3 = var("u", "Motor voltage command for [t, t + h], clamped to u_max, motor")
        .unit(&VOLT).nominal(10.0).output();
    REFERENCE_OUT: Real3 = common::reference_output();
    ERROR: Real3 = var("e", "Tracking error X - Xd at t, axis").unit(&METRE).output();
    SLIDING: Real3 = var("S", "Sliding variable e + alpha * integral(e), axis").unit(&METRE).output();
    SWITCHING_BOUND: Real3 = var("P", "Adaptive switching bound, axis").unit(&METRE_PER_SECOND).output();
    ERROR_GAIN: Real3 = var("alpha", "Sliding-surface and error gain, axis")
        .unit(&PER_SECOND).min(0.0).parameter(d.alpha);
    FIXED_GAIN: Real3 = var("mu", "Fixed part of the switching gain, axis")
        .unit(&METRE_PER_SECOND).min(0.0).parameter(d.mu);
    TANH_SLOPE: Real = var("gamma", "Slope of tanh(gamma S)").unit(&PER_METRE).above(0.0).parameter(d.gamma);
    FUZZY_RATE: Real = var("gamma1", "Fuzzy adaptation rate: theta' = gamma1 S xi")
        .unit(&PER_SECOND2).min(0.0).parameter(d.gamma1);
    BOUND_RATE: Real = var("gamma2", "Switching-bound adaptation rate (p_law)")
        .unit(&PER_SECOND2).min(0.0).parameter(d.gamma2);
    RESISTANCE_HAT: Real3 = var("R_hat", "Nominal armature resistance of the current feed-forward (variant 1 only), motor")
        .unit(&OHM).min(0.0).parameter(d.r_hat);
    BACK_EMF_HAT: Real3 = var("Kb_hat", "Nominal back-EMF constant (motor side), motor")
        .unit(&V_S_PER_RAD).above(0.0).parameter(d.kb_hat);
    GEAR_HAT: Real3 = var("r_hat", "Nominal gear ratio (dimensionless, at most 1), joint")
        .above(0.0).max(1.0).parameter(d.gear_hat);
    GEOMETRY: NominalGeometry = common::nominal_geometry();
    VOLTAGE_LIMIT: Real = var("u_max", "Command limit").unit(&VOLT).above(0.0).parameter(d.u_max);
    BOUND_START: Real3 = var("P0", "Initial switching bound, axis")
        .unit(&METRE_PER_SECOND).min(0.0).parameter(d.p0);
    BOUND_MAX: Real3 = var("P_max", "Upper bound of the switching bound, axis")
        .unit(&METRE_PER_SECOND).min(0.0).parameter(d.p_max);
    THETA_MAX: Real = var("theta_max", "Bound of every fuzzy consequent (projection)")
        .unit(&METRE_PER_SECOND).min(0.0).parameter(d.theta_max);
    DEAD_ZONE: Real = var("dead_zone", "Dead zone on |S| (adaptation = 2)")
        .unit(&METRE).min(0.0).parameter(d.dead_zone);
    LEAKAGE: Real = var("sigma", "Leakage rate (adaptation = 3)").unit(&PER_SECOND).min(0.0).parameter(d.sigma);
    SPAN_ERROR: Real = var("fuzzy_span_e", "Outermost centre of the fuzzy sets on e")
        .unit(&METRE).above(0.0).parameter(d.fuzzy_span_e);
    SPAN_SLIDING: Real = var("fuzzy_span_S", "Outermost centre of the fuzzy sets on S")
        .unit(&METRE).above(0.0).parameter(d.fuzzy_span_s);
    TRAJECTORY: ReferenceTrajectory = common::reference_trajectory();
    VARIANT: Int = var("variant",
        "1 = an extension, not in the paper: nominal current feed-forward R_hat I with the fuzzy term \
         for the lumped uncertainty, 2 = the paper's law (eq. 21, default): no feed-forward, the fuzzy \
         term stands in for F1")
        .min(1.0).max(2.0).parameter(d.variant.code());
    ADAPTATION: Int = var("adaptation",
        "Bounding of the adaptation: 1 = projection onto [-theta_max, theta_max] and [0, P_max], \
         2 = projection and a dead zone on |S|, 3 = projection and sigma-modification")
        .min(1.0).max(3.0).parameter(d.adaptation.code());
    BOUND_LAW: Int = var("p_law",
        "Switching-bound law: 1 = P' = gamma2 |S| (paper), 2 = P' = gamma2 S tanh(gamma S)")
        .min(1.0).max(2.0).parameter(d.p_law.code());
    ANTI_WINDUP: Int = common::anti_windup(d.anti_windup);
    REFERENCE: Int = common::reference_selection();
    // Appended, so that the value references above keep their numbers.
    FUZZY_INPUTS: Int = var("fuzzy_inputs",
        "Inputs of each axis' fuzzy approximator: 1 = (e, S), 2 = (Xd_dot, S), 3 = (Xd_dot, e), \
         4 = (c, S), 5 = (Xd_dot, c), where c = J(q) (r_hat/Kb_hat) I is the mapped current")
        .min(1.0).max(5.0).parameter(d.fuzzy_inputs.code());
    SPAN_VELOCITY: Real = var("fuzzy_span_v", "Outermost centre of the fuzzy sets on Xd_dot")
        .unit(&METRE_PER_SECOND).above(0.0).parameter(d.fuzzy_span_v);
    SPAN_CURRENT: Real = var("fuzzy_span_c", "Outermost centre of the fuzzy sets on the mapped current c")
        .unit(&M_PER_S_OHM).above(0.0).parameter(d.fuzzy_span_c);
}

/// The AfsmcController FMU.
pub type AfsmcController = Sampled<Afsmc>;

fn params_from(v: &Values) -> Result<AfsmcParams, ModelError> {
    let unknown = |name: &str| ModelError::on(name, "unknown code");
    let variant = Variant::from_code(v[VARIANT]).ok_or_else(|| unknown("variant"))?;
    let adaptation =
        AdaptationBounding::from_code(v[ADAPTATION]).ok_or_else(|| unknown("adaptation"))?;
    let p_law = BoundLaw::from_code(v[BOUND_LAW]).ok_or_else(|| unknown("p_law"))?;
    let fuzzy_inputs =
        FuzzyInputs::from_code(v[FUZZY_INPUTS]).ok_or_else(|| unknown("fuzzy_inputs"))?;
    let geometry = common::geometry_from(v, GEOMETRY);
    Ok(AfsmcParams {
        alpha: v.vec3(ERROR_GAIN),
        mu: v.vec3(FIXED_GAIN),
        gamma: v[TANH_SLOPE],
        gamma1: v[FUZZY_RATE],
        gamma2: v[BOUND_RATE],
        r_hat: v.vec3(RESISTANCE_HAT),
        kb_hat: v.vec3(BACK_EMF_HAT),
        gear_hat: v.vec3(GEAR_HAT),
        d1_hat: geometry.d1,
        a2_hat: geometry.a2,
        a3_hat: geometry.a3,
        u_max: v[VOLTAGE_LIMIT],
        p0: v.vec3(BOUND_START),
        p_max: v.vec3(BOUND_MAX),
        theta_max: v[THETA_MAX],
        variant,
        adaptation,
        dead_zone: v[DEAD_ZONE],
        sigma: v[LEAKAGE],
        p_law,
        fuzzy_span_e: v[SPAN_ERROR],
        fuzzy_span_s: v[SPAN_SLIDING],
        fuzzy_inputs,
        fuzzy_span_v: v[SPAN_VELOCITY],
        fuzzy_span_c: v[SPAN_CURRENT],
        anti_windup: v[ANTI_WINDUP] != 0,
        reference: common::reference_from(v, TRAJECTORY, REFERENCE)?,
    })
}

#[inline]
fn inputs_from(v: &Values) -> AfsmcInputs {
    AfsmcInputs {
        x: v.vec3(POSITION),
        q: v.vec3(JOINT_POSITION),
        i: v.vec3(CURRENT),
        xd_in: v.vec3(REFERENCE_POSITION),
        xd_dot_in: v.vec3(REFERENCE_VELOCITY),
    }
}

#[inline]
fn write_outputs(v: &mut Values, o: &AfsmcOutputs) {
    v.set_vec3(VOLTAGE, &o.u);
    v.set_vec3(REFERENCE_OUT, &o.xd);
    v.set_vec3(ERROR, &o.e);
    v.set_vec3(SLIDING, &o.s);
    v.set_vec3(SWITCHING_BOUND, &o.p);
}

impl SampledLaw for Afsmc {
    fn info() -> ModelInfo {
        common::model_info(
            "AfsmcController",
            "Decentralised adaptive fuzzy sliding-mode controller of Wang (2025): voltage output, \
             workspace feedback (X, q, I), one fuzzy approximator per workspace axis",
            "Sampled-data controller: doStep(t, h) computes the command u for [t, t + h] from the \
             inputs held at t, then advances the integral of e, the fuzzy consequents theta and the \
             switching bounds P over h. See docs/control.md of the project for the law and its tuning.",
        )
    }

    fn table() -> Table {
        variables()
    }

    fn params(v: &Values) -> Result<AfsmcParams, ModelError> {
        params_from(v)
    }

    #[inline(always)]
    fn inputs(v: &Values) -> AfsmcInputs {
        inputs_from(v)
    }

    #[inline(always)]
    fn publish(v: &mut Values, o: &AfsmcOutputs) {
        write_outputs(v, o);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_legal_and_defaults_round_trip() {
        let t = AfsmcController::table();
        assert!(t.lint().is_empty(), "{:#?}", t.lint());
        assert_eq!(t.reals.len(), REAL_COUNT);
        assert_eq!(
            t.real(TRAJECTORY.field(common::trajectory::P2P_DURATION).vr())
                .unwrap()
                .name,
            "p2p_duration"
        );
        assert_eq!(
            params_from(&t.start_values()).unwrap(),
            AfsmcParams::default()
        );
    }

    #[test]
    fn steps_match_the_controller_directly_and_state_round_trips() {
        let t = AfsmcController::table();
        let mut v = t.start_values();
        let mut fmu = AfsmcController::start(&mut v, 0.0).unwrap();
        let mut direct = Afsmc::new(AfsmcParams::default()).unwrap();
        let inputs = inputs_from(&v);
        assert_eq!(v.vec3(VOLTAGE), direct.output(0.0, &inputs).unwrap().u);
        for k in 0..10 {
            let tk = k as f64 * 1e-3;
            fmu.do_step(&mut v, tk, 1e-3).unwrap();
            assert_eq!(v.vec3(VOLTAGE), direct.step(tk, 1e-3, &inputs).unwrap().u);
        }
        let mut s = vec![0.0; AfsmcController::STATE_LEN];
        fmu.save(&mut s);
        let mut other = AfsmcController::start(&mut t.start_values(), 0.0).unwrap();
        other.load(&s).unwrap();
        assert_eq!(other.ctrl.snapshot(), fmu.ctrl.snapshot());
    }
}
