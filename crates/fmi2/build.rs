//! Compiles the C test logger (c/capture_logger.c), a real variadic C
//! function, for this crate's unit tests. Nothing but `#[cfg(test)]` code
//! declares it (no cargo link metadata), so no FMU library contains it.
//! Tests run on the host only: a cross build of an FMU needs no C compiler.
fn main() {
    println!("cargo:rerun-if-changed=c/capture_logger.c");
    if std::env::var("TARGET") != std::env::var("HOST") {
        return;
    }
    cc::Build::new()
        .file("c/capture_logger.c")
        .cargo_metadata(false)
        .compile("afsmc_capture_logger");
    let out = std::env::var("OUT_DIR").expect("OUT_DIR");
    println!("cargo:rustc-link-search=native={out}");
}
