//! Robustness beyond the paper (issue 3): both controllers, default tuning,
//! on a plant that differs from their nominal model, with a payload, with
//! measurement noise and with a one-step measurement delay. Each cell is the
//! max |e| per workspace axis (mm) for t >= 2 s under the default (pulses)
//! and the harder (sinusoid) disturbance, and in brackets the RMS change
//! of the command from one step to the next (V for the AFSMC, N m for the
//! baseline; the nominal loops stay below 0.1 V and 0.1 N m).
//!
//! `cargo run --release --example robustness` (about 20 s).

use afsmc::control::{AfsmcParams, TorqueAfsmcParams, Variant};
use afsmc::experiment::{
    run_torque, run_voltage, scale_friction, scale_mass_and_inertia, with_payload, Perturbations,
    RunOptions, RunOutcome, Scenario,
};
use afsmc::physics::ArmParams;

fn cell(o: &RunOutcome) -> String {
    match &o.failure {
        Some(f) => format!("failed: {f}"),
        None => {
            let e = o.metrics.max_abs_error * 1e3;
            format!(
                "{:.2} {:.2} {:.2} (du {:.2})",
                e[0], e[1], e[2], o.metrics.command_roughness
            )
        }
    }
}

struct Case {
    name: String,
    arm: ArmParams,
    opts: RunOptions,
}

fn scaled(f: impl Fn(&mut ArmParams)) -> ArmParams {
    let mut a = ArmParams::paper_default();
    f(&mut a);
    a
}

fn main() {
    let base = RunOptions::default();
    let mut cases = vec![Case {
        name: "nominal plant".into(),
        arm: ArmParams::paper_default(),
        opts: base,
    }];
    for k in [0.8, 1.2] {
        cases.push(Case {
            name: format!("plant R x {k}"),
            arm: scaled(|a| a.motors.resistance *= k),
            opts: base,
        });
        cases.push(Case {
            name: format!("plant Kb = Km x {k}"),
            arm: scaled(|a| {
                a.motors.kb *= k;
                a.motors.km *= k;
            }),
            opts: base,
        });
        cases.push(Case {
            name: format!("plant masses and inertias x {k}"),
            arm: scaled(|a| scale_mass_and_inertia(a, k)),
            opts: base,
        });
        cases.push(Case {
            name: format!("plant friction x {k}"),
            arm: scaled(|a| scale_friction(a, k)),
            opts: base,
        });
        cases.push(Case {
            name: format!("all of R, Kb, Km, L, masses, inertias, friction x {k}"),
            arm: scaled(|a| {
                a.motors.resistance *= k;
                a.motors.kb *= k;
                a.motors.km *= k;
                a.motors.inductance *= k;
                scale_mass_and_inertia(a, k);
                scale_friction(a, k);
            }),
            opts: base,
        });
    }
    for m in [0.5, 1.0] {
        cases.push(Case {
            name: format!("payload {m} kg"),
            arm: with_payload(&ArmParams::paper_default(), m),
            opts: base,
        });
    }
    let noisy = |p: Perturbations, name: &str| Case {
        name: name.into(),
        arm: ArmParams::paper_default(),
        opts: RunOptions {
            perturbations: p,
            ..base
        },
    };
    cases.push(noisy(
        Perturbations {
            noise_x: 1e-4,
            noise_i: 0.05,
            noise_q: 2e-4,
            noise_qd: 0.01,
            seed: 1,
            ..Default::default()
        },
        "noise: X 0.1 mm, I 50 mA, q 0.2 mrad, qd 0.01 rad/s (sd)",
    ));
    cases.push(noisy(
        Perturbations {
            noise_x: 1e-3,
            noise_i: 0.2,
            noise_q: 2e-3,
            noise_qd: 0.05,
            seed: 2,
            ..Default::default()
        },
        "noise x10 on X and q, x4 on I, x5 on qd",
    ));
    cases.push(noisy(
        Perturbations {
            one_step_delay: true,
            ..Default::default()
        },
        "one-step (1 ms) measurement delay",
    ));

    println!("| case | voltage AFSMC (paper's law), pulses | voltage AFSMC (paper's law), sinusoid | feed-forward extension, sinusoid | torque baseline, pulses | torque baseline, sinusoid |");
    println!("|---|---|---|---|---|---|");
    let mf = AfsmcParams {
        variant: Variant::NominalFeedForward,
        ..AfsmcParams::default()
    };
    for c in &cases {
        let v1 = run_voltage(
            &Scenario::paper_default(),
            &c.arm,
            AfsmcParams::default(),
            &c.opts,
        );
        let v2 = run_voltage(&Scenario::harder(), &c.arm, AfsmcParams::default(), &c.opts);
        let v3 = run_voltage(&Scenario::harder(), &c.arm, mf, &c.opts);
        let t1 = run_torque(
            &Scenario::paper_default(),
            &c.arm,
            TorqueAfsmcParams::default(),
            &c.opts,
        );
        let t2 = run_torque(
            &Scenario::harder(),
            &c.arm,
            TorqueAfsmcParams::default(),
            &c.opts,
        );
        println!(
            "| {} | {} | {} | {} | {} | {} |",
            c.name,
            cell(&v1),
            cell(&v2),
            cell(&v3),
            cell(&t1),
            cell(&t2)
        );
    }
}
