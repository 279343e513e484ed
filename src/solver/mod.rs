//! Time integration of the model's ordinary differential equations.
//!
//! The solver is a one-step method whose whole memory is a small `Clone`
//! struct (step-size proposal, controller history, preallocated stage
//! buffers): stopping exactly at every communication point costs it nothing,
//! and snapshotting it is a copy. The choice follows the measurements in
//! `shared/notes/integrator-study.md`: for this non-smooth, moderately stiff
//! model an explicit embedded Runge–Kutta pair beats implicit and multistep
//! codes by 3–4x at the paper's tolerance.

pub mod dopri5;

pub use dopri5::Dopri5;

/// A first-order system `dy/dt = f(t, y)`.
pub trait OdeSystem {
    /// Evaluates `dy = f(t, y)`.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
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
