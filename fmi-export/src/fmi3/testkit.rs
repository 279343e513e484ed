//! Test-only (feature `testkit`): what a hostile master needs to know of the FMI 3.0 standard,
//! independent of any model, shared by the suites of this crate (`tests/fmi3_hostile.rs`, the
//! toy model) and of an FMU crate (the pendulum's `tests/hostile/fmi3.rs`).
//!
//! [`TABLE`] is the standard's allowed-call table written out by hand from the text, on
//! purpose independent of the layer's own [`crate::fmi3::state_machine`]: a suite that checks
//! the layer against it catches a mistake in either.

use super::c_api::Api;
use super::types::{Fmi3FmuState, Fmi3Instance, Fmi3Status};
use super::{Call, Interface, ModelState, VarType};
use std::ptr::{null, null_mut};

/// The allowed-call table of FMI 3.0 (§2.3 common states, §3.2 Model Exchange, §4.2
/// Co-Simulation) for an FMU with structural parameters, FMU-state support, no clocks, no
/// Scheduled Execution and no Event Mode in Co-Simulation. Columns: the function; where it
/// can be used at all (`ME`, `CS`, `both`); the states where it is allowed: I Instantiated,
/// C Configuration Mode, N Initialization Mode, E Event Mode, T Continuous-Time Mode, S Step
/// Mode, R Reconfiguration Mode, X Terminated, `-` none. `fmi3EnterConfigurationMode` in E
/// and S (into Reconfiguration Mode, §2.3.7) is allowed by the state, and refused by an FMU
/// without tunable structural parameters for that reason.
pub const TABLE: &str = "
fmi3SetDebugLogging                   both ICNETSRX
fmi3EnterInitializationMode           both I
fmi3ExitInitializationMode            both N
fmi3EnterEventMode                    ME   T
fmi3Terminate                         both ETSR
fmi3Reset                             both ICNETSRX
fmi3GetFloat32                        both ICNETSRX
fmi3GetFloat64                        both ICNETSRX
fmi3GetInt8                           both ICNETSRX
fmi3GetUInt8                          both ICNETSRX
fmi3GetInt16                          both ICNETSRX
fmi3GetUInt16                         both ICNETSRX
fmi3GetInt32                          both ICNETSRX
fmi3GetUInt32                         both ICNETSRX
fmi3GetInt64                          both ICNETSRX
fmi3GetUInt64                         both ICNETSRX
fmi3GetBoolean                        both ICNETSRX
fmi3GetString                         both ICNETSRX
fmi3GetBinary                         both ICNETSRX
fmi3GetClock                          ME   E
fmi3SetFloat32                        both ICNETSR
fmi3SetFloat64                        both ICNETSR
fmi3SetInt8                           both ICNESR
fmi3SetUInt8                          both ICNESR
fmi3SetInt16                          both ICNESR
fmi3SetUInt16                         both ICNESR
fmi3SetInt32                          both ICNESR
fmi3SetUInt32                         both ICNESR
fmi3SetInt64                          both ICNESR
fmi3SetUInt64                         both ICNESR
fmi3SetBoolean                        both ICNESR
fmi3SetString                         both ICNESR
fmi3SetBinary                         both ICNESR
fmi3SetClock                          ME   E
fmi3GetNumberOfVariableDependencies   both ICNETSRX
fmi3GetVariableDependencies           both ICNETSRX
fmi3GetFMUState                       both ICNETSRX
fmi3SetFMUState                       both ICNETSRX
fmi3FreeFMUState                      both ICNETSRX
fmi3SerializedFMUStateSize            both ICNETSRX
fmi3SerializeFMUState                 both ICNETSRX
fmi3DeserializeFMUState               both ICNETSRX
fmi3GetDirectionalDerivative          both NETSX
fmi3GetAdjointDerivative              both NETSX
fmi3EnterConfigurationMode            both IES
fmi3ExitConfigurationMode             both CR
fmi3GetIntervalDecimal                both -
fmi3GetIntervalFraction               both -
fmi3GetShiftDecimal                   both -
fmi3GetShiftFraction                  both -
fmi3SetIntervalDecimal                both -
fmi3SetIntervalFraction               both -
fmi3SetShiftDecimal                   both -
fmi3SetShiftFraction                  both -
fmi3EvaluateDiscreteStates            both -
fmi3UpdateDiscreteStates              ME   E
fmi3EnterContinuousTimeMode           ME   E
fmi3CompletedIntegratorStep           ME   T
fmi3SetTime                           ME   ET
fmi3SetContinuousStates               ME   T
fmi3GetContinuousStateDerivatives     ME   NETX
fmi3GetEventIndicators                ME   NETX
fmi3GetContinuousStates               ME   NETX
fmi3GetNominalsOfContinuousStates     ME   NETX
fmi3GetNumberOfEventIndicators        ME   ICNETRX
fmi3GetNumberOfContinuousStates       ME   ICNETRX
fmi3EnterStepMode                     CS   -
fmi3GetOutputDerivatives              CS   SX
fmi3DoStep                            CS   S
fmi3ActivateModelPartition            both -
";

/// The letter of `state` in [`TABLE`].
fn letter(state: ModelState) -> char {
    match state {
        ModelState::Instantiated => 'I',
        ModelState::ConfigurationMode => 'C',
        ModelState::InitializationMode => 'N',
        ModelState::EventMode => 'E',
        ModelState::ContinuousTimeMode => 'T',
        ModelState::StepMode => 'S',
        ModelState::ReconfigurationMode => 'R',
        ModelState::Terminated => 'X',
        ModelState::Fatal => '!',
    }
}

/// Whether the standard allows `call` for `interface` in `state` (per [`TABLE`]).
pub fn allowed(call: Call, interface: Interface, state: ModelState) -> bool {
    let row = TABLE
        .lines()
        .find(|l| l.split_whitespace().next() == Some(call.name()))
        .unwrap_or_else(|| panic!("{} missing from TABLE", call.name()));
    let cols: Vec<&str> = row.split_whitespace().collect();
    let usable = match cols[1] {
        "both" => true,
        "ME" => interface == Interface::ModelExchange,
        "CS" => interface == Interface::CoSimulation,
        other => panic!("bad interface column {other}"),
    };
    usable && cols[2].contains(letter(state))
}

/// The state the standard prescribes after `call` succeeded in `state` (§2.3, §3.2, §4.2).
pub fn after(call: Call, interface: Interface, state: ModelState) -> ModelState {
    use ModelState::*;
    let running = match interface {
        Interface::ModelExchange => EventMode,
        Interface::CoSimulation => StepMode,
    };
    match (call, state) {
        (Call::EnterConfigurationMode, Instantiated) => ConfigurationMode,
        (Call::EnterConfigurationMode, _) => ReconfigurationMode,
        (Call::ExitConfigurationMode, ConfigurationMode) => Instantiated,
        (Call::ExitConfigurationMode, _) => running,
        (Call::EnterInitializationMode, _) => InitializationMode,
        (Call::ExitInitializationMode, _) => running,
        (Call::EnterEventMode, _) => EventMode,
        (Call::EnterContinuousTimeMode, _) => ContinuousTimeMode,
        (Call::Terminate, _) => Terminated,
        (Call::Reset, _) => Instantiated,
        _ => state,
    }
}

/// The states of the standard an instance of `interface` has (without Event Mode in
/// Co-Simulation; not Fatal, which no legal sequence reaches).
pub fn states_of(interface: Interface) -> Vec<ModelState> {
    ModelState::ALL.into_iter().filter(|s| s.is_of(interface) && *s != ModelState::Fatal).collect()
}

/// Whether `text` is one of the messages the layer's state machine (and nothing else) gives
/// for a call the state or the FMU's capabilities do not allow.
pub fn is_state_refusal(text: &str) -> bool {
    [
        "is not allowed in",
        "function; this instance was instantiated for",
        "not supported by this FMU",
        "this FMU has no clocks",
        "does not provide Scheduled",
    ]
    .iter()
    .any(|p| text.contains(p))
}

/// Calls `call` on `inst` through `api` when its arguments need nothing of the model: the mode
/// changes (initialization from 0 s, stop time 1 s, no tolerance), the counts, the clock
/// functions with no value references, `fmi3UpdateDiscreteStates`,
/// `fmi3CompletedIntegratorStep`, `fmi3SetTime(0)`, one `fmi3DoStep` of 1 ms from 0 s. `None`
/// for the calls whose value references, arrays or FMU states are the model's, which the suite
/// calls itself.
///
/// # Safety
/// `inst` is an instance of `api`'s model (live, or NULL or freed: the layer refuses those).
pub unsafe fn invoke_model_independent(
    api: &Api,
    inst: Fmi3Instance,
    call: Call,
) -> Option<Fmi3Status> {
    let (mut b, mut t, mut count) = ([false; 5], 0.0, 0usize);
    let [b0, b1, b2, b3, b4] = &mut b;
    // SAFETY: the caller's instance; every out-pointer is writable; no array is passed with a
    // non-zero length.
    let status = unsafe {
        match call {
            Call::SetDebugLogging => (api.fmi3SetDebugLogging)(inst, true, 0, null()),
            Call::EnterInitializationMode => {
                (api.fmi3EnterInitializationMode)(inst, false, 0.0, 0.0, true, 1.0)
            }
            Call::ExitInitializationMode => (api.fmi3ExitInitializationMode)(inst),
            Call::EnterEventMode => (api.fmi3EnterEventMode)(inst),
            Call::Terminate => (api.fmi3Terminate)(inst),
            Call::Reset => (api.fmi3Reset)(inst),
            Call::EnterConfigurationMode => (api.fmi3EnterConfigurationMode)(inst),
            Call::ExitConfigurationMode => (api.fmi3ExitConfigurationMode)(inst),
            Call::GetIntervalDecimal => {
                (api.fmi3GetIntervalDecimal)(inst, null(), 0, null_mut(), null_mut())
            }
            Call::GetIntervalFraction => {
                (api.fmi3GetIntervalFraction)(inst, null(), 0, null_mut(), null_mut(), null_mut())
            }
            Call::GetShiftDecimal => (api.fmi3GetShiftDecimal)(inst, null(), 0, null_mut()),
            Call::GetShiftFraction => {
                (api.fmi3GetShiftFraction)(inst, null(), 0, null_mut(), null_mut())
            }
            Call::SetIntervalDecimal => (api.fmi3SetIntervalDecimal)(inst, null(), 0, null()),
            Call::SetIntervalFraction => {
                (api.fmi3SetIntervalFraction)(inst, null(), 0, null(), null())
            }
            Call::SetShiftDecimal => (api.fmi3SetShiftDecimal)(inst, null(), 0, null()),
            Call::SetShiftFraction => (api.fmi3SetShiftFraction)(inst, null(), 0, null(), null()),
            Call::EvaluateDiscreteStates => (api.fmi3EvaluateDiscreteStates)(inst),
            Call::UpdateDiscreteStates => {
                (api.fmi3UpdateDiscreteStates)(inst, b0, b1, b2, b3, b4, &mut t)
            }
            Call::EnterContinuousTimeMode => (api.fmi3EnterContinuousTimeMode)(inst),
            Call::CompletedIntegratorStep => (api.fmi3CompletedIntegratorStep)(inst, true, b0, b1),
            Call::SetTime => (api.fmi3SetTime)(inst, 0.0),
            Call::GetNumberOfEventIndicators => {
                (api.fmi3GetNumberOfEventIndicators)(inst, &mut count)
            }
            Call::GetNumberOfContinuousStates => {
                (api.fmi3GetNumberOfContinuousStates)(inst, &mut count)
            }
            Call::EnterStepMode => (api.fmi3EnterStepMode)(inst),
            Call::DoStep => (api.fmi3DoStep)(inst, 0.0, 1e-3, true, b0, b1, b2, &mut t),
            Call::ActivateModelPartition => (api.fmi3ActivateModelPartition)(inst, 0, 0.0),
            _ => return None,
        }
    };
    Some(status)
}

/// The instance a hostile suite takes FMU states from for the FMU-state calls it makes (on
/// itself or on another instance); `quiet` drops the messages these helper calls log, so that
/// the suite reads only those of the call under test.
pub struct StateDonor<'a, Quiet: Fn()> {
    pub api: &'a Api,
    pub instance: Fmi3Instance,
    pub quiet: Quiet,
}

impl<Quiet: Fn()> StateDonor<'_, Quiet> {
    /// A live FMU state of the donor in its current state (NULL where it gives none: after
    /// fmi3Fatal).
    pub fn snapshot(&self) -> Fmi3FmuState {
        let mut s = null_mut();
        // SAFETY: a live instance (the struct's contract), a valid out-pointer.
        unsafe { (self.api.fmi3GetFMUState)(self.instance, &mut s) };
        (self.quiet)();
        s
    }

    /// Frees a state of [`snapshot`](Self::snapshot) (or one deserialized for the donor).
    pub fn free(&self, mut s: Fmi3FmuState) {
        if !s.is_null() {
            // SAFETY: a live instance and one of its states.
            assert_eq!(unsafe { (self.api.fmi3FreeFMUState)(self.instance, &mut s) }, 0);
        }
    }

    /// The serialized bytes of a snapshot (empty where there is none).
    pub fn serialized(&self) -> Vec<u8> {
        let s = self.snapshot();
        let mut size = 0;
        let mut bytes = Vec::new();
        // SAFETY: a live instance and state; `bytes` holds `size`.
        unsafe {
            if !s.is_null()
                && (self.api.fmi3SerializedFMUStateSize)(self.instance, s, &mut size) == 0
            {
                bytes.resize(size, 0);
                let status =
                    (self.api.fmi3SerializeFMUState)(self.instance, s, bytes.as_mut_ptr(), size);
                assert_eq!(status, 0, "fmi3SerializeFMUState of its own size");
            }
        }
        self.free(s);
        (self.quiet)();
        bytes
    }

    /// `f` on a fresh snapshot, which is freed after.
    fn with_snapshot(&self, f: impl FnOnce(Fmi3FmuState) -> Fmi3Status) -> Fmi3Status {
        let s = self.snapshot();
        let status = f(s);
        self.free(s);
        status
    }

    /// Calls one of the six FMU-state functions on `inst` with the donor's states and bytes
    /// (`fmi3GetFMUState` into a fresh pointer); `None` for any other call.
    ///
    /// # Safety
    /// `inst` is an instance of the donor's model (live, or NULL or freed: the layer refuses
    /// those).
    pub unsafe fn invoke(&self, inst: Fmi3Instance, call: Call) -> Option<Fmi3Status> {
        let api = self.api;
        // SAFETY: the caller's instance; the states are live states of the donor; every buffer
        // has the length passed with it.
        let status = unsafe {
            match call {
                Call::GetFmuState => {
                    let mut s = null_mut();
                    let status = (api.fmi3GetFMUState)(inst, &mut s);
                    self.free(s);
                    status
                }
                Call::SetFmuState => self.with_snapshot(|s| (api.fmi3SetFMUState)(inst, s)),
                Call::FreeFmuState => {
                    let mut s = self.snapshot();
                    let status = (api.fmi3FreeFMUState)(inst, &mut s);
                    self.free(s);
                    status
                }
                Call::SerializedFmuStateSize => {
                    let mut size = 0;
                    self.with_snapshot(|s| (api.fmi3SerializedFMUStateSize)(inst, s, &mut size))
                }
                Call::SerializeFmuState => {
                    let mut bytes = vec![0u8; 1 << 16];
                    let n = bytes.len();
                    self.with_snapshot(|s| {
                        (api.fmi3SerializeFMUState)(inst, s, bytes.as_mut_ptr(), n)
                    })
                }
                Call::DeserializeFmuState => {
                    let (bytes, mut restored) = (self.serialized(), null_mut());
                    let status = (api.fmi3DeserializeFMUState)(
                        inst,
                        bytes.as_ptr(),
                        bytes.len(),
                        &mut restored,
                    );
                    self.free(restored);
                    status
                }
                _ => return None,
            }
        };
        Some(status)
    }
}

// ---------------------------------------------------------------- a master for any model

/// The legal calls that take a fresh instance to `state` (FMI 3.0 §2.3, §3.2, §4.2), each
/// with the model-independent arguments of [`invoke_model_independent`].
pub fn path_to(state: ModelState) -> &'static [Call] {
    use Call::*;
    const RUN: [Call; 2] = [EnterInitializationMode, ExitInitializationMode];
    match state {
        ModelState::Instantiated => &[],
        ModelState::ConfigurationMode => &[EnterConfigurationMode],
        ModelState::InitializationMode => &[EnterInitializationMode],
        ModelState::EventMode | ModelState::StepMode => &RUN,
        ModelState::ContinuousTimeMode => &[RUN[0], RUN[1], EnterContinuousTimeMode],
        ModelState::ReconfigurationMode => &[RUN[0], RUN[1], EnterConfigurationMode],
        ModelState::Terminated => &[RUN[0], RUN[1], Terminate],
        ModelState::Fatal => panic!("Fatal is not reached by a legal sequence"),
    }
}

/// Takes the fresh instance `inst` to `state` by the calls of [`path_to`]; the call that
/// failed, with its status, otherwise.
///
/// # Safety
/// `inst` is a live instance of `api`'s model in Instantiated.
pub unsafe fn reach(api: &Api, inst: Fmi3Instance, state: ModelState) -> Result<(), String> {
    for &call in path_to(state) {
        // SAFETY: the caller's live instance.
        let status = unsafe { invoke_model_independent(api, inst, call) };
        if status != Some(0) {
            return Err(format!("reaching {}: {} answered {status:?}", state.name(), call.name()));
        }
    }
    Ok(())
}

/// Every (interface, state, call) a sweep over `interfaces` visits: every function in each of
/// the `states` of an interface.
pub fn sweep(
    interfaces: &[Interface],
    states: impl Fn(Interface) -> Vec<ModelState>,
) -> Vec<(Interface, ModelState, Call)> {
    let mut all = Vec::new();
    for &interface in interfaces {
        for state in states(interface) {
            all.extend(Call::all().into_iter().map(|call| (interface, state, call)));
        }
    }
    all
}

/// "fmi3DoStep in Step Mode (Co-Simulation)": the case of a sweep in a failure message.
pub fn context(interface: Interface, state: ModelState, call: Call) -> String {
    format!("{} in {} ({})", call.name(), state.name(), interface.name())
}

/// `fmi3Get<ty>` (`get`) or `fmi3Set<ty>` of the variables `vrs` of `ty`, one value each (the
/// type's default value when setting): the plausible typed call of a sweep, with the model's
/// variables of that type (none: nValueReferences = 0).
///
/// # Safety
/// `inst` is an instance of `api`'s model (live, or NULL or freed: the layer refuses those);
/// each of `vrs` is a scalar.
pub unsafe fn invoke_typed(
    api: &Api,
    inst: Fmi3Instance,
    ty: VarType,
    get: bool,
    vrs: &[u32],
) -> Fmi3Status {
    type Getter<T> = unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *mut T, usize) -> i32;
    type Setter<T> = unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *const T, usize) -> i32;
    /// One value of `T` per reference.
    unsafe fn access<T: Default + Clone>(
        inst: Fmi3Instance,
        vrs: &[u32],
        get: bool,
        getter: Getter<T>,
        setter: Setter<T>,
    ) -> Fmi3Status {
        let mut values = vec![T::default(); vrs.len()];
        let (n, v) = (vrs.len(), values.as_mut_ptr());
        // SAFETY: arrays of `n` elements.
        unsafe {
            if get {
                getter(inst, vrs.as_ptr(), n, v, n)
            } else {
                setter(inst, vrs.as_ptr(), n, v, n)
            }
        }
    }
    let (a, n) = (api, vrs.len());
    // SAFETY: (all arms) arrays of the lengths passed; the string, binary and clock calls pass
    // no references (NULL with a count of 0).
    unsafe {
        match ty {
            VarType::Float32 => access(inst, vrs, get, a.fmi3GetFloat32, a.fmi3SetFloat32),
            VarType::Float64 => access(inst, vrs, get, a.fmi3GetFloat64, a.fmi3SetFloat64),
            VarType::Int8 => access(inst, vrs, get, a.fmi3GetInt8, a.fmi3SetInt8),
            VarType::UInt8 => access(inst, vrs, get, a.fmi3GetUInt8, a.fmi3SetUInt8),
            VarType::Int16 => access(inst, vrs, get, a.fmi3GetInt16, a.fmi3SetInt16),
            VarType::UInt16 => access(inst, vrs, get, a.fmi3GetUInt16, a.fmi3SetUInt16),
            VarType::Int32 => access(inst, vrs, get, a.fmi3GetInt32, a.fmi3SetInt32),
            VarType::UInt32 => access(inst, vrs, get, a.fmi3GetUInt32, a.fmi3SetUInt32),
            VarType::Int64 => access(inst, vrs, get, a.fmi3GetInt64, a.fmi3SetInt64),
            VarType::UInt64 => access(inst, vrs, get, a.fmi3GetUInt64, a.fmi3SetUInt64),
            VarType::Boolean => access(inst, vrs, get, a.fmi3GetBoolean, a.fmi3SetBoolean),
            _ if n > 0 => panic!("invoke_typed passes no {} values", ty.name()),
            VarType::String if get => (a.fmi3GetString)(inst, null(), 0, null_mut(), 0),
            VarType::String => (a.fmi3SetString)(inst, null(), 0, null(), 0),
            VarType::Binary if get => (a.fmi3GetBinary)(inst, null(), 0, null_mut(), null_mut(), 0),
            VarType::Binary => (a.fmi3SetBinary)(inst, null(), 0, null(), null(), 0),
            VarType::Clock if get => (a.fmi3GetClock)(inst, null(), 0, null_mut()),
            VarType::Clock => (a.fmi3SetClock)(inst, null(), 0, null()),
        }
    }
}

/// One message of an instance's logger callback: (status, category, text).
pub type Message = (Fmi3Status, String, String);

/// Checks the answer of the sweep's `call` in `state` against [`TABLE`]: allowed, no refusal
/// of the state machine in `log` and the state of [`after`] (the state kept if the call
/// failed); forbidden, fmi3Error, a refusal at status fmi3Error in category logStatusError
/// that names the function, the state kept. `now` is the instance's state after the call.
pub fn check_against_table(
    (interface, state, call): (Interface, ModelState, Call),
    status: Fmi3Status,
    log: &[Message],
    now: ModelState,
) -> Result<(), String> {
    let context = context(interface, state, call);
    let refusal = log.iter().find(|m| is_state_refusal(&m.2));
    if allowed(call, interface, state) {
        if let Some(m) = refusal {
            return Err(format!("{context}: allowed, but refused: {m:?}"));
        }
        let expected = if status <= 1 { after(call, interface, state) } else { state };
        if now != expected {
            return Err(format!(
                "{context}: status {status}, in {} not {}",
                now.name(),
                expected.name()
            ));
        }
        return Ok(());
    }
    if status != 3 {
        return Err(format!("{context}: forbidden, answered {status}, not fmi3Error: {log:?}"));
    }
    let m = refusal.ok_or_else(|| format!("{context}: no reason logged: {log:?}"))?;
    if (m.0, m.1.as_str()) != (3, "logStatusError") || !m.2.contains(call.name()) {
        return Err(format!("{context}: the refusal is not an error naming the function: {m:?}"));
    }
    if now != state {
        return Err(format!("{context}: a refused call changed the state to {}", now.name()));
    }
    Ok(())
}

/// The `fmi3LogMessageCallback` of [`Logged`]: `environment` is its message list.
unsafe extern "C" fn record(
    environment: super::types::Fmi3InstanceEnvironment,
    status: Fmi3Status,
    category: super::types::Fmi3String,
    message: super::types::Fmi3String,
) {
    // SAFETY: NUL-terminated strings by the FMI contract.
    let text = |s| unsafe { std::ffi::CStr::from_ptr(s) }.to_string_lossy().into_owned();
    // SAFETY: the environment of a `Logged` instance, which outlives it.
    let log = unsafe { &*(environment as *const std::sync::Mutex<Vec<Message>>) };
    log.lock().unwrap().push((status, text(category), text(message)));
}

/// An FMI 3.0 instance of the model `M`, created through its generic C functions
/// ([`Api::of`]) with the model's instantiation token, all log categories on and a logger
/// that records every message; freed on drop. What a hostile suite of any model needs to
/// drive it in-process.
pub struct Logged<M: crate::Model> {
    pub c: Fmi3Instance,
    pub interface: Interface,
    log: Box<std::sync::Mutex<Vec<Message>>>,
    model: std::marker::PhantomData<M>,
}

impl<M: crate::Model> Logged<M> {
    /// The functions of `M`.
    pub const API: Api = Api::of::<M>();

    /// A fresh instance of `interface` named `name` (with the feature `fault-injection`, a
    /// `fault-injection:panic:<function>` name makes that function panic).
    pub fn new(interface: Interface, name: &str) -> Self {
        let log = Box::new(std::sync::Mutex::new(Vec::new()));
        let env = &*log as *const std::sync::Mutex<Vec<Message>> as *mut std::ffi::c_void;
        let name = std::ffi::CString::new(name).unwrap();
        let token = M::description(super::instance::LAYOUT).token;
        let token = std::ffi::CString::new(token).unwrap();
        let api = Self::API;
        // SAFETY: valid C strings; the logger and its environment (the Box) outlive the
        // instance.
        let c = unsafe {
            match interface {
                Interface::ModelExchange => (api.fmi3InstantiateModelExchange)(
                    name.as_ptr(),
                    token.as_ptr(),
                    null(),
                    false,
                    true,
                    env,
                    Some(record),
                ),
                Interface::CoSimulation => (api.fmi3InstantiateCoSimulation)(
                    name.as_ptr(),
                    token.as_ptr(),
                    null(),
                    false,
                    true,
                    false,
                    false,
                    null(),
                    0,
                    env,
                    Some(record),
                    None,
                ),
            }
        };
        assert!(!c.is_null(), "instantiation failed: {:?}", log.lock().unwrap());
        Self { c, interface, log, model: std::marker::PhantomData }
    }

    /// A fresh instance named `name` in `state`, reached by [`reach`]; its messages dropped.
    pub fn reach_named(interface: Interface, state: ModelState, name: &str) -> Self {
        let fmu = Self::new(interface, name);
        // SAFETY: a fresh live instance.
        if let Err(e) = unsafe { reach(&Self::API, fmu.c, state) } {
            panic!("{e}: {:?}", fmu.take_log());
        }
        assert_eq!(fmu.state(), state);
        fmu.take_log();
        fmu
    }

    /// The layer's state of the instance (read through the layer's own lookup).
    pub fn state(&self) -> ModelState {
        self.with(|i| i.state)
    }

    /// `f` of the front end's instance behind the pointer.
    pub fn with<T>(&self, f: impl FnOnce(&mut super::instance::Instance<M>) -> T) -> T {
        // SAFETY: a live instance of `M` (this struct's), not used concurrently.
        f(unsafe { super::instance::Instance::<M>::from_raw(self.c) }.expect("live"))
    }

    /// Takes the messages logged so far.
    pub fn take_log(&self) -> Vec<Message> {
        std::mem::take(&mut *self.log.lock().unwrap())
    }

    /// The texts of the messages logged so far, taken, one a line.
    pub fn texts(&self) -> String {
        self.take_log().iter().map(|m| m.2.as_str()).collect::<Vec<_>>().join("\n")
    }

    /// Whether the instance still works (after a refusal or a panic): fmi3Reset, then a
    /// legal fmi3EnterInitializationMode into Initialization Mode.
    pub fn still_usable(&self) -> Result<(), String> {
        let api = Self::API;
        // SAFETY: a live instance.
        unsafe {
            if (api.fmi3Reset)(self.c) != 0 {
                return Err(format!("fmi3Reset failed: {:?}", self.take_log()));
            }
            reach(&api, self.c, ModelState::InitializationMode)
                .map_err(|e| format!("{e}: {:?}", self.take_log()))
        }
    }
}

impl<M: crate::Model> Drop for Logged<M> {
    fn drop(&mut self) {
        // SAFETY: the instance is freed once, here.
        unsafe { (Self::API.fmi3FreeInstance)(self.c) }
    }
}
