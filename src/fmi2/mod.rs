//! The pendulum as an FMI 2.0 model (Model Exchange and Co-Simulation in one binary): the
//! [`fmi_export::fmi2::Model`] implementation of [`Pendulum`] and its exported C API. The
//! FMI-generic layer (C types, state machine, logger, gateway) is the `fmi_export` crate.

mod fmu_state;
pub mod instance;
mod model;
mod model_exchange;

pub use fmi_export::fmi2::{c_api, state_machine, types, Model};
pub use instance::Pendulum;

/// The exported `fmi2*` functions of the FibrePendulum binary.
pub mod exports {
    fmi_export::export_fmi2!(crate::fmi2::Pendulum);
}
