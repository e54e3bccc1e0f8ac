//! The `afsmc` command: package the FMUs, write the SSP systems, simulate a
//! system in the Rust co-simulation master, reproduce the paper.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use afsmc::master::{self, Order, Parameter, SimOptions};
use afsmc::ssp::{self, loops};

#[derive(Parser)]
#[command(
    name = "afsmc",
    version,
    about = "Voltage-based AFSMC of a 3-DOF arm as FMI 2.0 FMUs"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write build/AfsmcLoop.ssp and build/TorqueLoop.ssp from the packaged FMUs.
    Ssp {
        /// Folder holding the FMUs; the SSPs are written beside them.
        #[arg(long, default_value = "build")]
        build_dir: PathBuf,
        /// DefaultExperiment stop time written into the SSPs (s).
        #[arg(long, default_value_t = 10.0)]
        stop: f64,
    },
    /// Run a closed loop in the Rust master, from an SSP or a pair of FMUs.
    Simulate(SimulateArgs),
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
}

fn simulate(a: SimulateArgs) -> Result<(), Box<dyn std::error::Error>> {
    let _loaded;
    let mut system = if let Some(path) = &a.ssp {
        let l = ssp::load(path)?;
        let s = l.system.clone();
        _loaded = Some(l);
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
    let opts = SimOptions {
        start: a.start.or(system.start_time).unwrap_or(0.0),
        stop: a.stop.or(system.stop_time).unwrap_or(10.0),
        step: a.step,
        order: a.order,
        record: (!a.record.is_empty()).then(|| a.record.clone()),
        progress: true,
    };
    let wall = std::time::Instant::now();
    let res = master::simulate(&system, &opts)?;
    res.write_csv(&a.output)?;
    eprintln!(
        "{}: {} steps of {} s ({}), {} columns, {:.2} s wall -> {}",
        system.name,
        res.time.len() - 1,
        opts.step,
        opts.order,
        res.columns.len(),
        wall.elapsed().as_secs_f64(),
        a.output.display()
    );
    Ok(())
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    match Cli::parse().command {
        Command::Ssp { build_dir, stop } => {
            for p in loops::write_both(&build_dir, stop)? {
                println!("wrote {}", p.display());
            }
            Ok(())
        }
        Command::Simulate(a) => simulate(a),
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("afsmc: {e}");
            ExitCode::FAILURE
        }
    }
}
