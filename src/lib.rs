//! Wang (2025), "Decentralised adaptive fuzzy sliding mode control for
//! robotic arms using a voltage control approach in workspace", as FMI 2.0
//! co-simulation components.
//!
//! - [`physics`]: the arm, its motors, friction and disturbances (no FMI).
//! - [`control`]: the voltage AFSMC, the torque baseline, the fuzzy
//!   approximator and the references (no FMI).
//! - [`experiment`]: the paper's experiment as scenarios, a closed-loop
//!   runner on the Rust plant and the metrics.
//! - [`master`]: a fixed-step FMI 2.0 co-simulation master (imports `.fmu`
//!   archives through the `fmi` crate).
//! - [`ssp`]: SSP 1.0 system descriptions of the closed loops.
//! - [`reproduce`]: the paper's experiment through the FMUs in the master:
//!   table, CSV files and plots.

pub mod control;
pub mod experiment;
pub mod master;
pub mod physics;
pub mod reproduce;
pub mod ssp;
