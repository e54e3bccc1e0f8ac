//! The importer's side of the FMI 2.0 C API, shared by the reliability
//! drivers (examples/soak.rs, examples/memcheck_driver.rs,
//! tests/reliability.rs) and the fuzz targets (fuzz/, which includes this
//! file by path): a table of the exported functions, filled either from a
//! shared library loaded with dlopen (`Api::load`) or from functions compiled
//! into the caller (`host_api!`, used by the fuzz targets so that libFuzzer's
//! coverage instrumentation sees the FMU code).
//!
//! The logger is the C function of crates/fmi2/c/capture_logger.c (a real variadic
//! function with vsnprintf; stable Rust cannot define one); the crate that
//! includes this file links it.
#![allow(dead_code, non_snake_case, non_upper_case_globals)] // each driver uses a subset

use afsmc_fmi2::ctypes::*;
use std::ffi::{c_char, c_int, c_void, CString};
use std::path::Path;

/// What crates/fmi2/c/capture_logger.c records of the last message.
#[repr(C)]
pub struct Capture {
    pub count: c_int,
    pub status: c_int,
    pub instance: [c_char; 128],
    pub category: [c_char; 64],
    pub text: [c_char; 4096],
}

impl Capture {
    pub fn new() -> Box<Capture> {
        Box::new(Capture {
            count: 0,
            status: 0,
            instance: [0; 128],
            category: [0; 64],
            text: [0; 4096],
        })
    }
    pub fn text(&self) -> String {
        // SAFETY: the C logger always NUL-terminates (vsnprintf), and the
        // buffer starts zeroed.
        unsafe { std::ffi::CStr::from_ptr(self.text.as_ptr()) }
            .to_string_lossy()
            .into_owned()
    }
}

#[link(name = "afsmc_capture_logger", kind = "static")]
extern "C" {
    pub fn afsmc_capture_logger(
        env: *mut c_void,
        instance: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
}

/// Callback struct whose environment is `cap` (which must outlive every
/// instance made with it).
pub fn callbacks(cap: &mut Capture) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: Some(afsmc_capture_logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: cap as *mut Capture as *mut c_void,
    }
}

macro_rules! api_struct {
    ($d:tt [$($field:ident : $sym:ident : fn($($arg:ty),*) $(-> $ret:ty)?;)*]
        [$($mfield:ident : $msym:ident : fn($($marg:ty),*) $(-> $mret:ty)?;)*]) => {
        /// The exported functions of one FMU library.
        #[derive(Clone, Copy)]
        pub struct Api {
            $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
            /// The Model Exchange functions, for a library that exports
            /// them (an FMU declaring `<ModelExchange>`).
            pub me: Option<MeApi>,
        }
        /// The ten Model Exchange functions of 3_2.
        #[derive(Clone, Copy)]
        pub struct MeApi {
            $(pub $mfield: unsafe extern "C" fn($($marg),*) $(-> $mret)?,)*
        }
        impl Api {
            /// Resolves every function in `lib`: the common and
            /// Co-Simulation ones must be there, the Model Exchange ones
            /// all or none.
            ///
            /// # Safety
            /// `lib` must be an FMI 2.0 library whose functions have the
            /// standard's signatures (checked for ours by
            /// tests/abi_signatures.rs).
            pub unsafe fn from_library(lib: &libloading::Library) -> Result<Api, libloading::Error> {
                // SAFETY: only looked up, not called.
                let has_me = unsafe { lib.get::<*const c_void>(b"fmi2SetTime\0") }.is_ok();
                let me = if has_me {
                    Some(MeApi {
                        // SAFETY: by the contract above.
                        $($mfield: unsafe { *lib.get(concat!(stringify!($msym), "\0").as_bytes())? },)*
                    })
                } else {
                    None
                };
                Ok(Api {
                    // SAFETY: by the contract above, each symbol has the
                    // type of the field.
                    $($field: unsafe { *lib.get(concat!(stringify!($sym), "\0").as_bytes())? },)*
                    me,
                })
            }
        }
        /// An `Api` of functions written into module `$m` by
        /// `afsmc_fmi2::export_fmu!(@fns ...)`, with `model_exchange` also
        /// those of `export_fmu!(@me_fns ...)`.
        #[macro_export]
        macro_rules! host_api {
            ($d m:path) => {{
                use $d m as m;
                $crate::fmi_host::Api { $($field: m::$sym,)* me: None }
            }};
            ($d m:path, model_exchange) => {{
                use $d m as m;
                $crate::fmi_host::Api {
                    $($field: m::$sym,)*
                    me: Some($crate::fmi_host::MeApi { $($mfield: m::$msym,)* }),
                }
            }};
        }
    };
}

api_struct! { $ [
    instantiate: fmi2Instantiate: fn(fmi2String, fmi2Type, fmi2String, fmi2String, *const fmi2CallbackFunctions, fmi2Boolean, fmi2Boolean) -> fmi2Component;
    free_instance: fmi2FreeInstance: fn(fmi2Component);
    set_debug_logging: fmi2SetDebugLogging: fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status;
    setup_experiment: fmi2SetupExperiment: fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status;
    enter_initialization_mode: fmi2EnterInitializationMode: fn(fmi2Component) -> fmi2Status;
    exit_initialization_mode: fmi2ExitInitializationMode: fn(fmi2Component) -> fmi2Status;
    terminate: fmi2Terminate: fn(fmi2Component) -> fmi2Status;
    reset: fmi2Reset: fn(fmi2Component) -> fmi2Status;
    get_real: fmi2GetReal: fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status;
    get_integer: fmi2GetInteger: fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Integer) -> fmi2Status;
    get_boolean: fmi2GetBoolean: fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Boolean) -> fmi2Status;
    get_string: fmi2GetString: fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2String) -> fmi2Status;
    set_real: fmi2SetReal: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status;
    set_integer: fmi2SetInteger: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> fmi2Status;
    set_boolean: fmi2SetBoolean: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Boolean) -> fmi2Status;
    set_string: fmi2SetString: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2String) -> fmi2Status;
    get_fmu_state: fmi2GetFMUstate: fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    set_fmu_state: fmi2SetFMUstate: fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
    free_fmu_state: fmi2FreeFMUstate: fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    serialized_size: fmi2SerializedFMUstateSize: fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
    serialize: fmi2SerializeFMUstate: fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status;
    deserialize: fmi2DeSerializeFMUstate: fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status;
    get_directional_derivative: fmi2GetDirectionalDerivative: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2ValueReference, usize, *const fmi2Real, *mut fmi2Real) -> fmi2Status;
    set_real_input_derivatives: fmi2SetRealInputDerivatives: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer, *const fmi2Real) -> fmi2Status;
    get_real_output_derivatives: fmi2GetRealOutputDerivatives: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer, *mut fmi2Real) -> fmi2Status;
    do_step: fmi2DoStep: fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
    cancel_step: fmi2CancelStep: fn(fmi2Component) -> fmi2Status;
    get_status: fmi2GetStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status;
    get_real_status: fmi2GetRealStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status;
    get_integer_status: fmi2GetIntegerStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status;
    get_boolean_status: fmi2GetBooleanStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status;
    get_string_status: fmi2GetStringStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status;
] [
    enter_event_mode: fmi2EnterEventMode: fn(fmi2Component) -> fmi2Status;
    new_discrete_states: fmi2NewDiscreteStates: fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status;
    enter_continuous_time_mode: fmi2EnterContinuousTimeMode: fn(fmi2Component) -> fmi2Status;
    completed_integrator_step: fmi2CompletedIntegratorStep: fn(fmi2Component, fmi2Boolean, *mut fmi2Boolean, *mut fmi2Boolean) -> fmi2Status;
    set_time: fmi2SetTime: fn(fmi2Component, fmi2Real) -> fmi2Status;
    set_continuous_states: fmi2SetContinuousStates: fn(fmi2Component, *const fmi2Real, usize) -> fmi2Status;
    get_derivatives: fmi2GetDerivatives: fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
    get_event_indicators: fmi2GetEventIndicators: fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
    get_continuous_states: fmi2GetContinuousStates: fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
    get_nominals: fmi2GetNominalsOfContinuousStates: fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
]
}

/// A packaged FMU opened for calls: its library stays loaded as long as
/// this value lives.
pub struct Loaded {
    pub api: Api,
    pub guid: CString,
    pub id: String,
    /// Number of Real variables (value references 0..n_real).
    pub n_real: u32,
    /// Each Real and each Integer variable's name and value reference, in
    /// the XML's order.
    pub reals: Vec<(String, u32)>,
    pub integers: Vec<(String, u32)>,
    /// Continuous states and event indicators (0 for Co-Simulation only).
    pub nx: usize,
    pub nz: usize,
    _dir: std::path::PathBuf,
    _lib: libloading::Library,
}

impl Loaded {
    /// The value reference of the Real variable `name`.
    pub fn vr(&self, name: &str) -> Result<u32, String> {
        self.reals
            .iter()
            .find(|(n, _)| n == name)
            .map(|&(_, vr)| vr)
            .ok_or(format!("{}: no Real variable {name}", self.id))
    }

    /// The value reference of the Integer variable `name`.
    pub fn int_vr(&self, name: &str) -> Result<u32, String> {
        self.integers
            .iter()
            .find(|(n, _)| n == name)
            .map(|&(_, vr)| vr)
            .ok_or(format!("{}: no Integer variable {name}", self.id))
    }
}

/// Each `<ScalarVariable>` of type `ty` (`<Real`, `<Integer`): its name
/// and value reference.
fn variables(xml: &str, ty: &str) -> Vec<(String, u32)> {
    let attr = |tag: &str, key: &str| -> Option<String> {
        let k = format!(" {key}=\"");
        let at = tag.find(&k)? + k.len();
        Some(tag[at..at + tag[at..].find('"')?].to_owned())
    };
    let mut out = Vec::new();
    for (at, _) in xml.match_indices("<ScalarVariable ") {
        let rest = &xml[at..];
        let tag = &rest[..rest.find('>').unwrap_or(rest.len())];
        let body = rest[tag.len()..].trim_start_matches(['>', ' ', '\n', '\r']);
        let vr = attr(tag, "valueReference").and_then(|v| v.parse().ok());
        if let (true, Some(name), Some(vr)) = (body.starts_with(ty), attr(tag, "name"), vr) {
            out.push((name, vr));
        }
    }
    out
}

/// The FMU archives of the project: `build/<Id>.fmu` of the repository
/// (the including crate is the root crate or fuzz/ inside it).
pub fn fmu_path(id: &str) -> std::path::PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = if here.join("modelDescription").is_dir() {
        here
    } else {
        here.parent().unwrap_or(here)
    };
    root.join("build").join(format!("{id}.fmu"))
}

/// The archive's binaries folder and library suffix of the platform this
/// code is built for (FMI 2.0.5 section 2.3: linux64, win64, and the FMI
/// 3.0 platform tuple for the others).
#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
pub const PLATFORM: (&str, &str) = ("linux64", "so");
#[cfg(all(target_os = "windows", target_arch = "x86_64"))]
pub const PLATFORM: (&str, &str) = ("win64", "dll");
#[cfg(all(target_os = "linux", target_arch = "aarch64"))]
pub const PLATFORM: (&str, &str) = ("aarch64-linux", "so");

/// Unpacks `fmu` (its modelDescription.xml and this platform's
/// `binaries/<platform>/<Id>.<so|dll>`) into a fresh directory under
/// `scratch` and loads the library.
pub fn load_fmu(fmu: &Path, scratch: &Path) -> Result<Loaded, String> {
    let file = std::fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut read = |name: &str| -> Result<Vec<u8>, String> {
        let mut f = zip.by_name(name).map_err(|e| format!("{name}: {e}"))?;
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut f, &mut v).map_err(|e| e.to_string())?;
        Ok(v)
    };
    let xml = String::from_utf8(read("modelDescription.xml")?).map_err(|e| e.to_string())?;
    let attr = |name: &str| -> Result<String, String> {
        let key = format!("{name}=\"");
        let at = xml.find(&key).ok_or(format!("no {name} in the XML"))? + key.len();
        let end = xml[at..].find('"').ok_or("unterminated attribute")?;
        Ok(xml[at..at + end].to_owned())
    };
    let guid = attr("guid")?;
    let id = attr("modelIdentifier")?;
    let (platform, suffix) = PLATFORM;
    let so = read(&format!("binaries/{platform}/{id}.{suffix}"))?;
    let dir = scratch.join(format!("{id}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let so_path = dir.join(format!("{id}.{suffix}"));
    std::fs::write(&so_path, so).map_err(|e| e.to_string())?;
    // SAFETY: our own FMU library; its initialisers have no preconditions.
    let lib = unsafe { libloading::Library::new(&so_path) }.map_err(|e| e.to_string())?;
    // SAFETY: an FMI 2.0 library of this project (signatures checked by
    // tests/abi_signatures.rs).
    let api = unsafe { Api::from_library(&lib) }.map_err(|e| e.to_string())?;
    let nz = match attr("numberOfEventIndicators") {
        Ok(n) => n
            .parse()
            .map_err(|_| format!("numberOfEventIndicators = {n}"))?,
        Err(_) => 0,
    };
    Ok(Loaded {
        api,
        guid: CString::new(guid).map_err(|e| e.to_string())?,
        id,
        n_real: xml.matches("<Real").count() as u32,
        reals: variables(&xml, "<Real"),
        integers: variables(&xml, "<Integer"),
        // Each state's derivative names it (2_2: `derivative="..."`).
        nx: xml.matches(" derivative=\"").count(),
        nz,
        _dir: dir,
        _lib: lib,
    })
}

/// Resident set size of this process in bytes (Linux /proc/self/statm).
pub fn rss_bytes() -> u64 {
    let s = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: u64 = s
        .split_whitespace()
        .nth(1)
        .and_then(|x| x.parse().ok())
        .unwrap_or(0);
    pages * 4096
}

/// Status names for messages.
pub fn status_name(s: fmi2Status) -> &'static str {
    match s {
        fmi2OK => "fmi2OK",
        fmi2Warning => "fmi2Warning",
        fmi2Discard => "fmi2Discard",
        fmi2Error => "fmi2Error",
        fmi2Fatal => "fmi2Fatal",
        fmi2Pending => "fmi2Pending",
        _ => "(not a status)",
    }
}

/// One instance of a loaded FMU with its logger record; freed on drop.
pub struct Inst<'a> {
    pub api: &'a Api,
    pub c: fmi2Component,
    pub cap: Box<Capture>,
    _cb: Box<fmi2CallbackFunctions>,
}

impl<'a> Inst<'a> {
    /// fmi2Instantiate as a co-simulation slave.
    pub fn new(
        api: &'a Api,
        guid: &CString,
        name: &str,
        logging: bool,
    ) -> Result<Inst<'a>, String> {
        Inst::of_type(api, guid, name, logging, fmi2CoSimulation)
    }

    /// fmi2Instantiate as a Model Exchange instance.
    pub fn new_me(
        api: &'a Api,
        guid: &CString,
        name: &str,
        logging: bool,
    ) -> Result<Inst<'a>, String> {
        if api.me.is_none() {
            return Err("the library exports no Model Exchange functions".into());
        }
        Inst::of_type(api, guid, name, logging, fmi2ModelExchange)
    }

    fn of_type(
        api: &'a Api,
        guid: &CString,
        name: &str,
        logging: bool,
        kind: fmi2Type,
    ) -> Result<Inst<'a>, String> {
        let mut cap = Capture::new();
        let cb = Box::new(callbacks(&mut cap));
        let name = CString::new(name).map_err(|e| e.to_string())?;
        // SAFETY: valid NUL-terminated strings and a callback struct that
        // outlive the call; `cap` (the environment) outlives the instance.
        let c = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                kind,
                guid.as_ptr(),
                std::ptr::null(),
                &*cb,
                fmi2False,
                if logging { fmi2True } else { fmi2False },
            )
        };
        if c.is_null() {
            return Err(format!("fmi2Instantiate returned NULL: {}", cap.text()));
        }
        Ok(Inst {
            api,
            c,
            cap,
            _cb: cb,
        })
    }

    pub fn ok(&self, what: &str, s: fmi2Status) -> Result<(), String> {
        if s == fmi2OK {
            Ok(())
        } else {
            Err(format!("{what}: {} ({})", status_name(s), self.cap.text()))
        }
    }

    /// fmi2SetupExperiment (no tolerance, no stop time), Enter and Exit
    /// Initialization Mode.
    pub fn init(&self, t0: f64) -> Result<(), String> {
        // SAFETY: a live instance of this library (all methods below).
        unsafe {
            self.ok(
                "fmi2SetupExperiment",
                (self.api.setup_experiment)(self.c, fmi2False, 0.0, t0, fmi2False, 0.0),
            )?;
            self.ok(
                "fmi2EnterInitializationMode",
                (self.api.enter_initialization_mode)(self.c),
            )?;
            self.ok(
                "fmi2ExitInitializationMode",
                (self.api.exit_initialization_mode)(self.c),
            )
        }
    }

    pub fn get(&self, vr: &[u32], out: &mut [f64]) -> Result<(), String> {
        assert_eq!(vr.len(), out.len());
        // SAFETY: arrays of the given length, valid for the call.
        let s = unsafe { (self.api.get_real)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        self.ok("fmi2GetReal", s)
    }

    pub fn set(&self, vr: &[u32], v: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), v.len());
        // SAFETY: arrays of the given length, valid for the call.
        unsafe { (self.api.set_real)(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }

    pub fn set_ok(&self, vr: &[u32], v: &[f64]) -> Result<(), String> {
        self.ok("fmi2SetReal", self.set(vr, v))
    }

    pub fn step(&self, t: f64, h: f64) -> Result<(), String> {
        // SAFETY: a live instance.
        let s = unsafe { (self.api.do_step)(self.c, t, h, fmi2True) };
        self.ok("fmi2DoStep", s)
    }

    pub fn get_state(&self, st: &mut fmi2FMUstate) -> Result<(), String> {
        // SAFETY: `st` is NULL or a state of this instance.
        self.ok("fmi2GetFMUstate", unsafe {
            (self.api.get_fmu_state)(self.c, st)
        })
    }

    pub fn set_state(&self, st: fmi2FMUstate) -> Result<(), String> {
        // SAFETY: a live state of this library.
        self.ok("fmi2SetFMUstate", unsafe {
            (self.api.set_fmu_state)(self.c, st)
        })
    }

    pub fn free_state(&self, st: &mut fmi2FMUstate) -> Result<(), String> {
        // SAFETY: a live state of this library, not used afterwards.
        self.ok("fmi2FreeFMUstate", unsafe {
            (self.api.free_fmu_state)(self.c, st)
        })
    }

    /// fmi2SerializedFMUstateSize + fmi2SerializeFMUstate.
    pub fn serialize(&self, st: fmi2FMUstate) -> Result<Vec<u8>, String> {
        let mut n = 0usize;
        // SAFETY: a live state; `n` and the buffer are valid for the calls.
        unsafe {
            self.ok(
                "fmi2SerializedFMUstateSize",
                (self.api.serialized_size)(self.c, st, &mut n),
            )?;
            let mut buf = vec![0u8; n];
            self.ok(
                "fmi2SerializeFMUstate",
                (self.api.serialize)(self.c, st, buf.as_mut_ptr().cast(), n),
            )?;
            Ok(buf)
        }
    }

    /// fmi2DeSerializeFMUstate into `st` (NULL: a new state).
    pub fn deserialize(&self, bytes: &[u8], st: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: the buffer is valid for its length; `st` NULL or live.
        unsafe { (self.api.deserialize)(self.c, bytes.as_ptr().cast(), bytes.len(), st) }
    }

    pub fn reset(&self) -> Result<(), String> {
        // SAFETY: a live instance.
        self.ok("fmi2Reset", unsafe { (self.api.reset)(self.c) })
    }

    pub fn terminate(&self) -> Result<(), String> {
        // SAFETY: a live instance.
        self.ok("fmi2Terminate", unsafe { (self.api.terminate)(self.c) })
    }
}

impl Drop for Inst<'_> {
    fn drop(&mut self) {
        // SAFETY: instantiated by `new`, freed once here.
        unsafe { (self.api.free_instance)(self.c) }
    }
}

/// The number of Real outputs to read back: the first `n` value references
/// above `first`.
fn vrs(first: u32, n: u32) -> Vec<u32> {
    (first..first + n).collect()
}

/// One full life cycle of an instance through every call a master makes,
/// with checks on what comes back: setup, initialization, steps, get/set of
/// the FMU state, serialize/deserialize, refused calls (bad value reference,
/// NaN, garbage bytes, wrong GUID), reset, a second run, terminate, free.
pub fn life_cycle(f: &Loaded, steps: usize) -> Result<(), String> {
    let api = &f.api;
    let n_real = f.n_real;
    // A refused instantiation (wrong GUID) must log and return NULL.
    let bad = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    if Inst::new(api, &bad, "wrong-guid", false).is_ok() {
        return Err("fmi2Instantiate accepted a wrong GUID".into());
    }
    let inst = Inst::new(api, &f.guid, "memcheck", true)?;
    let all = vrs(0, n_real);
    let mut v = vec![0.0; all.len()];
    // SAFETY: a live instance; NULL category array with length 0 = all.
    let s = unsafe { (api.set_debug_logging)(inst.c, fmi2True, 0, std::ptr::null()) };
    inst.ok("fmi2SetDebugLogging", s)?;
    inst.init(0.0)?;
    inst.get(&all, &mut v)?;
    let h = 1e-3;
    let mut t = 0.0;
    for _ in 0..steps {
        inst.step(t, h)?;
        t += h;
    }
    inst.get(&all, &mut v)?;
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    inst.get_state(&mut st)?;
    let saved = v.clone();
    for _ in 0..steps {
        inst.step(t, h)?;
        t += h;
    }
    inst.set_state(st)?;
    inst.get(&all, &mut v)?;
    if v != saved {
        return Err("fmi2SetFMUstate did not restore the values".into());
    }
    let bytes = inst.serialize(st)?;
    let mut st2: fmi2FMUstate = std::ptr::null_mut();
    let s = inst.deserialize(&bytes, &mut st2);
    inst.ok("fmi2DeSerializeFMUstate", s)?;
    if inst.serialize(st2)? != bytes {
        return Err("serialize(deserialize(b)) != b".into());
    }
    // Refusals: unknown value reference, NaN, garbage state bytes.
    if inst.set(&[n_real + 1000], &[1.0]) == fmi2OK {
        return Err("fmi2SetReal accepted an unknown value reference".into());
    }
    if inst.set(&[0], &[f64::NAN]) == fmi2OK {
        return Err("fmi2SetReal accepted NaN".into());
    }
    let mut garbage = bytes.clone();
    let mid = garbage.len() / 2;
    garbage[mid] ^= 0x55;
    let mut st3: fmi2FMUstate = std::ptr::null_mut();
    if inst.deserialize(&garbage, &mut st3) == fmi2OK {
        return Err("fmi2DeSerializeFMUstate accepted corrupt bytes".into());
    }
    // The garbage deserialize returned fmi2Error: the instance is in the
    // error state; restoring a good state recovers it.
    inst.set_state(st2)?;
    let t_restored = t - (steps as f64) * h;
    inst.step(t_restored, h)?;
    inst.reset()?;
    inst.init(0.0)?;
    let mut t = 0.0;
    for _ in 0..steps {
        inst.step(t, h)?;
        t += h;
    }
    inst.get(&all, &mut v)?;
    if !v.iter().all(|x| x.is_finite()) {
        return Err("non-finite value after the second run".into());
    }
    inst.terminate()?;
    inst.free_state(&mut st)?;
    inst.free_state(&mut st2)?;
    Ok(())
}

/// Value references of the closed loop (modelDescription/*.xml).
pub mod vr {
    pub const PLANT_U: [u32; 3] = [0, 1, 2];
    pub const PLANT_X: [u32; 3] = [12, 13, 14];
    pub const PLANT_Q: [u32; 3] = [15, 16, 17];
    pub const PLANT_I: [u32; 3] = [21, 22, 23];
    pub const CTRL_IN_X: [u32; 3] = [0, 1, 2];
    pub const CTRL_IN_Q: [u32; 3] = [3, 4, 5];
    pub const CTRL_IN_I: [u32; 3] = [6, 7, 8];
    pub const CTRL_U: [u32; 3] = [15, 16, 17];
    pub const CTRL_E: [u32; 3] = [21, 22, 23];
}

/// What a closed-loop soak measured.
#[derive(Debug, Default)]
pub struct Soak {
    pub steps: u64,
    pub max_abs_e: [f64; 3],
    /// Max |e| over the last `window` seconds.
    pub max_abs_e_tail: [f64; 3],
    pub max_abs_u: f64,
    /// (simulated time, RSS bytes) samples.
    pub rss: Vec<(f64, u64)>,
    /// With `trace`: X, q, I, u, e at every step, [`TRACE_WIDTH`] values
    /// a step.
    pub trace: Vec<f64>,
}

/// Values a step in [`Soak::trace`].
pub const TRACE_WIDTH: usize = 15;

/// The AfsmcController + ArmPlant loop through the C API, Gauss-Seidel at
/// `h` (controller first on the plant's outputs, then the plant on the
/// command), for `seconds` of simulated time. Every output is checked
/// finite at every step; RSS is sampled `samples` times; with `trace`,
/// every signal is recorded in [`Soak::trace`].
pub fn closed_loop(
    plant: &Loaded,
    ctrl: &Loaded,
    seconds: f64,
    h: f64,
    samples: usize,
    tail: f64,
    trace: bool,
) -> Result<Soak, String> {
    let p = Inst::new(&plant.api, &plant.guid, "plant", false)?;
    let c = Inst::new(&ctrl.api, &ctrl.guid, "controller", false)?;
    p.init(0.0)?;
    c.init(0.0)?;
    let n = (seconds / h).round() as u64;
    let every = (n / samples.max(1) as u64).max(1);
    let mut out = Soak::default();
    let (mut x, mut q, mut i, mut u, mut e) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    for k in 0..n {
        // The master's time: k h, not an accumulated sum.
        let t = k as f64 * h;
        p.get(&vr::PLANT_X, &mut x)?;
        p.get(&vr::PLANT_Q, &mut q)?;
        p.get(&vr::PLANT_I, &mut i)?;
        c.set_ok(&vr::CTRL_IN_X, &x)?;
        c.set_ok(&vr::CTRL_IN_Q, &q)?;
        c.set_ok(&vr::CTRL_IN_I, &i)?;
        c.step(t, h)
            .map_err(|m| format!("controller at t = {t}: {m}"))?;
        c.get(&vr::CTRL_U, &mut u)?;
        c.get(&vr::CTRL_E, &mut e)?;
        p.set_ok(&vr::PLANT_U, &u)?;
        p.step(t, h).map_err(|m| format!("plant at t = {t}: {m}"))?;
        if !(x.iter().chain(&q).chain(&i).chain(&u).chain(&e)).all(|v| v.is_finite()) {
            return Err(format!("non-finite signal at t = {t}"));
        }
        for a in 0..3 {
            out.max_abs_e[a] = out.max_abs_e[a].max(e[a].abs());
            if t >= seconds - tail {
                out.max_abs_e_tail[a] = out.max_abs_e_tail[a].max(e[a].abs());
            }
            out.max_abs_u = out.max_abs_u.max(u[a].abs());
        }
        if trace {
            for v in [&x, &q, &i, &u, &e] {
                out.trace.extend_from_slice(v);
            }
        }
        if k % every == 0 {
            out.rss.push((t, rss_bytes()));
        }
        out.steps += 1;
    }
    out.rss.push((seconds, rss_bytes()));
    Ok(out)
}

/// `cycles` instantiate/free pairs (with a setup/initialization in every
/// `init_every`-th), returning RSS samples (cycle, bytes).
pub fn instantiate_free(
    f: &Loaded,
    cycles: u64,
    init_every: u64,
    samples: usize,
) -> Result<Vec<(u64, u64)>, String> {
    let every = (cycles / samples.max(1) as u64).max(1);
    let mut rss = Vec::new();
    for k in 0..cycles {
        let inst = Inst::new(&f.api, &f.guid, "cycle", false)?;
        if init_every > 0 && k % init_every == 0 {
            inst.init(0.0)?;
            inst.step(0.0, 1e-3)?;
        }
        drop(inst);
        if k % every == 0 {
            rss.push((k, rss_bytes()));
        }
    }
    rss.push((cycles, rss_bytes()));
    Ok(rss)
}

pub mod me;
