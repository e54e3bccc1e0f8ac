//! Closed-loop tracking of both controllers on the Rust plant (issue 3),
//! the experiment of docs/control.md. Bounds are the values measured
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
    // The paper's law. Measured: 2.908, 2.399, 3.256 mm.
    check("voltage, pulses", &o, [2.908, 2.399, 3.256]);
    // Smooth command: measured 0.02 V RMS change per step; the chattering
    // loops of the study (R_hat >= 0.9 R in the feed-forward extension)
    // are above 1 V.
    assert!(o.metrics.command_roughness < 0.1, "{:?}", o.metrics);
}

#[test]
fn voltage_afsmc_tracks_under_the_harder_disturbance() {
    let o = voltage(Scenario::harder());
    // Measured: 2.059, 1.576, 1.978 mm, roughness 0.03 V.
    check("voltage, sinusoid", &o, [2.059, 1.576, 1.978]);
    assert!(o.metrics.command_roughness < 0.1, "{:?}", o.metrics);
}

#[test]
fn voltage_afsmc_tracks_undisturbed() {
    // Measured: 2.927, 1.052, 4.357 mm (the Coulomb friction's reversals
    // dominate: with Fc = 0 the same run stays below 0.03 mm).
    check(
        "voltage, undisturbed",
        &voltage(Scenario::undisturbed()),
        [2.927, 1.052, 4.357],
    );
}

#[test]
fn torque_baseline_tracks_under_both_disturbances() {
    // Measured: pulses 1.395, 1.334, 2.142 mm; sinusoid 1.835, 1.573, 1.715 mm.
    check(
        "torque, pulses",
        &torque(Scenario::paper_default()),
        [1.395, 1.334, 2.142],
    );
    check(
        "torque, sinusoid",
        &torque(Scenario::harder()),
        [1.835, 1.573, 1.715],
    );
}

#[test]
fn feed_forward_extension_tracks_too() {
    let p = AfsmcParams {
        variant: Variant::NominalFeedForward,
        ..AfsmcParams::default()
    };
    let o = run_voltage(
        &Scenario::harder(),
        &ArmParams::paper_default(),
        p,
        &RunOptions::default(),
    );
    // Measured: 1.747, 1.389, 1.527 mm.
    check("feed-forward, sinusoid", &o, [1.747, 1.389, 1.527]);
}

#[test]
fn full_current_feed_forward_chatters_as_the_linear_analysis_predicts() {
    // R_hat = R cancels the electrical damping: the ~130 rad/s mode is left
    // with zeta ~ 0.02 and the sampled loop limit-cycles between the supply
    // limits. Measured: command roughness 5.2 V, 81 % of steps saturated.
    let p = AfsmcParams {
        variant: Variant::NominalFeedForward,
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

/// Ten minutes of the path under the sinusoid: the adaptive parameters stay
/// strictly inside their boxes (sigma-modification, not the projection,
/// holds them), nothing turns non-finite, and the error does not drift.
fn long_scenario() -> Scenario {
    Scenario {
        duration: 600.0,
        ..Scenario::harder()
    }
}

#[test]
fn long_run_voltage_afsmc_stays_bounded() {
    let sc = long_scenario();
    let arm = ArmParams::paper_default();
    let d = AfsmcParams::default();
    let o = run_voltage(&sc, &arm, d, &RunOptions::default());
    assert!(o.failure.is_none(), "{:?}", o.failure);
    // Measured (examples/long_run.rs): max |theta| 4.698 of 10, max P
    // 0.0221 of 0.2, max |e| over t >= 2 s 2.67 mm.
    assert!(o.metrics.max_theta < 0.5 * d.theta_max, "{:?}", o.metrics);
    assert!(o.metrics.max_p < 0.5 * d.p_max[0], "{:?}", o.metrics);
    assert!(
        o.metrics.max_abs_error.amax() < 2.67e-3 * MARGIN,
        "{:?}",
        o.metrics
    );
    assert!(o.metrics.rms_error.iter().all(|v| v.is_finite()));
}

#[test]
fn long_run_torque_baseline_stays_bounded() {
    let sc = long_scenario();
    let arm = ArmParams::paper_default();
    let t = TorqueAfsmcParams::default();
    let o = run_torque(&sc, &arm, t, &RunOptions::default());
    assert!(o.failure.is_none(), "{:?}", o.failure);
    // Measured: max |theta| 84.9 of 150 N m, max |e| 2.35 mm.
    assert!(o.metrics.max_theta < 0.7 * t.theta_max, "{:?}", o.metrics);
    assert!(
        o.metrics.max_abs_error.amax() < 2.35e-3 * MARGIN,
        "{:?}",
        o.metrics
    );
}

#[test]
fn both_controllers_follow_the_quintic_move() {
    // Measured: voltage 3.029, 2.190, 3.091 mm; torque 1.208, 1.144,
    // 1.691 mm (max |e| over t >= 1 s, pulses).
    let sc = Scenario::point_to_point();
    let arm = ArmParams::paper_default();
    let v = run_voltage(&sc, &arm, AfsmcParams::default(), &RunOptions::default());
    let e = v.metrics.max_abs_error * 1e3;
    assert!(v.failure.is_none(), "{:?}", v.failure);
    for (i, m) in [3.029, 2.190, 3.091].iter().enumerate() {
        assert!(e[i] <= m * MARGIN, "voltage quintic axis {}: {e}", i + 1);
    }
    let t = run_torque(
        &sc,
        &arm,
        TorqueAfsmcParams::default(),
        &RunOptions::default(),
    );
    let e = t.metrics.max_abs_error * 1e3;
    assert!(t.failure.is_none(), "{:?}", t.failure);
    for (i, m) in [1.208, 1.144, 1.691].iter().enumerate() {
        assert!(e[i] <= m * MARGIN, "torque quintic axis {}: {e}", i + 1);
    }
}
