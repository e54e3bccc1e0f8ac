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
use afsmc_model::physics::ParamError;

/// A sampled-data control law as one controller FMU sees it.
pub trait SampledLaw: Sized + Send + 'static {
    /// What the law reads at t, and what it answers.
    type Inputs;
    type Outputs;
    type Error: std::fmt::Display;
    /// Length of the state vector of [`save`](Self::save)/[`load`](Self::load).
    const STATE_LEN: usize;

    fn info() -> ModelInfo;
    /// The variables; the outputs' InitialUnknowns dependencies are set by
    /// [`Sampled`] (every input and parameter declared here).
    fn table() -> Table;
    /// The parameters the law is built from.
    type Params: Clone;
    /// The parameters held in `v`.
    fn params(v: &Values) -> Result<Self::Params, ModelError>;
    /// The law from `p`, validated by the law.
    fn from_params(p: Self::Params) -> Result<Self, ParamError>;
    /// The law from the parameters in `v`.
    #[inline]
    fn build(v: &Values) -> Result<Self, ModelError> {
        Self::from_params(Self::params(v)?).map_err(crate::param_error)
    }
    /// The inputs held in `v`.
    fn inputs(v: &Values) -> Self::Inputs;
    /// Writes the outputs into `v`.
    fn publish(v: &mut Values, out: &Self::Outputs);
    /// The command for [t, t + h] without advancing the state.
    fn command(&self, t: f64, inputs: &Self::Inputs) -> Result<Self::Outputs, Self::Error>;
    /// The command for [t, t + h], then the state advanced over h.
    fn advance(
        &mut self,
        t: f64,
        h: f64,
        inputs: &Self::Inputs,
    ) -> Result<Self::Outputs, Self::Error>;
    /// The evolving state, `STATE_LEN` values.
    fn save(&self, out: &mut [f64]);
    /// Restores what `save` wrote; `s` has `STATE_LEN` finite values
    /// (checked by [`Sampled`]).
    fn load(&mut self, s: &[f64]);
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
            .command(t0, &L::inputs(v))
            .map_err(|e| ModelError::new(e.to_string()))?;
        L::publish(v, &out);
        Ok(())
    }

    fn start(v: &mut Values, t0: f64) -> Result<Self, ModelError> {
        let ctrl = L::build(v)?;
        let out = ctrl
            .command(t0, &L::inputs(v))
            .map_err(|e| ModelError::new(format!("initial command: {e}")))?;
        L::publish(v, &out);
        Ok(Sampled { ctrl })
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64) -> Result<(), ModelError> {
        let out = self
            .ctrl
            .advance(t, h, &L::inputs(v))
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

/// Writes `parts` one after the other into `out` (a state vector).
pub fn pack(out: &mut [f64], parts: &[&[f64]]) {
    let mut k = 0;
    for p in parts {
        out[k..k + p.len()].copy_from_slice(p);
        k += p.len();
    }
}

/// Reads `parts` one after the other out of `s` (the inverse of [`pack`]).
pub fn unpack(s: &[f64], parts: &mut [&mut [f64]]) {
    let mut k = 0;
    for p in parts.iter_mut() {
        let n = p.len();
        p.copy_from_slice(&s[k..k + n]);
        k += n;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pack_and_unpack_are_inverse() {
        let (a, b) = ([1.0, 2.0], [3.0, 4.0, 5.0]);
        let mut s = [0.0; 5];
        pack(&mut s, &[&a, &b]);
        assert_eq!(s, [1.0, 2.0, 3.0, 4.0, 5.0]);
        let (mut x, mut y) = ([0.0; 2], [0.0; 3]);
        unpack(&s, &mut [&mut x, &mut y]);
        assert_eq!((x, y), (a, b));
    }
}
