//! The FMI 3.0 front end: Model Exchange and Co-Simulation in one binary (Scheduled Execution,
//! clocks and Event Mode in Co-Simulation are refused with a message).

pub mod c_api;
mod export;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod state_machine;
#[cfg(feature = "testkit")]
pub mod testkit;
pub mod types;

pub use state_machine::{Call, Interface, ModelState, VarType};
