//! Shared helpers of the FMI 3.0 conformance suite (`tests/fmu3_*.rs`),
//! the FMI 3.0 twin of `tests/fmu_common`.
//!
//! The suite loads the *packaged* archives `build/fmi3/<Name>.fmu` as a
//! master does: the `fmi` crate (0.8, feature "fmi3") unpacks the archive
//! and loads `binaries/x86_64-linux/<modelIdentifier>.so` through its
//! bindgen binding of the standard's `fmi3Functions.h` (fmi-sys 0.6). The
//! calls go through that raw binding, not the crate's `InstanceCS`, so that
//! the suite can make the calls a good master never makes (wrong state, bad
//! arguments, NULL arrays, wrong nValues) and see each raw `fmi3Status`.
//! The variable table is read from the archive's `modelDescription.xml`
//! with roxmltree (every FMI 3.0 attribute the tests need: type, value
//! reference, causality, variability, start, min, max, dimension).
//!
//! Logging: FMI 3.0's `fmi3LogMessageCallback` is not variadic, so the
//! logger is a Rust function here. Its `instanceEnvironment` is the
//! instance's own [`Log`], so every message is kept with the instance that
//! sent it (the `fmi` crate's own logger drops the environment).
#![allow(dead_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

pub use fmi::fmi3::binding as b;
use fmi::fmi3::import::Fmi3Import;
use fmi::traits::FmiImport;

/// The FMUs of the project, by model name: the one list
/// (`afsmc_fmus::for_each_fmu!`).
pub const FMUS: &[&str] = afsmc::fmus::NAMES;

/// `afsmc::fmus::for_each_fmu!(per_fmu3, check)` writes the tests
/// `check::ArmPlant`, ...: `check(&Fmu3::load(..))` for every FMU.
#[macro_export]
macro_rules! per_fmu3 {
    ($check:ident; $($fmu:ident),+) => {
        mod $check {
            $(
                #[test]
                #[allow(non_snake_case)]
                fn $fmu() {
                    super::$check(&super::fmu3_common::Fmu3::load(stringify!($fmu)));
                }
            )+
        }
    };
}

/// The folder of the FMI 3.0 archives: `build/fmi3` of this checkout, or
/// `$AFSMC_FMU3_DIR` (how a deliberately broken build is run through the
/// suite, docs/conformance.md).
pub fn fmu3_dir() -> PathBuf {
    match std::env::var_os("AFSMC_FMU3_DIR") {
        Some(d) => PathBuf::from(d),
        None => Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("build")
            .join("fmi3"),
    }
}

/// `build/fmi3/<name>.fmu` of this checkout (see [`fmu3_dir`]); panics
/// with the command that produces it when it is missing.
pub fn fmu3_path(name: &str) -> PathBuf {
    let path = fmu3_dir().join(format!("{name}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: package the FMUs first with `scripts/package.sh` \
         (or `cargo run --release --bin afsmc -- package`)",
        path.display()
    );
    path
}

/// An FMI 3.0 status as returned by a call (the raw C enum value).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum St {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Other(u32),
}

impl From<b::fmi3Status> for St {
    fn from(s: b::fmi3Status) -> St {
        match s {
            b::fmi3Status_fmi3OK => St::Ok,
            b::fmi3Status_fmi3Warning => St::Warning,
            b::fmi3Status_fmi3Discard => St::Discard,
            b::fmi3Status_fmi3Error => St::Error,
            b::fmi3Status_fmi3Fatal => St::Fatal,
            other => St::Other(other),
        }
    }
}

// ---------------------------------------------------------------- logging

/// One message the FMU passed to the logger callback.
#[derive(Clone, Debug)]
pub struct LogRecord {
    pub status: St,
    pub category: String,
    pub message: String,
}

/// The messages of one instance (its `instanceEnvironment`).
#[derive(Default)]
pub struct Log {
    records: Mutex<Vec<LogRecord>>,
}

/// The `fmi3LogMessageCallback` of every instance of the suite.
///
/// # Safety
/// `env` is the `Log` the instance was created with (kept alive by its
/// `Slave3`), `category` and `message` are NULL or NUL-terminated.
pub unsafe extern "C" fn log_message(
    env: b::fmi3InstanceEnvironment,
    status: b::fmi3Status,
    category: b::fmi3String,
    message: b::fmi3String,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            "<NULL>".to_owned()
        } else {
            // SAFETY: a non-NULL string of the FMU is NUL-terminated
            // (the callback's contract).
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    if env.is_null() {
        eprintln!("fmu3 log without instance environment: {}", text(message));
        return;
    }
    // SAFETY: the environment is the `Log` of a live `Slave3`.
    let log = unsafe { &*(env as *const Log) };
    log.records
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(LogRecord {
            status: St::from(status),
            category: text(category),
            message: text(message),
        });
}

/// A fresh, process-unique instance name.
pub fn unique_name(prefix: &str) -> String {
    static N: AtomicUsize = AtomicUsize::new(0);
    format!("{prefix}#{}", N.fetch_add(1, Ordering::Relaxed))
}

// ------------------------------------------------------ model description

/// One FMI 3.0 variable of the model description.
#[derive(Clone, Debug)]
pub struct Var {
    /// Element name: `Float64`, `Int32`, ...
    pub ty: String,
    pub name: String,
    pub vr: u32,
    pub causality: String,
    pub variability: String,
    pub initial: Option<String>,
    pub description: String,
    /// Start values in element order (empty when none is declared).
    pub start: Vec<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// Number of elements: the product of the `<Dimension start>`s, 1 for
    /// a scalar.
    pub len: usize,
}

impl Var {
    pub fn is_f64(&self) -> bool {
        self.ty == "Float64"
    }
    pub fn is_i32(&self) -> bool {
        self.ty == "Int32"
    }
}

pub fn parse_vars(xml: &str) -> Vec<Var> {
    let doc = roxmltree::Document::parse(xml).expect("modelDescription.xml parses");
    let mv = doc
        .root_element()
        .children()
        .find(|n| n.has_tag_name("ModelVariables"))
        .expect("<ModelVariables>");
    let num = |s: Option<&str>| s.map(|x| x.trim().parse::<f64>().expect("number"));
    mv.children()
        .filter(|n| n.is_element())
        .map(|n| {
            let len = n
                .children()
                .filter(|d| d.has_tag_name("Dimension"))
                .map(|d| {
                    d.attribute("start")
                        .expect("a fixed Dimension")
                        .parse::<usize>()
                        .expect("dimension")
                })
                .product();
            Var {
                ty: n.tag_name().name().to_owned(),
                name: n.attribute("name").expect("name").to_owned(),
                vr: n
                    .attribute("valueReference")
                    .expect("valueReference")
                    .parse()
                    .expect("vr"),
                causality: n.attribute("causality").unwrap_or("local").to_owned(),
                variability: n
                    .attribute("variability")
                    .unwrap_or("continuous")
                    .to_owned(),
                initial: n.attribute("initial").map(str::to_owned),
                description: n.attribute("description").unwrap_or("").to_owned(),
                start: n
                    .attribute("start")
                    .map(|s| {
                        s.split_whitespace()
                            .map(|x| x.parse::<f64>().expect("start"))
                            .collect()
                    })
                    .unwrap_or_default(),
                min: num(n.attribute("min")),
                max: num(n.attribute("max")),
                len,
            }
        })
        .collect()
}

// ------------------------------------------------------------- the import

/// The `fmi` crate's FMI 3.0 import of the archive at `path`: unpacked as
/// `fmi::import::from_path` does, and the model description handed to
/// `Fmi3Import::new` as the crate's schema can read it.
///
/// fmi-schema 0.8.0 (the crate's XML schema) refuses unknown attributes and
/// does not know several the FMI 3.0 schema has: `unit`, `displayUnit`,
/// `nominal` of a `<Float64>` (it has them only on type definitions) and
/// `A`, `K` of `<BaseUnit>` (spelt `a`, `k`, `fmi3/unit.rs`), so it rejects
/// these valid descriptions ("unknown field \"unit\" in element
/// \"FmiFloat64\""). The crate's copy gets each attribute it names in such
/// an error removed, one error at a time (nothing else is touched, and any
/// other error fails the load); the archive, and the XML the tests read
/// (`Fmu3::xml`, `Fmu3::vars`), stay as packaged. What was removed is
/// returned beside the import.
pub fn import(path: &Path) -> (Fmi3Import, Vec<String>) {
    use fmi::schema::traits::FmiModelDescription;
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut zip = zip::ZipArchive::new(file).expect("a zip archive");
    let dir = tempfile::Builder::new()
        .prefix("fmu3-")
        .tempdir()
        .expect("temporary directory");
    zip.extract(dir.path()).expect("unpack the archive");
    let mut xml = std::fs::read_to_string(dir.path().join("modelDescription.xml"))
        .expect("modelDescription.xml in the archive");
    let mut removed = Vec::new();
    for _ in 0..32 {
        let e = match fmi::fmi3::schema::Fmi3ModelDescription::deserialize(&xml) {
            Ok(_) => {
                let import = <Fmi3Import as FmiImport>::new(dir, &xml).unwrap_or_else(|e| {
                    panic!("the fmi crate cannot import {}: {e}", path.display())
                });
                return (import, removed);
            }
            Err(e) => e.to_string(),
        };
        let field = |s: &str| -> Option<(String, String)> {
            let rest = s.split("unknown field \"").nth(1)?;
            let (attr, rest) = rest.split_once('"')?;
            let elem = rest.split("in element \"").nth(1)?.split('"').next()?;
            Some((attr.to_owned(), elem.trim_start_matches("Fmi").to_owned()))
        };
        let (attr, elem) = field(&e)
            .unwrap_or_else(|| panic!("the fmi crate cannot read {}: {e}", path.display()));
        let doc = roxmltree::Document::parse(&xml).expect("XML");
        let ranges: Vec<std::ops::Range<usize>> = doc
            .descendants()
            .filter(|n| n.has_tag_name(elem.as_str()))
            .filter_map(|n| n.attributes().find(|a| a.name() == attr).map(|a| a.range()))
            .collect();
        assert!(!ranges.is_empty(), "{e}: no such attribute in the XML");
        let mut out = String::with_capacity(xml.len());
        let mut at = 0;
        for r in ranges {
            out.push_str(&xml[at..r.start]);
            at = r.end;
        }
        out.push_str(&xml[at..]);
        removed.push(format!("{elem}@{attr}"));
        xml = out;
    }
    panic!("{}: the fmi crate's schema keeps refusing", path.display());
}

/// One packaged FMI 3.0 FMU: unpacked by the `fmi` crate, its library
/// loaded, its variables read.
pub struct Fmu3 {
    pub name: String,
    pub path: PathBuf,
    pub import: Fmi3Import,
    pub xml: String,
    pub token: String,
    pub model_identifier: String,
    pub vars: Vec<Var>,
    pub binding: Arc<b::Fmi3Binding>,
}

// SAFETY: the binding holds a loaded library and resolved function
// pointers, immutable after loading; FMI 3.0 functions of different
// instances may be called from different threads.
unsafe impl Send for Fmu3 {}
// SAFETY: as above; `&Fmu3` only hands out the immutable binding.
unsafe impl Sync for Fmu3 {}

impl Fmu3 {
    pub fn load(name: &str) -> Fmu3 {
        let path = fmu3_path(name);
        let (import, _) = import(&path);
        let xml = std::fs::read_to_string(import.archive_path().join("modelDescription.xml"))
            .expect("modelDescription.xml in the unpacked archive");
        let doc = roxmltree::Document::parse(&xml).expect("XML");
        let root = doc.root_element();
        assert_eq!(root.attribute("fmiVersion"), Some("3.0"), "{name}");
        let token = root
            .attribute("instantiationToken")
            .expect("instantiationToken")
            .to_owned();
        let model_identifier = root
            .children()
            .find(|n| n.has_tag_name("CoSimulation"))
            .unwrap_or_else(|| panic!("{name} declares no CoSimulation interface"))
            .attribute("modelIdentifier")
            .expect("modelIdentifier")
            .to_owned();
        let vars = parse_vars(&xml);
        let binding = import
            .binding(&model_identifier)
            .unwrap_or_else(|e| panic!("cannot load {name}'s library: {e}"));
        Fmu3 {
            name: name.to_owned(),
            path,
            import,
            xml,
            token,
            model_identifier,
            vars,
            binding: Arc::new(binding),
        }
    }

    pub fn unpacked_dir(&self) -> &Path {
        self.import.archive_path()
    }

    /// FMI 3.0's resourcePath: an absolute path with a trailing separator.
    pub fn resource_path(&self) -> String {
        let mut s = self.import.canonical_resource_path_string();
        if !s.ends_with('/') {
            s.push('/');
        }
        s
    }

    pub fn var(&self, name: &str) -> &Var {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{} has no variable `{name}`", self.name))
    }

    pub fn var_of(&self, vr: u32) -> &Var {
        self.vars
            .iter()
            .find(|v| v.vr == vr)
            .unwrap_or_else(|| panic!("{} has no value reference {vr}", self.name))
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).vr
    }

    /// Variables of one causality and element type.
    pub fn select(&self, causality: &str, ty: &str) -> Vec<&Var> {
        self.vars
            .iter()
            .filter(|v| v.causality == causality && v.ty == ty)
            .collect()
    }

    /// Total number of values of `vrs` (each vr names a whole array).
    pub fn n_values(&self, vrs: &[u32]) -> usize {
        vrs.iter().map(|&vr| self.var_of(vr).len).sum()
    }

    /// A value reference that no variable uses.
    pub fn unknown_vr(&self) -> u32 {
        self.vars.iter().map(|v| v.vr).max().unwrap_or(0) + 1000
    }

    /// Default-argument instance: the token of the model description, the
    /// archive's resource path, logging on.
    pub fn instantiate(&self, prefix: &str) -> Slave3 {
        self.instantiate_with(&Options::new(self, prefix))
            .unwrap_or_else(|| panic!("{}: fmi3InstantiateCoSimulation returned NULL", self.name))
    }

    pub fn instantiate_with(&self, o: &Options) -> Option<Slave3> {
        self.instantiate_logged(o).0
    }

    /// A Model Exchange instance (`fmi3InstantiateModelExchange`), for an
    /// FMU that declares `<ModelExchange>`.
    pub fn instantiate_me_with(&self, o: &Options) -> Option<Slave3> {
        let log = Box::new(Log::default());
        let name = CString::new(o.name.clone()).expect("instance name without NUL");
        let token = CString::new(o.token.clone()).expect("token without NUL");
        let res = o
            .resource
            .as_ref()
            .map(|r| CString::new(r.clone()).expect("path without NUL"));
        // SAFETY: as in `instantiate_logged`.
        let c = unsafe {
            self.binding.fmi3InstantiateModelExchange(
                name.as_ptr(),
                token.as_ptr(),
                res.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
                false,
                o.logging_on,
                &*log as *const Log as *mut c_void,
                if o.null_logger {
                    None
                } else {
                    Some(log_message)
                },
            )
        };
        (!c.is_null()).then(|| Slave3 {
            binding: Arc::clone(&self.binding),
            c,
            name: o.name.clone(),
            log,
            freed: false,
        })
    }

    /// `instantiate_with`, and what the FMU logged when it refused.
    pub fn instantiate_logged(&self, o: &Options) -> (Option<Slave3>, Vec<LogRecord>) {
        let log = Box::new(Log::default());
        let name = CString::new(o.name.clone()).expect("instance name without NUL");
        let token = CString::new(o.token.clone()).expect("token without NUL");
        let res = o
            .resource
            .as_ref()
            .map(|r| CString::new(r.clone()).expect("path without NUL"));
        // SAFETY: every string is NUL-terminated and outlives the call; the
        // environment is the boxed `Log`, kept alive by the `Slave3` as long
        // as the instance lives.
        let c = unsafe {
            self.binding.fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                res.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
                false,
                o.logging_on,
                o.event_mode_used,
                false,
                std::ptr::null(),
                0,
                &*log as *const Log as *mut c_void,
                if o.null_logger {
                    None
                } else {
                    Some(log_message)
                },
                None,
            )
        };
        if c.is_null() {
            let records = log
                .records
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .clone();
            (None, records)
        } else {
            let s = Slave3 {
                binding: Arc::clone(&self.binding),
                c,
                name: o.name.clone(),
                log,
                freed: false,
            };
            (Some(s), Vec::new())
        }
    }
}

/// Arguments of one `fmi3InstantiateCoSimulation` call.
#[derive(Clone, Debug)]
pub struct Options {
    pub name: String,
    pub token: String,
    pub resource: Option<String>,
    pub logging_on: bool,
    pub event_mode_used: bool,
    pub null_logger: bool,
}

impl Options {
    pub fn new(fmu: &Fmu3, prefix: &str) -> Options {
        Options {
            name: unique_name(prefix),
            token: fmu.token.clone(),
            resource: Some(fmu.resource_path()),
            logging_on: true,
            event_mode_used: false,
            null_logger: false,
        }
    }
}

// --------------------------------------------------------------- instance

/// One FMI 3.0 instance driven through the raw C ABI.
pub struct Slave3 {
    binding: Arc<b::Fmi3Binding>,
    c: b::fmi3Instance,
    pub name: String,
    log: Box<Log>,
    freed: bool,
}

// SAFETY: an FMI 3.0 instance may be used from any thread as long as one
// thread at a time calls it; a `Slave3` is never shared between threads.
unsafe impl Send for Slave3 {}

/// An FMU state pointer handed out by `fmi3GetFMUState`/`fmi3DeserializeFMUState`.
#[derive(Clone, Copy, Debug)]
pub struct StatePtr(pub b::fmi3FMUState);

/// What `fmi3DoStep` returns besides its status.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOut {
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

macro_rules! raw {
    ($self:ident . $f:ident ( $($arg:expr),* )) => {{
        // SAFETY: `c` is a live instance of this binding (freed only in
        // `Drop`/`free`); every pointer argument points to a live buffer
        // of the length passed beside it (or is a deliberate NULL the
        // caller documents).
        St::from(unsafe { $self.binding.$f($self.c $(, $arg)*) })
    }};
}

macro_rules! typed_get_set {
    ($($get:ident $set:ident $fget:ident $fset:ident $t:ty = $init:expr;)*) => {
        impl Slave3 {
            $(
                pub fn $get(&mut self, vrs: &[u32], n: usize) -> (St, Vec<$t>) {
                    let mut v: Vec<$t> = vec![$init; n];
                    let s = raw!(self.$fget(vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n));
                    (s, v)
                }
                pub fn $set(&mut self, vrs: &[u32], v: &[$t]) -> St {
                    raw!(self.$fset(vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()))
                }
            )*
        }
    };
}

typed_get_set! {
    get_f32 set_f32 fmi3GetFloat32 fmi3SetFloat32 f32 = f32::NAN;
    get_i8 set_i8 fmi3GetInt8 fmi3SetInt8 i8 = i8::MIN;
    get_u8 set_u8 fmi3GetUInt8 fmi3SetUInt8 u8 = u8::MAX;
    get_i16 set_i16 fmi3GetInt16 fmi3SetInt16 i16 = i16::MIN;
    get_u16 set_u16 fmi3GetUInt16 fmi3SetUInt16 u16 = u16::MAX;
    get_i32 set_i32 fmi3GetInt32 fmi3SetInt32 i32 = i32::MIN;
    get_u32 set_u32 fmi3GetUInt32 fmi3SetUInt32 u32 = u32::MAX;
    get_i64 set_i64 fmi3GetInt64 fmi3SetInt64 i64 = i64::MIN;
    get_u64 set_u64 fmi3GetUInt64 fmi3SetUInt64 u64 = u64::MAX;
    get_bool set_bool fmi3GetBoolean fmi3SetBoolean bool = false;
}

impl Slave3 {
    pub fn instance(&self) -> b::fmi3Instance {
        self.c
    }
    pub fn binding(&self) -> &b::Fmi3Binding {
        &self.binding
    }
    pub fn logs(&self) -> Vec<LogRecord> {
        self.log
            .records
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }
    /// All logged messages, one a line, for assertion messages.
    pub fn log_text(&self) -> String {
        self.logs()
            .iter()
            .map(|r| format!("[{:?} {}] {}", r.status, r.category, r.message))
            .collect::<Vec<_>>()
            .join("\n")
    }
    /// Messages logged since the first `from` ones.
    pub fn logs_since(&self, from: usize) -> Vec<LogRecord> {
        self.logs().into_iter().skip(from).collect()
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> St {
        let cs: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).expect("category"))
            .collect();
        let ps: Vec<*const c_char> = cs.iter().map(|c| c.as_ptr()).collect();
        let ptr = if ps.is_empty() {
            std::ptr::null()
        } else {
            ps.as_ptr()
        };
        raw!(self.fmi3SetDebugLogging(on, ps.len(), ptr))
    }
    pub fn enter_init(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> St {
        raw!(self.fmi3EnterInitializationMode(
            tol.is_some(),
            tol.unwrap_or(0.0),
            start,
            stop.is_some(),
            stop.unwrap_or(0.0)
        ))
    }
    pub fn exit_init(&mut self) -> St {
        raw!(self.fmi3ExitInitializationMode())
    }
    pub fn enter_event_mode(&mut self) -> St {
        raw!(self.fmi3EnterEventMode())
    }
    pub fn enter_step_mode(&mut self) -> St {
        raw!(self.fmi3EnterStepMode())
    }
    pub fn enter_configuration_mode(&mut self) -> St {
        raw!(self.fmi3EnterConfigurationMode())
    }
    pub fn exit_configuration_mode(&mut self) -> St {
        raw!(self.fmi3ExitConfigurationMode())
    }
    pub fn evaluate_discrete_states(&mut self) -> St {
        raw!(self.fmi3EvaluateDiscreteStates())
    }
    pub fn update_discrete_states(&mut self) -> St {
        let (mut a, mut bb, mut c, mut d, mut e, mut f) = (false, false, false, false, false, 0.0);
        raw!(self.fmi3UpdateDiscreteStates(&mut a, &mut bb, &mut c, &mut d, &mut e, &mut f))
    }
    pub fn terminate(&mut self) -> St {
        raw!(self.fmi3Terminate())
    }
    pub fn reset(&mut self) -> St {
        raw!(self.fmi3Reset())
    }
    pub fn do_step_out(&mut self, t: f64, h: f64) -> (St, StepOut) {
        let mut o = StepOut {
            event_handling_needed: true,
            terminate_simulation: true,
            early_return: true,
            last_successful_time: f64::NAN,
        };
        let s = raw!(self.fmi3DoStep(
            t,
            h,
            true,
            &mut o.event_handling_needed,
            &mut o.terminate_simulation,
            &mut o.early_return,
            &mut o.last_successful_time
        ));
        (s, o)
    }
    pub fn do_step(&mut self, t: f64, h: f64) -> St {
        self.do_step_out(t, h).0
    }
    pub fn get_output_derivatives(&mut self, vrs: &[u32], n: usize) -> St {
        let orders = vec![1i32; vrs.len()];
        let mut v = vec![0.0; n];
        raw!(self.fmi3GetOutputDerivatives(
            vrs.as_ptr(),
            vrs.len(),
            orders.as_ptr(),
            v.as_mut_ptr(),
            n
        ))
    }
    pub fn get_directional_derivative(&mut self, unknown: &[u32], known: &[u32], n: usize) -> St {
        let seed = vec![1.0; n];
        let mut sens = vec![0.0; n];
        raw!(self.fmi3GetDirectionalDerivative(
            unknown.as_ptr(),
            unknown.len(),
            known.as_ptr(),
            known.len(),
            seed.as_ptr(),
            n,
            sens.as_mut_ptr(),
            n
        ))
    }
    pub fn get_adjoint_derivative(&mut self, unknown: &[u32], known: &[u32], n: usize) -> St {
        let seed = vec![1.0; n];
        let mut sens = vec![0.0; n];
        raw!(self.fmi3GetAdjointDerivative(
            unknown.as_ptr(),
            unknown.len(),
            known.as_ptr(),
            known.len(),
            seed.as_ptr(),
            n,
            sens.as_mut_ptr(),
            n
        ))
    }

    pub fn get_f64(&mut self, vrs: &[u32], n: usize) -> (St, Vec<f64>) {
        let mut v = vec![f64::NAN; n];
        let s = raw!(self.fmi3GetFloat64(vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n));
        (s, v)
    }
    pub fn set_f64(&mut self, vrs: &[u32], v: &[f64]) -> St {
        raw!(self.fmi3SetFloat64(vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()))
    }
    /// Strings are copied out at once (the FMU owns the buffers only until
    /// its next call).
    pub fn get_string(&mut self, vrs: &[u32], n: usize) -> (St, Vec<Option<String>>) {
        let mut v: Vec<b::fmi3String> = vec![std::ptr::null(); n];
        let s = raw!(self.fmi3GetString(vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n));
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
        let ps: Vec<b::fmi3String> = cs.iter().map(|c| c.as_ptr()).collect();
        raw!(self.fmi3SetString(vrs.as_ptr(), vrs.len(), ps.as_ptr(), ps.len()))
    }
    pub fn get_binary(&mut self, vrs: &[u32], n: usize) -> St {
        let mut sizes = vec![0usize; n];
        let mut v: Vec<b::fmi3Binary> = vec![std::ptr::null(); n];
        raw!(self.fmi3GetBinary(
            vrs.as_ptr(),
            vrs.len(),
            sizes.as_mut_ptr(),
            v.as_mut_ptr(),
            n
        ))
    }
    pub fn set_binary(&mut self, vrs: &[u32], v: &[&[u8]]) -> St {
        let sizes: Vec<usize> = v.iter().map(|x| x.len()).collect();
        let ps: Vec<b::fmi3Binary> = v.iter().map(|x| x.as_ptr()).collect();
        raw!(self.fmi3SetBinary(
            vrs.as_ptr(),
            vrs.len(),
            sizes.as_ptr(),
            ps.as_ptr(),
            ps.len()
        ))
    }

    pub fn get_fmu_state(&mut self) -> (St, StatePtr) {
        let mut p: b::fmi3FMUState = std::ptr::null_mut();
        let s = raw!(self.fmi3GetFMUState(&mut p));
        (s, StatePtr(p))
    }
    pub fn set_fmu_state(&mut self, p: StatePtr) -> St {
        raw!(self.fmi3SetFMUState(p.0))
    }
    pub fn free_fmu_state(&mut self, p: &mut StatePtr) -> St {
        raw!(self.fmi3FreeFMUState(&mut p.0))
    }
    pub fn serialized_size(&mut self, p: StatePtr) -> (St, usize) {
        let mut n = 0usize;
        let s = raw!(self.fmi3SerializedFMUStateSize(p.0, &mut n));
        (s, n)
    }
    pub fn serialize(&mut self, p: StatePtr) -> (St, Vec<u8>) {
        let (s, n) = self.serialized_size(p);
        if s != St::Ok {
            return (s, Vec::new());
        }
        let mut buf = vec![0u8; n];
        let s = raw!(self.fmi3SerializeFMUState(p.0, buf.as_mut_ptr(), n));
        (s, buf)
    }
    pub fn deserialize(&mut self, bytes: &[u8]) -> (St, StatePtr) {
        let mut p: b::fmi3FMUState = std::ptr::null_mut();
        let s = raw!(self.fmi3DeserializeFMUState(bytes.as_ptr(), bytes.len(), &mut p));
        (s, StatePtr(p))
    }

    /// Enter and exit initialization at `t0` (no tolerance, no stop time).
    pub fn init(&mut self, t0: f64) {
        assert_eq!(
            self.enter_init(None, t0, None),
            St::Ok,
            "{}",
            self.log_text()
        );
        assert_eq!(self.exit_init(), St::Ok, "{}", self.log_text());
    }

    /// `fmi3FreeInstance`; later calls of this `Slave3` are a test bug.
    pub fn free(mut self) {
        self.free_now();
    }
    fn free_now(&mut self) {
        if !self.freed {
            self.freed = true;
            // SAFETY: `c` is live and freed exactly once.
            unsafe { self.binding.fmi3FreeInstance(self.c) };
        }
    }
}

impl Drop for Slave3 {
    fn drop(&mut self) {
        self.free_now();
    }
}

// --------------------------------------------------------------- scenario

/// A deterministic input signal for any of the FMUs, the FMI 2.0 suite's
/// (`fmu_common::Scenario`) in FMI 3.0 layout: the plant's voltages `u`
/// follow phase-shifted sines of 3 V (so the arm moves), every other
/// Float64 input holds its start values.
pub struct Scenario3 {
    pub inputs: Vec<u32>,
    /// Values of `inputs`, flattened (one entry per element).
    starts: Vec<f64>,
    /// Per flattened element: the joint index of the sine, if any.
    sine: Vec<Option<usize>>,
    pub outputs: Vec<u32>,
    pub n_outputs: usize,
}

impl Scenario3 {
    pub fn new(fmu: &Fmu3) -> Scenario3 {
        let ins = fmu.select("input", "Float64");
        let mut starts = Vec::new();
        let mut sine = Vec::new();
        for v in &ins {
            for k in 0..v.len {
                starts.push(v.start.get(k).copied().unwrap_or(0.0));
                sine.push((fmu.name == "ArmPlant" && v.name == "u").then_some(k));
            }
        }
        let outs = fmu.select("output", "Float64");
        Scenario3 {
            inputs: ins.iter().map(|v| v.vr).collect(),
            starts,
            sine,
            outputs: outs.iter().map(|v| v.vr).collect(),
            n_outputs: outs.iter().map(|v| v.len).sum(),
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

    /// Sets the inputs of time `t`, asserting fmi3OK.
    pub fn apply(&self, s: &mut Slave3, t: f64) {
        let v = self.input_values(t);
        assert_eq!(
            s.set_f64(&self.inputs, &v),
            St::Ok,
            "set inputs: {}",
            s.log_text()
        );
    }

    pub fn read(&self, s: &mut Slave3) -> Vec<f64> {
        let (st, v) = s.get_f64(&self.outputs, self.n_outputs);
        assert_eq!(st, St::Ok, "get outputs: {}", s.log_text());
        v
    }

    /// `n` steps of `h` from `t0` on an instance in Step Mode; the outputs
    /// after each step (bit patterns compared by callers).
    pub fn run_from(&self, s: &mut Slave3, t0: f64, h: f64, n: usize) -> Vec<Vec<f64>> {
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            let t = t0 + k as f64 * h;
            self.apply(s, t);
            let (st, o) = s.do_step_out(t, h);
            assert_eq!(st, St::Ok, "doStep at t = {t}: {}", s.log_text());
            assert!(
                !o.event_handling_needed && !o.terminate_simulation && !o.early_return,
                "doStep at t = {t}: {o:?}"
            );
            assert_eq!(
                o.last_successful_time.to_bits(),
                (t + h).to_bits(),
                "lastSuccessfulTime"
            );
            out.push(self.read(s));
        }
        out
    }

    /// Initialization at 0 with the inputs of t = 0, then `n` steps of `h`.
    pub fn run(&self, s: &mut Slave3, h: f64, n: usize) -> Vec<Vec<f64>> {
        assert_eq!(s.enter_init(None, 0.0, None), St::Ok, "{}", s.log_text());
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

/// Whether a message since `from` has status fmi3Error and names `what`.
pub fn error_names(s: &Slave3, from: usize, what: &str) -> bool {
    s.logs_since(from)
        .iter()
        .any(|r| r.status == St::Error && r.message.contains(what))
}
