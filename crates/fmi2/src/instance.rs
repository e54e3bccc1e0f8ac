//! One FMU instance: the safe implementation of every FMI 2.0 co-simulation
//! call, on Rust types. `ffi.rs` turns C arguments into these calls.
//!
//! Rules every method follows:
//! - the state table of `state.rs` is checked first (one mechanism);
//! - every refusal is logged under the category of its status, naming the
//!   variable when there is one;
//! - fmi2Error moves the instance to the error state and fmi2Fatal to the
//!   fatal state (4_2's state machine: "any function returning fmi2Error");
//!   fmi2Discard leaves the state as it was;
//! - a set is all-or-nothing: if any element of the batch is refused,
//!   nothing is stored.

use super::ctypes as c;
use super::logging::{Category, Logger};
use super::model::{FmuModel, ModelInfo};
use super::shared::{set_index, settable_in, Consts, Shared};
use super::snapshot::Saved;
use super::state::{Func, State};
use super::variables::{Causality, Kind, Table, Values, Variable};
use super::xml;
use std::path::PathBuf;

pub type Status = c::fmi2Status;

/// Marks a live instance, so that a pointer that is not one of ours (or a
/// freed one, while its memory is still mapped) is most likely refused.
pub const MAGIC: u64 = 0x4146_534d_4346_4d55; // "AFSMCFMU"

/// Relative tolerance of the communication-point and stop-time checks: a
/// master that accumulates t += h differs from the FMU's t by rounding only.
pub const TIME_TOLERANCE: f64 = 1e-9;

#[repr(C)]
pub struct Instance<M: FmuModel> {
    /// First field, at offset 0, so `ffi` can check it through a raw pointer.
    pub(crate) magic: u64,
    pub logger: Logger,
    /// Table, info, GUID, start values and set rules, shared read-only by
    /// every instance of the model (`shared.rs`).
    consts: Shared,
    pub resource_dir: Option<PathBuf>,
    pub state: State,
    pub values: Values,
    model: Option<M>,
    setup_done: bool,
    start_time: f64,
    stop_time: Option<f64>,
    time: f64,
    last_successful_time: f64,
    /// A set happened in Initialization Mode since outputs were computed.
    init_dirty: bool,
    /// The Real outputs' values before the step under way, in the order of
    /// `consts.outputs` (restored if the step fails: never NaN outputs).
    outputs_before: Vec<f64>,
}

/// Length of a GUID as `xml::guid` writes it: `{8-4-4-4-12}` hex digits.
const GUID_LEN: usize = 38;

/// The model's GUID, computed once per model and process: it is a hash of
/// the XML written from `info` and `table`, which are constants of the
/// binary, so the value never changes, and computing it at every
/// fmi2Instantiate cost more than a whole 10 s run's doSteps
/// (docs/performance.md). The memo lives in static memory and holds no heap
/// pointer, so a master that dlcloses the library loses nothing (a heap
/// cache leaked one block per load, found by tests/reliability.rs). It is
/// keyed by the model type: a process can hold several models (tests, fuzz
/// targets); past `SLOTS` of them the GUID is computed without the memo.
fn own_guid<M: FmuModel>(info: &ModelInfo, table: &Table) -> String {
    use std::any::TypeId;
    use std::sync::Mutex;
    const SLOTS: usize = 8;
    type Slot = Option<(TypeId, [u8; GUID_LEN])>;
    static MEMO: Mutex<[Slot; SLOTS]> = Mutex::new([None; SLOTS]);
    let id = TypeId::of::<M>();
    // A poisoned lock still holds complete entries (each is written whole).
    let mut memo = MEMO.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, g)) = memo.iter().flatten().find(|(t, _)| *t == id) {
        return String::from_utf8_lossy(g).into_owned();
    }
    let g = xml::guid(info, table);
    if let (Ok(bytes), Some(free)) = (
        <[u8; GUID_LEN]>::try_from(g.as_bytes()),
        memo.iter_mut().find(|s| s.is_none()),
    ) {
        *free = Some((id, bytes));
    }
    g
}

/// `Some(first)` when `vrs` is `first, first + 1, ...` (not empty). The
/// comparison is branch-free so that it vectorizes; a run that wraps past
/// `u32::MAX` ends beyond every value vector and goes the checked way.
#[inline]
fn run_start(vrs: &[u32]) -> Option<usize> {
    let first = *vrs.first()?;
    let broken = vrs
        .iter()
        .zip(0u32..)
        .fold(false, |b, (&vr, k)| b | (vr != first.wrapping_add(k)));
    (!broken).then_some(first as usize)
}

fn time_tol(t: f64) -> f64 {
    TIME_TOLERANCE * t.abs().max(1.0)
}

impl<M: FmuModel> Instance<M> {
    /// The checks of fmi2Instantiate that need the model (GUID); the C
    /// arguments were checked by `ffi::instantiate`.
    pub fn new(
        logger: Logger,
        guid: &str,
        resource_location: Option<&str>,
    ) -> Result<Box<Self>, (Logger, String)> {
        let consts = Shared::of::<M>(|| {
            let (info, table) = (M::info(), M::table());
            let guid = own_guid::<M>(&info, &table);
            Consts::build(info, table, guid)
        });
        let own = &consts.guid;
        if guid != own {
            return Err((
                logger,
                format!(
                    "GUID {guid:?} does not match this {} binary's {own:?}: the modelDescription.xml \
                     and the library are from different builds",
                    consts.info.model_identifier
                ),
            ));
        }
        let resource_dir = match resource_location {
            None => None,
            Some(uri) => match super::uri::resource_dir(uri) {
                Ok(p) => Some(p),
                Err(e) => {
                    // The FMUs read no resources, so this is not fatal.
                    logger.log(c::fmi2Warning, Category::StatusWarning, || {
                        format!("{e}; ignored (this FMU needs no resources)")
                    });
                    None
                }
            },
        };
        let outputs_before = vec![0.0; consts.outputs.len()];
        Ok(Box::new(Instance {
            magic: MAGIC,
            logger,
            values: consts.start_values.clone(),
            consts,
            resource_dir,
            state: State::Instantiated,
            model: None,
            setup_done: false,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            last_successful_time: 0.0,
            init_dirty: true,
            outputs_before,
        }))
    }

    /// The model's description, shared by its instances.
    pub fn info(&self) -> &ModelInfo {
        &self.consts.info
    }
    pub fn table(&self) -> &Table {
        &self.consts.table
    }
    pub fn guid(&self) -> &str {
        &self.consts.guid
    }
    /// Whether two instances read one shared copy of the constants.
    pub fn shares_constants_with(&self, other: &Instance<M>) -> bool {
        Shared::same(&self.consts, &other.consts)
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Logs `msg` and returns `status`, moving to the error or fatal state.
    pub fn fail(&mut self, status: Status, msg: impl FnOnce() -> String) -> Status {
        self.logger.log(status, Category::for_status(status), msg);
        match status {
            c::fmi2Error if self.state != State::Fatal => self.state = State::Error,
            c::fmi2Fatal => self.state = State::Fatal,
            _ => {}
        }
        status
    }

    fn event(&self, msg: impl FnOnce() -> String) {
        self.logger.log(c::fmi2OK, Category::Events, msg);
    }

    /// The one state-machine check of every entry point.
    #[inline]
    pub fn check(&mut self, f: Func) -> Result<(), Status> {
        if f.allows(self.state) {
            Ok(())
        } else {
            let s = self.state;
            Err(self.fail(c::fmi2Error, || {
                format!(
                    "{} is not allowed in state {} (FMI 2.0, 4_2 state table)",
                    f.c_name(),
                    s.name()
                )
            }))
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        if let Err(s) = self.check(Func::SetDebugLogging) {
            return s;
        }
        let mut cats = Vec::with_capacity(categories.len());
        for name in categories {
            match Category::from_name(name) {
                Some(c) => cats.push(c),
                None => {
                    let n = name.to_string();
                    return self.fail(c::fmi2Error, || {
                        format!(
                            "fmi2SetDebugLogging: unknown log category {n:?} (see LogCategories)"
                        )
                    });
                }
            }
        }
        self.logger.set(on, &cats);
        c::fmi2OK
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        if let Err(s) = self.check(Func::SetupExperiment) {
            return s;
        }
        if !start.is_finite() {
            return self.fail(c::fmi2Error, || {
                format!("fmi2SetupExperiment: startTime {start} is not finite")
            });
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return self.fail(c::fmi2Error, || {
                    format!("fmi2SetupExperiment: stopTime {stop} is not a finite time >= startTime {start}")
                });
            }
        }
        // The tolerance is accepted and not used: the plant's integrator has
        // its own parameters (rtol, atol), documented in docs/fmi.md.
        let _ = tolerance;
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        self.setup_done = true;
        c::fmi2OK
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check(Func::EnterInitializationMode) {
            return s;
        }
        if !self.setup_done {
            return self.fail(c::fmi2Error, || {
                "fmi2EnterInitializationMode: fmi2SetupExperiment must be called first (2_1)".into()
            });
        }
        self.state = State::InitializationMode;
        self.init_dirty = true;
        self.time = self.start_time;
        self.event(|| format!("entered Initialization Mode at t = {}", self.start_time));
        c::fmi2OK
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check(Func::ExitInitializationMode) {
            return s;
        }
        match M::start(&mut self.values, self.start_time) {
            Ok(m) => self.model = Some(m),
            Err(e) => {
                return self.fail(c::fmi2Error, || {
                    format!("fmi2ExitInitializationMode: impossible parameter set: {e}")
                })
            }
        }
        if let Some(bad) = self.nonfinite_output().map(str::to_owned) {
            return self.fail(c::fmi2Error, || {
                format!("fmi2ExitInitializationMode: output {bad} is not finite")
            });
        }
        self.state = State::StepComplete;
        self.time = self.start_time;
        self.last_successful_time = self.start_time;
        self.event(|| format!("initialized at t = {}", self.start_time));
        c::fmi2OK
    }

    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.check(Func::Terminate) {
            return s;
        }
        self.state = State::Terminated;
        self.event(|| format!("terminated at t = {}", self.time));
        c::fmi2OK
    }

    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.check(Func::Reset) {
            return s;
        }
        self.values.clone_from(&self.consts.start_values);
        self.model = None;
        self.state = State::Instantiated;
        self.setup_done = false;
        self.start_time = 0.0;
        self.stop_time = None;
        self.time = 0.0;
        self.last_successful_time = 0.0;
        self.init_dirty = true;
        self.event(|| "reset to the start values".into());
        c::fmi2OK
    }

    fn lookup(&self, kind: Kind, vr: u32) -> Option<&Variable> {
        match kind {
            Kind::Real => self.consts.table.real(vr as usize),
            Kind::Integer => self.consts.table.int(vr as usize),
        }
    }

    fn unknown_vr(&mut self, f: Func, kind: Kind, vr: u32) -> Status {
        self.fail(c::fmi2Error, || {
            format!(
                "{}: unknown value reference {vr} (no {kind:?} variable has it)",
                f.c_name()
            )
        })
    }

    /// Brings outputs up to date before a get in Initialization Mode.
    ///
    /// A get after a set without a doStep in between (which 4_2 calls "not
    /// allowed" in slaveInitialized) is answered, on purpose: no output
    /// depends directly on an input, so the answer is the outputs of the
    /// current communication point, and fmu-manipulation-toolbox's
    /// fmucontainer makes exactly that call after initialization
    /// (docs/fmi.md).
    #[inline]
    fn refresh_initial(&mut self, f: Func) -> Result<(), Status> {
        if self.state == State::InitializationMode && self.init_dirty {
            if let Err(e) = M::initial_outputs(&mut self.values, self.start_time) {
                return Err(self.fail(c::fmi2Error, || {
                    format!("{}: cannot compute initial outputs: {e}", f.c_name())
                }));
            }
            self.init_dirty = false;
        }
        Ok(())
    }

    /// fmi2GetReal and fmi2GetInteger: every value reference is checked
    /// before anything is written; a batch of consecutive value references
    /// (what masters send for a vector port) is checked by one comparison
    /// and copied as one slice.
    #[inline]
    fn get_values<T: Copy>(
        &mut self,
        f: Func,
        kind: Kind,
        vrs: &[u32],
        out: &mut [T],
        of: fn(&Values) -> &[T],
    ) -> Status {
        if let Err(s) = self.check(f) {
            return s;
        }
        // Value references are positions (variables.rs): known exactly
        // when inside the value vector.
        let n = of(&self.values).len();
        let run = run_start(vrs).filter(|&a| a + vrs.len() <= n);
        if run.is_none() {
            if let Some(&vr) = vrs.iter().find(|&&vr| vr as usize >= n) {
                return self.unknown_vr(f, kind, vr);
            }
        }
        if let Err(s) = self.refresh_initial(f) {
            return s;
        }
        let src = of(&self.values);
        match run {
            Some(a) => {
                for (o, x) in out.iter_mut().zip(&src[a..a + vrs.len()]) {
                    *o = *x;
                }
            }
            None => {
                for (o, &vr) in out.iter_mut().zip(vrs) {
                    *o = src[vr as usize];
                }
            }
        }
        c::fmi2OK
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        self.get_values(Func::GetReal, Kind::Real, vrs, out, |v| &v.real)
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        self.get_values(Func::GetInteger, Kind::Integer, vrs, out, |v| &v.int)
    }

    /// The per-variable conditions of the state table (its numbers 1, 3, 6),
    /// with the reason of a refusal.
    fn settable(&self, v: &Variable) -> Result<(), String> {
        if v.variability == super::variables::Variability::Constant {
            return Err(format!("{} is a constant", v.name));
        }
        if settable_in(v, self.state) {
            return Ok(());
        }
        Err(match (self.state, v.causality) {
            (State::Instantiated, Causality::Input) => format!(
                "{} is an input: inputs have no initial attribute and can be set from Initialization Mode on (4_2)",
                v.name
            ),
            (State::StepComplete, Causality::Parameter) => {
                format!("{} is a fixed parameter: it cannot be set after initialization", v.name)
            }
            _ => format!("{} ({}) cannot be set in state {}", v.name, v.causality.as_str(), self.state.name()),
        })
    }

    /// The common part of fmi2SetReal and fmi2SetInteger (`to_f64` gives the
    /// value the rules compare).
    ///
    /// Fast path: every element is checked against the precomputed range of
    /// its value reference in the current state (`shared::SetRange`: empty
    /// where the variable cannot be set in this state, else [min, max]
    /// clamped to the finite numbers), two comparisons that read no string.
    /// If any element fails, the call is
    /// answered by `set_values_checked`, the element-by-element check that
    /// finds the first problem and words the refusal; the rules accept
    /// exactly what it accepts (`shared.rs`, tested there), so the
    /// behaviour is the same either way.
    #[inline]
    fn set_values<T: Copy>(
        &mut self,
        f: Func,
        kind: Kind,
        vrs: &[u32],
        vals: &[T],
        to_f64: fn(T) -> f64,
        of: fn(&mut Values) -> &mut [T],
    ) -> Status {
        if let Err(s) = self.check(f) {
            return s;
        }
        // The state check above leaves only states with ranges.
        let Some(i) = set_index(self.state) else {
            return self.set_values_checked(f, kind, vrs, |k| to_f64(vals[k]));
        };
        let ranges = match kind {
            Kind::Real => &self.consts.real_ranges[i],
            Kind::Integer => &self.consts.int_ranges[i],
        };
        let all_ok = vrs.iter().zip(vals).all(|(&vr, &x)| {
            ranges
                .get(vr as usize)
                .is_some_and(|r| r.accepts(to_f64(x)))
        });
        if !all_ok || vals.len() < vrs.len() {
            return self.set_values_checked(f, kind, vrs, |k| to_f64(vals[k]));
        }
        let dst = of(&mut self.values);
        for (&vr, &x) in vrs.iter().zip(vals) {
            dst[vr as usize] = x;
        }
        if !vrs.is_empty() {
            self.init_dirty = true;
        }
        c::fmi2OK
    }

    /// `set_values` element by element: the first unknown or unsettable
    /// variable is an fmi2Error, a value out of range an fmi2Discard (after
    /// the whole batch was checked for errors); nothing is stored unless
    /// every element passes.
    #[cold]
    #[inline(never)]
    fn set_values_checked(
        &mut self,
        f: Func,
        kind: Kind,
        vrs: &[u32],
        vals: impl Fn(usize) -> f64,
    ) -> Status {
        let mut discard: Option<String> = None;
        for (k, &vr) in vrs.iter().enumerate() {
            let Some(v) = self.lookup(kind, vr) else {
                return self.unknown_vr(f, kind, vr);
            };
            if let Err(e) = self.settable(v) {
                return self.fail(c::fmi2Error, || format!("{}: {e}", f.c_name()));
            }
            if let Err(e) = v.check(vals(k)) {
                discard.get_or_insert(e);
            }
        }
        if let Some(e) = discard {
            return self.fail(c::fmi2Discard, || {
                format!(
                    "{}: {e}; refused, nothing of this call was stored",
                    f.c_name()
                )
            });
        }
        for (k, &vr) in vrs.iter().enumerate() {
            match kind {
                Kind::Real => self.values.real[vr as usize] = vals(k),
                Kind::Integer => self.values.int[vr as usize] = vals(k) as i32,
            }
        }
        if !vrs.is_empty() {
            self.init_dirty = true;
        }
        c::fmi2OK
    }

    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> Status {
        self.set_values(Func::SetReal, Kind::Real, vrs, vals, |x| x, |v| &mut v.real)
    }

    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> Status {
        self.set_values(Func::SetInteger, Kind::Integer, vrs, vals, f64::from, |v| {
            &mut v.int
        })
    }

    /// Boolean and String: these FMUs have no such variables.
    pub fn no_variables_of(&mut self, f: Func, type_name: &str, vrs: &[u32]) -> Status {
        if let Err(s) = self.check(f) {
            return s;
        }
        match vrs.first() {
            None => c::fmi2OK,
            Some(vr) => {
                let vr = *vr;
                self.fail(c::fmi2Error, || {
                    format!(
                        "{}: unknown value reference {vr} (this FMU has no {type_name} variables)",
                        f.c_name()
                    )
                })
            }
        }
    }

    fn nonfinite_output(&self) -> Option<&str> {
        // No early exit: the common all-finite case is then a branch-free
        // reduction over each run, which the compiler vectorizes.
        let nonfinite = self.consts.output_runs.iter().any(|r| {
            self.values.real[r.clone()]
                .iter()
                .fold(false, |bad, x| bad | !x.is_finite())
        });
        if !nonfinite {
            return None;
        }
        self.consts
            .outputs
            .iter()
            .find(|&&vr| !self.values.real[vr].is_finite())
            .map(|&vr| self.consts.table.real(vr).map_or("?", |v| v.name.as_str()))
    }

    /// Copies the outputs into `outputs_before` (`back` false) or back.
    #[inline]
    fn snapshot_outputs(&mut self, back: bool) {
        let mut o = 0;
        for r in &self.consts.output_runs {
            let before = &mut self.outputs_before[o..o + r.len()];
            let now = &mut self.values.real[r.clone()];
            if back {
                now.copy_from_slice(before);
            } else {
                before.copy_from_slice(now);
            }
            o += r.len();
        }
    }

    pub fn do_step(&mut self, t: f64, h: f64, _no_set_prior: bool) -> Status {
        if let Err(s) = self.check(Func::DoStep) {
            return s;
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(c::fmi2Error, || {
                format!("fmi2DoStep: communicationStepSize {h} must be finite and > 0")
            });
        }
        if !t.is_finite() || (t - self.time).abs() > time_tol(self.time) {
            let now = self.time;
            return self.fail(c::fmi2Error, || {
                format!(
                    "fmi2DoStep: currentCommunicationPoint {t} does not match the FMU's time {now}"
                )
            });
        }
        let end = t + h;
        if let Some(stop) = self.stop_time {
            if end > stop + time_tol(stop) {
                return self.fail(c::fmi2Error, || {
                    format!("fmi2DoStep: step to {end} passes the stop time {stop}")
                });
            }
        }
        self.snapshot_outputs(false);
        let Some(model) = self.model.as_mut() else {
            return self.fail(c::fmi2Error, || {
                "fmi2DoStep: no running model (internal)".into()
            });
        };
        let result = model.do_step(&mut self.values, t, h);
        let failure: Option<String> = match result {
            Err(e) => Some(format!("fmi2DoStep from t = {t}: {e}")),
            Ok(()) => self
                .nonfinite_output()
                .map(|n| format!("fmi2DoStep from t = {t}: output {n} became non-finite")),
        };
        if let Some(msg) = failure {
            self.snapshot_outputs(true);
            return self.fail(c::fmi2Error, || msg);
        }
        self.time = end;
        self.last_successful_time = end;
        c::fmi2OK
    }

    /// fmi2GetDirectionalDerivative, fmi2SetRealInputDerivatives,
    /// fmi2GetRealOutputDerivatives, fmi2CancelStep: state check, then
    /// "not supported" as fmi2Error (capability flags are false).
    pub fn unsupported(&mut self, f: Func, why: &str) -> Status {
        if let Err(s) = self.check(f) {
            return s;
        }
        self.fail(c::fmi2Error, || {
            format!("{} is not supported: {why}", f.c_name())
        })
    }

    fn cannot_provide(&mut self, f: Func, kind: c::fmi2StatusKind) -> Status {
        self.fail(c::fmi2Discard, || {
            format!(
                "{}: status kind {kind} cannot be provided (doStep is synchronous)",
                f.c_name()
            )
        })
    }

    pub fn get_status(&mut self, kind: c::fmi2StatusKind) -> Status {
        if let Err(s) = self.check(Func::GetStatus) {
            return s;
        }
        self.cannot_provide(Func::GetStatus, kind)
    }

    pub fn get_real_status(&mut self, kind: c::fmi2StatusKind, out: &mut f64) -> Status {
        if let Err(s) = self.check(Func::GetRealStatus) {
            return s;
        }
        if kind == c::fmi2LastSuccessfulTime {
            *out = self.last_successful_time;
            return c::fmi2OK;
        }
        self.cannot_provide(Func::GetRealStatus, kind)
    }

    pub fn get_integer_status(&mut self, kind: c::fmi2StatusKind) -> Status {
        if let Err(s) = self.check(Func::GetIntegerStatus) {
            return s;
        }
        self.cannot_provide(Func::GetIntegerStatus, kind)
    }

    pub fn get_boolean_status(
        &mut self,
        kind: c::fmi2StatusKind,
        out: &mut c::fmi2Boolean,
    ) -> Status {
        if let Err(s) = self.check(Func::GetBooleanStatus) {
            return s;
        }
        if kind == c::fmi2Terminated {
            // The slave never asks to end the simulation.
            *out = c::fmi2False;
            return c::fmi2OK;
        }
        self.cannot_provide(Func::GetBooleanStatus, kind)
    }

    pub fn get_string_status(&mut self, kind: c::fmi2StatusKind) -> Status {
        if let Err(s) = self.check(Func::GetStringStatus) {
            return s;
        }
        self.cannot_provide(Func::GetStringStatus, kind)
    }

    /// fmi2GetFMUstate: a copy of everything that evolves.
    pub fn get_fmu_state(&mut self) -> Result<Saved, Status> {
        self.check(Func::GetFMUstate)?;
        let model = self.model.as_ref().map(|m| {
            let mut v = vec![0.0; M::STATE_LEN];
            m.save(&mut v);
            v
        });
        Ok(Saved {
            state: self.state,
            setup_done: self.setup_done,
            start_time: self.start_time,
            stop_time: self.stop_time,
            time: self.time,
            last_successful_time: self.last_successful_time,
            values: self.values.clone(),
            model,
        })
    }

    /// Checks that a saved state fits this FMU (sizes, finite values,
    /// parameters within bounds, state and model consistent).
    fn admissible(&self, s: &Saved) -> Result<(), String> {
        if s.values.real.len() != self.values.real.len()
            || s.values.int.len() != self.values.int.len()
        {
            return Err("the FMU state has the wrong number of variables".into());
        }
        if let Some(m) = &s.model {
            if m.len() != M::STATE_LEN {
                return Err("the FMU state has the wrong model state length".into());
            }
        }
        let running = matches!(
            s.state,
            State::StepComplete | State::StepFailed | State::StepCanceled | State::Terminated
        );
        if running && s.model.is_none() {
            return Err(format!(
                "the FMU state is in {} but holds no model state",
                s.state.name()
            ));
        }
        if matches!(s.state, State::Instantiated | State::InitializationMode) && s.model.is_some() {
            return Err("the FMU state is before initialization but holds a model state".into());
        }
        if matches!(s.state, State::Fatal | State::StepInProgress) {
            return Err(format!(
                "an FMU state in {} cannot be restored",
                s.state.name()
            ));
        }
        for (vr, v) in s.values.real.iter().enumerate() {
            let var = self.consts.table.real(vr).expect("sizes checked");
            let settable = matches!(var.causality, Causality::Parameter | Causality::Input);
            if !v.is_finite() || (settable && var.check(*v).is_err()) {
                return Err(format!(
                    "the FMU state holds an invalid value {v} for {}",
                    var.name
                ));
            }
        }
        for (vr, v) in s.values.int.iter().enumerate() {
            let var = self.consts.table.int(vr).expect("sizes checked");
            if var.check(f64::from(*v)).is_err() {
                return Err(format!(
                    "the FMU state holds an invalid value {v} for {}",
                    var.name
                ));
            }
        }
        Ok(())
    }

    pub fn set_fmu_state(&mut self, s: &Saved) -> Status {
        if let Err(st) = self.check(Func::SetFMUstate) {
            return st;
        }
        if let Err(e) = self.admissible(s) {
            return self.fail(c::fmi2Error, || format!("fmi2SetFMUstate: {e}"));
        }
        let mut values = s.values.clone();
        let model = match &s.model {
            None => None,
            Some(state) => {
                let built =
                    M::start(&mut values, s.start_time).and_then(|mut m| m.load(state).map(|()| m));
                match built {
                    Ok(m) => Some(m),
                    Err(e) => return self.fail(c::fmi2Error, || format!("fmi2SetFMUstate: {e}")),
                }
            }
        };
        self.model = model;
        self.values.clone_from(&s.values);
        self.state = s.state;
        self.setup_done = s.setup_done;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.time = s.time;
        self.last_successful_time = s.last_successful_time;
        self.init_dirty = true;
        self.event(|| format!("FMU state restored at t = {} ({})", s.time, s.state.name()));
        c::fmi2OK
    }

    pub fn serialized_size(&mut self, s: &Saved) -> Result<usize, Status> {
        self.check(Func::SerializedFMUstateSize)?;
        Ok(s.serialized_len(self.consts.info.model_identifier, &self.consts.guid))
    }

    pub fn serialize(&mut self, s: &Saved, out: &mut [u8]) -> Status {
        if let Err(st) = self.check(Func::SerializeFMUstate) {
            return st;
        }
        match s.serialize(self.consts.info.model_identifier, &self.consts.guid, out) {
            Ok(()) => c::fmi2OK,
            Err(e) => self.fail(c::fmi2Error, || format!("fmi2SerializeFMUstate: {e}")),
        }
    }

    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<Box<Saved>, Status> {
        self.check(Func::DeSerializeFMUstate)?;
        let parsed = Saved::deserialize(
            bytes,
            self.consts.info.model_identifier,
            &self.consts.guid,
            self.values.real.len(),
            self.values.int.len(),
            M::STATE_LEN,
        )
        .and_then(|s| self.admissible(&s).map(|()| s));
        match parsed {
            Ok(s) => Ok(Box::new(s)),
            Err(e) => Err(self.fail(c::fmi2Error, || format!("fmi2DeSerializeFMUstate: {e}"))),
        }
    }

    /// Reports a caught panic: fatal state, logged under logStatusFatal.
    pub fn panicked(&mut self, f: &str, what: &str) -> Status {
        let (f, what) = (f.to_owned(), what.to_owned());
        self.fail(c::fmi2Fatal, || {
            format!("{f}: internal error (panic: {what}); the instance is unusable")
        })
    }
}
