//! Wang (2025), "Decentralised adaptive fuzzy sliding mode control for
//! robotic arms using a voltage control approach in workspace", as FMI 2.0
//! co-simulation components.
//!
//! - [`physics`]: the arm, its motors, friction and disturbances (no FMI).
//! - [`control`]: the voltage AFSMC, the torque baseline, the fuzzy
//!   approximator and the references (no FMI).
//! - [`experiment`]: the paper's experiment as scenarios, a closed-loop
//!   runner on the Rust plant and the metrics.

pub mod control;
pub mod experiment;
pub mod physics;
