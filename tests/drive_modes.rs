//! The drive modes of ArmPlant (actuation 3 and 4, docs/control.md, "The baseline on the voltage-driven motors") on
//! the Rust plant, and the guarantee that adding them changed nothing in
//! actuation 1 and 2.

mod common;

use afsmc::control::{AfsmcParams, Variant};
use afsmc::experiment::{self, RunOptions, Scenario};
use afsmc::physics::{ArmParams, JointState, Method, Plant, PlantConfig, PlantInputs};
use common::open_loop_cases;
use std::collections::BTreeMap;
use std::path::Path;

/// FNV-1a over the bits of a sequence of f64: equal hashes mean (with
/// overwhelming probability) equal bits.
#[derive(Clone, Copy)]
struct BitHash(u64);

impl BitHash {
    fn new() -> Self {
        BitHash(0xcbf2_9ce4_8422_2325)
    }
    fn add(&mut self, x: f64) {
        for b in x.to_bits().to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn add_state(&mut self, s: &JointState) {
        for x in s.to_vector().iter() {
            self.add(*x);
        }
    }
}

const GOLDEN: &str = "tests/data/modes_1_2_bits.json";

/// Hashes of trajectories in actuation 1 and 2: the five open-loop runs of
/// the Radau comparison (their CI windows) with three integrators, and the
/// closed loops of the experiment (every scenario, both controllers, every
/// step's position and command).
fn modes_1_2_hashes() -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let methods = [
        ("default", PlantConfig::default().integrator.method),
        (
            "rosw",
            Method::RosenbrockW {
                rtol: 1e-6,
                atol: 1e-6,
            },
        ),
        ("rk4x2", Method::Rk4 { substeps: 2 }),
    ];
    for case in open_loop_cases() {
        for (tag, method) in methods {
            let integrator = afsmc::physics::IntegratorSettings {
                method,
                ..PlantConfig::default().integrator
            };
            let windowed = common::OpenLoop {
                duration: case.ci_duration,
                config: case.config.clone(),
                ..case
            };
            let (states, evals) = windowed.run_plant(integrator, None);
            let mut h = BitHash::new();
            states.iter().for_each(|s| h.add_state(s));
            out.insert(
                format!("open loop / {} / {tag}", case.name),
                format!("{:016x} {evals}", h.0),
            );
        }
    }
    let arm = ArmParams::paper_default();
    let opts = RunOptions {
        record_every: 1,
        ..Default::default()
    };
    for scenario in [
        Scenario::paper_default(),
        Scenario::harder(),
        Scenario::undisturbed(),
    ] {
        let runs = [
            (
                "voltage AFSMC",
                // The controller the golden file was recorded with: the
                // file pins the plant's modes 1 and 2, not the default law.
                experiment::run_voltage(
                    &scenario,
                    &arm,
                    AfsmcParams {
                        variant: Variant::NominalFeedForward,
                        ..Default::default()
                    },
                    &opts,
                ),
            ),
            (
                "torque baseline",
                experiment::run_torque(&scenario, &arm, Default::default(), &opts),
            ),
        ];
        for (name, run) in runs {
            assert!(run.failure.is_none(), "{name}: {:?}", run.failure);
            let mut h = BitHash::new();
            for s in &run.trace {
                s.x.iter().chain(s.command.iter()).for_each(|v| h.add(*v));
            }
            out.insert(
                format!("closed loop / {name} / {}", scenario.name),
                format!("{:016x}", h.0),
            );
        }
    }
    // One plant stepped by hand in each mode with changing inputs through
    // the default integrator, the plant's own state at every step.
    for actuation in [
        afsmc::physics::Actuation::Voltage,
        afsmc::physics::Actuation::Torque,
    ] {
        let mut p = Plant::new(PlantConfig {
            actuation,
            initial: common::experiment_initial(),
            ..Default::default()
        })
        .unwrap();
        p.reset(2.0);
        let mut h = BitHash::new();
        for k in 0..3000 {
            let phase = k as f64 * 0.01;
            let inputs = PlantInputs {
                u: nalgebra::Vector3::new(30.0 * phase.sin(), 45.0 * phase.cos(), 5.0),
                tau: nalgebra::Vector3::new(60.0 * phase.sin(), 150.0 * phase.cos(), -8.0),
                d_u: nalgebra::Vector3::new(1.0, -0.5, 0.25),
                d_tau: nalgebra::Vector3::new(-2.0, 1.0, 0.5),
            };
            p.step(&inputs, 1e-3).unwrap();
            h.add_state(p.state());
        }
        out.insert(format!("stepped / {actuation:?}"), format!("{:016x}", h.0));
    }
    out
}

/// Actuation 1 and 2 give the same bits as before the drive modes were
/// added: `tests/data/modes_1_2_bits.json` was written by this function on
/// the commit before them (`AFSMC_WRITE_GOLDEN=1` rewrites it and fails
/// the test, so that a rewrite is never a pass; never do that to make this
/// pass). Rewritten once since, at the merge of the
/// platforms work, whose libm functions (physics::math) move these runs in
/// the last bits: with `math` put back on the platform's functions, the
/// merged tree gave the first file's hashes exactly (docs/fmi.md,
/// "Platforms").
#[test]
fn voltage_and_torque_modes_are_bit_identical_to_before_the_drive_modes() {
    let now = modes_1_2_hashes();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(GOLDEN);
    if std::env::var("AFSMC_WRITE_GOLDEN").as_deref() == Ok("1") {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, serde_json::to_string_pretty(&now).unwrap() + "\n").unwrap();
        panic!(
            "AFSMC_WRITE_GOLDEN=1: rewrote {GOLDEN} instead of checking it; run again without \
             it to check, and commit the file only with the reason"
        );
    }
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{GOLDEN}: {e}"));
    let before: BTreeMap<String, String> = serde_json::from_str(&text).unwrap();
    assert_eq!(before.len(), now.len(), "the set of runs changed");
    let changed: Vec<_> = before
        .iter()
        .filter(|(k, v)| now.get(*k) != Some(v))
        .map(|(k, v)| format!("{k}: {v} before, {:?} now", now.get(k)))
        .collect();
    assert!(changed.is_empty(), "{changed:#?}");
}

fn tight() -> afsmc::physics::IntegratorSettings {
    afsmc::physics::IntegratorSettings {
        method: Method::Dopri45 {
            rtol: 1e-12,
            atol: 1e-12,
        },
        h_max: 1e-3,
        max_steps: 1_000_000,
    }
}

/// The current loop of actuation 3 on the full plant (the arm moving under
/// gravity, back EMF, coupled joints): a current step from rest answers as
/// the designed first-order lag `1 - exp(-w_c t)`, `w_c = 2 pi
/// drive_bandwidth`, because the tuning cancels the motor's pole and the
/// drive feeds the back EMF forward (exact when drive_R, drive_L are the
/// motor's). Steps are sized to stay below the supply limit. A drive tuned
/// on an inductance 20 % off misses the same bound by far.
#[test]
fn current_step_response_matches_the_designed_bandwidth() {
    use afsmc::physics::{Actuation, DisturbanceProfile};
    use nalgebra::Vector3;
    let run = |bandwidth: f64, l_factor: f64| {
        let mut config = PlantConfig {
            actuation: Actuation::CurrentDrive,
            disturbance: DisturbanceProfile::None,
            initial: common::experiment_initial(),
            integrator: tight(),
            ..Default::default()
        };
        config.drive.bandwidth = Vector3::repeat(bandwidth);
        config.drive.inductance *= l_factor;
        let arm = config.arm.clone();
        let wc = 2.0 * std::f64::consts::PI * bandwidth;
        // About 15 V of proportional action on the largest step.
        let i_step = Vector3::new(1.0, 0.8, -0.6) * (15.0 / (wc * arm.motors.inductance[0]));
        let tau = i_step.component_mul(&arm.torque_per_amp());
        let mut p = Plant::new(config).unwrap();
        let inputs = PlantInputs {
            tau,
            ..Default::default()
        };
        let h = 0.02 / wc;
        let (mut worst, mut crossing) = (0.0f64, [f64::NAN; 3]);
        let mut last = Vector3::zeros();
        for k in 1..=300 {
            p.step(&inputs, h).unwrap();
            let t = k as f64 * h;
            let i = p.state().i;
            let ideal = i_step * (1.0 - (-wc * t).exp());
            worst = worst.max(((i - ideal).component_div(&i_step)).amax());
            for j in 0..3 {
                // Where the response crosses 1 - 1/e of the step.
                let target = (1.0 - (-1.0f64).exp()) * i_step[j];
                if crossing[j].is_nan() && (i[j] - target) * i_step[j].signum() >= 0.0 {
                    let frac = (target - last[j]) / (i[j] - last[j]);
                    crossing[j] = t - h + frac * h;
                }
            }
            last = i;
        }
        let tau_measured = crossing.map(|c| c * wc);
        (worst, tau_measured)
    };
    for bandwidth in [100.0, 1000.0, 5000.0] {
        let (worst, tc) = run(bandwidth, 1.0);
        eprintln!(
            "{bandwidth} Hz: largest deviation from 1 - exp(-w_c t): {worst:.2e} of the step; \
             63 % rise at {tc:?} / w_c"
        );
        assert!(worst < 1e-6, "{bandwidth} Hz: {worst:e}");
        // The 63 % point falls on a sample (t = 50 h = 1 / w_c).
        assert!(tc.iter().all(|c| (c - 1.0).abs() < 1e-6), "{tc:?}");
        let (mistuned, _) = run(bandwidth, 1.2);
        eprintln!("{bandwidth} Hz, drive_L = 1.2 L: {mistuned:.2e}");
        assert!(mistuned > 1e-2, "{bandwidth} Hz mistuned: {mistuned:e}");
    }
}

/// Largest |X - X_ideal| between the baseline through the current drive at
/// `bandwidth` and through the ideal drive, undisturbed, over the whole run
/// and after the transient, m.
fn gap_to_the_ideal_drive(bandwidth: f64, u_max: f64, offset: bool) -> (f64, f64) {
    use afsmc::physics::{Actuation, DriveParams};
    let mut arm = ArmParams::paper_default();
    arm.u_max = u_max;
    let base = Scenario::undisturbed();
    let scenario = Scenario {
        duration: 4.0,
        initial_offset: if offset {
            base.initial_offset
        } else {
            nalgebra::Vector3::zeros()
        },
        ..base
    };
    let mut drive = DriveParams::nominal(&arm.motors);
    drive.bandwidth.fill(bandwidth);
    let opts = RunOptions {
        record_every: 1,
        drive: Some(drive),
        ..Default::default()
    };
    // The controller keeps its own limit (137.9 N m, the default supply's
    // stall torque) whatever the plant's supply.
    let ideal = experiment::run_torque_on(
        &scenario,
        &arm,
        Actuation::Torque,
        Default::default(),
        &opts,
    );
    let drive = experiment::run_torque_on(
        &scenario,
        &arm,
        Actuation::CurrentDrive,
        Default::default(),
        &opts,
    );
    assert!(
        ideal.failure.is_none() && drive.failure.is_none(),
        "{:?} {:?}",
        ideal.failure,
        drive.failure
    );
    let (mut all, mut window) = (0.0f64, 0.0f64);
    for (a, b) in ideal.trace.iter().zip(&drive.trace) {
        let d = (a.x - b.x).amax();
        all = all.max(d);
        if a.t >= scenario.transient {
            window = window.max(d);
        }
    }
    (all, window)
}

/// With an ever faster current loop the baseline's closed loop through the
/// drive approaches the ideal drive's. Started on the path at rest (no
/// offset: the first command is 0) and with the supply limit out of the
/// way (u_max x 10), the gap after the transient falls about in proportion
/// to 1 / bandwidth (the current lags its reference by about 1 / w_c):
/// measured 8.8e-7, 1.8e-7 and 4.9e-8 m at 1, 5 and 25 kHz. It cannot
/// vanish: a finite loop always lags; the commands are held over each
/// 1 ms step, so the reference jumps and a fast loop meets even a 400 V
/// limit at the jumps (at 25 kHz the gap over the whole run grows again:
/// 5.7e-5 m, against 1.6e-6 m at 5 kHz); and at the real 40 V supply the
/// drive cannot deliver the stall torque the controller asks for in a
/// transient once the joints move (back EMF), which the ideal drive
/// ignores: with the scenario's initial offset the runs differ by about
/// 2 mm in the transient, under 1.1 um after it.
#[test]
fn a_fast_current_drive_approaches_the_ideal_drive() {
    let bandwidths = [1000.0, 5000.0, 25000.0];
    let smooth: Vec<(f64, f64)> = bandwidths
        .iter()
        .map(|&f| gap_to_the_ideal_drive(f, 400.0, false))
        .collect();
    for (f, g) in bandwidths.iter().zip(&smooth) {
        let real = gap_to_the_ideal_drive(*f, 40.0, false);
        let offset = gap_to_the_ideal_drive(*f, 40.0, true);
        eprintln!(
            "{f} Hz: max |X - X_ideal| over the run / for t >= 2 s: {:.3e} / {:.3e} m at \
             u_max = 400 V, no offset; {:.3e} / {:.3e} m at 40 V; {:.3e} / {:.3e} m at 40 V with \
             the offset",
            g.0, g.1, real.0, real.1, offset.0, offset.1
        );
    }
    let window: Vec<f64> = smooth.iter().map(|g| g.1).collect();
    for k in 0..2 {
        assert!(window[k] / window[k + 1] > 3.0, "{window:?}");
    }
    assert!(window[2] < 1e-7, "{window:?}");
}

/// The drive rows of the experiment (README, docs/control.md; measured
/// through the FMUs by `afsmc reproduce`, the same on this runner): the
/// baseline through each drive within 20 % of the measured max |e| per
/// axis, as tests/closed_loop.rs does for the other rows; and through the
/// current drive its error does not depend on the voltage disturbance (the
/// loop rejects it): the three scenarios within 1 % of each other.
#[test]
fn the_baseline_through_the_drives_tracks_as_measured() {
    use afsmc::physics::Actuation;
    let arm = ArmParams::paper_default();
    let opts = RunOptions::default();
    let run = |a, sc: &Scenario| {
        let o = experiment::run_torque_on(sc, &arm, a, Default::default(), &opts);
        assert!(o.failure.is_none(), "{a:?} {}: {:?}", sc.name, o.failure);
        o.metrics.max_abs_error * 1e3
    };
    let scenarios = [
        Scenario::paper_default(),
        Scenario::harder(),
        Scenario::undisturbed(),
    ];
    let measured = [
        (
            Actuation::CurrentDrive,
            [
                [1.037, 0.495, 2.424],
                [1.037, 0.496, 2.424],
                [1.038, 0.495, 2.425],
            ],
        ),
        (
            Actuation::VoltageDrive,
            [
                [1.404, 1.343, 2.161],
                [1.842, 1.573, 1.718],
                [1.045, 0.498, 2.441],
            ],
        ),
    ];
    for (a, rows) in measured {
        let errors: Vec<_> = scenarios.iter().map(|sc| run(a, sc)).collect();
        for ((sc, e), m) in scenarios.iter().zip(&errors).zip(rows) {
            eprintln!("{a:?} {}: {:.3} {:.3} {:.3} mm", sc.name, e[0], e[1], e[2]);
            for i in 0..3 {
                // Within 20 % either way: a loop that got much better is
                // as much a change to explain as one that got worse.
                assert!(
                    (e[i] - m[i]).abs() <= 0.2 * m[i],
                    "{a:?} {} axis {}: {e} against the measured {m:?}",
                    sc.name,
                    i + 1
                );
            }
        }
        if a == Actuation::CurrentDrive {
            for e in &errors[..2] {
                let spread = (e - errors[2]).component_div(&errors[2]).amax();
                assert!(spread < 0.01, "{errors:?}");
            }
        }
    }
}
