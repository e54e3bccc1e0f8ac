//! AfsmcController: the adapter between the FMI layer and
//! [`afsmc_model::control::Afsmc`] (the paper's voltage AFSMC).
//!
//! The sampled-data adapter is [`Sampled`] (`sampled.rs`, DESIGN section
//! 7); this file says what is the voltage AFSMC's own: its variable table,
//! how its parameters, inputs, outputs and state map onto
//! [`afsmc_model::control::Afsmc`]. Its position inputs start at the plant's
//! default initial configuration (q0, X(q0), I = 0), so that the command in
//! Initialization Mode is finite rather than singular at q = 0.

use super::arm_plant::default_q0;
use super::common::{self, REFERENCE_REALS};
use super::sampled::{self, Sampled, SampledLaw};
use crate::Vec3Values;
use afsmc_fmi2::units::*;
#[cfg(test)]
use afsmc_fmi2::FmuModel;
use afsmc_fmi2::{ModelError, ModelInfo, Table, Values};
use afsmc_model::control::{
    AdaptationBounding, Afsmc, AfsmcInputs, AfsmcOutputs, AfsmcParams, BoundLaw, ControlError,
    Variant,
};

pub const X: usize = 0;
pub const Q: usize = 3;
pub const I: usize = 6;
pub const XD_IN: usize = 9;
pub const XD_DOT_IN: usize = 12;
pub const U: usize = 15;
pub const XD: usize = 18;
pub const E: usize = 21;
pub const S: usize = 24;
pub const P: usize = 27;
pub const ALPHA: usize = 30;
pub const MU: usize = 33;
pub const GAMMA: usize = 36;
pub const GAMMA1: usize = 37;
pub const GAMMA2: usize = 38;
pub const R_HAT: usize = 39;
pub const KB_HAT: usize = 42;
pub const GEAR_HAT: usize = 45;
pub const D1_HAT: usize = 48;
pub const A2_HAT: usize = 49;
pub const A3_HAT: usize = 50;
pub const U_MAX: usize = 51;
pub const P0: usize = 52;
pub const P_MAX: usize = 55;
pub const THETA_MAX: usize = 58;
pub const DEAD_ZONE: usize = 59;
pub const SIGMA: usize = 60;
pub const SPAN_E: usize = 61;
pub const SPAN_S: usize = 62;
pub const REFERENCE_BASE: usize = 63;
pub const N_REAL: usize = REFERENCE_BASE + REFERENCE_REALS;
pub const VARIANT: usize = 0;
pub const ADAPTATION: usize = 1;
pub const P_LAW: usize = 2;
pub const ANTI_WINDUP: usize = 3;
pub const REFERENCE: usize = 4;

const THETA_LEN: usize = 25 * 3;

/// The AfsmcController FMU.
pub type AfsmcController = Sampled<Afsmc>;

fn params_from(v: &Values) -> Result<AfsmcParams, ModelError> {
    let code = |vr: usize, name: &str| (v.int[vr], ModelError::on(name, "unknown code"));
    let (c, e) = code(VARIANT, "variant");
    let variant = Variant::from_code(c).ok_or(e)?;
    let (c, e) = code(ADAPTATION, "adaptation");
    let adaptation = AdaptationBounding::from_code(c).ok_or(e)?;
    let (c, e) = code(P_LAW, "p_law");
    let p_law = BoundLaw::from_code(c).ok_or(e)?;
    Ok(AfsmcParams {
        alpha: v.vec3(ALPHA),
        mu: v.vec3(MU),
        gamma: v.real[GAMMA],
        gamma1: v.real[GAMMA1],
        gamma2: v.real[GAMMA2],
        r_hat: v.vec3(R_HAT),
        kb_hat: v.vec3(KB_HAT),
        gear_hat: v.vec3(GEAR_HAT),
        d1_hat: v.real[D1_HAT],
        a2_hat: v.real[A2_HAT],
        a3_hat: v.real[A3_HAT],
        u_max: v.real[U_MAX],
        p0: v.vec3(P0),
        p_max: v.vec3(P_MAX),
        theta_max: v.real[THETA_MAX],
        variant,
        adaptation,
        dead_zone: v.real[DEAD_ZONE],
        sigma: v.real[SIGMA],
        p_law,
        fuzzy_span_e: v.real[SPAN_E],
        fuzzy_span_s: v.real[SPAN_S],
        anti_windup: v.int[ANTI_WINDUP] != 0,
        reference: common::reference_from(v, REFERENCE_BASE, REFERENCE)?,
    })
}

#[inline]
fn inputs_from(v: &Values) -> AfsmcInputs {
    AfsmcInputs {
        x: v.vec3(X),
        q: v.vec3(Q),
        i: v.vec3(I),
        xd_in: v.vec3(XD_IN),
        xd_dot_in: v.vec3(XD_DOT_IN),
    }
}

#[inline]
fn write_outputs(v: &mut Values, o: &AfsmcOutputs) {
    v.set_vec3(U, &o.u);
    v.set_vec3(XD, &o.xd);
    v.set_vec3(E, &o.e);
    v.set_vec3(S, &o.s);
    v.set_vec3(P, &o.p);
}

impl SampledLaw for Afsmc {
    type Inputs = AfsmcInputs;
    type Outputs = AfsmcOutputs;
    type Error = ControlError;
    const STATE_LEN: usize = 3 + THETA_LEN + 3;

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
        let d = AfsmcParams::default();
        let q0 = default_q0();
        let x0 = common::default_x0();
        let mut t = Table::new();
        common::real3(
            &mut t,
            X,
            "X",
            "Measured end-effector position, axis",
            |v, i| v.unit(&METRE).input(x0[i]),
        );
        common::real3(
            &mut t,
            Q,
            "q",
            "Measured joint position (for the Jacobian), joint",
            |v, i| v.unit(&RAD).input(q0[i]),
        );
        common::real3(&mut t, I, "I", "Measured motor current, motor", |v, _| {
            v.unit(&AMPERE).input(0.0)
        });
        common::push_reference_inputs(&mut t, XD_IN);
        let none: [&str; 0] = [];
        common::real3(
            &mut t,
            U,
            "u",
            "Motor voltage command for [t, t + h], clamped to u_max, motor",
            |v, _| v.unit(&VOLT).nominal(10.0).output(none),
        );
        common::push_reference_output(&mut t, XD);
        common::real3(
            &mut t,
            E,
            "e",
            "Tracking error X - Xd at t, axis",
            |v, _| v.unit(&METRE).output(none),
        );
        common::real3(
            &mut t,
            S,
            "S",
            "Sliding variable e + alpha * integral(e), axis",
            |v, _| v.unit(&METRE).output(none),
        );
        common::real3(&mut t, P, "P", "Adaptive switching bound, axis", |v, _| {
            v.unit(&METRE_PER_SECOND).output(none)
        });
        common::nonnegative3(
            &mut t,
            ALPHA,
            "alpha",
            "Sliding-surface and error gain, axis",
            &PER_SECOND,
            &d.alpha,
        );
        common::nonnegative3(
            &mut t,
            MU,
            "mu",
            "Fixed part of the switching gain, axis",
            &METRE_PER_SECOND,
            &d.mu,
        );
        common::positive(
            &mut t,
            GAMMA,
            "gamma",
            "Slope of tanh(gamma S)",
            &PER_METRE,
            d.gamma,
        );
        common::nonnegative(
            &mut t,
            GAMMA1,
            "gamma1",
            "Fuzzy adaptation rate: theta' = gamma1 S xi",
            &PER_SECOND2,
            d.gamma1,
        );
        common::nonnegative(
            &mut t,
            GAMMA2,
            "gamma2",
            "Switching-bound adaptation rate (p_law)",
            &PER_SECOND2,
            d.gamma2,
        );
        common::nonnegative3(
            &mut t,
            R_HAT,
            "R_hat",
            "Nominal armature resistance of the current feed-forward, motor",
            &OHM,
            &d.r_hat,
        );
        common::positive3(
            &mut t,
            KB_HAT,
            "Kb_hat",
            "Nominal back-EMF constant (motor side), motor",
            &V_S_PER_RAD,
            &d.kb_hat,
        );
        common::real3(
            &mut t,
            GEAR_HAT,
            "r_hat",
            "Nominal gear ratio (dimensionless, at most 1), joint",
            |v, i| v.above(0.0).max(1.0).parameter(d.gear_hat[i]),
        );
        common::push_nominal_links(&mut t, D1_HAT, d.d1_hat, d.a2_hat, d.a3_hat);
        common::positive(&mut t, U_MAX, "u_max", "Command limit", &VOLT, d.u_max);
        common::nonnegative3(
            &mut t,
            P0,
            "P0",
            "Initial switching bound, axis",
            &METRE_PER_SECOND,
            &d.p0,
        );
        common::nonnegative3(
            &mut t,
            P_MAX,
            "P_max",
            "Upper bound of the switching bound, axis",
            &METRE_PER_SECOND,
            &d.p_max,
        );
        common::nonnegative(
            &mut t,
            THETA_MAX,
            "theta_max",
            "Bound of every fuzzy consequent (projection)",
            &METRE_PER_SECOND,
            d.theta_max,
        );
        common::nonnegative(
            &mut t,
            DEAD_ZONE,
            "dead_zone",
            "Dead zone on |S| (adaptation = 2)",
            &METRE,
            d.dead_zone,
        );
        common::nonnegative(
            &mut t,
            SIGMA,
            "sigma",
            "Leakage rate (adaptation = 3)",
            &PER_SECOND,
            d.sigma,
        );
        common::positive(
            &mut t,
            SPAN_E,
            "fuzzy_span_e",
            "Outermost centre of the fuzzy sets on e",
            &METRE,
            d.fuzzy_span_e,
        );
        common::positive(
            &mut t,
            SPAN_S,
            "fuzzy_span_S",
            "Outermost centre of the fuzzy sets on S",
            &METRE,
            d.fuzzy_span_s,
        );
        common::push_reference_reals(&mut t, REFERENCE_BASE);
        common::integer(
            &mut t,
            VARIANT,
            "variant",
            "1 = nominal current feed-forward R_hat I with the fuzzy term for the lumped uncertainty (default), \
             2 = model-free: the fuzzy term (an adaptive bias) replaces the feed-forward",
            1.0,
            2.0,
            d.variant.code() as f64,
        );
        common::integer(
            &mut t,
            ADAPTATION,
            "adaptation",
            "Bounding of the adaptation: 1 = projection onto [-theta_max, theta_max] and [0, P_max], \
             2 = projection and a dead zone on |S|, 3 = projection and sigma-modification",
            1.0,
            3.0,
            d.adaptation.code() as f64,
        );
        common::integer(
            &mut t,
            P_LAW,
            "p_law",
            "Switching-bound law: 1 = P' = gamma2 |S| (paper), 2 = P' = gamma2 S tanh(gamma S)",
            1.0,
            2.0,
            d.p_law.code() as f64,
        );
        common::push_common_integers(&mut t, ANTI_WINDUP, d.anti_windup);
        t
    }

    #[inline]
    fn build(v: &Values) -> Result<Self, ModelError> {
        Afsmc::new(params_from(v)?).map_err(crate::param_error)
    }

    #[inline(always)]
    fn inputs(v: &Values) -> AfsmcInputs {
        inputs_from(v)
    }

    #[inline(always)]
    fn publish(v: &mut Values, o: &AfsmcOutputs) {
        write_outputs(v, o);
    }

    #[inline]
    fn command(&self, t: f64, inputs: &AfsmcInputs) -> Result<AfsmcOutputs, ControlError> {
        self.output(t, inputs)
    }

    #[inline]
    fn advance(
        &mut self,
        t: f64,
        h: f64,
        inputs: &AfsmcInputs,
    ) -> Result<AfsmcOutputs, ControlError> {
        self.step(t, h, inputs)
    }

    #[inline]
    fn save(&self, out: &mut [f64]) {
        let s = self.snapshot();
        sampled::pack(
            out,
            &[s.int_e.as_slice(), s.theta.as_slice(), s.p.as_slice()],
        );
    }

    #[inline]
    fn load(&mut self, s: &[f64]) {
        let mut snap = self.snapshot();
        sampled::unpack(
            s,
            &mut [
                snap.int_e.as_mut_slice(),
                snap.theta.as_mut_slice(),
                snap.p.as_mut_slice(),
            ],
        );
        self.restore(&snap);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_legal_and_defaults_round_trip() {
        let t = AfsmcController::table();
        assert!(t.lint().is_empty(), "{:#?}", t.lint());
        assert_eq!(t.reals.len(), N_REAL);
        assert_eq!(t.real(REFERENCE_BASE + 14).unwrap().name, "p2p_duration");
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
        assert_eq!(v.vec3(U), direct.output(0.0, &inputs).unwrap().u);
        for k in 0..10 {
            let tk = k as f64 * 1e-3;
            fmu.do_step(&mut v, tk, 1e-3).unwrap();
            assert_eq!(v.vec3(U), direct.step(tk, 1e-3, &inputs).unwrap().u);
        }
        let mut s = vec![0.0; AfsmcController::STATE_LEN];
        fmu.save(&mut s);
        let mut other = AfsmcController::start(&mut t.start_values(), 0.0).unwrap();
        other.load(&s).unwrap();
        assert_eq!(other.ctrl.snapshot(), fmu.ctrl.snapshot());
    }
}
