//! The instance gateway: from a component pointer of the master to a checked call of the
//! model.
//!
//! [`with_instance`] rejects NULL and foreign pointers and hands the instance to the shared
//! gateway [`crate::gateway::run`] (call log, state-machine check, no panic across
//! `extern "C"`, failure log, transition); a panic sends the instance to the error state.

use super::logger::Logger;
use super::state_machine::{Call, Interface, ModelState};
use crate::log_categories::Category;
use crate::model::{Context, Layout, Model, Phase, Spelling, VarType};
use crate::status::Status;

/// "FMI2INST": marks a live [`Instance`] ([`crate::handle`]).
const INSTANCE_TAG: u64 = 0x464d_4932_494e_5354;

/// FMI 2.0 has no arrays: its description lists every element as a scalar.
pub const LAYOUT: Layout = Layout::Scalars;

/// The FMI 2.0 names of what a model's messages name.
pub static SPELLING: Spelling = Spelling { prefix: "fmi2", standard: "FMI 2.0", type_name };

/// The FMI 2.0 name of a variable type (Float64 is a Real, Int32 an Integer).
fn type_name(ty: VarType) -> &'static str {
    match ty {
        VarType::Float32 | VarType::Float64 => "Real",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
        VarType::Binary | VarType::Clock => ty.name(),
        _ => "Integer",
    }
}

/// The phase of an FMI 2.0 state.
fn phase(state: ModelState) -> Phase {
    match state {
        ModelState::Instantiated => Phase::Instantiated,
        ModelState::InitializationMode => Phase::Initialization,
        ModelState::StepComplete => Phase::Step,
        ModelState::EventMode => Phase::Event,
        ModelState::ContinuousTimeMode => Phase::ContinuousTime,
        _ => Phase::Other,
    }
}

/// One FMU instance: the model and what the layer keeps of it.
#[derive(Debug)]
pub struct Instance<M> {
    pub logger: Logger,
    /// `fmuType` of `fmi2Instantiate`.
    pub interface: Interface,
    pub state: ModelState,
    pub model: M,
    /// Test-only (feature `fault-injection`): a fault was injected already; faults are
    /// injected once per instance, so `fmi2Reset` can recover it.
    #[cfg(feature = "fault-injection")]
    fault_injected: bool,
}

impl<M: Model> Instance<M> {
    pub fn new(logger: Logger, interface: Interface) -> Self {
        Self {
            logger,
            interface,
            state: ModelState::Instantiated,
            model: M::instantiate(interface, LAYOUT),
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
            early_return_allowed: false,
            spelling: &SPELLING,
        };
        (&mut self.model, ctx)
    }
}

crate::gateway::impl_gated!(
    tag: INSTANCE_TAG,
    ModelState::Error,
    "the instance is in the error state, call fmi2Reset or fmi2FreeInstance"
);
