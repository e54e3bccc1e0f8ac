//! Packaging: the FMU archives (`build/<Id>.fmu` for FMI 2.0,
//! `build/fmi3/<Id>.fmu` for FMI 3.0) and the committed
//! `modelDescription/<Id>/modelDescription.xml` and
//! `modelDescription/fmi3/<Id>/modelDescription.xml` files.
//!
//! An archive holds `modelDescription.xml`, one library per platform
//! (`binaries/linux64/<Id>.so`, `binaries/win64/<Id>.dll`,
//! `binaries/aarch64-linux/<Id>.so`, see [`PLATFORMS`]) and
//! `documentation/index.html` (the model's description and its interface
//! table, generated from the same variable table as the XML). An FMI 3.0
//! archive holds the FMI 3.0 library of each platform under FMI 3.0's
//! platform tuple (`binaries/x86_64-linux/<Id>.so`,
//! `binaries/x86_64-windows/<Id>.dll`, `binaries/aarch64-linux/<Id>.so`,
//! 2_5), built from `fmus3/*` by the same cargo invocation.
//!
//! linux64 is built by the normal toolchain. win64 and aarch64-linux are
//! cross-built by Debian's Rust 1.96 (`rustc-web`, `cargo-web`, with the
//! standard library built from `rust-web-src` by `-Zbuild-std`, since no
//! prebuilt std of those targets can be fetched here) and the cross gcc as
//! linker; `scripts/setup-cross.sh` installs them. A platform whose
//! toolchain is missing is left out with a message naming what is missing
//! (docs/fmi.md, section "Platforms").

use crate::fmi::variables::Kind;
use crate::fmi::{xml, FmuModel, ModelInfo, Table};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One FMU of the project: its model identifier, cargo package and model.
pub struct Fmu {
    pub id: &'static str,
    pub package: String,
    /// The cargo package of the FMI 3.0 library (`fmus3/*`).
    pub package3: String,
    pub info: fn() -> ModelInfo,
    pub table: fn() -> Table,
}

impl Fmu {
    fn of<M: FmuModel>(id: &'static str) -> Fmu {
        Fmu {
            id,
            package: crate::fmus::package_of(id),
            package3: crate::fmus::package3_of(id),
            info: M::info,
            table: M::table,
        }
    }
    pub fn model_description(&self) -> String {
        xml::model_description(&(self.info)(), &(self.table)())
    }
    pub fn guid(&self) -> String {
        xml::guid(&(self.info)(), &(self.table)())
    }
    /// The FMI 3.0 modelDescription.xml of the same model and table
    /// (`afsmc_fmi3`, issue 15).
    pub fn model_description3(&self) -> String {
        afsmc_fmi3::xml::model_description(&(self.info)(), &(self.table)())
    }
    pub fn instantiation_token(&self) -> String {
        afsmc_fmi3::xml::instantiation_token(&(self.info)(), &(self.table)())
    }
}

macro_rules! fmus {
    ($($fmu:ident),+) => {
        vec![$(Fmu::of::<crate::fmus::$fmu>(stringify!($fmu))),+]
    };
}

/// Every FMU of the one list ([`for_each_fmu!`](crate::fmus::for_each_fmu)),
/// in its order.
pub fn all() -> Vec<Fmu> {
    crate::fmus::for_each_fmu!(fmus)
}

/// The FMU libraries ship without debug information (it was 8 MB of each
/// 8.6 MB library, docs/performance.md); symbols stay, so profiles still
/// name functions. One profile override per FMU of the list, passed to
/// cargo as `--config` so that Cargo.toml need not repeat the list.
fn strip_debuginfo_args() -> Vec<String> {
    all()
        .into_iter()
        .flat_map(|f| [f.package, f.package3])
        .flat_map(|package| {
            [
                "--config".to_owned(),
                format!("profile.release.package.{package}.strip=\"debuginfo\""),
            ]
        })
        .collect()
}

/// Path of the committed XML of `id` under the repository root.
pub fn committed_xml(root: &Path, id: &str) -> PathBuf {
    root.join("modelDescription")
        .join(id)
        .join("modelDescription.xml")
}

/// Path of the committed FMI 3.0 XML of `id` under the repository root.
pub fn committed_xml3(root: &Path, id: &str) -> PathBuf {
    root.join("modelDescription")
        .join("fmi3")
        .join(id)
        .join("modelDescription.xml")
}

/// Every committed XML with what it must hold: the FMI 2.0
/// `modelDescription/<Id>/modelDescription.xml` and the FMI 3.0
/// `modelDescription/fmi3/<Id>/modelDescription.xml` of each FMU.
pub fn committed_model_descriptions(root: &Path) -> Vec<(PathBuf, String)> {
    all()
        .iter()
        .flat_map(|f| {
            [
                (committed_xml(root, f.id), f.model_description()),
                (committed_xml3(root, f.id), f.model_description3()),
            ]
        })
        .collect()
}

/// Writes every committed XML (FMI 2.0 and FMI 3.0).
pub fn write_model_descriptions(root: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for (p, text) in committed_model_descriptions(root) {
        std::fs::create_dir_all(p.parent().expect("has a parent"))?;
        std::fs::write(&p, text)?;
        written.push(p);
    }
    Ok(written)
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// documentation/index.html: the model's description, a line on the
/// interface, and a table with one row per variable.
fn documentation_page(
    info: &ModelInfo,
    interface: &str,
    header: &[&str],
    rows: &[Vec<String>],
) -> String {
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">");
    h.push_str(&format!("<title>{}</title>", html_escape(info.model_name)));
    h.push_str("<style>body{font-family:sans-serif;max-width:72em;margin:2em auto}table{border-collapse:collapse}td,th{border:1px solid #999;padding:2px 6px;text-align:left}</style></head><body>\n");
    h.push_str(&format!(
        "<h1>{}</h1>\n<p>{}</p>\n<p>{}</p>\n",
        html_escape(info.model_name),
        html_escape(info.description),
        html_escape(info.documentation)
    ));
    h.push_str(&format!("<p>{interface}</p>\n"));
    h.push_str("<table><tr>");
    for c in header {
        h.push_str(&format!("<th>{c}</th>"));
    }
    h.push_str("</tr>\n");
    for r in rows {
        h.push_str("<tr>");
        for cell in r {
            h.push_str(&format!("<td>{cell}</td>"));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n</body></html>\n");
    h
}

fn opt(x: Option<f64>) -> String {
    x.map(|v| v.to_string()).unwrap_or_default()
}

/// documentation/index.html of the FMI 2.0 archive.
pub fn documentation(info: &ModelInfo, table: &Table, guid: &str) -> String {
    let interface = format!(
        "FMI 2.0 Co-Simulation, model identifier <code>{}</code>, GUID <code>{}</code>, version {}. \
         Default experiment {} s to {} s, step {} s. Variable-step communication, FMU state get/set/serialize; \
         no directional derivatives, no input interpolation.",
        info.model_identifier, guid, info.version, info.default_experiment.0, info.default_experiment.1, info.default_experiment.2
    );
    let (mut nr, mut ni) = (0, 0);
    let rows: Vec<Vec<String>> = table
        .variables
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let (ty, vr) = match v.kind {
                Kind::Real => {
                    nr += 1;
                    ("Real", nr - 1)
                }
                Kind::Integer => {
                    ni += 1;
                    ("Integer", ni - 1)
                }
            };
            vec![
                (i + 1).to_string(),
                format!("<code>{}</code>", html_escape(&v.name)),
                ty.to_owned(),
                vr.to_string(),
                v.causality.as_str().to_owned(),
                v.variability.as_str().to_owned(),
                v.unit.map(|u| u.name).unwrap_or("").to_owned(),
                opt(v.start),
                opt(v.min),
                opt(v.max),
                html_escape(&v.description),
            ]
        })
        .collect();
    let header = [
        "index",
        "name",
        "type",
        "vr",
        "causality",
        "variability",
        "unit",
        "start",
        "min",
        "max",
        "description",
    ];
    documentation_page(info, &interface, &header, &rows)
}

/// documentation/index.html of the FMI 3.0 archive: the same table laid
/// out as FMI 3.0 variables (arrays of dimension 3, `time` first).
pub fn documentation3(info: &ModelInfo, table: &Table, token: &str) -> Result<String, String> {
    let layout = afsmc_fmi3::Layout::of(table)?;
    let interface = format!(
        "FMI 3.0 Co-Simulation, model identifier <code>{}</code>, instantiation token <code>{}</code>, version {}. \
         Default experiment {} s to {} s, step {} s. Variable-step communication, FMU state get/set/serialize; \
         no event mode, no clocks, no directional or adjoint derivatives, no intermediate update. \
         Value reference {} is <code>time</code>, the independent variable.",
        info.model_identifier, token, info.version, info.default_experiment.0, info.default_experiment.1,
        info.default_experiment.2, afsmc_fmi3::layout::TIME_VR
    );
    let rows: Vec<Vec<String>> = layout
        .vars
        .iter()
        .map(|v| {
            let first = layout.row(table, v);
            let starts: Vec<String> = v
                .rows
                .iter()
                .map(|&r| opt(table.variables[r].start))
                .collect();
            vec![
                format!("<code>{}</code>", html_escape(&v.name)),
                match first.kind {
                    Kind::Real => "Float64",
                    Kind::Integer => "Int32",
                }
                .to_owned(),
                v.dimension.map(|d| d.to_string()).unwrap_or_default(),
                v.vr.to_string(),
                first.causality.as_str().to_owned(),
                first.variability.as_str().to_owned(),
                first.unit.map(|u| u.name).unwrap_or("").to_owned(),
                starts.join(" "),
                opt(first.min),
                opt(first.max),
                html_escape(&v.description),
            ]
        })
        .collect();
    let header = [
        "name",
        "type",
        "dimension",
        "vr",
        "causality",
        "variability",
        "unit",
        "start",
        "min",
        "max",
        "description",
    ];
    Ok(documentation_page(info, &interface, &header, &rows))
}

/// The cargo target directory (CARGO_TARGET_DIR or `<root>/target`).
pub fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

/// A platform of the archives.
pub struct Platform {
    /// The folder under `binaries/` (FMI 2.0.5 section 2.3: `linux64`,
    /// `win64`; for other platforms the FMI 3.0 platform tuple).
    pub dir: &'static str,
    /// The folder under `binaries/` of an FMI 3.0 archive: the platform
    /// tuple of 3.0.2, 2_5.
    pub dir3: &'static str,
    /// The Rust target of a cross build; `None`: the normal build.
    pub target: Option<&'static str>,
    /// The cdylib's file name around the library name.
    pub prefix: &'static str,
    pub suffix: &'static str,
    /// The cross linker (cargo's `CARGO_TARGET_<T>_LINKER`) and the Debian
    /// package that has it.
    linker: Option<(&'static str, &'static str, &'static str)>,
}

/// Every platform, in packaging order. win64 is built for
/// `x86_64-win7-windows-gnu`, not `x86_64-pc-windows-gnu`: the latter's std
/// imports `ProcessPrng` from bcryptprimitives.dll, which Wine 8.0 (Debian
/// bookworm's, the tests' Windows) lacks; the win7 target's std takes its
/// randomness from ADVAPI32 instead, so the DLL that is tested under Wine
/// is the one shipped, unchanged, and it also loads on Windows 7 and 8.
pub const PLATFORMS: [Platform; 3] = [
    Platform {
        dir: "linux64",
        dir3: "x86_64-linux",
        target: None,
        prefix: "lib",
        suffix: "so",
        linker: None,
    },
    Platform {
        dir: "win64",
        dir3: "x86_64-windows",
        target: Some("x86_64-win7-windows-gnu"),
        prefix: "",
        suffix: "dll",
        linker: Some((
            "CARGO_TARGET_X86_64_WIN7_WINDOWS_GNU_LINKER",
            "x86_64-w64-mingw32-gcc",
            "gcc-mingw-w64-x86-64",
        )),
    },
    Platform {
        dir: "aarch64-linux",
        dir3: "aarch64-linux",
        target: Some("aarch64-unknown-linux-gnu"),
        prefix: "lib",
        suffix: "so",
        linker: Some((
            "CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER",
            "aarch64-linux-gnu-gcc",
            "gcc-aarch64-linux-gnu",
        )),
    },
];

/// The platform named `dir`.
pub fn platform(dir: &str) -> Option<&'static Platform> {
    PLATFORMS.iter().find(|p| p.dir == dir)
}

/// Debian's Rust 1.96 (packages cargo-web, rustc-web), called by full path
/// because rustup's toolchain comes first on PATH.
pub const CROSS_CARGO: &str = "/usr/bin/cargo";
pub const CROSS_RUSTC: &str = "/usr/bin/rustc";

fn on_path(program: &str) -> bool {
    std::env::var_os("PATH")
        .map(|paths| std::env::split_paths(&paths).any(|d| d.join(program).is_file()))
        .unwrap_or(false)
}

impl Platform {
    /// The library `<prefix><name>.<suffix>` as cargo writes it.
    pub fn library_file(&self, name: &str) -> String {
        format!("{}{name}.{}", self.prefix, self.suffix)
    }

    /// Where cargo puts this platform's release artifacts.
    pub fn artifact_dir(&self, root: &Path) -> PathBuf {
        match self.target {
            None => target_dir(root).join("release"),
            Some(t) => cross_target_dir(root).join(t).join("release"),
        }
    }

    /// What this platform's build lacks on this machine (empty: nothing).
    pub fn missing(&self) -> Vec<String> {
        let (Some(target), Some((_, linker, package))) = (self.target, self.linker) else {
            return Vec::new();
        };
        let mut missing = Vec::new();
        for (tool, package) in [(CROSS_CARGO, "cargo-web"), (CROSS_RUSTC, "rustc-web")] {
            if !Path::new(tool).is_file() {
                missing.push(format!("{tool} (Debian package {package})"));
            }
        }
        if let Ok(out) = Command::new(CROSS_RUSTC).arg("--print=sysroot").output() {
            let sysroot = String::from_utf8_lossy(&out.stdout).trim().to_owned();
            let src = Path::new(&sysroot).join("lib/rustlib/src/rust/library");
            if !src.join("Cargo.lock").is_file() {
                missing.push(format!(
                    "the standard library's sources in {} (Debian package rust-web-src)",
                    src.display()
                ));
            }
            let targets = Command::new(CROSS_RUSTC)
                .arg("--print=target-list")
                .output()
                .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
                .unwrap_or_default();
            if !targets.lines().any(|l| l == target) {
                missing.push(format!("target {target} in {CROSS_RUSTC}"));
            }
        }
        if !on_path(linker) {
            missing.push(format!("{linker} (Debian package {package})"));
        }
        missing
    }
}

/// The cross builds' own cargo target directory (`<target>/cross`): they
/// use another compiler, whose build scripts and proc macros would
/// otherwise replace the normal build's in `target/release`.
pub fn cross_target_dir(root: &Path) -> PathBuf {
    target_dir(root).join("cross")
}

/// Builds `packages` in release mode for a cross platform with Debian's
/// Rust and `-Zbuild-std` (RUSTC_BOOTSTRAP=1 admits the flag on a stable
/// compiler). Returns the artifact directory.
pub fn cross_build(root: &Path, p: &Platform, packages: &[String]) -> Result<PathBuf, String> {
    let (Some(target), Some((linker_var, linker, _))) = (p.target, p.linker) else {
        return Err(format!("{} is not a cross platform", p.dir));
    };
    let missing = p.missing();
    if !missing.is_empty() {
        return Err(format!(
            "{}: cannot cross-build, missing {}; `bash scripts/setup-cross.sh` installs them",
            p.dir,
            missing.join(", ")
        ));
    }
    let mut cmd = Command::new(CROSS_CARGO);
    cmd.current_dir(root)
        .env("RUSTC_BOOTSTRAP", "1")
        .env("RUSTC", CROSS_RUSTC)
        .env("CARGO_TARGET_DIR", cross_target_dir(root))
        .env(linker_var, linker)
        // Set by an outer `cargo run`; they name the other toolchain.
        .env_remove("RUSTUP_TOOLCHAIN")
        .env_remove("CARGO")
        .args(["build", "--release", "--locked", "--target", target])
        .arg("-Zbuild-std=std,panic_unwind")
        .args(strip_debuginfo_args());
    for pkg in packages {
        cmd.args(["-p", pkg]);
    }
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run {CROSS_CARGO}: {e}"))?;
    if !status.success() {
        return Err(format!("{}: cross build failed ({status})", p.dir));
    }
    Ok(p.artifact_dir(root))
}

/// Builds the FMU libraries of every platform in `platforms` whose
/// toolchain is installed; returns the platforms built. A missing
/// toolchain is reported on stderr, with what to install.
pub fn build_platforms(
    root: &Path,
    platforms: &[&'static Platform],
) -> Result<Vec<&'static Platform>, String> {
    let mut built = Vec::new();
    let packages: Vec<String> = all()
        .into_iter()
        .flat_map(|f| [f.package, f.package3])
        .collect();
    for p in platforms {
        if p.target.is_none() {
            build_libraries(root)?;
            built.push(*p);
            continue;
        }
        let missing = p.missing();
        if !missing.is_empty() {
            eprintln!(
                "package: no {} binaries: missing {}; `bash scripts/setup-cross.sh` installs them",
                p.dir,
                missing.join(", ")
            );
            continue;
        }
        cross_build(root, p, &packages)?;
        built.push(*p);
    }
    Ok(built)
}

/// Builds the cdylibs in release mode with cargo.
pub fn build_libraries(root: &Path) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root)
        .args(["build", "--release"])
        .args(strip_debuginfo_args());
    for f in all() {
        cmd.args(["-p", &f.package, "-p", &f.package3]);
    }
    let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!(
            "cargo build of the FMU libraries failed ({status})"
        ));
    }
    Ok(())
}

/// Writes `build/<Id>.fmu` (FMI 2.0) and `build/fmi3/<Id>.fmu` (FMI 3.0)
/// for every FMU with the built libraries of `platforms`.
pub fn write_archives(root: &Path, platforms: &[&Platform]) -> Result<Vec<PathBuf>, String> {
    let out_dir = root.join("build");
    let mut written = Vec::new();
    for f in all() {
        let (info, table) = ((f.info)(), (f.table)());
        let guid = xml::guid(&info, &table);
        written.push(write_archive(
            &out_dir.join(format!("{}.fmu", f.id)),
            &xml::model_description(&info, &table),
            &documentation(&info, &table, &guid),
            platforms
                .iter()
                .map(|p| (p, f.id.to_owned(), p.dir))
                .collect(),
            root,
            f.id,
        )?);
        let token = afsmc_fmi3::xml::instantiation_token(&info, &table);
        written.push(write_archive(
            &out_dir.join("fmi3").join(format!("{}.fmu", f.id)),
            &afsmc_fmi3::xml::model_description(&info, &table),
            &documentation3(&info, &table, &token)?,
            platforms
                .iter()
                .map(|p| (p, crate::fmus::library3_of(f.id), p.dir3))
                .collect(),
            root,
            f.id,
        )?);
    }
    Ok(written)
}

/// One archive: the XML, each platform's library (the cdylib named
/// `library`, stored as `binaries/<dir>/<Id>.<suffix>`) and the
/// documentation.
fn write_archive(
    path: &Path,
    model_description: &str,
    documentation: &str,
    libraries: Vec<(&&Platform, String, &str)>,
    root: &Path,
    id: &str,
) -> Result<PathBuf, String> {
    let mut libs = Vec::new();
    for (p, library, dir) in libraries {
        let lib = p.artifact_dir(root).join(p.library_file(&library));
        let bytes = std::fs::read(&lib)
            .map_err(|e| format!("{}: {e} (build the libraries first)", lib.display()))?;
        libs.push((format!("binaries/{dir}/{id}.{}", p.suffix), bytes));
    }
    std::fs::create_dir_all(path.parent().expect("under build/")).map_err(|e| e.to_string())?;
    let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut z = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let mut put = |name: &str, data: &[u8]| -> Result<(), String> {
        z.start_file(name, opts).map_err(|e| e.to_string())?;
        z.write_all(data).map_err(|e| e.to_string())
    };
    put("modelDescription.xml", model_description.as_bytes())?;
    for (name, bytes) in &libs {
        put(name, bytes)?;
    }
    put("documentation/index.html", documentation.as_bytes())?;
    z.finish().map_err(|e| e.to_string())?;
    Ok(path.to_owned())
}
