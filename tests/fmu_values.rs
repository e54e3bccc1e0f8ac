//! Bad values, reset, FMU state and parallel instances, through the
//! packaged FMUs' C ABI (issue 4's list of bad values; FMI 2.0.5 sections
//! 2.1.3, 2.1.7, 2.1.8, 4.2.2).

mod fmu_common;

use std::sync::{Arc, Barrier};

use fmu_common::*;

const H: f64 = 1e-3;

fn names_variable(s: &Slave, from: usize, name: &str) -> bool {
    s.logs()[from..].iter().any(|r| r.message.contains(name))
}

fn real_inputs(fmu: &Fmu) -> Vec<&ScalarVariable> {
    fmu.select(Causality::Input, "Real")
}

// ------------------------------------------------------- non-finite inputs

/// NaN and ±inf on each Real input: fmi2Discard, a message naming the
/// input, the value not stored (the next step equals a twin's that never
/// saw the bad value), the instance goes on.
fn non_finite_inputs(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut a = fmu.instantiate("bad");
    let mut b = fmu.instantiate("twin");
    sc.run(&mut a, H, 2);
    sc.run(&mut b, H, 2);
    let t = 2.0 * H;
    sc.apply(&mut a, t);
    sc.apply(&mut b, t);
    for v in real_inputs(fmu) {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let from = a.logs().len();
            let st = a.set_real(&[v.valueReference], &[bad]);
            assert_eq!(
                st,
                St::Discard,
                "{}: set `{}` = {bad}: {}",
                fmu.name,
                v.name,
                a.log_text()
            );
            assert!(
                names_variable(&a, from, &v.name),
                "{}: no message names `{}`",
                fmu.name,
                v.name
            );
        }
    }
    assert_eq!(a.do_step(t, H), St::Ok, "{}", a.log_text());
    assert_eq!(b.do_step(t, H), St::Ok);
    assert_bit_identical(
        &[sc.read(&mut a)],
        &[sc.read(&mut b)],
        "after refused non-finite inputs",
    );
}

/// A call with one bad value among good ones changes nothing at all.
fn batch_with_bad_value(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let ins = real_inputs(fmu);
    assert!(ins.len() >= 2);
    let mut a = fmu.instantiate("batch");
    let mut b = fmu.instantiate("twin");
    sc.run(&mut a, H, 2);
    sc.run(&mut b, H, 2);
    let t = 2.0 * H;
    sc.apply(&mut a, t);
    sc.apply(&mut b, t);
    let cur = sc.input_values(t);
    let k = sc
        .inputs
        .iter()
        .position(|&vr| vr == ins[0].valueReference)
        .expect("input");
    let vrs = [ins[0].valueReference, ins[1].valueReference];
    assert_eq!(a.set_real(&vrs, &[cur[k] + 0.5, f64::NAN]), St::Discard);
    assert_eq!(a.do_step(t, H), St::Ok);
    assert_eq!(b.do_step(t, H), St::Ok);
    assert_bit_identical(
        &[sc.read(&mut a)],
        &[sc.read(&mut b)],
        "a refused batch must store nothing",
    );
}

// ------------------------------------------------------ min/max of params

/// Every parameter with a min or max: a value beyond it, and NaN, answer
/// fmi2Discard with a message naming it, and the start value stays. A
/// description that ends "; must be > m" (an exclusive min, which FMI 2.0
/// cannot declare) makes `m` itself such a value.
fn parameters_outside_bounds(fmu: &Fmu) {
    let mut s = fmu.instantiate("bounds");
    let params: Vec<&ScalarVariable> = fmu
        .vars()
        .filter(|v| v.causality == Causality::Parameter)
        .filter(|v| matches!(v.variableType.name(), "Real" | "Integer"))
        .collect();
    let mut checked = 0;
    let mut exclusive_mins = 0;
    for v in &params {
        let (min, max, _) = real_attrs(v);
        let is_int = v.variableType.name() == "Integer";
        let mut bad = Vec::new();
        if let Some(m) = max {
            bad.push(if is_int {
                m + 1.0
            } else {
                m + m.abs().max(1.0)
            });
        }
        if let Some(m) = min {
            bad.push(if is_int {
                m - 1.0
            } else {
                m - m.abs().max(1.0)
            });
        }
        if !is_int {
            bad.push(f64::NAN);
        }
        let exclusive = v
            .description
            .as_deref()
            .and_then(|d| d.rsplit_once("; must be > "))
            .map(|(_, m)| m.parse::<f64>().expect("exclusive min"));
        if let Some(m) = exclusive {
            assert_eq!(Some(m), min, "{}: `{}` says > {m}", fmu.name, v.name);
            bad.push(m);
            exclusive_mins += 1;
        }
        for x in bad {
            let from = s.logs().len();
            let st = if is_int {
                s.set_integer(&[v.valueReference], &[x as i32])
            } else {
                s.set_real(&[v.valueReference], &[x])
            };
            assert_eq!(
                st,
                St::Discard,
                "{}: `{}` = {x} (min {min:?}, max {max:?})",
                fmu.name,
                v.name
            );
            assert!(
                names_variable(&s, from, &v.name),
                "{}: no message names `{}`",
                fmu.name,
                v.name
            );
            checked += 1;
        }
    }
    assert!(checked > 0, "{}: no parameter declares min/max", fmu.name);
    // Each FMU has strictly positive parameters (gains, lengths, limits).
    assert!(exclusive_mins > 0, "{}: no exclusive min", fmu.name);
    s.init(0.0);
    for v in &params {
        let (_, _, start) = real_attrs(v);
        let got = if v.variableType.name() == "Integer" {
            let (st, x) = s.get_integer(&[v.valueReference]);
            assert_eq!(st, St::Ok);
            x[0] as f64
        } else {
            let (st, x) = s.get_real(&[v.valueReference]);
            assert_eq!(st, St::Ok);
            x[0]
        };
        assert_eq!(
            Some(got),
            start,
            "{}: `{}` changed by a refused set",
            fmu.name,
            v.name
        );
    }
}

// ---------------------------------------------- references and variability

fn unknown_value_reference(fmu: &Fmu) {
    let bad = fmu.unknown_vr();
    type Probe = fn(&mut Slave, u32) -> St;
    let probes: [(&str, Probe); 4] = [
        ("fmi2GetReal", |s, vr| s.get_real(&[vr]).0),
        ("fmi2SetReal", |s, vr| s.set_real(&[vr], &[0.0])),
        ("fmi2GetInteger", |s, vr| s.get_integer(&[vr]).0),
        ("fmi2SetInteger", |s, vr| s.set_integer(&[vr], &[0])),
    ];
    for (name, probe) in probes {
        let sc = Scenario::new(fmu);
        let mut s = fmu.instantiate("vr");
        sc.run(&mut s, H, 1);
        let from = s.logs().len();
        assert_eq!(
            probe(&mut s, bad),
            St::Error,
            "{}: {name} of unknown reference {bad}",
            fmu.name
        );
        assert!(
            names_variable(&s, from, &bad.to_string()),
            "{}: {name}: no message names reference {bad}: {}",
            fmu.name,
            s.log_text()
        );
        assert_eq!(s.reset(), St::Ok);
    }
}

fn set_constant_or_calculated(fmu: &Fmu) {
    let fixed_out: Vec<&ScalarVariable> = fmu
        .vars()
        .filter(|v| {
            v.variability == Variability::Constant
                || v.causality == Causality::CalculatedParameter
                || v.causality == Causality::Output
        })
        .filter(|v| matches!(v.variableType.name(), "Real" | "Integer"))
        .collect();
    assert!(!fixed_out.is_empty());
    for v in fixed_out {
        for state in ["instantiated", "stepComplete"] {
            let sc = Scenario::new(fmu);
            let mut s = fmu.instantiate("const");
            if state == "stepComplete" {
                sc.run(&mut s, H, 1);
            }
            let from = s.logs().len();
            let st = match v.variableType.name() {
                "Integer" => s.set_integer(&[v.valueReference], &[0]),
                _ => s.set_real(&[v.valueReference], &[0.0]),
            };
            assert_eq!(
                st,
                St::Error,
                "{}: set on {:?} `{}` in {state}",
                fmu.name,
                v.causality,
                v.name
            );
            assert!(
                names_variable(&s, from, &v.name),
                "{}: no message names `{}`",
                fmu.name,
                v.name
            );
        }
    }
}

/// Fixed parameters cannot change after initialization (condition 6 of
/// 4.2.4); tunable ones can.
fn parameters_after_init(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let params: Vec<&ScalarVariable> = fmu
        .vars()
        .filter(|v| v.causality == Causality::Parameter)
        .filter(|v| matches!(v.variableType.name(), "Real" | "Integer"))
        .collect();
    let mut fixed = 0;
    for v in params {
        let mut s = fmu.instantiate("fixed");
        sc.run(&mut s, H, 1);
        let start = real_attrs(v).2.expect("parameter start");
        let from = s.logs().len();
        let st = match v.variableType.name() {
            "Integer" => s.set_integer(&[v.valueReference], &[start as i32]),
            _ => s.set_real(&[v.valueReference], &[start]),
        };
        if v.variability == Variability::Fixed {
            fixed += 1;
            assert_eq!(
                st,
                St::Error,
                "{}: fixed `{}` set after initialization",
                fmu.name,
                v.name
            );
            assert!(
                names_variable(&s, from, &v.name),
                "{}: no message names `{}`",
                fmu.name,
                v.name
            );
        } else {
            assert_eq!(
                st,
                St::Ok,
                "{}: tunable `{}` at a communication point",
                fmu.name,
                v.name
            );
        }
    }
    assert!(fixed > 0, "{}: no fixed parameter", fmu.name);
}

// -------------------------------------------------- impossible parameters

/// Each value within its bounds, the set impossible as a whole (principal
/// inertias breaking the triangle inequality): fmi2ExitInitializationMode
/// answers fmi2Error and says why.
#[test]
fn plant_impossible_parameter_set_fails_exit_initialization() {
    let fmu = Fmu::load("ArmPlant");
    let mut s = fmu.instantiate("impossible");
    let izz = real_attrs(fmu.var("Izz[1]")).2.expect("start").max(1e-3);
    for (n, x) in [("Ixx[1]", 0.0), ("Iyy[1]", 0.0), ("Izz[1]", izz)] {
        assert_eq!(
            s.set_real(&[fmu.vr(n)], &[x]),
            St::Ok,
            "`{n}` = {x} is within bounds: {}",
            s.log_text()
        );
    }
    assert_eq!(s.setup_experiment(None, 0.0, None), St::Ok);
    assert_eq!(s.enter_init(), St::Ok, "{}", s.log_text());
    let from = s.logs().len();
    assert_eq!(s.exit_init(), St::Error, "impossible set accepted");
    let why = s.logs()[from..].iter().any(|r| {
        r.level == log::Level::Error
            && r.message.contains("Ixx[1]")
            && r.message.contains("triangle")
    });
    assert!(
        why,
        "the message must name the parameters and the rule: {}",
        s.log_text()
    );
    // The standard's way out: reset to the (valid) start values.
    assert_eq!(s.reset(), St::Ok);
    s.init(0.0);
    assert_eq!(s.do_step(0.0, H), St::Ok);
}

// ----------------------------------------------------------- bad doSteps

fn bad_do_steps(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let t = 2.0 * H;
    let cases = [
        ("h = 0", t, 0.0),
        ("h < 0", t, -H),
        ("h = NaN", t, f64::NAN),
        ("t = NaN", f64::NAN, H),
        ("t ahead", t + 0.5, H),
        ("t behind", t - H, H),
    ];
    for (what, tc, h) in cases {
        let mut s = fmu.instantiate("dostep");
        sc.run(&mut s, H, 2);
        sc.apply(&mut s, t);
        let from = s.logs().len();
        assert_eq!(
            s.do_step(tc, h),
            St::Error,
            "{}: doStep({tc}, {h}) [{what}]",
            fmu.name
        );
        assert!(
            s.logs()[from..]
                .iter()
                .any(|r| r.level == log::Level::Error),
            "{}: [{what}] no error message",
            fmu.name
        );
    }
    // The communication point is compared with a tolerance: a master that
    // accumulates t += h (0.1 + 0.1 + 0.1 = 0.30000000000000004) and one
    // that computes t = n h (0.3) are both in step.
    let mut s = fmu.instantiate("tol");
    s.init(0.0);
    let mut t = 0.0;
    for _ in 0..3 {
        sc.apply(&mut s, t);
        assert_eq!(s.do_step(t, 0.1), St::Ok, "{}", s.log_text());
        t += 0.1;
    }
    assert_ne!(t, 0.3);
    sc.apply(&mut s, 0.3);
    assert_eq!(
        s.do_step(0.3, 0.1),
        St::Ok,
        "t = 0.3 after three steps of 0.1: {}",
        s.log_text()
    );
}

// ----------------------------------------------------------------- reset

fn reset_reruns_identically(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut fresh = fmu.instantiate("fresh");
    let want = sc.run(&mut fresh, H, 50);
    let mut s = fmu.instantiate("reset");
    // Change a parameter that matters, run, reset: back to the start values.
    let (vr, x) = influential_parameter(fmu, &sc, &want);
    assert_eq!(s.set_real(&[vr], &[x]), St::Ok);
    let changed = sc.run(&mut s, H, 50);
    assert_ne!(changed, want, "the chosen parameter changes the run");
    assert_eq!(s.reset(), St::Ok);
    let first = sc.run(&mut s, H, 50);
    assert_bit_identical(&first, &want, "after fmi2Reset vs a fresh instance");
    assert_eq!(s.terminate(), St::Ok);
    assert_eq!(s.reset(), St::Ok);
    let second = sc.run(&mut s, H, 50);
    assert_bit_identical(&second, &want, "second reset");
}

/// A Real parameter whose 5 % change (within its bounds) changes the run.
fn influential_parameter(fmu: &Fmu, sc: &Scenario, want: &[Vec<f64>]) -> (u32, f64) {
    for v in fmu.select(Causality::Parameter, "Real") {
        let (min, max, start) = real_attrs(v);
        let Some(x0) = start.filter(|x| *x != 0.0) else {
            continue;
        };
        let x = x0 * 1.05;
        if min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
            continue;
        }
        let mut s = fmu.instantiate("probe");
        if s.set_real(&[v.valueReference], &[x]) != St::Ok {
            continue;
        }
        if s.setup_experiment(None, 0.0, None) != St::Ok || s.enter_init() != St::Ok {
            continue;
        }
        sc.apply(&mut s, 0.0);
        if s.exit_init() != St::Ok {
            continue;
        }
        if sc.run_from(&mut s, 0.0, H, want.len()) != want {
            return (v.valueReference, x);
        }
    }
    panic!("{}: no Real parameter changes the run", fmu.name);
}

// ------------------------------------------------------------- FMU state

/// Serialized at t = 20 h in one instance, deserialized into a fresh one:
/// both continue bit-identically.
fn state_moves_between_instances(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut a = fmu.instantiate("src");
    sc.run(&mut a, H, 20);
    let (st, mut p) = a.get_fmu_state();
    assert_eq!(st, St::Ok);
    let (st, bytes) = a.serialize(p);
    assert_eq!(st, St::Ok);
    assert_eq!(a.free_fmu_state(&mut p), St::Ok);
    let t = 20.0 * H;
    let cont_a = sc.run_from(&mut a, t, H, 30);

    let mut b = fmu.instantiate("dst");
    b.init(0.0);
    let (st, mut q) = b.deserialize(&bytes);
    assert_eq!(st, St::Ok, "{}", b.log_text());
    assert_eq!(b.set_fmu_state(q), St::Ok, "{}", b.log_text());
    assert_eq!(b.free_fmu_state(&mut q), St::Ok);
    let (st, tb) = b.get_real_status(fmi::fmi2::binding::fmi2StatusKind_fmi2LastSuccessfulTime);
    assert_eq!((st, tb), (St::Ok, t), "restored time");
    let cont_b = sc.run_from(&mut b, t, H, 30);
    assert_bit_identical(&cont_a, &cont_b, "continuation of a deserialized state");

    // Into an instance that was never initialized: still the same run.
    let mut c = fmu.instantiate("dst-inst");
    let (st, mut q) = c.deserialize(&bytes);
    assert_eq!(st, St::Ok);
    assert_eq!(c.set_fmu_state(q), St::Ok, "{}", c.log_text());
    assert_eq!(c.free_fmu_state(&mut q), St::Ok);
    let cont_c = sc.run_from(&mut c, t, H, 30);
    assert_bit_identical(&cont_a, &cont_c, "state set into an instantiated instance");
}

fn serialized(fmu: &Fmu) -> Vec<u8> {
    let sc = Scenario::new(fmu);
    let mut a = fmu.instantiate("bytes");
    sc.run(&mut a, H, 5);
    let (st, mut p) = a.get_fmu_state();
    assert_eq!(st, St::Ok);
    let (st, bytes) = a.serialize(p);
    assert_eq!(st, St::Ok);
    a.free_fmu_state(&mut p);
    bytes
}

fn refused(fmu: &Fmu, bytes: &[u8], what: &str) {
    let sc = Scenario::new(fmu);
    let mut b = fmu.instantiate("refuse");
    sc.run(&mut b, H, 1);
    let from = b.logs().len();
    let (st, p) = b.deserialize(bytes);
    assert_eq!(st, St::Error, "{}: {what} bytes accepted", fmu.name);
    assert!(
        p.0.is_null(),
        "{}: {what}: a state pointer was handed out",
        fmu.name
    );
    assert!(
        b.logs()[from..]
            .iter()
            .any(|r| r.level == log::Level::Error),
        "{}: {what}: refused without a message",
        fmu.name
    );
    assert_eq!(b.reset(), St::Ok);
}

fn bad_serialized_bytes(fmu: &Fmu) {
    let good = serialized(fmu);
    assert!(good.len() > 16);
    refused(fmu, &[], "empty");
    refused(fmu, &good[..good.len() - 1], "truncated by one byte");
    refused(fmu, &good[..good.len() / 2], "truncated by half");
    let mut longer = good.clone();
    longer.push(0);
    refused(fmu, &longer, "one byte too long");
    for k in [0, 4, good.len() / 2, good.len() - 1] {
        let mut c = good.clone();
        c[k] ^= 0x5a;
        refused(fmu, &c, &format!("corrupted at byte {k}"));
    }
    let noise: Vec<u8> = (0..good.len()).map(|i| (i * 7919 % 251) as u8).collect();
    refused(fmu, &noise, "noise");
}

#[test]
fn foreign_serialized_bytes_are_refused() {
    let plant = Fmu::load("ArmPlant");
    let ctrl = Fmu::load("AfsmcController");
    let torque = Fmu::load("TorqueAfsmcController");
    refused(&plant, &serialized(&ctrl), "AfsmcController's");
    refused(&ctrl, &serialized(&plant), "ArmPlant's");
    refused(&ctrl, &serialized(&torque), "TorqueAfsmcController's");
    refused(&torque, &serialized(&ctrl), "AfsmcController's");
}

// -------------------------------------------------------------- threads

/// Eight instances stepping at once in eight threads give exactly what the
/// same eight runs give one after the other (no shared mutable state).
fn threads_match_sequential(fmu: Fmu) {
    let fmu = Arc::new(fmu);
    let hs: Vec<f64> = (0..8).map(|k| H * (1.0 + k as f64 / 8.0)).collect();
    let sequential: Vec<_> = hs
        .iter()
        .map(|&h| {
            let mut s = fmu.instantiate("seq");
            Scenario::new(&fmu).run(&mut s, h, 200)
        })
        .collect();
    let barrier = Arc::new(Barrier::new(hs.len()));
    let handles: Vec<_> = hs
        .iter()
        .map(|&h| {
            let (fmu, barrier) = (Arc::clone(&fmu), Arc::clone(&barrier));
            std::thread::spawn(move || {
                let sc = Scenario::new(&fmu);
                let mut s = fmu.instantiate("par");
                barrier.wait();
                sc.run(&mut s, h, 200)
            })
        })
        .collect();
    for (k, hd) in handles.into_iter().enumerate() {
        let par = hd.join().expect("thread");
        assert_bit_identical(&par, &sequential[k], &format!("{} thread {k}", fmu.name));
    }
}

macro_rules! value_tests {
    ($($fmu:ident),+ $(,)?) => { $(
        #[allow(non_snake_case)]
        mod $fmu {
            use super::*;
            #[test] fn non_finite_inputs_are_discarded() { non_finite_inputs(&Fmu::load(stringify!($fmu))); }
            #[test] fn batch_with_a_bad_value_stores_nothing() { batch_with_bad_value(&Fmu::load(stringify!($fmu))); }
            #[test] fn parameters_outside_bounds_are_discarded() { parameters_outside_bounds(&Fmu::load(stringify!($fmu))); }
            #[test] fn unknown_value_reference_is_an_error() { unknown_value_reference(&Fmu::load(stringify!($fmu))); }
            #[test] fn set_on_constant_or_calculated_is_an_error() { set_constant_or_calculated(&Fmu::load(stringify!($fmu))); }
            #[test] fn fixed_parameter_after_init_is_an_error() { parameters_after_init(&Fmu::load(stringify!($fmu))); }
            #[test] fn bad_do_step_arguments_are_errors() { bad_do_steps(&Fmu::load(stringify!($fmu))); }
            #[test] fn reset_then_rerun_is_identical() { reset_reruns_identically(&Fmu::load(stringify!($fmu))); }
            #[test] fn state_moves_between_instances_bit_identically() { state_moves_between_instances(&Fmu::load(stringify!($fmu))); }
            #[test] fn state_carries_parameters() { super::state_carries_parameters(&Fmu::load(stringify!($fmu))); }
            #[test] fn bad_serialized_bytes_are_refused() { bad_serialized_bytes(&Fmu::load(stringify!($fmu))); }
            #[test] fn threads_match_sequential_runs() { threads_match_sequential(Fmu::load(stringify!($fmu))); }
            #[test] fn logging_is_percent_safe() { percent_safe_logging(&Fmu::load(stringify!($fmu))); }
            #[test] fn debug_logging_is_filtered_by_category() { debug_logging_filters(&Fmu::load(stringify!($fmu))); }
        }
    )+ };
}

afsmc::fmus::for_each_fmu!(value_tests);

// ------------------------------------------------------ a state blowing up

/// An unstable but valid configuration (fixed-step RK4, one substep, a
/// 1 nH winding, 50 ms steps): the state stops being finite. The step that
/// finds it answers fmi2Error, no step ever answers fmi2OK with non-finite
/// outputs, the instance then refuses doStep (error state, 2.1.3), and the
/// standard's ways out work: fmi2SetFMUstate to a state saved before, and
/// fmi2Reset.
#[test]
fn plant_non_finite_state_ends_the_step_with_error() {
    let fmu = Fmu::load("ArmPlant");
    let sc = Scenario::new(&fmu);
    let mut s = fmu.instantiate("blowup");
    for (n, x) in [("integrator", 1), ("rk4_substeps", 1)] {
        assert_eq!(
            s.set_integer(&[fmu.vr(n)], &[x]),
            St::Ok,
            "{n}: {}",
            s.log_text()
        );
    }
    for i in 1..=3 {
        assert_eq!(s.set_real(&[fmu.vr(&format!("L[{i}]"))], &[1e-9]), St::Ok);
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
        match s.do_step(t, h) {
            St::Ok => {
                let out = sc.read(&mut s);
                assert!(
                    out.iter().all(|v| v.is_finite()),
                    "step {k} answered fmi2OK with outputs {out:?}"
                );
                t += h;
            }
            St::Error => {
                assert!(
                    s.logs()[from..]
                        .iter()
                        .any(|r| r.level == log::Level::Error),
                    "no message says why step {k} failed"
                );
                failed_at = Some(k);
                break;
            }
            other => panic!("step {k}: {other:?}: {}", s.log_text()),
        }
    }
    let k = failed_at.expect("the configuration was expected to blow up within 400 steps");
    eprintln!("ArmPlant: unstable configuration refused at step {k} (t = {t})");
    assert_eq!(
        s.do_step(t, h),
        St::Error,
        "doStep after a failed step (error state)"
    );
    assert_eq!(
        s.set_fmu_state(saved),
        St::Ok,
        "fmi2SetFMUstate out of the error state"
    );
    assert_eq!(s.free_fmu_state(&mut saved), St::Ok);
    sc.apply(&mut s, 0.0);
    assert_eq!(
        s.do_step(0.0, H),
        St::Ok,
        "stepping again after fmi2SetFMUstate: {}",
        s.log_text()
    );
    assert_eq!(s.reset(), St::Ok);
    let mut fresh = fmu.instantiate("fresh");
    let want = sc.run(&mut fresh, H, 5);
    assert_bit_identical(&sc.run(&mut s, H, 5), &want, "after fmi2Reset");
}

/// Every integrator code of the XML (1-5) runs through the packaged
/// ArmPlant and lands on the same trajectory (within its tolerance of a
/// tight Dormand-Prince run); a code beyond the XML's max is discarded.
#[test]
fn plant_every_integrator_code_runs_the_same_physics() {
    let fmu = Fmu::load("ArmPlant");
    let sc = Scenario::new(&fmu);
    let run = |code: i32, tol: f64| {
        let mut s = fmu.instantiate(&format!("integrator{code}"));
        assert_eq!(s.set_integer(&[fmu.vr("integrator")], &[code]), St::Ok);
        assert_eq!(s.set_integer(&[fmu.vr("rk4_substeps")], &[16]), St::Ok);
        for n in ["rtol", "atol"] {
            assert_eq!(s.set_real(&[fmu.vr(n)], &[tol]), St::Ok);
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
    let mut s = fmu.instantiate("integrator6");
    assert_eq!(s.set_integer(&[fmu.vr("integrator")], &[6]), St::Discard);
}

// --------------------------------------------------------------- logging

/// Messages are safe for `%` and `#` in what the FMU passes through (the
/// master's logger formats like printf): an instance name full of
/// conversion specifiers comes back intact and every message is readable.
fn percent_safe_logging(fmu: &Fmu) {
    let mut o = Options::new(fmu, "pct%s%d%x#%%");
    o.name = format!("{}-{}", o.name, fmu.name);
    let mut s = fmu.instantiate_with(&o).expect("instantiate");
    let vr = fmu.select(Causality::Input, "Real")[0].valueReference;
    assert_eq!(s.set_real(&[fmu.unknown_vr()], &[0.0]), St::Error);
    assert_eq!(s.reset(), St::Ok);
    s.init(0.0);
    assert_eq!(s.set_real(&[vr], &[f64::NAN]), St::Discard);
    let logs = logs_of(&o.name);
    assert!(
        logs.len() >= 2,
        "{}: messages not passed back under the instance name {:?}",
        fmu.name,
        o.name
    );
    for r in &logs {
        assert!(
            !r.message.contains("(null)"),
            "{}: garbled message {:?}",
            fmu.name,
            r.message
        );
        assert!(!r.message.is_empty());
    }
}

/// Debug logging is filtered by category (2.1.5): with loggingOn = false
/// a refused value (fmi2Discard) is not logged; `fmi2SetDebugLogging`
/// with `logStatusDiscard` switches discard messages on, with
/// loggingOn = false (all categories) off again; an undeclared category is
/// an error, logged when `logStatusError` is on.
fn debug_logging_filters(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut o = Options::new(fmu, "filter");
    o.logging_on = false;
    let mut s = fmu.instantiate_with(&o).expect("instantiate");
    sc.run(&mut s, H, 1);
    let vr = sc.inputs[0];
    let discards = |s: &Slave| {
        s.logs()
            .iter()
            .filter(|r| r.level == log::Level::Trace)
            .count()
    };
    let errors = |s: &Slave| {
        s.logs()
            .iter()
            .filter(|r| r.level == log::Level::Error)
            .count()
    };

    assert_eq!(s.set_real(&[vr], &[f64::NAN]), St::Discard);
    assert_eq!(
        discards(&s),
        0,
        "{}: discard logged with logging off",
        fmu.name
    );

    assert_eq!(s.set_debug_logging(true, &["logStatusDiscard"]), St::Ok);
    assert_eq!(s.set_real(&[vr], &[f64::NAN]), St::Discard);
    assert_eq!(
        discards(&s),
        1,
        "{}: logStatusDiscard on: {}",
        fmu.name,
        s.log_text()
    );

    assert_eq!(s.set_debug_logging(false, &[]), St::Ok);
    assert_eq!(s.set_real(&[vr], &[f64::NAN]), St::Discard);
    assert_eq!(
        discards(&s),
        1,
        "{}: discard logged after logging off",
        fmu.name
    );

    // 2.1.5: "logger should only be called for log categories that were
    // enabled", so errors are switched back on before provoking one.
    assert_eq!(s.set_debug_logging(true, &["logStatusError"]), St::Ok);
    let before = errors(&s);
    assert_eq!(s.set_debug_logging(true, &["noSuchCategory"]), St::Error);
    assert!(
        errors(&s) > before,
        "{}: an fmi2Error without a message",
        fmu.name
    );
}

/// The FMU state carries the parameters too (2.1.8: everything needed to
/// continue): a state of an instance with a changed parameter, restored
/// into a default instance, continues like the original.
fn state_carries_parameters(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut fresh = fmu.instantiate("default");
    let want = sc.run(&mut fresh, H, 50);
    let (vr, x) = influential_parameter(fmu, &sc, &want);
    let mut a = fmu.instantiate("changed");
    assert_eq!(a.set_real(&[vr], &[x]), St::Ok);
    sc.run(&mut a, H, 20);
    let (st, mut p) = a.get_fmu_state();
    assert_eq!(st, St::Ok);
    let (st, bytes) = a.serialize(p);
    assert_eq!(st, St::Ok);
    assert_eq!(a.free_fmu_state(&mut p), St::Ok);
    let t = 20.0 * H;
    let cont_a = sc.run_from(&mut a, t, H, 30);
    let mut b = fmu.instantiate("restored");
    b.init(0.0);
    let (st, mut q) = b.deserialize(&bytes);
    assert_eq!(st, St::Ok);
    assert_eq!(b.set_fmu_state(q), St::Ok, "{}", b.log_text());
    assert_eq!(b.free_fmu_state(&mut q), St::Ok);
    let (st, got) = b.get_real(&[vr]);
    assert_eq!(
        (st, got[0]),
        (St::Ok, x),
        "{}: restored parameter value",
        fmu.name
    );
    let cont_b = sc.run_from(&mut b, t, H, 30);
    assert_bit_identical(&cont_a, &cont_b, "continuation with the state's parameters");
}
