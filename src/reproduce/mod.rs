//! The paper's experiment through the FMUs: every scenario of
//! [`crate::experiment`] for every loop (the voltage AFSMC; the torque
//! baseline through the ideal drive, the PI current drive and the open-loop
//! voltage drive on the same motors; the joint PID on the voltage-driven
//! motors; the computed-torque controller through the PI current drive),
//! each run from its SSP in the Rust
//! co-simulation master (Gauss-Seidel unless told otherwise); the table of
//! docs/control.md ("Results") beside the paper's numbers, one CSV per run and PNG
//! plots in the spirit of the paper's Figures 2-11.
//!
//! What is measured and how:
//! - The scenarios, the metric window and the metrics themselves are the
//!   experiment module's ([`experiment::metrics_of`]); only the data comes
//!   from the FMUs.
//! - The error is `plant.X(t_k) - Xd(t_k)`, Xd from the scenario's
//!   reference at the same instant (the controller's own `Xd`/`e` outputs
//!   are read one communication point later, see [`crate::master`]).
//! - The command at t_k is the controller's output read at t_{k+1}: the
//!   value it computed at t_k and the plant held over [t_k, t_{k+1}].

pub mod plot;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;

use crate::experiment::{self, Metrics, RecordedSample, Scenario, PAPER_TORQUE, PAPER_VOLTAGE};
use crate::master::{self, FmiVersion, LogOptions, Order, Parameter, Results, SimOptions};
use crate::physics::{Actuation, ArmParams, Geometry, Method, PlantConfig};
use crate::ssp::{
    self,
    loops::{self, LoopKind},
};

use plot::{Panel, Series};

/// Options of [`run`].
#[derive(Debug, Clone)]
pub struct ReproduceOptions {
    /// Where the FMUs and SSPs are (`build/`).
    pub build_dir: PathBuf,
    /// Where CSVs, plots and the table go (`out/`).
    pub out_dir: PathBuf,
    pub order: Order,
    /// Draw progress bars.
    pub progress: bool,
    /// Skip the PNG plots.
    pub no_plots: bool,
    /// Which FMUs: FMI 2.0 (`build_dir/<Loop>.ssp`) or FMI 3.0
    /// (`build_dir/fmi3/<Loop>.ssp`).
    pub fmi: FmiVersion,
    /// The FMUs' log in every run (`--log`).
    pub log: LogOptions,
}

/// The SSP of loop `kind` with the FMUs of version `fmi` in `build_dir`.
pub fn ssp_path(build_dir: &Path, kind: LoopKind, fmi: FmiVersion) -> PathBuf {
    match fmi {
        FmiVersion::Fmi2 => build_dir.join(kind.ssp_name()),
        FmiVersion::Fmi3 => build_dir.join(loops::FMI3_DIR).join(kind.ssp_name()),
    }
}

/// One run's outcome.
pub struct RunReport {
    pub scenario: Scenario,
    pub kind: LoopKind,
    pub metrics: Metrics,
    pub csv: PathBuf,
    pub wall_s: f64,
    pub results: Results,
}

/// The scenarios every loop shares, in table order.
pub fn scenarios() -> [Scenario; 3] {
    [
        Scenario::paper_default(),
        Scenario::harder(),
        Scenario::undisturbed(),
    ]
}

/// The scenarios of loop `kind`, in table order: [`scenarios`], then the
/// paper's scale ([`Scenario::paper_scale`]), whose disturbance is
/// calibrated on the loop's own undisturbed run at that scale by the
/// native runner (which the FMUs equal bit for bit).
pub fn scenarios_for(kind: LoopKind) -> Result<Vec<Scenario>, String> {
    let arm = ArmParams::paper_default();
    let calibration = Scenario::paper_scale_undisturbed();
    let o = native_run(kind, &calibration, &arm, &experiment::RunOptions::default());
    if let Some(f) = o.failure {
        return Err(format!("{}: {}: {f}", loop_label(kind), calibration.name));
    }
    let mut all = scenarios().to_vec();
    all.push(Scenario::paper_scale(
        o.metrics.max_applied,
        disturbance_limit(kind, &arm).0,
    ));
    Ok(all)
}

/// What the plant's `dist_fraction` is a fraction of in loop `kind`, and
/// its unit: the supply (every drive but the ideal torque one), or the
/// largest joint's tau_max (the ideal torque drive, disturbed in N m).
fn disturbance_limit(kind: LoopKind, arm: &ArmParams) -> (f64, &'static str) {
    match Actuation::from_code(kind.actuation()) {
        Some(Actuation::Torque) => (arm.tau_max().amax(), "N m"),
        _ => (arm.u_max, "V"),
    }
}

/// Loop `kind` on the experiment module's native runner, with each
/// controller's default parameters and the loop's bindings: what the
/// loop's SSP runs through the FMUs.
pub fn native_run(
    kind: LoopKind,
    scenario: &Scenario,
    arm: &ArmParams,
    opts: &experiment::RunOptions,
) -> experiment::RunOutcome {
    native_run_with(kind, scenario, arm, opts, &Tweak::NONE)
}

/// A change of the controllers' nominal models, for the studies of
/// docs/claims.md.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tweak {
    /// Every controller's nominal link lengths (`d1_hat a2_hat a3_hat`)
    /// are the plant's times this.
    pub geometry_scale: f64,
    /// The computed-torque controller's nominal masses, inertias and
    /// friction (`m_hat Ixx_hat Iyy_hat Izz_hat Fv_hat Fc_hat`) are the
    /// plant's times this. The other laws have no dynamic model.
    pub model_scale: f64,
}

impl Tweak {
    /// The controllers' defaults.
    pub const NONE: Tweak = Tweak {
        geometry_scale: 1.0,
        model_scale: 1.0,
    };

    fn geometry(&self, g: Geometry) -> Geometry {
        Geometry {
            d1: g.d1 * self.geometry_scale,
            a2: g.a2 * self.geometry_scale,
            a3: g.a3 * self.geometry_scale,
        }
    }
}

/// [`native_run`] with the controllers' nominal models changed by `tweak`.
pub fn native_run_with(
    kind: LoopKind,
    scenario: &Scenario,
    arm: &ArmParams,
    opts: &experiment::RunOptions,
    tweak: &Tweak,
) -> experiment::RunOutcome {
    use crate::control::{
        AfsmcParams, ComputedTorqueParams, JointPidParams, TorqueAfsmcParams, Variant,
    };
    match kind {
        LoopKind::Voltage | LoopKind::VoltageFeedForward => {
            let d = AfsmcParams::default();
            let g = tweak.geometry(d.geometry());
            // The variant the loop's SSP binds, else the FMU's default.
            let variant = kind
                .controller_parameters()
                .iter()
                .find(|(name, _)| *name == "variant")
                .map_or(d.variant, |&(_, code)| {
                    Variant::from_code(code).expect("the loop binds a known variant")
                });
            let p = AfsmcParams {
                variant,
                d1_hat: g.d1,
                a2_hat: g.a2,
                a3_hat: g.a3,
                ..d
            };
            experiment::run_voltage(scenario, arm, p, opts)
        }
        LoopKind::Torque | LoopKind::TorqueCurrentDrive | LoopKind::TorqueVoltageDrive => {
            let actuation = Actuation::from_code(kind.actuation()).expect("a torque drive");
            let d = TorqueAfsmcParams::default();
            let g = tweak.geometry(d.geometry());
            let p = TorqueAfsmcParams {
                d1_hat: g.d1,
                a2_hat: g.a2,
                a3_hat: g.a3,
                ..d
            };
            experiment::run_torque_on(scenario, arm, actuation, p, opts)
        }
        LoopKind::JointPid => {
            let d = JointPidParams::default();
            let p = JointPidParams {
                geometry: tweak.geometry(d.geometry),
                ..d
            };
            experiment::run_joint_pid(scenario, arm, p, opts)
        }
        LoopKind::ComputedTorque => {
            let mut p = ComputedTorqueParams::default();
            let g = tweak.geometry(p.geometry());
            let model = &mut p.model;
            (model.links.d1, model.links.a2, model.links.a3) = (g.d1, g.a2, g.a3);
            experiment::scale_mass_and_inertia(model, tweak.model_scale);
            experiment::scale_friction(model, tweak.model_scale);
            experiment::run_computed_torque(scenario, arm, p, opts)
        }
    }
}

fn slug(s: &Scenario) -> String {
    s.name
        .split(|c: char| !c.is_ascii_alphanumeric())
        .find(|w| !w.is_empty())
        .unwrap_or("run")
        .to_owned()
}

/// What the lines of a run's `--log` start with: `voltage/default`.
fn run_label(kind: LoopKind, scenario: &Scenario) -> String {
    format!("{}/{}", loop_slug(kind), slug(scenario))
}

fn loop_slug(k: LoopKind) -> &'static str {
    match k {
        LoopKind::Voltage => "voltage",
        LoopKind::VoltageFeedForward => "voltage_feed_forward",
        LoopKind::Torque => "torque",
        LoopKind::TorqueCurrentDrive => "torque_current_drive",
        LoopKind::TorqueVoltageDrive => "torque_voltage_drive",
        LoopKind::JointPid => "joint_pid",
        LoopKind::ComputedTorque => "computed_torque",
    }
}

/// The loop's name in the table and the plots.
pub fn loop_label(k: LoopKind) -> &'static str {
    match k {
        LoopKind::Voltage => "voltage AFSMC, the paper's law (eq. 21)",
        LoopKind::VoltageFeedForward => "voltage AFSMC, feed-forward extension (not in the paper)",
        LoopKind::Torque => "torque baseline, ideal torque",
        LoopKind::TorqueCurrentDrive => "torque baseline, current drive",
        LoopKind::TorqueVoltageDrive => "torque baseline, open-loop voltage",
        LoopKind::JointPid => "joint PID, voltage",
        LoopKind::ComputedTorque => "computed torque, current drive",
    }
}

fn geometry(arm: &ArmParams) -> Geometry {
    Geometry {
        d1: arm.links.d1,
        a2: arm.links.a2,
        a3: arm.links.a3,
    }
}

fn vec3(r: &Results, base: &str, k: usize) -> Vector3<f64> {
    let idx = |i: usize| {
        r.column_index(&format!("{base}[{i}]"))
            .expect("recorded column")
    };
    let row = r.row(k);
    Vector3::new(row[idx(1)], row[idx(2)], row[idx(3)])
}

/// The variables recorded for a loop.
pub fn recorded(kind: LoopKind) -> Vec<String> {
    let mut v = Vec::new();
    let mut add = |comp: &str, names: &[&str]| {
        for n in names {
            for i in 1..=3 {
                v.push(format!("{comp}.{n}[{i}]"));
            }
        }
    };
    add("plant", &["X", "q", "qd", "I", "u_motor"]);
    match kind {
        LoopKind::Voltage | LoopKind::VoltageFeedForward => {
            add("controller", &["u", "Xd", "e", "S", "P"])
        }
        LoopKind::JointPid => add("controller", &["u", "Xd", "q_d", "e"]),
        LoopKind::ComputedTorque => add("controller", &["tau", "Xd", "q_d", "e"]),
        _ => add("controller", &["tau", "Xd", "q_d", "s"]),
    }
    v
}

/// Parameter bindings that put `scenario` into the SSP's FMUs: the plant's
/// disturbance, initial state and integrator, the baseline's IK branch. The reference
/// is the FMUs' default path; a scenario with another one is refused
/// rather than silently run on the wrong path.
pub fn scenario_parameters(
    scenario: &Scenario,
    kind: LoopKind,
    arm: &ArmParams,
) -> Result<Vec<Parameter>, String> {
    // The path's parameters are bound on the controller; any other
    // difference from the FMUs' default reference is refused rather than
    // silently run on the wrong reference.
    let default = crate::control::ReferenceParams::default();
    let path = scenario.reference.path;
    if (crate::control::ReferenceParams { path, ..default }) != scenario.reference {
        return Err(format!(
            "scenario `{}` uses a reference other than the path, which reproduce does not map to FMU parameters",
            scenario.name
        ));
    }
    let z0 = scenario
        .initial_state(&geometry(arm))
        .map_err(|e| format!("initial state: {e}"))?;
    let p = |c: &str, v: String, x: String| Parameter {
        component: c.into(),
        variable: v,
        value: x,
    };
    let mut out = vec![
        p("plant", "actuation".into(), kind.actuation().to_string()),
        p(
            "plant",
            "dist_profile".into(),
            scenario.disturbance.code().to_string(),
        ),
        p(
            "plant",
            "dist_fraction".into(),
            format!("{:?}", scenario.dist_fraction),
        ),
    ];
    let vector = |out: &mut Vec<Parameter>, c: &str, base: &str, v: &Vector3<f64>| {
        for i in 0..3 {
            out.push(p(c, format!("{base}[{}]", i + 1), format!("{:?}", v[i])));
        }
    };
    vector(&mut out, "plant", "q0", &z0.q);
    vector(&mut out, "plant", "qd0", &z0.qd);
    vector(&mut out, "plant", "I0", &z0.i);
    if kind.is_joint_space() {
        out.push(p(
            "controller",
            "elbow".into(),
            scenario.elbow.code().to_string(),
        ));
    }
    if path != default.path {
        vector(&mut out, "controller", "path_centre", &path.centre);
        vector(&mut out, "controller", "path_amplitude", &path.amplitude);
        out.push(p(
            "controller",
            "path_period".into(),
            format!("{:?}", path.period),
        ));
    }
    // The experiment's integrator, so that FMU runs and the experiment
    // module's runner integrate the same way.
    let integ = experiment::accurate_integrator();
    let code = integ.method_code().to_string();
    out.push(p("plant", "integrator".into(), code));
    if let Method::Rk4 { substeps } = integ.method {
        out.push(p("plant", "rk4_substeps".into(), substeps.to_string()));
    }
    if let Some((rtol, atol)) = integ.method.tolerances() {
        out.push(p("plant", "rtol".into(), format!("{rtol:?}")));
        out.push(p("plant", "atol".into(), format!("{atol:?}")));
    }
    out.push(p("plant", "h_max".into(), format!("{:?}", integ.h_max)));
    out.push(p("plant", "max_steps".into(), integ.max_steps.to_string()));
    Ok(out)
}

/// Metrics of one recorded run, with the experiment module's definition.
pub fn metrics(r: &Results, scenario: &Scenario, kind: LoopKind, arm: &ArmParams) -> Metrics {
    let (cmd, limit) = if kind.commands_torque() {
        ("controller.tau", arm.tau_max())
    } else {
        ("controller.u", Vector3::repeat(arm.u_max))
    };
    let n = r.time.len().saturating_sub(1);
    let samples = (0..n).map(|k| {
        let t = r.time[k];
        let command = vec3(r, cmd, k + 1);
        RecordedSample {
            t,
            x: vec3(r, "plant.X", k),
            xd: scenario.reference.sample(t, &Default::default()).x,
            command,
            saturated: (0..3).any(|i| command[i].abs() >= limit[i] * (1.0 - 1e-12)),
            p: if kind.is_voltage_afsmc() {
                vec3(r, "controller.P", k + 1)
            } else {
                Vector3::zeros()
            },
        }
    });
    experiment::metrics_of(scenario.transient, samples)
}

/// Runs one scenario of one loop from `ssp_path`.
pub fn run_one(
    ssp_path: &Path,
    scenario: &Scenario,
    kind: LoopKind,
    order: Order,
    progress: bool,
    log: &LogOptions,
) -> Result<(Results, Metrics), String> {
    let arm = ArmParams::paper_default();
    let loaded = ssp::load(ssp_path).map_err(|e| format!("{}: {e}", ssp_path.display()))?;
    let mut system = loaded.system.clone();
    for p in scenario_parameters(scenario, kind, &arm)? {
        system.set_parameter(p);
    }
    let opts = SimOptions {
        pil: None,
        start: 0.0,
        stop: scenario.duration,
        step: scenario.control_period,
        order,
        record: Some(recorded(kind)),
        progress,
        // Lines of the FMUs' log name the run they come from.
        log: LogOptions {
            label: Some(run_label(kind, scenario)),
            ..log.clone()
        },
    };
    let r = master::simulate(&system, &opts).map_err(|e| e.to_string())?;
    let m = metrics(&r, scenario, kind, &arm);
    Ok((r, m))
}

fn mm(x: f64) -> String {
    format!("{:.3}", x * 1e3)
}
fn pct(x: f64) -> String {
    format!("{:.2}", x * 100.0)
}

/// The results table of docs/control.md (markdown).
pub fn table(reports: &[RunReport]) -> String {
    let mut t = String::new();
    t.push_str("| loop | scenario | disturbance peak | max abs e x, y, z (mm), t >= 2 s | ratio to peak-to-peak x, y, z (%) | command roughness | paper max abs e (mm) | paper ratio (%) |\n");
    t.push_str("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    let arm = ArmParams::paper_default();
    for r in reports {
        // The paper has no joint PID and no computed torque: their
        // columns say so.
        let paper = match r.kind {
            LoopKind::Voltage => Some(PAPER_VOLTAGE),
            LoopKind::VoltageFeedForward | LoopKind::JointPid | LoopKind::ComputedTorque => None,
            _ => Some(PAPER_TORQUE),
        };
        let figures = |f: fn(f64) -> String, pick_ratio: bool| {
            paper
                .as_ref()
                .map_or("n/a (not in the paper)".to_owned(), |(error, ratio)| {
                    let which = if pick_ratio { ratio } else { error };
                    which.iter().map(|&x| f(x)).collect::<Vec<_>>().join(", ")
                })
        };
        let m = &r.metrics;
        let (limit, unit) = disturbance_limit(r.kind, &arm);
        let peak = match r.scenario.disturbance {
            crate::physics::DisturbanceProfile::None => "none".to_owned(),
            _ => format!("{:.2} {unit}", r.scenario.dist_fraction * limit),
        };
        let command_unit = if r.kind.commands_torque() { "N m" } else { "V" };
        let _ = writeln!(
            t,
            "| {} | {} | {peak} | {} | {} | {:.3} {command_unit} | {} | {} |",
            loop_label(r.kind),
            r.scenario.name,
            (0..3)
                .map(|i| mm(m.max_abs_error[i]))
                .collect::<Vec<_>>()
                .join(", "),
            (0..3)
                .map(|i| pct(m.ratio[i]))
                .collect::<Vec<_>>()
                .join(", "),
            m.command_roughness,
            figures(mm, false),
            figures(pct, true),
        );
    }
    t
}

/// Runs every scenario of every loop, writes CSVs, plots and `table.md`
/// into `opts.out_dir`, and returns the reports. The SSPs must exist in
/// `opts.build_dir` (the command line packages and writes them first).
pub fn run(opts: &ReproduceOptions) -> Result<Vec<RunReport>, String> {
    std::fs::create_dir_all(&opts.out_dir).map_err(|e| e.to_string())?;
    let mut reports = Vec::new();
    for kind in LoopKind::ALL {
        let ssp_path = ssp_path(&opts.build_dir, kind, opts.fmi);
        if !ssp_path.is_file() {
            return Err(format!(
                "{} is missing: run `afsmc package` first ({} FMUs)",
                ssp_path.display(),
                opts.fmi
            ));
        }
        for scenario in scenarios_for(kind)? {
            let wall = std::time::Instant::now();
            let (results, metrics) = run_one(
                &ssp_path,
                &scenario,
                kind,
                opts.order,
                opts.progress,
                &opts.log,
            )?;
            let csv = opts
                .out_dir
                .join(format!("{}_{}.csv", loop_slug(kind), slug(&scenario)));
            results.write_csv(&csv).map_err(|e| e.to_string())?;
            reports.push(RunReport {
                scenario,
                kind,
                metrics,
                csv,
                wall_s: wall.elapsed().as_secs_f64(),
                results,
            });
        }
    }
    let t = table(&reports);
    std::fs::write(opts.out_dir.join("table.md"), &t).map_err(|e| e.to_string())?;
    if !opts.no_plots {
        plots(&reports, &opts.out_dir)?;
    }
    Ok(reports)
}

fn col(r: &Results, name: &str) -> Vec<f64> {
    r.column(name).unwrap_or_default()
}

/// Commands shifted to the instant they were computed (row k+1 -> t_k).
fn command_series<'a>(r: &'a Results, name: &str, label: String) -> Series<'a> {
    let mut y = col(r, name);
    if !y.is_empty() {
        y.remove(0);
    }
    Series {
        label,
        x: &r.time[..y.len()],
        y,
    }
}

fn find<'a>(reports: &'a [RunReport], kind: LoopKind, scenario: &str) -> Option<&'a RunReport> {
    reports
        .iter()
        .find(|r| r.kind == kind && r.scenario.name == scenario)
}

/// The figures (file names say which of the paper's they stand for).
pub fn plots(reports: &[RunReport], out: &Path) -> Result<(), String> {
    let axes = ["x", "y", "z"];
    let default = Scenario::paper_default();
    let arm = ArmParams::paper_default();

    // Figs 2-3: references and the tracked path, voltage loop, default run.
    if let Some(r) = find(reports, LoopKind::Voltage, default.name) {
        let res = &r.results;
        let panels: Vec<Panel> = (0..3)
            .map(|i| {
                let xd: Vec<f64> = res
                    .time
                    .iter()
                    .map(|&t| default.reference.sample(t, &Default::default()).x[i])
                    .collect();
                Panel {
                    title: format!("{} component", axes[i]),
                    y_label: "position (m)".into(),
                    series: vec![
                        Series {
                            label: format!("Xd {}", axes[i]),
                            x: &res.time,
                            y: xd,
                        },
                        Series {
                            label: format!("X {} (voltage AFSMC)", axes[i]),
                            x: &res.time,
                            y: col(res, &format!("plant.X[{}]", i + 1)),
                        },
                    ],
                }
            })
            .collect();
        plot::figure(
            &out.join("fig02_03_reference_and_path.png"),
            "Workspace reference and end-effector path (default scenario, through the FMUs)",
            "t (s)",
            &panels,
        )?;
    }

    // Fig 4: the built-in disturbances (voltage mode), both profiles.
    {
        let t: Vec<f64> = (0..=1000).map(|k| k as f64 * 0.01).collect();
        let mut panels = Vec::new();
        for s in [Scenario::paper_default(), Scenario::harder()] {
            let cfg: PlantConfig = s
                .plant_config(&arm, Actuation::Voltage, experiment::accurate_integrator())
                .map_err(|e| e.to_string())?;
            let d: Vec<Vector3<f64>> = t.iter().map(|&tt| cfg.builtin_disturbance(tt)).collect();
            panels.push(Panel {
                title: format!("{} disturbance", s.name),
                y_label: "d_u (V)".into(),
                series: (0..3)
                    .map(|i| Series {
                        label: format!("joint {}", i + 1),
                        x: &t,
                        y: d.iter().map(|v| v[i]).collect(),
                    })
                    .collect(),
            });
        }
        // The t vector must outlive the panels: draw here.
        plot::figure(
            &out.join("fig04_disturbances.png"),
            "Built-in voltage disturbances (25 % of u_max; the drive loops too); the ideal-torque loop gets 25 % of tau_max",
            "t (s)",
            &panels,
        )?;
    }

    // Figs 5-7: workspace errors (mm), every scenario, every loop; the
    // whole run and the metric window t >= transient.
    for kind in LoopKind::ALL {
        let runs: Vec<&RunReport> = reports.iter().filter(|r| r.kind == kind).collect();
        let errs: Vec<Vec<Vec<f64>>> = runs
            .iter()
            .map(|r| {
                let res = &r.results;
                (0..3)
                    .map(|i| {
                        res.time
                            .iter()
                            .zip(col(res, &format!("plant.X[{}]", i + 1)))
                            .map(|(&t, x)| {
                                1e3 * (x - r.scenario.reference.sample(t, &Default::default()).x[i])
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect();
        let name = loop_slug(kind);
        let what = loop_label(kind);
        for window in [false, true] {
            let panels: Vec<Panel> = (0..3)
                .map(|i| Panel {
                    title: format!("e_{} = X_{} - Xd_{}", axes[i], axes[i], axes[i]),
                    y_label: "e (mm)".into(),
                    series: runs
                        .iter()
                        .zip(&errs)
                        .map(|(r, e)| {
                            let k0 = if window {
                                r.results
                                    .time
                                    .iter()
                                    .position(|&t| t + 1e-12 >= r.scenario.transient)
                                    .unwrap_or(0)
                            } else {
                                0
                            };
                            Series {
                                label: r.scenario.name.to_owned(),
                                x: &r.results.time[k0..],
                                y: e[i][k0..].to_vec(),
                            }
                        })
                        .collect(),
                })
                .collect();
            let (file, title) = if window {
                (
                    format!("fig06_07_errors_{name}_window.png"),
                    format!("Errors for t >= 2 s, {what}"),
                )
            } else {
                (
                    format!("fig05_errors_{name}.png"),
                    format!("Errors with the transient, {what}"),
                )
            };
            plot::figure(&out.join(file), &title, "t (s)", &panels)?;
        }
    }

    // Figs 8-9: control voltages; Fig 10: baseline torques; Fig 11: currents.
    for (kind, base, file, title, unit) in [
        (
            LoopKind::Voltage,
            "controller.u",
            "fig08_09_voltages.png",
            "Control voltages u, voltage AFSMC",
            "u (V)",
        ),
        (
            LoopKind::Torque,
            "controller.tau",
            "fig10_torques.png",
            "Joint torques tau, torque baseline",
            "tau (N m)",
        ),
    ] {
        let runs: Vec<&RunReport> = reports.iter().filter(|r| r.kind == kind).collect();
        let panels: Vec<Panel> = (0..3)
            .map(|i| Panel {
                title: format!("joint {}", i + 1),
                y_label: unit.into(),
                series: runs
                    .iter()
                    .map(|r| {
                        command_series(
                            &r.results,
                            &format!("{base}[{}]", i + 1),
                            r.scenario.name.to_owned(),
                        )
                    })
                    .collect(),
            })
            .collect();
        plot::figure(&out.join(file), title, "t (s)", &panels)?;
    }
    // Fig 11: currents; Fig 12: the voltage at the motor terminals, every
    // loop, default scenario (the ideal drive's is the voltage its current
    // would need).
    let runs: Vec<&RunReport> = LoopKind::ALL
        .iter()
        .filter_map(|&k| find(reports, k, default.name))
        .collect();
    for (base, unit, file, title) in [
        (
            "plant.I",
            "I (A)",
            "fig11_currents.png",
            "Motor currents, default scenario",
        ),
        (
            "plant.u_motor",
            "u_motor (V)",
            "fig12_motor_voltages.png",
            "Voltage at the motor terminals (after saturation and disturbance), default scenario",
        ),
    ] {
        let panels: Vec<Panel> = (0..3)
            .map(|i| Panel {
                title: format!("motor {}", i + 1),
                y_label: unit.into(),
                series: runs
                    .iter()
                    .map(|r| Series {
                        label: loop_label(r.kind).into(),
                        x: &r.results.time,
                        y: col(&r.results, &format!("{base}[{}]", i + 1)),
                    })
                    .collect(),
            })
            .collect();
        plot::figure(&out.join(file), title, "t (s)", &panels)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/cosim.md shows `afsmc: voltage/default: plant t=0: ...`.
    #[test]
    fn a_runs_log_label_is_loop_and_scenario() {
        assert_eq!(
            run_label(LoopKind::Voltage, &Scenario::paper_default()),
            "voltage/default"
        );
        assert_eq!(
            run_label(LoopKind::JointPid, &Scenario::undisturbed()),
            "joint_pid/undisturbed"
        );
    }
}
