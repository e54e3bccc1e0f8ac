//! The FMUs: adapters between the FMI layer ([`crate::fmi`]) and the
//! physics and control code, one variable table each. The cdylib crates in
//! `fmus/` invoke [`export_fmu!`](crate::export_fmu) on these types.

pub mod arm_plant;

pub use arm_plant::ArmPlant;
