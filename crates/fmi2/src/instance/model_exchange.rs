//! The Model Exchange calls (3_2): event handling, time and continuous
//! states, derivatives, event indicators and directional derivatives.
//!
//! The continuous states live in the instance's values at their value
//! references (the table marks them), so fmi2SetContinuousStates, an
//! fmi2SetReal of a state in Continuous-Time Mode and fmi2SetFMUstate all
//! write one place. The derivatives and outputs are computed when they are
//! read after something they depend on changed ([`Instance::evaluate`]), as
//! 3_2 allows: a solver that sets the states and reads the derivatives pays
//! one model evaluation per read.

use super::{Instance, Status};
use crate::ctypes as c;
use crate::model::{ContinuousModel, FmuModel, ModelError};
use crate::shared::SetRules;
use crate::state::{Func, State};
use crate::variables::Values;

/// What the generic paths of an instance (exitInitializationMode, gets)
/// need of a model's continuous-time form, as plain functions: the C
/// boundary of a Model Exchange export fills them in, so the layer's
/// Co-Simulation code stays generic over every [`FmuModel`].
pub struct MeHooks<M> {
    pub check: fn(&M, &Values) -> Result<(), ModelError>,
    pub evaluate: fn(&mut M, &mut Values, f64) -> Result<(), ModelError>,
}

impl<M> Clone for MeHooks<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for MeHooks<M> {}

impl<M: ContinuousModel> MeHooks<M> {
    pub fn of() -> Self {
        MeHooks {
            check: M::check_continuous,
            evaluate: M::evaluate,
        }
    }
}

/// fmi2NewDiscreteStates' answer ([`c::fmi2EventInfo`] in Rust types).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub nominals_changed: bool,
    pub states_changed: bool,
    pub next_event_time: Option<f64>,
}

impl EventInfo {
    pub fn to_c(self) -> c::fmi2EventInfo {
        let b = |x: bool| if x { c::fmi2True } else { c::fmi2False };
        c::fmi2EventInfo {
            newDiscreteStatesNeeded: b(self.new_discrete_states_needed),
            terminateSimulation: b(self.terminate_simulation),
            nominalsOfContinuousStatesChanged: b(self.nominals_changed),
            valuesOfContinuousStatesChanged: b(self.states_changed),
            nextEventTimeDefined: b(self.next_event_time.is_some()),
            nextEventTime: self.next_event_time.unwrap_or(0.0),
        }
    }
}

impl<M: FmuModel> Instance<M> {
    /// Brings the derivatives and outputs in `values` up to date.
    pub(super) fn evaluate(&mut self, f: Func) -> Result<(), Status> {
        let (Some(hooks), Some(model)) = (self.me, self.model.as_mut()) else {
            return Ok(());
        };
        match (hooks.evaluate)(model, &mut self.values, self.time) {
            Ok(()) => {
                self.me_dirty = false;
                Ok(())
            }
            Err(e) => {
                let (f, t) = (self.call(f), self.time);
                Err(self.fail(c::fmi2Error, || format!("{f} at t = {t}: {e}")))
            }
        }
    }

    /// The end of Initialization Mode of a Model Exchange instance: the
    /// parameters must have a continuous-time form; the derivatives are
    /// computed; the instance enters Event Mode (3_2).
    pub(super) fn enter_initial_event_mode(&mut self) -> Status {
        let f = self.call(Func::ExitInitializationMode);
        let (Some(hooks), Some(model)) = (self.me, self.model.as_ref()) else {
            return self.fail(c::fmi2Error, || format!("{f}: no running model (internal)"));
        };
        if let Err(e) = (hooks.check)(model, &self.values) {
            self.model = None;
            return self.fail(c::fmi2Error, || {
                format!("{f}: no Model Exchange form for these parameters: {e}")
            });
        }
        self.me_dirty = true;
        if let Err(s) = self.evaluate(Func::ExitInitializationMode) {
            self.model = None;
            return s;
        }
        self.state = State::EventMode;
        self.last_event_time = self.start_time;
        self.completed_steps = [self.start_time; 2];
        c::fmi2OK
    }
}

impl<M: FmuModel> Instance<M> {
    fn states_len(&self) -> usize {
        self.consts.states.len()
    }

    /// The number of continuous states (the `<Derivatives>`' length).
    pub fn number_of_continuous_states(&self) -> usize {
        self.states_len()
    }

    /// The names of a state array and its length as the importer's
    /// standard spells them (FMI 2.0 `x`, `nx`; FMI 3.0
    /// `continuousStates`, `nContinuousStates`), for the messages.
    fn state_args(&self) -> (&'static str, &'static str) {
        match self.set_rules {
            SetRules::Fmi2 => ("x", "nx"),
            SetRules::Fmi3 => ("continuousStates", "nContinuousStates"),
        }
    }

    /// The length check of every array argument: `n` must be the model's.
    fn check_len(&mut self, f: Func, what: &str, n: usize, want: usize) -> Result<(), Status> {
        if n == want {
            return Ok(());
        }
        let (what, f) = (what.to_owned(), self.call(f));
        Err(self.fail(c::fmi2Error, || {
            format!("{f}: {what} = {n}, but this FMU has {want}")
        }))
    }

    pub fn enter_event_mode(&mut self) -> Status {
        self.state = State::EventMode;
        self.last_event_time = self.time;
        self.event(|| format!("entered Event Mode at t = {}", self.time));
        c::fmi2OK
    }

    pub fn enter_continuous_time_mode(&mut self) -> Status {
        self.state = State::ContinuousTimeMode;
        c::fmi2OK
    }

    /// fmi2CompletedIntegratorStep: no step events and nothing to
    /// terminate (`completedIntegratorStepNotNeeded`); the time is kept,
    /// as the earliest time fmi2SetTime may go back to after the next one.
    pub fn completed_integrator_step(&mut self) -> (bool, bool) {
        self.completed_steps = [self.completed_steps[1], self.time];
        (false, false)
    }

    /// The earliest time fmi2SetTime may set: the last event's time and the
    /// time of the second last completed integrator step (FMI 3.0, 3_2;
    /// FMI 2.0's 3_2 says the same of the previous step and the previous
    /// event, and the second last step is its lenient reading, which lets a
    /// solver evaluate back into its last step after completing it).
    fn earliest_time(&self) -> f64 {
        self.last_event_time.max(self.completed_steps[0])
    }

    pub fn set_time(&mut self, t: f64) -> Status {
        let f = self.call(Func::SetTime);
        if !t.is_finite() {
            return self.fail(c::fmi2Error, || format!("{f}: time {t} is not finite"));
        }
        if t < self.earliest_time() {
            let e = self.earliest_time();
            return self.fail(c::fmi2Error, || {
                format!(
                    "{f}: time {t} is before {e}, the last event or the second last completed \
                     integrator step: time may go back only within the current integrator \
                     step (3_2)"
                )
            });
        }
        // A time past stopTime is accepted: variable-step solvers evaluate
        // the right-hand side beyond their output point (CVODE in fmpy's
        // simulate_fmu does), and the model is defined there.
        if t != self.time {
            self.time = t;
            self.me_dirty = true;
        }
        c::fmi2OK
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        let f = Func::SetContinuousStates;
        let (array, len) = self.state_args();
        if let Err(s) = self.check_len(f, len, x.len(), self.states_len()) {
            return s;
        }
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            let (name, v, f) = (self.state_variable_name(k), x[k], self.call(f));
            return self.fail(c::fmi2Error, || {
                format!("{f}: {array}[{k}] ({name}) = {v} is not finite; nothing was stored")
            });
        }
        for (&vr, &v) in self.consts.states.iter().zip(x) {
            self.values.real[vr] = v;
        }
        self.me_dirty = true;
        c::fmi2OK
    }

    fn state_variable_name(&self, k: usize) -> String {
        self.consts
            .table
            .real(self.consts.states[k])
            .map_or_else(|| "?".into(), |v| v.name.clone())
    }

    /// Copies the Real values at `vrs` into `out` after bringing them up
    /// to date.
    fn read_reals(&mut self, f: Func, which: fn(&Self) -> &[usize], out: &mut [f64]) -> Status {
        let want = which(self).len();
        let len = self.state_args().1;
        if let Err(s) = self.check_len(f, len, out.len(), want) {
            return s;
        }
        if let Err(s) = self.refresh_initial(f) {
            return s;
        }
        for (o, &vr) in out.iter_mut().zip(which(self)) {
            *o = self.values.real[vr];
        }
        c::fmi2OK
    }

    pub fn get_derivatives(&mut self, out: &mut [f64]) -> Status {
        self.read_reals(Func::GetDerivatives, |i| &i.consts.derivatives, out)
    }

    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Status {
        self.read_reals(Func::GetContinuousStates, |i| &i.consts.states, out)
    }
}

impl<M: ContinuousModel> Instance<M> {
    /// `numberOfEventIndicators`.
    pub fn number_of_event_indicators(&self) -> usize {
        self.indicators_len()
    }

    fn indicators_len(&self) -> usize {
        self.consts
            .info
            .model_exchange
            .map_or(0, |me| me.event_indicators)
    }

    /// fmi2NewDiscreteStates: the models have no discrete states, so one
    /// call ends the event iteration; it reports the next time event.
    pub fn new_discrete_states(&mut self) -> Result<EventInfo, Status> {
        let model = self
            .model
            .as_ref()
            .expect("a running Model Exchange instance has a model");
        let next = model.next_time_event(&self.values, self.time);
        Ok(EventInfo {
            next_event_time: next,
            ..EventInfo::default()
        })
    }

    pub fn get_nominals(&mut self, out: &mut [f64]) -> Status {
        let f = Func::GetNominalsOfContinuousStates;
        let len = self.state_args().1;
        if let Err(s) = self.check_len(f, len, out.len(), self.states_len()) {
            return s;
        }
        M::nominals(&self.values, out);
        c::fmi2OK
    }

    pub fn get_event_indicators(&mut self, out: &mut [f64]) -> Status {
        let f = Func::GetEventIndicators;
        let len = match self.set_rules {
            SetRules::Fmi2 => "ni",
            SetRules::Fmi3 => "nEventIndicators",
        };
        if let Err(s) = self.check_len(f, len, out.len(), self.indicators_len()) {
            return s;
        }
        if let Err(s) = self.refresh_initial(f) {
            return s;
        }
        match self.model.as_ref() {
            Some(m) => m.event_indicators(&self.values, self.time, out),
            None => {
                // Initialization Mode: from a model of the current values.
                match M::start(&mut self.values, self.start_time) {
                    Ok(m) => m.event_indicators(&self.values, self.start_time, out),
                    Err(e) => {
                        let f = self.call(f);
                        return self
                            .fail(c::fmi2Error, || format!("{f}: cannot build the model: {e}"));
                    }
                }
            }
        }
        c::fmi2OK
    }

    /// fmi2GetDirectionalDerivative (2_1, 3_2): `dv_unknown = J dv_known`
    /// with the knowns inputs or states and the unknowns outputs or state
    /// derivatives, from the model's analytic tangent.
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Status {
        let f = self.call(Func::GetDirectionalDerivative);
        let n = self.values.real.len();
        for &vr in knowns {
            if !self
                .consts
                .knowns
                .get(vr as usize)
                .copied()
                .unwrap_or(false)
            {
                let what = self.consts.table.real(vr as usize).map_or_else(
                    || format!("value reference {vr} is not a Real variable"),
                    |v| format!("{} is neither an input nor a continuous state", v.name),
                );
                return self.fail(c::fmi2Error, || format!("{f}: known {what}"));
            }
        }
        for &vr in unknowns {
            if !self
                .consts
                .unknowns
                .get(vr as usize)
                .copied()
                .unwrap_or(false)
            {
                let what = self.consts.table.real(vr as usize).map_or_else(
                    || format!("value reference {vr} is not a Real variable"),
                    |v| format!("{} is neither an output nor a state derivative", v.name),
                );
                return self.fail(c::fmi2Error, || format!("{f}: unknown {what}"));
            }
        }
        if let Some(k) = dv_known.iter().position(|v| !v.is_finite()) {
            let v = dv_known[k];
            return self.fail(c::fmi2Error, || {
                format!("{f}: dvKnown[{k}] = {v} is not finite")
            });
        }
        if self.model.is_none() {
            let s = self.state_name(self.state);
            return self.fail(c::fmi2Error, || {
                format!(
                    "{f}: this FMU provides directional derivatives once initialized, not in {s}"
                )
            });
        }
        if let Err(s) = self.refresh_initial(Func::GetDirectionalDerivative) {
            return s;
        }
        if self.me_seed.len() != n {
            self.me_seed = vec![0.0; n];
            self.me_tangent = vec![0.0; n];
        }
        self.me_seed.fill(0.0);
        for (&vr, &dv) in knowns.iter().zip(dv_known) {
            self.me_seed[vr as usize] += dv;
        }
        let model = self
            .model
            .as_mut()
            .expect("a running Model Exchange instance has a model");
        if let Err(e) = model.tangent(&self.values, self.time, &self.me_seed, &mut self.me_tangent)
        {
            return self.fail(c::fmi2Error, || format!("{f}: {e}"));
        }
        for (o, &vr) in dv_unknown.iter_mut().zip(unknowns) {
            *o = self.me_tangent[vr as usize];
        }
        c::fmi2OK
    }
}
