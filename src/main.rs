//! `afsmc`: the project's command line.
//!
//! - `afsmc package`: builds the FMU libraries (cargo build --release) and
//!   writes build/ArmPlant.fmu, build/AfsmcController.fmu,
//!   build/TorqueAfsmcController.fmu, then the SSPs that embed them;
//! - `afsmc model-descriptions [--check]`: writes (or checks) the committed
//!   modelDescription/<Id>/modelDescription.xml files (FMI 2.0) and
//!   modelDescription/fmi3/<Id>/modelDescription.xml (FMI 3.0);
//! - `afsmc ssp`: writes build/AfsmcLoop.ssp, build/TorqueLoop.ssp and the drive loops,
//!   and the same loops of the FMI 3.0 FMUs as build/fmi3/<Loop>.ssp;
//! - `afsmc simulate`: runs an SSP (or a pair of FMUs), FMI 2.0, FMI 3.0
//!   or mixed, in the Rust co-simulation master and writes a CSV; with
//!   `--model-exchange INSTANCE` (or `all`) the master integrates that
//!   FMU as Model Exchange (`--me-integrator`, `--me-rtol`, ...);
//! - `afsmc sweep SPEC -o DIR [-j N] [--only RUN]`: runs a study (a TOML
//!   spec: grid and Monte Carlo draws) through the FMUs on N threads and
//!   writes runs.csv, summary.md and plots (src/sweep, docs/studies.md);
//! - `afsmc claims [--write]`: puts every claim of the paper to its
//!   experiment and prints (or writes into docs/claims.md and the README)
//!   the numbers and verdicts (src/claims.rs);
//! - `afsmc reproduce [--fmi 2|3]`: packages what it needs, runs every scenario of the
//!   experiment through the FMUs (FMI 2.0 by default), prints the table beside the paper's
//!   numbers and writes CSVs and plots.

use clap::{Args, Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use afsmc::firmware::Core;
use afsmc::master::model_exchange as me;
use afsmc::master::{
    self, FmiVersion, LogOptions, ModelExchange, Order, Parameter, PilTarget, SimOptions,
};
use afsmc::reproduce::{self, ReproduceOptions};
use afsmc::ssp::{self, loops};

#[derive(Parser)]
#[command(
    name = "afsmc",
    version,
    about = "Voltage-based AFSMC robot arm as FMI 2.0 and FMI 3.0 co-simulation FMUs"
)]
struct Cli {
    /// Repository root (default: this crate's directory).
    #[arg(long, global = true)]
    root: Option<PathBuf>,
    #[command(subcommand)]
    command: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Build the FMU libraries, write build/<Id>.fmu and the two SSPs.
    Package {
        /// Use the libraries already built (target/release, target/cross).
        #[arg(long)]
        no_build: bool,
        /// Only these platforms (linux64, win64, aarch64-linux; repeatable).
        /// Default: every platform whose toolchain is installed.
        #[arg(long = "platform")]
        platforms: Vec<String>,
    },
    /// Write modelDescription/<Id>/modelDescription.xml and modelDescription/fmi3/<Id>/modelDescription.xml (or check them).
    ModelDescriptions {
        /// Fail if a committed file differs from the generated one.
        #[arg(long)]
        check: bool,
    },
    /// Write every loop's SSP (build/AfsmcLoop.ssp, build/TorqueLoop.ssp, ..., and build/fmi3/<Loop>.ssp) from the packaged FMUs.
    Ssp {
        /// DefaultExperiment stop time written into the SSPs (s).
        #[arg(long, default_value_t = 10.0)]
        stop: f64,
    },
    /// Run a closed loop in the Rust master, from an SSP or a pair of FMUs.
    // Boxed: its options make it the largest variant by far.
    Simulate(Box<SimulateArgs>),
    /// Build the controller firmware for the Cortex-M7 and the Cortex-M4F
    /// (target/firmware/<core>) and print its size, and the C API's static
    /// library for both (target/capi/<core>); with --cost, run every
    /// controller's loop in the loop on both and print the cost table
    /// (docs/embedded.md).
    Firmware {
        /// Run each controller loop of build/ for this long (s) with its
        /// law on each core, check it against the FMU loop and print the
        /// cost per update.
        #[arg(long)]
        cost: Option<f64>,
        /// Also build each core's image that words every parameter refusal
        /// on the target (the `format-messages` feature) and print its size:
        /// what float formatting costs in flash.
        #[arg(long)]
        format_messages: bool,
    },
    /// Run a study (parameter sweep, Monte Carlo) from a TOML spec, on every core.
    Sweep(SweepArgs),
    /// Tune controller gains through the FMUs (CMA-ES, a budget of loop runs, a held-out set).
    Tune(TuneArgs),
    /// Reproduce the paper's experiment through the FMUs in the Rust master.
    Reproduce {
        /// Output folder for the CSVs, plots and table.md.
        #[arg(long, short = 'o', default_value = "out")]
        out: PathBuf,
        /// gauss-seidel (default, no loop delay) or jacobi (one step of delay).
        #[arg(long, default_value = "gauss-seidel")]
        order: Order,
        /// Use the FMUs and SSPs already in build/ instead of packaging.
        #[arg(long)]
        no_package: bool,
        /// Skip the PNG plots.
        #[arg(long)]
        no_plots: bool,
        /// The FMUs' FMI version: 2 (build/<Loop>.ssp, the default) or 3
        /// (build/fmi3/<Loop>.ssp, the FMI 3.0 FMUs).
        #[arg(long, default_value = "2", value_parser = parse_fmi)]
        fmi: FmiVersion,
        #[command(flatten)]
        log: LogArgs,
    },
    /// Put every claim of the paper to its experiment and print the report
    /// with the verdicts (docs/claims.md).
    Claims {
        /// Write the report into docs/claims.md and the README's summary
        /// table instead of printing it.
        #[arg(long)]
        write: bool,
        /// The release example that callgrind counts (default:
        /// target/release/examples/kernel_counts under the root).
        #[arg(long)]
        kernel_counts: Option<PathBuf>,
    },
}

/// `afsmc claims`: prints the report, or splices it into the docs.
fn claims_cmd(root: &Path, write: bool, kernel_counts: Option<PathBuf>) -> Result<(), String> {
    use afsmc::claims;
    let exe = kernel_counts.unwrap_or_else(|| root.join("target/release/examples/kernel_counts"));
    let counts = claims::InstructionCounts::measure(&exe)?;
    let tuned = claims::tuned_alike(root, afsmc::sweep::default_jobs())?;
    let report = claims::report(&counts, &claims::target_costs(root)?, &tuned)?;
    if !write {
        print!("{}\n{}", report.summary, report.details);
        return Ok(());
    }
    for (file, parts) in [
        (
            "docs/claims.md",
            vec![
                (claims::SUMMARY_BEGIN, claims::SUMMARY_END, &report.summary),
                (claims::BEGIN, claims::END, &report.details),
            ],
        ),
        (
            "README.md",
            vec![(claims::SUMMARY_BEGIN, claims::SUMMARY_END, &report.summary)],
        ),
    ] {
        let path = root.join(file);
        let mut text = std::fs::read_to_string(&path).map_err(|e| format!("{file}: {e}"))?;
        for (begin, end, body) in parts {
            text = claims::splice(&text, begin, end, body).map_err(|e| format!("{file}: {e}"))?;
        }
        std::fs::write(&path, text).map_err(|e| format!("{file}: {e}"))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn parse_fmi(s: &str) -> Result<FmiVersion, String> {
    match s.trim() {
        "2" | "2.0" => Ok(FmiVersion::Fmi2),
        "3" | "3.0" => Ok(FmiVersion::Fmi3),
        _ => Err(format!("`{s}`: the FMI version is 2 or 3")),
    }
}

/// The FMUs' log, for every command that runs a system.
#[derive(Args)]
struct LogArgs {
    /// Switch on these FMU log categories (comma-separated, e.g.
    /// `logEvents,logStatusDiscard`, or `all`) and print everything the FMUs
    /// log, prefixed with the instance name and the simulated time. Without
    /// it the FMUs' messages are shown only with a failing call or a warning.
    #[arg(long = "log", value_name = "CATEGORIES")]
    log: Option<String>,
}

impl LogArgs {
    fn options(&self) -> LogOptions {
        LogOptions {
            categories: self.log.as_deref().map(LogOptions::parse_categories),
            label: None,
        }
    }
}

#[derive(Args)]
struct SimulateArgs {
    /// The system (.ssp). Or give --plant and --controller instead.
    ssp: Option<PathBuf>,
    /// Plant FMU (with --controller, instead of an SSP).
    #[arg(long, requires = "controller", conflicts_with = "ssp")]
    plant: Option<PathBuf>,
    /// Controller FMU (with --plant).
    #[arg(long, requires = "plant")]
    controller: Option<PathBuf>,
    /// With --plant/--controller: wire the torque loop (q, qd -> tau, plant
    /// actuation = 2) instead of the voltage loop (X, q, I -> u).
    #[arg(long)]
    torque: bool,
    /// Parameter `instance.variable=value`, e.g. `controller.alpha[1]=5`
    /// (repeatable; overrides the SSP's bindings).
    #[arg(long = "param", short = 'p')]
    params: Vec<String>,
    /// Start time (s); default: the SSP's DefaultExperiment, else 0.
    #[arg(long)]
    start: Option<f64>,
    /// Stop time (s); default: the SSP's DefaultExperiment, else 10.
    #[arg(long)]
    stop: Option<f64>,
    /// Communication step (s).
    #[arg(long, default_value_t = 1e-3)]
    step: f64,
    /// gauss-seidel (controller then plant, no delay) or jacobi (one step
    /// of delay, as libcosim).
    #[arg(long, default_value = "gauss-seidel")]
    order: Order,
    /// Variables to record (`instance.variable`, repeatable); default: every
    /// Real output.
    #[arg(long = "record")]
    record: Vec<String>,
    /// Output CSV (time first, columns `<instance>.<variable>`).
    #[arg(long, short = 'o', default_value = "out/simulate.csv")]
    output: PathBuf,
    /// Processor-in-the-loop: run the controller's law in the firmware on
    /// an emulated Cortex-M7 (`m7`) or Cortex-M4F (`m4`) under QEMU, the
    /// plant on the host; then run the FMU loop and check that the two are
    /// the same to the bit (docs/embedded.md). Takes the FMI 2.0 systems.
    #[arg(long, value_name = "CORE", value_parser = Core::parse)]
    pil: Option<Core>,
    /// The firmware image for --pil (default: the one `afsmc firmware`
    /// builds under the root).
    #[arg(long, requires = "pil")]
    firmware: Option<PathBuf>,
    #[command(flatten)]
    log: LogArgs,
    #[command(flatten)]
    me: MeArgs,
}

/// Model Exchange: which instances the master integrates itself, and how
/// (docs/cosim.md, "Model Exchange slaves").
#[derive(Args)]
struct MeArgs {
    /// Import this instance as FMI Model Exchange and integrate it in the
    /// master (repeatable; `all`: every FMU that declares Model Exchange).
    /// An FMU with only <ModelExchange> runs as Model Exchange anyway; one
    /// with both runs as Co-Simulation unless named here.
    #[arg(long = "model-exchange", value_name = "INSTANCE")]
    instances: Vec<String>,
    /// The master's integrator for Model Exchange instances: tsit5,
    /// dopri45, bs23, rk4 or rosw (rosw needs the FMU's directional
    /// derivatives, FMI 2.0).
    #[arg(long = "me-integrator", value_name = "METHOD", default_value = "tsit5")]
    integrator: String,
    /// Relative tolerance of the adaptive methods.
    #[arg(long = "me-rtol", default_value_t = 1e-8)]
    rtol: f64,
    /// Absolute tolerance of the adaptive methods, in each state's unit.
    #[arg(long = "me-atol", default_value_t = 1e-8)]
    atol: f64,
    /// Largest internal step of the adaptive methods (s).
    #[arg(long = "me-h-max", default_value_t = 1e-3)]
    h_max: f64,
    /// Most internal steps per integrated interval.
    #[arg(long = "me-max-steps", default_value_t = 100_000)]
    max_steps: u32,
    /// RK4's sub-steps per communication step.
    #[arg(long = "me-rk4-substeps", default_value_t = me::DEFAULT_RK4_SUBSTEPS)]
    rk4_substeps: u32,
}

impl MeArgs {
    fn options(&self) -> Result<ModelExchange, String> {
        Ok(ModelExchange {
            instances: self.instances.clone(),
            integrator: ModelExchange::integrator_named(
                &self.integrator,
                self.rtol,
                self.atol,
                self.h_max,
                self.max_steps,
                self.rk4_substeps,
            )?,
        })
    }
}

#[derive(Args)]
struct SweepArgs {
    /// The study spec (TOML; docs/studies.md).
    spec: PathBuf,
    /// Output folder: runs.csv, summary.md, the PNG plots (with --only, run_<RUN>.csv).
    #[arg(long, short = 'o', default_value = "out/sweep")]
    out: PathBuf,
    /// Runs at a time (threads); default: every core.
    #[arg(long, short = 'j')]
    jobs: Option<usize>,
    /// Re-run this one run alone and write its full trace, DIR/run_<RUN>.csv.
    #[arg(long)]
    only: Option<usize>,
    /// Skip the PNG plots.
    #[arg(long)]
    no_plots: bool,
    /// No progress bar.
    #[arg(long, short = 'q')]
    quiet: bool,
    #[command(flatten)]
    log: LogArgs,
}

#[derive(clap::Args)]
struct TuneArgs {
    /// The tuning spec (TOML; docs/tuning.md).
    spec: PathBuf,
    /// Output folder: history.csv, best.toml, heldout.md, convergence.png.
    #[arg(long, short = 'o', default_value = "out/tune")]
    out: PathBuf,
    /// Loop runs at a time (threads); default: every core.
    #[arg(long, short = 'j')]
    jobs: Option<usize>,
    /// Skip the PNG plot.
    #[arg(long)]
    no_plots: bool,
    /// No progress bar.
    #[arg(long, short = 'q')]
    quiet: bool,
}

fn tune(a: TuneArgs) -> Result<(), String> {
    use afsmc::tune::{report, TuneSpec, Tuner};
    let shown = a.spec.display().to_string();
    let at = |e: afsmc::sweep::SpecError| e.at(&shown);
    let mut tuner = Tuner::new(TuneSpec::read(&a.spec).map_err(at)?).map_err(at)?;
    writable_dir(&a.out)?;
    let jobs = a.jobs.unwrap_or_else(afsmc::sweep::default_jobs).max(1);
    let wall = std::time::Instant::now();
    tuner.run(jobs, !a.quiet)?;
    let secs = wall.elapsed().as_secs_f64();
    let md = report::write_all(&tuner, &a.out, a.no_plots)?;
    print!("{md}");
    let runs = tuner.history.len() * tuner.training().len() + 2 * tuner.heldout().len();
    println!(
        "\n{} evaluations, {runs} loop runs on {jobs} threads in {secs:.2} s: {:.2} evaluations/s -> {}/best.toml",
        tuner.history.len(),
        tuner.history.len() as f64 / secs,
        a.out.display()
    );
    Ok(())
}

fn sweep(a: SweepArgs) -> Result<(), String> {
    use afsmc::sweep::{self, report, Runner, Spec};
    let shown = a.spec.display().to_string();
    let at = |e: afsmc::sweep::SpecError| e.at(&shown);
    let spec = Spec::read(&a.spec).map_err(at)?;
    let runner = Runner::new(spec)
        .map_err(at)?
        .with_log(a.log.options().categories);
    writable_dir(&a.out)?;
    let wall = std::time::Instant::now();
    if let Some(r) = a.only {
        if r >= runner.len() {
            return Err(format!(
                "--only {r}: the study has runs 0 to {}",
                runner.len().saturating_sub(1)
            ));
        }
        let row = runner.run(r);
        println!(
            "{}\n{}",
            report::header(&runner),
            report::line(&runner, &row)
        );
        let path = a.out.join(format!("run_{r}.csv"));
        let res = runner.trace(r)?;
        res.write_csv(&path)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        eprintln!("run {r}: {} -> {}", row.status, path.display());
        return Ok(());
    }
    let jobs = a.jobs.unwrap_or_else(sweep::default_jobs).max(1);
    let runs: Vec<usize> = (0..runner.len()).collect();
    // The progress bar would overwrite the log lines.
    let rows = sweep::execute(&runner, &runs, jobs, !a.quiet && a.log.log.is_none());
    let secs = wall.elapsed().as_secs_f64();
    let summary = report::write_all(&runner, &rows, &a.out, a.no_plots)?;
    print!("{summary}");
    let failed = rows.iter().filter(|r| r.metrics.is_none()).count();
    println!(
        "\n{} runs ({failed} failed) on {jobs} threads in {secs:.2} s: {:.1} runs/s -> {}/runs.csv",
        rows.len(),
        rows.len() as f64 / secs,
        a.out.display()
    );
    Ok(())
}

/// Creates `dir` and checks that a file can be written in it, so that a
/// run is not lost to an output folder found unusable at its end.
fn writable_dir(dir: &Path) -> Result<(), String> {
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let probe = dir.join(format!(".afsmc-write-test-{}", std::process::id()));
    std::fs::create_dir_all(dir)
        .and_then(|()| std::fs::write(&probe, b""))
        .and_then(|()| std::fs::remove_file(&probe))
        .map_err(|e| format!("output folder {} is not writable: {e}", dir.display()))
}

fn simulate(root: &Path, a: SimulateArgs) -> Result<(), String> {
    let _keep_unpacked;
    let mut system = if let Some(path) = &a.ssp {
        let l = ssp::load(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let s = l.system.clone();
        _keep_unpacked = Some(l);
        s
    } else if let (Some(p), Some(c)) = (&a.plant, &a.controller) {
        let kind = if a.torque {
            loops::LoopKind::Torque
        } else {
            loops::LoopKind::Voltage
        };
        loops::master_system(kind, p.clone(), c.clone())
    } else {
        return Err("give an .ssp file or --plant and --controller".into());
    };
    for p in &a.params {
        system.set_parameter(Parameter::parse(p)?);
    }
    system.model_exchange = a.me.options()?;
    writable_dir(a.output.parent().unwrap_or(Path::new("")))?;
    let pil = a.pil.map(|core| PilTarget {
        core,
        elf: a.firmware.clone().unwrap_or_else(|| core.elf(root)),
    });
    let opts = SimOptions {
        pil,
        start: a.start.or(system.start_time).unwrap_or(0.0),
        stop: a.stop.or(system.stop_time).unwrap_or(10.0),
        step: a.step,
        order: a.order,
        record: (!a.record.is_empty()).then(|| a.record.clone()),
        progress: true,
        log: a.log.options(),
    };
    let wall = std::time::Instant::now();
    let res = master::simulate(&system, &opts).map_err(|e| e.to_string())?;
    res.write_csv(&a.output)
        .map_err(|e| format!("cannot write {}: {e}", a.output.display()))?;
    eprintln!(
        "{}: {} steps of {} s ({}), {} columns, {:.2} s wall (steps {:.3} s) -> {}",
        system.name,
        res.time.len() - 1,
        opts.step,
        opts.order,
        res.columns.len(),
        wall.elapsed().as_secs_f64(),
        res.timing.steps,
        a.output.display()
    );
    for s in &res.model_exchange {
        eprintln!("{s}");
    }
    if opts.pil.is_some() {
        for c in &res.pil {
            eprintln!("{}", pil_cost_line(c));
        }
        let fmu = master::simulate(
            &system,
            &SimOptions {
                pil: None,
                progress: false,
                ..opts.clone()
            },
        )
        .map_err(|e| format!("the FMU loop: {e}"))?;
        match res.first_difference(&fmu)? {
            None => eprintln!(
                "{}: the loop with the law on the target equals the FMU loop to the bit ({} rows)",
                system.name,
                res.time.len()
            ),
            Some(d) => {
                return Err(format!(
                    "{}: the loop with the law on the target parts from the FMU loop at {d} (target against FMU)",
                    system.name
                ))
            }
        }
    }
    Ok(())
}

fn pil_cost_line(c: &master::PilCost) -> String {
    format!(
        "{} on the {}: {} updates, {:.0} instructions per update on average, {:.0} at most; \
         law data {} bytes; stack {} of {} bytes",
        c.instance,
        c.core,
        c.report.updates,
        c.instructions_mean(),
        c.instructions_max(),
        c.law_size,
        c.report.stack_peak,
        c.report.stack_size
    )
}

/// `afsmc firmware`: builds for both cores, prints the sizes; with
/// `cost`, the cost table of every controller loop in build/.
fn firmware_cmd(root: &Path, cost: Option<f64>, format_messages: bool) -> Result<(), String> {
    use afsmc::firmware;
    let variants: &[Option<&str>] = if format_messages {
        &[None, Some("format-messages")]
    } else {
        &[None]
    };
    for core in Core::ALL {
        for feature in variants {
            let elf = firmware::build_variant(root, core, *feature)?;
            let size = firmware::image_size(&elf)?;
            println!(
                "{core}{}: {} -> flash {} bytes, RAM {} bytes of statics",
                feature.map(|f| format!(" with {f}")).unwrap_or_default(),
                elf.display(),
                size.flash,
                size.ram
            );
        }
    }
    for core in Core::ALL {
        let lib = firmware::build_capi(root, core)?;
        println!("{core}: the C API's static library {}", lib.display());
    }
    if let Some(seconds) = cost {
        let table = afsmc::embedded::cost_table(root, seconds).map_err(|e| e.to_string())?;
        print!("{}", afsmc::embedded::cost_markdown(&table));
    }
    Ok(())
}

fn package(root: &Path, no_build: bool, names: &[String]) -> Result<(), String> {
    use afsmc::package::{platform, PLATFORMS};
    let mut wanted = Vec::new();
    for n in names {
        wanted.push(platform(n).ok_or(format!(
            "unknown platform `{n}` (linux64, win64, aarch64-linux)"
        ))?);
    }
    if wanted.is_empty() {
        wanted = PLATFORMS.iter().collect();
        if no_build {
            // Those already built.
            wanted.retain(|p| {
                let dir = p.artifact_dir(root);
                afsmc::package::all().iter().all(|f| {
                    dir.join(p.library_file(f.id)).is_file()
                        && dir
                            .join(p.library_file(&afsmc::fmus::library3_of(f.id)))
                            .is_file()
                })
            });
        }
    }
    let platforms = if no_build {
        wanted
    } else {
        afsmc::package::build_platforms(root, &wanted)?
    };
    for p in afsmc::package::write_archives(root, &platforms)? {
        println!("wrote {}", p.display());
    }
    afsmc::package::write_model_descriptions(root).map_err(|e| e.to_string())?;
    // The SSPs embed the FMUs: rewrite them whenever the FMUs change.
    write_ssps(root, 10.0)
}

fn write_ssps(root: &Path, stop: f64) -> Result<(), String> {
    let build = root.join("build");
    for p in loops::write_all(&build, stop).map_err(|e| e.to_string())? {
        println!("wrote {}", p.display());
    }
    // The FMI 3.0 loops, from the FMI 3.0 FMUs of build/fmi3/.
    let fmi3 = build.join(loops::FMI3_DIR);
    if fmi3.join(loops::ARM_PLANT_FMU).is_file() {
        for p in loops::write_all_fmi3(&build, stop).map_err(|e| e.to_string())? {
            println!("wrote {}", p.display());
        }
    } else {
        println!(
            "no {}: the FMI 3.0 loops' SSPs are not written",
            fmi3.join(loops::ARM_PLANT_FMU).display()
        );
    }
    Ok(())
}

fn reproduce_cmd(
    root: &Path,
    out: PathBuf,
    order: Order,
    no_package: bool,
    no_plots: bool,
    fmi: FmiVersion,
    log: LogOptions,
) -> Result<(), String> {
    let wall = std::time::Instant::now();
    // Before the build and the runs, which take minutes.
    writable_dir(&out)?;
    if !no_package {
        package(root, false, &[])?;
    }
    let reports = reproduce::run(&ReproduceOptions {
        build_dir: root.join("build"),
        out_dir: out.clone(),
        order,
        progress: true,
        no_plots,
        fmi,
        log,
    })?;
    println!(
        "\nThe paper's experiment through the {fmi} FMUs (Rust master, {order}, step {} s):\n",
        afsmc::experiment::Scenario::paper_default().control_period
    );
    print!("{}", reproduce::table(&reports));
    println!();
    for r in &reports {
        println!(
            "  {:<40} max |u| or |tau| {:8.3}, saturated {:5.1} %, {:.2} s wall",
            r.csv.display(),
            r.metrics.max_command,
            100.0 * r.metrics.saturated_fraction,
            r.wall_s
        );
    }
    println!(
        "\nwrote {}/table.md, the CSVs{}; whole command {:.1} s",
        out.display(),
        if no_plots { "" } else { " and the PNG plots" },
        wall.elapsed().as_secs_f64()
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let root = cli
        .root
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")));
    let result = match cli.command {
        Cmd::Package {
            no_build,
            platforms,
        } => package(&root, no_build, &platforms),
        Cmd::ModelDescriptions { check: false } => afsmc::package::write_model_descriptions(&root)
            .map(|ps| ps.iter().for_each(|p| println!("wrote {}", p.display())))
            .map_err(|e| e.to_string()),
        Cmd::ModelDescriptions { check: true } => {
            let stale: Vec<String> = afsmc::package::committed_model_descriptions(&root)
                .into_iter()
                .filter(|(p, text)| std::fs::read_to_string(p).ok().as_ref() != Some(text))
                .map(|(p, _)| p.display().to_string())
                .collect();
            if stale.is_empty() {
                Ok(())
            } else {
                Err(format!(
                    "stale modelDescription.xml for {stale:?}: run `afsmc model-descriptions`"
                ))
            }
        }
        Cmd::Ssp { stop } => write_ssps(&root, stop),
        Cmd::Simulate(a) => simulate(&root, *a),
        Cmd::Firmware {
            cost,
            format_messages,
        } => firmware_cmd(&root, cost, format_messages),
        Cmd::Sweep(a) => sweep(a),
        Cmd::Tune(a) => tune(a),
        Cmd::Reproduce {
            out,
            order,
            no_package,
            no_plots,
            fmi,
            log,
        } => reproduce_cmd(&root, out, order, no_package, no_plots, fmi, log.options()),
        Cmd::Claims {
            write,
            kernel_counts,
        } => claims_cmd(&root, write, kernel_counts),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("afsmc: {e}");
            ExitCode::FAILURE
        }
    }
}
