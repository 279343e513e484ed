//! Co-Simulation: the simulation integrates with its own solver to each
//! communication point, switching the fibre segments between slack and taut
//! where their elongation changes sign, within a step budget.

use super::{excitation, Rhs, Simulation};
use crate::physics::parameters::Parameters;
use crate::solver::{Outcome, SolverError};

/// Budget of attempted solver steps for one call of [`Simulation::advance`]:
/// a base plus a rate per simulated second. The default case needs 3e4
/// steps/s (n = 10) and about 8e5 at n = 50; an absurdly stiff parameter set
/// needs far more and fails instead of hanging.
pub fn step_budget(span: f64) -> u64 {
    const BASE: f64 = 2e5;
    const PER_SECOND: f64 = 2e6;
    /// At most a minute or so of computation, whatever span is asked for.
    const CAP: f64 = 5e7;
    (BASE + PER_SECOND * span.max(0.0)).min(CAP) as u64
}

impl Simulation {
    /// Takes the tunable parameters of `params` (set between steps); the
    /// solver restarts when one of them changed the right-hand side.
    pub fn retune(&mut self, params: &Parameters) {
        let tuned = excitation(params, self.excitation.x, self.excitation.psi);
        if tuned != self.excitation {
            self.excitation = tuned;
            self.solver.get_mut().restart();
        }
    }

    /// Integrates to exactly `t_end`, switching segments between slack and
    /// taut where their elongation changes sign. On error the state stays at
    /// the last accepted solver step, whose time [`Self::time`] reports.
    pub fn advance(&mut self, t_end: f64) -> Result<(), SolverError> {
        let total = step_budget(t_end - self.t);
        let mut budget = total;
        loop {
            // Inputs may have jumped since the last call: branches from the state.
            self.select_branches();
            let rhs = Rhs::new(&self.model, &self.excitation, &self.taut, &self.chain.0);
            let before = self.solver.get().stats();
            let outcome = self
                .solver
                .get_mut()
                .integrate(&rhs, &mut self.t, &mut self.y, t_end, budget)
                .map_err(|e| match e {
                    SolverError::TooManySteps { t, .. } => {
                        SolverError::TooManySteps { t, steps: total }
                    }
                    other => other,
                })?;
            let after = self.solver.get().stats();
            budget = budget.saturating_sub(
                after.accepted + after.rejected - before.accepted - before.rejected,
            );
            if outcome == Outcome::Reached {
                return Ok(());
            }
            if budget == 0 {
                return Err(SolverError::TooManySteps { t: self.t, steps: total });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::Method;
    use super::*;
    use crate::physics::excitation::Excitation;

    #[test]
    fn energy_is_conserved_without_damping_and_excitation() {
        for n in [0, 3, 10] {
            let p = Parameters { b_v: 0.0, phi_start: 0.05, n_masses: n, ..Parameters::default() };
            let exc = Excitation { x0: 0.0, f: 5.0, ..Default::default() };
            let mut sim = Simulation::new(&p, exc, 1e-9, 0.0, Method::Explicit);
            let e0 = sim.energy();
            let mut worst: f64 = 0.0;
            for i in 1..=50 {
                sim.advance(i as f64 * 0.01).unwrap();
                worst = worst.max((sim.energy() - e0).abs());
            }
            // A swing of 0.05 rad stores ~4 J in the fibres; at tol 1e-9 the
            // drift over 0.5 s (2.5 periods, ~10 slack/taut switches of each
            // segment) stays far below 1e-6 of it.
            let swing = p.equilibrium_stiffness() * 0.05 * 0.05 / 2.0;
            assert!(worst < 1e-6 * swing, "n = {n}: energy drift {worst} J of {swing} J");
        }
    }

    #[test]
    fn free_vibration_has_the_natural_period() {
        // Amplitude 1e-5 rad: the piecewise-linear fibre law shifts the
        // frequency by about -0.29 x amplitude [rad] (measured 2.9e-4 at 1e-3,
        // 2.9e-5 at 1e-4), here 3e-6.
        let p = Parameters { phi_start: 1e-5, n_masses: 0, ..Parameters::default() };
        let exc = Excitation { x0: 0.0, f: 5.0, ..Default::default() };
        let mut sim = Simulation::new(&p, exc, 1e-12, 0.0, Method::Explicit);
        // Time the upward zero crossings of ω over 20 periods.
        let (dt, mut crossings) = (1e-4, Vec::new());
        let mut prev = sim.state()[1];
        for i in 1..=40_000 {
            sim.advance(i as f64 * dt).unwrap();
            let w = sim.state()[1];
            if prev < 0.0 && w >= 0.0 {
                crossings.push(sim.time() - dt * w / (w - prev));
            }
            prev = w;
        }
        let periods = (crossings.len() - 1) as f64;
        let f = periods / (crossings.last().unwrap() - crossings[0]);
        // Damped frequency f_n sqrt(1 - ζ²), ζ = c/(2 sqrt(K I_A)) with the
        // torsional damping c = b_v (a d/l_eq)² of the one taut fibre (ζ ≈ 0.008).
        let lever = p.a * p.d / p.l_eq();
        let zeta = p.b_v * lever * lever / (2.0 * (p.equilibrium_stiffness() * p.i_a).sqrt());
        let expected = p.f_natural() * (1.0 - zeta * zeta).sqrt();
        assert!((f / expected - 1.0).abs() < 1e-5, "{f} Hz vs {expected} Hz");
    }

    #[test]
    fn explicit_and_stiff_methods_agree_on_the_default_case() {
        // 1 s of the default case at tol 1e-7, and of the massless model and
        // the shortest chains (the reduced bands (0, 0), (2, 2), (3, 3)): the
        // two methods' differences in φ stay within a few 1e-7 rad.
        for n in [0, 1, 2, 10] {
            let p = Parameters { n_masses: n, ..Parameters::default() };
            let exc = Excitation { x0: p.x0, f: p.f, ..Default::default() };
            let mut sims =
                [Method::Explicit, Method::Stiff].map(|m| Simulation::new(&p, exc, 1e-7, 0.0, m));
            let pend = 4 * p.n_masses;
            let mut worst: f64 = 0.0;
            for i in 1..=100 {
                for sim in &mut sims {
                    sim.advance(i as f64 * 0.01).unwrap();
                }
                worst = worst.max((sims[0].state()[pend] - sims[1].state()[pend]).abs());
            }
            assert!(worst < 1e-6, "n {n}: max |Δφ| = {worst}");
        }
    }
}
