//! The calls a master makes per step allocate nothing on the heap, on
//! every (version, interface) host of `tests/conformance`: a
//! Co-Simulation step (set the inputs, doStep, get the outputs) and a
//! Model Exchange solver step (setTime, setContinuousStates,
//! getDerivatives, getEventIndicators, completedIntegratorStep, the
//! directional derivatives), after the first call.
//!
//! Method: this test executable defines `malloc`, `calloc`, `realloc`,
//! `posix_memalign`, `aligned_alloc` and `memalign` itself
//! (`tests/malloc_counter`). The dynamic linker resolves a symbol in the
//! global scope, executable first, so the FMU library loaded later with
//! `dlopen` (its Rust `System` allocator calls libc's `malloc` through the
//! PLT) binds to these definitions, as does everything else in the
//! process. Each wrapper counts the call when the calling thread has armed
//! the counter, then forwards to glibc's own implementation under its
//! exported internal name (`__libc_malloc`, ...), which needs no `dlsym`
//! (dlsym itself may allocate, a recursion the RTLD_NEXT route has to work
//! around). `free` is left alone: blocks come from the same glibc
//! allocator. The counter is armed only around the FMU's calls on this
//! thread, with every buffer allocated before, and the instance is created
//! with loggingOn = false, so the master's logger (which formats into a
//! heap buffer) is not what is measured.
//!
//! Each test proves its own sensitivity first: an allocation in this
//! executable and one inside the FMU library (the FMU state's get boxes
//! the state) are both counted.

mod conformance;
mod fmu3_common;
mod fmu_common;
mod malloc_counter;

use conformance::*;
use malloc_counter::count;

fn quiet<H: Host>(fmu: &Fmu) -> H {
    let mut o = Opts::new("alloc");
    o.logging_on = false;
    H::instantiate_with(fmu, &o).expect("instantiate")
}

/// The counter sees an allocation here and one inside the FMU library.
fn sensitivity<H: Host>(fmu: &Fmu, s: &mut H) {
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
        "{} ({}): the counting malloc does not see the FMU library's allocations",
        fmu.name,
        H::LABEL
    );
    s.free_fmu_state(&mut p);
}

/// 500 steps: the inputs set, the step, the outputs read, each counted.
fn step_allocates_nothing<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut s = quiet::<H>(fmu);
    sensitivity(fmu, &mut s);
    assert_eq!(s.enter_init(None, 0.0, None), St::Ok);
    sc.apply(&mut s, 0.0);
    assert_eq!(s.exit_init(), St::Ok);
    assert_eq!(s.begin_steps(), St::Ok);
    let (mut in_steps, mut in_io) = (0, 0);
    let mut out = vec![0.0; sc.n_outputs];
    for k in 0..500 {
        let t = k as f64 * H;
        let vals = sc.input_values(t);
        let (n, st) = count(|| s.set_f64(&sc.inputs, &vals));
        assert_eq!(st, St::Ok);
        in_io += n;
        let (n, st) = count(|| s.step(t, H));
        assert_eq!(st, St::Ok, "step at {t}");
        in_steps += n;
        let (n, st) = count(|| s.get_f64_into(&sc.outputs, &mut out));
        assert_eq!(st, St::Ok);
        in_io += n;
    }
    eprintln!(
        "{} ({}): heap allocations in 500 doSteps: {in_steps}; in 500 sets + gets: {in_io}",
        fmu.name,
        H::LABEL
    );
    assert_eq!(
        in_steps, 0,
        "{}: doStep allocated {in_steps} times in 500 steps",
        fmu.name
    );
    assert_eq!(in_io, 0, "{}: set/get allocated {in_io} times", fmu.name);
}

/// 500 classical Runge-Kutta steps made of the raw calls a solver makes,
/// every buffer allocated before; the first step is not counted (the
/// directional derivative's work vectors are allocated on first use, and
/// that is allowed), every call after it is.
fn solver_calls_allocate_nothing<H: MeHost>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut s = quiet::<H>(fmu);
    sensitivity(fmu, &mut s);
    s.init(0.0);
    let n = s.nx();
    let mut x = vec![0.0; n];
    let mut y = vec![0.0; n];
    let mut k = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let mut z = vec![0.0; s.nz()];
    let mut out = vec![0.0; sc.n_outputs];
    let mut col = vec![0.0; fmu.state_names.len()];
    let known = [fmu.state_vrs[0]];
    let seed = vec![1.0; fmu.float_of(known[0]).len];
    let mut counts = [0usize; 7];
    for step in 0..500 {
        let t = step as f64 * H;
        let vals = sc.input_values(t);
        let mut add = |i: usize, c: usize| {
            if step > 0 {
                counts[i] += c;
            }
        };
        let (c, st) = count(|| s.set_f64(&sc.inputs, &vals));
        assert_eq!(st, St::Ok);
        add(0, c);
        let (c, st) = count(|| s.get_continuous_states(&mut x));
        assert_eq!(st, St::Ok);
        add(1, c);
        for stage in 0..4 {
            let (ts, a) = match stage {
                0 => (t, 0.0),
                1 | 2 => (t + 0.5 * H, 0.5 * H),
                _ => (t + H, H),
            };
            for i in 0..n {
                y[i] = x[i] + if stage == 0 { 0.0 } else { a * k[stage - 1][i] };
            }
            let (c, st) = count(|| s.set_time(ts));
            assert_eq!(st, St::Ok);
            add(2, c);
            let (c, st) = count(|| s.set_continuous_states(&y));
            assert_eq!(st, St::Ok);
            add(3, c);
            let (c, st) = count(|| s.get_derivatives(&mut k[stage]));
            assert_eq!(st, St::Ok, "{}", s.log_text());
            add(4, c);
        }
        for i in 0..n {
            y[i] = x[i] + H / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        }
        let (c, st) = count(|| {
            let a = s.set_time(t + H);
            let b = s.set_continuous_states(&y);
            let d = s.get_event_indicators(&mut z);
            let (e, _) = s.completed_integrator_step();
            [a, b, d, e]
        });
        assert_eq!(st, [St::Ok; 4], "{}", s.log_text());
        add(5, c);
        let (c, st) = count(|| {
            let a = s.get_directional_derivative(&fmu.derivative_vrs, &known, &seed, &mut col);
            let b = s.get_f64_into(&sc.outputs, &mut out);
            [a, b]
        });
        assert_eq!(st, [St::Ok; 2], "{}", s.log_text());
        add(6, c);
    }
    let names = [
        "set inputs",
        "getContinuousStates",
        "setTime",
        "setContinuousStates",
        "getDerivatives",
        "end of step (setTime, setContinuousStates, getEventIndicators, completedIntegratorStep)",
        "getDirectionalDerivative + get outputs",
    ];
    eprintln!(
        "{} ({}): heap allocations in steps 2 to 500: {:?}",
        fmu.name,
        H::LABEL,
        names.iter().zip(counts).collect::<Vec<_>>()
    );
    for (name, c) in names.iter().zip(counts) {
        assert_eq!(
            c, 0,
            "{}: {name} allocated {c} times in 499 solver steps",
            fmu.name
        );
    }
}

macro_rules! suite {
    ($($fmu:ident),+) => {
        mod fmi2_cs {
            use super::*;
            host_suite!(Fmi2Cs, [$($fmu),+]; step_allocates_nothing);
        }
        mod fmi3_cs {
            use super::*;
            host_suite!(Fmi3Cs, [$($fmu),+]; step_allocates_nothing);
        }
        mod fmi2_me {
            use super::*;
            host_suite!(Fmi2Me, [ArmPlant]; solver_calls_allocate_nothing);
        }
        mod fmi3_me {
            use super::*;
            host_suite!(Fmi3Me, [ArmPlant]; solver_calls_allocate_nothing);
        }
    };
}
afsmc::fmus::for_each_fmu!(suite);
