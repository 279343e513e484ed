//! The FMI 2.0 Co-Simulation interface.

pub mod exports;
pub mod instance;
pub mod logger;
pub mod state_machine;
pub mod types;
