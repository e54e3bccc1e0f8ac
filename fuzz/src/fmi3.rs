//! The FMI 3.0 side of the fuzz harness (issue 15): random sequences of
//! `fmi3*` calls with random arguments, the FMI 3.0 twin of
//! [`crate::run_calls`]. The same interpreter runs on the FMU functions
//! compiled into the fuzz target (`fmi3_calls`, coverage-guided) and on the
//! packaged libraries of `build/fmi3/<Id>.fmu` by dlopen
//! (`replay_packaged fmi3_calls`).
//!
//! What every answer must satisfy, whatever came before:
//! - a status of the standard's enumeration, never fmi3Fatal (a caught
//!   panic);
//! - the functions of the interfaces and capabilities the FMUs declare
//!   absent (Model Exchange, Scheduled Execution, clocks, event mode,
//!   derivatives, configuration mode) answer fmi3Error;
//! - a get that answers fmi3OK wrote only finite values where the harness
//!   asked for the right number of values of the right type, and answers
//!   fmi3Error for a wrong count;
//! - after an fmi3Error the instance is in Terminated (2_3): the next
//!   doStep answers fmi3Error until fmi3Reset or fmi3SetFMUState;
//! - Model Exchange instances (of the FMUs that declare it) answer the
//!   shared checks of [`crate::me`], and fmi3DoStep with fmi3Error; a
//!   model without Model Exchange refuses fmi3InstantiateModelExchange.

use crate::me::{self, MeInfo};
use crate::Bytes;
use std::ffi::{c_void, CStr, CString};

use crate::fmi3_host::Api3;
use afsmc_fmi3::ctypes::*;

/// One FMI 3.0 variable as the harness sees it.
#[derive(Clone, Copy, Debug)]
pub struct Var {
    /// Float64 (else Int32).
    pub real: bool,
    pub len: usize,
}

/// One FMI 3.0 FMU as the harness sees it.
pub struct Target3 {
    pub api: Api3,
    pub token: CString,
    /// Indexed by value reference (0 = time).
    pub vars: Vec<Var>,
    /// Declares Model Exchange, and its description.
    pub has_me: bool,
    pub me: MeInfo,
}

impl Target3 {
    /// The variables of an FMI 2.0 table in FMI 3.0 layout (afsmc_fmi3::Layout).
    pub fn new<M: afsmc_fmi2::FmuModel>(api: Api3) -> Target3 {
        let (info, table) = (M::info(), M::table());
        let layout = afsmc_fmi3::Layout::of(&table).expect("layout");
        let mut vars = vec![Var { real: true, len: 1 }];
        for v in &layout.vars {
            vars.push(Var {
                real: layout.row(&table, v).kind == afsmc_fmi2::variables::Kind::Real,
                len: v.dimension.unwrap_or(1),
            });
        }
        let xml = afsmc_fmi3::xml::model_description(&info, &table);
        let mut me = MeInfo {
            nz: info.model_exchange.map_or(0, |m| m.event_indicators),
            n_vr: vars.len() as u32,
            ..MeInfo::default()
        };
        let all = crate::fmi3_host::variables(&xml);
        for v in all.iter().filter(|v| v.name != "time") {
            match v.causality.as_str() {
                "input" => me.knowns.push((v.vr, v.len)),
                "output" => me.unknowns.push((v.vr, v.len)),
                _ => {}
            }
            if let Some(state) = v.derivative {
                me.unknowns.push((v.vr, v.len));
                me.knowns.push((state, v.len));
                me.nx += v.len;
            }
        }
        Target3 {
            api,
            token: CString::new(afsmc_fmi3::xml::instantiation_token(&info, &table)).unwrap(),
            vars,
            has_me: info.model_exchange.is_some(),
            me,
        }
    }
    fn n(&self) -> u32 {
        self.vars.len() as u32
    }
    /// Total values of `vrs`, or None when one is unknown.
    fn total(&self, vrs: &[u32], real: bool) -> Option<usize> {
        vrs.iter()
            .map(|&vr| {
                self.vars
                    .get(vr as usize)
                    .filter(|v| v.real == real)
                    .map(|v| v.len)
            })
            .sum()
    }
}

/// The logger: counts and checks that every message is a C string.
unsafe extern "C" fn logger(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    assert!(status <= fmi3Fatal, "logged with status {status}");
    assert!(
        !category.is_null() && !message.is_null(),
        "NULL category or message"
    );
    // SAFETY: the FMU passes NUL-terminated strings (checked non-NULL).
    let (c, m) = unsafe { (CStr::from_ptr(category), CStr::from_ptr(message)) };
    std::hint::black_box((c.to_bytes().len(), m.to_bytes().len()));
    if !env.is_null() {
        // SAFETY: the environment is the slot's counter, alive as long as
        // the instance.
        unsafe { *(env as *mut usize) += 1 };
    }
}

fn status(s: fmi3Status, what: &str) -> fmi3Status {
    assert!(s <= fmi3Error, "{what} answered status {s}");
    s
}

struct Slot {
    c: fmi3Instance,
    logs: Box<usize>,
    t: f64,
    states: Vec<fmi3FMUState>,
    /// Known to be in Terminated after an error (None: unknown).
    terminated: Option<bool>,
    /// Instantiated as Model Exchange, and what the harness knows of it.
    is_me: bool,
    track: me::Track,
}

const CATEGORIES: [&CStr; 8] = [
    c"logEvents",
    c"logStatusWarning",
    c"logStatusDiscard",
    c"logStatusError",
    c"logStatusFatal",
    c"logAll",
    c"",
    c"noSuchCategory",
];

fn instantiate(t: &Target3, b: &mut Bytes, slots: &mut Vec<Slot>) {
    let good = !b.u8().is_multiple_of(8);
    // Model Exchange: a third of the instances of a model that has it; a
    // model without it refuses.
    let pick = b.u8();
    if (t.has_me && pick.is_multiple_of(3)) || (!t.has_me && pick.is_multiple_of(16)) {
        let token = if good {
            t.token.clone()
        } else {
            CString::new("{00000000-0000-0000-0000-000000000000}").unwrap()
        };
        let logging = b.u8().is_multiple_of(2);
        let mut logs = Box::new(0usize);
        let env = &mut *logs as *mut usize as *mut c_void;
        // SAFETY: strings NUL-terminated and alive through the call; the
        // environment outlives the instance (kept in the slot).
        let c = unsafe {
            (t.api.instantiate_me)(
                c"fuzz-me".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                logging,
                env,
                Some(logger),
            )
        };
        assert_eq!(
            !c.is_null(),
            good && t.has_me,
            "fmi3InstantiateModelExchange (right token {good}, declared {})",
            t.has_me
        );
        if !c.is_null() {
            slots.push(Slot {
                c,
                logs,
                t: 0.0,
                states: Vec::new(),
                terminated: Some(false),
                is_me: true,
                track: me::Track::new(true),
            });
        }
        return;
    }
    let token = if good {
        t.token.clone()
    } else {
        CString::new("{00000000-0000-0000-0000-000000000000}").unwrap()
    };
    let logging = b.u8().is_multiple_of(2);
    let event_mode = b.u8().is_multiple_of(4);
    let mut logs = Box::new(0usize);
    let env = &mut *logs as *mut usize as *mut c_void;
    // SAFETY: strings NUL-terminated and alive through the call; the
    // environment outlives the instance (kept in the slot).
    let c = unsafe {
        (t.api.instantiate_cs)(
            c"fuzz".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            logging,
            event_mode,
            false,
            std::ptr::null(),
            0,
            env,
            Some(logger),
            None,
        )
    };
    if good && event_mode {
        // hasEventMode="false": the FMUs refuse eventModeUsed = true.
        assert!(c.is_null(), "eventModeUsed = true accepted");
    } else if good {
        assert!(!c.is_null(), "instantiation with the right token refused");
        slots.push(Slot {
            c,
            logs,
            t: 0.0,
            states: Vec::new(),
            terminated: Some(false),
            is_me: false,
            track: me::Track::new(false),
        });
    } else {
        assert!(c.is_null(), "instantiation with a wrong token accepted");
    }
}

fn free_slot(api: &Api3, mut s: Slot) {
    // SAFETY: live states of this live instance, freed once.
    unsafe {
        for st in s.states.iter_mut() {
            (api.free_fmu_state)(s.c, st);
        }
        (api.free_instance)(s.c);
    }
    std::hint::black_box(*s.logs);
}

/// Interprets `data` as FMI 3.0 calls on `t`, checking every answer (see
/// the module docs). Only pointers the standard allows are passed: no
/// freed or foreign handle, arrays as long as the sizes given (the sizes
/// themselves are free, the FMU must compare them).
pub fn run_calls3(t: &Target3, data: &[u8]) {
    let api = &t.api;
    let mut b = Bytes::new(data);
    let mut slots: Vec<Slot> = Vec::new();
    let mut ops = 0;
    while !b.done() && ops < 400 {
        ops += 1;
        let op = b.u8() % 26;
        if op == 0 || slots.is_empty() {
            if slots.len() < 3 {
                instantiate(t, &mut b, &mut slots);
            }
            continue;
        }
        let k = b.u8() as usize % slots.len();
        let s = &mut slots[k];
        let c = s.c;
        // The absent functions' check (op 18) for those that a Model
        // Exchange instance has: the Model Exchange calls instead.
        let which18 = (op == 18).then(|| b.u8() % 10);
        let me_op = op >= 24 || (s.is_me && matches!(which18, Some(0 | 4 | 6 | 9)));
        if me_op {
            let calls = Me3Calls {
                api,
                c,
                logs: &*s.logs,
                info: &t.me,
                is_me: s.is_me,
            };
            // SAFETY: a live instance of this library; `me::op` passes
            // only arrays of the lengths it gives.
            if unsafe { me::op(&calls, &mut b, &mut s.track) } {
                s.terminated = Some(true);
            }
            continue;
        }
        // The calls below may move a Model Exchange instance anywhere.
        s.track.mode = None;
        // An answer of fmi3Error: the instance is in Terminated now.
        let note = |r: fmi3Status, s: &mut Slot| {
            if r == fmi3Error {
                s.terminated = Some(true);
            }
            r
        };
        // SAFETY (every call below): `c` is a live instance of `api`'s
        // library, every array pointer points to as many elements as the
        // length passed, every state handle is live and of this instance.
        unsafe {
            match op {
                1 => free_slot(api, slots.swap_remove(k)),
                2 => {
                    let tol_def = b.u8().is_multiple_of(2);
                    let tol = b.real();
                    let start = if b.u8().is_multiple_of(4) {
                        b.real()
                    } else {
                        0.0
                    };
                    let stop_def = b.u8().is_multiple_of(2);
                    let stop = if b.u8().is_multiple_of(2) {
                        b.real()
                    } else {
                        start + 1.0
                    };
                    let r = status(
                        (api.enter_initialization_mode)(c, tol_def, tol, start, stop_def, stop),
                        "fmi3EnterInitializationMode",
                    );
                    if r == fmi3OK {
                        s.t = start;
                        s.track.t = start;
                        if s.is_me {
                            s.track.mode = Some(me::Mode::Initialization);
                        }
                    }
                    note(r, s);
                }
                3 => {
                    let r = status((api.exit_initialization_mode)(c), "exit");
                    // Model Exchange leaves Initialization Mode into Event
                    // Mode (3.0.2, 3_2).
                    if r == fmi3OK && s.is_me {
                        s.track.mode = Some(me::Mode::Event);
                    }
                    note(r, s);
                }
                4 => {
                    let r = status((api.terminate)(c), "terminate");
                    note(r, s);
                }
                5 => {
                    if status((api.reset)(c), "reset") == fmi3OK {
                        s.t = 0.0;
                        s.terminated = Some(false);
                        s.track.t = 0.0;
                        if s.is_me {
                            s.track.mode = Some(me::Mode::Instantiated);
                        }
                    }
                }
                6 => {
                    let n = b.u8() as usize % 5;
                    let vr: Vec<u32> = (0..n).map(|_| b.vr(t.n())).collect();
                    let right = t.total(&vr, true);
                    let nv = match (right, b.u8() % 4) {
                        (Some(x), 0..=2) => x,
                        _ => b.u8() as usize % 16,
                    };
                    let mut v = vec![0.0; nv];
                    let r = status(
                        (api.get_float64)(c, vr.as_ptr(), n, v.as_mut_ptr(), nv),
                        "fmi3GetFloat64",
                    );
                    if r == fmi3OK {
                        assert_eq!(
                            Some(nv),
                            right,
                            "fmi3GetFloat64 OK with nValues {nv}: {vr:?}"
                        );
                        assert!(
                            v.iter().all(|x| x.is_finite()),
                            "fmi3GetFloat64 OK with a non-finite value: {vr:?} -> {v:?}"
                        );
                    }
                    note(r, s);
                }
                7 => {
                    let n = b.u8() as usize % 5;
                    let vr: Vec<u32> = (0..n).map(|_| b.vr(t.n())).collect();
                    let right = t.total(&vr, true);
                    let nv = match (right, b.u8() % 4) {
                        (Some(x), 0..=2) => x,
                        _ => b.u8() as usize % 16,
                    };
                    let v: Vec<f64> = (0..nv).map(|_| b.real()).collect();
                    let r = status(
                        (api.set_float64)(c, vr.as_ptr(), n, v.as_ptr(), nv),
                        "fmi3SetFloat64",
                    );
                    if r == fmi3OK {
                        assert_eq!(
                            Some(nv),
                            right,
                            "fmi3SetFloat64 OK with nValues {nv}: {vr:?}"
                        );
                    }
                    note(r, s);
                }
                8 => {
                    let n = b.u8() as usize % 4;
                    let vr: Vec<u32> = (0..n).map(|_| b.vr(t.n())).collect();
                    let right = t.total(&vr, false);
                    let nv = match (right, b.u8() % 4) {
                        (Some(x), 0..=2) => x,
                        _ => b.u8() as usize % 8,
                    };
                    let mut v = vec![0i32; nv];
                    let r = status(
                        (api.get_int32)(c, vr.as_ptr(), n, v.as_mut_ptr(), nv),
                        "fmi3GetInt32",
                    );
                    if r == fmi3OK {
                        assert_eq!(Some(nv), right, "fmi3GetInt32 OK with nValues {nv}");
                    }
                    note(r, s);
                    let w: Vec<i32> = (0..nv)
                        .map(|_| {
                            if b.u8().is_multiple_of(4) {
                                b.u32() as i32
                            } else {
                                b.u8() as i32 % 7 - 1
                            }
                        })
                        .collect();
                    if s.terminated != Some(true) {
                        let r = status(
                            (api.set_int32)(c, vr.as_ptr(), n, w.as_ptr(), nv),
                            "fmi3SetInt32",
                        );
                        if r == fmi3OK {
                            assert_eq!(Some(nv), right, "fmi3SetInt32 OK with nValues {nv}");
                        }
                        note(r, s);
                    }
                }
                9 => {
                    // Types the FMUs have no variable of: OK only for an
                    // empty list.
                    let n = b.u8() as usize % 3;
                    let vr: Vec<u32> = (0..n).map(|_| b.vr(t.n())).collect();
                    let mut f = vec![0f32; n];
                    let mut i = vec![0i64; n];
                    let mut bo = vec![false; n];
                    let mut sp: Vec<fmi3String> = vec![std::ptr::null(); n];
                    let mut sz = vec![0usize; n];
                    let mut bp: Vec<*const u8> = vec![std::ptr::null(); n];
                    let strs: Vec<fmi3String> = (0..n).map(|_| c"text".as_ptr()).collect();
                    let bytes = [1u8, 2, 3];
                    let bins: Vec<*const u8> = (0..n).map(|_| bytes.as_ptr()).collect();
                    let sizes = vec![3usize; n];
                    let u8s = vec![1u8; n];
                    let rs = [
                        status(
                            (api.get_float32)(c, vr.as_ptr(), n, f.as_mut_ptr(), n),
                            "getF32",
                        ),
                        status(
                            (api.set_float32)(c, vr.as_ptr(), n, f.as_ptr(), n),
                            "setF32",
                        ),
                        status(
                            (api.get_int64)(c, vr.as_ptr(), n, i.as_mut_ptr(), n),
                            "getI64",
                        ),
                        status((api.set_uint8)(c, vr.as_ptr(), n, u8s.as_ptr(), n), "setU8"),
                        status(
                            (api.get_boolean)(c, vr.as_ptr(), n, bo.as_mut_ptr(), n),
                            "getB",
                        ),
                        status((api.set_boolean)(c, vr.as_ptr(), n, bo.as_ptr(), n), "setB"),
                        status(
                            (api.get_string)(c, vr.as_ptr(), n, sp.as_mut_ptr(), n),
                            "getS",
                        ),
                        status(
                            (api.set_string)(c, vr.as_ptr(), n, strs.as_ptr(), n),
                            "setS",
                        ),
                        status(
                            (api.get_binary)(
                                c,
                                vr.as_ptr(),
                                n,
                                sz.as_mut_ptr(),
                                bp.as_mut_ptr(),
                                n,
                            ),
                            "getBin",
                        ),
                        status(
                            (api.set_binary)(c, vr.as_ptr(), n, sizes.as_ptr(), bins.as_ptr(), n),
                            "setBin",
                        ),
                    ];
                    for r in rs {
                        if n > 0 {
                            assert_ne!(
                                r, fmi3OK,
                                "a typed call of a type without variables answered OK for {vr:?}"
                            );
                        }
                        note(r, s);
                    }
                }
                10 => {
                    let at = match b.u8() % 6 {
                        0 => b.real(),
                        1 => s.t + 1e-6,
                        _ => s.t,
                    };
                    let h = b.step();
                    let (mut e, mut term, mut early, mut last) = (true, true, true, f64::NAN);
                    let was_terminated = s.terminated;
                    let r = status(
                        (api.do_step)(
                            c,
                            at,
                            h,
                            b.u8().is_multiple_of(2),
                            &mut e,
                            &mut term,
                            &mut early,
                            &mut last,
                        ),
                        "fmi3DoStep",
                    );
                    if was_terminated == Some(true) || s.is_me {
                        assert_eq!(
                            r, fmi3Error,
                            "fmi3DoStep answered {r} in Terminated (after an fmi3Error) or on a Model Exchange instance"
                        );
                    }
                    if r == fmi3OK {
                        assert!(
                            !e && !early,
                            "doStep OK with eventHandlingNeeded/earlyReturn"
                        );
                        assert_eq!(last, at + h, "lastSuccessfulTime");
                        s.t = at + h;
                    }
                    note(r, s);
                }
                11 => {
                    let n = 1 + b.u8() as usize % 64;
                    let h = if b.u8().is_multiple_of(2) { 1e-3 } else { 1e-2 };
                    let (mut e, mut term, mut early, mut last) = (false, false, false, 0.0);
                    for _ in 0..n {
                        let r = status(
                            (api.do_step)(
                                c, s.t, h, true, &mut e, &mut term, &mut early, &mut last,
                            ),
                            "fmi3DoStep",
                        );
                        if r != fmi3OK {
                            note(r, s);
                            break;
                        }
                        s.t += h;
                    }
                }
                12 => {
                    let reuse = !s.states.is_empty() && b.u8().is_multiple_of(2);
                    if reuse {
                        let j = b.u8() as usize % s.states.len();
                        let mut h = s.states[j];
                        let r = status((api.get_fmu_state)(c, &mut h), "getState");
                        assert_eq!(h, s.states[j], "fmi3GetFMUState replaced a given handle");
                        note(r, s);
                    } else if s.states.len() < 4 {
                        let mut h: fmi3FMUState = std::ptr::null_mut();
                        let r = status((api.get_fmu_state)(c, &mut h), "getState");
                        if r == fmi3OK {
                            assert!(!h.is_null());
                            s.states.push(h);
                        }
                        note(r, s);
                    }
                }
                13 => {
                    if !s.states.is_empty() {
                        let j = b.u8() as usize % s.states.len();
                        if status((api.set_fmu_state)(c, s.states[j]), "setState") == fmi3OK {
                            let mut tv = [0.0];
                            s.terminated = None;
                            if (api.get_float64)(c, [0u32].as_ptr(), 1, tv.as_mut_ptr(), 1)
                                == fmi3OK
                            {
                                s.t = tv[0];
                            }
                        }
                    } else {
                        let r = status(
                            (api.set_fmu_state)(c, std::ptr::null_mut()),
                            "setState(NULL)",
                        );
                        assert_eq!(r, fmi3Error, "fmi3SetFMUState(NULL)");
                        note(r, s);
                    }
                }
                14 => {
                    if !s.states.is_empty() {
                        let j = b.u8() as usize % s.states.len();
                        let mut st = s.states.swap_remove(j);
                        status((api.free_fmu_state)(c, &mut st), "freeState");
                        assert!(st.is_null(), "fmi3FreeFMUState left the pointer");
                    } else {
                        let mut st: fmi3FMUState = std::ptr::null_mut();
                        status((api.free_fmu_state)(c, &mut st), "freeState(NULL)");
                    }
                }
                15 => {
                    if !s.states.is_empty() {
                        let j = b.u8() as usize % s.states.len();
                        let mut n = 0usize;
                        if status((api.serialized_size)(c, s.states[j], &mut n), "size") == fmi3OK {
                            let mut buf = vec![0u8; n];
                            let r = status(
                                (api.serialize)(c, s.states[j], buf.as_mut_ptr(), n),
                                "serialize",
                            );
                            assert_eq!(r, fmi3OK, "fmi3SerializeFMUState with the size it gave");
                            // Flip a byte, or not.
                            let flip = b.u8().is_multiple_of(3);
                            if flip && n > 0 {
                                let at = b.u16() as usize % n;
                                buf[at] ^= 1 << (b.u8() % 8);
                            }
                            let mut h: fmi3FMUState = std::ptr::null_mut();
                            let r = status(
                                (api.deserialize)(c, buf.as_ptr(), n, &mut h),
                                "deserialize",
                            );
                            if flip {
                                assert_eq!(r, fmi3Error, "corrupted serialized state accepted");
                                assert!(h.is_null());
                            } else {
                                assert_eq!(r, fmi3OK, "its own serialized state refused");
                            }
                            if r == fmi3OK {
                                if s.states.len() < 4 {
                                    s.states.push(h);
                                } else {
                                    (api.free_fmu_state)(c, &mut h);
                                }
                            }
                            note(r, s);
                        }
                    }
                }
                16 => {
                    let n = b.u8() as usize;
                    let bytes: Vec<u8> = (0..n).map(|_| b.u8()).collect();
                    let mut h: fmi3FMUState = std::ptr::null_mut();
                    let r = status(
                        (api.deserialize)(c, bytes.as_ptr(), n, &mut h),
                        "deserialize",
                    );
                    if r == fmi3OK {
                        s.states.push(h);
                    }
                    note(r, s);
                }
                17 => {
                    let on = b.u8().is_multiple_of(2);
                    let n = b.u8() as usize % 4;
                    let idx: Vec<usize> =
                        (0..n).map(|_| b.u8() as usize % CATEGORIES.len()).collect();
                    let cats: Vec<fmi3String> =
                        idx.iter().map(|&i| CATEGORIES[i].as_ptr()).collect();
                    let r = status(
                        (api.set_debug_logging)(c, on, n, cats.as_ptr()),
                        "debugLogging",
                    );
                    // Whether errors still reach the logger (as in
                    // crate::run_calls).
                    let errors_on = idx.iter().any(|&i| {
                        matches!(CATEGORIES[i].to_bytes(), b"logStatusError" | b"logAll")
                    });
                    s.track.errors_logged = if r != fmi3OK {
                        false
                    } else if n == 0 {
                        on
                    } else if on {
                        errors_on || s.track.errors_logged
                    } else {
                        false
                    };
                    note(r, s);
                }
                18 => {
                    // Absent interfaces and capabilities: always fmi3Error.
                    let which = which18.unwrap_or_default();
                    let vr = [b.vr(t.n()), 1];
                    let mut out = [0.0; 8];
                    let seed = [1.0; 8];
                    let mut clk = [false; 2];
                    let r = match which {
                        0 => (api.enter_event_mode)(c),
                        1 => (api.enter_step_mode)(c),
                        2 => (api.enter_configuration_mode)(c),
                        3 => (api.exit_configuration_mode)(c),
                        4 => (api.enter_continuous_time_mode)(c),
                        5 => (api.evaluate_discrete_states)(c),
                        6 => (api.set_time)(c, b.real()),
                        7 => (api.activate_model_partition)(c, vr[0], b.real()),
                        8 => (api.get_clock)(c, vr.as_ptr(), 2, clk.as_mut_ptr()),
                        _ => {
                            let r1 = (api.get_directional_derivative)(
                                c,
                                vr.as_ptr(),
                                1,
                                vr.as_ptr(),
                                1,
                                seed.as_ptr(),
                                3,
                                out.as_mut_ptr(),
                                3,
                            );
                            assert_eq!(r1, fmi3Error, "fmi3GetDirectionalDerivative answered {r1}");
                            (api.get_output_derivatives)(
                                c,
                                vr.as_ptr(),
                                1,
                                [1i32].as_ptr(),
                                out.as_mut_ptr(),
                                3,
                            )
                        }
                    };
                    assert_eq!(r, fmi3Error, "absent function {which} answered {r}");
                    note(r, s);
                }
                19 => {
                    // NULL arrays with non-zero lengths: refused.
                    let n = 1 + b.u8() as usize % 4;
                    let vr = [1u32; 4];
                    let r = (api.get_float64)(c, std::ptr::null(), n, std::ptr::null_mut(), 3 * n);
                    assert_eq!(r, fmi3Error, "fmi3GetFloat64 with NULL arrays");
                    let r = (api.set_float64)(c, vr.as_ptr(), n, std::ptr::null(), 3 * n);
                    assert_eq!(r, fmi3Error, "fmi3SetFloat64 with NULL values");
                    note(r, s);
                }
                _ => {
                    // Nominal work: set the inputs the harness knows to
                    // nothing special, step once.
                    let (mut e, mut term, mut early, mut last) = (false, false, false, 0.0);
                    let r = status(
                        (api.do_step)(c, s.t, 1e-3, true, &mut e, &mut term, &mut early, &mut last),
                        "fmi3DoStep",
                    );
                    if r == fmi3OK {
                        s.t += 1e-3;
                    }
                    note(r, s);
                }
            }
        }
    }
    for s in slots {
        free_slot(api, s);
    }
}

/// The functions of one model as its FMI 3.0 library has them (not
/// exported: `export_fmu3!(@fns ..)` as the cdylibs in fmus3/ write them).
macro_rules! fns3 {
    (ArmPlant) => {
        afsmc_fmi3::export_fmu3!(@fns afsmc_fmus::ArmPlant, afsmc_fmi3::ctypes, [allow(dead_code)], me);
    };
    ($fmu:ident) => {
        afsmc_fmi3::export_fmu3!(@fns afsmc_fmus::$fmu, afsmc_fmi3::ctypes, [allow(dead_code)], cs);
    };
}

/// The FMI 3.0 functions of each model of the one list, compiled in as
/// its library has them (`fns3!`: with Model Exchange for the models
/// whose library declares it, fmus3/arm_plant), one module each; and
/// [`compiled_in3`], which checks `fns3!` against the models' own
/// declarations.
macro_rules! compiled3 {
    ($($fmu:ident),+) => {
        $(
            #[allow(non_snake_case)]
            pub mod $fmu {
                fns3!($fmu);
            }
        )+
        /// Every model of the one list, compiled in, in the list's order.
        pub fn compiled_in3() -> Vec<Target3> {
            let targets = vec![$(Target3::new::<afsmc_fmus::$fmu>(host_api3!(crate::fmi3::$fmu))),+];
            for (t, id) in targets.iter().zip(afsmc_fmus::NAMES) {
                let (info, ..) = crate::fmi3::probe_me(t);
                assert_eq!(
                    info,
                    t.has_me,
                    "{id}: compiled in with Model Exchange exactly when it declares it (fuzz/src/fmi3.rs, fns3!)"
                );
            }
            targets
        }
    };
}
afsmc_fmus::for_each_fmu!(compiled3);

/// A packaged FMI 3.0 FMU loaded by dlopen (`fmi3_host::load_fmu3`) and
/// described by the compiled-in model of the same name.
pub struct Loaded3 {
    _lib: crate::fmi3_host::Loaded3,
    pub target: Target3,
}

/// Loads `fmu` and checks that it is the build of the compiled-in model
/// `M` (the same instantiation token).
pub fn load3<M: afsmc_fmi2::FmuModel>(
    fmu: &std::path::Path,
    scratch: &std::path::Path,
) -> Result<Loaded3, String> {
    std::fs::create_dir_all(scratch).map_err(|e| e.to_string())?;
    let lib = crate::fmi3_host::load_fmu3(fmu, scratch)?;
    let target = Target3::new::<M>(lib.api);
    if lib.token != target.token {
        return Err(format!(
            "{}: stale (its token is not the compiled-in model's): rebuild with scripts/package.sh",
            fmu.display()
        ));
    }
    Ok(Loaded3 { _lib: lib, target })
}

/// `build/fmi3/<id>.fmu` of the checkout.
pub fn fmu3_path(id: &str) -> std::path::PathBuf {
    let fmi2 = crate::fmi_host::fmu_path(id);
    let build = fmi2.parent().expect("build/");
    build.join("fmi3").join(format!("{id}.fmu"))
}

/// Every FMI 3.0 archive of the one list, loaded by dlopen, in the list's
/// order (the variables from the compiled-in models, the tokens compared).
pub fn packaged3(scratch: &std::path::Path) -> Result<Vec<Loaded3>, String> {
    macro_rules! each {
        ($($fmu:ident),+) => {
            vec![$(load3::<afsmc_fmus::$fmu>(&fmu3_path(stringify!($fmu)), scratch)?),+]
        };
    }
    Ok(afsmc_fmus::for_each_fmu!(each))
}

/// Whether `t`'s functions make a Model Exchange instance (freed again).
pub fn probe_me(t: &Target3) -> (bool, ()) {
    // SAFETY: valid strings; no logger; the instance, if any, is freed.
    unsafe {
        let c = (t.api.instantiate_me)(
            c"probe".as_ptr(),
            t.token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            std::ptr::null_mut(),
            None,
        );
        let made = !c.is_null();
        (t.api.free_instance)(c);
        (made, ())
    }
}

/// [`me::MeCalls`] over an FMI 3.0 instance.
struct Me3Calls<'a> {
    api: &'a Api3,
    c: fmi3Instance,
    /// The logger's count (written by the logger through the instance
    /// environment, so read, not borrowed).
    logs: *const usize,
    info: &'a MeInfo,
    is_me: bool,
}

#[allow(non_upper_case_globals)] // the standard's names
fn st3(s: fmi3Status, what: &str) -> me::St {
    match status(s, what) {
        fmi3OK => me::St::Ok,
        fmi3Warning => me::St::Warning,
        fmi3Discard => me::St::Discard,
        _ => me::St::Error,
    }
}

impl me::MeCalls for Me3Calls<'_> {
    type State = fmi3FMUState;
    fn is_me(&self) -> bool {
        self.is_me
    }
    fn info(&self) -> &MeInfo {
        self.info
    }
    fn logs(&self) -> usize {
        // SAFETY: the count lives in the slot's box, alive as long as the
        // instance; the logger writes it only during calls.
        unsafe { std::ptr::read_volatile(self.logs) }
    }
    fn free_lengths(&self) -> bool {
        true
    }
    // SAFETY (every function below): the trait's contract, forwarded.
    unsafe fn enter_event_mode(&self) -> me::St {
        st3(
            unsafe { (self.api.enter_event_mode)(self.c) },
            "fmi3EnterEventMode",
        )
    }
    unsafe fn update_discrete_states(&self) -> (me::St, bool) {
        let (mut a, mut b, mut c, mut d, mut e, mut t) = (false, false, false, false, false, 0.0);
        let r = st3(
            unsafe {
                (self.api.update_discrete_states)(
                    self.c, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t,
                )
            },
            "fmi3UpdateDiscreteStates",
        );
        (r, a)
    }
    unsafe fn enter_continuous_time_mode(&self) -> me::St {
        st3(
            unsafe { (self.api.enter_continuous_time_mode)(self.c) },
            "fmi3EnterContinuousTimeMode",
        )
    }
    unsafe fn completed_integrator_step(&self, no_prior: bool) -> me::St {
        let (mut enter, mut term) = (false, false);
        st3(
            unsafe {
                (self.api.completed_integrator_step)(self.c, no_prior, &mut enter, &mut term)
            },
            "fmi3CompletedIntegratorStep",
        )
    }
    unsafe fn set_time(&self, t: f64) -> me::St {
        st3(unsafe { (self.api.set_time)(self.c, t) }, "fmi3SetTime")
    }
    unsafe fn set_states(&self, x: &[f64]) -> me::St {
        st3(
            unsafe { (self.api.set_continuous_states)(self.c, x.as_ptr(), x.len()) },
            "fmi3SetContinuousStates",
        )
    }
    unsafe fn read(&self, what: me::Read, out: &mut [f64]) -> me::St {
        let f = match what {
            me::Read::States => self.api.get_continuous_states,
            me::Read::Derivatives => self.api.get_continuous_state_derivatives,
            me::Read::Indicators => self.api.get_event_indicators,
            me::Read::Nominals => self.api.get_nominals,
        };
        st3(
            unsafe { f(self.c, out.as_mut_ptr(), out.len()) },
            "an fmi3 ME read",
        )
    }
    unsafe fn null_arrays(&self, n: usize) -> [me::St; 2] {
        [
            st3(
                unsafe { (self.api.get_event_indicators)(self.c, std::ptr::null_mut(), n) },
                "fmi3GetEventIndicators(NULL)",
            ),
            st3(
                unsafe { (self.api.set_continuous_states)(self.c, std::ptr::null(), n) },
                "fmi3SetContinuousStates(NULL)",
            ),
        ]
    }
    unsafe fn directional(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> me::St {
        st3(
            unsafe {
                (self.api.get_directional_derivative)(
                    self.c,
                    unknowns.as_ptr(),
                    unknowns.len(),
                    knowns.as_ptr(),
                    knowns.len(),
                    seed.as_ptr(),
                    seed.len(),
                    out.as_mut_ptr(),
                    out.len(),
                )
            },
            "fmi3GetDirectionalDerivative",
        )
    }
    unsafe fn get_state(&self) -> Option<fmi3FMUState> {
        let mut st = std::ptr::null_mut();
        let r = st3(
            unsafe { (self.api.get_fmu_state)(self.c, &mut st) },
            "fmi3GetFMUState",
        );
        (r == me::St::Ok).then_some(st)
    }
    unsafe fn copy_state(&self, st: fmi3FMUState) -> Option<fmi3FMUState> {
        let mut n = 0usize;
        unsafe {
            if (self.api.serialized_size)(self.c, st, &mut n) != fmi3OK {
                return None;
            }
            let mut buf = vec![0u8; n];
            if (self.api.serialize)(self.c, st, buf.as_mut_ptr(), n) != fmi3OK {
                return None;
            }
            let mut back = std::ptr::null_mut();
            let r = (self.api.deserialize)(self.c, buf.as_ptr(), n, &mut back);
            (r == fmi3OK).then_some(back)
        }
    }
    unsafe fn set_state(&self, st: fmi3FMUState) -> me::St {
        st3(
            unsafe { (self.api.set_fmu_state)(self.c, st) },
            "fmi3SetFMUState",
        )
    }
    unsafe fn free_state(&self, mut st: fmi3FMUState) -> me::St {
        st3(
            unsafe { (self.api.free_fmu_state)(self.c, &mut st) },
            "fmi3FreeFMUState",
        )
    }
}
