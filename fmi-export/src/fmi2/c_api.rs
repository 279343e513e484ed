//! The FMI 2.0 C functions, generic over the model: [`crate::export_fmi2!`] exports each as
//! the `#[no_mangle]` function of the same name for one model, and tests call them per
//! model (`c_api::fmi2DoStep::<M>`) without linking two sets of exports into one binary.
//!
//! Each function converts its C arguments (checking every pointer), and runs the model
//! through the gateway ([`super::instance::with_instance`]), which checks the instance and
//! the state machine and catches panics. Failures are logged through the master's logger
//! with the function name, what was wrong and how to fix it.
#![allow(non_snake_case)]

use super::instance::{with_instance, with_model, Instance, LAYOUT};
use super::logger::Logger;
use super::state_machine::{Call, Interface, ModelState};
use super::types::*;
use crate::c_args::{slice, slice_mut, string_arg};
use crate::log_categories::Category;
use crate::model::{state_format, Context, Model, StepOutcome};
use crate::model_description::Num;
use crate::status::{FmiError, FmiResult};
use std::ffi::c_char;
use std::panic::catch_unwind;

// ---------------------------------------------------------------- common

pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// The interface of `fmu_type`, if the model provides it.
fn interface_of<M: Model>(fmu_type: Fmi2Type) -> Result<Interface, String> {
    let c = M::CAPABILITIES;
    match fmu_type {
        FMI2_CO_SIMULATION if c.co_simulation => Ok(Interface::CoSimulation),
        FMI2_MODEL_EXCHANGE if c.model_exchange => Ok(Interface::ModelExchange),
        FMI2_CO_SIMULATION | FMI2_MODEL_EXCHANGE => Err(format!(
            "fmuType = {fmu_type}: this FMU supports {} only",
            if c.co_simulation { "Co-Simulation (1)" } else { "Model Exchange (0)" }
        )),
        other => Err(format!(
            "fmuType = {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
        )),
    }
}

/// # Safety
/// Pointer arguments as in the FMI 2.0 standard: NUL-terminated strings or
/// NULL, `functions` NULL or a valid `fmi2CallbackFunctions`.
pub unsafe extern "C" fn fmi2Instantiate<M: Model>(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    functions: *const CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    // SAFETY: `functions` is NULL or valid by the FMI contract.
    let Some(functions) = (unsafe { functions.as_ref() }).copied() else {
        return std::ptr::null_mut(); // no logger to tell the master
    };
    let result = catch_unwind(|| {
        // SAFETY: string arguments are NULL or NUL-terminated by the FMI contract.
        let (name, guid, resources) = unsafe {
            (string_arg(instance_name), string_arg(fmu_guid), string_arg(fmu_resource_location))
        };
        let logger = Logger::new(
            functions.logger,
            functions.component_environment,
            name.as_deref().unwrap_or(""),
            logging_on != FMI2_FALSE,
            M::LOG_CATEGORIES,
        );
        let fail = |message: String| {
            let text = format!("fmi2Instantiate: {message}");
            logger.log(Status::Error, Category::StatusError, &text);
            None
        };
        if name.as_deref().is_none_or(str::is_empty) {
            return fail("instanceName is NULL or empty; pass a non-empty name".into());
        }
        #[cfg(feature = "fault-injection")]
        crate::fault_injection::maybe_panic(logger.instance_name(), "fmi2Instantiate");
        let token = M::description(LAYOUT).token;
        if guid.as_deref() != Some(token) {
            let g = guid.map_or("NULL".into(), |g| format!("\"{g}\""));
            return fail(format!(
                "fmuGUID {g} does not match this binary's GUID \"{}\": the \
                 modelDescription.xml and the binary come from different builds",
                token
            ));
        }
        let interface = match interface_of::<M>(fmu_type) {
            Ok(interface) => interface,
            Err(message) => return fail(message),
        };
        // Only reported: neither FMU of this project reads resource files.
        let resources = match crate::resource_uri::resource_dir(resources.as_deref()) {
            Ok(dir) => dir.map_or("none".into(), |dir| dir.display().to_string()),
            Err(e) => {
                let message = format!(
                    "fmi2Instantiate: fmuResourceLocation {e}; the instance goes on without \
                     a resource folder (this FMU reads no resource files)"
                );
                logger.log(Status::Warning, Category::StatusWarning, &message);
                "unusable".into()
            }
        };
        let instance = Instance::<M>::new(logger, interface);
        instance
            .logger
            .event(&format!("instantiated ({}, resources {resources})", interface.name()));
        Some(instance)
    });
    match result {
        Ok(Some(instance)) => instance.into_raw(),
        Ok(None) => std::ptr::null_mut(),
        // Masters often crash on a NULL they were not told about: log, then return NULL.
        Err(_) => {
            // SAFETY: as above, NULL or NUL-terminated by the FMI contract.
            let name = unsafe { string_arg(instance_name) }.unwrap_or_default();
            let env = functions.component_environment;
            Logger::new(functions.logger, env, &name, false, M::LOG_CATEGORIES).log(
                Status::Error,
                Category::StatusError,
                "fmi2Instantiate: internal error; no instance was created. Please report \
                 this as a bug.",
            );
            std::ptr::null_mut()
        }
    }
}

/// # Safety
/// `c` is NULL or an instance from `fmi2Instantiate`, not used afterwards.
pub unsafe extern "C" fn fmi2FreeInstance<M: Model>(c: Fmi2Component) {
    // SAFETY: forwarded contract.
    unsafe { Instance::<M>::free(c) }
}

/// # Safety
/// `c` as for every instance function; `categories` holds `n` C strings.
pub unsafe extern "C" fn fmi2SetDebugLogging<M: Model>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    let body = |i: &mut Instance<M>| {
        // SAFETY: `categories` holds `n_categories` pointers by the FMI contract.
        let raw = unsafe { slice(categories, n_categories, "categories") }?;
        // SAFETY: each entry is NULL or NUL-terminated.
        let names: Vec<String> =
            raw.iter().map(|&s| unsafe { string_arg(s) }.unwrap_or_default()).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        i.logger.set_debug_logging(logging_on != FMI2_FALSE, &names).map_err(FmiError::error)
    };
    let describe = || format!("loggingOn = {logging_on}, nCategories = {n_categories}");
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance(c, Call::SetDebugLogging, describe, body) }
}

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe extern "C" fn fmi2SetupExperiment<M: Model>(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    let tol = (tolerance_defined != FMI2_FALSE).then_some(tolerance);
    let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
    let describe = || format!("tolerance = {tol:?}, startTime = {start_time}, stopTime = {stop:?}");
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe {
        with_model(c, Call::SetupExperiment, describe, |m: &mut M, ctx| {
            m.setup_experiment(ctx, tol, start_time, stop)
        })
    }
}

/// A call without arguments: `body` on the model.
///
/// # Safety
/// `c` is NULL or a live instance.
unsafe fn plain<M: Model>(
    c: Fmi2Component,
    call: Call,
    body: impl FnOnce(&mut M, &Context) -> FmiResult,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { with_model(c, call, String::new, body) }
}

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe extern "C" fn fmi2EnterInitializationMode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { plain(c, Call::EnterInitializationMode, M::enter_initialization_mode) }
}

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe extern "C" fn fmi2ExitInitializationMode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { plain(c, Call::ExitInitializationMode, M::exit_initialization_mode) }
}

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe extern "C" fn fmi2Terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { plain(c, Call::Terminate, M::terminate) }
}

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe extern "C" fn fmi2Reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe {
        plain(c, Call::Reset, |m: &mut M, ctx| {
            m.reset(ctx);
            Ok(())
        })
    }
}

// ---------------------------------------------------------------- values

/// Shared body of the `fmi2Get*` functions: the model fills a buffer of `U`, copied to the
/// master's array with `convert` on success or a warning (which comes with values).
///
/// # Safety
/// `vr` holds `nvr` references and `value` room for `nvr` values (or NULL with nvr = 0).
unsafe fn get_values<M: Model, U: Copy + Default, T>(
    c: Fmi2Component,
    call: Call,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    get: impl FnOnce(&mut M, &Context, &[u32], &mut [U]) -> FmiResult,
    convert: impl Fn(U) -> T,
) -> Fmi2Status {
    let body = |m: &mut M, ctx: &Context| {
        // SAFETY: array sizes by the FMI contract.
        let (vrs, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        let mut buffer = vec![U::default(); nvr];
        let result = get(m, ctx, vrs, &mut buffer);
        if matches!(&result, Ok(()) | Err(FmiError { status: Status::Warning, .. })) {
            for (o, &v) in out.iter_mut().zip(&buffer) {
                *o = convert(v);
            }
        }
        result
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_model(c, call, || format!("nvr = {nvr}"), body) }
}

/// Shared body of the `fmi2Set*` functions.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements (or are NULL with nvr = 0).
unsafe fn set_values<M: Model, T: Copy + std::fmt::Debug, U>(
    c: Fmi2Component,
    call: Call,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const T,
    set: impl FnOnce(&mut M, &Context, &[u32], &[U]) -> FmiResult,
    convert: impl Fn(T) -> U,
) -> Fmi2Status {
    // SAFETY: array sizes by the FMI contract.
    let arrays = unsafe { slice(vr, nvr, "vr").and_then(|v| Ok((v, slice(value, nvr, "value")?))) };
    let describe = || match &arrays {
        Ok((v, x)) => format!("vr = {v:?}, value = {x:?}"),
        Err(_) => format!("nvr = {nvr}"),
    };
    let body = |m: &mut M, ctx: &Context| {
        let (vrs, values) = arrays.clone()?;
        let values: Vec<U> = values.iter().map(|&v| convert(v)).collect();
        set(m, ctx, vrs, &values)
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_model(c, call, describe, body) }
}

fn to_fmi2_boolean(b: bool) -> Fmi2Boolean {
    if b {
        FMI2_TRUE
    } else {
        FMI2_FALSE
    }
}

/// # Safety
/// FMI 2.0 contract of `fmi2GetReal`.
pub unsafe extern "C" fn fmi2GetReal<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { get_values(c, Call::GetReal, vr, nvr, value, M::get_float64, |v| v) }
}

/// # Safety
/// FMI 2.0 contract of `fmi2GetInteger`.
pub unsafe extern "C" fn fmi2GetInteger<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { get_values(c, Call::GetInteger, vr, nvr, value, M::get_int32, |v| v) }
}

/// # Safety
/// FMI 2.0 contract of `fmi2GetBoolean`.
pub unsafe extern "C" fn fmi2GetBoolean<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { get_values(c, Call::GetBoolean, vr, nvr, value, M::get_boolean, to_fmi2_boolean) }
}

/// No model has String variables: any value reference is unknown.
fn no_strings(vrs: Result<&[Fmi2ValueReference], String>) -> FmiResult {
    match vrs?.first() {
        None => Ok(()),
        Some(r) => Err(FmiError::error(format!(
            "value reference {r} is not a String variable: this FMU has none"
        ))),
    }
}

/// # Safety
/// FMI 2.0 contract of `fmi2GetString`.
pub unsafe extern "C" fn fmi2GetString<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    // SAFETY: `vr` holds `nvr` references by the FMI contract.
    let vrs = unsafe { slice(vr, nvr, "vr") };
    let body = |_: &mut M, _: &Context| no_strings(vrs);
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_model(c, Call::GetString, || format!("nvr = {nvr}"), body) }
}

/// # Safety
/// FMI 2.0 contract of `fmi2SetReal`.
pub unsafe extern "C" fn fmi2SetReal<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { set_values(c, Call::SetReal, vr, nvr, value, M::set_float64, |v| v) }
}

/// # Safety
/// FMI 2.0 contract of `fmi2SetInteger`.
pub unsafe extern "C" fn fmi2SetInteger<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { set_values(c, Call::SetInteger, vr, nvr, value, M::set_int32, |v| v) }
}

/// # Safety
/// FMI 2.0 contract of `fmi2SetBoolean`.
pub unsafe extern "C" fn fmi2SetBoolean<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { set_values(c, Call::SetBoolean, vr, nvr, value, M::set_boolean, |v| v != FMI2_FALSE) }
}

/// # Safety
/// FMI 2.0 contract of `fmi2SetString`.
pub unsafe extern "C" fn fmi2SetString<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *const Fmi2String,
) -> Fmi2Status {
    // SAFETY: `vr` holds `nvr` references by the FMI contract.
    let vrs = unsafe { slice(vr, nvr, "vr") };
    let body = |_: &mut M, _: &Context| no_strings(vrs);
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_model(c, Call::SetString, || format!("nvr = {nvr}"), body) }
}

// ---------------------------------------------------------------- FMU states

crate::fmu_state::fmu_state_api! {
    super::fmu_state::STATE_TAG, "fmi2", "FMUstate", ModelState::is_of;
    Fmi2Component, Fmi2Status, Fmi2FmuState, Fmi2Byte;
    fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate, fmi2SerializedFMUstateSize,
    fmi2SerializeFMUstate, fmi2DeSerializeFMUstate => DeSerializeFmuState
}

// ---------------------------------------------------------------- derivatives

/// # Safety
/// `c` is NULL or a live instance; `unknowns` and `dv_unknown` hold
/// `n_unknowns` elements, `knowns` and `dv_known` hold `n_knowns`.
pub unsafe extern "C" fn fmi2GetDirectionalDerivative<M: Model>(
    c: Fmi2Component,
    unknowns: *const Fmi2ValueReference,
    n_unknowns: usize,
    knowns: *const Fmi2ValueReference,
    n_knowns: usize,
    dv_known: *const Fmi2Real,
    dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    let body = |m: &mut M, ctx: &Context| {
        // SAFETY: array sizes by the FMI contract.
        let (u, k, seed, out) = unsafe {
            (
                slice(unknowns, n_unknowns, "vUnknown_ref")?,
                slice(knowns, n_knowns, "vKnown_ref")?,
                slice(dv_known, n_knowns, "dvKnown")?,
                slice_mut(dv_unknown, n_unknowns, "dvUnknown")?,
            )
        };
        m.get_directional_derivative(ctx, u, k, seed, out)
    };
    let describe = || format!("nUnknown = {n_unknowns}, nKnown = {n_knowns}");
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_model(c, Call::GetDirectionalDerivative, describe, body) }
}

/// # Safety
/// `c` is NULL or a live instance; `vr`, `order` and `value` hold `nvr` elements.
pub unsafe extern "C" fn fmi2SetRealInputDerivatives<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const Fmi2Integer,
    value: *const Fmi2Real,
) -> Fmi2Status {
    let body = |m: &mut M, ctx: &Context| {
        // SAFETY: each array holds `nvr` elements by the FMI contract.
        let (vrs, orders, values) = unsafe {
            (slice(vr, nvr, "vr")?, slice(order, nvr, "order")?, slice(value, nvr, "value")?)
        };
        m.set_input_derivatives(ctx, vrs, orders, values)
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_model(c, Call::SetRealInputDerivatives, || format!("nvr = {nvr}"), body) }
}

/// # Safety
/// `c` is NULL or a live instance; `vr`, `order` and `value` hold `nvr` elements.
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const Fmi2Integer,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    let body = |m: &mut M, ctx: &Context| {
        // SAFETY: each array holds `nvr` elements by the FMI contract.
        let (vrs, orders, out) = unsafe {
            (slice(vr, nvr, "vr")?, slice(order, nvr, "order")?, slice_mut(value, nvr, "value")?)
        };
        m.get_output_derivatives(ctx, vrs, orders, out)
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_model(c, Call::GetRealOutputDerivatives, || format!("nvr = {nvr}"), body) }
}

// ---------------------------------------------------------------- Co-Simulation

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe extern "C" fn fmi2DoStep<M: Model>(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
) -> Fmi2Status {
    let (t, h) = (current_communication_point, communication_step_size);
    let describe = || format!("currentCommunicationPoint = {t}, communicationStepSize = {h}");
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_model(c, Call::DoStep, describe, |m: &mut M, ctx| step(m, ctx, t, h)) }
}

/// A step of the model; a Discard tells the master where the FMU stands (FMI 2.0.4 §4.2.3:
/// the master reads `fmi2LastSuccessfulTime` and `fmi2Terminated`).
fn step<M: Model>(m: &mut M, ctx: &Context, t: f64, h: f64) -> FmiResult {
    match m.do_step(ctx, t, h) {
        Ok(StepOutcome { .. }) => Ok(()),
        Err(mut e) if e.status == Status::Discard => {
            e.message = format!(
                "{}. Outputs hold the last successful time {} s (fmi2GetRealStatus \
                 fmi2LastSuccessfulTime){}",
                e.message,
                Num(m.last_successful_time()),
                if m.is_terminated() {
                    "; the simulation cannot go on (fmi2Terminated is true)"
                } else {
                    ""
                }
            );
            Err(e)
        }
        Err(e) => Err(e),
    }
}

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe extern "C" fn fmi2CancelStep<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is a live instance by the FMI contract (the table never allows the call).
    unsafe { plain(c, Call::CancelStep, |_: &mut M, _| Ok(())) }
}

/// Writes `value` through the non-null output pointer `out`.
///
/// # Safety
/// A non-null `out` is valid for writes.
unsafe fn write_out<T>(out: *mut T, value: T) -> FmiResult {
    if out.is_null() {
        return Err(FmiError::error("the output pointer is NULL"));
    }
    // SAFETY: non-null and writable by the caller's contract.
    unsafe { out.write(value) };
    Ok(())
}

fn status_unavailable(kind: Fmi2StatusKind, call: Call) -> FmiError {
    FmiError::discard(format!(
        "status kind {kind} is not available from {}: this FMU steps synchronously \
         (no fmi2Pending); available are fmi2LastSuccessfulTime (fmi2GetRealStatus) \
         and fmi2Terminated (fmi2GetBooleanStatus)",
        call.name()
    ))
}

/// A status query: `body` with the model, or the unavailable status kind.
///
/// # Safety
/// `c` is NULL or a live instance.
unsafe fn status_query<M: Model>(
    c: Fmi2Component,
    call: Call,
    kind: Fmi2StatusKind,
    body: impl FnOnce(&mut M) -> Option<FmiResult>,
) -> Fmi2Status {
    let run =
        |m: &mut M, _: &Context| body(m).unwrap_or_else(|| Err(status_unavailable(kind, call)));
    // SAFETY: forwarded contract.
    unsafe { with_model(c, call, || format!("kind = {kind}"), run) }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is NULL or writable.
pub unsafe extern "C" fn fmi2GetStatus<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    _value: *mut Fmi2Status,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { status_query(c, Call::GetStatus, kind, |_: &mut M| None) }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is NULL or writable.
pub unsafe extern "C" fn fmi2GetRealStatus<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    let body = |m: &mut M| {
        // SAFETY: `value` is NULL or writable by the FMI contract.
        (kind == FMI2_LAST_SUCCESSFUL_TIME)
            .then(|| unsafe { write_out(value, m.last_successful_time()) })
    };
    // SAFETY: forwarded FMI contract.
    unsafe { status_query(c, Call::GetRealStatus, kind, body) }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is NULL or writable.
pub unsafe extern "C" fn fmi2GetIntegerStatus<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { status_query(c, Call::GetIntegerStatus, kind, |_: &mut M| None) }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is NULL or writable.
pub unsafe extern "C" fn fmi2GetBooleanStatus<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    let body = |m: &mut M| {
        // SAFETY: `value` is NULL or writable by the FMI contract.
        (kind == FMI2_TERMINATED)
            .then(|| unsafe { write_out(value, m.is_terminated() as Fmi2Boolean) })
    };
    // SAFETY: forwarded FMI contract.
    unsafe { status_query(c, Call::GetBooleanStatus, kind, body) }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is NULL or writable.
pub unsafe extern "C" fn fmi2GetStringStatus<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { status_query(c, Call::GetStringStatus, kind, |_: &mut M| None) }
}

// ---------------------------------------------------------------- Model Exchange

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe extern "C" fn fmi2EnterEventMode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { plain(c, Call::EnterEventMode, M::enter_event_mode) }
}

/// # Safety
/// `c` is NULL or a live instance; `info` is NULL or writable.
pub unsafe extern "C" fn fmi2NewDiscreteStates<M: Model>(
    c: Fmi2Component,
    info: *mut EventInfo,
) -> Fmi2Status {
    let body = |m: &mut M, ctx: &Context| {
        if info.is_null() {
            return Err(FmiError::error("fmi2EventInfo pointer is NULL"));
        }
        let d = m.update_discrete_states(ctx)?;
        let event_info = EventInfo {
            new_discrete_states_needed: to_fmi2_boolean(d.discrete_states_need_update),
            terminate_simulation: to_fmi2_boolean(d.terminate_simulation),
            nominals_of_continuous_states_changed: to_fmi2_boolean(
                d.nominals_of_continuous_states_changed,
            ),
            values_of_continuous_states_changed: to_fmi2_boolean(
                d.values_of_continuous_states_changed,
            ),
            next_event_time_defined: to_fmi2_boolean(d.next_event_time.is_some()),
            next_event_time: d.next_event_time.unwrap_or(0.0),
        };
        // SAFETY: non-null and writable by the FMI contract.
        unsafe { write_out(info, event_info) }
    };
    // SAFETY: forwarded FMI contract.
    unsafe { plain(c, Call::NewDiscreteStates, body) }
}

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { plain(c, Call::EnterContinuousTimeMode, M::enter_continuous_time_mode) }
}

/// # Safety
/// `c` is NULL or a live instance; both output pointers NULL or writable.
pub unsafe extern "C" fn fmi2CompletedIntegratorStep<M: Model>(
    c: Fmi2Component,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Fmi2Status {
    let body = |m: &mut M, ctx: &Context| {
        if enter_event_mode.is_null() || terminate_simulation.is_null() {
            return Err(FmiError::error("enterEventMode or terminateSimulation is NULL"));
        }
        let (enter, terminate) = m.completed_integrator_step(ctx)?;
        // SAFETY: non-null and writable by the FMI contract.
        unsafe {
            write_out(enter_event_mode, to_fmi2_boolean(enter))?;
            write_out(terminate_simulation, to_fmi2_boolean(terminate))
        }
    };
    // SAFETY: forwarded FMI contract.
    unsafe { plain(c, Call::CompletedIntegratorStep, body) }
}

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe extern "C" fn fmi2SetTime<M: Model>(c: Fmi2Component, time: Fmi2Real) -> Fmi2Status {
    let body = |m: &mut M, ctx: &Context| m.set_time(ctx, time);
    // SAFETY: forwarded FMI contract.
    unsafe { with_model(c, Call::SetTime, || format!("time = {time}"), body) }
}

/// # Safety
/// `c` is NULL or a live instance; `x` NULL or `nx` readable values.
pub unsafe extern "C" fn fmi2SetContinuousStates<M: Model>(
    c: Fmi2Component,
    x: *const Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    let body = |m: &mut M, ctx: &Context| {
        // SAFETY: `x` holds `nx` values by the FMI contract.
        let x = unsafe { slice(x, nx, "x") }?;
        m.set_continuous_states(ctx, x)
    };
    // SAFETY: forwarded FMI contract.
    unsafe { with_model(c, Call::SetContinuousStates, || format!("nx = {nx}"), body) }
}

/// Runs an ME body that fills an array of `n` reals at `out`.
///
/// # Safety
/// `c` is NULL or a live instance; `out` is NULL or writable for `n` values.
unsafe fn fill<M: Model>(
    c: Fmi2Component,
    call: Call,
    out: *mut Fmi2Real,
    n: usize,
    body: impl FnOnce(&mut M, &Context, &mut [f64]) -> FmiResult,
) -> Fmi2Status {
    let run = |m: &mut M, ctx: &Context| {
        // SAFETY: `out` holds `n` writable values by the FMI contract.
        let out = unsafe { slice_mut(out, n, "the output array") }?;
        body(m, ctx, out)
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_model(c, call, || format!("n = {n}"), run) }
}

/// # Safety
/// `c` is NULL or a live instance; `derivatives` NULL or writable for `nx`.
pub unsafe extern "C" fn fmi2GetDerivatives<M: Model>(
    c: Fmi2Component,
    derivatives: *mut Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { fill(c, Call::GetDerivatives, derivatives, nx, M::get_continuous_state_derivatives) }
}

/// # Safety
/// `c` is NULL or a live instance; `indicators` NULL or writable for `ni`.
pub unsafe extern "C" fn fmi2GetEventIndicators<M: Model>(
    c: Fmi2Component,
    indicators: *mut Fmi2Real,
    ni: usize,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { fill(c, Call::GetEventIndicators, indicators, ni, M::get_event_indicators) }
}

/// # Safety
/// `c` is NULL or a live instance; `x` NULL or writable for `nx`.
pub unsafe extern "C" fn fmi2GetContinuousStates<M: Model>(
    c: Fmi2Component,
    x: *mut Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { fill(c, Call::GetContinuousStates, x, nx, M::get_continuous_states) }
}

/// # Safety
/// `c` is NULL or a live instance; `x_nominal` NULL or writable for `nx`.
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates<M: Model>(
    c: Fmi2Component,
    x_nominal: *mut Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    let call = Call::GetNominalsOfContinuousStates;
    // SAFETY: forwarded FMI contract.
    unsafe { fill(c, call, x_nominal, nx, M::get_nominals_of_continuous_states) }
}

crate::__fmi2_signatures! { crate::__fmi_api; () }
