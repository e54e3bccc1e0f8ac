//! The AfsmcController FMU library: every fmi2* function for
//! [`afsmc::fmus::AfsmcController`], written by the export macro.
#![allow(non_snake_case)]

afsmc::export_fmu!(afsmc::fmus::AfsmcController);
