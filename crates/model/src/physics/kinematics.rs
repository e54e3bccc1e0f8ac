//! Kinematics of the 3-DOF articulated (anthropomorphic) arm, standard DH:
//!
//! | joint | a  | d  | alpha |
//! |-------|----|----|-------|
//! | 1     | 0  | d1 | pi/2  |
//! | 2     | a2 | 0  | 0     |
//! | 3     | a3 | 0  | 0     |
//!
//! `rho = a2 c2 + a3 c23` is the horizontal reach; `X = (c1 rho, s1 rho,
//! d1 + a2 s2 + a3 s23)`. Singular where `sin q3 = 0` (arm stretched or
//! folded) or `rho = 0` (wrist on the base axis).

use super::math;
use super::trig::sin_cos_lanes;
use core::fmt;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// The arm's lengths, the only data kinematics needs. Controllers carry
/// their own (nominal) copy.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    pub d1: f64,
    pub a2: f64,
    pub a3: f64,
}

/// Elbow branch of the inverse kinematics. `Up` has `q3 < 0` (the elbow
/// above the line from shoulder to wrist for `q1` facing the target).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Elbow {
    Up,
    Down,
}

impl Elbow {
    /// The FMI Integer code (`elbow` parameter): 1 = up, 2 = down.
    pub fn code(self) -> i32 {
        match self {
            Elbow::Up => 1,
            Elbow::Down => 2,
        }
    }
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            1 => Some(Elbow::Up),
            2 => Some(Elbow::Down),
            _ => None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KinematicsError {
    /// The point is farther from (or nearer to) the shoulder than the links
    /// can reach.
    Unreachable {
        distance: f64,
        min_reach: f64,
        max_reach: f64,
    },
    /// The configuration is within `tol` of a singularity, where the
    /// Jacobian has no inverse (or the IK branch is undefined).
    Singular { what: &'static str, measure: f64 },
    /// A coordinate is NaN or infinite.
    NotFinite,
}

impl fmt::Display for KinematicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KinematicsError::Unreachable {
                distance,
                min_reach,
                max_reach,
            } => write!(
                f,
                "point out of reach: {distance:.6} m from the shoulder, reach is [{min_reach:.6}, {max_reach:.6}] m"
            ),
            KinematicsError::Singular { what, measure } => {
                write!(f, "singular configuration: {what} ({measure:.3e})")
            }
            KinematicsError::NotFinite => write!(f, "non-finite coordinate"),
        }
    }
}

impl core::error::Error for KinematicsError {}

/// Distance from a singularity (|sin q3|, or rho relative to the reach) below
/// which the Jacobian is refused: only the exact singularity and its rounding
/// neighbourhood. Controllers that need a margin check their own.
pub const SINGULAR_TOL: f64 = 1e-9;

impl Geometry {
    /// End-effector position X = F(q) (the plant's output at every step:
    /// physics::trig's sin_cos, about half of libm's).
    pub fn forward(&self, q: &Vector3<f64>) -> Vector3<f64> {
        let ([s1, s2, s23], [c1, c2, c23]) = sin_cos_lanes([q[0], q[1], q[1] + q[2]]);
        let rho = self.a2 * c2 + self.a3 * c23;
        Vector3::new(c1 * rho, s1 * rho, self.d1 + self.a2 * s2 + self.a3 * s23)
    }

    /// Jacobian J = dF/dq.
    pub fn jacobian(&self, q: &Vector3<f64>) -> Matrix3<f64> {
        let (s1, c1) = math::sin_cos(q[0]);
        let (s2, c2) = math::sin_cos(q[1]);
        let (s23, c23) = math::sin_cos(q[1] + q[2]);
        let (a2, a3) = (self.a2, self.a3);
        let rho = a2 * c2 + a3 * c23;
        let sig2 = -a2 * s2 - a3 * s23; // d rho / d q2
        let sig3 = -a3 * s23; // d rho / d q3
        Matrix3::new(
            -s1 * rho,
            c1 * sig2,
            c1 * sig3,
            c1 * rho,
            s1 * sig2,
            s1 * sig3,
            0.0,
            rho,
            a3 * c23,
        )
    }

    /// Time derivative of the Jacobian along the motion, dJ/dt (q, qd).
    pub fn jacobian_dot(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Matrix3<f64> {
        let (s1, c1) = math::sin_cos(q[0]);
        let (s2, c2) = math::sin_cos(q[1]);
        let (s23, c23) = math::sin_cos(q[1] + q[2]);
        let (a2, a3) = (self.a2, self.a3);
        let (w1, w2, w23) = (qd[0], qd[1], qd[1] + qd[2]);
        let rho = a2 * c2 + a3 * c23;
        let sig2 = -a2 * s2 - a3 * s23;
        let sig3 = -a3 * s23;
        // Time derivatives of rho, sig2, sig3 and of the z column entries.
        let rho_dot = -a2 * s2 * w2 - a3 * s23 * w23;
        let sig2_dot = -a2 * c2 * w2 - a3 * c23 * w23;
        let sig3_dot = -a3 * c23 * w23;
        Matrix3::new(
            -c1 * w1 * rho - s1 * rho_dot,
            -s1 * w1 * sig2 + c1 * sig2_dot,
            -s1 * w1 * sig3 + c1 * sig3_dot,
            -s1 * w1 * rho + c1 * rho_dot,
            c1 * w1 * sig2 + s1 * sig2_dot,
            c1 * w1 * sig3 + s1 * sig3_dot,
            0.0,
            rho_dot,
            -a3 * s23 * w23,
        )
    }

    /// Determinant of J in closed form, `-a2 a3 sin(q3) rho`; its sign tells
    /// the elbow branch. Zero exactly at the singularities.
    pub fn jacobian_det(&self, q: &Vector3<f64>) -> f64 {
        let rho = self.a2 * math::cos(q[1]) + self.a3 * math::cos(q[1] + q[2]);
        -self.a2 * self.a3 * math::sin(q[2]) * rho
    }

    /// Solves `J(q) v = w`, refusing configurations within `SINGULAR_TOL`
    /// (relative to the link lengths) of a singularity.
    pub fn solve_jacobian(
        &self,
        q: &Vector3<f64>,
        w: &Vector3<f64>,
    ) -> Result<Vector3<f64>, KinematicsError> {
        if !q.iter().all(|x| x.is_finite()) {
            return Err(KinematicsError::NotFinite);
        }
        self.solve_jacobian_trig(&JointTrig::of(q), w)
    }

    /// [`Geometry::solve_jacobian`] from the joint angles' sines and
    /// cosines, for a caller that has them without libm calls (the inverse
    /// kinematics, [`Geometry::inverse_with_trig`]). The same checks as
    /// `check_regular`, on the same trigonometry.
    #[inline]
    pub fn solve_jacobian_trig(
        &self,
        t: &JointTrig,
        w: &Vector3<f64>,
    ) -> Result<Vector3<f64>, KinematicsError> {
        let JointTrig {
            s1,
            c1,
            s2,
            c2,
            s3,
            c3,
        } = *t;
        if s3.abs() < SINGULAR_TOL {
            return Err(KinematicsError::Singular {
                what: "elbow stretched or folded, sin(q3) = 0",
                measure: s3,
            });
        }
        let (s23, c23) = (s2 * c3 + c2 * s3, c2 * c3 - s2 * s3);
        let (a2, a3) = (self.a2, self.a3);
        let rho = a2 * c2 + a3 * c23;
        if rho.abs() < SINGULAR_TOL * (a2 + a3) {
            return Err(KinematicsError::Singular {
                what: "wrist on the base axis, rho = 0",
                measure: rho,
            });
        }
        // In closed form instead of an LU: rotating the first two rows of
        // J by -q1 leaves `rho v1` in one and joints 2-3 alone in the other,
        // so v1 follows directly and (v2, v3) from a 2x2 system whose
        // determinant is `a2 a3 sin(q3)` (docs/performance.md).
        let a = c1 * w[1] - s1 * w[0];
        let b = c1 * w[0] + s1 * w[1];
        let sig2 = -a2 * s2 - a3 * s23;
        let sig3 = -a3 * s23;
        let j33 = a3 * c23;
        let det = a2 * a3 * s3;
        Ok(Vector3::new(
            a / rho,
            (j33 * b - sig3 * w[2]) / det,
            (sig2 * w[2] - rho * b) / det,
        ))
    }

    /// The inverse of J(q), refusing near-singular configurations.
    pub fn jacobian_inverse(&self, q: &Vector3<f64>) -> Result<Matrix3<f64>, KinematicsError> {
        self.check_regular(q)?;
        self.jacobian(q)
            .try_inverse()
            .ok_or(KinematicsError::Singular {
                what: "Jacobian not invertible",
                measure: 0.0,
            })
    }

    fn check_regular(&self, q: &Vector3<f64>) -> Result<(), KinematicsError> {
        if !q.iter().all(|x| x.is_finite()) {
            return Err(KinematicsError::NotFinite);
        }
        let s3 = math::sin(q[2]);
        if s3.abs() < SINGULAR_TOL {
            return Err(KinematicsError::Singular {
                what: "elbow stretched or folded, sin(q3) = 0",
                measure: s3,
            });
        }
        let rho = self.a2 * math::cos(q[1]) + self.a3 * math::cos(q[1] + q[2]);
        if rho.abs() < SINGULAR_TOL * (self.a2 + self.a3) {
            return Err(KinematicsError::Singular {
                what: "wrist on the base axis, rho = 0",
                measure: rho,
            });
        }
        Ok(())
    }

    /// Inverse kinematics on the branch facing the target (`q1 =
    /// atan2(y, x)`, `rho > 0`) with the chosen elbow.
    pub fn inverse(&self, x: &Vector3<f64>, elbow: Elbow) -> Result<Vector3<f64>, KinematicsError> {
        let k = self.inverse_core(x, elbow)?;
        let q3 = math::atan2(k.s3, k.cos3);
        let q2 = math::atan2(k.h, k.rho) - math::atan2(k.big_b, k.big_a);
        let q1 = math::atan2(x[1], x[0]);
        Ok(Vector3::new(q1, q2, q3))
    }

    /// [`Geometry::inverse`], and the sines and cosines of the angles, from
    /// the same intermediate values instead of six libm calls: `(c1, s1) =
    /// (x, y) / rho`; `q3` has `(cos3, s3)`; `q2 = phi - psi` with `phi =
    /// atan2(h, rho)`, `psi = atan2(B, A)` (`A = a2 + a3 cos3`, `B = a3 s3`),
    /// so `cos q2 = (rho A + h B) / (r_phi r_psi)` and `sin q2 = (h A - rho
    /// B) / (r_phi r_psi)`, `r` the length of each pair.
    ///
    /// Where `cos q2 > 0`, q2 is taken as one `atan2(sin q2, cos q2)`
    /// instead of the difference of two: `phi` is in (-pi/2, pi/2) and the
    /// result in (-pi/2, pi/2), so both are the same angle, not one 2 pi
    /// apart. It can therefore differ from [`Geometry::inverse`]'s q2 in the
    /// last bits (which is why `inverse` itself, whose q0 default is
    /// written into the plant's modelDescription, keeps its formula). The
    /// test `inverse_trig_matches_sin_cos_of_the_angles` bounds both.
    pub fn inverse_with_trig(
        &self,
        x: &Vector3<f64>,
        elbow: Elbow,
    ) -> Result<(Vector3<f64>, JointTrig), KinematicsError> {
        let k = self.inverse_core(x, elbow)?;
        let (rho, h) = (k.rho, k.h);
        let (big_a, big_b) = (k.big_a, k.big_b);
        let q3 = math::atan2(k.s3, k.cos3);
        let num_s2 = h * big_a - rho * big_b;
        let num_c2 = rho * big_a + h * big_b;
        let q2 = if num_c2 > 0.0 {
            math::atan2(num_s2, num_c2)
        } else {
            math::atan2(h, rho) - math::atan2(big_b, big_a)
        };
        let q1 = math::atan2(x[1], x[0]);
        // (cos3, s3) has unit norm to rounding (s3 is computed from cos3);
        // the pairs of phi and psi are normalised by their lengths.
        let inv_r = 1.0 / math::sqrt(k.dist2 * (big_a * big_a + big_b * big_b));
        let inv_rho = 1.0 / rho;
        let trig = JointTrig {
            s1: x[1] * inv_rho,
            c1: x[0] * inv_rho,
            s2: num_s2 * inv_r,
            c2: num_c2 * inv_r,
            s3: k.s3,
            c3: k.cos3,
        };
        Ok((Vector3::new(q1, q2, q3), trig))
    }

    /// The part of the inverse kinematics both variants share: checks,
    /// `rho`, `h`, `cos q3`, `sin q3` on the chosen branch, and the pair
    /// `(A, B)` whose angle is subtracted from `atan2(h, rho)` for q2.
    #[inline(always)]
    fn inverse_core(&self, x: &Vector3<f64>, elbow: Elbow) -> Result<IkCore, KinematicsError> {
        if !x.iter().all(|v| v.is_finite()) {
            return Err(KinematicsError::NotFinite);
        }
        let (a2, a3) = (self.a2, self.a3);
        let rho = math::hypot(x[0], x[1]);
        if rho < SINGULAR_TOL * (a2 + a3) {
            return Err(KinematicsError::Singular {
                what: "target on the base axis, q1 undefined",
                measure: rho,
            });
        }
        let h = x[2] - self.d1;
        let dist2 = rho * rho + h * h;
        let cos3 = (dist2 - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
        if !(-1.0..=1.0).contains(&cos3) {
            return Err(KinematicsError::Unreachable {
                distance: math::sqrt(dist2),
                min_reach: (a2 - a3).abs(),
                max_reach: a2 + a3,
            });
        }
        let sin3_abs = math::sqrt(1.0 - cos3 * cos3);
        if sin3_abs < SINGULAR_TOL {
            return Err(KinematicsError::Singular {
                what: "target on the boundary of the reach, elbow branch undefined",
                measure: sin3_abs,
            });
        }
        let s3 = match elbow {
            Elbow::Up => -sin3_abs,
            Elbow::Down => sin3_abs,
        };
        Ok(IkCore {
            rho,
            h,
            dist2,
            cos3,
            s3,
            big_a: a2 + a3 * cos3,
            big_b: a3 * s3,
        })
    }
}

struct IkCore {
    rho: f64,
    h: f64,
    dist2: f64,
    cos3: f64,
    s3: f64,
    big_a: f64,
    big_b: f64,
}

/// Sines and cosines of the three joint angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointTrig {
    pub s1: f64,
    pub c1: f64,
    pub s2: f64,
    pub c2: f64,
    pub s3: f64,
    pub c3: f64,
}

impl JointTrig {
    /// From the angles, through [`super::trig::sin_cos`] (one reduction
    /// for both values instead of two libm calls; absolute difference from
    /// libm at most a few 1e-16).
    #[inline]
    pub fn of(q: &Vector3<f64>) -> Self {
        let ([s1, s2, s3], [c1, c2, c3]) = sin_cos_lanes([q[0], q[1], q[2]]);
        JointTrig {
            s1,
            c1,
            s2,
            c2,
            s3,
            c3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_jacobian_solve_equals_an_lu_solve() {
        let g = Geometry {
            d1: 0.5,
            a2: 0.45,
            a3: 0.6,
        };
        let mut x = 0.731f64;
        let mut next = || {
            x = (x * 613.0 + 0.271).fract();
            x
        };
        let mut checked = 0;
        for _ in 0..500 {
            let q = Vector3::new(
                (next() - 0.5) * 6.0,
                (next() - 0.5) * 6.0,
                (next() - 0.5) * 6.0,
            );
            let w = Vector3::new(next() - 0.5, next() - 0.5, next() - 0.5);
            let Ok(v) = g.solve_jacobian(&q, &w) else {
                continue;
            };
            let lu = g.jacobian(&q).lu().solve(&w).unwrap();
            // The residual is the honest measure near a singularity.
            let residual = (g.jacobian(&q) * v - w).amax();
            assert!(residual <= 1e-12, "q {q}: residual {residual:e}");
            let cond = 1.0 / (q[2].sin().abs() * g.jacobian_det(&q).abs().max(1e-300)).min(1.0);
            assert!(
                (v - lu).amax() <= 1e-12 * cond.max(1.0) * lu.amax().max(1.0),
                "q {q}: {v} vs {lu}"
            );
            checked += 1;
        }
        assert!(checked > 400, "{checked}");
    }

    #[test]
    fn inverse_trig_matches_sin_cos_of_the_angles() {
        let g = Geometry {
            d1: 0.5,
            a2: 0.45,
            a3: 0.6,
        };
        let mut seed = 7u64;
        let mut checked = 0;
        let mut worst: f64 = 0.0;
        let mut worst_q2: f64 = 0.0;
        for n in 0..20_000 {
            let x = Vector3::new(
                (lcg(&mut seed) - 0.5) * 2.2,
                (lcg(&mut seed) - 0.5) * 2.2,
                0.5 + (lcg(&mut seed) - 0.5) * 2.2,
            );
            let elbow = if n % 2 == 0 { Elbow::Up } else { Elbow::Down };
            let Ok((q, t)) = g.inverse_with_trig(&x, elbow) else {
                assert!(g.inverse(&x, elbow).is_err());
                continue;
            };
            // q1, q3 bit for bit; q2 to rounding (one atan2 instead of two).
            let q_plain = g.inverse(&x, elbow).unwrap();
            assert_eq!((q_plain[0], q_plain[2]), (q[0], q[2]));
            worst_q2 = worst_q2.max((q_plain[1] - q[1]).abs());
            let d = JointTrig::of(&q);
            for (a, b) in [
                (t.s1, d.s1),
                (t.c1, d.c1),
                (t.s2, d.s2),
                (t.c2, d.c2),
                (t.s3, d.s3),
                (t.c3, d.c3),
            ] {
                worst = worst.max((a - b).abs());
            }
            // And the solve from them against the one from q.
            let w = Vector3::new(0.3, -0.2, 0.1);
            if let (Ok(v1), Ok(v2)) = (g.solve_jacobian_trig(&t, &w), g.solve_jacobian(&q, &w)) {
                let scale = v2.amax().max(1.0);
                let cond = 1.0 / (d.s3.abs() * (g.a2 * d.c2 + g.a3 * (q[1] + q[2]).cos()).abs());
                assert!(
                    (v1 - v2).amax() <= 1e-13 * scale * cond.max(1.0),
                    "x {x}: {v1} vs {v2}"
                );
            }
            checked += 1;
        }
        assert!(checked > 5_000, "{checked}");
        assert!(worst <= 1e-14, "{worst:e}");
        assert!(worst_q2 <= 2e-15, "{worst_q2:e}");
    }

    const GEOMETRY: Geometry = Geometry {
        d1: 0.5,
        a2: 0.5,
        a3: 0.5,
    };

    /// A small deterministic generator so tests need no extra crate.
    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64) / ((1u64 << 53) as f64)
    }

    fn random_q(seed: &mut u64) -> Vector3<f64> {
        Vector3::from_fn(|_, _| (lcg(seed) - 0.5) * 2.0 * core::f64::consts::PI)
    }

    #[test]
    fn documented_initial_configuration() {
        let x0 = Vector3::new(0.7, 0.0, 0.3);
        let q = GEOMETRY.inverse(&x0, Elbow::Up).unwrap();
        assert!(
            (q - Vector3::new(0.0, 0.4771, -1.5108)).amax() < 1e-4,
            "{q}"
        );
        assert!((GEOMETRY.forward(&q) - x0).amax() < 1e-14);
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let mut seed = 1;
        for _ in 0..200 {
            let q = random_q(&mut seed);
            let j = GEOMETRY.jacobian(&q);
            let h = 1e-6;
            for k in 0..3 {
                let mut qp = q;
                let mut qm = q;
                qp[k] += h;
                qm[k] -= h;
                let col = (GEOMETRY.forward(&qp) - GEOMETRY.forward(&qm)) / (2.0 * h);
                assert!((col - j.column(k)).amax() < 1e-9, "column {k} at {q}");
            }
            assert!((j.determinant() - GEOMETRY.jacobian_det(&q)).abs() < 1e-12);
        }
    }

    #[test]
    fn jacobian_dot_matches_differences_along_motion() {
        let mut seed = 7;
        for _ in 0..200 {
            let q = random_q(&mut seed);
            let qd = random_q(&mut seed);
            let h = 1e-6;
            let num =
                (GEOMETRY.jacobian(&(q + qd * h)) - GEOMETRY.jacobian(&(q - qd * h))) / (2.0 * h);
            assert!((num - GEOMETRY.jacobian_dot(&q, &qd)).amax() < 1e-8);
        }
    }

    #[test]
    fn inverse_round_trips_on_both_branches() {
        let mut seed = 3;
        let mut checked = 0;
        while checked < 500 {
            let q = random_q(&mut seed);
            let x = GEOMETRY.forward(&q);
            let rho = x[0].hypot(x[1]);
            if q[2].sin().abs() < 1e-3 || rho < 1e-3 {
                continue;
            }
            for elbow in [Elbow::Up, Elbow::Down] {
                let qi = GEOMETRY.inverse(&x, elbow).unwrap();
                assert!(
                    (GEOMETRY.forward(&qi) - x).amax() < 1e-12,
                    "{elbow:?} at {x}"
                );
                assert_eq!(qi[2] < 0.0, elbow == Elbow::Up);
            }
            checked += 1;
        }
    }

    #[test]
    fn unreachable_and_singular_are_reported() {
        let far = GEOMETRY.inverse(&Vector3::new(2.0, 0.0, 0.5), Elbow::Up);
        assert!(
            matches!(far, Err(KinematicsError::Unreachable { .. })),
            "{far:?}"
        );
        let axis = GEOMETRY.inverse(&Vector3::new(0.0, 0.0, 1.0), Elbow::Up);
        assert!(matches!(axis, Err(KinematicsError::Singular { .. })));
        let stretched = Vector3::new(0.3, 0.2, 0.0);
        assert!(matches!(
            GEOMETRY.jacobian_inverse(&stretched),
            Err(KinematicsError::Singular { .. })
        ));
        assert!(matches!(
            GEOMETRY.inverse(&Vector3::new(f64::NAN, 0.0, 0.0), Elbow::Up),
            Err(KinematicsError::NotFinite)
        ));
        let ok = Vector3::new(0.1, 0.4, -1.2);
        let w = Vector3::new(0.1, -0.2, 0.3);
        let v = GEOMETRY.solve_jacobian(&ok, &w).unwrap();
        assert!((GEOMETRY.jacobian(&ok) * v - w).amax() < 1e-12);
    }
}
