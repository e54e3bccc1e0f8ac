//! Cost of the co-simulation master: one second (1000 steps of 1 ms) of
//! each closed loop from its SSP through the packaged FMUs, Gauss-Seidel and
//! Jacobi, including loading the FMUs (as `afsmc simulate` does). Needs
//! build/*.ssp (`afsmc package`). Run: `cargo bench --bench cosim`.

use std::path::Path;

use afsmc::master::{simulate, Order, SimOptions};
use afsmc::ssp::{self, loops::LoopKind};
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let build = Path::new(env!("CARGO_MANIFEST_DIR")).join("build");
    let mut group = c.benchmark_group("closed loop, 1 s at 1 ms");
    group.sample_size(10);
    for kind in [LoopKind::Voltage, LoopKind::Torque] {
        let path = build.join(kind.ssp_name());
        let loaded = ssp::load(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (run `afsmc package`)", path.display()));
        for order in [Order::GaussSeidel, Order::Jacobi] {
            let opts = SimOptions {
                stop: 1.0,
                order,
                ..Default::default()
            };
            group.bench_function(format!("{} ({order})", kind.ssp_name()), |b| {
                b.iter(|| simulate(&loaded.system, &opts).unwrap())
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
