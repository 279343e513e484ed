//! The FMI 2.0 front end: Model Exchange and Co-Simulation in one binary.

pub mod c_api;
mod export;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod state_machine;
pub mod types;
