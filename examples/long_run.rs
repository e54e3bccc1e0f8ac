//! A long run (issue 3): 10 minutes of simulated time repeating the path
//! under the harder (sinusoid) disturbance, for each adaptation bounding of
//! the voltage AFSMC and for the baseline. Shows whether the adaptive
//! parameters stay bounded (below or at their box), whether anything turns
//! non-finite, and whether the error drifts: max |e| over the first minute
//! after the transient and over the last minute.
//!
//! `cargo run --release --example long_run` (about three minutes).

use afsmc::control::{AdaptationBounding, AfsmcParams, TorqueAfsmcParams};
use afsmc::experiment::{run_torque, run_voltage, RunOptions, RunOutcome, Scenario};
use afsmc::physics::ArmParams;

const DURATION: f64 = 600.0;

fn window_max(o: &RunOutcome, from: f64, to: f64) -> f64 {
    o.trace
        .iter()
        .filter(|s| s.t >= from && s.t < to)
        .map(|s| (s.x - s.xd).amax())
        .fold(0.0, f64::max)
}

fn report(name: &str, o: &RunOutcome) {
    let finite = o
        .trace
        .iter()
        .all(|s| s.x.iter().chain(s.command.iter()).all(|v| v.is_finite()));
    println!(
        "| {name} | {:.0} s | {} | {:.2} | {:.2} | {:.2} | {:.3} | {:.4} | {} |",
        o.t_end,
        o.failure.as_deref().unwrap_or("ok"),
        window_max(o, 2.0, 62.0) * 1e3,
        window_max(o, DURATION - 60.0, DURATION) * 1e3,
        o.metrics.max_abs_error.amax() * 1e3,
        o.metrics.max_theta,
        o.metrics.max_p,
        if finite { "yes" } else { "NO" }
    );
}

fn main() {
    let arm = ArmParams::paper_default();
    let sc = Scenario {
        name: "long, sinusoid",
        duration: DURATION,
        ..Scenario::harder()
    };
    let opts = RunOptions {
        record_every: 1,
        ..Default::default()
    };
    println!("| controller | simulated | status | max e, 2-62 s (mm) | max e, last 60 s (mm) | max e, all after 2 s (mm) | max abs theta | max P | all finite |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let d = AfsmcParams::default();
    for (name, adaptation) in [
        ("AFSMC, projection only", AdaptationBounding::Projection),
        ("AFSMC, dead zone 0.1 mm", AdaptationBounding::DeadZone),
        (
            "AFSMC, sigma-mod 0.1 1/s (default)",
            AdaptationBounding::SigmaModification,
        ),
    ] {
        let p = AfsmcParams { adaptation, ..d };
        report(name, &run_voltage(&sc, &arm, p, &opts));
    }
    let t = TorqueAfsmcParams::default();
    report(
        "torque baseline, sigma-mod 0.1 1/s (default)",
        &run_torque(&sc, &arm, t, &opts),
    );
    let pulses = Scenario {
        name: "long, pulses",
        duration: DURATION,
        ..Scenario::paper_default()
    };
    report(
        "AFSMC default, pulses",
        &run_voltage(&pulses, &arm, d, &opts),
    );
    report(
        "torque baseline default, pulses",
        &run_torque(&pulses, &arm, t, &opts),
    );
    println!("\nSigma-modification rate of the AFSMC (sinusoid / pulses):\n");
    println!("| sigma (1/s) | max e, 2-62 s (mm) | max e, last 60 s (mm) | max abs theta |");
    println!("|---|---|---|---|");
    for sigma in [0.01, 0.03, 0.1, 0.3] {
        let p = AfsmcParams { sigma, ..d };
        let a = run_voltage(&sc, &arm, p, &opts);
        let b = run_voltage(&pulses, &arm, p, &opts);
        println!(
            "| {sigma} | {:.2} / {:.2} | {:.2} / {:.2} | {:.2} / {:.2} |",
            window_max(&a, 2.0, 62.0) * 1e3,
            window_max(&b, 2.0, 62.0) * 1e3,
            window_max(&a, DURATION - 60.0, DURATION) * 1e3,
            window_max(&b, DURATION - 60.0, DURATION) * 1e3,
            a.metrics.max_theta,
            b.metrics.max_theta
        );
    }
    println!(
        "\nBoxes: AFSMC theta_max = {} m/s, P_max = {} m/s; baseline theta_max = {} N m. Rows without a scenario name: sinusoid.",
        d.theta_max, d.p_max[0], t.theta_max
    );
}
