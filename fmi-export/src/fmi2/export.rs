//! [`export_fmi2!`](crate::export_fmi2): the `#[no_mangle]` FMI 2.0 functions of one model,
//! and the one list of the signatures of the generic functions it forwards to.

/// Exports the FMI 2.0 C API for the model type `$model` (a [`crate::Model`]): one
/// `#[no_mangle] extern "C"` function per FMI 2.0 function, each forwarding to the generic
/// function of the same name in [`crate::fmi2::c_api`]. Invoke it once, in the crate whose
/// cdylib is the FMU's binary.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        /// `fmi2GetTypesPlatform`: "default".
        #[no_mangle]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::fmi2::c_api::fmi2GetTypesPlatform()
        }

        /// `fmi2GetVersion`: "2.0".
        #[no_mangle]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::fmi2::c_api::fmi2GetVersion()
        }

        $crate::__fmi2_signatures! { $crate::__export_fmi2_functions; $model }
    };
}

/// The generic half of [`export_fmi2!`](crate::export_fmi2): one forwarding function per
/// signature.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi2_functions {
    ($model:ty; $($name:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        $(
            #[doc = concat!("`", stringify!($name), "`: see [`", stringify!($crate), "::fmi2::c_api`].")]
            ///
            /// # Safety
            /// The FMI 2.0 contract of the function.
            #[no_mangle]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
                // SAFETY: forwarded FMI 2.0 contract.
                unsafe { $crate::fmi2::c_api::$name::<$model>($($arg),*) }
            }
        )*
    };
}

/// Calls `$callback! { $model; name(arg: type, ...) -> type; ... }` with the signature of
/// every generic function of [`crate::fmi2::c_api`] (all FMI 2.0 functions but
/// `fmi2GetTypesPlatform` and `fmi2GetVersion`): the one list that the exports and
/// [`crate::fmi2::c_api::Api`] are made from.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_signatures {
    ($callback:path; $model:ty) => {
        $callback! { $model;
            fmi2Instantiate(instance_name: $crate::fmi2::types::Fmi2String, fmu_type: $crate::fmi2::types::Fmi2Type, fmu_guid: $crate::fmi2::types::Fmi2String, fmu_resource_location: $crate::fmi2::types::Fmi2String, functions: *const $crate::fmi2::types::CallbackFunctions, visible: $crate::fmi2::types::Fmi2Boolean, logging_on: $crate::fmi2::types::Fmi2Boolean) -> $crate::fmi2::types::Fmi2Component;
            fmi2FreeInstance(c: $crate::fmi2::types::Fmi2Component) -> ();
            fmi2SetDebugLogging(c: $crate::fmi2::types::Fmi2Component, logging_on: $crate::fmi2::types::Fmi2Boolean, n_categories: usize, categories: *const $crate::fmi2::types::Fmi2String) -> $crate::fmi2::types::Fmi2Status;
            fmi2SetupExperiment(c: $crate::fmi2::types::Fmi2Component, tolerance_defined: $crate::fmi2::types::Fmi2Boolean, tolerance: $crate::fmi2::types::Fmi2Real, start_time: $crate::fmi2::types::Fmi2Real, stop_time_defined: $crate::fmi2::types::Fmi2Boolean, stop_time: $crate::fmi2::types::Fmi2Real) -> $crate::fmi2::types::Fmi2Status;
            fmi2EnterInitializationMode(c: $crate::fmi2::types::Fmi2Component) -> $crate::fmi2::types::Fmi2Status;
            fmi2ExitInitializationMode(c: $crate::fmi2::types::Fmi2Component) -> $crate::fmi2::types::Fmi2Status;
            fmi2Terminate(c: $crate::fmi2::types::Fmi2Component) -> $crate::fmi2::types::Fmi2Status;
            fmi2Reset(c: $crate::fmi2::types::Fmi2Component) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetReal(c: $crate::fmi2::types::Fmi2Component, vr: *const $crate::fmi2::types::Fmi2ValueReference, nvr: usize, value: *mut $crate::fmi2::types::Fmi2Real) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetInteger(c: $crate::fmi2::types::Fmi2Component, vr: *const $crate::fmi2::types::Fmi2ValueReference, nvr: usize, value: *mut $crate::fmi2::types::Fmi2Integer) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetBoolean(c: $crate::fmi2::types::Fmi2Component, vr: *const $crate::fmi2::types::Fmi2ValueReference, nvr: usize, value: *mut $crate::fmi2::types::Fmi2Boolean) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetString(c: $crate::fmi2::types::Fmi2Component, vr: *const $crate::fmi2::types::Fmi2ValueReference, nvr: usize, value: *mut $crate::fmi2::types::Fmi2String) -> $crate::fmi2::types::Fmi2Status;
            fmi2SetReal(c: $crate::fmi2::types::Fmi2Component, vr: *const $crate::fmi2::types::Fmi2ValueReference, nvr: usize, value: *const $crate::fmi2::types::Fmi2Real) -> $crate::fmi2::types::Fmi2Status;
            fmi2SetInteger(c: $crate::fmi2::types::Fmi2Component, vr: *const $crate::fmi2::types::Fmi2ValueReference, nvr: usize, value: *const $crate::fmi2::types::Fmi2Integer) -> $crate::fmi2::types::Fmi2Status;
            fmi2SetBoolean(c: $crate::fmi2::types::Fmi2Component, vr: *const $crate::fmi2::types::Fmi2ValueReference, nvr: usize, value: *const $crate::fmi2::types::Fmi2Boolean) -> $crate::fmi2::types::Fmi2Status;
            fmi2SetString(c: $crate::fmi2::types::Fmi2Component, vr: *const $crate::fmi2::types::Fmi2ValueReference, nvr: usize, value: *const $crate::fmi2::types::Fmi2String) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetFMUstate(c: $crate::fmi2::types::Fmi2Component, state: *mut $crate::fmi2::types::Fmi2FmuState) -> $crate::fmi2::types::Fmi2Status;
            fmi2SetFMUstate(c: $crate::fmi2::types::Fmi2Component, state: $crate::fmi2::types::Fmi2FmuState) -> $crate::fmi2::types::Fmi2Status;
            fmi2FreeFMUstate(c: $crate::fmi2::types::Fmi2Component, state: *mut $crate::fmi2::types::Fmi2FmuState) -> $crate::fmi2::types::Fmi2Status;
            fmi2SerializedFMUstateSize(c: $crate::fmi2::types::Fmi2Component, state: $crate::fmi2::types::Fmi2FmuState, size: *mut usize) -> $crate::fmi2::types::Fmi2Status;
            fmi2SerializeFMUstate(c: $crate::fmi2::types::Fmi2Component, state: $crate::fmi2::types::Fmi2FmuState, bytes: *mut $crate::fmi2::types::Fmi2Byte, size: usize) -> $crate::fmi2::types::Fmi2Status;
            fmi2DeSerializeFMUstate(c: $crate::fmi2::types::Fmi2Component, bytes: *const $crate::fmi2::types::Fmi2Byte, size: usize, state: *mut $crate::fmi2::types::Fmi2FmuState) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetDirectionalDerivative(c: $crate::fmi2::types::Fmi2Component, unknowns: *const $crate::fmi2::types::Fmi2ValueReference, n_unknowns: usize, knowns: *const $crate::fmi2::types::Fmi2ValueReference, n_knowns: usize, dv_known: *const $crate::fmi2::types::Fmi2Real, dv_unknown: *mut $crate::fmi2::types::Fmi2Real) -> $crate::fmi2::types::Fmi2Status;
            fmi2SetRealInputDerivatives(c: $crate::fmi2::types::Fmi2Component, vr: *const $crate::fmi2::types::Fmi2ValueReference, nvr: usize, order: *const $crate::fmi2::types::Fmi2Integer, value: *const $crate::fmi2::types::Fmi2Real) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetRealOutputDerivatives(c: $crate::fmi2::types::Fmi2Component, vr: *const $crate::fmi2::types::Fmi2ValueReference, nvr: usize, order: *const $crate::fmi2::types::Fmi2Integer, value: *mut $crate::fmi2::types::Fmi2Real) -> $crate::fmi2::types::Fmi2Status;
            fmi2DoStep(c: $crate::fmi2::types::Fmi2Component, current_communication_point: $crate::fmi2::types::Fmi2Real, communication_step_size: $crate::fmi2::types::Fmi2Real, no_set_fmu_state_prior_to_current_point: $crate::fmi2::types::Fmi2Boolean) -> $crate::fmi2::types::Fmi2Status;
            fmi2CancelStep(c: $crate::fmi2::types::Fmi2Component) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetStatus(c: $crate::fmi2::types::Fmi2Component, kind: $crate::fmi2::types::Fmi2StatusKind, value: *mut $crate::fmi2::types::Fmi2Status) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetRealStatus(c: $crate::fmi2::types::Fmi2Component, kind: $crate::fmi2::types::Fmi2StatusKind, value: *mut $crate::fmi2::types::Fmi2Real) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetIntegerStatus(c: $crate::fmi2::types::Fmi2Component, kind: $crate::fmi2::types::Fmi2StatusKind, value: *mut $crate::fmi2::types::Fmi2Integer) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetBooleanStatus(c: $crate::fmi2::types::Fmi2Component, kind: $crate::fmi2::types::Fmi2StatusKind, value: *mut $crate::fmi2::types::Fmi2Boolean) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetStringStatus(c: $crate::fmi2::types::Fmi2Component, kind: $crate::fmi2::types::Fmi2StatusKind, value: *mut $crate::fmi2::types::Fmi2String) -> $crate::fmi2::types::Fmi2Status;
            fmi2EnterEventMode(c: $crate::fmi2::types::Fmi2Component) -> $crate::fmi2::types::Fmi2Status;
            fmi2NewDiscreteStates(c: $crate::fmi2::types::Fmi2Component, info: *mut $crate::fmi2::types::EventInfo) -> $crate::fmi2::types::Fmi2Status;
            fmi2EnterContinuousTimeMode(c: $crate::fmi2::types::Fmi2Component) -> $crate::fmi2::types::Fmi2Status;
            fmi2CompletedIntegratorStep(c: $crate::fmi2::types::Fmi2Component, no_set_fmu_state_prior_to_current_point: $crate::fmi2::types::Fmi2Boolean, enter_event_mode: *mut $crate::fmi2::types::Fmi2Boolean, terminate_simulation: *mut $crate::fmi2::types::Fmi2Boolean) -> $crate::fmi2::types::Fmi2Status;
            fmi2SetTime(c: $crate::fmi2::types::Fmi2Component, time: $crate::fmi2::types::Fmi2Real) -> $crate::fmi2::types::Fmi2Status;
            fmi2SetContinuousStates(c: $crate::fmi2::types::Fmi2Component, x: *const $crate::fmi2::types::Fmi2Real, nx: usize) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetDerivatives(c: $crate::fmi2::types::Fmi2Component, derivatives: *mut $crate::fmi2::types::Fmi2Real, nx: usize) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetEventIndicators(c: $crate::fmi2::types::Fmi2Component, indicators: *mut $crate::fmi2::types::Fmi2Real, ni: usize) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetContinuousStates(c: $crate::fmi2::types::Fmi2Component, x: *mut $crate::fmi2::types::Fmi2Real, nx: usize) -> $crate::fmi2::types::Fmi2Status;
            fmi2GetNominalsOfContinuousStates(c: $crate::fmi2::types::Fmi2Component, x_nominal: *mut $crate::fmi2::types::Fmi2Real, nx: usize) -> $crate::fmi2::types::Fmi2Status;
        }
    };
}
