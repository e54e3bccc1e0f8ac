//! One update of each controller (issue 3): `step` (command + integrator
//! advance) and `output` (command only), on inputs recorded from a closed
//! tracking loop (`support/recorded_loops.rs`, shared with
//! examples/kernel_counts.rs).
//! The paper claims the voltage law is cheaper than torque-based control.
//!
//! `cargo bench --bench control`

#[path = "support/recorded_loops.rs"]
mod recorded_loops;

use afsmc::control::{
    Afsmc, AfsmcParams, ComputedTorque, ComputedTorqueParams, JointPid, JointPidParams,
    TorqueAfsmc, TorqueAfsmcParams,
};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use recorded_loops::{
    record_computed_torque_loop, record_joint_pid_loop, record_torque_loop, record_voltage_loop, H,
    N,
};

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
    let pa = record_joint_pid_loop();
    let mut pid = JointPid::new(JointPidParams::default()).unwrap();
    c.bench_function("joint_pid_step", |b| {
        let mut j = 0;
        b.iter(|| {
            if j == N {
                pid.set_integral(nalgebra::Vector3::zeros());
                j = 0;
            }
            let out = pid.step(j as f64 * H, H, black_box(&pa[j])).unwrap();
            j += 1;
            out
        })
    });
    let ca = record_computed_torque_loop();
    let mut ct = ComputedTorque::new(ComputedTorqueParams::default()).unwrap();
    c.bench_function("computed_torque_step", |b| {
        let mut j = 0;
        ct.reset();
        b.iter(|| {
            if j == N {
                ct.reset();
                j = 0;
            }
            let out = ct.step(j as f64 * H, H, black_box(&ca[j])).unwrap();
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
