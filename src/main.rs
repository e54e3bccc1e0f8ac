//! `afsmc`: the project's command line.
//!
//! - `afsmc package`: builds the FMU libraries (cargo build --release) and
//!   writes build/ArmPlant.fmu, build/AfsmcController.fmu,
//!   build/TorqueAfsmcController.fmu;
//! - `afsmc model-descriptions [--check]`: writes (or checks) the committed
//!   modelDescription/<Id>/modelDescription.xml files.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "afsmc",
    version,
    about = "Voltage-based AFSMC robot arm as FMI 2.0 co-simulation FMUs"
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
    /// Build the FMU libraries and write build/<Id>.fmu.
    Package {
        /// Use the libraries already in target/release.
        #[arg(long)]
        no_build: bool,
    },
    /// Write modelDescription/<Id>/modelDescription.xml (or check them).
    ModelDescriptions {
        /// Fail if a committed file differs from the generated one.
        #[arg(long)]
        check: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let root = cli
        .root
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")));
    let result = match cli.command {
        Cmd::Package { no_build } => (|| {
            if !no_build {
                afsmc::package::build_libraries(&root)?;
            }
            for p in afsmc::package::write_archives(&root)? {
                println!("wrote {}", p.display());
            }
            afsmc::package::write_model_descriptions(&root).map_err(|e| e.to_string())?;
            Ok(())
        })(),
        Cmd::ModelDescriptions { check: false } => afsmc::package::write_model_descriptions(&root)
            .map(|ps| ps.iter().for_each(|p| println!("wrote {}", p.display())))
            .map_err(|e| e.to_string()),
        Cmd::ModelDescriptions { check: true } => {
            let stale: Vec<String> = afsmc::package::all()
                .iter()
                .filter(|f| {
                    std::fs::read_to_string(afsmc::package::committed_xml(&root, f.id)).ok()
                        != Some(f.model_description())
                })
                .map(|f| f.id.to_owned())
                .collect();
            if stale.is_empty() {
                Ok(())
            } else {
                Err(format!(
                    "stale modelDescription.xml for {stale:?}: run `afsmc model-descriptions`"
                ))
            }
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("afsmc: {e}");
            ExitCode::FAILURE
        }
    }
}
