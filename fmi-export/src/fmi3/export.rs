//! [`export_fmi3!`](crate::export_fmi3): the `#[no_mangle]` FMI 3.0 functions of one model,
//! and the one list of the signatures of the generic functions it forwards to.

/// Exports the FMI 3.0 C API for the model type `$model` (a [`crate::Model`]): one
/// `#[no_mangle] extern "C"` function per function of `fmi3Functions.h` (all 75), each
/// forwarding to the generic function of the same name in [`crate::fmi3::c_api`]. Invoke it
/// once, in the crate whose cdylib is the FMU's binary; it can stand beside
/// [`export_fmi2!`](crate::export_fmi2) (the symbols differ).
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        /// `fmi3GetVersion`: "3.0".
        #[no_mangle]
        pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
            $crate::fmi3::c_api::fmi3GetVersion()
        }

        $crate::__fmi3_signatures! { $crate::__export_fmi3_functions; $model }
    };
}

/// The generic half of [`export_fmi3!`](crate::export_fmi3): one forwarding function per
/// signature.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3_functions {
    ($model:ty; $($name:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        $(
            #[doc = concat!("`", stringify!($name), "`: see [`", stringify!($crate), "::fmi3::c_api`].")]
            ///
            /// # Safety
            /// The FMI 3.0 contract of the function.
            #[no_mangle]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
                // SAFETY: forwarded FMI 3.0 contract.
                unsafe { $crate::fmi3::c_api::$name::<$model>($($arg),*) }
            }
        )*
    };
}

/// Calls `$callback! { $model; name(arg: type, ...) -> type; ... }` with the signature of
/// every generic function of [`crate::fmi3::c_api`] (all FMI 3.0 functions but
/// `fmi3GetVersion`): the one list that the exports and [`crate::fmi3::c_api::Api`] are made
/// from.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_signatures {
    ($callback:path; $model:ty) => {
        $callback! { $model;
            fmi3InstantiateModelExchange(instance_name: $crate::fmi3::types::Fmi3String, instantiation_token: $crate::fmi3::types::Fmi3String, resource_path: $crate::fmi3::types::Fmi3String, visible: $crate::fmi3::types::Fmi3Boolean, logging_on: $crate::fmi3::types::Fmi3Boolean, instance_environment: $crate::fmi3::types::Fmi3InstanceEnvironment, log_message: $crate::fmi3::types::LogMessageCallback) -> $crate::fmi3::types::Fmi3Instance;
            fmi3InstantiateCoSimulation(instance_name: $crate::fmi3::types::Fmi3String, instantiation_token: $crate::fmi3::types::Fmi3String, resource_path: $crate::fmi3::types::Fmi3String, visible: $crate::fmi3::types::Fmi3Boolean, logging_on: $crate::fmi3::types::Fmi3Boolean, event_mode_used: $crate::fmi3::types::Fmi3Boolean, early_return_allowed: $crate::fmi3::types::Fmi3Boolean, required_intermediate_variables: *const $crate::fmi3::types::Fmi3ValueReference, n_required_intermediate_variables: usize, instance_environment: $crate::fmi3::types::Fmi3InstanceEnvironment, log_message: $crate::fmi3::types::LogMessageCallback, intermediate_update: $crate::fmi3::types::IntermediateUpdateCallback) -> $crate::fmi3::types::Fmi3Instance;
            fmi3InstantiateScheduledExecution(instance_name: $crate::fmi3::types::Fmi3String, instantiation_token: $crate::fmi3::types::Fmi3String, resource_path: $crate::fmi3::types::Fmi3String, visible: $crate::fmi3::types::Fmi3Boolean, logging_on: $crate::fmi3::types::Fmi3Boolean, instance_environment: $crate::fmi3::types::Fmi3InstanceEnvironment, log_message: $crate::fmi3::types::LogMessageCallback, clock_update: $crate::fmi3::types::ClockUpdateCallback, lock_preemption: $crate::fmi3::types::PreemptionCallback, unlock_preemption: $crate::fmi3::types::PreemptionCallback) -> $crate::fmi3::types::Fmi3Instance;
            fmi3FreeInstance(instance: $crate::fmi3::types::Fmi3Instance) -> ();
            fmi3SetDebugLogging(instance: $crate::fmi3::types::Fmi3Instance, logging_on: $crate::fmi3::types::Fmi3Boolean, n_categories: usize, categories: *const $crate::fmi3::types::Fmi3String) -> $crate::fmi3::types::Fmi3Status;
            fmi3EnterInitializationMode(instance: $crate::fmi3::types::Fmi3Instance, tolerance_defined: $crate::fmi3::types::Fmi3Boolean, tolerance: $crate::fmi3::types::Fmi3Float64, start_time: $crate::fmi3::types::Fmi3Float64, stop_time_defined: $crate::fmi3::types::Fmi3Boolean, stop_time: $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status;
            fmi3ExitInitializationMode(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status;
            fmi3EnterEventMode(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status;
            fmi3Terminate(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status;
            fmi3Reset(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetFloat32(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *mut $crate::fmi3::types::Fmi3Float32, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetFloat64(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *mut $crate::fmi3::types::Fmi3Float64, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetInt8(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *mut $crate::fmi3::types::Fmi3Int8, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetUInt8(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *mut $crate::fmi3::types::Fmi3UInt8, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetInt16(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *mut $crate::fmi3::types::Fmi3Int16, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetUInt16(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *mut $crate::fmi3::types::Fmi3UInt16, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetInt32(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *mut $crate::fmi3::types::Fmi3Int32, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetUInt32(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *mut $crate::fmi3::types::Fmi3UInt32, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetInt64(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *mut $crate::fmi3::types::Fmi3Int64, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetUInt64(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *mut $crate::fmi3::types::Fmi3UInt64, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetBoolean(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *mut $crate::fmi3::types::Fmi3Boolean, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetString(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *mut $crate::fmi3::types::Fmi3String, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetBinary(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, value_sizes: *mut usize, values: *mut $crate::fmi3::types::Fmi3Binary, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetClock(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *mut $crate::fmi3::types::Fmi3Clock) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetFloat32(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *const $crate::fmi3::types::Fmi3Float32, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetFloat64(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *const $crate::fmi3::types::Fmi3Float64, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetInt8(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *const $crate::fmi3::types::Fmi3Int8, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetUInt8(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *const $crate::fmi3::types::Fmi3UInt8, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetInt16(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *const $crate::fmi3::types::Fmi3Int16, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetUInt16(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *const $crate::fmi3::types::Fmi3UInt16, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetInt32(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *const $crate::fmi3::types::Fmi3Int32, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetUInt32(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *const $crate::fmi3::types::Fmi3UInt32, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetInt64(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *const $crate::fmi3::types::Fmi3Int64, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetUInt64(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *const $crate::fmi3::types::Fmi3UInt64, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetBoolean(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *const $crate::fmi3::types::Fmi3Boolean, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetString(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *const $crate::fmi3::types::Fmi3String, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetBinary(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, value_sizes: *const usize, values: *const $crate::fmi3::types::Fmi3Binary, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetClock(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, values: *const $crate::fmi3::types::Fmi3Clock) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetNumberOfVariableDependencies(instance: $crate::fmi3::types::Fmi3Instance, value_reference: $crate::fmi3::types::Fmi3ValueReference, n_dependencies: *mut usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetVariableDependencies(instance: $crate::fmi3::types::Fmi3Instance, dependent: $crate::fmi3::types::Fmi3ValueReference, element_indices_of_dependent: *mut usize, independents: *mut $crate::fmi3::types::Fmi3ValueReference, element_indices_of_independents: *mut usize, dependency_kinds: *mut $crate::fmi3::types::Fmi3DependencyKind, n_dependencies: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetFMUState(instance: $crate::fmi3::types::Fmi3Instance, fmu_state: *mut $crate::fmi3::types::Fmi3FmuState) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetFMUState(instance: $crate::fmi3::types::Fmi3Instance, fmu_state: $crate::fmi3::types::Fmi3FmuState) -> $crate::fmi3::types::Fmi3Status;
            fmi3FreeFMUState(instance: $crate::fmi3::types::Fmi3Instance, fmu_state: *mut $crate::fmi3::types::Fmi3FmuState) -> $crate::fmi3::types::Fmi3Status;
            fmi3SerializedFMUStateSize(instance: $crate::fmi3::types::Fmi3Instance, fmu_state: $crate::fmi3::types::Fmi3FmuState, size: *mut usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3SerializeFMUState(instance: $crate::fmi3::types::Fmi3Instance, fmu_state: $crate::fmi3::types::Fmi3FmuState, serialized_state: *mut $crate::fmi3::types::Fmi3Byte, size: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3DeserializeFMUState(instance: $crate::fmi3::types::Fmi3Instance, serialized_state: *const $crate::fmi3::types::Fmi3Byte, size: usize, fmu_state: *mut $crate::fmi3::types::Fmi3FmuState) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetDirectionalDerivative(instance: $crate::fmi3::types::Fmi3Instance, unknowns: *const $crate::fmi3::types::Fmi3ValueReference, n_unknowns: usize, knowns: *const $crate::fmi3::types::Fmi3ValueReference, n_knowns: usize, seed: *const $crate::fmi3::types::Fmi3Float64, n_seed: usize, sensitivity: *mut $crate::fmi3::types::Fmi3Float64, n_sensitivity: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetAdjointDerivative(instance: $crate::fmi3::types::Fmi3Instance, unknowns: *const $crate::fmi3::types::Fmi3ValueReference, n_unknowns: usize, knowns: *const $crate::fmi3::types::Fmi3ValueReference, n_knowns: usize, seed: *const $crate::fmi3::types::Fmi3Float64, n_seed: usize, sensitivity: *mut $crate::fmi3::types::Fmi3Float64, n_sensitivity: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3EnterConfigurationMode(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status;
            fmi3ExitConfigurationMode(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetIntervalDecimal(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, intervals: *mut $crate::fmi3::types::Fmi3Float64, qualifiers: *mut $crate::fmi3::types::Fmi3IntervalQualifier) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetIntervalFraction(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, counters: *mut $crate::fmi3::types::Fmi3UInt64, resolutions: *mut $crate::fmi3::types::Fmi3UInt64, qualifiers: *mut $crate::fmi3::types::Fmi3IntervalQualifier) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetShiftDecimal(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, shifts: *mut $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetShiftFraction(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, counters: *mut $crate::fmi3::types::Fmi3UInt64, resolutions: *mut $crate::fmi3::types::Fmi3UInt64) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetIntervalDecimal(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, intervals: *const $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetIntervalFraction(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, counters: *const $crate::fmi3::types::Fmi3UInt64, resolutions: *const $crate::fmi3::types::Fmi3UInt64) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetShiftDecimal(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, shifts: *const $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetShiftFraction(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, counters: *const $crate::fmi3::types::Fmi3UInt64, resolutions: *const $crate::fmi3::types::Fmi3UInt64) -> $crate::fmi3::types::Fmi3Status;
            fmi3EvaluateDiscreteStates(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status;
            fmi3UpdateDiscreteStates(instance: $crate::fmi3::types::Fmi3Instance, discrete_states_need_update: *mut $crate::fmi3::types::Fmi3Boolean, terminate_simulation: *mut $crate::fmi3::types::Fmi3Boolean, nominals_of_continuous_states_changed: *mut $crate::fmi3::types::Fmi3Boolean, values_of_continuous_states_changed: *mut $crate::fmi3::types::Fmi3Boolean, next_event_time_defined: *mut $crate::fmi3::types::Fmi3Boolean, next_event_time: *mut $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status;
            fmi3EnterContinuousTimeMode(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status;
            fmi3CompletedIntegratorStep(instance: $crate::fmi3::types::Fmi3Instance, no_set_fmu_state_prior_to_current_point: $crate::fmi3::types::Fmi3Boolean, enter_event_mode: *mut $crate::fmi3::types::Fmi3Boolean, terminate_simulation: *mut $crate::fmi3::types::Fmi3Boolean) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetTime(instance: $crate::fmi3::types::Fmi3Instance, time: $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status;
            fmi3SetContinuousStates(instance: $crate::fmi3::types::Fmi3Instance, continuous_states: *const $crate::fmi3::types::Fmi3Float64, n_continuous_states: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetContinuousStateDerivatives(instance: $crate::fmi3::types::Fmi3Instance, derivatives: *mut $crate::fmi3::types::Fmi3Float64, n_continuous_states: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetEventIndicators(instance: $crate::fmi3::types::Fmi3Instance, event_indicators: *mut $crate::fmi3::types::Fmi3Float64, n_event_indicators: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetContinuousStates(instance: $crate::fmi3::types::Fmi3Instance, continuous_states: *mut $crate::fmi3::types::Fmi3Float64, n_continuous_states: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetNominalsOfContinuousStates(instance: $crate::fmi3::types::Fmi3Instance, nominals: *mut $crate::fmi3::types::Fmi3Float64, n_continuous_states: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetNumberOfEventIndicators(instance: $crate::fmi3::types::Fmi3Instance, n_event_indicators: *mut usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetNumberOfContinuousStates(instance: $crate::fmi3::types::Fmi3Instance, n_continuous_states: *mut usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3EnterStepMode(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status;
            fmi3GetOutputDerivatives(instance: $crate::fmi3::types::Fmi3Instance, value_references: *const $crate::fmi3::types::Fmi3ValueReference, n_value_references: usize, orders: *const $crate::fmi3::types::Fmi3Int32, values: *mut $crate::fmi3::types::Fmi3Float64, n_values: usize) -> $crate::fmi3::types::Fmi3Status;
            fmi3DoStep(instance: $crate::fmi3::types::Fmi3Instance, current_communication_point: $crate::fmi3::types::Fmi3Float64, communication_step_size: $crate::fmi3::types::Fmi3Float64, no_set_fmu_state_prior_to_current_point: $crate::fmi3::types::Fmi3Boolean, event_handling_needed: *mut $crate::fmi3::types::Fmi3Boolean, terminate_simulation: *mut $crate::fmi3::types::Fmi3Boolean, early_return: *mut $crate::fmi3::types::Fmi3Boolean, last_successful_time: *mut $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status;
            fmi3ActivateModelPartition(instance: $crate::fmi3::types::Fmi3Instance, clock_reference: $crate::fmi3::types::Fmi3ValueReference, activation_time: $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status;
        }
    };
}
