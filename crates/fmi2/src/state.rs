//! The state machines of FMI 2.0 Co-Simulation (4_2, "State Machine of
//! Calling Sequence from Master to Slave") and Model Exchange (3_2, "State
//! Machine of Calling Sequence") as one table: for every function, the set
//! of states in which a call is allowed, and the interface it belongs to.
//! The two machines share Instantiated, Initialization Mode, terminated,
//! error and fatal, and agree on them for every common function; the other
//! states are one interface's own (stepComplete .. stepCanceled for
//! Co-Simulation, Event Mode and Continuous-Time Mode for Model Exchange),
//! so one mask per function holds both tables. Each entry point checks it
//! once, before anything else.
//!
//! The per-variable conditions of the table for sets (its numbers 1, 3, 6)
//! are checked by the set functions themselves (see `instance.rs`); gets
//! answer for every variable in the states the table allows (docs/fmi.md
//! says why condition 2 is not enforced: libcosim reads every variable in
//! Initialization Mode).

/// The states of the co-simulation slave. `StepInProgress` and
/// `StepCanceled` are unreachable here (doStep is synchronous and never
/// returns fmi2Pending) and `StepFailed` too (doStep never answers
/// fmi2Discard); they are kept so that the table is the standard's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    Instantiated = 0,
    InitializationMode = 1,
    StepComplete = 2,
    StepInProgress = 3,
    StepFailed = 4,
    StepCanceled = 5,
    Terminated = 6,
    Error = 7,
    Fatal = 8,
    /// Model Exchange only (3_2).
    EventMode = 9,
    /// Model Exchange only (3_2).
    ContinuousTimeMode = 10,
}

/// The interface an instance was instantiated for (fmi2Instantiate's
/// `fmuType`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

impl Interface {
    /// The name of `fmuType` as the standard spells it.
    pub fn name(self) -> &'static str {
        match self {
            Interface::ModelExchange => "fmi2ModelExchange",
            Interface::CoSimulation => "fmi2CoSimulation",
        }
    }
}

impl State {
    pub const ALL: [State; 11] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
        State::EventMode,
        State::ContinuousTimeMode,
    ];
    pub fn from_u8(v: u8) -> Option<State> {
        State::ALL.get(v as usize).copied()
    }
    #[inline]
    const fn bit(self) -> u16 {
        1 << self as u8
    }
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "Initialization Mode",
            State::StepComplete => "stepComplete",
            State::StepInProgress => "stepInProgress",
            State::StepFailed => "stepFailed",
            State::StepCanceled => "stepCanceled",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
            State::EventMode => "Event Mode",
            State::ContinuousTimeMode => "Continuous-Time Mode",
        }
    }
}

/// Every function that takes an instance (fmi2GetTypesPlatform,
/// fmi2GetVersion and fmi2Instantiate take none and are always allowed).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetEventIndicators,
    GetContinuousStates,
    GetDerivatives,
    GetNominalsOfContinuousStates,
}

const fn mask(states: &[State]) -> u16 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i].bit();
        i += 1;
    }
    m
}

use State::*;

// Columns of the standard's table, in its order.
// The Model Exchange states of 3_2's columns.
const ME_RUNNING: u16 = mask(&[EventMode, ContinuousTimeMode]);
const ALL_BUT_START: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]) | ME_RUNNING;
const FREE_RESET: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]) | ME_RUNNING;
const GETS: u16 = mask(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]) | ME_RUNNING;
// Sets in Event Mode (3_2's condition 4) and Continuous-Time Mode (5):
// the per-variable rules are shared::settable_in's.
const SETS: u16 = mask(&[Instantiated, InitializationMode, StepComplete]) | ME_RUNNING;
const SETS_NOT_REAL: u16 = mask(&[Instantiated, InitializationMode, StepComplete, EventMode]);
const GET_STATE: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]) | ME_RUNNING;
// fmi2GetEventIndicators, ...: Initialization, Event and Continuous-Time
// Mode, terminated, error (3_2).
const ME_GETS: u16 = mask(&[InitializationMode, Terminated, Error]) | ME_RUNNING;
const STATUS: u16 = mask(&[StepComplete, StepInProgress, StepFailed, Terminated]);

impl Func {
    /// The bit set of states in which the standard allows the call.
    #[inline]
    pub const fn allowed(self) -> u16 {
        match self {
            Func::SetDebugLogging => ALL_BUT_START,
            Func::FreeInstance | Func::Reset => FREE_RESET,
            Func::SetupExperiment | Func::EnterInitializationMode => mask(&[Instantiated]),
            Func::ExitInitializationMode => mask(&[InitializationMode]),
            Func::Terminate => mask(&[StepComplete, StepFailed]) | ME_RUNNING,
            Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => GETS,
            Func::SetReal => SETS,
            Func::SetInteger | Func::SetBoolean | Func::SetString => SETS_NOT_REAL,
            Func::GetFMUstate => GET_STATE,
            Func::SetFMUstate
            | Func::FreeFMUstate
            | Func::SerializedFMUstateSize
            | Func::SerializeFMUstate
            | Func::DeSerializeFMUstate => FREE_RESET,
            Func::GetDirectionalDerivative => GETS,
            Func::SetRealInputDerivatives => {
                mask(&[Instantiated, InitializationMode, StepComplete])
            }
            Func::GetRealOutputDerivatives => {
                mask(&[StepComplete, StepFailed, StepCanceled, Terminated, Error])
            }
            Func::DoStep => mask(&[StepComplete]),
            Func::CancelStep => mask(&[StepInProgress]),
            Func::GetStatus
            | Func::GetRealStatus
            | Func::GetIntegerStatus
            | Func::GetBooleanStatus
            | Func::GetStringStatus => STATUS,
            Func::EnterEventMode => ME_RUNNING,
            Func::NewDiscreteStates | Func::EnterContinuousTimeMode => mask(&[EventMode]),
            Func::CompletedIntegratorStep | Func::SetContinuousStates => {
                mask(&[ContinuousTimeMode])
            }
            // Event Mode too: 3_2's condition 8 keeps it for pure
            // discrete-time FMUs, but the Reference FMUs accept it there and
            // importers call it at event instants (docs/fmi.md, "Model
            // Exchange"); time still cannot go back before the last event.
            Func::SetTime => ME_RUNNING,
            Func::GetEventIndicators | Func::GetContinuousStates | Func::GetDerivatives => ME_GETS,
            Func::GetNominalsOfContinuousStates => mask(&[Instantiated]) | ME_GETS,
        }
    }

    /// The interface a function belongs to; `None` for the common API
    /// (2_1), which both have.
    pub const fn interface(self) -> Option<Interface> {
        match self {
            Func::SetRealInputDerivatives
            | Func::GetRealOutputDerivatives
            | Func::DoStep
            | Func::CancelStep
            | Func::GetStatus
            | Func::GetRealStatus
            | Func::GetIntegerStatus
            | Func::GetBooleanStatus
            | Func::GetStringStatus => Some(Interface::CoSimulation),
            Func::EnterEventMode
            | Func::NewDiscreteStates
            | Func::EnterContinuousTimeMode
            | Func::CompletedIntegratorStep
            | Func::SetTime
            | Func::SetContinuousStates
            | Func::GetEventIndicators
            | Func::GetContinuousStates
            | Func::GetDerivatives
            | Func::GetNominalsOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }

    #[inline]
    pub const fn allows(self, s: State) -> bool {
        self.allowed() & s.bit() != 0
    }

    pub fn c_name(self) -> &'static str {
        match self {
            Func::SetDebugLogging => "fmi2SetDebugLogging",
            Func::FreeInstance => "fmi2FreeInstance",
            Func::SetupExperiment => "fmi2SetupExperiment",
            Func::EnterInitializationMode => "fmi2EnterInitializationMode",
            Func::ExitInitializationMode => "fmi2ExitInitializationMode",
            Func::Terminate => "fmi2Terminate",
            Func::Reset => "fmi2Reset",
            Func::GetReal => "fmi2GetReal",
            Func::GetInteger => "fmi2GetInteger",
            Func::GetBoolean => "fmi2GetBoolean",
            Func::GetString => "fmi2GetString",
            Func::SetReal => "fmi2SetReal",
            Func::SetInteger => "fmi2SetInteger",
            Func::SetBoolean => "fmi2SetBoolean",
            Func::SetString => "fmi2SetString",
            Func::GetFMUstate => "fmi2GetFMUstate",
            Func::SetFMUstate => "fmi2SetFMUstate",
            Func::FreeFMUstate => "fmi2FreeFMUstate",
            Func::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Func::SerializeFMUstate => "fmi2SerializeFMUstate",
            Func::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Func::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Func::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Func::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Func::DoStep => "fmi2DoStep",
            Func::CancelStep => "fmi2CancelStep",
            Func::GetStatus => "fmi2GetStatus",
            Func::GetRealStatus => "fmi2GetRealStatus",
            Func::GetIntegerStatus => "fmi2GetIntegerStatus",
            Func::GetBooleanStatus => "fmi2GetBooleanStatus",
            Func::GetStringStatus => "fmi2GetStringStatus",
            Func::EnterEventMode => "fmi2EnterEventMode",
            Func::NewDiscreteStates => "fmi2NewDiscreteStates",
            Func::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Func::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Func::SetTime => "fmi2SetTime",
            Func::SetContinuousStates => "fmi2SetContinuousStates",
            Func::GetEventIndicators => "fmi2GetEventIndicators",
            Func::GetContinuousStates => "fmi2GetContinuousStates",
            Func::GetDerivatives => "fmi2GetDerivatives",
            Func::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

    pub const ALL: [Func; 41] = [
        Func::SetDebugLogging,
        Func::FreeInstance,
        Func::SetupExperiment,
        Func::EnterInitializationMode,
        Func::ExitInitializationMode,
        Func::Terminate,
        Func::Reset,
        Func::GetReal,
        Func::GetInteger,
        Func::GetBoolean,
        Func::GetString,
        Func::SetReal,
        Func::SetInteger,
        Func::SetBoolean,
        Func::SetString,
        Func::GetFMUstate,
        Func::SetFMUstate,
        Func::FreeFMUstate,
        Func::SerializedFMUstateSize,
        Func::SerializeFMUstate,
        Func::DeSerializeFMUstate,
        Func::GetDirectionalDerivative,
        Func::SetRealInputDerivatives,
        Func::GetRealOutputDerivatives,
        Func::DoStep,
        Func::CancelStep,
        Func::GetStatus,
        Func::GetRealStatus,
        Func::GetIntegerStatus,
        Func::GetBooleanStatus,
        Func::GetStringStatus,
        Func::EnterEventMode,
        Func::NewDiscreteStates,
        Func::EnterContinuousTimeMode,
        Func::CompletedIntegratorStep,
        Func::SetTime,
        Func::SetContinuousStates,
        Func::GetEventIndicators,
        Func::GetContinuousStates,
        Func::GetDerivatives,
        Func::GetNominalsOfContinuousStates,
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The standards' tables (4_2 for Co-Simulation, 3_2 for Model
    /// Exchange) transcribed as rows of x/blank (numbers count as allowed:
    /// their conditions are per variable, 3_2's condition 8 included),
    /// columns instantiated .. fatal of 4_2, then Event Mode and
    /// Continuous-Time Mode of 3_2. Kept independent of the masks above so
    /// that a typo in either shows.
    const SPEC: &[(&str, &str)] = &[
        ("fmi2SetDebugLogging", "xxxxxxxx.xx"),
        ("fmi2FreeInstance", "xxx.xxxx.xx"),
        ("fmi2SetupExperiment", "x.........."),
        ("fmi2EnterInitializationMode", "x.........."),
        ("fmi2ExitInitializationMode", ".x........."),
        ("fmi2Terminate", "..x.x....xx"),
        ("fmi2Reset", "xxx.xxxx.xx"),
        ("fmi2GetReal", ".xx.xxxx.xx"),
        ("fmi2GetInteger", ".xx.xxxx.xx"),
        ("fmi2GetBoolean", ".xx.xxxx.xx"),
        ("fmi2GetString", ".xx.xxxx.xx"),
        ("fmi2SetReal", "xxx......xx"),
        ("fmi2SetInteger", "xxx......x."),
        ("fmi2SetBoolean", "xxx......x."),
        ("fmi2SetString", "xxx......x."),
        ("fmi2GetFMUstate", "xxx.xxxx.xx"),
        ("fmi2SetFMUstate", "xxx.xxxx.xx"),
        ("fmi2FreeFMUstate", "xxx.xxxx.xx"),
        ("fmi2SerializedFMUstateSize", "xxx.xxxx.xx"),
        ("fmi2SerializeFMUstate", "xxx.xxxx.xx"),
        ("fmi2DeSerializeFMUstate", "xxx.xxxx.xx"),
        ("fmi2GetDirectionalDerivative", ".xx.xxxx.xx"),
        ("fmi2SetRealInputDerivatives", "xxx........"),
        ("fmi2GetRealOutputDerivatives", "..x.xxxx..."),
        ("fmi2DoStep", "..x........"),
        ("fmi2CancelStep", "...x......."),
        ("fmi2GetStatus", "..xxx.x...."),
        ("fmi2GetRealStatus", "..xxx.x...."),
        ("fmi2GetIntegerStatus", "..xxx.x...."),
        ("fmi2GetBooleanStatus", "..xxx.x...."),
        ("fmi2GetStringStatus", "..xxx.x...."),
        ("fmi2EnterEventMode", ".........xx"),
        ("fmi2NewDiscreteStates", ".........x."),
        ("fmi2EnterContinuousTimeMode", ".........x."),
        ("fmi2CompletedIntegratorStep", "..........x"),
        // Condition 8 counted as allowed: see `Func::allowed`.
        ("fmi2SetTime", ".........xx"),
        ("fmi2SetContinuousStates", "..........x"),
        ("fmi2GetEventIndicators", ".x....xx.xx"),
        ("fmi2GetContinuousStates", ".x....xx.xx"),
        ("fmi2GetDerivatives", ".x....xx.xx"),
        ("fmi2GetNominalsOfContinuousStates", "xx....xx.xx"),
    ];

    #[test]
    fn masks_match_the_standards_table() {
        assert_eq!(SPEC.len(), Func::ALL.len());
        for f in Func::ALL {
            let row = SPEC
                .iter()
                .find(|(n, _)| *n == f.c_name())
                .unwrap_or_else(|| panic!("{}", f.c_name()))
                .1;
            for (s, c) in State::ALL.iter().zip(row.chars()) {
                assert_eq!(f.allows(*s), c == 'x', "{} in {}", f.c_name(), s.name());
            }
        }
    }

    /// A function of one interface is allowed in no state that only the
    /// other interface reaches.
    #[test]
    fn interfaces_keep_to_their_states() {
        let cs_only = [
            State::StepComplete,
            State::StepInProgress,
            State::StepFailed,
            State::StepCanceled,
        ];
        let me_only = [State::EventMode, State::ContinuousTimeMode];
        for f in Func::ALL {
            match f.interface() {
                Some(Interface::ModelExchange) => {
                    assert!(cs_only.iter().all(|&s| !f.allows(s)), "{}", f.c_name())
                }
                Some(Interface::CoSimulation) => {
                    assert!(me_only.iter().all(|&s| !f.allows(s)), "{}", f.c_name())
                }
                None => {}
            }
        }
    }

    #[test]
    fn nothing_is_allowed_in_fatal() {
        assert!(Func::ALL.iter().all(|f| !f.allows(State::Fatal)));
    }
}
