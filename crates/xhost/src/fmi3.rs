//! The FMI 3.0 part of afsmc-xhost (issue 15): each `build/fmi3/<Id>.fmu`'s
//! binary of this platform (FMI 3.0 platform tuple) loaded as a plain C
//! host does, a few refusals checked, an FMU state round trip, and each FMU
//! run alone for 2 s at 1 ms with its default inputs, every Float64 output
//! recorded every 100 steps (tag `fmi3-<Id>`), for tests/cross_platform.rs
//! to compare across platforms bit for bit.
//!
//! The standard's C types are written here for the few functions used
//! (fmi3FunctionTypes.h, 3.0.2): this importer depends on no FMU crate.
#![allow(non_camel_case_types)]

use std::ffi::{c_char, c_uint, c_void, CString};
use std::path::Path;

type Inst = *mut c_void;
type Status = c_uint;
const OK: Status = 0;
const ERROR: Status = 3;
type LogCb = Option<unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char)>;
type InstantiateCS = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    bool,
    bool,
    bool,
    bool,
    *const u32,
    usize,
    *mut c_void,
    LogCb,
    *mut c_void,
) -> Inst;
type EnterInit = unsafe extern "C" fn(Inst, bool, f64, f64, bool, f64) -> Status;
type OneArg = unsafe extern "C" fn(Inst) -> Status;
type Free = unsafe extern "C" fn(Inst);
type GetF64 = unsafe extern "C" fn(Inst, *const u32, usize, *mut f64, usize) -> Status;
type DoStep =
    unsafe extern "C" fn(Inst, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> Status;
type GetState = unsafe extern "C" fn(Inst, *mut *mut c_void) -> Status;
type SetState = unsafe extern "C" fn(Inst, *mut c_void) -> Status;
type FreeState = unsafe extern "C" fn(Inst, *mut *mut c_void) -> Status;
type StateSize = unsafe extern "C" fn(Inst, *mut c_void, *mut usize) -> Status;
type Serialize = unsafe extern "C" fn(Inst, *mut c_void, *mut u8, usize) -> Status;
type Deserialize = unsafe extern "C" fn(Inst, *const u8, usize, *mut *mut c_void) -> Status;

unsafe extern "C" fn quiet(_: *mut c_void, _: Status, _: *const c_char, _: *const c_char) {}

/// The FMI 3.0 platform tuple (2_5) of this build.
#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
const TUPLE: (&str, &str) = ("x86_64-linux", "so");
#[cfg(all(target_os = "windows", target_arch = "x86_64"))]
const TUPLE: (&str, &str) = ("x86_64-windows", "dll");
#[cfg(all(target_os = "linux", target_arch = "aarch64"))]
const TUPLE: (&str, &str) = ("aarch64-linux", "so");

/// The token and the Float64 outputs (value references, number of values)
/// of a description written one variable a line (as afsmc writes it).
fn describe(xml: &str) -> Result<(String, Vec<u32>, usize), String> {
    let token = xml
        .split("instantiationToken=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .ok_or("no instantiationToken")?
        .to_owned();
    let lines: Vec<&str> = xml.lines().collect();
    let (mut vrs, mut n) = (Vec::new(), 0);
    for (i, l) in lines.iter().enumerate() {
        let l = l.trim_start();
        if l.starts_with("<Float64 ") && l.contains("causality=\"output\"") {
            let vr = l
                .split("valueReference=\"")
                .nth(1)
                .and_then(|r| r.split('"').next())
                .and_then(|v| v.parse::<u32>().ok())
                .ok_or("valueReference")?;
            let array = !l.ends_with("/>")
                && lines
                    .get(i + 1)
                    .is_some_and(|d| d.contains("<Dimension start=\"3\""));
            vrs.push(vr);
            n += if array { 3 } else { 1 };
        }
    }
    Ok((token, vrs, n))
}

/// Runs the FMI 3.0 checks of `ids` and appends their records to `out`.
pub fn run(out: &mut String, build: &Path, ids: &[&str]) -> Result<(), String> {
    let scratch = std::env::temp_dir().join("afsmc-xhost-fmi3");
    std::fs::create_dir_all(&scratch).map_err(|e| e.to_string())?;
    for id in ids {
        let fmu = build.join("fmi3").join(format!("{id}.fmu"));
        let file = std::fs::File::open(&fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| e.to_string())?;
        let mut xml = String::new();
        std::io::Read::read_to_string(
            &mut zip
                .by_name("modelDescription.xml")
                .map_err(|e| e.to_string())?,
            &mut xml,
        )
        .map_err(|e| e.to_string())?;
        let (token, outs, n) = describe(&xml)?;
        let name = format!("binaries/{}/{id}.{}", TUPLE.0, TUPLE.1);
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(
            &mut zip.by_name(&name).map_err(|e| format!("{name}: {e}"))?,
            &mut bytes,
        )
        .map_err(|e| e.to_string())?;
        let lib_path = scratch.join(format!("{id}.{}", TUPLE.1));
        std::fs::write(&lib_path, bytes).map_err(|e| e.to_string())?;
        // SAFETY: an FMI 3.0 library; each symbol is looked up with the
        // header's type; the instance is used by this thread only, every
        // buffer is as long as the length passed beside it.
        unsafe {
            let lib = libloading::Library::new(&lib_path).map_err(|e| e.to_string())?;
            macro_rules! sym {
                ($t:ty, $n:literal) => {
                    *lib.get::<$t>(concat!($n, "\0").as_bytes())
                        .map_err(|e| format!("{id}: {}: {e}", $n))?
                };
            }
            let inst: InstantiateCS = sym!(InstantiateCS, "fmi3InstantiateCoSimulation");
            let enter: EnterInit = sym!(EnterInit, "fmi3EnterInitializationMode");
            let exit: OneArg = sym!(OneArg, "fmi3ExitInitializationMode");
            let terminate: OneArg = sym!(OneArg, "fmi3Terminate");
            let free: Free = sym!(Free, "fmi3FreeInstance");
            let get: GetF64 = sym!(GetF64, "fmi3GetFloat64");
            let step: DoStep = sym!(DoStep, "fmi3DoStep");
            let get_state: GetState = sym!(GetState, "fmi3GetFMUState");
            let set_state: SetState = sym!(SetState, "fmi3SetFMUState");
            let free_state: FreeState = sym!(FreeState, "fmi3FreeFMUState");
            let size: StateSize = sym!(StateSize, "fmi3SerializedFMUStateSize");
            let ser: Serialize = sym!(Serialize, "fmi3SerializeFMUState");
            let de: Deserialize = sym!(Deserialize, "fmi3DeserializeFMUState");
            let cname = CString::new("xhost3").unwrap();
            let bad = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
            let tok = CString::new(token).unwrap();
            let null = std::ptr::null_mut();
            let new = |t: &CString| {
                inst(
                    cname.as_ptr(),
                    t.as_ptr(),
                    std::ptr::null(),
                    false,
                    false,
                    false,
                    false,
                    std::ptr::null(),
                    0,
                    null,
                    Some(quiet),
                    null,
                )
            };
            if !new(&bad).is_null() {
                return Err(format!("{id}: a wrong instantiation token was accepted"));
            }
            let c = new(&tok);
            if c.is_null() {
                return Err(format!("{id}: fmi3InstantiateCoSimulation returned NULL"));
            }
            let check = |s: Status, what: &str| {
                if s == OK {
                    Ok(())
                } else {
                    Err(format!("{id}: {what} answered {s}"))
                }
            };
            check(
                enter(c, false, 0.0, 0.0, false, 0.0),
                "fmi3EnterInitializationMode",
            )?;
            check(exit(c), "fmi3ExitInitializationMode")?;
            let mut v = vec![0.0; n];
            if get(c, outs.as_ptr(), outs.len(), v.as_mut_ptr(), n + 1) != ERROR {
                return Err(format!("{id}: a wrong nValues was not refused"));
            }
            // The refusal moved the instance to Terminated: restart it.
            let reset: OneArg = sym!(OneArg, "fmi3Reset");
            check(reset(c), "fmi3Reset")?;
            check(
                enter(c, false, 0.0, 0.0, false, 0.0),
                "fmi3EnterInitializationMode",
            )?;
            check(exit(c), "fmi3ExitInitializationMode")?;
            let (mut e, mut t, mut r, mut last) = (false, false, false, 0.0);
            let mut state = null;
            let mut first = Vec::new();
            for k in 0..2000 {
                if k == 1000 {
                    check(get_state(c, &mut state), "fmi3GetFMUState")?;
                }
                check(
                    step(
                        c,
                        k as f64 * 1e-3,
                        1e-3,
                        true,
                        &mut e,
                        &mut t,
                        &mut r,
                        &mut last,
                    ),
                    "fmi3DoStep",
                )?;
                if k % 100 == 99 {
                    check(
                        get(c, outs.as_ptr(), outs.len(), v.as_mut_ptr(), n),
                        "fmi3GetFloat64",
                    )?;
                    crate::hex(out, &format!("fmi3-{id}"), k + 1, &v);
                    if k >= 1000 {
                        first.push(v.clone());
                    }
                }
            }
            // Back to t = 1 s through a serialized state: the same bits.
            let mut sz = 0;
            check(size(c, state, &mut sz), "fmi3SerializedFMUStateSize")?;
            let mut buf = vec![0u8; sz];
            check(ser(c, state, buf.as_mut_ptr(), sz), "fmi3SerializeFMUState")?;
            let mut back = null;
            check(
                de(c, buf.as_ptr(), sz, &mut back),
                "fmi3DeserializeFMUState",
            )?;
            check(set_state(c, back), "fmi3SetFMUState")?;
            let mut again = Vec::new();
            for k in 1000..2000 {
                check(
                    step(
                        c,
                        k as f64 * 1e-3,
                        1e-3,
                        true,
                        &mut e,
                        &mut t,
                        &mut r,
                        &mut last,
                    ),
                    "fmi3DoStep",
                )?;
                if k % 100 == 99 {
                    check(
                        get(c, outs.as_ptr(), outs.len(), v.as_mut_ptr(), n),
                        "fmi3GetFloat64",
                    )?;
                    again.push(v.clone());
                }
            }
            let bits = |x: &Vec<Vec<f64>>| -> Vec<u64> {
                x.iter().flatten().map(|v| v.to_bits()).collect()
            };
            if bits(&first) != bits(&again) {
                return Err(format!(
                    "{id}: the restored state does not continue bit for bit"
                ));
            }
            check(free_state(c, &mut back), "fmi3FreeFMUState")?;
            check(free_state(c, &mut state), "fmi3FreeFMUState")?;
            check(terminate(c), "fmi3Terminate")?;
            if step(c, 2.0, 1e-3, true, &mut e, &mut t, &mut r, &mut last) != ERROR {
                return Err(format!("{id}: fmi3DoStep in Terminated was not refused"));
            }
            free(c);
        }
    }
    Ok(())
}
