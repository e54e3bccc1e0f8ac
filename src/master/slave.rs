//! One FMU instance seen from the master, FMI 2.0 or FMI 3.0: the archive
//! is unpacked by the `fmi` crate, the shared library loaded and one
//! Co-Simulation instance created; variables are addressed by name and
//! resolved once to value references.
//!
//! The version is the archive's `fmiVersion` (read before unpacking), and
//! the loop code above never asks for it: it sees variables, the scalar
//! elements of ports ([`Port`]) and batches of value references whose
//! values are one flat `f64` buffer.
//!
//! - FMI 2.0: every variable is a scalar (`len` 1). A name that is not a
//!   variable but the base of `base[1]`, `base[2]`, ... (the structured
//!   naming convention) is the port of those scalars, so that `q` names
//!   `q[1..3]` as it does in FMI 3.0.
//! - FMI 3.0: a variable with `<Dimension>`s is an array of `len` elements
//!   (the product of its fixed dimensions), value reference of the whole
//!   array. `q` is the whole array, `q[2]` its second element (1-based,
//!   `q[i,j]` row-major for more dimensions). A get or set of a batch moves
//!   every element of each array in it, in order (FMI 3.0.2, 2_2 "Getting
//!   and Setting Variable Values"): a set of one element is a get of the
//!   array, the element changed, and a set of the whole array.
//!   Float64 is the master's Real, Int32 its Integer, Boolean its Boolean;
//!   the other FMI 3.0 types are listed but never set, connected or
//!   recorded.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use ::fmi::fmi2::import::Fmi2Import;
use ::fmi::fmi2::instance::{
    CoSimulation as _, Common as Common2, InstanceCS as Instance2, InstanceME as Me2Instance,
};
use ::fmi::fmi2::schema::{Causality as Causality2, ScalarVariableElement};
use ::fmi::fmi2::{Fmi2Error, Fmi2Res};
use ::fmi::fmi3::import::Fmi3Import;
use ::fmi::fmi3::instance::{InstanceCS as Instance3, InstanceME as Me3Instance};
use ::fmi::fmi3::schema::{
    AbstractVariableTrait, ArrayableVariableTrait, Causality as Causality3, Dimension, Variable,
};
use ::fmi::fmi3::{CoSimulation as _, Common as Common3, Fmi3Error, Fmi3Model, Fmi3Res, GetSet};
use ::fmi::traits::FmiImport;

use super::messages::{self, FmuMessage, LogOptions};
use super::model_exchange::{self as me, Me, MeError, MeRequest, MeSetup, MeStats};
use super::pil::{PilCost, PilInstance, PilTarget};
use super::{CallError, MasterError};
use afsmc_model::physics::integrator::IntegratorSettings;

/// The standard's status categories (FMI 2.0 2_2 and FMI 3.0 2_4,
/// LogCategories): the master switches on those an FMU declares, so that
/// a failing call comes back with its reason even when nobody asked for
/// the FMU's log.
pub const STATUS_CATEGORIES: [&str; 4] = [
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
];

/// The FMI version of an archive, from its `fmiVersion`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    Fmi2,
    Fmi3,
}

impl FmiVersion {
    /// Reads `fmiVersion` of `fmu`'s model description (without unpacking
    /// the archive).
    pub fn of_archive(fmu: &Path) -> Result<Self, MasterError> {
        let md = ::fmi::import::peek_descr_path(fmu)
            .map_err(|e| MasterError::Fmi(format!("cannot import {}: {e}", fmu.display())))?;
        let v = md.fmi_version.trim();
        if v.starts_with("2.") || v == "2" {
            Ok(FmiVersion::Fmi2)
        } else if v.starts_with("3.") || v == "3" {
            Ok(FmiVersion::Fmi3)
        } else {
            Err(MasterError::Fmi(format!(
                "cannot import {}: fmiVersion \"{v}\" (the master imports FMI 2.0 and FMI 3.0)",
                fmu.display()
            )))
        }
    }

    /// `fmi2` or `fmi3`, the prefix of the C functions.
    pub fn prefix(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "fmi2",
            FmiVersion::Fmi3 => "fmi3",
        }
    }
}

impl std::fmt::Display for FmiVersion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            FmiVersion::Fmi2 => "FMI 2.0",
            FmiVersion::Fmi3 => "FMI 3.0",
        })
    }
}

/// The base type of a variable, as far as the master moves values (FMI
/// 2.0 Real, Integer, Boolean; FMI 3.0 Float64, Int32, Boolean).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    /// Strings, enumerations, the other FMI 3.0 types: listed but never
    /// connected or recorded.
    Other,
}

/// The causality of a variable, either version.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
    /// FMI 3.0 `structuralParameter`, `dependent`.
    Other,
}

impl From<&Causality2> for Causality {
    fn from(c: &Causality2) -> Self {
        match c {
            Causality2::Parameter => Causality::Parameter,
            Causality2::CalculatedParameter => Causality::CalculatedParameter,
            Causality2::Input => Causality::Input,
            Causality2::Output => Causality::Output,
            Causality2::Local => Causality::Local,
            Causality2::Independent => Causality::Independent,
        }
    }
}

impl From<Causality3> for Causality {
    fn from(c: Causality3) -> Self {
        match c {
            Causality3::Parameter => Causality::Parameter,
            Causality3::CalculatedParameter => Causality::CalculatedParameter,
            Causality3::Input => Causality::Input,
            Causality3::Output => Causality::Output,
            Causality3::Local => Causality::Local,
            Causality3::Independent => Causality::Independent,
            _ => Causality::Other,
        }
    }
}

/// What the master knows of one variable: a scalar, or an FMI 3.0 array
/// of `len` elements.
#[derive(Debug, Clone)]
pub struct VarInfo {
    pub name: String,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    /// The fixed dimensions of an FMI 3.0 array; empty for a scalar.
    pub dims: Vec<usize>,
    /// Number of scalar elements (1 for a scalar).
    pub len: usize,
}

impl VarInfo {
    /// The name of element `index` (0-based, row-major): the variable's
    /// own for a scalar, `name[k]` (1-based) or `name[i,j]` for an array.
    pub fn element_name(&self, index: usize) -> String {
        if self.dims.is_empty() {
            return self.name.clone();
        }
        let mut rest = index;
        let mut ks = vec![0; self.dims.len()];
        for (k, d) in ks.iter_mut().zip(&self.dims).rev() {
            *k = rest % d + 1;
            rest /= d;
        }
        let ks: Vec<String> = ks.iter().map(usize::to_string).collect();
        format!("{}[{}]", self.name, ks.join(","))
    }

    /// The element `name[k]` / `name[i,j]` names (`inside` is what is
    /// between the brackets), if it is one of this array's.
    fn element_index(&self, inside: &str) -> Option<usize> {
        let ks: Vec<usize> = inside
            .split(',')
            .map(|k| k.trim().parse::<usize>().ok())
            .collect::<Option<_>>()?;
        if self.dims.is_empty() || ks.len() != self.dims.len() {
            return None;
        }
        let mut flat = 0;
        for (&k, &d) in ks.iter().zip(&self.dims) {
            if k == 0 || k > d {
                return None;
            }
            flat = flat * d + (k - 1);
        }
        Some(flat)
    }
}

/// One scalar element of a variable: `index` (0-based) of variable `var`
/// (its position in [`Slave::variables`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Element {
    pub var: usize,
    pub index: usize,
}

/// What a name addresses: one or more scalar elements of one type, in
/// order. `q[2]` is one element; `q` is the three elements of the FMI 3.0
/// array, or the FMI 2.0 scalars `q[1]`, `q[2]`, `q[3]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Port {
    pub ty: VarType,
    pub elements: Vec<Element>,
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

    /// Parses the value of a port of `n` elements: one value for one
    /// element, else `n` values separated by spaces or commas (the layout
    /// of an FMI 3.0 array's `start`), in element order.
    pub fn parse_list(ty: VarType, n: usize, text: &str) -> Result<Vec<Self>, String> {
        if n == 1 {
            return Value::parse(ty, text).map(|v| vec![v]);
        }
        let items: Vec<&str> = text
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|s| !s.is_empty())
            .collect();
        if items.len() != n {
            return Err(format!(
                "`{}`: {n} values expected (one per element), got {}",
                text.trim(),
                items.len()
            ));
        }
        items.iter().map(|t| Value::parse(ty, t)).collect()
    }

    pub fn as_f64(self) -> f64 {
        match self {
            Value::Real(x) => x,
            Value::Integer(i) => f64::from(i),
            Value::Boolean(b) => f64::from(u8::from(b)),
        }
    }

    fn shown(self) -> String {
        match self {
            Value::Real(x) => x.to_string(),
            Value::Integer(i) => i.to_string(),
            Value::Boolean(b) => b.to_string(),
        }
    }
}

/// The instance, either version, Co-Simulation or Model Exchange (with
/// the master's integration of it). Dropped (fmi2FreeInstance,
/// fmi3FreeInstance) before the import, whose drop deletes the unpacked
/// archive.
/// Boxed: the variants differ in size by a kilobyte (clippy's
/// large_enum_variant), and a box costs one pointer per call.
enum Instance {
    V2(Box<Instance2>),
    V3(Box<Instance3>),
    Me2(Box<Me<Me2Instance>>),
    Me3(Box<Me<Me3Instance>>),
    /// A controller whose law runs on an emulated Cortex-M (its FMI 2.0
    /// variables kept by the master: [`super::pil`]).
    Pil(Box<PilInstance>),
}

#[derive(Clone)]
enum Import {
    V2(Arc<Fmi2Import>),
    V3(Arc<Fmi3Import>),
}

/// A call's outcome without its version: `Ok(true)` for a warning,
/// `Err(status)` for Discard, Error, Fatal (or why the call failed).
pub(super) type Outcome = Result<bool, String>;

/// `$body` with `$i` the FMI 2.0 instance of `$inst`, Co-Simulation or
/// Model Exchange (both have the common API); `None` for the others.
macro_rules! fmi2 {
    ($inst:expr, $i:ident => $body:expr) => {
        match $inst {
            Instance::V2(x) => {
                let $i = &mut **x;
                Some($body)
            }
            Instance::Me2(x) => {
                let $i = &mut x.fmu;
                Some($body)
            }
            _ => None,
        }
    };
}

/// [`fmi2!`] for FMI 3.0.
macro_rules! fmi3 {
    ($inst:expr, $i:ident => $body:expr) => {
        match $inst {
            Instance::V3(x) => {
                let $i = &mut **x;
                Some($body)
            }
            Instance::Me3(x) => {
                let $i = &mut x.fmu;
                Some($body)
            }
            _ => None,
        }
    };
}

pub(super) fn outcome2(r: Result<Fmi2Res, Fmi2Error>) -> Outcome {
    match r {
        Ok(res) => Ok(matches!(res, Fmi2Res::Warning)),
        Err(e) => Err(e.to_string()),
    }
}

fn outcome3<T>(r: Result<T, Fmi3Error>, warned: impl FnOnce(&T) -> bool) -> Outcome {
    match r {
        Ok(res) => Ok(warned(&res)),
        Err(e) => Err(e.to_string()),
    }
}

pub(super) fn o3(r: Result<Fmi3Res, Fmi3Error>) -> Outcome {
    outcome3(r, |res| matches!(res, Fmi3Res::Warning))
}

/// A loaded FMU with one Co-Simulation instance.
///
/// Field order matters: the instance is dropped (fmi2FreeInstance,
/// fmi3FreeInstance) before the import, whose drop deletes the unpacked
/// archive.
pub struct Slave {
    name: String,
    instance: Instance,
    import: Import,
    vars: Vec<VarInfo>,
    by_name: HashMap<String, usize>,
    /// Simulated time of the current call, printed with its messages: the
    /// start time until the first step, a step's start `t` during its
    /// doStep and its end after it.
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
enum Imported {
    V2 {
        /// Handles on the libraries (Co-Simulation's, Model Exchange's)
        /// that keep them loaded between instances.
        _keep: Vec<::fmi::fmi2::binding::Fmi2Binding>,
        import: Arc<Fmi2Import>,
    },
    V3 {
        _keep: Vec<::fmi::fmi3::binding::Fmi3Binding>,
        import: Arc<Fmi3Import>,
    },
}

impl Imports {
    /// The import of `fmu`, unpacked on first use; the version is the
    /// archive's `fmiVersion`.
    fn get(&mut self, fmu: &Path) -> Result<Import, MasterError> {
        if let Some(i) = self.map.get(fmu) {
            return Ok(match i {
                Imported::V2 { import, .. } => Import::V2(import.clone()),
                Imported::V3 { import, .. } => Import::V3(import.clone()),
            });
        }
        let cannot =
            |e: ::fmi::Error| MasterError::Fmi(format!("cannot import {}: {e}", fmu.display()));
        let (imported, import) = match FmiVersion::of_archive(fmu)? {
            FmiVersion::Fmi2 => {
                let import: Fmi2Import = ::fmi::import::from_path(fmu).map_err(cannot)?;
                let md = import.model_description();
                let mut ids: Vec<&String> = [
                    md.co_simulation.as_ref().map(|cs| &cs.model_identifier),
                    md.model_exchange.as_ref().map(|me| &me.model_identifier),
                ]
                .into_iter()
                .flatten()
                .collect();
                ids.dedup();
                let keep = ids
                    .into_iter()
                    .filter_map(|id| import.binding(id).ok())
                    .collect();
                let import = Arc::new(import);
                (
                    Imported::V2 {
                        _keep: keep,
                        import: import.clone(),
                    },
                    Import::V2(import),
                )
            }
            FmiVersion::Fmi3 => {
                let import = import3(fmu).map_err(cannot)?;
                let md = import.model_description();
                let mut ids: Vec<&String> = [
                    md.co_simulation.as_ref().map(|cs| &cs.model_identifier),
                    md.model_exchange.as_ref().map(|me| &me.model_identifier),
                ]
                .into_iter()
                .flatten()
                .collect();
                ids.dedup();
                let keep = ids
                    .into_iter()
                    .filter_map(|id| import.binding(id).ok())
                    .collect();
                let import = Arc::new(import);
                (
                    Imported::V3 {
                        _keep: keep,
                        import: import.clone(),
                    },
                    Import::V3(import),
                )
            }
        };
        self.map.insert(fmu.to_owned(), imported);
        Ok(import)
    }
}

/// Unpacks the FMI 3.0 archive `fmu` as `fmi::import::from_path` does and
/// parses its model description, working around two bugs of fmi-schema
/// 0.8.0 (the newest release), whose FMI 3.0 elements refuse attributes
/// they do not declare:
/// - `<BaseUnit>` reads the exponents of ampere and kelvin from `a` and
///   `k`, where the FMI 3.0 schema (fmi3Unit.xsd) names them `A` and `K`
///   ("unknown field "A" in element "BaseUnit"");
/// - `<Float64>` and `<Float32>` lack `quantity`, `unit`, `displayUnit`,
///   `relativeQuantity`, `unbounded` and `nominal` of fmi3Variable.xsd's
///   RealVariableAttributes ("unknown field "unit" in element
///   "FmiFloat64"").
///
/// So any FMI 3.0 model description with a unit on a variable, or an
/// electric unit, fails to parse. The text is parsed as it is first; only
/// if that fails is it parsed as [`for_fmi_schema_0_8`] rewrites it: the
/// two exponents in lower case and those six attributes of the float
/// variables left out, in the text handed to the parser only (the master
/// reads no units or nominals; the unpacked file stays as it is). With a
/// fixed fmi-schema the first parse succeeds and nothing is rewritten.
fn import3(fmu: &Path) -> Result<Fmi3Import, ::fmi::Error> {
    use ::fmi::fmi3::schema::Fmi3ModelDescription;
    use ::fmi::schema::traits::FmiModelDescription;
    let dir = tempfile::Builder::new().prefix("fmi-rs").tempdir()?;
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu)?)?;
    zip.extract(dir.path())?;
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml"))?;
    match Fmi3ModelDescription::deserialize(&xml) {
        Ok(_) => Fmi3Import::new(dir, &xml),
        Err(first) => {
            let fixed = for_fmi_schema_0_8(&xml);
            match Fmi3ModelDescription::deserialize(&fixed) {
                Ok(_) if fixed != xml => Fmi3Import::new(dir, &fixed),
                // The rewrite is not the cure: say what the text as it is
                // gave.
                _ => Err(first.into()),
            }
        }
    }
}

/// The FMI 3.0 float attributes fmi-schema 0.8.0 does not declare.
const FLOAT_ATTRIBUTES_UNKNOWN_TO_FMI_SCHEMA: [&str; 6] = [
    "quantity",
    "unit",
    "displayUnit",
    "relativeQuantity",
    "unbounded",
    "nominal",
];

/// `xml` as fmi-schema 0.8.0 reads it ([`import3`]): `A`, `K` of every
/// `<BaseUnit>` as `a`, `k`; the attributes of
/// [`FLOAT_ATTRIBUTES_UNKNOWN_TO_FMI_SCHEMA`] of every `<Float64>` and
/// `<Float32>` left out. Everything else byte for byte.
fn for_fmi_schema_0_8(xml: &str) -> String {
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(lt) = rest.find('<') {
        out.push_str(&rest[..lt]);
        rest = &rest[lt..];
        let name_len = rest[1..]
            .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
            .map_or(rest.len() - 1, |n| n);
        let name = &rest[1..1 + name_len];
        let float = name == "Float64" || name == "Float32";
        if !(float || name == "BaseUnit") {
            out.push_str(&rest[..1 + name_len]);
            rest = &rest[1 + name_len..];
            continue;
        }
        out.push('<');
        out.push_str(name);
        rest = &rest[1 + name_len..];
        // Attributes up to the tag's end: `name="value"` or `name='value'`
        // (a value holds no raw quote of its own kind).
        loop {
            let trimmed = rest.trim_start();
            let ws = &rest[..rest.len() - trimmed.len()];
            let Some(eq) = trimmed.find('=') else { break };
            let key = trimmed[..eq].trim_end();
            if key.is_empty() || key.contains(['>', '/', '<']) {
                break;
            }
            let after = trimmed[eq + 1..].trim_start();
            let Some(q) = after.chars().next().filter(|c| *c == '"' || *c == '\'') else {
                break;
            };
            let Some(close) = after[1..].find(q) else {
                break;
            };
            let value_len = close + 2;
            let consumed = rest.len() - after.len() + value_len;
            let value = &after[..value_len];
            if float && FLOAT_ATTRIBUTES_UNKNOWN_TO_FMI_SCHEMA.contains(&key) {
                // left out
            } else if !float && (key == "A" || key == "K") {
                out.push_str(ws);
                out.push_str(&key.to_ascii_lowercase());
                out.push('=');
                out.push_str(value);
            } else {
                out.push_str(&rest[..consumed]);
            }
            rest = &rest[consumed..];
        }
    }
    out.push_str(rest);
    out
}

/// The variables of an FMI 2.0 model description.
fn variables2(import: &Fmi2Import) -> Vec<VarInfo> {
    import
        .model_description()
        .get_model_variables()
        .map(|v| VarInfo {
            name: v.name.clone(),
            vr: v.value_reference,
            ty: match v.elem {
                ScalarVariableElement::Real(_) => VarType::Real,
                ScalarVariableElement::Integer(_) => VarType::Integer,
                ScalarVariableElement::Boolean(_) => VarType::Boolean,
                _ => VarType::Other,
            },
            causality: Causality::from(&v.causality),
            dims: Vec::new(),
            len: 1,
        })
        .collect()
}

/// The variables of an FMI 3.0 model description. An array whose size is
/// given by a structural parameter (`<Dimension valueReference=..>`) is
/// listed as `Other`: the master moves fixed-size arrays only.
fn variables3(import: &Fmi3Import) -> Vec<VarInfo> {
    fn info<V: ArrayableVariableTrait + ?Sized>(v: &V, ty: VarType) -> VarInfo {
        let fixed: Option<Vec<usize>> = v
            .dimensions()
            .iter()
            .map(|d| match d {
                Dimension::Fixed(n) => usize::try_from(*n).ok(),
                Dimension::Variable(_) => None,
            })
            .collect();
        let (ty, dims) = match fixed {
            Some(d) => (ty, d),
            None => (VarType::Other, Vec::new()),
        };
        VarInfo {
            name: v.name().to_owned(),
            vr: v.value_reference(),
            ty,
            causality: Causality::from(v.causality()),
            len: dims
                .iter()
                .product::<usize>()
                .max(usize::from(dims.is_empty())),
            dims,
        }
    }
    import
        .model_description()
        .model_variables
        .variables
        .iter()
        .map(|v| match v {
            Variable::Float64(x) => info(x, VarType::Real),
            Variable::Int32(x) => info(x, VarType::Integer),
            Variable::Boolean(x) => info(x, VarType::Boolean),
            Variable::Float32(x) => info(x, VarType::Other),
            Variable::Int8(x) => info(x, VarType::Other),
            Variable::UInt8(x) => info(x, VarType::Other),
            Variable::Int16(x) => info(x, VarType::Other),
            Variable::UInt16(x) => info(x, VarType::Other),
            Variable::UInt32(x) => info(x, VarType::Other),
            Variable::Int64(x) => info(x, VarType::Other),
            Variable::UInt64(x) => info(x, VarType::Other),
            Variable::String(x) => info(x, VarType::Other),
            Variable::Binary(x) => info(x, VarType::Other),
            Variable::Clock(x) => VarInfo {
                name: x.name().to_owned(),
                vr: x.value_reference(),
                ty: VarType::Other,
                causality: Causality::from(x.causality()),
                dims: Vec::new(),
                len: 1,
            },
        })
        .collect()
}

/// What the Model Exchange integration needs of an FMI 2.0 description:
/// nx (the `<Derivatives>`), ni (`numberOfEventIndicators`), whether
/// fmi2CompletedIntegratorStep is needed, and for the Jacobian the value
/// references of the derivatives and of their states (each derivative's
/// `derivative` attribute names its state).
fn me_setup2(import: &Fmi2Import, instance: &str, integrator: &IntegratorSettings) -> MeSetup {
    let md = import.model_description();
    let me = md.model_exchange.as_ref();
    let vars: Vec<&::fmi::fmi2::schema::ScalarVariable> = md.get_model_variables().collect();
    let at = |index: u32| vars.get((index as usize).wrapping_sub(1)).copied();
    let derivatives: Option<Vec<(u32, u32)>> = md
        .model_structure
        .derivatives
        .unknowns
        .iter()
        .map(|u| {
            let d = at(u.index)?;
            let ScalarVariableElement::Real(r) = &d.elem else {
                return None;
            };
            Some((d.value_reference, at(r.derivative?)?.value_reference))
        })
        .collect();
    let provides = me.and_then(|m| m.provides_directional_derivative) == Some(true);
    let (jacobian, no_jacobian) = match (provides, derivatives) {
        (true, Some(pairs)) => (Some(pairs.into_iter().unzip()), ""),
        (true, None) => (
            None,
            "its <Derivatives> do not all name a Real with a `derivative` attribute",
        ),
        (false, _) => (
            None,
            "its model description does not declare providesDirectionalDerivative",
        ),
    };
    MeSetup {
        instance: instance.to_owned(),
        states: md.num_states(),
        indicators: md.num_event_indicators(),
        integrator: *integrator,
        completed_needed: !me
            .and_then(|m| m.completed_integrator_step_not_needed)
            .unwrap_or(false),
        jacobian,
        no_jacobian,
    }
}

/// [`me_setup2`] for FMI 3.0: nx and ni are the element counts of the
/// `<ContinuousStateDerivative>`s and `<EventIndicator>`s (arrays count
/// all their elements); fmi3CompletedIntegratorStep only where
/// `needsCompletedIntegratorStep`. No Jacobian: the `fmi` crate 0.8 has no
/// fmi3GetDirectionalDerivative.
fn me_setup3(
    import: &Fmi3Import,
    vars: &[VarInfo],
    instance: &str,
    integrator: &IntegratorSettings,
) -> MeSetup {
    let md = import.model_description();
    let len = |vr: u32| {
        vars.iter()
            .find(|v| v.vr == vr && v.ty == VarType::Real)
            .map_or(1, |v| v.len)
    };
    let structure = &md.model_structure;
    MeSetup {
        instance: instance.to_owned(),
        states: structure
            .continuous_state_derivatives()
            .map(|u| len(u.value_reference))
            .sum(),
        indicators: structure
            .event_indicators()
            .map(|u| len(u.value_reference))
            .sum(),
        integrator: *integrator,
        completed_needed: md
            .model_exchange
            .as_ref()
            .and_then(|m| m.needs_completed_integrator_step)
            .unwrap_or(false),
        jacobian: None,
        no_jacobian: "the fmi crate 0.8 the master imports through has no \
                      fmi3GetDirectionalDerivative",
    }
}

impl Slave {
    /// Unpacks `fmu` and instantiates it as `instance_name`.
    pub fn load(fmu: &Path, instance_name: &str) -> Result<Self, MasterError> {
        Self::load_from(&mut Imports::default(), fmu, instance_name)
    }

    /// Instantiates `fmu` as `instance_name` from its import in `imports`
    /// (importing it on first use), as Co-Simulation if the FMU declares
    /// it.
    pub fn load_from(
        imports: &mut Imports,
        fmu: &Path,
        instance_name: &str,
    ) -> Result<Self, MasterError> {
        Self::load_with(
            imports,
            fmu,
            instance_name,
            MeRequest::No,
            &me::DEFAULT_INTEGRATOR,
        )
    }

    /// [`Slave::load_from`] with the interface chosen by `request`: Model
    /// Exchange instances are integrated by the master with `integrator`.
    pub fn load_with(
        imports: &mut Imports,
        fmu: &Path,
        instance_name: &str,
        request: MeRequest,
        integrator: &IntegratorSettings,
    ) -> Result<Self, MasterError> {
        messages::install();
        let import = imports.get(fmu)?;
        let (has_cs, has_me) = match &import {
            Import::V2(i) => {
                let md = i.model_description();
                (md.co_simulation.is_some(), md.model_exchange.is_some())
            }
            Import::V3(i) => {
                let md = i.model_description();
                (md.co_simulation.is_some(), md.model_exchange.is_some())
            }
        };
        // The archive's file name: an SSP's FMUs sit in a temporary folder.
        let file = fmu.file_name().unwrap_or(fmu.as_os_str()).to_string_lossy();
        let refused = |why: &str| MasterError::System(format!("{instance_name}: {file}: {why}"));
        let as_me = match request {
            MeRequest::Required if !has_me => {
                return Err(refused(
                    "the FMU declares no <ModelExchange> (it is Co-Simulation only), so it \
                     cannot run as Model Exchange",
                ))
            }
            MeRequest::Required => true,
            MeRequest::IfDeclared => has_me,
            MeRequest::No => has_me && !has_cs,
        };
        if !as_me && !has_cs {
            return Err(refused(
                "the FMU declares neither <CoSimulation> nor <ModelExchange>",
            ));
        }
        let (instantiated, func, vars) = match (&import, as_me) {
            (Import::V2(i), false) => (
                i.instantiate_cs(instance_name, false, false)
                    .map(|x| Instance::V2(Box::new(x))),
                "fmi2Instantiate",
                variables2(i),
            ),
            (Import::V2(i), true) => {
                let setup = me_setup2(i, instance_name, integrator);
                setup.check().map_err(|e| refused(&e))?;
                let x = i
                    .instantiate_me(instance_name, false, false)
                    .map(|x| Instance::Me2(Box::new(Me::new(x, setup))));
                (x, "fmi2Instantiate", variables2(i))
            }
            // No event mode, no early return, no intermediate update: the
            // loop is a fixed-step Co-Simulation master.
            (Import::V3(i), false) => (
                i.instantiate_cs(instance_name, false, false, false, false, &[])
                    .map(|x| Instance::V3(Box::new(x))),
                "fmi3InstantiateCoSimulation",
                variables3(i),
            ),
            (Import::V3(i), true) => {
                let vars = variables3(i);
                let setup = me_setup3(i, &vars, instance_name, integrator);
                setup.check().map_err(|e| refused(&e))?;
                let x = i
                    .instantiate_me(instance_name, false, false)
                    .map(|x| Instance::Me3(Box::new(Me::new(x, setup))));
                (x, "fmi3InstantiateModelExchange", vars)
            }
        };
        // The instantiation's refusals come through the logger too.
        let mut logged = messages::take();
        for m in &mut logged {
            if m.instance.is_empty() {
                m.instance = instance_name.to_owned();
            }
        }
        let instance = instantiated.map_err(|e| {
            MasterError::Call(CallError {
                instance: instance_name.to_owned(),
                call: func.into(),
                status: e.to_string(),
                messages: logged.iter().map(|m| reason(func, &m.text)).collect(),
            })
        })?;
        let by_name = vars
            .iter()
            .enumerate()
            .map(|(i, v)| (v.name.clone(), i))
            .collect();
        let slave = Self {
            name: instance_name.to_owned(),
            instance,
            import,
            vars,
            by_name,
            time: 0.0,
            log: LogOptions::default(),
        };
        // A warning of a successful instantiation (e.g. an ignored
        // resource location) is shown like any other.
        slave.report(func, func, false, &logged);
        Ok(slave)
    }

    /// Instantiates `fmu` as `instance_name` for a processor-in-the-loop
    /// run: a controller whose law the firmware runs gets the board of
    /// `target` in place of its library, any other FMU is loaded as by
    /// [`Slave::load_from`]. The controller must be an FMI 2.0 archive,
    /// whose variables are those the master keeps for the board.
    pub fn load_pil(
        imports: &mut Imports,
        fmu: &Path,
        instance_name: &str,
        target: &PilTarget,
        request: MeRequest,
        integrator: &IntegratorSettings,
    ) -> Result<Self, MasterError> {
        let import = imports.get(fmu)?;
        let Import::V2(i) = &import else {
            let id = Self::identifier(&import);
            if super::pil::runs_on_target(&id) {
                return Err(MasterError::System(format!(
                    "{instance_name}: processor-in-the-loop takes the FMI 2.0 {id} (build/*.ssp), \
                     not the FMI 3.0 archive {}",
                    fmu.display()
                )));
            }
            return Self::load_with(imports, fmu, instance_name, request, integrator);
        };
        let id = Self::identifier(&import);
        let Some(booted) = PilInstance::boot(&id, target) else {
            return Self::load_with(imports, fmu, instance_name, request, integrator);
        };
        let pil = booted.map_err(|e| {
            MasterError::Call(CallError {
                instance: instance_name.to_owned(),
                call: format!("booting the {} firmware", target.core),
                status: "failed".into(),
                messages: vec![e],
            })
        })?;
        let vars = variables2(i);
        let by_name = vars
            .iter()
            .enumerate()
            .map(|(i, v)| (v.name.clone(), i))
            .collect();
        Ok(Self {
            name: instance_name.to_owned(),
            instance: Instance::Pil(Box::new(pil)),
            import,
            vars,
            by_name,
            time: 0.0,
            log: LogOptions::default(),
        })
    }

    /// What the target measured, for an instance whose law ran on it
    /// (after [`Slave::terminate`]).
    pub fn pil_cost(&self) -> Option<PilCost> {
        match &self.instance {
            Instance::Pil(p) => p.cost(&self.name),
            _ => None,
        }
    }

    /// The FMI version of this instance (a PIL instance has its FMU's FMI
    /// 2.0 variables).
    pub fn fmi_version(&self) -> FmiVersion {
        match self.instance {
            Instance::V2(_) | Instance::Me2(_) | Instance::Pil(_) => FmiVersion::Fmi2,
            Instance::V3(_) | Instance::Me3(_) => FmiVersion::Fmi3,
        }
    }

    /// Whether the master integrates this instance (Model Exchange).
    pub fn is_model_exchange(&self) -> bool {
        matches!(self.instance, Instance::Me2(_) | Instance::Me3(_))
    }

    /// What the Model Exchange integration did so far; `None` for a
    /// Co-Simulation instance.
    pub fn me_stats(&self) -> Option<&MeStats> {
        match &self.instance {
            Instance::Me2(m) => Some(m.stats()),
            Instance::Me3(m) => Some(m.stats()),
            _ => None,
        }
    }

    /// The log categories the model description declares.
    pub fn log_categories(&self) -> Vec<String> {
        match &self.import {
            Import::V2(i) => i
                .model_description()
                .log_categories
                .iter()
                .flat_map(|l| l.categories.iter().map(|c| c.name.clone()))
                .collect(),
            Import::V3(i) => i
                .model_description()
                .log_categories
                .iter()
                .flat_map(|l| l.categories.iter().map(|c| c.name.clone()))
                .collect(),
        }
    }

    /// Switches on the FMU's status categories and those `log` asks for
    /// (fmi2SetDebugLogging, fmi3SetDebugLogging; every category for
    /// `all`); names this FMU does not declare are left out (the system
    /// checks that some FMU declares each). Messages are printed at
    /// simulated time `start` until initialization.
    pub fn set_logging(&mut self, log: &LogOptions, start: f64) -> Result<(), MasterError> {
        self.time = start;
        self.log = log.clone();
        let declared = self.log_categories();
        let on: Vec<&str> = if log.all() {
            Vec::new()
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
            on
        };
        let (func, r) = if let Some(r) = fmi2!(&mut self.instance, i => {
            outcome2(Common2::set_debug_logging(i, true, &on))
        }) {
            ("fmi2SetDebugLogging", r)
        } else if let Some(r) = fmi3!(&mut self.instance, i => {
            o3(Common3::set_debug_logging(i, true, &on))
        }) {
            ("fmi3SetDebugLogging", r)
        } else {
            // The target logs nothing; its refusals come back as errors.
            return Ok(());
        };
        self.finish(func, || func.into(), r)
    }

    /// What the FMU logged since the last take, each message with this
    /// instance's name where the callback gave none (FMI 3.0's).
    #[inline]
    fn take(&self) -> Vec<FmuMessage> {
        let mut logged = messages::take();
        for m in &mut logged {
            if m.instance.is_empty() {
                m.instance.clone_from(&self.name);
            }
        }
        logged
    }

    /// The master's answer to the FMI call `call` (C function `func`) that
    /// came back as `r`, with what the FMU logged during it: an error for
    /// Discard, Error and Fatal, carrying the messages; for a success, the
    /// messages that report a problem (and, with `--log`, all of them) are
    /// printed and the run goes on. `call` is built only when needed, so a
    /// quiet step costs one look at an empty list.
    #[inline]
    fn finish(
        &mut self,
        func: &str,
        call: impl FnOnce() -> String,
        r: Outcome,
    ) -> Result<(), MasterError> {
        let logged = self.take();
        match r {
            Err(status) => Err(MasterError::Call(CallError {
                instance: self.name.clone(),
                call: call(),
                status,
                messages: logged.iter().map(|m| reason(func, &m.text)).collect(),
            })),
            Ok(warned) => {
                if warned || !logged.is_empty() {
                    self.report(func, &call(), warned, &logged);
                }
                Ok(())
            }
        }
    }

    /// Prints the messages of a successful call (`warned`: it returned
    /// fmi2Warning or fmi3Warning).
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
                text: format!(
                    "returned {}Warning (the FMU logged no reason)",
                    self.fmi_version().prefix()
                ),
            };
            self.log.print(self.time, call, &m);
        }
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn model_identifier(&self) -> String {
        Self::identifier(&self.import)
    }

    /// The Co-Simulation model identifier, or Model Exchange's for an FMU
    /// without Co-Simulation.
    fn identifier(import: &Import) -> String {
        match import {
            Import::V2(i) => {
                let md = i.model_description();
                md.co_simulation
                    .as_ref()
                    .map(|cs| cs.model_identifier.clone())
                    .or_else(|| {
                        md.model_exchange
                            .as_ref()
                            .map(|m| m.model_identifier.clone())
                    })
            }
            Import::V3(i) => {
                let md = i.model_description();
                md.co_simulation
                    .as_ref()
                    .map(|cs| cs.model_identifier.clone())
                    .or_else(|| {
                        md.model_exchange
                            .as_ref()
                            .map(|m| m.model_identifier.clone())
                    })
            }
        }
        .unwrap_or_default()
    }

    /// The variables, in model-description order; an [`Element`]'s `var`
    /// indexes this list.
    pub fn variables(&self) -> &[VarInfo] {
        &self.vars
    }

    /// The variable named exactly `name`.
    pub fn var(&self, name: &str) -> Result<&VarInfo, MasterError> {
        self.by_name
            .get(name)
            .map(|&i| &self.vars[i])
            .ok_or_else(|| self.unknown(name))
    }

    fn unknown(&self, name: &str) -> MasterError {
        MasterError::UnknownVariable(format!("{}.{name}", self.name))
    }

    /// The scalar elements `name` addresses: a variable (every element of
    /// an FMI 3.0 array), an element `base[k]` of an FMI 3.0 array, or,
    /// where no variable has the name, the scalars `name[1]`, `name[2]`,
    /// ... of FMI 2.0's structured naming convention.
    pub fn port(&self, name: &str) -> Result<Port, MasterError> {
        if let Some(&i) = self.by_name.get(name) {
            let v = &self.vars[i];
            return Ok(Port {
                ty: v.ty,
                elements: (0..v.len).map(|index| Element { var: i, index }).collect(),
            });
        }
        if let Some((base, inside)) = name.strip_suffix(']').and_then(|n| n.rsplit_once('[')) {
            if let Some(&i) = self.by_name.get(base) {
                let v = &self.vars[i];
                return match v.element_index(inside) {
                    Some(index) => Ok(Port {
                        ty: v.ty,
                        elements: vec![Element { var: i, index }],
                    }),
                    None => Err(self.unknown(name)),
                };
            }
        }
        let mut elements = Vec::new();
        let mut ty = None;
        for k in 1.. {
            let Some(&i) = self.by_name.get(&format!("{name}[{k}]")) else {
                break;
            };
            let v = &self.vars[i];
            if v.len != 1 || ty.is_some_and(|t| t != v.ty) {
                return Err(MasterError::Type(format!(
                    "{}.{name}: the elements {name}[1], {name}[2], ... are not scalars of one type",
                    self.name
                )));
            }
            ty = Some(v.ty);
            elements.push(Element { var: i, index: 0 });
        }
        match ty {
            Some(ty) => Ok(Port { ty, elements }),
            None => Err(self.unknown(name)),
        }
    }

    /// The name of one element (`q[2]`): the column name of a recorded
    /// value.
    pub fn element_name(&self, e: Element) -> String {
        self.vars[e.var].element_name(e.index)
    }

    /// The outputs of type Real, in model-description order.
    pub fn real_outputs(&self) -> impl Iterator<Item = &VarInfo> {
        self.vars
            .iter()
            .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
    }

    /// Sets `values` (one per element of `port`, of its type). FMI 2.0:
    /// one fmi2Set* call per element, as named. FMI 3.0: one fmi3Set*
    /// call per variable; a part of an array is set as the array read
    /// (fmi3Get*) with those elements changed, and the report names the
    /// elements asked for.
    pub fn set(&mut self, port: &Port, values: &[Value]) -> Result<(), MasterError> {
        if values.len() != port.elements.len() {
            return Err(MasterError::Type(format!(
                "{}: {} values for {} elements",
                self.name,
                values.len(),
                port.elements.len()
            )));
        }
        for (e, v) in port.elements.iter().zip(values) {
            let fits = matches!(
                (port.ty, v),
                (VarType::Real, _)
                    | (VarType::Integer, Value::Integer(_))
                    | (VarType::Boolean, Value::Boolean(_))
            );
            if !fits {
                return Err(MasterError::Type(format!(
                    "{}.{}: {v:?} does not fit a {:?}",
                    self.name,
                    self.element_name(*e),
                    port.ty
                )));
            }
        }
        match self.instance {
            Instance::V2(_) | Instance::Me2(_) | Instance::Pil(_) => {
                for (e, v) in port.elements.iter().zip(values) {
                    self.set2(e.var, *v)?;
                }
                Ok(())
            }
            Instance::V3(_) | Instance::Me3(_) => {
                // The variables in the order of their first element.
                let mut order: Vec<usize> = Vec::new();
                for e in &port.elements {
                    if !order.contains(&e.var) {
                        order.push(e.var);
                    }
                }
                for var in order {
                    let mine: Vec<(usize, Value)> = port
                        .elements
                        .iter()
                        .zip(values)
                        .filter(|(e, _)| e.var == var)
                        .map(|(e, v)| (e.index, *v))
                        .collect();
                    self.set3(var, port.ty, &mine)?;
                }
                Ok(())
            }
        }
    }

    fn set2(&mut self, var: usize, value: Value) -> Result<(), MasterError> {
        if let Instance::Pil(p) = &mut self.instance {
            let v = &self.vars[var];
            let r = match (v.ty, value) {
                (VarType::Real, x) => p.set_real(v.vr, x.as_f64()),
                (VarType::Integer, Value::Integer(i)) => p.set_integer(v.vr, i),
                _ => Err(format!("{value:?} does not fit a {:?}", v.ty)),
            };
            let call = format!("set {} = {}", v.name, value.shown());
            return self.finish("set", || call, r.map(|()| false));
        }
        let v = &self.vars[var];
        let (func, r) = match (v.ty, value) {
            (VarType::Real, x) => (
                "fmi2SetReal",
                fmi2!(&mut self.instance, i => i.set_real(&[v.vr], &[x.as_f64()])),
            ),
            (VarType::Integer, Value::Integer(n)) => (
                "fmi2SetInteger",
                fmi2!(&mut self.instance, i => i.set_integer(&[v.vr], &[n])),
            ),
            (VarType::Boolean, Value::Boolean(b)) => (
                "fmi2SetBoolean",
                fmi2!(&mut self.instance, i => i.set_boolean(&[v.vr], &[i32::from(b)])),
            ),
            _ => {
                return Err(MasterError::Type(format!(
                    "{}.{}: {value:?} does not fit a {:?}",
                    self.name, v.name, v.ty
                )))
            }
        };
        let r = r.expect("set2 on an FMI 2.0 instance only");
        let call = format!("{func} {} = {}", v.name, value.shown());
        self.finish(func, || call, outcome2(r))
    }

    /// Sets the elements `(index, value)` of FMI 3.0 variable `var`.
    fn set3(
        &mut self,
        var: usize,
        ty: VarType,
        elems: &[(usize, Value)],
    ) -> Result<(), MasterError> {
        let v = self.vars[var].clone();
        let whole = elems.len() == v.len && elems.iter().enumerate().all(|(k, (i, _))| *i == k);
        let shown = if whole {
            let vals: Vec<String> = elems.iter().map(|(_, x)| x.shown()).collect();
            format!("{} = {}", v.name, vals.join(" "))
        } else {
            elems
                .iter()
                .map(|(i, x)| format!("{} = {}", v.element_name(*i), x.shown()))
                .collect::<Vec<_>>()
                .join(", ")
        };
        macro_rules! read_modify_write {
            ($get:ident, $set:ident, $gname:literal, $sname:literal, $zero:expr, $conv:expr) => {{
                let mut buf = vec![$zero; v.len];
                if !whole {
                    let r = fmi3!(&mut self.instance, i => o3(i.$get(&[v.vr], &mut buf)))
                        .expect("set3 on an FMI 3.0 instance only");
                    let name = v.name.clone();
                    self.finish($gname, || format!("{} {name}", $gname), r)?;
                }
                for (k, x) in elems {
                    buf[*k] = $conv(*x);
                }
                let r = fmi3!(&mut self.instance, i => o3(i.$set(&[v.vr], &buf)))
                    .expect("set3 on an FMI 3.0 instance only");
                self.finish($sname, || format!("{} {shown}", $sname), r)
            }};
        }
        match ty {
            VarType::Real => read_modify_write!(
                get_float64,
                set_float64,
                "fmi3GetFloat64",
                "fmi3SetFloat64",
                0.0f64,
                Value::as_f64
            ),
            VarType::Integer => read_modify_write!(
                get_int32,
                set_int32,
                "fmi3GetInt32",
                "fmi3SetInt32",
                0i32,
                |x: Value| match x {
                    Value::Integer(i) => i,
                    _ => 0,
                }
            ),
            VarType::Boolean => read_modify_write!(
                get_boolean,
                set_boolean,
                "fmi3GetBoolean",
                "fmi3SetBoolean",
                false,
                |x: Value| matches!(x, Value::Boolean(true))
            ),
            VarType::Other => Err(MasterError::Type(format!(
                "{}.{}: only Real, Integer and Boolean variables can be set",
                self.name, v.name
            ))),
        }
    }

    /// Sets the Real variables `vrs` (every element of each, in order)
    /// from `values`.
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), MasterError> {
        let (func, r) = match &mut self.instance {
            Instance::V2(i) => ("fmi2SetReal", outcome2(i.set_real(vrs, values))),
            Instance::Me2(m) => ("fmi2SetReal", outcome2(m.fmu.set_real(vrs, values))),
            Instance::V3(i) => ("fmi3SetFloat64", o3(i.set_float64(vrs, values))),
            Instance::Me3(m) => ("fmi3SetFloat64", o3(m.fmu.set_float64(vrs, values))),
            Instance::Pil(p) => (
                "set",
                vrs.iter()
                    .zip(values)
                    .try_for_each(|(vr, x)| p.set_real(*vr, *x))
                    .map(|()| false),
            ),
        };
        self.finish(func, || func.into(), r)
    }

    /// Reads the Real variables `vrs` (every element of each, in order)
    /// into `values`.
    pub fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), MasterError> {
        let (func, r) = match &mut self.instance {
            Instance::V2(i) => ("fmi2GetReal", outcome2(i.get_real(vrs, values))),
            Instance::Me2(m) => ("fmi2GetReal", outcome2(m.fmu.get_real(vrs, values))),
            Instance::V3(i) => ("fmi3GetFloat64", o3(i.get_float64(vrs, values))),
            Instance::Me3(m) => ("fmi3GetFloat64", o3(m.fmu.get_float64(vrs, values))),
            Instance::Pil(p) => ("get", p.get_reals(vrs, values).map(|()| false)),
        };
        self.finish(func, || func.into(), r)
    }

    /// FMI 2.0: fmi2SetupExperiment and fmi2EnterInitializationMode. FMI
    /// 3.0: fmi3EnterInitializationMode with the same start and stop. No
    /// tolerance for Co-Simulation (the FMUs' integrators have their own);
    /// a Model Exchange FMU is told the master's relative tolerance (none
    /// for rk4), which the standard lets it use for its own algebra.
    pub fn enter_initialization(&mut self, start: f64, stop: f64) -> Result<(), MasterError> {
        self.time = start;
        let tolerance = match &self.instance {
            Instance::Me2(m) => m.settings().method.tolerances().map(|t| t.0),
            Instance::Me3(m) => m.settings().method.tolerances().map(|t| t.0),
            _ => None,
        };
        if let Some(r) = fmi2!(&mut self.instance, i => {
            outcome2(Common2::setup_experiment(i, tolerance, start, Some(stop)))
        }) {
            self.finish(
                "fmi2SetupExperiment",
                || format!("fmi2SetupExperiment(start {start}, stop {stop})"),
                r,
            )?;
            let r = fmi2!(&mut self.instance, i => {
                outcome2(Common2::enter_initialization_mode(i))
            })
            .expect("an FMI 2.0 instance");
            return self.finish(
                "fmi2EnterInitializationMode",
                || "fmi2EnterInitializationMode".into(),
                r,
            );
        }
        if let Some(r) = fmi3!(&mut self.instance, i => {
            o3(Common3::enter_initialization_mode(i, tolerance, start, Some(stop)))
        }) {
            return self.finish(
                "fmi3EnterInitializationMode",
                || format!("fmi3EnterInitializationMode(start {start}, stop {stop})"),
                r,
            );
        }
        if let Instance::Pil(p) = &mut self.instance {
            p.enter_initialization(start);
        }
        Ok(())
    }

    /// Leaves Initialization Mode: Co-Simulation to Step Mode; Model
    /// Exchange to Event Mode, then the event iteration and
    /// Continuous-Time Mode ([`Me::start`]).
    pub fn exit_initialization(&mut self) -> Result<(), MasterError> {
        let (func, r) = match &mut self.instance {
            Instance::V2(i) => (
                "fmi2ExitInitializationMode",
                outcome2(Common2::exit_initialization_mode(&mut **i)),
            ),
            Instance::Me2(m) => (
                "fmi2ExitInitializationMode",
                outcome2(Common2::exit_initialization_mode(&mut m.fmu)),
            ),
            // eventModeUsed = false: on to Step Mode.
            Instance::V3(i) => (
                "fmi3ExitInitializationMode",
                o3(Common3::exit_initialization_mode(&mut **i)),
            ),
            Instance::Me3(m) => (
                "fmi3ExitInitializationMode",
                o3(Common3::exit_initialization_mode(&mut m.fmu)),
            ),
            Instance::Pil(p) => (
                "exit initialization on the target",
                p.exit_initialization().map(|()| false),
            ),
        };
        self.finish(func, || func.into(), r)?;
        let t0 = self.time;
        let r = match &mut self.instance {
            Instance::Me2(m) => m.start(t0),
            Instance::Me3(m) => m.start(t0),
            _ => return Ok(()),
        };
        self.me_finish(r, || format!("the initial event iteration at t = {t0}"))
    }

    /// doStep(t, h), or the master's integration of a Model Exchange
    /// instance over it ([`Me::step`]); its messages are printed at t. An
    /// FMI 3.0 FMU that sets `terminateSimulation` ends the run as a failed
    /// call does.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), MasterError> {
        self.time = t;
        let (func, r) = match &mut self.instance {
            Instance::V2(i) => ("fmi2DoStep", outcome2(i.do_step(t, h, true))),
            Instance::V3(i) => {
                let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
                let r = i.do_step(
                    t,
                    h,
                    true,
                    &mut event,
                    &mut terminate,
                    &mut early,
                    &mut last,
                );
                let r = match o3(r) {
                    Ok(_) if terminate => {
                        Err("the FMU asked to end the simulation (terminateSimulation)".into())
                    }
                    r => r,
                };
                ("fmi3DoStep", r)
            }
            Instance::Me2(m) => {
                let r = m.step(t, h);
                return self.me_finish(r, || format!("Model Exchange step at t = {t}"));
            }
            Instance::Me3(m) => {
                let r = m.step(t, h);
                return self.me_finish(r, || format!("Model Exchange step at t = {t}"));
            }
            Instance::Pil(p) => ("step on the target", p.do_step(t, h).map(|()| false)),
        };
        self.finish(func, || format!("{func} at t = {t}"), r)
    }

    /// The master's answer to a Model Exchange operation (`what` describes
    /// it for the messages of a success): a failed FMI call is reported as
    /// [`Slave::finish`] reports it, any other failure (the integrator gave
    /// up, ...) as a system error with what the FMU logged; a success
    /// prints the messages as a call's do.
    fn me_finish(
        &mut self,
        r: Result<(), MeError>,
        what: impl FnOnce() -> String,
    ) -> Result<(), MasterError> {
        let warned = match &mut self.instance {
            Instance::Me2(m) => m.take_warning(),
            Instance::Me3(m) => m.take_warning(),
            _ => None,
        };
        match r {
            Ok(()) => self.finish(warned.unwrap_or(""), what, Ok(warned.is_some())),
            Err(MeError::Call { func, call, status }) => self.finish(func, || call, Err(status)),
            Err(MeError::Other(message)) => {
                let logged = self.take();
                let mut text = format!("{}: {message}", self.name);
                if !logged.is_empty() {
                    let said: Vec<&str> = logged.iter().map(|m| m.text.as_str()).collect();
                    text.push_str(&format!(" (the FMU logged: {})", said.join("; ")));
                }
                Err(MasterError::System(text))
            }
        }
    }

    /// The communication point the next calls' messages are printed at
    /// (the master's step-count time after a step).
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    pub fn terminate(&mut self) -> Result<(), MasterError> {
        let (func, r) = match &mut self.instance {
            Instance::V2(i) => ("fmi2Terminate", outcome2(Common2::terminate(&mut **i))),
            Instance::Me2(m) => ("fmi2Terminate", outcome2(Common2::terminate(&mut m.fmu))),
            Instance::V3(i) => ("fmi3Terminate", o3(Common3::terminate(&mut **i))),
            Instance::Me3(m) => ("fmi3Terminate", o3(Common3::terminate(&mut m.fmu))),
            Instance::Pil(p) => ("cost report of the target", p.terminate().map(|()| false)),
        };
        self.finish(func, || func.into(), r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn array(name: &str, dims: &[usize]) -> VarInfo {
        VarInfo {
            name: name.into(),
            vr: 1,
            ty: VarType::Real,
            causality: Causality::Output,
            dims: dims.to_vec(),
            len: dims.iter().product(),
        }
    }

    #[test]
    fn array_elements_are_named_one_based_row_major() {
        let q = array("q", &[3]);
        assert_eq!(
            (0..3).map(|i| q.element_name(i)).collect::<Vec<_>>(),
            ["q[1]", "q[2]", "q[3]"]
        );
        assert_eq!(q.element_index("2"), Some(1));
        assert_eq!(q.element_index("0"), None);
        assert_eq!(q.element_index("4"), None);
        assert_eq!(q.element_index("1,1"), None);
        let m = array("M", &[2, 3]);
        assert_eq!(m.element_name(4), "M[2,2]");
        assert_eq!(m.element_index("2,2"), Some(4));
        let s = array("g", &[]);
        assert_eq!(s.element_name(0), "g");
    }

    #[test]
    fn fmi_schema_0_8_is_handed_what_it_reads() {
        let xml = r#"<Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/><DisplayUnit name="A" factor="1"/></Unit><BaseUnit K='1'>
<Float64 name="u" valueReference="1" description="a &gt; b, unit=&quot;V&quot;" unit="V" displayUnit="mV" nominal="10" start="0 0 0">
  <Dimension start="3"/></Float64><Int32 name="K" unit="x" min="1"/><Float32 name="f" quantity="q"/>"#;
        assert_eq!(
            for_fmi_schema_0_8(xml),
            r#"<Unit name="V"><BaseUnit kg="1" m="2" s="-3" a="-1"/><DisplayUnit name="A" factor="1"/></Unit><BaseUnit k='1'>
<Float64 name="u" valueReference="1" description="a &gt; b, unit=&quot;V&quot;" start="0 0 0">
  <Dimension start="3"/></Float64><Int32 name="K" unit="x" min="1"/><Float32 name="f"/>"#
        );
    }

    /// The committed FMI 3.0 model descriptions: refused by fmi-schema
    /// 0.8.0 as they are (if this fails, fmi-schema was fixed and the
    /// workaround can go), read after the rewrite, with every variable.
    #[test]
    fn the_committed_fmi3_descriptions_parse_after_the_rewrite() {
        use ::fmi::fmi3::schema::Fmi3ModelDescription;
        use ::fmi::schema::traits::FmiModelDescription;
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription/fmi3");
        for id in afsmc_fmus::NAMES {
            let xml = std::fs::read_to_string(root.join(id).join("modelDescription.xml")).unwrap();
            assert!(Fmi3ModelDescription::deserialize(&xml).is_err(), "{id}");
            let md = Fmi3ModelDescription::deserialize(&for_fmi_schema_0_8(&xml))
                .unwrap_or_else(|e| panic!("{id}: {e}"));
            assert_eq!(
                md.model_variables.variables.len(),
                xml.matches("valueReference=").count()
                    - xml.matches("<Output ").count()
                    - xml.matches("<ContinuousStateDerivative ").count()
                    - xml.matches("<InitialUnknown ").count()
                    - xml.matches("<EventIndicator ").count(),
                "{id}"
            );
        }
    }

    #[test]
    fn a_port_value_is_one_value_per_element() {
        assert_eq!(
            Value::parse_list(VarType::Real, 3, "3 3, 2"),
            Ok(vec![Value::Real(3.0), Value::Real(3.0), Value::Real(2.0)])
        );
        assert!(Value::parse_list(VarType::Real, 3, "3").is_err());
        assert_eq!(
            Value::parse_list(VarType::Integer, 1, "2"),
            Ok(vec![Value::Integer(2)])
        );
    }
}
