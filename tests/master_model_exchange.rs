//! The master runs Model Exchange FMUs (src/master/model_exchange.rs,
//! docs/cosim.md "Model Exchange slaves"): the packaged ArmPlant, which
//! declares both interfaces, imported as Model Exchange and integrated by
//! the master, against the same FMU as Co-Simulation, where the plant's
//! own integrator steps it. Needs build/*.ssp (scripts/package.sh).
//!
//! Every bound is the integrator's tolerance, with the figure measured
//! when it was written in the test's comment: the two runs integrate the
//! same equations (the plant's continuous form is the bits of its step's
//! right-hand side) with the same method, so they differ by what each
//! integration misses, which error control keeps at the tolerance's scale.

mod malloc_counter;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use afsmc::master::model_exchange::{self as me, DEFAULT_INTEGRATOR};
use afsmc::master::{self, ModelExchange, Parameter, Results, SimOptions, System};
use afsmc::physics::integrator::IntegratorSettings;
use afsmc::ssp::{self, LoadedSsp};
use afsmc::sweep::{Runner, Spec};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn build(rel: &str) -> PathBuf {
    root().join("build").join(rel)
}

/// The SSP unpacked (kept alive by the returned value) and its system with
/// `params` bound.
fn system(rel: &str, params: &[&str]) -> (LoadedSsp, System) {
    let path = build(rel);
    let loaded = ssp::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut s = loaded.system.clone();
    for p in params {
        s.set_parameter(Parameter::parse(p).unwrap());
    }
    (loaded, s)
}

/// Tsit5 at rtol = atol = `tol`, h_max 1 ms: the plant's own method.
fn tsit5(tol: f64) -> IntegratorSettings {
    ModelExchange::integrator_named("tsit5", tol, tol, 1e-3, 100_000, 4).unwrap()
}

fn with_me(s: &System, integrator: IntegratorSettings) -> System {
    let mut s = s.clone();
    s.model_exchange = ModelExchange {
        instances: vec!["plant".into()],
        integrator,
    };
    s
}

/// The Co-Simulation plant at rtol = atol = `tol` (its other integrator
/// settings, Tsit5 and h_max 1 ms, are its defaults).
fn with_cs_tol(s: &System, tol: f64) -> System {
    let mut s = s.clone();
    for v in ["rtol", "atol"] {
        s.set_parameter(Parameter::parse(&format!("plant.{v}={tol:e}")).unwrap());
    }
    s
}

fn run(s: &System, stop: f64, step: f64) -> Results {
    let opts = SimOptions {
        stop,
        step,
        ..SimOptions::default()
    };
    master::simulate(s, &opts).unwrap_or_else(|e| panic!("{}: {e}", s.name))
}

/// Largest |a - b| of the columns `names` over every row (the rows' times
/// the same bits).
fn max_diff(a: &Results, b: &Results, names: &[&str]) -> f64 {
    assert_eq!(a.time.len(), b.time.len());
    for (x, y) in a.time.iter().zip(&b.time) {
        assert_eq!(x.to_bits(), y.to_bits());
    }
    let mut worst = 0.0f64;
    for n in names {
        let (i, j) = (a.column_index(n).unwrap(), b.column_index(n).unwrap());
        for k in 0..a.time.len() {
            worst = worst.max((a.row(k)[i] - b.row(k)[j]).abs());
        }
    }
    worst
}

const Q: [&str; 3] = ["plant.q[1]", "plant.q[2]", "plant.q[3]"];

fn me_stats(r: &Results) -> &master::MeStats {
    assert_eq!(r.model_exchange.len(), 1, "{:?}", r.model_exchange);
    let s = &r.model_exchange[0];
    assert_eq!(
        (s.instance.as_str(), s.states, s.indicators),
        ("plant", 12, 12)
    );
    s
}

/// The plant's time events in (0, stop]: the pulses' slot boundaries
/// 2.5 + n s (the default disturbance, FMU's description of dist_profile).
fn pulse_boundaries(stop: f64) -> u64 {
    (0..)
        .map(|n| 2.5 + n as f64)
        .take_while(|b| *b <= stop)
        .count() as u64
}

/// The 10 s voltage loop with the plant as Model Exchange against the
/// plant as Co-Simulation, both Tsit5 at the same tolerance: the joint
/// positions agree to the tolerance. Measured max |dq| over the joints and
/// the 10 001 rows: 5.4e-14 rad at 1e-12 (at the rounding floor of 1e4
/// steps: 250 ulp of q) and 3.6e-11 rad at the default 1e-8, each at
/// least 18 times below its bound. Both runs cross the eight pulse
/// boundaries, the time events the master handles and the plant's own
/// integrator steps over (the pulses are C1 there).
#[test]
fn the_voltage_loop_with_a_model_exchange_plant_matches_cosimulation_to_the_tolerance() {
    let (_keep, s) = system("AfsmcLoop.ssp", &[]);
    for tol in [1e-12, 1e-8] {
        let cs = run(&with_cs_tol(&s, tol), 10.0, 1e-3);
        let me = run(&with_me(&s, tsit5(tol)), 10.0, 1e-3);
        assert!(cs.model_exchange.is_empty());
        let stats = me_stats(&me);
        assert_eq!(stats.time_events, pulse_boundaries(10.0), "{stats}");
        assert!(stats.derivative_evaluations > 10 * 10_000, "{stats}");
        let dq = max_diff(&cs, &me, &Q);
        let di = max_diff(&cs, &me, &["plant.I[1]", "plant.I[2]", "plant.I[3]"]);
        println!("tol {tol:e}: max |dq| = {dq:e} rad, max |dI| = {di:e} A; {stats}");
        assert!(dq <= tol, "tol {tol:e}: max |dq| = {dq:e} rad");
    }
}

/// Saturated friction (friction_model = 2) has kinks at qd = +-v_eps that
/// the event indicators mark: the master locates each crossing. Against
/// the Co-Simulation plant at 1e-12 as the reference, the Model Exchange
/// plant at the default 1e-8 is within the tolerance (measured 4.0e-11
/// rad), and the Co-Simulation plant at the same 1e-8, whose integrator
/// steps over the kinks unseen, is not (measured 4.1e-8 rad): so the case
/// is one where locating the events matters, and the bound fails without
/// it. Every crossing of a friction indicator that the 1 ms samples show
/// is one located state event (measured 37 and 37).
#[test]
fn state_events_at_the_friction_kinks_are_located() {
    let v_eps = 1e-2;
    let (_keep, s) = system(
        "AfsmcLoop.ssp",
        &["plant.friction_model=2", &format!("plant.v_eps={v_eps:e}")],
    );
    let reference = run(&with_cs_tol(&s, 1e-12), 10.0, 1e-3);
    let cs = run(&with_cs_tol(&s, 1e-8), 10.0, 1e-3);
    let me = run(&with_me(&s, DEFAULT_INTEGRATOR), 10.0, 1e-3);
    let me_error = max_diff(&reference, &me, &Q);
    let cs_error = max_diff(&reference, &cs, &Q);
    let stats = me_stats(&me);
    println!(
        "against Co-Simulation at 1e-12: Model Exchange at 1e-8 {me_error:e} rad, \
         Co-Simulation at 1e-8 {cs_error:e} rad; {stats}"
    );
    assert!(me_error <= 1e-8, "{me_error:e}");
    assert!(cs_error > 1e-8, "the premise: {cs_error:e}");
    // The crossings of qd_i / v_eps -+ 1 between the recorded rows.
    let mut crossings = 0;
    for i in 1..=3 {
        let j = me.column_index(&format!("plant.qd[{i}]")).unwrap();
        for side in [-1.0, 1.0] {
            let above = |k: usize| me.row(k)[j] / v_eps + side > 0.0;
            crossings += (1..me.time.len())
                .filter(|&k| above(k) != above(k - 1))
                .count() as u64;
        }
    }
    assert!(crossings > 10, "{crossings}");
    assert_eq!(stats.state_events, crossings, "{stats}");
    // Each located to 1e-10 s within a 1 ms step: at least 20 halvings.
    assert!(stats.bisections >= 20 * stats.state_events, "{stats}");
    // The tanh friction has none.
    let (_k, smooth) = system("AfsmcLoop.ssp", &[]);
    let smooth = run(&with_me(&smooth, DEFAULT_INTEGRATOR), 1.0, 1e-3);
    assert_eq!(me_stats(&smooth).state_events, 0);
}

/// Time events inside communication steps: at h = 0.3 ms the pulse
/// boundaries 2.5 + n s fall between communication points, and the master
/// integrates to each and handles it there; the loop still agrees with
/// the Co-Simulation loop to the tolerance (measured 7.1e-11 rad at 1e-8).
/// No time events without the pulses.
#[test]
fn time_events_inside_steps_are_met() {
    let (_keep, s) = system("AfsmcLoop.ssp", &[]);
    let (stop, h) = (9.9, 3e-4);
    // 4.5 and 7.5 s are communication points (15 000 and 25 000 h), the
    // other six boundaries are not.
    let inside = (0..pulse_boundaries(stop))
        .map(|n| (2.5 + n as f64) / h)
        .filter(|k| (k - k.round()).abs() > 1e-6)
        .count() as u64;
    assert_eq!(inside, 6);
    let cs = run(&with_cs_tol(&s, 1e-8), stop, h);
    let me = run(&with_me(&s, DEFAULT_INTEGRATOR), stop, h);
    let stats = me_stats(&me);
    assert_eq!(stats.time_events, pulse_boundaries(stop), "{stats}");
    // A boundary inside a step splits it in two integrator calls.
    assert_eq!(
        stats.integrations,
        me.time.len() as u64 - 1 + inside,
        "{stats}"
    );
    let dq = max_diff(&cs, &me, &Q);
    println!("h = 0.3 ms: max |dq| = {dq:e} rad; {stats}");
    assert!(dq <= 1e-8, "{dq:e}");
    for profile in [0, 2] {
        let (_k, s) = system("AfsmcLoop.ssp", &[&format!("plant.dist_profile={profile}")]);
        let me = run(&with_me(&s, DEFAULT_INTEGRATOR), 3.0, 1e-3);
        assert_eq!(me_stats(&me).time_events, 0, "dist_profile {profile}");
    }
}

/// The FMI 3.0 ArmPlant as Model Exchange (fmi3GetContinuousStateDerivatives,
/// fmi3UpdateDiscreteStates, ...) gives the FMI 2.0 Model Exchange loop
/// bit for bit, with the time, state and input events of both friction
/// models.
#[test]
fn the_fmi3_plant_as_model_exchange_is_bit_identical_to_fmi2() {
    let fmu3 = build("fmi3/ArmPlant.fmu");
    assert!(
        me::declares_model_exchange(&fmu3).unwrap(),
        "{} declares no <ModelExchange>: re-package (afsmc package)",
        fmu3.display()
    );
    for friction in ["1", "2"] {
        let p = format!("plant.friction_model={friction}");
        let (_k2, s2) = system("AfsmcLoop.ssp", &[&p]);
        let (_k3, s3) = system("fmi3/AfsmcLoop.ssp", &[&p]);
        let a = run(&with_me(&s2, DEFAULT_INTEGRATOR), 10.0, 1e-3);
        let b = run(&with_me(&s3, DEFAULT_INTEGRATOR), 10.0, 1e-3);
        assert_eq!(a.columns, b.columns);
        assert_eq!(a.first_difference(&b).unwrap(), None, "friction {friction}");
        let (sa, sb) = (me_stats(&a), me_stats(&b));
        assert_eq!(
            (sa.derivative_evaluations, sa.state_events, sa.time_events),
            (sb.derivative_evaluations, sb.state_events, sb.time_events)
        );
    }
}

/// rosw (ROS34PW2) on the plant with the Jacobian built from
/// fmi2GetDirectionalDerivative: 2 s of the loop within the tolerance of
/// the Co-Simulation loop at 1e-12 (measured 8.0e-11 rad at 1e-8, the same
/// over 10 s: the largest difference is in the first 0.2 s).
#[test]
fn rosw_steps_the_plant_with_its_directional_derivatives() {
    let (_keep, s) = system("AfsmcLoop.ssp", &[]);
    let rosw = ModelExchange::integrator_named("rosw", 1e-8, 1e-8, 1e-3, 100_000, 4).unwrap();
    let reference = run(&with_cs_tol(&s, 1e-12), 2.0, 1e-3);
    let me = run(&with_me(&s, rosw), 2.0, 1e-3);
    let stats = me_stats(&me);
    assert!(stats.jacobians > 2000, "{stats}");
    let dq = max_diff(&reference, &me, &Q);
    println!("rosw at 1e-8: max |dq| = {dq:e} rad; {stats}");
    assert!(dq <= 1e-8, "{dq:e}");
}

fn afsmc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_afsmc"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("spawn afsmc")
}

fn out_dir() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("me-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `afsmc simulate --model-exchange`: the run is the library's, and bad
/// requests are refused before a step with the reason.
#[test]
fn simulate_runs_a_model_exchange_plant_and_refuses_bad_requests() {
    let csv = out_dir().join("me.csv");
    let csv = csv.to_str().unwrap();
    let o = afsmc(&[
        "simulate",
        "build/AfsmcLoop.ssp",
        "--stop",
        "1",
        "--model-exchange",
        "plant",
        "--me-rtol",
        "1e-9",
        "-o",
        csv,
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains(
            "plant: Model Exchange, 12 states, 12 event indicators, tsit5 (rtol 1e-9, atol \
             1e-8, h_max 0.001 s, max_steps 100000): "
        ),
        "{err}"
    );
    let (_keep, s) = system("AfsmcLoop.ssp", &[]);
    let mut integrator = DEFAULT_INTEGRATOR;
    integrator.method = afsmc::physics::integrator::Method::Tsit5 {
        rtol: 1e-9,
        atol: 1e-8,
    };
    let lib = run(&with_me(&s, integrator), 1.0, 1e-3);
    let file = Results::read_csv(Path::new(csv)).unwrap();
    assert_eq!(file.first_difference(&lib).unwrap(), None);

    let refused = [
        (
            vec!["--model-exchange", "plnt"],
            "afsmc: system: Model Exchange asked for `plnt`, which is no component of the \
             system (components: controller, plant; or `all`)",
        ),
        (
            vec!["--model-exchange", "controller"],
            "afsmc: system: controller: AfsmcController.fmu: the FMU declares no \
             <ModelExchange> (it is Co-Simulation only), so it cannot run as Model Exchange",
        ),
        (
            vec!["--model-exchange", "plant", "--me-integrator", "euler"],
            "afsmc: unknown Model Exchange integrator `euler` (tsit5, dopri45, bs23, rk4, rosw)",
        ),
        (
            vec!["--model-exchange", "plant", "--me-atol", "0"],
            "afsmc: Model Exchange integrator: atol = 0 must be finite and > 0",
        ),
        (
            vec!["--model-exchange", "plant", "--me-max-steps", "1"],
            "afsmc: system: plant: integrating from t = 0 to 0.001 s with tsit5 (rtol 1e-8, \
             atol 1e-8, h_max 0.001 s, max_steps 1): integrator needed more than 1 internal \
             steps at t = 0 s",
        ),
    ];
    for (args, want) in refused {
        let mut all = vec![
            "simulate",
            "build/AfsmcLoop.ssp",
            "--stop",
            "0.1",
            "-o",
            csv,
        ];
        all.extend(&args);
        let o = afsmc(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    // rosw needs fmi3GetDirectionalDerivative, which the fmi crate lacks.
    let o = afsmc(&[
        "simulate",
        "build/fmi3/AfsmcLoop.ssp",
        "--model-exchange",
        "plant",
        "--me-integrator",
        "rosw",
        "-o",
        csv,
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains(
            "afsmc: system: plant: ArmPlant.fmu: the Model Exchange integrator rosw needs the \
             FMU's Jacobian: the fmi crate 0.8 the master imports through has no \
             fmi3GetDirectionalDerivative; use tsit5, dopri45, bs23 or rk4"
        ),
        "{err}"
    );
}

/// A study's `[model_exchange]` reaches every run, and a bad one is
/// refused before any run.
#[test]
fn a_study_runs_its_plant_as_model_exchange() {
    let ssp = build("AfsmcLoop.ssp");
    let spec = |me: &str| {
        format!(
            "system = \"{}\"\nstop = 1.0\n[grid]\n\"plant.friction_model\" = [1, 2]\n\
             [metrics]\nt_from = 0.5\n{me}",
            ssp.display()
        )
    };
    let good = spec("[model_exchange]\ninstances = \"plant\"\nrtol = 1e-10\n");
    let runner = Runner::new(Spec::parse(&good, &root()).unwrap()).unwrap();
    let want = tsit5(1e-10);
    let want = IntegratorSettings {
        method: afsmc::physics::integrator::Method::Tsit5 {
            rtol: 1e-10,
            atol: 1e-8,
        },
        ..want
    };
    let cs = Runner::new(Spec::parse(&spec(""), &root()).unwrap()).unwrap();
    for r in 0..runner.len() {
        assert_eq!(runner.system(r).model_exchange.integrator, want);
        let row = runner.run(r);
        assert_eq!(row.status, "ok");
        let trace = runner.trace(r).unwrap();
        assert_eq!(me_stats(&trace).integrator, me::describe(&want));
        // The error metrics (m) of the Co-Simulation study's run.
        let (a, b) = (row.metrics.unwrap(), cs.run(r).metrics.unwrap());
        let worst = (0..6).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max);
        println!("run {r}: metrics {a:?} against {b:?}: {worst:e} m");
        assert!(worst <= 1e-8, "run {r}: {worst:e}");
    }
    let refused = [
        (
            "[model_exchange]\ninstances = [\"controller\"]\n",
            "declares no <ModelExchange> (it is Co-Simulation only)",
        ),
        (
            "[model_exchange]\ninstances = [\"plnt\"]\n",
            "Model Exchange asked for `plnt`",
        ),
        (
            "[model_exchange]\nintegrator = \"euler\"\n",
            "unknown Model Exchange integrator `euler`",
        ),
        (
            "[model_exchange]\ntol = 1e-8\n",
            "unknown key `model_exchange.tol`",
        ),
        (
            "[model_exchange]\nmax_steps = 0\n",
            "`model_exchange.max_steps` must be in [1, ",
        ),
    ];
    for (tail, want) in refused {
        let err = Spec::parse(&spec(tail), &root())
            .and_then(Runner::new)
            .err()
            .unwrap_or_else(|| panic!("{tail} was accepted"));
        assert!(err.to_string().contains(want), "{tail}: {err}");
    }
}

/// The Model Exchange step loop allocates nothing, events included: a
/// whole run makes as many heap allocations (every malloc of the thread,
/// the FMU libraries' included) for 300 steps as for 100, with the state
/// events of the saturated friction and the input events in the 200 steps
/// between, for every method (rosw's Jacobian and LU buffers are reserved
/// once).
#[test]
fn the_model_exchange_step_loop_allocates_nothing() {
    let (_keep, s) = system("AfsmcLoop.ssp", &["plant.friction_model=2"]);
    let count = |integrator: IntegratorSettings, steps: usize| {
        let opts = SimOptions {
            stop: steps as f64 * 1e-3,
            ..SimOptions::default()
        };
        let sys = with_me(&s, integrator);
        let (n, r) = malloc_counter::count(|| master::simulate(&sys, &opts));
        let r = r.unwrap_or_else(|e| panic!("{e}"));
        let st = me_stats(&r);
        (n, st.state_events + st.input_events)
    };
    count(DEFAULT_INTEGRATOR, 10);
    for method in ["tsit5", "dopri45", "bs23", "rk4", "rosw"] {
        let integrator =
            ModelExchange::integrator_named(method, 1e-8, 1e-8, 1e-3, 100_000, 4).unwrap();
        count(integrator, 10);
        let (short, events_short) = count(integrator, 100);
        let (long, events_long) = count(integrator, 300);
        assert!(
            short > 100,
            "{method}: {short} allocations counted in a whole run"
        );
        assert!(
            events_long > events_short,
            "{method}: no event in the added steps"
        );
        assert_eq!(
            short,
            long,
            "{method}: 200 more steps made {} more allocations",
            long as i64 - short as i64
        );
    }
}
