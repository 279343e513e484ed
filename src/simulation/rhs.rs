//! The right-hand side adapter: the model, the excitation and the branches
//! of eq. 2 as the [`OdeSystem`] the solver integrates.

use std::cell::RefCell;

use crate::physics::chain::ChainBuffers;
use crate::physics::excitation::Excitation;
use crate::physics::model::Model;
use crate::solver::{Accelerations, OdeSystem, SwitchInputs};

/// The model, the excitation and the branches of eq. 2 form the ODE the
/// solver integrates.
pub(crate) struct Rhs<'a> {
    pub(crate) model: &'a Model,
    pub(crate) excitation: &'a Excitation,
    pub(crate) taut: &'a [bool],
    /// The chain's arrays with the branches `taut`, reused by every
    /// evaluation ([`Model::derivatives_in`]) and kept by the caller across
    /// switches (no allocation per `integrate` call).
    buffers: &'a RefCell<ChainBuffers>,
}

impl<'a> Rhs<'a> {
    /// The system on the branches `taut`, evaluated in `buffers` (made by
    /// [`ChainBuffers::new`] for `model`), which take these branches.
    pub(crate) fn new(
        model: &'a Model,
        excitation: &'a Excitation,
        taut: &'a [bool],
        buffers: &'a RefCell<ChainBuffers>,
    ) -> Self {
        buffers.borrow_mut().set_branches(taut);
        Self { model, excitation, taut, buffers }
    }
}

impl OdeSystem for Rhs<'_> {
    /// Inlined into every stage loop (the kernel call is the loop's body;
    /// left to the heuristics, a build kept one call site out of line).
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let buffers = &mut self.buffers.borrow_mut();
        self.model.derivatives_in(buffers, self.excitation, t, y, dy, None);
    }

    fn bandwidth(&self) -> Option<(usize, usize)> {
        Some(self.model.jacobian_bandwidth())
    }

    fn time_derivative(&self, t: f64, y: &[f64], ft: &mut [f64]) -> bool {
        self.model.time_derivative(self.excitation, t, y, self.taut, ft);
        true
    }

    fn velocity_of(&self, i: usize) -> Option<usize> {
        self.model.velocity_of(i)
    }

    fn reduced_bandwidth(&self) -> Option<(usize, usize)> {
        Some(self.model.reduced_bandwidth())
    }

    fn reduced_border(&self) -> Option<usize> {
        Some(self.model.reduced_border())
    }

    fn accelerations(&self, t: f64, y: &[f64], acc: &mut Accelerations) -> bool {
        self.model.accelerations(self.excitation, t, y, self.taut, acc);
        true
    }

    fn switch_count(&self) -> usize {
        self.model.switch_count()
    }

    /// The segment elongations `l − l0`: the solver stops where one changes
    /// sign, exactly at eq. 2's switch (Model Exchange's hysteresis is for a
    /// master's root finder, [`super::Simulation::hold_branches`]).
    fn switches(&self, t: f64, y: &[f64], g: &mut [f64]) {
        self.model.switches(self.excitation, t, y, g);
    }

    fn switch_inputs(&self, i: usize) -> Option<SwitchInputs> {
        Some(self.model.switch_inputs(i))
    }

    fn switch(&self, i: usize, t: f64, y: &[f64]) -> f64 {
        self.model.switch(self.excitation, i, t, y)
    }

    #[inline]
    fn rhs_and_switches(&self, t: f64, y: &[f64], dy: &mut [f64], g: &mut [f64]) {
        let buffers = &mut self.buffers.borrow_mut();
        self.model.derivatives_in(buffers, self.excitation, t, y, dy, Some(g));
    }
}
