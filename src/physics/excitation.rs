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
        self.anchors_with(i, (i.t * (TAU * self.f)).phase_sin_cos())
    }

    /// [`Self::anchors`] with [`phase_sin_cos`]'s cache `cache`: the same bits.
    #[inline(always)]
    pub fn anchors_cached(&self, t: f64, cache: &mut PhaseCache) -> Anchors {
        let i = self.instant(t);
        self.anchors_with(i, cache.sin_cos(i.t * (TAU * self.f)))
    }

    /// The anchors at the instant `i` from `(sin ωt, cos ωt)`.
    #[inline(always)]
    fn anchors_with<S: Scalar>(&self, i: Instant<S>, (sb, cb): (S, S)) -> Anchors<S> {
        let w = TAU * self.f;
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

/// Spacing of the phases at which [`phase_sin_cos`] takes the sine and
/// cosine in full: 2π/256.
const PHASE_STEP: f64 = TAU / 256.0;

/// `(sin θ, cos θ)` of the excitation's phase `θ = ωt`, for every `f64`
/// evaluation of the anchors: from those of the nearest multiple `θ_k = k
/// Δ` of `Δ =` [`PHASE_STEP`] (by [`super::chain::sin_cos`]) rotated by
/// `δ = θ − θ_k`, `|δ| <= Δ/2 = 0.0123`:
///
/// ```text
/// sin θ = sin θ_k + (sin θ_k (cos δ − 1) + cos θ_k sin δ)
/// cos θ = cos θ_k + (cos θ_k (cos δ − 1) − sin θ_k sin δ)
/// ```
///
/// with `sin δ` to `δ⁷` and `cos δ − 1` to `δ⁶` (remainders below `δ⁹/9!`
/// and `δ⁸/8!`, 1e-20). `δ` is exact (Sterbenz: `θ_k` is within a factor 2
/// of `θ` for `k ≠ 0`, and `δ = θ` for `k = 0`), so the result is within an
/// ulp of 1 of the exact sine and cosine of `θ` (tested), as the full
/// evaluation is, and the same on every CPU (plain IEEE operations). The
/// point: `sin θ_k` and `cos θ_k` change every 2π/256 of the phase, about
/// every 25 steps of the default case, and the chain kernel keeps them
/// ([`PhaseCache`]); the rotation costs half the full evaluation. A pure
/// function of `θ`: cached or not, the same bits. Beyond `|θ| >= 8e5` and
/// for non-finite `θ`, [`super::chain::sin_cos`] itself.
#[inline]
pub(crate) fn phase_sin_cos(theta: f64) -> (f64, f64) {
    PhaseCache::default().sin_cos(theta)
}

/// [`phase_sin_cos`]'s `θ_k` with its sine and cosine, from the last call.
#[derive(Clone, Copy, Debug)]
pub struct PhaseCache {
    theta_k: f64,
    sin_cos: (f64, f64),
}

impl Default for PhaseCache {
    fn default() -> Self {
        Self { theta_k: f64::NAN, sin_cos: (f64::NAN, f64::NAN) }
    }
}

impl PhaseCache {
    /// The values at `theta_k`: once in about 150 evaluations, so out of line.
    #[cold]
    #[inline(never)]
    fn take(&mut self, theta_k: f64) {
        *self = Self { theta_k, sin_cos: super::chain::sin_cos(theta_k) };
    }

    /// [`phase_sin_cos`] of `theta`, keeping `θ_k`'s values for the next call.
    #[inline(always)]
    pub fn sin_cos(&mut self, theta: f64) -> (f64, f64) {
        // 1.5 · 2^52: adding it rounds to the nearest integer.
        const ROUND: f64 = 6755399441055744.0;
        const S: [f64; 3] = [-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0];
        const C: [f64; 3] = [-0.5, 1.0 / 24.0, -1.0 / 720.0];
        if !(theta.abs() < 8e5) {
            return super::chain::sin_cos(theta);
        }
        let k = (theta * (1.0 / PHASE_STEP) + ROUND) - ROUND;
        let theta_k = k * PHASE_STEP;
        if theta_k != self.theta_k {
            self.take(theta_k);
        }
        let (s, c) = self.sin_cos;
        let d = theta - theta_k;
        let z = d * d;
        let sin_d = d + d * z * (S[0] + z * (S[1] + z * S[2]));
        let cos_d_1 = z * (C[0] + z * (C[1] + z * C[2]));
        (s + (s * cos_d_1 + c * sin_d), c + (c * cos_d_1 - s * sin_d))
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
    fn phase_sin_cos_is_libm_within_an_ulp_of_one() {
        // Phases densely near 0 and out to 8e5 (libm's beyond), each also
        // through a cache that last saw another phase: the same bits.
        let mut worst: f64 = 0.0;
        let (mut r, mut cache) = (1u64, PhaseCache::default());
        for i in 0..400_000 {
            r = r.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let u = (r >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let theta = if i % 2 == 0 { 20.0 * u } else { 1.6e6 * u };
            let ((s, c), (ls, lc)) = (phase_sin_cos(theta), theta.sin_cos());
            worst = worst.max((s - ls).abs()).max((c - lc).abs());
            let cached = cache.sin_cos(theta);
            assert_eq!((cached.0.to_bits(), cached.1.to_bits()), (s.to_bits(), c.to_bits()));
        }
        eprintln!("phase_sin_cos: {} ulps of 1 from libm", worst / f64::EPSILON);
        assert!(worst <= f64::EPSILON, "{} ulps of 1", worst / f64::EPSILON);
        assert_eq!(phase_sin_cos(0.0), (0.0, 1.0));
        assert!(phase_sin_cos(f64::NAN).0.is_nan());
    }

    #[test]
    fn symmetric_excitation_moves_both_anchors_alike() {
        let e = Excitation { x0: 0.02, f: 5.0, ..Default::default() };
        let a = e.anchors(0.05);
        assert_eq!((a.x_b, a.v_b), (a.x_c, a.v_c));
        assert!((a.x_b - 0.02).abs() < 1e-15, "quarter period: x = x0");
    }
}
