//! Heap held by one FMU instance of each model (live bytes after
//! fmi2Instantiate + initialization, minus before, counted by a global
//! allocator), and the size of the physics/control state structs.
//! `cargo run --release --example instance_memory`; docs/performance.md.

#[path = "../tests/layer_host/mod.rs"]
mod layer_host;

use afsmc::fmi::{ffi, FmuModel};
use layer_host::{initialize, Host};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicIsize, Ordering};

struct Counting;
static LIVE: AtomicIsize = AtomicIsize::new(0);
// SAFETY: forwards to the system allocator; only counts live bytes.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        LIVE.fetch_add(l.size() as isize, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE.fetch_sub(l.size() as isize, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        LIVE.fetch_add(n as isize - l.size() as isize, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(p, l, n) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

fn measure<M: FmuModel>(name: &str) {
    let host = Host::new::<M>();
    // SAFETY: instances freed before return, before the host.
    unsafe {
        // A first instance fills the process-wide GUID cache; the second
        // is what each further instance costs.
        let mut held = Vec::new();
        for _ in 0..2 {
            let before = LIVE.load(Ordering::Relaxed);
            let comp = host.instantiate::<M>(c"m");
            initialize::<M>(comp);
            ffi::do_step::<M>(comp, 0.0, 1e-3, 1);
            held.push((comp, LIVE.load(Ordering::Relaxed) - before));
        }
        println!(
            "{name}: first instance {} B, each further instance {} B of heap",
            held[0].1, held[1].1
        );
        for (comp, _) in held {
            ffi::free_instance::<M>(comp);
        }
    }
}

fn main() {
    macro_rules! each {
        ($($fmu:ident),+) => { $(measure::<afsmc::fmus::$fmu>(stringify!($fmu));)+ };
    }
    afsmc::fmus::for_each_fmu!(each);
    println!(
        "size_of: Plant {} B, Afsmc {} B, TorqueAfsmc {} B",
        std::mem::size_of::<afsmc::physics::Plant>(),
        std::mem::size_of::<afsmc::control::Afsmc>(),
        std::mem::size_of::<afsmc::control::TorqueAfsmc>()
    );
}
