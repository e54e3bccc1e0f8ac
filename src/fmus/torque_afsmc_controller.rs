//! TorqueAfsmcController: the adapter between the FMI layer and
//! [`crate::control::TorqueAfsmc`], the torque-based joint-space baseline
//! (a reconstruction of Ho, Wong & Rad 2007; see its module docs).
//!
//! Same sampled-data semantics as AfsmcController: outputs after
//! doStep(t, h) are the command for [t, t + h] from the inputs at t; no
//! direct feed-through under `<Outputs>`; InitialUnknowns depend on the
//! inputs and parameters. Input start values: the plant's default initial
//! configuration at rest.

use super::arm_plant::default_q0;
use super::common::{self, REFERENCE_REALS};
use crate::control::{TorqueAfsmc, TorqueAfsmcInputs, TorqueAfsmcOutputs, TorqueAfsmcParams};
use crate::fmi::units::*;
use crate::fmi::{FmuModel, ModelError, ModelInfo, Table, Values, Variable};
use crate::physics::Elbow;
use nalgebra::Vector3;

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

pub struct TorqueAfsmcController {
    ctrl: TorqueAfsmc,
}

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

fn inputs_from(v: &Values) -> TorqueAfsmcInputs {
    TorqueAfsmcInputs {
        q: v.vec3(Q),
        qd: v.vec3(QD),
        xd_in: v.vec3(XD_IN),
        xd_dot_in: v.vec3(XD_DOT_IN),
        xd_ddot_in: v.vec3(XD_DDOT_IN),
    }
}

fn write_outputs(v: &mut Values, o: &TorqueAfsmcOutputs) {
    v.set_vec3(TAU, &o.tau);
    v.set_vec3(XD, &o.xd);
    v.set_vec3(Q_D, &o.q_d);
    v.set_vec3(S, &o.s);
}

impl FmuModel for TorqueAfsmcController {
    const STATE_LEN: usize = 3 + THETA_LEN;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "TorqueAfsmcController",
            model_name: "TorqueAfsmcController",
            description: "Torque-based joint-space adaptive fuzzy sliding-mode baseline (a reconstruction of \
                          Ho, Wong & Rad 2007 from its abstract): torque output, feedback of q and qd",
            author: "afsmc project",
            version: env!("CARGO_PKG_VERSION"),
            default_experiment: (0.0, 10.0, 1e-3),
            documentation: "Sampled-data controller: doStep(t, h) computes tau for [t, t + h] from the inputs held \
                            at t, then advances the integral of the joint error and the fuzzy consequents over h. \
                            The law is a reconstruction: the paper it follows was not available.",
        }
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
        common::real3(
            &mut t,
            XD_IN,
            "Xd_in",
            "External reference position (reference = 3), axis",
            |v, i| v.unit(&METRE).input(common_x0()[i]),
        );
        common::real3(
            &mut t,
            XD_DOT_IN,
            "Xd_dot_in",
            "External reference velocity (reference = 3), axis",
            |v, _| v.unit(&METRE_PER_SECOND).input(0.0),
        );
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
        common::real3(&mut t, XD, "Xd", "Reference position at t, axis", |v, _| {
            v.unit(&METRE).output(none)
        });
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
        common::real3(
            &mut t,
            LAMBDA,
            "Lambda",
            "Bandwidth of the sliding surface, joint",
            |v, i| v.unit(&PER_SECOND).min(0.0).parameter(d.lambda[i]),
        );
        common::real3(
            &mut t,
            K_D,
            "K_D",
            "Sliding-variable feedback gain, joint",
            |v, i| v.unit(&NM_S_PER_RAD).min(0.0).parameter(d.k_d[i]),
        );
        common::real3(&mut t, W, "W", "Robust switching gain, joint", |v, i| {
            v.unit(&NEWTON_METRE).min(0.0).parameter(d.w[i])
        });
        common::real3(
            &mut t,
            PHI,
            "Phi",
            "Boundary-layer width of sat(s / Phi), joint",
            |v, i| v.unit(&RAD_PER_SECOND).min(0.0).parameter(d.phi[i]),
        );
        common::real3(
            &mut t,
            GAMMA_THETA,
            "gamma_theta",
            "Fuzzy adaptation rate: theta' = -gamma_theta s xi, joint",
            |v, i| v.unit(&NM_PER_RAD).min(0.0).parameter(d.gamma_theta[i]),
        );
        common::real3(
            &mut t,
            TAU_MAX,
            "tau_max",
            "Command limit, joint",
            |v, i| v.unit(&NEWTON_METRE).min(0.0).parameter(d.tau_max[i]),
        );
        t.push_at(
            D1_HAT,
            Variable::real("d1_hat", "Nominal link 1 offset")
                .unit(&METRE)
                .min(0.0)
                .parameter(d.d1_hat),
        );
        t.push_at(
            A2_HAT,
            Variable::real("a2_hat", "Nominal link 2 length")
                .unit(&METRE)
                .min(0.0)
                .parameter(d.a2_hat),
        );
        t.push_at(
            A3_HAT,
            Variable::real("a3_hat", "Nominal link 3 length")
                .unit(&METRE)
                .min(0.0)
                .parameter(d.a3_hat),
        );
        t.push_at(
            THETA_MAX,
            Variable::real("theta_max", "Bound of every fuzzy consequent")
                .unit(&NEWTON_METRE)
                .min(0.0)
                .parameter(d.theta_max),
        );
        t.push_at(
            SPAN_E,
            Variable::real("fuzzy_span_e", "Outermost centre of the fuzzy sets on e")
                .unit(&RAD)
                .min(0.0)
                .parameter(d.fuzzy_span_e),
        );
        t.push_at(
            SPAN_EDOT,
            Variable::real(
                "fuzzy_span_edot",
                "Outermost centre of the fuzzy sets on edot",
            )
            .unit(&RAD_PER_SECOND)
            .min(0.0)
            .parameter(d.fuzzy_span_edot),
        );
        t.push_at(
            SIGMA,
            Variable::real(
                "sigma",
                "Sigma-modification leakage rate of the fuzzy consequents (0 = none)",
            )
            .unit(&PER_SECOND)
            .min(0.0)
            .parameter(d.sigma),
        );
        common::push_reference_reals(&mut t, REFERENCE_BASE);
        t.push_at(
            ELBOW,
            Variable::integer("elbow", "Inverse-kinematics branch of q_d: 1 = elbow up (matches the plant's default), 2 = elbow down")
                .min(1.0)
                .max(2.0)
                .parameter(d.elbow.code() as f64),
        );
        t.push_at(ANTI_WINDUP, common::anti_windup_integer(d.anti_windup));
        t.push_at(REFERENCE, common::reference_integer());
        let deps = common::knowns(&t);
        common::set_output_dependencies(&mut t, &deps);
        t
    }

    fn initial_outputs(v: &mut Values, t0: f64) -> Result<(), ModelError> {
        let ctrl = TorqueAfsmc::new(params_from(v)?)?;
        let out = ctrl
            .output(t0, &inputs_from(v))
            .map_err(|e| ModelError::new(e.to_string()))?;
        write_outputs(v, &out);
        Ok(())
    }

    fn start(v: &mut Values, t0: f64) -> Result<Self, ModelError> {
        let ctrl = TorqueAfsmc::new(params_from(v)?)?;
        let out = ctrl
            .output(t0, &inputs_from(v))
            .map_err(|e| ModelError::new(format!("initial command: {e}")))?;
        write_outputs(v, &out);
        Ok(TorqueAfsmcController { ctrl })
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64) -> Result<(), ModelError> {
        let out = self
            .ctrl
            .step(t, h, &inputs_from(v))
            .map_err(|e| ModelError::new(e.to_string()))?;
        write_outputs(v, &out);
        Ok(())
    }

    fn save(&self, out: &mut [f64]) {
        let s = self.ctrl.snapshot();
        out[0..3].copy_from_slice(s.int_e.as_slice());
        out[3..].copy_from_slice(s.theta.as_slice());
    }

    fn load(&mut self, s: &[f64]) -> Result<(), ModelError> {
        if s.len() != Self::STATE_LEN || !s.iter().all(|x| x.is_finite()) {
            return Err(ModelError::new(
                "controller state vector has the wrong length or is not finite",
            ));
        }
        let mut snap = self.ctrl.snapshot();
        snap.int_e = Vector3::from_column_slice(&s[0..3]);
        snap.theta.as_mut_slice().copy_from_slice(&s[3..]);
        self.ctrl.restore(&snap);
        Ok(())
    }
}

/// X of the plant's default initial configuration.
fn common_x0() -> Vector3<f64> {
    let arm = crate::physics::ArmParams::paper_default();
    crate::physics::Geometry {
        d1: arm.links.d1,
        a2: arm.links.a2,
        a3: arm.links.a3,
    }
    .forward(&default_q0())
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
