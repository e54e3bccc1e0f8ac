//! ArmPlant: the adapter between the FMI layer and [`afsmc_model::physics`].
//! The variable table below is the FMU's public interface (DESIGN section 6)
//! and drives runtime get/set, modelDescription.xml and the GUID.
//!
//! Semantics: the plant integrates its ODE over [t, t + h] with the inputs
//! held (zero-order hold). Its outputs are functions of the state only, so
//! under `<Outputs>` they depend on no input (`dependencies=""`); in
//! Initialization Mode they follow from the initial state and geometry
//! parameters. In torque mode the current output is the ideal drive's
//! `r sat(tau) / Km` after the first step and `I0` before it.
//!
//! `u_motor` is the terminal voltage at the end of the last step, with the
//! inputs held over it ([`Plant::terminal_voltage`]); before the first
//! step, `R I0 + (Kb/r) qd0` (the voltage that holds the initial current at
//! the initial speed), so it too depends on no input. In actuation 3 the
//! current loops' integrators are part of the FMU state.

use super::common;
use crate::Vec3Values;
use afsmc_fmi2::units::*;
use afsmc_fmi2::{indexed, FmuModel, ModelError, ModelInfo, Table, Values, Variable};
use afsmc_model::physics::{
    Actuation, ArmParams, DisturbanceProfile, DriveParams, Elbow, FrictionModel,
    IntegratorSettings, JointState, Method, Plant, PlantConfig, PlantInputs, PlantSnapshot,
};
use nalgebra::Vector3;

// Real value references (the order of the table below).
pub const U: usize = 0;
pub const TAU: usize = 3;
pub const D_U: usize = 6;
pub const D_TAU: usize = 9;
pub const X: usize = 12;
pub const Q: usize = 15;
pub const QD: usize = 18;
pub const I: usize = 21;
pub const D1: usize = 24;
pub const A2: usize = 25;
pub const A3: usize = 26;
pub const M: usize = 27;
pub const LC: usize = 30;
pub const IXX: usize = 33;
pub const IYY: usize = 36;
pub const IZZ: usize = 39;
pub const R: usize = 42;
pub const L: usize = 45;
pub const KB: usize = 48;
pub const KM: usize = 51;
pub const JM: usize = 54;
pub const BM: usize = 57;
pub const GEAR: usize = 60;
pub const FV: usize = 63;
pub const FC: usize = 66;
pub const V_EPS: usize = 69;
pub const G: usize = 70;
pub const U_MAX: usize = 71;
pub const Q0: usize = 72;
pub const QD0: usize = 75;
pub const I0: usize = 78;
pub const DIST_FRACTION: usize = 81;
pub const RTOL: usize = 82;
pub const ATOL: usize = 83;
pub const H_MAX: usize = 84;
pub const TAU_MAX: usize = 85;
pub const U_MOTOR: usize = 88;
pub const DRIVE_BANDWIDTH: usize = 91;
pub const DRIVE_R: usize = 94;
pub const DRIVE_L: usize = 97;
pub const N_REAL: usize = 100;
// Integer value references.
pub const ACTUATION: usize = 0;
pub const DIST_PROFILE: usize = 1;
pub const FRICTION_MODEL: usize = 2;
pub const INTEGRATOR: usize = 3;
pub const RK4_SUBSTEPS: usize = 4;
pub const MAX_STEPS: usize = 5;

/// The design brief's default initial state: elbow-up inverse kinematics of
/// the reference path's start Xd(0) = (0.7, 0, 0.3) m, plus
/// (0.05, -0.05, 0.05) rad, so that the initial transient shows.
pub fn default_q0() -> Vector3<f64> {
    let arm = ArmParams::paper_default();
    let geo = afsmc_model::physics::Geometry {
        d1: arm.links.d1,
        a2: arm.links.a2,
        a3: arm.links.a3,
    };
    let q = geo
        .inverse(&Vector3::new(0.7, 0.0, 0.3), Elbow::Up)
        .expect("Xd(0) is inside the default arm's reach");
    q + Vector3::new(0.05, -0.05, 0.05)
}

/// The running plant.
pub struct ArmPlant {
    plant: Plant,
}

fn config_from(v: &Values) -> Result<PlantConfig, ModelError> {
    let ints = &v.int;
    let actuation = Actuation::from_code(ints[ACTUATION])
        .ok_or_else(|| ModelError::on("actuation", "unknown code"))?;
    let disturbance = DisturbanceProfile::from_code(ints[DIST_PROFILE])
        .ok_or_else(|| ModelError::on("dist_profile", "unknown code"))?;
    let friction_model = FrictionModel::from_code(ints[FRICTION_MODEL])
        .ok_or_else(|| ModelError::on("friction_model", "unknown code"))?;
    // A negative sub-step count becomes 0, which validation refuses by name.
    let substeps = u32::try_from(ints[RK4_SUBSTEPS]).unwrap_or(0);
    let method = Method::from_code(ints[INTEGRATOR], substeps, v.real[RTOL], v.real[ATOL])
        .ok_or_else(|| ModelError::on("integrator", "unknown code"))?;
    let mut arm = ArmParams::paper_default();
    arm.links.d1 = v.real[D1];
    arm.links.a2 = v.real[A2];
    arm.links.a3 = v.real[A3];
    arm.links.m = v.vec3(M);
    arm.links.lc = v.vec3(LC);
    arm.links.ixx = v.vec3(IXX);
    arm.links.iyy = v.vec3(IYY);
    arm.links.izz = v.vec3(IZZ);
    arm.motors.resistance = v.vec3(R);
    arm.motors.inductance = v.vec3(L);
    arm.motors.kb = v.vec3(KB);
    arm.motors.km = v.vec3(KM);
    arm.motors.jm = v.vec3(JM);
    arm.motors.bm = v.vec3(BM);
    arm.motors.gear = v.vec3(GEAR);
    arm.friction.fv = v.vec3(FV);
    arm.friction.fc = v.vec3(FC);
    arm.friction.model = friction_model;
    arm.friction.v_eps = v.real[V_EPS];
    arm.g = v.real[G];
    arm.u_max = v.real[U_MAX];
    Ok(PlantConfig {
        arm,
        actuation,
        drive: DriveParams {
            bandwidth: v.vec3(DRIVE_BANDWIDTH),
            resistance: v.vec3(DRIVE_R),
            inductance: v.vec3(DRIVE_L),
        },
        disturbance,
        dist_fraction: v.real[DIST_FRACTION],
        integrator: IntegratorSettings {
            method,
            h_max: v.real[H_MAX],
            max_steps: u32::try_from(ints[MAX_STEPS]).unwrap_or(0),
        },
        initial: JointState {
            q: v.vec3(Q0),
            qd: v.vec3(QD0),
            i: v.vec3(I0),
        },
    })
}

/// `u_motor` before the first step: `R I0 + (Kb/r) qd0`.
fn initial_u_motor(v: &Values) -> Vector3<f64> {
    Vector3::from_fn(|i, _| {
        v.real[R + i] * v.real[I0 + i] + v.real[KB + i] / v.real[GEAR + i] * v.real[QD0 + i]
    })
}

fn write_state(v: &mut Values, x: &Vector3<f64>, s: &JointState) {
    v.set_vec3(X, x);
    v.set_vec3(Q, &s.q);
    v.set_vec3(QD, &s.qd);
    v.set_vec3(I, &s.i);
}

impl FmuModel for ArmPlant {
    const STATE_LEN: usize = 14;

    fn info() -> ModelInfo {
        common::model_info(
            "ArmPlant",
            "3-DOF articulated arm driven by three PMDC motors through gears, with friction and \
             external disturbance; voltage-driven (actuation = 1) or torque-driven (actuation = 2: \
             ideal drive, 3: PI current loop, 4: open-loop voltage drive)",
            "The plant of Wang (2025): rigid-body dynamics of a 3-DOF elbow arm (standard DH), \
             three permanent-magnet DC motors with gears, viscous and regularised Coulomb friction, \
             a built-in disturbance profile and external disturbance inputs.",
        )
    }

    fn table() -> Table {
        let d = ArmParams::paper_default();
        let (l, mo, f) = (&d.links, &d.motors, &d.friction);
        let q0 = default_q0();
        let mut t = Table::new();
        common::real3(
            &mut t,
            U,
            "u",
            "Motor voltage command (voltage mode; saturated at u_max by the plant), joint",
            |v, _| v.unit(&VOLT).nominal(10.0).input(0.0),
        );
        common::real3(
            &mut t,
            TAU,
            "tau",
            "Joint torque command (actuation 2, saturated at tau_max; 3 and 4, through the drive), joint",
            |v, _| v.unit(&NEWTON_METRE).nominal(10.0).input(0.0),
        );
        common::real3(
            &mut t,
            D_U,
            "d_u",
            "External voltage disturbance added after saturation (actuation 1, 3 and 4), motor",
            |v, _| v.unit(&VOLT).input(0.0),
        );
        common::real3(
            &mut t,
            D_TAU,
            "d_tau",
            "External torque disturbance added after saturation (torque mode), joint",
            |v, _| v.unit(&NEWTON_METRE).input(0.0),
        );
        let geo_deps = |i: usize| {
            let mut v: Vec<String> = vec!["d1".into(), "a2".into(), "a3".into()];
            v.extend((0..3).map(|k| indexed("q0", k)));
            let _ = i;
            v
        };
        common::real3(
            &mut t,
            X,
            "X",
            "End-effector position in the base frame, axis",
            |v, i| v.unit(&METRE).nominal(0.5).output(geo_deps(i)),
        );
        common::real3(&mut t, Q, "q", "Joint position, joint", |v, i| {
            v.unit(&RAD).output([indexed("q0", i)])
        });
        common::real3(&mut t, QD, "qd", "Joint velocity, joint", |v, i| {
            v.unit(&RAD_PER_SECOND).output([indexed("qd0", i)])
        });
        common::real3(&mut t, I, "I", "Motor current, motor", |v, i| {
            v.unit(&AMPERE).output([indexed("I0", i)])
        });
        common::positive(
            &mut t,
            D1,
            "d1",
            "Link 1 offset along z0 (DH d1)",
            &METRE,
            l.d1,
        );
        common::positive(&mut t, A2, "a2", "Link 2 length (DH a2)", &METRE, l.a2);
        common::positive(&mut t, A3, "a3", "Link 3 length (DH a3)", &METRE, l.a3);
        common::positive3(&mut t, M, "m", "Mass of link", &KG, &l.m);
        common::nonnegative3(
            &mut t,
            LC,
            "lc",
            "Centre of mass distance from joint along the link, link",
            &METRE,
            &l.lc,
        );
        common::nonnegative3(
            &mut t,
            IXX,
            "Ixx",
            "Principal inertia about x of DH frame at the centre of mass, link",
            &KG_M2,
            &l.ixx,
        );
        common::nonnegative3(
            &mut t,
            IYY,
            "Iyy",
            "Principal inertia about y of DH frame at the centre of mass, link",
            &KG_M2,
            &l.iyy,
        );
        common::nonnegative3(
            &mut t,
            IZZ,
            "Izz",
            "Principal inertia about z of DH frame at the centre of mass, link",
            &KG_M2,
            &l.izz,
        );
        common::positive3(
            &mut t,
            R,
            "R",
            "Armature resistance, motor",
            &OHM,
            &mo.resistance,
        );
        common::positive3(
            &mut t,
            L,
            "L",
            "Armature inductance, motor",
            &HENRY,
            &mo.inductance,
        );
        common::positive3(
            &mut t,
            KB,
            "Kb",
            "Back-EMF constant (motor side), motor",
            &V_S_PER_RAD,
            &mo.kb,
        );
        common::positive3(
            &mut t,
            KM,
            "Km",
            "Torque constant (motor side), motor",
            &NM_PER_A,
            &mo.km,
        );
        common::nonnegative3(
            &mut t,
            JM,
            "Jm",
            "Rotor inertia (motor side), motor",
            &KG_M2,
            &mo.jm,
        );
        common::nonnegative3(
            &mut t,
            BM,
            "Bm",
            "Rotor viscous damping (motor side), motor",
            &NM_S_PER_RAD,
            &mo.bm,
        );
        common::real3(
            &mut t,
            GEAR,
            "r",
            "Gear ratio qd / thetad_m (dimensionless, at most 1), joint",
            |v, i| v.above(0.0).max(1.0).parameter(mo.gear[i]),
        );
        common::nonnegative3(
            &mut t,
            FV,
            "Fv",
            "Viscous friction coefficient (joint side), joint",
            &NM_S_PER_RAD,
            &f.fv,
        );
        common::nonnegative3(
            &mut t,
            FC,
            "Fc",
            "Coulomb friction level (joint side), joint",
            &NEWTON_METRE,
            &f.fc,
        );
        common::positive(
            &mut t,
            V_EPS,
            "v_eps",
            "Velocity scale of the regularised Coulomb sign function",
            &RAD_PER_SECOND,
            f.v_eps,
        );
        common::nonnegative(&mut t, G, "g", "Gravity along -z0", &METRE_PER_SECOND2, d.g);
        common::positive(
            &mut t,
            U_MAX,
            "u_max",
            "Supply limit: the plant applies sat(u, u_max)",
            &VOLT,
            d.u_max,
        );
        common::real3(&mut t, Q0, "q0", "Initial joint position, joint", |v, i| {
            v.unit(&RAD).parameter(q0[i])
        });
        common::real3(
            &mut t,
            QD0,
            "qd0",
            "Initial joint velocity, joint",
            |v, _| v.unit(&RAD_PER_SECOND).parameter(0.0),
        );
        common::real3(&mut t, I0, "I0", "Initial motor current, motor", |v, _| {
            v.unit(&AMPERE).parameter(0.0)
        });
        t.push_at(
            DIST_FRACTION,
            Variable::real(
                "dist_fraction",
                "Peak of the built-in disturbance as a fraction of u_max (actuation 1, 3, 4) or tau_max (actuation 2), dimensionless",
            )
            .min(0.0)
            .parameter(0.25),
        );
        t.push_at(
            RTOL,
            Variable::real("rtol", "Relative error tolerance of the adaptive integrators (integrator = 2 to 5), dimensionless")
                .above(0.0)
                .parameter(1e-8),
        );
        t.push_at(
            ATOL,
            Variable::real(
                "atol",
                "Absolute error tolerance of the adaptive integrators (integrator = 2 to 5), in the units of each state (dimensionless number)",
            )
            .above(0.0)
            .parameter(1e-8),
        );
        common::positive(
            &mut t,
            H_MAX,
            "h_max",
            "Largest internal step of the adaptive integrator",
            &SECOND,
            1e-3,
        );
        common::real3(
            &mut t,
            TAU_MAX,
            "tau_max",
            "Torque limit of the ideal drive of torque mode, (Km/r) u_max / R, joint",
            |v, i| {
                v.unit(&NEWTON_METRE).calculated_parameter([
                    indexed("Km", i),
                    indexed("r", i),
                    indexed("R", i),
                    "u_max".into(),
                ])
            },
        );
        common::real3(
            &mut t,
            U_MOTOR,
            "u_motor",
            "Voltage at the motor terminals after saturation and disturbance, at the end of the \
             last step (actuation 2: R I + (Kb/r) qd, the voltage the reported current would need, \
             for plotting only), motor",
            |v, i| {
                v.unit(&VOLT).output([
                    indexed("R", i),
                    indexed("I0", i),
                    indexed("Kb", i),
                    indexed("r", i),
                    indexed("qd0", i),
                ])
            },
        );
        common::real3(
            &mut t,
            DRIVE_BANDWIDTH,
            "drive_bandwidth",
            "Current-loop bandwidth of the PI drive of actuation 3 (Kp = 2 pi bandwidth drive_L, \
             Ki = 2 pi bandwidth drive_R: pole-zero cancellation), motor",
            |v, _| v.unit(&HERTZ).above(0.0).parameter(1000.0),
        );
        common::positive3(
            &mut t,
            DRIVE_R,
            "drive_R",
            "The drive's nominal armature resistance (actuation 3: PI tuning; 4: the inverse model \
             drive_R r tau / Km + Kb qd / r), motor",
            &OHM,
            &mo.resistance,
        );
        common::positive3(
            &mut t,
            DRIVE_L,
            "drive_L",
            "The drive's nominal armature inductance (actuation 3: PI tuning), motor",
            &HENRY,
            &mo.inductance,
        );
        common::integer(
            &mut t,
            ACTUATION,
            "actuation",
            "Actuation mode: 1 = motor voltages u (the paper), 2 = joint torques tau through an \
             ideal current drive (baseline), 3 = tau through a PI current loop per motor \
             (I_ref = r tau / Km, saturated at u_max, back-calculation anti-windup), 4 = tau through the open-loop \
             voltage drive drive_R r tau / Km + Kb qd / r saturated at u_max; in 1, 3 and 4 the \
             disturbances are volts",
            1.0,
            4.0,
            1.0,
        );
        common::integer(&mut t, DIST_PROFILE, "dist_profile", "Built-in disturbance: 0 = none, 1 = smooth pulses (one joint at a time, from t = 2.5 s), 2 = 0.5 Hz sinusoid on every joint", 0.0, 2.0, 1.0);
        common::integer(
            &mut t,
            FRICTION_MODEL,
            "friction_model",
            "Coulomb sign regularisation: 1 = Fc tanh(qd / v_eps), 2 = Fc clamp(qd / v_eps, -1, 1)",
            1.0,
            2.0,
            f.model.code() as f64,
        );
        common::integer(&mut t, INTEGRATOR, "integrator", "Integrator: 1 = RK4 with rk4_substeps fixed sub-steps, 2 = Dormand-Prince 5(4), \
                 3 = Bogacki-Shampine 3(2), 4 = Rosenbrock-W ROS34PW2 (linearly implicit: for stiff \
                 friction, small v_eps), 5 = Tsitouras 5(4); 2 to 5 with rtol, atol, h_max", 1.0, 5.0, 5.0);
        common::integer(
            &mut t,
            RK4_SUBSTEPS,
            "rk4_substeps",
            "RK4 sub-steps per communication step (integrator = 1)",
            1.0,
            1e6,
            4.0,
        );
        common::integer(
            &mut t,
            MAX_STEPS,
            "max_steps",
            "Most internal steps of the adaptive integrator per communication step",
            1.0,
            1e9,
            100_000.0,
        );
        t
    }

    fn initial_outputs(v: &mut Values, _t0: f64) -> Result<(), ModelError> {
        let geo = afsmc_model::physics::Geometry {
            d1: v.real[D1],
            a2: v.real[A2],
            a3: v.real[A3],
        };
        let s = JointState {
            q: v.vec3(Q0),
            qd: v.vec3(QD0),
            i: v.vec3(I0),
        };
        write_state(v, &geo.forward(&s.q), &s);
        let u_motor = initial_u_motor(v);
        if let Some(i) = u_motor.iter().position(|x| !x.is_finite()) {
            return Err(ModelError::on(
                indexed("u_motor", i),
                "is not finite: r must be > 0 and R, I0, Kb, qd0 finite",
            ));
        }
        v.set_vec3(U_MOTOR, &u_motor);
        let tau_max = Vector3::from_fn(|i, _| {
            v.real[KM + i] / v.real[GEAR + i] * v.real[U_MAX] / v.real[R + i]
        });
        if let Some(i) = tau_max.iter().position(|x| !x.is_finite()) {
            return Err(ModelError::on(
                indexed("tau_max", i),
                "is not finite: R and r must be > 0",
            ));
        }
        v.set_vec3(TAU_MAX, &tau_max);
        Ok(())
    }

    fn start(v: &mut Values, t0: f64) -> Result<Self, ModelError> {
        let cfg = config_from(v)?;
        let mut plant = Plant::new(cfg).map_err(crate::param_error)?;
        plant.reset(t0);
        v.set_vec3(TAU_MAX, &plant.config().arm.tau_max());
        write_state(v, &plant.position(), plant.state());
        v.set_vec3(U_MOTOR, &initial_u_motor(v));
        Ok(ArmPlant { plant })
    }

    fn do_step(&mut self, v: &mut Values, _t: f64, h: f64) -> Result<(), ModelError> {
        let inputs = PlantInputs {
            u: v.vec3(U),
            tau: v.vec3(TAU),
            d_u: v.vec3(D_U),
            d_tau: v.vec3(D_TAU),
        };
        self.plant
            .step(&inputs, h)
            .map_err(|e| ModelError::new(e.to_string()))?;
        let x = self.plant.position();
        if !x.iter().all(|c| c.is_finite()) {
            return Err(ModelError::on(
                "X",
                "end-effector position became non-finite",
            ));
        }
        write_state(v, &x, self.plant.state());
        v.set_vec3(U_MOTOR, &self.plant.terminal_voltage(&inputs));
        Ok(())
    }

    fn save(&self, out: &mut [f64]) {
        let s = self.plant.snapshot();
        out[0] = s.time;
        out[1..4].copy_from_slice(s.state.q.as_slice());
        out[4..7].copy_from_slice(s.state.qd.as_slice());
        out[7..10].copy_from_slice(s.state.i.as_slice());
        out[10] = s.h_next;
        out[11..14].copy_from_slice(s.drive_integral.as_slice());
    }

    fn load(&mut self, s: &[f64]) -> Result<(), ModelError> {
        if s.len() != Self::STATE_LEN || !s.iter().all(|x| x.is_finite()) {
            return Err(ModelError::new(
                "plant state vector has the wrong length or is not finite",
            ));
        }
        let v3 = |k: usize| Vector3::new(s[k], s[k + 1], s[k + 2]);
        self.plant.restore(&PlantSnapshot {
            time: s[0],
            state: JointState {
                q: v3(1),
                qd: v3(4),
                i: v3(7),
            },
            drive_integral: v3(11),
            h_next: s[10],
        });
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_legal_and_matches_the_constants() {
        let t = ArmPlant::table();
        assert!(t.lint().is_empty(), "{:#?}", t.lint());
        assert_eq!(t.reals.len(), N_REAL);
        assert_eq!(t.ints.len(), MAX_STEPS + 1);
        for (vr, name) in [
            (U, "u[1]"),
            (X + 2, "X[3]"),
            (I0 + 1, "I0[2]"),
            (TAU_MAX, "tau_max[1]"),
            (H_MAX, "h_max"),
        ] {
            assert_eq!(t.real(vr).unwrap().name, name);
        }
    }

    #[test]
    fn start_values_build_the_default_plant() {
        let t = ArmPlant::table();
        let mut v = t.start_values();
        let cfg = config_from(&v).unwrap();
        let mut want = PlantConfig::default();
        want.initial.q = default_q0();
        want.disturbance = DisturbanceProfile::SmoothPulses;
        assert_eq!(cfg, want);
        let m = ArmPlant::start(&mut v, 0.0).unwrap();
        assert_eq!(v.vec3(Q), default_q0());
        assert_eq!(v.vec3(X), m.plant.position());
        assert!((v.real[TAU_MAX] - 137.93).abs() < 0.01);
    }

    #[test]
    fn impossible_parameter_set_is_refused_by_name() {
        let t = ArmPlant::table();
        let mut v = t.start_values();
        v.real[M + 1] = 0.0;
        let e = ArmPlant::start(&mut v, 0.0).err().unwrap();
        assert_eq!(e.variable.as_deref(), Some("m[2]"));
    }

    #[test]
    fn step_matches_the_physics_directly() {
        let t = ArmPlant::table();
        let mut v = t.start_values();
        let mut fmu = ArmPlant::start(&mut v, 0.0).unwrap();
        let mut direct = Plant::new(config_from(&v).unwrap()).unwrap();
        v.set_vec3(U, &Vector3::new(3.0, 10.0, -4.0));
        let inputs = PlantInputs {
            u: Vector3::new(3.0, 10.0, -4.0),
            ..Default::default()
        };
        for k in 0..20 {
            fmu.do_step(&mut v, k as f64 * 1e-3, 1e-3).unwrap();
            direct.step(&inputs, 1e-3).unwrap();
        }
        assert_eq!(v.vec3(Q), direct.state().q);
        assert_eq!(v.vec3(I), direct.state().i);
        let mut s = vec![0.0; ArmPlant::STATE_LEN];
        fmu.save(&mut s);
        let mut other = ArmPlant::start(&mut t.start_values(), 0.0).unwrap();
        other.load(&s).unwrap();
        assert_eq!(other.plant.snapshot(), fmu.plant.snapshot());
    }
}
