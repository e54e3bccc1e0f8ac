//! Wang (2025), "Decentralised adaptive fuzzy sliding mode control for
//! robotic arms using a voltage control approach in workspace", as FMI 2.0
//! co-simulation components.
//!
//! - [`physics`]: the arm, its motors, friction and disturbances (no FMI).

pub mod physics;
