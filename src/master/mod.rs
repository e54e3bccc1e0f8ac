//! A fixed-step FMI 2.0 and FMI 3.0 co-simulation master.
//!
//! It imports `.fmu` archives through the `fmi` crate (a real FMI importer:
//! it unpacks the archive, loads `binaries/linux64/<id>.so`, or
//! `binaries/x86_64-linux/<id>.so` for FMI 3.0, and calls the C API), sets
//! parameters, connects Real outputs to Real inputs and steps all
//! instances with one fixed communication step `h`. Each archive's
//! `fmiVersion` chooses the version, and one system may mix them: the
//! [`Slave`] hides the difference, and names resolve to the same scalar
//! elements on both ([`Port`]: `q[2]` is FMI 2.0's scalar or element 2 of
//! the FMI 3.0 array `q`; `q` is the FMI 3.0 array or FMI 2.0's
//! `q[1..3]`).
//!
//! Two orders, chosen with [`Order`]:
//! - [`Order::GaussSeidel`]: the components step one after the other in the
//!   system's order; each one's inputs are set from the newest outputs, so a
//!   component listed later sees the outputs its predecessors produced in
//!   this very step. For the loops here the order is controller, then plant:
//!   plant outputs at t -> controller doStep(t) -> its command -> plant
//!   doStep(t). Since the controllers' command is computed at the start of
//!   their step (docs/fmi.md, "Co-simulation semantics per FMU"), this loop has no extra delay.
//! - [`Order::Jacobi`]: every input is set from the outputs at t, then every
//!   component steps. The plant then integrates [t, t+h] with the command
//!   the controller produced one step earlier: one step of delay, what
//!   libcosim's fixed-step algorithm does.
//!
//! Initialization (both orders): parameters are set in the Instantiated
//! state, then every instance enters Initialization Mode; the connections
//! are propagated once in the system's order (outputs that are
//! InitialUnknowns are read, inputs set), so the controller's initial
//! command is computed from the plant's initial outputs; then every instance
//! leaves Initialization Mode.
//!
//! Results: one row per communication point, the values read at that point
//! (after initialization for t0, after the step that ends there otherwise),
//! columns `<instance>.<variable>` after `time`, stored in one vector
//! reserved before the loop; [`Timing`] gives the wall time of each phase.
//!
//! The step loop allocates nothing: the value references and value buffers
//! of every get and set are resolved into vectors before it, and each step
//! is one fmi2SetReal (fmi3SetFloat64) per component with connected
//! inputs, one fmi2DoStep (fmi3DoStep) and one fmi2GetReal
//! (fmi3GetFloat64) per component with read outputs (connections and
//! recorded columns share one batch; an FMI 3.0 batch names whole arrays).
//!
//! Model Exchange: a component whose FMU declares only `<ModelExchange>`,
//! or that [`System::model_exchange`] names, is imported as Model
//! Exchange and integrated by the master between communication points
//! with the model crate's integrators, its events handled
//! ([`model_exchange`]); the loop sees the same [`Slave`] API.
//!
//! Messages: every FMI call is followed by a look at what the FMU logged
//! during it ([`messages`]). A call that fails (Discard, Error, Fatal, in
//! either version) ends the run with [`MasterError::Call`], which names the
//! instance, the call and its status and carries the FMU's messages; a
//! warning is printed to stderr and the run goes on; [`LogOptions`] turns on
//! the FMUs' log categories and prints everything they log.

pub mod messages;
pub mod model_exchange;
pub mod pil;
mod results;
mod slave;
mod system;

pub use messages::{FmuMessage, LogOptions, MessageStatus};
pub use model_exchange::{MeRequest, MeStats, ModelExchange};
pub use pil::{PilCost, PilTarget};
pub use results::{Difference, Results, Timing};
pub use slave::{
    Causality, Element, FmiVersion, Imports, Port, Slave, Value, VarInfo, VarType,
    STATUS_CATEGORIES,
};
pub use system::{
    simulate, simulate_with, Component, Connection, Order, Parameter, SimOptions, System,
};

/// An FMI call that failed, with what the FMU logged during it.
#[derive(Debug, Clone, PartialEq)]
pub struct CallError {
    pub instance: String,
    /// The C function and what it was asked (`fmi2SetReal m[1] = 0`).
    pub call: String,
    /// `Discard`, `Error`, `Fatal`, or why fmi2Instantiate gave no instance.
    pub status: String,
    /// The FMU's messages, without a leading repetition of the function.
    pub messages: Vec<String>,
}

impl std::fmt::Display for CallError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}: {}", self.instance, self.call, self.status)?;
        if self.messages.is_empty() {
            f.write_str(" (the FMU logged no reason)")
        } else {
            write!(f, ": {}", self.messages.join("; "))
        }
    }
}

/// What can go wrong in a co-simulation run.
#[derive(Debug)]
pub enum MasterError {
    /// The FMU could not be imported.
    Fmi(String),
    /// An FMI call failed.
    Call(CallError),
    /// A name that no model description declares.
    UnknownVariable(String),
    /// A value or connection between incompatible types.
    Type(String),
    /// The system description is inconsistent.
    System(String),
    Io(std::io::Error),
}

impl std::fmt::Display for MasterError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MasterError::Fmi(s) => write!(f, "FMI: {s}"),
            MasterError::Call(e) => e.fmt(f),
            MasterError::UnknownVariable(s) => write!(f, "unknown variable {s}"),
            MasterError::Type(s) => write!(f, "type mismatch: {s}"),
            MasterError::System(s) => write!(f, "system: {s}"),
            MasterError::Io(e) => write!(f, "I/O: {e}"),
        }
    }
}

impl std::error::Error for MasterError {}

impl From<std::io::Error> for MasterError {
    fn from(e: std::io::Error) -> Self {
        MasterError::Io(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_call_error_names_instance_call_status_and_reason() {
        let mut e = CallError {
            instance: "plant".into(),
            call: "fmi2SetReal m[1] = 0".into(),
            status: "Discard".into(),
            messages: vec!["m[1] = 0: must be > 0".into(), "second".into()],
        };
        assert_eq!(
            MasterError::Call(e.clone()).to_string(),
            "plant: fmi2SetReal m[1] = 0: Discard: m[1] = 0: must be > 0; second"
        );
        e.messages.clear();
        assert_eq!(
            e.to_string(),
            "plant: fmi2SetReal m[1] = 0: Discard (the FMU logged no reason)"
        );
    }
}
