//! The C boundary: every `extern "C"` function that [`export_fmu!`]
//! writes calls one of these generic functions, which
//! - turn the component pointer into an instance (NULL and foreign pointers
//!   refused),
//! - turn (pointer, length) pairs into slices (a NULL array with a non-zero
//!   length is refused),
//! - run the safe implementation under `catch_unwind`, so that a panic
//!   becomes fmi2Fatal with a log message and never unwinds into C.
//!
//! All `unsafe` of the FMI layer is here, each block with its SAFETY note.
//!
//! [`export_fmu!`]: crate::export_fmu

use super::ctypes as c;
use super::instance::{Instance, MeHooks, Status, MAGIC};
use super::logging::{log_once, Logger};
use super::model::{ContinuousModel, FmuModel};
use super::snapshot::Saved;
use super::state::{Func, Interface};
use std::any::Any;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A heap-allocated FMU state handed to the master as `fmi2FMUstate` (and,
/// by the FMI 3.0 layer, as `fmi3FMUState`).
#[repr(C)]
pub struct StateBox {
    magic: u64,
    pub saved: Saved,
}
const STATE_MAGIC: u64 = 0x4146_534d_4353_5441; // "AFSMCSTA"

/// The text of a caught panic.
pub fn panic_text(p: &(dyn Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_owned()
    }
}

/// Runs `body` on the instance `comp` under `catch_unwind`, behind the one
/// gate of the state machine: `body` runs only when 4_2 allows `f` in the
/// instance's state ([`Instance::gate`]); otherwise the call is refused
/// with fmi2Error before any argument is looked at.
///
/// # Safety
/// `comp` must be NULL or a pointer returned by [`instantiate`] for the same
/// model type and not yet freed (the standard's contract with the master).
unsafe fn with<M: FmuModel>(
    comp: c::fmi2Component,
    f: Func,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    if comp.is_null() {
        return c::fmi2Error;
    }
    // SAFETY: non-NULL and, by the contract above, pointing to an
    // `Instance<M>`, whose first field (repr(C)) is the u64 magic; a foreign
    // pointer most likely fails this comparison and is refused.
    if unsafe { *(comp as *const u64) } != MAGIC {
        return c::fmi2Error;
    }
    // SAFETY: as above; the master calls one instance from one thread at a
    // time (2_1), so this is the only reference to it during the call.
    let inst = unsafe { &mut *(comp as *mut Instance<M>) };
    let gated = |inst: &mut Instance<M>| match inst.gate(f) {
        Ok(()) => body(inst),
        Err(refused) => refused,
    };
    match catch_unwind(AssertUnwindSafe(|| gated(&mut *inst))) {
        Ok(s) => s,
        Err(p) => {
            let what = panic_text(p.as_ref());
            catch_unwind(AssertUnwindSafe(|| inst.panicked(f.c_name(), &what)))
                .unwrap_or(c::fmi2Fatal)
        }
    }
}

/// An input array; NULL only with length 0.
///
/// # Safety
/// A non-NULL `p` must point to `n` readable `T` valid for the call.
pub unsafe fn slice_in<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-NULL, and by the caller's contract `n` valid elements.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// An output array; NULL only with length 0.
///
/// # Safety
/// A non-NULL `p` must point to `n` writable `T` valid for the call and not
/// aliased by the other arguments.
pub unsafe fn slice_out<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-NULL, and by the caller's contract `n` writable,
        // unaliased elements.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

fn null_arg<M: FmuModel>(inst: &mut Instance<M>, f: Func, what: &str, n: usize) -> Status {
    let what = what.to_owned();
    inst.fail(c::fmi2Error, || {
        format!("{}: {what} is NULL (length {n})", f.c_name())
    })
}

/// # Safety
/// `p` NULL or a NUL-terminated string valid for the call.
pub unsafe fn str_arg<'a>(p: *const c_char) -> Option<Result<&'a str, std::str::Utf8Error>> {
    if p.is_null() {
        None
    } else {
        // SAFETY: non-NULL and NUL-terminated by the caller's contract.
        Some(unsafe { CStr::from_ptr(p) }.to_str())
    }
}

pub fn get_types_platform() -> *const c_char {
    c::TYPES_PLATFORM.as_ptr()
}

pub fn get_version() -> *const c_char {
    c::VERSION.as_ptr()
}

/// # Safety
/// The arguments of fmi2Instantiate as the standard defines them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: FmuModel>(
    name: c::fmi2String,
    fmu_type: c::fmi2Type,
    guid: c::fmi2String,
    resources: c::fmi2String,
    functions: *const c::fmi2CallbackFunctions,
    _visible: c::fmi2Boolean,
    logging_on: c::fmi2Boolean,
    me: Option<MeHooks<M>>,
) -> c::fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-NULL; the standard's struct, valid during the call (we
    // copy it).
    let cb = unsafe { *functions };
    if cb.logger.is_none() {
        return std::ptr::null_mut();
    }
    let env = cb.componentEnvironment;
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: strings from the master, NUL-terminated or NULL.
        let name = match unsafe { str_arg(name) } {
            Some(Ok(n)) if !n.trim().is_empty() => n.to_owned(),
            Some(Ok(_)) => {
                return Err((
                    "".to_owned(),
                    "fmi2Instantiate: instanceName is empty".to_owned(),
                ))
            }
            Some(Err(_)) => {
                return Err((
                    "".to_owned(),
                    "fmi2Instantiate: instanceName is not UTF-8".to_owned(),
                ))
            }
            None => {
                return Err((
                    "".to_owned(),
                    "fmi2Instantiate: instanceName is NULL".to_owned(),
                ))
            }
        };
        let interface = match fmu_type {
            c::fmi2CoSimulation => Interface::CoSimulation,
            c::fmi2ModelExchange => Interface::ModelExchange,
            other => {
                return Err((
                    name,
                    format!(
                        "fmi2Instantiate: fmuType {other} is neither fmi2ModelExchange (0) nor \
                         fmi2CoSimulation (1)"
                    ),
                ))
            }
        };
        // SAFETY: as above.
        let guid = match unsafe { str_arg(guid) } {
            Some(Ok(g)) => g.to_owned(),
            _ => {
                return Err((
                    name,
                    "fmi2Instantiate: fmuGUID is NULL or not UTF-8".to_owned(),
                ))
            }
        };
        // SAFETY: as above.
        let res = match unsafe { str_arg(resources) } {
            None => None,
            Some(Ok(r)) => Some(r.to_owned()),
            Some(Err(_)) => Some(String::from("(not UTF-8)")),
        };
        let cname = CString::new(name.clone())
            .map_err(|_| (name.clone(), "bad instanceName".to_owned()))?;
        let logger = Logger::new(cb.logger, env, cname, logging_on != c::fmi2False);
        match Instance::<M>::new(logger, &guid, res.as_deref(), interface, me) {
            Ok(inst) => Ok(Box::into_raw(inst) as c::fmi2Component),
            Err((_, msg)) => Err((name, format!("fmi2Instantiate: {msg}"))),
        }
    }));
    match result {
        Ok(Ok(p)) => p,
        Ok(Err((name, msg))) => {
            log_once(cb.logger, env, &name, &msg);
            std::ptr::null_mut()
        }
        Err(p) => {
            log_once(
                cb.logger,
                env,
                "",
                &format!(
                    "fmi2Instantiate: internal error (panic: {})",
                    panic_text(p.as_ref())
                ),
            );
            std::ptr::null_mut()
        }
    }
}

/// # Safety
/// `comp` NULL or a live instance of `M`; not used afterwards.
pub unsafe fn free_instance<M: FmuModel>(comp: c::fmi2Component) {
    // SAFETY: NULL and foreign pointers are ignored (magic check, as in
    // `with`); otherwise the pointer came from Box::into_raw in instantiate.
    unsafe {
        if comp.is_null() || *(comp as *const u64) != MAGIC {
            return;
        }
        let mut b = Box::from_raw(comp as *mut Instance<M>);
        // Spoil the magic so that a use after free is likely refused.
        b.magic = 0;
        let _ = catch_unwind(AssertUnwindSafe(move || drop(b)));
    }
}

/// # Safety
/// Arguments of fmi2SetDebugLogging.
pub unsafe fn set_debug_logging<M: FmuModel>(
    comp: c::fmi2Component,
    on: c::fmi2Boolean,
    n: usize,
    cats: *const c::fmi2String,
) -> Status {
    // SAFETY: see `with`, `slice_in`, `str_arg`.
    unsafe {
        with::<M>(comp, Func::SetDebugLogging, |inst| {
            let Some(ptrs) = slice_in(cats, n) else {
                return null_arg(inst, Func::SetDebugLogging, "categories", n);
            };
            let mut names = Vec::with_capacity(n);
            for p in ptrs {
                match str_arg(*p) {
                    Some(Ok(s)) => names.push(s),
                    _ => return null_arg(inst, Func::SetDebugLogging, "a category", n),
                }
            }
            inst.set_debug_logging(on != c::fmi2False, &names)
        })
    }
}

/// # Safety
/// `comp` as in `with`.
pub unsafe fn setup_experiment<M: FmuModel>(
    comp: c::fmi2Component,
    tol_defined: c::fmi2Boolean,
    tol: f64,
    start: f64,
    stop_defined: c::fmi2Boolean,
    stop: f64,
) -> Status {
    // SAFETY: see `with`.
    unsafe {
        with::<M>(comp, Func::SetupExperiment, |i| {
            i.setup_experiment(
                (tol_defined != 0).then_some(tol),
                start,
                (stop_defined != 0).then_some(stop),
            )
        })
    }
}

/// # Safety
/// `comp` as in `with`.
pub unsafe fn simple<M: FmuModel>(comp: c::fmi2Component, f: Func) -> Status {
    // SAFETY: see `with`.
    unsafe {
        with::<M>(comp, f, |i| match f {
            Func::EnterInitializationMode => i.enter_initialization_mode(),
            Func::ExitInitializationMode => i.exit_initialization_mode(),
            Func::Terminate => i.terminate(),
            Func::Reset => i.reset(),
            Func::CancelStep => {
                i.unsupported(f, "doStep is synchronous (canRunAsynchronuously=false)")
            }
            _ => i.unsupported(f, "internal dispatch"),
        })
    }
}

/// # Safety
/// `comp` as in `with`; `vr`/`value` arrays of `n` elements or NULL with 0.
pub unsafe fn get_real<M: FmuModel>(
    comp: c::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *mut f64,
) -> Status {
    // SAFETY: see `with`, `slice_in`, `slice_out`.
    unsafe {
        with::<M>(comp, Func::GetReal, |i| {
            match (slice_in(vr, n), slice_out(value, n)) {
                (Some(v), Some(o)) => i.get_real(v, o),
                (None, _) => null_arg(i, Func::GetReal, "vr", n),
                (_, None) => null_arg(i, Func::GetReal, "value", n),
            }
        })
    }
}

/// # Safety
/// As `get_real`.
pub unsafe fn get_integer<M: FmuModel>(
    comp: c::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *mut i32,
) -> Status {
    // SAFETY: see `with`, `slice_in`, `slice_out`.
    unsafe {
        with::<M>(comp, Func::GetInteger, |i| {
            match (slice_in(vr, n), slice_out(value, n)) {
                (Some(v), Some(o)) => i.get_integer(v, o),
                (None, _) => null_arg(i, Func::GetInteger, "vr", n),
                (_, None) => null_arg(i, Func::GetInteger, "value", n),
            }
        })
    }
}

/// # Safety
/// As `get_real`, with a read-only `value`.
pub unsafe fn set_real<M: FmuModel>(
    comp: c::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *const f64,
) -> Status {
    // SAFETY: see `with`, `slice_in`.
    unsafe {
        with::<M>(comp, Func::SetReal, |i| {
            match (slice_in(vr, n), slice_in(value, n)) {
                (Some(v), Some(x)) => i.set_real(v, x),
                (None, _) => null_arg(i, Func::SetReal, "vr", n),
                (_, None) => null_arg(i, Func::SetReal, "value", n),
            }
        })
    }
}

/// # Safety
/// As `set_real`.
pub unsafe fn set_integer<M: FmuModel>(
    comp: c::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *const i32,
) -> Status {
    // SAFETY: see `with`, `slice_in`.
    unsafe {
        with::<M>(comp, Func::SetInteger, |i| {
            match (slice_in(vr, n), slice_in(value, n)) {
                (Some(v), Some(x)) => i.set_integer(v, x),
                (None, _) => null_arg(i, Func::SetInteger, "vr", n),
                (_, None) => null_arg(i, Func::SetInteger, "value", n),
            }
        })
    }
}

/// Boolean and String get/set: no such variables here. `value` is only
/// checked for NULL.
///
/// # Safety
/// `comp` as in `with`; `vr` an array of `n` or NULL with 0.
pub unsafe fn no_variables<M: FmuModel, T>(
    comp: c::fmi2Component,
    f: Func,
    type_name: &str,
    vr: *const u32,
    n: usize,
    value: *const T,
) -> Status {
    // SAFETY: see `with`, `slice_in`.
    unsafe {
        with::<M>(comp, f, |i| {
            if n > 0 && value.is_null() {
                return null_arg(i, f, "value", n);
            }
            match slice_in(vr, n) {
                Some(v) => i.no_variables_of(f, type_name, v),
                None => null_arg(i, f, "vr", n),
            }
        })
    }
}

/// # Safety
/// `comp` as in `with`.
pub unsafe fn unsupported<M: FmuModel>(comp: c::fmi2Component, f: Func, why: &str) -> Status {
    // SAFETY: see `with`.
    unsafe { with::<M>(comp, f, |i| i.unsupported(f, why)) }
}

/// # Safety
/// `comp` as in `with`.
pub unsafe fn do_step<M: FmuModel>(
    comp: c::fmi2Component,
    t: f64,
    h: f64,
    no_prior: c::fmi2Boolean,
) -> Status {
    // SAFETY: see `with`.
    unsafe { with::<M>(comp, Func::DoStep, |i| i.do_step(t, h, no_prior != 0)) }
}

/// # Safety
/// `comp` as in `with`; `value` NULL or writable.
pub unsafe fn get_status<M: FmuModel>(
    comp: c::fmi2Component,
    kind: c::fmi2StatusKind,
    value: *mut c::fmi2Status,
) -> Status {
    // SAFETY: see `with`; `value` is not written (no kind is provided).
    unsafe {
        with::<M>(comp, Func::GetStatus, |i| {
            if value.is_null() {
                return null_arg(i, Func::GetStatus, "value", 1);
            }
            i.get_status(kind)
        })
    }
}

/// # Safety
/// `comp` as in `with`; `value` NULL or writable.
pub unsafe fn get_real_status<M: FmuModel>(
    comp: c::fmi2Component,
    kind: c::fmi2StatusKind,
    value: *mut f64,
) -> Status {
    // SAFETY: see `with`; `value` checked for NULL, writable by contract.
    unsafe {
        with::<M>(comp, Func::GetRealStatus, |i| match value.as_mut() {
            Some(v) => i.get_real_status(kind, v),
            None => null_arg(i, Func::GetRealStatus, "value", 1),
        })
    }
}

/// # Safety
/// `comp` as in `with`; `value` NULL or writable.
pub unsafe fn get_integer_status<M: FmuModel>(
    comp: c::fmi2Component,
    kind: c::fmi2StatusKind,
    value: *mut i32,
) -> Status {
    // SAFETY: see `with`; `value` is not written.
    unsafe {
        with::<M>(comp, Func::GetIntegerStatus, |i| {
            if value.is_null() {
                return null_arg(i, Func::GetIntegerStatus, "value", 1);
            }
            i.get_integer_status(kind)
        })
    }
}

/// # Safety
/// `comp` as in `with`; `value` NULL or writable.
pub unsafe fn get_boolean_status<M: FmuModel>(
    comp: c::fmi2Component,
    kind: c::fmi2StatusKind,
    value: *mut c::fmi2Boolean,
) -> Status {
    // SAFETY: see `with`; `value` checked for NULL, writable by contract.
    unsafe {
        with::<M>(comp, Func::GetBooleanStatus, |i| match value.as_mut() {
            Some(v) => i.get_boolean_status(kind, v),
            None => null_arg(i, Func::GetBooleanStatus, "value", 1),
        })
    }
}

/// # Safety
/// `comp` as in `with`; `value` NULL or writable.
pub unsafe fn get_string_status<M: FmuModel>(
    comp: c::fmi2Component,
    kind: c::fmi2StatusKind,
    value: *mut c::fmi2String,
) -> Status {
    // SAFETY: see `with`; `value` is not written.
    unsafe {
        with::<M>(comp, Func::GetStringStatus, |i| {
            if value.is_null() {
                return null_arg(i, Func::GetStringStatus, "value", 1);
            }
            i.get_string_status(kind)
        })
    }
}

/// A state handle of ours, or None.
///
/// # Safety
/// `s` NULL or a handle returned by this library and not freed.
pub unsafe fn state_ref<'a>(s: c::fmi2FMUstate) -> Option<&'a mut StateBox> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-NULL handle; StateBox is repr(C) with the magic first.
    unsafe {
        if *(s as *const u64) != STATE_MAGIC {
            return None;
        }
        Some(&mut *(s as *mut StateBox))
    }
}

/// A state handle that this library did not make (or already freed).
#[derive(Debug)]
pub struct ForeignState;

/// Stores `saved` in the handle slot `*slot`: a new handle when it is
/// NULL, else the live handle is overwritten (the standard's Reference FMUs
/// read a non-NULL `*FMUstate` so; replacing it would leak the master's
/// state). `Err` when `*slot` is not a handle of this library.
///
/// # Safety
/// `slot` non-NULL and writable; `*slot` NULL or a handle of this library.
pub unsafe fn store_state(slot: *mut c::fmi2FMUstate, saved: Saved) -> Result<(), ForeignState> {
    // SAFETY: by the contract above.
    unsafe {
        if (*slot).is_null() {
            let b = Box::new(StateBox {
                magic: STATE_MAGIC,
                saved,
            });
            *slot = Box::into_raw(b) as c::fmi2FMUstate;
            return Ok(());
        }
        match state_ref(*slot) {
            Some(b) => {
                b.saved = saved;
                Ok(())
            }
            None => Err(ForeignState),
        }
    }
}

/// Frees the handle `*slot` and sets it to NULL; a NULL `slot` or `*slot`
/// is ignored (2_1). `Err` when it is not a handle of this library.
///
/// # Safety
/// `slot` NULL or writable; `*slot` NULL or a handle of this library.
pub unsafe fn release_state(slot: *mut c::fmi2FMUstate) -> Result<(), ForeignState> {
    // SAFETY: by the contract above; the handle came from Box::into_raw.
    unsafe {
        if slot.is_null() || (*slot).is_null() {
            return Ok(());
        }
        let b = state_ref(*slot).ok_or(ForeignState)?;
        b.magic = 0;
        drop(Box::from_raw(b as *mut StateBox));
        *slot = std::ptr::null_mut();
        Ok(())
    }
}

/// # Safety
/// `comp` as in `with`; `state` NULL or a writable handle slot.
pub unsafe fn get_fmu_state<M: FmuModel>(
    comp: c::fmi2Component,
    state: *mut c::fmi2FMUstate,
) -> Status {
    // SAFETY: see `with`, `state_ref`; `state` checked for NULL.
    unsafe {
        with::<M>(comp, Func::GetFMUstate, |i| {
            if state.is_null() {
                return null_arg(i, Func::GetFMUstate, "FMUstate", 1);
            }
            let saved = match i.get_fmu_state() {
                Ok(s) => s,
                Err(st) => return st,
            };
            match store_state(state, saved) {
                Ok(()) => c::fmi2OK,
                Err(ForeignState) => i.fail(c::fmi2Error, || {
                    "fmi2GetFMUstate: *FMUstate is not a state of this FMU".into()
                }),
            }
        })
    }
}

/// # Safety
/// `comp` as in `with`; `state` NULL or a handle of this library.
pub unsafe fn set_fmu_state<M: FmuModel>(comp: c::fmi2Component, state: c::fmi2FMUstate) -> Status {
    // SAFETY: see `with`, `state_ref`.
    unsafe {
        with::<M>(comp, Func::SetFMUstate, |i| match state_ref(state) {
            Some(b) => i.set_fmu_state(&b.saved),
            None => i.fail(c::fmi2Error, || {
                "fmi2SetFMUstate: FMUstate is NULL or not a state of this FMU".into()
            }),
        })
    }
}

/// # Safety
/// `comp` as in `with`; `state` NULL or a writable handle slot.
pub unsafe fn free_fmu_state<M: FmuModel>(
    comp: c::fmi2Component,
    state: *mut c::fmi2FMUstate,
) -> Status {
    // SAFETY: see `with`, `state_ref`; the handle came from Box::into_raw.
    unsafe {
        with::<M>(comp, Func::FreeFMUstate, |i| match release_state(state) {
            Ok(()) => c::fmi2OK,
            Err(ForeignState) => i.fail(c::fmi2Error, || {
                "fmi2FreeFMUstate: not a state of this FMU".into()
            }),
        })
    }
}

/// # Safety
/// `comp` as in `with`; `state` a handle; `size` NULL or writable.
pub unsafe fn serialized_size<M: FmuModel>(
    comp: c::fmi2Component,
    state: c::fmi2FMUstate,
    size: *mut usize,
) -> Status {
    // SAFETY: see `with`, `state_ref`; `size` checked for NULL.
    unsafe {
        with::<M>(comp, Func::SerializedFMUstateSize, |i| {
            let Some(b) = state_ref(state) else {
                return i.fail(c::fmi2Error, || {
                    "fmi2SerializedFMUstateSize: not a state of this FMU".into()
                });
            };
            let Some(out) = size.as_mut() else {
                return null_arg(i, Func::SerializedFMUstateSize, "size", 1);
            };
            match i.serialized_size(&b.saved) {
                Ok(n) => {
                    *out = n;
                    c::fmi2OK
                }
                Err(s) => s,
            }
        })
    }
}

/// # Safety
/// `comp` as in `with`; `state` a handle; `bytes` `size` writable bytes.
pub unsafe fn serialize<M: FmuModel>(
    comp: c::fmi2Component,
    state: c::fmi2FMUstate,
    bytes: *mut c_char,
    size: usize,
) -> Status {
    // SAFETY: see `with`, `state_ref`, `slice_out`.
    unsafe {
        with::<M>(comp, Func::SerializeFMUstate, |i| {
            let Some(b) = state_ref(state) else {
                return i.fail(c::fmi2Error, || {
                    "fmi2SerializeFMUstate: not a state of this FMU".into()
                });
            };
            let need = match i.serialized_size(&b.saved) {
                Ok(n) => n,
                Err(s) => return s,
            };
            if size < need {
                return i.fail(c::fmi2Error, || {
                    format!("fmi2SerializeFMUstate: buffer of {size} bytes, {need} needed")
                });
            }
            match slice_out(bytes as *mut u8, need) {
                Some(out) => i.serialize(&b.saved, out),
                None => null_arg(i, Func::SerializeFMUstate, "serializedState", size),
            }
        })
    }
}

/// # Safety
/// `comp` as in `with`; `bytes` `size` readable bytes; `state` writable,
/// `*state` NULL or a live handle of this library (reused, as in
/// fmi2GetFMUstate).
pub unsafe fn deserialize<M: FmuModel>(
    comp: c::fmi2Component,
    bytes: *const c_char,
    size: usize,
    state: *mut c::fmi2FMUstate,
) -> Status {
    // SAFETY: see `with`, `slice_in`, `state_ref`; `state` checked for NULL.
    unsafe {
        with::<M>(comp, Func::DeSerializeFMUstate, |i| {
            if state.is_null() {
                return null_arg(i, Func::DeSerializeFMUstate, "FMUstate", 1);
            }
            let Some(input) = slice_in(bytes as *const u8, size) else {
                return null_arg(i, Func::DeSerializeFMUstate, "serializedState", size);
            };
            // A non-NULL *FMUstate is a live state to overwrite, as in
            // fmi2GetFMUstate; a foreign one is refused before parsing.
            if !(*state).is_null() && state_ref(*state).is_none() {
                return i.fail(c::fmi2Error, || {
                    "fmi2DeSerializeFMUstate: *FMUstate is not a state of this FMU".into()
                });
            }
            match i.deserialize(input) {
                Ok(saved) => match store_state(state, *saved) {
                    Ok(()) => c::fmi2OK,
                    Err(ForeignState) => c::fmi2Error, // checked above
                },
                Err(s) => s,
            }
        })
    }
}

// Model Exchange (3_2): written by `export_fmu!(M, model_exchange)`.

/// # Safety
/// `comp` as in `with`.
pub unsafe fn me_simple<M: ContinuousModel>(comp: c::fmi2Component, f: Func) -> Status {
    // SAFETY: see `with`.
    unsafe {
        with::<M>(comp, f, |i| match f {
            Func::EnterEventMode => i.enter_event_mode(),
            Func::EnterContinuousTimeMode => i.enter_continuous_time_mode(),
            _ => unreachable!("me_simple is called for the argument-free ME calls only"),
        })
    }
}

/// # Safety
/// `comp` as in `with`; `info` NULL or writable.
pub unsafe fn new_discrete_states<M: ContinuousModel>(
    comp: c::fmi2Component,
    info: *mut c::fmi2EventInfo,
) -> Status {
    // SAFETY: see `with`; `info` checked for NULL, writable by contract.
    unsafe {
        with::<M>(comp, Func::NewDiscreteStates, |i| match info.as_mut() {
            None => null_arg(i, Func::NewDiscreteStates, "fmi2EventInfo", 1),
            Some(out) => match i.new_discrete_states() {
                Ok(e) => {
                    *out = e.to_c();
                    c::fmi2OK
                }
                Err(s) => s,
            },
        })
    }
}

/// # Safety
/// `comp` as in `with`; the two flags NULL or writable.
pub unsafe fn completed_integrator_step<M: ContinuousModel>(
    comp: c::fmi2Component,
    _no_prior: c::fmi2Boolean,
    enter_event_mode: *mut c::fmi2Boolean,
    terminate: *mut c::fmi2Boolean,
) -> Status {
    // SAFETY: see `with`; both flags checked for NULL, writable by contract.
    unsafe {
        with::<M>(comp, Func::CompletedIntegratorStep, |i| {
            match (enter_event_mode.as_mut(), terminate.as_mut()) {
                (Some(e), Some(t)) => {
                    let (event, stop) = i.completed_integrator_step();
                    *e = event as c::fmi2Boolean;
                    *t = stop as c::fmi2Boolean;
                    c::fmi2OK
                }
                (None, _) => null_arg(i, Func::CompletedIntegratorStep, "enterEventMode", 1),
                (_, None) => null_arg(i, Func::CompletedIntegratorStep, "terminateSimulation", 1),
            }
        })
    }
}

/// # Safety
/// `comp` as in `with`.
pub unsafe fn set_time<M: ContinuousModel>(comp: c::fmi2Component, t: f64) -> Status {
    // SAFETY: see `with`.
    unsafe { with::<M>(comp, Func::SetTime, |i| i.set_time(t)) }
}

/// # Safety
/// `comp` as in `with`; `x` NULL or `nx` readable values.
pub unsafe fn set_continuous_states<M: ContinuousModel>(
    comp: c::fmi2Component,
    x: *const f64,
    nx: usize,
) -> Status {
    // SAFETY: see `with`; the array is checked by `slice_in`.
    unsafe {
        with::<M>(comp, Func::SetContinuousStates, |i| match slice_in(x, nx) {
            Some(x) => i.set_continuous_states(x),
            None => null_arg(i, Func::SetContinuousStates, "x", nx),
        })
    }
}

/// fmi2GetDerivatives, fmi2GetEventIndicators, fmi2GetContinuousStates and
/// fmi2GetNominalsOfContinuousStates: one output array of length `n`.
///
/// # Safety
/// `comp` as in `with`; `out` NULL or `n` writable values.
pub unsafe fn me_read<M: ContinuousModel>(
    comp: c::fmi2Component,
    f: Func,
    out: *mut f64,
    n: usize,
) -> Status {
    // SAFETY: see `with`; the array is checked by `slice_out`.
    unsafe {
        with::<M>(comp, f, |i| {
            let Some(out) = slice_out(out, n) else {
                return null_arg(i, f, "the output array", n);
            };
            match f {
                Func::GetDerivatives => i.get_derivatives(out),
                Func::GetEventIndicators => i.get_event_indicators(out),
                Func::GetContinuousStates => i.get_continuous_states(out),
                Func::GetNominalsOfContinuousStates => i.get_nominals(out),
                _ => unreachable!("me_read is called for the four array reads only"),
            }
        })
    }
}

/// # Safety
/// `comp` as in `with`; the arrays NULL or of their lengths.
pub unsafe fn get_directional_derivative<M: ContinuousModel>(
    comp: c::fmi2Component,
    unknowns: *const c::fmi2ValueReference,
    n_unknown: usize,
    knowns: *const c::fmi2ValueReference,
    n_known: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> Status {
    let f = Func::GetDirectionalDerivative;
    // SAFETY: see `with`; every array is checked by `slice_in`/`slice_out`.
    unsafe {
        with::<M>(comp, f, |i| {
            if i.interface == Interface::CoSimulation {
                return i.unsupported(f, "providesDirectionalDerivative=false for Co-Simulation");
            }
            let (Some(u), Some(k), Some(dk), Some(du)) = (
                slice_in(unknowns, n_unknown),
                slice_in(knowns, n_known),
                slice_in(dv_known, n_known),
                slice_out(dv_unknown, n_unknown),
            ) else {
                return null_arg(i, f, "an array", n_known.max(n_unknown));
            };
            i.get_directional_derivative(u, k, dk, du)
        })
    }
}
