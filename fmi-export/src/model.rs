//! What a model provides to both FMI front ends: the version-neutral [`Model`] trait.
//!
//! In the spirit of the Reference-FMUs' `model.h`: one interface that the FMI 2.0 front end
//! ([`crate::fmi2`]) and the FMI 3.0 front end ([`crate::fmi3`]) each map their C API, their
//! state machine and their wording onto. A front end checks the C arguments, the instance and
//! the state machine, performs the transitions of its standard and calls one method per
//! function with Rust values; the model answers with a rich result ([`FmiResult`]: OK, or a
//! status with its message). The model never learns which version calls it: where a message
//! names a C function or a type, it asks its [`Context`] for the front end's spelling.
//!
//! # The API in one page
//!
//! ```text
//! impl fmi_export::Model for MyModel {
//!     const LOG_CATEGORIES: &[&str];            // <LogCategories>, in order
//!     const CAPABILITIES: Capabilities;         // ME, CS, FMU state, derivatives, structural parameters
//!     fn description(Layout) -> Description;    // token (fmuGUID, instantiationToken), state magic
//!     fn instantiate(Interface, Layout) -> Self;      // start values (also reset by default)
//!     fn variable_info(&self, VarType, vr) -> Option<VariableInfo>;  // count (array size), structural?
//!     fn get_float64 / set_float64 / get_int32 / ... (one pair per type it has; values of all
//!        the value references back to back, arrays serialized; FMI 2.0's Real, Integer and
//!        Boolean are Float64, Int32 and Boolean)
//!     fn enter/exit_configuration_mode, setup_experiment(tolerance, start, stop),
//!        enter_initialization_mode, exit_initialization_mode, terminate
//!     ME: set_time, set/get_continuous_states, get_continuous_state_derivatives,
//!        get_event_indicators, get_nominals_of_continuous_states, number_of_continuous_states,
//!        number_of_event_indicators, enter_event_mode, update_discrete_states -> DiscreteStates,
//!        enter_continuous_time_mode, completed_integrator_step -> (enterEventMode, terminate)
//!     CS: do_step(t, h) -> StepOutcome, last_successful_time, is_terminated,
//!        set_input_derivatives, get_output_derivatives
//!     get_directional_derivative, get_adjoint_derivative, variable_dependencies (defaults: unsupported)
//!     encode_state / decode_state (FMU-state payload; the front end frames it)
//! }
//! fmi_export::export_fmi2!(MyModel);            // the 44 fmi2* symbols
//! fmi_export::export_fmi3!(MyModel);            // the 75 fmi3* symbols (beside them)
//! ```
//!
//! Every capability beyond the basics has a default that answers Error with a message
//! naming the capability, and every variable type a default that answers "value reference r
//! is not a <Type> variable: this FMU has none", so a model implements what it declares and
//! nothing else.
//!
//! Arrays (FMI 3.0 §2.2.6.1): `nValues` is the total number of values of the value
//! references; the FMI 3.0 front end asks [`Model::variable_info`] for each one's current
//! size and refuses a mismatch before the model sees the call. FMI 2.0 has no arrays: its
//! description lists every element as a scalar of its own ([`Layout::Scalars`]).

pub use crate::fmi3::state_machine::VarType;
pub use crate::interface::Interface;
use crate::model_description::Variability;
use crate::state_codec::{Format, Reader, Writer};
use crate::status::{FmiError, FmiResult};

/// How the master's model description shows the model's array variables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// Every element of an array is a scalar variable of its own, for the array sizes the
    /// description was made for (a description without arrays, as FMI 2.0's).
    Scalars,
    /// Arrays are array variables, sized by the structural parameters.
    Arrays,
}

/// The identity of one of the model's descriptions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Description {
    /// `guid` (FMI 2.0) or `instantiationToken` (FMI 3.0): the master passes it back at
    /// instantiation, and it is part of every serialized FMU state.
    pub token: &'static str,
    /// Magic bytes of the serialized FMU states of this description.
    pub state_magic: &'static [u8; 8],
}

/// Where the front end's state machine is, as far as a model's rules depend on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// After instantiation: every parameter may be set.
    Instantiated,
    /// FMI 3.0 Configuration Mode: structural parameters are set.
    Configuration,
    /// FMI 3.0 Reconfiguration Mode: tunable structural parameters are set.
    Reconfiguration,
    /// Initialization Mode.
    Initialization,
    /// Co-Simulation between steps (FMI 2.0 stepComplete, FMI 3.0 Step Mode).
    Step,
    /// Model Exchange Event Mode.
    Event,
    /// Model Exchange Continuous-Time Mode: only continuous inputs change.
    ContinuousTime,
    /// Any other state (the front end's table decides what is allowed there).
    Other,
}

/// The capabilities of the model descriptions that change what the front ends accept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    /// A `<ModelExchange>` element.
    pub model_exchange: bool,
    /// A `<CoSimulation>` element (FMI 3.0: always with `hasEventMode = false`: Event Mode in
    /// Co-Simulation is not provided by this layer).
    pub co_simulation: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative(s)`.
    pub provides_directional_derivatives: bool,
    /// `providesAdjointDerivatives` (FMI 3.0).
    pub provides_adjoint_derivatives: bool,
    /// `maxOutputDerivativeOrder` (Co-Simulation): orders 1..=this are accepted.
    pub max_output_derivative_order: u32,
    /// `canHandleVariableCommunicationStepSize` (Co-Simulation): when false, the FMI 3.0
    /// front end refuses a step size other than the first one.
    pub can_handle_variable_communication_step_size: bool,
    /// `needsCompletedIntegratorStep` (Model Exchange): for the model description only.
    pub needs_completed_integrator_step: bool,
    /// The model has variables with `causality = structuralParameter`: Configuration Mode
    /// may be entered (FMI 3.0 §2.3.6).
    pub has_structural_parameters: bool,
    /// ... of which some are `variability = tunable`: Reconfiguration Mode may be entered
    /// (§2.3.7).
    pub has_tunable_structural_parameters: bool,
}

impl Capabilities {
    /// Nothing but the interfaces: every optional capability off.
    pub const fn basic(model_exchange: bool, co_simulation: bool) -> Self {
        Self {
            model_exchange,
            co_simulation,
            can_get_and_set_fmu_state: false,
            can_serialize_fmu_state: false,
            provides_directional_derivatives: false,
            provides_adjoint_derivatives: false,
            max_output_derivative_order: 0,
            can_handle_variable_communication_step_size: true,
            needs_completed_integrator_step: false,
            has_structural_parameters: false,
            has_tunable_structural_parameters: false,
        }
    }
}

/// What a front end needs to know of one variable to check a Get/Set call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VariableInfo {
    /// Number of values: 1 for a scalar, the product of the current dimensions of an array
    /// (which may depend on structural parameters).
    pub count: usize,
    /// `Some(Fixed | Tunable)` for `causality = structuralParameter`.
    pub structural_parameter: Option<Variability>,
}

impl VariableInfo {
    pub const SCALAR: VariableInfo = VariableInfo { count: 1, structural_parameter: None };

    pub const fn array(count: usize) -> Self {
        VariableInfo { count, structural_parameter: None }
    }
}

/// How a front end spells what a model's messages name.
#[derive(Debug)]
pub struct Spelling {
    /// The prefix of its C functions: `fmi2`, `fmi3`.
    pub prefix: &'static str,
    /// The standard: "FMI 2.0", "FMI 3.0".
    pub standard: &'static str,
    /// The name of a variable type in that standard (FMI 2.0: Real, Integer, ...).
    pub type_name: fn(VarType) -> &'static str,
}

/// Where a model's life-cycle events go (the front end's logger, category `logEvents`).
pub trait Events {
    fn event(&self, message: &str);
}

/// What a model method sees of its instance besides the model.
pub struct Context<'a> {
    pub events: &'a dyn Events,
    pub interface: Interface,
    /// How the master's description shows the arrays (the front end's).
    pub layout: Layout,
    pub phase: Phase,
    /// `earlyReturnAllowed` of `fmi3InstantiateCoSimulation` (false otherwise).
    pub early_return_allowed: bool,
    pub spelling: &'static Spelling,
}

impl Context<'_> {
    /// Logs at the `logEvents` category.
    pub fn event(&self, message: &str) {
        self.events.event(message);
    }

    /// The front end's C function `name` (without prefix), e.g. `Reset` → `fmi2Reset`.
    pub fn function(&self, name: &str) -> String {
        format!("{}{name}", self.spelling.prefix)
    }

    /// The front end's name of the variable type `ty`.
    pub fn type_name(&self, ty: VarType) -> &'static str {
        (self.spelling.type_name)(ty)
    }

    /// The front end's standard, "FMI 2.0" or "FMI 3.0".
    pub fn standard(&self) -> &'static str {
        self.spelling.standard
    }
}

/// The out arguments of `fmi2NewDiscreteStates` (`fmi2EventInfo`) and
/// `fmi3UpdateDiscreteStates`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DiscreteStates {
    pub discrete_states_need_update: bool,
    pub terminate_simulation: bool,
    pub nominals_of_continuous_states_changed: bool,
    pub values_of_continuous_states_changed: bool,
    /// `nextEventTimeDefined` and `nextEventTime`.
    pub next_event_time: Option<f64>,
}

/// The out arguments of a completed `fmi3DoStep` (FMI 2.0 reads the last successful time
/// through `fmi2GetRealStatus`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOutcome {
    /// Must stay false here (no Event Mode in Co-Simulation); the front end refuses it.
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    /// Only with `earlyReturnAllowed` (the front end refuses it otherwise).
    pub early_return: bool,
    pub last_successful_time: f64,
}

impl StepOutcome {
    /// A step completed to `t`.
    pub fn completed(t: f64) -> Self {
        Self {
            event_handling_needed: false,
            terminate_simulation: false,
            early_return: false,
            last_successful_time: t,
        }
    }
}

/// One entry of `fmi3GetVariableDependencies`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dependency {
    /// `elementIndicesOfDependent` (1-based, 0 for the whole variable).
    pub element_of_dependent: usize,
    pub independent: u32,
    pub element_of_independent: usize,
    /// `fmi3DependencyKind`: 0 independent, 1 constant, 2 fixed, 3 tunable, 4 discrete, 5 dependent.
    pub kind: i32,
}

/// `Err` for the value references `vrs` of a type the model has no variable of (`Ok` for
/// none: `nvr = 0` is a valid call).
pub fn no_variables_of(ctx: &Context, ty: VarType, vrs: &[u32]) -> FmiResult {
    let name = ctx.type_name(ty);
    // "an Integer", "an Int32", "a UInt64" (said "you-int").
    let article = if name.starts_with(['I', 'E']) { "an" } else { "a" };
    match vrs.first() {
        None => Ok(()),
        Some(r) => Err(FmiError::error(format!(
            "value reference {r} is not {article} {name} variable: this FMU has none"
        ))),
    }
}

/// Declares the default Get/Set pair of one numeric or Boolean type.
macro_rules! typed_access {
    ($($get:ident, $set:ident, $t:ty, $ty:ident;)*) => {
        $(
            #[doc = concat!("Get ", stringify!($ty), ": fills `out` (`nValues` values). `Err` with `Warning` keeps them.")]
            fn $get(&mut self, ctx: &Context, vrs: &[u32], out: &mut [$t]) -> FmiResult {
                no_variables_of(ctx, VarType::$ty, vrs)
            }
            #[doc = concat!("Set ", stringify!($ty), ": all values are checked before any is set.")]
            fn $set(&mut self, ctx: &Context, vrs: &[u32], values: &[$t]) -> FmiResult {
                no_variables_of(ctx, VarType::$ty, vrs)
            }
        )*
    };
}

/// A model behind both FMI front ends. `Clone` is its FMU state (`fmi*GetFMUState` keeps a
/// clone).
#[allow(unused_variables)]
pub trait Model: Clone + Sized + 'static {
    /// `LogCategories`, in declaration order.
    const LOG_CATEGORIES: &'static [&'static str];
    const CAPABILITIES: Capabilities;
    /// Version of this model's serialized FMU-state payload.
    const STATE_VERSION: u64 = 1;

    /// The identity of the model's description of `layout`.
    fn description(layout: Layout) -> Description;

    /// A new instance for `interface` at its start values, for a master that sees the
    /// variables as `layout` shows them.
    fn instantiate(interface: Interface, layout: Layout) -> Self;

    /// Back to the start values (`fmi2Reset`, `fmi3Reset`).
    fn reset(&mut self, ctx: &Context) {
        *self = Self::instantiate(ctx.interface, ctx.layout);
        ctx.event("reset to the instantiated state with start values");
    }

    /// Size and role of the variable `vr` of type `ty`, `None` if there is none.
    fn variable_info(&self, ty: VarType, vr: u32) -> Option<VariableInfo> {
        None
    }

    // ------------------------------------------------------------ life cycle

    /// `fmi3EnterConfigurationMode` (Configuration or Reconfiguration Mode). The front end
    /// refuses it without structural parameters.
    fn enter_configuration_mode(&mut self, ctx: &Context) -> FmiResult {
        Ok(())
    }
    /// `fmi3ExitConfigurationMode`: resize what the structural parameters size.
    fn exit_configuration_mode(&mut self, ctx: &Context) -> FmiResult {
        Ok(())
    }
    /// The experiment (`fmi2SetupExperiment`; FMI 3.0: the arguments of
    /// `fmi3EnterInitializationMode`, which the front end checked, before
    /// [`Self::enter_initialization_mode`]).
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

    // ------------------------------------------------------------ values

    typed_access! {
        get_float32, set_float32, f32, Float32;
        get_float64, set_float64, f64, Float64;
        get_int8, set_int8, i8, Int8;
        get_uint8, set_uint8, u8, UInt8;
        get_int16, set_int16, i16, Int16;
        get_uint16, set_uint16, u16, UInt16;
        get_int32, set_int32, i32, Int32;
        get_uint32, set_uint32, u32, UInt32;
        get_int64, set_int64, i64, Int64;
        get_uint64, set_uint64, u64, UInt64;
        get_boolean, set_boolean, bool, Boolean;
    }
    /// Get String: fills `out` (the front end keeps the C strings until the next call).
    fn get_string(&mut self, ctx: &Context, vrs: &[u32], out: &mut [String]) -> FmiResult {
        no_variables_of(ctx, VarType::String, vrs)
    }
    fn set_string(&mut self, ctx: &Context, vrs: &[u32], values: &[String]) -> FmiResult {
        no_variables_of(ctx, VarType::String, vrs)
    }
    /// `fmi3GetBinary`: fills `out` (the front end keeps the bytes until the next call).
    fn get_binary(&mut self, ctx: &Context, vrs: &[u32], out: &mut [Vec<u8>]) -> FmiResult {
        no_variables_of(ctx, VarType::Binary, vrs)
    }
    fn set_binary(&mut self, ctx: &Context, vrs: &[u32], values: &[&[u8]]) -> FmiResult {
        no_variables_of(ctx, VarType::Binary, vrs)
    }

    // ------------------------------------------------------------ Model Exchange

    /// Current number of continuous states (the front ends check every state array against
    /// it).
    fn number_of_continuous_states(&self) -> usize {
        0
    }
    /// Current number of event indicators.
    fn number_of_event_indicators(&self) -> usize {
        0
    }
    /// Set Time; the front end checked that `t` is finite (FMI 3.0).
    fn set_time(&mut self, ctx: &Context, t: f64) -> FmiResult {
        Err(FmiError::unsupported(&ctx.function("SetTime"), "no ModelExchange element"))
    }
    fn set_continuous_states(&mut self, ctx: &Context, x: &[f64]) -> FmiResult {
        Err(FmiError::unsupported(&ctx.function("SetContinuousStates"), "no ModelExchange element"))
    }
    fn get_continuous_states(&mut self, ctx: &Context, x: &mut [f64]) -> FmiResult {
        Err(FmiError::unsupported(&ctx.function("GetContinuousStates"), "no ModelExchange element"))
    }
    fn get_continuous_state_derivatives(&mut self, ctx: &Context, dx: &mut [f64]) -> FmiResult {
        Err(FmiError::unsupported(&ctx.function("GetDerivatives"), "no ModelExchange element"))
    }
    fn get_event_indicators(&mut self, ctx: &Context, z: &mut [f64]) -> FmiResult {
        Err(FmiError::unsupported(&ctx.function("GetEventIndicators"), "no ModelExchange element"))
    }
    /// The nominal values of the states: 1.0 for each state by default.
    fn get_nominals_of_continuous_states(&mut self, ctx: &Context, n: &mut [f64]) -> FmiResult {
        n.fill(1.0);
        Ok(())
    }
    fn enter_event_mode(&mut self, ctx: &Context) -> FmiResult {
        Ok(())
    }
    fn update_discrete_states(&mut self, ctx: &Context) -> FmiResult<DiscreteStates> {
        Err(FmiError::unsupported(
            &ctx.function("UpdateDiscreteStates"),
            "no ModelExchange element",
        ))
    }
    fn enter_continuous_time_mode(&mut self, ctx: &Context) -> FmiResult {
        Ok(())
    }
    /// Completed Integrator Step: `(enterEventMode, terminateSimulation)`.
    fn completed_integrator_step(&mut self, ctx: &Context) -> FmiResult<(bool, bool)> {
        Ok((false, false))
    }

    // ------------------------------------------------------------ Co-Simulation

    /// Do Step; the front end checked the arguments it can (FMI 3.0: `t` finite and `h`
    /// finite and positive). `Err` with `Discard` is a step not completed: the FMI 2.0 front
    /// end moves the instance to stepFailed and tells the master to read
    /// [`Self::last_successful_time`]; the FMI 3.0 front end puts the instance back as it was
    /// before the call (§4.2.1).
    fn do_step(&mut self, ctx: &Context, t: f64, h: f64) -> FmiResult<StepOutcome> {
        Err(FmiError::unsupported(&ctx.function("DoStep"), "no CoSimulation element"))
    }
    /// The time the last step reached (`fmi2LastSuccessfulTime`).
    fn last_successful_time(&self) -> f64;
    /// The simulation cannot go on (`fmi2Terminated`).
    fn is_terminated(&self) -> bool {
        false
    }
    /// `fmi2SetRealInputDerivatives`.
    fn set_input_derivatives(
        &mut self,
        ctx: &Context,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> FmiResult {
        Err(FmiError::unsupported(
            &ctx.function("SetRealInputDerivatives"),
            "canInterpolateInputs = false",
        ))
    }
    /// Output derivatives; FMI 3.0: the front end checked `1 <= order <=
    /// maxOutputDerivativeOrder` and `nValues` against the sizes.
    fn get_output_derivatives(
        &mut self,
        ctx: &Context,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> FmiResult {
        Err(FmiError::unsupported(
            &ctx.function("GetRealOutputDerivatives"),
            "maxOutputDerivativeOrder = 0",
        ))
    }

    // ------------------------------------------------------------ derivatives

    /// Directional derivative: `sensitivity = J * seed` (seed: the knowns' values,
    /// sensitivity: the unknowns').
    fn get_directional_derivative(
        &mut self,
        ctx: &Context,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> FmiResult {
        Err(FmiError::unsupported(
            &ctx.function("GetDirectionalDerivative"),
            "providesDirectionalDerivative = false",
        ))
    }
    /// `fmi3GetAdjointDerivative`: `sensitivity = seed^T * J` (seed: the unknowns' values,
    /// sensitivity: the knowns').
    fn get_adjoint_derivative(
        &mut self,
        ctx: &Context,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> FmiResult {
        Err(FmiError::unsupported("fmi3GetAdjointDerivative", "providesAdjointDerivatives = false"))
    }
    /// The dependencies of `dependent` (`fmi3GetNumberOfVariableDependencies`: their number,
    /// `fmi3GetVariableDependencies`: them).
    fn variable_dependencies(
        &mut self,
        ctx: &Context,
        dependent: u32,
    ) -> FmiResult<Vec<Dependency>> {
        Err(FmiError::unsupported(
            "fmi3GetVariableDependencies",
            "providesPerElementDependencies = false",
        ))
    }

    // ------------------------------------------------------------ FMU state

    /// The model's part of a serialized FMU state (the front end frames it,
    /// [`crate::state_codec`], and adds interface and state-machine state).
    fn encode_state(&self, w: &mut Writer) -> FmiResult {
        Err(FmiError::error("this FMU does not serialize its state (canSerializeFMUstate = false)"))
    }
    /// The model from the payload written by [`Self::encode_state`], checked.
    fn decode_state(r: &mut Reader, interface: Interface, layout: Layout) -> Result<Self, String> {
        Err("this FMU does not serialize its state (canSerializeFMUstate = false)".into())
    }
}

/// The frame of `M`'s serialized states of `layout`.
pub fn state_format<M: Model>(layout: Layout) -> Format {
    let d = M::description(layout);
    Format { magic: d.state_magic, version: M::STATE_VERSION, guid: d.token }
}
