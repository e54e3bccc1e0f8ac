//! The state machines, one suite over every (version, interface) host of
//! `tests/conformance`: FMI 2.0.5 4_2 (Co-Simulation) and 3_2 (Model
//! Exchange), FMI 3.0.2 2_3 and 4_2 (Co-Simulation).
//!
//! Each host's table is transcribed below from the standard, row by row
//! and column by column (the FMI 2.0 tables cell by cell; FMI 3.0 has no
//! table, its per-state lists of allowed functions are transcribed as
//! rows), independently of the layers' masks (crates/fmi2/src/state.rs,
//! crates/fmi3/src/state.rs), so that a slip in either shows. For every
//! host, every function of the table is called in every reachable state
//! with otherwise valid arguments:
//! - where the cell is blank, the call must answer an error, with an
//!   error message naming the function and the state (the function and
//!   the interface, for the other interface's functions; the function,
//!   for FMI 3.0's absent capabilities), leave the instance in the state
//!   the standard says (FMI 2.0: error, 2_1 "fmi2Error ... the FMU
//!   enters the error state"; FMI 3.0: Terminated, 2_3), where calls
//!   forbidden there are refused naming that state, and reset plus a
//!   rerun must give a fresh instance's outputs bit for bit;
//! - where the cell is an x or a numbered condition, the call must not be
//!   refused by the state machine (it may answer an error for a reason of
//!   its own, e.g. a capability the FMU declares absent: that refusal
//!   must not be a state refusal).
//!
//! The numbered conditions are per variable: `set_rules_per_variable`
//! sets every variable in every reachable state and compares with
//! [`may_set`]'s transcription of them.

mod conformance;
mod fmu3_common;
mod fmu_common;

use conformance::*;
use fmi::fmi2::binding as b2;

// --------------------------------------------------------------- machine

/// An instance brought into a state, and its current time.
pub struct Reached<H> {
    pub s: H,
    pub t: f64,
    /// The per-variable phase of the state.
    pub phase: Phase,
}

/// One function called on a reached instance.
pub type Call<H> = fn(&Fmu, &mut Reached<H>) -> St;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Row {
    /// A row of the standard's table.
    Table,
    /// A function of the other interface: refused in every state.
    OtherInterface,
    /// FMI 3.0: a function of a capability or interface the FMU declares
    /// absent: refused in every state.
    Absent,
}

/// What the state-machine suite needs of a host beyond [`Host`].
pub trait Machine: Host {
    /// The standard's table's columns, in its order.
    const COLUMNS: &'static [&'static str];
    /// The states a master can reach with these FMUs, by column name.
    const REACHABLE: &'static [&'static str];
    /// Name, kind, cells (one per column: `x`, a condition number, or `.`
    /// for blank), call.
    fn table() -> Vec<(&'static str, Row, &'static str, Call<Self>)>;
    /// An instance in `state` (a column name).
    fn reach(fmu: &Fmu, state: &str) -> Reached<Self>;
    /// The per-variable phase of a column.
    fn phase(state: &str) -> Phase;
    /// Calls the table forbids in [`Host::AFTER_ERROR`]: each must be
    /// refused naming that state after any refusal.
    fn probes() -> Vec<(&'static str, Call<Self>)>;
}

fn cell<H: Machine>(cells: &str, state: &str) -> char {
    let k = H::COLUMNS
        .iter()
        .position(|c| *c == state)
        .unwrap_or_else(|| panic!("no column {state}"));
    let c: Vec<char> = cells.chars().filter(|c| !c.is_whitespace()).collect();
    assert_eq!(
        c.len(),
        H::COLUMNS.len(),
        "a row of {} cells: {cells:?}",
        H::COLUMNS.len()
    );
    c[k]
}

/// The first variable of `ty` that [`may_set`] allows in `phase`, else the
/// first input, else the first parameter.
fn settable(fmu: &Fmu, ty: Ty, version: Version, phase: Phase) -> &Var {
    let of = |p: &dyn Fn(&Var) -> bool| fmu.vars.iter().find(|v| v.ty == ty && p(v));
    of(&|v| may_set(version, phase, v))
        .or_else(|| of(&|v| v.causality == "input"))
        .or_else(|| of(&|v| v.causality == "parameter"))
        .expect("a variable of the type")
}

/// The first output Float.
fn output(fmu: &Fmu) -> &Var {
    fmu.select("output", Ty::Float)[0]
}

/// The reference: a fresh instance's first steps.
fn reference<H: Host>(fmu: &Fmu) -> Vec<Vec<f64>> {
    let mut s = H::instantiate(fmu, "ref");
    Scenario::new(fmu).run(&mut s, H, 3)
}

fn is_state_refusal(r: &Rec) -> bool {
    r.status == St::Error && r.message.contains("not allowed in state")
}

/// Whether `message` names `v`: its name, or (an element of an FMI 3.0
/// array `der(x)`) the FMI 2.0 spelling of an element, `der(x[k])`, which
/// the FMI 3.0 layer's messages use.
fn names_var(message: &str, v: &Var) -> bool {
    if message.contains(&v.name) {
        return true;
    }
    match v.name.strip_suffix(')') {
        Some(inner) if v.len > 1 => message.contains(&format!("{inner}[")),
        _ => false,
    }
}

/// The layers' deliberate deviations from the tables, as docs/fmi.md
/// states them: (function, state, why). Where the standard's cell is blank
/// and the deviation is listed, the call must be accepted (so a layer that
/// goes back to the standard shows here too).
const DELIBERATE: &[(&str, &str, &str)] = &[
    (
        "fmi2SetTime",
        "Event Mode",
        "3_2's condition 8 keeps it for pure discrete-time FMUs; accepted as the Reference FMUs do (docs/fmi.md, Model Exchange)",
    ),
    (
        "fmi3SetTime",
        "Event Mode",
        "not in FMI 3.0's Event Mode list; accepted as the Reference FMUs do (docs/fmi.md, Model Exchange)",
    ),
];

/// Every function of the host's table in every reachable state.
fn every_call_in_every_state<H: Machine>(fmu: &Fmu) {
    let want = reference::<H>(fmu);
    let sc = Scenario::new(fmu);
    let mut failures = Vec::new();
    let mut refused = 0;
    for &state in H::REACHABLE {
        for (name, row, cells, call) in H::table() {
            let deliberate = DELIBERATE
                .iter()
                .any(|(f, st, _)| *f == name && *st == state);
            let allowed = row == Row::Table && (cell::<H>(cells, state) != '.' || deliberate);
            let mut r = H::reach(fmu, state);
            let from = r.s.logs().len();
            let st = call(fmu, &mut r);
            let new = r.s.logs_since(from);
            if allowed {
                if deliberate && st != St::Ok {
                    failures.push(format!(
                        "{name} in {state}: the deliberate deviation answered {st:?}"
                    ));
                }
                if let Some(m) = new.iter().find(|r| is_state_refusal(r)) {
                    failures.push(format!(
                        "{name} in {state}: refused by the state machine: {}",
                        m.message
                    ));
                }
                continue;
            }
            if st == NOT_EXPORTED && row == Row::OtherInterface {
                continue;
            }
            refused += 1;
            if st != St::Error {
                failures.push(format!("{name} in {state} answered {st:?}"));
                continue;
            }
            let names = |m: &str| match row {
                Row::Table => m.contains(name) && m.contains(state),
                Row::OtherInterface => {
                    m.contains(name)
                        && (m.contains("Co-Simulation") || m.contains("Model Exchange"))
                }
                Row::Absent => m.contains(name),
            };
            if !new
                .iter()
                .any(|r| r.status == St::Error && names(&r.message))
            {
                failures.push(format!(
                    "{name} in {state}: no error message naming it{}: {new:?}",
                    if row == Row::Table {
                        " and the state"
                    } else {
                        ""
                    }
                ));
            }
            for (probe, call) in H::probes() {
                let from = r.s.logs().len();
                let st = call(fmu, &mut r);
                if st != St::Error
                    || !r.s.error_names(from, probe)
                    || !r.s.error_names(from, H::AFTER_ERROR)
                {
                    failures.push(format!(
                        "after {name} in {state}: not in {} ({probe} answered {st:?}: {:?})",
                        H::AFTER_ERROR,
                        r.s.logs_since(from)
                    ));
                }
            }
            let (st, v) = r.s.get_f64(&sc.outputs, sc.n_outputs);
            if st != St::Ok || !v.iter().all(|x| x.is_finite()) && state != H::INSTANTIATED {
                failures.push(format!(
                    "after {name} in {state}: get outputs answered {st:?}"
                ));
            }
            let st = r.s.reset();
            if st != St::Ok {
                failures.push(format!("after {name} in {state}: reset answered {st:?}"));
                continue;
            }
            if bits(&sc.run(&mut r.s, H, 3).concat()) != bits(&want.concat()) {
                failures.push(format!(
                    "after {name} in {state} and reset the rerun differs"
                ));
            }
        }
    }
    assert!(refused > 0);
    assert!(
        failures.is_empty(),
        "{} ({}):\n{}",
        fmu.name,
        H::LABEL,
        failures.join("\n")
    );
}

/// The per-variable conditions: every Float and Integer variable set (to
/// its current or start value) in every reachable state: accepted exactly
/// where [`may_set`] allows it; refused with an error naming the variable
/// (or, where the table's cell is blank for the whole function, naming the
/// function and the state).
fn set_rules_per_variable<H: Machine>(fmu: &Fmu) {
    let mut failures = Vec::new();
    let mut checked = (0, 0);
    for &state in H::REACHABLE {
        let phase = H::phase(state);
        let mut r = H::reach(fmu, state);
        for v in fmu.vars.iter().filter(|v| v.is_float() || v.is_int()) {
            let fname = match v.ty {
                Ty::Int => format!(
                    "{}Set{}",
                    H::PREFIX,
                    if H::VERSION == Version::Fmi2 {
                        "Integer"
                    } else {
                        "Int32"
                    }
                ),
                _ => format!(
                    "{}Set{}",
                    H::PREFIX,
                    if H::VERSION == Version::Fmi2 {
                        "Real"
                    } else {
                        "Float64"
                    }
                ),
            };
            let blank = H::table()
                .iter()
                .find(|(n, row, _, _)| *n == fname && *row == Row::Table)
                .map_or(true, |(_, _, cells, _)| cell::<H>(cells, state) == '.');
            let expect = may_set(H::VERSION, phase, v) && !blank;
            // FMI 2.0 reads nothing in instantiated (a get there is refused).
            let x = if phase == Phase::Instantiated {
                v.starts()
            } else {
                match get_var(&mut r.s, v) {
                    (St::Ok, x) if x.iter().all(|x| x.is_finite()) => x,
                    _ => v.starts(),
                }
            };
            let from = r.s.logs().len();
            let st = set_var(&mut r.s, v, &x);
            if expect {
                checked.0 += 1;
                if st != St::Ok {
                    failures.push(format!(
                        "`{}` in {state}: {st:?}: {:?}",
                        v.name,
                        r.s.logs_since(from)
                    ));
                    r = H::reach(fmu, state);
                }
                continue;
            }
            checked.1 += 1;
            let named = if blank {
                r.s.error_names(from, &fname) && r.s.error_names(from, state)
            } else {
                r.s.logs_since(from)
                    .iter()
                    .any(|m| m.status == St::Error && names_var(&m.message, v))
            };
            let what = if blank {
                format!("{fname} and {state}")
            } else {
                v.name.clone()
            };
            if st != St::Error || !named {
                failures.push(format!(
                    "`{}` ({} {} {:?}) in {state}: {st:?}, want an error naming {what:?}: {:?}",
                    v.name,
                    v.causality,
                    v.variability,
                    v.initial,
                    r.s.logs_since(from)
                ));
            }
            r = H::reach(fmu, state);
        }
    }
    eprintln!(
        "{} ({}): {} sets accepted, {} refused as the rules say",
        fmu.name,
        H::LABEL,
        checked.0,
        checked.1
    );
    assert!(checked.0 > 0 && checked.1 > 0);
    assert!(
        failures.is_empty(),
        "{} ({}):\n{}",
        fmu.name,
        H::LABEL,
        failures.join("\n")
    );
}

/// In every reachable state but the error state: the FMU state can be
/// got, serialized, deserialized, set and freed (freeing sets the pointer
/// to NULL), the outputs read after are those before (from Initialization
/// Mode on), debug logging can be set, and reset answers OK.
fn fmu_state_calls_work_in_every_state<H: Machine>(fmu: &Fmu) {
    for &state in H::REACHABLE.iter().filter(|s| **s != "error") {
        let mut r = H::reach(fmu, state);
        let o = output(fmu).clone();
        let before = (state != H::INSTANTIATED).then(|| r.s.get_f64(&[o.vr], o.len));
        assert_eq!(
            r.s.set_debug_logging(true, &[]),
            St::Ok,
            "set debug logging in {state}"
        );
        let (st, mut p) = r.s.get_fmu_state();
        assert_eq!(st, St::Ok, "get FMU state in {state}: {}", r.s.log_text());
        let (st, bytes) = r.s.serialize(p);
        assert_eq!(st, St::Ok, "serialize in {state}");
        let (st, mut q) = r.s.deserialize(&bytes);
        assert_eq!(st, St::Ok, "deserialize in {state}: {}", r.s.log_text());
        assert_eq!(
            r.s.set_fmu_state(q),
            St::Ok,
            "set FMU state in {state}: {}",
            r.s.log_text()
        );
        assert_eq!(r.s.free_fmu_state(&mut q), St::Ok);
        assert_eq!(r.s.free_fmu_state(&mut p), St::Ok);
        assert!(p.is_null(), "free FMU state must set the pointer to NULL");
        if let Some((st, v)) = before {
            assert_eq!(st, St::Ok, "get output in {state}");
            assert!(
                v.iter().all(|x| x.is_finite()),
                "output not finite in {state}"
            );
            let (st, w) = r.s.get_f64(&[o.vr], o.len);
            assert_eq!(st, St::Ok);
            assert_eq!(
                bits(&w),
                bits(&v),
                "`{}` changed by the FMU state round trip in {state}",
                o.name
            );
        }
        assert_eq!(r.s.reset(), St::Ok, "reset in {state}: {}", r.s.log_text());
        r.s.free();
    }
}

/// The sequence of the standard's examples (4_2 of both versions; 3_2's
/// pseudocode, with the host's solver): debug logging, start values
/// written back, initialization with tolerance and stop time, outputs in
/// Initialization Mode, variable step sizes, an FMU state round trip, (in
/// Co-Simulation) a step past the stop time refused, reset, terminate,
/// final values, a second run identical to the first.
fn happy_path<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut s = H::instantiate(fmu, "happy");
    assert_eq!(
        s.set_debug_logging(true, &["logAll"]),
        St::Ok,
        "{}",
        s.log_text()
    );
    for v in fmu.vars.iter().filter(|v| v.causality == "parameter") {
        if v.is_float() || v.is_int() {
            assert_eq!(
                set_var(&mut s, v, &v.starts()),
                St::Ok,
                "start of `{}`: {}",
                v.name,
                s.log_text()
            );
        }
    }
    assert_eq!(
        s.enter_init(Some(1e-6), 0.0, Some(1.0)),
        St::Ok,
        "{}",
        s.log_text()
    );
    sc.apply(&mut s, 0.0);
    let v = sc.read(&mut s);
    assert!(
        v.iter().all(|x| x.is_finite()),
        "outputs in Initialization Mode {v:?}"
    );
    // FMI 2.0: every Real of <InitialUnknowns> can be read there (condition 2).
    if let Some(f2) = fmu.v2.as_ref() {
        let init: Vec<u32> = f2
            .md
            .initialUnknowns
            .iter()
            .map(|u| &f2.md.modelVariables[u.index as usize - 1])
            .filter(|v| v.variableType.name() == "Real")
            .map(|v| v.valueReference)
            .collect();
        let (st, v) = s.get_f64(&init, init.len());
        assert_eq!(
            st,
            St::Ok,
            "InitialUnknowns in Initialization Mode: {}",
            s.log_text()
        );
        assert!(v.iter().all(|x| x.is_finite()), "initial unknowns {v:?}");
    }
    assert_eq!(s.exit_init(), St::Ok, "{}", s.log_text());
    assert_eq!(s.begin_steps(), St::Ok, "{}", s.log_text());
    let mut t = 0.0;
    let steps = [1e-3, 2e-3, 5e-4, 1e-2, 1e-3];
    for (k, &h) in steps.iter().cycle().take(40).enumerate() {
        sc.apply(&mut s, t);
        if k == 20 {
            let (st, mut p) = s.get_fmu_state();
            assert_eq!(st, St::Ok);
            assert_eq!(s.step(t, h), St::Ok);
            assert_eq!(s.set_fmu_state(p), St::Ok, "back to t = {t}");
            assert_eq!(s.free_fmu_state(&mut p), St::Ok);
            sc.apply(&mut s, t);
        }
        assert_eq!(s.step(t, h), St::Ok, "step({t}, {h}): {}", s.log_text());
        t += h;
        let out = sc.read(&mut s);
        assert!(out.iter().all(|x| x.is_finite()), "outputs at {t}: {out:?}");
        if let Some((st, ts)) = s.time() {
            assert_eq!(st, St::Ok);
            assert!((ts - t).abs() <= 1e-12 * t.max(1.0), "time {ts} vs {t}");
        }
    }
    if H::KIND == Kind::CoSimulation {
        assert_eq!(
            s.step(t, 1.0),
            St::Error,
            "a step past stopTime = 1 must fail"
        );
    }
    assert_eq!(s.reset(), St::Ok);
    let first = sc.run(&mut s, H, 5);
    assert_eq!(s.terminate(), St::Ok, "{}", s.log_text());
    assert_eq!(sc.read(&mut s), first[4], "final values after terminate");
    assert_eq!(s.reset(), St::Ok);
    assert_bit_identical(&first, &sc.run(&mut s, H, 5), "second run after reset");
    assert_eq!(s.terminate(), St::Ok);
    s.free();
}

// ------------------------------------------------------- FMI 2.0 tables

/// FMI 2.0's calls by name, for both interfaces' tables.
fn fmi2_call<H: Fmi2Raw + Machine>(name: &str) -> Call<H> {
    fn status<H: Fmi2Raw>(
        r: &mut Reached<H>,
        f: impl FnOnce(&mut fmu_common::Slave) -> fmu_common::St,
    ) -> St {
        f(r.s.s2()).into()
    }
    // A function the library does not export (a Co-Simulation-only FMU
    // need not export Model Exchange's) answers NOT_EXPORTED.
    macro_rules! raw {
        ($r:ident . $f:ident ( $($arg:expr),* )) => {{
            let s2 = $r.s.s2();
            let (bd, c) = (s2.binding(), s2.component());
            if bd.$f.is_err() {
                NOT_EXPORTED
            } else {
                // SAFETY: a live instance; every pointer points to a live
                // buffer of the length passed beside it.
                St::from(fmu_common::St::from(unsafe { bd.$f(c $(, $arg)*) }))
            }
        }};
    }
    match name {
        "fmi2SetDebugLogging" => |_, r| r.s.set_debug_logging(true, &[]),
        "fmi2SetupExperiment" => |_, r| status(r, |s| s.setup_experiment(None, 0.0, None)),
        "fmi2EnterInitializationMode" => |_, r| status(r, |s| s.enter_init()),
        "fmi2ExitInitializationMode" => |_, r| r.s.exit_init(),
        "fmi2Terminate" => |_, r| r.s.terminate(),
        "fmi2Reset" => |_, r| r.s.reset(),
        "fmi2GetReal" => |f, r| r.s.get_f64(&[output(f).vr], 1).0,
        "fmi2GetInteger" => |f, r| r.s.get_i32(&[f.select("parameter", Ty::Int)[0].vr], 1).0,
        "fmi2GetBoolean" => |_, r| status(r, |s| s.get_boolean(&[]).0),
        "fmi2GetString" => |_, r| status(r, |s| s.get_string(&[]).0),
        "fmi2SetReal" => |f, r| {
            let v = settable(f, Ty::Float, Version::Fmi2, r.phase).clone();
            set_var(&mut r.s, &v, &v.starts())
        },
        "fmi2SetInteger" => |f, r| {
            let v = settable(f, Ty::Int, Version::Fmi2, r.phase).clone();
            set_var(&mut r.s, &v, &v.starts())
        },
        "fmi2SetBoolean" => |_, r| status(r, |s| s.set_boolean(&[], &[])),
        "fmi2SetString" => |_, r| status(r, |s| s.set_string(&[], &[])),
        "fmi2GetFMUstate" => |_, r| {
            let (st, mut p) = r.s.get_fmu_state();
            let _ = r.s.free_fmu_state(&mut p);
            st
        },
        "fmi2SetFMUstate" => |_, r| with_state(r, |s, p| s.set_fmu_state(p)),
        "fmi2FreeFMUstate" => |_, r| with_state(r, |s, p| s.free_fmu_state(&mut { p })),
        "fmi2SerializedFMUstateSize" => |_, r| {
            with_state(r, |s, p| {
                s.s2().serialized_size(fmu_common::StatePtr(p.0)).0.into()
            })
        },
        "fmi2SerializeFMUstate" => |_, r| with_state(r, |s, p| s.serialize(p).0),
        "fmi2DeSerializeFMUstate" => |_, r| {
            let bytes = r.state_bytes();
            let (st, mut p) = r.s.deserialize(&bytes);
            let _ = r.s.free_fmu_state(&mut p);
            st
        },
        "fmi2GetDirectionalDerivative" => |f, r| {
            let (unknown, known) = if f.derivative_vrs.is_empty() || H::KIND == Kind::CoSimulation {
                (vec![output(f).vr], vec![f.select("input", Ty::Float)[0].vr])
            } else {
                (vec![f.derivative_vrs[0]], vec![f.state_vrs[0]])
            };
            status(r, |s| s.get_directional_derivative(&unknown, &known))
        },
        "fmi2SetRealInputDerivatives" => |f, r| {
            status(r, |s| {
                s.set_real_input_derivatives(&[f.select("input", Ty::Float)[0].vr])
            })
        },
        "fmi2GetRealOutputDerivatives" => {
            |f, r| status(r, |s| s.get_real_output_derivatives(&[output(f).vr]))
        }
        "fmi2DoStep" => |_, r| {
            let t = r.t;
            status(r, |s| s.do_step(t, H))
        },
        "fmi2CancelStep" => |_, r| status(r, |s| s.cancel_step()),
        "fmi2GetStatus" => {
            |_, r| status(r, |s| s.get_status(b2::fmi2StatusKind_fmi2DoStepStatus).0)
        }
        "fmi2GetRealStatus" => |_, r| {
            status(r, |s| {
                s.get_real_status(b2::fmi2StatusKind_fmi2LastSuccessfulTime)
                    .0
            })
        },
        "fmi2GetIntegerStatus" => |_, r| {
            status(r, |s| {
                s.get_integer_status(b2::fmi2StatusKind_fmi2LastSuccessfulTime)
                    .0
            })
        },
        "fmi2GetBooleanStatus" => |_, r| {
            status(r, |s| {
                s.get_boolean_status(b2::fmi2StatusKind_fmi2Terminated).0
            })
        },
        "fmi2GetStringStatus" => |_, r| {
            status(r, |s| {
                s.get_string_status(b2::fmi2StatusKind_fmi2PendingStatus)
            })
        },
        "fmi2EnterEventMode" => |_, r| raw!(r.fmi2EnterEventMode()),
        "fmi2NewDiscreteStates" => |_, r| {
            let mut e = b2::fmi2EventInfo {
                newDiscreteStatesNeeded: 0,
                terminateSimulation: 0,
                nominalsOfContinuousStatesChanged: 0,
                valuesOfContinuousStatesChanged: 0,
                nextEventTimeDefined: 0,
                nextEventTime: 0.0,
            };
            raw!(r.fmi2NewDiscreteStates(&mut e))
        },
        "fmi2EnterContinuousTimeMode" => |_, r| raw!(r.fmi2EnterContinuousTimeMode()),
        "fmi2CompletedIntegratorStep" => |_, r| {
            let (mut a, mut b) = (0, 0);
            raw!(r.fmi2CompletedIntegratorStep(1, &mut a, &mut b))
        },
        "fmi2SetTime" => |_, r| {
            let t = r.t;
            raw!(r.fmi2SetTime(t))
        },
        "fmi2SetContinuousStates" => |f, r| {
            // The current states where they can be read, else the starts.
            let n = f.state_vrs.len().max(1);
            let mut x: Vec<f64> = f
                .state_vrs
                .iter()
                .map(|&vr| f.float_of(vr).starts()[0])
                .collect();
            x.resize(n, 0.0);
            if r.phase == Phase::ContinuousTime {
                assert_eq!(raw!(r.fmi2GetContinuousStates(x.as_mut_ptr(), n)), St::Ok);
            }
            raw!(r.fmi2SetContinuousStates(x.as_ptr(), n))
        },
        "fmi2GetEventIndicators" => |f, r| {
            let n = nz(f).max(1);
            let mut z = vec![0.0; n];
            raw!(r.fmi2GetEventIndicators(z.as_mut_ptr(), n))
        },
        "fmi2GetContinuousStates" => |f, r| {
            let n = f.state_vrs.len().max(1);
            let mut x = vec![0.0; n];
            raw!(r.fmi2GetContinuousStates(x.as_mut_ptr(), n))
        },
        "fmi2GetDerivatives" => |f, r| {
            let n = f.state_vrs.len().max(1);
            let mut x = vec![0.0; n];
            raw!(r.fmi2GetDerivatives(x.as_mut_ptr(), n))
        },
        "fmi2GetNominalsOfContinuousStates" => |f, r| {
            let n = f.state_vrs.len().max(1);
            let mut x = vec![0.0; n];
            raw!(r.fmi2GetNominalsOfContinuousStates(x.as_mut_ptr(), n))
        },
        other => panic!("no call for {other}"),
    }
}

/// What a call of a function the library does not export answers.
const NOT_EXPORTED: St = St::Other(u32::MAX);

fn nz(fmu: &Fmu) -> usize {
    let xml = &fmu.v2.as_ref().expect("FMI 2.0").xml;
    let doc = roxmltree::Document::parse(xml).expect("XML");
    doc.root_element()
        .attribute("numberOfEventIndicators")
        .map_or(0, |n| n.parse().expect("number"))
}

impl<H: Host> Reached<H> {
    /// A serialized state of this instance (taken now).
    fn state_bytes(&mut self) -> Vec<u8> {
        let (st, mut p) = self.s.get_fmu_state();
        assert_eq!(st, St::Ok, "get FMU state: {}", self.s.log_text());
        let (st, bytes) = self.s.serialize(p);
        assert_eq!(st, St::Ok);
        let _ = self.s.free_fmu_state(&mut p);
        bytes
    }
}

/// `f` on a state of the instance taken now (freed after, unless `f`
/// frees it).
fn with_state<H: Host>(r: &mut Reached<H>, f: impl FnOnce(&mut H, StatePtr) -> St) -> St {
    let (st, p) = r.s.get_fmu_state();
    assert_eq!(st, St::Ok, "get FMU state: {}", r.s.log_text());
    f(&mut r.s, p)
}

/// The FMI 2.0 rows: name and cells, columns as the tables print them.
/// 4_2 (Co-Simulation): start, instantiated, Initialization Mode,
/// stepComplete, stepInProgress, stepFailed, stepCanceled, terminated,
/// error (the fatal column's cells are not printed).
const FMI2_CS: &[(&str, &str)] = &[
    ("fmi2SetDebugLogging", ". x x x x x x x x"),
    ("fmi2SetupExperiment", ". x . . . . . . ."),
    ("fmi2EnterInitializationMode", ". x . . . . . . ."),
    ("fmi2ExitInitializationMode", ". . x . . . . . ."),
    ("fmi2Terminate", ". . . x . x . . ."),
    ("fmi2Reset", ". x x x . x x x x"),
    ("fmi2GetReal", ". . 2 x . 8 7 x 7"),
    ("fmi2GetInteger", ". . 2 x . 8 7 x 7"),
    ("fmi2GetBoolean", ". . 2 x . 8 7 x 7"),
    ("fmi2GetString", ". . 2 x . 8 7 x 7"),
    ("fmi2SetReal", ". 1 3 6 . . . . ."),
    ("fmi2SetInteger", ". 1 3 6 . . . . ."),
    ("fmi2SetBoolean", ". 1 3 6 . . . . ."),
    ("fmi2SetString", ". 1 3 6 . . . . ."),
    ("fmi2GetFMUstate", ". x x x . 8 7 x 7"),
    ("fmi2SetFMUstate", ". x x x . x x x x"),
    ("fmi2FreeFMUstate", ". x x x . x x x x"),
    ("fmi2SerializedFMUstateSize", ". x x x . x x x x"),
    ("fmi2SerializeFMUstate", ". x x x . x x x x"),
    ("fmi2DeSerializeFMUstate", ". x x x . x x x x"),
    ("fmi2GetDirectionalDerivative", ". . x x . 8 7 x 7"),
    ("fmi2SetRealInputDerivatives", ". x x x . . . . ."),
    ("fmi2GetRealOutputDerivatives", ". . . x . 8 x x 7"),
    ("fmi2DoStep", ". . . x . . . . ."),
    ("fmi2CancelStep", ". . . . x . . . ."),
    ("fmi2GetStatus", ". . . x x x . x ."),
    ("fmi2GetRealStatus", ". . . x x x . x ."),
    ("fmi2GetIntegerStatus", ". . . x x x . x ."),
    ("fmi2GetBooleanStatus", ". . . x x x . x ."),
    ("fmi2GetStringStatus", ". . . x x x . x ."),
];

/// 3_2 (Model Exchange): start, instantiated, Initialization Mode, Event
/// Mode, Continuous-Time Mode, terminated, error (fatal not printed).
/// fmi2SetTime's 8 in Event Mode is "only for a Pure Discrete-Time FMU":
/// blank for an FMU with continuous states, as here.
const FMI2_ME: &[(&str, &str)] = &[
    ("fmi2SetDebugLogging", ". x x x x x x"),
    ("fmi2SetupExperiment", ". x . . . . ."),
    ("fmi2EnterInitializationMode", ". x . . . . ."),
    ("fmi2ExitInitializationMode", ". . x . . . ."),
    ("fmi2Terminate", ". . . x x . ."),
    ("fmi2Reset", ". x x x x x x"),
    ("fmi2GetReal", ". . 2 x x x 7"),
    ("fmi2GetInteger", ". . 2 x x x 7"),
    ("fmi2GetBoolean", ". . 2 x x x 7"),
    ("fmi2GetString", ". . 2 x x x 7"),
    ("fmi2SetReal", ". 1 3 4 5 . ."),
    ("fmi2SetInteger", ". 1 3 4 . . ."),
    ("fmi2SetBoolean", ". 1 3 4 . . ."),
    ("fmi2SetString", ". 1 3 4 . . ."),
    ("fmi2GetFMUstate", ". x x x x x 7"),
    ("fmi2SetFMUstate", ". x x x x x x"),
    ("fmi2FreeFMUstate", ". x x x x x x"),
    ("fmi2SerializedFMUstateSize", ". x x x x x x"),
    ("fmi2SerializeFMUstate", ". x x x x x x"),
    ("fmi2DeSerializeFMUstate", ". x x x x x x"),
    ("fmi2GetDirectionalDerivative", ". . x x x x 7"),
    ("fmi2EnterEventMode", ". . . x x . ."),
    ("fmi2NewDiscreteStates", ". . . x . . ."),
    ("fmi2EnterContinuousTimeMode", ". . . x . . ."),
    ("fmi2CompletedIntegratorStep", ". . . . x . ."),
    ("fmi2SetTime", ". . . . x . ."),
    ("fmi2SetContinuousStates", ". . . . x . ."),
    ("fmi2GetEventIndicators", ". . x x x x 7"),
    ("fmi2GetContinuousStates", ". . x x x x 7"),
    ("fmi2GetDerivatives", ". . x x x x 7"),
    ("fmi2GetNominalsOfContinuousStates", ". x x x x x 7"),
];

/// The rows of `own`, then the other table's own functions as rows of
/// the other interface (the functions both tables list are common).
fn fmi2_rows<H: Fmi2Raw + Machine>(
    own: &'static [(&'static str, &'static str)],
    other: &'static [(&'static str, &'static str)],
) -> Vec<(&'static str, Row, &'static str, Call<H>)> {
    let blank: &'static str = Box::leak(vec!["."; H::COLUMNS.len()].join(" ").into_boxed_str());
    own.iter()
        .map(|(n, c)| (*n, Row::Table, *c, fmi2_call::<H>(n)))
        .chain(
            other
                .iter()
                .filter(|(n, _)| !own.iter().any(|(m, _)| m == n))
                .map(|(n, _)| (*n, Row::OtherInterface, blank, fmi2_call::<H>(n))),
        )
        .collect()
}

fn fmi2_reach<H: Host>(fmu: &Fmu, state: &str, phase: Phase) -> Reached<H> {
    let sc = Scenario::new(fmu);
    let mut s = H::instantiate(fmu, state);
    let mut t = 0.0;
    match state {
        "instantiated" => {}
        "Initialization Mode" => {
            assert_eq!(s.enter_init(None, 0.0, None), St::Ok, "{}", s.log_text());
        }
        "Event Mode" => {
            assert_eq!(s.enter_init(None, 0.0, None), St::Ok, "{}", s.log_text());
            sc.apply(&mut s, 0.0);
            assert_eq!(s.exit_init(), St::Ok, "{}", s.log_text());
        }
        "stepComplete" | "Continuous-Time Mode" | "terminated" | "error" => {
            sc.run(&mut s, H, 1);
            t = H;
            if state == "terminated" {
                assert_eq!(s.terminate(), St::Ok, "{}", s.log_text());
            }
            if state == "error" {
                // An unknown value reference answers fmi2Error, which puts
                // the instance into the error state (2_1).
                assert_eq!(s.set_f64(&[fmu.unknown_vr()], &[0.0]), St::Error);
            }
        }
        other => panic!("{other} is not reachable"),
    }
    Reached { s, t, phase }
}

fn fmi2_probes<H: Fmi2Raw + Machine>() -> Vec<(&'static str, Call<H>)> {
    [
        "fmi2ExitInitializationMode",
        "fmi2Terminate",
        "fmi2EnterInitializationMode",
    ]
    .into_iter()
    .map(|n| (n, fmi2_call::<H>(n)))
    .collect()
}

impl Machine for Fmi2Cs {
    const COLUMNS: &'static [&'static str] = &[
        "start",
        "instantiated",
        "Initialization Mode",
        "stepComplete",
        "stepInProgress",
        "stepFailed",
        "stepCanceled",
        "terminated",
        "error",
    ];
    /// stepInProgress and stepCanceled need an asynchronous doStep
    /// (canRunAsynchronuously = false), stepFailed a doStep answering
    /// fmi2Discard, which these FMUs never do.
    const REACHABLE: &'static [&'static str] = &[
        "instantiated",
        "Initialization Mode",
        "stepComplete",
        "terminated",
        "error",
    ];
    fn table() -> Vec<(&'static str, Row, &'static str, Call<Self>)> {
        fmi2_rows::<Self>(FMI2_CS, FMI2_ME)
    }
    fn reach(fmu: &Fmu, state: &str) -> Reached<Self> {
        fmi2_reach(fmu, state, Self::phase(state))
    }
    fn phase(state: &str) -> Phase {
        match state {
            "instantiated" => Phase::Instantiated,
            "Initialization Mode" => Phase::InitMode,
            "stepComplete" => Phase::Stepping,
            "terminated" => Phase::Terminated,
            _ => Phase::Error,
        }
    }
    fn probes() -> Vec<(&'static str, Call<Self>)> {
        let mut p = fmi2_probes::<Self>();
        p.push(("fmi2DoStep", fmi2_call::<Self>("fmi2DoStep")));
        p
    }
}

impl Machine for Fmi2Me {
    const COLUMNS: &'static [&'static str] = &[
        "start",
        "instantiated",
        "Initialization Mode",
        "Event Mode",
        "Continuous-Time Mode",
        "terminated",
        "error",
    ];
    const REACHABLE: &'static [&'static str] = &[
        "instantiated",
        "Initialization Mode",
        "Event Mode",
        "Continuous-Time Mode",
        "terminated",
        "error",
    ];
    fn table() -> Vec<(&'static str, Row, &'static str, Call<Self>)> {
        fmi2_rows::<Self>(FMI2_ME, FMI2_CS)
    }
    fn reach(fmu: &Fmu, state: &str) -> Reached<Self> {
        fmi2_reach(fmu, state, Self::phase(state))
    }
    fn phase(state: &str) -> Phase {
        match state {
            "instantiated" => Phase::Instantiated,
            "Initialization Mode" => Phase::InitMode,
            "Event Mode" => Phase::EventMode,
            "Continuous-Time Mode" => Phase::ContinuousTime,
            "terminated" => Phase::Terminated,
            _ => Phase::Error,
        }
    }
    fn probes() -> Vec<(&'static str, Call<Self>)> {
        let mut p = fmi2_probes::<Self>();
        p.push(("fmi2SetTime", fmi2_call::<Self>("fmi2SetTime")));
        p
    }
}

// ------------------------------------------------------- FMI 3.0 table

/// FMI 3.0's Co-Simulation functions with the reachable states in which
/// 2_3 and 4_2 list them as allowed, columns Instantiated, Initialization
/// Mode, Step Mode, Terminated (Configuration, Reconfiguration, Event and
/// Intermediate Update Mode cannot be entered: no structural parameter,
/// `hasEventMode="false"`, no intermediate update). fmi3Terminate belongs
/// to the super state Initialized (Step Mode here); fmi3Set{VariableType}
/// is listed in every state but Terminated (per variable: `may_set`).
fn fmi3_table<H: Fmi3Raw + Machine>() -> Vec<(&'static str, Row, &'static str, Call<H>)> {
    let me = H::KIND == Kind::ModelExchange;
    let blank: &'static str = Box::leak(vec!["."; H::COLUMNS.len()].join(" ").into_boxed_str());
    // A row of both interfaces: Co-Simulation's cells, Model Exchange's.
    let t = |name: &'static str, cs: &'static str, mec: &'static str, call: Call<H>| {
        (name, Row::Table, if me { mec } else { cs }, call)
    };
    // A function of one interface only: absent on the other.
    let c = |name: &'static str, cs: &'static str, call: Call<H>| {
        if me {
            (name, Row::Absent, blank, call)
        } else {
            (name, Row::Table, cs, call)
        }
    };
    let m = |name: &'static str, mec: &'static str, call: Call<H>| {
        if me {
            (name, Row::Table, mec, call)
        } else {
            (name, Row::Absent, blank, call)
        }
    };
    // Declared absent on both (capabilities, interfaces, clocks).
    let a = |name: &'static str, call: Call<H>| (name, Row::Absent, blank, call);
    macro_rules! raw {
        ($r:ident . $f:ident ( $($arg:expr),* )) => {{
            let s3 = $r.s.s3();
            let (bd, inst) = (s3.binding(), s3.instance());
            // SAFETY: a live instance; every pointer points to a live
            // buffer of the length passed beside it.
            St::from(fmu3_common::St::from(unsafe { bd.$f(inst $(, $arg)*) }))
        }};
    }
    fn set3<H: Host>(f: &Fmu, r: &mut Reached<H>, ty: Ty) -> St {
        let v = settable(f, ty, Version::Fmi3, r.phase).clone();
        set_var(&mut r.s, &v, &v.starts())
    }
    vec![
        t("fmi3SetDebugLogging", "x x x x", "x x x x x", |_, r| {
            r.s.set_debug_logging(true, &[])
        }),
        t(
            "fmi3EnterInitializationMode",
            "x . . .",
            "x . . . .",
            |_, r| r.s.enter_init(None, 0.0, None),
        ),
        t(
            "fmi3ExitInitializationMode",
            ". x . .",
            ". x . . .",
            |_, r| r.s.exit_init(),
        ),
        c("fmi3DoStep", ". . x .", |_, r| {
            let t = r.t;
            r.s.s3().do_step(t, H).into()
        }),
        t("fmi3Terminate", ". . x .", ". . x x .", |_, r| {
            r.s.terminate()
        }),
        t("fmi3Reset", "x x x x", "x x x x x", |_, r| r.s.reset()),
        t("fmi3GetFloat64", "x x x x", "x x x x x", |f, r| {
            let o = output(f).clone();
            r.s.get_f64(&[o.vr], o.len).0
        }),
        t("fmi3GetInt32", "x x x x", "x x x x x", |f, r| {
            let p = f.select("parameter", Ty::Int)[0].clone();
            r.s.get_i32(&[p.vr], p.len).0
        }),
        t("fmi3GetFloat32", "x x x x", "x x x x x", |_, r| {
            r.s.s3().get_f32(&[], 0).0.into()
        }),
        t("fmi3GetInt8", "x x x x", "x x x x x", |_, r| {
            r.s.s3().get_i8(&[], 0).0.into()
        }),
        t("fmi3GetUInt8", "x x x x", "x x x x x", |_, r| {
            r.s.s3().get_u8(&[], 0).0.into()
        }),
        t("fmi3GetInt16", "x x x x", "x x x x x", |_, r| {
            r.s.s3().get_i16(&[], 0).0.into()
        }),
        t("fmi3GetUInt16", "x x x x", "x x x x x", |_, r| {
            r.s.s3().get_u16(&[], 0).0.into()
        }),
        t("fmi3GetUInt32", "x x x x", "x x x x x", |_, r| {
            r.s.s3().get_u32(&[], 0).0.into()
        }),
        t("fmi3GetInt64", "x x x x", "x x x x x", |_, r| {
            r.s.s3().get_i64(&[], 0).0.into()
        }),
        t("fmi3GetUInt64", "x x x x", "x x x x x", |_, r| {
            r.s.s3().get_u64(&[], 0).0.into()
        }),
        t("fmi3GetBoolean", "x x x x", "x x x x x", |_, r| {
            r.s.s3().get_bool(&[], 0).0.into()
        }),
        t("fmi3GetString", "x x x x", "x x x x x", |_, r| {
            r.s.s3().get_string(&[], 0).0.into()
        }),
        t("fmi3GetBinary", "x x x x", "x x x x x", |_, r| {
            r.s.s3().get_binary(&[], 0).into()
        }),
        t("fmi3SetFloat64", "x x x .", "x x x x .", |f, r| {
            set3(f, r, Ty::Float)
        }),
        t("fmi3SetInt32", "x x x .", "x x x x .", |f, r| {
            set3(f, r, Ty::Int)
        }),
        t("fmi3SetFloat32", "x x x .", "x x x x .", |_, r| {
            r.s.s3().set_f32(&[], &[]).into()
        }),
        t("fmi3SetInt8", "x x x .", "x x x x .", |_, r| {
            r.s.s3().set_i8(&[], &[]).into()
        }),
        t("fmi3SetUInt8", "x x x .", "x x x x .", |_, r| {
            r.s.s3().set_u8(&[], &[]).into()
        }),
        t("fmi3SetInt16", "x x x .", "x x x x .", |_, r| {
            r.s.s3().set_i16(&[], &[]).into()
        }),
        t("fmi3SetUInt16", "x x x .", "x x x x .", |_, r| {
            r.s.s3().set_u16(&[], &[]).into()
        }),
        t("fmi3SetUInt32", "x x x .", "x x x x .", |_, r| {
            r.s.s3().set_u32(&[], &[]).into()
        }),
        t("fmi3SetInt64", "x x x .", "x x x x .", |_, r| {
            r.s.s3().set_i64(&[], &[]).into()
        }),
        t("fmi3SetUInt64", "x x x .", "x x x x .", |_, r| {
            r.s.s3().set_u64(&[], &[]).into()
        }),
        t("fmi3SetBoolean", "x x x .", "x x x x .", |_, r| {
            r.s.s3().set_bool(&[], &[]).into()
        }),
        t("fmi3SetString", "x x x .", "x x x x .", |_, r| {
            r.s.s3().set_string(&[], &[]).into()
        }),
        t("fmi3SetBinary", "x x x .", "x x x x .", |_, r| {
            r.s.s3().set_binary(&[], &[]).into()
        }),
        t("fmi3GetFMUState", "x x x x", "x x x x x", |_, r| {
            let (st, mut p) = r.s.get_fmu_state();
            let _ = r.s.free_fmu_state(&mut p);
            st
        }),
        t("fmi3SetFMUState", "x x x x", "x x x x x", |_, r| {
            with_state(r, |s, p| s.set_fmu_state(p))
        }),
        t("fmi3FreeFMUState", "x x x x", "x x x x x", |_, r| {
            with_state(r, |s, p| s.free_fmu_state(&mut { p }))
        }),
        t(
            "fmi3SerializedFMUStateSize",
            "x x x x",
            "x x x x x",
            |_, r| {
                with_state(r, |s, p| {
                    s.s3().serialized_size(fmu3_common::StatePtr(p.0)).0.into()
                })
            },
        ),
        t("fmi3SerializeFMUState", "x x x x", "x x x x x", |_, r| {
            with_state(r, |s, p| s.serialize(p).0)
        }),
        t("fmi3DeserializeFMUState", "x x x x", "x x x x x", |_, r| {
            let bytes = r.state_bytes();
            let (st, mut p) = r.s.deserialize(&bytes);
            let _ = r.s.free_fmu_state(&mut p);
            st
        }),
        // Model Exchange (another interface: this is a Co-Simulation
        // instance, whether the archive declares <ModelExchange> or not).
        m("fmi3EnterContinuousTimeMode", ". . x . .", |_, r| {
            raw!(r.fmi3EnterContinuousTimeMode())
        }),
        m("fmi3CompletedIntegratorStep", ". . . x .", |_, r| {
            let (mut a, mut b) = (false, false);
            raw!(r.fmi3CompletedIntegratorStep(true, &mut a, &mut b))
        }),
        m("fmi3SetTime", ". . . x .", |_, r| {
            let t = r.t;
            raw!(r.fmi3SetTime(t))
        }),
        m("fmi3SetContinuousStates", ". . . x .", |f, r| {
            let n = f.state_names.len().max(1);
            let mut x = vec![0.0; n];
            if r.phase == Phase::ContinuousTime {
                assert_eq!(raw!(r.fmi3GetContinuousStates(x.as_mut_ptr(), n)), St::Ok);
            }
            raw!(r.fmi3SetContinuousStates(x.as_ptr(), n))
        }),
        m("fmi3GetContinuousStateDerivatives", ". x x x x", |f, r| {
            let n = f.state_names.len().max(1);
            let mut x = vec![0.0; n];
            raw!(r.fmi3GetContinuousStateDerivatives(x.as_mut_ptr(), n))
        }),
        m("fmi3GetEventIndicators", ". x x x x", |f, r| {
            let n = (f.event_indicators).max(1);
            let mut x = vec![0.0; n];
            raw!(r.fmi3GetEventIndicators(x.as_mut_ptr(), n))
        }),
        m("fmi3GetContinuousStates", ". x x x x", |f, r| {
            let n = (f.state_names.len()).max(1);
            let mut x = vec![0.0; n];
            raw!(r.fmi3GetContinuousStates(x.as_mut_ptr(), n))
        }),
        m("fmi3GetNominalsOfContinuousStates", ". x x x x", |f, r| {
            let n = (f.state_names.len()).max(1);
            let mut x = vec![0.0; n];
            raw!(r.fmi3GetNominalsOfContinuousStates(x.as_mut_ptr(), n))
        }),
        m("fmi3GetNumberOfEventIndicators", "x . x . .", |_, r| {
            let mut n = 0usize;
            raw!(r.fmi3GetNumberOfEventIndicators(&mut n))
        }),
        m("fmi3GetNumberOfContinuousStates", "x . x . .", |_, r| {
            let mut n = 0usize;
            raw!(r.fmi3GetNumberOfContinuousStates(&mut n))
        }),
        // Scheduled Execution (no <ScheduledExecution>).
        a("fmi3ActivateModelPartition", |_, r| {
            raw!(r.fmi3ActivateModelPartition(1, 0.0))
        }),
        // Clocks (none declared): asked about the vr of a real variable.
        a("fmi3GetClock", |_, r| {
            let mut v = [false];
            raw!(r.fmi3GetClock([1u32].as_ptr(), 1, v.as_mut_ptr()))
        }),
        a("fmi3SetClock", |_, r| {
            raw!(r.fmi3SetClock([1u32].as_ptr(), 1, [true].as_ptr()))
        }),
        a("fmi3GetIntervalDecimal", |_, r| {
            let (mut v, mut q) = ([0.0], [0u32]);
            raw!(r.fmi3GetIntervalDecimal([1u32].as_ptr(), 1, v.as_mut_ptr(), q.as_mut_ptr()))
        }),
        a("fmi3GetIntervalFraction", |_, r| {
            let (mut a, mut b, mut q) = ([0u64], [0u64], [0u32]);
            raw!(r.fmi3GetIntervalFraction(
                [1u32].as_ptr(),
                1,
                a.as_mut_ptr(),
                b.as_mut_ptr(),
                q.as_mut_ptr()
            ))
        }),
        a("fmi3GetShiftDecimal", |_, r| {
            let mut v = [0.0];
            raw!(r.fmi3GetShiftDecimal([1u32].as_ptr(), 1, v.as_mut_ptr()))
        }),
        a("fmi3GetShiftFraction", |_, r| {
            let (mut a, mut b) = ([0u64], [0u64]);
            raw!(r.fmi3GetShiftFraction([1u32].as_ptr(), 1, a.as_mut_ptr(), b.as_mut_ptr()))
        }),
        a("fmi3SetIntervalDecimal", |_, r| {
            raw!(r.fmi3SetIntervalDecimal([1u32].as_ptr(), 1, [0.1].as_ptr()))
        }),
        a("fmi3SetIntervalFraction", |_, r| {
            raw!(r.fmi3SetIntervalFraction([1u32].as_ptr(), 1, [1u64].as_ptr(), [10u64].as_ptr()))
        }),
        a("fmi3SetShiftDecimal", |_, r| {
            raw!(r.fmi3SetShiftDecimal([1u32].as_ptr(), 1, [0.1].as_ptr()))
        }),
        a("fmi3SetShiftFraction", |_, r| {
            raw!(r.fmi3SetShiftFraction([1u32].as_ptr(), 1, [1u64].as_ptr(), [10u64].as_ptr()))
        }),
        // providesPerElementDependencies="false".
        a("fmi3GetNumberOfVariableDependencies", |f, r| {
            let mut n = 0usize;
            let vr = output(f).vr;
            raw!(r.fmi3GetNumberOfVariableDependencies(vr, &mut n))
        }),
        a("fmi3GetVariableDependencies", |f, r| {
            let (mut a, mut b, mut c, mut d) = ([0usize; 4], [0u32; 4], [0usize; 4], [0u32; 4]);
            let vr = output(f).vr;
            raw!(r.fmi3GetVariableDependencies(
                vr,
                a.as_mut_ptr(),
                b.as_mut_ptr(),
                c.as_mut_ptr(),
                d.as_mut_ptr(),
                4
            ))
        }),
        // providesDirectionalDerivatives / providesAdjointDerivatives="false"
        // in <CoSimulation>.
        m("fmi3GetDirectionalDerivative", ". x x x x", |f, r| {
            if f.state_vrs.is_empty() || H::KIND == Kind::CoSimulation {
                let (o, i) = (output(f).clone(), f.select("input", Ty::Float)[0].clone());
                return r
                    .s
                    .s3()
                    .get_directional_derivative(&[o.vr], &[i.vr], o.len)
                    .into();
            }
            let known = [f.state_vrs[0]];
            let seed = vec![1.0; f.float_of(known[0]).len];
            let mut out = vec![0.0; f.state_names.len()];
            let unknown = f.derivative_vrs.clone();
            raw!(r.fmi3GetDirectionalDerivative(
                unknown.as_ptr(),
                unknown.len(),
                known.as_ptr(),
                1,
                seed.as_ptr(),
                seed.len(),
                out.as_mut_ptr(),
                out.len()
            ))
        }),
        a("fmi3GetAdjointDerivative", |f, r| {
            let (o, i) = (output(f).clone(), f.select("input", Ty::Float)[0].clone());
            r.s.s3()
                .get_adjoint_derivative(&[o.vr], &[i.vr], o.len)
                .into()
        }),
        // maxOutputDerivativeOrder="0".
        a("fmi3GetOutputDerivatives", |f, r| {
            let o = output(f).clone();
            r.s.s3().get_output_derivatives(&[o.vr], o.len).into()
        }),
        // hasEventMode="false", eventModeUsed = false: Event Mode cannot
        // be entered, so neither can its functions be called.
        m("fmi3EnterEventMode", ". . . x .", |_, r| {
            r.s.s3().enter_event_mode().into()
        }),
        a("fmi3EnterStepMode", |_, r| {
            r.s.s3().enter_step_mode().into()
        }),
        a("fmi3EvaluateDiscreteStates", |_, r| {
            r.s.s3().evaluate_discrete_states().into()
        }),
        m("fmi3UpdateDiscreteStates", ". . x . .", |_, r| {
            r.s.s3().update_discrete_states().into()
        }),
        // No structural parameter (2_3: "must not be called if the FMU
        // contains no structural parameter"); nor can Configuration Mode
        // be left without being entered.
        a("fmi3EnterConfigurationMode", |_, r| {
            r.s.s3().enter_configuration_mode().into()
        }),
        a("fmi3ExitConfigurationMode", |_, r| {
            r.s.s3().exit_configuration_mode().into()
        }),
    ]
}

fn fmi3_reach<H: Host>(fmu: &Fmu, state: &str, phase: Phase) -> Reached<H> {
    let sc = Scenario::new(fmu);
    let mut s = H::instantiate(fmu, state);
    let mut t = 0.0;
    match state {
        "Instantiated" => {}
        "Initialization Mode" => {
            assert_eq!(s.enter_init(None, 0.0, None), St::Ok, "{}", s.log_text());
        }
        "Event Mode" => {
            assert_eq!(s.enter_init(None, 0.0, None), St::Ok, "{}", s.log_text());
            sc.apply(&mut s, 0.0);
            assert_eq!(s.exit_init(), St::Ok, "{}", s.log_text());
        }
        "Step Mode" | "Continuous-Time Mode" | "Terminated" => {
            sc.run(&mut s, H, 1);
            t = H;
            if state == "Terminated" {
                assert_eq!(s.terminate(), St::Ok, "{}", s.log_text());
            }
        }
        other => panic!("{other} is not reachable"),
    }
    Reached { s, t, phase }
}

fn fmi3_phase(state: &str) -> Phase {
    match state {
        "Instantiated" => Phase::Instantiated,
        "Initialization Mode" => Phase::InitMode,
        "Step Mode" => Phase::Stepping,
        "Event Mode" => Phase::EventMode,
        "Continuous-Time Mode" => Phase::ContinuousTime,
        _ => Phase::Terminated,
    }
}

/// Terminated (2_3): neither `names`' functions are allowed there.
fn fmi3_probes<H: Fmi3Raw + Machine>(names: &[&'static str]) -> Vec<(&'static str, Call<H>)> {
    let table = fmi3_table::<H>();
    names
        .iter()
        .map(|n| (*n, table.iter().find(|r| r.0 == *n).expect("row").3))
        .collect()
}

/// Model Exchange of FMI 3.0 (2_3, 3_2): Instantiated, Initialization
/// Mode, Event Mode, Continuous-Time Mode, Terminated; Configuration and
/// Reconfiguration Mode cannot be entered (no structural parameter).
impl Machine for Fmi3Me {
    const COLUMNS: &'static [&'static str] = &[
        "Instantiated",
        "Initialization Mode",
        "Event Mode",
        "Continuous-Time Mode",
        "Terminated",
    ];
    const REACHABLE: &'static [&'static str] = Self::COLUMNS;
    fn table() -> Vec<(&'static str, Row, &'static str, Call<Self>)> {
        fmi3_table::<Self>()
    }
    fn reach(fmu: &Fmu, state: &str) -> Reached<Self> {
        fmi3_reach(fmu, state, fmi3_phase(state))
    }
    fn phase(state: &str) -> Phase {
        fmi3_phase(state)
    }
    fn probes() -> Vec<(&'static str, Call<Self>)> {
        fmi3_probes::<Self>(&[
            "fmi3EnterInitializationMode",
            "fmi3ExitInitializationMode",
            "fmi3EnterContinuousTimeMode",
        ])
    }
}

impl Machine for Fmi3Cs {
    const COLUMNS: &'static [&'static str] = &[
        "Instantiated",
        "Initialization Mode",
        "Step Mode",
        "Terminated",
    ];
    const REACHABLE: &'static [&'static str] = Self::COLUMNS;
    fn table() -> Vec<(&'static str, Row, &'static str, Call<Self>)> {
        fmi3_table::<Self>()
    }
    fn reach(fmu: &Fmu, state: &str) -> Reached<Self> {
        fmi3_reach(fmu, state, fmi3_phase(state))
    }
    fn phase(state: &str) -> Phase {
        fmi3_phase(state)
    }
    /// Terminated (2_3): neither fmi3DoStep (Step Mode's) nor
    /// fmi3EnterInitializationMode (Instantiated's) nor
    /// fmi3ExitInitializationMode (Initialization Mode's).
    fn probes() -> Vec<(&'static str, Call<Self>)> {
        fmi3_probes::<Self>(&[
            "fmi3DoStep",
            "fmi3EnterInitializationMode",
            "fmi3ExitInitializationMode",
        ])
    }
}

// --------------------------------------------- FMI 2.0's own rules

/// What the deliberate deviation from 4_2's condition 2 answers (docs/fmi.md:
/// libcosim reads every observed variable in Initialization Mode): reads of
/// parameters and inputs there give the start value (or the value set),
/// change nothing, and the run that follows equals a fresh one.
fn initialization_mode_reads_are_harmless<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let want = reference::<H>(fmu);
    let mut s = H::instantiate(fmu, "initreads");
    assert_eq!(s.enter_init(None, 0.0, None), St::Ok);
    let pr = fmu.select("parameter", Ty::Float)[0].clone();
    assert_eq!(s.get_f64(&[pr.vr], pr.len), (St::Ok, pr.starts()));
    let pi = fmu.select("parameter", Ty::Int)[0].clone();
    let (st, v) = s.get_i32(&[pi.vr], pi.len);
    assert_eq!(
        (st, v.iter().map(|x| *x as f64).collect::<Vec<_>>()),
        (St::Ok, pi.starts())
    );
    sc.apply(&mut s, 0.0);
    let ir = sc.inputs[0];
    let (st, v) = s.get_f64(&[ir], fmu.n_values(&[ir]));
    let n = v.len();
    assert_eq!(
        (st, v),
        (St::Ok, sc.input_values(0.0)[..n].to_vec()),
        "the input's value as set"
    );
    assert_eq!(s.exit_init(), St::Ok);
    assert_eq!(s.begin_steps(), St::Ok);
    assert_bit_identical(
        &sc.run_from(&mut s, 0.0, H, 3),
        &want,
        "after reads in Initialization Mode",
    );
}

/// 2_1: "fmi2SetupExperiment must be called at least once before calling
/// fmi2EnterInitializationMode, in order that startTime is defined."
fn enter_initialization_needs_setup_experiment<H: Fmi2Raw>(fmu: &Fmu) {
    let mut s = H::instantiate(fmu, "nosetup");
    let from = s.logs().len();
    assert_eq!(
        St::from(s.s2().enter_init()),
        St::Error,
        "fmi2EnterInitializationMode before fmi2SetupExperiment"
    );
    assert!(
        s.error_names(from, "fmi2SetupExperiment"),
        "{}",
        s.log_text()
    );
}

/// 4_2 calls a get after a set without a doStep in between "not allowed";
/// the FMUs answer it on purpose (docs/fmi.md: fmucontainer does it after
/// initialization), with the outputs of the communication point, which no
/// input feeds through to. A twin shows that the inputs set do reach the
/// outputs at the next step: a feed-through would be seen.
fn get_after_set_without_step_answers_the_current_outputs<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let other: Vec<f64> = sc
        .input_values(H)
        .iter()
        .map(|v| v + 0.01 * (1.0 + v.abs()))
        .collect();
    let mut s = H::instantiate(fmu, "getset");
    let mut twin = H::instantiate(fmu, "twin");
    sc.run(&mut s, H, 1);
    sc.run(&mut twin, H, 1);
    let before = sc.read(&mut s);
    assert_eq!(s.set_f64(&sc.inputs, &other), St::Ok, "{}", s.log_text());
    assert_bit_identical(
        &[before],
        &[sc.read(&mut s)],
        "a set moved an output before any doStep",
    );
    sc.apply(&mut twin, H);
    for x in [&mut s, &mut twin] {
        assert_eq!(x.step(H, H), St::Ok, "{}", x.log_text());
    }
    assert_ne!(
        sc.read(&mut s),
        sc.read(&mut twin),
        "the inputs set changed no output of the next step: the check proves nothing"
    );
}

/// FMI 2.0 Co-Simulation's status queries and optional functions:
/// fmi2LastSuccessfulTime is the time after the last step, the slave does
/// not ask to terminate; the queries a synchronous slave cannot answer
/// answer fmi2Discard (4_2) and the slave goes on; the functions of
/// capabilities not declared (providesDirectionalDerivative,
/// canInterpolateInputs, maxOutputDerivativeOrder = 0) answer fmi2Error.
fn status_queries_and_optional_calls<H: Fmi2Raw + Machine>(fmu: &Fmu) {
    let cs = fmu
        .v2
        .as_ref()
        .expect("FMI 2.0")
        .md
        .coSimulation
        .as_ref()
        .expect("CoSimulation");
    assert!(!cs.providesDirectionalDerivative && !cs.canInterpolateInputs);
    assert_eq!(cs.maxOutputDerivativeOrder, 0);
    for state in ["stepComplete", "terminated"] {
        let mut r = H::reach(fmu, state);
        let t = r.t;
        let s = r.s.s2();
        assert_eq!(
            s.get_real_status(b2::fmi2StatusKind_fmi2LastSuccessfulTime),
            (fmu_common::St::Ok, t)
        );
        assert_eq!(
            s.get_boolean_status(b2::fmi2StatusKind_fmi2Terminated),
            (fmu_common::St::Ok, 0)
        );
    }
    let sc = Scenario::new(fmu);
    for name in [
        "fmi2GetStatus",
        "fmi2GetStringStatus",
        "fmi2GetIntegerStatus",
    ] {
        let mut r = H::reach(fmu, "stepComplete");
        assert_eq!(
            fmi2_call::<H>(name)(fmu, &mut r),
            St::Discard,
            "{}: {name}",
            fmu.name
        );
        sc.apply(&mut r.s, r.t);
        assert_eq!(
            r.s.step(r.t, H),
            St::Ok,
            "{}: doStep after {name}",
            fmu.name
        );
    }
    let mut r = H::reach(fmu, "stepComplete");
    let st =
        r.s.s2()
            .get_real_status(b2::fmi2StatusKind_fmi2Terminated)
            .0;
    assert_eq!(
        St::from(st),
        St::Discard,
        "fmi2GetRealStatus(fmi2Terminated)"
    );
    for name in [
        "fmi2GetDirectionalDerivative",
        "fmi2SetRealInputDerivatives",
        "fmi2GetRealOutputDerivatives",
    ] {
        let mut r = H::reach(fmu, "stepComplete");
        assert_eq!(
            fmi2_call::<H>(name)(fmu, &mut r),
            St::Error,
            "{}: {name}",
            fmu.name
        );
    }
}

/// The `fmi` crate's own high-level FMI 2.0 import path works as well.
fn the_fmi_crates_instance_runs(fmu: &Fmu) {
    use fmi::fmi2::instance::CoSimulation;
    use fmi::traits::FmiInstance;
    let f = fmu.v2.as_ref().expect("FMI 2.0");
    let mut inst = f
        .import
        .instantiate_cs("crate", false, true)
        .expect("instantiate_cs");
    inst.enter_initialization_mode(None, 0.0, None)
        .expect("enter");
    inst.exit_initialization_mode().expect("exit");
    inst.do_step(0.0, H, true).expect("doStep");
    inst.terminate().expect("terminate");
}

fn fmi2_crate_path<H: Host>(fmu: &Fmu) {
    the_fmi_crates_instance_runs(fmu);
}

// --------------------------------------------- FMI 3.0's own rules

/// The fmi crate's own `InstanceCS` gives the raw calls' numbers, bit for
/// bit.
fn the_fmi_crates_instance_cs_gives_the_same_bits<H: Host>(fmu: &Fmu) {
    use fmi::fmi3::{CoSimulation, Fmi3Model, GetSet};
    use fmi::traits::FmiInstance;
    let sc = Scenario::new(fmu);
    let first = reference::<Fmi3Cs>(fmu);
    let f = fmu.v3.as_ref().expect("FMI 3.0");
    let mut inst = f
        .import
        .instantiate_cs("crate", false, true, false, false, &[])
        .expect("instantiate_cs");
    inst.enter_initialization_mode(None, 0.0, None)
        .expect("enter");
    inst.set_float64(&sc.inputs, &sc.input_values(0.0))
        .expect("set inputs");
    inst.exit_initialization_mode().expect("exit");
    let mut got = Vec::new();
    for k in 0..3 {
        let tk = k as f64 * H;
        inst.set_float64(&sc.inputs, &sc.input_values(tk))
            .expect("set");
        let (mut event, mut term, mut early, mut last) = (false, false, false, 0.0);
        inst.do_step(tk, H, true, &mut event, &mut term, &mut early, &mut last)
            .expect("doStep");
        let mut out = vec![0.0; sc.n_outputs];
        inst.get_float64(&sc.outputs, &mut out).expect("get");
        got.push(out);
    }
    inst.terminate().expect("terminate");
    assert_bit_identical(&got, &first, "the fmi crate's InstanceCS vs the raw calls");
}

/// In every reachable state: the time is the current time, an Int32
/// parameter its start.
fn time_and_parameters_in_every_state<H: Machine>(fmu: &Fmu) {
    for &state in H::REACHABLE {
        let mut r = H::reach(fmu, state);
        let (st, t) = r.s.time().expect("FMI 3.0 has time");
        assert_eq!((st, t), (St::Ok, r.t), "time in {state}");
        let pi = fmu.select("parameter", Ty::Int)[0].clone();
        let (st, v) = r.s.get_i32(&[pi.vr], pi.len);
        assert_eq!(st, St::Ok, "fmi3GetInt32 in {state}");
        assert_eq!(
            v.iter().map(|x| *x as f64).collect::<Vec<_>>(),
            pi.starts(),
            "`{}` in {state}",
            pi.name
        );
    }
}

/// 2_3, Instantiated: fmi3Set{VariableType} "can be called for variables
/// with variability != constant and with initial = exact or approx.
/// [Inputs u, parameters p and continuous-time states ... are included
/// here.]"; 2_4 gives a continuous input the default initial = exact (FMI
/// 2.0 differs: inputs have no initial there). The value set must be the
/// one used: the run equals one whose inputs were set in Initialization
/// Mode.
fn inputs_can_be_set_in_instantiated<H: Host>(fmu: &Fmu) {
    let sc = Scenario::new(fmu);
    let mut s = H::instantiate(fmu, "inputs");
    assert_eq!(
        s.set_f64(&sc.inputs, &sc.input_values(0.0)),
        St::Ok,
        "{}",
        s.log_text()
    );
    assert_eq!(s.enter_init(None, 0.0, None), St::Ok);
    assert_eq!(s.exit_init(), St::Ok);
    assert_eq!(s.begin_steps(), St::Ok);
    assert_bit_identical(
        &sc.run_from(&mut s, 0.0, H, 3),
        &reference::<H>(fmu),
        "inputs set in Instantiated",
    );
}

/// fmi3InstantiateModelExchange gives an instance exactly when the FMU
/// declares <ModelExchange>, fmi3InstantiateScheduledExecution never; a
/// wrong instantiation token and eventModeUsed = true (hasEventMode =
/// "false") are refused with a message naming them; a NULL resourcePath is
/// accepted; fmi3GetVersion is "3.0".
fn instantiation_refusals<H: Host>(fmu: &Fmu) {
    use fmu3_common::{log_message, Options};
    let f = fmu.v3.as_ref().expect("FMI 3.0");
    let name = std::ffi::CString::new("me").expect("name");
    let token = std::ffi::CString::new(f.token.clone()).expect("token");
    let res = std::ffi::CString::new(f.resource_path()).expect("path");
    // SAFETY: NUL-terminated strings that outlive the calls; no
    // environment; the FMU must not call the NULL callbacks.
    let me = unsafe {
        f.binding.fmi3InstantiateModelExchange(
            name.as_ptr(),
            token.as_ptr(),
            res.as_ptr(),
            false,
            false,
            std::ptr::null_mut(),
            Some(log_message),
        )
    };
    assert_eq!(
        !me.is_null(),
        fmu.declares_me,
        "{}: fmi3InstantiateModelExchange and <ModelExchange> disagree",
        fmu.name
    );
    if !me.is_null() {
        // SAFETY: the live instance just made, freed once.
        unsafe { f.binding.fmi3FreeInstance(me) };
    }
    // SAFETY: as above.
    let se = unsafe {
        f.binding.fmi3InstantiateScheduledExecution(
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
    let mut o = Options::new(f, "token");
    o.token = "{00000000-0000-0000-0000-000000000000}".into();
    let (s, logs) = f.instantiate_logged(&o);
    assert!(s.is_none(), "{}: a wrong token was accepted", fmu.name);
    assert!(
        logs.iter().any(|r| r.status == fmu3_common::St::Error && r.message.contains("instantiationToken")),
        "{}: a wrong token refused without a message naming it: {logs:?}",
        fmu.name
    );
    let mut o = Options::new(f, "eventmode");
    o.event_mode_used = true;
    let (s, logs) = f.instantiate_logged(&o);
    assert!(s.is_none(), "{}: eventModeUsed = true accepted", fmu.name);
    assert!(
        logs.iter()
            .any(|r| r.status == fmu3_common::St::Error && r.message.contains("eventModeUsed")),
        "{}: eventModeUsed = true refused without a message naming it: {logs:?}",
        fmu.name
    );
    let mut o = Options::new(f, "nores");
    o.resource = None;
    assert!(
        f.instantiate_with(&o).is_some(),
        "{}: NULL resourcePath refused",
        fmu.name
    );
    // SAFETY: fmi3GetVersion returns a static NUL-terminated string.
    let v = unsafe { std::ffi::CStr::from_ptr(f.binding.fmi3GetVersion()) };
    assert_eq!(v.to_str(), Ok("3.0"), "fmi3GetVersion");
}

// --------------------------------------------------------------- enrolment

macro_rules! suite {
    ($($fmu:ident),+) => {
        mod fmi2_cs {
            use super::*;
            host_suite!(Fmi2Cs, [$($fmu),+];
                every_call_in_every_state,
                set_rules_per_variable,
                fmu_state_calls_work_in_every_state,
                happy_path,
                initialization_mode_reads_are_harmless,
                enter_initialization_needs_setup_experiment,
                get_after_set_without_step_answers_the_current_outputs,
                status_queries_and_optional_calls,
                fmi2_crate_path);
        }
        mod fmi2_me {
            use super::*;
            host_suite!(Fmi2Me, [ArmPlant];
                every_call_in_every_state,
                set_rules_per_variable,
                fmu_state_calls_work_in_every_state,
                happy_path,
                initialization_mode_reads_are_harmless,
                enter_initialization_needs_setup_experiment);
        }
        mod fmi3_me {
            use super::*;
            host_suite!(Fmi3Me, [ArmPlant];
                every_call_in_every_state,
                set_rules_per_variable,
                fmu_state_calls_work_in_every_state,
                happy_path,
                time_and_parameters_in_every_state,
                inputs_can_be_set_in_instantiated);
        }
        mod fmi3_cs {
            use super::*;
            host_suite!(Fmi3Cs, [$($fmu),+];
                every_call_in_every_state,
                set_rules_per_variable,
                fmu_state_calls_work_in_every_state,
                happy_path,
                time_and_parameters_in_every_state,
                inputs_can_be_set_in_instantiated,
                instantiation_refusals,
                the_fmi_crates_instance_cs_gives_the_same_bits);
        }
    };
}
afsmc::fmus::for_each_fmu!(suite);
