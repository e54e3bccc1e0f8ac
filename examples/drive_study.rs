//! The paper's comparison like for like (docs/control.md, "The baseline on
//! the voltage-driven motors"): the torque baseline through the plant's
//! drives (actuation 3: PI current loop; 4: open-loop voltage) against the
//! voltage AFSMC on the same motors, supply and voltage disturbance.
//!
//! Tables: the baseline's error against the current loop's bandwidth; both
//! controllers against the supply limit, the disturbance's size and a
//! common scale of their gains. The one tuning rule for both controllers:
//! each controller's command limit is the one its supply implies (AFSMC
//! `u_max` = the supply, baseline `tau_max` = the stall torque
//! `(Km/r) u_max / R`); gains change only by the same factor for both.
//! Every cell is the worst axis's max |e| for t >= 2 s (mm); "x" columns
//! are baseline / AFSMC.
//!
//! `cargo run --release --example drive_study` (about a minute).

use afsmc::control::{AfsmcParams, TorqueAfsmcParams, Variant};
use afsmc::experiment::{run_torque_on, run_voltage, RunOptions, RunOutcome, Scenario};
use afsmc::physics::{Actuation, ArmParams, DriveParams};
use nalgebra::Vector3;

fn worst(o: &RunOutcome) -> f64 {
    if o.failure.is_some() {
        f64::INFINITY
    } else {
        o.metrics.max_abs_error.amax() * 1e3
    }
}

fn cell(o: &RunOutcome) -> String {
    match &o.failure {
        Some(_) => "failed".into(),
        None if o.metrics.command_roughness > 1.0 => {
            format!("{:.2} (chatter)", worst(o))
        }
        None => format!("{:.2}", worst(o)),
    }
}

/// The four loops of one setting: AFSMC, baseline ideal / current /
/// open-loop voltage drive.
struct Setting {
    arm: ArmParams,
    scenario: Scenario,
    afsmc: AfsmcParams,
    baseline: TorqueAfsmcParams,
    drive: DriveParams,
}

impl Setting {
    fn new(u_max: f64, scenario: Scenario) -> Self {
        let mut arm = ArmParams::paper_default();
        arm.u_max = u_max;
        // The rule: each controller's limit is its supply's. The study's
        // AFSMC is the feed-forward extension (its tables in
        // docs/control.md); docs/claims.md sets the paper's law against the
        // drives.
        let afsmc = AfsmcParams {
            u_max,
            variant: Variant::NominalFeedForward,
            ..Default::default()
        };
        let baseline = TorqueAfsmcParams {
            tau_max: arm.tau_max(),
            ..Default::default()
        };
        Setting {
            drive: DriveParams::nominal(&arm.motors),
            arm,
            scenario,
            afsmc,
            baseline,
        }
    }

    fn opts(&self) -> RunOptions {
        RunOptions {
            drive: Some(self.drive),
            ..Default::default()
        }
    }

    fn voltage(&self) -> RunOutcome {
        run_voltage(&self.scenario, &self.arm, self.afsmc, &self.opts())
    }

    fn baseline(&self, a: Actuation) -> RunOutcome {
        run_torque_on(&self.scenario, &self.arm, a, self.baseline, &self.opts())
    }

    /// `| AFSMC | ideal | current | open-loop | worst ratio |`.
    fn row(&self) -> (String, f64) {
        let v = self.voltage();
        let b: Vec<RunOutcome> = [
            Actuation::Torque,
            Actuation::CurrentDrive,
            Actuation::VoltageDrive,
        ]
        .iter()
        .map(|&a| self.baseline(a))
        .collect();
        let ratio = worst(&b[1]).max(worst(&b[2])) / worst(&v);
        (
            format!(
                "{} | {} | {} | {} | {:.2}",
                cell(&v),
                cell(&b[0]),
                cell(&b[1]),
                cell(&b[2]),
                ratio
            ),
            ratio,
        )
    }
}

/// The heading and column heads of a comparison table.
fn header(title: &str, first: &str) {
    println!("### {title}\n");
    println!("| {first} | AFSMC | baseline, ideal torque | baseline, current drive 1 kHz | baseline, open-loop voltage | worst drive / AFSMC |");
    println!("| --- | --- | --- | --- | --- | --- |");
}

fn scenarios() -> [Scenario; 2] {
    [Scenario::paper_default(), Scenario::harder()]
}

fn main() {
    let mut largest = (0.0f64, String::new());
    let mut note = |ratio: f64, what: String| {
        if ratio > largest.0 {
            largest = (ratio, what);
        }
    };

    println!("### Current-loop bandwidth (supply 40 V, disturbance 25 % of it)\n");
    println!("| drive_bandwidth (Hz) | default (pulses): x, y, z (mm) | harder (sinusoid) | undisturbed |");
    println!("| --- | --- | --- | --- |");
    for f in [100.0, 200.0, 500.0, 1000.0, 2000.0, 5000.0] {
        let cells: Vec<String> = [
            Scenario::paper_default(),
            Scenario::harder(),
            Scenario::undisturbed(),
        ]
        .into_iter()
        .map(|sc| {
            let mut s = Setting::new(40.0, sc);
            s.drive.bandwidth = Vector3::repeat(f);
            let o = s.baseline(Actuation::CurrentDrive);
            match &o.failure {
                Some(_) => "failed".into(),
                None => {
                    let e = o.metrics.max_abs_error * 1e3;
                    format!("{:.2}, {:.2}, {:.2}", e[0], e[1], e[2])
                }
            }
        })
        .collect();
        println!("| {f:.0} | {} |", cells.join(" | "));
    }
    println!();

    for sc in scenarios() {
        header(
            &format!("Supply limit, {} (disturbance 25 % of the supply)", sc.name),
            "u_max (V)",
        );
        for u_max in [40.0, 30.0, 20.0, 15.0, 12.0, 10.0] {
            let (row, ratio) = Setting::new(u_max, sc).row();
            note(ratio, format!("{}, u_max = {u_max} V", sc.name));
            println!("| {u_max:.0} | {row} |");
        }
        println!();
    }

    for sc in scenarios() {
        header(
            &format!("Disturbance size, {} (supply 40 V)", sc.name),
            "dist_fraction",
        );
        for frac in [0.25, 0.5, 0.75, 1.0] {
            let (row, ratio) = Setting::new(
                40.0,
                Scenario {
                    dist_fraction: frac,
                    ..sc
                },
            )
            .row();
            note(ratio, format!("{}, dist_fraction = {frac}", sc.name));
            println!("| {frac} | {row} |");
        }
        println!();
    }

    for sc in scenarios() {
        header(
            &format!(
                "Both controllers' gains scaled alike, {} (supply 40 V)",
                sc.name
            ),
            "gain scale",
        );
        for k in [0.25, 0.5, 1.0] {
            let mut s = Setting::new(40.0, sc);
            // Feedback and adaptation gains of each law, by the same factor.
            s.afsmc.alpha *= k;
            s.afsmc.gamma1 *= k;
            s.afsmc.gamma2 *= k;
            s.baseline.lambda *= k;
            s.baseline.k_d *= k;
            s.baseline.w *= k;
            s.baseline.gamma_theta *= k;
            let (row, ratio) = s.row();
            note(ratio, format!("{}, gains x {k}", sc.name));
            println!("| {k} | {row} |");
        }
        println!();
    }

    for sc in scenarios() {
        header(
            &format!(
                "Drive nominal off the motor, {} (supply 40 V; drive_R, drive_L = factor x R, L)",
                sc.name
            ),
            "factor",
        );
        for f in [0.5, 0.8, 1.25, 2.0] {
            let mut s = Setting::new(40.0, sc);
            s.drive.resistance *= f;
            s.drive.inductance *= f;
            let (row, ratio) = s.row();
            note(ratio, format!("{}, drive nominal x {f}", sc.name));
            println!("| {f} | {row} |");
        }
        println!();
    }
    println!(
        "Largest ratio of the baseline through a drive to the AFSMC over these tables: {:.2} ({})",
        largest.0, largest.1
    );

    // The experiment's plant integrator (DOPRI45 1e-9) is accurate enough
    // for the drive rows too: tightened to 1e-11 and 0.25 ms the errors
    // change by (m):
    println!("\n| drive | scenario | largest change of max abs e, DOPRI45 1e-9 to 1e-11 (m) |");
    println!("| --- | --- | --- |");
    for sc in scenarios() {
        for a in [Actuation::CurrentDrive, Actuation::VoltageDrive] {
            let s = Setting::new(40.0, sc);
            let base = s.baseline(a);
            let mut opts = s.opts();
            opts.integrator.method = afsmc::physics::Method::Dopri45 {
                rtol: 1e-11,
                atol: 1e-11,
            };
            opts.integrator.h_max = 2.5e-4;
            opts.integrator.max_steps = 1_000_000;
            let tight = run_torque_on(&s.scenario, &s.arm, a, s.baseline, &opts);
            let d = (base.metrics.max_abs_error - tight.metrics.max_abs_error).amax();
            println!("| {a:?} | {} | {d:.1e} |", sc.name);
        }
    }
}
