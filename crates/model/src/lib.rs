//! The models of Wang (2025), "Decentralised adaptive fuzzy sliding mode
//! control for robotic arms using a voltage control approach in workspace",
//! as plain Rust: nothing here knows of FMI or of the tools.
//!
//! - [`physics`]: the arm, its motors, friction, disturbances and the
//!   integrators of the plant;
//! - [`control`]: the voltage AFSMC, the torque baseline, the fuzzy
//!   approximator and the references.

pub mod control;
pub mod physics;
