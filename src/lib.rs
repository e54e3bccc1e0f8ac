//! Wang (2025), "Decentralised adaptive fuzzy sliding mode control for
//! robotic arms using a voltage control approach in workspace", as FMI 2.0
//! co-simulation components.
//!
//! - [`physics`]: the arm, its motors, friction and disturbances (no FMI).
//! - [`control`]: the voltage AFSMC, the torque baseline, the fuzzy
//!   approximator and the references (no FMI).
//! - [`experiment`]: the paper's experiment as scenarios, a closed-loop
//!   runner on the Rust plant and the metrics.
//! - [`fmi`]: the FMI 2.0 co-simulation export layer (knows nothing of arms).
//! - [`fmus`]: the adapters between FMI and physics/control, one variable
//!   table per FMU.
//! - [`package`]: builds the FMU archives (`afsmc package`).
//! - `master` (feature `master`, default): a fixed-step FMI 2.0
//!   co-simulation master that imports `.fmu` archives through the `fmi`
//!   crate.
//! - `ssp` (feature `master`): SSP 1.0 system descriptions of the loops.
//! - `reproduce` (feature `master`): the paper's experiment through the
//!   FMUs in the master: table, CSV files and plots.

pub mod control;
pub mod experiment;
pub mod fmi;
pub mod fmus;
#[cfg(feature = "master")]
pub mod master;
pub mod package;
pub mod physics;
#[cfg(feature = "master")]
pub mod reproduce;
#[cfg(feature = "master")]
pub mod ssp;
