//! What the three variable tables share: the shapes of their variables
//! (vectors of three, parameters >= 0 or > 0, integer codes), the model info, and
//! the variables both controllers declare alike (the reference selection,
//! the trajectories' parameters, the external reference inputs, the nominal
//! links), and the list of knowns their initial outputs depend on.

use super::arm_plant::default_q0;
use crate::Vec3Values;
use afsmc_fmi2::units::*;
use afsmc_fmi2::variables::Causality;
use afsmc_fmi2::{indexed, ModelError, ModelInfo, Table, Values, Variable};
use afsmc_model::control::{PathParams, QuinticParams, ReferenceKind, ReferenceParams};
use afsmc_model::physics::{ArmParams, Geometry};
use nalgebra::Vector3;

/// Number of Real reference parameters starting at the `base` value reference.
pub const REFERENCE_REALS: usize = 15;

/// `path_centre[3]`, `path_amplitude[3]`, `path_period`, `p2p_start[3]`,
/// `p2p_end[3]`, `p2p_t0`, `p2p_duration`, from `base`.
pub fn push_reference_reals(t: &mut Table, base: usize) {
    let p = PathParams::default();
    let q = QuinticParams::default();
    real3(
        t,
        base,
        "path_centre",
        "Centre of the closed reference path, axis",
        |v, i| v.unit(&METRE).parameter(p.centre[i]),
    );
    real3(
        t,
        base + 3,
        "path_amplitude",
        "Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis",
        |v, i| v.unit(&METRE).parameter(p.amplitude[i]),
    );
    positive(
        t,
        base + 6,
        "path_period",
        "Period 2 pi / w of the reference path",
        &SECOND,
        p.period,
    );
    real3(
        t,
        base + 7,
        "p2p_start",
        "Start of the quintic point-to-point move, axis",
        |v, i| v.unit(&METRE).parameter(q.start[i]),
    );
    real3(
        t,
        base + 10,
        "p2p_end",
        "End of the quintic point-to-point move, axis",
        |v, i| v.unit(&METRE).parameter(q.end[i]),
    );
    t.push_at(
        base + 13,
        Variable::real("p2p_t0", "Start time of the quintic move")
            .unit(&SECOND)
            .parameter(q.t0),
    );
    positive(
        t,
        base + 14,
        "p2p_duration",
        "Duration of the quintic move",
        &SECOND,
        q.duration,
    );
}

/// `v` bounded below by 0: inclusive (`min`), or exclusive (`above`) for a
/// quantity the model divides by or needs strictly positive.
fn from_zero(v: Variable, strict: bool) -> Variable {
    if strict {
        v.above(0.0)
    } else {
        v.min(0.0)
    }
}

fn scalar(
    t: &mut Table,
    vr: usize,
    name: &str,
    desc: &str,
    unit: &'static Unit,
    start: f64,
    strict: bool,
) {
    t.push_at(
        vr,
        from_zero(Variable::real(name, desc).unit(unit), strict).parameter(start),
    );
}

fn triple(
    t: &mut Table,
    vr: usize,
    base: &str,
    desc: &str,
    unit: &'static Unit,
    start: &Vector3<f64>,
    strict: bool,
) {
    real3(t, vr, base, desc, |v, i| {
        from_zero(v.unit(unit), strict).parameter(start[i])
    });
}

/// A Real parameter `name` >= 0 in `unit` at `vr`: the shape of most
/// parameters of the three tables.
pub fn nonnegative(
    t: &mut Table,
    vr: usize,
    name: &str,
    desc: &str,
    unit: &'static Unit,
    start: f64,
) {
    scalar(t, vr, name, desc, unit, start, false);
}

/// Three of them, `base[1..3]` at `vr`, described as `desc i`.
pub fn nonnegative3(
    t: &mut Table,
    vr: usize,
    base: &str,
    desc: &str,
    unit: &'static Unit,
    start: &Vector3<f64>,
) {
    triple(t, vr, base, desc, unit, start, false);
}

/// A Real parameter `name` > 0 (an exclusive min, `Variable::above`).
pub fn positive(t: &mut Table, vr: usize, name: &str, desc: &str, unit: &'static Unit, start: f64) {
    scalar(t, vr, name, desc, unit, start, true);
}

/// Three of them, `base[1..3]` at `vr`, each > 0.
pub fn positive3(
    t: &mut Table,
    vr: usize,
    base: &str,
    desc: &str,
    unit: &'static Unit,
    start: &Vector3<f64>,
) {
    triple(t, vr, base, desc, unit, start, true);
}

/// An Integer parameter (a code or a count) in `[lo, hi]`.
pub fn integer(t: &mut Table, vr: usize, name: &str, desc: &str, lo: f64, hi: f64, start: f64) {
    t.push_at(
        vr,
        Variable::integer(name, desc)
            .min(lo)
            .max(hi)
            .parameter(start),
    );
}

/// The ModelInfo fields the three FMUs share (author, version, default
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
    }
}

/// X of the plant's default initial configuration: the start value of the
/// controllers' position inputs.
pub fn default_x0() -> Vector3<f64> {
    let arm = ArmParams::paper_default();
    Geometry {
        d1: arm.links.d1,
        a2: arm.links.a2,
        a3: arm.links.a3,
    }
    .forward(&default_q0())
}

/// The external reference inputs of both controllers (reference = 3):
/// `Xd_in[3]` at `vr`, `Xd_dot_in[3]` at `vr + 3`, at rest at `default_x0`.
pub fn push_reference_inputs(t: &mut Table, vr: usize) {
    let x0 = default_x0();
    real3(
        t,
        vr,
        "Xd_in",
        "External reference position (reference = 3), axis",
        |v, i| v.unit(&METRE).input(x0[i]),
    );
    real3(
        t,
        vr + 3,
        "Xd_dot_in",
        "External reference velocity (reference = 3), axis",
        |v, _| v.unit(&METRE_PER_SECOND).input(0.0),
    );
}

/// The Xd output both controllers publish.
pub fn push_reference_output(t: &mut Table, vr: usize) {
    let none: [&str; 0] = [];
    real3(t, vr, "Xd", "Reference position at t, axis", |v, _| {
        v.unit(&METRE).output(none)
    });
}

/// d1_hat, a2_hat, a3_hat at `vr..vr + 3`: the nominal link geometry both
/// controllers use for their kinematics.
pub fn push_nominal_links(t: &mut Table, vr: usize, d1: f64, a2: f64, a3: f64) {
    positive(t, vr, "d1_hat", "Nominal link 1 offset", &METRE, d1);
    positive(t, vr + 1, "a2_hat", "Nominal link 2 length", &METRE, a2);
    positive(t, vr + 2, "a3_hat", "Nominal link 3 length", &METRE, a3);
}

/// The two Integers both controllers end their tables with: `anti_windup`
/// at `vr`, `reference` at `vr + 1`.
pub fn push_common_integers(t: &mut Table, vr: usize, anti_windup: bool) {
    t.push_at(vr, anti_windup_integer(anti_windup));
    t.push_at(vr + 1, reference_integer());
}

/// Pushes the three Real variables `base[1..3]` at `vr`, described as
/// `desc i`, each finished by `make` (unit, causality, start).
pub fn real3(
    t: &mut Table,
    vr: usize,
    base: &str,
    desc: &str,
    make: impl Fn(Variable, usize) -> Variable,
) {
    t.push3(vr, |i| {
        make(
            Variable::real(indexed(base, i), format!("{desc} {}", i + 1)),
            i,
        )
    });
}

/// The `anti_windup` switch both controllers share.
pub fn anti_windup_integer(default: bool) -> Variable {
    Variable::integer(
        "anti_windup",
        "1 = freeze the integrators while the command saturates, 0 = never",
    )
    .min(0.0)
    .max(1.0)
    .parameter(if default { 1.0 } else { 0.0 })
}

/// The `reference` Integer parameter.
pub fn reference_integer() -> Variable {
    Variable::integer(
        "reference",
        "Reference source: 1 = closed path (path_*), 2 = quintic point-to-point move (p2p_*), 3 = external (Xd_in inputs)",
    )
    .min(1.0)
    .max(3.0)
    .parameter(1.0)
}

pub fn reference_from(
    v: &Values,
    base: usize,
    kind_vr: usize,
) -> Result<ReferenceParams, ModelError> {
    let kind = ReferenceKind::from_code(v.int[kind_vr])
        .ok_or_else(|| ModelError::on("reference", "unknown code"))?;
    Ok(ReferenceParams {
        kind,
        path: PathParams {
            centre: v.vec3(base),
            amplitude: v.vec3(base + 3),
            period: v.real[base + 6],
        },
        quintic: QuinticParams {
            start: v.vec3(base + 7),
            end: v.vec3(base + 10),
            t0: v.real[base + 13],
            duration: v.real[base + 14],
        },
    })
}

/// Names of every input and every parameter declared so far: what a
/// controller's initial outputs depend on (the command in Initialization
/// Mode is computed from the initial inputs and all parameters).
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
