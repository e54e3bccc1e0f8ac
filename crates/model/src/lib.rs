//! The models of Wang (2025), "Decentralised adaptive fuzzy sliding mode
//! control for robotic arms using a voltage control approach in workspace",
//! as plain Rust: nothing here knows of FMI or of the tools.
//!
//! - [`physics`]: the arm, its motors, friction, disturbances and the
//!   integrators of the plant;
//! - [`control`]: the voltage AFSMC, the torque baseline, the fuzzy
//!   approximator and the references.
//!
//! Without the default `std` feature the crate is `#![no_std]`, with no
//! allocator: the firmware and the C API's Cortex-M library build it so
//! (docs/embedded.md). The code is the same on both: `std` only turns on
//! the standard library in nalgebra and serde.

#![cfg_attr(not(any(feature = "std", test)), no_std)]

pub mod control;
pub mod physics;
