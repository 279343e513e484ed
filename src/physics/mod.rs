//! The physics of the fibre-driven inverted pendulum, independent of FMI.

pub mod chain;
#[cfg(target_arch = "x86_64")]
mod chain_avx2;
pub mod excitation;
pub mod fibre;
/// The fibre points' grid, shared with the build script (`fibre-pendulum-structure`).
pub use fibre_pendulum_structure::fibre_grid;
pub mod jacobian;
pub mod model;
pub mod parameters;
pub mod pendulum;
pub mod scalar;
pub mod switching;
