//! The step loop shared by the one-step methods added after DOPRI5 and
//! Rodas4 ([`super::Rkc`], [`super::Ros2w`]): step-size control, the exact
//! stop at `t_end`, and the stop at the first switch, located on the
//! method's dense output ([`super::events`]). A method supplies its step,
//! its error estimate and its dense output through [`Method`].

use super::events::{first_change, locate};
use super::{OdeSystem, Outcome, SolverError, Stats};

/// Resolution of a located switch, as a fraction of the step.
const SWITCH_TOL: f64 = 1e-10;
/// Safety factor and bounds of `h_new/h` per step.
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 5.0;

/// What a one-step method provides to [`integrate`].
pub(crate) trait Method {
    /// Exponent `1/(q + 1)` of the error estimate of order `q`.
    const EXPO: f64;

    /// Starts a sequence of steps at `(t, y)`: evaluates what the first step
    /// needs (`f(t, y)`, ...). `false` when `f` is not finite there.
    fn begin<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], stats: &mut Stats) -> bool;

    /// A first step size for `(t, y)` after [`Self::begin`].
    fn initial_step<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], stats: &mut Stats) -> f64;

    /// The largest step the method can take at all (a stability bound), or
    /// infinity.
    fn max_step(&self) -> f64 {
        f64::INFINITY
    }

    /// One step of size `h` from `(t, y)`: leaves the result for
    /// [`Self::end`] and returns the scaled RMS error estimate (infinite when
    /// not finite).
    fn try_step<S: OdeSystem>(
        &mut self,
        sys: &S,
        t: f64,
        y: &[f64],
        h: f64,
        stats: &mut Stats,
    ) -> f64;

    /// The end state of the last step.
    fn end(&self) -> &[f64];

    /// The state at `t + θh` within the last step (from `y`, of size `h`).
    fn dense(&mut self, y: &[f64], h: f64, theta: f64) -> &[f64];

    /// After an accepted step kept whole, `y` now its end state at `t`:
    /// prepares the next step. `false` when `f` is not finite there.
    fn advance<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], stats: &mut Stats) -> bool;

    /// After a rejected step from `(t, y)`.
    fn rejected<S: OdeSystem>(&mut self, _sys: &S, _t: f64, _y: &[f64], _stats: &mut Stats) {}
}

/// The controller's memory and the switching-function buffers.
#[derive(Clone, Debug, PartialEq, Default)]
pub(crate) struct Control {
    /// Proposed next step size; 0 until the first step is chosen.
    pub h: f64,
    pub stats: Stats,
    /// Switching functions at the start and the end of the step, and scratch.
    g: [Vec<f64>; 3],
}

/// Advances `y` from `*t` to exactly `t_end` with `method`, taking at most
/// `max_steps` attempted steps, or stops just past the first sign change of
/// a switching function ([`Outcome::Switched`]). On error `*t` and `y` hold
/// the last accepted step. Step control: `h_new = h · clamp(0.9 err^−expo,
/// 0.2, 5)`, not growing right after a rejection.
pub(crate) fn integrate<M: Method, S: OdeSystem>(
    method: &mut M,
    ctl: &mut Control,
    sys: &S,
    t: &mut f64,
    y: &mut [f64],
    t_end: f64,
    max_steps: u64,
) -> Result<Outcome, SolverError> {
    if t_end <= *t {
        return Ok(Outcome::Reached);
    }
    // The right-hand side may have changed since the last call (inputs,
    // parameters, branches): everything at the start point afresh.
    if !method.begin(sys, *t, y, &mut ctl.stats) {
        return Err(SolverError::NonFinite { t: *t });
    }
    let switches = sys.switch_count();
    if ctl.g[0].len() != switches {
        ctl.g = std::array::from_fn(|_| vec![0.0; switches]); // once per system
    }
    sys.switches(*t, y, &mut ctl.g[0]);
    if ctl.h == 0.0 {
        ctl.h = method.initial_step(sys, *t, y, &mut ctl.stats);
    }
    let mut attempts = 0;
    let mut last_rejected = false;
    loop {
        attempts += 1;
        if attempts > max_steps {
            return Err(SolverError::TooManySteps { t: *t, steps: max_steps });
        }
        ctl.h = ctl.h.min(method.max_step());
        let remaining = t_end - *t;
        // Stretch the last step slightly rather than leave a sliver.
        let last = 1.01 * ctl.h >= remaining;
        let h = if last { remaining } else { ctl.h };
        let err = method.try_step(sys, *t, y, h, &mut ctl.stats);
        if err <= 1.0 {
            ctl.stats.accepted += 1;
            let fac = (SAFETY * err.max(1e-10).powf(-M::EXPO)).clamp(FAC_MIN, FAC_MAX);
            let h_new = if last_rejected { h * fac.min(1.0) } else { h * fac };
            // A step shortened to hit t_end says little about the step the
            // solution allows: keep the earlier proposal if larger.
            ctl.h = if last && h < ctl.h && h_new >= h { ctl.h.max(h_new) } else { h_new };
            last_rejected = false;
            let t_new = if last { t_end } else { *t + h };
            sys.switches(t_new, method.end(), &mut ctl.g[1]);
            if first_change(&ctl.g[0], &ctl.g[1]).is_some() {
                // The step integrated the old branches throughout: keep it
                // up to the switch, from the dense output.
                let [g0, g1, mut scratch] = std::mem::take(&mut ctl.g);
                let theta = locate(&g0, &g1, SWITCH_TOL, &mut scratch, |theta, g| {
                    let state = method.dense(y, h, theta);
                    sys.switches(*t + theta * h, state, g);
                });
                ctl.g = [g0, g1, scratch];
                y.copy_from_slice(method.dense(y, h, theta));
                *t = if theta == 1.0 { t_new } else { *t + theta * h };
                return Ok(Outcome::Switched);
            }
            *t = t_new;
            y.copy_from_slice(method.end());
            ctl.g.swap(0, 1);
            if last {
                return Ok(Outcome::Reached);
            }
            if !method.advance(sys, *t, y, &mut ctl.stats) {
                return Err(SolverError::NonFinite { t: *t });
            }
        } else {
            ctl.stats.rejected += 1;
            method.rejected(sys, *t, y, &mut ctl.stats);
            let shrink =
                if err.is_finite() { (SAFETY * err.powf(-M::EXPO)).max(FAC_MIN) } else { FAC_MIN };
            ctl.h = h * shrink;
            last_rejected = true;
        }
        if ctl.h <= 16.0 * f64::EPSILON * t.abs().max(1.0) {
            return Err(SolverError::StepTooSmall { t: *t, h: ctl.h });
        }
    }
}

/// The scaled RMS norm of `e` with the weights `atol + rtol·max(|a|, |b|)`
/// (infinite when not finite).
pub(crate) fn error_norm(tol: super::Tolerance, e: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let mut sum = 0.0;
    for i in 0..e.len() {
        let scale = tol.atol + tol.rtol * a[i].abs().max(b[i].abs());
        sum += (e[i] / scale) * (e[i] / scale);
    }
    let err = (sum / e.len().max(1) as f64).sqrt();
    if err.is_finite() {
        err
    } else {
        f64::INFINITY
    }
}

/// The cubic Hermite interpolant at `θ` of a step of size `h` from `y0`
/// (slope `f0`) to `y1` (slope `f1`), into `out`: local order 4, which
/// suffices for methods of order up to 3.
pub(crate) fn hermite(
    y0: &[f64],
    f0: &[f64],
    y1: &[f64],
    f1: &[f64],
    h: f64,
    theta: f64,
    out: &mut [f64],
) {
    let n = out.len();
    let (y0, f0, y1, f1) = (&y0[..n], &f0[..n], &y1[..n], &f1[..n]);
    let th1 = theta - 1.0;
    for i in 0..n {
        let d = y1[i] - y0[i];
        out[i] = y0[i]
            + theta * d
            + theta * th1 * ((1.0 - 2.0 * theta) * d + th1 * h * f0[i] + theta * h * f1[i]);
    }
}

/// A first step size (Hairer et al. I, II.4) for a method with error
/// exponent `expo`: an explicit Euler probe of a size derived from `|y|`,
/// `|f0|`, then the step whose error term would match the tolerance. Uses
/// `probe` and `f1` as scratch.
#[allow(clippy::too_many_arguments)]
pub(crate) fn initial_step<S: OdeSystem>(
    sys: &S,
    tol: super::Tolerance,
    expo: f64,
    t: f64,
    y: &[f64],
    f0: &[f64],
    probe: &mut [f64],
    f1: &mut [f64],
    stats: &mut Stats,
) -> f64 {
    let norm = |v: &[f64], y: &[f64]| {
        let s: f64 =
            v.iter().zip(y).map(|(v, y)| (v / (tol.atol + tol.rtol * y.abs())).powi(2)).sum();
        (s / v.len().max(1) as f64).sqrt()
    };
    let (d0, d1) = (norm(y, y), norm(f0, y));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    for i in 0..y.len() {
        probe[i] = y[i] + h0 * f0[i];
    }
    sys.rhs(t + h0, probe, f1);
    stats.rhs_evals += 1;
    for i in 0..y.len() {
        probe[i] = f1[i] - f0[i];
    }
    let d2 = norm(probe, y) / h0;
    let h1 =
        if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(expo) };
    (100.0 * h0).min(h1)
}
