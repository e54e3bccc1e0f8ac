//! The electrically driven arm as a state-space model (paper eqs. 6-7) and
//! its advance over a communication step with the inputs held.
//!
//! State `z = (q, qd, I)`. Voltage mode, per joint (gear ratio r, motor side
//! quantities Jm, Bm, Km, Kb):
//! ```text
//! (D(q) + Jm/r^2) qdd = (Km/r) I - C qd - G - F(qd) - (Bm/r^2) qd
//! L dI/dt = sat(u, u_max) + d_u + d_builtin(t) - R I - (Kb/r) qd
//! ```
//! Torque mode (an ideal current-controlled drive, for the baseline): the
//! applied torque `sat(tau, tau_max) + d_tau + d_builtin(t)` replaces
//! `(Km/r) I`, the electrical equation is not integrated, and the reported
//! current is `I = r sat(tau) / Km`.
//!
//! The drive modes (a torque command on the voltage-driven motors,
//! docs/physics.md section 8; [`DriveParams`]): the voltage equation above with the
//! terminal voltage set by a drive instead of the input `u`, the same
//! saturation and the same voltage disturbances. Current-controlled drive:
//! `u = sat(Kp (I_ref - I) + xi + (Kb/r) qd, u_max) + d_u + d_builtin(t)`,
//! `I_ref = r tau / Km`, `xi' = Ki (I_ref - I) + w_c (sat(u) - u)` (u the
//! drive's voltage before saturation: back-calculation anti-windup), so the
//! state grows to 12 (q, qd, I, xi). Open-loop voltage drive:
//! `u = sat(R_drive I_ref + (Kb/r) qd, u_max) + d_u + d_builtin(t)`.

use super::actuator::{DisturbanceProfile, DriveParams};
use super::dynamics::EquationTerms;
use super::integrator::{self, IntegrationError, IntegratorSettings, Method, OdeSystem, StepStats};
use super::kinematics::Geometry;
use super::params::{self, ArmParams, ParamError, Violation};
use core::cell::Cell;
use nalgebra::{SVector, Vector3};

// The continuous-time form (Model Exchange): a child module, so that it
// reads the derived constants and the right-hand side's pieces directly.
mod continuous;
pub use continuous::{Tangent, CONTINUOUS_STATES, EVENT_INDICATORS};

/// How the controller drives the joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Actuation {
    /// Motor voltages (the paper).
    Voltage,
    /// Joint torques through an ideal current drive (the baseline).
    Torque,
    /// Joint torques through a PI current loop per motor on the real
    /// motors, supply and voltage disturbance.
    CurrentDrive,
    /// Joint torques through the nominal inverse motor model, open loop,
    /// on the real motors, supply and voltage disturbance.
    VoltageDrive,
}

impl Actuation {
    /// FMI Integer code (`actuation` parameter): voltage = 1, torque = 2,
    /// current-controlled drive = 3, open-loop voltage drive = 4.
    pub fn code(self) -> i32 {
        match self {
            Actuation::Voltage => 1,
            Actuation::Torque => 2,
            Actuation::CurrentDrive => 3,
            Actuation::VoltageDrive => 4,
        }
    }
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            1 => Some(Actuation::Voltage),
            2 => Some(Actuation::Torque),
            3 => Some(Actuation::CurrentDrive),
            4 => Some(Actuation::VoltageDrive),
            _ => None,
        }
    }

    /// Whether the command is a joint torque (`tau`) rather than a voltage.
    pub fn takes_torque(self) -> bool {
        self != Actuation::Voltage
    }
}

/// The 9-vector the integrator advances: (q, qd, I).
pub type StateVector = SVector<f64, 9>;

/// Joint positions, velocities and motor currents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointState {
    pub q: Vector3<f64>,
    pub qd: Vector3<f64>,
    pub i: Vector3<f64>,
}

impl JointState {
    pub fn to_vector(&self) -> StateVector {
        let mut z = StateVector::zeros();
        z.fixed_rows_mut::<3>(0).copy_from(&self.q);
        z.fixed_rows_mut::<3>(3).copy_from(&self.qd);
        z.fixed_rows_mut::<3>(6).copy_from(&self.i);
        z
    }
    pub fn from_vector(z: &StateVector) -> Self {
        JointState {
            q: z.fixed_rows::<3>(0).into(),
            qd: z.fixed_rows::<3>(3).into(),
            i: z.fixed_rows::<3>(6).into(),
        }
    }
}

/// Everything that configures a plant. `Default` is the default arm
/// (docs/physics.md) at rest at q = 0; experiments set `initial`.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantConfig {
    pub arm: ArmParams,
    pub actuation: Actuation,
    /// The drive of actuation 3 and 4 (unused by 1 and 2).
    pub drive: DriveParams,
    pub disturbance: DisturbanceProfile,
    /// Peak of the built-in disturbance as a fraction of u_max (every mode
    /// but the ideal torque drive) or tau_max (torque mode).
    pub dist_fraction: f64,
    pub integrator: IntegratorSettings,
    pub initial: JointState,
}

impl Default for PlantConfig {
    /// Integrator default chosen by measurement (docs/physics.md, sections
    /// 5.5 and 5.9; `cargo run --release --example integrator_study`):
    /// Tsitouras 5(4) at rtol = atol = 1e-8 is the loosest setting measured
    /// whose worst error on the five open-loop reference runs stays at
    /// least 50 times below 1e-6 rad (7.3e-9 rad, 1.7e-7 A, 13.4 RHS
    /// evaluations per 1 ms step; DOPRI45, the default until session 3,
    /// needs 14.4 for 1.4e-8 rad); RK4 needs 16 sub-steps (64 evaluations)
    /// for 3e-7 rad.
    /// Friction: tanh with v_eps = 1e-2 rad/s, the compromise between the
    /// model change of the regularisation (6e-3 rad over 2 s open loop
    /// against v_eps = 1e-3) and stiffness (2e4 1/s at rest).
    fn default() -> Self {
        let arm = ArmParams::paper_default();
        PlantConfig {
            drive: DriveParams::nominal(&arm.motors),
            arm,
            actuation: Actuation::Voltage,
            disturbance: DisturbanceProfile::SmoothPulses,
            dist_fraction: 0.25,
            integrator: IntegratorSettings {
                method: Method::Tsit5 {
                    rtol: 1e-8,
                    atol: 1e-8,
                },
                h_max: 1e-3,
                max_steps: 100_000,
            },
            initial: JointState {
                q: Vector3::zeros(),
                qd: Vector3::zeros(),
                i: Vector3::zeros(),
            },
        }
    }
}

impl PlantConfig {
    /// Refuses an impossible configuration, naming the parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.arm.validate()?;
        self.drive.validate()?;
        params::non_negative("dist_fraction", self.dist_fraction)?;
        if let Method::Rk4 { substeps: 0 } = self.integrator.method {
            return Err(ParamError::new("rk4_substeps".into(), Violation::Zero));
        }
        if let Some((rtol, atol)) = self.integrator.method.tolerances() {
            params::positive("rtol", rtol)?;
            params::positive("atol", atol)?;
        }
        params::positive("h_max", self.integrator.h_max)?;
        if self.integrator.max_steps == 0 {
            return Err(ParamError::new("max_steps".into(), Violation::Zero));
        }
        params::each("q0", &self.initial.q, params::finite)?;
        params::each("qd0", &self.initial.qd, params::finite)?;
        params::each("I0", &self.initial.i, params::finite)?;
        Ok(())
    }

    pub fn geometry(&self) -> Geometry {
        let l = &self.arm.links;
        Geometry {
            d1: l.d1,
            a2: l.a2,
            a3: l.a3,
        }
    }

    /// Peak of the built-in disturbance in the active actuator channel.
    pub fn disturbance_peak(&self) -> Vector3<f64> {
        match self.actuation {
            Actuation::Torque => self.arm.tau_max() * self.dist_fraction,
            _ => Vector3::repeat(self.dist_fraction * self.arm.u_max),
        }
    }

    /// The built-in disturbance at time t, in V (every mode but torque
    /// mode) or N m.
    pub fn builtin_disturbance(&self, t: f64) -> Vector3<f64> {
        self.disturbance
            .shape(t)
            .component_mul(&self.disturbance_peak())
    }
}

/// The plant's inputs, held over a communication step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantInputs {
    /// Motor voltage commands, V (voltage mode).
    pub u: Vector3<f64>,
    /// Joint torque commands, N m (torque mode and the drive modes).
    pub tau: Vector3<f64>,
    /// External voltage disturbance, V (voltage mode and the drive modes).
    pub d_u: Vector3<f64>,
    /// External torque disturbance, N m (torque mode).
    pub d_tau: Vector3<f64>,
}

/// The derived constants of a validated configuration, computed once so
/// that the right-hand side does no division it need not.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Derived {
    reflected_inertia: Vector3<f64>,
    reflected_damping: Vector3<f64>,
    torque_per_amp: Vector3<f64>,
    emf_per_speed: Vector3<f64>,
    inv_inductance: Vector3<f64>,
    /// R / L and (Kb / r) / L, for the linearly implicit integrator.
    resistance_per_inductance: Vector3<f64>,
    emf_per_inductance: Vector3<f64>,
    tau_max: Vector3<f64>,
    /// [`PlantConfig::disturbance_peak`].
    disturbance_peak: Vector3<f64>,
    /// The drives': `r / Km` (current reference per N m), the PI gains
    /// and `R_drive r / Km` (the open-loop drive's volts per N m).
    amp_per_torque: Vector3<f64>,
    drive_kp: Vector3<f64>,
    drive_ki: Vector3<f64>,
    /// `w_c = 2 pi drive_bandwidth`, also the anti-windup's tracking rate.
    drive_wc: Vector3<f64>,
    drive_volt_per_torque: Vector3<f64>,
}

/// Solves `(D + diag(j)) qdd = rhs`. D of this arm has no 1-2 or 1-3
/// coupling (the base joint's axis is the link-1 axis; see dynamics.rs and
/// the Pinocchio test), so the system splits into a scalar and a 2x2 block,
/// about three times cheaper than a generic Cholesky. Both pivots are
/// positive for a validated set; otherwise the result is NaN, which the
/// integrator reports as `NotFinite`.
fn solve_mass(mass: &nalgebra::Matrix3<f64>, j: &Vector3<f64>, rhs: &Vector3<f64>) -> Vector3<f64> {
    let m11 = mass[(0, 0)] + j[0];
    let m22 = mass[(1, 1)] + j[1];
    let m33 = mass[(2, 2)] + j[2];
    let m23 = mass[(1, 2)];
    let det = m22 * m33 - m23 * m23;
    if !(m11 > 0.0 && m22 > 0.0 && det > 0.0) {
        return Vector3::repeat(f64::NAN);
    }
    let inv_det = 1.0 / det;
    Vector3::new(
        rhs[0] / m11,
        (m33 * rhs[1] - m23 * rhs[2]) * inv_det,
        (m22 * rhs[2] - m23 * rhs[1]) * inv_det,
    )
}

/// The power flows of the voltage-mode model at one instant, W. With
/// Km = Kb (an ideal machine, the default) stored energy changes at
/// `electrical_in - resistive - rotor_damping - friction`; with Km != Kb the
/// motor model itself creates or destroys `(Km - Kb)/r I . qd`
/// (tests/energy.rs checks both).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerFlows {
    /// `u_applied . I`, the power the supply and disturbance deliver.
    pub electrical_in: f64,
    pub resistive: f64,
    pub rotor_damping: f64,
    pub friction: f64,
}

/// The plant: a validated configuration, its time and state.
#[derive(Clone, Debug, PartialEq)]
pub struct Plant {
    config: PlantConfig,
    derived: Derived,
    time: f64,
    state: JointState,
    /// The integrator states `xi` of the current loops (V; actuation 3,
    /// zero otherwise).
    drive_integral: Vector3<f64>,
    /// The adaptive integrator's next step proposal (0 = none yet).
    h_next: f64,
    /// The joint accelerations at `state`, when the last step's FSAL stage
    /// computed them (voltage mode: they depend on the state alone, not on
    /// the inputs or the time, so the next step's first stage needs only
    /// the current rows anew). Derived data: cleared by whatever else sets
    /// the state, and not part of a snapshot (recomputing it gives the
    /// same bits).
    end_accel: Option<Vector3<f64>>,
}

/// A snapshot of everything that evolves in a [`Plant`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantSnapshot {
    pub time: f64,
    pub state: JointState,
    /// The current loops' integrator states (actuation 3), V.
    pub drive_integral: Vector3<f64>,
    pub h_next: f64,
}

impl Plant {
    pub fn new(config: PlantConfig) -> Result<Self, ParamError> {
        config.validate()?;
        let a = &config.arm;
        let amp_per_torque = a.torque_per_amp().map(|k| 1.0 / k);
        let (drive_kp, drive_ki) = config.drive.pi_gains();
        let derived = Derived {
            reflected_inertia: a.reflected_inertia(),
            reflected_damping: a.reflected_damping(),
            torque_per_amp: a.torque_per_amp(),
            emf_per_speed: a.emf_per_joint_speed(),
            inv_inductance: a.motors.inductance.map(|l| 1.0 / l),
            resistance_per_inductance: a.motors.resistance.component_div(&a.motors.inductance),
            emf_per_inductance: a.emf_per_joint_speed().component_div(&a.motors.inductance),
            tau_max: a.tau_max(),
            disturbance_peak: config.disturbance_peak(),
            amp_per_torque,
            drive_kp,
            drive_ki,
            drive_wc: config.drive.bandwidth * (2.0 * core::f64::consts::PI),
            drive_volt_per_torque: config.drive.resistance.component_mul(&amp_per_torque),
        };
        let state = config.initial;
        let drive_integral = initial_drive_integral(&config);
        Ok(Plant {
            config,
            derived,
            time: 0.0,
            state,
            drive_integral,
            h_next: 0.0,
            end_accel: None,
        })
    }

    pub fn config(&self) -> &PlantConfig {
        &self.config
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn state(&self) -> &JointState {
        &self.state
    }
    /// The current loops' integrator states `xi` (actuation 3), V.
    pub fn drive_integral(&self) -> &Vector3<f64> {
        &self.drive_integral
    }

    /// End-effector position of the current state.
    pub fn position(&self) -> Vector3<f64> {
        self.config.geometry().forward(&self.state.q)
    }

    pub fn snapshot(&self) -> PlantSnapshot {
        PlantSnapshot {
            time: self.time,
            state: self.state,
            drive_integral: self.drive_integral,
            h_next: self.h_next,
        }
    }

    pub fn restore(&mut self, s: &PlantSnapshot) {
        self.time = s.time;
        self.state = s.state;
        self.drive_integral = s.drive_integral;
        self.h_next = s.h_next;
        self.end_accel = None;
    }

    /// Restarts at time `t0` from the configured initial state.
    pub fn reset(&mut self, t0: f64) {
        self.time = t0;
        self.state = self.config.initial;
        self.drive_integral = initial_drive_integral(&self.config);
        self.h_next = 0.0;
        self.end_accel = None;
    }

    /// The applied actuator signal after saturation, with the disturbances,
    /// at the current state: volts (the terminal voltage) in every mode but
    /// torque mode, N m there.
    pub fn applied_input(&self, t: f64, inputs: &PlantInputs) -> Vector3<f64> {
        self.applied(t, &self.state, &self.drive_integral, inputs)
    }

    /// The voltage at the motor terminals after saturation and disturbance
    /// (the FMU's `u_motor`), at the current state and time with `inputs`
    /// held. In torque mode, where no voltage is modelled, the voltage the
    /// motor would need in steady state for the reported current at the
    /// present speed, `R I + (Kb/r) qd` (for plotting only).
    pub fn terminal_voltage(&self, inputs: &PlantInputs) -> Vector3<f64> {
        match self.config.actuation {
            Actuation::Torque => {
                self.config
                    .arm
                    .motors
                    .resistance
                    .component_mul(&self.state.i)
                    + self.derived.emf_per_speed.component_mul(&self.state.qd)
            }
            _ => self.applied_input(self.time, inputs),
        }
    }

    /// [`Plant::applied_input`] at the state `s` (and drive integral `xi`).
    fn applied(
        &self,
        t: f64,
        s: &JointState,
        xi: &Vector3<f64>,
        inputs: &PlantInputs,
    ) -> Vector3<f64> {
        let builtin = self
            .config
            .disturbance
            .shape(t)
            .component_mul(&self.derived.disturbance_peak);
        let u_max = self.config.arm.u_max;
        match self.config.actuation {
            Actuation::Voltage => inputs.u.map(|v| v.clamp(-u_max, u_max)) + inputs.d_u + builtin,
            Actuation::Torque => self.saturated_torque(&inputs.tau) + inputs.d_tau + builtin,
            Actuation::CurrentDrive | Actuation::VoltageDrive => {
                self.drive_command(s, xi, &inputs.tau)
                    .0
                    .map(|v| v.clamp(-u_max, u_max))
                    + inputs.d_u
                    + builtin
            }
        }
    }

    /// The drive's terminal voltage before saturation and, for the current
    /// loop, its error `I_ref - I` (zero for the open-loop drive).
    fn drive_command(
        &self,
        s: &JointState,
        xi: &Vector3<f64>,
        tau: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let d = &self.derived;
        let emf = d.emf_per_speed.component_mul(&s.qd);
        if self.config.actuation == Actuation::CurrentDrive {
            let error = tau.component_mul(&d.amp_per_torque) - s.i;
            (d.drive_kp.component_mul(&error) + xi + emf, error)
        } else {
            (
                d.drive_volt_per_torque.component_mul(tau) + emf,
                Vector3::zeros(),
            )
        }
    }

    /// `xi'` of the current loops with back-calculation anti-windup:
    /// `Ki (I_ref - I) + w_c (sat(u) - u)`, u the drive's voltage before
    /// saturation. While the supply limits the voltage the integral tracks
    /// the limit with time constant `1 / w_c` instead of winding up (it
    /// settles where `u` exceeds the limit by `R_drive (I_ref - I)`).
    /// Conditional integration (freezing `xi` while saturated in the sign
    /// of the error) was tried first: it makes the right-hand side
    /// discontinuous with a sliding surface at `|u| = u_max`, on which the
    /// baseline's first transient cost more than 100000 internal steps in
    /// 35 us (docs/physics.md section 8).
    fn drive_integral_rate(
        &self,
        s: &JointState,
        xi: &Vector3<f64>,
        tau: &Vector3<f64>,
    ) -> Vector3<f64> {
        let (u, error) = self.drive_command(s, xi, tau);
        let u_max = self.config.arm.u_max;
        let d = &self.derived;
        Vector3::from_fn(|i, _| {
            d.drive_ki[i] * error[i] + d.drive_wc[i] * (u[i].clamp(-u_max, u_max) - u[i])
        })
    }

    fn saturated_torque(&self, tau: &Vector3<f64>) -> Vector3<f64> {
        Vector3::from_fn(|i, _| tau[i].clamp(-self.derived.tau_max[i], self.derived.tau_max[i]))
    }

    /// The right-hand side dz/dt at time t, inputs held. With actuation 3
    /// the current loops' integrators are held at the plant's present
    /// values ([`Plant::drive_derivative`] has all 12 states).
    pub fn derivative(&self, t: f64, z: &StateVector, inputs: &PlantInputs) -> StateVector {
        let s = JointState::from_vector(z);
        let arm = &self.config.arm;
        let terms = arm.links.equation_terms(&s.q, &s.qd, arm.g);
        let friction = arm.friction.torque(&s.qd);
        self.derivative_from(t, &s, &self.drive_integral, inputs, &terms, &friction)
    }

    /// The right-hand side of the 12 states (q, qd, I, xi) of actuation 3.
    pub fn drive_derivative(
        &self,
        t: f64,
        z: &DriveStateVector,
        inputs: &PlantInputs,
    ) -> DriveStateVector {
        let (s, xi) = split_drive_state(z);
        let arm = &self.config.arm;
        let terms = arm.links.equation_terms(&s.q, &s.qd, arm.g);
        let friction = arm.friction.torque(&s.qd);
        let dz = self.derivative_from(t, &s, &xi, inputs, &terms, &friction);
        join_drive_state(&dz, &self.drive_integral_rate(&s, &xi, &inputs.tau))
    }

    /// The right-hand side from the rigid-body terms and friction at `s`.
    fn derivative_from(
        &self,
        t: f64,
        s: &JointState,
        xi: &Vector3<f64>,
        inputs: &PlantInputs,
        terms: &EquationTerms,
        friction: &Vector3<f64>,
    ) -> StateVector {
        let d = &self.derived;
        let applied = self.applied(t, s, xi, inputs);
        let drive = match self.config.actuation {
            Actuation::Torque => applied,
            _ => d.torque_per_amp.component_mul(&s.i),
        };
        let rhs = drive
            - terms.coriolis_torque
            - terms.gravity
            - friction
            - d.reflected_damping.component_mul(&s.qd);
        let qdd = solve_mass(&terms.mass, &d.reflected_inertia, &rhs);
        self.assemble(s, &qdd, &applied)
    }

    /// `dz = (qd, qdd, dI/dt)` from the accelerations and the applied input
    /// (the current rows are cheap; the accelerations are the RHS's cost).
    fn assemble(&self, s: &JointState, qdd: &Vector3<f64>, applied: &Vector3<f64>) -> StateVector {
        let d = &self.derived;
        let di = match self.config.actuation {
            Actuation::Torque => Vector3::zeros(),
            _ => (applied
                - self.config.arm.motors.resistance.component_mul(&s.i)
                - d.emf_per_speed.component_mul(&s.qd))
            .component_mul(&d.inv_inductance),
        };
        let mut dz = StateVector::zeros();
        dz.fixed_rows_mut::<3>(0).copy_from(&s.qd);
        dz.fixed_rows_mut::<3>(3).copy_from(qdd);
        dz.fixed_rows_mut::<3>(6).copy_from(&di);
        dz
    }

    /// Advances the plant by `h` with the inputs held. On error the state
    /// and time are unchanged.
    pub fn step(&mut self, inputs: &PlantInputs, h: f64) -> Result<StepStats, IntegrationError> {
        if self.config.actuation == Actuation::CurrentDrive {
            return self.step_current_drive(inputs, h);
        }
        let mut z = self.state.to_vector();
        let mut h_next = self.h_next;
        let system = HeldInputs::new(self, inputs);
        let (settings, t) = (&self.config.integrator, self.time);
        let stats = integrator::advance_system(settings, &system, t, h, &mut z, &mut h_next)?;
        let end_accel = match self.config.actuation {
            // The accelerations follow the applied torque: nothing to keep.
            Actuation::Torque => None,
            _ => system.end_accel.get(),
        };
        let mut state = JointState::from_vector(&z);
        if self.config.actuation == Actuation::Torque {
            // The ideal drive's current follows the saturated command.
            state.i = self
                .saturated_torque(&inputs.tau)
                .component_div(&self.derived.torque_per_amp);
        }
        self.state = state;
        self.h_next = h_next;
        self.end_accel = end_accel;
        self.time += h;
        Ok(stats)
    }

    /// [`Plant::step`] of actuation 3: the 12 states with the current loops'
    /// integrators.
    fn step_current_drive(
        &mut self,
        inputs: &PlantInputs,
        h: f64,
    ) -> Result<StepStats, IntegrationError> {
        let mut z = join_drive_state(&self.state.to_vector(), &self.drive_integral);
        let mut h_next = self.h_next;
        let system = DriveHeldInputs(HeldInputs::new(self, inputs));
        let (settings, t) = (&self.config.integrator, self.time);
        let stats = integrator::advance_system(settings, &system, t, h, &mut z, &mut h_next)?;
        let end_accel = system.0.end_accel.get();
        let (state, xi) = split_drive_state(&z);
        self.state = state;
        self.drive_integral = xi;
        self.h_next = h_next;
        self.end_accel = end_accel;
        self.time += h;
        Ok(stats)
    }

    /// Kinetic (links and reflected rotors), potential and magnetic energy
    /// of the current state, J.
    pub fn stored_energy(&self) -> f64 {
        let arm = &self.config.arm;
        let s = &self.state;
        let (kinetic, potential) = arm.links.energies(&s.q, &s.qd, arm.g);
        let rotors = 0.5
            * self
                .derived
                .reflected_inertia
                .component_mul(&s.qd.component_mul(&s.qd))
                .sum();
        let magnetic = 0.5
            * arm
                .motors
                .inductance
                .component_mul(&s.i.component_mul(&s.i))
                .sum();
        kinetic + potential + rotors + magnetic
    }

    /// Power flows of the voltage-mode model at the current state.
    pub fn power_flows(&self, inputs: &PlantInputs) -> PowerFlows {
        let arm = &self.config.arm;
        let s = &self.state;
        let applied = self.applied_input(self.time, inputs);
        PowerFlows {
            electrical_in: applied.dot(&s.i),
            resistive: arm.motors.resistance.component_mul(&s.i).dot(&s.i),
            rotor_damping: self
                .derived
                .reflected_damping
                .component_mul(&s.qd)
                .dot(&s.qd),
            friction: arm.friction.torque(&s.qd).dot(&s.qd),
        }
    }
}

/// The 12 states of actuation 3: (q, qd, I, xi).
pub type DriveStateVector = SVector<f64, 12>;

fn join_drive_state(z: &StateVector, xi: &Vector3<f64>) -> DriveStateVector {
    let mut out = DriveStateVector::zeros();
    out.fixed_rows_mut::<9>(0).copy_from(z);
    out.fixed_rows_mut::<3>(9).copy_from(xi);
    out
}

fn split_drive_state(z: &DriveStateVector) -> (JointState, Vector3<f64>) {
    (
        JointState::from_vector(&z.fixed_rows::<9>(0).into_owned()),
        z.fixed_rows::<3>(9).into_owned(),
    )
}

/// The current loops' integrators at the start: `R_drive I0`, the value
/// that holds the initial current when the reference equals it (0 for the
/// default I0 = 0), so that a plant started in equilibrium stays there.
fn initial_drive_integral(config: &PlantConfig) -> Vector3<f64> {
    if config.actuation == Actuation::CurrentDrive {
        config.drive.resistance.component_mul(&config.initial.i)
    } else {
        Vector3::zeros()
    }
}

/// The plant over one communication step with its inputs held, as the
/// integrators see it.
struct HeldInputs<'a> {
    plant: &'a Plant,
    inputs: &'a PlantInputs,
    /// The accelerations at the end of the step, from the FSAL stage.
    end_accel: Cell<Option<Vector3<f64>>>,
}

impl<'a> HeldInputs<'a> {
    fn new(plant: &'a Plant, inputs: &'a PlantInputs) -> Self {
        HeldInputs {
            plant,
            inputs,
            end_accel: Cell::new(None),
        }
    }
}

/// The stiff part of the plant's Jacobian at the start of a step, for the
/// Rosenbrock-W method: `dqd/dt` depends on `qd` through the friction slope
/// and the reflected damping (`-M^-1 Phi`, stiff near rest: `Fc / v_eps`
/// over the joint inertia, up to 2e4 1/s) and on `I` through the torque
/// constant; `dI/dt` on `qd` and `I` through the back EMF and the
/// resistance (677 1/s). `dqd/dt` depends on `q` through the gravity
/// gradient (`-M^-1 dG/dq`): not stiff, but it couples position to the
/// stiff velocity rows where a joint sticks against gravity; it costs two
/// `sin` per step and improved the torque-mode run by 5 % (docs/physics.md
/// 5.7). The `q` dependence of D and C and the Coriolis terms' `qd`
/// dependence are left out: a W-method keeps its order for any J.
struct StiffPart {
    /// The mass matrix with the reflected rotor inertia: its 1-1 entry and
    /// the 2-3 block (D has no 1-2 or 1-3 coupling).
    m11: f64,
    m22: f64,
    m33: f64,
    m23: f64,
    /// Friction slope plus reflected damping, N m s/rad.
    phi: Vector3<f64>,
    /// The 2-3 block of dG/dq, N m/rad.
    k22: f64,
    k23: f64,
    k33: f64,
}

impl OdeSystem<9> for HeldInputs<'_> {
    type Linearization = StiffPart;

    fn rhs(&self, t: f64, z: &StateVector) -> StateVector {
        self.plant.derivative(t, z, self.inputs)
    }

    fn rhs_at_start(&self, t: f64, z: &StateVector) -> (StateVector, u32) {
        let p = self.plant;
        match p.end_accel {
            // `z` is `p.state` here (Plant::step starts from it), and the
            // accelerations do not depend on the new inputs: the same bits
            // a full evaluation would give, for about a tenth of its work.
            Some(qdd) if p.config.actuation != Actuation::Torque => {
                let s = JointState::from_vector(z);
                let applied = p.applied(t, &s, &p.drive_integral, self.inputs);
                (p.assemble(&s, &qdd, &applied), 0)
            }
            _ => (self.rhs(t, z), 1),
        }
    }

    fn rhs_at_end(&self, f: &StateVector) {
        self.end_accel.set(Some(f.fixed_rows::<3>(3).into_owned()));
    }

    fn rhs_and_linearization(&self, t: f64, z: &StateVector) -> (StateVector, StiffPart) {
        let s = JointState::from_vector(z);
        self.rhs_and_linearization_at(t, &s, &self.plant.drive_integral)
    }

    /// `(g I - J) u = r` by elimination: the position rows give
    /// `u_q = (r_q + u_qd) / g` and the current rows `u_I` in terms of
    /// `u_qd`, which leaves
    /// `(g M + K/g + diag(Phi + Kt Kb'/a)) u_qd = M r_qd - K r_q/g + Kt r_I/a`
    /// with `K = dG/dq`, `a = g + R/L`, `Kb' = Kb/(r L)`: the mass matrix's
    /// scalar + 2x2 structure, changed in place.
    fn solve(&self, lin: &StiffPart, g: f64, r: &StateVector) -> StateVector {
        let d = &self.plant.derived;
        // The current rows per joint: `a u_I + Kb' u_qd = r_I`, coupled to
        // the velocity rows through Kt. Torque mode integrates no current
        // (no coupling, a = g). The drives feed the back EMF forward, so
        // unsaturated their current does not depend on the speed (Kb' = 0);
        // the current loop adds its proportional gain to R (its integrator
        // is left out of J: DriveHeldInputs).
        let (inv_a, kt, kb) = match self.plant.config.actuation {
            Actuation::Voltage => (
                d.resistance_per_inductance.map(|rl| 1.0 / (g + rl)),
                d.torque_per_amp,
                d.emf_per_inductance,
            ),
            Actuation::Torque => (Vector3::repeat(1.0 / g), Vector3::zeros(), Vector3::zeros()),
            Actuation::VoltageDrive => (
                d.resistance_per_inductance.map(|rl| 1.0 / (g + rl)),
                d.torque_per_amp,
                Vector3::zeros(),
            ),
            Actuation::CurrentDrive => (
                Vector3::from_fn(|i, _| {
                    1.0 / (g + d.resistance_per_inductance[i] + d.drive_kp[i] * d.inv_inductance[i])
                }),
                d.torque_per_amp,
                Vector3::zeros(),
            ),
        };
        solve_stiff(lin, g, r, &inv_a, &kt, &kb)
    }
}

impl HeldInputs<'_> {
    /// The RHS and the stiff part of J at `s` with the drive integral `xi`.
    fn rhs_and_linearization_at(
        &self,
        t: f64,
        s: &JointState,
        xi: &Vector3<f64>,
    ) -> (StateVector, StiffPart) {
        let p = self.plant;
        let arm = &p.config.arm;
        let terms = arm.links.equation_terms(&s.q, &s.qd, arm.g);
        let (friction, slope) = arm.friction.torque_and_slope(&s.qd);
        let dz = p.derivative_from(t, s, xi, self.inputs, &terms, &friction);
        let j = &p.derived.reflected_inertia;
        let m = &terms.mass;
        let (k22, k23, k33) = arm.links.gravity_gradient(&s.q, arm.g);
        let lin = StiffPart {
            k22,
            k23,
            k33,
            m11: m[(0, 0)] + j[0],
            m22: m[(1, 1)] + j[1],
            m33: m[(2, 2)] + j[2],
            m23: m[(1, 2)],
            phi: slope + p.derived.reflected_damping,
        };
        (dz, lin)
    }
}

/// `(g I - J) u = r` for [`HeldInputs::solve`], with the current rows'
/// `1 / a`, the torque per ampere `kt` and the back-EMF coupling `kb`.
fn solve_stiff(
    lin: &StiffPart,
    g: f64,
    r: &StateVector,
    inv_a: &Vector3<f64>,
    kt: &Vector3<f64>,
    kb: &Vector3<f64>,
) -> StateVector {
    let r_q = r.fixed_rows::<3>(0);
    let r_v = r.fixed_rows::<3>(3);
    let r_i = r.fixed_rows::<3>(6);
    let m_rv = Vector3::new(
        lin.m11 * r_v[0],
        lin.m22 * r_v[1] + lin.m23 * r_v[2],
        lin.m23 * r_v[1] + lin.m33 * r_v[2],
    );
    let inv_g = 1.0 / g;
    let kt_a = kt.component_mul(inv_a);
    let diag = lin.phi + kt_a.component_mul(kb);
    let rhs = m_rv + kt_a.component_mul(&r_i);
    let s11 = g * lin.m11 + diag[0];
    let s22 = g * lin.m22 + lin.k22 * inv_g + diag[1];
    let s33 = g * lin.m33 + lin.k33 * inv_g + diag[2];
    let s23 = g * lin.m23 + lin.k23 * inv_g;
    let rhs2 = rhs[1] - (lin.k22 * r_q[1] + lin.k23 * r_q[2]) * inv_g;
    let rhs3 = rhs[2] - (lin.k23 * r_q[1] + lin.k33 * r_q[2]) * inv_g;
    let inv_det = 1.0 / (s22 * s33 - s23 * s23);
    let u_v = Vector3::new(
        rhs[0] / s11,
        (s33 * rhs2 - s23 * rhs3) * inv_det,
        (s22 * rhs3 - s23 * rhs2) * inv_det,
    );
    let u_i = (r_i - kb.component_mul(&u_v)).component_mul(inv_a);
    let mut u = StateVector::zeros();
    u.fixed_rows_mut::<3>(0).copy_from(&((r_q + u_v) * inv_g));
    u.fixed_rows_mut::<3>(3).copy_from(&u_v);
    u.fixed_rows_mut::<3>(6).copy_from(&u_i);
    u
}

/// The plant of actuation 3 over one communication step: the 9 states of
/// [`HeldInputs`] and the current loops' integrators.
struct DriveHeldInputs<'a>(HeldInputs<'a>);

impl OdeSystem<12> for DriveHeldInputs<'_> {
    type Linearization = StiffPart;

    fn rhs(&self, t: f64, z: &DriveStateVector) -> DriveStateVector {
        self.0.plant.drive_derivative(t, z, self.0.inputs)
    }

    fn rhs_at_start(&self, t: f64, z: &DriveStateVector) -> (DriveStateVector, u32) {
        let p = self.0.plant;
        match p.end_accel {
            // As in HeldInputs: the accelerations depend on the state only.
            Some(qdd) => {
                let (s, xi) = split_drive_state(z);
                let applied = p.applied(t, &s, &xi, self.0.inputs);
                let dxi = p.drive_integral_rate(&s, &xi, &self.0.inputs.tau);
                (join_drive_state(&p.assemble(&s, &qdd, &applied), &dxi), 0)
            }
            None => (self.rhs(t, z), 1),
        }
    }

    fn rhs_at_end(&self, f: &DriveStateVector) {
        self.0
            .end_accel
            .set(Some(f.fixed_rows::<3>(3).into_owned()));
    }

    fn rhs_and_linearization(&self, t: f64, z: &DriveStateVector) -> (DriveStateVector, StiffPart) {
        let (s, xi) = split_drive_state(z);
        let (dz, lin) = self.0.rhs_and_linearization_at(t, &s, &xi);
        let dxi = self
            .0
            .plant
            .drive_integral_rate(&s, &xi, &self.0.inputs.tau);
        (join_drive_state(&dz, &dxi), lin)
    }

    /// The 9 states as in [`HeldInputs::solve`]; J is taken without the
    /// integrators' couplings (a W-method keeps its order for any J, and
    /// the integrators' own rows are zero there: `u_xi = r_xi / g`).
    fn solve(&self, lin: &StiffPart, g: f64, r: &DriveStateVector) -> DriveStateVector {
        let (head, xi) = (
            r.fixed_rows::<9>(0).into_owned(),
            r.fixed_rows::<3>(9).into_owned(),
        );
        join_drive_state(&self.0.solve(lin, g, &head), &(xi / g))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ROS34PW2's gamma: the plant's g at a 1 ms step.
    const RW_GAMMA_FOR_TESTS: f64 = 0.435866521508459;

    #[test]
    fn at_rest_without_input_gravity_pulls_the_arm_down() {
        let mut p = Plant::new(PlantConfig {
            disturbance: DisturbanceProfile::None,
            ..Default::default()
        })
        .unwrap();
        for _ in 0..100 {
            p.step(&PlantInputs::default(), 1e-3).unwrap();
        }
        // Joint 2 falls (q2 decreases); the motors short-circuited brake it.
        assert!(p.state().q[1] < -1e-3, "{:?}", p.state());
        assert!(p.state().q.iter().all(|v| v.is_finite()));
        assert!((p.time() - 0.1).abs() < 1e-12);
    }

    #[test]
    fn torque_mode_reports_the_drive_current() {
        let mut p = Plant::new(PlantConfig {
            actuation: Actuation::Torque,
            disturbance: DisturbanceProfile::None,
            ..Default::default()
        })
        .unwrap();
        let inputs = PlantInputs {
            tau: Vector3::new(1.0, 1000.0, -2.0),
            ..Default::default()
        };
        p.step(&inputs, 1e-3).unwrap();
        let tau_max = p.config().arm.tau_max();
        let expected = Vector3::new(1.0, tau_max[1], -2.0) * (0.05 / 0.35);
        assert!((p.state().i - expected).amax() < 1e-12);
    }

    #[test]
    fn non_positive_or_non_finite_step_is_refused_and_state_kept() {
        for method in [
            Method::Rk4 { substeps: 2 },
            PlantConfig::default().integrator.method,
        ] {
            let mut config = PlantConfig::default();
            config.integrator.method = method;
            let mut p = Plant::new(config).unwrap();
            let inputs = PlantInputs {
                u: Vector3::new(5.0, 12.0, -3.0),
                ..Default::default()
            };
            p.step(&inputs, 1e-3).unwrap();
            let before = p.snapshot();
            for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
                let r = p.step(&inputs, h);
                assert!(
                    matches!(r, Err(IntegrationError::InvalidStepSize { .. })),
                    "{method:?}, h = {h}: {r:?}"
                );
                assert_eq!(p.snapshot(), before, "{method:?}, h = {h}");
            }
        }
    }

    #[test]
    fn block_mass_solve_equals_a_full_solve() {
        let arm = ArmParams::paper_default();
        let j = arm.reflected_inertia();
        let mut x = 0.37f64;
        for _ in 0..200 {
            // A cheap deterministic sweep of states and right-hand sides.
            let mut next = || {
                x = (x * 997.0 + 0.123).fract();
                (x - 0.5) * 8.0
            };
            let q = Vector3::new(next(), next(), next());
            let rhs = Vector3::new(next(), next(), next()) * 10.0;
            let mut m = arm.links.rigid_body_terms(&q, &q, arm.g).mass;
            let ours = solve_mass(&m, &j, &rhs);
            for k in 0..3 {
                m[(k, k)] += j[k];
            }
            let full = m.lu().solve(&rhs).unwrap();
            assert!(
                (ours - full).amax() <= 1e-12 * full.amax().max(1.0),
                "{ours} vs {full}"
            );
        }
        let singular = nalgebra::Matrix3::zeros();
        assert!(solve_mass(&singular, &Vector3::zeros(), &Vector3::repeat(1.0))[0].is_nan());
    }

    #[test]
    fn snapshot_restores_bit_identically() {
        let mut p = Plant::new(PlantConfig::default()).unwrap();
        let inputs = PlantInputs {
            u: Vector3::new(5.0, 12.0, -3.0),
            ..Default::default()
        };
        for _ in 0..50 {
            p.step(&inputs, 1e-3).unwrap();
        }
        let snap = p.snapshot();
        let mut a = p.clone();
        for _ in 0..50 {
            a.step(&inputs, 1e-3).unwrap();
        }
        p.reset(0.0);
        p.restore(&snap);
        for _ in 0..50 {
            p.step(&inputs, 1e-3).unwrap();
        }
        assert_eq!(a.state(), p.state());
    }

    /// The first stage of a step reuses the accelerations of the last
    /// step's FSAL stage. A plant that must evaluate it in full (restored
    /// from its own snapshot before every step, which clears the kept
    /// accelerations) follows the same trajectory to the bit, with inputs
    /// that change at every step and the built-in pulse running, and does
    /// one full evaluation more per step (so the shortcut was taken).
    #[test]
    fn reused_accelerations_give_the_same_bits_as_a_full_first_stage() {
        for (method, reuses) in [
            (
                Method::Dopri45 {
                    rtol: 1e-8,
                    atol: 1e-8,
                },
                true,
            ),
            (
                Method::Bs23 {
                    rtol: 1e-6,
                    atol: 1e-6,
                },
                true,
            ),
            (Method::Rk4 { substeps: 2 }, false),
            (
                Method::RosenbrockW {
                    rtol: 1e-6,
                    atol: 1e-6,
                },
                false,
            ),
        ] {
            for actuation in [
                Actuation::Voltage,
                Actuation::Torque,
                Actuation::CurrentDrive,
                Actuation::VoltageDrive,
            ] {
                let mut config = PlantConfig {
                    actuation,
                    ..Default::default()
                };
                config.integrator.method = method;
                let mut kept = Plant::new(config).unwrap();
                kept.reset(2.8);
                let mut fresh = kept.clone();
                let (mut n_kept, mut n_fresh) = (0, 0);
                for k in 0..400 {
                    let phase = k as f64 * 0.05;
                    let inputs = PlantInputs {
                        u: Vector3::new(8.0 * phase.sin(), 20.0 * phase.cos(), -3.0 + phase),
                        tau: Vector3::new(5.0 * phase.sin(), 30.0, 2.0 * phase.cos()),
                        d_u: Vector3::new(0.0, 0.5 * phase.sin(), 0.0),
                        d_tau: Vector3::new(0.0, 0.0, 0.1 * phase.cos()),
                    };
                    n_kept += kept.step(&inputs, 1e-3).unwrap().rhs_evaluations;
                    let snap = fresh.snapshot();
                    fresh.restore(&snap);
                    n_fresh += fresh.step(&inputs, 1e-3).unwrap().rhs_evaluations;
                    assert_eq!(
                        kept.state(),
                        fresh.state(),
                        "{method:?} {actuation:?} step {k}"
                    );
                }
                // Every mode whose accelerations follow the state alone.
                let shortcut = reuses && actuation != Actuation::Torque;
                // The first step of either plant starts without kept data.
                let expected = if shortcut { n_kept + 399 } else { n_kept };
                assert_eq!(n_fresh, expected, "{method:?} {actuation:?}");
            }
        }
    }

    /// The documented stiff Jacobian, assembled as a dense 9x9 matrix.
    fn dense_stiff_jacobian(p: &Plant, lin: &StiffPart) -> nalgebra::SMatrix<f64, 9, 9> {
        let d = &p.derived;
        let m = nalgebra::Matrix3::new(
            lin.m11, 0.0, 0.0, 0.0, lin.m22, lin.m23, 0.0, lin.m23, lin.m33,
        );
        let mi = m.try_inverse().unwrap();
        let k = nalgebra::Matrix3::new(0.0, 0.0, 0.0, 0.0, lin.k22, lin.k23, 0.0, lin.k23, lin.k33);
        let mut j = nalgebra::SMatrix::<f64, 9, 9>::zeros();
        j.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&nalgebra::Matrix3::identity());
        j.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-mi * k));
        j.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(-mi * nalgebra::Matrix3::from_diagonal(&lin.phi)));
        if p.config.actuation == Actuation::Voltage {
            j.fixed_view_mut::<3, 3>(3, 6)
                .copy_from(&(mi * nalgebra::Matrix3::from_diagonal(&d.torque_per_amp)));
            j.fixed_view_mut::<3, 3>(6, 3)
                .copy_from(&-nalgebra::Matrix3::from_diagonal(&d.emf_per_inductance));
            j.fixed_view_mut::<3, 3>(6, 6)
                .copy_from(&-nalgebra::Matrix3::from_diagonal(
                    &d.resistance_per_inductance,
                ));
        }
        j
    }

    /// The elimination in `HeldInputs::solve` against an LU solve of the
    /// dense `g I - J`, both actuation modes, moving and resting states.
    #[test]
    fn stiff_solve_equals_a_dense_solve() {
        let mut x = 0.61f64;
        let mut next = || {
            x = (x * 991.0 + 0.377).fract();
            x - 0.5
        };
        for actuation in [Actuation::Voltage, Actuation::Torque] {
            let plant = Plant::new(PlantConfig {
                actuation,
                ..Default::default()
            })
            .unwrap();
            let inputs = PlantInputs {
                u: Vector3::new(3.0, -7.0, 12.0),
                tau: Vector3::new(1.0, 20.0, -4.0),
                ..Default::default()
            };
            let sys = HeldInputs::new(&plant, &inputs);
            for k in 0..100 {
                let mut z = StateVector::from_fn(|_, _| 4.0 * next());
                if k % 3 == 0 {
                    z.fixed_rows_mut::<3>(3).fill(0.003 * next());
                }
                let (_, lin) = sys.rhs_and_linearization(0.7, &z);
                let dense = dense_stiff_jacobian(&plant, &lin);
                for g in [1.0 / (1e-3 * RW_GAMMA_FOR_TESTS), 1e5, 30.0] {
                    let r = StateVector::from_fn(|_, _| 10.0 * next());
                    let ours = sys.solve(&lin, g, &r);
                    let w = nalgebra::SMatrix::<f64, 9, 9>::identity() * g - dense;
                    let full = w.lu().solve(&r).unwrap();
                    assert!(
                        (ours - full).amax() <= 1e-10 * full.amax().max(1.0),
                        "{actuation:?}, g = {g}: {ours} vs {full}"
                    );
                }
            }
        }
    }

    /// The stiff part of the linearization is the RHS's true Jacobian in
    /// the velocity and current columns at rest (where the Coriolis terms'
    /// derivative vanishes), by central differences.
    #[test]
    fn stiff_part_matches_finite_differences_at_rest() {
        let plant = Plant::new(PlantConfig::default()).unwrap();
        let inputs = PlantInputs {
            u: Vector3::new(3.0, -7.0, 12.0),
            ..Default::default()
        };
        let sys = HeldInputs::new(&plant, &inputs);
        for q in [Vector3::new(0.1, 0.4, -1.2), Vector3::new(-2.0, 1.3, 0.7)] {
            for v in [0.0, 0.004, -0.02] {
                let z = JointState {
                    q,
                    qd: Vector3::new(v, -v, 0.5 * v),
                    i: Vector3::new(1.0, -2.0, 0.5),
                }
                .to_vector();
                let (_, lin) = sys.rhs_and_linearization(0.3, &z);
                let dense = dense_stiff_jacobian(&plant, &lin);
                for col in 3..9 {
                    let e = 1e-7;
                    let (mut zp, mut zm) = (z, z);
                    zp[col] += e;
                    zm[col] -= e;
                    let fd = (plant.derivative(0.3, &zp, &inputs)
                        - plant.derivative(0.3, &zm, &inputs))
                        / (2.0 * e);
                    // Coriolis terms are quadratic in qd: their derivative
                    // is O(|qd|), left out of J.
                    let slack = 1e-4 * fd.amax().max(1.0) + 50.0 * v.abs();
                    let diff = (fd - dense.column(col)).amax();
                    assert!(diff <= slack, "q {q:?}, qd {v}, column {col}: {diff:e}");
                }
            }
        }
    }
}
