//! The sampled-data controller adapter the controller FMUs share
//! (docs/fmi.md, "Co-simulation semantics per FMU"): [`Sampled`] is the [`FmuModel`], a [`SampledLaw`]
//! says only what differs between the controllers (identity, variable
//! table, how the law is built from the parameters, which values are its
//! inputs and outputs, and its state vector).
//!
//! Semantics: `fmi2DoStep(t, h)` computes the command for [t, t + h] from
//! the inputs held at t, publishes it as the outputs, then advances the
//! law's integrators over h. In Initialization Mode the outputs are the
//! command from the initial inputs. So under `<Outputs>` nothing depends on
//! an input at a communication point (`dependencies=""`), while the
//! InitialUnknowns depend on every input and parameter (set here, after the
//! law's table). The input start values are the plant's default initial
//! configuration at rest, so that a master that reads the outputs in
//! Initialization Mode before connecting the inputs gets a finite command.

use super::common;
use afsmc_fmi2::{FmuModel, ModelError, ModelInfo, Table, Values};
use afsmc_model::control::Law;

/// A sampled-data control law as one controller FMU sees it: the law
/// itself ([`Law`]: the command, the step, the state vector) and what the
/// FMU adds, its identity, its variable table and where its parameters,
/// inputs and outputs are among the variables.
pub trait SampledLaw: Law + Send + 'static {
    fn info() -> ModelInfo;
    /// The variables; the outputs' InitialUnknowns dependencies are set by
    /// [`Sampled`] (every input and parameter declared here).
    fn table() -> Table;
    /// The parameters held in `v`.
    fn params(v: &Values) -> Result<Self::Params, ModelError>;
    /// The inputs held in `v`.
    fn inputs(v: &Values) -> Self::Inputs;
    /// Writes the outputs into `v`.
    fn publish(v: &mut Values, out: &Self::Outputs);
    /// The law from the parameters in `v`, validated by the law.
    #[inline]
    fn build(v: &Values) -> Result<Self, ModelError> {
        <Self as Law>::new(Self::params(v)?).map_err(crate::param_error)
    }
}

/// The FMU of a sampled-data controller law `L`.
pub struct Sampled<L> {
    pub(super) ctrl: L,
}

impl<L: SampledLaw> FmuModel for Sampled<L> {
    const STATE_LEN: usize = L::STATE_LEN;

    fn info() -> ModelInfo {
        L::info()
    }

    fn table() -> Table {
        let mut t = L::table();
        let deps = common::knowns(&t);
        common::set_output_dependencies(&mut t, &deps);
        t
    }

    fn initial_outputs(v: &mut Values, t0: f64) -> Result<(), ModelError> {
        let ctrl = L::build(v)?;
        let out = ctrl
            .output(t0, &L::inputs(v))
            .map_err(|e| ModelError::new(e.to_string()))?;
        L::publish(v, &out);
        Ok(())
    }

    fn start(v: &mut Values, t0: f64) -> Result<Self, ModelError> {
        let ctrl = L::build(v)?;
        let out = ctrl
            .output(t0, &L::inputs(v))
            .map_err(|e| ModelError::new(format!("initial command: {e}")))?;
        L::publish(v, &out);
        Ok(Sampled { ctrl })
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64) -> Result<(), ModelError> {
        let out = self
            .ctrl
            .step(t, h, &L::inputs(v))
            .map_err(|e| ModelError::new(e.to_string()))?;
        L::publish(v, &out);
        Ok(())
    }

    fn save(&self, out: &mut [f64]) {
        self.ctrl.save(out);
    }

    fn load(&mut self, s: &[f64]) -> Result<(), ModelError> {
        if s.len() != Self::STATE_LEN || !s.iter().all(|x| x.is_finite()) {
            return Err(ModelError::new(
                "controller state vector has the wrong length or is not finite",
            ));
        }
        self.ctrl.load(s);
        Ok(())
    }
}
