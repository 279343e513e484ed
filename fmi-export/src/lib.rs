//! The FMI-generic layer of an FMU written in Rust.
//!
//! A model implements the version-neutral [`Model`] (its identity, its variables by value
//! reference, initialization, stepping, the Model Exchange hooks, FMU-state snapshots) and its
//! cdylib invokes [`export_fmi2!`] and [`export_fmi3!`] once each (the two sets of symbols
//! stand in one binary); everything between the master's C call and the model's method lives
//! here:
//!
//! - generic core, independent of the FMI version: [`status`] (status codes and the rich
//!   result of every model method), [`c_args`] (C arrays and strings as checked Rust values),
//!   [`log_categories`] (the model's declared log categories and which are enabled),
//!   [`model_description`] (the types of the variable table that `fmi-codegen` generates,
//!   and the lookup of value references in it), [`experiment`] (the checks of an experiment
//!   and of a step's times, the experiment and its state bytes), [`table`] (what a model
//!   with such a table needs: typed values kept as `f64`, scalars and arrays of one call, the
//!   checks of set values, the derivatives of its outputs, the ranges of stored values, and
//!   `Arrays`, the generated description with arrays beside it),
//!   [`state_codec`] (the byte format and framing of serialized FMU states) and, behind the
//!   `fault-injection` feature, [`fault_injection`]; [`interface`], [`handle`] (opaque
//!   pointers for the master) and [`gateway`] (the checked run of a call) serve both versions;
//! - [`fmi2`]: the FMI 2.0 front end: C types, the state-machine table, the logger callback,
//!   the instance gateway (`catch_unwind`, NULL and foreign instances, transitions), the
//!   generic C entry points and the model trait;
//! - [`fmi3`]: the FMI 3.0 front end on the same core (Model Exchange and Co-Simulation; no
//!   clocks, no Scheduled Execution).
//!
//! This library exports no symbol by itself: the `#[no_mangle]` functions exist only in the
//! crate that invokes [`export_fmi2!`] or [`export_fmi3!`].
#![deny(unsafe_op_in_unsafe_fn)]

/// Builds the `Api` of a front end's `c_api` from its signature list (`__fmi2_signatures!`,
/// `__fmi3_signatures!`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_api {
    ($model:ty; $($name:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        /// The functions of one model as function pointers, named like the C functions: what
        /// an in-process master (a test) calls instead of the exported symbols, so one binary
        /// can drive several models.
        #[derive(Clone, Copy)]
        pub struct Api {
            $(pub $name: unsafe extern "C" fn($($ty),*) -> $ret,)*
        }

        impl Api {
            /// The functions of the model `M`.
            pub const fn of<M: Model>() -> Self {
                Self { $($name: $name::<M>,)* }
            }
        }
    };
}

pub mod c_args;
pub mod experiment;
#[cfg(feature = "fault-injection")]
pub mod fault_injection;
pub mod fmi2;
pub mod fmi3;
pub mod fmu_state;
pub mod gateway;
pub mod handle;
pub mod interface;
pub mod log_categories;
pub mod model;
pub mod model_description;
pub mod resource_uri;
pub mod state_codec;
pub mod status;
pub mod table;

pub use model::Model;
