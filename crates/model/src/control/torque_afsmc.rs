//! The torque-based joint-space baseline the paper compares against:
//! Ho, Wong & Rad (2007), "Robust fuzzy tracking control for robotic
//! manipulators". **This is a reconstruction**: the paper's text was not
//! available; it follows its abstract (adaptive fuzzy approximation of the
//! unknown dynamics plus an integral sliding surface, torque output, joint
//! space) as docs/control.md sets it out ("The torque baseline"):
//! ```text
//! q_d = IK(X_d),  qd_d = J^-1 Xd_dot,  qdd_d = J^-1 (Xd_ddot - Jdot qd_d)   (J, Jdot at q_d)
//! e = q - q_d,  s = edot + 2 Lambda e + Lambda^2 int(e)
//! tau = fhat - K_D s - W sat(s / Phi),   fhat_i = theta_i . xi_i(e_i, edot_i)
//! theta_i' = -gamma_theta_i s_i xi_i
//! ```
//! fhat_i approximates the i-th component of `D qdd_r + C qd_r + G + F`
//! (`qd_r = qd_d - 2 Lambda e - Lambda^2 int(e)`). The consequents are
//! bounded by projection onto `|theta| <= theta_max` and, by default,
//! sigma-modification (`- sigma theta` in the law); the command is clamped
//! to `tau_max[i]`, and while it is, the integral of e and theta are frozen
//! when `anti_windup` is on (as in the voltage law). It measures q and qd.

use super::bank::{adapt, geometry, nominal_geometry, Factors, FuzzyBank};
/// The sets (per input e_i, edot_i), rules and consequents (column i for
/// joint i, N m) of the joints' approximators, as the voltage law's.
pub use super::bank::{AxisFuzzy as JointFuzzy, Theta, FUZZY_RULES, FUZZY_SETS};
use super::fuzzy::FuzzySets;
use super::joint_space::{joint_reference, wrap_first, JointReference};
use super::trajectory::{RefSample, ReferenceKind, ReferenceParams};
use super::{check_finite, check_step, check_time, ControlError};
use crate::physics::params::{each, non_negative, positive};
use crate::physics::{Elbow, Geometry, ParamError};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Parameters of the baseline. Field docs give the FMI names; index i is
/// the joint.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TorqueAfsmcParams {
    /// `Lambda[i]`, 1/s: bandwidth of the sliding surface.
    pub lambda: Vector3<f64>,
    /// `K_D[i]`, N m s/rad.
    pub k_d: Vector3<f64>,
    /// `W[i]`, N m: robust switching gain.
    pub w: Vector3<f64>,
    /// `Phi[i]`, rad/s: boundary-layer width of sat(s / Phi).
    pub phi: Vector3<f64>,
    /// `gamma_theta[i]`: fuzzy adaptation rate.
    pub gamma_theta: Vector3<f64>,
    /// `tau_max[i]`, N m: command limit (default the plant's stall torque
    /// `(Km/r) u_max / R` = 137.9 N m).
    pub tau_max: Vector3<f64>,
    /// `d1_hat`, `a2_hat`, `a3_hat`, m: nominal geometry for IK and J.
    pub d1_hat: f64,
    pub a2_hat: f64,
    pub a3_hat: f64,
    /// `elbow`: IK branch, matching the plant's initial configuration.
    pub elbow: Elbow,
    /// `theta_max`, N m: bound of every consequent.
    pub theta_max: f64,
    /// `fuzzy_span_e`, rad, and `fuzzy_span_edot`, rad/s: outermost centres.
    pub fuzzy_span_e: f64,
    pub fuzzy_span_edot: f64,
    /// `sigma`, 1/s: sigma-modification leakage of theta (0 = projection
    /// only). Without it the consequents drift to the box in a long run
    /// (docs/control.md, "Long run").
    pub sigma: f64,
    /// `anti_windup`.
    pub anti_windup: bool,
    /// `reference` and the trajectories' parameters.
    pub reference: ReferenceParams,
}

impl Default for TorqueAfsmcParams {
    /// The project default (docs/control.md).
    fn default() -> Self {
        TorqueAfsmcParams {
            lambda: Vector3::repeat(20.0),
            k_d: Vector3::repeat(100.0),
            w: Vector3::repeat(5.0),
            phi: Vector3::repeat(0.05),
            gamma_theta: Vector3::repeat(2000.0),
            tau_max: Vector3::repeat(0.35 / 0.05 * 40.0 / 2.03),
            d1_hat: 0.5,
            a2_hat: 0.5,
            a3_hat: 0.5,
            elbow: Elbow::Up,
            theta_max: 150.0,
            fuzzy_span_e: 0.02,
            fuzzy_span_edot: 0.2,
            sigma: 0.1,
            anti_windup: true,
            reference: ReferenceParams::default(),
        }
    }
}

impl TorqueAfsmcParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        each("Lambda", &self.lambda, non_negative)?;
        each("K_D", &self.k_d, non_negative)?;
        each("W", &self.w, non_negative)?;
        each("Phi", &self.phi, positive)?;
        each("gamma_theta", &self.gamma_theta, non_negative)?;
        each("tau_max", &self.tau_max, positive)?;
        nominal_geometry(self.d1_hat, self.a2_hat, self.a3_hat)?;
        non_negative("theta_max", self.theta_max)?;
        positive("fuzzy_span_e", self.fuzzy_span_e)?;
        positive("fuzzy_span_edot", self.fuzzy_span_edot)?;
        non_negative("sigma", self.sigma)?;
        self.reference.validate()
    }

    pub fn geometry(&self) -> Geometry {
        geometry(self.d1_hat, self.a2_hat, self.a3_hat)
    }

    pub fn fuzzy_sets(&self) -> FuzzySets<2, FUZZY_SETS> {
        FuzzySets::uniform([self.fuzzy_span_e, self.fuzzy_span_edot])
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TorqueAfsmcInputs {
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
pub struct TorqueAfsmcOutputs {
    /// `tau[i]`, N m: clamped joint torques.
    pub tau: Vector3<f64>,
    /// `Xd[i]`, m: reference position at t.
    pub xd: Vector3<f64>,
    /// `q_d[i]`, rad: desired joint positions.
    pub q_d: Vector3<f64>,
    /// `s[i]`, rad/s: sliding variables.
    pub s: Vector3<f64>,
    /// The fuzzy term, N m.
    pub fhat: Vector3<f64>,
    pub saturated: bool,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueAfsmcSnapshot {
    /// Integral of the joint error, rad s.
    pub int_e: Vector3<f64>,
    pub theta: Theta,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueAfsmc {
    params: TorqueAfsmcParams,
    geometry: Geometry,
    fuzzy: FuzzyBank,
    state: TorqueAfsmcSnapshot,
}

/// What one evaluation hands to the adaptation law besides the outputs:
/// the joint error and, per joint, the fuzzy basis in factored form (10
/// numbers instead of the 25 of xi; the full matrix was a 600-byte copy
/// per update).
#[derive(Default)]
struct Scratch {
    e: Vector3<f64>,
    factors: Factors,
}

impl TorqueAfsmc {
    pub fn new(params: TorqueAfsmcParams) -> Result<Self, ParamError> {
        params.validate()?;
        let fuzzy = FuzzyBank::new(params.fuzzy_sets())?;
        Ok(TorqueAfsmc {
            geometry: params.geometry(),
            fuzzy,
            state: TorqueAfsmcSnapshot {
                int_e: Vector3::zeros(),
                theta: Theta::zeros(),
            },
            params,
        })
    }

    pub fn params(&self) -> &TorqueAfsmcParams {
        &self.params
    }

    pub fn reset(&mut self) {
        self.state = TorqueAfsmcSnapshot {
            int_e: Vector3::zeros(),
            theta: Theta::zeros(),
        };
    }

    pub fn snapshot(&self) -> TorqueAfsmcSnapshot {
        self.state
    }

    pub fn restore(&mut self, s: &TorqueAfsmcSnapshot) {
        self.state = *s;
    }

    pub fn output(
        &self,
        t: f64,
        inputs: &TorqueAfsmcInputs,
    ) -> Result<TorqueAfsmcOutputs, ControlError> {
        check_time(t)?;
        self.evaluate(t, inputs, &mut Scratch::default())
    }

    pub fn step(
        &mut self,
        t: f64,
        h: f64,
        inputs: &TorqueAfsmcInputs,
    ) -> Result<TorqueAfsmcOutputs, ControlError> {
        check_step(t, h)?;
        let mut scratch = Scratch::default();
        let out = self.evaluate(t, inputs, &mut scratch)?;
        if out.saturated && self.params.anti_windup {
            return Ok(out);
        }
        let p = &self.params;
        let st = &mut self.state;
        st.int_e += scratch.e * h;
        // theta + h (-gamma_theta s xi - sigma theta), regrouped as
        // `theta (1 - h sigma) + (-h gamma_theta s) xi` (the test
        // `adaptation_update_matches_the_law_as_written`).
        let decay = 1.0 - h * p.sigma;
        let gain = Vector3::from_fn(|i, _| -h * p.gamma_theta[i] * out.s[i]);
        adapt(
            &mut st.theta,
            &scratch.factors,
            decay,
            &gain,
            [true; 3],
            p.theta_max,
        );
        Ok(out)
    }

    #[inline(always)]
    fn evaluate(
        &self,
        t: f64,
        inputs: &TorqueAfsmcInputs,
        scratch: &mut Scratch,
    ) -> Result<TorqueAfsmcOutputs, ControlError> {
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
        // qdd_d = J^-1 (Xd_ddot - Jdot qd_d) enters only fhat's target
        // (D qdd_r + ...), which the fuzzy system learns; the law itself
        // needs e and edot, so qdd_d is not computed.
        let JointReference { q_d, qd_d, .. } = joint_reference(&self.geometry, p.elbow, &r)?;
        let mut e = inputs.q - q_d;
        wrap_first(&mut e);
        let edot = inputs.qd - qd_d;
        let st = &self.state;
        let l = &p.lambda;
        let s = edot + (l * 2.0).component_mul(&e) + l.component_mul(l).component_mul(&st.int_e);
        let fhat = self
            .fuzzy
            .evaluate(&st.theta, &e, &edot, &mut scratch.factors);
        scratch.e = e;
        let robust = Vector3::from_fn(|i, _| p.w[i] * (s[i] / p.phi[i]).clamp(-1.0, 1.0));
        let tau_raw = fhat - p.k_d.component_mul(&s) - robust;
        if !tau_raw.iter().all(|x| x.is_finite()) {
            return Err(ControlError::NonFiniteCommand);
        }
        let saturated = (0..3).any(|i| tau_raw[i].abs() > p.tau_max[i]);
        let tau = Vector3::from_fn(|i, _| tau_raw[i].clamp(-p.tau_max[i], p.tau_max[i]));
        Ok(TorqueAfsmcOutputs {
            tau,
            xd: r.x,
            q_d,
            s,
            fhat,
            saturated,
        })
    }
}

impl super::Law for TorqueAfsmc {
    type Params = TorqueAfsmcParams;
    type Inputs = TorqueAfsmcInputs;
    type Outputs = TorqueAfsmcOutputs;
    const STATE_LEN: usize = 3 + super::bank::FUZZY_RULES * 3;

    #[inline]
    fn new(params: TorqueAfsmcParams) -> Result<Self, ParamError> {
        TorqueAfsmc::new(params)
    }

    #[inline]
    fn output(
        &self,
        t: f64,
        inputs: &TorqueAfsmcInputs,
    ) -> Result<TorqueAfsmcOutputs, ControlError> {
        TorqueAfsmc::output(self, t, inputs)
    }

    #[inline]
    fn step(
        &mut self,
        t: f64,
        h: f64,
        inputs: &TorqueAfsmcInputs,
    ) -> Result<TorqueAfsmcOutputs, ControlError> {
        TorqueAfsmc::step(self, t, h, inputs)
    }

    fn save(&self, out: &mut [f64]) {
        let s = self.snapshot();
        super::pack(out, &[s.int_e.as_slice(), s.theta.as_slice()]);
    }

    fn load(&mut self, s: &[f64]) {
        let mut snap = self.snapshot();
        super::unpack(
            s,
            &mut [snap.int_e.as_mut_slice(), snap.theta.as_mut_slice()],
        );
        self.restore(&snap);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn on_reference() -> (TorqueAfsmc, TorqueAfsmcInputs) {
        let c = TorqueAfsmc::new(TorqueAfsmcParams::default()).unwrap();
        let p = c.params();
        let r = p.reference.path.sample(0.0);
        let q = p.geometry().inverse(&r.x, Elbow::Up).unwrap();
        let qd = p.geometry().solve_jacobian(&q, &r.v).unwrap();
        (
            c,
            TorqueAfsmcInputs {
                q,
                qd,
                ..Default::default()
            },
        )
    }

    #[test]
    fn on_the_reference_the_command_is_zero_and_errors_push_back() {
        let (c, mut inp) = on_reference();
        let out = c.output(0.0, &inp).unwrap();
        assert!(out.s.amax() < 1e-12 && out.tau.amax() < 1e-9, "{out:?}");
        inp.q[1] += 0.01;
        let out = c.output(0.0, &inp).unwrap();
        // e2 > 0: s2 = 2 Lambda e2 = 0.4, tau2 = -K_D 0.4 - W sat(8) = -45.
        assert!((out.s[1] - 0.4).abs() < 1e-9);
        assert!((out.tau[1] + 45.0).abs() < 1e-6, "{}", out.tau);
    }

    #[test]
    fn adaptation_sign_opposes_s_and_snapshot_restores() {
        let (mut c, mut inp) = on_reference();
        inp.q[2] += 0.01;
        let first = c.step(0.0, 1e-3, &inp).unwrap();
        let after = c.output(1e-3, &inp).unwrap();
        // s3 > 0, so theta moves to make fhat3 negative.
        assert!(first.s[2] > 0.0 && after.fhat[2] < 0.0);
        let snap = c.snapshot();
        let mut a = c;
        let ra: Vec<_> = (2..40)
            .map(|k| a.step(k as f64 * 1e-3, 1e-3, &inp).unwrap())
            .collect();
        c.reset();
        c.restore(&snap);
        let rc: Vec<_> = (2..40)
            .map(|k| c.step(k as f64 * 1e-3, 1e-3, &inp).unwrap())
            .collect();
        assert_eq!(ra, rc);
    }

    /// The update regroups the law's arithmetic and works on the fuzzy
    /// basis in factored form; here it is checked against the law as
    /// written, with the Gaussians evaluated directly, on random states.
    #[test]
    fn adaptation_update_matches_the_law_as_written() {
        let mut seed = 0.414f64;
        let mut next = || {
            seed = (seed * 911.0 + 0.377).fract();
            seed - 0.5
        };
        let mut checked = 0;
        for n in 0..300 {
            let (mut c, mut inp) = on_reference();
            let p = *c.params();
            let snap = TorqueAfsmcSnapshot {
                int_e: Vector3::from_fn(|_, _| next() * 1e-3),
                theta: Theta::from_fn(|_, _| next() * 40.0),
            };
            c.restore(&snap);
            inp.q += Vector3::from_fn(|_, _| next() * 0.03);
            inp.qd += Vector3::from_fn(|_, _| next() * 0.3);
            // Near t = 0, where the inputs were put on the reference.
            let (t, h) = (n as f64 * 1e-5, 1e-3);
            let before = c.output(t, &inp).unwrap();
            let out = c.step(t, h, &inp).unwrap();
            assert_eq!(before, out);
            if out.saturated {
                continue;
            }
            checked += 1;
            let sets = p.fuzzy_sets();
            let r = p.reference.path.sample(t);
            let g = p.geometry();
            let q_d = g.inverse(&r.x, p.elbow).unwrap();
            let qd_d = g.jacobian_inverse(&q_d).unwrap() * r.v;
            let st = c.snapshot();
            for i in 0..3 {
                let z = [inp.q[i] - q_d[i], inp.qd[i] - qd_d[i]];
                let w = sets.direct_weights(z);
                let fhat: f64 = (0..25).map(|r| snap.theta[(r, i)] * w[r]).sum();
                assert!((out.fhat[i] - fhat).abs() <= 1e-11, "fhat {i}");
                for (r, wr) in w.iter().enumerate() {
                    let th = snap.theta[(r, i)];
                    let d = -p.gamma_theta[i] * out.s[i] * wr - p.sigma * th;
                    let want = (th + h * d).clamp(-p.theta_max, p.theta_max);
                    assert!((st.theta[(r, i)] - want).abs() <= 1e-11, "theta {r} {i}");
                }
            }
        }
        assert!(checked > 150, "{checked}");
    }

    #[test]
    fn errors_are_reported() {
        let (mut c, mut inp) = on_reference();
        inp.qd[0] = f64::INFINITY;
        assert_eq!(
            c.step(0.0, 1e-3, &inp).unwrap_err().to_string(),
            "input qd[1] is not finite"
        );
        let mut p = TorqueAfsmcParams::default();
        p.reference.kind = ReferenceKind::External;
        let c = TorqueAfsmc::new(p).unwrap();
        let inp = TorqueAfsmcInputs {
            xd_in: Vector3::new(3.0, 0.0, 0.5),
            ..Default::default()
        };
        assert!(matches!(
            c.output(0.0, &inp),
            Err(ControlError::Unreachable(_))
        ));
        let mut p = TorqueAfsmcParams::default();
        p.phi[1] = 0.0;
        assert_eq!(TorqueAfsmc::new(p).unwrap_err().name.to_string(), "Phi[2]");
        let mut p = TorqueAfsmcParams::default();
        p.tau_max[2] = -1.0;
        assert_eq!(
            TorqueAfsmc::new(p).unwrap_err().name.to_string(),
            "tau_max[3]"
        );
    }
}
