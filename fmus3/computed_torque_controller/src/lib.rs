//! The ComputedTorqueController FMU library for FMI 3.0: every fmi3* function for
//! [`afsmc_fmus::ComputedTorqueController`], written by the export macro.
#![allow(non_snake_case)]

afsmc_fmi3::export_fmu3!(afsmc_fmus::ComputedTorqueController);
