//! A fixed-step FMI 2.0 co-simulation master.
//!
//! It imports `.fmu` archives through the `fmi` crate (a real FMI importer:
//! it unpacks the archive, loads `binaries/linux64/<id>.so` and calls the C
//! API), sets parameters, connects Real outputs to Real inputs and steps all
//! instances with one fixed communication step `h`.
//!
//! Two orders, chosen with [`Order`]:
//! - [`Order::GaussSeidel`]: the components step one after the other in the
//!   system's order; each one's inputs are set from the newest outputs, so a
//!   component listed later sees the outputs its predecessors produced in
//!   this very step. For the loops here the order is controller, then plant:
//!   plant outputs at t -> controller doStep(t) -> its command -> plant
//!   doStep(t). Since the controllers' command is computed at the start of
//!   their step (DESIGN section 7), this loop has no extra delay.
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
//! is one fmi2SetReal per component with connected inputs, one fmi2DoStep
//! and one fmi2GetReal per component with read outputs (connections and
//! recorded columns share one batch).

mod results;
mod slave;
mod system;

pub use results::{Results, Timing};
pub use slave::{Slave, Value, VarInfo, VarType};
pub use system::{simulate, Component, Connection, Order, Parameter, SimOptions, System};

/// What can go wrong in a co-simulation run.
#[derive(Debug)]
pub enum MasterError {
    /// The FMU could not be imported, or an FMI call returned an error.
    Fmi(String),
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
