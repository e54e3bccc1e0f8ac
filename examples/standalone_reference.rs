//! The Rust models run directly, without FMI, printing CSV: the reference
//! that tests/python/test_fmpy.py compares fmpy's runs of the packaged
//! FMUs with.
//!
//! `cargo run --release --example standalone_reference -- plant H N`
//! prints `time,u[1],u[2],u[3],X[1..3],q[1..3],qd[1..3],I[1..3]`: row 0 is
//! the initial state, row k the state after k steps of H s. The voltages
//! are the inputs held over the step that starts at the row's time (the
//! test feeds the same columns to fmpy as its input table). The plant is
//! the design brief's default with the built-in disturbance switched off
//! (FMU parameter `dist_profile = 0`).

use afsmc::physics::actuator::DisturbanceProfile;
use afsmc::physics::plant::{Plant, PlantConfig, PlantInputs};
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

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: standalone_reference plant H N";
    let model = args.get(1).expect(usage);
    let h: f64 = args.get(2).and_then(|s| s.parse().ok()).expect(usage);
    let n: usize = args.get(3).and_then(|s| s.parse().ok()).expect(usage);
    match model.as_str() {
        "plant" => plant(h, n),
        other => panic!("unknown model `{other}`; {usage}"),
    }
}
