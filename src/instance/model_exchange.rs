//! Model Exchange (FMI 2.0 and 3.0): the master integrates the model with its own
//! solver. It sets the time and the continuous states, reads the state
//! derivatives and the event indicators, and handles state events in event
//! mode.
//!
//! - Continuous states: φ, ω and the point masses' `[x, y, ẋ, ẏ]`, in the order of the
//!   front end's model description ([`crate::simulation::StateOrder`]: FMI 2.0 per mass,
//!   FMI 3.0 per array).
//! - Event indicators: the elongation `l − l0` of every fibre segment
//!   (`2 (n_masses + 1)`) shifted by the switching hysteresis towards its branch
//!   (`crate::physics::switching::indicator`): a segment turns taut or slack where its
//!   indicator changes sign, and no indicator is at round-off level at the start or after
//!   an event.
//! - Discontinuity locking: in continuous-time mode every segment keeps the
//!   branch of eq. 2 (taut or slack) it had at the last event, so the
//!   derivatives are smooth between events; `fmi2NewDiscreteStates` (`fmi3UpdateDiscreteStates`) switches
//!   the segments whose indicator changed sign. The states do not jump at
//!   these events, and there are no time events (the excitation is smooth).
//!   A root finder sees only sign changes between its steps' ends, so a
//!   segment that crosses twice within a step goes unseen: after each
//!   completed step `fmi2CompletedIntegratorStep` (`fmi3...`) compares the locked
//!   branches with the indicators and asks for a (step) event where they
//!   disagree.
//! - `n_masses` fixes the number of states: a Model Exchange instance of the description with
//!   scalars (FMI 2.0) accepts only the value of its model description
//!   (`Pendulum::fixed_layout`); one with arrays (FMI 3.0) sets it in Configuration Mode, and
//!   its counts follow.

use super::{FmiError, FmiResult, Pendulum};
use crate::model_description::{index_of, vr, Kind, Variable};
use crate::simulation::Simulation;
use fmi_export::table::check_count;
use fmi_export::Model;
use std::sync::OnceLock;

impl Pendulum {
    /// `n_masses` of the values (the layout the simulation is built for). Its slot is looked
    /// up once: every Model Exchange call checks its array length against it.
    pub fn n_masses(&self) -> usize {
        static SLOT: OnceLock<usize> = OnceLock::new();
        let slot = *SLOT
            .get_or_init(|| index_of(Kind::Integer, vr::N_MASSES).expect("n_masses is a variable"));
        self.run.values.slots()[slot] as usize
    }

    /// `n_masses` of an instance that keeps the state layout of its description
    /// ([`super::fixed_layout`]: Model Exchange with scalars) is that of the description.
    pub(super) fn check_layout(&self, variable: &Variable, value: f64) -> Result<(), String> {
        let n_masses = variable.kind == Kind::Integer && variable.vr == vr::N_MASSES;
        match self.fixed_layout.filter(|&n| n_masses && value != n as f64) {
            None => Ok(()),
            Some(n) => Err(format!(
                "n_masses = {value}: n_masses fixes the number of continuous states (8 n_masses \
                 + 2) and event indicators (2 n_masses + 2), so a Model Exchange instance of this \
                 FMU runs n_masses = {n} only; build an FMU for {value} with \
                 `cargo run --release -p fmu-build -- --n-masses {value}`, use the FMI 3.0 FMU \
                 (any n_masses), or use Co-Simulation"
            )),
        }
    }

    /// The simulation, rebuilt from the values if they changed
    /// (initialization mode).
    pub fn current(&mut self) -> FmiResult<&mut Simulation> {
        if self.run.stale || self.run.simulation.is_none() {
            self.rebuild()?;
        }
        Ok(self.run.simulation.as_mut().expect("built above"))
    }

    /// The simulation the outputs and their derivatives are read from, brought up to date.
    pub(super) fn current_simulation(&mut self) -> FmiResult<&Simulation> {
        if self.run.stale {
            self.rebuild()?;
        }
        self.run
            .simulation
            .as_ref()
            .ok_or_else(|| FmiError::error("the model has not been initialized; call Reset"))
    }

    /// `Ok` when an array of `n` elements (`what` of a call) matches the expected count.
    pub fn check_count(&self, n: usize, expected: usize, what: &str) -> FmiResult {
        check_count(n, expected, what, || {
            let n = self.n_masses();
            format!(
                "n_masses = {n}: 8 n_masses + 2 continuous states, 2 n_masses + 2 event indicators"
            )
        })
    }

    /// `Ok` if `n` is the number of continuous states (`nx` of a call).
    pub fn check_state_count(&self, n: usize) -> FmiResult {
        self.check_count(n, self.number_of_continuous_states(), "nx")
    }
}
