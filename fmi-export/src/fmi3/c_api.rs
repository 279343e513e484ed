//! The FMI 3.0 C functions, generic over the model: [`crate::export_fmi3!`] exports each as
//! the `#[no_mangle]` function of the same name for one model, and tests call them per model
//! (`c_api::fmi3DoStep::<M>`, or through [`Api`]) without linking two sets of exports.
//!
//! Each function converts its C arguments (checking every pointer and count) and runs the
//! model through the gateway ([`super::instance::with_instance`]), which checks the instance
//! and the state machine and catches panics. Failures are logged with the function's name,
//! what was wrong and how to fix it.
#![allow(non_snake_case)]
// The signatures are those of fmi3Functions.h (and their shared bodies take them on).
#![allow(clippy::too_many_arguments)]

use super::instance::{with_instance, with_model, Instance, LAYOUT};
use super::logger::Logger;
use super::state_machine::{Call, Interface, ModelState, VarType};
use super::types::*;
use crate::c_args::{array, array_mut, c_string, string_arg};
use crate::model::{state_format, Context, Model, Phase, VariableInfo};
use crate::model_description::{Num, Variability};
use crate::status::{FmiError, FmiResult};
use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

// ---------------------------------------------------------------- instantiation

pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// What the three `fmi3Instantiate*` share: the arguments every one has.
struct Instantiation {
    function: &'static str,
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    resource_path: Fmi3String,
    logging_on: bool,
    environment: Fmi3InstanceEnvironment,
    log_message: LogMessageCallback,
}

/// Creates an instance for `interface` (`None`: refused with the message of `refuse`), after
/// the checks common to all interfaces; `extra` refuses arguments of one interface.
///
/// # Safety
/// String arguments NULL or NUL-terminated.
unsafe fn instantiate<M: Model>(
    args: Instantiation,
    interface: Result<Interface, String>,
    early_return_allowed: bool,
    extra: impl FnOnce() -> Result<(), String>,
) -> Fmi3Instance {
    let function = args.function;
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: string arguments are NULL or NUL-terminated by the FMI contract.
        let (name, token, resources) = unsafe {
            (
                string_arg(args.instance_name),
                string_arg(args.instantiation_token),
                string_arg(args.resource_path),
            )
        };
        let logger = Logger::new(
            args.log_message,
            args.environment,
            name.as_deref().unwrap_or(""),
            args.logging_on,
            M::LOG_CATEGORIES,
        );
        let fail = |message: String| {
            logger.status(Status::Error, &format!("{function}: {message}"));
            None
        };
        if name.as_deref().is_none_or(|n| n.trim().is_empty()) {
            return fail("instanceName is NULL or blank; pass a non-empty name".into());
        }
        #[cfg(feature = "fault-injection")]
        crate::fault_injection::maybe_panic(logger.instance_name(), function);
        let expected = M::description(LAYOUT).token;
        if token.as_deref() != Some(expected) {
            let t = token.map_or("NULL".into(), |t| format!("\"{t}\""));
            return fail(format!(
                "instantiationToken {t} does not match this binary's \"{}\": the \
                 modelDescription.xml and the binary come from different builds",
                expected
            ));
        }
        let interface = match interface {
            Ok(interface) => interface,
            Err(message) => return fail(message),
        };
        if let Err(message) = extra() {
            return fail(message);
        }
        // Only reported: neither FMU of this project reads resource files, and ships no resources
        // folder, so a master's path to it (fmpy passes `<unzipdir>/resources/`) need not exist.
        let resources = match resources {
            None => "none".to_string(),
            Some(path) if std::path::Path::new(&path).is_dir() => path,
            Some(path) => format!("{path} (not a directory; this FMU reads no resource files)"),
        };
        let instance = Instance::<M>::new(logger, interface, early_return_allowed);
        instance
            .logger
            .event(&format!("instantiated ({}, resources {resources})", interface.name()));
        Some(instance.into_raw())
    }));
    match result {
        Ok(Some(instance)) => instance,
        Ok(None) => std::ptr::null_mut(),
        Err(_) => {
            // SAFETY: as above.
            let name = unsafe { string_arg(args.instance_name) }.unwrap_or_default();
            let logger = Logger::new(
                args.log_message,
                args.environment,
                &name,
                args.logging_on,
                M::LOG_CATEGORIES,
            );
            let message = format!(
                "{function}: internal error; no instance was created. Please report this as a bug."
            );
            logger.status(Status::Error, &message);
            std::ptr::null_mut()
        }
    }
}

/// # Safety
/// Pointer arguments as in the FMI 3.0 standard.
pub unsafe extern "C" fn fmi3InstantiateModelExchange<M: Model>(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: LogMessageCallback,
) -> Fmi3Instance {
    let args = Instantiation {
        function: "fmi3InstantiateModelExchange",
        instance_name,
        instantiation_token,
        resource_path,
        logging_on,
        environment: instance_environment,
        log_message,
    };
    let interface = if M::CAPABILITIES.model_exchange {
        Ok(Interface::ModelExchange)
    } else {
        Err("this FMU does not provide Model Exchange (no <ModelExchange> element)".into())
    };
    // SAFETY: forwarded FMI contract.
    unsafe { instantiate::<M>(args, interface, false, || Ok(())) }
}

/// # Safety
/// Pointer arguments as in the FMI 3.0 standard; `required_intermediate_variables` holds
/// `n_required_intermediate_variables` references.
pub unsafe extern "C" fn fmi3InstantiateCoSimulation<M: Model>(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    early_return_allowed: Fmi3Boolean,
    _required_intermediate_variables: *const Fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: LogMessageCallback,
    _intermediate_update: IntermediateUpdateCallback,
) -> Fmi3Instance {
    let args = Instantiation {
        function: "fmi3InstantiateCoSimulation",
        instance_name,
        instantiation_token,
        resource_path,
        logging_on,
        environment: instance_environment,
        log_message,
    };
    let interface = if M::CAPABILITIES.co_simulation {
        Ok(Interface::CoSimulation)
    } else {
        Err("this FMU does not provide Co-Simulation (no <CoSimulation> element)".into())
    };
    // §2.3.1: eventModeUsed may be true only with hasEventMode = true, "otherwise the FMU must
    // raise an error". Intermediate variables must have intermediateUpdate = "true", which no
    // variable has here (providesIntermediateUpdate = false), so a non-empty set is refused;
    // the intermediateUpdate callback itself may be given and is never called. earlyReturnAllowed
    // is kept: the model may return early only with it.
    let extra = || {
        if event_mode_used {
            return Err("eventModeUsed = fmi3True, but this FMU has no Event Mode in \
                        Co-Simulation (hasEventMode = false); instantiate with eventModeUsed = \
                        fmi3False"
                .to_string());
        }
        if n_required_intermediate_variables > 0 {
            return Err(format!(
                "nRequiredIntermediateVariables = {n_required_intermediate_variables}, but no \
                 variable of this FMU has intermediateUpdate = \"true\" \
                 (providesIntermediateUpdate = false); pass none"
            ));
        }
        Ok(())
    };
    // SAFETY: forwarded FMI contract.
    unsafe { instantiate::<M>(args, interface, early_return_allowed, extra) }
}

/// Scheduled Execution is not provided: NULL, with the reason logged.
///
/// # Safety
/// Pointer arguments as in the FMI 3.0 standard.
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution<M: Model>(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: LogMessageCallback,
    _clock_update: ClockUpdateCallback,
    _lock_preemption: PreemptionCallback,
    _unlock_preemption: PreemptionCallback,
) -> Fmi3Instance {
    let args = Instantiation {
        function: "fmi3InstantiateScheduledExecution",
        instance_name,
        instantiation_token,
        resource_path,
        logging_on,
        environment: instance_environment,
        log_message,
    };
    let refused = Err("this FMU does not provide Scheduled Execution (no \
                       <ScheduledExecution> element)"
        .to_string());
    // SAFETY: forwarded FMI contract.
    unsafe { instantiate::<M>(args, refused, false, || Ok(())) }
}

/// # Safety
/// `instance` is NULL or an instance from `fmi3Instantiate*`, not used afterwards.
pub unsafe extern "C" fn fmi3FreeInstance<M: Model>(instance: Fmi3Instance) {
    // SAFETY: forwarded contract.
    unsafe { Instance::<M>::free(instance) }
}

// ---------------------------------------------------------------- common

/// # Safety
/// `instance` as for every instance function; `categories` holds `n_categories` C strings.
pub unsafe extern "C" fn fmi3SetDebugLogging<M: Model>(
    instance: Fmi3Instance,
    logging_on: Fmi3Boolean,
    n_categories: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    let body = |i: &mut Instance<M>| {
        // SAFETY: `categories` holds `n_categories` pointers by the FMI contract.
        let raw = unsafe { array(categories, n_categories, "categories", "nCategories") }?;
        // SAFETY: each entry is NULL or NUL-terminated.
        let names: Vec<String> =
            raw.iter().map(|&s| unsafe { string_arg(s) }.unwrap_or_default()).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        i.logger.set_debug_logging(logging_on, &names).map_err(FmiError::error)
    };
    let describe = || format!("loggingOn = {logging_on}, nCategories = {n_categories}");
    // SAFETY: `instance` is a live instance by the FMI contract.
    unsafe { with_instance(instance, Call::SetDebugLogging, describe, body) }
}

/// A call without arguments: `body` on the model.
///
/// # Safety
/// `instance` is NULL or a live instance.
unsafe fn plain<M: Model>(
    instance: Fmi3Instance,
    call: Call,
    body: impl FnOnce(&mut M, &Context) -> FmiResult,
) -> Fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { with_model(instance, call, String::new, body) }
}

/// The checks of `fmi3EnterInitializationMode`'s arguments.
fn experiment(tolerance: Option<f64>, start: f64, stop: Option<f64>) -> FmiResult {
    if let Some(tol) = tolerance.filter(|t| !(t.is_finite() && *t > 0.0)) {
        return Err(FmiError::error(format!("tolerance = {tol}: must be finite and > 0")));
    }
    if !start.is_finite() {
        return Err(FmiError::error(format!("startTime = {start}: must be finite")));
    }
    match stop {
        Some(stop) if !stop.is_finite() || stop < start => Err(FmiError::error(format!(
            "stopTime = {stop}: must be finite and not before startTime = {start}"
        ))),
        _ => Ok(()),
    }
}

/// # Safety
/// `instance` is NULL or a live instance.
pub unsafe extern "C" fn fmi3EnterInitializationMode<M: Model>(
    instance: Fmi3Instance,
    tolerance_defined: Fmi3Boolean,
    tolerance: Fmi3Float64,
    start_time: Fmi3Float64,
    stop_time_defined: Fmi3Boolean,
    stop_time: Fmi3Float64,
) -> Fmi3Status {
    let tol = tolerance_defined.then_some(tolerance);
    let stop = stop_time_defined.then_some(stop_time);
    let describe = || format!("tolerance = {tol:?}, startTime = {start_time}, stopTime = {stop:?}");
    let body = |m: &mut M, ctx: &Context| {
        experiment(tol, start_time, stop)?;
        m.setup_experiment(ctx, tol, start_time, stop)?;
        m.enter_initialization_mode(ctx)
    };
    // SAFETY: `instance` is a live instance by the FMI contract.
    unsafe { with_model(instance, Call::EnterInitializationMode, describe, body) }
}

/// # Safety
/// `instance` is NULL or a live instance.
pub unsafe extern "C" fn fmi3ExitInitializationMode<M: Model>(
    instance: Fmi3Instance,
) -> Fmi3Status {
    // SAFETY: forwarded FMI contract.
    unsafe { plain(instance, Call::ExitInitializationMode, M::exit_initialization_mode) }
}

/// # Safety
/// `instance` is NULL or a live instance.
pub unsafe extern "C" fn fmi3EnterEventMode<M: Model>(instance: Fmi3Instance) -> Fmi3Status {
    // SAFETY: forwarded FMI contract.
    unsafe { plain(instance, Call::EnterEventMode, M::enter_event_mode) }
}

/// # Safety
/// `instance` is NULL or a live instance.
pub unsafe extern "C" fn fmi3Terminate<M: Model>(instance: Fmi3Instance) -> Fmi3Status {
    // SAFETY: forwarded FMI contract.
    unsafe { plain(instance, Call::Terminate, M::terminate) }
}

/// # Safety
/// `instance` is NULL or a live instance.
pub unsafe extern "C" fn fmi3Reset<M: Model>(instance: Fmi3Instance) -> Fmi3Status {
    let body = |i: &mut Instance<M>| {
        let (model, ctx) = i.parts();
        model.reset(&ctx);
        i.first_step_size = None;
        Ok(())
    };
    // SAFETY: forwarded FMI contract.
    unsafe { with_instance(instance, Call::Reset, String::new, body) }
}

/// # Safety
/// `instance` is NULL or a live instance.
pub unsafe extern "C" fn fmi3EnterConfigurationMode<M: Model>(
    instance: Fmi3Instance,
) -> Fmi3Status {
    let body = |m: &mut M, ctx: &Context| {
        let c = M::CAPABILITIES;
        if ctx.phase == Phase::Instantiated && !c.has_structural_parameters {
            return Err(FmiError::error(
                "this FMU has no structural parameters, so Configuration Mode must not be \
                 entered (FMI 3.0 section 2.3.6)",
            ));
        }
        if ctx.phase != Phase::Instantiated && !c.has_structural_parameters {
            return Err(FmiError::error(
                "this FMU has no structural parameters, so Reconfiguration Mode must not be \
                 entered (FMI 3.0 section 2.3.7)",
            ));
        }
        if ctx.phase != Phase::Instantiated && !c.has_tunable_structural_parameters {
            return Err(FmiError::error(
                "this FMU has no tunable structural parameters, so Reconfiguration Mode must \
                 not be entered (FMI 3.0 section 2.3.7); set structural parameters in \
                 Configuration Mode, before initialization",
            ));
        }
        m.enter_configuration_mode(ctx)
    };
    // SAFETY: forwarded FMI contract.
    unsafe { plain(instance, Call::EnterConfigurationMode, body) }
}

/// # Safety
/// `instance` is NULL or a live instance.
pub unsafe extern "C" fn fmi3ExitConfigurationMode<M: Model>(instance: Fmi3Instance) -> Fmi3Status {
    // SAFETY: forwarded FMI contract.
    unsafe { plain(instance, Call::ExitConfigurationMode, M::exit_configuration_mode) }
}

// ---------------------------------------------------------------- value checks

/// The sizes of the variables `vrs` of type `ty`, or `None` when the model does not know one
/// of them (the model's method then reports it).
fn infos<M: Model>(m: &M, ty: VarType, vrs: &[u32]) -> Option<Vec<VariableInfo>> {
    vrs.iter().map(|&vr| m.variable_info(ty, vr)).collect()
}

/// `Err` unless `infos` hold `n` values together (FMI 3.0 §2.2.6.1: nValues is the total
/// number of values of the serialized arrays); `what` names the count argument.
fn check_count(infos: &[VariableInfo], vrs: &[u32], n: usize, what: &str) -> FmiResult {
    let total: usize = infos.iter().map(|i| i.count).sum();
    if total == n {
        return Ok(());
    }
    Err(FmiError::error(format!(
        "{what} = {n} but the value references {vrs:?} hold {total} values (arrays count \
         every element)"
    )))
}

/// `Err` for a value reference that may not be set in `state` because of what it is: only
/// structural parameters in Configuration Mode (§2.3.6), only tunable ones in Reconfiguration
/// Mode (§2.3.7), and structural parameters in no other state.
fn check_settable(phase: Phase, infos: &[VariableInfo], vrs: &[u32]) -> FmiResult {
    for (info, vr) in infos.iter().zip(vrs) {
        let refusal = match (phase, info.structural_parameter) {
            (Phase::Configuration, None) => Some(
                "is not a structural parameter: only structural parameters can be set in \
                 Configuration Mode (FMI 3.0 section 2.3.6); set it after \
                 fmi3ExitConfigurationMode",
            ),
            (Phase::Configuration, Some(_)) => None,
            (Phase::Reconfiguration, Some(Variability::Tunable)) => None,
            (Phase::Reconfiguration, _) => Some(
                "is not a tunable structural parameter: only those can be set in \
                 Reconfiguration Mode (FMI 3.0 section 2.3.7)",
            ),
            (_, Some(_)) => Some(
                "is a structural parameter: it can be set only in Configuration Mode \
                 (fmi3EnterConfigurationMode in Instantiated, FMI 3.0 section 2.3.6) or, if \
                 tunable, in Reconfiguration Mode",
            ),
            (_, None) => None,
        };
        if let Some(refusal) = refusal {
            return Err(FmiError::error(format!("value reference {vr} {refusal}")));
        }
    }
    Ok(())
}

/// Shared body of the `fmi3Get*` functions: the model fills a buffer of `U` (`n_values`
/// values), copied to the master's array with `convert` on success or a warning.
///
/// # Safety
/// `vr` holds `nvr` references, `values` room for `n_values` values (or NULL with 0).
unsafe fn get_values<M: Model, U: Clone + Default, T>(
    instance: Fmi3Instance,
    ty: VarType,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    get: impl FnOnce(&mut M, &Context, &[u32], &mut [U]) -> FmiResult,
    convert: impl FnOnce(&mut Instance<M>, Vec<U>, &mut [T]),
) -> Fmi3Status {
    let body = |i: &mut Instance<M>| {
        // SAFETY: array sizes by the FMI contract.
        let (vrs, out) = unsafe {
            (
                array(vr, nvr, "valueReferences", "nValueReferences")?,
                array_mut(values, n_values, "values", "nValues")?,
            )
        };
        if let Some(infos) = infos(&i.model, ty, vrs) {
            check_count(&infos, vrs, n_values, "nValues")?;
        }
        let mut buffer = vec![U::default(); n_values];
        let (model, ctx) = i.parts();
        let result = get(model, &ctx, vrs, &mut buffer);
        if matches!(&result, Ok(()) | Err(FmiError { status: Status::Warning, .. })) {
            convert(i, buffer, out);
        }
        result
    };
    let describe = || format!("nValueReferences = {nvr}, nValues = {n_values}");
    // SAFETY: `instance` is a live instance by the FMI contract.
    unsafe { with_instance(instance, Call::Get(ty), describe, body) }
}

/// Shared body of the `fmi3Set*` functions; `convert` turns the C values into the model's.
///
/// # Safety
/// `vr` holds `nvr` references and `values` `n_values` values (or NULL with 0).
unsafe fn set_values<M: Model, T: Copy + std::fmt::Debug, U>(
    instance: Fmi3Instance,
    ty: VarType,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    set: impl FnOnce(&mut M, &Context, &[u32], &[U]) -> FmiResult,
    convert: impl Fn(T) -> Result<U, String>,
) -> Fmi3Status {
    // SAFETY: array sizes by the FMI contract.
    let arrays = unsafe {
        array(vr, nvr, "valueReferences", "nValueReferences")
            .and_then(|v| Ok((v, array(values, n_values, "values", "nValues")?)))
    };
    let describe = || match &arrays {
        Ok((v, x)) => format!("valueReferences = {v:?}, values = {x:?}"),
        Err(_) => format!("nValueReferences = {nvr}, nValues = {n_values}"),
    };
    let body = |m: &mut M, ctx: &Context| {
        let (vrs, values) = arrays.clone()?;
        if let Some(infos) = infos(m, ty, vrs) {
            check_count(&infos, vrs, n_values, "nValues")?;
            check_settable(ctx.phase, &infos, vrs)?;
        }
        let values = values.iter().map(|&v| convert(v)).collect::<Result<Vec<U>, _>>()?;
        set(m, ctx, vrs, &values)
    };
    // SAFETY: `instance` is a live instance by the FMI contract.
    unsafe { with_model(instance, Call::Set(ty), describe, body) }
}

/// Declares `fmi3Get<Type>` and `fmi3Set<Type>` of the numeric types (values as they are).
macro_rules! numeric_access {
    ($($get:ident, $set:ident, $t:ty, $ty:ident, $mget:ident, $mset:ident;)*) => {
        $(
            /// # Safety
            /// FMI 3.0 contract of the function.
            pub unsafe extern "C" fn $get<M: Model>(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut $t,
                n_values: usize,
            ) -> Fmi3Status {
                let copy = |_: &mut Instance<M>, b: Vec<$t>, out: &mut [$t]| out.copy_from_slice(&b);
                // SAFETY: forwarded FMI contract.
                unsafe {
                    get_values(instance, VarType::$ty, value_references, n_value_references,
                               values, n_values, M::$mget, copy)
                }
            }

            /// # Safety
            /// FMI 3.0 contract of the function.
            pub unsafe extern "C" fn $set<M: Model>(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const $t,
                n_values: usize,
            ) -> Fmi3Status {
                // SAFETY: forwarded FMI contract.
                unsafe {
                    set_values(instance, VarType::$ty, value_references, n_value_references,
                               values, n_values, M::$mset, Ok)
                }
            }
        )*
    };
}

numeric_access! {
    fmi3GetFloat32, fmi3SetFloat32, f32, Float32, get_float32, set_float32;
    fmi3GetFloat64, fmi3SetFloat64, f64, Float64, get_float64, set_float64;
    fmi3GetInt8, fmi3SetInt8, i8, Int8, get_int8, set_int8;
    fmi3GetUInt8, fmi3SetUInt8, u8, UInt8, get_uint8, set_uint8;
    fmi3GetInt16, fmi3SetInt16, i16, Int16, get_int16, set_int16;
    fmi3GetUInt16, fmi3SetUInt16, u16, UInt16, get_uint16, set_uint16;
    fmi3GetInt32, fmi3SetInt32, i32, Int32, get_int32, set_int32;
    fmi3GetUInt32, fmi3SetUInt32, u32, UInt32, get_uint32, set_uint32;
    fmi3GetInt64, fmi3SetInt64, i64, Int64, get_int64, set_int64;
    fmi3GetUInt64, fmi3SetUInt64, u64, UInt64, get_uint64, set_uint64;
}

/// # Safety
/// FMI 3.0 contract of `fmi3GetBoolean`.
pub unsafe extern "C" fn fmi3GetBoolean<M: Model>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    let copy = |_: &mut Instance<M>, b: Vec<bool>, out: &mut [bool]| out.copy_from_slice(&b);
    let (vrs, n) = (value_references, n_value_references);
    // SAFETY: forwarded FMI contract.
    unsafe {
        get_values(instance, VarType::Boolean, vrs, n, values, n_values, M::get_boolean, copy)
    }
}

/// # Safety
/// FMI 3.0 contract of `fmi3SetBoolean`.
pub unsafe extern "C" fn fmi3SetBoolean<M: Model>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    // Read as bytes: a C bool other than 0 or 1 would be undefined behaviour as a Rust bool.
    let bytes = values.cast::<u8>();
    let (vrs, n) = (value_references, n_value_references);
    // SAFETY: forwarded FMI contract.
    unsafe {
        set_values(instance, VarType::Boolean, vrs, n, bytes, n_values, M::set_boolean, |b| {
            Ok(b != 0)
        })
    }
}

/// # Safety
/// FMI 3.0 contract of `fmi3GetString`; the strings stay valid until the next
/// `fmi3GetString` of this instance or its freeing.
pub unsafe extern "C" fn fmi3GetString<M: Model>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3String,
    n_values: usize,
) -> Fmi3Status {
    let keep = |i: &mut Instance<M>, b: Vec<String>, out: &mut [Fmi3String]| {
        i.strings = b.iter().map(|s| c_string(s)).collect();
        for (o, s) in out.iter_mut().zip(&i.strings) {
            *o = s.as_ptr();
        }
    };
    let (vrs, n) = (value_references, n_value_references);
    // SAFETY: forwarded FMI contract.
    unsafe { get_values(instance, VarType::String, vrs, n, values, n_values, M::get_string, keep) }
}

/// # Safety
/// FMI 3.0 contract of `fmi3SetString`: each value NULL or NUL-terminated.
pub unsafe extern "C" fn fmi3SetString<M: Model>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3String,
    n_values: usize,
) -> Fmi3Status {
    // SAFETY: each entry is NULL or NUL-terminated by the FMI contract.
    let read =
        |s: Fmi3String| unsafe { string_arg(s) }.ok_or_else(|| "a value is NULL".to_string());
    let (vrs, n) = (value_references, n_value_references);
    // SAFETY: forwarded FMI contract.
    unsafe { set_values(instance, VarType::String, vrs, n, values, n_values, M::set_string, read) }
}

/// # Safety
/// FMI 3.0 contract of `fmi3GetBinary`: `value_sizes` and `values` hold `n_values`; the
/// bytes stay valid until the next `fmi3GetBinary` of this instance or its freeing.
pub unsafe extern "C" fn fmi3GetBinary<M: Model>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    value_sizes: *mut usize,
    values: *mut Fmi3Binary,
    n_values: usize,
) -> Fmi3Status {
    // SAFETY: `value_sizes` holds `n_values` by the FMI contract.
    let sizes = unsafe { array_mut(value_sizes, n_values, "valueSizes", "nValues") };
    let keep = |i: &mut Instance<M>, b: Vec<Vec<u8>>, out: &mut [Fmi3Binary]| {
        i.binaries = b;
        let Ok(sizes) = sizes else { return };
        for ((o, s), bytes) in out.iter_mut().zip(sizes.iter_mut()).zip(&i.binaries) {
            *o = bytes.as_ptr();
            *s = bytes.len();
        }
    };
    if value_sizes.is_null() && n_values > 0 {
        let describe = String::new;
        let refuse = |_: &mut Instance<M>| Err(FmiError::error("valueSizes is NULL"));
        // SAFETY: `instance` is a live instance by the FMI contract.
        return unsafe { with_instance(instance, Call::Get(VarType::Binary), describe, refuse) };
    }
    let (vrs, n) = (value_references, n_value_references);
    // SAFETY: forwarded FMI contract.
    unsafe { get_values(instance, VarType::Binary, vrs, n, values, n_values, M::get_binary, keep) }
}

/// # Safety
/// FMI 3.0 contract of `fmi3SetBinary`: `value_sizes` and `values` hold `n_values`, each
/// value `value_sizes[i]` readable bytes.
pub unsafe extern "C" fn fmi3SetBinary<M: Model>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    value_sizes: *const usize,
    values: *const Fmi3Binary,
    n_values: usize,
) -> Fmi3Status {
    let body = |m: &mut M, ctx: &Context| {
        // SAFETY: array sizes by the FMI contract.
        let (vrs, sizes, ptrs) = unsafe {
            (
                array(value_references, n_value_references, "valueReferences", "nValueReferences")?,
                array(value_sizes, n_values, "valueSizes", "nValues")?,
                array(values, n_values, "values", "nValues")?,
            )
        };
        if let Some(infos) = infos(m, VarType::Binary, vrs) {
            check_count(&infos, vrs, n_values, "nValues")?;
            check_settable(ctx.phase, &infos, vrs)?;
        }
        let value = |(&n, &p): (&usize, &Fmi3Binary)| {
            // SAFETY: each value holds its size in bytes by the FMI contract.
            unsafe { array(p, n, "a value", "its valueSize") }
        };
        let bytes = sizes.iter().zip(ptrs).map(value).collect::<Result<Vec<&[u8]>, _>>()?;
        m.set_binary(ctx, vrs, &bytes)
    };
    let describe = || format!("nValueReferences = {n_value_references}, nValues = {n_values}");
    // SAFETY: `instance` is a live instance by the FMI contract.
    unsafe { with_model(instance, Call::Set(VarType::Binary), describe, body) }
}

/// `fmi3GetClock` / `fmi3SetClock`: this FMU has no clocks, so any value reference is unknown.
///
/// # Safety
/// `instance` is NULL or a live instance; `vr` holds `nvr` references.
unsafe fn clock_access<M: Model>(
    instance: Fmi3Instance,
    call: Call,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    let body = |_: &mut M, ctx: &Context| {
        // SAFETY: `vr` holds `nvr` references by the FMI contract.
        let vrs = unsafe { array(vr, nvr, "valueReferences", "nValueReferences") }?;
        crate::model::no_variables_of(ctx, VarType::Clock, vrs)
    };
    // SAFETY: forwarded contract.
    unsafe { with_model(instance, call, || format!("nValueReferences = {nvr}"), body) }
}

/// # Safety
/// FMI 3.0 contract of `fmi3GetClock`.
pub unsafe extern "C" fn fmi3GetClock<M: Model>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    _values: *mut Fmi3Clock,
) -> Fmi3Status {
    let call = Call::Get(VarType::Clock);
    // SAFETY: forwarded FMI contract.
    unsafe { clock_access::<M>(instance, call, value_references, n_value_references) }
}

/// # Safety
/// FMI 3.0 contract of `fmi3SetClock`.
pub unsafe extern "C" fn fmi3SetClock<M: Model>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    _values: *const Fmi3Clock,
) -> Fmi3Status {
    let call = Call::Set(VarType::Clock);
    // SAFETY: forwarded FMI contract.
    unsafe { clock_access::<M>(instance, call, value_references, n_value_references) }
}

// ---------------------------------------------------------------- dependencies

/// Writes `value` through the non-null output pointer `out`.
///
/// # Safety
/// A non-null `out` is valid for writes.
unsafe fn write_out<T>(out: *mut T, value: T, what: &str) -> FmiResult {
    if out.is_null() {
        return Err(FmiError::error(format!("{what} is NULL")));
    }
    // SAFETY: non-null and writable by the caller's contract.
    unsafe { out.write(value) };
    Ok(())
}

/// # Safety
/// `instance` is NULL or a live instance; `n_dependencies` NULL or writable.
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies<M: Model>(
    instance: Fmi3Instance,
    value_reference: Fmi3ValueReference,
    n_dependencies: *mut usize,
) -> Fmi3Status {
    let body = |m: &mut M, ctx: &Context| {
        let n = m.variable_dependencies(ctx, value_reference)?.len();
        // SAFETY: NULL or writable by the FMI contract.
        unsafe { write_out(n_dependencies, n, "nDependencies") }
    };
    let call = Call::GetNumberOfVariableDependencies;
    // SAFETY: forwarded FMI contract.
    unsafe { with_model(instance, call, || format!("valueReference = {value_reference}"), body) }
}

/// # Safety
/// `instance` is NULL or a live instance; the four arrays hold `n_dependencies` elements.
pub unsafe extern "C" fn fmi3GetVariableDependencies<M: Model>(
    instance: Fmi3Instance,
    dependent: Fmi3ValueReference,
    element_indices_of_dependent: *mut usize,
    independents: *mut Fmi3ValueReference,
    element_indices_of_independents: *mut usize,
    dependency_kinds: *mut Fmi3DependencyKind,
    n_dependencies: usize,
) -> Fmi3Status {
    let body = |m: &mut M, ctx: &Context| {
        let deps = m.variable_dependencies(ctx, dependent)?;
        if deps.len() != n_dependencies {
            return Err(FmiError::error(format!(
                "nDependencies = {n_dependencies}, but value reference {dependent} has {} \
                 (fmi3GetNumberOfVariableDependencies)",
                deps.len()
            )));
        }
        let n = "nDependencies";
        // SAFETY: each array holds `n_dependencies` elements by the FMI contract.
        let (e, i, ei, k) = unsafe {
            (
                array_mut(
                    element_indices_of_dependent,
                    deps.len(),
                    "elementIndicesOfDependent",
                    n,
                )?,
                array_mut(independents, deps.len(), "independents", n)?,
                array_mut(
                    element_indices_of_independents,
                    deps.len(),
                    "elementIndicesOfIndependents",
                    n,
                )?,
                array_mut(dependency_kinds, deps.len(), "dependencyKinds", n)?,
            )
        };
        for (j, d) in deps.iter().enumerate() {
            (e[j], i[j], ei[j], k[j]) =
                (d.element_of_dependent, d.independent, d.element_of_independent, d.kind);
        }
        Ok(())
    };
    let call = Call::GetVariableDependencies;
    // SAFETY: forwarded FMI contract.
    unsafe { with_model(instance, call, || format!("dependent = {dependent}"), body) }
}

// ---------------------------------------------------------------- FMU states

crate::fmu_state::fmu_state_api! {
    super::fmu_state::STATE_TAG, "fmi3", "FMUState", super::fmu_state::restorable;
    Fmi3Instance, Fmi3Status, Fmi3FmuState, Fmi3Byte;
    fmi3GetFMUState, fmi3SetFMUState, fmi3FreeFMUState, fmi3SerializedFMUStateSize,
    fmi3SerializeFMUState, fmi3DeserializeFMUState => DeserializeFmuState
}

// ---------------------------------------------------------------- derivatives

/// The signature of the model's directional and adjoint derivatives.
type Derivative<M> = fn(&mut M, &Context, &[u32], &[u32], &[f64], &mut [f64]) -> FmiResult;

/// Shared body of `fmi3GetDirectionalDerivative` and `fmi3GetAdjointDerivative`. The seed
/// has the size of the knowns (directional) or of the unknowns (adjoint), the sensitivity
/// the other one (§2.2.11); sizes are checked when the model knows the variables.
///
/// # Safety
/// Array sizes as in the FMI 3.0 contract.
unsafe fn derivative<M: Model>(
    instance: Fmi3Instance,
    call: Call,
    unknowns: *const Fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const Fmi3ValueReference,
    n_knowns: usize,
    seed: *const Fmi3Float64,
    n_seed: usize,
    sensitivity: *mut Fmi3Float64,
    n_sensitivity: usize,
    compute: Derivative<M>,
) -> Fmi3Status {
    let body = |m: &mut M, ctx: &Context| {
        // The capability first, in FMI 3.0's attribute names (the model's default methods
        // would name FMI 2.0's providesDirectionalDerivative).
        let c = M::CAPABILITIES;
        let (provided, capability) = match call {
            Call::GetAdjointDerivative => {
                (c.provides_adjoint_derivatives, "providesAdjointDerivatives = false")
            }
            _ => (c.provides_directional_derivatives, "providesDirectionalDerivatives = false"),
        };
        if !provided {
            return Err(FmiError::unsupported(call.name(), capability));
        }
        // SAFETY: array sizes by the FMI contract.
        let (u, k, s, out) = unsafe {
            (
                array(unknowns, n_unknowns, "unknowns", "nUnknowns")?,
                array(knowns, n_knowns, "knowns", "nKnowns")?,
                array(seed, n_seed, "seed", "nSeed")?,
                array_mut(sensitivity, n_sensitivity, "sensitivity", "nSensitivity")?,
            )
        };
        let (seeded, sensed) = if call == Call::GetAdjointDerivative { (u, k) } else { (k, u) };
        if let Some(infos) = infos(m, VarType::Float64, seeded) {
            check_count(&infos, seeded, n_seed, "nSeed")?;
        }
        if let Some(infos) = infos(m, VarType::Float64, sensed) {
            check_count(&infos, sensed, n_sensitivity, "nSensitivity")?;
        }
        if let Some(x) = s.iter().find(|x| !x.is_finite()) {
            return Err(FmiError::error(format!("seed contains {x}: seeds must be finite")));
        }
        compute(m, ctx, u, k, s, out)
    };
    let describe = || format!("unknowns = {n_unknowns}, knowns = {n_knowns}");
    // SAFETY: forwarded contract.
    unsafe { with_model(instance, call, describe, body) }
}

/// Declares `fmi3GetDirectionalDerivative` and `fmi3GetAdjointDerivative` on [`derivative`].
macro_rules! derivative_functions {
    ($($name:ident => $call:ident, $method:ident;)*) => {
        $(
            /// # Safety
            #[doc = concat!("FMI 3.0 contract of `", stringify!($name), "`.")]
            pub unsafe extern "C" fn $name<M: Model>(
                instance: Fmi3Instance,
                unknowns: *const Fmi3ValueReference,
                n_unknowns: usize,
                knowns: *const Fmi3ValueReference,
                n_knowns: usize,
                seed: *const Fmi3Float64,
                n_seed: usize,
                sensitivity: *mut Fmi3Float64,
                n_sensitivity: usize,
            ) -> Fmi3Status {
                let compute: Derivative<M> = M::$method;
                // SAFETY: forwarded FMI contract.
                unsafe {
                    derivative(instance, Call::$call, unknowns, n_unknowns, knowns, n_knowns,
                               seed, n_seed, sensitivity, n_sensitivity, compute)
                }
            }
        )*
    };
}

derivative_functions! {
    fmi3GetDirectionalDerivative => GetDirectionalDerivative, get_directional_derivative;
    fmi3GetAdjointDerivative => GetAdjointDerivative, get_adjoint_derivative;
}

// ---------------------------------------------------------------- clocks (none here)

/// A clock function: the table refuses it in every state ("this FMU has no clocks").
///
/// # Safety
/// `instance` is NULL or a live instance.
unsafe fn no_clocks<M: Model>(instance: Fmi3Instance, call: Call) -> Fmi3Status {
    // SAFETY: forwarded contract; the body never runs (Call::unsupported).
    unsafe { with_instance(instance, call, String::new, |_: &mut Instance<M>| Ok(())) }
}

macro_rules! clock_functions {
    ($($name:ident($($arg:ident: $ty:ty),*) => $call:ident;)*) => {
        $(
            /// Not provided (no clocks): fmi3Error with a message.
            ///
            /// # Safety
            /// `instance` is NULL or a live instance.
            pub unsafe extern "C" fn $name<M: Model>(instance: Fmi3Instance, $(_: $ty),*) -> Fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { no_clocks::<M>(instance, Call::$call) }
            }
        )*
    };
}

clock_functions! {
    fmi3GetIntervalDecimal(vr: *const Fmi3ValueReference, n: usize, i: *mut Fmi3Float64, q: *mut Fmi3IntervalQualifier) => GetIntervalDecimal;
    fmi3GetIntervalFraction(vr: *const Fmi3ValueReference, n: usize, c: *mut Fmi3UInt64, r: *mut Fmi3UInt64, q: *mut Fmi3IntervalQualifier) => GetIntervalFraction;
    fmi3GetShiftDecimal(vr: *const Fmi3ValueReference, n: usize, s: *mut Fmi3Float64) => GetShiftDecimal;
    fmi3GetShiftFraction(vr: *const Fmi3ValueReference, n: usize, c: *mut Fmi3UInt64, r: *mut Fmi3UInt64) => GetShiftFraction;
    fmi3SetIntervalDecimal(vr: *const Fmi3ValueReference, n: usize, i: *const Fmi3Float64) => SetIntervalDecimal;
    fmi3SetIntervalFraction(vr: *const Fmi3ValueReference, n: usize, c: *const Fmi3UInt64, r: *const Fmi3UInt64) => SetIntervalFraction;
    fmi3SetShiftDecimal(vr: *const Fmi3ValueReference, n: usize, s: *const Fmi3Float64) => SetShiftDecimal;
    fmi3SetShiftFraction(vr: *const Fmi3ValueReference, n: usize, c: *const Fmi3UInt64, r: *const Fmi3UInt64) => SetShiftFraction;
    fmi3EvaluateDiscreteStates() => EvaluateDiscreteStates;
    fmi3ActivateModelPartition(clock: Fmi3ValueReference, time: Fmi3Float64) => ActivateModelPartition;
}

// ---------------------------------------------------------------- Event Mode

/// # Safety
/// `instance` is NULL or a live instance; the out pointers NULL or writable.
pub unsafe extern "C" fn fmi3UpdateDiscreteStates<M: Model>(
    instance: Fmi3Instance,
    discrete_states_need_update: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    nominals_of_continuous_states_changed: *mut Fmi3Boolean,
    values_of_continuous_states_changed: *mut Fmi3Boolean,
    next_event_time_defined: *mut Fmi3Boolean,
    next_event_time: *mut Fmi3Float64,
) -> Fmi3Status {
    let body = |m: &mut M, ctx: &Context| {
        let outs = [
            discrete_states_need_update,
            terminate_simulation,
            nominals_of_continuous_states_changed,
            values_of_continuous_states_changed,
            next_event_time_defined,
        ];
        if outs.iter().any(|p| p.is_null()) || next_event_time.is_null() {
            return Err(FmiError::error("an output argument is NULL; pass six valid pointers"));
        }
        let d = m.update_discrete_states(ctx)?;
        let flags = [
            d.discrete_states_need_update,
            d.terminate_simulation,
            d.nominals_of_continuous_states_changed,
            d.values_of_continuous_states_changed,
            d.next_event_time.is_some(),
        ];
        // SAFETY: all non-null (checked) and writable by the FMI contract.
        unsafe {
            for (p, v) in outs.into_iter().zip(flags) {
                p.write(v);
            }
            next_event_time.write(d.next_event_time.unwrap_or(0.0));
        }
        Ok(())
    };
    // SAFETY: forwarded FMI contract.
    unsafe { plain(instance, Call::UpdateDiscreteStates, body) }
}

// ---------------------------------------------------------------- Model Exchange

/// # Safety
/// `instance` is NULL or a live instance.
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode<M: Model>(
    instance: Fmi3Instance,
) -> Fmi3Status {
    // SAFETY: forwarded FMI contract.
    unsafe { plain(instance, Call::EnterContinuousTimeMode, M::enter_continuous_time_mode) }
}

/// # Safety
/// `instance` is NULL or a live instance; both out pointers NULL or writable.
pub unsafe extern "C" fn fmi3CompletedIntegratorStep<M: Model>(
    instance: Fmi3Instance,
    _no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
    enter_event_mode: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
) -> Fmi3Status {
    let body = |m: &mut M, ctx: &Context| {
        if enter_event_mode.is_null() || terminate_simulation.is_null() {
            return Err(FmiError::error("enterEventMode or terminateSimulation is NULL"));
        }
        let (enter, terminate) = m.completed_integrator_step(ctx)?;
        // SAFETY: non-null and writable by the FMI contract.
        unsafe {
            write_out(enter_event_mode, enter, "enterEventMode")?;
            write_out(terminate_simulation, terminate, "terminateSimulation")
        }
    };
    // SAFETY: forwarded FMI contract.
    unsafe { plain(instance, Call::CompletedIntegratorStep, body) }
}

/// # Safety
/// `instance` is NULL or a live instance.
pub unsafe extern "C" fn fmi3SetTime<M: Model>(
    instance: Fmi3Instance,
    time: Fmi3Float64,
) -> Fmi3Status {
    let body = |m: &mut M, ctx: &Context| {
        if !time.is_finite() {
            return Err(FmiError::error(format!("time = {time}: must be finite")));
        }
        m.set_time(ctx, time)
    };
    // SAFETY: forwarded FMI contract.
    unsafe { with_model(instance, Call::SetTime, || format!("time = {time}"), body) }
}

/// `Err` unless `n` is the model's current number of continuous states (or event indicators,
/// `indicators`).
fn check_me_count<M: Model>(m: &M, n: usize, indicators: bool) -> FmiResult {
    let (expected, count, what, function) = if indicators {
        (
            m.number_of_event_indicators(),
            "nEventIndicators",
            "event indicators",
            "fmi3GetNumberOfEventIndicators",
        )
    } else {
        (
            m.number_of_continuous_states(),
            "nContinuousStates",
            "continuous states",
            "fmi3GetNumberOfContinuousStates",
        )
    };
    if n == expected {
        return Ok(());
    }
    Err(FmiError::error(format!(
        "{count} = {n}, but the FMU has {expected} {what} now ({function}; the number changes \
         with structural parameters)"
    )))
}

/// # Safety
/// `instance` is NULL or a live instance; `continuous_states` NULL or `n` readable values.
pub unsafe extern "C" fn fmi3SetContinuousStates<M: Model>(
    instance: Fmi3Instance,
    continuous_states: *const Fmi3Float64,
    n_continuous_states: usize,
) -> Fmi3Status {
    let n = n_continuous_states;
    let body = |m: &mut M, ctx: &Context| {
        check_me_count(m, n, false)?;
        // SAFETY: `n` values by the FMI contract.
        let x = unsafe { array(continuous_states, n, "continuousStates", "nContinuousStates") }?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(FmiError::error(format!(
                "continuousStates[{i}] = {}: states must be finite",
                x[i]
            )));
        }
        m.set_continuous_states(ctx, x)
    };
    let describe = || format!("nContinuousStates = {n}");
    // SAFETY: forwarded FMI contract.
    unsafe { with_model(instance, Call::SetContinuousStates, describe, body) }
}

/// Runs an ME body that fills an array of `n` reals at `out`, after the count check.
///
/// # Safety
/// `instance` is NULL or a live instance; `out` NULL or writable for `n` values.
unsafe fn fill<M: Model>(
    instance: Fmi3Instance,
    call: Call,
    out: *mut Fmi3Float64,
    n: usize,
    indicators: bool,
    body: impl FnOnce(&mut M, &Context, &mut [f64]) -> FmiResult,
) -> Fmi3Status {
    let run = |m: &mut M, ctx: &Context| {
        check_me_count(m, n, indicators)?;
        let count = if indicators { "nEventIndicators" } else { "nContinuousStates" };
        // SAFETY: `n` writable values by the FMI contract.
        let out = unsafe { array_mut(out, n, "the output array", count) }?;
        body(m, ctx, out)
    };
    // SAFETY: forwarded contract.
    unsafe { with_model(instance, call, || format!("n = {n}"), run) }
}

/// Declares the Model Exchange getters of one array of `n` reals on [`fill`]: function,
/// out-array and count arguments (as in the header), call, whether the count is of event
/// indicators (else of continuous states), model method.
macro_rules! me_arrays {
    ($($name:ident($out:ident, $n:ident) => $call:ident, $indicators:expr, $method:ident;)*) => {
        $(
            /// # Safety
            /// `instance` is NULL or a live instance; the array NULL or writable for `n`.
            pub unsafe extern "C" fn $name<M: Model>(
                instance: Fmi3Instance,
                $out: *mut Fmi3Float64,
                $n: usize,
            ) -> Fmi3Status {
                // SAFETY: forwarded FMI contract.
                unsafe { fill(instance, Call::$call, $out, $n, $indicators, M::$method) }
            }
        )*
    };
}

me_arrays! {
    fmi3GetContinuousStateDerivatives(derivatives, n_continuous_states)
        => GetContinuousStateDerivatives, false, get_continuous_state_derivatives;
    fmi3GetEventIndicators(event_indicators, n_event_indicators)
        => GetEventIndicators, true, get_event_indicators;
    fmi3GetContinuousStates(continuous_states, n_continuous_states)
        => GetContinuousStates, false, get_continuous_states;
    fmi3GetNominalsOfContinuousStates(nominals, n_continuous_states)
        => GetNominalsOfContinuousStates, false, get_nominals_of_continuous_states;
}

/// # Safety
/// `instance` is NULL or a live instance; `n_event_indicators` NULL or writable.
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators<M: Model>(
    instance: Fmi3Instance,
    n_event_indicators: *mut usize,
) -> Fmi3Status {
    let body = |m: &mut M, _: &Context| {
        // SAFETY: NULL or writable by the FMI contract.
        unsafe { write_out(n_event_indicators, m.number_of_event_indicators(), "nEventIndicators") }
    };
    // SAFETY: forwarded FMI contract.
    unsafe { plain(instance, Call::GetNumberOfEventIndicators, body) }
}

/// # Safety
/// `instance` is NULL or a live instance; `n_continuous_states` NULL or writable.
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates<M: Model>(
    instance: Fmi3Instance,
    n_continuous_states: *mut usize,
) -> Fmi3Status {
    let body = |m: &mut M, _: &Context| {
        let n = m.number_of_continuous_states();
        // SAFETY: NULL or writable by the FMI contract.
        unsafe { write_out(n_continuous_states, n, "nContinuousStates") }
    };
    // SAFETY: forwarded FMI contract.
    unsafe { plain(instance, Call::GetNumberOfContinuousStates, body) }
}

// ---------------------------------------------------------------- Co-Simulation

/// Event Mode in Co-Simulation is not provided: the table refuses this call (hasEventMode).
///
/// # Safety
/// `instance` is NULL or a live instance.
pub unsafe extern "C" fn fmi3EnterStepMode<M: Model>(instance: Fmi3Instance) -> Fmi3Status {
    // SAFETY: forwarded FMI contract; the body never runs (Call::unsupported).
    unsafe { plain(instance, Call::EnterStepMode, |_: &mut M, _| Ok(())) }
}

/// # Safety
/// `instance` is NULL or a live instance; `vr` and `orders` hold `nvr` elements, `values`
/// `n_values`.
pub unsafe extern "C" fn fmi3GetOutputDerivatives<M: Model>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    orders: *const Fmi3Int32,
    values: *mut Fmi3Float64,
    n_values: usize,
) -> Fmi3Status {
    let nvr = n_value_references;
    let body = |m: &mut M, ctx: &Context| {
        let max = M::CAPABILITIES.max_output_derivative_order;
        if max == 0 {
            return Err(FmiError::unsupported(
                "fmi3GetOutputDerivatives",
                "maxOutputDerivativeOrder = 0",
            ));
        }
        // SAFETY: array sizes by the FMI contract.
        let (vrs, ord, out) = unsafe {
            (
                array(value_references, nvr, "valueReferences", "nValueReferences")?,
                array(orders, nvr, "orders", "nValueReferences")?,
                array_mut(values, n_values, "values", "nValues")?,
            )
        };
        if let Some(o) = ord.iter().find(|&&o| o < 1 || o as i64 > i64::from(max)) {
            return Err(FmiError::error(format!(
                "order {o} is not available: orders are 1..={max} (maxOutputDerivativeOrder)"
            )));
        }
        if let Some(infos) = infos(m, VarType::Float64, vrs) {
            check_count(&infos, vrs, n_values, "nValues")?;
        }
        m.get_output_derivatives(ctx, vrs, ord, out)
    };
    let describe = || format!("nValueReferences = {nvr}, nValues = {n_values}");
    // SAFETY: forwarded FMI contract.
    unsafe { with_model(instance, Call::GetOutputDerivatives, describe, body) }
}

/// # Safety
/// `instance` is NULL or a live instance; the four out pointers NULL or writable.
pub unsafe extern "C" fn fmi3DoStep<M: Model>(
    instance: Fmi3Instance,
    current_communication_point: Fmi3Float64,
    communication_step_size: Fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut Fmi3Float64,
) -> Fmi3Status {
    let (t, h) = (current_communication_point, communication_step_size);
    let body = |i: &mut Instance<M>| {
        if event_handling_needed.is_null()
            || terminate_simulation.is_null()
            || early_return.is_null()
            || last_successful_time.is_null()
        {
            return Err(FmiError::error(
                "an output argument is NULL; pass valid pointers for eventHandlingNeeded, \
                 terminateSimulation, earlyReturn and lastSuccessfulTime",
            ));
        }
        if !t.is_finite() {
            return Err(FmiError::error(format!(
                "currentCommunicationPoint = {t}: must be finite"
            )));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(FmiError::error(format!(
                "communicationStepSize = {h}: must be finite and > 0 (FMI 3.0 section 4.2.1)"
            )));
        }
        let first = *i.first_step_size.get_or_insert(h);
        if !M::CAPABILITIES.can_handle_variable_communication_step_size && h != first {
            return Err(FmiError::error(format!(
                "communicationStepSize = {h}, but this FMU steps with a constant step size \
                 (canHandleVariableCommunicationStepSize = false) and the first step was {first}"
            )));
        }
        let early_allowed = i.early_return_allowed;
        let (model, ctx) = i.parts();
        // A discarded step leaves the FMU as it was before the call (§4.2.1): from this copy.
        let before = model.clone();
        let outcome = match model.do_step(&ctx, t, h) {
            Ok(outcome) => outcome,
            Err(mut e) if e.status == Status::Discard => {
                *model = before;
                e.message = format!(
                    "{}. The FMU stays at {} s, as before the call: retry with a smaller step \
                     or other inputs, restore an FMU state, or call fmi3Terminate",
                    e.message,
                    Num(t)
                );
                // The FMU stayed at `t`: the out-arguments say so (§4.2.1).
                // SAFETY: all four non-null (checked) and writable by the FMI contract.
                unsafe {
                    event_handling_needed.write(false);
                    terminate_simulation.write(false);
                    early_return.write(false);
                    last_successful_time.write(t);
                }
                return Err(e);
            }
            Err(e) => return Err(e),
        };
        if outcome.event_handling_needed || (outcome.early_return && !early_allowed) {
            return Err(FmiError::error(format!(
                "internal error: the model asked for {} although the master did not allow it",
                if outcome.event_handling_needed { "event handling" } else { "an early return" }
            )));
        }
        // SAFETY: all four non-null (checked) and writable by the FMI contract.
        unsafe {
            event_handling_needed.write(false);
            terminate_simulation.write(outcome.terminate_simulation);
            early_return.write(outcome.early_return);
            last_successful_time.write(outcome.last_successful_time);
        }
        Ok(())
    };
    let describe = || format!("currentCommunicationPoint = {t}, communicationStepSize = {h}");
    // SAFETY: `instance` is a live instance by the FMI contract.
    unsafe { with_instance(instance, Call::DoStep, describe, body) }
}

crate::__fmi3_signatures! { crate::__fmi_api; () }
