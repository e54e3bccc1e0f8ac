//! The C API from C (docs/capi.md): `tests/c/voltage_loop.c`, compiled by
//! the system's cc against `include/afsmc.h` and the host's static library
//! `target/release/libafsmc_capi.a`, runs the paper's 10 s voltage loop
//! with the ArmPlant FMU (unpacked from build/ArmPlant.fmu, dlopen, its FMI
//! 2.0 functions), and its commands equal the AfsmcController FMU's in the
//! Rust master's loop, bit for bit, every step. Needs build/*.fmu,
//! build/*.ssp and the static library (scripts/test.sh makes them).

use std::path::{Path, PathBuf};
use std::process::Command;

use afsmc::master::{self, SimOptions};
use afsmc::ssp;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("capi-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// Compiles the C `sources` (with `include/` and `tests/c/` on the
/// include path) against the host's static library into `exe`.
pub fn compile(sources: &[PathBuf], exe: &Path) {
    let lib = root().join("target/release/libafsmc_capi.a");
    assert!(
        lib.is_file(),
        "{} is missing: `cargo build --release -p afsmc-capi` (scripts/test.sh does)",
        lib.display()
    );
    let out = Command::new("cc")
        .args([
            "-std=c99",
            "-O2",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-ffp-contract=off",
        ])
        .arg("-I")
        .arg(root().join("include"))
        .arg("-I")
        .arg(root().join("tests/c"))
        .args(sources)
        .arg(&lib)
        .args(["-ldl", "-lm", "-lpthread", "-o"])
        .arg(exe)
        .output()
        .expect("run cc");
    assert!(
        out.status.success(),
        "cc {sources:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs the Cortex-M7 image `elf` on QEMU's mps2-an500 with semihosting.
fn run_cortex_m7(elf: &Path) -> std::process::Output {
    Command::new("qemu-system-arm")
        .args(["-M", "mps2-an500", "-nodefaults", "-display", "none"])
        .args(["-semihosting-config", "enable=on,target=native", "-kernel"])
        .arg(elf)
        .output()
        .expect("run qemu-system-arm (`bash scripts/setup-cross.sh` installs it)")
}

/// The value reference of `name` in a model description.
fn vr(xml: &str, name: &str) -> String {
    let key = format!("name=\"{name}\" valueReference=\"");
    let at = xml.find(&key).unwrap_or_else(|| panic!("no {name}")) + key.len();
    xml[at..].chars().take_while(char::is_ascii_digit).collect()
}

#[test]
fn the_c_loop_equals_the_fmu_loop_bit_for_bit() {
    const STEPS: usize = 10_000;
    let exe = scratch("voltage_loop");
    compile(&[root().join("tests/c/voltage_loop.c")], &exe);

    // The plant, unpacked as a master does.
    let dir = scratch("ArmPlant");
    let f = std::fs::File::open(root().join("build/ArmPlant.fmu")).expect("build/ArmPlant.fmu");
    zip::ZipArchive::new(f).unwrap().extract(&dir).unwrap();
    let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).unwrap();
    let guid = xml
        .split("guid=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .unwrap()
        .to_owned();
    let mut args = vec![
        dir.join("binaries/linux64/ArmPlant.so")
            .display()
            .to_string(),
        guid,
        STEPS.to_string(),
    ];
    for base in ["u", "X", "q", "I"] {
        for i in 1..=3 {
            args.push(vr(&xml, &format!("{base}[{i}]")));
        }
    }
    args.push(vr(&xml, "actuation"));
    let out = Command::new(&exe).args(&args).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let c: Vec<[u64; 3]> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let w: Vec<u64> = l
                .split_whitespace()
                .skip(1)
                .map(|h| u64::from_str_radix(h, 16).unwrap())
                .collect();
            [w[0], w[1], w[2]]
        })
        .collect();
    assert_eq!(c.len(), STEPS + 1);

    // The same loop of FMUs in the Rust master.
    let loaded = ssp::load(&root().join("build/AfsmcLoop.ssp")).unwrap();
    let record: Vec<String> = (1..=3).map(|i| format!("controller.u[{i}]")).collect();
    let fmu = master::simulate(
        &loaded.system,
        &SimOptions {
            stop: STEPS as f64 * 1e-3,
            record: Some(record.clone()),
            ..SimOptions::default()
        },
    )
    .unwrap();
    assert_eq!(fmu.columns, record);
    for (k, (row, c)) in fmu.rows().zip(&c).enumerate() {
        let want = [row[0].to_bits(), row[1].to_bits(), row[2].to_bits()];
        assert_eq!(
            &want, c,
            "step {k}: the C loop's u differs from the FMU loop's"
        );
    }
    // The loop moved: the command is not the same at start and end.
    assert_ne!(c[1], c[STEPS]);
}

/// Compiles C `sources` for the Cortex-M7 (mps2-an500) against the C
/// API's static library of that core, with tests/c's start-up and linker
/// script, into `elf`.
fn compile_cortex_m7(sources: &[&str], defines: &[&str], elf: &Path) {
    let lib = afsmc::firmware::capi_lib(root(), afsmc::firmware::Core::M7);
    assert!(
        lib.is_file(),
        "{} is missing: `afsmc firmware` builds it (scripts/test.sh does)",
        lib.display()
    );
    let c = root().join("tests/c");
    let out = Command::new("arm-none-eabi-gcc")
        .args([
            "-mcpu=cortex-m7",
            "-mfpu=fpv5-d16",
            "-mfloat-abi=hard",
            "-mthumb",
        ])
        .args([
            "-O2",
            "-ffp-contract=off",
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
        ])
        .args(defines)
        .arg("-nostartfiles")
        .arg("-T")
        .arg(c.join("cortex_m.ld"))
        .arg("-I")
        .arg(root().join("include"))
        .arg("-I")
        .arg(&c)
        .args(sources.iter().map(|s| c.join(s)))
        .arg(c.join("cortex_m_main.c"))
        .arg(&lib)
        .args(["--specs=nano.specs", "-lc", "-lgcc", "-Wl,--gc-sections"])
        .arg("-Wl,--no-warn-execstack")
        .arg("-o")
        .arg(elf)
        .output()
        .expect("run arm-none-eabi-gcc (`bash scripts/setup-cross.sh` installs it)");
    assert!(
        out.status.success(),
        "arm-none-eabi-gcc: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// tests/c/recorded.c, every law on recorded inputs, prints the same lines
/// on the host and on the Cortex-M7 under QEMU: the same bits.
#[test]
fn the_cortex_m7_build_gives_the_hosts_bits() {
    let host = scratch("recorded_host");
    let c = root().join("tests/c");
    compile(&[c.join("recorded.c"), c.join("host_main.c")], &host);
    let on_host = Command::new(&host).output().unwrap();
    assert!(on_host.status.success());
    let on_host = String::from_utf8(on_host.stdout).unwrap();

    let elf = scratch("recorded.elf");
    compile_cortex_m7(&["recorded.c"], &[], &elf);
    let run = run_cortex_m7(&elf);
    assert!(
        run.status.success(),
        "the Cortex-M program exited with {}",
        run.status
    );
    // Semihosting writes to QEMU's stderr, with QEMU's own warnings.
    let on_target: String = String::from_utf8(run.stderr)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with("qemu-system-arm:"))
        .map(|l| format!("{l}\n"))
        .collect();
    // 200 steps of four laws and the saved state, every status 0.
    assert_eq!(on_host.lines().count(), 4 * 200 + 1);
    assert!(on_host.lines().all(|l| l.split(' ').nth(2) == Some("00")));
    for (k, (a, b)) in on_host.lines().zip(on_target.lines()).enumerate() {
        assert_eq!(a, b, "line {}: host against Cortex-M7", k + 1);
    }
    assert_eq!(on_host, on_target);
}

/// The flash and RAM of a Cortex-M7 image with one law alone (init with
/// the defaults and a step, `--gc-sections`), for docs/capi.md: printed,
/// and each must fit the parts the docs name (1 MiB of flash).
#[test]
fn each_law_alone_fits_a_cortex_m7() {
    for law in ["voltage", "torque", "joint_pid", "computed_torque"] {
        let elf = scratch(&format!("{law}.elf"));
        compile_cortex_m7(
            &["one_law.c"],
            &[&format!("-DLAW={law}"), "-DAFSMC_APP=afsmc_one_law"],
            &elf,
        );
        let size = afsmc::firmware::image_size(&elf).unwrap();
        eprintln!(
            "{law}: flash {} bytes, static RAM {} bytes",
            size.flash, size.ram
        );
        assert!(size.flash > 0 && size.flash < 1 << 20, "{law}: {size:?}");
        let run = run_cortex_m7(&elf);
        assert!(run.status.success(), "{law}: exited with {}", run.status);
    }
}

/// examples/c/step.c, the README's example, builds as its first line says
/// and prints the command of the law it calls.
#[test]
fn the_readme_example_builds_and_runs() {
    let exe = scratch("step");
    compile(&[root().join("examples/c/step.c")], &exe);
    let out = Command::new(&exe).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    // The same step through the law itself.
    use afsmc::control::{Afsmc, AfsmcInputs, AfsmcParams};
    let mut p = AfsmcParams::default();
    p.alpha[0] = 25.0;
    let u = Afsmc::new(p)
        .unwrap()
        .step(
            0.0,
            1e-3,
            &AfsmcInputs {
                x: [0.71, 0.0355, 0.2775].into(),
                q: [0.05, 0.427, -1.461].into(),
                ..Default::default()
            },
        )
        .unwrap()
        .u;
    assert_eq!(text, format!("u = {:.6} {:.6} {:.6} V\n", u[0], u[1], u[2]));
}
