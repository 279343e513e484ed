//! The subset of the FMI 2.0 C API (fmi2TypesPlatform.h, fmi2FunctionTypes.h) that the runner calls.

use crate::error::{Context, Result};
use libloading::os::unix;
use libloading::Library;
use std::ffi::{c_char, c_int, c_uint, c_void, CStr};
use std::path::Path;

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

/// Loads the FMU binary at `path` with every symbol bound now (an unresolved one fails here, not
/// in the middle of a simulation) and kept local to it.
pub fn open(path: &Path) -> Result<Library> {
    // SAFETY: loading runs the library's initialisers; an FMU binary's need no more than the
    // process state any master provides.
    let library = unsafe { unix::Library::open(Some(path), unix::RTLD_NOW | unix::RTLD_LOCAL) };
    library.map(Library::from).context(format!("loading {}", path.display()))
}

/// The address of `name` in `library`, as the function pointer type `F`.
///
/// # Safety
/// `F` must be the `extern "C"` function pointer type of the symbol's real signature, and the
/// result must not be called after `library` is dropped.
unsafe fn symbol<F: Copy>(library: &Library, name: &CStr) -> Result<F> {
    // SAFETY: per the caller.
    let symbol = unsafe { library.get::<F>(name.to_bytes_with_nul()) };
    symbol.map(|symbol| *symbol).context(format!("looking up {}", name.to_string_lossy()))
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
                get_types_platform: symbol(library, c"fmi2GetTypesPlatform")?,
                get_version: symbol(library, c"fmi2GetVersion")?,
                instantiate: symbol(library, c"fmi2Instantiate")?,
                set_debug_logging: symbol(library, c"fmi2SetDebugLogging")?,
                setup_experiment: symbol(library, c"fmi2SetupExperiment")?,
                enter_initialization_mode: symbol(library, c"fmi2EnterInitializationMode")?,
                exit_initialization_mode: symbol(library, c"fmi2ExitInitializationMode")?,
                do_step: symbol(library, c"fmi2DoStep")?,
                get_real: symbol(library, c"fmi2GetReal")?,
                terminate: symbol(library, c"fmi2Terminate")?,
                free_instance: symbol(library, c"fmi2FreeInstance")?,
            })
        }
    }
}
