//! One update of each controller (issue 3): `step` (command + integrator
//! advance) and `output` (command only), on inputs recorded from a closed
//! tracking loop (see below).
//! The paper claims the voltage law is cheaper than torque-based control.
//!
//! `cargo bench --bench control`

use afsmc::control::{
    Afsmc, AfsmcInputs, AfsmcParams, TorqueAfsmc, TorqueAfsmcInputs, TorqueAfsmcParams,
};
use afsmc::physics::{Elbow, Geometry};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;

/// Length of the recorded loops (2 s at 1 ms) and their step.
const N: usize = 2000;
const H: f64 = 1e-3;

const GEOMETRY: Geometry = Geometry {
    d1: 0.5,
    a2: 0.5,
    a3: 0.5,
};

// Each step is benchmarked on inputs recorded from a closed loop and
// replayed from the controller's initial state (reset every N updates),
// the same loops as `examples/kernel_counts.rs`: unsaturated updates with
// the fuzzy inputs inside the grid and the adaptation running. (Held
// inputs 3 cm off the path, as this bench used before, saturated the
// command, and anti-windup then skipped the adaptation.)

/// The voltage law on its nominal task-space model `Xdot = G1 u - F1 + d`.
fn record_voltage_loop() -> Vec<AfsmcInputs> {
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

/// The torque baseline on decoupled unit inertias with a constant load.
fn record_torque_loop() -> Vec<TorqueAfsmcInputs> {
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

fn bench(c: &mut Criterion) {
    let va = record_voltage_loop();
    let ta = record_torque_loop();
    let mut v = Afsmc::new(AfsmcParams::default()).unwrap();
    let mut t = TorqueAfsmc::new(TorqueAfsmcParams::default()).unwrap();
    c.bench_function("afsmc_voltage_step", |b| {
        let mut j = 0;
        v.reset();
        b.iter(|| {
            if j == N {
                v.reset();
                j = 0;
            }
            let out = v.step(j as f64 * H, H, black_box(&va[j])).unwrap();
            j += 1;
            out
        })
    });
    c.bench_function("torque_baseline_step", |b| {
        let mut j = 0;
        t.reset();
        b.iter(|| {
            if j == N {
                t.reset();
                j = 0;
            }
            let out = t.step(j as f64 * H, H, black_box(&ta[j])).unwrap();
            j += 1;
            out
        })
    });
    // `output` at the state after N / 2 recorded updates.
    v.reset();
    t.reset();
    for j in 0..N / 2 {
        v.step(j as f64 * H, H, &va[j]).unwrap();
        t.step(j as f64 * H, H, &ta[j]).unwrap();
    }
    let tm = (N / 2) as f64 * H;
    c.bench_function("afsmc_voltage_output", |b| {
        b.iter(|| v.output(black_box(tm), black_box(&va[N / 2])).unwrap())
    });
    c.bench_function("torque_baseline_output", |b| {
        b.iter(|| t.output(black_box(tm), black_box(&ta[N / 2])).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
