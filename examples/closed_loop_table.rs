//! The experiment's table (docs/control.md, "The experiment"): both controllers on the
//! Rust plant, undisturbed, default (pulses) and harder (sinusoid)
//! disturbance, max |e| per workspace axis for t >= 2 s and its ratio to the
//! reference's peak-to-peak, beside the paper's figures.
//!
//! `cargo run --release --example closed_loop_table`; `AFSMC_DIGITS=9`
//! prints the errors with 9 decimals in mm (1e-12 m), to compare two builds
//! (docs/performance.md).

use afsmc::control::{AfsmcParams, TorqueAfsmcParams};
use afsmc::experiment::{
    run_torque, run_voltage, RunOptions, RunOutcome, Scenario, PAPER_TORQUE, PAPER_VOLTAGE,
};
use afsmc::physics::{ArmParams, DisturbanceProfile};
use std::time::Instant;

/// Decimals of the error columns in mm (default 3, `AFSMC_DIGITS`).
fn digits() -> usize {
    std::env::var("AFSMC_DIGITS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3)
}

fn row(label: &str, sc: &Scenario, o: &RunOutcome, secs: f64) {
    let m = &o.metrics;
    let d = digits();
    println!(
        "| {label} | {} | {:.d$} | {:.d$} | {:.d$} | {:.2} % | {:.2} % | {:.2} % | {:.1} | {:.1} % | {} | {secs:.1} s |",
        sc.name,
        m.max_abs_error[0] * 1e3,
        m.max_abs_error[1] * 1e3,
        m.max_abs_error[2] * 1e3,
        m.ratio[0] * 100.0,
        m.ratio[1] * 100.0,
        m.ratio[2] * 100.0,
        m.max_command,
        m.saturated_fraction * 100.0,
        o.failure.as_deref().unwrap_or("ok"),
    );
}

fn main() {
    let arm = ArmParams::paper_default();
    let opts = RunOptions::default();
    println!("| controller | scenario | max e_x (mm) | max e_y (mm) | max e_z (mm) | ratio x | ratio y | ratio z | max cmd | sat | status | wall |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for sc in [
        Scenario::undisturbed(),
        Scenario::paper_default(),
        Scenario::harder(),
    ] {
        let t0 = Instant::now();
        let o = run_voltage(&sc, &arm, AfsmcParams::default(), &opts);
        row("voltage AFSMC", &sc, &o, t0.elapsed().as_secs_f64());
        let t0 = Instant::now();
        let o = run_torque(&sc, &arm, TorqueAfsmcParams::default(), &opts);
        row("torque baseline", &sc, &o, t0.elapsed().as_secs_f64());
    }
    let (e, r) = PAPER_VOLTAGE;
    println!(
        "| paper voltage | its disturbance | {:.3} | {:.3} | {:.3} | {:.2} % | {:.2} % | {:.2} % | | | | |",
        e[0] * 1e3, e[1] * 1e3, e[2] * 1e3, r[0] * 100.0, r[1] * 100.0, r[2] * 100.0
    );
    let (e, r) = PAPER_TORQUE;
    println!(
        "| paper torque | its disturbance | {:.3} | {:.3} | {:.3} | {:.2} % | {:.2} % | {:.2} % | | | | |",
        e[0] * 1e3, e[1] * 1e3, e[2] * 1e3, r[0] * 100.0, r[1] * 100.0, r[2] * 100.0
    );
    println!("\nQuintic move: max |e| for t >= 1 s and |e| at t = 8 s (at rest since t = 4 s)\n");
    println!("| controller | disturbance | max e_x (mm) | max e_y (mm) | max e_z (mm) | final max axis (mm) | status |");
    println!("|---|---|---|---|---|---|---|");
    for dist in [DisturbanceProfile::None, DisturbanceProfile::SmoothPulses] {
        let sc = Scenario {
            disturbance: dist,
            ..Scenario::point_to_point()
        };
        let rec = RunOptions {
            record_every: 1,
            ..opts
        };
        for (label, o) in [
            (
                "voltage AFSMC",
                run_voltage(&sc, &arm, AfsmcParams::default(), &rec),
            ),
            (
                "torque baseline",
                run_torque(&sc, &arm, TorqueAfsmcParams::default(), &rec),
            ),
        ] {
            let last = o.trace.last().map_or(f64::NAN, |s| (s.x - s.xd).amax());
            let e = o.metrics.max_abs_error * 1e3;
            let d = digits();
            println!(
                "| {label} | {dist:?} | {:.d$} | {:.d$} | {:.d$} | {:.d$} | {} |",
                e[0],
                e[1],
                e[2],
                last * 1e3,
                o.failure.as_deref().unwrap_or("ok")
            );
        }
    }
}
