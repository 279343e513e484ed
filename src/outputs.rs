//! The Real outputs of the model description as one function
//! `h(t, y, x, ψ)` of time, state and inputs, over any [`Scalar`]: on `f64`
//! it gives the values `fmi2GetReal` returns, on duals their derivatives
//! (`crate::simulation::derivatives`). What each output is and depends on
//! is declared in [`Output`] (`fibre-pendulum-structure`, which `build.rs` shares for
//! `ModelStructure`).

pub use fibre_pendulum_structure::Output;

use crate::model_description::{Causality, Kind, VARIABLES};
use crate::physics::excitation::Anchors;
use crate::physics::model::Model;
use crate::physics::scalar::Scalar;

/// Every Real output with its slot in [`VARIABLES`], found once per
/// simulation (no global state, which would outlive an unloaded library).
#[derive(Clone, Debug, PartialEq)]
pub struct Outputs {
    slots: Vec<(usize, Output)>,
}

impl Default for Outputs {
    fn default() -> Self {
        let slots = (VARIABLES.iter().enumerate())
            .filter(|(_, v)| v.kind == Kind::Real && v.causality == Causality::Output)
            .filter_map(|(slot, v)| Some((slot, Output::of(v.name)?)))
            .collect();
        Self { slots }
    }
}

impl Outputs {
    /// Calls `visit(slot, value)` for every output at the state `y` with the
    /// anchors `an` (from the time and the inputs).
    pub fn evaluate<S: Scalar>(
        &self,
        model: &Model,
        an: &Anchors<S>,
        y: &[S],
        mut visit: impl FnMut(usize, S),
    ) {
        let pend = model.layout().pendulum();
        let fibres = model.fibres_at(an, y);
        let ends = model.ends_at(an, y);
        for &(slot, output) in &self.slots {
            visit(
                slot,
                match output {
                    Output::Phi => y[pend],
                    Output::Omega => y[pend + 1],
                    Output::Force(f) => fibres.force[f],
                    Output::Length(f) => fibres.length[f],
                    Output::AnchorX(f) => fibres.anchor_x[f],
                    Output::Point { fibre, axis, i } => model.fibre_point(y, &ends, fibre, i)[axis],
                },
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::excitation::{Excitation, Instant, LinearInput};
    use crate::physics::parameters::Parameters;
    use crate::physics::scalar::Dual;

    #[test]
    fn dual_evaluation_carries_the_values_unchanged() {
        // The derivatives' evaluation computes, in its value parts, exactly
        // the numbers fmi2GetReal returns: the same code, the same roundings.
        for n in [0, 3, 10] {
            let p = Parameters { n_masses: n, f_pre: 300.0, phi_start: 0.1, ..Default::default() };
            let model = Model::new(&p);
            let input = |value, rate| LinearInput { value, rate, t_ref: 0.0 };
            let exc = Excitation { x0: 0.02, f: 5.0, x: input(0.01, 0.2), psi: input(0.3, 0.5) };
            let t = 0.137;
            let mut y = model.initial_state(&exc, 0.0);
            for (k, v) in y.iter_mut().enumerate() {
                *v += 1e-3 * (k as f64).sin(); // velocities and a bent chain
            }
            let outputs = Outputs::default();
            let mut values = vec![f64::NAN; VARIABLES.len()];
            outputs.evaluate(&model, &exc.anchors(t), &y, |slot, v| values[slot] = v);
            let now = exc.instant(t);
            let seeded = |v: f64, d: f64| Dual::new(v, d);
            let instant = Instant {
                t: seeded(t, 1.0),
                x: seeded(now.x, 0.7),
                x_rate: seeded(now.x_rate, 0.0),
                psi: seeded(now.psi, -0.4),
                psi_rate: seeded(now.psi_rate, 0.0),
            };
            let yd: Vec<Dual> = y.iter().map(|&v| seeded(v, v.cos())).collect();
            let mut duals = vec![f64::NAN; VARIABLES.len()];
            outputs
                .evaluate(&model, &exc.anchors_at(instant), &yd, |slot, v| duals[slot] = v.value);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&values), bits(&duals), "n = {n}");
        }
    }

    #[test]
    fn every_real_output_is_evaluated() {
        // build.rs stops at an output without a declaration; this checks
        // that the library finds each of them, once.
        let outputs = Outputs::default();
        let declared: Vec<usize> = (VARIABLES.iter().enumerate())
            .filter(|(_, v)| v.causality == Causality::Output)
            .map(|(slot, _)| slot)
            .collect();
        let slots: Vec<usize> = outputs.slots.iter().map(|s| s.0).collect();
        assert_eq!(slots, declared);
        assert!(declared.iter().all(|&s| VARIABLES[s].kind == Kind::Real));
    }
}
