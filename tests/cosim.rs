//! The closed loops through the packaged FMUs in the Rust co-simulation
//! master (issue 5). Needs build/*.fmu and build/*.ssp: scripts/test.sh
//! packages them first (`afsmc package`).
//!
//! Tolerances, derived rather than tuned:
//! - FMU runs against the experiment module's runner: the FMUs wrap the same
//!   plant and control code, the master reproduces the runner's
//!   Gauss-Seidel order, the time points are the same `k as f64 * h`, and
//!   every parameter and value crosses the FMI boundary as an exact f64, so
//!   the same operations run on the same numbers: every scenario of the
//!   reproduce table, for both loops, must agree bit for bit (X, the
//!   command and the table's metrics, compared with `to_bits`).
//! - Jacobi delays the command by exactly one step: checked as an equality
//!   on the plant's recorded input, and the Gauss-Seidel/Jacobi difference
//!   must shrink like h (first order), as a one-step delay does.

use std::path::{Path, PathBuf};

use afsmc::control::AfsmcParams;
use afsmc::experiment::{run_voltage, RunOptions, Scenario};
use afsmc::master::{self, Order, Parameter, Results, SimOptions, System};
use afsmc::physics::ArmParams;
use afsmc::reproduce;
use afsmc::ssp::{self, loops, loops::LoopKind, SspValue};
use nalgebra::Vector3;

fn build_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("build")
}

fn ssp_path(kind: LoopKind) -> PathBuf {
    let p = build_dir().join(kind.ssp_name());
    assert!(
        p.is_file(),
        "{} is missing: run scripts/package.sh (afsmc package) first",
        p.display()
    );
    p
}

fn short(mut s: Scenario, duration: f64) -> Scenario {
    s.duration = duration;
    s
}

fn run_ssp(
    ssp: &Path,
    scenario: &Scenario,
    kind: LoopKind,
    order: Order,
    extra: &[Parameter],
    record: Option<Vec<String>>,
) -> Results {
    let loaded = ssp::load(ssp).unwrap();
    let mut sys: System = loaded.system.clone();
    for p in reproduce::scenario_parameters(scenario, kind, &ArmParams::paper_default()).unwrap() {
        sys.set_parameter(p);
    }
    for p in extra {
        sys.set_parameter(p.clone());
    }
    let opts = SimOptions {
        pil: None,
        start: 0.0,
        stop: scenario.duration,
        step: scenario.control_period,
        order,
        record: Some(record.unwrap_or_else(|| reproduce::recorded(kind))),
        progress: false,
        log: Default::default(),
    };
    master::simulate(&sys, &opts).unwrap()
}

fn x_at(r: &Results, k: usize) -> Vector3<f64> {
    Vector3::from_fn(|i, _| r.row(k)[r.column_index(&format!("plant.X[{}]", i + 1)).unwrap()])
}

/// max over samples of |X_fmu - X_native|.
fn max_gap(r: &Results, native: &[afsmc::experiment::TraceSample]) -> f64 {
    assert_eq!(native.len() + 1, r.time.len());
    native
        .iter()
        .enumerate()
        .map(|(k, s)| {
            assert!((r.time[k] - s.t).abs() < 1e-12);
            (x_at(r, k) - s.x).amax()
        })
        .fold(0.0, f64::max)
}

/// The first place where the FMU run `r` and the native trace differ in a
/// single bit: the time, X at each row, or the command computed at each
/// row's time (the master records it after the controller's step, one row
/// later).
fn first_bit_difference(
    r: &Results,
    native: &[afsmc::experiment::TraceSample],
    command: &str,
) -> Option<String> {
    if native.len() + 1 != r.time.len() {
        return Some(format!(
            "{} native samples, {} FMU rows",
            native.len(),
            r.time.len()
        ));
    }
    let bits = |v: Vector3<f64>| v.map(f64::to_bits);
    for (k, s) in native.iter().enumerate() {
        let u = Vector3::from_fn(|i, _| {
            r.row(k + 1)[r.column_index(&format!("{command}[{}]", i + 1)).unwrap()]
        });
        if r.time[k].to_bits() != s.t.to_bits() {
            return Some(format!("row {k}: t {} against {}", r.time[k], s.t));
        }
        if bits(x_at(r, k)) != bits(s.x) {
            return Some(format!("t = {}: X {:?} against {:?}", s.t, x_at(r, k), s.x));
        }
        if bits(u) != bits(s.command) {
            return Some(format!(
                "t = {}: {command} {u:?} against {:?}",
                s.t, s.command
            ));
        }
    }
    None
}

fn native_opts() -> RunOptions {
    RunOptions {
        record_every: 1,
        ..Default::default()
    }
}

/// Every scenario of the reproduce table through the loop's SSP and FMUs
/// against the experiment module's runner, bit for bit; then the table's
/// figures (max |e| and its ratio per axis) from both.
fn table_through_the_fmus_is_bit_identical_to_the_native_runner(kind: LoopKind) {
    let arm = ArmParams::paper_default();
    let mut differences = Vec::new();
    for s in reproduce::scenarios_for(kind).unwrap() {
        let r = run_ssp(&ssp_path(kind), &s, kind, Order::GaussSeidel, &[], None);
        let native = reproduce::native_run(kind, &s, &arm, &native_opts());
        let command = if kind.commands_torque() {
            "controller.tau"
        } else {
            "controller.u"
        };
        assert!(native.failure.is_none(), "{}: {:?}", s.name, native.failure);
        if let Some(d) = first_bit_difference(&r, &native.trace, command) {
            differences.push(format!("{:?} {}: {d}", kind, s.name));
        }
        let m = reproduce::metrics(&r, &s, kind, &arm);
        let n = &native.metrics;
        let bits = |v: Vector3<f64>| v.map(f64::to_bits);
        if bits(m.max_abs_error) != bits(n.max_abs_error)
            || bits(m.ratio) != bits(n.ratio)
            || m.samples != n.samples
        {
            differences.push(format!(
                "{:?} {}: table row {:?} {:?} against native {:?} {:?}",
                kind, s.name, m.max_abs_error, m.ratio, n.max_abs_error, n.ratio
            ));
        }
    }
    assert!(differences.is_empty(), "{differences:#?}");
}

#[test]
fn voltage_table_through_the_fmus_is_bit_identical_to_the_native_runner() {
    table_through_the_fmus_is_bit_identical_to_the_native_runner(LoopKind::Voltage);
}

#[test]
fn feed_forward_table_through_the_fmus_is_bit_identical_to_the_native_runner() {
    table_through_the_fmus_is_bit_identical_to_the_native_runner(LoopKind::VoltageFeedForward);
}

#[test]
fn torque_table_through_the_fmus_is_bit_identical_to_the_native_runner() {
    table_through_the_fmus_is_bit_identical_to_the_native_runner(LoopKind::Torque);
}

#[test]
fn current_drive_table_through_the_fmus_is_bit_identical_to_the_native_runner() {
    table_through_the_fmus_is_bit_identical_to_the_native_runner(LoopKind::TorqueCurrentDrive);
}

#[test]
fn voltage_drive_table_through_the_fmus_is_bit_identical_to_the_native_runner() {
    table_through_the_fmus_is_bit_identical_to_the_native_runner(LoopKind::TorqueVoltageDrive);
}

#[test]
fn joint_pid_table_through_the_fmus_is_bit_identical_to_the_native_runner() {
    table_through_the_fmus_is_bit_identical_to_the_native_runner(LoopKind::JointPid);
}

#[test]
fn computed_torque_table_through_the_fmus_is_bit_identical_to_the_native_runner() {
    table_through_the_fmus_is_bit_identical_to_the_native_runner(LoopKind::ComputedTorque);
}

#[test]
fn torque_baseline_runs_against_the_same_plant_fmu_in_torque_mode() {
    // The same ArmPlant archive is in both SSPs, byte for byte.
    let plant = std::fs::read(build_dir().join(loops::ARM_PLANT_FMU)).unwrap();
    for kind in [LoopKind::Voltage, LoopKind::Torque] {
        let f = std::fs::File::open(ssp_path(kind)).unwrap();
        let mut z = zip::ZipArchive::new(f).unwrap();
        let mut inner = Vec::new();
        std::io::Read::read_to_end(
            &mut z.by_name("resources/ArmPlant.fmu").unwrap(),
            &mut inner,
        )
        .unwrap();
        assert!(inner == plant, "{kind:?}: embedded ArmPlant.fmu differs");
    }
    let loaded = ssp::load(&ssp_path(LoopKind::Torque)).unwrap();
    assert_eq!(loaded.system.parameter("plant", "actuation"), Some("2"));

    let s = Scenario::paper_default();
    let r = run_ssp(
        &ssp_path(LoopKind::Torque),
        &s,
        LoopKind::Torque,
        Order::GaussSeidel,
        &[],
        None,
    );
    let arm = ArmParams::paper_default();
    // Torque mode really is on: the plant reports I = r sat(tau) / Km, the
    // current of an ideal drive, which voltage mode would not.
    let k = r.time.len() / 2;
    let r1 = arm.motors.gear[0];
    let km1 = arm.motors.km[0];
    let tau = r.row(k)[r.column_index("controller.tau[1]").unwrap()];
    let i = r.row(k)[r.column_index("plant.I[1]").unwrap()];
    let tau_max = arm.tau_max()[0];
    let expected = r1 * tau.clamp(-tau_max, tau_max) / km1;
    assert!(
        (i - expected).abs() < 1e-9,
        "I[1] = {i}, r sat(tau)/Km = {expected}"
    );
}

#[test]
fn controller_parameters_change_through_the_ssp_without_rebuilding() {
    let s = short(Scenario::paper_default(), 4.0);
    let alpha = 12.5;
    let fmus = build_dir();
    let stamp = |f: &str| std::fs::metadata(fmus.join(f)).unwrap().modified().unwrap();
    let before = stamp(loops::AFSMC_CONTROLLER_FMU);

    // A new SSP that binds alpha[1..3], from the packaged FMUs as they are.
    let dir = std::env::temp_dir().join(format!("afsmc-cosim-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ssp_file = dir.join("AlphaLoop.ssp");
    let extra: Vec<(&str, String, SspValue)> = (1..=3)
        .map(|i| ("controller", format!("alpha[{i}]"), SspValue::Real(alpha)))
        .collect();
    let extra_ref: Vec<(&str, &str, SspValue)> = extra
        .iter()
        .map(|(c, n, v)| (*c, n.as_str(), v.clone()))
        .collect();
    loops::system(
        LoopKind::Voltage,
        &fmus.join(loops::ARM_PLANT_FMU),
        &fmus.join(loops::AFSMC_CONTROLLER_FMU),
        s.duration,
        &extra_ref,
    )
    .write(&ssp_file)
    .unwrap();
    let via_ssp = run_ssp(
        &ssp_file,
        &s,
        LoopKind::Voltage,
        Order::GaussSeidel,
        &[],
        None,
    );

    // The same through a parameter override (what `--param` does).
    let overrides: Vec<Parameter> = (1..=3)
        .map(|i| Parameter::parse(&format!("controller.alpha[{i}]={alpha}")).unwrap())
        .collect();
    let via_param = run_ssp(
        &ssp_path(LoopKind::Voltage),
        &s,
        LoopKind::Voltage,
        Order::GaussSeidel,
        &overrides,
        None,
    );
    assert_eq!(via_ssp.values, via_param.values);

    // It is the law with that alpha, and not the default one.
    let arm = ArmParams::paper_default();
    let params = AfsmcParams {
        alpha: Vector3::repeat(alpha),
        ..AfsmcParams::default()
    };
    assert_ne!(params.alpha, AfsmcParams::default().alpha);
    let native = run_voltage(&s, &arm, params, &native_opts());
    let d = first_bit_difference(&via_ssp, &native.trace, "controller.u");
    assert!(d.is_none(), "FMU against native(alpha): {d:?}");
    let default = run_voltage(&s, &arm, AfsmcParams::default(), &native_opts());
    assert!(max_gap(&via_ssp, &default.trace) > 1e-6);

    assert_eq!(
        stamp(loops::AFSMC_CONTROLLER_FMU),
        before,
        "the FMU was rewritten"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn gs_jacobi_gap(h: f64) -> f64 {
    let mut s = short(Scenario::paper_default(), 3.0);
    s.control_period = h;
    let ssp = ssp_path(LoopKind::Voltage);
    let gs = run_ssp(&ssp, &s, LoopKind::Voltage, Order::GaussSeidel, &[], None);
    let j = run_ssp(&ssp, &s, LoopKind::Voltage, Order::Jacobi, &[], None);
    (0..gs.time.len())
        .map(|k| (x_at(&gs, k) - x_at(&j, k)).amax())
        .fold(0.0, f64::max)
}

#[test]
fn jacobi_delays_the_command_by_exactly_one_step() {
    let s = short(Scenario::paper_default(), 1.0);
    let mut rec = vec![];
    for i in 1..=3 {
        rec.push(format!("controller.u[{i}]"));
        rec.push(format!("plant.u[{i}]"));
    }
    rec.push("plant.X[1]".into());
    let ssp = ssp_path(LoopKind::Voltage);
    let gs = run_ssp(
        &ssp,
        &s,
        LoopKind::Voltage,
        Order::GaussSeidel,
        &[],
        Some(rec.clone()),
    );
    let j = run_ssp(&ssp, &s, LoopKind::Voltage, Order::Jacobi, &[], Some(rec));
    let c = |r: &Results, n: &str, k: usize| r.row(k)[r.column_index(n).unwrap()];
    for i in 1..=3 {
        let (cu, pu) = (format!("controller.u[{i}]"), format!("plant.u[{i}]"));
        for k in 1..gs.time.len() {
            // Gauss-Seidel: the plant held, over the step ending at t_k,
            // the command read at t_k.
            assert_eq!(c(&gs, &pu, k), c(&gs, &cu, k), "GS u[{i}] at row {k}");
            // Jacobi: the command of one step earlier.
            assert_eq!(c(&j, &pu, k), c(&j, &cu, k - 1), "Jacobi u[{i}] at row {k}");
        }
    }
}

#[test]
fn gauss_seidel_and_jacobi_differ_to_first_order_in_the_step() {
    let d1 = gs_jacobi_gap(1e-3);
    let d2 = gs_jacobi_gap(0.5e-3);
    let ratio = d1 / d2;
    eprintln!(
        "max |X_GS - X_Jacobi|: {d1:.3e} m at h = 1 ms, {d2:.3e} m at 0.5 ms, ratio {ratio:.2}"
    );
    assert!(d1 > 0.0 && d2 > 0.0);
    // A one-step delay is O(h): halving h halves the gap (2 within 30 %).
    assert!((1.4..=2.6).contains(&ratio), "ratio {ratio}");
}

#[test]
fn simulate_command_runs_a_pair_of_fmus_with_parameters() {
    let out = std::env::temp_dir().join(format!("afsmc-sim-{}.csv", std::process::id()));
    let fmus = build_dir();
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_afsmc"))
        .args(["simulate", "--plant"])
        .arg(fmus.join(loops::ARM_PLANT_FMU))
        .arg("--controller")
        .arg(fmus.join(loops::AFSMC_CONTROLLER_FMU))
        .args([
            "--stop",
            "0.5",
            "--order",
            "jacobi",
            "-p",
            "plant.dist_profile=0",
            "--record",
            "plant.X[3]",
            "--record",
            "controller.u[3]",
            "-o",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let r = Results::read_csv(&out).unwrap();
    assert_eq!(r.columns, ["plant.X[3]", "controller.u[3]"]);
    assert_eq!(r.time.len(), 501);
    assert!((r.time[500] - 0.5).abs() < 1e-12);
    // The same run in the library gives the same numbers (CSV round-trips f64).
    let sys = loops::master_system(
        LoopKind::Voltage,
        fmus.join(loops::ARM_PLANT_FMU),
        fmus.join(loops::AFSMC_CONTROLLER_FMU),
    );
    let mut sys = sys;
    sys.set_parameter(Parameter::parse("plant.dist_profile=0").unwrap());
    let lib = master::simulate(
        &sys,
        &SimOptions {
            stop: 0.5,
            order: Order::Jacobi,
            record: Some(vec!["plant.X[3]".into(), "controller.u[3]".into()]),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(lib.values, r.values);
    let _ = std::fs::remove_file(&out);
}
