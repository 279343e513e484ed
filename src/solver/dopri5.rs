//! Dormand–Prince 5(4) with FSAL and a PI step-size controller.
//!
//! Coefficients: J. R. Dormand, P. J. Prince, "A family of embedded
//! Runge–Kutta formulae", J. Comp. Appl. Math. 6 (1980). Step control, the
//! initial step heuristic and the controller constants follow Hairer, Nørsett
//! & Wanner, *Solving Ordinary Differential Equations I*, sec. II.4 (the
//! DOPRI5 code). The fifth-order solution is propagated (local
//! extrapolation); the embedded fourth-order one estimates the error.
//!
//! Non-smooth right-hand sides (fibres switching between slack and taut) are
//! handled by the error control: a step across a switch has a large error
//! estimate and is retried with a smaller step.

use super::{OdeSystem, SolverError, Stats, Tolerance};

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
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
/// Fifth minus fourth order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Safety factor and bounds of the step-size change per step.
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
/// PI controller: `h_new = h · SAFETY · err^−(0.2 − 0.75 β) · err_old^β`.
const BETA: f64 = 0.04;
const EXPO: f64 = 0.2 - BETA * 0.75;

/// Integrator state: tolerances, step-size memory and stage buffers.
#[derive(Clone, Debug, PartialEq)]
pub struct Dopri5 {
    tol: Tolerance,
    /// Proposed next step size; 0 until the first step is chosen.
    h: f64,
    /// Error of the last accepted step (PI controller memory).
    err_old: f64,
    stats: Stats,
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    y_new: Vec<f64>,
}

impl Dopri5 {
    /// An integrator for `dim` states. Allocates here, never while stepping.
    pub fn new(dim: usize, tol: Tolerance) -> Self {
        Self {
            tol,
            h: 0.0,
            err_old: 1e-4,
            stats: Stats::default(),
            k: std::array::from_fn(|_| vec![0.0; dim]),
            stage: vec![0.0; dim],
            y_new: vec![0.0; dim],
        }
    }

    /// Work counters since construction.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Forgets the step-size history (after a discontinuous change of the
    /// state or the right-hand side).
    pub fn restart(&mut self) {
        self.h = 0.0;
        self.err_old = 1e-4;
    }

    /// Advances `y` from `*t` to exactly `t_end`, taking at most `max_steps`
    /// attempted steps. On error `*t` and `y` hold the last accepted step.
    pub fn integrate<S: OdeSystem>(
        &mut self,
        sys: &S,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        max_steps: u64,
    ) -> Result<(), SolverError> {
        if t_end <= *t {
            return Ok(());
        }
        // The right-hand side may have changed since the last call (inputs,
        // parameters): evaluate k1 afresh instead of reusing the FSAL stage.
        sys.rhs(*t, y, &mut self.k[0]);
        self.stats.rhs_evals += 1;
        if !self.k[0].iter().all(|v| v.is_finite()) {
            return Err(SolverError::NonFinite { t: *t });
        }
        if self.h == 0.0 {
            self.h = self.initial_step(sys, *t, y, t_end - *t);
        }
        let mut attempts = 0;
        let mut last_rejected = false;
        loop {
            attempts += 1;
            if attempts > max_steps {
                return Err(SolverError::TooManySteps { t: *t, steps: max_steps });
            }
            let remaining = t_end - *t;
            // Stretch the last step slightly rather than leave a sliver.
            let last = 1.01 * self.h >= remaining;
            let h = if last { remaining } else { self.h };
            let err = self.try_step(sys, *t, y, h);
            if err <= 1.0 {
                self.stats.accepted += 1;
                *t = if last { t_end } else { *t + h };
                y.copy_from_slice(&self.y_new);
                self.k.swap(0, 6);
                let fac = (err.powf(EXPO) / self.err_old.powf(BETA) / SAFETY)
                    .clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                let mut h_new = h / fac;
                if last_rejected {
                    h_new = h_new.min(h);
                }
                // A step shortened to hit t_end says little about the step
                // the solution allows: keep the earlier proposal if larger.
                self.h = if last && h < self.h && h_new >= h { self.h.max(h_new) } else { h_new };
                self.err_old = err.max(1e-4);
                last_rejected = false;
                if last {
                    return Ok(());
                }
            } else {
                self.stats.rejected += 1;
                let shrink = if err.is_finite() {
                    (err.powf(EXPO) / SAFETY).min(1.0 / FAC_MIN)
                } else {
                    10.0
                };
                self.h = h / shrink;
                last_rejected = true;
            }
            if self.h <= 16.0 * f64::EPSILON * t.abs().max(1.0) {
                return Err(SolverError::StepTooSmall { t: *t, h: self.h });
            }
        }
    }

    /// One step of size `h` from `(t, y)` with `k[0] = f(t, y)`. Leaves the
    /// fifth-order result in `y_new`, `f(t + h, y_new)` in `k[6]`, and returns
    /// the scaled RMS error estimate (infinite when not finite).
    fn try_step<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], h: f64) -> f64 {
        let n = y.len();
        let [k1, k2, k3, k4, k5, k6, k7] = self.k.each_mut().map(|k| &mut k[..n]);
        let (s, y_new) = (&mut self.stage[..n], &mut self.y_new[..n]);
        // Explicit loops over equal-length slices: bounds checks vanish and
        // the stage sums vectorise.
        for i in 0..n {
            s[i] = y[i] + h * A21 * k1[i];
        }
        sys.rhs(t + C2 * h, s, k2);
        for i in 0..n {
            s[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        sys.rhs(t + C3 * h, s, k3);
        for i in 0..n {
            s[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        sys.rhs(t + C4 * h, s, k4);
        for i in 0..n {
            s[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        sys.rhs(t + C5 * h, s, k5);
        for i in 0..n {
            s[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        sys.rhs(t + h, s, k6);
        for i in 0..n {
            y_new[i] =
                y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        sys.rhs(t + h, y_new, k7);
        self.stats.rhs_evals += 6;
        let mut sum = 0.0;
        for i in 0..y.len() {
            let e =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let scale = self.tol.atol + self.tol.rtol * y[i].abs().max(y_new[i].abs());
            sum += (e / scale) * (e / scale);
        }
        // A non-finite stage reaches `sum` through the error weights (E7 ≠ 0
        // covers k7, whose values the next step reuses).
        let err = (sum / n as f64).sqrt();
        if err.is_finite() {
            err
        } else {
            f64::INFINITY
        }
    }

    /// Initial step size (Hairer et al., II.4): an explicit Euler step of a
    /// size derived from `|y|` and `|f|`, then the size that would make the
    /// fifth-order error term match the tolerance. Bounded by `span`.
    fn initial_step<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], span: f64) -> f64 {
        let tol = self.tol;
        let norm = |v: &[f64], y: &[f64]| {
            let s: f64 =
                v.iter().zip(y).map(|(v, y)| (v / (tol.atol + tol.rtol * y.abs())).powi(2)).sum();
            (s / v.len() as f64).sqrt()
        };
        let (d0, d1) = (norm(y, y), norm(&self.k[0], y));
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 }.min(span);
        for (i, s) in self.stage.iter_mut().enumerate() {
            *s = y[i] + h0 * self.k[0][i];
        }
        sys.rhs(t + h0, &self.stage, &mut self.k[1]);
        self.stats.rhs_evals += 1;
        for (i, d) in self.y_new.iter_mut().enumerate() {
            *d = self.k[1][i] - self.k[0][i];
        }
        let d2 = norm(&self.y_new, y) / h0;
        let h1 =
            if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(0.2) };
        (100.0 * h0).min(h1).min(span)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator `y'' = −y`: exact solution `(cos t, −sin t)`.
    struct Oscillator;
    impl OdeSystem for Oscillator {
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -y[0];
        }
    }

    fn error_of_fixed_steps(n: usize) -> f64 {
        let mut s = Dopri5::new(2, Tolerance::uniform(1.0));
        let (mut t, y) = (0.0, [1.0, 0.0]);
        let mut y = y.to_vec();
        let h = 1.0 / n as f64;
        for _ in 0..n {
            Oscillator.rhs(t, &y, &mut s.k[0]);
            s.try_step(&Oscillator, t, &y, h);
            y.copy_from_slice(&s.y_new);
            t += h;
        }
        ((y[0] - 1f64.cos()).powi(2) + (y[1] + 1f64.sin()).powi(2)).sqrt()
    }

    #[test]
    fn fixed_steps_converge_with_order_five() {
        // Halving h divides the global error of a 5th-order method by 2^5 = 32.
        let order = (error_of_fixed_steps(10) / error_of_fixed_steps(20)).log2();
        assert!((order - 5.0).abs() < 0.3, "observed order {order}");
    }

    #[test]
    fn adaptive_error_follows_tolerance() {
        for tol in [1e-4, 1e-7, 1e-10] {
            let mut s = Dopri5::new(2, Tolerance::uniform(tol));
            let (mut t, mut y) = (0.0, vec![1.0, 0.0]);
            s.integrate(&Oscillator, &mut t, &mut y, 10.0, 1_000_000).unwrap();
            assert_eq!(t, 10.0, "stops exactly at t_end");
            let err = (y[0] - 10f64.cos()).abs().max((y[1] + 10f64.sin()).abs());
            // Local error per step <= tol; over ~10 rad the global error stays
            // within a small multiple of tol.
            assert!(err < 10.0 * tol, "tol {tol}: error {err}");
        }
    }

    #[test]
    fn communication_points_do_not_change_the_result_beyond_tolerance() {
        let tol = 1e-8;
        let run = |stops: usize| {
            let mut s = Dopri5::new(2, Tolerance::uniform(tol));
            let (mut t, mut y) = (0.0, vec![1.0, 0.0]);
            for i in 1..=stops {
                s.integrate(&Oscillator, &mut t, &mut y, 5.0 * i as f64 / stops as f64, 1 << 20)
                    .unwrap();
            }
            y[0]
        };
        assert!((run(1) - run(1000)).abs() < 20.0 * tol);
    }

    #[test]
    fn diverging_system_fails_with_last_good_state() {
        /// `y' = y²` blows up at t = 1 from y(0) = 1.
        struct Blowup;
        impl OdeSystem for Blowup {
            fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
                dy[0] = y[0] * y[0];
            }
        }
        let mut s = Dopri5::new(1, Tolerance::uniform(1e-6));
        let (mut t, mut y) = (0.0, vec![1.0]);
        let r = s.integrate(&Blowup, &mut t, &mut y, 2.0, 100_000);
        assert!(r.is_err(), "{r:?}");
        // The solver gives up at the singularity (t = 1 up to the step it could
        // still resolve) and leaves the last accepted, finite state.
        assert!(matches!(r, Err(SolverError::StepTooSmall { .. })), "{r:?}");
        assert!((t - 1.0).abs() < 1e-3 && y[0].is_finite() && y[0] > 1e6, "t = {t}, y = {}", y[0]);
    }
}
