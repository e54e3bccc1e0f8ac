//! One conformance suite over (FMI version, interface): the host trait the
//! suites (`tests/conformance_values.rs`, `tests/conformance_state_machine.rs`,
//! `tests/conformance_alloc.rs`) are written against, and its
//! implementations, each over the packaged archives and the `fmi` crate's
//! raw bindings (no mocks):
//!
//! | host | archive | instance |
//! | --- | --- | --- |
//! | [`Fmi2Cs`] | `build/<Id>.fmu` | `fmi2Instantiate(fmi2CoSimulation)` |
//! | [`Fmi2Me`] | `build/<Id>.fmu` | `fmi2Instantiate(fmi2ModelExchange)` |
//! | [`Fmi3Cs`] | `build/fmi3/<Id>.fmu` | `fmi3InstantiateCoSimulation` |
//! | [`Fmi3Me`] | `build/fmi3/<Id>.fmu` | `fmi3InstantiateModelExchange` |
//!
//! A rule is written once, as a function generic over [`Host`] (or
//! [`MeHost`] for what only Model Exchange has), and enrolled for every
//! host by [`host_suite!`]: `<host>::<check>::<FMU>`, e.g.
//! `fmi2_me::non_finite_inputs_are_discarded::ArmPlant`.
//!
//! A Model Exchange host steps with its own solver ([`MeHost::solver_step`]:
//! one classical Runge-Kutta step per communication step, the inputs held,
//! the calls a solver makes), so every check phrased as "run, compare with
//! a twin" means the same on both interfaces.
//!
//! The loading and raw calls are `tests/fmu_common` (FMI 2.0) and
//! `tests/fmu3_common` (FMI 3.0), which the test executables include.
#![allow(dead_code, unused_imports)]

use std::ffi::c_void;

pub mod fmi2;
pub mod fmi3;

pub use fmi2::{Fmi2Cs, Fmi2Me, Fmi2Raw};
pub use fmi3::{Fmi3Cs, Fmi3Me, Fmi3Raw};

/// The communication step of most checks.
pub const H: f64 = 1e-3;

// ----------------------------------------------------------------- status

/// A status of either version (the raw C enum mapped by name).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum St {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
    Other(u32),
}

impl From<crate::fmu_common::St> for St {
    fn from(s: crate::fmu_common::St) -> St {
        use crate::fmu_common::St as S;
        match s {
            S::Ok => St::Ok,
            S::Warning => St::Warning,
            S::Discard => St::Discard,
            S::Error => St::Error,
            S::Fatal => St::Fatal,
            S::Pending => St::Pending,
            S::Other(x) => St::Other(x),
        }
    }
}

impl From<crate::fmu3_common::St> for St {
    fn from(s: crate::fmu3_common::St) -> St {
        use crate::fmu3_common::St as S;
        match s {
            S::Ok => St::Ok,
            S::Warning => St::Warning,
            S::Discard => St::Discard,
            S::Error => St::Error,
            S::Fatal => St::Fatal,
            S::Other(x) => St::Other(x),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    CoSimulation,
    ModelExchange,
}

// ---------------------------------------------------------------- logging

/// One message an instance passed to its logger.
#[derive(Clone, Debug)]
pub struct Rec {
    pub status: St,
    /// FMI 3.0 passes the category; `fmi-sys`'s FMI 2.0 logger drops it.
    pub category: Option<String>,
    pub message: String,
}

// ------------------------------------------------------ model description

/// The base type of a variable, in either version's spelling.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ty {
    /// `Real` / `Float64`
    Float,
    /// `Integer` / `Int32`
    Int,
    Other,
}

/// One variable of the packaged `modelDescription.xml`, in one form for
/// both versions: causality, variability and initial as the XML spells
/// them (with FMI 2.0's defaults filled in), an FMI 2.0 scalar as an array
/// of one.
#[derive(Clone, Debug)]
pub struct Var {
    pub ty: Ty,
    pub name: String,
    pub vr: u32,
    pub causality: String,
    pub variability: String,
    pub initial: Option<String>,
    pub description: String,
    /// Start values, one per element (empty when none is declared).
    pub start: Vec<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// Number of elements (1 for a scalar).
    pub len: usize,
    /// A continuous-time state (another variable is its derivative).
    pub is_state: bool,
}

impl Var {
    pub fn is_float(&self) -> bool {
        self.ty == Ty::Float
    }
    pub fn is_int(&self) -> bool {
        self.ty == Ty::Int
    }
    /// The start values, zeros where none is declared.
    pub fn starts(&self) -> Vec<f64> {
        (0..self.len)
            .map(|k| self.start.get(k).copied().unwrap_or(0.0))
            .collect()
    }
    /// The name of element `k` as FMI 2.0 names a scalar of an array.
    pub fn element(&self, k: usize) -> String {
        if self.len == 1 {
            self.name.clone()
        } else {
            format!("{}[{}]", self.name, k + 1)
        }
    }
}

/// One packaged FMU of one version, loaded, with its variables.
pub struct Fmu {
    pub name: String,
    pub version: Version,
    pub vars: Vec<Var>,
    /// The XML declares `<ModelExchange>`.
    pub declares_me: bool,
    /// The continuous states' and their derivatives' Float value
    /// references (one per variable: an FMI 3.0 array is one), in the
    /// order of the state vector (FMI 2.0's `<Derivatives>`, FMI 3.0's
    /// `<ContinuousStateDerivative>`s), and the states' element names (one
    /// per element of the state vector, nx of them).
    pub state_vrs: Vec<u32>,
    pub state_names: Vec<String>,
    pub derivative_vrs: Vec<u32>,
    /// The number of event indicators (nz).
    pub event_indicators: usize,
    pub v2: Option<crate::fmu_common::Fmu>,
    pub v3: Option<crate::fmu3_common::Fmu3>,
}

impl Fmu {
    pub fn load(version: Version, name: &str) -> Fmu {
        match version {
            Version::Fmi2 => fmi2::load(name),
            Version::Fmi3 => fmi3::load(name),
        }
    }
    pub fn var(&self, name: &str) -> &Var {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{} has no variable `{name}`", self.name))
    }
    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).vr
    }
    /// Variables of one causality and base type.
    pub fn select(&self, causality: &str, ty: Ty) -> Vec<&Var> {
        self.vars
            .iter()
            .filter(|v| v.causality == causality && v.ty == ty)
            .collect()
    }
    /// The variable of a Float value reference (FMI 2.0 value references
    /// are per type).
    pub fn float_of(&self, vr: u32) -> &Var {
        self.vars
            .iter()
            .find(|v| v.vr == vr && v.is_float())
            .unwrap_or_else(|| panic!("{} has no Float value reference {vr}", self.name))
    }
    /// Total number of values of Float `vrs` (an FMI 3.0 vr names a whole array).
    pub fn n_values(&self, vrs: &[u32]) -> usize {
        vrs.iter().map(|&vr| self.float_of(vr).len).sum()
    }
    /// Element `k` of the state vector: its variable's value reference,
    /// the element's offset in it and the variable's length.
    pub fn state_element(&self, k: usize) -> (u32, usize, usize) {
        let mut at = 0;
        for &vr in &self.state_vrs {
            let n = self.float_of(vr).len;
            if k < at + n {
                return (vr, k - at, n);
            }
            at += n;
        }
        panic!("{}: no state element {k}", self.name)
    }
    /// A value reference no variable of any type uses.
    pub fn unknown_vr(&self) -> u32 {
        self.vars.iter().map(|v| v.vr).max().unwrap_or(0) + 1000
    }
}

/// Arguments of one instantiation.
#[derive(Clone, Debug)]
pub struct Opts {
    pub name: String,
    pub logging_on: bool,
}

impl Opts {
    pub fn new(prefix: &str) -> Opts {
        Opts {
            name: crate::fmu_common::unique_name(prefix),
            logging_on: true,
        }
    }
}

/// An FMU state handed out by get/deserialize (either version's pointer).
#[derive(Clone, Copy, Debug)]
pub struct StatePtr(pub *mut c_void);

impl StatePtr {
    pub fn is_null(&self) -> bool {
        self.0.is_null()
    }
}

// ------------------------------------------------------------------ hosts

/// What the suites need of one (version, interface): instantiation, the
/// life cycle, values by reference, the FMU state, the log. Every method
/// is one raw call of the standard (or the shortest sequence that is one
/// step of the life cycle) and returns its raw status.
pub trait Host: Sized + Send + 'static {
    const VERSION: Version;
    const KIND: Kind;
    /// `FMI 2.0 Co-Simulation`, ...
    const LABEL: &'static str;
    /// The state-machine names of the standard for the states every
    /// instance passes through.
    const INSTANTIATED: &'static str;
    const INIT_MODE: &'static str;
    const TERMINATED: &'static str;
    /// The state an fmi2Error / fmi3Error puts the instance in ("error" in
    /// FMI 2.0, Terminated in FMI 3.0).
    const AFTER_ERROR: &'static str;
    /// The prefix of the C names (`fmi2`, `fmi3`).
    const PREFIX: &'static str;

    fn load(name: &str) -> Fmu {
        Fmu::load(Self::VERSION, name)
    }
    /// The instance, or `None` where the FMU returned NULL.
    fn instantiate_with(fmu: &Fmu, o: &Opts) -> Option<Self>;
    fn instantiate(fmu: &Fmu, prefix: &str) -> Self {
        Self::instantiate_with(fmu, &Opts::new(prefix))
            .unwrap_or_else(|| panic!("{} {}: instantiation returned NULL", fmu.name, Self::LABEL))
    }

    fn name(&self) -> &str;
    fn logs(&self) -> Vec<Rec>;
    fn log_text(&self) -> String {
        self.logs()
            .iter()
            .map(|r| format!("[{:?} {:?}] {}", r.status, r.category, r.message))
            .collect::<Vec<_>>()
            .join("\n")
    }
    fn logs_since(&self, from: usize) -> Vec<Rec> {
        self.logs().into_iter().skip(from).collect()
    }
    /// A message since `from` names `what`.
    fn names(&self, from: usize, what: &str) -> bool {
        self.logs_since(from)
            .iter()
            .any(|r| r.message.contains(what))
    }
    /// An error message since `from` names `what`.
    fn error_names(&self, from: usize, what: &str) -> bool {
        self.logs_since(from)
            .iter()
            .any(|r| r.status == St::Error && r.message.contains(what))
    }

    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> St;
    /// FMI 2.0: fmi2SetupExperiment then (if OK) fmi2EnterInitializationMode;
    /// FMI 3.0: fmi3EnterInitializationMode.
    fn enter_init(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> St;
    fn exit_init(&mut self) -> St;
    /// What follows Initialization Mode before the first step: nothing in
    /// Co-Simulation; Model Exchange's event iteration and
    /// enterContinuousTimeMode.
    fn begin_steps(&mut self) -> St;
    /// One communication step from `t` to `t + h` with the inputs held:
    /// doStep, or the Model Exchange host's solver step.
    fn step(&mut self, t: f64, h: f64) -> St;
    fn terminate(&mut self) -> St;
    fn reset(&mut self) -> St;

    fn get_f64(&mut self, vrs: &[u32], n: usize) -> (St, Vec<f64>);
    /// The raw get into the caller's buffer (allocates nothing in the host).
    fn get_f64_into(&mut self, vrs: &[u32], out: &mut [f64]) -> St;
    fn set_f64(&mut self, vrs: &[u32], v: &[f64]) -> St;
    fn get_i32(&mut self, vrs: &[u32], n: usize) -> (St, Vec<i32>);
    fn set_i32(&mut self, vrs: &[u32], v: &[i32]) -> St;

    fn get_fmu_state(&mut self) -> (St, StatePtr);
    /// fmi2GetFMUstate / fmi3GetFMUState with `*p` not NULL: the state
    /// updated in place.
    fn get_fmu_state_into(&mut self, p: &mut StatePtr) -> St;
    fn set_fmu_state(&mut self, p: StatePtr) -> St;
    fn free_fmu_state(&mut self, p: &mut StatePtr) -> St;
    fn serialize(&mut self, p: StatePtr) -> (St, Vec<u8>);
    fn deserialize(&mut self, bytes: &[u8]) -> (St, StatePtr);

    /// Model Exchange: enterEventMode (from Continuous-Time Mode), where
    /// every type can be set again (3_2's condition 4); `None` on
    /// Co-Simulation.
    fn event_mode(&mut self) -> Option<St>;

    /// The FMU's time where the interface can tell it (FMI 2.0
    /// Co-Simulation: fmi2LastSuccessfulTime; FMI 3.0: the variable
    /// `time`); `None` for FMI 2.0 Model Exchange, which has no getter.
    fn time(&mut self) -> Option<(St, f64)>;

    /// Enter and exit initialization at `t0`, then [`Host::begin_steps`].
    fn init(&mut self, t0: f64) {
        assert_eq!(
            self.enter_init(None, t0, None),
            St::Ok,
            "{}",
            self.log_text()
        );
        assert_eq!(self.exit_init(), St::Ok, "{}", self.log_text());
        assert_eq!(self.begin_steps(), St::Ok, "{}", self.log_text());
    }

    /// Drop the instance (fmi2FreeInstance / fmi3FreeInstance).
    fn free(self) {
        drop(self)
    }
}

/// What a Model Exchange host adds: the calls of 3_2 (FMI 2.0) or 3_2 of
/// FMI 3.0, each one raw call returning its status.
pub trait MeHost: Host {
    /// The model's number of continuous states and event indicators.
    fn nx(&self) -> usize;
    fn nz(&self) -> usize;
    fn set_time(&mut self, t: f64) -> St;
    fn set_continuous_states(&mut self, x: &[f64]) -> St;
    fn get_continuous_states(&mut self, x: &mut [f64]) -> St;
    fn get_derivatives(&mut self, dx: &mut [f64]) -> St;
    fn get_event_indicators(&mut self, z: &mut [f64]) -> St;
    fn get_nominals(&mut self, x: &mut [f64]) -> St;
    fn get_directional_derivative(
        &mut self,
        unknown: &[u32],
        known: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> St;
    fn enter_event_mode(&mut self) -> St;
    fn enter_continuous_time_mode(&mut self) -> St;
    /// fmi2NewDiscreteStates / fmi3UpdateDiscreteStates: status,
    /// newDiscreteStatesNeeded and the next time event.
    fn new_discrete_states(&mut self) -> (St, bool, Option<f64>);
    /// fmi2CompletedIntegratorStep: status and enterEventMode.
    fn completed_integrator_step(&mut self) -> (St, bool);
    /// The next time event the last event iteration reported.
    fn next_event_time(&self) -> Option<f64>;
    fn set_next_event_time(&mut self, t: Option<f64>);

    /// The event iteration of Event Mode (until no new discrete states
    /// are needed), then enterContinuousTimeMode.
    fn event_iteration(&mut self) -> St {
        for _ in 0..100 {
            let (st, again, next) = self.new_discrete_states();
            if st != St::Ok {
                return st;
            }
            self.set_next_event_time(next);
            if !again {
                return self.enter_continuous_time_mode();
            }
        }
        panic!("the event iteration did not converge in 100 rounds");
    }

    /// The derivative at (t, x): setTime, setContinuousStates,
    /// getDerivatives, as a solver's right-hand-side evaluation.
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> St {
        for st in [self.set_time(t), self.set_continuous_states(x)] {
            if st != St::Ok {
                return st;
            }
        }
        self.get_derivatives(dx)
    }

    /// One classical Runge-Kutta step from `t` to `t + h` in
    /// Continuous-Time Mode with the inputs held, then the event indicators
    /// and fmi2CompletedIntegratorStep, as a solver makes them; at a time
    /// event due at `t + h`, the event iteration. A time event inside the
    /// step is a test bug (the runs are chosen to have none).
    fn solver_step(&mut self, t: f64, h: f64) -> St {
        let n = self.nx();
        if let Some(te) = self.next_event_time() {
            assert!(
                te >= t + h - 1e-12,
                "a time event at {te} inside the step {t} + {h}: the host does not split steps"
            );
        }
        let mut x = vec![0.0; n];
        let st = self.get_continuous_states(&mut x);
        if st != St::Ok {
            return st;
        }
        let (mut k1, mut k2, mut k3, mut k4) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut y = vec![0.0; n];
        let st = self.rhs(t, &x, &mut k1);
        if st != St::Ok {
            return st;
        }
        for i in 0..n {
            y[i] = x[i] + 0.5 * h * k1[i];
        }
        let st = self.rhs(t + 0.5 * h, &y, &mut k2);
        if st != St::Ok {
            return st;
        }
        for i in 0..n {
            y[i] = x[i] + 0.5 * h * k2[i];
        }
        let st = self.rhs(t + 0.5 * h, &y, &mut k3);
        if st != St::Ok {
            return st;
        }
        for i in 0..n {
            y[i] = x[i] + h * k3[i];
        }
        let st = self.rhs(t + h, &y, &mut k4);
        if st != St::Ok {
            return st;
        }
        for i in 0..n {
            y[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        for st in [self.set_time(t + h), self.set_continuous_states(&y)] {
            if st != St::Ok {
                return st;
            }
        }
        let mut z = vec![0.0; self.nz()];
        let st = self.get_event_indicators(&mut z);
        if st != St::Ok {
            return st;
        }
        let (st, enter) = self.completed_integrator_step();
        if st != St::Ok {
            return st;
        }
        let due = self.next_event_time().is_some_and(|te| te <= t + h + 1e-12);
        if enter || due {
            let st = self.enter_event_mode();
            if st != St::Ok {
                return st;
            }
            return self.event_iteration();
        }
        St::Ok
    }
}

// --------------------------------------------------------------- scenario

/// A deterministic input signal for any FMU on any host: the plant's
/// voltages `u` follow phase-shifted sines of 3 V (so the arm moves),
/// every other Float input holds its start values; one value per element
/// in the XML's order (FMI 2.0's `u[1]`, `u[2]`, `u[3]` are FMI 3.0's `u`).
pub struct Scenario {
    pub inputs: Vec<u32>,
    starts: Vec<f64>,
    sine: Vec<Option<usize>>,
    pub outputs: Vec<u32>,
    pub n_outputs: usize,
}

impl Scenario {
    pub fn new(fmu: &Fmu) -> Scenario {
        let ins = fmu.select("input", Ty::Float);
        let mut starts = Vec::new();
        let mut sine = Vec::new();
        for v in &ins {
            for k in 0..v.len {
                starts.push(v.start.get(k).copied().unwrap_or(0.0));
                let e = v.element(k);
                sine.push(
                    (fmu.name == "ArmPlant")
                        .then(|| ["u[1]", "u[2]", "u[3]"].iter().position(|n| *n == e))
                        .flatten(),
                );
            }
        }
        let outs = fmu.select("output", Ty::Float);
        Scenario {
            inputs: ins.iter().map(|v| v.vr).collect(),
            starts,
            sine,
            outputs: outs.iter().map(|v| v.vr).collect(),
            n_outputs: outs.iter().map(|v| v.len).sum(),
        }
    }

    pub fn input_values(&self, t: f64) -> Vec<f64> {
        self.starts
            .iter()
            .zip(&self.sine)
            .map(|(s, k)| match k {
                Some(i) => 3.0 * (std::f64::consts::PI * t + *i as f64).sin(),
                None => *s,
            })
            .collect()
    }

    /// Sets the inputs of time `t`, asserting OK.
    pub fn apply<H: Host>(&self, s: &mut H, t: f64) {
        let v = self.input_values(t);
        assert_eq!(
            s.set_f64(&self.inputs, &v),
            St::Ok,
            "set inputs: {}",
            s.log_text()
        );
    }

    pub fn read<H: Host>(&self, s: &mut H) -> Vec<f64> {
        let (st, v) = s.get_f64(&self.outputs, self.n_outputs);
        assert_eq!(st, St::Ok, "get outputs: {}", s.log_text());
        v
    }

    /// `n` steps of `h` from `t0` on an instance ready to step; the outputs
    /// after each step.
    pub fn run_from<H: Host>(&self, s: &mut H, t0: f64, h: f64, n: usize) -> Vec<Vec<f64>> {
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            let t = t0 + k as f64 * h;
            self.apply(s, t);
            assert_eq!(s.step(t, h), St::Ok, "step at t = {t}: {}", s.log_text());
            out.push(self.read(s));
        }
        out
    }

    /// Initialization at 0 with the inputs of t = 0, then `n` steps of `h`.
    pub fn run<H: Host>(&self, s: &mut H, h: f64, n: usize) -> Vec<Vec<f64>> {
        assert_eq!(s.enter_init(None, 0.0, None), St::Ok, "{}", s.log_text());
        self.apply(s, 0.0);
        assert_eq!(s.exit_init(), St::Ok, "{}", s.log_text());
        assert_eq!(s.begin_steps(), St::Ok, "{}", s.log_text());
        self.run_from(s, 0.0, h, n)
    }
}

/// Bit-exact comparison of two output histories.
pub fn assert_bit_identical(a: &[Vec<f64>], b: &[Vec<f64>], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths differ");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        let xb: Vec<u64> = x.iter().map(|v| v.to_bits()).collect();
        let yb: Vec<u64> = y.iter().map(|v| v.to_bits()).collect();
        assert_eq!(xb, yb, "{what}: step {k} differs: {x:?} vs {y:?}");
    }
}

pub fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

// --------------------------------------------------------------- enrolment

/// The FMUs enrolled on the Model Exchange hosts: those whose archive
/// declares `<ModelExchange>` (checked by
/// `model_exchange_hosts_cover_every_fmu_that_declares_it`).
pub const ME_FMUS: &[&str] = &["ArmPlant"];

/// Inside a host's module (`mod fmi2_cs { use super::*; ... }`),
/// `host_suite!(Fmi2Cs, [ArmPlant, ...]; check_a, check_b)` writes the
/// tests `fmi2_cs::check_a::ArmPlant`, ...: each calls the test file's
/// `check_a::<Fmi2Cs>(&fmu)` on the FMU loaded for that host.
#[macro_export]
macro_rules! host_suite {
    ($host:ident, $fmus:tt; $($check:ident),+ $(,)?) => {
        $( $crate::host_check!($host, $check, $fmus); )+
    };
}

#[macro_export]
macro_rules! host_check {
    ($host:ident, $check:ident, [$($fmu:ident),+]) => {
        #[allow(non_snake_case)]
        pub mod $check {
            $(
                #[test]
                fn $fmu() {
                    use $crate::conformance::Host as _;
                    let fmu = $crate::conformance::$host::load(stringify!($fmu));
                    super::$check::<$crate::conformance::$host>(&fmu);
                }
            )+
        }
    };
}

// ------------------------------------------------------ per-variable rules

/// Where an instance is, for the per-variable rules of setting.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    InitMode,
    /// Co-Simulation's stepComplete / Step Mode.
    Stepping,
    /// Model Exchange only.
    EventMode,
    /// Model Exchange only.
    ContinuousTime,
    Terminated,
    /// FMI 2.0's error state.
    Error,
}

/// Whether the standard lets `fmi2SetXXX` / `fmi3Set{VariableType}` set
/// `v` in `phase`, transcribed from the tables' numbered conditions, not
/// from the layer's rules:
/// - FMI 2.0 Co-Simulation (4_2): 1 in instantiated (variability !=
///   constant and initial exact or approx; inputs have no initial), 3 in
///   Initialization Mode (variability != constant and initial exact, or an
///   input), 6 in stepComplete (an input, or a tunable parameter); blank in
///   terminated and error.
/// - FMI 2.0 Model Exchange (3_2): 1, 3 as above; 4 in Event Mode (an
///   input, or a tunable parameter); 5 in Continuous-Time Mode, Real only
///   (a continuous input, or a continuous-time state); blank in terminated
///   and error.
/// - FMI 3.0 (2_3, 4_2): Instantiated, variability != constant and initial
///   exact or approx, inputs included (2_4 gives an input initial = exact);
///   Initialization Mode, initial = exact and the inputs; Step Mode and
///   Event Mode, inputs and tunable parameters; Continuous-Time Mode
///   (3_2), continuous inputs and continuous-time states; Terminated,
///   nothing. The independent variable is
///   never set.
pub fn may_set(version: Version, phase: Phase, v: &Var) -> bool {
    let not_const = v.variability != "constant";
    let initial = v.initial.as_deref();
    let input = v.causality == "input";
    let tunable_param = v.causality == "parameter" && v.variability == "tunable";
    if v.causality == "independent" {
        return false;
    }
    match (version, phase) {
        (_, Phase::Terminated | Phase::Error) => false,
        (Version::Fmi2, Phase::Instantiated) => {
            not_const && matches!(initial, Some("exact" | "approx"))
        }
        (Version::Fmi2, Phase::InitMode) => (not_const && initial == Some("exact")) || input,
        (Version::Fmi2, Phase::Stepping | Phase::EventMode) => input || tunable_param,
        (Version::Fmi2, Phase::ContinuousTime) => {
            v.is_float() && ((input && v.variability == "continuous") || v.is_state)
        }
        (Version::Fmi3, Phase::Instantiated) => {
            not_const && (input || matches!(initial, Some("exact" | "approx")))
        }
        (Version::Fmi3, Phase::InitMode) => (not_const && initial == Some("exact")) || input,
        (Version::Fmi3, Phase::Stepping | Phase::EventMode) => input || tunable_param,
        (Version::Fmi3, Phase::ContinuousTime) => {
            v.is_float() && ((input && v.variability == "continuous") || v.is_state)
        }
    }
}

/// The phase an instance of host `H` is in after [`Host::init`] and steps.
pub fn stepping<H: Host>() -> Phase {
    match H::KIND {
        Kind::CoSimulation => Phase::Stepping,
        Kind::ModelExchange => Phase::ContinuousTime,
    }
}

/// Sets `v` to `x` (one value per element) with the call of its type.
pub fn set_var<H: Host>(s: &mut H, v: &Var, x: &[f64]) -> St {
    match v.ty {
        Ty::Int => {
            let iv: Vec<i32> = x.iter().map(|x| *x as i32).collect();
            s.set_i32(&[v.vr], &iv)
        }
        _ => s.set_f64(&[v.vr], x),
    }
}

/// Reads `v` (one value per element) with the call of its type.
pub fn get_var<H: Host>(s: &mut H, v: &Var) -> (St, Vec<f64>) {
    match v.ty {
        Ty::Int => {
            let (st, x) = s.get_i32(&[v.vr], v.len);
            (st, x.iter().map(|x| *x as f64).collect())
        }
        _ => s.get_f64(&[v.vr], v.len),
    }
}

/// Sets element `k` (0-based) of the Float array `base` to `x`, the other
/// elements at their start values: FMI 2.0's scalar `base[k+1]`, or FMI
/// 3.0's array `base` whole.
pub fn set_element<H: Host>(s: &mut H, fmu: &Fmu, base: &str, k: usize, x: f64) -> St {
    match fmu.vars.iter().find(|v| v.name == base && v.len > 1) {
        Some(v) => {
            let mut vals = v.starts();
            vals[k] = x;
            s.set_f64(&[v.vr], &vals)
        }
        None => {
            let v = fmu.var(&format!("{base}[{}]", k + 1));
            s.set_f64(&[v.vr], &[x])
        }
    }
}
