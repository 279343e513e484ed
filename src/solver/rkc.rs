//! RKC: the stabilized explicit Runge–Kutta–Chebyshev method of order 2,
//! whose number of stages follows the spectral radius of `∂f/∂y`.
//!
//! Method: B. P. Sommeijer, L. F. Shampine, J. G. Verwer, "RKC: an explicit
//! solver for parabolic PDEs", J. Comput. Appl. Math. 88 (1997); the
//! recurrences and constants of their code `rkc.f`.
//!
//! **Stability polynomial.** With `T_j` the Chebyshev polynomials, damping
//! `ε = 2/13`, `w₀ = 1 + ε/s²`, `w₁ = T_s'(w₀)/T_s''(w₀)`,
//! `b_j = T_j''(w₀)/T_j'(w₀)²` (`b₀ = b₁ = b₂`), `a_j = 1 − b_j T_j(w₀)`:
//!
//! ```text
//! R_s(z) = a_s + b_s T_s(w₀ + w₁ z)
//! ```
//!
//! `R_s(z) = 1 + z + z²/2 + O(z³)` (order 2), and `|R_s(z)| ≤ 1` on the real
//! interval `[−β(s), 0]` with `β(s) = (w₀ + 1)/w₁ ≈ 0.653 s²`: the stable
//! step grows with the square of the stages, the work only linearly. The
//! damping `ε` keeps `|R_s| ≤ 1 − ε/3` inside (a narrow strip around the
//! real axis is then stable too), at a 1 % shorter interval.
//!
//! **Stages.** Three-term recurrence of the Chebyshev polynomials, each
//! stage consistent (`Y_j ≈ y(t + c_j h)`):
//!
//! ```text
//! Y₀ = y,  Y₁ = y + μ̃₁ h F₀,  μ̃₁ = b₁ w₁
//! Y_j = (1 − μ_j − ν_j) y + μ_j Y_{j−1} + ν_j Y_{j−2} + μ̃_j h F(Y_{j−1}) + γ̃_j h F₀
//! μ_j = 2 w₀ b_j/b_{j−1},  ν_j = −b_j/b_{j−2},  μ̃_j = 2 w₁ b_j/b_{j−1},  γ̃_j = −a_{j−1} μ̃_j
//! y₁ = Y_s
//! ```
//!
//! `T_j, T_j', T_j''` at `w₀` follow from `T_j = 2 w₀ T_{j−1} − T_{j−2}`
//! differentiated twice. Stage count: `s = 1 + ⌈√(1 + 1.54 h ρ)⌉`, `s ≥ 2`
//! (`1.54 ≈ 1/0.653`), for a spectral radius `ρ ≥ |λ|_max`.
//!
//! **Spectral radius.** With a system Jacobian: a Gershgorin bound of the
//! similarity-scaled banded Jacobian. For a second-order system
//! (positions `q`, velocities `v`, [`OdeSystem::velocity_of`]) `J =
//! [[0, I], [K, C]]` is scaled by `S = diag(1, σ)`, `σ = √max_v Σ|K_v·|`,
//! which makes the bound `max(σ, max_v Σ|C_v·| + Σ|K_v·|/σ)`: for the
//! fibre chains `≈ 4 b_s/m_p + 2 √(k_s/m_p)`, within 20 % of `|λ|_max`
//! (unscaled, the stiffness rows alone would give `4 k_s/m_p`, 500x too much).
//! Without a Jacobian: nonlinear power iteration on `f` (`rkc.f`), times
//! 1.2. Re-estimated every 25 steps, after a rejected step and at the start
//! of a call when 5 steps old (branches switch between calls).
//!
//! **Error and dense output.** `est = 0.8 (y − y₁) + 0.4 h (F₀ + F(y₁))`,
//! the local error of order 3 (`rkc.f`); `F(y₁)` is the next step's `F₀`.
//! Dense output: the cubic Hermite interpolant of `y, F₀, y₁, F(y₁)`.

use super::banded::Banded;
use super::stepping::{self, error_norm, hermite, Control, Method};
use super::{OdeSystem, Outcome, SolverError, Stats, Tolerance};

/// Damping `ε` of the stability polynomial.
const DAMPING: f64 = 2.0 / 13.0;
/// Most stages per step; the step is bounded so that this suffices.
const MAX_STAGES: usize = 250;
/// Accepted steps between spectral-radius estimates.
const REESTIMATE: u32 = 25;
/// At the start of a call, re-estimate when the estimate is this old.
const REESTIMATE_AT_CALL: u32 = 5;

/// Integrator state: tolerances, step-size memory, the spectral radius and
/// the stage buffers.
#[derive(Clone, Debug, PartialEq)]
pub struct Rkc {
    tol: Tolerance,
    ctl: Control,
    /// Spectral radius estimate and accepted steps since it was made
    /// (`u32::MAX`: none).
    rho: f64,
    age: u32,
    estimates: u64,
    /// `F₀ = f(t, y)` and `f(t + h, y₁)`.
    f0: Vec<f64>,
    f1: Vec<f64>,
    /// Stages `Y_{j−1}`, `Y_{j−2}`, `Y_j`, in a rotating order; `y₁` is
    /// `stages[y1]`.
    stages: [Vec<f64>; 3],
    y1: usize,
    out: Vec<f64>,
    /// Jacobian for the Gershgorin bound (`None`: power iteration).
    jac: Option<Banded>,
    is_velocity: Vec<bool>,
    structure_read: bool,
}

impl Rkc {
    /// An integrator for `dim` states whose Jacobian, if the system provides
    /// one, has the band `bandwidth`. Allocates here, never while stepping.
    pub fn new(dim: usize, tol: Tolerance, bandwidth: Option<(usize, usize)>) -> Self {
        let v = || vec![0.0; dim];
        Self {
            tol,
            ctl: Control::default(),
            rho: 0.0,
            age: u32::MAX,
            estimates: 0,
            f0: v(),
            f1: v(),
            stages: std::array::from_fn(|_| v()),
            y1: 2,
            out: v(),
            jac: bandwidth.map(|(kl, ku)| Banded::new(dim, kl, ku)),
            is_velocity: vec![false; dim],
            structure_read: false,
        }
    }

    /// The memory that, with the state, determines the next steps (`h`,
    /// the spectral radius and its age): what an FMU state keeps.
    pub fn memory(&self) -> Vec<f64> {
        vec![self.ctl.h, self.rho, f64::from(self.age)]
    }

    /// Restores [`Self::memory`] and the counters.
    pub fn set_memory(&mut self, memory: &[f64], stats: Stats) {
        (self.ctl.h, self.rho) = (memory[0], memory[1]);
        // An out-of-range age (corrupt bytes) only forces a new estimate.
        self.age = if (0.0..=f64::from(u32::MAX)).contains(&memory[2]) {
            memory[2] as u32
        } else {
            u32::MAX
        };
        self.ctl.stats = stats;
    }

    /// Work counters since construction (`rhs_evals` includes those of
    /// power iterations).
    pub fn stats(&self) -> Stats {
        self.ctl.stats
    }

    /// Spectral-radius estimates made since construction.
    pub fn estimates(&self) -> u64 {
        self.estimates
    }

    /// The current spectral-radius estimate (0 before the first step).
    pub fn spectral_radius(&self) -> f64 {
        self.rho
    }

    /// Forgets the step-size history.
    pub fn restart(&mut self) {
        self.ctl.h = 0.0;
        self.age = u32::MAX;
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
        let mut ctl = std::mem::take(&mut self.ctl);
        let r = stepping::integrate(self, &mut ctl, sys, t, y, t_end, max_steps);
        self.ctl = ctl;
        r
    }

    /// Number of stages for a step of size `h`.
    fn stages_for(&self, h: f64) -> usize {
        let s = 1.0 + (1.0 + 1.54 * h * self.rho).sqrt().ceil();
        (s as usize).clamp(2, MAX_STAGES)
    }

    fn estimate<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], stats: &mut Stats) {
        if !self.structure_read {
            self.structure_read = true;
            for i in 0..y.len() {
                if let Some(v) = sys.velocity_of(i).filter(|&v| v < y.len()) {
                    self.is_velocity[v] = true;
                }
            }
        }
        self.estimates += 1;
        self.age = 0;
        let gershgorin = match &mut self.jac {
            Some(jac) => {
                jac.fill_zero();
                sys.jacobian(t, y, jac).then(|| scaled_gershgorin(jac, &self.is_velocity))
            }
            None => None,
        };
        self.rho = match gershgorin {
            Some(rho) => rho,
            None => 1.2 * self.power_iteration(sys, t, y, stats),
        };
    }

    /// `rkc.f`'s nonlinear power iteration: `‖f(y + v) − f(y)‖/‖v‖` with `v`
    /// rescaled to a small perturbation, up to 50 iterations until two
    /// successive ratios agree within 1 %. Uses `out`, `f1`, `stages[0]`.
    fn power_iteration<S: OdeSystem>(
        &mut self,
        sys: &S,
        t: f64,
        y: &[f64],
        stats: &mut Stats,
    ) -> f64 {
        let n = y.len();
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let ynorm = norm(y);
        // Start from f itself (a smooth direction), else a fixed pattern.
        let (v, fv) = (&mut self.out, &mut self.f1);
        v.copy_from_slice(&self.f0);
        if norm(v) == 0.0 {
            v.iter_mut().enumerate().for_each(|(i, x)| *x = if i % 2 == 0 { 1.0 } else { -0.5 });
        }
        let scale = |v: &mut [f64], size: f64| {
            let nv = norm(v);
            v.iter_mut().for_each(|x| *x *= size / nv);
        };
        let size = if ynorm > 0.0 { ynorm * f64::EPSILON.sqrt() } else { f64::EPSILON.sqrt() };
        scale(v, size);
        let mut rho = 0.0;
        for _ in 0..50 {
            let probe = &mut self.stages[0];
            for i in 0..n {
                probe[i] = y[i] + v[i];
            }
            sys.rhs(t, probe, fv);
            stats.rhs_evals += 1;
            for i in 0..n {
                v[i] = fv[i] - self.f0[i];
            }
            let ratio = norm(v) / size;
            let converged = (ratio - rho).abs() <= 0.01 * ratio;
            rho = ratio;
            if converged || ratio == 0.0 {
                break;
            }
            scale(v, size);
        }
        rho
    }
}

/// Distinct mutable references to the buffers `i`, `j`, `k` (a permutation
/// of 0, 1, 2).
fn pick(
    s: &mut [Vec<f64>; 3],
    i: usize,
    j: usize,
    _k: usize,
) -> (&mut [f64], &mut [f64], &mut [f64]) {
    let [a, b, c] = s;
    match (i, j) {
        (0, 1) => (a, b, c),
        (0, _) => (a, c, b),
        (1, 0) => (b, a, c),
        (1, _) => (b, c, a),
        (_, 0) => (c, a, b),
        _ => (c, b, a),
    }
}

/// Gershgorin bound of `S⁻¹ J S` with `S = 1` on positions and `σ` on the
/// velocities (module docs).
fn scaled_gershgorin(jac: &Banded, is_velocity: &[bool]) -> f64 {
    let n = jac.dim();
    let (kl, ku) = jac.bandwidth();
    let columns = |i: usize| i.saturating_sub(kl)..=(i + ku).min(n - 1);
    let mut k_max: f64 = 0.0;
    for i in (0..n).filter(|&i| is_velocity[i]) {
        let k: f64 = columns(i).filter(|&j| !is_velocity[j]).map(|j| jac.get(i, j).abs()).sum();
        k_max = k_max.max(k);
    }
    let sigma = if k_max > 0.0 { k_max.sqrt() } else { 1.0 };
    let scale = |i: usize| if is_velocity[i] { sigma } else { 1.0 };
    (0..n)
        .map(|i| columns(i).map(|j| jac.get(i, j).abs() * scale(j) / scale(i)).sum::<f64>())
        .fold(0.0, f64::max)
}

impl Method for Rkc {
    const EXPO: f64 = 1.0 / 3.0;

    fn begin<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], stats: &mut Stats) -> bool {
        sys.rhs(t, y, &mut self.f0);
        stats.rhs_evals += 1;
        if !self.f0.iter().all(|v| v.is_finite()) {
            return false;
        }
        if self.age >= REESTIMATE_AT_CALL {
            self.estimate(sys, t, y, stats);
        }
        true
    }

    fn initial_step<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], stats: &mut Stats) -> f64 {
        let [probe, ..] = &mut self.stages;
        stepping::initial_step(
            sys,
            self.tol,
            Self::EXPO,
            t,
            y,
            &self.f0,
            probe,
            &mut self.f1,
            stats,
        )
    }

    fn max_step(&self) -> f64 {
        let s = (MAX_STAGES - 1) as f64;
        if self.rho > 0.0 {
            (s * s - 1.0) / (1.54 * self.rho)
        } else {
            f64::INFINITY
        }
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
        let s = self.stages_for(h);
        let sf = s as f64;
        let w0 = 1.0 + DAMPING / (sf * sf);
        let temp1 = w0 * w0 - 1.0;
        let temp2 = temp1.sqrt();
        let arg = sf * (w0 + temp2).ln();
        let w1 = arg.sinh() * temp1 / (arg.cosh() * sf * temp2 - w0 * arg.sinh());
        // b_{j−1}, b_{j−2}; T_{j−1}, T_{j−2} and their derivatives at w0.
        let (mut bjm1, mut bjm2) = (0.25 / (w0 * w0), 0.25 / (w0 * w0));
        let (mut zjm1, mut zjm2, mut dzjm1, mut dzjm2, mut d2zjm1, mut d2zjm2) =
            (w0, 1.0, 1.0, 0.0, 0.0, 0.0);
        let (f0, fj) = (&self.f0[..n], &mut self.f1[..n]);
        // Indices of Y_{j−1}, Y_{j−2}, Y_j in `stages`, rotated per stage.
        let (mut im1, mut im2, mut ij) = (0, 1, 2);
        // Stage 1.
        let mus = w1 * bjm1;
        let (yjm1, yjm2, _) = pick(&mut self.stages, im1, im2, ij);
        for i in 0..n {
            yjm2[i] = y[i];
            yjm1[i] = y[i] + h * mus * f0[i];
        }
        let (mut thjm1, mut thjm2) = (mus, 0.0);
        for _ in 2..=s {
            let zj = 2.0 * w0 * zjm1 - zjm2;
            let dzj = 2.0 * w0 * dzjm1 - dzjm2 + 2.0 * zjm1;
            let d2zj = 2.0 * w0 * d2zjm1 - d2zjm2 + 4.0 * dzjm1;
            let bj = d2zj / (dzj * dzj);
            let ajm1 = 1.0 - zjm1 * bjm1;
            let mu = 2.0 * w0 * bj / bjm1;
            let nu = -bj / bjm2;
            let mus = mu * w1 / w0;
            let (yjm1, yjm2, yj) = pick(&mut self.stages, im1, im2, ij);
            let (yjm1, yjm2, yj) = (&yjm1[..n], &yjm2[..n], &mut yj[..n]);
            sys.rhs(t + h * thjm1, yjm1, fj);
            for i in 0..n {
                yj[i] = mu * yjm1[i]
                    + nu * yjm2[i]
                    + (1.0 - mu - nu) * y[i]
                    + h * mus * (fj[i] - ajm1 * f0[i]);
            }
            let thj = mu * thjm1 + nu * thjm2 + mus * (1.0 - ajm1);
            // Y_{j−2} ← Y_{j−1} ← Y_j; the old Y_{j−2} takes the next Y_j.
            (im2, im1, ij) = (im1, ij, im2);
            (thjm2, thjm1) = (thjm1, thj);
            (bjm2, bjm1) = (bjm1, bj);
            (zjm2, zjm1, dzjm2, dzjm1, d2zjm2, d2zjm1) = (zjm1, zj, dzjm1, dzj, d2zjm1, d2zj);
        }
        self.y1 = im1;
        let y1 = &self.stages[self.y1][..n];
        sys.rhs(t + h, y1, &mut self.f1);
        stats.rhs_evals += s as u64;
        let est = &mut self.out[..n];
        for i in 0..n {
            est[i] = 0.8 * (y[i] - y1[i]) + 0.4 * h * (self.f0[i] + self.f1[i]);
        }
        let err = error_norm(self.tol, est, y, y1);
        if y1.iter().all(|v| v.is_finite()) {
            err
        } else {
            f64::INFINITY
        }
    }

    fn end(&self) -> &[f64] {
        &self.stages[self.y1]
    }

    fn dense(&mut self, y: &[f64], h: f64, theta: f64) -> &[f64] {
        hermite(y, &self.f0, &self.stages[self.y1], &self.f1, h, theta, &mut self.out);
        &self.out
    }

    fn advance<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], stats: &mut Stats) -> bool {
        std::mem::swap(&mut self.f0, &mut self.f1);
        self.age = self.age.saturating_add(1);
        if self.age >= REESTIMATE {
            self.estimate(sys, t, y, stats);
        }
        self.f0.iter().all(|v| v.is_finite())
    }

    fn rejected<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], stats: &mut Stats) {
        // A rejection may mean the estimate is too low (instability).
        if self.age > 0 {
            self.estimate(sys, t, y, stats);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_systems::{Fall, Heat, Logistic, Oscillator};
    use super::*;

    /// Global error at t = 1 of `steps` fixed steps with `s` stages.
    fn fixed_step_error(steps: usize, s_target: usize) -> f64 {
        let mut m = Rkc::new(1, Tolerance::uniform(1.0), None);
        let h = 1.0 / steps as f64;
        // A spectral radius that makes stages_for(h) = s_target.
        m.rho = (((s_target - 1) as f64).powi(2) - 1.0) / (1.54 * h) * 0.999;
        assert_eq!(m.stages_for(h), s_target);
        m.age = 0; // keep this ρ: no estimate in `begin`
        let (mut t, mut y, mut stats) = (0.0, vec![0.5], Stats::default());
        for _ in 0..steps {
            m.begin(&Logistic, t, &y, &mut stats);
            m.try_step(&Logistic, t, &y, h, &mut stats);
            y.copy_from_slice(m.end());
            t += h;
        }
        (y[0] - 1.0 / (1.0 + (-1.0f64).exp())).abs()
    }

    #[test]
    fn fixed_steps_converge_with_order_two_for_any_stage_count() {
        for s in [2, 5, 17] {
            let order = (fixed_step_error(20, s) / fixed_step_error(40, s)).log2();
            assert!((order - 2.0).abs() < 0.15, "{s} stages: observed order {order}");
        }
    }

    #[test]
    fn stability_polynomial_is_bounded_on_its_real_interval() {
        // R_s(z) for y' = λy, one step from y = 1: |R| <= 1 on [−β(s), 0],
        // β ≈ 0.653 s², and second order at the origin.
        for s in [2usize, 3, 9, 40] {
            let mut m = Rkc::new(1, Tolerance::uniform(1.0), None);
            let beta = 0.653 * (s * s) as f64 * (1.0 - 1.0 / (s * s) as f64).max(0.5);
            let h = 1.0;
            m.rho = (((s - 1) as f64).powi(2) - 1.0).max(0.0) / 1.54 * 0.999;
            assert_eq!(m.stages_for(h), s);
            m.age = 0; // keep this ρ: no estimate in `begin`
            struct Linear(f64);
            impl OdeSystem for Linear {
                fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
                    dy[0] = self.0 * y[0];
                }
            }
            let mut stats = Stats::default();
            for k in 1..=200 {
                let z = -beta * k as f64 / 200.0;
                m.begin(&Linear(z), 0.0, &[1.0], &mut stats);
                m.try_step(&Linear(z), 0.0, &[1.0], h, &mut stats);
                assert!(m.end()[0].abs() <= 1.0, "s = {s}, z = {z}: R = {}", m.end()[0]);
            }
            let z: f64 = -1e-3;
            m.begin(&Linear(z), 0.0, &[1.0], &mut stats);
            m.try_step(&Linear(z), 0.0, &[1.0], h, &mut stats);
            let taylor = 1.0 + z + z * z / 2.0;
            assert!((m.end()[0] - taylor).abs() < 1e-9, "s = {s}: not of order 2 at 0");
        }
    }

    #[test]
    fn stiff_heat_equation_is_stable_and_accurate_with_few_stages_per_stiffness() {
        // 200 points: spectral radius 4/Δx² = 1.6e5; an explicit method with
        // a stability interval of ~3 would need ~5e4 steps over 1 s.
        for jacobian in [true, false] {
            let sys = Heat { n: 199, jacobian };
            let (u0, rate) = sys.mode();
            let mut m = Rkc::new(sys.n, Tolerance::uniform(1e-6), sys.bandwidth());
            let (mut t, mut y) = (0.0, u0.clone());
            assert_eq!(m.integrate(&sys, &mut t, &mut y, 0.1, 100_000), Ok(Outcome::Reached));
            let decay = (-rate * 0.1).exp();
            let err = y.iter().zip(&u0).map(|(y, u)| (y - u * decay).abs()).fold(0.0, f64::max);
            // Contractive: the global error is within the sum of local errors.
            let steps = m.stats().accepted as f64;
            assert!(err < 2.0 * steps * 1e-6, "jacobian {jacobian}: error {err}, {steps} steps");
            let rho = 4.0 / (sys.dx() * sys.dx());
            // Gershgorin is exact here; the power iteration within 1.2 x 1 %.
            assert!(m.spectral_radius() >= 0.99 * rho && m.spectral_radius() <= 1.25 * rho);
            let s = m.stats();
            assert!(s.accepted < 200, "jacobian {jacobian}: {} steps", s.accepted);
            assert!(s.rhs_evals < 20_000, "jacobian {jacobian}: {} evaluations", s.rhs_evals);
        }
    }

    #[test]
    fn adaptive_error_follows_tolerance() {
        for tol in [1e-4, 1e-7] {
            let mut m = Rkc::new(2, Tolerance::uniform(tol), None);
            let (mut t, mut y) = (0.0, vec![1.0, 0.0]);
            assert_eq!(
                m.integrate(&Oscillator, &mut t, &mut y, 5.0, 1_000_000),
                Ok(Outcome::Reached)
            );
            assert_eq!(t, 5.0);
            let err = (y[0] - 5f64.cos()).abs().max((y[1] + 5f64.sin()).abs());
            // The problem does not expand errors: the global error is at most
            // the sum of the local ones, each within tol (estimated).
            let steps = m.stats().accepted as f64;
            assert!(err < 2.0 * steps * tol, "tol {tol}: error {err} after {steps} steps");
        }
    }

    #[test]
    fn stops_just_past_a_switch_with_the_exact_state() {
        // x = 1 − t²/2: quadratic, integrated and interpolated exactly.
        let mut m = Rkc::new(2, Tolerance::uniform(1e-6), None);
        let (mut t, mut y) = (0.0, vec![1.0, 0.0]);
        let r = m.integrate(&Fall { on: true }, &mut t, &mut y, 3.0, 10_000);
        assert_eq!(r, Ok(Outcome::Switched));
        assert!(t >= 2f64.sqrt() && t - 2f64.sqrt() < 1e-9, "t = {t}");
        assert!(y[0] <= 0.0 && y[0] > -1e-9 && (y[1] + t).abs() < 1e-9);
    }
}
