//! The FMI 2.0 Co-Simulation export layer. It knows nothing of arms: a model
//! implements [`FmuModel`] (its variable table, initialization, step and
//! state vector) and a cdylib invokes [`export_fmu!`](crate::export_fmu)
//! once to export every `fmi2*` function of the common and co-simulation
//! API for it. Design and choices: `docs/fmi.md`.
//!
//! - [`variables`], [`units`]: the variable table, one per FMU, that drives
//!   get/set, the XML and the GUID;
//! - [`declare`]: one declaration per variable ([`variables!`]), from which
//!   the value references, the table and typed handles follow;
//! - [`state`]: the standard's table of allowed calls per state;
//! - [`instance`]: the safe implementation of every call;
//! - [`shared`]: what the instances of one model share read-only (table,
//!   GUID, start values, per-value-reference set rules);
//! - [`ffi`], [`export`]: the C boundary (all `unsafe` lives there);
//! - [`logging`], [`snapshot`], [`uri`], [`xml`]: logger callback, FMU
//!   state byte format, resource URI parsing, modelDescription.xml and GUID.

pub mod ctypes;
pub mod declare;
pub mod export;
pub mod ffi;
pub mod instance;
pub mod logging;
pub mod model;
pub mod shared;
pub mod snapshot;
pub mod state;
pub mod units;
pub mod uri;
pub mod variables;
pub mod xml;

#[cfg(test)]
mod tests;

pub use model::{ContinuousModel, FmuModel, ModelError, ModelExchangeInfo, ModelInfo};
pub use variables::{indexed, Table, Values, Variable};
