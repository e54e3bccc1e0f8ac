//! The memory-checking driver (issue 7, docs/reliability.md): loads the
//! packaged FMUs (build/*.fmu) with dlopen and runs `cycles` full life
//! cycles per FMU (fmi_host::life_cycle: instantiate, setup, initialization,
//! steps, get/set FMU state, serialize/deserialize, refused calls, reset,
//! terminate, free), and for each FMU with Model Exchange (the plant)
//! `cycles` Model Exchange life cycles (fmi_host::me::life_cycle2: a
//! wrong GUID refused, instantiate, initialization, a run of the host's
//! Runge-Kutta solver across events with Jacobian columns and an FMU state
//! round trip in Continuous-Time Mode, refused calls, reset, free). Meant
//! to run under valgrind:
//!
//! valgrind --leak-check=full --errors-for-leak-kinds=definite \
//!   --error-exitcode=99 target/release/examples/memcheck_driver [cycles] [steps]
//!
//! Exits 1 when a call answers what it should not.

#[path = "../tests/fmi_host/mod.rs"]
mod fmi_host;

fn main() {
    let mut args = std::env::args().skip(1);
    let cycles: usize = args.next().map_or(5, |a| a.parse().expect("cycles"));
    let steps: usize = args.next().map_or(20, |a| a.parse().expect("steps"));
    let scratch = std::env::temp_dir().join("afsmc-memcheck");
    let mut failed = false;
    for &id in afsmc::fmus::NAMES {
        let f = fmi_host::load_fmu(&fmi_host::fmu_path(id), &scratch).unwrap_or_else(|e| {
            eprintln!("{id}: cannot load: {e}");
            std::process::exit(1)
        });
        for k in 0..cycles {
            if let Err(e) = fmi_host::life_cycle(&f, steps) {
                eprintln!("{id}: cycle {k}: {e}");
                failed = true;
                break;
            }
        }
        println!("{id}: {cycles} life cycles of {steps}+{steps}+{steps} steps done");
        if f.api.me.is_none() {
            continue;
        }
        let plan = fmi_host::me::MEMCHECK;
        for k in 0..cycles {
            match fmi_host::me::life_cycle2(&f, &plan) {
                Ok(c) if k + 1 == cycles => println!(
                    "{id}: {cycles} Model Exchange life cycles done, each {} right-hand sides, {} time, {} state and {} input events",
                    c.rhs, c.time_events, c.state_events, c.input_events
                ),
                Ok(_) => {}
                Err(e) => {
                    eprintln!("{id}: Model Exchange cycle {k}: {e}");
                    failed = true;
                    break;
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    std::process::exit(i32::from(failed));
}
