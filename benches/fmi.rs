//! The FMI layer's C entry points in process (the same `ffi` functions the
//! FMU libraries export as fmi2DoStep etc.): one set + doStep + get cycle
//! of each model at a 1 ms step, and instantiate + free (GUID check
//! included). `cargo bench --bench fmi`; docs/performance.md.

use afsmc::fmi::ctypes as c;
use afsmc::fmi::state::Func;
use afsmc::fmi::{ffi, xml, FmuModel};
use afsmc::fmus::{AfsmcController, ArmPlant, TorqueAfsmcController};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use std::ffi::CString;

#[link(name = "afsmc_capture_logger", kind = "static")]
extern "C" {
    fn afsmc_capture_logger(
        env: c::fmi2ComponentEnvironment,
        instance: c::fmi2String,
        status: c::fmi2Status,
        category: c::fmi2String,
        message: c::fmi2String,
        ...
    );
}

fn callbacks(record: &mut [u8]) -> c::fmi2CallbackFunctions {
    c::fmi2CallbackFunctions {
        logger: Some(afsmc_capture_logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: record.as_mut_ptr().cast(),
    }
}

/// A set + doStep + get cycle of model M, with `inputs` set before every
/// step (as a master does) and three outputs read after it.
fn cycle<M: FmuModel>(c_: &mut Criterion, name: &str, inputs: &[(u32, f64)], outs: [u32; 3]) {
    let mut record = vec![0u8; 8192];
    let cb = callbacks(&mut record);
    let guid = CString::new(xml::guid(&M::info(), &M::table())).unwrap();
    let vr: Vec<u32> = inputs.iter().map(|p| p.0).collect();
    let val: Vec<f64> = inputs.iter().map(|p| p.1).collect();
    let mut out = [0.0; 3];
    // SAFETY: valid strings and callbacks; the instance is used by this
    // thread only and freed at the end; arrays have the lengths passed.
    unsafe {
        let comp = ffi::instantiate::<M>(
            c"bench".as_ptr(),
            c::fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!comp.is_null());
        assert_eq!(
            ffi::setup_experiment::<M>(comp, 0, 0.0, 0.0, 0, 0.0),
            c::fmi2OK
        );
        assert_eq!(
            ffi::simple::<M>(comp, Func::EnterInitializationMode),
            c::fmi2OK
        );
        assert_eq!(
            ffi::simple::<M>(comp, Func::ExitInitializationMode),
            c::fmi2OK
        );
        let mut t = 0.0;
        c_.bench_function(name, |b| {
            b.iter(|| {
                ffi::set_real::<M>(comp, vr.as_ptr(), vr.len(), val.as_ptr());
                let s = ffi::do_step::<M>(comp, t, 1e-3, 1);
                t += 1e-3;
                ffi::get_real::<M>(comp, outs.as_ptr(), 3, out.as_mut_ptr());
                black_box((s, out))
            })
        });
        ffi::free_instance::<M>(comp);
    }
}

fn instantiate_free<M: FmuModel>(c_: &mut Criterion, name: &str) {
    let mut record = vec![0u8; 8192];
    let cb = callbacks(&mut record);
    let guid = CString::new(xml::guid(&M::info(), &M::table())).unwrap();
    c_.bench_function(name, |b| {
        b.iter(|| {
            // SAFETY: as in `cycle`.
            unsafe {
                let comp = ffi::instantiate::<M>(
                    c"bench".as_ptr(),
                    c::fmi2CoSimulation,
                    guid.as_ptr(),
                    std::ptr::null(),
                    &cb,
                    0,
                    0,
                );
                assert!(!comp.is_null());
                ffi::free_instance::<M>(comp);
            }
        })
    });
}

fn bench(c_: &mut Criterion) {
    // The plant driven with constant voltages from the brief's initial
    // state (the arm moves and the disturbance pulses come and go as t
    // advances over the samples); the controllers at a state near the path.
    cycle::<ArmPlant>(
        c_,
        "ArmPlant set u + doStep 1 ms + get X (default integrator)",
        &[(0, 5.0), (1, 12.0), (2, -3.0)],
        [12, 13, 14],
    );
    cycle::<AfsmcController>(
        c_,
        "AfsmcController set X + doStep + get u",
        &[(0, 0.7), (1, 0.03), (2, 0.28)],
        [15, 16, 17],
    );
    cycle::<TorqueAfsmcController>(
        c_,
        "TorqueAfsmcController set q + doStep + get tau",
        &[(3, 0.01), (4, 0.0), (5, 0.0)],
        [15, 16, 17],
    );
    instantiate_free::<ArmPlant>(c_, "ArmPlant instantiate + free");
    instantiate_free::<AfsmcController>(c_, "AfsmcController instantiate + free");
}

criterion_group!(benches, bench);
criterion_main!(benches);
