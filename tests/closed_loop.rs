//! Closed-loop tracking of both controllers on the Rust plant (issue 3),
//! the experiment of design brief section 5. Bounds are the values measured
//! with `cargo run --release --example closed_loop_table` (recorded beside
//! each) plus a 20 % margin, so that a regression in the law, the plant or
//! the runner fails, while an immaterial numerical change (the runner pins
//! its own tight DOPRI45 integrator) does not. They are not the paper's.
//! Run in release (scripts/test.sh does): each case simulates 10 s.

use afsmc::control::{AfsmcParams, TorqueAfsmcParams, Variant};
use afsmc::experiment::{run_torque, run_voltage, RunOptions, RunOutcome, Scenario};
use afsmc::physics::ArmParams;
use nalgebra::Vector3;

const MARGIN: f64 = 1.2;

fn check(label: &str, o: &RunOutcome, measured_mm: [f64; 3]) {
    assert!(o.failure.is_none(), "{label}: {:?}", o.failure);
    let e = o.metrics.max_abs_error * 1e3;
    for i in 0..3 {
        assert!(
            e[i] <= measured_mm[i] * MARGIN,
            "{label}: max |e| axis {} = {:.3} mm > {:.3} mm (measured {:.3} mm + 20 %)",
            i + 1,
            e[i],
            measured_mm[i] * MARGIN,
            measured_mm[i]
        );
    }
    // The window t >= 2 s has 8000 samples at 1 ms.
    assert_eq!(o.metrics.samples, 8000, "{label}");
}

fn voltage(sc: Scenario) -> RunOutcome {
    run_voltage(
        &sc,
        &ArmParams::paper_default(),
        AfsmcParams::default(),
        &RunOptions::default(),
    )
}

fn torque(sc: Scenario) -> RunOutcome {
    run_torque(
        &sc,
        &ArmParams::paper_default(),
        TorqueAfsmcParams::default(),
        &RunOptions::default(),
    )
}

#[test]
fn voltage_afsmc_tracks_under_the_default_disturbance() {
    let o = voltage(Scenario::paper_default());
    // Measured: 2.086, 1.741, 2.170 mm.
    check("voltage, pulses", &o, [2.086, 1.741, 2.170]);
    // Smooth command: measured 0.018 V RMS change per step; the chattering
    // loops of the study (R_hat >= 0.9 R) are above 1 V.
    assert!(o.metrics.command_roughness < 0.1, "{:?}", o.metrics);
}

#[test]
fn voltage_afsmc_tracks_under_the_harder_disturbance() {
    let o = voltage(Scenario::harder());
    // Measured: 1.472, 1.062, 1.699 mm, roughness 0.044 V.
    check("voltage, sinusoid", &o, [1.472, 1.062, 1.699]);
    assert!(o.metrics.command_roughness < 0.1, "{:?}", o.metrics);
}

#[test]
fn voltage_afsmc_tracks_undisturbed() {
    // Measured: 1.690, 0.741, 2.538 mm (the Coulomb friction's reversals
    // dominate: the largest error is at t = 9-10 s where x reverses).
    check(
        "voltage, undisturbed",
        &voltage(Scenario::undisturbed()),
        [1.690, 0.741, 2.538],
    );
}

#[test]
fn torque_baseline_tracks_under_both_disturbances() {
    // Measured: pulses 1.434, 1.341, 2.111 mm; sinusoid 1.849, 1.593, 1.704 mm.
    check(
        "torque, pulses",
        &torque(Scenario::paper_default()),
        [1.434, 1.341, 2.111],
    );
    check(
        "torque, sinusoid",
        &torque(Scenario::harder()),
        [1.849, 1.593, 1.704],
    );
}

#[test]
fn model_free_variant_tracks_too() {
    let p = AfsmcParams {
        variant: Variant::ModelFree,
        ..AfsmcParams::default()
    };
    let o = run_voltage(
        &Scenario::harder(),
        &ArmParams::paper_default(),
        p,
        &RunOptions::default(),
    );
    // Measured: 1.729, 1.187, 1.485 mm.
    check("model-free, sinusoid", &o, [1.729, 1.187, 1.485]);
}

#[test]
fn full_current_feed_forward_chatters_as_the_linear_analysis_predicts() {
    // R_hat = R cancels the electrical damping: the ~130 rad/s mode is left
    // with zeta ~ 0.02 and the sampled loop limit-cycles between the supply
    // limits. Measured: command roughness 5.5 V, 83 % of steps saturated.
    let p = AfsmcParams {
        r_hat: Vector3::repeat(2.03),
        ..AfsmcParams::default()
    };
    let o = run_voltage(
        &Scenario::paper_default(),
        &ArmParams::paper_default(),
        p,
        &RunOptions::default(),
    );
    assert!(o.metrics.command_roughness > 1.0, "{:?}", o.metrics);
    assert!(o.metrics.saturated_fraction > 0.3, "{:?}", o.metrics);
}
