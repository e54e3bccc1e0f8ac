//! Compiles the C test logger (tests/c/capture_logger.c). It is linked only
//! by `#[cfg(test)]` code (no cargo metadata), so no FMU library contains it.
fn main() {
    println!("cargo:rerun-if-changed=tests/c/capture_logger.c");
    cc::Build::new()
        .file("tests/c/capture_logger.c")
        .cargo_metadata(false)
        .compile("afsmc_capture_logger");
    let out = std::env::var("OUT_DIR").expect("OUT_DIR");
    println!("cargo:rustc-link-search=native={out}");
}
