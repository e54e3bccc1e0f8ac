//! Helpers shared by the integration tests: the Python reference runner, a
//! small deterministic random generator and random valid link parameters.
#![allow(dead_code)] // each test binary uses a different subset

use afsmc::physics::LinkParams;
use nalgebra::Vector3;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Runs `$AFSMC_PYTHON tests/python/<script>` with `request` on stdin and
/// returns its JSON answer. Panics (fails the test, never skips it) when the
/// interpreter is not configured or the script fails. The request is also
/// written next to the test binary's temporary files for debugging.
pub fn run_python(script: &str, tag: &str, request: &serde_json::Value) -> serde_json::Value {
    let python = std::env::var("AFSMC_PYTHON").ok().filter(|p| !p.is_empty());
    let python = python.unwrap_or_else(|| {
        panic!(
            "AFSMC_PYTHON is not set: the reference tests need the Python environment with \
             Pinocchio and scipy (scripts/test.sh sets it to .venv/bin/python; by hand: \
             AFSMC_PYTHON=/path/to/.venv/bin/python cargo nextest run ...)"
        )
    });
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python");
    let text = serde_json::to_string(request).unwrap();
    // Integration tests have CARGO_TARGET_TMPDIR; examples do not.
    let tmp = option_env!("CARGO_TARGET_TMPDIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target/tmp"));
    std::fs::create_dir_all(&tmp).unwrap();
    let dump = tmp.join(format!("{script}.{tag}.request.json"));
    std::fs::write(&dump, &text).unwrap();
    let mut child = Command::new(&python)
        .arg(dir.join(script))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start AFSMC_PYTHON={python}: {e}"));
    child
        .stdin
        .take()
        .unwrap()
        .write_all(text.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    if !out.status.success() {
        panic!(
            "{python} tests/python/{script} failed ({}); request in {}\n{}",
            out.status,
            dump.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("tests/python/{script} wrote no valid JSON: {e}"))
}

/// Deterministic generator (64-bit LCG, top 53 bits), so that the tests need
/// no extra crate and every run sees the same cases.
pub struct Lcg(pub u64);

impl Lcg {
    pub fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64) / ((1u64 << 53) as f64)
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    pub fn vec3(&mut self, lo: f64, hi: f64) -> Vector3<f64> {
        Vector3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }
}

/// A random but physically valid link set: unequal lengths and masses,
/// centres of mass away from mid-link, and principal inertias built from
/// second moments of mass (so they satisfy the triangle inequality).
pub fn random_links(rng: &mut Lcg) -> LinkParams {
    let d1 = rng.range(0.2, 1.0);
    let a2 = rng.range(0.2, 1.0);
    let a3 = rng.range(0.2, 1.0);
    let lengths = [d1, a2, a3];
    let m = rng.vec3(0.5, 5.0);
    let lc = Vector3::from_fn(|i, _| lengths[i] * rng.range(0.1, 0.9));
    let (mut ixx, mut iyy, mut izz) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    for i in 0..3 {
        let s = rng.vec3(1e-4, 0.08);
        ixx[i] = s[1] + s[2];
        iyy[i] = s[0] + s[2];
        izz[i] = s[0] + s[1];
    }
    LinkParams {
        d1,
        a2,
        a3,
        m,
        lc,
        ixx,
        iyy,
        izz,
    }
}

/// The JSON form of link parameters the Python scripts read.
pub fn links_json(l: &LinkParams) -> serde_json::Value {
    serde_json::json!({
        "d1": l.d1, "a2": l.a2, "a3": l.a3,
        "m": l.m.as_slice(), "lc": l.lc.as_slice(),
        "ixx": l.ixx.as_slice(), "iyy": l.iyy.as_slice(), "izz": l.izz.as_slice(),
    })
}

pub fn vec3(v: &serde_json::Value) -> Vector3<f64> {
    Vector3::from_fn(|i, _| v[i].as_f64().expect("number"))
}

pub fn mat3(v: &serde_json::Value) -> nalgebra::Matrix3<f64> {
    nalgebra::Matrix3::from_fn(|i, j| v[i][j].as_f64().expect("number"))
}

/// An open-loop experiment: a plant configuration and an input held over
/// segments of `hold` seconds, the same on the Rust and the Python side.
pub struct OpenLoop {
    pub name: &'static str,
    pub config: afsmc::physics::PlantConfig,
    pub t0: f64,
    pub duration: f64,
    /// The shorter window the CI test runs (the Python reference costs
    /// about 0.1 ms per RHS evaluation; the study runs `duration`).
    pub ci_duration: f64,
    /// Input hold interval; a multiple of the 1 ms communication step. The
    /// runs are compared at the end of every hold interval, so it is short
    /// (<= 20 ms) even where the input changes rarely.
    pub hold: f64,
    /// (command, external disturbance) at the start of each hold segment.
    pub input: fn(f64) -> (Vector3<f64>, Vector3<f64>),
}

/// The communication step of every open-loop comparison, s.
pub const COMM_STEP: f64 = 1e-3;

impl OpenLoop {
    pub fn segments(&self) -> usize {
        (self.duration / self.hold).round() as usize
    }
    fn steps_per_segment(&self) -> usize {
        (self.hold / COMM_STEP).round() as usize
    }
    fn segment_start(&self, k: usize) -> f64 {
        self.t0 + k as f64 * self.hold
    }

    pub fn reference_request(&self, rtol: f64, atol: f64) -> serde_json::Value {
        let c = &self.config;
        let segments: Vec<_> = (0..self.segments())
            .map(|k| {
                let (u, d) = (self.input)(self.segment_start(k));
                serde_json::json!({"t1": self.segment_start(k + 1), "u": u.as_slice(), "d": d.as_slice()})
            })
            .collect();
        serde_json::json!({
            "arm": serde_json::to_value(&c.arm).unwrap(),
            "actuation": c.actuation.code(),
            "drive": serde_json::to_value(c.drive).unwrap(),
            "profile": c.disturbance.code(),
            "dist_peak": c.disturbance_peak().as_slice(),
            "t0": self.t0,
            "initial": {"q": c.initial.q.as_slice(), "qd": c.initial.qd.as_slice(), "i": c.initial.i.as_slice()},
            "rtol": rtol, "atol": atol,
            "segments": segments,
        })
    }

    /// Runs the Rust plant with `integrator`; returns the state at each
    /// segment end and the total RHS evaluations.
    pub fn run_plant(
        &self,
        integrator: afsmc::physics::IntegratorSettings,
        friction: Option<(afsmc::physics::FrictionModel, f64)>,
    ) -> (Vec<afsmc::physics::JointState>, u64) {
        use afsmc::physics::{Actuation, Plant, PlantInputs};
        let mut config = self.config.clone();
        config.integrator = integrator;
        if let Some((model, v_eps)) = friction {
            config.arm.friction.model = model;
            config.arm.friction.v_eps = v_eps;
        }
        let mut plant = Plant::new(config).unwrap();
        plant.reset(self.t0);
        let mut out = Vec::with_capacity(self.segments());
        let mut evals = 0u64;
        for k in 0..self.segments() {
            let (u, d) = (self.input)(self.segment_start(k));
            let inputs = match self.config.actuation {
                Actuation::Voltage => PlantInputs {
                    u,
                    d_u: d,
                    ..Default::default()
                },
                Actuation::Torque => PlantInputs {
                    tau: u,
                    d_tau: d,
                    ..Default::default()
                },
                // The drives take torques and are disturbed in volts.
                Actuation::CurrentDrive | Actuation::VoltageDrive => PlantInputs {
                    tau: u,
                    d_u: d,
                    ..Default::default()
                },
            };
            for _ in 0..self.steps_per_segment() {
                evals += plant.step(&inputs, COMM_STEP).unwrap().rhs_evaluations as u64;
            }
            out.push(*plant.state());
        }
        (out, evals)
    }
}

/// Largest |q| and |I| differences between a Rust run and a reference
/// (infinite if the run stopped being finite).
pub fn max_errors(run: &[afsmc::physics::JointState], reference: &serde_json::Value) -> (f64, f64) {
    let (mut eq, mut ei) = (0.0f64, 0.0f64);
    for (k, s) in run.iter().enumerate() {
        // f64::max and amax skip NaN: a diverged run must count as infinite.
        if !s.to_vector().iter().all(|v| v.is_finite()) {
            return (f64::INFINITY, f64::INFINITY);
        }
        eq = eq.max((s.q - vec3(&reference["q"][k])).amax());
        ei = ei.max((s.i - vec3(&reference["i"][k])).amax());
    }
    (eq, ei)
}

/// The experiment's initial state (docs/control.md, "The experiment"): elbow-up IK of
/// Xd(0) plus (0.05, -0.05, 0.05) rad, at rest, no current.
pub fn experiment_initial() -> afsmc::physics::JointState {
    afsmc::physics::JointState {
        q: Vector3::new(0.0, 0.4771, -1.5108) + Vector3::new(0.05, -0.05, 0.05),
        qd: Vector3::zeros(),
        i: Vector3::zeros(),
    }
}

/// The open-loop experiments of the reference comparison and the
/// integrator study: voltage steps, staircase sinusoids with the built-in
/// sinusoidal disturbance, a saturating chirp, the built-in pulses, and a
/// torque-mode run.
pub fn open_loop_cases() -> Vec<OpenLoop> {
    use afsmc::physics::{Actuation, DisturbanceProfile, PlantConfig};
    use std::f64::consts::PI;
    let voltage = |dist| PlantConfig {
        disturbance: dist,
        initial: experiment_initial(),
        ..Default::default()
    };
    vec![
        OpenLoop {
            name: "voltage steps",
            config: voltage(DisturbanceProfile::None),
            t0: 0.0,
            duration: 2.0,
            ci_duration: 1.0,
            hold: 0.02,
            input: |t| {
                let u = match (t / 0.5) as usize {
                    0 => Vector3::new(10.0, 25.0, -12.0),
                    1 => Vector3::new(-20.0, 5.0, 15.0),
                    2 => Vector3::new(30.0, -30.0, 0.0),
                    _ => Vector3::zeros(),
                };
                (u, Vector3::zeros())
            },
        },
        OpenLoop {
            name: "sinusoids + built-in sinusoid",
            config: voltage(DisturbanceProfile::Sinusoid),
            t0: 0.0,
            duration: 2.0,
            ci_duration: 0.6,
            hold: 0.01,
            input: |t| {
                let u = Vector3::new(
                    20.0 * (2.0 * PI * 0.5 * t).sin(),
                    12.0 + 15.0 * (2.0 * PI * 1.0 * t).sin(),
                    3.0 + 10.0 * (2.0 * PI * 2.0 * t).cos(),
                );
                (u, Vector3::zeros())
            },
        },
        OpenLoop {
            name: "saturating chirp 0.2-5 Hz",
            config: voltage(DisturbanceProfile::None),
            t0: 0.0,
            duration: 2.0,
            ci_duration: 0.6,
            hold: 0.005,
            input: |t| {
                let s = 50.0 * (2.0 * PI * (0.2 * t + 1.2 * t * t)).sin();
                (
                    Vector3::new(s, 0.6 * s + 10.0, -0.4 * s),
                    Vector3::new(0.0, 2.0, -1.0),
                )
            },
        },
        OpenLoop {
            name: "built-in pulses (t = 2.4-4.2 s)",
            config: voltage(DisturbanceProfile::SmoothPulses),
            t0: 2.4,
            duration: 1.8,
            ci_duration: 1.2,
            hold: 0.02,
            input: |t| {
                (
                    Vector3::new(0.0, 12.0 + 4.0 * (t * 5.0).floor().rem_euclid(2.0), 4.0),
                    Vector3::zeros(),
                )
            },
        },
        OpenLoop {
            name: "torque mode + built-in sinusoid",
            config: PlantConfig {
                actuation: Actuation::Torque,
                ..voltage(DisturbanceProfile::Sinusoid)
            },
            t0: 0.0,
            duration: 2.0,
            ci_duration: 0.8,
            hold: 0.01,
            input: |t| {
                let tau = Vector3::new(
                    20.0 * (2.0 * PI * 0.8 * t).sin(),
                    40.0 + 30.0 * (2.0 * PI * 1.5 * t).sin(),
                    10.0 * (2.0 * PI * t).cos(),
                );
                (tau, Vector3::new(1.0, 0.0, -2.0))
            },
        },
    ]
}

/// The open-loop runs of the drive modes (actuation 3 and 4) for the Radau
/// comparison: torque commands through each drive, with a voltage
/// disturbance and a built-in profile, and commands large enough to drive
/// the terminal voltage into the supply limit (so that the saturation and
/// the current loop's anti-windup are compared too).
pub fn drive_open_loop_cases() -> Vec<OpenLoop> {
    use afsmc::physics::{Actuation, DisturbanceProfile, PlantConfig};
    use std::f64::consts::PI;
    let drive = |actuation, dist| PlantConfig {
        actuation,
        disturbance: dist,
        initial: experiment_initial(),
        ..Default::default()
    };
    vec![
        OpenLoop {
            name: "current drive + built-in sinusoid",
            config: drive(Actuation::CurrentDrive, DisturbanceProfile::Sinusoid),
            t0: 0.0,
            duration: 2.0,
            ci_duration: 0.5,
            hold: 0.01,
            input: |t| {
                // Joint 2 asks for 250 N m (36 A) from t = 0.3 s for 0.1 s:
                // beyond the supply, so the loop saturates and must not wind
                // up.
                let burst = if (0.3..0.4).contains(&t) { 210.0 } else { 0.0 };
                let tau = Vector3::new(
                    20.0 * (2.0 * PI * 0.8 * t).sin(),
                    40.0 + burst + 30.0 * (2.0 * PI * 1.5 * t).sin(),
                    10.0 * (2.0 * PI * t).cos(),
                );
                (tau, Vector3::new(1.0, 0.0, -2.0))
            },
        },
        OpenLoop {
            name: "open-loop voltage drive + built-in pulses",
            config: drive(Actuation::VoltageDrive, DisturbanceProfile::SmoothPulses),
            t0: 2.4,
            duration: 1.8,
            ci_duration: 0.5,
            hold: 0.01,
            input: |t| {
                let s = 180.0 * (2.0 * PI * (0.5 * (t - 2.4) + 1.5 * (t - 2.4).powi(2))).sin();
                (
                    Vector3::new(0.3 * s, 40.0 + 0.5 * s, -0.2 * s),
                    Vector3::new(0.5, -1.0, 0.0),
                )
            },
        },
    ]
}
