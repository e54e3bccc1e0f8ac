//! The co-simulation state machine of FMI 2.0 (4_2, "State Machine of
//! Calling Sequence from Master to Slave") as one table: for every function,
//! the set of states in which a call is allowed. Each entry point checks it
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
}

impl State {
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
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
const ALL_BUT_START: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const FREE_RESET: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const GETS: u16 = mask(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const SETS: u16 = mask(&[Instantiated, InitializationMode, StepComplete]);
const GET_STATE: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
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
            Func::Terminate => mask(&[StepComplete, StepFailed]),
            Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => GETS,
            Func::SetReal | Func::SetInteger | Func::SetBoolean | Func::SetString => SETS,
            Func::GetFMUstate => GET_STATE,
            Func::SetFMUstate
            | Func::FreeFMUstate
            | Func::SerializedFMUstateSize
            | Func::SerializeFMUstate
            | Func::DeSerializeFMUstate => FREE_RESET,
            Func::GetDirectionalDerivative => GETS,
            Func::SetRealInputDerivatives => SETS,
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
        }
    }

    pub const ALL: [Func; 31] = [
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
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The standard's table transcribed as rows of x/blank (numbers count as
    /// allowed: their conditions are per variable), columns instantiated ..
    /// fatal. Kept independent of the masks above so that a typo in either
    /// shows.
    const SPEC: &[(&str, &str)] = &[
        ("fmi2SetDebugLogging", "xxxxxxxx."),
        ("fmi2FreeInstance", "xxx.xxxx."),
        ("fmi2SetupExperiment", "x........"),
        ("fmi2EnterInitializationMode", "x........"),
        ("fmi2ExitInitializationMode", ".x......."),
        ("fmi2Terminate", "..x.x...."),
        ("fmi2Reset", "xxx.xxxx."),
        ("fmi2GetReal", ".xx.xxxx."),
        ("fmi2GetInteger", ".xx.xxxx."),
        ("fmi2GetBoolean", ".xx.xxxx."),
        ("fmi2GetString", ".xx.xxxx."),
        ("fmi2SetReal", "xxx......"),
        ("fmi2SetInteger", "xxx......"),
        ("fmi2SetBoolean", "xxx......"),
        ("fmi2SetString", "xxx......"),
        ("fmi2GetFMUstate", "xxx.xxxx."),
        ("fmi2SetFMUstate", "xxx.xxxx."),
        ("fmi2FreeFMUstate", "xxx.xxxx."),
        ("fmi2SerializedFMUstateSize", "xxx.xxxx."),
        ("fmi2SerializeFMUstate", "xxx.xxxx."),
        ("fmi2DeSerializeFMUstate", "xxx.xxxx."),
        ("fmi2GetDirectionalDerivative", ".xx.xxxx."),
        ("fmi2SetRealInputDerivatives", "xxx......"),
        ("fmi2GetRealOutputDerivatives", "..x.xxxx."),
        ("fmi2DoStep", "..x......"),
        ("fmi2CancelStep", "...x....."),
        ("fmi2GetStatus", "..xxx.x.."),
        ("fmi2GetRealStatus", "..xxx.x.."),
        ("fmi2GetIntegerStatus", "..xxx.x.."),
        ("fmi2GetBooleanStatus", "..xxx.x.."),
        ("fmi2GetStringStatus", "..xxx.x.."),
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

    #[test]
    fn nothing_is_allowed_in_fatal() {
        assert!(Func::ALL.iter().all(|f| !f.allows(State::Fatal)));
    }
}
