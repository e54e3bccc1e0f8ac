//! The status queries, debug logging, unsupported calls and caught panics.

use super::{Instance, Status};
use crate::ctypes as c;
use crate::logging::Category;
use crate::model::FmuModel;
use crate::state::Func;

impl<M: FmuModel> Instance<M> {
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        let mut cats = Vec::with_capacity(categories.len());
        for name in categories {
            match Category::from_name(name) {
                Some(c) => cats.push(c),
                None => {
                    let n = name.to_string();
                    let f = self.call(Func::SetDebugLogging);
                    return self.fail(c::fmi2Error, || {
                        format!("{f}: unknown log category {n:?} (see LogCategories)")
                    });
                }
            }
        }
        self.logger.set(on, &cats);
        c::fmi2OK
    }

    /// fmi2GetDirectionalDerivative, fmi2SetRealInputDerivatives,
    /// fmi2GetRealOutputDerivatives, fmi2CancelStep: state check, then
    /// "not supported" as fmi2Error (capability flags are false).
    pub fn unsupported(&mut self, f: Func, why: &str) -> Status {
        let f = self.call(f);
        self.fail(c::fmi2Error, || format!("{f} is not supported: {why}"))
    }

    fn cannot_provide(&mut self, f: Func, kind: c::fmi2StatusKind) -> Status {
        self.fail(c::fmi2Discard, || {
            format!(
                "{}: status kind {kind} cannot be provided (doStep is synchronous)",
                f.c_name()
            )
        })
    }

    pub fn get_status(&mut self, kind: c::fmi2StatusKind) -> Status {
        self.cannot_provide(Func::GetStatus, kind)
    }

    pub fn get_real_status(&mut self, kind: c::fmi2StatusKind, out: &mut f64) -> Status {
        if kind == c::fmi2LastSuccessfulTime {
            *out = self.last_successful_time;
            return c::fmi2OK;
        }
        self.cannot_provide(Func::GetRealStatus, kind)
    }

    pub fn get_integer_status(&mut self, kind: c::fmi2StatusKind) -> Status {
        self.cannot_provide(Func::GetIntegerStatus, kind)
    }

    pub fn get_boolean_status(
        &mut self,
        kind: c::fmi2StatusKind,
        out: &mut c::fmi2Boolean,
    ) -> Status {
        if kind == c::fmi2Terminated {
            // The slave never asks to end the simulation.
            *out = c::fmi2False;
            return c::fmi2OK;
        }
        self.cannot_provide(Func::GetBooleanStatus, kind)
    }

    pub fn get_string_status(&mut self, kind: c::fmi2StatusKind) -> Status {
        self.cannot_provide(Func::GetStringStatus, kind)
    }

    /// Reports a caught panic: fatal state, logged under logStatusFatal.
    pub fn panicked(&mut self, f: &str, what: &str) -> Status {
        let (f, what) = (f.to_owned(), what.to_owned());
        self.fail(c::fmi2Fatal, || {
            format!("{f}: internal error (panic: {what}); the instance is unusable")
        })
    }
}
