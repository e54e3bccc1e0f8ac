//! One FMU instance: the safe implementation of every FMI 2.0 co-simulation
//! call, on Rust types, split by concern: the life cycle
//! (`life_cycle.rs`), get/set (`get_set.rs`), the FMU state
//! (`fmu_state.rs`) and the status queries, logging and refusals
//! (`status.rs`). `ffi.rs` turns C arguments into these calls.
//!
//! Rules every method follows:
//! - the state table of `state.rs` has been checked before it runs, once,
//!   by [`Instance::gate`], which the C boundary (`ffi::with`) calls with
//!   the function being called: no method checks it again or can forget it;
//! - every refusal is logged under the category of its status, naming the
//!   variable when there is one;
//! - fmi2Error moves the instance to the error state and fmi2Fatal to the
//!   fatal state (4_2's state machine: "any function returning fmi2Error");
//!   fmi2Discard leaves the state as it was;
//! - a set is all-or-nothing: if any element of the batch is refused,
//!   nothing is stored.

use crate::ctypes as c;
use crate::logging::{Category, Logger};
use crate::model::{FmuModel, ModelInfo};
use crate::shared::{Consts, SetRules, Shared};
use crate::state::{Func, Interface, State};
use crate::variables::{Table, Values};
use crate::xml;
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
    /// The C name of a call as the importer knows it: [`Func::c_name`] for
    /// FMI 2.0; the FMI 3.0 layer, which drives this same instance, names
    /// its own functions (`fmi3DoStep`, `fmi3SetFloat64`), so that every
    /// message names the function the importer called.
    call_name: fn(Func) -> &'static str,
    /// FMI 2.0's rules of setting, or FMI 3.0's for the FMI 3.0 layer
    /// (inputs settable in Instantiated).
    set_rules: SetRules,
    /// Co-Simulation or Model Exchange, fixed at instantiation.
    pub interface: Interface,
    /// The model's continuous-time form, for a Model Exchange instance.
    me: Option<model_exchange::MeHooks<M>>,
    /// Model Exchange: the derivatives and outputs in `values` are stale
    /// (a state, an input or the time changed since `evaluate`).
    me_dirty: bool,
    /// Model Exchange: the time of the last event; fmi2SetTime may not go
    /// back before it (3_2).
    last_event_time: f64,
    /// Model Exchange: the times of the second last and the last
    /// fmi2CompletedIntegratorStep.
    completed_steps: [f64; 2],
    /// Model Exchange: directional-derivative seed and result, one Real
    /// per value reference (allocated on first use, reused after).
    me_seed: Vec<f64>,
    me_tangent: Vec<f64>,
}

/// Length of a GUID as `xml::guid` writes it (and of an FMI 3.0
/// instantiation token): `{8-4-4-4-12}` hex digits.
const GUID_LEN: usize = 38;

/// Which identity of a model [`memoized_identity`] holds.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Identity {
    /// The FMI 2.0 GUID.
    Guid,
    /// The FMI 3.0 instantiation token.
    Token,
}

/// A model's GUID or instantiation token, computed once per model and
/// process: it is a hash of the XML written from the model's info and
/// table, which are constants of the binary, so the value never changes,
/// and computing it at every instantiation cost more than a whole 10 s
/// run's doSteps (docs/performance.md). The memo lives in static memory and
/// holds no heap pointer, so a master that dlcloses the library loses
/// nothing (a heap cache leaked one block per load, found by
/// tests/reliability.rs). It is keyed by the model type and the identity: a
/// process can hold several models (tests, fuzz targets); past `SLOTS` of
/// them the value is computed without the memo.
pub fn memoized_identity<M: 'static>(which: Identity, compute: impl FnOnce() -> String) -> String {
    use std::any::TypeId;
    use std::sync::Mutex;
    const SLOTS: usize = 8;
    type Slot = Option<(TypeId, Identity, [u8; GUID_LEN])>;
    static MEMO: Mutex<[Slot; SLOTS]> = Mutex::new([None; SLOTS]);
    let id = TypeId::of::<M>();
    // A poisoned lock still holds complete entries (each is written whole).
    let mut memo = MEMO.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, _, g)) = memo
        .iter()
        .flatten()
        .find(|(t, w, _)| *t == id && *w == which)
    {
        return String::from_utf8_lossy(g).into_owned();
    }
    let g = compute();
    if let (Ok(bytes), Some(free)) = (
        <[u8; GUID_LEN]>::try_from(g.as_bytes()),
        memo.iter_mut().find(|s| s.is_none()),
    ) {
        *free = Some((id, which, bytes));
    }
    g
}

fn own_guid<M: FmuModel>(info: &ModelInfo, table: &Table) -> String {
    memoized_identity::<M>(Identity::Guid, || xml::guid(info, table))
}

mod fmu_state;
mod get_set;
mod life_cycle;
mod model_exchange;
mod status;

pub use model_exchange::{EventInfo, MeHooks};

pub(crate) fn time_tol(t: f64) -> f64 {
    TIME_TOLERANCE * t.abs().max(1.0)
}

impl<M: FmuModel> Instance<M> {
    /// The checks of fmi2Instantiate that need the model (GUID); the C
    /// arguments were checked by `ffi::instantiate`.
    pub fn new(
        logger: Logger,
        guid: &str,
        resource_location: Option<&str>,
        interface: Interface,
        me: Option<MeHooks<M>>,
    ) -> Result<Box<Self>, (Logger, String)> {
        let consts = Self::constants();
        if interface == Interface::ModelExchange
            && (consts.info.model_exchange.is_none() || me.is_none())
        {
            return Err((
                logger,
                format!(
                    "fmi2ModelExchange requested; {} is Co-Simulation only (no <ModelExchange> \
                     in its modelDescription.xml)",
                    consts.info.model_identifier
                ),
            ));
        }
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
        let me = me.filter(|_| interface == Interface::ModelExchange);
        let mut inst = Self::open(
            logger,
            consts,
            resource_dir,
            Func::c_name,
            SetRules::Fmi2,
            interface,
        );
        inst.me = me;
        Ok(inst)
    }

    /// An instance of the model with its identity already checked by the
    /// caller: the FMI 3.0 layer compares the instantiation token and
    /// passes FMI 3.0's `resourcePath` (a path, not a URI), its own
    /// function names, FMI 3.0's rules of setting and, for a Model
    /// Exchange instance, the model's continuous-time form.
    pub fn open_checked(
        logger: Logger,
        resource_dir: Option<PathBuf>,
        call_name: fn(Func) -> &'static str,
        set_rules: SetRules,
        me: Option<MeHooks<M>>,
    ) -> Box<Self> {
        let interface = match me {
            Some(_) => Interface::ModelExchange,
            None => Interface::CoSimulation,
        };
        let mut inst = Self::open(
            logger,
            Self::constants(),
            resource_dir,
            call_name,
            set_rules,
            interface,
        );
        inst.me = me;
        inst
    }

    fn constants() -> Shared {
        Shared::of::<M>(|| {
            let (info, table) = (M::info(), M::table());
            let guid = own_guid::<M>(&info, &table);
            Consts::build(info, table, guid)
        })
    }

    fn open(
        logger: Logger,
        consts: Shared,
        resource_dir: Option<PathBuf>,
        call_name: fn(Func) -> &'static str,
        set_rules: SetRules,
        interface: Interface,
    ) -> Box<Self> {
        let outputs_before = vec![0.0; consts.outputs.len()];
        Box::new(Instance {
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
            call_name,
            set_rules,
            interface,
            me: None,
            me_dirty: true,
            last_event_time: 0.0,
            completed_steps: [0.0; 2],
            me_seed: Vec::new(),
            me_tangent: Vec::new(),
        })
    }

    /// The C name of `f` in the importer's standard.
    #[inline]
    pub fn call(&self, f: Func) -> &'static str {
        (self.call_name)(f)
    }

    /// The name of state `s` in the importer's standard, for messages: the
    /// FMI 3.0 layer's instance is in FMI 3.0's states (stepComplete is
    /// Step Mode, error is Terminated: 2_3).
    pub fn state_name(&self, s: State) -> &'static str {
        match (self.set_rules, s) {
            (SetRules::Fmi2, s) => s.name(),
            (SetRules::Fmi3, State::Instantiated) => "Instantiated",
            (
                SetRules::Fmi3,
                State::StepComplete
                | State::StepInProgress
                | State::StepFailed
                | State::StepCanceled,
            ) => "Step Mode",
            (SetRules::Fmi3, State::Terminated | State::Error) => "Terminated",
            (SetRules::Fmi3, s) => s.name(),
        }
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

    /// The one state-machine check of every entry point, driven by the
    /// function being called (as Reference-FMUs' `BEGIN_FUNCTION`): the C
    /// boundary calls it before the call's own code, which then runs only
    /// in the states 4_2 allows for `f`.
    #[inline]
    pub(crate) fn gate(&mut self, f: Func) -> Result<(), Status> {
        if let Some(own) = f.interface().filter(|&i| i != self.interface) {
            let mine = self.interface;
            return Err(self.fail(c::fmi2Error, || {
                format!(
                    "{} belongs to {}; this instance was instantiated as {}",
                    f.c_name(),
                    match own {
                        Interface::ModelExchange => "Model Exchange",
                        Interface::CoSimulation => "Co-Simulation",
                    },
                    mine.name()
                )
            }));
        }
        if f.allows(self.state) {
            Ok(())
        } else {
            let s = self.state;
            let table = match self.interface {
                Interface::ModelExchange => "3_2",
                Interface::CoSimulation => "4_2",
            };
            Err(self.fail(c::fmi2Error, || {
                format!(
                    "{} is not allowed in state {} (FMI 2.0, {table} state table)",
                    f.c_name(),
                    s.name(),
                )
            }))
        }
    }
}
