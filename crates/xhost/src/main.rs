//! afsmc-xhost: the importer of tests/cross_platform.rs, built for
//! linux64, win64 (run under Wine) and aarch64-linux (run under
//! qemu-user). It unpacks this platform's binary from each packaged FMU
//! and loads it as any master does (dlopen / LoadLibrary), then
//! 1. runs tests/fmi_host's life cycle on each FMU: the state machine,
//!    refused calls (wrong GUID, unknown value reference, NaN, corrupt
//!    state bytes), FMU state get/set and the serialize round trip;
//! 2. runs each FMU alone for 2 s at 1 ms with its default inputs;
//! 3. runs the 10 s AfsmcController + ArmPlant closed loop (Gauss-Seidel,
//!    1 ms) and records every signal at every step;
//! 4. runs the same loop through the FMI 3.0 archives (`build/fmi3/`,
//!    this platform's FMI 3.0 library, tests/fmi3_host) and records it the
//!    same way: the test wants it equal to the FMI 2.0 loop, bit for bit;
//! 5. loads each `build/fmi3/<Id>.fmu`'s binary of this platform (its own
//!    minimal FMI 3.0 binding, src/fmi3.rs), checks a wrong token, a wrong
//!    nValues and doStep in Terminated are refused and a serialized state
//!    continues bit for bit, and runs each FMU alone for 2 s at 1 ms;
//! 6. runs each FMU that declares Model Exchange (the plant) as Model
//!    Exchange through both versions' libraries with the host's own
//!    fixed-step Runge-Kutta solver (tests/fmi_host/me.rs: 2 s at 1 ms, a
//!    stepped voltage, time and state events, an FMU state round trip in
//!    Continuous-Time Mode), recording states, derivatives, event
//!    indicators, nominals and Jacobian columns every 100 steps (tags
//!    `me-<Id>`, `me3-<Id>`; the test wants the two versions' records
//!    equal, bit for bit) and the counts of events and right-hand sides
//!    (`me-<Id>-events`, `me3-<Id>-events`).
//!
//! The numbers of 2 to 6 are written as the bit patterns of the doubles
//! (one record a line), so that the test compares platforms bit for bit.
//!
//! ```text
//! afsmc-xhost OUT BUILD_DIR
//! ```
use std::fmt::Write as _;
use std::path::Path;

#[path = "../../../tests/fmi3_host/mod.rs"]
mod fmi3_host;
#[path = "../../../tests/fmi_host/mod.rs"]
mod fmi_host;

mod fmi3;

/// Every FMU of the one list (`afsmc_fmus::for_each_fmu!`), in its order,
/// in both versions (parts 1, 2 and 5).
const IDS: &[&str] = afsmc_fmus::NAMES;

fn hex(out: &mut String, tag: &str, k: usize, v: &[f64]) {
    let _ = write!(out, "{tag} {k}");
    for x in v {
        let _ = write!(out, " {:016x}", x.to_bits());
    }
    out.push('\n');
}

fn run(out_path: &Path, build: &Path) -> Result<(), String> {
    let scratch = std::env::temp_dir().join("afsmc-xhost");
    let mut loaded = Vec::new();
    for id in IDS {
        let f = fmi_host::load_fmu(&build.join(format!("{id}.fmu")), &scratch)?;
        fmi_host::life_cycle(&f, 50).map_err(|e| format!("{id}: life cycle: {e}"))?;
        loaded.push(f);
    }
    let mut out = String::new();
    for f in &loaded {
        let inst = fmi_host::Inst::new(&f.api, &f.guid, "alone", false)?;
        inst.init(0.0)?;
        let all: Vec<u32> = (0..f.n_real).collect();
        let mut v = vec![0.0; all.len()];
        for k in 0..2000 {
            inst.step(k as f64 * 1e-3, 1e-3)?;
            if k % 100 == 99 {
                inst.get(&all, &mut v)?;
                hex(&mut out, &f.id, k + 1, &v);
            }
        }
    }
    let find = |id: &str| {
        loaded
            .iter()
            .find(|f| f.id == id)
            .ok_or_else(|| format!("{id} is not in the list of FMUs"))
    };
    let soak = fmi_host::closed_loop(
        find("ArmPlant")?,
        find("AfsmcController")?,
        10.0,
        1e-3,
        1,
        0.0,
        true,
    )?;
    for (k, rec) in soak.trace.chunks(fmi_host::TRACE_WIDTH).enumerate() {
        hex(&mut out, "loop", k, rec);
    }
    let plant3 = fmi3_host::load_fmu3(&build.join("fmi3").join("ArmPlant.fmu"), &scratch)?;
    let ctrl3 = fmi3_host::load_fmu3(&build.join("fmi3").join("AfsmcController.fmu"), &scratch)?;
    let trace3 = fmi3_host::closed_loop3(&plant3, &ctrl3, 10.0, 1e-3)
        .map_err(|e| format!("FMI 3.0 loop: {e}"))?;
    for (k, rec) in trace3.chunks(fmi3_host::TRACE_WIDTH3).enumerate() {
        hex(&mut out, "loop3", k, rec);
    }
    fmi3::run(&mut out, build, IDS)?;
    for f in loaded.iter().filter(|f| f.api.me.is_some()) {
        model_exchange(&mut out, f, build, &scratch)
            .map_err(|e| format!("{}: Model Exchange: {e}", f.id))?;
    }
    std::fs::write(out_path, out).map_err(|e| format!("{}: {e}", out_path.display()))?;
    println!(
        "afsmc-xhost {}: life cycles OK, {} closed-loop steps, max |e| = {:?}",
        fmi_host::PLATFORM.0,
        soak.steps,
        soak.max_abs_e
    );
    Ok(())
}

/// Part 6 for one FMU: both versions' Model Exchange runs, recorded.
fn model_exchange(
    out: &mut String,
    f: &fmi_host::Loaded,
    build: &Path,
    scratch: &Path,
) -> Result<(), String> {
    use fmi_host::me::{drive, Me2, CROSS_PLATFORM};
    let plan = CROSS_PLATFORM;
    let started = std::time::Instant::now();
    let me2 = Me2::new(f, "me", false, &plan)?;
    let tag = format!("me-{}", f.id);
    let counts =
        drive(&me2, &plan, |k, v| hex(out, &tag, k, v)).map_err(|e| format!("FMI 2.0: {e}"))?;
    hex(out, &format!("{tag}-events"), 0, &counts.as_record());
    me2.inst.terminate()?;
    // Its own folder: the FMI 3.0 loop's copy of this library is still
    // loaded, and a mapped library must not be written over.
    let scratch = scratch.join("me");
    std::fs::create_dir_all(&scratch).map_err(|e| e.to_string())?;
    let f3 = fmi3_host::load_fmu3(&build.join("fmi3").join(format!("{}.fmu", f.id)), &scratch)?;
    let me3 = fmi3_host::Me3::new(&f3, "me3", &plan)?;
    let tag = format!("me3-{}", f.id);
    let counts3 =
        drive(&me3, &plan, |k, v| hex(out, &tag, k, v)).map_err(|e| format!("FMI 3.0: {e}"))?;
    hex(out, &format!("{tag}-events"), 0, &counts3.as_record());
    me3.inst.terminate()?;
    println!(
        "afsmc-xhost {}: {} Model Exchange in both versions, {counts:?}, {:.2} s",
        fmi_host::PLATFORM.0,
        f.id,
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        eprintln!("usage: afsmc-xhost OUT BUILD_DIR");
        std::process::exit(2);
    }
    if let Err(e) = run(Path::new(&args[1]), Path::new(&args[2])) {
        eprintln!("afsmc-xhost {}: {e}", fmi_host::PLATFORM.0);
        std::process::exit(1);
    }
}
