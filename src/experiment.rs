//! The paper's experiment (its section 5, reconstructed in docs/control.md,
//! "The experiment") as code: scenario definitions shared by everything that runs
//! it (this module's closed-loop runner on the Rust plant, and later the FMU
//! master), the runner, and the metrics.
//!
//! The runner is a Gauss-Seidel sampled-data loop (docs/control.md, "Sampled-data semantics and API"): at each
//! t_k the controller reads the plant's outputs at t_k, computes the command
//! held over [t_k, t_k + h] and advances its integrators, then the plant
//! integrates over the same interval. Optional perturbations (measurement
//! noise, a one-step measurement delay) model what a real loop adds.

use crate::control::{
    Afsmc, AfsmcInputs, AfsmcParams, ComputedTorque, ComputedTorqueInputs, ComputedTorqueParams,
    JointPid, JointPidInputs, JointPidParams, ReferenceParams, TorqueAfsmc, TorqueAfsmcInputs,
    TorqueAfsmcParams,
};
use crate::physics::{
    Actuation, ArmParams, DisturbanceProfile, DriveParams, Elbow, Geometry, IntegratorSettings,
    JointState, KinematicsError, Method, Plant, PlantConfig, PlantInputs,
};
use nalgebra::Vector3;

/// One run of the experiment: what the arm should do and what hits it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    pub name: &'static str,
    pub reference: ReferenceParams,
    pub disturbance: DisturbanceProfile,
    /// Peak of the built-in disturbance as a fraction of u_max (every
    /// actuation but the ideal torque drive) or tau_max (that one). The
    /// paper: 25 %.
    pub dist_fraction: f64,
    /// Joint offset added to the IK solution of Xd(0), rad: the initial
    /// transient of the paper's Figure 5.
    pub initial_offset: Vector3<f64>,
    /// IK branch of the initial configuration (and of the baseline's IK).
    pub elbow: Elbow,
    /// Simulated time, s.
    pub duration: f64,
    /// Control and communication period h, s.
    pub control_period: f64,
    /// Metrics are taken over t >= transient, s.
    pub transient: f64,
}

impl Scenario {
    /// The default experiment (docs/control.md, "The experiment"): the
    /// path, raised-cosine pulses of 25 % of the actuator limit, offset
    /// (0.05, -0.05, 0.05) rad, 10 s at 1 ms, metrics after 2 s.
    pub fn paper_default() -> Self {
        Scenario {
            name: "default (pulses)",
            reference: ReferenceParams::default(),
            disturbance: DisturbanceProfile::SmoothPulses,
            dist_fraction: 0.25,
            initial_offset: Vector3::new(0.05, -0.05, 0.05),
            elbow: Elbow::Up,
            duration: 10.0,
            control_period: 1e-3,
            transient: 2.0,
        }
    }

    /// The harder disturbance: a 0.5 Hz sinusoid of 25 % on every joint.
    pub fn harder() -> Self {
        Scenario {
            name: "harder (sinusoid)",
            disturbance: DisturbanceProfile::Sinusoid,
            ..Self::paper_default()
        }
    }

    /// The quintic point-to-point move of [`crate::control::QuinticParams`]
    /// (default: (0.7, 0, 0.3) to (0.4, 0.2, 0.4) m over t = 1-4 s), the
    /// default pulses, 8 s, metrics over t >= 1 s (the move itself).
    pub fn point_to_point() -> Self {
        Scenario {
            name: "quintic move (pulses)",
            reference: ReferenceParams {
                kind: crate::control::ReferenceKind::Quintic,
                ..ReferenceParams::default()
            },
            duration: 8.0,
            transient: 1.0,
            ..Self::paper_default()
        }
    }

    /// The paper's scale, undisturbed: the path with the amplitudes that the
    /// paper's error/ratio pairs imply (peak-to-peak 63, 259 and 175 mm:
    /// 0.82 mm / 1.3 %, 1.4 mm / 0.54 %, 2.1 mm / 1.2 %), the rest as
    /// [`Scenario::paper_default`]. It calibrates [`Scenario::paper_scale`].
    pub fn paper_scale_undisturbed() -> Self {
        let mut reference = ReferenceParams::default();
        reference.path.amplitude = Vector3::new(0.0315, 0.1295, 0.0875);
        Scenario {
            name: "paper scale, undisturbed",
            reference,
            disturbance: DisturbanceProfile::None,
            ..Self::paper_default()
        }
    }

    /// The paper's scale with its disturbance: the path of
    /// [`Scenario::paper_scale_undisturbed`] and the default pulses peaking
    /// at 25 % of the largest actuator signal the loop applies after the
    /// transient without them (`applied_peak`, V or N m, from that run's
    /// [`Metrics::max_applied`]), instead of 25 % of the supply. `limit` is
    /// what `dist_fraction` is a fraction of for the loop's actuation
    /// (u_max, or tau_max with the ideal torque drive).
    pub fn paper_scale(applied_peak: f64, limit: f64) -> Self {
        Scenario {
            name: "paper scale (pulses)",
            disturbance: DisturbanceProfile::SmoothPulses,
            dist_fraction: 0.25 * applied_peak / limit,
            ..Self::paper_scale_undisturbed()
        }
    }

    /// No disturbance: what the law does on the model's own uncertainty.
    pub fn undisturbed() -> Self {
        Scenario {
            name: "undisturbed",
            disturbance: DisturbanceProfile::None,
            ..Self::paper_default()
        }
    }

    /// The plant's initial state: at rest at IK(Xd(0)) plus the offset.
    pub fn initial_state(&self, geometry: &Geometry) -> Result<JointState, KinematicsError> {
        let x0 = self.reference.sample(0.0, &Default::default()).x;
        let q = geometry.inverse(&x0, self.elbow)? + self.initial_offset;
        Ok(JointState {
            q,
            qd: Vector3::zeros(),
            i: Vector3::zeros(),
        })
    }

    /// The plant configuration of this scenario on `arm` (the drive of
    /// actuation 3 and 4: [`DriveParams::nominal`] of its motors).
    pub fn plant_config(
        &self,
        arm: &ArmParams,
        actuation: Actuation,
        integrator: IntegratorSettings,
    ) -> Result<PlantConfig, KinematicsError> {
        let geometry = Geometry {
            d1: arm.links.d1,
            a2: arm.links.a2,
            a3: arm.links.a3,
        };
        Ok(PlantConfig {
            arm: arm.clone(),
            actuation,
            drive: DriveParams::nominal(&arm.motors),
            disturbance: self.disturbance,
            dist_fraction: self.dist_fraction,
            integrator,
            initial: self.initial_state(&geometry)?,
        })
    }

    pub fn steps(&self) -> usize {
        (self.duration / self.control_period).round() as usize
    }
}

/// The plant integrator the experiments use, independent of the plant's
/// default: Dormand-Prince with tight tolerances, so that the results are
/// not integrator artefacts (docs/control.md shows that tightening further
/// changes the errors by less than 1 %).
pub fn accurate_integrator() -> IntegratorSettings {
    IntegratorSettings {
        method: Method::Dopri45 {
            rtol: 1e-9,
            atol: 1e-9,
        },
        h_max: 1e-3,
        max_steps: 100_000,
    }
}

/// The arm with a point payload of `mass` kg at the end effector, folded
/// into link 3 (centre of mass and inertia by the parallel-axis theorem).
pub fn with_payload(arm: &ArmParams, mass: f64) -> ArmParams {
    let mut a = arm.clone();
    let l = &mut a.links;
    let (m3, lc3, a3) = (l.m[2], l.lc[2], l.a3);
    let m = m3 + mass;
    let lc = (m3 * lc3 + mass * a3) / m;
    // Axes across the link (y, z of frame 3) get both masses' offsets.
    let shift = m3 * (lc - lc3).powi(2) + mass * (a3 - lc).powi(2);
    l.m[2] = m;
    l.lc[2] = lc;
    l.iyy[2] += shift;
    l.izz[2] += shift;
    a
}

/// The links' masses and inertias times `factor` (centres of mass kept).
pub fn scale_mass_and_inertia(arm: &mut ArmParams, factor: f64) {
    let l = &mut arm.links;
    l.m *= factor;
    l.ixx *= factor;
    l.iyy *= factor;
    l.izz *= factor;
}

/// The viscous and Coulomb friction times `factor`.
pub fn scale_friction(arm: &mut ArmParams, factor: f64) {
    arm.friction.fv *= factor;
    arm.friction.fc *= factor;
}

/// What a real loop adds to the ideal one.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Perturbations {
    /// Standard deviation of white noise on the measured X, m.
    pub noise_x: f64,
    /// Standard deviation of white noise on the measured I, A.
    pub noise_i: f64,
    /// Standard deviation on measured q (rad) and qd (rad/s), baseline and
    /// the AFSMC's Jacobian.
    pub noise_q: f64,
    pub noise_qd: f64,
    /// The controller sees the measurement of the previous sample.
    pub one_step_delay: bool,
    /// Seed of the noise generator (deterministic runs).
    pub seed: u64,
}

/// Run settings besides the scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunOptions {
    pub integrator: IntegratorSettings,
    pub perturbations: Perturbations,
    /// Record one trace sample every this many steps (0: no trace).
    pub record_every: usize,
    /// Stop as failed when |X - Xd| exceeds this, m.
    pub divergence_limit: f64,
    /// The drive of actuation 3 and 4 (`None`: the scenario's default,
    /// [`DriveParams::nominal`]).
    pub drive: Option<DriveParams>,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            integrator: accurate_integrator(),
            perturbations: Perturbations::default(),
            record_every: 0,
            divergence_limit: 0.5,
            drive: None,
        }
    }
}

/// Tracking metrics over the window t >= transient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    /// max |X_i - Xd_i|, m.
    pub max_abs_error: Vector3<f64>,
    /// RMS of X_i - Xd_i, m.
    pub rms_error: Vector3<f64>,
    /// Peak-to-peak of Xd_i over the window, m.
    pub ref_peak_to_peak: Vector3<f64>,
    /// max_abs_error / ref_peak_to_peak.
    pub ratio: Vector3<f64>,
    /// Largest |command| over the whole run (V or N m).
    pub max_command: f64,
    /// Fraction of steps (whole run) with a clamped command.
    pub saturated_fraction: f64,
    /// Largest |theta| and P seen (whole run).
    pub max_theta: f64,
    pub max_p: f64,
    /// Largest |actuator signal| the plant applied over the window, after
    /// saturation (V, or N m with the ideal torque drive): what the paper
    /// scale's disturbance is a fraction of. The native runner's only (0
    /// from recorded samples).
    pub max_applied: f64,
    /// RMS of the command's change from one step to the next over the
    /// window (V or N m): near zero for a smooth loop, of the order of the
    /// limit when it chatters.
    pub command_roughness: f64,
    /// Samples in the window.
    pub samples: usize,
}

/// One recorded instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceSample {
    pub t: f64,
    pub x: Vector3<f64>,
    pub xd: Vector3<f64>,
    pub command: Vector3<f64>,
    pub s: Vector3<f64>,
    pub p: Vector3<f64>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct RunOutcome {
    pub metrics: Metrics,
    /// Why the run stopped early, if it did (the metrics then cover what ran
    /// and the errors are set to infinity).
    pub failure: Option<String>,
    pub trace: Vec<TraceSample>,
    /// Simulated time reached, s.
    pub t_end: f64,
}

/// A small deterministic normal generator (SplitMix64 + Box-Muller), so
/// runs are repeatable without an extra crate.
#[derive(Clone, Copy, Debug)]
struct Noise {
    state: u64,
}

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
    fn vector(&mut self, sd: f64) -> Vector3<f64> {
        if sd == 0.0 {
            return Vector3::zeros();
        }
        Vector3::from_fn(|_, _| sd * self.normal())
    }
}

/// The plant's outputs at one instant, as measured.
#[derive(Clone, Copy, Debug)]
struct Measurement {
    x: Vector3<f64>,
    q: Vector3<f64>,
    qd: Vector3<f64>,
    i: Vector3<f64>,
}

/// Accumulates the metrics.
struct Tally {
    window_start: f64,
    max_err: Vector3<f64>,
    sum_sq: Vector3<f64>,
    ref_min: Vector3<f64>,
    ref_max: Vector3<f64>,
    n: usize,
    max_command: f64,
    saturated: usize,
    steps: usize,
    max_theta: f64,
    max_p: f64,
    max_applied: f64,
    last_command: Option<Vector3<f64>>,
    du_sq: f64,
    du_n: usize,
}

impl Tally {
    fn new(window_start: f64) -> Self {
        Tally {
            window_start,
            max_err: Vector3::zeros(),
            sum_sq: Vector3::zeros(),
            ref_min: Vector3::repeat(f64::INFINITY),
            ref_max: Vector3::repeat(f64::NEG_INFINITY),
            n: 0,
            max_command: 0.0,
            saturated: 0,
            steps: 0,
            max_theta: 0.0,
            max_p: 0.0,
            max_applied: 0.0,
            last_command: None,
            du_sq: 0.0,
            du_n: 0,
        }
    }

    /// Whether t is in the metrics' window t >= transient.
    fn in_window(&self, t: f64) -> bool {
        t + 1e-12 >= self.window_start
    }

    fn add_command(&mut self, t: f64, command: &Vector3<f64>) {
        if self.in_window(t) {
            if let Some(last) = self.last_command {
                self.du_sq += (command - last).norm_squared() / 3.0;
                self.du_n += 1;
            }
        }
        self.last_command = Some(*command);
    }

    fn add(&mut self, t: f64, x: &Vector3<f64>, xd: &Vector3<f64>) {
        if !self.in_window(t) {
            return;
        }
        let e = x - xd;
        self.max_err = self.max_err.sup(&e.abs());
        self.sum_sq += e.component_mul(&e);
        self.ref_min = self.ref_min.inf(xd);
        self.ref_max = self.ref_max.sup(xd);
        self.n += 1;
    }

    fn finish(self, failed: bool) -> Metrics {
        let ptp = if self.n > 0 {
            self.ref_max - self.ref_min
        } else {
            Vector3::zeros()
        };
        let max_abs_error = if failed {
            Vector3::repeat(f64::INFINITY)
        } else {
            self.max_err
        };
        let rms_error = if failed || self.n == 0 {
            Vector3::repeat(f64::INFINITY)
        } else {
            (self.sum_sq / self.n as f64).map(f64::sqrt)
        };
        Metrics {
            max_abs_error,
            rms_error,
            ref_peak_to_peak: ptp,
            ratio: max_abs_error.component_div(&ptp),
            max_command: self.max_command,
            saturated_fraction: self.saturated as f64 / self.steps.max(1) as f64,
            max_theta: self.max_theta,
            max_p: self.max_p,
            max_applied: self.max_applied,
            command_roughness: if self.du_n > 0 {
                (self.du_sq / self.du_n as f64).sqrt()
            } else {
                0.0
            },
            samples: self.n,
        }
    }
}

fn geometry_of(arm: &ArmParams) -> Geometry {
    Geometry {
        d1: arm.links.d1,
        a2: arm.links.a2,
        a3: arm.links.a3,
    }
}

/// What the loop needs from one controller update.
struct ControlStep {
    command: Vector3<f64>,
    xd: Vector3<f64>,
    s: Vector3<f64>,
    p: Vector3<f64>,
    saturated: bool,
    /// Largest |theta| after the update.
    max_theta: f64,
}

/// The generic loop over a controller `control(t, h, measured)`.
fn run_loop(
    scenario: &Scenario,
    arm: &ArmParams,
    actuation: Actuation,
    opts: &RunOptions,
    mut control: impl FnMut(f64, f64, &Measurement) -> Result<ControlStep, String>,
) -> RunOutcome {
    let geometry = geometry_of(arm);
    let mut tally = Tally::new(scenario.transient);
    let mut trace = Vec::new();
    let config = match scenario.plant_config(arm, actuation, opts.integrator) {
        Ok(c) => PlantConfig {
            drive: opts.drive.unwrap_or(c.drive),
            ..c
        },
        Err(e) => {
            return RunOutcome {
                metrics: tally.finish(true),
                failure: Some(format!("initial state: {e}")),
                trace,
                t_end: 0.0,
            }
        }
    };
    let mut plant = match Plant::new(config) {
        Ok(p) => p,
        Err(e) => {
            return RunOutcome {
                metrics: tally.finish(true),
                failure: Some(e.to_string()),
                trace,
                t_end: 0.0,
            }
        }
    };
    let pert = opts.perturbations;
    let mut noise = Noise { state: pert.seed };
    let h = scenario.control_period;
    let measure = |plant: &Plant, noise: &mut Noise| {
        let s = plant.state();
        Measurement {
            x: geometry.forward(&s.q) + noise.vector(pert.noise_x),
            q: s.q + noise.vector(pert.noise_q),
            qd: s.qd + noise.vector(pert.noise_qd),
            i: s.i + noise.vector(pert.noise_i),
        }
    };
    let mut previous = measure(&plant, &mut noise);
    let mut failure = None;
    let mut t_end = 0.0;
    for k in 0..scenario.steps() {
        let t = k as f64 * h;
        t_end = t;
        let now = measure(&plant, &mut noise);
        let seen = if pert.one_step_delay { previous } else { now };
        previous = now;
        let ControlStep {
            command,
            xd,
            s,
            p,
            saturated,
            max_theta: theta,
        } = match control(t, h, &seen) {
            Ok(v) => v,
            Err(e) => {
                failure = Some(format!("controller at t = {t:.4} s: {e}"));
                break;
            }
        };
        let x_true = plant.position();
        let err = (x_true - xd).amax();
        if err.is_nan() || err > opts.divergence_limit {
            failure = Some(format!("diverged at t = {t:.4} s: |e| = {err:.3e} m"));
            break;
        }
        tally.add(t, &x_true, &xd);
        tally.add_command(t, &command);
        tally.steps += 1;
        tally.saturated += saturated as usize;
        tally.max_command = tally.max_command.max(command.amax());
        tally.max_theta = tally.max_theta.max(theta);
        tally.max_p = tally.max_p.max(p.amax());
        if opts.record_every > 0 && k % opts.record_every == 0 {
            trace.push(TraceSample {
                t,
                x: x_true,
                xd,
                command,
                s,
                p,
            });
        }
        let inputs = if actuation.takes_torque() {
            PlantInputs {
                tau: command,
                ..Default::default()
            }
        } else {
            PlantInputs {
                u: command,
                ..Default::default()
            }
        };
        if tally.in_window(t) {
            tally.max_applied = tally
                .max_applied
                .max(plant.applied_input(t, &inputs).amax());
        }
        if let Err(e) = plant.step(&inputs, h) {
            failure = Some(format!("plant at t = {t:.4} s: {e}"));
            break;
        }
        t_end = t + h;
    }
    RunOutcome {
        metrics: tally.finish(failure.is_some()),
        failure,
        trace,
        t_end,
    }
}

/// The voltage AFSMC on the voltage-driven plant `arm`. The scenario's
/// reference replaces `params.reference`.
pub fn run_voltage(
    scenario: &Scenario,
    arm: &ArmParams,
    params: AfsmcParams,
    opts: &RunOptions,
) -> RunOutcome {
    let params = AfsmcParams {
        reference: scenario.reference,
        ..params
    };
    let mut ctrl = match Afsmc::new(params) {
        Ok(c) => c,
        Err(e) => return failed_outcome(e.to_string()),
    };
    run_loop(scenario, arm, Actuation::Voltage, opts, |t, h, m| {
        let out = ctrl
            .step(
                t,
                h,
                &AfsmcInputs {
                    x: m.x,
                    q: m.q,
                    i: m.i,
                    ..Default::default()
                },
            )
            .map_err(|e| e.to_string())?;
        Ok(ControlStep {
            command: out.u,
            xd: out.xd,
            s: out.s,
            p: out.p,
            saturated: out.saturated,
            max_theta: ctrl.snapshot().theta.amax(),
        })
    })
}

/// The torque baseline on the torque-driven plant `arm` (the ideal drive,
/// actuation 2). The scenario's reference and elbow replace the params'.
pub fn run_torque(
    scenario: &Scenario,
    arm: &ArmParams,
    params: TorqueAfsmcParams,
    opts: &RunOptions,
) -> RunOutcome {
    run_torque_on(scenario, arm, Actuation::Torque, params, opts)
}

/// The torque baseline on `arm` through the drive `actuation` (2 ideal, 3
/// current loop, 4 open-loop voltage; the drive's settings from
/// `opts.drive`).
pub fn run_torque_on(
    scenario: &Scenario,
    arm: &ArmParams,
    actuation: Actuation,
    params: TorqueAfsmcParams,
    opts: &RunOptions,
) -> RunOutcome {
    assert!(actuation.takes_torque(), "the baseline commands torques");
    let params = TorqueAfsmcParams {
        reference: scenario.reference,
        elbow: scenario.elbow,
        ..params
    };
    let mut ctrl = match TorqueAfsmc::new(params) {
        Ok(c) => c,
        Err(e) => return failed_outcome(e.to_string()),
    };
    run_loop(scenario, arm, actuation, opts, |t, h, m| {
        let out = ctrl
            .step(
                t,
                h,
                &TorqueAfsmcInputs {
                    q: m.q,
                    qd: m.qd,
                    ..Default::default()
                },
            )
            .map_err(|e| e.to_string())?;
        Ok(ControlStep {
            command: out.tau,
            xd: out.xd,
            s: out.s,
            p: Vector3::zeros(),
            saturated: out.saturated,
            max_theta: ctrl.snapshot().theta.amax(),
        })
    })
}

/// The joint PID (voltage output, joint feedback) on the voltage-driven
/// plant `arm`. The scenario's reference and elbow replace the params'.
pub fn run_joint_pid(
    scenario: &Scenario,
    arm: &ArmParams,
    params: JointPidParams,
    opts: &RunOptions,
) -> RunOutcome {
    let params = JointPidParams {
        reference: scenario.reference,
        elbow: scenario.elbow,
        ..params
    };
    let mut ctrl = match JointPid::new(params) {
        Ok(c) => c,
        Err(e) => return failed_outcome(e.to_string()),
    };
    run_loop(scenario, arm, Actuation::Voltage, opts, |t, h, m| {
        let out = ctrl
            .step(
                t,
                h,
                &JointPidInputs {
                    q: m.q,
                    qd: m.qd,
                    ..Default::default()
                },
            )
            .map_err(|e| e.to_string())?;
        Ok(ControlStep {
            command: out.u,
            xd: out.xd,
            s: out.e,
            p: Vector3::zeros(),
            saturated: out.saturated,
            max_theta: 0.0,
        })
    })
}

/// The computed-torque controller (torque output, joint feedback, its
/// nominal model in `params`) on `arm` through the PI current drive on the
/// motors (actuation 3, the drive's settings from `opts.drive`). The
/// scenario's reference and elbow replace the params'.
pub fn run_computed_torque(
    scenario: &Scenario,
    arm: &ArmParams,
    params: ComputedTorqueParams,
    opts: &RunOptions,
) -> RunOutcome {
    let params = ComputedTorqueParams {
        reference: scenario.reference,
        elbow: scenario.elbow,
        ..params
    };
    let mut ctrl = match ComputedTorque::new(params) {
        Ok(c) => c,
        Err(e) => return failed_outcome(e.to_string()),
    };
    run_loop(scenario, arm, Actuation::CurrentDrive, opts, |t, h, m| {
        let out = ctrl
            .step(
                t,
                h,
                &ComputedTorqueInputs {
                    q: m.q,
                    qd: m.qd,
                    ..Default::default()
                },
            )
            .map_err(|e| e.to_string())?;
        Ok(ControlStep {
            command: out.tau,
            xd: out.xd,
            s: out.e,
            p: Vector3::zeros(),
            saturated: out.saturated,
            max_theta: 0.0,
        })
    })
}

fn failed_outcome(msg: String) -> RunOutcome {
    RunOutcome {
        metrics: Tally::new(0.0).finish(true),
        failure: Some(msg),
        trace: Vec::new(),
        t_end: 0.0,
    }
}

/// One sample of a run recorded elsewhere (for example through the FMUs by
/// the co-simulation master), for [`metrics_of`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecordedSample {
    pub t: f64,
    pub x: Vector3<f64>,
    pub xd: Vector3<f64>,
    pub command: Vector3<f64>,
    /// Whether the controller clamped the command at this sample.
    pub saturated: bool,
    pub p: Vector3<f64>,
}

/// The same [`Metrics`] as the runner's, from recorded samples (`max_theta`
/// is not observable from outside and is left at 0): one definition of the
/// metrics for every way of running the experiment.
pub fn metrics_of(transient: f64, samples: impl IntoIterator<Item = RecordedSample>) -> Metrics {
    let mut tally = Tally::new(transient);
    for s in samples {
        tally.add(s.t, &s.x, &s.xd);
        tally.add_command(s.t, &s.command);
        tally.steps += 1;
        tally.saturated += s.saturated as usize;
        tally.max_command = tally.max_command.max(s.command.amax());
        tally.max_p = tally.max_p.max(s.p.amax());
    }
    tally.finish(false)
}

/// The paper's reported figures (docs/control.md, "The experiment"): max error (m) and
/// ratio per workspace axis, voltage AFSMC and torque baseline.
pub const PAPER_VOLTAGE: ([f64; 3], [f64; 3]) = ([0.82e-3, 1.4e-3, 2.1e-3], [0.013, 0.0054, 0.012]);
pub const PAPER_TORQUE: ([f64; 3], [f64; 3]) = ([0.058, 0.045, 0.049], [0.14, 0.15, 0.02]);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn initial_state_is_the_documented_one() {
        let s = Scenario::paper_default();
        let arm = ArmParams::paper_default();
        let z = s.initial_state(&geometry_of(&arm)).unwrap();
        let expected = Vector3::new(0.0, 0.4771, -1.5108) + s.initial_offset;
        assert!((z.q - expected).amax() < 1e-4, "{}", z.q);
        assert_eq!(s.steps(), 10_000);
    }

    #[test]
    fn payload_moves_the_centre_of_mass_out() {
        let arm = ArmParams::paper_default();
        let p = with_payload(&arm, 1.0);
        assert!((p.links.m[2] - 3.0).abs() < 1e-15);
        // (2 * 0.25 + 1 * 0.5) / 3
        assert!((p.links.lc[2] - 1.0 / 3.0).abs() < 1e-15);
        assert!(p.validate().is_ok());
        assert_eq!(with_payload(&arm, 0.0), arm);
    }

    #[test]
    fn noise_is_standard_normal() {
        let mut n = Noise { state: 7 };
        let v: Vec<f64> = (0..20000).map(|_| n.normal()).collect();
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64;
        assert!(
            mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
            "{mean} {var}"
        );
    }
}
