//! Time integration of the model's ordinary differential equations.
//!
//! Two one-step methods, the explicit DOPRI5 ([`dopri5`]) and the linearly
//! implicit Rodas4 with a banded Jacobian ([`rodas4`]), run on one step loop
//! ([`stepping`]). Its whole memory is a small `Clone` struct (step-size
//! proposal, controller history, preallocated buffers): stopping exactly at
//! every communication point costs it nothing, and snapshotting it is a copy.
//! Why these two, and when each: `docs/solver.md`.
//!
//! The fibre law switches between slack and taut: the right-hand side jumps
//! (the damping term of eq. 2). Stepping over a jump costs any method its
//! order, and its error estimate does not see the loss. So the loop
//! integrates each branch as a smooth system and stops exactly where a
//! switching function changes sign ([`events`]), located on the dense output.

pub mod dopri5;
pub mod events;
pub mod rodas4;
pub mod second_order;
pub mod stepping;
#[cfg(test)]
pub(crate) mod test_systems;

pub use dopri5::Dopri5;
pub use rodas4::Rodas4;
pub use second_order::{Accelerations, SecondOrder};
pub use stepping::{Method, Stepper};

use crate::banded::Banded;

/// A first-order system `dy/dt = f(t, y)`.
pub trait OdeSystem {
    /// Evaluates `dy = f(t, y)`.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);

    /// The band `(kl, ku)` of `∂f/∂y`: `∂f_i/∂y_j = 0` unless
    /// `j − ku <= i <= j + kl`. `None`: unknown (dense).
    fn bandwidth(&self) -> Option<(usize, usize)> {
        None
    }

    /// Writes `∂f/∂y` at `(t, y)` into `jac`, which is zero on entry and has
    /// at least the band of [`Self::bandwidth`]. Returns `false` when the
    /// system does not provide it (the solver then differentiates numerically).
    fn jacobian(&self, _t: f64, _y: &[f64], _jac: &mut Banded) -> bool {
        false
    }

    /// Writes `∂f/∂t` at `(t, y)` into `ft`. Returns `false` when the system
    /// does not provide it (the solver then differentiates numerically).
    fn time_derivative(&self, _t: f64, _y: &[f64], _ft: &mut [f64]) -> bool {
        false
    }

    /// For a first-order form of a second-order system: `Some(v)` when
    /// `f_i(t, y) = y_v` identically (state `i` a position, `v` its
    /// velocity). When every state is a position or the velocity of one and
    /// [`Self::reduced_bandwidth`] gives their band, an implicit solver
    /// eliminates the positions from its linear systems.
    fn velocity_of(&self, _i: usize) -> Option<usize> {
        None
    }

    /// For a system with [`Self::velocity_of`]: `(kl, ku)` of the
    /// accelerations' dependence on the pairs, numbered in the order of their
    /// positions among the states: `∂v̇_a/∂(q_b, v_b) = 0` unless
    /// `b − ku <= a <= b + kl`. `None`: the solver does not reduce.
    fn reduced_bandwidth(&self) -> Option<(usize, usize)> {
        None
    }

    /// For a system with [`Self::reduced_bandwidth`]: `Some(c)` when the
    /// pairs before `c` and those after it couple only through pair `c`
    /// (`∂v̇_a/∂(q_b, v_b) = 0` for `a < c < b` and `b < c < a`), two chains
    /// and their border, which the solver then factorises side by side.
    fn reduced_border(&self) -> Option<usize> {
        None
    }

    /// For a system with [`Self::reduced_bandwidth`]: writes every row of
    /// the accelerations' Jacobians `K = ∂v̇/∂q`, `C = ∂v̇/∂v` at `(t, y)`
    /// into `acc`. Returns `false` when the system does not provide them
    /// (the solver then takes them from the full Jacobian).
    fn accelerations(&self, _t: f64, _y: &[f64], _acc: &mut Accelerations) -> bool {
        false
    }

    /// Number of switching functions `g_i(t, y)`. A non-smooth system keeps
    /// the branch of its right-hand side fixed while the solver steps
    /// (discontinuity locking: each `g_i` changes the branch only when it
    /// changes sign); the solver stops at the first sign change so the caller
    /// can switch the branch there. 0 for a smooth system.
    fn switch_count(&self) -> usize {
        0
    }

    /// Evaluates the switching functions into `g` (length [`Self::switch_count`]).
    fn switches(&self, _t: f64, _y: &[f64], _g: &mut [f64]) {}

    /// The states switching function `i` reads, when [`Self::switch`]
    /// evaluates it alone (locating a switch then interpolates just those);
    /// `None`, the default: only [`Self::switches`] evaluates it.
    fn switch_inputs(&self, _i: usize) -> Option<SwitchInputs> {
        None
    }

    /// Switching function `i` at `(t, y)`, reading `y` only at
    /// [`Self::switch_inputs`]: the value [`Self::switches`] gives, bit for
    /// bit. The default evaluates them all (and allocates): a system with
    /// switch inputs overrides it.
    fn switch(&self, i: usize, t: f64, y: &[f64]) -> f64 {
        let mut g = vec![0.0; self.switch_count()];
        self.switches(t, y, &mut g);
        g[i]
    }

    /// [`Self::rhs`] and [`Self::switches`] at one point: a system that
    /// computes both from the same intermediate values does it in one pass.
    fn rhs_and_switches(&self, t: f64, y: &[f64], dy: &mut [f64], g: &mut [f64]) {
        self.rhs(t, y, dy);
        self.switches(t, y, g);
    }
}

/// The states one switching function reads ([`OdeSystem::switch_inputs`]):
/// at most [`SwitchInputs::MAX`], held inline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SwitchInputs {
    states: [usize; Self::MAX],
    len: usize,
}

impl SwitchInputs {
    pub const MAX: usize = 8;

    /// Appends `states` (up to [`Self::MAX`] in all).
    pub fn extend(&mut self, states: impl IntoIterator<Item = usize>) {
        for i in states {
            self.states[self.len] = i;
            self.len += 1;
        }
    }
}

impl std::ops::Deref for SwitchInputs {
    type Target = [usize];
    fn deref(&self) -> &[usize] {
        &self.states[..self.len]
    }
}

/// How a call of `integrate` ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// At the requested end time.
    Reached,
    /// Just past the first sign change of a switching function (before the
    /// end time): the caller switches branches and integrates on.
    Switched,
}

/// Error tolerances of the step-size control: a step is accepted when the
/// RMS of `err_i / (atol + rtol·|y_i|)` is at most one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    pub rtol: f64,
    pub atol: f64,
}

impl Tolerance {
    /// `rtol = atol = tol`, the FMI convention of this FMU.
    pub fn uniform(tol: f64) -> Self {
        Self { rtol: tol, atol: tol }
    }
}

/// Counters of the work done so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    pub accepted: u64,
    pub rejected: u64,
    pub rhs_evals: u64,
}

/// Why the integration stopped before the requested time. The state is left
/// at the last accepted step, at time `t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolverError {
    /// The step size fell below the resolution of `t`.
    StepTooSmall { t: f64, h: f64 },
    /// More steps than allowed for one call.
    TooManySteps { t: f64, steps: u64 },
    /// The right-hand side is not finite at the current state.
    NonFinite { t: f64 },
}

impl std::fmt::Display for SolverError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolverError::StepTooSmall { t, h } => write!(
                f,
                "the step size fell to {h:e} s at t = {t} s: the system is too stiff or \
                 singular for these parameters"
            ),
            SolverError::TooManySteps { t, steps } => write!(
                f,
                "more than {steps} integration steps in one communication step (stopped at \
                 t = {t} s): the parameters make the system too stiff"
            ),
            SolverError::NonFinite { t } => write!(
                f,
                "the state or its derivative became non-finite at t = {t} s: the motion \
                 diverged for these parameters"
            ),
        }
    }
}
