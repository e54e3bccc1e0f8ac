//! A set/doStep/get cycle through the layer's C entry points (inputs set,
//! every Real output read) allocates nothing on the heap, for each of the
//! three models (their step and the layer's checks). Counts allocations
//! made by the current thread only, so parallel tests do not disturb it;
//! the test first shows that the counter sees an allocation of its own and
//! one inside the layer (fmi2GetFMUstate).

mod layer_host;

use afsmc::fmi::ctypes as c;
use afsmc::fmi::{ffi, FmuModel};
use layer_host::{initialize, Host};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;
thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}
// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        let _ = ALLOCS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(p, l, n) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_in<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = ALLOCS.with(Cell::get);
    let r = f();
    (ALLOCS.with(Cell::get) - before, r)
}

fn steps_allocate_nothing<M: FmuModel>(inputs: &[(u32, f64)]) {
    let host = Host::new::<M>();
    // SAFETY: the instance is used by this thread only and freed at the
    // end, before the host.
    unsafe {
        let comp = host.instantiate::<M>(c"a");
        // Sensitivity first: an allocation here, and one inside the layer
        // (fmi2GetFMUstate boxes the state), are both counted.
        let (n, v) = allocations_in(|| std::hint::black_box(Vec::<u8>::with_capacity(64)));
        drop(v);
        assert!(n >= 1, "the counter does not see this thread's allocations");
        let mut state: c::fmi2FMUstate = std::ptr::null_mut();
        let (n, st) = allocations_in(|| ffi::get_fmu_state::<M>(comp, &mut state));
        assert_eq!(st, c::fmi2OK);
        assert!(n >= 1, "the counter does not see the layer's allocations");
        assert_eq!(ffi::free_fmu_state::<M>(comp, &mut state), c::fmi2OK);

        initialize::<M>(comp);
        let vr: Vec<u32> = inputs.iter().map(|p| p.0).collect();
        let val: Vec<f64> = inputs.iter().map(|p| p.1).collect();
        // Every Real output, as a master reads them after each step.
        let outs: Vec<u32> = M::table()
            .real_outputs()
            .into_iter()
            .map(|vr| vr as u32)
            .collect();
        assert!(
            vr.iter().all(|v| !outs.contains(v)),
            "inputs among the outputs"
        );
        let mut out = vec![0.0; outs.len()];
        // Warm up (lazy one-time initialisations of std, if any).
        assert_eq!(ffi::do_step::<M>(comp, 0.0, 1e-3, 0), c::fmi2OK);
        let (n, ()) = allocations_in(|| {
            for k in 1..200 {
                assert_eq!(
                    ffi::set_real::<M>(comp, vr.as_ptr(), vr.len(), val.as_ptr()),
                    c::fmi2OK
                );
                assert_eq!(ffi::do_step::<M>(comp, k as f64 * 1e-3, 1e-3, 0), c::fmi2OK);
                assert_eq!(
                    ffi::get_real::<M>(comp, outs.as_ptr(), outs.len(), out.as_mut_ptr()),
                    c::fmi2OK
                );
            }
        });
        assert!(out.iter().all(|x| x.is_finite()), "outputs {out:?}");
        ffi::free_instance::<M>(comp);
        assert_eq!(n, 0, "heap allocations in 199 set/doStep/get cycles");
    }
}

#[test]
fn plant_step_allocates_nothing() {
    steps_allocate_nothing::<afsmc::fmus::ArmPlant>(&[(0, 5.0), (1, 12.0), (2, -3.0)]);
}

#[test]
fn afsmc_controller_step_allocates_nothing() {
    steps_allocate_nothing::<afsmc::fmus::AfsmcController>(&[(0, 0.7), (1, 0.03), (2, 0.28)]);
}

#[test]
fn torque_controller_step_allocates_nothing() {
    steps_allocate_nothing::<afsmc::fmus::TorqueAfsmcController>(&[(3, 0.01), (4, 0.0), (5, 0.0)]);
}
