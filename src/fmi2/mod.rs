//! The FMI 2.0 Co-Simulation interface.

pub mod exports;
#[cfg(feature = "fault-injection")]
pub mod fault_injection;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod state_machine;
pub mod types;
