//! Cost of the plant at the default settings (PlantConfig::default):
//! one right-hand-side evaluation, and one 1 ms communication step in
//! voltage mode (with the built-in disturbance active) and in torque mode.
//! Run: `cargo bench --bench plant`.

use afsmc::physics::{Actuation, JointState, Plant, PlantConfig, PlantInputs};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;

fn moving_state() -> JointState {
    JointState {
        q: Vector3::new(0.05, 0.4271, -1.4608),
        qd: Vector3::new(0.3, -0.2, 0.5),
        i: Vector3::new(1.5, 4.0, -0.8),
    }
}

fn bench(c: &mut Criterion) {
    let config = PlantConfig {
        initial: moving_state(),
        ..Default::default()
    };
    let plant = Plant::new(config.clone()).unwrap();
    let z = moving_state().to_vector();
    let inputs = PlantInputs {
        u: Vector3::new(5.0, 12.0, -3.0),
        ..Default::default()
    };
    c.bench_function("rhs (voltage mode)", |b| {
        b.iter(|| plant.derivative(black_box(3.2), black_box(&z), black_box(&inputs)))
    });

    // A 1 ms step from a state reached by driving the arm, restored before
    // each step so that every sample sees the same work.
    for (name, actuation) in [
        (
            "step 1 ms (voltage, default integrator)",
            Actuation::Voltage,
        ),
        ("step 1 ms (torque, default integrator)", Actuation::Torque),
    ] {
        let mut p = Plant::new(PlantConfig {
            actuation,
            ..config.clone()
        })
        .unwrap();
        let inputs = PlantInputs {
            u: Vector3::new(5.0, 12.0, -3.0),
            tau: Vector3::new(5.0, 30.0, 2.0),
            ..Default::default()
        };
        p.reset(2.8);
        for _ in 0..200 {
            p.step(&inputs, 1e-3).unwrap();
        }
        let snap = p.snapshot();
        c.bench_function(name, |b| {
            b.iter(|| {
                p.restore(&snap);
                p.step(black_box(&inputs), 1e-3).unwrap()
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
