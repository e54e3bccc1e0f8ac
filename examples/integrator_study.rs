//! Integrator choice by measurement: work per 1 ms communication step (RHS
//! evaluations and wall time) against the error of q and I relative to the
//! scipy Radau reference of the same equations (tests/python/
//! radau_reference.py, rtol 1e-11, atol 1e-12), for RK4 with n sub-steps and
//! Dormand-Prince 5(4) at several tolerances, and for the friction models
//! and regularisation scales v_eps (the reference uses the same friction, so
//! each row measures integration error only).
//!
//! Run: `AFSMC_PYTHON=.venv/bin/python cargo run --release --example integrator_study`
//! (add `-- quick` for the default friction only). References are cached in
//! target/integrator_study/ keyed by the full request, so a rerun with the
//! same cases costs only the Rust runs.

#[path = "../tests/common/mod.rs"]
mod common;

use afsmc::physics::{FrictionModel, IntegratorSettings, Method, PlantConfig};
use common::{max_errors, open_loop_cases, run_python, OpenLoop};
use std::path::Path;
use std::time::Instant;

fn reference(
    case: &OpenLoop,
    friction: (FrictionModel, f64),
    rtol: f64,
    atol: f64,
) -> serde_json::Value {
    let mut c = OpenLoop {
        config: case.config.clone(),
        ..*case
    };
    c.config.arm.friction.model = friction.0;
    c.config.arm.friction.v_eps = friction.1;
    let request = c.reference_request(rtol, atol);
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/integrator_study");
    std::fs::create_dir_all(&dir).unwrap();
    let tag = format!("{}_{:?}_{:e}_{:e}", case.name, friction.0, friction.1, rtol)
        .replace([' ', '(', ')', '='], "_");
    let file = dir.join(format!("{tag}.json"));
    if let Ok(text) = std::fs::read_to_string(&file) {
        let cached: serde_json::Value = serde_json::from_str(&text).unwrap();
        if cached["request"] == request {
            return cached["answer"].clone();
        }
    }
    let t = Instant::now();
    let answer = run_python("radau_reference.py", &tag, &request);
    eprintln!(
        "  reference {tag}: {:.1} s, nfev {}",
        t.elapsed().as_secs_f64(),
        answer["nfev"]
    );
    let both = serde_json::json!({"request": request, "answer": answer});
    std::fs::write(&file, serde_json::to_string(&both).unwrap()).unwrap();
    answer
}

fn settings(method: Method) -> IntegratorSettings {
    IntegratorSettings {
        method,
        h_max: 1e-3,
        max_steps: 100_000,
    }
}

fn label(m: &Method) -> String {
    match m {
        Method::Rk4 { substeps } => format!("RK4 x{substeps}"),
        Method::Dopri45 { rtol, atol } if rtol == atol => format!("DOPRI45 tol {rtol:.0e}"),
        Method::Dopri45 { rtol, atol } => format!("DOPRI45 rtol {rtol:.0e} atol {atol:.0e}"),
    }
}

/// Best-of-n wall time of one run, ns per 1 ms step (the first run also
/// returns the trajectory and the RHS count).
fn measure(
    case: &OpenLoop,
    s: IntegratorSettings,
    friction: (FrictionModel, f64),
) -> (Option<(Vec<afsmc::physics::JointState>, u64)>, f64) {
    let steps = (case.duration / common::COMM_STEP).round();
    let mut best = f64::INFINITY;
    let mut first = None;
    for _ in 0..3 {
        let t = Instant::now();
        let r = std::panic::catch_unwind(|| case.run_plant(s, Some(friction)));
        let ns = t.elapsed().as_secs_f64() * 1e9 / steps;
        match r {
            Ok(r) => {
                best = best.min(ns);
                first.get_or_insert(r);
            }
            Err(_) => return (None, f64::NAN),
        }
    }
    (first, best)
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let methods = [
        Method::Rk4 { substeps: 1 },
        Method::Rk4 { substeps: 2 },
        Method::Rk4 { substeps: 3 },
        Method::Rk4 { substeps: 4 },
        Method::Rk4 { substeps: 8 },
        Method::Rk4 { substeps: 16 },
        Method::Dopri45 {
            rtol: 1e-5,
            atol: 1e-5,
        },
        Method::Dopri45 {
            rtol: 1e-6,
            atol: 1e-6,
        },
        Method::Dopri45 {
            rtol: 1e-7,
            atol: 1e-7,
        },
        Method::Dopri45 {
            rtol: 1e-8,
            atol: 1e-8,
        },
        Method::Dopri45 {
            rtol: 1e-10,
            atol: 1e-10,
        },
    ];
    let default_friction = {
        let f = PlantConfig::default().arm.friction;
        (f.model, f.v_eps)
    };
    let mut frictions = vec![default_friction];
    if !quick {
        for v in [3e-3, 1e-2, 3e-2, 1e-1, 1e-3] {
            if (FrictionModel::Tanh, v) != default_friction {
                frictions.push((FrictionModel::Tanh, v));
            }
        }
        frictions.push((FrictionModel::Saturated, 1e-2));
    }
    let cases = open_loop_cases();
    println!("| friction | method | RHS / step | ns / step | max abs q err (rad) | max abs I err (A) | worst case (q) |");
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    for &friction in &frictions {
        let refs: Vec<_> = cases
            .iter()
            .map(|c| {
                // rtol 1e-10 agrees with 1e-11 to ~1e-13 (row below) and
                // halves the cost of the friction variants' references.
                if friction == default_friction {
                    reference(c, friction, 1e-11, 1e-12)
                } else {
                    reference(c, friction, 1e-10, 1e-11)
                }
            })
            .collect();
        if friction == default_friction {
            // The reference's own error: the same runs at rtol 1e-10.
            let (mut eq, mut ei) = (0.0f64, 0.0f64);
            for (c, r) in cases.iter().zip(&refs) {
                let coarse = reference(c, friction, 1e-10, 1e-11);
                for k in 0..c.segments() {
                    let d = |key: &str| {
                        (common::vec3(&coarse[key][k]) - common::vec3(&r[key][k])).amax()
                    };
                    eq = eq.max(d("q"));
                    ei = ei.max(d("i"));
                }
            }
            println!(
                "| {:?} {:.0e} | Radau rtol 1e-10 vs 1e-11 | | | {eq:.1e} | {ei:.1e} | |",
                friction.0, friction.1
            );
        }
        for m in &methods {
            let (mut eq, mut ei, mut worst) = (0.0f64, 0.0f64, "");
            let (mut evals, mut steps, mut ns_total) = (0u64, 0.0, 0.0);
            let mut failed = false;
            for (c, r) in cases.iter().zip(&refs) {
                let (run, ns) = measure(c, settings(*m), friction);
                let Some((run, ev)) = run else {
                    failed = true;
                    break;
                };
                let n = (c.duration / common::COMM_STEP).round();
                let (q, i) = max_errors(&run, r);
                let (q, i) = (
                    if q.is_nan() { f64::INFINITY } else { q },
                    if i.is_nan() { f64::INFINITY } else { i },
                );
                if q > eq {
                    worst = c.name;
                }
                eq = eq.max(q);
                ei = ei.max(i);
                evals += ev;
                steps += n;
                ns_total += ns * n;
            }
            if failed {
                println!(
                    "| {:?} {:.0e} | {} | | | failed (diverged or step limit) | | |",
                    friction.0,
                    friction.1,
                    label(m)
                );
                continue;
            }
            println!(
                "| {:?} {:.0e} | {} | {:.1} | {:.0} | {eq:.1e} | {ei:.1e} | {worst} |",
                friction.0,
                friction.1,
                label(m),
                evals as f64 / steps,
                ns_total / steps,
            );
        }
    }
}
