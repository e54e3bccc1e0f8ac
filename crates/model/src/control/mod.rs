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

use crate::physics::{KinematicsError, ParamError};
use core::fmt;

/// What every controller law offers, whatever calls it (the FMUs, the
/// firmware, the C API): built from its parameters, the command at t
/// without a change of state, the command then the state advanced over
/// h, and the evolving state as a flat vector of [`Law::STATE_LEN`]
/// values (the FMUs' FMU-state format and the C API's).
pub trait Law: Sized {
    type Params: Clone;
    type Inputs;
    type Outputs;
    const STATE_LEN: usize;

    fn new(params: Self::Params) -> Result<Self, ParamError>;
    fn output(&self, t: f64, inputs: &Self::Inputs) -> Result<Self::Outputs, ControlError>;
    fn step(
        &mut self,
        t: f64,
        h: f64,
        inputs: &Self::Inputs,
    ) -> Result<Self::Outputs, ControlError>;
    /// Writes the state into `out`, `STATE_LEN` values.
    fn save(&self, out: &mut [f64]);
    /// Restores what [`Law::save`] wrote; `s` has `STATE_LEN` values, and
    /// the caller has checked that they are finite.
    fn load(&mut self, s: &[f64]);
}

/// Writes `parts` one after the other into `out` (a state vector).
pub fn pack(out: &mut [f64], parts: &[&[f64]]) {
    let mut k = 0;
    for p in parts {
        out[k..k + p.len()].copy_from_slice(p);
        k += p.len();
    }
}

/// Reads `parts` one after the other out of `s` (the inverse of [`pack`]).
pub fn unpack(s: &[f64], parts: &mut [&mut [f64]]) {
    let mut k = 0;
    for p in parts.iter_mut() {
        let n = p.len();
        p.copy_from_slice(&s[k..k + n]);
        k += n;
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pack_and_unpack_are_inverse() {
        let (a, b) = ([1.0, 2.0], [3.0, 4.0, 5.0]);
        let mut s = [0.0; 5];
        pack(&mut s, &[&a, &b]);
        assert_eq!(s, [1.0, 2.0, 3.0, 4.0, 5.0]);
        let (mut x, mut y) = ([0.0; 2], [0.0; 3]);
        unpack(&s, &mut [&mut x, &mut y]);
        assert_eq!((x, y), (a, b));
    }

    /// Every law's state vector survives a save and a load, and a law
    /// loaded with another's state continues as that one does.
    #[test]
    fn every_laws_state_round_trips() {
        fn check<L: Law + Clone>(params: L::Params, inputs: L::Inputs)
        where
            L::Outputs: PartialEq + core::fmt::Debug,
        {
            let mut a = L::new(params.clone()).unwrap();
            for k in 0..20 {
                a.step(k as f64 * 1e-3, 1e-3, &inputs).unwrap();
            }
            let mut s = vec![0.0; L::STATE_LEN];
            a.save(&mut s);
            let mut b = L::new(params).unwrap();
            b.load(&s);
            let mut again = vec![0.0; L::STATE_LEN];
            b.save(&mut again);
            assert_eq!(s, again);
            assert_eq!(
                a.step(0.02, 1e-3, &inputs).unwrap(),
                b.step(0.02, 1e-3, &inputs).unwrap()
            );
        }
        let q = nalgebra::Vector3::new(0.1, 0.6, -1.2);
        check::<Afsmc>(
            AfsmcParams::default(),
            AfsmcInputs {
                x: crate::physics::default_x0() + nalgebra::Vector3::repeat(1e-3),
                q: crate::physics::default_q0(),
                ..Default::default()
            },
        );
        check::<TorqueAfsmc>(
            TorqueAfsmcParams::default(),
            TorqueAfsmcInputs {
                q,
                ..Default::default()
            },
        );
        check::<JointPid>(
            JointPidParams::default(),
            JointPidInputs {
                q,
                ..Default::default()
            },
        );
        check::<ComputedTorque>(
            ComputedTorqueParams::default(),
            ComputedTorqueInputs {
                q,
                ..Default::default()
            },
        );
    }
}
