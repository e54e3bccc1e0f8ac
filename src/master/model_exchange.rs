//! Model Exchange FMUs in the master: the master integrates an FMU's
//! continuous states between communication points with the model crate's
//! integrators ([`advance_system`]), and handles its time, state and step
//! events, so that the loop above sees the same [`super::Slave`] API
//! (doStep and all) as for a Co-Simulation FMU.
//!
//! A communication step `[t, t + h]` with the inputs held (docs/cosim.md,
//! "Model Exchange slaves"):
//! 1. The inputs were set in Continuous-Time Mode; the event indicators
//!    are read at `t` with them. A sign that differs from the end of the
//!    last step (the input's jump crossed a surface) is an event at `t`.
//! 2. The step is integrated in intervals that end at the next time event
//!    (fmi2NewDiscreteStates' `nextEventTime`) or at `t + h`. The
//!    right-hand side the integrator sees is fmi2SetTime,
//!    fmi2SetContinuousStates, fmi2GetDerivatives.
//! 3. At each interval's end the indicators' signs (`z > 0` against
//!    `z <= 0`, FMI 2.0 3_1) are compared with those at its start; on a
//!    change the crossing is located by bisection, each half re-integrated
//!    from the bracket's left end, to a bracket of [`LOCATE_TOL`], and the
//!    event handled at its right end (where the sign has changed).
//! 4. fmi2CompletedIntegratorStep at the end of each interval, unless the
//!    FMU declares `completedIntegratorStepNotNeeded` (FMI 3.0: unless it
//!    does not declare `needsCompletedIntegratorStep`).
//! 5. An event: fmi2EnterEventMode, fmi2NewDiscreteStates until no new
//!    discrete states are needed, fmi2EnterContinuousTimeMode, the states
//!    read again if the FMU changed them, the indicators and the next time
//!    event taken from it.
//!
//! The state lives in a vector of fixed capacity [`CAPACITY`]: a system
//! of `n` states is carried in its first `n` rows
//! ([`OdeSystem::dimension`]), the rest stay zero, and the integrators
//! give the bits of the unpadded system. Nothing in a step allocates.

use std::cell::{Cell, RefCell};

use ::fmi::fmi2::instance::{
    Common as Common2, InstanceME as Fmi2Me, ModelExchange as ModelExchange2,
};
use ::fmi::fmi3::instance::InstanceME as Fmi3Me;
use ::fmi::fmi3::{Common as Common3, ModelExchange as ModelExchange3};
use ::fmi::EventFlags;
use afsmc_model::physics::integrator::{advance_system, IntegratorSettings, Method, OdeSystem};
use nalgebra::SVector;

use super::slave::{o3, outcome2, Outcome};

/// The most continuous states a Model Exchange FMU may have here. One
/// fixed size keeps the integrators' vectors on the stack (no allocation
/// in a step) at the price of computing the padding rows: 64 holds the
/// plant's 12 with room for FMUs of other tools of that kind; a larger
/// FMU is refused with its state count and this limit.
pub const CAPACITY: usize = 64;

/// The state vector of a Model Exchange FMU, its first `n` rows used.
pub type StateVector = SVector<f64, CAPACITY>;

/// What counts as the same instant: a time event this close to the
/// current time (relative to max(1, |t|)) is handled without integrating
/// the gap, and a step's rest this short is not integrated (the time is
/// moved on; the states change by at most this times their derivative).
/// The FMUs here use the same slack for "strictly after" in their next
/// time event; it is far above the integrators' own floor (2.2e-16).
pub const SAME_INSTANT: f64 = 1e-12;

/// The bracket a state event is located to, relative to max(1, |t|):
/// 1e-10 s within a 1 ms step is 24 halvings. The plant's events are
/// kinks of its right-hand side (no state jumps), whose location error
/// changes the state by the square of it; an FMU whose state jumps at the
/// event is off by its speed times 1e-10 s, below any tolerance used here.
pub const LOCATE_TOL: f64 = 1e-10;

/// Most fmi2NewDiscreteStates calls of one event before the master gives
/// up on the FMU's event iteration.
pub const MAX_EVENT_ITERATIONS: usize = 1000;

/// The plant's own Co-Simulation integrator (`PlantConfig::default`):
/// Tsit5, rtol = atol = 1e-8, h_max = 1 ms, 100 000 steps per interval.
pub const DEFAULT_INTEGRATOR: IntegratorSettings = IntegratorSettings {
    method: Method::Tsit5 {
        rtol: 1e-8,
        atol: 1e-8,
    },
    h_max: 1e-3,
    max_steps: 100_000,
};

/// RK4's sub-steps per communication step by default (the plant's
/// `rk4_substeps`).
pub const DEFAULT_RK4_SUBSTEPS: u32 = 4;

/// Which components of a system run as Model Exchange, and how the master
/// integrates them.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelExchange {
    /// Components to import as Model Exchange although their FMU also
    /// declares Co-Simulation; `all` for every component whose FMU
    /// declares Model Exchange. An FMU that declares only Model Exchange
    /// runs as one whatever this says.
    pub instances: Vec<String>,
    /// The integrator, for every Model Exchange component. RK4's
    /// `substeps` are per communication step.
    pub integrator: IntegratorSettings,
}

impl Default for ModelExchange {
    fn default() -> Self {
        Self {
            instances: Vec::new(),
            integrator: DEFAULT_INTEGRATOR,
        }
    }
}

/// How a component is to be imported.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeRequest {
    /// Co-Simulation if the FMU declares it, else Model Exchange.
    No,
    /// Model Exchange if the FMU declares it (`all`), else Co-Simulation.
    IfDeclared,
    /// Model Exchange, or a refusal if the FMU does not declare it.
    Required,
}

impl ModelExchange {
    /// The settings of `method` (`tsit5`, `dopri45`, `bs23`, `rk4`,
    /// `rosw`), every value checked.
    pub fn integrator_named(
        method: &str,
        rtol: f64,
        atol: f64,
        h_max: f64,
        max_steps: u32,
        rk4_substeps: u32,
    ) -> Result<IntegratorSettings, String> {
        let positive = |what: &str, x: f64| {
            if x > 0.0 && x.is_finite() {
                Ok(())
            } else {
                Err(format!(
                    "Model Exchange integrator: {what} = {x} must be finite and > 0"
                ))
            }
        };
        positive("rtol", rtol)?;
        positive("atol", atol)?;
        positive("h_max", h_max)?;
        if max_steps == 0 {
            return Err("Model Exchange integrator: max_steps must be >= 1".into());
        }
        if rk4_substeps == 0 {
            return Err("Model Exchange integrator: rk4_substeps must be >= 1".into());
        }
        let method = match method.trim().to_ascii_lowercase().as_str() {
            "tsit5" => Method::Tsit5 { rtol, atol },
            "dopri45" => Method::Dopri45 { rtol, atol },
            "bs23" => Method::Bs23 { rtol, atol },
            "rosw" => Method::RosenbrockW { rtol, atol },
            "rk4" => Method::Rk4 {
                substeps: rk4_substeps,
            },
            other => {
                return Err(format!(
                    "unknown Model Exchange integrator `{other}` (tsit5, dopri45, bs23, rk4, rosw)"
                ))
            }
        };
        Ok(IntegratorSettings {
            method,
            h_max,
            max_steps,
        })
    }

    /// How `component` is to be imported.
    pub fn request(&self, component: &str) -> MeRequest {
        if self.instances.iter().any(|i| i == component) {
            MeRequest::Required
        } else if self.instances.iter().any(|i| i == "all") {
            MeRequest::IfDeclared
        } else {
            MeRequest::No
        }
    }

    /// Refuses a name in [`ModelExchange::instances`] that is no
    /// component of `components` (nor `all`).
    pub fn check_instances<'a>(
        &self,
        components: impl Iterator<Item = &'a str> + Clone,
    ) -> Result<(), String> {
        for i in &self.instances {
            if i != "all" && !components.clone().any(|c| c == i) {
                let known: Vec<&str> = components.collect();
                return Err(format!(
                    "Model Exchange asked for `{i}`, which is no component of the system \
                     (components: {}; or `all`)",
                    known.join(", ")
                ));
            }
        }
        Ok(())
    }
}

/// The integrator as a report names it: `tsit5 (rtol 1e-8, atol 1e-8,
/// h_max 0.001 s, max_steps 100000)`.
pub fn describe(s: &IntegratorSettings) -> String {
    let name = match s.method {
        Method::Tsit5 { .. } => "tsit5",
        Method::Dopri45 { .. } => "dopri45",
        Method::Bs23 { .. } => "bs23",
        Method::RosenbrockW { .. } => "rosw",
        Method::Rk4 { substeps } => {
            return format!("rk4 ({substeps} sub-steps per communication step)")
        }
    };
    let (rtol, atol) = s.method.tolerances().unwrap_or((0.0, 0.0));
    format!(
        "{name} (rtol {rtol:e}, atol {atol:e}, h_max {} s, max_steps {})",
        s.h_max, s.max_steps
    )
}

/// Refuses a Model Exchange FMU with more states than [`CAPACITY`].
pub fn check_capacity(nx: usize) -> Result<(), String> {
    if nx > CAPACITY {
        Err(format!(
            "{nx} continuous states (nx = {nx}), more than the {CAPACITY} the master's \
             Model Exchange integration holds"
        ))
    } else {
        Ok(())
    }
}

/// Whether the archive `fmu`'s model description declares
/// `<ModelExchange>` (read from the archive, nothing unpacked), for
/// checks made before a run imports it.
pub fn declares_model_exchange(fmu: &std::path::Path) -> Result<bool, String> {
    use quick_xml::events::Event;
    use std::io::Read;
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", fmu.display());
    let file = std::fs::File::open(fmu).map_err(|e| at(&e))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| at(&e))?;
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .map_err(|e| at(&e))?
        .read_to_string(&mut xml)
        .map_err(|e| at(&e))?;
    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut depth = 0usize;
    loop {
        match reader.read_event() {
            Err(e) => return Err(at(&format!("modelDescription.xml: {e}"))),
            Ok(Event::Eof) => return Ok(false),
            Ok(Event::Start(e)) => {
                if depth == 1 && e.local_name().as_ref() == b"ModelExchange" {
                    return Ok(true);
                }
                depth += 1;
            }
            Ok(Event::Empty(e)) => {
                if depth == 1 && e.local_name().as_ref() == b"ModelExchange" {
                    return Ok(true);
                }
            }
            Ok(Event::End(_)) => depth = depth.saturating_sub(1),
            Ok(_) => {}
        }
    }
}

/// What one Model Exchange instance did over a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeStats {
    pub instance: String,
    /// Continuous states and event indicators.
    pub states: usize,
    pub indicators: usize,
    /// [`describe`] of its integrator.
    pub integrator: String,
    /// Right-hand sides evaluated (fmi2GetDerivatives calls).
    pub derivative_evaluations: u64,
    /// Jacobians built from directional derivatives (rosw only).
    pub jacobians: u64,
    /// Integrator calls (intervals and bisection halves).
    pub integrations: u64,
    /// Events handled, by cause: the FMU's next event time; an indicator
    /// crossing within an interval; an indicator whose sign a new input
    /// flipped at a communication point; fmi2CompletedIntegratorStep's
    /// enterEventMode.
    pub time_events: u64,
    pub state_events: u64,
    pub input_events: u64,
    pub step_events: u64,
    /// Halvings spent locating state events.
    pub bisections: u64,
}

impl std::fmt::Display for MeStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: Model Exchange, {} states, {} event indicators, {}: {} derivative evaluations, \
             {} integrator calls, events: {} time, {} state ({} halvings), {} input, {} step",
            self.instance,
            self.states,
            self.indicators,
            self.integrator,
            self.derivative_evaluations,
            self.integrations,
            self.time_events,
            self.state_events,
            self.bisections,
            self.input_events,
            self.step_events
        )?;
        if self.jacobians > 0 {
            write!(f, ", {} Jacobians", self.jacobians)?;
        }
        Ok(())
    }
}

/// One call of the Model Exchange interface, named per version.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    SetTime,
    SetStates,
    GetStates,
    Derivatives,
    Indicators,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    DirectionalDerivative,
}

/// A Model Exchange instance of either version, as the integration sees
/// it. Each call reports as the Co-Simulation calls do ([`Outcome`]).
pub trait MeFmu {
    /// The C function of `call`.
    fn name(call: Call) -> &'static str;
    fn set_time(&mut self, t: f64) -> Outcome;
    fn set_states(&mut self, x: &[f64]) -> Outcome;
    fn get_states(&mut self, x: &mut [f64]) -> Outcome;
    fn derivatives(&mut self, dx: &mut [f64]) -> Outcome;
    fn indicators(&mut self, z: &mut [f64]) -> Outcome;
    fn enter_event_mode(&mut self) -> Outcome;
    fn new_discrete_states(&mut self, flags: &mut EventFlags) -> Outcome;
    fn enter_continuous_time_mode(&mut self) -> Outcome;
    fn completed_integrator_step(&mut self, enter: &mut bool, terminate: &mut bool) -> Outcome;
    /// `out = J seed`, J the derivatives' partial derivatives with respect
    /// to the states (`unknowns` the derivatives' value references,
    /// `knowns` the states').
    fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Outcome;
}

/// fmi2GetEventIndicators' Discard, which the `fmi` crate passes as
/// `Ok(false)`: the FMU could not compute them.
fn indicators_outcome<E: std::fmt::Display>(r: Result<bool, E>) -> Outcome {
    match r {
        Ok(true) => Ok(false),
        Ok(false) => Err("Discard".into()),
        Err(e) => Err(e.to_string()),
    }
}

impl MeFmu for Fmi2Me {
    fn name(call: Call) -> &'static str {
        match call {
            Call::SetTime => "fmi2SetTime",
            Call::SetStates => "fmi2SetContinuousStates",
            Call::GetStates => "fmi2GetContinuousStates",
            Call::Derivatives => "fmi2GetDerivatives",
            Call::Indicators => "fmi2GetEventIndicators",
            Call::EnterEventMode => "fmi2EnterEventMode",
            Call::NewDiscreteStates => "fmi2NewDiscreteStates",
            Call::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Call::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Call::DirectionalDerivative => "fmi2GetDirectionalDerivative",
        }
    }
    fn set_time(&mut self, t: f64) -> Outcome {
        outcome2(ModelExchange2::set_time(self, t))
    }
    fn set_states(&mut self, x: &[f64]) -> Outcome {
        outcome2(ModelExchange2::set_continuous_states(self, x))
    }
    fn get_states(&mut self, x: &mut [f64]) -> Outcome {
        outcome2(ModelExchange2::get_continuous_states(self, x))
    }
    fn derivatives(&mut self, dx: &mut [f64]) -> Outcome {
        outcome2(ModelExchange2::get_derivatives(self, dx))
    }
    fn indicators(&mut self, z: &mut [f64]) -> Outcome {
        indicators_outcome(ModelExchange2::get_event_indicators(self, z))
    }
    fn enter_event_mode(&mut self) -> Outcome {
        outcome2(ModelExchange2::enter_event_mode(self))
    }
    fn new_discrete_states(&mut self, flags: &mut EventFlags) -> Outcome {
        outcome2(ModelExchange2::new_discrete_states(self, flags))
    }
    fn enter_continuous_time_mode(&mut self) -> Outcome {
        outcome2(ModelExchange2::enter_continuous_time_mode(self))
    }
    fn completed_integrator_step(&mut self, enter: &mut bool, terminate: &mut bool) -> Outcome {
        outcome2(ModelExchange2::completed_integrator_step(
            self, true, enter, terminate,
        ))
    }
    fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Outcome {
        // fmi 0.8.0 asserts `knowns.len() == out.len()` (where it means
        // the seed's length): the Jacobian's columns are asked with as many
        // knowns as unknowns, which meets both.
        outcome2(Common2::get_directional_derivative(
            self, unknowns, knowns, seed, out,
        ))
    }
}

impl MeFmu for Fmi3Me {
    fn name(call: Call) -> &'static str {
        match call {
            Call::SetTime => "fmi3SetTime",
            Call::SetStates => "fmi3SetContinuousStates",
            Call::GetStates => "fmi3GetContinuousStates",
            Call::Derivatives => "fmi3GetContinuousStateDerivatives",
            Call::Indicators => "fmi3GetEventIndicators",
            Call::EnterEventMode => "fmi3EnterEventMode",
            Call::NewDiscreteStates => "fmi3UpdateDiscreteStates",
            Call::EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
            Call::CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
            Call::DirectionalDerivative => "fmi3GetDirectionalDerivative",
        }
    }
    fn set_time(&mut self, t: f64) -> Outcome {
        o3(ModelExchange3::set_time(self, t))
    }
    fn set_states(&mut self, x: &[f64]) -> Outcome {
        o3(ModelExchange3::set_continuous_states(self, x))
    }
    fn get_states(&mut self, x: &mut [f64]) -> Outcome {
        o3(ModelExchange3::get_continuous_states(self, x))
    }
    fn derivatives(&mut self, dx: &mut [f64]) -> Outcome {
        o3(ModelExchange3::get_continuous_state_derivatives(self, dx))
    }
    fn indicators(&mut self, z: &mut [f64]) -> Outcome {
        indicators_outcome(ModelExchange3::get_event_indicators(self, z))
    }
    fn enter_event_mode(&mut self) -> Outcome {
        o3(Common3::enter_event_mode(self))
    }
    fn new_discrete_states(&mut self, flags: &mut EventFlags) -> Outcome {
        o3(Common3::update_discrete_states(self, flags))
    }
    fn enter_continuous_time_mode(&mut self) -> Outcome {
        o3(ModelExchange3::enter_continuous_time_mode(self))
    }
    fn completed_integrator_step(&mut self, enter: &mut bool, terminate: &mut bool) -> Outcome {
        o3(ModelExchange3::completed_integrator_step(
            self, true, enter, terminate,
        ))
    }
    fn directional_derivative(
        &mut self,
        _: &[u32],
        _: &[u32],
        _: &[f64],
        _: &mut [f64],
    ) -> Outcome {
        // Never reached: rosw is refused for FMI 3.0 before a step.
        Err("the fmi crate 0.8 has no fmi3GetDirectionalDerivative".into())
    }
}

/// Why a Model Exchange operation failed.
#[derive(Debug, Clone, PartialEq)]
pub enum MeError {
    /// An FMI call failed: its C function, the call as reported, its
    /// status.
    Call {
        func: &'static str,
        call: String,
        status: String,
    },
    /// Anything else: the integrator gave up, the event iteration did not
    /// converge, the FMU asked to terminate.
    Other(String),
}

/// How an instance is set up: its sizes and what its description
/// declares.
#[derive(Debug, Clone)]
pub struct MeSetup {
    pub instance: String,
    pub states: usize,
    pub indicators: usize,
    pub integrator: IntegratorSettings,
    /// fmi2CompletedIntegratorStep is called after every interval.
    pub completed_needed: bool,
    /// The value references of the derivatives and of the states, in the
    /// state order, when the FMU provides directional derivatives (FMI 2.0
    /// only here).
    pub jacobian: Option<(Vec<u32>, Vec<u32>)>,
    /// Why there is no Jacobian, for the refusal of rosw.
    pub no_jacobian: &'static str,
}

impl MeSetup {
    /// Refuses what the integration cannot do: more states than
    /// [`CAPACITY`], rosw without the FMU's Jacobian.
    pub fn check(&self) -> Result<(), String> {
        check_capacity(self.states)?;
        if matches!(self.integrator.method, Method::RosenbrockW { .. }) && self.jacobian.is_none() {
            return Err(format!(
                "the Model Exchange integrator rosw needs the FMU's Jacobian: {}; use tsit5, \
                 dopri45, bs23 or rk4",
                self.no_jacobian
            ));
        }
        Ok(())
    }
}

/// The dense Jacobian `J` (row-major, `J[i n + j] = df_i/dx_j`) and the
/// LU factors of `g I - J` for the last `g`.
struct Jacobian {
    derivatives: Vec<u32>,
    states: Vec<u32>,
    data: RefCell<JacobianData>,
}

struct JacobianData {
    j: Vec<f64>,
    lu: Vec<f64>,
    pivots: Vec<usize>,
    /// The `g` of `lu`; NaN when `j` changed since.
    g: f64,
    singular: bool,
    seed: Vec<f64>,
    column: Vec<f64>,
}

impl Jacobian {
    fn new(derivatives: Vec<u32>, states: Vec<u32>) -> Self {
        let n = states.len();
        Self {
            derivatives,
            states,
            data: RefCell::new(JacobianData {
                j: vec![0.0; n * n],
                lu: vec![0.0; n * n],
                pivots: vec![0; n],
                g: f64::NAN,
                singular: false,
                seed: vec![0.0; n],
                column: vec![0.0; n],
            }),
        }
    }
}

/// LU factorisation with partial pivoting of the row-major `n x n` `a`
/// in place; false if a pivot is zero.
fn lu_factor(a: &mut [f64], pivots: &mut [usize], n: usize) -> bool {
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if a[i * n + k].abs() > a[p * n + k].abs() {
                p = i;
            }
        }
        pivots[k] = p;
        if a[p * n + k] == 0.0 {
            return false;
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
        }
        let d = a[k * n + k];
        for i in k + 1..n {
            let l = a[i * n + k] / d;
            a[i * n + k] = l;
            for j in k + 1..n {
                a[i * n + j] -= l * a[k * n + j];
            }
        }
    }
    true
}

/// Solves `A u = b` in place from [`lu_factor`]'s factors.
fn lu_solve(a: &[f64], pivots: &[usize], b: &mut [f64]) {
    let n = b.len();
    for (k, &p) in pivots.iter().enumerate() {
        b.swap(k, p);
    }
    for i in 1..n {
        let s: f64 = (0..i).map(|j| a[i * n + j] * b[j]).sum();
        b[i] -= s;
    }
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i * n + j] * b[j]).sum();
        b[i] = (b[i] - s) / a[i * n + i];
    }
}

/// The FMU as the integrators' [`OdeSystem`]. The integrators see it by
/// shared reference, so the FMU is behind a `RefCell`; a failed call is
/// kept and answered with NaN, which stops the integrator (`NotFinite`),
/// and the kept failure is what the master reports.
struct Rhs<'a, F> {
    fmu: RefCell<&'a mut F>,
    n: usize,
    jacobian: Option<&'a Jacobian>,
    failed: RefCell<Option<MeError>>,
    warned: Cell<Option<&'static str>>,
    evaluations: Cell<u64>,
    jacobians: Cell<u64>,
}

impl<F: MeFmu> Rhs<'_, F> {
    fn fail(&self, call: Call, t: f64, status: String) {
        let mut failed = self.failed.borrow_mut();
        if failed.is_none() {
            let func = F::name(call);
            *failed = Some(MeError::Call {
                func,
                call: format!("{func} at t = {t}"),
                status,
            });
        }
    }

    /// `Ok` of a call's outcome, a warning remembered.
    fn check(&self, call: Call, t: f64, r: Outcome) -> bool {
        match r {
            Ok(warned) => {
                if warned {
                    self.warned.set(Some(F::name(call)));
                }
                true
            }
            Err(status) => {
                self.fail(call, t, status);
                false
            }
        }
    }

    /// Fills `J` at the point the FMU holds (the last `rhs`).
    fn linearize(&self, jac: &Jacobian, t: f64) {
        let mut d = jac.data.borrow_mut();
        let d = &mut *d;
        let mut fmu = self.fmu.borrow_mut();
        let n = self.n;
        for j in 0..n {
            d.seed.fill(0.0);
            d.seed[j] = 1.0;
            let r =
                fmu.directional_derivative(&jac.derivatives, &jac.states, &d.seed, &mut d.column);
            if !self.check(Call::DirectionalDerivative, t, r) {
                d.j.fill(f64::NAN);
                break;
            }
            for i in 0..n {
                d.j[i * n + j] = d.column[i];
            }
        }
        d.g = f64::NAN;
        self.jacobians.set(self.jacobians.get() + 1);
    }
}

impl<F: MeFmu> OdeSystem<CAPACITY> for Rhs<'_, F> {
    /// `J` is kept in the [`Jacobian`]: filled by the last
    /// `rhs_and_linearization`, which is the one the stepper's solves use.
    type Linearization = ();

    fn rhs(&self, t: f64, x: &StateVector) -> StateVector {
        let mut dx = StateVector::zeros();
        if self.failed.borrow().is_some() {
            return StateVector::repeat(f64::NAN);
        }
        let n = self.n;
        let ok = {
            let mut fmu = self.fmu.borrow_mut();
            self.check(Call::SetTime, t, fmu.set_time(t))
                && (n == 0
                    || (self.check(Call::SetStates, t, fmu.set_states(&x.as_slice()[..n]))
                        && self.check(
                            Call::Derivatives,
                            t,
                            fmu.derivatives(&mut dx.as_mut_slice()[..n]),
                        )))
        };
        self.evaluations.set(self.evaluations.get() + 1);
        if ok {
            dx
        } else {
            StateVector::repeat(f64::NAN)
        }
    }

    fn rhs_and_linearization(&self, t: f64, x: &StateVector) -> (StateVector, ()) {
        let dx = self.rhs(t, x);
        if let (Some(jac), None) = (self.jacobian, &*self.failed.borrow()) {
            self.linearize(jac, t);
        }
        (dx, ())
    }

    fn solve(&self, _: &(), g: f64, r: &StateVector) -> StateVector {
        let Some(jac) = self.jacobian else {
            return r / g;
        };
        let mut d = jac.data.borrow_mut();
        let d = &mut *d;
        let n = self.n;
        if d.g.to_bits() != g.to_bits() {
            for i in 0..n {
                for j in 0..n {
                    let diag = if i == j { g } else { 0.0 };
                    d.lu[i * n + j] = diag - d.j[i * n + j];
                }
            }
            d.singular = !lu_factor(&mut d.lu, &mut d.pivots, n);
            d.g = g;
        }
        if d.singular {
            return StateVector::repeat(f64::NAN);
        }
        let mut u = *r;
        lu_solve(&d.lu, &d.pivots, &mut u.as_mut_slice()[..n]);
        u
    }

    fn dimension(&self) -> usize {
        self.n
    }
}

/// A Model Exchange instance with its integration state.
pub struct Me<F> {
    pub fmu: F,
    n: usize,
    m: usize,
    settings: IntegratorSettings,
    completed_needed: bool,
    jacobian: Option<Jacobian>,
    /// The instance's time and states (the FMU holds them between calls).
    t: f64,
    x: StateVector,
    /// The adaptive methods' first internal step of the next interval.
    h_next: f64,
    /// The communication step, RK4's sub-steps' unit.
    h_comm: f64,
    /// The indicators at `(t, x)` with the current inputs, and scratch.
    z: Vec<f64>,
    z_new: Vec<f64>,
    states: Vec<f64>,
    next_event: Option<f64>,
    /// The C function of the last call that returned a warning.
    warned: Option<&'static str>,
    stats: MeStats,
}

/// Whether any indicator is on another side of zero in `b` than in `a`
/// (the domains `z > 0` and `z <= 0`).
fn crossed(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).any(|(x, y)| (*x > 0.0) != (*y > 0.0))
}

impl<F: MeFmu> Me<F> {
    /// Reserves every buffer a step needs; `setup` is one that
    /// [`MeSetup::check`] accepted.
    pub fn new(fmu: F, setup: MeSetup) -> Self {
        // Only rosw uses J: the n x n buffers are reserved for it alone.
        let jacobian = match (setup.integrator.method, setup.jacobian) {
            (Method::RosenbrockW { .. }, Some((d, s))) => Some(Jacobian::new(d, s)),
            _ => None,
        };
        let (n, m) = (setup.states, setup.indicators);
        Self {
            fmu,
            n,
            m,
            settings: setup.integrator,
            completed_needed: setup.completed_needed,
            jacobian,
            t: 0.0,
            x: StateVector::zeros(),
            h_next: 0.0,
            h_comm: 0.0,
            z: vec![0.0; m],
            z_new: vec![0.0; m],
            states: vec![0.0; n],
            next_event: None,
            warned: None,
            stats: MeStats {
                instance: setup.instance,
                states: n,
                indicators: m,
                integrator: describe(&setup.integrator),
                ..MeStats::default()
            },
        }
    }

    pub fn settings(&self) -> &IntegratorSettings {
        &self.settings
    }

    pub fn stats(&self) -> &MeStats {
        &self.stats
    }

    /// The C function of a call that returned a warning since the last
    /// look, if any.
    pub fn take_warning(&mut self) -> Option<&'static str> {
        self.warned.take()
    }

    fn call(&mut self, call: Call, r: Outcome) -> Result<(), MeError> {
        match r {
            Ok(warned) => {
                if warned {
                    self.warned = Some(F::name(call));
                }
                Ok(())
            }
            Err(status) => {
                let func = F::name(call);
                let t = self.t;
                Err(MeError::Call {
                    func,
                    call: format!("{func} at t = {t}"),
                    status,
                })
            }
        }
    }

    /// The FMU at `(t, x)`.
    fn set_point(&mut self, t: f64, x: &StateVector) -> Result<(), MeError> {
        let r = self.fmu.set_time(t);
        self.call(Call::SetTime, r)?;
        if self.n > 0 {
            let r = self.fmu.set_states(&x.as_slice()[..self.n]);
            self.call(Call::SetStates, r)?;
        }
        Ok(())
    }

    /// The indicators at the FMU's point into `z_new`.
    fn read_indicators(&mut self) -> Result<(), MeError> {
        if self.m > 0 {
            let r = self.fmu.indicators(&mut self.z_new);
            self.call(Call::Indicators, r)?;
        }
        Ok(())
    }

    /// After fmi2ExitInitializationMode (the FMU in Event Mode): the event
    /// iteration, Continuous-Time Mode, the initial states, indicators and
    /// next time event.
    pub fn start(&mut self, t0: f64) -> Result<(), MeError> {
        self.t = t0;
        self.iterate_events(true)
    }

    /// fmi2NewDiscreteStates until the FMU needs no more, then
    /// fmi2EnterContinuousTimeMode; the states re-read if they changed
    /// (`all_states`: always), the indicators and the next time event.
    fn iterate_events(&mut self, all_states: bool) -> Result<(), MeError> {
        let mut flags = EventFlags::default();
        let mut states_changed = all_states;
        let mut iterations = 0;
        loop {
            flags.reset();
            let r = self.fmu.new_discrete_states(&mut flags);
            self.call(Call::NewDiscreteStates, r)?;
            if flags.terminate_simulation {
                let func = F::name(Call::NewDiscreteStates);
                return Err(MeError::Call {
                    func,
                    call: format!("{func} at t = {}", self.t),
                    status: "the FMU asked to end the simulation (terminateSimulation)".into(),
                });
            }
            states_changed |= flags.values_of_continuous_states_changed;
            if !flags.discrete_states_need_update {
                break;
            }
            iterations += 1;
            if iterations >= MAX_EVENT_ITERATIONS {
                return Err(MeError::Other(format!(
                    "the event iteration at t = {} did not end: {} still asked for new \
                     discrete states after {MAX_EVENT_ITERATIONS} calls",
                    self.t,
                    F::name(Call::NewDiscreteStates)
                )));
            }
        }
        let r = self.fmu.enter_continuous_time_mode();
        self.call(Call::EnterContinuousTimeMode, r)?;
        if states_changed && self.n > 0 {
            let r = self.fmu.get_states(&mut self.states);
            self.call(Call::GetStates, r)?;
            self.x = StateVector::zeros();
            self.x.as_mut_slice()[..self.n].copy_from_slice(&self.states);
        }
        self.next_event = flags.next_event_time;
        self.read_indicators()?;
        std::mem::swap(&mut self.z, &mut self.z_new);
        Ok(())
    }

    /// An event at the FMU's point `(self.t, self.x)`.
    fn event(&mut self) -> Result<(), MeError> {
        let r = self.fmu.enter_event_mode();
        self.call(Call::EnterEventMode, r)?;
        self.iterate_events(false)
    }

    /// fmi2CompletedIntegratorStep where the FMU needs it; true if it asks
    /// for an event.
    fn completed(&mut self) -> Result<bool, MeError> {
        if !self.completed_needed {
            return Ok(false);
        }
        let (mut enter, mut terminate) = (false, false);
        let r = self
            .fmu
            .completed_integrator_step(&mut enter, &mut terminate);
        self.call(Call::CompletedIntegratorStep, r)?;
        if terminate {
            let func = F::name(Call::CompletedIntegratorStep);
            return Err(MeError::Call {
                func,
                call: format!("{func} at t = {}", self.t),
                status: "the FMU asked to end the simulation (terminateSimulation)".into(),
            });
        }
        Ok(enter)
    }

    /// Integrates `x` from `a` over `len` (`h_next` the first step's
    /// proposal, updated).
    fn advance(
        &mut self,
        a: f64,
        len: f64,
        x: &mut StateVector,
        h_next: &mut f64,
    ) -> Result<(), MeError> {
        let mut settings = self.settings;
        if let Method::Rk4 { substeps } = settings.method {
            // Sub-steps of h / substeps: an interval cut short by an event
            // takes its share, rounded up (a whole step its `substeps`).
            let share = (f64::from(substeps) * len / self.h_comm - 1e-9).ceil();
            settings.method = Method::Rk4 {
                substeps: share.clamp(1.0, f64::from(u32::MAX)) as u32,
            };
        }
        let rhs = Rhs {
            fmu: RefCell::new(&mut self.fmu),
            n: self.n,
            jacobian: self.jacobian.as_ref(),
            failed: RefCell::new(None),
            warned: Cell::new(None),
            evaluations: Cell::new(0),
            jacobians: Cell::new(0),
        };
        let r = advance_system(&settings, &rhs, a, len, x, h_next);
        self.stats.integrations += 1;
        self.stats.derivative_evaluations += rhs.evaluations.get();
        self.stats.jacobians += rhs.jacobians.get();
        if let Some(w) = rhs.warned.get() {
            self.warned = Some(w);
        }
        if let Some(failed) = rhs.failed.into_inner() {
            return Err(failed);
        }
        r.map(|_| ()).map_err(|e| {
            MeError::Other(format!(
                "integrating from t = {a} to {} s with {}: {e}",
                a + len,
                describe(&self.settings)
            ))
        })
    }

    /// One communication step `[t, t + h]` with the inputs as set: the
    /// FMU ends at `t + h` (or a rounding past it, after a time event
    /// there) with its states, in Continuous-Time Mode.
    pub fn step(&mut self, t: f64, h: f64) -> Result<(), MeError> {
        self.h_comm = h;
        let t_end = t + h;
        if self.t < t {
            // The master's t and the last step's end may differ by a
            // rounding: move on without integrating.
            let x = self.x;
            self.set_point(t, &x)?;
            self.t = t;
        }
        // The new inputs may have moved an indicator across zero.
        self.read_indicators()?;
        if crossed(&self.z, &self.z_new) {
            self.stats.input_events += 1;
            self.event()?;
        } else {
            std::mem::swap(&mut self.z, &mut self.z_new);
        }
        // Time events handled one after the other without time moving on:
        // an FMU that keeps naming the instant it just handled is stopped.
        let mut at_once = 0;
        loop {
            let slack = SAME_INSTANT * self.t.abs().max(1.0);
            if let Some(te) = self.next_event {
                if te <= self.t + slack && te <= t_end {
                    at_once += 1;
                    if at_once > MAX_EVENT_ITERATIONS {
                        return Err(MeError::Other(format!(
                            "the FMU named the next event time {te} at t = {} after \
                             {MAX_EVENT_ITERATIONS} time events at that instant",
                            self.t
                        )));
                    }
                    if te > self.t {
                        let x = self.x;
                        self.set_point(te, &x)?;
                        self.t = te;
                    }
                    self.stats.time_events += 1;
                    self.event()?;
                    continue;
                }
            }
            at_once = 0;
            if t_end - self.t <= slack {
                break;
            }
            // A whole step integrates over h itself (not t + h - t), as a
            // Co-Simulation FMU's doStep(t, h) does.
            let (b, len) = match self.next_event {
                Some(te) if te < t_end => (te, te - self.t),
                _ if self.t == t => (t_end, h),
                _ => (t_end, t_end - self.t),
            };
            self.interval(b, len)?;
        }
        if self.t < t_end {
            let x = self.x;
            self.set_point(t_end, &x)?;
            self.t = t_end;
        }
        Ok(())
    }

    /// Integrates from `self.t` to `b` (`len` long), locating and handling
    /// the first state event in it; `self.t` ends at `b` or at the event.
    fn interval(&mut self, b: f64, len: f64) -> Result<(), MeError> {
        let (a, xa, ha) = (self.t, self.x, self.h_next);
        let (mut x, mut hn) = (xa, ha);
        self.advance(a, len, &mut x, &mut hn)?;
        self.set_point(b, &x)?;
        self.read_indicators()?;
        if !crossed(&self.z, &self.z_new) {
            (self.t, self.x, self.h_next) = (b, x, hn);
            std::mem::swap(&mut self.z, &mut self.z_new);
            if self.completed()? {
                self.stats.step_events += 1;
                self.event()?;
            }
            return Ok(());
        }
        // Bisection: `lo` on the start's side of every indicator, `hi`
        // past a crossing; each half integrated from `lo`.
        let (mut lo, mut xlo, mut hlo) = (a, xa, ha);
        let (mut hi, mut xhi, mut hhi) = (b, x, hn);
        while hi - lo > LOCATE_TOL * hi.abs().max(1.0) {
            let mid = lo + 0.5 * (hi - lo);
            let (mut xm, mut hm) = (xlo, hlo);
            self.advance(lo, mid - lo, &mut xm, &mut hm)?;
            self.set_point(mid, &xm)?;
            self.read_indicators()?;
            self.stats.bisections += 1;
            if crossed(&self.z, &self.z_new) {
                (hi, xhi, hhi) = (mid, xm, hm);
            } else {
                (lo, xlo, hlo) = (mid, xm, hm);
            }
        }
        self.set_point(hi, &xhi)?;
        (self.t, self.x, self.h_next) = (hi, xhi, hhi);
        self.completed()?;
        self.stats.state_events += 1;
        self.event()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bouncing ball as a Model Exchange FMU: h' = v, v' = -g, the
    /// indicator h; at an impact v = -e v (the states change). With
    /// `tick`, also a time event every `tick` s that counts itself.
    struct Ball {
        t: f64,
        x: [f64; 2],
        g: f64,
        e: f64,
        tick: Option<f64>,
        ticks: u32,
        impacts: Vec<f64>,
        completed: u32,
        /// fmi2CompletedIntegratorStep asks for an event once past this.
        step_event_after: Option<f64>,
        in_event: bool,
        fail_derivatives_after: Option<f64>,
    }

    impl Ball {
        fn new() -> Self {
            Ball {
                t: 0.0,
                x: [1.0, 0.0],
                g: 9.81,
                e: 0.8,
                tick: None,
                ticks: 0,
                impacts: Vec::new(),
                completed: 0,
                step_event_after: None,
                in_event: false,
                fail_derivatives_after: None,
            }
        }
        fn next_tick(&self) -> Option<f64> {
            self.tick.map(|p| ((self.t + 1e-12) / p).floor() * p + p)
        }
    }

    impl MeFmu for Ball {
        fn name(call: Call) -> &'static str {
            Fmi2Me::name(call)
        }
        fn set_time(&mut self, t: f64) -> Outcome {
            assert!(!self.in_event);
            self.t = t;
            Ok(false)
        }
        fn set_states(&mut self, x: &[f64]) -> Outcome {
            self.x.copy_from_slice(x);
            Ok(false)
        }
        fn get_states(&mut self, x: &mut [f64]) -> Outcome {
            x.copy_from_slice(&self.x);
            Ok(false)
        }
        fn derivatives(&mut self, dx: &mut [f64]) -> Outcome {
            if self.fail_derivatives_after.is_some_and(|t| self.t > t) {
                return Err("Error".into());
            }
            dx[0] = self.x[1];
            dx[1] = -self.g;
            Ok(false)
        }
        fn indicators(&mut self, z: &mut [f64]) -> Outcome {
            z[0] = self.x[0];
            Ok(false)
        }
        fn enter_event_mode(&mut self) -> Outcome {
            self.in_event = true;
            Ok(false)
        }
        fn new_discrete_states(&mut self, flags: &mut EventFlags) -> Outcome {
            if self.x[0] <= 0.0 && self.x[1] < 0.0 {
                self.impacts.push(self.t);
                // Back above the floor, so that the indicator restarts
                // away from zero (as Reference-FMUs' BouncingBall does).
                self.x[0] = f64::MIN_POSITIVE;
                self.x[1] *= -self.e;
                flags.values_of_continuous_states_changed = true;
            }
            if let Some(p) = self.tick {
                let k = (self.t / p).round();
                if (self.t - k * p).abs() < 1e-9 && k > 0.0 {
                    self.ticks += 1;
                }
            }
            flags.next_event_time = self.next_tick();
            Ok(false)
        }
        fn enter_continuous_time_mode(&mut self) -> Outcome {
            self.in_event = false;
            Ok(false)
        }
        fn completed_integrator_step(&mut self, enter: &mut bool, _: &mut bool) -> Outcome {
            self.completed += 1;
            if self.step_event_after.is_some_and(|t| self.t > t) {
                self.step_event_after = None;
                *enter = true;
            }
            Ok(false)
        }
        fn directional_derivative(
            &mut self,
            _: &[u32],
            knowns: &[u32],
            seed: &[f64],
            out: &mut [f64],
        ) -> Outcome {
            assert_eq!(knowns, [0, 1]);
            out[0] = seed[1];
            out[1] = 0.0;
            Ok(false)
        }
    }

    fn setup(integrator: IntegratorSettings, jacobian: bool) -> MeSetup {
        MeSetup {
            instance: "ball".into(),
            states: 2,
            indicators: 1,
            integrator,
            completed_needed: true,
            jacobian: jacobian.then(|| (vec![2, 3], vec![0, 1])),
            no_jacobian: "the ball provides none",
        }
    }

    fn tight(method: &str) -> IntegratorSettings {
        ModelExchange::integrator_named(method, 1e-10, 1e-10, 1e-3, 100_000, 64).unwrap()
    }

    fn run(me: &mut Me<Ball>, h: f64, steps: usize) {
        me.fmu.in_event = true;
        me.start(0.0).unwrap();
        for k in 0..steps {
            me.step(k as f64 * h, h).unwrap();
        }
    }

    /// The impacts are at the times of the exact solution, each to the
    /// bisection's bracket plus the integrator's error, whatever the
    /// method; the bounce (states changed in Event Mode) is applied.
    #[test]
    fn state_events_are_located_and_their_state_changes_applied() {
        let g: f64 = 9.81;
        let e: f64 = 0.8;
        // Impact k at t_1 (1 + 2 e + ... + 2 e^(k-1)), t_1 = sqrt(2 h0 / g).
        let t1 = (2.0 / g).sqrt();
        let exact: Vec<f64> = (0..4)
            .map(|k| t1 * (1.0 + 2.0 * (1..=k).map(|j| e.powi(j)).sum::<f64>()))
            .collect();
        for method in ["tsit5", "dopri45", "bs23", "rk4", "rosw"] {
            let setup = setup(tight(method), method == "rosw");
            setup.check().unwrap();
            let mut me = Me::new(Ball::new(), setup);
            run(&mut me, 1e-3, 2500);
            let impacts = &me.fmu.impacts;
            assert_eq!(impacts.len(), exact.len(), "{method}: {impacts:?}");
            for (got, want) in impacts.iter().zip(&exact) {
                assert!(
                    (got - want).abs() < 1e-8,
                    "{method}: impact at {got}, exact {want}"
                );
            }
            assert_eq!(me.stats().state_events, 4, "{method}");
            assert!(
                me.stats().bisections >= 4 * 20,
                "{method}: {:?}",
                me.stats()
            );
            // After the last bounce: v = e^4 times the first impact's speed.
            assert!(me.fmu.completed > 2500, "{method}");
            if method == "rosw" {
                assert!(me.stats().jacobians > 0);
            }
        }
    }

    /// A time event between communication points is met exactly, one on
    /// a communication point once, and the event iteration runs at each.
    #[test]
    fn time_events_are_met_inside_and_at_the_end_of_steps() {
        for tick in [0.25, 0.0123] {
            let mut ball = Ball::new();
            ball.tick = Some(tick);
            ball.g = 0.0;
            let mut me = Me::new(ball, setup(tight("tsit5"), false));
            // To 1.01 s: the ticks up to 1 s, none a rounding from the end.
            run(&mut me, 1e-3, 1010);
            let expected = (1.01 / tick).floor() as u64;
            assert_eq!(me.stats().time_events, expected, "tick {tick}");
            assert_eq!(u64::from(me.fmu.ticks), expected, "tick {tick}");
            assert!((me.t - 1.01).abs() < 1e-12, "{}", me.t);
        }
    }

    /// fmi2CompletedIntegratorStep's enterEventMode is an event at the
    /// end of that interval; an FMU that does not need the call gets none.
    #[test]
    fn a_step_event_is_handled_where_the_fmu_asks() {
        for needed in [true, false] {
            let mut ball = Ball::new();
            ball.g = 0.0;
            ball.step_event_after = Some(0.0105);
            let mut s = setup(tight("tsit5"), false);
            s.completed_needed = needed;
            let mut me = Me::new(ball, s);
            run(&mut me, 1e-3, 20);
            let want = u64::from(needed);
            assert_eq!(me.stats().step_events, want);
            assert_eq!(me.fmu.completed, if needed { 20 } else { 0 });
        }
    }

    #[test]
    fn a_failing_call_names_the_function_and_time() {
        let mut ball = Ball::new();
        ball.fail_derivatives_after = Some(0.0105);
        let mut me = Me::new(ball, setup(tight("tsit5"), false));
        me.fmu.in_event = true;
        me.start(0.0).unwrap();
        let err = (0..20)
            .find_map(|k| me.step(k as f64 * 1e-3, 1e-3).err())
            .unwrap();
        let MeError::Call { func, call, status } = err else {
            panic!("{err:?}")
        };
        assert_eq!(func, "fmi2GetDerivatives");
        assert!(call.starts_with("fmi2GetDerivatives at t = 0.01"), "{call}");
        assert_eq!(status, "Error");
    }

    #[test]
    fn rosw_without_a_jacobian_and_too_many_states_are_refused() {
        let err = setup(tight("rosw"), false).check().unwrap_err();
        assert!(
            err.contains("rosw needs the FMU's Jacobian: the ball provides none"),
            "{err}"
        );
        let mut big = setup(tight("tsit5"), false);
        big.states = CAPACITY + 1;
        let err = big.check().unwrap_err();
        assert_eq!(
            err,
            format!(
                "{} continuous states (nx = {}), more than the {CAPACITY} the master's Model \
                 Exchange integration holds",
                CAPACITY + 1,
                CAPACITY + 1
            )
        );
        assert!(check_capacity(CAPACITY).is_ok());
    }

    #[test]
    fn integrators_are_named_and_checked() {
        assert_eq!(
            ModelExchange::integrator_named("TSIT5", 1e-8, 1e-8, 1e-3, 100_000, 4),
            Ok(DEFAULT_INTEGRATOR)
        );
        assert!(
            ModelExchange::integrator_named("euler", 1e-8, 1e-8, 1e-3, 1, 4)
                .unwrap_err()
                .contains("unknown Model Exchange integrator `euler`")
        );
        assert!(ModelExchange::integrator_named("tsit5", 0.0, 1e-8, 1e-3, 1, 4).is_err());
        assert!(ModelExchange::integrator_named("rk4", 1e-8, 1e-8, 1e-3, 1, 0).is_err());
        let me = ModelExchange {
            instances: vec!["plant".into(), "all".into()],
            ..Default::default()
        };
        assert_eq!(me.request("plant"), MeRequest::Required);
        assert_eq!(me.request("controller"), MeRequest::IfDeclared);
        assert!(me
            .check_instances(["controller", "plant"].into_iter())
            .is_ok());
        let me = ModelExchange {
            instances: vec!["plnt".into()],
            ..Default::default()
        };
        assert_eq!(
            me.check_instances(["controller", "plant"].into_iter()),
            Err(
                "Model Exchange asked for `plnt`, which is no component of the system \
                 (components: controller, plant; or `all`)"
                    .into()
            )
        );
    }

    #[test]
    fn lu_solves_a_pivoted_system() {
        let mut a = vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let x = [1.0, -2.0, 0.5];
        let b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum())
            .collect();
        let mut p = [0; 3];
        assert!(lu_factor(&mut a, &mut p, 3));
        let mut u = b.clone();
        lu_solve(&a, &p, &mut u);
        for (got, want) in u.iter().zip(x) {
            assert!((got - want).abs() < 1e-14, "{u:?}");
        }
        let mut singular = vec![1.0, 2.0, 2.0, 4.0];
        assert!(!lu_factor(&mut singular, &mut [0; 2], 2));
    }
}
