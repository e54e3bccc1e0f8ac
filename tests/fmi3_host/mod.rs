//! A small FMI 3.0 importer by dlopen / LoadLibrary, with the standard's C
//! types as `afsmc_fmi3::ctypes` writes them (checked against the headers
//! by tests/abi_signatures3.rs) and no bindgen, so that it cross-builds:
//! afsmc-xhost (crates/xhost) runs the FMI 3.0 checks and the closed loop
//! with it under Wine and qemu-user for tests/cross_platform.rs.
//! Its Model Exchange instance ([`Me3`]) implements tests/fmi_host's
//! `me::MeSlave`, so a crate that includes this file includes that one
//! as `fmi_host` too.

use crate::fmi_host::me::{Events, MeSlave, Plan};
use afsmc_fmi3::ctypes::*;
use std::ffi::{c_char, CStr, CString};
use std::path::{Path, PathBuf};

/// The archive's binaries folder and library suffix of the platform this
/// code is built for: the FMI 3.0 platform tuples (3.0.2, 2_5).
#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
pub const PLATFORM3: (&str, &str) = ("x86_64-linux", "so");
#[cfg(all(target_os = "windows", target_arch = "x86_64"))]
pub const PLATFORM3: (&str, &str) = ("x86_64-windows", "dll");
#[cfg(all(target_os = "linux", target_arch = "aarch64"))]
pub const PLATFORM3: (&str, &str) = ("aarch64-linux", "so");

macro_rules! api3_struct {
    ($d:tt $($field:ident : $sym:ident : fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The FMI 3.0 functions of one FMU that the hosts call.
        #[derive(Clone, Copy)]
        // Each host calls the functions its checks need (afsmc-xhost fewer
        // than the fuzz harness).
        #[allow(dead_code)]
        pub struct Api3 {
            $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }
        impl Api3 {
            /// Resolves every function in `lib`.
            ///
            /// # Safety
            /// `lib` must be an FMI 3.0 library whose functions have the
            /// standard's signatures (checked for ours by
            /// tests/abi_signatures3.rs).
            pub unsafe fn from_library(lib: &libloading::Library) -> Result<Api3, libloading::Error> {
                Ok(Api3 {
                    // SAFETY: by the contract above.
                    $($field: unsafe { *lib.get(concat!(stringify!($sym), "\0").as_bytes())? },)*
                })
            }
        }
        /// An `Api3` of functions written into module `$m` by
        /// `afsmc_fmi3::export_fmu3!(@fns ...)`.
        #[macro_export]
        macro_rules! host_api3 {
            ($d m:path) => {{
                use $d m as m;
                $crate::fmi3_host::Api3 { $($field: m::$sym,)* }
            }};
        }
    };
}

type Vr = *const fmi3ValueReference;

api3_struct! { $
    instantiate_me: fmi3InstantiateModelExchange: fn(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean, fmi3InstanceEnvironment, fmi3LogMessageCallback) -> fmi3Instance;
    instantiate_cs: fmi3InstantiateCoSimulation: fn(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean, fmi3Boolean, fmi3Boolean, Vr, usize, fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3IntermediateUpdateCallback) -> fmi3Instance;
    free_instance: fmi3FreeInstance: fn(fmi3Instance);
    set_debug_logging: fmi3SetDebugLogging: fn(fmi3Instance, fmi3Boolean, usize, *const fmi3String) -> fmi3Status;
    enter_initialization_mode: fmi3EnterInitializationMode: fn(fmi3Instance, fmi3Boolean, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Float64) -> fmi3Status;
    exit_initialization_mode: fmi3ExitInitializationMode: fn(fmi3Instance) -> fmi3Status;
    enter_event_mode: fmi3EnterEventMode: fn(fmi3Instance) -> fmi3Status;
    enter_step_mode: fmi3EnterStepMode: fn(fmi3Instance) -> fmi3Status;
    enter_configuration_mode: fmi3EnterConfigurationMode: fn(fmi3Instance) -> fmi3Status;
    exit_configuration_mode: fmi3ExitConfigurationMode: fn(fmi3Instance) -> fmi3Status;
    enter_continuous_time_mode: fmi3EnterContinuousTimeMode: fn(fmi3Instance) -> fmi3Status;
    evaluate_discrete_states: fmi3EvaluateDiscreteStates: fn(fmi3Instance) -> fmi3Status;
    set_time: fmi3SetTime: fn(fmi3Instance, fmi3Float64) -> fmi3Status;
    update_discrete_states: fmi3UpdateDiscreteStates: fn(fmi3Instance, *mut bool, *mut bool, *mut bool, *mut bool, *mut bool, *mut f64) -> fmi3Status;
    completed_integrator_step: fmi3CompletedIntegratorStep: fn(fmi3Instance, fmi3Boolean, *mut bool, *mut bool) -> fmi3Status;
    set_continuous_states: fmi3SetContinuousStates: fn(fmi3Instance, *const f64, usize) -> fmi3Status;
    get_continuous_state_derivatives: fmi3GetContinuousStateDerivatives: fn(fmi3Instance, *mut f64, usize) -> fmi3Status;
    get_event_indicators: fmi3GetEventIndicators: fn(fmi3Instance, *mut f64, usize) -> fmi3Status;
    get_continuous_states: fmi3GetContinuousStates: fn(fmi3Instance, *mut f64, usize) -> fmi3Status;
    get_nominals: fmi3GetNominalsOfContinuousStates: fn(fmi3Instance, *mut f64, usize) -> fmi3Status;
    get_number_of_event_indicators: fmi3GetNumberOfEventIndicators: fn(fmi3Instance, *mut usize) -> fmi3Status;
    get_number_of_continuous_states: fmi3GetNumberOfContinuousStates: fn(fmi3Instance, *mut usize) -> fmi3Status;
    activate_model_partition: fmi3ActivateModelPartition: fn(fmi3Instance, fmi3ValueReference, fmi3Float64) -> fmi3Status;
    terminate: fmi3Terminate: fn(fmi3Instance) -> fmi3Status;
    reset: fmi3Reset: fn(fmi3Instance) -> fmi3Status;
    get_float64: fmi3GetFloat64: fn(fmi3Instance, Vr, usize, *mut f64, usize) -> fmi3Status;
    set_float64: fmi3SetFloat64: fn(fmi3Instance, Vr, usize, *const f64, usize) -> fmi3Status;
    get_float32: fmi3GetFloat32: fn(fmi3Instance, Vr, usize, *mut f32, usize) -> fmi3Status;
    set_float32: fmi3SetFloat32: fn(fmi3Instance, Vr, usize, *const f32, usize) -> fmi3Status;
    get_int32: fmi3GetInt32: fn(fmi3Instance, Vr, usize, *mut i32, usize) -> fmi3Status;
    set_int32: fmi3SetInt32: fn(fmi3Instance, Vr, usize, *const i32, usize) -> fmi3Status;
    get_int64: fmi3GetInt64: fn(fmi3Instance, Vr, usize, *mut i64, usize) -> fmi3Status;
    set_uint8: fmi3SetUInt8: fn(fmi3Instance, Vr, usize, *const u8, usize) -> fmi3Status;
    get_boolean: fmi3GetBoolean: fn(fmi3Instance, Vr, usize, *mut bool, usize) -> fmi3Status;
    set_boolean: fmi3SetBoolean: fn(fmi3Instance, Vr, usize, *const bool, usize) -> fmi3Status;
    get_string: fmi3GetString: fn(fmi3Instance, Vr, usize, *mut fmi3String, usize) -> fmi3Status;
    set_string: fmi3SetString: fn(fmi3Instance, Vr, usize, *const fmi3String, usize) -> fmi3Status;
    get_binary: fmi3GetBinary: fn(fmi3Instance, Vr, usize, *mut usize, *mut *const u8, usize) -> fmi3Status;
    set_binary: fmi3SetBinary: fn(fmi3Instance, Vr, usize, *const usize, *const *const u8, usize) -> fmi3Status;
    get_clock: fmi3GetClock: fn(fmi3Instance, Vr, usize, *mut bool) -> fmi3Status;
    get_fmu_state: fmi3GetFMUState: fn(fmi3Instance, *mut fmi3FMUState) -> fmi3Status;
    set_fmu_state: fmi3SetFMUState: fn(fmi3Instance, fmi3FMUState) -> fmi3Status;
    free_fmu_state: fmi3FreeFMUState: fn(fmi3Instance, *mut fmi3FMUState) -> fmi3Status;
    serialized_size: fmi3SerializedFMUStateSize: fn(fmi3Instance, fmi3FMUState, *mut usize) -> fmi3Status;
    serialize: fmi3SerializeFMUState: fn(fmi3Instance, fmi3FMUState, *mut fmi3Byte, usize) -> fmi3Status;
    deserialize: fmi3DeserializeFMUState: fn(fmi3Instance, *const fmi3Byte, usize, *mut fmi3FMUState) -> fmi3Status;
    get_directional_derivative: fmi3GetDirectionalDerivative: fn(fmi3Instance, Vr, usize, Vr, usize, *const f64, usize, *mut f64, usize) -> fmi3Status;
    get_output_derivatives: fmi3GetOutputDerivatives: fn(fmi3Instance, Vr, usize, *const i32, *mut f64, usize) -> fmi3Status;
    do_step: fmi3DoStep: fn(fmi3Instance, f64, f64, fmi3Boolean, *mut bool, *mut bool, *mut bool, *mut f64) -> fmi3Status;
}

/// A Float64 or Int32 variable of the XML.
#[derive(Clone, Debug)]
pub struct Var3 {
    pub name: String,
    pub vr: u32,
    pub causality: String,
    /// 3 for an array of dimension 3, else 1.
    pub len: usize,
    /// For a state derivative, the state's value reference (read by the
    /// fuzz harness, not by afsmc-xhost).
    #[allow(dead_code)]
    pub derivative: Option<u32>,
}

/// A packaged FMI 3.0 FMU opened for calls: its library stays loaded as
/// long as this value lives.
pub struct Loaded3 {
    pub api: Api3,
    pub token: CString,
    pub id: String,
    /// Every Float64 and Int32 variable of the XML.
    pub vars: Vec<Var3>,
    _dir: PathBuf,
    _lib: libloading::Library,
}

impl Loaded3 {
    pub fn vr(&self, name: &str) -> Result<u32, String> {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.vr)
            .ok_or(format!("{}: no variable {name}", self.id))
    }

    /// The Float64 outputs: their value references and how many values
    /// they hold together.
    pub fn float64_outputs(&self) -> (Vec<u32>, usize) {
        let outs: Vec<&Var3> = self
            .vars
            .iter()
            .filter(|v| v.causality == "output")
            .collect();
        (
            outs.iter().map(|v| v.vr).collect(),
            outs.iter().map(|v| v.len).sum(),
        )
    }
}

/// Every Float64 and Int32 variable of the XML (afsmc's layout: a
/// variable's `<Dimension>` is its only child).
pub fn variables(xml: &str) -> Vec<Var3> {
    let attr = |tag: &str, key: &str| -> Option<String> {
        let k = format!(" {key}=\"");
        let at = tag.find(&k)? + k.len();
        Some(tag[at..at + tag[at..].find('"')?].to_owned())
    };
    let mut out = Vec::new();
    for ty in ["Float64", "Int32"] {
        for (at, _) in xml.match_indices(&format!("<{ty} ")) {
            let rest = &xml[at..];
            let tag = &rest[..rest.find('>').unwrap_or(rest.len())];
            let body = if tag.ends_with('/') {
                ""
            } else {
                &rest[..rest.find(&format!("</{ty}>")).unwrap_or(rest.len())]
            };
            let vr = attr(tag, "valueReference").and_then(|v| v.parse().ok());
            if let (Some(name), Some(vr)) = (attr(tag, "name"), vr) {
                out.push(Var3 {
                    name,
                    vr,
                    causality: attr(tag, "causality").unwrap_or_else(|| "local".into()),
                    derivative: attr(tag, "derivative").and_then(|d| d.parse().ok()),
                    len: if body.contains("<Dimension start=\"3\"") {
                        3
                    } else {
                        1
                    },
                });
            }
        }
    }
    out
}

/// Unpacks `fmu` (its XML and this platform's library) under `scratch` and
/// loads the library.
pub fn load_fmu3(fmu: &Path, scratch: &Path) -> Result<Loaded3, String> {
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
    if attr("fmiVersion")? != "3.0" {
        return Err(format!("{}: not an FMI 3.0 archive", fmu.display()));
    }
    let token = attr("instantiationToken")?;
    let id = attr("modelIdentifier")?;
    let (platform, suffix) = PLATFORM3;
    let so = read(&format!("binaries/{platform}/{id}.{suffix}"))?;
    let dir = scratch.join(format!("fmi3-{id}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let so_path = dir.join(format!("{id}.{suffix}"));
    std::fs::write(&so_path, so).map_err(|e| e.to_string())?;
    // SAFETY: our own FMU library; its initialisers have no preconditions.
    let lib = unsafe { libloading::Library::new(&so_path) }.map_err(|e| e.to_string())?;
    // SAFETY: an FMI 3.0 library of this project (signatures checked by
    // tests/abi_signatures3.rs).
    let api = unsafe { Api3::from_library(&lib) }.map_err(|e| format!("{id}: {e}"))?;
    Ok(Loaded3 {
        api,
        token: CString::new(token).map_err(|e| e.to_string())?,
        vars: variables(&xml),
        id,
        _dir: dir,
        _lib: lib,
    })
}

/// Prints the FMU's messages to stderr, where the test shows them.
unsafe extern "C" fn print_message(
    _env: *mut std::ffi::c_void,
    status: fmi3Status,
    category: *const c_char,
    message: *const c_char,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: a NUL-terminated string valid for the call (the
            // standard's contract with the FMU).
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    eprintln!("[{status}] {}: {}", text(category), text(message));
}

fn check(s: fmi3Status, what: &str) -> Result<(), String> {
    if s == fmi3OK {
        Ok(())
    } else {
        Err(format!("{what} returned status {s}"))
    }
}

/// One instance; freed on drop.
pub struct Inst3<'a> {
    api: &'a Api3,
    pub inst: fmi3Instance,
}

impl<'a> Inst3<'a> {
    pub fn new(f: &'a Loaded3, name: &str) -> Result<Inst3<'a>, String> {
        Inst3::with_token(f, name, &f.token)?.ok_or(format!(
            "{}: fmi3InstantiateCoSimulation returned NULL",
            f.id
        ))
    }

    /// An instance made with `token`; `None` when the FMU refuses it.
    pub fn with_token(
        f: &'a Loaded3,
        name: &str,
        token: &CStr,
    ) -> Result<Option<Inst3<'a>>, String> {
        let name = CString::new(name).map_err(|e| e.to_string())?;
        // SAFETY: valid strings; a NULL resource path and no required
        // intermediate variables; the logger is a plain function.
        let inst = unsafe {
            (f.api.instantiate_cs)(
                name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                Some(print_message),
                None,
            )
        };
        Ok((!inst.is_null()).then_some(Inst3 { api: &f.api, inst }))
    }

    /// fmi3InstantiateModelExchange; `None` when the FMU refuses it.
    pub fn new_me(f: &'a Loaded3, name: &str) -> Result<Option<Inst3<'a>>, String> {
        let name = CString::new(name).map_err(|e| e.to_string())?;
        // SAFETY: valid strings; a NULL resource path; the logger is a
        // plain function.
        let inst = unsafe {
            (f.api.instantiate_me)(
                name.as_ptr(),
                f.token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                std::ptr::null_mut(),
                Some(print_message),
            )
        };
        Ok((!inst.is_null()).then_some(Inst3 { api: &f.api, inst }))
    }

    pub fn init(&self, t0: f64) -> Result<(), String> {
        // SAFETY: a live instance of this API.
        unsafe {
            check(
                (self.api.enter_initialization_mode)(self.inst, false, 0.0, t0, false, 0.0),
                "fmi3EnterInitializationMode",
            )?;
            check(
                (self.api.exit_initialization_mode)(self.inst),
                "fmi3ExitInitializationMode",
            )
        }
    }

    /// fmi3GetFloat64 of `vrs` into `out`, whose length is `nValues`.
    pub fn get_status(&self, vrs: &[u32], out: &mut [f64]) -> fmi3Status {
        // SAFETY: both arrays of the lengths passed.
        unsafe {
            (self.api.get_float64)(
                self.inst,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        }
    }

    pub fn get(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        check(self.get_status(vrs, out), "fmi3GetFloat64")
    }

    pub fn set(&self, vrs: &[u32], v: &[f64]) -> Result<(), String> {
        // SAFETY: both arrays of the lengths passed.
        let s = unsafe {
            (self.api.set_float64)(self.inst, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len())
        };
        check(s, "fmi3SetFloat64")
    }

    pub fn step_status(&self, t: f64, h: f64) -> fmi3Status {
        let (mut event, mut term, mut early, mut last) = (false, false, false, 0.0);
        // SAFETY: a live instance; the outputs are locals.
        unsafe {
            (self.api.do_step)(
                self.inst, t, h, true, &mut event, &mut term, &mut early, &mut last,
            )
        }
    }

    pub fn step(&self, t: f64, h: f64) -> Result<(), String> {
        check(self.step_status(t, h), "fmi3DoStep")
    }

    pub fn reset(&self) -> Result<(), String> {
        // SAFETY: a live instance.
        check(unsafe { (self.api.reset)(self.inst) }, "fmi3Reset")
    }

    pub fn terminate(&self) -> Result<(), String> {
        // SAFETY: a live instance.
        check(unsafe { (self.api.terminate)(self.inst) }, "fmi3Terminate")
    }

    /// fmi3GetFMUState into a new handle.
    pub fn get_state(&self) -> Result<fmi3FMUState, String> {
        let mut state = std::ptr::null_mut();
        // SAFETY: a live instance; the handle slot is a local, NULL.
        check(
            unsafe { (self.api.get_fmu_state)(self.inst, &mut state) },
            "fmi3GetFMUState",
        )?;
        Ok(state)
    }

    pub fn set_state(&self, state: fmi3FMUState) -> Result<(), String> {
        // SAFETY: a handle of this instance's library.
        check(
            unsafe { (self.api.set_fmu_state)(self.inst, state) },
            "fmi3SetFMUState",
        )
    }

    pub fn free_state(&self, mut state: fmi3FMUState) -> Result<(), String> {
        // SAFETY: a handle of this instance's library, not used afterwards.
        check(
            unsafe { (self.api.free_fmu_state)(self.inst, &mut state) },
            "fmi3FreeFMUState",
        )
    }

    /// The serialized bytes of `state`.
    pub fn serialize(&self, state: fmi3FMUState) -> Result<Vec<u8>, String> {
        let mut size = 0;
        // SAFETY: a handle of this library; `size` a local; the buffer as
        // long as the size passed.
        unsafe {
            check(
                (self.api.serialized_size)(self.inst, state, &mut size),
                "fmi3SerializedFMUStateSize",
            )?;
            let mut bytes = vec![0u8; size];
            check(
                (self.api.serialize)(self.inst, state, bytes.as_mut_ptr(), size),
                "fmi3SerializeFMUState",
            )?;
            Ok(bytes)
        }
    }

    /// A new handle holding the state of `bytes`.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<fmi3FMUState, String> {
        let mut state = std::ptr::null_mut();
        // SAFETY: the bytes as long as the length passed; the slot a local.
        check(
            unsafe { (self.api.deserialize)(self.inst, bytes.as_ptr(), bytes.len(), &mut state) },
            "fmi3DeserializeFMUState",
        )?;
        Ok(state)
    }
}

impl Drop for Inst3<'_> {
    fn drop(&mut self) {
        // SAFETY: a live instance, not used afterwards; fmi3FreeInstance is
        // allowed in every state.
        unsafe { (self.api.free_instance)(self.inst) }
    }
}

/// Values a step in [`closed_loop3`]'s trace: X, q, I, u, e, as
/// `fmi_host::TRACE_WIDTH`.
pub const TRACE_WIDTH3: usize = 15;

/// The AfsmcController + ArmPlant loop of `fmi_host::closed_loop` through
/// the FMI 3.0 libraries: Gauss-Seidel at `h`, the controller first on the
/// plant's outputs, then the plant on the command; every signal at every
/// step, in the FMI 2.0 trace's order.
pub fn closed_loop3(
    plant: &Loaded3,
    ctrl: &Loaded3,
    seconds: f64,
    h: f64,
) -> Result<Vec<f64>, String> {
    let p = Inst3::new(plant, "plant")?;
    let c = Inst3::new(ctrl, "controller")?;
    p.init(0.0)?;
    c.init(0.0)?;
    let (px, pq, pi, pu) = (
        plant.vr("X")?,
        plant.vr("q")?,
        plant.vr("I")?,
        plant.vr("u")?,
    );
    let (cx, cq, ci) = (ctrl.vr("X")?, ctrl.vr("q")?, ctrl.vr("I")?);
    let (cu, ce) = (ctrl.vr("u")?, ctrl.vr("e")?);
    let n = (seconds / h).round() as u64;
    let mut trace = Vec::with_capacity(n as usize * TRACE_WIDTH3);
    let (mut x, mut q, mut i, mut u, mut e) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    for k in 0..n {
        let t = k as f64 * h;
        p.get(&[px], &mut x)?;
        p.get(&[pq], &mut q)?;
        p.get(&[pi], &mut i)?;
        c.set(&[cx], &x)?;
        c.set(&[cq], &q)?;
        c.set(&[ci], &i)?;
        c.step(t, h)
            .map_err(|m| format!("controller at t = {t}: {m}"))?;
        c.get(&[cu], &mut u)?;
        c.get(&[ce], &mut e)?;
        p.set(&[pu], &u)?;
        p.step(t, h).map_err(|m| format!("plant at t = {t}: {m}"))?;
        for v in [&x, &q, &i, &u, &e] {
            trace.extend_from_slice(v);
        }
    }
    Ok(trace)
}

/// [`MeSlave`] over an FMI 3.0 Model Exchange instance: the FMI 2.0 one's
/// calls in FMI 3.0 (arrays by one value reference each).
pub struct Me3<'a> {
    pub inst: Inst3<'a>,
    f: &'a Loaded3,
    nx: usize,
    nz: usize,
    u: u32,
    derivatives: [u32; 4],
}

impl<'a> Me3<'a> {
    /// fmi3InstantiateModelExchange, the plan's parameters set,
    /// Initialization Mode at its `t0`, exit: the instance is then in
    /// Event Mode.
    pub fn new(f: &'a Loaded3, name: &str, plan: &Plan) -> Result<Me3<'a>, String> {
        let inst = Inst3::new_me(f, name)?.ok_or(format!(
            "{}: fmi3InstantiateModelExchange returned NULL",
            f.id
        ))?;
        for &(name, v) in plan.integers {
            let vr = f.vr(name)?;
            // SAFETY: a live instance; one value reference, one value.
            let s = unsafe { (f.api.set_int32)(inst.inst, &vr, 1, &v, 1) };
            check(s, "fmi3SetInt32")?;
        }
        inst.init(plan.t0)?;
        let (mut nx, mut nz) = (0, 0);
        // SAFETY: a live instance; the outputs are locals.
        unsafe {
            check(
                (f.api.get_number_of_continuous_states)(inst.inst, &mut nx),
                "fmi3GetNumberOfContinuousStates",
            )?;
            check(
                (f.api.get_number_of_event_indicators)(inst.inst, &mut nz),
                "fmi3GetNumberOfEventIndicators",
            )?;
        }
        Ok(Me3 {
            u: f.vr("u")?,
            derivatives: [
                f.vr("der(q)")?,
                f.vr("der(qd)")?,
                f.vr("der(I)")?,
                f.vr("der(xi)")?,
            ],
            inst,
            f,
            nx,
            nz,
        })
    }

    fn api(&self) -> &Api3 {
        &self.f.api
    }
}

impl MeSlave for Me3<'_> {
    type State = fmi3FMUState;
    fn nx(&self) -> usize {
        self.nx
    }
    fn nz(&self) -> usize {
        self.nz
    }
    fn set_inputs(&self, u: &[f64; 3]) -> Result<(), String> {
        self.inst.set(&[self.u], u)
    }
    fn set_time(&self, t: f64) -> Result<(), String> {
        // SAFETY: a live Model Exchange instance of this library.
        check(
            unsafe { (self.api().set_time)(self.inst.inst, t) },
            "fmi3SetTime",
        )
    }
    fn set_states(&self, x: &[f64]) -> Result<(), String> {
        // SAFETY: a live instance; the array as long as passed.
        check(
            unsafe { (self.api().set_continuous_states)(self.inst.inst, x.as_ptr(), x.len()) },
            "fmi3SetContinuousStates",
        )
    }
    fn states(&self, x: &mut [f64]) -> Result<(), String> {
        // SAFETY: a live instance; the array as long as passed.
        check(
            unsafe { (self.api().get_continuous_states)(self.inst.inst, x.as_mut_ptr(), x.len()) },
            "fmi3GetContinuousStates",
        )
    }
    fn derivatives(&self, dx: &mut [f64]) -> Result<(), String> {
        // SAFETY: a live instance; the array as long as passed.
        check(
            unsafe {
                (self.api().get_continuous_state_derivatives)(
                    self.inst.inst,
                    dx.as_mut_ptr(),
                    dx.len(),
                )
            },
            "fmi3GetContinuousStateDerivatives",
        )
    }
    fn indicators(&self, z: &mut [f64]) -> Result<(), String> {
        // SAFETY: a live instance; the array as long as passed.
        check(
            unsafe { (self.api().get_event_indicators)(self.inst.inst, z.as_mut_ptr(), z.len()) },
            "fmi3GetEventIndicators",
        )
    }
    fn nominals(&self, x: &mut [f64]) -> Result<(), String> {
        // SAFETY: a live instance; the array as long as passed.
        check(
            unsafe { (self.api().get_nominals)(self.inst.inst, x.as_mut_ptr(), x.len()) },
            "fmi3GetNominalsOfContinuousStates",
        )
    }
    fn jacobian_column(&self, known: &str, k: usize, out: &mut [f64]) -> Result<(), String> {
        let known = [self.f.vr(known)?];
        let mut seed = [0.0; 3];
        seed[k] = 1.0;
        // SAFETY: a live instance; every array as long as passed.
        check(
            unsafe {
                (self.api().get_directional_derivative)(
                    self.inst.inst,
                    self.derivatives.as_ptr(),
                    self.derivatives.len(),
                    known.as_ptr(),
                    1,
                    seed.as_ptr(),
                    3,
                    out.as_mut_ptr(),
                    out.len(),
                )
            },
            "fmi3GetDirectionalDerivative",
        )
    }
    fn enter_event_mode(&self) -> Result<(), String> {
        // SAFETY: a live instance.
        check(
            unsafe { (self.api().enter_event_mode)(self.inst.inst) },
            "fmi3EnterEventMode",
        )
    }
    fn update_discrete_states(&self) -> Result<Events, String> {
        let (mut needed, mut terminate, mut nominals, mut states, mut defined, mut next) =
            (true, true, true, true, true, f64::NAN);
        // SAFETY: a live instance; the outputs are locals.
        check(
            unsafe {
                (self.api().update_discrete_states)(
                    self.inst.inst,
                    &mut needed,
                    &mut terminate,
                    &mut nominals,
                    &mut states,
                    &mut defined,
                    &mut next,
                )
            },
            "fmi3UpdateDiscreteStates",
        )?;
        Ok(Events {
            needed,
            terminate,
            states_changed: states,
            next: defined.then_some(next),
        })
    }
    fn enter_continuous_time_mode(&self) -> Result<(), String> {
        // SAFETY: a live instance.
        check(
            unsafe { (self.api().enter_continuous_time_mode)(self.inst.inst) },
            "fmi3EnterContinuousTimeMode",
        )
    }
    fn completed_integrator_step(&self) -> Result<bool, String> {
        let (mut enter, mut terminate) = (true, true);
        // SAFETY: a live instance; the outputs are locals.
        check(
            unsafe {
                (self.api().completed_integrator_step)(
                    self.inst.inst,
                    true,
                    &mut enter,
                    &mut terminate,
                )
            },
            "fmi3CompletedIntegratorStep",
        )?;
        if terminate {
            return Err("fmi3CompletedIntegratorStep asked to terminate".into());
        }
        Ok(enter)
    }
    fn get_state(&self) -> Result<fmi3FMUState, String> {
        self.inst.get_state()
    }
    fn set_state(&self, st: fmi3FMUState) -> Result<(), String> {
        self.inst.set_state(st)
    }
    fn copy_state(&self, st: fmi3FMUState) -> Result<fmi3FMUState, String> {
        self.inst.deserialize(&self.inst.serialize(st)?)
    }
    fn free_state(&self, st: fmi3FMUState) -> Result<(), String> {
        self.inst.free_state(st)
    }
}
