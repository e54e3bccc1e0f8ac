//! What limits the voltage AFSMC on this plant (docs/control.md):
//! the linearised inner (current/velocity) loop per joint, then closed-loop
//! sweeps on the Rust plant over the nominal resistance R_hat/R, the error
//! gain alpha, the fuzzy adaptation rate gamma1, the control period and the
//! variant. Every run: 10 s of the experiment's path, metrics for t >= 2 s.
//!
//! `cargo run --release --example voltage_loop_study` (about a minute).
//! The tables it prints are in docs/control.md. The study is of the
//! current feed-forward extension (variant 1), where R_hat matters; where
//! a table compares both variants it says so.

use afsmc::control::{AfsmcParams, BoundLaw, Variant};
use afsmc::experiment::{accurate_integrator, run_voltage, RunOptions, Scenario};
use afsmc::physics::{ArmParams, Geometry, IntegratorSettings, Method};
use nalgebra::Vector3;

/// A run is called chattering when the command changes by more than this
/// RMS from one step to the next (V): smooth runs stay below 0.4 V, limit
/// cycles between the supply limits reach 3-6 V.
const CHATTER_DU: f64 = 1.0;

fn classify(o: &afsmc::experiment::RunOutcome) -> String {
    let m = &o.metrics;
    if o.failure.is_some() {
        "diverged".into()
    } else if m.command_roughness > CHATTER_DU {
        format!(
            "chatter {:.0} mm, du {:.1} V, sat {:.0} %",
            m.max_abs_error.amax() * 1e3,
            m.command_roughness,
            m.saturated_fraction * 100.0
        )
    } else {
        format!("{:.2} mm", m.max_abs_error.amax() * 1e3)
    }
}

/// The study was made on the current feed-forward extension (variant 1),
/// where R_hat matters; its tables in docs/control.md are that variant's.
fn extension() -> AfsmcParams {
    AfsmcParams {
        variant: Variant::NominalFeedForward,
        ..AfsmcParams::default()
    }
}

fn run(p: AfsmcParams, sc: &Scenario, opts: &RunOptions) -> afsmc::experiment::RunOutcome {
    run_voltage(sc, &ArmParams::paper_default(), p, opts)
}

fn with_ratio(ratio: f64, alpha: f64, gamma1: f64) -> AfsmcParams {
    AfsmcParams {
        r_hat: Vector3::repeat(ratio * 2.03),
        alpha: Vector3::repeat(alpha),
        gamma1,
        ..extension()
    }
}

fn linear_analysis() {
    let arm = ArmParams::paper_default();
    let sc = Scenario::paper_default();
    let g = Geometry {
        d1: 0.5,
        a2: 0.5,
        a3: 0.5,
    };
    let q0 = sc.initial_state(&g).unwrap().q;
    let d = arm
        .links
        .rigid_body_terms(&q0, &Vector3::zeros(), arm.g)
        .mass;
    println!("\n## Linearised inner loop at q0 = IK(Xd(0)) + offset");
    println!("L J s^2 + (L b - (R_hat - R) J) s + (Km Kb / r^2 - (R_hat - R) b), J = D_ii + Jm/r^2, b = Bm/r^2 + Fv\n");
    println!("| R_hat/R | joint | J (kg m^2) | poles (1/s) | zeta | slowest pole (1/s) |");
    println!("|---|---|---|---|---|---|");
    let m = &arm.motors;
    for ratio in [0.0, 0.25, 0.5, 0.6, 0.75, 0.9, 1.0, 1.1] {
        for j in 0..3 {
            let jj = d[(j, j)] + m.jm[j] / (m.gear[j] * m.gear[j]);
            let b = m.bm[j] / (m.gear[j] * m.gear[j]) + arm.friction.fv[j];
            let dr = (ratio - 1.0) * m.resistance[j];
            let (a2, a1, a0) = (
                m.inductance[j] * jj,
                m.inductance[j] * b - dr * jj,
                m.km[j] * m.kb[j] / (m.gear[j] * m.gear[j]) - dr * b,
            );
            let disc = a1 * a1 - 4.0 * a2 * a0;
            let (poles, slowest) = if disc >= 0.0 {
                let r1 = (-a1 + disc.sqrt()) / (2.0 * a2);
                let r2 = (-a1 - disc.sqrt()) / (2.0 * a2);
                (format!("{r1:.0}, {r2:.0}"), r1.max(r2))
            } else {
                let re = -a1 / (2.0 * a2);
                let im = (-disc).sqrt() / (2.0 * a2);
                (format!("{re:.0} +- {im:.0}i"), re)
            };
            let zeta = a1 / (2.0 * (a2 * a0).sqrt());
            println!(
                "| {ratio} | {} | {jj:.3} | {poles} | {zeta:.3} | {slowest:.0} |",
                j + 1
            );
        }
    }
}

/// The dominant oscillation of each joint's voltage in a chattering run:
/// zero crossings of u_j minus its 50 ms moving mean, over t in [2, 10] s.
fn limit_cycle() {
    println!("\n## Limit cycle with the full current feed-forward (undisturbed)\n");
    println!("| R_hat/R | joint | oscillation of u_j (rad/s) | RMS of u_j - mean (V) |");
    println!("|---|---|---|---|");
    for ratio in [0.9, 1.0] {
        let o = run(
            with_ratio(ratio, 20.0, 3000.0),
            &Scenario::undisturbed(),
            &RunOptions {
                record_every: 1,
                ..RunOptions::default()
            },
        );
        let tr: Vec<_> = o.trace.iter().filter(|s| s.t >= 2.0).collect();
        for j in 0..3 {
            let u: Vec<f64> = tr.iter().map(|s| s.command[j]).collect();
            let w = 25;
            let mut crossings = 0;
            let mut sq = 0.0;
            let mut last = 0.0;
            let mut n = 0;
            for k in w..u.len() - w {
                let mean = u[k - w..k + w].iter().sum::<f64>() / (2 * w) as f64;
                let d = u[k] - mean;
                if d * last < 0.0 {
                    crossings += 1;
                }
                if d != 0.0 {
                    last = d;
                }
                sq += d * d;
                n += 1;
            }
            let span = n as f64 * 1e-3;
            let omega = std::f64::consts::PI * crossings as f64 / span;
            println!(
                "| {ratio} | {} | {omega:.0} | {:.2} |",
                j + 1,
                (sq / n as f64).sqrt()
            );
        }
    }
}

fn main() {
    linear_analysis();
    limit_cycle();
    let opts = RunOptions::default();
    let harder = Scenario::harder();
    let pulses = Scenario::paper_default();

    for gamma1 in [0.0, 3000.0] {
        println!("\n## R_hat/R x alpha, gamma1 = {gamma1}: max |e| over axes, t >= 2 s, harder (sinusoid) / default (pulses)\n");
        let alphas = [5.0, 10.0, 20.0, 40.0];
        println!(
            "| R_hat/R | {} |",
            alphas.map(|a| format!("alpha = {a}")).join(" | ")
        );
        println!("|---|{}", "---|".repeat(alphas.len()));
        for ratio in [0.0, 0.25, 0.5, 0.6, 0.75, 0.9, 1.0, 1.1] {
            let cells: Vec<String> = alphas
                .iter()
                .map(|&a| {
                    let p = with_ratio(ratio, a, gamma1);
                    format!(
                        "{} / {}",
                        classify(&run(p, &harder, &opts)),
                        classify(&run(p, &pulses, &opts))
                    )
                })
                .collect();
            println!("| {ratio} | {} |", cells.join(" | "));
        }
    }

    println!(
        "\n## Fuzzy adaptation rate gamma1 (defaults otherwise): harder / default / undisturbed\n"
    );
    println!("| gamma1 | nominal feed-forward | model-free (eq. 25) |");
    println!("|---|---|---|");
    for gamma1 in [0.0, 300.0, 1000.0, 3000.0, 10000.0, 30000.0] {
        let mut cells = Vec::new();
        for variant in [Variant::NominalFeedForward, Variant::ModelFree] {
            let p = AfsmcParams {
                gamma1,
                variant,
                ..extension()
            };
            cells.push(format!(
                "{} / {} / {}",
                classify(&run(p, &harder, &opts)),
                classify(&run(p, &pulses, &opts)),
                classify(&run(p, &Scenario::undisturbed(), &opts))
            ));
        }
        println!("| {gamma1} | {} |", cells.join(" | "));
    }

    println!("\n## Control period h (defaults otherwise): harder / default\n");
    println!("| h (ms) | nominal feed-forward | model-free |");
    println!("|---|---|---|");
    for h in [0.25e-3, 0.5e-3, 1e-3, 2e-3, 5e-3] {
        let mut cells = Vec::new();
        for variant in [Variant::NominalFeedForward, Variant::ModelFree] {
            let p = AfsmcParams {
                variant,
                ..extension()
            };
            let sh = Scenario {
                control_period: h,
                ..harder
            };
            let sp = Scenario {
                control_period: h,
                ..pulses
            };
            cells.push(format!(
                "{} / {}",
                classify(&run(p, &sh, &opts)),
                classify(&run(p, &sp, &opts))
            ));
        }
        println!("| {} | {} |", h * 1e3, cells.join(" | "));
    }

    println!("\n## Switching term (mu, gamma) and bound law at the default: harder / default\n");
    println!("| mu (m/s) | gamma (1/m) | result |");
    println!("|---|---|---|");
    let abs_law = AfsmcParams {
        p_law: BoundLaw::Abs,
        ..extension()
    };
    println!(
        "| 0.2, P' = gamma2 abs(S) (paper) | 300 | {} / {} |",
        classify(&run(abs_law, &harder, &opts)),
        classify(&run(abs_law, &pulses, &opts))
    );
    // P at its bound from the start: the largest switching slope the
    // adaptation can reach, gamma (P_max + mu).
    let at_bound = AfsmcParams {
        p0: extension().p_max,
        gamma2: 0.0,
        ..extension()
    };
    println!(
        "| 0.2 with P fixed at P_max = 0.2 | 300 | {} / {} |",
        classify(&run(at_bound, &harder, &opts)),
        classify(&run(at_bound, &pulses, &opts))
    );
    for (mu, gamma) in [
        (0.05, 300.0),
        (0.2, 100.0),
        (0.2, 300.0),
        (0.2, 1000.0),
        (0.5, 300.0),
        (1.0, 300.0),
    ] {
        let p = AfsmcParams {
            mu: Vector3::repeat(mu),
            gamma,
            ..extension()
        };
        println!(
            "| {mu} | {gamma} | {} / {} |",
            classify(&run(p, &harder, &opts)),
            classify(&run(p, &pulses, &opts))
        );
    }

    println!("\n## Plant integrator check at the default (harder): max |e| per axis, mm\n");
    println!("| integrator | e_x | e_y | e_z | status |");
    println!("|---|---|---|---|---|");
    let tight = IntegratorSettings {
        method: Method::Dopri45 {
            rtol: 1e-11,
            atol: 1e-11,
        },
        h_max: 2.5e-4,
        max_steps: 1_000_000,
    };
    for (name, integ) in [
        (
            "DOPRI45 rtol = atol = 1e-9 (experiments)",
            accurate_integrator(),
        ),
        ("DOPRI45 1e-11, h_max 0.25 ms", tight),
        (
            "RK4, 10 substeps per ms",
            IntegratorSettings {
                method: Method::Rk4 { substeps: 10 },
                h_max: 1e-3,
                max_steps: 100,
            },
        ),
        (
            "RK4, 1 substep per ms (too coarse: shows the check can see a difference)",
            IntegratorSettings {
                method: Method::Rk4 { substeps: 1 },
                h_max: 1e-3,
                max_steps: 100,
            },
        ),
    ] {
        let o = run(
            extension(),
            &harder,
            &RunOptions {
                integrator: integ,
                ..opts
            },
        );
        let e = o.metrics.max_abs_error * 1e3;
        let status = o.failure.as_deref().unwrap_or("ok").to_string();
        println!(
            "| {name} | {:.6} | {:.6} | {:.6} | {status} |",
            e[0], e[1], e[2]
        );
    }
}
