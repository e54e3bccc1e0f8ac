//! The master's step loop allocates nothing (docs/cosim.md): the heap
//! allocations of a whole `master::simulate` run, the FMUs' libraries
//! included (tests/malloc_counter counts every malloc of the thread), are
//! the same for 100 and for 200 steps of the same loop, so that no step
//! allocates, neither in the master nor in the FMUs. Needs build/*.ssp.

mod malloc_counter;

use afsmc::master::{self, SimOptions};
use afsmc::ssp::{self, loops::LoopKind};
use malloc_counter::count;
use std::path::Path;

fn allocations(kind: LoopKind, steps: usize) -> usize {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("build")
        .join(kind.ssp_name());
    let loaded = ssp::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let opts = SimOptions {
        stop: steps as f64 * 1e-3,
        ..SimOptions::default()
    };
    let (n, r) = count(|| master::simulate(&loaded.system, &opts));
    let r = r.unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.time.len(), steps + 1);
    n
}

#[test]
fn the_step_loop_allocates_nothing_in_any_loop() {
    // The counter sees the run's own allocations (import, instances,
    // results), so an equal count is a measurement, not an empty one.
    // A first run pays the process's one-time set-up (the logger, the
    // FMUs' shared tables while a library stays loaded, lazy statics).
    allocations(LoopKind::Voltage, 10);
    for kind in LoopKind::ALL {
        allocations(kind, 10);
        let (short, long) = (allocations(kind, 100), allocations(kind, 200));
        assert!(
            short > 100,
            "{kind:?}: {short} allocations counted in a whole run"
        );
        assert_eq!(
            short,
            long,
            "{kind:?}: 100 more steps made {} more allocations",
            long as i64 - short as i64
        );
    }
}
