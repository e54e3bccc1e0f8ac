//! The measurement behind the computed-torque controller's default
//! bandwidth (docs/control.md, "The computed-torque controller"): the
//! tuning rule's closed-loop poles at -omega on the PI current-drive loop
//! (actuation 3, `experiment::run_computed_torque`), every scenario of the
//! reproduce table, with and without the integral term; what measurement
//! noise and a one-step delay do to it (the robustness runs' levels,
//! docs/control.md "Robustness"); then a 1 kg payload the nominal model
//! does not know.
//!
//! `cargo run --release --example computed_torque_tuning`

use afsmc::control::ComputedTorqueParams;
use afsmc::experiment::{run_computed_torque, with_payload, Perturbations, RunOptions, Scenario};
use afsmc::physics::ArmParams;
use nalgebra::Vector3;

fn scenarios() -> [Scenario; 3] {
    [
        Scenario::paper_default(),
        Scenario::harder(),
        Scenario::undisturbed(),
    ]
}

/// One row: max |e| per axis (mm, t >= 2 s) per scenario; over the three
/// scenarios the largest |tau| and saturated fraction of the whole run
/// (the initial transient included) and the largest command roughness
/// (RMS step-to-step change of tau, t >= 2 s).
fn row(arm: &ArmParams, omega: f64, integral: bool) -> String {
    let nominal = ArmParams::paper_default();
    let mut cells = Vec::new();
    let (mut max_tau, mut sat, mut rough) = (0.0f64, 0.0f64, 0.0f64);
    for s in scenarios() {
        let mut p = ComputedTorqueParams::tuned(&nominal, omega);
        if !integral {
            // The PD rule: (s + omega)^2.
            p.kp = Vector3::repeat(omega * omega);
            p.kd = Vector3::repeat(2.0 * omega);
            p.ki = Vector3::zeros();
        }
        let o = run_computed_torque(&s, arm, p, &RunOptions::default());
        match &o.failure {
            Some(f) => cells.push(format!("failed ({f})")),
            None => {
                let e = o.metrics.max_abs_error * 1e3;
                cells.push(format!("{:.3}, {:.3}, {:.3}", e[0], e[1], e[2]));
                max_tau = max_tau.max(o.metrics.max_command);
                sat = sat.max(o.metrics.saturated_fraction);
                rough = rough.max(o.metrics.command_roughness);
            }
        }
    }
    format!(
        "| {omega:.0} | {} | {} | {max_tau:.1} | {:.1} | {rough:.2} |",
        if integral { "PID" } else { "PD" },
        cells.join(" | "),
        sat * 100.0
    )
}

/// The default pulses with `pert`: max |e| (mm) and command roughness.
fn perturbed(omega: f64, pert: Perturbations) -> String {
    let p = ComputedTorqueParams::tuned(&ArmParams::paper_default(), omega);
    let opts = RunOptions {
        perturbations: pert,
        ..Default::default()
    };
    let o = run_computed_torque(
        &Scenario::paper_default(),
        &ArmParams::paper_default(),
        p,
        &opts,
    );
    match &o.failure {
        Some(f) => format!("failed ({f})"),
        None => {
            let e = o.metrics.max_abs_error * 1e3;
            format!(
                "{:.3}, {:.3}, {:.3} ({:.2})",
                e[0], e[1], e[2], o.metrics.command_roughness
            )
        }
    }
}

fn main() {
    let header = "| omega (rad/s) | rule | default (pulses): x, y, z (mm) | harder (sinusoid) | undisturbed | max abs tau (N m) | saturated (%) | command roughness (N m) |\n| --- | --- | --- | --- | --- | --- | --- | --- |";
    let exact = ArmParams::paper_default();
    println!("### Nominal model = plant\n\n{header}");
    for omega in [10.0, 20.0, 30.0, 40.0, 60.0, 80.0, 120.0, 160.0] {
        for integral in [true, false] {
            println!("{}", row(&exact, omega, integral));
        }
    }
    println!("\n### Noise and delay, default pulses, PID rule: max abs e x, y, z (mm) (command roughness, N m)\n");
    println!("| omega (rad/s) | noise q 0.2 mrad, qd 0.01 rad/s (sd) | noise x10 on q, x5 on qd | one-step (1 ms) measurement delay |");
    println!("| --- | --- | --- | --- |");
    for omega in [10.0, 20.0, 30.0, 40.0, 60.0, 80.0, 120.0, 160.0] {
        let noise = |k_q: f64, k_qd: f64| Perturbations {
            noise_q: 2e-4 * k_q,
            noise_qd: 0.01 * k_qd,
            seed: 7,
            ..Default::default()
        };
        let delay = Perturbations {
            one_step_delay: true,
            ..Default::default()
        };
        println!(
            "| {omega:.0} | {} | {} | {} |",
            perturbed(omega, noise(1.0, 1.0)),
            perturbed(omega, noise(10.0, 5.0)),
            perturbed(omega, delay)
        );
    }
    println!("\n### A 1 kg payload at the tip the nominal model does not know\n\n{header}");
    let payload = with_payload(&exact, 1.0);
    for omega in [20.0, 30.0, 40.0, 60.0] {
        for integral in [true, false] {
            println!("{}", row(&payload, omega, integral));
        }
    }
}
