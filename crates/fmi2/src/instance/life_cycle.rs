//! The life cycle of an instance: setup, initialization, the
//! communication steps, termination and reset (4_2's state machine).

use super::{time_tol, Instance, Status};
use crate::ctypes as c;
use crate::model::FmuModel;
use crate::state::{Func, Interface, State};

impl<M: FmuModel> Instance<M> {
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        let f = self.call(Func::SetupExperiment);
        if !start.is_finite() {
            return self.fail(c::fmi2Error, || {
                format!("{f}: startTime {start} is not finite")
            });
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return self.fail(c::fmi2Error, || {
                    format!("{f}: stopTime {stop} is not a finite time >= startTime {start}")
                });
            }
        }
        // The tolerance is accepted and not used: the plant's integrator has
        // its own parameters (rtol, atol), documented in docs/fmi.md.
        let _ = tolerance;
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        self.last_event_time = start;
        self.completed_steps = [start; 2];
        self.setup_done = true;
        c::fmi2OK
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        if !self.setup_done {
            return self.fail(c::fmi2Error, || {
                "fmi2EnterInitializationMode: fmi2SetupExperiment must be called first (2_1)".into()
            });
        }
        self.state = State::InitializationMode;
        self.init_dirty = true;
        self.time = self.start_time;
        self.event(|| format!("entered Initialization Mode at t = {}", self.start_time));
        c::fmi2OK
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        let f = self.call(Func::ExitInitializationMode);
        match M::start(&mut self.values, self.start_time) {
            Ok(m) => self.model = Some(m),
            Err(e) => {
                return self.fail(c::fmi2Error, || {
                    format!("{f}: impossible parameter set: {e}")
                })
            }
        }
        if let Some(bad) = self.nonfinite_output().map(str::to_owned) {
            return self.fail(c::fmi2Error, || format!("{f}: output {bad} is not finite"));
        }
        self.time = self.start_time;
        self.last_successful_time = self.start_time;
        if self.interface == Interface::ModelExchange {
            let s = self.enter_initial_event_mode();
            if s != c::fmi2OK {
                return s;
            }
            self.event(|| format!("initialized at t = {}, in Event Mode", self.start_time));
            return c::fmi2OK;
        }
        self.state = State::StepComplete;
        self.event(|| format!("initialized at t = {}", self.start_time));
        c::fmi2OK
    }

    pub fn terminate(&mut self) -> Status {
        self.state = State::Terminated;
        self.event(|| format!("terminated at t = {}", self.time));
        c::fmi2OK
    }

    pub fn reset(&mut self) -> Status {
        self.values.clone_from(&self.consts.start_values);
        self.model = None;
        self.state = State::Instantiated;
        self.setup_done = false;
        self.start_time = 0.0;
        self.stop_time = None;
        self.time = 0.0;
        self.last_successful_time = 0.0;
        self.init_dirty = true;
        self.me_dirty = true;
        self.last_event_time = 0.0;
        self.completed_steps = [0.0; 2];
        self.event(|| "reset to the start values".into());
        c::fmi2OK
    }

    fn nonfinite_output(&self) -> Option<&str> {
        // No early exit: the common all-finite case is then a branch-free
        // reduction over each run, which the compiler vectorizes.
        let nonfinite = self.consts.output_runs.iter().any(|r| {
            self.values.real[r.clone()]
                .iter()
                .fold(false, |bad, x| bad | !x.is_finite())
        });
        if !nonfinite {
            return None;
        }
        self.consts
            .outputs
            .iter()
            .find(|&&vr| !self.values.real[vr].is_finite())
            .map(|&vr| self.consts.table.real(vr).map_or("?", |v| v.name.as_str()))
    }

    /// Copies the outputs into `outputs_before` (`back` false) or back.
    #[inline]
    fn snapshot_outputs(&mut self, back: bool) {
        let mut o = 0;
        for r in &self.consts.output_runs {
            let before = &mut self.outputs_before[o..o + r.len()];
            let now = &mut self.values.real[r.clone()];
            if back {
                now.copy_from_slice(before);
            } else {
                before.copy_from_slice(now);
            }
            o += r.len();
        }
    }

    pub fn do_step(&mut self, t: f64, h: f64, _no_set_prior: bool) -> Status {
        let f = self.call(Func::DoStep);
        if !(h.is_finite() && h > 0.0) {
            return self.fail(c::fmi2Error, || {
                format!("{f}: communicationStepSize {h} must be finite and > 0")
            });
        }
        if !t.is_finite() || (t - self.time).abs() > time_tol(self.time) {
            let now = self.time;
            return self.fail(c::fmi2Error, || {
                format!("{f}: currentCommunicationPoint {t} does not match the FMU's time {now}")
            });
        }
        let end = t + h;
        if let Some(stop) = self.stop_time {
            if end > stop + time_tol(stop) {
                return self.fail(c::fmi2Error, || {
                    format!("{f}: step to {end} passes the stop time {stop}")
                });
            }
        }
        self.snapshot_outputs(false);
        let Some(model) = self.model.as_mut() else {
            return self.fail(c::fmi2Error, || format!("{f}: no running model (internal)"));
        };
        let result = model.do_step(&mut self.values, t, h);
        let failure: Option<String> = match result {
            Err(e) => Some(format!("{f} from t = {t}: {e}")),
            Ok(()) => self
                .nonfinite_output()
                .map(|n| format!("{f} from t = {t}: output {n} became non-finite")),
        };
        if let Some(msg) = failure {
            self.snapshot_outputs(true);
            return self.fail(c::fmi2Error, || msg);
        }
        self.time = end;
        self.last_successful_time = end;
        c::fmi2OK
    }
}
