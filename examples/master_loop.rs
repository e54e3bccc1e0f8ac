//! The closed loop through the project's own master (`src/master`, what
//! `afsmc simulate` and `afsmc reproduce` run): the packaged FMUs imported
//! by the `fmi` crate from an SSP, timed per phase. The counterpart of
//! `examples/fmu_loop.rs` (a minimal dlopen master) for issue 6's "in the
//! Rust master" figure; docs/performance.md, section 4.2.
//!
//! ```text
//! cargo run --release --bin afsmc -- package      # build/*.fmu, build/*.ssp
//! cargo run --release --example master_loop -- [--ssp build/AfsmcLoop.ssp]
//!     [--t-end 10] [--step 1e-3] [--order gauss-seidel|jacobi]
//!     [--record all|none|inst.var,inst.var] [--repeat 5] [-p inst.var=value]...
//! ```
//!
//! Prints one JSON object: best and median wall time of the whole
//! `simulate` call (import of the FMUs included) and of its step loop
//! alone, the median of the other phases, and, when the controller's error
//! `e` is recorded (voltage loop, `--record all`), the largest |e| over
//! t >= 2 s as a sanity check against `fmu_loop`.

use afsmc::master::{simulate, Parameter, SimOptions};
use afsmc::ssp;
use std::path::PathBuf;
use std::time::Instant;

fn main() {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut ssp_path = PathBuf::from(root).join("build/AfsmcLoop.ssp");
    let mut opts = SimOptions::default();
    let mut repeat = 5;
    let mut record = "all".to_owned();
    let mut params = Vec::new();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut v = || it.next().expect("missing value").clone();
        match a.as_str() {
            "--ssp" => ssp_path = PathBuf::from(v()),
            "--t-end" => opts.stop = v().parse().expect("--t-end"),
            "--step" => opts.step = v().parse().expect("--step"),
            "--order" => opts.order = v().parse().expect("--order"),
            "--record" => record = v(),
            "--repeat" => repeat = v().parse().expect("--repeat"),
            "-p" | "--param" => params.push(Parameter::parse(&v()).expect("-p inst.var=value")),
            other => panic!("unknown argument {other}"),
        }
    }
    opts.record = match record.as_str() {
        "all" => None,
        "none" => Some(Vec::new()),
        list => Some(list.split(',').map(str::to_owned).collect()),
    };
    let loaded = ssp::load(&ssp_path)
        .unwrap_or_else(|e| panic!("{}: {e} (run `afsmc package`)", ssp_path.display()));
    let mut system = loaded.system.clone();
    for p in params {
        system.set_parameter(p);
    }
    let (mut total, mut steps, mut load, mut init, mut finish) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut max_e: Option<f64> = None;
    let mut columns = 0;
    for _ in 0..repeat.max(1) {
        let t0 = Instant::now();
        let r = simulate(&system, &opts).unwrap_or_else(|e| panic!("simulate: {e}"));
        total.push(t0.elapsed().as_secs_f64());
        steps.push(r.timing.steps);
        load.push(r.timing.load);
        init.push(r.timing.init);
        finish.push(r.timing.finish);
        columns = r.columns.len();
        let e: Vec<usize> = (1..=3)
            .filter_map(|i| r.column_index(&format!("controller.e[{i}]")))
            .collect();
        if e.len() == 3 {
            let m = r
                .rows()
                .zip(&r.time)
                .filter(|(_, &t)| t >= 2.0)
                .flat_map(|(row, _)| e.iter().map(move |&j| row[j].abs()))
                .fold(0.0, f64::max);
            max_e = Some(m);
        }
    }
    let sorted = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v
    };
    let (total, steps) = (sorted(total), sorted(steps));
    let med = |v: Vec<f64>| sorted(v)[repeat.max(1) / 2];
    let n = total.len() / 2;
    println!(
        "{{\"ssp\": \"{}\", \"t_end\": {}, \"step\": {}, \"order\": \"{}\", \"record\": \"{}\", \"columns\": {}, \"repeat\": {}, \"best_total_s\": {:.6e}, \"median_total_s\": {:.6e}, \"best_steps_s\": {:.6e}, \"median_steps_s\": {:.6e}, \"median_load_s\": {:.6e}, \"median_init_s\": {:.6e}, \"median_finish_s\": {:.6e}, \"realtime_factor_steps\": {:.1}, \"max_abs_e_m\": {}}}",
        ssp_path.display(),
        opts.stop - opts.start,
        opts.step,
        opts.order,
        record,
        columns,
        repeat,
        total[0],
        total[n],
        steps[0],
        steps[n],
        med(load),
        med(init),
        med(finish),
        (opts.stop - opts.start) / steps[0],
        max_e.map_or("null".to_owned(), |m| format!("{m:.6e}"))
    );
}
