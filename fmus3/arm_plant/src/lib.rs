//! The ArmPlant FMU library for FMI 3.0: every fmi3* function of
//! Co-Simulation and Model Exchange for [`afsmc_fmus::ArmPlant`], written by
//! the export macro.
#![allow(non_snake_case)]

afsmc_fmi3::export_fmu3!(afsmc_fmus::ArmPlant, model_exchange);
