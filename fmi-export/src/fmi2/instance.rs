//! The instance gateway: from a component pointer of the master to a checked call of the
//! model.
//!
//! [`with_instance`] rejects NULL and foreign pointers and hands the instance to the shared
//! gateway [`crate::gateway::run`] (call log, state-machine check, no panic across
//! `extern "C"`, failure log, transition); a panic sends the instance to the error state.

use super::logger::Logger;
use super::state_machine::{Call, Interface, ModelState};
use super::types::{Fmi2Component, Fmi2Status};
use crate::handle;
use crate::log_categories::Category;
use crate::model::{Context, Layout, Model, Phase, Spelling, VarType};
use crate::status::{FmiResult, Status};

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

    /// The pointer handed to the master.
    pub fn into_raw(self) -> Fmi2Component {
        handle::into_raw(INSTANCE_TAG, self)
    }

    /// The instance behind a component pointer, `None` for NULL or a pointer that is not a
    /// live instance of this FMU.
    ///
    /// # Safety
    /// `c` is NULL or points to readable memory of at least an instance handle that no one
    /// else accesses now (a pointer from `fmi2Instantiate` not yet freed).
    pub unsafe fn from_component<'a>(c: Fmi2Component) -> Option<&'a mut Self> {
        // SAFETY: forwarded contract.
        unsafe { handle::get(c, INSTANCE_TAG) }
    }

    /// Frees an instance from `fmi2Instantiate`.
    ///
    /// # Safety
    /// `c` is NULL or a live instance of this FMU, not used afterwards.
    pub unsafe fn free(c: Fmi2Component) {
        // SAFETY: forwarded contract.
        unsafe { handle::free::<Self>(c, INSTANCE_TAG) };
    }
}

crate::gateway::impl_gated!(
    ModelState::Error,
    "the instance is in the error state, call fmi2Reset or fmi2FreeInstance"
);

/// Runs `body` on the instance behind `c` ([`crate::gateway::run`]).
///
/// # Safety
/// `c` is null or a pointer returned by `fmi2Instantiate` of this FMU and not yet freed,
/// not used concurrently by another thread.
pub unsafe fn with_instance<M: Model>(
    c: Fmi2Component,
    call: Call,
    describe: impl FnOnce() -> String,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> Fmi2Status {
    // SAFETY: by the contract of this function.
    match unsafe { Instance::<M>::from_component(c) } {
        Some(instance) => crate::gateway::run(instance, call, describe, body).code(),
        None => Status::Error.code(),
    }
}

/// Like [`with_instance`] for a call of the model with its context.
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn with_model<M: Model>(
    c: Fmi2Component,
    call: Call,
    describe: impl FnOnce() -> String,
    body: impl FnOnce(&mut M, &Context) -> FmiResult,
) -> Fmi2Status {
    let run = |i: &mut Instance<M>| {
        let (model, ctx) = i.parts();
        body(model, &ctx)
    };
    // SAFETY: forwarded contract.
    unsafe { with_instance(c, call, describe, run) }
}
