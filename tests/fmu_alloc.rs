//! A doStep of each packaged FMU allocates nothing on the heap.
//!
//! Method: this test executable defines `malloc`, `calloc`, `realloc`,
//! `posix_memalign`, `aligned_alloc` and `memalign` itself. The dynamic
//! linker resolves a symbol in the global scope, executable first, so the
//! FMU library loaded later with `dlopen` (its Rust `System` allocator
//! calls libc's `malloc` through the PLT) binds to these definitions, as
//! does everything else in the process. Each wrapper counts the call when
//! the calling thread has armed the counter, then forwards to glibc's own
//! implementation under its exported internal name (`__libc_malloc`,
//! ...), which needs no `dlsym` (dlsym itself may allocate, a recursion
//! the RTLD_NEXT route has to work around). `free` is left alone: blocks
//! come from the same glibc allocator. The counter is armed only around
//! `fmi2DoStep` calls on this thread, and the instance is created with
//! loggingOn = false, so the master's logger (which formats into a heap
//! buffer) is not what is measured.
//!
//! The test proves its own sensitivity first: an allocation in this
//! executable and one inside the FMU library (`fmi2GetFMUstate` boxes the
//! state) are both counted.

mod fmu_common;
mod malloc_counter;

use fmu_common::*;
use malloc_counter::count;

fn quiet(fmu: &Fmu) -> Slave {
    let mut o = Options::new(fmu, "alloc");
    o.logging_on = false;
    fmu.instantiate_with(&o).expect("instantiate")
}

fn do_step_allocates_nothing(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut s = quiet(fmu);

    // Sensitivity: an allocation here, and one inside the FMU library.
    let (n, v) = count(|| std::hint::black_box(Vec::<u8>::with_capacity(64)));
    drop(v);
    assert!(
        n >= 1,
        "the counting malloc does not see this executable's allocations"
    );
    let (n, (st, mut p)) = count(|| s.get_fmu_state());
    assert_eq!(st, St::Ok);
    assert!(
        n >= 1,
        "{}: the counting malloc does not see the FMU library's allocations",
        fmu.name
    );
    s.free_fmu_state(&mut p);

    assert_eq!(s.setup_experiment(None, 0.0, None), St::Ok);
    assert_eq!(s.enter_init(), St::Ok);
    sc.apply(&mut s, 0.0);
    assert_eq!(s.exit_init(), St::Ok);
    let (mut in_steps, mut in_io) = (0, 0);
    for k in 0..500 {
        let t = k as f64 * 1e-3;
        let vals = sc.input_values(t);
        let (n, st) = count(|| s.set_real(&sc.inputs, &vals));
        assert_eq!(st, St::Ok);
        in_io += n;
        let (n, st) = count(|| s.do_step(t, 1e-3));
        assert_eq!(st, St::Ok, "doStep at {t}");
        in_steps += n;
        let mut out = vec![0.0; sc.outputs.len()];
        let (n, st) = count(|| {
            // SAFETY: `out` has one slot per value reference.
            St::from(unsafe {
                s.binding().fmi2GetReal(
                    s.component(),
                    sc.outputs.as_ptr(),
                    sc.outputs.len(),
                    out.as_mut_ptr(),
                )
            })
        });
        assert_eq!(st, St::Ok);
        in_io += n;
    }
    eprintln!("{}: heap allocations in 500 doSteps: {in_steps}; in 500 fmi2SetReal + fmi2GetReal: {in_io}", fmu.name);
    assert_eq!(
        in_steps, 0,
        "{}: fmi2DoStep allocated {in_steps} times in 500 steps",
        fmu.name
    );
    assert_eq!(
        in_io, 0,
        "{}: fmi2SetReal/fmi2GetReal allocated {in_io} times",
        fmu.name
    );
}

afsmc::fmus::for_each_fmu!(per_fmu, do_step_allocates_nothing);
