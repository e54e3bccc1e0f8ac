//! A small FMI 3.0 importer by dlopen / LoadLibrary, with the standard's C
//! types as `afsmc_fmi3::ctypes` writes them (checked against the headers
//! by tests/abi_signatures3.rs) and no bindgen, so that it cross-builds:
//! afsmc-xhost (crates/xhost) runs the FMI 3.0 closed loop with it under
//! Wine and qemu-user for tests/cross_platform.rs.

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

type InstantiateCs = unsafe extern "C" fn(
    fmi3String,
    fmi3String,
    fmi3String,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    *const fmi3ValueReference,
    usize,
    fmi3InstanceEnvironment,
    fmi3LogMessageCallback,
    fmi3IntermediateUpdateCallback,
) -> fmi3Instance;
type EnterInit =
    unsafe extern "C" fn(fmi3Instance, fmi3Boolean, f64, f64, fmi3Boolean, f64) -> fmi3Status;
type Simple = unsafe extern "C" fn(fmi3Instance) -> fmi3Status;
type GetF64 = unsafe extern "C" fn(fmi3Instance, *const u32, usize, *mut f64, usize) -> fmi3Status;
type SetF64 =
    unsafe extern "C" fn(fmi3Instance, *const u32, usize, *const f64, usize) -> fmi3Status;
type DoStep = unsafe extern "C" fn(
    fmi3Instance,
    f64,
    f64,
    fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut f64,
) -> fmi3Status;
type Free = unsafe extern "C" fn(fmi3Instance);

/// The functions the loop needs, resolved from the library.
pub struct Api3 {
    instantiate: InstantiateCs,
    enter_init: EnterInit,
    exit_init: Simple,
    get_f64: GetF64,
    set_f64: SetF64,
    do_step: DoStep,
    terminate: Simple,
    free: Free,
}

/// A packaged FMI 3.0 FMU opened for calls: its library stays loaded as
/// long as this value lives.
pub struct Loaded3 {
    pub api: Api3,
    pub token: CString,
    pub id: String,
    /// (name, value reference) of every variable of the XML.
    vars: Vec<(String, u32)>,
    _dir: PathBuf,
    _lib: libloading::Library,
}

impl Loaded3 {
    pub fn vr(&self, name: &str) -> Result<u32, String> {
        self.vars
            .iter()
            .find(|(n, _)| n == name)
            .map(|&(_, vr)| vr)
            .ok_or(format!("{}: no variable {name}", self.id))
    }
}

/// The (name, valueReference) of every Float64 and Int32 variable of the XML.
fn variables(xml: &str) -> Vec<(String, u32)> {
    let attr = |tag: &str, key: &str| -> Option<String> {
        let k = format!(" {key}=\"");
        let at = tag.find(&k)? + k.len();
        Some(tag[at..at + tag[at..].find('"')?].to_owned())
    };
    let mut out = Vec::new();
    for open in ["<Float64 ", "<Int32 "] {
        for (at, _) in xml.match_indices(open) {
            let tag = &xml[at..];
            let tag = &tag[..tag.find('>').unwrap_or(tag.len())];
            if let (Some(n), Some(vr)) = (
                attr(tag, "name"),
                attr(tag, "valueReference").and_then(|v| v.parse().ok()),
            ) {
                out.push((n, vr));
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
    // SAFETY: the names are the standard's and the types its typedefs
    // (tests/abi_signatures3.rs checks the library's against them).
    let api = unsafe {
        let sym = |name: &[u8]| {
            lib.get::<unsafe extern "C" fn()>(name)
                .map(|s| *s)
                .map_err(|e| format!("{}: {e}", String::from_utf8_lossy(name)))
        };
        Api3 {
            instantiate: std::mem::transmute::<unsafe extern "C" fn(), InstantiateCs>(sym(
                b"fmi3InstantiateCoSimulation",
            )?),
            enter_init: std::mem::transmute::<unsafe extern "C" fn(), EnterInit>(sym(
                b"fmi3EnterInitializationMode",
            )?),
            exit_init: std::mem::transmute::<unsafe extern "C" fn(), Simple>(sym(
                b"fmi3ExitInitializationMode",
            )?),
            get_f64: std::mem::transmute::<unsafe extern "C" fn(), GetF64>(sym(b"fmi3GetFloat64")?),
            set_f64: std::mem::transmute::<unsafe extern "C" fn(), SetF64>(sym(b"fmi3SetFloat64")?),
            do_step: std::mem::transmute::<unsafe extern "C" fn(), DoStep>(sym(b"fmi3DoStep")?),
            terminate: std::mem::transmute::<unsafe extern "C" fn(), Simple>(sym(
                b"fmi3Terminate",
            )?),
            free: std::mem::transmute::<unsafe extern "C" fn(), Free>(sym(b"fmi3FreeInstance")?),
        }
    };
    Ok(Loaded3 {
        api,
        token: CString::new(token).map_err(|e| e.to_string())?,
        id,
        vars: variables(&xml),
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
    // SAFETY: NUL-terminated strings valid for the call (the standard's
    // contract with the FMU).
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    eprintln!("[{status}] {}: {}", text(category), text(message));
}

/// One instance; freed on drop.
pub struct Inst3<'a> {
    api: &'a Api3,
    inst: fmi3Instance,
}

fn check(s: fmi3Status, what: &str) -> Result<(), String> {
    if s == fmi3OK {
        Ok(())
    } else {
        Err(format!("{what} returned status {s}"))
    }
}

impl<'a> Inst3<'a> {
    pub fn new(f: &'a Loaded3, name: &str) -> Result<Inst3<'a>, String> {
        let name = CString::new(name).map_err(|e| e.to_string())?;
        // SAFETY: valid strings; a NULL resource path and no required
        // intermediate variables; the logger is a plain function.
        let inst = unsafe {
            (f.api.instantiate)(
                name.as_ptr(),
                f.token.as_ptr(),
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
        if inst.is_null() {
            return Err(format!(
                "{}: fmi3InstantiateCoSimulation returned NULL",
                f.id
            ));
        }
        Ok(Inst3 { api: &f.api, inst })
    }

    pub fn init(&self, t0: f64) -> Result<(), String> {
        // SAFETY: a live instance of this API.
        unsafe {
            check(
                (self.api.enter_init)(self.inst, false, 0.0, t0, false, 0.0),
                "fmi3EnterInitializationMode",
            )?;
            check(
                (self.api.exit_init)(self.inst),
                "fmi3ExitInitializationMode",
            )
        }
    }

    /// The array `vr` of three elements.
    pub fn get3(&self, vr: u32, out: &mut [f64; 3]) -> Result<(), String> {
        // SAFETY: one reference, three values, as the arrays hold.
        check(
            unsafe { (self.api.get_f64)(self.inst, &vr, 1, out.as_mut_ptr(), 3) },
            "fmi3GetFloat64",
        )
    }

    pub fn set3(&self, vr: u32, v: &[f64; 3]) -> Result<(), String> {
        // SAFETY: as in `get3`.
        check(
            unsafe { (self.api.set_f64)(self.inst, &vr, 1, v.as_ptr(), 3) },
            "fmi3SetFloat64",
        )
    }

    pub fn step(&self, t: f64, h: f64) -> Result<(), String> {
        let (mut event, mut term, mut early, mut last) = (false, false, false, 0.0);
        // SAFETY: a live instance; the outputs are locals.
        check(
            unsafe {
                (self.api.do_step)(
                    self.inst, t, h, true, &mut event, &mut term, &mut early, &mut last,
                )
            },
            "fmi3DoStep",
        )
    }
}

impl Drop for Inst3<'_> {
    fn drop(&mut self) {
        // SAFETY: a live instance, not used afterwards.
        unsafe {
            (self.api.terminate)(self.inst);
            (self.api.free)(self.inst);
        }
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
    let (cx, cq, ci, cu, ce) = (
        ctrl.vr("X")?,
        ctrl.vr("q")?,
        ctrl.vr("I")?,
        ctrl.vr("u")?,
        ctrl.vr("e")?,
    );
    let n = (seconds / h).round() as u64;
    let mut trace = Vec::with_capacity(n as usize * TRACE_WIDTH3);
    let (mut x, mut q, mut i, mut u, mut e) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    for k in 0..n {
        let t = k as f64 * h;
        p.get3(px, &mut x)?;
        p.get3(pq, &mut q)?;
        p.get3(pi, &mut i)?;
        c.set3(cx, &x)?;
        c.set3(cq, &q)?;
        c.set3(ci, &i)?;
        c.step(t, h)
            .map_err(|m| format!("controller at t = {t}: {m}"))?;
        c.get3(cu, &mut u)?;
        c.get3(ce, &mut e)?;
        p.set3(pu, &u)?;
        p.step(t, h).map_err(|m| format!("plant at t = {t}: {m}"))?;
        for v in [&x, &q, &i, &u, &e] {
            trace.extend_from_slice(v);
        }
    }
    Ok(trace)
}
