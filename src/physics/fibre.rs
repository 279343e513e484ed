//! The fibre law (eq. 2) and the geometry of one straight fibre element,
//! over any [`Scalar`] (the solver's `f64`, or duals for derivatives).

use super::scalar::{Real, Scalar};

/// Planar vector.
pub type Vec2<S = f64> = [S; 2];

/// A tension-only axial spring-damper: a whole massless fibre (eq. 2), or one
/// segment of a point-mass fibre chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FibreLaw {
    /// Axial stiffness [N/m].
    pub k: f64,
    /// Axial damping coefficient [N s/m].
    pub b: f64,
    /// Unstretched length [m].
    pub rest: f64,
    /// Clamp the force at zero where the damping term would make it negative.
    pub clamp: bool,
}

impl FibreLaw {
    /// Eq. 2: `F = [k (l − l0) + b dl/dt] · H(l − l0)`.
    ///
    /// The fibre carries force only while stretched (`H(0) = 0`). As in the
    /// paper, the damping term may make the force of a stretched fibre that
    /// shortens quickly negative, unless `clamp` is set.
    /// Exactly at `l = l0` the fibre is slack: `F = 0` and, on duals, its
    /// derivative is 0 too (the one-sided derivative from the slack side,
    /// also when the fibre is about to turn taut).
    #[inline]
    pub fn tension<S: Scalar>(&self, length: S, rate: S) -> S {
        self.branch_tension(length, rate, length.value() > self.rest)
    }

    /// Eq. 2 on a given branch: the taut law `k (l − l0) + b dl/dt` (clamped
    /// at zero with `clamp`: where the taut law gives `<= 0` the force and
    /// its derivative are 0), or zero when slack.
    #[inline]
    pub fn branch_tension<S: Scalar>(&self, length: S, rate: S, taut: bool) -> S {
        if !taut {
            return S::constant(0.0);
        }
        let force = (length - self.rest) * self.k + rate * self.b;
        // A comparison, not `max(F, 0)`: that costs 8 % more in the RHS.
        if self.clamp && force.value() <= 0.0 {
            S::constant(0.0)
        } else {
            force
        }
    }

    /// Elastic energy stored at `length` [J] (zero when slack).
    pub fn energy(&self, length: f64) -> f64 {
        let e = (length - self.rest).max(0.0);
        0.5 * self.k * e * e
    }
}

/// A straight element from point `p` to point `q`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Element<S = f64> {
    /// Length `|q − p|` [m].
    pub length: S,
    /// Unit vector from `p` towards `q`.
    pub unit: Vec2<S>,
    /// Rate of change of the length [m/s]: `unit · (q̇ − ṗ)`.
    pub rate: S,
}

impl<S: Real> Element<S> {
    /// The element between `p` (velocity `vp`) and `q` (velocity `vq`).
    #[inline]
    pub fn between(p: Vec2<S>, vp: Vec2<S>, q: Vec2<S>, vq: Vec2<S>) -> Self {
        let r = [q[0] - p[0], q[1] - p[1]];
        // sqrt rather than hypot: lengths here are far from overflow, and
        // hypot costs several times more in the hot loop.
        let length = (r[0] * r[0] + r[1] * r[1]).sqrt();
        let inv = S::constant(1.0) / length;
        let unit = [r[0] * inv, r[1] * inv];
        let rate = unit[0] * (vq[0] - vp[0]) + unit[1] * (vq[1] - vp[1]);
        Self { length, unit, rate }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slack_fibre_carries_no_force() {
        let law = FibreLaw { k: 100.0, b: 1.0, rest: 1.0, clamp: false };
        assert_eq!(law.tension(0.99, 5.0), 0.0);
        assert_eq!(law.tension(1.0, 5.0), 0.0);
        assert!((law.tension(1.01, 0.0) - 1.0).abs() < 1e-12);
        // Eq. 2 as written: damping can push a stretched fibre's force below zero.
        assert!(law.tension(1.01, -2.0) < 0.0);
        let clamped = FibreLaw { clamp: true, ..law };
        assert_eq!(clamped.tension(1.01, -2.0), 0.0);
        assert_eq!(clamped.tension(1.01, 1.0), law.tension(1.01, 1.0));
    }

    #[test]
    fn force_derivative_is_that_of_the_branch_of_the_value() {
        use crate::physics::scalar::Dual;
        let law = FibreLaw { k: 100.0, b: 1.0, rest: 1.0, clamp: false };
        let d = Dual::new;
        // Taut: dF = k dl + b d(dl/dt).
        assert_eq!(law.tension(d(1.01, 0.5), d(0.2, 3.0)).deriv, 100.0 * 0.5 + 3.0);
        // Exactly at the free length, even while stretching: slack, F = 0, dF = 0.
        assert_eq!(law.tension(d(1.0, 0.5), d(0.5, 3.0)), d(0.0, 0.0));
        // A clamped push: 0 and 0.
        let clamped = FibreLaw { clamp: true, ..law };
        assert_eq!(clamped.tension(d(1.01, 0.5), d(-2.0, 3.0)), d(0.0, 0.0));
    }

    #[test]
    fn element_rate_is_length_derivative() {
        let (p, vp, q, vq) = ([0.1, 0.2], [0.3, -0.1], [1.0, -0.5], [-0.2, 0.4]);
        let e = Element::between(p, vp, q, vq);
        let h = 1e-7;
        let moved = Element::between(
            [p[0] + h * vp[0], p[1] + h * vp[1]],
            vp,
            [q[0] + h * vq[0], q[1] + h * vq[1]],
            vq,
        );
        assert!(((moved.length - e.length) / h - e.rate).abs() < 1e-6);
    }
}
