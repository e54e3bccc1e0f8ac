//! A doStep of each packaged FMI 3.0 FMU (`build/fmi3/<Id>.fmu`) allocates
//! nothing on the heap: the port of tests/fmu_alloc.rs, same method.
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
//! `fmi3DoStep` calls on this thread, and the instance is created with
//! loggingOn = false, so the master's logger (which formats into a heap
//! buffer) is not what is measured.
//!
//! The test proves its own sensitivity first: an allocation in this
//! executable and one inside the FMU library (`fmi3GetFMUState` boxes the
//! state) are both counted.

mod fmu3_common;
mod malloc_counter;

use fmu3_common::*;
use malloc_counter::count;

fn quiet(fmu: &Fmu3) -> Slave3 {
    let mut o = Options::new(fmu, "alloc");
    o.logging_on = false;
    fmu.instantiate_with(&o).expect("instantiate")
}

fn do_step_allocates_nothing(fmu: &Fmu3) {
    let sc = Scenario3::new(fmu);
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

    assert_eq!(s.enter_init(None, 0.0, None), St::Ok);
    sc.apply(&mut s, 0.0);
    assert_eq!(s.exit_init(), St::Ok);
    let (mut in_steps, mut in_io) = (0, 0);
    let mut out = vec![0.0; sc.n_outputs];
    let (mut event, mut term, mut early, mut last) = (false, false, false, 0.0);
    for k in 0..500 {
        let t = k as f64 * 1e-3;
        let vals = sc.input_values(t);
        let (n, st) = count(|| s.set_f64(&sc.inputs, &vals));
        assert_eq!(st, St::Ok);
        in_io += n;
        let (n, st) = count(|| {
            // SAFETY: a live instance in Step Mode; the out-pointers are
            // live locals.
            St::from(unsafe {
                s.binding().fmi3DoStep(
                    s.instance(),
                    t,
                    1e-3,
                    true,
                    &mut event,
                    &mut term,
                    &mut early,
                    &mut last,
                )
            })
        });
        assert_eq!(st, St::Ok, "doStep at {t}");
        in_steps += n;
        let (n, st) = count(|| {
            // SAFETY: `out` has one slot per value of the output arrays.
            St::from(unsafe {
                s.binding().fmi3GetFloat64(
                    s.instance(),
                    sc.outputs.as_ptr(),
                    sc.outputs.len(),
                    out.as_mut_ptr(),
                    out.len(),
                )
            })
        });
        assert_eq!(st, St::Ok);
        in_io += n;
    }
    eprintln!(
        "{}: heap allocations in 500 fmi3DoSteps: {in_steps}; in 500 fmi3SetFloat64 + fmi3GetFloat64: {in_io}",
        fmu.name
    );
    assert_eq!(
        in_steps, 0,
        "{}: fmi3DoStep allocated {in_steps} times in 500 steps",
        fmu.name
    );
    assert_eq!(
        in_io, 0,
        "{}: fmi3SetFloat64/fmi3GetFloat64 allocated {in_io} times",
        fmu.name
    );
}

afsmc::fmus::for_each_fmu!(per_fmu3, do_step_allocates_nothing);
