//! One FMU instance seen from the master: the archive is unpacked by the
//! `fmi` crate, the shared library loaded and one Co-Simulation instance
//! created; variables are addressed by name and resolved once to value
//! references.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use ::fmi::fmi2::import::Fmi2Import;
use ::fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use ::fmi::fmi2::schema::{Causality, ScalarVariableElement};
use ::fmi::fmi2::{Fmi2Error, Fmi2Res};
use ::fmi::traits::FmiImport;

use super::messages::{self, FmuMessage, LogOptions};
use super::{CallError, MasterError};

/// The FMI 2.0 standard's status categories (2_2, LogCategories): the
/// master switches on those an FMU declares, so that a failing call comes
/// back with its reason even when nobody asked for the FMU's log.
pub const STATUS_CATEGORIES: [&str; 4] = [
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
];

/// The FMI 2.0 base type of a variable, as far as the master moves values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    /// Strings and enumerations: listed but never connected or recorded.
    Other,
}

/// What the master knows of one scalar variable.
#[derive(Debug, Clone)]
pub struct VarInfo {
    pub name: String,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
}

/// A parameter or start value, typed as the FMU declares the variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Value {
    /// Parses `text` as a value of type `ty` (`true`/`false`/`1`/`0` for
    /// Booleans; a Real given to an Integer must be integral).
    pub fn parse(ty: VarType, text: &str) -> Result<Self, String> {
        let t = text.trim();
        match ty {
            VarType::Real => t
                .parse::<f64>()
                .map(Value::Real)
                .map_err(|e| format!("`{t}` is not a Real: {e}")),
            VarType::Integer => match t.parse::<i32>() {
                Ok(v) => Ok(Value::Integer(v)),
                Err(_) => match t.parse::<f64>() {
                    Ok(x) if x.fract() == 0.0 && x.abs() < 2.0e9 => Ok(Value::Integer(x as i32)),
                    _ => Err(format!("`{t}` is not an Integer")),
                },
            },
            VarType::Boolean => match t {
                "true" | "1" => Ok(Value::Boolean(true)),
                "false" | "0" => Ok(Value::Boolean(false)),
                _ => Err(format!("`{t}` is not a Boolean")),
            },
            VarType::Other => Err("only Real, Integer and Boolean variables can be set".into()),
        }
    }

    pub fn as_f64(self) -> f64 {
        match self {
            Value::Real(x) => x,
            Value::Integer(i) => f64::from(i),
            Value::Boolean(b) => f64::from(u8::from(b)),
        }
    }
}

/// A loaded FMU with one Co-Simulation instance.
///
/// Field order matters: the instance is dropped (fmi2FreeInstance) before
/// the import, whose drop deletes the unpacked archive.
pub struct Slave {
    name: String,
    instance: InstanceCS,
    import: Arc<Fmi2Import>,
    vars: Vec<VarInfo>,
    by_name: HashMap<String, usize>,
    /// Simulated time of the current call, printed with its messages: the
    /// start time until the first step, a step's start `t` during its
    /// fmi2DoStep and its end after it.
    time: f64,
    log: LogOptions,
}

/// Drops a leading `func: ` from an FMU's message, since the report names
/// the call already (this project's FMUs start every refusal with it).
fn reason(func: &str, text: &str) -> String {
    text.strip_prefix(func)
        .and_then(|r| r.strip_prefix(": "))
        .unwrap_or(text)
        .to_owned()
}

/// FMUs imported once for many instances: each archive unpacked and its
/// model description parsed once, and its library kept loaded, so that a
/// study's runs (each with fresh instances) do not pay the import again.
/// [`super::simulate`] imports afresh for every run; a study keeps one
/// `Imports` per thread ([`super::simulate_with`]), so that no library is
/// shared between threads.
#[derive(Default)]
pub struct Imports {
    map: HashMap<PathBuf, Imported>,
}

/// Field order matters: the library handle is closed before the import's
/// drop deletes the unpacked archive.
struct Imported {
    /// A handle on the library that keeps it loaded between instances
    /// (None if the model description names no co-simulation library).
    _keep: Option<::fmi::fmi2::binding::Fmi2Binding>,
    import: Arc<Fmi2Import>,
}

impl Imports {
    /// The import of `fmu`, unpacked on first use.
    pub fn get(&mut self, fmu: &Path) -> Result<Arc<Fmi2Import>, MasterError> {
        if let Some(i) = self.map.get(fmu) {
            return Ok(i.import.clone());
        }
        let import: Fmi2Import = ::fmi::import::from_path(fmu)
            .map_err(|e| MasterError::Fmi(format!("cannot import {}: {e}", fmu.display())))?;
        let keep = import
            .model_description()
            .co_simulation
            .as_ref()
            .and_then(|cs| import.binding(&cs.model_identifier).ok());
        let import = Arc::new(import);
        self.map.insert(
            fmu.to_owned(),
            Imported {
                _keep: keep,
                import: import.clone(),
            },
        );
        Ok(import)
    }
}

impl Slave {
    /// Unpacks `fmu` and instantiates it as `instance_name`.
    pub fn load(fmu: &Path, instance_name: &str) -> Result<Self, MasterError> {
        Self::load_from(&mut Imports::default(), fmu, instance_name)
    }

    /// Instantiates `fmu` as `instance_name` from its import in `imports`
    /// (importing it on first use).
    pub fn load_from(
        imports: &mut Imports,
        fmu: &Path,
        instance_name: &str,
    ) -> Result<Self, MasterError> {
        messages::install();
        let import = imports.get(fmu)?;
        let instantiated = import.instantiate_cs(instance_name, false, false);
        // fmi2Instantiate's refusals come through the logger too.
        let logged = messages::take();
        let instance = instantiated.map_err(|e| {
            MasterError::Call(CallError {
                instance: instance_name.to_owned(),
                call: "fmi2Instantiate".into(),
                status: e.to_string(),
                messages: logged
                    .iter()
                    .map(|m| reason("fmi2Instantiate", &m.text))
                    .collect(),
            })
        })?;
        let md = import.model_description();
        let mut vars = Vec::new();
        let mut by_name = HashMap::new();
        for v in md.get_model_variables() {
            let ty = match v.elem {
                ScalarVariableElement::Real(_) => VarType::Real,
                ScalarVariableElement::Integer(_) => VarType::Integer,
                ScalarVariableElement::Boolean(_) => VarType::Boolean,
                _ => VarType::Other,
            };
            by_name.insert(v.name.clone(), vars.len());
            vars.push(VarInfo {
                name: v.name.clone(),
                vr: v.value_reference,
                ty,
                causality: v.causality.clone(),
            });
        }
        let slave = Self {
            name: instance_name.to_owned(),
            instance,
            import,
            vars,
            by_name,
            time: 0.0,
            log: LogOptions::default(),
        };
        // A warning of a successful fmi2Instantiate (e.g. an ignored
        // resource location) is shown like any other.
        slave.report("fmi2Instantiate", "fmi2Instantiate", false, &logged);
        Ok(slave)
    }

    /// The log categories the model description declares.
    pub fn log_categories(&self) -> Vec<String> {
        self.import
            .model_description()
            .log_categories
            .iter()
            .flat_map(|l| l.categories.iter().map(|c| c.name.clone()))
            .collect()
    }

    /// Switches on the FMU's status categories and those `log` asks for
    /// (fmi2SetDebugLogging; every category for `all`); names this FMU does
    /// not declare are left out (the system checks that some FMU declares
    /// each). Messages are printed at simulated time `start` until
    /// initialization.
    pub fn set_logging(&mut self, log: &LogOptions, start: f64) -> Result<(), MasterError> {
        self.time = start;
        self.log = log.clone();
        let declared = self.log_categories();
        let r = if log.all() {
            Common::set_debug_logging(&mut self.instance, true, &[])
        } else {
            let wanted = log.categories.iter().flatten().map(String::as_str);
            let on: Vec<&str> = STATUS_CATEGORIES
                .into_iter()
                .chain(wanted)
                .filter(|c| declared.iter().any(|d| d == c))
                .collect();
            if on.is_empty() {
                return Ok(());
            }
            Common::set_debug_logging(&mut self.instance, true, &on)
        };
        self.finish("fmi2SetDebugLogging", || "fmi2SetDebugLogging".into(), r)
    }

    /// The master's answer to the FMI call `call` (C function `func`) that
    /// returned `r`, with what the FMU logged during it: an error for
    /// Discard, Error and Fatal, carrying the messages; for a success, the
    /// messages that report a problem (and, with `--log`, all of them) are
    /// printed and the run goes on. `call` is built only when needed, so a
    /// quiet step costs one look at an empty list.
    #[inline]
    fn finish(
        &mut self,
        func: &str,
        call: impl FnOnce() -> String,
        r: Result<Fmi2Res, Fmi2Error>,
    ) -> Result<(), MasterError> {
        let logged = messages::take();
        match r {
            Err(e) => Err(MasterError::Call(CallError {
                instance: self.name.clone(),
                call: call(),
                status: e.to_string(),
                messages: logged.iter().map(|m| reason(func, &m.text)).collect(),
            })),
            Ok(res) => {
                let warned = matches!(res, Fmi2Res::Warning);
                if warned || !logged.is_empty() {
                    self.report(func, &call(), warned, &logged);
                }
                Ok(())
            }
        }
    }

    /// Prints the messages of a successful call (`warned`: it returned
    /// fmi2Warning).
    #[cold]
    fn report(&self, func: &str, call: &str, warned: bool, logged: &[FmuMessage]) {
        let mut shown = false;
        for m in logged {
            if self.log.echo() || m.status.is_problem() {
                let text = reason(func, &m.text);
                self.log
                    .print(self.time, call, &FmuMessage { text, ..m.clone() });
                shown = true;
            }
        }
        if warned && !shown {
            let m = FmuMessage {
                instance: self.name.clone(),
                status: messages::MessageStatus::Warning,
                text: "returned fmi2Warning (the FMU logged no reason)".into(),
            };
            self.log.print(self.time, call, &m);
        }
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn model_identifier(&self) -> String {
        self.import
            .model_description()
            .co_simulation
            .as_ref()
            .map(|cs| cs.model_identifier.clone())
            .unwrap_or_default()
    }

    pub fn variables(&self) -> &[VarInfo] {
        &self.vars
    }

    pub fn var(&self, name: &str) -> Result<&VarInfo, MasterError> {
        self.by_name
            .get(name)
            .map(|&i| &self.vars[i])
            .ok_or_else(|| MasterError::UnknownVariable(format!("{}.{name}", self.name)))
    }

    /// The outputs of type Real, in model-description order.
    pub fn real_outputs(&self) -> impl Iterator<Item = &VarInfo> {
        self.vars
            .iter()
            .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
    }

    pub fn set(&mut self, var: &VarInfo, value: Value) -> Result<(), MasterError> {
        let name = &self.name;
        let (func, r) = match (var.ty, value) {
            (VarType::Real, v) => (
                "fmi2SetReal",
                self.instance.set_real(&[var.vr], &[v.as_f64()]),
            ),
            (VarType::Integer, Value::Integer(i)) => {
                ("fmi2SetInteger", self.instance.set_integer(&[var.vr], &[i]))
            }
            (VarType::Boolean, Value::Boolean(b)) => (
                "fmi2SetBoolean",
                self.instance.set_boolean(&[var.vr], &[i32::from(b)]),
            ),
            _ => {
                return Err(MasterError::Type(format!(
                    "{name}.{}: {value:?} does not fit a {:?}",
                    var.name, var.ty
                )))
            }
        };
        let shown = match value {
            Value::Real(x) => x.to_string(),
            Value::Integer(i) => i.to_string(),
            Value::Boolean(b) => b.to_string(),
        };
        self.finish(func, || format!("{func} {} = {shown}", var.name), r)
    }

    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), MasterError> {
        let r = self.instance.set_real(vrs, values);
        self.finish("fmi2SetReal", || "fmi2SetReal".into(), r)
    }

    pub fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), MasterError> {
        let r = self.instance.get_real(vrs, values);
        self.finish("fmi2GetReal", || "fmi2GetReal".into(), r)
    }

    /// fmi2SetupExperiment (no tolerance: the FMUs' integrators have their
    /// own) and fmi2EnterInitializationMode.
    pub fn enter_initialization(&mut self, start: f64, stop: f64) -> Result<(), MasterError> {
        self.time = start;
        let r = Common::setup_experiment(&mut self.instance, None, start, Some(stop));
        self.finish(
            "fmi2SetupExperiment",
            || format!("fmi2SetupExperiment(start {start}, stop {stop})"),
            r,
        )?;
        let r = Common::enter_initialization_mode(&mut self.instance);
        self.finish(
            "fmi2EnterInitializationMode",
            || "fmi2EnterInitializationMode".into(),
            r,
        )
    }

    pub fn exit_initialization(&mut self) -> Result<(), MasterError> {
        let r = Common::exit_initialization_mode(&mut self.instance);
        self.finish(
            "fmi2ExitInitializationMode",
            || "fmi2ExitInitializationMode".into(),
            r,
        )
    }

    /// fmi2DoStep(t, h); its messages are printed at t.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), MasterError> {
        self.time = t;
        let r = self.instance.do_step(t, h, true);
        self.finish("fmi2DoStep", || format!("fmi2DoStep at t = {t}"), r)
    }

    /// The communication point the next calls' messages are printed at
    /// (the master's step-count time after a step).
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    pub fn terminate(&mut self) -> Result<(), MasterError> {
        let r = Common::terminate(&mut self.instance);
        self.finish("fmi2Terminate", || "fmi2Terminate".into(), r)
    }
}
