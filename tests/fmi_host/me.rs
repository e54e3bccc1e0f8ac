//! Model Exchange through the C API, written once over both versions: the
//! calls a solver makes ([`MeSlave`], for FMI 2.0 by [`Me2`] here and for
//! FMI 3.0 by tests/fmi3_host's `Me3`), and a host solver on them
//! ([`drive`]): classical Runge-Kutta at a fixed step in plain f64
//! arithmetic, a stepped voltage input changed in Event Mode, time events
//! (the step split at them) and state events (an event indicator changing
//! sign over a step), the event iteration, and an FMU state taken in
//! Continuous-Time Mode from which the second half is run again and must
//! give the same bits. The same code on the same bits gives the same bits
//! on every platform and through either version's library, which is what
//! afsmc-xhost records and tests/cross_platform.rs compares; the memcheck
//! drivers run it under valgrind.

use super::{Inst, Loaded, MeApi};
use afsmc_fmi2::ctypes::*;

/// What fmi2NewDiscreteStates / fmi3UpdateDiscreteStates answered.
#[derive(Clone, Copy, Debug, Default)]
pub struct Events {
    pub needed: bool,
    pub terminate: bool,
    pub states_changed: bool,
    pub next: Option<f64>,
}

/// The Model Exchange calls of one initialized instance, in Rust types;
/// each refusal is an error naming the call and the status.
pub trait MeSlave {
    /// An FMU state handle of the library.
    type State: Copy;
    fn nx(&self) -> usize;
    fn nz(&self) -> usize;
    fn set_inputs(&self, u: &[f64; 3]) -> Result<(), String>;
    fn set_time(&self, t: f64) -> Result<(), String>;
    fn set_states(&self, x: &[f64]) -> Result<(), String>;
    fn states(&self, x: &mut [f64]) -> Result<(), String>;
    fn derivatives(&self, dx: &mut [f64]) -> Result<(), String>;
    fn indicators(&self, z: &mut [f64]) -> Result<(), String>;
    fn nominals(&self, x: &mut [f64]) -> Result<(), String>;
    /// The derivatives' sensitivity to element `k` of the state or input
    /// array `known` (`q`, `qd`, `I`, `xi`, `u`): one column of the
    /// Jacobian, in the order of the states.
    fn jacobian_column(&self, known: &str, k: usize, out: &mut [f64]) -> Result<(), String>;
    fn enter_event_mode(&self) -> Result<(), String>;
    fn update_discrete_states(&self) -> Result<Events, String>;
    fn enter_continuous_time_mode(&self) -> Result<(), String>;
    /// Whether the FMU asks for Event Mode.
    fn completed_integrator_step(&self) -> Result<bool, String>;
    fn get_state(&self) -> Result<Self::State, String>;
    fn set_state(&self, s: Self::State) -> Result<(), String>;
    /// Serialized and deserialized into a new handle.
    fn copy_state(&self, s: Self::State) -> Result<Self::State, String>;
    fn free_state(&self, s: Self::State) -> Result<(), String>;
}

/// The Jacobian columns [`drive`] records: d/dq[1], d/dqd[2] and the
/// input d/du[3].
pub const JACOBIAN_COLUMNS: [(&str, usize); 3] = [("q", 0), ("qd", 1), ("u", 2)];

/// What [`drive`] runs.
#[derive(Clone, Copy, Debug)]
pub struct Plan {
    pub t0: f64,
    pub h: f64,
    pub steps: usize,
    /// A record every `every` steps (and one at the start).
    pub every: usize,
    /// The voltage input changes every `input_every` steps.
    pub input_every: usize,
    /// Integer parameters set before initialization.
    pub integers: &'static [(&'static str, i32)],
}

/// The cross-platform run: 2 s at 1 ms from t = 1.5 s, so that the
/// default disturbance's time events (its slots from 2.5 s) fall inside
/// it; 21 records, the voltage stepped every 0.25 s; the friction's
/// clamp (`friction_model` 2), whose kinks at qd = +-v_eps are event
/// indicators that change sign as the joints move (the default tanh has
/// none).
pub const CROSS_PLATFORM: Plan = Plan {
    t0: 1.5,
    h: 1e-3,
    steps: 2000,
    every: 100,
    input_every: 250,
    integers: &[("friction_model", 2)],
};

/// The stepped voltage (V) of segment `k`: within the supply limit, and
/// beyond it on one motor at a time (40 V by default), so that the
/// supply's event indicators change sign.
pub fn voltage(segment: usize) -> [f64; 3] {
    const TABLE: [[f64; 3]; 8] = [
        [0.0, 0.0, 0.0],
        [6.0, -3.0, 2.0],
        [12.0, 4.0, -6.0],
        [-8.0, 10.0, 3.0],
        [45.0, -2.0, 1.0],
        [3.0, -44.0, 0.5],
        [-5.0, 2.0, 8.0],
        [0.0, -1.0, 0.0],
    ];
    TABLE[segment % TABLE.len()]
}

/// What a [`drive`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Counts {
    pub time_events: usize,
    pub state_events: usize,
    pub input_events: usize,
    /// Right-hand-side evaluations (setTime, setContinuousStates,
    /// getDerivatives).
    pub rhs: usize,
}

impl Counts {
    pub fn as_record(&self) -> [f64; 4] {
        [
            self.time_events as f64,
            self.state_events as f64,
            self.input_events as f64,
            self.rhs as f64,
        ]
    }
}

/// The host solver's own state, saved with the FMU state.
#[derive(Clone)]
struct Run {
    x: Vec<f64>,
    z: Vec<f64>,
    next: Option<f64>,
    counts: Counts,
}

/// The values a record holds: states, derivatives, event indicators,
/// nominals and the [`JACOBIAN_COLUMNS`].
pub fn record_width(nx: usize, nz: usize) -> usize {
    3 * nx + nz + JACOBIAN_COLUMNS.len() * nx
}

/// The event iteration: discrete-state updates until none is needed.
fn iterate<S: MeSlave>(s: &S) -> Result<Option<f64>, String> {
    for _ in 0..100 {
        let e = s.update_discrete_states()?;
        if e.terminate {
            return Err("the FMU asked to terminate".into());
        }
        if !e.needed {
            return Ok(e.next);
        }
    }
    Err("the event iteration did not end in 100 updates".into())
}

/// An event at the current time: Event Mode, `inputs` set there (an input
/// step), the iteration, Continuous-Time Mode, the states read back.
fn event<S: MeSlave>(s: &S, run: &mut Run, inputs: Option<&[f64; 3]>) -> Result<(), String> {
    s.enter_event_mode()?;
    if let Some(u) = inputs {
        s.set_inputs(u)?;
    }
    run.next = iterate(s)?;
    s.enter_continuous_time_mode()?;
    s.states(&mut run.x)?;
    s.indicators(&mut run.z)
}

fn rhs<S: MeSlave>(s: &S, run: &mut Run, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), String> {
    run.counts.rhs += 1;
    s.set_time(t)?;
    s.set_states(x)?;
    s.derivatives(dx)?;
    match dx.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(format!("derivative {i} = {} at t = {t}", dx[i])),
        None => Ok(()),
    }
}

/// One classical Runge-Kutta step of `run.x` from `t` to `t + h`; the FMU
/// is left at `t + h` with the new states.
fn rk4<S: MeSlave>(s: &S, run: &mut Run, t: f64, h: f64) -> Result<(), String> {
    let n = run.x.len();
    let x = run.x.clone();
    let (mut k1, mut k2, mut k3, mut k4) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut y = vec![0.0; n];
    rhs(s, run, t, &x, &mut k1)?;
    for i in 0..n {
        y[i] = x[i] + 0.5 * h * k1[i];
    }
    rhs(s, run, t + 0.5 * h, &y, &mut k2)?;
    for i in 0..n {
        y[i] = x[i] + 0.5 * h * k2[i];
    }
    rhs(s, run, t + 0.5 * h, &y, &mut k3)?;
    for i in 0..n {
        y[i] = x[i] + h * k3[i];
    }
    rhs(s, run, t + h, &y, &mut k4)?;
    for i in 0..n {
        run.x[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    s.set_time(t + h)?;
    s.set_states(&run.x)
}

/// From `t` to `t1`: split at a time event inside, the step completed,
/// then the events due at `t1` (time, completed-step or state events).
fn advance<S: MeSlave>(s: &S, run: &mut Run, t: f64, t1: f64) -> Result<(), String> {
    let mut t = t;
    while let Some(te) = run.next.filter(|&te| te > t && te < t1) {
        rk4(s, run, t, te - t)?;
        run.counts.time_events += 1;
        event(s, run, None)?;
        t = te;
    }
    rk4(s, run, t, t1 - t)?;
    let asked = s.completed_integrator_step()?;
    let mut z = vec![0.0; run.z.len()];
    s.indicators(&mut z)?;
    let crossed = z.iter().zip(&run.z).any(|(a, b)| (*a > 0.0) != (*b > 0.0));
    let timed = run.next.is_some_and(|te| te <= t1);
    run.z = z;
    if timed || asked || crossed {
        if timed {
            run.counts.time_events += 1;
        } else {
            run.counts.state_events += 1;
        }
        event(s, run, None)?;
    }
    Ok(())
}

/// One record: the states read back, derivatives, event indicators,
/// nominals and the Jacobian columns at the current point.
fn record<S: MeSlave>(s: &S, out: &mut Vec<f64>) -> Result<(), String> {
    let (nx, nz) = (s.nx(), s.nz());
    let mut v = vec![0.0; nx];
    s.states(&mut v)?;
    out.extend_from_slice(&v);
    s.derivatives(&mut v)?;
    out.extend_from_slice(&v);
    let mut z = vec![0.0; nz];
    s.indicators(&mut z)?;
    out.extend_from_slice(&z);
    s.nominals(&mut v)?;
    out.extend_from_slice(&v);
    for (known, k) in JACOBIAN_COLUMNS {
        s.jacobian_column(known, k, &mut v)?;
        out.extend_from_slice(&v);
    }
    Ok(())
}

/// Steps `from..to` of `plan`, each record handed to `each`.
fn run_steps<S: MeSlave>(
    s: &S,
    plan: &Plan,
    run: &mut Run,
    (from, to): (usize, usize),
    each: &mut dyn FnMut(usize, &[f64]),
) -> Result<(), String> {
    let mut rec = Vec::with_capacity(record_width(s.nx(), s.nz()));
    for k in from..to {
        // The solver's time is t0 + k h, not an accumulated sum.
        let t = plan.t0 + k as f64 * plan.h;
        let t1 = plan.t0 + (k + 1) as f64 * plan.h;
        if k > 0 && k % plan.input_every == 0 {
            run.counts.input_events += 1;
            event(s, run, Some(&voltage(k / plan.input_every)))?;
        }
        advance(s, run, t, t1).map_err(|e| format!("step {k} at t = {t}: {e}"))?;
        if (k + 1) % plan.every == 0 {
            rec.clear();
            record(s, &mut rec)?;
            each(k + 1, &rec);
        }
    }
    Ok(())
}

fn bits(v: &[f64]) -> impl Iterator<Item = u64> + '_ {
    v.iter().map(|x| x.to_bits())
}

/// Runs `plan` on `s`, an instance just out of Initialization Mode (in
/// Event Mode), and hands each record (step index, values) to `each`.
/// Halfway, the FMU state is taken in Continuous-Time Mode; after the
/// run it is restored through its serialized bytes and the second half
/// run again: its records and counts must equal the first run's, bit for
/// bit. Ends in Continuous-Time Mode; returns the first run's counts.
pub fn drive<S: MeSlave>(
    s: &S,
    plan: &Plan,
    mut each: impl FnMut(usize, &[f64]),
) -> Result<Counts, String> {
    let (nx, nz) = (s.nx(), s.nz());
    let mut run = Run {
        x: vec![0.0; nx],
        z: vec![0.0; nz],
        next: None,
        counts: Counts::default(),
    };
    s.set_inputs(&voltage(0))?;
    run.next = iterate(s)?;
    s.enter_continuous_time_mode()?;
    s.states(&mut run.x)?;
    s.indicators(&mut run.z)?;
    let mut rec = Vec::with_capacity(record_width(nx, nz));
    record(s, &mut rec)?;
    each(0, &rec);
    let half = plan.steps / 2;
    run_steps(s, plan, &mut run, (0, half), &mut each)?;
    let saved = s.get_state()?;
    let mut again = run.clone();
    let mut first = Vec::new();
    run_steps(s, plan, &mut run, (half, plan.steps), &mut |k, v| {
        each(k, v);
        first.extend(bits(v));
    })?;
    let copy = s.copy_state(saved)?;
    s.free_state(saved)?;
    s.set_state(copy)?;
    let mut second = Vec::new();
    run_steps(s, plan, &mut again, (half, plan.steps), &mut |_, v| {
        second.extend(bits(v))
    })?;
    s.free_state(copy)?;
    if second != first || again.counts != run.counts {
        return Err(format!(
            "the second half again from the FMU state of t = {} differs ({} of {} values, counts {:?} then {:?})",
            plan.t0 + half as f64 * plan.h,
            first.iter().zip(&second).filter(|(a, b)| a != b).count(),
            first.len(),
            run.counts,
            again.counts
        ));
    }
    Ok(run.counts)
}

/// The memcheck drivers' run: 60 steps of 1 ms across the disturbance's
/// first time event at 2.5 s, the voltage stepped every 25 steps, the
/// friction's clamp (event indicators that cross): 240 right-hand sides,
/// 120 more after the FMU state round trip.
pub const MEMCHECK: Plan = Plan {
    t0: 2.47,
    h: 1e-3,
    steps: 60,
    every: 10,
    input_every: 25,
    integers: &[("friction_model", 2)],
};

/// The Model Exchange calls of the memcheck drivers on an instance just
/// out of Initialization Mode: [`drive`] (right-hand sides, event
/// indicators, nominals, Jacobian columns, events, the FMU state round
/// trip in Continuous-Time Mode), which must meet a time event, then a
/// refused call: a state array one too long (the FMU must write nothing;
/// the refusal moves an FMI 2.0 instance to its error state and an FMI
/// 3.0 one to Terminated). Leaves the instance for the caller to free.
pub fn life_cycle<S: MeSlave>(s: &S, plan: &Plan) -> Result<Counts, String> {
    let counts = drive(s, plan, |_, v| {
        std::hint::black_box(v);
    })?;
    if counts.time_events == 0 || counts.rhs < 4 * plan.steps {
        return Err(format!("the run missed what it is there for: {counts:?}"));
    }
    let mut x = vec![f64::NAN; s.nx() + 1];
    if s.states(&mut x).is_ok() {
        return Err("a state array one too long was accepted".into());
    }
    if x.iter().any(|v| !v.is_nan()) {
        return Err("a refused fmi*GetContinuousStates wrote into the array".into());
    }
    Ok(counts)
}

/// [`life_cycle`] through the FMI 2.0 library `f`: a wrong GUID refused,
/// an instance with logging on, the run and refusals, reset, free.
pub fn life_cycle2(f: &Loaded, plan: &Plan) -> Result<Counts, String> {
    let bad = std::ffi::CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    if Inst::new_me(&f.api, &bad, "wrong-guid", false).is_ok() {
        return Err("fmi2Instantiate (Model Exchange) accepted a wrong GUID".into());
    }
    let me = Me2::new(f, "memcheck-me", true, plan)?;
    let counts = life_cycle(&me, plan)?;
    // Out of the error state, as a master recovers an instance.
    me.inst.reset()?;
    Ok(counts)
}

/// [`MeSlave`] over an FMI 2.0 Model Exchange instance of tests/fmi_host.
pub struct Me2<'a> {
    pub inst: Inst<'a>,
    me: MeApi,
    f: &'a Loaded,
    u: [u32; 3],
    derivatives: Vec<u32>,
}

impl<'a> Me2<'a> {
    /// fmi2Instantiate as Model Exchange, the plan's parameters set, setup
    /// at its `t0`, Initialization Mode, exit: the instance is then in
    /// Event Mode.
    pub fn new(f: &'a Loaded, name: &str, logging: bool, plan: &Plan) -> Result<Me2<'a>, String> {
        let inst = Inst::new_me(&f.api, &f.guid, name, logging)?;
        let me = f.api.me.ok_or("no Model Exchange functions")?;
        for &(name, v) in plan.integers {
            let vr = f.int_vr(name)?;
            // SAFETY: a live instance; one value reference, one value.
            let s = unsafe { (f.api.set_integer)(inst.c, &vr, 1, &v) };
            inst.ok("fmi2SetInteger", s)?;
        }
        inst.init(plan.t0)?;
        let vr = |n: &str| f.vr(n);
        let mut derivatives = Vec::new();
        for block in ["q", "qd", "I", "xi"] {
            for k in 1..=3 {
                derivatives.push(vr(&format!("der({block}[{k}])"))?);
            }
        }
        if derivatives.len() != f.nx {
            return Err(format!("{}: {} states, not 12", f.id, f.nx));
        }
        Ok(Me2 {
            u: [vr("u[1]")?, vr("u[2]")?, vr("u[3]")?],
            inst,
            me,
            f,
            derivatives,
        })
    }

    fn call(&self, what: &str, s: fmi2Status) -> Result<(), String> {
        self.inst.ok(what, s)
    }
}

impl MeSlave for Me2<'_> {
    type State = fmi2FMUstate;
    fn nx(&self) -> usize {
        self.f.nx
    }
    fn nz(&self) -> usize {
        self.f.nz
    }
    fn set_inputs(&self, u: &[f64; 3]) -> Result<(), String> {
        self.inst.set_ok(&self.u, u)
    }
    fn set_time(&self, t: f64) -> Result<(), String> {
        // SAFETY: a live Model Exchange instance of the library `me` came
        // from.
        self.call("fmi2SetTime", unsafe { (self.me.set_time)(self.inst.c, t) })
    }
    fn set_states(&self, x: &[f64]) -> Result<(), String> {
        // SAFETY: a live Model Exchange instance of the library `me` came
        // from; each array as long as the length passed.
        self.call("fmi2SetContinuousStates", unsafe {
            (self.me.set_continuous_states)(self.inst.c, x.as_ptr(), x.len())
        })
    }
    fn states(&self, x: &mut [f64]) -> Result<(), String> {
        // SAFETY: a live Model Exchange instance of the library `me` came
        // from; each array as long as the length passed.
        self.call("fmi2GetContinuousStates", unsafe {
            (self.me.get_continuous_states)(self.inst.c, x.as_mut_ptr(), x.len())
        })
    }
    fn derivatives(&self, dx: &mut [f64]) -> Result<(), String> {
        // SAFETY: a live Model Exchange instance of the library `me` came
        // from; each array as long as the length passed.
        self.call("fmi2GetDerivatives", unsafe {
            (self.me.get_derivatives)(self.inst.c, dx.as_mut_ptr(), dx.len())
        })
    }
    fn indicators(&self, z: &mut [f64]) -> Result<(), String> {
        // SAFETY: a live Model Exchange instance of the library `me` came
        // from; each array as long as the length passed.
        self.call("fmi2GetEventIndicators", unsafe {
            (self.me.get_event_indicators)(self.inst.c, z.as_mut_ptr(), z.len())
        })
    }
    fn nominals(&self, x: &mut [f64]) -> Result<(), String> {
        // SAFETY: a live Model Exchange instance of the library `me` came
        // from; each array as long as the length passed.
        self.call("fmi2GetNominalsOfContinuousStates", unsafe {
            (self.me.get_nominals)(self.inst.c, x.as_mut_ptr(), x.len())
        })
    }
    fn jacobian_column(&self, known: &str, k: usize, out: &mut [f64]) -> Result<(), String> {
        // The whole array as knowns, seeded at element k, as FMI 3.0 must
        // (a value reference there names the array): the same call.
        let mut knowns = [0u32; 3];
        for (j, vr) in knowns.iter_mut().enumerate() {
            *vr = self.f.vr(&format!("{known}[{}]", j + 1))?;
        }
        let mut seed = [0.0; 3];
        seed[k] = 1.0;
        if out.len() != self.derivatives.len() {
            return Err("a Jacobian column has one value per state".into());
        }
        // SAFETY: a live Model Exchange instance of the library `me` came
        // from; each array as long as the length passed.
        self.call("fmi2GetDirectionalDerivative", unsafe {
            (self.inst.api.get_directional_derivative)(
                self.inst.c,
                self.derivatives.as_ptr(),
                self.derivatives.len(),
                knowns.as_ptr(),
                3,
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        })
    }
    fn enter_event_mode(&self) -> Result<(), String> {
        // SAFETY: a live Model Exchange instance of the library `me` came
        // from; each array as long as the length passed.
        self.call("fmi2EnterEventMode", unsafe {
            (self.me.enter_event_mode)(self.inst.c)
        })
    }
    fn update_discrete_states(&self) -> Result<Events, String> {
        let mut e = fmi2EventInfo::default();
        // SAFETY: a live Model Exchange instance of the library `me` came
        // from; each array as long as the length passed.
        self.call("fmi2NewDiscreteStates", unsafe {
            (self.me.new_discrete_states)(self.inst.c, &mut e)
        })?;
        Ok(Events {
            needed: e.newDiscreteStatesNeeded != fmi2False,
            terminate: e.terminateSimulation != fmi2False,
            states_changed: e.valuesOfContinuousStatesChanged != fmi2False,
            next: (e.nextEventTimeDefined != fmi2False).then_some(e.nextEventTime),
        })
    }
    fn enter_continuous_time_mode(&self) -> Result<(), String> {
        // SAFETY: a live Model Exchange instance of the library `me` came
        // from; each array as long as the length passed.
        self.call("fmi2EnterContinuousTimeMode", unsafe {
            (self.me.enter_continuous_time_mode)(self.inst.c)
        })
    }
    fn completed_integrator_step(&self) -> Result<bool, String> {
        let (mut enter, mut terminate) = (fmi2True, fmi2True);
        // SAFETY: a live Model Exchange instance of the library `me` came
        // from; each array as long as the length passed.
        self.call("fmi2CompletedIntegratorStep", unsafe {
            (self.me.completed_integrator_step)(self.inst.c, fmi2True, &mut enter, &mut terminate)
        })?;
        if terminate != fmi2False {
            return Err("fmi2CompletedIntegratorStep asked to terminate".into());
        }
        Ok(enter != fmi2False)
    }
    fn get_state(&self) -> Result<fmi2FMUstate, String> {
        let mut st = std::ptr::null_mut();
        self.inst.get_state(&mut st)?;
        Ok(st)
    }
    fn set_state(&self, st: fmi2FMUstate) -> Result<(), String> {
        self.inst.set_state(st)
    }
    fn copy_state(&self, st: fmi2FMUstate) -> Result<fmi2FMUstate, String> {
        let bytes = self.inst.serialize(st)?;
        let mut back = std::ptr::null_mut();
        self.call(
            "fmi2DeSerializeFMUstate",
            self.inst.deserialize(&bytes, &mut back),
        )?;
        Ok(back)
    }
    fn free_state(&self, mut st: fmi2FMUstate) -> Result<(), String> {
        self.inst.free_state(&mut st)
    }
}
