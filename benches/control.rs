//! One update of each controller (issue 3): `step` (command + integrator
//! advance) and `output` (command only), at a typical state on the path.
//! The paper claims the voltage law is cheaper than torque-based control.
//!
//! `cargo bench --bench control`

use afsmc::control::{
    Afsmc, AfsmcInputs, AfsmcParams, TorqueAfsmc, TorqueAfsmcInputs, TorqueAfsmcParams,
};
use afsmc::physics::{Elbow, Geometry};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;

fn bench(c: &mut Criterion) {
    let g = Geometry {
        d1: 0.5,
        a2: 0.5,
        a3: 0.5,
    };
    let x = Vector3::new(0.69, 0.03, 0.31);
    let q = g.inverse(&x, Elbow::Up).unwrap() + Vector3::new(1e-3, -2e-3, 1e-3);
    let va = AfsmcInputs {
        x: g.forward(&q),
        q,
        i: Vector3::new(0.3, 4.0, -1.0),
        ..Default::default()
    };
    let ta = TorqueAfsmcInputs {
        q,
        qd: Vector3::new(0.1, -0.05, 0.2),
        ..Default::default()
    };
    let mut v = Afsmc::new(AfsmcParams::default()).unwrap();
    let mut t = TorqueAfsmc::new(TorqueAfsmcParams::default()).unwrap();
    // Run both for a while so the adaptive state is not trivially zero.
    for k in 0..1000 {
        v.step(k as f64 * 1e-3, 1e-3, &va).unwrap();
        t.step(k as f64 * 1e-3, 1e-3, &ta).unwrap();
    }
    let (v0, t0) = (v.snapshot(), t.snapshot());
    c.bench_function("afsmc_voltage_step", |b| {
        v.restore(&v0);
        b.iter(|| v.step(black_box(1.0), 1e-3, black_box(&va)).unwrap())
    });
    c.bench_function("afsmc_voltage_output", |b| {
        b.iter(|| v.output(black_box(1.0), black_box(&va)).unwrap())
    });
    c.bench_function("torque_baseline_step", |b| {
        t.restore(&t0);
        b.iter(|| t.step(black_box(1.0), 1e-3, black_box(&ta)).unwrap())
    });
    c.bench_function("torque_baseline_output", |b| {
        b.iter(|| t.output(black_box(1.0), black_box(&ta)).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
