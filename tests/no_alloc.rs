//! A plant step must not touch the heap (real-time use inside an FMU): a
//! counting global allocator watches steps in every actuation mode and with
//! every integrator. Allocations are counted per thread: the test harness'
//! main thread may allocate while the test runs (seen once under heavy
//! load: 4 allocations during a 0.4 s run that normally takes 7 ms), and
//! only the stepping thread's count matters.

use afsmc::physics::{
    Actuation, DisturbanceProfile, IntegratorSettings, Method, Plant, PlantConfig, PlantInputs,
};
use nalgebra::Vector3;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;
thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator unchanged; only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // try_with: the thread-local may already be gone at thread exit.
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` above with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steps_do_not_allocate() {
    let methods = [
        PlantConfig::default().integrator.method,
        Method::Rk4 { substeps: 4 },
        Method::Bs23 {
            rtol: 1e-7,
            atol: 1e-7,
        },
        Method::Dopri45 {
            rtol: 1e-10,
            atol: 1e-10,
        },
        Method::RosenbrockW {
            rtol: 1e-7,
            atol: 1e-7,
        },
        Method::Tsit5 {
            rtol: 1e-10,
            atol: 1e-10,
        },
    ];
    for actuation in [
        Actuation::Voltage,
        Actuation::Torque,
        Actuation::CurrentDrive,
        Actuation::VoltageDrive,
    ] {
        for method in methods {
            let mut plant = Plant::new(PlantConfig {
                actuation,
                disturbance: DisturbanceProfile::Sinusoid,
                integrator: IntegratorSettings {
                    method,
                    ..PlantConfig::default().integrator
                },
                ..Default::default()
            })
            .unwrap();
            let inputs = PlantInputs {
                u: Vector3::new(5.0, 20.0, -3.0),
                tau: Vector3::new(5.0, 30.0, -3.0),
                ..Default::default()
            };
            let before = ALLOCATIONS.with(Cell::get);
            for _ in 0..200 {
                plant.step(&inputs, 1e-3).unwrap();
            }
            let _ = plant.stored_energy() + plant.power_flows(&inputs).friction;
            let after = ALLOCATIONS.with(Cell::get);
            assert_eq!(
                after,
                before,
                "{actuation:?} {method:?}: {} allocations",
                after - before
            );
        }
    }
}
