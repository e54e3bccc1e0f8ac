//! One FMI 3.0 Co-Simulation instance, in safe Rust: the FMI 3.0 state, the
//! FMI 3.0 view of the variables ([`Layout`]) and the FMI 2.0 layer's
//! instance, which does the work. The models are the same code in both
//! versions; what FMI 3.0 changes is said here:
//!
//! - the state machine is FMI 3.0's (`state.rs`), checked once per call by
//!   [`Instance::gate`]; the FMI 2.0 instance's own state follows, because
//!   every call goes to the FMI 2.0 method of the same meaning
//!   (fmi3EnterInitializationMode is fmi2SetupExperiment then
//!   fmi2EnterInitializationMode);
//! - fmi3Error moves the instance to Terminated (FMI 3.0 has no error
//!   state, 2_3), fmi3Fatal to the fatal state;
//! - a value reference names a whole array; a get or set is translated
//!   into the FMI 2.0 value references of its elements and made as one FMI
//!   2.0 call, so a set stays all-or-nothing and every check (ranges,
//!   causality, NaN) is the FMI 2.0 layer's;
//! - `time` (value reference 0) can be read and not set;
//! - messages name the FMI 3.0 function the importer called.

use crate::layout::{Layout, TIME_VR};
use crate::state::Interface;
use crate::state::{Func, State, Ty};
use crate::xml;
use afsmc_fmi2::instance::{memoized_identity, Identity, Instance as Core, MeHooks, Status};
use afsmc_fmi2::logging::{Category, Logger};
use afsmc_fmi2::shared::SetRules;
use afsmc_fmi2::snapshot::Saved;
use afsmc_fmi2::state::{Func as Func2, State as State2};
use afsmc_fmi2::variables::Kind;
use afsmc_fmi2::{ContinuousModel, FmuModel};
use std::path::PathBuf;

/// fmi3Status has fmi2Status's values (0 OK .. 4 Fatal).
const OK: Status = afsmc_fmi2::ctypes::fmi2OK;
const ERROR: Status = afsmc_fmi2::ctypes::fmi2Error;
const FATAL: Status = afsmc_fmi2::ctypes::fmi2Fatal;

/// Marks a live FMI 3.0 instance (the FMI 2.0 layer's is "AFSMCFMU").
pub const MAGIC: u64 = 0x4146_534d_4346_4d33; // "AFSMCFM3"

/// The FMI 2.0 position that stands for `time` in a translated get.
const TIME_SLOT: u32 = u32::MAX;

/// An FMI 3.0 variable as gets and sets read it: its type and the FMI 2.0
/// value references of its elements.
#[derive(Clone, Copy)]
struct Slot {
    kind: Kind,
    vr2: [u32; 3],
    len: u8,
}

impl Slot {
    fn elements(&self) -> &[u32] {
        &self.vr2[..self.len as usize]
    }
}

fn type_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Real => "Float64",
        Kind::Integer => "Int32",
    }
}

/// The FMI 3.0 function that a message of the FMI 2.0 instance is about.
fn fmi3_name(f: Func2) -> &'static str {
    let g = match f {
        Func2::SetDebugLogging => Func::SetDebugLogging,
        Func2::FreeInstance => Func::FreeInstance,
        Func2::SetupExperiment | Func2::EnterInitializationMode => Func::EnterInitializationMode,
        Func2::ExitInitializationMode => Func::ExitInitializationMode,
        Func2::Terminate => Func::Terminate,
        Func2::Reset => Func::Reset,
        Func2::GetReal => Func::Get(Ty::Float64),
        Func2::GetInteger => Func::Get(Ty::Int32),
        Func2::GetBoolean => Func::Get(Ty::Boolean),
        Func2::GetString => Func::Get(Ty::String),
        Func2::SetReal => Func::Set(Ty::Float64),
        Func2::SetInteger => Func::Set(Ty::Int32),
        Func2::SetBoolean => Func::Set(Ty::Boolean),
        Func2::SetString => Func::Set(Ty::String),
        Func2::GetFMUstate => Func::GetFMUState,
        Func2::SetFMUstate => Func::SetFMUState,
        Func2::FreeFMUstate => Func::FreeFMUState,
        Func2::SerializedFMUstateSize => Func::SerializedFMUStateSize,
        Func2::SerializeFMUstate => Func::SerializeFMUState,
        Func2::DeSerializeFMUstate => Func::DeserializeFMUState,
        Func2::GetDirectionalDerivative => Func::GetDirectionalDerivative,
        Func2::GetRealOutputDerivatives => Func::GetOutputDerivatives,
        Func2::DoStep => Func::DoStep,
        Func2::EnterEventMode => Func::EnterEventMode,
        Func2::NewDiscreteStates => Func::UpdateDiscreteStates,
        Func2::EnterContinuousTimeMode => Func::EnterContinuousTimeMode,
        Func2::CompletedIntegratorStep => Func::CompletedIntegratorStep,
        Func2::SetTime => Func::SetTime,
        Func2::SetContinuousStates => Func::SetContinuousStates,
        Func2::GetEventIndicators => Func::GetEventIndicators,
        Func2::GetContinuousStates => Func::GetContinuousStates,
        Func2::GetDerivatives => Func::GetContinuousStateDerivatives,
        Func2::GetNominalsOfContinuousStates => Func::GetNominalsOfContinuousStates,
        // FMI 2.0 only; the FMI 3.0 layer never makes these calls.
        other => return other.c_name(),
    };
    g.c_name()
}

/// The FMI 3.0 state that an FMI 2.0 instance's state stands for (after
/// fmi3SetFMUState, whose saved state is the FMI 2.0 instance's).
fn state_of(core: State2) -> State {
    match core {
        State2::Instantiated => State::Instantiated,
        State2::InitializationMode => State::InitializationMode,
        State2::StepComplete
        | State2::StepInProgress
        | State2::StepFailed
        | State2::StepCanceled => State::StepMode,
        State2::Terminated | State2::Error => State::Terminated,
        State2::Fatal => State::Fatal,
        State2::EventMode => State::EventMode,
        State2::ContinuousTimeMode => State::ContinuousTimeMode,
    }
}

/// What a doStep tells the importer besides its status.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOutcome {
    pub last_successful_time: f64,
}

#[repr(C)]
pub struct Instance<M: FmuModel> {
    /// First field, at offset 0, so `ffi` can check it through a raw pointer.
    pub(crate) magic: u64,
    state: State,
    core: Box<Core<M>>,
    layout: Layout,
    /// By FMI 3.0 value reference - 1.
    slots: Vec<Slot>,
    /// The FMI 2.0 value references of the call under way; kept, so that
    /// the step loop's gets and sets allocate nothing once it has grown.
    scratch: Vec<u32>,
    /// The same for a directional derivative's unknowns.
    unknowns: Vec<u32>,
}

impl<M: FmuModel> Instance<M> {
    /// The checks of fmi3InstantiateCoSimulation that need the model: the
    /// instantiation token, and the layout of the variables.
    pub fn new(
        logger: Logger,
        token: &str,
        resource_path: Option<&str>,
        me: Option<MeHooks<M>>,
    ) -> Result<Box<Self>, String> {
        let own = memoized_identity::<M>(Identity::Token, || {
            xml::instantiation_token(&M::info(), &M::table())
        });
        if token != own {
            return Err(format!(
                "instantiationToken {token:?} does not match this {} binary's {own:?}: the \
                 modelDescription.xml and the library are from different builds",
                M::info().model_identifier
            ));
        }
        // FMI 3.0's resourcePath is a path (2_3), not FMI 2.0's URI; the
        // FMUs read no resources, so it is only kept.
        let resource_dir = resource_path.map(PathBuf::from);
        if me.is_some() && M::info().model_exchange.is_none() {
            return Err(format!(
                "{} is Co-Simulation only (no <ModelExchange> in its modelDescription.xml)",
                M::info().model_identifier
            ));
        }
        let core = Core::<M>::open_checked(logger, resource_dir, fmi3_name, SetRules::Fmi3, me);
        let layout = Layout::of(core.table()).map_err(|e| format!("variable table: {e}"))?;
        let slots = layout
            .vars
            .iter()
            .map(|v| {
                let mut vr2 = [0; 3];
                for (d, &s) in vr2.iter_mut().zip(&v.vr2) {
                    *d = s as u32;
                }
                Slot {
                    kind: layout.row(core.table(), v).kind,
                    vr2,
                    len: v.vr2.len() as u8,
                }
            })
            .collect();
        Ok(Box::new(Instance {
            magic: MAGIC,
            state: State::Instantiated,
            core,
            layout,
            slots,
            scratch: Vec::with_capacity(64),
            unknowns: Vec::with_capacity(64),
        }))
    }

    pub fn state(&self) -> State {
        self.state
    }

    /// Moves to the state `status` leads to and returns it.
    fn settle(&mut self, status: Status) -> Status {
        match status {
            ERROR => self.state = self.state.after_error(),
            FATAL => self.state = State::Fatal,
            _ => {}
        }
        status
    }

    /// Logs `msg` under the category of `status` and returns it, moving to
    /// Terminated (fmi3Error) or fatal (fmi3Fatal).
    pub fn fail(&mut self, status: Status, msg: impl FnOnce() -> String) -> Status {
        self.core
            .logger
            .log(status, Category::for_status(status), msg);
        self.settle(status)
    }

    /// The one state-machine check of every entry point, driven by the
    /// function being called (the FMI 2.0 layer's mechanism, with FMI
    /// 3.0's table).
    #[inline]
    pub(crate) fn gate(&mut self, f: Func) -> Result<(), Status> {
        if let Some(own) = f.interface().filter(|&i| i != self.core.interface) {
            return Err(self.fail(ERROR, || {
                format!(
                    "{} belongs to {}; this instance was made by {}",
                    f.c_name(),
                    match own {
                        Interface::ModelExchange => "Model Exchange",
                        Interface::CoSimulation => "Co-Simulation",
                    },
                    match own {
                        Interface::ModelExchange => "fmi3InstantiateCoSimulation",
                        Interface::CoSimulation => "fmi3InstantiateModelExchange",
                    }
                )
            }));
        }
        if f.allows(self.state) {
            Ok(())
        } else {
            let s = self.state;
            Err(self.fail(ERROR, || {
                format!(
                    "{} is not allowed in state {} (FMI 3.0, 2_3 state machine)",
                    f.c_name(),
                    s.name()
                )
            }))
        }
    }

    /// A call this FMU does not provide (its capability flag is false, or
    /// its interface is absent).
    pub fn unsupported(&mut self, f: Func, why: &str) -> Status {
        self.fail(ERROR, || format!("{} is not supported: {why}", f.c_name()))
    }

    pub fn panicked(&mut self, f: &str, what: &str) -> Status {
        let (f, what) = (f.to_owned(), what.to_owned());
        self.fail(FATAL, || {
            format!("{f}: internal error (panic: {what}); the instance is unusable")
        })
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        let s = self.core.set_debug_logging(on, categories);
        self.settle(s)
    }

    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        let s = self.core.setup_experiment(tolerance, start, stop);
        if s != OK {
            return self.settle(s);
        }
        let s = self.core.enter_initialization_mode();
        if s == OK {
            self.state = State::InitializationMode;
        }
        self.settle(s)
    }

    /// Co-Simulation without event mode (`hasEventMode="false"`) ends
    /// initialization in Step Mode (4_2), Model Exchange in Event Mode
    /// (2_3).
    pub fn exit_initialization_mode(&mut self) -> Status {
        let s = self.core.exit_initialization_mode();
        if s == OK {
            self.state = match self.core.interface {
                Interface::CoSimulation => State::StepMode,
                Interface::ModelExchange => State::EventMode,
            };
        }
        self.settle(s)
    }

    /// The interface this instance was made for.
    pub fn interface(&self) -> Interface {
        self.core.interface
    }

    // Model Exchange (3_2), each the FMI 2.0 call of the same meaning.

    pub fn enter_event_mode(&mut self) -> Status {
        let s = self.core.enter_event_mode();
        if s == OK {
            self.state = State::EventMode;
        }
        self.settle(s)
    }

    pub fn enter_continuous_time_mode(&mut self) -> Status {
        let s = self.core.enter_continuous_time_mode();
        if s == OK {
            self.state = State::ContinuousTimeMode;
        }
        self.settle(s)
    }

    pub fn completed_integrator_step(&mut self) -> (bool, bool) {
        self.core.completed_integrator_step()
    }

    pub fn set_time(&mut self, t: f64) -> Status {
        let s = self.core.set_time(t);
        self.settle(s)
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        let s = self.core.set_continuous_states(x);
        self.settle(s)
    }

    pub fn get_continuous_state_derivatives(&mut self, out: &mut [f64]) -> Status {
        let s = self.core.get_derivatives(out);
        self.settle(s)
    }

    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Status {
        let s = self.core.get_continuous_states(out);
        self.settle(s)
    }

    pub fn number_of_continuous_states(&self) -> usize {
        self.core.number_of_continuous_states()
    }

    pub fn terminate(&mut self) -> Status {
        let s = self.core.terminate();
        if s == OK {
            self.state = State::Terminated;
        }
        self.settle(s)
    }

    pub fn reset(&mut self) -> Status {
        let s = self.core.reset();
        if s == OK {
            self.state = State::Instantiated;
        }
        self.settle(s)
    }

    /// fmi3DoStep: never an early return, an event or a request to stop; on
    /// failure the last successful time is the step's start.
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> (Status, StepOutcome) {
        let s = self.core.do_step(t, h, no_set_prior);
        let s = self.settle(s);
        (
            s,
            StepOutcome {
                last_successful_time: self.core.time(),
            },
        )
    }

    /// Translates `vrs` into `scratch` (FMI 2.0 value references, `time` as
    /// [`TIME_SLOT`]), checking every reference, its type and `n_values`
    /// before anything is read or written.
    fn translate(
        &mut self,
        f: Func,
        kind: Kind,
        vrs: &[u32],
        n_values: usize,
    ) -> Result<(), Status> {
        self.scratch.clear();
        for &vr in vrs {
            if vr == TIME_VR && kind == Kind::Real {
                self.scratch.push(TIME_SLOT);
                continue;
            }
            match (vr as usize).checked_sub(1).and_then(|k| self.slots.get(k)) {
                Some(slot) if slot.kind == kind => self.scratch.extend_from_slice(slot.elements()),
                Some(slot) => {
                    let (want, have) = (type_name(kind), type_name(slot.kind));
                    let name = self
                        .layout
                        .get(vr)
                        .map_or("?", |v| v.name.as_str())
                        .to_owned();
                    return Err(self.fail(ERROR, || {
                        format!(
                            "{}: value reference {vr} is {name} ({have}), not a {want} variable",
                            f.c_name()
                        )
                    }));
                }
                None => return Err(self.unknown_vr(f, vr)),
            }
        }
        if self.scratch.len() != n_values {
            let (n, m) = (self.scratch.len(), vrs.len());
            return Err(self.fail(ERROR, || {
                format!(
                    "{}: nValues = {n_values}, but the {m} value references hold {n} values",
                    f.c_name()
                )
            }));
        }
        Ok(())
    }

    fn unknown_vr(&mut self, f: Func, vr: u32) -> Status {
        self.fail(ERROR, || {
            format!("{}: unknown value reference {vr}", f.c_name())
        })
    }

    /// fmi3GetFloat64 and fmi3GetInt32 (`time` is a Float64 only).
    fn get<T: Copy>(
        &mut self,
        f: Func,
        kind: Kind,
        vrs: &[u32],
        out: &mut [T],
        time: impl Fn(f64) -> T,
        get2: fn(&mut Core<M>, &[u32], &mut [T]) -> Status,
    ) -> Status {
        if let Err(s) = self.translate(f, kind, vrs, out.len()) {
            return s;
        }
        let Self { core, scratch, .. } = self;
        // One FMI 2.0 get per run of elements between `time`s: one call in
        // the step loop, where time is not asked for.
        let mut at = 0;
        let mut status = OK;
        for run in scratch.split(|&vr| vr == TIME_SLOT) {
            if !run.is_empty() {
                status = status.max(get2(core, run, &mut out[at..at + run.len()]));
            }
            at += run.len();
            if at < out.len() {
                out[at] = time(core.time());
                at += 1;
            }
        }
        self.settle(status)
    }

    pub fn get_float64(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        self.get(
            Func::Get(Ty::Float64),
            Kind::Real,
            vrs,
            out,
            |t| t,
            Core::get_real,
        )
    }

    pub fn get_int32(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        self.get(
            Func::Get(Ty::Int32),
            Kind::Integer,
            vrs,
            out,
            |_| 0,
            Core::get_integer,
        )
    }

    /// fmi3SetFloat64 and fmi3SetInt32: one FMI 2.0 set, all-or-nothing.
    fn set<T: Copy>(
        &mut self,
        f: Func,
        kind: Kind,
        vrs: &[u32],
        vals: &[T],
        set2: fn(&mut Core<M>, &[u32], &[T]) -> Status,
    ) -> Status {
        if let Err(s) = self.translate(f, kind, vrs, vals.len()) {
            return s;
        }
        if self.scratch.contains(&TIME_SLOT) {
            return self.fail(ERROR, || {
                format!(
                    "{}: time (value reference {TIME_VR}) is the independent variable; it cannot be set",
                    f.c_name()
                )
            });
        }
        let Self { core, scratch, .. } = self;
        let s = set2(core, scratch, vals);
        self.settle(s)
    }

    pub fn set_float64(&mut self, vrs: &[u32], vals: &[f64]) -> Status {
        self.set(
            Func::Set(Ty::Float64),
            Kind::Real,
            vrs,
            vals,
            Core::set_real,
        )
    }

    pub fn set_int32(&mut self, vrs: &[u32], vals: &[i32]) -> Status {
        self.set(
            Func::Set(Ty::Int32),
            Kind::Integer,
            vrs,
            vals,
            Core::set_integer,
        )
    }

    /// A get or set of a type these FMUs have no variable of: fine when
    /// empty, else the first reference is refused, saying what it is.
    pub fn no_variables_of(&mut self, f: Func, ty: Ty, vrs: &[u32]) -> Status {
        let Some(&vr) = vrs.first() else {
            return OK;
        };
        let known = if vr == TIME_VR {
            Some(("time".to_owned(), "Float64"))
        } else {
            (vr as usize)
                .checked_sub(1)
                .and_then(|k| self.slots.get(k))
                .map(|s| {
                    (
                        self.layout.vars[vr as usize - 1].name.clone(),
                        type_name(s.kind),
                    )
                })
        };
        match known {
            Some((name, have)) => self.fail(ERROR, || {
                format!(
                    "{}: value reference {vr} is {name} ({have}); this FMU has no {ty:?} variables",
                    f.c_name()
                )
            }),
            None => self.unknown_vr(f, vr),
        }
    }

    pub fn get_fmu_state(&mut self) -> Result<Saved, Status> {
        self.core.get_fmu_state()
    }

    /// fmi3SetFMUState: the state machine goes where the saved state was
    /// (Instantiated, Initialization Mode, Step Mode or Terminated).
    pub fn set_fmu_state(&mut self, saved: &Saved) -> Status {
        let s = self.core.set_fmu_state(saved);
        if s == OK {
            self.state = state_of(self.core.state);
        }
        self.settle(s)
    }

    pub fn serialized_size(&mut self, saved: &Saved) -> Result<usize, Status> {
        self.core.serialized_size(saved)
    }

    pub fn serialize(&mut self, saved: &Saved, out: &mut [u8]) -> Status {
        let s = self.core.serialize(saved, out);
        self.settle(s)
    }

    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<Box<Saved>, Status> {
        self.core.deserialize(bytes).map_err(|s| self.settle(s))
    }
}

impl<M: ContinuousModel> Instance<M> {
    /// fmi3UpdateDiscreteStates: fmi2NewDiscreteStates' answer.
    pub fn update_discrete_states(&mut self) -> Result<afsmc_fmi2::instance::EventInfo, Status> {
        match self.core.new_discrete_states() {
            Ok(e) => Ok(e),
            Err(s) => Err(self.settle(s)),
        }
    }

    pub fn get_event_indicators(&mut self, out: &mut [f64]) -> Status {
        let s = self.core.get_event_indicators(out);
        self.settle(s)
    }

    pub fn get_nominals(&mut self, out: &mut [f64]) -> Status {
        let s = self.core.get_nominals(out);
        self.settle(s)
    }

    pub fn number_of_event_indicators(&self) -> usize {
        self.core.number_of_event_indicators()
    }

    /// fmi3GetDirectionalDerivative: the FMI 3.0 value references (whole
    /// arrays) translated into their elements, then the FMI 2.0 call; the
    /// seed and sensitivity lengths must be the knowns' and unknowns'
    /// element counts (2_2 "Getting Partial Derivatives").
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Status {
        let f = Func::GetDirectionalDerivative;
        if let Err(s) = self.translate(f, Kind::Real, unknowns, sensitivity.len()) {
            return s;
        }
        std::mem::swap(&mut self.scratch, &mut self.unknowns);
        if let Err(s) = self.translate(f, Kind::Real, knowns, seed.len()) {
            return s;
        }
        if self.scratch.contains(&TIME_SLOT) || self.unknowns.contains(&TIME_SLOT) {
            return self.fail(ERROR, || {
                format!(
                    "{}: time (value reference {TIME_VR}) is neither a known nor an unknown of \
                     a partial derivative here",
                    f.c_name()
                )
            });
        }
        let Self {
            core,
            scratch,
            unknowns: unknown2,
            ..
        } = self;
        let s = core.get_directional_derivative(unknown2, scratch, seed, sensitivity);
        self.settle(s)
    }
}
