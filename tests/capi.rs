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

/// Compiles `source` with the host's static library into `exe`.
pub fn compile(source: &Path, exe: &Path) {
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
        .arg(source)
        .arg(&lib)
        .args(["-ldl", "-lm", "-lpthread", "-o"])
        .arg(exe)
        .output()
        .expect("run cc");
    assert!(
        out.status.success(),
        "cc {}: {}",
        source.display(),
        String::from_utf8_lossy(&out.stderr)
    );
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
    compile(&root().join("tests/c/voltage_loop.c"), &exe);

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
