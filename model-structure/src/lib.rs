//! What the unknowns of FibrePendulum's `ModelStructure` depend on, declared once for the
//! two roles that need it: the build script (`build.rs`, `build/interface.rs`) writes the
//! `ModelStructure` of both model descriptions from it, and the library (`fibre_pendulum`)
//! evaluates the same declarations (`fibre_pendulum::model_structure`, `outputs`, `physics`
//! re-export them), so `tests/fmi2/model_structure.rs` checks them, for any `n`, against
//! the model's own partial derivatives.
//!
//! - [`chains`]: the chain structure of the equations of motion in terms of variables
//!   ([`Chains`], [`Var`]);
//! - [`outputs`]: what each output is and reads ([`Output`], beside the formulas of
//!   `src/outputs.rs`);
//! - [`calculated`]: the parameters each calculated parameter's formula reads (beside the
//!   formulas of `src/physics/parameters.rs`);
//! - [`fibre_grid`]: the points along a fibre that the outputs `fibre<f>.<x|y>[i]` show.
//!
//! Plain Rust without dependencies: a data file or a table in the XML would need a parser
//! and could not be checked for other `n`.

pub mod calculated;
pub mod chains;
pub mod fibre_grid;
pub mod outputs;

pub use chains::{Chains, Var};
pub use outputs::Output;
