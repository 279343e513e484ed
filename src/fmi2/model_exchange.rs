//! FMI 2.0 Model Exchange: the master integrates the model with its own
//! solver. It sets the time and the continuous states, reads the state
//! derivatives and the event indicators, and handles state events in event
//! mode.
//!
//! - Continuous states: φ, ω and, per point mass, `[x, y, ẋ, ẏ]`, in the
//!   order of `ModelStructure/Derivatives` (`model_description::CONTINUOUS_STATES`).
//! - Event indicators: the elongation `l − l0` of every fibre segment
//!   (`2 (n_masses + 1)`): a segment turns taut or slack where its indicator
//!   changes sign.
//! - Discontinuity locking: in continuous-time mode every segment keeps the
//!   branch of eq. 2 (taut or slack) it had at the last event, so the
//!   derivatives are smooth between events; `fmi2NewDiscreteStates` switches
//!   the segments whose indicator changed sign. The states do not jump at
//!   these events, and there are no time events (the excitation is smooth).
//!   A root finder sees only sign changes between its steps' ends, so a
//!   segment that crosses twice within a step goes unseen: after each
//!   completed step `fmi2CompletedIntegratorStep` compares the locked
//!   branches with the indicators and asks for a (step) event where they
//!   disagree.
//! - `n_masses` fixes the number of states, so an ME instance accepts only the
//!   value of its model description.

use super::instance::{FmiError, FmiResult, Pendulum, Status};
use crate::model_description::{
    vr, Causality, Kind, Variable, CONTINUOUS_STATES, NUMBER_OF_EVENT_INDICATORS, N_MASSES,
};
use crate::simulation::Simulation;
use fmi_export::fmi2::state_machine::{Interface, ModelState};
use fmi_export::fmi2::types::EventInfo;
use fmi_export::fmi2::Context;

/// `Ok` when an array of `n` elements matches the expected count.
fn check_count(n: usize, expected: usize, what: &str) -> FmiResult {
    if n == expected {
        return Ok(());
    }
    Err(FmiError::error(format!(
        "{what} = {n}, but this FMU has {expected} (modelDescription.xml, n_masses = {N_MASSES})"
    )))
}

impl Pendulum {
    /// What `fmi2Set*` may not change in Model Exchange (beyond the checks
    /// common to both interfaces).
    pub(super) fn check_set_model_exchange(
        &self,
        ctx: &Context,
        variable: &Variable,
        value: f64,
    ) -> Result<(), String> {
        if self.interface != Interface::ModelExchange {
            return Ok(());
        }
        if variable.kind == Kind::Integer && variable.vr == vr::N_MASSES && value != N_MASSES as f64
        {
            return Err(format!(
                "n_masses = {value}: n_masses fixes the number of continuous states (8 n_masses \
                 + 2) and event indicators (2 n_masses + 2), so a Model Exchange instance of this \
                 FMU runs n_masses = {N_MASSES} only; build an FMU for {value} with \
                 `cargo run --release -p fmu-build -- --n-masses {value}`, or use Co-Simulation"
            ));
        }
        if ctx.state == ModelState::ContinuousTimeMode && variable.causality != Causality::Input {
            return Err(format!(
                "{} can be set in event mode only (fmi2EnterEventMode): in continuous-time \
                 mode only the continuous inputs change",
                variable.name
            ));
        }
        Ok(())
    }

    /// The simulation, rebuilt from the values if they changed
    /// (initialization mode).
    pub(super) fn current(&mut self) -> FmiResult<&mut Simulation> {
        if self.run.stale || self.run.simulation.is_none() {
            self.rebuild()?;
        }
        Ok(self.run.simulation.as_mut().expect("built above"))
    }

    pub fn set_time(&mut self, t: f64) -> FmiResult {
        if !t.is_finite() {
            return Err(FmiError::error(format!("time = {t} is not finite")));
        }
        self.current()?.set_time(t);
        Ok(())
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> FmiResult {
        check_count(x.len(), CONTINUOUS_STATES.len(), "nx")?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(FmiError::error(format!("x[{i}] = {} is not finite", x[i])));
        }
        self.current()?.set_continuous_states(x);
        Ok(())
    }

    pub fn continuous_states(&mut self, x: &mut [f64]) -> FmiResult {
        check_count(x.len(), CONTINUOUS_STATES.len(), "nx")?;
        self.current()?.continuous_states(x);
        Ok(())
    }

    /// `fmi2GetDerivatives`: with the branches locked at the last event;
    /// `fmi2Discard` where they are not finite (the master may retry with a
    /// smaller step).
    pub fn derivatives(&mut self, dx: &mut [f64]) -> FmiResult {
        check_count(dx.len(), CONTINUOUS_STATES.len(), "nx")?;
        let sim = self.current()?;
        sim.derivatives(dx);
        if let Some(i) = dx.iter().position(|v| !v.is_finite()) {
            return Err(FmiError {
                status: Status::Discard,
                message: format!(
                    "the derivative {i} is not finite at t = {} s: the state is outside the \
                     model's range (diverged motion); reduce the step or the parameters",
                    sim.time()
                ),
            });
        }
        Ok(())
    }

    pub fn event_indicators(&mut self, g: &mut [f64]) -> FmiResult {
        check_count(g.len(), NUMBER_OF_EVENT_INDICATORS, "ni")?;
        self.current()?.event_indicators(g);
        Ok(())
    }

    /// `fmi2NewDiscreteStates`: switches the segments whose elongation
    /// changed sign. Nothing else is discrete, so one call converges.
    pub fn new_discrete_states(&mut self, ctx: &Context) -> FmiResult<EventInfo> {
        let sim = self.current()?;
        let switched = sim.update_branches();
        let t = sim.time();
        if switched > 0 {
            ctx.event(&format!("t = {t} s: {switched} fibre segment(s) switched taut/slack"));
        }
        Ok(EventInfo::default())
    }

    /// `fmi2CompletedIntegratorStep`: a step event where a held branch
    /// disagrees with its indicator: a switch the master's root finder has not
    /// handled yet. That is a double crossing inside its step, or a root it
    /// located and will handle next (fmpy calls this at each root, before
    /// fmi2EnterEventMode): the event updates the branches.
    pub fn completed_integrator_step(&mut self, ctx: &Context) -> FmiResult<(bool, bool)> {
        let missed = self.current()?.missed_switches();
        if missed > 0 {
            let t = self.simulation().time();
            ctx.event(&format!(
                "t = {t} s: the held branch of {missed} segment(s) differs from the sign of its \
                 elongation: step event"
            ));
        }
        Ok((missed > 0, false))
    }

    /// The `nominal` attributes of the states (constant).
    pub fn nominals(&self, out: &mut [f64]) -> FmiResult {
        check_count(out.len(), CONTINUOUS_STATES.len(), "nx")?;
        for (o, s) in out.iter_mut().zip(CONTINUOUS_STATES) {
            *o = s.nominal;
        }
        Ok(())
    }
}
