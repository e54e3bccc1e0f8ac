//! Shared helpers of the FMU conformance suite (`tests/fmu_*.rs`).
//!
//! The suite loads the *packaged* archives `build/<Name>.fmu`, as a real
//! master does: the `fmi` crate unpacks the archive, reads its
//! `modelDescription.xml` and loads `binaries/linux64/<modelIdentifier>.so`
//! through its bindgen-generated FMI 2.0 binding. Calls go through that raw
//! binding (not the crate's high-level `Instance`) because a conformance
//! suite must be able to make the calls a well-behaved master never makes:
//! a wrong GUID, NULL memory callbacks, calls in the wrong state, bad
//! arguments; and it must see the raw `fmi2Status` of every call.
//!
//! Messages the FMU logs go through the C logger of `fmi-sys` (a real
//! variadic `printf`-style formatter, so a message that is not safe for
//! `%` shows up garbled) into the `log` crate, where [`Recorder`] keeps
//! them per instance name. Each test instance gets a unique name.
#![allow(dead_code)]

use std::collections::HashMap;
use std::ffi::{c_char, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, Once, OnceLock};

use fmi::fmi2::binding as b;
use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
#[allow(unused_imports)]
pub use fmi_rs::model_description::fmi2::{
    Causality, Initial, ModelDescription, ScalarVariable, Variability, VariableType,
};

/// The FMUs of the project, by model name: the one list
/// (`afsmc_fmus::for_each_fmu!`).
pub const FMUS: &[&str] = afsmc::fmus::NAMES;

/// `afsmc::fmus::for_each_fmu!(per_fmu, check)` writes the tests
/// `check::ArmPlant`, `check::AfsmcController`, ...: `check(&Fmu::load(..))`
/// for every FMU of the one list.
#[macro_export]
macro_rules! per_fmu {
    ($check:ident; $($fmu:ident),+) => {
        mod $check {
            $(
                #[test]
                #[allow(non_snake_case)]
                fn $fmu() {
                    super::$check(&super::fmu_common::Fmu::load(stringify!($fmu)));
                }
            )+
        }
    };
}

/// `build/<name>.fmu` of this checkout; panics with the command that
/// produces it when it is missing.
pub fn fmu_path(name: &str) -> PathBuf {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("build")
        .join(format!("{name}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: package the FMUs first with `scripts/package.sh` \
         (or `cargo run --release --bin afsmc -- package`)",
        path.display()
    );
    path
}

/// An FMI 2.0 status as returned by a call (the raw C enum value).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum St {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
    Other(u32),
}

impl From<b::fmi2Status> for St {
    fn from(s: b::fmi2Status) -> St {
        match s {
            b::fmi2Status_fmi2OK => St::Ok,
            b::fmi2Status_fmi2Warning => St::Warning,
            b::fmi2Status_fmi2Discard => St::Discard,
            b::fmi2Status_fmi2Error => St::Error,
            b::fmi2Status_fmi2Fatal => St::Fatal,
            b::fmi2Status_fmi2Pending => St::Pending,
            other => St::Other(other),
        }
    }
}

// ---------------------------------------------------------------- logging

/// One message the FMU passed to the logger callback.
#[derive(Clone, Debug)]
pub struct LogRecord {
    /// The `log` level the `fmi-sys` logger mapped the status to:
    /// Info = fmi2OK, Warn = fmi2Warning, Trace = fmi2Discard,
    /// Error = fmi2Error or fmi2Fatal.
    pub level: log::Level,
    pub message: String,
}

/// A `log::Log` that keeps every record by its target, which `fmi-sys`
/// sets to the instance name the FMU passed back.
pub struct Recorder {
    records: Mutex<HashMap<String, Vec<LogRecord>>>,
}

impl log::Log for Recorder {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        let rec = LogRecord {
            level: record.level(),
            message: record.args().to_string(),
        };
        self.records
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .entry(record.target().to_owned())
            .or_default()
            .push(rec);
    }
    fn flush(&self) {}
}

pub fn recorder() -> &'static Recorder {
    static REC: OnceLock<Recorder> = OnceLock::new();
    static INIT: Once = Once::new();
    let rec = REC.get_or_init(|| Recorder {
        records: Mutex::new(HashMap::new()),
    });
    INIT.call_once(|| {
        // Another logger may already be set in this process; then messages
        // are not recorded and the tests that assert on them fail loudly.
        let _ = log::set_logger(rec);
        log::set_max_level(log::LevelFilter::Trace);
    });
    rec
}

/// Everything logged so far under instance name `name`.
pub fn logs_of(name: &str) -> Vec<LogRecord> {
    recorder()
        .records
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .get(name)
        .cloned()
        .unwrap_or_default()
}

/// A fresh, process-unique instance name.
pub fn unique_name(prefix: &str) -> String {
    static N: AtomicUsize = AtomicUsize::new(0);
    format!("{prefix}#{}", N.fetch_add(1, Ordering::Relaxed))
}

// ------------------------------------------------------------- the import

/// One packaged FMU: unpacked by the `fmi` crate, its library loaded, its
/// model description parsed by fmi-rs (the full variable table) and by the
/// `fmi` crate.
pub struct Fmu {
    pub name: String,
    pub path: PathBuf,
    pub import: Fmi2Import,
    pub xml: String,
    pub md: ModelDescription,
    pub model_identifier: String,
    pub binding: Arc<b::Fmi2Binding>,
}

// SAFETY: the binding holds a loaded library and resolved function
// pointers, immutable after loading; FMI 2.0 functions of different
// instances may be called from different threads (no instance is shared).
unsafe impl Send for Fmu {}
// SAFETY: as above; `&Fmu` only hands out the immutable binding.
unsafe impl Sync for Fmu {}

impl Fmu {
    pub fn load(name: &str) -> Fmu {
        recorder();
        let path = fmu_path(name);
        let import: Fmi2Import = fmi::import::from_path(&path)
            .unwrap_or_else(|e| panic!("the fmi crate cannot import {}: {e}", path.display()));
        let xml = std::fs::read_to_string(import.archive_path().join("modelDescription.xml"))
            .expect("modelDescription.xml in the unpacked archive");
        let md = ModelDescription::from_string(&xml)
            .unwrap_or_else(|e| panic!("fmi-rs cannot parse {name}'s modelDescription.xml: {e:?}"));
        let model_identifier = md
            .coSimulation
            .as_ref()
            .unwrap_or_else(|| panic!("{name} declares no CoSimulation interface"))
            .modelIdentifier
            .clone();
        let binding = import
            .binding(&model_identifier)
            .unwrap_or_else(|e| panic!("cannot load {name}'s library: {e}"));
        Fmu {
            name: name.to_owned(),
            path,
            import,
            xml,
            md,
            model_identifier,
            binding: Arc::new(binding),
        }
    }

    pub fn unpacked_dir(&self) -> &Path {
        self.import.archive_path()
    }

    pub fn resource_uri(&self) -> String {
        self.import.canonical_resource_path_string()
    }

    pub fn var(&self, name: &str) -> &ScalarVariable {
        self.md
            .modelVariables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{} has no variable `{name}`", self.name))
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).valueReference
    }

    pub fn vars(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.md.modelVariables.iter()
    }

    /// Variables of one causality and base type.
    pub fn select(&self, causality: Causality, type_name: &str) -> Vec<&ScalarVariable> {
        self.vars()
            .filter(|v| v.causality == causality && v.variableType.name() == type_name)
            .collect()
    }

    /// A value reference that no variable of any type uses.
    pub fn unknown_vr(&self) -> u32 {
        let max = self.vars().map(|v| v.valueReference).max().unwrap_or(0);
        max + 1000
    }

    /// Default-argument instance: the model description's GUID, the
    /// archive's resource URI, logging on, memory callbacks of libc.
    pub fn instantiate(&self, prefix: &str) -> Slave {
        self.instantiate_with(&Options::new(self, prefix))
            .unwrap_or_else(|| panic!("{}: fmi2Instantiate returned NULL", self.name))
    }

    pub fn instantiate_with(&self, o: &Options) -> Option<Slave> {
        let callbacks = Box::new(b::fmi2CallbackFunctions {
            logger: Some(fmi::fmi2::binding::logger::callback_logger_handler),
            allocateMemory: if o.null_memory_callbacks {
                None
            } else {
                Some(libc::calloc)
            },
            freeMemory: if o.null_memory_callbacks {
                None
            } else {
                Some(libc::free)
            },
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        });
        let name = CString::new(o.name.clone()).expect("instance name without NUL");
        let guid = CString::new(o.guid.clone()).expect("GUID without NUL");
        let res = o
            .resource
            .as_ref()
            .map(|r| CString::new(r.clone()).expect("URI without NUL"));
        // SAFETY: every string is NUL-terminated and outlives the call; the
        // callback struct is boxed and kept alive by the `Slave` as long as
        // the instance lives (the FMU may keep a pointer to it).
        let c = unsafe {
            self.binding.fmi2Instantiate(
                name.as_ptr(),
                o.fmu_type,
                guid.as_ptr(),
                res.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
                &*callbacks,
                0,
                o.logging_on as b::fmi2Boolean,
            )
        };
        if c.is_null() {
            None
        } else {
            Some(Slave {
                binding: Arc::clone(&self.binding),
                c,
                name: o.name.clone(),
                _callbacks: callbacks,
                freed: false,
            })
        }
    }
}

/// Arguments of one `fmi2Instantiate` call.
#[derive(Clone, Debug)]
pub struct Options {
    pub name: String,
    pub fmu_type: b::fmi2Type,
    pub guid: String,
    pub resource: Option<String>,
    pub logging_on: bool,
    pub null_memory_callbacks: bool,
}

impl Options {
    pub fn new(fmu: &Fmu, prefix: &str) -> Options {
        Options {
            name: unique_name(prefix),
            fmu_type: b::fmi2Type_fmi2CoSimulation,
            guid: fmu.md.guid.clone(),
            resource: Some(fmu.resource_uri()),
            logging_on: true,
            null_memory_callbacks: false,
        }
    }
}

// --------------------------------------------------------------- instance

/// One FMU instance driven through the raw C ABI.
pub struct Slave {
    binding: Arc<b::Fmi2Binding>,
    c: b::fmi2Component,
    pub name: String,
    _callbacks: Box<b::fmi2CallbackFunctions>,
    freed: bool,
}

// SAFETY: an FMI 2.0 instance may be used from any thread as long as one
// thread at a time calls it; `Slave` methods take `&mut self` or `&self`
// and a `Slave` is never shared between threads in this suite.
unsafe impl Send for Slave {}

/// An FMU state pointer handed out by `fmi2GetFMUstate`/`fmi2DeSerializeFMUstate`.
#[derive(Clone, Copy, Debug)]
pub struct StatePtr(pub b::fmi2FMUstate);

macro_rules! raw {
    ($self:ident . $f:ident ( $($arg:expr),* )) => {{
        // SAFETY: `c` is a live instance of this binding (freed only in
        // `Drop`/`free`), every pointer argument points to a live buffer of
        // the length passed beside it.
        St::from(unsafe { $self.binding.$f($self.c $(, $arg)*) })
    }};
}

impl Slave {
    pub fn component(&self) -> b::fmi2Component {
        self.c
    }
    pub fn binding(&self) -> &b::Fmi2Binding {
        &self.binding
    }
    pub fn logs(&self) -> Vec<LogRecord> {
        logs_of(&self.name)
    }
    /// All logged messages, one a line, for assertion messages.
    pub fn log_text(&self) -> String {
        self.logs()
            .iter()
            .map(|r| format!("[{}] {}", r.level, r.message))
            .collect::<Vec<_>>()
            .join("\n")
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> St {
        let cs: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).expect("category"))
            .collect();
        let ps: Vec<*const c_char> = cs.iter().map(|c| c.as_ptr()).collect();
        raw!(self.fmi2SetDebugLogging(on as b::fmi2Boolean, ps.len(), ps.as_ptr()))
    }
    pub fn setup_experiment(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> St {
        raw!(self.fmi2SetupExperiment(
            tol.is_some() as b::fmi2Boolean,
            tol.unwrap_or(0.0),
            start,
            stop.is_some() as b::fmi2Boolean,
            stop.unwrap_or(0.0)
        ))
    }
    pub fn enter_init(&mut self) -> St {
        raw!(self.fmi2EnterInitializationMode())
    }
    pub fn exit_init(&mut self) -> St {
        raw!(self.fmi2ExitInitializationMode())
    }
    pub fn terminate(&mut self) -> St {
        raw!(self.fmi2Terminate())
    }
    pub fn reset(&mut self) -> St {
        raw!(self.fmi2Reset())
    }
    pub fn do_step(&mut self, t: f64, h: f64) -> St {
        raw!(self.fmi2DoStep(t, h, 1))
    }
    pub fn cancel_step(&mut self) -> St {
        raw!(self.fmi2CancelStep())
    }

    /// Setup at `t0` (no stop time), enter and exit initialization.
    pub fn init(&mut self, t0: f64) {
        assert_eq!(
            self.setup_experiment(None, t0, None),
            St::Ok,
            "{}",
            self.log_text()
        );
        assert_eq!(self.enter_init(), St::Ok, "{}", self.log_text());
        assert_eq!(self.exit_init(), St::Ok, "{}", self.log_text());
    }

    pub fn get_real(&mut self, vrs: &[u32]) -> (St, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        let s = raw!(self.fmi2GetReal(vrs.as_ptr(), vrs.len(), v.as_mut_ptr()));
        (s, v)
    }
    pub fn set_real(&mut self, vrs: &[u32], v: &[f64]) -> St {
        assert_eq!(vrs.len(), v.len());
        raw!(self.fmi2SetReal(vrs.as_ptr(), vrs.len(), v.as_ptr()))
    }
    pub fn get_integer(&mut self, vrs: &[u32]) -> (St, Vec<i32>) {
        let mut v = vec![i32::MIN; vrs.len()];
        let s = raw!(self.fmi2GetInteger(vrs.as_ptr(), vrs.len(), v.as_mut_ptr()));
        (s, v)
    }
    pub fn set_integer(&mut self, vrs: &[u32], v: &[i32]) -> St {
        assert_eq!(vrs.len(), v.len());
        raw!(self.fmi2SetInteger(vrs.as_ptr(), vrs.len(), v.as_ptr()))
    }
    pub fn get_boolean(&mut self, vrs: &[u32]) -> (St, Vec<i32>) {
        let mut v = vec![-1; vrs.len()];
        let s = raw!(self.fmi2GetBoolean(vrs.as_ptr(), vrs.len(), v.as_mut_ptr()));
        (s, v)
    }
    pub fn set_boolean(&mut self, vrs: &[u32], v: &[i32]) -> St {
        assert_eq!(vrs.len(), v.len());
        raw!(self.fmi2SetBoolean(vrs.as_ptr(), vrs.len(), v.as_ptr()))
    }
    /// Strings are copied out at once (the FMU owns the buffers only until
    /// its next call).
    pub fn get_string(&mut self, vrs: &[u32]) -> (St, Vec<Option<String>>) {
        let mut v: Vec<b::fmi2String> = vec![std::ptr::null(); vrs.len()];
        let s = raw!(self.fmi2GetString(vrs.as_ptr(), vrs.len(), v.as_mut_ptr()));
        let out = v
            .iter()
            .map(|p| {
                // SAFETY: a non-NULL pointer the FMU returned is a
                // NUL-terminated string valid until its next call.
                (!p.is_null()).then(|| unsafe { CStr::from_ptr(*p) }.to_string_lossy().into_owned())
            })
            .collect();
        (s, out)
    }
    pub fn set_string(&mut self, vrs: &[u32], v: &[&str]) -> St {
        let cs: Vec<CString> = v
            .iter()
            .map(|s| CString::new(*s).expect("string"))
            .collect();
        let ps: Vec<b::fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        raw!(self.fmi2SetString(vrs.as_ptr(), vrs.len(), ps.as_ptr()))
    }

    pub fn get_fmu_state(&mut self) -> (St, StatePtr) {
        let mut p: b::fmi2FMUstate = std::ptr::null_mut();
        let s = raw!(self.fmi2GetFMUstate(&mut p));
        (s, StatePtr(p))
    }
    pub fn set_fmu_state(&mut self, p: StatePtr) -> St {
        raw!(self.fmi2SetFMUstate(p.0))
    }
    pub fn free_fmu_state(&mut self, p: &mut StatePtr) -> St {
        raw!(self.fmi2FreeFMUstate(&mut p.0))
    }
    pub fn serialized_size(&mut self, p: StatePtr) -> (St, usize) {
        let mut n = 0usize;
        let s = raw!(self.fmi2SerializedFMUstateSize(p.0, &mut n));
        (s, n)
    }
    pub fn serialize(&mut self, p: StatePtr) -> (St, Vec<u8>) {
        let (s, n) = self.serialized_size(p);
        if s != St::Ok {
            return (s, Vec::new());
        }
        let mut buf = vec![0u8; n];
        let s = raw!(self.fmi2SerializeFMUstate(p.0, buf.as_mut_ptr() as *mut b::fmi2Byte, n));
        (s, buf)
    }
    pub fn deserialize(&mut self, bytes: &[u8]) -> (St, StatePtr) {
        let mut p: b::fmi2FMUstate = std::ptr::null_mut();
        let s = raw!(self.fmi2DeSerializeFMUstate(
            bytes.as_ptr() as *const b::fmi2Byte,
            bytes.len(),
            &mut p
        ));
        (s, StatePtr(p))
    }

    pub fn get_directional_derivative(&mut self, unknown: &[u32], known: &[u32]) -> St {
        let dk = vec![1.0; known.len()];
        let mut du = vec![0.0; unknown.len()];
        raw!(self.fmi2GetDirectionalDerivative(
            unknown.as_ptr(),
            unknown.len(),
            known.as_ptr(),
            known.len(),
            dk.as_ptr(),
            du.as_mut_ptr()
        ))
    }
    pub fn set_real_input_derivatives(&mut self, vrs: &[u32]) -> St {
        let order = vec![1; vrs.len()];
        let v = vec![0.0; vrs.len()];
        raw!(self.fmi2SetRealInputDerivatives(vrs.as_ptr(), vrs.len(), order.as_ptr(), v.as_ptr()))
    }
    pub fn get_real_output_derivatives(&mut self, vrs: &[u32]) -> St {
        let order = vec![1; vrs.len()];
        let mut v = vec![0.0; vrs.len()];
        raw!(self.fmi2GetRealOutputDerivatives(
            vrs.as_ptr(),
            vrs.len(),
            order.as_ptr(),
            v.as_mut_ptr()
        ))
    }

    pub fn get_status(&mut self, kind: b::fmi2StatusKind) -> (St, St) {
        let mut v: b::fmi2Status = b::fmi2Status_fmi2Fatal;
        let s = raw!(self.fmi2GetStatus(kind, &mut v));
        (s, St::from(v))
    }
    pub fn get_real_status(&mut self, kind: b::fmi2StatusKind) -> (St, f64) {
        let mut v = f64::NAN;
        let s = raw!(self.fmi2GetRealStatus(kind, &mut v));
        (s, v)
    }
    pub fn get_integer_status(&mut self, kind: b::fmi2StatusKind) -> (St, i32) {
        let mut v = i32::MIN;
        let s = raw!(self.fmi2GetIntegerStatus(kind, &mut v));
        (s, v)
    }
    pub fn get_boolean_status(&mut self, kind: b::fmi2StatusKind) -> (St, i32) {
        let mut v = -1;
        let s = raw!(self.fmi2GetBooleanStatus(kind, &mut v));
        (s, v)
    }
    pub fn get_string_status(&mut self, kind: b::fmi2StatusKind) -> St {
        let mut v: b::fmi2String = std::ptr::null();
        raw!(self.fmi2GetStringStatus(kind, &mut v))
    }

    /// `fmi2FreeInstance`; later calls of this `Slave` are a test bug.
    pub fn free(mut self) {
        self.free_now();
    }
    fn free_now(&mut self) {
        if !self.freed {
            self.freed = true;
            // SAFETY: `c` is live and freed exactly once.
            unsafe { self.binding.fmi2FreeInstance(self.c) };
        }
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        self.free_now();
    }
}

/// Value and start of a Real/Integer variable's attributes as numbers.
pub fn real_attrs(v: &ScalarVariable) -> (Option<f64>, Option<f64>, Option<f64>) {
    let p = |s: &Option<String>| s.as_ref().map(|x| x.trim().parse::<f64>().expect("number"));
    match &v.variableType {
        VariableType::Real {
            min, max, start, ..
        } => (p(min), p(max), p(start)),
        VariableType::Integer {
            min, max, start, ..
        } => (p(min), p(max), p(start)),
        _ => (None, None, None),
    }
}

// --------------------------------------------------------------- scenario

/// A deterministic input signal for any of the FMUs: the plant's voltages
/// `u[i]` follow phase-shifted sines of 3 V (so the arm moves), every other
/// Real input holds its start value.
pub struct Scenario {
    pub inputs: Vec<u32>,
    starts: Vec<f64>,
    sine: Vec<Option<usize>>,
    pub outputs: Vec<u32>,
}

impl Scenario {
    pub fn new(fmu: &Fmu) -> Scenario {
        let ins = fmu.select(Causality::Input, "Real");
        let sine = ins
            .iter()
            .map(|v| {
                (fmu.name == "ArmPlant")
                    .then(|| ["u[1]", "u[2]", "u[3]"].iter().position(|n| *n == v.name))
                    .flatten()
            })
            .collect();
        Scenario {
            inputs: ins.iter().map(|v| v.valueReference).collect(),
            starts: ins.iter().map(|v| real_attrs(v).2.unwrap_or(0.0)).collect(),
            sine,
            outputs: fmu
                .select(Causality::Output, "Real")
                .iter()
                .map(|v| v.valueReference)
                .collect(),
        }
    }

    pub fn input_values(&self, t: f64) -> Vec<f64> {
        self.starts
            .iter()
            .zip(&self.sine)
            .map(|(s, k)| match k {
                Some(i) => 3.0 * (std::f64::consts::PI * t + *i as f64).sin(),
                None => *s,
            })
            .collect()
    }

    /// Sets the inputs of time `t` (initialization mode or a communication
    /// point), asserting fmi2OK.
    pub fn apply(&self, s: &mut Slave, t: f64) {
        let v = self.input_values(t);
        assert_eq!(
            s.set_real(&self.inputs, &v),
            St::Ok,
            "set inputs: {}",
            s.log_text()
        );
    }

    pub fn read(&self, s: &mut Slave) -> Vec<f64> {
        let (st, v) = s.get_real(&self.outputs);
        assert_eq!(st, St::Ok, "get outputs: {}", s.log_text());
        v
    }

    /// `n` steps of `h` from `t0` on an initialized instance; returns the
    /// outputs after each step (bit patterns compared by callers).
    pub fn run_from(&self, s: &mut Slave, t0: f64, h: f64, n: usize) -> Vec<Vec<f64>> {
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            let t = t0 + k as f64 * h;
            self.apply(s, t);
            assert_eq!(
                s.do_step(t, h),
                St::Ok,
                "doStep at t = {t}: {}",
                s.log_text()
            );
            out.push(self.read(s));
        }
        out
    }

    /// Setup, initialization with the inputs of t = 0, then `n` steps of `h`.
    pub fn run(&self, s: &mut Slave, h: f64, n: usize) -> Vec<Vec<f64>> {
        assert_eq!(
            s.setup_experiment(None, 0.0, None),
            St::Ok,
            "{}",
            s.log_text()
        );
        assert_eq!(s.enter_init(), St::Ok, "{}", s.log_text());
        self.apply(s, 0.0);
        assert_eq!(s.exit_init(), St::Ok, "{}", s.log_text());
        self.run_from(s, 0.0, h, n)
    }
}

/// Bit-exact comparison of two output histories.
pub fn assert_bit_identical(a: &[Vec<f64>], b: &[Vec<f64>], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths differ");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        let xb: Vec<u64> = x.iter().map(|v| v.to_bits()).collect();
        let yb: Vec<u64> = y.iter().map(|v| v.to_bits()).collect();
        assert_eq!(xb, yb, "{what}: step {k} differs: {x:?} vs {y:?}");
    }
}
