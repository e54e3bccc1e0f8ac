//! Runs one kernel `n` times, for instruction counting under callgrind
//! (docs/performance.md): `valgrind --tool=callgrind target/release/examples/kernel_counts <kernel> <n>`.
//! Instructions per call = (Ir at n2 - Ir at n1) / (n2 - n1), so the set-up
//! cancels. Kernels: rhs, plant_step (voltage mode), plant_step_torque
//! (rigid body with ideal drives: the peer of MuJoCo's mj_step),
//! afsmc_step, torque_step, computed_torque_step, joint_pid_step (each
//! update on inputs recorded from a closed loop and replayed, see
//! `record_voltage_loop`; a warning is printed if any update saturated).
//! Optional third/fourth arguments: the plant's
//! integrator code (1 = RK4 with 1 sub-step, 2 = DOPRI45, 3 = BS23,
//! 4 = ROS34PW2, 5 = Tsit5, the default) and tolerance (default 1e-8). With `AFSMC_TIME=1` it also prints the wall time per call
//! (best of 5 passes of n calls), for scripts/bench_peers.py.

#[path = "../benches/support/recorded_loops.rs"]
mod recorded_loops;

use afsmc::control::{
    Afsmc, AfsmcParams, ComputedTorque, ComputedTorqueParams, JointPid, JointPidParams,
    TorqueAfsmc, TorqueAfsmcParams,
};
use afsmc::physics::{Actuation, JointState, Method, Plant, PlantConfig, PlantInputs};
use nalgebra::Vector3;
use recorded_loops::{
    record_computed_torque_loop, record_joint_pid_loop, record_torque_loop, record_voltage_loop, H,
    N,
};
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kernel = args.get(1).map(String::as_str).unwrap_or("rhs");
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let code: i32 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(5);
    let tol: f64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(1e-8);
    let timed = std::env::var("AFSMC_TIME").is_ok_and(|v| v == "1");
    let passes = if timed { 5 } else { 1 };
    let mut best = f64::INFINITY;
    for _ in 0..passes {
        let t0 = std::time::Instant::now();
        once(kernel, n, code, tol);
        best = best.min(t0.elapsed().as_secs_f64());
    }
    if timed {
        println!("{{\"kernel\": \"{kernel}\", \"n\": {n}, \"integrator\": {code}, \"tol\": {tol:e}, \"ns_per_call\": {:.1}}}", best / n as f64 * 1e9);
    }
}

fn once(kernel: &str, n: usize, code: i32, tol: f64) {
    let state = JointState {
        q: Vector3::new(0.05, 0.4271, -1.4608),
        qd: Vector3::new(0.3, -0.2, 0.5),
        i: Vector3::new(1.5, 4.0, -0.8),
    };
    let mut config = PlantConfig {
        initial: state,
        actuation: if kernel == "plant_step_torque" {
            Actuation::Torque
        } else {
            Actuation::Voltage
        },
        ..Default::default()
    };
    config.integrator.method = Method::from_code(code, 1, tol, tol)
        .unwrap_or_else(|| panic!("unknown integrator code {code}"));
    let inputs = PlantInputs {
        u: Vector3::new(5.0, 12.0, -3.0),
        tau: Vector3::new(5.0, 30.0, 2.0),
        ..Default::default()
    };
    match kernel {
        "rhs" => {
            let p = Plant::new(config).unwrap();
            let z = state.to_vector();
            let mut acc = 0.0;
            for k in 0..n {
                acc += p.derivative(black_box(3.2 + k as f64 * 1e-9), black_box(&z), &inputs)[4];
            }
            black_box(acc);
        }
        "plant_step" | "plant_step_torque" => {
            let mut p = Plant::new(config).unwrap();
            p.reset(2.8);
            for _ in 0..n {
                p.step(black_box(&inputs), 1e-3).unwrap();
            }
            black_box(p.state());
        }
        "afsmc_step" | "torque_step" | "computed_torque_step" => {
            // Inputs recorded from a closed loop (kinematic models below),
            // replayed to the controller from its initial state and reset
            // every N updates: each update is one of a real tracking run,
            // unsaturated, with the fuzzy inputs inside the grid and the
            // adaptation law running. (This harness used to hold the
            // inputs at a point 3 cm off the path: the command saturated
            // and anti-windup skipped the adaptation, a cheaper path than
            // the closed loop's.) The recording is set-up, the same for
            // every n, so it cancels in the difference of two runs.
            let (steps, saturated) = if kernel == "afsmc_step" {
                let inputs = record_voltage_loop();
                let mut v = Afsmc::new(AfsmcParams::default()).unwrap();
                let mut saturated = 0usize;
                for k in 0..n {
                    let j = k % N;
                    if j == 0 {
                        v.reset();
                    }
                    let out = v.step(j as f64 * H, H, black_box(&inputs[j])).unwrap();
                    saturated += usize::from(black_box(out).saturated);
                }
                (n, saturated)
            } else if kernel == "computed_torque_step" {
                let inputs = record_computed_torque_loop();
                let mut c = ComputedTorque::new(ComputedTorqueParams::default()).unwrap();
                let mut saturated = 0usize;
                for k in 0..n {
                    let j = k % N;
                    if j == 0 {
                        c.reset();
                    }
                    let out = c.step(j as f64 * H, H, black_box(&inputs[j])).unwrap();
                    saturated += usize::from(black_box(out).saturated);
                }
                (n, saturated)
            } else {
                let inputs = record_torque_loop();
                let mut t = TorqueAfsmc::new(TorqueAfsmcParams::default()).unwrap();
                let mut saturated = 0usize;
                for k in 0..n {
                    let j = k % N;
                    if j == 0 {
                        t.reset();
                    }
                    let out = t.step(j as f64 * H, H, black_box(&inputs[j])).unwrap();
                    saturated += usize::from(black_box(out).saturated);
                }
                (n, saturated)
            };
            if saturated > 0 {
                eprintln!("warning: {saturated} of {steps} updates saturated (adaptation skipped)");
            }
        }
        "joint_pid_step" => {
            let inputs = record_joint_pid_loop();
            let mut c = JointPid::new(JointPidParams::default()).unwrap();
            let mut saturated = 0usize;
            for k in 0..n {
                let j = k % N;
                if j == 0 {
                    c.set_integral(Vector3::zeros());
                }
                let out = c.step(j as f64 * H, H, black_box(&inputs[j])).unwrap();
                saturated += usize::from(black_box(out).saturated);
            }
            if saturated > 0 {
                eprintln!("warning: {saturated} of {n} updates saturated (integration skipped)");
            }
        }
        other => panic!("unknown kernel {other}"),
    }
}
