//! The TorqueAfsmcController FMU library: every fmi2* function for
//! [`afsmc::fmus::TorqueAfsmcController`], written by the export macro.
#![allow(non_snake_case)]

afsmc::export_fmu!(afsmc::fmus::TorqueAfsmcController);
