//! Open-loop runs of the Rust plant against a stiff reference solution of
//! the same equations (tests/python/radau_reference.py: scipy Radau,
//! Pinocchio for the mechanics) under voltage steps, staircase sinusoids
//! with the built-in sinusoidal disturbance, a saturating chirp, the
//! built-in pulses, and in torque mode. Same friction model and v_eps on
//! both sides, so the differences are integration error.
//!
//! CI runs each case over its `ci_duration` window with the reference at
//! rtol 1e-9, atol 1e-10 (the reference costs ~0.1 ms per evaluation in
//! Python); examples/integrator_study.rs runs the full durations at rtol
//! 1e-11 and shows that the reference changes by ~1e-13 rad between rtol
//! 1e-10 and 1e-11.
//!
//! Bounds: at tight settings (DOPRI45 rtol = atol = 1e-12) the Rust run
//! must agree within 1e-8 rad and 1e-7 A: both solvers are far below that,
//! so only a difference in the equations can exceed it (a 1 % change of any
//! one parameter shows as >= 1e-5). At the default settings (Tsit5, rtol =
//! atol = 1e-8) q must stay within `DEFAULT_Q_BOUND`, 1e-8 rad: the
//! requested tolerance as a bound on the global error (measured worst
//! 5.0e-9 rad on the CI windows, torque mode; 7.3e-9 rad on the full runs,
//! docs/physics.md 5.9), so a tenfold loss of accuracy fails. Issue 6's
//! accuracy target, 1e-6 rad, is the bound of the benchmark setting of
//! docs/performance.md (DOPRI45 rtol = atol = 1e-6, `fast()`), the
//! Rosenbrock-W method at the setting docs/physics.md names (`rosw()`), and
//! Tsitouras 5(4) at rtol = atol = 1e-6 (`tsit5()`).
//!
//! The drive modes (actuation 3 and 4) have their own two runs
//! (`drive_open_loop_cases`) against the same reference, which integrates
//! the drives' equations too (12 states with the current loops'
//! integrators), under the same tight bounds and, at the default settings,
//! `DRIVE_DEFAULT_Q_BOUND`.

mod common;

use afsmc::physics::{IntegratorSettings, Method, PlantConfig};
use common::{drive_open_loop_cases, max_errors, open_loop_cases, run_python, OpenLoop};

/// The bound on the q error of the default settings (see the header).
const DEFAULT_Q_BOUND: f64 = 1e-8;

/// The same for the drive runs, which drive the supply into its limit: the
/// saturation is a kink in the right-hand side, across which the error
/// estimate of the default tolerance under-reads the global error
/// (measured 5.7e-8 rad on the CI window, open-loop drive; 4.4e-9 rad with
/// the current drive). About twice the worst measured, so that a loss of
/// accuracy beyond that fails.
const DRIVE_DEFAULT_Q_BOUND: f64 = 1e-7;

fn tight() -> IntegratorSettings {
    IntegratorSettings {
        method: Method::Dopri45 {
            rtol: 1e-12,
            atol: 1e-12,
        },
        h_max: 1e-3,
        max_steps: 100_000,
    }
}

/// The loosest DOPRI45 tolerance whose open-loop error stays within issue
/// 6's 1e-6 rad on the full runs (docs/physics.md table 5.2: 6.8e-7 rad):
/// the setting of the closed-loop speed figures in docs/performance.md.
fn fast() -> IntegratorSettings {
    with_method(Method::Dopri45 {
        rtol: 1e-6,
        atol: 1e-6,
    })
}

/// The Rosenbrock-W method (integrator = 4) at the loosest tolerance whose
/// full-run error stays within 1e-6 rad on all five runs (docs/physics.md
/// table 5.2: 6.4e-7 rad; the torque-mode run is its worst case).
fn rosw() -> IntegratorSettings {
    with_method(Method::RosenbrockW {
        rtol: 1e-7,
        atol: 1e-7,
    })
}

/// Tsitouras 5(4) (integrator = 5) at the same tolerance: fewer
/// evaluations than DOPRI45 for a smaller error on the full runs
/// (docs/physics.md 5.9: 6.1e-7 rad), the cheapest setting measured within
/// the gate.
fn tsit5() -> IntegratorSettings {
    with_method(Method::Tsit5 {
        rtol: 1e-6,
        atol: 1e-6,
    })
}

/// The plant's default settings (h_max, max_steps) with another method.
fn with_method(method: Method) -> IntegratorSettings {
    IntegratorSettings {
        method,
        ..PlantConfig::default().integrator
    }
}

fn ci_window(case: OpenLoop) -> OpenLoop {
    OpenLoop {
        duration: case.ci_duration,
        ..case
    }
}

/// A diverged run gives NaN, which must fail too.
fn within(x: f64, bound: f64) -> bool {
    x.is_finite() && x <= bound
}

/// The reference runs (tag, request) as independent processes, side by
/// side.
fn run_references(requests: &[(String, serde_json::Value)]) -> Vec<serde_json::Value> {
    std::thread::scope(|s| {
        let handles: Vec<_> = requests
            .iter()
            .map(|(tag, r)| s.spawn(move || run_python("radau_reference.py", tag, r)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

/// The plant at the default and the tight settings against `reference`,
/// with the bounds of every run (tight: 1e-8 rad and 1e-7 A; default:
/// `default_q_bound`) added to `failures`: (q, I, RHS) of the default run,
/// then of the tight one.
fn default_and_tight(
    case: &OpenLoop,
    reference: &serde_json::Value,
    default_q_bound: f64,
    failures: &mut Vec<String>,
) -> ((f64, f64, u64), (f64, f64, u64)) {
    assert_eq!(reference["q"].as_array().unwrap().len(), case.segments());
    let (run_default, ev_default) = case.run_plant(PlantConfig::default().integrator, None);
    let (run_tight, ev_tight) = case.run_plant(tight(), None);
    let (qd, id) = max_errors(&run_default, reference);
    let (qt, it) = max_errors(&run_tight, reference);
    if !(within(qt, 1e-8) && within(it, 1e-7)) {
        failures.push(format!("{}: tight q {qt:e}, I {it:e}", case.name));
    }
    if !within(qd, default_q_bound) {
        failures.push(format!("{}: default q {qd:e}", case.name));
    }
    ((qd, id, ev_default), (qt, it, ev_tight))
}

#[test]
fn open_loop_runs_match_the_radau_reference() {
    let cases: Vec<OpenLoop> = open_loop_cases().into_iter().map(ci_window).collect();
    let requests: Vec<(String, serde_json::Value)> = cases
        .iter()
        .map(|c| (c.name.replace(' ', "_"), c.reference_request(1e-9, 1e-10)))
        .collect();
    let references = run_references(&requests);
    let mut failures = Vec::new();
    for (case, reference) in cases.iter().zip(&references) {
        let ((qd, id, ev_default), (qt, it, ev_tight)) =
            default_and_tight(case, reference, DEFAULT_Q_BOUND, &mut failures);
        let (run_fast, ev_fast) = case.run_plant(fast(), None);
        let (qf, _) = max_errors(&run_fast, reference);
        let (run_rosw, ev_rosw) = case.run_plant(rosw(), None);
        let (qr, _) = max_errors(&run_rosw, reference);
        let (run_tsit5, ev_tsit5) = case.run_plant(tsit5(), None);
        let (qs, _) = max_errors(&run_tsit5, reference);
        eprintln!(
            "{:34} {:.1} s  default: |q| {qd:.2e} rad |I| {id:.2e} A ({ev_default} RHS) | tight: |q| {qt:.2e} |I| {it:.2e} ({ev_tight} RHS) | fast: |q| {qf:.2e} ({ev_fast} RHS) | rosw: |q| {qr:.2e} ({ev_rosw} RHS) | tsit5: |q| {qs:.2e} ({ev_tsit5} RHS) | Radau nfev {}",
            case.name, case.duration, reference["nfev"]
        );
        if !within(qf, 1e-6) {
            failures.push(format!("{}: fast q {qf:e}", case.name));
        }
        if !within(qr, 1e-6) {
            failures.push(format!("{}: rosw q {qr:e}", case.name));
        }
        if !within(qs, 1e-6) {
            failures.push(format!("{}: tsit5 q {qs:e}", case.name));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The comparison must be able to fail: the same reference with one motor
/// parameter changed by 1 % is far outside the tight bound.
#[test]
fn radau_comparison_detects_a_one_percent_parameter_change() {
    let case = ci_window(open_loop_cases().remove(0));
    let mut changed = OpenLoop {
        config: case.config.clone(),
        ..case
    };
    changed.config.arm.motors.kb[1] *= 1.01;
    let reference = run_python(
        "radau_reference.py",
        "kb_changed",
        &changed.reference_request(1e-9, 1e-10),
    );
    let (run, _) = case.run_plant(tight(), None);
    let (q, i) = max_errors(&run, &reference);
    assert!(q > 1e-5 && i > 1e-4, "q {q:e}, I {i:e}");
}

/// The drive modes against the reference: the PI current drive (with its
/// integrators and anti-windup) and the open-loop voltage drive, both into
/// the supply limit, at the tight and the default settings with the same
/// bounds as the other runs; and the comparison sees a 1 % change of the
/// current loop's bandwidth.
#[test]
fn drive_modes_match_the_radau_reference() {
    let cases: Vec<OpenLoop> = drive_open_loop_cases().into_iter().map(ci_window).collect();
    let mut changed = OpenLoop {
        config: cases[0].config.clone(),
        ..cases[0]
    };
    changed.config.drive.bandwidth[1] *= 1.01;
    let requests: Vec<(String, serde_json::Value)> = cases
        .iter()
        .map(|c| (c.name.replace(' ', "_"), c.reference_request(1e-9, 1e-10)))
        .chain([(
            "bandwidth_changed".to_owned(),
            changed.reference_request(1e-9, 1e-10),
        )])
        .collect();
    let references = run_references(&requests);
    let mut failures = Vec::new();
    for (case, reference) in cases.iter().zip(&references) {
        let ((qd, id, ev_default), (qt, it, ev_tight)) =
            default_and_tight(case, reference, DRIVE_DEFAULT_Q_BOUND, &mut failures);
        eprintln!(
            "{:42} {:.1} s  default: |q| {qd:.2e} rad |I| {id:.2e} A ({ev_default} RHS) | tight: |q| {qt:.2e} |I| {it:.2e} ({ev_tight} RHS) | Radau nfev {}",
            case.name, case.duration, reference["nfev"]
        );
    }
    assert!(failures.is_empty(), "{failures:#?}");
    let (run, _) = cases[0].run_plant(tight(), None);
    let (q, i) = max_errors(&run, &references[2]);
    eprintln!("bandwidth[2] x 1.01 in the reference: |q| {q:.2e} rad, |I| {i:.2e} A");
    // Far outside the tight bounds (measured 4.4e-5 rad, 1.4e-4 A).
    assert!(q > 1e-6 && i > 1e-5, "q {q:e}, I {i:e}");
}
