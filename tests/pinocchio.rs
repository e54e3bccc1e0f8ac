//! The closed-form rigid-body terms and kinematics of `afsmc::physics`
//! against Pinocchio (the reference implementation of rigid-body dynamics):
//! D (crba), C (computeCoriolisMatrix), G (computeGeneralizedGravity),
//! inverse dynamics (rnea), end-effector position, translational Jacobian
//! and end-effector acceleration `J qdd + Jdot qd` (checks `jacobian_dot`),
//! on random states and several link parameter sets.
//!
//! Tolerance: |ours - pinocchio| <= 1e-12 * max(1, max |pinocchio entry|)
//! per quantity. Both sides evaluate the same smooth expressions in double
//! precision (different algorithms: closed form against recursive spatial
//! algebra), so they may differ by rounding only, a few tens of ulps of the
//! largest term (about 1e-14 measured); JSON carries floats exactly
//! (shortest round-trip forms on both sides). Any modelling error (a wrong
//! inertia axis, centre-of-mass offset or Coriolis factorisation) shows as
//! an error of order of the term itself, many orders above this bound.

mod common;

use afsmc::physics::{ArmParams, Geometry, LinkParams};
use common::{links_json, mat3, run_python, vec3, Lcg};
use nalgebra::{Matrix3, Vector3};
use serde_json::json;

const STATES_PER_SET: usize = 60;
const TOL: f64 = 1e-12;

struct State {
    q: Vector3<f64>,
    qd: Vector3<f64>,
    qdd: Vector3<f64>,
}

fn parameter_sets() -> Vec<(LinkParams, f64)> {
    let mut rng = Lcg(20250601);
    let mut sets = vec![(ArmParams::paper_default().links, 9.81)];
    for _ in 0..4 {
        sets.push((common::random_links(&mut rng), 9.81));
    }
    // Another gravity, so that g is not silently fixed somewhere.
    sets.push((common::random_links(&mut rng), 3.7));
    for (l, _) in &sets[1..] {
        let mut p = ArmParams::paper_default();
        p.links = l.clone();
        p.validate().expect("random link set must be valid");
        // The random sets must exercise lc != a/2 and unequal links.
        assert!((l.lc[1] - l.a2 / 2.0).abs() > 1e-3 || (l.lc[2] - l.a3 / 2.0).abs() > 1e-3);
    }
    sets
}

/// Row-major entries of a 3x3 matrix.
fn flat(m: &Matrix3<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

fn request(sets: &[(LinkParams, f64)], all_states: &[Vec<State>]) -> serde_json::Value {
    json!({
        "cases": sets.iter().zip(all_states).map(|((l, g), st)| json!({
            "links": links_json(l),
            "g": g,
            "states": st.iter().map(|s| json!({
                "q": s.q.as_slice(), "qd": s.qd.as_slice(), "qdd": s.qdd.as_slice()
            })).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}

fn states(rng: &mut Lcg) -> Vec<State> {
    let pi = std::f64::consts::PI;
    (0..STATES_PER_SET)
        .map(|_| State {
            q: rng.vec3(-pi, pi),
            qd: rng.vec3(-3.0, 3.0),
            qdd: rng.vec3(-10.0, 10.0),
        })
        .collect()
}

/// The largest error and the bound's scale, max(1, max |pinocchio entry|):
/// the comparison passes when error <= TOL * scale.
fn error_and_scale(ours: &[f64], theirs: &[f64]) -> (f64, f64) {
    let scale = theirs.iter().fold(1.0f64, |a, b| a.max(b.abs()));
    let err = ours
        .iter()
        .zip(theirs)
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    (err, scale)
}

fn check(name: &str, set: usize, k: usize, ours: &[f64], theirs: &[f64], worst: &mut f64) {
    let (err, scale) = error_and_scale(ours, theirs);
    *worst = worst.max(err / scale);
    assert!(
        err <= TOL * scale,
        "{name}: set {set}, state {k}: error {err:e} > {TOL:e} * {scale}\n ours   {ours:?}\n pinocchio {theirs:?}"
    );
}

#[test]
fn rigid_body_terms_and_kinematics_match_pinocchio() {
    let sets = parameter_sets();
    let mut rng = Lcg(7);
    let all_states: Vec<Vec<State>> = sets.iter().map(|_| states(&mut rng)).collect();
    let answer = run_python("pin_reference.py", "dynamics", &request(&sets, &all_states));
    let mut worst = [0.0f64; 7];
    for (set, ((links, g), st)) in sets.iter().zip(&all_states).enumerate() {
        let geo = Geometry {
            d1: links.d1,
            a2: links.a2,
            a3: links.a3,
        };
        for (k, s) in st.iter().enumerate() {
            let r = &answer["cases"][set][k];
            let t = links.rigid_body_terms(&s.q, &s.qd, *g);
            check(
                "D",
                set,
                k,
                &flat(&t.mass),
                &flat(&mat3(&r["M"])),
                &mut worst[0],
            );
            check(
                "C",
                set,
                k,
                &flat(&t.coriolis),
                &flat(&mat3(&r["C"])),
                &mut worst[1],
            );
            check(
                "G",
                set,
                k,
                t.gravity.as_slice(),
                vec3(&r["G"]).as_slice(),
                &mut worst[2],
            );
            let tau = links.inverse_dynamics(&s.q, &s.qd, &s.qdd, *g);
            check(
                "tau",
                set,
                k,
                tau.as_slice(),
                vec3(&r["tau"]).as_slice(),
                &mut worst[3],
            );
            let x = geo.forward(&s.q);
            check(
                "FK",
                set,
                k,
                x.as_slice(),
                vec3(&r["x"]).as_slice(),
                &mut worst[4],
            );
            let j = geo.jacobian(&s.q);
            check("J", set, k, &flat(&j), &flat(&mat3(&r["J"])), &mut worst[5]);
            let xdd = j * s.qdd + geo.jacobian_dot(&s.q, &s.qd) * s.qd;
            check(
                "J qdd + Jdot qd",
                set,
                k,
                xdd.as_slice(),
                vec3(&r["xdd"]).as_slice(),
                &mut worst[6],
            );
        }
    }
    eprintln!(
        "pinocchio {}: worst relative errors D {:.1e} C {:.1e} G {:.1e} tau {:.1e} FK {:.1e} J {:.1e} Xdd {:.1e}",
        answer["pinocchio"], worst[0], worst[1], worst[2], worst[3], worst[4], worst[5], worst[6]
    );
}

/// The comparison must be able to fail (docs/physics.md section 4): one
/// entry of our Coriolis matrix changed by 1e-6 of itself is outside the
/// bound, for every entry on every state where the entry is not small
/// against the matrix (|c_ij| >= 1e-3 of the bound's scale; an entry that
/// is zero, such as c_33 with D_33 constant, has no relative change).
#[test]
fn pinocchio_comparison_detects_a_1e_6_change_of_one_coriolis_term() {
    let sets = parameter_sets();
    let mut rng = Lcg(7);
    let all_states: Vec<Vec<State>> = sets.iter().map(|_| states(&mut rng)).collect();
    let answer = run_python(
        "pin_reference.py",
        "coriolis_changed",
        &request(&sets, &all_states),
    );
    let (mut tried, mut missed) = (0, Vec::new());
    for (set, ((links, g), st)) in sets.iter().zip(&all_states).enumerate() {
        for (k, s) in st.iter().enumerate() {
            let theirs = flat(&mat3(&answer["cases"][set][k]["C"]));
            let ours = flat(&links.rigid_body_terms(&s.q, &s.qd, *g).coriolis);
            let (err, scale) = error_and_scale(&ours, &theirs);
            assert!(
                err <= TOL * scale,
                "set {set}, state {k}: unchanged C fails"
            );
            for e in 0..9 {
                if ours[e].abs() < 1e-3 * scale {
                    continue;
                }
                let mut changed = ours.clone();
                changed[e] *= 1.0 + 1e-6;
                let (err, scale) = error_and_scale(&changed, &theirs);
                tried += 1;
                if err <= TOL * scale {
                    missed.push(format!("set {set}, state {k}, entry {e}: {err:e}"));
                }
            }
        }
    }
    eprintln!(
        "1e-6 relative change of one Coriolis entry: {tried} tried, {} missed",
        missed.len()
    );
    assert!(
        tried >= 6 * STATES_PER_SET,
        "only {tried} entries large enough"
    );
    assert!(missed.is_empty(), "{missed:#?}");
}
