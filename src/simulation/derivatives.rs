//! Exact derivatives of the outputs `h(t, y, u)` (state `y`, inputs
//! `u = (x, ψ)`), from one evaluation on duals of
//! [`crate::outputs::Outputs::evaluate`], the code that computes the values:
//! the derivatives cannot drift from them.
//!
//! - **Time derivative** along the trajectory (`fmi2GetRealOutputDerivatives`):
//!   `dh/dt = ∂h/∂t + ∂h/∂y ẏ + ∂h/∂u u̇`, seeded with `ṫ = 1`, `ẏ = f(t, y)`
//!   (the right-hand side on the branches the state selects) and `u̇` the
//!   input rates in force: those `fmi2SetRealInputDerivatives` gave at this
//!   communication point, else 0 (a held input). These are the rates the
//!   next step integrates with, so this is the derivative of the outputs at
//!   the start of that step. The rates themselves are constant (linear
//!   inputs), so they enter with zero derivative.
//! - **Partial derivatives with respect to the inputs**
//!   (`fmi2GetDirectionalDerivative`): `∂h/∂u δu` at fixed time and state,
//!   seeded with `δu`. In Initialization Mode the state is the initial state
//!   `y0(u)` (the masses rest on the straight lines from D to the anchors,
//!   which move with `u`), and the derivative is that of what `fmi2GetReal`
//!   returns: `(∂h/∂u + ∂h/∂y ∂y0/∂u) δu`.
//!
//! A fibre (segment) that is slack, or exactly at its free length, has force
//! 0 and derivative 0: eq. 2's `H(0) = 0`, the one-sided derivative from the
//! slack side ([`crate::physics::fibre::FibreLaw::tension`]).

use super::Simulation;
use crate::physics::excitation::Instant;
use crate::physics::scalar::{Dual, Real};

impl Simulation {
    /// Calls `visit(slot, dh/dt)` for every output at the current time.
    pub fn output_time_derivatives(&self, mut visit: impl FnMut(usize, f64)) {
        let (exc, t, y) = (&self.excitation, self.t, &self.y[..]);
        let dy = self.state_derivatives(&self.current_branches());
        let now = exc.instant(t);
        let seeded = Instant {
            t: Dual::new(t, 1.0),
            x: Dual::new(now.x, now.x_rate),
            x_rate: Dual::constant(now.x_rate),
            psi: Dual::new(now.psi, now.psi_rate),
            psi_rate: Dual::constant(now.psi_rate),
        };
        let y: Vec<Dual> = y.iter().zip(&dy).map(|(&v, &d)| Dual::new(v, d)).collect();
        let anchors = exc.anchors_at(seeded);
        self.outputs.evaluate(&self.model, &anchors, &y, |slot, v| visit(slot, v.deriv));
    }

    /// Calls `visit(slot, ∂h/∂x dx + ∂h/∂ψ dψ)` for every output, the state
    /// fixed, or with `initial` the initial state `y0(u)` (Initialization Mode).
    pub fn output_input_derivatives(
        &self,
        (dx, dpsi): (f64, f64),
        initial: bool,
        mut visit: impl FnMut(usize, f64),
    ) {
        let now = self.excitation.instant(self.t);
        let seeded = Instant {
            t: Dual::constant(now.t),
            x: Dual::new(now.x, dx),
            x_rate: Dual::constant(now.x_rate),
            psi: Dual::new(now.psi, dpsi),
            psi_rate: Dual::constant(now.psi_rate),
        };
        let anchors = self.excitation.anchors_at(seeded);
        let y = if initial {
            self.model.initial_state_at(&anchors)
        } else {
            self.y.iter().map(|&v| Dual::constant(v)).collect()
        };
        self.outputs.evaluate(&self.model, &anchors, &y, |slot, v| visit(slot, v.deriv));
    }
}
