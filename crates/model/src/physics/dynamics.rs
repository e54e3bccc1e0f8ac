//! Rigid-body dynamics of the arm in closed form (paper eq. 1):
//! `D(q) qdd + C(q, qd) qd + G(q) = tau`.
//!
//! Derived from the kinetic and potential energy with the inertia convention
//! of docs/physics.md, section 1 (centre of mass `lc_i` from joint i along the link;
//! diagonal inertia about it in DH frame i). Link 1 rotates about its own
//! axis, so only `Iyy_1` enters and `m_1` does no work; the angular velocity
//! of link k (k = 2, 3) in its frame is `(sin(phi_k) qd1, cos(phi_k) qd1,
//! dphi_k)` with `phi_2 = q2`, `phi_3 = q2 + q3`, so `D` has no 1-2 or 1-3
//! coupling. `C` is the Christoffel form, so `Ddot - 2 C` is skew-symmetric.

use super::math;
use super::params::LinkParams;
use super::trig::sin_cos_lanes;
use nalgebra::{Matrix3, Vector3};

/// The terms of the equation of motion at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBodyTerms {
    pub mass: Matrix3<f64>,
    pub coriolis: Matrix3<f64>,
    pub gravity: Vector3<f64>,
}

/// What the right-hand side needs: `D`, the Coriolis and centrifugal
/// torques `C qd` as a vector (cheaper than the matrix and a product) and
/// `G`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EquationTerms {
    pub mass: Matrix3<f64>,
    pub coriolis_torque: Vector3<f64>,
    pub gravity: Vector3<f64>,
}

/// The Christoffel coefficients `b2`, `b3`, `h` and their derivatives
/// with respect to q ([`LinkParams::coefficient_gradients`]): what the
/// forward tangent of the equation of motion needs besides `D`, `G`'s
/// gradient and the friction slope (the plant's continuous-time form,
/// whose Model Exchange importer asks for directional derivatives).
/// Nothing depends on q1, and the coefficients are themselves half the
/// derivatives of D (`dD11/dq2 = 2 b2`, `dD11/dq3 = 2 b3`, `dD22/dq3 =
/// 2 h`, `dD23/dq3 = h`, D33 constant), so `dD/dq` needs nothing more.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoefficientGradients {
    pub b2: f64,
    pub b3: f64,
    pub h: f64,
    pub db2_dq2: f64,
    /// Also `db3/dq2`: both are `(1/2) d2 D11 / dq2 dq3`.
    pub db2_dq3: f64,
    pub db3_dq3: f64,
    /// `dh/dq3` (`dh/dq2` is zero).
    pub dh_dq3: f64,
}

impl CoefficientGradients {
    /// The directional derivative `sum_k (dD/dq_k) dq_k` of the mass
    /// matrix (D has no 1-2 or 1-3 coupling, so neither has its tangent).
    pub fn mass_tangent(&self, dq: &Vector3<f64>) -> Matrix3<f64> {
        let d11 = 2.0 * (self.b2 * dq[1] + self.b3 * dq[2]);
        let d23 = self.h * dq[2];
        Matrix3::new(d11, 0.0, 0.0, 0.0, 2.0 * d23, d23, 0.0, d23, 0.0)
    }

    /// The directional derivative of the Coriolis and centrifugal torques
    /// `c(q, qd) = C(q, qd) qd` along `(dq, dqd)`: the product rule on the
    /// multiplied-out rows of [`LinkParams::equation_terms`] (their `qd`
    /// part is `2 C(q, qd) dqd`, as C is the Christoffel form).
    pub fn coriolis_torque_tangent(
        &self,
        qd: &Vector3<f64>,
        dq: &Vector3<f64>,
        dqd: &Vector3<f64>,
    ) -> Vector3<f64> {
        let (b2, b3, h) = (self.b2, self.b3, self.h);
        // The coefficients' own tangents along dq.
        let db2 = self.db2_dq2 * dq[1] + self.db2_dq3 * dq[2];
        let db3 = self.db2_dq3 * dq[1] + self.db3_dq3 * dq[2];
        let dh = self.dh_dq3 * dq[2];
        let (w1, w2, w3) = (qd[0], qd[1], qd[2]);
        let (v1, v2, v3) = (dqd[0], dqd[1], dqd[2]);
        Vector3::new(
            2.0 * (w1 * (db2 * w2 + db3 * w3)
                + v1 * (b2 * w2 + b3 * w3)
                + w1 * (b2 * v2 + b3 * v3)),
            -db2 * w1 * w1 + dh * w3 * (2.0 * w2 + w3) - 2.0 * b2 * w1 * v1
                + h * (v3 * (2.0 * w2 + w3) + w3 * (2.0 * v2 + v3)),
            -db3 * w1 * w1 - dh * w2 * w2 - 2.0 * (b3 * w1 * v1 + h * w2 * v2),
        )
    }
}

/// The configuration-dependent scalars both forms are built from: the
/// entries of D, the Christoffel coefficients `b2 = (1/2) dD11/dq2`, `b3 =
/// (1/2) dD11/dq3`, `h = dD23/dq3 = (1/2) dD22/dq3`, and G.
struct Coefficients {
    d11: f64,
    d22: f64,
    d23: f64,
    d33: f64,
    b2: f64,
    b3: f64,
    h: f64,
    gravity: Vector3<f64>,
}

impl Coefficients {
    fn mass(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.d11, 0.0, 0.0, 0.0, self.d22, self.d23, 0.0, self.d23, self.d33,
        )
    }
}

impl LinkParams {
    fn coefficients(&self, q: &Vector3<f64>, g: f64) -> Coefficients {
        let (a2, lc2, lc3) = (self.a2, self.lc[1], self.lc[2]);
        let (m2, m3) = (self.m[1], self.m[2]);
        // One shared argument reduction per angle (physics::trig, about half
        // of libm's sin_cos), and the sum angle by the addition theorem: one
        // sin_cos fewer per right-hand side (docs/performance.md).
        let ([s2, s3], [c2, c3]) = sin_cos_lanes([q[1], q[2]]);
        let (s23, c23) = (s2 * c3 + c2 * s3, c2 * c3 - s2 * s3);

        // Horizontal distance of the centre of mass of link 3 from the base
        // axis, and its derivative with respect to q2.
        let rho3 = a2 * c2 + lc3 * c23;
        let drho3_dq2 = -a2 * s2 - lc3 * s23;

        let d11 = self.iyy[0]
            + self.ixx[1] * s2 * s2
            + (self.iyy[1] + m2 * lc2 * lc2) * c2 * c2
            + self.ixx[2] * s23 * s23
            + self.iyy[2] * c23 * c23
            + m3 * rho3 * rho3;
        let d33 = self.izz[2] + m3 * lc3 * lc3;
        let d23 = d33 + m3 * a2 * lc3 * c3;
        let d22 = self.izz[1] + m2 * lc2 * lc2 + m3 * a2 * a2 + 2.0 * d23 - d33;

        let (sin2q2, sin2q23) = (2.0 * s2 * c2, 2.0 * s23 * c23);
        let b3 = 0.5 * (self.ixx[2] - self.iyy[2]) * sin2q23 - m3 * rho3 * lc3 * s23;
        let b2 = 0.5 * (self.ixx[1] - self.iyy[1] - m2 * lc2 * lc2) * sin2q2
            + 0.5 * (self.ixx[2] - self.iyy[2]) * sin2q23
            + m3 * rho3 * drho3_dq2;
        let h = -m3 * a2 * lc3 * s3;

        let g3 = m3 * g * lc3 * c23;
        let gravity = Vector3::new(0.0, m2 * g * lc2 * c2 + m3 * g * a2 * c2 + g3, g3);
        Coefficients {
            d11,
            d22,
            d23,
            d33,
            b2,
            b3,
            h,
            gravity,
        }
    }

    /// D(q), C(q, qd) and G(q) in one pass over the shared trigonometry.
    pub fn rigid_body_terms(&self, q: &Vector3<f64>, qd: &Vector3<f64>, g: f64) -> RigidBodyTerms {
        let k = self.coefficients(q, g);
        let (b2, b3, h) = (k.b2, k.b3, k.h);
        let (w1, w2, w3) = (qd[0], qd[1], qd[2]);
        let coriolis = Matrix3::new(
            b2 * w2 + b3 * w3,
            b2 * w1,
            b3 * w1,
            -b2 * w1,
            h * w3,
            h * (w2 + w3),
            -b3 * w1,
            -h * w2,
            0.0,
        );
        RigidBodyTerms {
            mass: k.mass(),
            coriolis,
            gravity: k.gravity,
        }
    }

    /// D(q), `C(q, qd) qd` and G(q): the rows of [`Self::rigid_body_terms`]'
    /// `C qd` multiplied out (`2 qd1 (b2 qd2 + b3 qd3)`, `-b2 qd1^2 + h qd3
    /// (2 qd2 + qd3)`, `-b3 qd1^2 - h qd2^2`).
    pub fn equation_terms(&self, q: &Vector3<f64>, qd: &Vector3<f64>, g: f64) -> EquationTerms {
        let k = self.coefficients(q, g);
        let (w1, w2, w3) = (qd[0], qd[1], qd[2]);
        let coriolis_torque = Vector3::new(
            2.0 * w1 * (k.b2 * w2 + k.b3 * w3),
            -k.b2 * w1 * w1 + k.h * w3 * (2.0 * w2 + w3),
            -k.b3 * w1 * w1 - k.h * w2 * w2,
        );
        EquationTerms {
            mass: k.mass(),
            coriolis_torque,
            gravity: k.gravity,
        }
    }

    /// The gravity torques' gradient `dG/dq`: zero in the first row and
    /// column (G has no q1 dependence and G1 = 0), symmetric, returned as
    /// the 2-3 block `(k22, k23, k33)`.
    pub fn gravity_gradient(&self, q: &Vector3<f64>, g: f64) -> (f64, f64, f64) {
        let (a2, lc2, lc3) = (self.a2, self.lc[1], self.lc[2]);
        let (m2, m3) = (self.m[1], self.m[2]);
        let s2 = math::sin(q[1]);
        let s23 = math::sin(q[1] + q[2]);
        let k33 = -g * m3 * lc3 * s23;
        (-g * (m2 * lc2 + m3 * a2) * s2 + k33, k33, k33)
    }

    /// The Christoffel coefficients at q and their derivatives with
    /// respect to q2 and q3 ([`CoefficientGradients`]). With `phi = q2 +
    /// q3`, `A = Iyy2 + m2 lc2^2` and `rho = a2 cos q2 + lc3 cos phi` (the
    /// centre of mass of link 3 from the base axis) the coefficients of
    /// [`Self::rigid_body_terms`] are
    /// ```text
    /// b2 = (1/2) (Ixx2 - A) sin 2q2 + (1/2) (Ixx3 - Iyy3) sin 2phi + m3 rho rho_2
    /// b3 = (1/2) (Ixx3 - Iyy3) sin 2phi + m3 rho rho_3
    /// h  = -m3 a2 lc3 sin q3
    /// ```
    /// (`rho_k = drho/dq_k`), so
    /// ```text
    /// db_j/dq_k = [j = k = 2] (Ixx2 - A) cos 2q2 + (Ixx3 - Iyy3) cos 2phi
    ///             + m3 (rho_j rho_k + rho rho_jk)
    /// ```
    /// with `rho_22 = -rho`, `rho_23 = rho_33 = -lc3 cos phi`, and `dh/dq3
    /// = -m3 a2 lc3 cos q3`. The same shared trigonometry as the
    /// coefficients (this is not on the step path).
    pub fn coefficient_gradients(&self, q: &Vector3<f64>) -> CoefficientGradients {
        let (a2, lc2, lc3) = (self.a2, self.lc[1], self.lc[2]);
        let (m2, m3) = (self.m[1], self.m[2]);
        let ([s2, s3], [c2, c3]) = sin_cos_lanes([q[1], q[2]]);
        let (s23, c23) = (s2 * c3 + c2 * s3, c2 * c3 - s2 * s3);

        let rho = a2 * c2 + lc3 * c23;
        let rho_2 = -a2 * s2 - lc3 * s23;
        let rho_3 = -lc3 * s23;
        let rho_23 = -lc3 * c23;
        let link2 = self.ixx[1] - self.iyy[1] - m2 * lc2 * lc2;
        let link3 = self.ixx[2] - self.iyy[2];

        let (sin2q2, sin2q23) = (2.0 * s2 * c2, 2.0 * s23 * c23);
        let (cos2q2, cos2q23) = (c2 * c2 - s2 * s2, c23 * c23 - s23 * s23);
        CoefficientGradients {
            b2: 0.5 * link2 * sin2q2 + 0.5 * link3 * sin2q23 + m3 * rho * rho_2,
            b3: 0.5 * link3 * sin2q23 + m3 * rho * rho_3,
            h: -m3 * a2 * lc3 * s3,
            db2_dq2: link2 * cos2q2 + link3 * cos2q23 + m3 * (rho_2 * rho_2 - rho * rho),
            db2_dq3: link3 * cos2q23 + m3 * (rho_2 * rho_3 + rho * rho_23),
            db3_dq3: link3 * cos2q23 + m3 * (rho_3 * rho_3 + rho * rho_23),
            dh_dq3: -m3 * a2 * lc3 * c3,
        }
    }

    /// Kinetic energy `qd^T D qd / 2` and potential energy of the links,
    /// zero potential at the base (for the energy-balance checks).
    pub fn energies(&self, q: &Vector3<f64>, qd: &Vector3<f64>, g: f64) -> (f64, f64) {
        let t = self.rigid_body_terms(q, qd, g);
        let kinetic = 0.5 * qd.dot(&(t.mass * qd));
        let (s2, s23) = (math::sin(q[1]), math::sin(q[1] + q[2]));
        let potential = g
            * (self.m[0] * self.lc[0]
                + self.m[1] * (self.d1 + self.lc[1] * s2)
                + self.m[2] * (self.d1 + self.a2 * s2 + self.lc[2] * s23));
        (kinetic, potential)
    }

    /// Inverse dynamics `D qdd + C qd + G`.
    pub fn inverse_dynamics(
        &self,
        q: &Vector3<f64>,
        qd: &Vector3<f64>,
        qdd: &Vector3<f64>,
        g: f64,
    ) -> Vector3<f64> {
        let t = self.rigid_body_terms(q, qd, g);
        t.mass * qdd + t.coriolis * qd + t.gravity
    }
}

#[cfg(test)]
mod tests {
    use crate::physics::params::ArmParams;
    use nalgebra::Vector3;

    #[test]
    fn ddot_minus_two_c_is_skew_symmetric() {
        let l = ArmParams::paper_default().links;
        let q = Vector3::new(0.3, -0.7, 1.1);
        let qd = Vector3::new(0.9, -1.3, 0.4);
        let h = 1e-6;
        let dp = l.rigid_body_terms(&(q + qd * h), &qd, 9.81).mass;
        let dm = l.rigid_body_terms(&(q - qd * h), &qd, 9.81).mass;
        let ddot = (dp - dm) / (2.0 * h);
        let n = ddot - 2.0 * l.rigid_body_terms(&q, &qd, 9.81).coriolis;
        assert!((n + n.transpose()).amax() < 1e-8, "{n}");
    }

    #[test]
    fn coriolis_torque_is_the_matrix_times_the_velocity() {
        let l = ArmParams::paper_default().links;
        let mut x = 0.37f64;
        let mut next = || {
            x = (x * 997.0 + 0.123).fract();
            6.0 * x - 3.0
        };
        for _ in 0..1000 {
            let q = Vector3::new(next(), next(), next());
            let qd = Vector3::new(next(), next(), next());
            let full = l.rigid_body_terms(&q, &qd, 9.81);
            let eq = l.equation_terms(&q, &qd, 9.81);
            assert_eq!(eq.mass, full.mass);
            assert_eq!(eq.gravity, full.gravity);
            let c = full.coriolis * qd;
            assert!(
                (eq.coriolis_torque - c).amax() <= 1e-14 * (1.0 + c.amax()),
                "{q} {qd}"
            );
        }
    }

    #[test]
    fn gravity_is_gradient_of_potential() {
        let l = ArmParams::paper_default().links;
        let q = Vector3::new(-0.4, 0.8, -1.9);
        let g = l.rigid_body_terms(&q, &Vector3::zeros(), 9.81).gravity;
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = 1e-6;
            let num = (l.energies(&(q + e), &Vector3::zeros(), 9.81).1
                - l.energies(&(q - e), &Vector3::zeros(), 9.81).1)
                / 2e-6;
            assert!((num - g[k]).abs() < 1e-8);
        }
    }
}
