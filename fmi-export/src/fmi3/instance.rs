//! The FMI 3.0 instance gateway: from an `fmi3Instance` pointer to a checked call of the model.
//!
//! [`with_instance`] rejects NULL and foreign pointers and hands the instance to the shared
//! gateway [`crate::gateway::run`] (call log, state-machine check, no panic across
//! `extern "C"`, failure log, transition); a panic sends the instance to Terminated (§2.3.1).

use super::logger::Logger;
use super::state_machine::{Call, Interface, ModelState};
use super::types::{Fmi3Instance, Fmi3Status};
use crate::handle;
use crate::log_categories::Category;
use crate::model::{Context, Layout, Model, Phase, Spelling, VarType};
use crate::status::{FmiResult, Status};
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

    /// The pointer handed to the master.
    pub fn into_raw(self) -> Fmi3Instance {
        handle::into_raw(INSTANCE_TAG, self)
    }

    /// The instance behind an `fmi3Instance`, `None` for NULL or a pointer that is not a live
    /// instance of this FMU.
    ///
    /// # Safety
    /// `c` is NULL or points to readable memory of at least an instance handle that no one
    /// else accesses now (a pointer from `fmi3Instantiate*` not yet freed).
    pub unsafe fn from_instance<'a>(c: Fmi3Instance) -> Option<&'a mut Self> {
        // SAFETY: forwarded contract.
        unsafe { handle::get(c, INSTANCE_TAG) }
    }

    /// Frees an instance from `fmi3Instantiate*` (NULL and foreign pointers are ignored).
    ///
    /// # Safety
    /// `c` is NULL or a live instance of this FMU, not used afterwards.
    pub unsafe fn free(c: Fmi3Instance) {
        // SAFETY: forwarded contract.
        unsafe { handle::free::<Self>(c, INSTANCE_TAG) };
    }
}

crate::gateway::impl_gated!(
    ModelState::Terminated,
    "the instance is in Terminated (FMI 3.0 section 2.3.1), call fmi3Reset or fmi3FreeInstance"
);

/// Runs `body` on the instance behind `c` ([`crate::gateway::run`]).
///
/// # Safety
/// `c` is NULL or a pointer returned by `fmi3Instantiate*` of this FMU and not yet freed,
/// not used concurrently by another thread.
pub unsafe fn with_instance<M: Model>(
    c: Fmi3Instance,
    call: Call,
    describe: impl FnOnce() -> String,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> Fmi3Status {
    // SAFETY: by the contract of this function.
    match unsafe { Instance::<M>::from_instance(c) } {
        Some(instance) => crate::gateway::run(instance, call, describe, body).code(),
        None => Status::Error.code(),
    }
}

/// Like [`with_instance`] for a call of the model with its context.
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn with_model<M: Model>(
    c: Fmi3Instance,
    call: Call,
    describe: impl FnOnce() -> String,
    body: impl FnOnce(&mut M, &Context) -> FmiResult,
) -> Fmi3Status {
    let run = |i: &mut Instance<M>| {
        let (model, ctx) = i.parts();
        body(model, &ctx)
    };
    // SAFETY: forwarded contract.
    unsafe { with_instance(c, call, describe, run) }
}
