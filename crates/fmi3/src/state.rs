//! The state machine of an FMI 3.0 Co-Simulation FMU (3.0.2, 2_3 "State
//! Machine and Semantics" and 4_2 "Step Mode", "Intermediate Update Mode")
//! as one table: for every function that takes an instance, the set of
//! states in which a call is allowed, one bit mask each. The C boundary
//! checks it once per call, before the call's own code (the FMI 2.0 layer's
//! `Instance::gate`, as Reference-FMUs' `BEGIN_FUNCTION`).
//!
//! FMI 3.0 has no error state: "if any function called in super state FMU
//! State Settable returns fmi3Error, the FMU enters state Terminated" (2_3),
//! from where fmi3Reset, fmi3SetFMUState and fmi3FreeInstance lead on.
//! fmi3Fatal leaves the super state; nothing is allowed in `Fatal` (the
//! instance can still be freed: freeing is the only safe reading, as in the
//! FMI 2.0 layer).
//!
//! What is in the table and what is not:
//! - the functions of the common API and of Co-Simulation (4_2) that
//!   take an instance;
//! - not the Model Exchange and Scheduled Execution functions: these
//!   interfaces are declared absent (no `<ModelExchange>` or
//!   `<ScheduledExecution>` element), and their functions refuse every call
//!   before any state check;
//! - not the clock, interval and shift functions (`fmi3GetClock`, ...,
//!   `fmi3SetShiftFraction`) nor the per-element dependency queries: these
//!   FMUs declare no clock and `providesPerElementDependencies="false"`;
//!   they refuse every call the same way.
//!
//! `ConfigurationMode`, `ReconfigurationMode` (no structural parameter),
//! `EventMode` (`hasEventMode="false"`) and `IntermediateUpdateMode`
//! (`providesIntermediateUpdate="false"`) are unreachable here; they are
//! kept so that the table is the standard's.

pub use afsmc_fmi2::state::Interface;

/// The states of an instance, Co-Simulation and Model Exchange.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    Instantiated = 0,
    ConfigurationMode = 1,
    InitializationMode = 2,
    EventMode = 3,
    StepMode = 4,
    IntermediateUpdateMode = 5,
    ReconfigurationMode = 6,
    Terminated = 7,
    Fatal = 8,
    /// Model Exchange only (3_2).
    ContinuousTimeMode = 9,
}

impl State {
    pub const ALL: [State; 10] = [
        State::Instantiated,
        State::ConfigurationMode,
        State::InitializationMode,
        State::EventMode,
        State::StepMode,
        State::IntermediateUpdateMode,
        State::ReconfigurationMode,
        State::Terminated,
        State::Fatal,
        State::ContinuousTimeMode,
    ];
    #[inline]
    const fn bit(self) -> u16 {
        1 << self as u8
    }
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::ConfigurationMode => "Configuration Mode",
            State::InitializationMode => "Initialization Mode",
            State::EventMode => "Event Mode",
            State::StepMode => "Step Mode",
            State::IntermediateUpdateMode => "Intermediate Update Mode",
            State::ReconfigurationMode => "Reconfiguration Mode",
            State::Terminated => "Terminated",
            State::Fatal => "fatal",
            State::ContinuousTimeMode => "Continuous-Time Mode",
        }
    }
    /// The state an instance enters when a call in `self` returns
    /// fmi3Error (2_3, super state FMU State Settable).
    pub fn after_error(self) -> State {
        match self {
            State::Fatal => State::Fatal,
            _ => State::Terminated,
        }
    }
}

/// The variable types of `fmi3Get{VariableType}` / `fmi3Set{VariableType}`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ty {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
}

impl Ty {
    pub const ALL: [Ty; 13] = [
        Ty::Float32,
        Ty::Float64,
        Ty::Int8,
        Ty::UInt8,
        Ty::Int16,
        Ty::UInt16,
        Ty::Int32,
        Ty::UInt32,
        Ty::Int64,
        Ty::UInt64,
        Ty::Boolean,
        Ty::String,
        Ty::Binary,
    ];
    const GET: [&'static str; 13] = [
        "fmi3GetFloat32",
        "fmi3GetFloat64",
        "fmi3GetInt8",
        "fmi3GetUInt8",
        "fmi3GetInt16",
        "fmi3GetUInt16",
        "fmi3GetInt32",
        "fmi3GetUInt32",
        "fmi3GetInt64",
        "fmi3GetUInt64",
        "fmi3GetBoolean",
        "fmi3GetString",
        "fmi3GetBinary",
    ];
    const SET: [&'static str; 13] = [
        "fmi3SetFloat32",
        "fmi3SetFloat64",
        "fmi3SetInt8",
        "fmi3SetUInt8",
        "fmi3SetInt16",
        "fmi3SetUInt16",
        "fmi3SetInt32",
        "fmi3SetUInt32",
        "fmi3SetInt64",
        "fmi3SetUInt64",
        "fmi3SetBoolean",
        "fmi3SetString",
        "fmi3SetBinary",
    ];
}

/// Every function of the common and Co-Simulation API that takes an
/// instance and is checked against the table (see the module docs for
/// those that refuse before it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    SetDebugLogging,
    FreeInstance,
    Reset,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterConfigurationMode,
    ExitConfigurationMode,
    EnterEventMode,
    Terminate,
    Get(Ty),
    Set(Ty),
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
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

/// Super state FMU State Settable: every state of a live instance.
const SETTABLE: u16 = mask(&[
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    EventMode,
    StepMode,
    IntermediateUpdateMode,
    ReconfigurationMode,
    Terminated,
    ContinuousTimeMode,
]);
/// Super state Initialized: Event Mode, Step Mode (Co-Simulation) and
/// Continuous-Time Mode (Model Exchange); Intermediate Update Mode and
/// Reconfiguration Mode are entered from Step Mode and return to it.
const INITIALIZED: u16 = mask(&[EventMode, StepMode, ContinuousTimeMode]);
/// The Model Exchange reads of 2_3 and 3_2: derivatives, event
/// indicators and states in Initialization, Event and Continuous-Time
/// Mode and Terminated.
const ME_READS: u16 = mask(&[
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
]);

impl Func {
    /// The bit set of states in which the standard allows the call.
    #[inline]
    pub const fn allowed(self) -> u16 {
        match self {
            Func::SetDebugLogging
            | Func::FreeInstance
            | Func::Reset
            | Func::GetFMUState
            | Func::SetFMUState
            | Func::FreeFMUState
            | Func::SerializedFMUStateSize
            | Func::SerializeFMUState
            | Func::DeserializeFMUState => SETTABLE,
            Func::EnterInitializationMode => mask(&[Instantiated]),
            Func::ExitInitializationMode => mask(&[InitializationMode]),
            // Instantiated (2_3), Event Mode (ME) and Step Mode (4_2).
            Func::EnterConfigurationMode => mask(&[Instantiated, EventMode, StepMode]),
            Func::ExitConfigurationMode => mask(&[ConfigurationMode, ReconfigurationMode]),
            // From Step Mode (Co-Simulation) or Continuous-Time Mode (ME).
            Func::EnterEventMode => mask(&[StepMode, ContinuousTimeMode]),
            Func::Terminate => INITIALIZED,
            // Instantiated: "get variable start values" (2_3, its table of
            // equations); Initialization, Event, Step, Intermediate Update
            // Mode and Terminated: their lists of allowed calls.
            Func::Get(_) => mask(&[
                Instantiated,
                InitializationMode,
                EventMode,
                StepMode,
                IntermediateUpdateMode,
                Terminated,
                ContinuousTimeMode,
            ]),
            // Continuous-Time Mode: continuous inputs and states (3_2),
            // the per-variable rule of the FMI 2.0 layer.
            Func::Set(_) => mask(&[
                Instantiated,
                ConfigurationMode,
                InitializationMode,
                EventMode,
                StepMode,
                IntermediateUpdateMode,
                ReconfigurationMode,
                ContinuousTimeMode,
            ]),
            Func::GetDirectionalDerivative | Func::GetAdjointDerivative => mask(&[
                InitializationMode,
                EventMode,
                StepMode,
                Terminated,
                ContinuousTimeMode,
            ]),
            Func::EvaluateDiscreteStates | Func::UpdateDiscreteStates | Func::EnterStepMode => {
                mask(&[EventMode])
            }
            Func::GetOutputDerivatives => mask(&[StepMode, IntermediateUpdateMode, Terminated]),
            Func::DoStep => mask(&[StepMode]),
            Func::EnterContinuousTimeMode => mask(&[EventMode]),
            Func::CompletedIntegratorStep | Func::SetContinuousStates => {
                mask(&[ContinuousTimeMode])
            }
            // Event Mode too, as the Reference FMUs and the FMI 2.0 layer
            // accept it (docs/fmi.md, "Model Exchange"): importers call it
            // at event instants; time cannot go back before the last event.
            Func::SetTime => mask(&[EventMode, ContinuousTimeMode]),
            Func::GetContinuousStateDerivatives
            | Func::GetEventIndicators
            | Func::GetContinuousStates => ME_READS,
            // Initialization Mode and the super state Initialized (2_3).
            Func::GetNominalsOfContinuousStates => {
                mask(&[InitializationMode, Terminated]) | INITIALIZED
            }
            // Instantiated and Event Mode (2_3), where structural
            // parameters may have changed them.
            Func::GetNumberOfEventIndicators | Func::GetNumberOfContinuousStates => {
                mask(&[Instantiated, EventMode])
            }
        }
    }

    /// The interface a function belongs to; `None` for the common
    /// functions (2_3), which both have.
    pub const fn interface(self) -> Option<Interface> {
        match self {
            Func::EnterStepMode | Func::GetOutputDerivatives | Func::DoStep => {
                Some(Interface::CoSimulation)
            }
            Func::EnterContinuousTimeMode
            | Func::CompletedIntegratorStep
            | Func::SetTime
            | Func::SetContinuousStates
            | Func::GetContinuousStateDerivatives
            | Func::GetEventIndicators
            | Func::GetContinuousStates
            | Func::GetNominalsOfContinuousStates
            | Func::GetNumberOfEventIndicators
            | Func::GetNumberOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }

    #[inline]
    pub const fn allows(self, s: State) -> bool {
        self.allowed() & s.bit() != 0
    }

    pub fn c_name(self) -> &'static str {
        match self {
            Func::SetDebugLogging => "fmi3SetDebugLogging",
            Func::FreeInstance => "fmi3FreeInstance",
            Func::Reset => "fmi3Reset",
            Func::EnterInitializationMode => "fmi3EnterInitializationMode",
            Func::ExitInitializationMode => "fmi3ExitInitializationMode",
            Func::EnterConfigurationMode => "fmi3EnterConfigurationMode",
            Func::ExitConfigurationMode => "fmi3ExitConfigurationMode",
            Func::EnterEventMode => "fmi3EnterEventMode",
            Func::Terminate => "fmi3Terminate",
            Func::Get(t) => Ty::GET[t as usize],
            Func::Set(t) => Ty::SET[t as usize],
            Func::GetFMUState => "fmi3GetFMUState",
            Func::SetFMUState => "fmi3SetFMUState",
            Func::FreeFMUState => "fmi3FreeFMUState",
            Func::SerializedFMUStateSize => "fmi3SerializedFMUStateSize",
            Func::SerializeFMUState => "fmi3SerializeFMUState",
            Func::DeserializeFMUState => "fmi3DeserializeFMUState",
            Func::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            Func::GetAdjointDerivative => "fmi3GetAdjointDerivative",
            Func::EvaluateDiscreteStates => "fmi3EvaluateDiscreteStates",
            Func::UpdateDiscreteStates => "fmi3UpdateDiscreteStates",
            Func::EnterStepMode => "fmi3EnterStepMode",
            Func::GetOutputDerivatives => "fmi3GetOutputDerivatives",
            Func::DoStep => "fmi3DoStep",
            Func::EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
            Func::CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
            Func::SetTime => "fmi3SetTime",
            Func::SetContinuousStates => "fmi3SetContinuousStates",
            Func::GetContinuousStateDerivatives => "fmi3GetContinuousStateDerivatives",
            Func::GetEventIndicators => "fmi3GetEventIndicators",
            Func::GetContinuousStates => "fmi3GetContinuousStates",
            Func::GetNominalsOfContinuousStates => "fmi3GetNominalsOfContinuousStates",
            Func::GetNumberOfEventIndicators => "fmi3GetNumberOfEventIndicators",
            Func::GetNumberOfContinuousStates => "fmi3GetNumberOfContinuousStates",
        }
    }

    /// Every function of the table, the 13 gets and 13 sets included.
    pub fn all() -> Vec<Func> {
        let mut v = vec![
            Func::SetDebugLogging,
            Func::FreeInstance,
            Func::Reset,
            Func::EnterInitializationMode,
            Func::ExitInitializationMode,
            Func::EnterConfigurationMode,
            Func::ExitConfigurationMode,
            Func::EnterEventMode,
            Func::Terminate,
        ];
        v.extend(Ty::ALL.map(Func::Get));
        v.extend(Ty::ALL.map(Func::Set));
        v.extend([
            Func::GetFMUState,
            Func::SetFMUState,
            Func::FreeFMUState,
            Func::SerializedFMUStateSize,
            Func::SerializeFMUState,
            Func::DeserializeFMUState,
            Func::GetDirectionalDerivative,
            Func::GetAdjointDerivative,
            Func::EvaluateDiscreteStates,
            Func::UpdateDiscreteStates,
            Func::EnterStepMode,
            Func::GetOutputDerivatives,
            Func::DoStep,
            Func::EnterContinuousTimeMode,
            Func::CompletedIntegratorStep,
            Func::SetTime,
            Func::SetContinuousStates,
            Func::GetContinuousStateDerivatives,
            Func::GetEventIndicators,
            Func::GetContinuousStates,
            Func::GetNominalsOfContinuousStates,
            Func::GetNumberOfEventIndicators,
            Func::GetNumberOfContinuousStates,
        ]);
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FMU_STATE: &[&str] = &[
        "fmi3GetFMUState",
        "fmi3SetFMUState",
        "fmi3FreeFMUState",
        "fmi3SerializedFMUStateSize",
        "fmi3SerializeFMUState",
        "fmi3DeserializeFMUState",
    ];

    /// The standard's "Allowed Function Calls" per state, transcribed from
    /// 2_3 and 4_2 as lists of names (`Get*`/`Set*` stand for the 13
    /// functions of each family), kept independent of the masks above so
    /// that a slip in either shows. The super states' calls are listed
    /// with each state they contain.
    fn spec(s: State) -> Vec<&'static str> {
        // FMU State Settable (every live state).
        let settable = [
            &["fmi3SetDebugLogging", "fmi3Reset", "fmi3FreeInstance"][..],
            FMU_STATE,
        ]
        .concat();
        // Initialized (Event Mode, Step Mode, Continuous-Time Mode).
        let initialized = ["fmi3Terminate", "fmi3GetNominalsOfContinuousStates"];
        let own: &[&str] = match s {
            Instantiated => &[
                "Set*",
                "Get*",
                "fmi3EnterConfigurationMode",
                "fmi3GetNumberOfContinuousStates",
                "fmi3GetNumberOfEventIndicators",
                "fmi3EnterInitializationMode",
            ],
            ConfigurationMode => &["Set*", "fmi3ExitConfigurationMode"],
            InitializationMode => &[
                "Set*",
                "Get*",
                "fmi3GetContinuousStateDerivatives",
                "fmi3GetContinuousStates",
                "fmi3GetNominalsOfContinuousStates",
                "fmi3GetDirectionalDerivative",
                "fmi3GetAdjointDerivative",
                "fmi3GetEventIndicators",
                "fmi3ExitInitializationMode",
            ],
            EventMode => &[
                "Set*",
                "Get*",
                "fmi3GetDirectionalDerivative",
                "fmi3GetAdjointDerivative",
                "fmi3GetContinuousStates",
                "fmi3GetContinuousStateDerivatives",
                "fmi3GetEventIndicators",
                "fmi3GetNumberOfContinuousStates",
                "fmi3GetNumberOfEventIndicators",
                "fmi3EvaluateDiscreteStates",
                "fmi3UpdateDiscreteStates",
                "fmi3EnterConfigurationMode",
                "fmi3EnterContinuousTimeMode",
                "fmi3EnterStepMode",
                // Not in 2_3's list: accepted as by the Reference FMUs.
                "fmi3SetTime",
            ],
            // 3_2.
            ContinuousTimeMode => &[
                "fmi3SetTime",
                "Set*",
                "Get*",
                "fmi3SetContinuousStates",
                "fmi3GetContinuousStates",
                "fmi3GetContinuousStateDerivatives",
                "fmi3GetEventIndicators",
                "fmi3CompletedIntegratorStep",
                "fmi3EnterEventMode",
                "fmi3GetDirectionalDerivative",
                "fmi3GetAdjointDerivative",
            ],
            StepMode => &[
                "Set*",
                "Get*",
                "fmi3GetOutputDerivatives",
                "fmi3GetDirectionalDerivative",
                "fmi3GetAdjointDerivative",
                "fmi3DoStep",
                "fmi3EnterEventMode",
                "fmi3EnterConfigurationMode",
            ],
            IntermediateUpdateMode => &["Get*", "fmi3GetOutputDerivatives", "Set*"],
            ReconfigurationMode => &["fmi3ExitConfigurationMode", "Set*"],
            Terminated => &[
                "Get*",
                "fmi3GetContinuousStateDerivatives",
                "fmi3GetContinuousStates",
                "fmi3GetNominalsOfContinuousStates",
                "fmi3GetEventIndicators",
                "fmi3GetDirectionalDerivative",
                "fmi3GetAdjointDerivative",
                "fmi3GetOutputDerivatives",
            ],
            Fatal => return Vec::new(),
        };
        let mut v: Vec<&str> = settable;
        v.extend(own);
        if matches!(s, EventMode | StepMode | ContinuousTimeMode) {
            v.extend(initialized);
        }
        v
    }

    fn listed(s: State, f: Func) -> bool {
        let names = spec(s);
        let n = f.c_name();
        names.contains(&n)
            || (matches!(f, Func::Get(_)) && names.contains(&"Get*"))
            || (matches!(f, Func::Set(_)) && names.contains(&"Set*"))
    }

    #[test]
    fn masks_match_the_standards_lists() {
        for f in Func::all() {
            for s in State::ALL {
                assert_eq!(f.allows(s), listed(s, f), "{} in {}", f.c_name(), s.name());
            }
        }
    }

    #[test]
    fn every_listed_name_is_a_function_of_the_table() {
        let names: Vec<&str> = Func::all().iter().map(|f| f.c_name()).collect();
        for s in State::ALL {
            for n in spec(s) {
                assert!(
                    n == "Get*" || n == "Set*" || names.contains(&n),
                    "{n} in {}",
                    s.name()
                );
            }
        }
        let mut sorted = names.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), names.len(), "one entry per function");
    }

    #[test]
    fn error_leads_to_terminated_and_nothing_is_allowed_in_fatal() {
        assert!(Func::all().iter().all(|f| !f.allows(Fatal)));
        for s in State::ALL {
            let after = s.after_error();
            assert_eq!(after, if s == Fatal { Fatal } else { Terminated });
        }
        // From Terminated, a master can go on: reset, restore, free.
        for f in [Func::Reset, Func::SetFMUState, Func::FreeInstance] {
            assert!(f.allows(Terminated), "{}", f.c_name());
        }
    }
}
