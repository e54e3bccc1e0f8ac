//! `include/afsmc.h` is what cbindgen generates from this crate with
//! `cbindgen.toml`, so that the header C users include is never stale.
//! `AFSMC_WRITE_HEADER=1` writes it instead, and fails the run, so that a
//! rewrite is never taken for a pass.

use std::path::Path;

#[test]
fn the_committed_header_is_the_generated_one() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).unwrap();
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut generated);
    let generated = String::from_utf8(generated).unwrap();
    let path = crate_dir.join("../../include/afsmc.h");
    if std::env::var("AFSMC_WRITE_HEADER").as_deref() == Ok("1") {
        std::fs::write(&path, &generated).unwrap();
        panic!("AFSMC_WRITE_HEADER=1: wrote include/afsmc.h instead of checking it");
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != generated {
        let line = committed
            .lines()
            .zip(generated.lines())
            .position(|(a, b)| a != b)
            .map_or(
                committed.lines().count().min(generated.lines().count()),
                |k| k,
            );
        panic!(
            "include/afsmc.h is stale from line {} on: run \
             `AFSMC_WRITE_HEADER=1 cargo test -p afsmc-capi --test header` and commit it",
            line + 1
        );
    }
    // The header declares every law's calls and sizes.
    for law in ["voltage", "torque", "joint_pid", "computed_torque"] {
        for call in [
            "params_default",
            "init",
            "output",
            "step",
            "reset",
            "save",
            "load",
        ] {
            let f = format!("afsmc_{law}_{call}(");
            assert!(generated.contains(&f), "the header lacks {f}");
        }
        let n = format!("AFSMC_{}_STATE_LEN", law.to_uppercase());
        assert!(generated.contains(&n), "the header lacks {n}");
    }
}
