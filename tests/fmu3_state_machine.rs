//! The Co-Simulation state machine of FMI 3.0.2 (2_3 "State Machine and
//! Semantics", 4_2 "Step Mode") through the packaged FMI 3.0 FMUs' C ABI
//! (`build/fmi3/<Id>.fmu`), the port of tests/fmu_state_machine.rs.
//!
//! For every state a master can reach with these FMUs (Instantiated,
//! Initialization Mode, Step Mode, Terminated) each call the standard does
//! not allow there is made with otherwise valid arguments: it must answer
//! fmi3Error, log an fmi3Error message naming the function, and put the
//! instance into Terminated (FMI 3.0 has no error state, 2_3: "if any
//! function called in super state FMU State Settable returns fmi3Error,
//! the FMU enters state Terminated"), from where `fmi3Reset` and a rerun
//! must give the very same results as a fresh instance, bit for bit.
//!
//! The forbidden calls are written here from the standard's text, not
//! taken from crates/fmi3/src/state.rs, so that a slip in the FMUs' table
//! shows. Besides the state table, the per-variable conditions of the
//! allowed-call lists: outputs (`initial="calculated"`) cannot be set in
//! any state, fixed parameters not in Step Mode (only inputs and tunable
//! parameters, 4_2), the independent variable `time` never. Functions of
//! capabilities the FMUs declare absent (Model Exchange, Scheduled
//! Execution, clocks, event mode, directional/adjoint derivatives, output
//! derivatives, per-element dependencies, configuration mode without a
//! structural parameter) are refused in every state.
//! Configuration, Reconfiguration, Event and Intermediate Update Mode are
//! unreachable: `hasEventMode="false"`, no structural parameter, no
//! intermediate update.

mod fmu3_common;

use fmu3_common::*;

const H: f64 = 1e-3;

#[derive(Clone, Copy, Debug, PartialEq)]
enum State {
    Instantiated,
    InitMode,
    StepMode,
    Terminated,
}

const STATES: [State; 4] = [
    State::Instantiated,
    State::InitMode,
    State::StepMode,
    State::Terminated,
];

/// An instance brought into `state`, and its current communication point.
struct Reached {
    s: Slave3,
    t: f64,
}

fn reach(fmu: &Fmu3, state: State) -> Reached {
    let sc = Scenario3::new(fmu);
    let mut s = fmu.instantiate(&format!("{state:?}"));
    let mut t = 0.0;
    match state {
        State::Instantiated => {}
        State::InitMode => {
            assert_eq!(s.enter_init(None, 0.0, None), St::Ok, "{}", s.log_text());
        }
        State::StepMode | State::Terminated => {
            sc.run(&mut s, H, 1);
            t = H;
            if state == State::Terminated {
                assert_eq!(s.terminate(), St::Ok, "{}", s.log_text());
            }
        }
    }
    Reached { s, t }
}

/// One FMI call made on a reached instance.
type Call = Box<dyn Fn(&Fmu3, &mut Reached) -> St>;
/// A call that tells whether an instance is in Terminated.
type Probe = fn(&mut Reached) -> St;

fn first(fmu: &Fmu3, pred: impl Fn(&Var) -> bool) -> Option<&Var> {
    fmu.vars.iter().find(|v| pred(v))
}
fn output_f64(fmu: &Fmu3) -> &Var {
    first(fmu, |v| v.causality == "output" && v.is_f64()).expect("a Float64 output")
}
fn input_f64(fmu: &Fmu3) -> &Var {
    first(fmu, |v| v.causality == "input" && v.is_f64()).expect("a Float64 input")
}
fn param_i32(fmu: &Fmu3) -> &Var {
    first(fmu, |v| v.causality == "parameter" && v.is_i32()).expect("an Int32 parameter")
}
fn fixed_param(fmu: &Fmu3, i32_: bool) -> &Var {
    first(fmu, |v| {
        v.causality == "parameter"
            && v.variability == "fixed"
            && v.is_i32() == i32_
            && (v.is_f64() || v.is_i32())
    })
    .expect("a fixed parameter")
}
/// The variable's start values (zeros where none is declared).
fn starts(v: &Var) -> Vec<f64> {
    (0..v.len)
        .map(|k| v.start.get(k).copied().unwrap_or(0.0))
        .collect()
}

/// Functions refused in every state: interfaces and capabilities the FMUs
/// declare absent. Each answers fmi3Error with a message naming it.
fn absent_functions() -> Vec<(&'static str, Call)> {
    fn c(
        name: &'static str,
        f: impl Fn(&Fmu3, &mut Reached) -> St + 'static,
    ) -> (&'static str, Call) {
        (name, Box::new(f))
    }
    macro_rules! raw {
        ($r:ident . $f:ident ( $($arg:expr),* )) => {{
            let (bd, inst) = ($r.s.binding(), $r.s.instance());
            // SAFETY: a live instance; every pointer points to a live
            // buffer of the length passed beside it.
            St::from(unsafe { bd.$f(inst $(, $arg)*) })
        }};
    }
    vec![
        // Model Exchange (no <ModelExchange>).
        c("fmi3EnterContinuousTimeMode", |_, r| {
            raw!(r.fmi3EnterContinuousTimeMode())
        }),
        c("fmi3CompletedIntegratorStep", |_, r| {
            let (mut a, mut b) = (false, false);
            raw!(r.fmi3CompletedIntegratorStep(true, &mut a, &mut b))
        }),
        c("fmi3SetTime", |_, r| raw!(r.fmi3SetTime(0.5))),
        c("fmi3SetContinuousStates", |_, r| {
            let x = [0.0; 3];
            raw!(r.fmi3SetContinuousStates(x.as_ptr(), 3))
        }),
        c("fmi3GetContinuousStateDerivatives", |_, r| {
            let mut x = [0.0; 3];
            raw!(r.fmi3GetContinuousStateDerivatives(x.as_mut_ptr(), 3))
        }),
        c("fmi3GetEventIndicators", |_, r| {
            let mut x = [0.0; 3];
            raw!(r.fmi3GetEventIndicators(x.as_mut_ptr(), 3))
        }),
        c("fmi3GetContinuousStates", |_, r| {
            let mut x = [0.0; 3];
            raw!(r.fmi3GetContinuousStates(x.as_mut_ptr(), 3))
        }),
        c("fmi3GetNominalsOfContinuousStates", |_, r| {
            let mut x = [0.0; 3];
            raw!(r.fmi3GetNominalsOfContinuousStates(x.as_mut_ptr(), 3))
        }),
        c("fmi3GetNumberOfEventIndicators", |_, r| {
            let mut n = 0usize;
            raw!(r.fmi3GetNumberOfEventIndicators(&mut n))
        }),
        c("fmi3GetNumberOfContinuousStates", |_, r| {
            let mut n = 0usize;
            raw!(r.fmi3GetNumberOfContinuousStates(&mut n))
        }),
        // Scheduled Execution (no <ScheduledExecution>).
        c("fmi3ActivateModelPartition", |_, r| {
            raw!(r.fmi3ActivateModelPartition(1, 0.0))
        }),
        // Clocks (none declared): asked about the vr of a real variable.
        c("fmi3GetClock", |_, r| {
            let mut v = [false];
            raw!(r.fmi3GetClock([1u32].as_ptr(), 1, v.as_mut_ptr()))
        }),
        c("fmi3SetClock", |_, r| {
            raw!(r.fmi3SetClock([1u32].as_ptr(), 1, [true].as_ptr()))
        }),
        c("fmi3GetIntervalDecimal", |_, r| {
            let (mut v, mut q) = ([0.0], [0u32]);
            raw!(r.fmi3GetIntervalDecimal([1u32].as_ptr(), 1, v.as_mut_ptr(), q.as_mut_ptr()))
        }),
        c("fmi3GetIntervalFraction", |_, r| {
            let (mut a, mut b, mut q) = ([0u64], [0u64], [0u32]);
            raw!(r.fmi3GetIntervalFraction(
                [1u32].as_ptr(),
                1,
                a.as_mut_ptr(),
                b.as_mut_ptr(),
                q.as_mut_ptr()
            ))
        }),
        c("fmi3GetShiftDecimal", |_, r| {
            let mut v = [0.0];
            raw!(r.fmi3GetShiftDecimal([1u32].as_ptr(), 1, v.as_mut_ptr()))
        }),
        c("fmi3GetShiftFraction", |_, r| {
            let (mut a, mut b) = ([0u64], [0u64]);
            raw!(r.fmi3GetShiftFraction([1u32].as_ptr(), 1, a.as_mut_ptr(), b.as_mut_ptr()))
        }),
        c("fmi3SetIntervalDecimal", |_, r| {
            raw!(r.fmi3SetIntervalDecimal([1u32].as_ptr(), 1, [0.1].as_ptr()))
        }),
        c("fmi3SetIntervalFraction", |_, r| {
            raw!(r.fmi3SetIntervalFraction([1u32].as_ptr(), 1, [1u64].as_ptr(), [10u64].as_ptr()))
        }),
        c("fmi3SetShiftDecimal", |_, r| {
            raw!(r.fmi3SetShiftDecimal([1u32].as_ptr(), 1, [0.1].as_ptr()))
        }),
        c("fmi3SetShiftFraction", |_, r| {
            raw!(r.fmi3SetShiftFraction([1u32].as_ptr(), 1, [1u64].as_ptr(), [10u64].as_ptr()))
        }),
        // providesPerElementDependencies="false".
        c("fmi3GetNumberOfVariableDependencies", |f, r| {
            let mut n = 0usize;
            raw!(r.fmi3GetNumberOfVariableDependencies(output_f64(f).vr, &mut n))
        }),
        c("fmi3GetVariableDependencies", |f, r| {
            let (mut a, mut b, mut c, mut d) = ([0usize; 4], [0u32; 4], [0usize; 4], [0u32; 4]);
            raw!(r.fmi3GetVariableDependencies(
                output_f64(f).vr,
                a.as_mut_ptr(),
                b.as_mut_ptr(),
                c.as_mut_ptr(),
                d.as_mut_ptr(),
                4
            ))
        }),
        // providesDirectionalDerivatives / providesAdjointDerivatives="false".
        c("fmi3GetDirectionalDerivative", |f, r| {
            let (o, i) = (output_f64(f), input_f64(f));
            r.s.get_directional_derivative(&[o.vr], &[i.vr], o.len)
        }),
        c("fmi3GetAdjointDerivative", |f, r| {
            let (o, i) = (output_f64(f), input_f64(f));
            r.s.get_adjoint_derivative(&[o.vr], &[i.vr], o.len)
        }),
        // maxOutputDerivativeOrder="0".
        c("fmi3GetOutputDerivatives", |f, r| {
            let o = output_f64(f);
            r.s.get_output_derivatives(&[o.vr], o.len)
        }),
        // hasEventMode="false", eventModeUsed = false: Event Mode cannot
        // be entered, so neither can its functions be called.
        c("fmi3EnterEventMode", |_, r| r.s.enter_event_mode()),
        c("fmi3EnterStepMode", |_, r| r.s.enter_step_mode()),
        c("fmi3EvaluateDiscreteStates", |_, r| {
            r.s.evaluate_discrete_states()
        }),
        c("fmi3UpdateDiscreteStates", |_, r| {
            r.s.update_discrete_states()
        }),
        // No structural parameter: "fmi3EnterConfigurationMode must not
        // be called if the FMU contains no structural parameter" (2_3);
        // nor can Configuration Mode be left without being entered.
        c("fmi3EnterConfigurationMode", |_, r| {
            r.s.enter_configuration_mode()
        }),
        c("fmi3ExitConfigurationMode", |_, r| {
            r.s.exit_configuration_mode()
        }),
        // The independent variable cannot be set (2_4: time is set by
        // fmi3EnterInitializationMode and fmi3DoStep).
        c("fmi3SetFloat64 (time)", |_, r| r.s.set_f64(&[0], &[0.5])),
        // Outputs are initial="calculated": never settable.
        c("fmi3SetFloat64 (output)", |f, r| {
            let o = output_f64(f);
            r.s.set_f64(&[o.vr], &vec![0.0; o.len])
        }),
    ]
}

/// Calls the state table (2_3, 4_2) does not allow in `state`.
fn calls_forbidden_in(state: State) -> Vec<(&'static str, Call)> {
    use State::*;
    let mut c: Vec<(&'static str, Call)> = Vec::new();
    if state != Instantiated {
        c.push((
            "fmi3EnterInitializationMode",
            Box::new(|_, r| r.s.enter_init(None, 0.0, None)),
        ));
    }
    if state != InitMode {
        c.push((
            "fmi3ExitInitializationMode",
            Box::new(|_, r| r.s.exit_init()),
        ));
    }
    if state != StepMode {
        c.push(("fmi3DoStep", Box::new(|_, r| r.s.do_step(r.t, H))));
        // Super state Initialized only.
        c.push(("fmi3Terminate", Box::new(|_, r| r.s.terminate())));
    }
    if state == StepMode {
        // Only inputs and tunable parameters (4_2, Step Mode).
        c.push((
            "fmi3SetFloat64 (fixed parameter)",
            Box::new(|f, r| {
                let v = fixed_param(f, false);
                r.s.set_f64(&[v.vr], &starts(v))
            }),
        ));
        c.push((
            "fmi3SetInt32 (fixed parameter)",
            Box::new(|f, r| {
                let v = fixed_param(f, true);
                let x: Vec<i32> = starts(v).iter().map(|x| *x as i32).collect();
                r.s.set_i32(&[v.vr], &x)
            }),
        ));
    }
    if state == Terminated {
        // No fmi3Set{VariableType} in Terminated, of any type: with real
        // variables for Float64 and Int32, with an empty list for the
        // types these FMUs have no variable of.
        c.push((
            "fmi3SetFloat64 (input)",
            Box::new(|f, r| {
                let v = input_f64(f);
                r.s.set_f64(&[v.vr], &starts(v))
            }),
        ));
        c.push((
            "fmi3SetInt32 (parameter)",
            Box::new(|f, r| {
                let v = param_i32(f);
                let x: Vec<i32> = starts(v).iter().map(|x| *x as i32).collect();
                r.s.set_i32(&[v.vr], &x)
            }),
        ));
        c.push(("fmi3SetFloat32", Box::new(|_, r| r.s.set_f32(&[], &[]))));
        c.push(("fmi3SetInt8", Box::new(|_, r| r.s.set_i8(&[], &[]))));
        c.push(("fmi3SetUInt8", Box::new(|_, r| r.s.set_u8(&[], &[]))));
        c.push(("fmi3SetInt16", Box::new(|_, r| r.s.set_i16(&[], &[]))));
        c.push(("fmi3SetUInt16", Box::new(|_, r| r.s.set_u16(&[], &[]))));
        c.push(("fmi3SetUInt32", Box::new(|_, r| r.s.set_u32(&[], &[]))));
        c.push(("fmi3SetInt64", Box::new(|_, r| r.s.set_i64(&[], &[]))));
        c.push(("fmi3SetUInt64", Box::new(|_, r| r.s.set_u64(&[], &[]))));
        c.push(("fmi3SetBoolean", Box::new(|_, r| r.s.set_bool(&[], &[]))));
        c.push(("fmi3SetString", Box::new(|_, r| r.s.set_string(&[], &[]))));
        c.push(("fmi3SetBinary", Box::new(|_, r| r.s.set_binary(&[], &[]))));
    }
    c
}

/// The reference: a fresh instance's first steps.
fn reference(fmu: &Fmu3) -> Vec<Vec<f64>> {
    let sc = Scenario3::new(fmu);
    let mut s = fmu.instantiate("ref");
    sc.run(&mut s, H, 3)
}

/// Each call answers fmi3Error with an error message naming it, leaves
/// the instance in Terminated (doStep, enter and exit initialization are
/// refused, a get still works),
/// and fmi3Reset then a rerun reproduce a fresh instance bit for bit.
fn calls_answer_error(fmu: &Fmu3, state: State, calls: Vec<(&'static str, Call)>) {
    let want = reference(fmu);
    let sc = Scenario3::new(fmu);
    assert!(!calls.is_empty());
    let mut failures = Vec::new();
    for (name, call) in &calls {
        let mut r = reach(fmu, state);
        let before = r.s.logs().len();
        let st = call(fmu, &mut r);
        let fname = name.split(' ').next().unwrap_or(name);
        if st != St::Error {
            failures.push(format!("{name} answered {st:?}"));
            continue;
        }
        if !error_names(&r.s, before, fname) {
            failures.push(format!(
                "{name}: fmi3Error without an error message naming it: {:?}",
                r.s.logs_since(before)
            ));
        }
        // Terminated (2_3): neither fmi3DoStep (Step Mode's) nor
        // fmi3EnterInitializationMode (Instantiated's) nor
        // fmi3ExitInitializationMode (Initialization Mode's) is allowed,
        // gets are. Each refusal names its function.
        let probes: [(&str, Probe); 3] = [
            ("fmi3DoStep", |r| r.s.do_step(r.t, H)),
            ("fmi3EnterInitializationMode", |r| {
                r.s.enter_init(None, 0.0, None)
            }),
            ("fmi3ExitInitializationMode", |r| r.s.exit_init()),
        ];
        for (probe, call) in probes {
            let from = r.s.logs().len();
            if call(&mut r) != St::Error || !error_names(&r.s, from, probe) {
                failures.push(format!(
                    "after {name}: not in Terminated ({probe} not refused)"
                ));
            }
        }
        let (st, v) = r.s.get_f64(&sc.outputs, sc.n_outputs);
        if st != St::Ok || v.len() != sc.n_outputs {
            failures.push(format!(
                "after {name}: fmi3GetFloat64 in Terminated answered {st:?}"
            ));
        }
        // The way back the standard gives from Terminated.
        let st = r.s.reset();
        if st != St::Ok {
            failures.push(format!(
                "after {name}: fmi3Reset answered {st:?}: {}",
                r.s.log_text()
            ));
            continue;
        }
        let got = sc.run(&mut r.s, H, 3);
        if got
            .iter()
            .flatten()
            .map(|v| v.to_bits())
            .ne(want.iter().flatten().map(|v| v.to_bits()))
        {
            failures.push(format!("after {name} and fmi3Reset the rerun differs"));
        }
    }
    assert!(
        failures.is_empty(),
        "{} in state {state:?}:\n{}",
        fmu.name,
        failures.join("\n")
    );
}

fn forbidden_calls_answer_error(fmu: &Fmu3, state: State) {
    calls_answer_error(fmu, state, calls_forbidden_in(state));
}

fn absent_functions_answer_error(fmu: &Fmu3, state: State) {
    calls_answer_error(fmu, state, absent_functions());
}

/// Calls the table allows in `state` answer fmi3OK and change nothing: the
/// outputs read after them are those read before, to the bit.
fn allowed_calls_work(fmu: &Fmu3, state: State) {
    let mut r = reach(fmu, state);
    let o = output_f64(fmu);
    let (st, before) = r.s.get_f64(&[o.vr], o.len);
    assert_eq!(st, St::Ok, "fmi3GetFloat64(output) in {state:?}");
    assert_eq!(
        r.s.set_debug_logging(true, &[]),
        St::Ok,
        "fmi3SetDebugLogging in {state:?}: {}",
        r.s.log_text()
    );
    let (st, mut p) = r.s.get_fmu_state();
    assert_eq!(
        st,
        St::Ok,
        "fmi3GetFMUState in {state:?}: {}",
        r.s.log_text()
    );
    let (st, bytes) = r.s.serialize(p);
    assert_eq!(st, St::Ok, "fmi3SerializeFMUState in {state:?}");
    let (st, mut q) = r.s.deserialize(&bytes);
    assert_eq!(st, St::Ok, "fmi3DeserializeFMUState in {state:?}");
    assert_eq!(r.s.set_fmu_state(q), St::Ok, "fmi3SetFMUState in {state:?}");
    assert_eq!(r.s.free_fmu_state(&mut q), St::Ok);
    assert_eq!(r.s.free_fmu_state(&mut p), St::Ok);
    assert!(
        p.0.is_null(),
        "fmi3FreeFMUState must set the pointer to NULL"
    );
    // Gets of every type are allowed in every one of these states: the
    // outputs, the time, an Int32 parameter, and empty lists of the others.
    let (st, v) = r.s.get_f64(&[o.vr], o.len);
    assert_eq!(
        st,
        St::Ok,
        "fmi3GetFloat64(output) in {state:?}: {}",
        r.s.log_text()
    );
    assert!(
        v.iter().all(|x| x.is_finite()),
        "output not finite in {state:?}: {v:?}"
    );
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(
        bits(&v),
        bits(&before),
        "`{}` changed by the allowed calls in {state:?}",
        o.name
    );
    let (st, t) = r.s.get_f64(&[0], 1);
    assert_eq!(
        st,
        St::Ok,
        "fmi3GetFloat64(time) in {state:?}: {}",
        r.s.log_text()
    );
    assert_eq!(t[0], r.t, "time in {state:?}");
    let pi = param_i32(fmu);
    let (st, v) = r.s.get_i32(&[pi.vr], pi.len);
    assert_eq!(st, St::Ok, "fmi3GetInt32 in {state:?}");
    let want: Vec<i32> = starts(pi).iter().map(|x| *x as i32).collect();
    assert_eq!(v, want, "`{}` in {state:?}", pi.name);
    let empty = [
        ("fmi3GetFloat32", r.s.get_f32(&[], 0).0),
        ("fmi3GetInt8", r.s.get_i8(&[], 0).0),
        ("fmi3GetUInt8", r.s.get_u8(&[], 0).0),
        ("fmi3GetInt16", r.s.get_i16(&[], 0).0),
        ("fmi3GetUInt16", r.s.get_u16(&[], 0).0),
        ("fmi3GetUInt32", r.s.get_u32(&[], 0).0),
        ("fmi3GetInt64", r.s.get_i64(&[], 0).0),
        ("fmi3GetUInt64", r.s.get_u64(&[], 0).0),
        ("fmi3GetBoolean", r.s.get_bool(&[], 0).0),
        ("fmi3GetString", r.s.get_string(&[], 0).0),
        ("fmi3GetBinary", r.s.get_binary(&[], 0)),
    ];
    for (name, st) in empty {
        assert_eq!(
            st,
            St::Ok,
            "{name}(nvr = 0) in {state:?}: {}",
            r.s.log_text()
        );
    }
    // Sets: inputs everywhere but Terminated (Instantiated included: 2_3,
    // see `inputs_can_be_set_in_instantiated`).
    if state != State::Terminated {
        let i = input_f64(fmu);
        assert_eq!(
            r.s.set_f64(&[i.vr], &starts(i)),
            St::Ok,
            "fmi3SetFloat64(input) in {state:?}: {}",
            r.s.log_text()
        );
    }
    if state == State::StepMode {
        let sc = Scenario3::new(fmu);
        sc.apply(&mut r.s, r.t);
        assert_eq!(r.s.do_step(r.t, H), St::Ok, "{}", r.s.log_text());
    }
    assert_eq!(
        r.s.reset(),
        St::Ok,
        "fmi3Reset in {state:?}: {}",
        r.s.log_text()
    );
    r.s.free();
}

/// The sequence of 4_2's example, with the optional steps a master may
/// take: debug logging, start values written back, initial outputs,
/// variable step sizes, FMU state round trip, terminate, final values,
/// reset and a second run, free; then the `fmi` crate's own `InstanceCS`.
fn happy_path(fmu: &Fmu3) {
    let sc = Scenario3::new(fmu);
    let mut s = fmu.instantiate("happy");
    assert_eq!(
        s.set_debug_logging(true, &["logAll"]),
        St::Ok,
        "{}",
        s.log_text()
    );
    for v in fmu.vars.iter().filter(|v| v.causality == "parameter") {
        let st = if v.is_f64() {
            s.set_f64(&[v.vr], &starts(v))
        } else if v.is_i32() {
            let x: Vec<i32> = starts(v).iter().map(|x| *x as i32).collect();
            s.set_i32(&[v.vr], &x)
        } else {
            St::Ok
        };
        assert_eq!(st, St::Ok, "set start of `{}`: {}", v.name, s.log_text());
    }
    assert_eq!(
        s.enter_init(Some(1e-6), 0.0, Some(1.0)),
        St::Ok,
        "{}",
        s.log_text()
    );
    sc.apply(&mut s, 0.0);
    let (st, v) = s.get_f64(&sc.outputs, sc.n_outputs);
    assert_eq!(
        st,
        St::Ok,
        "outputs in Initialization Mode: {}",
        s.log_text()
    );
    assert!(v.iter().all(|x| x.is_finite()), "initial outputs {v:?}");
    assert_eq!(s.exit_init(), St::Ok, "{}", s.log_text());
    let mut t = 0.0;
    let steps = [1e-3, 2e-3, 5e-4, 1e-2, 1e-3];
    for (k, &h) in steps.iter().cycle().take(40).enumerate() {
        sc.apply(&mut s, t);
        if k == 20 {
            let (st, mut p) = s.get_fmu_state();
            assert_eq!(st, St::Ok);
            assert_eq!(s.do_step(t, h), St::Ok);
            assert_eq!(s.set_fmu_state(p), St::Ok, "back to t = {t}");
            assert_eq!(s.free_fmu_state(&mut p), St::Ok);
            sc.apply(&mut s, t);
        }
        let (st, o) = s.do_step_out(t, h);
        assert_eq!(st, St::Ok, "doStep({t}, {h}): {}", s.log_text());
        t += h;
        assert_eq!(o.last_successful_time, t, "lastSuccessfulTime");
        let out = sc.read(&mut s);
        assert!(out.iter().all(|x| x.is_finite()), "outputs at {t}: {out:?}");
        let (st, tv) = s.get_f64(&[0], 1);
        assert_eq!((st, tv[0]), (St::Ok, t), "time after the step");
    }
    // A step past the stop time answers fmi3Error (2_2: stopTime "the
    // FMU must not be evaluated beyond").
    assert_eq!(
        s.do_step(t, 1.0),
        St::Error,
        "a step past stopTime = 1 must fail"
    );
    assert_eq!(s.reset(), St::Ok);
    let first = sc.run(&mut s, H, 5);
    assert_eq!(s.terminate(), St::Ok, "{}", s.log_text());
    let fin = sc.read(&mut s);
    assert_eq!(fin, first[4], "final values after fmi3Terminate");
    assert_eq!(s.reset(), St::Ok);
    let second = sc.run(&mut s, H, 5);
    assert_bit_identical(&first, &second, "second run after fmi3Reset");
    assert_eq!(s.terminate(), St::Ok);
    s.free();

    // The fmi crate's own high-level import path, same numbers.
    use fmi::fmi3::{CoSimulation, Fmi3Model, GetSet};
    use fmi::traits::FmiInstance;
    let mut inst = fmu
        .import
        .instantiate_cs("crate", false, true, false, false, &[])
        .expect("instantiate_cs");
    inst.enter_initialization_mode(None, 0.0, None)
        .expect("enter");
    let v = sc.input_values(0.0);
    inst.set_float64(&sc.inputs, &v).expect("set inputs");
    inst.exit_initialization_mode().expect("exit");
    let mut got = Vec::new();
    for k in 0..5 {
        let tk = k as f64 * H;
        inst.set_float64(&sc.inputs, &sc.input_values(tk))
            .expect("set");
        let mut event = false;
        let mut term = false;
        let mut early = false;
        let mut last = 0.0;
        inst.do_step(tk, H, true, &mut event, &mut term, &mut early, &mut last)
            .expect("doStep");
        let mut out = vec![0.0; sc.n_outputs];
        inst.get_float64(&sc.outputs, &mut out).expect("get");
        got.push(out);
    }
    inst.terminate().expect("terminate");
    assert_bit_identical(&got, &first, "the fmi crate's InstanceCS vs the raw calls");
}

/// fmi3InstantiateModelExchange gives an instance exactly when the FMU
/// declares <ModelExchange>, fmi3InstantiateScheduledExecution never (no
/// such interface); a wrong instantiation token, and a NULL name or token,
/// are refused.
fn instantiation_refusals(fmu: &Fmu3) {
    let name = std::ffi::CString::new("me").expect("name");
    let token = std::ffi::CString::new(fmu.token.clone()).expect("token");
    let res = std::ffi::CString::new(fmu.resource_path()).expect("path");
    // SAFETY: NUL-terminated strings that outlive the calls; no
    // environment; the FMU must not call the NULL callbacks.
    let me = unsafe {
        fmu.binding.fmi3InstantiateModelExchange(
            name.as_ptr(),
            token.as_ptr(),
            res.as_ptr(),
            false,
            false,
            std::ptr::null_mut(),
            Some(log_message),
        )
    };
    let declares_me = fmu.xml.contains("<ModelExchange");
    assert_eq!(
        !me.is_null(),
        declares_me,
        "{}: fmi3InstantiateModelExchange and <ModelExchange> disagree",
        fmu.name
    );
    if !me.is_null() {
        // SAFETY: the live instance just made, freed once.
        unsafe { fmu.binding.fmi3FreeInstance(me) };
    }
    // SAFETY: as above.
    let se = unsafe {
        fmu.binding.fmi3InstantiateScheduledExecution(
            name.as_ptr(),
            token.as_ptr(),
            res.as_ptr(),
            false,
            false,
            std::ptr::null_mut(),
            Some(log_message),
            None,
            None,
            None,
        )
    };
    assert!(
        se.is_null(),
        "{}: fmi3InstantiateScheduledExecution gave an instance",
        fmu.name
    );
    let mut o = Options::new(fmu, "token");
    o.token = "{00000000-0000-0000-0000-000000000000}".into();
    let (s, logs) = fmu.instantiate_logged(&o);
    assert!(s.is_none(), "{}: a wrong token was accepted", fmu.name);
    assert!(
        logs.iter()
            .any(|r| r.status == St::Error && r.message.contains("instantiationToken")),
        "{}: a wrong token refused without a message naming it: {logs:?}",
        fmu.name
    );
    // eventModeUsed = true where hasEventMode="false" (4_4: the FMU
    // "forces" eventModeUsed = false): the FMUs refuse the instance, saying
    // why.
    let mut o = Options::new(fmu, "eventmode");
    o.event_mode_used = true;
    let (s, logs) = fmu.instantiate_logged(&o);
    assert!(s.is_none(), "{}: eventModeUsed = true accepted", fmu.name);
    assert!(
        logs.iter()
            .any(|r| r.status == St::Error && r.message.contains("eventModeUsed")),
        "{}: eventModeUsed = true refused without a message naming it: {logs:?}",
        fmu.name
    );
    // The right token, resourcePath NULL (allowed: no resources needed).
    let mut o = Options::new(fmu, "nores");
    o.resource = None;
    let s = fmu.instantiate_with(&o);
    assert!(s.is_some(), "{}: NULL resourcePath refused", fmu.name);
    // SAFETY: fmi3GetVersion returns a static NUL-terminated string.
    let v = unsafe { std::ffi::CStr::from_ptr(fmu.binding.fmi3GetVersion()) };
    assert_eq!(v.to_str(), Ok("3.0"), "fmi3GetVersion");
}

/// 2_3, Instantiated: fmi3Set{VariableType} "can be called for variables
/// with variability != constant and with initial = exact or approx.
/// [Inputs u, parameters p and continuous-time states ... are included
/// here.]"; 2_4's table gives a continuous input the default initial =
/// exact. (FMI 2.0 differs: inputs have no initial attribute there, and its
/// condition 1 keeps them from being set before Initialization Mode.)
/// The value set must be the one used: a twin set in Initialization
/// Mode gives the same run.
fn inputs_can_be_set_in_instantiated(fmu: &Fmu3) {
    let sc = Scenario3::new(fmu);
    let mut s = fmu.instantiate("inputs");
    let v = sc.input_values(0.0);
    let st = s.set_f64(&sc.inputs, &v);
    assert_eq!(
        st,
        St::Ok,
        "{}: fmi3SetFloat64(inputs) in Instantiated: {}",
        fmu.name,
        s.log_text()
    );
    assert_eq!(s.enter_init(None, 0.0, None), St::Ok);
    assert_eq!(s.exit_init(), St::Ok);
    let got = sc.run_from(&mut s, 0.0, H, 3);
    assert_bit_identical(&got, &reference(fmu), "inputs set in Instantiated");
}

macro_rules! state_tests {
    ($($fmu:ident),+ $(,)?) => { $(
        #[allow(non_snake_case)]
        mod $fmu {
            use super::*;
            #[test] fn forbidden_in_instantiated() { forbidden_calls_answer_error(&Fmu3::load(stringify!($fmu)), State::Instantiated); }
            #[test] fn forbidden_in_initialization_mode() { forbidden_calls_answer_error(&Fmu3::load(stringify!($fmu)), State::InitMode); }
            #[test] fn forbidden_in_step_mode() { forbidden_calls_answer_error(&Fmu3::load(stringify!($fmu)), State::StepMode); }
            #[test] fn forbidden_in_terminated() { forbidden_calls_answer_error(&Fmu3::load(stringify!($fmu)), State::Terminated); }
            #[test] fn absent_functions_in_every_state() {
                let f = Fmu3::load(stringify!($fmu));
                for s in STATES { absent_functions_answer_error(&f, s); }
            }
            #[test] fn allowed_in_every_state() {
                let f = Fmu3::load(stringify!($fmu));
                for s in STATES { allowed_calls_work(&f, s); }
            }
            #[test] fn happy_path() { super::happy_path(&Fmu3::load(stringify!($fmu))); }
            // Failed with the FMUs of 213f21f (FMI 2.0's rule), passes
            // since 959fa9d (docs/conformance.md, "FMI 3.0").
            #[test] fn inputs_can_be_set_in_instantiated() { super::inputs_can_be_set_in_instantiated(&Fmu3::load(stringify!($fmu))); }
            #[test] fn instantiation_refusals() { super::instantiation_refusals(&Fmu3::load(stringify!($fmu))); }
        }
    )+ };
}

afsmc::fmus::for_each_fmu!(state_tests);
