//! A plant step must not touch the heap (real-time use inside an FMU): a
//! counting global allocator watches steps in both actuation modes and with
//! both integrators. Its own test binary, one test, so no other thread
//! allocates meanwhile.

use afsmc::physics::{
    Actuation, DisturbanceProfile, IntegratorSettings, Method, Plant, PlantConfig, PlantInputs,
};
use nalgebra::Vector3;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator unchanged; only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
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
        Method::Dopri45 {
            rtol: 1e-10,
            atol: 1e-10,
        },
    ];
    for actuation in [Actuation::Voltage, Actuation::Torque] {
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
            let before = ALLOCATIONS.load(Ordering::Relaxed);
            for _ in 0..200 {
                plant.step(&inputs, 1e-3).unwrap();
            }
            let _ = plant.stored_energy() + plant.power_flows(&inputs).friction;
            let after = ALLOCATIONS.load(Ordering::Relaxed);
            assert_eq!(
                after,
                before,
                "{actuation:?} {method:?}: {} allocations",
                after - before
            );
        }
    }
}
