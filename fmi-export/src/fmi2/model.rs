//! What a model provides to the FMI 2.0 front end: the [`Model`] trait.
//!
//! In the spirit of the Reference-FMUs' `model.h`: the layer checks the C arguments, the
//! state machine and the instance, and calls one method per FMI function with Rust values;
//! the model answers with a rich result ([`FmiResult`]: OK, or a status with its message).
//! Every capability beyond the basics has a default that answers `fmi2Error` with a message
//! naming the capability, so a model implements what it declares and nothing else.
//! The layer performs the state transitions of the standard (see
//! [`super::state_machine::Call::transition`]); a model reads the state from its [`Context`].

use super::logger::Logger;
use super::state_machine::{Interface, ModelState};
use super::types::EventInfo;
use crate::state_codec::{Format, Reader, Writer};
use crate::status::{FmiError, FmiResult};

/// The capabilities of `modelDescription.xml` that change what the layer accepts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    /// A `<ModelExchange>` element: `fmuType = fmi2ModelExchange` is accepted.
    pub model_exchange: bool,
    /// A `<CoSimulation>` element: `fmuType = fmi2CoSimulation` is accepted.
    pub co_simulation: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
}

/// What a model method sees of its instance besides the model: the logger, the interface it
/// was instantiated for and the state of the state machine.
pub struct Context<'a> {
    pub logger: &'a Logger,
    pub interface: Interface,
    pub state: ModelState,
}

impl Context<'_> {
    /// Logs at the `logEvents` category.
    pub fn event(&self, message: &str) {
        self.logger.event(message);
    }
}

/// `Err` for the value references `vrs` of a type the model has no variable of (`Ok` for
/// none: `nvr = 0` is a valid call).
pub fn no_variables_of(kind: &str, vrs: &[u32]) -> FmiResult {
    let article = if kind.starts_with(['I', 'E']) { "an" } else { "a" };
    match vrs.first() {
        None => Ok(()),
        Some(r) => Err(FmiError::error(format!(
            "value reference {r} is not {article} {kind} variable: this FMU has none"
        ))),
    }
}

/// An FMI 2.0 model. `Clone` is its FMU state (`fmi2GetFMUstate` keeps a clone).
#[allow(unused_variables)]
pub trait Model: Clone + Sized + 'static {
    /// `guid` of the model description.
    const GUID: &'static str;
    /// `LogCategories`, in declaration order.
    const LOG_CATEGORIES: &'static [&'static str];
    const CAPABILITIES: Capabilities;
    /// Magic bytes and version of this model's serialized FMU states (the GUID is added).
    const STATE_MAGIC: &'static [u8; 8] = b"FMI2STAT";
    const STATE_VERSION: u64 = 1;

    /// A new instance for `interface` at its start values (`fmi2Instantiate`).
    fn instantiate(interface: Interface) -> Self;

    /// `fmi2Reset`: back to the start values.
    fn reset(&mut self, ctx: &Context) {
        *self = Self::instantiate(ctx.interface);
        ctx.event("reset to the instantiated state with start values");
    }

    fn setup_experiment(
        &mut self,
        ctx: &Context,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> FmiResult;
    fn enter_initialization_mode(&mut self, ctx: &Context) -> FmiResult;
    fn exit_initialization_mode(&mut self, ctx: &Context) -> FmiResult;
    fn terminate(&mut self, ctx: &Context) -> FmiResult {
        Ok(())
    }

    /// `fmi2GetReal`: fills `out` (one value per reference). `Err` with `Warning` keeps the
    /// values; any other error leaves the master's array untouched.
    fn get_real(&mut self, ctx: &Context, vrs: &[u32], out: &mut [f64]) -> FmiResult;
    fn get_integer(&mut self, ctx: &Context, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        no_variables_of("Integer", vrs)
    }
    fn get_boolean(&mut self, ctx: &Context, vrs: &[u32], out: &mut [bool]) -> FmiResult {
        no_variables_of("Boolean", vrs)
    }
    /// `fmi2SetReal`: all values are checked before any is set.
    fn set_real(&mut self, ctx: &Context, vrs: &[u32], values: &[f64]) -> FmiResult;
    fn set_integer(&mut self, ctx: &Context, vrs: &[u32], values: &[i32]) -> FmiResult {
        no_variables_of("Integer", vrs)
    }
    fn set_boolean(&mut self, ctx: &Context, vrs: &[u32], values: &[bool]) -> FmiResult {
        no_variables_of("Boolean", vrs)
    }

    // ------------------------------------------------------------ Co-Simulation

    /// `fmi2DoStep`; `Err` with `Discard` moves the instance to stepFailed.
    fn do_step(&mut self, ctx: &Context, t: f64, h: f64) -> FmiResult {
        Err(FmiError::unsupported("fmi2DoStep", "no CoSimulation element"))
    }
    /// `fmi2LastSuccessfulTime`.
    fn last_successful_time(&self) -> f64;
    /// `fmi2Terminated`: the simulation cannot go on.
    fn is_terminated(&self) -> bool {
        false
    }
    fn set_real_input_derivatives(
        &mut self,
        ctx: &Context,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> FmiResult {
        Err(FmiError::unsupported("fmi2SetRealInputDerivatives", "canInterpolateInputs = false"))
    }
    fn get_real_output_derivatives(
        &mut self,
        ctx: &Context,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> FmiResult {
        Err(FmiError::unsupported("fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder = 0"))
    }
    fn get_directional_derivative(
        &mut self,
        ctx: &Context,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> FmiResult {
        Err(FmiError::unsupported(
            "fmi2GetDirectionalDerivative",
            "providesDirectionalDerivative = false",
        ))
    }

    // ------------------------------------------------------------ Model Exchange

    fn set_time(&mut self, ctx: &Context, t: f64) -> FmiResult {
        Err(FmiError::unsupported("fmi2SetTime", "no ModelExchange element"))
    }
    fn set_continuous_states(&mut self, ctx: &Context, x: &[f64]) -> FmiResult {
        Err(FmiError::unsupported("fmi2SetContinuousStates", "no ModelExchange element"))
    }
    fn get_continuous_states(&mut self, ctx: &Context, x: &mut [f64]) -> FmiResult {
        Err(FmiError::unsupported("fmi2GetContinuousStates", "no ModelExchange element"))
    }
    fn get_derivatives(&mut self, ctx: &Context, dx: &mut [f64]) -> FmiResult {
        Err(FmiError::unsupported("fmi2GetDerivatives", "no ModelExchange element"))
    }
    fn get_event_indicators(&mut self, ctx: &Context, g: &mut [f64]) -> FmiResult {
        Err(FmiError::unsupported("fmi2GetEventIndicators", "no ModelExchange element"))
    }
    fn get_nominals_of_continuous_states(&mut self, ctx: &Context, x: &mut [f64]) -> FmiResult {
        Err(FmiError::unsupported("fmi2GetNominalsOfContinuousStates", "no ModelExchange element"))
    }
    fn enter_event_mode(&mut self, ctx: &Context) -> FmiResult {
        Ok(())
    }
    fn enter_continuous_time_mode(&mut self, ctx: &Context) -> FmiResult {
        Ok(())
    }
    fn new_discrete_states(&mut self, ctx: &Context) -> FmiResult<EventInfo> {
        Err(FmiError::unsupported("fmi2NewDiscreteStates", "no ModelExchange element"))
    }
    /// `fmi2CompletedIntegratorStep`: `(enterEventMode, terminateSimulation)`.
    fn completed_integrator_step(&mut self, ctx: &Context) -> FmiResult<(bool, bool)> {
        Err(FmiError::unsupported("fmi2CompletedIntegratorStep", "no ModelExchange element"))
    }

    // ------------------------------------------------------------ FMU state

    /// The model's part of a serialized FMU state (the layer frames it,
    /// [`crate::state_codec`], and adds interface and state-machine state).
    fn encode_state(&self, w: &mut Writer) -> FmiResult {
        Err(FmiError::unsupported("fmi2SerializeFMUstate", "canSerializeFMUstate = false"))
    }
    /// The model from the payload written by [`Self::encode_state`], checked.
    fn decode_state(
        r: &mut Reader,
        interface: Interface,
        state: ModelState,
    ) -> Result<Self, String> {
        Err("canSerializeFMUstate = false in modelDescription.xml".into())
    }
}

/// The frame of `M`'s serialized states.
pub fn state_format<M: Model>() -> Format {
    Format { magic: M::STATE_MAGIC, version: M::STATE_VERSION, guid: M::GUID }
}
