//! Kinematics and moments of the rigid pendulum.
//!
//! Frame of Fig. 1: pivot A at the origin, `y` up, `φ` from the upright
//! vertical, positive towards anchor B (`+x`). The fibres attach at
//! `D = d (sin φ, cos φ)`, so `Ḋ = d ω (cos φ, −sin φ)`.
//!
//! A force `F` at `D` has the moment `M_z = D_x F_y − D_y F_x` about A
//! (counter-clockwise positive). Since `φ` grows clockwise, its contribution
//! to `I_A φ̈` is `−M_z`. For fibre 1 pulling towards `B = (a + x_B, 0)` with
//! tension `F_v1`, this is `F_v1 d cos φ (a + x_B)/l_v1`, i.e.
//! `F_v1 d sin α_1` of eq. 1 with the sign carried by `cos φ`, so the moment
//! stays right when the pendulum passes the horizontal (|φ| > 90°).

use super::fibre::Vec2;
use super::scalar::Scalar;

/// Position and velocity of the attachment point D.
#[inline]
pub fn attachment<S: Scalar>(d: f64, phi: S, omega: S) -> (Vec2<S>, Vec2<S>) {
    attachment_at(d, phi.sin_cos(), omega)
}

/// [`attachment`] from `(sin φ, cos φ)`, for a caller that needs them for
/// more than D (the chain kernel: also [`gravity_moment`]).
#[inline(always)]
pub fn attachment_at<S: Scalar>(d: f64, (s, c): (S, S), omega: S) -> (Vec2<S>, Vec2<S>) {
    // Products in the order `(d ω) c`, the same roundings as before generics.
    ([s * d, c * d], [omega * d * c, -(omega * d * s)])
}

/// Contribution to `I_A φ̈` of the force `force` acting at point `at`.
#[inline]
pub fn moment(at: Vec2, force: Vec2) -> f64 {
    at[1] * force[0] - at[0] * force[1]
}

/// Contribution of gravity to `I_A φ̈`: `m g (l/2) sin φ` (eq. 1, centre of mass at l/2).
#[inline(always)]
pub fn gravity_moment(m: f64, g: f64, l: f64, sin_phi: f64) -> f64 {
    m * g * 0.5 * l * sin_phi
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moment_matches_eq_1_lever_arm() {
        // Fibre 1 from D to B at φ = 0.3: moment = F d cos φ (a + x_B) / l_v1.
        let (d, a, phi, f) = (0.75, 1.2, 0.3, 10.0);
        let (dp, _) = attachment(d, phi, 0.0);
        let r = [a - dp[0], -dp[1]];
        let l = r[0].hypot(r[1]);
        let m = moment(dp, [f * r[0] / l, f * r[1] / l]);
        assert!((m - f * d * phi.cos() * a / l).abs() < 1e-12);
    }
}
