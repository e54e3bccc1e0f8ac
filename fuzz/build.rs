//! The C logger of the FMU tests (a real variadic function), linked into the
//! fuzz targets.
fn main() {
    println!("cargo:rerun-if-changed=../tests/c/capture_logger.c");
    cc::Build::new()
        .file("../tests/c/capture_logger.c")
        .compile("afsmc_capture_logger");
}
