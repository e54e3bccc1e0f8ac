//! The plant as a continuous-time model, for FMI Model Exchange: the
//! importer's own solver integrates the states, so the plant gives the
//! right-hand side at any (t, x) with the inputs as they are, its
//! directional derivatives, the event indicators of its kinks and its time
//! events, instead of advancing itself over a communication step.
//!
//! The state vector is the same in every actuation with a continuous form:
//! `(q, qd, I, xi)`, 12 states. `xi` (the current loops' integrators) is a
//! state of actuation 3 only; actuation 1 and 4 keep its rows with a zero
//! derivative, so that an importer sees one fixed layout whatever the
//! `actuation` parameter. Torque mode has no continuous form (see
//! [`Plant::has_continuous_form`]).
//!
//! Nothing here changes [`Plant::step`]: the right-hand side is built from
//! the same private pieces (`derivative_from`, `drive_integral_rate`), so
//! its bits are those the communication-step integrators see.

use super::{
    join_drive_state, solve_mass, split_drive_state, Actuation, DriveStateVector, JointState,
    Plant, PlantInputs,
};
use crate::physics::actuator::DisturbanceProfile;
use crate::physics::params::FrictionModel;
use nalgebra::Vector3;

/// (q, qd, I, xi): the continuous states of the continuous-time form, in
/// every actuation (one layout, whatever the `actuation` parameter).
pub const CONTINUOUS_STATES: usize = 12;

/// Event indicators: 6 friction kinks (the saturated model's clamp at
/// `qd = +-v_eps`) + 6 voltage saturation margins (`v = +-u_max`).
pub const EVENT_INDICATORS: usize = 12;

/// The forward tangent of the continuous form at one point along one seed
/// ([`Plant::continuous_tangent`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangent {
    /// `dx/dt` ([`Plant::continuous_derivative`], the same bits).
    pub f: DriveStateVector,
    /// Its directional derivative along the seed.
    pub df: DriveStateVector,
    /// The terminal voltage after saturation and disturbance (the FMU's
    /// `u_motor`; [`Plant::applied_input`] at this state, the same bits).
    pub applied: Vector3<f64>,
    /// Its directional derivative along the seed.
    pub d_applied: Vector3<f64>,
}

/// The slot boundaries of [`DisturbanceProfile::SmoothPulses`] are `FIRST
/// + n` s.
const FIRST_SLOT: f64 = 2.5;

/// Beyond this time (2^51 s) the boundaries `2.5 + n` are no longer all
/// representable (an f64 there has a spacing of 0.5 or more), and
/// `next_time_event` reports none rather than a wrong one.
const LAST_SLOT_TIME: f64 = 2_251_799_813_685_248.0;

/// A time event closer than this (relative, at least 1e-12 s) after the
/// present time counts as the one just handled.
const TIME_EVENT_SLACK: f64 = 1e-12;

impl Plant {
    /// Whether the plant has a continuous-time form: every actuation but
    /// [`Actuation::Torque`] (the ideal drive's current is an algebraic
    /// function of the torque input, not a state, so it cannot be one of a
    /// fixed state vector). For torque mode the functions below still
    /// return finite values without panicking: the I and xi rows are zero,
    /// the voltage channel is the applied torque and its limit `tau_max`.
    pub fn has_continuous_form(&self) -> bool {
        self.config.actuation != Actuation::Torque
    }

    /// The 12 states (q, qd, I, xi) now. `xi` is the plant's drive
    /// integral: zero outside actuation 3 unless
    /// [`Plant::set_continuous_state`] stored something else there.
    pub fn continuous_state(&self) -> DriveStateVector {
        join_drive_state(&self.state.to_vector(), &self.drive_integral)
    }

    /// Sets the time and the 12 states (the importer's solver moved them).
    /// Clears the kept end-of-step accelerations (derived data of the old
    /// state) and keeps `h_next` (the adaptive step proposal is only a
    /// hint). In actuation 1 and 4 `xi` is stored as given: nothing there
    /// reads it, and storing it keeps the round trip through
    /// [`Plant::continuous_state`] exact.
    pub fn set_continuous_state(&mut self, t: f64, x: &DriveStateVector) {
        let (state, xi) = split_drive_state(x);
        self.time = t;
        self.state = state;
        self.drive_integral = xi;
        self.end_accel = None;
    }

    /// dx/dt at (t, x) with `inputs`: the rows of the communication-step
    /// right-hand side with the drive integral taken from x. Actuation 3
    /// is [`Plant::drive_derivative`] itself; in actuation 1 and 4 the
    /// first 9 rows are [`Plant::derivative`]'s (neither reads the drive
    /// integral) and the xi rows are exactly 0: xi is not a state of
    /// theirs (`drive_integral_rate` would give a nonzero anti-windup term
    /// in actuation 4, so it is not used there).
    pub fn continuous_derivative(
        &self,
        t: f64,
        x: &DriveStateVector,
        inputs: &PlantInputs,
    ) -> DriveStateVector {
        if self.config.actuation == Actuation::CurrentDrive {
            return self.drive_derivative(t, x, inputs);
        }
        let (s, xi) = split_drive_state(x);
        let arm = &self.config.arm;
        let terms = arm.links.equation_terms(&s.q, &s.qd, arm.g);
        let friction = arm.friction.torque(&s.qd);
        let dz = self.derivative_from(t, &s, &xi, inputs, &terms, &friction);
        join_drive_state(&dz, &Vector3::zeros())
    }

    /// The directional derivative (forward tangent) of the derivative and
    /// of the applied terminal voltage at (t, x, inputs): for a seed `(dx,
    /// dinputs)` returns `f` = [`Plant::continuous_derivative`], `df = (df
    /// / dx) dx + (df / dinputs) dinputs`, `applied` (what
    /// [`Plant::applied_input`] gives, the FMU output `u_motor`) and its
    /// tangent. Analytic, not finite differences: an importer's Jacobian
    /// of this stiff model (friction slope up to 2e4 1/s) needs more than
    /// the 7 or 8 digits a difference quotient keeps, and costs one
    /// evaluation per seed either way.
    ///
    /// At a kink (|qd| = v_eps with the saturated friction model, |v| =
    /// u_max for the voltage before saturation v) it takes the saturated
    /// side, slope 0: the side the right-hand side itself takes there
    /// (`torque_and_slope` and `clamp`). The time is not seeded: the
    /// built-in disturbance has no tangent here.
    pub fn continuous_tangent(
        &self,
        t: f64,
        x: &DriveStateVector,
        inputs: &PlantInputs,
        dx: &DriveStateVector,
        dinputs: &PlantInputs,
    ) -> Tangent {
        let (s, xi) = split_drive_state(x);
        let (ds, dxi) = split_drive_state(dx);
        let arm = &self.config.arm;
        let d = &self.derived;
        let actuation = self.config.actuation;
        let terms = arm.links.equation_terms(&s.q, &s.qd, arm.g);
        // Its torque has the bits of `torque` (the lanes' tanh is
        // tanh_via_exp's), so `f` has the bits of continuous_derivative.
        let (friction, slope) = arm.friction.torque_and_slope(&s.qd);
        let dz = self.derivative_from(t, &s, &xi, inputs, &terms, &friction);
        let applied = self.applied(t, &s, &xi, inputs);

        let (v, limit) = self.before_saturation(&s, &xi, inputs);
        let dv = match actuation {
            Actuation::Voltage => dinputs.u,
            Actuation::Torque => dinputs.tau,
            Actuation::CurrentDrive => {
                d.drive_kp
                    .component_mul(&(d.amp_per_torque.component_mul(&dinputs.tau) - ds.i))
                    + dxi
                    + d.emf_per_speed.component_mul(&ds.qd)
            }
            Actuation::VoltageDrive => {
                d.drive_volt_per_torque.component_mul(&dinputs.tau)
                    + d.emf_per_speed.component_mul(&ds.qd)
            }
        };
        // The clamp passes dv strictly inside its limits (a select, not a
        // product with 0 or 1, so that an infinite seed stays out of the
        // saturated rows).
        let passed = Vector3::from_fn(|i, _| if v[i].abs() < limit[i] { dv[i] } else { 0.0 });
        let d_disturbance = match actuation {
            Actuation::Torque => dinputs.d_tau,
            _ => dinputs.d_u,
        };
        let d_applied = passed + d_disturbance;

        // M dqdd = drhs - dM qdd, M = D + diag(reflected inertia).
        let drive = match actuation {
            Actuation::Torque => d_applied,
            _ => d.torque_per_amp.component_mul(&ds.i),
        };
        let (k22, k23, k33) = arm.links.gravity_gradient(&s.q, arm.g);
        let dgravity = Vector3::new(
            0.0,
            k22 * ds.q[1] + k23 * ds.q[2],
            k23 * ds.q[1] + k33 * ds.q[2],
        );
        let gradients = arm.links.coefficient_gradients(&s.q);
        let dcoriolis = gradients.coriolis_torque_tangent(&s.qd, &ds.q, &ds.qd);
        let qdd: Vector3<f64> = dz.fixed_rows::<3>(3).into_owned();
        let drhs = drive
            - dcoriolis
            - dgravity
            - (slope + d.reflected_damping).component_mul(&ds.qd)
            - gradients.mass_tangent(&ds.q) * qdd;
        let dqdd = solve_mass(&terms.mass, &d.reflected_inertia, &drhs);

        let di = match actuation {
            Actuation::Torque => Vector3::zeros(),
            _ => (d_applied
                - arm.motors.resistance.component_mul(&ds.i)
                - d.emf_per_speed.component_mul(&ds.qd))
            .component_mul(&d.inv_inductance),
        };
        let (f_xi, df_xi) = match actuation {
            Actuation::CurrentDrive => {
                // d(sat(v) - v) = -[|v| >= u_max] dv.
                let windup = dv - passed;
                (
                    self.drive_integral_rate(&s, &xi, &inputs.tau),
                    d.drive_ki
                        .component_mul(&(d.amp_per_torque.component_mul(&dinputs.tau) - ds.i))
                        - d.drive_wc.component_mul(&windup),
                )
            }
            _ => (Vector3::zeros(), Vector3::zeros()),
        };

        let mut df = DriveStateVector::zeros();
        df.fixed_rows_mut::<3>(0).copy_from(&ds.qd);
        df.fixed_rows_mut::<3>(3).copy_from(&dqdd);
        df.fixed_rows_mut::<3>(6).copy_from(&di);
        df.fixed_rows_mut::<3>(9).copy_from(&df_xi);
        Tangent {
            f: join_drive_state(&dz, &f_xi),
            df,
            applied,
            d_applied,
        }
    }

    /// The 12 event indicators at (t, x, inputs), each crossing zero where
    /// the right-hand side has a kink (its slope jumps, which a solver
    /// should not step across blindly). `[0..3] = qd_i / v_eps - 1` and
    /// `[3..6] = qd_i / v_eps + 1` for [`FrictionModel::Saturated`] (the
    /// clamp's kinks; the quotient is the friction's own, and `x - 1` is
    /// exact near 1, so the sign changes at the very bit where the clamp
    /// switches), 1.0 for [`FrictionModel::Tanh`] (smooth: never
    /// crosses). `[6..9] = u_max - v_i` and `[9..12] = u_max + v_i` with v
    /// the voltage before saturation: the input u in actuation 1, the
    /// drive's command in 3 and 4 (the saturation and, in 3, the
    /// anti-windup's kink). In torque mode the margins of the torque
    /// saturation, `tau_max -+ tau`. No indicator depends on the time (the
    /// disturbance's kinks are time events, [`Plant::next_time_event`]).
    pub fn event_indicators(
        &self,
        _t: f64,
        x: &DriveStateVector,
        inputs: &PlantInputs,
    ) -> [f64; EVENT_INDICATORS] {
        let (s, xi) = split_drive_state(x);
        let friction = &self.config.arm.friction;
        let mut z = [1.0; EVENT_INDICATORS];
        if friction.model == FrictionModel::Saturated {
            for i in 0..3 {
                let ratio = s.qd[i] / friction.v_eps;
                z[i] = ratio - 1.0;
                z[3 + i] = ratio + 1.0;
            }
        }
        let (v, limit) = self.before_saturation(&s, &xi, inputs);
        for i in 0..3 {
            z[6 + i] = limit[i] - v[i];
            z[9 + i] = limit[i] + v[i];
        }
        z
    }

    /// The next time event strictly after t, if any. For
    /// [`DisturbanceProfile::SmoothPulses`] the slot boundaries `2.5 + n`
    /// s (n = 0, 1, 2, ...): the raised-cosine pulses are C1 there, and
    /// their second derivative jumps by `2 pi^2` times the peak. Every
    /// boundary is one: in each 4-slot cycle slots 0, 1, 2 hold joint 1, 2,
    /// 3's pulse and slot 3 is empty, but its start is the end of joint
    /// 3's pulse and its end the start of joint 1's next one. "Strictly
    /// after" means `b > t + 1e-12 max(1, |t|)`, so that the event just
    /// handled (t a rounding away from b) is not returned again. None for
    /// [`DisturbanceProfile::None`] and [`DisturbanceProfile::Sinusoid`]
    /// (smooth), for a non-finite t and beyond 2^51 s (where the
    /// boundaries are not representable).
    pub fn next_time_event(&self, t: f64) -> Option<f64> {
        match self.config.disturbance {
            DisturbanceProfile::SmoothPulses => next_slot_boundary(t),
            DisturbanceProfile::None | DisturbanceProfile::Sinusoid => None,
        }
    }

    /// Nominal magnitudes of the 12 states, for the importer's absolute
    /// tolerances: q 1 rad, qd 1 rad/s, I the stall current `u_max / R`
    /// per motor (the largest the supply drives through a motor at rest),
    /// xi `u_max` (V; the integral settles near the voltage it supplies).
    pub fn continuous_nominals(&self) -> DriveStateVector {
        let arm = &self.config.arm;
        let mut n = DriveStateVector::repeat(1.0);
        n.fixed_rows_mut::<3>(6)
            .copy_from(&arm.motors.resistance.map(|r| arm.u_max / r));
        n.fixed_rows_mut::<3>(9).fill(arm.u_max);
        n
    }

    /// The signal the supply saturates, with its limits: the voltage
    /// before saturation (u in actuation 1, the drive's command in 3 and
    /// 4) and u_max, or in torque mode the torque command and tau_max.
    fn before_saturation(
        &self,
        s: &JointState,
        xi: &Vector3<f64>,
        inputs: &PlantInputs,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let u_max = Vector3::repeat(self.config.arm.u_max);
        match self.config.actuation {
            Actuation::Voltage => (inputs.u, u_max),
            Actuation::Torque => (inputs.tau, self.derived.tau_max),
            Actuation::CurrentDrive | Actuation::VoltageDrive => {
                (self.drive_command(s, xi, &inputs.tau).0, u_max)
            }
        }
    }
}

/// The first boundary `2.5 + n` (n >= 0) after `t + slack`.
fn next_slot_boundary(t: f64) -> Option<f64> {
    let after = t + TIME_EVENT_SLACK * t.abs().max(1.0);
    if after.is_nan() || after >= LAST_SLOT_TIME {
        return None;
    }
    if after < FIRST_SLOT {
        return Some(FIRST_SLOT);
    }
    // Truncation is floor here (the difference is >= 0). Should the
    // difference round up to the next integer, that boundary is already
    // after `after`; rounding is monotonic, so it never rounds below one
    // it reaches.
    let n = (after - FIRST_SLOT) as u64;
    let boundary = FIRST_SLOT + n as f64;
    Some(if boundary > after {
        boundary
    } else {
        boundary + 1.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::integrator::{self, IntegratorSettings, Method};
    use crate::physics::params::ArmParams;
    use crate::physics::PlantConfig;

    /// A cheap deterministic sweep (the other tests' map).
    struct Sweep(f64);

    impl Sweep {
        fn unit(&mut self) -> f64 {
            self.0 = (self.0 * 997.0 + 0.123).fract();
            self.0
        }
        /// Uniform on [-a, a].
        fn sym(&mut self, a: f64) -> f64 {
            a * (2.0 * self.unit() - 1.0)
        }
        fn vector(&mut self, a: f64) -> Vector3<f64> {
            Vector3::new(self.sym(a), self.sym(a), self.sym(a))
        }
    }

    fn plant(actuation: Actuation, model: FrictionModel, disturbance: DisturbanceProfile) -> Plant {
        let mut config = PlantConfig {
            actuation,
            disturbance,
            ..Default::default()
        };
        config.arm.friction.model = model;
        Plant::new(config).unwrap()
    }

    fn same_bits<const N: usize>(a: &nalgebra::SVector<f64, N>, b: &nalgebra::SVector<f64, N>) {
        for i in 0..N {
            assert_eq!(
                a[i].to_bits(),
                b[i].to_bits(),
                "row {i}: {} vs {}",
                a[i],
                b[i]
            );
        }
    }

    fn state(
        q: Vector3<f64>,
        qd: Vector3<f64>,
        i: Vector3<f64>,
        xi: Vector3<f64>,
    ) -> DriveStateVector {
        let s = JointState { q, qd, i };
        join_drive_state(&s.to_vector(), &xi)
    }

    const CONTINUOUS: [Actuation; 3] = [
        Actuation::Voltage,
        Actuation::CurrentDrive,
        Actuation::VoltageDrive,
    ];

    /// Test 1: the rows the communication-step integrators see, to the
    /// bit, with the pulses and the sinusoid running.
    #[test]
    fn continuous_derivative_equals_the_step_right_hand_sides() {
        let mut r = Sweep(0.37);
        for disturbance in [
            DisturbanceProfile::SmoothPulses,
            DisturbanceProfile::Sinusoid,
        ] {
            for model in [FrictionModel::Tanh, FrictionModel::Saturated] {
                for actuation in CONTINUOUS {
                    let p = plant(actuation, model, disturbance);
                    assert!(p.has_continuous_form());
                    assert_eq!(p.drive_integral(), &Vector3::zeros());
                    for k in 0..200 {
                        let t = 12.0 * r.unit();
                        let qd_scale = if k % 2 == 0 { 0.02 } else { 3.0 };
                        let x = state(
                            r.vector(3.0),
                            r.vector(qd_scale),
                            r.vector(20.0),
                            r.vector(40.0),
                        );
                        let inputs = PlantInputs {
                            u: r.vector(60.0),
                            tau: r.vector(200.0),
                            d_u: r.vector(5.0),
                            d_tau: r.vector(5.0),
                        };
                        let f = p.continuous_derivative(t, &x, &inputs);
                        if actuation == Actuation::CurrentDrive {
                            same_bits(&f, &p.drive_derivative(t, &x, &inputs));
                        } else {
                            let z = x.fixed_rows::<9>(0).into_owned();
                            let head = f.fixed_rows::<9>(0).into_owned();
                            same_bits(&head, &p.derivative(t, &z, &inputs));
                            let xi_rows = f.fixed_rows::<3>(9).into_owned();
                            same_bits(&xi_rows, &Vector3::zeros());
                        }
                        // The tangent's f is the same function.
                        let tangent = p.continuous_tangent(t, &x, &inputs, &x, &inputs);
                        same_bits(&tangent.f, &f);
                    }
                }
            }
        }
    }

    /// A random point away from the kinks: |qd| not within 1e-4 rad/s of
    /// v_eps (saturated friction), |v| not within 1e-2 V of u_max. Half the
    /// joint speeds inside the friction band. Returns the point and, per
    /// joint, whether the voltage saturates.
    fn point_away_from_kinks(
        p: &Plant,
        r: &mut Sweep,
    ) -> (f64, DriveStateVector, PlantInputs, [bool; 3]) {
        let v_eps = p.config.arm.friction.v_eps;
        loop {
            let qd = Vector3::from_fn(|_, _| {
                if r.unit() < 0.5 {
                    r.sym(v_eps)
                } else {
                    r.sym(3.0)
                }
            });
            let i = r.vector(15.0);
            // Torque commands near the present currents' in actuation 3,
            // so that the current loop's voltage saturates only sometimes.
            let amp_per_torque = p.derived.amp_per_torque;
            let tau = match p.config.actuation {
                Actuation::CurrentDrive => (i + r.vector(3.0)).component_div(&amp_per_torque),
                _ => r.vector(200.0),
            };
            let x = state(r.vector(3.0), qd, i, r.vector(40.0));
            let inputs = PlantInputs {
                u: r.vector(60.0),
                tau,
                d_u: r.vector(5.0),
                d_tau: r.vector(5.0),
            };
            let (s, xi) = split_drive_state(&x);
            let (v, limit) = p.before_saturation(&s, &xi, &inputs);
            let near_friction_kink = p.config.arm.friction.model == FrictionModel::Saturated
                && qd.iter().any(|w| (w.abs() - v_eps).abs() < 1e-4);
            let near_saturation = (0..3).any(|k| (v[k].abs() - limit[k]).abs() < 1e-2);
            if !near_friction_kink && !near_saturation {
                let saturated = [0, 1, 2].map(|k| v[k].abs() >= limit[k]);
                return (12.0 * r.unit(), x, inputs, saturated);
            }
        }
    }

    fn scaled(a: &PlantInputs, e: f64) -> PlantInputs {
        PlantInputs {
            u: a.u * e,
            tau: a.tau * e,
            d_u: a.d_u * e,
            d_tau: a.d_tau * e,
        }
    }

    fn sum(a: &PlantInputs, b: &PlantInputs) -> PlantInputs {
        PlantInputs {
            u: a.u + b.u,
            tau: a.tau + b.tau,
            d_u: a.d_u + b.d_u,
            d_tau: a.d_tau + b.d_tau,
        }
    }

    /// Test 2: the analytic tangent against central differences of the
    /// derivative and of the applied voltage, for seeds over all 12 states
    /// and all inputs, both friction models, saturated and unsaturated
    /// voltages (torque mode too: documented, if not a continuous form).
    #[test]
    fn tangent_matches_central_differences() {
        let mut r = Sweep(0.61);
        for actuation in [
            Actuation::Voltage,
            Actuation::CurrentDrive,
            Actuation::VoltageDrive,
            Actuation::Torque,
        ] {
            for model in [FrictionModel::Tanh, FrictionModel::Saturated] {
                let p = plant(actuation, model, DisturbanceProfile::Sinusoid);
                let nominal = p.continuous_nominals();
                let (mut saturated, mut unsaturated) = (0, 0);
                let (mut inside_band, mut outside_band) = (0, 0);
                for _ in 0..300 {
                    let (t, x, inputs, sat) = point_away_from_kinks(&p, &mut r);
                    saturated += sat.iter().filter(|s| **s).count();
                    unsaturated += sat.iter().filter(|s| !**s).count();
                    let v_eps = p.config.arm.friction.v_eps;
                    let qd = x.fixed_rows::<3>(3);
                    inside_band += qd.iter().filter(|w| w.abs() < v_eps).count();
                    outside_band += qd.iter().filter(|w| w.abs() > v_eps).count();
                    let dx = DriveStateVector::from_fn(|k, _| r.sym(1.0) * nominal[k]);
                    let din = PlantInputs {
                        u: r.vector(40.0),
                        tau: r.vector(100.0),
                        d_u: r.vector(5.0),
                        d_tau: r.vector(5.0),
                    };
                    let tangent = p.continuous_tangent(t, &x, &inputs, &dx, &din);
                    let e = 1e-6;
                    let (xp, xm) = (x + dx * e, x - dx * e);
                    let (ip, im) = (
                        sum(&inputs, &scaled(&din, e)),
                        sum(&inputs, &scaled(&din, -e)),
                    );
                    let fd = (p.continuous_derivative(t, &xp, &ip)
                        - p.continuous_derivative(t, &xm, &im))
                        / (2.0 * e);
                    // Per block of 3 rows: the tangent's own scale, with a
                    // floor for the difference quotient's rounding (of the
                    // order of eps |f| / e).
                    for block in 0..4 {
                        let ours = tangent.df.fixed_rows::<3>(3 * block).into_owned();
                        let theirs = fd.fixed_rows::<3>(3 * block).into_owned();
                        let f = tangent.f.fixed_rows::<3>(3 * block).amax();
                        let tol = 1e-6 * ours.amax() + 1e-9 * f;
                        assert!(
                            (ours - theirs).amax() <= tol,
                            "{actuation:?} {model:?} block {block}: {ours} vs {theirs} (tol {tol:e})"
                        );
                    }
                    let (sp, xip) = split_drive_state(&xp);
                    let (sm, xim) = split_drive_state(&xm);
                    let fd_applied =
                        (p.applied(t, &sp, &xip, &ip) - p.applied(t, &sm, &xim, &im)) / (2.0 * e);
                    let tol = 1e-6 * tangent.d_applied.amax() + 1e-9 * tangent.applied.amax();
                    assert!(
                        (tangent.d_applied - fd_applied).amax() <= tol,
                        "{actuation:?} {model:?}: {} vs {fd_applied}",
                        tangent.d_applied
                    );
                    // `applied` is the FMU's u_motor at that state.
                    let mut moved = p.clone();
                    moved.set_continuous_state(t, &x);
                    same_bits(&tangent.applied, &moved.applied_input(t, &inputs));
                }
                assert!(
                    saturated > 90 && unsaturated > 90,
                    "{actuation:?}: {saturated} {unsaturated}"
                );
                assert!(inside_band > 90 && outside_band > 90);
            }
        }
    }

    /// A seed of the xi rows alone moves nothing in actuation 1 and 4 (not
    /// their state) and, in actuation 3, the voltage 1 for 1 while
    /// unsaturated.
    #[test]
    fn the_drive_integral_is_a_state_of_the_current_loop_only() {
        let x = state(
            Vector3::new(0.1, 0.4, -0.3),
            Vector3::new(0.2, -0.1, 0.05),
            Vector3::new(1.0, 2.0, -1.0),
            Vector3::new(0.5, 1.0, -2.0),
        );
        let inputs = PlantInputs {
            u: Vector3::new(3.0, -4.0, 5.0),
            tau: Vector3::new(7.0, 14.0, -7.0),
            ..Default::default()
        };
        let mut dx = DriveStateVector::zeros();
        dx.fixed_rows_mut::<3>(9)
            .copy_from(&Vector3::new(1.0, 2.0, 3.0));
        for actuation in CONTINUOUS {
            let p = plant(actuation, FrictionModel::Tanh, DisturbanceProfile::None);
            let t = p.continuous_tangent(0.0, &x, &inputs, &dx, &PlantInputs::default());
            if actuation == Actuation::CurrentDrive {
                assert_eq!(t.d_applied, Vector3::new(1.0, 2.0, 3.0));
                assert!(t.df.amax() > 0.0);
            } else {
                assert_eq!(t.df, DriveStateVector::zeros(), "{actuation:?}");
                assert_eq!(t.d_applied, Vector3::zeros());
            }
        }
    }

    /// Test 3: the mass matrix's and the Christoffel coefficients'
    /// derivatives against central differences of `rigid_body_terms` and
    /// `equation_terms`, and the coefficients themselves against the
    /// Coriolis matrix's entries.
    #[test]
    fn mass_and_christoffel_derivatives_match_finite_differences() {
        let arm = ArmParams::paper_default();
        let l = &arm.links;
        let mut r = Sweep(0.29);
        let coefficients = |q: &Vector3<f64>| {
            // C at unit speeds: C12 = b2 w1, C13 = b3 w1, C22 = h w3.
            let c1 = l
                .rigid_body_terms(q, &Vector3::new(1.0, 0.0, 0.0), arm.g)
                .coriolis;
            let c3 = l
                .rigid_body_terms(q, &Vector3::new(0.0, 0.0, 1.0), arm.g)
                .coriolis;
            Vector3::new(c1[(0, 1)], c1[(0, 2)], c3[(1, 1)])
        };
        for _ in 0..500 {
            let q = r.vector(3.5);
            let qd = r.vector(3.0);
            let (dq, dqd) = (r.vector(1.0), r.vector(1.0));
            let grad = l.coefficient_gradients(&q);
            let coeff = Vector3::new(grad.b2, grad.b3, grad.h);
            assert!((coeff - coefficients(&q)).amax() <= 1e-15, "{q}");

            let e = 1e-6;
            let (qp, qm) = (q + dq * e, q - dq * e);
            let fd_mass = (l.rigid_body_terms(&qp, &qd, arm.g).mass
                - l.rigid_body_terms(&qm, &qd, arm.g).mass)
                / (2.0 * e);
            let mass = grad.mass_tangent(&dq);
            assert!((mass - fd_mass).amax() <= 1e-8, "{q}: {mass} vs {fd_mass}");

            let fd_coeff = (coefficients(&qp) - coefficients(&qm)) / (2.0 * e);
            let ours = Vector3::new(
                grad.db2_dq2 * dq[1] + grad.db2_dq3 * dq[2],
                grad.db2_dq3 * dq[1] + grad.db3_dq3 * dq[2],
                grad.dh_dq3 * dq[2],
            );
            assert!(
                (ours - fd_coeff).amax() <= 1e-8,
                "{q}: {ours} vs {fd_coeff}"
            );

            let (qdp, qdm) = (qd + dqd * e, qd - dqd * e);
            let fd_c = (l.equation_terms(&qp, &qdp, arm.g).coriolis_torque
                - l.equation_terms(&qm, &qdm, arm.g).coriolis_torque)
                / (2.0 * e);
            let dc = grad.coriolis_torque_tangent(&qd, &dq, &dqd);
            assert!((dc - fd_c).amax() <= 1e-7, "{q} {qd}: {dc} vs {fd_c}");
            // Its velocity part is 2 C(q, qd) dqd (the Christoffel form).
            let c = l.rigid_body_terms(&q, &qd, arm.g).coriolis;
            let dc_qd = grad.coriolis_torque_tangent(&qd, &Vector3::zeros(), &dqd);
            assert!((dc_qd - 2.0 * c * dqd).amax() <= 1e-13);
        }
    }

    /// Test 4: the indicators change sign where the clamps switch.
    #[test]
    fn event_indicators_change_sign_at_the_kinks() {
        let saturated = plant(
            Actuation::Voltage,
            FrictionModel::Saturated,
            DisturbanceProfile::None,
        );
        let friction = &saturated.config.arm.friction;
        let v_eps = friction.v_eps;
        let u_max = saturated.config.arm.u_max;
        let inputs = PlantInputs {
            u: Vector3::new(10.0, -45.0, 40.0),
            ..Default::default()
        };
        for sign in [1.0, -1.0] {
            for (rel, outside) in [(1.0 + 1e-9, true), (1.0 - 1e-9, false)] {
                let qd = Vector3::repeat(sign * v_eps * rel);
                let x = state(Vector3::zeros(), qd, Vector3::zeros(), Vector3::zeros());
                let z = saturated.event_indicators(0.0, &x, &inputs);
                // The indicator of the kink on this side of zero.
                let k = if sign > 0.0 { 0 } else { 3 };
                for i in 0..3 {
                    assert_eq!(z[k + i] * sign > 0.0, outside, "{qd} {z:?}");
                    // The other kink is far away.
                    assert!(z[3 - k + i] * sign > 1.9);
                }
                // The friction's own switch agrees.
                let slope = friction.torque_and_slope(&qd).1;
                assert_eq!(slope[0] == friction.fv[0], outside);
            }
        }
        let at_kink = state(
            Vector3::zeros(),
            Vector3::repeat(v_eps),
            Vector3::zeros(),
            Vector3::zeros(),
        );
        assert_eq!(
            saturated.event_indicators(0.0, &at_kink, &inputs)[..3],
            [0.0; 3]
        );

        let x = state(
            Vector3::new(0.3, 0.2, -0.1),
            Vector3::new(0.5, -0.001, 2.0),
            Vector3::new(1.0, 0.0, -2.0),
            Vector3::zeros(),
        );
        let smooth = plant(
            Actuation::Voltage,
            FrictionModel::Tanh,
            DisturbanceProfile::None,
        );
        for p in [&saturated, &smooth] {
            let z = p.event_indicators(0.0, &x, &inputs);
            if p.config.arm.friction.model == FrictionModel::Tanh {
                assert_eq!(z[..6], [1.0; 6]);
            }
            for i in 0..3 {
                assert_eq!(z[6 + i], u_max - inputs.u[i]);
                assert_eq!(z[9 + i], u_max + inputs.u[i]);
            }
            // u = 40 is the limit itself: a zero margin.
            assert_eq!(z[8], 0.0);
            assert!(z[10] < 0.0);
        }

        // The drives: the margins' signs say which side of the clamp the
        // applied voltage is on.
        let mut r = Sweep(0.83);
        for actuation in [Actuation::CurrentDrive, Actuation::VoltageDrive] {
            let p = plant(actuation, FrictionModel::Tanh, DisturbanceProfile::None);
            let (mut inside, mut outside) = (0, 0);
            for _ in 0..400 {
                let (t, x, inputs, _) = point_away_from_kinks(&p, &mut r);
                let inputs = PlantInputs {
                    d_u: Vector3::zeros(),
                    ..inputs
                };
                let z = p.event_indicators(t, &x, &inputs);
                let (s, xi) = split_drive_state(&x);
                let v = p.drive_command(&s, &xi, &inputs.tau).0;
                let applied = p.applied(t, &s, &xi, &inputs);
                for i in 0..3 {
                    assert_eq!(z[6 + i], u_max - v[i]);
                    assert_eq!(z[9 + i], u_max + v[i]);
                    if z[6 + i] > 0.0 && z[9 + i] > 0.0 {
                        assert_eq!(applied[i], v[i]);
                        inside += 1;
                    } else {
                        assert_eq!(applied[i].abs(), u_max);
                        outside += 1;
                    }
                }
            }
            assert!(
                inside > 100 && outside > 100,
                "{actuation:?} {inside} {outside}"
            );
        }
    }

    /// Test 5: the pulses' slot boundaries, and nothing for the smooth
    /// profiles.
    #[test]
    fn time_events_are_the_pulse_slot_boundaries() {
        let p = plant(
            Actuation::Voltage,
            FrictionModel::Tanh,
            DisturbanceProfile::SmoothPulses,
        );
        assert_eq!(p.next_time_event(0.0), Some(2.5));
        assert_eq!(p.next_time_event(-1.0), Some(2.5));
        assert_eq!(p.next_time_event(2.4999), Some(2.5));
        assert_eq!(p.next_time_event(2.5), Some(3.5));
        // An event a rounding away is the one just handled.
        assert_eq!(p.next_time_event(2.5f64.next_down()), Some(3.5));
        assert_eq!(p.next_time_event(3.49999), Some(3.5));
        assert_eq!(p.next_time_event(3.5), Some(4.5));
        assert_eq!(p.next_time_event(1002.5), Some(1003.5));
        assert_eq!(p.next_time_event(1002.7), Some(1003.5));
        assert_eq!(p.next_time_event(f64::NAN), None);
        assert_eq!(p.next_time_event(f64::INFINITY), None);
        assert_eq!(p.next_time_event(1e300), None);
        for profile in [DisturbanceProfile::None, DisturbanceProfile::Sinusoid] {
            let p = plant(Actuation::Voltage, FrictionModel::Tanh, profile);
            for t in [0.0, 2.5, 3.0, 100.0] {
                assert_eq!(p.next_time_event(t), None, "{profile:?}");
            }
        }

        // At each boundary the profile is zero and its second derivative
        // jumps (2 pi^2 = 19.7 per unit peak), on the joint whose pulse
        // ends or begins there.
        let shape = |t: f64| DisturbanceProfile::SmoothPulses.shape(t);
        let mut t = 0.0;
        for _ in 0..16 {
            let b = p.next_time_event(t).unwrap();
            assert!(shape(b).amax() < 1e-15, "{b}: {}", shape(b));
            let h = 1e-4;
            let right = (shape(b + 2.0 * h) - 2.0 * shape(b + h) + shape(b)) / (h * h);
            let left = (shape(b) - 2.0 * shape(b - h) + shape(b - 2.0 * h)) / (h * h);
            let jump = (right - left).amax();
            let two_pi_squared = 2.0 * core::f64::consts::PI.powi(2);
            assert!(
                (jump - two_pi_squared).abs() < 0.05 * two_pi_squared,
                "{b}: {jump}"
            );
            t = b;
        }
        assert_eq!(t, 17.5);
    }

    /// Test 6: the continuous form integrated by the crate's fixed-step RK4
    /// over 10 ms with held inputs agrees with `Plant::step`, from the
    /// default initial state at 2.8 s (so that a pulse acts): to 1e-7 with
    /// the default Tsit5 at 1e-8 and the default (tanh) friction (the
    /// current loop's xi is off by 8.1e-8 V there: Tsit5's own error, the
    /// margin is not RK4's), and to 1e-8 with Tsit5 at 1e-12 in both
    /// friction models. Not the saturated friction at 1e-8: the joints
    /// cross its kinks, which Tsit5's error estimate does not see, and it
    /// is 1.6e-6 A off (the kinks an importer's solver sees through the
    /// event indicators). RK4 takes small steps for the kinks too (the
    /// current loop's voltage saturates and desaturates within the 10 ms).
    #[test]
    fn rk4_on_the_continuous_form_follows_plant_step() {
        let inputs = PlantInputs {
            u: Vector3::new(5.0, 30.0, -12.0),
            tau: Vector3::new(3.0, 40.0, -10.0),
            d_u: Vector3::new(0.0, -1.0, 0.5),
            d_tau: Vector3::zeros(),
        };
        let tight = Method::Tsit5 {
            rtol: 1e-12,
            atol: 1e-12,
        };
        for actuation in CONTINUOUS {
            for model in [FrictionModel::Tanh, FrictionModel::Saturated] {
                let mut p = plant(actuation, model, DisturbanceProfile::SmoothPulses);
                p.reset(2.8);
                let mut x = p.continuous_state();
                let settings = IntegratorSettings {
                    method: Method::Rk4 { substeps: 32_000 },
                    ..p.config.integrator
                };
                let f = |t: f64, x: &DriveStateVector| p.continuous_derivative(t, x, &inputs);
                integrator::advance(&settings, f, 2.8, 0.01, &mut x, &mut 0.0).unwrap();
                let mut references = vec![(tight, 1e-8)];
                if model == FrictionModel::Tanh {
                    references.push((p.config.integrator.method, 1e-7));
                }
                for (method, bound) in references {
                    let mut q = p.clone();
                    q.config.integrator.method = method;
                    q.config.integrator.max_steps = 1_000_000;
                    for _ in 0..10 {
                        q.step(&inputs, 1e-3).unwrap();
                    }
                    let error = (x - q.continuous_state()).amax();
                    assert!(
                        error <= bound,
                        "{actuation:?} {model:?} {method:?}: {error:e}"
                    );
                    // It moved.
                    assert!(q.state().qd.amax() > 0.1);
                }
            }
        }
    }

    /// Test 7: the state round-trips to the bit, the time is set, the step
    /// proposal kept and the kept accelerations dropped.
    #[test]
    fn continuous_state_round_trips_the_bits() {
        let mut r = Sweep(0.47);
        for actuation in CONTINUOUS {
            let mut p = plant(
                actuation,
                FrictionModel::Tanh,
                DisturbanceProfile::SmoothPulses,
            );
            p.step(&PlantInputs::default(), 1e-3).unwrap();
            let h_next = p.snapshot().h_next;
            assert!(h_next > 0.0 && p.end_accel.is_some());
            let mut x = DriveStateVector::from_fn(|_, _| r.sym(10.0));
            x[2] = -0.0;
            x[7] = f64::MIN_POSITIVE / 4.0;
            x[11] = -1e300;
            p.set_continuous_state(1.25, &x);
            same_bits(&p.continuous_state(), &x);
            assert_eq!(p.time(), 1.25);
            assert_eq!(p.snapshot().h_next, h_next);
            assert_eq!(p.end_accel, None);
            // The plant's own state is what was set.
            let (state, xi) = split_drive_state(&x);
            assert_eq!(p.state(), &state);
            same_bits(p.drive_integral(), &xi);
        }
    }

    /// Torque mode has no continuous form, and its functions neither panic
    /// nor give non-finite values at a finite point.
    #[test]
    fn torque_mode_is_not_a_continuous_form_but_is_safe() {
        let p = plant(
            Actuation::Torque,
            FrictionModel::Tanh,
            DisturbanceProfile::SmoothPulses,
        );
        assert!(!p.has_continuous_form());
        let x = p.continuous_state();
        let inputs = PlantInputs {
            tau: Vector3::new(1.0, 300.0, -2.0),
            ..Default::default()
        };
        let t = p.continuous_tangent(3.0, &x, &inputs, &x, &inputs);
        assert!(t.f.iter().chain(t.df.iter()).all(|v| v.is_finite()));
        assert_eq!(t.f.fixed_rows::<6>(6).amax(), 0.0);
        let z = p.event_indicators(3.0, &x, &inputs);
        assert!(z[7] < 0.0 && z.iter().all(|v| v.is_finite()));
    }
}
