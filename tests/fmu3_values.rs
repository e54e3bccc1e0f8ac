//! Bad values, bad arguments, reset, FMU state and parallel instances
//! through the packaged FMI 3.0 FMUs' C ABI (`build/fmi3/<Id>.fmu`), the
//! port of tests/fmu_values.rs (FMI 3.0.2, 2_2 "Getting and Setting
//! Variable Values", "Getting and Setting the Complete FMU State"; 4_2).
//!
//! FMI 3.0 specifics tested here: a value reference names a whole array
//! (a get or set of an array's vr moves its 3 values, nValues must be the
//! total), NULL arrays, the type of the function must be the variable's,
//! and every fmi3Error leaves the instance in Terminated (2_3), from
//! where fmi3Reset leads back.

mod fmu3_common;

use std::sync::{Arc, Barrier};

use fmu3_common::*;

const H: f64 = 1e-3;

fn names(s: &Slave3, from: usize, what: &str) -> bool {
    s.logs_since(from).iter().any(|r| r.message.contains(what))
}

fn has_error(s: &Slave3, from: usize) -> bool {
    s.logs_since(from).iter().any(|r| r.status == St::Error)
}

/// Two instances of one FMU run to the same point `2 h` with the inputs
/// of that point applied: a test instance and its untouched twin.
fn pair(fmu: &Fmu3, sc: &Scenario3) -> (Slave3, Slave3, f64) {
    let mut a = fmu.instantiate("bad");
    let mut b = fmu.instantiate("twin");
    sc.run(&mut a, H, 2);
    sc.run(&mut b, H, 2);
    let t = 2.0 * H;
    sc.apply(&mut a, t);
    sc.apply(&mut b, t);
    (a, b, t)
}

/// Both step once; their outputs must be the same bits.
fn step_and_compare(sc: &Scenario3, a: &mut Slave3, b: &mut Slave3, t: f64, what: &str) {
    assert_eq!(a.do_step(t, H), St::Ok, "{what}: {}", a.log_text());
    assert_eq!(b.do_step(t, H), St::Ok, "{what}");
    assert_bit_identical(&[sc.read(a)], &[sc.read(b)], what);
}

// ------------------------------------------------------- non-finite inputs

/// NaN and ±inf in any element of each Float64 input: fmi3Discard, a
/// message naming the input, nothing stored (the next step equals a
/// twin's that never saw the bad value), the instance goes on.
fn non_finite_inputs(fmu: &Fmu3) {
    let sc = Scenario3::new(fmu);
    let (mut a, mut b, t) = pair(fmu, &sc);
    for v in fmu.select("input", "Float64") {
        let (st, good) = a.get_f64(&[v.vr], v.len);
        assert_eq!(st, St::Ok);
        for k in 0..v.len {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut x = good.clone();
                x[k] = bad;
                let from = a.logs().len();
                let st = a.set_f64(&[v.vr], &x);
                assert_eq!(
                    st,
                    St::Discard,
                    "{}: set `{}`[{k}] = {bad}: {}",
                    fmu.name,
                    v.name,
                    a.log_text()
                );
                assert!(
                    names(&a, from, &v.name),
                    "{}: no message names `{}`: {:?}",
                    fmu.name,
                    v.name,
                    a.logs_since(from)
                );
            }
        }
    }
    step_and_compare(&sc, &mut a, &mut b, t, "after refused non-finite inputs");
}

/// A call with one bad value among good ones changes nothing: neither the
/// other arrays of the call nor the other elements of the bad array.
fn batch_with_bad_value(fmu: &Fmu3) {
    let sc = Scenario3::new(fmu);
    let ins = fmu.select("input", "Float64");
    assert!(ins.len() >= 2, "{}: two Float64 inputs", fmu.name);
    let (mut a, mut b, t) = pair(fmu, &sc);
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

/// Every parameter with a min or max: a value beyond it in any element,
/// and NaN, answer fmi3Discard with a message naming it, and the start
/// values stay. A description with "; must be > m" (an exclusive min,
/// which the schema cannot declare) makes `m` itself such a value.
fn parameters_outside_bounds(fmu: &Fmu3) {
    let mut s = fmu.instantiate("bounds");
    let params: Vec<&Var> = fmu
        .vars
        .iter()
        .filter(|v| v.causality == "parameter" && (v.is_f64() || v.is_i32()))
        .collect();
    let mut checked = 0;
    let mut exclusive_mins = 0;
    for v in &params {
        let int = v.is_i32();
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
                let st = if int {
                    let iv: Vec<i32> = vals.iter().map(|x| *x as i32).collect();
                    s.set_i32(&[v.vr], &iv)
                } else {
                    s.set_f64(&[v.vr], &vals)
                };
                assert_eq!(
                    st,
                    St::Discard,
                    "{}: `{}`[{k}] = {x} (min {:?}, max {:?}): {}",
                    fmu.name,
                    v.name,
                    v.min,
                    v.max,
                    s.log_text()
                );
                assert!(
                    names(&s, from, &v.name),
                    "{}: no message names `{}`",
                    fmu.name,
                    v.name
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 0, "{}: no parameter declares min/max", fmu.name);
    assert!(exclusive_mins > 0, "{}: no exclusive min", fmu.name);
    s.init(0.0);
    for v in &params {
        let got: Vec<f64> = if v.is_i32() {
            let (st, x) = s.get_i32(&[v.vr], v.len);
            assert_eq!(st, St::Ok);
            x.iter().map(|x| *x as f64).collect()
        } else {
            let (st, x) = s.get_f64(&[v.vr], v.len);
            assert_eq!(st, St::Ok);
            x
        };
        assert_eq!(
            got, v.start,
            "{}: `{}` changed by a refused set",
            fmu.name, v.name
        );
    }
}

// -------------------------------------- references, types, counts, NULLs

/// One call with bad arguments made in Step Mode: it must answer
/// fmi3Error with an error message (containing `what` when given), and
/// fmi3Reset must lead back to a run identical to a fresh one.
fn refused_call(fmu: &Fmu3, name: &str, what: Option<&str>, call: impl FnOnce(&mut Slave3) -> St) {
    let sc = Scenario3::new(fmu);
    let mut s = fmu.instantiate("args");
    sc.run(&mut s, H, 1);
    let from = s.logs().len();
    let st = call(&mut s);
    assert_eq!(st, St::Error, "{}: {name}: {}", fmu.name, s.log_text());
    assert!(
        has_error(&s, from),
        "{}: {name}: refused without an error message",
        fmu.name
    );
    if let Some(w) = what {
        assert!(
            names(&s, from, w),
            "{}: {name}: no message names `{w}`: {:?}",
            fmu.name,
            s.logs_since(from)
        );
    }
    assert_eq!(s.reset(), St::Ok, "{}: fmi3Reset after {name}", fmu.name);
    let mut fresh = fmu.instantiate("fresh");
    assert_bit_identical(
        &sc.run(&mut s, H, 3),
        &sc.run(&mut fresh, H, 3),
        &format!("{}: after {name} and fmi3Reset", fmu.name),
    );
}

fn unknown_value_reference(fmu: &Fmu3) {
    let bad = fmu.unknown_vr();
    let w = bad.to_string();
    let w = Some(w.as_str());
    refused_call(fmu, "fmi3GetFloat64", w, |s| s.get_f64(&[bad], 3).0);
    refused_call(fmu, "fmi3SetFloat64", w, |s| s.set_f64(&[bad], &[0.0; 3]));
    refused_call(fmu, "fmi3GetInt32", w, |s| s.get_i32(&[bad], 1).0);
    refused_call(fmu, "fmi3SetInt32", w, |s| s.set_i32(&[bad], &[0]));
    // A known vr beside an unknown one: still refused as a whole.
    let i = fmu.select("input", "Float64")[0].clone();
    refused_call(fmu, "fmi3SetFloat64 (good + unknown)", w, |s| {
        s.set_f64(&[i.vr, bad], &vec![0.0; i.len + 3])
    });
}

/// The function's type must be the variable's (2_2: "fmi3Get{VariableType}
/// ... for variables of that type").
fn wrong_type(fmu: &Fmu3) {
    let o = fmu.select("output", "Float64")[0].clone();
    let p = fmu.select("parameter", "Int32")[0].clone();
    let n = o.len;
    refused_call(fmu, "fmi3GetInt32 (Float64 output)", None, |s| {
        s.get_i32(&[o.vr], n).0
    });
    refused_call(fmu, "fmi3GetFloat32 (Float64 output)", None, |s| {
        s.get_f32(&[o.vr], n).0
    });
    refused_call(fmu, "fmi3GetInt64 (Float64 output)", None, |s| {
        s.get_i64(&[o.vr], n).0
    });
    refused_call(fmu, "fmi3GetBoolean (Float64 output)", None, |s| {
        s.get_bool(&[o.vr], n).0
    });
    refused_call(fmu, "fmi3GetString (Float64 output)", None, |s| {
        s.get_string(&[o.vr], n).0
    });
    refused_call(fmu, "fmi3GetBinary (Float64 output)", None, |s| {
        s.get_binary(&[o.vr], n)
    });
    refused_call(fmu, "fmi3GetFloat64 (Int32 parameter)", None, |s| {
        s.get_f64(&[p.vr], p.len).0
    });
    let i = fmu.select("input", "Float64")[0].clone();
    refused_call(fmu, "fmi3SetFloat32 (Float64 input)", None, |s| {
        s.set_f32(&[i.vr], &vec![0.0; i.len])
    });
    refused_call(fmu, "fmi3SetInt32 (Float64 input)", None, |s| {
        s.set_i32(&[i.vr], &vec![0; i.len])
    });
}

/// nValues must equal the sum of the sizes of the variables (2_2).
fn wrong_n_values(fmu: &Fmu3) {
    let sc = Scenario3::new(fmu);
    let i = fmu.select("input", "Float64")[0].clone();
    let o = fmu.select("output", "Float64")[0].clone();
    assert_eq!((i.len, o.len), (3, 3), "{}: arrays of 3", fmu.name);
    for n in [0, 1, 2, 4, 6] {
        refused_call(
            fmu,
            &format!("fmi3GetFloat64 (nValues {n} for 3)"),
            None,
            |s| s.get_f64(&[o.vr], n).0,
        );
        refused_call(
            fmu,
            &format!("fmi3SetFloat64 (nValues {n} for 3)"),
            None,
            |s| s.set_f64(&[i.vr], &vec![0.1; n]),
        );
    }
    // All outputs with one value short, and one too many.
    let all = sc.n_outputs;
    let outs = sc.outputs.clone();
    refused_call(fmu, "fmi3GetFloat64 (all outputs, one short)", None, |s| {
        s.get_f64(&outs, all - 1).0
    });
    refused_call(fmu, "fmi3GetFloat64 (all outputs, one more)", None, |s| {
        s.get_f64(&outs, all + 1).0
    });
    // A get of a scalar (time) with nValues 3.
    refused_call(fmu, "fmi3GetFloat64 (time, nValues 3)", None, |s| {
        s.get_f64(&[0], 3).0
    });
    // Int32 parameter arrays too.
    let p = fmu.select("parameter", "Int32")[0].clone();
    refused_call(fmu, "fmi3GetInt32 (nValues one more)", None, |s| {
        s.get_i32(&[p.vr], p.len + 1).0
    });
}

/// NULL arrays with non-zero lengths, and NULL out-pointers, are refused
/// (not dereferenced).
fn null_arrays(fmu: &Fmu3) {
    let o = fmu.select("output", "Float64")[0].clone();
    let i = fmu.select("input", "Float64")[0].clone();
    macro_rules! raw {
        ($s:ident . $f:ident ( $($arg:expr),* )) => {{
            let (bd, inst) = ($s.binding(), $s.instance());
            // SAFETY: a live instance; the NULLs are the point of the test
            // (a conforming FMU checks them), every other pointer is live.
            St::from(unsafe { bd.$f(inst $(, $arg)*) })
        }};
    }
    let null_vr: *const u32 = std::ptr::null();
    refused_call(fmu, "fmi3GetFloat64 (NULL vrs)", None, |s| {
        let mut v = [0.0; 3];
        raw!(s.fmi3GetFloat64(null_vr, 1, v.as_mut_ptr(), 3))
    });
    refused_call(fmu, "fmi3GetFloat64 (NULL values)", None, |s| {
        raw!(s.fmi3GetFloat64([o.vr].as_ptr(), 1, std::ptr::null_mut(), 3))
    });
    refused_call(fmu, "fmi3SetFloat64 (NULL vrs)", None, |s| {
        raw!(s.fmi3SetFloat64(null_vr, 1, [0.0; 3].as_ptr(), 3))
    });
    refused_call(fmu, "fmi3SetFloat64 (NULL values)", None, |s| {
        raw!(s.fmi3SetFloat64([i.vr].as_ptr(), 1, std::ptr::null(), 3))
    });
    refused_call(fmu, "fmi3GetInt32 (NULL values)", None, |s| {
        let p = fmu.select("parameter", "Int32")[0].vr;
        raw!(s.fmi3GetInt32([p].as_ptr(), 1, std::ptr::null_mut(), 1))
    });
    refused_call(fmu, "fmi3GetFMUState (NULL)", None, |s| {
        raw!(s.fmi3GetFMUState(std::ptr::null_mut()))
    });
    refused_call(fmu, "fmi3SetFMUState (NULL)", None, |s| {
        raw!(s.fmi3SetFMUState(std::ptr::null_mut()))
    });
    refused_call(fmu, "fmi3DeserializeFMUState (NULL bytes)", None, |s| {
        let mut p: b::fmi3FMUState = std::ptr::null_mut();
        raw!(s.fmi3DeserializeFMUState(std::ptr::null(), 16, &mut p))
    });
    refused_call(fmu, "fmi3DeserializeFMUState (NULL out)", None, |s| {
        raw!(s.fmi3DeserializeFMUState([0u8; 16].as_ptr(), 16, std::ptr::null_mut()))
    });
    refused_call(fmu, "fmi3SerializedFMUStateSize (NULL out)", None, |s| {
        let (st, mut p) = s.get_fmu_state();
        assert_eq!(st, St::Ok);
        let r = raw!(s.fmi3SerializedFMUStateSize(p.0, std::ptr::null_mut()));
        s.free_fmu_state(&mut p);
        r
    });
    refused_call(fmu, "fmi3SerializeFMUState (NULL buffer)", None, |s| {
        let (st, mut p) = s.get_fmu_state();
        assert_eq!(st, St::Ok);
        let (st, n) = s.serialized_size(p);
        assert_eq!(st, St::Ok);
        let r = raw!(s.fmi3SerializeFMUState(p.0, std::ptr::null_mut(), n));
        s.free_fmu_state(&mut p);
        r
    });
    refused_call(fmu, "fmi3SerializeFMUState (buffer too small)", None, |s| {
        let (st, mut p) = s.get_fmu_state();
        assert_eq!(st, St::Ok);
        let (st, n) = s.serialized_size(p);
        assert_eq!(st, St::Ok);
        let mut buf = vec![0u8; n - 1];
        let r = raw!(s.fmi3SerializeFMUState(p.0, buf.as_mut_ptr(), n - 1));
        s.free_fmu_state(&mut p);
        r
    });
    refused_call(fmu, "fmi3DoStep (NULL out-pointers)", None, |s| {
        let t = H;
        raw!(s.fmi3DoStep(
            t,
            H,
            true,
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut()
        ))
    });
    // A zero-length call with NULL arrays is a no-op that succeeds.
    let mut s = fmu.instantiate("empty");
    // SAFETY: nValueReferences = nValues = 0: nothing is read or written.
    let st = St::from(unsafe {
        s.binding()
            .fmi3GetFloat64(s.instance(), null_vr, 0, std::ptr::null_mut(), 0)
    });
    assert_eq!(
        st,
        St::Ok,
        "{}: empty get with NULL arrays: {}",
        fmu.name,
        s.log_text()
    );
    s.init(0.0);
}

// ----------------------------------------------------------- bad doSteps

fn bad_do_steps(fmu: &Fmu3) {
    let sc = Scenario3::new(fmu);
    let t = 2.0 * H;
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
            error_names(&s, from, "fmi3DoStep"),
            "{}: [{what}] no error message naming fmi3DoStep: {:?}",
            fmu.name,
            s.logs_since(from)
        );
        // Terminated now: a correct doStep is refused too.
        assert_eq!(
            s.do_step(t, H),
            St::Error,
            "{}: [{what}] not Terminated",
            fmu.name
        );
        assert_eq!(s.reset(), St::Ok);
    }
    // The communication point is compared with a tolerance, as in FMI 2.0.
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

/// A Float64 parameter whose 5 % change (within its bounds) changes the
/// run: its vr and new values.
fn influential_parameter(fmu: &Fmu3, sc: &Scenario3, want: &[Vec<f64>]) -> (u32, Vec<f64>) {
    for v in fmu.select("parameter", "Float64") {
        if v.start.iter().all(|x| *x == 0.0) {
            continue;
        }
        let x: Vec<f64> = v.start.iter().map(|x| x * 1.05).collect();
        if x.iter()
            .any(|x| v.min.is_some_and(|m| *x <= m) || v.max.is_some_and(|m| *x > m))
        {
            continue;
        }
        let mut s = fmu.instantiate("probe");
        if s.set_f64(&[v.vr], &x) != St::Ok || s.enter_init(None, 0.0, None) != St::Ok {
            continue;
        }
        sc.apply(&mut s, 0.0);
        if s.exit_init() != St::Ok {
            continue;
        }
        if sc.run_from(&mut s, 0.0, H, want.len()) != want {
            return (v.vr, x);
        }
    }
    panic!("{}: no Float64 parameter changes the run", fmu.name);
}

fn reset_reruns_identically(fmu: &Fmu3) {
    let sc = Scenario3::new(fmu);
    let mut fresh = fmu.instantiate("fresh");
    let want = sc.run(&mut fresh, H, 50);
    let mut s = fmu.instantiate("reset");
    let (vr, x) = influential_parameter(fmu, &sc, &want);
    assert_eq!(s.set_f64(&[vr], &x), St::Ok);
    let changed = sc.run(&mut s, H, 50);
    assert_ne!(changed, want, "the chosen parameter changes the run");
    assert_eq!(s.reset(), St::Ok);
    assert_bit_identical(
        &sc.run(&mut s, H, 50),
        &want,
        "after fmi3Reset vs a fresh instance",
    );
    assert_eq!(s.terminate(), St::Ok);
    assert_eq!(s.reset(), St::Ok);
    assert_bit_identical(
        &sc.run(&mut s, H, 50),
        &want,
        "second reset, from Terminated",
    );
}

// ------------------------------------------------------------- FMU state

/// fmi3GetFMUState at t = 20 h, 30 more steps, fmi3SetFMUState back: the
/// same 30 steps again, bit for bit (in the same instance, and after the
/// instance went on to Terminated).
fn state_round_trip(fmu: &Fmu3) {
    let sc = Scenario3::new(fmu);
    let mut a = fmu.instantiate("rt");
    sc.run(&mut a, H, 20);
    let t = 20.0 * H;
    let (st, p) = a.get_fmu_state();
    assert_eq!(st, St::Ok, "{}", a.log_text());
    let first = sc.run_from(&mut a, t, H, 30);
    assert_eq!(a.set_fmu_state(p), St::Ok, "{}", a.log_text());
    let (st, tv) = a.get_f64(&[0], 1);
    assert_eq!((st, tv[0]), (St::Ok, t), "restored time");
    assert_bit_identical(
        &sc.run_from(&mut a, t, H, 30),
        &first,
        "after fmi3SetFMUState",
    );
    assert_eq!(a.terminate(), St::Ok);
    assert_eq!(
        a.set_fmu_state(p),
        St::Ok,
        "fmi3SetFMUState from Terminated: {}",
        a.log_text()
    );
    assert_bit_identical(
        &sc.run_from(&mut a, t, H, 30),
        &first,
        "fmi3SetFMUState from Terminated",
    );
    // fmi3GetFMUState with a non-NULL pointer overwrites the state in place.
    let before = p.0;
    let (st, q) = {
        let mut q = p;
        // SAFETY: a live instance and a state of it.
        let st = St::from(unsafe { a.binding().fmi3GetFMUState(a.instance(), &mut q.0) });
        (st, q)
    };
    assert_eq!(st, St::Ok);
    assert_eq!(
        q.0, before,
        "an existing FMU state is updated, not replaced"
    );
    let mut p = q;
    assert_eq!(a.free_fmu_state(&mut p), St::Ok);
    assert!(p.0.is_null(), "fmi3FreeFMUState sets the pointer to NULL");
    let mut null = StatePtr(std::ptr::null_mut());
    assert_eq!(
        a.free_fmu_state(&mut null),
        St::Ok,
        "freeing a NULL state is a no-op"
    );
}

/// Serialized at t = 20 h in one instance, deserialized into a fresh one
/// (initialized, or never initialized): both continue bit-identically.
fn state_moves_between_instances(fmu: &Fmu3) {
    let sc = Scenario3::new(fmu);
    let mut a = fmu.instantiate("src");
    sc.run(&mut a, H, 20);
    let (st, mut p) = a.get_fmu_state();
    assert_eq!(st, St::Ok);
    let (st, bytes) = a.serialize(p);
    assert_eq!(st, St::Ok);
    assert_eq!(a.free_fmu_state(&mut p), St::Ok);
    let t = 20.0 * H;
    let cont_a = sc.run_from(&mut a, t, H, 30);

    for init in [true, false] {
        let mut b = fmu.instantiate("dst");
        if init {
            b.init(0.0);
        }
        let (st, mut q) = b.deserialize(&bytes);
        assert_eq!(st, St::Ok, "{}", b.log_text());
        assert_eq!(b.set_fmu_state(q), St::Ok, "{}", b.log_text());
        assert_eq!(b.free_fmu_state(&mut q), St::Ok);
        let (st, tb) = b.get_f64(&[0], 1);
        assert_eq!((st, tb[0]), (St::Ok, t), "restored time");
        let cont_b = sc.run_from(&mut b, t, H, 30);
        assert_bit_identical(
            &cont_a,
            &cont_b,
            &format!("deserialized state (init {init})"),
        );
    }
}

/// A state carries the parameters: a parameter changed before the state
/// was taken is back after a restore into an instance with start values.
fn state_carries_parameters(fmu: &Fmu3) {
    let sc = Scenario3::new(fmu);
    let mut fresh = fmu.instantiate("fresh");
    let want = sc.run(&mut fresh, H, 20);
    let (vr, x) = influential_parameter(fmu, &sc, &want);
    let mut a = fmu.instantiate("param");
    assert_eq!(a.set_f64(&[vr], &x), St::Ok);
    sc.run(&mut a, H, 5);
    let (st, mut p) = a.get_fmu_state();
    assert_eq!(st, St::Ok);
    let (_, bytes) = a.serialize(p);
    a.free_fmu_state(&mut p);
    let cont_a = sc.run_from(&mut a, 5.0 * H, H, 20);
    let mut b = fmu.instantiate("plain");
    sc.run(&mut b, H, 5);
    let (st, mut q) = b.deserialize(&bytes);
    assert_eq!(st, St::Ok);
    assert_eq!(b.set_fmu_state(q), St::Ok);
    b.free_fmu_state(&mut q);
    let (st, got) = b.get_f64(&[vr], x.len());
    assert_eq!((st, got), (St::Ok, x.clone()), "the parameter came back");
    assert_bit_identical(
        &sc.run_from(&mut b, 5.0 * H, H, 20),
        &cont_a,
        "with the state's parameter",
    );
}

fn serialized(fmu: &Fmu3) -> Vec<u8> {
    let sc = Scenario3::new(fmu);
    let mut a = fmu.instantiate("bytes");
    sc.run(&mut a, H, 5);
    let (st, mut p) = a.get_fmu_state();
    assert_eq!(st, St::Ok);
    let (st, bytes) = a.serialize(p);
    assert_eq!(st, St::Ok);
    a.free_fmu_state(&mut p);
    bytes
}

/// `bytes` are refused by fmi3DeserializeFMUState with fmi3Error, an
/// error message and no state handed out; fmi3Reset then works.
fn refused(fmu: &Fmu3, bytes: &[u8], what: &str) {
    let sc = Scenario3::new(fmu);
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
        error_names(&b, from, "fmi3DeserializeFMUState"),
        "{}: {what}: refused without a message naming fmi3DeserializeFMUState: {:?}",
        fmu.name,
        b.logs_since(from)
    );
    assert_eq!(b.reset(), St::Ok);
}

fn bad_serialized_bytes(fmu: &Fmu3) {
    let good = serialized(fmu);
    assert!(good.len() > 16);
    refused(fmu, &[], "empty");
    refused(fmu, &good[..good.len() - 1], "truncated by one byte");
    refused(fmu, &good[..good.len() / 2], "truncated by half");
    let mut longer = good.clone();
    longer.push(0);
    refused(fmu, &longer, "one byte too long");
    for k in [0, 4, 8, good.len() / 3, good.len() / 2, good.len() - 1] {
        let mut c = good.clone();
        c[k] ^= 0x5a;
        refused(fmu, &c, &format!("corrupted at byte {k}"));
    }
    let noise: Vec<u8> = (0..good.len()).map(|i| (i * 7919 % 251) as u8).collect();
    refused(fmu, &noise, "noise");
}

/// Another FMU's bytes, and the FMI 2.0 FMU's bytes of the same model
/// (another instantiation token), are refused.
#[test]
fn foreign_serialized_bytes_are_refused() {
    let plant = Fmu3::load("ArmPlant");
    let ctrl = Fmu3::load("AfsmcController");
    let torque = Fmu3::load("TorqueAfsmcController");
    refused(&plant, &serialized(&ctrl), "AfsmcController's");
    refused(&ctrl, &serialized(&plant), "ArmPlant's");
    refused(&ctrl, &serialized(&torque), "TorqueAfsmcController's");
    refused(&torque, &serialized(&ctrl), "AfsmcController's");
}

/// The FMI 2.0 FMU's serialized state of the same model (same code, same
/// variables, another identity: GUID instead of instantiation token). The
/// standard promises nothing across versions; these FMUs accept it (the
/// FMI 3.0 instance drives the FMI 2.0 one, and its state format names the
/// model by the FMI 2.0 GUID), and that is what is checked: accepted, then
/// continued exactly as the FMI 2.0 instance continues (same outputs, bit
/// for bit), for every FMU.
#[test]
fn fmi2_serialized_state_of_the_same_model_is_accepted_and_continues_identically() {
    for &id in FMUS {
        let f3 = Fmu3::load(id);
        let (bytes, want) = fmi2_serialized(id);
        let mut s = f3.instantiate("from-fmi2");
        s.init(0.0);
        let (st, mut p) = s.deserialize(&bytes);
        match st {
            St::Ok => {
                assert_eq!(s.set_fmu_state(p), St::Ok, "{id}: {}", s.log_text());
                assert_eq!(s.free_fmu_state(&mut p), St::Ok);
                let sc = Scenario3::new(&f3);
                let mut got = Vec::new();
                for k in 5..15 {
                    assert_eq!(s.do_step(k as f64 * H, H), St::Ok, "{id}: {}", s.log_text());
                    got.push(sc.read(&mut s));
                }
                assert_bit_identical(
                    &got,
                    &want,
                    &format!("{id}: FMI 2.0 state continued in FMI 3.0"),
                );
            }
            other => panic!(
                "{id}: fmi3DeserializeFMUState of FMI 2.0 bytes answered {other:?}: {}",
                s.log_text()
            ),
        }
    }
}

/// A state of the FMI 2.0 FMU `build/<id>.fmu` (inputs at their start
/// values), serialized after 5 steps, and its Real outputs (in the XML's
/// order: the FMI 3.0 arrays' elements in order) after each of 10 more.
fn fmi2_serialized(id: &str) -> (Vec<u8>, Vec<Vec<f64>>) {
    use fmi::fmi2::binding as b2;
    use fmi::fmi2::import::Fmi2Import;
    use fmi::traits::FmiImport;
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("build")
        .join(format!("{id}.fmu"));
    let import: Fmi2Import = fmi::import::from_path(&path).expect("FMI 2.0 archive");
    let bd = import.binding(id).expect("FMI 2.0 library");
    let xml =
        std::fs::read_to_string(import.archive_path().join("modelDescription.xml")).expect("xml");
    let doc = roxmltree::Document::parse(&xml).expect("xml");
    let guid =
        std::ffi::CString::new(doc.root_element().attribute("guid").expect("guid")).expect("guid");
    let name = std::ffi::CString::new("fmi2").expect("name");
    let cb = b2::fmi2CallbackFunctions {
        logger: Some(b2::logger::callback_logger_handler),
        allocateMemory: Some(libc::calloc),
        freeMemory: Some(libc::free),
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    // SAFETY: the standard's calls in their order on one live instance,
    // buffers of the sizes passed beside them.
    unsafe {
        let c = bd.fmi2Instantiate(
            name.as_ptr(),
            b2::fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(bd.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(bd.fmi2EnterInitializationMode(c), 0);
        assert_eq!(bd.fmi2ExitInitializationMode(c), 0);
        for k in 0..5 {
            assert_eq!(bd.fmi2DoStep(c, k as f64 * H, H, 1), 0);
        }
        let mut st: b2::fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(bd.fmi2GetFMUstate(c, &mut st), 0);
        let mut n = 0usize;
        assert_eq!(bd.fmi2SerializedFMUstateSize(c, st, &mut n), 0);
        let mut buf = vec![0u8; n];
        assert_eq!(
            bd.fmi2SerializeFMUstate(c, st, buf.as_mut_ptr() as *mut b2::fmi2Byte, n),
            0
        );
        bd.fmi2FreeFMUstate(c, &mut st);
        let outs: Vec<u32> = doc
            .descendants()
            .filter(|n| {
                n.has_tag_name("ScalarVariable") && n.attribute("causality") == Some("output")
            })
            .filter(|n| n.children().any(|c| c.has_tag_name("Real")))
            .map(|n| {
                n.attribute("valueReference")
                    .expect("vr")
                    .parse()
                    .expect("vr")
            })
            .collect();
        let mut after = Vec::new();
        for k in 5..15 {
            assert_eq!(bd.fmi2DoStep(c, k as f64 * H, H, 1), 0);
            let mut v = vec![0.0; outs.len()];
            assert_eq!(
                bd.fmi2GetReal(c, outs.as_ptr(), outs.len(), v.as_mut_ptr()),
                0
            );
            after.push(v);
        }
        bd.fmi2FreeInstance(c);
        (buf, after)
    }
}

// ------------------------------------------------- independent instances

/// Two instances stepped in lockstep with different inputs and a
/// different parameter give what each gives alone: no shared state.
fn two_instances_do_not_share_state(fmu: &Fmu3) {
    let sc = Scenario3::new(fmu);
    let mut fresh = fmu.instantiate("alone-a");
    let alone_a = sc.run(&mut fresh, H, 40);
    let (vr, x) = influential_parameter(fmu, &sc, &alone_a);
    let mut c = fmu.instantiate("alone-b");
    assert_eq!(c.set_f64(&[vr], &x), St::Ok);
    let alone_b = sc.run(&mut c, 1.5 * H, 40);
    assert_ne!(alone_a, alone_b);

    let mut a = fmu.instantiate("lock-a");
    let mut b = fmu.instantiate("lock-b");
    assert_eq!(b.set_f64(&[vr], &x), St::Ok);
    for s in [&mut a, &mut b] {
        assert_eq!(s.enter_init(None, 0.0, None), St::Ok);
        sc.apply(s, 0.0);
        assert_eq!(s.exit_init(), St::Ok);
    }
    let (mut ra, mut rb) = (Vec::new(), Vec::new());
    for k in 0..40 {
        let (ta, tb) = (k as f64 * H, k as f64 * 1.5 * H);
        sc.apply(&mut a, ta);
        sc.apply(&mut b, tb);
        assert_eq!(a.do_step(ta, H), St::Ok);
        assert_eq!(b.do_step(tb, 1.5 * H), St::Ok);
        ra.push(sc.read(&mut a));
        rb.push(sc.read(&mut b));
    }
    assert_bit_identical(&ra, &alone_a, "instance A beside B");
    assert_bit_identical(&rb, &alone_b, "instance B beside A");
    // An error of one instance leaves the other in Step Mode.
    assert_eq!(a.do_step(40.0 * H, -H), St::Error);
    sc.apply(&mut b, 40.0 * 1.5 * H);
    assert_eq!(
        b.do_step(40.0 * 1.5 * H, 1.5 * H),
        St::Ok,
        "B after A's error: {}",
        b.log_text()
    );
}

/// Eight instances stepping at once in eight threads give exactly what the
/// same eight runs give one after the other.
fn threads_match_sequential(fmu: Fmu3) {
    let fmu = Arc::new(fmu);
    let hs: Vec<f64> = (0..8).map(|k| H * (1.0 + k as f64 / 8.0)).collect();
    let sequential: Vec<_> = hs
        .iter()
        .map(|&h| {
            let mut s = fmu.instantiate("seq");
            Scenario3::new(&fmu).run(&mut s, h, 200)
        })
        .collect();
    let barrier = Arc::new(Barrier::new(hs.len()));
    let handles: Vec<_> = hs
        .iter()
        .map(|&h| {
            let (fmu, barrier) = (Arc::clone(&fmu), Arc::clone(&barrier));
            std::thread::spawn(move || {
                let sc = Scenario3::new(&fmu);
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

// --------------------------------------------------------------- logging

/// With loggingOn = false a refused value is not logged; fmi3SetDebugLogging
/// with `logStatusDiscard` switches discard messages on, loggingOn = false
/// off again; an undeclared category is an error.
fn debug_logging_filters(fmu: &Fmu3) {
    let sc = Scenario3::new(fmu);
    let mut o = Options::new(fmu, "filter");
    o.logging_on = false;
    let mut s = fmu.instantiate_with(&o).expect("instantiate");
    sc.run(&mut s, H, 1);
    let i = fmu.select("input", "Float64")[0].clone();
    let bad = vec![f64::NAN; i.len];
    let discards = |s: &Slave3| s.logs().iter().filter(|r| r.status == St::Discard).count();
    assert_eq!(s.set_f64(&[i.vr], &bad), St::Discard);
    assert_eq!(
        discards(&s),
        0,
        "{}: discard logged with logging off",
        fmu.name
    );
    assert_eq!(s.set_debug_logging(true, &["logStatusDiscard"]), St::Ok);
    assert_eq!(s.set_f64(&[i.vr], &bad), St::Discard);
    assert_eq!(
        discards(&s),
        1,
        "{}: logStatusDiscard on: {}",
        fmu.name,
        s.log_text()
    );
    assert!(
        s.logs().iter().any(|r| r.category == "logStatusDiscard"),
        "{}: the category passed to the logger: {}",
        fmu.name,
        s.log_text()
    );
    assert_eq!(s.set_debug_logging(false, &[]), St::Ok);
    assert_eq!(s.set_f64(&[i.vr], &bad), St::Discard);
    assert_eq!(
        discards(&s),
        1,
        "{}: discard logged after logging off",
        fmu.name
    );
    assert_eq!(s.set_debug_logging(true, &["logStatusError"]), St::Ok);
    let from = s.logs().len();
    assert_eq!(s.set_debug_logging(true, &["noSuchCategory"]), St::Error);
    assert!(
        names(&s, from, "noSuchCategory"),
        "{}: {}",
        fmu.name,
        s.log_text()
    );
}

/// A `%` in a message reaches the logger as is (FMI 3.0's callback takes
/// no format).
fn percent_safe_logging(fmu: &Fmu3) {
    let mut s = fmu.instantiate("pct");
    let from = s.logs().len();
    assert_eq!(s.set_debug_logging(true, &["100%s%n"]), St::Error);
    assert!(names(&s, from, "100%s%n"), "{}: {}", fmu.name, s.log_text());
}

macro_rules! value_tests {
    ($($fmu:ident),+ $(,)?) => { $(
        #[allow(non_snake_case)]
        mod $fmu {
            use super::*;
            fn f() -> Fmu3 { Fmu3::load(stringify!($fmu)) }
            #[test] fn non_finite_inputs_are_discarded() { non_finite_inputs(&f()); }
            #[test] fn batch_with_a_bad_value_stores_nothing() { batch_with_bad_value(&f()); }
            #[test] fn parameters_outside_bounds_are_discarded() { parameters_outside_bounds(&f()); }
            #[test] fn unknown_value_reference_is_an_error() { unknown_value_reference(&f()); }
            #[test] fn wrong_type_is_an_error() { wrong_type(&f()); }
            #[test] fn wrong_n_values_is_an_error() { wrong_n_values(&f()); }
            #[test] fn null_arrays_are_errors() { null_arrays(&f()); }
            #[test] fn bad_do_step_arguments_are_errors() { bad_do_steps(&f()); }
            #[test] fn reset_then_rerun_is_identical() { reset_reruns_identically(&f()); }
            #[test] fn state_round_trip_is_bit_identical() { state_round_trip(&f()); }
            #[test] fn state_moves_between_instances_bit_identically() { state_moves_between_instances(&f()); }
            #[test] fn state_carries_parameters() { super::state_carries_parameters(&f()); }
            #[test] fn bad_serialized_bytes_are_refused() { bad_serialized_bytes(&f()); }
            #[test] fn two_instances_do_not_share_state() { super::two_instances_do_not_share_state(&f()); }
            #[test] fn threads_match_sequential_runs() { threads_match_sequential(f()); }
            #[test] fn debug_logging_is_filtered_by_category() { debug_logging_filters(&f()); }
            #[test] fn logging_is_percent_safe() { percent_safe_logging(&f()); }
        }
    )+ };
}

afsmc::fmus::for_each_fmu!(value_tests);
