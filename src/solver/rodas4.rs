//! RODAS: a stiffly accurate, L-stable Rosenbrock method of order 4 with an
//! embedded order-3 error estimate, for stiff systems with a banded Jacobian.
//!
//! Method and coefficients: E. Hairer, G. Wanner, *Solving Ordinary
//! Differential Equations II*, 2nd ed., sec. IV.7, as set by subroutine
//! `ROCOE` (METH = 1) of Hairer's Fortran code `rodas.f`
//! (<http://www.unige.ch/~hairer/prog/stiff/rodas.f>); the same values appear
//! as `Rodas4` in KPP's Rosenbrock integrator (Sandu et al.). With
//! `J = ∂f/∂y`, `f_t = ∂f/∂t` at `(t_0, y_0)`, stage `i = 1..6` solves
//!
//! ```text
//! (I/(hγ) − J) k_i = f(t_0 + c_i h, y_0 + Σ_{j<i} a_ij k_j) + Σ_{j<i} (c_ij/h) k_j + h d_i f_t
//! ```
//!
//! with `a_6j = a_5j`, `a_65 = 1`, `c_5 = c_6 = 1`, `d_5 = d_6 = 0`. The
//! method is stiffly accurate: `y_1 = y_0 + Σ_j a_5j k_j + k_5 + k_6` is the
//! argument of stage 6 plus `k_6`, and the embedded order-3 solution is that
//! argument, so `k_6` is the error estimate.
//!
//! Step-size control as in `rodas.f`: `h_new = h / clamp(err^{1/4}/0.9, 1/6, 5)`
//! and, after the first accepted step, the smaller of that and Gustafsson's
//! predictive proposal `h_new = 0.9 h (h/h_acc) (err_acc/err²)^{1/4}`
//! (K. Gustafsson, ACM TOMS 20, 1994; Hairer–Wanner sec. IV.8), with
//! `h_acc`, `err_acc` the previous accepted step and its error.
//!
//! Per attempted step: one Jacobian (analytic from [`OdeSystem::jacobian`],
//! else banded forward differences with Curtis–Powell–Reid column grouping,
//! `kl + ku + 1` evaluations), `f_t` (from [`OdeSystem::time_derivative`], else
//! one forward difference), one banded LU of `I/(hγ) − J`, six solves and six
//! evaluations of `f`. A rejected step keeps `J`, `f_t` and `f(t_0, y_0)`
//! (same point) and only refactorises. The Jacobian is not reused across
//! accepted steps: RODAS is not a W-method, its order needs the exact `J`.
//!
//! A second-order system that names its position/velocity pairs
//! ([`OdeSystem::velocity_of`]) and their band ([`OdeSystem::reduced_bandwidth`])
//! gets its stage matrices reduced to the velocities ([`SecondOrder`]): for
//! the fibre chains half the dimension and a (3, 3) band instead of a (7, 12)
//! one (the cost of both: `benches/nalgebra_lu/measured.md`). Its Jacobian is
//! then the accelerations' `K = ∂v̇/∂q`, `C = ∂v̇/∂v` from
//! [`OdeSystem::accelerations`] (else gathered from the full one): the full
//! `J` is never formed.

use super::second_order::SecondOrder;
use super::stepping::{Method, Stepper, FAC_MIN, SAFETY};
use super::{OdeSystem, Stats, Tolerance};
use crate::banded::Banded;

const GAMMA: f64 = 0.25;
const C2: f64 = 0.386;
const C3: f64 = 0.21;
const C4: f64 = 0.63;
const D1: f64 = 0.25;
const D2: f64 = -0.1043;
const D3: f64 = 0.1035;
const D4: f64 = -0.362_000_000_000_002_3e-1;
const A21: f64 = 0.1544e1;
const A31: f64 = 0.946_678_528_081_582_6;
const A32: f64 = 0.255_701_169_898_328_4;
const A41: f64 = 0.331_482_518_706_852_1e1;
const A42: f64 = 0.289_612_401_597_220_1e1;
const A43: f64 = 0.998_641_913_997_781_7;
const A51: f64 = 0.122_122_450_922_664_1e1;
const A52: f64 = 0.601_913_448_128_862_9e1;
const A53: f64 = 0.125_370_833_293_208_7e2;
const A54: f64 = -0.687_886_036_105_895;
const C21: f64 = -0.56688e1;
const C31: f64 = -0.243_009_335_683_387_5e1;
const C32: f64 = -0.206_359_915_709_191_5;
const C41: f64 = -0.107_352_905_815_137_5;
const C42: f64 = -0.959_456_225_102_335_5e1;
const C43: f64 = -0.204_702_861_480_961_6e2;
const C51: f64 = 0.749_644_331_396_764_7e1;
const C52: f64 = -0.102_468_043_146_435_2e2;
const C53: f64 = -0.339_999_035_281_990_5e2;
const C54: f64 = 0.117_089_089_320_616e2;
const C61: f64 = 0.808_324_679_592_152_2e1;
const C62: f64 = -0.798_113_298_806_489_3e1;
const C63: f64 = -0.315_215_943_287_437_1e2;
const C64: f64 = 0.163_193_054_312_313_6e2;
const C65: f64 = -0.605_881_823_883_405_4e1;
/// Dense output (`rodas.f`, `CONTRO`, order 3):
/// `y(θ) = (1 − θ) y_0 + θ (y_1 + (1 − θ) (Σ d2_j k_j + θ Σ d3_j k_j))`.
const D21: f64 = 0.101_262_350_834_458_6e2;
const D22: f64 = -0.748_799_587_761_016_7e1;
const D23: f64 = -0.348_009_186_155_574_7e2;
const D24: f64 = -0.799_277_170_756_882_3e1;
const D25: f64 = 0.102_513_772_329_566_2e1;
const D31: f64 = -0.676_280_339_280_125_3;
const D32: f64 = 0.608_771_465_168_001_5e1;
const D33: f64 = 0.164_308_432_089_247_8e2;
const D34: f64 = 0.247_672_251_141_838_6e2;
const D35: f64 = -0.659_438_912_571_687_2e1;

/// Largest `h_new/h` per step (`rodas.f` default); the smallest is [`FAC_MIN`].
const FAC_MAX: f64 = 6.0;
/// Error exponent `1/(q + 1)` for the order-3 estimate.
const EXPO: f64 = 0.25;

/// Rodas4 on the step loop of [`Stepper`].
pub type Rodas4 = Stepper<Rodas4Method>;

impl Rodas4 {
    /// An integrator for `dim` states whose Jacobian has `kl` sub- and `ku`
    /// superdiagonals (`(dim − 1, dim − 1)` for a dense one). Allocates here,
    /// never while stepping. Its `integrate` panics if the system's band
    /// exceeds this one.
    pub fn new(dim: usize, tol: Tolerance, bandwidth: (usize, usize)) -> Self {
        Stepper::with(Rodas4Method::new(dim, tol, bandwidth))
    }
}

/// The method's part: tolerances, Gustafsson's controller memory, Jacobian,
/// LU and stage buffers.
#[derive(Clone, Debug, PartialEq)]
pub struct Rodas4Method {
    tol: Tolerance,
    /// Last accepted step and its error, for Gustafsson's controller
    /// (`h_acc = 0`: none yet).
    h_acc: f64,
    err_acc: f64,
    jac: Banded,
    lu: Banded,
    k: [Vec<f64>; 6],
    /// `f(t_0, y_0)` and `∂f/∂t` at the start of the step.
    f0: Vec<f64>,
    ft: Vec<f64>,
    /// Stage argument, finally `y_1`.
    stage: Vec<f64>,
    /// `f` at the stage, then the right-hand side of the linear solve.
    work: Vec<f64>,
    /// Increments of the finite-difference Jacobian.
    delta: Vec<f64>,
    /// The dense output's sums of the last step ([`Self::interpolate`]),
    /// and whether they are formed.
    c3: Vec<f64>,
    c4: Vec<f64>,
    dense_ready: bool,
    /// The reduced linear solver of a second-order system
    /// ([`OdeSystem::velocity_of`]), read on the first call.
    second: Option<SecondOrder>,
    structure_read: bool,
    /// Whether `jac` and `ft` belong to the point `f0` was evaluated at (a
    /// rejected step keeps them).
    fresh: bool,
}

impl Method for Rodas4Method {
    const ERROR_EXPONENT: f64 = EXPO;
    const REJECT_EXPONENT: f64 = EXPO;
    const MEMORY_LEN: usize = 2;

    fn tolerance(&self) -> Tolerance {
        self.tol
    }

    fn begin<S: OdeSystem>(&mut self, sys: &S) -> &mut [f64] {
        if let Some((kl, ku)) = sys.bandwidth() {
            let (skl, sku) = self.jac.bandwidth();
            let n1 = self.f0.len().saturating_sub(1);
            let fits = kl.min(n1) <= skl && ku.min(n1) <= sku;
            assert!(fits, "system band {:?} exceeds the solver's {:?}", (kl, ku), (skl, sku));
        }
        if !self.structure_read {
            self.structure_read = true;
            self.second = SecondOrder::for_system(sys, self.f0.len());
        }
        // The right-hand side may have changed since the last call (inputs,
        // parameters, branches): evaluate everything at the start point afresh.
        self.fresh = false;
        &mut self.f0
    }

    fn slope_and_scratch(&mut self) -> (&[f64], &mut [f64], &mut [f64]) {
        (&self.f0, &mut self.stage, &mut self.work)
    }

    fn try_step(
        &mut self,
        sys: &impl OdeSystem,
        t: f64,
        y: &[f64],
        h: f64,
        g_end: &mut [f64],
        st: &mut Stats,
    ) -> f64 {
        if !self.fresh {
            self.prepare(sys, t, y, st);
            self.fresh = true;
        }
        let err = stages(self, sys, t, y, h, st);
        if err <= 1.0 {
            sys.switches(t + h, &self.stage, g_end);
        }
        err
    }

    fn propose(&mut self, h: f64, err: f64) -> f64 {
        let mut fac = (err.powf(EXPO) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
        if self.h_acc > 0.0 {
            // Gustafsson: the error trend of the last two accepted steps.
            let err2 = err * err / self.err_acc;
            let gus =
                (self.h_acc / h * err2.powf(EXPO) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            fac = fac.max(gus);
        }
        self.h_acc = h;
        self.err_acc = err.max(1e-2);
        h / fac
    }

    fn end(&self) -> &[f64] {
        &self.stage
    }

    fn dense(&mut self, y: &[f64], _h: f64, theta: f64) -> &[f64] {
        self.interpolate(y, theta, None);
        &self.work
    }

    fn dense_at(&mut self, y: &[f64], _h: f64, theta: f64, states: &[usize]) -> &[f64] {
        self.interpolate(y, theta, Some(states));
        &self.work
    }

    fn advance(&mut self) -> Option<&mut [f64]> {
        self.fresh = false;
        Some(&mut self.f0)
    }

    fn memory(&self) -> Vec<f64> {
        vec![self.h_acc, self.err_acc]
    }

    fn set_memory(&mut self, memory: &[f64]) {
        (self.h_acc, self.err_acc) = (memory[0], memory[1]);
    }

    fn restart(&mut self) {
        self.h_acc = 0.0;
        self.err_acc = 1e-2;
    }
}

impl Rodas4Method {
    fn new(dim: usize, tol: Tolerance, bandwidth: (usize, usize)) -> Self {
        let (kl, ku) = bandwidth;
        let v = || vec![0.0; dim];
        Self {
            tol,
            h_acc: 0.0,
            err_acc: 1e-2,
            jac: Banded::new(dim, kl, ku),
            // The LU's U needs kl + ku superdiagonals: Banded reserves them.
            lu: Banded::new(dim, kl, ku),
            k: std::array::from_fn(|_| v()),
            f0: v(),
            ft: v(),
            stage: v(),
            work: v(),
            delta: v(),
            c3: v(),
            c4: v(),
            dense_ready: false,
            second: None,
            structure_read: false,
            fresh: false,
        }
    }

    /// With `f0 = f(t, y)`: the Jacobian (for a reduced system the
    /// accelerations' `K`, `C`, from [`OdeSystem::accelerations`] or gathered
    /// from the full one) and `∂f/∂t` at `(t, y)`, from the system if it
    /// provides them, else by finite differences.
    fn prepare<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], stats: &mut Stats) {
        let reduced = self.second.as_mut();
        if !reduced.is_some_and(|r| sys.accelerations(t, y, &mut r.accelerations())) {
            self.jac.fill_zero();
            if !sys.jacobian(t, y, &mut self.jac) {
                self.numerical_jacobian(sys, t, y, stats);
            }
            if let Some(reduced) = &mut self.second {
                reduced.gather(&self.jac);
            }
        }
        if sys.time_derivative(t, y, &mut self.ft) {
            return;
        }
        // Forward difference in t (rodas.f): δ = sqrt(u · max(1e-5, |t|)).
        // Its O(δ) error limits the global accuracy to ~1e-11 (measured on
        // the order test problem).
        let dt = (t + (f64::EPSILON * t.abs().max(1e-5)).sqrt()) - t;
        sys.rhs(t + dt, y, &mut self.ft);
        stats.rhs_evals += 1;
        for (ft, f0) in self.ft.iter_mut().zip(&self.f0) {
            *ft = (*ft - f0) / dt;
        }
    }

    /// Banded forward differences of `f` around `f0 = f(t, y)`. Columns
    /// `kl + ku + 1` apart touch disjoint rows, so one evaluation perturbs a
    /// whole group of them (Curtis, Powell & Reid, IMA J. Appl. Math. 13,
    /// 1974). Increment `sqrt(u · max(1e-5, |y_j|))` as in `rodas.f`.
    fn numerical_jacobian<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64], stats: &mut Stats) {
        let n = y.len();
        let (kl, ku) = self.jac.bandwidth();
        let groups = (kl + ku + 1).min(n);
        let s = &mut self.stage;
        s.copy_from_slice(y);
        for g in 0..groups {
            for j in (g..n).step_by(groups) {
                let d = (f64::EPSILON * y[j].abs().max(1e-5)).sqrt();
                s[j] = y[j] + d;
                self.delta[j] = s[j] - y[j];
            }
            sys.rhs(t, s, &mut self.work);
            stats.rhs_evals += 1;
            for j in (g..n).step_by(groups) {
                s[j] = y[j];
                let inv = 1.0 / self.delta[j];
                for i in j.saturating_sub(ku)..=(j + kl).min(n - 1) {
                    self.jac.set(i, j, (self.work[i] - self.f0[i]) * inv);
                }
            }
        }
    }

    /// The state at `t + θh` of the step just taken from `y` (to `y_1` in
    /// `stage`, stages in `k`), into `work` (`rodas.f`, `CONTRO`). The
    /// θ-independent sums `Σ d2_j k_j`, `Σ d3_j k_j` are formed once a step,
    /// at the first call: locating a switch evaluates many θ. Only the
    /// components `states` when given.
    fn interpolate(&mut self, y: &[f64], theta: f64, states: Option<&[usize]>) {
        let n = y.len();
        if !self.dense_ready {
            self.dense_ready = true;
            let [k1, k2, k3, k4, k5, _] = self.k.each_ref().map(|k| &k[..n]);
            let (c3, c4) = (&mut self.c3[..n], &mut self.c4[..n]);
            for i in 0..n {
                c3[i] = D21 * k1[i] + D22 * k2[i] + D23 * k3[i] + D24 * k4[i] + D25 * k5[i];
                c4[i] = D31 * k1[i] + D32 * k2[i] + D33 * k3[i] + D34 * k4[i] + D35 * k5[i];
            }
        }
        let (out, y1) = (&mut self.work[..n], &self.stage[..n]);
        let (c3, c4) = (&self.c3[..n], &self.c4[..n]);
        let th1 = 1.0 - theta;
        let at = |i: usize| th1 * y[i] + theta * (y1[i] + th1 * (c3[i] + theta * c4[i]));
        match states {
            Some(states) => states.iter().for_each(|&i| out[i] = at(i)),
            None => out.iter_mut().enumerate().for_each(|(i, o)| *o = at(i)),
        }
    }
}

crate::simd::multiversion! {
/// One step of size `h` from `(t, y)` with `f0`, `jac` and `ft` of `m` at
/// that point, in the versions of [`crate::simd`]. Leaves `y_1` in `stage`
/// and returns the scaled RMS error estimate (not finite when `y_1` or the
/// estimate is not, or when `I/(hγ) − J` is singular).
fn stages<S: OdeSystem>(
    m: &mut Rodas4Method,
    sys: &S,
    t: f64,
    y: &[f64],
    h: f64,
    st: &mut Stats,
) -> f64 {
    m.dense_ready = false;
    let alpha = 1.0 / (h * GAMMA);
    let factored = match &mut m.second {
        Some(reduced) => reduced.factor(alpha),
        None => {
            m.lu.assign_shifted(&m.jac, -1.0, alpha);
            m.lu.lu_factor()
        }
    };
    if factored.is_err() {
        return f64::INFINITY;
    }
    st.rhs_evals += 5;
    let n = y.len();
    let [k1, k2, k3, k4, k5, k6] = m.k.each_mut().map(|k| &mut k[..n]);
    let (s, w, f0, ft) =
        (&mut m.stage[..n], &mut m.work[..n], &m.f0[..n], &m.ft[..n]);
    let (full, second) = (&m.lu, &mut m.second);
    let mut solve = |b: &mut [f64]| match second {
        Some(reduced) => reduced.solve(b),
        None => full.solve(b),
    };
    let hi = 1.0 / h;
    // Stage 1.
    for i in 0..n {
        k1[i] = f0[i] + h * D1 * ft[i];
    }
    solve(k1);
    // Stage 2.
    for i in 0..n {
        s[i] = y[i] + A21 * k1[i];
    }
    sys.rhs(t + C2 * h, s, w);
    for i in 0..n {
        k2[i] = w[i] + hi * C21 * k1[i] + h * D2 * ft[i];
    }
    solve(k2);
    // Stage 3.
    for i in 0..n {
        s[i] = y[i] + A31 * k1[i] + A32 * k2[i];
    }
    sys.rhs(t + C3 * h, s, w);
    for i in 0..n {
        k3[i] = w[i] + hi * (C31 * k1[i] + C32 * k2[i]) + h * D3 * ft[i];
    }
    solve(k3);
    // Stage 4.
    for i in 0..n {
        s[i] = y[i] + A41 * k1[i] + A42 * k2[i] + A43 * k3[i];
    }
    sys.rhs(t + C4 * h, s, w);
    for i in 0..n {
        k4[i] = w[i] + hi * (C41 * k1[i] + C42 * k2[i] + C43 * k3[i]) + h * D4 * ft[i];
    }
    solve(k4);
    // Stage 5 (c_5 = 1, d_5 = 0).
    for i in 0..n {
        s[i] = y[i] + A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i];
    }
    sys.rhs(t + h, s, w);
    for i in 0..n {
        k5[i] = w[i] + hi * (C51 * k1[i] + C52 * k2[i] + C53 * k3[i] + C54 * k4[i]);
    }
    solve(k5);
    // Stage 6: its argument is the embedded solution.
    for i in 0..n {
        s[i] += k5[i];
    }
    sys.rhs(t + h, s, w);
    for i in 0..n {
        k6[i] =
            w[i] + hi * (C61 * k1[i] + C62 * k2[i] + C63 * k3[i] + C64 * k4[i] + C65 * k5[i]);
    }
    solve(k6);
    let mut sum = 0.0;
    for i in 0..n {
        s[i] += k6[i];
        let scale = m.tol.atol + m.tol.rtol * y[i].abs().max(s[i].abs());
        sum += (k6[i] / scale) * (k6[i] / scale);
    }
    let err = (sum / n as f64).sqrt();
    if s.iter().all(|v| v.is_finite()) {
        err
    } else {
        f64::INFINITY
    }
}
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::Dopri5;

    /// Nonlinear, non-autonomous, with the exact solution `(sin t, cos t)`:
    /// `f = (y2 + y1² − sin² t, −y1 + y1 y2 − sin t cos t)`.
    struct Manufactured;
    impl OdeSystem for Manufactured {
        fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
            let (s, c) = t.sin_cos();
            dy[0] = y[1] + y[0] * y[0] - s * s;
            dy[1] = -y[0] + y[0] * y[1] - s * c;
        }
        fn bandwidth(&self) -> Option<(usize, usize)> {
            Some((1, 1))
        }
        fn jacobian(&self, _t: f64, y: &[f64], jac: &mut Banded) -> bool {
            jac.set(0, 0, 2.0 * y[0]);
            jac.set(0, 1, 1.0);
            jac.set(1, 0, -1.0 + y[1]);
            jac.set(1, 1, y[0]);
            true
        }
        fn time_derivative(&self, t: f64, _y: &[f64], ft: &mut [f64]) -> bool {
            let (s, c) = t.sin_cos();
            ft[0] = -2.0 * s * c;
            ft[1] = s * s - c * c;
            true
        }
    }

    /// Robertson's chemical kinetics (Hairer–Wanner II, sec. IV.1, eq. 1.3).
    struct Robertson {
        analytic: bool,
    }
    impl OdeSystem for Robertson {
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
            dy[2] = 3e7 * y[1] * y[1];
            dy[1] = -dy[0] - dy[2];
        }
        fn jacobian(&self, _t: f64, y: &[f64], jac: &mut Banded) -> bool {
            if !self.analytic {
                return false;
            }
            // Rows of y1' and y3'; y2' = −y1' − y3'.
            let first = [-0.04, 1e4 * y[2], 1e4 * y[1]];
            let third = [0.0, 6e7 * y[1], 0.0];
            for (j, (a, c)) in first.iter().zip(&third).enumerate() {
                jac.set(0, j, *a);
                jac.set(2, j, *c);
                jac.set(1, j, -a - c);
            }
            true
        }
    }

    /// A stiff banded reaction–diffusion chain with a time-dependent source:
    /// `f_i = κ (y_{i−1} − 2 y_i + y_{i+1}) − y_i³ + sin(t + i)` (zero ends).
    struct Chain {
        kappa: f64,
    }
    impl OdeSystem for Chain {
        fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
            let n = y.len();
            for i in 0..n {
                let l = if i > 0 { y[i - 1] } else { 0.0 };
                let r = if i + 1 < n { y[i + 1] } else { 0.0 };
                dy[i] = self.kappa * (l - 2.0 * y[i] + r) - y[i].powi(3) + (t + i as f64).sin();
            }
        }
        fn bandwidth(&self) -> Option<(usize, usize)> {
            Some((1, 1))
        }
    }

    fn fixed_step_error(n: usize) -> f64 {
        let mut s = Rodas4Method::new(2, Tolerance::uniform(1.0), (1, 1));
        let (mut t, mut y, mut stats) = (0.0, vec![0.0, 1.0], Stats::default());
        let h = 1.0 / n as f64;
        for _ in 0..n {
            Manufactured.rhs(t, &y, &mut s.f0);
            s.prepare(&Manufactured, t, &y, &mut stats);
            stages(&mut s, &Manufactured, t, &y, h, &mut stats);
            y.copy_from_slice(&s.stage);
            t += h;
        }
        ((y[0] - 1f64.sin()).powi(2) + (y[1] - 1f64.cos()).powi(2)).sqrt()
    }

    #[test]
    fn fixed_steps_converge_with_order_four() {
        // Halving h divides the global error of a 4th-order method by 2^4
        // (measured: 4.94, 4.91, 4.47 from h = 1/5 to 1/20, then 4.03, 3.94).
        for n in [40, 80] {
            let order = (fixed_step_error(n) / fixed_step_error(2 * n)).log2();
            assert!((order - 4.0).abs() < 0.3, "h = 1/{n}: observed order {order}");
        }
    }

    #[test]
    fn stiff_robertson_takes_far_fewer_steps_than_dopri5() {
        let tol = Tolerance { rtol: 1e-6, atol: 1e-10 };
        let y0 = [1.0, 0.0, 0.0];
        let reference = {
            let mut s = Dopri5::new(3, Tolerance { rtol: 1e-11, atol: 1e-15 });
            let (mut t, mut y) = (0.0, y0.to_vec());
            s.integrate(&Robertson { analytic: true }, &mut t, &mut y, 40.0, 10_000_000).unwrap();
            y
        };
        let mut explicit = Dopri5::new(3, tol);
        let (mut t, mut y) = (0.0, y0.to_vec());
        explicit
            .integrate(&Robertson { analytic: true }, &mut t, &mut y, 40.0, 10_000_000)
            .unwrap();
        for analytic in [true, false] {
            let mut s = Rodas4::new(3, tol, (2, 2));
            let (mut t, mut y) = (0.0, y0.to_vec());
            s.integrate(&Robertson { analytic }, &mut t, &mut y, 40.0, 100_000).unwrap();
            for i in 0..3 {
                let err = (y[i] - reference[i]).abs();
                assert!(err < 20.0 * (tol.atol + tol.rtol * reference[i]), "y{i}: {err:e}");
            }
            let (steps, ex) = (s.stats().accepted, explicit.stats().accepted);
            assert!(50 * steps < ex, "Rodas4 {steps} vs Dopri5 {ex} steps");
        }
    }

    #[test]
    fn grouped_finite_differences_match_the_banded_jacobian() {
        let (n, sys) = (23, Chain { kappa: 1e3 });
        let y: Vec<f64> = (0..n).map(|i| (0.3 * i as f64).cos()).collect();
        // A solver band wider than the system's, as a caller may pass.
        let mut s = Rodas4Method::new(n, Tolerance::uniform(1e-6), (2, 1));
        let mut stats = Stats::default();
        sys.rhs(0.5, &y, &mut s.f0);
        s.numerical_jacobian(&sys, 0.5, &y, &mut stats);
        assert_eq!(stats.rhs_evals, 4, "kl + ku + 1 grouped evaluations");
        for (i, yi) in y.iter().enumerate() {
            for j in 0..n {
                let exact = match i.abs_diff(j) {
                    0 => -2e3 - 3.0 * yi * yi,
                    1 => 1e3,
                    _ => 0.0,
                };
                assert!((s.jac.get(i, j) - exact).abs() < 1e-4, "({i}, {j})");
            }
        }
    }

    #[test]
    fn stiff_banded_chain_matches_dopri5() {
        // Eigenvalues down to ~ −4κ: Dopri5 is stability-bound, Rodas4 is not.
        let (n, sys) = (40, Chain { kappa: 1e4 });
        let y0 = vec![0.0; n];
        let mut r = Rodas4::new(n, Tolerance::uniform(1e-6), (1, 1));
        let mut d = Dopri5::new(n, Tolerance::uniform(1e-9));
        let (mut tr, mut yr, mut td, mut yd) = (0.0, y0.clone(), 0.0, y0);
        r.integrate(&sys, &mut tr, &mut yr, 2.0, 100_000).unwrap();
        d.integrate(&sys, &mut td, &mut yd, 2.0, 10_000_000).unwrap();
        let err = yr.iter().zip(&yd).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(err < 1e-5, "{err:e}");
        assert!(20 * r.stats().accepted < d.stats().accepted, "{:?} {:?}", r.stats(), d.stats());
    }

    #[test]
    fn dense_output_has_local_order_four() {
        // Order-3 interpolant: its error at θ = 1/2 is O(h⁴).
        let midpoint_error = |h: f64| {
            let mut s = Rodas4Method::new(2, Tolerance::uniform(1.0), (1, 1));
            let y = [0.0, 1.0];
            Manufactured.rhs(0.0, &y, &mut s.f0);
            s.prepare(&Manufactured, 0.0, &y, &mut Stats::default());
            stages(&mut s, &Manufactured, 0.0, &y, h, &mut Stats::default());
            s.interpolate(&y, 0.5, None);
            (s.work[0] - (0.5 * h).sin()).abs() + (s.work[1] - (0.5 * h).cos()).abs()
        };
        let order = (midpoint_error(0.1) / midpoint_error(0.05)).log2();
        assert!((order - 4.0).abs() < 0.3, "local order {order}");
    }

    /// A stiff damped spring chain `ẍ_i = κ Δx_i + c Δẋ_i − x_i³ + sin(t + i)`
    /// as `[x_0, v_0, x_1, v_1, ..]`, declaring its second-order structure
    /// when `second`.
    struct Springs {
        second: bool,
    }
    impl OdeSystem for Springs {
        fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
            let m = y.len() / 2;
            let at = |i: isize, k: usize| {
                if i < 0 || i as usize >= m {
                    0.0
                } else {
                    y[2 * i as usize + k]
                }
            };
            for i in 0..m {
                let j = i as isize;
                let lap = |k| at(j - 1, k) - 2.0 * at(j, k) + at(j + 1, k);
                dy[2 * i] = y[2 * i + 1];
                dy[2 * i + 1] =
                    1e6 * lap(0) + 1e2 * lap(1) - y[2 * i].powi(3) + (t + i as f64).sin();
            }
        }
        fn bandwidth(&self) -> Option<(usize, usize)> {
            Some((3, 2))
        }
        fn velocity_of(&self, i: usize) -> Option<usize> {
            (self.second && i % 2 == 0).then_some(i + 1)
        }
        fn reduced_bandwidth(&self) -> Option<(usize, usize)> {
            self.second.then_some((1, 1))
        }
    }

    #[test]
    fn second_order_reduction_gives_the_same_steps() {
        let n = 30;
        let run = |second: bool| {
            let mut s = Rodas4::new(n, Tolerance::uniform(1e-6), (3, 2));
            let (mut t, mut y) = (0.0, vec![0.0; n]);
            s.integrate(&Springs { second }, &mut t, &mut y, 1.0, 100_000).unwrap();
            (y, s.stats(), s.method.second.as_ref().map(|r| r.bandwidth()))
        };
        let ((reduced, st_r, band), (full, st_f, none)) = (run(true), run(false));
        assert_eq!(
            (band, none),
            (Some((1, 1)), None),
            "reduced with the declared band, or not at all"
        );
        let diff = reduced.iter().zip(&full).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(diff < 1e-9, "{diff:e}");
        assert_eq!(st_r.accepted, st_f.accepted);
    }
}
