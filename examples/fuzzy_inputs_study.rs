//! Which signals the voltage AFSMC's fuzzy approximators should be
//! scheduled on (docs/control.md, "The fuzzy approximator's inputs"): every
//! `fuzzy_inputs` choice, in the paper's law (variant 2) and in the
//! feed-forward extension (variant 1), over the reproduce scenarios and the
//! quintic move, on the nominal plant, on the plant without Coulomb
//! friction, and at three adaptation rates; then, for the paper's law with
//! the two best input choices, the adaptation rate against its margin:
//! the worst axis under both disturbances on the nominal plant and under
//! the perturbations a real loop adds.
//!
//! `cargo run --release --example fuzzy_inputs_study` (about a minute).
//! Each cell: max |e| per axis x / y / z in mm over the scenario's window,
//! then the command roughness (RMS step-to-step change of u, V); `chatter`
//! when that exceeds 1 V, `failed` with the reason when the run stopped.

use afsmc::control::{AfsmcParams, FuzzyInputs, Variant};
use afsmc::experiment::{run_voltage, Perturbations, RunOptions, RunOutcome, Scenario};
use afsmc::physics::ArmParams;
use nalgebra::Vector3;

fn cell(o: &RunOutcome) -> String {
    let m = &o.metrics;
    if let Some(f) = &o.failure {
        return format!("failed ({})", f.split(':').next().unwrap_or(f));
    }
    let e = m.max_abs_error * 1e3;
    let tag = if m.command_roughness > 1.0 {
        " chatter"
    } else {
        ""
    };
    format!(
        "{:.2} / {:.2} / {:.2} (du {:.2}){tag}",
        e[0], e[1], e[2], m.command_roughness
    )
}

fn scenarios() -> [Scenario; 4] {
    [
        Scenario::paper_default(),
        Scenario::harder(),
        Scenario::undisturbed(),
        Scenario::point_to_point(),
    ]
}

fn table(title: &str, arm: &ArmParams, params: impl Fn(Variant, FuzzyInputs) -> AfsmcParams) {
    let opts = RunOptions::default();
    println!("\n### {title}\n");
    let names: Vec<&str> = scenarios().iter().map(|s| s.name).collect();
    println!("| variant | fuzzy_inputs | {} |", names.join(" | "));
    println!("|---|---|{}", "---|".repeat(names.len()));
    for variant in [Variant::ModelFree, Variant::NominalFeedForward] {
        for inputs in FuzzyInputs::ALL {
            let p = params(variant, inputs);
            let cells: Vec<String> = scenarios()
                .iter()
                .map(|sc| cell(&run_voltage(sc, arm, p, &opts)))
                .collect();
            println!(
                "| {} | {} {} | {} |",
                variant.code(),
                inputs.code(),
                inputs.label(),
                cells.join(" | ")
            );
        }
    }
}

/// The worst axis and roughness of the two disturbed scenarios.
fn worst(arm: &ArmParams, p: AfsmcParams, opts: &RunOptions) -> String {
    let mut e: f64 = 0.0;
    let mut du: f64 = 0.0;
    for sc in [Scenario::paper_default(), Scenario::harder()] {
        let o = run_voltage(&sc, arm, p, opts);
        if o.failure.is_some() {
            return "failed".into();
        }
        e = e.max(o.metrics.max_abs_error.amax());
        du = du.max(o.metrics.command_roughness);
    }
    let tag = if du > 1.0 { " chatter" } else { "" };
    format!("{:.2} (du {du:.2}){tag}", e * 1e3)
}

fn rate_margin() {
    let nominal = ArmParams::paper_default();
    let scaled = |f: fn(&mut ArmParams)| {
        let mut a = nominal.clone();
        f(&mut a);
        a
    };
    let cases: Vec<(&str, ArmParams, RunOptions)> = vec![
        ("nominal", nominal.clone(), RunOptions::default()),
        (
            "R x 0.8",
            scaled(|a| a.motors.resistance *= 0.8),
            RunOptions::default(),
        ),
        (
            "Kb = Km x 0.8",
            scaled(|a| {
                a.motors.kb *= 0.8;
                a.motors.km *= 0.8;
            }),
            RunOptions::default(),
        ),
        (
            "L x 1.2",
            scaled(|a| a.motors.inductance *= 1.2),
            RunOptions::default(),
        ),
        (
            "one-step delay",
            nominal.clone(),
            RunOptions {
                perturbations: Perturbations {
                    one_step_delay: true,
                    ..Default::default()
                },
                ..Default::default()
            },
        ),
        (
            "noise X 0.1 mm, I 50 mA, q 0.2 mrad",
            nominal.clone(),
            RunOptions {
                perturbations: Perturbations {
                    noise_x: 1e-4,
                    noise_i: 0.05,
                    noise_q: 2e-4,
                    seed: 1,
                    ..Default::default()
                },
                ..Default::default()
            },
        ),
    ];
    println!("\n### The paper's law: adaptation rate against its margin\n");
    println!("Worst axis over the pulses and the sinusoid (mm), largest roughness (V).\n");
    let names: Vec<&str> = cases.iter().map(|c| c.0).collect();
    println!("| fuzzy_inputs | gamma1 | {} |", names.join(" | "));
    println!("|---|---|{}", "---|".repeat(names.len()));
    for inputs in [FuzzyInputs::ErrorSurface, FuzzyInputs::VelocityError] {
        for gamma1 in [3e3, 1e4, 3e4, 1e5, 3e5, 1e6] {
            let p = AfsmcParams {
                variant: Variant::ModelFree,
                fuzzy_inputs: inputs,
                gamma1,
                ..AfsmcParams::default()
            };
            let cells: Vec<String> = cases.iter().map(|(_, a, o)| worst(a, p, o)).collect();
            println!(
                "| {} {} | {gamma1:e} | {} |",
                inputs.code(),
                inputs.label(),
                cells.join(" | ")
            );
        }
    }
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("margin") {
        rate_margin();
        return;
    }
    let arm = ArmParams::paper_default();
    let base = |variant, fuzzy_inputs| AfsmcParams {
        variant,
        fuzzy_inputs,
        ..AfsmcParams::default()
    };
    table("Default gains, nominal plant", &arm, base);
    let mut frictionless = arm.clone();
    frictionless.friction.fc = Vector3::zeros();
    table(
        "Default gains, plant without Coulomb friction (Fc = 0)",
        &frictionless,
        base,
    );
    for gamma1 in [1000.0, 10000.0, 30000.0] {
        table(
            &format!("gamma1 = {gamma1}, nominal plant"),
            &arm,
            |variant, fuzzy_inputs| AfsmcParams {
                gamma1,
                ..base(variant, fuzzy_inputs)
            },
        );
    }
}
