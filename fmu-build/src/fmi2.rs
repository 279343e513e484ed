//! The subset of the FMI 2.0 C API (fmi2TypesPlatform.h, fmi2FunctionTypes.h) that the runner calls.

use crate::dylib::Library;
use crate::error::Result;
use std::ffi::{c_char, c_int, c_uint, c_void};

pub type Component = *mut c_void;
pub type ComponentEnvironment = *mut c_void;
pub type Boolean = c_int;
pub type Real = f64;
pub type ValueReference = c_uint;
pub type Status = c_int;
pub type Type = c_int;

pub const TRUE: Boolean = 1;
pub const FALSE: Boolean = 0;
pub const OK: Status = 0;
pub const FATAL: Status = 4;
pub const CO_SIMULATION: Type = 1;

/// The name of an `fmi2Status` value, as in fmi2FunctionTypes.h.
pub fn status_name(status: Status) -> &'static str {
    match status {
        0 => "fmi2OK",
        1 => "fmi2Warning",
        2 => "fmi2Discard",
        3 => "fmi2Error",
        4 => "fmi2Fatal",
        5 => "fmi2Pending",
        _ => "an unknown fmi2Status",
    }
}

/// `fmi2CallbackLogger`: variadic in C.
pub type CallbackLogger = unsafe extern "C" fn(
    ComponentEnvironment,
    *const c_char,
    Status,
    *const c_char,
    *const c_char,
    ...
);

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct CallbackFunctions {
    pub logger: CallbackLogger,
    pub allocate_memory: unsafe extern "C" fn(libc::size_t, libc::size_t) -> *mut c_void,
    pub free_memory: unsafe extern "C" fn(*mut c_void),
    pub step_finished: Option<unsafe extern "C" fn(ComponentEnvironment, Status)>,
    pub component_environment: ComponentEnvironment,
}

/// The FMU's functions, resolved from its shared library; valid while that library stays loaded.
pub struct Api {
    pub get_types_platform: unsafe extern "C" fn() -> *const c_char,
    pub get_version: unsafe extern "C" fn() -> *const c_char,
    pub instantiate: unsafe extern "C" fn(
        *const c_char,
        Type,
        *const c_char,
        *const c_char,
        *const CallbackFunctions,
        Boolean,
        Boolean,
    ) -> Component,
    pub set_debug_logging:
        unsafe extern "C" fn(Component, Boolean, libc::size_t, *const *const c_char) -> Status,
    pub setup_experiment:
        unsafe extern "C" fn(Component, Boolean, Real, Real, Boolean, Real) -> Status,
    pub enter_initialization_mode: unsafe extern "C" fn(Component) -> Status,
    pub exit_initialization_mode: unsafe extern "C" fn(Component) -> Status,
    pub do_step: unsafe extern "C" fn(Component, Real, Real, Boolean) -> Status,
    pub get_real:
        unsafe extern "C" fn(Component, *const ValueReference, libc::size_t, *mut Real) -> Status,
    pub terminate: unsafe extern "C" fn(Component) -> Status,
    pub free_instance: unsafe extern "C" fn(Component),
}

impl Api {
    /// Resolves every function by its standard name.
    ///
    /// # Safety
    /// `library` must be an FMI 2.0 binary whose `fmi2*` symbols have the standard C signatures.
    pub unsafe fn load(library: &Library) -> Result<Self> {
        // SAFETY (for each symbol): the caller guarantees the standard signatures, which the
        // field types spell out.
        unsafe {
            Ok(Self {
                get_types_platform: library.symbol(c"fmi2GetTypesPlatform")?,
                get_version: library.symbol(c"fmi2GetVersion")?,
                instantiate: library.symbol(c"fmi2Instantiate")?,
                set_debug_logging: library.symbol(c"fmi2SetDebugLogging")?,
                setup_experiment: library.symbol(c"fmi2SetupExperiment")?,
                enter_initialization_mode: library.symbol(c"fmi2EnterInitializationMode")?,
                exit_initialization_mode: library.symbol(c"fmi2ExitInitializationMode")?,
                do_step: library.symbol(c"fmi2DoStep")?,
                get_real: library.symbol(c"fmi2GetReal")?,
                terminate: library.symbol(c"fmi2Terminate")?,
                free_instance: library.symbol(c"fmi2FreeInstance")?,
            })
        }
    }
}
