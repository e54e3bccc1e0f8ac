//! The FMUs: adapters between the FMI 2.0 export layer ([`afsmc_fmi2`]) and
//! the models ([`afsmc_model`]), one variable table each. The cdylib crates
//! in `fmus/` invoke [`export_fmu!`](afsmc_fmi2::export_fmu) on these types.

pub mod afsmc_controller;
pub mod arm_plant;
pub mod common;
pub mod sampled;
pub mod torque_afsmc_controller;

pub use afsmc_controller::AfsmcController;
pub use arm_plant::ArmPlant;
pub use torque_afsmc_controller::TorqueAfsmcController;

use afsmc_fmi2::declare::{Handle, Real3};
use afsmc_fmi2::{ModelError, Values};
use afsmc_model::physics::ParamError;
use nalgebra::Vector3;

/// The models' vectors in the layer's values: a [`Real3`] row (the layer
/// knows plain arrays, the models nalgebra's fixed-size vectors).
pub trait Vec3Values {
    fn vec3(&self, at: Handle<Real3>) -> Vector3<f64>;
    fn set_vec3(&mut self, at: Handle<Real3>, v: &Vector3<f64>);
}

impl Vec3Values for Values {
    // Inline: the adapters' generic code is instantiated in the FMU crates.
    #[inline]
    fn vec3(&self, at: Handle<Real3>) -> Vector3<f64> {
        Vector3::from(self[at])
    }
    #[inline]
    fn set_vec3(&mut self, at: Handle<Real3>, v: &Vector3<f64>) {
        self[at] = (*v).into();
    }
}

/// A model's refusal of a parameter set, as the layer reports it.
pub(crate) fn param_error(e: ParamError) -> ModelError {
    ModelError::on(e.name, e.message)
}

#[cfg(test)]
mod tests {
    use super::*;
    use afsmc_fmi2::shared::check_set_rules;
    use afsmc_fmi2::FmuModel;

    #[test]
    fn set_rules_agree_with_every_table() {
        for (name, table) in [
            ("ArmPlant", ArmPlant::table()),
            ("AfsmcController", AfsmcController::table()),
            ("TorqueAfsmcController", TorqueAfsmcController::table()),
        ] {
            if let Err(e) = check_set_rules(&table) {
                panic!("{name}: {e}");
            }
        }
    }
}
