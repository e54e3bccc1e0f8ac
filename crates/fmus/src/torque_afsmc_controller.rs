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

use super::arm_plant::default_q0;
use super::common::{self, REFERENCE_REALS};
use super::sampled::{self, Sampled, SampledLaw};
use crate::Vec3Values;
use afsmc_fmi2::units::*;
#[cfg(test)]
use afsmc_fmi2::FmuModel;
use afsmc_fmi2::{ModelError, ModelInfo, Table, Values};
use afsmc_model::control::{
    ControlError, TorqueAfsmc, TorqueAfsmcInputs, TorqueAfsmcOutputs, TorqueAfsmcParams,
};
use afsmc_model::physics::Elbow;

pub const Q: usize = 0;
pub const QD: usize = 3;
pub const XD_IN: usize = 6;
pub const XD_DOT_IN: usize = 9;
pub const XD_DDOT_IN: usize = 12;
pub const TAU: usize = 15;
pub const XD: usize = 18;
pub const Q_D: usize = 21;
pub const S: usize = 24;
pub const LAMBDA: usize = 27;
pub const K_D: usize = 30;
pub const W: usize = 33;
pub const PHI: usize = 36;
pub const GAMMA_THETA: usize = 39;
pub const TAU_MAX: usize = 42;
pub const D1_HAT: usize = 45;
pub const A2_HAT: usize = 46;
pub const A3_HAT: usize = 47;
pub const THETA_MAX: usize = 48;
pub const SPAN_E: usize = 49;
pub const SPAN_EDOT: usize = 50;
pub const SIGMA: usize = 51;
pub const REFERENCE_BASE: usize = 52;
pub const N_REAL: usize = REFERENCE_BASE + REFERENCE_REALS;
pub const ELBOW: usize = 0;
pub const ANTI_WINDUP: usize = 1;
pub const REFERENCE: usize = 2;

const THETA_LEN: usize = 25 * 3;

/// The TorqueAfsmcController FMU.
pub type TorqueAfsmcController = Sampled<TorqueAfsmc>;

fn params_from(v: &Values) -> Result<TorqueAfsmcParams, ModelError> {
    let elbow =
        Elbow::from_code(v.int[ELBOW]).ok_or_else(|| ModelError::on("elbow", "unknown code"))?;
    Ok(TorqueAfsmcParams {
        lambda: v.vec3(LAMBDA),
        k_d: v.vec3(K_D),
        w: v.vec3(W),
        phi: v.vec3(PHI),
        gamma_theta: v.vec3(GAMMA_THETA),
        tau_max: v.vec3(TAU_MAX),
        d1_hat: v.real[D1_HAT],
        a2_hat: v.real[A2_HAT],
        a3_hat: v.real[A3_HAT],
        elbow,
        theta_max: v.real[THETA_MAX],
        sigma: v.real[SIGMA],
        fuzzy_span_e: v.real[SPAN_E],
        fuzzy_span_edot: v.real[SPAN_EDOT],
        anti_windup: v.int[ANTI_WINDUP] != 0,
        reference: common::reference_from(v, REFERENCE_BASE, REFERENCE)?,
    })
}

#[inline]
fn inputs_from(v: &Values) -> TorqueAfsmcInputs {
    TorqueAfsmcInputs {
        q: v.vec3(Q),
        qd: v.vec3(QD),
        xd_in: v.vec3(XD_IN),
        xd_dot_in: v.vec3(XD_DOT_IN),
        xd_ddot_in: v.vec3(XD_DDOT_IN),
    }
}

#[inline]
fn write_outputs(v: &mut Values, o: &TorqueAfsmcOutputs) {
    v.set_vec3(TAU, &o.tau);
    v.set_vec3(XD, &o.xd);
    v.set_vec3(Q_D, &o.q_d);
    v.set_vec3(S, &o.s);
}

impl SampledLaw for TorqueAfsmc {
    type Inputs = TorqueAfsmcInputs;
    type Outputs = TorqueAfsmcOutputs;
    type Error = ControlError;
    const STATE_LEN: usize = 3 + THETA_LEN;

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
        let d = TorqueAfsmcParams::default();
        let q0 = default_q0();
        let mut t = Table::new();
        common::real3(&mut t, Q, "q", "Measured joint position, joint", |v, i| {
            v.unit(&RAD).input(q0[i])
        });
        common::real3(
            &mut t,
            QD,
            "qd",
            "Measured joint velocity, joint",
            |v, _| v.unit(&RAD_PER_SECOND).input(0.0),
        );
        common::push_reference_inputs(&mut t, XD_IN);
        common::real3(
            &mut t,
            XD_DDOT_IN,
            "Xd_ddot_in",
            "External reference acceleration (reference = 3), axis",
            |v, _| v.unit(&METRE_PER_SECOND2).input(0.0),
        );
        let none: [&str; 0] = [];
        common::real3(
            &mut t,
            TAU,
            "tau",
            "Joint torque command for [t, t + h], clamped to tau_max, joint",
            |v, _| v.unit(&NEWTON_METRE).nominal(10.0).output(none),
        );
        common::push_reference_output(&mut t, XD);
        common::real3(
            &mut t,
            Q_D,
            "q_d",
            "Desired joint position IK(Xd) at t, joint",
            |v, _| v.unit(&RAD).output(none),
        );
        common::real3(
            &mut t,
            S,
            "s",
            "Sliding variable edot + 2 Lambda e + Lambda^2 integral(e), joint",
            |v, _| v.unit(&RAD_PER_SECOND).output(none),
        );
        common::nonnegative3(
            &mut t,
            LAMBDA,
            "Lambda",
            "Bandwidth of the sliding surface, joint",
            &PER_SECOND,
            &d.lambda,
        );
        common::nonnegative3(
            &mut t,
            K_D,
            "K_D",
            "Sliding-variable feedback gain, joint",
            &NM_S_PER_RAD,
            &d.k_d,
        );
        common::nonnegative3(
            &mut t,
            W,
            "W",
            "Robust switching gain, joint",
            &NEWTON_METRE,
            &d.w,
        );
        common::positive3(
            &mut t,
            PHI,
            "Phi",
            "Boundary-layer width of sat(s / Phi), joint",
            &RAD_PER_SECOND,
            &d.phi,
        );
        common::nonnegative3(
            &mut t,
            GAMMA_THETA,
            "gamma_theta",
            "Fuzzy adaptation rate: theta' = -gamma_theta s xi, joint",
            &NM_PER_RAD,
            &d.gamma_theta,
        );
        common::positive3(
            &mut t,
            TAU_MAX,
            "tau_max",
            "Command limit, joint",
            &NEWTON_METRE,
            &d.tau_max,
        );
        common::push_nominal_links(&mut t, D1_HAT, d.d1_hat, d.a2_hat, d.a3_hat);
        common::nonnegative(
            &mut t,
            THETA_MAX,
            "theta_max",
            "Bound of every fuzzy consequent",
            &NEWTON_METRE,
            d.theta_max,
        );
        common::positive(
            &mut t,
            SPAN_E,
            "fuzzy_span_e",
            "Outermost centre of the fuzzy sets on e",
            &RAD,
            d.fuzzy_span_e,
        );
        common::positive(
            &mut t,
            SPAN_EDOT,
            "fuzzy_span_edot",
            "Outermost centre of the fuzzy sets on edot",
            &RAD_PER_SECOND,
            d.fuzzy_span_edot,
        );
        common::nonnegative(
            &mut t,
            SIGMA,
            "sigma",
            "Sigma-modification leakage rate of the fuzzy consequents (0 = none)",
            &PER_SECOND,
            d.sigma,
        );
        common::push_reference_reals(&mut t, REFERENCE_BASE);
        common::integer(
            &mut t,
            ELBOW,
            "elbow",
            "Inverse-kinematics branch of q_d: 1 = elbow up (matches the plant's default), 2 = elbow down",
            1.0,
            2.0,
            d.elbow.code() as f64,
        );
        common::push_common_integers(&mut t, ANTI_WINDUP, d.anti_windup);
        t
    }

    #[inline]
    fn build(v: &Values) -> Result<Self, ModelError> {
        TorqueAfsmc::new(params_from(v)?).map_err(crate::param_error)
    }

    #[inline(always)]
    fn inputs(v: &Values) -> TorqueAfsmcInputs {
        inputs_from(v)
    }

    #[inline(always)]
    fn publish(v: &mut Values, o: &TorqueAfsmcOutputs) {
        write_outputs(v, o);
    }

    #[inline]
    fn command(
        &self,
        t: f64,
        inputs: &TorqueAfsmcInputs,
    ) -> Result<TorqueAfsmcOutputs, ControlError> {
        self.output(t, inputs)
    }

    #[inline]
    fn advance(
        &mut self,
        t: f64,
        h: f64,
        inputs: &TorqueAfsmcInputs,
    ) -> Result<TorqueAfsmcOutputs, ControlError> {
        self.step(t, h, inputs)
    }

    #[inline]
    fn save(&self, out: &mut [f64]) {
        let s = self.snapshot();
        sampled::pack(out, &[s.int_e.as_slice(), s.theta.as_slice()]);
    }

    #[inline]
    fn load(&mut self, s: &[f64]) {
        let mut snap = self.snapshot();
        sampled::unpack(
            s,
            &mut [snap.int_e.as_mut_slice(), snap.theta.as_mut_slice()],
        );
        self.restore(&snap);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_legal_and_defaults_round_trip() {
        let t = TorqueAfsmcController::table();
        assert!(t.lint().is_empty(), "{:#?}", t.lint());
        assert_eq!(t.reals.len(), N_REAL);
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
            assert_eq!(v.vec3(TAU), direct.step(tk, 1e-3, &inputs).unwrap().tau);
        }
        let mut s = vec![0.0; TorqueAfsmcController::STATE_LEN];
        fmu.save(&mut s);
        let mut other = TorqueAfsmcController::start(&mut t.start_values(), 0.0).unwrap();
        other.load(&s).unwrap();
        assert_eq!(other.ctrl.snapshot(), fmu.ctrl.snapshot());
    }
}
