//! The ArmPlant FMU library: every fmi2* function of Co-Simulation and
//! Model Exchange for [`afsmc_fmus::ArmPlant`], written by the export macro.
#![allow(non_snake_case)]

afsmc_fmi2::export_fmu!(afsmc_fmus::ArmPlant, model_exchange);
