//! What the joint-space controllers (the torque baseline, the joint PID,
//! computed torque) share, written once: the reference mapped into joint
//! space on the nominal geometry, and the joint error of q1 taken on the
//! circle.

use super::trajectory::RefSample;
use super::ControlError;
use crate::physics::math;
use crate::physics::{Elbow, Geometry, JointTrig};
use core::f64::consts::{PI, TAU};
use nalgebra::Vector3;

/// `q_d = IK(X_d)` and `qd_d = J(q_d)^-1 Xd_dot`, with the sines and
/// cosines of q_d (the inverse kinematics gives them, so the Jacobian
/// solves at q_d need no libm call and no inverse).
#[derive(Clone, Copy, Debug)]
pub(crate) struct JointReference {
    pub q_d: Vector3<f64>,
    pub qd_d: Vector3<f64>,
    pub trig: JointTrig,
}

#[inline(always)]
pub(crate) fn joint_reference(
    g: &Geometry,
    elbow: Elbow,
    r: &RefSample,
) -> Result<JointReference, ControlError> {
    let (q_d, trig) = g
        .inverse_with_trig(&r.x, elbow)
        .map_err(ControlError::Unreachable)?;
    let qd_d = g
        .solve_jacobian_trig(&trig, &r.v)
        .map_err(ControlError::Singular)?;
    Ok(JointReference { q_d, qd_d, trig })
}

/// Wraps the q1 component of a joint error into [-pi, pi): q1 is an angle,
/// so an IK branch at +pi and a measured -pi agree. `rem_euclid` is an
/// fmod call; on [0, 2 pi) it is the identity (fmod returns x exactly), so
/// that case skips it with the same result.
#[inline(always)]
pub(crate) fn wrap_first(e: &mut Vector3<f64>) {
    let shifted = e[0] + PI;
    let wrapped = if (0.0..TAU).contains(&shifted) {
        shifted
    } else {
        math::rem_euclid(shifted, TAU)
    };
    e[0] = wrapped - PI;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wrap_is_rem_euclid_bit_for_bit() {
        for x in [-7.0, -PI - 1e-12, -PI, -1.0, 0.0, 2.5, PI - 1e-15, PI, 9.3] {
            let mut e = Vector3::new(x, 1.0, 2.0);
            wrap_first(&mut e);
            let want = math::rem_euclid(x + PI, TAU) - PI;
            assert_eq!(e[0].to_bits(), want.to_bits(), "{x}");
            assert_eq!((e[1], e[2]), (1.0, 2.0));
        }
    }
}
