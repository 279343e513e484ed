//! The `solver` parameter and the automatic method rule: which integration
//! method a parameter set and tolerance get.

use crate::physics::parameters::Parameters;

/// Integration method, the `solver` parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The faster of the two for the fibres' stiffness and the tolerance.
    Automatic,
    /// Dormand–Prince 5(4): explicit, cheap steps, bounded by stability.
    Explicit,
    /// Rodas4 with the banded Jacobian: L-stable, steps bounded by accuracy.
    Stiff,
}

impl Method {
    /// From the value of the `solver` parameter (0..=2).
    pub fn from_parameter(value: i64) -> Self {
        match value {
            1 => Method::Explicit,
            2 => Method::Stiff,
            _ => Method::Automatic,
        }
    }

    /// The value of the `solver` parameter that selects this method.
    pub fn parameter(self) -> u8 {
        match self {
            Method::Automatic => 0,
            Method::Explicit => 1,
            Method::Stiff => 2,
        }
    }

    /// The method [`Method::Automatic`] stands for.
    ///
    /// An explicit method's step is bounded by `~3.3/λ` with `λ` the largest
    /// eigenvalue magnitude of the chain: `4 b_s/m_p` for the overdamped
    /// axial mode of the segments (damping `b_s = (n+1) b_v`, masses
    /// `m_p = m_v/n`), or `2 sqrt(k_s/m_p)` for an undamped one. Rodas4's
    /// step follows the tolerance. The threshold, 1.1e5 s⁻¹ at tol 1e-4 and
    /// growing like `tol^−0.39`, takes Rodas4 for steel fibres from n = 11 at
    /// tol 1e-4, 17 at 1e-5, 27 at 1e-6 and 7 at 1e-3. At the last n below
    /// each threshold DOPRI5's wall time over Rodas4's (the simulation loop
    /// of the first second, two runs: docs/measurements/method-crossover.md
    /// and method-crossover-boundaries.md) is 1.12 twice at 10 and 1e-4 (the
    /// default case), 1.03 and 1.00 at 16 and 1e-5, 1.08 and 1.07 at 26 and
    /// 1e-6: the method taken is within 15 % of the faster; at 6 and 1e-3,
    /// where both take 0.02-0.05 s and runs scatter more, 1.00 and 1.23. Those
    /// records are of one machine; on a CPU of family 25 DOPRI5 gains on
    /// Rodas4 and the times cross near n = 8, 12, 21 and 35 at 1e-3 to 1e-6
    /// (method-crossover-family25.md), so there the rule takes Rodas4 up to
    /// 1.3x (1e-5) and 1.4x (1e-6) DOPRI5's time early. The rule stays one
    /// for every CPU: which method runs, and so the results, must not depend
    /// on the machine. The cost of both methods against n is measured in
    /// docs/work_precision.md.
    pub fn resolve(self, p: &Parameters, tolerance: f64) -> Method {
        if self != Method::Automatic {
            return self;
        }
        if p.n_masses == 0 {
            return Method::Explicit;
        }
        let segments = p.segments() as f64;
        let m_p = p.m_v / p.n_masses as f64;
        let lambda = (4.0 * segments * p.b_v / m_p).max(2.0 * (segments * p.k_v / m_p).sqrt());
        let threshold = 1.1e5 * (1e-4 / tolerance).powf(0.39);
        if lambda > threshold {
            Method::Stiff
        } else {
            Method::Explicit
        }
    }

    /// Name for messages.
    pub fn name(self) -> &'static str {
        match self {
            Method::Automatic => "automatic",
            Method::Explicit => "Dormand-Prince 5(4)",
            Method::Stiff => "Rodas4 (banded Jacobian)",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn automatic_method_follows_the_chain_stiffness() {
        let auto = |n_masses, m_v, tol| {
            Method::Automatic.resolve(&Parameters { n_masses, m_v, ..Parameters::default() }, tol)
        };
        assert_eq!(auto(0, 0.017783, 1e-4), Method::Explicit);
        assert_eq!(auto(10, 0.017783, 1e-4), Method::Explicit, "the default case");
        assert_eq!(
            (auto(10, 0.017783, 1e-4), auto(11, 0.017783, 1e-4)),
            (Method::Explicit, Method::Stiff)
        );
        assert_eq!(auto(10, 0.003846, 1e-4), Method::Stiff, "carbon fibres are 4.6x stiffer");
        assert_eq!(auto(24, 0.017783, 1e-6), Method::Explicit, "Rodas4's steps grow with accuracy");
        assert_eq!(
            (auto(26, 0.017783, 1e-6), auto(27, 0.017783, 1e-6)),
            (Method::Explicit, Method::Stiff)
        );
        assert_eq!(
            (auto(16, 0.017783, 1e-5), auto(17, 0.017783, 1e-5)),
            (Method::Explicit, Method::Stiff)
        );
        assert_eq!(
            (auto(6, 0.017783, 1e-3), auto(7, 0.017783, 1e-3)),
            (Method::Explicit, Method::Stiff)
        );
        assert_eq!(Method::Stiff.resolve(&Parameters::default(), 1e-4), Method::Stiff);
    }
}
