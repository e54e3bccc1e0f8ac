//! The FMUs: adapters between the FMI layer ([`crate::fmi`]) and the
//! physics and control code, one variable table each. The cdylib crates in
//! `fmus/` invoke [`export_fmu!`](crate::export_fmu) on these types.

pub mod arm_plant;

pub use arm_plant::ArmPlant;
pub mod afsmc_controller;
pub mod common;
pub mod sampled;

pub use afsmc_controller::AfsmcController;
pub mod torque_afsmc_controller;

pub use torque_afsmc_controller::TorqueAfsmcController;
