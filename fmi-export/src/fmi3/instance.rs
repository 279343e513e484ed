//! The FMI 3.0 instance gateway: from an `fmi3Instance` pointer to a checked call of the model.
//!
//! [`with_instance`] rejects NULL and foreign pointers and hands the instance to the shared
//! gateway [`crate::gateway::run`] (call log, state-machine check, no panic across
//! `extern "C"`, failure log, transition); a panic sends the instance to Terminated (§2.3.1).

use super::logger::Logger;
use super::state_machine::{Call, Interface, ModelState};
use crate::log_categories::Category;
use crate::model::{Context, Layout, Model, Phase, Spelling, VarType};
use crate::status::Status;
use std::ffi::CString;

/// "FMI3INST": marks a live [`Instance`].
const INSTANCE_TAG: u64 = 0x464d_4933_494e_5354;

/// FMI 3.0 arrays are array variables.
pub const LAYOUT: Layout = Layout::Arrays;

/// The FMI 3.0 names of what a model's messages name.
pub static SPELLING: Spelling =
    Spelling { prefix: "fmi3", standard: "FMI 3.0", type_name: VarType::name };

/// The phase of an FMI 3.0 state.
fn phase(state: ModelState) -> Phase {
    match state {
        ModelState::Instantiated => Phase::Instantiated,
        ModelState::ConfigurationMode => Phase::Configuration,
        ModelState::ReconfigurationMode => Phase::Reconfiguration,
        ModelState::InitializationMode => Phase::Initialization,
        ModelState::StepMode => Phase::Step,
        ModelState::EventMode => Phase::Event,
        ModelState::ContinuousTimeMode => Phase::ContinuousTime,
        _ => Phase::Other,
    }
}

/// One FMU instance: the model and what the layer keeps of it.
#[derive(Debug)]
pub struct Instance<M> {
    pub logger: Logger,
    pub interface: Interface,
    pub state: ModelState,
    pub model: M,
    /// `earlyReturnAllowed` of `fmi3InstantiateCoSimulation`.
    pub early_return_allowed: bool,
    /// The first `communicationStepSize` (checked against later ones when the model cannot
    /// handle a variable step size).
    pub first_step_size: Option<f64>,
    /// Strings and binaries returned by the last `fmi3GetString` / `fmi3GetBinary`: they stay
    /// valid until the next call of the same function (or the instance is freed).
    pub strings: Vec<CString>,
    pub binaries: Vec<Vec<u8>>,
    /// Test-only (feature `fault-injection`): a fault was injected already; faults are
    /// injected once per instance, so `fmi3Reset` can recover it.
    #[cfg(feature = "fault-injection")]
    fault_injected: bool,
}

impl<M: Model> Instance<M> {
    pub fn new(logger: Logger, interface: Interface, early_return_allowed: bool) -> Self {
        Self {
            logger,
            interface,
            state: ModelState::Instantiated,
            model: M::instantiate(interface, LAYOUT),
            early_return_allowed,
            first_step_size: None,
            strings: Vec::new(),
            binaries: Vec::new(),
            #[cfg(feature = "fault-injection")]
            fault_injected: false,
        }
    }

    /// The model and the context its methods see.
    pub fn parts(&mut self) -> (&mut M, Context<'_>) {
        let ctx = Context {
            events: &self.logger,
            interface: self.interface,
            layout: LAYOUT,
            phase: phase(self.state),
            early_return_allowed: self.early_return_allowed,
            spelling: &SPELLING,
        };
        (&mut self.model, ctx)
    }
}

crate::gateway::impl_gated!(
    tag: INSTANCE_TAG,
    ModelState::Terminated,
    "the instance is in Terminated (FMI 3.0 section 2.3.1), call fmi3Reset or fmi3FreeInstance"
);
