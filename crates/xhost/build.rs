//! Compiles the C logger of crates/fmi2/c/capture_logger.c for the host's target
//! (mingw or the aarch64 cross gcc under a cross build).
fn main() {
    println!("cargo:rerun-if-changed=../fmi2/c/capture_logger.c");
    cc::Build::new()
        .file("../fmi2/c/capture_logger.c")
        .compile("afsmc_capture_logger");
}
