//! The FMUs: adapters between the FMI 2.0 export layer ([`afsmc_fmi2`]) and
//! the models ([`afsmc_model`]), one variable table each. The cdylib crates
//! in `fmus/` invoke [`export_fmu!`](afsmc_fmi2::export_fmu) on these types.

pub mod afsmc_controller;
pub mod arm_plant;
pub mod common;
pub mod computed_torque_controller;
pub mod joint_pid_controller;
pub mod sampled;
pub mod torque_afsmc_controller;

pub use afsmc_controller::AfsmcController;
pub use arm_plant::ArmPlant;
pub use computed_torque_controller::ComputedTorqueController;
pub use joint_pid_controller::JointPidController;
pub use torque_afsmc_controller::TorqueAfsmcController;

/// The one list of the project's FMUs: `for_each_fmu!(callback)` expands
/// to `callback! { ArmPlant, AfsmcController, ... }`, each name a type of
/// this crate and a model identifier; `for_each_fmu!(callback, extra)` to
/// `callback! { extra; ArmPlant, ... }`. The packager, the model descriptions,
/// the conformance suite, the fuzz targets and the reliability drivers
/// iterate it; the workspace takes every crate under `fmus/`, and a test
/// checks that those are this list. Adding an FMU enrols it everywhere by
/// one line here (docs/fmi.md, "Adding an FMU").
///
/// Conventions the list relies on (checked by `tests/model_descriptions.rs`):
/// the cdylib of `FooBar` is the package `fmu-foo-bar` in `fmus/foo_bar`,
/// whose library is named `FooBar`.
#[macro_export]
macro_rules! for_each_fmu {
    ($callback:ident) => {
        $callback! { ArmPlant, AfsmcController, TorqueAfsmcController, JointPidController, ComputedTorqueController }
    };
    ($callback:ident, $extra:ident) => {
        $callback! { $extra; ArmPlant, AfsmcController, TorqueAfsmcController, JointPidController, ComputedTorqueController }
    };
}

macro_rules! names {
    ($($fmu:ident),+) => {
        /// The model identifiers of [`for_each_fmu!`], in its order.
        pub const NAMES: &[&str] = &[$(stringify!($fmu)),+];
    };
}
for_each_fmu!(names);

macro_rules! model_exchange {
    ($($fmu:ident),+) => {
        /// Whether the FMU `model_identifier` declares Model Exchange as
        /// well as Co-Simulation (its info's `model_exchange`).
        pub fn with_model_exchange(model_identifier: &str) -> bool {
            use afsmc_fmi2::FmuModel;
            $(if model_identifier == stringify!($fmu) {
                return $fmu::info().model_exchange.is_some();
            })+
            false
        }
    };
}
for_each_fmu!(model_exchange);

/// `FooBar` as `foo_bar` (with `separator` '_') or `foo-bar` ('-').
pub fn split_words(model_identifier: &str, separator: char) -> String {
    let mut out = String::new();
    for (i, ch) in model_identifier.chars().enumerate() {
        if ch.is_uppercase() && i > 0 {
            out.push(separator);
        }
        out.extend(ch.to_lowercase());
    }
    out
}

/// The cargo package of an FMU's cdylib: `fmu-foo-bar` for `FooBar`.
pub fn package_of(model_identifier: &str) -> String {
    format!("fmu-{}", split_words(model_identifier, '-'))
}

/// The folder of an FMU's cdylib crate: `fmus/foo_bar` for `FooBar`.
pub fn crate_dir_of(model_identifier: &str) -> String {
    format!("fmus/{}", split_words(model_identifier, '_'))
}

/// The cargo package of an FMU's FMI 3.0 cdylib: `fmu3-foo-bar`.
pub fn package3_of(model_identifier: &str) -> String {
    format!("fmu3-{}", split_words(model_identifier, '-'))
}

/// The folder of an FMU's FMI 3.0 cdylib crate: `fmus3/foo_bar`.
pub fn crate_dir3_of(model_identifier: &str) -> String {
    format!("fmus3/{}", split_words(model_identifier, '_'))
}

/// The library name of an FMU's FMI 3.0 cdylib, `FooBar_fmi3` (a
/// workspace cannot hold two libraries named `FooBar`); the packager names
/// it `FooBar` in the archive, as FMI 3.0 requires (2_5).
pub fn library3_of(model_identifier: &str) -> String {
    format!("{model_identifier}_fmi3")
}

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
    ModelError::on(e.name.to_string(), e.violation.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use afsmc_fmi2::shared::check_set_rules;
    use afsmc_fmi2::FmuModel;

    macro_rules! tables {
        ($($fmu:ident),+) => { [$((stringify!($fmu), $fmu::table())),+] };
    }

    #[test]
    fn set_rules_agree_with_every_table() {
        for (name, table) in for_each_fmu!(tables) {
            if let Err(e) = check_set_rules(&table) {
                panic!("{name}: {e}");
            }
        }
    }

    #[test]
    fn names_follow_the_conventions() {
        assert_eq!(NAMES[0], "ArmPlant");
        assert_eq!(
            package_of("TorqueAfsmcController"),
            "fmu-torque-afsmc-controller"
        );
        assert_eq!(crate_dir_of("AfsmcController"), "fmus/afsmc_controller");
        assert_eq!(package3_of("ArmPlant"), "fmu3-arm-plant");
        assert_eq!(crate_dir3_of("ArmPlant"), "fmus3/arm_plant");
    }
}
