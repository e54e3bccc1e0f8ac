//! One FMU instance seen from the master: the archive is unpacked by the
//! `fmi` crate, the shared library loaded and one Co-Simulation instance
//! created; variables are addressed by name and resolved once to value
//! references.

use std::collections::HashMap;
use std::path::Path;

use ::fmi::fmi2::import::Fmi2Import;
use ::fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use ::fmi::fmi2::schema::{Causality, ScalarVariableElement};
use ::fmi::traits::{FmiImport, FmiInstance};

use super::MasterError;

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
    import: Fmi2Import,
    vars: Vec<VarInfo>,
    by_name: HashMap<String, usize>,
}

fn fmi_err(instance: &str, call: &str, e: impl std::fmt::Display) -> MasterError {
    MasterError::Fmi(format!("{instance}: {call} failed: {e}"))
}

impl Slave {
    /// Unpacks `fmu` and instantiates it as `instance_name`.
    pub fn load(fmu: &Path, instance_name: &str) -> Result<Self, MasterError> {
        let import: Fmi2Import = ::fmi::import::from_path(fmu)
            .map_err(|e| MasterError::Fmi(format!("cannot import {}: {e}", fmu.display())))?;
        let instance = import
            .instantiate_cs(instance_name, false, false)
            .map_err(|e| fmi_err(instance_name, "fmi2Instantiate", e))?;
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
        Ok(Self {
            name: instance_name.to_owned(),
            instance,
            import,
            vars,
            by_name,
        })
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
        let r = match (var.ty, value) {
            (VarType::Real, v) => self.instance.set_real(&[var.vr], &[v.as_f64()]),
            (VarType::Integer, Value::Integer(i)) => self.instance.set_integer(&[var.vr], &[i]),
            (VarType::Boolean, Value::Boolean(b)) => {
                self.instance.set_boolean(&[var.vr], &[i32::from(b)])
            }
            _ => {
                return Err(MasterError::Type(format!(
                    "{name}.{}: {value:?} does not fit a {:?}",
                    var.name, var.ty
                )))
            }
        };
        r.map(|_| ())
            .map_err(|e| fmi_err(name, &format!("set {}", var.name), e))
    }

    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), MasterError> {
        self.instance
            .set_real(vrs, values)
            .map(|_| ())
            .map_err(|e| fmi_err(&self.name, "fmi2SetReal", e))
    }

    pub fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), MasterError> {
        self.instance
            .get_real(vrs, values)
            .map(|_| ())
            .map_err(|e| fmi_err(&self.name, "fmi2GetReal", e))
    }

    pub fn enter_initialization(&mut self, start: f64, stop: f64) -> Result<(), MasterError> {
        FmiInstance::enter_initialization_mode(&mut self.instance, None, start, Some(stop))
            .map(|_| ())
            .map_err(|e| fmi_err(&self.name, "fmi2EnterInitializationMode", e))
    }

    pub fn exit_initialization(&mut self) -> Result<(), MasterError> {
        FmiInstance::exit_initialization_mode(&mut self.instance)
            .map(|_| ())
            .map_err(|e| fmi_err(&self.name, "fmi2ExitInitializationMode", e))
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), MasterError> {
        self.instance
            .do_step(t, h, true)
            .map(|_| ())
            .map_err(|e| fmi_err(&self.name, &format!("fmi2DoStep at t = {t}"), e))
    }

    pub fn terminate(&mut self) -> Result<(), MasterError> {
        FmiInstance::terminate(&mut self.instance)
            .map(|_| ())
            .map_err(|e| fmi_err(&self.name, "fmi2Terminate", e))
    }
}
