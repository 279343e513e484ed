//! FibrePendulum: an FMI 2.0 Co-Simulation FMU of an inverted pendulum driven
//! by two fibres.
//!
//! - [`physics`]: the model of the paper (parameters, excitation, fibre law,
//!   pendulum, massless-fibre equations of motion).
//! - [`solver`]: the adaptive integrator.
//! - [`simulation`]: model + solver + time, independent of FMI; [`outputs`]:
//!   the outputs as one function of time, state and inputs.
//! - [`fmi2`]: the FMI 2.0 C API, its state machine and logging.
//! - [`resource_uri`]: the resource location's `file` URI as a path of this platform.
//! - [`model_description`], [`values`]: the interface generated from
//!   `modelDescription/modelDescription.xml` and the variable values.
#![deny(unsafe_op_in_unsafe_fn)]

pub mod codec;
pub mod fmi2;
pub mod model_description;
pub mod outputs;
pub mod physics;
pub mod resource_uri;
pub mod simulation;
pub mod solver;
pub mod values;
