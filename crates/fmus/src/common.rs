//! What the variable tables share: the model info, the rows the
//! controllers declare alike (the external reference inputs, the Xd
//! output, the `anti_windup` and `reference` switches) and the two blocks
//! declared once for every controller, the reference trajectory
//! ([`ReferenceTrajectory`]) and the nominal geometry ([`NominalGeometry`]),
//! each used for its rows in the table and for reading them back.

use crate::Vec3Values;
use afsmc_fmi2::declare::{var, Decl, Handle, Int, Real3, Shape};
use afsmc_fmi2::units::*;
use afsmc_fmi2::variables::{Causality, Kind};
use afsmc_fmi2::{ModelError, ModelInfo, Table, Values};
use afsmc_model::control::{PathParams, QuinticParams, ReferenceKind, ReferenceParams};
use afsmc_model::physics::{default_x0, Geometry};

/// The ModelInfo fields the FMUs share (author, version, default
/// experiment: 10 s at a 1 ms communication step).
pub fn model_info(
    name: &'static str,
    description: &'static str,
    documentation: &'static str,
) -> ModelInfo {
    ModelInfo {
        model_identifier: name,
        model_name: name,
        description,
        author: "afsmc project",
        version: env!("CARGO_PKG_VERSION"),
        default_experiment: (0.0, 10.0, 1e-3),
        documentation,
        model_exchange: None,
    }
}

/// The rows of the reference trajectory's parameters, declared once.
pub mod trajectory {
    use afsmc_fmi2::declare::{var, Real, Real3};
    use afsmc_fmi2::units::*;
    use afsmc_model::control::{PathParams, QuinticParams};

    afsmc_fmi2::variables! {
        pub fn variables() {
            let path = PathParams::default();
            let quintic = QuinticParams::default();
        }
        PATH_CENTRE: Real3 = var("path_centre", "Centre of the closed reference path, axis")
            .unit(&METRE).parameter(path.centre);
        PATH_AMPLITUDE: Real3 = var("path_amplitude",
            "Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis")
            .unit(&METRE).parameter(path.amplitude);
        PATH_PERIOD: Real = var("path_period", "Period 2 pi / w of the reference path")
            .unit(&SECOND).above(0.0).parameter(path.period);
        P2P_START: Real3 = var("p2p_start", "Start of the quintic point-to-point move, axis")
            .unit(&METRE).parameter(quintic.start);
        P2P_END: Real3 = var("p2p_end", "End of the quintic point-to-point move, axis")
            .unit(&METRE).parameter(quintic.end);
        P2P_T0: Real = var("p2p_t0", "Start time of the quintic move")
            .unit(&SECOND).parameter(quintic.t0);
        P2P_DURATION: Real = var("p2p_duration", "Duration of the quintic move")
            .unit(&SECOND).above(0.0).parameter(quintic.duration);
    }
}

/// The reference trajectory's parameters (`path_*`, `p2p_*`): a block of
/// [`trajectory`]'s rows.
pub enum ReferenceTrajectory {}

impl Shape for ReferenceTrajectory {
    const KIND: Kind = Kind::Real;
    const LEN: usize = trajectory::REAL_COUNT;
}

/// The reference trajectory's rows, for a controller's table.
pub fn reference_trajectory() -> Decl<ReferenceTrajectory> {
    Decl::of(trajectory::variables().variables)
}

/// The rows of the nominal link geometry of a controller's kinematics,
/// declared once.
pub mod nominal {
    use afsmc_fmi2::declare::{var, Real};
    use afsmc_fmi2::units::*;
    use afsmc_model::physics::ArmParams;

    afsmc_fmi2::variables! {
        pub fn variables() {
            let arm = ArmParams::paper_default().geometry();
        }
        D1_HAT: Real = var("d1_hat", "Nominal link 1 offset").unit(&METRE).above(0.0).parameter(arm.d1);
        A2_HAT: Real = var("a2_hat", "Nominal link 2 length").unit(&METRE).above(0.0).parameter(arm.a2);
        A3_HAT: Real = var("a3_hat", "Nominal link 3 length").unit(&METRE).above(0.0).parameter(arm.a3);
    }
}

/// `d1_hat`, `a2_hat`, `a3_hat`: a block of [`nominal`]'s rows, starting at
/// the default arm's geometry.
pub enum NominalGeometry {}

impl Shape for NominalGeometry {
    const KIND: Kind = Kind::Real;
    const LEN: usize = nominal::REAL_COUNT;
}

/// The nominal geometry's rows, for a controller's table.
pub fn nominal_geometry() -> Decl<NominalGeometry> {
    Decl::of(nominal::variables().variables)
}

/// The nominal geometry held in `v` at `at`.
pub fn geometry_from(v: &Values, at: Handle<NominalGeometry>) -> Geometry {
    Geometry {
        d1: v[at.field(nominal::D1_HAT)],
        a2: v[at.field(nominal::A2_HAT)],
        a3: v[at.field(nominal::A3_HAT)],
    }
}

/// The reference the parameters in `v` select: the trajectory block at
/// `at`, the source code at `kind`.
pub fn reference_from(
    v: &Values,
    at: Handle<ReferenceTrajectory>,
    kind: Handle<Int>,
) -> Result<ReferenceParams, ModelError> {
    use trajectory::*;
    let kind = ReferenceKind::from_code(v[kind])
        .ok_or_else(|| ModelError::on("reference", "unknown code"))?;
    Ok(ReferenceParams {
        kind,
        path: PathParams {
            centre: v.vec3(at.field(PATH_CENTRE)),
            amplitude: v.vec3(at.field(PATH_AMPLITUDE)),
            period: v[at.field(PATH_PERIOD)],
        },
        quintic: QuinticParams {
            start: v.vec3(at.field(P2P_START)),
            end: v.vec3(at.field(P2P_END)),
            t0: v[at.field(P2P_T0)],
            duration: v[at.field(P2P_DURATION)],
        },
    })
}

/// `Xd_in[1..3]`: the external reference position (reference = 3), at rest
/// at the plant's default initial position.
pub fn reference_position_input() -> Decl<Real3> {
    var("Xd_in", "External reference position (reference = 3), axis")
        .unit(&METRE)
        .input(default_x0())
}

/// `Xd_dot_in[1..3]`: the external reference velocity.
pub fn reference_velocity_input() -> Decl<Real3> {
    var(
        "Xd_dot_in",
        "External reference velocity (reference = 3), axis",
    )
    .unit(&METRE_PER_SECOND)
    .input([0.0; 3])
}

/// `Xd_ddot_in[1..3]`: the external reference acceleration (the torque
/// controllers' feed-forward).
pub fn reference_acceleration_input() -> Decl<Real3> {
    var(
        "Xd_ddot_in",
        "External reference acceleration (reference = 3), axis",
    )
    .unit(&METRE_PER_SECOND2)
    .input([0.0; 3])
}

/// `Xd[1..3]`: the reference position every controller publishes.
pub fn reference_output() -> Decl<Real3> {
    var("Xd", "Reference position at t, axis")
        .unit(&METRE)
        .output()
}

/// The `anti_windup` switch of the controllers.
pub fn anti_windup(default: bool) -> Decl<Int> {
    var(
        "anti_windup",
        "1 = freeze the integrators while the command saturates, 0 = never",
    )
    .min(0.0)
    .max(1.0)
    .parameter(i32::from(default))
}

/// The `reference` source code of the controllers.
pub fn reference_selection() -> Decl<Int> {
    var(
        "reference",
        "Reference source: 1 = closed path (path_*), 2 = quintic point-to-point move (p2p_*), 3 = external (Xd_in inputs)",
    )
    .min(1.0)
    .max(3.0)
    .parameter(1)
}

/// Names of every input and every parameter of `t`: what a controller's
/// initial outputs depend on (the command in Initialization Mode is
/// computed from the initial inputs and all parameters).
pub fn knowns(t: &Table) -> Vec<String> {
    t.variables
        .iter()
        .filter(|v| matches!(v.causality, Causality::Input | Causality::Parameter))
        .map(|v| v.name.clone())
        .collect()
}

/// Sets the InitialUnknowns dependencies of every output to `deps`.
pub fn set_output_dependencies(t: &mut Table, deps: &[String]) {
    for v in t
        .variables
        .iter_mut()
        .filter(|v| v.causality == Causality::Output)
    {
        v.initial_dependencies = Some(deps.to_vec());
    }
}
