//! Compiles the C test logger (crates/fmi2/c/capture_logger.c) for the
//! integration tests, benches and examples that host FMUs in-process (they
//! declare it with `#[link]`; no cargo link metadata here). The tools'
//! library and binary do not use it.
fn main() {
    println!("cargo:rerun-if-changed=crates/fmi2/c/capture_logger.c");
    cc::Build::new()
        .file("crates/fmi2/c/capture_logger.c")
        .cargo_metadata(false)
        .compile("afsmc_capture_logger");
    let out = std::env::var("OUT_DIR").expect("OUT_DIR");
    println!("cargo:rustc-link-search=native={out}");
}
