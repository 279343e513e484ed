//! The step loop of every one-step method: the exact stop at `t_end` (the
//! last step stretched rather than leaving a sliver), the stop at the first
//! switch, located on the method's dense output ([`super::events`]), the
//! rejection rule, the step-too-small and step-budget tests and the first
//! step size. A method supplies its step, error estimate, dense output and
//! step-size controller through [`Method`]; [`Stepper`] holds what the loop
//! itself remembers.

use super::events::{first_change, locate, SWITCH_TOL};
use super::{OdeSystem, Outcome, SolverError, Stats, Tolerance};

/// Safety factor of the step-size control, shared by the controllers.
pub(crate) const SAFETY: f64 = 0.9;
/// Smallest `h_new/h` of a rejection: also the shrink after a non-finite
/// error estimate, the worst estimate there is.
pub(crate) const FAC_MIN: f64 = 0.2;

/// What a one-step method provides to the step loop of [`Stepper`].
pub trait Method: Clone + std::fmt::Debug + PartialEq {
    /// `1/(q + 1)` for the error estimate of order `q`: the exponent of the
    /// first step size (`initial_step`).
    const ERROR_EXPONENT: f64;
    /// The exponent of `err` in the rejection rule `h_new = h ·
    /// max(SAFETY · err^−e, FAC_MIN)` (the controller's own on acceptance).
    const REJECT_EXPONENT: f64;
    /// Number of values of [`Self::memory`].
    const MEMORY_LEN: usize;

    /// The error tolerances.
    fn tolerance(&self) -> Tolerance;

    /// Starts a sequence of steps, the right-hand side possibly changed since
    /// the last call (checks the system against the method). Returns where
    /// the loop puts `f(t, y)` at the start.
    fn begin<S: OdeSystem>(&mut self, sys: &S) -> &mut [f64];

    /// `f(t, y)` at the start of the step and two scratch vectors of the state's length.
    fn slope_and_scratch(&mut self) -> (&[f64], &mut [f64], &mut [f64]);

    /// One step of size `h` from `(t, y)`: leaves the result for
    /// [`Self::end`] and returns the scaled RMS error estimate, not finite
    /// (NaN included) when the step failed; a step the loop accepts
    /// (estimate at most 1) also leaves the switching functions at
    /// `(t + h, end)` in `g_end`.
    fn try_step(
        &mut self,
        sys: &impl OdeSystem,
        t: f64,
        y: &[f64],
        h: f64,
        g_end: &mut [f64],
        st: &mut Stats,
    ) -> f64;

    /// The step size after an accepted step of size `h` with error `err`
    /// (the method's controller; updates its memory).
    fn propose(&mut self, h: f64, err: f64) -> f64;

    /// The end state of the last step.
    fn end(&self) -> &[f64];

    /// The state at `t + θh` within the last step (from `y`, of size `h`).
    fn dense(&mut self, y: &[f64], h: f64, theta: f64) -> &[f64];

    /// [`Self::dense`] at the components `states` only (the others of the
    /// returned state are left as they were), with the same values.
    fn dense_at(&mut self, y: &[f64], h: f64, theta: f64, states: &[usize]) -> &[f64];

    /// After an accepted step kept whole: prepares the next step from its
    /// end. Returns where the loop puts `f` at the end, `None` when the
    /// method has it already (first same as last).
    fn advance(&mut self) -> Option<&mut [f64]>;

    /// The controller's memory beyond the proposed step size, for an FMU state.
    fn memory(&self) -> Vec<f64>;

    /// Restores [`Self::memory`].
    fn set_memory(&mut self, memory: &[f64]);

    /// Forgets the controller's memory.
    fn restart(&mut self);
}

/// A one-step method with the step loop's memory: the proposed step size,
/// the work counters and the switching-function buffers.
#[derive(Clone, Debug, PartialEq)]
pub struct Stepper<M> {
    pub(crate) method: M,
    /// Proposed next step size; 0 until the first step is chosen.
    h: f64,
    stats: Stats,
    /// Switching functions at the start and the end of the step, and scratch.
    g: [Vec<f64>; 3],
}

impl<M: Method> Stepper<M> {
    /// Number of values of [`Self::memory`].
    pub const MEMORY_LEN: usize = 1 + M::MEMORY_LEN;

    pub(crate) fn with(method: M) -> Self {
        Self { method, h: 0.0, stats: Stats::default(), g: Default::default() }
    }

    /// The step-size memory that, with the state, determines the next steps
    /// (the proposed step, then the method's controller memory): what an
    /// FMU state must keep.
    pub fn memory(&self) -> Vec<f64> {
        let mut m = vec![self.h];
        m.extend(self.method.memory());
        m
    }

    /// Restores [`Self::memory`] (of length [`Self::MEMORY_LEN`]) and the counters.
    pub fn set_memory(&mut self, memory: &[f64], stats: Stats) {
        self.h = memory[0];
        self.method.set_memory(&memory[1..]);
        self.stats = stats;
    }

    /// Work counters since construction.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Forgets the step-size history (after a discontinuous change of the
    /// state or the right-hand side).
    pub fn restart(&mut self) {
        self.h = 0.0;
        self.method.restart();
    }

    /// Advances `y` from `*t` to exactly `t_end`, taking at most `max_steps`
    /// attempted steps, or stops just past the first sign change of a
    /// switching function ([`Outcome::Switched`]). On error `*t` and `y` hold
    /// the last accepted step.
    pub fn integrate<S: OdeSystem>(
        &mut self,
        sys: &S,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        max_steps: u64,
    ) -> Result<Outcome, SolverError> {
        if t_end <= *t {
            return Ok(Outcome::Reached);
        }
        let method = &mut self.method;
        if !slope(method.begin(sys), sys, *t, y, &mut self.stats) {
            return Err(SolverError::NonFinite { t: *t });
        }
        let switches = sys.switch_count();
        if self.g[0].len() != switches {
            self.g = std::array::from_fn(|_| vec![0.0; switches]); // once per system
        }
        sys.switches(*t, y, &mut self.g[0]);
        if self.h == 0.0 {
            // Not bounded by t_end − t: the last step is cut to fit anyway,
            // and a tiny first interval must not leave a tiny proposal.
            self.h = initial_step(method, sys, *t, y, &mut self.stats);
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
            let err = method.try_step(sys, *t, y, h, &mut self.g[1], &mut self.stats);
            if err <= 1.0 {
                self.stats.accepted += 1;
                let mut h_new = method.propose(h, err);
                if last_rejected {
                    h_new = h_new.min(h);
                }
                // A step shortened to hit t_end says little about the step
                // the solution allows: keep the earlier proposal if larger.
                self.h = if last && h < self.h && h_new >= h { self.h.max(h_new) } else { h_new };
                last_rejected = false;
                let t_new = if last { t_end } else { *t + h };
                if t_new != *t + h {
                    // The step's own switching functions are those at t + h.
                    sys.switches(t_new, method.end(), &mut self.g[1]);
                }
                if first_change(&self.g[0], &self.g[1]).is_some() {
                    // The step integrated the old branches throughout: keep
                    // it up to the switch, from the dense output.
                    // A switching function that reads a few states is
                    // evaluated alone, on those states of the dense output.
                    let [g0, g1, mut scratch] = std::mem::take(&mut self.g);
                    let theta = locate(&g0, &g1, SWITCH_TOL, |i, theta| {
                        let at = *t + theta * h;
                        match sys.switch_inputs(i) {
                            Some(states) => {
                                sys.switch(i, at, method.dense_at(y, h, theta, &states))
                            }
                            None => {
                                sys.switches(at, method.dense(y, h, theta), &mut scratch);
                                scratch[i]
                            }
                        }
                    });
                    self.g = [g0, g1, scratch];
                    y.copy_from_slice(method.dense(y, h, theta));
                    *t = if theta == 1.0 { t_new } else { *t + theta * h };
                    return Ok(Outcome::Switched);
                }
                *t = t_new;
                y.copy_from_slice(method.end());
                self.g.swap(0, 1);
                if last {
                    return Ok(Outcome::Reached);
                }
                if let Some(f) = method.advance() {
                    if !slope(f, sys, *t, y, &mut self.stats) {
                        return Err(SolverError::NonFinite { t: *t });
                    }
                }
            } else {
                self.stats.rejected += 1;
                let shrink = if err.is_finite() {
                    (err.powf(M::REJECT_EXPONENT) / SAFETY).min(1.0 / FAC_MIN)
                } else {
                    1.0 / FAC_MIN
                };
                self.h = h / shrink;
                last_rejected = true;
            }
            if self.h <= 16.0 * f64::EPSILON * t.abs().max(1.0) {
                return Err(SolverError::StepTooSmall { t: *t, h: self.h });
            }
        }
    }
}

/// Evaluates `f(t, y)` into `f`; `false` when it is not finite.
fn slope(f: &mut [f64], sys: &impl OdeSystem, t: f64, y: &[f64], stats: &mut Stats) -> bool {
    sys.rhs(t, y, f);
    stats.rhs_evals += 1;
    f.iter().all(|v| v.is_finite())
}

/// A first step size (Hairer et al. I, II.4) after [`Method::begin`]: an
/// explicit Euler probe of a size derived from `|y|` and `|f|`, then the
/// step whose error term of the method's order would match the tolerance.
fn initial_step<M: Method, S: OdeSystem>(
    method: &mut M,
    sys: &S,
    t: f64,
    y: &[f64],
    stats: &mut Stats,
) -> f64 {
    let tol = method.tolerance();
    let norm = |v: &[f64], y: &[f64]| {
        let s: f64 =
            v.iter().zip(y).map(|(v, y)| (v / (tol.atol + tol.rtol * y.abs())).powi(2)).sum();
        (s / v.len().max(1) as f64).sqrt()
    };
    let (f0, probe, f1) = method.slope_and_scratch();
    let (d0, d1) = (norm(y, y), norm(f0, y));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    for (i, p) in probe.iter_mut().enumerate() {
        *p = y[i] + h0 * f0[i];
    }
    sys.rhs(t + h0, probe, f1);
    stats.rhs_evals += 1;
    for (i, p) in probe.iter_mut().enumerate() {
        *p = f1[i] - f0[i];
    }
    let d2 = norm(probe, y) / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(M::ERROR_EXPONENT)
    };
    (100.0 * h0).min(h1)
}

#[cfg(test)]
mod tests {
    //! The loop's contract, checked with both methods.
    use super::super::test_systems::{Blowup, Fall, FallAlone, Oscillator};
    use super::super::{Dopri5, Rodas4};
    use super::*;

    /// Runs `check` with a fresh DOPRI5 and a fresh Rodas4 for `dim` states at `tol`.
    macro_rules! with_both {
        ($dim:expr, $tol:expr, |$s:ident| $body:block) => {{
            let tol = Tolerance::uniform($tol);
            {
                #[allow(unused_mut)]
                let mut $s = Dopri5::new($dim, tol);
                $body
            }
            {
                #[allow(unused_mut)]
                let mut $s = Rodas4::new($dim, tol, ($dim - 1, $dim - 1));
                $body
            }
        }};
    }

    #[test]
    fn stops_just_past_a_switch_with_the_exact_state() {
        with_both!(2, 1e-6, |s| {
            let (mut t, mut y) = (0.0, vec![1.0, 0.0]);
            let r = s.integrate(&Fall { on: true }, &mut t, &mut y, 3.0, 10_000);
            assert_eq!(r, Ok(Outcome::Switched));
            // x = 1 − t²/2 reaches 0 at √2; both dense outputs reproduce
            // quadratics, so only the location tolerance remains.
            assert!(t >= 2f64.sqrt() && t - 2f64.sqrt() < 1e-9, "t = {t}");
            assert!(y[0] <= 0.0 && y[0] > -1e-9 && (y[1] + t).abs() < 1e-9, "{y:?}");
            let r = s.integrate(&Fall { on: false }, &mut t, &mut y, 3.0, 10_000);
            assert_eq!((r, t), (Ok(Outcome::Reached), 3.0));
            assert!((y[0] + (3.0 - 2f64.sqrt()) * 2f64.sqrt()).abs() < 1e-8, "x(3) = {}", y[0]);
        });
    }

    #[test]
    fn a_switch_evaluated_alone_is_located_where_all_together_locate_it() {
        // The same steps; the dense output at the switch's input only gives
        // the same θ, bit for bit.
        with_both!(2, 1e-6, |s| {
            let mut alone = s.clone();
            let (mut t, mut y) = (0.0, vec![1.0, 0.3]);
            let (mut ta, mut ya) = (t, y.clone());
            let r = s.integrate(&Fall { on: true }, &mut t, &mut y, 3.0, 10_000);
            let ra = alone.integrate(&FallAlone(Fall { on: true }), &mut ta, &mut ya, 3.0, 10_000);
            assert_eq!(
                (r, t.to_bits(), y[0].to_bits(), y[1].to_bits()),
                (ra, ta.to_bits(), ya[0].to_bits(), ya[1].to_bits())
            );
            assert_eq!(r, Ok(Outcome::Switched));
        });
    }

    #[test]
    fn adaptive_error_follows_tolerance_and_stops_exactly() {
        for tol in [1e-4, 1e-7, 1e-10] {
            with_both!(2, tol, |s| {
                let (mut t, mut y) = (0.0, vec![1.0, 0.0]);
                let r = s.integrate(&Oscillator, &mut t, &mut y, 10.0, 1_000_000);
                assert_eq!((r, t), (Ok(Outcome::Reached), 10.0), "stops exactly at t_end");
                // Local error per step <= tol; over ~10 rad the global error
                // stays within a small multiple of tol.
                let err = (y[0] - 10f64.cos()).abs().max((y[1] + 10f64.sin()).abs());
                assert!(err < 10.0 * tol, "tol {tol}: error {err}");
            });
        }
    }

    #[test]
    fn communication_points_do_not_change_the_result_beyond_tolerance() {
        let tol = 1e-8;
        with_both!(2, tol, |s| {
            let run = |stops: usize| {
                let (mut s, mut t, mut y) = (s.clone(), 0.0, vec![1.0, 0.0]);
                for i in 1..=stops {
                    let t_end = 5.0 * i as f64 / stops as f64;
                    s.integrate(&Oscillator, &mut t, &mut y, t_end, 1 << 20).unwrap();
                    assert_eq!(t, t_end, "stops exactly at t_end");
                }
                (y[0], s.stats())
            };
            let ((one, st1), (many, st1000)) = (run(1), run(1000));
            assert!((one - many).abs() < 20.0 * tol && (one - 5f64.cos()).abs() < 20.0 * tol);
            // The step-size memory survives the calls: about one step per
            // interval beyond the free run, not a restart each.
            assert!(st1000.accepted < 1000 + 2 * st1.accepted, "{st1:?} {st1000:?}");
        });
    }

    #[test]
    fn diverging_system_fails_with_last_good_state() {
        with_both!(1, 1e-6, |s| {
            let fresh = s.clone();
            let (mut t, mut y) = (0.0, vec![1.0]);
            let r = s.integrate(&Blowup, &mut t, &mut y, 2.0, 100_000);
            // It gives up at the singularity (t = 1 up to the step it could
            // still resolve) and leaves the last accepted, finite state.
            assert!(matches!(r, Err(SolverError::StepTooSmall { .. })), "{r:?}");
            assert!((t - 1.0).abs() < 1e-3 && y[0].is_finite() && y[0] > 1e6, "t = {t}, {y:?}");
            // A bounded attempt count reports TooManySteps at a state it reached.
            let (mut s, mut t, mut y) = (fresh, 0.0, vec![1.0]);
            let r = s.integrate(&Blowup, &mut t, &mut y, 2.0, 20);
            assert!(matches!(r, Err(SolverError::TooManySteps { .. })), "{r:?}");
            assert!(
                t > 0.0 && t < 1.0 && (y[0] - 1.0 / (1.0 - t)).abs() < 1e-4 * y[0],
                "{t} {y:?}"
            );
        });
    }

    #[test]
    fn non_finite_start_is_reported_and_nothing_moves() {
        struct Nan;
        impl OdeSystem for Nan {
            fn rhs(&self, _t: f64, _y: &[f64], dy: &mut [f64]) {
                dy[0] = f64::NAN;
            }
        }
        with_both!(1, 1e-6, |s| {
            let (mut t, mut y) = (0.5, vec![1.0]);
            let r = s.integrate(&Nan, &mut t, &mut y, 1.0, 10);
            assert_eq!((r, t, y[0]), (Err(SolverError::NonFinite { t: 0.5 }), 0.5, 1.0));
        });
    }

    #[test]
    fn clone_and_memory_restore_the_integration_exactly() {
        with_both!(2, 1e-6, |s| {
            let (mut t, mut y) = (0.0, vec![1.0, 0.0]);
            s.integrate(&Oscillator, &mut t, &mut y, 1.0, 1000).unwrap();
            let (mut copy, mut restored) = (s.clone(), s.clone());
            restored.restart();
            restored.set_memory(&s.memory(), s.stats());
            assert_eq!(s.memory().len(), copy.memory().len());
            let (mut t1, mut y1, mut t2, mut y2) = (t, y.clone(), t, y.clone());
            s.integrate(&Oscillator, &mut t, &mut y, 2.0, 1000).unwrap();
            copy.integrate(&Oscillator, &mut t1, &mut y1, 2.0, 1000).unwrap();
            restored.integrate(&Oscillator, &mut t2, &mut y2, 2.0, 1000).unwrap();
            assert_eq!((t, &y, s.stats()), (t1, &y1, copy.stats()));
            assert_eq!((t, &y, s.stats()), (t2, &y2, restored.stats()));
        });
    }
}
