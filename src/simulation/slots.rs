//! Slot writing: the outputs, the continuous states with their derivatives
//! and the calculated parameters, written into the slots of the model
//! description's variables; and the per-mass reads of the array variables.

use super::Simulation;
use crate::model_description::arrays::Quantity;
use crate::model_description::{index_of, Causality, Kind, CONTINUOUS_STATES, N_MASSES, VARIABLES};
use crate::physics::model::Model;
use crate::physics::parameters::Parameters;
use crate::values::Values;

impl Simulation {
    /// Writes the outputs for the current time, state and inputs.
    pub fn write_outputs(&self, values: &mut Values) {
        let anchors = self.excitation.anchors(self.t);
        self.outputs.evaluate(&self.model, &anchors, &self.y, |slot, v| values.set_at(slot, v));
    }

    /// Writes the continuous states and their derivatives (one evaluation of
    /// the right-hand side: only for reads that ask for them).
    pub fn write_states(&self, values: &mut Values) {
        let y = &self.y[..];
        let dy = self.state_derivatives(&self.current_branches());
        for (s, i) in self.state_slots.iter().zip(self.model.layout().fmi_order()) {
            values.set_at(s.state, y[i]);
            values.set_at(s.derivative, dy[i]);
        }
    }

    /// State `k` (`x`, `y`, `ẋ`, `ẏ`) of the masses 1..n of `fibre` (0, 1), or with
    /// `derivative` its time derivative (the branches as [`Self::write_states`] takes them).
    pub fn mass_states(&self, fibre: usize, k: usize, derivative: bool) -> Vec<f64> {
        let layout = self.model.layout();
        let dy = if derivative { self.state_derivatives(&self.current_branches()) } else { vec![] };
        let y = if derivative { &dy } else { &self.y };
        (1..=layout.n).map(|j| y[layout.mass(fibre, j) + k]).collect()
    }

    /// The event indicators of the segments of `fibre` (0, 1), from D to its anchor: their
    /// elongations `l − l0` with the switching hysteresis ([`Self::event_indicators`]).
    pub fn segment_indicators(&self, fibre: usize) -> Vec<f64> {
        let mut g = vec![0.0; self.model.switch_count()];
        self.event_indicators(&mut g);
        let per_fibre = g.len() / 2;
        g[fibre * per_fibre..(fibre + 1) * per_fibre].to_vec()
    }

    /// The values of `quantity` of the description with arrays (`n_masses` of them for an
    /// array).
    pub fn quantity(&self, quantity: Quantity) -> Vec<f64> {
        match quantity {
            Quantity::State { fibre, k } => self.mass_states(fibre, k, false),
            Quantity::Derivative { fibre, k } => self.mass_states(fibre, k, true),
            Quantity::Elongation(fibre) => self.segment_indicators(fibre).split_off(1),
            Quantity::ElongationD(fibre) => vec![self.segment_indicators(fibre)[0]],
        }
    }

    /// The branches of the derivatives a read of the states sees: in Model Exchange the
    /// locked ones (as `fmi2GetDerivatives`), else eq. 2's, those the next step starts with.
    pub(super) fn current_branches(&self) -> Vec<bool> {
        let mut taut = self.taut.clone();
        if !self.branches_held {
            let mut g = vec![0.0; taut.len()];
            self.model.branches(&self.excitation, self.t, &self.y, &mut taut, &mut g);
        }
        taut
    }
}

/// The slots of a continuous state and of its derivative.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct StateSlots {
    state: usize,
    derivative: usize,
}

/// The slots of the model description's continuous states that `model` has:
/// all of them with the described layout, else φ and ω only.
pub(super) fn state_slots(model: &Model) -> Vec<StateSlots> {
    let slot = |vr| index_of(Kind::Real, vr).expect("generated from the model description");
    let described = model.layout().n == N_MASSES;
    (CONTINUOUS_STATES.iter().take(if described { CONTINUOUS_STATES.len() } else { 2 }))
        .map(|s| StateSlots { state: slot(s.vr), derivative: slot(s.derivative_vr) })
        .collect()
}

/// Writes the calculated parameters of `params`: each of the model
/// description with its formula ([`Parameters::calculated`], which has one
/// for each: a unit test there), so that adding one needs no code here.
pub fn write_calculated_parameters(params: &Parameters, values: &mut Values) {
    let calculated = VARIABLES.iter().enumerate();
    for (slot, v) in calculated.filter(|(_, v)| v.causality == Causality::CalculatedParameter) {
        if let Some(value) = params.calculated(v.name) {
            values.set_at(slot, value);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::Method;
    use super::*;
    use crate::model_description::vr;
    use crate::physics::excitation::{Excitation, LinearInput};

    #[test]
    fn input_x_shifts_both_anchors() {
        let p = Parameters { n_masses: 0, ..Parameters::default() };
        let exc = Excitation {
            x0: 0.0,
            f: 5.0,
            x: LinearInput { value: 0.01, ..Default::default() },
            ..Default::default()
        };
        let sim = Simulation::new(&p, exc, 1e-4, 0.0, Method::Automatic);
        let mut v = Values::start();
        sim.write_outputs(&mut v);
        assert_eq!((v.real(vr::X_B), v.real(vr::X_C)), (0.01, 0.01));
        // B moves away from the pivot and C towards it: fibre 1 stretches, fibre 2 slackens.
        assert!(v.real(vr::F_V1) > 0.0 && v.real(vr::F_V2) == 0.0);
    }
}
