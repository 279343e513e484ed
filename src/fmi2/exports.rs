//! The exported FMI 2.0 C functions.
//!
//! Each function converts its C arguments (checking every pointer), checks
//! the state machine, and calls the [`Instance`] inside `catch_unwind`, so no
//! panic crosses the C boundary. Failures are logged through the master's
//! logger with the function name, what was wrong and how to fix it.

use super::c_args::{slice, slice_mut, string_arg};
use super::fmu_state;
use super::instance::{FmiError, FmiResult, FmuState, Instance};
use super::logger::{Category, Logger};
use super::state_machine::{Call, Interface, ModelState};
use super::types::*;
use crate::model_description::{Kind, GUID};
use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Runs `body` on the instance behind `c` if `call` is allowed in its state.
/// `describe` formats the call's arguments for the `logCalls` category.
///
/// # Safety
/// `c` is null or a pointer returned by `fmi2Instantiate` and not yet freed,
/// not used concurrently by another thread.
pub(super) unsafe fn with_instance(
    c: Fmi2Component,
    call: Call,
    describe: impl FnOnce() -> String,
    body: impl FnOnce(&mut Instance) -> FmiResult<Status>,
) -> Fmi2Status {
    // SAFETY: by the contract of this function `c` is null or points to a live
    // `Instance` created by `fmi2Instantiate` that no one else accesses now.
    let Some(instance) = (unsafe { c.cast::<Instance>().as_mut() }) else {
        return Status::Error.code();
    };
    if instance.logger.is_enabled(Category::Calls) {
        let text = format!("{}({})", call.name(), describe());
        instance.logger.log(Status::Ok, Category::Calls, &text);
    }
    if let Err(message) = call.check(instance.interface, instance.state) {
        instance.logger.log(Status::Error, Category::StatusError, &message);
        return Status::Error.code();
    }
    match catch_unwind(AssertUnwindSafe(|| {
        #[cfg(feature = "fault-injection")]
        if !instance.fault_injected {
            instance.fault_injected = true;
            super::fault_injection::maybe_panic(instance.logger.instance_name(), call.name());
            instance.fault_injected = false;
        }
        body(instance)
    })) {
        Ok(Ok(status)) => status.code(),
        Ok(Err(FmiError { status, message })) => {
            let text = format!("{}: {message}", call.name());
            instance.logger.log(status, Category::of_status(status), &text);
            status.code()
        }
        Err(panic) => {
            instance.state = ModelState::Error;
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            let text = format!(
                "{}: internal error ({what}); the instance is in the error state, call \
                 fmi2Reset or fmi2FreeInstance. Please report this as a bug.",
                call.name()
            );
            instance.logger.log(Status::Error, Category::StatusError, &text);
            Status::Error.code()
        }
    }
}

/// Like [`with_instance`] for calls that succeed with `fmi2OK`.
pub(super) unsafe fn with_instance_ok(
    c: Fmi2Component,
    call: Call,
    describe: impl FnOnce() -> String,
    body: impl FnOnce(&mut Instance) -> FmiResult,
) -> Fmi2Status {
    // SAFETY: forwarded contract of `with_instance`.
    unsafe { with_instance(c, call, describe, |i| body(i).map(|()| Status::Ok)) }
}

// ---------------------------------------------------------------- common

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// Pointer arguments as in the FMI 2.0 standard: NUL-terminated strings or
/// NULL, `functions` NULL or a valid `fmi2CallbackFunctions`.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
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
        );
        let fail = |message: String| {
            logger.log(
                Status::Error,
                Category::StatusError,
                &format!("fmi2Instantiate: {message}"),
            );
            None
        };
        if name.as_deref().is_none_or(str::is_empty) {
            return fail("instanceName is NULL or empty; pass a non-empty name".into());
        }
        #[cfg(feature = "fault-injection")]
        super::fault_injection::maybe_panic(logger.instance_name(), "fmi2Instantiate");
        match guid.as_deref() {
            Some(g) if g == GUID => {}
            g => {
                // Abuse-test fix: the message showed Rust's `Some("...")` / `None`.
                let g = g.map_or("NULL".into(), |g| format!("\"{g}\""));
                return fail(format!(
                    "fmuGUID {g} does not match this binary's GUID \"{GUID}\": the \
                     modelDescription.xml and the binary come from different builds"
                ));
            }
        }
        let interface = match fmu_type {
            FMI2_CO_SIMULATION => Interface::CoSimulation,
            FMI2_MODEL_EXCHANGE => Interface::ModelExchange,
            other => {
                return fail(format!(
                    "fmuType = {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
                ))
            }
        };
        // The model reads no resource files, so an unusable location is only worth a warning.
        let resources = match crate::resource_uri::resource_dir(resources.as_deref()) {
            Ok(dir) => dir.map_or("none".into(), |dir| dir.display().to_string()),
            Err(e) => {
                let message = format!(
                    "fmi2Instantiate: fmuResourceLocation {e}; this FMU reads \
                                       no resources, so it goes on without them"
                );
                logger.log(Status::Warning, Category::StatusWarning, &message);
                "unusable".into()
            }
        };
        let instance = Instance::new(logger, interface);
        instance.logger.log(
            Status::Ok,
            Category::Events,
            &format!("instantiated ({}, resources {resources})", interface.name()),
        );
        Some(Box::new(instance))
    });
    match result {
        Ok(Some(instance)) => Box::into_raw(instance).cast(),
        Ok(None) => std::ptr::null_mut(),
        // Abuse-test fix: a panic returned NULL without a message, and masters
        // often crash on a NULL they were not told about. Log, then return NULL.
        Err(_) => {
            // SAFETY: as above, NULL or NUL-terminated by the FMI contract.
            let name = unsafe { string_arg(instance_name) }.unwrap_or_default();
            let env = functions.component_environment;
            Logger::new(functions.logger, env, &name, false).log(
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
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: `c` came from `Box::into_raw` in fmi2Instantiate and is freed once.
    let instance = unsafe { Box::from_raw(c.cast::<Instance>()) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(instance)));
}

/// # Safety
/// `c` as for every instance function; `categories` holds `n` C strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    let body = |i: &mut Instance| {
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
    unsafe { with_instance_ok(c, Call::SetDebugLogging, describe, body) }
}

/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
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
        with_instance_ok(c, Call::SetupExperiment, describe, |i| {
            i.setup_experiment(tol, start_time, stop)
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe {
        with_instance_ok(c, Call::EnterInitializationMode, String::new, |i| {
            i.enter_initialization_mode()
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe {
        with_instance_ok(c, Call::ExitInitializationMode, String::new, |i| {
            i.exit_initialization_mode()
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe {
        with_instance_ok(c, Call::Terminate, String::new, |i| {
            i.terminate();
            Ok(())
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe {
        with_instance_ok(c, Call::Reset, String::new, |i| {
            i.reset();
            Ok(())
        })
    }
}

// ---------------------------------------------------------------- values

/// Shared body of the `fmi2Get*` functions.
///
/// # Safety
/// `vr` holds `nvr` references and `value` room for `nvr` values (or NULL with nvr = 0).
unsafe fn get_values<T>(
    c: Fmi2Component,
    call: Call,
    kind: Kind,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    convert: impl Fn(f64) -> T,
) -> Fmi2Status {
    let body = |i: &mut Instance| {
        // SAFETY: array sizes by the FMI contract.
        let (vrs, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        let mut buffer = vec![0.0; nvr];
        let status = i.get(kind, vrs, &mut buffer);
        // A warning comes with values (`Instance::get`).
        if matches!(&status, Ok(_) | Err(FmiError { status: Status::Warning, .. })) {
            for (o, &v) in out.iter_mut().zip(&buffer) {
                *o = convert(v);
            }
        }
        status
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance(c, call, || format!("nvr = {nvr}"), body) }
}

/// Shared body of the `fmi2Set*` functions.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements (or are NULL with nvr = 0).
unsafe fn set_values<T: Copy + std::fmt::Debug>(
    c: Fmi2Component,
    call: Call,
    kind: Kind,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const T,
    convert: impl Fn(T) -> f64,
) -> Fmi2Status {
    // SAFETY: array sizes by the FMI contract.
    let arrays = unsafe { slice(vr, nvr, "vr").and_then(|v| Ok((v, slice(value, nvr, "value")?))) };
    let describe = || match &arrays {
        Ok((v, x)) => format!("vr = {v:?}, value = {x:?}"),
        Err(_) => format!("nvr = {nvr}"),
    };
    let body = |i: &mut Instance| {
        let (vrs, values) = arrays.clone()?;
        let values: Vec<f64> = values.iter().map(|&v| convert(v)).collect();
        i.set(kind, vrs, &values)
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, call, describe, body) }
}

/// # Safety
/// FMI 2.0 contract of `fmi2GetReal`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { get_values(c, Call::GetReal, Kind::Real, vr, nvr, value, |v| v) }
}

/// # Safety
/// FMI 2.0 contract of `fmi2GetInteger`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { get_values(c, Call::GetInteger, Kind::Integer, vr, nvr, value, |v| v as Fmi2Integer) }
}

/// # Safety
/// FMI 2.0 contract of `fmi2GetBoolean`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe {
        get_values(c, Call::GetBoolean, Kind::Boolean, vr, nvr, value, |v| {
            if v != 0.0 {
                FMI2_TRUE
            } else {
                FMI2_FALSE
            }
        })
    }
}

/// # Safety
/// FMI 2.0 contract of `fmi2GetString`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    // SAFETY: `vr` holds `nvr` references by the FMI contract.
    let vrs = unsafe { slice(vr, nvr, "vr") };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::GetString, || format!("nvr = {nvr}"), |_| no_strings(vrs)) }
}

/// # Safety
/// FMI 2.0 contract of `fmi2SetReal`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { set_values(c, Call::SetReal, Kind::Real, vr, nvr, value, |v| v) }
}

/// # Safety
/// FMI 2.0 contract of `fmi2SetInteger`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { set_values(c, Call::SetInteger, Kind::Integer, vr, nvr, value, f64::from) }
}

/// # Safety
/// FMI 2.0 contract of `fmi2SetBoolean`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe {
        set_values(c, Call::SetBoolean, Kind::Boolean, vr, nvr, value, |v| {
            if v != FMI2_FALSE {
                1.0
            } else {
                0.0
            }
        })
    }
}

/// # Safety
/// FMI 2.0 contract of `fmi2SetString`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *const Fmi2String,
) -> Fmi2Status {
    // SAFETY: `vr` holds `nvr` references by the FMI contract.
    let vrs = unsafe { slice(vr, nvr, "vr") };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::SetString, || format!("nvr = {nvr}"), |_| no_strings(vrs)) }
}

/// This FMU has no String variables: any value reference is unknown.
/// Abuse-test fix: a NULL `vr` with `nvr > 0` returned fmi2OK; it is an error
/// as for the other types.
fn no_strings(vrs: Result<&[Fmi2ValueReference], String>) -> FmiResult {
    match vrs?.first() {
        None => Ok(()),
        Some(r) => Err(FmiError::error(format!(
            "value reference {r} is not a String variable: this FMU has none"
        ))),
    }
}

// ---------------------------------------------------------------- unsupported capabilities

/// What an `fmi2FMUstate` points to: a tag that identifies states of this
/// FMU, and the state.
struct StateBox {
    tag: u64,
    state: FmuState,
}

/// "FPSTATE1": marks a live [`StateBox`]; cleared when it is freed.
const STATE_TAG: u64 = 0x4650_5354_4154_4531;

/// The state behind an `fmi2FMUstate` the FMU handed out.
///
/// # Safety
/// `ptr` is NULL or a pointer returned by this FMU's `fmi2GetFMUstate` or
/// `fmi2DeSerializeFMUstate` and not freed.
unsafe fn state_box<'a>(ptr: Fmi2FmuState) -> FmiResult<&'a mut StateBox> {
    // SAFETY: NULL or a live StateBox by the contract of this function.
    let b = unsafe { ptr.cast::<StateBox>().as_mut() }
        .ok_or_else(|| FmiError::error("FMUstate is NULL"))?;
    if b.tag != STATE_TAG {
        return Err(FmiError::error(
            "FMUstate is not a state of this FMU (freed, or from another FMU)",
        ));
    }
    Ok(b)
}

/// Stores `state` at `*out`: into the state already there, or a new one.
///
/// # Safety
/// `out` is NULL or writable; `*out` is NULL or a live state of this FMU.
unsafe fn store_state(out: *mut Fmi2FmuState, state: FmuState) -> FmiResult {
    if out.is_null() {
        return Err(FmiError::error("the FMUstate output pointer is NULL"));
    }
    // SAFETY: `out` is non-null and writable by the contract.
    let existing = unsafe { *out };
    if existing.is_null() {
        let b = Box::new(StateBox { tag: STATE_TAG, state });
        // SAFETY: as above.
        unsafe { *out = Box::into_raw(b).cast() };
    } else {
        // SAFETY: `*out` is a live state of this FMU by the contract.
        unsafe { state_box(existing) }?.state = state;
    }
    Ok(())
}

/// # Safety
/// `c` is NULL or a live instance; `state` is NULL or writable, `*state`
/// NULL or a state of this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: pointer contract of this function.
    let body = |i: &mut Instance| unsafe { store_state(state, i.fmu_state()) };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::GetFmuState, String::new, body) }
}

/// # Safety
/// `c` is NULL or a live instance; `state` NULL or a state of this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    let body = |i: &mut Instance| {
        // SAFETY: `state` is NULL or a live state of this FMU.
        let b = unsafe { state_box(state) }?;
        i.set_fmu_state(&b.state)
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::SetFmuState, String::new, body) }
}

/// # Safety
/// `c` is NULL or a live instance; `state` is NULL or writable, `*state`
/// NULL or a state of this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    let body = |_: &mut Instance| {
        if state.is_null() {
            return Err(FmiError::error("the FMUstate pointer is NULL"));
        }
        // SAFETY: non-null and writable by the contract.
        let ptr = unsafe { *state };
        if ptr.is_null() {
            return Ok(()); // nothing to free, as the standard says
        }
        // SAFETY: a live state of this FMU by the contract.
        let b = unsafe { state_box(ptr) }?;
        b.tag = 0;
        // SAFETY: created by Box::into_raw in store_state, freed once (tag cleared).
        drop(unsafe { Box::from_raw(ptr.cast::<StateBox>()) });
        // SAFETY: as above.
        unsafe { *state = std::ptr::null_mut() };
        Ok(())
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::FreeFmuState, String::new, body) }
}

/// # Safety
/// `c` is NULL or a live instance; `state` a state of this FMU; `size` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    let body = |_: &mut Instance| {
        // SAFETY: `state` is NULL or a live state of this FMU.
        let len = fmu_state::serialize(&unsafe { state_box(state) }?.state).len();
        // SAFETY: `size` is NULL or writable.
        unsafe { write_out(size, len) }
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::SerializedFmuStateSize, String::new, body) }
}

/// # Safety
/// `c` is NULL or a live instance; `state` a state of this FMU; `bytes`
/// NULL or writable for `size` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    let body = |_: &mut Instance| {
        // SAFETY: `state` is NULL or a live state of this FMU.
        let data = fmu_state::serialize(&unsafe { state_box(state) }?.state);
        if size < data.len() {
            return Err(FmiError::error(format!(
                "size = {size} bytes, the state needs {} (fmi2SerializedFMUstateSize)",
                data.len()
            )));
        }
        // SAFETY: `bytes` is NULL or writable for `size` bytes.
        let out = unsafe { slice_mut(bytes.cast::<u8>(), data.len(), "serializedState") }?;
        out.copy_from_slice(&data);
        Ok(())
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::SerializeFmuState, String::new, body) }
}

/// # Safety
/// `c` is NULL or a live instance; `bytes` NULL or `size` readable bytes;
/// `state` NULL or writable, `*state` NULL or a state of this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    let body = |_: &mut Instance| {
        // SAFETY: `bytes` is NULL or `size` readable bytes.
        let data = unsafe { slice(bytes.cast::<u8>(), size, "serializedState") }?;
        let restored = fmu_state::deserialize(data)
            .map_err(|e| FmiError::error(format!("the serialized state is refused: {e}")))?;
        // SAFETY: pointer contract of this function.
        unsafe { store_state(state, restored) }
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::DeSerializeFmuState, String::new, body) }
}

/// # Safety
/// `c` is NULL or a live instance; `unknowns` and `dv_unknown` hold
/// `n_unknowns` elements, `knowns` and `dv_known` hold `n_knowns`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    unknowns: *const Fmi2ValueReference,
    n_unknowns: usize,
    knowns: *const Fmi2ValueReference,
    n_knowns: usize,
    dv_known: *const Fmi2Real,
    dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    let body = |i: &mut Instance| {
        // SAFETY: array sizes by the FMI contract.
        let (u, k, seed, out) = unsafe {
            (
                slice(unknowns, n_unknowns, "vUnknown_ref")?,
                slice(knowns, n_knowns, "vKnown_ref")?,
                slice(dv_known, n_knowns, "dvKnown")?,
                slice_mut(dv_unknown, n_unknowns, "dvUnknown")?,
            )
        };
        i.directional_derivative(u, k, seed, out)
    };
    let describe = || format!("nUnknown = {n_unknowns}, nKnown = {n_knowns}");
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::GetDirectionalDerivative, describe, body) }
}

/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const Fmi2Integer,
    value: *const Fmi2Real,
) -> Fmi2Status {
    let body = |i: &mut Instance| {
        // SAFETY: each array holds `nvr` elements by the FMI contract.
        let (vrs, orders, values) = unsafe {
            (slice(vr, nvr, "vr")?, slice(order, nvr, "order")?, slice(value, nvr, "value")?)
        };
        i.set_input_derivatives(vrs, orders, values)
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::SetRealInputDerivatives, || format!("nvr = {nvr}"), body) }
}

/// # Safety
/// `c` is NULL or a live instance; `vr`, `order` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const Fmi2Integer,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    let body = |i: &mut Instance| {
        // SAFETY: each array holds `nvr` elements by the FMI contract.
        let (vrs, orders, out) = unsafe {
            (slice(vr, nvr, "vr")?, slice(order, nvr, "order")?, slice_mut(value, nvr, "value")?)
        };
        i.output_derivatives(vrs, orders, out)
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::GetRealOutputDerivatives, || format!("nvr = {nvr}"), body) }
}

// ---------------------------------------------------------------- co-simulation

/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
) -> Fmi2Status {
    let describe = || {
        format!("currentCommunicationPoint = {current_communication_point}, communicationStepSize = {communication_step_size}")
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe {
        with_instance(c, Call::DoStep, describe, |i| {
            i.do_step(current_communication_point, communication_step_size)
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::CancelStep, String::new, |_| Ok(())) }
}

/// Writes `value` through the non-null output pointer `out`.
///
/// # Safety
/// A non-null `out` is valid for writes.
pub(super) unsafe fn write_out<T>(out: *mut T, value: T) -> FmiResult {
    if out.is_null() {
        return Err(FmiError::error("the output pointer is NULL"));
    }
    // SAFETY: non-null and writable by the caller's contract.
    unsafe { out.write(value) };
    Ok(())
}

fn status_unavailable(kind: Fmi2StatusKind, call: Call) -> FmiError {
    FmiError {
        status: Status::Discard,
        message: format!(
            "status kind {kind} is not available from {}: this FMU steps synchronously \
             (no fmi2Pending); available are fmi2LastSuccessfulTime (fmi2GetRealStatus) \
             and fmi2Terminated (fmi2GetBooleanStatus)",
            call.name()
        ),
    }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    _value: *mut Fmi2Status,
) -> Fmi2Status {
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe {
        with_instance_ok(
            c,
            Call::GetStatus,
            || format!("kind = {kind}"),
            |_| Err(status_unavailable(kind, Call::GetStatus)),
        )
    }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    let body = |i: &mut Instance| match kind {
        // SAFETY: `value` is NULL or writable by the FMI contract.
        FMI2_LAST_SUCCESSFUL_TIME => unsafe { write_out(value, i.last_successful_time()) },
        _ => Err(status_unavailable(kind, Call::GetRealStatus)),
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::GetRealStatus, || format!("kind = {kind}"), body) }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe {
        with_instance_ok(
            c,
            Call::GetIntegerStatus,
            || format!("kind = {kind}"),
            |_| Err(status_unavailable(kind, Call::GetIntegerStatus)),
        )
    }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    let body = |i: &mut Instance| match kind {
        // SAFETY: `value` is NULL or writable by the FMI contract.
        FMI2_TERMINATED => unsafe { write_out(value, i.is_terminated() as Fmi2Boolean) },
        _ => Err(status_unavailable(kind, Call::GetBooleanStatus)),
    };
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe { with_instance_ok(c, Call::GetBooleanStatus, || format!("kind = {kind}"), body) }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    // SAFETY: `c` is a live instance by the FMI contract.
    unsafe {
        with_instance_ok(
            c,
            Call::GetStringStatus,
            || format!("kind = {kind}"),
            |_| Err(status_unavailable(kind, Call::GetStringStatus)),
        )
    }
}
