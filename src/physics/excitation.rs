//! Kinematic excitation of the fibre anchors B and C (eq. 4, extended).
//!
//! Eq. 4 of the paper moves both anchors by `x(t) = x0 sin(2π f t + ψ)`. Here
//! the harmonic part is evaluated exactly inside the integrator and the FMI
//! input `x` (a controller's common displacement) is added to both anchors:
//!
//! ```text
//! x_B(t) = x(t) + x0 sin(2π f t)
//! x_C(t) = x(t) + x0 sin(2π f t + ψ(t))
//! ```
//!
//! `ψ = 0` is the paper's symmetric excitation. Between communication points
//! the inputs follow `u(t) = u + u̇ (t − t_u)`: with `u̇ = 0` (the default) this is
//! the zero-order hold of co-simulation.

use super::scalar::Scalar;
use std::f64::consts::TAU;

/// An input that moves linearly from its value `value` at time `t_ref`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LinearInput {
    pub value: f64,
    pub rate: f64,
    pub t_ref: f64,
}

impl LinearInput {
    /// Value and rate at time `t`.
    #[inline]
    pub fn at(&self, t: f64) -> (f64, f64) {
        (self.value + self.rate * (t - self.t_ref), self.rate)
    }
}

/// Displacements and velocities of the anchors at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Anchors<S = f64> {
    pub x_b: S,
    pub v_b: S,
    pub x_c: S,
    pub v_c: S,
}

/// A time and the inputs `x`, `ψ` with their rates at that time: what the
/// anchors depend on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instant<S = f64> {
    pub t: S,
    pub x: S,
    pub x_rate: S,
    pub psi: S,
    pub psi_rate: S,
}

/// The excitation: harmonic parameters and the two FMI inputs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Excitation {
    /// Amplitude `x0` [m].
    pub x0: f64,
    /// Frequency `f` [Hz].
    pub f: f64,
    /// Common displacement input `x` [m].
    pub x: LinearInput,
    /// Phase shift input `ψ` [rad].
    pub psi: LinearInput,
}

impl Excitation {
    /// The inputs at time `t`.
    #[inline]
    pub fn instant(&self, t: f64) -> Instant {
        let ((x, x_rate), (psi, psi_rate)) = (self.x.at(t), self.psi.at(t));
        Instant { t, x, x_rate, psi, psi_rate }
    }

    /// Anchor displacements and velocities at time `t`.
    #[inline]
    pub fn anchors(&self, t: f64) -> Anchors {
        self.anchors_at(self.instant(t))
    }

    /// Anchor displacements and velocities at the instant `i`. On duals the
    /// derivative follows `i`: with `ṫ = 1`, `ẋ`, `ψ̇` (and zero rates of the
    /// rates, the inputs being linear) it is the time derivative.
    #[inline]
    pub fn anchors_at<S: Scalar>(&self, i: Instant<S>) -> Anchors<S> {
        let w = TAU * self.f;
        let (sb, cb) = (i.t * w).sin_cos();
        // sin/cos(ωt + ψ) by the addition theorem: ψ is usually constant (0),
        // so this saves a second sin_cos of ωt in every RHS evaluation.
        let (sp, cp) =
            if i.psi.is_zero() { (S::constant(0.0), S::constant(1.0)) } else { i.psi.sin_cos() };
        let (sc, cc) = (sb * cp + cb * sp, cb * cp - sb * sp);
        Anchors {
            x_b: i.x + sb * self.x0,
            v_b: i.x_rate + cb * (self.x0 * w),
            x_c: i.x + sc * self.x0,
            v_c: i.x_rate + cc * ((i.psi_rate + w) * self.x0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn velocities_are_derivatives_of_displacements() {
        let e = Excitation {
            x0: 0.02,
            f: 5.0,
            x: LinearInput { value: 0.01, rate: 0.3, t_ref: 0.1 },
            psi: LinearInput { value: 0.5, rate: 2.0, t_ref: 0.1 },
        };
        let (t, h) = (0.137, 1e-6);
        let (p, m, c) = (e.anchors(t + h), e.anchors(t - h), e.anchors(t));
        // Central difference: error ~ h² x0 (2πf)³ ~ 1e-10.
        assert!(((p.x_b - m.x_b) / (2.0 * h) - c.v_b).abs() < 1e-7);
        assert!(((p.x_c - m.x_c) / (2.0 * h) - c.v_c).abs() < 1e-7);
    }

    #[test]
    fn symmetric_excitation_moves_both_anchors_alike() {
        let e = Excitation { x0: 0.02, f: 5.0, ..Default::default() };
        let a = e.anchors(0.05);
        assert_eq!((a.x_b, a.v_b), (a.x_c, a.v_c));
        assert!((a.x_b - 0.02).abs() < 1e-15, "quarter period: x = x0");
    }
}
