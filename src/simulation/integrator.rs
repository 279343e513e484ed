//! The dispatch to the integration methods: a simulation holds one
//! [`Integrator`] and calls it through the [`Integrate`] trait, whatever the
//! method; each method knows the length of its FMU-state memory.

use super::{Method, Rhs};
use crate::physics::model::Model;
use crate::solver::{self, Dopri5, Outcome, Rodas4, SolverError, Stats, Stepper, Tolerance};

/// What a simulation asks of its integrator, whatever the method.
pub(super) trait Integrate {
    fn integrate(
        &mut self,
        sys: &Rhs<'_>,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        max_steps: u64,
    ) -> Result<Outcome, SolverError>;
    fn stats(&self) -> Stats;
    fn restart(&mut self);
    fn memory(&self) -> Vec<f64>;
    fn set_memory(&mut self, memory: &[f64], stats: Stats);
}

impl<M: solver::Method> Integrate for Stepper<M> {
    fn integrate(
        &mut self,
        sys: &Rhs<'_>,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        max_steps: u64,
    ) -> Result<Outcome, SolverError> {
        Stepper::integrate(self, sys, t, y, t_end, max_steps)
    }
    fn stats(&self) -> Stats {
        Stepper::stats(self)
    }
    fn restart(&mut self) {
        Stepper::restart(self)
    }
    fn memory(&self) -> Vec<f64> {
        Stepper::memory(self)
    }
    fn set_memory(&mut self, memory: &[f64], stats: Stats) {
        Stepper::set_memory(self, memory, stats)
    }
}

/// The integrator of a simulation: one of the two one-step methods, used
/// through [`Integrate`]. One per simulation, so the size difference of the
/// variants does not matter.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub(super) enum Integrator {
    Explicit(Dopri5),
    Stiff(Rodas4),
}

impl Integrator {
    /// The integrator of a resolved `method` for `model`'s `dim` states.
    pub(super) fn new(method: Method, model: &Model, dim: usize, tol: Tolerance) -> Self {
        match method {
            Method::Stiff => Integrator::Stiff(Rodas4::new(dim, tol, model.jacobian_bandwidth())),
            _ => Integrator::Explicit(Dopri5::new(dim, tol)),
        }
    }

    /// The length of the memory an FMU state keeps for a resolved `method`.
    pub(super) fn memory_len(method: Method) -> usize {
        match method {
            Method::Stiff => Rodas4::MEMORY_LEN,
            _ => Dopri5::MEMORY_LEN,
        }
    }

    pub(super) fn get(&self) -> &dyn Integrate {
        match self {
            Integrator::Explicit(s) => s,
            Integrator::Stiff(s) => s,
        }
    }

    pub(super) fn get_mut(&mut self) -> &mut dyn Integrate {
        match self {
            Integrator::Explicit(s) => s,
            Integrator::Stiff(s) => s,
        }
    }
}
