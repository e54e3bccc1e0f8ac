//! Soak runs (issue 7, docs/reliability.md) through the C API of the
//! packaged FMUs (build/*.fmu, loaded with dlopen):
//! - the AfsmcController + ArmPlant closed loop, Gauss-Seidel at 1 ms, for
//!   `seconds` of simulated time (default 3600), every signal checked finite;
//! - `cycles` instantiate/free pairs per FMU (default 100000), every 100th
//!   with initialization and one step;
//!
//! with the resident set size sampled along the way.
//!
//! cargo run --release --example soak -- [seconds] [cycles]

#[path = "../tests/fmi_host/mod.rs"]
mod fmi_host;

use std::time::Instant;

fn mib(b: u64) -> f64 {
    b as f64 / 1048576.0
}

fn main() {
    let mut args = std::env::args().skip(1);
    let seconds: f64 = args.next().map_or(3600.0, |a| a.parse().expect("seconds"));
    let cycles: u64 = args.next().map_or(100_000, |a| a.parse().expect("cycles"));
    let scratch = std::env::temp_dir().join("afsmc-soak");
    let load = |id: &str| {
        fmi_host::load_fmu(&fmi_host::fmu_path(id), &scratch)
            .unwrap_or_else(|e| panic!("{id}: cannot load: {e}"))
    };
    let plant = load("ArmPlant");
    let ctrl = load("AfsmcController");
    let torque = load("TorqueAfsmcController");

    let t0 = Instant::now();
    let soak = fmi_host::closed_loop(&plant, &ctrl, seconds, 1e-3, 24, 10.0, false)
        .unwrap_or_else(|e| panic!("closed loop: {e}"));
    println!(
        "closed loop: {seconds} s simulated, {} steps, {:.1} s wall",
        soak.steps,
        t0.elapsed().as_secs_f64()
    );
    println!(
        "  max |e| overall (mm): {:.3} {:.3} {:.3}; last 10 s: {:.3} {:.3} {:.3}; max |u| {:.3} V",
        soak.max_abs_e[0] * 1e3,
        soak.max_abs_e[1] * 1e3,
        soak.max_abs_e[2] * 1e3,
        soak.max_abs_e_tail[0] * 1e3,
        soak.max_abs_e_tail[1] * 1e3,
        soak.max_abs_e_tail[2] * 1e3,
        soak.max_abs_u
    );
    for (t, b) in &soak.rss {
        println!("  t = {t:8.1} s  RSS {:.2} MiB", mib(*b));
    }
    for f in [&plant, &ctrl, &torque] {
        let t0 = Instant::now();
        let rss = fmi_host::instantiate_free(f, cycles, 100, 10)
            .unwrap_or_else(|e| panic!("{}: {e}", f.id));
        println!(
            "{}: {cycles} instantiate/free cycles, {:.1} s wall",
            f.id,
            t0.elapsed().as_secs_f64()
        );
        for (k, b) in &rss {
            println!("  cycle {k:7}  RSS {:.2} MiB", mib(*b));
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
}
