//! Explicit Runge-Kutta integrators for the plant over one communication
//! step with the inputs held.
//!
//! Two methods, selectable by parameter:
//! - classical RK4 with a fixed number of sub-steps (cheap and
//!   deterministic in cost; stable while `h_sub * lambda_max < 2.78`);
//! - Dormand-Prince 5(4) with error control (FSAL within a communication
//!   step; the next step size is carried between steps as part of the
//!   state, so a restored snapshot continues bit-identically).
//!
//! The state is a fixed-size vector: nothing here allocates.

use nalgebra::SVector;
use std::fmt;

/// Integration method and its settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Classical RK4, `substeps` equal steps per communication step.
    Rk4 { substeps: u32 },
    /// Dormand-Prince 5(4), error per step below `atol + rtol |x|` (RMS).
    Dopri45 { rtol: f64, atol: f64 },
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

impl std::error::Error for IntegrationError {}

/// Advances `x` from `t0` to `t0 + h` under `f(t, x)`. `h_next` is the
/// adaptive method's proposal for its first internal step; it is updated for
/// the next call. On error `x` is left unchanged; a step that
/// is not finite and positive is refused (RK4 would integrate backwards and
/// DOPRI45 would do nothing and report success).
pub fn advance<const N: usize>(
    settings: &IntegratorSettings,
    f: impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t0: f64,
    h: f64,
    x: &mut SVector<f64, N>,
    h_next: &mut f64,
) -> Result<StepStats, IntegrationError> {
    if !(h > 0.0 && h.is_finite()) {
        return Err(IntegrationError::InvalidStepSize { t: t0, h });
    }
    let result = match settings.method {
        Method::Rk4 { substeps } => rk4(&f, t0, h, *x, substeps.max(1)),
        Method::Dopri45 { rtol, atol } => dopri45(&f, settings, rtol, atol, t0, h, *x, h_next),
    };
    let (x_new, stats) = result?;
    if !x_new.iter().all(|v| v.is_finite()) {
        return Err(IntegrationError::NotFinite { t: t0 + h });
    }
    *x = x_new;
    Ok(stats)
}

fn rk4<const N: usize>(
    f: &impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t0: f64,
    h: f64,
    mut x: SVector<f64, N>,
    n: u32,
) -> Result<(SVector<f64, N>, StepStats), IntegrationError> {
    let dt = h / n as f64;
    for k in 0..n {
        let t = t0 + k as f64 * dt;
        let k1 = f(t, &x);
        let k2 = f(t + 0.5 * dt, &(x + k1 * (0.5 * dt)));
        let k3 = f(t + 0.5 * dt, &(x + k2 * (0.5 * dt)));
        let k4 = f(t + dt, &(x + k3 * dt));
        x += (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0);
    }
    Ok((
        x,
        StepStats {
            accepted: n,
            rejected: 0,
            rhs_evaluations: 4 * n,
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

#[allow(clippy::too_many_arguments)]
fn dopri45<const N: usize>(
    f: &impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    settings: &IntegratorSettings,
    rtol: f64,
    atol: f64,
    t0: f64,
    h_total: f64,
    mut x: SVector<f64, N>,
    h_next: &mut f64,
) -> Result<(SVector<f64, N>, StepStats), IntegrationError> {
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
    let mut k1 = f(t, &x);
    stats.rhs_evaluations += 1;
    let mut proposal = h;
    while t < t_end {
        if stats.accepted + stats.rejected >= settings.max_steps {
            return Err(IntegrationError::TooManySteps {
                t,
                max_steps: settings.max_steps,
            });
        }
        let remaining = t_end - t;
        // Land exactly on the communication point, and avoid a sliver step.
        let last = h >= remaining * (1.0 - 1e-12) || h * 1.01 >= remaining;
        let step = if last { remaining } else { h };
        if step <= f64::EPSILON * t.abs().max(1.0) {
            return Err(IntegrationError::StepSizeUnderflow { t, h: step });
        }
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
        stats.rhs_evaluations += 6;
        let err_vec = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * step;
        let mut sum = 0.0;
        for i in 0..N {
            let scale = atol + rtol * x[i].abs().max(x_new[i].abs());
            let r = err_vec[i] / scale;
            sum += r * r;
        }
        let err = (sum / N as f64).sqrt();
        if !err.is_finite() {
            return Err(IntegrationError::NotFinite { t });
        }
        // Standard controller: safety 0.9, growth limited to [0.2, 5].
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        if err <= 1.0 {
            t = if last { t_end } else { t + step };
            x = x_new;
            k1 = k7;
            stats.accepted += 1;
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

    #[test]
    fn dopri_meets_its_tolerance() {
        for tol in [1e-6, 1e-9] {
            let (e, st) = run(
                Method::Dopri45 {
                    rtol: tol,
                    atol: tol,
                },
                0.01,
                200,
            );
            assert!(e < 100.0 * tol, "tol {tol}: error {e}");
            assert!(st.accepted >= 200);
        }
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
}
