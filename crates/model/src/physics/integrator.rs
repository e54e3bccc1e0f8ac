//! Runge-Kutta integrators for the plant over one communication step with
//! the inputs held.
//!
//! Five methods, selectable by parameter:
//! - classical RK4 with a fixed number of sub-steps (cheap and
//!   deterministic in cost; stable while `h_sub * lambda_max < 2.78`);
//! - Dormand-Prince 5(4) with error control (FSAL within a communication
//!   step; the next step size is carried between steps as part of the
//!   state, so a restored snapshot continues bit-identically);
//! - Bogacki-Shampine 3(2) with the same error control and driver, for the
//!   cost study (fewer evaluations per step, lower order);
//! - Tsitouras 5(4) (Tsit5; Tsitouras 2011, the default) on the same
//!   driver: also seven stages with FSAL, but coefficients chosen for a
//!   smaller leading error; on this plant it needs fewer evaluations than
//!   DOPRI45 for a smaller error (docs/physics.md 5.9);
//! - the linearly implicit Rosenbrock-W method ROS34PW2 (Rang & Angermann
//!   2005: four stages, order 3 for any Jacobian approximation, embedded
//!   order 2, L-stable, stiffly accurate) with the same error control. It
//!   needs the system's approximate Jacobian and a solver for `(g I - J) u
//!   = r` ([`OdeSystem`]); the plant supplies one for its stiff terms
//!   (friction slope near rest, motor circuit), so its step is not limited
//!   by their stability.
//!
//! The embedded pairs take their first stage from the system
//! ([`OdeSystem::rhs_at_start`]), which may know part of it, and hand it
//! their last ([`OdeSystem::rhs_at_end`]).
//!
//! The state is a fixed-size vector: nothing here allocates.

use super::math;
use core::fmt;
use nalgebra::SVector;

/// Integration method and its settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Classical RK4, `substeps` equal steps per communication step.
    Rk4 { substeps: u32 },
    /// Dormand-Prince 5(4), error per step below `atol + rtol |x|` (RMS).
    Dopri45 { rtol: f64, atol: f64 },
    /// Bogacki-Shampine 3(2), same error control; three RHS evaluations per
    /// internal step instead of six (measured in docs/physics.md).
    Bs23 { rtol: f64, atol: f64 },
    /// Rosenbrock-W ROS34PW2, same error control: four RHS evaluations and
    /// four linear solves with the system's approximate Jacobian per
    /// internal step.
    RosenbrockW { rtol: f64, atol: f64 },
    /// Tsitouras 5(4), same error control and cost per internal step as
    /// DOPRI45.
    Tsit5 { rtol: f64, atol: f64 },
}

impl Method {
    /// The method of an FMI Integer code (`integrator` parameter; the
    /// inverse of [`IntegratorSettings::method_code`]) with its settings:
    /// `substeps` for RK4, the tolerances for the others. `None` for an
    /// unknown code.
    pub fn from_code(code: i32, substeps: u32, rtol: f64, atol: f64) -> Option<Method> {
        Some(match code {
            1 => Method::Rk4 { substeps },
            2 => Method::Dopri45 { rtol, atol },
            3 => Method::Bs23 { rtol, atol },
            4 => Method::RosenbrockW { rtol, atol },
            5 => Method::Tsit5 { rtol, atol },
            _ => return None,
        })
    }

    /// `(rtol, atol)` of an error-controlled method; `None` for RK4.
    pub fn tolerances(&self) -> Option<(f64, f64)> {
        match *self {
            Method::Rk4 { .. } => None,
            Method::Dopri45 { rtol, atol }
            | Method::Bs23 { rtol, atol }
            | Method::RosenbrockW { rtol, atol }
            | Method::Tsit5 { rtol, atol } => Some((rtol, atol)),
        }
    }
}

/// Settings shared by the methods.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntegratorSettings {
    pub method: Method,
    /// Largest internal step, s (adaptive method only).
    pub h_max: f64,
    /// Most internal steps per communication step before giving up.
    pub max_steps: u32,
}

impl IntegratorSettings {
    /// FMI Integer code of the method (`integrator` parameter).
    pub fn method_code(&self) -> i32 {
        match self.method {
            Method::Rk4 { .. } => 1,
            Method::Dopri45 { .. } => 2,
            Method::Bs23 { .. } => 3,
            Method::RosenbrockW { .. } => 4,
            Method::Tsit5 { .. } => 5,
        }
    }
}

/// What one call to [`advance`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepStats {
    pub accepted: u32,
    pub rejected: u32,
    pub rhs_evaluations: u32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegrationError {
    /// The communication step is not a finite positive number.
    InvalidStepSize { t: f64, h: f64 },
    /// The adaptive method needed more than `max_steps` internal steps.
    TooManySteps { t: f64, max_steps: u32 },
    /// The step size fell below what the floating-point time can resolve.
    StepSizeUnderflow { t: f64, h: f64 },
    /// The state or its derivative stopped being finite.
    NotFinite { t: f64 },
}

impl fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IntegrationError::InvalidStepSize { t, h } => {
                write!(f, "step size {h} s at t = {t} s must be finite and > 0")
            }
            IntegrationError::TooManySteps { t, max_steps } => write!(
                f,
                "integrator needed more than {max_steps} internal steps at t = {t} s (stiff or diverging state)"
            ),
            IntegrationError::StepSizeUnderflow { t, h } => {
                write!(f, "integrator step size {h:e} s underflowed at t = {t} s")
            }
            IntegrationError::NotFinite { t } => {
                write!(f, "plant state became non-finite at t = {t} s")
            }
        }
    }
}

impl core::error::Error for IntegrationError {}

/// A system of ODEs `dx/dt = f(t, x)` as the integrators see it: its
/// right-hand side and, for the linearly implicit method, an approximation
/// `J` of its Jacobian with a solver for `(g I - J) u = r`. A W-method keeps
/// its order for any `J`; what `J` must capture is the stiff part, or the
/// step stays limited by it as in an explicit method.
pub trait OdeSystem<const N: usize> {
    /// What [`OdeSystem::solve`] needs of `J` at the start of a step; it
    /// does not depend on the step size, so a rejected step reuses it.
    type Linearization;
    fn rhs(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N>;
    /// `f(t, x)` together with the linearization at `(t, x)` (one call, so
    /// that shared work is done once).
    fn rhs_and_linearization(
        &self,
        t: f64,
        x: &SVector<f64, N>,
    ) -> (SVector<f64, N>, Self::Linearization);
    /// Solves `(g I - J) u = r`. A singular system gives non-finite
    /// entries, which the driver reports as `NotFinite`.
    fn solve(&self, lin: &Self::Linearization, g: f64, r: &SVector<f64, N>) -> SVector<f64, N>;
    /// `f(t0, x0)` for the first stage of a communication step, with the
    /// number of full RHS evaluations it cost. A system that knows part of
    /// it already (the plant keeps its accelerations from the end of the
    /// last step, which the new inputs do not change) overrides this; the
    /// result must be bit-identical to [`OdeSystem::rhs`].
    fn rhs_at_start(&self, t: f64, x: &SVector<f64, N>) -> (SVector<f64, N>, u32) {
        (self.rhs(t, x), 1)
    }
    /// Receives `f(t_end, x_end)` with the inputs of this step, when the
    /// method computed it anyway (the FSAL pairs' last stage).
    fn rhs_at_end(&self, _f: &SVector<f64, N>) {}
    /// How many of the `N` rows are the system's states; the rows past
    /// them are padding that must stay zero with a zero derivative. The
    /// error norm averages over the states only, so a system of `n` states
    /// carried in a larger `N` (an importer's Model Exchange FMU, whose
    /// size is known at run time) steps exactly as it would in `N = n`:
    /// every row is computed alone, and the padding adds exact zeros to the
    /// norm's sum.
    fn dimension(&self) -> usize {
        N
    }
}

/// A right-hand side without a Jacobian (`J = 0`): the explicit methods need
/// nothing more, and the Rosenbrock-W method on it is an explicit
/// third-order Runge-Kutta method (which its tests use).
pub struct Explicit<F>(pub F);

impl<const N: usize, F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>> OdeSystem<N> for Explicit<F> {
    type Linearization = ();
    fn rhs(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        (self.0)(t, x)
    }
    fn rhs_and_linearization(&self, t: f64, x: &SVector<f64, N>) -> (SVector<f64, N>, ()) {
        ((self.0)(t, x), ())
    }
    fn solve(&self, _: &(), g: f64, r: &SVector<f64, N>) -> SVector<f64, N> {
        r / g
    }
}

/// Advances `x` from `t0` to `t0 + h` under `f(t, x)` ([`advance_system`]
/// for a right-hand side given as a closure).
pub fn advance<const N: usize>(
    settings: &IntegratorSettings,
    f: impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t0: f64,
    h: f64,
    x: &mut SVector<f64, N>,
    h_next: &mut f64,
) -> Result<StepStats, IntegrationError> {
    advance_system(settings, &Explicit(f), t0, h, x, h_next)
}

/// Advances `x` from `t0` to `t0 + h` under `system`. `h_next` is the
/// adaptive methods' proposal for their first internal step; it is updated
/// for the next call. On error `x` is left unchanged; a step that is not
/// finite and positive is refused (RK4 would integrate backwards and the
/// adaptive methods would do nothing and report success).
pub fn advance_system<const N: usize, S: OdeSystem<N>>(
    settings: &IntegratorSettings,
    system: &S,
    t0: f64,
    h: f64,
    x: &mut SVector<f64, N>,
    h_next: &mut f64,
) -> Result<StepStats, IntegrationError> {
    if !(h > 0.0 && h.is_finite()) {
        return Err(IntegrationError::InvalidStepSize { t: t0, h });
    }
    let f = |t: f64, x: &SVector<f64, N>| system.rhs(t, x);
    let span = Span {
        settings,
        t0,
        h,
        x0: *x,
        dimension: system.dimension().clamp(1, N),
    };
    let (x_new, stats) = match settings.method {
        Method::Rk4 { substeps } => rk4(system, t0, h, *x, substeps.max(1)),
        Method::Dopri45 { rtol, atol } => {
            let mut pair = Fsal::new(system, &f, dopri45_attempt, t0, x);
            let result = drive(&mut pair, 5.0, &span, (rtol, atol), h_next);
            pair.report_end(result)
        }
        Method::Tsit5 { rtol, atol } => {
            let mut pair = Fsal::new(system, &f, tsit5_attempt, t0, x);
            let result = drive(&mut pair, 5.0, &span, (rtol, atol), h_next);
            pair.report_end(result)
        }
        Method::Bs23 { rtol, atol } => {
            let mut pair = Fsal::new(system, &f, bs23_attempt, t0, x);
            let result = drive(&mut pair, 3.0, &span, (rtol, atol), h_next);
            pair.report_end(result)
        }
        Method::RosenbrockW { rtol, atol } => {
            let mut pair = RosW::new(system, t0, x);
            drive(&mut pair, 3.0, &span, (rtol, atol), h_next)
        }
    }?;
    if !x_new.iter().all(|v| v.is_finite()) {
        return Err(IntegrationError::NotFinite { t: t0 + h });
    }
    *x = x_new;
    Ok(stats)
}

fn rk4<const N: usize>(
    system: &impl OdeSystem<N>,
    t0: f64,
    h: f64,
    mut x: SVector<f64, N>,
    n: u32,
) -> Result<(SVector<f64, N>, StepStats), IntegrationError> {
    let f = |t: f64, x: &SVector<f64, N>| system.rhs(t, x);
    let dt = h / n as f64;
    let mut evaluations = 0;
    for k in 0..n {
        let t = t0 + k as f64 * dt;
        let k1 = if k == 0 {
            let (k1, evals) = system.rhs_at_start(t, &x);
            evaluations += evals;
            k1
        } else {
            evaluations += 1;
            f(t, &x)
        };
        let k2 = f(t + 0.5 * dt, &(x + k1 * (0.5 * dt)));
        let k3 = f(t + 0.5 * dt, &(x + k2 * (0.5 * dt)));
        let k4 = f(t + dt, &(x + k3 * dt));
        x += (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0);
        evaluations += 3;
    }
    Ok((
        x,
        StepStats {
            accepted: n,
            rejected: 0,
            rhs_evaluations: evaluations,
        },
    ))
}

// Dormand-Prince 5(4) tableau (Hairer, Norsett & Wanner, Solving ODE I).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights: 5th-order minus embedded 4th-order solution.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// One attempted step of an embedded pair with the FSAL property: from
/// `(t, x)` with `k1 = f(t, x)`, returns the new state, `f` at it (the next
/// step's `k1`), the error estimate vector, and the RHS evaluations used.
type Attempt<const N: usize> = (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>, u32);

fn dopri45_attempt<const N: usize>(
    f: &impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    x: &SVector<f64, N>,
    k1: &SVector<f64, N>,
    step: f64,
) -> Attempt<N> {
    let k1 = *k1;
    let k2 = f(t + C2 * step, &(x + k1 * (A21 * step)));
    let k3 = f(t + C3 * step, &(x + (k1 * A31 + k2 * A32) * step));
    let k4 = f(
        t + C4 * step,
        &(x + (k1 * A41 + k2 * A42 + k3 * A43) * step),
    );
    let k5 = f(
        t + C5 * step,
        &(x + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * step),
    );
    let k6 = f(
        t + step,
        &(x + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * step),
    );
    let x_new = x + (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * step;
    let k7 = f(t + step, &x_new);
    let err_vec = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * step;
    (x_new, k7, err_vec, 6)
}

// Tsitouras 5(4) (Ch. Tsitouras, "Runge-Kutta pairs of order 5(4)
// satisfying only the first column simplifying assumption", Computers &
// Mathematics with Applications 62(2), 2011, Table 1), the 16-digit values
// as published. Row 7 of A is b (FSAL). The unit test
// `tsit5_tableau_satisfies_the_order_conditions` checks them.
const TS_C: [f64; 5] = [0.161, 0.327, 0.9, 0.980_025_540_904_509_7, 1.0];
const TS_A: [[f64; 5]; 5] = [
    [0.161, 0.0, 0.0, 0.0, 0.0],
    [
        -0.008_480_655_492_356_989,
        0.335_480_655_492_357,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.897_153_057_105_493_5,
        -6.359_448_489_975_075,
        4.362_295_432_869_581_5,
        0.0,
        0.0,
    ],
    [
        5.325_864_828_439_257,
        -11.748_883_564_062_828,
        7.495_539_342_889_836_5,
        -0.092_495_066_361_755_25,
        0.0,
    ],
    [
        5.861_455_442_946_42,
        -12.920_969_317_847_11,
        8.159_367_898_576_159,
        -0.071_584_973_281_401,
        -0.028_269_050_394_068_383,
    ],
];
const TS_B: [f64; 6] = [
    0.096_460_766_818_065_23,
    0.01,
    0.479_889_650_414_499_6,
    1.379_008_574_103_742,
    -3.290_069_515_436_081,
    2.324_710_524_099_774,
];
// Error weights: 5th-order minus embedded 4th-order solution (the 7th
// weight is -1/66: the embedded solution uses the FSAL stage).
const TS_E: [f64; 7] = [
    0.001_780_011_052_225_777,
    0.000_816_434_459_656_746_9,
    -0.007_880_878_010_261_995,
    0.144_711_007_173_262_9,
    -0.582_357_165_452_555_2,
    0.458_082_105_929_186_97,
    -1.0 / 66.0,
];

fn tsit5_attempt<const N: usize>(
    f: &impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    x: &SVector<f64, N>,
    k1: &SVector<f64, N>,
    step: f64,
) -> Attempt<N> {
    let (a, c, b, e) = (&TS_A, &TS_C, &TS_B, &TS_E);
    let k1 = *k1;
    let k2 = f(t + c[0] * step, &(x + k1 * (a[0][0] * step)));
    let k3 = f(t + c[1] * step, &(x + (k1 * a[1][0] + k2 * a[1][1]) * step));
    let k4 = f(
        t + c[2] * step,
        &(x + (k1 * a[2][0] + k2 * a[2][1] + k3 * a[2][2]) * step),
    );
    let k5 = f(
        t + c[3] * step,
        &(x + (k1 * a[3][0] + k2 * a[3][1] + k3 * a[3][2] + k4 * a[3][3]) * step),
    );
    let k6 = f(
        t + step,
        &(x + (k1 * a[4][0] + k2 * a[4][1] + k3 * a[4][2] + k4 * a[4][3] + k5 * a[4][4]) * step),
    );
    let x_new = x + (k1 * b[0] + k2 * b[1] + k3 * b[2] + k4 * b[3] + k5 * b[4] + k6 * b[5]) * step;
    let k7 = f(t + step, &x_new);
    let err_vec =
        (k1 * e[0] + k2 * e[1] + k3 * e[2] + k4 * e[3] + k5 * e[4] + k6 * e[5] + k7 * e[6]) * step;
    (x_new, k7, err_vec, 6)
}

// Bogacki-Shampine 3(2) (Bogacki & Shampine 1989; MATLAB's ode23): three
// new evaluations per step with FSAL, third-order solution.
const BS_C2: f64 = 1.0 / 2.0;
const BS_C3: f64 = 3.0 / 4.0;
const BS_B1: f64 = 2.0 / 9.0;
const BS_B2: f64 = 1.0 / 3.0;
const BS_B3: f64 = 4.0 / 9.0;
// Third-order minus embedded second-order solution.
const BS_E1: f64 = 2.0 / 9.0 - 7.0 / 24.0;
const BS_E2: f64 = 1.0 / 3.0 - 1.0 / 4.0;
const BS_E3: f64 = 4.0 / 9.0 - 1.0 / 3.0;
const BS_E4: f64 = -1.0 / 8.0;

fn bs23_attempt<const N: usize>(
    f: &impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    x: &SVector<f64, N>,
    k1: &SVector<f64, N>,
    step: f64,
) -> Attempt<N> {
    let k1 = *k1;
    let k2 = f(t + BS_C2 * step, &(x + k1 * (BS_C2 * step)));
    let k3 = f(t + BS_C3 * step, &(x + k2 * (BS_C3 * step)));
    let x_new = x + (k1 * BS_B1 + k2 * BS_B2 + k3 * BS_B3) * step;
    let k4 = f(t + step, &x_new);
    let err_vec = (k1 * BS_E1 + k2 * BS_E2 + k3 * BS_E3 + k4 * BS_E4) * step;
    (x_new, k4, err_vec, 3)
}

/// One embedded pair as the error-controlled driver sees it, created
/// ready for a first step from the start point (one RHS evaluation there,
/// which the driver counts).
trait Stepper<const N: usize> {
    /// Prepares the next step from `(t, x)`, the end of an accepted step;
    /// returns the RHS evaluations it used.
    fn accepted(&mut self, t: f64, x: &SVector<f64, N>) -> u32;
    /// Attempts a step of size `step` from the prepared point: the new
    /// state, the error estimate vector and the RHS evaluations used.
    fn attempt(
        &mut self,
        t: f64,
        x: &SVector<f64, N>,
        step: f64,
    ) -> (SVector<f64, N>, SVector<f64, N>, u32);
}

/// An explicit pair with the FSAL property: the last stage of an accepted
/// step is the next step's first.
struct Fsal<'a, S, F, const N: usize> {
    system: &'a S,
    f: &'a F,
    attempt: fn(&F, f64, &SVector<f64, N>, &SVector<f64, N>, f64) -> Attempt<N>,
    k1: SVector<f64, N>,
    /// `f` at the end of the last attempt.
    k_last: SVector<f64, N>,
    /// Full RHS evaluations of the first stage (0 when the system knew it).
    start_evaluations: u32,
}

impl<'a, S: OdeSystem<N>, F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>, const N: usize>
    Fsal<'a, S, F, N>
{
    fn new(
        system: &'a S,
        f: &'a F,
        attempt: fn(&F, f64, &SVector<f64, N>, &SVector<f64, N>, f64) -> Attempt<N>,
        t0: f64,
        x0: &SVector<f64, N>,
    ) -> Self {
        let (k1, start_evaluations) = system.rhs_at_start(t0, x0);
        Fsal {
            system,
            f,
            attempt,
            k1,
            k_last: SVector::zeros(),
            start_evaluations,
        }
    }

    /// Hands the system `f` at the end point (the last accepted attempt's
    /// last stage) and corrects the count for a cheap first stage.
    fn report_end(
        &self,
        result: Result<(SVector<f64, N>, StepStats), IntegrationError>,
    ) -> Result<(SVector<f64, N>, StepStats), IntegrationError> {
        let (x, mut stats) = result?;
        self.system.rhs_at_end(&self.k_last);
        stats.rhs_evaluations -= 1 - self.start_evaluations;
        Ok((x, stats))
    }
}

impl<S, F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>, const N: usize> Stepper<N>
    for Fsal<'_, S, F, N>
{
    fn accepted(&mut self, _t: f64, _x: &SVector<f64, N>) -> u32 {
        self.k1 = self.k_last;
        0
    }
    fn attempt(
        &mut self,
        t: f64,
        x: &SVector<f64, N>,
        step: f64,
    ) -> (SVector<f64, N>, SVector<f64, N>, u32) {
        let (x_new, k_last, err, evals) = (self.attempt)(self.f, t, x, &self.k1, step);
        self.k_last = k_last;
        (x_new, err, evals)
    }
}

// ROS34PW2 (Rang & Angermann, BIT 45, 2005), in the transformed variables
// u_i = sum_j gamma_ij k_j of Hairer & Wanner (Solving ODE II, IV.7), which
// need no products with J:
//   (1/(h gamma) - J) u_i = f(t + alpha_i h, x + sum_j a_ij u_j) + sum_j c_ij u_j / h
//   x_new = x + sum_i m_i u_i,   error = sum_i e_i u_i.
// A = alpha Gamma^-1, C = diag(1/gamma) - Gamma^-1, m = b Gamma^-1, e = (b -
// b_hat) Gamma^-1, computed from the published alpha, Gamma, b, b_hat (the
// unit test `ros34pw2_transformed_tableau_matches_the_published_one` redoes
// it). The time derivative term gamma_i h^2 df/dt is left out: that is the
// W-method applied to the autonomous form with a zero time column in J,
// which keeps order 3.
const RW_GAMMA: f64 = 0.435866521508459;
const RW_ALPHA: [f64; 4] = [0.0, 0.871733043016918, 0.7315799577888524, 1.0];
const RW_A21: f64 = 2.0;
const RW_A31: f64 = 1.4192173174557652;
const RW_A32: f64 = -0.2592322116729698;
const RW_A41: f64 = 4.184760482319161;
const RW_A42: f64 = -0.285192017355496;
const RW_A43: f64 = 2.2942803602790423;
const RW_C21: f64 = -4.588560720558084;
const RW_C31: f64 = -4.184760482319161;
const RW_C32: f64 = 0.285192017355496;
const RW_C41: f64 = -6.36817920012836;
const RW_C42: f64 = -6.795620944466837;
const RW_C43: f64 = 2.870098604331055;
// Stiffly accurate: m = (A41, A42, A43, 1), the new state is the last
// stage's argument plus u4.
const RW_E: [f64; 4] = [
    0.27774994764797034,
    -1.4032398951759986,
    1.7726301276675511,
    0.5,
];

/// ROS34PW2 on an [`OdeSystem`]: `f` and the linearization at the step
/// start are kept over rejected attempts.
struct RosW<'a, S: OdeSystem<N>, const N: usize> {
    system: &'a S,
    f0: SVector<f64, N>,
    lin: S::Linearization,
}

impl<'a, S: OdeSystem<N>, const N: usize> RosW<'a, S, N> {
    fn new(system: &'a S, t0: f64, x0: &SVector<f64, N>) -> Self {
        let (f0, lin) = system.rhs_and_linearization(t0, x0);
        RosW { system, f0, lin }
    }
}

impl<S: OdeSystem<N>, const N: usize> Stepper<N> for RosW<'_, S, N> {
    fn accepted(&mut self, t: f64, x: &SVector<f64, N>) -> u32 {
        (self.f0, self.lin) = self.system.rhs_and_linearization(t, x);
        1
    }
    fn attempt(
        &mut self,
        t: f64,
        x: &SVector<f64, N>,
        step: f64,
    ) -> (SVector<f64, N>, SVector<f64, N>, u32) {
        let (sys, lin) = (self.system, &self.lin);
        let g = 1.0 / (step * RW_GAMMA);
        let inv_h = 1.0 / step;
        let u1 = sys.solve(lin, g, &self.f0);
        let f2 = sys.rhs(t + RW_ALPHA[1] * step, &(x + u1 * RW_A21));
        let u2 = sys.solve(lin, g, &(f2 + u1 * (RW_C21 * inv_h)));
        let f3 = sys.rhs(t + RW_ALPHA[2] * step, &(x + u1 * RW_A31 + u2 * RW_A32));
        let u3 = sys.solve(lin, g, &(f3 + (u1 * RW_C31 + u2 * RW_C32) * inv_h));
        let x4 = x + u1 * RW_A41 + u2 * RW_A42 + u3 * RW_A43;
        let f4 = sys.rhs(t + RW_ALPHA[3] * step, &x4);
        let u4 = sys.solve(
            lin,
            g,
            &(f4 + (u1 * RW_C41 + u2 * RW_C42 + u3 * RW_C43) * inv_h),
        );
        let x_new = x4 + u4;
        let err = u1 * RW_E[0] + u2 * RW_E[1] + u3 * RW_E[2] + u4 * RW_E[3];
        (x_new, err, 3)
    }
}

/// How far a planned internal step may be stretched to land on the
/// communication point instead of leaving a sliver step after it. The
/// safety factor 0.9 plans steps whose error is ~0.6 of the tolerance, so
/// a step up to 10 % longer is still accepted most of the time. Chosen by
/// measurement (docs/physics.md 5.8): against Hairer's 1.01, 1.1 takes the
/// closed loop at tol 1e-6 from 8.24 to 7.60 RHS evaluations per 1 ms step
/// with the open-loop error unchanged (6.9e-7 against 6.8e-7 rad); 1.2 and
/// more add rejections and, from 1.3, error.
const STRETCH: f64 = 1.1;

/// What one call of [`advance_system`] integrates: from `(t0, x0)` over
/// `h`, with the settings and the system's [`OdeSystem::dimension`].
#[derive(Clone, Copy)]
struct Span<'a, const N: usize> {
    settings: &'a IntegratorSettings,
    t0: f64,
    h: f64,
    x0: SVector<f64, N>,
    dimension: usize,
}

/// The error-controlled driver shared by every embedded pair: RMS error
/// norm, the standard controller `err^(-1/order)`, where `order` is the
/// order of the error estimate plus one (5 for DOPRI45, 3 for BS23 and
/// ROS34PW2).
fn drive<const N: usize>(
    stepper: &mut impl Stepper<N>,
    order: f64,
    span: &Span<'_, N>,
    (rtol, atol): (f64, f64),
    h_next: &mut f64,
) -> Result<(SVector<f64, N>, StepStats), IntegrationError> {
    let Span {
        settings,
        t0,
        h: h_total,
        x0: mut x,
        dimension,
    } = *span;
    let t_end = t0 + h_total;
    let mut t = t0;
    let mut stats = StepStats::default();
    let mut h = if *h_next > 0.0 && h_next.is_finite() {
        *h_next
    } else {
        // No history: start small relative to the step; the controller grows it.
        (h_total * 0.1).min(settings.h_max)
    };
    h = h.min(settings.h_max);
    // The stepper evaluated f once at the start when it was created.
    stats.rhs_evaluations += 1;
    let mut proposal = h;
    let mut just_rejected = false;
    while t < t_end {
        if stats.accepted + stats.rejected >= settings.max_steps {
            return Err(IntegrationError::TooManySteps {
                t,
                max_steps: settings.max_steps,
            });
        }
        let remaining = t_end - t;
        // Land exactly on the communication point, and avoid a sliver step:
        // a planned step within STRETCH of the rest is stretched to it
        // (after a rejection only within 1 %, or a stretched retry could be
        // refused again and again).
        let stretch = if just_rejected { 1.01 } else { STRETCH };
        let last = h >= remaining * (1.0 - 1e-12) || h * stretch >= remaining;
        let step = if last { remaining } else { h };
        if step <= f64::EPSILON * t.abs().max(1.0) {
            return Err(IntegrationError::StepSizeUnderflow { t, h: step });
        }
        let (x_new, err_vec, evals) = stepper.attempt(t, &x, step);
        stats.rhs_evaluations += evals;
        let mut sum = 0.0;
        for i in 0..N {
            let scale = atol + rtol * x[i].abs().max(x_new[i].abs());
            let r = err_vec[i] / scale;
            sum += r * r;
        }
        let err = math::sqrt(sum / dimension as f64);
        if !err.is_finite() {
            return Err(IntegrationError::NotFinite { t });
        }
        // Standard controller: safety 0.9, growth limited to [0.2, 5].
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * math::powf(err, -1.0 / order)).clamp(0.2, 5.0)
        };
        just_rejected = err > 1.0;
        if err <= 1.0 {
            t = if last { t_end } else { t + step };
            x = x_new;
            stats.accepted += 1;
            if t < t_end {
                stats.rhs_evaluations += stepper.accepted(t, &x);
            }
            let grown = step * factor;
            // A last step cut short to land on t_end says nothing against
            // the size planned before the cut, unless its error shrinks it.
            proposal = if last && factor >= 1.0 {
                grown.max(h)
            } else {
                grown
            };
            h = grown.min(settings.h_max);
        } else {
            stats.rejected += 1;
            h = step * factor.min(1.0);
        }
    }
    *h_next = proposal.min(settings.h_max);
    Ok((x, stats))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// A lightly damped oscillator with a known solution.
    fn oscillator(_t: f64, x: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(x[1], -100.0 * x[0] - 0.2 * x[1])
    }

    fn exact(t: f64) -> f64 {
        let wd = (100.0f64 - 0.01).sqrt();
        (-0.1 * t).exp() * ((wd * t).cos() + 0.1 / wd * (wd * t).sin())
    }

    fn run(method: Method, h: f64, n: usize) -> (f64, StepStats) {
        let s = IntegratorSettings {
            method,
            h_max: 1.0,
            max_steps: 100_000,
        };
        let mut x = Vector2::new(1.0, 0.0);
        let mut hn = 0.0;
        let mut total = StepStats::default();
        for k in 0..n {
            let st = advance(&s, oscillator, k as f64 * h, h, &mut x, &mut hn).unwrap();
            total.accepted += st.accepted;
            total.rejected += st.rejected;
            total.rhs_evaluations += st.rhs_evaluations;
        }
        ((x[0] - exact(n as f64 * h)).abs(), total)
    }

    #[test]
    fn rk4_converges_at_fourth_order() {
        let (e1, _) = run(Method::Rk4 { substeps: 1 }, 0.01, 200);
        let (e2, _) = run(Method::Rk4 { substeps: 2 }, 0.01, 200);
        let ratio = e1 / e2;
        assert!((12.0..20.0).contains(&ratio), "ratio {ratio}");
    }

    /// An embedded pair on the oscillator: within 100 tol of the exact
    /// solution at two tolerances, `evals` RHS evaluations per attempted
    /// step plus one restart per call, and a 10^3 tighter tolerance than
    /// `loose` taking about 10^(3/p) times the steps for a method of order
    /// p (`loose` small enough that the 10 ms calls do not bound the steps).
    fn check_pair(
        method: fn(f64) -> Method,
        evals: u32,
        loose: f64,
        steps_ratio: core::ops::Range<f64>,
    ) {
        for tol in [1e-6, 1e-9] {
            let (e, st) = run(method(tol), 0.01, 200);
            assert!(e < 100.0 * tol, "{:?}: error {e}", method(tol));
            assert!(st.accepted >= 200);
            assert_eq!(
                st.rhs_evaluations,
                200 + evals * (st.accepted + st.rejected)
            );
        }
        let (_, a) = run(method(loose), 0.01, 200);
        let (_, b) = run(method(loose * 1e-3), 0.01, 200);
        let ratio = b.accepted as f64 / a.accepted as f64;
        assert!(
            steps_ratio.contains(&ratio),
            "{:?}: steps ratio {ratio}",
            method(loose)
        );
    }

    #[test]
    fn dopri_meets_its_tolerance_at_fifth_order() {
        check_pair(|t| Method::Dopri45 { rtol: t, atol: t }, 6, 1e-9, 3.0..5.5);
    }

    #[test]
    fn bs23_meets_its_tolerance_at_third_order() {
        check_pair(|t| Method::Bs23 { rtol: t, atol: t }, 3, 1e-6, 7.0..14.0);
    }

    #[test]
    fn tsit5_meets_its_tolerance_at_fifth_order() {
        check_pair(|t| Method::Tsit5 { rtol: t, atol: t }, 6, 1e-9, 3.0..5.5);
    }

    /// The order conditions of an explicit tableau (rows of `a` as the
    /// full lower triangle, `c` the row sums) for the 17 trees up to order
    /// 5, as residuals (0 for a condition met).
    fn order_residuals(a: &[[f64; 7]; 7], b: &[f64; 7]) -> Vec<(usize, f64)> {
        let n = 7;
        let c: Vec<f64> = (0..n).map(|i| a[i].iter().sum()).collect();
        let av = |v: &[f64]| -> Vec<f64> {
            (0..n)
                .map(|i| (0..n).map(|j| a[i][j] * v[j]).sum())
                .collect()
        };
        let bv = |v: &[f64]| -> f64 { (0..n).map(|i| b[i] * v[i]).sum() };
        let mul =
            |u: &[f64], v: &[f64]| -> Vec<f64> { u.iter().zip(v).map(|(x, y)| x * y).collect() };
        let one = vec![1.0; n];
        let c2 = mul(&c, &c);
        let c3 = mul(&c2, &c);
        let ac = av(&c);
        let ac2 = av(&c2);
        let aac = av(&ac);
        vec![
            (1, bv(&one) - 1.0),
            (2, bv(&c) - 1.0 / 2.0),
            (3, bv(&c2) - 1.0 / 3.0),
            (3, bv(&ac) - 1.0 / 6.0),
            (4, bv(&c3) - 1.0 / 4.0),
            (4, bv(&mul(&c, &ac)) - 1.0 / 8.0),
            (4, bv(&ac2) - 1.0 / 12.0),
            (4, bv(&aac) - 1.0 / 24.0),
            (5, bv(&mul(&c3, &c)) - 1.0 / 5.0),
            (5, bv(&mul(&c2, &ac)) - 1.0 / 10.0),
            (5, bv(&mul(&ac, &ac)) - 1.0 / 20.0),
            (5, bv(&mul(&c, &ac2)) - 1.0 / 15.0),
            (5, bv(&mul(&c, &aac)) - 1.0 / 30.0),
            (5, bv(&av(&c3)) - 1.0 / 20.0),
            (5, bv(&av(&mul(&c, &ac))) - 1.0 / 40.0),
            (5, bv(&av(&ac2)) - 1.0 / 60.0),
            (5, bv(&av(&aac)) - 1.0 / 120.0),
        ]
    }

    /// The published Tsit5 values: the nodes are the row sums, b meets all
    /// 17 conditions of order 5, and the embedded weights `b - e` all of
    /// order 4 but not those of order 5 (so `e` estimates the error of a
    /// fourth-order solution). DOPRI45's tableau, through the same
    /// function, as a check of the check.
    #[test]
    fn tsit5_tableau_satisfies_the_order_conditions() {
        let mut a = [[0.0; 7]; 7];
        for i in 0..5 {
            a[i + 1][..5].copy_from_slice(&TS_A[i]);
        }
        a[6][..6].copy_from_slice(&TS_B);
        for i in 0..5 {
            let row: f64 = a[i + 1].iter().sum();
            assert!((row - TS_C[i]).abs() < 1e-15, "row {}: {row}", i + 2);
        }
        let b = a[6];
        let b_hat: [f64; 7] = core::array::from_fn(|i| b[i] - TS_E[i]);
        // The values are published to 16 digits, some as large as 12.9:
        // the residuals they leave are ~1e-14 (largest seen 1.0e-14); a
        // wrong digit in the 10th place leaves 1e-10 or more.
        const PUBLISHED: f64 = 1e-13;
        for (order, r) in order_residuals(&a, &b) {
            assert!(r.abs() < PUBLISHED, "b, order {order}: {r:e}");
        }
        let hat = order_residuals(&a, &b_hat);
        for &(order, r) in &hat {
            if order <= 4 {
                assert!(r.abs() < PUBLISHED, "b_hat, order {order}: {r:e}");
            }
        }
        assert!(hat.iter().any(|&(order, r)| order == 5 && r.abs() > 1e-4));

        let dp = [
            [0.0; 7],
            [A21, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [A31, A32, 0.0, 0.0, 0.0, 0.0, 0.0],
            [A41, A42, A43, 0.0, 0.0, 0.0, 0.0],
            [A51, A52, A53, A54, 0.0, 0.0, 0.0],
            [A61, A62, A63, A64, A65, 0.0, 0.0],
            [B1, 0.0, B3, B4, B5, B6, 0.0],
        ];
        for (order, r) in order_residuals(&dp, &dp[6]) {
            assert!(r.abs() < 1e-14, "DOPRI45, order {order}: {r:e}");
        }
    }

    #[test]
    fn method_codes_round_trip() {
        for code in 1..=5 {
            let method = Method::from_code(code, 3, 1e-7, 2e-7).unwrap();
            let settings = IntegratorSettings {
                method,
                h_max: 1e-3,
                max_steps: 10,
            };
            assert_eq!(settings.method_code(), code);
            match method {
                Method::Rk4 { substeps } => assert_eq!(substeps, 3),
                m => assert_eq!(m.tolerances(), Some((1e-7, 2e-7))),
            }
        }
        assert_eq!(Method::from_code(0, 3, 1e-7, 1e-7), None);
        assert_eq!(Method::from_code(6, 3, 1e-7, 1e-7), None);
    }

    /// A planned step within 10 % of the rest of the communication step is
    /// stretched to it; a shorter one leaves a second step. (`x' = 1` has
    /// zero error, so the proposal decides alone.)
    #[test]
    fn a_step_close_to_the_rest_is_stretched_to_land_on_it() {
        let s = IntegratorSettings {
            method: Method::Dopri45 {
                rtol: 1e-6,
                atol: 1e-6,
            },
            h_max: 1.0,
            max_steps: 100,
        };
        let steps = |planned: f64| {
            let mut x = SVector::<f64, 1>::new(0.0);
            let mut hn = planned;
            let f = |_: f64, _: &SVector<f64, 1>| SVector::<f64, 1>::new(1.0);
            advance(&s, f, 0.0, 1e-3, &mut x, &mut hn).unwrap().accepted
        };
        assert_eq!(steps(0.92e-3), 1);
        assert_eq!(steps(0.90e-3), 2);
    }

    #[test]
    fn non_finite_state_is_refused_and_state_kept() {
        let s = IntegratorSettings {
            method: Method::Rk4 { substeps: 1 },
            h_max: 1.0,
            max_steps: 10,
        };
        let mut x = Vector2::new(1.0, 0.0);
        let blow = |_t: f64, x: &Vector2<f64>| x * f64::INFINITY;
        let mut hn = 0.0;
        let r = advance(&s, blow, 0.0, 0.1, &mut x, &mut hn);
        assert!(matches!(r, Err(IntegrationError::NotFinite { .. })));
        assert_eq!(x, Vector2::new(1.0, 0.0));
    }

    /// The constants of the transformed ROS34PW2 scheme against the method
    /// as published (alpha, Gamma, b, b_hat of Rang & Angermann 2005), and
    /// the order-3 conditions of a W-method on the published tableau.
    #[test]
    fn ros34pw2_transformed_tableau_matches_the_published_one() {
        use nalgebra::{Matrix4, RowVector4};
        let g = RW_GAMMA;
        let mut alpha = Matrix4::zeros();
        alpha[(1, 0)] = 0.871733043016918;
        alpha[(2, 0)] = 0.8445706001536942;
        alpha[(2, 1)] = -0.11299064236484185;
        alpha[(3, 2)] = 1.0;
        let mut gamma = Matrix4::from_diagonal_element(g);
        gamma[(1, 0)] = -0.871733043016918;
        gamma[(2, 0)] = -0.9033805701304408;
        gamma[(2, 1)] = 0.054180672388095326;
        gamma[(3, 0)] = 0.24212380706095346;
        gamma[(3, 1)] = -1.2232505839045147;
        gamma[(3, 2)] = 0.5452602553351021;
        let b = RowVector4::new(
            0.24212380706095346,
            -1.2232505839045147,
            1.545260255335102,
            0.435866521508459,
        );
        let b_hat = RowVector4::new(
            0.3781090314581937,
            -0.09604229221242318,
            0.5,
            0.2179332607542295,
        );
        let gi = gamma.try_inverse().unwrap();
        let a = alpha * gi;
        let c = Matrix4::from_diagonal_element(1.0 / g) - gi;
        let m = b * gi;
        let e = (b - b_hat) * gi;
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-14 * x.abs().max(1.0);
        let lower = [(1, 0), (2, 0), (2, 1), (3, 0), (3, 1), (3, 2)];
        let ours_a = [RW_A21, RW_A31, RW_A32, RW_A41, RW_A42, RW_A43];
        let ours_c = [RW_C21, RW_C31, RW_C32, RW_C41, RW_C42, RW_C43];
        for (name, published, ours) in [("A", &a, ours_a), ("C", &c, ours_c)] {
            for (&(i, j), v) in lower.iter().zip(ours) {
                let want = published[(i, j)];
                assert!(close(want, v), "{name}{}{}: {want} vs {v}", i + 1, j + 1);
            }
        }
        // Stiffly accurate: m is A's last row plus one in the last place.
        for (j, v) in [RW_A41, RW_A42, RW_A43, 1.0].into_iter().enumerate() {
            assert!(close(m[j], v), "m{}: {} vs {v}", j + 1, m[j]);
        }
        for (j, v) in RW_E.into_iter().enumerate() {
            assert!(close(e[j], v), "e{}: {} vs {v}", j + 1, e[j]);
        }
        for (i, v) in RW_ALPHA.into_iter().enumerate() {
            assert!(close(alpha.row(i).sum(), v), "alpha{}", i + 1);
        }
        // Order conditions up to order 3 for any J (Hairer & Wanner IV.7,
        // W-methods): the classical ones in alpha, and every elementary
        // weight that contains Gamma (diagonal included) must vanish.
        let one = nalgebra::Vector4::repeat(1.0);
        let av = alpha * one;
        let conditions = [
            ((b * one)[0], 1.0),
            ((b * av)[0], 0.5),
            ((b * av.component_mul(&av))[0], 1.0 / 3.0),
            ((b * alpha * av)[0], 1.0 / 6.0),
            ((b * gamma * one)[0], 0.0),
            ((b * alpha * gamma * one)[0], 0.0),
            ((b * gamma * av)[0], 0.0),
            ((b * gamma * gamma * one)[0], 0.0),
        ];
        for (k, (got, want)) in conditions.into_iter().enumerate() {
            assert!((got - want).abs() < 1e-14, "condition {k}: {got} vs {want}");
        }
        assert!(((b_hat * one)[0] - 1.0).abs() < 1e-14);
    }

    /// A linear system with a Jacobian approximation `J = scale * A`: the
    /// W-method's order must not depend on `scale`.
    struct Linear {
        a: nalgebra::Matrix2<f64>,
        scale: f64,
    }

    impl OdeSystem<2> for Linear {
        type Linearization = nalgebra::Matrix2<f64>;
        fn rhs(&self, _t: f64, x: &Vector2<f64>) -> Vector2<f64> {
            self.a * x
        }
        fn rhs_and_linearization(
            &self,
            t: f64,
            x: &Vector2<f64>,
        ) -> (Vector2<f64>, nalgebra::Matrix2<f64>) {
            (self.rhs(t, x), self.a * self.scale)
        }
        fn solve(&self, j: &nalgebra::Matrix2<f64>, g: f64, r: &Vector2<f64>) -> Vector2<f64> {
            let w = nalgebra::Matrix2::from_diagonal_element(g) - j;
            w.try_inverse()
                .map_or(Vector2::repeat(f64::NAN), |wi| wi * r)
        }
    }

    /// Error at t = 2 s of the oscillator under ROS34PW2 with every
    /// internal step accepted at h (tolerance far too loose to reject).
    fn rosw_error(scale: f64, h: f64) -> f64 {
        let system = Linear {
            a: nalgebra::Matrix2::new(0.0, 1.0, -100.0, -0.2),
            scale,
        };
        let s = IntegratorSettings {
            method: Method::RosenbrockW {
                rtol: 1e9,
                atol: 1e9,
            },
            h_max: h,
            max_steps: 100,
        };
        let mut x = Vector2::new(1.0, 0.0);
        // Start at the full step: the first call would otherwise begin at
        // h / 10 and mix step sizes.
        let mut hn = h;
        let n = (2.0 / h).round() as usize;
        for k in 0..n {
            let st = advance_system(&s, &system, k as f64 * h, h, &mut x, &mut hn).unwrap();
            assert_eq!((st.accepted, st.rejected, st.rhs_evaluations), (1, 0, 4));
        }
        (x[0] - exact(2.0)).abs()
    }

    #[test]
    fn rosenbrock_w_is_third_order_for_any_jacobian() {
        // Exact J, a wrong J, and J = 0 (then it is an explicit RK method).
        for scale in [1.0, 0.3, 0.0] {
            let e1 = rosw_error(scale, 0.01);
            let e2 = rosw_error(scale, 0.005);
            let ratio = e1 / e2;
            assert!(
                (6.5..10.0).contains(&ratio),
                "J scale {scale}: ratio {ratio}"
            );
        }
    }

    /// y' = -k (y - cos t) - sin t, y = cos t: an explicit method needs
    /// h < 2.8 / k; ROS34PW2 with the exact Jacobian (-k) meets the
    /// tolerance with steps set by accuracy alone.
    struct Stiff {
        k: f64,
    }

    impl OdeSystem<1> for Stiff {
        type Linearization = f64;
        fn rhs(&self, t: f64, y: &nalgebra::Vector1<f64>) -> nalgebra::Vector1<f64> {
            nalgebra::Vector1::new(-self.k * (y[0] - t.cos()) - t.sin())
        }
        fn rhs_and_linearization(
            &self,
            t: f64,
            y: &nalgebra::Vector1<f64>,
        ) -> (nalgebra::Vector1<f64>, f64) {
            (self.rhs(t, y), -self.k)
        }
        fn solve(&self, j: &f64, g: f64, r: &nalgebra::Vector1<f64>) -> nalgebra::Vector1<f64> {
            r / (g - j)
        }
    }

    #[test]
    fn rosenbrock_w_steps_over_stiffness() {
        let system = Stiff { k: 1e6 };
        let s = IntegratorSettings {
            method: Method::RosenbrockW {
                rtol: 1e-6,
                atol: 1e-6,
            },
            h_max: 0.05,
            max_steps: 10_000,
        };
        let mut y = nalgebra::Vector1::new(1.0);
        let mut hn = 0.0;
        let mut total = StepStats::default();
        let mut worst = 0.0f64;
        for k in 0..100 {
            let t = k as f64 * 0.05;
            let st = advance_system(&s, &system, t, 0.05, &mut y, &mut hn).unwrap();
            total.accepted += st.accepted;
            total.rejected += st.rejected;
            worst = worst.max((y[0] - (t + 0.05).cos()).abs());
        }
        assert!(worst < 1e-5, "error {worst}");
        // An explicit method would need more than 5 s * 1e6 / 2.8 = 1.8e6 steps.
        assert!(total.accepted + total.rejected < 1000, "{total:?}");
    }

    /// A 2-state oscillator carried in 8 rows: every method gives the bits
    /// of the same system in 2 rows (the padding stays zero and the error
    /// norm averages over the 2 states), with the same step counts.
    #[test]
    fn a_padded_system_steps_as_the_unpadded_one() {
        struct Padded;
        impl OdeSystem<8> for Padded {
            type Linearization = ();
            fn rhs(&self, t: f64, x: &SVector<f64, 8>) -> SVector<f64, 8> {
                let mut d = SVector::<f64, 8>::zeros();
                d[0] = x[1];
                d[1] = -4.0 * x[0] - 0.3 * x[1] + math::sin(t);
                d
            }
            fn rhs_and_linearization(&self, t: f64, x: &SVector<f64, 8>) -> (SVector<f64, 8>, ()) {
                (self.rhs(t, x), ())
            }
            fn solve(&self, _: &(), g: f64, r: &SVector<f64, 8>) -> SVector<f64, 8> {
                r / g
            }
            fn dimension(&self) -> usize {
                2
            }
        }
        let unpadded = |t: f64, x: &SVector<f64, 2>| {
            SVector::<f64, 2>::new(x[1], -4.0 * x[0] - 0.3 * x[1] + math::sin(t))
        };
        for method in [
            Method::Rk4 { substeps: 3 },
            Method::Dopri45 {
                rtol: 1e-9,
                atol: 1e-9,
            },
            Method::Tsit5 {
                rtol: 1e-9,
                atol: 1e-9,
            },
            Method::Bs23 {
                rtol: 1e-7,
                atol: 1e-7,
            },
            Method::RosenbrockW {
                rtol: 1e-7,
                atol: 1e-7,
            },
        ] {
            let s = IntegratorSettings {
                method,
                h_max: 0.05,
                max_steps: 100_000,
            };
            let mut big = SVector::<f64, 8>::zeros();
            big[0] = 1.0;
            let mut small = SVector::<f64, 2>::new(1.0, 0.0);
            let (mut hb, mut hs) = (0.0, 0.0);
            for k in 0..20 {
                let t = k as f64 * 0.1;
                let sb = advance_system(&s, &Padded, t, 0.1, &mut big, &mut hb).unwrap();
                let ss = advance(&s, unpadded, t, 0.1, &mut small, &mut hs).unwrap();
                assert_eq!(sb, ss, "{method:?} at {t}");
                assert_eq!(
                    (big[0].to_bits(), big[1].to_bits()),
                    (small[0].to_bits(), small[1].to_bits())
                );
                assert!(big.rows(2, 6).iter().all(|v| *v == 0.0));
                assert_eq!(hb.to_bits(), hs.to_bits());
            }
        }
    }
}
