//! Small ODEs with known solutions and a reproducible random source, shared
//! by the solvers' and the model's tests.

use super::{OdeSystem, SwitchInputs};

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

/// [`Fall`] with its switching function declared to read `x` alone
/// ([`OdeSystem::switch_inputs`]).
pub struct FallAlone(pub Fall);

impl OdeSystem for FallAlone {
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.0.rhs(t, y, dy);
    }
    fn switch_count(&self) -> usize {
        1
    }
    fn switches(&self, t: f64, y: &[f64], g: &mut [f64]) {
        self.0.switches(t, y, g);
    }
    fn switch_inputs(&self, _i: usize) -> Option<SwitchInputs> {
        let mut x = SwitchInputs::default();
        x.extend([0]);
        Some(x)
    }
    fn switch(&self, _i: usize, _t: f64, y: &[f64]) -> f64 {
        y[0]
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
