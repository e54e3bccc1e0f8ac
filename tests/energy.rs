//! Energy balance of the voltage-mode plant with Km = Kb: along a simulated
//! run, the electrical energy delivered equals the change of stored energy
//! (link kinetic and potential, rotor kinetic, magnetic) plus what R, Bm and
//! friction dissipated. Checks `Plant::stored_energy` and
//! `Plant::power_flows` against the model the integrator advances
//! (`Plant::derivative`): the four power integrals are integrated as extra
//! states alongside the plant, at tight tolerance, so the residual is
//! integration error only.

use afsmc::physics::integrator::{advance, IntegratorSettings, Method};
use afsmc::physics::plant::StateVector;
use afsmc::physics::{
    DisturbanceProfile, JointState, Plant, PlantConfig, PlantInputs, PlantSnapshot,
};
use nalgebra::{SVector, Vector3};
use std::cell::RefCell;

type Augmented = SVector<f64, 13>;

/// A voltage profile that saturates joint 1 (45 V peak against 40 V), steps
/// joint 3, and adds an external voltage disturbance on joint 2.
fn inputs_at(t: f64) -> PlantInputs {
    use std::f64::consts::PI;
    PlantInputs {
        u: Vector3::new(
            45.0 * (2.0 * PI * 1.3 * t).sin(),
            5.0 + 15.0 * (2.0 * PI * 0.7 * t).cos(),
            if t < 0.5 { 8.0 } else { -10.0 },
        ),
        d_u: Vector3::new(0.0, -3.0, 0.0),
        ..Default::default()
    }
}

struct Balance {
    stored_change: f64,
    electrical_in: f64,
    dissipated: f64,
    total_flow: f64,
}

fn run(config: PlantConfig, duration: f64) -> Balance {
    let mut plant = Plant::new(config).unwrap();
    let probe = RefCell::new(plant.clone());
    let tight = IntegratorSettings {
        method: Method::Dopri45 {
            rtol: 1e-12,
            atol: 1e-12,
        },
        h_max: 1e-3,
        max_steps: 100_000,
    };
    let e0 = plant.stored_energy();
    let mut z = Augmented::zeros();
    z.fixed_rows_mut::<9>(0)
        .copy_from(&plant.state().to_vector());
    let mut h_next = 0.0;
    let h = 1e-3;
    let steps = (duration / h).round() as usize;
    for k in 0..steps {
        let t0 = k as f64 * h;
        let inputs = inputs_at(t0);
        let rhs = |t: f64, x: &Augmented| {
            let s: StateVector = x.fixed_rows::<9>(0).into();
            let mut p = probe.borrow_mut();
            p.restore(&PlantSnapshot {
                time: t,
                state: JointState::from_vector(&s),
                drive_integral: Default::default(),
                h_next: 0.0,
            });
            let f = p.power_flows(&inputs);
            let mut dx = Augmented::zeros();
            dx.fixed_rows_mut::<9>(0)
                .copy_from(&p.derivative(t, &s, &inputs));
            dx[9] = f.electrical_in;
            dx[10] = f.resistive;
            dx[11] = f.rotor_damping;
            dx[12] = f.friction;
            dx
        };
        advance(&tight, rhs, t0, h, &mut z, &mut h_next).unwrap();
    }
    let s: StateVector = z.fixed_rows::<9>(0).into();
    plant.restore(&PlantSnapshot {
        time: duration,
        state: JointState::from_vector(&s),
        drive_integral: Default::default(),
        h_next: 0.0,
    });
    let stored_change = plant.stored_energy() - e0;
    Balance {
        stored_change,
        electrical_in: z[9],
        dissipated: z[10] + z[11] + z[12],
        total_flow: z[9].abs() + z[10] + z[11] + z[12],
    }
}

fn config(km_over_kb: f64) -> PlantConfig {
    let mut c = PlantConfig {
        disturbance: DisturbanceProfile::Sinusoid,
        initial: JointState {
            q: Vector3::new(0.2, 0.5, -1.4),
            qd: Vector3::new(0.3, -0.4, 0.6),
            i: Vector3::new(1.0, -2.0, 0.5),
        },
        ..Default::default()
    };
    c.arm.motors.km = c.arm.motors.kb * km_over_kb;
    c
}

#[test]
fn electrical_energy_in_equals_stored_change_plus_dissipation() {
    let b = run(config(1.0), 2.0);
    let residual = b.electrical_in - b.stored_change - b.dissipated;
    eprintln!(
        "energy over 2 s: in {:.6} J, stored change {:.6} J, dissipated {:.6} J, residual {:.3e} J",
        b.electrical_in, b.stored_change, b.dissipated, residual
    );
    // The run must move energy around, or the check proves nothing.
    assert!(b.electrical_in.abs() > 10.0 && b.dissipated > 10.0);
    // Integration at rtol = atol = 1e-12 leaves ~1e-10 relative.
    assert!(
        residual.abs() <= 1e-8 * b.total_flow,
        "residual {residual:e} J of {} J flow",
        b.total_flow
    );
}

#[test]
fn balance_detects_km_different_from_kb() {
    // With Km != Kb the motor is not lossless between the electrical and
    // mechanical ports, so the same bookkeeping must fail by far.
    let b = run(config(1.05), 2.0);
    let residual = b.electrical_in - b.stored_change - b.dissipated;
    assert!(
        residual.abs() > 1e-3 * b.total_flow,
        "residual {residual:e} J"
    );
}
