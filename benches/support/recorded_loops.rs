//! Controller inputs recorded from closed tracking loops, shared by
//! `benches/control.rs` and `examples/kernel_counts.rs`: each update is
//! measured on inputs such a loop produces (unsaturated, fuzzy inputs inside
//! the grid, adaptation running), replayed from the controller's initial
//! state. Held inputs 3 cm off the path, as the harnesses used before,
//! saturated the command, and anti-windup then skipped the adaptation
//! (docs/performance.md 3.2).

use afsmc::control::{
    Afsmc, AfsmcInputs, AfsmcParams, ComputedTorque, ComputedTorqueInputs, ComputedTorqueParams,
    JointPid, JointPidInputs, JointPidParams, TorqueAfsmc, TorqueAfsmcInputs, TorqueAfsmcParams,
};
use afsmc::physics::{Actuation, Elbow, Geometry, JointState, Plant, PlantConfig, PlantInputs};
use nalgebra::Vector3;

/// Length of the recorded loop (2 s at 1 ms) and its step.
pub const N: usize = 2000;
pub const H: f64 = 1e-3;

const GEOMETRY: Geometry = Geometry {
    d1: 0.5,
    a2: 0.5,
    a3: 0.5,
};

/// The voltage law on its nominal task-space model `Xdot = G1 u - F1 + d`
/// (as in the unit test `signs_make_the_fuzzy_term_learn_the_lumped_uncertainty`),
/// from 2 mm off the path start; the inputs of each update.
pub fn record_voltage_loop() -> Vec<AfsmcInputs> {
    let p = AfsmcParams::default();
    let mut c = Afsmc::new(p).unwrap();
    let current = Vector3::new(0.3, 4.0, -1.0);
    let d = Vector3::new(0.03, -0.02, 0.05);
    let mut x = p.reference.path.sample(0.0).x + Vector3::new(0.002, 0.0, -0.001);
    (0..N)
        .map(|j| {
            let q = GEOMETRY.inverse(&x, Elbow::Up).unwrap();
            let inp = AfsmcInputs {
                x,
                q,
                i: current,
                ..Default::default()
            };
            let out = c.step(j as f64 * H, H, &inp).unwrap();
            let g1 = GEOMETRY.jacobian(&q) * (p.gear_hat[0] / p.kb_hat[0]);
            x += (g1 * out.u - g1 * p.r_hat.component_mul(&current) + d) * H;
            inp
        })
        .collect()
}

/// The torque baseline on decoupled unit inertias with a constant load
/// (`qdd = tau - g`), from 2 mrad off the reference; the inputs of each
/// update.
pub fn record_torque_loop() -> Vec<TorqueAfsmcInputs> {
    let p = TorqueAfsmcParams::default();
    let mut c = TorqueAfsmc::new(p).unwrap();
    let r = p.reference.path.sample(0.0);
    let mut q = GEOMETRY.inverse(&r.x, Elbow::Up).unwrap() + Vector3::new(0.002, -0.002, 0.001);
    let mut qd = GEOMETRY.solve_jacobian(&q, &r.v).unwrap();
    let load = Vector3::new(0.0, 5.0, 2.0);
    (0..N)
        .map(|j| {
            let inp = TorqueAfsmcInputs {
                q,
                qd,
                ..Default::default()
            };
            let out = c.step(j as f64 * H, H, &inp).unwrap();
            qd += (out.tau - load) * H;
            q += qd * H;
            inp
        })
        .collect()
}

/// The joint PID on motors that turn a voltage into a joint speed with a
/// first-order lag (`qd' = ((r / Kb) u - load - qd) / T`, T = 30 ms, about
/// the arm's mechanical time constant), from 2 mrad off the reference; the
/// inputs of each update.
pub fn record_joint_pid_loop() -> Vec<JointPidInputs> {
    let p = JointPidParams::default();
    let mut c = JointPid::new(p).unwrap();
    let r = p.reference.path.sample(0.0);
    let mut q = GEOMETRY.inverse(&r.x, Elbow::Up).unwrap() + Vector3::new(0.002, -0.002, 0.001);
    let mut qd = Vector3::zeros();
    let speed_per_volt = 0.05 / 0.35;
    let load = Vector3::new(0.0, 0.3, 0.1);
    (0..N)
        .map(|j| {
            let inp = JointPidInputs {
                q,
                qd,
                ..Default::default()
            };
            let out = c.step(j as f64 * H, H, &inp).unwrap();
            qd += (out.u * speed_per_volt - load - qd) * (H / 0.03);
            q += qd * H;
            inp
        })
        .collect()
}

/// The computed-torque controller on the plant in torque mode (the ideal
/// drive, default disturbance), from 2 mrad off the reference; the inputs
/// of each update. Its law evaluates the nominal model, so a loop on the
/// real dynamics (not unit inertias) gives the updates it really sees.
pub fn record_computed_torque_loop() -> Vec<ComputedTorqueInputs> {
    let p = ComputedTorqueParams::default();
    let r = p.reference.path.sample(0.0);
    let q = GEOMETRY.inverse(&r.x, Elbow::Up).unwrap() + Vector3::new(0.002, -0.002, 0.001);
    let qd = GEOMETRY.solve_jacobian(&q, &r.v).unwrap();
    let mut c = ComputedTorque::new(p).unwrap();
    let mut plant = Plant::new(PlantConfig {
        actuation: Actuation::Torque,
        initial: JointState {
            q,
            qd,
            i: Vector3::zeros(),
        },
        ..Default::default()
    })
    .unwrap();
    (0..N)
        .map(|j| {
            let s = plant.state();
            let inp = ComputedTorqueInputs {
                q: s.q,
                qd: s.qd,
                ..Default::default()
            };
            let out = c.step(j as f64 * H, H, &inp).unwrap();
            plant
                .step(
                    &PlantInputs {
                        tau: out.tau,
                        ..Default::default()
                    },
                    H,
                )
                .unwrap();
            inp
        })
        .collect()
}
