//! Wang (2025), "Decentralised adaptive fuzzy sliding mode control for
//! robotic arms using a voltage control approach in workspace", as FMI 2.0
//! and FMI 3.0 co-simulation components: the tools around the FMUs.
//!
//! The FMU libraries are built from three crates of their own (none of
//! which knows of this one), re-exported here under short names:
//! - [`physics`], [`control`] (crate `afsmc_model`): the arm and the control
//!   laws, no FMI;
//! - [`fmi`] (crate `afsmc_fmi2`): the FMI 2.0 co-simulation export layer,
//!   which knows nothing of arms;
//! - [`fmi3`] (crate `afsmc_fmi3`): the FMI 3.0 co-simulation export layer
//!   over the same model trait and variable tables;
//! - [`fmus`] (crate `afsmc_fmus`): the adapters, one variable table per FMU.
//!
//! This crate:
//! - [`experiment`]: the paper's experiment as scenarios, a closed-loop
//!   runner on the Rust plant and the metrics.
//! - [`package`]: builds the FMU archives (`afsmc package`).
//! - `master` (feature `master`, default): a fixed-step FMI 2.0
//!   co-simulation master that imports `.fmu` archives through the `fmi`
//!   crate.
//! - `ssp` (feature `master`): SSP 1.0 system descriptions of the loops.
//! - `reproduce` (feature `master`): the paper's experiment through the
//!   FMUs in the master: table, CSV files and plots.
//! - `claims` (feature `master`): every claim of the paper put to an
//!   experiment, with its verdict (docs/claims.md).
//! - `sweep` (feature `master`): studies (parameter sweeps, Monte Carlo)
//!   from a TOML spec, on every core (`afsmc sweep`) or on Dask.
//! - `tune` (feature `master`): controller gains tuned through the FMUs by
//!   CMA-ES, with a budget of loop runs and a held-out set (`afsmc tune`).

pub use afsmc_fmi2 as fmi;
pub use afsmc_fmi2::export_fmu;
pub use afsmc_fmi3 as fmi3;
pub use afsmc_fmi3::export_fmu3;
pub use afsmc_fmus as fmus;
pub use afsmc_model::{control, physics};

#[cfg(feature = "master")]
pub mod claims;
#[cfg(feature = "master")]
pub mod embedded;
pub mod experiment;
pub mod firmware;
#[cfg(feature = "master")]
pub mod master;
pub mod package;
#[cfg(feature = "master")]
pub mod reproduce;
#[cfg(feature = "master")]
pub mod ssp;
#[cfg(feature = "master")]
pub mod sweep;
#[cfg(feature = "master")]
pub mod tune;
