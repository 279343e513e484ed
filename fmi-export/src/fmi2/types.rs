//! C types of the FMI 2.0 API (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`).
//!
//! Enumerations that the master passes in are plain `c_int`s here: a Rust
//! enum receiving an out-of-range value from C would be undefined behaviour.

use std::ffi::{c_char, c_int, c_uint, c_void};

pub type Fmi2Component = *mut c_void;
pub type Fmi2ComponentEnvironment = *mut c_void;
pub type Fmi2FmuState = *mut c_void;
pub type Fmi2String = *const c_char;
pub type Fmi2Boolean = c_int;
pub type Fmi2Integer = c_int;
pub type Fmi2Real = f64;
pub type Fmi2ValueReference = c_uint;
pub type Fmi2Byte = c_char;
/// `fmi2Status` as returned to the master.
pub type Fmi2Status = c_int;
/// `fmi2Type`: 0 Model Exchange, 1 Co-Simulation.
pub type Fmi2Type = c_int;
/// `fmi2StatusKind`.
pub type Fmi2StatusKind = c_int;

// The sizes fmi2TypesPlatform.h gives these types on every platform the FMU is built for, LP64
// (Linux: C `long` is 64 bits) and LLP64 (Windows: `long` is 32 bits) alike: `int` and
// `unsigned int` are 32 bits on both, `size_t` is pointer-sized. No C `long` occurs in the FMI 2.0
// API, so none may occur here. Checked at compile time for each target.
const _: () = assert!(
    size_of::<Fmi2Integer>() == 4
        && size_of::<Fmi2Boolean>() == 4
        && size_of::<Fmi2ValueReference>() == 4
        && size_of::<Fmi2Status>() == 4
        && size_of::<Fmi2Real>() == 8
        && size_of::<usize>() == size_of::<*const c_void>()
);

pub const FMI2_TRUE: Fmi2Boolean = 1;
pub const FMI2_FALSE: Fmi2Boolean = 0;
pub const FMI2_MODEL_EXCHANGE: Fmi2Type = 0;
pub const FMI2_CO_SIMULATION: Fmi2Type = 1;
pub const FMI2_DO_STEP_STATUS: Fmi2StatusKind = 0;
pub const FMI2_PENDING_STATUS: Fmi2StatusKind = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
pub const FMI2_TERMINATED: Fmi2StatusKind = 3;

pub use crate::status::Status;

/// `fmi2CallbackLogger`: a printf-style variadic function.
pub type CallbackLogger = Option<
    unsafe extern "C" fn(
        Fmi2ComponentEnvironment,
        Fmi2String,
        Fmi2Status,
        Fmi2String,
        Fmi2String,
        ...
    ),
>;
pub type CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
pub type CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type StepFinished = Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct CallbackFunctions {
    pub logger: CallbackLogger,
    pub allocate_memory: CallbackAllocateMemory,
    pub free_memory: CallbackFreeMemory,
    pub step_finished: StepFinished,
    pub component_environment: Fmi2ComponentEnvironment,
}

/// `fmi2EventInfo`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: Fmi2Boolean,
    pub terminate_simulation: Fmi2Boolean,
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    pub values_of_continuous_states_changed: Fmi2Boolean,
    pub next_event_time_defined: Fmi2Boolean,
    pub next_event_time: Fmi2Real,
}
