//! The FMI 3.0 Co-Simulation export layer (issue 15), beside the FMI 2.0
//! one (`afsmc-fmi2`). It knows nothing of arms and declares nothing of its
//! own about a model: the model trait ([`afsmc_fmi2::FmuModel`]) and the
//! variable table ([`afsmc_fmi2::Table`], written by `variables!`) are the
//! FMI 2.0 layer's, so one declaration per variable drives both XMLs.
//! Design: `docs/fmi3.md`.
//!
//! - [`state`]: the FMI 3.0 state machine of a Co-Simulation FMU without
//!   event mode (3.0.2, 2_3 and 4_2) as one table, one bit mask per
//!   function;
//! - [`layout`]: the FMI 3.0 view of an FMI 2.0 table: `name[1..3]` rows
//!   become one `Float64`/`Int32` array of dimension 3, one value reference
//!   per variable, `time` as the independent variable;
//! - [`xml`]: `modelDescription.xml` (fmiVersion 3.0) and the
//!   instantiation token, derived like the FMI 2.0 GUID;
//! - [`instance`]: one instance in safe Rust, which drives the FMI 2.0
//!   layer's instance of the same model;
//! - [`ffi`], [`export`], [`ctypes`]: the C boundary (all `unsafe` lives
//!   there); a cdylib invokes [`export_fmu3!`] once.

pub mod ctypes;
pub mod export;
pub mod ffi;
pub mod instance;
pub mod layout;
pub mod state;
pub mod xml;

pub use layout::{Layout, Var3};
