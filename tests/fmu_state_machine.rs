//! The co-simulation state machine of FMI 2.0.5 section 4.2.4, through the
//! packaged FMUs' C ABI.
//!
//! For every state a master can reach with these FMUs (instantiated,
//! Initialization Mode, stepComplete, terminated, error) each call the
//! table forbids is made with otherwise valid arguments: it must answer
//! fmi2Error, log an error naming the function, and leave the instance
//! usable as far as the standard allows: `fmi2Reset` (allowed in every
//! one of these states) followed by a rerun must give the very same
//! results as a fresh instance. stepInProgress and stepCanceled need an
//! asynchronous doStep (canRunAsynchronuously = false here); stepFailed
//! needs a doStep that returns fmi2Discard, which these FMUs never do.

mod fmu_common;

use fmi::fmi2::binding as b;
use fmu_common::*;

const H: f64 = 1e-3;

#[derive(Clone, Copy, Debug, PartialEq)]
enum State {
    Instantiated,
    InitMode,
    StepComplete,
    Terminated,
    Error,
}

/// An instance brought into `state`, and its current communication point.
struct Reached {
    s: Slave,
    t: f64,
}

fn reach(fmu: &Fmu, state: State) -> Reached {
    let sc = Scenario::new(fmu);
    let mut s = fmu.instantiate(&format!("{state:?}"));
    let mut t = 0.0;
    match state {
        State::Instantiated => {}
        State::InitMode => {
            assert_eq!(
                s.setup_experiment(None, 0.0, None),
                St::Ok,
                "{}",
                s.log_text()
            );
            assert_eq!(s.enter_init(), St::Ok, "{}", s.log_text());
        }
        State::StepComplete | State::Terminated | State::Error => {
            sc.run(&mut s, H, 1);
            t = H;
            if state == State::Terminated {
                assert_eq!(s.terminate(), St::Ok, "{}", s.log_text());
            }
            if state == State::Error {
                // A doStep the standard forbids the arguments of (4.2.2:
                // the step size "must be > 0.0") answers fmi2Error, which
                // puts the slave into the error state (2.1.3).
                assert_eq!(
                    s.do_step(t, -H),
                    St::Error,
                    "doStep(h < 0): {}",
                    s.log_text()
                );
            }
        }
    }
    Reached { s, t }
}

/// One FMI call made on a reached instance.
type Call = Box<dyn Fn(&Fmu, &mut Reached) -> St>;

fn first(fmu: &Fmu, pred: impl Fn(&ScalarVariable) -> bool) -> Option<u32> {
    fmu.vars().find(|v| pred(v)).map(|v| v.valueReference)
}

fn is_real(v: &ScalarVariable) -> bool {
    v.variableType.name() == "Real"
}
fn is_int(v: &ScalarVariable) -> bool {
    v.variableType.name() == "Integer"
}

fn output_real(fmu: &Fmu) -> u32 {
    first(fmu, |v| v.causality == Causality::Output && is_real(v)).expect("a Real output")
}
fn input_real(fmu: &Fmu) -> u32 {
    first(fmu, |v| v.causality == Causality::Input && is_real(v)).expect("a Real input")
}
fn param_real(fmu: &Fmu) -> u32 {
    first(fmu, |v| v.causality == Causality::Parameter && is_real(v)).expect("a Real parameter")
}
fn param_int(fmu: &Fmu) -> u32 {
    first(fmu, |v| v.causality == Causality::Parameter && is_int(v)).expect("an Integer parameter")
}
fn start_of(fmu: &Fmu, vr: u32, int: bool) -> f64 {
    let v = fmu
        .vars()
        .find(|v| v.valueReference == vr && (is_int(v) == int))
        .expect("variable");
    real_attrs(v).2.unwrap_or(0.0)
}

fn calls_forbidden_in(state: State) -> Vec<(&'static str, Call)> {
    use State::*;
    let mut c: Vec<(&'static str, Call)> = Vec::new();
    c.push(("fmi2CancelStep", Box::new(|_, r| r.s.cancel_step())));
    if state != Instantiated {
        c.push((
            "fmi2SetupExperiment",
            Box::new(|_, r| r.s.setup_experiment(None, 0.0, None)),
        ));
        c.push((
            "fmi2EnterInitializationMode",
            Box::new(|_, r| r.s.enter_init()),
        ));
    }
    if state != InitMode {
        c.push((
            "fmi2ExitInitializationMode",
            Box::new(|_, r| r.s.exit_init()),
        ));
    }
    if state != StepComplete {
        c.push(("fmi2Terminate", Box::new(|_, r| r.s.terminate())));
        c.push(("fmi2DoStep", Box::new(|_, r| r.s.do_step(r.t, H))));
    }
    if matches!(state, Instantiated | InitMode | Error) {
        c.push((
            "fmi2GetStatus",
            Box::new(|_, r| r.s.get_status(b::fmi2StatusKind_fmi2DoStepStatus).0),
        ));
        c.push((
            "fmi2GetRealStatus",
            Box::new(|_, r| {
                r.s.get_real_status(b::fmi2StatusKind_fmi2LastSuccessfulTime)
                    .0
            }),
        ));
        c.push((
            "fmi2GetIntegerStatus",
            Box::new(|_, r| {
                r.s.get_integer_status(b::fmi2StatusKind_fmi2LastSuccessfulTime)
                    .0
            }),
        ));
        c.push((
            "fmi2GetBooleanStatus",
            Box::new(|_, r| r.s.get_boolean_status(b::fmi2StatusKind_fmi2Terminated).0),
        ));
        c.push((
            "fmi2GetStringStatus",
            Box::new(|_, r| r.s.get_string_status(b::fmi2StatusKind_fmi2PendingStatus)),
        ));
    }
    if matches!(state, Terminated | Error) {
        // Blank cells for every fmi2SetXXX and for the input derivatives.
        c.push((
            "fmi2SetReal (input)",
            Box::new(|f, r| {
                let vr = input_real(f);
                r.s.set_real(&[vr], &[start_of(f, vr, false)])
            }),
        ));
        c.push((
            "fmi2SetInteger (parameter)",
            Box::new(|f, r| {
                let vr = param_int(f);
                r.s.set_integer(&[vr], &[start_of(f, vr, true) as i32])
            }),
        ));
        c.push(("fmi2SetBoolean", Box::new(|_, r| r.s.set_boolean(&[], &[]))));
        c.push(("fmi2SetString", Box::new(|_, r| r.s.set_string(&[], &[]))));
        c.push((
            "fmi2SetRealInputDerivatives",
            Box::new(|f, r| r.s.set_real_input_derivatives(&[input_real(f)])),
        ));
    }
    if state == Instantiated {
        // Blank cells for every fmi2GetXXX before initialization.
        c.push((
            "fmi2GetReal (output)",
            Box::new(|f, r| r.s.get_real(&[output_real(f)]).0),
        ));
        c.push((
            "fmi2GetReal (parameter)",
            Box::new(|f, r| r.s.get_real(&[param_real(f)]).0),
        ));
        c.push((
            "fmi2GetInteger (parameter)",
            Box::new(|f, r| r.s.get_integer(&[param_int(f)]).0),
        ));
        c.push(("fmi2GetBoolean", Box::new(|_, r| r.s.get_boolean(&[]).0)));
        c.push(("fmi2GetString", Box::new(|_, r| r.s.get_string(&[]).0)));
        c.push((
            "fmi2GetDirectionalDerivative",
            Box::new(|f, r| {
                r.s.get_directional_derivative(&[output_real(f)], &[input_real(f)])
            }),
        ));
        // Condition 1: only initial = exact/approx; inputs have no
        // `initial` (2.2.7: "this prevents any changes to the input before
        // fmi2EnterInitializationMode is called"), outputs are calculated.
        c.push((
            "fmi2SetReal (input)",
            Box::new(|f, r| r.s.set_real(&[input_real(f)], &[0.0])),
        ));
        c.push((
            "fmi2SetReal (output)",
            Box::new(|f, r| r.s.set_real(&[output_real(f)], &[0.0])),
        ));
    }
    if matches!(state, Instantiated | InitMode) {
        c.push((
            "fmi2GetRealOutputDerivatives",
            Box::new(|f, r| r.s.get_real_output_derivatives(&[output_real(f)])),
        ));
    }
    if state == InitMode {
        // Condition 2 (only outputs and InitialUnknowns can be read) is not
        // enforced, on purpose (docs/fmi.md: libcosim reads every variable
        // here): `initialization_mode_reads_are_harmless` checks what it answers.
        // Condition 3: only initial = exact or inputs can be set.
        c.push((
            "fmi2SetReal (output)",
            Box::new(|f, r| r.s.set_real(&[output_real(f)], &[0.0])),
        ));
    }
    if state == StepComplete {
        // Condition 6: only inputs and tunable parameters can be set.
        c.push((
            "fmi2SetReal (output)",
            Box::new(|f, r| r.s.set_real(&[output_real(f)], &[0.0])),
        ));
        c.push((
            "fmi2SetReal (fixed parameter)",
            Box::new(|f, r| {
                let vr = first(f, |v| {
                    v.causality == Causality::Parameter
                        && is_real(v)
                        && v.variability == Variability::Fixed
                })
                .expect("a fixed Real parameter");
                r.s.set_real(&[vr], &[start_of(f, vr, false)])
            }),
        ));
        c.push((
            "fmi2SetInteger (fixed parameter)",
            Box::new(|f, r| {
                let vr = first(f, |v| {
                    v.causality == Causality::Parameter
                        && is_int(v)
                        && v.variability == Variability::Fixed
                })
                .expect("a fixed Integer parameter");
                r.s.set_integer(&[vr], &[start_of(f, vr, true) as i32])
            }),
        ));
    }
    c
}

/// What the deliberate deviation from condition 2 answers: reads of
/// parameters and inputs in Initialization Mode give the start value (or
/// the value set), have no side effect, and the run that follows equals a
/// fresh one.
fn initialization_mode_reads_are_harmless(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let want = reference(fmu);
    let mut s = fmu.instantiate("initreads");
    assert_eq!(s.setup_experiment(None, 0.0, None), St::Ok);
    assert_eq!(s.enter_init(), St::Ok);
    let pr = param_real(fmu);
    let (st, v) = s.get_real(&[pr]);
    assert_eq!(
        (st, Some(v[0])),
        (
            St::Ok,
            real_attrs(
                fmu.vars()
                    .find(|v| v.valueReference == pr && is_real(v))
                    .expect("param")
            )
            .2
        )
    );
    let pi = param_int(fmu);
    let (st, v) = s.get_integer(&[pi]);
    let start = real_attrs(
        fmu.vars()
            .find(|v| v.valueReference == pi && is_int(v))
            .expect("param"),
    )
    .2;
    assert_eq!((st, Some(v[0] as f64)), (St::Ok, start));
    sc.apply(&mut s, 0.0);
    let ir = input_real(fmu);
    let k = sc.inputs.iter().position(|&x| x == ir).expect("input");
    let (st, v) = s.get_real(&[ir]);
    assert_eq!(
        (st, v[0]),
        (St::Ok, sc.input_values(0.0)[k]),
        "the input's value as set"
    );
    assert_eq!(s.exit_init(), St::Ok);
    let got = sc.run_from(&mut s, 0.0, H, 3);
    assert_bit_identical(&got, &want, "after reads in Initialization Mode");
}

/// The reference: a fresh instance's first steps.
fn reference(fmu: &Fmu) -> Vec<Vec<f64>> {
    let sc = Scenario::new(fmu);
    let mut s = fmu.instantiate("ref");
    sc.run(&mut s, H, 3)
}

fn forbidden_calls_answer_error(fmu: &Fmu, state: State) {
    calls_answer_error(fmu, state, calls_forbidden_in(state));
}

fn calls_answer_error(fmu: &Fmu, state: State, calls: Vec<(&'static str, Call)>) {
    let want = reference(fmu);
    let sc = Scenario::new(fmu);
    assert!(!calls.is_empty());
    let mut failures = Vec::new();
    for (name, call) in &calls {
        let mut r = reach(fmu, state);
        let before = r.s.logs().len();
        let st = call(fmu, &mut r);
        let logs = r.s.logs();
        let new = &logs[before.min(logs.len())..];
        if st != St::Error {
            failures.push(format!("{name} answered {st:?}"));
        } else if !new.iter().any(|l| {
            l.level == log::Level::Error
                && l.message.contains(name.split(' ').next().unwrap_or(name))
        }) {
            failures.push(format!(
                "{name}: fmi2Error without an error message naming it: {new:?}"
            ));
        }
        // The way back that the standard allows in each of these states.
        let st = r.s.reset();
        if st != St::Ok {
            failures.push(format!(
                "after {name}: fmi2Reset answered {st:?}: {}",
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
            failures.push(format!("after {name} and fmi2Reset the rerun differs"));
        }
    }
    assert!(
        failures.is_empty(),
        "{} in state {state:?}:\n{}",
        fmu.name,
        failures.join("\n")
    );
}

/// Calls the table allows in `state` answer without an error.
fn allowed_calls_work(fmu: &Fmu, state: State) {
    let mut r = reach(fmu, state);
    assert_eq!(
        r.s.set_debug_logging(true, &[]),
        St::Ok,
        "fmi2SetDebugLogging in {state:?}"
    );
    let (st, mut p) = r.s.get_fmu_state();
    if state == State::Error {
        // Condition 7: allowed, for debugging only.
        assert_ne!(st, St::Fatal);
    } else {
        assert_eq!(
            st,
            St::Ok,
            "fmi2GetFMUstate in {state:?}: {}",
            r.s.log_text()
        );
        let (st, bytes) = r.s.serialize(p);
        assert_eq!(st, St::Ok, "fmi2SerializeFMUstate in {state:?}");
        let (st, mut q) = r.s.deserialize(&bytes);
        assert_eq!(st, St::Ok, "fmi2DeSerializeFMUstate in {state:?}");
        assert_eq!(r.s.set_fmu_state(q), St::Ok, "fmi2SetFMUstate in {state:?}");
        assert_eq!(r.s.free_fmu_state(&mut q), St::Ok);
        assert_eq!(r.s.free_fmu_state(&mut p), St::Ok);
        assert!(
            p.0.is_null(),
            "fmi2FreeFMUstate must set the pointer to NULL"
        );
    }
    let out = output_real(fmu);
    match state {
        State::Instantiated => {}
        State::InitMode | State::StepComplete | State::Terminated | State::Error => {
            let (st, v) = r.s.get_real(&[out]);
            assert_eq!(
                st,
                St::Ok,
                "fmi2GetReal(output) in {state:?}: {}",
                r.s.log_text()
            );
            assert!(v[0].is_finite(), "output not finite in {state:?}");
        }
    }
    if matches!(state, State::StepComplete | State::Terminated) {
        let (st, t) =
            r.s.get_real_status(b::fmi2StatusKind_fmi2LastSuccessfulTime);
        assert_eq!(
            st,
            St::Ok,
            "fmi2GetRealStatus(LastSuccessfulTime) in {state:?}"
        );
        assert_eq!(t, r.t, "last successful time");
        let (st, term) = r.s.get_boolean_status(b::fmi2StatusKind_fmi2Terminated);
        assert_eq!(st, St::Ok, "fmi2GetBooleanStatus(Terminated) in {state:?}");
        assert_eq!(term, 0, "the slave does not ask to terminate");
        // Not provided by a synchronous slave: fmi2Discard (4.2.3).
        let (st, _) = r.s.get_status(b::fmi2StatusKind_fmi2DoStepStatus);
        assert!(matches!(st, St::Ok | St::Discard), "fmi2GetStatus: {st:?}");
        let st = r.s.get_string_status(b::fmi2StatusKind_fmi2PendingStatus);
        assert!(
            matches!(st, St::Ok | St::Discard),
            "fmi2GetStringStatus: {st:?}"
        );
    }
    assert_eq!(
        r.s.reset(),
        St::Ok,
        "fmi2Reset in {state:?}: {}",
        r.s.log_text()
    );
    r.s.free();
}

macro_rules! state_tests {
    ($($fmu:ident),+ $(,)?) => { $(
        #[allow(non_snake_case)]
        mod $fmu {
            use super::*;
            #[test] fn forbidden_in_instantiated() { forbidden_calls_answer_error(&Fmu::load(stringify!($fmu)), State::Instantiated); }
            #[test] fn forbidden_in_initialization_mode() { forbidden_calls_answer_error(&Fmu::load(stringify!($fmu)), State::InitMode); }
            #[test] fn forbidden_in_step_complete() { forbidden_calls_answer_error(&Fmu::load(stringify!($fmu)), State::StepComplete); }
            #[test] fn forbidden_in_terminated() { forbidden_calls_answer_error(&Fmu::load(stringify!($fmu)), State::Terminated); }
            #[test] fn forbidden_in_error() { forbidden_calls_answer_error(&Fmu::load(stringify!($fmu)), State::Error); }
            #[test] fn allowed_in_every_state() {
                let f = Fmu::load(stringify!($fmu));
                for s in [State::Instantiated, State::InitMode, State::StepComplete, State::Terminated, State::Error] {
                    allowed_calls_work(&f, s);
                }
            }
            #[test] fn initialization_mode_reads_are_harmless() { super::initialization_mode_reads_are_harmless(&Fmu::load(stringify!($fmu))); }
            #[test] fn happy_path() { super::happy_path(&Fmu::load(stringify!($fmu))); }
            #[test] fn get_after_set_without_step_answers_the_current_outputs() { get_after_set(&Fmu::load(stringify!($fmu))); }
            #[test] fn enter_initialization_needs_setup_experiment() { enter_without_setup(&Fmu::load(stringify!($fmu))); }
        }
    )+ };
}

afsmc::fmus::for_each_fmu!(state_tests);

/// The sequence of 4.2.5's pseudocode, with every optional step a master
/// may take: debug logging, start values, initial outputs, variable step
/// sizes, FMU state round trip, status queries, terminate, final values,
/// reset and a second run, free.
fn happy_path(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut s = fmu.instantiate("happy");
    assert_eq!(s.set_debug_logging(true, &["logAll"]), St::Ok);
    // Start values of all exact parameters, as a master writes them back.
    for v in fmu.vars().filter(|v| v.causality == Causality::Parameter) {
        let st = match &v.variableType {
            VariableType::Real { start: Some(x), .. } => {
                s.set_real(&[v.valueReference], &[x.parse().expect("real")])
            }
            VariableType::Integer { start: Some(x), .. } => {
                s.set_integer(&[v.valueReference], &[x.parse().expect("integer")])
            }
            _ => St::Ok,
        };
        assert_eq!(st, St::Ok, "set start of `{}`: {}", v.name, s.log_text());
    }
    assert_eq!(s.setup_experiment(Some(1e-6), 0.0, Some(1.0)), St::Ok);
    assert_eq!(s.enter_init(), St::Ok, "{}", s.log_text());
    sc.apply(&mut s, 0.0);
    let init: Vec<u32> = fmu
        .md
        .initialUnknowns
        .iter()
        .map(|u| &fmu.md.modelVariables[u.index as usize - 1])
        .filter(|v| is_real(v))
        .map(|v| v.valueReference)
        .collect();
    let (st, v) = s.get_real(&init);
    assert_eq!(
        st,
        St::Ok,
        "InitialUnknowns in Initialization Mode: {}",
        s.log_text()
    );
    assert!(v.iter().all(|x| x.is_finite()), "initial unknowns {v:?}");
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
        assert_eq!(
            s.do_step(t, h),
            St::Ok,
            "doStep({t}, {h}): {}",
            s.log_text()
        );
        t += h;
        let out = sc.read(&mut s);
        assert!(out.iter().all(|x| x.is_finite()), "outputs at {t}: {out:?}");
        let (st, ts) = s.get_real_status(b::fmi2StatusKind_fmi2LastSuccessfulTime);
        assert_eq!(st, St::Ok);
        assert!(
            (ts - t).abs() <= 1e-12 * t.max(1.0),
            "last successful time {ts} vs {t}"
        );
    }
    // A step past the stop time (2.1.6) answers fmi2Error.
    assert_eq!(
        s.do_step(t, 1.0),
        St::Error,
        "a step past stopTime = 1 must fail"
    );
    assert_eq!(s.reset(), St::Ok);
    let first = sc.run(&mut s, H, 5);
    assert_eq!(s.terminate(), St::Ok, "{}", s.log_text());
    let fin = sc.read(&mut s);
    assert_eq!(fin, first[4], "final values after fmi2Terminate");
    assert_eq!(s.reset(), St::Ok);
    let second = sc.run(&mut s, H, 5);
    assert_bit_identical(&first, &second, "second run after fmi2Reset");
    assert_eq!(s.terminate(), St::Ok);
    s.free();
    // The fmi crate's own high-level import path works as well.
    let mut inst = fmu
        .import
        .instantiate_cs("crate", false, true)
        .expect("instantiate_cs");
    use fmi::traits::FmiInstance;
    inst.enter_initialization_mode(None, 0.0, None)
        .expect("enter");
    inst.exit_initialization_mode().expect("exit");
    use fmi::fmi2::instance::CoSimulation;
    inst.do_step(0.0, H, true).expect("doStep");
    inst.terminate().expect("terminate");
}

/// 4.2.4 calls a get after a set without a doStep in between "not allowed";
/// the FMUs answer it on purpose (docs/fmi.md: fmucontainer does it after
/// initialization), with the outputs of the communication point, which no
/// input feeds through to. The inputs set differ from the ones held (the
/// controllers' scenario holds its start values, so setting those again
/// would prove nothing), and a twin instance shows that the difference
/// does reach the outputs at the next step: a feed-through would be seen.
fn get_after_set(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let other: Vec<f64> = sc
        .input_values(H)
        .iter()
        .map(|v| v + 0.01 * (1.0 + v.abs()))
        .collect();
    let mut s = fmu.instantiate("getset");
    let mut twin = fmu.instantiate("twin");
    sc.run(&mut s, H, 1);
    sc.run(&mut twin, H, 1);
    let (st, before) = s.get_real(&sc.outputs);
    assert_eq!(st, St::Ok);
    assert_eq!(s.set_real(&sc.inputs, &other), St::Ok, "{}", s.log_text());
    let (st, after) = s.get_real(&sc.outputs);
    assert_eq!(
        st,
        St::Ok,
        "fmi2GetReal after fmi2SetReal without fmi2DoStep"
    );
    assert_bit_identical(
        &[before],
        &[after],
        "a set moved an output before any doStep",
    );
    sc.apply(&mut twin, H);
    for x in [&mut s, &mut twin] {
        assert_eq!(x.do_step(H, H), St::Ok, "{}", x.log_text());
    }
    assert_ne!(
        sc.read(&mut s),
        sc.read(&mut twin),
        "the inputs set changed no output of the next step: the check proves nothing"
    );
    s.free();
    twin.free();
}

/// 2.1.6: "fmi2SetupExperiment must be called at least once before calling
/// fmi2EnterInitializationMode, in order that startTime is defined."
fn enter_without_setup(fmu: &Fmu) {
    let mut s = fmu.instantiate("nosetup");
    assert_eq!(
        s.enter_init(),
        St::Error,
        "fmi2EnterInitializationMode before fmi2SetupExperiment"
    );
}

/// Functions of capabilities the FMUs do not declare
/// (providesDirectionalDerivative, canInterpolateInputs,
/// maxOutputDerivativeOrder = 0) answer fmi2Error; status queries the slave
/// cannot answer answer fmi2Discard (4.2.3) and the slave goes on.
fn unsupported_optional_calls(fmu: &Fmu) {
    let cs = fmu.md.coSimulation.as_ref().expect("CoSimulation");
    assert!(!cs.providesDirectionalDerivative && !cs.canInterpolateInputs);
    assert_eq!(cs.maxOutputDerivativeOrder, 0);
    let errors: [(&str, Call); 3] = [
        (
            "fmi2GetDirectionalDerivative",
            Box::new(|f, r| {
                r.s.get_directional_derivative(&[output_real(f)], &[input_real(f)])
            }),
        ),
        (
            "fmi2SetRealInputDerivatives",
            Box::new(|f, r| r.s.set_real_input_derivatives(&[input_real(f)])),
        ),
        (
            "fmi2GetRealOutputDerivatives",
            Box::new(|f, r| r.s.get_real_output_derivatives(&[output_real(f)])),
        ),
    ];
    for (name, call) in &errors {
        let mut r = reach(fmu, State::StepComplete);
        assert_eq!(call(fmu, &mut r), St::Error, "{}: {name}", fmu.name);
    }
    let discards: [(&str, Call); 4] = [
        (
            "fmi2GetStatus(fmi2DoStepStatus)",
            Box::new(|_, r| r.s.get_status(b::fmi2StatusKind_fmi2DoStepStatus).0),
        ),
        (
            "fmi2GetStringStatus(fmi2PendingStatus)",
            Box::new(|_, r| r.s.get_string_status(b::fmi2StatusKind_fmi2PendingStatus)),
        ),
        (
            "fmi2GetIntegerStatus(fmi2LastSuccessfulTime)",
            Box::new(|_, r| {
                r.s.get_integer_status(b::fmi2StatusKind_fmi2LastSuccessfulTime)
                    .0
            }),
        ),
        (
            "fmi2GetRealStatus(fmi2Terminated)",
            Box::new(|_, r| r.s.get_real_status(b::fmi2StatusKind_fmi2Terminated).0),
        ),
    ];
    let sc = Scenario::new(fmu);
    for (name, call) in &discards {
        let mut r = reach(fmu, State::StepComplete);
        assert_eq!(call(fmu, &mut r), St::Discard, "{}: {name}", fmu.name);
        sc.apply(&mut r.s, r.t);
        assert_eq!(
            r.s.do_step(r.t, H),
            St::Ok,
            "{}: doStep after {name}",
            fmu.name
        );
    }
}

afsmc::fmus::for_each_fmu!(per_fmu, unsupported_optional_calls);
