//! Bad values, reset, FMU state, independent instances and logging, one
//! suite over every (version, interface) host of `tests/conformance`
//! (FMI 2.0.5 2_1 "Getting and Setting Variable Values", "Getting and
//! Setting the Complete FMU State", 3_2, 4_2; FMI 3.0.2 2_2, 2_3, 4_2).
//!
//! Each check is written once, generic over [`Host`], and enrolled for
//! every host at the end of the file; what only one version or one
//! interface has is enrolled only there (`bad_do_step_arguments` on the
//! Co-Simulation hosts; FMI 3.0's array counts, types and NULL arrays on
//! the FMI 3.0 hosts; the continuous states, time and derivatives on the
//! Model Exchange hosts).

mod conformance;
mod fmu3_common;
mod fmu_common;

use std::sync::{Arc, Barrier};

use conformance::*;

/// Two instances run to `2 h` with the inputs of that point applied: a
/// test instance and its untouched twin.
fn pair<H: Host>(fmu: &Fmu, sc: &Scenario) -> (H, H, f64) {
    let mut a = H::instantiate(fmu, "bad");
    let mut b = H::instantiate(fmu, "twin");
    sc.run(&mut a, H, 2);
    sc.run(&mut b, H, 2);
    let t = 2.0 * H;
    sc.apply(&mut a, t);
    sc.apply(&mut b, t);
    (a, b, t)
}

/// Both step once; their outputs must be the same bits.
fn step_and_compare<H: Host>(sc: &Scenario, a: &mut H, b: &mut H, t: f64, what: &str) {
    assert_eq!(a.step(t, H), St::Ok, "{what}: {}", a.log_text());
    assert_eq!(b.step(t, H), St::Ok, "{what}");
    assert_bit_identical(&[sc.read(a)], &[sc.read(b)], what);
}

fn label<H: Host>(fmu: &Fmu) -> String {
    format!("{} ({})", fmu.name, H::LABEL)
}

// ------------------------------------------------------- non-finite inputs

/// NaN and ±inf in each element of each Float input: fmi2Discard /
/// fmi3Discard, a message naming the input, nothing stored (the next step
/// equals a twin's that never saw the bad value), the instance goes on.
fn non_finite_inputs_are_discarded<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let (mut a, mut b, t) = pair::<H>(fmu, &sc);
    for v in fmu.select("input", Ty::Float) {
        let (st, good) = a.get_f64(&[v.vr], v.len);
        assert_eq!(st, St::Ok);
        for k in 0..v.len {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut x = good.clone();
                x[k] = bad;
                let from = a.logs().len();
                assert_eq!(
                    a.set_f64(&[v.vr], &x),
                    St::Discard,
                    "{}: set `{}`[{k}] = {bad}: {}",
                    label::<H>(fmu),
                    v.name,
                    a.log_text()
                );
                assert!(
                    a.names(from, &v.name),
                    "{}: no message names `{}`: {:?}",
                    label::<H>(fmu),
                    v.name,
                    a.logs_since(from)
                );
            }
        }
    }
    step_and_compare(&sc, &mut a, &mut b, t, "after refused non-finite inputs");
}

/// A call with one bad value among good ones changes nothing: neither the
/// other variables of the call nor the other elements of the bad array.
fn batch_with_a_bad_value_stores_nothing<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let ins = fmu.select("input", Ty::Float);
    assert!(ins.len() >= 2, "{}: two Float inputs", fmu.name);
    let (mut a, mut b, t) = pair::<H>(fmu, &sc);
    let vrs = [ins[0].vr, ins[1].vr];
    let n = ins[0].len + ins[1].len;
    let (st, cur) = a.get_f64(&vrs, n);
    assert_eq!(st, St::Ok);
    let mut x: Vec<f64> = cur.iter().map(|v| v + 0.5).collect();
    x[n - 1] = f64::NAN;
    assert_eq!(a.set_f64(&vrs, &x), St::Discard, "{}", a.log_text());
    step_and_compare(&sc, &mut a, &mut b, t, "a refused batch must store nothing");
}

// ------------------------------------------------------ min/max of params

fn params(fmu: &Fmu) -> Vec<&Var> {
    fmu.vars
        .iter()
        .filter(|v| v.causality == "parameter" && (v.is_float() || v.is_int()))
        .collect()
}

/// Every parameter with a min or max: a value beyond it in any element,
/// and NaN, are discarded with a message naming it, and the start values
/// stay. A description with "; must be > m" (an exclusive min, which
/// neither schema can declare) makes `m` itself such a value.
fn parameters_outside_bounds_are_discarded<H: Host>(fmu: &Fmu) {
    let mut s = H::instantiate(fmu, "bounds");
    let params = params(fmu);
    let mut checked = 0;
    let mut exclusive_mins = 0;
    for v in &params {
        let int = v.is_int();
        let mut bad = Vec::new();
        if let Some(m) = v.max {
            bad.push(if int { m + 1.0 } else { m + m.abs().max(1.0) });
        }
        if let Some(m) = v.min {
            bad.push(if int { m - 1.0 } else { m - m.abs().max(1.0) });
        }
        if !int {
            bad.push(f64::NAN);
        }
        let exclusive = v.description.split_once("; must be > ").map(|(_, m)| {
            m.trim_end_matches('.')
                .parse::<f64>()
                .expect("exclusive min")
        });
        if let Some(m) = exclusive {
            assert_eq!(Some(m), v.min, "{}: `{}` says > {m}", fmu.name, v.name);
            bad.push(m);
            exclusive_mins += 1;
        }
        for x in bad {
            for k in 0..v.len {
                let mut vals = v.start.clone();
                vals[k] = x;
                let from = s.logs().len();
                assert_eq!(
                    set_var(&mut s, v, &vals),
                    St::Discard,
                    "{}: `{}`[{k}] = {x} (min {:?}, max {:?}): {}",
                    label::<H>(fmu),
                    v.name,
                    v.min,
                    v.max,
                    s.log_text()
                );
                assert!(
                    s.names(from, &v.name),
                    "{}: no message names `{}`",
                    label::<H>(fmu),
                    v.name
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 0, "{}: no parameter declares min/max", fmu.name);
    // Each FMU has strictly positive parameters (gains, lengths, limits).
    assert!(exclusive_mins > 0, "{}: no exclusive min", fmu.name);
    s.init(0.0);
    for v in &params {
        let (st, got) = get_var(&mut s, v);
        assert_eq!(st, St::Ok);
        assert_eq!(
            got,
            v.start,
            "{}: `{}` changed by a refused set",
            label::<H>(fmu),
            v.name
        );
    }
}

// ------------------------------------------------- references and rules

/// One call with bad arguments made after a step: it must answer an
/// error with an error message (naming `what` when given), and reset must
/// lead back to a run identical to a fresh one.
fn refused_call<H: Host>(
    fmu: &Fmu,
    name: &str,
    what: Option<&str>,
    call: impl FnOnce(&mut H) -> St,
) {
    let sc = Scenario::new(fmu);
    let mut s = H::instantiate(fmu, "args");
    sc.run(&mut s, H, 1);
    let from = s.logs().len();
    let st = call(&mut s);
    assert_eq!(
        st,
        St::Error,
        "{}: {name}: {}",
        label::<H>(fmu),
        s.log_text()
    );
    assert!(
        s.logs_since(from).iter().any(|r| r.status == St::Error),
        "{}: {name}: refused without an error message",
        label::<H>(fmu)
    );
    if let Some(w) = what {
        assert!(
            s.names(from, w),
            "{}: {name}: no message names `{w}`: {:?}",
            label::<H>(fmu),
            s.logs_since(from)
        );
    }
    assert_eq!(s.reset(), St::Ok, "{}: reset after {name}", label::<H>(fmu));
    let mut fresh = H::instantiate(fmu, "fresh");
    assert_bit_identical(
        &sc.run(&mut s, H, 3),
        &sc.run(&mut fresh, H, 3),
        &format!("{}: after {name} and reset", label::<H>(fmu)),
    );
}

fn unknown_value_reference_is_an_error<H: Host>(fmu: &Fmu) {
    let bad = fmu.unknown_vr();
    let w = bad.to_string();
    let w = Some(w.as_str());
    // FMI 3.0 passes one value per element of the (unknown) variable: any
    // count is wrong, the reference is what must be named.
    let n = match H::VERSION {
        Version::Fmi2 => 1,
        Version::Fmi3 => 3,
    };
    refused_call::<H>(fmu, "get Float", w, |s| s.get_f64(&[bad], n).0);
    refused_call::<H>(fmu, "set Float", w, |s| s.set_f64(&[bad], &vec![0.0; n]));
    refused_call::<H>(fmu, "get Integer", w, |s| s.get_i32(&[bad], 1).0);
    // Model Exchange sets Integers in Event Mode, not Continuous-Time Mode.
    refused_call::<H>(fmu, "set Integer", w, |s| {
        if let Some(st) = s.event_mode() {
            assert_eq!(st, St::Ok);
        }
        s.set_i32(&[bad], &[0])
    });
    // A known reference beside an unknown one: still refused as a whole.
    let i = fmu.select("input", Ty::Float)[0].clone();
    let both = match H::VERSION {
        Version::Fmi2 => 2,
        Version::Fmi3 => i.len + 3,
    };
    refused_call::<H>(fmu, "set Float (good + unknown)", w, |s| {
        s.set_f64(&[i.vr, bad], &vec![0.0; both])
    });
}

/// Constants, calculated parameters and outputs cannot be set, before
/// initialization nor after steps (the per-variable conditions of the
/// state tables, [`may_set`]; on Model Exchange, a continuous-time state
/// can be set in Continuous-Time Mode, condition 5, and is left out
/// there).
fn set_on_constant_or_calculated_is_an_error<H: Host>(fmu: &Fmu) {
    let fixed_out: Vec<&Var> = fmu
        .vars
        .iter()
        .filter(|v| {
            v.variability == "constant"
                || v.causality == "calculatedParameter"
                || v.causality == "output"
        })
        .filter(|v| v.is_float() || v.is_int())
        .collect();
    assert!(!fixed_out.is_empty());
    let sc = Scenario::new(fmu);
    let mut checked = 0;
    for v in fixed_out {
        for phase in [Phase::Instantiated, stepping::<H>()] {
            if may_set(H::VERSION, phase, v) {
                assert!(v.is_state && phase == Phase::ContinuousTime, "{}", v.name);
                continue;
            }
            let mut s = H::instantiate(fmu, "const");
            if phase != Phase::Instantiated {
                sc.run(&mut s, H, 1);
            }
            let from = s.logs().len();
            assert_eq!(
                set_var(&mut s, v, &vec![0.0; v.len]),
                St::Error,
                "{}: set on {} `{}` in {phase:?}",
                label::<H>(fmu),
                v.causality,
                v.name
            );
            assert!(
                s.names(from, &v.name),
                "{}: no message names `{}`",
                label::<H>(fmu),
                v.name
            );
            checked += 1;
        }
    }
    assert!(checked > 0);
}

/// After initialization, fixed parameters cannot change; tunable ones can
/// where [`may_set`] says so (at a communication point, in Event Mode; not
/// in Continuous-Time Mode). On Model Exchange the rule is checked in both
/// Event Mode (right after initialization) and Continuous-Time Mode.
fn fixed_parameter_after_init_is_an_error<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut fixed = 0;
    let phases: &[Phase] = match H::KIND {
        Kind::CoSimulation => &[Phase::Stepping],
        Kind::ModelExchange => &[Phase::EventMode, Phase::ContinuousTime],
    };
    for v in params(fmu) {
        for &phase in phases {
            let mut s = H::instantiate(fmu, "fixed");
            if phase == Phase::EventMode {
                assert_eq!(s.enter_init(None, 0.0, None), St::Ok);
                sc.apply(&mut s, 0.0);
                assert_eq!(s.exit_init(), St::Ok, "{}", s.log_text());
            } else {
                sc.run(&mut s, H, 1);
            }
            let from = s.logs().len();
            let st = set_var(&mut s, v, &v.starts());
            if may_set(H::VERSION, phase, v) {
                assert_eq!(
                    st,
                    St::Ok,
                    "{}: `{}` ({}) in {phase:?}: {}",
                    label::<H>(fmu),
                    v.name,
                    v.variability,
                    s.log_text()
                );
            } else {
                fixed += usize::from(v.variability == "fixed");
                assert_eq!(
                    st,
                    St::Error,
                    "{}: `{}` ({}) set in {phase:?}",
                    label::<H>(fmu),
                    v.name,
                    v.variability
                );
                // FMI 2.0's 3_2 has no Integer set in Continuous-Time Mode:
                // the refusal is the state table's, naming the function.
                let what = if H::VERSION == Version::Fmi2
                    && phase == Phase::ContinuousTime
                    && v.is_int()
                {
                    format!("{}SetInteger", H::PREFIX)
                } else {
                    v.name.clone()
                };
                assert!(
                    s.names(from, &what),
                    "{}: no message names `{what}`: {:?}",
                    label::<H>(fmu),
                    s.logs_since(from)
                );
            }
        }
    }
    assert!(fixed > 0, "{}: no fixed parameter", fmu.name);
}

// -------------------------------------------------- impossible parameters

/// Each value within its bounds, the set impossible as a whole (principal
/// inertias breaking the triangle inequality): exit initialization answers
/// an error and says why; reset to the (valid) start values works.
fn plant_impossible_parameter_set_fails_exit_initialization<H: Host>(fmu: &Fmu) {
    let mut s = H::instantiate(fmu, "impossible");
    let izz = fmu
        .vars
        .iter()
        .find(|v| v.name == "Izz[1]" || v.name == "Izz")
        .expect("Izz")
        .starts()[0]
        .max(1e-3);
    // FMI 3.0 sets the arrays whole: each of the three sets is valid alone.
    for (n, x) in [("Ixx", 0.0), ("Iyy", 0.0), ("Izz", izz)] {
        assert_eq!(
            set_element(&mut s, fmu, n, 0, x),
            St::Ok,
            "`{n}[1]` = {x} is within bounds: {}",
            s.log_text()
        );
    }
    assert_eq!(s.enter_init(None, 0.0, None), St::Ok, "{}", s.log_text());
    let from = s.logs().len();
    assert_eq!(s.exit_init(), St::Error, "impossible set accepted");
    let why = s.logs_since(from).iter().any(|r| {
        r.status == St::Error && r.message.contains("Ixx[1]") && r.message.contains("triangle")
    });
    assert!(
        why,
        "the message must name the parameters and the rule: {}",
        s.log_text()
    );
    assert_eq!(s.reset(), St::Ok);
    s.init(0.0);
    let sc = Scenario::new(fmu);
    sc.apply(&mut s, 0.0);
    assert_eq!(s.step(0.0, H), St::Ok, "{}", s.log_text());
}

// ----------------------------------------------------------- bad doSteps

/// Co-Simulation: doStep with a step size that is not finite and > 0, or a
/// communication point other than the FMU's time, answers an error naming
/// the function, and the instance is then in the error state (FMI 2.0) /
/// Terminated (FMI 3.0): a correct doStep is refused too. The
/// communication point is compared with a tolerance: a master that
/// accumulates t += h and one that computes t = n h are both in step.
fn bad_do_step_arguments_are_errors<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let t = 2.0 * H;
    let do_step = format!("{}DoStep", H::PREFIX);
    let cases = [
        ("h = 0", t, 0.0),
        ("h < 0", t, -H),
        ("h = NaN", t, f64::NAN),
        ("h = inf", t, f64::INFINITY),
        ("t = NaN", f64::NAN, H),
        ("t ahead", t + 0.5, H),
        ("t behind", t - H, H),
    ];
    for (what, tc, h) in cases {
        let mut s = H::instantiate(fmu, "dostep");
        sc.run(&mut s, H, 2);
        sc.apply(&mut s, t);
        let from = s.logs().len();
        assert_eq!(
            s.step(tc, h),
            St::Error,
            "{}: doStep({tc}, {h}) [{what}]",
            label::<H>(fmu)
        );
        assert!(
            s.error_names(from, &do_step),
            "{}: [{what}] no error message naming {do_step}: {:?}",
            label::<H>(fmu),
            s.logs_since(from)
        );
        let from = s.logs().len();
        assert_eq!(
            s.step(t, H),
            St::Error,
            "{}: [{what}] a correct doStep after the error",
            label::<H>(fmu)
        );
        assert!(
            s.error_names(from, H::AFTER_ERROR),
            "{}: [{what}] not in {}: {:?}",
            label::<H>(fmu),
            H::AFTER_ERROR,
            s.logs_since(from)
        );
        assert_eq!(s.reset(), St::Ok);
    }
    let mut s = H::instantiate(fmu, "tol");
    s.init(0.0);
    let mut t = 0.0;
    for _ in 0..3 {
        sc.apply(&mut s, t);
        assert_eq!(s.step(t, 0.1), St::Ok, "{}", s.log_text());
        t += 0.1;
    }
    assert_ne!(t, 0.3);
    sc.apply(&mut s, 0.3);
    assert_eq!(
        s.step(0.3, 0.1),
        St::Ok,
        "t = 0.3 after three steps of 0.1: {}",
        s.log_text()
    );
}

// ----------------------------------------------------------------- reset

/// A Float parameter whose 5 % change (within its bounds) changes the
/// run: its vr and new values.
fn influential_parameter<H: Host>(fmu: &Fmu, sc: &Scenario, want: &[Vec<f64>]) -> (u32, Vec<f64>) {
    for v in fmu.select("parameter", Ty::Float) {
        if v.start.iter().all(|x| *x == 0.0) {
            continue;
        }
        let x: Vec<f64> = v.start.iter().map(|x| x * 1.05).collect();
        if x.iter()
            .any(|x| v.min.is_some_and(|m| *x <= m) || v.max.is_some_and(|m| *x > m))
        {
            continue;
        }
        let mut s = H::instantiate(fmu, "probe");
        if s.set_f64(&[v.vr], &x) != St::Ok || s.enter_init(None, 0.0, None) != St::Ok {
            continue;
        }
        sc.apply(&mut s, 0.0);
        if s.exit_init() != St::Ok || s.begin_steps() != St::Ok {
            continue;
        }
        if sc.run_from(&mut s, 0.0, H, want.len()) != want {
            return (v.vr, x);
        }
    }
    panic!("{}: no Float parameter changes the run", label::<H>(fmu));
}

/// A changed parameter, a run, reset: the run of a fresh instance, bit for
/// bit; again after terminate and reset.
fn reset_then_rerun_is_identical<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut fresh = H::instantiate(fmu, "fresh");
    let want = sc.run(&mut fresh, H, 50);
    let mut s = H::instantiate(fmu, "reset");
    let (vr, x) = influential_parameter::<H>(fmu, &sc, &want);
    assert_eq!(s.set_f64(&[vr], &x), St::Ok);
    let changed = sc.run(&mut s, H, 50);
    assert_ne!(changed, want, "the chosen parameter changes the run");
    assert_eq!(s.reset(), St::Ok);
    assert_bit_identical(
        &sc.run(&mut s, H, 50),
        &want,
        "after reset vs a fresh instance",
    );
    assert_eq!(s.terminate(), St::Ok);
    assert_eq!(s.reset(), St::Ok);
    assert_bit_identical(
        &sc.run(&mut s, H, 50),
        &want,
        "second reset, from terminated",
    );
}

// ------------------------------------------------------------- FMU state

fn restored_time<H: Host>(s: &mut H, t: f64) {
    if let Some((st, got)) = s.time() {
        assert_eq!((st, got), (St::Ok, t), "restored time");
    }
}

/// The FMU state at t = 20 h, 30 more steps, set back: the same 30 steps
/// again, bit for bit (in the same instance, and after it went on to
/// terminated); a get with an existing state updates it in place; freeing
/// sets the pointer to NULL, and freeing NULL is a no-op.
fn state_round_trip_is_bit_identical<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut a = H::instantiate(fmu, "rt");
    sc.run(&mut a, H, 20);
    let t = 20.0 * H;
    let (st, p) = a.get_fmu_state();
    assert_eq!(st, St::Ok, "{}", a.log_text());
    let first = sc.run_from(&mut a, t, H, 30);
    assert_eq!(a.set_fmu_state(p), St::Ok, "{}", a.log_text());
    restored_time(&mut a, t);
    assert_bit_identical(
        &sc.run_from(&mut a, t, H, 30),
        &first,
        "after set FMU state",
    );
    assert_eq!(a.terminate(), St::Ok);
    assert_eq!(
        a.set_fmu_state(p),
        St::Ok,
        "set FMU state from terminated: {}",
        a.log_text()
    );
    assert_bit_identical(
        &sc.run_from(&mut a, t, H, 30),
        &first,
        "set FMU state from terminated",
    );
    let before = p.0;
    let mut q = p;
    assert_eq!(a.get_fmu_state_into(&mut q), St::Ok);
    assert_eq!(
        q.0, before,
        "an existing FMU state is updated, not replaced"
    );
    assert_eq!(a.free_fmu_state(&mut q), St::Ok);
    assert!(q.is_null(), "free FMU state sets the pointer to NULL");
    let mut null = StatePtr(std::ptr::null_mut());
    assert_eq!(
        a.free_fmu_state(&mut null),
        St::Ok,
        "freeing a NULL state is a no-op"
    );
}

/// Serialized at t = 20 h in one instance, deserialized into a fresh one
/// (initialized, or never initialized): both continue bit-identically.
fn state_moves_between_instances_bit_identically<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut a = H::instantiate(fmu, "src");
    sc.run(&mut a, H, 20);
    let (st, mut p) = a.get_fmu_state();
    assert_eq!(st, St::Ok);
    let (st, bytes) = a.serialize(p);
    assert_eq!(st, St::Ok);
    assert_eq!(a.free_fmu_state(&mut p), St::Ok);
    let t = 20.0 * H;
    let cont_a = sc.run_from(&mut a, t, H, 30);
    for init in [true, false] {
        let mut b = H::instantiate(fmu, "dst");
        if init {
            b.init(0.0);
        }
        let (st, mut q) = b.deserialize(&bytes);
        assert_eq!(st, St::Ok, "{}", b.log_text());
        assert_eq!(b.set_fmu_state(q), St::Ok, "{}", b.log_text());
        assert_eq!(b.free_fmu_state(&mut q), St::Ok);
        restored_time(&mut b, t);
        let cont_b = sc.run_from(&mut b, t, H, 30);
        assert_bit_identical(
            &cont_a,
            &cont_b,
            &format!("deserialized state (init {init})"),
        );
    }
}

/// A state carries the parameters (2.1.8 / 2_2: everything needed to
/// continue): a parameter changed before the state was taken is back after
/// a restore into an instance with start values, and the run continues
/// like the original.
fn state_carries_parameters<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut fresh = H::instantiate(fmu, "default");
    let want = sc.run(&mut fresh, H, 50);
    let (vr, x) = influential_parameter::<H>(fmu, &sc, &want);
    let mut a = H::instantiate(fmu, "changed");
    assert_eq!(a.set_f64(&[vr], &x), St::Ok);
    sc.run(&mut a, H, 20);
    let (st, mut p) = a.get_fmu_state();
    assert_eq!(st, St::Ok);
    let (st, bytes) = a.serialize(p);
    assert_eq!(st, St::Ok);
    assert_eq!(a.free_fmu_state(&mut p), St::Ok);
    let t = 20.0 * H;
    let cont_a = sc.run_from(&mut a, t, H, 30);
    let mut b = H::instantiate(fmu, "restored");
    b.init(0.0);
    let (st, mut q) = b.deserialize(&bytes);
    assert_eq!(st, St::Ok);
    assert_eq!(b.set_fmu_state(q), St::Ok, "{}", b.log_text());
    assert_eq!(b.free_fmu_state(&mut q), St::Ok);
    let (st, got) = b.get_f64(&[vr], x.len());
    assert_eq!((st, got), (St::Ok, x.clone()), "the parameter came back");
    let cont_b = sc.run_from(&mut b, t, H, 30);
    assert_bit_identical(&cont_a, &cont_b, "continuation with the state's parameters");
}

/// The serialized state after 5 steps.
fn serialized<H: Host>(fmu: &Fmu) -> Vec<u8> {
    let sc = Scenario::new(fmu);
    let mut a = H::instantiate(fmu, "bytes");
    sc.run(&mut a, H, 5);
    let (st, mut p) = a.get_fmu_state();
    assert_eq!(st, St::Ok);
    let (st, bytes) = a.serialize(p);
    assert_eq!(st, St::Ok);
    a.free_fmu_state(&mut p);
    bytes
}

/// The C name of the deserialize function.
fn deserialize_name<H: Host>() -> &'static str {
    match H::VERSION {
        Version::Fmi2 => "fmi2DeSerializeFMUstate",
        Version::Fmi3 => "fmi3DeserializeFMUState",
    }
}

/// `bytes` are refused with an error, a message naming the deserialize
/// function and no state handed out; reset then works.
fn refused<H: Host>(fmu: &Fmu, bytes: &[u8], what: &str) {
    let sc = Scenario::new(fmu);
    let mut b = H::instantiate(fmu, "refuse");
    sc.run(&mut b, H, 1);
    let from = b.logs().len();
    let (st, p) = b.deserialize(bytes);
    assert_eq!(st, St::Error, "{}: {what} bytes accepted", label::<H>(fmu));
    assert!(
        p.is_null(),
        "{}: {what}: a state pointer was handed out",
        label::<H>(fmu)
    );
    assert!(
        b.error_names(from, deserialize_name::<H>()),
        "{}: {what}: refused without an error message naming {}: {:?}",
        label::<H>(fmu),
        deserialize_name::<H>(),
        b.logs_since(from)
    );
    assert_eq!(b.reset(), St::Ok);
}

fn bad_serialized_bytes_are_refused<H: Host>(fmu: &Fmu) {
    let good = serialized::<H>(fmu);
    assert!(good.len() > 16);
    refused::<H>(fmu, &[], "empty");
    refused::<H>(fmu, &good[..good.len() - 1], "truncated by one byte");
    refused::<H>(fmu, &good[..good.len() / 2], "truncated by half");
    let mut longer = good.clone();
    longer.push(0);
    refused::<H>(fmu, &longer, "one byte too long");
    for k in [0, 4, 8, good.len() / 3, good.len() / 2, good.len() - 1] {
        let mut c = good.clone();
        c[k] ^= 0x5a;
        refused::<H>(fmu, &c, &format!("corrupted at byte {k}"));
    }
    let noise: Vec<u8> = (0..good.len()).map(|i| (i * 7919 % 251) as u8).collect();
    refused::<H>(fmu, &noise, "noise");
}

/// Other FMUs' serialized states (the previous and the next FMU of the
/// list, as Co-Simulation of the same version) are refused.
fn foreign_serialized_bytes_are_refused<H: Host>(fmu: &Fmu) {
    let names = afsmc::fmus::NAMES;
    let k = names.iter().position(|n| *n == fmu.name).expect("listed");
    let n = names.len();
    for donor in [names[(k + n - 1) % n], names[(k + 1) % n]] {
        let bytes = match H::VERSION {
            Version::Fmi2 => serialized::<Fmi2Cs>(&Fmi2Cs::load(donor)),
            Version::Fmi3 => serialized::<Fmi3Cs>(&Fmi3Cs::load(donor)),
        };
        refused::<H>(fmu, &bytes, &format!("{donor}'s"));
    }
}

// ------------------------------------------------- independent instances

/// Two instances stepped in lockstep with different inputs and a
/// different parameter give what each gives alone; an error of one leaves
/// the other running.
fn two_instances_do_not_share_state<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut fresh = H::instantiate(fmu, "alone-a");
    let alone_a = sc.run(&mut fresh, H, 40);
    let (vr, x) = influential_parameter::<H>(fmu, &sc, &alone_a);
    let mut c = H::instantiate(fmu, "alone-b");
    assert_eq!(c.set_f64(&[vr], &x), St::Ok);
    let alone_b = sc.run(&mut c, 1.5 * H, 40);
    assert_ne!(alone_a, alone_b);
    let mut a = H::instantiate(fmu, "lock-a");
    let mut b = H::instantiate(fmu, "lock-b");
    assert_eq!(b.set_f64(&[vr], &x), St::Ok);
    for s in [&mut a, &mut b] {
        assert_eq!(s.enter_init(None, 0.0, None), St::Ok);
        sc.apply(s, 0.0);
        assert_eq!(s.exit_init(), St::Ok);
        assert_eq!(s.begin_steps(), St::Ok);
    }
    let (mut ra, mut rb) = (Vec::new(), Vec::new());
    for k in 0..40 {
        let (ta, tb) = (k as f64 * H, k as f64 * 1.5 * H);
        sc.apply(&mut a, ta);
        sc.apply(&mut b, tb);
        assert_eq!(a.step(ta, H), St::Ok);
        assert_eq!(b.step(tb, 1.5 * H), St::Ok);
        ra.push(sc.read(&mut a));
        rb.push(sc.read(&mut b));
    }
    assert_bit_identical(&ra, &alone_a, "instance A beside B");
    assert_bit_identical(&rb, &alone_b, "instance B beside A");
    // An error of A (an unknown value reference) leaves B stepping.
    assert_eq!(a.set_f64(&[fmu.unknown_vr()], &[0.0]), St::Error);
    sc.apply(&mut b, 40.0 * 1.5 * H);
    assert_eq!(
        b.step(40.0 * 1.5 * H, 1.5 * H),
        St::Ok,
        "B after A's error: {}",
        b.log_text()
    );
}

/// Eight instances stepping at once in eight threads give exactly what the
/// same eight runs give one after the other (no shared mutable state).
fn threads_match_sequential_runs<H: Host>(fmu: &Fmu) {
    let hs: Vec<f64> = (0..8).map(|k| H * (1.0 + k as f64 / 8.0)).collect();
    let sequential: Vec<_> = hs
        .iter()
        .map(|&h| {
            let mut s = H::instantiate(fmu, "seq");
            Scenario::new(fmu).run(&mut s, h, 200)
        })
        .collect();
    let barrier = Arc::new(Barrier::new(hs.len()));
    std::thread::scope(|scope| {
        let handles: Vec<_> = hs
            .iter()
            .map(|&h| {
                let barrier = Arc::clone(&barrier);
                scope.spawn(move || {
                    let sc = Scenario::new(fmu);
                    let mut s = H::instantiate(fmu, "par");
                    barrier.wait();
                    sc.run(&mut s, h, 200)
                })
            })
            .collect();
        for (k, hd) in handles.into_iter().enumerate() {
            let par = hd.join().expect("thread");
            assert_bit_identical(
                &par,
                &sequential[k],
                &format!("{} thread {k}", label::<H>(fmu)),
            );
        }
    });
}

// --------------------------------------------------------------- logging

/// `%` in what reaches the logger is passed as text (FMI 2.0's logger
/// formats like printf): an instance named with conversion specifiers has
/// readable messages (under that name in FMI 2.0, whose logger gets it),
/// and an undeclared category full of them comes back intact in the
/// refusal.
fn logging_is_percent_safe<H: Host>(fmu: &Fmu) {
    let mut o = Opts::new("pct%s%d%x#%%");
    o.name = format!("{}-{}", o.name, fmu.name);
    let mut s = H::instantiate_with(fmu, &o).expect("instantiate");
    assert_eq!(s.set_f64(&[fmu.unknown_vr()], &[0.0]), St::Error);
    assert_eq!(s.reset(), St::Ok);
    s.init(0.0);
    let vr = fmu.select("input", Ty::Float)[0].clone();
    assert_eq!(s.set_f64(&[vr.vr], &vec![f64::NAN; vr.len]), St::Discard);
    let logs = s.logs();
    assert!(
        logs.len() >= 2,
        "{}: messages not passed back for the instance {:?}",
        label::<H>(fmu),
        o.name
    );
    for r in &logs {
        assert!(
            !r.message.contains("(null)") && !r.message.is_empty(),
            "{}: garbled message {:?}",
            label::<H>(fmu),
            r.message
        );
    }
    let from = s.logs().len();
    assert_eq!(s.set_debug_logging(true, &["100%s%n"]), St::Error);
    assert!(
        s.names(from, "100%s%n"),
        "{}: {}",
        label::<H>(fmu),
        s.log_text()
    );
}

/// Debug logging is filtered by category: with loggingOn = false a refused
/// value is not logged; `logStatusDiscard` switches discard messages on
/// (passed with that category where the logger gets it), loggingOn = false
/// off again; an undeclared category is an error, logged (naming it) when
/// `logStatusError` is on.
fn debug_logging_is_filtered_by_category<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut o = Opts::new("filter");
    o.logging_on = false;
    let mut s = H::instantiate_with(fmu, &o).expect("instantiate");
    sc.run(&mut s, H, 1);
    let i = fmu.select("input", Ty::Float)[0].clone();
    let bad = vec![f64::NAN; i.len];
    let discards = |s: &H| s.logs().iter().filter(|r| r.status == St::Discard).count();
    assert_eq!(s.set_f64(&[i.vr], &bad), St::Discard);
    assert_eq!(
        discards(&s),
        0,
        "{}: discard logged with logging off",
        label::<H>(fmu)
    );
    assert_eq!(s.set_debug_logging(true, &["logStatusDiscard"]), St::Ok);
    assert_eq!(s.set_f64(&[i.vr], &bad), St::Discard);
    assert_eq!(
        discards(&s),
        1,
        "{}: logStatusDiscard on: {}",
        label::<H>(fmu),
        s.log_text()
    );
    assert!(
        s.logs().iter().all(|r| r
            .category
            .as_deref()
            .map_or(true, |c| c == "logStatusDiscard")),
        "{}: the category passed to the logger: {}",
        label::<H>(fmu),
        s.log_text()
    );
    assert_eq!(s.set_debug_logging(false, &[]), St::Ok);
    assert_eq!(s.set_f64(&[i.vr], &bad), St::Discard);
    assert_eq!(
        discards(&s),
        1,
        "{}: discard logged after logging off",
        label::<H>(fmu)
    );
    // "logger should only be called for log categories that were enabled":
    // errors are switched back on before provoking one.
    assert_eq!(s.set_debug_logging(true, &["logStatusError"]), St::Ok);
    let from = s.logs().len();
    assert_eq!(s.set_debug_logging(true, &["noSuchCategory"]), St::Error);
    assert!(
        s.error_names(from, "noSuchCategory"),
        "{}: {}",
        label::<H>(fmu),
        s.log_text()
    );
}

// ------------------------------------------------ the plant's step errors

/// Co-Simulation: an unstable but valid configuration (fixed-step RK4, one
/// substep, a 1 nH winding, 50 ms steps): the state stops being finite. The
/// step that finds it answers an error, no step ever answers OK with
/// non-finite outputs, the instance then refuses doStep (error state /
/// Terminated), and the standard's ways out work: set FMU state to a state
/// saved before, and reset.
fn plant_non_finite_state_ends_the_step_with_error<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut s = H::instantiate(fmu, "blowup");
    for (n, x) in [("integrator", 1), ("rk4_substeps", 1)] {
        assert_eq!(
            s.set_i32(&[fmu.vr(n)], &[x]),
            St::Ok,
            "{n}: {}",
            s.log_text()
        );
    }
    for k in 0..3 {
        assert_eq!(
            set_element(&mut s, fmu, "L", k, 1e-9),
            St::Ok,
            "{}",
            s.log_text()
        );
    }
    // FMI 3.0 sets L whole: all three elements at once.
    if let Some(v) = fmu.vars.iter().find(|v| v.name == "L" && v.len == 3) {
        assert_eq!(s.set_f64(&[v.vr], &[1e-9; 3]), St::Ok);
    }
    s.init(0.0);
    let (st, mut saved) = s.get_fmu_state();
    assert_eq!(st, St::Ok);
    let h = 0.05;
    let mut t = 0.0;
    let mut failed_at = None;
    for k in 0..400 {
        sc.apply(&mut s, t);
        let from = s.logs().len();
        match s.step(t, h) {
            St::Ok => {
                let out = sc.read(&mut s);
                assert!(
                    out.iter().all(|v| v.is_finite()),
                    "step {k} answered OK with outputs {out:?}"
                );
                t += h;
            }
            St::Error => {
                assert!(
                    s.logs_since(from).iter().any(|r| r.status == St::Error),
                    "no message says why step {k} failed"
                );
                failed_at = Some(k);
                break;
            }
            other => panic!("step {k}: {other:?}: {}", s.log_text()),
        }
    }
    let k = failed_at.expect("the configuration was expected to blow up within 400 steps");
    eprintln!(
        "{}: unstable configuration refused at step {k} (t = {t})",
        label::<H>(fmu)
    );
    assert_eq!(s.step(t, h), St::Error, "doStep after a failed step");
    assert_eq!(
        s.set_fmu_state(saved),
        St::Ok,
        "set FMU state after the failure"
    );
    assert_eq!(s.free_fmu_state(&mut saved), St::Ok);
    sc.apply(&mut s, 0.0);
    assert_eq!(
        s.step(0.0, H),
        St::Ok,
        "stepping again after set FMU state: {}",
        s.log_text()
    );
    assert_eq!(s.reset(), St::Ok);
    let mut fresh = H::instantiate(fmu, "fresh");
    let want = sc.run(&mut fresh, H, 5);
    assert_bit_identical(&sc.run(&mut s, H, 5), &want, "after reset");
}

/// Co-Simulation: every integrator code of the XML (1-5) lands on the same
/// trajectory (within its tolerance of a tight Dormand-Prince run); a code
/// beyond the XML's max is discarded.
fn plant_every_integrator_code_runs_the_same_physics<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let run = |code: i32, tol: f64| {
        let mut s = H::instantiate(fmu, &format!("integrator{code}"));
        assert_eq!(s.set_i32(&[fmu.vr("integrator")], &[code]), St::Ok);
        assert_eq!(s.set_i32(&[fmu.vr("rk4_substeps")], &[16]), St::Ok);
        for n in ["rtol", "atol"] {
            assert_eq!(s.set_f64(&[fmu.vr(n)], &[tol]), St::Ok);
        }
        sc.run(&mut s, H, 300)
    };
    let tight = run(2, 1e-12);
    for code in 1..=5 {
        let out = run(code, 1e-8);
        let worst = out
            .iter()
            .zip(&tight)
            .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
            .fold(0.0f64, f64::max);
        assert!(
            worst < 1e-5,
            "integrator {code}: outputs differ by {worst:e}"
        );
    }
    let mut s = H::instantiate(fmu, "integrator6");
    assert_eq!(s.set_i32(&[fmu.vr("integrator")], &[6]), St::Discard);
}

// ------------------------------------------- FMI 3.0: arrays, types, NULLs

/// The function's type must be the variable's (2_2: "fmi3Get{VariableType}
/// ... for variables of that type"; FMI 2.0's value references are per
/// type, so there is no such call there).
fn wrong_type_is_an_error<H: Fmi3Raw>(fmu: &Fmu) {
    let o = fmu.select("output", Ty::Float)[0].clone();
    let p = fmu.select("parameter", Ty::Int)[0].clone();
    let i = fmu.select("input", Ty::Float)[0].clone();
    let n = o.len;
    refused_call::<H>(fmu, "fmi3GetInt32 (Float64 output)", None, |s| {
        s.s3().get_i32(&[o.vr], n).0.into()
    });
    refused_call::<H>(fmu, "fmi3GetFloat32 (Float64 output)", None, |s| {
        s.s3().get_f32(&[o.vr], n).0.into()
    });
    refused_call::<H>(fmu, "fmi3GetInt64 (Float64 output)", None, |s| {
        s.s3().get_i64(&[o.vr], n).0.into()
    });
    refused_call::<H>(fmu, "fmi3GetBoolean (Float64 output)", None, |s| {
        s.s3().get_bool(&[o.vr], n).0.into()
    });
    refused_call::<H>(fmu, "fmi3GetString (Float64 output)", None, |s| {
        s.s3().get_string(&[o.vr], n).0.into()
    });
    refused_call::<H>(fmu, "fmi3GetBinary (Float64 output)", None, |s| {
        s.s3().get_binary(&[o.vr], n).into()
    });
    refused_call::<H>(fmu, "fmi3GetFloat64 (Int32 parameter)", None, |s| {
        s.get_f64(&[p.vr], p.len).0
    });
    refused_call::<H>(fmu, "fmi3SetFloat32 (Float64 input)", None, |s| {
        s.s3().set_f32(&[i.vr], &vec![0.0; i.len]).into()
    });
    refused_call::<H>(fmu, "fmi3SetInt32 (Float64 input)", None, |s| {
        s.set_i32(&[i.vr], &vec![0; i.len])
    });
}

/// nValues must equal the sum of the sizes of the variables (2_2).
fn wrong_n_values_is_an_error<H: Fmi3Raw>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let i = fmu.select("input", Ty::Float)[0].clone();
    let o = fmu.select("output", Ty::Float)[0].clone();
    assert_eq!((i.len, o.len), (3, 3), "{}: arrays of 3", fmu.name);
    for n in [0, 1, 2, 4, 6] {
        refused_call::<H>(
            fmu,
            &format!("fmi3GetFloat64 (nValues {n} for 3)"),
            None,
            |s| s.get_f64(&[o.vr], n).0,
        );
        refused_call::<H>(
            fmu,
            &format!("fmi3SetFloat64 (nValues {n} for 3)"),
            None,
            |s| s.set_f64(&[i.vr], &vec![0.1; n]),
        );
    }
    let all = sc.n_outputs;
    let outs = sc.outputs.clone();
    refused_call::<H>(fmu, "fmi3GetFloat64 (all outputs, one short)", None, |s| {
        s.get_f64(&outs, all - 1).0
    });
    refused_call::<H>(fmu, "fmi3GetFloat64 (all outputs, one more)", None, |s| {
        s.get_f64(&outs, all + 1).0
    });
    refused_call::<H>(fmu, "fmi3GetFloat64 (time, nValues 3)", None, |s| {
        s.get_f64(&[0], 3).0
    });
    let p = fmu.select("parameter", Ty::Int)[0].clone();
    refused_call::<H>(fmu, "fmi3GetInt32 (nValues one more)", None, |s| {
        s.get_i32(&[p.vr], p.len + 1).0
    });
}

/// NULL arrays with non-zero lengths, and NULL out-pointers, are refused
/// (not dereferenced); a zero-length call with NULL arrays is a no-op.
fn null_arrays_are_errors<H: Fmi3Raw>(fmu: &Fmu) {
    use fmi::fmi3::binding as b3;
    let o = fmu.select("output", Ty::Float)[0].clone();
    let i = fmu.select("input", Ty::Float)[0].clone();
    let p = fmu.select("parameter", Ty::Int)[0].vr;
    macro_rules! raw {
        ($s:ident . $f:ident ( $($arg:expr),* )) => {{
            let s3 = $s.s3();
            let (bd, inst) = (s3.binding(), s3.instance());
            // SAFETY: a live instance; the NULLs are the point of the test
            // (a conforming FMU checks them), every other pointer is live.
            St::from(fmu3_common::St::from(unsafe { bd.$f(inst $(, $arg)*) }))
        }};
    }
    let null_vr: *const u32 = std::ptr::null();
    refused_call::<H>(fmu, "fmi3GetFloat64 (NULL vrs)", None, |s| {
        let mut v = [0.0; 3];
        raw!(s.fmi3GetFloat64(null_vr, 1, v.as_mut_ptr(), 3))
    });
    refused_call::<H>(fmu, "fmi3GetFloat64 (NULL values)", None, |s| {
        raw!(s.fmi3GetFloat64([o.vr].as_ptr(), 1, std::ptr::null_mut(), 3))
    });
    refused_call::<H>(fmu, "fmi3SetFloat64 (NULL vrs)", None, |s| {
        raw!(s.fmi3SetFloat64(null_vr, 1, [0.0; 3].as_ptr(), 3))
    });
    refused_call::<H>(fmu, "fmi3SetFloat64 (NULL values)", None, |s| {
        raw!(s.fmi3SetFloat64([i.vr].as_ptr(), 1, std::ptr::null(), 3))
    });
    refused_call::<H>(fmu, "fmi3GetInt32 (NULL values)", None, |s| {
        raw!(s.fmi3GetInt32([p].as_ptr(), 1, std::ptr::null_mut(), 1))
    });
    refused_call::<H>(fmu, "fmi3GetFMUState (NULL)", None, |s| {
        raw!(s.fmi3GetFMUState(std::ptr::null_mut()))
    });
    refused_call::<H>(fmu, "fmi3SetFMUState (NULL)", None, |s| {
        raw!(s.fmi3SetFMUState(std::ptr::null_mut()))
    });
    refused_call::<H>(fmu, "fmi3DeserializeFMUState (NULL bytes)", None, |s| {
        let mut q: b3::fmi3FMUState = std::ptr::null_mut();
        raw!(s.fmi3DeserializeFMUState(std::ptr::null(), 16, &mut q))
    });
    refused_call::<H>(fmu, "fmi3DeserializeFMUState (NULL out)", None, |s| {
        raw!(s.fmi3DeserializeFMUState([0u8; 16].as_ptr(), 16, std::ptr::null_mut()))
    });
    refused_call::<H>(fmu, "fmi3SerializedFMUStateSize (NULL out)", None, |s| {
        let (st, mut q) = s.get_fmu_state();
        assert_eq!(st, St::Ok);
        let r = raw!(s.fmi3SerializedFMUStateSize(q.0, std::ptr::null_mut()));
        s.free_fmu_state(&mut q);
        r
    });
    refused_call::<H>(fmu, "fmi3SerializeFMUState (NULL buffer)", None, |s| {
        let (st, mut q) = s.get_fmu_state();
        assert_eq!(st, St::Ok);
        let (st, bytes) = s.serialize(q);
        assert_eq!(st, St::Ok);
        let r = raw!(s.fmi3SerializeFMUState(q.0, std::ptr::null_mut(), bytes.len()));
        s.free_fmu_state(&mut q);
        r
    });
    refused_call::<H>(fmu, "fmi3SerializeFMUState (buffer too small)", None, |s| {
        let (st, mut q) = s.get_fmu_state();
        assert_eq!(st, St::Ok);
        let (st, bytes) = s.serialize(q);
        assert_eq!(st, St::Ok);
        let n = bytes.len();
        let mut buf = vec![0u8; n - 1];
        let r = raw!(s.fmi3SerializeFMUState(q.0, buf.as_mut_ptr(), n - 1));
        s.free_fmu_state(&mut q);
        r
    });
    refused_call::<H>(fmu, "fmi3DoStep (NULL out-pointers)", None, |s| {
        raw!(s.fmi3DoStep(
            H,
            H,
            true,
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut()
        ))
    });
    let mut s = H::instantiate(fmu, "empty");
    let st = raw!(s.fmi3GetFloat64(null_vr, 0, std::ptr::null_mut(), 0));
    assert_eq!(
        st,
        St::Ok,
        "{}: empty get with NULL arrays: {}",
        fmu.name,
        s.log_text()
    );
    s.init(0.0);
}

/// The FMI 2.0 FMU's serialized state of the same model (same code, same
/// variables, another identity: GUID instead of instantiation token). The
/// standard promises nothing across versions; these FMUs accept it, and
/// that is what is checked: accepted by the FMI 3.0 Co-Simulation host,
/// then continued exactly as the FMI 2.0 Co-Simulation host continues
/// (same outputs, bit for bit), for every FMU.
#[test]
fn fmi2_serialized_state_of_the_same_model_is_accepted_and_continues_identically() {
    for &id in afsmc::fmus::NAMES {
        let (f2, f3) = (Fmi2Cs::load(id), Fmi3Cs::load(id));
        let (sc2, sc3) = (Scenario::new(&f2), Scenario::new(&f3));
        let mut a = Fmi2Cs::instantiate(&f2, "fmi2");
        sc2.run(&mut a, H, 5);
        let (st, mut p) = a.get_fmu_state();
        assert_eq!(st, St::Ok);
        let (st, bytes) = a.serialize(p);
        assert_eq!(st, St::Ok);
        a.free_fmu_state(&mut p);
        let want = sc2.run_from(&mut a, 5.0 * H, H, 10);
        let mut b = Fmi3Cs::instantiate(&f3, "from-fmi2");
        b.init(0.0);
        let (st, mut q) = b.deserialize(&bytes);
        assert_eq!(st, St::Ok, "{id}: FMI 2.0 bytes: {}", b.log_text());
        assert_eq!(b.set_fmu_state(q), St::Ok, "{id}: {}", b.log_text());
        assert_eq!(b.free_fmu_state(&mut q), St::Ok);
        let got = sc3.run_from(&mut b, 5.0 * H, H, 10);
        assert_bit_identical(
            &got,
            &want,
            &format!("{id}: FMI 2.0 state continued in FMI 3.0"),
        );
    }
}

// ------------------------------------------------- Model Exchange specifics

/// A Model Exchange instance run `n` steps: in Continuous-Time Mode at
/// `n h`.
fn me_at<H: MeHost>(fmu: &Fmu, prefix: &str, n: usize) -> H {
    let mut s = H::instantiate(fmu, prefix);
    Scenario::new(fmu).run(&mut s, H, n);
    s
}

fn continuous_states<H: MeHost>(s: &mut H) -> Vec<f64> {
    let mut x = vec![0.0; s.nx()];
    assert_eq!(s.get_continuous_states(&mut x), St::Ok, "{}", s.log_text());
    x
}

fn derivatives<H: MeHost>(s: &mut H) -> Vec<f64> {
    let mut dx = vec![0.0; s.nx()];
    assert_eq!(s.get_derivatives(&mut dx), St::Ok, "{}", s.log_text());
    dx
}

/// After a refused call: the error state (FMI 2.0; a call allowed only in
/// Continuous-Time Mode is refused naming it), the states as before the
/// call (getContinuousStates is allowed there, 3_2's 7), and reset leads
/// back to a fresh instance's run.
fn refused_then_fresh<H: MeHost>(fmu: &Fmu, s: &mut H, x_before: &[f64], what: &str) {
    let from = s.logs().len();
    assert_eq!(
        s.set_time(5.0 * H),
        St::Error,
        "{what}: not in {}",
        H::AFTER_ERROR
    );
    assert!(
        s.error_names(from, H::AFTER_ERROR),
        "{what}: {:?}",
        s.logs_since(from)
    );
    let x = continuous_states(s);
    assert_eq!(
        bits(&x),
        bits(x_before),
        "{what}: a refused call stored states"
    );
    assert_eq!(s.reset(), St::Ok);
    let sc = Scenario::new(fmu);
    let mut fresh = H::instantiate(fmu, "fresh");
    assert_bit_identical(
        &sc.run(s, H, 3),
        &sc.run(&mut fresh, H, 3),
        &format!("{what}: after reset"),
    );
}

/// setContinuousStates with a NaN or ±inf in any element, or with nx other
/// than the model's, is refused with an error naming the function (and the
/// state, or nx), and stores nothing.
fn set_continuous_states_refuses_nan_and_wrong_nx<H: MeHost>(fmu: &Fmu) {
    let f = format!("{}SetContinuousStates", H::PREFIX);
    let nx = fmu.state_names.len();
    assert!(nx > 0, "{}: no continuous states", fmu.name);
    for k in 0..nx {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut s = me_at::<H>(fmu, "nanx", 2);
            assert_eq!(s.nx(), nx);
            let x = continuous_states(&mut s);
            let mut y = x.clone();
            y[k] = bad;
            let from = s.logs().len();
            assert_eq!(s.set_continuous_states(&y), St::Error, "x[{k}] = {bad}");
            let name = &fmu.state_names[k];
            assert!(
                s.error_names(from, &f) && s.error_names(from, name),
                "x[{k}] = {bad}: no error naming {f} and `{name}`: {:?}",
                s.logs_since(from)
            );
            refused_then_fresh(fmu, &mut s, &x, &format!("x[{k}] = {bad}"));
        }
    }
    // The argument as each version's header names it.
    let arg = match H::VERSION {
        Version::Fmi2 => "nx",
        Version::Fmi3 => "nContinuousStates",
    };
    for n in [0, nx - 1, nx + 1] {
        let mut s = me_at::<H>(fmu, "nx", 2);
        let x = continuous_states(&mut s);
        let y: Vec<f64> = (0..n).map(|k| x.get(k).copied().unwrap_or(0.0)).collect();
        let from = s.logs().len();
        assert_eq!(s.set_continuous_states(&y), St::Error, "nx = {n}");
        assert!(
            s.error_names(from, &f) && s.error_names(from, arg),
            "nx = {n}: no error naming {f} and {arg}: {:?}",
            s.logs_since(from)
        );
        refused_then_fresh(fmu, &mut s, &x, &format!("nx = {n}"));
    }
}

/// 3_2: "simulation backward in time is only allowed over continuous time
/// intervals. As soon as an event occurred (fmi2EnterEventMode was called),
/// going back in time is forbidden", nor "over the previous
/// fmi2CompletedIntegratorStep" (FMI 3.0: the second last). Back within
/// the last step: allowed; back past the completed steps or the last
/// event: refused naming setTime; a time that is not finite: refused.
fn set_time_back_past_the_last_event_is_refused<H: MeHost>(fmu: &Fmu) {
    let f = format!("{}SetTime", H::PREFIX);
    let mut s = me_at::<H>(fmu, "back", 10);
    let t = 10.0 * H;
    assert_eq!(
        s.set_time(9.5 * H),
        St::Ok,
        "back within the step: {}",
        s.log_text()
    );
    assert_eq!(s.set_time(t), St::Ok);
    // Not back over the previous completed integrator step (FMI 2.0
    // 3_2, fmi2CompletedIntegratorStep; FMI 3.0 3_2, fmi3SetTime: "the
    // time at the second last call to fmi3CompletedIntegratorStep", 9 h
    // here; within the last step is allowed, as above).
    let mut b = me_at::<H>(fmu, "back2", 10);
    let x = continuous_states(&mut b);
    let from = b.logs().len();
    assert_eq!(
        b.set_time(5.0 * H),
        St::Error,
        "back past the completed steps"
    );
    assert!(
        b.error_names(from, &f),
        "no error naming {f}: {:?}",
        b.logs_since(from)
    );
    refused_then_fresh(fmu, &mut b, &x, "setTime back past the completed steps");
    assert_eq!(s.enter_event_mode(), St::Ok, "{}", s.log_text());
    assert_eq!(s.event_iteration(), St::Ok, "{}", s.log_text());
    assert_eq!(s.set_time(t), St::Ok, "at the event: {}", s.log_text());
    let x = continuous_states(&mut s);
    let from = s.logs().len();
    assert_eq!(s.set_time(5.0 * H), St::Error, "back past the event at {t}");
    assert!(
        s.error_names(from, &f),
        "no error naming {f}: {:?}",
        s.logs_since(from)
    );
    refused_then_fresh(fmu, &mut s, &x, "setTime back past the last event");
    for bad in [f64::NAN, f64::INFINITY] {
        let mut s = me_at::<H>(fmu, "nant", 2);
        let x = continuous_states(&mut s);
        let from = s.logs().len();
        assert_eq!(s.set_time(bad), St::Error, "setTime({bad})");
        assert!(
            s.error_names(from, &f),
            "setTime({bad}): {:?}",
            s.logs_since(from)
        );
        refused_then_fresh(fmu, &mut s, &x, &format!("setTime({bad})"));
    }
}

/// An FMU state taken in Continuous-Time Mode and restored into another
/// instance (initialized, or never initialized) gives the same states,
/// derivatives and event indicators bit for bit, the same derivatives at
/// another point, and the same run after.
fn continuous_time_state_restores_the_derivatives_bit_for_bit<H: MeHost>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut a = me_at::<H>(fmu, "ct-src", 20);
    let t = 20.0 * H;
    let (x_a, dx_a) = (continuous_states(&mut a), derivatives(&mut a));
    let mut z_a = vec![0.0; a.nz()];
    assert_eq!(a.get_event_indicators(&mut z_a), St::Ok);
    let (st, mut p) = a.get_fmu_state();
    assert_eq!(
        st,
        St::Ok,
        "get FMU state in Continuous-Time Mode: {}",
        a.log_text()
    );
    let (st, bytes) = a.serialize(p);
    assert_eq!(st, St::Ok);
    assert_eq!(a.free_fmu_state(&mut p), St::Ok);
    let y: Vec<f64> = x_a.iter().map(|x| x * (1.0 + 1e-3) + 1e-4).collect();
    let mut dy_a = vec![0.0; y.len()];
    assert_eq!(a.rhs(t + 0.5 * H, &y, &mut dy_a), St::Ok);
    assert_eq!(a.set_continuous_states(&x_a), St::Ok);
    let cont_a = sc.run_from(&mut a, t, H, 30);
    for init in [true, false] {
        let mut b = H::instantiate(fmu, "ct-dst");
        if init {
            b.init(0.0);
        }
        let (st, mut q) = b.deserialize(&bytes);
        assert_eq!(st, St::Ok, "{}", b.log_text());
        assert_eq!(b.set_fmu_state(q), St::Ok, "{}", b.log_text());
        assert_eq!(b.free_fmu_state(&mut q), St::Ok);
        let what = format!("restored (init {init})");
        assert_eq!(
            bits(&continuous_states(&mut b)),
            bits(&x_a),
            "{what}: states"
        );
        assert_eq!(
            bits(&derivatives(&mut b)),
            bits(&dx_a),
            "{what}: derivatives"
        );
        let mut z_b = vec![0.0; b.nz()];
        assert_eq!(b.get_event_indicators(&mut z_b), St::Ok);
        assert_eq!(bits(&z_b), bits(&z_a), "{what}: event indicators");
        let mut dy_b = vec![0.0; y.len()];
        assert_eq!(
            b.rhs(t + 0.5 * H, &y, &mut dy_b),
            St::Ok,
            "{}",
            b.log_text()
        );
        assert_eq!(
            bits(&dy_b),
            bits(&dy_a),
            "{what}: derivatives at another point"
        );
        assert_eq!(b.set_continuous_states(&x_a), St::Ok);
        assert_bit_identical(
            &sc.run_from(&mut b, t, H, 30),
            &cont_a,
            &format!("{what}: run"),
        );
    }
}

/// Refused with an error naming the deserialize or set-state function,
/// whichever refuses.
fn state_refused<H: Host>(fmu: &Fmu, bytes: &[u8], what: &str) {
    let mut s = H::instantiate(fmu, "other");
    s.init(0.0);
    let from = s.logs().len();
    let (st, mut p) = s.deserialize(bytes);
    let st = if st == St::Ok {
        let r = s.set_fmu_state(p);
        let _ = s.free_fmu_state(&mut p);
        r
    } else {
        st
    };
    assert_eq!(
        st,
        St::Error,
        "{}: {what} accepted: {}",
        label::<H>(fmu),
        s.log_text()
    );
    let named = s.error_names(from, deserialize_name::<H>())
        || s.error_names(from, &format!("{}SetFMU", H::PREFIX));
    assert!(
        named,
        "{}: {what}: {:?}",
        label::<H>(fmu),
        s.logs_since(from)
    );
}

/// A Model Exchange state (in Continuous-Time Mode) is not a Co-Simulation
/// state of the same model, nor the other way round.
fn states_of_the_other_interface_are_refused<H: MeHost>(fmu: &Fmu) {
    let me_bytes = serialized::<H>(fmu);
    match H::VERSION {
        Version::Fmi2 => {
            let cs = Fmi2Cs::load(&fmu.name);
            state_refused::<Fmi2Cs>(&cs, &me_bytes, "a Model Exchange state");
            state_refused::<H>(fmu, &serialized::<Fmi2Cs>(&cs), "a Co-Simulation state");
        }
        Version::Fmi3 => {
            let cs = Fmi3Cs::load(&fmu.name);
            state_refused::<Fmi3Cs>(&cs, &me_bytes, "a Model Exchange state");
            state_refused::<H>(fmu, &serialized::<Fmi3Cs>(&cs), "a Co-Simulation state");
        }
    }
}

/// Nominals: nx finite positive values, from Instantiated on in FMI 2.0
/// (3_2's table), from Initialization Mode on in FMI 3.0 (2_3 lists it
/// there, not in Instantiated).
/// Directional derivatives of the derivatives with respect to each state
/// (the Jacobian's columns, from the model's analytic tangent) against
/// central differences of getDerivatives, at a point in Continuous-Time
/// Mode.
fn nominals_and_directional_derivatives<H: MeHost>(fmu: &Fmu) {
    let nx = fmu.state_names.len();
    let mut s = H::instantiate(fmu, "nominals");
    let mut nom = vec![0.0; nx];
    if H::VERSION == Version::Fmi3 {
        assert_eq!(s.enter_init(None, 0.0, None), St::Ok);
    }
    assert_eq!(s.get_nominals(&mut nom), St::Ok, "{}", s.log_text());
    assert!(
        nom.iter().all(|n| n.is_finite() && *n > 0.0),
        "nominals {nom:?}"
    );
    let mut s = me_at::<H>(fmu, "jacobian", 50);
    assert_eq!(s.get_nominals(&mut nom), St::Ok, "{}", s.log_text());
    assert!(
        nom.iter().all(|n| n.is_finite() && *n > 0.0),
        "nominals {nom:?}"
    );
    let t = 50.0 * H;
    let x = continuous_states(&mut s);
    let mut worst = 0.0f64;
    for k in 0..nx {
        assert_eq!(s.rhs(t, &x, &mut vec![0.0; nx]), St::Ok);
        let mut col = vec![0.0; nx];
        let (vr, at, len) = fmu.state_element(k);
        let mut seed = vec![0.0; len];
        seed[at] = 1.0;
        assert_eq!(
            s.get_directional_derivative(&fmu.derivative_vrs, &[vr], &seed, &mut col),
            St::Ok,
            "{}",
            s.log_text()
        );
        let d = 1e-6 * nom[k];
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[k] += d;
        xm[k] -= d;
        let (mut fp, mut fm) = (vec![0.0; nx], vec![0.0; nx]);
        assert_eq!(s.rhs(t, &xp, &mut fp), St::Ok);
        assert_eq!(s.rhs(t, &xm, &mut fm), St::Ok);
        for i in 0..nx {
            let fd = (fp[i] - fm[i]) / (2.0 * d);
            // Scaled by the derivative's own magnitude over the state's
            // nominal: the size of a change the column can make.
            let scale = col[i].abs().max(fd.abs()).max(1e-3 / nom[k]);
            worst = worst.max((col[i] - fd).abs() / scale);
        }
    }
    eprintln!(
        "{}: Jacobian vs central differences, worst relative difference {worst:e}",
        label::<H>(fmu)
    );
    assert!(
        worst < 1e-5,
        "analytic Jacobian vs central differences: {worst:e}"
    );
}

// --------------------------------------------------------------- enrolment

/// The checks of every host.
macro_rules! common {
    ($h:ident, $fmus:tt) => {
        host_suite!($h, $fmus;
            non_finite_inputs_are_discarded,
            batch_with_a_bad_value_stores_nothing,
            parameters_outside_bounds_are_discarded,
            unknown_value_reference_is_an_error,
            set_on_constant_or_calculated_is_an_error,
            fixed_parameter_after_init_is_an_error,
            reset_then_rerun_is_identical,
            state_round_trip_is_bit_identical,
            state_moves_between_instances_bit_identically,
            state_carries_parameters,
            bad_serialized_bytes_are_refused,
            foreign_serialized_bytes_are_refused,
            two_instances_do_not_share_state,
            threads_match_sequential_runs,
            logging_is_percent_safe,
            debug_logging_is_filtered_by_category,
        );
    };
}

/// Every FMU of the one list on the Co-Simulation hosts, the FMUs of
/// [`ME_FMUS`] on the Model Exchange hosts.
macro_rules! suite {
    ($($fmu:ident),+) => {
        mod fmi2_cs {
            use super::*;
            common!(Fmi2Cs, [$($fmu),+]);
            host_suite!(Fmi2Cs, [$($fmu),+]; bad_do_step_arguments_are_errors);
            host_suite!(Fmi2Cs, [ArmPlant];
                plant_impossible_parameter_set_fails_exit_initialization,
                plant_non_finite_state_ends_the_step_with_error,
                plant_every_integrator_code_runs_the_same_physics);
        }
        mod fmi3_cs {
            use super::*;
            common!(Fmi3Cs, [$($fmu),+]);
            host_suite!(Fmi3Cs, [$($fmu),+];
                bad_do_step_arguments_are_errors,
                wrong_type_is_an_error,
                wrong_n_values_is_an_error,
                null_arrays_are_errors);
            host_suite!(Fmi3Cs, [ArmPlant];
                plant_impossible_parameter_set_fails_exit_initialization,
                plant_non_finite_state_ends_the_step_with_error,
                plant_every_integrator_code_runs_the_same_physics);
        }
        mod fmi2_me {
            use super::*;
            common!(Fmi2Me, [ArmPlant]);
            host_suite!(Fmi2Me, [ArmPlant];
                plant_impossible_parameter_set_fails_exit_initialization,
                set_continuous_states_refuses_nan_and_wrong_nx,
                set_time_back_past_the_last_event_is_refused,
                continuous_time_state_restores_the_derivatives_bit_for_bit,
                states_of_the_other_interface_are_refused,
                nominals_and_directional_derivatives);
        }
        mod fmi3_me {
            use super::*;
            common!(Fmi3Me, [ArmPlant]);
            host_suite!(Fmi3Me, [ArmPlant];
                wrong_type_is_an_error,
                wrong_n_values_is_an_error,
                plant_impossible_parameter_set_fails_exit_initialization,
                set_continuous_states_refuses_nan_and_wrong_nx,
                set_time_back_past_the_last_event_is_refused,
                continuous_time_state_restores_the_derivatives_bit_for_bit,
                states_of_the_other_interface_are_refused,
                nominals_and_directional_derivatives);
        }
    };
}
afsmc::fmus::for_each_fmu!(suite);

/// The Model Exchange hosts are enrolled for exactly the FMUs whose
/// archives declare `<ModelExchange>` ([`ME_FMUS`]), in both versions: an
/// FMU that gains the interface fails here until it is enrolled.
#[test]
fn model_exchange_hosts_cover_every_fmu_that_declares_it() {
    for &name in afsmc::fmus::NAMES {
        let f2 = Fmi2Cs::load(name);
        assert_eq!(
            f2.declares_me,
            ME_FMUS.contains(&name),
            "{name}: FMI 2.0 <ModelExchange> declared vs enrolled on fmi2_me"
        );
        assert_eq!(
            f2.declares_me,
            afsmc_fmus::with_model_exchange(name),
            "{name}"
        );
        let f3 = Fmi3Cs::load(name);
        assert_eq!(
            f3.declares_me,
            ME_FMUS.contains(&name),
            "{name}: FMI 3.0 <ModelExchange> declared vs enrolled on fmi3_me"
        );
    }
}
