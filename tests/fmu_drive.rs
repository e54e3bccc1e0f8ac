//! The drive modes of the packaged ArmPlant (actuation 3 and 4) through the
//! C ABI: the terminal voltage `u_motor` respects the supply limit, and the
//! current loops' integrators are part of the FMU state.

mod fmu_common;

use fmu_common::*;

const H: f64 = 1e-3;

fn vrs(fmu: &Fmu, base: &str) -> Vec<u32> {
    (1..=3).map(|i| fmu.vr(&format!("{base}[{i}]"))).collect()
}

/// Equal bits, or the first difference (the outputs run q, qd, I, u_motor
/// per step).
fn same_bits(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    if let Some(k) = (0..a.len()).find(|&k| a[k].to_bits() != b[k].to_bits()) {
        panic!(
            "{what}: output {} of step {} differs: {} vs {}",
            k % 12,
            k / 12,
            a[k],
            b[k]
        );
    }
}

/// An instance in `actuation` with no built-in disturbance, initialized.
fn start(fmu: &Fmu, actuation: i32, name: &str) -> Slave {
    let mut s = fmu.instantiate(name);
    assert_eq!(s.setup_experiment(None, 0.0, None), St::Ok);
    assert_eq!(s.enter_init(), St::Ok, "{}", s.log_text());
    let ints = [fmu.vr("actuation"), fmu.vr("dist_profile")];
    assert_eq!(s.set_integer(&ints, &[actuation, 0]), St::Ok);
    assert_eq!(s.exit_init(), St::Ok, "{}", s.log_text());
    s
}

/// Commands far beyond the supply (alternating +-600 N m or +-90 V every
/// 50 ms) with an external voltage disturbance: in every mode that drives
/// the motors, `|u_motor - d_u| <= u_max` at every communication point,
/// and the limit is reached (so the check sees the saturation). In torque
/// mode `u_motor` is `R I + (Kb/r) qd` of the reported outputs.
#[test]
fn terminal_voltage_respects_the_supply_limit() {
    let fmu = Fmu::load("ArmPlant");
    let (u, tau, d_u, u_motor) = (
        vrs(&fmu, "u"),
        vrs(&fmu, "tau"),
        vrs(&fmu, "d_u"),
        vrs(&fmu, "u_motor"),
    );
    let (cur, qd) = (vrs(&fmu, "I"), vrs(&fmu, "qd"));
    let u_max = 40.0;
    let disturbance = [3.0, -2.5, 1.0];
    for actuation in [1, 2, 3, 4] {
        let mut s = start(&fmu, actuation, &format!("sat{actuation}"));
        assert_eq!(s.set_real(&d_u, &disturbance), St::Ok);
        let mut reached = 0.0f64;
        for k in 0..600 {
            let sign = if (k / 50) % 2 == 0 { 1.0 } else { -1.0 };
            assert_eq!(s.set_real(&u, &[90.0 * sign, -90.0 * sign, 90.0]), St::Ok);
            assert_eq!(
                s.set_real(&tau, &[600.0 * sign, -600.0 * sign, 600.0]),
                St::Ok
            );
            assert_eq!(s.do_step(k as f64 * H, H), St::Ok, "{}", s.log_text());
            let (st, v) = s.get_real(&u_motor);
            assert_eq!(st, St::Ok);
            if actuation == 2 {
                let (_, i) = s.get_real(&cur);
                let (_, w) = s.get_real(&qd);
                for j in 0..3 {
                    let want = 2.03 * i[j] + 0.35 / 0.05 * w[j];
                    assert!((v[j] - want).abs() <= 1e-12 * want.abs().max(1.0));
                }
                continue;
            }
            for j in 0..3 {
                let at_terminals = v[j] - disturbance[j];
                assert!(
                    at_terminals.abs() <= u_max * (1.0 + 1e-15),
                    "actuation {actuation}, step {k}, motor {}: {at_terminals}",
                    j + 1
                );
                reached = reached.max(at_terminals.abs());
            }
        }
        if actuation != 2 {
            assert!(
                reached >= u_max * (1.0 - 1e-12),
                "actuation {actuation}: {reached}"
            );
        }
    }
}

/// In actuation 3 the FMU state holds the current loops' integrators: a
/// run restored from a state saved mid-way (and from its serialized bytes)
/// continues with the same bits as the original (without the integrators
/// in the state it would continue from their later values).
#[test]
fn current_drive_state_round_trips_bit_identically() {
    let fmu = Fmu::load("ArmPlant");
    let tau = vrs(&fmu, "tau");
    let outputs: Vec<u32> = ["q", "qd", "I", "u_motor"]
        .iter()
        .flat_map(|b| vrs(&fmu, b))
        .collect();
    let mut s = start(&fmu, 3, "state3");
    let command = |k: usize| {
        let p = k as f64 * 0.02;
        [150.0 * p.sin(), 60.0 + 90.0 * p.cos(), -20.0]
    };
    let run = |s: &mut Slave, from: usize, to: usize| -> Vec<f64> {
        let mut out = Vec::new();
        for k in from..to {
            assert_eq!(s.set_real(&tau, &command(k)), St::Ok);
            assert_eq!(s.do_step(k as f64 * H, H), St::Ok, "{}", s.log_text());
            out.extend(s.get_real(&outputs).1);
        }
        out
    };
    run(&mut s, 0, 100);
    let (st, saved) = s.get_fmu_state();
    assert_eq!(st, St::Ok);
    let (st, bytes) = s.serialize(saved);
    assert_eq!(st, St::Ok);
    let first = run(&mut s, 100, 300);
    assert_eq!(s.set_fmu_state(saved), St::Ok);
    let again = run(&mut s, 100, 300);
    same_bits(&first, &again, "after fmi2SetFMUstate");
    let mut other = start(&fmu, 3, "state3b");
    let (st, restored) = other.deserialize(&bytes);
    assert_eq!(st, St::Ok, "{}", other.log_text());
    assert_eq!(other.set_fmu_state(restored), St::Ok);
    let third = run(&mut other, 100, 300);
    same_bits(
        &first,
        &third,
        "from the serialized state in another instance",
    );
    let (mut saved, mut restored) = (saved, restored);
    assert_eq!(s.free_fmu_state(&mut saved), St::Ok);
    assert_eq!(other.free_fmu_state(&mut restored), St::Ok);
}
