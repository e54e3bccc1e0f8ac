//! Studies (`afsmc sweep`, src/sweep): the spec's checks, the runs through
//! the FMUs, reproducibility whatever the number of threads, failures
//! recorded. Needs build/*.fmu and build/*.ssp (scripts/test.sh runs
//! scripts/package.sh first). The Dask executor's test is
//! tests/python/test_sweep_dask.py.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use afsmc::experiment::Scenario;
use afsmc::master::Order;
use afsmc::reproduce;
use afsmc::ssp::loops::LoopKind;
use afsmc::sweep::{self, Runner, Spec};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("sweep-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn afsmc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_afsmc"))
        .args(args)
        .output()
        .expect("spawn afsmc")
}

/// A small study: 2 grid points x 3 draws of 1 s of the voltage loop.
const SMALL: &str = r#"
system = "build/AfsmcLoop.ssp"
stop = 1.0
step = 1e-3
seed = 7
runs = 3
[fixed]
"plant.dist_profile" = 2
[grid]
"controller.alpha[1]" = [10.0, 20.0]
[random]
"plant.m[3]" = { uniform = [1.6, 2.4] }
"plant.R[1]" = { normal = [2.03, 0.1] }
[metrics]
t_from = 0.5
"#;

fn write_spec(name: &str, text: &str) -> PathBuf {
    let p = tmp(name);
    // Paths in the spec are relative to its folder: give the absolute one.
    let text = text.replace("\"build/", &format!("\"{}/build/", root().display()));
    std::fs::write(&p, text).unwrap();
    p
}

/// runs.csv without its last column (wall_s, the one column that is not
/// reproducible).
fn without_wall(csv: &str) -> String {
    csv.lines()
        .map(|l| l.rsplit_once(',').expect("a CSV line").0)
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn one_and_two_threads_write_the_same_runs_and_a_run_reruns_alone() {
    let spec = write_spec("small.toml", SMALL);
    let (d1, d2) = (tmp("j1"), tmp("j2"));
    for (d, j) in [(&d1, "1"), (&d2, "2")] {
        let o = afsmc(&[
            "sweep",
            spec.to_str().unwrap(),
            "-o",
            d.to_str().unwrap(),
            "-j",
            j,
            "-q",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(
            out.contains("| controller.alpha[1] = 10.0 | 3 | 0 | e_max_x (mm) |"),
            "{out}"
        );
    }
    let a = std::fs::read_to_string(d1.join("runs.csv")).unwrap();
    let b = std::fs::read_to_string(d2.join("runs.csv")).unwrap();
    assert_eq!(without_wall(&a), without_wall(&b));
    let lines: Vec<&str> = a.lines().collect();
    assert_eq!(
        lines[0],
        "run,controller.alpha[1],plant.m[3],plant.R[1],status,e_max_x,e_max_y,e_max_z,\
         e_rms_x,e_rms_y,e_rms_z,u_max,sat_frac,wall_s"
    );
    assert_eq!(lines.len(), 7);
    assert!(lines[1..].iter().all(|l| l.contains(",ok,")), "{a}");
    // The draws differ from run to run and the grid value follows the run.
    assert_ne!(lines[1].split(',').nth(2), lines[2].split(',').nth(2));
    assert!(lines[4].starts_with("3,20.0,"), "{}", lines[4]);
    for f in [
        "summary.md",
        "histograms.png",
        "vs_plant.m_3.png",
        "vs_controller.alpha_1.png",
    ] {
        assert!(d1.join(f).is_file(), "{f} missing");
    }

    // --only: the same row alone, and its full trace.
    let d3 = tmp("only");
    let o = afsmc(&[
        "sweep",
        spec.to_str().unwrap(),
        "-o",
        d3.to_str().unwrap(),
        "--only",
        "4",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    let row = out.lines().nth(1).unwrap();
    assert_eq!(without_wall(row), without_wall(lines[5]));
    let trace = std::fs::read_to_string(d3.join("run_4.csv")).unwrap();
    assert!(trace.starts_with("time,"), "{}", &trace[..80]);
    assert_eq!(trace.lines().count(), 1002);
}

#[test]
fn a_failing_draw_is_recorded_and_the_study_goes_on() {
    // m[1] ~ N(0.2, 1) kg: about 4 draws in 10 are negative, which the plant
    // refuses.
    let spec = write_spec(
        "failing.toml",
        r#"
system = "build/AfsmcLoop.ssp"
stop = 0.2
seed = 3
runs = 4
[grid]
"plant.dist_profile" = [1, 2]
[random]
"plant.m[1]" = { normal = [0.2, 1.0] }
[metrics]
t_from = 0.1
"#,
    );
    let d = tmp("failing");
    let o = afsmc(&[
        "sweep",
        spec.to_str().unwrap(),
        "-o",
        d.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(d.join("runs.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 8);
    let (mut ok, mut failed) = (0, 0);
    for (k, r) in rows.iter().enumerate() {
        // An Integer grid key is written as an integer.
        assert!(r.starts_with(&format!("{k},{},", 1 + k / 4)), "{r}");
        let m: f64 = r.split(',').nth(2).unwrap().parse().unwrap();
        if m > 0.0 {
            assert!(r.contains(",ok,"), "{r}");
            ok += 1;
        } else {
            assert!(
                r.contains("plant: fmi2SetReal m[1] = ") && r.contains("must be > 0"),
                "{r}"
            );
            // No metrics for a failed run.
            assert!(r.contains(",,,,,,,,"), "{r}");
            failed += 1;
        }
    }
    assert!(ok > 0 && failed > 0, "{csv}");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains(&format!("8 runs ({failed} failed)")), "{out}");
}

#[test]
fn bad_specs_are_refused_naming_the_key_and_the_line() {
    // The same refusals for the FMI 2.0 loop and the FMI 3.0 one, whose
    // `m[3]`, `X[1]` and `R[1]` are elements of arrays, checked against the
    // array's type, causality, min and max (docs/studies.md).
    for ssp in ["build/AfsmcLoop.ssp", "build/fmi3/AfsmcLoop.ssp"] {
        bad_specs_of(&root().join(ssp));
    }
}

fn bad_specs_of(ssp: &Path) {
    let head = format!("system = \"{}\"\nstop = 3.0\n", ssp.display());
    // (the spec after `head`, the line of the fault, what the message says)
    let table: &[(&str, usize, &str)] = &[
        (
            "[grid]\n\"plant.mass[3]\" = [1.0]\n",
            4,
            "`plant` declares no variable `mass[3]`",
        ),
        ("[fixed]\n\"arm.m[3]\" = 1.0\n", 4, "no instance `arm`"),
        ("[fixed]\n\"plant.X[1]\" = 1.0\n", 4, "`X[1]` is an output"),
        (
            "[random]\n\"plant.m[3]\" = { uniform = [2.4, 1.6] }\n",
            4,
            "is empty",
        ),
        (
            "[random]\n\"plant.m[3]\" = { uniform = [-1.0, 2.0] }\n",
            4,
            "outside the declared range [0, inf]",
        ),
        (
            "[random]\n\"plant.R[1]\" = { normal = [2.0, -0.1] }\n",
            4,
            "standard deviation must be >= 0",
        ),
        (
            "[random]\n\"plant.R[1]\" = { gauss = [2.0, 0.1] }\n",
            4,
            "unknown distribution `gauss`",
        ),
        ("[random]\n\"plant.R[1]\" = 2.0\n", 4, "a draw is one of"),
        (
            "[random]\n\"plant.dist_profile\" = { uniform = [0, 2] }\n",
            4,
            "`dist_profile` is a Integer",
        ),
        (
            "[fixed]\n\"plant.dist_profile\" = 1.5\n",
            4,
            "an Integer takes an integer, not 1.5",
        ),
        (
            "[fixed]\n\"plant.dist_profile\" = \"two\"\n",
            4,
            "a fixed value is a number or a boolean, not a string",
        ),
        (
            "[fixed]\n\"plant.m[3]\" = true\n",
            4,
            "a Real takes a number, not a boolean",
        ),
        (
            "[grid]\n\"controller.alpha[1]\" = []\n",
            4,
            "a grid is a non-empty array",
        ),
        (
            "[grid]\n\"controller.alpha[1]\" = [1.0, \"x\"]\n",
            4,
            "a grid is a non-empty array of numbers",
        ),
        (
            "[grid]\n\"controller.alpha[1]\" = [1.0]\n[fixed]\n\"controller.alpha[1]\" = 2.0\n",
            6,
            "bound twice (first on line 4)",
        ),
        (
            "[grid]\nalpha = [1.0]\n",
            4,
            "expected \"instance.variable\"",
        ),
        ("runs = 0\n", 3, "`runs` must be >= 1"),
        ("runs = 2.5\n", 3, "`runs` must be an integer, not a float"),
        ("seed = -1\n", 3, "`seed` must be >= 0"),
        ("step = 0.0\n", 3, "`step` must be > 0"),
        ("step = 0.7\n", 3, "not a whole number of steps"),
        ("start = 5.0\n", 2, "`stop` (3) must be after `start` (5)"),
        (
            "[metrics]\nt_from = 3.0\n",
            4,
            "`t_from` (3) must be in [start, stop) = [0, 3)",
        ),
        ("[metrics]\nt_to = 1.0\n", 4, "unknown key `metrics.t_to`"),
        ("duration = 3.0\n", 3, "unknown key `duration`"),
        ("order = \"euler\"\n", 3, "unknown order `euler`"),
        ("stop = \"ten\"\n", 3, "not TOML"),
        ("[fixed]\n\"plant.m[3]\" = \n", 4, "not TOML"),
        ("plant = \"x.fmu\"\n", 0, "give either `system` or both"),
    ];
    for (body, line, what) in table {
        let text = format!("{head}{body}");
        let e = Spec::parse(&text, Path::new("."))
            .and_then(Runner::new)
            .err()
            .unwrap_or_else(|| panic!("accepted:\n{text}"));
        assert!(
            e.message.contains(what),
            "{text}\n-> {e}\n(wanted `{what}`)"
        );
        assert_eq!(e.line, *line, "{text}\n-> {e}");
    }
    // The command line names the file and the line, and runs nothing.
    let spec = write_spec(
        "bad.toml",
        &format!("{head}[grid]\n\"plant.mass[3]\" = [1.0]\n"),
    );
    let d = tmp("bad");
    let o = afsmc(&["sweep", spec.to_str().unwrap(), "-o", d.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&format!(
            "{}:4: `plant.mass[3]`: `plant` declares no variable `mass[3]`",
            spec.display()
        )),
        "{err}"
    );
    assert!(!d.join("runs.csv").exists());
    // A spec whose system file is missing.
    let e = Spec::parse("system = \"nowhere.ssp\"\n", Path::new("."))
        .and_then(Runner::new)
        .err()
        .unwrap();
    assert!(e.message.contains("nowhere.ssp: no such file"), "{e}");
}

/// The sweep's metrics are the experiment's: a one-run study with the
/// paper's default scenario bound as `afsmc reproduce` binds it gives the
/// reproduce table's figures bit for bit, for both loops.
#[test]
fn a_study_run_has_the_metrics_of_afsmc_reproduce() {
    let arm = afsmc::physics::ArmParams::paper_default();
    let scenario = Scenario::paper_default();
    for (kind, ssp) in [
        (LoopKind::Voltage, "AfsmcLoop.ssp"),
        (LoopKind::Torque, "TorqueLoop.ssp"),
    ] {
        let path = root().join("build").join(ssp);
        let (_, m) = reproduce::run_one(
            &path,
            &scenario,
            kind,
            Order::GaussSeidel,
            false,
            &Default::default(),
        )
        .unwrap();
        let mut text = format!(
            "system = \"{}\"\nstop = {:?}\nstep = {:?}\n[metrics]\nt_from = {:?}\n[fixed]\n",
            path.display(),
            scenario.duration,
            scenario.control_period,
            scenario.transient
        );
        for p in reproduce::scenario_parameters(&scenario, kind, &arm).unwrap() {
            text.push_str(&format!(
                "\"{}.{}\" = {}\n",
                p.component, p.variable, p.value
            ));
        }
        let runner = Runner::new(Spec::parse(&text, Path::new(".")).unwrap()).unwrap();
        let rows = sweep::execute(&runner, &[0], 1, false);
        let got = rows[0]
            .metrics
            .unwrap_or_else(|| panic!("{}", rows[0].status));
        let want = [
            m.max_abs_error[0],
            m.max_abs_error[1],
            m.max_abs_error[2],
            m.rms_error[0],
            m.rms_error[1],
            m.rms_error[2],
            m.max_command,
            m.saturated_fraction,
        ];
        assert_eq!(got, want, "{kind:?}");
    }
}

/// The FMU libraries carry nothing of the tools: no PyO3, numpy, TOML
/// parser or `afsmc` crate anywhere among their dependencies (the Python
/// module is crates/py, the sweep is in the tools crate).
#[test]
fn the_fmu_libraries_depend_on_neither_python_nor_the_sweep() {
    let out = Command::new(env!("CARGO"))
        .args([
            "metadata",
            "--format-version",
            "1",
            "--offline",
            "--manifest-path",
        ])
        .arg(root().join("Cargo.toml"))
        .output()
        .expect("cargo metadata");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let nodes = meta["resolve"]["nodes"].as_array().unwrap();
    let name_of = |id: &str| -> String {
        meta["packages"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["id"] == id)
            .map(|p| p["name"].as_str().unwrap().to_owned())
            .unwrap()
    };
    // Every FMU library: the workspace's packages under fmus/.
    let fmus: Vec<String> = meta["packages"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| {
            let m = p["manifest_path"].as_str().unwrap();
            m.contains("/fmus/") && !m.contains("/crates/fmus/")
        })
        .map(|p| p["name"].as_str().unwrap().to_owned())
        .collect();
    assert!(fmus.len() >= 3, "{fmus:?}");
    let mut checked = 0;
    for fmu in &fmus {
        let start = nodes
            .iter()
            .find(|n| name_of(n["id"].as_str().unwrap()) == *fmu)
            .unwrap_or_else(|| panic!("{fmu} is not in the workspace"));
        let mut todo = vec![start["id"].as_str().unwrap().to_owned()];
        let mut seen = std::collections::HashSet::new();
        while let Some(id) = todo.pop() {
            if !seen.insert(id.clone()) {
                continue;
            }
            let node = nodes.iter().find(|n| n["id"] == id.as_str()).unwrap();
            for d in node["deps"].as_array().unwrap() {
                // Normal dependencies only (build scripts and tests aside).
                let normal = d["dep_kinds"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .any(|k| k["kind"].is_null());
                if normal {
                    todo.push(d["pkg"].as_str().unwrap().to_owned());
                }
            }
        }
        for id in &seen {
            let n = name_of(id);
            assert!(
                !["afsmc", "afsmc-py", "pyo3", "numpy", "toml"].contains(&n.as_str()),
                "{fmu} depends on {n}"
            );
        }
        checked += seen.len();
    }
    assert!(checked > 3);
}

/// `afsmc sweep --log`: what the FMUs log, each line labelled with its run
/// and instance (issue 16's `--log` in every command that runs a system).
#[test]
fn log_lines_name_the_run_and_the_instance() {
    let spec = write_spec(
        "log.toml",
        r#"
system = "build/AfsmcLoop.ssp"
stop = 0.01
seed = 1
runs = 2
[random]
"plant.m[3]" = { uniform = [1.6, 2.4] }
[metrics]
t_from = 0.0
"#,
    );
    let d = tmp("log");
    let args = ["sweep", spec.to_str().unwrap(), "-o", d.to_str().unwrap()];
    let quiet = afsmc(&[&args[..], &["-q", "--no-plots", "-j", "1"]].concat());
    assert!(
        quiet.status.success(),
        "{}",
        String::from_utf8_lossy(&quiet.stderr)
    );
    assert!(
        !String::from_utf8_lossy(&quiet.stderr).contains(" t="),
        "unasked FMU messages"
    );
    let logged = afsmc(&[&args[..], &["--no-plots", "-j", "2", "--log", "logEvents"]].concat());
    let err = String::from_utf8_lossy(&logged.stderr);
    assert!(logged.status.success(), "{err}");
    for run in 0..2 {
        let w = format!(
            "afsmc: run {run}: plant t=0: fmi2ExitInitializationMode: initialized at t = 0"
        );
        assert!(err.contains(&w), "no `{w}` in:\n{err}");
    }
}
