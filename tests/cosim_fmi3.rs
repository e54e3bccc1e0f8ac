//! The master's FMI 3.0 import (issue 15): the closed loops through the
//! packaged FMI 3.0 FMUs (build/fmi3/<Id>.fmu) and their SSPs
//! (build/fmi3/<Loop>.ssp), against the FMI 2.0 loops (build/<Loop>.ssp).
//! Needs both versions packaged: scripts/test.sh runs scripts/package.sh
//! (`afsmc package`) first.
//!
//! The FMI 3.0 FMUs are the same models and the same code as the FMI 2.0
//! ones, the master runs both in the same order with the same time points,
//! and every value crosses either boundary as an exact f64 (an FMI 3.0
//! get or set of an array is a copy of the same values the FMI 2.0 layer
//! moves one by one). So the runs must agree bit for bit (`f64::to_bits`
//! of every recorded value, time included), not within a tolerance:
//! every scenario of the reproduce table for all five loops, the mixed
//! loops (one FMU of each version) and the table's figures.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use afsmc::experiment::Scenario;
use afsmc::master::{self, FmiVersion, Order, Parameter, Results, SimOptions, System};
use afsmc::physics::ArmParams;
use afsmc::reproduce;
use afsmc::ssp::{self, loops, loops::LoopKind};

fn build_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("build")
}

fn fmi3_dir() -> PathBuf {
    build_dir().join(loops::FMI3_DIR)
}

fn existing(p: PathBuf) -> PathBuf {
    assert!(
        p.is_file(),
        "{} is missing: run scripts/package.sh (afsmc package) first",
        p.display()
    );
    p
}

fn ssp_of(kind: LoopKind, fmi: FmiVersion) -> PathBuf {
    existing(reproduce::ssp_path(&build_dir(), kind, fmi))
}

/// An FMU of version `fmi` from build/ or build/fmi3/.
fn fmu(file: &str, fmi: FmiVersion) -> PathBuf {
    existing(match fmi {
        FmiVersion::Fmi2 => build_dir().join(file),
        FmiVersion::Fmi3 => fmi3_dir().join(file),
    })
}

fn short(mut s: Scenario, duration: f64) -> Scenario {
    s.duration = duration;
    s
}

/// Runs `sys` with `scenario`'s parameters, recording what reproduce
/// records for `kind`.
fn run_system(
    mut sys: System,
    scenario: &Scenario,
    kind: LoopKind,
    order: Order,
    extra: &[Parameter],
) -> Results {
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
        record: Some(reproduce::recorded(kind)),
        progress: false,
        log: Default::default(),
    };
    master::simulate(&sys, &opts)
        .unwrap_or_else(|e| panic!("{} ({kind:?}, {}): {e}", sys.name, scenario.name))
}

fn run_ssp(ssp: &Path, scenario: &Scenario, kind: LoopKind, order: Order) -> Results {
    let loaded = ssp::load(ssp).unwrap();
    run_system(loaded.system.clone(), scenario, kind, order, &[])
}

/// The first recorded value (or time) where `a` and `b` differ in a bit.
fn first_bit_difference(a: &Results, b: &Results) -> Option<String> {
    if a.columns != b.columns {
        return Some(format!("columns {:?} against {:?}", a.columns, b.columns));
    }
    if a.time.len() != b.time.len() {
        return Some(format!("{} rows against {}", a.time.len(), b.time.len()));
    }
    for k in 0..a.time.len() {
        if a.time[k].to_bits() != b.time[k].to_bits() {
            return Some(format!("row {k}: t {} against {}", a.time[k], b.time[k]));
        }
        for (j, c) in a.columns.iter().enumerate() {
            let (x, y) = (a.row(k)[j], b.row(k)[j]);
            if x.to_bits() != y.to_bits() {
                return Some(format!("t = {}: {c} {x:e} against {y:e}", a.time[k]));
            }
        }
    }
    None
}

/// The table's figures of both runs, bit for bit.
fn metrics_difference(a: &Results, b: &Results, s: &Scenario, kind: LoopKind) -> Option<String> {
    let arm = ArmParams::paper_default();
    let (m, n) = (
        reproduce::metrics(a, s, kind, &arm),
        reproduce::metrics(b, s, kind, &arm),
    );
    let bits = |v: nalgebra::Vector3<f64>| v.map(f64::to_bits);
    (bits(m.max_abs_error) != bits(n.max_abs_error)
        || bits(m.ratio) != bits(n.ratio)
        || m.samples != n.samples
        || m.max_command.to_bits() != n.max_command.to_bits())
    .then(|| {
        format!(
            "table row {:?} {:?} against {:?} {:?}",
            m.max_abs_error, m.ratio, n.max_abs_error, n.ratio
        )
    })
}

/// Every scenario of the reproduce table through `kind`'s FMI 3.0 SSP
/// against its FMI 2.0 SSP.
fn fmi3_table_is_bit_identical_to_fmi2(kind: LoopKind) {
    let mut differences = Vec::new();
    for s in reproduce::scenarios_for(kind).unwrap() {
        let r2 = run_ssp(
            &ssp_of(kind, FmiVersion::Fmi2),
            &s,
            kind,
            Order::GaussSeidel,
        );
        let r3 = run_ssp(
            &ssp_of(kind, FmiVersion::Fmi3),
            &s,
            kind,
            Order::GaussSeidel,
        );
        assert_eq!(r3.time.len(), 10_001, "{kind:?} {}: a 10 s run", s.name);
        for d in [
            first_bit_difference(&r3, &r2),
            metrics_difference(&r3, &r2, &s, kind),
        ]
        .into_iter()
        .flatten()
        {
            differences.push(format!("{kind:?} {}: FMI 3.0 against FMI 2.0: {d}", s.name));
        }
    }
    assert!(differences.is_empty(), "{differences:#?}");
}

#[test]
fn voltage_table_through_the_fmi3_fmus_is_bit_identical_to_fmi2() {
    fmi3_table_is_bit_identical_to_fmi2(LoopKind::Voltage);
}

#[test]
fn feed_forward_table_through_the_fmi3_fmus_is_bit_identical_to_fmi2() {
    fmi3_table_is_bit_identical_to_fmi2(LoopKind::VoltageFeedForward);
}

#[test]
fn torque_table_through_the_fmi3_fmus_is_bit_identical_to_fmi2() {
    fmi3_table_is_bit_identical_to_fmi2(LoopKind::Torque);
}

#[test]
fn current_drive_table_through_the_fmi3_fmus_is_bit_identical_to_fmi2() {
    fmi3_table_is_bit_identical_to_fmi2(LoopKind::TorqueCurrentDrive);
}

#[test]
fn voltage_drive_table_through_the_fmi3_fmus_is_bit_identical_to_fmi2() {
    fmi3_table_is_bit_identical_to_fmi2(LoopKind::TorqueVoltageDrive);
}

#[test]
fn joint_pid_table_through_the_fmi3_fmus_is_bit_identical_to_fmi2() {
    fmi3_table_is_bit_identical_to_fmi2(LoopKind::JointPid);
}

#[test]
fn computed_torque_table_through_the_fmi3_fmus_is_bit_identical_to_fmi2() {
    fmi3_table_is_bit_identical_to_fmi2(LoopKind::ComputedTorque);
}

#[test]
fn fmi3_jacobi_loop_is_bit_identical_to_fmi2() {
    let s = short(Scenario::paper_default(), 3.0);
    let kind = LoopKind::Voltage;
    let r2 = run_ssp(&ssp_of(kind, FmiVersion::Fmi2), &s, kind, Order::Jacobi);
    let r3 = run_ssp(&ssp_of(kind, FmiVersion::Fmi3), &s, kind, Order::Jacobi);
    let d = first_bit_difference(&r3, &r2);
    assert!(d.is_none(), "Jacobi, FMI 3.0 against FMI 2.0: {d:?}");
    // And Jacobi is not Gauss-Seidel: the comparison can see a difference.
    let gs = run_ssp(
        &ssp_of(kind, FmiVersion::Fmi3),
        &s,
        kind,
        Order::GaussSeidel,
    );
    assert!(first_bit_difference(&r3, &gs).is_some());
}

/// `kind` with the plant and the controller of the versions given, wired
/// element by element (`q[1]`) or array to array (`q`).
fn mixed_system(
    kind: LoopKind,
    plant: FmiVersion,
    controller: FmiVersion,
    wiring: loops::Wiring,
) -> System {
    let mut sys = loops::master_system(
        kind,
        fmu(loops::ARM_PLANT_FMU, plant),
        fmu(kind.controller_fmu(), controller),
    );
    sys.connections = loops::connections_wired(kind, wiring)
        .into_iter()
        .map(|(a, b, c, d)| master::Connection {
            from_component: a,
            from_var: b,
            to_component: c,
            to_var: d,
        })
        .collect();
    sys
}

/// Mixed loops: an FMI 3.0 controller on the FMI 2.0 plant and the other
/// way round, each wired both ways (FMI 3.0 elements `q[k]` to FMI 2.0
/// scalars; FMI 3.0 arrays `q` to FMI 2.0's `q[1..3]`), every scenario,
/// bit for bit against the FMI 2.0 loop.
#[test]
fn mixed_version_loops_are_bit_identical_to_the_fmi2_loop() {
    use loops::Wiring::{Arrays, Elements};
    use FmiVersion::{Fmi2, Fmi3};
    let cases = [
        (LoopKind::Voltage, Fmi2, Fmi3, Arrays),
        (LoopKind::Voltage, Fmi3, Fmi2, Elements),
        (LoopKind::Torque, Fmi3, Fmi2, Arrays),
        (LoopKind::TorqueCurrentDrive, Fmi2, Fmi3, Elements),
        (LoopKind::JointPid, Fmi3, Fmi2, Arrays),
        (LoopKind::ComputedTorque, Fmi2, Fmi3, Arrays),
    ];
    let mut differences = Vec::new();
    for (kind, plant, controller, wiring) in cases {
        for s in reproduce::scenarios() {
            let reference = run_ssp(&ssp_of(kind, Fmi2), &s, kind, Order::GaussSeidel);
            let sys = mixed_system(kind, plant, controller, wiring);
            let r = run_system(sys, &s, kind, Order::GaussSeidel, &[]);
            for d in [
                first_bit_difference(&r, &reference),
                metrics_difference(&r, &reference, &s, kind),
            ]
            .into_iter()
            .flatten()
            {
                differences.push(format!(
                    "{kind:?} {}, plant {plant}, controller {controller}, {wiring:?}: {d}",
                    s.name
                ));
            }
        }
    }
    assert!(differences.is_empty(), "{differences:#?}");
}

/// Parameters by name on FMI 3.0: an array element (`alpha[2]`), the
/// whole array (`alpha = "a b c"`) and an Int32 scalar give what the
/// same values give on FMI 2.0, and differ from the defaults.
#[test]
fn parameters_set_by_element_or_whole_array_on_fmi3_match_fmi2() {
    let s = short(Scenario::paper_default(), 2.0);
    let kind = LoopKind::Voltage;
    let p = |t: &str| Parameter::parse(t).unwrap();
    let by_element: Vec<Parameter> = vec![
        p("controller.alpha[1]=12.5"),
        p("controller.alpha[2]=9"),
        p("controller.alpha[3]=7.25"),
        p("plant.m[2]=3.5"),
        p("plant.dist_profile=2"),
    ];
    let whole: Vec<Parameter> = vec![
        p("controller.alpha=12.5 9 7.25"),
        p("plant.m[2]=3.5"),
        p("plant.dist_profile=2"),
    ];
    let load = |fmi| ssp::load(&ssp_of(kind, fmi)).unwrap();
    let (l2, l3) = (load(FmiVersion::Fmi2), load(FmiVersion::Fmi3));
    let r2 = run_system(l2.system.clone(), &s, kind, Order::GaussSeidel, &by_element);
    let r3 = run_system(l3.system.clone(), &s, kind, Order::GaussSeidel, &by_element);
    let w3 = run_system(l3.system.clone(), &s, kind, Order::GaussSeidel, &whole);
    // FMI 2.0 resolves the base name `alpha` to alpha[1..3] too.
    let w2 = run_system(l2.system.clone(), &s, kind, Order::GaussSeidel, &whole);
    for (name, r) in [
        ("by element", &r3),
        ("whole array", &w3),
        ("FMI 2.0 whole", &w2),
    ] {
        let d = first_bit_difference(r, &r2);
        assert!(d.is_none(), "{name}: {d:?}");
    }
    let default = run_system(l3.system.clone(), &s, kind, Order::GaussSeidel, &[]);
    assert!(first_bit_difference(&r3, &default).is_some());
}

#[test]
fn fmi3_ssps_embed_the_fmi3_fmus_and_wire_arrays() {
    for kind in LoopKind::ALL {
        let path = ssp_of(kind, FmiVersion::Fmi3);
        let f = std::fs::File::open(&path).unwrap();
        let mut z = zip::ZipArchive::new(f).unwrap();
        for file in [loops::ARM_PLANT_FMU, kind.controller_fmu()] {
            let mut inner = Vec::new();
            std::io::Read::read_to_end(
                &mut z.by_name(&format!("resources/{file}")).unwrap(),
                &mut inner,
            )
            .unwrap();
            let packaged = std::fs::read(fmu(file, FmiVersion::Fmi3)).unwrap();
            assert!(
                inner == packaged,
                "{}: resources/{file} is not build/fmi3/{file}",
                path.display()
            );
        }
        let loaded = ssp::load(&path).unwrap();
        let sys = &loaded.system;
        for c in &sys.components {
            assert_eq!(
                FmiVersion::of_archive(&c.fmu).unwrap(),
                FmiVersion::Fmi3,
                "{}",
                c.fmu.display()
            );
        }
        assert!(
            sys.connections.iter().all(|c| !c.from_var.contains('[')),
            "{kind:?}: array to array"
        );
        let want = if kind.is_voltage_afsmc() { 4 } else { 3 };
        assert_eq!(sys.connections.len(), want, "{kind:?}");
        assert_eq!(
            sys.parameter("plant", "actuation"),
            Some(kind.actuation().to_string().as_str())
        );
    }
}

fn afsmc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_afsmc"))
        .args(args)
        .output()
        .expect("spawn afsmc")
}

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fmi3-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `afsmc simulate` of each version's SSP, with an element parameter and
/// whole-array and element records: the same CSV, bytes and all.
#[test]
fn simulate_command_runs_an_fmi3_ssp_as_it_runs_the_fmi2_one() {
    let mut csv = Vec::new();
    for fmi in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
        let out = tmp(&format!("simulate_{}.csv", fmi.prefix()));
        let ssp = ssp_of(LoopKind::Voltage, fmi);
        let o = afsmc(&[
            "simulate",
            ssp.to_str().unwrap(),
            "--stop",
            "0.5",
            "-p",
            "controller.alpha[2]=12.5",
            "-p",
            "plant.dist_profile=2",
            "--record",
            "plant.X",
            "--record",
            "controller.u[3]",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{fmi}: {}", stderr(&o));
        let r = Results::read_csv(&out).unwrap();
        assert_eq!(
            r.columns,
            ["plant.X[1]", "plant.X[2]", "plant.X[3]", "controller.u[3]"],
            "{fmi}"
        );
        assert_eq!(r.time.len(), 501);
        csv.push(std::fs::read(&out).unwrap());
    }
    assert!(
        csv[0] == csv[1],
        "the FMI 3.0 CSV differs from the FMI 2.0 one"
    );
}

/// What the master says when an FMI 3.0 FMU refuses: the instance, the
/// FMI 3.0 call with the variable and value, the status and the FMU's own
/// reason, as for FMI 2.0 (tests/cli.rs); and `--log` lines with the
/// instance name, which FMI 3.0's callback does not pass.
#[test]
fn fmi3_refusals_are_reported_with_the_call_and_the_fmus_message() {
    let ssp = ssp_of(LoopKind::Voltage, FmiVersion::Fmi3);
    let out = tmp("refused.csv");
    let sim = |extra: &[&str]| -> Output {
        let mut a = vec![
            "simulate",
            ssp.to_str().unwrap(),
            "--stop",
            "0.01",
            "-o",
            out.to_str().unwrap(),
        ];
        a.extend_from_slice(extra);
        afsmc(&a)
    };
    let cases: Vec<(&str, Vec<&str>, Vec<&str>)> = vec![
        (
            "impossible element of an array parameter, refused at the set",
            vec!["-p", "plant.m[1]=0"],
            vec![
                "afsmc: plant: fmi3SetFloat64 m[1] = 0: Discard: ",
                "must be > 0",
            ],
        ),
        (
            "Int32 code out of range",
            vec!["-p", "plant.integrator=9"],
            vec![
                "afsmc: plant: fmi3SetInt32 integrator = 9: Discard: ",
                "integrator",
                "above its max 5",
            ],
        ),
        (
            "impossible parameter set, refused at initialization",
            vec!["-p", "plant.Ixx[1]=1"],
            vec![
                "afsmc: plant: fmi3ExitInitializationMode: Error: ",
                "triangle inequality",
            ],
        ),
        (
            "unknown array element",
            vec!["-p", "plant.m[4]=1"],
            vec!["unknown variable plant.m[4]"],
        ),
        (
            "wrong number of values for an array",
            vec!["-p", "plant.m=1 2"],
            vec!["type mismatch: plant.m: `1 2`: 3 values expected"],
        ),
    ];
    let mut failures = Vec::new();
    for (name, extra, want) in &cases {
        let o = sim(extra);
        let err = stderr(&o);
        if o.status.success() || o.status.code().is_none() {
            failures.push(format!("{name}: exit {:?}, stderr:\n{err}", o.status));
            continue;
        }
        for w in want {
            if !err.contains(w) {
                failures.push(format!("{name}: stderr lacks `{w}`:\n{err}"));
            }
        }
        if err.contains("panicked") || err.contains("(the FMU logged no reason)") {
            failures.push(format!("{name}: {err}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));

    let logged = sim(&["--log", "all"]);
    let err = stderr(&logged);
    assert!(logged.status.success(), "{err}");
    for w in [
        "afsmc: controller t=0: fmi3EnterInitializationMode",
        "afsmc: plant t=0: fmi3ExitInitializationMode",
        "afsmc: plant t=0.01: fmi3Terminate",
    ] {
        assert!(err.contains(w), "no `{w}` in:\n{err}");
    }
}

/// `afsmc reproduce --fmi 3` prints and writes the table the FMI 2.0
/// FMUs give, figure for figure.
#[test]
fn reproduce_through_the_fmi3_fmus_writes_the_fmi2_table() {
    let mut tables = Vec::new();
    for v in ["2", "3"] {
        let out = tmp(&format!("reproduce_fmi{v}"));
        let o = afsmc(&[
            "reproduce",
            "--no-package",
            "--no-plots",
            "--fmi",
            v,
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "--fmi {v}: {}", stderr(&o));
        let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
        let version = if v == "2" { "FMI 2.0" } else { "FMI 3.0" };
        assert!(
            stdout.contains(&format!("through the {version} FMUs")),
            "{stdout}"
        );
        tables.push(std::fs::read_to_string(out.join("table.md")).unwrap());
    }
    let rows: usize = LoopKind::ALL
        .iter()
        .map(|&k| reproduce::scenarios_for(k).unwrap().len())
        .sum();
    assert_eq!(tables[0].lines().count(), 2 + rows);
    assert_eq!(tables[0], tables[1]);
    // The README's results table is this table, figure for figure.
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let begin = "<!-- reproduce-table:begin";
    let start = readme.find(begin).expect("README: reproduce-table marker");
    let start = start + readme[start..].find('\n').unwrap() + 1;
    let end = readme
        .find("<!-- reproduce-table:end -->")
        .expect("README: end marker");
    assert!(
        readme[start..end] == tables[0],
        "README's results table is stale: copy afsmc reproduce's out/table.md between its markers\n{}",
        tables[0]
    );
    let bad = afsmc(&["reproduce", "--no-package", "--fmi", "4"]);
    assert!(!bad.status.success());
    assert!(
        stderr(&bad).contains("the FMI version is 2 or 3"),
        "{}",
        stderr(&bad)
    );
}

/// A study (`afsmc sweep`) of the FMI 3.0 loop: its spec is checked
/// against the FMI 3.0 model descriptions (array elements, Int32 ranges)
/// and its runs are those of the same study of the FMI 2.0 loop.
#[test]
fn a_study_of_the_fmi3_loop_writes_the_runs_of_the_fmi2_study() {
    let spec = |ssp: &Path, extra: &str| -> PathBuf {
        let text = format!(
            r#"system = "{}"
stop = 1.0
step = 1e-3
seed = 7
runs = 3
[fixed]
"plant.dist_profile" = 2
{extra}
[grid]
"controller.alpha[1]" = [10.0, 20.0]
[random]
"plant.m[3]" = {{ uniform = [1.6, 2.4] }}
"plant.R[1]" = {{ normal = [2.03, 0.1] }}
[metrics]
t_from = 0.5
"#,
            ssp.display()
        );
        let name = format!(
            "study_{}.toml",
            ssp.parent().unwrap().file_name().unwrap().to_string_lossy()
        );
        let p = tmp(&name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let mut runs = Vec::new();
    for fmi in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
        let ssp = ssp_of(LoopKind::Voltage, fmi);
        let out = tmp(&format!("study_{}", fmi.prefix()));
        let o = afsmc(&[
            "sweep",
            spec(&ssp, "").to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "-q",
            "--no-plots",
        ]);
        assert!(o.status.success(), "{fmi}: {}", stderr(&o));
        let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
        // Without the last column, the wall time.
        let rows: Vec<String> = csv
            .lines()
            .map(|l| l.rsplit_once(',').unwrap().0.to_owned())
            .collect();
        assert_eq!(rows.len(), 1 + 6, "{fmi}");
        assert!(
            rows.iter().skip(1).all(|r| r.contains(",ok,")),
            "{fmi}: {rows:?}"
        );
        runs.push(rows);
    }
    assert_eq!(runs[0], runs[1]);
    let ssp = ssp_of(LoopKind::Voltage, FmiVersion::Fmi3);
    let bad = afsmc(&[
        "sweep",
        spec(&ssp, "\"plant.integrator\" = 9").to_str().unwrap(),
        "-o",
        tmp("study_bad").to_str().unwrap(),
        "-q",
    ]);
    assert!(!bad.status.success());
    assert!(
        stderr(&bad).contains("`plant.integrator`: value 9 is outside the declared range [1, 5]"),
        "{}",
        stderr(&bad)
    );
}

/// An FMI 3.0 input array of which a connection drives only some
/// elements is set whole: its other elements keep what the FMU held
/// (read in Initialization Mode), here a value set before initialization
/// (FMI 3.0 allows inputs to be set in Instantiated, 2_3).
#[test]
fn undriven_elements_of_a_partly_connected_fmi3_input_keep_their_value() {
    let loaded = ssp::load(&ssp_of(LoopKind::Voltage, FmiVersion::Fmi3)).unwrap();
    let mut sys = loaded.system.clone();
    sys.connections.push(master::Connection {
        from_component: "controller".into(),
        from_var: "e[1]".into(),
        to_component: "plant".into(),
        to_var: "d_u[1]".into(),
    });
    sys.set_parameter(Parameter::parse("plant.d_u[2]=0.25").unwrap());
    let r = master::simulate(
        &sys,
        &SimOptions {
            stop: 0.2,
            record: Some(vec!["plant.d_u".into(), "controller.e[1]".into()]),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(
        r.columns,
        [
            "plant.d_u[1]",
            "plant.d_u[2]",
            "plant.d_u[3]",
            "controller.e[1]"
        ]
    );
    for k in 0..r.time.len() {
        let row = r.row(k);
        assert_eq!(row[1], 0.25, "d_u[2] at row {k}");
        assert_eq!(row[2], 0.0, "d_u[3] at row {k}");
        if k > 0 {
            // Gauss-Seidel: the plant's input over the step ending at t_k
            // is the controller's output read at t_k.
            assert_eq!(row[0].to_bits(), row[3].to_bits(), "d_u[1] at row {k}");
        }
    }
    assert!(r
        .column("controller.e[1]")
        .unwrap()
        .iter()
        .any(|&e| e != 0.0));
}
