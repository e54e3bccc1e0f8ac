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

/// Replays `inputs` to `ctrl` for `n` updates, from the initial state
/// (`reset`) at the start of every pass over the recording; `step` makes
/// one update at t and says whether it saturated. Returns the number of
/// saturated updates. The closures take the controller as an argument, so
/// each call is monomorphised and inlined as a hand-written loop is.
pub fn replay<C, I>(
    ctrl: &mut C,
    inputs: &[I],
    n: usize,
    reset: impl Fn(&mut C),
    step: impl Fn(&mut C, f64, &I) -> bool,
) -> usize {
    let mut saturated = 0usize;
    for k in 0..n {
        let j = k % inputs.len();
        if j == 0 {
            reset(ctrl);
        }
        saturated += usize::from(step(ctrl, j as f64 * H, black_box(&inputs[j])));
    }
    saturated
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
            let saturated = match kernel {
                "afsmc_step" => replay(
                    &mut Afsmc::new(AfsmcParams::default()).unwrap(),
                    &record_voltage_loop(),
                    n,
                    Afsmc::reset,
                    |c, t, i| black_box(c.step(t, H, i).unwrap()).saturated,
                ),
                "computed_torque_step" => replay(
                    &mut ComputedTorque::new(ComputedTorqueParams::default()).unwrap(),
                    &record_computed_torque_loop(),
                    n,
                    ComputedTorque::reset,
                    |c, t, i| black_box(c.step(t, H, i).unwrap()).saturated,
                ),
                _ => replay(
                    &mut TorqueAfsmc::new(TorqueAfsmcParams::default()).unwrap(),
                    &record_torque_loop(),
                    n,
                    TorqueAfsmc::reset,
                    |c, t, i| black_box(c.step(t, H, i).unwrap()).saturated,
                ),
            };
            if saturated > 0 {
                eprintln!("warning: {saturated} of {n} updates saturated (adaptation skipped)");
            }
        }
        "joint_pid_step" => {
            let saturated = replay(
                &mut JointPid::new(JointPidParams::default()).unwrap(),
                &record_joint_pid_loop(),
                n,
                |c| c.set_integral(Vector3::zeros()),
                |c, t, i| black_box(c.step(t, H, i).unwrap()).saturated,
            );
            if saturated > 0 {
                eprintln!("warning: {saturated} of {n} updates saturated (integration skipped)");
            }
        }
        other => panic!("unknown kernel {other}"),
    }
}
