//! Reliability checks of the packaged FMUs through their C API (issue 7,
//! docs/reliability.md): valgrind memcheck over full life cycles, a short
//! closed-loop soak and instantiate/free cycles with the resident set size
//! watched. They load build/*.fmu (scripts/test.sh packages first).
//! The long versions are `cargo run --release --example soak` and the
//! fuzz targets in fuzz/.

mod fmi_host;

use std::path::PathBuf;
use std::process::Command;

fn load(id: &str) -> fmi_host::Loaded {
    let scratch = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("reliability");
    fmi_host::load_fmu(&fmi_host::fmu_path(id), &scratch).unwrap_or_else(|e| {
        panic!("{id}: {e} (the tests load build/*.fmu: run scripts/package.sh first)")
    })
}

/// The example binary next to this test binary (cargo builds the examples
/// of the package together with its tests).
fn example(name: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().unwrap().parent().unwrap();
    let p = dir.join("examples").join(name);
    assert!(
        p.exists(),
        "{} missing: cargo build --release --examples",
        p.display()
    );
    p
}

#[test]
fn memcheck_finds_no_invalid_access_and_no_definite_leak() {
    let out = Command::new("valgrind")
        .args([
            "--tool=memcheck",
            "--leak-check=full",
            "--errors-for-leak-kinds=definite",
            "--error-exitcode=99",
        ])
        .arg(example("memcheck_driver"))
        .args(["2", "20"])
        .output()
        .expect("valgrind is needed (scripts/setup-test.sh installs it)");
    let err = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "memcheck failed ({}):\n{stdout}\n{err}",
        out.status
    );
    // Exit 0 already means no error; the summary lines say it in words.
    assert!(err.contains("ERROR SUMMARY: 0 errors"), "{err}");
    assert!(
        err.contains("definitely lost: 0 bytes") || err.contains("no leaks are possible"),
        "{err}"
    );
    assert_eq!(
        stdout.matches(" life cycles of ").count(),
        afsmc::fmus::NAMES.len(),
        "{stdout}"
    );
    // The Model Exchange cycles ran, for every FMU that has the interface.
    let me = afsmc::fmus::NAMES
        .iter()
        .filter(|id| afsmc::fmus::with_model_exchange(id))
        .count();
    assert!(me >= 1, "the plant declares Model Exchange");
    assert_eq!(
        stdout.matches("Model Exchange life cycles done").count(),
        me,
        "{stdout}"
    );
}

#[test]
fn model_exchange_life_cycle_answers_as_specified() {
    for &id in afsmc::fmus::NAMES {
        if afsmc::fmus::with_model_exchange(id) {
            let f = load(id);
            let c = fmi_host::me::life_cycle2(&f, &fmi_host::me::MEMCHECK)
                .unwrap_or_else(|e| panic!("{id}: {e}"));
            assert_eq!(c.rhs, 240, "{id}: {c:?}");
        }
    }
}

#[test]
fn life_cycle_of_every_fmu_answers_as_specified() {
    for &id in afsmc::fmus::NAMES {
        let f = load(id);
        fmi_host::life_cycle(&f, 50).unwrap_or_else(|e| panic!("{id}: {e}"));
    }
}

/// Two minutes of the closed loop through the C API: every signal finite
/// (checked at every step by `closed_loop`), memory flat, and the loop
/// still tracking at the end (the hour version: examples/soak.rs).
#[test]
fn closed_loop_soak_stays_finite_with_flat_memory() {
    let plant = load("ArmPlant");
    let ctrl = load("AfsmcController");
    let s = fmi_host::closed_loop(&plant, &ctrl, 120.0, 1e-3, 12, 10.0, false).unwrap();
    assert_eq!(s.steps, 120_000);
    // After the first sample (libraries loaded, first allocations done)
    // the resident set must not grow: the step path allocates nothing.
    let first = s.rss[1].1;
    let last = s.rss.last().unwrap().1;
    assert!(
        last <= first + 64 * 1024,
        "RSS grew from {first} to {last} bytes: {:?}",
        s.rss
    );
    // A diverged loop has errors of hundreds of mm; the hour run
    // (examples/soak.rs) measured 1.3, 2.5, 3.3 mm in its last 10 s.
    for a in 0..3 {
        assert!(
            s.max_abs_e_tail[a] < 0.010,
            "axis {}: max |e| in the last 10 s = {} m",
            a + 1,
            s.max_abs_e_tail[a]
        );
    }
}

#[test]
fn instantiate_free_cycles_do_not_grow_memory() {
    for &id in afsmc::fmus::NAMES {
        let f = load(id);
        let rss = fmi_host::instantiate_free(&f, 3000, 50, 10).unwrap();
        // The first tenth warms the allocator up; a leak of one instance
        // (kilobytes: table, values, logger) per cycle would add megabytes.
        let warm = rss[1].1;
        let last = rss.last().unwrap().1;
        assert!(
            last <= warm + 128 * 1024,
            "{id}: RSS grew from {warm} to {last} bytes over 2700 cycles: {rss:?}"
        );
    }
}
