//! The FMI 3.0 layer against the FMI 2.0 layer on the same model, in
//! process (the `ffi` functions both libraries export): one set + doStep +
//! get cycle of ArmPlant at a 1 ms step, the voltages set and the
//! position read, as a master's loop does: three value references each in
//! FMI 2.0 (`u[1..3]`, `X[1..3]`), one array each in FMI 3.0 (`u`, `X`).
//! The instance restarts from t = 0 every 2000 cycles (counted in the
//! figure). `cargo bench --bench fmi3`; docs/fmi3.md, "Cost".

use afsmc::fmi::ctypes as c2;
use afsmc::fmi::state::Func as Func2;
use afsmc::fmi::{ffi as ffi2, FmuModel};
use afsmc::fmi3::ctypes as c3;
use afsmc::fmi3::state::{Func as Func3, Ty};
use afsmc::fmi3::{ffi as ffi3, instance::Instance as Instance3, Layout};
use afsmc::fmus::ArmPlant;
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use layer_host::{initialize, Host};
use std::ffi::CString;

#[path = "../tests/layer_host/mod.rs"]
mod layer_host;

const H: f64 = 1e-3;
const RUN: usize = 2000;
const U: [f64; 3] = [2.0, -1.0, 0.5];

fn fmi2_cycle(c: &mut Criterion) {
    let table = ArmPlant::table();
    let vr = |n: &str| {
        let (row, _) = table.by_name(n).unwrap();
        table.reals.iter().position(|&r| r == row).unwrap() as u32
    };
    let u = [vr("u[1]"), vr("u[2]"), vr("u[3]")];
    let x = [vr("X[1]"), vr("X[2]"), vr("X[3]")];
    let host = Host::new::<ArmPlant>();
    let mut out = [0.0; 3];
    // SAFETY: one instance, used by this thread only and freed before the
    // host; arrays have the lengths passed.
    unsafe {
        let comp = host.instantiate::<ArmPlant>(c"bench");
        initialize::<ArmPlant>(comp);
        let mut k = 0;
        c.bench_function("fmi2 ArmPlant set u[1..3] + doStep + get X[1..3]", |b| {
            b.iter(|| {
                if k == RUN {
                    assert_eq!(ffi2::simple::<ArmPlant>(comp, Func2::Reset), c2::fmi2OK);
                    initialize::<ArmPlant>(comp);
                    k = 0;
                }
                ffi2::set_real::<ArmPlant>(comp, u.as_ptr(), 3, U.as_ptr());
                assert_eq!(
                    ffi2::do_step::<ArmPlant>(comp, k as f64 * H, H, 1),
                    c2::fmi2OK
                );
                ffi2::get_real::<ArmPlant>(comp, x.as_ptr(), 3, out.as_mut_ptr());
                k += 1;
                black_box(out)
            })
        });
        ffi2::free_instance::<ArmPlant>(comp);
    }
}

fn fmi3_cycle(c: &mut Criterion) {
    let table = ArmPlant::table();
    let layout = Layout::of(&table).unwrap();
    let u = [layout.holding(&table, "u[1]").unwrap().vr];
    let x = [layout.holding(&table, "X[1]").unwrap().vr];
    let token = CString::new(afsmc::fmi3::xml::instantiation_token(
        &ArmPlant::info(),
        &table,
    ))
    .unwrap();
    let mut out = [0.0; 3];
    // SAFETY: as in fmi2_cycle; a NULL logMessage is allowed (no messages).
    unsafe {
        let inst = ffi3::instantiate_cs::<ArmPlant>(
            c"bench".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            0,
            std::ptr::null_mut(),
            None,
        );
        assert!(!inst.is_null());
        let start = |inst| {
            assert_eq!(
                ffi3::enter_initialization_mode::<ArmPlant>(inst, false, 0.0, 0.0, false, 0.0),
                c3::fmi3OK
            );
            assert_eq!(
                ffi3::simple::<ArmPlant>(inst, Func3::ExitInitializationMode),
                c3::fmi3OK
            );
        };
        start(inst);
        let (mut ev, mut term, mut early, mut last) = (false, false, false, 0.0);
        let mut k = 0;
        c.bench_function("fmi3 ArmPlant set u + doStep + get X", |b| {
            b.iter(|| {
                if k == RUN {
                    assert_eq!(ffi3::simple::<ArmPlant>(inst, Func3::Reset), c3::fmi3OK);
                    start(inst);
                    k = 0;
                }
                ffi3::set::<ArmPlant, f64>(
                    inst,
                    Ty::Float64,
                    u.as_ptr(),
                    1,
                    U.as_ptr(),
                    3,
                    Instance3::set_float64,
                );
                assert_eq!(
                    ffi3::do_step::<ArmPlant>(
                        inst,
                        k as f64 * H,
                        H,
                        true,
                        &mut ev,
                        &mut term,
                        &mut early,
                        &mut last
                    ),
                    c3::fmi3OK
                );
                ffi3::get::<ArmPlant, f64>(
                    inst,
                    Ty::Float64,
                    x.as_ptr(),
                    1,
                    out.as_mut_ptr(),
                    3,
                    Instance3::get_float64,
                );
                k += 1;
                black_box(out)
            })
        });
        ffi3::free_instance::<ArmPlant>(inst);
    }
}

criterion_group!(benches, fmi2_cycle, fmi3_cycle);
criterion_main!(benches);
