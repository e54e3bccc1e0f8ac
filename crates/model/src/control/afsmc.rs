//! The paper's controller: voltage-based, workspace, decentralised adaptive
//! fuzzy sliding-mode control (docs/control.md; paper eqs. 11-29 with
//! the signs re-derived there).
//!
//! Nominal task-space model `Xdot = G1 u - F1 + d`, `G1 = J^(q) r^ Kb^-1`,
//! `F1 = G1 R^ I`. With `e = X - Xd` and the integral sliding surface
//! `S = e + alpha .* int(e)` (eq. 23):
//! ```text
//! ModelFree, the paper's law (eq. 21 with 22-25), the default:
//!     u = Kb^ r^-1 J^(q)^-1 (Xd_dot - alpha e - (P + mu) tanh(gamma S) + fhat)
//!     Sdot = (fhat - F1 + d) - (P + mu) tanh(gamma S),   theta_i' = -gamma1 S_i xi_i
//! NominalFeedForward, an extension that keeps eq. 19's feed-forward:
//!     u = R^ I + Kb^ r^-1 J^(q)^-1 (Xd_dot - alpha e - (P + mu) tanh(gamma S) - fhat)
//!     Sdot = (d - fhat) - (P + mu) tanh(gamma S),        theta_i' = +gamma1 S_i xi_i
//! ```
//! `fhat_i = theta_i . xi(z_i)` per workspace axis i, with the fuzzy
//! system of [`super::fuzzy`] (5 Gaussian sets on each of two inputs, 25
//! rules), evaluated and adapted by the bank both controllers share
//! (`control/bank.rs`). The inputs z_i are chosen by [`FuzzyInputs`]; the
//! default (e_i, S_i) was the most accurate in the study of
//! docs/control.md. In the paper's law the fuzzy term stands in for
//! `F1 = G1 R I`, which depends on I and q that (e_i, S_i) do not carry:
//! there it is an adaptive bias scheduled on (e_i, S_i).
//!
//! The switching bound adapts as `P_i' = gamma2 |S_i|` ([`BoundLaw::Abs`],
//! the paper) or `gamma2 S_i tanh(gamma S_i)` ([`BoundLaw::STanh`], which
//! stops adapting inside the boundary layer). Because tanh never lets S
//! reach zero, the adaptation is bounded ([`AdaptationBounding`]): always by
//! the box `|theta| <= theta_max`, `0 <= P <= P_max`, plus a dead zone on
//! |S_i| or sigma-modification if chosen. The command is clamped
//! componentwise to `u_max` (as the plant's supply does); while any
//! component is clamped, and `anti_windup` is on, the integral of e, theta
//! and P are frozen (conditional integration): during saturation the loop
//! is open and every integrator would only wind up.
//!
//! The inputs are the measured X, q, I (no velocity sensor); X is used for
//! the error, q only for the Jacobian.

use super::bank::{adapt, geometry, nominal_geometry, Factors, FuzzyBank};
pub use super::bank::{AxisFuzzy, Theta, FUZZY_RULES, FUZZY_SETS};
use super::fuzzy::FuzzySets;
use super::trajectory::{RefSample, ReferenceParams};
use super::{check_finite, check_step, check_time, ControlError};
use crate::physics::lanes::tanh_lanes;
use crate::physics::params::{each, finite, non_negative, positive};
use crate::physics::{Geometry, ParamError, ParamName, Violation};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Where the fuzzy term enters (FMI Integer `variant`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Variant {
    /// 1: an extension, not in the paper: eq. 19's current feed-forward
    /// through the nominal R^ is kept, and the fuzzy term estimates only
    /// the lumped uncertainty d.
    NominalFeedForward,
    /// 2: the paper's law (eqs. 21-25): no R^ I feed-forward; the fuzzy
    /// term u2 stands in for F1 (eq. 25). The default.
    ModelFree,
}

impl Variant {
    pub fn code(self) -> i32 {
        match self {
            Variant::NominalFeedForward => 1,
            Variant::ModelFree => 2,
        }
    }
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            1 => Some(Variant::NominalFeedForward),
            2 => Some(Variant::ModelFree),
            _ => None,
        }
    }
}

/// How adaptation is kept bounded (FMI Integer `adaptation`). The box
/// (theta_max, P_max) applies in every mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum AdaptationBounding {
    /// 1: projection onto the box only.
    Projection,
    /// 2: no adaptation of axis i while `|S_i| < dead_zone`.
    DeadZone,
    /// 3: sigma-modification, `theta' = ... - sigma theta`,
    /// `P' = ... - sigma (P - P0)`.
    SigmaModification,
}

impl AdaptationBounding {
    pub fn code(self) -> i32 {
        match self {
            AdaptationBounding::Projection => 1,
            AdaptationBounding::DeadZone => 2,
            AdaptationBounding::SigmaModification => 3,
        }
    }
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            1 => Some(AdaptationBounding::Projection),
            2 => Some(AdaptationBounding::DeadZone),
            3 => Some(AdaptationBounding::SigmaModification),
            _ => None,
        }
    }
}

/// Adaptive law of the switching bound P (FMI Integer `p_law`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum BoundLaw {
    /// 1: `P' = gamma2 |S|` (the paper's law).
    Abs,
    /// 2: `P' = gamma2 S tanh(gamma S)` (suits the tanh switching term).
    STanh,
}

impl BoundLaw {
    pub fn code(self) -> i32 {
        match self {
            BoundLaw::Abs => 1,
            BoundLaw::STanh => 2,
        }
    }
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            1 => Some(BoundLaw::Abs),
            2 => Some(BoundLaw::STanh),
            _ => None,
        }
    }
}

/// What the fuzzy approximator of axis i is scheduled on (FMI Integer
/// `fuzzy_inputs`): two measurable signals per axis, each over five sets.
/// The paper leaves the inputs open. The choice matters most in the
/// paper's law, where the fuzzy term stands in for `F1 = G1 R I`, which
/// depends on the currents and on q, and carries the Coulomb friction's
/// flips at the joints' velocity reversals (docs/control.md, "The fuzzy
/// approximator's inputs").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FuzzyInputs {
    /// 1: (e_i, S_i), the tracking error and the sliding variable.
    ErrorSurface,
    /// 2: (Xd_dot_i, S_i): the reference velocity carries the direction
    /// of motion without a velocity sensor.
    VelocitySurface,
    /// 3: (Xd_dot_i, e_i).
    VelocityError,
    /// 4: (c_i, S_i) with the mapped current `c = J^(q) (r^/Kb^) .* I`
    /// (F1 per ohm of armature resistance).
    CurrentSurface,
    /// 5: (Xd_dot_i, c_i).
    VelocityCurrent,
}

/// One signal a fuzzy input can be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Signal {
    Error,
    Surface,
    Velocity,
    Current,
}

impl FuzzyInputs {
    pub const ALL: [FuzzyInputs; 5] = [
        FuzzyInputs::ErrorSurface,
        FuzzyInputs::VelocitySurface,
        FuzzyInputs::VelocityError,
        FuzzyInputs::CurrentSurface,
        FuzzyInputs::VelocityCurrent,
    ];

    pub fn code(self) -> i32 {
        match self {
            FuzzyInputs::ErrorSurface => 1,
            FuzzyInputs::VelocitySurface => 2,
            FuzzyInputs::VelocityError => 3,
            FuzzyInputs::CurrentSurface => 4,
            FuzzyInputs::VelocityCurrent => 5,
        }
    }

    pub fn from_code(code: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.code() == code)
    }

    /// A short name for tables: the two signals.
    pub fn label(self) -> &'static str {
        match self {
            FuzzyInputs::ErrorSurface => "(e, S)",
            FuzzyInputs::VelocitySurface => "(Xd_dot, S)",
            FuzzyInputs::VelocityError => "(Xd_dot, e)",
            FuzzyInputs::CurrentSurface => "(c, S)",
            FuzzyInputs::VelocityCurrent => "(Xd_dot, c)",
        }
    }

    fn signals(self) -> [Signal; 2] {
        match self {
            FuzzyInputs::ErrorSurface => [Signal::Error, Signal::Surface],
            FuzzyInputs::VelocitySurface => [Signal::Velocity, Signal::Surface],
            FuzzyInputs::VelocityError => [Signal::Velocity, Signal::Error],
            FuzzyInputs::CurrentSurface => [Signal::Current, Signal::Surface],
            FuzzyInputs::VelocityCurrent => [Signal::Velocity, Signal::Current],
        }
    }
}

/// Parameters of the voltage AFSMC. Field docs give the FMI name. Index i
/// is the workspace axis for alpha, mu, P0, P_max and the joint for the
/// nominal motor values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AfsmcParams {
    /// `alpha[i]`, 1/s: integral weight of the sliding surface and the
    /// proportional error gain.
    pub alpha: Vector3<f64>,
    /// `mu[i]`, m/s: fixed part of the switching gain.
    pub mu: Vector3<f64>,
    /// `gamma`, 1/m: slope of tanh(gamma S).
    pub gamma: f64,
    /// `gamma1`: fuzzy adaptation rate.
    pub gamma1: f64,
    /// `gamma2`, 1/s^2 (P in m/s, S in m): switching-bound adaptation rate.
    pub gamma2: f64,
    /// `R_hat[i]`, ohm: nominal resistance of the current feed-forward
    /// (variant 1 only; the paper's law has no feed-forward).
    pub r_hat: Vector3<f64>,
    /// `Kb_hat[i]`, V s/rad: nominal back-EMF constant (motor side).
    pub kb_hat: Vector3<f64>,
    /// `r_hat[i]`: nominal gear ratio.
    pub gear_hat: Vector3<f64>,
    /// `d1_hat`, `a2_hat`, `a3_hat`, m: nominal geometry of the Jacobian.
    pub d1_hat: f64,
    pub a2_hat: f64,
    pub a3_hat: f64,
    /// `u_max`, V: command limit.
    pub u_max: f64,
    /// `P0[i]`, m/s: initial switching bound.
    pub p0: Vector3<f64>,
    /// `P_max[i]`, m/s: upper bound of P.
    pub p_max: Vector3<f64>,
    /// `theta_max`, m/s: bound of every fuzzy consequent.
    pub theta_max: f64,
    /// `variant`.
    pub variant: Variant,
    /// `adaptation`.
    pub adaptation: AdaptationBounding,
    /// `dead_zone`, m: the dead zone on |S_i| (mode DeadZone).
    pub dead_zone: f64,
    /// `sigma`, 1/s: leakage rate (mode SigmaModification).
    pub sigma: f64,
    /// `p_law`.
    pub p_law: BoundLaw,
    /// `fuzzy_span_e`, m: outermost centre of the sets on e_i.
    pub fuzzy_span_e: f64,
    /// `fuzzy_span_S`, m: outermost centre of the sets on S_i.
    pub fuzzy_span_s: f64,
    /// `fuzzy_inputs`.
    pub fuzzy_inputs: FuzzyInputs,
    /// `fuzzy_span_v`, m/s: outermost centre of the sets on Xd_dot_i.
    pub fuzzy_span_v: f64,
    /// `fuzzy_span_c`, m/(s ohm): outermost centre of the sets on the
    /// mapped current c_i.
    pub fuzzy_span_c: f64,
    /// `anti_windup`: freeze the integrators while the command saturates.
    pub anti_windup: bool,
    /// `reference` and the trajectories' parameters.
    pub reference: ReferenceParams,
}

impl Default for AfsmcParams {
    /// The project default, chosen from the study in docs/control.md.
    fn default() -> Self {
        AfsmcParams {
            alpha: Vector3::repeat(20.0),
            mu: Vector3::repeat(0.2),
            gamma: 300.0,
            gamma1: 3000.0,
            gamma2: 1.0,
            // For the feed-forward extension: a quarter of the true 2.03 ohm
            // (docs/control.md, "The feed-forward extension").
            r_hat: Vector3::repeat(0.25 * 2.03),
            kb_hat: Vector3::repeat(0.35),
            gear_hat: Vector3::repeat(0.05),
            d1_hat: 0.5,
            a2_hat: 0.5,
            a3_hat: 0.5,
            u_max: 40.0,
            p0: Vector3::zeros(),
            p_max: Vector3::repeat(0.2),
            theta_max: 10.0,
            variant: Variant::ModelFree,
            // Projection alone lets theta drift to the box over minutes and
            // the error grows (docs/control.md, "Long run").
            adaptation: AdaptationBounding::SigmaModification,
            dead_zone: 1e-4,
            sigma: 0.1,
            p_law: BoundLaw::STanh,
            fuzzy_span_e: 0.01,
            fuzzy_span_s: 0.02,
            fuzzy_inputs: FuzzyInputs::ErrorSurface,
            // The path's largest |Xd_dot_i| is 0.126 m/s.
            fuzzy_span_v: 0.15,
            // |c_i| on the path stays below about 1 m/(s ohm).
            fuzzy_span_c: 1.0,
            anti_windup: true,
            reference: ReferenceParams::default(),
        }
    }
}

impl AfsmcParams {
    /// Refuses an unusable set, naming the first offending parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        each("alpha", &self.alpha, non_negative)?;
        each("mu", &self.mu, non_negative)?;
        positive("gamma", self.gamma)?;
        non_negative("gamma1", self.gamma1)?;
        non_negative("gamma2", self.gamma2)?;
        // R_hat = 0 is allowed: no current feed-forward.
        each("R_hat", &self.r_hat, non_negative)?;
        each("Kb_hat", &self.kb_hat, positive)?;
        each("r_hat", &self.gear_hat, positive)?;
        nominal_geometry(self.d1_hat, self.a2_hat, self.a3_hat)?;
        positive("u_max", self.u_max)?;
        each("P_max", &self.p_max, non_negative)?;
        each("P0", &self.p0, non_negative)?;
        for i in 0..3 {
            if self.p0[i] > self.p_max[i] {
                return Err(ParamError::new(
                    ParamName::element("P0", i),
                    Violation::Exceeds {
                        limit: ParamName::element("P_max", i),
                        limit_value: self.p_max[i],
                        value: self.p0[i],
                    },
                ));
            }
        }
        non_negative("theta_max", self.theta_max)?;
        non_negative("dead_zone", self.dead_zone)?;
        non_negative("sigma", self.sigma)?;
        positive("fuzzy_span_e", self.fuzzy_span_e)?;
        positive("fuzzy_span_S", self.fuzzy_span_s)?;
        positive("fuzzy_span_v", self.fuzzy_span_v)?;
        positive("fuzzy_span_c", self.fuzzy_span_c)?;
        finite("u_max", self.u_max)?;
        self.reference.validate()
    }

    pub fn geometry(&self) -> Geometry {
        geometry(self.d1_hat, self.a2_hat, self.a3_hat)
    }

    /// The sets over the two inputs of [`FuzzyInputs`], each spread over
    /// its signal's span.
    pub fn fuzzy_sets(&self) -> FuzzySets<2, FUZZY_SETS> {
        FuzzySets::uniform(self.fuzzy_inputs.signals().map(|s| self.span_of(s)))
    }

    fn span_of(&self, signal: Signal) -> f64 {
        match signal {
            Signal::Error => self.fuzzy_span_e,
            Signal::Surface => self.fuzzy_span_s,
            Signal::Velocity => self.fuzzy_span_v,
            Signal::Current => self.fuzzy_span_c,
        }
    }
}

/// Measured signals and the external reference, held at t.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AfsmcInputs {
    /// `X[i]`, m: measured end-effector position.
    pub x: Vector3<f64>,
    /// `q[i]`, rad: measured joint positions (for the Jacobian).
    pub q: Vector3<f64>,
    /// `I[i]`, A: measured motor currents.
    pub i: Vector3<f64>,
    /// `Xd_in[i]`, m (external reference only).
    pub xd_in: Vector3<f64>,
    /// `Xd_dot_in[i]`, m/s (external reference only).
    pub xd_dot_in: Vector3<f64>,
}

/// The command for [t, t + h] and diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AfsmcOutputs {
    /// `u[i]`, V: clamped motor voltages.
    pub u: Vector3<f64>,
    /// `Xd[i]`, m: the reference position at t.
    pub xd: Vector3<f64>,
    /// `e[i]`, m: X - Xd.
    pub e: Vector3<f64>,
    /// `S[i]`, m: sliding variable.
    pub s: Vector3<f64>,
    /// `P[i]`, m/s: current switching bound.
    pub p: Vector3<f64>,
    /// The fuzzy term fhat, m/s.
    pub fhat: Vector3<f64>,
    /// Whether any component of u was clamped to u_max.
    pub saturated: bool,
}

/// Everything that evolves in an [`Afsmc`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AfsmcSnapshot {
    /// Integral of e, m s.
    pub int_e: Vector3<f64>,
    /// Fuzzy consequents, column i for axis i, m/s.
    pub theta: Theta,
    /// Switching bounds, m/s.
    pub p: Vector3<f64>,
}

/// The voltage AFSMC.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Afsmc {
    params: AfsmcParams,
    geometry: Geometry,
    fuzzy: FuzzyBank,
    /// `Kb^ / r^`, V per joint rad/s.
    emf_hat: Vector3<f64>,
    state: AfsmcSnapshot,
}

impl Afsmc {
    pub fn new(params: AfsmcParams) -> Result<Self, ParamError> {
        params.validate()?;
        let fuzzy = FuzzyBank::new(params.fuzzy_sets())?;
        Ok(Afsmc {
            geometry: params.geometry(),
            fuzzy,
            emf_hat: params.kb_hat.component_div(&params.gear_hat),
            state: AfsmcSnapshot {
                int_e: Vector3::zeros(),
                theta: Theta::zeros(),
                p: params.p0,
            },
            params,
        })
    }

    pub fn params(&self) -> &AfsmcParams {
        &self.params
    }

    /// Back to the initial state (zero integral and consequents, P = P0).
    pub fn reset(&mut self) {
        self.state = AfsmcSnapshot {
            int_e: Vector3::zeros(),
            theta: Theta::zeros(),
            p: self.params.p0,
        };
    }

    pub fn snapshot(&self) -> AfsmcSnapshot {
        self.state
    }

    pub fn restore(&mut self, s: &AfsmcSnapshot) {
        self.state = *s;
    }

    /// The command for [t, t + h] from the inputs held at t, without
    /// advancing the state.
    pub fn output(&self, t: f64, inputs: &AfsmcInputs) -> Result<AfsmcOutputs, ControlError> {
        check_time(t)?;
        let mut scratch = Scratch::default();
        self.evaluate(t, inputs, &mut scratch)
    }

    /// Computes the command for [t, t + h], then advances the integral of
    /// e, theta and P over h (explicit Euler). On error nothing changes.
    pub fn step(
        &mut self,
        t: f64,
        h: f64,
        inputs: &AfsmcInputs,
    ) -> Result<AfsmcOutputs, ControlError> {
        check_step(t, h)?;
        let mut scratch = Scratch::default();
        let out = self.evaluate(t, inputs, &mut scratch)?;
        if out.saturated && self.params.anti_windup {
            return Ok(out);
        }
        let p = &self.params;
        let st = &mut self.state;
        st.int_e += out.e * h;
        // Nominal: fhat estimates d, theta' = +gamma1 S xi. Model-free: fhat
        // estimates F1 - d, so the sign flips.
        let sign = match p.variant {
            Variant::NominalFeedForward => 1.0,
            Variant::ModelFree => -1.0,
        };
        let leak = if p.adaptation == AdaptationBounding::SigmaModification {
            p.sigma
        } else {
            0.0
        };
        // theta + h (sign gamma1 S xi - leak theta), regrouped as
        // `theta (1 - h leak) + (h sign gamma1 S) xi`: one multiply-add per
        // consequent (the test `adaptation_update_matches_the_law_as_written`).
        let decay = 1.0 - h * leak;
        let active = core::array::from_fn(|i| {
            !(p.adaptation == AdaptationBounding::DeadZone && out.s[i].abs() < p.dead_zone)
        });
        let gain = out.s * (h * sign * p.gamma1);
        adapt(
            &mut st.theta,
            &scratch.factors,
            decay,
            &gain,
            active,
            p.theta_max,
        );
        for i in (0..3).filter(|&i| active[i]) {
            let s = out.s[i];
            // The switching term's tanh(gamma S), computed once in evaluate.
            let drive = match p.p_law {
                BoundLaw::Abs => s.abs(),
                BoundLaw::STanh => s * scratch.tanh_gs[i],
            };
            let dp = p.gamma2 * drive - leak * (st.p[i] - p.p0[i]);
            st.p[i] = (st.p[i] + h * dp).clamp(0.0, p.p_max[i]);
        }
        Ok(out)
    }

    /// `c = J^(q) (r^/Kb^) .* I`: the currents mapped to the workspace as
    /// `F1 = G1 R^ I` maps them, per ohm.
    fn mapped_current(&self, q: &Vector3<f64>, i: &Vector3<f64>) -> Vector3<f64> {
        self.geometry.jacobian(q) * i.component_div(&self.emf_hat)
    }

    /// The command and outputs; what the adaptation law needs besides them
    /// goes to `scratch`.
    #[inline(always)]
    fn evaluate(
        &self,
        t: f64,
        inputs: &AfsmcInputs,
        scratch: &mut Scratch,
    ) -> Result<AfsmcOutputs, ControlError> {
        check_finite("X", &inputs.x)?;
        check_finite("q", &inputs.q)?;
        check_finite("I", &inputs.i)?;
        let p = &self.params;
        let external = RefSample {
            x: inputs.xd_in,
            v: inputs.xd_dot_in,
            a: Vector3::zeros(),
        };
        if p.reference.kind == super::ReferenceKind::External {
            check_finite("Xd_in", &inputs.xd_in)?;
            check_finite("Xd_dot_in", &inputs.xd_dot_in)?;
        }
        let r = p.reference.sample(t, &external);
        let st = &self.state;
        let e = inputs.x - r.x;
        let s = e + p.alpha.component_mul(&st.int_e);
        let signal = |which: Signal| match which {
            Signal::Error => e,
            Signal::Surface => s,
            Signal::Velocity => r.v,
            Signal::Current => self.mapped_current(&inputs.q, &inputs.i),
        };
        let [z0, z1] = p.fuzzy_inputs.signals().map(signal);
        let fhat = self
            .fuzzy
            .evaluate(&st.theta, &z0, &z1, &mut scratch.factors);
        let [t0, t1, t2] = tanh_lanes([p.gamma * s[0], p.gamma * s[1], p.gamma * s[2]]);
        let tanh_gs = Vector3::new(t0, t1, t2);
        scratch.tanh_gs = tanh_gs;
        let switching = (st.p + p.mu).component_mul(&tanh_gs);
        let mut v = r.v - p.alpha.component_mul(&e) - switching;
        let feed_forward = match p.variant {
            Variant::NominalFeedForward => {
                v -= fhat;
                p.r_hat.component_mul(&inputs.i)
            }
            Variant::ModelFree => {
                v += fhat;
                Vector3::zeros()
            }
        };
        // Joint-velocity demand J^-1 v, then volts through Kb^/r^.
        let w = self
            .geometry
            .solve_jacobian(&inputs.q, &v)
            .map_err(ControlError::Singular)?;
        let u_raw = feed_forward + self.emf_hat.component_mul(&w);
        if !u_raw.iter().all(|x| x.is_finite()) {
            return Err(ControlError::NonFiniteCommand);
        }
        let saturated = u_raw.iter().any(|x| x.abs() > p.u_max);
        let u = u_raw.map(|x| x.clamp(-p.u_max, p.u_max));
        Ok(AfsmcOutputs {
            u,
            xd: r.x,
            e,
            s,
            p: st.p,
            fhat,
            saturated,
        })
    }
}

/// What one evaluation hands to the adaptation law besides the outputs:
/// per axis the fuzzy basis in factored form (over e_i and S_i), and
/// tanh(gamma S_i).
#[derive(Default)]
struct Scratch {
    factors: Factors,
    tanh_gs: Vector3<f64>,
}

impl super::Law for Afsmc {
    type Params = AfsmcParams;
    type Inputs = AfsmcInputs;
    type Outputs = AfsmcOutputs;
    const STATE_LEN: usize = 3 + super::bank::FUZZY_RULES * 3 + 3;

    #[inline]
    fn new(params: AfsmcParams) -> Result<Self, ParamError> {
        Afsmc::new(params)
    }

    #[inline]
    fn output(&self, t: f64, inputs: &AfsmcInputs) -> Result<AfsmcOutputs, ControlError> {
        Afsmc::output(self, t, inputs)
    }

    #[inline]
    fn step(&mut self, t: f64, h: f64, inputs: &AfsmcInputs) -> Result<AfsmcOutputs, ControlError> {
        Afsmc::step(self, t, h, inputs)
    }

    fn save(&self, out: &mut [f64]) {
        let s = self.snapshot();
        super::pack(
            out,
            &[s.int_e.as_slice(), s.theta.as_slice(), s.p.as_slice()],
        );
    }

    fn load(&mut self, s: &[f64]) {
        let mut snap = self.snapshot();
        super::unpack(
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
    use crate::physics::{Elbow, Geometry};

    fn inputs_at(q: Vector3<f64>) -> AfsmcInputs {
        let g = AfsmcParams::default().geometry();
        AfsmcInputs {
            x: g.forward(&q),
            q,
            i: Vector3::new(0.5, -1.0, 2.0),
            ..Default::default()
        }
    }

    fn q0() -> Vector3<f64> {
        let g = Geometry {
            d1: 0.5,
            a2: 0.5,
            a3: 0.5,
        };
        g.inverse(&Vector3::new(0.7, 0.0, 0.3), Elbow::Up).unwrap()
    }

    /// The voltage the law spends on the current: R^ I in the feed-forward
    /// extension, none in the paper's law.
    fn feed_forward(p: &AfsmcParams, i: &Vector3<f64>) -> Vector3<f64> {
        match p.variant {
            Variant::NominalFeedForward => p.r_hat.component_mul(i),
            Variant::ModelFree => Vector3::zeros(),
        }
    }

    #[test]
    fn the_default_is_the_papers_law() {
        let p = AfsmcParams::default();
        assert_eq!(p.variant, Variant::ModelFree);
        assert_eq!(p.fuzzy_inputs, FuzzyInputs::ErrorSurface);
    }

    #[test]
    fn on_the_reference_at_rest_the_command_is_feed_forward_plus_velocity() {
        // At X = Xd(0), with zero state: e = 0, S = 0, fhat = 0, so
        // u = Kb^/r^ J^-1 Xd_dot exactly, plus R^ I in the extension.
        for variant in [Variant::ModelFree, Variant::NominalFeedForward] {
            let c = Afsmc::new(AfsmcParams {
                variant,
                ..Default::default()
            })
            .unwrap();
            let inp = inputs_at(q0());
            let out = c.output(0.0, &inp).unwrap();
            assert!(out.e.amax() < 1e-12 && out.s.amax() < 1e-12);
            let p = c.params();
            let w = p
                .geometry()
                .solve_jacobian(&inp.q, &p.reference.path.sample(0.0).v)
                .unwrap();
            let expected = feed_forward(p, &inp.i) + w * (0.35 / 0.05);
            assert!(
                (out.u - expected).amax() < 1e-9,
                "{variant:?}: {} vs {}",
                out.u,
                expected
            );
        }
    }

    #[test]
    fn error_drives_the_command_to_reduce_it() {
        // X above the reference in z: the demanded workspace velocity has a
        // negative z component, i.e. J (u - feed-forward) r^/Kb^ points down.
        for variant in [Variant::ModelFree, Variant::NominalFeedForward] {
            let c = Afsmc::new(AfsmcParams {
                variant,
                ..Default::default()
            })
            .unwrap();
            let mut inp = inputs_at(q0());
            inp.x[2] += 0.01;
            let out = c.output(0.0, &inp).unwrap();
            let p = c.params();
            let w = (out.u - feed_forward(p, &inp.i)) * (0.05 / 0.35);
            let xdot = p.geometry().jacobian(&inp.q) * w;
            let xd_dot = p.reference.path.sample(0.0).v;
            assert!(xdot[2] - xd_dot[2] < -0.1, "{variant:?}: {xdot}");
        }
    }

    /// Each choice of inputs schedules the fuzzy term on its two signals:
    /// the basis the controller uses equals the sets' weights evaluated
    /// directly at the signals, computed here from their definitions.
    #[test]
    fn fuzzy_inputs_select_the_signals() {
        let mut inp = inputs_at(q0());
        inp.x += Vector3::new(0.003, -0.002, 0.001);
        let theta = Theta::from_fn(|r, i| ((r * 7 + i * 3) % 11) as f64 * 0.1 - 0.5);
        for inputs in FuzzyInputs::ALL {
            assert_eq!(FuzzyInputs::from_code(inputs.code()), Some(inputs));
            let p = AfsmcParams {
                fuzzy_inputs: inputs,
                ..Default::default()
            };
            let mut c = Afsmc::new(p).unwrap();
            let snap = AfsmcSnapshot {
                int_e: Vector3::new(1e-4, -2e-4, 3e-4),
                theta,
                p: Vector3::zeros(),
            };
            c.restore(&snap);
            let out = c.output(0.3, &inp).unwrap();
            let xd_dot = p.reference.path.sample(0.3).v;
            let current = p.geometry().jacobian(&inp.q)
                * inp.i.component_mul(&p.gear_hat.component_div(&p.kb_hat));
            let pick = |name: &str, i: usize| match name {
                "e" => out.e[i],
                "S" => out.s[i],
                "Xd_dot" => xd_dot[i],
                "c" => current[i],
                _ => unreachable!(),
            };
            let label = inputs.label().trim_matches(|c| c == '(' || c == ')');
            let names: Vec<&str> = label.split(", ").collect();
            let sets = p.fuzzy_sets();
            for i in 0..3 {
                let w = sets.direct_weights([pick(names[0], i), pick(names[1], i)]);
                let fhat: f64 = (0..FUZZY_RULES).map(|r| theta[(r, i)] * w[r]).sum();
                assert!(
                    (out.fhat[i] - fhat).abs() <= 1e-13,
                    "{inputs:?} axis {i}: {} vs {fhat}",
                    out.fhat[i]
                );
            }
        }
        assert_eq!(FuzzyInputs::from_code(0), None);
        assert_eq!(FuzzyInputs::from_code(6), None);
    }

    #[test]
    fn step_matches_output_then_advances_and_snapshot_restores() {
        let mut c = Afsmc::new(AfsmcParams::default()).unwrap();
        let mut inp = inputs_at(q0());
        inp.x += Vector3::new(0.002, -0.001, 0.003);
        let before = c.output(0.0, &inp).unwrap();
        let stepped = c.step(0.0, 1e-3, &inp).unwrap();
        assert_eq!(before, stepped);
        assert!((c.snapshot().int_e - before.e * 1e-3).amax() < 1e-18);
        let snap = c.snapshot();
        let mut a = c;
        let outs_a: Vec<_> = (1..50)
            .map(|k| a.step(k as f64 * 1e-3, 1e-3, &inp).unwrap())
            .collect();
        c.reset();
        assert_eq!(c.snapshot().int_e, Vector3::zeros());
        c.restore(&snap);
        let outs_c: Vec<_> = (1..50)
            .map(|k| c.step(k as f64 * 1e-3, 1e-3, &inp).unwrap())
            .collect();
        assert_eq!(outs_a, outs_c);
        assert_eq!(a.snapshot(), c.snapshot());
    }

    #[test]
    fn adaptation_stays_in_its_box_and_saturation_freezes_it() {
        let mut p = AfsmcParams {
            gamma1: 1e6,
            gamma2: 1e6,
            ..Default::default()
        };
        p.u_max = 1e6;
        let mut c = Afsmc::new(p).unwrap();
        let mut inp = inputs_at(q0());
        inp.x[0] += 0.05;
        for k in 0..100 {
            c.step(k as f64 * 1e-3, 1e-3, &inp).unwrap();
        }
        let s = c.snapshot();
        assert!(s.theta.amax() <= p.theta_max);
        assert!((s.p - p.p_max).amax() < 1e-15);
        // With a small u_max the same error saturates and nothing moves.
        let mut c = Afsmc::new(AfsmcParams::default()).unwrap();
        inp.x[0] += 1.0;
        let out = c.step(0.0, 1e-3, &inp).unwrap();
        assert!(out.saturated && out.u.amax() <= 40.0);
        assert_eq!(c.snapshot().int_e, Vector3::zeros());
    }

    #[test]
    fn bad_inputs_and_parameters_are_named() {
        let mut c = Afsmc::new(AfsmcParams::default()).unwrap();
        let mut inp = inputs_at(q0());
        inp.i[1] = f64::NAN;
        let e = c.step(0.0, 1e-3, &inp).unwrap_err();
        assert_eq!(e.to_string(), "input I[2] is not finite");
        let mut inp = inputs_at(Vector3::new(0.0, 0.3, 0.0));
        inp.x = Vector3::new(1.0, 0.0, 0.5);
        assert!(matches!(
            c.step(0.0, 1e-3, &inp),
            Err(ControlError::Singular(_))
        ));
        assert!(c.step(0.0, 0.0, &inputs_at(q0())).is_err());
        type Mutation = fn(&mut AfsmcParams);
        let cases: [(&str, Mutation); 7] = [
            ("alpha[2]", |p| p.alpha[1] = -1.0),
            ("fuzzy_span_v", |p| p.fuzzy_span_v = 0.0),
            ("fuzzy_span_c", |p| p.fuzzy_span_c = f64::NAN),
            ("gamma1", |p| p.gamma1 = f64::NAN),
            ("R_hat[3]", |p| p.r_hat[2] = -0.1),
            ("P0[1]", |p| p.p0[0] = 1.0),
            ("path_period", |p| p.reference.path.period = 0.0),
        ];
        for (name, f) in cases {
            let mut p = AfsmcParams::default();
            f(&mut p);
            assert_eq!(Afsmc::new(p).unwrap_err().name.to_string(), name);
        }
    }

    /// On the nominal task-space model itself, `Xdot = G1 u - F1 + d` with a
    /// constant d, the re-derived signs make the fuzzy term converge to d
    /// (nominal variant) or to F1 - d (model-free), and e to zero. A wrong
    /// sign in the law or the adaptation makes this diverge.
    fn converge_on_nominal_model(
        variant: Variant,
        adaptation: AdaptationBounding,
    ) -> (AfsmcOutputs, Vector3<f64>) {
        let p = AfsmcParams {
            variant,
            adaptation,
            gamma1: 300.0,
            ..Default::default()
        };
        let mut c = Afsmc::new(p).unwrap();
        let g = p.geometry();
        let d = Vector3::new(0.03, -0.02, 0.05);
        let current = Vector3::new(0.5, -1.0, 2.0);
        let mut x = p.reference.path.sample(0.0).x + Vector3::new(0.002, 0.0, -0.001);
        let h = 1e-3;
        let mut last = AfsmcOutputs::default();
        for k in 0..20000 {
            let q = g.inverse(&x, Elbow::Up).unwrap();
            let inp = AfsmcInputs {
                x,
                q,
                i: current,
                ..Default::default()
            };
            last = c.step(k as f64 * h, h, &inp).unwrap();
            let g1 = g.jacobian(&q) * (p.gear_hat[0] / p.kb_hat[0]);
            let f1 = g1 * p.r_hat.component_mul(&current);
            x += (g1 * last.u - f1 + d) * h;
        }
        let q = g.inverse(&x, Elbow::Up).unwrap();
        let f1 = g.jacobian(&q) * (p.gear_hat[0] / p.kb_hat[0]) * p.r_hat.component_mul(&current);
        (last, f1 - d)
    }

    #[test]
    fn signs_make_the_fuzzy_term_learn_the_lumped_uncertainty() {
        use AdaptationBounding::{Projection, SigmaModification};
        let d = Vector3::new(0.03, -0.02, 0.05);
        // Projection only: S -> 0, so fhat alone carries d.
        let (out, _) = converge_on_nominal_model(Variant::NominalFeedForward, Projection);
        assert!((out.fhat - d).amax() < 1e-3, "fhat {} vs d {d}", out.fhat);
        assert!(out.e.amax() < 1e-4, "{}", out.e);
        // Model-free: fhat follows F1 - d, which moves with J(q) along the
        // path, so S keeps a small residual and Sdot ~ 0 gives
        // fhat - (P + mu) tanh(gamma S) = F1 - d.
        let (out, f1_minus_d) = converge_on_nominal_model(Variant::ModelFree, Projection);
        let p = AfsmcParams::default();
        let switching = (out.p + p.mu).component_mul(&out.s.map(|v| (p.gamma * v).tanh()));
        assert!(
            (out.fhat - switching - f1_minus_d).amax() < 2e-3,
            "fhat {} - switching {switching} vs F1 - d {f1_minus_d}",
            out.fhat
        );
        assert!(out.e.amax() < 1e-3, "{}", out.e);
        // Sigma-modification leaves a residual S, and the switching term
        // carries the rest: fhat + (P + mu) tanh(gamma S) = d.
        let (out, _) = converge_on_nominal_model(Variant::NominalFeedForward, SigmaModification);
        let switching = (out.p + p.mu).component_mul(&out.s.map(|v| (p.gamma * v).tanh()));
        assert!((out.fhat + switching - d).amax() < 1e-4, "{out:?}");
        assert!(out.fhat.component_mul(&d).min() > 0.0, "{}", out.fhat);
    }

    #[test]
    fn external_reference_matches_the_built_in_path() {
        let mut ext = AfsmcParams::default();
        ext.reference.kind = super::super::ReferenceKind::External;
        let mut a = Afsmc::new(AfsmcParams::default()).unwrap();
        let mut b = Afsmc::new(ext).unwrap();
        let mut inp = inputs_at(q0());
        inp.x += Vector3::new(0.001, 0.002, -0.001);
        for k in 0..100 {
            let t = k as f64 * 1e-3;
            let r = ext.reference.path.sample(t);
            let ib = AfsmcInputs {
                xd_in: r.x,
                xd_dot_in: r.v,
                ..inp
            };
            assert_eq!(
                a.step(t, 1e-3, &inp).unwrap(),
                b.step(t, 1e-3, &ib).unwrap()
            );
        }
        // With the external source, its inputs are checked.
        let bad = AfsmcInputs {
            xd_dot_in: Vector3::new(0.0, f64::NAN, 0.0),
            ..inp
        };
        assert_eq!(
            b.output(0.0, &bad).unwrap_err().to_string(),
            "input Xd_dot_in[2] is not finite"
        );
    }

    /// The update regroups the law's arithmetic and works on the fuzzy
    /// basis in factored form; here it is checked against the law as
    /// written, with the Gaussians evaluated directly, on random states.
    #[test]
    fn adaptation_update_matches_the_law_as_written() {
        let mut seed = 0.6180339887f64;
        let mut next = || {
            seed = (seed * 877.0 + 0.2113).fract();
            seed - 0.5
        };
        let mut checked = 0;
        for (n, adaptation) in [
            AdaptationBounding::SigmaModification,
            AdaptationBounding::Projection,
            AdaptationBounding::SigmaModification,
        ]
        .into_iter()
        .cycle()
        .take(300)
        .enumerate()
        {
            let p = AfsmcParams {
                adaptation,
                variant: if n % 4 == 1 {
                    Variant::ModelFree
                } else {
                    Variant::NominalFeedForward
                },
                p_law: if n % 3 == 2 {
                    BoundLaw::Abs
                } else {
                    BoundLaw::STanh
                },
                ..Default::default()
            };
            let mut c = Afsmc::new(p).unwrap();
            let snap = AfsmcSnapshot {
                int_e: Vector3::from_fn(|_, _| next() * 2e-4),
                theta: Theta::from_fn(|_, _| next() * 2.0),
                p: Vector3::from_fn(|_, _| (next() + 0.5) * 0.2),
            };
            c.restore(&snap);
            let mut inp = inputs_at(q0());
            // Inside the fuzzy grid (span 0.01 m on e) and beyond it.
            let spread = [0.004, 0.012, 0.03][n % 3];
            inp.x += Vector3::from_fn(|_, _| next() * spread);
            let (t, h) = (0.37 + n as f64 * 1e-3, 1e-3);
            let out = c.step(t, h, &inp).unwrap();
            if out.saturated {
                continue;
            }
            checked += 1;
            let sets = p.fuzzy_sets();
            let leak = if adaptation == AdaptationBounding::SigmaModification {
                p.sigma
            } else {
                0.0
            };
            let sign = if p.variant == Variant::ModelFree {
                -1.0
            } else {
                1.0
            };
            let st = c.snapshot();
            for i in 0..3 {
                let z = [out.e[i], out.s[i]];
                let w = sets.direct_weights(z);
                let fhat: f64 = (0..25).map(|r| snap.theta[(r, i)] * w[r]).sum();
                assert!((out.fhat[i] - fhat).abs() <= 1e-13, "fhat {i}");
                for (r, wr) in w.iter().enumerate() {
                    let th = snap.theta[(r, i)];
                    let d = sign * p.gamma1 * out.s[i] * wr - leak * th;
                    let want = (th + h * d).clamp(-p.theta_max, p.theta_max);
                    assert!((st.theta[(r, i)] - want).abs() <= 1e-13, "theta {r} {i}");
                }
                let drive = match p.p_law {
                    BoundLaw::Abs => out.s[i].abs(),
                    BoundLaw::STanh => out.s[i] * (p.gamma * out.s[i]).tanh(),
                };
                let dp = p.gamma2 * drive - leak * (snap.p[i] - p.p0[i]);
                let want = (snap.p[i] + h * dp).clamp(0.0, p.p_max[i]);
                assert!((st.p[i] - want).abs() <= 1e-15, "P {i}");
            }
        }
        assert!(checked > 150, "{checked}");
    }

    #[test]
    fn mode_codes_round_trip() {
        for v in [Variant::NominalFeedForward, Variant::ModelFree] {
            assert_eq!(Variant::from_code(v.code()), Some(v));
        }
        for b in [
            AdaptationBounding::Projection,
            AdaptationBounding::DeadZone,
            AdaptationBounding::SigmaModification,
        ] {
            assert_eq!(AdaptationBounding::from_code(b.code()), Some(b));
        }
        for l in [BoundLaw::Abs, BoundLaw::STanh] {
            assert_eq!(BoundLaw::from_code(l.code()), Some(l));
        }
        assert_eq!(Variant::from_code(3), None);
    }
}
