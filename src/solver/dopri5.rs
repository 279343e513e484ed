//! Dormand–Prince 5(4) with FSAL and a PI step-size controller.
//!
//! Coefficients: J. R. Dormand, P. J. Prince, "A family of embedded
//! Runge–Kutta formulae", J. Comp. Appl. Math. 6 (1980). Step control, the
//! initial step heuristic and the controller constants follow Hairer, Nørsett
//! & Wanner, *Solving Ordinary Differential Equations I*, sec. II.4 (the
//! DOPRI5 code). The fifth-order solution is propagated (local
//! extrapolation); the embedded fourth-order one estimates the error.

use super::stepping::{Method, Stepper, FAC_MIN, SAFETY};
use super::{OdeSystem, Stats, Tolerance};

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

/// Dense output (Hairer's DOPRI5 `contd5`, 4th order): weights of the stages.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Largest `h_new/h` per step (`dopri5.f`); the smallest is [`FAC_MIN`].
const FAC_MAX: f64 = 10.0;
/// PI controller: `h_new = h · SAFETY · err^−(0.2 − 0.75 β) · err_old^β`.
const BETA: f64 = 0.04;
const EXPO: f64 = 0.2 - BETA * 0.75;

/// Dormand–Prince 5(4) on the step loop of [`Stepper`].
pub type Dopri5 = Stepper<Dopri5Method>;

impl Dopri5 {
    /// An integrator for `dim` states. Allocates here, never while stepping.
    pub fn new(dim: usize, tol: Tolerance) -> Self {
        Stepper::with(Dopri5Method::new(dim, tol))
    }
}

/// The method's part: tolerances, the PI controller's memory and the stage
/// buffers.
#[derive(Clone, Debug, PartialEq)]
pub struct Dopri5Method {
    tol: Tolerance,
    /// Error of the last accepted step (PI controller memory).
    err_old: f64,
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    y_new: Vec<f64>,
}

impl Method for Dopri5Method {
    const ERROR_EXPONENT: f64 = 0.2;
    const REJECT_EXPONENT: f64 = EXPO;
    const MEMORY_LEN: usize = 1;

    fn tolerance(&self) -> Tolerance {
        self.tol
    }

    fn begin<S: OdeSystem>(&mut self, _: &S) -> &mut [f64] {
        // The right-hand side may have changed since the last call (inputs,
        // parameters, branches): k1 afresh, not the FSAL stage.
        &mut self.k[0]
    }

    fn slope_and_scratch(&mut self) -> (&[f64], &mut [f64], &mut [f64]) {
        let [k1, k2, ..] = &mut self.k;
        (k1, &mut self.stage, k2)
    }

    /// With `k[0] = f(t, y)`: leaves the fifth-order result in `y_new` and
    /// `f(t + h, y_new)` in `k[6]`; the estimate is not finite when a stage is not.
    fn try_step(
        &mut self,
        sys: &impl OdeSystem,
        t: f64,
        y: &[f64],
        h: f64,
        g_end: &mut [f64],
        st: &mut Stats,
    ) -> f64 {
        st.rhs_evals += 6;
        stages(self, sys, t, y, h, g_end)
    }

    fn propose(&mut self, h: f64, err: f64) -> f64 {
        let fac =
            (err.powf(EXPO) / self.err_old.powf(BETA) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
        self.err_old = err.max(1e-4);
        h / fac
    }

    fn end(&self) -> &[f64] {
        &self.y_new
    }

    fn dense(&mut self, y: &[f64], h: f64, theta: f64) -> &[f64] {
        interpolate(self, y, h, theta);
        &self.stage
    }

    fn dense_at(&mut self, y: &[f64], h: f64, theta: f64, states: &[usize]) -> &[f64] {
        let th1 = 1.0 - theta;
        for &i in states {
            let k = self.k.each_ref().map(|k| k[i]);
            self.stage[i] = interpolant(y[i], self.y_new[i], k, h, theta, th1);
        }
        &self.stage
    }

    fn advance(&mut self) -> Option<&mut [f64]> {
        // FSAL: f at the end of the step is the next step's k1 (its
        // finiteness entered the error estimate through E7).
        self.k.swap(0, 6);
        None
    }

    fn memory(&self) -> Vec<f64> {
        vec![self.err_old]
    }

    fn set_memory(&mut self, memory: &[f64]) {
        self.err_old = memory[0];
    }

    fn restart(&mut self) {
        self.err_old = 1e-4;
    }
}

impl Dopri5Method {
    fn new(dim: usize, tol: Tolerance) -> Self {
        Self {
            tol,
            err_old: 1e-4,
            k: std::array::from_fn(|_| vec![0.0; dim]),
            stage: vec![0.0; dim],
            y_new: vec![0.0; dim],
        }
    }
}

crate::simd::multiversion! {
/// The step of [`Dopri5Method::try_step`]: the stages, the fifth-order result
/// and the scaled RMS error estimate.
fn stages<S: OdeSystem>(
    m: &mut Dopri5Method,
    sys: &S,
    t: f64,
    y: &[f64],
    h: f64,
    g_end: &mut [f64],
) -> f64 {
    let n = y.len();
    let [k1, k2, k3, k4, k5, k6, k7] = m.k.each_mut().map(|k| &mut k[..n]);
    let (s, y_new) = (&mut m.stage[..n], &mut m.y_new[..n]);
    // Each combination `y + h Σ a_j k_j` as `y + Σ (h a_j) k_j`, the sum by
    // fused multiply-adds ([`f64::mul_add`]: correctly rounded, so the same
    // bits in every version of `multiversion!`; one rounding per term where
    // the unfused sum has two, and `y`, the largest term, added last as
    // before). Explicit loops over equal-length slices: bounds checks vanish
    // and the loops vectorise.
    let [a21, a31, a32] = [A21, A31, A32].map(|a| h * a);
    for i in 0..n {
        s[i] = y[i] + a21 * k1[i];
    }
    sys.rhs(t + C2 * h, s, k2);
    for i in 0..n {
        s[i] = y[i] + a32.mul_add(k2[i], a31 * k1[i]);
    }
    sys.rhs(t + C3 * h, s, k3);
    let [a41, a42, a43] = [A41, A42, A43].map(|a| h * a);
    for i in 0..n {
        s[i] = y[i] + a43.mul_add(k3[i], a42.mul_add(k2[i], a41 * k1[i]));
    }
    sys.rhs(t + C4 * h, s, k4);
    let [a51, a52, a53, a54] = [A51, A52, A53, A54].map(|a| h * a);
    for i in 0..n {
        let sum = a54.mul_add(k4[i], a53.mul_add(k3[i], a52.mul_add(k2[i], a51 * k1[i])));
        s[i] = y[i] + sum;
    }
    sys.rhs(t + C5 * h, s, k5);
    let [a61, a62, a63, a64, a65] = [A61, A62, A63, A64, A65].map(|a| h * a);
    for i in 0..n {
        let sum = a63.mul_add(k3[i], a62.mul_add(k2[i], a61 * k1[i]));
        s[i] = y[i] + a65.mul_add(k5[i], a64.mul_add(k4[i], sum));
    }
    sys.rhs(t + h, s, k6);
    let [a71, a73, a74, a75, a76] = [A71, A73, A74, A75, A76].map(|a| h * a);
    for i in 0..n {
        let sum = a75.mul_add(k5[i], a74.mul_add(k4[i], a73.mul_add(k3[i], a71 * k1[i])));
        y_new[i] = y[i] + a76.mul_add(k6[i], sum);
    }
    sys.rhs_and_switches(t + h, y_new, k7, g_end);
    // The squared scaled errors into the free stage buffer (a vector loop),
    // then their sum in four interleaved partial sums (a vector of them).
    let tol = m.tol;
    let [e1, e3, e4, e5, e6, e7] = [E1, E3, E4, E5, E6, E7].map(|e| h * e);
    for i in 0..n {
        let e = e4.mul_add(k4[i], e3.mul_add(k3[i], e1 * k1[i]));
        let e = e7.mul_add(k7[i], e6.mul_add(k6[i], e5.mul_add(k5[i], e)));
        // `max` by a comparison (one vmaxpd): the same for finite values,
        // and a NaN `y_new` makes the estimate NaN, which rejects the step.
        let (a, b) = (y[i].abs(), y_new[i].abs());
        let scale = tol.rtol.mul_add(if b > a { b } else { a }, tol.atol);
        s[i] = (e / scale) * (e / scale);
    }
    let mut partial = [0.0; 4];
    let (whole, rest) = s.split_at(n / 4 * 4);
    for chunk in whole.chunks_exact(4) {
        for (p, w) in partial.iter_mut().zip(chunk) {
            *p += w;
        }
    }
    for (p, w) in partial.iter_mut().zip(rest) {
        *p += w;
    }
    let sum = (partial[0] + partial[1]) + (partial[2] + partial[3]);
    // A non-finite stage reaches `sum` through the error weights (E7 ≠ 0
    // covers k7, whose values the next step reuses).
    (sum / n as f64).sqrt()
}
}

crate::simd::multiversion! {
/// The state at `t + θh` of the step just taken from `y` (to `y_new`,
/// stages in `k`), into `stage`:
/// `y(θ) = y + θ (Δ + (1 − θ) (B + θ (Δ − h k7 − B + (1 − θ) h Σ d_i k_i)))`
/// with `Δ = y_new − y`, `B = h k1 − Δ` (Hairer's `contd5`).
fn interpolate(m: &mut Dopri5Method, y: &[f64], h: f64, theta: f64) {
    let n = y.len();
    let [k1, k2, k3, k4, k5, k6, k7] = m.k.each_ref().map(|k| &k[..n]);
    let (out, y_new) = (&mut m.stage[..n], &m.y_new[..n]);
    let th1 = 1.0 - theta;
    for i in 0..n {
        let k = [k1[i], k2[i], k3[i], k4[i], k5[i], k6[i], k7[i]];
        out[i] = interpolant(y[i], y_new[i], k, h, theta, th1);
    }
}
}

/// One component of [`interpolate`] from its values `y`, `y_new` and
/// stages `k` (`k[1]` unused), `th1 = 1 − θ`.
#[inline(always)]
fn interpolant(y: f64, y_new: f64, k: [f64; 7], h: f64, theta: f64, th1: f64) -> f64 {
    let [k1, _, k3, k4, k5, k6, k7] = k;
    let delta = y_new - y;
    let b = h * k1 - delta;
    let c = delta - h * k7 - b;
    let d = h * (D1 * k1 + D3 * k3 + D4 * k4 + D5 * k5 + D6 * k6 + D7 * k7);
    y + theta * (delta + th1 * (b + theta * (c + th1 * d)))
}

#[cfg(test)]
mod tests {
    use super::super::test_systems::Oscillator;
    use super::*;

    fn error_of_fixed_steps(n: usize) -> f64 {
        let mut s = Dopri5Method::new(2, Tolerance::uniform(1.0));
        let (mut t, y) = (0.0, [1.0, 0.0]);
        let mut y = y.to_vec();
        let h = 1.0 / n as f64;
        for _ in 0..n {
            Oscillator.rhs(t, &y, &mut s.k[0]);
            s.try_step(&Oscillator, t, &y, h, &mut [], &mut Stats::default());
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
    fn dense_output_has_local_order_five() {
        let midpoint_error = |h: f64| {
            let mut s = Dopri5Method::new(2, Tolerance::uniform(1.0));
            let y = [1.0, 0.0];
            Oscillator.rhs(0.0, &y, &mut s.k[0]);
            s.try_step(&Oscillator, 0.0, &y, h, &mut [], &mut Stats::default());
            interpolate(&mut s, &y, h, 0.5);
            (s.stage[0] - (0.5 * h).cos()).abs() + (s.stage[1] + (0.5 * h).sin()).abs()
        };
        let order = (midpoint_error(0.2) / midpoint_error(0.1)).log2();
        assert!((order - 5.0).abs() < 0.3, "local order {order}");
    }

    #[test]
    fn both_instruction_sets_return_the_same_bits() {
        let mut runs = vec![];
        crate::simd::with_each_version(|| {
            let mut s = Dopri5::new(2, Tolerance::uniform(1e-9));
            let (mut t, mut y) = (0.0, vec![1.0, 0.0]);
            s.integrate(&Oscillator, &mut t, &mut y, 3.0, 100_000).unwrap();
            let dense = s.method.dense(&[1.0, 0.0], 0.1, 0.3).to_vec();
            runs.push((y.iter().chain(&dense).map(|v| v.to_bits()).collect::<Vec<_>>(), s.stats()));
        });
        assert!(runs.windows(2).all(|w| w[0] == w[1]), "{runs:?}");
    }
}
