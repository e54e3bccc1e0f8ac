//! The closed loop of the paper's experiment from the FMU libraries through
//! the FMI 2.0 C ABI, in a plain Rust master (issue 6's headline figure,
//! docs/performance.md). Gauss-Seidel per communication step: plant outputs
//! -> controller inputs, controller doStep, command -> plant input, plant
//! doStep. The libraries are loaded with dlopen exactly as an importer
//! would; nothing of the crate's Rust API is used on the simulation path.
//!
//! ```text
//! cargo build --release -p fmu-arm-plant -p fmu-afsmc-controller -p fmu-torque-afsmc-controller
//! cargo run --release --example fmu_loop -- [--controller voltage|torque] [--t-end 10]
//!     [--step 1e-3] [--integrator 5] [--tol 1e-8] [--substeps 4] [--repeat 5]
//!     [--instances 1] [--lib-dir target/release]
//! ```
//!
//! Prints one JSON object: best and median wall time of one whole run
//! (instantiate .. free, per instance when `--instances` > 1: each thread
//! runs its own pair of instances), the real-time factor, and the largest
//! workspace tracking error over t >= 2 s as a sanity check.

use afsmc::fmi::ctypes as c;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::time::Instant;

extern "C" {
    fn dlopen(filename: *const c_char, flag: c_int) -> *mut c_void;
    fn dlsym(handle: *mut c_void, symbol: *const c_char) -> *mut c_void;
    fn dlerror() -> *const c_char;
}
const RTLD_NOW: c_int = 2;

// The C test logger (a real variadic function, crates/fmi2/c/capture_logger.c).
#[link(name = "afsmc_capture_logger", kind = "static")]
extern "C" {
    fn afsmc_capture_logger(
        env: c::fmi2ComponentEnvironment,
        instance: c::fmi2String,
        status: c::fmi2Status,
        category: c::fmi2String,
        message: c::fmi2String,
        ...
    );
}

type Instantiate = unsafe extern "C" fn(
    c::fmi2String,
    c::fmi2Type,
    c::fmi2String,
    c::fmi2String,
    *const c::fmi2CallbackFunctions,
    c::fmi2Boolean,
    c::fmi2Boolean,
) -> c::fmi2Component;
type Setup = unsafe extern "C" fn(
    c::fmi2Component,
    c::fmi2Boolean,
    c::fmi2Real,
    c::fmi2Real,
    c::fmi2Boolean,
    c::fmi2Real,
) -> c::fmi2Status;
type Plain = unsafe extern "C" fn(c::fmi2Component) -> c::fmi2Status;
type Free = unsafe extern "C" fn(c::fmi2Component);
type DoStep = unsafe extern "C" fn(
    c::fmi2Component,
    c::fmi2Real,
    c::fmi2Real,
    c::fmi2Boolean,
) -> c::fmi2Status;
type GetReal = unsafe extern "C" fn(
    c::fmi2Component,
    *const c::fmi2ValueReference,
    usize,
    *mut c::fmi2Real,
) -> c::fmi2Status;
type SetReal = unsafe extern "C" fn(
    c::fmi2Component,
    *const c::fmi2ValueReference,
    usize,
    *const c::fmi2Real,
) -> c::fmi2Status;
type SetInteger = unsafe extern "C" fn(
    c::fmi2Component,
    *const c::fmi2ValueReference,
    usize,
    *const c::fmi2Integer,
) -> c::fmi2Status;

/// The entry points of one FMU library.
#[derive(Clone, Copy)]
struct Lib {
    instantiate: Instantiate,
    setup: Setup,
    enter_init: Plain,
    exit_init: Plain,
    terminate: Plain,
    free: Free,
    do_step: DoStep,
    get_real: GetReal,
    set_real: SetReal,
    set_integer: SetInteger,
}

fn load(path: &str) -> Lib {
    let cpath = CString::new(path).unwrap();
    // SAFETY: dlopen/dlsym with NUL-terminated strings; every symbol is an
    // FMI 2.0 function whose C signature the type it is transmuted to
    // spells (tests/abi_signatures.rs checks the exports against the
    // standard's typedefs).
    unsafe {
        let h = dlopen(cpath.as_ptr(), RTLD_NOW);
        if h.is_null() {
            panic!("dlopen {path}: {:?}", CStr::from_ptr(dlerror()));
        }
        let sym = |name: &CStr| {
            let p = dlsym(h, name.as_ptr());
            assert!(!p.is_null(), "{path}: no symbol {name:?}");
            p
        };
        Lib {
            instantiate: std::mem::transmute::<*mut c_void, Instantiate>(sym(c"fmi2Instantiate")),
            setup: std::mem::transmute::<*mut c_void, Setup>(sym(c"fmi2SetupExperiment")),
            enter_init: std::mem::transmute::<*mut c_void, Plain>(sym(
                c"fmi2EnterInitializationMode",
            )),
            exit_init: std::mem::transmute::<*mut c_void, Plain>(sym(
                c"fmi2ExitInitializationMode",
            )),
            terminate: std::mem::transmute::<*mut c_void, Plain>(sym(c"fmi2Terminate")),
            free: std::mem::transmute::<*mut c_void, Free>(sym(c"fmi2FreeInstance")),
            do_step: std::mem::transmute::<*mut c_void, DoStep>(sym(c"fmi2DoStep")),
            get_real: std::mem::transmute::<*mut c_void, GetReal>(sym(c"fmi2GetReal")),
            set_real: std::mem::transmute::<*mut c_void, SetReal>(sym(c"fmi2SetReal")),
            set_integer: std::mem::transmute::<*mut c_void, SetInteger>(sym(c"fmi2SetInteger")),
        }
    }
}

fn guid(root: &str, id: &str) -> CString {
    let xml = std::fs::read_to_string(format!("{root}/modelDescription/{id}/modelDescription.xml"))
        .expect("modelDescription.xml");
    let start = xml.find("guid=\"").expect("guid") + 6;
    let end = start + xml[start..].find('"').unwrap();
    CString::new(&xml[start..end]).unwrap()
}

#[derive(Clone)]
struct Options {
    torque: bool,
    t_end: f64,
    step: f64,
    integrator: i32,
    tol: f64,
    substeps: i32,
    lib_dir: String,
    root: String,
}

fn ok(s: c::fmi2Status, what: &str) {
    assert!(s == c::fmi2OK, "{what}: status {s}");
}

/// One whole run; returns (wall seconds, max |e| over t >= 2 s in m).
fn run(plant: &Lib, ctrl: &Lib, o: &Options) -> (f64, f64) {
    let mut log = vec![0u8; 8192];
    let cb = c::fmi2CallbackFunctions {
        logger: Some(afsmc_capture_logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log.as_mut_ptr().cast(),
    };
    let (ctrl_id, ctrl_guid) = if o.torque {
        (
            "TorqueAfsmcController",
            guid(&o.root, "TorqueAfsmcController"),
        )
    } else {
        ("AfsmcController", guid(&o.root, "AfsmcController"))
    };
    let plant_guid = guid(&o.root, "ArmPlant");
    let res = CString::new(format!("file://{}/resources", o.root)).unwrap();
    // Value references from the committed modelDescription.xml files.
    let plant_out: [u32; 12] = [12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23]; // X, q, qd, I
    let plant_in: [u32; 3] = if o.torque { [3, 4, 5] } else { [0, 1, 2] }; // tau or u
    let (ctrl_in, ctrl_out, ctrl_e): ([u32; 6], [u32; 3], [u32; 3]) = if o.torque {
        ([0, 1, 2, 3, 4, 5], [15, 16, 17], [18, 19, 20]) // q, qd -> tau; Xd
    } else {
        ([0, 1, 2, 3, 4, 5], [15, 16, 17], [21, 22, 23]) // X, q -> u; e
    };
    let ctrl_in_i: [u32; 3] = [6, 7, 8]; // I (voltage controller)
    let t0 = Instant::now();
    let mut max_e: f64 = 0.0;
    // SAFETY: the calls follow the FMI 2.0 co-simulation sequence on
    // instances this function creates and frees; every pointer passed
    // points to live arrays of the stated length.
    unsafe {
        let p = (plant.instantiate)(
            c"plant".as_ptr(),
            c::fmi2CoSimulation,
            plant_guid.as_ptr(),
            res.as_ptr(),
            &cb,
            c::fmi2False,
            c::fmi2False,
        );
        let name = CString::new(ctrl_id).unwrap();
        let k = (ctrl.instantiate)(
            name.as_ptr(),
            c::fmi2CoSimulation,
            ctrl_guid.as_ptr(),
            res.as_ptr(),
            &cb,
            c::fmi2False,
            c::fmi2False,
        );
        assert!(!p.is_null() && !k.is_null(), "instantiate failed");
        let ints = [if o.torque { 2 } else { 1 }, o.integrator, o.substeps];
        ok(
            (plant.set_integer)(p, [0u32, 3, 4].as_ptr(), 3, ints.as_ptr()),
            "set integers",
        );
        ok(
            (plant.set_real)(p, [82u32, 83].as_ptr(), 2, [o.tol, o.tol].as_ptr()),
            "set tol",
        );
        ok(
            (plant.setup)(p, c::fmi2False, 0.0, 0.0, c::fmi2True, o.t_end),
            "setup",
        );
        ok(
            (ctrl.setup)(k, c::fmi2False, 0.0, 0.0, c::fmi2True, o.t_end),
            "setup",
        );
        ok((plant.enter_init)(p), "enter init");
        ok((ctrl.enter_init)(k), "enter init");
        ok((plant.exit_init)(p), "exit init");
        ok((ctrl.exit_init)(k), "exit init");
        let n = (o.t_end / o.step).round() as usize;
        let mut y = [0.0; 12];
        let mut cmd = [0.0; 3];
        let mut err = [0.0; 3];
        for i in 0..n {
            let t = i as f64 * o.step;
            ok(
                (plant.get_real)(p, plant_out.as_ptr(), 12, y.as_mut_ptr()),
                "get",
            );
            if o.torque {
                ok(
                    (ctrl.set_real)(k, ctrl_in.as_ptr(), 6, y[3..9].as_ptr()),
                    "set",
                );
            } else {
                ok(
                    (ctrl.set_real)(k, ctrl_in.as_ptr(), 6, y[0..6].as_ptr()),
                    "set",
                );
                ok(
                    (ctrl.set_real)(k, ctrl_in_i.as_ptr(), 3, y[9..12].as_ptr()),
                    "set",
                );
            }
            ok(
                (ctrl.do_step)(k, t, o.step, c::fmi2True),
                "controller doStep",
            );
            ok(
                (ctrl.get_real)(k, ctrl_out.as_ptr(), 3, cmd.as_mut_ptr()),
                "get",
            );
            ok(
                (ctrl.get_real)(k, ctrl_e.as_ptr(), 3, err.as_mut_ptr()),
                "get",
            );
            ok(
                (plant.set_real)(p, plant_in.as_ptr(), 3, cmd.as_ptr()),
                "set",
            );
            ok((plant.do_step)(p, t, o.step, c::fmi2True), "plant doStep");
            if t >= 2.0 {
                let e = if o.torque {
                    // Torque controller reports Xd: e = X - Xd.
                    (0..3).map(|j| (y[j] - err[j]).abs()).fold(0.0, f64::max)
                } else {
                    err.iter().map(|v| v.abs()).fold(0.0, f64::max)
                };
                max_e = max_e.max(e);
            }
        }
        ok((plant.terminate)(p), "terminate");
        ok((ctrl.terminate)(k), "terminate");
        (plant.free)(p);
        (ctrl.free)(k);
    }
    (t0.elapsed().as_secs_f64(), max_e)
}

fn main() {
    let mut o = Options {
        torque: false,
        t_end: 10.0,
        step: 1e-3,
        integrator: 5,
        tol: 1e-8,
        substeps: 4,
        lib_dir: format!("{}/target/release", env!("CARGO_MANIFEST_DIR")),
        root: env!("CARGO_MANIFEST_DIR").to_owned(),
    };
    let mut repeat = 5;
    let mut instances = 1;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut v = || it.next().expect("missing value").clone();
        match a.as_str() {
            "--controller" => o.torque = v() == "torque",
            "--t-end" => o.t_end = v().parse().unwrap(),
            "--step" => o.step = v().parse().unwrap(),
            "--integrator" => o.integrator = v().parse().unwrap(),
            "--tol" => o.tol = v().parse().unwrap(),
            "--substeps" => o.substeps = v().parse().unwrap(),
            "--repeat" => repeat = v().parse().unwrap(),
            "--instances" => instances = v().parse().unwrap(),
            "--lib-dir" => o.lib_dir = v(),
            other => panic!("unknown argument {other}"),
        }
    }
    let plant = load(&format!("{}/libArmPlant.so", o.lib_dir));
    let ctrl = if o.torque {
        load(&format!("{}/libTorqueAfsmcController.so", o.lib_dir))
    } else {
        load(&format!("{}/libAfsmcController.so", o.lib_dir))
    };
    let mut walls = Vec::new();
    let mut max_e = 0.0;
    for _ in 0..repeat {
        if instances == 1 {
            let (w, e) = run(&plant, &ctrl, &o);
            walls.push(w);
            max_e = e;
        } else {
            // Each thread runs its own plant/controller pair; the figure is
            // the wall time until all are done.
            let t0 = Instant::now();
            let results: Vec<(f64, f64)> = std::thread::scope(|s| {
                let hs: Vec<_> = (0..instances)
                    .map(|_| s.spawn(|| run(&plant, &ctrl, &o)))
                    .collect();
                hs.into_iter().map(|h| h.join().unwrap()).collect()
            });
            walls.push(t0.elapsed().as_secs_f64());
            max_e = results[0].1;
        }
    }
    walls.sort_by(f64::total_cmp);
    let best = walls[0];
    let median = walls[walls.len() / 2];
    println!(
        "{{\"controller\": \"{}\", \"t_end\": {}, \"step\": {}, \"integrator\": {}, \"tol\": {}, \"substeps\": {}, \"instances\": {}, \"best_s\": {:.6e}, \"median_s\": {:.6e}, \"realtime_factor\": {:.1}, \"max_abs_e_m\": {:.6e}}}",
        if o.torque { "torque" } else { "voltage" },
        o.t_end, o.step, o.integrator, o.tol, o.substeps, instances, best, median,
        o.t_end * instances as f64 / best, max_e
    );
}
