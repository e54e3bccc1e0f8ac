//! Integrator choice by measurement: work per 1 ms communication step (RHS
//! evaluations and wall time) against the error of q and I relative to the
//! scipy Radau reference of the same equations (tests/python/
//! radau_reference.py, rtol 1e-11, atol 1e-12), for RK4 with n sub-steps,
//! Dormand-Prince 5(4) and Bogacki-Shampine 3(2) at several tolerances, and for the friction models
//! and regularisation scales v_eps (the reference uses the same friction, so
//! each row measures integration error only).
//!
//! Run: `AFSMC_PYTHON=.venv/bin/python cargo run --release --example integrator_study`
//! (add `-- quick` for the default friction only, `-- sharp` for the default
//! and v_eps = 1e-3, `-- stiffness` for the
//! stiffness table only, `-- sensitivity` for the model change of the
//! friction regularisation only, `-- drives` for the drive modes of
//! actuation 3 and 4, docs/physics.md section 8). References are cached in
//! target/integrator_study/ keyed by the full request, so a rerun with the
//! same cases costs only the Rust runs.

#[path = "../tests/common/mod.rs"]
mod common;

use afsmc::physics::{FrictionModel, IntegratorSettings, Method, PlantConfig};
use common::{drive_open_loop_cases, max_errors, open_loop_cases, run_python, OpenLoop};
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
        Method::Bs23 { rtol, atol } if rtol == atol => format!("BS23 tol {rtol:.0e}"),
        Method::Bs23 { rtol, atol } => format!("BS23 rtol {rtol:.0e} atol {atol:.0e}"),
        Method::RosenbrockW { rtol, atol } if rtol == atol => format!("ROS34PW2 tol {rtol:.0e}"),
        Method::Tsit5 { rtol, atol } if rtol == atol => format!("Tsit5 tol {rtol:.0e}"),
        Method::Tsit5 { rtol, atol } => format!("Tsit5 rtol {rtol:.0e} atol {atol:.0e}"),
        Method::RosenbrockW { rtol, atol } => {
            format!("ROS34PW2 rtol {rtol:.0e} atol {atol:.0e}")
        }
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

/// Stiffness at rest: the largest |eigenvalue| of the RHS Jacobian (central
/// differences) at qd = 0 over a grid of arm configurations, per v_eps; RK4
/// is stable for h |lambda| < 2.78 on the negative real axis.
fn stiffness_table(vs: &[f64]) {
    use afsmc::physics::{JointState, Plant, PlantInputs};
    use nalgebra::{SMatrix, Vector3};
    println!(
        "| v_eps (rad/s) | max abs eigenvalue at rest (1/s) | where (q) | RK4 stable h (ms) |"
    );
    println!("| --- | --- | --- | --- |");
    for &v in vs {
        let mut c = PlantConfig::default();
        c.arm.friction.v_eps = v;
        c.disturbance = afsmc::physics::DisturbanceProfile::None;
        let plant = Plant::new(c).unwrap();
        let inputs = PlantInputs::default();
        let (mut worst, mut at) = (0.0f64, Vector3::zeros());
        for a in 0..12 {
            for b in 0..12 {
                let q = Vector3::new(
                    0.0,
                    -1.5 + 3.0 * a as f64 / 11.0,
                    -3.0 + 6.0 * b as f64 / 11.0,
                );
                let z = JointState {
                    q,
                    qd: Vector3::zeros(),
                    i: Vector3::zeros(),
                }
                .to_vector();
                let mut jac = SMatrix::<f64, 9, 9>::zeros();
                for k in 0..9 {
                    let e = 1e-7 * (1.0 + z[k].abs());
                    let mut zp = z;
                    let mut zm = z;
                    zp[k] += e;
                    zm[k] -= e;
                    let col = (plant.derivative(0.0, &zp, &inputs)
                        - plant.derivative(0.0, &zm, &inputs))
                        / (2.0 * e);
                    jac.set_column(k, &col);
                }
                let lam = jac
                    .complex_eigenvalues()
                    .iter()
                    .fold(0.0f64, |m, l| m.max(l.norm()));
                if lam > worst {
                    worst = lam;
                    at = q;
                }
            }
        }
        println!(
            "| {v:.0e} | {worst:.3e} | ({:.2}, {:.2}, {:.2}) | {:.3} |",
            at[0],
            at[1],
            at[2],
            2.78 / worst * 1e3
        );
    }
    println!();
}

/// What the regularisation does to the physics: the trajectories of the
/// open-loop cases for each friction variant against the sharpest one
/// (tanh, v_eps = 1e-3 rad/s), all at DOPRI45 tol 1e-10 (integration error
/// ~1e-10 rad, see the main table), so the differences are model changes.
fn sensitivity_table(variants: &[(FrictionModel, f64)]) {
    let tight = settings(Method::Dopri45 {
        rtol: 1e-10,
        atol: 1e-10,
    });
    let cases = open_loop_cases();
    let sharp: Vec<_> = cases
        .iter()
        .map(|c| c.run_plant(tight, Some((FrictionModel::Tanh, 1e-3))).0)
        .collect();
    println!(
        "| friction | max abs q change vs tanh 1e-3 (rad) | max abs I change (A) | worst case |"
    );
    println!("| --- | --- | --- | --- |");
    for &f in variants {
        let (mut eq, mut ei, mut worst) = (0.0f64, 0.0f64, "");
        for (c, s) in cases.iter().zip(&sharp) {
            let run = c.run_plant(tight, Some(f)).0;
            for (a, b) in run.iter().zip(s) {
                let dq = (a.q - b.q).amax();
                if dq > eq {
                    eq = dq;
                    worst = c.name;
                }
                ei = ei.max((a.i - b.i).amax());
            }
        }
        println!("| {:?} {:.0e} | {eq:.2e} | {ei:.2e} | {worst} |", f.0, f.1);
    }
    println!();
}

/// The open-loop comparison per case over the full durations: the default
/// integrator and a tight one (DOPRI45 tol 1e-12) against Radau at rtol
/// 1e-11.
fn per_case_table(cases: &[OpenLoop], friction: (FrictionModel, f64)) {
    let default = PlantConfig::default().integrator;
    let tight = settings(Method::Dopri45 {
        rtol: 1e-12,
        atol: 1e-12,
    });
    println!("| case | duration (s) | default: q err (rad) | default: I err (A) | default RHS / step | tight: q err (rad) | tight: I err (A) | tight RHS / step |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for c in cases {
        let r = reference(c, friction, 1e-11, 1e-12);
        let steps = (c.duration / common::COMM_STEP).round();
        let (a, ea) = c.run_plant(default, Some(friction));
        let (b, eb) = c.run_plant(tight, Some(friction));
        let (qa, ia) = max_errors(&a, &r);
        let (qb, ib) = max_errors(&b, &r);
        println!(
            "| {} | {} | {qa:.1e} | {ia:.1e} | {:.1} | {qb:.1e} | {ib:.1e} | {:.1} |",
            c.name,
            c.duration,
            ea as f64 / steps,
            eb as f64 / steps
        );
    }
    println!();
}

/// The drive modes (docs/physics.md section 8): the open-loop drive runs
/// over their full durations, the current drive also at 5 kHz, against
/// Radau at rtol 1e-11, for a range of integrators; then the closed loop of
/// the baseline through each drive (10 s, default scenario), RHS
/// evaluations per 1 ms step.
fn drive_tables(methods: &[Method]) {
    use afsmc::physics::Actuation;
    let mut cases = drive_open_loop_cases();
    let mut fast = OpenLoop {
        config: cases[0].config.clone(),
        ..cases[0]
    };
    fast.name = "current drive 5 kHz + built-in sinusoid";
    fast.config.drive.bandwidth.fill(5000.0);
    cases.insert(1, fast);
    let friction = {
        let f = PlantConfig::default().arm.friction;
        (f.model, f.v_eps)
    };
    let refs: Vec<_> = cases
        .iter()
        .map(|c| reference(c, friction, 1e-11, 1e-12))
        .collect();
    println!(
        "| method | case | RHS / step | ns / step | max abs q err (rad) | max abs I err (A) |"
    );
    println!("| --- | --- | --- | --- | --- | --- |");
    for m in methods {
        for (c, r) in cases.iter().zip(&refs) {
            let (run, ns) = measure(c, settings(*m), friction);
            let n = (c.duration / common::COMM_STEP).round();
            match run {
                Some((run, ev)) => {
                    let (q, i) = max_errors(&run, r);
                    println!(
                        "| {} | {} | {:.1} | {ns:.0} | {q:.1e} | {i:.1e} |",
                        label(m),
                        c.name,
                        ev as f64 / n
                    );
                }
                None => println!("| {} | {} | failed | | | |", label(m), c.name),
            }
        }
    }
    println!();
    // The closed loop: the baseline through each drive, 10 s.
    use afsmc::control::{TorqueAfsmc, TorqueAfsmcInputs, TorqueAfsmcParams};
    use afsmc::experiment::Scenario;
    use afsmc::physics::{ArmParams, Plant, PlantInputs};
    println!(
        "| drive | plant integrator | RHS / 1 ms step | internal steps / 1 ms step | ns / step |"
    );
    println!("| --- | --- | --- | --- | --- |");
    let sc = Scenario::paper_default();
    let arm = ArmParams::paper_default();
    for (label_drive, actuation, bandwidth) in [
        ("ideal torque (2)", Actuation::Torque, 1000.0),
        ("current drive 1 kHz (3)", Actuation::CurrentDrive, 1000.0),
        ("current drive 5 kHz (3)", Actuation::CurrentDrive, 5000.0),
        ("open-loop voltage (4)", Actuation::VoltageDrive, 1000.0),
    ] {
        for tol in [1e-6, 1e-8] {
            let integ = settings(Method::Tsit5 {
                rtol: tol,
                atol: tol,
            });
            let mut cfg = sc.plant_config(&arm, actuation, integ).unwrap();
            cfg.drive.bandwidth.fill(bandwidth);
            let mut plant = Plant::new(cfg).unwrap();
            let mut ctrl = TorqueAfsmc::new(TorqueAfsmcParams {
                reference: sc.reference,
                elbow: sc.elbow,
                ..Default::default()
            })
            .unwrap();
            let (mut rhs, mut internal) = (0u64, 0u64);
            let t0 = Instant::now();
            for k in 0..sc.steps() {
                let t = k as f64 * sc.control_period;
                let s = *plant.state();
                let out = ctrl
                    .step(
                        t,
                        sc.control_period,
                        &TorqueAfsmcInputs {
                            q: s.q,
                            qd: s.qd,
                            ..Default::default()
                        },
                    )
                    .unwrap();
                let st = plant
                    .step(
                        &PlantInputs {
                            tau: out.tau,
                            ..Default::default()
                        },
                        sc.control_period,
                    )
                    .unwrap();
                rhs += st.rhs_evaluations as u64;
                internal += st.accepted as u64 + st.rejected as u64;
            }
            let n = sc.steps() as f64;
            println!(
                "| {label_drive} | Tsit5 tol {tol:.0e} | {:.2} | {:.2} | {:.0} |",
                rhs as f64 / n,
                internal as f64 / n,
                t0.elapsed().as_secs_f64() * 1e9 / n
            );
        }
    }
    println!();
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    if std::env::args().any(|a| a == "sensitivity") {
        let mut v: Vec<_> = [3e-3, 1e-2, 3e-2, 1e-1, 3e-1]
            .iter()
            .map(|&v| (FrictionModel::Tanh, v))
            .collect();
        v.push((FrictionModel::Saturated, 1e-2));
        v.push((FrictionModel::Saturated, 1e-3));
        sensitivity_table(&v);
        return;
    }
    if std::env::args().any(|a| a == "stiffness") {
        stiffness_table(&[1e-3, 3e-3, 1e-2, 3e-2, 1e-1, 3e-1]);
        return;
    }
    let dopri = |t: f64| Method::Dopri45 { rtol: t, atol: t };
    let bs23 = |t: f64| Method::Bs23 { rtol: t, atol: t };
    let rosw = |t: f64| Method::RosenbrockW { rtol: t, atol: t };
    let tsit5 = |t: f64| Method::Tsit5 { rtol: t, atol: t };
    let mut methods: Vec<Method> = [1, 2, 3, 4, 8, 16]
        .iter()
        .map(|&n| Method::Rk4 { substeps: n })
        .collect();
    methods.extend([1e-5, 1e-6, 1e-7, 1e-8, 1e-10].map(dopri));
    methods.extend([1e-5, 1e-6, 1e-7, 1e-8, 1e-10].map(tsit5));
    methods.extend([1e-5, 1e-6, 1e-7, 1e-8].map(bs23));
    methods.extend([1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8].map(rosw));
    if std::env::args().any(|a| a == "drives") {
        let mut m: Vec<Method> = [4, 8, 16]
            .iter()
            .map(|&n| Method::Rk4 { substeps: n })
            .collect();
        m.extend([1e-6, 1e-8].map(dopri));
        m.extend([1e-6, 1e-7, 1e-8, 1e-10].map(tsit5));
        m.extend([1e-6, 1e-7].map(rosw));
        drive_tables(&m);
        return;
    }
    let default_friction = {
        let f = PlantConfig::default().arm.friction;
        (f.model, f.v_eps)
    };
    let mut frictions = vec![default_friction];
    if std::env::args().any(|a| a == "sharp") {
        // The default and the sharpest regularisation only.
        frictions.push((FrictionModel::Tanh, 1e-3));
    } else if !quick {
        for v in [3e-3, 1e-2, 3e-2, 1e-1, 1e-3] {
            if (FrictionModel::Tanh, v) != default_friction {
                frictions.push((FrictionModel::Tanh, v));
            }
        }
        frictions.push((FrictionModel::Saturated, 1e-2));
    }
    let cases = open_loop_cases();
    per_case_table(&cases, default_friction);
    println!("| friction | method | RHS / step | ns / step | max abs q err (rad) | max abs I err (A) | q err, voltage cases | RHS / step, voltage cases | worst case (q) |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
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
                "| {:?} {:.0e} | Radau rtol 1e-10 vs 1e-11 | | | {eq:.1e} | {ei:.1e} | | | |",
                friction.0, friction.1
            );
        }
        for m in &methods {
            let (mut eq, mut ei, mut worst) = (0.0f64, 0.0f64, "");
            let mut eq_voltage = 0.0f64;
            let (mut evals, mut steps, mut ns_total) = (0u64, 0.0, 0.0);
            let (mut evals_voltage, mut steps_voltage) = (0u64, 0.0);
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
                if c.config.actuation == afsmc::physics::Actuation::Voltage {
                    eq_voltage = eq_voltage.max(q);
                    evals_voltage += ev;
                    steps_voltage += n;
                }
                eq = eq.max(q);
                ei = ei.max(i);
                evals += ev;
                steps += n;
                ns_total += ns * n;
            }
            if failed {
                println!(
                    "| {:?} {:.0e} | {} | | | failed (diverged or step limit) | | | | |",
                    friction.0,
                    friction.1,
                    label(m)
                );
                continue;
            }
            println!(
                "| {:?} {:.0e} | {} | {:.1} | {:.0} | {eq:.1e} | {ei:.1e} | {eq_voltage:.1e} | {:.1} | {worst} |",
                friction.0,
                friction.1,
                label(m),
                evals as f64 / steps,
                ns_total / steps,
                evals_voltage as f64 / steps_voltage,
            );
        }
    }
}
