//! fmi2GetFMUstate, fmi2SetFMUstate and their serialization: a copy of
//! everything that evolves, checked against this FMU before it is restored.

use super::{Instance, Status};
use crate::ctypes as c;
use crate::model::FmuModel;
use crate::snapshot::Saved;
use crate::state::{Func, Interface, State};
use crate::variables::Causality;

impl<M: FmuModel> Instance<M> {
    /// fmi2GetFMUstate: a copy of everything that evolves.
    pub fn get_fmu_state(&mut self) -> Result<Saved, Status> {
        let model = self.model.as_ref().map(|m| {
            let mut v = vec![0.0; M::STATE_LEN];
            m.save(&mut v);
            v
        });
        Ok(Saved {
            state: self.state,
            setup_done: self.setup_done,
            start_time: self.start_time,
            stop_time: self.stop_time,
            time: self.time,
            last_successful_time: self.last_successful_time,
            values: self.values.clone(),
            model,
        })
    }

    /// Checks that a saved state fits this FMU (sizes, finite values,
    /// parameters within bounds, state and model consistent).
    fn admissible(&self, s: &Saved) -> Result<(), String> {
        if s.values.real.len() != self.values.real.len()
            || s.values.int.len() != self.values.int.len()
        {
            return Err("the FMU state has the wrong number of variables".into());
        }
        if let Some(m) = &s.model {
            if m.len() != M::STATE_LEN {
                return Err("the FMU state has the wrong model state length".into());
            }
        }
        let cs_only = matches!(
            s.state,
            State::StepComplete | State::StepFailed | State::StepCanceled | State::StepInProgress
        );
        let me_only = matches!(s.state, State::EventMode | State::ContinuousTimeMode);
        let wrong_interface = match self.interface {
            Interface::CoSimulation => me_only,
            Interface::ModelExchange => cs_only,
        };
        if wrong_interface {
            return Err(format!(
                "the FMU state is in {}, which an instance of {} does not have",
                self.state_name(s.state),
                self.interface.name()
            ));
        }
        let running = cs_only || me_only || s.state == State::Terminated;
        if running && s.model.is_none() {
            return Err(format!(
                "the FMU state is in {} but holds no model state",
                self.state_name(s.state)
            ));
        }
        if matches!(s.state, State::Instantiated | State::InitializationMode) && s.model.is_some() {
            return Err("the FMU state is before initialization but holds a model state".into());
        }
        if matches!(s.state, State::Fatal | State::StepInProgress) {
            return Err(format!(
                "an FMU state in {} cannot be restored",
                self.state_name(s.state)
            ));
        }
        for (vr, v) in s.values.real.iter().enumerate() {
            let var = self.consts.table.real(vr).expect("sizes checked");
            let settable = matches!(var.causality, Causality::Parameter | Causality::Input);
            if !v.is_finite() || (settable && var.check(*v).is_err()) {
                return Err(format!(
                    "the FMU state holds an invalid value {v} for {}",
                    var.name
                ));
            }
        }
        for (vr, v) in s.values.int.iter().enumerate() {
            let var = self.consts.table.int(vr).expect("sizes checked");
            if var.check(f64::from(*v)).is_err() {
                return Err(format!(
                    "the FMU state holds an invalid value {v} for {}",
                    var.name
                ));
            }
        }
        Ok(())
    }

    pub fn set_fmu_state(&mut self, s: &Saved) -> Status {
        let f = self.call(Func::SetFMUstate);
        if let Err(e) = self.admissible(s) {
            return self.fail(c::fmi2Error, || format!("{f}: {e}"));
        }
        let mut values = s.values.clone();
        let model = match &s.model {
            None => None,
            Some(state) => {
                let built =
                    M::start(&mut values, s.start_time).and_then(|mut m| m.load(state).map(|()| m));
                match built {
                    Ok(m) => Some(m),
                    Err(e) => return self.fail(c::fmi2Error, || format!("{f}: {e}")),
                }
            }
        };
        self.model = model;
        self.values.clone_from(&s.values);
        self.state = s.state;
        self.setup_done = s.setup_done;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.time = s.time;
        self.last_successful_time = s.last_successful_time;
        self.init_dirty = true;
        self.me_dirty = true;
        // Time may go back within the restored continuous-time interval only.
        self.last_event_time = s.time;
        self.completed_steps = [s.time; 2];
        self.event(|| {
            format!(
                "FMU state restored at t = {} ({})",
                s.time,
                self.state_name(s.state)
            )
        });
        c::fmi2OK
    }

    pub fn serialized_size(&mut self, s: &Saved) -> Result<usize, Status> {
        Ok(s.serialized_len(self.consts.info.model_identifier, &self.consts.guid))
    }

    pub fn serialize(&mut self, s: &Saved, out: &mut [u8]) -> Status {
        match s.serialize(self.consts.info.model_identifier, &self.consts.guid, out) {
            Ok(()) => c::fmi2OK,
            Err(e) => {
                let f = self.call(Func::SerializeFMUstate);
                self.fail(c::fmi2Error, || format!("{f}: {e}"))
            }
        }
    }

    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<Box<Saved>, Status> {
        let parsed = Saved::deserialize(
            bytes,
            self.consts.info.model_identifier,
            &self.consts.guid,
            self.values.real.len(),
            self.values.int.len(),
            M::STATE_LEN,
        )
        .and_then(|s| self.admissible(&s).map(|()| s));
        match parsed {
            Ok(s) => Ok(Box::new(s)),
            Err(e) => {
                let f = self.call(Func::DeSerializeFMUstate);
                Err(self.fail(c::fmi2Error, || format!("{f}: {e}")))
            }
        }
    }
}
