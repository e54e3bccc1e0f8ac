//! fmi2Get*/fmi2Set*: value references checked before anything is read
//! or written, and a set is all-or-nothing.

use super::{Instance, Status};
use crate::ctypes as c;
use crate::model::FmuModel;
use crate::shared::{set_index, settable_in};
use crate::state::{Func, State};
use crate::variables::{Causality, Kind, Values, Variability, Variable};

/// `Some(first)` when `vrs` is `first, first + 1, ...` (not empty). The
/// comparison is branch-free so that it vectorizes; a run that wraps past
/// `u32::MAX` ends beyond every value vector and goes the checked way.
#[inline]
fn run_start(vrs: &[u32]) -> Option<usize> {
    let first = *vrs.first()?;
    let broken = vrs
        .iter()
        .zip(0u32..)
        .fold(false, |b, (&vr, k)| b | (vr != first.wrapping_add(k)));
    (!broken).then_some(first as usize)
}

impl<M: FmuModel> Instance<M> {
    fn lookup(&self, kind: Kind, vr: u32) -> Option<&Variable> {
        match kind {
            Kind::Real => self.consts.table.real(vr as usize),
            Kind::Integer => self.consts.table.int(vr as usize),
        }
    }

    fn unknown_vr(&mut self, f: Func, kind: Kind, vr: u32) -> Status {
        let f = self.call(f);
        self.fail(c::fmi2Error, || {
            format!("{f}: unknown value reference {vr} (no {kind:?} variable has it)")
        })
    }

    /// Brings outputs up to date before a get in Initialization Mode.
    ///
    /// A get after a set without a doStep in between (which 4_2 calls "not
    /// allowed" in slaveInitialized) is answered, on purpose: no output
    /// depends directly on an input, so the answer is the outputs of the
    /// current communication point, and fmu-manipulation-toolbox's
    /// fmucontainer makes exactly that call after initialization
    /// (docs/fmi.md).
    ///
    /// A Model Exchange instance also brings its derivatives and outputs up
    /// to date in Event and Continuous-Time Mode (after a set of a state, an
    /// input or the time), and in Initialization Mode computes the initial
    /// derivatives from a model built on the current values.
    #[inline]
    pub(super) fn refresh_initial(&mut self, f: Func) -> Result<(), Status> {
        if self.state == State::InitializationMode && self.init_dirty {
            if let Err(e) = M::initial_outputs(&mut self.values, self.start_time) {
                let f = self.call(f);
                return Err(self.fail(c::fmi2Error, || {
                    format!("{f}: cannot compute initial outputs: {e}")
                }));
            }
            if let Some(hooks) = self.me {
                let t0 = self.start_time;
                let evaluated = M::start(&mut self.values, t0)
                    .and_then(|mut m| (hooks.evaluate)(&mut m, &mut self.values, t0));
                if let Err(e) = evaluated {
                    let f = self.call(f);
                    return Err(self.fail(c::fmi2Error, || {
                        format!("{f}: cannot compute the initial derivatives: {e}")
                    }));
                }
            }
            self.init_dirty = false;
        } else if self.me_dirty
            && matches!(self.state, State::EventMode | State::ContinuousTimeMode)
        {
            return self.evaluate(f);
        }
        Ok(())
    }

    /// fmi2GetReal and fmi2GetInteger: every value reference is checked
    /// before anything is written; a batch of consecutive value references
    /// (what masters send for a vector port) is checked by one comparison
    /// and copied as one slice.
    #[inline]
    fn get_values<T: Copy>(
        &mut self,
        f: Func,
        kind: Kind,
        vrs: &[u32],
        out: &mut [T],
        of: fn(&Values) -> &[T],
    ) -> Status {
        // Value references are positions (variables.rs): known exactly
        // when inside the value vector.
        let n = of(&self.values).len();
        let run = run_start(vrs).filter(|&a| a + vrs.len() <= n);
        if run.is_none() {
            if let Some(&vr) = vrs.iter().find(|&&vr| vr as usize >= n) {
                return self.unknown_vr(f, kind, vr);
            }
        }
        if let Err(s) = self.refresh_initial(f) {
            return s;
        }
        let src = of(&self.values);
        match run {
            Some(a) => {
                for (o, x) in out.iter_mut().zip(&src[a..a + vrs.len()]) {
                    *o = *x;
                }
            }
            None => {
                for (o, &vr) in out.iter_mut().zip(vrs) {
                    *o = src[vr as usize];
                }
            }
        }
        c::fmi2OK
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        self.get_values(Func::GetReal, Kind::Real, vrs, out, |v| &v.real)
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        self.get_values(Func::GetInteger, Kind::Integer, vrs, out, |v| &v.int)
    }

    /// The per-variable conditions of the state table (its numbers 1, 3, 6),
    /// with the reason of a refusal.
    fn settable(&self, v: &Variable) -> Result<(), String> {
        if v.variability == Variability::Constant {
            return Err(format!("{} is a constant", v.name));
        }
        if settable_in(v, self.state, self.set_rules) {
            return Ok(());
        }
        Err(match (self.state, v.causality) {
            (State::Instantiated, Causality::Input) => format!(
                "{} is an input: inputs have no initial attribute and can be set from Initialization Mode on (4_2)",
                v.name
            ),
            (State::StepComplete, Causality::Parameter) => {
                format!("{} is a fixed parameter: it cannot be set after initialization", v.name)
            }
            _ => format!(
                "{} ({}) cannot be set in state {}",
                v.name,
                v.causality.as_str(),
                self.state_name(self.state)
            ),
        })
    }

    /// The common part of fmi2SetReal and fmi2SetInteger (`to_f64` gives the
    /// value the rules compare).
    ///
    /// Fast path: every element is checked against the precomputed range of
    /// its value reference in the current state (`shared::SetRange`: empty
    /// where the variable cannot be set in this state, else [min, max]
    /// clamped to the finite numbers), two comparisons that read no string.
    /// If any element fails, the call is
    /// answered by `set_values_checked`, the element-by-element check that
    /// finds the first problem and words the refusal; the rules accept
    /// exactly what it accepts (`shared.rs`, tested there), so the
    /// behaviour is the same either way.
    #[inline]
    fn set_values<T: Copy>(
        &mut self,
        f: Func,
        kind: Kind,
        vrs: &[u32],
        vals: &[T],
        to_f64: fn(T) -> f64,
        of: fn(&mut Values) -> &mut [T],
    ) -> Status {
        // The state check above leaves only states with ranges.
        let Some(i) = set_index(self.state, self.set_rules) else {
            return self.set_values_checked(f, kind, vrs, |k| to_f64(vals[k]));
        };
        let ranges = match kind {
            Kind::Real => &self.consts.real_ranges[i],
            Kind::Integer => &self.consts.int_ranges[i],
        };
        let all_ok = vrs.iter().zip(vals).all(|(&vr, &x)| {
            ranges
                .get(vr as usize)
                .is_some_and(|r| r.accepts(to_f64(x)))
        });
        if !all_ok || vals.len() < vrs.len() {
            return self.set_values_checked(f, kind, vrs, |k| to_f64(vals[k]));
        }
        let dst = of(&mut self.values);
        for (&vr, &x) in vrs.iter().zip(vals) {
            dst[vr as usize] = x;
        }
        if !vrs.is_empty() {
            self.init_dirty = true;
            self.me_dirty = true;
        }
        c::fmi2OK
    }

    /// `set_values` element by element: the first unknown or unsettable
    /// variable is an fmi2Error, a value out of range an fmi2Discard (after
    /// the whole batch was checked for errors); nothing is stored unless
    /// every element passes.
    #[cold]
    #[inline(never)]
    fn set_values_checked(
        &mut self,
        f: Func,
        kind: Kind,
        vrs: &[u32],
        vals: impl Fn(usize) -> f64,
    ) -> Status {
        let mut discard: Option<String> = None;
        for (k, &vr) in vrs.iter().enumerate() {
            let Some(v) = self.lookup(kind, vr) else {
                return self.unknown_vr(f, kind, vr);
            };
            if let Err(e) = self.settable(v) {
                let f = self.call(f);
                return self.fail(c::fmi2Error, || format!("{f}: {e}"));
            }
            if let Err(e) = v.check(vals(k)) {
                discard.get_or_insert(e);
            }
        }
        if let Some(e) = discard {
            let f = self.call(f);
            return self.fail(c::fmi2Discard, || {
                format!("{f}: {e}; refused, nothing of this call was stored")
            });
        }
        for (k, &vr) in vrs.iter().enumerate() {
            match kind {
                Kind::Real => self.values.real[vr as usize] = vals(k),
                Kind::Integer => self.values.int[vr as usize] = vals(k) as i32,
            }
        }
        if !vrs.is_empty() {
            self.init_dirty = true;
            self.me_dirty = true;
        }
        c::fmi2OK
    }

    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> Status {
        self.set_values(Func::SetReal, Kind::Real, vrs, vals, |x| x, |v| &mut v.real)
    }

    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> Status {
        self.set_values(Func::SetInteger, Kind::Integer, vrs, vals, f64::from, |v| {
            &mut v.int
        })
    }

    /// Boolean and String: these FMUs have no such variables.
    pub fn no_variables_of(&mut self, f: Func, type_name: &str, vrs: &[u32]) -> Status {
        match vrs.first() {
            None => c::fmi2OK,
            Some(vr) => {
                let (vr, f) = (*vr, self.call(f));
                self.fail(c::fmi2Error, || {
                    format!(
                        "{f}: unknown value reference {vr} (this FMU has no {type_name} variables)"
                    )
                })
            }
        }
    }
}
