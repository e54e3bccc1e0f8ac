//! The C boundary of the FMI 3.0 layer: every `extern "C"` function that
//! [`export_fmu3!`] writes calls one of these generic functions, which
//! - turn the instance pointer into an [`Instance`] (NULL and foreign
//!   pointers refused),
//! - check the call against the FMI 3.0 state table, once
//!   ([`Instance::gate`]), before any argument is looked at,
//! - turn (pointer, length) pairs into slices (a NULL array with a non-zero
//!   length is refused),
//! - run the safe implementation under `catch_unwind`, so that a panic
//!   becomes fmi3Fatal with a log message and never unwinds into C.
//!
//! The slice, string and FMU-state-handle helpers are the FMI 2.0 layer's
//! (`afsmc_fmi2::ffi`): the same rules, written once. All `unsafe` of the
//! FMI 3.0 layer is here, each block with its SAFETY note.
//!
//! [`export_fmu3!`]: crate::export_fmu3

use crate::ctypes as c;
use crate::instance::{Instance, MAGIC};
use crate::state::{Func, Interface, Ty};
use afsmc_fmi2::ffi::{
    panic_text, release_state, slice_in, slice_out, state_ref, store_state, str_arg, ForeignState,
};
use afsmc_fmi2::instance::MeHooks;
use afsmc_fmi2::logging::{Category, Logger};
use afsmc_fmi2::{ContinuousModel, FmuModel};
use std::ffi::{c_char, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

type Status = c::fmi3Status;

/// Runs `body` on the instance `inst` under `catch_unwind`, behind the one
/// gate of the state machine.
///
/// # Safety
/// `inst` must be NULL or a pointer returned by [`instantiate_cs`] for the
/// same model type and not yet freed (the standard's contract).
unsafe fn with<M: FmuModel>(
    inst: c::fmi3Instance,
    f: Func,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    if inst.is_null() {
        return c::fmi3Error;
    }
    // SAFETY: non-NULL and, by the contract above, pointing to an
    // `Instance<M>`, whose first field (repr(C)) is the u64 magic; a
    // foreign pointer most likely fails this comparison and is refused.
    if unsafe { *(inst as *const u64) } != MAGIC {
        return c::fmi3Error;
    }
    // SAFETY: as above; the importer calls one instance from one thread at
    // a time (2_3), so this is the only reference to it during the call.
    let i = unsafe { &mut *(inst as *mut Instance<M>) };
    let gated = |i: &mut Instance<M>| match i.gate(f) {
        Ok(()) => body(i),
        Err(refused) => refused,
    };
    match catch_unwind(AssertUnwindSafe(|| gated(&mut *i))) {
        Ok(s) => s,
        Err(p) => {
            let what = panic_text(p.as_ref());
            catch_unwind(AssertUnwindSafe(|| i.panicked(f.c_name(), &what))).unwrap_or(c::fmi3Fatal)
        }
    }
}

fn null_arg<M: FmuModel>(i: &mut Instance<M>, f: Func, what: &str, n: usize) -> Status {
    let what = what.to_owned();
    i.fail(c::fmi3Error, || {
        format!("{}: {what} is NULL (length {n})", f.c_name())
    })
}

pub fn get_version() -> *const c_char {
    c::VERSION.as_ptr()
}

/// Logging before an instance exists (the refusals of instantiation).
fn log_refusal(cb: c::fmi3LogMessageCallback, env: c::fmi3InstanceEnvironment, msg: &str) {
    Logger::new_fmi3(cb, env, CString::default(), false).log(
        c::fmi3Error,
        Category::StatusError,
        || msg.to_owned(),
    );
}

/// fmi3InstantiateCoSimulation.
///
/// # Safety
/// The arguments as the standard defines them: strings NULL or
/// NUL-terminated, `required` an array of `n_required` or NULL with 0.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_cs<M: FmuModel>(
    name: c::fmi3String,
    token: c::fmi3String,
    resource_path: c::fmi3String,
    logging_on: bool,
    event_mode_used: bool,
    n_required: usize,
    env: c::fmi3InstanceEnvironment,
    log: c::fmi3LogMessageCallback,
) -> c::fmi3Instance {
    const F: &str = "fmi3InstantiateCoSimulation";
    let checks = |name: &str| {
        if event_mode_used {
            return Err(format!(
                "{name}: {F}: eventModeUsed = true, but this FMU has no event mode (hasEventMode=false)"
            ));
        }
        if n_required > 0 {
            return Err(format!(
                "{name}: {F}: {n_required} required intermediate variables, but this FMU provides \
                 no intermediate update (providesIntermediateUpdate=false)"
            ));
        }
        Ok(())
    };
    // SAFETY: forwarded, the caller's contract.
    unsafe {
        instantiate::<M>(
            F,
            name,
            token,
            resource_path,
            logging_on,
            env,
            log,
            checks,
            None,
        )
    }
}

/// fmi3InstantiateModelExchange, for a model with a continuous-time form.
///
/// # Safety
/// The arguments as the standard defines them: strings NULL or
/// NUL-terminated.
pub unsafe fn instantiate_me<M: ContinuousModel>(
    name: c::fmi3String,
    token: c::fmi3String,
    resource_path: c::fmi3String,
    logging_on: bool,
    env: c::fmi3InstanceEnvironment,
    log: c::fmi3LogMessageCallback,
) -> c::fmi3Instance {
    const F: &str = "fmi3InstantiateModelExchange";
    let hooks = Some(MeHooks::<M>::of());
    // SAFETY: forwarded, the caller's contract.
    unsafe {
        instantiate::<M>(
            F,
            name,
            token,
            resource_path,
            logging_on,
            env,
            log,
            |_| Ok(()),
            hooks,
        )
    }
}

/// The instantiation both interfaces share: the strings, the
/// interface's own `checks`, the instantiation token.
///
/// # Safety
/// As [`instantiate_cs`].
#[allow(clippy::too_many_arguments)]
unsafe fn instantiate<M: FmuModel>(
    func: &'static str,
    name: c::fmi3String,
    token: c::fmi3String,
    resource_path: c::fmi3String,
    logging_on: bool,
    env: c::fmi3InstanceEnvironment,
    log: c::fmi3LogMessageCallback,
    checks: impl FnOnce(&str) -> Result<(), String>,
    me: Option<MeHooks<M>>,
) -> c::fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let f = func;
        // SAFETY: strings from the importer, NUL-terminated or NULL.
        let name = match unsafe { str_arg(name) } {
            Some(Ok(n)) if !n.trim().is_empty() => n.to_owned(),
            Some(Ok(_)) => return Err(format!("{f}: instanceName is empty")),
            Some(Err(_)) => return Err(format!("{f}: instanceName is not UTF-8")),
            None => return Err(format!("{f}: instanceName is NULL")),
        };
        // SAFETY: as above.
        let token = match unsafe { str_arg(token) } {
            Some(Ok(t)) => t.to_owned(),
            _ => {
                return Err(format!(
                    "{name}: {f}: instantiationToken is NULL or not UTF-8"
                ))
            }
        };
        checks(&name)?;
        // SAFETY: as above.
        let res = match unsafe { str_arg(resource_path) } {
            None => None,
            Some(Ok(r)) => Some(r.to_owned()),
            Some(Err(_)) => return Err(format!("{name}: {f}: resourcePath is not UTF-8")),
        };
        let cname = CString::new(name.clone()).map_err(|_| format!("{f}: bad instanceName"))?;
        let logger = Logger::new_fmi3(log, env, cname, logging_on);
        Instance::<M>::new(logger, &token, res.as_deref(), me)
            .map(|i| Box::into_raw(i) as c::fmi3Instance)
            .map_err(|e| format!("{name}: {f}: {e}"))
    }));
    match result {
        Ok(Ok(p)) => p,
        Ok(Err(msg)) => {
            log_refusal(log, env, &msg);
            std::ptr::null_mut()
        }
        Err(p) => {
            let what = panic_text(p.as_ref());
            log_refusal(log, env, &format!("{func}: internal error (panic: {what})"));
            std::ptr::null_mut()
        }
    }
}

/// fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution:
/// these interfaces are absent, so no instance is made, and the importer
/// is told why.
pub fn instantiate_absent(
    func: &str,
    env: c::fmi3InstanceEnvironment,
    log: c::fmi3LogMessageCallback,
) -> c::fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        log_refusal(
            log,
            env,
            &format!("{func}: this FMU implements Co-Simulation only (no <ModelExchange> or <ScheduledExecution> in its modelDescription.xml)"),
        )
    }));
    std::ptr::null_mut()
}

/// # Safety
/// `inst` NULL or a live instance of `M`; not used afterwards.
pub unsafe fn free_instance<M: FmuModel>(inst: c::fmi3Instance) {
    // SAFETY: NULL and foreign pointers are ignored (magic check, as in
    // `with`); otherwise the pointer came from Box::into_raw in
    // instantiate_cs. Freeing is allowed in every state, fatal included.
    unsafe {
        if inst.is_null() || *(inst as *const u64) != MAGIC {
            return;
        }
        let mut b = Box::from_raw(inst as *mut Instance<M>);
        // Spoil the magic so that a use after free is likely refused.
        b.magic = 0;
        let _ = catch_unwind(AssertUnwindSafe(move || drop(b)));
    }
}

/// # Safety
/// `inst` as in `with`; `cats` an array of `n` strings or NULL with 0.
pub unsafe fn set_debug_logging<M: FmuModel>(
    inst: c::fmi3Instance,
    on: bool,
    n: usize,
    cats: *const c::fmi3String,
) -> Status {
    // SAFETY: see `with`, `slice_in`, `str_arg`.
    unsafe {
        with::<M>(inst, Func::SetDebugLogging, |i| {
            let Some(ptrs) = slice_in(cats, n) else {
                return null_arg(i, Func::SetDebugLogging, "categories", n);
            };
            let mut names = Vec::with_capacity(n);
            for p in ptrs {
                match str_arg(*p) {
                    Some(Ok(s)) => names.push(s),
                    _ => return null_arg(i, Func::SetDebugLogging, "a category", n),
                }
            }
            i.set_debug_logging(on, &names)
        })
    }
}

/// # Safety
/// `inst` as in `with`.
pub unsafe fn enter_initialization_mode<M: FmuModel>(
    inst: c::fmi3Instance,
    tol_defined: bool,
    tol: f64,
    start: f64,
    stop_defined: bool,
    stop: f64,
) -> Status {
    // SAFETY: see `with`.
    unsafe {
        with::<M>(inst, Func::EnterInitializationMode, |i| {
            i.enter_initialization_mode(
                tol_defined.then_some(tol),
                start,
                stop_defined.then_some(stop),
            )
        })
    }
}

/// The calls without arguments but the instance.
///
/// # Safety
/// `inst` as in `with`.
pub unsafe fn simple<M: FmuModel>(inst: c::fmi3Instance, f: Func) -> Status {
    // SAFETY: see `with`.
    unsafe {
        with::<M>(inst, f, |i| match f {
            Func::ExitInitializationMode => i.exit_initialization_mode(),
            Func::Terminate => i.terminate(),
            Func::Reset => i.reset(),
            Func::EnterEventMode if i.interface() == Interface::ModelExchange => {
                i.enter_event_mode()
            }
            Func::EnterContinuousTimeMode => i.enter_continuous_time_mode(),
            Func::EnterEventMode | Func::EvaluateDiscreteStates | Func::EnterStepMode => {
                i.unsupported(f, "this FMU has no event mode (hasEventMode=false)")
            }
            Func::EnterConfigurationMode | Func::ExitConfigurationMode => {
                i.unsupported(f, "this FMU has no structural parameters")
            }
            _ => i.unsupported(f, "internal dispatch"),
        })
    }
}

/// fmi3GetFloat64 and fmi3GetInt32.
///
/// # Safety
/// `inst` as in `with`; `vr` an array of `nvr`, `value` of `n_values`,
/// each NULL only with length 0.
pub unsafe fn get<M: FmuModel, T: Copy>(
    inst: c::fmi3Instance,
    ty: Ty,
    vr: *const u32,
    nvr: usize,
    value: *mut T,
    n_values: usize,
    body: fn(&mut Instance<M>, &[u32], &mut [T]) -> Status,
) -> Status {
    let f = Func::Get(ty);
    // SAFETY: see `with`, `slice_in`, `slice_out`.
    unsafe {
        with::<M>(inst, f, |i| {
            match (slice_in(vr, nvr), slice_out(value, n_values)) {
                (Some(v), Some(o)) => body(i, v, o),
                (None, _) => null_arg(i, f, "valueReferences", nvr),
                (_, None) => null_arg(i, f, "values", n_values),
            }
        })
    }
}

/// fmi3SetFloat64 and fmi3SetInt32.
///
/// # Safety
/// As [`get`], with read-only values.
pub unsafe fn set<M: FmuModel, T: Copy>(
    inst: c::fmi3Instance,
    ty: Ty,
    vr: *const u32,
    nvr: usize,
    value: *const T,
    n_values: usize,
    body: fn(&mut Instance<M>, &[u32], &[T]) -> Status,
) -> Status {
    let f = Func::Set(ty);
    // SAFETY: see `with`, `slice_in`.
    unsafe {
        with::<M>(inst, f, |i| {
            match (slice_in(vr, nvr), slice_in(value, n_values)) {
                (Some(v), Some(x)) => body(i, v, x),
                (None, _) => null_arg(i, f, "valueReferences", nvr),
                (_, None) => null_arg(i, f, "values", n_values),
            }
        })
    }
}

/// A get or set of a type without variables here; `values` is only
/// checked for NULL.
///
/// # Safety
/// `inst` as in `with`; `vr` an array of `nvr` or NULL with 0.
pub unsafe fn no_variables<M: FmuModel>(
    inst: c::fmi3Instance,
    f: Func,
    ty: Ty,
    vr: *const u32,
    nvr: usize,
    values_null: bool,
    n_values: usize,
) -> Status {
    // SAFETY: see `with`, `slice_in`.
    unsafe {
        with::<M>(inst, f, |i| {
            if n_values > 0 && values_null {
                return null_arg(i, f, "values", n_values);
            }
            match slice_in(vr, nvr) {
                Some(v) => i.no_variables_of(f, ty, v),
                None => null_arg(i, f, "valueReferences", nvr),
            }
        })
    }
}

/// A function of the table that these FMUs do not provide: state check,
/// then fmi3Error with `why`.
///
/// # Safety
/// `inst` as in `with`.
pub unsafe fn unsupported<M: FmuModel>(inst: c::fmi3Instance, f: Func, why: &str) -> Status {
    // SAFETY: see `with`.
    unsafe { with::<M>(inst, f, |i| i.unsupported(f, why)) }
}

/// A function outside the table (Model Exchange, Scheduled Execution,
/// clocks, intervals, per-element dependencies): refused before any state
/// check, because its interface or variable kind is absent.
///
/// # Safety
/// `inst` NULL or a live instance of `M`.
pub unsafe fn absent<M: FmuModel>(inst: c::fmi3Instance, func: &'static str, why: &str) -> Status {
    if inst.is_null() {
        return c::fmi3Error;
    }
    // SAFETY: as in `with`: the magic check first, then the only reference.
    unsafe {
        if *(inst as *const u64) != MAGIC {
            return c::fmi3Error;
        }
        let i = &mut *(inst as *mut Instance<M>);
        catch_unwind(AssertUnwindSafe(|| {
            i.fail(c::fmi3Error, || format!("{func} is not supported: {why}"))
        }))
        .unwrap_or(c::fmi3Fatal)
    }
}

/// # Safety
/// `inst` as in `with`; the four outputs NULL or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: FmuModel>(
    inst: c::fmi3Instance,
    t: f64,
    h: f64,
    no_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status {
    // SAFETY: see `with`; each output checked for NULL, writable by contract.
    unsafe {
        with::<M>(inst, Func::DoStep, |i| {
            let (Some(ev), Some(term), Some(early), Some(last)) = (
                event_handling_needed.as_mut(),
                terminate_simulation.as_mut(),
                early_return.as_mut(),
                last_successful_time.as_mut(),
            ) else {
                return null_arg(i, Func::DoStep, "an output argument", 1);
            };
            let (s, outcome) = i.do_step(t, h, no_prior);
            *ev = false;
            *term = false;
            *early = false;
            *last = outcome.last_successful_time;
            s
        })
    }
}

/// # Safety
/// `inst` as in `with`; `state` NULL or a writable handle slot whose value
/// is NULL or a handle of this library.
pub unsafe fn get_fmu_state<M: FmuModel>(
    inst: c::fmi3Instance,
    state: *mut c::fmi3FMUState,
) -> Status {
    // SAFETY: see `with`, `store_state`; `state` checked for NULL.
    unsafe {
        with::<M>(inst, Func::GetFMUState, |i| {
            if state.is_null() {
                return null_arg(i, Func::GetFMUState, "FMUState", 1);
            }
            let saved = match i.get_fmu_state() {
                Ok(s) => s,
                Err(st) => return st,
            };
            match store_state(state, saved) {
                Ok(()) => c::fmi3OK,
                Err(ForeignState) => i.fail(c::fmi3Error, || {
                    "fmi3GetFMUState: *FMUState is not a state of this FMU".into()
                }),
            }
        })
    }
}

/// # Safety
/// `inst` as in `with`; `state` NULL or a handle of this library.
pub unsafe fn set_fmu_state<M: FmuModel>(inst: c::fmi3Instance, state: c::fmi3FMUState) -> Status {
    // SAFETY: see `with`, `state_ref`.
    unsafe {
        with::<M>(inst, Func::SetFMUState, |i| match state_ref(state) {
            Some(b) => i.set_fmu_state(&b.saved),
            None => i.fail(c::fmi3Error, || {
                "fmi3SetFMUState: FMUState is NULL or not a state of this FMU".into()
            }),
        })
    }
}

/// # Safety
/// `inst` as in `with`; `state` NULL or a writable handle slot.
pub unsafe fn free_fmu_state<M: FmuModel>(
    inst: c::fmi3Instance,
    state: *mut c::fmi3FMUState,
) -> Status {
    // SAFETY: see `with`, `release_state`.
    unsafe {
        with::<M>(inst, Func::FreeFMUState, |i| match release_state(state) {
            Ok(()) => c::fmi3OK,
            Err(ForeignState) => i.fail(c::fmi3Error, || {
                "fmi3FreeFMUState: not a state of this FMU".into()
            }),
        })
    }
}

/// # Safety
/// `inst` as in `with`; `state` a handle; `size` NULL or writable.
pub unsafe fn serialized_size<M: FmuModel>(
    inst: c::fmi3Instance,
    state: c::fmi3FMUState,
    size: *mut usize,
) -> Status {
    // SAFETY: see `with`, `state_ref`; `size` checked for NULL.
    unsafe {
        with::<M>(inst, Func::SerializedFMUStateSize, |i| {
            let Some(b) = state_ref(state) else {
                return i.fail(c::fmi3Error, || {
                    "fmi3SerializedFMUStateSize: not a state of this FMU".into()
                });
            };
            let Some(out) = size.as_mut() else {
                return null_arg(i, Func::SerializedFMUStateSize, "size", 1);
            };
            match i.serialized_size(&b.saved) {
                Ok(n) => {
                    *out = n;
                    c::fmi3OK
                }
                Err(s) => s,
            }
        })
    }
}

/// # Safety
/// `inst` as in `with`; `state` a handle; `bytes` `size` writable bytes.
pub unsafe fn serialize<M: FmuModel>(
    inst: c::fmi3Instance,
    state: c::fmi3FMUState,
    bytes: *mut u8,
    size: usize,
) -> Status {
    // SAFETY: see `with`, `state_ref`, `slice_out`.
    unsafe {
        with::<M>(inst, Func::SerializeFMUState, |i| {
            let Some(b) = state_ref(state) else {
                return i.fail(c::fmi3Error, || {
                    "fmi3SerializeFMUState: not a state of this FMU".into()
                });
            };
            let need = match i.serialized_size(&b.saved) {
                Ok(n) => n,
                Err(s) => return s,
            };
            if size < need {
                return i.fail(c::fmi3Error, || {
                    format!("fmi3SerializeFMUState: buffer of {size} bytes, {need} needed")
                });
            }
            match slice_out(bytes, need) {
                Some(out) => i.serialize(&b.saved, out),
                None => null_arg(i, Func::SerializeFMUState, "serializedState", size),
            }
        })
    }
}

/// # Safety
/// `inst` as in `with`; `bytes` `size` readable bytes; `state` writable,
/// `*state` NULL or a live handle of this library (overwritten).
pub unsafe fn deserialize<M: FmuModel>(
    inst: c::fmi3Instance,
    bytes: *const u8,
    size: usize,
    state: *mut c::fmi3FMUState,
) -> Status {
    // SAFETY: see `with`, `slice_in`, `state_ref`, `store_state`; `state`
    // checked for NULL.
    unsafe {
        with::<M>(inst, Func::DeserializeFMUState, |i| {
            if state.is_null() {
                return null_arg(i, Func::DeserializeFMUState, "FMUState", 1);
            }
            let Some(input) = slice_in(bytes, size) else {
                return null_arg(i, Func::DeserializeFMUState, "serializedState", size);
            };
            if !(*state).is_null() && state_ref(*state).is_none() {
                return i.fail(c::fmi3Error, || {
                    "fmi3DeserializeFMUState: *FMUState is not a state of this FMU".into()
                });
            }
            match i.deserialize(input) {
                Ok(saved) => match store_state(state, *saved) {
                    Ok(()) => c::fmi3OK,
                    Err(ForeignState) => c::fmi3Error, // checked above
                },
                Err(s) => s,
            }
        })
    }
}

// Model Exchange (3_2): written by `export_fmu3!(M, model_exchange)`.

/// # Safety
/// `inst` as in `with`; the six outputs NULL or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn update_discrete_states<M: ContinuousModel>(
    inst: c::fmi3Instance,
    need_update: *mut bool,
    terminate: *mut bool,
    nominals_changed: *mut bool,
    states_changed: *mut bool,
    next_defined: *mut bool,
    next_time: *mut f64,
) -> Status {
    let f = Func::UpdateDiscreteStates;
    // SAFETY: see `with`; each output checked for NULL, writable by contract.
    unsafe {
        with::<M>(inst, f, |i| {
            let (Some(a), Some(b), Some(c_), Some(d), Some(e), Some(t)) = (
                need_update.as_mut(),
                terminate.as_mut(),
                nominals_changed.as_mut(),
                states_changed.as_mut(),
                next_defined.as_mut(),
                next_time.as_mut(),
            ) else {
                return null_arg(i, f, "an output argument", 1);
            };
            match i.update_discrete_states() {
                Ok(info) => {
                    *a = info.new_discrete_states_needed;
                    *b = info.terminate_simulation;
                    *c_ = info.nominals_changed;
                    *d = info.states_changed;
                    *e = info.next_event_time.is_some();
                    *t = info.next_event_time.unwrap_or(0.0);
                    c::fmi3OK
                }
                Err(s) => s,
            }
        })
    }
}

/// # Safety
/// `inst` as in `with`; the two flags NULL or writable.
pub unsafe fn completed_integrator_step<M: FmuModel>(
    inst: c::fmi3Instance,
    _no_prior: bool,
    enter_event_mode: *mut bool,
    terminate: *mut bool,
) -> Status {
    let f = Func::CompletedIntegratorStep;
    // SAFETY: see `with`; both flags checked for NULL, writable by contract.
    unsafe {
        with::<M>(inst, f, |i| {
            match (enter_event_mode.as_mut(), terminate.as_mut()) {
                (Some(e), Some(t)) => {
                    (*e, *t) = i.completed_integrator_step();
                    c::fmi3OK
                }
                _ => null_arg(i, f, "an output argument", 1),
            }
        })
    }
}

/// # Safety
/// `inst` as in `with`.
pub unsafe fn set_time<M: FmuModel>(inst: c::fmi3Instance, t: f64) -> Status {
    // SAFETY: see `with`.
    unsafe { with::<M>(inst, Func::SetTime, |i| i.set_time(t)) }
}

/// # Safety
/// `inst` as in `with`; `x` NULL or `n` readable values.
pub unsafe fn set_continuous_states<M: FmuModel>(
    inst: c::fmi3Instance,
    x: *const f64,
    n: usize,
) -> Status {
    let f = Func::SetContinuousStates;
    // SAFETY: see `with`; the array is checked by `slice_in`.
    unsafe {
        with::<M>(inst, f, |i| match slice_in(x, n) {
            Some(x) => i.set_continuous_states(x),
            None => null_arg(i, f, "continuousStates", n),
        })
    }
}

/// fmi3GetContinuousStateDerivatives, fmi3GetEventIndicators,
/// fmi3GetContinuousStates and fmi3GetNominalsOfContinuousStates: one
/// output array of length `n`.
///
/// # Safety
/// `inst` as in `with`; `out` NULL or `n` writable values.
pub unsafe fn me_read<M: ContinuousModel>(
    inst: c::fmi3Instance,
    f: Func,
    out: *mut f64,
    n: usize,
) -> Status {
    // SAFETY: see `with`; the array is checked by `slice_out`.
    unsafe {
        with::<M>(inst, f, |i| {
            let Some(out) = slice_out(out, n) else {
                return null_arg(i, f, "the output array", n);
            };
            match f {
                Func::GetContinuousStateDerivatives => i.get_continuous_state_derivatives(out),
                Func::GetEventIndicators => i.get_event_indicators(out),
                Func::GetContinuousStates => i.get_continuous_states(out),
                Func::GetNominalsOfContinuousStates => i.get_nominals(out),
                _ => unreachable!("me_read is called for the four array reads only"),
            }
        })
    }
}

/// fmi3GetNumberOfContinuousStates and fmi3GetNumberOfEventIndicators.
///
/// # Safety
/// `inst` as in `with`; `n` NULL or writable.
pub unsafe fn me_count<M: ContinuousModel>(
    inst: c::fmi3Instance,
    f: Func,
    n: *mut usize,
) -> Status {
    // SAFETY: see `with`; `n` checked for NULL, writable by contract.
    unsafe {
        with::<M>(inst, f, |i| match n.as_mut() {
            Some(n) => {
                *n = match f {
                    Func::GetNumberOfContinuousStates => i.number_of_continuous_states(),
                    _ => i.number_of_event_indicators(),
                };
                c::fmi3OK
            }
            None => null_arg(i, f, "the output", 1),
        })
    }
}

/// # Safety
/// `inst` as in `with`; every array NULL or of its length.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: ContinuousModel>(
    inst: c::fmi3Instance,
    unknowns: *const u32,
    n_unknowns: usize,
    knowns: *const u32,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Status {
    let f = Func::GetDirectionalDerivative;
    // SAFETY: see `with`; every array is checked by `slice_in`/`slice_out`.
    unsafe {
        with::<M>(inst, f, |i| {
            if i.interface() == Interface::CoSimulation {
                return i.unsupported(f, "providesDirectionalDerivatives=false for Co-Simulation");
            }
            let (Some(u), Some(k), Some(s), Some(out)) = (
                slice_in(unknowns, n_unknowns),
                slice_in(knowns, n_knowns),
                slice_in(seed, n_seed),
                slice_out(sensitivity, n_sensitivity),
            ) else {
                return null_arg(i, f, "an array", n_knowns.max(n_unknowns));
            };
            i.get_directional_derivative(u, k, s, out)
        })
    }
}
