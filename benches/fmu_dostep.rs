//! One `fmi2DoStep` of each packaged FMU through its C ABI, as a master
//! calls it (`build/<Name>.fmu`, run `scripts/package.sh` first).
//!
//! `cargo bench --bench fmu_dostep`. Inputs are set once and held (the
//! scenario of the conformance suite at t = 0); only the doStep call is
//! timed (`iter_custom`), and every 20 000 steps the instance is reset and
//! re-initialized outside the timed region so that the plant stays in the
//! regime of a normal run.

#[path = "../tests/fmu_common/mod.rs"]
mod fmu_common;

use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use fmu_common::*;

const H: f64 = 1e-3;
const RUN: u64 = 20_000;

fn restart(s: &mut Slave, sc: &Scenario) {
    assert_eq!(s.reset(), St::Ok);
    assert_eq!(s.setup_experiment(None, 0.0, None), St::Ok);
    assert_eq!(s.enter_init(), St::Ok);
    sc.apply(s, 0.0);
    assert_eq!(s.exit_init(), St::Ok);
}

fn bench_fmu(c: &mut Criterion, name: &str) {
    let fmu = Fmu::load(name);
    let sc = Scenario::new(&fmu);
    let mut o = Options::new(&fmu, "bench");
    o.logging_on = false;
    let mut s = fmu.instantiate_with(&o).expect("instantiate");
    restart(&mut s, &sc);
    let mut k: u64 = 0;
    c.bench_function(&format!("{name}/fmi2DoStep(h = 1 ms)"), |bch| {
        bch.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                if k == RUN {
                    restart(&mut s, &sc);
                    k = 0;
                }
                let t = k as f64 * H;
                let t0 = Instant::now();
                let st = s.do_step(t, H);
                total += t0.elapsed();
                assert_eq!(st, St::Ok, "doStep at {t}");
                k += 1;
            }
            total
        })
    });
}

fn benches(c: &mut Criterion) {
    for name in FMUS {
        // A bench is no test: a missing archive is reported and skipped.
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("build/{name}.fmu"));
        if path.is_file() {
            bench_fmu(c, name);
        } else {
            eprintln!(
                "skipping {name}: {} is missing (run scripts/package.sh)",
                path.display()
            );
        }
    }
}

criterion_group!(fmu, benches);
criterion_main!(fmu);
