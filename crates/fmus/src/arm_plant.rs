//! ArmPlant: the adapter between the FMI layer and [`afsmc_model::physics`].
//! The variable table below is the FMU's public interface (README, "The FMUs' interfaces")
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
use afsmc_fmi2::declare::{der, var, Int, Real, Real3};
use afsmc_fmi2::units::*;
use afsmc_fmi2::{
    indexed, ContinuousModel, FmuModel, ModelError, ModelExchangeInfo, ModelInfo, Table, Values,
};
use afsmc_model::physics::{
    default_q0, Actuation, ArmParams, DisturbanceProfile, DriveParams, DriveStateVector,
    FrictionModel, IntegratorSettings, JointState, Method, Plant, PlantConfig, PlantInputs,
    PlantSnapshot, EVENT_INDICATORS,
};
use nalgebra::Vector3;

/// Element `i` of each of the vector rows `names`: what element `i` of a
/// per-joint output is computed from.
fn elements(names: &[&str], i: usize) -> Vec<String> {
    names.iter().map(|n| indexed(n, i)).collect()
}

/// Every element of each of the vector rows `names`.
fn all_elements(names: &[&str]) -> Vec<String> {
    (0..3).flat_map(|i| elements(names, i)).collect()
}

/// What `der(qd[i])` depends on: D, C and G depend on q2 and q3 only; the
/// Coriolis torques on every velocity; the mass matrix couples joints 2
/// and 3 (not 1: docs/physics.md), so joint 1's acceleration sees its own
/// current and joints 2 and 3 each other's.
fn acceleration_dependencies(i: usize) -> Vec<String> {
    let mut d = vec!["q[2]".to_owned(), "q[3]".to_owned()];
    d.extend(all_elements(&["qd"]));
    match i {
        0 => d.push("I[1]".into()),
        _ => d.extend(["I[2]".to_owned(), "I[3]".to_owned()]),
    }
    d
}

afsmc_fmi2::variables! {
    fn variables() {
        let arm = ArmParams::paper_default();
        let (links, motors, friction) = (&arm.links, &arm.motors, &arm.friction);
    }
    VOLTAGE: Real3 = var("u", "Motor voltage command (voltage mode; saturated at u_max by the plant), joint")
        .unit(&VOLT).nominal(10.0).input([0.0; 3]);
    TORQUE: Real3 = var("tau",
        "Joint torque command (actuation 2, saturated at tau_max; 3 and 4, through the drive), joint")
        .unit(&NEWTON_METRE).nominal(10.0).input([0.0; 3]);
    VOLTAGE_DISTURBANCE: Real3 = var("d_u",
        "External voltage disturbance added after saturation (actuation 1, 3 and 4), motor")
        .unit(&VOLT).input([0.0; 3]);
    TORQUE_DISTURBANCE: Real3 = var("d_tau",
        "External torque disturbance added after saturation (torque mode), joint")
        .unit(&NEWTON_METRE).input([0.0; 3]);
    POSITION: Real3 = var("X", "End-effector position in the base frame, axis")
        .unit(&METRE).nominal(0.5).output()
        .initial_dependencies(|_| ["d1", "a2", "a3", "q0[1]", "q0[2]", "q0[3]"].map(String::from).into())
        .depends_on(|_| all_elements(&["q"]));
    JOINT_POSITION: Real3 = var("q", "Joint position, joint").unit(&RAD).output().state()
        .initial_dependencies(|i| elements(&["q0"], i))
        .depends_on(|i| elements(&["q"], i));
    JOINT_VELOCITY: Real3 = var("qd", "Joint velocity, joint").unit(&RAD_PER_SECOND).output().state()
        .initial_dependencies(|i| elements(&["qd0"], i))
        .depends_on(|i| elements(&["qd"], i));
    CURRENT: Real3 = var("I", "Motor current, motor").unit(&AMPERE).output().state()
        .initial_dependencies(|i| elements(&["I0"], i))
        .depends_on(|i| elements(&["I"], i));
    LINK1_OFFSET: Real = var("d1", "Link 1 offset along z0 (DH d1)").unit(&METRE).above(0.0).parameter(links.d1);
    LINK2_LENGTH: Real = var("a2", "Link 2 length (DH a2)").unit(&METRE).above(0.0).parameter(links.a2);
    LINK3_LENGTH: Real = var("a3", "Link 3 length (DH a3)").unit(&METRE).above(0.0).parameter(links.a3);
    MASS: Real3 = var("m", "Mass of link").unit(&KG).above(0.0).parameter(links.m);
    MASS_CENTRE: Real3 = var("lc", "Centre of mass distance from joint along the link, link")
        .unit(&METRE).min(0.0).parameter(links.lc);
    INERTIA_XX: Real3 = var("Ixx", "Principal inertia about x of DH frame at the centre of mass, link")
        .unit(&KG_M2).min(0.0).parameter(links.ixx);
    INERTIA_YY: Real3 = var("Iyy", "Principal inertia about y of DH frame at the centre of mass, link")
        .unit(&KG_M2).min(0.0).parameter(links.iyy);
    INERTIA_ZZ: Real3 = var("Izz", "Principal inertia about z of DH frame at the centre of mass, link")
        .unit(&KG_M2).min(0.0).parameter(links.izz);
    RESISTANCE: Real3 = var("R", "Armature resistance, motor").unit(&OHM).above(0.0).parameter(motors.resistance);
    INDUCTANCE: Real3 = var("L", "Armature inductance, motor").unit(&HENRY).above(0.0).parameter(motors.inductance);
    BACK_EMF: Real3 = var("Kb", "Back-EMF constant (motor side), motor")
        .unit(&V_S_PER_RAD).above(0.0).parameter(motors.kb);
    TORQUE_CONSTANT: Real3 = var("Km", "Torque constant (motor side), motor")
        .unit(&NM_PER_A).above(0.0).parameter(motors.km);
    ROTOR_INERTIA: Real3 = var("Jm", "Rotor inertia (motor side), motor")
        .unit(&KG_M2).min(0.0).parameter(motors.jm);
    ROTOR_DAMPING: Real3 = var("Bm", "Rotor viscous damping (motor side), motor")
        .unit(&NM_S_PER_RAD).min(0.0).parameter(motors.bm);
    GEAR: Real3 = var("r", "Gear ratio qd / thetad_m (dimensionless, at most 1), joint")
        .above(0.0).max(1.0).parameter(motors.gear);
    VISCOUS_FRICTION: Real3 = var("Fv", "Viscous friction coefficient (joint side), joint")
        .unit(&NM_S_PER_RAD).min(0.0).parameter(friction.fv);
    COULOMB_FRICTION: Real3 = var("Fc", "Coulomb friction level (joint side), joint")
        .unit(&NEWTON_METRE).min(0.0).parameter(friction.fc);
    COULOMB_SCALE: Real = var("v_eps", "Velocity scale of the regularised Coulomb sign function")
        .unit(&RAD_PER_SECOND).above(0.0).parameter(friction.v_eps);
    GRAVITY: Real = var("g", "Gravity along -z0").unit(&METRE_PER_SECOND2).min(0.0).parameter(arm.g);
    VOLTAGE_LIMIT: Real = var("u_max", "Supply limit: the plant applies sat(u, u_max)")
        .unit(&VOLT).above(0.0).parameter(arm.u_max);
    INITIAL_POSITION: Real3 = var("q0", "Initial joint position, joint").unit(&RAD).parameter(default_q0());
    INITIAL_VELOCITY: Real3 = var("qd0", "Initial joint velocity, joint").unit(&RAD_PER_SECOND).parameter([0.0; 3]);
    INITIAL_CURRENT: Real3 = var("I0", "Initial motor current, motor").unit(&AMPERE).parameter([0.0; 3]);
    DISTURBANCE_FRACTION: Real = var("dist_fraction",
        "Peak of the built-in disturbance as a fraction of u_max (actuation 1, 3, 4) or tau_max (actuation 2), dimensionless")
        .min(0.0).parameter(0.25);
    RELATIVE_TOLERANCE: Real = var("rtol",
        "Relative error tolerance of the adaptive integrators (integrator = 2 to 5), dimensionless")
        .above(0.0).parameter(1e-8);
    ABSOLUTE_TOLERANCE: Real = var("atol",
        "Absolute error tolerance of the adaptive integrators (integrator = 2 to 5), in the units of each state (dimensionless number)")
        .above(0.0).parameter(1e-8);
    MAX_STEP: Real = var("h_max", "Largest internal step of the adaptive integrator")
        .unit(&SECOND).above(0.0).parameter(1e-3);
    TORQUE_LIMIT: Real3 = var("tau_max", "Torque limit of the ideal drive of torque mode, (Km/r) u_max / R, joint")
        .unit(&NEWTON_METRE).calculated_parameter(|i| [elements(&["Km", "r", "R"], i), vec!["u_max".into()]].concat());
    MOTOR_VOLTAGE: Real3 = var("u_motor",
        "Voltage at the motor terminals after saturation and disturbance, at the end of the \
         last step (actuation 2: R I + (Kb/r) qd, the voltage the reported current would need, \
         for plotting only), motor")
        .unit(&VOLT).output()
        .initial_dependencies(|i| elements(&["R", "I0", "Kb", "r", "qd0"], i))
        .depends_on(|i| elements(&["u", "d_u", "tau", "qd", "I", "xi"], i));
    DRIVE_BANDWIDTH: Real3 = var("drive_bandwidth",
        "Current-loop bandwidth of the PI drive of actuation 3 (Kp = 2 pi bandwidth drive_L, \
         Ki = 2 pi bandwidth drive_R: pole-zero cancellation), motor")
        .unit(&HERTZ).above(0.0).parameter([1000.0; 3]);
    DRIVE_RESISTANCE: Real3 = var("drive_R",
        "The drive's nominal armature resistance (actuation 3: PI tuning; 4: the inverse model \
         drive_R r tau / Km + Kb qd / r), motor")
        .unit(&OHM).above(0.0).parameter(motors.resistance);
    DRIVE_INDUCTANCE: Real3 = var("drive_L", "The drive's nominal armature inductance (actuation 3: PI tuning), motor")
        .unit(&HENRY).above(0.0).parameter(motors.inductance);
    ACTUATION: Int = var("actuation",
        "Actuation mode: 1 = motor voltages u (the paper), 2 = joint torques tau through an \
         ideal current drive (baseline), 3 = tau through a PI current loop per motor \
         (I_ref = r tau / Km, saturated at u_max, back-calculation anti-windup), 4 = tau through the open-loop \
         voltage drive drive_R r tau / Km + Kb qd / r saturated at u_max; in 1, 3 and 4 the \
         disturbances are volts")
        .min(1.0).max(4.0).parameter(1);
    DISTURBANCE_PROFILE: Int = var("dist_profile",
        "Built-in disturbance: 0 = none, 1 = smooth pulses (one joint at a time, from t = 2.5 s), 2 = 0.5 Hz sinusoid on every joint")
        .min(0.0).max(2.0).parameter(1);
    FRICTION_MODEL: Int = var("friction_model",
        "Coulomb sign regularisation: 1 = Fc tanh(qd / v_eps), 2 = Fc clamp(qd / v_eps, -1, 1)")
        .min(1.0).max(2.0).parameter(friction.model.code());
    INTEGRATOR: Int = var("integrator",
        "Integrator: 1 = RK4 with rk4_substeps fixed sub-steps, 2 = Dormand-Prince 5(4), \
                 3 = Bogacki-Shampine 3(2), 4 = Rosenbrock-W ROS34PW2 (linearly implicit: for stiff \
                 friction, small v_eps), 5 = Tsitouras 5(4); 2 to 5 with rtol, atol, h_max")
        .min(1.0).max(5.0).parameter(5);
    RK4_SUBSTEPS: Int = var("rk4_substeps", "RK4 sub-steps per communication step (integrator = 1)")
        .min(1.0).max(1e6).parameter(4);
    MAX_STEPS: Int = var("max_steps", "Most internal steps of the adaptive integrator per communication step")
        .min(1.0).max(1e9).parameter(100_000);
    // The Model Exchange interface: the fourth row of states and the
    // derivatives, in state-vector order (q, qd, I, xi).
    DRIVE_INTEGRAL: Real3 = var("xi",
        "Integrator state of the PI current loop (actuation 3: R_drive I0 at the start; 0 in \
         actuation 1 and 4, where it is a state of zero derivative), motor")
        .unit(&VOLT).nominal(10.0).local().state();
    POSITION_RATE: Real3 = der("q", "Derivative of the joint position (Model Exchange; in \
        Co-Simulation its value at the start time), joint")
        .unit(&RAD_PER_SECOND).depends_on(|i| elements(&["qd"], i));
    VELOCITY_RATE: Real3 = der("qd", "Joint acceleration (Model Exchange; in Co-Simulation its \
        value at the start time), joint")
        .unit(&RAD_PER_SECOND2).depends_on(acceleration_dependencies);
    CURRENT_RATE: Real3 = der("I", "Derivative of the motor current (Model Exchange; in \
        Co-Simulation its value at the start time), motor")
        .unit(&AMPERE_PER_SECOND)
        .depends_on(|i| elements(&["u", "d_u", "tau", "qd", "I", "xi"], i));
    DRIVE_INTEGRAL_RATE: Real3 = der("xi", "Derivative of the current loop's integrator state \
        (Model Exchange; in Co-Simulation its value at the start time), motor")
        .unit(&VOLT_PER_SECOND)
        .depends_on(|i| elements(&["tau", "qd", "I", "xi"], i));
    // The event indicators of Model Exchange, in the order of
    // fmi2GetEventIndicators (FMI 3.0 lists them by these variables): each
    // changes sign where the right-hand side has a kink.
    FRICTION_KINK_ABOVE: Real3 = var("z_friction_above",
        "Event indicator qd / v_eps - 1: the saturated friction's kink at qd = v_eps \
         (friction_model 2; 1 with the smooth tanh), dimensionless, joint")
        .event_indicator();
    FRICTION_KINK_BELOW: Real3 = var("z_friction_below",
        "Event indicator qd / v_eps + 1: the saturated friction's kink at qd = -v_eps \
         (friction_model 2; 1 with the smooth tanh), dimensionless, joint")
        .event_indicator();
    SUPPLY_MARGIN_ABOVE: Real3 = var("z_supply_above",
        "Event indicator u_max - v, v the voltage before saturation (the input u in \
         actuation 1, the drive's command in 3 and 4; 1 in actuation 2), motor")
        .unit(&VOLT).event_indicator();
    SUPPLY_MARGIN_BELOW: Real3 = var("z_supply_below",
        "Event indicator u_max + v, v the voltage before saturation (the input u in \
         actuation 1, the drive's command in 3 and 4; 1 in actuation 2), motor")
        .unit(&VOLT).event_indicator();
}

/// The running plant.
pub struct ArmPlant {
    plant: Plant,
}

fn config_from(v: &Values) -> Result<PlantConfig, ModelError> {
    let actuation = Actuation::from_code(v[ACTUATION])
        .ok_or_else(|| ModelError::on("actuation", "unknown code"))?;
    let disturbance = DisturbanceProfile::from_code(v[DISTURBANCE_PROFILE])
        .ok_or_else(|| ModelError::on("dist_profile", "unknown code"))?;
    let friction_model = FrictionModel::from_code(v[FRICTION_MODEL])
        .ok_or_else(|| ModelError::on("friction_model", "unknown code"))?;
    // A negative sub-step count becomes 0, which validation refuses by name.
    let substeps = u32::try_from(v[RK4_SUBSTEPS]).unwrap_or(0);
    let method = Method::from_code(
        v[INTEGRATOR],
        substeps,
        v[RELATIVE_TOLERANCE],
        v[ABSOLUTE_TOLERANCE],
    )
    .ok_or_else(|| ModelError::on("integrator", "unknown code"))?;
    let mut arm = ArmParams::paper_default();
    arm.links.d1 = v[LINK1_OFFSET];
    arm.links.a2 = v[LINK2_LENGTH];
    arm.links.a3 = v[LINK3_LENGTH];
    arm.links.m = v.vec3(MASS);
    arm.links.lc = v.vec3(MASS_CENTRE);
    arm.links.ixx = v.vec3(INERTIA_XX);
    arm.links.iyy = v.vec3(INERTIA_YY);
    arm.links.izz = v.vec3(INERTIA_ZZ);
    arm.motors.resistance = v.vec3(RESISTANCE);
    arm.motors.inductance = v.vec3(INDUCTANCE);
    arm.motors.kb = v.vec3(BACK_EMF);
    arm.motors.km = v.vec3(TORQUE_CONSTANT);
    arm.motors.jm = v.vec3(ROTOR_INERTIA);
    arm.motors.bm = v.vec3(ROTOR_DAMPING);
    arm.motors.gear = v.vec3(GEAR);
    arm.friction.fv = v.vec3(VISCOUS_FRICTION);
    arm.friction.fc = v.vec3(COULOMB_FRICTION);
    arm.friction.model = friction_model;
    arm.friction.v_eps = v[COULOMB_SCALE];
    arm.g = v[GRAVITY];
    arm.u_max = v[VOLTAGE_LIMIT];
    Ok(PlantConfig {
        arm,
        actuation,
        drive: DriveParams {
            bandwidth: v.vec3(DRIVE_BANDWIDTH),
            resistance: v.vec3(DRIVE_RESISTANCE),
            inductance: v.vec3(DRIVE_INDUCTANCE),
        },
        disturbance,
        dist_fraction: v[DISTURBANCE_FRACTION],
        integrator: IntegratorSettings {
            method,
            h_max: v[MAX_STEP],
            max_steps: u32::try_from(v[MAX_STEPS]).unwrap_or(0),
        },
        initial: JointState {
            q: v.vec3(INITIAL_POSITION),
            qd: v.vec3(INITIAL_VELOCITY),
            i: v.vec3(INITIAL_CURRENT),
        },
    })
}

/// `u_motor` before the first step: `R I0 + (Kb/r) qd0`.
fn initial_u_motor(v: &Values) -> Vector3<f64> {
    let (resistance, current) = (v.vec3(RESISTANCE), v.vec3(INITIAL_CURRENT));
    let (back_emf, gear, speed) = (v.vec3(BACK_EMF), v.vec3(GEAR), v.vec3(INITIAL_VELOCITY));
    Vector3::from_fn(|i, _| resistance[i] * current[i] + back_emf[i] / gear[i] * speed[i])
}

fn write_state(v: &mut Values, x: &Vector3<f64>, s: &JointState) {
    v.set_vec3(POSITION, x);
    v.set_vec3(JOINT_POSITION, &s.q);
    v.set_vec3(JOINT_VELOCITY, &s.qd);
    v.set_vec3(CURRENT, &s.i);
}

/// The current loops' integrators at the start, as [`Plant::new`] sets
/// them: `R_drive I0` in actuation 3, zero otherwise.
fn initial_drive_integral(v: &Values) -> Vector3<f64> {
    if v[ACTUATION] == Actuation::CurrentDrive.code() {
        v.vec3(DRIVE_RESISTANCE)
            .component_mul(&v.vec3(INITIAL_CURRENT))
    } else {
        Vector3::zeros()
    }
}

fn inputs_of(v: &Values) -> PlantInputs {
    PlantInputs {
        u: v.vec3(VOLTAGE),
        tau: v.vec3(TORQUE),
        d_u: v.vec3(VOLTAGE_DISTURBANCE),
        d_tau: v.vec3(TORQUE_DISTURBANCE),
    }
}

type Row = afsmc_fmi2::declare::Handle<Real3>;

/// The continuous states' rows, in state-vector order (q, qd, I, xi), and
/// their derivatives' rows in the same order.
const STATE_ROWS: [Row; 4] = [JOINT_POSITION, JOINT_VELOCITY, CURRENT, DRIVE_INTEGRAL];
const DERIVATIVE_ROWS: [Row; 4] = [
    POSITION_RATE,
    VELOCITY_RATE,
    CURRENT_RATE,
    DRIVE_INTEGRAL_RATE,
];

/// The event indicators' rows, in the order of the model's indicators.
const INDICATORS: [Row; 4] = [
    FRICTION_KINK_ABOVE,
    FRICTION_KINK_BELOW,
    SUPPLY_MARGIN_ABOVE,
    SUPPLY_MARGIN_BELOW,
];

/// The 12 values of four rows of a per-value-reference array (the values'
/// Reals, or a directional derivative's seed).
fn gather(real: &[f64], rows: [Row; 4]) -> DriveStateVector {
    DriveStateVector::from_fn(|k, _| real[rows[k / 3].vr() + k % 3])
}

/// Writes 12 values into four rows of a per-value-reference array.
fn scatter(real: &mut [f64], rows: [Row; 4], x: &[f64]) {
    for (k, &v) in x.iter().enumerate() {
        real[rows[k / 3].vr() + k % 3] = v;
    }
}

/// The 12 continuous states (q, qd, I, xi) as the values hold them.
fn continuous_state_of(v: &Values) -> DriveStateVector {
    gather(&v.real, STATE_ROWS)
}

/// Writes the event indicators at `t` (all 1 where the plant has no
/// continuous form: the ideal torque drive).
fn write_indicators(v: &mut Values, plant: &Plant, t: f64) {
    let z = if plant.has_continuous_form() {
        plant.event_indicators(t, &continuous_state_of(v), &inputs_of(v))
    } else {
        [1.0; EVENT_INDICATORS]
    };
    scatter(&mut v.real, INDICATORS, &z);
}

fn write_derivative(v: &mut Values, dx: &DriveStateVector) {
    scatter(&mut v.real, DERIVATIVE_ROWS, dx.as_slice());
}

impl FmuModel for ArmPlant {
    const STATE_LEN: usize = 14;

    fn info() -> ModelInfo {
        let mut info = common::model_info(
            "ArmPlant",
            "3-DOF articulated arm driven by three PMDC motors through gears, with friction and \
             external disturbance; voltage-driven (actuation = 1) or torque-driven (actuation = 2: \
             ideal drive, 3: PI current loop, 4: open-loop voltage drive)",
            "The plant of Wang (2025): rigid-body dynamics of a 3-DOF elbow arm (standard DH), \
             three permanent-magnet DC motors with gears, viscous and regularised Coulomb friction, \
             a built-in disturbance profile and external disturbance inputs.",
        );
        info.model_exchange = Some(ModelExchangeInfo {
            event_indicators: EVENT_INDICATORS,
        });
        info
    }

    fn table() -> Table {
        variables()
    }

    fn initial_outputs(v: &mut Values, _t0: f64) -> Result<(), ModelError> {
        let geo = afsmc_model::physics::Geometry {
            d1: v[LINK1_OFFSET],
            a2: v[LINK2_LENGTH],
            a3: v[LINK3_LENGTH],
        };
        let s = JointState {
            q: v.vec3(INITIAL_POSITION),
            qd: v.vec3(INITIAL_VELOCITY),
            i: v.vec3(INITIAL_CURRENT),
        };
        write_state(v, &geo.forward(&s.q), &s);
        let u_motor = initial_u_motor(v);
        if let Some(i) = u_motor.iter().position(|x| !x.is_finite()) {
            return Err(ModelError::on(
                indexed("u_motor", i),
                "is not finite: r must be > 0 and R, I0, Kb, qd0 finite",
            ));
        }
        v.set_vec3(MOTOR_VOLTAGE, &u_motor);
        let (torque_constant, gear) = (v.vec3(TORQUE_CONSTANT), v.vec3(GEAR));
        let (limit, resistance) = (v[VOLTAGE_LIMIT], v.vec3(RESISTANCE));
        let tau_max = Vector3::from_fn(|i, _| torque_constant[i] / gear[i] * limit / resistance[i]);
        if let Some(i) = tau_max.iter().position(|x| !x.is_finite()) {
            return Err(ModelError::on(
                indexed("tau_max", i),
                "is not finite: R and r must be > 0",
            ));
        }
        v.set_vec3(TORQUE_LIMIT, &tau_max);
        v.set_vec3(DRIVE_INTEGRAL, &initial_drive_integral(v));
        Ok(())
    }

    fn start(v: &mut Values, t0: f64) -> Result<Self, ModelError> {
        let cfg = config_from(v)?;
        let mut plant = Plant::new(cfg).map_err(crate::param_error)?;
        plant.reset(t0);
        v.set_vec3(TORQUE_LIMIT, &plant.config().arm.tau_max());
        write_state(v, &plant.position(), plant.state());
        v.set_vec3(MOTOR_VOLTAGE, &initial_u_motor(v));
        v.set_vec3(DRIVE_INTEGRAL, plant.drive_integral());
        // The derivatives and indicators at the start (what Co-Simulation
        // reports of them).
        let x = plant.continuous_state();
        write_derivative(v, &plant.continuous_derivative(t0, &x, &inputs_of(v)));
        write_indicators(v, &plant, t0);
        Ok(ArmPlant { plant })
    }

    fn do_step(&mut self, v: &mut Values, _t: f64, h: f64) -> Result<(), ModelError> {
        let inputs = inputs_of(v);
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
        v.set_vec3(MOTOR_VOLTAGE, &self.plant.terminal_voltage(&inputs));
        v.set_vec3(DRIVE_INTEGRAL, self.plant.drive_integral());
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

/// The Model Exchange form: the states live in the values (q, qd, I, xi),
/// the plant computes from them ([`Plant::continuous_derivative`],
/// [`Plant::continuous_tangent`]); docs/fmi.md, "Model Exchange".
impl ContinuousModel for ArmPlant {
    fn check_continuous(&self, _: &Values) -> Result<(), ModelError> {
        if self.plant.has_continuous_form() {
            return Ok(());
        }
        Err(ModelError::on(
            "actuation",
            "2 (the ideal torque drive) has no Model Exchange form: its current is a function \
             of the torque input, not a state; use actuation 3 (the PI current drive on the \
             motors) or Co-Simulation",
        ))
    }

    fn evaluate(&mut self, v: &mut Values, t: f64) -> Result<(), ModelError> {
        let x = continuous_state_of(v);
        let inputs = inputs_of(v);
        self.plant.set_continuous_state(t, &x);
        let dx = self.plant.continuous_derivative(t, &x, &inputs);
        if let Some(k) = dx.iter().position(|d| !d.is_finite()) {
            return Err(ModelError::on(
                format!("der(x[{k}])"),
                "is not finite: the mass matrix is singular or a state is out of range",
            ));
        }
        write_derivative(v, &dx);
        write_indicators(v, &self.plant, t);
        v.set_vec3(POSITION, &self.plant.position());
        v.set_vec3(MOTOR_VOLTAGE, &self.plant.terminal_voltage(&inputs));
        Ok(())
    }

    /// The indicators as `evaluate` wrote them (the layer evaluates first).
    fn event_indicators(&self, v: &Values, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(gather(&v.real, INDICATORS).as_slice());
    }

    fn next_time_event(&self, _: &Values, t: f64) -> Option<f64> {
        self.plant.next_time_event(t)
    }

    fn nominals(v: &Values, out: &mut [f64]) {
        // Instantiated may hold parameters not yet consistent: then 1 each.
        match config_from(v).and_then(|c| Plant::new(c).map_err(crate::param_error)) {
            Ok(p) => out.copy_from_slice(p.continuous_nominals().as_slice()),
            Err(_) => out.fill(1.0),
        }
    }

    fn tangent(
        &mut self,
        v: &Values,
        t: f64,
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let x = continuous_state_of(v);
        let dx = gather(seed, STATE_ROWS);
        let d = |row: Row| Vector3::new(seed[row.vr()], seed[row.vr() + 1], seed[row.vr() + 2]);
        let dinputs = PlantInputs {
            u: d(VOLTAGE),
            tau: d(TORQUE),
            d_u: d(VOLTAGE_DISTURBANCE),
            d_tau: d(TORQUE_DISTURBANCE),
        };
        let tan = self
            .plant
            .continuous_tangent(t, &x, &inputs_of(v), &dx, &dinputs);
        scatter(out, DERIVATIVE_ROWS, tan.df.as_slice());
        let put = |out: &mut [f64], row: Row, w: &Vector3<f64>| {
            out[row.vr()..row.vr() + 3].copy_from_slice(w.as_slice());
        };
        let q = v.vec3(JOINT_POSITION);
        let geometry = self.plant.config().geometry();
        put(out, POSITION, &(geometry.jacobian(&q) * d(JOINT_POSITION)));
        put(out, JOINT_POSITION, &d(JOINT_POSITION));
        put(out, JOINT_VELOCITY, &d(JOINT_VELOCITY));
        put(out, CURRENT, &d(CURRENT));
        put(out, MOTOR_VOLTAGE, &tan.d_applied);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_legal_and_matches_the_constants() {
        let t = ArmPlant::table();
        let indicators = t.variables.iter().filter(|v| v.event_indicator).count();
        assert_eq!(
            indicators, EVENT_INDICATORS,
            "one variable per event indicator"
        );
        assert!(t.lint().is_empty(), "{:#?}", t.lint());
        assert_eq!(t.reals.len(), REAL_COUNT);
        assert_eq!(t.ints.len(), MAX_STEPS.vr() + 1);
        for (vr, name) in [
            (VOLTAGE.vr(), "u[1]"),
            (POSITION.element(2).vr(), "X[3]"),
            (INITIAL_CURRENT.element(1).vr(), "I0[2]"),
            (TORQUE_LIMIT.vr(), "tau_max[1]"),
            (MAX_STEP.vr(), "h_max"),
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
        assert_eq!(v.vec3(JOINT_POSITION), default_q0());
        assert_eq!(v.vec3(POSITION), m.plant.position());
        assert!((v[TORQUE_LIMIT.element(0)] - 137.93).abs() < 0.01);
    }

    #[test]
    fn impossible_parameter_set_is_refused_by_name() {
        let t = ArmPlant::table();
        let mut v = t.start_values();
        v[MASS.element(1)] = 0.0;
        let e = ArmPlant::start(&mut v, 0.0).err().unwrap();
        assert_eq!(e.variable.as_deref(), Some("m[2]"));
    }

    #[test]
    fn step_matches_the_physics_directly() {
        let t = ArmPlant::table();
        let mut v = t.start_values();
        let mut fmu = ArmPlant::start(&mut v, 0.0).unwrap();
        let mut direct = Plant::new(config_from(&v).unwrap()).unwrap();
        v.set_vec3(VOLTAGE, &Vector3::new(3.0, 10.0, -4.0));
        let inputs = PlantInputs {
            u: Vector3::new(3.0, 10.0, -4.0),
            ..Default::default()
        };
        for k in 0..20 {
            fmu.do_step(&mut v, k as f64 * 1e-3, 1e-3).unwrap();
            direct.step(&inputs, 1e-3).unwrap();
        }
        assert_eq!(v.vec3(JOINT_POSITION), direct.state().q);
        assert_eq!(v.vec3(CURRENT), direct.state().i);
        let mut s = vec![0.0; ArmPlant::STATE_LEN];
        fmu.save(&mut s);
        let mut other = ArmPlant::start(&mut t.start_values(), 0.0).unwrap();
        other.load(&s).unwrap();
        assert_eq!(other.plant.snapshot(), fmu.plant.snapshot());
    }
}
