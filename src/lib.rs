//! Wang (2025), "Decentralised adaptive fuzzy sliding mode control for
//! robotic arms using a voltage control approach in workspace", as FMI 2.0
//! co-simulation components.
//!
//! - [`physics`]: the arm, its motors, friction and disturbances (no FMI).
//! - [`master`]: a fixed-step FMI 2.0 co-simulation master (imports `.fmu`
//!   archives through the `fmi` crate).
//! - [`ssp`]: SSP 1.0 system descriptions of the closed loops.

pub mod master;
pub mod physics;
pub mod ssp;
