//! AfsmcController: the adapter between the FMI layer and
//! [`crate::control::Afsmc`] (the paper's voltage AFSMC).
//!
//! Sampled-data semantics (DESIGN section 7): `fmi2DoStep(t, h)` computes
//! the command for [t, t + h] from the inputs held at t, publishes it as
//! the outputs, then advances the integrators over h. In Initialization
//! Mode the outputs are the command from the initial inputs. So under
//! `<Outputs>` nothing depends on an input at a communication point
//! (`dependencies=""`), while the InitialUnknowns depend on the inputs and
//! parameters. The input start values are the plant's default initial
//! configuration (q0, X(q0), I = 0), so that a master that reads the outputs
//! in Initialization Mode before connecting the inputs gets a finite
//! command rather than a singular Jacobian at q = 0.

use super::arm_plant::default_q0;
use super::common::{self, REFERENCE_REALS};
use crate::control::{
    AdaptationBounding, Afsmc, AfsmcInputs, AfsmcOutputs, AfsmcParams, AfsmcSnapshot, BoundLaw,
    Variant,
};
use crate::fmi::units::*;
use crate::fmi::{FmuModel, ModelError, ModelInfo, Table, Values, Variable};
use crate::physics::{ArmParams, Geometry};
use nalgebra::Vector3;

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

pub struct AfsmcController {
    ctrl: Afsmc,
}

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

fn inputs_from(v: &Values) -> AfsmcInputs {
    AfsmcInputs {
        x: v.vec3(X),
        q: v.vec3(Q),
        i: v.vec3(I),
        xd_in: v.vec3(XD_IN),
        xd_dot_in: v.vec3(XD_DOT_IN),
    }
}

fn write_outputs(v: &mut Values, o: &AfsmcOutputs) {
    v.set_vec3(U, &o.u);
    v.set_vec3(XD, &o.xd);
    v.set_vec3(E, &o.e);
    v.set_vec3(S, &o.s);
    v.set_vec3(P, &o.p);
}

impl FmuModel for AfsmcController {
    const STATE_LEN: usize = 3 + THETA_LEN + 3;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "AfsmcController",
            model_name: "AfsmcController",
            description: "Decentralised adaptive fuzzy sliding-mode controller of Wang (2025): voltage output, \
                          workspace feedback (X, q, I), one fuzzy approximator per workspace axis",
            author: "afsmc project",
            version: env!("CARGO_PKG_VERSION"),
            default_experiment: (0.0, 10.0, 1e-3),
            documentation: "Sampled-data controller: doStep(t, h) computes the command u for [t, t + h] from the \
                            inputs held at t, then advances the integral of e, the fuzzy consequents theta and the \
                            switching bounds P over h. See docs/control.md of the project for the law and its tuning.",
        }
    }

    fn table() -> Table {
        let d = AfsmcParams::default();
        let arm = ArmParams::paper_default();
        let q0 = default_q0();
        let x0 = Geometry {
            d1: arm.links.d1,
            a2: arm.links.a2,
            a3: arm.links.a3,
        }
        .forward(&q0);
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
        common::real3(
            &mut t,
            XD_IN,
            "Xd_in",
            "External reference position (reference = 3), axis",
            |v, i| v.unit(&METRE).input(x0[i]),
        );
        common::real3(
            &mut t,
            XD_DOT_IN,
            "Xd_dot_in",
            "External reference velocity (reference = 3), axis",
            |v, _| v.unit(&METRE_PER_SECOND).input(0.0),
        );
        let none: [&str; 0] = [];
        common::real3(
            &mut t,
            U,
            "u",
            "Motor voltage command for [t, t + h], clamped to u_max, motor",
            |v, _| v.unit(&VOLT).nominal(10.0).output(none),
        );
        common::real3(&mut t, XD, "Xd", "Reference position at t, axis", |v, _| {
            v.unit(&METRE).output(none)
        });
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
        common::real3(
            &mut t,
            ALPHA,
            "alpha",
            "Sliding-surface and error gain, axis",
            |v, i| v.unit(&PER_SECOND).min(0.0).parameter(d.alpha[i]),
        );
        common::real3(
            &mut t,
            MU,
            "mu",
            "Fixed part of the switching gain, axis",
            |v, i| v.unit(&METRE_PER_SECOND).min(0.0).parameter(d.mu[i]),
        );
        t.push_at(
            GAMMA,
            Variable::real("gamma", "Slope of tanh(gamma S)")
                .unit(&PER_METRE)
                .min(0.0)
                .parameter(d.gamma),
        );
        t.push_at(
            GAMMA1,
            Variable::real("gamma1", "Fuzzy adaptation rate: theta' = gamma1 S xi")
                .unit(&PER_SECOND2)
                .min(0.0)
                .parameter(d.gamma1),
        );
        t.push_at(
            GAMMA2,
            Variable::real("gamma2", "Switching-bound adaptation rate (p_law)")
                .unit(&PER_SECOND2)
                .min(0.0)
                .parameter(d.gamma2),
        );
        common::real3(
            &mut t,
            R_HAT,
            "R_hat",
            "Nominal armature resistance of the current feed-forward, motor",
            |v, i| v.unit(&OHM).min(0.0).parameter(d.r_hat[i]),
        );
        common::real3(
            &mut t,
            KB_HAT,
            "Kb_hat",
            "Nominal back-EMF constant (motor side), motor",
            |v, i| v.unit(&V_S_PER_RAD).min(0.0).parameter(d.kb_hat[i]),
        );
        common::real3(
            &mut t,
            GEAR_HAT,
            "r_hat",
            "Nominal gear ratio (dimensionless), joint",
            |v, i| v.min(0.0).max(1.0).parameter(d.gear_hat[i]),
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
            U_MAX,
            Variable::real("u_max", "Command limit")
                .unit(&VOLT)
                .min(0.0)
                .parameter(d.u_max),
        );
        common::real3(&mut t, P0, "P0", "Initial switching bound, axis", |v, i| {
            v.unit(&METRE_PER_SECOND).min(0.0).parameter(d.p0[i])
        });
        common::real3(
            &mut t,
            P_MAX,
            "P_max",
            "Upper bound of the switching bound, axis",
            |v, i| v.unit(&METRE_PER_SECOND).min(0.0).parameter(d.p_max[i]),
        );
        t.push_at(
            THETA_MAX,
            Variable::real("theta_max", "Bound of every fuzzy consequent (projection)")
                .unit(&METRE_PER_SECOND)
                .min(0.0)
                .parameter(d.theta_max),
        );
        t.push_at(
            DEAD_ZONE,
            Variable::real("dead_zone", "Dead zone on |S| (adaptation = 2)")
                .unit(&METRE)
                .min(0.0)
                .parameter(d.dead_zone),
        );
        t.push_at(
            SIGMA,
            Variable::real("sigma", "Leakage rate (adaptation = 3)")
                .unit(&PER_SECOND)
                .min(0.0)
                .parameter(d.sigma),
        );
        t.push_at(
            SPAN_E,
            Variable::real("fuzzy_span_e", "Outermost centre of the fuzzy sets on e")
                .unit(&METRE)
                .min(0.0)
                .parameter(d.fuzzy_span_e),
        );
        t.push_at(
            SPAN_S,
            Variable::real("fuzzy_span_S", "Outermost centre of the fuzzy sets on S")
                .unit(&METRE)
                .min(0.0)
                .parameter(d.fuzzy_span_s),
        );
        common::push_reference_reals(&mut t, REFERENCE_BASE);
        t.push_at(
            VARIANT,
            Variable::integer(
                "variant",
                "1 = nominal current feed-forward R_hat I with the fuzzy term for the lumped uncertainty (default), \
                 2 = model-free: the fuzzy term (an adaptive bias) replaces the feed-forward",
            )
            .min(1.0)
            .max(2.0)
            .parameter(d.variant.code() as f64),
        );
        t.push_at(
            ADAPTATION,
            Variable::integer(
                "adaptation",
                "Bounding of the adaptation: 1 = projection onto [-theta_max, theta_max] and [0, P_max], \
                 2 = projection and a dead zone on |S|, 3 = projection and sigma-modification",
            )
            .min(1.0)
            .max(3.0)
            .parameter(d.adaptation.code() as f64),
        );
        t.push_at(
            P_LAW,
            Variable::integer(
                "p_law",
                "Switching-bound law: 1 = P' = gamma2 |S| (paper), 2 = P' = gamma2 S tanh(gamma S)",
            )
            .min(1.0)
            .max(2.0)
            .parameter(d.p_law.code() as f64),
        );
        t.push_at(ANTI_WINDUP, common::anti_windup_integer(d.anti_windup));
        t.push_at(REFERENCE, common::reference_integer());
        let deps = common::knowns(&t);
        common::set_output_dependencies(&mut t, &deps);
        t
    }

    fn initial_outputs(v: &mut Values, t0: f64) -> Result<(), ModelError> {
        let ctrl = Afsmc::new(params_from(v)?)?;
        let out = ctrl
            .output(t0, &inputs_from(v))
            .map_err(|e| ModelError::new(e.to_string()))?;
        write_outputs(v, &out);
        Ok(())
    }

    fn start(v: &mut Values, t0: f64) -> Result<Self, ModelError> {
        let ctrl = Afsmc::new(params_from(v)?)?;
        let out = ctrl
            .output(t0, &inputs_from(v))
            .map_err(|e| ModelError::new(format!("initial command: {e}")))?;
        write_outputs(v, &out);
        Ok(AfsmcController { ctrl })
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
        out[3..3 + THETA_LEN].copy_from_slice(s.theta.as_slice());
        out[3 + THETA_LEN..].copy_from_slice(s.p.as_slice());
    }

    fn load(&mut self, s: &[f64]) -> Result<(), ModelError> {
        if s.len() != Self::STATE_LEN || !s.iter().all(|x| x.is_finite()) {
            return Err(ModelError::new(
                "controller state vector has the wrong length or is not finite",
            ));
        }
        let mut snap: AfsmcSnapshot = self.ctrl.snapshot();
        snap.int_e = Vector3::from_column_slice(&s[0..3]);
        snap.theta
            .as_mut_slice()
            .copy_from_slice(&s[3..3 + THETA_LEN]);
        snap.p = Vector3::from_column_slice(&s[3 + THETA_LEN..]);
        self.ctrl.restore(&snap);
        Ok(())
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
