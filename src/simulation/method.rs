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
    /// step follows the tolerance. The threshold, 1.3e5 s⁻¹ at tol 1e-4 and
    /// growing like `tol^−0.39`, takes Rodas4 for steel fibres from n = 12 at
    /// tol 1e-4, 19 at 1e-5, 29 at 1e-6 and 8 at 1e-3, within 15 % of where
    /// the two methods' CPU times cross (first second,
    /// docs/measurements/method-crossover.md: equal within 1 % at n = 11 and
    /// 1e-4 and at 17 and 1e-5, within 3 % at 30 and 1e-6; at the last n
    /// below each threshold Rodas4 is 8 % faster at 7 and 1e-3, 5 % at 18 and
    /// 1e-5, DOPRI5 5 % faster at 10 and 1e-4, the default case); the cost of
    /// both methods against n is measured in docs/work_precision.md.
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
        let threshold = 1.3e5 * (1e-4 / tolerance).powf(0.39);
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
            (auto(11, 0.017783, 1e-4), auto(12, 0.017783, 1e-4)),
            (Method::Explicit, Method::Stiff)
        );
        assert_eq!(auto(10, 0.003846, 1e-4), Method::Stiff, "carbon fibres are 4.6x stiffer");
        assert_eq!(auto(24, 0.017783, 1e-6), Method::Explicit, "Rodas4's steps grow with accuracy");
        assert_eq!(
            (auto(28, 0.017783, 1e-6), auto(29, 0.017783, 1e-6)),
            (Method::Explicit, Method::Stiff)
        );
        assert_eq!(
            (auto(18, 0.017783, 1e-5), auto(19, 0.017783, 1e-5)),
            (Method::Explicit, Method::Stiff)
        );
        assert_eq!(
            (auto(7, 0.017783, 1e-3), auto(8, 0.017783, 1e-3)),
            (Method::Explicit, Method::Stiff)
        );
        assert_eq!(Method::Stiff.resolve(&Parameters::default(), 1e-4), Method::Stiff);
    }
}
