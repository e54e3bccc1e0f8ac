//! Physical parameters of the arm, its motors and gears, with validation.
//!
//! Every per-joint quantity is a `Vector3` indexed by joint (0-based here,
//! 1-based in the FMI names: `R[1]` is `motors.resistance[0]`). Validation
//! error messages use the FMI names, so that a master's user sees the name
//! they set.

use crate::control::FuzzyError;
use core::fmt;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Geometry and mass properties of the three links (DH table: docs/physics.md,
/// section 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinkParams {
    /// Height of joint 2 above the base (DH d of joint 1), m.
    pub d1: f64,
    /// Length of link 2 (DH a of joint 2), m.
    pub a2: f64,
    /// Length of link 3 (DH a of joint 3), m.
    pub a3: f64,
    /// Link masses, kg.
    pub m: Vector3<f64>,
    /// Distance of each centre of mass from its proximal joint along the
    /// link (link 1: along z0), m.
    pub lc: Vector3<f64>,
    /// Principal inertias about the centre of mass, in DH frame i, kg m^2.
    pub ixx: Vector3<f64>,
    pub iyy: Vector3<f64>,
    pub izz: Vector3<f64>,
}

/// Permanent-magnet DC motors and gears, one per joint (paper eqs. 2-5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MotorParams {
    /// Armature resistance R, ohm.
    pub resistance: Vector3<f64>,
    /// Armature inductance L, H.
    pub inductance: Vector3<f64>,
    /// Back-EMF constant Kb, V s/rad (motor side).
    pub kb: Vector3<f64>,
    /// Torque constant Km, N m/A (motor side). Equal to Kb in SI units for an
    /// ideal machine; kept separate so that the two can be studied apart.
    pub km: Vector3<f64>,
    /// Rotor inertia Jm, kg m^2 (motor side).
    pub jm: Vector3<f64>,
    /// Rotor viscous damping Bm, N m s/rad (motor side).
    pub bm: Vector3<f64>,
    /// Gear ratio r < 1, with joint speed = r * motor speed.
    pub gear: Vector3<f64>,
}

/// How the sign function of the Coulomb friction is handled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FrictionModel {
    /// `Fc * tanh(qd / v_eps)`: smooth, so that an error-controlled
    /// integrator stays efficient; its slope at rest is `Fc / v_eps`.
    Tanh,
    /// `Fc * clamp(qd / v_eps, -1, 1)`: exact Coulomb outside the band,
    /// linear (viscous) inside it.
    Saturated,
}

impl FrictionModel {
    /// The FMI Integer code of the model (`friction_model` parameter).
    pub fn code(self) -> i32 {
        match self {
            FrictionModel::Tanh => 1,
            FrictionModel::Saturated => 2,
        }
    }
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            1 => Some(FrictionModel::Tanh),
            2 => Some(FrictionModel::Saturated),
            _ => None,
        }
    }
}

/// Joint-side friction of paper eq. 37: `Fv qd + Fc sgn(qd)`, regularised.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrictionParams {
    /// Viscous coefficient, N m s/rad.
    pub fv: Vector3<f64>,
    /// Coulomb level, N m.
    pub fc: Vector3<f64>,
    pub model: FrictionModel,
    /// Velocity scale of the regularisation, rad/s.
    pub v_eps: f64,
}

/// Everything that defines the arm as a physical object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmParams {
    pub links: LinkParams,
    pub motors: MotorParams,
    pub friction: FrictionParams,
    /// Gravitational acceleration along -z0, m/s^2.
    pub g: f64,
    /// Supply limit: the plant applies `sat(u, u_max)`, V.
    pub u_max: f64,
}

/// The FMI name of a parameter, held without allocation: a base name, the
/// 1-based element of a per-joint or per-axis vector, and `_hat` when a
/// controller's nominal copy of a plant parameter is meant (`m_hat[2]`).
/// One rule that ties several parameters names them all in `base`,
/// separated by `", "` (`Ixx, Iyy, Izz` shows as `Ixx[2], Iyy[2], Izz[2]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamName {
    pub base: &'static str,
    pub element: Option<u8>,
    pub nominal: bool,
}

impl ParamName {
    /// A scalar parameter.
    pub const fn scalar(base: &'static str) -> Self {
        ParamName {
            base,
            element: None,
            nominal: false,
        }
    }

    /// Element `index` (0-based) of a vector parameter, shown 1-based.
    pub const fn element(base: &'static str, index: usize) -> Self {
        ParamName {
            base,
            element: Some(index as u8 + 1),
            nominal: false,
        }
    }

    /// The same parameter of a controller's nominal model (`_hat`).
    pub const fn nominal(self) -> Self {
        ParamName {
            nominal: true,
            ..self
        }
    }
}

impl fmt::Display for ParamName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, base) in self.base.split(", ").enumerate() {
            if k > 0 {
                f.write_str(", ")?;
            }
            f.write_str(base)?;
            if self.nominal {
                f.write_str("_hat")?;
            }
            if let Some(i) = self.element {
                write!(f, "[{i}]")?;
            }
        }
        Ok(())
    }
}

/// What is wrong with a parameter's value. The values are kept as numbers,
/// and [`Display`](fmt::Display) words them where there is a formatter: a
/// target that never shows a message links no float formatting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Violation {
    /// Needs a finite value > 0.
    NotPositive(f64),
    /// Needs a finite value >= 0.
    Negative(f64),
    /// Needs a finite value.
    NotFinite(f64),
    /// A count that needs at least 1.
    Zero,
    /// Needs to be at most `limit`, whose value is `limit_value`.
    Exceeds {
        limit: ParamName,
        limit_value: f64,
        value: f64,
    },
    /// Principal inertias that no rigid body has.
    Triangle([f64; 3]),
    /// A fuzzy partition that cannot be built.
    Fuzzy(FuzzyError),
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::NotPositive(v) => write!(f, "must be finite and > 0, got {v}"),
            Violation::Negative(v) => write!(f, "must be finite and >= 0, got {v}"),
            Violation::NotFinite(v) => write!(f, "must be finite, got {v}"),
            Violation::Zero => f.write_str("must be at least 1"),
            Violation::Exceeds {
                limit,
                limit_value,
                value,
            } => write!(f, "must not exceed {limit} = {limit_value}, got {value}"),
            Violation::Triangle([a, b, c]) => write!(
                f,
                "principal inertias ({a}, {b}, {c}) break the triangle inequality \
                 (each must be at most the sum of the other two)"
            ),
            Violation::Fuzzy(e) => e.fmt(f),
        }
    }
}

/// A parameter set that cannot describe a physical arm or a usable law:
/// the FMI name of the first offending parameter and what is wrong. It
/// holds no heap memory (docs/embedded.md); `to_string()` gives
/// `parameter <name>: <violation>`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamError {
    pub name: ParamName,
    pub violation: Violation,
}

impl ParamError {
    pub const fn new(name: ParamName, violation: Violation) -> Self {
        ParamError { name, violation }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter {}: {}", self.name, self.violation)
    }
}

impl core::error::Error for ParamError {}

/// The rules, one line each in the `validate` functions. A rule takes the
/// parameter's name and its value.
pub(crate) type Rule = fn(ParamName, f64) -> Result<(), ParamError>;

pub(crate) fn positive(name: impl Into<ParamName>, v: f64) -> Result<(), ParamError> {
    check(
        name.into(),
        v.is_finite() && v > 0.0,
        Violation::NotPositive(v),
    )
}

pub(crate) fn non_negative(name: impl Into<ParamName>, v: f64) -> Result<(), ParamError> {
    check(
        name.into(),
        v.is_finite() && v >= 0.0,
        Violation::Negative(v),
    )
}

pub(crate) fn finite(name: impl Into<ParamName>, v: f64) -> Result<(), ParamError> {
    check(name.into(), v.is_finite(), Violation::NotFinite(v))
}

fn check(name: ParamName, ok: bool, violation: Violation) -> Result<(), ParamError> {
    if ok {
        Ok(())
    } else {
        Err(ParamError::new(name, violation))
    }
}

impl From<&'static str> for ParamName {
    fn from(base: &'static str) -> Self {
        ParamName::scalar(base)
    }
}

/// Applies `rule` to each joint's value, naming it `base[i]` (1-based).
pub(crate) fn each(base: &'static str, v: &Vector3<f64>, rule: Rule) -> Result<(), ParamError> {
    for (i, x) in v.iter().enumerate() {
        rule(ParamName::element(base, i), *x)?;
    }
    Ok(())
}

/// The start of the reference path of the experiment, Xd(0) (m).
pub const PATH_START: [f64; 3] = [0.7, 0.0, 0.3];

/// The offset of the default initial joint position from the inverse
/// kinematics of [`PATH_START`] (rad), so that the initial transient shows.
pub const INITIAL_OFFSET: [f64; 3] = [0.05, -0.05, 0.05];

/// The default initial joint position (docs/physics.md): the
/// elbow-up inverse kinematics of [`PATH_START`] on the default arm, plus
/// [`INITIAL_OFFSET`]. The plant starts there, and the controllers' position
/// inputs start there too, so that a command in Initialization Mode is
/// finite rather than singular at q = 0.
pub fn default_q0() -> Vector3<f64> {
    let q = ArmParams::paper_default()
        .geometry()
        .inverse(&Vector3::from(PATH_START), super::Elbow::Up)
        .expect("Xd(0) is inside the default arm's reach");
    q + Vector3::from(INITIAL_OFFSET)
}

/// The end-effector position at [`default_q0`] on the default arm.
pub fn default_x0() -> Vector3<f64> {
    ArmParams::paper_default().geometry().forward(&default_q0())
}

impl ArmParams {
    /// The link geometry of the kinematics.
    pub fn geometry(&self) -> super::Geometry {
        super::Geometry {
            d1: self.links.d1,
            a2: self.links.a2,
            a3: self.links.a3,
        }
    }

    /// The default arm (docs/physics.md): the paper's motors
    /// (Table 2 read in SI units, Km = Kb) and friction (eq. 37), and chosen
    /// links: 0.5 m, (3, 3, 2) kg solid cylinders of radius 0.05 m.
    pub fn paper_default() -> Self {
        let j = |v: f64| Vector3::repeat(v);
        ArmParams {
            links: LinkParams {
                d1: 0.5,
                a2: 0.5,
                a3: 0.5,
                m: Vector3::new(3.0, 3.0, 2.0),
                lc: Vector3::new(0.25, 0.25, 0.25),
                ixx: Vector3::new(0.064375, 0.00375, 0.0025),
                iyy: Vector3::new(0.00375, 0.064375, 0.0429167),
                izz: Vector3::new(0.064375, 0.064375, 0.0429167),
            },
            motors: MotorParams {
                resistance: j(2.03),
                inductance: j(0.003),
                kb: j(0.35),
                km: j(0.35),
                jm: j(6e-5),
                bm: j(0.002),
                gear: j(0.05),
            },
            friction: FrictionParams {
                fv: Vector3::new(2.0, 4.0, 4.0),
                fc: Vector3::new(8.0, 16.0, 8.0),
                model: FrictionModel::Tanh,
                v_eps: 1e-2,
            },
            g: 9.81,
            u_max: 40.0,
        }
    }

    /// Refuses a set that no physical arm has, naming the first offending
    /// parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        let l = &self.links;
        positive("d1", l.d1)?;
        positive("a2", l.a2)?;
        positive("a3", l.a3)?;
        each("m", &l.m, positive)?;
        each("lc", &l.lc, finite)?;
        each("Ixx", &l.ixx, non_negative)?;
        each("Iyy", &l.iyy, non_negative)?;
        each("Izz", &l.izz, non_negative)?;
        for i in 0..3 {
            let (a, b, c) = (l.ixx[i], l.iyy[i], l.izz[i]);
            // Principal moments of a real body satisfy the triangle
            // inequality (each is a sum of two second moments of mass).
            let slack = 1e-12 * (a + b + c);
            if a + b < c - slack || b + c < a - slack || a + c < b - slack {
                return Err(ParamError::new(
                    ParamName::element("Ixx, Iyy, Izz", i),
                    Violation::Triangle([a, b, c]),
                ));
            }
        }
        let m = &self.motors;
        each("R", &m.resistance, positive)?;
        each("L", &m.inductance, positive)?;
        each("Kb", &m.kb, positive)?;
        each("Km", &m.km, positive)?;
        each("Jm", &m.jm, non_negative)?;
        each("Bm", &m.bm, non_negative)?;
        each("r", &m.gear, positive)?;
        let f = &self.friction;
        each("Fv", &f.fv, non_negative)?;
        each("Fc", &f.fc, non_negative)?;
        positive("v_eps", f.v_eps)?;
        non_negative("g", self.g)?;
        positive("u_max", self.u_max)?;
        Ok(())
    }

    /// Joint-side reflected rotor inertia `Jm / r^2`.
    pub fn reflected_inertia(&self) -> Vector3<f64> {
        self.motors
            .jm
            .component_div(&self.motors.gear.component_mul(&self.motors.gear))
    }

    /// Joint-side reflected rotor damping `Bm / r^2`.
    pub fn reflected_damping(&self) -> Vector3<f64> {
        self.motors
            .bm
            .component_div(&self.motors.gear.component_mul(&self.motors.gear))
    }

    /// Joint torque per ampere, `Km / r`.
    pub fn torque_per_amp(&self) -> Vector3<f64> {
        self.motors.km.component_div(&self.motors.gear)
    }

    /// Joint-side back-EMF per rad/s of joint speed, `Kb / r`.
    pub fn emf_per_joint_speed(&self) -> Vector3<f64> {
        self.motors.kb.component_div(&self.motors.gear)
    }

    /// Torque limit of the ideal current-controlled drive of torque mode:
    /// the stall torque at the supply limit, `(Km / r) u_max / R`.
    pub fn tau_max(&self) -> Vector3<f64> {
        self.torque_per_amp()
            .component_div(&self.motors.resistance)
            .scale(self.u_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid_and_tau_max_is_the_documented_one() {
        let p = ArmParams::paper_default();
        p.validate().unwrap();
        // docs/physics.md: 137.9 N m.
        assert!((p.tau_max()[0] - 0.35 / 0.05 * 40.0 / 2.03).abs() < 1e-12);
        assert!((p.tau_max()[0] - 137.93).abs() < 0.01);
    }

    #[test]
    fn impossible_sets_are_refused_by_name() {
        type Mutation = Box<dyn Fn(&mut ArmParams)>;
        let cases: Vec<(&str, Mutation)> = vec![
            ("m[2]", Box::new(|p| p.links.m[1] = 0.0)),
            ("R[3]", Box::new(|p| p.motors.resistance[2] = -1.0)),
            ("L[1]", Box::new(|p| p.motors.inductance[0] = 0.0)),
            ("r[2]", Box::new(|p| p.motors.gear[1] = 0.0)),
            ("Ixx[1]", Box::new(|p| p.links.ixx[0] = -1e-3)),
            ("Jm[3]", Box::new(|p| p.motors.jm[2] = f64::NAN)),
            (
                "Ixx[2], Iyy[2], Izz[2]",
                Box::new(|p| {
                    p.links.ixx[1] = 1.0;
                    p.links.iyy[1] = 0.1;
                    p.links.izz[1] = 0.1;
                }),
            ),
            ("a3", Box::new(|p| p.links.a3 = f64::INFINITY)),
            ("u_max", Box::new(|p| p.u_max = 0.0)),
        ];
        for (name, mutate) in cases {
            let mut p = ArmParams::paper_default();
            mutate(&mut p);
            let e = p.validate().unwrap_err();
            assert_eq!(e.name.to_string(), name, "{e}");
            assert!(e.to_string().contains(name));
        }
    }
}
