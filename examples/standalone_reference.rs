//! The Rust models run directly, without FMI, printing CSV: the reference
//! that tests/python/test_fmpy.py compares fmpy's runs of the packaged
//! FMUs with.
//!
//! `cargo run --release --example standalone_reference -- MODEL H N`:
//!
//! - `plant` prints `time,u[1..3],X[1..3],q[1..3],qd[1..3],I[1..3]`: row 0
//!   is the initial state, row k the state after k steps of H s. The
//!   voltages are the inputs held over the step that starts at the row's
//!   time (the test feeds the same columns to fmpy as its input table).
//!   The plant is the physics crate's default with the built-in
//!   disturbance switched off (FMU parameter `dist_profile = 0`).
//! - `afsmc` / `torque` record a closed loop of the default controller
//!   (`AfsmcParams::default()` / `TorqueAfsmcParams::default()`) and the
//!   default plant in voltage / torque mode, started at the design's
//!   initial configuration, Gauss-Seidel (the command of row k is computed
//!   from the measurements of row k and held over the step). Row k holds
//!   the time, the controller's inputs at t_k (`X,q,I` / `q,qd`) and its
//!   outputs for [t_k, t_k + H] (`u,Xd,e,S,P` / `tau,Xd,q_d,s`). The test
//!   replays the recorded inputs to the controller FMU alone.

use afsmc::control::{
    Afsmc, AfsmcInputs, AfsmcParams, TorqueAfsmc, TorqueAfsmcInputs, TorqueAfsmcParams,
};
use afsmc::physics::actuator::DisturbanceProfile;
use afsmc::physics::default_q0;
use afsmc::physics::plant::{Actuation, Plant, PlantConfig, PlantInputs};
use nalgebra::Vector3;

/// Phase-shifted 3 V sines (the same signal as the Rust conformance
/// suite's scenario).
fn voltage(t: f64) -> Vector3<f64> {
    Vector3::from_fn(|i, _| 3.0 * (std::f64::consts::PI * t + i as f64).sin())
}

fn fmt(v: f64) -> String {
    // Shortest representation that round-trips exactly.
    format!("{v:?}")
}

fn plant(h: f64, n: usize) {
    let config = PlantConfig {
        disturbance: DisturbanceProfile::None,
        ..PlantConfig::default()
    };
    let mut p = Plant::new(config).expect("the default plant is valid");
    let mut header = vec!["time".to_owned()];
    for name in ["u", "X", "q", "qd", "I"] {
        for i in 1..=3 {
            header.push(format!("{name}[{i}]"));
        }
    }
    println!("{}", header.join(","));
    for k in 0..=n {
        let t = k as f64 * h;
        let u = voltage(t);
        let s = *p.state();
        let x = p.position();
        let mut row = vec![fmt(t)];
        for v in [&u, &x, &s.q, &s.qd, &s.i] {
            row.extend(v.iter().map(|c| fmt(*c)));
        }
        println!("{}", row.join(","));
        if k < n {
            let inputs = PlantInputs {
                u,
                ..PlantInputs::default()
            };
            p.step(&inputs, h).expect("plant step");
        }
    }
}

fn header(groups: &[&str]) -> String {
    let mut h = vec!["time".to_owned()];
    for name in groups {
        h.extend((1..=3).map(|i| format!("{name}[{i}]")));
    }
    h.join(",")
}

fn row(t: f64, vs: &[&Vector3<f64>]) -> String {
    let mut r = vec![fmt(t)];
    for v in vs {
        r.extend(v.iter().map(|c| fmt(*c)));
    }
    r.join(",")
}

fn loop_plant(actuation: Actuation) -> Plant {
    let mut config = PlantConfig {
        actuation,
        ..PlantConfig::default()
    };
    config.initial.q = default_q0();
    Plant::new(config).expect("the default plant is valid")
}

fn afsmc(h: f64, n: usize) {
    let mut plant = loop_plant(Actuation::Voltage);
    let mut ctrl = Afsmc::new(AfsmcParams::default()).expect("default controller");
    println!("{}", header(&["X", "q", "I", "u", "Xd", "e", "S", "P"]));
    for k in 0..n {
        let t = k as f64 * h;
        let s = *plant.state();
        let inputs = AfsmcInputs {
            x: plant.position(),
            q: s.q,
            i: s.i,
            ..AfsmcInputs::default()
        };
        let out = ctrl.step(t, h, &inputs).expect("controller step");
        println!(
            "{}",
            row(
                t,
                &[&inputs.x, &inputs.q, &inputs.i, &out.u, &out.xd, &out.e, &out.s, &out.p]
            )
        );
        let pin = PlantInputs {
            u: out.u,
            ..PlantInputs::default()
        };
        plant.step(&pin, h).expect("plant step");
    }
}

fn torque(h: f64, n: usize) {
    let mut plant = loop_plant(Actuation::Torque);
    let mut ctrl = TorqueAfsmc::new(TorqueAfsmcParams::default()).expect("default controller");
    println!("{}", header(&["q", "qd", "tau", "Xd", "q_d", "s"]));
    for k in 0..n {
        let t = k as f64 * h;
        let s = *plant.state();
        let inputs = TorqueAfsmcInputs {
            q: s.q,
            qd: s.qd,
            ..TorqueAfsmcInputs::default()
        };
        let out = ctrl.step(t, h, &inputs).expect("controller step");
        println!(
            "{}",
            row(
                t,
                &[&inputs.q, &inputs.qd, &out.tau, &out.xd, &out.q_d, &out.s]
            )
        );
        let pin = PlantInputs {
            tau: out.tau,
            ..PlantInputs::default()
        };
        plant.step(&pin, h).expect("plant step");
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: standalone_reference plant|afsmc|torque H N";
    let model = args.get(1).expect(usage);
    let h: f64 = args.get(2).and_then(|s| s.parse().ok()).expect(usage);
    let n: usize = args.get(3).and_then(|s| s.parse().ok()).expect(usage);
    match model.as_str() {
        "plant" => plant(h, n),
        "afsmc" => afsmc(h, n),
        "torque" => torque(h, n),
        other => panic!("unknown model `{other}`; {usage}"),
    }
}
