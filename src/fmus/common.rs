//! Variables both controllers share: the reference selection and the
//! trajectories' parameters, and the list of knowns their initial outputs
//! depend on.

use crate::control::{PathParams, QuinticParams, ReferenceKind, ReferenceParams};
use crate::fmi::units::*;
use crate::fmi::variables::Causality;
use crate::fmi::{indexed, ModelError, Table, Values, Variable};

/// Number of Real reference parameters starting at the `base` value reference.
pub const REFERENCE_REALS: usize = 15;

/// path_centre[3], path_amplitude[3], path_period, p2p_start[3],
/// p2p_end[3], p2p_t0, p2p_duration, from `base`.
pub fn push_reference_reals(t: &mut Table, base: usize) {
    let p = PathParams::default();
    let q = QuinticParams::default();
    t.push3(base, |i| {
        Variable::real(
            indexed("path_centre", i),
            format!("Centre of the closed reference path, axis {}", i + 1),
        )
        .unit(&METRE)
        .parameter(p.centre[i])
    });
    t.push3(base + 3, |i| {
        Variable::real(
            indexed("path_amplitude", i),
            format!(
                "Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis {}",
                i + 1
            ),
        )
        .unit(&METRE)
        .parameter(p.amplitude[i])
    });
    t.push_at(
        base + 6,
        Variable::real("path_period", "Period 2 pi / w of the reference path")
            .unit(&SECOND)
            .min(0.0)
            .parameter(p.period),
    );
    t.push3(base + 7, |i| {
        Variable::real(
            indexed("p2p_start", i),
            format!("Start of the quintic point-to-point move, axis {}", i + 1),
        )
        .unit(&METRE)
        .parameter(q.start[i])
    });
    t.push3(base + 10, |i| {
        Variable::real(
            indexed("p2p_end", i),
            format!("End of the quintic point-to-point move, axis {}", i + 1),
        )
        .unit(&METRE)
        .parameter(q.end[i])
    });
    t.push_at(
        base + 13,
        Variable::real("p2p_t0", "Start time of the quintic move")
            .unit(&SECOND)
            .parameter(q.t0),
    );
    t.push_at(
        base + 14,
        Variable::real("p2p_duration", "Duration of the quintic move")
            .unit(&SECOND)
            .min(0.0)
            .parameter(q.duration),
    );
}

/// The `reference` Integer parameter.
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
