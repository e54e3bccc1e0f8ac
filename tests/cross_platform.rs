//! The archives' three platforms (docs/fmi.md, section "Platforms"): each
//! `build/<Id>.fmu` carries `binaries/linux64/<Id>.so`,
//! `binaries/win64/<Id>.dll` and `binaries/aarch64-linux/<Id>.so`; every
//! binary exports exactly the linux64 library's 34 `fmi2*` functions and
//! needs only what a plain Windows or Debian installation has, and none of
//! them takes a maths function from the C library; a real importer
//! (crates/xhost) built for each platform runs the cross-platform checks
//! on its own binaries (win64 under Wine, aarch64 under qemu-user) and gets
//! the linux64 numbers bit for bit. The host also runs the closed loop
//! through the FMI 3.0 archives' library of its platform
//! (`binaries/x86_64-linux`, `x86_64-windows`, `aarch64-linux` of
//! `build/fmi3/`), which must equal the FMI 2.0 loop bit for bit.
//!
//! Each FMU that declares Model Exchange (the plant) is also run as Model
//! Exchange through both versions' libraries by the host's own fixed-step
//! Runge-Kutta solver (tests/fmi_host/me.rs); those records must be equal
//! across platforms and between the FMI 2.0 and FMI 3.0 libraries, bit
//! for bit.
//!
//! The FMI 3.0 archives `build/fmi3/<Id>.fmu` (issue 15) carry the same
//! three platforms under FMI 3.0's platform tuples (`x86_64-linux`,
//! `x86_64-windows`, `aarch64-linux`); every one of their binaries exports
//! exactly the 75 functions of the standard's `fmi3FunctionTypes.h`
//! (common, Model Exchange, Co-Simulation and Scheduled Execution: a
//! library exports them all, 2_5), nothing else, and has the same import
//! rules as the FMI 2.0 ones; the importer's FMI 3.0 part
//! (crates/xhost/src/fmi3.rs) runs each platform's FMI 3.0 binaries and
//! gets the x86_64-linux numbers bit for bit.
//!
//! Needs `bash scripts/setup-cross.sh` and `scripts/package.sh` first
//! (scripts/test.sh runs both).

use afsmc::package::{self, Platform, PLATFORMS};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Every FMU of the one list (`afsmc_fmus::for_each_fmu!`).
const IDS: &[&str] = afsmc::fmus::NAMES;

/// C library functions the model must not call (crates/model's
/// physics::math): their results differ between glibc, mingw and the x87
/// settings (`fmod`, exact in a correct implementation, is msvcrt's on
/// Windows: not checked here, so not used either).
const C_MATHS: [&str; 24] = [
    "sin", "cos", "tan", "sincos", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "exp",
    "exp2", "expm1", "log", "log1p", "log2", "log10", "pow", "hypot", "cbrt", "fmod", "fma",
    "sqrt",
];

/// The DLLs a win64 binary may import: parts of every Windows since 7.
const WINDOWS_SYSTEM: [&str; 7] = [
    "ADVAPI32.dll",
    "KERNEL32.dll",
    "msvcrt.dll",
    "ntdll.dll",
    "USERENV.dll",
    "WS2_32.dll",
    "bcrypt.dll",
];

/// The shared libraries a Linux binary may need: glibc's and GCC's
/// runtime, on every Debian installation.
const LINUX_SYSTEM: [&str; 5] = [
    "libc.so.6",
    "libm.so.6",
    "libgcc_s.so.1",
    "ld-linux-x86-64.so.2",
    "ld-linux-aarch64.so.1",
];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn scratch() -> PathBuf {
    let d = package::cross_target_dir(root()).join("test");
    std::fs::create_dir_all(&d).expect("scratch directory");
    d
}

/// The binary of `id` for `p`, unpacked from `build/<id>.fmu` into the
/// scratch directory.
fn unpacked(id: &str, p: &Platform) -> PathBuf {
    let fmu = root().join("build").join(format!("{id}.fmu"));
    let file = std::fs::File::open(&fmu)
        .unwrap_or_else(|e| panic!("{}: {e} (run scripts/package.sh)", fmu.display()));
    let mut zip = zip::ZipArchive::new(file).expect("a zip archive");
    let name = format!("binaries/{}/{id}.{}", p.dir, p.suffix);
    let mut entry = zip.by_name(&name).unwrap_or_else(|e| {
        panic!(
            "{}: no {name} ({e}); `bash scripts/setup-cross.sh` then scripts/package.sh",
            fmu.display()
        )
    });
    let out = scratch().join(p.dir).join(format!("{id}.{}", p.suffix));
    std::fs::create_dir_all(out.parent().expect("parent")).expect("mkdir");
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut entry, &mut bytes).expect("read entry");
    // Written aside and renamed: tests running at the same time unpack the
    // same file, and none may read it half written.
    let part = out.with_extension(format!(
        "{}.{:?}.part",
        std::process::id(),
        std::thread::current().id()
    ));
    std::fs::write(&part, bytes).expect("write binary");
    std::fs::rename(&part, &out).expect("rename binary");
    out
}

/// The FMI 3.0 platform tuple (2_5) of an FMI 2.0 platform folder.
fn fmi3_dir(p: &Platform) -> &'static str {
    match p.dir {
        "linux64" => "x86_64-linux",
        "win64" => "x86_64-windows",
        "aarch64-linux" => "aarch64-linux",
        other => panic!("no FMI 3.0 tuple for {other}"),
    }
}

/// The binary of `id` for `p`, unpacked from `build/fmi3/<id>.fmu`.
fn unpacked3(id: &str, p: &Platform) -> PathBuf {
    // $AFSMC_FMU3_DIR: a deliberately broken build (docs/conformance.md).
    let dir = std::env::var_os("AFSMC_FMU3_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("build").join("fmi3"));
    let fmu = dir.join(format!("{id}.fmu"));
    let file = std::fs::File::open(&fmu)
        .unwrap_or_else(|e| panic!("{}: {e} (run scripts/package.sh)", fmu.display()));
    let mut zip = zip::ZipArchive::new(file).expect("a zip archive");
    let name = format!("binaries/{}/{id}.{}", fmi3_dir(p), p.suffix);
    let mut entry = zip.by_name(&name).unwrap_or_else(|e| {
        panic!(
            "{}: no {name} ({e}); `bash scripts/setup-cross.sh` then scripts/package.sh",
            fmu.display()
        )
    });
    let out = scratch()
        .join("fmi3")
        .join(fmi3_dir(p))
        .join(format!("{id}.{}", p.suffix));
    std::fs::create_dir_all(out.parent().expect("parent")).expect("mkdir");
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut entry, &mut bytes).expect("read entry");
    let part = out.with_extension(format!(
        "{}.{:?}.part",
        std::process::id(),
        std::thread::current().id()
    ));
    std::fs::write(&part, bytes).expect("write binary");
    std::fs::rename(&part, &out).expect("rename binary");
    out
}

/// Writes `FMI3_FUNCTIONS`, and a function that names each as a field of
/// fmi-sys's `Fmi3Binding` (bindgen of the standard's fmi3Functions.h):
/// a name that is not a function of the header does not compile.
macro_rules! fmi3_functions {
    ($($f:ident)*) => {
        /// Every function of fmi3FunctionTypes.h (FMI 3.0.2), in its order.
        const FMI3_FUNCTIONS: &[&str] = &[$(stringify!($f)),*];
        #[allow(dead_code)]
        fn every_name_is_a_function_of_the_header(b: &fmi_sys::fmi3::Fmi3Binding) {
            $(let _ = &b.$f;)*
        }
    };
}

fmi3_functions! {
    fmi3GetVersion fmi3SetDebugLogging fmi3InstantiateModelExchange fmi3InstantiateCoSimulation
    fmi3InstantiateScheduledExecution fmi3FreeInstance fmi3EnterInitializationMode
    fmi3ExitInitializationMode fmi3EnterEventMode fmi3Terminate fmi3Reset fmi3GetFloat32
    fmi3GetFloat64 fmi3GetInt8 fmi3GetUInt8 fmi3GetInt16 fmi3GetUInt16 fmi3GetInt32
    fmi3GetUInt32 fmi3GetInt64 fmi3GetUInt64 fmi3GetBoolean fmi3GetString fmi3GetBinary
    fmi3GetClock fmi3SetFloat32 fmi3SetFloat64 fmi3SetInt8 fmi3SetUInt8 fmi3SetInt16
    fmi3SetUInt16 fmi3SetInt32 fmi3SetUInt32 fmi3SetInt64 fmi3SetUInt64 fmi3SetBoolean
    fmi3SetString fmi3SetBinary fmi3SetClock fmi3GetNumberOfVariableDependencies
    fmi3GetVariableDependencies fmi3GetFMUState fmi3SetFMUState fmi3FreeFMUState
    fmi3SerializedFMUStateSize fmi3SerializeFMUState fmi3DeserializeFMUState
    fmi3GetDirectionalDerivative fmi3GetAdjointDerivative fmi3EnterConfigurationMode
    fmi3ExitConfigurationMode fmi3GetIntervalDecimal fmi3GetIntervalFraction
    fmi3GetShiftDecimal fmi3GetShiftFraction fmi3SetIntervalDecimal fmi3SetIntervalFraction
    fmi3SetShiftDecimal fmi3SetShiftFraction fmi3EvaluateDiscreteStates
    fmi3UpdateDiscreteStates fmi3EnterContinuousTimeMode fmi3CompletedIntegratorStep
    fmi3SetTime fmi3SetContinuousStates fmi3GetContinuousStateDerivatives
    fmi3GetEventIndicators fmi3GetContinuousStates fmi3GetNominalsOfContinuousStates
    fmi3GetNumberOfEventIndicators fmi3GetNumberOfContinuousStates fmi3EnterStepMode
    fmi3GetOutputDerivatives fmi3DoStep fmi3ActivateModelPartition
}

fn run(program: &str, args: &[&str], file: &Path) -> String {
    let out = Command::new(program)
        .args(args)
        .arg(file)
        .output()
        .unwrap_or_else(|e| panic!("run {program}: {e}"));
    assert!(
        out.status.success(),
        "{program} {}: {}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The binary's exported functions, what it imports (libraries,
/// functions), and every name in its symbol table (the FMU libraries keep
/// their symbols: Cargo.toml's release profile strips only debug
/// information), where a statically linked C function shows.
struct Linkage {
    exports: BTreeSet<String>,
    libraries: BTreeSet<String>,
    functions: BTreeSet<String>,
    symbols: BTreeSet<String>,
}

fn nm_tool(p: &Platform) -> &'static str {
    match p.dir {
        "win64" => "x86_64-w64-mingw32-nm",
        "aarch64-linux" => "aarch64-linux-gnu-nm",
        _ => "nm",
    }
}

fn linkage(file: &Path, p: &Platform) -> Linkage {
    let symbols = run(nm_tool(p), &["--format=posix"], file)
        .lines()
        .filter_map(|l| Some(l.split_whitespace().next()?.split('@').next()?.to_owned()))
        .collect();
    if p.suffix == "dll" {
        let mut l = pe_linkage(&run("x86_64-w64-mingw32-objdump", &["-p"], file));
        l.symbols = symbols;
        return l;
    }
    let nm = nm_tool(p);
    let dynamic = |flag: &str| -> BTreeSet<String> {
        run(nm, &["-D", flag, "--format=posix"], file)
            .lines()
            .filter_map(|l| {
                let mut it = l.split_whitespace();
                let name = it.next()?;
                let kind = it.next()?;
                (flag == "--undefined-only" || matches!(kind, "T" | "t" | "D" | "d" | "B" | "b"))
                    .then(|| name.split('@').next().unwrap_or(name).to_owned())
            })
            .collect()
    };
    let libraries = run("readelf", &["-d"], file)
        .lines()
        .filter(|l| l.contains("(NEEDED)"))
        .filter_map(|l| Some(l.split('[').nth(1)?.trim_end_matches(']').to_owned()))
        .collect();
    Linkage {
        exports: dynamic("--defined-only"),
        libraries,
        functions: dynamic("--undefined-only"),
        symbols,
    }
}

/// Export and import tables from `objdump -p` of a PE file.
fn pe_linkage(text: &str) -> Linkage {
    let mut l = Linkage {
        exports: BTreeSet::new(),
        libraries: BTreeSet::new(),
        functions: BTreeSet::new(),
        symbols: BTreeSet::new(),
    };
    let mut in_exports = false;
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with("[Ordinal/Name Pointer] Table") {
            in_exports = true;
        } else if in_exports && t.starts_with('[') {
            if let Some(name) = t.split(']').nth(1) {
                l.exports.insert(name.trim().to_owned());
            }
        } else if in_exports && t.is_empty() {
            in_exports = false;
        }
        if let Some(dll) = t.strip_prefix("DLL Name: ") {
            l.libraries.insert(dll.to_owned());
        }
        // Import lines: "<hint-rva> <hint> <name>" under each DLL.
        let parts: Vec<&str> = t.split_whitespace().collect();
        if parts.len() == 3
            && parts[0].chars().all(|c| c.is_ascii_hexdigit())
            && parts[1].chars().all(|c| c.is_ascii_digit())
        {
            l.functions.insert(parts[2].to_owned());
        }
    }
    l
}

#[test]
fn every_archive_carries_every_platform() {
    for &id in IDS {
        for p in &PLATFORMS {
            let f = unpacked(id, p);
            assert!(
                std::fs::metadata(&f).expect("unpacked").len() > 100_000,
                "{}: too small for an FMU library",
                f.display()
            );
        }
    }
}

#[test]
fn every_binary_exports_the_fmi2_functions_and_imports_only_system_libraries() {
    for &id in IDS {
        let native = linkage(&unpacked(id, &PLATFORMS[0]), &PLATFORMS[0]);
        // The common and Co-Simulation functions; with Model Exchange (the
        // plant) its ten functions too (tests/fmu_structure.rs names them).
        let me = afsmc::fmus::with_model_exchange(id);
        assert_eq!(
            native.exports.len(),
            if me { 44 } else { 34 },
            "{id} linux64: {:?}",
            native.exports
        );
        assert!(native.exports.iter().all(|s| s.starts_with("fmi2")));
        for p in &PLATFORMS {
            let l = linkage(&unpacked(id, p), p);
            assert_eq!(l.exports, native.exports, "{id} {}: exports", p.dir);
            let allowed: &[&str] = if p.suffix == "dll" {
                &WINDOWS_SYSTEM
            } else {
                &LINUX_SYSTEM
            };
            for lib in &l.libraries {
                assert!(
                    allowed.contains(&lib.as_str()),
                    "{id} {}: needs {lib}, not part of a plain installation",
                    p.dir
                );
            }
            assert!(l.symbols.len() > 100, "{id} {}: no symbol table", p.dir);
            let maths: BTreeSet<&String> = l
                .functions
                .iter()
                .chain(&l.symbols)
                .filter(|f| C_MATHS.contains(&f.as_str()))
                .collect();
            assert!(
                maths.is_empty(),
                "{id} {}: imports the C library's {maths:?} (use physics::math)",
                p.dir
            );
        }
    }
}

/// Checks the import rules of one binary (system libraries only, no C
/// maths function, a symbol table).
fn check_imports(what: &str, p: &Platform, l: &Linkage) {
    let allowed: &[&str] = if p.suffix == "dll" {
        &WINDOWS_SYSTEM
    } else {
        &LINUX_SYSTEM
    };
    for lib in &l.libraries {
        assert!(
            allowed.contains(&lib.as_str()),
            "{what}: needs {lib}, not part of a plain installation"
        );
    }
    assert!(l.symbols.len() > 100, "{what}: no symbol table");
    let maths: BTreeSet<&String> = l
        .functions
        .iter()
        .chain(&l.symbols)
        .filter(|f| C_MATHS.contains(&f.as_str()))
        .collect();
    assert!(
        maths.is_empty(),
        "{what}: imports the C library's {maths:?} (use physics::math)"
    );
}

#[test]
fn every_fmi3_archive_carries_every_platform() {
    for &id in IDS {
        for p in &PLATFORMS {
            let f = unpacked3(id, p);
            assert!(
                std::fs::metadata(&f).expect("unpacked").len() > 100_000,
                "{}: too small for an FMU library",
                f.display()
            );
        }
    }
}

#[test]
fn every_fmi3_binary_exports_exactly_the_fmi3_functions_and_imports_only_system_libraries() {
    let want: BTreeSet<String> = FMI3_FUNCTIONS.iter().map(|s| s.to_string()).collect();
    assert_eq!(want.len(), 75, "fmi3FunctionTypes.h declares 75 functions");
    for &id in IDS {
        for p in &PLATFORMS {
            let what = format!("{id} FMI 3.0 {}", fmi3_dir(p));
            let l = linkage(&unpacked3(id, p), p);
            let missing: Vec<&String> = want.difference(&l.exports).collect();
            let extra: Vec<&String> = l.exports.difference(&want).collect();
            assert!(
                missing.is_empty() && extra.is_empty(),
                "{what}: exports differ from fmi3FunctionTypes.h: missing {missing:?}, extra {extra:?}"
            );
            check_imports(&what, p, &l);
        }
    }
}

/// The host binary for `p`: built natively by cargo, or by the same cross
/// recipe as the FMU libraries.
fn host(p: &Platform) -> PathBuf {
    let dir = match p.target {
        None => {
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
            let ok = Command::new(cargo)
                .current_dir(root())
                .args(["build", "--release", "-p", "afsmc-xhost"])
                .status()
                .expect("run cargo");
            assert!(ok.success(), "cargo build -p afsmc-xhost failed");
            p.artifact_dir(root())
        }
        Some(_) => package::cross_build(root(), p, &["afsmc-xhost".to_owned()])
            .unwrap_or_else(|e| panic!("{e}")),
    };
    dir.join(format!(
        "afsmc-xhost{}",
        if p.suffix == "dll" { ".exe" } else { "" }
    ))
}

/// Runs the host of `p` on build/ and returns what it wrote.
fn run_host(p: &Platform) -> String {
    let exe = host(p);
    let out = scratch().join(format!("xhost-{}.txt", p.dir));
    let build = root().join("build");
    // Wine sees the Unix file system as drive Z:.
    let win = |q: &Path| format!("Z:{}", q.display()).replace('/', "\\");
    let mut cmd = match p.dir {
        "linux64" => Command::new(&exe),
        "win64" => {
            let mut c = Command::new("/usr/lib/wine/wine64");
            c.arg(&exe)
                .env("WINEPREFIX", scratch().join("wineprefix"))
                .env("WINEDEBUG", "-all")
                // No Mono or Gecko installer at the prefix's creation.
                .env("WINEDLLOVERRIDES", "mscoree,mshtml=");
            c
        }
        _ => {
            let mut c = Command::new("qemu-aarch64");
            c.args(["-L", "/usr/aarch64-linux-gnu"]).arg(&exe);
            c
        }
    };
    if p.dir == "win64" {
        cmd.arg(win(&out)).arg(win(&build));
    } else {
        cmd.arg(&out).arg(&build);
    }
    let res = cmd
        .output()
        .unwrap_or_else(|e| panic!("run the {} host: {e}", p.dir));
    assert!(
        res.status.success(),
        "{} host failed ({}): {}{}",
        p.dir,
        res.status,
        String::from_utf8_lossy(&res.stdout),
        String::from_utf8_lossy(&res.stderr)
    );
    std::fs::read_to_string(&out).expect("host output")
}

/// The records of a host's output: (tag, values).
fn records(text: &str) -> Vec<(String, Vec<f64>)> {
    text.lines()
        .map(|l| {
            let mut it = l.split_whitespace();
            let tag = format!("{} {}", it.next().unwrap_or(""), it.next().unwrap_or(""));
            let v = it
                .map(|h| f64::from_bits(u64::from_str_radix(h, 16).expect("hex")))
                .collect();
            (tag, v)
        })
        .collect()
}

/// Whether two records hold the same values to the bit, as many of each.
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

#[test]
fn a_truncated_or_changed_record_is_not_the_same() {
    let r = [1.0, -0.0, f64::MIN_POSITIVE];
    assert!(same_bits(&r, &r));
    assert!(!same_bits(&r, &r[..2]), "a truncated record");
    assert!(
        !same_bits(&r, &[1.0, 0.0, f64::MIN_POSITIVE]),
        "-0 against +0"
    );
}

#[test]
fn hosts_on_every_platform_pass_and_get_the_linux64_bits() {
    let native = run_host(&PLATFORMS[0]);
    let want = records(&native);
    // Each FMU of the list x 20 records alone, 10 000 closed-loop steps
    // through the FMI 2.0 libraries, 10 000 through the FMI 3.0 ones, each
    // FMU's FMI 3.0 library x 20 records alone (tag `fmi3-<Id>`,
    // crates/xhost/src/fmi3.rs), and per FMU with Model Exchange and per
    // version 21 records of the Model Exchange run and one of its counts.
    let alone = 20 * IDS.len();
    let me: Vec<&str> = IDS
        .iter()
        .copied()
        .filter(|id| afsmc::fmus::with_model_exchange(id))
        .collect();
    assert!(
        me.contains(&"ArmPlant"),
        "the plant declares Model Exchange"
    );
    assert_eq!(
        want.len(),
        alone + 2 * 10_000 + alone + me.len() * 2 * (21 + 1)
    );
    let values: usize = want.iter().map(|(_, v)| v.len()).sum();
    eprintln!("linux64: {} records, {values} values", want.len());
    for id in IDS {
        let tagged = |tag: String| {
            want.iter()
                .filter(|(t, _)| t.split(' ').next() == Some(&tag))
                .count()
        };
        assert_eq!(tagged(id.to_string()), 20, "{id}: FMI 2.0 records");
        assert_eq!(tagged(format!("fmi3-{id}")), 20, "{id}: FMI 3.0 records");
        let n_me = if me.contains(id) { 21 } else { 0 };
        assert_eq!(tagged(format!("me-{id}")), n_me, "{id}: FMI 2.0 ME records");
        assert_eq!(
            tagged(format!("me3-{id}")),
            n_me,
            "{id}: FMI 3.0 ME records"
        );
        let n_counts = usize::from(me.contains(id));
        assert_eq!(
            tagged(format!("me-{id}-events")),
            n_counts,
            "{id}: ME counts"
        );
        assert_eq!(
            tagged(format!("me3-{id}-events")),
            n_counts,
            "{id}: ME counts"
        );
    }
    for id in &me {
        // 12 states, derivatives, indicators and nominals, 3 Jacobian
        // columns of 12 (tests/fmi_host/me.rs).
        for (t, v) in want
            .iter()
            .filter(|(t, _)| t.starts_with(&format!("me-{id} ")))
        {
            assert_eq!(v.len(), 4 * 12 + 3 * 12, "{t}: values");
        }
        let counts = &want
            .iter()
            .find(|(t, _)| t == &format!("me-{id}-events 0"))
            .expect("the counts")
            .1;
        eprintln!(
            "{id} Model Exchange: {} time events, {} state events, {} input steps, {} right-hand sides",
            counts[0], counts[1], counts[2], counts[3]
        );
        // The run must have met every kind of event it is there to cross.
        assert!(
            counts[0] >= 1.0 && counts[1] >= 1.0 && counts[2] == 7.0,
            "{counts:?}"
        );
        assert!(counts[3] >= 8000.0, "{counts:?}");
    }
    for p in &PLATFORMS {
        let got = if p.target.is_none() {
            want.clone()
        } else {
            records(&run_host(p))
        };
        let loop2 = got.iter().filter(|(t, _)| t.starts_with("loop "));
        let loop3 = got.iter().filter(|(t, _)| t.starts_with("loop3 "));
        let (mut n, mut same) = (0, 0);
        for ((_, a), (_, b)) in loop2.zip(loop3) {
            n += 1;
            same += usize::from(same_bits(a, b));
        }
        assert_eq!(
            (n, same),
            (10_000, 10_000),
            "{}: the FMI 3.0 loop differs from the FMI 2.0 loop in {} of its steps",
            p.dir,
            n - same
        );
        for id in &me {
            let of = |prefix: &str| -> Vec<(String, &Vec<f64>)> {
                got.iter()
                    .filter_map(|(t, v)| Some((t.strip_prefix(prefix)?.to_owned(), v)))
                    .collect()
            };
            let (me2, me3) = (of(&format!("me-{id}")), of(&format!("me3-{id}")));
            assert_eq!(me2.len(), 22, "{} {id}: FMI 2.0 ME records", p.dir);
            assert_eq!(me3.len(), me2.len(), "{} {id}: FMI 3.0 ME records", p.dir);
            for ((t2, v2), (t3, v3)) in me2.iter().zip(&me3) {
                assert_eq!(t2, t3, "{} {id}: ME record order", p.dir);
                assert!(
                    same_bits(v2, v3),
                    "{} {id}: FMI 3.0 Model Exchange record `me3-{id}{t3}` differs from FMI 2.0's",
                    p.dir
                );
            }
        }
        assert_eq!(got.len(), want.len(), "{}: number of records", p.dir);
        let mut differing = 0;
        let mut worst = (0.0f64, String::new());
        for ((tw, vw), (tg, vg)) in want.iter().zip(&got) {
            assert_eq!(tw, tg, "{}: record order", p.dir);
            // A truncated record is a difference, not fewer comparisons.
            assert_eq!(vw.len(), vg.len(), "{}: values of `{tw}`", p.dir);
            for (a, b) in vw.iter().zip(vg) {
                if a.to_bits() != b.to_bits() {
                    differing += 1;
                    if (a - b).abs() >= worst.0 {
                        worst = ((a - b).abs(), tw.clone());
                    }
                }
            }
        }
        assert_eq!(
            differing, 0,
            "{}: {differing} values differ from linux64, the largest by {:e} at `{}`",
            p.dir, worst.0, worst.1
        );
    }
}
