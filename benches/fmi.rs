//! The FMI layer's C entry points in process (the same `ffi` functions the
//! FMU libraries export as fmi2DoStep etc.): one set + doStep + get cycle
//! of each model at a 1 ms step, and instantiate + free (GUID check
//! included). `cargo bench --bench fmi`; docs/performance.md.
//!
//! The controllers are fed inputs recorded from closed tracking loops
//! (`support/recorded_loops.rs`, as `benches/control.rs`), replayed from
//! the initial state with an fmi2Reset every 2000 cycles: held inputs off
//! the path would saturate the command, and anti-windup would then skip
//! the adaptation law (docs/performance.md 3.2).

#[path = "../tests/layer_host/mod.rs"]
mod layer_host;
// The joint PID's recorded loop is benched in benches/control.rs only.
#[allow(dead_code)]
#[path = "support/recorded_loops.rs"]
mod recorded_loops;

use afsmc::control::{Afsmc, AfsmcParams, TorqueAfsmc, TorqueAfsmcParams};
use afsmc::fmi::ctypes as c;
use afsmc::fmi::declare::{Handle, Real3};
use afsmc::fmi::state::Func;
use afsmc::fmi::{ffi, FmuModel};
use afsmc::fmus::{afsmc_controller, torque_afsmc_controller};
use afsmc::fmus::{AfsmcController, ArmPlant, TorqueAfsmcController};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use layer_host::{initialize, Host};
use recorded_loops::H;

/// A set + doStep + get cycle of model M: the values of `rows` (one row a
/// cycle, in turn) set to `vrs` before every step, as a master does, and
/// three outputs read after it. With `reset`, the instance restarts from
/// t = 0 (fmi2Reset and initialization, counted in the figure: once per
/// `rows.len()` cycles) when the rows are used up. With `expected`, one
/// pass over the rows first checks that the outputs are those (the native
/// controller's commands on the same inputs: the FMU runs the same,
/// unsaturated updates), then the instance restarts.
fn cycle<M: FmuModel>(
    c_: &mut Criterion,
    name: &str,
    vrs: &[u32],
    rows: &[Vec<f64>],
    expected: Option<&[[f64; 3]]>,
    outs: [u32; 3],
) {
    let reset = expected.is_some();
    let host = Host::new::<M>();
    assert!(rows.iter().all(|r| r.len() == vrs.len()));
    let mut out = [0.0; 3];
    // SAFETY: the instance is used by this thread only and freed at the
    // end, before the host; arrays have the lengths passed.
    unsafe {
        let comp = host.instantiate::<M>(c"bench");
        initialize::<M>(comp);
        if let Some(want) = expected {
            for (k, (row, w)) in rows.iter().zip(want).enumerate() {
                ffi::set_real::<M>(comp, vrs.as_ptr(), vrs.len(), row.as_ptr());
                assert_eq!(ffi::do_step::<M>(comp, k as f64 * 1e-3, 1e-3, 1), c::fmi2OK);
                ffi::get_real::<M>(comp, outs.as_ptr(), 3, out.as_mut_ptr());
                let scale = w.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                let diff = out
                    .iter()
                    .zip(w)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                assert!(diff <= 1e-12 * scale, "{name}: cycle {k}: {out:?} vs {w:?}");
            }
            assert_eq!(ffi::simple::<M>(comp, Func::Reset), c::fmi2OK);
            initialize::<M>(comp);
        }
        let (mut t, mut k) = (0.0, 0);
        c_.bench_function(name, |b| {
            b.iter(|| {
                if k == rows.len() {
                    k = 0;
                    if reset {
                        assert_eq!(ffi::simple::<M>(comp, Func::Reset), c::fmi2OK);
                        initialize::<M>(comp);
                        t = 0.0;
                    }
                }
                let row = &rows[k];
                ffi::set_real::<M>(comp, vrs.as_ptr(), vrs.len(), row.as_ptr());
                let s = ffi::do_step::<M>(comp, t, 1e-3, 1);
                t += 1e-3;
                k += 1;
                ffi::get_real::<M>(comp, outs.as_ptr(), 3, out.as_mut_ptr());
                black_box((s, out))
            })
        });
        ffi::free_instance::<M>(comp);
    }
}

fn instantiate_free<M: FmuModel>(c_: &mut Criterion, name: &str) {
    let host = Host::new::<M>();
    c_.bench_function(name, |b| {
        b.iter(|| {
            // SAFETY: freed at once, before the host.
            unsafe {
                let comp = host.instantiate::<M>(c"bench");
                ffi::free_instance::<M>(comp);
            }
        })
    });
}

/// The three value references of a vector output.
fn outputs(at: Handle<Real3>) -> [u32; 3] {
    let first = at.vr() as u32;
    [first, first + 1, first + 2]
}

/// Value references `base..base + 3` for each base, in order.
fn vrs(bases: &[usize]) -> Vec<u32> {
    bases
        .iter()
        .flat_map(|&b| (b..b + 3).map(|v| v as u32))
        .collect()
}

fn bench(c_: &mut Criterion) {
    // The plant driven with constant voltages from the experiment's initial
    // state (the arm moves and the disturbance pulses come and go as t
    // advances over the samples).
    cycle::<ArmPlant>(
        c_,
        "ArmPlant set u + doStep 1 ms + get X (default integrator)",
        &[0, 1, 2],
        &[vec![5.0, 12.0, -3.0]],
        None,
        [12, 13, 14],
    );
    use afsmc_controller as ac;
    let inputs = recorded_loops::record_voltage_loop();
    let voltage: Vec<Vec<f64>> = inputs
        .iter()
        .map(|r| r.x.iter().chain(&r.q).chain(&r.i).copied().collect())
        .collect();
    let mut native = Afsmc::new(AfsmcParams::default()).unwrap();
    let commands: Vec<[f64; 3]> = (inputs.iter().enumerate())
        .map(|(j, r)| native.step(j as f64 * H, H, r).unwrap().u.into())
        .collect();
    cycle::<AfsmcController>(
        c_,
        "AfsmcController set X, q, I + doStep + get u",
        &vrs(&[ac::POSITION.vr(), ac::JOINT_POSITION.vr(), ac::CURRENT.vr()]),
        &voltage,
        Some(&commands),
        outputs(ac::VOLTAGE),
    );
    use torque_afsmc_controller as tc;
    let inputs = recorded_loops::record_torque_loop();
    let torque: Vec<Vec<f64>> = inputs
        .iter()
        .map(|r| r.q.iter().chain(&r.qd).copied().collect())
        .collect();
    let mut native = TorqueAfsmc::new(TorqueAfsmcParams::default()).unwrap();
    let commands: Vec<[f64; 3]> = (inputs.iter().enumerate())
        .map(|(j, r)| native.step(j as f64 * H, H, r).unwrap().tau.into())
        .collect();
    cycle::<TorqueAfsmcController>(
        c_,
        "TorqueAfsmcController set q, qd + doStep + get tau",
        &vrs(&[tc::JOINT_POSITION.vr(), tc::JOINT_VELOCITY.vr()]),
        &torque,
        Some(&commands),
        outputs(tc::TORQUE),
    );
    instantiate_free::<ArmPlant>(c_, "ArmPlant instantiate + free");
    instantiate_free::<AfsmcController>(c_, "AfsmcController instantiate + free");
}

criterion_group!(benches, bench);
criterion_main!(benches);
