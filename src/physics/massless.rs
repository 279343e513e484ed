//! The massless-fibre model of the paper (eqs. 1–4).
//!
//! State `y = [φ, ω]`. Each fibre is a force element between the attachment
//! D and its anchor (B or C) with the law of eq. 2; its length is eq. 3 and its
//! rate `dl/dt = u · (v_anchor − Ḋ)` with `u` the unit vector from D to the
//! anchor. The equation of motion (eq. 1 with the signed moments of
//! [`super::pendulum`]) is
//!
//! ```text
//! I_A φ̈ = −M_z(D, F_v1 u_1) − M_z(D, F_v2 u_2) + m g (l/2) sin φ
//! ```

use super::excitation::Excitation;
use super::fibre::{Element, FibreLaw, Vec2};
use super::parameters::Parameters;
use super::pendulum::{attachment, gravity_moment, moment};

/// Number of states of the massless model.
pub const STATES: usize = 2;

/// Instantaneous forces and geometry of both fibres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FibreState {
    pub fibre1: Element,
    pub fibre2: Element,
    /// Force of fibre 1 on the pendulum [N] (eq. 2).
    pub f_v1: f64,
    /// Force of fibre 2 on the pendulum [N] (eq. 2).
    pub f_v2: f64,
    pub x_b: f64,
    pub x_c: f64,
}

/// The massless-fibre model for one parameter set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Massless {
    p: Parameters,
    fibre: FibreLaw,
}

impl Massless {
    pub fn new(p: &Parameters) -> Self {
        Self {
            p: *p,
            fibre: FibreLaw {
                k: p.k_v,
                b: p.b_v,
                rest: p.l_v0(),
            },
        }
    }

    /// Initial state from `phi_start`, `omega_start`.
    pub fn initial_state(&self) -> [f64; STATES] {
        [self.p.phi_start, self.p.omega_start]
    }

    /// Fibre geometry and forces at time `t` for the pendulum at `(φ, ω)`.
    #[inline]
    pub fn fibres(&self, exc: &Excitation, t: f64, phi: f64, omega: f64) -> FibreState {
        let (dp, dv) = attachment(self.p.d, phi, omega);
        let an = exc.anchors(t);
        let fibre1 = Element::between(dp, dv, [self.p.a + an.x_b, 0.0], [an.v_b, 0.0]);
        let fibre2 = Element::between(dp, dv, [-self.p.a + an.x_c, 0.0], [an.v_c, 0.0]);
        FibreState {
            f_v1: self.fibre.tension(fibre1.length, fibre1.rate),
            f_v2: self.fibre.tension(fibre2.length, fibre2.rate),
            fibre1,
            fibre2,
            x_b: an.x_b,
            x_c: an.x_c,
        }
    }

    /// Right-hand side `dy/dt = [ω, φ̈]`.
    #[inline]
    pub fn derivatives(&self, exc: &Excitation, t: f64, y: &[f64], dy: &mut [f64]) {
        let (phi, omega) = (y[0], y[1]);
        let s = self.fibres(exc, t, phi, omega);
        let (dp, _) = attachment(self.p.d, phi, omega);
        let force = |f: f64, u: Vec2| [f * u[0], f * u[1]];
        let torque = moment(dp, force(s.f_v1, s.fibre1.unit))
            + moment(dp, force(s.f_v2, s.fibre2.unit))
            + gravity_moment(self.p.m, self.p.g, self.p.l, phi);
        dy[0] = omega;
        dy[1] = torque / self.p.i_a;
    }

    /// Mechanical energy [J]: kinetic, gravitational (A at zero) and elastic.
    pub fn energy(&self, exc: &Excitation, t: f64, y: &[f64]) -> f64 {
        let s = self.fibres(exc, t, y[0], y[1]);
        0.5 * self.p.i_a * y[1] * y[1]
            + self.p.m * self.p.g * 0.5 * self.p.l * y[0].cos()
            + self.fibre.energy(s.fibre1.length)
            + self.fibre.energy(s.fibre2.length)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> (Massless, Excitation) {
        let p = Parameters::default();
        (
            Massless::new(&p),
            Excitation {
                x0: 0.0,
                f: p.f,
                ..Default::default()
            },
        )
    }

    #[test]
    fn upright_rest_is_an_equilibrium() {
        let (m, e) = paper();
        let mut dy = [1.0; 2];
        m.derivatives(&e, 0.0, &[0.0, 0.0], &mut dy);
        assert_eq!(dy, [0.0, 0.0]);
    }

    #[test]
    fn lengths_follow_eq_3() {
        let (m, e) = paper();
        let p = Parameters::default();
        let phi: f64 = 0.2;
        let s = m.fibres(&e, 0.0, phi, 0.0);
        let l1 = ((p.d * phi.cos()).powi(2) + (p.a - p.d * phi.sin()).powi(2)).sqrt();
        let l2 = ((p.d * phi.cos()).powi(2) + (p.a + p.d * phi.sin()).powi(2)).sqrt();
        assert!((s.fibre1.length - l1).abs() < 1e-14 && (s.fibre2.length - l2).abs() < 1e-14);
        assert_eq!(s.f_v1, 0.0, "fibre 1 is shortened, hence slack");
        assert!((s.f_v2 - p.k_v * (l2 - p.l_v0())).abs() < 1e-9);
    }

    #[test]
    fn small_angle_stiffness_matches_linearization() {
        // dφ̈/dφ at φ = 0 equals −K/I_A of Parameters::equilibrium_stiffness.
        let (m, e) = paper();
        let p = Parameters::default();
        let h = 1e-7;
        let mut dy = [0.0; 2];
        m.derivatives(&e, 0.0, &[h, 0.0], &mut dy);
        let k = -dy[1] * p.i_a / h;
        assert!(
            (k / p.equilibrium_stiffness() - 1.0).abs() < 1e-5,
            "K = {k}"
        );
    }
}
