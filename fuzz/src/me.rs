//! The Model Exchange calls of the fuzz harness, written once for both
//! versions: [`op`] interprets the fuzzer's bytes as one Model Exchange
//! operation on an instance through [`MeCalls`], which
//! [`crate::run_calls`] (FMI 2.0) and [`crate::fmi3::run_calls3`] (FMI
//! 3.0) implement over their function tables. The same operations run on
//! Model Exchange instances (the plant) and on Co-Simulation instances,
//! where every one of them must be refused.
//!
//! What every answer must satisfy, whatever came before:
//! - a status of the standard's enumeration, never Fatal (a caught
//!   panic) or Pending;
//! - a Model Exchange function called on a Co-Simulation instance answers
//!   Error;
//! - every Error comes with a message to the logger (unless the master
//!   switched the error category off);
//! - an array read (states, derivatives, event indicators, nominals)
//!   answers OK only with the model's length and only finite values; a
//!   state array of the wrong length, or with a NaN or an infinity, and a
//!   non-finite time are refused; NULL arrays are refused;
//! - a directional derivative answers OK only for knowns that are states
//!   or inputs and unknowns that are derivatives or outputs, with the
//!   right lengths, and then finite values for moderate seeds;
//! - the state machine (3_2, 3.0.2's 3_2): no discrete-state update in
//!   Continuous-Time Mode, no continuous states or completed integrator
//!   step in Event Mode (where the harness knows the mode);
//! - an FMU state taken and restored (serialized, deserialized) in Event
//!   or Continuous-Time Mode gives the same derivatives and event
//!   indicators, bit for bit. Not where the mode is unknown: in FMI 2.0's
//!   error state the reads answer the values last computed (for
//!   inspection) and a restored state computes them afresh.

use crate::Bytes;

/// A status of either version; Fatal and Pending fail the run where they
/// are mapped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum St {
    Ok,
    Warning,
    Discard,
    Error,
}

/// The mode of an instance as far as the harness knows it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Instantiated,
    Initialization,
    Event,
    ContinuousTime,
}

/// What the harness tracks of a Model Exchange instance.
#[derive(Clone, Copy, Debug)]
pub struct Track {
    /// None where the harness cannot know it (after an error, a restored
    /// FMU state, a call of the version's own interpreter).
    pub mode: Option<Mode>,
    /// The time last set.
    pub t: f64,
    /// Whether an error is known to reach the logger (the master may have
    /// switched its category off).
    pub errors_logged: bool,
}

impl Track {
    pub fn new(me: bool) -> Track {
        Track {
            mode: me.then_some(Mode::Instantiated),
            t: 0.0,
            errors_logged: true,
        }
    }
}

/// The model's Model Exchange description as the harness needs it.
#[derive(Clone, Debug, Default)]
pub struct MeInfo {
    pub nx: usize,
    pub nz: usize,
    /// Value references a directional derivative may take as knowns
    /// (states, inputs) and as unknowns (derivatives, outputs), and the
    /// number of values each holds (arrays in FMI 3.0).
    pub knowns: Vec<(u32, usize)>,
    pub unknowns: Vec<(u32, usize)>,
    /// One past the largest value reference.
    pub n_vr: u32,
}

impl MeInfo {
    /// The total number of values of `vrs` in `set`, or None when one is
    /// not in it.
    fn total(set: &[(u32, usize)], vrs: &[u32]) -> Option<usize> {
        vrs.iter()
            .map(|vr| set.iter().find(|(v, _)| v == vr).map(|&(_, n)| n))
            .sum()
    }
}

/// The array reads of Model Exchange.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Read {
    States,
    Derivatives,
    Indicators,
    Nominals,
}

/// The Model Exchange calls of one instance of either version.
///
/// # Safety
/// Implementations call into the FMU: the instance must be live and every
/// slice is passed with its own length.
pub trait MeCalls {
    type State: Copy;
    /// The instance was instantiated as Model Exchange.
    fn is_me(&self) -> bool;
    fn info(&self) -> &MeInfo;
    /// Messages the logger received so far.
    fn logs(&self) -> usize;
    /// Whether nSeed and nSensitivity are arguments (FMI 3.0) or follow
    /// from the counts (FMI 2.0).
    fn free_lengths(&self) -> bool;
    /// # Safety
    /// See the trait.
    unsafe fn enter_event_mode(&self) -> St;
    /// (status, newDiscreteStatesNeeded).
    ///
    /// # Safety
    /// See the trait.
    unsafe fn update_discrete_states(&self) -> (St, bool);
    /// # Safety
    /// See the trait.
    unsafe fn enter_continuous_time_mode(&self) -> St;
    /// # Safety
    /// See the trait.
    unsafe fn completed_integrator_step(&self, no_prior: bool) -> St;
    /// # Safety
    /// See the trait.
    unsafe fn set_time(&self, t: f64) -> St;
    /// # Safety
    /// See the trait.
    unsafe fn set_states(&self, x: &[f64]) -> St;
    /// # Safety
    /// See the trait.
    unsafe fn read(&self, what: Read, out: &mut [f64]) -> St;
    /// NULL arrays with length `n` for the reads and setContinuousStates.
    ///
    /// # Safety
    /// See the trait.
    unsafe fn null_arrays(&self, n: usize) -> [St; 2];
    /// # Safety
    /// See the trait; with `free_lengths` false, `seed` and `out` are as
    /// long as `knowns` and `unknowns`.
    unsafe fn directional(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> St;
    /// # Safety
    /// See the trait.
    unsafe fn get_state(&self) -> Option<Self::State>;
    /// Serialized and deserialized into a new handle.
    ///
    /// # Safety
    /// See the trait; `s` a live state of this instance.
    unsafe fn copy_state(&self, s: Self::State) -> Option<Self::State>;
    /// # Safety
    /// See the trait; `s` a live state of this instance.
    unsafe fn set_state(&self, s: Self::State) -> St;
    /// # Safety
    /// See the trait; `s` a live state of this instance, not used again.
    unsafe fn free_state(&self, s: Self::State) -> St;
}

/// Checks an answer against what every call must satisfy, and updates
/// the tracked mode.
fn answer<C: MeCalls>(c: &C, tr: &mut Track, logs: usize, r: St, what: &str) -> St {
    if !c.is_me() {
        assert_eq!(
            r,
            St::Error,
            "{what} on a Co-Simulation instance answered {r:?}"
        );
    }
    if r == St::Error {
        if tr.errors_logged {
            assert!(c.logs() > logs, "{what} answered Error without a message");
        }
        tr.mode = None;
    }
    r
}

/// Calls `$call` (an unsafe call of `$c`) and checks its answer.
macro_rules! call {
    ($c:ident, $tr:ident, $what:expr, $call:expr) => {{
        let logs = $c.logs();
        // SAFETY: the caller's contract (`op`).
        let r = unsafe { $call };
        answer($c, $tr, logs, r, $what)
    }};
}

/// A state vector: near the model's scale, or anything.
fn states(b: &mut Bytes, n: usize) -> Vec<f64> {
    let wild = b.u8().is_multiple_of(3);
    (0..n)
        .map(|_| {
            if wild {
                b.real()
            } else {
                (b.u8() as f64 - 128.0) / 64.0
            }
        })
        .collect()
}

/// A length: the right one, or anything up to twice it plus 3.
fn length(b: &mut Bytes, right: usize) -> usize {
    if !b.u8().is_multiple_of(4) {
        right
    } else {
        b.u8() as usize % (2 * right + 4)
    }
}

/// Interprets the next bytes as one Model Exchange operation on `c` and
/// checks the answers (see the module docs). Returns whether an answer
/// was Error (FMI 3.0: the instance is then in Terminated).
///
/// # Safety
/// `c` is a live instance of its library; the calls pass only the
/// pointers the standard allows (arrays as long as the lengths passed or
/// NULL, live state handles of this instance).
pub unsafe fn op<C: MeCalls>(c: &C, b: &mut Bytes, tr: &mut Track) -> bool {
    let before = tr.mode;
    let info = c.info().clone();
    let (nx, nz) = (info.nx, info.nz);
    let errored = std::cell::Cell::new(false);
    let note = |r: St| {
        if r == St::Error {
            errored.set(true);
        }
        r
    };
    match b.u8() % 12 {
        0 => {
            if note(call!(c, tr, "enterEventMode", c.enter_event_mode())) == St::Ok {
                tr.mode = Some(Mode::Event);
            }
        }
        1 => {
            let logs = c.logs();
            // SAFETY: the caller's contract.
            let (r, _) = unsafe { c.update_discrete_states() };
            let r = note(answer(c, tr, logs, r, "updateDiscreteStates"));
            if before == Some(Mode::ContinuousTime) {
                assert_eq!(
                    r,
                    St::Error,
                    "a discrete-state update in Continuous-Time Mode"
                );
            }
        }
        2 => {
            let r = note(call!(
                c,
                tr,
                "enterContinuousTimeMode",
                c.enter_continuous_time_mode()
            ));
            if r == St::Ok {
                tr.mode = Some(Mode::ContinuousTime);
            }
        }
        3 => {
            let no_prior = b.u8().is_multiple_of(2);
            let r = note(call!(
                c,
                tr,
                "completedIntegratorStep",
                c.completed_integrator_step(no_prior)
            ));
            if before == Some(Mode::Event) {
                assert_eq!(r, St::Error, "completedIntegratorStep in Event Mode");
            }
        }
        4 => {
            let t = match b.u8() % 5 {
                0 => b.real(),
                1 => tr.t - 1e-3,
                2 => tr.t,
                _ => tr.t + 1e-3,
            };
            let r = note(call!(c, tr, "setTime", c.set_time(t)));
            if !t.is_finite() {
                assert_ne!(r, St::Ok, "setTime({t}) answered OK");
            }
            if r == St::Ok {
                tr.t = t;
            }
        }
        5 => {
            let n = length(b, nx);
            let x = states(b, n);
            let r = note(call!(c, tr, "setContinuousStates", c.set_states(&x)));
            if n != nx || x.iter().any(|v| !v.is_finite()) {
                assert_ne!(r, St::Ok, "setContinuousStates({x:?}) answered OK");
            }
            if before == Some(Mode::Event) {
                assert_eq!(r, St::Error, "setContinuousStates in Event Mode");
            }
        }
        6 => {
            let (what, right) = match b.u8() % 4 {
                0 => (Read::States, nx),
                1 => (Read::Derivatives, nx),
                2 => (Read::Indicators, nz),
                _ => (Read::Nominals, nx),
            };
            let n = length(b, right);
            let mut out = vec![f64::NAN; n];
            let r = note(call!(c, tr, "a read", c.read(what, &mut out)));
            if r == St::Ok {
                assert_eq!(n, right, "{what:?} OK with length {n}");
                assert!(
                    out.iter().all(|v| v.is_finite()),
                    "{what:?} OK with a non-finite value: {out:?}"
                );
            }
        }
        7 => {
            let pick = |b: &mut Bytes, set: &[(u32, usize)]| -> Vec<u32> {
                let n = 1 + b.u8() as usize % 4;
                (0..n)
                    .map(|_| match (set.is_empty(), b.u8() % 4) {
                        (false, 0..=2) => set[b.u8() as usize % set.len()].0,
                        _ => b.vr(info.n_vr),
                    })
                    .collect()
            };
            let knowns = pick(b, &info.knowns);
            let unknowns = pick(b, &info.unknowns);
            let right_seed = MeInfo::total(&info.knowns, &knowns);
            let right_out = MeInfo::total(&info.unknowns, &unknowns);
            let (ns, no) = if c.free_lengths() {
                (
                    right_seed.map_or(b.u8() as usize % 8, |n| length(b, n)),
                    right_out.map_or(b.u8() as usize % 8, |n| length(b, n)),
                )
            } else {
                (knowns.len(), unknowns.len())
            };
            let seed: Vec<f64> = (0..ns)
                .map(|_| {
                    if b.u8().is_multiple_of(4) {
                        b.real()
                    } else {
                        (b.u8() as f64 - 128.0) / 64.0
                    }
                })
                .collect();
            let mut out = vec![f64::NAN; no];
            let r = note(call!(
                c,
                tr,
                "getDirectionalDerivative",
                c.directional(&unknowns, &knowns, &seed, &mut out)
            ));
            if r == St::Ok {
                let lengths =
                    !c.free_lengths() || (Some(ns) == right_seed && Some(no) == right_out);
                assert!(
                    right_seed.is_some() && right_out.is_some() && lengths,
                    "directional derivative OK for knowns {knowns:?} ({ns} seeds), unknowns {unknowns:?} ({no} values)"
                );
                assert!(seed.iter().all(|v| v.is_finite()), "OK with seed {seed:?}");
                if seed.iter().all(|v| v.abs() <= 4.0) {
                    assert!(
                        out.iter().all(|v| v.is_finite()),
                        "directional derivative OK with a non-finite value: {out:?}"
                    );
                }
            }
        }
        8 => {
            // Explicit Euler steps of 1 ms, the calls a solver makes, to
            // go deep into a run.
            let n = 1 + b.u8() as usize % 32;
            let (mut x, mut dx) = (vec![0.0; nx], vec![0.0; nx]);
            for _ in 0..n {
                if note(call!(
                    c,
                    tr,
                    "getContinuousStates",
                    c.read(Read::States, &mut x)
                )) != St::Ok
                    || note(call!(
                        c,
                        tr,
                        "getDerivatives",
                        c.read(Read::Derivatives, &mut dx)
                    )) != St::Ok
                {
                    break;
                }
                for (xi, di) in x.iter_mut().zip(&dx) {
                    *xi += 1e-3 * di;
                }
                let t = tr.t + 1e-3;
                if note(call!(c, tr, "setTime", c.set_time(t))) != St::Ok {
                    break;
                }
                tr.t = t;
                if note(call!(c, tr, "setContinuousStates", c.set_states(&x))) != St::Ok
                    || note(call!(
                        c,
                        tr,
                        "completedIntegratorStep",
                        c.completed_integrator_step(true)
                    )) != St::Ok
                {
                    break;
                }
            }
        }
        9 if matches!(tr.mode, Some(Mode::Event | Mode::ContinuousTime)) => {
            // An FMU state round trip: the same derivatives and event
            // indicators, bit for bit.
            let (mut d0, mut z0) = (vec![0.0; nx], vec![0.0; nz]);
            if note(call!(
                c,
                tr,
                "getDerivatives",
                c.read(Read::Derivatives, &mut d0)
            )) != St::Ok
                || note(call!(
                    c,
                    tr,
                    "getEventIndicators",
                    c.read(Read::Indicators, &mut z0)
                )) != St::Ok
            {
                return errored.get();
            }
            // SAFETY (this block): the caller's contract; the states are
            // made and freed here.
            unsafe {
                // Reads answered: the instance can give its state.
                let st = c
                    .get_state()
                    .expect("fmi*GetFMUstate after good reads refused");
                let back = c.copy_state(st).expect("its own serialized state refused");
                assert_eq!(c.set_state(back), St::Ok, "set of its own state");
                let (mut d1, mut z1) = (vec![0.0; nx], vec![0.0; nz]);
                assert_eq!(c.read(Read::Derivatives, &mut d1), St::Ok);
                assert_eq!(c.read(Read::Indicators, &mut z1), St::Ok);
                let same =
                    |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
                assert!(
                    same(&d0, &d1) && same(&z0, &z1),
                    "an FMU state round trip changed the derivatives or indicators:\n{d0:?} {z0:?}\n{d1:?} {z1:?}"
                );
                assert_eq!(c.free_state(back), St::Ok);
                assert_eq!(c.free_state(st), St::Ok);
            }
        }
        9 => {
            // Where the mode is unknown: the round trip without the
            // comparison.
            // SAFETY: the caller's contract; the states are made and freed
            // here.
            unsafe {
                if let Some(st) = c.get_state() {
                    if let Some(back) = c.copy_state(st) {
                        note(c.set_state(back));
                        assert_eq!(c.free_state(back), St::Ok);
                    }
                    assert_eq!(c.free_state(st), St::Ok);
                }
            }
            tr.mode = None;
        }
        10 => {
            let n = 1 + b.u8() as usize % 16;
            let logs = c.logs();
            // SAFETY: the caller's contract; NULL arrays are refused, not
            // dereferenced.
            for r in unsafe { c.null_arrays(n) } {
                assert_eq!(r, St::Error, "a NULL array of length {n} answered {r:?}");
            }
            if tr.errors_logged {
                assert!(c.logs() > logs, "NULL arrays refused without a message");
            }
            tr.mode = None;
            errored.set(true);
        }
        _ => {
            // The event iteration, as a master runs it.
            if note(call!(c, tr, "enterEventMode", c.enter_event_mode())) != St::Ok {
                return errored.get();
            }
            tr.mode = Some(Mode::Event);
            for _ in 0..8 {
                let logs = c.logs();
                // SAFETY: the caller's contract.
                let (r, needed) = unsafe { c.update_discrete_states() };
                if note(answer(c, tr, logs, r, "updateDiscreteStates")) != St::Ok || !needed {
                    break;
                }
            }
            if note(call!(
                c,
                tr,
                "enterContinuousTimeMode",
                c.enter_continuous_time_mode()
            )) == St::Ok
            {
                tr.mode = Some(Mode::ContinuousTime);
            }
        }
    }
    errored.get()
}
