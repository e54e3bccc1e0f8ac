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

/// One `step` per iteration over the recording `inputs`, from the initial
/// state (`reset`) at the start of every pass.
fn bench_steps<C, I, O>(
    c: &mut Criterion,
    name: &str,
    ctrl: &mut C,
    inputs: &[I],
    reset: impl Fn(&mut C),
    step: impl Fn(&mut C, f64, &I) -> O,
) {
    c.bench_function(name, |b| {
        let mut j = 0;
        reset(ctrl);
        b.iter(|| {
            if j == inputs.len() {
                reset(ctrl);
                j = 0;
            }
            let out = step(ctrl, j as f64 * H, black_box(&inputs[j]));
            j += 1;
            out
        })
    });
}

fn bench(c: &mut Criterion) {
    let va = record_voltage_loop();
    let ta = record_torque_loop();
    let mut v = Afsmc::new(AfsmcParams::default()).unwrap();
    let mut t = TorqueAfsmc::new(TorqueAfsmcParams::default()).unwrap();
    bench_steps(
        c,
        "afsmc_voltage_step",
        &mut v,
        &va,
        Afsmc::reset,
        |v, t, i| v.step(t, H, i).unwrap(),
    );
    bench_steps(
        c,
        "torque_baseline_step",
        &mut t,
        &ta,
        TorqueAfsmc::reset,
        |c, t, i| c.step(t, H, i).unwrap(),
    );
    bench_steps(
        c,
        "joint_pid_step",
        &mut JointPid::new(JointPidParams::default()).unwrap(),
        &record_joint_pid_loop(),
        |c| c.set_integral(nalgebra::Vector3::zeros()),
        |c, t, i| c.step(t, H, i).unwrap(),
    );
    bench_steps(
        c,
        "computed_torque_step",
        &mut ComputedTorque::new(ComputedTorqueParams::default()).unwrap(),
        &record_computed_torque_loop(),
        ComputedTorque::reset,
        |c, t, i| c.step(t, H, i).unwrap(),
    );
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
