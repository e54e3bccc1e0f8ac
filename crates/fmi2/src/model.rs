//! The safe trait a model implements to become an FMU.

use super::variables::{Table, Values};

/// What the XML says about the FMU besides its variables.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelInfo {
    pub model_identifier: &'static str,
    pub model_name: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    /// DefaultExperiment: start, stop, step size.
    pub default_experiment: (f64, f64, f64),
    /// Text of documentation/index.html inside the archive (the packager
    /// adds the interface table generated from the variables).
    pub documentation: &'static str,
    /// The Model Exchange interface, for a model that implements
    /// [`ContinuousModel`] and is exported with `export_fmu!(M,
    /// model_exchange)`; `None`: Co-Simulation only.
    pub model_exchange: Option<ModelExchangeInfo>,
}

/// What the XML says of a model's Model Exchange interface besides its
/// states, which the table declares ([`crate::Variable::state`],
/// [`crate::Variable::derivative_of`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelExchangeInfo {
    /// `numberOfEventIndicators`: the length of [`ContinuousModel::event_indicators`]' output.
    pub event_indicators: usize,
}

/// A refusal by the model, naming the variable it concerns when there is one.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelError {
    pub variable: Option<String>,
    pub message: String,
}

impl ModelError {
    pub fn new(message: impl Into<String>) -> Self {
        ModelError {
            variable: None,
            message: message.into(),
        }
    }
    pub fn on(variable: impl Into<String>, message: impl Into<String>) -> Self {
        ModelError {
            variable: Some(variable.into()),
            message: message.into(),
        }
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.variable {
            Some(v) => write!(f, "{v}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

/// A co-simulation model: its variable table, how it starts, steps and
/// saves its state. The FMI layer owns the variable values ([`Values`],
/// indexed by value reference), checks every call against the standard and
/// calls these methods only in states where they make sense.
pub trait FmuModel: Sized + Send + 'static {
    /// Length of the vector `save`/`load` use.
    const STATE_LEN: usize;

    fn info() -> ModelInfo;
    /// The variables, in ScalarVariable order, with start values.
    fn table() -> Table;

    /// Initialization Mode: writes the outputs and calculated parameters
    /// that follow from the current values at `t0`. Called before any get
    /// after a set.
    fn initial_outputs(values: &mut Values, t0: f64) -> Result<(), ModelError>;

    /// End of initialization: validates the parameters as a whole and builds
    /// the running model at `t0`, writing its outputs.
    fn start(values: &mut Values, t0: f64) -> Result<Self, ModelError>;

    /// One communication step [t, t + h] with the inputs in `values` held;
    /// writes the outputs. Must not allocate. On error nothing need be
    /// consistent: the instance goes to the error state.
    fn do_step(&mut self, values: &mut Values, t: f64, h: f64) -> Result<(), ModelError>;

    /// The model's evolving state, `STATE_LEN` values.
    fn save(&self, out: &mut [f64]);
    /// Restores a state written by `save` into a model built by `start`
    /// from the same values.
    fn load(&mut self, state: &[f64]) -> Result<(), ModelError>;
}

/// What the next time event is, as fmi2NewDiscreteStates reports it.
pub type NextTimeEvent = Option<f64>;

/// A model with a continuous-time form: the importer's solver integrates
/// its continuous states (FMI 2.0 Model Exchange, 3_1). The states, their
/// derivatives and the inputs live in the layer's [`Values`] (the table
/// marks the states and names each derivative's state), so that the
/// importer's sets, fmi2SetContinuousStates and the FMU state all write one
/// place; the model computes from them. Every method but `check_continuous`
/// must not allocate.
pub trait ContinuousModel: FmuModel {
    /// Refuses a parameter set that has no continuous-time form, naming the
    /// parameter (called when a Model Exchange instance leaves
    /// Initialization Mode, after [`FmuModel::start`]).
    fn check_continuous(&self, values: &Values) -> Result<(), ModelError>;
    /// Writes the state derivatives and every output at time `t` from the
    /// states and inputs in `values`.
    fn evaluate(&mut self, values: &mut Values, t: f64) -> Result<(), ModelError>;
    /// The event indicators at `t` (`out` has
    /// [`ModelExchangeInfo::event_indicators`] elements); `evaluate` has
    /// run on the same values.
    fn event_indicators(&self, values: &Values, t: f64, out: &mut [f64]);
    /// The first time event after `t`, if any.
    fn next_time_event(&self, values: &Values, t: f64) -> NextTimeEvent;
    /// The states' nominal magnitudes, in the order of the states
    /// (the order of the derivatives in the table).
    fn nominals(values: &Values, out: &mut [f64]);
    /// The directional derivative at `t`: `seed` holds a Real value per
    /// value reference (zero but at the knowns: states and inputs), and the
    /// tangent of every derivative and output is written into `out` at its
    /// value reference (the rest of `out` is left as it is).
    fn tangent(
        &mut self,
        values: &Values,
        t: f64,
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError>;
}
