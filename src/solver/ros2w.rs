//! ROS2 as a W-method: a linearly implicit Rosenbrock scheme of order 2 for
//! any approximation `W` of the Jacobian, here only its stiff part
//! ([`OdeSystem::stiff_jacobian`]; for the fibre chains the axial
//! spring-dampers, [`crate::physics::axial`]), the rest explicit.
//!
//! Method: J. G. Verwer, E. J. Spee, J. G. Blom, W. Hundsdorfer, "A
//! second-order Rosenbrock method applied to photochemical dispersion
//! problems", SIAM J. Sci. Comput. 20 (1999). With `γ = 1 + 1/√2` and
//! `A ≈ ∂f/∂y`:
//!
//! ```text
//! (I − γ h A) k₁ = f(t, y) + γ h f_t
//! (I − γ h A) k₂ = f(t + h, y + h k₁) − 2 k₁ − γ h f_t
//! y₁ = y + (3/2) h k₁ + (1/2) h k₂
//! ```
//!
//! with `f_t = ∂f/∂t` from [`OdeSystem::time_derivative`] (zero when the
//! system does not provide it: the method stays of order 2, being a W-method
//! for the autonomous form, but a stiff forced component then costs steps).
//!
//! **Order for any `A`.** With `(I − γhA)⁻¹ v = v + γhA v + O(h²)`:
//! `k₁ = f + γhAf + O(h²)`, `f(y + h k₁) = f + h f′f + O(h²)`, so
//! `k₂ = −f + h f′f − 3γhAf + O(h²)` and
//! `y₁ = y + h f + (h²/2) f′f + O(h³)`: the `A` terms cancel whatever `A`
//! is, which is why `A` may leave terms out (checked in the tests with
//! `A = 0` and with `A = ∂f/∂y`).
//!
//! **Splitting.** On the stiff part (`A` exact there) the stability function
//! is `R(z) = (1 + (1 − 2γ) z + (γ² − 2γ + 1/2) z²)/(1 − γ z)²`, which is
//! L-stable (`R(∞) = (γ² − 2γ + 1/2)/γ² = 0` for `γ = 1 ± 1/√2`). On the
//! explicit rest (`A = 0` there) it is the two-stage explicit `1 + z + z²/2`
//! (Heun): stable on `[−2, 0]`, and on the imaginary axis growing like
//! `|R(iy)|² = 1 + y⁴/4`, a loss of `(hω)⁴/8` per step for an undamped mode
//! of frequency `ω` left explicit (~1e-6 at `hω = 0.05`).
//!
//! **Error, step, dense output.** The embedded first-order solution is the
//! linearly implicit Euler step `y + h k₁`: `est = (h/2)(k₁ + k₂)`, exponent
//! 1/2. `A` is evaluated at the start of every step (the branches of the
//! fibre law change it between steps); a rejected step refactorises only.
//! The stage matrices are reduced to the velocities ([`SecondOrder`]) when
//! the system names its position/velocity pairs. Dense output: the cubic
//! Hermite interpolant of `y, f(y), y₁, f(y₁)`; `f(y₁)` is the next step's
//! `f(t, y)`, so a step costs two evaluations of `f`.

use super::banded::{Banded, SecondOrder};
use super::stepping::{self, error_norm, hermite, Control, Method};
use super::{OdeSystem, Outcome, SolverError, Stats, Tolerance};

const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

/// Integrator state: tolerances, step-size memory, `A`, its factorisation
/// and the stage buffers.
#[derive(Clone, Debug, PartialEq)]
pub struct Ros2w {
    tol: Tolerance,
    ctl: Control,
    jac: Banded,
    lu: Banded,
    second: Option<SecondOrder>,
    structure_read: bool,
    /// `f(t, y)`, `f(t + h, y₁)`, the stages, `y₁` and scratch.
    f0: Vec<f64>,
    f1: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    y1: Vec<f64>,
    out: Vec<f64>,
    ft: Vec<f64>,
    factorisations: u64,
}

impl Ros2w {
    /// An integrator for `dim` states whose (stiff) Jacobian has the band
    /// `(kl, ku)`. Allocates here, never while stepping.
    pub fn new(dim: usize, tol: Tolerance, bandwidth: (usize, usize)) -> Self {
        let (kl, ku) = bandwidth;
        let v = || vec![0.0; dim];
        Self {
            tol,
            ctl: Control::default(),
            jac: Banded::new(dim, kl, ku),
            lu: Banded::new(dim, kl, ku),
            second: None,
            structure_read: false,
            f0: v(),
            f1: v(),
            k1: v(),
            k2: v(),
            y1: v(),
            out: v(),
            ft: v(),
            factorisations: 0,
        }
    }

    /// The step-size memory (`h`): what an FMU state keeps.
    pub fn memory(&self) -> Vec<f64> {
        vec![self.ctl.h]
    }

    /// Restores [`Self::memory`] and the counters.
    pub fn set_memory(&mut self, memory: &[f64], stats: Stats) {
        self.ctl.h = memory[0];
        self.ctl.stats = stats;
    }

    /// Work counters since construction.
    pub fn stats(&self) -> Stats {
        self.ctl.stats
    }

    /// LU factorisations since construction.
    pub fn factorisations(&self) -> u64 {
        self.factorisations
    }

    /// Forgets the step-size history.
    pub fn restart(&mut self) {
        self.ctl.h = 0.0;
    }

    /// Advances `y` from `*t` to exactly `t_end`, or stops just past the
    /// first sign change of a switching function ([`Outcome::Switched`]); as
    /// [`super::Dopri5::integrate`].
    pub fn integrate<S: OdeSystem>(
        &mut self,
        sys: &S,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        max_steps: u64,
    ) -> Result<Outcome, SolverError> {
        if !self.structure_read {
            self.structure_read = true;
            self.second = SecondOrder::for_system(sys, &self.jac);
        }
        let mut ctl = std::mem::take(&mut self.ctl);
        let r = stepping::integrate(self, &mut ctl, sys, t, y, t_end, max_steps);
        self.ctl = ctl;
        r
    }

    fn evaluate_jacobian<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64]) {
        self.jac.fill_zero();
        // Without one, A = 0: the method is then explicit (Heun).
        let _ = sys.stiff_jacobian(t, y, &mut self.jac);
        if !sys.time_derivative(t, y, &mut self.ft) {
            self.ft.fill(0.0);
        }
    }
}

impl Method for Ros2w {
    const EXPO: f64 = 0.5;

    fn begin<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], stats: &mut Stats) -> bool {
        sys.rhs(t, y, &mut self.f0);
        stats.rhs_evals += 1;
        self.evaluate_jacobian(sys, t, y);
        self.f0.iter().all(|v| v.is_finite())
    }

    fn initial_step<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], stats: &mut Stats) -> f64 {
        stepping::initial_step(
            sys,
            self.tol,
            Self::EXPO,
            t,
            y,
            &self.f0,
            &mut self.out,
            &mut self.f1,
            stats,
        )
    }

    fn try_step<S: OdeSystem>(
        &mut self,
        sys: &S,
        t: f64,
        y: &[f64],
        h: f64,
        stats: &mut Stats,
    ) -> f64 {
        let n = y.len();
        let alpha = 1.0 / (GAMMA * h);
        self.factorisations += 1;
        let factored = match &mut self.second {
            Some(reduced) => reduced.factor(&self.jac, alpha),
            None => {
                self.lu.assign_shifted(&self.jac, -1.0, alpha);
                self.lu.lu_factor()
            }
        };
        if factored.is_err() {
            return f64::INFINITY;
        }
        let (full, second) = (&self.lu, &mut self.second);
        // (αI − A) x = α b  ⇔  (I − γhA) x = b.
        let mut solve = |b: &mut [f64]| match second {
            Some(reduced) => reduced.solve(b),
            None => full.solve(b),
        };
        let (k1, k2, y1, f0, w, ft) = (
            &mut self.k1[..n],
            &mut self.k2[..n],
            &mut self.y1[..n],
            &self.f0[..n],
            &mut self.f1[..n],
            &self.ft[..n],
        );
        let gh = GAMMA * h;
        for i in 0..n {
            k1[i] = alpha * (f0[i] + gh * ft[i]);
        }
        solve(k1);
        for i in 0..n {
            y1[i] = y[i] + h * k1[i];
        }
        sys.rhs(t + h, y1, w);
        for i in 0..n {
            k2[i] = alpha * (w[i] - 2.0 * k1[i] - gh * ft[i]);
        }
        solve(k2);
        for i in 0..n {
            y1[i] = y[i] + h * (1.5 * k1[i] + 0.5 * k2[i]);
            w[i] = 0.5 * h * (k1[i] + k2[i]);
        }
        let err = error_norm(self.tol, w, y, y1);
        // `error_norm` is never NaN: a non-finite estimate is infinite.
        if err > 1.0 {
            stats.rhs_evals += 1;
            return err;
        }
        // f(y₁): dense output, and the next step's f(t, y).
        sys.rhs(t + h, y1, w);
        stats.rhs_evals += 2;
        if w.iter().all(|v| v.is_finite()) {
            err
        } else {
            f64::INFINITY
        }
    }

    fn end(&self) -> &[f64] {
        &self.y1
    }

    fn dense(&mut self, y: &[f64], h: f64, theta: f64) -> &[f64] {
        hermite(y, &self.f0, &self.y1, &self.f1, h, theta, &mut self.out);
        &self.out
    }

    fn advance<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], _stats: &mut Stats) -> bool {
        std::mem::swap(&mut self.f0, &mut self.f1);
        self.evaluate_jacobian(sys, t, y);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_systems::{Fall, Heat, Logistic, Oscillator};
    use super::*;

    /// Logistic growth with a chosen `A` (`a`: `A = a`, not the exact
    /// `1 − 2y`): a W-method keeps its order with any.
    struct WithA(f64);

    impl OdeSystem for WithA {
        fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
            Logistic.rhs(t, y, dy);
        }
        fn bandwidth(&self) -> Option<(usize, usize)> {
            Some((0, 0))
        }
        fn jacobian(&self, _t: f64, y: &[f64], jac: &mut Banded) -> bool {
            jac.set(0, 0, if self.0.is_nan() { 1.0 - 2.0 * y[0] } else { self.0 });
            true
        }
    }

    fn fixed_step_error(sys: &WithA, steps: usize) -> f64 {
        let mut m = Ros2w::new(1, Tolerance::uniform(1.0), (0, 0));
        let h = 1.0 / steps as f64;
        let (mut t, mut y, mut stats) = (0.0, vec![0.5], Stats::default());
        for _ in 0..steps {
            m.begin(sys, t, &y, &mut stats);
            m.try_step(sys, t, &y, h, &mut stats);
            y.copy_from_slice(m.end());
            t += h;
        }
        (y[0] - 1.0 / (1.0 + (-1.0f64).exp())).abs()
    }

    #[test]
    fn fixed_steps_converge_with_order_two_for_any_jacobian_approximation() {
        // A = 0 (explicit), a wrong constant, and the exact ∂f/∂y (NaN flag).
        for a in [0.0, -3.0, f64::NAN] {
            let sys = WithA(a);
            // h = 1/100: γhA = −0.05 for the wrong constant, asymptotic.
            let order = (fixed_step_error(&sys, 100) / fixed_step_error(&sys, 200)).log2();
            assert!((order - 2.0).abs() < 0.15, "A = {a}: observed order {order}");
        }
    }

    #[test]
    fn stiff_heat_equation_is_integrated_with_steps_bounded_by_accuracy() {
        // Spectral radius 1.6e5: implicit in everything (A exact), the
        // step follows the slow mode only; L-stability damps the rest.
        let sys = Heat { n: 199, jacobian: true };
        let (u0, rate) = sys.mode();
        let mut m = Ros2w::new(sys.n, Tolerance::uniform(1e-6), (1, 1));
        let (mut t, mut y) = (0.0, u0.clone());
        assert_eq!(m.integrate(&sys, &mut t, &mut y, 0.1, 100_000), Ok(Outcome::Reached));
        let decay = (-rate * 0.1).exp();
        let err = y.iter().zip(&u0).map(|(y, u)| (y - u * decay).abs()).fold(0.0, f64::max);
        let steps = m.stats().accepted as f64;
        // Contractive: the global error is within the sum of local errors.
        assert!(err < 2.0 * steps * 1e-6, "error {err} after {steps} steps");
        assert!(steps < 1000.0, "{steps} steps: an explicit method needs ~5e3");
    }

    #[test]
    fn unresolved_stiff_mode_is_damped_in_one_step() {
        // L-stability: y' = −1e8 (y − cos t) from y = 1 jumps onto the slow
        // manifold y ≈ cos t in a step of 0.1 (hλ = 1e7).
        struct Prothero;
        impl OdeSystem for Prothero {
            fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
                dy[0] = -1e8 * (y[0] - t.cos()) - t.sin();
            }
            fn bandwidth(&self) -> Option<(usize, usize)> {
                Some((0, 0))
            }
            fn jacobian(&self, _t: f64, _y: &[f64], jac: &mut Banded) -> bool {
                jac.set(0, 0, -1e8);
                true
            }
            fn time_derivative(&self, t: f64, _y: &[f64], ft: &mut [f64]) -> bool {
                ft[0] = -1e8 * t.sin() - t.cos();
                true
            }
        }
        let mut m = Ros2w::new(1, Tolerance::uniform(1e-5), (0, 0));
        let (mut t, mut y) = (0.0, vec![1.0]);
        assert_eq!(m.integrate(&Prothero, &mut t, &mut y, 2.0, 10_000), Ok(Outcome::Reached));
        assert!((y[0] - 2f64.cos()).abs() < 1e-4, "y(2) = {} vs {}", y[0], 2f64.cos());
        assert!(m.stats().accepted < 500, "{:?}", m.stats());
    }

    #[test]
    fn adaptive_error_follows_tolerance() {
        for tol in [1e-4, 1e-7] {
            let mut m = Ros2w::new(2, Tolerance::uniform(tol), (1, 1));
            let (mut t, mut y) = (0.0, vec![1.0, 0.0]);
            assert_eq!(
                m.integrate(&Oscillator, &mut t, &mut y, 5.0, 1_000_000),
                Ok(Outcome::Reached)
            );
            let err = (y[0] - 5f64.cos()).abs().max((y[1] + 5f64.sin()).abs());
            let steps = m.stats().accepted as f64;
            assert!(err < 2.0 * steps * tol, "tol {tol}: error {err} after {steps} steps");
        }
    }

    #[test]
    fn stops_just_past_a_switch_with_the_exact_state() {
        let mut m = Ros2w::new(2, Tolerance::uniform(1e-6), (1, 1));
        let (mut t, mut y) = (0.0, vec![1.0, 0.0]);
        let r = m.integrate(&Fall { on: true }, &mut t, &mut y, 3.0, 10_000);
        assert_eq!(r, Ok(Outcome::Switched));
        assert!(t >= 2f64.sqrt() && t - 2f64.sqrt() < 1e-9, "t = {t}");
        assert!(y[0] <= 0.0 && y[0] > -1e-9 && (y[1] + t).abs() < 1e-9);
    }
}
