//! What the plant integrator does inside the 10 s closed loop (voltage
//! AFSMC, default scenario), per integrator setting: internal steps and RHS
//! evaluations per 1 ms communication step, how they split between the
//! first internal step after the input jump and the rest, wall time of the
//! plant steps alone, and how far the tracking error moves from a tight run
//! (the closed-loop effect of the integration error). docs/performance.md.
//!
//! Run: `cargo run --release --example closed_loop_work`.

use afsmc::control::{Afsmc, AfsmcInputs, AfsmcParams};
use afsmc::experiment::Scenario;
use afsmc::physics::{
    Actuation, ArmParams, IntegratorSettings, Method, Plant, PlantInputs, StepStats,
};
use nalgebra::Vector3;
use std::time::{Duration, Instant};

struct Work {
    stats: StepStats,
    one_step: usize,
    plant_time: Duration,
    /// End-effector positions at every communication point.
    x: Vec<Vector3<f64>>,
}

fn run(method: Method) -> Work {
    let scenario = Scenario::paper_default();
    let arm = ArmParams::paper_default();
    let integrator = IntegratorSettings {
        method,
        h_max: 1e-3,
        max_steps: 100_000,
    };
    let config = scenario
        .plant_config(&arm, Actuation::Voltage, integrator)
        .unwrap();
    let mut plant = Plant::new(config.clone()).unwrap();
    let mut ctrl = Afsmc::new(AfsmcParams {
        reference: scenario.reference,
        ..Default::default()
    })
    .unwrap();
    let geometry = config.geometry();
    let h = scenario.control_period;
    let mut work = Work {
        stats: StepStats::default(),
        one_step: 0,
        plant_time: Duration::ZERO,
        x: Vec::with_capacity(scenario.steps() + 1),
    };
    for k in 0..scenario.steps() {
        let s = *plant.state();
        let x = geometry.forward(&s.q);
        work.x.push(x);
        let out = ctrl
            .step(
                k as f64 * h,
                h,
                &AfsmcInputs {
                    x,
                    q: s.q,
                    i: s.i,
                    ..Default::default()
                },
            )
            .unwrap();
        let t0 = Instant::now();
        let st = plant
            .step(
                &PlantInputs {
                    u: out.u,
                    ..Default::default()
                },
                h,
            )
            .unwrap();
        work.plant_time += t0.elapsed();
        work.stats.accepted += st.accepted;
        work.stats.rejected += st.rejected;
        work.stats.rhs_evaluations += st.rhs_evaluations;
        work.one_step += (st.accepted == 1 && st.rejected == 0) as usize;
    }
    work.x.push(geometry.forward(&plant.state().q));
    work
}

fn main() {
    let tol = |m: fn(f64, f64) -> Method, t: f64| m(t, t);
    let dopri = |r, a| Method::Dopri45 { rtol: r, atol: a };
    let bs23 = |r, a| Method::Bs23 { rtol: r, atol: a };
    let rosw = |r, a| Method::RosenbrockW { rtol: r, atol: a };
    let tsit5 = |r, a| Method::Tsit5 { rtol: r, atol: a };
    let reference = run(tol(dopri, 1e-12));
    let mut methods = vec![Method::Rk4 { substeps: 1 }, Method::Rk4 { substeps: 4 }];
    for t in [1e-5, 1e-6, 1e-7, 1e-8] {
        methods.push(tol(dopri, t));
    }
    for t in [1e-5, 1e-6, 1e-7, 1e-8] {
        methods.push(tol(tsit5, t));
    }
    for t in [1e-5, 1e-6] {
        methods.push(tol(bs23, t));
    }
    for t in [1e-4, 1e-5, 1e-6, 1e-7] {
        methods.push(tol(rosw, t));
    }
    println!("| method | internal steps / comm step | rejected / comm step | comm steps done in one internal step | RHS / comm step | plant wall / comm step (ns) | max abs X change vs DOPRI45 1e-12 (m) |");
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    for m in methods {
        // Best of 3 for the wall time; the counts are deterministic.
        let mut best = run(m);
        for _ in 0..2 {
            let w = run(m);
            if w.plant_time < best.plant_time {
                best = w;
            }
        }
        let n = best.x.len() as f64 - 1.0;
        let dx = best
            .x
            .iter()
            .zip(&reference.x)
            .map(|(a, b)| (a - b).amax())
            .fold(0.0f64, f64::max);
        println!(
            "| {m:?} | {:.2} | {:.3} | {:.1} % | {:.2} | {:.0} | {dx:.1e} |",
            (best.stats.accepted + best.stats.rejected) as f64 / n,
            best.stats.rejected as f64 / n,
            100.0 * best.one_step as f64 / n,
            best.stats.rhs_evaluations as f64 / n,
            best.plant_time.as_nanos() as f64 / n,
        );
    }
}
