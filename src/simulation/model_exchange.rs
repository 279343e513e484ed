//! Model Exchange: the master integrates, setting time and states and
//! reading derivatives and event indicators, while the branches of the fibre
//! segments stay locked between events ([`Simulation::hold_branches`]).

use super::Simulation;
use crate::physics::switching;
use fmi_export::model::Layout;

/// The order of the continuous states a master sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateOrder {
    /// φ, ω, then per mass `[x, y, ẋ, ẏ]` (the FMI 2.0 description's scalars).
    PerMass = 0,
    /// φ, ω, then per fibre all x, all y, all ẋ, all ẏ (the FMI 3.0 description's arrays);
    /// the discriminants index `Simulation::orders`.
    PerArray = 1,
}

impl StateOrder {
    /// The order of the continuous states in the description of `layout`: per mass (scalars)
    /// or per array (its `ContinuousStateDerivative` elements, arrays row-major).
    pub fn of(layout: Layout) -> Self {
        match layout {
            Layout::Scalars => StateOrder::PerMass,
            Layout::Arrays => StateOrder::PerArray,
        }
    }
}

impl Simulation {
    /// Model Exchange: from now on the branch of every segment (taut or
    /// slack) is locked and changes only in [`Self::update_branches`], which
    /// the master calls in event mode (`fmi2NewDiscreteStates`). Between
    /// events the right-hand side is then smooth (discontinuity locking), and
    /// the master's solver locates each switch by the sign change of its
    /// event indicator, the segment's elongation.
    /// The branches are those of the current (initial) state alone
    /// ([`Self::initial_branches`]): the master may have set the states in
    /// initialization mode.
    pub fn hold_branches(&mut self) {
        self.branches_held = true;
        self.initial_branches();
    }

    /// Switches the segments whose indicator crossed zero (event mode,
    /// [`Model::switch_branches`](crate::physics::model::Model::switch_branches)).
    /// Returns the number of segments that switched.
    pub fn update_branches(&mut self) -> usize {
        let before = self.taut.clone();
        self.select_branches();
        before.iter().zip(&self.taut).filter(|(a, b)| a != b).count()
    }

    /// Number of segments whose indicator is on the other side of zero than
    /// the locked branch: switches the master has not handled yet (a located
    /// root before its event, or two sign changes within one of its steps).
    pub fn missed_switches(&self) -> usize {
        let (mut taut, mut g) = (self.taut.clone(), self.elongation.clone());
        self.model.switch_branches(&self.excitation, self.t, &self.y, &mut taut, &mut g);
        taut.iter().zip(&self.taut).filter(|(a, b)| a != b).count()
    }

    /// Sets the time (`fmi2SetTime`).
    pub fn set_time(&mut self, t: f64) {
        self.t = t;
    }

    /// Number of continuous states.
    pub fn state_count(&self) -> usize {
        self.y.len()
    }

    /// Offsets into the state vector in `order` (computed once: this was the largest
    /// cost of fmi2SetContinuousStates and fmi2GetDerivatives).
    fn offsets(&self, order: StateOrder) -> &[usize] {
        &self.orders[order as usize]
    }

    /// The continuous states in `order`.
    pub fn continuous_states(&self, order: StateOrder, x: &mut [f64]) {
        for (x, &i) in x.iter_mut().zip(self.offsets(order)) {
            *x = self.y[i];
        }
    }

    /// Sets the continuous states, given in `order`.
    pub fn set_continuous_states(&mut self, order: StateOrder, x: &[f64]) {
        let Self { y, orders, .. } = self;
        for (&x, &i) in x.iter().zip(&orders[order as usize]) {
            y[i] = x;
        }
    }

    /// The derivatives of the continuous states (in `order`) with the locked branches.
    pub fn derivatives(&self, order: StateOrder, dx: &mut [f64]) {
        let dy = self.state_derivatives(&self.taut);
        for (dx, &i) in dx.iter_mut().zip(self.offsets(order)) {
            *dx = dy[i];
        }
    }

    /// The event indicators, fibre 1 then fibre 2, each from D to its anchor:
    /// the elongation `l − l0` of every segment shifted by the switching
    /// hysteresis towards its locked branch (`+δ` taut, `−δ` slack,
    /// [`switching::indicator`]), so a segment switches where its indicator
    /// changes sign and its indicator is at least `δ` from zero after an event.
    pub fn event_indicators(&self, g: &mut [f64]) {
        self.model.switches(&self.excitation, self.t, &self.y, g);
        for (g, &taut) in g.iter_mut().zip(&self.taut) {
            *g = switching::indicator(taut, *g);
        }
    }

    /// `dy/dt` in state-vector order with the branches `taut`.
    pub(super) fn state_derivatives(&self, taut: &[bool]) -> Vec<f64> {
        let mut dy = vec![0.0; self.y.len()];
        let chain = &mut self.chain.0.borrow_mut();
        chain.set_branches(taut);
        self.model.derivatives_in(chain, &self.excitation, self.t, &self.y, &mut dy, None);
        dy
    }
}
