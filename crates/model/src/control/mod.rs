//! The control laws, as plain Rust (nothing here knows of FMI):
//!
//! - [`afsmc`]: the paper's voltage-based, workspace, decentralised
//!   adaptive fuzzy sliding-mode controller (docs/control.md);
//! - [`torque_afsmc`]: the torque-based joint-space baseline (a
//!   reconstruction);
//! - [`joint_pid`]: a decentralised joint-space PID with voltage output,
//!   the industrial default (its tuning rule in its docs);
//! - [`computed_torque`]: model-based torque control, inverse dynamics on
//!   a nominal model of the arm, motors and friction with joint PID
//!   feedback (its tuning rule in its docs);
//! - [`fuzzy`]: the singleton-consequent fuzzy approximator both use;
//! - `bank` (crate-private): what both controllers share, written once: the
//!   three per-axis approximators with their evaluation (memberships of the
//!   six inputs computed together) and adaptation step, and the checks of
//!   the nominal geometry;
//! - `joint_space` (crate-private): what the joint-space controllers
//!   share, the reference mapped into joint space and the q1 error wrap;
//! - [`trajectory`]: the references (path, quintic move, external).
//!
//! Every controller is sampled-data (section 7): `output(t, inputs)` is
//! the command held over `[t, t + h]`, computed from the inputs at t and the
//! internal state, without advancing; `step(t, h, inputs)` computes the same
//! command and then advances the internal integrators over h (explicit
//! Euler: the integrators are part of the control law, so this defines
//! them, it does not approximate anything).

pub mod afsmc;
mod bank;
pub mod computed_torque;
pub mod fuzzy;
pub mod joint_pid;
mod joint_space;
pub mod torque_afsmc;
pub mod trajectory;

pub use afsmc::{
    AdaptationBounding, Afsmc, AfsmcInputs, AfsmcOutputs, AfsmcParams, AfsmcSnapshot, BoundLaw,
    FuzzyInputs, Variant,
};
pub use computed_torque::{
    ComputedTorque, ComputedTorqueInputs, ComputedTorqueOutputs, ComputedTorqueParams,
    ComputedTorqueSnapshot,
};
pub use fuzzy::{FuzzyApproximator, FuzzyError, FuzzySets};
pub use joint_pid::{JointPid, JointPidInputs, JointPidOutputs, JointPidParams};
pub use torque_afsmc::{
    TorqueAfsmc, TorqueAfsmcInputs, TorqueAfsmcOutputs, TorqueAfsmcParams, TorqueAfsmcSnapshot,
};
pub use trajectory::{PathParams, QuinticParams, RefSample, ReferenceKind, ReferenceParams};

use crate::physics::KinematicsError;
use core::fmt;

/// Why a controller could not compute a command. The controller's state
/// is unchanged when a call returns an error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControlError {
    /// An input (named by its FMI base name, e.g. `X` for `X[2]`) is NaN or
    /// infinite.
    NonFiniteInput { name: &'static str, index: usize },
    /// The time or step size is not usable.
    BadTime { t: f64, h: f64 },
    /// The Jacobian at the measured (AFSMC) or desired (baseline)
    /// configuration cannot be inverted.
    Singular(KinematicsError),
    /// The reference position has no inverse kinematics (baseline).
    Unreachable(KinematicsError),
    /// The computed command is not finite (a diverged internal state).
    NonFiniteCommand,
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::NonFiniteInput { name, index } => {
                write!(f, "input {name}[{}] is not finite", index + 1)
            }
            ControlError::BadTime { t, h } => {
                write!(
                    f,
                    "bad time or step: t = {t}, h = {h} (need finite t, h > 0)"
                )
            }
            ControlError::Singular(e) => write!(f, "Jacobian not invertible: {e}"),
            ControlError::Unreachable(e) => write!(f, "reference has no inverse kinematics: {e}"),
            ControlError::NonFiniteCommand => write!(f, "computed command is not finite"),
        }
    }
}

impl core::error::Error for ControlError {}

/// Checks a measured vector, naming it by its FMI base name.
pub(crate) fn check_finite(
    name: &'static str,
    v: &nalgebra::Vector3<f64>,
) -> Result<(), ControlError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(ControlError::NonFiniteInput { name, index }),
        None => Ok(()),
    }
}

/// The time of an `output` call (no step size).
pub(crate) fn check_time(t: f64) -> Result<(), ControlError> {
    if t.is_finite() {
        Ok(())
    } else {
        Err(ControlError::BadTime { t, h: f64::NAN })
    }
}

pub(crate) fn check_step(t: f64, h: f64) -> Result<(), ControlError> {
    if t.is_finite() && h.is_finite() && h > 0.0 {
        Ok(())
    } else {
        Err(ControlError::BadTime { t, h })
    }
}
