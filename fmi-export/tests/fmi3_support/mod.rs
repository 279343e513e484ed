//! The toy model of the FMI 3.0 layer's tests and a small in-process master for it.
//!
//! `Decay`: `n` independent states `x_i` with `dx_i/dt = -k x_i` (so `x_i(t) = x_i(0)
//! e^{-k t}`, the exact solution the Co-Simulation step uses), event indicators `z_i = x_i -
//! 1/2`. The structural parameter `n` (tunable) sizes the arrays `x` and `der(x)`, so the
//! number of continuous states and event indicators depend on it, as FMI 3.0 allows.
//!
//! | vr | name     | type    | causality           | size |
//! |----|----------|---------|---------------------|------|
//! | 1  | n        | UInt64  | structuralParameter | 1    |
//! | 2  | k        | Float64 | parameter (tunable) | 1    |
//! | 3  | x        | Float64 | local (state)       | n    |
//! | 4  | der(x)   | Float64 | local (derivative)  | n    |
//! | 5  | steps    | Int32   | output              | 1    |
//! | 6  | frozen   | Boolean | input               | 1    |
#![allow(dead_code)]

use fmi_export::fmi3::c_api::Api;
use fmi_export::fmi3::instance::Instance;
use fmi_export::fmi3::types::*;
use fmi_export::fmi3::{Interface, ModelState, VarType};
use fmi_export::model::{
    Capabilities, Context, Dependency, Description, DiscreteStates, Layout, Model, StepOutcome,
    VariableInfo,
};
use fmi_export::model_description::Variability;
use fmi_export::state_codec::{Reader, Writer};
use fmi_export::status::{FmiError, FmiResult};
use std::cell::RefCell;
use std::ffi::{CStr, CString};
use std::ptr::null;

pub const N: u32 = 1;
pub const K: u32 = 2;
pub const X: u32 = 3;
pub const DER_X: u32 = 4;
pub const STEPS: u32 = 5;
pub const FROZEN: u32 = 6;

/// `k` that makes `fmi3DoStep` panic, and one that makes it answer fmi3Fatal.
pub const PANIC_K: f64 = 666.0;
pub const FATAL_K: f64 = 777.0;

pub const TOKEN: &str = "{fmi3-layer-test-decay}";

#[derive(Clone, Debug, PartialEq)]
pub struct Decay {
    pub n: u64,
    pub k: f64,
    pub x: Vec<f64>,
    pub t: f64,
    pub steps: i32,
    pub frozen: bool,
}

fn unknown(vr: u32, ty: &str) -> FmiError {
    FmiError::error(format!("value reference {vr} is not a {ty} variable of Decay"))
}

impl Decay {
    fn derivatives(&self) -> Vec<f64> {
        let k = if self.frozen { 0.0 } else { self.k };
        self.x.iter().map(|x| -k * x).collect()
    }
}

impl Model for Decay {
    const LOG_CATEGORIES: &'static [&'static str] =
        &["logEvents", "logStatusWarning", "logStatusDiscard", "logStatusError", "logCalls"];
    const CAPABILITIES: Capabilities = Capabilities {
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivatives: true,
        max_output_derivative_order: 1,
        has_structural_parameters: true,
        has_tunable_structural_parameters: true,
        ..Capabilities::basic(true, true)
    };

    fn description(_: Layout) -> Description {
        Description { token: TOKEN, state_magic: b"FMI3STAT" }
    }

    fn instantiate(_: Interface, _: Layout) -> Self {
        Decay { n: 2, k: 1.0, x: vec![1.0; 2], t: 0.0, steps: 0, frozen: false }
    }

    fn last_successful_time(&self) -> f64 {
        self.t
    }

    fn variable_info(&self, ty: VarType, vr: u32) -> Option<VariableInfo> {
        let n = self.n as usize;
        match (ty, vr) {
            (VarType::UInt64, N) => {
                Some(VariableInfo { count: 1, structural_parameter: Some(Variability::Tunable) })
            }
            (VarType::Float64, K) => Some(VariableInfo::SCALAR),
            (VarType::Float64, X | DER_X) => Some(VariableInfo::array(n)),
            (VarType::Int32, STEPS) | (VarType::Boolean, FROZEN) => Some(VariableInfo::SCALAR),
            _ => None,
        }
    }

    fn exit_configuration_mode(&mut self, ctx: &Context) -> FmiResult {
        self.x.resize(self.n as usize, 1.0);
        ctx.event(&format!("n = {}: {} states", self.n, self.x.len()));
        Ok(())
    }

    fn setup_experiment(
        &mut self,
        _: &Context,
        _: Option<f64>,
        start_time: f64,
        _: Option<f64>,
    ) -> FmiResult {
        self.t = start_time;
        Ok(())
    }

    fn enter_initialization_mode(&mut self, _: &Context) -> FmiResult {
        Ok(())
    }

    fn exit_initialization_mode(&mut self, _: &Context) -> FmiResult {
        Ok(())
    }

    fn get_float64(&mut self, _: &Context, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        let mut values = Vec::with_capacity(out.len());
        for &vr in vrs {
            match vr {
                K => values.push(self.k),
                X => values.extend(&self.x),
                DER_X => values.extend(self.derivatives()),
                _ => return Err(unknown(vr, "Float64")),
            }
        }
        out.copy_from_slice(&values);
        Ok(())
    }

    fn set_float64(&mut self, _: &Context, vrs: &[u32], values: &[f64]) -> FmiResult {
        let mut next = self.clone();
        let mut rest = values;
        for &vr in vrs {
            match vr {
                K => (next.k, rest) = (rest[0], &rest[1..]),
                X => {
                    let (x, r) = rest.split_at(next.x.len());
                    (next.x, rest) = (x.to_vec(), r);
                }
                DER_X => return Err(FmiError::error("der(x) is calculated and cannot be set")),
                _ => return Err(unknown(vr, "Float64")),
            }
        }
        *self = next;
        Ok(())
    }

    fn get_uint64(&mut self, _: &Context, vrs: &[u32], out: &mut [u64]) -> FmiResult {
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = if vr == N { self.n } else { return Err(unknown(vr, "UInt64")) };
        }
        Ok(())
    }

    fn set_uint64(&mut self, _: &Context, vrs: &[u32], values: &[u64]) -> FmiResult {
        for (&vr, &v) in vrs.iter().zip(values) {
            if vr != N {
                return Err(unknown(vr, "UInt64"));
            }
            if !(1..=16).contains(&v) {
                return Err(FmiError::error(format!("n = {v}: must be in 1..=16")));
            }
        }
        if let Some(&v) = values.last() {
            self.n = v;
        }
        Ok(())
    }

    fn get_int32(&mut self, _: &Context, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = if vr == STEPS { self.steps } else { return Err(unknown(vr, "Int32")) };
        }
        Ok(())
    }

    fn get_boolean(&mut self, _: &Context, vrs: &[u32], out: &mut [bool]) -> FmiResult {
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = if vr == FROZEN { self.frozen } else { return Err(unknown(vr, "Boolean")) };
        }
        Ok(())
    }

    fn set_boolean(&mut self, _: &Context, vrs: &[u32], values: &[bool]) -> FmiResult {
        if let Some(&vr) = vrs.iter().find(|&&vr| vr != FROZEN) {
            return Err(unknown(vr, "Boolean"));
        }
        if let Some(&v) = values.last() {
            self.frozen = v;
        }
        Ok(())
    }

    fn number_of_continuous_states(&self) -> usize {
        self.x.len()
    }

    fn number_of_event_indicators(&self) -> usize {
        self.x.len()
    }

    fn set_time(&mut self, _: &Context, t: f64) -> FmiResult {
        self.t = t;
        Ok(())
    }

    fn set_continuous_states(&mut self, _: &Context, x: &[f64]) -> FmiResult {
        self.x.copy_from_slice(x);
        Ok(())
    }

    fn get_continuous_states(&mut self, _: &Context, x: &mut [f64]) -> FmiResult {
        x.copy_from_slice(&self.x);
        Ok(())
    }

    fn get_continuous_state_derivatives(&mut self, _: &Context, dx: &mut [f64]) -> FmiResult {
        dx.copy_from_slice(&self.derivatives());
        Ok(())
    }

    fn get_event_indicators(&mut self, _: &Context, z: &mut [f64]) -> FmiResult {
        for (z, x) in z.iter_mut().zip(&self.x) {
            *z = x - 0.5;
        }
        Ok(())
    }

    fn update_discrete_states(&mut self, _: &Context) -> FmiResult<DiscreteStates> {
        Ok(DiscreteStates::default())
    }

    fn completed_integrator_step(&mut self, _: &Context) -> FmiResult<(bool, bool)> {
        self.steps += 1;
        Ok((false, false))
    }

    /// Steps longer than 1 s are discarded (the FMU stays at `t`): the Discard path. Test
    /// hooks: `k = PANIC_K` panics, `k = FATAL_K` answers fmi3Fatal.
    fn do_step(&mut self, _: &Context, t: f64, h: f64) -> FmiResult<StepOutcome> {
        if self.k == PANIC_K {
            panic!("Decay: k = {PANIC_K} panics (test hook)");
        }
        if self.k == FATAL_K {
            return Err(FmiError {
                status: fmi_export::status::Status::Fatal,
                message: format!("Decay: k = {FATAL_K} is fatal (test hook)"),
            });
        }
        if h > 1.0 {
            return Err(FmiError::discard(format!("h = {h} > 1: step refused")));
        }
        let decay = if self.frozen { 1.0 } else { (-self.k * h).exp() };
        self.x.iter_mut().for_each(|x| *x *= decay);
        self.t = t + h;
        self.steps += 1;
        Ok(StepOutcome::completed(self.t))
    }

    fn get_output_derivatives(
        &mut self,
        _: &Context,
        vrs: &[u32],
        _: &[i32],
        out: &mut [f64],
    ) -> FmiResult {
        if let Some(&vr) = vrs.iter().find(|&&vr| vr != X) {
            return Err(FmiError::error(format!("no output derivative of {vr}")));
        }
        let d = self.derivatives();
        for (chunk, _) in out.chunks_mut(d.len()).zip(vrs) {
            chunk.copy_from_slice(&d);
        }
        Ok(())
    }

    /// d der(x) / d x = -k I.
    fn get_directional_derivative(
        &mut self,
        _: &Context,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> FmiResult {
        if unknowns != [DER_X] || knowns != [X] {
            return Err(FmiError::error("only d der(x) / d x is provided"));
        }
        for (s, v) in sensitivity.iter_mut().zip(seed) {
            *s = -self.k * v;
        }
        Ok(())
    }

    fn variable_dependencies(&mut self, _: &Context, dependent: u32) -> FmiResult<Vec<Dependency>> {
        Ok(match dependent {
            DER_X => (1..=self.x.len())
                .map(|i| Dependency {
                    element_of_dependent: i,
                    independent: X,
                    element_of_independent: i,
                    kind: 5,
                })
                .collect(),
            _ => Vec::new(),
        })
    }

    fn encode_state(&self, w: &mut Writer) -> FmiResult {
        w.u64(self.n);
        w.f64(self.k);
        w.f64s(&self.x);
        w.f64(self.t);
        w.u64(self.steps as u64);
        w.u8(self.frozen as u8);
        Ok(())
    }

    fn decode_state(r: &mut Reader, _: Interface, _: Layout) -> Result<Self, String> {
        let n = r.u64()?;
        let k = r.f64()?;
        let x = r.f64s(n as usize, "x")?;
        let t = r.f64()?;
        let steps = r.u64()? as i32;
        let frozen = r.u8()? != 0;
        Ok(Decay { n, k, x, t, steps, frozen })
    }
}

pub const API: Api = Api::of::<Decay>();

/// One message of the logger callback.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    pub status: Fmi3Status,
    pub category: String,
    pub text: String,
}

pub type Log = RefCell<Vec<Message>>;

/// The `fmi3LogMessageCallback`: `environment` is the instance's [`Log`].
pub unsafe extern "C" fn log_message(
    environment: Fmi3InstanceEnvironment,
    status: Fmi3Status,
    category: Fmi3String,
    message: Fmi3String,
) {
    let text = |s: Fmi3String| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned();
    // SAFETY: the tests pass a live `Log` as the instance environment.
    let log = unsafe { &*(environment as *const Log) };
    log.borrow_mut().push(Message { status, category: text(category), text: text(message) });
}

pub const OK: Fmi3Status = 0;
pub const WARNING: Fmi3Status = 1;
pub const DISCARD: Fmi3Status = 2;
pub const ERROR: Fmi3Status = 3;
pub const FATAL: Fmi3Status = 4;

/// An instance of `Decay` and its log, freed on drop.
pub struct Fmu {
    pub instance: Fmi3Instance,
    pub interface: Interface,
    pub log: Box<Log>,
    name: CString,
}

fn c(s: &str) -> CString {
    CString::new(s).unwrap()
}

impl Fmu {
    /// A new instance with `loggingOn = fmi3True`.
    pub fn new(interface: Interface) -> Fmu {
        Self::with_logging(interface, true)
    }

    pub fn with_logging(interface: Interface, logging_on: bool) -> Fmu {
        Self::named(interface, logging_on, "decay")
    }

    /// An instance named `name` (with the feature `fault-injection`, a name can ask for a
    /// panic in a function).
    pub fn named(interface: Interface, logging_on: bool, name: &str) -> Fmu {
        let log = Box::new(Log::default());
        let name = c(name);
        let token = c(TOKEN);
        let env = &*log as *const Log as Fmi3InstanceEnvironment;
        // SAFETY: valid strings and callback; the log outlives the instance.
        let instance = unsafe {
            match interface {
                Interface::ModelExchange => (API.fmi3InstantiateModelExchange)(
                    name.as_ptr(),
                    token.as_ptr(),
                    null(),
                    false,
                    logging_on,
                    env,
                    Some(log_message),
                ),
                Interface::CoSimulation => (API.fmi3InstantiateCoSimulation)(
                    name.as_ptr(),
                    token.as_ptr(),
                    null(),
                    false,
                    logging_on,
                    false,
                    false,
                    null(),
                    0,
                    env,
                    Some(log_message),
                    None,
                ),
            }
        };
        assert!(!instance.is_null(), "instantiation failed: {:?}", log.borrow());
        Fmu { instance, interface, log, name }
    }

    /// The layer's state of the instance (read through the gateway's own lookup).
    pub fn state(&self) -> ModelState {
        // SAFETY: a live instance of Decay, not used concurrently.
        unsafe { Instance::<Decay>::from_raw(self.instance) }.expect("live").state
    }

    pub fn model(&self) -> Decay {
        // SAFETY: as above.
        unsafe { Instance::<Decay>::from_raw(self.instance) }.expect("live").model.clone()
    }

    /// Takes the messages logged so far.
    pub fn take_log(&self) -> Vec<Message> {
        std::mem::take(&mut *self.log.borrow_mut())
    }

    /// The texts of the messages logged so far, taken.
    pub fn texts(&self) -> String {
        self.take_log().iter().map(|m| m.text.as_str()).collect::<Vec<_>>().join("\n")
    }

    pub fn enter_configuration(&self) -> Fmi3Status {
        // SAFETY: live instance.
        unsafe { (API.fmi3EnterConfigurationMode)(self.instance) }
    }

    pub fn exit_configuration(&self) -> Fmi3Status {
        // SAFETY: live instance.
        unsafe { (API.fmi3ExitConfigurationMode)(self.instance) }
    }

    pub fn enter_initialization(&self) -> Fmi3Status {
        // SAFETY: live instance.
        unsafe { (API.fmi3EnterInitializationMode)(self.instance, false, 0.0, 0.0, true, 10.0) }
    }

    pub fn exit_initialization(&self) -> Fmi3Status {
        // SAFETY: live instance.
        unsafe { (API.fmi3ExitInitializationMode)(self.instance) }
    }

    pub fn enter_continuous_time(&self) -> Fmi3Status {
        // SAFETY: live instance.
        unsafe { (API.fmi3EnterContinuousTimeMode)(self.instance) }
    }

    pub fn terminate(&self) -> Fmi3Status {
        // SAFETY: live instance.
        unsafe { (API.fmi3Terminate)(self.instance) }
    }

    pub fn reset(&self) -> Fmi3Status {
        // SAFETY: live instance.
        unsafe { (API.fmi3Reset)(self.instance) }
    }

    pub fn set_n(&self, n: u64) -> Fmi3Status {
        // SAFETY: live instance, one reference and one value.
        unsafe { (API.fmi3SetUInt64)(self.instance, &N, 1, &n, 1) }
    }

    pub fn get_f64(&self, vrs: &[u32], n_values: usize) -> (Fmi3Status, Vec<f64>) {
        let mut out = vec![f64::NAN; n_values];
        // SAFETY: arrays of the given lengths.
        let s = unsafe {
            (API.fmi3GetFloat64)(self.instance, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n_values)
        };
        (s, out)
    }

    pub fn set_f64(&self, vrs: &[u32], values: &[f64]) -> Fmi3Status {
        // SAFETY: arrays of the given lengths.
        unsafe {
            (API.fmi3SetFloat64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    /// `fmi3DoStep` with all out-arguments: (status, eventHandlingNeeded,
    /// terminateSimulation, earlyReturn, lastSuccessfulTime).
    pub fn do_step(&self, t: f64, h: f64) -> (Fmi3Status, bool, bool, bool, f64) {
        let (mut e, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: live instance, four writable outs.
        let s = unsafe {
            (API.fmi3DoStep)(self.instance, t, h, false, &mut e, &mut term, &mut early, &mut last)
        };
        (s, e, term, early, last)
    }

    /// Drives a fresh instance of this interface to `state` by a legal sequence.
    pub fn reach(interface: Interface, state: ModelState) -> Fmu {
        Self::reach_named(interface, state, "decay")
    }

    pub fn reach_named(interface: Interface, state: ModelState, name: &str) -> Fmu {
        let fmu = Fmu::named(interface, true, name);
        // SAFETY: a fresh live instance.
        if let Err(e) = unsafe { fmi_export::fmi3::testkit::reach(&API, fmu.instance, state) } {
            panic!("{e}: {:?}", fmu.take_log());
        }
        assert_eq!(fmu.state(), state);
        fmu.take_log();
        fmu
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: our live instance, freed once.
        unsafe { (API.fmi3FreeInstance)(self.instance) };
    }
}

/// The states an instance of `interface` can reach by legal calls.
pub fn reachable_states(interface: Interface) -> Vec<ModelState> {
    ModelState::ALL.into_iter().filter(|s| s.is_of(interface) && *s != ModelState::Fatal).collect()
}
