//! The controller firmware (firmware/, docs/embedded.md): the cores it is
//! built for, its build with Debian's Rust, and its image's size.
//!
//! The firmware is its own cargo workspace for `thumbv7em-none-eabihf`,
//! built by Debian's rustc with `-Zbuild-std=core` (no prebuilt core of
//! that target can be fetched here), as the win64 and aarch64 FMU
//! libraries are (src/package.rs).

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::package::{CROSS_CARGO, CROSS_RUSTC};

/// The target triple of both cores.
pub const TARGET: &str = "thumbv7em-none-eabihf";

/// A Cortex-M core the firmware is built for, with the QEMU board that
/// emulates it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Core {
    /// Cortex-M7 with FPv5-D16: f64 in hardware. QEMU's `mps2-an500`.
    M7,
    /// Cortex-M4F with FPv4-SP: f32 in hardware, f64 in software. QEMU's
    /// `mps2-an386`.
    M4f,
}

impl Core {
    pub const ALL: [Core; 2] = [Core::M7, Core::M4f];

    /// `m7` or `m4`, as `--pil` takes it.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "m7" => Ok(Core::M7),
            "m4" | "m4f" => Ok(Core::M4f),
            _ => Err(format!("unknown core `{s}` (m7 or m4)")),
        }
    }

    /// The name the firmware reports (from CPUID) and the docs use.
    pub fn name(self) -> &'static str {
        match self {
            Core::M7 => "cortex-m7",
            Core::M4f => "cortex-m4f",
        }
    }

    /// What the firmware reads from CPUID (which does not tell the FPU).
    pub fn cpuid_name(self) -> &'static str {
        match self {
            Core::M7 => "cortex-m7",
            Core::M4f => "cortex-m4",
        }
    }

    /// The QEMU machine.
    pub fn machine(self) -> &'static str {
        match self {
            Core::M7 => "mps2-an500",
            Core::M4f => "mps2-an386",
        }
    }

    /// The code generation flags: the M7's double-precision FPU is not in
    /// the target's baseline, which is the M4F's.
    fn rustflags(self) -> &'static str {
        match self {
            Core::M7 => "-C link-arg=-Tlink.x -C target-cpu=cortex-m7",
            Core::M4f => "-C link-arg=-Tlink.x -C target-cpu=cortex-m4",
        }
    }

    /// The cargo target folder of this core's build.
    pub fn target_dir(self, root: &Path) -> PathBuf {
        root.join("target/firmware").join(self.name())
    }

    /// The firmware's ELF image.
    pub fn elf(self, root: &Path) -> PathBuf {
        self.target_dir(root)
            .join(TARGET)
            .join("release/afsmc-firmware")
    }
}

impl std::fmt::Display for Core {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// `cargo build --release --locked --target thumbv7em-none-eabihf
/// -Zbuild-std=core` by Debian's Rust in `dir`, into `target_dir`, with
/// `rustflags`.
fn cross_cargo(dir: &Path, target_dir: &Path, rustflags: &str) -> Command {
    let mut cmd = Command::new(CROSS_CARGO);
    cmd.current_dir(dir)
        .env("RUSTC_BOOTSTRAP", "1")
        .env("RUSTC", CROSS_RUSTC)
        .env("CARGO_TARGET_DIR", target_dir)
        .env("RUSTFLAGS", rustflags)
        // Set by an outer `cargo run`; they name the other toolchain.
        .env_remove("RUSTUP_TOOLCHAIN")
        .env_remove("CARGO")
        .args(["build", "--release", "--locked", "--target", TARGET])
        .arg("-Zbuild-std=core");
    cmd
}

/// Builds the firmware for `core`; returns its ELF image.
pub fn build(root: &Path, core: Core) -> Result<PathBuf, String> {
    build_variant(root, core, None)
}

/// Builds the firmware for `core` with the cargo feature `feature` (e.g.
/// `format-messages`, firmware/Cargo.toml) into a target folder of its own;
/// `None` is the firmware the master runs.
pub fn build_variant(root: &Path, core: Core, feature: Option<&str>) -> Result<PathBuf, String> {
    if !Path::new(CROSS_CARGO).exists() || !Path::new("/usr/bin/rust-lld").exists() {
        return Err(format!(
            "the firmware needs {CROSS_CARGO} and /usr/bin/rust-lld (Debian's rustc-web, \
             rust-web-src and lld-22); `bash scripts/setup-cross.sh` installs them"
        ));
    }
    let target_dir = match feature {
        None => core.target_dir(root),
        Some(f) => root
            .join("target/firmware")
            .join(format!("{}-{f}", core.name())),
    };
    let mut cmd = cross_cargo(&root.join("firmware"), &target_dir, core.rustflags());
    // What the image reports in its Hello (firmware/src/main.rs).
    cmd.env("AFSMC_FIRMWARE_CORE", core.name());
    if let Some(f) = feature {
        cmd.args(["--features", f]);
    }
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run {CROSS_CARGO}: {e}"))?;
    if !status.success() {
        return Err(format!("firmware for {core}: build failed ({status})"));
    }
    Ok(target_dir.join(TARGET).join("release/afsmc-firmware"))
}

/// Builds the C API's static library (crates/capi, without std) for
/// `core`; returns `libafsmc_capi.a`. C firmware links it with
/// arm-none-eabi-gcc and `-mfloat-abi=hard` (docs/capi.md).
pub fn build_capi(root: &Path, core: Core) -> Result<PathBuf, String> {
    let target_dir = root.join("target/capi").join(core.name());
    let cpu = match core {
        Core::M7 => "-C target-cpu=cortex-m7",
        Core::M4f => "-C target-cpu=cortex-m4",
    };
    let status = cross_cargo(root, &target_dir, cpu)
        .args(["-p", "afsmc-capi", "--no-default-features"])
        .status()
        .map_err(|e| format!("cannot run {CROSS_CARGO}: {e}"))?;
    if !status.success() {
        return Err(format!("the C API for {core}: build failed ({status})"));
    }
    Ok(capi_lib(root, core))
}

/// `libafsmc_capi.a` of `core` as [`build_capi`] writes it.
pub fn capi_lib(root: &Path, core: Core) -> PathBuf {
    root.join("target/capi")
        .join(core.name())
        .join(TARGET)
        .join("release/libafsmc_capi.a")
}

/// The bytes of an image in flash and in RAM.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ImageSize {
    /// Code and read-only data (`text`) and the initial values of `data`.
    pub flash: u64,
    /// `data` and `bss`: the statics. The stack is measured apart.
    pub ram: u64,
}

/// The image's size by `arm-none-eabi-size` (Berkeley format).
pub fn image_size(elf: &Path) -> Result<ImageSize, String> {
    let out = Command::new("arm-none-eabi-size")
        .arg(elf)
        .output()
        .map_err(|e| {
            format!(
                "cannot run arm-none-eabi-size ({e}); `bash scripts/setup-cross.sh` installs it"
            )
        })?;
    if !out.status.success() {
        return Err(format!(
            "arm-none-eabi-size {}: {}",
            elf.display(),
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let row: Vec<u64> = text
        .lines()
        .nth(1)
        .unwrap_or_default()
        .split_whitespace()
        .take(3)
        .map(|x| x.parse().unwrap_or(u64::MAX))
        .collect();
    match row[..] {
        [text, data, bss] if text != u64::MAX && data != u64::MAX && bss != u64::MAX => {
            Ok(ImageSize {
                flash: text + data,
                ram: data + bss,
            })
        }
        _ => Err(format!("arm-none-eabi-size printed no size row: {text}")),
    }
}
