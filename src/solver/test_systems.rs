//! Small ODEs with known solutions and a reproducible random source, shared
//! by the solvers' and the model's tests.

use super::OdeSystem;

/// Harmonic oscillator `y'' = −y`: from `(1, 0)` the solution is `(cos t, −sin t)`.
pub struct Oscillator;

impl OdeSystem for Oscillator {
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = -y[0];
    }
}

/// Free fall `x'' = −1` while the branch `on` holds, switched off at `x = 0`.
pub struct Fall {
    pub on: bool,
}

impl OdeSystem for Fall {
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = if self.on { -1.0 } else { 0.0 };
    }
    fn switch_count(&self) -> usize {
        1
    }
    fn switches(&self, _t: f64, y: &[f64], g: &mut [f64]) {
        g[0] = y[0];
    }
}

/// `y' = y²`: blows up at t = 1 from y(0) = 1.
pub struct Blowup;

impl OdeSystem for Blowup {
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0] * y[0];
    }
}

/// xorshift64*: reproducible pseudo-random numbers in [-1, 1).
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// Logistic growth `y' = y (1 − y)`, non-linear: from `y(0) = 1/2` the
/// solution is `1/(1 + e^−t)`.
pub struct Logistic;

impl OdeSystem for Logistic {
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0] * (1.0 - y[0]);
    }
}

/// The heat equation `u_t = u_xx` on (0, 1), `u = 0` at both ends, by
/// central differences on `n` interior points: a stiff linear system with
/// real eigenvalues `−(4/Δx²) sin²(kπΔx/2)`, spectral radius up to `4/Δx²`.
/// From `u_i = sin(π x_i)` the solution is that mode decaying at the rate
/// `(4/Δx²) sin²(πΔx/2)`. Provides its tridiagonal Jacobian when `jacobian`.
pub struct Heat {
    pub n: usize,
    pub jacobian: bool,
}

impl Heat {
    pub fn dx(&self) -> f64 {
        1.0 / (self.n + 1) as f64
    }

    /// The initial state (the slowest mode) and its decay rate.
    pub fn mode(&self) -> (Vec<f64>, f64) {
        let dx = self.dx();
        let u = (1..=self.n).map(|i| (std::f64::consts::PI * i as f64 * dx).sin()).collect();
        (u, 4.0 / (dx * dx) * (std::f64::consts::PI * dx / 2.0).sin().powi(2))
    }
}

impl OdeSystem for Heat {
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let c = 1.0 / (self.dx() * self.dx());
        for i in 0..self.n {
            let left = if i > 0 { y[i - 1] } else { 0.0 };
            let right = if i + 1 < self.n { y[i + 1] } else { 0.0 };
            dy[i] = c * (left - 2.0 * y[i] + right);
        }
    }

    fn bandwidth(&self) -> Option<(usize, usize)> {
        Some((1, 1))
    }

    fn jacobian(&self, _t: f64, _y: &[f64], jac: &mut super::Banded) -> bool {
        if !self.jacobian {
            return false;
        }
        let c = 1.0 / (self.dx() * self.dx());
        for i in 0..self.n {
            jac.set(i, i, -2.0 * c);
            if i > 0 {
                jac.set(i, i - 1, c);
                jac.set(i - 1, i, c);
            }
        }
        true
    }
}
