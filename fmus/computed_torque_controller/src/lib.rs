//! The ComputedTorqueController FMU library: every fmi2* function for
//! [`afsmc_fmus::ComputedTorqueController`], written by the export macro.
#![allow(non_snake_case)]

afsmc_fmi2::export_fmu!(afsmc_fmus::ComputedTorqueController);
