//! The fuzz harness of the FMI C API (docs/reliability.md).
//!
//! The FMU functions are compiled into the fuzz targets: `export_fmu!(@fns
//! ..)` writes the same `extern "C"` functions as the cdylibs in fmus/, here
//! not exported (three models in one binary would clash) and built with
//! cargo-fuzz's coverage instrumentation, which the packaged libraries do not
//! have; libFuzzer would be blind to the FMU code behind dlopen. The very
//! same byte interpreter ([`run_calls`]) then replays any corpus against
//! the packaged libraries (`replay_packaged`, by dlopen of build/*.fmu), so
//! what the fuzzer found is also run through the shipped binaries.

// The state-handle methods of fmi_host::Inst take handles the same instance
// returned; clippy asks public functions taking raw pointers to be unsafe,
// which it does not in the main crate, where the module is private.
#[path = "../../tests/fmi_host/mod.rs"]
#[allow(clippy::not_unsafe_ptr_arg_deref)]
pub mod fmi_host;

/// The FMI 3.0 functions by dlopen or compiled in (the hosts' one `Api3`).
/// `#[macro_use]`: `host_api3!` is used in `fmi3`, declared below. The
/// state-handle methods take raw handles as `fmi_host::Inst`'s do (above).
#[path = "../../tests/fmi3_host/mod.rs"]
#[macro_use]
#[allow(clippy::not_unsafe_ptr_arg_deref)]
pub mod fmi3_host;

/// The FMI 3.0 calls (issue 15): [`fmi3::run_calls3`].
pub mod fmi3;

/// The Model Exchange calls of both versions: [`me::op`].
pub mod me;

use afsmc_fmi2::ctypes::*;
use afsmc_fmi2::FmuModel;
use fmi_host::{callbacks, Api, Capture};
use std::ffi::{c_void, CString};

/// The FMU functions of one model as its library has them: with the
/// Model Exchange functions for the models whose library exports them
/// (fmus/arm_plant: `export_fmu!(M, model_exchange)`). `compiled_in`
/// checks this list against the models' own declarations.
macro_rules! fns {
    (ArmPlant) => {
        afsmc_fmi2::export_fmu!(@fns afsmc_fmus::ArmPlant, afsmc_fmi2::ctypes, [allow(dead_code)], me);
        afsmc_fmi2::export_fmu!(@me_fns afsmc_fmus::ArmPlant, afsmc_fmi2::ctypes, [allow(dead_code)]);
    };
    ($fmu:ident) => {
        afsmc_fmi2::export_fmu!(@fns afsmc_fmus::$fmu, afsmc_fmi2::ctypes, [allow(dead_code)], cs);
    };
}

/// The function table of [`fns!`]'s module `$fmu`.
macro_rules! api_of {
    (ArmPlant) => {
        host_api!(crate::ArmPlant, model_exchange)
    };
    ($fmu:ident) => {
        host_api!(crate::$fmu)
    };
}

/// The FMU functions of each model of the one list
/// (`afsmc_fmus::for_each_fmu!`), compiled in, one module each; and
/// [`compiled_in`], which lists them in the list's order.
macro_rules! compiled {
    ($($fmu:ident),+) => {
        $(
            #[allow(non_snake_case)]
            pub mod $fmu {
                fns!($fmu);
            }
        )+
        /// Every model of the one list, compiled in.
        pub fn compiled_in() -> Vec<Target> {
            let targets = vec![$(target_of::<afsmc_fmus::$fmu>(api_of!($fmu))),+];
            for (t, id) in targets.iter().zip(afsmc_fmus::NAMES) {
                assert_eq!(
                    t.api.me.is_some(),
                    afsmc_fmus::with_model_exchange(id),
                    "{id}: its Model Exchange functions are compiled in exactly when it declares the interface (fuzz/src/lib.rs, fns!)"
                );
            }
            targets
        }
    };
}
afsmc_fmus::for_each_fmu!(compiled);

/// One FMU as the harness sees it.
pub struct Target {
    pub api: Api,
    pub guid: CString,
    pub n_real: u32,
    pub n_int: u32,
    /// The Model Exchange description (empty without the interface).
    pub me: me::MeInfo,
}

fn target_of<M: FmuModel>(api: Api) -> Target {
    let (info, table) = (M::info(), M::table());
    let xml = afsmc_fmi2::xml::model_description(&info, &table);
    let n_real = xml.matches("<Real").count() as u32;
    Target {
        api,
        guid: CString::new(afsmc_fmi2::xml::guid(&info, &table)).unwrap(),
        n_real,
        n_int: xml.matches("<Integer").count() as u32,
        me: me_info(
            &xml,
            n_real,
            info.model_exchange.map_or(0, |m| m.event_indicators),
        ),
    }
}

/// The Model Exchange sets of an FMI 2.0 description: knowns (inputs and
/// the states, which the derivatives name by their 1-based index) and
/// unknowns (outputs and derivatives), Reals only.
fn me_info(xml: &str, n_real: u32, nz: usize) -> me::MeInfo {
    let attr = |tag: &str, key: &str| -> Option<String> {
        let k = format!(" {key}=\"");
        let at = tag.find(&k)? + k.len();
        Some(tag[at..at + tag[at..].find('"')?].to_owned())
    };
    // (value reference, causality, derivative of index), None for non-Reals.
    let mut vars = Vec::new();
    for (at, _) in xml.match_indices("<ScalarVariable ") {
        let rest = &xml[at..];
        let end = rest.find("</ScalarVariable>").unwrap_or(rest.len());
        let (tag, body) = (&rest[..rest.find('>').unwrap_or(end)], &rest[..end]);
        let real = body.contains("<Real");
        let vr: Option<u32> = attr(tag, "valueReference").and_then(|v| v.parse().ok());
        let der: Option<usize> = body
            .find("<Real")
            .and_then(|r| attr(&body[r..], "derivative"))
            .and_then(|d| d.parse().ok());
        vars.push((real, vr, attr(tag, "causality"), der));
    }
    let mut info = me::MeInfo {
        nz,
        n_vr: n_real,
        ..me::MeInfo::default()
    };
    for (real, vr, causality, der) in &vars {
        let (true, Some(vr)) = (*real, *vr) else {
            continue;
        };
        match causality.as_deref() {
            Some("input") => info.knowns.push((vr, 1)),
            Some("output") => info.unknowns.push((vr, 1)),
            _ => {}
        }
        if let Some(state) = der.and_then(|i| vars.get(i.wrapping_sub(1))) {
            info.unknowns.push((vr, 1));
            if let Some(svr) = state.1 {
                info.knowns.push((svr, 1));
            }
            info.nx += 1;
        }
    }
    info
}

/// The fuzzer's bytes as a stream of choices; zeros when exhausted.
pub struct Bytes<'a> {
    d: &'a [u8],
    p: usize,
}

impl<'a> Bytes<'a> {
    pub fn new(d: &'a [u8]) -> Self {
        Bytes { d, p: 0 }
    }
    pub fn done(&self) -> bool {
        self.p >= self.d.len()
    }
    pub fn u8(&mut self) -> u8 {
        let b = self.d.get(self.p).copied().unwrap_or(0);
        self.p += 1;
        b
    }
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    pub fn u64(&mut self) -> u64 {
        (self.u32() as u64) | ((self.u32() as u64) << 32)
    }
    pub fn rest(&mut self) -> &'a [u8] {
        let r = self.d.get(self.p..).unwrap_or(&[]);
        self.p = self.d.len();
        r
    }
    /// A Real biased to the values that break things.
    pub fn real(&mut self) -> f64 {
        match self.u8() % 20 {
            0 => 0.0,
            1 => -0.0,
            2 => 1.0,
            3 => -1.0,
            4 => f64::NAN,
            5 => f64::INFINITY,
            6 => f64::NEG_INFINITY,
            7 => f64::MAX,
            8 => f64::MIN,
            9 => f64::MIN_POSITIVE,
            10 => 5e-324,
            11 => 1e-3,
            12 => 1e300,
            13 => -1e300,
            14 | 15 => f64::from_bits(self.u64()),
            _ => (self.u8() as f64 - 128.0) / 32.0,
        }
    }
    /// A value reference: mostly valid, sometimes just past the end,
    /// sometimes anything.
    pub fn vr(&mut self, n: u32) -> u32 {
        match self.u8() % 8 {
            0 => self.u32(),
            1 => n.wrapping_add(self.u8() as u32 % 4),
            _ => self.u8() as u32 % n.max(1),
        }
    }
    /// A step size: nominal, degenerate or anything.
    pub fn step(&mut self) -> f64 {
        match self.u8() % 12 {
            0 => 0.0,
            1 => -1e-3,
            2 => f64::NAN,
            3 => f64::INFINITY,
            4 => 1e-12,
            5 => 0.5,
            6 => self.real(),
            7 => 1e-2,
            _ => 1e-3,
        }
    }
}

/// Checks what every call must satisfy, whatever came before: a status of
/// the standard's enumeration, and never fmi2Fatal (a caught panic) or
/// fmi2Pending (doStep is synchronous).
fn status(s: fmi2Status, what: &str) -> fmi2Status {
    assert!(s <= fmi2Error, "{what} answered status {s}");
    s
}

struct Slot {
    c: fmi2Component,
    cap: Box<Capture>,
    _cb: Box<fmi2CallbackFunctions>,
    /// The time the harness believes the instance is at.
    t: f64,
    states: Vec<fmi2FMUstate>,
    /// Instantiated as Model Exchange, and what the harness knows of it.
    is_me: bool,
    track: me::Track,
}

const CATEGORIES: [&std::ffi::CStr; 8] = [
    c"logEvents",
    c"logStatusWarning",
    c"logStatusDiscard",
    c"logStatusError",
    c"logStatusFatal",
    c"logAll",
    c"",
    c"noSuchCategory",
];

/// Interprets `data` as a sequence of FMI calls on target `t` (op codes
/// below) and checks the answers. Only calls the standard allows a master
/// to make with these pointers are made: no freed or foreign handle is
/// passed, arrays have the length given, so anything that goes wrong is the
/// FMU's fault. Order, state, value references, values and sizes are free.
pub fn run_calls(t: &Target, data: &[u8]) {
    let api = &t.api;
    let mut b = Bytes::new(data);
    let mut slots: Vec<Slot> = Vec::new();
    let mut ops = 0;
    while !b.done() && ops < 400 {
        ops += 1;
        let op = b.u8() % 28;
        if op == 0 || slots.is_empty() {
            if slots.len() < 3 {
                instantiate(t, &mut b, &mut slots);
            }
            continue;
        }
        let k = b.u8() as usize % slots.len();
        let s = &mut slots[k];
        let c = s.c;
        if op >= 26 {
            // Model Exchange, where the library has it (Co-Simulation
            // instances of it included, which must refuse every call).
            if let Some(me_api) = &api.me {
                let calls = Me2Calls {
                    api,
                    me: me_api,
                    c,
                    logs: &s.cap.count,
                    info: &t.me,
                    is_me: s.is_me,
                };
                // SAFETY: a live instance of this library; `me::op` passes
                // only arrays of the lengths it gives.
                unsafe { me::op(&calls, &mut b, &mut s.track) };
            }
            continue;
        }
        // The calls below may move a Model Exchange instance anywhere.
        s.track.mode = None;
        // SAFETY (every call below): `c` is a live instance of `api`'s
        // library, every array pointer points to as many elements as the
        // length passed, every state handle is live and of this library.
        unsafe {
            match op {
                1 => {
                    free_slot(api, slots.swap_remove(k));
                }
                2 => {
                    let tol_def = b.u8() as i32 % 2;
                    let tol = b.real();
                    let start = if b.u8().is_multiple_of(4) {
                        b.real()
                    } else {
                        0.0
                    };
                    let stop_def = b.u8() as i32 % 2;
                    let stop = if b.u8().is_multiple_of(2) {
                        b.real()
                    } else {
                        start + 1.0
                    };
                    let r = status(
                        (api.setup_experiment)(c, tol_def, tol, start, stop_def, stop),
                        "fmi2SetupExperiment",
                    );
                    if r == fmi2OK {
                        s.t = start;
                        s.track.t = start;
                    }
                }
                3 => {
                    if status((api.enter_initialization_mode)(c), "enter") == fmi2OK && s.is_me {
                        s.track.mode = Some(me::Mode::Initialization);
                    }
                }
                4 => {
                    // Model Exchange leaves Initialization Mode into Event
                    // Mode (3_2).
                    if status((api.exit_initialization_mode)(c), "exit") == fmi2OK && s.is_me {
                        s.track.mode = Some(me::Mode::Event);
                    }
                }
                5 => {
                    status((api.terminate)(c), "terminate");
                }
                6 => {
                    if status((api.reset)(c), "reset") == fmi2OK {
                        s.t = 0.0;
                        s.track.t = 0.0;
                        if s.is_me {
                            s.track.mode = Some(me::Mode::Instantiated);
                        }
                    }
                }
                7 => {
                    let n = b.u8() as usize % 9;
                    let vr: Vec<u32> = (0..n).map(|_| b.vr(t.n_real)).collect();
                    let mut v = vec![0.0; n];
                    let r = status((api.get_real)(c, vr.as_ptr(), n, v.as_mut_ptr()), "get");
                    if r == fmi2OK {
                        assert!(
                            v.iter().all(|x| x.is_finite()),
                            "fmi2GetReal OK with a non-finite value: {vr:?} -> {v:?}"
                        );
                    }
                }
                8 => {
                    let n = b.u8() as usize % 9;
                    let vr: Vec<u32> = (0..n).map(|_| b.vr(t.n_real)).collect();
                    let v: Vec<f64> = (0..n).map(|_| b.real()).collect();
                    status((api.set_real)(c, vr.as_ptr(), n, v.as_ptr()), "set");
                }
                9 => {
                    let n = b.u8() as usize % 5;
                    let vr: Vec<u32> = (0..n).map(|_| b.vr(t.n_int)).collect();
                    let mut v = vec![0; n];
                    status((api.get_integer)(c, vr.as_ptr(), n, v.as_mut_ptr()), "geti");
                }
                10 => {
                    let n = b.u8() as usize % 5;
                    let vr: Vec<u32> = (0..n).map(|_| b.vr(t.n_int)).collect();
                    let v: Vec<i32> = (0..n)
                        .map(|_| match b.u8() % 4 {
                            0 => b.u32() as i32,
                            _ => b.u8() as i32 % 5 - 1,
                        })
                        .collect();
                    status((api.set_integer)(c, vr.as_ptr(), n, v.as_ptr()), "seti");
                }
                11 => {
                    let n = b.u8() as usize % 3;
                    let vr: Vec<u32> = (0..n).map(|_| b.vr(2)).collect();
                    let mut v = vec![0; n];
                    status((api.get_boolean)(c, vr.as_ptr(), n, v.as_mut_ptr()), "getb");
                    let w: Vec<i32> = (0..n).map(|_| b.u8() as i32).collect();
                    status((api.set_boolean)(c, vr.as_ptr(), n, w.as_ptr()), "setb");
                }
                12 => {
                    let n = b.u8() as usize % 3;
                    let vr: Vec<u32> = (0..n).map(|_| b.vr(2)).collect();
                    let mut v: Vec<fmi2String> = vec![std::ptr::null(); n];
                    status((api.get_string)(c, vr.as_ptr(), n, v.as_mut_ptr()), "gets");
                    let strs: Vec<fmi2String> = (0..n).map(|_| c"text".as_ptr()).collect();
                    status((api.set_string)(c, vr.as_ptr(), n, strs.as_ptr()), "sets");
                }
                13 => {
                    let at = match b.u8() % 6 {
                        0 => b.real(),
                        1 => s.t + 1e-6,
                        _ => s.t,
                    };
                    let h = b.step();
                    let r = status((api.do_step)(c, at, h, b.u8() as i32 % 2), "doStep");
                    if s.is_me {
                        assert_eq!(r, fmi2Error, "fmi2DoStep on a Model Exchange instance");
                    }
                    if r == fmi2OK {
                        s.t = at + h;
                    }
                }
                14 => {
                    // Many nominal steps, to reach deep into a run.
                    let n = 1 + b.u8() as usize % 64;
                    let h = if b.u8().is_multiple_of(2) { 1e-3 } else { 1e-2 };
                    for _ in 0..n {
                        if status((api.do_step)(c, s.t, h, fmi2True), "doStep") != fmi2OK {
                            break;
                        }
                        s.t += h;
                    }
                }
                15 => {
                    // New state or reuse of an existing handle.
                    let reuse = !s.states.is_empty() && b.u8().is_multiple_of(2);
                    if reuse {
                        let j = b.u8() as usize % s.states.len();
                        let mut h = s.states[j];
                        status((api.get_fmu_state)(c, &mut h), "getState");
                        assert_eq!(h, s.states[j], "fmi2GetFMUstate replaced a given handle");
                    } else if s.states.len() < 4 {
                        let mut h: fmi2FMUstate = std::ptr::null_mut();
                        if status((api.get_fmu_state)(c, &mut h), "getState") == fmi2OK {
                            assert!(!h.is_null());
                            s.states.push(h);
                        }
                    }
                }
                16 => {
                    if !s.states.is_empty() {
                        let j = b.u8() as usize % s.states.len();
                        let st = s.states[j];
                        if status((api.set_fmu_state)(c, st), "setState") == fmi2OK {
                            let mut tt = 0.0;
                            if (api.get_real_status)(c, fmi2LastSuccessfulTime, &mut tt) == fmi2OK {
                                s.t = tt;
                            }
                        }
                    } else {
                        status(
                            (api.set_fmu_state)(c, std::ptr::null_mut()),
                            "setState(NULL)",
                        );
                    }
                }
                17 => {
                    if !s.states.is_empty() {
                        let j = b.u8() as usize % s.states.len();
                        let mut st = s.states.swap_remove(j);
                        status((api.free_fmu_state)(c, &mut st), "freeState");
                    } else {
                        let mut st: fmi2FMUstate = std::ptr::null_mut();
                        status((api.free_fmu_state)(c, &mut st), "freeState(NULL)");
                    }
                }
                18 => {
                    if !s.states.is_empty() {
                        let j = b.u8() as usize % s.states.len();
                        serialize_roundtrip(api, s, j, &mut b);
                    }
                }
                19 => {
                    // Random bytes into a new or an existing state.
                    let n = b.u8() as usize;
                    let bytes: Vec<u8> = (0..n).map(|_| b.u8()).collect();
                    let into_existing = !s.states.is_empty() && b.u8().is_multiple_of(2);
                    let mut h = if into_existing {
                        s.states[0]
                    } else {
                        std::ptr::null_mut()
                    };
                    let r = status(
                        (api.deserialize)(c, bytes.as_ptr().cast(), n, &mut h),
                        "deserialize",
                    );
                    if !into_existing && r == fmi2OK {
                        s.states.push(h);
                    }
                }
                20 => {
                    let on = b.u8() as i32 % 2;
                    let n = b.u8() as usize % 4;
                    let idx: Vec<usize> =
                        (0..n).map(|_| b.u8() as usize % CATEGORIES.len()).collect();
                    let cats: Vec<fmi2String> =
                        idx.iter().map(|&i| CATEGORIES[i].as_ptr()).collect();
                    let r = status(
                        (api.set_debug_logging)(c, on, n, cats.as_ptr()),
                        "debugLogging",
                    );
                    // Whether errors still reach the logger: known for
                    // all categories at once, or the error categories on.
                    let errors_on = idx.iter().any(|&i| {
                        matches!(CATEGORIES[i].to_bytes(), b"logStatusError" | b"logAll")
                    });
                    let on = on != 0;
                    s.track.errors_logged = if r != fmi2OK {
                        false
                    } else if n == 0 {
                        on
                    } else if on {
                        errors_on || s.track.errors_logged
                    } else {
                        false
                    };
                }
                21 => {
                    let kind = match b.u8() % 5 {
                        4 => b.u32(),
                        k => k as u32,
                    };
                    let mut st = 0;
                    let mut r = 0.0;
                    let mut i = 0;
                    let mut bo = 0;
                    let mut sp: fmi2String = std::ptr::null();
                    status((api.get_status)(c, kind, &mut st), "status");
                    status((api.get_real_status)(c, kind, &mut r), "realStatus");
                    status((api.get_integer_status)(c, kind, &mut i), "intStatus");
                    status((api.get_boolean_status)(c, kind, &mut bo), "boolStatus");
                    status((api.get_string_status)(c, kind, &mut sp), "stringStatus");
                    status((api.cancel_step)(c), "cancel");
                }
                22 => {
                    let vr = [b.vr(t.n_real), b.vr(t.n_real)];
                    let seed = [b.real(), b.real()];
                    let mut out = [0.0; 2];
                    let order = [b.u8() as i32, 1];
                    status(
                        (api.get_directional_derivative)(
                            c,
                            vr.as_ptr(),
                            2,
                            vr.as_ptr(),
                            2,
                            seed.as_ptr(),
                            out.as_mut_ptr(),
                        ),
                        "dirDer",
                    );
                    status(
                        (api.set_real_input_derivatives)(
                            c,
                            vr.as_ptr(),
                            2,
                            order.as_ptr(),
                            seed.as_ptr(),
                        ),
                        "setDer",
                    );
                    status(
                        (api.get_real_output_derivatives)(
                            c,
                            vr.as_ptr(),
                            2,
                            order.as_ptr(),
                            out.as_mut_ptr(),
                        ),
                        "getDer",
                    );
                }
                23 => {
                    // NULL arrays with a non-zero length and a NULL
                    // component: refused, never dereferenced.
                    let n = 1 + b.u8() as usize % 4;
                    let vr = [0u32; 4];
                    assert_eq!(
                        (api.get_real)(c, std::ptr::null(), n, std::ptr::null_mut()),
                        fmi2Error
                    );
                    assert_eq!(
                        (api.set_real)(c, vr.as_ptr(), n, std::ptr::null()),
                        fmi2Error
                    );
                    let null = std::ptr::null_mut();
                    assert_eq!((api.do_step)(null, 0.0, 1e-3, 1), fmi2Error);
                    assert_eq!(
                        (api.get_real)(null, vr.as_ptr(), 0, std::ptr::null_mut()),
                        fmi2Error
                    );
                    assert_eq!(
                        (api.deserialize)(c, std::ptr::null(), n, &mut std::ptr::null_mut()),
                        fmi2Error
                    );
                    (api.free_instance)(null);
                }
                24 => {
                    // A consistent snapshot: the reads after
                    // get/serialize/deserialize/set equal those before.
                    snapshot_invariant(t, s);
                }
                _ => {
                    // Read everything (also exercises Initialization Mode
                    // recomputation after sets).
                    let vr: Vec<u32> = (0..t.n_real).collect();
                    let mut v = vec![0.0; vr.len()];
                    if status(
                        (api.get_real)(c, vr.as_ptr(), vr.len(), v.as_mut_ptr()),
                        "getAll",
                    ) == fmi2OK
                    {
                        assert!(
                            v.iter().all(|x| x.is_finite()),
                            "non-finite Real read with fmi2OK: {v:?}"
                        );
                    }
                }
            }
        }
    }
    for s in slots {
        free_slot(api, s);
    }
}

fn instantiate(t: &Target, b: &mut Bytes, slots: &mut Vec<Slot>) {
    let api = &t.api;
    let mut cap = Capture::new();
    let cb = Box::new(callbacks(&mut cap));
    let name_c = CString::new(format!("fuzz{}", slots.len())).unwrap();
    let wrong = CString::new("{not-the-guid}").unwrap();
    let mode = b.u8();
    let me = t.api.me.is_some();
    // Mostly a valid instantiation; the rest probes each refusal. A
    // library with Model Exchange also gets valid Model Exchange
    // instances (modes 2, 10, 11).
    let (name, ty, guid, res) = match mode % 12 {
        10 | 11 if me => (
            name_c.as_ptr(),
            fmi2ModelExchange,
            t.guid.as_ptr(),
            std::ptr::null(),
        ),
        0 => (
            std::ptr::null(),
            fmi2CoSimulation,
            t.guid.as_ptr(),
            std::ptr::null(),
        ),
        1 => (
            c"  ".as_ptr(),
            fmi2CoSimulation,
            t.guid.as_ptr(),
            std::ptr::null(),
        ),
        2 => (
            name_c.as_ptr(),
            fmi2ModelExchange,
            t.guid.as_ptr(),
            std::ptr::null(),
        ),
        3 => (
            name_c.as_ptr(),
            fmi2CoSimulation,
            wrong.as_ptr(),
            std::ptr::null(),
        ),
        4 => (
            name_c.as_ptr(),
            fmi2CoSimulation,
            std::ptr::null(),
            std::ptr::null(),
        ),
        5 => (
            name_c.as_ptr(),
            7,
            t.guid.as_ptr(),
            c"http://example/x".as_ptr(),
        ),
        6 => (
            name_c.as_ptr(),
            fmi2CoSimulation,
            t.guid.as_ptr(),
            c"file:///tmp/r%20s/".as_ptr(),
        ),
        7 => (
            name_c.as_ptr(),
            fmi2CoSimulation,
            t.guid.as_ptr(),
            c"file:/%zz".as_ptr(),
        ),
        _ => (
            name_c.as_ptr(),
            fmi2CoSimulation,
            t.guid.as_ptr(),
            std::ptr::null(),
        ),
    };
    let logging = b.u8() as i32 % 2;
    let cb_ptr: *const fmi2CallbackFunctions = if b.u8() == 255 {
        std::ptr::null()
    } else {
        &*cb
    };
    // SAFETY: strings NUL-terminated or NULL, the callback struct (or NULL)
    // and its environment `cap` outlive the instance (kept in the slot).
    let c = unsafe { (api.instantiate)(name, ty, guid, res, cb_ptr, fmi2False, logging) };
    let valid = (mode % 12 >= 6 || (mode % 12 == 2 && me)) && !cb_ptr.is_null();
    assert_eq!(!c.is_null(), valid, "fmi2Instantiate mode {}", mode % 12);
    if !c.is_null() {
        let is_me = ty == fmi2ModelExchange;
        slots.push(Slot {
            c,
            cap,
            _cb: cb,
            t: 0.0,
            states: Vec::new(),
            is_me,
            track: me::Track::new(is_me),
        });
    }
}

/// [`me::MeCalls`] over an FMI 2.0 instance of a library with Model
/// Exchange.
struct Me2Calls<'a> {
    api: &'a Api,
    me: &'a fmi_host::MeApi,
    c: fmi2Component,
    /// The C logger's message count (written by the FMU through the
    /// callback environment, so read, not borrowed).
    logs: *const std::ffi::c_int,
    info: &'a me::MeInfo,
    is_me: bool,
}

#[allow(non_upper_case_globals)] // the standard's names
fn st2(s: fmi2Status, what: &str) -> me::St {
    match status(s, what) {
        fmi2OK => me::St::Ok,
        fmi2Warning => me::St::Warning,
        fmi2Discard => me::St::Discard,
        _ => me::St::Error,
    }
}

impl me::MeCalls for Me2Calls<'_> {
    type State = fmi2FMUstate;
    fn is_me(&self) -> bool {
        self.is_me
    }
    fn info(&self) -> &me::MeInfo {
        self.info
    }
    fn logs(&self) -> usize {
        // SAFETY: the count lives in the slot's Capture, alive as long as
        // the instance; the logger writes it only during calls.
        unsafe { std::ptr::read_volatile(self.logs) as usize }
    }
    fn free_lengths(&self) -> bool {
        false
    }
    // SAFETY (every function below): the trait's contract, forwarded.
    unsafe fn enter_event_mode(&self) -> me::St {
        st2(
            unsafe { (self.me.enter_event_mode)(self.c) },
            "fmi2EnterEventMode",
        )
    }
    unsafe fn update_discrete_states(&self) -> (me::St, bool) {
        let mut e = fmi2EventInfo::default();
        let r = st2(
            unsafe { (self.me.new_discrete_states)(self.c, &mut e) },
            "fmi2NewDiscreteStates",
        );
        (r, e.newDiscreteStatesNeeded != fmi2False)
    }
    unsafe fn enter_continuous_time_mode(&self) -> me::St {
        st2(
            unsafe { (self.me.enter_continuous_time_mode)(self.c) },
            "fmi2EnterContinuousTimeMode",
        )
    }
    unsafe fn completed_integrator_step(&self, no_prior: bool) -> me::St {
        let (mut enter, mut term) = (fmi2False, fmi2False);
        st2(
            unsafe {
                (self.me.completed_integrator_step)(
                    self.c,
                    no_prior as fmi2Boolean,
                    &mut enter,
                    &mut term,
                )
            },
            "fmi2CompletedIntegratorStep",
        )
    }
    unsafe fn set_time(&self, t: f64) -> me::St {
        st2(unsafe { (self.me.set_time)(self.c, t) }, "fmi2SetTime")
    }
    unsafe fn set_states(&self, x: &[f64]) -> me::St {
        st2(
            unsafe { (self.me.set_continuous_states)(self.c, x.as_ptr(), x.len()) },
            "fmi2SetContinuousStates",
        )
    }
    unsafe fn read(&self, what: me::Read, out: &mut [f64]) -> me::St {
        let f = match what {
            me::Read::States => self.me.get_continuous_states,
            me::Read::Derivatives => self.me.get_derivatives,
            me::Read::Indicators => self.me.get_event_indicators,
            me::Read::Nominals => self.me.get_nominals,
        };
        st2(
            unsafe { f(self.c, out.as_mut_ptr(), out.len()) },
            "an fmi2 ME read",
        )
    }
    unsafe fn null_arrays(&self, n: usize) -> [me::St; 2] {
        let null = std::ptr::null_mut();
        [
            st2(
                unsafe { (self.me.get_derivatives)(self.c, null, n) },
                "fmi2GetDerivatives(NULL)",
            ),
            st2(
                unsafe { (self.me.set_continuous_states)(self.c, null, n) },
                "fmi2SetContinuousStates(NULL)",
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
        assert!(seed.len() == knowns.len() && out.len() == unknowns.len());
        st2(
            unsafe {
                (self.api.get_directional_derivative)(
                    self.c,
                    unknowns.as_ptr(),
                    unknowns.len(),
                    knowns.as_ptr(),
                    knowns.len(),
                    seed.as_ptr(),
                    out.as_mut_ptr(),
                )
            },
            "fmi2GetDirectionalDerivative",
        )
    }
    unsafe fn get_state(&self) -> Option<fmi2FMUstate> {
        let mut st = std::ptr::null_mut();
        let r = st2(
            unsafe { (self.api.get_fmu_state)(self.c, &mut st) },
            "fmi2GetFMUstate",
        );
        (r == me::St::Ok).then_some(st)
    }
    unsafe fn copy_state(&self, st: fmi2FMUstate) -> Option<fmi2FMUstate> {
        let mut n = 0usize;
        unsafe {
            if (self.api.serialized_size)(self.c, st, &mut n) != fmi2OK {
                return None;
            }
            let mut buf = vec![0u8; n];
            if (self.api.serialize)(self.c, st, buf.as_mut_ptr().cast(), n) != fmi2OK {
                return None;
            }
            let mut back = std::ptr::null_mut();
            let r = (self.api.deserialize)(self.c, buf.as_ptr().cast(), n, &mut back);
            (r == fmi2OK).then_some(back)
        }
    }
    unsafe fn set_state(&self, st: fmi2FMUstate) -> me::St {
        st2(
            unsafe { (self.api.set_fmu_state)(self.c, st) },
            "fmi2SetFMUstate",
        )
    }
    unsafe fn free_state(&self, mut st: fmi2FMUstate) -> me::St {
        st2(
            unsafe { (self.api.free_fmu_state)(self.c, &mut st) },
            "fmi2FreeFMUstate",
        )
    }
}

fn free_slot(api: &Api, mut s: Slot) {
    // SAFETY: live states of this instance, then the live instance; none
    // is used afterwards.
    unsafe {
        for mut st in s.states.drain(..) {
            assert_eq!((api.free_fmu_state)(s.c, &mut st), fmi2OK);
        }
        (api.free_instance)(s.c);
    }
    let _ = s.cap.count;
}

/// serialize -> deserialize -> serialize gives the same bytes; a wrong
/// buffer size is refused.
///
/// # Safety
/// `s` holds a live instance and live states of `api`'s library.
unsafe fn serialize_roundtrip(api: &Api, s: &mut Slot, j: usize, b: &mut Bytes) {
    let c = s.c;
    let st = s.states[j];
    let mut n = 0usize;
    // SAFETY: as the function's contract; buffers valid for their lengths.
    unsafe {
        if status((api.serialized_size)(c, st, &mut n), "size") != fmi2OK {
            return;
        }
        let short = b.u8().is_multiple_of(4);
        let len = if short {
            n.saturating_sub(1 + b.u8() as usize)
        } else {
            n
        };
        let mut buf = vec![0u8; len];
        let r = status(
            (api.serialize)(c, st, buf.as_mut_ptr().cast(), len),
            "serialize",
        );
        if short {
            assert_ne!(r, fmi2OK, "serialize into a short buffer answered OK");
            return;
        }
        if r != fmi2OK {
            return;
        }
        let mut h: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            (api.deserialize)(c, buf.as_ptr().cast(), len, &mut h),
            fmi2OK,
            "own serialized state refused: {}",
            s.cap.text()
        );
        let mut n2 = 0usize;
        assert_eq!((api.serialized_size)(c, h, &mut n2), fmi2OK);
        let mut buf2 = vec![0u8; n2];
        assert_eq!((api.serialize)(c, h, buf2.as_mut_ptr().cast(), n2), fmi2OK);
        assert_eq!(buf, buf2, "serialize(deserialize(b)) != b");
        if s.states.len() < 4 {
            s.states.push(h);
        } else {
            assert_eq!((api.free_fmu_state)(c, &mut h), fmi2OK);
        }
    }
}

/// Reads all Reals, takes a state, serializes it, deserializes into a new
/// state, sets that, reads again: the values must be identical.
fn snapshot_invariant(t: &Target, s: &mut Slot) {
    let api = &t.api;
    let c = s.c;
    let vr: Vec<u32> = (0..t.n_real).collect();
    let mut before = vec![0.0; vr.len()];
    let mut after = vec![0.0; vr.len()];
    // SAFETY: a live instance; arrays of the given lengths; the states are
    // made and freed here.
    unsafe {
        if (api.get_real)(c, vr.as_ptr(), vr.len(), before.as_mut_ptr()) != fmi2OK {
            return;
        }
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        if (api.get_fmu_state)(c, &mut st) != fmi2OK {
            return;
        }
        let mut n = 0usize;
        assert_eq!((api.serialized_size)(c, st, &mut n), fmi2OK);
        let mut buf = vec![0u8; n];
        assert_eq!((api.serialize)(c, st, buf.as_mut_ptr().cast(), n), fmi2OK);
        let mut st2: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            (api.deserialize)(c, buf.as_ptr().cast(), n, &mut st2),
            fmi2OK,
            "{}",
            s.cap.text()
        );
        assert_eq!((api.set_fmu_state)(c, st2), fmi2OK, "{}", s.cap.text());
        assert_eq!(
            (api.get_real)(c, vr.as_ptr(), vr.len(), after.as_mut_ptr()),
            fmi2OK,
            "get after set of own state: {}",
            s.cap.text()
        );
        let same = before
            .iter()
            .zip(&after)
            .all(|(x, y)| x.to_bits() == y.to_bits());
        assert!(
            same,
            "state round trip changed values:\n{before:?}\n{after:?}"
        );
        assert_eq!((api.free_fmu_state)(c, &mut st), fmi2OK);
        assert_eq!((api.free_fmu_state)(c, &mut st2), fmi2OK);
    }
}

/// A valid serialized state of a running instance of `t` (a few steps in).
pub fn valid_state_bytes(t: &Target) -> Vec<u8> {
    let api = &t.api;
    let mut cap = Capture::new();
    let cb = callbacks(&mut cap);
    // SAFETY: valid strings and callbacks outliving the instance, freed
    // here; arrays of the given lengths.
    unsafe {
        let c = (api.instantiate)(
            c"seed".as_ptr(),
            fmi2CoSimulation,
            t.guid.as_ptr(),
            std::ptr::null(),
            &cb,
            fmi2False,
            fmi2False,
        );
        assert!(!c.is_null());
        assert_eq!((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!((api.enter_initialization_mode)(c), fmi2OK);
        assert_eq!((api.exit_initialization_mode)(c), fmi2OK);
        for k in 0..5 {
            assert_eq!((api.do_step)(c, k as f64 * 1e-3, 1e-3, 1), fmi2OK);
        }
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!((api.get_fmu_state)(c, &mut st), fmi2OK);
        let mut n = 0;
        assert_eq!((api.serialized_size)(c, st, &mut n), fmi2OK);
        let mut buf = vec![0u8; n];
        assert_eq!((api.serialize)(c, st, buf.as_mut_ptr().cast(), n), fmi2OK);
        assert_eq!((api.free_fmu_state)(c, &mut st), fmi2OK);
        (api.free_instance)(c);
        buf
    }
}

/// Bytes into fmi2DeSerializeFMUstate: raw (mode even) or a valid state
/// mutated at fuzzer-chosen places with the checksum recomputed (mode
/// odd), so that the fuzzer gets past the CRC into the field checks. An
/// accepted state is then set, read and stepped from.
pub fn run_deserialize(t: &Target, valid: &[u8], data: &[u8]) {
    let api = &t.api;
    let mut b = Bytes::new(data);
    let mode = b.u8();
    let bytes: Vec<u8> = if mode.is_multiple_of(2) {
        b.rest().to_vec()
    } else {
        let mut v = valid.to_vec();
        let edits = b.u8() % 8;
        for _ in 0..edits {
            if v.is_empty() {
                break;
            }
            let at = b.u16() as usize % v.len();
            match b.u8() % 5 {
                0 => v[at] ^= b.u8(),
                1 => {
                    let x = b.real().to_le_bytes();
                    let end = (at + 8).min(v.len());
                    v[at..end].copy_from_slice(&x[..end - at]);
                }
                2 => v.truncate(at),
                3 => v.insert(at, b.u8()),
                _ => {
                    let x = b.u32().to_le_bytes();
                    let end = (at + 4).min(v.len());
                    v[at..end].copy_from_slice(&x[..end - at]);
                }
            }
        }
        if mode % 4 == 1 && v.len() >= 4 {
            let n = v.len() - 4;
            let crc = crc32fast::hash(&v[..n]);
            v[n..].copy_from_slice(&crc.to_le_bytes());
        }
        v
    };
    let mut cap = Capture::new();
    let cb = callbacks(&mut cap);
    // SAFETY: valid strings and callbacks outliving the instance, freed
    // here; buffers of the given lengths; states made and freed here.
    unsafe {
        let c = (api.instantiate)(
            c"deser".as_ptr(),
            fmi2CoSimulation,
            t.guid.as_ptr(),
            std::ptr::null(),
            &cb,
            fmi2False,
            (mode >> 2) as i32 & 1,
        );
        assert!(!c.is_null());
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        if mode & 0x10 != 0 {
            // Into an existing handle.
            assert_eq!((api.get_fmu_state)(c, &mut st), fmi2OK);
        }
        let had = st;
        let r = status(
            (api.deserialize)(c, bytes.as_ptr().cast(), bytes.len(), &mut st),
            "deserialize",
        );
        if r == fmi2OK {
            assert!(!st.is_null());
            if status((api.set_fmu_state)(c, st), "setState") == fmi2OK {
                let vr: Vec<u32> = (0..t.n_real).collect();
                let mut v = vec![0.0; vr.len()];
                if status(
                    (api.get_real)(c, vr.as_ptr(), vr.len(), v.as_mut_ptr()),
                    "get",
                ) == fmi2OK
                {
                    assert!(
                        v.iter().all(|x| x.is_finite()),
                        "non-finite after restore: {v:?}"
                    );
                }
                let mut tt = 0.0;
                status(
                    (api.get_real_status)(c, fmi2LastSuccessfulTime, &mut tt),
                    "time",
                );
                for k in 0..3 {
                    status((api.do_step)(c, tt + k as f64 * 1e-3, 1e-3, 1), "doStep");
                }
            }
        } else {
            assert_eq!(st, had, "a refused deserialize changed the handle");
        }
        if !st.is_null() {
            assert_eq!((api.free_fmu_state)(c, &mut st), fmi2OK);
        }
        (api.free_instance)(c);
    }
    let _: *mut c_void = std::ptr::null_mut();
}
