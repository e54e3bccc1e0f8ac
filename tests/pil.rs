//! Processor-in-the-loop (docs/embedded.md): the controllers' laws in the
//! firmware on QEMU's Cortex-M7 and Cortex-M4F boards, the plant FMU on the
//! host, against the FMU loops of build/.
//!
//! Needs build/*.fmu and build/*.ssp (`afsmc package`) and the firmware of
//! both cores (`afsmc firmware`): scripts/test.sh makes them first.
//!
//! Every comparison is to the bit: the firmware runs the FMU's own model
//! code (crates/model, built `no_std`), every f64 crosses the link as its
//! eight bytes, and the calls are the FMU's.

use std::path::{Path, PathBuf};

use afsmc::embedded::{self, COST_LOOPS};
use afsmc::firmware::Core;
use afsmc::master::{self, Parameter, PilTarget, SimOptions};
use afsmc::ssp::{self, loops::LoopKind};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn firmware(core: Core) -> PathBuf {
    let elf = core.elf(&root());
    assert!(
        elf.is_file(),
        "{} is missing: run `afsmc firmware` (scripts/test.sh does) first",
        elf.display()
    );
    elf
}

/// The loop's system and the unpacked SSP its FMU paths point into (kept
/// alive by the caller).
fn system(kind: LoopKind) -> (master::System, ssp::LoadedSsp) {
    let path = root().join("build").join(kind.ssp_name());
    assert!(
        path.is_file(),
        "{} is missing: run scripts/package.sh first",
        path.display()
    );
    let loaded = ssp::load(&path).unwrap();
    (loaded.system.clone(), loaded)
}

/// The paper's loop for 2 s on each core equals the FMU loop to the bit,
/// and the target counted every update.
#[test]
fn the_voltage_loop_on_either_core_equals_the_fmu_loop() {
    for core in Core::ALL {
        firmware(core);
        let row = embedded::pil_loop(&root(), LoopKind::Voltage, core, 2.0)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(row.rows, 2001);
        let c = &row.cost;
        assert_eq!(c.core, core);
        // The initial command and 2000 doSteps.
        assert_eq!(c.report.updates, 2001);
        assert!(c.report.ticks_max > 0 && c.instructions_per_tick > 0.0);
        assert!(
            c.report.stack_peak > 0 && c.report.stack_peak < c.report.stack_size,
            "stack {} of {}",
            c.report.stack_peak,
            c.report.stack_size
        );
    }
}

/// Every controller law runs on both cores, each loop equal to its FMU
/// loop, and f64 in hardware (the M7) costs fewer instructions than in
/// software (the M4F) for every one.
#[test]
fn every_controller_runs_on_both_cores_and_hardware_f64_is_cheaper() {
    for core in Core::ALL {
        firmware(core);
    }
    let table = embedded::cost_table(&root(), 0.2).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(table.rows.len(), 2 * COST_LOOPS.len());
    for kind in COST_LOOPS {
        let cost = |core: Core| {
            table
                .rows
                .iter()
                .find(|r| r.kind == kind && r.cost.core == core)
                .map(|r| r.cost.instructions_mean())
                .unwrap()
        };
        let (m7, m4) = (cost(Core::M7), cost(Core::M4f));
        assert!(m7 > 0.0 && m7 < m4, "{kind:?}: M7 {m7}, M4F {m4}");
    }
    let md = embedded::cost_markdown(&table);
    assert_eq!(md.lines().filter(|l| l.starts_with("| Afsmc")).count(), 4);
}

/// A parameter the law refuses is refused before the run, with the name
/// and the words of the FMU's own refusal.
#[test]
fn an_impossible_parameter_is_refused_by_name_as_by_the_fmu() {
    let (mut sys, _unpacked) = system(LoopKind::Voltage);
    sys.set_parameter(Parameter::parse("controller.P0[1]=1").unwrap());
    let opts = SimOptions {
        stop: 0.01,
        ..SimOptions::default()
    };
    let on_target = master::simulate(
        &sys,
        &SimOptions {
            pil: Some(PilTarget {
                core: Core::M7,
                elf: firmware(Core::M7),
            }),
            ..opts.clone()
        },
    )
    .map(|_| ())
    .unwrap_err()
    .to_string();
    let fmu = master::simulate(&sys, &opts)
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(on_target.contains("P0[1]"), "{on_target}");
    // The FMU's message names the parameter and what is wrong: the PIL
    // run's carries the same words (its host-side validation is the FMU's).
    let reason = fmu.split("P0[1]").nth(1).unwrap();
    assert!(on_target.contains(reason.trim()), "{on_target}\n{fmu}");
}

/// A firmware that is not there, or not for the core asked, is refused
/// with what to do.
#[test]
fn a_missing_or_wrong_firmware_is_named() {
    let (sys, _unpacked) = system(LoopKind::JointPid);
    let run = |core: Core, elf: &Path| {
        master::simulate(
            &sys,
            &SimOptions {
                stop: 0.01,
                pil: Some(PilTarget {
                    core,
                    elf: elf.to_owned(),
                }),
                ..SimOptions::default()
            },
        )
        .map(|_| ())
        .unwrap_err()
        .to_string()
    };
    let missing = run(Core::M7, Path::new("/nonexistent/afsmc-firmware"));
    assert!(missing.contains("afsmc firmware"), "{missing}");
    let wrong = run(Core::M7, &firmware(Core::M4f));
    assert!(wrong.contains("built for the cortex-m4f"), "{wrong}");
}

/// The comparison names the first step and variable that differ: a loop
/// on the target against an FMU loop whose controller has one gain
/// changed.
#[test]
fn a_difference_is_named_by_step_and_variable() {
    let (base, _unpacked) = system(LoopKind::JointPid);
    let mut changed = base.clone();
    changed.set_parameter(Parameter::parse("controller.Kp[2]=100").unwrap());
    let opts = SimOptions {
        stop: 0.05,
        ..SimOptions::default()
    };
    let on_target = master::simulate(
        &base,
        &SimOptions {
            pil: Some(PilTarget::of(&root(), Core::M7)),
            ..opts.clone()
        },
    )
    .unwrap();
    let fmu = master::simulate(&changed, &opts).unwrap();
    let d = on_target
        .first_difference(&fmu)
        .unwrap()
        .expect("a changed gain changes the loop");
    // The named cell is where the two part, and no earlier row differs.
    let j = on_target
        .column_index(&d.column)
        .expect("a recorded column");
    let n = on_target.columns.len();
    assert_ne!(
        on_target.values[d.step * n + j].to_bits(),
        fmu.values[d.step * n + j].to_bits()
    );
    assert_eq!(
        on_target.values[..d.step * n],
        fmu.values[..d.step * n],
        "rows before step {} are equal",
        d.step
    );
    assert!(d.to_string().contains(&format!("step {}", d.step)), "{d}");
}
