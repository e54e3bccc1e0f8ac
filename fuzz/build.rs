//! The C logger of the FMU tests (a real variadic function), linked into the
//! fuzz targets.
fn main() {
    println!("cargo:rerun-if-changed=../crates/fmi2/c/capture_logger.c");
    cc::Build::new()
        .file("../crates/fmi2/c/capture_logger.c")
        .compile("afsmc_capture_logger");
}
