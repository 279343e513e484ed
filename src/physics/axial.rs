//! The Jacobian of the stiff part of the point-mass model alone: the axial
//! spring-damper coupling of the point masses, for the linearly implicit
//! W-method [`crate::solver::Ros2w`].
//!
//! Splitting (notation of [`super::jacobian`]): a taut segment between
//! nodes `p` and `q` pulls `p` with `F = T u`. Its full derivatives are
//! `G_r = k u uᵀ + (b/l) u (P w)ᵀ + (T/l) P` and `G_w = b u uᵀ`. The stiff
//! part is the axial one,
//!
//! ```text
//! A_r = k u uᵀ,   A_w = b u uᵀ
//! ```
//!
//! with eigenvalues up to `4 b_s/m_p` (overdamped axial modes, ~1e5 s⁻¹
//! with 10 steel masses) and `2 √(k_s/m_p)`. Left explicit: the geometric
//! (transverse) stiffness `(T/l) P` — undamped transverse modes of a few
//! 1e3 s⁻¹ at the tensions of the default case —, the damping's rotation
//! term `(b/l) u (P w)ᵀ`, gravity, and every coupling to the pendulum (the
//! `φ, ω` columns and rows: `I_A` is large, its rates are slow). A mass
//! next to D or to an anchor keeps its own diagonal block of that segment:
//! D and the anchor act on it as fixed points.
//!
//! Rows and columns as in [`Model::jacobian`]; the position rows carry
//! their ones, so the matrix keeps the second-order form `[[0, I], [K, C]]`
//! that [`crate::solver::SecondOrder`] reduces.

use super::excitation::Excitation;
use super::fibre::Element;
use super::model::Model;
use super::pendulum::attachment;
use crate::solver::Banded;

impl Model {
    /// Adds the axial part `∂f_ax/∂y` (module docs) at `(t, y)` on the
    /// branches `taut` to `jac`, which must be zero on entry and have the
    /// band [`Self::jacobian_bandwidth`].
    pub fn axial_jacobian(
        &self,
        exc: &Excitation,
        t: f64,
        y: &[f64],
        taut: &[bool],
        jac: &mut Banded,
    ) {
        let (n, lay, inv_m, law) = (self.layout.n, self.layout, self.inv_mass, self.segment);
        let pend = lay.pendulum();
        jac.add(pend, pend + 1, 1.0);
        for f in 0..2 {
            for j in 1..=n {
                let o = lay.mass(f, j);
                jac.add(o, o + 2, 1.0);
                jac.add(o + 1, o + 3, 1.0);
            }
        }
        let d = attachment(self.p.d, y[pend], y[pend + 1]);
        for (f, &anchor) in self.anchors(exc, t).iter().enumerate() {
            for j in 0..=n {
                if !taut[f * (n + 1) + j] {
                    continue;
                }
                let (p, q) = (self.node(f, j, y, d, anchor), self.node(f, j + 1, y, d, anchor));
                let e = Element::between(p.0, p.1, q.0, q.1);
                if law.clamp && law.k * (e.length - law.rest) + law.b * e.rate <= 0.0 {
                    continue;
                }
                // Masses at the ends (None: D or the anchor, held fixed here).
                let ends = [(j >= 1).then(|| lay.mass(f, j)), (j < n).then(|| lay.mass(f, j + 1))];
                let u = e.unit;
                for (row_end, sign_row) in [(ends[0], 1.0), (ends[1], -1.0)] {
                    let Some(r) = row_end else { continue };
                    // Row end gets sign_row · F; ∂F/∂(q − p) = A.
                    for (col_end, sign_col) in [(ends[0], -1.0), (ends[1], 1.0)] {
                        let Some(c) = col_end else { continue };
                        let s = sign_row * sign_col * inv_m;
                        for a in 0..2 {
                            for b in 0..2 {
                                let uu = s * u[a] * u[b];
                                jac.add(r + 2 + a, c + b, law.k * uu);
                                jac.add(r + 2 + a, c + 2 + b, law.b * uu);
                            }
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::physics::excitation::Excitation;
    use crate::physics::model::Model;
    use crate::physics::parameters::Parameters;
    use crate::solver::Banded;

    #[test]
    fn axial_part_is_the_full_jacobian_less_transverse_and_pendulum_terms() {
        // On a straight chain at rest with zero tension the geometric and
        // rotation terms vanish (T = 0, w = 0): between masses the axial
        // part equals the full Jacobian; it differs only in the pendulum's
        // rows and columns.
        let p = Parameters { n_masses: 4, ..Parameters::default() };
        let m = Model::new(&p);
        let exc = Excitation::default();
        let y = m.initial_state(&exc, 0.0);
        let taut = vec![true; m.switch_count()];
        let (kl, ku) = m.jacobian_bandwidth();
        let (mut full, mut axial) = (Banded::new(y.len(), kl, ku), Banded::new(y.len(), kl, ku));
        m.jacobian(&exc, 0.0, &y, &taut, &mut full);
        m.axial_jacobian(&exc, 0.0, &y, &taut, &mut axial);
        let pend = m.layout().pendulum();
        let mut compared = 0;
        for i in 0..y.len() {
            for j in i.saturating_sub(kl)..=(i + ku).min(y.len() - 1) {
                if [i, j].iter().any(|&k| k == pend + 1 || (k == pend && i != pend)) {
                    continue;
                }
                let (a, b) = (full.get(i, j), axial.get(i, j));
                assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "({i}, {j}): {a} vs {b}");
                compared += (a != 0.0) as usize;
            }
        }
        assert!(compared > 100, "{compared} non-zero entries compared");
        // A slack segment contributes nothing.
        let mut slack = Banded::new(y.len(), kl, ku);
        m.axial_jacobian(&exc, 0.0, &y, &vec![false; m.switch_count()], &mut slack);
        let o = m.layout().mass(0, 2);
        assert_eq!(slack.get(o + 2, o), 0.0);
        assert!(axial.get(o + 2, o) != 0.0 || axial.get(o + 3, o + 1) != 0.0);
    }
}
